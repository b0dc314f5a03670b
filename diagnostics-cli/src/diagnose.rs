//! `diagnose`: a paper or field model's verdict on one recording.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use diagnostics::field::baseline;
use diagnostics::field::model::FieldModel;
use diagnostics::field::model::baseline::CarBaseline;
use diagnostics::kernel::signal::noise::Noise;
use diagnostics::paper::model::PaperModel;
use diagnostics_rerun as recording;
use serde::Serialize;

use crate::args::{ChannelPairs, Outputs, SensorNoise, SourceArgs, SpeedArgs};
use crate::model::Model;

/// Diagnose a logger's recording (CSV or MDF 4) or a fresh FMU run, by a
/// paper model or a field model (`field`'s model.json).
#[derive(clap::Args)]
pub struct Args {
    /// The model file: `paper`'s or `field`'s model.json.
    #[arg(long)]
    model: PathBuf,
    #[command(flatten)]
    speed: SpeedArgs,
    /// The car's own baseline (`baseline`'s file): a field model judges
    /// the drive against it too.
    #[arg(long)]
    baseline: Option<PathBuf>,
    #[command(flatten)]
    source: SourceArgs,
    #[command(flatten)]
    pairs: ChannelPairs,
    #[command(flatten)]
    noise: SensorNoise,
    #[command(flatten)]
    outputs: Outputs,
}

pub fn run(args: Args) -> Result<()> {
    match Model::load(&args.model)? {
        Model::Paper(model) => paper(&model, &args),
        Model::Field(model) => field(&model, &args),
    }
}

fn paper(model: &PaperModel, args: &Args) -> Result<()> {
    if args.baseline.is_some() {
        bail!("--baseline is for a field model; a paper model has no car baselines");
    }
    args.speed.refuse_for_paper()?;
    let source = args.source.source_mapped(&args.pairs, None, false)?;
    let noise = args.noise.of(model.measurement.noise_rms, &source)?;
    let signal = source.analysed(&model.measurement, noise.as_ref())?;
    let mut verdict = model.diagnose(&signal).with_context(|| source.name())?;
    if let Some(fault) = source.fault()? {
        verdict = verdict.knowing(&fault);
    }
    if let Some(path) = &args.outputs.rrd {
        recording::diagnosis::write(path, model, &signal, &verdict)?;
    }
    let json = args.outputs.json;
    print_verdict(&verdict, &verdict.text(), noise, "", json)?;
    if !json {
        for c in &verdict.clusters {
            println!(
                "cluster {}: distance {:.4}, boundary {:.4}",
                c.cluster, c.distance, c.boundary
            );
        }
    }
    Ok(())
}

fn field(model: &FieldModel, args: &Args) -> Result<()> {
    let car = args
        .baseline
        .as_deref()
        .map(CarBaseline::load)
        .transpose()?;
    let (source, series, speed) = args.speed.recording(model, &args.source, &args.pairs)?;
    let noise = args.noise.of(model.sensors.noise_rms, &source)?;
    let (mut verdict, curves) = model
        .diagnose_traced(&series, speed, noise.as_ref())
        .with_context(|| source.name())?;
    if let Some(car) = &car {
        verdict.baseline = Some(baseline::against(model, car, &verdict, &curves)?);
    }
    if let Some(path) = &args.outputs.rrd {
        recording::field::write_diagnosis(path, model, &series, (&verdict, &curves))?;
    }
    let json = args.outputs.json;
    print_verdict(&verdict, &verdict.text(), noise, " on each channel", json)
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
                "sensor noise added: {} r.m.s.{where_}, seed {}",
                n.rms, n.seed
            ),
            None => println!("no sensor noise added"),
        }
    }
    Ok(())
}
