//! `learn`: labelled windows fed back into a model's training, every stage
//! refitted (the paper's future work).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use diagnostics::field::feedback;
use diagnostics::field::model::FieldModel;
use diagnostics::paper::dataset::Dataset;
use diagnostics::paper::feedback as learned;
use diagnostics::paper::model::{PaperModel, write_dataset};

use crate::args::{ChannelPairs, SensorNoise, SourceArgs, SpeedArgs};
use crate::model::Model;

/// Feed labelled windows back into a model's training and refit every
/// stage: scaler, PCA, clusters and network (the paper's future work).
/// A field model takes one recording with its true condition (a run it
/// called unknown, say) and is fitted again on its training runs and it.
#[derive(clap::Args)]
pub struct Args {
    /// The model file: `paper`'s or `field`'s model.json.
    #[arg(long)]
    model: PathBuf,
    /// The dataset the model was trained on; by default `dataset.csv`
    /// beside the model, where `paper` writes it, or `features.csv`
    /// beside a field model.
    #[arg(long)]
    dataset: Option<PathBuf>,
    /// The run to feed back: a logger's recording with the model's
    /// channels, or a fresh FMU run.
    #[command(flatten)]
    source: SourceArgs,
    #[command(flatten)]
    pairs: ChannelPairs,
    #[command(flatten)]
    noise: SensorNoise,
    #[command(flatten)]
    speed: SpeedArgs,
    /// The run's true class, one of the model's (Table 2, or a field
    /// model's: `healthy`, `corner 2 damper`, ...).
    #[arg(long)]
    label: Option<String>,
    /// The run's fault reduction, percent, where known.
    #[arg(long)]
    reduction: Option<f64>,
    /// The batch form: a dataset CSV (as `sweep` writes it) whose
    /// labelled windows are all fed back with their labels, as they are.
    #[arg(long, conflicts_with_all = ["recording", "fmu", "ssp", "label", "reduction"])]
    windows: Option<PathBuf>,
    /// The model file to write.
    #[arg(long)]
    out: PathBuf,
    /// Also write the training dataset with the windows fed back, for
    /// the next `learn`.
    #[arg(long)]
    dataset_out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    match Model::load(&args.model)? {
        Model::Paper(model) => paper(&model, &args),
        Model::Field(model) => field(&model, &args),
    }
}

fn paper(model: &PaperModel, args: &Args) -> Result<()> {
    args.speed.refuse_for_paper()?;
    let dataset = beside(args, "dataset.csv");
    let data = Dataset::read_csv(&dataset)?;
    let (added, learned) = match (&args.windows, args.source.is_given(), &args.label) {
        (Some(windows), ..) => {
            let name = windows.display().to_string();
            learned::labelled_windows(model, Dataset::read_csv(windows)?, &name)?
        }
        (None, true, Some(label)) => {
            let source = args.source.source_mapped(&args.pairs, None, false)?;
            let noise = args.noise.of(model.measurement.noise_rms, &source)?;
            let signal = source.analysed(&model.measurement, noise.as_ref())?;
            let from = (source.describe(), noise);
            learned::run_windows(model, &signal, from, label, args.reduction)?
        }
        (None, true, None) => bail!("--label CLASS names the run's true class"),
        (None, false, _) => {
            bail!("give --recording FILE or --fmu FILE with --label CLASS, or --windows DATASET")
        }
    };
    let (learned_model, holdout, all) = model
        .learn(&data, &added, learned)
        .with_context(|| format!("learning on {}", dataset.display()))?;
    // The model last: it is what a user takes as the result.
    if let Some(path) = &args.dataset_out {
        let train = &learned_model.provenance.train;
        write_dataset(&all, path, &learned_model.labels, train)?;
    }
    learned_model.save(&args.out)?;
    println!(
        "wrote {}: {} windows fed back; hold-out accuracy {:.1} %",
        args.out.display(),
        added.rows.len(),
        100.0 * holdout.accuracy
    );
    Ok(())
}

/// A field model fitted again with one recording fed back as its label.
fn field(model: &FieldModel, args: &Args) -> Result<()> {
    if args.windows.is_some() {
        bail!("--windows is for a paper model; a field model learns one recording");
    }
    let label = (args.label.as_deref()).context("--label CLASS names the run's true condition")?;
    let condition = feedback::condition(label, args.reduction)?;
    let training = feedback::read_training(&beside(args, "features.csv"), model)?;
    let (source, series, speed) = args.speed.recording(model, &args.source, &args.pairs)?;
    let noise = args.noise.of(model.sensors.noise_rms, &source)?;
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
    if let Some(path) = &args.dataset_out {
        let all: Vec<_> = training.iter().chain([&sample]).cloned().collect();
        feedback::write_training(path, &learned, &all)?;
    }
    learned.save(&args.out)?;
    let unknown = if verdict.unknown { ", unknown" } else { "" };
    println!(
        "wrote {}: 1 run fed back as {label} (the model had called it {}{unknown}); {} training runs",
        args.out.display(),
        verdict.class,
        training.len() + 1
    );
    Ok(())
}

/// `--dataset`, or the file `name` beside the model.
fn beside(args: &Args, name: &str) -> PathBuf {
    args.dataset
        .clone()
        .unwrap_or_else(|| Path::new(&args.model).with_file_name(name))
}
