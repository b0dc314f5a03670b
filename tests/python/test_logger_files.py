"""Recordings as a car's logger writes them, read by the CLI: ASAM MDF 4
files written by asammdf (float32, float64 and a scaled int16 channel, two
groups at 200 Hz and the speed at 20 Hz in km/h), a CSV with the logger's
own names and units, each mapped by a car's channel file; the verdict equals
that of the same drive in the FMU's own names. Bad files are refused in one
line with nothing written."""

import csv
import json
import subprocess

import numpy as np
import pytest
from asammdf import MDF, Signal
from fmpy import simulate_fmu
from fmpy.util import write_csv

from conftest import BINARY

CORNERS = ["FL", "FR", "RL", "RR"]
CHANNELS = [f"acc_corner{i}" for i in range(1, 5)] + [f"acc_wheel{i}" for i in range(1, 5)]
# The logger's names: body and wheel accelerometers at each corner.
LOGGED = [f"{c}_BodyAcc" for c in CORNERS] + [f"{c}_WheelAcc" for c in CORNERS]
G = 9.80665
SPEED = 14.0


def diagnostics(*args):
    return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)


def verdict(model, recording, *extra):
    run = diagnostics("diagnose", "--model", model, "--recording", recording, "--json", *extra)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def same_verdict(a, b):
    assert (a["healthy"], a["corner"], a["component"], a["unknown"]) == (
        b["healthy"], b["corner"], b["component"], b["unknown"]), (a, b)
    assert abs(a["reduction"] - b["reduction"]) <= 2, (a["reduction"], b["reduction"])


@pytest.fixture(scope="module")
def drive(fmu):
    """A drive of a car with a weak damper at corner 2, at 14 m/s, from the
    FMU at 200 Hz, as fmpy's result."""
    start = {"road_class": 2, "road_amplitude": 0.0, "road_seed": 4242, "V": SPEED, "fault_time": 0.0,
             "fault_corner": 2, "fault_component": 2, "fault_reduction": 0.8}
    return simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=30.0, output_interval=0.005,
                        start_values=start, output=CHANNELS)


@pytest.fixture(scope="module")
def files(drive, tmp_path_factory):
    out = tmp_path_factory.mktemp("logger")
    reference = out / "fmu-names.csv"
    write_csv(str(reference), drive)
    car = out / "car.toml"
    car.write_text(
        'speed = { name = "VehSpeed" }\n\n[channels]\n'
        + "".join(f'{model} = "{logged}"\n' for model, logged in zip(CHANNELS, LOGGED))
    )
    return {"dir": out, "reference": reference, "car": car}


def mdf4(drive, path, speed=None, edit=None):
    """The drive as a logger's MDF 4 file: the body group at 200 Hz (float32
    in g, and float64 in m/s^2), the wheel group at 200 Hz (int16 counts of
    5e-4 g with a linear conversion, and float64), the bus speed at 20 Hz in
    km/h. `edit(name, t, x)` may change a channel's times and values."""
    t = drive["time"]
    slow = np.arange(0.0, t[-1] + 1e-9, 0.05)
    speed = np.full(len(slow), SPEED * 3.6) if speed is None else speed(slow)

    def signal(model, logged, kind):
        x, times = np.asarray(drive[model], dtype=np.float64), t
        if edit:
            times, x = edit(logged, times, x)
        if kind == "float32 g":
            return Signal((x / G).astype(np.float32), times, name=logged, unit="g")
        if kind == "int16 g":
            counts = np.round(x / G / 5e-4)
            assert np.abs(counts).max() < 2**15, "an int16 holds the wheel's range"
            return Signal(counts.astype(np.int16), times, name=logged, unit="g", conversion={"a": 5e-4, "b": 0.0})
        return Signal(x, times, name=logged, unit="m/s^2")

    kinds = ["float32 g", "float64", "float32 g", "float64"]
    body = [signal(m, n, k) for m, n, k in zip(CHANNELS[:4], LOGGED[:4], kinds)]
    wheel = [signal(m, n, k) for m, n, k in zip(CHANNELS[4:], LOGGED[4:], ["int16 g", "float64"] * 2)]
    mdf = MDF(version="4.10")
    mdf.append(body, comment="body")
    mdf.append(wheel, comment="wheels")
    mdf.append([Signal(speed, slow, name="VehSpeed", unit="km/h")], comment="CAN")
    mdf.save(path, overwrite=True)
    return path


def test_an_mdf4_file_gives_the_verdict_of_the_same_drive_in_the_fmus_names(field, drive, files):
    model = field / "model.json"
    reference = verdict(model, files["reference"], "--speed", SPEED)
    assert (reference["corner"], reference["component"]) == (2, "damper"), reference
    mf4 = mdf4(drive, files["dir"] / "drive.mf4")
    logged = verdict(model, mf4, "--channels", files["car"])
    same_verdict(logged, reference)
    # The speed is read from its own group, in km/h.
    assert logged["speed"] == pytest.approx(SPEED, abs=1e-9) and logged["speed_range"][0] == logged["speed_range"][1]
    # A measured recording is read as it is: no noise is added unless asked.
    assert logged["noise"] is None
    noisy = verdict(model, mf4, "--channels", files["car"], "--add-noise", "--noise-seed", "3")
    assert noisy["noise"]["seed"] == 3 and noisy["noise"]["rms"] > 0
    text = diagnostics("diagnose", "--model", model, "--recording", mf4, "--channels", files["car"])
    assert text.returncode == 0 and "no sensor noise added" in text.stdout, text.stdout + text.stderr


def test_a_gap_in_a_groups_time_base_is_a_missing_sensor(field, drive, files):
    model = field / "model.json"

    def gap(name, t, x):
        if "Wheel" not in name:
            return t, x
        keep = (t < 12.0) | (t >= 12.3)
        return t[keep], x[keep]

    v = verdict(model, mdf4(drive, files["dir"] / "gap.mf4", edit=gap), "--channels", files["car"])
    assert v["sensor_fault"] is not None and v["sensor_fault"]["kind"] == "missing", v
    assert v["sensor_fault"]["channel"] == "acc_wheel1" and v["unknown"] and v["corner"] is None, v


def logger_csv(drive, path):
    """The drive as a logger's CSV: its names, the body in g, the wheels in
    m/s^2, time in ms, and the speed in km/h on every tenth row."""
    t = drive["time"]
    header = ["time [ms]"] + [f"{n} [g]" for n in LOGGED[:4]] + [f"{n} [m/s^2]" for n in LOGGED[4:]] + ["VehSpeed [km/h]"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for i, ti in enumerate(t):
            body = [repr(float(drive[m][i]) / G) for m in CHANNELS[:4]]
            wheels = [repr(float(drive[m][i])) for m in CHANNELS[4:]]
            w.writerow([repr(float(ti) * 1000.0)] + body + wheels + [repr(SPEED * 3.6) if i % 10 == 0 else ""])
    return path


def test_a_csv_in_the_loggers_names_and_units_is_read_through_the_channel_map(field, drive, files):
    model = field / "model.json"
    path = logger_csv(drive, files["dir"] / "logger.csv")
    reference = verdict(model, files["reference"], "--speed", SPEED)
    same_verdict(verdict(model, path, "--channels", files["car"]), reference)
    # --channel renames one over the map; --speed-channel names the speed.
    renamed = files["dir"] / "renamed.csv"
    renamed.write_text(path.read_text().replace("FL_BodyAcc [g]", "Body_FL [g]"))
    v = verdict(model, renamed, "--channels", files["car"], "--channel", "acc_corner1=Body_FL",
                "--speed-channel", "VehSpeed")
    same_verdict(v, reference)


def bad(model, recording, *extra):
    rrd = recording.with_suffix(".rrd")
    run = diagnostics("diagnose", "--model", model, "--recording", recording, "--rrd", rrd, "--json", *extra)
    assert run.returncode != 0 and run.stdout == "" and not rrd.exists(), run
    assert run.stderr.count("\n") == 1, run.stderr
    return run.stderr


def test_bad_logger_files_are_refused_in_one_line_and_nothing_is_written(field, drive, files):
    model, car, out = field / "model.json", files["car"], files["dir"]
    logger = logger_csv(drive, out / "bad-base.csv")
    furlongs = out / "furlongs.csv"
    furlongs.write_text(logger.read_text().replace("FR_BodyAcc [g]", "FR_BodyAcc [furlong/s^2]"))
    assert "channel 'FR_BodyAcc' is in 'furlong/s^2', which is not an acceleration unit" in bad(
        model, furlongs, "--channels", car)
    lacking = out / "lacking.toml"
    lacking.write_text(car.read_text().replace('"RR_WheelAcc"', '"RR_Wheel_Z"'))
    assert "no channel 'RR_Wheel_Z' (acc_wheel4)" in bad(model, logger, "--channels", lacking)
    assert "acc_corner1 and acc_corner2 are both mapped to the recorded channel 'FL_BodyAcc'" in bad(
        model, logger, "--channels", car, "--channel", "acc_corner2=FL_BodyAcc")
    # A channel whose conversion is to text cannot be read as a number.
    mf4 = mdf4(drive, out / "base.mf4")
    with MDF(mf4) as source:
        texts = MDF(version="4.10")
        for group, (name, unit) in enumerate([("FL_BodyAcc", "g"), ("VehSpeed", "km/h")]):
            texts.append([source.get(name)], comment=str(group))
        gear = source.get("FR_BodyAcc")
        states = {"val_0": 0, "text_0": "off", "val_1": 1, "text_1": "on", "default": b"?"}
        texts.append([Signal(np.zeros(len(gear.timestamps), dtype=np.int8), gear.timestamps,
                             name="FR_BodyAcc", conversion=states)])
        for name in LOGGED[2:]:
            texts.append([source.get(name)])
        texts.save(out / "text.mf4", overwrite=True)
    assert "channel 'FR_BodyAcc' cannot be read: its conversion ValueToText is not read" in bad(
        model, out / "text.mf4", "--channels", car)
    cut = out / "cut.mf4"
    cut.write_bytes(mf4.read_bytes()[: mf4.stat().st_size // 2])
    assert "not a whole MDF 4 file" in bad(model, cut, "--channels", car)
    stopped = mdf4(drive, out / "stopped.mf4", speed=lambda t: np.zeros(len(t)))
    assert "the speed column 'VehSpeed' holds 0" in bad(model, stopped, "--channels", car)
    assert "--noise-seed seeds the noise --add-noise adds" in bad(model, mf4, "--channels", car, "--noise-seed", "1")


def steady_drive(fmu, path, seed, speed):
    """A healthy drive at a steady `speed`, logged in a column of its own,
    at 100 Hz."""
    start = {"road_class": 2, "road_amplitude": 0.0, "road_seed": seed, "V": speed, "fault_time": 0.0}
    result = simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=30.0, output_interval=0.01,
                          start_values=start, output=CHANNELS)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + CHANNELS + ["speed"])
        for row in result:
            w.writerow([repr(float(x)) for x in row] + [repr(speed)])
    return path


def test_a_steady_speed_column_is_that_speed_in_diagnose_and_baseline(field, fmu, tmp_path):
    model = field / "model.json"
    # Each speed, summed over a drive's samples, rounds below itself.
    speeds = [19.99, 19.96, 19.95, 19.92, 19.89]
    for v in speeds:
        for samples in [2800, 2801]:
            total = 0.0
            for _ in range(samples):
                total += v
            assert total / samples < v
    drives = [steady_drive(fmu, tmp_path / f"d{i}.csv", 100 + i, v) for i, v in enumerate(speeds)]
    v = verdict(model, drives[0], "--speed-channel", "speed")
    assert v["speed"] == 19.99 and v["speed_range"] == [19.99, 19.99], v
    car = tmp_path / "car.json"
    args = [a for d in drives for a in ("--recording", d)]
    run = diagnostics("baseline", "--model", model, *args, "--speed-channel", "speed", "--out", car)
    assert run.returncode == 0, run.stderr
    assert "at 19.9-20.0 m/s" in run.stdout and json.load(open(car))["speed_range"] == [19.89, 19.99]
    # Each drive's own speed, given in order, is the one learned.
    given = [a for v in speeds for a in ("--speed", v)]
    run = diagnostics("baseline", "--model", model, *args, *given, "--out", car)
    assert run.returncode == 0 and json.load(open(car))["speed_range"] == [19.89, 19.99], run.stderr
    one = diagnostics("baseline", "--model", model, *args, "--speed", 19.9, "--out", tmp_path / "one.json")
    assert one.returncode != 0 and "1 --speed given for 5 recordings" in one.stderr, one.stderr
    assert not (tmp_path / "one.json").exists()
