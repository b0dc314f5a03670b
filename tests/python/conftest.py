"""Shared fixtures: the bundled FMU and a reference run through fmpy."""

import os
import pathlib

import pytest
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
