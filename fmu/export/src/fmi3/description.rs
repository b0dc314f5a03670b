//! The FMI 3.0 model description, from the same variable table as the FMI
//! 2.0 one: the same names, value references, units, ranges and start
//! values, FMI 3's element per type (`Float64`, `Int32`, `Boolean`), and
//! the independent variable `time` that FMI 3 declares.

use std::sync::Mutex;

use crate::description::{
    Element, Tokens, categories, default_experiment, documentation, interface, root,
    start_and_range, token, units, variable,
};
use crate::{Causality, Model, Table, Version};

/// What both interfaces say alike: many instances per process, FMU
/// states, no partial derivatives or per-element dependencies.
const ALIKE: &[(&str, &str)] = &[
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
];

const MODEL_EXCHANGE: &[(&str, &str)] = &[
    ("needsCompletedIntegratorStep", "true"),
    ("providesEvaluateDiscreteStates", "false"),
];

const CO_SIMULATION: &[(&str, &str)] = &[
    ("canHandleVariableCommunicationStepSize", "true"),
    ("maxOutputDerivativeOrder", "0"),
    ("providesIntermediateUpdate", "false"),
    ("mightReturnEarlyFromDoStep", "false"),
    ("canReturnEarlyAfterIntermediateUpdate", "false"),
    ("hasEventMode", "false"),
    ("providesEvaluateDiscreteStates", "false"),
];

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

/// `documentation/index.html` of the FMI 3.0 FMU, with the `platforms`
/// the archive carries (each `binaries/` folder and what it holds).
pub fn documentation_html<M: Model>(platforms: &[(&str, &str)]) -> String {
    documentation::<M>(
        Version::Fmi3,
        ("instantiation token", instantiation_token::<M>()),
        platforms,
    )
}

fn xml_with_token<M: Model>(table: &Table<M>, token: &str) -> String {
    let exchange = M::variables().iter().any(|v| v.derivative.is_some());
    root::<M>(Version::Fmi3, ("instantiationToken", token))
        .children(exchange.then(|| interface::<M>("ModelExchange", ALIKE, MODEL_EXCHANGE)))
        .child(interface::<M>("CoSimulation", ALIKE, CO_SIMULATION))
        .child(units(M::INFO.units))
        .child(types::<M>())
        .child(categories::<M>(Version::Fmi3))
        .child(default_experiment::<M>())
        .child(variables(table))
        .child(structure::<M>())
        .document()
}

/// A unit reaches a variable through a type of that name, as the
/// Reference FMUs declare it: importers that read FMI 3 (the Rust `fmi`
/// crate's) know a unit only there.
fn types<M: Model>() -> Element {
    Element::new("TypeDefinitions").children(M::INFO.units.iter().map(|unit| {
        Element::new("Float64Type")
            .attr("name", unit.name)
            .attr("unit", unit.name)
    }))
}

/// `time` at the value reference after the table's last, then the table.
fn variables<M: Model>(table: &Table<M>) -> Element {
    let fresh = M::default();
    let seconds = M::INFO.units.iter().any(|u| u.name == "s");
    let time = Element::new("Float64")
        .attr("name", "time")
        .attr("valueReference", table.vr_after_last())
        .attr("causality", "independent")
        .attr("variability", "continuous")
        .attr("description", "Simulation time")
        .attr_if("declaredType", seconds.then_some("s"));
    let rows = M::variables().iter().map(|v| {
        let element = variable(Element::new(v.access.type_name_in(Version::Fmi3)), v);
        start_and_range(element, v, &fresh)
            .attr_if("declaredType", (!v.unit.is_empty()).then_some(v.unit))
            .attr_if("derivative", v.derivative)
    });
    Element::new("ModelVariables").child(time).children(rows)
}

/// The outputs, the derivatives and the unknowns calculated at
/// initialization (the outputs, the continuous states and their
/// derivatives), by value reference, in the table's order.
fn structure<M: Model>() -> Element {
    let variables = M::variables();
    let outputs: Vec<u32> = variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect();
    let derivatives: Vec<u32> = variables
        .iter()
        .filter(|v| v.derivative.is_some())
        .map(|v| v.vr)
        .collect();
    let states: Vec<u32> = variables.iter().filter_map(|v| v.derivative).collect();
    let initial: Vec<u32> = variables
        .iter()
        .map(|v| v.vr)
        .filter(|vr| outputs.contains(vr) || states.contains(vr) || derivatives.contains(vr))
        .collect();
    let unknowns = [
        ("Output", outputs),
        ("ContinuousStateDerivative", derivatives),
        ("InitialUnknown", initial),
    ];
    Element::new("ModelStructure").children(unknowns.into_iter().flat_map(|(element, vrs)| {
        vrs.into_iter()
            .map(move |vr| Element::new(element).attr("valueReference", vr))
    }))
}
