//! The paper's pipeline end to end through the bundled FMU: the outcome the
//! paper reports must come out of our own simulation and learning.

#![forbid(unsafe_code)]

use std::sync::OnceLock;

use diagnostics::kernel::sim::cosim::Fmu;
use diagnostics::paper::dataset::{Dataset, measure_runs};
use diagnostics::paper::labels::LabelTable;
use diagnostics::paper::model::{Cluster, PaperModel, Provenance, TrainParams};
use diagnostics::paper::plan::Scenario;
use diagnostics::paper::study as paper;
use diagnostics::paper::study::PaperRun;

fn paper_on(threads: usize) -> PaperRun {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        paper::run(
            &interop::fmu_path(),
            &Scenario::default(),
            &TrainParams::default(),
        )
    })
    .expect("the paper pipeline runs")
}

/// The paper run on two threads, shared by the tests that read it.
fn paper_run() -> &'static PaperRun {
    static RUN: OnceLock<PaperRun> = OnceLock::new();
    RUN.get_or_init(|| paper_on(2))
}

#[test]
fn the_paper_pipeline_gives_the_papers_findings() {
    let run = paper_run();
    let r = &run.report;
    assert_eq!(r.runs, 46, "10 % to 100 % in 2 % steps");

    // Table 3: four clusters over contiguous, severity-ordered ranges that
    // together cover the sweep.
    assert_eq!(r.table3.len(), 4);
    let stats: Vec<Cluster> = r.table3.iter().map(|c| c.stats.clone()).collect();
    assert!(contiguous(&stats), "{:?}", ranges(&stats));
    let membership: f64 = r.table3.iter().map(|c| c.stats.membership).sum();
    assert!((membership - 1.0).abs() < 1e-12);

    // The network is validated three ways, each on windows it never saw.
    let v = &r.validation;
    for score in [&v.holdout, &v.run_held_out.score, &v.k_fold.score] {
        let total: usize = score.confusion_matrix.iter().flatten().sum();
        assert_eq!(total, score.samples);
        assert!(
            score.accuracy > 0.5,
            "far better than chance: {}",
            score.accuracy
        );
    }
    assert!(!v.run_held_out.held_out_runs.is_empty());
    assert_eq!(
        v.gaps.len(),
        12,
        "32-38, 52-58 and 82-88 % are reported apart"
    );

    // Tables 4 and 5: the usual road is read right and trusted; every
    // unusual road is an unknown pattern.
    assert_eq!(r.table4.len(), 8);
    for t in &r.table4 {
        if t.road == "5-mm sinusoidal" {
            let want = if t.reduction == 30.0 {
                "Good"
            } else {
                "Fail high"
            };
            assert_eq!(t.judged.prediction, want, "set {}", t.set);
            assert!(!t.judged.outlier, "set {} is a known pattern", t.set);
        } else {
            assert!(
                t.judged.outlier,
                "set {} ({}) must be flagged",
                t.set, t.road
            );
        }
    }
    driver_exposure(&r.exposure);
    for (t4, t5) in r.table4.iter().zip(&r.table5) {
        let outside_all = t5
            .clusters
            .iter()
            .all(|c| c.outside && c.distance > c.boundary);
        assert_eq!(
            outside_all, t4.judged.outlier,
            "Table 5 agrees with Table 4 for set {}",
            t4.set
        );
    }
}

/// The reduction range of each cluster's runs, percent.
fn ranges(clusters: &[Cluster]) -> Vec<(f64, f64)> {
    clusters
        .iter()
        .map(|c| {
            (
                c.reduction_min.unwrap_or(f64::NAN),
                c.reduction_max.unwrap_or(f64::NAN),
            )
        })
        .collect()
}

/// Table 3 as the paper has it: from 10 % to 100 %, each cluster's runs
/// starting one 2 % step after the previous cluster's end.
fn contiguous(clusters: &[Cluster]) -> bool {
    let r = ranges(clusters);
    r.first().is_some_and(|f| f.0 == 10.0)
        && r.last().is_some_and(|l| l.1 == 100.0)
        && r.windows(2)
            .all(|w| w[1].0 == w[0].1 + 2.0 && w[0].0 <= w[0].1)
}

#[test]
fn table_3_is_contiguous_for_nine_of_ten_noise_seeds() {
    let fmu = Fmu::open(&interop::fmu_path()).unwrap();
    let mut good = 0;
    for seed in 1..=10 {
        let mut s = Scenario::default();
        s.noise.seed = seed;
        let runs = s.training_runs();
        let measured = measure_runs(&fmu, &s, &runs, "sweep").unwrap();
        let data = Dataset::from_runs(&s, &runs, &measured).unwrap();
        let params = TrainParams::default();
        let provenance = Provenance {
            fmu_guid: None,
            scenario: None,
            dataset: None,
            train: params.clone(),
            tool: "test".into(),
            learned: Vec::new(),
        };
        let (model, _) = PaperModel::fit(
            &data,
            &LabelTable::default(),
            s.measurement(),
            s.features.clone(),
            &params,
            provenance,
        )
        .unwrap();
        let ok = contiguous(&model.clusters);
        good += ok as usize;
        println!(
            "noise seed {seed:2}: Table 3 runs {:?} {}",
            ranges(&model.clusters),
            if ok { "contiguous" } else { "NOT contiguous" }
        );
    }
    assert!(good >= 9, "{good} of 10 seeds give a contiguous Table 3");
}

#[test]
fn roads_fed_back_are_learned_and_the_usual_road_is_not_unlearned() {
    let run = paper_run();
    let f = run.report.feedback.as_ref().expect("the paper feeds back");
    assert_eq!(f.runs.len(), 3 * 12, "three unusual roads at 12 reductions");
    assert!(
        f.runs.iter().all(|id| !id.starts_with("usual")),
        "{:?}",
        f.runs
    );
    assert_eq!(f.table4.len(), 8);
    for (t, before) in f.table4.iter().zip(&run.report.table4) {
        assert_eq!(t.before, before.judged, "set {}: Table 4 as it was", t.set);
        assert_eq!(t.after.prediction, t.truth, "set {} ({})", t.set, t.road);
        assert!(
            !t.after.outlier,
            "set {} ({}): {:?}",
            t.set, t.road, t.after
        );
    }
    // Every unusual road was an unknown pattern before, so the test above
    // sees the feedback change something.
    assert!(
        f.table4
            .iter()
            .filter(|t| t.road != "5-mm sinusoidal")
            .all(|t| t.before.outlier)
    );
    assert_eq!(f.holdout_accuracy_after, f.holdout_accuracy_before);

    let (learned, dataset) = run.learned.as_ref().unwrap();
    // The refit's starts race, and its file says so; a first fit's do not.
    assert!(learned.provenance.train.mlp.race);
    assert!(!run.model.provenance.train.mlp.race);
    let fed = &learned.provenance.learned;
    assert_eq!(fed.len(), 1);
    assert_eq!(fed[0].windows, f.windows);
    assert_eq!(f.windows, 3 * 12 * 18, "18 windows a run");
    assert_eq!(dataset.rows.len(), run.dataset.rows.len() + f.windows);
    assert!(learned.trained_on(dataset).unwrap());
    assert!(
        !learned.trained_on(&run.dataset).unwrap(),
        "not without the feedback"
    );
    assert!(run.model.trained_on(&run.dataset).unwrap());

    // The learned model round-trips through its file and says the same.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("learned-model.json");
    learned.save(&path).unwrap();
    let loaded = PaperModel::load(&path).unwrap();
    assert_eq!(&loaded, learned);
    for ((_, measured, _), t) in run.tests.iter().zip(&f.table4) {
        let verdict = loaded.diagnose(&measured.signal).unwrap();
        assert_eq!(paper::Judgement::from(&verdict), t.after, "set {}", t.set);
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let one = paper_on(1);
    let two = paper_run();
    assert_eq!(&one.report, &two.report);
    assert_eq!(&one.model, &two.model);
}

#[test]
fn the_usual_road_is_trusted_whatever_the_sensor_noise() {
    // The verdict on a usual-road run must not hang on one noise draw: 30
    // fresh noise seeds, each run read right and inside the clusters.
    let run = paper_run();
    let scenario = Scenario::default();
    let fmu = diagnostics::kernel::sim::cosim::Fmu::open(&interop::fmu_path()).unwrap();
    for (reduction, class) in [(30.0, "Good"), (100.0, "Fail high")] {
        let test = scenario
            .test_runs()
            .into_iter()
            .find(|r| r.road == diagnostics::paper::plan::Road::Usual && r.reduction == reduction)
            .unwrap();
        let series = fmu.simulate(&scenario.spec(&test), "noise").unwrap();
        for seed in 0..30 {
            let signal = scenario.measure(&series, 10_000 + seed).unwrap();
            let verdict = run.model.diagnose(&signal).unwrap();
            assert_eq!(verdict.class, class, "{reduction} %, seed {seed}");
            assert!(
                !verdict.unknown_pattern,
                "{reduction} %, seed {seed}: {:?}",
                verdict.clusters
            );
        }
    }
}

/// The exposure study: every road at every severity, judged as ISO 2631-1
/// says, and physically sound.
fn driver_exposure(rows: &[diagnostics::exposure::study::ExposureRow]) {
    use diagnostics::exposure::iso2631::Zone;
    assert_eq!(rows.len(), 3 * 11, "sine, class A, class C at 0-100 %");
    assert!(
        rows.iter().all(|r| r.channel == "acc_seat"),
        "the seat by default"
    );
    let of = |road: &str| -> Vec<&diagnostics::exposure::study::ExposureRow> {
        rows.iter().filter(|r| r.road == road).collect()
    };
    let (sine, a, c) = (of("sine"), of("class_a"), of("class_c"));
    for ((s, a), c) in sine.iter().zip(&a).zip(&c) {
        assert_eq!((s.reduction, a.reduction), (c.reduction, c.reduction));
        // Class C has 16 times class A's PSD on the same phases: 4 times its
        // amplitude; the car is nearly linear at these amplitudes.
        let ratio = c.exposure.a_w / a.exposure.a_w;
        assert!(
            (ratio - 4.0).abs() < 0.04,
            "{} %: C/A = {ratio}",
            c.reduction
        );
        assert!(
            a.exposure.a_w > 2.0 * s.exposure.a_w,
            "roughness dominates the 5 mm sine"
        );
        for e in [&s.exposure, &a.exposure, &c.exposure] {
            assert_eq!(e.valid_up_to_hz, 50.0);
            assert!((e.duration - 19.0).abs() < 1e-9, "21-40 s: {}", e.duration);
            assert_eq!(e.daily_hours, 2.0);
            assert!(e.mtvv >= e.a_w && e.crest_factor > 1.0);
        }
    }
    assert!(c.iter().all(|r| r.exposure.a_w > 0.3), "class C is felt");
    assert!(sine.iter().all(|r| r.exposure.zone == Zone::Below));
}

/// ISO 2631-1:1997 Table 3, the Wk column: the weighting factor, x 1000,
/// of each one-third-octave band from 0.25 to 40 Hz, by nominal centre.
const TABLE_3_WK: [(f64, f64); 23] = [
    (0.25, 182.0),
    (0.315, 263.0),
    (0.4, 352.0),
    (0.5, 418.0),
    (0.63, 459.0),
    (0.8, 477.0),
    (1.0, 482.0),
    (1.25, 484.0),
    (1.6, 494.0),
    (2.0, 531.0),
    (2.5, 631.0),
    (3.15, 804.0),
    (4.0, 967.0),
    (5.0, 1039.0),
    (6.3, 1054.0),
    (8.0, 1036.0),
    (10.0, 988.0),
    (12.5, 902.0),
    (16.0, 768.0),
    (20.0, 636.0),
    (25.0, 513.0),
    (31.5, 405.0),
    (40.0, 314.0),
];

/// The weighted r.m.s. by the standard's band method (its Eq. 2):
/// `a_w = sqrt(sum (W_i a_i)^2)`, with each band's r.m.s. `a_i` taken from
/// the spectrum, between the exact band edges `10^((n -+ 1/2)/10)` Hz.
fn band_weighted_rms(signal: &[f64], rate: f64) -> f64 {
    use realfft::RealFftPlanner;
    let n = signal.len();
    let mut input = signal.to_vec();
    let mut spectrum = RealFftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .make_output_vec();
    RealFftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .process(&mut input, &mut spectrum)
        .unwrap();
    // The mean square carried by bin k of a one-sided spectrum.
    let power = |k: usize| 2.0 * spectrum[k].norm_sqr() / (n * n) as f64;
    TABLE_3_WK
        .iter()
        .map(|&(nominal, factor)| {
            let band = (10.0 * f64::log10(nominal)).round();
            let (low, high) = (
                10f64.powf((band - 0.5) / 10.0),
                10f64.powf((band + 0.5) / 10.0),
            );
            let bins = (1..spectrum.len()).filter(|&k| {
                let f = k as f64 * rate / n as f64;
                low <= f && f < high
            });
            (factor / 1000.0).powi(2) * bins.map(power).sum::<f64>()
        })
        .sum::<f64>()
        .sqrt()
}

#[test]
fn the_exposure_is_what_the_standards_band_method_gives() {
    use diagnostics::exposure::study::FaultRuns;
    let scenario = Scenario::default();
    let fmu = Fmu::open(&interop::fmu_path()).unwrap();
    let exposure = &paper_run().report.exposure;
    for (road, reduction) in [("class_c", 0.0), ("class_c", 50.0), ("class_a", 100.0)] {
        let plan = scenario.exposure.roads.iter().find(|r| r.name == road);
        let values = plan.unwrap().start_values.clone();
        let channels = vec![scenario.channel.clone(), "acc_seat".into()];
        let spec = scenario.run_spec(reduction, values, channels);
        let series = fmu.simulate(&spec, "band method").unwrap();
        let measurement = FaultRuns::measurement(&scenario);
        let analysed = measurement.range(&series).unwrap();
        let seat = &series.channel("acc_seat").unwrap()[analysed];
        let row = exposure
            .iter()
            .find(|r| r.road == road && r.reduction == reduction)
            .unwrap();
        let bands = band_weighted_rms(seat, measurement.sample_rate);
        // The filter weighs continuously, the bands in steps of a third
        // of an octave: they agree to within 2 %.
        let ratio = row.exposure.a_w / bands;
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "{road} at {reduction} %: a_w {} against the bands' {bands}",
            row.exposure.a_w
        );
    }
}
