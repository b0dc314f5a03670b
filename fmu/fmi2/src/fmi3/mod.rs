//! FMI 3.0 Co-Simulation and Model Exchange for the same models, tables
//! and state machines as FMI 2.0: only the model description and the C
//! functions are FMI 3's own. [`export_fmi3!`](crate::export_fmi3) exports
//! them for one model, under a feature `export-fmi3` of the model crate, so
//! that one library holds the symbols of one version.

pub mod description;
// The C boundary, with the FMI 2 one the crate's only `unsafe`.
#[allow(unsafe_code)]
#[doc(hidden)]
pub mod ffi;

/// Exports the FMI 3.0 C functions for model `$model` when the invoking
/// crate's feature `export-fmi3` is on. The compiler checks each against
/// the standard's own header types.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::export_fmi3!(@each $model;
            fmi3GetVersion: fmi3GetVersionTYPE () -> *const ::std::ffi::c_char;
            fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE (i: fmi3Instance, on: fmi3Boolean, n: usize, categories: *const fmi3String) -> fmi3Status;
            fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE (name: fmi3String, token: fmi3String, resources: fmi3String, visible: fmi3Boolean, on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback) -> fmi3Instance;
            fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE (name: fmi3String, token: fmi3String, resources: fmi3String, visible: fmi3Boolean, on: fmi3Boolean, event_mode: fmi3Boolean, early: fmi3Boolean, required: *const fmi3ValueReference, n_required: usize, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, update: fmi3IntermediateUpdateCallback) -> fmi3Instance;
            fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE (name: fmi3String, token: fmi3String, resources: fmi3String, visible: fmi3Boolean, on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, clock: fmi3ClockUpdateCallback, lock: fmi3LockPreemptionCallback, unlock: fmi3UnlockPreemptionCallback) -> fmi3Instance;
            fmi3FreeInstance: fmi3FreeInstanceTYPE (i: fmi3Instance) -> ();
            fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE (i: fmi3Instance, tolerance_defined: fmi3Boolean, tolerance: fmi3Float64, start: fmi3Float64, stop_defined: fmi3Boolean, stop: fmi3Float64) -> fmi3Status;
            fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3EnterEventMode: fmi3EnterEventModeTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3Terminate: fmi3TerminateTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3Reset: fmi3ResetTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3GetFloat32: fmi3GetFloat32TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Float32, nv: usize) -> fmi3Status;
            fmi3GetFloat64: fmi3GetFloat64TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Float64, nv: usize) -> fmi3Status;
            fmi3GetInt8: fmi3GetInt8TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int8, nv: usize) -> fmi3Status;
            fmi3GetUInt8: fmi3GetUInt8TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt8, nv: usize) -> fmi3Status;
            fmi3GetInt16: fmi3GetInt16TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int16, nv: usize) -> fmi3Status;
            fmi3GetUInt16: fmi3GetUInt16TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt16, nv: usize) -> fmi3Status;
            fmi3GetInt32: fmi3GetInt32TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int32, nv: usize) -> fmi3Status;
            fmi3GetUInt32: fmi3GetUInt32TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt32, nv: usize) -> fmi3Status;
            fmi3GetInt64: fmi3GetInt64TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Int64, nv: usize) -> fmi3Status;
            fmi3GetUInt64: fmi3GetUInt64TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3UInt64, nv: usize) -> fmi3Status;
            fmi3GetBoolean: fmi3GetBooleanTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Boolean, nv: usize) -> fmi3Status;
            fmi3GetString: fmi3GetStringTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3String, nv: usize) -> fmi3Status;
            fmi3GetBinary: fmi3GetBinaryTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, sizes: *mut usize, v: *mut fmi3Binary, nv: usize) -> fmi3Status;
            fmi3GetClock: fmi3GetClockTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Clock) -> fmi3Status;
            fmi3SetFloat32: fmi3SetFloat32TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Float32, nv: usize) -> fmi3Status;
            fmi3SetFloat64: fmi3SetFloat64TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Float64, nv: usize) -> fmi3Status;
            fmi3SetInt8: fmi3SetInt8TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int8, nv: usize) -> fmi3Status;
            fmi3SetUInt8: fmi3SetUInt8TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt8, nv: usize) -> fmi3Status;
            fmi3SetInt16: fmi3SetInt16TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int16, nv: usize) -> fmi3Status;
            fmi3SetUInt16: fmi3SetUInt16TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt16, nv: usize) -> fmi3Status;
            fmi3SetInt32: fmi3SetInt32TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int32, nv: usize) -> fmi3Status;
            fmi3SetUInt32: fmi3SetUInt32TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt32, nv: usize) -> fmi3Status;
            fmi3SetInt64: fmi3SetInt64TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Int64, nv: usize) -> fmi3Status;
            fmi3SetUInt64: fmi3SetUInt64TYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3UInt64, nv: usize) -> fmi3Status;
            fmi3SetBoolean: fmi3SetBooleanTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Boolean, nv: usize) -> fmi3Status;
            fmi3SetString: fmi3SetStringTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3String, nv: usize) -> fmi3Status;
            fmi3SetBinary: fmi3SetBinaryTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, sizes: *const usize, v: *const fmi3Binary, nv: usize) -> fmi3Status;
            fmi3SetClock: fmi3SetClockTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, v: *const fmi3Clock) -> fmi3Status;
            fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE (i: fmi3Instance, vr: fmi3ValueReference, n: *mut usize) -> fmi3Status;
            fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE (i: fmi3Instance, dependent: fmi3ValueReference, element: *mut usize, independents: *mut fmi3ValueReference, elements: *mut usize, kinds: *mut fmi3DependencyKind, n: usize) -> fmi3Status;
            fmi3GetFMUState: fmi3GetFMUStateTYPE (i: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status;
            fmi3SetFMUState: fmi3SetFMUStateTYPE (i: fmi3Instance, state: fmi3FMUState) -> fmi3Status;
            fmi3FreeFMUState: fmi3FreeFMUStateTYPE (i: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status;
            fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE (i: fmi3Instance, state: fmi3FMUState, size: *mut usize) -> fmi3Status;
            fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE (i: fmi3Instance, state: fmi3FMUState, bytes: *mut fmi3Byte, size: usize) -> fmi3Status;
            fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE (i: fmi3Instance, bytes: *const fmi3Byte, size: usize, state: *mut fmi3FMUState) -> fmi3Status;
            fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE (i: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) -> fmi3Status;
            fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE (i: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) -> fmi3Status;
            fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status;
            fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status;
            fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, shifts: *mut fmi3Float64) -> fmi3Status;
            fmi3GetShiftFraction: fmi3GetShiftFractionTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) -> fmi3Status;
            fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, intervals: *const fmi3Float64) -> fmi3Status;
            fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status;
            fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, shifts: *const fmi3Float64) -> fmi3Status;
            fmi3SetShiftFraction: fmi3SetShiftFractionTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status;
            fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE (i: fmi3Instance, need_update: *mut fmi3Boolean, terminate: *mut fmi3Boolean, nominals_changed: *mut fmi3Boolean, values_changed: *mut fmi3Boolean, next_defined: *mut fmi3Boolean, next: *mut fmi3Float64) -> fmi3Status;
            fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE (i: fmi3Instance, no_prior: fmi3Boolean, enter_event_mode: *mut fmi3Boolean, terminate: *mut fmi3Boolean) -> fmi3Status;
            fmi3SetTime: fmi3SetTimeTYPE (i: fmi3Instance, time: fmi3Float64) -> fmi3Status;
            fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE (i: fmi3Instance, x: *const fmi3Float64, nx: usize) -> fmi3Status;
            fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE (i: fmi3Instance, dx: *mut fmi3Float64, nx: usize) -> fmi3Status;
            fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE (i: fmi3Instance, indicators: *mut fmi3Float64, ni: usize) -> fmi3Status;
            fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE (i: fmi3Instance, x: *mut fmi3Float64, nx: usize) -> fmi3Status;
            fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE (i: fmi3Instance, nominals: *mut fmi3Float64, nx: usize) -> fmi3Status;
            fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE (i: fmi3Instance, n: *mut usize) -> fmi3Status;
            fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE (i: fmi3Instance, n: *mut usize) -> fmi3Status;
            fmi3EnterStepMode: fmi3EnterStepModeTYPE (i: fmi3Instance) -> fmi3Status;
            fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE (i: fmi3Instance, vr: *const fmi3ValueReference, n: usize, orders: *const fmi3Int32, v: *mut fmi3Float64, nv: usize) -> fmi3Status;
            fmi3DoStep: fmi3DoStepTYPE (i: fmi3Instance, point: fmi3Float64, h: fmi3Float64, no_prior: fmi3Boolean, event_needed: *mut fmi3Boolean, terminate: *mut fmi3Boolean, early: *mut fmi3Boolean, last: *mut fmi3Float64) -> fmi3Status;
            fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE (i: fmi3Instance, clock: fmi3ValueReference, time: fmi3Float64) -> fmi3Status;
        );
    };
    (@each $model:ty; $($name:ident : $check:ident ($($arg:ident : $ty:ty),*) -> $ret:ty;)*) => {
        #[cfg(feature = "export-fmi3")]
        #[allow(non_snake_case, unsafe_code, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod fmi3_symbols {
            use $crate::sys3::*;
            $(
                #[unsafe(no_mangle)]
                pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                    // SAFETY: the importer keeps the FMI 3.0 contract of this
                    // function, which is the contract of the one it calls.
                    unsafe { $crate::fmi3::ffi::$name::<super::Fmi3Model>($($arg),*) }
                }
            )*
            const _: () = {
                $(let _: $check = Some($name);)*
            };
        }
        #[cfg(feature = "export-fmi3")]
        type Fmi3Model = $model;
        #[cfg(feature = "export-fmi3")]
        impl $crate::fmi3::ffi::Built for $model {
            const TOKEN: Option<&'static str> = option_env!("FMU_INSTANTIATION_TOKEN");
        }
    };
}
