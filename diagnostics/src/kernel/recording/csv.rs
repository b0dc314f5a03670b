//! A CSV as a logger or an FMU importer writes it: a `time` column and one
//! column per channel, each header maybe with its unit (`FL_BodyAcc [g]`).
//! A channel logged more slowly than the rows, or one that missed a
//! sample, leaves cells empty: its time base is the rows that hold a
//! number.

use std::path::Path;

use anyhow::{Context, Result, bail};

use super::Recorded;
use super::units::Quantity;

/// Every channel of the CSV `bytes` read from `path`, each on the rows
/// where it holds a number, with its unit if its header gives one.
pub fn read(path: &Path, bytes: &[u8]) -> Result<Vec<Recorded>> {
    let at = || path.display().to_string();
    let mut reader = csv::Reader::from_reader(bytes);
    let headers: Vec<String> = reader
        .headers()
        .with_context(|| format!("{}: no header", at()))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect();
    let (time_col, time_factor) = headers
        .iter()
        .enumerate()
        .find_map(|(i, h)| time_column(h).map(|f| (i, f)))
        .with_context(|| format!("{}: no 'time' column", at()))?;
    let time_factor = time_factor.with_context(at)?;
    let mut time = Vec::new();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); headers.len()];
    for (line, record) in reader.records().enumerate() {
        let row = line + 2;
        let record = record.with_context(|| format!("{}: row {row}", at()))?;
        for (i, field) in record.iter().enumerate() {
            let value = field.trim().parse::<f64>().ok().filter(|v| v.is_finite());
            if i == time_col {
                let t = value.with_context(|| {
                    format!(
                        "{}: row {row}, column '{}': '{field}' is not a finite number",
                        at(),
                        headers[i]
                    )
                })?;
                time.push(t * time_factor);
            } else {
                // Empty, or not a number: no sample of this channel here.
                columns[i].push(value.unwrap_or(f64::NAN));
            }
        }
    }
    if time.is_empty() {
        bail!("{}: no samples", at());
    }
    let keep = rows_kept(&time);
    Ok(headers
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != time_col)
        .map(|(i, header)| {
            let (name, unit) = split_unit(header);
            let (time, values) = time
                .iter()
                .zip(&columns[i])
                .zip(&keep)
                .filter(|((_, v), keep)| **keep && v.is_finite())
                .map(|((t, v), _)| (*t, *v))
                .unzip();
            Recorded {
                time,
                values,
                ..Recorded::named(name.to_string(), unit.map(str::to_string))
            }
        })
        .collect())
}

/// The time column's header, `time` or `time [s]` and the like: the
/// factor of its unit to seconds, or why it is not read.
fn time_column(header: &str) -> Option<Result<f64>> {
    let (name, unit) = split_unit(header);
    name.eq_ignore_ascii_case("time")
        .then(|| Quantity::Time.factor_of(name, unit))
}

/// `name [unit]` as its name and unit; a header without brackets is a name.
fn split_unit(header: &str) -> (&str, Option<&str>) {
    match header.strip_suffix(']').and_then(|h| h.rsplit_once('[')) {
        Some((name, unit)) if !name.trim().is_empty() => (name.trim(), Some(unit.trim())),
        _ => (header, None),
    }
}

/// Which rows to keep of a Model Exchange importer's output. It writes an
/// event's instant twice, the values just before the event and just after
/// it, and writes an event between two output points at its own instant
/// (fmpy and fmusim both do). This keeps the row after each event where
/// the output grid has a point, and drops an event's instant that lies off
/// the grid. Rows at an instant written once are all kept: any other
/// uneven time base is left for the time base's own check to refuse.
fn rows_kept(t: &[f64]) -> Vec<bool> {
    let repeated = |i: usize| (i > 0 && t[i - 1] == t[i]) || t.get(i + 1) == Some(&t[i]);
    let once: Vec<f64> = (0..t.len())
        .filter(|&i| !repeated(i))
        .map(|i| t[i])
        .collect();
    let step = once
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    // Fewer than two rows written once: no grid, so no event is on it.
    let on_grid = |x: f64| {
        step.is_finite() && {
            let k = (x - once[0]) / step;
            (k - k.round()).abs() < 1e-6
        }
    };
    (0..t.len())
        .map(|i| !repeated(i) || (t.get(i + 1) != Some(&t[i]) && on_grid(t[i])))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(text: &str) -> Vec<Recorded> {
        read(Path::new("r.csv"), text.as_bytes()).unwrap()
    }

    #[test]
    fn a_header_gives_its_unit_in_brackets() {
        assert_eq!(split_unit("FL_BodyAcc [g]"), ("FL_BodyAcc", Some("g")));
        assert_eq!(split_unit("speed[km/h]"), ("speed", Some("km/h")));
        assert_eq!(split_unit("acc_corner1"), ("acc_corner1", None));
        assert_eq!(split_unit("[g]"), ("[g]", None));
        assert_eq!(time_column("time [ms]").unwrap().unwrap(), 1e-3);
        assert_eq!(time_column("Time").unwrap().unwrap(), 1.0);
        assert!(time_column("time [h]").unwrap().is_err());
        assert!(time_column("timestamp").is_none());
    }

    #[test]
    fn a_channel_is_on_the_rows_where_it_holds_a_number() {
        let channels =
            read_text("time [ms],FL [g],speed [km/h]\n0,1,36\n5,2,\n10,3,\n15,,36\n20,5,\n");
        let (fl, speed) = (&channels[0], &channels[1]);
        assert_eq!((fl.name.as_str(), fl.unit.as_deref()), ("FL", Some("g")));
        assert_eq!(fl.time, [0.0, 0.005, 0.01, 0.02]);
        assert_eq!(fl.values, [1.0, 2.0, 3.0, 5.0]);
        assert_eq!(speed.time, [0.0, 0.015]);
        assert_eq!(speed.unit.as_deref(), Some("km/h"));
    }

    #[test]
    fn an_event_keeps_the_row_after_it_on_the_grid_and_none_off_it() {
        // An event at 0.02 s, on the grid, and one at 0.035 s, between
        // two output points, each written before and after.
        let me = read_text(
            "time,x\n0,0\n0.01,1\n0.02,2\n0.02,20\n0.03,30\n0.035,31\n0.035,32\n0.04,40\n",
        );
        assert_eq!(me[0].time, [0.0, 0.01, 0.02, 0.03, 0.04]);
        assert_eq!(me[0].values, [0.0, 1.0, 20.0, 30.0, 40.0]);
        // An instant written once and off the grid is not an event's: it
        // stays, for the time base's check to refuse.
        let uneven = read_text("time,x\n0,0\n0.01,1\n0.015,2\n0.02,3\n");
        assert_eq!(uneven[0].time.len(), 4);
    }
}
