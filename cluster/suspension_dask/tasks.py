"""What runs on a worker: our binary, on files named by path or shipped
with the task. The scheduler and every worker import this module (the
graph names these functions), so each needs this package on its path."""

import json
import os
import pathlib
import subprocess
import tempfile


def _here():
    """This worker, for messages, and its thread count (a shard uses as
    many cores as its worker has threads)."""
    try:
        from distributed import get_worker

        worker = get_worker()
        return f"worker {worker.address}", worker.state.nthreads
    except ValueError:
        return "this machine", os.cpu_count() or 1


def _require(what, path):
    where, _ = _here()
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{where} cannot find the {what} {path}")


def _run(binary, args, threads):
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    run = subprocess.run([binary, *args], capture_output=True, text=True, env=env)
    if run.returncode != 0:
        where, _ = _here()
        lines = run.stderr.strip().splitlines() or [f"exit status {run.returncode}"]
        raise RuntimeError(f"{where}: {lines[-1]}")
    return run.stdout


def field_shard(binary, fmu, plan_text, index, count):
    """Shard `index` of `count` of the plan (TOML text, or None for the full
    study): the shard file's bytes."""
    _require("diagnostics binary", binary)
    _require("FMU", fmu)
    _, threads = _here()
    with tempfile.TemporaryDirectory() as tmp:
        args = ["field", "--fmu", fmu, "--shard", f"{index}/{count}", "--out", tmp]
        if plan_text is not None:
            plan = pathlib.Path(tmp) / "plan.toml"
            plan.write_text(plan_text)
            args += ["--plan", str(plan)]
        _run(binary, args, threads)
        return (pathlib.Path(tmp) / f"shard-{index}-of-{count}.json").read_bytes()


def diagnose(binary, model_bytes, recordings, speed_channel=None, channels_text=None):
    """Each recording's verdict (the binary's JSON), or the one line it was
    refused with: a list of (recording, verdict or None, error or None).
    The recordings are read as they are, their channels found through the
    map `channels_text` (TOML) if given."""
    _require("diagnostics binary", binary)
    with tempfile.TemporaryDirectory() as tmp:
        model = pathlib.Path(tmp) / "model.json"
        model.write_bytes(model_bytes)
        reading = []
        if channels_text is not None:
            channels = pathlib.Path(tmp) / "channels.toml"
            channels.write_text(channels_text)
            reading += ["--channels", str(channels)]
        if speed_channel is not None:
            reading += ["--speed-channel", speed_channel]
        verdicts = []
        for recording in recordings:
            args = ["diagnose", "--model", str(model), "--recording", recording, "--json", *reading]
            try:
                _require("recording", recording)
                verdicts.append((recording, json.loads(_run(binary, args, 1)), None))
            except (OSError, RuntimeError) as e:
                verdicts.append((recording, None, str(e)))
        return verdicts
