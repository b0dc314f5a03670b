"""The field diagnosis end to end: `diagnostics field` at a reduced size, its
report, feature table and recording; a recording made by fmpy diagnosed by
the CLI; and every kind of bad input refused in one line with nothing left
behind. scikit-learn is trained on the same feature table for comparison."""

import csv
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pyarrow.compute as pc
import pytest
import rerun.experimental as rrx
from fmpy import read_model_description, simulate_fmu
from fmpy.util import write_csv
from sklearn.neural_network import MLPClassifier
from sklearn.preprocessing import StandardScaler

from conftest import BINARY, ROOT, blueprint_of, count_scalars
from conftest import FIELD_PLAN as PLAN
CHANNELS = [f"acc_corner{i}" for i in range(1, 5)] + [f"acc_wheel{i}" for i in range(1, 5)]


def diagnostics(*args):
    return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)


def test_the_field_run_writes_everything_and_its_figures_are_sane(field):
    names = {p.name for p in field.iterdir()}
    assert {"model.json", "features.csv", "drives.csv", "report.md", "recording.rrd", "report.json"} <= names
    report = json.load(open(field / "report.json"))
    assert report["classes"][0] == "healthy" and report["classes"][-1] == "all dampers"
    assert len(report["classes"]) == 14
    # 25 healthy + (4 corners x 3 components + all dampers) x 5 severities,
    # on 2 roads at 2 speeds.
    assert report["training_runs"] == 2 * 2 * 90
    sets = {s["name"]: s for s in report["sets"]}
    assert set(sets) == {"road seeds", "speed changing", "class between", "speeds beyond", "paper roads", "designs held out"}
    for group in report["sets"] + report["by_road"] + report["by_speed"] + [report["target"]]:
        m, confusion = group, np.array(group["confusion"])
        assert confusion.sum() == m["runs"] > 0
        # Right is the class named: the confusion's diagonal.
        assert abs(m["right"] - np.trace(confusion) / m["runs"]) < 1e-12, m.get("name")
        assert m["healthy_runs"] == confusion[0].sum()
        if m["healthy_runs"]:
            # A false alarm is a healthy car called faulty and trusted.
            called_faulty = confusion[0, 1:].sum() / m["healthy_runs"]
            assert m["false_alarms"] <= called_faulty + 1e-12, m.get("name")
        # Every run is right, or wrong and trusted, or wrong and unknown.
        assert m["right"] + m["wrong_trusted"] <= 1 + 1e-12, m.get("name")
        assert m["right"] + m["wrong_trusted"] + m["unknown"] >= 1 - 1e-12, m.get("name")
    target = report["target"]
    # The target region here: the held-out seeds at 8 and 20 m/s, class B,
    # and a drive speeding up from 8 to 20 m/s.
    in_target = ["road seeds", "speed changing", "class between"]
    assert target["runs"] == sum(sets[s]["runs"] for s in in_target)
    assert target["healthy_runs"] == 25 * 6
    assert [g["name"] for g in report["by_speed"]] == ["8 m/s", "10 m/s", "14 m/s", "20 m/s", "30 m/s", "8-20 m/s"]
    # A drive whose speed changes is judged over its whole length.
    assert sets["speed changing"]["unknown"] < 0.1 and sets["speed changing"]["located_30"] > 0.8
    # Even this small a model locates most faults on held-out roads.
    assert target["located_30"] > 0.8, target["located_30"]
    assert target["severity_mae_30"] < 20
    # Every speed beyond the trained ones is flagged unknown.
    assert sets["speeds beyond"]["unknown"] == 1.0
    # The baseline study: 50 calibration cars of 8 healthy drives (half fit
    # the spread, half set the threshold), 10 judged cars each with 2
    # healthy later drives and a fault at 10 and 20 %.
    baseline = report["baseline"]
    assert (baseline["calibration_cars"], baseline["cars"], baseline["drives"]) == (50, 10, 5)
    assert baseline["healthy_drives"] == 20 and 0.5 < baseline["judged"] <= 1
    # Every car's first 5 healthy drives pass the sensor check, noise and
    # all, and lie within the trained speeds.
    assert baseline["learned"] == 1.0
    learned = next(t for t in report["targets"] if t["name"].startswith("cars whose baseline is learned"))
    assert learned["measured"] == "100.0 % of 10" and learned["met"]
    assert 0 < baseline["calibration_drives"] <= 25 * 8
    assert baseline["calibration_false_alarms"] <= 0.01 and baseline["threshold"] > 0
    assert [d["reduction"] for d in baseline["by_reduction"]] == [10, 20]
    for d in baseline["by_reduction"] + baseline["worn_dampers"]:
        assert d["drives"] == 10 and max(d["fleet"], d["baseline"]) <= d["detected"] <= 1
        assert d["located"] <= d["detected"]
    # Each judged car's four dampers worn alike by 20 %: the fleet model,
    # trained on them from 80 % on, calls them healthy; the car's own
    # baseline sees some.
    worn = {d["reduction"]: d for d in baseline["worn_dampers"]}
    assert worn[20]["baseline"] >= 0.3 and worn[20]["fleet"] <= 0.2, worn
    assert [c for c, _ in worn[20]["by_component"]] == ["damper"]
    # Feedback: every run at 30 m/s is unknown, all are fed back, and the
    # model that learned judges other runs there.
    feedback = report["feedback"]
    assert feedback["runs"] == feedback["fed_back"] == 90
    assert feedback["before"]["unknown"] == 1.0 and feedback["after"]["unknown"] < 0.1, feedback["after"]
    assert feedback["after"]["located_30"] > 0.8 and feedback["target_after"]["runs"] == target["runs"]
    drives = list(csv.DictReader(open(field / "drives.csv")))
    # And 10 cars of the held-out designs, judged as the others.
    assert len(drives) == 50 * 8 + 10 * 11 + 10 * 11
    assert {d["role"] for d in drives} == {"baseline", "test"}
    fleet = json.load(open(field / "model.json"))["baseline"]
    assert len(fleet["spread"]) == len(fleet["spread_per_level"]) == 64 * 64
    assert {t["name"] for t in report["targets"]} >= {
        "false alarms on healthy cars",
        "healthy cars flagged unknown",
        "expected calibration error of the confidence",
    }
    # The confidence is a frequency: its bins hold every target run, and
    # each bin's confidence lies near its share right.
    reliability = report["reliability"]
    assert sum(b["runs"] for b in reliability["bins"]) == target["runs"]
    assert 0 <= reliability["ece"] < 0.15, reliability["ece"]
    assert reliability["ece"] == pytest.approx(
        sum(b["runs"] * abs(b["right"] - b["mean_confidence"]) for b in reliability["bins"]) / target["runs"]
    )
    # The sensor check: each kind injected into as many recordings, most
    # named on their channel, and at most one read as a confident
    # suspension fault the car does not have: a halved rear wheel sensor
    # beside a partner whose tyre is gone (100 %), which the check cannot
    # tell from that partner's fault. A gain is judged past the check too.
    sensors = report["sensors"]
    assert {i["injection"] for i in sensors["injections"]} == {
        "missing", "zero", "noise", "stuck", "clipped", "doubled", "halved"}
    assert all(i["runs"] == sensors["sound_runs"] > 0 for i in sensors["injections"])
    assert sum(i["misread"] for i in sensors["injections"]) <= 1
    for i in sensors["injections"]:
        assert ("unchecked" in i) == (i["injection"] in ("doubled", "halved"))
        if "unchecked" in i:
            assert 0 <= i["unchecked"]["misread"] <= i["unchecked"]["wrong"] <= i["runs"]
    assert sum(i["named"] for i in sensors["injections"]) >= 0.9 * 7 * sensors["sound_runs"]
    assert len(sensors["sound_flagged"]) <= 1
    # Every run drove a car of its own, which the feature table records.
    rows = list(csv.DictReader(open(field / "features.csv")))
    payloads = {float(r["payload"]) for r in rows}
    assert len(payloads) == len(rows) and min(payloads) >= 0 and max(payloads) <= 0.3
    assert all(r["tyre1"] == r["tyre4"] for r in rows) and any(r["spring1"] != r["spring2"] for r in rows)
    # Every run's design is in the table; training never drove a held-out one.
    training = [r for r in rows if r["set"] == "training"]
    assert {r["held_out_design"] for r in training} == {"0"}
    assert {r["held_out_design"] for r in rows if r["set"] == "designs held out"} == {"1"}
    assert any(r["seated"] == "1" for r in training) and any(r["filter_order"] != "0" for r in training)
    assert min(float(r["digression"]) for r in training) < 0.5 and max(float(r["bar_front"]) for r in training) > 12000
    # The held-out designs' own group, confidence, targets and baseline study.
    held = report["held_out_designs"]
    assert held["group"]["runs"] == sets["designs held out"]["runs"] == 2 * 90
    assert sum(b["runs"] for b in held["reliability"]["bins"]) == held["group"]["runs"]
    names = [t["name"] for t in held["targets"]]
    assert "false alarms on healthy cars" in names and "faults >= 50 % called healthy, not flagged unknown" in names
    assert any(n.endswith("later drives on a rougher class") for n in names)
    assert held["baseline"]["cars"] == 10 and held["baseline"]["healthy_drives"] == 20
    # All four dampers worn alike is a condition of its own: 6 drives of the
    # target region at 5 reductions, its confusion's last row.
    assert target["all_dampers_runs"] == 6 * 5
    assert target["confusion"][-1][-1] == round(target["all_dampers_named"] * 30)
    assert any(t["name"].startswith("all four dampers worn alike") for t in report["targets"])
    assert report["cost"]["diagnosis_ms"] > 0
    md = (field / "report.md").read_text()
    assert "## Designs held out of training" in md and "held out of training: bars of 16000 N m/rad" in md
    assert "## Confusion matrix" in md and "| corner 4 tyre |" in md
    assert "## Confidence, target region" in md and "payload +0 % to +30 %" in md


def test_the_field_recording_holds_feature_space_curves_and_confusion(field):
    path = field / "recording.rrd"
    rerun_cli = str(pathlib.Path(sys.executable).parent / "rerun")
    verify = subprocess.run([rerun_cli, "rrd", "verify", str(path)], capture_output=True, text=True)
    assert verify.returncode == 0, verify.stdout + verify.stderr
    store = rrx.RrdReader(path).stream().collect()
    paths = set(store.schema().entity_paths())
    summary = json.load(open(field / "report.json"))["recording"]
    assert {"/" + e for e in summary["entities"]} <= paths
    for entity in [
        "/field/feature_space/training",
        "/field/feature_space/held_out",
        "/field/transmissibility/corner1/healthy",
        "/field/transmissibility/corner4/damper_50",
        "/field/confusion_matrix",
        "/field/report",
    ]:
        assert entity in paths, entity
    table = store.reader(index=None, contents="/field/feature_space/**").to_arrow_table()
    points = sum(
        pc.sum(pc.list_value_length(table.column(c))).as_py() or 0
        for c in table.column_names
        if c.endswith(":positions")
    )
    report = json.load(open(field / "report.json"))
    held_out = sum(s["runs"] for s in report["sets"])
    # The training runs drawn are those learnt: worn dampers short of 80 %
    # are simulated and counted, not learnt (3 reductions on 2 roads at 2
    # speeds).
    learnt = len(json.load(open(field / "model.json"))["references"])
    assert learnt == report["training_runs"] - 3 * 2 * 2
    assert points == summary["pca_points"] == learnt + held_out


def test_the_field_recordings_classes_are_named_with_a_colour_each_and_its_axes_too(field):
    store = rrx.RrdReader(field / "recording.rrd").stream().collect()
    report = json.load(open(field / "report.json"))
    table = store.reader(index=None, contents="/field/feature_space").to_arrow_table()
    (context,) = table.column("/field/feature_space:AnnotationContext:context").to_pylist()[0]
    infos = [c["class_description"]["info"] for c in context]
    # The viewer's legend and hover labels: every class by name, each in a
    # colour of its own.
    assert [i["label"] for i in infos] == report["classes"]
    assert len({i["color"] for i in infos}) == len(report["classes"])
    points = store.reader(index=None, contents="/field/feature_space/**").to_arrow_table()
    for part in ["training", "held_out"]:
        ids = [i for row in points.column(f"/field/feature_space/{part}:Points3D:class_ids").to_pylist() if row
               for i in row]
        assert ids and set(ids) <= set(range(len(report["classes"]))), part
        assert len(set(ids)) > 1, part
    labels = [x for row in points.column("/field/feature_space/axes:Arrows3D:labels").to_pylist() if row for x in row]
    assert labels == ["principal axis 1", "principal axis 2", "principal axis 3"]


def test_the_field_recording_opens_on_a_tab_per_topic_and_every_view_shows_data(field):
    path = field / "recording.rrd"
    views, containers, timeline = blueprint_of(path, "suspension_field")
    assert {"Feature space", "Transmissibility", "Confusion", "Report"} <= set(containers)
    # The feature space in 3-D, a curve plot per corner, the confusion
    # image, two documents.
    kinds = sorted(kind for kind, _, _ in views)
    assert kinds == ["2D"] * 5 + ["3D"] + ["TextDocument"] * 2, views
    # Nothing lies on a timeline, so none is opened and the panel is hidden.
    assert timeline is None
    store = rrx.RrdReader(path).stream().collect()
    paths = set(store.schema().entity_paths())
    for kind, name, origin in views:
        assert any(p == origin or p.startswith(origin + "/") for p in paths), f"'{name}' shows nothing"
    summary = json.load(open(field / "report.json"))["recording"]
    # Four examples (healthy, half a spring, damper or tyre gone) of four
    # corners, 128 bins above 0 Hz each, each corner's a chart.
    examples = ["healthy", "spring_50", "damper_50", "tyre_50"]
    points = 0
    for corner in range(1, 5):
        chart = chart_of(store, f"/field/transmissibility/corner{corner}")
        assert sorted(chart["curves"]) == sorted(examples)
        assert all(len(c) == 128 for c in chart["curves"].values())
        points += sum(len(c) for c in chart["curves"].values())
        check_chart(chart)
    assert points == summary["spectrum_samples"] == 4 * 4 * 128


def chart_of(store, base):
    """A frequency chart's curves (name: points), tick labels, legend."""
    table = store.reader(index=None, contents=f"{base}/**").to_arrow_table()
    value = lambda column: next(v for v in table.column(column).to_pylist() if v)
    curves, chart = {}, {}
    for column in table.column_names:
        entity, _, component = column.partition(":")
        name = entity.removeprefix(base + "/")
        if component == "LineStrips2D:strips" and name != "axes":
            (curves[name],) = value(column)
    chart["curves"] = curves
    chart["ticks"] = value(f"{base}/ticks:Points2D:labels")
    chart["tick_at"] = value(f"{base}/ticks:Points2D:positions")
    chart["legend"] = value(f"{base}/legend:Points2D:labels")
    return chart


def check_chart(chart):
    # Log10 of the frequency rightwards, of the magnitude upwards (y down).
    # Each tick stands a whole number of its axis's decades from the 1 Hz
    # and the magnitude-1 tick.
    at = dict(zip(chart["ticks"], chart["tick_at"]))
    assert "1 Hz" in at and "10 Hz" in at and "1" in at and "0.1" in at, chart["ticks"]
    x_decade, x_one = at["10 Hz"][0] - at["1 Hz"][0], at["1 Hz"][0]
    y_decade, y_one = at["0.1"][1] - at["1"][1], at["1"][1]
    assert x_decade > 0 and y_decade > 0, "rightwards and upwards"
    xs = [p[0] for c in chart["curves"].values() for p in c]
    assert min(xs) < x_one < max(xs), "from below 1 Hz to above it"
    for label, (x, y) in at.items():
        if label.endswith(" Hz"):
            assert abs(x - x_one - x_decade * np.log10(float(label.removesuffix(" Hz")))) < 1e-5, label
            assert min(xs) <= x <= max(xs), label
        else:
            assert abs(y - y_one + y_decade * np.log10(float(label))) < 1e-5, label
    for name, curve in chart["curves"].items():
        # The spectra's bins run from 100/256 Hz to Nyquist, 50 Hz.
        assert abs(curve[-1][0] - at["50 Hz"][0]) < 1e-5, name
        assert abs(curve[0][0] - x_one - x_decade * np.log10(100 / 256)) < 1e-5, name
        # The body follows its wheel below the body modes and not above
        # wheel hop: each curve falls, which is upwards on screen.
        assert curve[0][1] < curve[-1][1], name
    assert len(chart["legend"]) == len(chart["curves"])


def simulated_csv(fmu, path, interval=0.01, seconds=30.0, **start):
    values = {"road_class": 2, "road_amplitude": 0.0, "road_seed": 4242, "V": 14.0, "fault_time": 0.0}
    values.update(start)
    result = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=seconds,
        output_interval=interval,
        start_values=values,
        output=CHANNELS,
    )
    write_csv(str(path), result)
    return path


def diagnose_json(model, csv_path, *extra):
    speed = [] if {"--speed", "--speed-column"} & set(map(str, extra)) else ["--speed", 14]
    run = diagnostics("diagnose", "--model", model, "--csv", csv_path, *speed, "--json", *extra)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def test_a_csv_written_by_fmpy_is_diagnosed_with_the_verdicts_keys(field, fmu, tmp_path):
    model = field / "model.json"
    faulty = simulated_csv(fmu, tmp_path / "faulty.csv", fault_corner=2, fault_component=2, fault_reduction=0.8)
    v = diagnose_json(model, faulty)
    assert {"healthy", "corner", "component", "reduction", "unknown", "confidence"} <= set(v)
    assert (v["healthy"], v["corner"], v["component"]) == (False, 2, "damper"), v
    # Its severity from the nearest training runs of the class, few here
    # and of many designs: near, not at, the truth.
    assert 30 <= v["reduction"] <= 100 and 0 < v["confidence"] <= 1
    assert 0 < v["network_probability"] <= 1
    # A punctured tyre is a tyre fault, not a spring's.
    tyre = diagnose_json(model, simulated_csv(fmu, tmp_path / "tyre.csv", fault_corner=3, fault_component=3, fault_reduction=0.7))
    assert (tyre["healthy"], tyre["corner"], tyre["component"]) == (False, 3, "tyre"), tyre
    # A healthy car on a trained road class at a trained speed, new seed.
    healthy = diagnose_json(
        model, simulated_csv(fmu, tmp_path / "healthy.csv", road_class=3, V=20.0), "--speed", 20
    )
    assert healthy["healthy"] and not healthy["unknown"], healthy
    assert (healthy["corner"], healthy["component"], healthy["reduction"]) == (None, None, 0)
    # Between the small model's two trained speeds a healthy car is either
    # called healthy or flagged unknown, never confidently faulty.
    between = diagnose_json(model, simulated_csv(fmu, tmp_path / "between.csv"))
    assert between["healthy"] or between["unknown"], between


def test_a_faster_csv_is_resampled_and_a_slower_one_refused(field, fmu, tmp_path):
    model = field / "model.json"
    # A fault named far from the alarm threshold, so that the two rates'
    # verdicts are compared, not the threshold's edge.
    start = dict(fault_corner=3, fault_component=2, fault_reduction=0.8)
    at_100 = diagnose_json(model, simulated_csv(fmu, tmp_path / "100.csv", **start))
    at_200 = diagnose_json(model, simulated_csv(fmu, tmp_path / "200.csv", interval=0.005, **start))
    assert (at_200["corner"], at_200["component"]) == (at_100["corner"], at_100["component"]) == (3, "damper")
    assert abs(at_200["reduction"] - at_100["reduction"]) <= 20
    slow = simulated_csv(fmu, tmp_path / "50.csv", interval=0.02, **start)
    run = diagnostics("diagnose", "--model", model, "--csv", slow, "--speed", 14)
    assert run.returncode != 0
    assert "below the model's 100 Hz" in run.stderr and run.stderr.count("\n") == 1, run.stderr


def rewrite(source, target, edit):
    rows = list(csv.reader(open(source)))
    rows = edit(rows)
    with open(target, "w", newline="") as f:
        csv.writer(f).writerows(rows)
    return target


def test_bad_input_is_one_line_a_failure_and_leaves_nothing(field, fmu, tmp_path):
    model = field / "model.json"
    good = simulated_csv(fmu, tmp_path / "good.csv")
    drop = lambda rows: [r[:7] + r[8:] for r in rows]  # acc_wheel3

    def bad_time(rows):
        rows[100][0] = "nan"
        return rows

    cases = {
        "no channel 'acc_wheel3'": (rewrite(good, tmp_path / "missing.csv", drop), ["--speed", 14]),
        "is not a finite number": (rewrite(good, tmp_path / "nan.csv", bad_time), ["--speed", 14]),
        "the model needs at least 20 s": (
            rewrite(good, tmp_path / "short.csv", lambda rows: rows[:1001]),
            ["--speed", 14],
        ),
        "give --speed": (good, []),
        "speed = -3 m/s must be a positive number": (good, ["--speed", -3]),
    }
    for expected, (path, extra) in cases.items():
        rrd = tmp_path / "verdict.rrd"
        run = diagnostics("diagnose", "--model", model, "--csv", path, "--rrd", rrd, "--json", *extra)
        assert run.returncode != 0, expected
        assert expected in run.stderr, (expected, run.stderr)
        assert run.stderr.count("\n") == 1 and run.stdout == "", run.stderr
        assert not rrd.exists()


def test_sensor_faults_are_named_and_the_suspension_is_not_judged(field, fmu, tmp_path):
    """Each kind of sensor fault, injected into an fmpy recording of a car
    with a weak damper at that corner, is named on its channel; the verdict
    is unknown and names no corner, never a confident suspension fault."""
    model = field / "model.json"
    source = simulated_csv(fmu, tmp_path / "source.csv", fault_corner=2, fault_component=2, fault_reduction=0.8)
    rows = list(csv.reader(open(source)))
    header = rows[0]

    def column(name, edit):
        i = header.index(name)
        values = [float(r[i]) for r in rows[1:]]
        values = edit(values)
        out = [header] + [r[:i] + [v] + r[i + 1:] for r, v in zip(rows[1:], values)]
        return out

    rng = np.random.default_rng(5)
    kinds = {
        "missing": lambda x: [("" if 500 <= k < 540 else v) for k, v in enumerate(x)],
        "dead": lambda x: [0.0] * len(x),
        "dead noise": lambda x: list(rng.normal(0, 0.02, len(x))),
        "stuck": lambda x: x[:1200] + [x[1200]] * (len(x) - 1200),
        "saturated": lambda x: list(np.clip(x, -0.3 * np.max(np.abs(x)), 0.3 * np.max(np.abs(x)))),
        "gain": lambda x: [2 * v for v in x],
    }
    for channel in ["acc_corner2", "acc_wheel2"]:
        for kind, edit in kinds.items():
            path = tmp_path / f"{channel}-{kind}.csv"
            with open(path, "w", newline="") as f:
                csv.writer(f).writerows(column(channel, edit))
            v = diagnose_json(model, path)
            assert v["sensor_fault"] is not None, (channel, kind, v)
            assert v["sensor_fault"]["channel"] == channel, (kind, v["sensor_fault"])
            assert v["sensor_fault"]["kind"] == kind.split()[0], (channel, kind, v["sensor_fault"])
            assert v["unknown"] and v["corner"] is None and v["confidence"] == 0, v
    # The sound recording is judged: corner 2's weak damper.
    v = diagnose_json(model, source)
    assert v["sensor_fault"] is None and (v["corner"], v["component"]) == (2, "damper"), v
    text = diagnostics("diagnose", "--model", model, "--csv", tmp_path / "acc_wheel2-stuck.csv", "--speed", 14)
    assert text.returncode == 0 and "SENSOR FAULT: acc_wheel2 is stuck" in text.stdout, text.stdout


def drive_csv(fmu, path, speeds, seconds=30.0, **start):
    """An fmpy recording of a drive whose speed `V` goes linearly through
    `speeds` over the run, logged in the CSV's column `V`."""
    t = np.arange(0, seconds + 0.005, 0.01)
    signal = np.zeros(len(t), dtype=[("time", np.float64), ("V", np.float64)])
    signal["time"] = t
    signal["V"] = np.interp(t, np.linspace(0, seconds, len(speeds)), speeds)
    values = {"road_class": 3, "road_amplitude": 0.0, "road_seed": 4242, "V": speeds[0], "fault_time": 0.0}
    values.update(start)
    result = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=seconds,
        output_interval=0.01,
        start_values=values,
        input=signal,
        output=CHANNELS + ["V"],
    )
    write_csv(str(path), result)
    return path


def test_a_drive_whose_speed_changes_is_judged_over_its_whole_length(field, fmu, tmp_path):
    model = field / "model.json"
    # The small model was trained at 8 and 20 m/s.
    faulty = drive_csv(fmu, tmp_path / "ramp.csv", [9.0, 19.0], fault_corner=2, fault_component=2, fault_reduction=0.8)
    v = diagnose_json(model, faulty, "--speed-column", "V")
    assert (v["corner"], v["component"], v["unknown"]) == (2, "damper", False), v
    # The mean and range over the part analysed, after the first 2 s.
    settled = 9.0 + 10.0 * 2.0 / 30.0
    assert v["speed"] == pytest.approx((settled + 19.0) / 2, abs=0.01), v["speed"]
    assert v["speed_range"] == pytest.approx([settled, 19.0], abs=0.01), v["speed_range"]
    tyre = drive_csv(fmu, tmp_path / "tyre.csv", [19.0, 9.0], fault_corner=3, fault_component=3, fault_reduction=0.7)
    v = diagnose_json(model, tyre, "--speed-column", "V")
    assert (v["corner"], v["component"], v["unknown"]) == (3, "tyre", False), v
    # A drive beyond the trained speeds is unknown, even though its mean is not.
    beyond = drive_csv(fmu, tmp_path / "beyond.csv", [6.0, 26.0], fault_corner=2, fault_component=2, fault_reduction=0.8)
    v = diagnose_json(model, beyond, "--speed-column", "V")
    assert 8 < v["speed"] < 20 and v["unknown"], v
    assert "the speed's range 7.3-26.0 m/s is outside the trained 8-20 m/s" in v["unknown_reason"], v
    both = diagnostics("diagnose", "--model", model, "--csv", beyond, "--speed-column", "V", "--speed", 14)
    assert both.returncode != 0 and "cannot be used with" in both.stderr, both.stderr
    stopped = tmp_path / "stopped.csv"
    rows = list(csv.reader(open(beyond)))
    at = rows[0].index("V")
    rows[len(rows) // 2][at] = "0"
    csv.writer(open(stopped, "w", newline="")).writerows(rows)
    run = diagnostics("diagnose", "--model", model, "--csv", stopped, "--speed-column", "V", "--json")
    assert run.returncode != 0 and run.stdout == ""
    assert "the speed column 'V' holds 0" in run.stderr and run.stderr.count("\n") == 1, run.stderr


@pytest.fixture(scope="module")
def one_car(fmu, tmp_path_factory):
    """Drives of one car unlike the nominal one (20 % payload, soft tyres,
    its springs and dampers off by up to 10 %): five healthy ones
    on different roads and speeds, a later healthy one, and later ones with
    a fault."""
    out = tmp_path_factory.mktemp("one_car")
    nominal = {v.name: float(v.start) for v in read_model_description(fmu).modelVariables if v.type == "Real" and v.start}
    car = {"M": 1.2 * nominal["M"], "Ix": 1.2 * nominal["Ix"], "Iy": 1.2 * nominal["Iy"]}
    # Its front left corner at the edge of the tolerances: the fleet's mean
    # car is not this car.
    for i, (kt, k, be) in enumerate([(0.85, 0.91, 0.9), (0.95, 0.96, 1.05), (0.95, 1.02, 1.0), (0.95, 0.98, 0.95)], start=1):
        car |= {f"kt{i}": kt * nominal[f"kt{i}"], f"k{i}": k * nominal[f"k{i}"], f"kn{i}": k * nominal[f"kn{i}"]}
        car |= {f"be{i}": be * nominal[f"be{i}"], f"bc{i}": be * nominal[f"bc{i}"]}
    drives = {}
    for name, road, seed, speeds, fault in [
        ("drive1", 1, 11, [9.0, 9.0], {}),
        ("drive2", 3, 12, [12.0, 12.0], {}),
        ("drive3", 2, 13, [10.0, 19.0], {}),
        ("drive4", 3, 14, [18.0, 18.0], {}),
        ("drive5", 1, 15, [15.0, 15.0], {}),
        ("later", 2, 16, [14.0, 14.0], {}),
        ("tyre", 2, 17, [14.0, 14.0], {"fault_corner": 1, "fault_component": 3, "fault_reduction": 0.3}),
        ("damper", 3, 18, [16.0, 11.0], {"fault_corner": 2, "fault_component": 2, "fault_reduction": 0.8}),
    ]:
        start = car | {"road_class": road, "road_seed": seed} | fault
        drives[name] = drive_csv(fmu, out / f"{name}.csv", speeds, **start)
    return drives


def test_a_car_learns_its_own_baseline_and_a_later_drive_is_judged_against_it(field, one_car, tmp_path):
    model = field / "model.json"
    car = tmp_path / "car.json"
    first = [one_car[f"drive{i}"] for i in range(1, 6)]
    run = diagnostics("baseline", "--model", model, *[a for d in first for a in ("--csv", d)], "--speed-column", "V", "--out", car)
    assert run.returncode == 0, run.stderr
    assert "the baseline of 5 drives at" in run.stdout, run.stdout
    learned = json.load(open(car))
    assert learned["kind"] == "car-baseline" and learned["drives"] == 5
    assert learned["speed_range"] == pytest.approx([9.0, 19.0], abs=0.01)
    assert learned["provenance"]["drives"] == [str(d) for d in first]
    # A drive the fleet model calls faulty is learned, with a warning.
    warnings = [line for line in run.stdout.splitlines() if line.startswith("warning: ")]
    assert warnings == [f"warning: {w}" for w in learned["provenance"]["warnings"]], run.stdout
    assert all("learned as this car's healthy" in w for w in warnings), warnings

    def judged(name):
        return diagnose_json(model, one_car[name], "--speed-column", "V", "--baseline", car)

    later = judged("later")["baseline"]
    assert later["drives"] == 5 and later["unknown_reason"] is None
    assert not later["changed"] and later["statistic"] <= later["threshold"], later
    # The false-alarm rate it states is the one measured on calibration drives.
    fleet = json.load(open(model))["baseline"]
    assert later["false_alarm_rate"] == fleet["calibration_false_alarms"] <= 0.01, later
    tyre = judged("tyre")["baseline"]
    assert tyre["changed"] and (tyre["corner"], tyre["component"]) == (1, "tyre"), tyre
    assert 15 <= tyre["reduction"] <= 60, tyre
    text = diagnostics("diagnose", "--model", model, "--csv", one_car["tyre"], "--speed-column", "V", "--baseline", car)
    assert "against this car's baseline of 5 drives: CHANGED, as corner 1 tyre" in text.stdout, text.stdout
    # Without a baseline there is no such part.
    assert "baseline" not in diagnose_json(model, one_car["tyre"], "--speed-column", "V")
    # A baseline learned with another model is refused.
    other = tmp_path / "other.json"
    json.dump(learned | {"model": "0123456789abcdef"}, open(other, "w"))
    run = diagnostics("diagnose", "--model", model, "--csv", one_car["later"], "--speed-column", "V", "--baseline", other)
    assert run.returncode != 0 and "learned with another model" in run.stderr, run.stderr


def test_a_baseline_of_bad_drives_is_refused_by_name_and_writes_nothing(field, one_car, tmp_path):
    model = field / "model.json"
    first = [one_car[f"drive{i}"] for i in range(1, 6)]
    rows = list(csv.reader(open(first[2])))
    no_wheel = tmp_path / "no_wheel.csv"
    at = rows[0].index("acc_wheel3")
    csv.writer(open(no_wheel, "w", newline="")).writerows([r[:at] + r[at + 1 :] for r in rows])
    gaps = tmp_path / "gaps.csv"
    at = rows[0].index("acc_corner2")
    csv.writer(open(gaps, "w", newline="")).writerows(
        [r if not 1000 <= i < 1010 else r[:at] + ["nan"] + r[at + 1 :] for i, r in enumerate(rows)]
    )
    out = tmp_path / "car.json"
    for why, drives in {
        "4 drives given; a car's baseline needs at least 5": first[:4],
        f"{no_wheel}: ": first[:4] + [no_wheel],
        f"{gaps}: acc_corner2 (": first[:4] + [gaps],
    }.items():
        run = diagnostics("baseline", "--model", model, *[a for d in drives for a in ("--csv", d)], "--speed-column", "V", "--out", out)
        assert run.returncode != 0 and why in run.stderr, (why, run.stderr)
        assert run.stderr.count("\n") == 1, run.stderr
        assert not out.exists()
    paper = diagnostics("baseline", "--model", ROOT / "tests/data/paper-model.json", "--csv", first[0], "--speed", 10, "--out", out)
    assert paper.returncode != 0 and "paper-model.json" in paper.stderr and not out.exists(), paper.stderr


def test_a_run_called_unknown_is_fed_back_with_its_label_and_the_model_fitted_again(field, fmu, tmp_path):
    model = field / "model.json"
    # The small model was trained at 8 and 20 m/s: 30 m/s is unknown.
    fast = simulated_csv(fmu, tmp_path / "fast.csv", V=30.0, road_class=3, fault_corner=2, fault_component=2, fault_reduction=0.8)
    before = diagnose_json(model, fast, "--speed", 30)
    assert before["unknown"] and "outside the trained 8-20 m/s" in before["unknown_reason"], before
    learned, table = tmp_path / "learned.json", tmp_path / "features.csv"
    run = diagnostics(
        "learn", "--model", model, "--csv", fast, "--speed", 30, "--label", "corner 2 damper", "--reduction", 80,
        "--out", learned, "--dataset-out", table,
    )
    assert run.returncode == 0, run.stderr
    assert f"1 run fed back as corner 2 damper (the model had called it {before['class']}, unknown); {2 * 2 * 90 + 1} training runs" in run.stdout, run.stdout
    old, new = json.load(open(model)), json.load(open(learned))
    assert (old["speed_max"], new["speed_max"]) == (20.0, 30.0)
    assert len(new["references"]) == len(old["references"]) + 1
    assert new["references"][-1]["class"] == 5 and new["references"][-1]["reduction"] == 80
    assert new["provenance"]["fed_back"][0]["label"] == "corner 2 damper" and "baseline" not in new
    # The feature table holds the training runs and the one fed back, for the next learn.
    rows = list(csv.DictReader(open(table)))
    assert len(rows) == 2 * 2 * 90 + 1 and all(r["set"] == "training" for r in rows)
    assert (rows[-1]["class"], rows[-1]["speed"]) == ("5", "30")
    after = diagnose_json(learned, fast, "--speed", 30)
    assert not after["unknown"] and (after["corner"], after["component"]) == (2, "damper"), after


def test_a_run_fed_back_with_a_bad_label_or_a_broken_sensor_is_refused_and_nothing_written(field, fmu, tmp_path):
    model = field / "model.json"
    run_csv = simulated_csv(fmu, tmp_path / "run.csv", fault_corner=1, fault_component=1, fault_reduction=0.5)
    rows = list(csv.reader(open(run_csv)))
    at = rows[0].index("acc_wheel1")
    broken = tmp_path / "broken.csv"
    csv.writer(open(broken, "w", newline="")).writerows([r if i < 2 else r[:at] + ["0"] + r[at + 1 :] for i, r in enumerate(rows)])
    out = tmp_path / "learned.json"
    for why, args in {
        "'corner 9 spring' is not a class of the model: healthy, corner 1 spring": ["--csv", run_csv, "--speed", 14, "--label", "corner 9 spring", "--reduction", 50],
        "--reduction R (percent) says how weak the 'corner 1 spring' is": ["--csv", run_csv, "--speed", 14, "--label", "corner 1 spring"],
        "a healthy car has no --reduction": ["--csv", run_csv, "--speed", 14, "--label", "healthy", "--reduction", 10],
        "acc_wheel1 (": ["--csv", broken, "--speed", 14, "--label", "corner 1 spring", "--reduction", 50],
        "a field model learns one recording": ["--windows", run_csv],
        "needs the car's forward speed": ["--csv", run_csv, "--label", "healthy"],
    }.items():
        run = diagnostics("learn", "--model", model, *args, "--out", out)
        assert run.returncode != 0 and why in run.stderr, (why, run.stderr)
        assert run.stderr.count("\n") == 1, run.stderr
        assert not out.exists()


def test_a_bad_plan_is_refused_by_name_and_writes_nothing(fmu, tmp_path):
    plan = tmp_path / "plan.toml"
    plan.write_text(PLAN.read_text().replace("speeds = [8.0, 20.0]", "speeds = [8.0, -20.0]", 1))
    out = tmp_path / "out"
    run = diagnostics("field", "--fmu", fmu, "--plan", plan, "--out", out)
    assert run.returncode != 0
    assert "run set 'training': speed -20 m/s must be in (0, 100]" in run.stderr, run.stderr
    assert run.stderr.count("\n") == 1
    assert not out.exists()


def test_our_network_is_within_five_points_of_scikit_learn_on_the_same_features(field):
    rows = list(csv.DictReader(open(field / "features.csv")))
    inputs = list(rows[0])[: list(rows[0]).index("class")]
    # Each corner's transmissibility and its wheel's spectrum in 8 bands.
    assert inputs[-1] == "ln_speed" and len(inputs) == 2 * 4 * 8 + 1
    x = np.array([[float(r[c]) for c in inputs] for r in rows])
    y = np.array([int(r["class"]) for r in rows])
    train = np.array([r["set"] == "training" for r in rows])
    test = np.array([r["set"] in ("road seeds", "class between") for r in rows])
    ours = np.array([int(r["predicted"]) if r["predicted"] else -1 for r in rows])
    scaler = StandardScaler().fit(x[train])
    theirs = MLPClassifier((32, 16), max_iter=2000, random_state=0).fit(scaler.transform(x[train]), y[train])
    their_accuracy = (theirs.predict(scaler.transform(x[test])) == y[test]).mean()
    our_accuracy = (ours[test] == y[test]).mean()
    print(f"held-out accuracy: ours {our_accuracy:.3f}, scikit-learn {their_accuracy:.3f}")
    assert our_accuracy >= their_accuracy - 0.05, (our_accuracy, their_accuracy)


def test_a_fresh_fmu_run_is_diagnosed_at_its_own_speed(field, fmu):
    model = field / "model.json"
    sets = ["V=14", "road_class=2", "road_amplitude=0", "road_seed=77", "fault_time=0",
            "fault_corner=4", "fault_component=1", "fault_reduction=0.9"]
    args = ["diagnose", "--model", model, "--fmu", fmu, "--json"]
    for s in sets:
        args += ["--set", s]
    run = diagnostics(*args)
    assert run.returncode == 0, run.stderr
    v = json.loads(run.stdout)
    assert (v["corner"], v["component"], v["speed"]) == (4, "spring", 14.0), v
    refused = diagnostics(*args, "--speed", 20)
    assert refused.returncode != 0 and "a run's speed is its V" in refused.stderr, refused.stderr
    # Without V the run drives at the FMU's own start value of its speed input.
    own = [a for a in args if a != "V=14"]
    own.remove("--set")
    run = diagnostics(*own)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["speed"] == 10.0


def test_the_field_run_is_the_same_on_one_thread(field, fmu, tmp_path):
    out = tmp_path / "one-thread"
    run = subprocess.run(
        [BINARY, "field", "--fmu", fmu, "--plan", PLAN, "--out", out],
        capture_output=True,
        text=True,
        env={**os.environ, "RAYON_NUM_THREADS": "1"},
    )
    assert run.returncode == 0, run.stderr
    assert "on 1 threads" in run.stdout, run.stdout
    for name in ["features.csv", "model.json", "report.md"]:
        ours, theirs = (out / name).read_text(), (field / name).read_text()
        if name == "report.md":
            # The cost line differs; every figure must not.
            ours, theirs = ([l for l in t.splitlines() if not l.startswith("Cost:")] for t in (ours, theirs))
        assert ours == theirs, name


def test_a_diagnosis_recording_holds_the_channels_curves_and_verdict(field, fmu, tmp_path):
    recording = simulated_csv(fmu, tmp_path / "run.csv", fault_corner=1, fault_component=2, fault_reduction=0.6)
    rrd = tmp_path / "diagnosis.rrd"
    run = diagnostics("diagnose", "--model", field / "model.json", "--csv", recording, "--speed", 14, "--rrd", rrd)
    assert run.returncode == 0, run.stderr
    rerun_cli = str(pathlib.Path(sys.executable).parent / "rerun")
    verify = subprocess.run([rerun_cli, "rrd", "verify", str(rrd)], capture_output=True, text=True)
    assert verify.returncode == 0, verify.stdout + verify.stderr
    store = rrx.RrdReader(rrd).stream().collect()
    paths = set(store.schema().entity_paths())
    assert {f"/diagnosis/{c}" for c in CHANNELS} | {"/diagnosis/verdict"} <= paths
    # 30 s at 100 Hz, time 0 included, for each of the eight channels.
    assert count_scalars(store, "sim_time", "/diagnosis/**") == 8 * 3001
    for corner in range(1, 5):
        chart = chart_of(store, f"/field/transmissibility/corner{corner}")
        assert [len(c) for c in chart["curves"].values()] == [128]
        check_chart(chart)


# A car of a design the small model never trained on: the stiffest bars and
# the most digressive dampers of the held-out region, and a driver on the
# seat.
DIGRESSIVE = {
    "arb_front": 27000.0, "arb_rear": 18000.0, "seat_on": True,
    **{f"damper_{key}_{axle}": value for axle in ("front", "rear")
       for key, value in (("law", 2), ("knee", 0.1), ("digression", 0.2))},
}


@pytest.fixture(scope="module")
def digressive_car(fmu, tmp_path_factory):
    """Five healthy drives on classes A and B, two later healthy ones on the
    rougher class C, and a 20 % damper fault on class C and on class B."""
    out = tmp_path_factory.mktemp("digressive_car")
    drives = {}
    for name, road, seed, speeds, fault in [
        ("drive1", 1, 21, [10.0, 10.0], {}),
        ("drive2", 2, 22, [13.0, 13.0], {}),
        ("drive3", 1, 23, [12.0, 18.0], {}),
        ("drive4", 2, 24, [17.0, 17.0], {}),
        ("drive5", 1, 25, [15.0, 15.0], {}),
        ("later1", 3, 26, [12.0, 12.0], {}),
        ("later2", 3, 27, [16.0, 16.0], {}),
        ("damper", 3, 28, [14.0, 14.0], {"fault_corner": 3, "fault_component": 2, "fault_reduction": 0.2}),
        ("damper_b", 2, 29, [14.0, 14.0], {"fault_corner": 3, "fault_component": 2, "fault_reduction": 0.2}),
    ]:
        start = DIGRESSIVE | {"road_class": road, "road_seed": seed} | fault
        drives[name] = drive_csv(fmu, out / f"{name}.csv", speeds, **start)
    return drives


def learn_digressive(field, digressive_car, out):
    first = [digressive_car[f"drive{i}"] for i in range(1, 6)]
    return diagnostics("baseline", "--model", field / "model.json", *[a for d in first for a in ("--csv", d)],
                       "--speed-column", "V", "--out", out)


def judged_digressive(field, digressive_car, car, name):
    return diagnose_json(field / "model.json", digressive_car[name], "--speed-column", "V", "--baseline", car)["baseline"]


def test_a_car_the_fleet_calls_faulty_learns_its_baseline_with_a_warning_and_it_finds_a_damper_fault(
        field, digressive_car, tmp_path):
    car = tmp_path / "car.json"
    run = learn_digressive(field, digressive_car, car)
    assert run.returncode == 0, run.stderr
    learned = json.load(open(car))
    # The small model calls drives of this design faulty; they are vouched for.
    warnings = [line for line in run.stdout.splitlines() if line.startswith("warning: ")]
    assert warnings and warnings == [f"warning: {w}" for w in learned["provenance"]["warnings"]], run.stdout
    assert all("the fleet model calls it corner" in w and "learned as this car's healthy" in w for w in warnings)
    assert "the baseline of 5 drives at" in run.stdout
    # On a road of the baseline drives' class.
    damper = judged_digressive(field, digressive_car, car, "damper_b")
    assert damper["changed"] and (damper["corner"], damper["component"]) == (3, "damper"), damper


def test_a_digressive_cars_baseline_follows_a_rougher_road(field, digressive_car, tmp_path):
    car = tmp_path / "car.json"
    assert learn_digressive(field, digressive_car, car).returncode == 0
    for name in ("later1", "later2"):
        later = judged_digressive(field, digressive_car, car, name)
        assert later["unknown_reason"] is None and not later["changed"], (name, later)


@pytest.mark.xfail(strict=True, reason="on a road rougher than its baseline drives', the spread a healthy drive "
                   "has there hides a 20 % damper fault of this design from the small model's baseline")
def test_a_digressive_cars_baseline_finds_a_damper_fault_on_a_rougher_road(field, digressive_car, tmp_path):
    car = tmp_path / "car.json"
    assert learn_digressive(field, digressive_car, car).returncode == 0
    damper = judged_digressive(field, digressive_car, car, "damper")
    assert damper["changed"] and damper["component"] == "damper", damper
