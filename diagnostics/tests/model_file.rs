//! A model file is self-sufficient: one committed here is read by this
//! program, whatever became of the scenario that made it.

#![forbid(unsafe_code)]

use std::path::{Path, PathBuf};

use diagnostics::kernel::sim::source::RunFault;
use diagnostics::paper::model::PaperModel;

fn committed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/paper-model.json")
}

fn written(name: &str, value: &serde_json::Value) -> PathBuf {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, serde_json::to_string(value).unwrap()).unwrap();
    path
}

fn json() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(committed()).unwrap()).unwrap()
}

#[test]
fn a_committed_model_file_loads_and_holds_what_diagnosis_needs() {
    let model = PaperModel::load(&committed()).unwrap();
    let m = &model.measurement;
    assert_eq!(m.channel, "acc_corner1");
    assert_eq!(
        (m.sample_rate, m.fault_time, m.stop_time()),
        (100.0, 20.0, 40.0)
    );
    assert_eq!(m.noise_rms, 0.01);
    assert_eq!(model.clusters.len(), 4);
}

/// A signal with something of every band the features read: two sines
/// and a deterministic ripple.
fn signal() -> Vec<f64> {
    (0..2000)
        .map(|i| {
            let t = i as f64 / 100.0;
            0.3 * (2.0 * std::f64::consts::PI * 1.7 * t).sin()
                + 0.1 * (2.0 * std::f64::consts::PI * 12.3 * t).sin()
                + 0.02 * ((i * 7919 % 101) as f64 / 101.0 - 0.5)
        })
        .collect()
}

#[test]
fn renaming_a_scenario_field_does_not_change_a_diagnosis() {
    let mut value = json();
    let scenario = value["provenance"]["scenario"].as_object_mut().unwrap();
    let channel = scenario.remove("channel").unwrap();
    scenario.insert("sensor".into(), channel);
    scenario.insert("stop_time".into(), 99.0.into());
    scenario.insert("a_field_of_the_future".into(), 1.into());
    let renamed = PaperModel::load(&written("renamed.json", &value)).unwrap();
    let original = PaperModel::load(&committed()).unwrap();
    let (a, b) = (
        renamed.diagnose(&signal()).unwrap(),
        original.diagnose(&signal()).unwrap(),
    );
    assert_eq!(
        a, b,
        "diagnosis reads the scenario only for the fault it learned"
    );
    assert_eq!(a.observes.channel, "acc_corner1");
}

#[test]
fn a_model_whose_scenario_lost_its_fault_corner_cannot_rule_out_a_corner() {
    let mut value = json();
    let scenario = value["provenance"]["scenario"].as_object_mut().unwrap();
    scenario.remove("fault_corner").unwrap();
    let model = PaperModel::load(&written("no-corner.json", &value)).unwrap();
    let verdict = model.diagnose(&signal()).unwrap();
    assert_eq!(verdict.observes.fault_corner, None);
    let fault = RunFault {
        corner: 1,
        component: 1,
        reduction: 0.5,
    };
    let verdict = verdict.knowing(&fault);
    assert!(!verdict.trusted);
    assert!(
        verdict.text().contains("a corner its file does not record"),
        "{}",
        verdict.text()
    );
}

/// A model whose file was edited at `pointer` to `to` is refused with
/// `words` in the one error.
fn refused(name: &str, pointer: &str, to: serde_json::Value, words: &str) {
    let mut value = json();
    *value
        .pointer_mut(pointer)
        .unwrap_or_else(|| panic!("{pointer}")) = to;
    let err = PaperModel::load(&written(name, &value)).unwrap_err();
    let text = format!("{err:#}");
    assert!(text.contains(words), "{pointer}: {text}");
}

#[test]
fn a_model_file_that_does_not_hold_together_is_refused() {
    let scale: Vec<f64> = vec![1.0; 14];
    refused(
        "short-scaler.json",
        "/classifier/scaler/scale",
        scale.into(),
        "has 14 entries",
    );
    refused(
        "zero-scale.json",
        "/classifier/scaler/scale/0",
        0.0.into(),
        "scale 0 must be finite and > 0",
    );
    refused(
        "no-clusters.json",
        "/clusters",
        serde_json::json!([]),
        "no clusters",
    );
    refused(
        "short-centroid.json",
        "/clusters/1/centroid",
        serde_json::json!([0.0, 1.0]),
        "cluster 2: centroid has 2",
    );
    refused(
        "negative-boundary.json",
        "/clusters/0/boundary",
        (-1.0).into(),
        "boundary -1",
    );
    refused(
        "short-weights.json",
        "/classifier/network/weights",
        serde_json::json!([0.5]),
        "weights has 1 entries",
    );
    refused(
        "layers.json",
        "/classifier/network/sizes",
        serde_json::json!([15, 20, 3]),
        "must run from 15 inputs to 4 classes",
    );
    refused(
        "no-labels.json",
        "/labels/classes",
        serde_json::json!([]),
        "no classes",
    );
    refused(
        "short-names.json",
        "/feature_names",
        serde_json::json!(["mean"]),
        "feature_names has 1 entries",
    );
    refused(
        "rate.json",
        "/measurement/sample_rate",
        0.0.into(),
        "sample_rate = 0 Hz",
    );
    refused(
        "pca.json",
        "/pca/components/0",
        serde_json::json!([1.0]),
        "pca.components",
    );
    refused(
        "unknown.json",
        "/kmeans_inertia",
        serde_json::json!({"a": 1}),
        "not a valid model file",
    );
    let mut value = json();
    value
        .as_object_mut()
        .unwrap()
        .insert("surprise".into(), 1.into());
    let err = PaperModel::load(&written("extra-key.json", &value)).unwrap_err();
    assert!(
        format!("{err:#}").contains("unknown field `surprise`"),
        "{err:#}"
    );
}
