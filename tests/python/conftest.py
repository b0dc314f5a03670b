"""Shared fixtures: the bundled FMU, a reference run through fmpy, and the
paper run, a small field study and a short tool-chain study by the CLI."""

import json
import os
import pathlib
import subprocess

import pyarrow.compute as pc
import pytest
import rerun.experimental as rrx
from fmpy import read_model_description, simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
BINARY = os.environ.get("DIAGNOSTICS", str(ROOT / "target/debug/diagnostics"))
FIELD_PLAN = ROOT / "tests/data/field-small.toml"


@pytest.fixture(scope="session")
def fmu():
    path = pathlib.Path(os.environ.get("SUSPENSION_FMU", ROOT / "target/fmu/suspension.fmu"))
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask bundle` first")
    return str(path)


@pytest.fixture(scope="session")
def fmu3(fmu):
    """The same car as an FMI 3.0 FMU, bundled beside the FMI 2.0 one."""
    path = pathlib.Path(fmu).with_name("suspension-fmi3.fmu")
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask bundle` first")
    return str(path)


@pytest.fixture(scope="session")
def paper_dir():
    directory = pathlib.Path(os.environ.get("PAPER_DIR", ROOT / "target/paper-test"))
    if not (directory / "report.json").exists():
        pytest.fail(f"{directory} holds no complete paper run: run `cargo xtask test`")
    return directory


@pytest.fixture(scope="session")
def field(fmu, tmp_path_factory):
    """The field study on the small plan."""
    out = tmp_path_factory.mktemp("field")
    run = subprocess.run(
        [BINARY, "field", "--fmu", fmu, "--plan", str(FIELD_PLAN), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    return out


@pytest.fixture(scope="session")
def toolchain(fmu, paper_dir, tmp_path_factory):
    """The tool-chain study at 10 m/s for 10 s, with the paper run's model."""
    systems = pathlib.Path(fmu).parent.parent / "systems"
    out = tmp_path_factory.mktemp("toolchain")
    run = subprocess.run(
        [
            BINARY,
            "toolchain",
            "--passive",
            str(systems / "passive.ssp"),
            "--closed-loop",
            str(systems / "closed-loop.ssp"),
            "--model",
            str(paper_dir / "model.json"),
            "--speed",
            "10",
            "--stop-time",
            "10",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    return out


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
    and the timeline it opens on (None if it names none), read back by
    rerun's own reader."""
    store = blueprint_store(path, application_id)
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
        (
            next(v for v in panel.column(c).to_pylist() if v)[0]
            for c in panel.column_names
            if c.endswith("TimePanelBlueprint:timeline")
        ),
        None,
    )
    return [tuple(v[p] for p in parts) for v in views.values()], names, timeline


def blueprint_store(path, application_id=None):
    """The recording's one blueprint, read back by rerun's own reader."""
    reader = rrx.RrdReader(path)
    (blueprint,) = reader.blueprints()
    if application_id is not None:
        assert blueprint.application_id == application_id
    return reader.stream(store=blueprint).collect()


def view_contents(path):
    """Each view's name and the entity queries of its contents."""
    store = blueprint_store(path)
    table = store.reader(
        index="blueprint",
        contents={"/view/**": ["ViewBlueprint:display_name", "ViewContents:query"]},
    ).to_arrow_table()
    first = lambda column: next(v for v in table.column(column).to_pylist() if v)
    contents = {}
    for column in table.column_names:
        if column.endswith("/ViewContents:ViewContents:query"):
            view = column.split("/ViewContents:")[0]
            (name,) = first(f"{view}:ViewBlueprint:display_name")
            contents[name] = first(column)
    return contents


def count_scalars(store, index, contents):
    table = store.reader(index=index, contents=contents).to_arrow_table()
    total = 0
    for name in table.column_names:
        if name.endswith(":Scalars:scalars"):
            total += pc.sum(pc.list_value_length(table.column(name))).as_py() or 0
    return total


def assert_same_study(a, b):
    """Two field study folders hold the same study: the model, the feature
    and drive tables byte for byte, and every report figure but what the
    runs cost in time."""
    for name in ["model.json", "features.csv", "drives.csv"]:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name

    def figures(folder):
        report = json.loads((folder / "report.json").read_text())
        for part in [report, report.get("feedback") or {}]:
            part.pop("cost", None)
        return report

    assert figures(a) == figures(b)
    untimed = [
        [line for line in (folder / "report.md").read_text().splitlines() if not line.startswith("Cost: ")]
        for folder in (a, b)
    ]
    assert untimed[0] == untimed[1]
