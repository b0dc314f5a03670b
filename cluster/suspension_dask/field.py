"""The field study on a cluster: every shard a task, the merge here."""

import pathlib
import subprocess

from distributed import progress

from . import tasks


def run(client, binary, fmu, plan, out, shards):
    """Simulates the `shards` shards of `plan` (a TOML path, or None for
    the full study) on `client`'s workers, writes them to `out`/shards and
    merges them into the study in `out`: what
    `diagnostics field --plan PLAN --out OUT` writes on one machine."""
    plan_text = None if plan is None else pathlib.Path(plan).read_text()
    futures = [
        client.submit(tasks.field_shard, binary, fmu, plan_text, i, shards, pure=False, retries=2)
        for i in range(1, shards + 1)
    ]
    progress(futures)
    print()
    results = client.gather(futures)
    shard_dir = pathlib.Path(out) / "shards"
    shard_dir.mkdir(parents=True, exist_ok=True)
    for old in shard_dir.glob("shard-*-of-*.json"):
        old.unlink()
    for i, data in enumerate(results, start=1):
        (shard_dir / f"shard-{i}-of-{shards}.json").write_bytes(data)
    merged = subprocess.run(
        [binary, "field", "--merge", str(shard_dir), "--out", str(out)], capture_output=True, text=True
    )
    if merged.returncode != 0:
        raise RuntimeError(merged.stderr.strip().splitlines()[-1])
    print(merged.stdout, end="")
