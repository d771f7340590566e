"""fmpy.simulate_fmu of the container FMU (plant + controller inside fmpy's container runtime).

Tolerance: the runtime (parallelDoStep=False) steps both FMUs from t_k with the inputs they hold,
then propagates the connections in list order; ours lists plant->controller before
controller->plant, so the controller's inputs are set before its direct-feedthrough tau is read
and the plant holds tau_k = f(plant outputs at t_k) over [t_k, t_k + h]: exactly the data flow of
the Gauss-Seidel protocol (see uuvfmu/container.py). The same arithmetic in the same order gives
the same doubles, so the bound is round-off: 1e-9 (1 + |eta|), like the Rust comparison. A one-step
delay (Jacobi) would show up as differences of order 1e-4..1e-3 m in the transient.

Below, the three-FMU container (with uuv_thrusters) against the fmpy master with
thrusters_fmu, bit for bit, without and with the tau_applied wiring.
"""
import numpy as np
import pytest

from conftest import H, T_END, timed
from uuvfmu import compare, names, results, wiring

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


# ---------------------------------------------------------------------------------------------
# The three-FMU container: plant + controller + thrusters (uuvfmu.wiring: controller tau ->
# thrusters tau_cmd, thrusters tau -> plant tau), against the fmpy master with thrusters_fmu.
#
# The connections are listed plant->controller, controller->thrusters, thrusters->plant, so
# after every step (and once in initialization) the container sets the controller's inputs to
# the plant outputs of t_k, then the thrusters' command to the controller's tau of t_k, then the
# plant's tau to the thrusters' tau of t_k (no direct feedthrough: the thrusts reached at t_k):
# the master's calls in the master's order, on the same doubles. So the comparison is bit for
# bit, every exposed signal at every sample t_0..t_N (measured: identical over 100 s at 1 ms).

# the container's outputs, by the component prefix and base name of its model description
CONTAINER_SIGNALS = (
    ("plant", "eta", "eta", 5), ("plant", "nu", "nu", 5),
    ("controller", "tau", "tau", 5), ("controller", "e", "e", 5), ("controller", "s", "s", 5),
    ("controller", "eta_d", "eta_d", 5),
    ("thrusters", "tau", "tau_applied", 5), ("thrusters", "thrust", "thrust", 8),
    ("thrusters", "power", "power", 0), ("thrusters", "alpha", "alpha", 0),
)   # (component, variable, the master Result's field, elements; 0 = scalar)


def _simulate_container(path, t_end):
    """simulate_fmu of a container FMU at H, recording every CONTAINER_SIGNALS output: (time,
    {(component, variable): values, (samples,) for a scalar, (samples, n) for a vector})."""
    from fmpy import simulate_fmu
    cols = {(comp, var, n): wiring.element_names(path, f"{comp}.{var}", n) for comp, var, _, n in CONTAINER_SIGNALS}
    res = simulate_fmu(str(path), start_time=0.0, stop_time=t_end, step_size=H, output_interval=H,
                       output=[c for cs in cols.values() for c in cs])
    return res["time"], {(comp, var): res[cs[0]] if n == 0 else np.column_stack([res[c] for c in cs])
                         for (comp, var, n), cs in cols.items()}


def _assert_bit_for_bit(t, series, master):
    assert results._same_bits(t, master.t), (len(t), len(master.t))
    for comp, var, field, _ in CONTAINER_SIGNALS:
        x, ref = series[(comp, var)], getattr(master, field)
        d = np.max(np.abs(x - ref))
        print(f"  {comp}.{var} vs master {field}: max |d| = {d:.3e}")
        assert results._same_bits(x, ref), f"{comp}.{var}: max |d| = {d}"


@pytest.fixture(scope="module")
def thrusters_container_path(plant_fmu, controller_fmu, thrusters_fmu, tmp_path_factory):
    from uuvfmu.container import CONTAINER_THRUSTERS, build_container
    return build_container(plant_fmu, controller_fmu, tmp_path_factory.mktemp("container3") / CONTAINER_THRUSTERS,
                           mode=1, t_end=T_END, h=H, thrusters_fmu=thrusters_fmu)


def test_three_fmu_container_validates(thrusters_container_path):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(thrusters_container_path)) == []


def test_three_fmu_container_is_the_master_with_thrusters_bit_for_bit(
        thrusters_container_path, plant_fmu, controller_fmu, thrusters_fmu):
    from uuvfmu.master import run_closed_loop
    with timed(f"fmpy container FMU with thrusters, FTDSMC, {T_END:g} s at {H:g} s"):
        t, series = _simulate_container(thrusters_container_path, T_END)
    with timed(f"fmpy master with thrusters, FTDSMC, {T_END:g} s at {H:g} s"):
        m = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=T_END, h=H, thrusters_fmu=thrusters_fmu)
    assert len(t) == int(round(T_END / H)) + 1
    _assert_bit_for_bit(t, series, m)


def test_thruster_parameters_are_container_parameters(plant_fmu, controller_fmu, thrusters_fmu, tmp_path):
    """thruster_params become container parameters thrusters.<name> with those start values,
    which the container applies: 5 s with no lag and thruster 7 failed are the master's run with
    the same thruster_params, bit for bit (and not the default thrusters' run)."""
    from uuvfmu.container import build_container
    from uuvfmu.master import run_closed_loop
    params = {"tau_lag": 0.0, "thruster_failed": 7}
    path = build_container(plant_fmu, controller_fmu, tmp_path / "c.fmu", thrusters_fmu=thrusters_fmu,
                           thruster_params=params)
    vs = names.variables(path)
    for nm, value in params.items():
        v = vs[f"thrusters.{nm}"]
        assert (v.causality, v.variability) == ("parameter", "fixed")
        assert float(v.start) == value
    t_end = 5.0
    t, series = _simulate_container(path, t_end)
    m = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=t_end, h=H, thrusters_fmu=thrusters_fmu,
                        thruster_params=params)
    assert np.all(series[("thrusters", "thrust")][:, 6] == 0.0)
    _assert_bit_for_bit(t, series, m)
    default = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=t_end, h=H, thrusters_fmu=thrusters_fmu)
    assert not np.array_equal(default.eta, m.eta)



# ---------------------------------------------------------------------------------------------
# The tau_applied wiring (build_container(..., tau_applied=True)): the connections also carry
# thrusters tau_alloc -> controller tau_applied, listed right after controller tau -> thrusters
# tau_cmd, so the container reads tau_alloc after setting the command of t_k and sets it on the
# controller before the plant's tau: the fmpy master's calls with tau_applied=True. The
# controller's tau_applied_wired = true is the container parameter controller.tau_applied_wired.

def test_the_tau_applied_container_is_the_master_with_tau_applied_bit_for_bit(
        plant_fmu, controller_fmu, thrusters_fmu, tmp_path):
    """Thruster 5 failed, where the wiring matters (docs/DEMO.md, "Failures"), 8 s: every exposed
    signal and the thrusters' tau_alloc, bit for bit; and not the unwired master's run."""
    from fmpy.validation import validate_fmu
    from uuvfmu.container import CONTAINER_TAU_APPLIED, build_container
    from uuvfmu.master import run_closed_loop
    params = {"thruster_failed": 5}
    t_end = 8.0
    path = build_container(plant_fmu, controller_fmu, tmp_path / CONTAINER_TAU_APPLIED, t_end=t_end,
                           thrusters_fmu=thrusters_fmu, thruster_params=params, tau_applied=True)
    assert validate_fmu(str(path)) == []
    v = names.variables(path)["controller.tau_applied_wired"]
    assert (v.type, v.causality, v.variability, v.start) == ("Boolean", "parameter", "fixed", "true")
    with timed(f"fmpy container FMU with tau_applied, FTDSMC, thruster 5 failed, {t_end:g} s"):
        t, series = _simulate_container(path, t_end)
    m = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=t_end, h=H, thrusters_fmu=thrusters_fmu,
                        thruster_params=params, tau_applied=True)
    _assert_bit_for_bit(t, series, m)
    from fmpy import simulate_fmu
    cols = wiring.element_names(path, "thrusters.tau_alloc", 5)
    res = simulate_fmu(str(path), start_time=0.0, stop_time=t_end, step_size=H, output_interval=H, output=cols)
    assert results._same_bits(np.column_stack([res[c] for c in cols]), m.tau_alloc)
    unwired = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=t_end, h=H, thrusters_fmu=thrusters_fmu,
                              thruster_params=params)
    d = np.max(np.abs(series[("plant", "eta")] - unwired.eta))
    print(f"tau_applied container vs the unwired master: max |d eta| = {d:.3e}")
    assert d > 1e-2


def test_the_containers_without_tau_applied_have_no_tau_applied(plant_fmu, controller_fmu, thrusters_fmu,
                                                                tmp_path):
    """Without the wiring the container is the one above the tau_applied section: no tau_alloc
    output, no controller.tau_applied_wired parameter; the wiring without thrusters is refused."""
    from uuvfmu.container import build_container
    path = build_container(plant_fmu, controller_fmu, tmp_path / "c.fmu", thrusters_fmu=thrusters_fmu)
    assert not [nm for nm in names.variables(path) if "tau_alloc" in nm or "tau_applied" in nm]
    with pytest.raises(ValueError, match="tau_applied"):
        build_container(plant_fmu, controller_fmu, tmp_path / "d.fmu", tau_applied=True)
