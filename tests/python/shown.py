"""What the committed pictures (docs/viewer-*.png) show, as a digest of the
parts of each run's report they draw, so that a test can tell a picture
made from an older report. Written by screenshots.py into
docs/screenshots.json; checked by test_screenshots.py."""

import hashlib
import json

# The report parts each recording's pictures draw (tables, clusters,
# confusion matrices, verdicts); never timings.
SHOWN = {
    "paper": ["table3", "table4", "table5"],
    "field": ["target", "targets"],
    "toolchain": ["ride", "verdicts"],
}


def digest(kind, report):
    shown = {key: report[key] for key in SHOWN[kind]}
    return hashlib.sha256(json.dumps(shown, sort_keys=True).encode()).hexdigest()


def picture(kind, tab):
    """The file of a tab's picture; the paper's keep their first names."""
    return f"viewer-{tab}.png" if kind == "paper" else f"viewer-{kind}-{tab}.png"
