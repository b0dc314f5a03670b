//! The FMI 2.0 Co-Simulation and Model Exchange C functions for any
//! [`Model`]. Each turns raw pointers into safe values and runs its call
//! on the [`Slave`] through the shared C boundary, which catches any panic
//! (returned as an error status with a logged message) and sends the
//! messages the slave logged through the importer's logger.
//! [`export_fmi2!`](crate::export_fmi2) exports them, for one model, under
//! the standard's names.
//!
//! The safety contract of every function is the FMI 2.0 standard's: the
//! importer passes the component it got from `fmi2Instantiate`, never calls
//! one instance from two threads at once, and passes arrays of the stated
//! length.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{CString, c_char};

use fmi_sys::fmi2::*;

use super::description;
use crate::boundary::calls::{self, call};
use crate::boundary::{
    Logger, array, array_mut, category_names, free, instantiate, put, refuse, text,
};
use crate::{Call, Interface, Model, Slave};

pub unsafe fn fmi2GetTypesPlatform<M: Model>() -> *const c_char {
    c"default".as_ptr()
}

pub unsafe fn fmi2GetVersion<M: Model>() -> *const c_char {
    c"2.0".as_ptr()
}

/// The GUID a build wrote into the library: `cargo xtask bundle` builds
/// each FMU with the GUID of the description it zips beside it (in
/// `FMU_GUID`), so that an instantiation need not write and hash the
/// description again, which took a quarter of a millisecond each time an
/// importer loaded the library. `None` (any other build): it is made.
pub trait Built {
    const GUID: Option<&'static str>;
}

pub unsafe fn fmi2Instantiate<M: Model + Built>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null, and the importer's callback struct by the standard;
    // it is copied, so it need not outlive this call.
    let callbacks = unsafe { *functions };
    // SAFETY: importer strings are NUL-terminated (or null, handled).
    let name = unsafe { text(instanceName) }.unwrap_or("");
    let logger = Logger::Fmi2 {
        callback: callbacks.logger,
        environment: callbacks.componentEnvironment,
        name: CString::new(name).unwrap_or_default(),
    };
    instantiate::<M>(logger, "fmi2Instantiate", || {
        if instanceName.is_null() {
            return Err("instanceName is null".into());
        }
        let interface = if fmuType == fmi2Type_fmi2CoSimulation {
            Interface::CoSimulation
        } else if fmuType == fmi2Type_fmi2ModelExchange {
            Interface::ModelExchange
        } else {
            return Err(format!("unknown fmuType {fmuType}"));
        };
        let ours = M::GUID.unwrap_or_else(description::guid::<M>);
        // SAFETY: as above.
        let theirs = unsafe { text(fmuGUID) };
        if theirs != Some(ours) {
            return Err(format!(
                "GUID {} does not match this FMU's {ours}: the model description and the binary are from different builds",
                theirs.unwrap_or("(null)")
            ));
        }
        Slave::<M>::instantiate(interface, loggingOn != 0)
            .map_err(|why| format!("cannot instantiate: {why}"))
    })
}

pub unsafe fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
    // SAFETY: the importer's component, freed once by the standard.
    unsafe { free::<M>(c) }
}

pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call::<M>(c, Call::SetDebugLogging, |s| {
        // SAFETY: `categories` holds `nCategories` strings by the contract.
        let names = unsafe { category_names(categories, nCategories) }?;
        s.set_debug_logging(loggingOn != 0, &names)
    })
}

pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let stop = (stopTimeDefined != 0).then_some(stopTime);
    call::<M>(c, Call::SetupExperiment, |s| {
        s.setup_experiment(startTime, stop)
    })
}

pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Call::EnterInitializationMode, |s| {
        s.enter_initialization_mode()
    })
}

pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    calls::exit_initialization_mode::<M>(c)
}

pub unsafe fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    calls::terminate::<M>(c)
}

pub unsafe fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
    calls::reset::<M>(c)
}

pub unsafe fn fmi2GetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, Call::GetReal, |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array_mut(value, nvr)?) };
        s.get_real(vr, value)
    })
}

pub unsafe fn fmi2GetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call::<M>(c, Call::GetInteger, |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array_mut(value, nvr)?) };
        s.get_integer(vr, value)
    })
}

pub unsafe fn fmi2GetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Call::GetBoolean, |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array_mut(value, nvr)?) };
        let mut read = vec![false; vr.len()];
        s.get_boolean(vr, &mut read)?;
        for (out, b) in value.iter_mut().zip(read) {
            *out = boolean(b);
        }
        Ok(())
    })
}

pub unsafe fn fmi2GetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: `vr` holds `nvr` elements by the contract.
    call::<M>(c, Call::GetString, |s| {
        s.none_of_type(Call::GetString, "String", unsafe { array(vr, nvr) }?)
    })
}

pub unsafe fn fmi2SetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    call::<M>(c, Call::SetReal, |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array(value, nvr)?) };
        s.set_real(vr, value)
    })
}

pub unsafe fn fmi2SetInteger<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    call::<M>(c, Call::SetInteger, |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array(value, nvr)?) };
        s.set_integer(vr, value)
    })
}

pub unsafe fn fmi2SetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Call::SetBoolean, |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array(value, nvr)?) };
        s.set_c_boolean(vr, value)
    })
}

pub unsafe fn fmi2SetString<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `vr` holds `nvr` elements by the contract.
    call::<M>(c, Call::SetString, |s| {
        s.none_of_type(Call::SetString, "String", unsafe { array(vr, nvr) }?)
    })
}

/// Stores `snapshot` in `*slot`, reusing the state already there if any.
///
pub unsafe fn fmi2GetFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::get_state::<M>(c, FMUstate) }
}

pub unsafe fn fmi2SetFMUstate<M: Model>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::set_state::<M>(c, FMUstate) }
}

pub unsafe fn fmi2FreeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::free_state::<M>(c, FMUstate) }
}

pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::serialized_size::<M>(c, FMUstate, size) }
}

pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: the same contract; a byte is a byte, signed or not.
    unsafe { calls::serialize::<M>(c, FMUstate, serializedState as *mut u8, size) }
}

pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the same contract; a byte is a byte, signed or not.
    unsafe { calls::deserialize::<M>(c, serializedState as *const u8, size, FMUstate) }
}

pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, Call::GetDirectionalDerivative, |s| {
        s.unsupported(
            Call::GetDirectionalDerivative,
            "not provided (providesDirectionalDerivative is false)",
        )
    })
}

pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    call::<M>(c, Call::SetRealInputDerivatives, |s| {
        s.unsupported(
            Call::SetRealInputDerivatives,
            "inputs are held constant over a step (canInterpolateInputs is false)",
        )
    })
}

pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, Call::GetRealOutputDerivatives, |s| {
        s.unsupported(
            Call::GetRealOutputDerivatives,
            "not provided (maxOutputDerivativeOrder is 0)",
        )
    })
}

pub unsafe fn fmi2DoStep<M: Model>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Call::DoStep, |s| {
        s.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

pub unsafe fn fmi2CancelStep<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Call::CancelStep, |s| {
        s.unsupported(
            Call::CancelStep,
            "no step is pending (canRunAsynchronuously is false)",
        )
    })
}

pub unsafe fn fmi2GetStatus<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    call::<M>(c, Call::GetStatus, |s| {
        s.unsupported(
            Call::GetStatus,
            "no step is pending (canRunAsynchronuously is false)",
        )
    })
}

pub unsafe fn fmi2GetRealStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, Call::GetRealStatus, |slave| {
        if s != fmi2StatusKind_fmi2LastSuccessfulTime {
            return refuse("only fmi2LastSuccessfulTime is a Real status");
        }
        let t = slave.last_successful_time()?;
        // SAFETY: `value` is writable by the contract (checked for null).
        match unsafe { value.as_mut() } {
            Some(v) => *v = t,
            None => return refuse("null value pointer"),
        }
        Ok(())
    })
}

pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    call::<M>(c, Call::GetIntegerStatus, |s| {
        s.unsupported(Call::GetIntegerStatus, "there is no Integer status")
    })
}

pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Call::GetBooleanStatus, |slave| {
        slave.require(Call::GetBooleanStatus)?;
        if s != fmi2StatusKind_fmi2Terminated {
            return refuse("only fmi2Terminated is a Boolean status");
        }
        // SAFETY: `value` is writable by the contract (checked for null).
        match unsafe { value.as_mut() } {
            // The model never asks to end the simulation.
            Some(v) => *v = boolean(false),
            None => return refuse("null value pointer"),
        }
        Ok(())
    })
}

pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    call::<M>(c, Call::GetStringStatus, |s| {
        s.unsupported(
            Call::GetStringStatus,
            "no step is pending (canRunAsynchronuously is false)",
        )
    })
}

pub unsafe fn fmi2EnterEventMode<M: Model>(c: fmi2Component) -> fmi2Status {
    calls::enter_event_mode::<M>(c)
}

fn boolean(b: bool) -> fmi2Boolean {
    (if b { fmi2True } else { fmi2False }) as fmi2Boolean
}

pub unsafe fn fmi2NewDiscreteStates<M: Model>(
    c: fmi2Component,
    eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    call::<M>(c, Call::NewDiscreteStates, |s| {
        if eventInfo.is_null() {
            return refuse("null eventInfo pointer");
        }
        let next = s.new_discrete_states()?;
        let info = fmi2EventInfo {
            newDiscreteStatesNeeded: boolean(false),
            terminateSimulation: boolean(false),
            nominalsOfContinuousStatesChanged: boolean(false),
            valuesOfContinuousStatesChanged: boolean(false),
            nextEventTimeDefined: boolean(next.is_some()),
            nextEventTime: next.unwrap_or(0.0),
        };
        // SAFETY: the importer's event info struct, checked for null.
        unsafe { put(eventInfo, "eventInfo", info) }
    })
}

pub unsafe fn fmi2EnterContinuousTimeMode<M: Model>(c: fmi2Component) -> fmi2Status {
    calls::enter_continuous_time_mode::<M>(c)
}

pub unsafe fn fmi2CompletedIntegratorStep<M: Model>(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Call::CompletedIntegratorStep, |s| {
        if enterEventMode.is_null() || terminateSimulation.is_null() {
            return refuse("null enterEventMode or terminateSimulation pointer");
        }
        let due = s.completed_integrator_step()?;
        // SAFETY: both are the importer's writable flags, checked for null.
        unsafe {
            put(enterEventMode, "enterEventMode", boolean(due))?;
            put(terminateSimulation, "terminateSimulation", boolean(false))
        }
    })
}

pub unsafe fn fmi2SetTime<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    calls::set_time::<M>(c, time)
}

pub unsafe fn fmi2SetContinuousStates<M: Model>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::set_continuous_states::<M>(c, x, nx) }
}

pub unsafe fn fmi2GetDerivatives<M: Model>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::get_derivatives::<M>(c, derivatives, nx) }
}

pub unsafe fn fmi2GetEventIndicators<M: Model>(
    c: fmi2Component,
    _eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    calls::get_event_indicators::<M>(c, ni)
}

pub unsafe fn fmi2GetContinuousStates<M: Model>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::get_continuous_states::<M>(c, x, nx) }
}

pub unsafe fn fmi2GetNominalsOfContinuousStates<M: Model>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the same contract.
    unsafe { calls::get_nominals::<M>(c, x_nominal, nx) }
}
