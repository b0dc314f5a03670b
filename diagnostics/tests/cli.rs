//! The command line as a user meets it: outputs, and one clear error line
//! with a non-zero exit for bad input.

use std::path::Path;
use std::process::{Command, Output};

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

#[test]
fn paper_then_diagnose_and_the_errors_around_them() {
    let fmu = interop::fmu_path();
    let fmu = fmu.to_str().unwrap();
    let dir = tempdir();
    let out = dir.join("paper");
    let run = succeeds(&["paper", "--fmu", fmu, "--out", out.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&run.stdout).contains("report.md"));
    for file in [
        "report.md",
        "report.json",
        "dataset.csv",
        "model.json",
        "recording.rrd",
    ] {
        assert!(out.join(file).exists(), "{file}");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    for key in ["table3", "validation", "table4", "table5"] {
        assert!(report.get(key).is_some(), "{key}");
    }
    assert!(
        report["validation"]["confusion_matrix"]
            .as_array()
            .unwrap()
            .len()
            == 4
    );
    assert!(report["table3"][0]["membership"].as_f64().unwrap() > 0.0);
    let model = out.join("model.json");
    let model = model.to_str().unwrap();

    // A fresh run on a rough road through the FMU: an unknown pattern, and
    // a recording of the diagnosis.
    let rrd = dir.join("diagnosis.rrd");
    let rough = succeeds(&[
        "diagnose",
        "--model",
        model,
        "--fmu",
        fmu,
        "--set",
        "road_amplitude=0.015",
        "--set",
        "fault_reduction=0.3",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&rough.stdout).contains("UNKNOWN PATTERN"));
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
    assert!(!dir.join("diagnosis.rrd.partial").exists());

    // A CSV of a usual run, with the sensor noise the model was trained
    // with (a noise-free signal is not what an accelerometer gives): a
    // trusted verdict.
    let csv = dir.join("run.csv");
    succeeds(&[
        "simulate",
        "--fmu",
        fmu,
        "--set",
        "fault_reduction=1.0",
        "--channel",
        "acc_corner1",
        "--channel",
        "z",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let verdict = succeeds(&[
        "diagnose",
        "--model",
        model,
        "--csv",
        csv.to_str().unwrap(),
        "--noise-seed",
        "77",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&verdict.stdout).unwrap();
    assert_eq!(v["class"], "Fail high");
    assert_eq!(v["unknown_pattern"], false);

    // Bad input: one line, non-zero exit.
    let text = std::fs::read_to_string(model).unwrap();
    let old = dir.join("old.json");
    std::fs::write(
        &old,
        text.replacen("\"schema_version\": 1", "\"schema_version\": 99", 1),
    )
    .unwrap();
    fails_with(
        &diagnostics(&[
            "diagnose",
            "--model",
            old.to_str().unwrap(),
            "--csv",
            csv.to_str().unwrap(),
        ]),
        "schema version 99",
    );
    let cut = dir.join("cut.json");
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    fails_with(
        &diagnostics(&[
            "diagnose",
            "--model",
            cut.to_str().unwrap(),
            "--csv",
            csv.to_str().unwrap(),
        ]),
        "truncated",
    );
    let other = dir.join("other.csv");
    std::fs::write(&other, "time,z\n0,0\n0.01,0\n").unwrap();
    fails_with(
        &diagnostics(&[
            "diagnose",
            "--model",
            model,
            "--csv",
            other.to_str().unwrap(),
        ]),
        "no channel 'acc_corner1'",
    );
    fails_with(
        &diagnostics(&[
            "simulate",
            "--fmu",
            fmu,
            "--set",
            "no_such=1",
            "--out",
            dir.join("x.csv").to_str().unwrap(),
        ]),
        "no variable 'no_such'",
    );
    assert!(!dir.join("x.csv").exists(), "a failed run leaves no output");
    fails_with(
        &diagnostics(&[
            "simulate",
            "--fmu",
            fmu,
            "--set",
            "solver_step=1",
            "--step",
            "1",
            "--out",
            dir.join("y.csv").to_str().unwrap(),
        ]),
        "non-finite",
    );
    assert!(!dir.join("y.csv").exists());
}

#[test]
fn health_of_a_csv_and_of_an_fmu_run_and_its_errors() {
    let fmu = interop::fmu_path();
    let fmu = fmu.to_str().unwrap();
    let dir = tempdir_named("health");
    let csv = dir.join("rough.csv");
    succeeds(&[
        "simulate",
        "--fmu",
        fmu,
        "--set",
        "road_class=3",
        "--channel",
        "acc_seat",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let json = |args: &[&str]| -> serde_json::Value {
        serde_json::from_slice(&succeeds(args).stdout).unwrap()
    };
    let from_csv = json(&["health", "--csv", csv.to_str().unwrap(), "--json"]);
    let from_fmu = json(&["health", "--fmu", fmu, "--set", "road_class=3", "--json"]);
    assert_eq!(from_csv, from_fmu, "the CSV holds the run");
    assert!(from_csv["a_w"].as_f64().unwrap() > 0.3);
    assert_eq!(from_csv["valid_up_to_hz"].as_f64(), Some(50.0));
    let rrd = dir.join("health.rrd");
    let text = succeeds(&[
        "health",
        "--csv",
        csv.to_str().unwrap(),
        "--daily-hours",
        "8",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert!(rrd.exists());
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

    fails_with(
        &diagnostics(&[
            "health",
            "--fmu",
            fmu,
            "--set",
            "road_class=3",
            "--set",
            "road_gd0=1e-4",
        ]),
        "not both",
    );
    fails_with(
        &diagnostics(&["health", "--fmu", fmu, "--set", "road_class=9"]),
        "road_class",
    );
    fails_with(
        &diagnostics(&[
            "health",
            "--fmu",
            fmu,
            "--channel",
            "acc_corner1",
            "--from",
            "50",
        ]),
        "ends before t = 50 s",
    );
    let other = dir.join("other.csv");
    std::fs::write(&other, "time,z\n0,0\n0.01,0\n").unwrap();
    fails_with(
        &diagnostics(&["health", "--csv", other.to_str().unwrap()]),
        "no channel 'acc_seat'",
    );
    let uneven = dir.join("uneven.csv");
    std::fs::write(&uneven, "time,acc_seat\n0,0\n0.01,0\n0.03,0\n").unwrap();
    fails_with(
        &diagnostics(&["health", "--csv", uneven.to_str().unwrap(), "--from", "0"]),
        "constant interval",
    );
    let bad = diagnostics(&[
        "health",
        "--csv",
        csv.to_str().unwrap(),
        "--weighting",
        "wz",
    ]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not a weighting"));
}

fn tempdir() -> std::path::PathBuf {
    tempdir_named("cli")
}

/// A fresh folder under the target directory, removed at the next run.
fn tempdir_named(name: &str) -> std::path::PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
