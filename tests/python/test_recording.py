"""The recording read back by the official rerun tools of the same version:
every entity the issue names is there, and nothing written is lost."""

import json
import os
import pathlib
import subprocess
import sys

import pyarrow.compute as pc
import pytest
import rerun.experimental as rrx

from conftest import ROOT


@pytest.fixture(scope="module")
def paper():
    directory = pathlib.Path(os.environ.get("PAPER_DIR", ROOT / "target/paper-test"))
    report = directory / "report.json"
    if not report.exists():
        pytest.fail(f"{directory} holds no complete paper run: run `cargo xtask test`")
    summary = json.load(open(report))["recording"]
    path = directory / "recording.rrd"
    return path, summary, rrx.RrdReader(path).stream().collect()


def rerun_cli():
    return str(pathlib.Path(sys.executable).parent / "rerun")


def test_rerun_verifies_the_file(paper):
    path, _, _ = paper
    out = subprocess.run([rerun_cli(), "rrd", "verify", str(path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    stats = subprocess.run([rerun_cli(), "rrd", "stats", str(path)], capture_output=True, text=True)
    assert stats.returncode == 0, stats.stderr


def test_every_named_entity_is_there(paper):
    _, summary, store = paper
    paths = set(store.schema().entity_paths())
    assert {"/" + e for e in summary["entities"]} <= paths
    for entity in [
        "/runs/training/usual/r010/acc_corner1",
        "/runs/training/usual/r100/road1",
        "/runs/training/usual/r030/measured",
        "/runs/training/usual/r030/events",
        "/runs/test/high_sine/r030/measured",
        "/runs/test/step_up/r100/road1",
        "/pca",
        "/pca/2d/training",
        "/pca/2d/centroids",
        "/pca/2d/boundaries",
        "/pca/3d/training",
        "/pca/3d/boundaries",
        "/pca/2d/test_sets/set1",
        "/pca/2d/outliers/set3",
        "/training/loss",
        "/training/gradient_norm",
        "/training/confusion_matrix",
        "/training/confusion_matrix_table",
        "/tables/table3",
        "/tables/table4",
        "/tables/table5",
        "/tables/exposure",
        "/health/a8/sine",
        "/health/a8/class_c",
        "/health/a8/caution_zone_lower",
        "/health/a_w/class_a",
        "/health/vdv/class_c",
        "/health/caution_hours/sine",
    ]:
        assert entity in paths, entity


def count_scalars(store, index, contents):
    table = store.reader(index=index, contents=contents).to_arrow_table()
    total = 0
    for name in table.column_names:
        if name.endswith(":Scalars:scalars"):
            total += pc.sum(pc.list_value_length(table.column(name))).as_py() or 0
    return total


def test_nothing_written_is_lost(paper):
    _, summary, store = paper
    assert summary["trace_samples"] > 54 * 4001
    assert count_scalars(store, "sim_time", "/runs/**") == summary["trace_samples"]
    assert count_scalars(store, "iteration", "/training/**") == summary["training_samples"]
    # 4 figures x 3 roads x 11 reductions, and the caution zone's two edges.
    assert summary["exposure_samples"] == 4 * 3 * 11 + 2 * 2
    assert count_scalars(store, "reduction_pct", "/health/**") == summary["exposure_samples"]
    table = store.reader(index=None, contents="/pca/**").to_arrow_table()
    points = 0
    for name in table.column_names:
        if name.endswith(":positions"):
            points += pc.sum(pc.list_value_length(table.column(name))).as_py() or 0
    assert points == summary["pca_points"]


def test_a_blueprint_comes_with_the_recording(paper):
    path, _, _ = paper
    (blueprint,) = rrx.RrdReader(path).blueprints()
    assert blueprint.application_id == "suspension_diagnostics"
    # The blueprint's views, as the rerun CLI prints them.
    out = subprocess.run([rerun_cli(), "rrd", "print", str(path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    views = [line for line in out.stdout.splitlines() if "ViewBlueprint:display_name" in line]
    assert len(views) == 17, len(views)  # 7 time series, 4 spatial, 6 documents


def test_a_health_recording_holds_the_signal_its_weighting_and_figures(fmu, tmp_path):
    binary = os.environ.get("DIAGNOSTICS", str(ROOT / "target/debug/diagnostics"))
    path = tmp_path / "health.rrd"
    out = subprocess.run(
        [binary, "health", "--fmu", fmu, "--set", "road_class=2", "--rrd", str(path)],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    verify = subprocess.run([rerun_cli(), "rrd", "verify", str(path)], capture_output=True, text=True)
    assert verify.returncode == 0, verify.stdout + verify.stderr
    store = rrx.RrdReader(path).stream().collect()
    paths = set(store.schema().entity_paths())
    assert {"/health/acc_seat", "/health/acc_seat_Wk", "/health/running_rms_Wk", "/health/figures"} <= paths
    # 40 s at 100 Hz twice, and the 1 s running r.m.s. from 21 s on.
    assert count_scalars(store, "sim_time", "/health/acc_seat") == 4001
    assert count_scalars(store, "sim_time", "/health/acc_seat_Wk") == 4001
    assert count_scalars(store, "sim_time", "/health/running_rms_Wk") == 1901 - 100 + 1
