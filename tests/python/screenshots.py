"""docs/viewer-traces.png: the paper recording's default layout as a new
user first sees it in the web viewer, in headless Chromium.

Run by `cargo xtask screenshot` after a paper run:
    python tests/python/screenshots.py VIEWER RECORDING OUT_DIR

Only the first tab is shot: a click sent through the DevTools protocol
moves egui's pointer over a tab (it highlights) but does not select it.
"""

import base64
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

from test_viewer import CHROMIUM_FLAGS, DevTools, lines_of, wait_for

def shoot(tools, path):
    shot = tools.call("Page.captureScreenshot", format="png")
    path.write_bytes(base64.b64decode(shot["data"]))
    print(f"wrote {path}")


def main(viewer_binary, recording, out_dir):
    out_dir = pathlib.Path(out_dir)
    viewer = subprocess.Popen([viewer_binary, recording, "--port", "0"], stdout=subprocess.PIPE, text=True)
    profile = tempfile.mkdtemp()
    browser = None
    try:
        out = lines_of(viewer)
        url = wait_for(out, "viewer: open ", 120).removeprefix("viewer: open ")
        browser = subprocess.Popen(
            [shutil.which("chromium"), *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
             "--remote-debugging-port=0", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        port_file = pathlib.Path(profile) / "DevToolsActivePort"
        for _ in range(300):
            if port_file.exists() and port_file.read_text().strip():
                break
            time.sleep(0.1)
        port = port_file.read_text().split()[0]
        pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
        tools = DevTools(next(p for p in pages if p["type"] == "page")["webSocketDebuggerUrl"])
        tools.call("Page.enable")
        tools.call("Page.navigate", url=url)
        wait_for(out, "viewer: served recording.rrd", 90)
        time.sleep(20)
        shoot(tools, out_dir / "viewer-traces.png")
    finally:
        if browser:
            browser.kill()
        viewer.kill()
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    main(*sys.argv[1:4])
