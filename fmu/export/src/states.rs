//! The standard's states of an instance and the calls each allows: the
//! state tables of FMI 2.0 (sections 3.2.3 and 4.2.4) and where FMI 3.0's
//! differ, in one place, with the functions' names in both versions.

/// The interface an instance was made for (fmi2Instantiate's fmuType).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    /// The FMU steps itself (fmi2DoStep).
    CoSimulation,
    /// The importer's solver integrates the FMU's continuous states.
    ModelExchange,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}

/// The version of the standard an instance was made by, whose state tables
/// it keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub fn name(self) -> &'static str {
        match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        }
    }

    /// The name of its error status, as its logs and descriptions say it.
    pub fn error_status(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2Error",
            Version::Fmi3 => "fmi3Error",
        }
    }
}

/// The standard's states of a Co-Simulation slave and a Model Exchange
/// model; an instance is only ever in those of its interface and the
/// shared ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    Initialization,
    /// Co-Simulation: between steps.
    StepComplete,
    Terminated,
    Error,
    /// Model Exchange: discrete states may change, time stands still.
    EventMode,
    /// Model Exchange: the solver integrates; discrete states are frozen.
    ContinuousTimeMode,
}

impl Mode {
    pub const ALL: [Mode; 7] = [
        Mode::Instantiated,
        Mode::Initialization,
        Mode::StepComplete,
        Mode::Terminated,
        Mode::Error,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
    ];
    /// The modes whose state can be saved and restored: an instance in the
    /// error state has none worth keeping.
    pub const SAVED: [Mode; 6] = [
        Mode::Instantiated,
        Mode::Initialization,
        Mode::StepComplete,
        Mode::Terminated,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
    ];

    /// The interface this mode belongs to; `None`: both have it.
    pub fn interface(self) -> Option<Interface> {
        match self {
            Mode::StepComplete => Some(Interface::CoSimulation),
            Mode::EventMode | Mode::ContinuousTimeMode => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    /// The modes an instance of `interface` can be in.
    pub fn of(interface: Interface) -> impl Iterator<Item = Mode> {
        Mode::ALL
            .into_iter()
            .filter(move |m| m.interface().is_none_or(|i| i == interface))
    }
}

/// Every FMI 2.0 function that takes an instance, with the states it may be
/// called in: the standard's state tables (sections 3.2.3 and 4.2.4), in
/// one place. A slave never has a pending, failed or canceled step (it runs
/// no step asynchronously; a failed step is an error).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

use Mode::{
    ContinuousTimeMode, Error, EventMode, Initialization, Instantiated, StepComplete, Terminated,
};

impl Call {
    pub const ALL: [Call; 40] = [
        Call::SetDebugLogging,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::GetReal,
        Call::GetInteger,
        Call::GetBoolean,
        Call::GetString,
        Call::SetReal,
        Call::SetInteger,
        Call::SetBoolean,
        Call::SetString,
        Call::GetFMUstate,
        Call::SetFMUstate,
        Call::FreeFMUstate,
        Call::SerializedFMUstateSize,
        Call::SerializeFMUstate,
        Call::DeSerializeFMUstate,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
        Call::GetRealStatus,
        Call::GetIntegerStatus,
        Call::GetBooleanStatus,
        Call::GetStringStatus,
        Call::EnterEventMode,
        Call::NewDiscreteStates,
        Call::EnterContinuousTimeMode,
        Call::CompletedIntegratorStep,
        Call::SetTime,
        Call::SetContinuousStates,
        Call::GetDerivatives,
        Call::GetEventIndicators,
        Call::GetContinuousStates,
        Call::GetNominalsOfContinuousStates,
    ];

    /// The interface whose function this is; `None`: both have it.
    pub const fn interface(self) -> Option<Interface> {
        match self {
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => Some(Interface::CoSimulation),
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    /// The states this call is allowed in, of both interfaces: an instance
    /// is never in a state of the other's.
    pub const fn allowed(self) -> &'static [Mode] {
        const ANY: &[Mode] = &Mode::ALL;
        const READABLE: &[Mode] = &[
            Initialization,
            StepComplete,
            EventMode,
            ContinuousTimeMode,
            Terminated,
            Error,
        ];
        const AFTER_STEP: &[Mode] = &[StepComplete, Terminated, Error];
        match self {
            Call::SetDebugLogging | Call::Reset => ANY,
            Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
            Call::ExitInitializationMode => &[Initialization],
            Call::Terminate => &[StepComplete, EventMode, ContinuousTimeMode],
            Call::DoStep => &[StepComplete],
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => READABLE,
            Call::GetDirectionalDerivative => READABLE,
            // Continuous inputs (Real) only may change in continuous time.
            Call::SetReal => &[
                Instantiated,
                Initialization,
                StepComplete,
                EventMode,
                ContinuousTimeMode,
            ],
            Call::SetInteger | Call::SetBoolean | Call::SetString => {
                &[Instantiated, Initialization, StepComplete, EventMode]
            }
            Call::SetRealInputDerivatives => &[Instantiated, Initialization, StepComplete],
            // An instance in the error state has no state worth keeping.
            Call::GetFMUstate => &Mode::SAVED,
            Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => ANY,
            Call::GetRealOutputDerivatives => AFTER_STEP,
            // Only while a step is pending, which never happens here.
            Call::CancelStep => &[],
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => AFTER_STEP,
            Call::EnterEventMode => &[EventMode, ContinuousTimeMode],
            // In Event Mode only for an FMU without continuous states, which
            // no Model Exchange instance here is.
            Call::SetTime => &[ContinuousTimeMode],
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => &[EventMode],
            Call::CompletedIntegratorStep | Call::SetContinuousStates => &[ContinuousTimeMode],
            Call::GetEventIndicators | Call::GetContinuousStates | Call::GetDerivatives => &[
                Initialization,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
            Call::GetNominalsOfContinuousStates => &[
                Instantiated,
                Initialization,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
        }
    }

    /// The C function's name, as logged.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::SetTime => "fmi2SetTime",
            Call::SetContinuousStates => "fmi2SetContinuousStates",
            Call::GetDerivatives => "fmi2GetDerivatives",
            Call::GetEventIndicators => "fmi2GetEventIndicators",
            Call::GetContinuousStates => "fmi2GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }
}

impl Call {
    /// The FMI 3.0 function that does what this one does, as logged by an
    /// FMI 3 instance: its setup and initialization are one function, its
    /// Real is Float64 and its Integer Int32. The functions FMI 3 dropped
    /// (input derivatives, asynchronous steps) keep their FMI 2 names.
    pub fn fmi3_name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi3SetDebugLogging",
            Call::SetupExperiment | Call::EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Terminate => "fmi3Terminate",
            Call::Reset => "fmi3Reset",
            Call::GetReal => "fmi3GetFloat64",
            Call::GetInteger => "fmi3GetInt32",
            Call::GetBoolean => "fmi3GetBoolean",
            Call::GetString => "fmi3GetString",
            Call::SetReal => "fmi3SetFloat64",
            Call::SetInteger => "fmi3SetInt32",
            Call::SetBoolean => "fmi3SetBoolean",
            Call::SetString => "fmi3SetString",
            Call::GetFMUstate => "fmi3GetFMUState",
            Call::SetFMUstate => "fmi3SetFMUState",
            Call::FreeFMUstate => "fmi3FreeFMUState",
            Call::SerializedFMUstateSize => "fmi3SerializedFMUStateSize",
            Call::SerializeFMUstate => "fmi3SerializeFMUState",
            Call::DeSerializeFMUstate => "fmi3DeserializeFMUState",
            Call::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Call::GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
            Call::DoStep => "fmi3DoStep",
            Call::EnterEventMode => "fmi3EnterEventMode",
            Call::NewDiscreteStates => "fmi3UpdateDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Call::SetTime => "fmi3SetTime",
            Call::SetContinuousStates => "fmi3SetContinuousStates",
            Call::GetDerivatives => "fmi3GetContinuousStateDerivatives",
            Call::GetEventIndicators => "fmi3GetEventIndicators",
            Call::GetContinuousStates => "fmi3GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            Call::SetRealInputDerivatives
            | Call::CancelStep
            | Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => self.name(),
        }
    }

    /// The states this call is allowed in by `version`'s tables. FMI 3.0's
    /// differ from FMI 2.0's in three rows (sections 2.3.2 to 2.3.7 and
    /// 3.2.1 of the 3.0 standard): variables can be read in Instantiated
    /// (their start values), and neither the nominals in Instantiated nor
    /// fmi3EnterEventMode in Event Mode are allowed.
    pub const fn allowed_in(self, version: Version) -> &'static [Mode] {
        match (version, self) {
            (Version::Fmi2, _) => self.allowed(),
            (
                Version::Fmi3,
                Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString,
            ) => &Mode::ALL,
            (Version::Fmi3, Call::GetNominalsOfContinuousStates) => {
                Call::GetContinuousStates.allowed()
            }
            (Version::Fmi3, Call::EnterEventMode) => &[ContinuousTimeMode],
            (Version::Fmi3, _) => self.allowed(),
        }
    }
}

/// A state's name, as the standard's tables say it.
pub(crate) fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Instantiated => "Instantiated",
        Mode::Initialization => "Initialization Mode",
        Mode::StepComplete => "Step Mode",
        Mode::Terminated => "Terminated",
        Mode::Error => "Error",
        Mode::EventMode => "Event Mode",
        Mode::ContinuousTimeMode => "Continuous-Time Mode",
    }
}
