"""The field study and fleet diagnosis on a real Dask cluster on this
machine: a `dask scheduler` and `dask worker` processes on 127.0.0.1,
driven by `python -m suspension_dask`."""

import csv
import json
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

import pytest
from distributed import Client

from conftest import BINARY, FIELD_PLAN, ROOT, assert_same_study

DASK = str(pathlib.Path(sys.executable).parent / "dask")
CHANNELS = [f"acc_corner{i}" for i in range(1, 5)] + [f"acc_wheel{i}" for i in range(1, 5)]


# The scheduler and the workers import the package's tasks.
ENV = dict(os.environ, PYTHONPATH=str(ROOT / "cluster"), DIAGNOSTICS=BINARY)


class Driver:
    """`python -m suspension_dask ARGS` started, our debug binary on the
    workers; its output goes to files, since its progress bar would fill a
    pipe no one reads."""

    def __init__(self, *args):
        self.log = tempfile.TemporaryDirectory()
        self.out = open(pathlib.Path(self.log.name) / "out", "w+")
        self.err = open(pathlib.Path(self.log.name) / "err", "w+")
        command = [sys.executable, "-m", "suspension_dask", *map(str, args)]
        self.process = subprocess.Popen(command, env=ENV, stdout=self.out, stderr=self.err, text=True)

    def finished(self, timeout=600):
        """The exit code, stdout and stderr."""
        self.process.wait(timeout=timeout)
        self.out.seek(0)
        self.err.seek(0)
        return self.process.returncode, self.out.read(), self.err.read()


def start_worker(scheduler_file, name, env=ENV):
    # No nanny: the process killed is the worker, not a parent that restarts it.
    return subprocess.Popen(
        [DASK, "worker", "--scheduler-file", str(scheduler_file), "--name", name, "--nthreads", "1",
         "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def start_scheduler(scheduler_file, env):
    """A scheduler on a free port of 127.0.0.1, its address written to `scheduler_file`."""
    return subprocess.Popen(
        [DASK, "scheduler", "--scheduler-file", str(scheduler_file), "--host", "127.0.0.1", "--port", "0",
         "--no-dashboard"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A scheduler and two one-thread workers; yields the scheduler file,
    the scheduler's address and a client."""
    scheduler_file = tmp_path_factory.mktemp("dask") / "scheduler.json"
    scheduler = start_scheduler(scheduler_file, ENV)
    workers = []
    try:
        for _ in range(100):
            if scheduler_file.exists() and scheduler_file.stat().st_size:
                break
            time.sleep(0.1)
        workers = [start_worker(scheduler_file, f"worker-{i}") for i in (1, 2)]
        with Client(scheduler_file=str(scheduler_file)) as client:
            client.wait_for_workers(2, timeout=60)
            address = json.loads(scheduler_file.read_text())["address"]
            assert address.startswith("tcp://127.0.0.1:")
            yield scheduler_file, address, client
    finally:
        for p in workers + [scheduler]:
            p.terminate()
            p.wait(timeout=30)


def test_a_study_on_the_cluster_is_the_one_machine_study_though_a_worker_dies(cluster, field, fmu, tmp_path):
    scheduler_file, address, client = cluster
    victim = start_worker(scheduler_file, "victim")
    client.wait_for_workers(3, timeout=60)
    run = Driver("--scheduler", address, "field", "--fmu", fmu, "--plan", FIELD_PLAN, "--shards", 7,
                 "--out", tmp_path)
    # Killed once it holds a shard: that shard must run again elsewhere.
    victim_address = next(a for a, w in client.scheduler_info()["workers"].items() if w["name"] == "victim")
    deadline = time.time() + 120
    while not client.processing().get(victim_address) and time.time() < deadline:
        time.sleep(0.05)
    assert client.processing().get(victim_address), "the victim was never given a shard"
    time.sleep(1.0)
    victim.send_signal(signal.SIGKILL)
    victim.wait(timeout=30)
    code, out, err = run.finished()
    assert code == 0, err
    assert "merged from 7 shards" in out
    assert sorted(p.name for p in (tmp_path / "shards").iterdir()) == [f"shard-{i}-of-7.json" for i in range(1, 8)]
    assert_same_study(field, tmp_path)


def test_a_worker_without_the_fmu_is_one_clear_line_and_nothing_merged(cluster, tmp_path):
    _, address, _ = cluster
    missing = tmp_path / "nowhere/suspension.fmu"
    code, out, err = Driver("--scheduler", address, "field", "--fmu", missing, "--plan", FIELD_PLAN,
                            "--shards", 2, "--out", tmp_path / "study").finished()
    assert code == 1
    assert err.count("\n") == 1 and err.startswith("suspension_dask: error: worker tcp://127.0.0.1:"), err
    assert f"cannot find the FMU {missing}" in err, err
    assert not (tmp_path / "study").exists()


WITHOUT_PACKAGE = {k: v for k, v in ENV.items() if k != "PYTHONPATH"}


@pytest.mark.parametrize("who", ["the scheduler", "a worker"])
def test_a_scheduler_or_worker_without_the_package_is_one_clear_line(tmp_path, who):
    scheduler_file = tmp_path / "scheduler.json"
    scheduler = start_scheduler(scheduler_file, WITHOUT_PACKAGE if who == "the scheduler" else ENV)
    worker = None
    try:
        with Client(scheduler_file=str(scheduler_file), timeout=60) as client:
            address = client.scheduler.address
            if who == "a worker":
                worker = start_worker(scheduler_file, "bare", WITHOUT_PACKAGE)
                client.wait_for_workers(1, timeout=60)
        code, _, err = Driver("--scheduler", address, "field", "--fmu", "x.fmu", "--out", tmp_path / "study").finished()
    finally:
        for process in filter(None, [worker, scheduler]):
            process.terminate()
            process.wait(timeout=30)
    assert code == 1 and err.count("\n") == 1, err
    assert f"{who} cannot import suspension_dask" in err and "PYTHONPATH=cluster" in err, err
    assert not (tmp_path / "study").exists()


def recording(fmu, path, *start):
    """A 30 s drive of `fmu` at 14 m/s with its speed logged, as a car's logger writes it."""
    channels = [a for c in CHANNELS + ["V"] for a in ("--channel", c)]
    sets = [a for s in ("V=14", "fault_time=0", "road_class=3", *start) for a in ("--set", s)]
    run = subprocess.run([BINARY, "simulate", "--fmu", fmu, "--stop-time", "30", *sets, *channels, "--out", path],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return path


def test_a_fleet_is_judged_recording_by_recording_on_a_local_cluster(field, fmu, tmp_path):
    fleet = tmp_path / "fleet"
    fleet.mkdir()
    faults = {
        "car-a": ["road_seed=3"],
        "car-b": ["road_seed=4", "fault_corner=2", "fault_component=2", "fault_reduction=0.8"],
        "car-c": ["road_seed=5", "fault_corner=3", "fault_component=3", "fault_reduction=0.7"],
        "car-d": ["road_seed=6", "fault_corner=1", "fault_component=1", "fault_reduction=0.6"],
        "car-e": ["road_seed=7"],
    }
    for name, start in faults.items():
        recording(fmu, fleet / f"{name}.csv", *start)
    (fleet / "car-f.csv").write_text("time,V\n0,14\n0.01,14\n")
    model = field / "model.json"
    out = tmp_path / "verdicts.csv"
    # No --scheduler: a LocalCluster of two workers.
    code, stdout, err = Driver("--workers", 2, "diagnose", "--model", model, "--recordings", fleet,
                               "--speed-channel", "V", "--batch", 2, "--out", out).finished()
    assert code == 0, err
    assert "verdicts: 6 recordings, 1 refused" in stdout
    rows = list(csv.DictReader(open(out)))
    assert [r["recording"] for r in rows] == [f"car-{c}.csv" for c in "abcdef"]
    for row in rows[:5]:
        direct = subprocess.run(
            [BINARY, "diagnose", "--model", model, "--recording", fleet / row["recording"], "--speed-channel", "V",
             "--json"], capture_output=True, text=True)
        v = json.loads(direct.stdout)
        assert row["error"] == ""
        assert (row["class"], row["unknown"], float(row["confidence"])) == (v["class"], str(v["unknown"]),
                                                                             v["confidence"]), row["recording"]
    assert [r["class"] for r in rows[:4]] == ["healthy", "corner 2 damper", "corner 3 tyre", "corner 1 spring"]
    # No accelerations, refused by the binary with the line it prints.
    assert rows[5]["class"] == "" and "car-f.csv: no channel 'acc_corner1'" in rows[5]["error"], rows[5]


def test_a_fleet_of_mdf4_recordings_is_read_through_its_channel_map(field, fmu, tmp_path):
    """The loggers' MDF 4 files (asammdf), under their own channel names,
    the speed in km/h, are judged on the cluster as the same drives in the
    FMU's names are."""
    import numpy as np
    from asammdf import MDF, Signal

    logged = {c: f"Logger_{c}" for c in CHANNELS}
    fleet = tmp_path / "fleet"
    fleet.mkdir()
    drives = {"car-a": ["road_seed=3"], "car-b": ["road_seed=4", "fault_corner=2", "fault_component=2",
                                                  "fault_reduction=0.8"]}
    for name, start in drives.items():
        path = recording(fmu, tmp_path / f"{name}.csv", *start)
        data = np.genfromtxt(path, delimiter=",", names=True)
        mdf = MDF(version="4.10")
        mdf.append([Signal(data[c], data["time"], name=logged[c], unit="m/s^2") for c in CHANNELS])
        mdf.append([Signal(data["V"] * 3.6, data["time"], name="Speed_CAN", unit="km/h")])
        mdf.save(fleet / f"{name}.mf4")
    channels = tmp_path / "logger.toml"
    channels.write_text('speed = "Speed_CAN"\n[channels]\n' + "".join(f'{m} = "{n}"\n' for m, n in logged.items()))
    out = tmp_path / "verdicts.csv"
    code, stdout, err = Driver("--workers", 2, "diagnose", "--model", field / "model.json", "--recordings", fleet,
                               "--channels", channels, "--out", out).finished()
    assert code == 0, err
    assert "verdicts: 2 recordings, 0 refused" in stdout, stdout
    rows = {r["recording"]: r for r in csv.DictReader(open(out))}
    for name in drives:
        direct = subprocess.run([BINARY, "diagnose", "--model", field / "model.json", "--recording",
                                 tmp_path / f"{name}.csv", "--speed-channel", "V", "--json"],
                                capture_output=True, text=True)
        v, row = json.loads(direct.stdout), rows[f"{name}.mf4"]
        assert (row["class"], row["error"]) == (v["class"], ""), row
        assert abs(float(row["reduction"]) - v["reduction"]) <= 2 and abs(float(row["speed"]) - 14) < 1e-9, row
    assert rows["car-b.mf4"]["class"] == "corner 2 damper", rows
