//! Argument groups more than one command takes, each declared once.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use diagnostics::field::model::{DriveSpeed, FieldModel};
use diagnostics::kernel::signal::noise::Noise;
use diagnostics::kernel::signal::series::TimeSeries;
use diagnostics::kernel::sim::source::Source;
use diagnostics::paper::model::TrainParams;
use diagnostics::paper::plan::Scenario;

/// Where a signal comes from: a CSV file, a fresh run of an FMU, or a run
/// of a system of FMUs with the car in it.
#[derive(clap::Args)]
pub struct SourceArgs {
    /// A CSV with a `time` column and the model's channel.
    #[arg(long, conflicts_with_all = ["fmu", "ssp"])]
    pub csv: Option<PathBuf>,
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
        self.csv.is_some() || self.fmu.is_some() || self.ssp.is_some()
    }

    pub fn is_csv(&self) -> bool {
        self.csv.is_some()
    }

    pub fn source(&self) -> Result<Source> {
        Ok(match (&self.csv, &self.fmu, &self.ssp) {
            (Some(csv), None, None) => Source::Csv(csv.clone()),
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
            _ => bail!("give --csv FILE, --fmu FILE or --ssp FILE"),
        })
    }
}

/// The model's sensor noise, added to a signal before it is read: a
/// simulation, from the FMU or from a CSV that `simulate` wrote, is clean,
/// and a model trained on noisy signals finds a clean one unknown.
#[derive(clap::Args)]
pub struct SensorNoise {
    /// Seed of the sensor noise added to the signal, of the model's r.m.s.:
    /// a paper model's training noise, a field model's `sensors.noise_rms`
    /// on each channel.
    #[arg(long, default_value_t = 0, conflicts_with = "no_noise")]
    pub noise_seed: u64,
    /// Read the signal as it is, without the model's sensor noise (a
    /// measured one has its own).
    #[arg(long)]
    pub no_noise: bool,
}

impl SensorNoise {
    /// The noise of r.m.s. `rms` (the model's) to add to a signal, if any.
    pub fn of(&self, rms: f64) -> Option<Noise> {
        (!self.no_noise).then_some(Noise {
            rms,
            seed: self.noise_seed,
        })
    }
}

/// A field model's speed for a CSV recording.
#[derive(clap::Args)]
pub struct SpeedArgs {
    /// The car's forward speed during a CSV recording, m/s, which a field
    /// model needs (a run's speed is its `V`).
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// The CSV's column that logs the forward speed, m/s, as a car's bus
    /// does (for a field model, in place of --speed). The model reads its
    /// mean over the recording; a drive beyond the trained speeds at any
    /// time is unknown.
    #[arg(long, conflicts_with = "speed")]
    pub speed_column: Option<String>,
}

impl SpeedArgs {
    pub fn is_given(&self) -> bool {
        self.speed.is_some() || self.speed_column.is_some()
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
    ) -> Result<(Source, TimeSeries, DriveSpeed)> {
        self.check(source)?;
        let s = &model.sensors;
        let source = source.source()?;
        let series = source.series(model.seconds, 1.0 / s.sample_rate, &s.channels(), true)?;
        let speed = self.of(model, &source, &series)?;
        Ok((source, series, speed))
    }

    /// A speed is given for a CSV; a run's is its `V`.
    fn check(&self, source: &SourceArgs) -> Result<()> {
        if !source.is_csv() && self.is_given() {
            bail!("--speed and --speed-column are for a CSV; a run's speed is its V (--set V=...)");
        }
        Ok(())
    }

    /// The speed of a field model's recording `series` from `source`:
    /// given, logged in its column, or a run's `V`.
    pub fn of(
        &self,
        model: &FieldModel,
        source: &Source,
        series: &TimeSeries,
    ) -> Result<DriveSpeed> {
        Ok(match (self.speed, &self.speed_column) {
            (Some(v), _) => v.into(),
            (None, Some(column)) => model
                .recorded_speed(series, column)
                .with_context(|| source.name())?,
            (None, None) if source.is_csv() => bail!(
                "give --speed V (m/s) or --speed-column NAME: a field model needs the car's forward speed"
            ),
            (None, None) => source.run_speed()?.into(),
        })
    }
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
