"""fmpy.simulate_fmu of the container FMU (plant + controller inside fmpy's container runtime).

Tolerance: the runtime (parallelDoStep=False) steps both FMUs from t_k with the inputs they hold,
then propagates the connections in list order; ours lists plant->controller before
controller->plant, so the controller's inputs are set before its direct-feedthrough tau is read
and the plant holds tau_k = f(plant outputs at t_k) over [t_k, t_k + h]: exactly the data flow of
the Gauss-Seidel protocol (see uuvfmu/container.py). The same arithmetic in the same order gives
the same doubles, so the bound is round-off: 1e-9 (1 + |eta|), like the Rust comparison. A one-step
delay (Jacobi) would show up as differences of order 1e-4..1e-3 m in the transient.
"""
import numpy as np
import pytest

from conftest import H, T_END, timed
from uuvfmu import compare, results

TOL = 1e-9


@pytest.fixture(scope="module")
def container_run(container_path, plant_fmu):
    with timed(f"fmpy container FMU, FTDSMC, {T_END:g} s at {H:g} s"):
        return compare.container_eta(container_path, plant_fmu, T_END, H)


def test_runs_to_the_end(container_run):
    t, eta, _ = container_run
    assert t[-1] == pytest.approx(T_END)
    assert np.all(np.isfinite(eta))


def test_matches_fmpy_master(container_run, ftdsmc_run):
    t, eta, _ = container_run
    k, x = results.align(ftdsmc_run.t, H, t, eta)
    assert len(k) == len(ftdsmc_run.t)
    d = np.abs(x - ftdsmc_run.eta[k])
    print("container vs fmpy master: max |d eta| per axis", d.max(axis=0))
    assert np.all(d <= TOL * (1.0 + np.abs(ftdsmc_run.eta[k]))), d.max(axis=0)
