//! Recordings as a car's logger writes them: a CSV or an ASAM MDF 4 file,
//! each channel on its own time base, in its own unit and under its own
//! name, read onto one time base at a model's rate, under the model's
//! names and in SI units. Nothing is added to a measured signal: a faster
//! channel is band-limited and resampled, a gap in a time base becomes
//! samples that are not numbers, for the sensor check to name.

mod align;
mod csv;
pub mod map;
mod mdf;
pub mod units;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

use crate::kernel::signal::series::TimeSeries;
pub use map::ChannelMap;
use map::SPEED;
use units::Quantity;

/// One channel as it was logged.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recorded {
    pub name: String,
    pub unit: Option<String>,
    /// The times of its samples, s.
    pub time: Vec<f64>,
    /// Its samples after the file's own conversion; NaN where the logger
    /// marked one invalid.
    pub values: Vec<f64>,
    /// Why its samples cannot be read, if they cannot (a text conversion,
    /// say): said when a model reads it.
    pub unreadable: Option<String>,
}

impl Recorded {
    fn named(name: String, unit: Option<String>) -> Recorded {
        Recorded {
            name,
            unit,
            ..Recorded::default()
        }
    }
}

/// A recording file: an MDF 4 file (told by its identification block) or a
/// CSV.
#[derive(Clone, Debug)]
pub struct Recording {
    path: PathBuf,
    channels: Vec<Recorded>,
}

impl Recording {
    pub fn read(path: &Path) -> Result<Recording> {
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        let channels = if bytes.starts_with(mdf::MAGIC) {
            mdf::check_version(path, &bytes)?;
            mdf::read(path, bytes)?
        } else {
            csv::read(path, &bytes)?
        };
        Ok(Recording {
            path: path.to_path_buf(),
            channels,
        })
    }

    /// The model's acceleration `channels`, and the speed if `map` names
    /// it (under its recorded name), on one time base at `rate` Hz (the slowest of
    /// the channels' own when none), in m/s² and m/s. A sample missed is
    /// NaN if `gaps`, else an error.
    pub fn series(
        &self,
        map: &ChannelMap,
        channels: &[String],
        rate: Option<f64>,
        gaps: bool,
    ) -> Result<TimeSeries> {
        self.read_series(map, channels, rate, gaps)
            .with_context(|| self.path.display().to_string())
    }

    fn read_series(
        &self,
        map: &ChannelMap,
        channels: &[String],
        rate: Option<f64>,
        gaps: bool,
    ) -> Result<TimeSeries> {
        let accelerations = channels
            .iter()
            .map(|model| self.take(model, &map.channel(model), Quantity::Acceleration))
            .collect::<Result<Vec<_>>>()?;
        let speed = map
            .speed()
            .map(|s| self.take(SPEED, s, Quantity::Speed))
            .transpose()?;
        if let Some(s) = &speed
            && channels.contains(&s.name)
        {
            bail!(
                "the speed channel '{}' has the name of one of the model's channels",
                s.name
            );
        }
        let mut read_from: Vec<(&str, &str)> = Vec::new();
        for (model, recorded) in accelerations
            .iter()
            .chain(&speed)
            .map(|c| (&c.model, &c.name))
        {
            if let Some((other, _)) = read_from.iter().find(|(_, r)| r == recorded) {
                bail!("{other} and {model} are both read from the recorded channel '{recorded}'");
            }
            read_from.push((model, recorded));
        }
        let series = align::onto_one_base(&accelerations, speed.as_ref(), rate)?;
        if !gaps {
            for (name, values) in &series.channels {
                if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                    bail!(
                        "'{name}' has no sample at t = {} s (a gap in its time base, or a value that is not a number)",
                        series.time[i]
                    );
                }
            }
        }
        Ok(series)
    }

    /// The recorded channel `mapped` is, as the model's channel `model`
    /// of `quantity`, in SI units with the map's sign.
    fn take(&self, model: &str, mapped: &map::Mapped, quantity: Quantity) -> Result<align::Taken> {
        let name = &mapped.name;
        let Some(recorded) = self.channels.iter().find(|c| &c.name == name) else {
            let names: Vec<&str> = self.channels.iter().map(|c| c.name.as_str()).collect();
            let mapped_from = if name != model {
                format!(" ({model})")
            } else {
                String::new()
            };
            bail!(
                "no channel '{name}'{mapped_from} (there are: {})",
                names.join(", ")
            );
        };
        if let Some(why) = &recorded.unreadable {
            bail!("channel '{name}' cannot be read: {why}");
        }
        let factor = match (&recorded.unit, &mapped.unit) {
            (Some(file), Some(given)) if !file.trim().is_empty() => {
                let (f, g) = (
                    quantity.factor_of(name, Some(file))?,
                    quantity.factor_of(name, Some(given))?,
                );
                if f != g {
                    bail!(
                        "channel '{name}' is in '{file}' in the file, but the map says '{given}'"
                    );
                }
                f
            }
            (_, Some(given)) => quantity.factor_of(name, Some(given))?,
            (file, None) => quantity.factor_of(name, file.as_deref())?,
        };
        if recorded.values.is_empty() {
            bail!("channel '{name}' has no samples");
        }
        Ok(align::Taken {
            model: model.to_string(),
            name: name.clone(),
            time: recorded.time.clone(),
            values: recorded
                .values
                .iter()
                .map(|v| v * factor * mapped.sign)
                .collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recording(text: &str, map: &str) -> (Recording, ChannelMap) {
        let dir = tempfile::tempdir().unwrap();
        let (csv, toml) = (dir.path().join("r.csv"), dir.path().join("car.toml"));
        std::fs::write(&csv, text).unwrap();
        std::fs::write(&toml, map).unwrap();
        (
            Recording::read(&csv).unwrap(),
            ChannelMap::read(&toml).unwrap(),
        )
    }

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_channel_is_read_in_si_units_with_its_sign_under_the_models_name() {
        let text = "time,FL [g],v [km/h]\n0,1,36\n0.01,-0.5,36\n0.02,0,72\n";
        let (r, map) = recording(
            text,
            "speed = \"v\"\n[channels]\nacc_corner1 = { name = \"FL\", sign = -1 }\n",
        );
        let s = r
            .series(&map, &names(&["acc_corner1"]), Some(100.0), false)
            .unwrap();
        assert_eq!(s.channel("acc_corner1").unwrap(), [-9.80665, 4.903325, 0.0]);
        assert_eq!(s.channel("v").unwrap(), [10.0, 10.0, 20.0]);
    }

    #[test]
    fn a_unit_the_file_and_the_map_disagree_on_or_one_channel_read_twice_is_refused() {
        let refused = |map: &str, words: &str| {
            let text = "time,FL [g],acc_corner2\n0,1,1\n0.01,1,1\n0.02,1,1\n";
            let (r, map) = recording(text, map);
            let wanted = names(&["acc_corner1", "acc_corner2"]);
            let e = r.series(&map, &wanted, Some(100.0), false).unwrap_err();
            assert!(format!("{e:#}").contains(words), "{e:#}");
        };
        refused(
            "[channels]\nacc_corner1 = { name = \"FL\", unit = \"m/s^2\" }\n",
            "is in 'g' in the file, but the map says 'm/s^2'",
        );
        // acc_corner2 keeps its own name, which acc_corner1 is mapped to.
        refused(
            "[channels]\nacc_corner1 = \"acc_corner2\"\n",
            "acc_corner1 and acc_corner2 are both read from the recorded channel 'acc_corner2'",
        );
        refused(
            "speed = \"acc_corner2\"\n[channels]\nacc_corner1 = \"FL\"\n",
            "has the name of one of the model's channels",
        );
    }
}
