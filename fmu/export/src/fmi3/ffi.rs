//! The FMI 3.0 Co-Simulation and Model Exchange C functions for any
//! [`Model`], on the same [`Slave`] as FMI 2.0's: the same state tables,
//! refusals, FMU states and undo. Where FMI 3 does what FMI 2 did with the
//! same C types (the instance, Float64 as Real, the FMU state), the function
//! hands on to the call both versions share (`boundary::calls`), which names
//! it as the instance's version does; the rest translate FMI 3's arguments
//! here.
//! [`export_fmi3!`](crate::export_fmi3) exports them under the standard's
//! names.
//!
//! The safety contract of every function is the FMI 3.0 standard's: the
//! importer passes the instance it got from an instantiate function, never
//! calls one instance from two threads at once, and passes arrays of the
//! stated length.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::c_char;

use fmi_sys::fmi3::*;

use super::description::instantiation_token;
use crate::boundary::{
    self, Function, Logger, array, array_mut, calls, category_names, put, refuse, run, status, text,
};
use crate::{Call, Fail, Interface, Model, Slave, Version};

/// Runs `body` as `function` on the instance `c`.
fn call<M: Model>(
    c: fmi3Instance,
    function: Function,
    body: impl FnOnce(&mut Slave<M>) -> Result<(), Fail>,
) -> fmi3Status {
    status(run::<M>(c, function, body))
}

/// A function the model does not provide, refused with `why`.
fn not_provided<M: Model>(c: fmi3Instance, name: &'static str, why: &'static str) -> fmi3Status {
    call::<M>(c, Function::Named(name), |_| refuse(why))
}

/// A getter's value references and values. FMI 3 arrays carry their own
/// length; here every variable is a scalar, so there are as many of each.
///
/// # Safety
/// `vr` holds `n_vr` elements and `values` `n`, valid for the call.
unsafe fn scalars_out<'a, T>(
    (vr, n_vr): (*const fmi3ValueReference, usize),
    (values, n): (*mut T, usize),
) -> Result<(&'a [fmi3ValueReference], &'a mut [T]), Fail> {
    same_count(n_vr, n)?;
    // SAFETY: by the caller's contract.
    unsafe { Ok((array(vr, n)?, array_mut(values, n)?)) }
}

/// A setter's value references and values, as [`scalars_out`].
///
/// # Safety
/// As [`scalars_out`].
unsafe fn scalars_in<'a, T>(
    (vr, n_vr): (*const fmi3ValueReference, usize),
    (values, n): (*const T, usize),
) -> Result<(&'a [fmi3ValueReference], &'a [T]), Fail> {
    same_count(n_vr, n)?;
    // SAFETY: by the caller's contract.
    unsafe { Ok((array(vr, n)?, array(values, n)?)) }
}

fn same_count(n_vr: usize, n_values: usize) -> Result<(), Fail> {
    if n_vr == n_values {
        Ok(())
    } else {
        Err(Fail::Refused(format!(
            "nValues = {n_values} for {n_vr} scalar variables"
        )))
    }
}

/// A getter or setter of a type no variable of the model has.
///
/// # Safety
/// `vr` holds `n` value references.
unsafe fn absent<M: Model>(
    c: fmi3Instance,
    name: &'static str,
    row: Call,
    asked: &'static str,
    vr: *const fmi3ValueReference,
    n: usize,
) -> fmi3Status {
    call::<M>(c, Function::Named(name), |s| {
        // SAFETY: `vr` holds `n` elements by the contract.
        s.none_of_type(row, asked, unsafe { array(vr, n) }?)
    })
}

pub unsafe fn fmi3GetVersion<M: Model>() -> *const c_char {
    c"3.0".as_ptr()
}

pub unsafe fn fmi3SetDebugLogging<M: Model>(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::SetDebugLogging), |s| {
        // SAFETY: `categories` holds `nCategories` strings by the contract.
        let names = unsafe { category_names(categories, nCategories) }?;
        s.set_debug_logging(loggingOn, &names)
    })
}

/// The instantiation token a build wrote into the library, as
/// [`crate::fmi2::ffi::Built`] says for FMI 2.0's GUID (here in
/// `FMU_INSTANTIATION_TOKEN`).
pub trait Built {
    const TOKEN: Option<&'static str>;
}

/// An instance of `interface`, if `token` is this FMU's.
///
/// # Safety
/// Both strings are NUL-terminated or null.
unsafe fn instantiate<M: Model + Built>(
    function: &str,
    interface: Interface,
    (instanceName, token): (fmi3String, fmi3String),
    logging_on: bool,
    environment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    refuse_if: Option<String>,
) -> fmi3Instance {
    let logger = Logger::Fmi3 {
        callback: logMessage,
        environment,
    };
    boundary::instantiate::<M>(logger, function, || {
        if let Some(why) = refuse_if {
            return Err(why);
        }
        // SAFETY: importer strings are NUL-terminated (or null, handled).
        if unsafe { text(instanceName) }.is_none() {
            return Err("instanceName is null".into());
        }
        let ours = M::TOKEN.unwrap_or_else(instantiation_token::<M>);
        // SAFETY: as above.
        let theirs = unsafe { text(token) };
        if theirs != Some(ours) {
            return Err(format!(
                "instantiationToken {} does not match this FMU's {ours}: the model description and the binary are from different builds",
                theirs.unwrap_or("(null)")
            ));
        }
        Slave::<M>::instantiate_in(Version::Fmi3, interface, logging_on)
            .map_err(|why| format!("cannot instantiate: {why}"))
    })
}

pub unsafe fn fmi3InstantiateModelExchange<M: Model + Built>(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: the importer's strings, by the contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateModelExchange",
            Interface::ModelExchange,
            (instanceName, instantiationToken),
            loggingOn,
            instanceEnvironment,
            logMessage,
            None,
        )
    }
}

pub unsafe fn fmi3InstantiateCoSimulation<M: Model + Built>(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // The model's time events happen inside a step, and it never returns
    // early, so neither event mode nor intermediate variables exist here.
    let refused = if eventModeUsed {
        Some("eventModeUsed is true, and this FMU has no event mode (hasEventMode is false)".into())
    } else if nRequiredIntermediateVariables > 0 {
        Some(
            "intermediate variables were asked for, and this FMU provides no intermediate update"
                .into(),
        )
    } else {
        None
    };
    // SAFETY: the importer's strings, by the contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateCoSimulation",
            Interface::CoSimulation,
            (instanceName, instantiationToken),
            loggingOn,
            instanceEnvironment,
            logMessage,
            refused,
        )
    }
}

pub unsafe fn fmi3InstantiateScheduledExecution<M: Model>(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let logger = Logger::Fmi3 {
        callback: logMessage,
        environment: instanceEnvironment,
    };
    boundary::instantiate::<M>(logger, "fmi3InstantiateScheduledExecution", || {
        Err("this FMU is Co-Simulation and Model Exchange only".into())
    })
}

pub unsafe fn fmi3FreeInstance<M: Model>(instance: fmi3Instance) {
    // SAFETY: the importer's instance, freed once by the standard.
    unsafe { boundary::free::<M>(instance) }
}

pub unsafe fn fmi3EnterInitializationMode<M: Model>(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    let stop = stopTimeDefined.then_some(stopTime);
    call::<M>(instance, Function::Of(Call::EnterInitializationMode), |s| {
        s.setup_experiment(startTime, stop)?;
        s.enter_initialization_mode()
    })
}

pub unsafe fn fmi3ExitInitializationMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    calls::exit_initialization_mode::<M>(instance)
}

pub unsafe fn fmi3EnterEventMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    calls::enter_event_mode::<M>(instance)
}

pub unsafe fn fmi3Terminate<M: Model>(instance: fmi3Instance) -> fmi3Status {
    calls::terminate::<M>(instance)
}

pub unsafe fn fmi3Reset<M: Model>(instance: fmi3Instance) -> fmi3Status {
    calls::reset::<M>(instance)
}

pub unsafe fn fmi3GetFloat64<M: Model>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::GetReal), |s| {
        // SAFETY: the arrays hold as many elements as stated, by the contract.
        let (vrs, values) =
            unsafe { scalars_out((valueReferences, nValueReferences), (values, nValues)) }?;
        // `time`, FMI 3.0's independent variable, is not in the table.
        let time = s.table().vr_after_last();
        if !vrs.contains(&time) {
            return s.get_real(vrs, values);
        }
        s.require(Call::GetReal)?;
        for (vr, value) in vrs.iter().zip(values) {
            if *vr == time {
                *value = s.time();
            } else {
                s.get_real(std::slice::from_ref(vr), std::slice::from_mut(value))?;
            }
        }
        Ok(())
    })
}

pub unsafe fn fmi3SetFloat64<M: Model>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::SetReal), |s| {
        // SAFETY: the arrays hold as many elements as stated, by the contract.
        let (vrs, values) =
            unsafe { scalars_in((valueReferences, nValueReferences), (values, nValues)) }?;
        if vrs.contains(&s.table().vr_after_last()) {
            return refuse("time is the independent variable: fmi3SetTime sets it");
        }
        s.set_real(vrs, values)
    })
}

pub unsafe fn fmi3GetInt32<M: Model>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::GetInteger), |s| {
        // SAFETY: the arrays hold as many elements as stated, by the contract.
        let (vrs, values) =
            unsafe { scalars_out((valueReferences, nValueReferences), (values, nValues)) }?;
        s.get_integer(vrs, values)
    })
}

pub unsafe fn fmi3SetInt32<M: Model>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::SetInteger), |s| {
        // SAFETY: the arrays hold as many elements as stated, by the contract.
        let (vrs, values) =
            unsafe { scalars_in((valueReferences, nValueReferences), (values, nValues)) }?;
        s.set_integer(vrs, values)
    })
}

pub unsafe fn fmi3GetBoolean<M: Model>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::GetBoolean), |s| {
        // SAFETY: the arrays hold as many elements as stated, by the
        // contract; a Rust bool is a valid C bool.
        let (vrs, values) =
            unsafe { scalars_out((valueReferences, nValueReferences), (values, nValues)) }?;
        s.get_boolean(vrs, values)
    })
}

pub unsafe fn fmi3SetBoolean<M: Model>(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::SetBoolean), |s| {
        // SAFETY: the arrays hold as many elements as stated, by the
        // contract. The values are read as bytes: not every byte is a Rust
        // bool.
        let (vrs, bytes) = unsafe {
            scalars_in(
                (valueReferences, nValueReferences),
                (values as *const u8, nValues),
            )
        }?;
        s.set_c_boolean(vrs, bytes)
    })
}

/// Getters and setters of the types no model here has: the value
/// references, then the function's own arguments, what it asks for and
/// the state-table row of the FMI 2.0 call it stands beside.
macro_rules! absent {
    ($($name:ident ($($arg:ident: $ty:ty),*) $asked:literal $row:ident;)*) => {$(
        pub unsafe fn $name<M: Model>(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            $($arg: $ty),*
        ) -> fmi3Status {
            let _ = ($($arg),*);
            // SAFETY: `valueReferences` holds `nValueReferences` elements.
            unsafe {
                absent::<M>(instance, stringify!($name), Call::$row, $asked, valueReferences, nValueReferences)
            }
        }
    )*};
}

absent! {
    fmi3GetFloat32(values: *mut fmi3Float32, n: usize) "Float32" GetReal;
    fmi3SetFloat32(values: *const fmi3Float32, n: usize) "Float32" SetReal;
    fmi3GetInt8(values: *mut fmi3Int8, n: usize) "Int8" GetInteger;
    fmi3SetInt8(values: *const fmi3Int8, n: usize) "Int8" SetInteger;
    fmi3GetUInt8(values: *mut fmi3UInt8, n: usize) "UInt8" GetInteger;
    fmi3SetUInt8(values: *const fmi3UInt8, n: usize) "UInt8" SetInteger;
    fmi3GetInt16(values: *mut fmi3Int16, n: usize) "Int16" GetInteger;
    fmi3SetInt16(values: *const fmi3Int16, n: usize) "Int16" SetInteger;
    fmi3GetUInt16(values: *mut fmi3UInt16, n: usize) "UInt16" GetInteger;
    fmi3SetUInt16(values: *const fmi3UInt16, n: usize) "UInt16" SetInteger;
    fmi3GetUInt32(values: *mut fmi3UInt32, n: usize) "UInt32" GetInteger;
    fmi3SetUInt32(values: *const fmi3UInt32, n: usize) "UInt32" SetInteger;
    fmi3GetInt64(values: *mut fmi3Int64, n: usize) "Int64" GetInteger;
    fmi3SetInt64(values: *const fmi3Int64, n: usize) "Int64" SetInteger;
    fmi3GetUInt64(values: *mut fmi3UInt64, n: usize) "UInt64" GetInteger;
    fmi3SetUInt64(values: *const fmi3UInt64, n: usize) "UInt64" SetInteger;
    fmi3GetString(values: *mut fmi3String, n: usize) "String" GetString;
    fmi3SetString(values: *const fmi3String, n: usize) "String" SetString;
    fmi3GetBinary(sizes: *mut usize, values: *mut fmi3Binary, n: usize) "Binary" GetString;
    fmi3SetBinary(sizes: *const usize, values: *const fmi3Binary, n: usize) "Binary" SetString;
    fmi3GetClock(values: *mut fmi3Clock) "Clock" GetBoolean;
    fmi3SetClock(values: *const fmi3Clock) "Clock" SetBoolean;
}

pub unsafe fn fmi3GetNumberOfVariableDependencies<M: Model>(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3GetNumberOfVariableDependencies",
        "not provided (providesPerElementDependencies is false)",
    )
}

pub unsafe fn fmi3GetVariableDependencies<M: Model>(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3GetVariableDependencies",
        "not provided (providesPerElementDependencies is false)",
    )
}

pub unsafe fn fmi3GetFMUState<M: Model>(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the same contract; an FMU state is the same pointer.
    unsafe { calls::get_state::<M>(instance, FMUState) }
}

pub unsafe fn fmi3SetFMUState<M: Model>(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the same contract.
    unsafe { calls::set_state::<M>(instance, FMUState) }
}

pub unsafe fn fmi3FreeFMUState<M: Model>(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the same contract.
    unsafe { calls::free_state::<M>(instance, FMUState) }
}

pub unsafe fn fmi3SerializedFMUStateSize<M: Model>(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: the same contract.
    unsafe { calls::serialized_size::<M>(instance, FMUState, size) }
}

pub unsafe fn fmi3SerializeFMUState<M: Model>(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: the same contract; a byte is a byte, signed or not.
    unsafe { calls::serialize::<M>(instance, FMUState, serializedState, size) }
}

pub unsafe fn fmi3DeserializeFMUState<M: Model>(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the same contract; a byte is a byte, signed or not.
    unsafe { calls::deserialize::<M>(instance, serializedState, size, FMUState) }
}

pub unsafe fn fmi3GetDirectionalDerivative<M: Model>(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3GetDirectionalDerivative",
        "not provided (providesDirectionalDerivatives is false)",
    )
}

pub unsafe fn fmi3GetAdjointDerivative<M: Model>(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3GetAdjointDerivative",
        "not provided (providesAdjointDerivatives is false)",
    )
}

pub unsafe fn fmi3EnterConfigurationMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3EnterConfigurationMode",
        "the model has no structural parameters",
    )
}

pub unsafe fn fmi3ExitConfigurationMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3ExitConfigurationMode",
        "the model has no structural parameters",
    )
}

/// The clock functions: the model has no clocks.
macro_rules! no_clocks {
    ($($name:ident ($($arg:ident : $ty:ty),*);)*) => {$(
        pub unsafe fn $name<M: Model>(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            let _ = ($($arg),*);
            not_provided::<M>(instance, stringify!($name), "the model has no clocks")
        }
    )*};
}

no_clocks! {
    fmi3GetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction(vr: *const fmi3ValueReference, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal(vr: *const fmi3ValueReference, n: usize, shifts: *mut fmi3Float64);
    fmi3GetShiftFraction(vr: *const fmi3ValueReference, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64);
    fmi3SetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, intervals: *const fmi3Float64);
    fmi3SetIntervalFraction(vr: *const fmi3ValueReference, n: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
    fmi3SetShiftDecimal(vr: *const fmi3ValueReference, n: usize, shifts: *const fmi3Float64);
    fmi3SetShiftFraction(vr: *const fmi3ValueReference, n: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
    fmi3ActivateModelPartition(clock: fmi3ValueReference, time: fmi3Float64);
}

pub unsafe fn fmi3EvaluateDiscreteStates<M: Model>(instance: fmi3Instance) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3EvaluateDiscreteStates",
        "not provided (providesEvaluateDiscreteStates is false)",
    )
}

pub unsafe fn fmi3UpdateDiscreteStates<M: Model>(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::NewDiscreteStates), |s| {
        let flags = [
            discreteStatesNeedUpdate,
            terminateSimulation,
            nominalsOfContinuousStatesChanged,
            valuesOfContinuousStatesChanged,
            nextEventTimeDefined,
        ];
        if flags.iter().any(|f| f.is_null()) || nextEventTime.is_null() {
            return refuse("a null flag or nextEventTime pointer");
        }
        let next = s.new_discrete_states()?;
        // SAFETY: the importer's writable flags and time, checked for null.
        // The discrete states settle in one call, and no state jumps.
        unsafe {
            for flag in &flags[..4] {
                put(*flag, "flag", false)?;
            }
            put(nextEventTimeDefined, "nextEventTimeDefined", next.is_some())?;
            put(nextEventTime, "nextEventTime", next.unwrap_or(0.0))
        }
    })
}

pub unsafe fn fmi3EnterContinuousTimeMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    calls::enter_continuous_time_mode::<M>(instance)
}

pub unsafe fn fmi3CompletedIntegratorStep<M: Model>(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::CompletedIntegratorStep), |s| {
        if enterEventMode.is_null() || terminateSimulation.is_null() {
            return refuse("null enterEventMode or terminateSimulation pointer");
        }
        let due = s.completed_integrator_step()?;
        // SAFETY: both are the importer's writable flags, checked for null.
        unsafe {
            put(enterEventMode, "enterEventMode", due)?;
            put(terminateSimulation, "terminateSimulation", false)
        }
    })
}

pub unsafe fn fmi3SetTime<M: Model>(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    calls::set_time::<M>(instance, time)
}

pub unsafe fn fmi3SetContinuousStates<M: Model>(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: the same contract.
    unsafe { calls::set_continuous_states::<M>(instance, continuousStates, nContinuousStates) }
}

pub unsafe fn fmi3GetContinuousStateDerivatives<M: Model>(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: the same contract.
    unsafe { calls::get_derivatives::<M>(instance, derivatives, nContinuousStates) }
}

pub unsafe fn fmi3GetEventIndicators<M: Model>(
    instance: fmi3Instance,
    _eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    calls::get_event_indicators::<M>(instance, nEventIndicators)
}

pub unsafe fn fmi3GetContinuousStates<M: Model>(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: the same contract.
    unsafe { calls::get_continuous_states::<M>(instance, continuousStates, nContinuousStates) }
}

pub unsafe fn fmi3GetNominalsOfContinuousStates<M: Model>(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: the same contract.
    unsafe { calls::get_nominals::<M>(instance, nominals, nContinuousStates) }
}

pub unsafe fn fmi3GetNumberOfEventIndicators<M: Model>(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    call::<M>(
        instance,
        Function::Named("fmi3GetNumberOfEventIndicators"),
        |_| {
            // SAFETY: the importer's writable count, checked for null. The model
            // has no state events.
            unsafe { put(nEventIndicators, "nEventIndicators", 0) }
        },
    )
}

pub unsafe fn fmi3GetNumberOfContinuousStates<M: Model>(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    call::<M>(
        instance,
        Function::Named("fmi3GetNumberOfContinuousStates"),
        |s| {
            // SAFETY: the importer's writable count, checked for null.
            unsafe {
                put(
                    nContinuousStates,
                    "nContinuousStates",
                    s.table().states().len(),
                )
            }
        },
    )
}

pub unsafe fn fmi3EnterStepMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3EnterStepMode",
        "this FMU has no event mode: fmi3ExitInitializationMode enters Step Mode",
    )
}

pub unsafe fn fmi3GetOutputDerivatives<M: Model>(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    not_provided::<M>(
        instance,
        "fmi3GetOutputDerivatives",
        "not provided (maxOutputDerivativeOrder is 0)",
    )
}

pub unsafe fn fmi3DoStep<M: Model>(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    call::<M>(instance, Function::Of(Call::DoStep), |s| {
        let flags = [eventHandlingNeeded, terminateSimulation, earlyReturn];
        if flags.iter().any(|f| f.is_null()) || lastSuccessfulTime.is_null() {
            return refuse("a null flag or lastSuccessfulTime pointer");
        }
        s.do_step(currentCommunicationPoint, communicationStepSize)?;
        // SAFETY: the importer's writable flags and time, checked for null.
        // The model's events happen inside the step, which never ends early.
        unsafe {
            for flag in flags {
                put(flag, "flag", false)?;
            }
            put(lastSuccessfulTime, "lastSuccessfulTime", s.time())
        }
    })
}
