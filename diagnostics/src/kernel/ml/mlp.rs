//! The classifier of Section 5.4: hidden layers of 20 and 10 ReLU units, a
//! softmax output and cross-entropy loss; Glorot-uniform weights and zero
//! biases; trained by L-BFGS (argmin) for at most 1000 iterations, from
//! `starts` initial weights, keeping the lowest loss.
//!
//! L-BFGS follows the rounding of every loss and gradient, and the trained
//! network decides the reports' figures: a faster pass must add in the same
//! order as the one it replaces, or every figure moves.

use anyhow::{Context, Result, bail};
use std::sync::{Arc, Mutex};

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{
    CostFunction, Executor, Gradient, IterState, KV, OptimizationResult, Problem, Solver, State,
    TerminationReason, TerminationStatus,
};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::kernel::ml::product::{Columns, product, transposed_product};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MlpParams {
    pub hidden: Vec<usize>,
    pub max_iter: u64,
    /// L-BFGS history length (scipy's default).
    pub memory: usize,
    pub seed: u64,
    /// Trainings from different initial weights (seeds `seed`,
    /// `seed + 1`, ...), keeping the lowest loss: L-BFGS from one start
    /// can stall far from a fit.
    #[serde(default = "one")]
    pub starts: usize,
    /// L2 penalty on the weights (not the biases), scikit-learn's `alpha`:
    /// `alpha / (2 n)` times their squared sum is added to the mean loss.
    /// It keeps a network from saturating its probabilities on classes
    /// that overlap.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub alpha: f64,
    /// When a training has stalled and is stopped; never when none (a
    /// training runs to convergence or `max_iter`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stall: Option<Stall>,
    /// The starts race: between rounds of iterations, once one has
    /// converged, a start that at its last round's pace would not come
    /// down to that loss within `max_iter` is stopped where it is. A
    /// guess, not a bound (L-BFGS can speed up near a fit, so a start
    /// stopped might have won); nothing is stopped while none converged.
    #[serde(default, skip_serializing_if = "is_false")]
    pub race: bool,
}

/// A training has stalled when its loss fell by less than `relative` of
/// itself over the last `iterations`: a start caught on a plateau, which
/// would otherwise run to the iteration cap without catching up with one
/// that converges.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stall {
    pub iterations: usize,
    pub relative: f64,
}

impl Default for Stall {
    fn default() -> Self {
        Stall {
            iterations: 100,
            relative: 0.01,
        }
    }
}

/// A solver that also stops once the training has stalled.
struct Stalling<S> {
    inner: S,
    stall: Option<Stall>,
    /// The loss after each iteration so far.
    losses: Vec<f64>,
}

impl<O, S> Solver<O, LbfgsState> for Stalling<S>
where
    S: Solver<O, LbfgsState>,
{
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        state: LbfgsState,
    ) -> Result<(LbfgsState, Option<KV>), argmin::core::Error> {
        self.inner.init(problem, state)
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: LbfgsState,
    ) -> Result<(LbfgsState, Option<KV>), argmin::core::Error> {
        self.inner.next_iter(problem, state)
    }

    fn terminate(&mut self, state: &LbfgsState) -> TerminationStatus {
        let inner = self.inner.terminate(state);
        if inner.terminated() {
            return inner;
        }
        let Some(stall) = self.stall else {
            return TerminationStatus::NotTerminated;
        };
        // A run resumed after a round looks at its last iteration again.
        if self.losses.len() as u64 <= state.get_iter() {
            self.losses.push(state.get_cost());
        }
        let n = self.losses.len();
        if n > stall.iterations {
            let (then, now) = (self.losses[n - 1 - stall.iterations], self.losses[n - 1]);
            if then - now <= stall.relative * then.abs() {
                return TerminationStatus::Terminated(TerminationReason::SolverExit(
                    "the loss stalled".into(),
                ));
            }
        }
        TerminationStatus::NotTerminated
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn is_false(v: &bool) -> bool {
    !v
}

fn one() -> usize {
    1
}

impl Default for MlpParams {
    fn default() -> Self {
        MlpParams {
            hidden: vec![20, 10],
            max_iter: 1000,
            memory: 10,
            seed: 7,
            starts: 4,
            alpha: 0.0,
            stall: None,
            race: false,
        }
    }
}

/// One L-BFGS iteration of training.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingStep {
    pub iteration: u64,
    pub loss: f64,
    pub gradient_norm: f64,
}

/// A trained network: `sizes` are the layer widths, input first; `weights`
/// hold, layer by layer, the row-major matrix (out x in) then the biases.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    pub sizes: Vec<usize>,
    pub weights: Vec<f64>,
    /// Training: L-BFGS iterations run and the final loss.
    pub iterations: u64,
    pub loss: f64,
    /// Loss and gradient norm after each iteration.
    pub history: Vec<TrainingStep>,
}

type LbfgsState = IterState<Vec<f64>, Vec<f64>, (), (), (), f64>;

/// Collects the training curve as argmin iterates.
struct History(Arc<Mutex<Vec<TrainingStep>>>);

impl Observe<LbfgsState> for History {
    fn observe_iter(&mut self, state: &LbfgsState, _kv: &KV) -> Result<(), argmin::core::Error> {
        if let Ok(mut steps) = self.0.lock() {
            // An iteration that ends the run without a new point (its line
            // search found none) has no gradient of its own: the point, and
            // so the gradient, is the last one's.
            let norm = match state.get_gradient() {
                Some(g) => Some(g.iter().map(|v| v * v).sum::<f64>().sqrt()),
                None => steps.last().map(|s| s.gradient_norm),
            };
            if let Some(gradient_norm) = norm {
                steps.push(TrainingStep {
                    iteration: state.get_iter(),
                    loss: state.get_cost(),
                    gradient_norm,
                });
            }
        }
        Ok(())
    }
}

/// Number of parameters of a network with these layer widths.
pub fn parameter_count(sizes: &[usize]) -> usize {
    sizes.windows(2).map(|w| w[1] * w[0] + w[1]).sum()
}

/// The network's layers as views of a flat parameter vector, which holds
/// each layer's weights row-major (out x in) and then its biases. Read
/// column-major, a layer's weights are their transpose (in x out): a batch
/// times that view is the layer's output, with no copy.
fn layers<'a>(
    sizes: &'a [usize],
    p: &'a [f64],
) -> impl Iterator<Item = (Columns<'a>, &'a [f64])> + 'a {
    let mut offset = 0;
    sizes.windows(2).map(move |w| {
        let (n_in, n_out) = (w[0], w[1]);
        let transposed = Columns::new(&p[offset..offset + n_out * n_in], n_in, n_out);
        offset += n_out * n_in;
        let bias = &p[offset..offset + n_out];
        offset += n_out;
        (transposed, bias)
    })
}

/// A column-major matrix's columns, each contiguous, so that a loop over
/// one vectorises; none when it has no rows.
fn columns(m: &DMatrix<f64>) -> std::slice::ChunksExact<'_, f64> {
    m.as_slice().chunks_exact(m.nrows().max(1))
}

fn columns_mut(m: &mut DMatrix<f64>) -> std::slice::ChunksExactMut<'_, f64> {
    let rows = m.nrows().max(1);
    m.as_mut_slice().chunks_exact_mut(rows)
}

/// A pass forward through the network for a batch (rows = samples).
struct Forward {
    /// Every layer's pre-activations.
    z: Vec<DMatrix<f64>>,
    /// Every hidden layer's activations.
    a: Vec<DMatrix<f64>>,
}

fn forward(sizes: &[usize], p: &[f64], x: &DMatrix<f64>) -> Forward {
    let depth = sizes.len() - 1;
    let mut pass = Forward {
        z: Vec::with_capacity(depth),
        a: Vec::with_capacity(depth - 1),
    };
    for (l, (weights, bias)) in layers(sizes, p).enumerate() {
        let input = if l == 0 { x } else { &pass.a[l - 1] };
        let mut z = product(input.into(), weights);
        for (column, b) in columns_mut(&mut z).zip(bias) {
            column.iter_mut().for_each(|v| *v += b);
        }
        if l + 1 < depth {
            pass.a.push(z.map(|v| v.max(0.0)));
        }
        pass.z.push(z);
    }
    pass
}

/// Row-wise softmax, stable; computed a column at a time, each row's
/// maximum and sum taken over its columns in order.
fn softmax(z: &DMatrix<f64>) -> DMatrix<f64> {
    let rows = z.nrows();
    let mut p = z.clone();
    let mut max = vec![f64::NEG_INFINITY; rows];
    for column in columns(&p) {
        max.iter_mut().zip(column).for_each(|(m, v)| *m = m.max(*v));
    }
    let mut sum = vec![0.0; rows];
    for column in columns_mut(&mut p) {
        for ((v, m), s) in column.iter_mut().zip(&max).zip(&mut sum) {
            *v = (*v - m).exp();
            *s += *v;
        }
    }
    for column in columns_mut(&mut p) {
        column.iter_mut().zip(&sum).for_each(|(v, s)| *v /= s);
    }
    p
}

/// Mean cross-entropy of the labels plus the L2 penalty `alpha`, and its
/// gradient by backpropagation.
pub fn loss_and_gradient(
    sizes: &[usize],
    p: &[f64],
    x: &DMatrix<f64>,
    y: &[usize],
    alpha: f64,
) -> (f64, Vec<f64>) {
    let n = x.nrows() as f64;
    let pass = forward(sizes, p, x);
    let probs = softmax(pass.z.last().expect("at least one layer"));
    let loss = -y
        .iter()
        .enumerate()
        .map(|(i, &c)| probs[(i, c)].max(1e-300).ln())
        .sum::<f64>()
        / n;
    let mut delta = probs;
    for (i, &c) in y.iter().enumerate() {
        delta[(i, c)] -= 1.0;
    }
    delta.as_mut_slice().iter_mut().for_each(|d| *d /= n);
    let mut flat = vec![0.0; p.len()];
    let mut offset = p.len();
    for l in (0..sizes.len() - 1).rev() {
        let (n_in, n_out) = (sizes[l], sizes[l + 1]);
        offset -= n_out * n_in + n_out;
        let input = if l == 0 { x } else { &pass.a[l - 1] };
        let gw = transposed_product((&delta).into(), input.into());
        let (to_w, to_b) = flat[offset..offset + n_out * n_in + n_out].split_at_mut(n_out * n_in);
        for (row, to) in gw.row_iter().zip(to_w.chunks_exact_mut(n_in)) {
            to.iter_mut().zip(row.iter()).for_each(|(t, g)| *t = *g);
        }
        // Each column summed in order, all of them in one sweep so that
        // their additions overlap.
        for i in 0..delta.nrows() {
            for (to, column) in to_b.iter_mut().zip(columns(&delta)) {
                *to += column[i];
            }
        }
        if l > 0 {
            let weights = DMatrix::from_row_slice(n_out, n_in, &p[offset..offset + n_out * n_in]);
            let mut back = product((&delta).into(), (&weights).into());
            // The ReLU passes the error back only where it was active.
            for (d, z) in back.as_mut_slice().iter_mut().zip(pass.z[l - 1].as_slice()) {
                *d = if *z <= 0.0 { 0.0 } else { *d };
            }
            delta = back;
        }
    }
    if alpha == 0.0 {
        return (loss, flat);
    }
    let mut penalty = 0.0;
    let mut offset = 0;
    for w in sizes.windows(2) {
        for i in offset..offset + w[0] * w[1] {
            penalty += p[i] * p[i];
            flat[i] += alpha / n * p[i];
        }
        offset += w[0] * w[1] + w[1];
    }
    (loss + 0.5 * alpha / n * penalty, flat)
}

struct Objective<'a> {
    sizes: &'a [usize],
    x: &'a DMatrix<f64>,
    y: &'a [usize],
    alpha: f64,
    /// The last weights evaluated, with their loss and gradient: the line
    /// search asks for the cost and then the gradient at the same point,
    /// and one backpropagation gives both.
    last: Mutex<Option<Evaluated>>,
}

/// Weights, their loss and its gradient.
type Evaluated = (Vec<f64>, f64, Vec<f64>);

impl Objective<'_> {
    fn evaluate<T>(&self, p: &[f64], pick: impl FnOnce(f64, &[f64]) -> T) -> T {
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((at, loss, gradient)) = last.as_ref()
            && at.as_slice() == p
        {
            return pick(*loss, gradient);
        }
        let (loss, gradient) = loss_and_gradient(self.sizes, p, self.x, self.y, self.alpha);
        let value = pick(loss, &gradient);
        *last = Some((p.to_vec(), loss, gradient));
        value
    }
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.evaluate(p, |loss, _| loss))
    }
}

impl Gradient for Objective<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, p: &Vec<f64>) -> Result<Vec<f64>, argmin::core::Error> {
        Ok(self.evaluate(p, |_, gradient| gradient.to_vec()))
    }
}

impl MlpParams {
    /// Glorot-uniform weights (limit sqrt(6 / (fan_in + fan_out))), zero biases.
    pub fn initial_weights(&self, sizes: &[usize]) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut p = Vec::with_capacity(parameter_count(sizes));
        for w in sizes.windows(2) {
            let limit = (6.0 / (w[0] + w[1]) as f64).sqrt();
            p.extend((0..w[0] * w[1]).map(|_| rng.random_range(-limit..limit)));
            p.extend(std::iter::repeat_n(0.0, w[1]));
        }
        p
    }

    /// Trains on `x` with labels `y` in `0..classes`: the best of the
    /// starts, the earliest among equals.
    pub fn fit(&self, x: &DMatrix<f64>, y: &[usize], classes: usize) -> Result<Mlp> {
        let mut best: Option<Mlp> = None;
        for mlp in self.train_starts(x, y, classes, ROUND)? {
            if best.as_ref().is_none_or(|b| mlp.loss < b.loss) {
                best = Some(mlp);
            }
        }
        best.context("MLP: no training")
    }

    /// Every start's training, in their order, abandoned ones included.
    ///
    /// The starts train in parallel, `round` iterations at a time, and
    /// what ends one is decided between rounds from their losses alone, so
    /// each is the same on any number of threads.
    fn train_starts(
        &self,
        x: &DMatrix<f64>,
        y: &[usize],
        classes: usize,
        round: u64,
    ) -> Result<Vec<Mlp>> {
        if self.starts == 0 {
            bail!("MLP: starts = 0; at least one training is needed");
        }
        if x.nrows() != y.len() || x.nrows() == 0 {
            bail!("MLP: {} samples but {} labels", x.nrows(), y.len());
        }
        if let Some(bad) = y.iter().find(|&&c| c >= classes) {
            bail!("MLP: label {bad} is not below {classes}");
        }
        let mut sizes = vec![x.ncols()];
        sizes.extend(&self.hidden);
        sizes.push(classes);
        let mut trainings: Vec<Training> = (0..self.starts as u64)
            .map(|start| Training::new(self, self.seed.wrapping_add(start), &sizes, x, y))
            .collect();
        let mut end = 0;
        // One round at least (with no iterations, L-BFGS's first loss),
        // and none past the cap, whatever a run does.
        loop {
            end = (end + round.max(1)).min(self.max_iter);
            trainings
                .par_iter_mut()
                .filter(|t| t.running())
                .try_for_each(|t| t.advance(end))?;
            let converged = trainings
                .iter()
                .filter(|t| t.converged())
                .map(Training::loss)
                .reduce(f64::min);
            if let (Some(best), true) = (converged, self.race) {
                let left = self.max_iter - end;
                for t in trainings.iter_mut().filter(|t| t.running()) {
                    if !t.can_reach(best, left) {
                        t.abandoned = true;
                    }
                }
            }
            if end == self.max_iter || !trainings.iter().any(Training::running) {
                break;
            }
        }
        trainings.into_iter().map(Training::finish).collect()
    }
}

/// Iterations a start runs between two looks at all of them.
const ROUND: u64 = 25;

type Run<'a> = OptimizationResult<Objective<'a>, Stalling<Lbfgs>, LbfgsState>;
type Lbfgs = LBFGS<MoreThuenteLineSearch<Vec<f64>, Vec<f64>, f64>, Vec<f64>, Vec<f64>, f64>;

/// One start's training, run a round at a time: argmin's executor resumed
/// where it stopped, on the same problem, solver and state, so that the
/// rounds take the very steps of one uninterrupted run.
struct Training<'a> {
    sizes: &'a [usize],
    /// None only after a round failed.
    at: Option<Stage<'a>>,
    history: Arc<Mutex<Vec<TrainingStep>>>,
    abandoned: bool,
    /// The iteration and the loss when the last round began.
    before: (u64, f64),
}

enum Stage<'a> {
    /// The problem, the solver and the initial weights.
    Unstarted(Box<(Objective<'a>, Stalling<Lbfgs>, Vec<f64>)>),
    Started(Box<Run<'a>>),
}

impl<'a> Training<'a> {
    fn new(
        params: &MlpParams,
        seed: u64,
        sizes: &'a [usize],
        x: &'a DMatrix<f64>,
        y: &'a [usize],
    ) -> Self {
        let objective = Objective {
            sizes,
            x,
            y,
            alpha: params.alpha,
            last: Mutex::new(None),
        };
        let solver = Stalling {
            inner: LBFGS::new(MoreThuenteLineSearch::new(), params.memory),
            stall: params.stall,
            losses: Vec::new(),
        };
        let init = MlpParams {
            seed,
            ..params.clone()
        }
        .initial_weights(sizes);
        Training {
            sizes,
            at: Some(Stage::Unstarted(Box::new((objective, solver, init)))),
            history: Arc::new(Mutex::new(Vec::new())),
            abandoned: false,
            before: (0, f64::INFINITY),
        }
    }

    /// Runs on to iteration `end` at most.
    fn advance(&mut self, end: u64) -> Result<()> {
        let history = History(self.history.clone());
        self.before = (self.iterations(), self.loss());
        let run = match self.at.take().context("MLP: a failed training")? {
            Stage::Unstarted(start) => {
                let (objective, solver, init) = *start;
                Executor::new(objective, solver)
                    .configure(|state| state.param(init).max_iters(end))
                    .add_observer(history, ObserverMode::Always)
                    .run()
            }
            Stage::Started(run) => {
                let Run {
                    mut problem,
                    solver,
                    mut state,
                } = *run;
                let objective = problem.take_problem().context("L-BFGS lost its problem")?;
                // Paused by the round's cap, which is all that ended it.
                state.termination_status = TerminationStatus::NotTerminated;
                Executor::new(objective, solver)
                    .configure(|_| state.max_iters(end))
                    .add_observer(history, ObserverMode::Always)
                    .run()
            }
        };
        self.at = Some(Stage::Started(Box::new(run.context("L-BFGS failed")?)));
        Ok(())
    }

    fn state(&self) -> Option<&LbfgsState> {
        match &self.at {
            Some(Stage::Started(run)) => Some(&run.state),
            _ => None,
        }
    }

    fn ended_by(&self, reason: TerminationReason) -> bool {
        self.state()
            .is_some_and(|s| *s.get_termination_status() == TerminationStatus::Terminated(reason))
    }

    /// Whether it goes on: not abandoned, and paused by a round's end
    /// rather than ended by its own rules (converged, stalled). The last
    /// round ends at the whole training's cap.
    fn running(&self) -> bool {
        !self.abandoned
            && (self.state().is_none() || self.ended_by(TerminationReason::MaxItersReached))
    }

    fn converged(&self) -> bool {
        self.ended_by(TerminationReason::SolverConverged)
    }

    fn loss(&self) -> f64 {
        self.state().map_or(f64::INFINITY, |s| s.get_best_cost())
    }

    /// Whether, at the pace of its last round, its loss comes down to
    /// `target` within `left` iterations. L-BFGS never raises the loss, and
    /// a start that gains decades a round is on its way to a fit: one
    /// caught on a plateau gains a few per cent, and at that pace needs
    /// thousands of iterations to come down to a converged start's loss.
    fn can_reach(&self, target: f64, left: u64) -> bool {
        let (then, before) = self.before;
        let now = self.loss();
        let decades_an_iteration = (before / now).log10() / (self.iterations() - then) as f64;
        decades_an_iteration > 0.0 && (now / target).log10() / decades_an_iteration <= left as f64
    }

    fn iterations(&self) -> u64 {
        self.state().map_or(0, |s| s.get_iter())
    }

    fn finish(self) -> Result<Mlp> {
        let Some(Stage::Started(run)) = self.at else {
            bail!("MLP: a start never ran");
        };
        let state = run.state;
        let weights = state
            .get_best_param()
            .context("L-BFGS returned no parameters")?
            .clone();
        let history = self.history.lock().map(|h| h.clone()).unwrap_or_default();
        Ok(Mlp {
            loss: state.get_best_cost(),
            iterations: state.get_iter(),
            sizes: self.sizes.to_vec(),
            weights,
            history,
        })
    }
}

impl Mlp {
    /// Class probabilities, one row per sample.
    pub fn predict_proba(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        softmax(
            forward(&self.sizes, &self.weights, x)
                .z
                .last()
                .expect("layers"),
        )
    }

    pub fn predict(&self, x: &DMatrix<f64>) -> Vec<usize> {
        self.predict_proba(x)
            .row_iter()
            .map(|r| {
                r.iter()
                    .enumerate()
                    .max_by(|a, b| a.1.total_cmp(b.1))
                    .map_or(0, |m| m.0)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_training_that_stalls_is_stopped_and_one_that_converges_is_not() {
        let (x, y) = toy();
        let (doubled, labels) = contradictory();
        let params = MlpParams {
            hidden: vec![8],
            starts: 1,
            max_iter: 1000,
            ..MlpParams::default()
        };
        let stalling = MlpParams {
            stall: Some(Stall::default()),
            ..params.clone()
        };
        let endless = params.fit(&doubled, &labels, 3).unwrap();
        let stopped = stalling.fit(&doubled, &labels, 3).unwrap();
        assert!(
            stopped.iterations + 100 < endless.iterations,
            "stopped after {}, against {}",
            stopped.iterations,
            endless.iterations
        );
        assert!(stopped.loss >= endless.loss - 1e-12);
        assert!(
            stopped.loss < 1.01 * endless.loss,
            "a stalled loss is near where it would end: {} against {}",
            stopped.loss,
            endless.loss
        );
        // A separable problem converges long before any stall.
        let fit = |p: &MlpParams| p.fit(&x, &y, 3).unwrap();
        assert_eq!(fit(&stalling), fit(&params));
    }

    /// Every point twice, under two labels: no network gets below a loss
    /// of ln 2, and L-BFGS creeps towards it.
    fn contradictory() -> (DMatrix<f64>, Vec<usize>) {
        let (x, y) = toy();
        let doubled = DMatrix::from_fn(120, 3, |r, c| x[(r % 60, c)]);
        let labels: Vec<usize> = (0..120)
            .map(|i| if i < 60 { y[i] } else { (y[i - 60] + 1) % 3 })
            .collect();
        (doubled, labels)
    }

    #[test]
    fn a_training_in_rounds_takes_the_steps_of_one_run() {
        // Stalled, converged and capped starts, each resumed after every
        // round: the same weights, losses and histories however long the
        // rounds are, as long as one run's.
        let (x, y) = toy();
        let (doubled, labels) = contradictory();
        let params = MlpParams {
            hidden: vec![8],
            starts: 3,
            stall: Some(Stall::default()),
            ..MlpParams::default()
        };
        let capped = MlpParams {
            max_iter: 40,
            ..params.clone()
        };
        for (p, x, y) in [
            (&params, &doubled, &labels),
            (&params, &x, &y),
            (&capped, &x, &y),
        ] {
            let whole = p.train_starts(x, y, 3, p.max_iter).unwrap();
            for round in [1, 7, 25] {
                assert_eq!(
                    p.train_starts(x, y, 3, round).unwrap(),
                    whole,
                    "rounds of {round}"
                );
            }
        }
        assert!(params.train_starts(&doubled, &labels, 3, 1000).unwrap()[0].iterations > 100);
        let none = MlpParams {
            max_iter: 0,
            starts: 1,
            ..params
        };
        let initial = none.fit(&x, &y, 3).unwrap();
        assert_eq!(initial.iterations, 0);
        assert_eq!(initial.weights, none.initial_weights(&initial.sizes));
    }

    #[test]
    fn a_start_that_cannot_catch_up_is_abandoned_and_the_winner_kept() {
        let (x, y) = toy();
        let racing = |hidden: Vec<usize>, race: bool| {
            let p = MlpParams {
                hidden,
                starts: 2,
                seed: 11,
                race,
                ..MlpParams::default()
            };
            (
                p.train_starts(&x, &y, 3, ROUND).unwrap(),
                p.fit(&x, &y, 3).unwrap(),
            )
        };
        // Start 0 fits in 31 iterations; start 1 creeps along a loss of
        // 0.45 for 358 and is stopped at the first look after the fit.
        let ((all, best), (raced, raced_best)) = (racing(vec![2], false), racing(vec![2], true));
        assert_eq!((all[0].iterations, all[1].iterations), (31, 358));
        assert!(all[0].loss < 1e-8 && all[1].loss > 0.4);
        assert_eq!(raced[0], all[0]);
        assert_eq!(raced[1].iterations, 2 * ROUND);
        assert_eq!(raced_best, best);
        // Start 0 ends at once, its ReLUs dead, at the loss of a guess
        // (ln 3); start 1, already below that loss, runs on to its fit.
        let ((all, best), (raced, raced_best)) =
            (racing(vec![4, 2], false), racing(vec![4, 2], true));
        assert!(all[0].iterations < 5 && (all[0].loss - 3f64.ln()).abs() < 0.01);
        assert!(all[1].iterations > 300 && all[1].loss < 1e-10);
        assert_eq!((raced, raced_best), (all, best));
    }

    #[test]
    fn the_objective_gives_each_points_own_loss_and_gradient() {
        let (x, y) = toy();
        let sizes = [3, 5, 3];
        let objective = Objective {
            sizes: &sizes,
            x: &x,
            y: &y,
            alpha: 0.0,
            last: Mutex::new(None),
        };
        let params = MlpParams::default();
        for seed in 0..3 {
            let p = MlpParams {
                seed,
                ..params.clone()
            }
            .initial_weights(&sizes);
            let (loss, gradient) = loss_and_gradient(&sizes, &p, &x, &y, 0.0);
            assert_eq!(objective.cost(&p).unwrap(), loss);
            assert_eq!(objective.gradient(&p).unwrap(), gradient);
            assert_eq!(objective.cost(&p).unwrap(), loss, "asked again");
        }
    }

    fn toy() -> (DMatrix<f64>, Vec<usize>) {
        // Three classes by angle around the origin.
        let mut data = Vec::new();
        let mut y = Vec::new();
        for i in 0..60 {
            let a = i as f64 / 60.0 * std::f64::consts::TAU;
            let r = 1.0 + 0.3 * ((i * 7) % 5) as f64 / 5.0;
            data.extend([r * a.cos(), r * a.sin(), 0.1 * (i % 3) as f64]);
            y.push(i * 3 / 60);
        }
        (DMatrix::from_row_slice(60, 3, &data), y)
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let (x, y) = toy();
        let sizes = [3, 5, 4, 3];
        let p = MlpParams::default().initial_weights(&sizes);
        // Biases away from zero so that every path is exercised.
        let p: Vec<f64> = p
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.01 * (i % 7) as f64)
            .collect();
        // Without and with the L2 penalty.
        for alpha in [0.0, 0.3] {
            let (_, g) = loss_and_gradient(&sizes, &p, &x, &y, alpha);
            assert_eq!(g.len(), parameter_count(&sizes));
            let h = 1e-6;
            for i in 0..p.len() {
                let mut up = p.clone();
                let mut down = p.clone();
                up[i] += h;
                down[i] -= h;
                let fd = (loss_and_gradient(&sizes, &up, &x, &y, alpha).0
                    - loss_and_gradient(&sizes, &down, &x, &y, alpha).0)
                    / (2.0 * h);
                assert!(
                    (fd - g[i]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "alpha {alpha}, parameter {i}: analytic {} vs numeric {fd}",
                    g[i]
                );
            }
        }
        // The penalty is on the weights alone: no bias feels it, every
        // weight does.
        let plain = loss_and_gradient(&sizes, &p, &x, &y, 0.0).1;
        let penalised = loss_and_gradient(&sizes, &p, &x, &y, 0.3).1;
        let mut offset = 0;
        for w in sizes.windows(2) {
            let (weights, biases) = (offset..offset + w[0] * w[1], offset + w[0] * w[1]);
            for i in weights {
                assert_ne!(penalised[i], plain[i], "weight {i}");
            }
            for i in biases..biases + w[1] {
                assert_eq!(penalised[i], plain[i], "bias {i}");
            }
            offset = biases + w[1];
        }
    }

    #[test]
    fn initial_weights_are_glorot_with_zero_biases() {
        let sizes = [15, 20, 10, 4];
        let p = MlpParams::default().initial_weights(&sizes);
        assert_eq!(p.len(), 15 * 20 + 20 + 20 * 10 + 10 + 10 * 4 + 4);
        let limit = (6.0f64 / 35.0).sqrt();
        assert!(p[..300].iter().all(|w| w.abs() < limit));
        assert!(p[300..320].iter().all(|b| *b == 0.0));
    }

    #[test]
    fn learns_a_separable_problem() {
        let (x, y) = toy();
        let mlp = MlpParams::default().fit(&x, &y, 3).unwrap();
        let right = mlp
            .predict(&x)
            .iter()
            .zip(&y)
            .filter(|(a, b)| a == b)
            .count();
        assert!(right >= 57, "{right} of 60 right");
        assert!(mlp.loss < 0.2 && mlp.iterations <= 1000);
        assert_eq!(
            mlp.history.len() as u64,
            mlp.iterations,
            "one step per iteration"
        );
        assert!(mlp.history.last().unwrap().loss < mlp.history[0].loss);
    }

    #[test]
    fn no_samples_have_no_probabilities() {
        let (x, y) = toy();
        let mlp = MlpParams {
            max_iter: 5,
            ..MlpParams::default()
        }
        .fit(&x, &y, 3)
        .unwrap();
        let none = mlp.predict_proba(&DMatrix::zeros(0, 3));
        assert_eq!(none.shape(), (0, 3));
        assert!(mlp.predict(&DMatrix::zeros(0, 3)).is_empty());
    }

    #[test]
    fn the_best_of_several_starts_is_kept() {
        let (x, y) = toy();
        let one = |seed| {
            let params = MlpParams {
                seed,
                starts: 1,
                max_iter: 5,
                ..MlpParams::default()
            };
            params.fit(&x, &y, 3).unwrap()
        };
        let losses: Vec<f64> = (7..11).map(|seed| one(seed).loss).collect();
        let best = MlpParams {
            starts: 4,
            max_iter: 5,
            ..MlpParams::default()
        }
        .fit(&x, &y, 3)
        .unwrap();
        let lowest = losses.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(best.loss, lowest, "{losses:?}");
        assert!(
            losses.iter().any(|l| *l > lowest),
            "the starts differ: {losses:?}"
        );
        let none = MlpParams {
            starts: 0,
            ..MlpParams::default()
        };
        assert!(
            none.fit(&x, &y, 3)
                .unwrap_err()
                .to_string()
                .contains("starts = 0")
        );
    }
}
