//! The book's figures page, `docs/figures.md`, written from what the runs
//! and the benchmarks measured, so that no figure is typed by hand and each
//! is stated once:
//!
//! - each run's own `report.md` (`target/paper`, `target/toolchain`,
//!   `target/field`), its headings moved one level down;
//! - each benchmark's `target/figures/NAME.json`: the command that made
//!   it and its figures, each with its target, if it has one, and whether
//!   it was met.
//!
//! A source not there is named on the page with the command that makes it.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use serde::{Deserialize, Serialize};

/// A benchmark's or a task's measured figures, as `target/figures/*.json`
/// holds them.
#[derive(Debug, Deserialize, Serialize)]
pub struct Source {
    pub command: String,
    pub figures: Vec<Figure>,
}

#[derive(Debug, Deserialize, Serialize)]
pub struct Figure {
    pub figure: String,
    pub value: f64,
    pub shown: String,
    pub target: Option<String>,
    pub met: Option<bool>,
}

/// The benchmarks' sources, in the page's order: file stem, heading.
const BENCHMARKS: [(&str, &str); 6] = [
    ("realtime", "The FMU against the native model"),
    ("training", "The paper run and its training"),
    ("field-speed", "The field run and one diagnosis"),
    ("dask", "The field study on a Dask cluster"),
    ("tests", "The test suite"),
    ("library-tests", "The library's tests alone"),
];

/// The runs' reports, in the page's order: folder under `target`, heading,
/// the command that writes it.
const RUNS: [(&str, &str, &str); 3] = [
    ("paper", "The paper run", "cargo xtask paper"),
    ("toolchain", "The tool chain", "cargo xtask toolchain"),
    ("field", "Diagnosis in the field", "cargo xtask field"),
];

/// The page, from the sources under `target`.
pub fn page(target: &Path, machine: &str) -> Result<String, String> {
    let mut page = String::from(
        "# Figures\n\n\
         <!-- Written by `cargo xtask figures`; change the code that measures, not this page. -->\n\n\
         Every figure the book gives, as the last run of each command below \
         measured it",
    );
    let _ = write!(page, " ({machine}). Each section names its command.\n\n");
    page.push_str("## Speed and time\n\n");
    for (stem, heading) in BENCHMARKS {
        let file = format!("figures/{stem}.json");
        let _ = writeln!(page, "### {heading}\n");
        match read_source(&target.join(&file))? {
            Some(source) => page.push_str(&table(&source)),
            None => {
                let _ = writeln!(page, "Not measured: `target/{file}` is missing.\n");
            }
        }
    }
    for (folder, heading, command) in RUNS {
        let file = format!("{folder}/report.md");
        let _ = writeln!(page, "## {heading}\n\n`{command}`, its `report.md`:\n");
        match std::fs::read_to_string(target.join(&file)) {
            Ok(report) => page.push_str(&demoted(&report)),
            Err(_) => {
                let _ = writeln!(page, "Not run: `target/{file}` is missing.\n");
            }
        }
    }
    Ok(page)
}

fn read_source(path: &Path) -> Result<Option<Source>, String> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display())),
        Err(_) => Ok(None),
    }
}

/// A source's figures as a table, after the command that measured them.
fn table(source: &Source) -> String {
    let mut out = format!(
        "`{}`\n\n| figure | target | measured |\n| --- | --- | --- |\n",
        source.command
    );
    for f in &source.figures {
        let verdict = match f.met {
            Some(true) => ": met",
            Some(false) => ": **not met**",
            None => "",
        };
        let target = f.target.as_deref().unwrap_or("");
        let _ = writeln!(out, "| {} | {target} | {}{verdict} |", f.figure, f.shown);
    }
    out.push('\n');
    out
}

/// A report with its title dropped and its other headings one level down,
/// so that it sits under the page's own heading for it.
fn demoted(report: &str) -> String {
    let mut out = String::new();
    for line in report.lines() {
        if line.starts_with("# ") {
            continue;
        }
        if line.starts_with('#') {
            out.push('#');
        }
        if out.is_empty() && line.is_empty() {
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out.push('\n');
    out
}

/// The times of a task's steps, written as a [`Source`] when it ends.
pub struct Stopwatch {
    command: String,
    started: Instant,
    step: Instant,
    figures: Vec<Figure>,
}

impl Stopwatch {
    pub fn new(command: &str) -> Stopwatch {
        Stopwatch {
            command: command.to_string(),
            started: Instant::now(),
            step: Instant::now(),
            figures: Vec::new(),
        }
    }

    /// The time since the last step ended, as the figure `what`.
    pub fn lap(&mut self, what: &str) {
        let seconds = self.step.elapsed().as_secs_f64();
        self.figures.push(minutes(what, seconds));
        self.step = Instant::now();
    }

    /// The whole time, with `before` seconds spent before the task began
    /// (a set-up run beforehand), and the source written to `path`.
    pub fn finish(mut self, before: Option<f64>, path: &Path) -> Result<(), String> {
        let mut whole = self.started.elapsed().as_secs_f64();
        if let Some(before) = before {
            self.figures.insert(
                0,
                minutes("`.ci/setup` and the task's own build, before it", before),
            );
            whole += before;
        }
        self.figures.push(minutes("in all", whole));
        let source = Source {
            command: self.command,
            figures: self.figures,
        };
        write(path, &source)
    }
}

fn minutes(what: &str, seconds: f64) -> Figure {
    Figure {
        figure: what.to_string(),
        value: seconds,
        shown: format!("{} min {:02} s", seconds as u64 / 60, seconds as u64 % 60),
        target: None,
        met: None,
    }
}

/// `source` to `path`, as JSON.
pub fn write(path: &Path, source: &Source) -> Result<(), String> {
    let text =
        serde_json::to_string_pretty(source).map_err(|e| format!("{}: {e}", path.display()))?;
    super::write_file(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(met: Option<bool>) -> Figure {
        Figure {
            figure: "a run".into(),
            value: 1.5,
            shown: "1.50 s".into(),
            target: met.map(|_| "at most 2".into()),
            met,
        }
    }

    #[test]
    fn the_page_holds_what_the_sources_measured_and_names_what_is_missing() {
        let dir = tempfile::tempdir().unwrap();
        let source = Source {
            command: "cargo bench".into(),
            figures: vec![figure(Some(false)), figure(None)],
        };
        write(&dir.path().join("figures/realtime.json"), &source).unwrap();
        std::fs::create_dir_all(dir.path().join("paper")).unwrap();
        let report = "# Title\n\nText 97.5 %.\n\n## Table 3\n\n| a |\n";
        std::fs::write(dir.path().join("paper/report.md"), report).unwrap();
        let page = page(dir.path(), "2 cores").unwrap();
        assert!(
            page.contains("| a run | at most 2 | 1.50 s: **not met** |"),
            "{page}"
        );
        assert!(page.contains("| a run |  | 1.50 s |"), "{page}");
        assert!(
            page.contains("report.md`:\n\nText 97.5 %.\n\n### Table 3\n"),
            "{page}"
        );
        assert!(!page.contains("# Title"), "{page}");
        assert!(
            page.contains("Not run: `target/field/report.md` is missing."),
            "{page}"
        );
        assert!(page.contains("Not measured: `target/figures/training.json` is missing."));
    }

    #[test]
    fn a_stopwatch_writes_each_step_and_the_whole() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("tests.json");
        let mut watch = Stopwatch::new("cargo xtask test");
        watch.lap("lint");
        watch.finish(Some(125.0), &path).unwrap();
        let source = read_source(&path).unwrap().unwrap();
        let names: Vec<_> = source.figures.iter().map(|f| f.figure.as_str()).collect();
        assert_eq!(
            names,
            [
                "`.ci/setup` and the task's own build, before it",
                "lint",
                "in all"
            ]
        );
        assert_eq!(source.figures[0].shown, "2 min 05 s");
        assert!(source.figures[2].value >= 125.0);
    }
}
