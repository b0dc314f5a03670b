//! FMI 2.0 Co-Simulation and Model Exchange: the model description and
//! the C functions, over the instance, state tables, variable table and
//! saved state that FMI 3.0 shares. [`export_fmi2!`](crate::export_fmi2)
//! exports them for one model, under a feature `export` of the model crate.

pub mod description;
// The C boundary, with FMI 3's and the shared one the crate's only `unsafe`.
#[allow(unsafe_code)]
#[doc(hidden)]
pub mod ffi;

/// Exports the FMI 2.0 Co-Simulation and Model Exchange C functions for
/// model `$model`, when
/// the invoking crate's feature `export` is on. Each takes its parameter
/// and return types from the standard's own header type for it, and calls
/// the generic function of its name in [`ffi`].
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::export_fmi2!(@each $model;
            fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE ();
            fmi2GetVersion: fmi2GetVersionTYPE ();
            fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE (c, on, n, categories);
            fmi2Instantiate: fmi2InstantiateTYPE (name, kind, guid, resources, functions, visible, on);
            fmi2FreeInstance: fmi2FreeInstanceTYPE (c);
            fmi2SetupExperiment: fmi2SetupExperimentTYPE (c, tolerance_defined, tolerance, start, stop_defined, stop);
            fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE (c);
            fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE (c);
            fmi2Terminate: fmi2TerminateTYPE (c);
            fmi2Reset: fmi2ResetTYPE (c);
            fmi2GetReal: fmi2GetRealTYPE (c, vr, n, value);
            fmi2GetInteger: fmi2GetIntegerTYPE (c, vr, n, value);
            fmi2GetBoolean: fmi2GetBooleanTYPE (c, vr, n, value);
            fmi2GetString: fmi2GetStringTYPE (c, vr, n, value);
            fmi2SetReal: fmi2SetRealTYPE (c, vr, n, value);
            fmi2SetInteger: fmi2SetIntegerTYPE (c, vr, n, value);
            fmi2SetBoolean: fmi2SetBooleanTYPE (c, vr, n, value);
            fmi2SetString: fmi2SetStringTYPE (c, vr, n, value);
            fmi2GetFMUstate: fmi2GetFMUstateTYPE (c, state);
            fmi2SetFMUstate: fmi2SetFMUstateTYPE (c, state);
            fmi2FreeFMUstate: fmi2FreeFMUstateTYPE (c, state);
            fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE (c, state, size);
            fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE (c, state, bytes, size);
            fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE (c, bytes, size, state);
            fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE (c, unknown, n_unknown, known, n_known, dv_known, dv_unknown);
            fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE (c, vr, n, order, value);
            fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE (c, vr, n, order, value);
            fmi2DoStep: fmi2DoStepTYPE (c, point, h, no_prior);
            fmi2CancelStep: fmi2CancelStepTYPE (c);
            fmi2GetStatus: fmi2GetStatusTYPE (c, kind, value);
            fmi2GetRealStatus: fmi2GetRealStatusTYPE (c, kind, value);
            fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE (c, kind, value);
            fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE (c, kind, value);
            fmi2GetStringStatus: fmi2GetStringStatusTYPE (c, kind, value);
            fmi2EnterEventMode: fmi2EnterEventModeTYPE (c);
            fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE (c, info);
            fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE (c);
            fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE (c, no_prior, enter_event_mode, terminate);
            fmi2SetTime: fmi2SetTimeTYPE (c, time);
            fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE (c, x, nx);
            fmi2GetDerivatives: fmi2GetDerivativesTYPE (c, dx, nx);
            fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE (c, indicators, ni);
            fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE (c, x, nx);
            fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE (c, nominal, nx);
        );
    };
    (@each $model:ty; $($name:ident : $header:ident ($($arg:ident),*);)*) => {
        #[cfg(feature = "export")]
        #[allow(non_snake_case, unsafe_code, clippy::missing_safety_doc)]
        mod fmi2_symbols {
            use $crate::sys::*;
            $($crate::__export_function!([$crate::fmi2::ffi], super::Fmi2Model, $name, $header, [$($arg)*]);)*
            const _: () = {
                $(let _: $header = Some($name);)*
            };
        }
        #[cfg(feature = "export")]
        type Fmi2Model = $model;
        #[cfg(feature = "export")]
        impl $crate::fmi2::ffi::Built for $model {
            const GUID: Option<&'static str> = option_env!("FMU_GUID");
        }
    };
}
