"""Fleet diagnosis on a cluster: the recordings in batches over the
workers, one verdict per recording, in the recordings' order."""

import csv
import json
import pathlib

from distributed import progress

from . import tasks

#: The verdict's fields each row carries, after the recording's name.
COLUMNS = [
    "class",
    "healthy",
    "corner",
    "component",
    "reduction",
    "unknown",
    "unknown_reason",
    "confidence",
    "speed",
    "sensor_fault",
]


def run(client, binary, model, csv_dir, speed_column, out, batch):
    """Judges every `*.csv` in `csv_dir` by `model` (shipped to the workers
    once) and writes `out`: a row per recording, `error` naming why one
    was refused. Returns the number of recordings and of refusals."""
    recordings = sorted(str(p.resolve()) for p in pathlib.Path(csv_dir).glob("*.csv"))
    if not recordings:
        raise FileNotFoundError(f"{csv_dir} holds no .csv recording")
    shipped = client.scatter(pathlib.Path(model).read_bytes(), broadcast=True)
    batches = [recordings[i : i + batch] for i in range(0, len(recordings), batch)]
    futures = [
        client.submit(tasks.diagnose, binary, shipped, b, speed_column, pure=False, retries=2) for b in batches
    ]
    progress(futures)
    print()
    rows = [row for part in client.gather(futures) for row in part]
    refused = 0
    partial = pathlib.Path(f"{out}.partial")
    with open(partial, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["recording", *COLUMNS, "error"])
        for recording, verdict, error in rows:
            refused += error is not None
            values = [_cell((verdict or {}).get(c)) for c in COLUMNS]
            w.writerow([pathlib.Path(recording).name, *values, error or ""])
    partial.replace(out)
    return len(rows), refused


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, (dict, list)):
        return json.dumps(value, sort_keys=True)
    return value
