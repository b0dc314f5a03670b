//! What the FMI 2.0 and 3.0 model descriptions share, and the one writer
//! of both: each version builds its description as a tree of [`Element`]s
//! from the model's variable table, and quick-xml writes the tree. The
//! descriptions and the HTML documentation come from the table, so that
//! they can never disagree with the code.

use std::any::TypeId;
use std::sync::Mutex;

use quick_xml::Writer;
use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, BytesText, Event};

use crate::{Access, Category, Causality, Model, Unit, Variable, Version};

mod documentation;

pub(crate) use documentation::documentation;

/// One element of a model description, with what it holds.
pub(crate) struct Element {
    name: &'static str,
    attributes: Vec<(&'static str, String)>,
    /// Each attribute on a line of its own, as the root and the interfaces
    /// are written, so that a reader sees the capabilities as a list.
    one_per_line: bool,
    /// A comment written before the element.
    comment: Option<String>,
    children: Vec<Element>,
}

impl Element {
    pub(crate) fn new(name: &'static str) -> Self {
        Element {
            name,
            attributes: Vec::new(),
            one_per_line: false,
            comment: None,
            children: Vec::new(),
        }
    }

    pub(crate) fn attr(mut self, name: &'static str, value: impl ToString) -> Self {
        self.attributes.push((name, value.to_string()));
        self
    }

    /// The attribute, if there is a value.
    pub(crate) fn attr_if(self, name: &'static str, value: Option<impl ToString>) -> Self {
        match value {
            Some(value) => self.attr(name, value),
            None => self,
        }
    }

    /// Attributes whose values are literal.
    pub(crate) fn attrs(mut self, attributes: &[(&'static str, &'static str)]) -> Self {
        for (name, value) in attributes {
            self.attributes.push((name, value.to_string()));
        }
        self
    }

    pub(crate) fn one_per_line(mut self) -> Self {
        self.one_per_line = true;
        self
    }

    pub(crate) fn comment(mut self, text: String) -> Self {
        self.comment = Some(text);
        self
    }

    pub(crate) fn child(mut self, child: Element) -> Self {
        self.children.push(child);
        self
    }

    pub(crate) fn children(mut self, children: impl IntoIterator<Item = Element>) -> Self {
        self.children.extend(children);
        self
    }

    /// The element as an XML document, indented by two spaces a level.
    pub(crate) fn document(&self) -> String {
        let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
        let decl = BytesDecl::new("1.0", Some("UTF-8"), None);
        // Writing into a vector cannot fail.
        let _ = writer.write_event(Event::Decl(decl));
        let _ = self.write(&mut writer);
        let mut xml = String::from_utf8(writer.into_inner()).unwrap_or_default();
        xml.push('\n');
        xml
    }

    fn write(&self, writer: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
        if let Some(comment) = &self.comment {
            let text = BytesText::from_escaped(format!(" {comment} "));
            writer.write_event(Event::Comment(text))?;
        }
        // The standard's attribute escaping, `'` left as it is.
        let escaped: Vec<(&str, String)> = self
            .attributes
            .iter()
            .map(|(name, value)| (*name, escape(value)))
            .collect();
        let mut start = writer.create_element(self.name);
        for (name, value) in &escaped {
            if self.one_per_line {
                start = start.new_line();
            }
            start = start.with_attribute(Attribute::from((name.as_bytes(), value.as_bytes())));
        }
        if self.children.is_empty() {
            start.write_empty()?;
        } else {
            start.write_inner_content(|writer| {
                self.children.iter().try_for_each(|c| c.write(writer))
            })?;
        }
        Ok(())
    }
}

/// Attribute- and text-safe text.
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

/// The root element, whose version-specific attributes (the token, the
/// event indicators) follow the name and precede the description.
pub(crate) fn root<M: Model>(version: Version, token: (&'static str, &str)) -> Element {
    let info = &M::INFO;
    let tool = match version {
        Version::Fmi2 => "2.0",
        Version::Fmi3 => "3.0",
    };
    Element::new("fmiModelDescription")
        .one_per_line()
        .attr("fmiVersion", tool)
        .attr("modelName", info.model_name)
        .attr(token.0, token.1)
        .attr("description", info.description)
        .attr("version", info.version)
        .attr(
            "generationTool",
            concat!("fmu-export ", env!("CARGO_PKG_VERSION")),
        )
        .attr("variableNamingConvention", "flat")
}

/// An interface element (`ModelExchange`, `CoSimulation`): the model
/// identifier, then what both interfaces of `version` say alike, then the
/// interface's own capabilities.
pub(crate) fn interface<M: Model>(
    name: &'static str,
    alike: &[(&'static str, &'static str)],
    own: &[(&'static str, &'static str)],
) -> Element {
    Element::new(name)
        .one_per_line()
        .attr("modelIdentifier", M::INFO.model_identifier)
        .attrs(alike)
        .attrs(own)
}

/// `<UnitDefinitions>`, alike in FMI 2.0 and 3.0.
pub(crate) fn units(units: &[Unit]) -> Element {
    Element::new("UnitDefinitions").children(units.iter().map(|unit| {
        let element = Element::new("Unit").attr("name", unit.name);
        if unit.base.is_empty() {
            return element;
        }
        let base = unit
            .base
            .iter()
            .fold(Element::new("BaseUnit"), |b, (name, exp)| b.attr(name, exp));
        element.child(base)
    }))
}

/// `<LogCategories>`, in `version`'s words.
pub(crate) fn categories<M: Model>(version: Version) -> Element {
    Element::new("LogCategories").children(Category::ALL.iter().map(|c| {
        Element::new("Category")
            .attr("name", c.name())
            .attr("description", c.description::<M>(version))
    }))
}

pub(crate) fn default_experiment<M: Model>() -> Element {
    let (start, stop, step) = M::INFO.default_experiment;
    Element::new("DefaultExperiment")
        .attr("startTime", start)
        .attr("stopTime", stop)
        .attr("stepSize", step)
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

/// The `initial` attribute of a variable of `causality`, alike in FMI 2.0
/// and 3.0: parameters are exact, what the model calculates is calculated.
pub(crate) fn initial(causality: Causality) -> Option<&'static str> {
    match causality {
        Causality::Parameter => Some("exact"),
        Causality::Input => None,
        Causality::Output | Causality::Local => Some("calculated"),
    }
}

/// The attributes every variable element starts with, in both versions.
pub(crate) fn variable<M>(element: Element, v: &Variable<M>) -> Element {
    element
        .attr("name", v.name)
        .attr("valueReference", v.vr)
        .attr("description", v.description)
        .attr("causality", causality_name(v.causality))
        .attr("variability", variability_name(v))
        .attr_if("initial", initial(v.causality))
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

/// The `start`, `min` and `max` attributes of a variable, as far as it has
/// them.
pub(crate) fn start_and_range<M: Model>(element: Element, v: &Variable<M>, fresh: &M) -> Element {
    element
        .attr_if("start", start_value(v, fresh))
        .attr_if("min", v.min)
        .attr_if("max", v.max)
}

/// The tokens made so far, one per model type.
pub(crate) type Tokens = Mutex<Vec<(TypeId, &'static str)>>;

/// Model `M`'s token in `made`, a name-based UUID of `body` (a description
/// without its token), made on first use: so it changes whenever the
/// interface does.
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
