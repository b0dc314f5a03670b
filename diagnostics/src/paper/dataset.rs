//! Feature datasets: one row per analysis window, naming its run.

use std::path::Path;

use anyhow::{Context, Result, bail};
use rayon::prelude::*;

use crate::kernel::sim::cosim::Fmu;
use crate::paper::labels::LabelTable;
use crate::paper::plan::{Run, Scenario};

/// One analysis window.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub run: String,
    pub road: String,
    /// Fault reduction, percent; NaN where it is not known.
    pub reduction: f64,
    pub window: usize,
    pub features: Vec<f64>,
    /// The class of a window fed back into training with its true label;
    /// none for a window labelled by its reduction (Table 2).
    pub learned: Option<String>,
}

impl Row {
    /// The window's class in `table`: its learned label, else the class of
    /// its reduction; none in Table 2's gaps.
    pub fn class(&self, table: &LabelTable) -> Result<Option<usize>> {
        match &self.learned {
            Some(name) => table
                .index(name)
                .map(Some)
                .with_context(|| format!("run {}: '{name}' is not a class of the model", self.run)),
            None => Ok(table.label(self.reduction)),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dataset {
    pub feature_names: Vec<String>,
    pub rows: Vec<Row>,
}

/// A simulated run: every recorded channel, and the analysed signal with
/// its sensor noise.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    pub series: crate::kernel::signal::series::TimeSeries,
    pub signal: Vec<f64>,
}

/// Each run simulated and measured, in parallel (one FMU instance per run;
/// the result does not depend on the thread count).
pub fn measure_runs(
    fmu: &Fmu,
    scenario: &Scenario,
    runs: &[Run],
    what: &str,
) -> Result<Vec<Measured>> {
    let bar = crate::kernel::progress::bar(runs.len(), what);
    let signals = runs
        .par_iter()
        .map(|run| {
            let series = fmu
                .simulate(&scenario.spec(run), &run.id)
                .with_context(|| format!("run {}", run.id))?;
            let signal = scenario.measure(&series, run.noise_seed)?;
            bar.inc(1);
            Ok(Measured { series, signal })
        })
        .collect::<Result<Vec<_>>>();
    bar.finish_and_clear();
    signals
}

impl Dataset {
    /// Feature rows of measured runs.
    pub fn from_runs(scenario: &Scenario, runs: &[Run], measured: &[Measured]) -> Result<Self> {
        let mut rows = Vec::new();
        for (run, m) in runs.iter().zip(measured) {
            for (window, features) in scenario
                .features
                .extract(&m.signal, 1.0 / scenario.step)?
                .into_iter()
                .enumerate()
            {
                rows.push(Row {
                    run: run.id.clone(),
                    road: run.road.name().into(),
                    reduction: run.reduction,
                    window,
                    features,
                    learned: None,
                });
            }
        }
        Ok(Dataset {
            feature_names: scenario.features.names(),
            rows,
        })
    }

    pub fn matrix(&self, rows: &[usize]) -> nalgebra::DMatrix<f64> {
        let m = self.feature_names.len();
        nalgebra::DMatrix::from_fn(rows.len(), m, |r, c| self.rows[rows[r]].features[c])
    }

    /// These windows with those of `added`, each of which must carry the
    /// class it is fed back with.
    pub fn fed_back(&self, added: &Dataset) -> Result<Dataset> {
        if added.feature_names != self.feature_names {
            bail!("the windows fed back do not have the training dataset's feature columns");
        }
        if let Some(row) = added.rows.iter().find(|r| r.learned.is_none()) {
            bail!(
                "window {} of run {} has no class to be fed back with",
                row.window,
                row.run
            );
        }
        let mut all = self.clone();
        all.rows.extend(added.rows.iter().cloned());
        Ok(all)
    }

    /// CSV: the feature columns, `label` (class name, empty in Table 2's
    /// gaps), `holdout` (the paper's 5 % hold-out), `run`, `road`,
    /// `reduction` (empty where unknown), `window` naming where the row comes
    /// from, and `learned` (the class of a window fed back, else empty).
    pub fn write_csv(&self, path: &Path, table: &LabelTable, holdout: &[bool]) -> Result<()> {
        let classes = self
            .rows
            .iter()
            .map(|r| r.class(table))
            .collect::<Result<Vec<_>>>()?;
        crate::kernel::atomic::write_atomically(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            let mut header = self.feature_names.clone();
            header.extend(
                [
                    "label",
                    "holdout",
                    "run",
                    "road",
                    "reduction",
                    "window",
                    "learned",
                ]
                .map(String::from),
            );
            w.write_record(&header)?;
            for (i, row) in self.rows.iter().enumerate() {
                let mut record: Vec<String> = row.features.iter().map(|v| v.to_string()).collect();
                record.push(classes[i].map_or(String::new(), |c| table.name(c).to_string()));
                record.push((holdout[i] as u8).to_string());
                record.push(row.run.clone());
                record.push(row.road.clone());
                record.push(if row.reduction.is_finite() {
                    row.reduction.to_string()
                } else {
                    String::new()
                });
                record.push(row.window.to_string());
                record.push(row.learned.clone().unwrap_or_default());
                w.write_record(&record)?;
            }
            w.flush()?;
            Ok(())
        })
    }

    /// Reads what [`Dataset::write_csv`] wrote (labels are recomputed from
    /// the reduction by the label table, except the learned ones; a file
    /// without a `learned` column has none).
    pub fn read_csv(path: &Path) -> Result<Self> {
        let mut reader = csv::Reader::from_path(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let headers: Vec<String> = reader.headers()?.iter().map(String::from).collect();
        let col = |name: &str| {
            headers
                .iter()
                .position(|h| h == name)
                .with_context(|| format!("{}: no '{name}' column", path.display()))
        };
        let label = col("label")?;
        let (run, road, reduction, window) =
            (col("run")?, col("road")?, col("reduction")?, col("window")?);
        let learned = col("learned").ok();
        let feature_names = headers[..label].to_vec();
        if feature_names.is_empty() {
            bail!("{}: no feature columns before 'label'", path.display());
        }
        let mut rows = Vec::new();
        for (i, record) in reader.records().enumerate() {
            let record = record.with_context(|| format!("{}: row {}", path.display(), i + 2))?;
            let number = |c: usize| -> Result<f64> {
                record[c]
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .with_context(|| {
                        format!(
                            "{}: row {}, column '{}': '{}' is not a finite number",
                            path.display(),
                            i + 2,
                            headers[c],
                            &record[c]
                        )
                    })
            };
            let learned = learned
                .map(|c| record[c].to_string())
                .filter(|l| !l.is_empty());
            rows.push(Row {
                run: record[run].to_string(),
                road: record[road].to_string(),
                reduction: if learned.is_some() && record[reduction].is_empty() {
                    f64::NAN
                } else {
                    number(reduction)?
                },
                window: number(window)? as usize,
                features: (0..label).map(number).collect::<Result<_>>()?,
                learned,
            });
        }
        if rows.is_empty() {
            bail!("{}: no rows", path.display());
        }
        Ok(Dataset {
            feature_names,
            rows,
        })
    }
}
