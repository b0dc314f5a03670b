"""The FMUs in fmusim, the C simulator of the Modelica Reference FMUs
(written by the FMI standard's maintainers, and a reader of FMI 3.0, which
FMUComplianceChecker is not): the car's FMI 2.0 and FMI 3.0 files in
Co-Simulation and in Model Exchange under its CVODE, and the tool chain's
road and controller.

fmusim is on no package registry, so CI cannot have it: these tests are
skipped unless FMUSIM names a build of it (`tests/fmusim/build.sh`)."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.simulation import apply_start_values
from fmpy.util import write_csv

from test_diagnostics import diagnose
from test_fmpy import slave
from test_model_exchange import RUNS, TOLERANCE, assert_agree, on_the_grid

FMUSIM = os.environ.get("FMUSIM")
pytestmark = pytest.mark.skipif(not FMUSIM, reason="FMUSIM is not set: fmusim is built by hand")
H = 0.01
VERSIONS = ["fmi2", "fmi3"]


@pytest.fixture(params=VERSIONS)
def car(request, fmu, fmu3):
    return {"fmi2": fmu, "fmi3": fmu3}[request.param]


def fmusim_run(fmu, start, path, interface, stop=40.0):
    """fmusim run on `fmu` from `start`: its exit status and its log."""
    args = [FMUSIM, "--interface-type", interface, "--stop-time", str(stop),
            "--output-interval", str(H), "--output-file", str(path)]
    if interface == "me":
        args += ["--solver", "cvode", "--tolerance", str(TOLERANCE)]
    for name, value in start.items():
        args += ["--start-value", name, str(value).lower()]
    run = subprocess.run([*args, fmu], capture_output=True, text=True)
    return run.returncode, run.stdout + run.stderr


def fmusim(fmu, start, path, interface, stop=40.0):
    """fmusim's run of `fmu` from `start`: the CSV's header and rows. fmusim
    first validates the model description against the standard's XSD and
    its own rules, so its log must hold neither an error nor a warning."""
    status, log = fmusim_run(fmu, start, path, interface, stop)
    assert status == 0, log
    assert "[Error]" not in log and "[Warning]" not in log, log
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def as_array(header, rows):
    return np.rec.fromarrays(np.array(rows, dtype=float).T, names=header)


def printed(values):
    return ["%.16g" % v for v in values]


def constant_steps(fmu, model, start, outputs):
    """The FMI 2.0 file through fmpy's FMU2Slave, stepping exactly `H` from
    each n·H, as fmusim's FMI 2.0 loop does; `outputs` at every point."""
    s = slave(fmu, model)
    s.instantiate()
    assert apply_start_values(s, model, start) == {}, "every start value set"
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    variables = {v.name: v.valueReference for v in model.modelVariables}
    vrs = [variables[name] for name in outputs]
    rows = [[0.0, *s.getReal(vrs)]]
    for n in range(4000):
        s.doStep(currentCommunicationPoint=n * H, communicationStepSize=H)
        rows.append([(n + 1) * H, *s.getReal(vrs)])
    s.terminate()
    s.freeInstance()
    return np.array(rows).T


# fmusim parses a Boolean start value into the first byte of a buffer the size
# of an fmi2Boolean, an int, and leaves its other bytes as realloc left them
# (FMIUtil.c, FMIParseValues, b20ed8c), so an FMI 2.0 file gets a false as an
# int whose first byte is 0 and whose others change from run to run
# (-1443529216 once), which C would read as true. FMI 3.0's fmi3Boolean is
# one byte, and gets it right.
def garbled_in_fmi2(name):
    return any(v is False for v in RUNS[name].values())


def test_fmusims_garbled_fmi2_boolean_is_refused_not_read_as_true(fmu, tmp_path):
    status, log = fmusim_run(fmu, {"start_on_road": False}, tmp_path / "cs.csv", "cs", stop=0.01)
    assert status != 0, log
    assert "start_on_road = " in log and "a Boolean is 0 (false) or 1 (true)" in log, log


@pytest.mark.parametrize("name", RUNS)
def test_fmusim_co_simulation_prints_fmpys_run_making_the_same_calls(fmu, fmu3, model, tmp_path, name):
    """fmusim prints 16 significant digits. Its FMI 2.0 loop steps exactly
    the output interval from each n·h; its FMI 3.0 loop steps from n·h to
    (n + 1)·h, as fmpy's `simulate_fmu` does. Each file's run must read as
    the FMI 2.0 file's run through fmpy making the same calls, every output
    of every row (the two step sequences differ in their last bits, and so
    do the runs, by 1.2e-10 of an output's r.m.s. at most)."""
    header3, rows3 = fmusim(fmu3, RUNS[name], tmp_path / "cs3.csv", "cs")
    assert len(rows3) == 4001 and header3[0] == "time" and len(header3) > 30
    if not garbled_in_fmi2(name):
        header, rows = fmusim(fmu, RUNS[name], tmp_path / "cs2.csv", "cs")
        assert header == header3 and len(rows) == 4001
        for j, column in enumerate(constant_steps(fmu, model, RUNS[name], header[1:])):
            assert [row[j] for row in rows] == printed(column), ("FMI 2.0", header[j])
    ours = simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=40.0, output_interval=H,
                        start_values=RUNS[name], output=header3[1:])
    for j, column in enumerate(header3):
        assert [row[j] for row in rows3] == printed(ours[column]), ("FMI 3.0", column)


# fmusim restarts CVODE after an event only when the FMU says its states
# jumped (or their nominals changed); this car's states never jump. CVODE
# steps past an output point and interpolates back, so after an event it goes
# on along the old right-hand side for the rest of its internal step. Where
# the car is at rest before the event (the step run's 10 s), that step is
# seconds long; on the sine road it is short, and the fault at 20 s still
# shows. Up to the first event these runs agree as the others do.
FIRST_EVENT = {"sine, corner 1 spring": 20.0, "step": 10.0}
STALE_AFTER_AN_EVENT = pytest.mark.xfail(
    strict=True, reason="fmusim does not restart CVODE after an event whose states do not jump")


def model_exchange_against_co_simulation(fmu, car, tmp_path, name):
    header, rows = fmusim(car, RUNS[name], tmp_path / "me.csv", "me")
    me = on_the_grid(as_array(header, rows), H)
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=40.0, output_interval=H,
                      start_values=RUNS[name], output=header[1:])
    assert len(me) == len(cs) == 4001
    return cs, me


@pytest.mark.parametrize("name", [
    pytest.param(name, marks=STALE_AFTER_AN_EVENT) if name in FIRST_EVENT else name for name in RUNS])
def test_fmusim_model_exchange_agrees_with_the_fmi2_co_simulation_run(fmu, car, tmp_path, name):
    """Within the tolerance Model Exchange keeps against the FMU's own step,
    as under fmpy's CVODE."""
    if car == fmu and garbled_in_fmi2(name):
        pytest.skip("fmusim garbles an FMI 2.0 Boolean start value")
    assert_agree(*model_exchange_against_co_simulation(fmu, car, tmp_path, name), f"fmusim ME, {name}")


@pytest.mark.parametrize("name", FIRST_EVENT)
def test_fmusim_model_exchange_agrees_up_to_the_first_event(fmu, car, tmp_path, name):
    cs, me = model_exchange_against_co_simulation(fmu, car, tmp_path, name)
    before = cs["time"] < FIRST_EVENT[name]
    assert_agree(cs[before], me[before], f"fmusim ME before {FIRST_EVENT[name]} s, {name}")


@pytest.mark.parametrize("start, want", [({"fault_reduction": 0.2}, "Good"), ({"fault_reduction": 0.7}, "Fail")])
def test_fmusims_files_as_written_get_the_fmi2_co_simulation_runs_verdict(
        fmu, car, paper_dir, tmp_path, start, want):
    """fmusim's ME file writes the fault's instant twice; `diagnose` reads
    the files as they are."""
    cs2 = tmp_path / "cs2.csv"
    write_csv(str(cs2), simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=40.0, output_interval=H,
                                     start_values=start, output=["acc_corner1"]))
    verdicts = [diagnose(cs2, paper_dir / "model.json")]
    for interface in ["cs", "me"]:
        path = tmp_path / f"{interface}.csv"
        _, rows = fmusim(car, start, path, interface)
        if interface == "me":
            assert len(rows) > 4001, "the fault's instant twice"
        verdicts.append(diagnose(path, paper_dir / "model.json"))
    found = [(v["class"], v["unknown_pattern"]) for v in verdicts]
    assert found[0] == (want, False), found
    assert len(set(found)) == 1, found


@pytest.mark.parametrize("name", ["road", "controller"])
def test_fmusim_runs_the_tool_chains_road_and_controller(fmu, tmp_path, name):
    """Their descriptions pass fmusim's checks, their CS runs end well, and
    every output is fmpy's run's within 1e-9 (the two step sequences
    differ in their last bits)."""
    path = str(pathlib.Path(fmu).with_name(f"{name}.fmu"))
    header, rows = fmusim(path, {}, tmp_path / "cs.csv", "cs", stop=10.0)
    assert len(rows) == 1001 and header[0] == "time" and len(header) > 1
    ours = simulate_fmu(path, fmi_type="CoSimulation", stop_time=10.0, output_interval=H, output=header[1:])
    for j, column in enumerate(header[1:], start=1):
        theirs = np.array([float(row[j]) for row in rows])
        np.testing.assert_allclose(theirs, ours[column], rtol=1e-9, atol=1e-12, err_msg=column)
