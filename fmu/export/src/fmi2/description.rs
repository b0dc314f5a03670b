//! The FMI 2.0 model description: `ScalarVariable`s numbered by their
//! index from 1, each with its type's element, and a model structure that
//! names them by that index.

use std::sync::Mutex;

use crate::description::{
    Element, Tokens, categories, default_experiment, documentation, interface, root,
    start_and_range, token, units, variable,
};
use crate::{Causality, Model, Table, Version};

/// What both interfaces say alike: many instances per process, no memory
/// callbacks, FMU states, no directional derivatives.
const ALIKE: &[(&str, &str)] = &[
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "false"),
];

const MODEL_EXCHANGE: &[(&str, &str)] = &[("completedIntegratorStepNotNeeded", "false")];

const CO_SIMULATION: &[(&str, &str)] = &[
    ("canHandleVariableCommunicationStepSize", "true"),
    ("canInterpolateInputs", "false"),
    ("maxOutputDerivativeOrder", "0"),
    ("canRunAsynchronuously", "false"),
];

/// The GUID: a name-based UUID of the model description itself, so it
/// changes whenever the interface does. Made once per model type and
/// process: writing and hashing the description took as long as a
/// hundred steps, and every instantiation checks it. A bundled FMU's
/// library carries it from its build ([`super::ffi::Built`]), since an
/// importer that loads the library anew for each instance would have it
/// made again each time.
pub fn guid<M: Model>() -> &'static str {
    static MADE: Tokens = Mutex::new(Vec::new());
    token::<M>(&MADE, || xml_with_guid::<M>(""))
}

/// The complete `modelDescription.xml`, once the variable table is checked.
pub fn model_description<M: Model>() -> Result<String, String> {
    Table::<M>::new()?;
    Ok(xml_with_guid::<M>(guid::<M>()))
}

/// Whether the model offers Model Exchange: its table has continuous states.
pub fn has_model_exchange<M: Model>() -> bool {
    Table::<M>::new().is_ok_and(|t| !t.states().is_empty())
}

/// `documentation/index.html`: every variable with its unit and meaning,
/// and the `platforms` the archive carries (each `binaries/` folder and
/// what it holds).
pub fn documentation_html<M: Model>(platforms: &[(&str, &str)]) -> String {
    documentation::<M>(Version::Fmi2, ("GUID", guid::<M>()), platforms)
}

fn xml_with_guid<M: Model>(guid: &str) -> String {
    let exchange = M::variables().iter().any(|v| v.derivative.is_some());
    root::<M>(Version::Fmi2, ("guid", guid))
        .attr("numberOfEventIndicators", 0)
        .children(exchange.then(|| interface::<M>("ModelExchange", ALIKE, MODEL_EXCHANGE)))
        .child(interface::<M>("CoSimulation", ALIKE, CO_SIMULATION))
        .child(units(M::INFO.units))
        .child(categories::<M>(Version::Fmi2))
        .child(default_experiment::<M>())
        .child(variables::<M>())
        .child(structure::<M>())
        .document()
}

/// The index of the variable at value reference `vr`, from 1.
fn index<M: Model>(vr: u32) -> Option<usize> {
    M::variables()
        .iter()
        .position(|v| v.vr == vr)
        .map(|i| i + 1)
}

fn variables<M: Model>() -> Element {
    let fresh = M::default();
    let rows = M::variables().iter().enumerate().map(|(i, v)| {
        let value = Element::new(v.access.type_name_in(Version::Fmi2))
            .attr_if("unit", (!v.unit.is_empty()).then_some(v.unit));
        let value = start_and_range(value, v, &fresh)
            .attr_if("derivative", v.derivative.and_then(index::<M>));
        variable(Element::new("ScalarVariable"), v)
            .comment(format!("index {}", i + 1))
            .child(value)
    });
    Element::new("ModelVariables").children(rows)
}

/// The outputs, the derivatives and the unknowns calculated at
/// initialization (the outputs, the continuous states and their
/// derivatives), each by index, in index order.
fn structure<M: Model>() -> Element {
    let variables = M::variables();
    let indices = |keep: &dyn Fn(usize) -> bool| -> Vec<usize> {
        (1..=variables.len()).filter(|&i| keep(i)).collect()
    };
    let outputs = indices(&|i| variables[i - 1].causality == Causality::Output);
    let derivatives = indices(&|i| variables[i - 1].derivative.is_some());
    let states: Vec<usize> = variables
        .iter()
        .filter_map(|v| v.derivative.and_then(index::<M>))
        .collect();
    let initial =
        indices(&|i| outputs.contains(&i) || states.contains(&i) || derivatives.contains(&i));
    let sections = [
        ("Outputs", outputs),
        ("Derivatives", derivatives),
        ("InitialUnknowns", initial),
    ];
    Element::new("ModelStructure").children(
        sections
            .into_iter()
            .filter(|(_, unknowns)| !unknowns.is_empty())
            .map(|(section, unknowns)| {
                Element::new(section).children(
                    unknowns
                        .into_iter()
                        .map(|i| Element::new("Unknown").attr("index", i)),
                )
            }),
    )
}
