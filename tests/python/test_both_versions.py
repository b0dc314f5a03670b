"""What the car's FMI 2.0 and FMI 3.0 FMUs promise alike, each test run on
both: fmpy validates them; each archive holds its library, its
documentation and its version's symbols alone; an FMU state replays a run
bit for bit, in the instance it came from and, serialized, in another; a
call out of place or out of range is refused with a logged reason and
leaves the instance as it was; and a description from another build is
refused at instantiation. Each version's own calls are in `test_fmpy.py`
and `test_fmi3.py`."""

import pathlib
import subprocess
import sys
import zipfile

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from test_fmpy import expect_refused, exported_symbols, make_logger

H = 0.01


class Fmi2:
    """FMI 2.0 Co-Simulation as fmpy's FMU2Slave calls it."""

    version = "2.0"
    prefix = "fmi2"
    library = "binaries/linux64/suspension.so"
    # The whole FMI 2.0 API: common, Co-Simulation, Model Exchange.
    symbols = 44

    def __init__(self, path):
        self.path = path
        self.model = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.model.modelVariables}

    def instance(self, messages=None, name="car", token=None):
        s = FMU2Slave(guid=token or self.model.guid, unzipDirectory=extract(self.path),
                      modelIdentifier=self.model.coSimulation.modelIdentifier, instanceName=name)
        callbacks, s.keep_logger = make_logger(messages if messages is not None else [])
        s.instantiate(callbacks=callbacks)
        return s

    def start(self, s, stop=None):
        s.setupExperiment(startTime=0.0, stopTime=stop)
        s.enterInitializationMode()
        s.exitInitializationMode()

    def step(self, s, t, h):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def get(self, s, vrs):
        return s.getReal(vrs)

    def set(self, s, vrs, values):
        s.setReal(vrs, values)

    def save(self, s):
        return s.getFMUstate()

    def restore(self, s, state):
        s.setFMUstate(state)

    def free(self, s, state):
        s.freeFMUstate(state)

    def serialize(self, s, state):
        return s.serializeFMUstate(state)

    def deserialize(self, s, data):
        return s.deSerializeFMUstate(data)


class Fmi3(Fmi2):
    """FMI 3.0 Co-Simulation as fmpy's FMU3Slave calls it."""

    version = "3.0"
    prefix = "fmi3"
    library = "binaries/x86_64-linux/suspension.so"
    # The whole FMI 3.0 API.
    symbols = 75

    def instance(self, messages=None, name="car", token=None):
        s = FMU3Slave(guid=token or self.model.guid, unzipDirectory=extract(self.path),
                      modelIdentifier=self.model.coSimulation.modelIdentifier, instanceName=name)

        def log(env, status, category, message):
            if messages is not None:
                messages.append((status, category.decode(), message.decode()))

        s.instantiate(logMessage=log)
        return s

    def start(self, s, stop=None):
        s.enterInitializationMode(startTime=0.0, stopTime=stop)
        s.exitInitializationMode()

    def step(self, s, t, h):
        event, terminate, early, last = s.doStep(t, h)
        assert not (event or terminate or early) and last == pytest.approx(t + h)

    def get(self, s, vrs):
        return s.getFloat64(vrs)

    def set(self, s, vrs, values):
        s.setFloat64(vrs, values)

    def save(self, s):
        return s.getFMUState()

    def restore(self, s, state):
        s.setFMUState(state)

    def free(self, s, state):
        s.freeFMUState(state)

    def serialize(self, s, state):
        return s.serializeFMUState(state)

    def deserialize(self, s, data):
        return s.deserializeFMUState(data)


@pytest.fixture(scope="module", params=["2.0", "3.0"])
def api(request, fmu, fmu3):
    return Fmi2(fmu) if request.param == "2.0" else Fmi3(fmu3)


def run(api, s, t0, t1):
    """`acc_corner1` after each step of H from `t0` to `t1`."""
    out = []
    for i in range(round((t1 - t0) / H)):
        api.step(s, t0 + i * H, H)
        out.append(api.get(s, [api.vr["acc_corner1"]])[0])
    return out


def test_fmpy_validates_the_fmu(api):
    assert api.model.fmiVersion == api.version
    assert api.model.coSimulation is not None and api.model.modelExchange is not None
    assert validate_fmu(api.path) == []
    cli = subprocess.run(
        [str(pathlib.Path(sys.executable).parent / "fmpy"), "validate", api.path],
        capture_output=True,
        text=True,
    )
    assert cli.returncode == 0, cli.stdout + cli.stderr
    assert "No problems found" in cli.stdout


def test_the_archive_holds_its_library_its_documentation_and_its_symbols_alone(api, tmp_path):
    with zipfile.ZipFile(api.path) as z:
        assert {"modelDescription.xml", api.library, "documentation/index.html"} <= set(z.namelist())
        html = z.read("documentation/index.html").decode()
    assert api.model.coSimulation.modelIdentifier == "suspension"
    assert api.model.modelExchange.modelIdentifier == "suspension"
    assert f"FMI {api.version} Co-Simulation and Model Exchange" in html and api.model.guid in html
    for v in api.model.modelVariables:
        if v.name != "time":
            assert f"<code>{v.name}</code>" in html, v.name
        if v.unit:
            assert v.unit in html, v.name
    symbols = exported_symbols(api.path, api.library, tmp_path)
    assert symbols and all(s.startswith(api.prefix) for s in symbols), sorted(symbols)
    assert len(symbols) == api.symbols


def test_an_fmu_state_replays_a_run_exactly(api):
    s = api.instance()
    api.set(s, [api.vr["fault_reduction"]], [0.7])
    api.start(s)
    run(api, s, 0.0, 19.9)
    state = api.save(s)
    serialized = api.serialize(s, state)
    first = run(api, s, 19.9, 25.0)

    api.restore(s, state)
    assert run(api, s, 19.9, 25.0) == first, "a restored state replays bit for bit"
    api.free(s, state)

    other = api.instance(name="other")
    restored = api.deserialize(other, serialized)
    api.restore(other, restored)
    assert run(api, other, 19.9, 25.0) == first, "a deserialized state replays bit for bit"
    api.free(other, restored)
    for x in (s, other):
        x.terminate()
        x.freeInstance()


def test_illegal_calls_are_errors_with_a_logged_reason(api):
    messages = []
    s = api.instance(messages)
    vr = api.vr

    def refused(call, words):
        expect_refused(messages, call, words)
        assert messages[-1][:2] == (3, "logStatusError"), messages

    refused(lambda: api.step(s, 0.0, H), [f"{api.prefix}DoStep", "Instantiated"])
    api.start(s, stop=5.0)
    refused(lambda: api.set(s, [vr["k1"]], [1.0]), ["k1", "fixed"])
    refused(lambda: api.get(s, [4242]), ["unknown value reference 4242"])
    refused(lambda: api.step(s, 1.0, H), ["currentCommunicationPoint"])
    refused(lambda: api.step(s, 0.0, -H), ["communicationStepSize"])
    refused(lambda: api.step(s, 0.0, 6.0), ["stopTime"])
    refused(lambda: api.set(s, [vr["road_ext1"]], [float("nan")]), ["road_ext1", "finite"])
    refused(lambda: s.setDebugLogging(True, ["logNoSuchThing"]), ["logNoSuchThing"])
    # None of that touched the instance: it steps on.
    assert len(run(api, s, 0.0, 1.0)) == 100
    s.terminate()
    s.freeInstance()


def test_a_description_of_another_build_is_refused(api):
    messages = []
    with pytest.raises(Exception):
        api.instance(messages, token="{00000000-0000-0000-0000-000000000000}")
    word = "GUID" if api.version == "2.0" else "instantiationToken"
    assert any(word in m for _, _, m in messages), messages
