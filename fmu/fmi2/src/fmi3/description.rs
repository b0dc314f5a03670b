//! The FMI 3.0 model description, from the same variable table as the FMI
//! 2.0 one: the same names, value references, units, ranges and start
//! values, FMI 3's element per type (`Float64`, `Int32`, `Boolean`), and
//! the independent variable `time` that FMI 3 declares.

use std::fmt::Write;
use std::sync::Mutex;

use crate::description::{
    Tokens, causality_name, documentation, escape, initial, start_and_range, token,
    variability_name, write_categories, write_units,
};
use crate::{Causality, Model, Table, Variable, Version};

/// The instantiation token: a name-based UUID of this description itself,
/// made once per model type and process. (A table that does not check
/// out has no FMU to instantiate, and so no token worth the name.)
pub fn instantiation_token<M: Model>() -> &'static str {
    static MADE: Tokens = Mutex::new(Vec::new());
    token::<M>(&MADE, || {
        Table::<M>::new().map_or_else(|_| String::new(), |table| xml_with_token(&table, ""))
    })
}

/// The complete FMI 3.0 `modelDescription.xml`, once the table is checked.
pub fn model_description<M: Model>() -> Result<String, String> {
    let table = Table::<M>::new()?;
    Ok(xml_with_token(&table, instantiation_token::<M>()))
}

/// `documentation/index.html` of the FMI 3.0 FMU.
pub fn documentation_html<M: Model>() -> String {
    documentation::<M>(
        Version::Fmi3,
        ("instantiation token", instantiation_token::<M>()),
    )
}

fn xml_with_token<M: Model>(table: &Table<M>, token: &str) -> String {
    let info = &M::INFO;
    let fresh = M::default();
    let variables = M::variables();
    let mut x = String::new();
    let w = &mut x;
    // Writing to a String cannot fail.
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription
  fmiVersion="3.0"
  modelName="{}"
  instantiationToken="{}"
  description="{}"
  version="{}"
  generationTool="fmi2-export {} (FMI 3.0)"
  variableNamingConvention="flat">"#,
        escape(info.model_name),
        escape(token),
        escape(info.description),
        escape(info.version),
        env!("CARGO_PKG_VERSION"),
    );
    // What both interfaces say alike: many instances per process, FMU
    // states, no partial derivatives or per-element dependencies.
    let id = escape(info.model_identifier);
    let alike = r#"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false""#;
    let derivatives: Vec<&Variable<M>> = variables
        .iter()
        .filter(|v| v.derivative.is_some())
        .collect();
    if !derivatives.is_empty() {
        let _ = writeln!(
            w,
            r#"  <ModelExchange
    modelIdentifier="{id}"{alike}
    needsCompletedIntegratorStep="true"
    providesEvaluateDiscreteStates="false"/>"#
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation
    modelIdentifier="{id}"{alike}
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"
    providesEvaluateDiscreteStates="false"/>"#
    );
    write_units(w, info.units);
    // A unit reaches a variable through a type of that name, as the
    // Reference FMUs declare it: importers that read FMI 3 (the Rust `fmi`
    // crate's) know a unit only there.
    let _ = writeln!(w, "  <TypeDefinitions>");
    for unit in info.units {
        let _ = writeln!(
            w,
            r#"    <Float64Type name="{0}" unit="{0}"/>"#,
            escape(unit.name)
        );
    }
    let _ = writeln!(w, "  </TypeDefinitions>");
    write_categories::<M>(w, Version::Fmi3);
    let (start, stop, step) = info.default_experiment;
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{start}" stopTime="{stop}" stepSize="{step}"/>"#
    );
    let _ = writeln!(w, "  <ModelVariables>");
    let seconds = if info.units.iter().any(|u| u.name == "s") {
        r#" declaredType="s""#
    } else {
        ""
    };
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{}" causality="independent" variability="continuous" description="Simulation time"{seconds}/>"#,
        table.vr_after_last()
    );
    for v in variables {
        let initial = initial(v.causality);
        let mut attrs = start_and_range(v, &fresh);
        if !v.unit.is_empty() {
            let _ = write!(attrs, r#" declaredType="{}""#, escape(v.unit));
        }
        if let Some(state) = v.derivative {
            let _ = write!(attrs, r#" derivative="{state}""#);
        }
        let _ = writeln!(
            w,
            r#"    <{} name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{initial}{attrs}/>"#,
            v.access.type_name_in(Version::Fmi3),
            escape(v.name),
            v.vr,
            escape(v.description),
            causality_name(v.causality),
            variability_name(v),
        );
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let outputs: Vec<u32> = variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect();
    let derivative_vrs: Vec<u32> = derivatives.iter().map(|v| v.vr).collect();
    let states: Vec<u32> = derivatives.iter().filter_map(|v| v.derivative).collect();
    // Calculated at initialization: the outputs, the continuous states and
    // their derivatives, in the table's order.
    let initial: Vec<u32> = variables
        .iter()
        .map(|v| v.vr)
        .filter(|vr| outputs.contains(vr) || states.contains(vr) || derivative_vrs.contains(vr))
        .collect();
    let _ = writeln!(w, "  <ModelStructure>");
    for (element, unknowns) in [
        ("Output", &outputs),
        ("ContinuousStateDerivative", &derivative_vrs),
        ("InitialUnknown", &initial),
    ] {
        for vr in unknowns {
            let _ = writeln!(w, r#"    <{element} valueReference="{vr}"/>"#);
        }
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
