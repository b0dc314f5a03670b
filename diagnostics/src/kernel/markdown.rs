//! Markdown helpers the studies' reports share.

use std::fmt::Write;

/// A share 0..1 as a percentage with one decimal.
pub fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// A confusion matrix as a markdown table (rows: true class).
pub fn confusion(out: &mut String, classes: &[String], m: &[Vec<usize>]) {
    let _ = writeln!(out, "| true \\ predicted | {} |", classes.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(classes.len()));
    for (name, row) in classes.iter().zip(m) {
        let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(out, "| {name} | {} |", cells.join(" | "));
    }
}
