"""Every FMU's binaries for Linux x86-64, Windows x86-64 and Linux ARM64,
each run on its own platform's code: `tests/host/fmu_host.c`, built with
gcc, with mingw-w64 (run under wine) and with the aarch64 gcc (run under
qemu-aarch64), loads the library from the unzipped FMU, runs the standard
case in Co-Simulation and Model Exchange, saves, serializes, restores and
deserializes a state, and sees a bad call refused. Each platform's outputs
equal Linux x86-64's within the tolerance below. The documentation's and
the book's platform lists match the archive's folders."""

import io
import json
import os
import pathlib
import re
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import ROOT

# Each platform: the `binaries/` folders in FMI 2.0 and 3.0, the C compiler
# of its host, and how its host runs here.
PLATFORMS = {
    "Linux x86-64": ("linux64", "x86_64-linux", "gcc", []),
    "Windows x86-64": ("win64", "x86_64-windows", "x86_64-w64-mingw32-gcc", ["/usr/lib/wine/wine64"]),
    "Linux ARM64": ("aarch64-linux", "aarch64-linux", "aarch64-linux-gnu-gcc",
                    ["qemu-aarch64", "-L", "/usr/aarch64-linux-gnu"]),
}
# libm differs between platforms (Windows' from mingw's msvcrt): outputs
# agree to this share of each channel's largest magnitude.
TOLERANCE = 1e-12
FMUS = ["suspension.fmu", "suspension-fmi3.fmu", "road.fmu", "controller.fmu"]


def fmu_path(name):
    return pathlib.Path(os.environ.get("SUSPENSION_FMU", ROOT / "target/fmu/suspension.fmu")).with_name(name)


def headers():
    """The FMI 2.0 and 3.0 headers of the fmi-sys crate the build used."""
    meta = json.loads(subprocess.run(["cargo", "metadata", "--format-version", "1"], cwd=ROOT,
                                     capture_output=True, text=True, check=True).stdout)
    crate = next(pathlib.Path(p["manifest_path"]).parent for p in meta["packages"] if p["name"] == "fmi-sys")
    return [crate / "fmi-standard2/headers", crate / "fmi-standard3/headers"]


@pytest.fixture(scope="module")
def hosts(tmp_path_factory):
    """The host built for each platform whose compiler and runner are here
    (all of them in CI), with the stand-in bcryptprimitives.dll beside the
    Windows one."""
    out = tmp_path_factory.mktemp("hosts")
    include = [f"-I{h}" for h in headers()]
    built = {}
    for platform, (_, _, cc, runner) in PLATFORMS.items():
        tools = [cc] + runner[:1]
        if not all(shutil.which(t) for t in tools):
            if os.environ.get("CI"):
                pytest.fail(f"{platform}: {' and '.join(tools)} missing in CI")
            continue
        windows = "mingw" in cc
        exe = out / ("fmu_host.exe" if windows else f"fmu_host-{platform.split()[-1]}")
        # The host's own arithmetic (the Euler steps) must not be fused
        # differently on each platform.
        flags = ["-O2", "-ffp-contract=off", "-Wall", "-Werror", *include]
        libs = ["-static"] if windows else ["-ldl"]
        subprocess.run([cc, *flags, str(ROOT / "tests/host/fmu_host.c"), "-o", str(exe), *libs], check=True)
        if windows:
            subprocess.run([cc, "-O2", "-shared", str(ROOT / "tests/host/bcryptprimitives.c"),
                            "-o", str(out / "bcryptprimitives.dll"), "-ladvapi32"], check=True)
        built[platform] = (exe, runner)
    return built


@pytest.fixture(scope="module")
def unzipped(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    dirs = {}
    for name in FMUS:
        path = fmu_path(name)
        if not path.exists():
            pytest.fail(f"{path} is missing: run `cargo xtask bundle` first")
        dirs[name] = out / name
        with zipfile.ZipFile(path) as z:
            z.extractall(dirs[name])
    return dirs


def env_for(runner, tmp):
    env = dict(os.environ)
    if runner and "wine" in runner[0]:
        env |= {"WINEPREFIX": str(tmp / "wine"), "WINEDEBUG": "-all"}
    return env


def run_host(hosts, platform, library, args, tmp):
    exe, runner = hosts[platform]
    path = str(library)
    if runner and "wine" in runner[0]:
        path = "Z:" + path.replace("/", "\\")
    run = subprocess.run([*runner, str(exe), path, *args], capture_output=True, text=True,
                         env=env_for(runner, tmp), cwd=exe.parent, timeout=600)
    assert run.returncode == 0, (platform, run.stderr)
    return run


def table(stdout):
    lines = stdout.strip().splitlines()
    return lines[0], np.array([[float(x) for x in line.split(",")] for line in lines[1:]])


def case(model, version):
    """The host's arguments for `model`'s standard case: the paper's fault
    at 50 % for the car, a road or controller with one parameter set; every
    Real output read."""
    by_name = {v.name: v for v in model.modelVariables}
    if "fault_reduction" in by_name:
        sets = {"fault_reduction": 0.5}
    elif "road_gd0" in by_name:
        sets = {"road_gd0": 1e-4, "road_amplitude": 0.01}
    else:
        sets = {"c_sky": 2500.0, "vel_corner1": 0.3, "defl_rate2": -0.2}
    outputs = [v for v in model.modelVariables if v.causality == "output" and v.type in ("Real", "Float64")]
    args = [a for n, x in sets.items() for a in ("--set", f"{by_name[n].valueReference}={x!r}")]
    args += [a for v in outputs for a in ("--out", str(v.valueReference))]
    token = model.guid if version == 2 else model.instantiationToken
    states = len(model.derivatives)
    return token, states, args


@pytest.mark.parametrize("name", FMUS)
def test_each_platform_runs_the_fmu_on_its_own_code_and_agrees_with_linux_x86_64(name, hosts, unzipped, tmp_path):
    folder = unzipped[name]
    model = read_model_description(str(folder))
    version = 2 if model.fmiVersion.startswith("2") else 3
    token, states, args = case(model, version)
    interfaces = ["cs", "me"] if states else ["cs"]
    assert hosts, "no platform's host could be built"
    for interface in interfaces:
        runs = {}
        for platform in hosts:
            folder_name = PLATFORMS[platform][version - 2]
            library = folder / "binaries" / folder_name / f"{model.coSimulation.modelIdentifier}.{'dll' if 'win' in folder_name or 'windows' in folder_name else 'so'}"
            assert library.exists(), library
            run = run_host(hosts, platform, library, [str(version), interface, token, str(states), *args], tmp_path)
            assert "the restored state runs to the same end, bit for bit" in run.stderr, (platform, run.stderr)
            assert re.search(rf"refused with an error: fmi{version}\w+: \w+ is a fixed parameter: "
                             rf"set it before fmi{version}ExitInitializationMode", run.stderr), (platform, run.stderr)
            runs[platform] = table(run.stdout)
        header, reference = runs["Linux x86-64"]
        assert reference.shape[0] == 4001 and np.isfinite(reference).all()
        assert np.abs(reference[:, 1:]).max() > 0, "the case gives outputs"
        scale = np.maximum(1.0, np.abs(reference[:, 1:]).max(axis=0))
        for platform, (other_header, values) in runs.items():
            assert other_header == header and values.shape == reference.shape, platform
            worst = (np.abs(values[:, 1:] - reference[:, 1:]) / scale).max()
            assert worst <= TOLERANCE, (name, interface, platform, worst)


def documented_platforms(folder):
    html = (folder / "documentation/index.html").read_text()
    return sorted(re.findall(r"<li><code>binaries/([^<]+)</code>", html))


@pytest.mark.parametrize("name", FMUS)
def test_the_documented_platforms_are_the_archives_folders(name, unzipped):
    folder = unzipped[name]
    in_archive = sorted(p.name for p in (folder / "binaries").iterdir())
    assert documented_platforms(folder) == in_archive
    version = 2 if "fmi3" not in name else 3
    every = sorted(p[version - 2] for p in PLATFORMS.values())
    if os.environ.get("CI"):
        assert in_archive == every, "CI builds every platform"
    # The book's table names the same folders.
    book = (ROOT / "docs/fmu.md").read_text()
    rows = re.findall(r"^\| (Linux x86-64|Windows x86-64|Linux ARM64) \| `([^`]+)` \| `([^`]+)` \|", book, re.M)
    assert sorted(r[version - 1] for r in rows) == every


def test_the_systems_carry_the_same_platforms(unzipped):
    systems = fmu_path("suspension.fmu").parent.parent / "systems"
    archives = sorted(systems.glob("*.ssp"))
    assert archives, f"no SSP archive in {systems}: run `cargo xtask bundle` first"
    for archive in archives:
        with zipfile.ZipFile(archive) as ssp:
            inner = [n for n in ssp.namelist() if n.endswith(".fmu")]
            assert inner, archive
            for name in inner:
                with zipfile.ZipFile(io.BytesIO(ssp.read(name))) as fmu:
                    folders = {n.split("/")[1] for n in fmu.namelist() if n.startswith("binaries/")}
                alone = {p.name for p in (unzipped[pathlib.PurePath(name).name] / "binaries").iterdir()}
                assert folders == alone, (archive, name, folders, alone)
                if os.environ.get("CI"):
                    assert len(folders) == len(PLATFORMS), (archive, name, folders)
