"""The diagnostics read what another tool wrote: a run simulated by fmpy and
saved with fmpy's own CSV writer is diagnosed like one of our own."""

import json
import os
import subprocess

import pytest
from fmpy import simulate_fmu
from fmpy.util import write_csv

from conftest import ROOT


def diagnose(csv_path, model):
    binary = os.environ.get("DIAGNOSTICS", str(ROOT / "target/debug/diagnostics"))
    out = subprocess.run(
        [binary, "diagnose", "--model", str(model), "--recording", str(csv_path), "--add-noise", "--noise-seed", "9",
         "--json"],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.parametrize(
    "start, interval, want, unknown",
    [
        ({"fault_reduction": 0.2}, 0.01, "Good", False),
        ({"fault_reduction": 0.7}, 0.01, "Fail", False),
        # Sampled at 200 Hz: resampled to the model's 100 Hz, same verdict.
        ({"fault_reduction": 0.7}, 0.005, "Fail", False),
        ({"fault_reduction": 0.2, "road_amplitude": 0.015}, 0.01, None, True),
    ],
)
def test_an_fmpy_csv_is_diagnosed(fmu, tmp_path, start, interval, want, unknown):
    paper = os.environ.get("PAPER_DIR", str(ROOT / "target/paper-test"))
    model = os.path.join(paper, "model.json")
    if not os.path.exists(model):
        pytest.fail(f"{model} is missing: run `cargo xtask test`")
    result = simulate_fmu(
        fmu, fmi_type="CoSimulation", stop_time=40, output_interval=interval,
        start_values=start, output=["acc_corner1", "z"],
    )
    path = tmp_path / "fmpy.csv"
    write_csv(str(path), result)
    verdict = diagnose(path, model)
    assert verdict["unknown_pattern"] == unknown, verdict
    if want:
        assert verdict["class"] == want, verdict
