//! A system of FMUs as an SSP 1.0 archive describes it (`SystemStructure.ssd`
//! with the FMUs under `resources/`), stepped by a fixed-step Jacobi master:
//! every FMU steps from the same instant, then each connection copies its
//! output to its input. libcosim's fixed-step algorithm, ecos and fmpy.ssp
//! step the same way.

use std::io::Read;
use std::path::Path;

use anyhow::{Context, Result, bail};

use crate::kernel::signal::series::TimeSeries;
use crate::kernel::sim::cosim::{
    Causality, Fmu, Instance, Variable, check_finite, check_timing, steps,
};

/// The largest SSP archive read, bytes: FMUs are megabytes, not gigabytes.
const MAX_ARCHIVE: u64 = 1 << 30;

/// One FMU of the system, with the parameter values the SSD binds.
struct Component {
    name: String,
    fmu: Fmu,
    parameters: Vec<(String, f64)>,
}

/// An end of a connection: a component and its variable.
#[derive(Clone, Debug)]
struct Port {
    component: usize,
    var: Variable,
}

struct Connection {
    from: Port,
    to: Port,
}

/// A system read from an SSP archive.
pub struct System {
    pub name: String,
    /// The SSD's default stop time, s, if it gives one.
    pub stop_time: Option<f64>,
    components: Vec<Component>,
    connections: Vec<Connection>,
    /// The outputs the SSD declares as connectors, `component.variable`.
    outputs: Vec<String>,
    /// The unpacked archive, which the imported FMUs were read from.
    _unpacked: tempfile::TempDir,
}

/// One run of a system.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemRun {
    /// Values set over the SSD's: `component.variable`, or a bare name for
    /// every component that has it.
    pub overrides: Vec<(String, f64)>,
    pub stop_time: f64,
    /// Sampling interval of the recorded channels, s.
    pub step: f64,
    /// Communication steps per sampling interval: the FMUs exchange their
    /// signals this many times per recorded sample (1: at every sample).
    pub exchanges: usize,
    /// What to record, `component.variable`; empty: every output connector.
    pub channels: Vec<String>,
}

impl System {
    /// Reads the archive, imports its FMUs and checks every connection
    /// against their model descriptions.
    pub fn open(ssp: &Path) -> Result<System> {
        let unpacked = tempfile::tempdir().context("cannot make a folder to unpack into")?;
        unpack(ssp, unpacked.path())?;
        let ssd_path = unpacked.path().join("SystemStructure.ssd");
        let text = std::fs::read_to_string(&ssd_path)
            .with_context(|| format!("{} holds no SystemStructure.ssd", ssp.display()))?;
        let described =
            read_ssd(&text).with_context(|| format!("{}: SystemStructure.ssd", ssp.display()))?;
        let mut components = Vec::new();
        for c in described.components {
            if components.iter().any(|o: &Component| o.name == c.name) {
                bail!("two components are named {}", c.name);
            }
            let path = unpacked.path().join(&c.source);
            if c.source.contains("..") || !path.is_file() {
                bail!(
                    "component {}: its source {} is not in the archive",
                    c.name,
                    c.source
                );
            }
            let fmu = Fmu::open(&path).with_context(|| format!("component {}", c.name))?;
            for (name, _) in &c.parameters {
                fmu.variable(name)
                    .with_context(|| format!("component {}: parameter {name}", c.name))?;
            }
            components.push(Component {
                name: c.name,
                fmu,
                parameters: c.parameters,
            });
        }
        let system = System {
            name: described.name,
            stop_time: described.stop_time,
            connections: Vec::new(),
            outputs: Vec::new(),
            components,
            _unpacked: unpacked,
        };
        let connections = described
            .connections
            .iter()
            .map(|c| system.connect(c))
            .collect::<Result<Vec<_>>>()?;
        for (i, c) in connections.iter().enumerate() {
            if let Some(other) = connections[..i].iter().find(|o| same(&o.to, &c.to)) {
                bail!(
                    "{} is driven by both {} and {}",
                    system.port_name(&c.to),
                    system.port_name(&other.from),
                    system.port_name(&c.from)
                );
            }
        }
        let mut outputs = Vec::new();
        for (component, connector) in &described.outputs {
            let port = system.port(component, connector)?;
            let name = format!("{component}.{connector}");
            if port.var.causality != Causality::Output {
                bail!(
                    "the connector {name} is declared an output, but the FMU's variable is not one"
                );
            }
            outputs.push(name);
        }
        Ok(System {
            connections,
            outputs,
            ..system
        })
    }

    /// The FMU of component `name`.
    pub fn fmu_of(&self, name: &str) -> Result<&Fmu> {
        Ok(&self.components[self.component_index(name)?].fmu)
    }

    fn component_index(&self, component: &str) -> Result<usize> {
        self.components
            .iter()
            .position(|c| c.name == component)
            .with_context(|| {
                let known: Vec<_> = self.component_names().collect();
                format!(
                    "the system has no component '{component}' (it has {})",
                    known.join(", ")
                )
            })
    }

    pub fn component_names(&self) -> impl Iterator<Item = &str> {
        self.components.iter().map(|c| c.name.as_str())
    }

    fn port(&self, component: &str, variable: &str) -> Result<Port> {
        let index = self.component_index(component)?;
        let var = self.components[index]
            .fmu
            .variable(variable)
            .with_context(|| format!("{component}.{variable}"))?;
        Ok(Port {
            component: index,
            var,
        })
    }

    /// What `name` sets: `component.variable`, or a bare variable name,
    /// which sets that variable in every component that has it (the speed
    /// `V` of the road and of the car, say).
    fn targets(&self, name: &str) -> Result<Vec<(usize, String)>> {
        if let Some((component, variable)) = name.split_once('.')
            && self.component_names().any(|c| c == component)
        {
            let port = self.port(component, variable)?;
            return Ok(vec![(port.component, variable.to_string())]);
        }
        let targets: Vec<_> = self
            .components
            .iter()
            .enumerate()
            .filter(|(_, c)| c.fmu.variable(name).is_ok())
            .map(|(i, _)| (i, name.to_string()))
            .collect();
        if targets.is_empty() {
            let known: Vec<_> = self.component_names().collect();
            bail!(
                "no component of the system has a variable '{name}' (components: {})",
                known.join(", ")
            );
        }
        Ok(targets)
    }

    fn port_name(&self, port: &Port) -> String {
        format!("{}.{}", self.components[port.component].name, port.var.name)
    }

    /// Checks one connection: an output to an input of the same type.
    fn connect(&self, c: &Described) -> Result<Connection> {
        let from = self.port(&c.start.0, &c.start.1)?;
        let to = self.port(&c.end.0, &c.end.1)?;
        let (a, b) = (self.port_name(&from), self.port_name(&to));
        if from.var.causality != Causality::Output {
            bail!(
                "connection {a} -> {b}: {a} is not an output (it is {:?})",
                from.var.causality
            );
        }
        if to.var.causality != Causality::Input {
            bail!(
                "connection {a} -> {b}: {b} is not an input (it is {:?})",
                to.var.causality
            );
        }
        if from.var.kind != to.var.kind {
            bail!(
                "connection {a} -> {b}: {a} is {} and {b} is {}",
                from.var.kind.name(),
                to.var.kind.name()
            );
        }
        Ok(Connection { from, to })
    }

    /// Runs the system from 0 to `run.stop_time` in steps of `run.step`.
    /// The connections are applied in initialization mode, so that each FMU
    /// starts from the inputs the others give it (twice, so that they pass
    /// round a loop of two: the car's velocities to the controller, its
    /// forces back; libcosim and ecos pass them too), once after it, then
    /// after every step. Each channel is recorded straight after the step,
    /// before the connections, as libcosim, ecos and fmpy sample it: an
    /// output that depends directly on an input shows the input of the step
    /// just taken.
    pub fn simulate(&self, run: &SystemRun) -> Result<TimeSeries> {
        let (stop, step, ex) = (run.stop_time, run.step, run.exchanges);
        check_timing(stop, step, ex)?;
        check_finite(&run.overrides)?;
        let mut start_values: Vec<Vec<(String, f64)>> = self
            .components
            .iter()
            .map(|c| c.parameters.clone())
            .collect();
        for (name, value) in &run.overrides {
            for (component, variable) in self.targets(name)? {
                start_values[component].push((variable, *value));
            }
        }
        let names = if run.channels.is_empty() {
            self.outputs.clone()
        } else {
            run.channels.clone()
        };
        let channels = names
            .iter()
            .map(|name| {
                let (component, variable) = split(name)?;
                self.port(component, variable)
            })
            .collect::<Result<Vec<_>>>()?;
        let mut instances: Vec<Instance> = self
            .components
            .iter()
            .zip(&start_values)
            .map(|(c, values)| c.fmu.initialize(&c.name, values, stop))
            .collect::<Result<_>>()?;
        self.transfer(&mut instances)?;
        self.transfer(&mut instances)?;
        for instance in &mut instances {
            instance.end_initialization()?;
        }
        let steps = steps(stop, step);
        // The instant of exchange j: samples fall exactly on multiples of
        // the step, as in a run without exchanges between them.
        let at = |j: usize| {
            if j % ex == 0 {
                (j / ex) as f64 * step
            } else {
                j as f64 * (step / ex as f64)
            }
        };
        let mut series = TimeSeries {
            time: Vec::with_capacity(steps + 1),
            channels: names
                .iter()
                .map(|n| (n.clone(), Vec::with_capacity(steps + 1)))
                .collect(),
        };
        let sample = |instances: &mut [Instance], series: &mut TimeSeries, t: f64| -> Result<()> {
            series.time.push(t);
            for (port, (_, samples)) in channels.iter().zip(&mut series.channels) {
                samples.push(instances[port.component].get(&port.var)?);
            }
            Ok(())
        };
        self.transfer(&mut instances)?;
        sample(&mut instances, &mut series, 0.0)?;
        for j in 1..=steps * ex {
            for instance in &mut instances {
                instance.step(at(j - 1), at(j) - at(j - 1))?;
            }
            if j % ex == 0 {
                sample(&mut instances, &mut series, at(j))?;
            }
            self.transfer(&mut instances)?;
        }
        for instance in &mut instances {
            instance.terminate()?;
        }
        Ok(series)
    }

    /// `run` recording its channels, bare variable names, from `component`,
    /// and naming them in the series as that component's FMU does: the
    /// car's channels as a model trained on the car alone knows them.
    pub fn simulate_component(&self, run: &SystemRun, component: &str) -> Result<TimeSeries> {
        let prefixed = SystemRun {
            channels: run
                .channels
                .iter()
                .map(|c| format!("{component}.{c}"))
                .collect(),
            ..run.clone()
        };
        let mut series = self.simulate(&prefixed)?;
        for ((name, _), bare) in series.channels.iter_mut().zip(&run.channels) {
            name.clone_from(bare);
        }
        Ok(series)
    }

    /// Reads every connection's output, then sets every input: all inputs
    /// see the outputs of the same instant.
    fn transfer(&self, instances: &mut [Instance]) -> Result<()> {
        let values = self
            .connections
            .iter()
            .map(|c| instances[c.from.component].get(&c.from.var))
            .collect::<Result<Vec<_>>>()?;
        for (c, value) in self.connections.iter().zip(values) {
            instances[c.to.component].set(&c.to.var, value)?;
        }
        Ok(())
    }
}

fn same(a: &Port, b: &Port) -> bool {
    a.component == b.component && a.var.vr == b.var.vr
}

/// `component.variable`, split at the first dot (variable names may hold
/// dots, component names may not).
fn split(name: &str) -> Result<(&str, &str)> {
    name.split_once('.')
        .filter(|(c, v)| !c.is_empty() && !v.is_empty())
        .with_context(|| format!("'{name}' is not component.variable"))
}

/// Unpacks the archive's files, refusing paths that leave `into`.
fn unpack(ssp: &Path, into: &Path) -> Result<()> {
    let file =
        std::fs::File::open(ssp).with_context(|| format!("cannot open {}", ssp.display()))?;
    let mut archive = zip::ZipArchive::new(file)
        .with_context(|| format!("{} is not an SSP archive (a zip file)", ssp.display()))?;
    let mut total = 0u64;
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i)?;
        let Some(relative) = entry.enclosed_name() else {
            bail!(
                "{}: entry {} leaves the archive",
                ssp.display(),
                entry.name()
            );
        };
        let path = into.join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&path)?;
            continue;
        }
        total += entry.size();
        if total > MAX_ARCHIVE {
            bail!("{} unpacks to more than {MAX_ARCHIVE} bytes", ssp.display());
        }
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let mut bytes = Vec::with_capacity(entry.size() as usize);
        entry.by_ref().take(MAX_ARCHIVE).read_to_end(&mut bytes)?;
        std::fs::write(&path, bytes)?;
    }
    Ok(())
}

/// A connection as the SSD names it: (component, connector) at each end.
struct Described {
    start: (String, String),
    end: (String, String),
}

struct DescribedComponent {
    name: String,
    source: String,
    parameters: Vec<(String, f64)>,
}

struct DescribedSystem {
    name: String,
    stop_time: Option<f64>,
    components: Vec<DescribedComponent>,
    connections: Vec<Described>,
    /// Connectors of kind output, (component, connector).
    outputs: Vec<(String, String)>,
}

const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The parts of an SSD this master runs: one flat system of FMU components
/// with inline parameter values and connections between them. Anything
/// else it would have to ignore is refused instead.
fn read_ssd(text: &str) -> Result<DescribedSystem> {
    let doc = roxmltree::Document::parse(text).context("not well-formed XML")?;
    let root = doc.root_element();
    if !root.has_tag_name((SSD, "SystemStructureDescription")) {
        bail!("the root is not an SSP 1.0 SystemStructureDescription");
    }
    let system = children(root, SSD, "System")
        .into_iter()
        .next()
        .context("no <System>")?;
    let mut components = Vec::new();
    let mut outputs = Vec::new();
    for elements in children(system, SSD, "Elements") {
        for element in elements.children().filter(|n| n.is_element()) {
            components.push(read_component(element, &mut outputs)?);
        }
    }
    let mut connections = Vec::new();
    for list in children(system, SSD, "Connections") {
        for c in children(list, SSD, "Connection") {
            connections.push(read_connection(c)?);
        }
    }
    let stop_time = children(root, SSD, "DefaultExperiment")
        .first()
        .and_then(|e| e.attribute("stopTime"))
        .map(|v| {
            v.parse::<f64>()
                .context("DefaultExperiment stopTime is not a number")
        })
        .transpose()?;
    Ok(DescribedSystem {
        name: attr(system, "name")?,
        stop_time,
        components,
        connections,
        outputs,
    })
}

/// One `<Component>`: an FMU, its inline parameter values, and its output
/// connectors added to `outputs`.
fn read_component(
    element: roxmltree::Node,
    outputs: &mut Vec<(String, String)>,
) -> Result<DescribedComponent> {
    if !element.has_tag_name((SSD, "Component")) {
        bail!(
            "<{}>: only FMU components are supported, not nested systems",
            element.tag_name().name()
        );
    }
    let name = attr(element, "name")?;
    if name.contains('.') {
        bail!("component name '{name}' holds a dot");
    }
    let kind = element
        .attribute("type")
        .unwrap_or("application/x-fmu-sharedlibrary");
    if kind != "application/x-fmu-sharedlibrary" {
        bail!("component {name} is of type {kind}, not an FMU");
    }
    for connectors in children(element, SSD, "Connectors") {
        for connector in children(connectors, SSD, "Connector") {
            if connector.attribute("kind") == Some("output") {
                outputs.push((name.clone(), attr(connector, "name")?));
            }
        }
    }
    let mut parameters = Vec::new();
    for bindings in children(element, SSD, "ParameterBindings") {
        for binding in children(bindings, SSD, "ParameterBinding") {
            if binding.attribute("source").is_some() {
                bail!("component {name}: parameter values from a file are not supported");
            }
            for parameter in binding
                .descendants()
                .filter(|n| n.has_tag_name((SSV, "Parameter")))
            {
                let pname = attr(parameter, "name")?;
                parameters.push((pname.clone(), parameter_value(parameter, &name, &pname)?));
            }
        }
    }
    Ok(DescribedComponent {
        source: attr(element, "source")?,
        name,
        parameters,
    })
}

/// One `<Connection>` between two components' connectors.
fn read_connection(c: roxmltree::Node) -> Result<Described> {
    let end = |element: &str, connector: &str| -> Result<(String, String)> {
        match c.attribute(element) {
            Some(e) => Ok((e.to_string(), attr(c, connector)?)),
            None => bail!(
                "a connection to the system's own connector {} is not supported",
                c.attribute(connector).unwrap_or("?")
            ),
        }
    };
    Ok(Described {
        start: end("startElement", "startConnector")?,
        end: end("endElement", "endConnector")?,
    })
}

/// The child elements of `node` named `tag` in namespace `ns`.
fn children<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    ns: &str,
    tag: &str,
) -> Vec<roxmltree::Node<'a, 'i>> {
    node.children()
        .filter(|n| n.has_tag_name((ns, tag)))
        .collect()
}

fn attr(node: roxmltree::Node<'_, '_>, name: &str) -> Result<String> {
    node.attribute(name)
        .map(str::to_string)
        .with_context(|| format!("<{}> has no {name}", node.tag_name().name()))
}

/// An `ssv:Parameter`'s value as a number: Real, Integer, or Boolean (1, 0).
fn parameter_value(parameter: roxmltree::Node<'_, '_>, component: &str, name: &str) -> Result<f64> {
    let value = parameter
        .children()
        .find(|n| n.is_element())
        .with_context(|| format!("component {component}: parameter {name} has no value"))?;
    let text = value
        .attribute("value")
        .with_context(|| format!("component {component}: parameter {name} has no value"))?;
    let bad = || format!("component {component}: parameter {name} = '{text}'");
    let number = match value.tag_name().name() {
        "Real" => text.parse::<f64>().with_context(bad)?,
        "Integer" => f64::from(text.parse::<i32>().with_context(bad)?),
        "Boolean" => match text {
            "true" | "1" => 1.0,
            "false" | "0" => 0.0,
            _ => bail!("{}: not a Boolean", bad()),
        },
        other => bail!("component {component}: parameter {name} is of type {other}, not supported"),
    };
    if !number.is_finite() {
        bail!("{}: not a finite number", bad());
    }
    Ok(number)
}
