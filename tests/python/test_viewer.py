"""The viewer in a real headless Chromium: the page loads, fetches the whole
recording from the viewer, and draws; the screenshot stays under target/."""

import base64
import http.client
import json
import os
import pathlib
import queue
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import urllib.parse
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


def refused(path, words):
    out = subprocess.run([viewer_binary(), str(path)], capture_output=True, text=True, timeout=60)
    assert out.returncode != 0
    assert words in out.stderr and len(out.stderr.strip().splitlines()) == 1, out.stderr


def test_bad_files_are_clear_errors(tmp_path):
    empty = tmp_path / "empty.rrd"
    empty.write_bytes(b"")
    refused(tmp_path / "missing.rrd", "cannot open")
    refused(empty, "not a rerun recording")


@pytest.mark.parametrize("cut", [1, 16, 31, 32, 33, 4096])
def test_a_recording_cut_short_is_refused(recording, tmp_path, cut):
    damaged = tmp_path / "cut.rrd"
    damaged.write_bytes(recording.read_bytes()[:-cut])
    refused(damaged, "is not a complete rerun recording")


def test_a_recording_with_bytes_added_is_refused(recording, tmp_path):
    damaged = tmp_path / "added.rrd"
    damaged.write_bytes(recording.read_bytes() + b"garbage!")
    refused(damaged, "it does not end with a footer")


def test_a_recording_whose_manifest_is_damaged_is_refused(recording, tmp_path):
    # The footer's last entry field is the manifest's xxh32 (bytes -16..-12
    # from the end); flipping one bit of it must be seen.
    data = bytearray(recording.read_bytes())
    data[-13] ^= 0x01
    damaged = tmp_path / "crc.rrd"
    damaged.write_bytes(bytes(data))
    refused(damaged, "does not match the footer's checksum")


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


@pytest.fixture()
def served(recording):
    """A running viewer: (the viewer's origin, the file server's host and
    port, the recording's bytes)."""
    viewer = subprocess.Popen(
        [viewer_binary(), str(recording), "--port", "0"], stdout=subprocess.PIPE, text=True
    )
    try:
        line = wait_for(lines_of(viewer), "viewer: open ", 120)
        assert line, "the viewer printed no address"
        url = urllib.parse.urlsplit(line.removeprefix("viewer: open "))
        files = urllib.parse.urlsplit(urllib.parse.parse_qs(url.query)["url"][0])
        yield f"{url.scheme}://{url.netloc}", (files.hostname, files.port), recording.read_bytes()
    finally:
        viewer.kill()


def get(address, headers):
    connection = http.client.HTTPConnection(*address, timeout=10)
    connection.request("GET", "/recording.rrd", headers=headers)
    response = connection.getresponse()
    return response, response.read()


def test_the_recording_goes_to_the_viewers_page_only(served):
    origin, address, data = served
    response, body = get(address, {"Origin": origin})
    assert response.status == 200 and body == data
    assert response.getheader("Access-Control-Allow-Origin") == origin
    response, body = get(address, {"Origin": "http://evil.example"})
    assert response.status == 403 and body == b""
    assert response.getheader("Access-Control-Allow-Origin") is None


def test_an_idle_connection_does_not_hold_up_the_file(served):
    origin, address, data = served
    idle = socket.create_connection(address)
    try:
        response, body = get(address, {"Origin": origin})
        assert response.status == 200 and body == data
    finally:
        idle.close()


def test_an_endless_header_is_cut_off_and_the_server_goes_on(served):
    origin, address, data = served
    with socket.create_connection(address, timeout=10) as s:
        s.sendall(b"GET /recording.rrd HTTP/1.1\r\nX-Long: ")
        try:
            for _ in range(1024):
                s.sendall(b"a" * 1024)
            answer = s.recv(1024)
        except (ConnectionResetError, BrokenPipeError):
            answer = b""
        assert answer == b"" or answer.startswith(b"HTTP/1.1 431"), answer[:80]
    response, body = get(address, {"Origin": origin})
    assert response.status == 200 and body == data


def test_a_client_that_stalls_is_cut_off(served):
    _, address, _ = served
    with socket.create_connection(address, timeout=30) as s:
        s.sendall(b"GET /recording.rrd HTTP/1.1\r\n")
        start = time.time()
        answer = s.recv(1024)
        waited = time.time() - start
    assert answer == b"" or answer.startswith(b"HTTP/1.1 408"), answer[:80]
    assert waited < 15, waited
