"""docs/viewer-*.png: each tab of the paper, field and tool-chain
recordings' default layouts in the web viewer, in headless Chromium, as a
new user sees them; and docs/screenshots.json, what they show (shown.py).

Run by `cargo xtask screenshot`, which writes one recording per tab laid out
with that tab alone, and each run's report (`examples/tab_recordings.rs`: a
click sent through the DevTools protocol highlights an egui tab but does not
select it):
    python tests/python/screenshots.py VIEWER RECORDINGS_DIR OUT_DIR
"""

import base64
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

from shown import SHOWN, digest, picture
from test_viewer import lines_of, open_chromium, wait_for


def shoot(viewer_binary, recording, png):
    viewer = subprocess.Popen([viewer_binary, str(recording), "--port", "0"], stdout=subprocess.PIPE, text=True)
    profile = tempfile.mkdtemp()
    browser = None
    try:
        out = lines_of(viewer)
        url = wait_for(out, "viewer: open ", 120).removeprefix("viewer: open ")
        browser, tools = open_chromium(shutil.which("chromium"), profile)
        tools.call("Page.navigate", url=url)
        wait_for(out, "viewer: served recording.rrd", 90)
        time.sleep(20)  # real time for the wasm viewer to decode and draw
        shot = tools.call("Page.captureScreenshot", format="png")
        png.write_bytes(base64.b64decode(shot["data"]))
        print(f"wrote {png}")
    finally:
        if browser:
            browser.kill()
        viewer.kill()
        shutil.rmtree(profile, ignore_errors=True)


def main(viewer_binary, recordings, out_dir):
    recordings, out_dir = pathlib.Path(recordings), pathlib.Path(out_dir)
    record = {}
    for kind in SHOWN:
        report = json.load(open(recordings / f"{kind}.json"))
        pictures = []
        for recording in sorted(recordings.glob(f"{kind}-*.rrd")):
            tab = recording.stem.split("-", 2)[2]
            pictures.append(picture(kind, tab))
            shoot(viewer_binary, recording, out_dir / pictures[-1])
        record[kind] = {"report_digest": digest(kind, report), "pictures": pictures}
    # Written last: a picture run that failed leaves the old record, which
    # the new pictures' reports no longer match.
    (out_dir / "screenshots.json").write_text(json.dumps(record, indent=2) + "\n")


if __name__ == "__main__":
    main(*sys.argv[1:4])
