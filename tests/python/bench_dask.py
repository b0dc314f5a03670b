"""The field study on Dask, measured in one run: the small plan on a
LocalCluster of 1 worker and of 2 workers (one thread, so one core, each),
the speed-up, what one more shard costs, and from the measured cost per run
what the full study would take on 2, 16 and 128 cores.

    cargo build --release -p diagnostics-cli && cargo xtask bundle
    .venv/bin/python tests/python/bench_dask.py

Every run's study is checked to be the one-machine study's."""

import figures
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from conftest import assert_same_study  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "target/release/diagnostics"
FMU = ROOT / "target/fmu/suspension.fmu"
PLAN = ROOT / "tests/data/field-small.toml"
ENV = dict(os.environ, PYTHONPATH=str(ROOT / "cluster"), DIAGNOSTICS=str(BIN))


def timed(command, **env):
    start = time.perf_counter()
    run = subprocess.run(list(map(str, command)), capture_output=True, text=True, env=ENV | env)
    if run.returncode != 0:
        sys.exit(run.stderr)
    return time.perf_counter() - start, run.stdout


def on_dask(out, workers, shards):
    driver = [sys.executable, "-m", "suspension_dask", "--workers", workers, "field"]
    seconds, _ = timed(driver + ["--fmu", FMU, "--plan", PLAN, "--shards", shards, "--out", out])
    return seconds


def shard_of_full_study(count, tmp):
    """Shard 1 of `count` of the full study on one thread: its seconds, its
    jobs and the study's."""
    seconds, out = timed([BIN, "field", "--fmu", FMU, "--shard", f"1/{count}", "--out", tmp], RAYON_NUM_THREADS="1")
    mine, jobs = map(int, re.search(r"(\d+) of (\d+) jobs", out).groups())
    return seconds, mine, jobs


def main():
    if not (BIN.exists() and FMU.exists()):
        sys.exit("build first: cargo build --release -p diagnostics-cli && cargo xtask bundle")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        one, _ = timed([BIN, "field", "--fmu", FMU, "--plan", PLAN, "--out", tmp / "one"], RAYON_NUM_THREADS="1")
        shard = [BIN, "field", "--fmu", FMU, "--plan", PLAN, "--out", tmp / "alone", "--shard"]
        alone, alone_out = timed(shard + ["1/1"], RAYON_NUM_THREADS="1")
        small = int(re.search(r"of (\d+) jobs", alone_out).group(1))
        start = time.perf_counter()
        halves = [
            subprocess.Popen(list(map(str, shard + [f"{i}/2"])), env=ENV | {"RAYON_NUM_THREADS": "1"})
            for i in (1, 2)
        ]
        if any(p.wait() for p in halves):
            sys.exit("a shard failed")
        by_hand = time.perf_counter() - start
        two, _ = timed([BIN, "field", "--fmu", FMU, "--plan", PLAN, "--out", tmp / "two"], RAYON_NUM_THREADS="2")
        runs = {}
        for workers, shards in [(1, 1), (1, 16), (2, 8), (2, 16)]:
            out = tmp / f"dask-{workers}-{shards}"
            runs[workers, shards] = on_dask(out, workers, shards)
            assert_same_study(tmp / "one", out)
        merge, _ = timed([BIN, "field", "--merge", tmp / "dask-2-8/shards", "--out", tmp / "merged"])
        full_seconds, full_mine, full = shard_of_full_study(50, tmp / "full")

    print(f"small plan, {small} simulations; every study below byte-identical to the one-machine study")
    print(f"  one machine, `diagnostics field`, 1 thread:  {one:6.1f} s")
    print(f"  one machine, `diagnostics field`, 2 threads: {two:6.1f} s  ({one / two:.2f}x)")
    for (workers, shards), seconds in runs.items():
        print(f"  Dask, {workers} worker(s), {shards:2d} shards:          {seconds:6.1f} s")
    print(f"  2 workers against 1 (16 shards each): {runs[1, 16] / runs[2, 16]:.2f}x")
    print(f"  its 2 shards as 2 processes by hand, against 1 shard: {alone / by_hand:.2f}x")
    per_shard = (runs[1, 16] - runs[1, 1]) / 15
    print(f"  one more shard on 1 worker: {per_shard:.2f} s")
    print(f"  the merge alone (fit and evaluation on the shards' recordings): {merge:.1f} s")
    fixed = runs[1, 1] - alone - merge
    print(f"  Dask's fixed cost (cluster started, shard shipped, driver): {fixed:.1f} s")
    simulate = alone / small
    print(f"  per simulation on one core: {simulate * 1e3:.1f} ms (`--shard 1/1`, 1 thread)")
    full_simulate = full_seconds / full_mine
    print(f"full study, {full} simulations of 60 s, {full_simulate * 1e3:.1f} ms each on one core "
          f"(shard 1/50, {full_mine} of them), on paper (4 shards per core, Dask's fixed cost above):")
    estimates = []
    for cores in [2, 16, 128]:
        estimate = full * full_simulate / cores + 4 * per_shard + fixed
        print(f"  {cores:3d} cores: {estimate:7.1f} s simulating, then the full study's merge")
        estimates.append(figures.figure(
            f"the full study ({full} simulations of 60 s) on {cores} cores, on paper, its merge apart",
            estimate, f"{estimate:.0f} s"))
    seconds = lambda what, value: figures.figure(what, value, f"{value:.1f} s")
    figures.write("dask", "cargo xtask field && .venv/bin/python tests/python/bench_dask.py", [
        seconds(f"the small plan ({small} simulations of 30 s), `diagnostics field` on 1 thread", one),
        seconds("the same on 2 threads", two),
        *[seconds(f"Dask, {w} worker(s) of one thread, {n} shards", t) for (w, n), t in runs.items()],
        figures.figure("2 workers against 1 (16 shards each)", runs[1, 16] / runs[2, 16],
                       f"{runs[1, 16] / runs[2, 16]:.2f}x"),
        figures.figure("the 2 shards as 2 processes by hand, against 1 shard", alone / by_hand,
                       f"{alone / by_hand:.2f}x"),
        seconds("one more shard on 1 worker", per_shard),
        seconds("the merge alone: fit and evaluation on the shards", merge),
        seconds("Dask's fixed cost: the cluster started, a shard shipped, the driver", fixed),
        figures.figure("one simulation on one core", simulate * 1e3, f"{simulate * 1e3:.1f} ms"),
        figures.figure("one 60 s simulation of the full study on one core", full_simulate * 1e3,
                       f"{full_simulate * 1e3:.1f} ms"),
        *estimates,
    ])


if __name__ == "__main__":
    main()
