//! Where a recording to judge comes from: a logger's file, a fresh run of an FMU,
//! or a run of a system of FMUs with the car in it; and what the run's start
//! values say of it (its speed, the fault it carries).

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

use crate::kernel::recording::{ChannelMap, Recording};
use crate::kernel::signal::noise::{Noise, add_noise};
use crate::kernel::signal::series::{Measurement, TimeSeries};
use crate::kernel::sim::cosim::{Fmu, RunSpec};
use crate::kernel::sim::system::{System, SystemRun};

/// The fault a run is known to carry: the start values it was run with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunFault {
    pub corner: i32,
    pub component: i32,
    /// Fraction lost, 0..1.
    pub reduction: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A logger's CSV or MDF 4 file, its channels found through `map`.
    Recording { path: PathBuf, map: ChannelMap },
    /// An FMU run with these start values over its own.
    Fmu {
        path: PathBuf,
        set: Vec<(String, f64)>,
    },
    /// A system run with these start values over the SSD's
    /// (`COMPONENT.NAME`, or `NAME` for every component that has it), the
    /// channels read from the component `car`.
    Ssp {
        path: PathBuf,
        set: Vec<(String, f64)>,
        car: String,
        /// Communication steps of the system per sample.
        exchanges: usize,
    },
}

impl Source {
    /// The recording's `channels`: a logger's file's, read onto a time base
    /// at `step` (its missed samples NaN if `gaps`, else an error), with the
    /// speed if the map names it; or a run's to `stop_time` at `step`.
    pub fn series(
        &self,
        stop_time: f64,
        step: f64,
        channels: &[String],
        gaps: bool,
    ) -> Result<TimeSeries> {
        match self {
            Source::Recording { path, map } => {
                Recording::read(path)?.series(map, channels, Some(1.0 / step), gaps)
            }
            Source::Fmu { path, set } => {
                let spec = RunSpec {
                    start_values: set.clone(),
                    inputs: Vec::new(),
                    stop_time,
                    step,
                    channels: channels.to_vec(),
                };
                Fmu::open(path)?.simulate(&spec, "run")
            }
            Source::Ssp {
                path,
                set,
                car,
                exchanges,
            } => {
                let run = SystemRun {
                    overrides: set.clone(),
                    stop_time,
                    step,
                    exchanges: *exchanges,
                    channels: channels.to_vec(),
                };
                System::open(path)?.simulate_component(&run, car)
            }
        }
    }

    /// The signal `m` reads from here: its analysis window, with `noise`
    /// added if any.
    pub fn analysed(&self, m: &Measurement, noise: Option<&Noise>) -> Result<Vec<f64>> {
        let series = self.series(
            m.stop_time(),
            m.step(),
            std::slice::from_ref(&m.channel),
            false,
        )?;
        let clean = m.analysed(&series).with_context(|| self.name())?;
        Ok(match noise {
            Some(n) => add_noise(&clean, n.rms, n.seed),
            None => clean,
        })
    }

    /// The recorded channel that logs the speed, if the map names one.
    pub fn speed_channel(&self) -> Option<&str> {
        match self {
            Source::Recording { map, .. } => map.speed().map(|s| s.name.as_str()),
            _ => None,
        }
    }

    /// A logger's file, rather than a run.
    pub fn is_recording(&self) -> bool {
        matches!(self, Source::Recording { .. })
    }

    fn set(&self) -> &[(String, f64)] {
        match self {
            Source::Recording { .. } => &[],
            Source::Fmu { set, .. } | Source::Ssp { set, .. } => set,
        }
    }

    /// The file, for error messages.
    pub fn name(&self) -> String {
        match self {
            Source::Recording { path, .. }
            | Source::Fmu { path, .. }
            | Source::Ssp { path, .. } => path.display().to_string(),
        }
    }

    /// The file and, for a run, its start values, for the record.
    pub fn describe(&self) -> String {
        let set = self.set().iter().map(|(name, v)| format!(" {name}={v}"));
        std::iter::once(self.name()).chain(set).collect()
    }

    /// The run's start value `name`: as set (`NAME=` or `COMPONENT.NAME=`,
    /// the last one given), else the FMU's own; none for a recording, or for a
    /// system where it was not set (its car keeps what its FMU has inside
    /// the archive, unread here).
    pub fn start_value(&self, name: &str) -> Result<Option<f64>> {
        Ok(self.start_values(&[name])?[0])
    }

    /// [`Source::start_value`] of each of `names`, the FMU opened at most
    /// once.
    fn start_values(&self, names: &[&str]) -> Result<Vec<Option<f64>>> {
        let set = |name: &str| {
            self.set()
                .iter()
                .rev()
                .find(|(n, _)| n == name || n.rsplit_once('.').is_some_and(|(_, n)| n == name))
                .map(|(_, v)| *v)
        };
        let given: Vec<Option<f64>> = names.iter().map(|n| set(n)).collect();
        let own = match self {
            Source::Fmu { path, .. } if given.iter().any(Option::is_none) => {
                Fmu::open(path)?.start_values()
            }
            _ => Vec::new(),
        };
        Ok(names
            .iter()
            .zip(given)
            .map(|(name, given)| {
                given.or_else(|| own.iter().find(|(n, _)| n == name).map(|(_, v)| *v))
            })
            .collect())
    }

    /// The forward speed of a run: its `V`.
    pub fn run_speed(&self) -> Result<f64> {
        match (self.start_value("V")?, self) {
            (Some(v), _) => Ok(v),
            (None, Source::Fmu { .. }) => {
                bail!("the FMU has no variable V, the car's forward speed")
            }
            (None, _) => {
                bail!("give --set V=... (m/s): a field model needs the car's forward speed")
            }
        }
    }

    /// The fault a run carries, where its start values tell: always for an
    /// FMU, for a system where all three were set.
    pub fn fault(&self) -> Result<Option<RunFault>> {
        if self.is_recording() {
            return Ok(None);
        }
        let values = self.start_values(&["fault_corner", "fault_component", "fault_reduction"])?;
        let (corner, component, reduction) = (values[0], values[1], values[2]);
        Ok(corner
            .zip(component)
            .zip(reduction)
            .map(|((corner, component), reduction)| RunFault {
                corner: corner as i32,
                component: component as i32,
                reduction,
            }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(set: &[(&str, f64)]) -> Source {
        Source::Ssp {
            path: "s.ssp".into(),
            set: set.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
            car: "car".into(),
            exchanges: 1,
        }
    }

    #[test]
    fn the_last_start_value_given_wins_with_or_without_its_component() {
        let s = system(&[("V", 10.0), ("car.V", 12.0), ("road.seed", 3.0)]);
        assert_eq!(s.start_value("V").unwrap(), Some(12.0));
        assert_eq!(s.start_value("seed").unwrap(), Some(3.0));
        assert_eq!(s.start_value("fault_corner").unwrap(), None);
        assert_eq!(s.run_speed().unwrap(), 12.0);
        assert!(s.describe().ends_with(" V=10 car.V=12 road.seed=3"));
    }

    #[test]
    fn a_systems_fault_is_known_only_when_all_of_it_was_set() {
        let partial = system(&[("car.fault_reduction", 0.7), ("car.fault_corner", 2.0)]);
        assert_eq!(partial.fault().unwrap(), None);
        let whole = system(&[
            ("car.fault_reduction", 0.7),
            ("car.fault_corner", 2.0),
            ("fault_component", 1.0),
        ]);
        assert_eq!(
            whole.fault().unwrap(),
            Some(RunFault {
                corner: 2,
                component: 1,
                reduction: 0.7
            })
        );
        let recording = Source::Recording {
            path: "r.csv".into(),
            map: ChannelMap::default(),
        };
        assert_eq!(recording.fault().unwrap(), None);
        let no_speed = system(&[]).run_speed().unwrap_err();
        assert!(
            format!("{no_speed}").contains("give --set V="),
            "{no_speed}"
        );
    }
}
