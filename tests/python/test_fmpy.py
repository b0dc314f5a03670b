"""The FMI 2.0 FMU as fmpy sees it: simulation with inputs, its own\nlow-level calls, logging, threads and the faults' physics. What it shares\nwith FMI 3.0 is in `test_both_versions.py`."""

import concurrent.futures
import math
import shutil
import subprocess
import time
import zipfile

import numpy as np
import pytest
from fmpy import extract, simulate_fmu
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

from conftest import reference_run


def exported_symbols(fmu, library, tmp_path):
    """The dynamic symbols the FMU's `library` defines, listed by nm."""
    if shutil.which("nm") is None:
        pytest.fail("nm (binutils) is needed to list the exported symbols")
    with zipfile.ZipFile(fmu) as z:
        z.extract(library, tmp_path)
    out = subprocess.run(
        ["nm", "-D", "--defined-only", str(tmp_path / library)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return {line.split()[-1] for line in out.splitlines() if line.strip()}


def test_simulate_with_start_values_and_an_input_signal(fmu):
    h = 0.01
    t = np.arange(0, 10 + h / 2, h)
    signal = np.zeros(len(t), dtype=[("time", np.float64), ("road_ext1", np.float64)])
    signal["time"] = t
    signal["road_ext1"] = 0.002 * np.sin(2 * np.pi * 1.3 * t)
    result = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=10,
        output_interval=h,
        start_values={"road_amplitude": 0.0, "fault_reduction": 0.3, "fault_time": 5.0},
        input=signal,
        output=["road1", "road2", "road3", "phi", "acc_corner1"],
    )
    assert len(result) == len(t)
    # The input is held over each step: the road under wheel 1 at the end of
    # a step is the input at its start; the other wheels see none of it.
    np.testing.assert_allclose(result["road1"][1:], signal["road_ext1"][:-1], atol=1e-15)
    assert np.all(result["road2"] == 0) and np.all(result["road3"] == 0)
    assert np.max(np.abs(result["phi"])) > 1e-5, "a one-sided bump rolls the car"
    assert np.max(np.abs(result["acc_corner1"])) > 0.01


def make_logger(messages):
    def log(env, name, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    callback = fmi2CallbackLoggerTYPE(log)
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = callback
    return callbacks, callback


def expect_refused(messages, call, words):
    """`call` returns fmi2Error, and what it logged names each of `words`."""
    messages.clear()
    with pytest.raises(Exception, match="status 3"):
        call()
    text = " ".join(m for _, _, m in messages)
    assert all(w in text for w in words), (words, messages)


def slave(fmu, model, name="car", guid=None):
    directory = extract(fmu)
    return FMU2Slave(
        guid=guid or model.guid,
        unzipDirectory=directory,
        modelIdentifier=model.coSimulation.modelIdentifier,
        instanceName=name,
    )


def start(s, stop=None):
    s.setupExperiment(startTime=0.0, stopTime=stop)
    s.enterInitializationMode()
    s.exitInitializationMode()


def run(s, vr, t0, t1, h=0.01):
    out = []
    for i in range(round((t1 - t0) / h)):
        s.doStep(currentCommunicationPoint=t0 + i * h, communicationStepSize=h)
        out.append(s.getReal([vr["acc_corner1"]])[0])
    return out


def test_fmi2s_own_calls_are_refused_with_a_logged_reason(fmu, model, vr):
    """The refusals FMI 3.0 shares are in `test_both_versions.py`."""
    messages = []
    callbacks, keep = make_logger(messages)
    s = slave(fmu, model)
    s.instantiate(callbacks=callbacks)

    def refused(call, words):
        expect_refused(messages, call, words)
        assert messages[-1][0] == 3 and messages[-1][1] == "logStatusError"

    # A false in the first byte of an int whose other bytes are garbage, as
    # fmusim passes one: not read as true.
    refused(lambda: s.setBoolean([vr["start_on_road"]], [-1443529216]),
            ["start_on_road = -1443529216", "0 (false) or 1 (true)"])
    start(s, stop=5.0)
    refused(lambda: s.getString([vr["k1"]]), ["fmi2GetString", f"value reference {vr['k1']} is Real, not String"])
    refused(lambda: s.setString([vr["fault_corner"]], ["x"]), ["is Integer, not String"])
    refused(lambda: s.getString([4242]), ["unknown value reference 4242"])
    assert len(run(s, vr, 0.0, 1.0)) == 100
    s.terminate()
    s.freeInstance()
    del keep


def test_no_call_runs_without_end_or_returns_ok_without_progress(fmu, model, vr):
    messages = []
    callbacks, keep = make_logger(messages)

    def refused(call, words):
        messages.clear()
        began = time.monotonic()
        with pytest.raises(Exception, match="status 3"):
            call()
        assert time.monotonic() - began < 1.0, "refused at once"
        text = " ".join(m for _, _, m in messages)
        assert all(w in text for w in words), (words, messages)

    s = slave(fmu, model)
    s.instantiate(callbacks=callbacks)
    refused(lambda: s.setReal([vr["solver_step"]], [1e-12]), ["solver_step"])
    start(s)
    refused(lambda: s.doStep(0.0, 1e308), ["more than one call takes"])
    refused(lambda: s.doStep(0.0, 5e-324), ["cannot advance time"])
    s.doStep(0.0, 0.01)
    s.terminate()
    s.freeInstance()
    for start_time in (1e16, 1e13):
        s = slave(fmu, model, f"start{start_time}")
        s.instantiate(callbacks=callbacks)
        s.setupExperiment(startTime=start_time)
        s.enterInitializationMode()
        refused(s.exitInitializationMode, ["startTime", "cannot resolve"])
        s.freeInstance()
    for start_time in (1e308, -1e308):
        # Where the road's outputs would already be NaN, before any step.
        s = slave(fmu, model, f"start{start_time}")
        s.instantiate(callbacks=callbacks)
        s.setupExperiment(startTime=start_time)
        refused(s.enterInitializationMode, ["startTime", "makes the output"])
        s.freeInstance()
    del keep


def test_debug_logging_reports_events_by_category(fmu, model, vr):
    messages = []
    callbacks, keep = make_logger(messages)
    s = slave(fmu, model)
    s.instantiate(callbacks=callbacks, loggingOn=False)
    s.setDebugLogging(True, ["logEvents"])
    s.setReal([vr["fault_reduction"], vr["fault_time"]], [0.5, 0.5])
    start(s)
    run(s, vr, 0.0, 1.0)
    assert [c for _, c, _ in messages] == ["logEvents"], messages
    assert "t = 0.5 s" in messages[0][2]
    s.terminate()
    s.freeInstance()
    del keep


def test_instances_on_threads_match_sequential_runs(fmu):
    reductions = [0.1, 0.4, 0.7, 1.0]
    sequential = [reference_run(fmu, r, 2500)[1] for r in reductions]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(lambda r: reference_run(fmu, r, 2500)[1], reductions))
    for a, b in zip(sequential, parallel):
        assert np.array_equal(a, b)
    assert not np.array_equal(sequential[0], sequential[-1])


def test_a_damper_fault_weakens_that_corners_damping(fmu):
    def wheel_rms(**start):
        result = simulate_fmu(
            fmu,
            stop_time=20.0,
            output_interval=0.01,
            start_values={"road_class": 3, "fault_time": 0.0, **start},
            output=["acc_wheel1", "acc_wheel2"],
        )
        return [float(np.sqrt(np.mean(result[n][500:] ** 2))) for n in ("acc_wheel1", "acc_wheel2")]

    healthy = wheel_rms()
    damper = wheel_rms(fault_component=2, fault_reduction=0.8)
    spring = wheel_rms(fault_component=1, fault_reduction=0.8)
    # Less damping lets the front-left wheel hop more; the others barely change.
    assert damper[0] > 1.2 * healthy[0], (damper, healthy)
    assert abs(damper[1] / healthy[1] - 1) < 0.05, (damper, healthy)
    assert abs(spring[0] / healthy[0] - 1) < 0.1 < abs(damper[0] / healthy[0] - 1)
    with pytest.raises(Exception):
        simulate_fmu(fmu, stop_time=1.0, start_values={"fault_component": 4})


def hop_frequency(time, road, wheel):
    """The frequency (Hz) at which the wheel moves most against the road
    that drives it: the peak of the H1 transmissibility |P_rw / P_rr|."""
    from scipy.signal import csd, welch

    fs = 1.0 / (time[1] - time[0])
    f, p_rr = welch(road, fs=fs, nperseg=1024)
    _, p_rw = csd(road, wheel, fs=fs, nperseg=1024)
    gain = np.abs(p_rw / p_rr)
    # Within the rough road's band (0.11-28 Hz at 10 m/s).
    band = (f > 3.0) & (f < 25.0)
    return float(f[band][np.argmax(gain[band])])


def test_a_tyre_fault_lowers_that_wheels_hop_mode(fmu):
    def hops(**start):
        result = simulate_fmu(
            fmu,
            stop_time=120.0,
            output_interval=0.01,
            start_values={"road_class": 3, "road_amplitude": 0.0, "fault_time": 0.0, **start},
            output=["road1", "road2", "y1", "y2"],
        )
        t = result["time"]
        return [hop_frequency(t, result[f"road{i}"], result[f"y{i}"]) for i in (1, 2)]

    # The wheel hops on spring and tyre in parallel, at sqrt((k + kt) / m) / 2 pi
    # undamped (16.4 Hz); its damper puts the peak about a tenth lower.
    k, kt, m = 15000.0, 250000.0, 25.0
    nominal = math.sqrt((k + kt) / m) / (2 * math.pi)
    healthy = hops()
    punctured = hops(fault_component=3, fault_reduction=0.5)
    assert all(0.8 < f / nominal < 1.0 for f in healthy), (healthy, nominal)
    # Half the tyre's stiffness: the hop falls by sqrt((k + kt / 2) / (k + kt)).
    expected = math.sqrt((k + 0.5 * kt) / (k + kt))
    assert abs(punctured[0] / healthy[0] / expected - 1) < 0.05, (punctured, healthy, expected)
    assert punctured[1] == healthy[1], (punctured, healthy)


def test_a_speed_ramp_meets_the_road_of_a_constant_speed_at_the_same_distance(fmu, model, vr):
    """V is an input: the road is read at the distance travelled."""
    roads = [vr[f"road{i}"] for i in range(1, 5)]
    rough = {"road_class": 3, "road_seed": 11}
    ramp, constant = slave(fmu, model, "ramp"), slave(fmu, model, "constant")
    for s in (ramp, constant):
        s.instantiate()
        s.setInteger([vr["road_class"], vr["road_seed"]], [rough["road_class"], rough["road_seed"]])
        start(s)
    h, distance, t_constant = 0.01, 0.0, 0.0
    for n in range(6000):
        speed = 8.0 + 17.0 * n / 6000
        ramp.setReal([vr["V"]], [speed])
        ramp.doStep(currentCommunicationPoint=n * h, communicationStepSize=h)
        distance += speed * h
        # The constant-speed car (10 m/s) steps to where the ramp is.
        step = distance / 10.0 - t_constant
        constant.doStep(currentCommunicationPoint=t_constant, communicationStepSize=step)
        t_constant += step
        if n % 50 == 0 or n == 5999:
            a, b = ramp.getReal(roads), constant.getReal(roads)
            assert np.allclose(a, b, rtol=0, atol=1e-9), (n, distance, a, b)
    assert abs(distance - 990.0) < 1.0
    for s in (ramp, constant):
        s.terminate()
        s.freeInstance()
