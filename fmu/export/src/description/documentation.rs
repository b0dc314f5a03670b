//! `documentation/index.html`: every variable with its unit and meaning,
//! from the same table as the model description.

use std::fmt::Write;

use super::{escape, start_value};
use crate::{Category, Causality, Model, Table, Variable, Version};

/// The documentation of `version`'s FMU, whose description carries `token`
/// (the attribute's name and value), for an archive that carries
/// `platforms` (each `binaries/` folder and what it holds).
pub(crate) fn documentation<M: Model>(
    version: Version,
    token: (&str, &str),
    platforms: &[(&str, &str)],
) -> String {
    let mut h = head::<M>(version, token);
    let _ = writeln!(h, "<h2>Platforms</h2>\n<ul>");
    for (folder, name) in platforms {
        let _ = writeln!(
            h,
            "<li><code>binaries/{}</code>: {}</li>",
            escape(folder),
            escape(name)
        );
    }
    let _ = writeln!(h, "</ul>");
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
        ("Continuous states and derivatives", Causality::Local),
    ] {
        let rows: Vec<&Variable<M>> = M::variables()
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        if !rows.is_empty() {
            table(&mut h, title, &rows, version);
        }
    }
    let _ = writeln!(h, "<h2>Log categories</h2>\n<ul>");
    for c in Category::ALL {
        let _ = writeln!(
            h,
            "<li><code>{}</code>: {}</li>",
            c.name(),
            escape(&c.description::<M>(version))
        );
    }
    let _ = writeln!(h, "</ul>\n</body>\n</html>");
    h
}

/// The page up to the first table: the model, its interfaces and token.
fn head<M: Model>(version: Version, token: (&str, &str)) -> String {
    let info = &M::INFO;
    let interfaces = if Table::<M>::new().is_ok_and(|t| !t.states().is_empty()) {
        "Co-Simulation and Model Exchange"
    } else {
        "Co-Simulation"
    };
    format!(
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
<p>{fmi} {interfaces}, model identifier <code>{id}</code>, version {version}, {token_name} <code>{token}</code>.</p>
"#,
        fmi = version.name(),
        token_name = token.0,
        name = escape(info.model_name),
        description = escape(info.description),
        id = escape(info.model_identifier),
        version = escape(info.version),
        token = escape(token.1),
    )
}

/// One table of variables under heading `title`.
fn table<M: Model>(h: &mut String, title: &str, rows: &[&Variable<M>], version: Version) {
    let fresh = M::default();
    let _ = writeln!(h, "<h2>{title}</h2>");
    let _ = writeln!(
        h,
        "<table>\n<tr><th>Name</th><th>Value reference</th><th>Type</th><th>Unit</th><th>Start</th><th>Range</th><th>Meaning</th></tr>"
    );
    for v in rows {
        let range = match (v.min, v.max) {
            (None, None) => String::new(),
            (min, max) => format!(
                "{} .. {}",
                min.map_or("-inf".into(), |m| m.to_string()),
                max.map_or("inf".into(), |m| m.to_string())
            ),
        };
        let _ = writeln!(
            h,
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
    let _ = writeln!(h, "</table>");
}
