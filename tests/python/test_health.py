"""ISO 2631-1 on a run another tool made: fmpy simulates the driver's seat on
an ISO 8608 class C road and writes the CSV; `diagnostics health` judges it,
and its a_w must equal the standard's definition, a_w^2 = sum |W(f)|^2 S(f) df,
computed here from the spectrum with an independent Wk."""

import json
import os
import subprocess

import numpy as np
from fmpy import simulate_fmu
from fmpy.util import write_csv

from conftest import ROOT


def wk(f):
    """|Wk(f)| from ISO 2631-1 Annex A: band limiting, a-v transition, upward step."""
    s = 2j * np.pi * f

    def w(fc):
        return 2 * np.pi * fc

    hp = s**2 / (s**2 + s * w(0.4) * np.sqrt(2) + w(0.4) ** 2)
    lp = w(100) ** 2 / (s**2 + s * w(100) * np.sqrt(2) + w(100) ** 2)
    t = (1 + s / w(12.5)) / (1 + s / (0.63 * w(12.5)) + (s / w(12.5)) ** 2)
    step = (1 + s / (0.91 * w(2.37)) + (s / w(2.37)) ** 2) / (1 + s / (0.91 * w(3.35)) + (s / w(3.35)) ** 2)
    return np.abs(hp * lp * t * step * (2.37 / 3.35) ** 2)


def test_health_of_an_fmpy_csv_is_the_standards_a_w(fmu, tmp_path):
    result = simulate_fmu(
        fmu, fmi_type="CoSimulation", stop_time=80, output_interval=0.01,
        start_values={"road_class": 3, "road_seed": 4, "fault_reduction": 0.8},
        output=["acc_seat"],
    )
    path = tmp_path / "seat.csv"
    write_csv(str(path), result)
    binary = os.environ.get("DIAGNOSTICS", str(ROOT / "target/debug/diagnostics"))
    out = subprocess.run(
        [binary, "health", "--csv", str(path), "--from", "20", "--json"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    figures = json.loads(out.stdout)

    x = result["acc_seat"][result["time"] >= 20 - 1e-9]
    x = x - x.mean()
    spectrum = np.fft.rfft(x)
    f = np.fft.rfftfreq(len(x), 0.01)
    # One-sided power per bin, so that sum(power) = mean(x^2).
    power = np.abs(spectrum) ** 2 / len(x) ** 2
    power[1:-1] *= 2
    a_w = np.sqrt(np.sum(wk(f) ** 2 * power))
    assert abs(figures["a_w"] / a_w - 1) < 0.02, (figures["a_w"], a_w)
    assert abs(figures["duration"] - len(x) * 0.01) < 1e-9
    assert figures["valid_up_to_hz"] == 50.0
    # VDV needs the time signal: the 4th-power sum of the weighted signal,
    # here weighted by the same |Wk| in the frequency domain (zero phase).
    weighted = np.fft.irfft(spectrum * wk(f), len(x))
    vdv = (np.sum(weighted**4) * 0.01) ** 0.25
    assert abs(figures["vdv"] / vdv - 1) < 0.05, (figures["vdv"], vdv)
