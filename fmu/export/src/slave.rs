//! One FMU instance in safe Rust, Co-Simulation or Model Exchange. Each
//! method is one FMI function, checked against the state tables
//! ([`Call::allowed_in`]); a refused call changes nothing, so the
//! instance stays usable, while a failure inside the model moves it to the
//! error state, from which only fmi2Reset, fmi2SetFMUstate, the getters and
//! fmi2FreeInstance lead on.

use super::states::mode_name;
use super::{
    Access, Call, Causality, Interface, Mode, Model, Snapshot, Table, ValueType, Variable, Version,
};

/// Why a call returned fmi2Error.
#[derive(Clone, Debug, PartialEq)]
pub enum Fail {
    /// The call was not carried out; the instance is as it was.
    Refused(String),
    /// The model failed; the instance is now in [`Mode::Error`].
    Broken(String),
}

impl Fail {
    pub fn message(&self) -> &str {
        match self {
            Fail::Refused(m) | Fail::Broken(m) => m,
        }
    }
}

/// The call returned fmi2Error; its reason went to the log.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Failed;

/// The log categories of the model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Time events of the model ([`crate::ModelInfo::events`]).
    Events,
    /// Every call that returned fmi2Error, with the reason.
    StatusError,
    /// Every FMI function call.
    Calls,
}

impl Category {
    pub const ALL: [Category; 3] = [Category::Events, Category::StatusError, Category::Calls];

    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusError => "logStatusError",
            Category::Calls => "logCalls",
        }
    }

    /// What the category holds, in `version`'s words.
    pub fn description<M: Model>(self, version: Version) -> String {
        match self {
            Category::Events => M::INFO.events.to_string(),
            Category::StatusError => format!("Why a call returned {}", version.error_status()),
            Category::Calls => "Every FMI function call".to_string(),
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// A message waiting to be sent through the importer's logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    pub error: bool,
    pub category: Category,
    pub message: String,
}

/// One FMU instance.
pub struct Slave<M: Model> {
    model: M,
    interface: Interface,
    version: Version,
    mode: Mode,
    /// The time, which the glue keeps for the model: set at the start and
    /// by Model Exchange's solver, moved by each step that succeeds.
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// Model Exchange: the time of the last accepted point (an event or a
    /// completed integrator step), before which the solver cannot go back.
    accepted: f64,
    table: Table<M>,
    logging: [bool; Category::ALL.len()],
    log: Vec<LogRecord>,
    /// The model's hidden state before the change under way, to put back
    /// if it breaks; kept between changes so that a step allocates nothing.
    saved: Vec<f64>,
}

impl<M: Model> Slave<M> {
    /// A fresh Co-Simulation instance; refused if the model's variable
    /// table is not sound (see [`Table::new`]).
    pub fn new(logging_on: bool) -> Result<Self, String> {
        Self::instantiate(Interface::CoSimulation, logging_on)
    }

    /// A fresh instance of `interface`; Model Exchange is refused for a
    /// model without continuous states.
    pub fn instantiate(interface: Interface, logging_on: bool) -> Result<Self, String> {
        Self::instantiate_in(Version::Fmi2, interface, logging_on)
    }

    /// A fresh instance of `interface` that keeps `version`'s state tables.
    pub fn instantiate_in(
        version: Version,
        interface: Interface,
        logging_on: bool,
    ) -> Result<Self, String> {
        let table = Table::new()?;
        if interface == Interface::ModelExchange && table.states().is_empty() {
            return Err("the model has no continuous states: it is Co-Simulation only".into());
        }
        let mut logging = [logging_on; Category::ALL.len()];
        logging[Category::StatusError.index()] = true;
        Ok(Slave {
            model: M::default(),
            interface,
            version,
            mode: Mode::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            accepted: 0.0,
            table,
            logging,
            log: Vec::new(),
            saved: Vec::new(),
        })
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The time the instance is at.
    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    /// The checked variable table the instance serves.
    pub fn table(&self) -> &Table<M> {
        &self.table
    }

    /// Whether anything was logged since the last drain.
    pub fn has_log(&self) -> bool {
        !self.log.is_empty()
    }

    /// Takes the messages logged since the last call, enabled categories only.
    pub fn drain_log(&mut self) -> Vec<LogRecord> {
        std::mem::take(&mut self.log)
    }

    pub fn is_logging(&self, category: Category) -> bool {
        self.logging[category.index()]
    }

    /// Logs `message` if its category is enabled.
    pub fn note(&mut self, category: Category, error: bool, message: String) {
        if self.is_logging(category) {
            self.log.push(LogRecord {
                error,
                category,
                message,
            });
        }
    }

    /// Turns a result into a status: logs the reason of a failure and, for a
    /// model failure, enters the error state.
    pub fn finish<T>(&mut self, function: &str, result: Result<T, Fail>) -> Result<T, Failed> {
        match result {
            Ok(v) => Ok(v),
            Err(fail) => {
                if let Fail::Broken(_) = fail {
                    self.mode = Mode::Error;
                }
                self.note(
                    Category::StatusError,
                    true,
                    format!("{function}: {}", fail.message()),
                );
                Err(Failed)
            }
        }
    }

    /// Refuses `call` unless it is of this instance's interface and the
    /// state table allows it in the current state.
    pub fn require(&self, call: Call) -> Result<(), Fail> {
        if let Some(interface) = call.interface()
            && interface != self.interface
        {
            return Err(Fail::Refused(format!(
                "a {} function, and this is a {} instance",
                interface.name(),
                self.interface.name()
            )));
        }
        if call.allowed_in(self.version).contains(&self.mode) {
            Ok(())
        } else {
            Err(Fail::Refused(format!(
                "not allowed in {}",
                mode_name(self.mode)
            )))
        }
    }

    /// For a function the model does not provide: refused for the state
    /// where the state table forbids the call, else with `why`.
    pub fn unsupported(&self, call: Call, why: &str) -> Result<(), Fail> {
        self.require(call)?;
        Err(Fail::Refused(why.to_string()))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), Fail> {
        self.require(Call::SetDebugLogging)?;
        if categories.is_empty() {
            self.logging = [on; Category::ALL.len()];
            return Ok(());
        }
        let mut chosen = Vec::with_capacity(categories.len());
        for name in categories {
            match Category::ALL.iter().find(|c| c.name() == *name) {
                Some(c) => chosen.push(*c),
                None => {
                    let known: Vec<_> = Category::ALL.iter().map(|c| c.name()).collect();
                    return Err(Fail::Refused(format!(
                        "unknown log category '{name}' (known: {})",
                        known.join(", ")
                    )));
                }
            }
        }
        for c in chosen {
            self.logging[c.index()] = on;
        }
        Ok(())
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), Fail> {
        self.require(Call::SetupExperiment)?;
        if !start.is_finite() {
            return Err(Fail::Refused(format!(
                "startTime must be finite, got {start}"
            )));
        }
        if let Some(stop) = stop
            && (stop.is_nan() || stop < start)
        {
            return Err(Fail::Refused(format!(
                "stopTime {stop} must not be before startTime {start}"
            )));
        }
        self.start_time = start;
        self.stop_time = stop;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Fail> {
        self.require(Call::EnterInitializationMode)?;
        // Outputs can be read from here on: none may be non-finite.
        let start = self.start_time;
        self.change_or_undo(
            start,
            |model| {
                model.set_time(start);
                Ok(())
            },
            |name, value, _| {
                format!(
                    "startTime {} s makes the output {name} {value}",
                    show(start)
                )
            },
        )
        .map_err(Fail::Refused)?;
        self.accepted = start;
        self.mode = Mode::Initialization;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Fail> {
        self.require(Call::ExitInitializationMode)?;
        self.model
            .validate()
            .map_err(|e| Fail::Refused(format!("invalid parameters: {e}")))?;
        let limits = self.model.step_limits();
        if !limits.resolves(self.start_time) {
            return Err(Fail::Refused(format!(
                "startTime {} s cannot resolve the model's {} s steps in double precision",
                self.start_time, limits.resolution
            )));
        }
        self.model
            .start()
            .map_err(|e| Fail::Refused(format!("cannot start: {e}")))?;
        self.accepted = self.time;
        self.mode = match self.interface {
            Interface::CoSimulation => Mode::StepComplete,
            // The importer's event iteration at the start comes next.
            Interface::ModelExchange => Mode::EventMode,
        };
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), Fail> {
        self.require(Call::Terminate)?;
        self.mode = Mode::Terminated;
        Ok(())
    }

    /// Back to the state right after fmi2Instantiate; log settings stay.
    pub fn reset(&mut self) -> Result<(), Fail> {
        self.require(Call::Reset)?;
        self.model = M::default();
        self.mode = Mode::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.accepted = 0.0;
        Ok(())
    }

    fn lookup(&self, vr: u32) -> Result<&'static Variable<M>, Fail> {
        self.table
            .get(vr)
            .ok_or_else(|| Fail::Refused(format!("unknown value reference {vr}")))
    }

    /// Reads each of `vrs` into `values` through `read`, which picks the
    /// getter of the asked type or returns `None` for another type.
    fn get<T>(
        &self,
        call: Call,
        vrs: &[u32],
        values: &mut [T],
        read: impl Fn(&Access<M>, &M) -> Option<T>,
    ) -> Result<(), Fail> {
        self.require(call)?;
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let access = &self.lookup(*vr)?.access;
            *value = read(access, &self.model)
                .ok_or_else(|| wrong_type(*vr, access, call, self.version))?;
        }
        Ok(())
    }

    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Result<(), Fail> {
        self.get(Call::GetReal, vrs, values, |a, m| match a {
            Access::Real { get, .. } => Some(get(m)),
            _ => None,
        })
    }

    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Result<(), Fail> {
        self.get(Call::GetInteger, vrs, values, |a, m| match a {
            Access::Integer { get, .. } => Some(get(m)),
            _ => None,
        })
    }

    pub fn get_boolean(&self, vrs: &[u32], values: &mut [bool]) -> Result<(), Fail> {
        self.get(Call::GetBoolean, vrs, values, |a, m| match a {
            Access::Boolean { get, .. } => Some(get(m)),
            _ => None,
        })
    }

    /// A getter or setter of `asked`, a type no variable of the model has
    /// (String, and FMI 3.0's Float32, Int8, ...): allowed in the states of
    /// `row`, and any value reference is of another type or unknown.
    pub fn none_of_type(&self, row: Call, asked: &str, vrs: &[u32]) -> Result<(), Fail> {
        self.require(row)?;
        match vrs.first() {
            Some(vr) => Err(wrong_type_named(
                *vr,
                &self.lookup(*vr)?.access,
                asked,
                self.version,
            )),
            None => Ok(()),
        }
    }

    /// Checks that `var` may be set now to `value`.
    fn check_set(&self, var: &Variable<M>, value: f64) -> Result<(), Fail> {
        let name = var.name;
        let allowed = match var.causality {
            Causality::Output => {
                return Err(Fail::Refused(format!(
                    "{name} is an output and cannot be set"
                )));
            }
            Causality::Local => {
                return Err(Fail::Refused(format!(
                    "{name} is calculated and cannot be set"
                )));
            }
            Causality::Parameter => &[Mode::Instantiated, Mode::Initialization][..],
            Causality::Input => &[
                Mode::Instantiated,
                Mode::Initialization,
                Mode::StepComplete,
                Mode::EventMode,
                Mode::ContinuousTimeMode,
            ][..],
        };
        if !allowed.contains(&self.mode) {
            return Err(Fail::Refused(match var.causality {
                Causality::Parameter => format!(
                    "{name} is a fixed parameter: set it before {}ExitInitializationMode (now in {})",
                    match self.version {
                        Version::Fmi2 => "fmi2",
                        Version::Fmi3 => "fmi3",
                    },
                    mode_name(self.mode)
                ),
                _ => format!("{name} cannot be set in {}", mode_name(self.mode)),
            }));
        }
        check_value(var, value)
    }

    /// Sets all of `vrs` to `values` or, if any is refused, none; `setter`
    /// picks the setter of the asked type, `None` for another type.
    fn set<T: Copy>(
        &mut self,
        call: Call,
        vrs: &[u32],
        values: &[T],
        as_f64: impl Fn(T) -> f64,
        setter: impl Fn(&Access<M>) -> Option<Option<fn(&mut M, T)>>,
    ) -> Result<(), Fail> {
        self.require(call)?;
        let mut setters = Vec::with_capacity(vrs.len());
        for (vr, value) in vrs.iter().zip(values) {
            let var = self.lookup(*vr)?;
            let set = setter(&var.access)
                .ok_or_else(|| wrong_type(*vr, &var.access, call, self.version))?;
            self.check_set(var, as_f64(*value))?;
            setters.push((
                set.expect("the table gives settable causalities a setter"),
                *value,
            ));
        }
        self.apply(|model| {
            for (set, value) in setters {
                set(model, value);
            }
        })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Fail> {
        self.set(
            Call::SetReal,
            vrs,
            values,
            |v| v,
            |a| match a {
                Access::Real { set, .. } => Some(*set),
                _ => None,
            },
        )
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Fail> {
        self.set(Call::SetInteger, vrs, values, f64::from, |a| match a {
            Access::Integer { set, .. } => Some(*set),
            _ => None,
        })
    }

    /// Sets Booleans as C passes them. Any value but the standard's false
    /// (0) and true (1) is refused by name rather than read as true, so
    /// that a master's garbled buffer shows.
    pub fn set_c_boolean<T: Copy + Into<i64>>(
        &mut self,
        vrs: &[u32],
        values: &[T],
    ) -> Result<(), Fail> {
        self.require(Call::SetBoolean)?;
        let mut booleans = Vec::with_capacity(values.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            booleans.push(match value.into() {
                0 => false,
                1 => true,
                other => {
                    let name = self.lookup(vr)?.name;
                    return Err(Fail::Refused(format!(
                        "{name} = {other}: a Boolean is 0 (false) or 1 (true)"
                    )));
                }
            });
        }
        self.set_boolean(vrs, &booleans)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Fail> {
        self.set(
            Call::SetBoolean,
            vrs,
            values,
            |v| f64::from(u8::from(v)),
            |a| match a {
                Access::Boolean { set, .. } => Some(*set),
                _ => None,
            },
        )
    }

    /// Applies checked values; where outputs can be read, a value that makes
    /// one of them non-finite is refused and the model left as it was.
    fn apply(&mut self, set: impl FnOnce(&mut M)) -> Result<(), Fail> {
        if !Call::GetReal.allowed_in(self.version).contains(&self.mode) {
            set(&mut self.model);
            return Ok(());
        }
        // A set changes variables, which the hidden state does not hold:
        // the whole model is kept to put back.
        let before = self.model.clone();
        let result = self.changed(
            self.time,
            |model| {
                set(model);
                Ok(())
            },
            |name, value, _| format!("the values set would make the output {name} {value}"),
        );
        if result.is_err() {
            self.model = before;
        }
        result.map_err(Fail::Refused)
    }

    /// Runs `change`, which sets no variable and takes the model to time
    /// `to`; if it breaks (see [`Slave::changed`]), the model's hidden state
    /// and time are put back, and with them the model as it was.
    fn change_or_undo(
        &mut self,
        to: f64,
        change: impl FnOnce(&mut M) -> Result<(), String>,
        non_finite: impl FnOnce(&str, f64, f64) -> String,
    ) -> Result<(), String> {
        let mut saved = std::mem::take(&mut self.saved);
        saved.clear();
        self.model.hidden_state(&mut saved);
        let result = self.changed(to, change, non_finite);
        let restored = match &result {
            Err(why) => {
                let back = self.model.set_hidden_state(&saved);
                self.model.set_time(self.time);
                back.map_err(|e| {
                    format!("{why}; and the model refused its own hidden state back: {e}")
                })
            }
            Ok(()) => {
                self.time = to;
                Ok(())
            }
        };
        self.saved = saved;
        restored.and(result)
    }

    /// Runs `change` on the model, which takes it to time `to`: its error,
    /// or an output it left non-finite (`name`, `value`, at `to`: described
    /// by `non_finite`), is the reason it broke.
    fn changed(
        &mut self,
        to: f64,
        change: impl FnOnce(&mut M) -> Result<(), String>,
        non_finite: impl FnOnce(&str, f64, f64) -> String,
    ) -> Result<(), String> {
        change(&mut self.model)?;
        match self.model.non_finite_output() {
            Some((name, value)) => Err(non_finite(name, value, to)),
            None => Ok(()),
        }
    }

    pub fn do_step(&mut self, communication_point: f64, h: f64) -> Result<(), Fail> {
        self.require(Call::DoStep)?;
        if !h.is_finite() || h <= 0.0 {
            return Err(Fail::Refused(format!(
                "communicationStepSize must be finite and > 0, got {h}"
            )));
        }
        let now = self.time;
        let tolerance = 1e-9 * now.abs().max(1.0);
        let gap = (communication_point - now).abs();
        if gap.is_nan() || gap > tolerance {
            return Err(Fail::Refused(format!(
                "currentCommunicationPoint {communication_point} is not the FMU's time {now}"
            )));
        }
        if let Some(stop) = self.stop_time
            && communication_point + h > stop + tolerance
        {
            return Err(Fail::Refused(format!(
                "a step to {} would pass stopTime {stop}",
                communication_point + h
            )));
        }
        let limits = self.model.step_limits();
        if h > limits.longest {
            return Err(Fail::Refused(format!(
                "communicationStepSize {h:e} s is more than one call takes ({} s at most)",
                limits.longest
            )));
        }
        if h < limits.resolution || !limits.resolves(now) || (now + h) - now < 0.75 * h {
            return Err(Fail::Refused(format!(
                "communicationStepSize {h:e} s cannot advance time {now} s (the model resolves {} s)",
                limits.resolution
            )));
        }
        // A step that breaks leaves the model as it was before it: what can
        // be read back, and the last successful time, are the step's start.
        let mut events = Vec::new();
        let result = self.change_or_undo(
            now + h,
            |model| model.do_step(now, h, &mut |e| events.push(e)),
            |name, value, time| {
                format!("the output {name} became non-finite ({value}) at t = {time} s")
            },
        );
        for e in events {
            self.note(Category::Events, false, e);
        }
        result.map_err(Fail::Broken)
    }

    pub fn last_successful_time(&self) -> Result<f64, Fail> {
        self.require(Call::GetRealStatus)?;
        Ok(self.time)
    }

    pub fn get_state(&self) -> Result<Snapshot<M>, Fail> {
        self.require(Call::GetFMUstate)?;
        Ok(Snapshot {
            model: self.model.clone(),
            mode: self.mode,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            accepted: self.accepted,
        })
    }

    pub fn set_state(&mut self, snapshot: &Snapshot<M>) -> Result<(), Fail> {
        self.require(Call::SetFMUstate)?;
        if let Some(other) = snapshot.mode.interface()
            && other != self.interface
        {
            return Err(Fail::Refused(format!(
                "the state was saved by a {} instance, and this is a {} one",
                other.name(),
                self.interface.name()
            )));
        }
        self.model = snapshot.model.clone();
        self.mode = snapshot.mode;
        self.time = snapshot.time;
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.accepted = snapshot.accepted;
        Ok(())
    }

    /// Model Exchange's state vector has this many numbers; refuses another.
    fn check_states(&self, call: Call, n: usize) -> Result<(), Fail> {
        self.require(call)?;
        let states = self.table.states().len();
        if n == states {
            Ok(())
        } else {
            Err(Fail::Refused(format!(
                "nx = {n}, and the model has {states} continuous states"
            )))
        }
    }

    pub fn enter_event_mode(&mut self) -> Result<(), Fail> {
        self.require(Call::EnterEventMode)?;
        self.mode = Mode::EventMode;
        Ok(())
    }

    /// Takes the time events reached at the model's time; returns the next
    /// one, if any. The model's discrete states settle in one call, and no
    /// continuous state jumps.
    pub fn new_discrete_states(&mut self) -> Result<Option<f64>, Fail> {
        self.require(Call::NewDiscreteStates)?;
        let mut events = Vec::new();
        let result = self.change_or_undo(
            self.time,
            |model| {
                model.update_discrete_states(&mut |e| events.push(e));
                Ok(())
            },
            |name, value, time| format!("the event at t = {time} s made the output {name} {value}"),
        );
        for e in events {
            self.note(Category::Events, false, e);
        }
        result.map_err(Fail::Broken)?;
        self.accepted = self.time;
        Ok(self.model.next_time_event())
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result<(), Fail> {
        self.require(Call::EnterContinuousTimeMode)?;
        self.mode = Mode::ContinuousTimeMode;
        Ok(())
    }

    /// Accepts the point the solver reached; returns whether a time event
    /// is due there (one the solver reached or passed), so that the
    /// importer enters event mode.
    pub fn completed_integrator_step(&mut self) -> Result<bool, Fail> {
        self.require(Call::CompletedIntegratorStep)?;
        let now = self.time;
        self.accepted = now;
        let resolution = self.model.step_limits().resolution;
        Ok(self
            .model
            .next_time_event()
            .is_some_and(|e| e <= now + resolution))
    }

    /// The solver's time: finite, and not before the last accepted point.
    pub fn set_time(&mut self, time: f64) -> Result<(), Fail> {
        self.require(Call::SetTime)?;
        if !time.is_finite() {
            return Err(Fail::Refused(format!(
                "time must be finite, got {}",
                show(time)
            )));
        }
        let accepted = self.accepted;
        if time < accepted - self.model.step_limits().resolution {
            return Err(Fail::Refused(format!(
                "time {} s is before {} s, the last accepted point (an event or fmi2CompletedIntegratorStep)",
                show(time),
                show(accepted)
            )));
        }
        self.change_or_undo(
            time,
            |model| {
                model.set_time(time);
                Ok(())
            },
            |name, value, _| format!("time {} s makes the output {name} {value}", show(time)),
        )
        .map_err(Fail::Refused)
    }

    /// Sets all states or, if any is not finite or makes an output so,
    /// none.
    pub fn set_continuous_states(&mut self, states: &[f64]) -> Result<(), Fail> {
        self.check_states(Call::SetContinuousStates, states.len())?;
        let named = self.table.states().iter().zip(states);
        if let Some(((state, _), value)) = named.clone().find(|(_, x)| !x.is_finite()) {
            return Err(Fail::Refused(format!(
                "the state {} must be finite, got {}",
                state.name,
                show(*value)
            )));
        }
        self.change_or_undo(
            self.time,
            |model| model.set_continuous_states(states),
            |name, value, _| format!("the states set would make the output {name} {value}"),
        )
        .map_err(Fail::Refused)
    }

    pub fn get_continuous_states(&self, states: &mut [f64]) -> Result<(), Fail> {
        self.check_states(Call::GetContinuousStates, states.len())?;
        for ((state, _), x) in self.table.states().iter().zip(states) {
            *x = state.get_f64(&self.model);
        }
        Ok(())
    }

    pub fn get_derivatives(&self, derivatives: &mut [f64]) -> Result<(), Fail> {
        self.check_states(Call::GetDerivatives, derivatives.len())?;
        for ((_, derivative), dx) in self.table.states().iter().zip(derivatives) {
            *dx = derivative.get_f64(&self.model);
        }
        Ok(())
    }

    /// Every state's nominal is 1: the model gives the solver no scale.
    pub fn get_nominals(&self, nominals: &mut [f64]) -> Result<(), Fail> {
        self.check_states(Call::GetNominalsOfContinuousStates, nominals.len())?;
        nominals.fill(1.0);
        Ok(())
    }

    /// The model has no state events, so no event indicators.
    pub fn get_event_indicators(&self, n: usize) -> Result<(), Fail> {
        self.require(Call::GetEventIndicators)?;
        if n == 0 {
            Ok(())
        } else {
            Err(Fail::Refused(format!(
                "ni = {n}, and the model has no event indicators"
            )))
        }
    }
}

/// A number as a reader wants it: 1e308, not 309 digits.
fn show(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e15 || x.abs() < 1e-4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A value fits a variable: finite and within its range.
pub(crate) fn check_value<M>(var: &Variable<M>, value: f64) -> Result<(), Fail> {
    let (name, shown) = (var.name, show(value));
    if !value.is_finite() {
        return Err(Fail::Refused(format!("{name} must be finite, got {shown}")));
    }
    if let Some(min) = var.min
        && value < min
    {
        return Err(Fail::Refused(format!(
            "{name} = {shown} is below its minimum {}",
            show(min)
        )));
    }
    if let Some(max) = var.max
        && value > max
    {
        return Err(Fail::Refused(format!(
            "{name} = {shown} is above its maximum {}",
            show(max)
        )));
    }
    Ok(())
}

/// `call` asked for a type that variable `vr` is not, both named in
/// `version`'s words.
fn wrong_type<M>(vr: u32, is: &Access<M>, call: Call, version: Version) -> Fail {
    let asked = match call {
        Call::GetReal | Call::SetReal => ValueType::Real,
        Call::GetInteger | Call::SetInteger => ValueType::Integer,
        Call::GetBoolean | Call::SetBoolean => ValueType::Boolean,
        _ => ValueType::String,
    };
    wrong_type_named(vr, is, asked.name_in(version), version)
}

fn wrong_type_named<M>(vr: u32, is: &Access<M>, asked: &str, version: Version) -> Fail {
    Fail::Refused(format!(
        "value reference {vr} is {}, not {asked}",
        is.type_name_in(version)
    ))
}
