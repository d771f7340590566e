"""The SSP in OSP libcosim (libcosimpy): both FMUs instantiated, connected, stepped to 100 s.

libcosim steps the instances in parallel (fixed_step_algorithm) and transfers outputs to inputs
after each step, so the plant integrates [t_k, t_k + h] with the tau the controller computed from
the plant outputs of t_{k-1}: a one-step delay compared with our Gauss-Seidel master. The paper's
accuracy claim (late RMS < 1e-4 on every axis) must survive that delay; the threshold is NOT
loosened for libcosim: a failure here is a finding to report.

Below, the three-FMU SSP (with uuv_thrusters) in libcosim against the Jacobi fmpy master with
thrusters_fmu, and both SSPs bit for bit against it at an exact step (uuvfmu.cosim.EXACT_STEP);
then the SSP with the tau_applied wiring, which libcosim's exchange makes another loop than the
Jacobi master's: bit for bit against a parallel master written out from uuvfmu.wiring.
"""
import numpy as np
import pytest

from conftest import H, T_END, timed
from uuvfmu import names, results, wiring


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


# ---------------------------------------------------------------------------------------------
# The tau_applied wiring (uuvfmu.ssp with tau_applied=True: also thrusters tau_alloc -> controller
# tau_applied, the controller's tau_applied_wired = true) in libcosim.
#
# tau_alloc is a direct feedthrough of the thrusters' tau_cmd, and libcosim reads every output
# after a step before it sets any input: the controller steps from t_k with the tau_alloc of the
# command the thrusters held over [t_(k-1), t_k]. The Jacobi master (uuvfmu.master and
# uuv_master::ClosedLoop, coupling "jacobi") reads tau_alloc after setting the new command, so
# with this wiring it is not libcosim's exchange. `parallel_master` below makes libcosim's: a
# master written out from uuvfmu.wiring's links that reads every connected output before it sets
# any input. Without the wiring it is the Jacobi master (test below), with it libcosim, bit for
# bit at EXACT_STEP (and, started as fmpy.ssp starts, fmpy.ssp: test_ssp_fmpy.py).

# thruster 5 failed from the start: where the wiring matters (docs/DEMO.md, "Failures")
FAILED_5 = {"thruster_failed": 5}
T_TAU = 8.0


def parallel_master(plant_fmu, controller_fmu, thrusters_fmu, t_end, h, record, thruster_params=None,
                    tau_applied=False, zero_start=False):
    """The paper scenario's FTDSMC loop of uuvfmu.wiring.links (FMI 2.0 FMUs, fmpy FMU2Slave) in
    a parallel exchange: at each t_k every component steps from t_k with the inputs it holds,
    then every connected output and the `record`ed variables ("component.variable") are read,
    and only then are the inputs set. Before the first step as libcosim starts (the read-then-set
    done once per component, which settles the chain from the plant to the controller's
    tau_applied), or with `zero_start` as fmpy.ssp starts (no transfer: every input holds 0).
    Returns {"component.variable": values at t_1..t_N}."""
    from uuvfmu import scenario
    from uuvfmu.master import open_slave, set_values
    fmus = {c: str(f) for c, f in wiring.component_fmus(plant_fmu, controller_fmu, thrusters_fmu).items()}
    conns = wiring.scalar_connections(wiring.links(thrusters=thrusters_fmu is not None, tau_applied=tau_applied),
                                      fmus)
    params = scenario.scenario_params(fmus["plant"], fmus["controller"], mode=1)
    params["controller"].update(scenario.expand(fmus["controller"], wiring.controller_parameters(tau_applied)))
    if thrusters_fmu is not None:
        params["thrusters"] = scenario.expand(fmus["thrusters"], dict(thruster_params or {}))
    vrs = {c: names.variables(f) for c, f in fmus.items()}
    # per component: the value references read after a step (connected outputs, then recorded)
    reads = {c: [] for c in fmus}
    for a, an, _, _ in conns:
        reads[a].append(an)
    for key in record:
        c, nm = key.split(".", 1)
        reads[c].append(nm)
    reads = {c: list(dict.fromkeys(nms)) for c, nms in reads.items()}
    slaves = {}
    try:
        for c, f in fmus.items():
            s = slaves[c] = open_slave(f, c)
            s.setupExperiment(startTime=0.0, stopTime=t_end)
            s.enterInitializationMode()
            set_values(s, f, params[c])
            s.exitInitializationMode()

        def read():
            return {(c, nm): v for c, nms in reads.items()
                    for nm, v in zip(nms, slaves[c].getReal([vrs[c][nm].valueReference for nm in nms]))}

        def transfer(values):
            for b in fmus:
                pairs = [(vrs[b][bn].valueReference, values[(a, an)]) for a, an, bb, bn in conns if bb == b]
                if pairs:
                    slaves[b].setReal([vr for vr, _ in pairs], [v for _, v in pairs])

        if not zero_start:
            for _ in fmus:
                transfer(read())
        n = int(round(t_end / h))
        out = {key: np.empty(n) for key in record}
        for k in range(n):
            for s in slaves.values():
                s.doStep(k * h, h)
            values = read()
            for key in record:
                out[key][k] = values[tuple(key.split(".", 1))]
            transfer(values)
        for s in slaves.values():
            s.terminate()
    finally:
        for s in slaves.values():
            s.freeInstance()
    return out


@pytest.fixture(scope="module")
def cosim_tau_applied(plant_fmu, controller_fmu, thrusters_fmu, tmp_path_factory):
    """libcosim, the tau_applied SSP with thruster 5 failed, T_TAU s at EXACT_STEP, recording
    every default signal and the thrusters' tau_alloc."""
    from uuvfmu.cosim import DEFAULT_RECORD, EXACT_STEP, run_ssp
    from uuvfmu.ssp import SSP_TAU_APPLIED, build_ssp
    path = build_ssp(plant_fmu, controller_fmu, tmp_path_factory.mktemp("ssp_tau") / SSP_TAU_APPLIED, mode=1,
                     t_end=T_TAU, h=EXACT_STEP, thrusters_fmu=thrusters_fmu, thruster_params=FAILED_5,
                     tau_applied=True)
    record = {**DEFAULT_RECORD, "thrusters": (*DEFAULT_RECORD["thrusters"], "tau_alloc")}
    with timed(f"libcosim tau_applied SSP, FTDSMC, thruster 5 failed, {T_TAU:g} s at 2^-9 s"):
        return run_ssp(path, t_end=T_TAU, h=EXACT_STEP, record=record)


def test_the_parallel_master_without_the_wiring_is_the_jacobi_master(plant_fmu, controller_fmu, thrusters_fmu):
    """The reference below is the exchange the tests above establish for libcosim: without the
    tau_applied wiring it equals the Jacobi master bit for bit (thruster 5 failed, 2 s)."""
    from uuvfmu.cosim import EXACT_STEP
    t_end, h = 2.0, EXACT_STEP
    keys = [f"plant.eta[{i}]" for i in range(1, 6)] + [f"thrusters.thrust[{i}]" for i in range(1, 9)]
    ref = parallel_master(plant_fmu, controller_fmu, thrusters_fmu, t_end, h, keys, FAILED_5)
    from uuvfmu.master import run_closed_loop
    j = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=t_end, h=h, coupling="jacobi",
                        thrusters_fmu=thrusters_fmu, thruster_params=FAILED_5)
    assert results._same_bits(np.column_stack([ref[k] for k in keys[:5]]), j.eta[1:])
    assert results._same_bits(np.column_stack([ref[k] for k in keys[5:]]), j.thrust[1:])


def test_the_tau_applied_ssp_in_libcosim_is_the_parallel_master_bit_for_bit(
        cosim_tau_applied, plant_fmu, controller_fmu, thrusters_fmu):
    """Every recorded signal (plant eta, nu; controller e, tau, eta_d, s; thrusters tau, thrust,
    power, alpha, tau_alloc) at every t_1..t_N: libcosim applied the SSD's tau_applied_wired =
    true and the tau_alloc -> tau_applied connections."""
    from uuvfmu.cosim import EXACT_STEP
    r = cosim_tau_applied
    assert set(r.slaves) == {"plant", "controller", "thrusters"}
    keys = sorted(r.series)
    assert {f"thrusters.tau_alloc[{i}]" for i in range(1, 6)} <= set(keys)
    ref = parallel_master(plant_fmu, controller_fmu, thrusters_fmu, T_TAU, EXACT_STEP, keys, FAILED_5,
                          tau_applied=True)
    assert np.array_equal(r.t, np.arange(1, len(r.t) + 1) * EXACT_STEP)
    for key in keys:
        assert results._same_bits(r.series[key], ref[key]), (key, np.max(np.abs(r.series[key] - ref[key])))
    assert np.all(r.vector("thrusters", "thrust", 8)[:, 4] == 0.0)     # thruster 5 failed


def test_with_tau_applied_libcosim_is_not_the_jacobi_master(cosim_tau_applied, plant_fmu, controller_fmu,
                                                             thrusters_fmu):
    """The Jacobi master (coupling="jacobi", tau_applied=True: the call order of
    uuv_master::ClosedLoop) gives the controller the tau_alloc of the new command, libcosim that
    of the previous one: another trajectory (measured: 0.23 m in eta over 8 s). And the wiring
    changes libcosim's run: the SSP without it is yet another one."""
    from uuvfmu.cosim import EXACT_STEP
    from uuvfmu.master import run_closed_loop
    j = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=T_TAU, h=EXACT_STEP, coupling="jacobi",
                        thrusters_fmu=thrusters_fmu, thruster_params=FAILED_5, tau_applied=True)
    eta = cosim_tau_applied.vector("plant", "eta")
    d = np.max(np.abs(eta - j.eta[1:]))
    print(f"libcosim with tau_applied vs the jacobi master with tau_applied: max |d eta| = {d:.3e}")
    assert d > 1e-3
    unwired = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=T_TAU, h=EXACT_STEP, coupling="jacobi",
                              thrusters_fmu=thrusters_fmu, thruster_params=FAILED_5)
    assert np.max(np.abs(eta - unwired.eta[1:])) > 1e-3


def test_with_tau_applied_libcosim_tracks_worse_than_the_gauss_seidel_master(plant_fmu, controller_fmu,
                                                                            thrusters_fmu, tmp_path):
    """What the one-step-late tau_alloc costs (docs/HOSTS.md, "SSP, OSP libcosim and fmpy.ssp"), at the
    paper's 1 ms over T_CMP s, worst-axis late RMS of eta - eta_d: the default thrusters in
    libcosim, without the wiring (measured 1.2e-4) and with it (0.24), against the Gauss-Seidel
    fmpy master with it (1.2e-4)."""
    from uuvfmu.cosim import run_ssp
    from uuvfmu.master import run_closed_loop
    from uuvfmu.ssp import build_ssp
    rms = {}
    for wired in (False, True):
        path = build_ssp(plant_fmu, controller_fmu, tmp_path / f"{wired}.ssp", mode=1, t_end=T_CMP, h=H,
                         thrusters_fmu=thrusters_fmu, tau_applied=wired)
        r = run_ssp(path, t_end=T_CMP, h=H, record={"plant": ("eta",), "controller": ("eta_d",)})
        late = r.t >= 0.5 * T_CMP
        e = (r.vector("plant", "eta") - r.vector("controller", "eta_d"))[late]
        rms[wired] = float(np.max(np.sqrt(np.mean(e ** 2, axis=0))))
    gs = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=T_CMP, h=H, thrusters_fmu=thrusters_fmu,
                         tau_applied=True)
    gs_rms = float(np.max(gs.metrics["late_rms"]))
    print(f"worst late RMS over {T_CMP:g} s: libcosim {rms[False]:.3e} without tau_applied, {rms[True]:.3e} "
          f"with; the Gauss-Seidel master with it {gs_rms:.3e}")
    assert rms[False] < 1e-3 and gs_rms < 1e-3
    assert rms[True] > 1e-2
