"""Two system simulators step the FMU: libcosim (through libcosimpy, times in
integer nanoseconds) and ecos (through ecospy). Both must give fmpy's numbers
at the same step size."""

import numpy as np
from ecospy import EcosSimulation, EcosSimulationStructure
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from conftest import reference_run

STEPS = 3000  # 30 s at 10 ms: through the fault at 20 s
REDUCTION = 0.6


def assert_same_as_fmpy(fmu, values):
    _, expected = reference_run(fmu, REDUCTION, STEPS)
    values = np.asarray(values)
    assert values.shape == expected.shape
    scale = np.max(np.abs(expected))
    # Masters keep time differently (sums of steps, nanoseconds): only
    # rounding of the time may differ.
    np.testing.assert_allclose(values, expected, rtol=0, atol=1e-9 * scale)
    # The comparison spans a faulty car: the same as a healthy one before
    # the fault at 20 s (the 2000th sample, whose output already has it),
    # far from it from then on.
    _, healthy = reference_run(fmu, 0.0, STEPS)
    np.testing.assert_allclose(values[:1999], healthy[:1999], rtol=0, atol=1e-9 * scale)
    assert np.max(np.abs(values[1999:] - healthy[1999:])) > 0.05 * scale


def test_libcosim_steps_the_fmu_like_fmpy(fmu):
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=10_000_000)  # ns
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name="car"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    execution.real_initial_value(index, refs["fault_reduction"], REDUCTION)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    values = []
    for _ in range(STEPS):
        assert execution.step()
        values.append(observer.last_real_values(index, [refs["acc_corner1"]])[0])
    assert_same_as_fmpy(fmu, values)


def test_ecos_steps_the_fmu_like_fmpy(fmu):
    structure = EcosSimulationStructure()
    structure.add_model("car", fmu)
    structure.add_parameter_set("faulty", {"car::fault_reduction": REDUCTION})
    values = []
    with EcosSimulation(structure=structure, step_size=0.01) as sim:
        sim.init(parameter_set="faulty")
        for _ in range(STEPS):
            sim.step()
            values.append(sim.get_real("car::acc_corner1"))
        sim.terminate()
    assert_same_as_fmpy(fmu, values)
