//! The FMI 2.0 Co-Simulation C symbols: the crate's only unsafe code. Each
//! function turns raw pointers into safe values, calls [`Slave`], catches
//! any panic (returned as fmi2Error with a logged message) and sends the
//! messages the slave logged through the importer's logger.
//!
//! The safety contract of every function is the FMI 2.0 standard's: the
//! importer passes the component it got from `fmi2Instantiate`, never calls
//! one instance from two threads at once, and passes arrays of the stated
//! length.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::*;

use super::{Category, Fail, Slave, Snapshot, description};

type M = crate::Exported;

/// What an `fmi2Component` points to.
struct Component {
    slave: Slave<M>,
    name: CString,
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
}

/// Sends one message through the importer's logger, if it gave one.
fn send(
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    name: &CStr,
    error: bool,
    category: &str,
    message: &str,
) {
    let Some(logger) = logger else { return };
    let category = CString::new(category).unwrap_or_default();
    // The text goes as the format string with no arguments, as the Reference
    // FMUs do, so that loggers that do not format (fmpy's) read it too;
    // '%' is escaped for those that do.
    let message = CString::new(message.replace('\0', " ").replace('%', "%%")).unwrap_or_default();
    let status = if error {
        fmi2Status_fmi2Error
    } else {
        fmi2Status_fmi2OK
    };
    // SAFETY: `logger` is the importer's callback (FMI 2.0, 2.1.5), valid as
    // long as the instance; every string is NUL-terminated and outlives the
    // call; the format has no conversions, so no variadic argument is read.
    unsafe {
        logger(
            environment,
            name.as_ptr(),
            status,
            category.as_ptr(),
            message.as_ptr(),
        )
    };
}

impl Component {
    fn flush(&mut self) {
        for record in self.slave.drain_log() {
            send(
                self.logger,
                self.environment,
                &self.name,
                record.error,
                record.category.name(),
                &record.message,
            );
        }
    }
}

fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `body` on the slave behind `c`, turning its result into a status.
fn call(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Slave<M>) -> Result<(), Fail>,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status_fmi2Error;
    }
    // SAFETY: a non-null component is the pointer fmi2Instantiate returned and
    // the importer has not freed it; FMI forbids concurrent calls on one
    // instance, so this is the only reference to it.
    let component = unsafe { &mut *(c as *mut Component) };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let slave = &mut component.slave;
        if slave.is_logging(Category::Calls) {
            slave.note(Category::Calls, false, function.to_string());
        }
        let result = body(slave);
        slave.finish(function, result)
    }));
    let status = match outcome {
        Ok(Ok(())) => fmi2Status_fmi2OK,
        Ok(Err(_)) => fmi2Status_fmi2Error,
        Err(panic) => {
            let message = format!("internal error: {}", panic_message(&*panic));
            let _ = component
                .slave
                .finish::<()>(function, Err(Fail::Broken(message)));
            fmi2Status_fmi2Error
        }
    };
    component.flush();
    status
}

/// An importer's array as a slice; empty when `n` is 0 whatever the pointer.
///
/// # Safety
/// A non-null `ptr` points to `n` valid elements that outlive the call.
unsafe fn array<'a, T>(ptr: *const T, n: usize) -> Result<&'a [T], Fail> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Fail::Refused("null array".into()))
    } else {
        // SAFETY: non-null and, by the caller's contract, `n` elements long.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`array`], and nothing else refers to the elements during the call.
unsafe fn array_mut<'a, T>(ptr: *mut T, n: usize) -> Result<&'a mut [T], Fail> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Fail::Refused("null array".into()))
    } else {
        // SAFETY: non-null, `n` elements long and exclusive by the contract.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// A non-null `ptr` is a NUL-terminated string that outlives the call.
unsafe fn text<'a>(ptr: *const c_char) -> Option<&'a str> {
    if ptr.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(ptr) }.to_str().ok()
}

fn refuse(message: &str) -> Result<(), Fail> {
    Err(Fail::Refused(message.to_string()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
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
    let outcome = catch_unwind(|| {
        // SAFETY: importer strings are NUL-terminated (or null, handled).
        let name = unsafe { text(instanceName) }.unwrap_or("");
        let name = CString::new(name).unwrap_or_default();
        let fail = |message: String| {
            let message = format!("fmi2Instantiate: {message}");
            send(
                callbacks.logger,
                callbacks.componentEnvironment,
                &name,
                true,
                "logStatusError",
                &message,
            );
            std::ptr::null_mut()
        };
        if instanceName.is_null() {
            return fail("instanceName is null".into());
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            return fail("this FMU supports Co-Simulation only".into());
        }
        let ours = description::guid::<M>();
        // SAFETY: as above.
        let theirs = unsafe { text(fmuGUID) };
        if theirs != Some(ours.as_str()) {
            return fail(format!(
                "GUID {} does not match this FMU's {ours}: the model description and the binary are from different builds",
                theirs.unwrap_or("(null)")
            ));
        }
        let component = Box::new(Component {
            slave: Slave::new(loggingOn != 0),
            name,
            logger: callbacks.logger,
            environment: callbacks.componentEnvironment,
        });
        Box::into_raw(component) as fmi2Component
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: the pointer came from Box::into_raw in fmi2Instantiate and the
    // standard makes this its last use.
    let component = unsafe { Box::from_raw(c as *mut Component) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(component)));
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", |s| {
        // SAFETY: `categories` holds `nCategories` strings by the contract.
        let pointers = unsafe { array(categories, nCategories) }?;
        let mut names = Vec::with_capacity(pointers.len());
        for p in pointers {
            // SAFETY: each is a NUL-terminated string by the contract.
            names.push(
                unsafe { text(*p) }
                    .ok_or_else(|| Fail::Refused("null or non-UTF-8 category".into()))?,
            );
        }
        s.set_debug_logging(loggingOn != 0, &names)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let stop = (stopTimeDefined != 0).then_some(stopTime);
    call(c, "fmi2SetupExperiment", |s| {
        s.setup_experiment(startTime, stop)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterInitializationMode", |s| {
        s.enter_initialization_mode()
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2ExitInitializationMode", |s| {
        s.exit_initialization_mode()
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", |s| s.terminate())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", |s| {
        s.reset();
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetReal", |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array_mut(value, nvr)?) };
        s.get_real(vr, value)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetInteger", |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array_mut(value, nvr)?) };
        s.get_integer(vr, value)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `vr` holds `nvr` elements by the contract.
    call(c, "fmi2GetBoolean", |s| {
        s.no_such_variables(unsafe { array(vr, nvr) }?)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: `vr` holds `nvr` elements by the contract.
    call(c, "fmi2GetString", |s| {
        s.no_such_variables(unsafe { array(vr, nvr) }?)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetReal", |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array(value, nvr)?) };
        s.set_real(vr, value)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2SetInteger", |s| {
        // SAFETY: both arrays hold `nvr` elements by the contract.
        let (vr, value) = unsafe { (array(vr, nvr)?, array(value, nvr)?) };
        s.set_integer(vr, value)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `vr` holds `nvr` elements by the contract.
    call(c, "fmi2SetBoolean", |s| {
        s.no_such_variables(unsafe { array(vr, nvr) }?)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `vr` holds `nvr` elements by the contract.
    call(c, "fmi2SetString", |s| {
        s.no_such_variables(unsafe { array(vr, nvr) }?)
    })
}

/// Stores `snapshot` in `*slot`, reusing the state already there if any.
///
/// # Safety
/// `slot` is valid for writes; a non-null `*slot` came from this module.
unsafe fn store(slot: *mut fmi2FMUstate, snapshot: Snapshot<M>) -> Result<(), Fail> {
    if slot.is_null() {
        return refuse("null FMUstate pointer");
    }
    // SAFETY: `slot` is valid by the caller's contract.
    let existing = unsafe { *slot } as *mut Snapshot<M>;
    if existing.is_null() {
        // SAFETY: as above; the box is freed by fmi2FreeFMUstate.
        unsafe { *slot = Box::into_raw(Box::new(snapshot)) as fmi2FMUstate };
    } else {
        // SAFETY: a non-null state came from Box::into_raw here.
        unsafe { *existing = snapshot };
    }
    Ok(())
}

/// # Safety
/// A non-null `state` came from this module and is not freed.
unsafe fn snapshot<'a>(state: fmi2FMUstate) -> Result<&'a Snapshot<M>, Fail> {
    if state.is_null() {
        return Err(Fail::Refused("null FMUstate".into()));
    }
    // SAFETY: by the caller's contract.
    Ok(unsafe { &*(state as *const Snapshot<M>) })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2GetFMUstate", |s| {
        let snap = s.get_state()?;
        // SAFETY: the importer passes a writable slot holding null or a state of ours.
        unsafe { store(FMUstate, snap) }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the importer passes a state it got from this FMU.
    call(c, "fmi2SetFMUstate", |s| {
        s.set_state(unsafe { snapshot(FMUstate) }?)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", |_| {
        if FMUstate.is_null() {
            return refuse("null FMUstate pointer");
        }
        // SAFETY: the slot is valid and holds null or a state from Box::into_raw.
        let state = unsafe { *FMUstate } as *mut Snapshot<M>;
        if !state.is_null() {
            // SAFETY: as above; the slot is cleared so it is freed once.
            unsafe {
                drop(Box::from_raw(state));
                *FMUstate = std::ptr::null_mut();
            }
        }
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", |_| {
        // SAFETY: the importer passes a state it got from this FMU.
        let n = unsafe { snapshot(FMUstate) }?.serialize().len();
        // SAFETY: `size` is writable by the contract (checked for null).
        match unsafe { size.as_mut() } {
            Some(size) => *size = n,
            None => return refuse("null size pointer"),
        }
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", |_| {
        // SAFETY: the importer passes a state it got from this FMU.
        let bytes = unsafe { snapshot(FMUstate) }?.serialize();
        if bytes.len() != size {
            return Err(Fail::Refused(format!(
                "buffer of {size} bytes given, the state needs {} (ask fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        // SAFETY: the buffer holds `size` bytes by the contract.
        let out = unsafe { array_mut(serializedState as *mut u8, size) }?;
        out.copy_from_slice(&bytes);
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", |_| {
        // SAFETY: the buffer holds `size` bytes by the contract.
        let bytes = unsafe { array(serializedState as *const u8, size) }?;
        let snap = Snapshot::<M>::deserialize(bytes)?;
        // SAFETY: the importer passes a writable slot holding null or a state of ours.
        unsafe { store(FMUstate, snap) }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetDirectionalDerivative", |_| {
        refuse("not provided (providesDirectionalDerivative is false)")
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetRealInputDerivatives", |_| {
        refuse("inputs are held constant over a step (canInterpolateInputs is false)")
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealOutputDerivatives", |_| {
        refuse("not provided (maxOutputDerivativeOrder is 0)")
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2DoStep", |s| {
        s.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2CancelStep", |_| {
        refuse("no step is pending (canRunAsynchronuously is false)")
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    call(c, "fmi2GetStatus", |_| {
        refuse("no step is pending (canRunAsynchronuously is false)")
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealStatus", |slave| {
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

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetIntegerStatus", |_| {
        refuse("there is no Integer status")
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBooleanStatus", |_| {
        if s != fmi2StatusKind_fmi2Terminated {
            return refuse("only fmi2Terminated is a Boolean status");
        }
        // SAFETY: `value` is writable by the contract (checked for null).
        match unsafe { value.as_mut() } {
            // The model never asks to end the simulation.
            Some(v) => *v = fmi2False as fmi2Boolean,
            None => return refuse("null value pointer"),
        }
        Ok(())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetStringStatus", |_| {
        refuse("no step is pending (canRunAsynchronuously is false)")
    })
}

/// The compiler checks every symbol against the standard's own header.
const _: () = {
    let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
    let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: fmi2ResetTYPE = Some(fmi2Reset);
    let _: fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: fmi2GetStringTYPE = Some(fmi2GetString);
    let _: fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: fmi2SetStringTYPE = Some(fmi2SetString);
    let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
};
