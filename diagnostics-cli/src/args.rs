//! Argument groups more than one command takes, each declared once.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use diagnostics::field::model::{DriveSpeed, FieldModel};
use diagnostics::kernel::recording::ChannelMap;
use diagnostics::kernel::signal::noise::Noise;
use diagnostics::kernel::signal::series::TimeSeries;
use diagnostics::kernel::sim::source::Source;
use diagnostics::paper::model::TrainParams;
use diagnostics::paper::plan::Scenario;

/// Where a signal comes from: a logger's file, a fresh run of an FMU, or a
/// run of a system of FMUs with the car in it.
#[derive(clap::Args)]
pub struct SourceArgs {
    /// A logger's recording, CSV or MDF 4 (.mf4, told by its content),
    /// with the model's channels (under their own names, or mapped with
    /// --channel or --channels).
    #[arg(long, visible_alias = "csv", conflicts_with_all = ["fmu", "ssp"])]
    pub recording: Option<PathBuf>,
    /// A TOML map of one car's logger: each model channel's recorded name,
    /// unit and sign, and the speed's name and unit.
    #[arg(long = "channels", requires = "recording")]
    pub channel_map: Option<PathBuf>,
    /// An FMU to run, with the model's step and stop time.
    #[arg(long, group = "run", conflicts_with = "ssp")]
    pub fmu: Option<PathBuf>,
    /// An SSP archive whose system to run, with the model's step and stop
    /// time; the channel is read from the component --car.
    #[arg(long, group = "run")]
    pub ssp: Option<PathBuf>,
    /// The system's component that is the car.
    #[arg(long, default_value = "car", requires = "ssp")]
    pub car: String,
    /// Communication steps of the system per sample (1: exchange at every
    /// sample).
    #[arg(long, default_value_t = 1, requires = "ssp")]
    pub exchanges: usize,
    /// Start value for the run, NAME=VALUE (repeatable). In a system,
    /// COMPONENT.NAME=VALUE, or NAME=VALUE for every component that has it.
    #[arg(long = "set", value_parser = parse_assignment, requires = "run")]
    pub set: Vec<(String, f64)>,
}

impl SourceArgs {
    pub fn is_given(&self) -> bool {
        self.recording.is_some() || self.fmu.is_some() || self.ssp.is_some()
    }

    pub fn is_recording(&self) -> bool {
        self.recording.is_some()
    }

    /// The source, with no channel renamed and no speed logged.
    pub fn source(&self) -> Result<Source> {
        self.source_mapped(&ChannelPairs::default(), None, false)
    }

    /// The source, a recording's channels found as [`channel_map`] says.
    pub fn source_mapped(
        &self,
        pairs: &ChannelPairs,
        speed_channel: Option<&str>,
        speed_given: bool,
    ) -> Result<Source> {
        if !self.is_recording() && (!pairs.channel.is_empty() || speed_channel.is_some()) {
            bail!(
                "--channel and --speed-channel name a recording's channels; give --recording FILE"
            );
        }
        Ok(match (&self.recording, &self.fmu, &self.ssp) {
            (Some(path), None, None) => Source::Recording {
                path: path.clone(),
                map: channel_map(
                    self.channel_map.as_deref(),
                    pairs,
                    speed_channel,
                    speed_given,
                )?,
            },
            (None, Some(fmu), None) => Source::Fmu {
                path: fmu.clone(),
                set: self.set.clone(),
            },
            (None, None, Some(ssp)) => Source::Ssp {
                path: ssp.clone(),
                set: self.set.clone(),
                car: self.car.clone(),
                exchanges: self.exchanges,
            },
            _ => bail!("give --recording FILE, --fmu FILE or --ssp FILE"),
        })
    }
}

/// The map file at `file` if any, `pairs` over it, and the speed in
/// `speed_channel` if given. When the drive's speed is given on the command
/// line (`speed_given`), it is the drive's whatever the map logs, so the
/// map logs none.
pub fn channel_map(
    file: Option<&Path>,
    pairs: &ChannelPairs,
    speed_channel: Option<&str>,
    speed_given: bool,
) -> Result<ChannelMap> {
    let map = match file {
        Some(path) => ChannelMap::read(path)?,
        None => ChannelMap::default(),
    };
    let map = map.with(&pairs.channel, speed_channel)?;
    Ok(if speed_given {
        map.without_speed()
    } else {
        map
    })
}

/// The model's channels renamed to a recording's, one at a time.
#[derive(clap::Args, Default)]
pub struct ChannelPairs {
    /// MODEL=RECORDED: the model's channel is the recording's channel of
    /// that name (repeatable; over the --channels map).
    #[arg(long = "channel", value_parser = parse_pair)]
    pub channel: Vec<(String, String)>,
}

fn parse_pair(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((model, recorded)) if !model.trim().is_empty() && !recorded.trim().is_empty() => {
            Ok((model.trim().to_string(), recorded.trim().to_string()))
        }
        _ => Err(format!("'{text}' is not MODEL=RECORDED")),
    }
}

/// The model's sensor noise, added to a simulated signal before it is
/// read: a run of the FMU is clean, and a model trained on noisy signals
/// finds a clean one unknown. A logger's recording has its own noise and
/// is read as it is, unless asked.
#[derive(clap::Args)]
pub struct SensorNoise {
    /// Seed of the sensor noise added to the signal, of the model's r.m.s.:
    /// a paper model's training noise, a field model's `sensors.noise_rms`
    /// on each channel (0 when not given).
    #[arg(long, conflicts_with = "no_noise")]
    pub noise_seed: Option<u64>,
    /// Read a run's signal as it is, without the model's sensor noise.
    #[arg(long)]
    pub no_noise: bool,
    /// Add the model's sensor noise to a recording too (a CSV that
    /// `simulate` wrote is a clean run).
    #[arg(long, conflicts_with = "no_noise")]
    pub add_noise: bool,
}

impl SensorNoise {
    /// The noise of r.m.s. `rms` (the model's) to add to a signal from
    /// `source`, if any.
    pub fn of(&self, rms: f64, source: &Source) -> Result<Option<Noise>> {
        let wanted = match source.is_recording() {
            true if self.noise_seed.is_some() && !self.add_noise => bail!(
                "--noise-seed seeds the noise --add-noise adds to a recording; a recording is read as it is unless asked"
            ),
            true => self.add_noise,
            false => !self.no_noise,
        };
        Ok(wanted.then_some(Noise {
            rms,
            seed: self.noise_seed.unwrap_or(0),
        }))
    }
}

/// A field model's speed for a recording.
#[derive(clap::Args)]
pub struct SpeedArgs {
    /// The car's forward speed during a recording, m/s, which a field
    /// model needs (a run's speed is its `V`).
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// The recording's channel that logs the forward speed, as a car's bus
    /// does, in its own unit (m/s, km/h or mph; for a field model, in place
    /// of --speed). The model reads its mean over the recording; a drive
    /// beyond the trained speeds at any time is unknown.
    #[arg(long, visible_alias = "speed-column", conflicts_with = "speed")]
    pub speed_channel: Option<String>,
}

impl SpeedArgs {
    pub fn is_given(&self) -> bool {
        self.speed.is_some() || self.speed_channel.is_some()
    }

    /// A paper model takes none.
    pub fn refuse_for_paper(&self) -> Result<()> {
        if self.is_given() {
            bail!("--speed is for a field model; a paper model knows its one speed");
        }
        Ok(())
    }

    /// A field model's recording from `source` and the car's speed in it:
    /// every channel the model reads (one that misses samples is a sensor
    /// fault), its noise yet to be added.
    pub fn recording(
        &self,
        model: &FieldModel,
        source: &SourceArgs,
        pairs: &ChannelPairs,
    ) -> Result<(Source, TimeSeries, DriveSpeed)> {
        if !source.is_recording() && self.is_given() {
            bail!(
                "--speed and --speed-channel are for a recording; a run's speed is its V (--set V=...)"
            );
        }
        let s = &model.sensors;
        let source =
            source.source_mapped(pairs, self.speed_channel.as_deref(), self.speed.is_some())?;
        let series = source.series(model.seconds, 1.0 / s.sample_rate, &s.channels(), true)?;
        let speed = drive_speed(model, &source, &series, self.speed)?;
        Ok((source, series, speed))
    }
}

/// The speed of a field model's recording `series` from `source`: `given`,
/// logged in its speed channel, or a run's `V`.
pub fn drive_speed(
    model: &FieldModel,
    source: &Source,
    series: &TimeSeries,
    given: Option<f64>,
) -> Result<DriveSpeed> {
    Ok(match (given, source.speed_channel()) {
        (Some(v), _) => v.into(),
        (None, Some(channel)) => model
            .recorded_speed(series, channel)
            .with_context(|| source.name())?,
        (None, None) if source.is_recording() => bail!(
            "give --speed V (m/s) or --speed-channel NAME: a field model needs the car's forward speed"
        ),
        (None, None) => source.run_speed()?.into(),
    })
}

/// How a verdict or a figure is given besides the text.
#[derive(clap::Args)]
pub struct Outputs {
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write a rerun recording of it.
    #[arg(long)]
    pub rrd: Option<PathBuf>,
}

/// The scenario a command works to.
#[derive(clap::Args)]
pub struct ScenarioArg {
    /// TOML scenario (the channel, sweep, features, roads ...); the
    /// paper's when absent.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

impl ScenarioArg {
    pub fn read(&self) -> Result<Scenario> {
        match &self.scenario {
            Some(p) => Scenario::read(p),
            None => Ok(Scenario::default()),
        }
    }
}

/// The training's K-means.
#[derive(clap::Args)]
pub struct KMeansArgs {
    /// K-means starts, keeping the lowest inertia. The paper uses one;
    /// with one, runs at the edge of two clusters fall either way.
    #[arg(long, default_value_t = TrainParams::default().kmeans.replicates as u64,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub kmeans_replicates: u64,
}

impl KMeansArgs {
    pub fn train_params(&self) -> TrainParams {
        let mut params = TrainParams::default();
        params.kmeans.replicates = self.kmeans_replicates as usize;
        params
    }
}

pub fn parse_assignment(text: &str) -> Result<(String, f64), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("'{text}' is not NAME=VALUE"))?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("'{value}' is not a number"))?;
    Ok((name.trim().to_string(), value))
}

/// One run of an FMU or a system, recorded to CSV.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Start value, NAME=VALUE (repeatable). In a system,
    /// COMPONENT.NAME=VALUE, or NAME=VALUE for every component that has it.
    #[arg(long = "set", value_parser = parse_assignment)]
    pub set: Vec<(String, f64)>,
    /// Length of the run, s: 40 for an FMU, a system's default experiment's
    /// when absent. The last sample is the last whole step not after it.
    #[arg(long, allow_negative_numbers = true)]
    pub stop_time: Option<f64>,
    /// Communication step = sampling interval, s.
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub step: f64,
    /// Channel to record (repeatable): `acc_corner1` of an FMU when absent;
    /// in a system COMPONENT.VARIABLE, every output connector the SSD
    /// declares when absent.
    #[arg(long = "channel")]
    pub channels: Vec<String>,
    /// The CSV to write.
    #[arg(long)]
    pub out: PathBuf,
}
