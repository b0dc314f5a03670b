//! Time series as FMUs produce them and as `fmpy simulate --output-file`
//! writes them: a `time` column plus named channels.

use std::ops::Range;
use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

/// Which part of a series the diagnosis analyses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    pub channel: String,
    /// The analysis window starts here, s.
    pub fault_time: f64,
    pub analysis_samples: usize,
    /// Samples at the start of the analysis window left out of the
    /// features: the fault's own transient is an event, not the state that
    /// is classified.
    pub settle_samples: usize,
}

impl Measurement {
    /// Where the analysed samples lie in `series`: the analysis window from
    /// `fault_time` on, less its first `settle_samples`.
    pub fn range(&self, series: &TimeSeries) -> Result<Range<usize>> {
        let (name, t, n) = (&self.channel, self.fault_time, self.analysis_samples);
        let values = series.channel(name)?;
        let start = series.index_at(t)?;
        if values.len() < start + n {
            bail!(
                "'{name}' has {} samples from t = {t} s, {n} are needed",
                values.len() - start
            );
        }
        if self.settle_samples > n {
            bail!(
                "settle_samples {} exceed the analysis window",
                self.settle_samples
            );
        }
        Ok(start + self.settle_samples..start + n)
    }

    pub fn analysed<'a>(&self, series: &'a TimeSeries) -> Result<&'a [f64]> {
        let range = self.range(series)?;
        Ok(&series.channel(&self.channel)?[range])
    }
}

/// Sampled channels on a common time axis.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimeSeries {
    pub time: Vec<f64>,
    pub channels: Vec<(String, Vec<f64>)>,
}

impl TimeSeries {
    /// The samples of `name`, or an error naming the channels there are.
    pub fn channel(&self, name: &str) -> Result<&[f64]> {
        match self.channels.iter().find(|(n, _)| n == name) {
            Some((_, values)) => Ok(values),
            None => {
                let names: Vec<_> = self.channels.iter().map(|(n, _)| n.as_str()).collect();
                bail!("no channel '{name}' (there are: {})", names.join(", "))
            }
        }
    }

    /// Samples per second, for a series sampled at a constant interval.
    pub fn sample_rate(&self) -> Result<f64> {
        let [first, .., last] = self.time[..] else {
            bail!("fewer than two samples");
        };
        let step = (last - first) / (self.time.len() - 1) as f64;
        let uneven = self
            .time
            .windows(2)
            .any(|w| ((w[1] - w[0]) - step).abs() > 1e-6 * step);
        if step.is_nan() || step <= 0.0 || uneven {
            bail!("the time column is not sampled at a constant interval");
        }
        Ok(1.0 / step)
    }

    /// The first sample at or after `t`.
    pub fn index_at(&self, t: f64) -> Result<usize> {
        self.time
            .iter()
            .position(|&x| x >= t - 1e-9)
            .with_context(|| format!("the series ends before t = {t} s"))
    }

    pub fn read_csv(path: &Path) -> Result<Self> {
        let mut reader = csv::Reader::from_path(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let headers: Vec<String> = reader
            .headers()
            .with_context(|| format!("{}: no header", path.display()))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        let time_col = headers
            .iter()
            .position(|h| h == "time")
            .with_context(|| format!("{}: no 'time' column", path.display()))?;
        let mut series = TimeSeries {
            time: Vec::new(),
            channels: headers
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != time_col)
                .map(|(_, h)| (h.clone(), Vec::new()))
                .collect(),
        };
        for (line, record) in reader.records().enumerate() {
            let record = record.with_context(|| format!("{}: row {}", path.display(), line + 2))?;
            let mut k = 0;
            for (i, field) in record.iter().enumerate() {
                let value: f64 = field.trim().parse().with_context(|| {
                    format!(
                        "{}: row {}, column '{}': '{field}' is not a number",
                        path.display(),
                        line + 2,
                        headers[i]
                    )
                })?;
                if i == time_col {
                    series.time.push(value);
                } else {
                    series.channels[k].1.push(value);
                    k += 1;
                }
            }
        }
        if series.time.is_empty() {
            bail!("{}: no samples", path.display());
        }
        Ok(series)
    }

    /// Writes beside `path` and renames, so a failed write never looks complete.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        crate::write_atomically(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            let mut header = vec!["time".to_string()];
            header.extend(self.channels.iter().map(|(n, _)| n.clone()));
            w.write_record(&header)?;
            for (i, t) in self.time.iter().enumerate() {
                let mut row = vec![t.to_string()];
                row.extend(self.channels.iter().map(|(_, v)| v[i].to_string()));
                w.write_record(&row)?;
            }
            w.flush()?;
            Ok(())
        })
    }
}
