"""The SSP systems of `systems/` (built into target/systems by `cargo xtask
bundle`): each SystemStructure.ssd is valid SSP 1.0, and four masters run
each archive and agree: libcosim (from the .ssp itself), fmpy (FMU2Slave
instances wired as fmpy.ssp reads the .ssd), ecos (connections made by
name) and the project's own Rust master (`diagnostics system`)."""

import os
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from ecospy import EcosSimulation, EcosSimulationStructure
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import read_ssd, validate_tree
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from lxml import etree

ROOT = pathlib.Path(__file__).resolve().parents[2]
STEP = 0.01
STEPS = 500  # 5 s
# What each master records after every step. In the closed loop the
# controller's forces follow their inputs without delay, and so does the
# seat acceleration follow the forces: see FEEDTHROUGH.
CHANNELS = {
    "passive": ["road.road3", "car.acc_seat", "car.vel_corner1", "car.defl_rate3"],
    "closed-loop": [
        "road.road3",
        "car.vel_corner1",
        "car.defl_rate3",
        "car.acc_seat",
        "controller.f1",
        "controller.f3",
    ],
}
FEEDTHROUGH = {"closed-loop": ["controller.f1", "controller.f3"]}
# ecos reads an output after it has passed the step's outputs on to the
# inputs, one connection after another; the others read it before. Its
# forces are then the others' of the next step, and its seat acceleration
# mixes this step's forces with this step's state, which no other master
# reports: it is left out of the comparison with ecos.
NOT_IN_ECOS = {"closed-loop": ["car.acc_seat"]}


@pytest.fixture(scope="session")
def systems(fmu):
    folder = pathlib.Path(fmu).parent.parent / "systems"
    archives = {name: folder / f"{name}.ssp" for name in CHANNELS}
    for path in archives.values():
        if not path.exists():
            pytest.fail(f"{path} is missing: run `cargo xtask bundle` first")
    return archives


@pytest.mark.parametrize("name", list(CHANNELS))
def test_each_system_is_valid_ssp_1_0(name):
    ssd = ROOT / "systems" / name / "SystemStructure.ssd"
    validate_tree(etree.parse(str(ssd)).getroot(), "SystemStructureDescription.xsd")
    # The schema check is real: a connection without its end is refused.
    broken = ssd.read_text().replace('endConnector="road_ext1"', "", 1)
    with pytest.raises(Exception, match="endConnector"):
        validate_tree(etree.fromstring(broken.encode()), "SystemStructureDescription.xsd")


def parameters(component):
    """The inline parameter values an SSD binds to a component, typed."""
    values = {}
    for binding in component.parameterBindings:
        for parameter_set in binding.parameterValues:
            for p in parameter_set.parameters:
                if p.type == "Real":
                    values[p.name] = float(p.value)
                elif p.type == "Integer":
                    values[p.name] = int(p.value)
                elif p.type == "Boolean":
                    values[p.name] = p.value in ("true", "1")
                else:
                    raise ValueError(f"{component.name}.{p.name} is {p.type}")
    return values


def run_libcosim(ssp, channels):
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=round(STEP * 1e9))
    index = {info.name.decode(): info.index for info in execution.slave_infos()}
    refs = {
        name: {v.name.decode(): v.reference for v in execution.slave_variables(i)}
        for name, i in index.items()
    }
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    rows = []
    for _ in range(STEPS):
        assert execution.step()
        row = []
        for channel in channels:
            component, variable = channel.split(".", 1)
            i = index[component]
            row.append(observer.last_real_values(i, [refs[component][variable]])[0])
        rows.append(row)
    return np.array(rows)


def run_fmpy(ssp, channels, tmp_path):
    """fmpy's FMU2Slave instances wired as the .ssd says. fmpy.ssp reads the
    file, but its simulate_ssp neither applies the SSD's parameter values
    nor passes the outputs of initialization on before the first step."""
    ssd = read_ssd(str(ssp))
    unpacked = tmp_path / "fmpy"
    zipfile.ZipFile(ssp).extractall(unpacked)
    slaves, variables = {}, {}
    for component in ssd.system.elements:
        path = str(unpacked / component.source)
        description = read_model_description(path)
        variables[component.name] = {v.name: v for v in description.modelVariables}
        slave = FMU2Slave(
            guid=description.guid,
            unzipDirectory=extract(path),
            modelIdentifier=description.coSimulation.modelIdentifier,
            instanceName=component.name,
        )
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        for name, value in parameters(component).items():
            vr = [variables[component.name][name].valueReference]
            if isinstance(value, bool):
                slave.setBoolean(vr, [value])
            elif isinstance(value, int):
                slave.setInteger(vr, [value])
            else:
                slave.setReal(vr, [value])
        slave.enterInitializationMode()
        slaves[component.name] = slave

    def vr(component, name):
        return [variables[component][name].valueReference]

    def transfer():
        values = [
            slaves[c.startElement].getReal(vr(c.startElement, c.startConnector))
            for c in ssd.system.connections
        ]
        for c, value in zip(ssd.system.connections, values):
            slaves[c.endElement].setReal(vr(c.endElement, c.endConnector), value)

    # The outputs of initialization go on before it ends, twice round the
    # loop of the closed-loop system, as libcosim and ecos pass them.
    transfer()
    transfer()
    for slave in slaves.values():
        slave.exitInitializationMode()
    transfer()
    rows = []
    for k in range(STEPS):
        for slave in slaves.values():
            slave.doStep(currentCommunicationPoint=k * STEP, communicationStepSize=STEP)
        rows.append(
            [slaves[c.split(".")[0]].getReal(vr(*c.split(".", 1)))[0] for c in channels]
        )
        transfer()
    for slave in slaves.values():
        slave.terminate()
        slave.freeInstance()
    return np.array(rows)


def run_ecos(ssp, channels, tmp_path):
    ssd = read_ssd(str(ssp))
    unpacked = tmp_path / "ecos"
    zipfile.ZipFile(ssp).extractall(unpacked)
    structure = EcosSimulationStructure()
    values = {}
    for component in ssd.system.elements:
        structure.add_model(component.name, str(unpacked / component.source))
        for name, value in parameters(component).items():
            values[f"{component.name}::{name}"] = value
    for c in ssd.system.connections:
        structure.make_real_connection(
            f"{c.startElement}::{c.startConnector}", f"{c.endElement}::{c.endConnector}"
        )
    structure.add_parameter_set("ssd", values)
    rows = []
    with EcosSimulation(structure=structure, step_size=STEP) as sim:
        sim.init(parameter_set="ssd")
        for _ in range(STEPS):
            sim.step()
            rows.append([sim.get_real(c.replace(".", "::", 1)) for c in channels])
        sim.terminate()
    return np.array(rows)


def run_rust(ssp, channels, tmp_path):
    out = tmp_path / "rust.csv"
    command = [os.environ.get("DIAGNOSTICS", str(ROOT / "target/debug/diagnostics")), "system"]
    command += ["--ssp", str(ssp), "--stop-time", str(STEPS * STEP), "--out", str(out)]
    for c in channels:
        command += ["--channel", c]
    subprocess.run(command, check=True, capture_output=True, text=True)
    table = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    return np.column_stack([table[c] for c in channels])[1:]


AS_FILED = '<ssv:Parameter name="road_built_in"><ssv:Boolean value="false"/></ssv:Parameter>'
DROPPED = AS_FILED + '<ssv:Parameter name="start_on_road"><ssv:Boolean value="false"/></ssv:Parameter>'


def dropping_the_car(ssp, folder):
    """A copy of the archive whose car starts dropped onto the road, every
    state zero, rather than at rest on the road FMU's road as filed (which
    it finds only if its master passes the road's outputs on in
    initialization mode)."""
    copy = folder / ssp.name
    with zipfile.ZipFile(ssp) as source, zipfile.ZipFile(copy, "w") as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "SystemStructure.ssd":
                text = data.decode()
                assert text.count(AS_FILED) == 1
                data = text.replace(AS_FILED, DROPPED).encode()
            target.writestr(item, data)
    return copy


@pytest.mark.parametrize("start", ["on the road", "dropped"])
@pytest.mark.parametrize("name", list(CHANNELS))
def test_four_masters_run_the_system_alike(systems, name, start, tmp_path):
    ssp, channels = systems[name], CHANNELS[name]
    if start == "dropped":
        on_the_road = run_fmpy(ssp, channels, tmp_path / "on-the-road")
        ssp = dropping_the_car(ssp, tmp_path)
    runs = {
        "libcosim": run_libcosim(ssp, channels),
        "fmpy": run_fmpy(ssp, channels, tmp_path),
        "ecos": run_ecos(ssp, channels, tmp_path),
        "rust": run_rust(ssp, channels, tmp_path),
    }
    reference = runs["fmpy"]
    assert reference.shape == (STEPS, len(channels))
    if start == "dropped":
        assert np.max(np.abs(reference[0] - on_the_road[0])) > 1e-3, "the start is another"
    # The road is rough and the car moves: a trace that stood still would
    # agree trivially.
    assert np.all(np.std(reference, axis=0) > 0)
    scale = np.max(np.abs(reference), axis=0).max()
    feedthrough = [channels.index(c) for c in FEEDTHROUGH.get(name, [])]
    for master, values in runs.items():
        expected = reference
        if master == "ecos":
            # A feedthrough output of ecos at step k is the others' at k + 1.
            values = values.copy()
            values[1:, feedthrough] = values[:-1, feedthrough]
            values[0, feedthrough] = reference[0, feedthrough]
            kept = [i for i, c in enumerate(channels) if c not in NOT_IN_ECOS.get(name, [])]
            values, expected = values[:, kept], reference[:, kept]
        # Masters keep time differently (libcosim in integer nanoseconds,
        # the others as k * step or a running sum): only that rounding, about
        # 1e-16 s at each instant, may differ.
        np.testing.assert_allclose(values, expected, rtol=0, atol=1e-9 * scale, err_msg=master)


def test_the_controller_changes_the_ride(systems, tmp_path):
    channels = ["car.vel_corner1"]
    passive = run_rust(systems["passive"], channels, tmp_path)
    closed = run_rust(systems["closed-loop"], channels, tmp_path)
    # Skyhook damping of the body: its velocity is smaller.
    assert np.std(closed) < 0.8 * np.std(passive)
