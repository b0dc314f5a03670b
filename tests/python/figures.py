"""A benchmark's measured figures, written to `target/figures/NAME.json`, from
which `cargo xtask figures` writes the book's figures page. Each figure is
what was measured in this one run, beside its target if it has one."""

import json
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def figure(name, value, shown, at_most=None, at_least=None):
    """One figure; `shown` is how the page prints it."""
    target, met = None, None
    if at_most is not None:
        target, met = f"at most {at_most:g}", value <= at_most
    if at_least is not None:
        target, met = f"at least {at_least:g}", value >= at_least
    return {"figure": name, "value": value, "shown": shown, "target": target, "met": met}


def write(name, command, figures):
    folder = ROOT / "target/figures"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.json"
    partial = path.with_suffix(".json.partial")
    partial.write_text(json.dumps({"command": command, "figures": figures}, indent=2))
    partial.replace(path)
