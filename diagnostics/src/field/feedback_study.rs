//! The field study's test of feedback: runs of a condition the model was
//! not trained on, those it calls unknown fed back with their true
//! condition, and held-out runs of the same condition judged before and
//! after, with the target region judged again to show nothing was unlearned.

use anyhow::Result;
use serde::{Deserialize, Serialize};

use crate::field::feedback;
use crate::field::metrics::{Judged, Metrics, judge_all};
use crate::field::model::{FieldModel, Sample};
use crate::field::plan::{FeedbackPlan, FieldPlan};
use crate::field::runs::FieldRun;
use crate::field::simulator::Simulator;

/// What feedback changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeedbackStudy {
    pub description: String,
    /// The runs of the condition the model judged, and those it called
    /// unknown and were fed back.
    pub runs: usize,
    pub fed_back: usize,
    /// The held-out runs of the condition, by the model and by the model
    /// that learned.
    pub before: Metrics,
    pub after: Metrics,
    /// The target region by the model that learned (the model's own
    /// figures are the report's target region).
    pub target_after: Metrics,
    /// Seconds: the runs simulated and the model fitted again.
    pub cost: f64,
}

/// The runs fed back and the runs tested after, as the plan draws them.
pub fn runs(plan: &FieldPlan, feedback_plan: &FeedbackPlan) -> (Vec<FieldRun>, Vec<FieldRun>) {
    let place = plan.evaluation.len() + 1;
    (
        plan.runs(&feedback_plan.learn, place),
        plan.runs(&feedback_plan.test, place + 1),
    )
}

/// Feeds back the unknown runs of `feedback_plan.learn` into `model`'s
/// `training` runs and judges the test runs and the target region's runs
/// (with their samples) before and after.
pub fn run(
    plan: &FieldPlan,
    feedback_plan: &FeedbackPlan,
    simulator: &dyn Simulator,
    model: &FieldModel,
    training: &[Sample],
    in_target: &[(&FieldRun, &Sample)],
) -> Result<FeedbackStudy> {
    let start = std::time::Instant::now();
    let (learn_runs, test_runs) = runs(plan, feedback_plan);
    let learn_samples = simulator.samples(&learn_runs, "feedback runs")?;
    let test_samples = simulator.samples(&test_runs, "feedback tests")?;
    let judged = judge_all(model, learn_runs.iter().zip(&learn_samples))?;
    let added: Vec<Sample> = judged
        .iter()
        .zip(&learn_samples)
        .filter(|(j, _)| j.unknown)
        .map(|(_, s)| s.clone())
        .collect();
    let learned = match added.is_empty() {
        true => model.clone(),
        false => feedback::learn(model, training, &added, model.provenance.clone())?,
    };
    let before = judge_all(model, test_runs.iter().zip(&test_samples))?;
    let after = judge_all(&learned, test_runs.iter().zip(&test_samples))?;
    let target_after = judge_all(&learned, in_target.iter().copied())?;
    let metrics = |j: &[Judged]| Metrics::of(&j.iter().collect::<Vec<_>>());
    Ok(FeedbackStudy {
        description: feedback_plan.learn.description.clone(),
        runs: learn_runs.len(),
        fed_back: added.len(),
        before: metrics(&before),
        after: metrics(&after),
        target_after: metrics(&target_after),
        cost: start.elapsed().as_secs_f64(),
    })
}
