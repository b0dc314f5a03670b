//! `train`: a paper model from a dataset CSV.

use std::path::PathBuf;

use anyhow::Result;
use diagnostics::paper::dataset::Dataset;
use diagnostics::paper::labels::LabelTable;
use diagnostics::paper::model::{PaperModel, Provenance};

use crate::args::{KMeansArgs, ScenarioArg};

/// Train a model on a dataset and write the model file.
#[derive(clap::Args)]
pub struct Args {
    /// The dataset CSV (`sweep`'s).
    #[arg(long)]
    dataset: PathBuf,
    /// The scenario the dataset was made with (features, channel).
    #[command(flatten)]
    scenario: ScenarioArg,
    #[command(flatten)]
    kmeans: KMeansArgs,
    /// Seed of the K-means starts.
    #[arg(long)]
    kmeans_seed: Option<u64>,
    /// The model file to write.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let s = args.scenario.read()?;
    let data = Dataset::read_csv(&args.dataset)?;
    let mut params = args.kmeans.train_params();
    if let Some(seed) = args.kmeans_seed {
        params.kmeans.seed = seed;
    }
    let dataset = Some(args.dataset.display().to_string());
    let (model, validation) = PaperModel::fit(
        &data,
        &LabelTable::default(),
        s.measurement(),
        s.features.clone(),
        &params,
        Provenance::first_fit(&s, (None, dataset), &params)?,
    )?;
    model.save(&args.out)?;
    println!(
        "wrote {}: hold-out accuracy {:.1} %, whole runs held out {:.1} %, {}-fold {:.1} %",
        args.out.display(),
        100.0 * validation.holdout.accuracy,
        100.0 * validation.run_held_out.score.accuracy,
        validation.k_fold.folds,
        100.0 * validation.k_fold.score.accuracy
    );
    Ok(())
}
