"""Shared fixtures: the bundled FMU and a reference run through fmpy."""

import os
import pathlib

import pyarrow.compute as pc
import pytest
import rerun.experimental as rrx
from fmpy import read_model_description, simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fmu():
    path = pathlib.Path(os.environ.get("SUSPENSION_FMU", ROOT / "target/fmu/suspension.fmu"))
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask bundle` first")
    return str(path)


@pytest.fixture(scope="session")
def model(fmu):
    return read_model_description(fmu)


@pytest.fixture(scope="session")
def vr(model):
    return {v.name: v.valueReference for v in model.modelVariables}


def reference_run(fmu, reduction, steps, h=0.01):
    """acc_corner1 after each step, as fmpy's CoSimulation master computes it."""
    result = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=steps * h,
        output_interval=h,
        start_values={"fault_reduction": reduction},
        output=["acc_corner1"],
    )
    return result["time"][1:], result["acc_corner1"][1:]


def blueprint_of(path, application_id):
    """The blueprint's views as (kind, name, origin), its named containers
    and the timeline it opens on, read back by rerun's own reader."""
    reader = rrx.RrdReader(path)
    (blueprint,) = reader.blueprints()
    assert blueprint.application_id == application_id
    store = reader.stream(store=blueprint).collect()
    parts = ["class_identifier", "display_name", "space_origin"]
    table = store.reader(
        index="blueprint", contents={"/view/**": [f"ViewBlueprint:{p}" for p in parts]}
    ).to_arrow_table()
    views = {}
    for name in table.column_names:
        if ":ViewBlueprint:" in name:
            entity, _, part = name.split(":", 2)
            value = next(v for v in table.column(name).to_pylist() if v)
            views.setdefault(entity, {})[part] = value[0]
    containers = store.reader(
        index="blueprint", contents={"/container/**": ["ContainerBlueprint:display_name"]}
    ).to_arrow_table()
    names = [
        next(v for v in containers.column(c).to_pylist() if v)[0]
        for c in containers.column_names
        if c.endswith("ContainerBlueprint:display_name")
    ]
    panel = store.reader(index="blueprint", contents="/time_panel").to_arrow_table()
    timeline = next(
        next(v for v in panel.column(c).to_pylist() if v)[0]
        for c in panel.column_names
        if c.endswith("TimePanelBlueprint:timeline")
    )
    return [tuple(v[p] for p in parts) for v in views.values()], names, timeline


def count_scalars(store, index, contents):
    table = store.reader(index=index, contents=contents).to_arrow_table()
    total = 0
    for name in table.column_names:
        if name.endswith(":Scalars:scalars"):
            total += pc.sum(pc.list_value_length(table.column(name))).as_py() or 0
    return total
