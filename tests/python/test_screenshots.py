"""The committed pictures (docs/viewer-*.png) show the reports of today's
code: each recording's pictures were made from a run whose report parts
they draw are those of the run the tests make now (shown.py). A picture
made before a change to Table 3, the field confusion or the tool chain's
verdicts fails here until `cargo xtask screenshot` makes it again."""

import json

import pytest

from conftest import ROOT
from shown import SHOWN, digest

DOCS = ROOT / "docs"


@pytest.fixture(scope="module")
def record():
    return json.load(open(DOCS / "screenshots.json"))


def test_every_picture_is_recorded_and_every_recorded_picture_is_there(record):
    recorded = {p for kind in record.values() for p in kind["pictures"]}
    assert recorded == {p.name for p in DOCS.glob("viewer-*.png")}
    assert set(record) == set(SHOWN)


@pytest.mark.parametrize("kind", sorted(SHOWN))
def test_the_pictures_show_the_report_the_code_makes_now(kind, record, request):
    # Each kind's run is a fixture, made only when its kind is tested.
    run = request.getfixturevalue({"paper": "paper_dir"}.get(kind, kind))
    report = json.load(open(run / "report.json"))
    assert record[kind]["report_digest"] == digest(kind, report), (
        f"docs/viewer-{kind}* show an older {kind} report: run `cargo xtask screenshot`"
    )
