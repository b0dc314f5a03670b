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


#: The files of a folder that are recordings, CSV or MDF 4.
SUFFIXES = {".csv", ".mf4"}


def run(client, binary, model, inputs, out, batch):
    """Judges every recording in the folder `inputs.recordings` (CSV or
    MDF 4, its channels mapped by the TOML map `inputs.channels` if given,
    its speed in `inputs.speed_channel`) by `model`, which is shipped to the
    workers once with the map, and writes `out`: a row per recording,
    `error` naming why one was refused. Returns the number of recordings
    and of refusals."""
    folder = pathlib.Path(inputs.recordings)
    recordings = sorted(str(p.resolve()) for p in folder.iterdir() if p.suffix.lower() in SUFFIXES)
    if not recordings:
        raise FileNotFoundError(f"{folder} holds no recording (*.csv, *.mf4)")
    channels = pathlib.Path(inputs.channels).read_text() if inputs.channels else None
    shipped = client.scatter(pathlib.Path(model).read_bytes(), broadcast=True)
    batches = [recordings[i : i + batch] for i in range(0, len(recordings), batch)]
    reading = {"speed_channel": inputs.speed_channel, "channels_text": channels}
    futures = [
        client.submit(tasks.diagnose, binary, shipped, b, **reading, pure=False, retries=2) for b in batches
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
