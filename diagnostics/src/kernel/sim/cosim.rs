//! A co-simulation master for any FMI 2.0 Co-Simulation FMU, through the
//! Rust `fmi` importer: set start values by name, step, record channels.

use std::path::Path;

use anyhow::{Context, Result, bail};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
pub use fmi::fmi2::schema::Causality;
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::FmiImport;

use crate::kernel::signal::series::TimeSeries;

/// The FMU's own words: the `fmi` importer hands each message an FMU logs
/// to the `log` facade, with the instance name as target. The last error of
/// each instance is kept, so that a failed call can say why it failed.
struct FmuMessages(std::sync::Mutex<Vec<(String, String)>>);

static MESSAGES: FmuMessages = FmuMessages(std::sync::Mutex::new(Vec::new()));

impl log::Log for FmuMessages {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata())
            && let Ok(mut messages) = self.0.lock()
        {
            messages.retain(|(target, _)| target != record.target());
            messages.push((record.target().to_string(), record.args().to_string()));
        }
    }

    fn flush(&self) {}
}

/// The last error the FMU instance `name` logged, if any.
fn last_message(name: &str) -> Option<String> {
    let mut messages = MESSAGES.0.lock().ok()?;
    let at = messages.iter().position(|(target, _)| target == name)?;
    Some(messages.remove(at).1)
}

/// The longest run the master steps, s: a day of driving.
pub const MAX_STOP_TIME: f64 = 86_400.0;
/// The most samples of one channel a run records (8.6 M is a day at 100 Hz),
/// which bounds its memory, and the most communication steps it takes.
pub const MAX_SAMPLES: f64 = 10_000_000.0;
/// The most communication steps per sample a system run takes.
pub const MAX_EXCHANGES: usize = 1000;

/// The start value that starts a car's run dropped onto the road, every
/// state zero, as the paper's runs start; the car FMU's own default is at
/// rest on the road. The studies here are made so, first among their start
/// values so that a scenario's own can change it: their models were trained
/// on such runs, and the field model's figures move by points when its data
/// moves by a part in 10^4.
pub const DROPPED: (&str, f64) = ("start_on_road", 0.0);

/// One run: start values, inputs that change, length and the channels to
/// record.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub start_values: Vec<(String, f64)>,
    pub inputs: Vec<Schedule>,
    pub stop_time: f64,
    pub step: f64,
    pub channels: Vec<String>,
}

impl RunSpec {
    /// The start value `name` the FMU gets: the last one set.
    pub fn start_value(&self, name: &str) -> Option<f64> {
        let mut set = self.start_values.iter().rev();
        set.find(|(n, _)| n == name).map(|&(_, v)| v)
    }

    /// A run that ends, in bounded memory, at a communication step the FMU
    /// can take.
    pub fn check(&self) -> Result<()> {
        check_timing(self.stop_time, self.step, 1)?;
        check_finite(&self.start_values)?;
        self.inputs.iter().try_for_each(Schedule::check)
    }
}

/// An input the master sets before each communication step: linear between
/// its `(time, value)` points and held before the first and after the last,
/// as a car's speed through a drive. The FMU holds it over the step.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

impl Schedule {
    /// A ramp from `from` at `t0` to `to` at `t1`.
    pub fn ramp(name: &str, (t0, from): (f64, f64), (t1, to): (f64, f64)) -> Self {
        Schedule {
            name: name.into(),
            points: vec![(t0, from), (t1, to)],
        }
    }

    pub fn check(&self) -> Result<()> {
        let name = &self.name;
        if self.points.is_empty() {
            bail!("input {name} has no points");
        }
        if let Some((t, v)) = self
            .points
            .iter()
            .find(|(t, v)| !(t.is_finite() && v.is_finite()))
        {
            bail!("input {name}: the point ({t}, {v}) is not two finite numbers");
        }
        if self.points.windows(2).any(|w| w[1].0 <= w[0].0) {
            bail!("input {name}: the points' times must increase");
        }
        Ok(())
    }

    /// The value at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        let p = &self.points;
        let after = p.partition_point(|(time, _)| *time <= t);
        match after {
            0 => p[0].1,
            n if n == p.len() => p[n - 1].1,
            n => {
                let ((t0, v0), (t1, v1)) = (p[n - 1], p[n]);
                v0 + (v1 - v0) * (t - t0) / (t1 - t0)
            }
        }
    }
}

/// A run to `stop` sampled every `step`, with `exchanges` communication
/// steps per sample, that ends in bounded time and memory.
pub fn check_timing(stop: f64, step: f64, exchanges: usize) -> Result<()> {
    if !(step.is_finite() && step > 0.0 && step <= 1.0) {
        bail!("step = {step} s must be in (0, 1]");
    }
    if !(stop.is_finite() && stop >= step && stop <= MAX_STOP_TIME) {
        bail!("stop time = {stop} s must be in [step, {MAX_STOP_TIME}]");
    }
    if !(1..=MAX_EXCHANGES).contains(&exchanges) {
        bail!("exchanges = {exchanges} per sample must be 1..{MAX_EXCHANGES}");
    }
    let steps = stop / step * exchanges as f64;
    if steps > MAX_SAMPLES {
        let what = match exchanges {
            1 => "samples".to_string(),
            n => format!("communication steps ({n} per sample)"),
        };
        bail!("stop time {stop} s at step {step} s is {steps:.0} {what}, more than {MAX_SAMPLES}");
    }
    Ok(())
}

/// The communication steps of a run from 0 to `stop` at `step`: samples
/// fall on whole multiples of the step, the last one not after the stop
/// time, which the FMU refuses to pass. Within the FMU's own relative 1e-9,
/// so that 40 s at 0.01 s is 4000 steps, not 3999.
pub fn steps(stop: f64, step: f64) -> usize {
    (stop / step * (1.0 + 1e-9)).floor() as usize
}

/// Start values must be numbers.
pub fn check_finite(values: &[(String, f64)]) -> Result<()> {
    if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
        bail!("{name} = {v} is not a finite number");
    }
    Ok(())
}

/// An imported FMU; runs can go in parallel, one instance each.
pub struct Fmu {
    import: Fmi2Import,
}

/// The FMI type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
        }
    }
}

/// A variable of an FMU, as a master addresses it.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
}

/// An instance of an FMU, initialized and ready to step.
pub struct Instance {
    inner: InstanceCS,
    name: String,
}

impl Fmu {
    pub fn open(path: &Path) -> Result<Self> {
        // Fails harmlessly when the program has a logger of its own.
        if log::set_logger(&MESSAGES).is_ok() {
            log::set_max_level(log::LevelFilter::Warn);
        }
        let import: Fmi2Import = fmi::import::from_path(path)
            .with_context(|| format!("cannot import the FMU {}", path.display()))?;
        if import.model_description().co_simulation.is_none() {
            bail!("{} is not a Co-Simulation FMU", path.display());
        }
        Ok(Fmu { import })
    }

    pub fn guid(&self) -> &str {
        &self.import.model_description().guid
    }

    pub fn model_name(&self) -> &str {
        &self.import.model_description().model_name
    }

    /// Every parameter and input with its start value, as a number.
    pub fn start_values(&self) -> Vec<(String, f64)> {
        let description = self.import.model_description();
        description
            .model_variables
            .variables
            .iter()
            .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
            .filter_map(|v| {
                let start = match &v.elem {
                    ScalarVariableElement::Real(r) => r.start?,
                    ScalarVariableElement::Integer(i) => f64::from(i.start?),
                    ScalarVariableElement::Boolean(b) => f64::from(u8::from(b.start?)),
                    _ => return None,
                };
                Some((v.name.clone(), start))
            })
            .collect()
    }

    /// The variable `name`, or an error naming the FMU.
    pub fn variable(&self, name: &str) -> Result<Variable> {
        let var = self
            .import
            .model_description()
            .model_variable_by_name(name)
            .map_err(|_| {
                anyhow::anyhow!("the FMU {} has no variable '{name}'", self.model_name())
            })?;
        let kind = match var.elem {
            ScalarVariableElement::Real(_) => Kind::Real,
            ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => Kind::Integer,
            ScalarVariableElement::Boolean(_) => Kind::Boolean,
            ScalarVariableElement::String => bail!("'{name}' is a String variable"),
        };
        Ok(Variable {
            name: name.to_string(),
            vr: var.value_reference,
            kind,
            causality: var.causality.clone(),
        })
    }

    /// A new instance with `start_values` set, through initialization, for
    /// a run to `stop_time`.
    pub fn start(
        &self,
        instance_name: &str,
        start_values: &[(String, f64)],
        stop_time: f64,
    ) -> Result<Instance> {
        let mut instance = self.initialize(instance_name, start_values, stop_time)?;
        instance.end_initialization()?;
        Ok(instance)
    }

    /// A new instance with `start_values` set, in initialization mode for a
    /// run to `stop_time`: inputs can still be set, and what they are when
    /// [`Instance::end_initialization`] is called is what the run starts
    /// from.
    pub fn initialize(
        &self,
        instance_name: &str,
        start_values: &[(String, f64)],
        stop_time: f64,
    ) -> Result<Instance> {
        let inner = self
            .import
            .instantiate_cs(instance_name, false, false)
            .with_context(|| format!("fmi2Instantiate of {instance_name} failed"))?;
        let mut instance = Instance {
            inner,
            name: instance_name.to_string(),
        };
        for (name, value) in start_values {
            let var = self.variable(name)?;
            instance.set(&var, *value)?;
        }
        let fmu = &mut instance.inner;
        fmu.setup_experiment(None, 0.0, Some(stop_time))
            .map_err(|e| fmi_error(instance_name, "fmi2SetupExperiment", e))?;
        fmu.enter_initialization_mode()
            .map_err(|e| fmi_error(instance_name, "fmi2EnterInitializationMode", e))?;
        Ok(instance)
    }

    pub fn simulate(&self, spec: &RunSpec, instance_name: &str) -> Result<TimeSeries> {
        spec.check()?;
        let mut vrs = Vec::with_capacity(spec.channels.len());
        for name in &spec.channels {
            match self.variable(name)? {
                Variable {
                    vr,
                    kind: Kind::Real,
                    ..
                } => vrs.push(vr),
                _ => bail!("channel '{name}' is not a Real variable"),
            }
        }
        let inputs = spec
            .inputs
            .iter()
            .map(|input| match self.variable(&input.name)? {
                var @ Variable {
                    kind: Kind::Real,
                    causality: Causality::Input,
                    ..
                } => Ok((var, input)),
                _ => bail!("'{}' is not a Real input of the FMU", input.name),
            })
            .collect::<Result<Vec<_>>>()?;
        let mut fmu = self.start(instance_name, &spec.start_values, spec.stop_time)?;
        let steps = steps(spec.stop_time, spec.step);
        let mut series = TimeSeries {
            time: Vec::with_capacity(steps + 1),
            channels: spec
                .channels
                .iter()
                .map(|n| (n.clone(), Vec::with_capacity(steps + 1)))
                .collect(),
        };
        let mut values = vec![0.0; vrs.len()];
        for i in 0..=steps {
            let t = i as f64 * spec.step;
            if i > 0 {
                let t0 = (i - 1) as f64 * spec.step;
                for (var, input) in &inputs {
                    fmu.set(var, input.at(t0))?;
                }
                fmu.step(t0, t - t0)?;
            }
            fmu.get_reals(&vrs, &mut values)?;
            series.time.push(t);
            for (channel, v) in series.channels.iter_mut().zip(&values) {
                channel.1.push(*v);
            }
        }
        fmu.terminate()?;
        Ok(series)
    }
}

/// An FMI error of instance `name` in `what` as one line, with the FMU's
/// own message where it logged one. Called only on failure, so that the
/// steps and reads of a run format nothing.
fn fmi_error(name: &str, what: &str, e: fmi::fmi2::Fmi2Error) -> anyhow::Error {
    match last_message(name) {
        // The FMU's own message may already name the call.
        Some(why) if why.starts_with(what) => anyhow::anyhow!(why),
        Some(why) => anyhow::anyhow!("{what}: {why}"),
        None => anyhow::anyhow!("{what}: {e}"),
    }
}

impl Instance {
    /// Leaves initialization mode: the run starts.
    pub fn end_initialization(&mut self) -> Result<()> {
        self.inner
            .exit_initialization_mode()
            .map(drop)
            .map_err(|e| fmi_error(&self.name, "fmi2ExitInitializationMode", e))
    }

    /// Sets `var` to `value`, which must fit its type.
    pub fn set(&mut self, var: &Variable, value: f64) -> Result<()> {
        let (name, vr) = (&var.name, var.vr);
        let integral = value.fract() == 0.0 && value.abs() <= f64::from(i32::MAX);
        let fmu = &mut self.inner;
        let set = match var.kind {
            Kind::Real => fmu.set_real(&[vr], &[value]),
            Kind::Integer if integral => fmu.set_integer(&[vr], &[value as i32]),
            Kind::Boolean if value == 0.0 || value == 1.0 => {
                fmu.set_boolean(&[vr], &[value as i32])
            }
            Kind::Integer => bail!("{name} = {value}: an Integer variable takes a whole number"),
            Kind::Boolean => bail!("{name} = {value}: a Boolean variable takes 0 or 1"),
        };
        set.map(drop)
            .map_err(|e| fmi_error(&self.name, &format!("setting {name} = {value}"), e))
    }

    /// The value of `var`, whatever its type, as a number.
    pub fn get(&mut self, var: &Variable) -> Result<f64> {
        let fail = |e| fmi_error(&self.name, &format!("reading {}", var.name), e);
        let fmu = &mut self.inner;
        Ok(match var.kind {
            Kind::Real => {
                let mut v = [0.0];
                fmu.get_real(&[var.vr], &mut v).map_err(fail)?;
                v[0]
            }
            Kind::Integer => {
                let mut v = [0];
                fmu.get_integer(&[var.vr], &mut v).map_err(fail)?;
                f64::from(v[0])
            }
            Kind::Boolean => {
                let mut v = [0];
                fmu.get_boolean(&[var.vr], &mut v).map_err(fail)?;
                f64::from(u8::from(v[0] != 0))
            }
        })
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        self.inner
            .get_real(vrs, values)
            .map(drop)
            .map_err(|e| fmi_error(&self.name, "fmi2GetReal", e))
    }

    pub fn step(&mut self, t0: f64, h: f64) -> Result<()> {
        self.inner
            .do_step(t0, h, true)
            .map(drop)
            .map_err(|e| fmi_error(&self.name, &format!("fmi2DoStep at t = {t0} s"), e))
    }

    pub fn terminate(&mut self) -> Result<()> {
        self.inner
            .terminate()
            .map(drop)
            .map_err(|e| fmi_error(&self.name, "fmi2Terminate", e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_ends_at_the_last_whole_step_not_after_its_stop_time() {
        assert_eq!(steps(40.0, 0.01), 4000);
        assert_eq!(steps(0.3, 0.1), 3);
        assert_eq!(steps(10.0, 0.0137), 729);
        assert_eq!(steps(1.0, 0.0137), 72);
        assert_eq!(steps(0.5, 0.3), 1);
    }

    #[test]
    fn a_schedule_is_linear_between_its_points_and_held_beyond_them() {
        let s = Schedule {
            name: "V".into(),
            points: vec![(2.0, 8.0), (4.0, 12.0), (10.0, 0.0)],
        };
        s.check().unwrap();
        let at: Vec<f64> = [0.0, 2.0, 3.0, 4.0, 7.0, 10.0, 99.0]
            .iter()
            .map(|t| s.at(*t))
            .collect();
        assert_eq!(at, [8.0, 8.0, 10.0, 12.0, 6.0, 0.0, 0.0]);
        let backwards = Schedule {
            points: vec![(1.0, 0.0), (1.0, 1.0)],
            ..s.clone()
        };
        assert!(backwards.check().is_err());
        let nan = Schedule {
            points: vec![(0.0, f64::NAN)],
            ..s
        };
        assert!(nan.check().is_err());
    }
}
