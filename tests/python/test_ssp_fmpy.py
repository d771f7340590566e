"""The same SSP in fmpy.ssp.simulate_ssp, to the end of the paper horizon.

simulate_ssp ignores the SSD's ParameterBindings and applies only its `parameter_set` argument,
so the test passes the SSD's own values (uuvfmu.ssp.fmpy_parameter_set), typed. Its coupling is
Jacobi (one step of delay in tau, like libcosim), its time accumulated.

Below, the three-FMU SSP (with uuv_thrusters): its wiring, and both SSPs against the Jacobi fmpy
master, which fmpy.ssp equals after its first step at an exact step (uuvfmu.cosim.EXACT_STEP);
last the SSP with the tau_applied wiring, against the parallel master of test_libcosim.py.
"""
import numpy as np
import pytest

from conftest import H, T_END, timed
from uuvfmu import names, wiring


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


# ---------------------------------------------------------------------------------------------
# The three-FMU SSP (controller tau -> thrusters tau_cmd, thrusters tau -> plant tau, wired by
# uuvfmu.wiring), and both SSPs against the fmpy master with coupling="jacobi".
#
# fmpy.ssp's exchange is the Jacobi master's from its second step on; it differs in two ways
# (uuvfmu/ssp.py): it accumulates time (time += h), and its connectors start at 0.0, so in its
# first step [0, h] the controller's inputs are 0 (not the plant's initial outputs: eta_ddot(0)
# is not 0) and the thrusters' command is 0 (two FMUs: the plant's tau; the master gives the
# controller's tau of t_0). At uuvfmu.cosim.EXACT_STEP (2^-9 s) the accumulated time is k h
# exactly, which leaves that first step as the only difference: the two runs start apart and
# the loop's transient decays the difference (measured, three FMUs: 3.3e-6 m at most, in heave,
# within the first 0.1 s; 7e-8 after 2 s; 6e-15 after 10 s; two FMUs alike). So the test
# compares the second half of 20 s to round-off, 1e-9 (1 + |x|) as the container test, every
# recorded signal (measured: 6e-15 m in eta, 2e-12 N in tau). Another loop differs there by
# 1e-4 m and more (measured against the three-FMU fmpy.ssp run: the Gauss-Seidel master with
# the thrusters 1.1e-4 m, the Jacobi master without them 2.9e-4 m, with a lag of 49 ms instead
# of 50 ms 1.2e-4 m).

T_CMP = 20.0
LOOPS = {"two FMUs": False, "three FMUs": True}


def _connections(ssd):
    return [(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections]


def test_three_fmu_ssd_is_the_wiring(plant_fmu, controller_fmu, thrusters_fmu, tmp_path):
    """The SSD fmpy reads has the three components and exactly the connections of
    uuvfmu.wiring.links(thrusters=True), in that order; the controller's inputs come from the
    plant, the thrusters' command from the controller, the plant's tau from the thrusters."""
    from fmpy.ssp.ssd import read_ssd
    from uuvfmu.ssp import SSP_THRUSTERS, build_ssp
    path = build_ssp(plant_fmu, controller_fmu, tmp_path / SSP_THRUSTERS, thrusters_fmu=thrusters_fmu)
    ssd = read_ssd(str(path))
    assert [c.name for c in ssd.system.elements] == ["plant", "controller", "thrusters"]
    fmus = wiring.component_fmus(plant_fmu, controller_fmu, thrusters_fmu)
    conns = _connections(ssd)
    assert conns == wiring.scalar_connections(wiring.links(thrusters=True), fmus)
    ends = {(b, bn): (a, an) for a, an, b, bn in conns}
    assert len(ends) == len(conns) == 25
    for i in range(1, 6):
        assert ends[("thrusters", f"tau_cmd[{i}]")] == ("controller", f"tau[{i}]")
        assert ends[("plant", f"tau[{i}]")] == ("thrusters", f"tau[{i}]")
        for base in ("eta", "eta_dot", "eta_ddot"):
            assert ends[("controller", f"{base}[{i}]")] == ("plant", f"{base}[{i}]")
    # the two-FMU SSD is still plant <-> controller
    two = read_ssd(str(build_ssp(plant_fmu, controller_fmu, tmp_path / "two.ssp")))
    assert _connections(two) == wiring.scalar_connections(wiring.links(), fmus)


def _fmpy_ssp(path, t_end, h):
    from fmpy.ssp.simulation import simulate_ssp
    from uuvfmu.ssp import fmpy_parameter_set
    return simulate_ssp(str(path), start_time=0.0, stop_time=t_end, step_size=h,
                        parameter_set=fmpy_parameter_set(path))


def _cols(res, comp, fmu, base, n=5):
    """fmpy.ssp's column(s) of `comp`'s variable (base, n): (rows,) for n = 0, else (rows, n)."""
    cs = [f"{comp}.{nm}" for nm in wiring.element_names(fmu, base, n)]
    return res[cs[0]] if n == 0 else np.column_stack([res[c] for c in cs])


@pytest.mark.parametrize("loop", list(LOOPS))
def test_fmpy_ssp_is_the_jacobi_master_after_its_zero_start(loop, plant_fmu, controller_fmu, thrusters_fmu,
                                                            tmp_path):
    from uuvfmu.cosim import EXACT_STEP
    from uuvfmu.master import run_closed_loop
    from uuvfmu.ssp import build_ssp
    h = EXACT_STEP
    thr = thrusters_fmu if LOOPS[loop] else None
    path = build_ssp(plant_fmu, controller_fmu, tmp_path / "loop.ssp", mode=1, t_end=T_CMP, h=h, thrusters_fmu=thr)
    with timed(f"fmpy.ssp simulate_ssp, {loop}, FTDSMC, {T_CMP:g} s at 2^-9 s"):
        res = _fmpy_ssp(path, T_CMP, h)
    j = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=T_CMP, h=h, coupling="jacobi", thrusters_fmu=thr)
    n = int(round(T_CMP / h))
    # the row of the step from `time` holds the outputs after it, at time + h: t_1..t_N, exact
    assert len(res) == n and np.array_equal(res["time"] + h, j.t[1:])
    pairs = [("plant.eta", _cols(res, "plant", plant_fmu, "eta"), j.eta[1:]),
             ("plant.nu", _cols(res, "plant", plant_fmu, "nu"), j.nu[1:]),
             # the controller's outputs at t_N: the master's last sample is Gauss-Seidel
             ("controller.tau", _cols(res, "controller", controller_fmu, "tau")[:-1], j.tau[1:n]),
             ("controller.e", _cols(res, "controller", controller_fmu, "e")[:-1], j.e[1:n]),
             ("controller.eta_d", _cols(res, "controller", controller_fmu, "eta_d"), j.eta_d[1:])]
    if thr is not None:
        pairs += [("thrusters.tau", _cols(res, "thrusters", thr, "tau"), j.tau_applied[1:]),
                  ("thrusters.thrust", _cols(res, "thrusters", thr, "thrust", 8), j.thrust[1:]),
                  ("thrusters.power", _cols(res, "thrusters", thr, "power", 0), j.power[1:]),
                  ("thrusters.alpha", _cols(res, "thrusters", thr, "alpha", 0), j.alpha[1:])]
    t = j.t[1:]
    for label, x, ref in pairs:
        late = t[:len(x)] >= 0.5 * T_CMP
        d = np.abs(x - ref)
        print(f"  {loop}: fmpy.ssp {label} vs jacobi master: max |d| {np.max(d):.3e} overall, "
              f"{np.max(d[late]):.3e} over the second half")
        assert np.all(d[late] <= 1e-9 * (1.0 + np.abs(ref[late]))), (label, np.max(d[late]))
    if thr is not None:
        # the plant's first step is the same in both (tau = 0: the thrusters' initial thrust)
        assert np.array_equal(pairs[0][1][0], j.eta[1])


def test_three_fmus_track_at_the_paper_step(plant_fmu, controller_fmu, thrusters_fmu, tmp_path):
    """The three-FMU SSP at the paper's 1 ms (fmpy.ssp's accumulated time is then not k h): FTDSMC
    tracks through the thrusters (late RMS of eta - eta_d below 1e-3, as test_thrusters.py)."""
    from uuvfmu.ssp import SSP_THRUSTERS, build_ssp
    path = build_ssp(plant_fmu, controller_fmu, tmp_path / SSP_THRUSTERS, mode=1, t_end=T_CMP, h=H,
                     thrusters_fmu=thrusters_fmu)
    with timed(f"fmpy.ssp simulate_ssp, three FMUs, FTDSMC, {T_CMP:g} s at {H:g} s"):
        res = _fmpy_ssp(path, T_CMP, H)
    assert res["time"][-1] >= T_CMP - 1.5 * H
    eta = _cols(res, "plant", plant_fmu, "eta")
    eta_d = _cols(res, "controller", controller_fmu, "eta_d")
    late = res["time"] >= 0.5 * T_CMP
    rms = np.sqrt(np.mean((eta - eta_d)[late] ** 2, axis=0))
    print("fmpy.ssp with thrusters: FTDSMC late RMS of eta - eta_d", rms)
    assert np.all(rms < 1e-3), rms


# ---------------------------------------------------------------------------------------------
# The tau_applied wiring (uuvfmu.ssp with tau_applied=True): its SSD, and fmpy.ssp's run against
# test_libcosim.parallel_master started as fmpy.ssp starts (every input 0, no transfer before the
# first step), which it equals bit for bit from the first step at EXACT_STEP: fmpy.ssp's exchange
# reads every output after the step before it sets any input, so the controller steps from t_k
# with the thrusters' tau_alloc of the command they held over [t_(k-1), t_k].

def test_the_tau_applied_ssd_is_the_wiring(plant_fmu, controller_fmu, thrusters_fmu, tmp_path):
    """The connections of uuvfmu.wiring.links(thrusters=True, tau_applied=True), in that order:
    thrusters tau_alloc -> controller tau_applied right after controller tau -> thrusters
    tau_cmd; the controller's binding has tau_applied_wired = true, which fmpy_parameter_set
    passes as the Python True."""
    from fmpy.ssp.ssd import read_ssd
    from uuvfmu.ssp import SSP_TAU_APPLIED, build_ssp, fmpy_parameter_set
    path = build_ssp(plant_fmu, controller_fmu, tmp_path / SSP_TAU_APPLIED, thrusters_fmu=thrusters_fmu,
                     tau_applied=True)
    ssd = read_ssd(str(path))
    fmus = wiring.component_fmus(plant_fmu, controller_fmu, thrusters_fmu)
    conns = _connections(ssd)
    assert conns == wiring.scalar_connections(wiring.links(thrusters=True, tau_applied=True), fmus)
    assert len(conns) == 30
    for i in range(1, 6):
        assert conns[15 + i - 1] == ("controller", f"tau[{i}]", "thrusters", f"tau_cmd[{i}]")
        assert conns[20 + i - 1] == ("thrusters", f"tau_alloc[{i}]", "controller", f"tau_applied[{i}]")
    ps = {p.name: p.value for p in fmpy_parameter_set(path).parameters}
    assert ps["controller.tau_applied_wired"] is True
    assert "tau_applied_wired" not in {p.name.split(".", 1)[1] for p in fmpy_parameter_set(
        build_ssp(plant_fmu, controller_fmu, tmp_path / "unwired.ssp", thrusters_fmu=thrusters_fmu)).parameters}
    with pytest.raises(ValueError, match="tau_applied"):
        build_ssp(plant_fmu, controller_fmu, tmp_path / "none.ssp", tau_applied=True)


def test_fmpy_ssp_with_tau_applied_is_the_parallel_master_bit_for_bit(plant_fmu, controller_fmu, thrusters_fmu,
                                                                      tmp_path):
    """Thruster 5 failed, 8 s at 2^-9 s: every output fmpy.ssp records, every step. (Its column
    of an input holds the value the connection gives it after the step: its source's column.)"""
    from test_libcosim import FAILED_5, T_TAU, parallel_master
    from uuvfmu.cosim import EXACT_STEP
    from uuvfmu.ssp import build_ssp
    h = EXACT_STEP
    path = build_ssp(plant_fmu, controller_fmu, tmp_path / "tau.ssp", mode=1, t_end=T_TAU, h=h,
                     thrusters_fmu=thrusters_fmu, thruster_params=FAILED_5, tau_applied=True)
    with timed(f"fmpy.ssp simulate_ssp, tau_applied, thruster 5 failed, {T_TAU:g} s at 2^-9 s"):
        res = _fmpy_ssp(path, T_TAU, h)
    fmus = wiring.component_fmus(plant_fmu, controller_fmu, thrusters_fmu)
    columns = [k for k in res.dtype.names if k != "time"]
    keys = [k for k in columns if names.variable(fmus[k.split(".", 1)[0]], k.split(".", 1)[1]).causality == "output"]
    assert {f"thrusters.tau_alloc[{i}]" for i in range(1, 6)} <= set(keys)
    sources = {f"{b}.{bn}": f"{a}.{an}"
               for a, an, b, bn in wiring.scalar_connections(wiring.links(thrusters=True, tau_applied=True), fmus)}
    assert sorted(set(columns) - set(keys)) == sorted(sources)
    for key, source in sources.items():
        assert np.array_equal(res[key], res[source]), key
    ref = parallel_master(plant_fmu, controller_fmu, thrusters_fmu, T_TAU, h, keys, FAILED_5, tau_applied=True,
                          zero_start=True)
    assert len(res) == int(round(T_TAU / h))
    for key in keys:
        assert np.array_equal(res[key].view(np.uint64), ref[key].view(np.uint64)), \
            (key, np.max(np.abs(res[key] - ref[key])))
