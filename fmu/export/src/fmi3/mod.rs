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
/// crate's feature `export-fmi3` is on. Each takes its parameter and
/// return types from the standard's own header type for it, and calls the
/// generic function of its name in [`ffi`].
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::export_fmi3!(@each $model;
            fmi3GetVersion: fmi3GetVersionTYPE ();
            fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE (i, on, n, categories);
            fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE (name, token, resources, visible, on, env, log);
            fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE (name, token, resources, visible, on, event_mode, early, required, n_required, env, log, update);
            fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE (name, token, resources, visible, on, env, log, clock, lock, unlock);
            fmi3FreeInstance: fmi3FreeInstanceTYPE (i);
            fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE (i, tolerance_defined, tolerance, start, stop_defined, stop);
            fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE (i);
            fmi3EnterEventMode: fmi3EnterEventModeTYPE (i);
            fmi3Terminate: fmi3TerminateTYPE (i);
            fmi3Reset: fmi3ResetTYPE (i);
            fmi3GetFloat32: fmi3GetFloat32TYPE (i, vr, n, v, nv);
            fmi3GetFloat64: fmi3GetFloat64TYPE (i, vr, n, v, nv);
            fmi3GetInt8: fmi3GetInt8TYPE (i, vr, n, v, nv);
            fmi3GetUInt8: fmi3GetUInt8TYPE (i, vr, n, v, nv);
            fmi3GetInt16: fmi3GetInt16TYPE (i, vr, n, v, nv);
            fmi3GetUInt16: fmi3GetUInt16TYPE (i, vr, n, v, nv);
            fmi3GetInt32: fmi3GetInt32TYPE (i, vr, n, v, nv);
            fmi3GetUInt32: fmi3GetUInt32TYPE (i, vr, n, v, nv);
            fmi3GetInt64: fmi3GetInt64TYPE (i, vr, n, v, nv);
            fmi3GetUInt64: fmi3GetUInt64TYPE (i, vr, n, v, nv);
            fmi3GetBoolean: fmi3GetBooleanTYPE (i, vr, n, v, nv);
            fmi3GetString: fmi3GetStringTYPE (i, vr, n, v, nv);
            fmi3GetBinary: fmi3GetBinaryTYPE (i, vr, n, sizes, v, nv);
            fmi3GetClock: fmi3GetClockTYPE (i, vr, n, v);
            fmi3SetFloat32: fmi3SetFloat32TYPE (i, vr, n, v, nv);
            fmi3SetFloat64: fmi3SetFloat64TYPE (i, vr, n, v, nv);
            fmi3SetInt8: fmi3SetInt8TYPE (i, vr, n, v, nv);
            fmi3SetUInt8: fmi3SetUInt8TYPE (i, vr, n, v, nv);
            fmi3SetInt16: fmi3SetInt16TYPE (i, vr, n, v, nv);
            fmi3SetUInt16: fmi3SetUInt16TYPE (i, vr, n, v, nv);
            fmi3SetInt32: fmi3SetInt32TYPE (i, vr, n, v, nv);
            fmi3SetUInt32: fmi3SetUInt32TYPE (i, vr, n, v, nv);
            fmi3SetInt64: fmi3SetInt64TYPE (i, vr, n, v, nv);
            fmi3SetUInt64: fmi3SetUInt64TYPE (i, vr, n, v, nv);
            fmi3SetBoolean: fmi3SetBooleanTYPE (i, vr, n, v, nv);
            fmi3SetString: fmi3SetStringTYPE (i, vr, n, v, nv);
            fmi3SetBinary: fmi3SetBinaryTYPE (i, vr, n, sizes, v, nv);
            fmi3SetClock: fmi3SetClockTYPE (i, vr, n, v);
            fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE (i, vr, n);
            fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE (i, dependent, element, independents, elements, kinds, n);
            fmi3GetFMUState: fmi3GetFMUStateTYPE (i, state);
            fmi3SetFMUState: fmi3SetFMUStateTYPE (i, state);
            fmi3FreeFMUState: fmi3FreeFMUStateTYPE (i, state);
            fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE (i, state, size);
            fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE (i, state, bytes, size);
            fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE (i, bytes, size, state);
            fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE (i, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity);
            fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE (i, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity);
            fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE (i);
            fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE (i);
            fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE (i, vr, n, intervals, qualifiers);
            fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE (i, vr, n, counters, resolutions, qualifiers);
            fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE (i, vr, n, shifts);
            fmi3GetShiftFraction: fmi3GetShiftFractionTYPE (i, vr, n, counters, resolutions);
            fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE (i, vr, n, intervals);
            fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE (i, vr, n, counters, resolutions);
            fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE (i, vr, n, shifts);
            fmi3SetShiftFraction: fmi3SetShiftFractionTYPE (i, vr, n, counters, resolutions);
            fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE (i);
            fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE (i, need_update, terminate, nominals_changed, values_changed, next_defined, next);
            fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE (i);
            fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE (i, no_prior, enter_event_mode, terminate);
            fmi3SetTime: fmi3SetTimeTYPE (i, time);
            fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE (i, x, nx);
            fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE (i, dx, nx);
            fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE (i, indicators, ni);
            fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE (i, x, nx);
            fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE (i, nominals, nx);
            fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE (i, n);
            fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE (i, n);
            fmi3EnterStepMode: fmi3EnterStepModeTYPE (i);
            fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE (i, vr, n, orders, v, nv);
            fmi3DoStep: fmi3DoStepTYPE (i, point, h, no_prior, event_needed, terminate, early, last);
            fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE (i, clock, time);
        );
    };
    (@each $model:ty; $($name:ident : $header:ident ($($arg:ident),*);)*) => {
        #[cfg(feature = "export-fmi3")]
        #[allow(non_snake_case, unsafe_code, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod fmi3_symbols {
            use $crate::sys3::*;
            $($crate::__export_function!([$crate::fmi3::ffi], super::Fmi3Model, $name, $header, [$($arg)*]);)*
            const _: () = {
                $(let _: $header = Some($name);)*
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
