//! `diagnostics`: the paper's fault-diagnosis pipeline on the command line.

#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use diagnostics::cosim::{Fmu, RunSpec};
use diagnostics::dataset::{Dataset, Row, measure_runs};
use diagnostics::field::{FieldPlan, FieldRunOutput};
use diagnostics::health::{Exposure, HealthParams, Weighting};
use diagnostics::labels::LabelTable;
use diagnostics::model::Model;
use diagnostics::model::baseline::{self, CarBaseline};
use diagnostics::model::feedback;
use diagnostics::model::field::{DriveSpeed, FieldModel};
use diagnostics::model::paper::{
    Learned, PaperModel, Provenance, RunFault, TrainParams, holdout_mask,
};
use diagnostics::noise::{Noise, add_noise};
use diagnostics::paper::PaperRun;
use diagnostics::recording::{self, RecordingSummary};
use diagnostics::report;
use diagnostics::scenario::Scenario;
use diagnostics::series::TimeSeries;
use diagnostics::system::{System, SystemRun};
use diagnostics::toolchain::{self, RideParams, Systems, ToolchainReport};
use serde::Serialize;

#[derive(Parser)]
#[command(
    version,
    about = "Suspension fault diagnosis through an FMI 2.0 Co-Simulation FMU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one run of an FMU and write its channels to CSV.
    Simulate {
        #[arg(long)]
        fmu: PathBuf,
        /// Start value, NAME=VALUE (repeatable).
        #[arg(long = "set", value_parser = parse_assignment)]
        set: Vec<(String, f64)>,
        #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
        stop_time: f64,
        /// Communication step = sampling interval, s.
        #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
        step: f64,
        /// Channels to record (repeatable).
        #[arg(long = "channel", default_values_t = ["acc_corner1".to_string()])]
        channels: Vec<String>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Run a system of FMUs from an SSP 1.0 archive (a `SystemStructure.ssd`
    /// with its FMUs) and write its signals to CSV.
    System {
        #[arg(long)]
        ssp: PathBuf,
        /// Start value over the SSD's, COMPONENT.VARIABLE=VALUE, or
        /// VARIABLE=VALUE for every component that has it (repeatable).
        #[arg(long = "set", value_parser = parse_assignment)]
        set: Vec<(String, f64)>,
        /// s; the SSD's default experiment's when absent.
        #[arg(long, allow_negative_numbers = true)]
        stop_time: Option<f64>,
        /// Communication step of every FMU = sampling interval, s.
        #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
        step: f64,
        /// Communication steps per sampling step (1: the FMUs exchange
        /// their signals at every sample).
        #[arg(long, default_value_t = 1)]
        exchanges: usize,
        /// COMPONENT.VARIABLE to record (repeatable); every output connector
        /// the SSD declares when absent.
        #[arg(long = "channel")]
        channels: Vec<String>,
        #[arg(long)]
        out: PathBuf,
    },
    /// The car in a tool chain: the ride on a random road with and without
    /// a controller in the loop, and the paper model's verdicts on Table 4's
    /// faults there. Writes report.md, recording.rrd and report.json (last).
    Toolchain {
        /// SSP archive of the passive car on its road.
        #[arg(long)]
        passive: PathBuf,
        /// SSP archive of the same with the controller in the loop.
        #[arg(long)]
        closed_loop: PathBuf,
        /// A paper model (`paper`'s model.json).
        #[arg(long)]
        model: PathBuf,
        /// Speeds of the ride study, m/s (repeatable).
        #[arg(long = "speed", default_values_t = RideParams::default().speeds, allow_negative_numbers = true)]
        speeds: Vec<f64>,
        /// Length of each ride, s.
        #[arg(long, default_value_t = RideParams::default().stop_time, allow_negative_numbers = true)]
        stop_time: f64,
        #[arg(long)]
        out: PathBuf,
    },
    /// Simulate a scenario's training sweep and write the feature dataset.
    Sweep {
        #[arg(long)]
        fmu: PathBuf,
        /// TOML scenario; the paper's when absent.
        #[arg(long)]
        scenario: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Train a model on a dataset and write the model file.
    Train {
        #[arg(long)]
        dataset: PathBuf,
        /// The scenario the dataset was made with (features, channel).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// K-means starts, keeping the lowest inertia. The paper uses one;
        /// with one, runs at the edge of two clusters fall either way.
        #[arg(long, default_value_t = TrainParams::default().kmeans.replicates as u64,
              value_parser = clap::value_parser!(u64).range(1..))]
        kmeans_replicates: u64,
        /// Seed of the K-means starts.
        #[arg(long)]
        kmeans_seed: Option<u64>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Feed labelled windows back into a model's training and refit every
    /// stage: scaler, PCA, clusters and network (the paper's future work).
    /// A field model takes one recording with its true condition (a run it
    /// called unknown, say) and is fitted again on its training runs and it.
    Learn {
        #[arg(long)]
        model: PathBuf,
        /// The dataset the model was trained on; by default `dataset.csv`
        /// beside the model, where `paper` writes it, or `features.csv`
        /// beside a field model.
        #[arg(long)]
        dataset: Option<PathBuf>,
        /// The run to feed back: a CSV with a `time` column and the model's
        /// channels, or a fresh FMU run.
        #[command(flatten)]
        source: Source,
        #[command(flatten)]
        noise: SensorNoise,
        /// The car's forward speed during a CSV recording, m/s (a field
        /// model).
        #[arg(long, allow_negative_numbers = true)]
        speed: Option<f64>,
        /// The CSV's column that logs the forward speed, m/s (a field model).
        #[arg(long, conflicts_with = "speed")]
        speed_column: Option<String>,
        /// The run's true class, one of the model's (Table 2, or a field
        /// model's: `healthy`, `corner 2 damper`, ...).
        #[arg(long)]
        label: Option<String>,
        /// The run's fault reduction, percent, where known.
        #[arg(long)]
        reduction: Option<f64>,
        /// The batch form: a dataset CSV (as `sweep` writes it) whose
        /// labelled windows are all fed back with their labels, as they are.
        #[arg(long, conflicts_with_all = ["csv", "fmu", "label", "reduction"])]
        windows: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
        /// Also write the training dataset with the windows fed back, for
        /// the next `learn`.
        #[arg(long)]
        dataset_out: Option<PathBuf>,
    },
    /// Diagnose a run from a CSV file or a fresh FMU run, by a paper model
    /// or a field model (`field`'s model.json).
    Diagnose {
        #[arg(long)]
        model: PathBuf,
        /// The car's forward speed during a CSV recording, m/s, which a
        /// field model needs (a run's speed is its `V`).
        #[arg(long, allow_negative_numbers = true)]
        speed: Option<f64>,
        /// The CSV's column that logs the forward speed, m/s, as a car's
        /// bus does (for a field model, in place of --speed). The model
        /// reads its mean over the recording; a drive beyond the trained
        /// speeds at any time is unknown.
        #[arg(long, conflicts_with = "speed")]
        speed_column: Option<String>,
        /// The car's own baseline (`baseline`'s file): a field model judges
        /// the drive against it too.
        #[arg(long)]
        baseline: Option<PathBuf>,
        #[command(flatten)]
        source: Source,
        #[command(flatten)]
        noise: SensorNoise,
        /// Print the verdict as JSON.
        #[arg(long)]
        json: bool,
        /// Also write a rerun recording of the diagnosis.
        #[arg(long)]
        rrd: Option<PathBuf>,
    },
    /// Learn one car's healthy signature from its first drives (CSV
    /// recordings), for `diagnose --baseline`. Writes nothing when any
    /// drive is refused.
    Baseline {
        /// A field model (`field`'s model.json).
        #[arg(long)]
        model: PathBuf,
        /// A healthy drive's recording (repeatable; as many as the model's
        /// baseline needs, five by default).
        #[arg(long = "csv", required = true)]
        csvs: Vec<PathBuf>,
        /// The drives' steady speed, m/s.
        #[arg(
            long,
            allow_negative_numbers = true,
            required_unless_present = "speed_column"
        )]
        speed: Option<f64>,
        /// The CSVs' column that logs the speed, m/s.
        #[arg(long, conflicts_with = "speed")]
        speed_column: Option<String>,
        /// The car's baseline file (JSON).
        #[arg(long)]
        out: PathBuf,
    },
    /// ISO 2631-1 whole-body vibration of a channel (the driver's seat by
    /// default), from a CSV file or a fresh FMU run.
    Health {
        #[command(flatten)]
        source: Source,
        #[arg(
            long,
            default_value_t = 40.0,
            requires = "run",
            allow_negative_numbers = true
        )]
        stop_time: f64,
        #[arg(
            long,
            default_value_t = 0.01,
            requires = "run",
            allow_negative_numbers = true
        )]
        step: f64,
        #[arg(long, default_value = "acc_seat")]
        channel: String,
        /// Judge from this time on, s; the weighting runs from the start.
        /// The default is the paper's fault at 20 s plus 1 s of settling.
        #[arg(long, default_value_t = 21.0)]
        from: f64,
        /// wk (vertical) or wd (horizontal).
        #[arg(long, default_value = "wk")]
        weighting: Weighting,
        /// Hours a day at the wheel, for A(8) and the daily VDV.
        #[arg(long, default_value_t = HealthParams::default().daily_hours)]
        daily_hours: f64,
        /// Print the figures as JSON.
        #[arg(long)]
        json: bool,
        /// Also write a rerun recording of the signal and its figures.
        #[arg(long)]
        rrd: Option<PathBuf>,
    },
    /// Diagnosis in the field: train the field model through the FMU on
    /// random roads, speeds and noise, and evaluate it on runs it never saw.
    /// Writes model.json, features.csv, report.md, recording.rrd and
    /// report.json (last).
    Field {
        #[arg(long)]
        fmu: PathBuf,
        /// TOML plan; the full study when absent.
        #[arg(long)]
        plan: Option<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// The whole paper: sweep, train, validate, Tables 3-5, and the driver's
    /// exposure.
    Paper {
        #[arg(long)]
        fmu: PathBuf,
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// K-means starts, keeping the lowest inertia. The paper uses one;
        /// with one, runs at the edge of two clusters fall either way.
        #[arg(long, default_value_t = TrainParams::default().kmeans.replicates as u64,
              value_parser = clap::value_parser!(u64).range(1..))]
        kmeans_replicates: u64,
        #[arg(long)]
        out: PathBuf,
    },
}

/// The model's sensor noise, added to a signal before it is read: a
/// simulation, from the FMU or from a CSV that `simulate` wrote, is clean,
/// and a model trained on noisy signals finds a clean one unknown.
#[derive(clap::Args)]
struct SensorNoise {
    /// Seed of the sensor noise added to the signal, of the model's r.m.s.:
    /// a paper model's training noise, a field model's `sensors.noise_rms`
    /// on each channel.
    #[arg(long, default_value_t = 0, conflicts_with = "no_noise")]
    noise_seed: u64,
    /// Read the signal as it is, without the model's sensor noise (a
    /// measured one has its own).
    #[arg(long)]
    no_noise: bool,
}

impl SensorNoise {
    /// The noise of r.m.s. `rms` (the model's) to add to a signal, if any.
    fn of(&self, rms: f64) -> Option<Noise> {
        (!self.no_noise).then_some(Noise {
            rms,
            seed: self.noise_seed,
        })
    }
}

/// The signal `model` reads from `source`: its analysis window, with the
/// sensor noise `noise` gives (returned too, for the record).
fn signal_of(
    model: &PaperModel,
    source: &Source,
    noise: &SensorNoise,
) -> Result<(Vec<f64>, Option<Noise>)> {
    let m = &model.measurement;
    let series = source.series(
        m.stop_time(),
        m.step(),
        std::slice::from_ref(&m.channel),
        false,
    )?;
    let clean = m.analysed(&series).with_context(|| source.name())?;
    let noise = noise.of(m.noise_rms);
    let signal = match &noise {
        Some(n) => add_noise(&clean, n.rms, n.seed),
        None => clean,
    };
    Ok((signal, noise))
}

/// Where a signal comes from: a CSV file, a fresh run of an FMU, or a run
/// of a system of FMUs with the car in it.
#[derive(clap::Args)]
struct Source {
    /// A CSV with a `time` column and the model's channel.
    #[arg(long, conflicts_with_all = ["fmu", "ssp"])]
    csv: Option<PathBuf>,
    /// An FMU to run, with the model's step and stop time.
    #[arg(long, group = "run", conflicts_with = "ssp")]
    fmu: Option<PathBuf>,
    /// An SSP archive whose system to run, with the model's step and stop
    /// time; the channel is read from the component --car.
    #[arg(long, group = "run")]
    ssp: Option<PathBuf>,
    /// The system's component that is the car.
    #[arg(long, default_value = "car", requires = "ssp")]
    car: String,
    /// Communication steps of the system per sample (1: exchange at every
    /// sample).
    #[arg(long, default_value_t = 1, requires = "ssp")]
    exchanges: usize,
    /// Start value for the run, NAME=VALUE (repeatable). In a system,
    /// COMPONENT.NAME=VALUE, or NAME=VALUE for every component that has it.
    #[arg(long = "set", value_parser = parse_assignment, requires = "run")]
    set: Vec<(String, f64)>,
}

impl Source {
    /// The CSV file's series, or `channels` of a run to `stop_time` at
    /// `step`.
    /// The recording: a CSV (whose missing samples are NaN if `gaps`, else
    /// an error), or a run of an FMU or a system.
    fn series(
        &self,
        stop_time: f64,
        step: f64,
        channels: &[String],
        gaps: bool,
    ) -> Result<TimeSeries> {
        match (&self.csv, &self.fmu, &self.ssp) {
            (Some(csv), None, None) if gaps => TimeSeries::read_csv_with_gaps(csv),
            (Some(csv), None, None) => TimeSeries::read_csv(csv),
            (None, Some(fmu), None) => {
                let spec = RunSpec {
                    start_values: self.set.clone(),
                    inputs: Vec::new(),
                    stop_time,
                    step,
                    channels: channels.to_vec(),
                };
                Fmu::open(fmu)?.simulate(&spec, "run")
            }
            (None, None, Some(ssp)) => {
                let run = SystemRun {
                    overrides: self.set.clone(),
                    stop_time,
                    step,
                    exchanges: self.exchanges,
                    channels: channels.to_vec(),
                };
                System::open(ssp)?.simulate_component(&run, &self.car)
            }
            _ => bail!("give --csv FILE, --fmu FILE or --ssp FILE"),
        }
    }

    fn is_given(&self) -> bool {
        self.csv.is_some() || self.fmu.is_some() || self.ssp.is_some()
    }

    /// The file and, for a run, its start values, for the record.
    fn describe(&self) -> String {
        let set = self.set.iter().map(|(name, v)| format!(" {name}={v}"));
        std::iter::once(self.name()).chain(set).collect()
    }

    /// The file the signal comes from, for error messages.
    fn name(&self) -> String {
        let path = self
            .csv
            .as_ref()
            .or(self.fmu.as_ref())
            .or(self.ssp.as_ref());
        path.map_or_else(String::new, |p| p.display().to_string())
    }
}

fn parse_assignment(text: &str) -> Result<(String, f64), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("'{text}' is not NAME=VALUE"))?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("'{value}' is not a number"))?;
    Ok((name.trim().to_string(), value))
}

fn scenario(path: &Option<PathBuf>) -> Result<Scenario> {
    match path {
        Some(p) => Scenario::read(p),
        None => Ok(Scenario::default()),
    }
}

/// `report.json`: the report and what the recording holds.
#[derive(Serialize)]
struct ReportFile<'a, R> {
    #[serde(flatten)]
    report: &'a R,
    recording: RecordingSummary,
}

/// `dataset.csv`, `model.json`, `learned-model.json` and
/// `learned-dataset.csv` (after the feedback; removed when there is none),
/// `report.md`, `recording.rrd`, then `report.json`: the report comes last,
/// so its presence means the run is complete.
fn write_paper(paper: &PaperRun, out: &std::path::Path, params: &TrainParams) -> Result<()> {
    let done = begin_report(out)?;
    let table = &paper.model.labels;
    write_dataset(&paper.dataset, &out.join("dataset.csv"), table, params)?;
    paper.model.save(&out.join("model.json"))?;
    let (learned_model, learned_dataset) = (
        out.join("learned-model.json"),
        out.join("learned-dataset.csv"),
    );
    match &paper.learned {
        Some((model, dataset)) => {
            model.save(&learned_model)?;
            write_dataset(dataset, &learned_dataset, table, params)?;
        }
        None => {
            remove_if_present(&learned_model)?;
            remove_if_present(&learned_dataset)?;
        }
    }
    let md = report::paper::markdown(&paper.report);
    finish_report(&done, &md, &paper.report, |path| {
        recording::paper::write(path, paper)
    })
}

/// `report.md`, `recording.rrd`, then `report.json` of the tool-chain study.
fn write_toolchain(study: &ToolchainReport, out: &std::path::Path) -> Result<()> {
    let done = begin_report(out)?;
    let md = report::toolchain::markdown(study);
    finish_report(&done, &md, study, |path| {
        recording::toolchain::write(path, study)
    })
}

/// `model.json`, `features.csv`, `report.md`, `recording.rrd`, then
/// `report.json` of the field study.
fn write_field(field: &FieldRunOutput, out: &std::path::Path) -> Result<()> {
    let done = begin_report(out)?;
    field.model.save(&out.join("model.json"))?;
    field.write_features(&out.join("features.csv"))?;
    field.write_drives(&out.join("drives.csv"))?;
    let md = report::field::markdown(&field.report);
    finish_report(&done, &md, &field.report, |path| {
        recording::field::write(path, field, &md)
    })
}

/// The forward speed of a run from `source`: its `V` (or a component's
/// `V` in a system), else the FMU's own.
fn run_speed(source: &Source) -> Result<f64> {
    match run_start_value(source, "V")? {
        Some(v) => Ok(v),
        None if source.fmu.is_some() => {
            bail!("the FMU has no variable V, the car's forward speed")
        }
        None => bail!("give --set V=... (m/s): a field model needs the car's forward speed"),
    }
}

/// The start value `name` of a run from `source`: as set (`NAME=` or
/// `COMPONENT.NAME=`, the last one given), else the FMU's own; none for a
/// CSV, or a system where it was not set.
fn run_start_value(source: &Source, name: &str) -> Result<Option<f64>> {
    let set = source
        .set
        .iter()
        .rev()
        .find(|(n, _)| n == name || n.rsplit_once('.').is_some_and(|(_, n)| n == name));
    Ok(match (set, &source.fmu) {
        (Some((_, v)), _) => Some(*v),
        (None, Some(fmu)) => Fmu::open(fmu)?
            .start_values()
            .into_iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v),
        (None, None) => None,
    })
}

/// The fault a run from an FMU carries, or one from a system where its
/// start values were all set: a system's car keeps what its FMU has inside
/// the archive, unread here.
fn run_fault(source: &Source) -> Result<Option<RunFault>> {
    if source.csv.is_some() {
        return Ok(None);
    }
    let value = |name| run_start_value(source, name);
    let (corner, component, reduction) = (
        value("fault_corner")?,
        value("fault_component")?,
        value("fault_reduction")?,
    );
    Ok(corner
        .zip(component)
        .zip(reduction)
        .map(|((corner, component), reduction)| RunFault {
            corner: corner as i32,
            component: component as i32,
            reduction,
        }))
}

/// A verdict on stdout: as one JSON object with the sensor noise added
/// (`where_` says where it went), or as text and a line on the noise.
fn print_verdict<V: Serialize>(
    verdict: &V,
    text: &str,
    noise: Option<Noise>,
    where_: &str,
    json: bool,
) -> Result<()> {
    if json {
        #[derive(Serialize)]
        struct Out<'a, V> {
            #[serde(flatten)]
            verdict: &'a V,
            /// The sensor noise added, if any.
            noise: Option<Noise>,
        }
        println!("{}", serde_json::to_string_pretty(&Out { verdict, noise })?);
    } else {
        print!("{text}");
        match noise {
            Some(n) => println!(
                "sensor noise added: {} r.m.s.{where_}, seed {} (--no-noise for none)",
                n.rms, n.seed
            ),
            None => println!("no sensor noise added"),
        }
    }
    Ok(())
}

/// Where a field diagnosis takes the car's speed from.
enum Speed {
    /// `--speed`, if given.
    Given(Option<f64>),
    /// `--speed-column`: the CSV's column of that name.
    Column(String),
}

/// The speed of a field model's recording from `source`: given, logged in
/// its column, or a run's `V`.
fn drive_speed(
    model: &FieldModel,
    source: &Source,
    series: &TimeSeries,
    speed: Speed,
) -> Result<DriveSpeed> {
    let csv = source.csv.is_some();
    Ok(match speed {
        Speed::Given(Some(v)) => v.into(),
        Speed::Column(column) => model
            .recorded_speed(series, &column)
            .with_context(|| source.name())?,
        Speed::Given(None) if csv => bail!(
            "give --speed V (m/s) or --speed-column NAME: a field model needs the car's forward speed"
        ),
        Speed::Given(None) => run_speed(source)?.into(),
    })
}

impl Speed {
    /// A speed is given for a CSV; a run's is its `V`.
    fn check_source(&self, source: &Source) -> Result<()> {
        if source.csv.is_none() && !matches!(self, Speed::Given(None)) {
            bail!("--speed and --speed-column are for a CSV; a run's speed is its V (--set V=...)");
        }
        Ok(())
    }
}

/// A field model's verdict on a recording from `source`.
fn diagnose_field(
    model: &FieldModel,
    source: &Source,
    noise: &SensorNoise,
    (speed, car): (Speed, Option<&CarBaseline>),
    json: bool,
    rrd: Option<&std::path::Path>,
) -> Result<()> {
    let s = &model.sensors;
    speed.check_source(source)?;
    // The model names a channel that misses samples a sensor fault.
    let series = source.series(model.seconds, 1.0 / s.sample_rate, &s.channels(), true)?;
    let speed = drive_speed(model, source, &series, speed)?;
    let noise = noise.of(s.noise_rms);
    let (mut verdict, curves) = model
        .diagnose_traced(&series, speed, noise.as_ref())
        .with_context(|| source.name())?;
    if let Some(car) = car {
        verdict.baseline = Some(baseline::against(model, car, &verdict, &curves)?);
    }
    if let Some(path) = rrd {
        recording::field::write_diagnosis(path, model, &series, (&verdict, &curves))?;
    }
    print_verdict(&verdict, &verdict.text(), noise, " on each channel", json)
}

/// A field model fitted again with one recording fed back as `label`.
fn learn_field(
    model: &FieldModel,
    (source, noise, speed): (&Source, &SensorNoise, Speed),
    (label, reduction): (&str, Option<f64>),
    (dataset, out, dataset_out): (&std::path::Path, &std::path::Path, Option<&std::path::Path>),
) -> Result<()> {
    let condition = feedback::condition(label, reduction)?;
    let training = feedback::read_training(dataset, model)?;
    let s = &model.sensors;
    speed.check_source(source)?;
    let series = source.series(model.seconds, 1.0 / s.sample_rate, &s.channels(), true)?;
    let speed = drive_speed(model, source, &series, speed)?;
    let noise = noise.of(s.noise_rms);
    let (sample, verdict) = feedback::sample_of(model, &series, speed, noise.as_ref(), condition)
        .with_context(|| source.name())?;
    let provenance = serde_json::json!({
        "learned_from": model.provenance,
        "fed_back": [{
            "source": source.name(),
            "label": label,
            "reduction": condition.reduction,
            "the model said": verdict.class,
            "unknown": verdict.unknown,
        }],
    });
    let learned = feedback::learn(model, &training, std::slice::from_ref(&sample), provenance)?;
    // The model last: it is what a user takes as the result.
    if let Some(path) = dataset_out {
        let all: Vec<_> = training.iter().chain([&sample]).cloned().collect();
        feedback::write_training(path, &learned, &all)?;
    }
    learned.save(out)?;
    let unknown = if verdict.unknown { ", unknown" } else { "" };
    println!(
        "wrote {}: 1 run fed back as {label} (the model had called it {}{unknown}); {} training runs",
        out.display(),
        verdict.class,
        training.len() + 1
    );
    Ok(())
}

/// Makes `out` and removes its `report.json`, whose path it returns: until
/// the report is written again, the folder does not look complete.
fn begin_report(out: &std::path::Path) -> Result<PathBuf> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let done = out.join("report.json");
    remove_if_present(&done)?;
    Ok(done)
}

/// `report.md` beside `done`, the recording by `record`, and last `done`,
/// the report with what the recording holds.
fn finish_report<R: Serialize>(
    done: &std::path::Path,
    markdown: &str,
    report: &R,
    record: impl FnOnce(&std::path::Path) -> Result<RecordingSummary>,
) -> Result<()> {
    use std::io::Write;
    let out = done
        .parent()
        .expect("report.json lies in the output folder");
    diagnostics::atomic::write_atomically(&out.join("report.md"), |f| {
        Ok(f.write_all(markdown.as_bytes())?)
    })?;
    let recording = record(&out.join("recording.rrd"))?;
    diagnostics::atomic::write_atomically(done, |f| {
        serde_json::to_writer_pretty(f, &ReportFile { report, recording })?;
        Ok(())
    })
}

/// `data` as CSV, its `holdout` column the hold-out `params` draw.
fn write_dataset(
    data: &Dataset,
    path: &std::path::Path,
    table: &LabelTable,
    params: &TrainParams,
) -> Result<()> {
    data.write_csv(path, table, &holdout_mask(data, table, params)?)
}

fn remove_if_present(path: &std::path::Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("cannot remove {}", path.display()))
        }
        _ => Ok(()),
    }
}

fn train_params(kmeans_replicates: u64) -> TrainParams {
    let mut params = TrainParams::default();
    params.kmeans.replicates = kmeans_replicates as usize;
    params
}

/// The windows of one run, with its true class, to feed back.
fn learned_run(
    model: &PaperModel,
    source: &Source,
    noise: &SensorNoise,
    label: &str,
    reduction: Option<f64>,
) -> Result<(Dataset, Learned)> {
    if model.labels.index(label).is_none() {
        let names: Vec<&str> = model
            .labels
            .classes
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        bail!(
            "--label '{label}' is not a class of the model ({})",
            names.join(", ")
        );
    }
    if let Some(r) = reduction.filter(|r| !(0.0..=100.0).contains(r)) {
        bail!("--reduction {r} is not a percentage 0-100");
    }
    let (signal, noise) = signal_of(model, source, noise)?;
    // A run of its own in the cross-validations, whatever file it came from.
    let run = format!("learned/{}", model.provenance.learned.len() + 1);
    let rows = model
        .features
        .extract(&signal, model.measurement.sample_rate)
        .with_context(|| source.name())?
        .into_iter()
        .enumerate()
        .map(|(window, features)| Row {
            run: run.clone(),
            road: "learned".into(),
            reduction: reduction.unwrap_or(f64::NAN),
            window,
            features,
            learned: Some(label.to_string()),
        })
        .collect::<Vec<_>>();
    let learned = Learned {
        source: source.describe(),
        label: label.to_string(),
        reduction,
        noise,
        windows: rows.len(),
    };
    let added = Dataset {
        feature_names: model.feature_names.clone(),
        rows,
    };
    Ok((added, learned))
}

/// The labelled windows of a dataset CSV, each with its class, to feed back.
fn learned_windows(model: &PaperModel, path: &std::path::Path) -> Result<(Dataset, Learned)> {
    let mut added = Dataset::read_csv(path)?;
    let mut rows = Vec::new();
    for mut row in added.rows {
        if let Some(class) = row.class(&model.labels)? {
            row.learned = Some(model.labels.name(class).to_string());
            rows.push(row);
        }
    }
    if rows.is_empty() {
        bail!("{}: no labelled windows to feed back", path.display());
    }
    added.rows = rows;
    let learned = Learned {
        source: path.display().to_string(),
        label: "by reduction".into(),
        reduction: None,
        noise: None,
        windows: added.rows.len(),
    };
    Ok((added, learned))
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("diagnostics: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Simulate {
            fmu,
            set,
            stop_time,
            step,
            channels,
            out,
        } => {
            let spec = RunSpec {
                start_values: set,
                inputs: Vec::new(),
                stop_time,
                step,
                channels,
            };
            Fmu::open(&fmu)?
                .simulate(&spec, "simulate")?
                .write_csv(&out)?;
            println!("wrote {}", out.display());
        }
        Command::System {
            ssp,
            set,
            stop_time,
            step,
            exchanges,
            channels,
            out,
        } => {
            let system = System::open(&ssp)?;
            let stop_time = stop_time.or(system.stop_time).with_context(|| {
                format!("{} gives no stop time: pass --stop-time", ssp.display())
            })?;
            let run = SystemRun {
                overrides: set,
                stop_time,
                step,
                exchanges,
                channels,
            };
            system.simulate(&run)?.write_csv(&out)?;
            println!("wrote {}", out.display());
        }
        Command::Sweep {
            fmu,
            scenario: s,
            out,
        } => {
            let s = scenario(&s)?;
            let fmu = Fmu::open(&fmu)?;
            let runs = s.training_runs();
            let measured = measure_runs(&fmu, &s, &runs, "sweep")?;
            let data = Dataset::from_runs(&s, &runs, &measured)?;
            let table = LabelTable::default();
            write_dataset(&data, &out, &table, &TrainParams::default())?;
            println!(
                "wrote {} ({} windows of {} runs)",
                out.display(),
                data.rows.len(),
                runs.len()
            );
        }
        Command::Train {
            dataset,
            scenario: s,
            kmeans_replicates,
            kmeans_seed,
            out,
        } => {
            let s = scenario(&s)?;
            let data = Dataset::read_csv(&dataset)?;
            let mut params = train_params(kmeans_replicates);
            if let Some(seed) = kmeans_seed {
                params.kmeans.seed = seed;
            }
            let (model, validation) = PaperModel::fit(
                &data,
                &LabelTable::default(),
                s.measurement(),
                s.features.clone(),
                &params,
                Provenance {
                    fmu_guid: None,
                    scenario: Some(serde_json::to_value(&s)?),
                    dataset: Some(dataset.display().to_string()),
                    train: params.clone(),
                    tool: format!("diagnostics {}", env!("CARGO_PKG_VERSION")),
                    learned: Vec::new(),
                },
            )?;
            model.save(&out)?;
            println!(
                "wrote {}: hold-out accuracy {:.1} %, whole runs held out {:.1} %, {}-fold {:.1} %",
                out.display(),
                100.0 * validation.holdout.accuracy,
                100.0 * validation.run_held_out.score.accuracy,
                validation.k_fold.folds,
                100.0 * validation.k_fold.score.accuracy
            );
        }
        Command::Learn {
            model,
            dataset,
            source,
            noise,
            speed,
            speed_column,
            label,
            reduction,
            windows,
            out,
            dataset_out,
        } => {
            if let Model::Field(field) = Model::load(&model)? {
                let speed = match speed_column {
                    Some(column) => Speed::Column(column),
                    None => Speed::Given(speed),
                };
                if windows.is_some() {
                    bail!("--windows is for a paper model; a field model learns one recording");
                }
                let label = label.context("--label CLASS names the run's true condition")?;
                let dataset = dataset.unwrap_or_else(|| model.with_file_name("features.csv"));
                let given = (&source, &noise, speed);
                let files = (dataset.as_path(), out.as_path(), dataset_out.as_deref());
                return learn_field(&field, given, (&label, reduction), files);
            }
            if speed.is_some() || speed_column.is_some() {
                bail!("--speed is for a field model; a paper model knows its one speed");
            }
            let dataset = dataset.unwrap_or_else(|| model.with_file_name("dataset.csv"));
            let model = PaperModel::load(&model)?;
            let data = Dataset::read_csv(&dataset)?;
            let (added, learned) = match (&windows, source.is_given(), label) {
                (Some(windows), ..) => learned_windows(&model, windows)?,
                (None, true, Some(label)) => {
                    learned_run(&model, &source, &noise, &label, reduction)?
                }
                (None, true, None) => bail!("--label CLASS names the run's true class"),
                (None, false, _) => {
                    bail!("give --csv FILE or --fmu FILE with --label CLASS, or --windows DATASET")
                }
            };
            let (learned_model, holdout, all) = model
                .learn(&data, &added, learned)
                .with_context(|| format!("learning on {}", dataset.display()))?;
            // The model last: it is what a user takes as the result.
            if let Some(path) = dataset_out {
                let train = &learned_model.provenance.train;
                write_dataset(&all, &path, &learned_model.labels, train)?;
            }
            learned_model.save(&out)?;
            println!(
                "wrote {}: {} windows fed back; hold-out accuracy {:.1} %",
                out.display(),
                added.rows.len(),
                100.0 * holdout.accuracy
            );
        }
        Command::Diagnose {
            model,
            speed,
            speed_column,
            baseline,
            source,
            noise,
            json,
            rrd,
        } => {
            let model = match Model::load(&model)? {
                Model::Paper(model) => model,
                Model::Field(model) => {
                    let speed = match speed_column {
                        Some(column) => Speed::Column(column),
                        None => Speed::Given(speed),
                    };
                    let car = baseline.as_deref().map(CarBaseline::load).transpose()?;
                    let given = (speed, car.as_ref());
                    return diagnose_field(&model, &source, &noise, given, json, rrd.as_deref());
                }
            };
            if baseline.is_some() {
                bail!("--baseline is for a field model; a paper model has no car baselines");
            }
            if speed.is_some() || speed_column.is_some() {
                bail!("--speed is for a field model; a paper model knows its one speed");
            }
            let (signal, noise) = signal_of(&model, &source, &noise)?;
            let mut verdict = model.diagnose(&signal).with_context(|| source.name())?;
            if let Some(fault) = run_fault(&source)? {
                verdict = verdict.knowing(&fault);
            }
            if let Some(path) = rrd {
                recording::diagnosis::write(&path, &model, &signal, &verdict)?;
            }
            print_verdict(&verdict, &verdict.text(), noise, "", json)?;
            if !json {
                for c in &verdict.clusters {
                    println!(
                        "cluster {}: distance {:.4}, boundary {:.4}",
                        c.cluster, c.distance, c.boundary
                    );
                }
            }
        }
        Command::Baseline {
            model,
            csvs,
            speed,
            speed_column,
            out,
        } => {
            let model = FieldModel::load(&model)?;
            let drives = csvs
                .iter()
                .map(|path| {
                    let name = path.display().to_string();
                    let series = TimeSeries::read_csv_with_gaps(path)?;
                    let speed = match (&speed_column, speed) {
                        (Some(column), _) => model
                            .recorded_speed(&series, column)
                            .with_context(|| name.clone())?,
                        (None, Some(v)) => v.into(),
                        (None, None) => unreachable!("clap requires --speed or --speed-column"),
                    };
                    Ok((name, series, speed))
                })
                .collect::<Result<Vec<_>>>()?;
            let (car, notes) = baseline::learn_car(&model, &drives)?;
            car.save(&out)?;
            for note in notes {
                println!("note: {note}");
            }
            println!(
                "wrote {}: the baseline of {} drives at {:.1}-{:.1} m/s",
                out.display(),
                car.drives,
                car.speed_range[0],
                car.speed_range[1]
            );
        }
        Command::Health {
            source,
            stop_time,
            step,
            channel,
            from,
            weighting,
            daily_hours,
            json,
            rrd,
        } => {
            let series = source.series(stop_time, step, std::slice::from_ref(&channel), false)?;
            let params = HealthParams {
                weighting,
                daily_hours,
                ..HealthParams::default()
            };
            let signal = series.channel(&channel)?;
            let rate = series.sample_rate()?;
            let start = series.index_at(from)?;
            let (exposure, traces) = Exposure::assess_traced(signal, rate, start, &params)?;
            if let Some(path) = rrd {
                recording::health::write(
                    &path,
                    &series.time,
                    (&channel, signal),
                    start,
                    &params,
                    (&exposure, &traces),
                )?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&exposure)?);
            } else {
                print!(
                    "{channel} from t = {} s: {}",
                    series.time[start],
                    exposure.text()
                );
            }
        }
        Command::Toolchain {
            passive,
            closed_loop,
            model,
            speeds,
            stop_time,
            out,
        } => {
            let model = PaperModel::load(&model)?;
            let scenario = match &model.provenance.scenario {
                Some(value) => serde_json::from_value(value.clone())
                    .context("the model's scenario cannot be read")?,
                None => Scenario::default(),
            };
            if let Some(v) = speeds.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                bail!("--speed {v} must be a positive number of m/s");
            }
            let ride = RideParams {
                speeds,
                stop_time,
                ..RideParams::default()
            };
            let (passive, closed_loop) = (System::open(&passive)?, System::open(&closed_loop)?);
            let systems = Systems {
                passive: &passive,
                closed_loop: &closed_loop,
            };
            let study = toolchain::study(&systems, &model, &scenario, &ride)?;
            write_toolchain(&study, &out)?;
            println!("report: {}", out.join("report.md").display());
        }
        Command::Field { fmu, plan, out } => {
            let plan = match plan {
                Some(path) => FieldPlan::read(&path)?,
                None => FieldPlan::default(),
            };
            // A folder whose run failed does not look complete.
            begin_report(&out)?;
            let field = diagnostics::field::run(&fmu, &plan)?;
            write_field(&field, &out)?;
            println!("field: {}", field.report.cost.summary());
            println!("recording: {}", out.join("recording.rrd").display());
            println!("report: {}", out.join("report.md").display());
        }
        Command::Paper {
            fmu,
            scenario: s,
            kmeans_replicates,
            out,
        } => {
            let s = scenario(&s)?;
            let params = train_params(kmeans_replicates);
            let paper = diagnostics::paper::run(&fmu, &s, &params)?;
            write_paper(&paper, &out, &params)?;
            println!("recording: {}", out.join("recording.rrd").display());
            println!("report: {}", out.join("report.md").display());
        }
    }
    Ok(())
}
