"""Times the whole `field` run and one diagnosis of a 60 s recording, and
prints them beside their targets (10 min, 50 ms), measured in this one run.

    cargo xtask field && .venv/bin/python tests/python/bench_field.py

The diagnosis is timed twice: inside the program (features and verdict from
the recording's channels, the median over 50 held-out runs, as
`report.json` gives it), and as a whole `diagnostics diagnose --recording`
command (reading the model and the CSV, the median of 20 runs)."""

import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import figures
from fmpy import simulate_fmu
from fmpy.util import write_csv

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "target/release/diagnostics"
FMU = ROOT / "target/fmu/suspension.fmu"
CHANNELS = [f"acc_corner{i}" for i in range(1, 5)] + [f"acc_wheel{i}" for i in range(1, 5)]


def main():
    if not (BIN.exists() and FMU.exists()):
        sys.exit("run `cargo xtask field` first")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        start = time.perf_counter()
        subprocess.run([BIN, "field", "--fmu", FMU, "--out", tmp / "field"], check=True, capture_output=True)
        whole = time.perf_counter() - start
        report = json.load(open(tmp / "field/report.json"))
        result = simulate_fmu(
            str(FMU),
            fmi_type="CoSimulation",
            stop_time=60.0,
            output_interval=0.01,
            start_values={"road_class": 2, "road_amplitude": 0.0, "V": 15.0, "fault_time": 0.0,
                          "fault_corner": 3, "fault_component": 2, "fault_reduction": 0.5},
            output=CHANNELS,
        )
        write_csv(str(tmp / "run.csv"), result)
        command = [BIN, "diagnose", "--model", tmp / "field/model.json", "--recording", tmp / "run.csv",
                   "--speed", "15", "--json"]
        times = []
        for _ in range(20):
            start = time.perf_counter()
            out = subprocess.run(command, check=True, capture_output=True, text=True)
            times.append(time.perf_counter() - start)
        verdict = json.loads(out.stdout)
    cost = report["cost"]
    print(f"field run: {whole:.0f} s for {cost['runs']} runs on {cost['threads']} threads "
          f"(target <= 600 s; training sweep {cost['simulate_training']:.0f} s, fit {cost['fit']:.0f} s, "
          f"evaluation sweep {cost['simulate_evaluation']:.0f} s)")
    print(f"one diagnosis of a 60 s recording: {cost['diagnosis_ms']:.1f} ms in the program, "
          f"{1e3 * statistics.median(times):.0f} ms as a whole command (target <= 50 ms)")
    command_ms = 1e3 * statistics.median(times)
    figures.write("field-speed", "cargo xtask field && .venv/bin/python tests/python/bench_field.py", [
        figures.figure("the whole `field` run", whole,
                       f"{whole:.0f} s for {cost['runs']} runs on {cost['threads']} threads", at_most=600),
        figures.figure("one diagnosis of a 60 s recording, in the program", cost["diagnosis_ms"],
                       f"{cost['diagnosis_ms']:.1f} ms"),
        figures.figure("one `diagnose --recording` command of a 60 s recording", command_ms,
                       f"{command_ms:.0f} ms", at_most=50),
    ])
    print(f"verdict on class B at 15 m/s, corner 3 damper -50 %: corner {verdict['corner']} "
          f"{verdict['component']} -{verdict['reduction']:.0f} %, unknown {verdict['unknown']}")


if __name__ == "__main__":
    main()
