//! The model description (`modelDescription.xml`) and the FMU's HTML
//! documentation, both generated from the model's variable table so that
//! they can never disagree with the code.

use std::any::TypeId;
use std::fmt::Write;
use std::sync::Mutex;

use super::{Access, Category, Causality, Model, Table, Variable, Version};

/// Attribute-safe text.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(ch),
        }
    }
    out
}

pub(crate) fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

/// Only Real variables can change continuously; others change at events.
pub(crate) fn variability_name<M>(v: &Variable<M>) -> &'static str {
    match (v.causality, &v.access) {
        (Causality::Parameter, _) => "fixed",
        (_, Access::Real { .. }) => "continuous",
        _ => "discrete",
    }
}

/// The start value of a variable: what a fresh model holds. Calculated
/// variables (outputs, locals) have none (initial = "calculated").
pub fn start_value<M: Model>(v: &Variable<M>, fresh: &M) -> Option<String> {
    v.is_settable().then(|| match v.access {
        Access::Real { get, .. } => format!("{}", get(fresh)),
        Access::Integer { get, .. } => format!("{}", get(fresh)),
        Access::Boolean { get, .. } => format!("{}", get(fresh)),
    })
}

/// The `initial` attribute of a variable of `causality`, alike in FMI 2.0
/// and 3.0: parameters are exact, what the model calculates is calculated.
pub(crate) fn initial(causality: Causality) -> &'static str {
    match causality {
        Causality::Parameter => r#" initial="exact""#,
        Causality::Input => "",
        Causality::Output | Causality::Local => r#" initial="calculated""#,
    }
}

/// The `start`, `min` and `max` attributes of a variable, as far as it has
/// them.
pub(crate) fn start_and_range<M: Model>(v: &Variable<M>, fresh: &M) -> String {
    let mut attrs = String::new();
    if let Some(start) = start_value(v, fresh) {
        let _ = write!(attrs, r#" start="{start}""#);
    }
    if let Some(min) = v.min {
        let _ = write!(attrs, r#" min="{min}""#);
    }
    if let Some(max) = v.max {
        let _ = write!(attrs, r#" max="{max}""#);
    }
    attrs
}

/// The instantiation token: a name-based UUID of the model description
/// itself, so it changes whenever the interface does. Made once per model
/// type and process: writing and hashing the description took as long as
/// a hundred steps, and every instantiation checks it. A bundled FMU's
/// library carries it from its build ([`crate::ffi::Built`]), since an
/// importer that loads the library anew for each instance would have it
/// made again each time.
pub fn guid<M: Model>() -> &'static str {
    static MADE: Tokens = Mutex::new(Vec::new());
    token::<M>(&MADE, || xml_with_guid::<M>(""))
}

/// The tokens made so far, one per model type.
pub(crate) type Tokens = Mutex<Vec<(TypeId, &'static str)>>;

/// Model `M`'s token in `made`, a name-based UUID of `body` (a description
/// without its token), made on first use.
pub(crate) fn token<M: Model>(made: &Tokens, body: impl FnOnce() -> String) -> &'static str {
    let mut made = made.lock().unwrap_or_else(|e| e.into_inner());
    let model = TypeId::of::<M>();
    if let Some((_, token)) = made.iter().find(|(t, _)| *t == model) {
        return token;
    }
    let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, body().as_bytes());
    let token: &'static str = Box::leak(format!("{{{id}}}").into_boxed_str());
    made.push((model, token));
    token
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

fn xml_with_guid<M: Model>(guid: &str) -> String {
    let info = &M::INFO;
    let fresh = M::default();
    let variables = M::variables();
    // The index of a variable in the description, from 1.
    let index = |vr: u32| variables.iter().position(|v| v.vr == vr).map(|i| i + 1);
    let derivatives: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.derivative.is_some())
        .map(|(i, _)| i + 1)
        .collect();
    let states: Vec<usize> = variables
        .iter()
        .filter_map(|v| v.derivative.and_then(index))
        .collect();
    let mut x = String::new();
    let w = &mut x;
    // Writing to a String cannot fail.
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription
  fmiVersion="2.0"
  modelName="{}"
  guid="{}"
  description="{}"
  version="{}"
  generationTool="fmi2-export {}"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">"#,
        escape(info.model_name),
        escape(guid),
        escape(info.description),
        escape(info.version),
        env!("CARGO_PKG_VERSION"),
    );
    // What both interfaces say alike: many instances per process, no memory
    // callbacks, FMU states, no directional derivatives.
    let id = escape(info.model_identifier);
    let alike = r#"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false""#;
    if !derivatives.is_empty() {
        let _ = writeln!(
            w,
            r#"  <ModelExchange
    modelIdentifier="{id}"{alike}
    completedIntegratorStepNotNeeded="false"/>"#
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation
    modelIdentifier="{id}"{alike}
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"/>"#
    );
    write_units(w, info.units);
    write_categories::<M>(w, Version::Fmi2);
    let (start, stop, step) = info.default_experiment;
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{start}" stopTime="{stop}" stepSize="{step}"/>"#
    );
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in variables.iter().enumerate() {
        let initial = initial(v.causality);
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{initial}>"#,
            escape(v.name),
            v.vr,
            escape(v.description),
            causality_name(v.causality),
            variability_name(v),
        );
        let mut attrs = String::new();
        if !v.unit.is_empty() {
            let _ = write!(attrs, r#" unit="{}""#, escape(v.unit));
        }
        attrs += &start_and_range(v, &fresh);
        if let Some(state) = v.derivative.and_then(index) {
            let _ = write!(attrs, r#" derivative="{state}""#);
        }
        let _ = writeln!(
            w,
            "      <{}{attrs}/>",
            v.access.type_name_in(Version::Fmi2)
        );
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let outputs: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    // Calculated at initialization: the outputs, the continuous states and
    // their derivatives, in index order.
    let mut initial: Vec<usize> = [&outputs[..], &states, &derivatives].concat();
    initial.sort_unstable();
    initial.dedup();
    let _ = writeln!(w, "  <ModelStructure>");
    for (section, unknowns) in [
        ("Outputs", &outputs),
        ("Derivatives", &derivatives),
        ("InitialUnknowns", &initial),
    ] {
        if unknowns.is_empty() {
            continue;
        }
        let _ = writeln!(w, "    <{section}>");
        for index in unknowns {
            let _ = writeln!(w, r#"      <Unknown index="{index}"/>"#);
        }
        let _ = writeln!(w, "    </{section}>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// `<UnitDefinitions>`, alike in FMI 2.0 and 3.0.
pub(crate) fn write_units(w: &mut String, units: &[crate::Unit]) {
    let _ = writeln!(w, "  <UnitDefinitions>");
    for unit in units {
        let base: String = unit
            .base
            .iter()
            .map(|(name, exp)| format!(r#" {name}="{exp}""#))
            .collect();
        if base.is_empty() {
            let _ = writeln!(w, r#"    <Unit name="{}"/>"#, escape(unit.name));
        } else {
            let _ = writeln!(
                w,
                r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#,
                escape(unit.name)
            );
        }
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
}

/// `<LogCategories>`, in `version`'s words.
pub(crate) fn write_categories<M: Model>(w: &mut String, version: Version) {
    let _ = writeln!(w, "  <LogCategories>");
    for c in Category::ALL {
        let _ = writeln!(
            w,
            r#"    <Category name="{}" description="{}"/>"#,
            c.name(),
            escape(&c.description::<M>(version))
        );
    }
    let _ = writeln!(w, "  </LogCategories>");
}

/// `documentation/index.html`: every variable with its unit and meaning.
pub fn documentation_html<M: Model>() -> String {
    documentation::<M>(Version::Fmi2, ("GUID", guid::<M>()))
}

/// The documentation of `version`'s FMU, whose description carries `token`
/// (the attribute's name and value).
pub(crate) fn documentation<M: Model>(version: Version, token: (&str, &str)) -> String {
    let info = &M::INFO;
    let fresh = M::default();
    let mut h = String::new();
    let w = &mut h;
    let _ = writeln!(
        w,
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{name} FMU</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 2em auto; }}
table {{ border-collapse: collapse; }}
th, td {{ border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: left; }}
th {{ background: #eee; }}
</style>
</head>
<body>
<h1>{name}</h1>
<p>{description}</p>
<p>{fmi} {interfaces}, model identifier <code>{id}</code>, version {version}, {token_name} <code>{token}</code>.</p>"#,
        fmi = version.name(),
        token_name = token.0,
        interfaces = if has_model_exchange::<M>() {
            "Co-Simulation and Model Exchange"
        } else {
            "Co-Simulation"
        },
        name = escape(info.model_name),
        description = escape(info.description),
        id = escape(info.model_identifier),
        version = escape(info.version),
        token = escape(token.1),
    );
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
        ("Continuous states and derivatives", Causality::Local),
    ] {
        if !M::variables().iter().any(|v| v.causality == causality) {
            continue;
        }
        let _ = writeln!(w, "<h2>{title}</h2>");
        let _ = writeln!(
            w,
            "<table>\n<tr><th>Name</th><th>Value reference</th><th>Type</th><th>Unit</th><th>Start</th><th>Range</th><th>Meaning</th></tr>"
        );
        for v in M::variables().iter().filter(|v| v.causality == causality) {
            let range = match (v.min, v.max) {
                (None, None) => String::new(),
                (min, max) => format!(
                    "{} .. {}",
                    min.map_or("-inf".into(), |m| m.to_string()),
                    max.map_or("inf".into(), |m| m.to_string())
                ),
            };
            let _ = writeln!(
                w,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(v.name),
                v.vr,
                v.access.type_name_in(version),
                escape(v.unit),
                start_value(v, &fresh).unwrap_or_default(),
                range,
                escape(v.description)
            );
        }
        let _ = writeln!(w, "</table>");
    }
    let _ = writeln!(w, "<h2>Log categories</h2>\n<ul>");
    for c in Category::ALL {
        let _ = writeln!(
            w,
            "<li><code>{}</code>: {}</li>",
            c.name(),
            escape(&c.description::<M>(version))
        );
    }
    let _ = writeln!(w, "</ul>\n</body>\n</html>");
    h
}
