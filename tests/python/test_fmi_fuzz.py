"""Random FMI call sequences through fmpy's low-level API, FMI 2.0 and 3.0,
Co-Simulation and Model Exchange, bounded and seeded: no call may crash or
take a second, every OK leaves only finite outputs, and every refusal
changes nothing that can be read back."""

import ctypes
import math
import random
import time
from types import SimpleNamespace

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave, fmi3Boolean, fmi3ValueReference

SEQUENCES = 200
CALLS = 80

# The same calls under each version's names. FMI 3 sets up the experiment
# as it enters initialization.
API = {
    "2.0": SimpleNamespace(
        slave=FMU2Slave, model=FMU2Model, real="Real", integer="Integer",
        get_real="getReal", set_real="setReal", get_integer="getInteger",
        set_integer="setInteger", get_state="getFMUstate", set_state="setFMUstate",
        serialize="serializeFMUstate", deserialize="deSerializeFMUstate",
        discrete="newDiscreteStates", derivatives="getDerivatives"),
    "3.0": SimpleNamespace(
        slave=FMU3Slave, model=FMU3Model, real="Float64", integer="Int32",
        get_real="getFloat64", set_real="setFloat64", get_integer="getInt32",
        set_integer="setInt32", get_state="getFMUState", set_state="setFMUState",
        serialize="serializeFMUState", deserialize="deserializeFMUState",
        discrete="updateDiscreteStates", derivatives="getContinuousStateDerivatives"),
}

# Values a hostile caller tries, beside ordinary ones.
NASTY = [0.0, -0.0, 1e-324, 5e-324, 1e-12, -1.0, 1.0, 1e13, 1e16, 1e308, -1e308,
         math.inf, -math.inf, math.nan]


def value(rng, variable):
    if rng.random() < 0.5:
        return rng.choice(NASTY)
    low = float(variable.min) if variable.min is not None else -10.0
    high = float(variable.max) if variable.max is not None else 10.0
    return rng.uniform(max(low, -1e3), min(high, 1e3))


def snapshot(api, s, reals, integers, booleans):
    """Every variable's value, or None where the instance reads none."""
    try:
        return (getattr(s, api.get_real)(reals), getattr(s, api.get_integer)(integers),
                s.getBoolean(booleans))
    except Exception:
        return None


def set_boolean(version, s, vr, n):
    """Sets Boolean `vr` to the C value `n`: an int in FMI 2.0, a byte in
    3.0, passed as it is, not as fmpy would make it 0 or 1 first."""
    if version == "2.0":
        return s.setBoolean([vr], [n])
    byte = ctypes.cast((ctypes.c_uint8 * 1)(n), ctypes.POINTER(fmi3Boolean))
    return s.fmi3SetBoolean(s.component, (fmi3ValueReference * 1)(vr), 1, byte, 1)


def exchange_call(api, rng, s, kind, nx, time_now):
    """A Model Exchange call of `kind`, and the time it sets if it is OK."""
    if kind == "setTime":
        t = rng.choice([time_now + 0.01, time_now + 0.01, time_now + 1.0, time_now - 1.0,
                        1e308, math.inf, math.nan])
        return (lambda: s.setTime(t)), t
    if kind == "setStates":
        n = rng.choice([nx, nx, nx, 3])
        x = np.array([rng.choice(NASTY) if rng.random() < 0.2 else rng.uniform(-0.1, 0.1)
                      for _ in range(n)])
        pointer = x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        return (lambda: s.setContinuousStates(pointer, n)), time_now
    if kind == "derivatives":
        dx = np.zeros(nx)
        pointer = dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        return (lambda: getattr(s, api.derivatives)(pointer, nx)), time_now
    calls = {"eventMode": s.enterEventMode, "newDiscreteStates": getattr(s, api.discrete),
             "continuousTime": s.enterContinuousTimeMode,
             "completed": s.completedIntegratorStep}
    return calls[kind], time_now


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
def test_random_call_sequences_keep_the_fmi_promises(fmu, fmu3, interface, version):
    path = fmu if version == "2.0" else fmu3
    api = API[version]
    model = read_model_description(path)
    assert model.fmiVersion == version
    directory = extract(path)
    exchange = interface == "ModelExchange"
    nx = len(model.derivatives)
    variables = model.modelVariables
    reals = [v for v in variables if v.type == api.real and v.causality != "independent"]
    settable = [v for v in reals if v.causality in ("parameter", "input")]
    integers = [v for v in variables if v.type == api.integer]
    booleans = [v.valueReference for v in variables if v.type == "Boolean"]
    # Beside false and true, what a garbled buffer holds.
    c_booleans = [0, 0, 1, 1, 2, 255] + ([-1, -1443529216] if version == "2.0" else [])
    outputs = [v.valueReference for v in reals if v.causality == "output"]
    real_vrs = [v.valueReference for v in reals]
    integer_vrs = [v.valueReference for v in integers]
    rng = random.Random(2026)
    calls = oks = refusals = 0
    ok_kinds = set()
    setup = ["setup"] if version == "2.0" else []
    for sequence in range(SEQUENCES):
        made = api.model if exchange else api.slave
        s = made(guid=model.guid, unzipDirectory=directory,
                 modelIdentifier=model.coSimulation.modelIdentifier,
                 instanceName=f"fuzz{sequence}")
        s.instantiate()
        time_now = 0.0
        states = []
        for _ in range(CALLS):
            own = (["eventMode", "newDiscreteStates", "continuousTime", "setTime", "setTime",
                    "setStates", "setStates", "derivatives", "completed"]
                   if exchange else ["step", "step", "step"])
            kind = rng.choice(["setReal", "setInteger", "setBoolean", "enter", "exit", "getState",
                               "setState", "serialize", "reset", "terminate"] + setup + own)
            t = time_now
            if kind in own and exchange:
                call, t = exchange_call(api, rng, s, kind, nx, time_now)
            elif kind == "setReal":
                v = rng.choice(settable)
                call = lambda v=v: getattr(s, api.set_real)([v.valueReference], [value(rng, v)])
            elif kind == "setInteger":
                v = rng.choice(integers)
                n = rng.choice([-(2**31), -1, 0, 1, 2, 3, 4, 5, 8, 9, 2**31 - 1])
                call = lambda v=v, n=n: getattr(s, api.set_integer)([v.valueReference], [n])
            elif kind == "setBoolean":
                vr, n = rng.choice(booleans), rng.choice(c_booleans)
                call = lambda vr=vr, n=n: set_boolean(version, s, vr, n)
            elif kind in ("setup", "enter") and (kind == "setup" or version == "3.0"):
                t0 = rng.choice([0.0, 0.0, 1.0, 1e13, -1.0, 1e308, math.nan])
                stop = rng.choice([None, 5.0, 50.0, -1.0, math.inf])
                if version == "2.0":
                    call = lambda t0=t0, stop=stop: s.setupExperiment(startTime=t0, stopTime=stop)
                else:
                    call = lambda t0=t0, stop=stop: s.enterInitializationMode(
                        startTime=t0, stopTime=stop)
            elif kind == "enter":
                call = s.enterInitializationMode
            elif kind == "exit":
                call = s.exitInitializationMode
            elif kind == "step":
                h = rng.choice([0.01, 0.01, 0.1, 1.0, 1e4, 1e308, 5e-324, -0.01, 0.0, math.nan])
                t = time_now if rng.random() < 0.8 else rng.choice([time_now + 1.0, -1.0])
                call = lambda t=t, h=h: s.doStep(currentCommunicationPoint=t,
                                                 communicationStepSize=h)
            elif kind == "getState":
                call = lambda t=time_now: states.append((getattr(s, api.get_state)(), t))
            elif kind == "setState":
                if not states:
                    continue
                state, state_time = rng.choice(states)
                call = lambda state=state: getattr(s, api.set_state)(state)
            elif kind == "serialize":
                call = lambda: getattr(s, api.deserialize)(
                    getattr(s, api.serialize)(getattr(s, api.get_state)()))
            elif kind == "reset":
                call = s.reset
            else:
                call = s.terminate
            before = snapshot(api, s, real_vrs, integer_vrs, booleans)
            began = time.monotonic()
            try:
                call()
                ok = True
            except Exception:
                ok = False
            took = time.monotonic() - began
            calls += 1
            assert took < 1.0, f"{kind} took {took:.2f} s"
            if ok:
                oks += 1
                ok_kinds.add(kind)
                if kind == "step":
                    time_now += h
                elif kind == "setTime":
                    time_now = t
                elif kind == "setup" or (kind == "enter" and version == "3.0"):
                    time_now = t0
                elif kind == "reset":
                    time_now = 0.0
                elif kind == "setState":
                    time_now = state_time
                read = snapshot(api, s, outputs, [], [])
                if read is not None:
                    bad = [x for x in read[0] if not math.isfinite(x)]
                    assert not bad, f"{kind} returned OK with outputs {bad}"
            else:
                refusals += 1
                after = snapshot(api, s, real_vrs, integer_vrs, booleans)
                if before is not None and after is not None:
                    same = all(a == b or (a != a and b != b) for a, b in zip(before[0], after[0]))
                    assert same and before[1:] == after[1:], f"a refused {kind} changed values"
        s.freeInstance()
    print(f"{calls} calls: {oks} OK, {refusals} refused")
    # The sequences reach every state in which a kind of call is allowed.
    kinds = {"setReal", "setInteger", "setBoolean", "enter", "exit", "getState", "setState",
             "serialize", "reset", "terminate"} | set(setup) | set(own)
    assert ok_kinds == kinds, kinds - ok_kinds
    assert calls > 0.9 * SEQUENCES * CALLS and oks > 0 and refusals > 0, (calls, oks, refusals)
