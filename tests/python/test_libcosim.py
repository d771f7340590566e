"""The SSP in OSP libcosim (libcosimpy): both FMUs instantiated, connected, stepped to 100 s.

libcosim steps the instances in parallel (fixed_step_algorithm) and transfers outputs to inputs
after each step, so the plant integrates [t_k, t_k + h] with the tau the controller computed from
the plant outputs of t_{k-1}: a one-step delay compared with our Gauss-Seidel master. The paper's
accuracy claim (late RMS < 1e-4 on every axis) must survive that delay; the threshold is NOT
loosened for libcosim: a failure here is a finding to report.
"""
import numpy as np
import pytest

from conftest import H, T_END, timed
from uuvfmu import names, results


@pytest.fixture(scope="module")
def cosim(ssp_path):
    from uuvfmu.cosim import run_ssp
    with timed(f"libcosim SSP, FTDSMC, {T_END:g} s at {H:g} s"):
        return run_ssp(ssp_path, t_end=T_END, h=H)


def test_both_instantiated(cosim):
    assert cosim.n_slaves == 2
    assert set(cosim.slaves) == {"plant", "controller"}
    assert None not in cosim.slaves.values()


def test_stepped_to_the_end(cosim):
    n = int(round(T_END / H))
    assert len(cosim.t) == n, len(cosim.t)
    assert cosim.t[0] == pytest.approx(H)
    assert cosim.t[-1] == pytest.approx(T_END)


def test_connected(cosim, plant_fmu):
    eta = cosim.vector("plant", "eta")
    tau = cosim.vector("controller", "tau")
    e = cosim.vector("controller", "e")
    assert np.all(np.isfinite(eta)) and np.all(np.isfinite(tau))
    # tau reaches the plant: the plant moves from eta(0) = 0 to the reference (|y|, |z| ~ 1 m)
    assert np.max(np.abs(eta[:, 1])) > 0.5 and np.max(np.abs(eta[:, 2])) > 0.5
    # eta reaches the controller: its error shrinks from the initial [0, -1, -1, .2, -.2]
    assert np.all(np.abs(e[-1]) < 0.02)


def test_ftdsmc_late_rms_below_1e_4(cosim):
    """Tracking error at t_k = plant eta(t_k) - controller eta_d(t_k) (both read after the step
    to t_k). The controller's own output e at t_k is eta(t_{k-1}) - eta_d(t_k) in this exchange
    (its inputs are one step old), biased by about |eta_dot| h ~ 2e-5: printed, not asserted.
    Scratch run of the uuv library with this exchange (one-step-delayed measurement): late RMS
    [2.6e-5, 7.2e-6, 1.3e-5, 3.4e-5, 1.8e-5], the same as Gauss-Seidel to 2-3 digits."""
    eta = cosim.vector("plant", "eta")
    eta_d = cosim.vector("controller", "eta_d")
    late = cosim.t >= 0.5 * T_END
    rms = np.sqrt(np.mean((eta - eta_d)[late] ** 2, axis=0))
    rms_e_output = np.sqrt(np.mean(cosim.vector("controller", "e")[late] ** 2, axis=0))
    print("libcosim FTDSMC late RMS of eta - eta_d", rms, "; of the controller's e output", rms_e_output)
    assert np.all(rms < 1e-4), rms


def test_difference_to_fmpy_master_reported(cosim, ftdsmc_run):
    d, n = results.max_abs_diff(ftdsmc_run, H, cosim.t, cosim.vector("plant", "eta"))
    print(f"libcosim vs fmpy master: max |d eta| = {d} over {n} samples (one-step-delay coupling)")
    assert n == len(cosim.t) and np.all(np.isfinite(d))


def test_libcosim_is_the_one_step_delay_jacobi_exchange(cosim, plant_fmu, controller_fmu):
    """The coupling claim itself: libcosim equals our master run with coupling="jacobi" (plant
    gets the controller output computed from the plant outputs of t_{k-1}) to round-off.
    20 s are enough and keep the session to one full fmpy run per controller."""
    from uuvfmu.master import run_closed_loop
    t_cmp = 20.0
    with timed(f"fmpy master, FTDSMC, jacobi coupling, {t_cmp:g} s"):
        j = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=t_cmp, h=H, coupling="jacobi")
    m = cosim.t <= t_cmp + 0.25 * H
    d, n = results.max_abs_diff(j, H, cosim.t[m], cosim.vector("plant", "eta")[m])
    print("libcosim vs jacobi master: max |d eta|", d)
    assert n == int(round(t_cmp / H))
    assert np.all(d <= 1e-9), d
