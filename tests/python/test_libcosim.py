"""The SSP in OSP libcosim (libcosimpy): both FMUs instantiated, connected, stepped to 100 s.

libcosim steps the instances in parallel (fixed_step_algorithm) and transfers outputs to inputs
after each step, so the plant integrates [t_k, t_k + h] with the tau the controller computed from
the plant outputs of t_{k-1}: a one-step delay compared with our Gauss-Seidel master. The paper's
accuracy claim (late RMS < 1e-4 on every axis) must survive that delay; the threshold is NOT
loosened for libcosim: a failure here is a finding to report.

Below, the three-FMU SSP (with uuv_thrusters) in libcosim against the Jacobi fmpy master with
thrusters_fmu, and both SSPs bit for bit against it at an exact step (uuvfmu.cosim.EXACT_STEP).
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


# ---------------------------------------------------------------------------------------------
# The three-FMU SSP (uuvfmu.ssp with thrusters_fmu: controller tau -> thrusters tau_cmd,
# thrusters tau -> plant tau, wired by uuvfmu.wiring) in libcosim, against the fmpy master with
# thrusters_fmu and coupling="jacobi".
#
# libcosim transfers the connections in initialization and after every step, all at once, so
# the thrusters integrate [t_k, t_k + h] with the controller's tau read at t_k (computed from the
# plant outputs of t_{k-1}), and the plant with the thrusters' tau of t_k (no direct
# feedthrough). The Jacobi master does the same calls on the same values (its k = 0 is
# Gauss-Seidel, as libcosim's initial transfer). Two differences remain, both known:
#  * time: libcosim counts integer nanoseconds, the master t_k = k h; at h = 1 ms the two differ
#    by an ulp at some t_k, and the FMUs evaluate the reference and the disturbance at their own
#    time, so the runs agree to round-off only (bound 1e-9 as in the two-FMU test above;
#    measured 5.3e-11 m over 20 s). At uuvfmu.cosim.EXACT_STEP (2^-9 s) they are the same
#    doubles, and so is every recorded value.
#  * the master's last sample t_N is Gauss-Seidel (it gives the controller the plant outputs of
#    t_N before reading it), libcosim's is Jacobi: the controller's outputs at t_N are left out.

LOOPS = {"two FMUs": False, "three FMUs": True}
T_CMP = 20.0


def _jacobi_master(plant_fmu, controller_fmu, thrusters_fmu, t_end, h):
    from uuvfmu.master import run_closed_loop
    return run_closed_loop(plant_fmu, controller_fmu, 1, t_end=t_end, h=h, coupling="jacobi",
                           thrusters_fmu=thrusters_fmu)


@pytest.fixture(scope="module")
def cosim3(plant_fmu, controller_fmu, thrusters_fmu, tmp_path_factory):
    from uuvfmu.cosim import run_ssp
    from uuvfmu.ssp import SSP_THRUSTERS, build_ssp
    path = build_ssp(plant_fmu, controller_fmu, tmp_path_factory.mktemp("ssp3") / SSP_THRUSTERS, mode=1,
                     t_end=T_END, h=H, thrusters_fmu=thrusters_fmu)
    with timed(f"libcosim three-FMU SSP, FTDSMC, {T_CMP:g} s at {H:g} s"):
        return run_ssp(path, t_end=T_CMP, h=H)


def test_three_fmus_instantiated(cosim3):
    assert cosim3.n_slaves == 3
    assert set(cosim3.slaves) == {"plant", "controller", "thrusters"}


def test_three_fmus_track_through_the_thrusters(cosim3, thrusters_fmu):
    """The controller's tau reaches the plant only through the thrusters: FTDSMC tracks (late
    RMS of eta - eta_d below 1e-3, the bound of test_thrusters.py), the thrusts stay within
    their limits (+-1e-12), the thrusters' tau is not the controller's."""
    eta, eta_d = cosim3.vector("plant", "eta"), cosim3.vector("controller", "eta_d")
    late = cosim3.t >= 0.5 * T_CMP
    rms = np.sqrt(np.mean((eta - eta_d)[late] ** 2, axis=0))
    print("libcosim with thrusters: FTDSMC late RMS of eta - eta_d", rms)
    assert np.all(rms < 1e-3), rms
    vs = names.variables(thrusters_fmu)
    fwd = np.array([float(vs[nm].start) for nm in names.vector_names(thrusters_fmu, "forward_max", 8)])
    rev = np.array([float(vs[nm].start) for nm in names.vector_names(thrusters_fmu, "reverse_max", 8)])
    thrust = cosim3.vector("thrusters", "thrust", 8)
    assert np.all(thrust <= fwd + 1e-12) and np.all(thrust >= -rev - 1e-12)
    assert not np.array_equal(cosim3.vector("thrusters", "tau"), cosim3.vector("controller", "tau"))


def test_three_fmus_are_the_jacobi_master_with_thrusters(cosim3, plant_fmu, controller_fmu, thrusters_fmu):
    """At the paper's 1 ms: libcosim equals the master with thrusters_fmu and coupling="jacobi"
    to round-off (1e-9 in eta, as the two-FMU comparison; the time arithmetic differs, see above)."""
    with timed(f"fmpy master with thrusters, FTDSMC, jacobi coupling, {T_CMP:g} s"):
        j = _jacobi_master(plant_fmu, controller_fmu, thrusters_fmu, T_CMP, H)
    d, n = results.max_abs_diff(j, H, cosim3.t, cosim3.vector("plant", "eta"))
    print("libcosim three FMUs vs jacobi master with thrusters: max |d eta|", d)
    assert n == int(round(T_CMP / H))
    assert np.all(d <= 1e-9), d


@pytest.mark.parametrize("loop", list(LOOPS))
def test_libcosim_is_the_jacobi_master_bit_for_bit_at_an_exact_step(loop, plant_fmu, controller_fmu,
                                                                      thrusters_fmu, tmp_path):
    """At EXACT_STEP (2^-9 s) libcosim's time points are the master's doubles, and every recorded
    signal of the SSP, two FMUs or three, equals the Jacobi master's bit for bit (the
    controller's outputs up to t_{N-1}, see above)."""
    from uuvfmu.cosim import EXACT_STEP, run_ssp
    from uuvfmu.ssp import build_ssp
    h = EXACT_STEP
    thr = thrusters_fmu if LOOPS[loop] else None
    path = build_ssp(plant_fmu, controller_fmu, tmp_path / "loop.ssp", mode=1, t_end=T_CMP, h=h,
                     thrusters_fmu=thr)
    with timed(f"libcosim SSP, {loop}, FTDSMC, {T_CMP:g} s at 2^-9 s"):
        r = run_ssp(path, t_end=T_CMP, h=h)
    j = _jacobi_master(plant_fmu, controller_fmu, thr, T_CMP, h)
    n = int(round(T_CMP / h))
    assert np.array_equal(r.t, j.t[1:])                 # libcosim records t_1..t_N
    pairs = [("plant.eta", r.vector("plant", "eta"), j.eta[1:]),
             ("plant.nu", r.vector("plant", "nu"), j.nu[1:])]
    pairs += [(f"controller.{b}", r.vector("controller", b)[:-1], getattr(j, b)[1:n])
              for b in ("tau", "e", "s", "eta_d")]
    if thr is not None:
        pairs += [("thrusters.tau", r.vector("thrusters", "tau"), j.tau_applied[1:]),
                  ("thrusters.thrust", r.vector("thrusters", "thrust", 8), j.thrust[1:]),
                  ("thrusters.power", r.scalar("thrusters", "power"), j.power[1:]),
                  ("thrusters.alpha", r.scalar("thrusters", "alpha"), j.alpha[1:])]
    for label, x, ref in pairs:
        print(f"  {loop}: libcosim {label} vs jacobi master: max |d| = {np.max(np.abs(x - ref)):.3e}")
        assert results._same_bits(x, ref), label
