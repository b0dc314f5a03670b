//! Which of a recording's channels is which of the model's: one car's
//! logger names its sensors its own way (`FL_BodyAcc`), may log them in g,
//! and may have one mounted upside down.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Deserialize;

/// The map's name for the car's forward speed.
pub const SPEED: &str = "speed";

/// Where one of the model's channels is in a recording.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mapped {
    /// The channel's name in the recording.
    pub name: String,
    /// Its unit, for a file that gives none; a file that gives one must
    /// agree.
    #[serde(default)]
    pub unit: Option<String>,
    /// -1 for a sensor mounted upside down.
    #[serde(default = "upright")]
    pub sign: f64,
}

fn upright() -> f64 {
    1.0
}

impl Mapped {
    fn named(name: &str) -> Mapped {
        Mapped {
            name: name.to_string(),
            unit: None,
            sign: 1.0,
        }
    }
}

/// An entry of a map file: a recorded name, or a name with its unit and
/// sign.
#[derive(Deserialize)]
#[serde(untagged)]
enum Entry {
    Name(String),
    Full(Mapped),
}

impl From<Entry> for Mapped {
    fn from(e: Entry) -> Mapped {
        match e {
            Entry::Name(name) => Mapped::named(&name),
            Entry::Full(m) => m,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    #[serde(default)]
    speed: Option<Entry>,
    #[serde(default)]
    channels: BTreeMap<String, Entry>,
}

/// The model's channels mapped to a recording's: a channel not in the map
/// keeps its own name, so an FMU's recording needs none.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChannelMap {
    channels: BTreeMap<String, Mapped>,
    speed: Option<Mapped>,
}

impl ChannelMap {
    /// A map file of one car (TOML):
    ///
    /// ```toml
    /// speed = { name = "VehSpeed", unit = "km/h" }
    ///
    /// [channels]
    /// acc_corner1 = { name = "FL_BodyAcc", unit = "g" }
    /// acc_corner2 = "FR_BodyAcc"
    /// acc_wheel3 = { name = "RL_WheelAcc", sign = -1 }
    /// ```
    pub fn read(path: &Path) -> Result<ChannelMap> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let file: MapFile = toml::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), e.message()))?;
        let map = ChannelMap {
            channels: file
                .channels
                .into_iter()
                .map(|(k, v)| (k, v.into()))
                .collect(),
            speed: file.speed.map(Into::into),
        };
        map.check().with_context(|| path.display().to_string())?;
        Ok(map)
    }

    /// This map with `pairs` (MODEL=RECORDED) in place of its own entries
    /// for those channels, and with the speed logged in `speed` if given.
    pub fn with(mut self, pairs: &[(String, String)], speed: Option<&str>) -> Result<ChannelMap> {
        for (model, recorded) in pairs {
            let unit_and_sign = self.channels.remove(model);
            self.channels.insert(
                model.clone(),
                Mapped {
                    name: recorded.clone(),
                    ..unit_and_sign.unwrap_or_else(|| Mapped::named(recorded))
                },
            );
        }
        if let Some(name) = speed {
            let unit = self.speed.take().and_then(|s| s.unit);
            self.speed = Some(Mapped {
                unit,
                ..Mapped::named(name)
            });
        }
        self.check()?;
        Ok(self)
    }

    /// This map with no speed channel.
    pub fn without_speed(self) -> ChannelMap {
        ChannelMap {
            speed: None,
            ..self
        }
    }

    /// Where `model`'s channel is.
    pub fn channel(&self, model: &str) -> Mapped {
        self.channels
            .get(model)
            .cloned()
            .unwrap_or_else(|| Mapped::named(model))
    }

    /// Where the speed is, if it is logged.
    pub fn speed(&self) -> Option<&Mapped> {
        self.speed.as_ref()
    }

    /// No two of the model's channels read one recorded channel, and every
    /// sign is one.
    fn check(&self) -> Result<()> {
        let mut by_name: BTreeMap<&str, &str> = BTreeMap::new();
        let entries = self
            .channels
            .iter()
            .map(|(k, v)| (k.as_str(), v))
            .chain(self.speed.iter().map(|s| (SPEED, s)));
        for (model, mapped) in entries {
            if mapped.sign != 1.0 && mapped.sign != -1.0 {
                bail!("{model}: sign = {} must be 1 or -1", mapped.sign);
            }
            if let Some(other) = by_name.insert(&mapped.name, model) {
                bail!(
                    "{other} and {model} are both mapped to the recorded channel '{}'",
                    mapped.name
                );
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map_file(text: &str) -> Result<ChannelMap> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("car.toml");
        std::fs::write(&path, text).unwrap();
        ChannelMap::read(&path)
    }

    #[test]
    fn a_map_file_names_units_and_signs_and_the_command_line_renames() {
        let map = map_file(
            "speed = { name = \"VehSpeed\", unit = \"km/h\" }\n[channels]\n\
             acc_corner1 = { name = \"FL\", unit = \"g\", sign = -1 }\nacc_corner2 = \"FR\"\n",
        )
        .unwrap();
        assert_eq!(map.channel("acc_corner1").sign, -1.0);
        assert_eq!(map.channel("acc_corner2").name, "FR");
        assert_eq!(map.channel("acc_wheel1").name, "acc_wheel1");
        let renamed = map
            .with(&[("acc_corner1".into(), "FL2".into())], Some("Speed2"))
            .unwrap();
        let fl = renamed.channel("acc_corner1");
        assert_eq!(
            (fl.name.as_str(), fl.unit.as_deref(), fl.sign),
            ("FL2", Some("g"), -1.0)
        );
        let speed = renamed.speed().unwrap();
        assert_eq!(
            (speed.name.as_str(), speed.unit.as_deref()),
            ("Speed2", Some("km/h"))
        );
    }

    #[test]
    fn two_channels_mapped_to_one_or_a_bad_sign_are_refused() {
        let two = map_file("[channels]\nacc_corner1 = \"FL\"\nacc_corner2 = \"FL\"\n").unwrap_err();
        assert!(
            format!("{two:#}").contains(
                "acc_corner1 and acc_corner2 are both mapped to the recorded channel 'FL'"
            ),
            "{two:#}"
        );
        let pairs = [("acc_wheel1".to_string(), "acc_corner1".to_string())];
        let onto_default = ChannelMap::default().with(&pairs, None);
        assert!(
            onto_default.is_ok(),
            "acc_corner1 keeps no name of its own here"
        );
        let sign = map_file("[channels]\nacc_corner1 = { name = \"FL\", sign = 2 }\n").unwrap_err();
        assert!(
            format!("{sign:#}").contains("sign = 2 must be 1 or -1"),
            "{sign:#}"
        );
        let unknown = map_file("[channels]\nacc_corner1 = { name = \"FL\", gain = 2 }\n");
        assert!(unknown.is_err());
    }
}
