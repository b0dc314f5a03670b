//! FMI 2.0 and FMI 3.0, each Co-Simulation and Model Exchange, written once
//! for any model that implements [`Model`]. A model hands over a variable table (declared
//! with [`variables!`], one row per variable) and a way to step; this crate
//! provides the state machines, the checks, FMU states, the model
//! description, and (through [`export_fmi2!`]) the C symbols. A table with
//! derivative rows (continuous states) makes the FMU Model Exchange too: the
//! importer's solver integrates the states the rows name. The two versions
//! ([`fmi2`], [`fmi3`]) share the core: the table, the state machines, the
//! instance (which keeps the model's time) and the saved state.
//!
//! A model crate becomes an FMU in three lines:
//!
//! ```ignore
//! // Cargo.toml: crate-type = ["cdylib", "rlib"], and features `export = []`
//! // (FMI 2.0) and `export-fmi3 = []` (FMI 3.0).
//! fmu_export::export_fmi2!(MyModel);
//! fmu_export::export_fmi3!(MyModel);
//! ```
//!
//! The symbols are compiled only with the model crate's `export` (or
//! `export-fmi3`) feature, which `cargo xtask bundle` turns on for the one
//! FMU it builds. Without it the crate is a plain library, so that one
//! binary (a test, the xtask) can link the tables of several models without
//! their C symbols clashing, and one library holds one version's symbols.

#![deny(unsafe_code)]

// The C boundary both versions share: with `fmi2::ffi` and `fmi3::ffi`,
// the only place in the crate where `unsafe` is allowed.
#[allow(unsafe_code)]
mod boundary;
mod description;
pub mod fmi2;
pub mod fmi3;
pub mod si;
mod signature;
mod slave;
mod snapshot;
mod states;
mod table;
#[doc(hidden)]
pub mod variables;

pub use description::start_value;
#[doc(hidden)]
pub use signature::{Param, Returns};
pub use slave::{Category, Fail, Failed, LogRecord, Slave};
pub use snapshot::Snapshot;
pub use states::{Call, Interface, Mode, Version};
pub use table::{Table, VR_LIMIT};

/// The FMI 2.0 C types, for the code [`export_fmi2!`] writes.
#[doc(hidden)]
pub use fmi_sys::fmi2 as sys;
/// The FMI 3.0 C types, for the code [`export_fmi3!`] writes.
#[doc(hidden)]
pub use fmi_sys::fmi3 as sys3;

/// The steps a model can take: a master's step outside them is refused, so
/// that no call returns OK without progress or runs without end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimits {
    /// The shortest step that moves the model; time must resolve it.
    pub resolution: f64,
    /// The longest step one call may take, which bounds its work.
    pub longest: f64,
}

impl StepLimits {
    /// Whether time `t` resolves this model's steps: adding `resolution`
    /// to it changes it by that much, within a quarter.
    pub fn resolves(&self, t: f64) -> bool {
        (((t + self.resolution) - t) - self.resolution).abs() <= 0.25 * self.resolution
    }
}

/// What an FMI variable is to the importer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Fixed before the run (variability `fixed`, initial `exact`).
    Parameter,
    /// Continuous input, held over a communication step.
    Input,
    /// Continuous output, calculated from the model.
    Output,
    /// Calculated, not an output: a continuous state or a derivative that
    /// only Model Exchange needs to name.
    Local,
}

/// How to read and write a variable of model `M`.
pub enum Access<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    },
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
}

/// The value types of the getters and setters, which each version of the
/// standard names in its own words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
    String,
}

impl ValueType {
    /// The type's name in `version`'s model description and functions.
    pub fn name_in(self, version: Version) -> &'static str {
        match (self, version) {
            (ValueType::Real, Version::Fmi2) => "Real",
            (ValueType::Real, Version::Fmi3) => "Float64",
            (ValueType::Integer, Version::Fmi2) => "Integer",
            (ValueType::Integer, Version::Fmi3) => "Int32",
            (ValueType::Boolean, _) => "Boolean",
            (ValueType::String, _) => "String",
        }
    }
}

impl<M> Access<M> {
    pub fn value_type(&self) -> ValueType {
        match self {
            Access::Real { .. } => ValueType::Real,
            Access::Integer { .. } => ValueType::Integer,
            Access::Boolean { .. } => ValueType::Boolean,
        }
    }

    /// The type name in `version`'s model description.
    pub fn type_name_in(&self, version: Version) -> &'static str {
        self.value_type().name_in(version)
    }
}

/// One row of a model's variable table: the single source of truth for the
/// name, value reference, unit, range and (through the getter of a fresh
/// model) the start value.
pub struct Variable<M> {
    pub name: &'static str,
    pub vr: u32,
    pub causality: Causality,
    /// Unit name from [`ModelInfo::units`]; empty for Integer and Boolean.
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The value reference of the continuous state this variable is the
    /// time derivative of: a derivative row, which makes the state one of
    /// Model Exchange's, in the order of the derivative rows.
    pub derivative: Option<u32>,
    pub description: &'static str,
    pub access: Access<M>,
}

impl<M> Variable<M> {
    /// A variable without a unit or range: see the builder methods, which
    /// are the keys of a [`variables!`] row.
    pub const fn new(
        name: &'static str,
        vr: u32,
        causality: Causality,
        description: &'static str,
        access: Access<M>,
    ) -> Self {
        Variable {
            name,
            vr,
            causality,
            unit: "",
            min: None,
            max: None,
            derivative: None,
            description,
            access,
        }
    }

    /// The unit, one of the model's [`ModelInfo::units`].
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = unit;
        self
    }

    /// The least value the importer may set; checked on every set.
    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// The greatest value the importer may set; checked on every set.
    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// This variable is the time derivative of the state at value
    /// reference `state`.
    pub const fn derivative(mut self, state: u32) -> Self {
        self.derivative = Some(state);
        self
    }

    pub fn is_settable(&self) -> bool {
        match self.access {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
        }
    }

    /// The value as a number, whatever its type (a Boolean is 0 or 1).
    pub fn get_f64(&self, model: &M) -> f64 {
        match self.access {
            Access::Real { get, .. } => get(model),
            Access::Integer { get, .. } => get(model) as f64,
            Access::Boolean { get, .. } => f64::from(u8::from(get(model))),
        }
    }
}

/// An SI unit and its exponents of the base units (`kg`, `m`, `s`, `rad`...).
pub struct Unit {
    pub name: &'static str,
    pub base: &'static [(&'static str, i32)],
}

/// What the model description says about the model as a whole.
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    /// What the model logs in the category `logEvents`.
    pub events: &'static str,
    pub units: &'static [Unit],
    /// Start, stop and step of the default experiment, s.
    pub default_experiment: (f64, f64, f64),
}

/// A model's FMI variables: what [`variables!`] declares.
pub trait Variables: Sized + 'static {
    /// The variable table.
    fn variables() -> &'static [Variable<Self>];

    /// The first output in table order that is not a finite number, with
    /// its value: a step or a set that leaves one is undone. It runs after
    /// every step, so [`variables!`] first tests its output rows in one
    /// branch; this default reads each output through the table.
    fn non_finite_output(&self) -> Option<(&'static str, f64)> {
        variables::first_non_finite_output(self)
    }
}

/// A model that can be exported as an FMI 2.0 Co-Simulation FMU and, if its
/// table has derivative rows, as a Model Exchange one. The glue keeps the
/// time: it passes it to every step and tells the model whenever it moves
/// otherwise, so that a model needs no clock of its own.
pub trait Model: Variables + Clone + Default + Send {
    const INFO: ModelInfo;

    /// Checks the parameters before the run (fmi2ExitInitializationMode).
    /// The default: any values in the table's ranges will do.
    fn validate(&self) -> Result<(), String> {
        Ok(())
    }

    /// Starts the run once [`Model::validate`] passed
    /// (fmi2ExitInitializationMode), at the time last set: what the start
    /// values fix for the run. Not called when an FMU state is restored,
    /// which holds it. An error refuses fmi2ExitInitializationMode, the
    /// parameters left to change.
    fn start(&mut self) -> Result<(), String> {
        Ok(())
    }

    /// What one `do_step` can do with the parameters as they are.
    fn step_limits(&self) -> StepLimits;

    /// Advances from `time` by `h`; `event` is told of every time event
    /// passed.
    fn do_step(&mut self, time: f64, h: f64, event: &mut dyn FnMut(String)) -> Result<(), String>;

    /// The time moved other than by a step: to the start
    /// (fmi2EnterInitializationMode), back to a step's start when it broke,
    /// to a restored FMU state's, or to where the importer's solver is
    /// (Model Exchange). A model whose outputs depend on the time keeps it;
    /// the default is a model whose outputs do not.
    fn set_time(&mut self, _time: f64) {}

    /// Model Exchange: sets the continuous states, in the order of the
    /// table's derivative rows (the state rows' getters read them back).
    /// The default is a model without continuous states.
    fn set_continuous_states(&mut self, states: &[f64]) -> Result<(), String> {
        match states {
            [] => Ok(()),
            _ => Err("the model has no continuous states".into()),
        }
    }

    /// Model Exchange: the earliest time event the model has not taken in
    /// [`Model::update_discrete_states`], if any; it may lie before the
    /// time, if the solver passed it, and then an event is due.
    fn next_time_event(&self) -> Option<f64> {
        None
    }

    /// Model Exchange, in event mode: takes every time event reached at the
    /// time last set; `event` is told of each.
    fn update_discrete_states(&mut self, _event: &mut dyn FnMut(String)) {}

    /// Appends to `into` the state that no variable exposes (integrator
    /// states, say): with the settable variables and the time, all that
    /// the model is. An FMU state is serialized as the three; a step, an
    /// event or a new time or state that breaks, which sets no variable,
    /// is put back with this and the time alone. The default is a model
    /// whose variables are all its state.
    fn hidden_state(&self, _into: &mut Vec<f64>) {}

    /// Restores what [`Model::hidden_state`] gave.
    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        match values {
            [] => Ok(()),
            _ => Err(format!("expected no hidden state, got {values:?}")),
        }
    }
}
