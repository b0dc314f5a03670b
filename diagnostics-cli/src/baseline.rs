//! `baseline`: one car's healthy signature from its first drives.

use std::path::PathBuf;

use anyhow::{Context, Result};
use diagnostics::field::baseline;
use diagnostics::field::model::FieldModel;
use diagnostics::kernel::signal::series::TimeSeries;

/// Learn one car's healthy signature from its first drives (CSV
/// recordings), for `diagnose --baseline`. Writes nothing when any
/// drive is refused.
#[derive(clap::Args)]
pub struct Args {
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
}

pub fn run(args: Args) -> Result<()> {
    let model = FieldModel::load(&args.model)?;
    let drives = args
        .csvs
        .iter()
        .map(|path| {
            let name = path.display().to_string();
            let series = TimeSeries::read_csv_with_gaps(path)?;
            let speed = match (&args.speed_column, args.speed) {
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
    car.save(&args.out)?;
    for note in notes {
        println!("note: {note}");
    }
    println!(
        "wrote {}: the baseline of {} drives at {:.1}-{:.1} m/s",
        args.out.display(),
        car.drives,
        car.speed_range[0],
        car.speed_range[1]
    );
    Ok(())
}
