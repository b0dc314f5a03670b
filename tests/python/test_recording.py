"""The recording read back by the official rerun tools of the same version:
every entity the viewer's layout needs is there, and nothing written is lost."""

import json
import os
import pathlib
import subprocess
import sys

import pyarrow.compute as pc
import pytest
import rerun.experimental as rrx

from conftest import ROOT, blueprint_of, count_scalars, view_contents


@pytest.fixture(scope="module")
def paper(paper_dir):
    summary = json.load(open(paper_dir / "report.json"))["recording"]
    path = paper_dir / "recording.rrd"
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
        "/runs/training/usual/r030/around_fault/acc_corner1",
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
        "/training/charts/loss",
        "/training/charts/gradient_norm",
        "/health/charts/a8/class_c",
        "/tables/table3",
        "/tables/table4",
        "/tables/table5",
        "/tables/feedback",
        "/tables/exposure",
        "/health/a8/sine",
        "/health/a8/class_c",
        "/health/a8/caution_zone_lower",
        "/health/a_w/class_a",
        "/health/vdv/class_c",
        "/health/caution_hours/sine",
    ]:
        assert entity in paths, entity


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


def test_the_blueprint_has_a_tab_per_topic_and_every_view_shows_data(paper):
    path, _, store = paper
    views, containers, timeline = blueprint_of(path, "suspension_diagnostics")
    assert {"Traces", "Clusters and outliers", "Training", "Health", "Tables"} <= set(containers)
    assert timeline == "sim_time"
    kinds = sorted(kind for kind, _, _ in views)
    # 9 time series, 3 spatial 2-D, 1 3-D, 5 bar charts, 7 documents.
    assert len(views) == 25, views
    assert kinds.count("TimeSeries") == 9 and kinds.count("BarChart") == 5, kinds
    paths = set(store.schema().entity_paths())
    for kind, name, origin in views:
        under = [p for p in paths if p == origin or p.startswith(origin + "/")]
        assert under, f"view '{name}' has no data at {origin}"
        if kind == "TimeSeries":
            # On the timeline the viewer opens with, so not empty at first.
            assert count_scalars(store, "sim_time", origin + "/**") > 0, name


def test_each_trace_plot_holds_one_quantity_in_few_enough_series_to_read(paper):
    path, _, store = paper
    traces = {name: q for name, q in view_contents(path).items() if name.endswith(("m/s2", ", m"))}
    assert len(traces) == 9, traces
    paths = set(store.schema().entity_paths())
    for name, queries in traces.items():
        leaves = {q.removeprefix("+ ").rsplit("/", 1)[1] for q in queries}
        if name.endswith(", m"):
            assert leaves == {"road1", "road2", "road3", "road4"}, name
        else:
            # Accelerations only: the channel the model reads, as the FMU
            # gives it or measured.
            assert leaves in ({"acc_corner1"}, {"measured"}), (name, leaves)
        # A legend of a few lines leaves the traces in view.
        assert 1 <= len(queries) <= 4, (name, queries)
        for q in queries:
            assert "/" + q.removeprefix("+ ") in paths, (name, q)


def test_the_training_traces_open_on_the_fault_where_the_runs_part(paper):
    """The first plot spans only the seconds around the fault, so that the
    road's cycles are seen one by one: the four runs one trace before the
    fault (the same car on the same road), parted by the spring's loss after."""
    path, _, store = paper
    ((name, queries),) = [(n, q) for n, q in view_contents(path).items() if n.startswith("training sweep")]
    assert "around the fault at 20 s" in name, name
    traces = []
    for q in queries:
        entity = "/" + q.removeprefix("+ ")
        table = store.reader(index="sim_time", contents={entity: ["Scalars:scalars"]}).to_arrow_table()
        column = next(c for c in table.column_names if c.endswith(":Scalars:scalars"))
        rows = [(t, v) for t, v in zip(table.column("sim_time").to_pylist(), table.column(column).to_pylist()) if v]
        traces.append({t.total_seconds(): v[0] for t, v in rows})
    assert len(traces) == 4
    for trace in traces:
        assert min(trace) == pytest.approx(18.0) and max(trace) == pytest.approx(24.0), (min(trace), max(trace))
        assert len(trace) == 601
    mildest, severest = traces[0], traces[-1]
    before = [t for t in mildest if t < 19.99]
    after = [t for t in mildest if t > 20.5]
    assert all(mildest[t] == severest[t] for t in before)
    parted = sum(abs(mildest[t] - severest[t]) for t in after) / len(after)
    swing = sum(abs(mildest[t]) for t in after) / len(after)
    assert parted > 0.1 * swing, (parted, swing)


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


def test_a_toolchain_recording_holds_both_systems_seats_and_the_tables(toolchain):
    out_dir = toolchain
    path = out_dir / "recording.rrd"
    verify = subprocess.run([rerun_cli(), "rrd", "verify", str(path)], capture_output=True, text=True)
    assert verify.returncode == 0, verify.stdout + verify.stderr
    store = rrx.RrdReader(path).stream().collect()
    paths = set(store.schema().entity_paths())
    seats = {"/toolchain/seat/10ms/passive", "/toolchain/seat/10ms/closed_loop"}
    assert seats | {"/toolchain/ride", "/toolchain/verdicts"} <= paths
    for seat in seats:
        assert count_scalars(store, "sim_time", seat) == 1001
    summary = json.load(open(out_dir / "report.json"))["recording"]
    assert count_scalars(store, "sim_time", "/toolchain/**") == summary["trace_samples"] == 2002
    styles = store.reader(index=None, contents="/toolchain/seat/**").to_arrow_table()
    style = lambda seat, part: styles.column(f"{seat}:SeriesLines:{part}").to_pylist()[0]
    names = {seat: style(seat, "names") for seat in seats}
    assert names == {"/toolchain/seat/10ms/passive": ["passive"], "/toolchain/seat/10ms/closed_loop": ["closed loop"]}
    assert len({tuple(style(seat, "colors")) for seat in seats}) == 2, "the systems' colours differ"
    views, containers, timeline = blueprint_of(path, "suspension_toolchain")
    assert {"Seat", "Tables"} <= set(containers) and timeline == "sim_time"
    assert sorted(kind for kind, _, _ in views) == ["TextDocument"] * 2 + ["TimeSeries"], views
    for kind, name, origin in views:
        assert any(p == origin or p.startswith(origin + "/") for p in paths), f"'{name}' shows nothing"
