"""The viewer in a real headless Chromium: the page loads, fetches the whole
recording from the viewer, and draws; the screenshot stays under target/."""

import base64
import json
import os
import pathlib
import queue
import shutil
import subprocess
import tempfile
import threading
import time
import urllib.request

import pytest
import websocket

from conftest import ROOT

CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--no-first-run", "--disable-sync", "--disable-quic",
    "--enable-unsafe-swiftshader", "--window-size=1400,900",
]


def viewer_binary():
    return os.environ.get("VIEWER", str(ROOT / "target/debug/viewer"))


def lines_of(process):
    """A queue that receives the process's stdout, line by line."""
    q = queue.Queue()

    def pump():
        for line in process.stdout:
            q.put(line.rstrip("\n"))

    threading.Thread(target=pump, daemon=True).start()
    return q


def wait_for(q, prefix, timeout):
    end = time.time() + timeout
    while time.time() < end:
        try:
            line = q.get(timeout=max(0.1, end - time.time()))
        except queue.Empty:
            break
        if line.startswith(prefix):
            return line
    return None


class DevTools:
    """Just enough of the Chrome DevTools protocol."""

    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=60, suppress_origin=True)
        self.next_id = 0

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            reply = json.loads(self.ws.recv())
            if reply.get("id") == self.next_id:
                assert "error" not in reply, reply
                return reply.get("result", {})


def open_chromium(chromium, profile):
    """A headless Chromium on a blank page, and the DevTools of that page."""
    browser = subprocess.Popen(
        [chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", "--remote-debugging-port=0", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    port_file = pathlib.Path(profile) / "DevToolsActivePort"
    for _ in range(300):
        if port_file.exists() and port_file.read_text().strip():
            break
        time.sleep(0.1)
    port = port_file.read_text().split()[0]
    pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
    page = next(p for p in pages if p["type"] == "page")
    tools = DevTools(page["webSocketDebuggerUrl"])
    tools.call("Page.enable")
    return browser, tools


@pytest.fixture()
def recording():
    paper = pathlib.Path(os.environ.get("PAPER_DIR", ROOT / "target/paper-test"))
    path = paper / "recording.rrd"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask test`")
    return path


def test_bad_files_are_clear_errors(tmp_path):
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(b"")
    for path, words in [(tmp_path / "missing.rrd", "cannot open"), (cut, "not a rerun recording")]:
        out = subprocess.run([viewer_binary(), str(path)], capture_output=True, text=True, timeout=60)
        assert out.returncode != 0
        assert words in out.stderr and len(out.stderr.strip().splitlines()) == 1, out.stderr


def test_chromium_loads_the_recording_in_the_web_viewer(recording):
    chromium = shutil.which("chromium")
    if chromium is None:
        pytest.fail("Debian's chromium is needed: run `bash .ci/setup`")
    viewer = subprocess.Popen(
        [viewer_binary(), str(recording), "--port", "0"], stdout=subprocess.PIPE, text=True
    )
    profile = tempfile.mkdtemp()
    browser = None
    try:
        out = lines_of(viewer)
        line = wait_for(out, "viewer: open ", 120)
        assert line, "the viewer printed no address"
        url = line.removeprefix("viewer: open ")
        assert url.startswith("http://127.0.0.1:")
        browser, tools = open_chromium(chromium, profile)
        tools.call("Page.navigate", url=url)
        size = recording.stat().st_size
        served = wait_for(out, "viewer: served recording.rrd", 90)
        assert served and f"({size} bytes)" in served, served
        time.sleep(15)  # real time for the wasm viewer to decode and draw
        shot = tools.call("Page.captureScreenshot", format="png")
        png = ROOT / "target/viewer-chromium.png"
        png.write_bytes(base64.b64decode(shot["data"]))
        canvas = tools.call(
            "Runtime.evaluate",
            expression="document.querySelectorAll('canvas').length",
            returnByValue=True,
        )["result"]["value"]
        assert canvas >= 1, "the viewer's canvas is on the page"
        assert png.stat().st_size > 10_000
    finally:
        if browser:
            browser.kill()
        viewer.kill()
        shutil.rmtree(profile, ignore_errors=True)
