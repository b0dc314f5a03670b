//! Where a study's recordings come from: the FMU, simulated here, or a
//! study's shards, simulated elsewhere. The study is the same code either
//! way, so a merged study is the one-machine study.

use std::path::Path;

use anyhow::Result;
use rayon::prelude::*;

use crate::field::model::Sample;
use crate::field::population::Nominal;
use crate::kernel::signal::series::TimeSeries;
use crate::kernel::sim::cosim::Fmu;

use crate::field::plan::FieldPlan;
use crate::field::runs::FieldRun;

/// The recordings of a study's runs.
pub trait Simulator: Sync {
    /// The GUID of the FMU the runs are simulated with.
    fn guid(&self) -> &str;
    /// Each run's sample (its features, measured as the plan's sensors
    /// measure them, with its noise), in the order of `runs`.
    fn samples(&self, runs: &[FieldRun], what: &str) -> Result<Vec<Sample>>;
    /// The run's recording as simulated, before any sensor noise.
    fn series(&self, run: &FieldRun) -> Result<TimeSeries>;
}

/// Runs simulated through the car's FMU on this machine.
pub struct Simulated<'a> {
    plan: &'a FieldPlan,
    fmu: Fmu,
    nominal: Nominal,
}

impl<'a> Simulated<'a> {
    /// The FMU at `path`, for `plan`'s runs; its start values are the
    /// nominal car the population varies.
    pub fn open(path: &Path, plan: &'a FieldPlan) -> Result<Self> {
        let fmu = Fmu::open(path)?;
        let nominal = Nominal::from_start_values(&fmu.start_values())?;
        Ok(Simulated { plan, fmu, nominal })
    }
}

impl Simulator for Simulated<'_> {
    fn guid(&self) -> &str {
        self.fmu.guid()
    }

    /// In parallel, one FMU instance per run.
    fn samples(&self, runs: &[FieldRun], what: &str) -> Result<Vec<Sample>> {
        let bar = crate::kernel::progress::bar(runs.len(), what);
        let samples = runs
            .par_iter()
            .map(|run| {
                let s = run.sample(self.plan, &self.fmu, &self.nominal);
                bar.inc(1);
                s
            })
            .collect::<Result<Vec<_>>>();
        bar.finish_and_clear();
        samples
    }

    fn series(&self, run: &FieldRun) -> Result<TimeSeries> {
        run.simulate(self.plan, &self.fmu, &self.nominal)
    }
}
