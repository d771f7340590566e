"""The same SSP in fmpy.ssp.simulate_ssp, to the end of the paper horizon.

simulate_ssp ignores the SSD's ParameterBindings and applies only its `parameter_set` argument,
so the test passes the SSD's own values (uuvfmu.ssp.fmpy_parameter_set), typed. Its coupling is
Jacobi (one step of delay in tau, like libcosim), its time accumulated.
"""
import numpy as np
import pytest

from conftest import H, T_END, timed
from uuvfmu import names


@pytest.fixture(scope="module")
def ssp_result(ssp_path):
    from fmpy.ssp.simulation import simulate_ssp
    from uuvfmu.ssp import fmpy_parameter_set
    ps = fmpy_parameter_set(ssp_path)
    assert any(p.name.startswith("controller.") for p in ps.parameters)
    with timed(f"fmpy.ssp simulate_ssp, FTDSMC, {T_END:g} s at {H:g} s"):
        return simulate_ssp(str(ssp_path), start_time=0.0, stop_time=T_END, step_size=H, parameter_set=ps)


def test_runs_to_the_end(ssp_result):
    assert ssp_result["time"][-1] >= T_END - 1.5 * H
    assert len(ssp_result) >= int(round(T_END / H))


def test_results_finite(ssp_result):
    for name in ssp_result.dtype.names:
        assert np.all(np.isfinite(ssp_result[name])), name


def test_loop_closed(ssp_result, plant_fmu, controller_fmu):
    e = np.column_stack([ssp_result["controller." + n] for n in names.vector_names(controller_fmu, "e")])
    late = ssp_result["time"] >= 0.5 * T_END
    rms = np.sqrt(np.mean(e[late] ** 2, axis=0))
    print("fmpy.ssp FTDSMC late RMS", rms)
    assert np.all(np.abs(e[-1]) < 0.02), e[-1]
