"""ISO 8608 roads and the driver's seat, as an importer sees them: the road
heights the FMU reports have the class's spectrum, and a seed gives the same
road in fmpy, ecos and libcosim, on any thread."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from ecospy import EcosSimulation, EcosSimulationStructure
from fmpy import simulate_fmu
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

V = 10.0  # m/s, the default speed
H = 0.01  # s: one road sample every 0.1 m
PERIOD = 1024.0  # m, after which the generated road repeats
N0 = 0.1
GD0 = {1: 16e-6, 3: 256e-6}  # classes A and C


def simulate(fmu, start_values, stop_time, output):
    result = simulate_fmu(
        fmu,
        fmi_type="CoSimulation",
        stop_time=stop_time,
        output_interval=H,
        start_values=start_values,
        output=output,
    )
    return result


def welch(x, ds, segment, hop):
    """One-sided Welch PSD (Hann) of a periodic record, with segments that
    wrap around and start every `hop` samples. The cross terms of two lines
    cancel over the starts unless the lines lie a multiple of len(x) / hop
    apart; a hop of 1/16 segment puts those pairs 16 bins apart, outside the
    window's main lobe, so the estimate hardly scatters."""
    window = np.hanning(segment + 1)[:-1]
    starts = range(0, len(x), hop)
    segments = [np.take(x, np.arange(s, s + segment), mode="wrap") * window for s in starts]
    power = np.mean([np.abs(np.fft.rfft(s)) ** 2 for s in segments], axis=0)
    n = np.fft.rfftfreq(segment, ds)
    return n[1:], 2.0 * power[1:] * ds / np.sum(window**2)


@pytest.mark.parametrize("road_class", [1, 3])
def test_the_road_under_the_wheels_has_the_class_spectrum(fmu, road_class):
    steps = int(round(PERIOD / V / H))
    result = simulate(
        fmu,
        {"road_class": road_class, "road_seed": 21, "road_amplitude": 0.0},
        steps * H,
        ["road1", "road2"],
    )
    gd0 = GD0[road_class]
    fits = []
    for channel in ["road1", "road2"]:
        x = result[channel][:steps]
        # 512 m segments every 32 m; bins whose main lobe (two bins either
        # side) lies in the band, together spanning it.
        n, g = welch(x - x.mean(), V * H, 5120, 320)
        df = n[0]
        band = (n - 2 * df >= 0.011) & (n + 2 * df <= 2.83)
        expected = gd0 * (n[band] / N0) ** -2
        ratio = g[band] / expected
        # ISO 8608 classes are a factor of 4 apart in Gd(n0); 5 % per bin is
        # what the dense overlap leaves: the window's bias on the n^-2 curve
        # (1.6 % at the lowest bin) and the scatter.
        assert np.all(np.abs(ratio - 1) < 0.05), f"{channel}: worst {np.max(np.abs(ratio - 1)):.3f}"
        fits.append(np.exp(np.mean(np.log(g[band] * (n[band] / N0) ** 2))))
    assert abs(np.mean(fits) / gd0 - 1) < 0.01, fits
    # Independent tracks left and right. The n^-2 spectrum puts most of the
    # variance in a few long waves, so the heights of two independent tracks
    # may still correlate by chance; their increments, nearly white, may not.
    rho = np.corrcoef(np.diff(result["road1"]), np.diff(result["road2"]))[0, 1]
    assert abs(rho) < 0.05, rho


ROUGH = {"road_class": 3, "road_seed": 11, "fault_reduction": 0.5}
STEPS = 2500


@pytest.fixture(scope="module")
def rough_fmpy(fmu):
    result = simulate(fmu, ROUGH, STEPS * H, ["road1", "road4", "acc_seat"])
    return {c: result[c][1:] for c in ["road1", "road4", "acc_seat"]}


def assert_same(expected, got):
    for channel, values in expected.items():
        values = np.asarray(values)
        got_values = np.asarray(got[channel])
        assert got_values.shape == values.shape, channel
        np.testing.assert_allclose(got_values, values, rtol=0, atol=1e-9 * np.max(np.abs(values)))


def test_a_seed_gives_one_road_on_every_thread(fmu, rough_fmpy):
    with ThreadPoolExecutor(max_workers=3) as pool:
        runs = list(pool.map(lambda _: simulate(fmu, ROUGH, STEPS * H, list(rough_fmpy)), range(3)))
    for result in runs:
        assert_same(rough_fmpy, {c: result[c][1:] for c in rough_fmpy})
    other = simulate(fmu, {**ROUGH, "road_seed": 12}, STEPS * H, ["road1"])
    assert not np.allclose(other["road1"][1:], rough_fmpy["road1"])


def test_ecos_sees_the_same_rough_road(fmu, rough_fmpy):
    structure = EcosSimulationStructure()
    structure.add_model("car", fmu)
    structure.add_parameter_set("rough", {f"car::{k}": v for k, v in ROUGH.items()})
    got = {c: [] for c in rough_fmpy}
    with EcosSimulation(structure=structure, step_size=H) as sim:
        sim.init(parameter_set="rough")
        for _ in range(STEPS):
            sim.step()
            for c in got:
                got[c].append(sim.get_real(f"car::{c}"))
        sim.terminate()
    assert_same(rough_fmpy, got)


def test_libcosim_sees_the_same_rough_road(fmu, rough_fmpy):
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=10_000_000)
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name="car"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    execution.integer_initial_value(index, refs["road_class"], ROUGH["road_class"])
    execution.integer_initial_value(index, refs["road_seed"], ROUGH["road_seed"])
    execution.real_initial_value(index, refs["fault_reduction"], ROUGH["fault_reduction"])
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    got = {c: [] for c in rough_fmpy}
    for _ in range(STEPS):
        assert execution.step()
        values = observer.last_real_values(index, [refs[c] for c in got])
        for c, v in zip(got, values):
            got[c].append(v)
    assert_same(rough_fmpy, got)


def test_the_seat_over_a_wheel_moves_as_that_corner(fmu):
    result = simulate(
        fmu,
        {"road_class": 2, "seat_x": 1.2, "seat_y": 0.7},  # over the front-left wheel
        5.0,
        ["acc_seat", "acc_corner1"],
    )
    np.testing.assert_allclose(result["acc_seat"], result["acc_corner1"], rtol=0, atol=1e-12)
    driver = simulate(fmu, {"road_class": 2}, 5.0, ["acc_seat", "acc_corner1", "acc_body"])
    assert not np.allclose(driver["acc_seat"], driver["acc_corner1"])
    assert not np.allclose(driver["acc_seat"], driver["acc_body"])


def kick(result, wheel):
    """A wheel's peak acceleration in the first 0.1 s over its r.m.s. in the
    10 s after: a drop onto the road shows as a peak no later second has."""
    acc = result[f"acc_wheel{wheel}"]
    return np.max(np.abs(acc[:11])) / np.sqrt(np.mean(acc[10:1010] ** 2))


@pytest.mark.parametrize("road_class", [2, 3, 5])
@pytest.mark.parametrize("speed", [10.0, 25.0])
def test_a_run_starts_at_rest_on_the_road_unless_the_car_is_dropped(fmu, road_class, speed):
    wheels = range(1, 5)
    output = [f"{q}{i}" for q in ("y", "road", "acc_wheel") for i in wheels]
    start = {"road_amplitude": 0.0, "road_class": road_class, "road_seed": 1, "V": speed}
    on_road = simulate(fmu, start, 10.1, output)  # the default
    dropped = simulate(fmu, {**start, "start_on_road": False}, 10.1, output)
    for i in wheels:
        assert abs(on_road[f"y{i}"][0] - on_road[f"road{i}"][0]) < 1e-4, f"wheel {i}"
        assert kick(on_road, i) <= 3.0, f"wheel {i}: {kick(on_road, i):.2f}"
        assert dropped[f"y{i}"][0] == 0.0
    # The rear wheels, a wheelbase behind, start on the road where it is not 0.
    assert max(abs(dropped["road3"][0]), abs(dropped["road4"][0])) > 1e-3


def test_a_run_in_starts_the_car_as_one_already_driving(fmu):
    """On the paper's smooth sine road a car at rest on the road still kicks:
    a driving car's wheels and body move. Five seconds of road driven
    before the start take it away."""
    output = [f"acc_wheel{i}" for i in range(1, 5)]
    at_rest = simulate(fmu, {"start_on_road": True}, 10.1, output)
    run_in = simulate(fmu, {"start_on_road": True, "run_in": 5.0}, 10.1, output)
    assert max(kick(at_rest, i) for i in range(1, 5)) > 5.0
    assert max(kick(run_in, i) for i in range(1, 5)) <= 3.0
