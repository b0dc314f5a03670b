//! The command line as a user meets it: outputs, and one clear error line
//! with a non-zero exit for bad input, each case a test of its own.

#![forbid(unsafe_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn diagnostics(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_diagnostics"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs the binary and insists that it succeeds, showing its stderr if not.
fn succeeds(args: &[&str]) -> Output {
    let out = diagnostics(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn fails_with(out: &Output, words: &str) {
    assert!(!out.status.success(), "must fail, expected: {words}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(words), "{err}");
}

/// A fresh folder under the target directory, removed at the next run.
fn tempdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Whatever stands in `dir`, hidden partial files included.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn fmu() -> String {
    interop::fmu_path().to_str().unwrap().to_string()
}

/// One `paper` run, shared by the tests that need its model.
fn paper_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let out = tempdir("cli-paper");
        let run = succeeds(&["paper", "--fmu", &fmu(), "--out", out.to_str().unwrap()]);
        assert!(String::from_utf8_lossy(&run.stdout).contains("report.md"));
        out
    })
}

fn model() -> String {
    paper_dir().join("model.json").to_str().unwrap().to_string()
}

/// `simulate` into `run.csv` of a fresh folder `name`, with `args`.
fn simulate_csv(name: &str, args: &[&str]) -> String {
    let csv = tempdir(name).join("run.csv");
    let (fmu, out) = (fmu(), csv.to_str().unwrap().to_string());
    let mut all = vec!["simulate", "--fmu", &fmu, "--out", &out];
    all.extend(args);
    succeeds(&all);
    out
}

/// A run at a 100 % reduction with `acc_corner1` and `z`, sampled every
/// `step` seconds.
fn simulated(name: &str, step: &str) -> String {
    simulate_csv(
        name,
        &[
            "--set",
            "fault_reduction=1.0",
            "--step",
            step,
            "--channel",
            "acc_corner1",
            "--channel",
            "z",
        ],
    )
}

fn verdict(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&succeeds(args).stdout).unwrap()
}

#[test]
fn paper_writes_every_file_and_a_complete_report() {
    let out = paper_dir();
    assert_eq!(
        files(out),
        [
            "dataset.csv",
            "learned-dataset.csv",
            "learned-model.json",
            "model.json",
            "recording.rrd",
            "report.json",
            "report.md"
        ]
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    for key in [
        "table3",
        "validation",
        "table4",
        "table5",
        "feedback",
        "exposure",
        "recording",
    ] {
        assert!(report.get(key).is_some(), "{key}");
    }
    assert_eq!(
        report["validation"]["confusion_matrix"]
            .as_array()
            .unwrap()
            .len(),
        4
    );
    assert!(report["table3"][0]["membership"].as_f64().unwrap() > 0.0);
}

#[test]
fn paper_without_feedback_leaves_no_learned_model_behind() {
    // Over a complete run with feedback: its learned files must go.
    let out = tempdir("cli-paper-no-feedback");
    for name in files(paper_dir()) {
        std::fs::copy(paper_dir().join(&name), out.join(&name)).unwrap();
    }
    let scenario = out.join("scenario.toml");
    std::fs::write(&scenario, "feedback_reductions = []\n").unwrap();
    let (fmu, scenario, dir) = (fmu(), scenario.to_str().unwrap(), out.to_str().unwrap());
    succeeds(&["paper", "--fmu", &fmu, "--scenario", scenario, "--out", dir]);
    let left = files(&out);
    assert!(!left.iter().any(|f| f.starts_with("learned")), "{left:?}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert!(report["feedback"].is_null());
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("None: the scenario's `feedback_reductions` is empty."));
}

#[test]
fn a_rough_road_is_an_unknown_pattern_with_a_recording() {
    let dir = tempdir("cli-rough");
    let rrd = dir.join("diagnosis.rrd");
    let rough = succeeds(&[
        "diagnose",
        "--model",
        &model(),
        "--fmu",
        &fmu(),
        "--set",
        "road_amplitude=0.015",
        "--set",
        "fault_reduction=0.3",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&rough.stdout).contains("UNKNOWN PATTERN"));
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
    assert_eq!(files(&dir), ["diagnosis.rrd"]);
}

#[test]
fn a_fresh_fmu_run_gets_the_models_sensor_noise_by_default() {
    let run = |extra: &[&str]| {
        let mut args = vec!["diagnose", "--json", "--fmu"];
        let (fmu, model) = (fmu(), model());
        args.push(&fmu);
        args.extend(["--model", &model, "--set", "fault_reduction=0.3"]);
        args.extend(extra);
        verdict(&args)
    };
    let noisy = run(&[]);
    assert_eq!(noisy["class"], "Good", "{noisy}");
    assert_eq!(noisy["unknown_pattern"], false, "{noisy}");
    assert_eq!(noisy["noise"]["rms"], 0.01);
    assert_eq!(noisy["noise"]["seed"], 0);
    let clean = run(&["--no-noise"]);
    assert!(clean["noise"].is_null());
    assert_eq!(
        clean["unknown_pattern"], true,
        "a clean signal is not what was learned"
    );
}

#[test]
fn a_csv_of_a_usual_run_is_read_right_and_trusted() {
    let csv = simulated("cli-csv", "0.01");
    let v = verdict(&[
        "diagnose",
        "--model",
        &model(),
        "--recording",
        &csv,
        "--add-noise",
        "--json",
    ]);
    assert_eq!(v["class"], "Fail high");
    assert_eq!(v["unknown_pattern"], false);
}

#[test]
fn a_csv_sampled_faster_is_resampled_to_the_models_rate() {
    let fast = simulated("cli-200hz", "0.005");
    let slow = simulated("cli-100hz", "0.01");
    let at = |csv: &str| {
        verdict(&[
            "diagnose",
            "--model",
            &model(),
            "--recording",
            csv,
            "--add-noise",
            "--json",
        ])
    };
    let (fast, slow) = (at(&fast), at(&slow));
    assert_eq!(fast["class"], "Fail high", "{fast}");
    assert_eq!(fast["unknown_pattern"], false, "{fast}");
    assert_eq!(fast["class"], slow["class"]);
}

#[test]
fn a_csv_sampled_slower_is_refused() {
    let csv = simulated("cli-50hz", "0.02");
    fails_with(
        &diagnostics(&["diagnose", "--model", &model(), "--csv", &csv]),
        "sampled at 50 Hz, below the model's 100 Hz",
    );
}

#[test]
fn a_model_of_another_schema_version_is_refused_naming_both() {
    let dir = tempdir("cli-schema");
    let text = std::fs::read_to_string(model()).unwrap();
    let old = dir.join("old.json");
    std::fs::write(
        &old,
        text.replacen("\"schema_version\": 2", "\"schema_version\": 1", 1),
    )
    .unwrap();
    let csv = simulated("cli-schema-csv", "0.01");
    fails_with(
        &diagnostics(&["diagnose", "--model", old.to_str().unwrap(), "--csv", &csv]),
        "has model schema version 1; this program reads version 2",
    );
}

#[test]
fn a_truncated_model_is_refused() {
    let dir = tempdir("cli-cut");
    let text = std::fs::read_to_string(model()).unwrap();
    let cut = dir.join("cut.json");
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    fails_with(
        &diagnostics(&[
            "diagnose",
            "--model",
            cut.to_str().unwrap(),
            "--fmu",
            &fmu(),
        ]),
        "truncated",
    );
}

#[test]
fn a_csv_without_the_channel_is_refused() {
    diagnose_refuses_csv(
        "cli-channel",
        "time,z\n0,0\n0.01,0\n",
        "no channel 'acc_corner1'",
    );
}

#[test]
fn an_unknown_variable_is_refused_and_leaves_nothing() {
    let dir = tempdir("cli-unknown");
    let out = dir.join("x.csv");
    fails_with(
        &diagnostics(&[
            "simulate",
            "--fmu",
            &fmu(),
            "--set",
            "no_such=1",
            "--out",
            out.to_str().unwrap(),
        ]),
        "no variable 'no_such'",
    );
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
}

#[test]
fn a_run_that_diverges_is_refused_and_leaves_nothing() {
    let dir = tempdir("cli-diverges");
    let out = dir.join("y.csv");
    fails_with(
        &diagnostics(&[
            "simulate",
            "--fmu",
            &fmu(),
            "--set",
            "solver_step=1",
            "--step",
            "1",
            "--out",
            out.to_str().unwrap(),
        ]),
        "non-finite",
    );
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
}

#[test]
fn a_device_is_not_replaced_by_an_output() {
    fails_with(
        &diagnostics(&[
            "simulate",
            "--fmu",
            &fmu(),
            "--stop-time",
            "1",
            "--out",
            "/dev/null",
        ]),
        "/dev/null exists and is not a regular file",
    );
    assert!(Path::new("/dev/null").exists());
}

/// A rough road's seat acceleration, written once.
fn rough_csv() -> &'static str {
    static CSV: OnceLock<String> = OnceLock::new();
    CSV.get_or_init(|| {
        simulate_csv(
            "cli-health",
            &["--set", "road_class=3", "--channel", "acc_seat"],
        )
    })
}

#[test]
fn health_of_a_csv_equals_that_of_the_same_fmu_run() {
    let from_csv = verdict(&["health", "--csv", rough_csv(), "--json"]);
    let from_fmu = verdict(&["health", "--fmu", &fmu(), "--set", "road_class=3", "--json"]);
    assert_eq!(from_csv, from_fmu, "the CSV holds the run");
    assert!(from_csv["a_w"].as_f64().unwrap() > 0.3);
    assert_eq!(from_csv["valid_up_to_hz"].as_f64(), Some(50.0));
}

/// The seat's channel as a logger writes it, in g under its own name,
/// found through a car's map, is judged as the run it holds.
#[test]
fn health_of_a_loggers_csv_in_g_reads_it_through_the_map() {
    let dir = tempdir("cli-health-logger");
    let text = std::fs::read_to_string(rough_csv()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time,acc_seat"));
    let mut logged = String::from("time [s],Seat_Z [g]\n");
    for line in lines {
        let (t, a) = line.split_once(',').unwrap();
        let a: f64 = a.parse().unwrap();
        logged += &format!("{t},{}\n", a / 9.80665);
    }
    let (csv, map) = (dir.join("logger.csv"), dir.join("car.toml"));
    std::fs::write(&csv, logged).unwrap();
    std::fs::write(&map, "[channels]\nacc_seat = \"Seat_Z\"\n").unwrap();
    let (csv, map) = (csv.to_str().unwrap(), map.to_str().unwrap());
    let logger = verdict(&["health", "--recording", csv, "--channels", map, "--json"]);
    let run = verdict(&["health", "--recording", rough_csv(), "--json"]);
    let a_w = |v: &serde_json::Value| v["a_w"].as_f64().unwrap();
    assert!(
        (a_w(&logger) / a_w(&run) - 1.0).abs() < 1e-12,
        "{logger} {run}"
    );
    // Under its own name, without the map.
    let named = verdict(&[
        "health",
        "--recording",
        csv,
        "--channel",
        "Seat_Z",
        "--json",
    ]);
    assert_eq!(named["a_w"], logger["a_w"]);
}

#[test]
fn health_prints_its_figures_and_writes_a_recording() {
    let dir = tempdir("cli-health-rrd");
    let rrd = dir.join("health.rrd");
    let text = succeeds(&[
        "health",
        "--csv",
        rough_csv(),
        "--daily-hours",
        "8",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert_eq!(files(&dir), ["health.rrd"]);
    for words in [
        "Wk weighting",
        "valid up to 50 Hz",
        "A(8)",
        "caution zone",
        "MTVV",
        "VDV",
    ] {
        assert!(stdout.contains(words), "{words}: {stdout}");
    }
}

/// `health` refuses each bad input with one line naming it.
fn health_refuses(args: &[&str], words: &str) {
    let mut all = vec!["health"];
    all.extend(args);
    fails_with(&diagnostics(&all), words);
}

#[test]
fn health_refuses_a_road_class_and_a_gd0_together() {
    health_refuses(
        &[
            "--fmu",
            &fmu(),
            "--set",
            "road_class=3",
            "--set",
            "road_gd0=1e-4",
        ],
        "not both",
    );
}

#[test]
fn health_refuses_a_road_class_out_of_range() {
    health_refuses(&["--fmu", &fmu(), "--set", "road_class=9"], "road_class");
}

#[test]
fn health_refuses_a_start_past_the_end() {
    health_refuses(
        &["--fmu", &fmu(), "--channel", "acc_corner1", "--from", "50"],
        "ends before t = 50 s",
    );
}

#[test]
fn health_refuses_a_csv_without_the_channel() {
    let other = tempdir("cli-health-channel").join("other.csv");
    std::fs::write(&other, "time,z\n0,0\n0.01,0\n").unwrap();
    health_refuses(&["--csv", other.to_str().unwrap()], "no channel 'acc_seat'");
}

#[test]
fn health_refuses_an_uneven_time_axis() {
    let uneven = tempdir("cli-health-uneven").join("uneven.csv");
    std::fs::write(&uneven, "time,acc_seat\n0,0\n0.01,0\n0.03,0\n").unwrap();
    health_refuses(
        &["--csv", uneven.to_str().unwrap(), "--from", "0"],
        "constant interval",
    );
}

#[test]
fn health_refuses_more_hours_than_a_day() {
    health_refuses(
        &["--csv", rough_csv(), "--daily-hours", "1e6"],
        "daily hours = 1000000 exceed a day",
    );
}

#[test]
fn health_refuses_samples_that_overflow_its_figures() {
    let dir = tempdir("cli-health-huge");
    let csv = dir.join("run.csv");
    let rows: String = (0..=4000)
        .map(|i| {
            format!(
                "{},{}\n",
                i as f64 / 100.0,
                if i == 2500 { 1e308 } else { 0.0 }
            )
        })
        .collect();
    std::fs::write(&csv, format!("time,acc_seat\n{rows}")).unwrap();
    health_refuses(
        &["--csv", csv.to_str().unwrap()],
        "samples this large overflow (the largest is 1e308",
    );
}

#[test]
fn health_refuses_an_unknown_weighting() {
    let bad = diagnostics(&["health", "--csv", rough_csv(), "--weighting", "wz"]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("invalid value 'wz'"), "{err}");
    assert!(
        err.contains("[possible values: wk, wd]"),
        "the choices are named: {err}"
    );
}

/// `simulate` with `args` fails with one line holding `words`, and leaves
/// nothing where its output would have gone.
fn simulate_refuses(case: &str, args: &[&str], words: &str) {
    let dir = tempdir(case);
    let out = dir.join("run.csv");
    let (fmu, out) = (fmu(), out.to_str().unwrap().to_string());
    let mut all = vec!["simulate", "--fmu", &fmu, "--out", &out];
    all.extend(args);
    fails_with(&diagnostics(&all), words);
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
}

/// One test per bad input, named for it.
macro_rules! simulate_refuses {
    ($($case:ident: [$($arg:expr),*] => $words:expr;)*) => {$(
        #[test]
        fn $case() {
            simulate_refuses(stringify!($case), &[$($arg),*], $words);
        }
    )*};
}

simulate_refuses! {
    simulate_refuses_a_negative_step: ["--step", "-0.01"] => "step = -0.01 s must be in (0, 1]";
    simulate_refuses_a_nan_step: ["--step", "nan"] => "step = NaN s must be in (0, 1]";
    simulate_refuses_an_infinite_step: ["--step", "inf"] => "step = inf s must be in (0, 1]";
    simulate_refuses_a_step_of_100_s: ["--step", "100"] => "step = 100 s must be in (0, 1]";
    simulate_refuses_an_endless_run: ["--stop-time", "inf"] => "stop time = inf s must be in [step, 86400]";
    simulate_refuses_a_run_of_years: ["--stop-time", "1e12"] => "stop time = 1000000000000 s";
    simulate_refuses_a_day_at_a_microsecond: ["--stop-time", "86400", "--step", "1e-6"] => "more than 10000000";
    simulate_refuses_a_fractional_road_class: ["--set", "road_class=2.7"] => "road_class = 2.7: an Integer variable takes a whole number";
    simulate_refuses_a_fractional_corner: ["--set", "fault_corner=4.9"] => "fault_corner = 4.9: an Integer variable";
    simulate_refuses_a_nan_road_class: ["--set", "road_class=nan"] => "road_class = NaN is not a finite number";
}

/// `diagnose` of a CSV holding `text` fails with one line holding `words`.
fn diagnose_refuses_csv(case: &str, text: &str, words: &str) {
    let csv = tempdir(case).join("run.csv");
    std::fs::write(&csv, text).unwrap();
    fails_with(
        &diagnostics(&[
            "diagnose",
            "--model",
            &model(),
            "--csv",
            csv.to_str().unwrap(),
        ]),
        words,
    );
}

/// A CSV of `acc_corner1` from `t0` s for `seconds` at `rate` Hz, with
/// `edit` applied to the (time, value) rows.
fn csv_text(t0: f64, seconds: f64, rate: f64, edit: impl Fn(&mut Vec<(f64, f64)>)) -> String {
    let n = (seconds * rate) as usize;
    let mut rows: Vec<(f64, f64)> = (0..=n).map(|i| (t0 + i as f64 / rate, 0.0)).collect();
    edit(&mut rows);
    let body: String = rows.iter().map(|(t, v)| format!("{t},{v}\n")).collect();
    format!("time,acc_corner1\n{body}")
}

#[test]
fn diagnose_refuses_a_csv_with_a_nan_sample() {
    let text = csv_text(0.0, 40.0, 100.0, |_| {}).replacen("\n25,0\n", "\n25,nan\n", 1);
    diagnose_refuses_csv("cli-nan", &text, "'acc_corner1' has no sample at t = 25 s");
}

#[test]
fn diagnose_refuses_a_csv_that_starts_after_the_fault() {
    let text = csv_text(100.0, 40.0, 100.0, |_| {});
    diagnose_refuses_csv(
        "cli-late",
        &text,
        "starts at t = 100 s, after the analysis window's start at 20 s",
    );
}

#[test]
fn diagnose_refuses_time_in_milliseconds() {
    let text = csv_text(0.0, 40_000.0, 0.1, |_| {});
    diagnose_refuses_csv(
        "cli-ms",
        &text,
        "sampled at 0.1 Hz, below the model's 100 Hz",
    );
}

#[test]
fn diagnose_refuses_reversed_or_repeated_time() {
    let reversed = csv_text(0.0, 40.0, 100.0, |rows| rows.reverse());
    diagnose_refuses_csv("cli-reversed", &reversed, "constant interval");
    let repeated = csv_text(0.0, 40.0, 100.0, |rows| rows[10].0 = rows[9].0);
    // The row after a repeated instant is kept, as a Model Exchange
    // importer writes an event: the instant before it goes missing.
    diagnose_refuses_csv("cli-repeated", &repeated, "has no sample at t = 0.1 s");
}

#[test]
fn sweep_refuses_a_scenario_that_sweeps_backwards() {
    let dir = tempdir("cli-backwards");
    let scenario = dir.join("s.toml");
    std::fs::write(
        &scenario,
        "[reductions]\nfrom = 90.0\nto = 10.0\nstep = 2.0\n",
    )
    .unwrap();
    let out = dir.join("d.csv");
    fails_with(
        &diagnostics(&[
            "sweep",
            "--fmu",
            &fmu(),
            "--scenario",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]),
        "reductions: from = 90, to = 10, step = 2 must have 0 <= from <= to <= 100",
    );
    assert_eq!(files(&dir), ["s.toml"]);
}

/// `diagnose --json` of a fresh run of the 15 mm sine at `reduction`
/// (0-1) by `model`, with the model's noise.
fn high_sine_verdict(model: &str, reduction: f64) -> serde_json::Value {
    let (fmu, set) = (fmu(), format!("fault_reduction={reduction}"));
    verdict(&[
        "diagnose",
        "--json",
        "--fmu",
        &fmu,
        "--model",
        model,
        "--set",
        "road_amplitude=0.015",
        "--set",
        &set,
    ])
}

#[test]
fn learn_feeds_a_road_back_in_batch_and_then_one_run() {
    let dir = tempdir("cli-learn");
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    // The 15 mm sine at 90 and 100 %, labelled by reduction: Fail high.
    std::fs::write(
        path("sine.toml"),
        "start_values = { road_amplitude = 0.015 }\n[reductions]\nfrom = 90.0\nto = 100.0\nstep = 10.0\n",
    )
    .unwrap();
    let fmu = fmu();
    let sweep = ["sweep", "--fmu", &fmu, "--scenario", &path("sine.toml")];
    succeeds(&[&sweep[..], &["--out", &path("sine.csv")]].concat());
    let before = high_sine_verdict(&model(), 0.96);
    assert_eq!(before["unknown_pattern"], true, "{before}");

    let out = succeeds(&[
        "learn",
        "--model",
        &model(),
        "--windows",
        &path("sine.csv"),
        "--out",
        &path("model2.json"),
        "--dataset-out",
        &path("dataset2.csv"),
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("36 windows fed back"));
    let after = high_sine_verdict(&path("model2.json"), 0.96);
    assert_eq!(after["class"], "Fail high", "{after}");
    assert_eq!(after["unknown_pattern"], false, "{after}");
    let usual = verdict(&[
        "diagnose",
        "--json",
        "--fmu",
        &fmu,
        "--model",
        &path("model2.json"),
        "--set",
        "fault_reduction=0.3",
    ]);
    assert_eq!(
        usual["class"], "Good",
        "the usual road is not unlearned: {usual}"
    );
    assert_eq!(usual["unknown_pattern"], false, "{usual}");
    let dataset2 = std::fs::read_to_string(path("dataset2.csv")).unwrap();
    assert_eq!(
        dataset2
            .lines()
            .filter(|l| l.ends_with(",Fail high"))
            .count(),
        36
    );

    // One run of the sine at 30 %, fed back on top from its CSV with the
    // model's noise (seed 0), then read with other noise.
    let csv = simulate_csv(
        "cli-learn-run",
        &[
            "--set",
            "road_amplitude=0.015",
            "--set",
            "fault_reduction=0.3",
        ],
    );
    succeeds(&[
        "learn",
        "--model",
        &path("model2.json"),
        "--dataset",
        &path("dataset2.csv"),
        "--recording",
        &csv,
        "--add-noise",
        "--label",
        "Good",
        "--reduction",
        "30",
        "--out",
        &path("model3.json"),
    ]);
    let model3: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path("model3.json")).unwrap()).unwrap();
    let learned = model3["provenance"]["learned"].as_array().unwrap();
    assert_eq!(learned.len(), 2, "{learned:?}");
    assert_eq!(learned[0]["windows"], 36);
    assert_eq!(learned[1]["label"], "Good");
    assert_eq!(learned[1]["reduction"], 30.0);
    assert_eq!(learned[1]["windows"], 18);
    assert_eq!(learned[1]["noise"]["seed"], 0);
    let v = verdict(&[
        "diagnose",
        "--json",
        "--model",
        &path("model3.json"),
        "--recording",
        &csv,
        "--add-noise",
        "--noise-seed",
        "7",
    ]);
    assert_eq!(v["class"], "Good", "{v}");
    assert_eq!(v["unknown_pattern"], false, "{v}");
}

/// `learn` from the paper's model with `args` fails with one line holding
/// `words`, and writes no model.
fn learn_refuses(case: &str, args: &[&str], words: &str) {
    let dir = tempdir(case);
    let out = dir.join("model2.json");
    let (model, out) = (model(), out.to_str().unwrap().to_string());
    let mut all = vec!["learn", "--model", &model, "--out", &out];
    all.extend(args);
    fails_with(&diagnostics(&all), words);
    assert!(files(&dir).is_empty(), "{:?}", files(&dir));
}

#[test]
fn learn_refuses_a_class_the_model_does_not_have() {
    let csv = simulated("cli-learn-class", "0.01");
    learn_refuses(
        "cli-learn-class-out",
        &["--csv", &csv, "--label", "Broken"],
        "--label 'Broken' is not a class of the model (Good, Usual, Fail, Fail high)",
    );
}

#[test]
fn learn_refuses_a_reduction_that_is_no_percentage() {
    let csv = simulated("cli-learn-pct", "0.01");
    learn_refuses(
        "cli-learn-pct-out",
        &["--csv", &csv, "--label", "Fail high", "--reduction", "150"],
        "--reduction 150 is not a percentage 0-100",
    );
}

#[test]
fn learn_refuses_nothing_to_learn() {
    learn_refuses(
        "cli-learn-none",
        &[],
        "give --recording FILE or --fmu FILE with --label CLASS, or --windows DATASET",
    );
}

#[test]
fn learn_refuses_a_run_without_its_class() {
    let csv = simulated("cli-learn-unlabelled", "0.01");
    learn_refuses(
        "cli-learn-unlabelled-out",
        &["--csv", &csv],
        "--label CLASS names the run's true class",
    );
}

/// `learn` on the paper's dataset changed by `edit` fails with `words`.
fn learn_refuses_dataset(case: &str, edit: impl Fn(&str) -> String, words: &str) {
    let dir = tempdir(case);
    let text = std::fs::read_to_string(paper_dir().join("dataset.csv")).unwrap();
    let other = dir.join("dataset.csv");
    std::fs::write(&other, edit(&text)).unwrap();
    let csv = simulated(&format!("{case}-run"), "0.01");
    let other = other.to_str().unwrap();
    let args = ["--dataset", other, "--csv", &csv, "--label", "Fail high"];
    learn_refuses(&format!("{case}-out"), &args, words);
}

#[test]
fn learn_refuses_a_dataset_the_model_was_not_trained_on() {
    let without_a_run = |text: &str| {
        let lines: Vec<&str> = text.lines().collect();
        lines[..lines.len() - 18].join("\n")
    };
    learn_refuses_dataset(
        "cli-learn-foreign",
        without_a_run,
        "the training dataset is not the model's own",
    );
    // The paper's learned model is not trained on `dataset.csv`, beside it.
    let learned = paper_dir().join("learned-model.json");
    let out = tempdir("cli-learn-foreign-default").join("model2.json");
    let csv = simulated("cli-learn-foreign-default-run", "0.01");
    fails_with(
        &diagnostics(&[
            "learn",
            "--model",
            learned.to_str().unwrap(),
            "--csv",
            &csv,
            "--label",
            "Fail high",
            "--out",
            out.to_str().unwrap(),
        ]),
        "dataset.csv: the training dataset is not the model's own",
    );
}

#[test]
fn learn_refuses_a_dataset_of_other_features() {
    learn_refuses_dataset(
        "cli-learn-features",
        |text| text.replacen("rms", "r.m.s.", 1),
        "the training dataset does not have the model's feature columns",
    );
}

#[test]
fn diagnose_refuses_samples_that_overflow_the_features() {
    let text = csv_text(0.0, 40.0, 100.0, |rows| rows[2500].1 = 1e308);
    diagnose_refuses_csv(
        "cli-huge",
        &text,
        "= inf is not finite: samples this large overflow",
    );
}

#[test]
fn train_refuses_a_dataset_with_a_nan_cell() {
    let dir = tempdir("cli-train-nan");
    let text = std::fs::read_to_string(paper_dir().join("dataset.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut cells: Vec<&str> = lines[5].split(',').collect();
    cells[2] = "nan";
    lines[5] = cells.join(",");
    let dataset = dir.join("dataset.csv");
    std::fs::write(&dataset, lines.join("\n")).unwrap();
    let out = dir.join("model.json");
    fails_with(
        &diagnostics(&[
            "train",
            "--dataset",
            dataset.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]),
        "row 6, column 'rms': 'nan' is not a finite number",
    );
    assert_eq!(files(&dir), ["dataset.csv"]);
}

/// The closed-loop system of `systems/` with `edit` made to its SSD, packed
/// with the bundled FMUs into `dir/system.ssp`.
fn system_archive(dir: &Path, edit: impl Fn(String) -> String) -> String {
    use std::io::Write;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let ssd =
        std::fs::read_to_string(root.join("systems/closed-loop/SystemStructure.ssd")).unwrap();
    let fmus = interop::fmu_path().parent().unwrap().to_path_buf();
    let path = dir.join("system.ssp");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("SystemStructure.ssd", options).unwrap();
    zip.write_all(edit(ssd).as_bytes()).unwrap();
    for name in ["road", "suspension", "controller"] {
        zip.start_file(format!("resources/{name}.fmu"), options)
            .unwrap();
        zip.write_all(&std::fs::read(fmus.join(format!("{name}.fmu"))).unwrap())
            .unwrap();
    }
    zip.finish().unwrap();
    path.to_str().unwrap().to_string()
}

/// The CSV that `system` writes for the tool chain's archive with `args`.
fn system_table(name: &str, args: &[&str]) -> String {
    let dir = tempdir(name);
    let ssp = system_archive(&dir, |ssd| ssd);
    let out = dir.join("traces.csv");
    let mut all = vec!["system", "--ssp", &ssp, "--out", out.to_str().unwrap()];
    all.extend(args);
    succeeds(&all);
    std::fs::read_to_string(&out).unwrap()
}

#[test]
fn system_runs_an_ssp_archive_to_csv() {
    let table = system_table(
        "system-run",
        &["--stop-time", "0.5", "--set", "controller.c_sky=0"],
    );
    let header = table.lines().next().unwrap();
    // Every output connector the SSD declares, in its order.
    assert!(header.starts_with("time,road.road1,road.road2,road.road3,road.road4,car.acc_seat,"));
    assert!(header.ends_with("controller.f3,controller.f4"), "{header}");
    assert_eq!(table.lines().count(), 1 + 51);
    // With no skyhook damping the controller's forces stay 0.
    let last: Vec<f64> = table
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(&last[last.len() - 4..], &[0.0; 4]);
}

#[test]
fn a_system_run_ends_at_the_last_whole_step_before_its_stop_time() {
    let table = system_table(
        "system-odd-step",
        &[
            "--stop-time",
            "0.12",
            "--step",
            "0.0137",
            "--channel",
            "car.acc_seat",
        ],
    );
    let times: Vec<f64> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 9, "8 whole steps of 13.7 ms fit in 0.12 s");
    assert_eq!(times[8], 8.0 * 0.0137);
}

#[test]
fn system_refuses_a_miswired_ssd_in_one_line_and_writes_nothing() {
    let cases: [(&str, &str, &str, &str); 8] = [
        (
            "two components of one name",
            r#"<ssd:Component name="controller""#,
            r#"<ssd:Component name="car""#,
            "two components are named car",
        ),
        (
            "a parameter declared an output",
            r#"<ssd:Connector name="acc_seat" kind="output">"#,
            r#"<ssd:Connector name="V" kind="output">"#,
            "the connector car.V is declared an output, but the FMU's variable is not one",
        ),
        (
            "unknown variable",
            r#"endConnector="road_ext1""#,
            r#"endConnector="road_extra1""#,
            "car.road_extra1: the FMU suspension has no variable 'road_extra1'",
        ),
        (
            "type mismatch",
            r#"startElement="controller" startConnector="f1""#,
            r#"startElement="controller" startConnector="saturated""#,
            "connection controller.saturated -> car.f1: controller.saturated is Boolean and car.f1 is Real",
        ),
        (
            "output to output",
            r#"endElement="car" endConnector="road_ext1""#,
            r#"endElement="car" endConnector="acc_seat""#,
            "connection road.road1 -> car.acc_seat: car.acc_seat is not an input",
        ),
        (
            "input to input",
            r#"startElement="road" startConnector="road1""#,
            r#"startElement="car" startConnector="f2""#,
            "connection car.f2 -> car.road_ext1: car.f2 is not an output",
        ),
        (
            "an input driven twice",
            r#"startConnector="road2" endElement="car" endConnector="road_ext2""#,
            r#"startConnector="road2" endElement="car" endConnector="road_ext1""#,
            "car.road_ext1 is driven by both road.road1 and road.road2",
        ),
        (
            "unknown component",
            r#"startElement="road" startConnector="road1""#,
            r#"startElement="tyre" startConnector="road1""#,
            "the system has no component 'tyre' (it has road, car, controller)",
        ),
    ];
    for (what, from, to, words) in cases {
        let dir = tempdir(&format!("system-{}", what.replace(' ', "-")));
        let ssp = system_archive(&dir, |ssd| {
            assert!(ssd.contains(from), "{what}: {from}");
            ssd.replacen(from, to, 1)
        });
        let out = dir.join("traces.csv");
        let result = diagnostics(&["system", "--ssp", &ssp, "--out", out.to_str().unwrap()]);
        fails_with(&result, words);
        assert_eq!(files(&dir), ["system.ssp"], "{what}");
    }
}

/// The SSP archive `name` that `cargo xtask bundle` wrote beside the FMUs.
fn system(name: &str) -> String {
    let path = interop::fmu_path()
        .parent()
        .unwrap()
        .join(format!("../systems/{name}.ssp"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask bundle`",
        path.display()
    );
    path.to_str().unwrap().to_string()
}

#[test]
fn toolchain_measures_the_ride_and_judges_the_faults_in_both_systems() {
    let out = tempdir("toolchain");
    let (passive, closed_loop) = (system("passive"), system("closed-loop"));
    succeeds(&[
        "toolchain",
        "--passive",
        &passive,
        "--closed-loop",
        &closed_loop,
        "--model",
        &model(),
        "--stop-time",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(files(&out), ["recording.rrd", "report.json", "report.md"]);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let ride = report["ride"].as_array().unwrap();
    assert_eq!(ride.len(), 4, "two systems at 10 and 20 m/s");
    for pair in ride.chunks(2) {
        let (passive, closed) = (&pair[0], &pair[1]);
        assert_eq!(passive["system"], "passive");
        assert_eq!(closed["system"], "closed loop");
        for key in ["a_w", "tyre_load_rms", "travel_rms"] {
            let v = passive[key].as_f64().unwrap();
            assert!(v.is_finite() && v > 0.0, "{key} = {v}");
        }
        // The skyhook damps the body: less suspension travel.
        assert!(
            closed["travel_rms"].as_f64() < passive["travel_rms"].as_f64(),
            "{pair:?}"
        );
    }
    let verdicts = report["verdicts"].as_array().unwrap();
    assert_eq!(
        verdicts.len(),
        8 + 3 * 2,
        "Table 4 and two faults at each other corner"
    );
    // The road FMU's road, exchanged every millisecond, is the car's own to
    // the model: the passive system is judged as the car alone.
    for v in verdicts {
        for key in ["prediction", "outlier"] {
            assert_eq!(
                v["passive"][key], v["car_alone"][key],
                "{}: {key}",
                v["set"]
            );
        }
    }
    assert_eq!(
        report["recording"]["trace_samples"].as_u64(),
        Some(2 * 2 * 2001),
        "the seat of both systems at both speeds"
    );
}

#[test]
fn diagnose_runs_a_system_and_reads_the_car_in_it() {
    let out = diagnostics(&[
        "diagnose",
        "--model",
        &model(),
        "--ssp",
        &system("passive"),
        "--exchanges",
        "10",
        "--set",
        "road_class=0",
        "--set",
        "road_amplitude=0.005",
        "--set",
        "fault_reduction=1.0",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let verdict: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(verdict["class"], "Fail high", "{verdict}");
    let refused = diagnostics(&[
        "diagnose",
        "--model",
        &model(),
        "--ssp",
        &system("passive"),
        "--set",
        "tyre=1",
    ]);
    fails_with(
        &refused,
        "no component of the system has a variable 'tyre' (components: road, car)",
    );
}

/// The model the repository keeps (a paper model: `acc_corner1`, spring
/// faults at corner 1).
fn committed_model() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/paper-model.json")
        .to_str()
        .unwrap()
        .to_string()
}

#[test]
fn a_fault_the_paper_model_cannot_see_is_not_trusted() {
    let (model, fmu) = (committed_model(), fmu());
    let at = |set: &[&str]| {
        let mut args = vec!["diagnose", "--model", &model, "--fmu", &fmu, "--json"];
        for s in set {
            args.extend(["--set", s]);
        }
        verdict(&args)
    };
    let seen = at(&["fault_reduction=0.7"]);
    assert_eq!(seen["observes"]["channel"], "acc_corner1", "{seen}");
    assert_eq!(seen["observes"]["fault_corner"], 1, "{seen}");
    assert_eq!(seen["observes"]["fault_component"], 1, "{seen}");
    assert!(seen["not_observed"].is_null(), "{seen}");
    assert_eq!(seen["trusted"], true, "{seen}");

    let elsewhere = at(&["fault_reduction=0.7", "fault_corner=2"]);
    let why = elsewhere["not_observed"].as_str().unwrap_or_default();
    assert!(
        why.contains("spring fault at corner 2 (70 %)"),
        "{elsewhere}"
    );
    assert_eq!(elsewhere["trusted"], false, "{elsewhere}");

    let damper = at(&["fault_reduction=0.7", "fault_component=2"]);
    assert!(
        damper["not_observed"]
            .as_str()
            .is_some_and(|w| w.contains("damper fault at corner 1")),
        "{damper}"
    );

    let text = succeeds(&[
        "diagnose",
        "--model",
        &model,
        "--fmu",
        &fmu,
        "--set",
        "fault_reduction=0.7",
        "--set",
        "fault_corner=2",
    ]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("observes: acc_corner1, trained on spring faults at corner 1"),
        "{text}"
    );
    assert!(text.contains("NOT OBSERVED"), "{text}");
    assert!(!text.contains("can be trusted"), "{text}");
}
