//! `health`: ISO 2631-1 whole-body vibration of one channel.

use anyhow::Result;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use diagnostics::exposure::iso2631::{Exposure, HealthParams, Weighting};
use diagnostics::kernel::recording::Recording;
use diagnostics::kernel::sim::source::Source;
use diagnostics_rerun as recording;

use crate::args::{Outputs, SourceArgs};

/// ISO 2631-1 whole-body vibration of a channel (the driver's seat by
/// default), from a logger's recording at its own rate, or a fresh FMU run.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    source: SourceArgs,
    /// Length of a run, s.
    #[arg(
        long,
        default_value_t = 40.0,
        requires = "run",
        allow_negative_numbers = true
    )]
    stop_time: f64,
    /// Communication step of a run = sampling interval, s.
    #[arg(
        long,
        default_value_t = 0.01,
        requires = "run",
        allow_negative_numbers = true
    )]
    step: f64,
    /// The channel judged, an acceleration (in a recording, under its
    /// recorded name, or a model name the --channels map gives).
    #[arg(long, default_value = "acc_seat")]
    channel: String,
    /// Judge from this time on, s; the weighting runs from the start.
    /// The default is the paper's fault at 20 s plus 1 s of settling.
    #[arg(long, default_value_t = 21.0)]
    from: f64,
    /// The frequency weighting: wk (vertical) or wd (horizontal).
    #[arg(
        long,
        default_value = "wk",
        value_parser = PossibleValuesParser::new(["wk", "wd"])
            .map(|s| s.parse::<Weighting>().expect("a listed weighting"))
    )]
    weighting: Weighting,
    /// Hours a day at the wheel, for A(8) and the daily VDV.
    #[arg(long, default_value_t = HealthParams::default().daily_hours)]
    daily_hours: f64,
    #[command(flatten)]
    outputs: Outputs,
}

pub fn run(args: Args) -> Result<()> {
    let channel = &args.channel;
    let source = args.source.source()?;
    let channels = std::slice::from_ref(channel);
    let series = match &source {
        Source::Recording { path, map } => {
            Recording::read(path)?.series(map, channels, None, false)?
        }
        run => run.series(args.stop_time, args.step, channels, false)?,
    };
    let params = HealthParams {
        weighting: args.weighting,
        daily_hours: args.daily_hours,
        ..HealthParams::default()
    };
    let signal = series.channel(channel)?;
    let rate = series.sample_rate()?;
    let start = series.index_at(args.from)?;
    let (exposure, traces) = Exposure::assess_traced(signal, rate, start, &params)?;
    if let Some(path) = &args.outputs.rrd {
        recording::health::write(
            path,
            &series.time,
            (channel, signal),
            start,
            &params,
            (&exposure, &traces),
        )?;
    }
    if args.outputs.json {
        println!("{}", serde_json::to_string_pretty(&exposure)?);
    } else {
        print!(
            "{channel} from t = {} s: {}",
            series.time[start],
            exposure.text()
        );
    }
    Ok(())
}
