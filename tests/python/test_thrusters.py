"""The thruster FMU (uuv_thrusters) between the controller and the plant,
through the fmpy master (controller -> thrusters -> plant), FMI 2.0 and FMI 3.0."""
from __future__ import annotations

import numpy as np
import pytest

from uuvfmu import names
from uuvfmu.master import run_closed_loop


def _limits(fmu):
    vs = names.variables(fmu)
    fwd = np.array([float(vs[f"forward_max[{k}]"].start) for k in range(1, 9)])
    rev = np.array([float(vs[f"reverse_max[{k}]"].start) for k in range(1, 9)])
    return fwd, rev


def test_without_lag_and_within_the_limits_the_plant_gets_the_command_one_step_later(
        plant_fmu, controller_fmu, thrusters_fmu):
    # FTDSMC after its transient stays well within the T200 limits
    r = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=5.0, thrusters_fmu=thrusters_fmu,
                        thruster_params={"tau_lag": 0.0})
    late = r.t >= 3.0
    assert np.all(r.alpha[late] == 1.0)
    # the thrusters' tau at t_(k+1) is the allocation of the command set at t_k
    d = np.abs(r.tau_applied[1:] - r.tau[:-1])[late[1:]]
    scale = np.abs(r.tau).max(axis=0)
    assert np.all(d <= 1e-12 * np.maximum(scale, 1.0)), d.max(axis=0)


def test_ftdsmc_tracks_through_the_heavy_thrusters_and_no_thrust_exceeds_its_limit(
        plant_fmu, controller_fmu, thrusters_fmu):
    fwd, rev = _limits(thrusters_fmu)
    for mode in (1, 2):
        r = run_closed_loop(plant_fmu, controller_fmu, mode, t_end=20.0, thrusters_fmu=thrusters_fmu)
        assert np.all(r.thrust <= fwd + 1e-12) and np.all(r.thrust >= -rev - 1e-12)
        assert np.all(r.power >= 0) and np.all(np.isfinite(r.power))
        if mode == 1:
            assert np.max(r.metrics["late_rms"]) < 1e-3, r.metrics["late_rms"]
        else:
            assert r.alpha.min() < 1.0            # PD's first second asks for more than the T200s give


def test_a_failed_thruster_produces_nothing_and_the_others_take_over(plant_fmu, controller_fmu, thrusters_fmu):
    r = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=20.0, thrusters_fmu=thrusters_fmu,
                        thruster_params={"thruster_failed": 7})
    assert np.all(r.thrust[:, 6] == 0.0)
    assert r.alpha.min() < 1.0                    # it saturates the others at first
    assert np.max(r.metrics["late_rms"]) < 1e-3, r.metrics["late_rms"]


def test_the_fmi3_thrusters_give_the_fmi2_bits(plant_fmu, controller_fmu, thrusters_fmu,
                                               plant3_fmu, controller3_fmu, thrusters3_fmu):
    a = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=2.0, thrusters_fmu=thrusters_fmu)
    b = run_closed_loop(plant3_fmu, controller3_fmu, 1, t_end=2.0, thrusters_fmu=thrusters3_fmu)
    for x, y in ((a.eta, b.eta), (a.thrust, b.thrust), (a.tau_applied, b.tau_applied), (a.power, b.power)):
        assert np.array_equal(x.view(np.uint64), y.view(np.uint64))


def test_a_bad_thruster_parameter_is_refused_naming_it(plant_fmu, controller_fmu, thrusters_fmu):
    from fmpy.fmi1 import FMICallException
    with pytest.raises(FMICallException):
        run_closed_loop(plant_fmu, controller_fmu, 1, t_end=1.0, thrusters_fmu=thrusters_fmu,
                        thruster_params={"layout": 2, "thruster_failed": 7})


def test_a_current_of_0_2_m_s_leaves_ftdsmc_tracking_and_is_felt(plant_fmu, controller_fmu, thrusters_fmu):
    # The plant's constant current (docs/MODEL.md, "Ocean current") through the thrusters.
    cur = {"plant": {"current[1]": 0.2}}
    calm = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=20.0, thrusters_fmu=thrusters_fmu)
    r = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=20.0, params=cur, thrusters_fmu=thrusters_fmu)
    assert np.max(r.metrics["late_rms"]) < 1e-3, r.metrics["late_rms"]
    assert not np.array_equal(r.tau, calm.tau)            # the controller works against it
    # a zero current is the paper's plant, bit for bit
    z = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=2.0, params={"plant": {"current[1]": 0.0}})
    ref = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=2.0)
    assert np.array_equal(z.eta.view(np.uint64), ref.eta.view(np.uint64))


def test_the_tau_applied_link_follows_the_thrusters_command():
    """uuvfmu.wiring: the tau_applied link sits right after controller tau -> thrusters tau_cmd
    (the container's in-order propagation then reads tau_alloc after the command is set), needs
    the thrusters, and brings the controller parameter the hosts set with it."""
    from uuvfmu import wiring
    loop = wiring.links(thrusters=True, tau_applied=True)
    assert [(lk.start, lk.start_var, lk.end, lk.end_var) for lk in loop[3:]] == [
        ("controller", "tau", "thrusters", "tau_cmd"),
        ("thrusters", "tau_alloc", "controller", "tau_applied"),
        ("thrusters", "tau", "plant", "tau")]
    assert loop[:4] + loop[5:] == wiring.links(thrusters=True)
    assert wiring.controller_parameters(tau_applied=True) == {"tau_applied_wired": True}
    assert wiring.controller_parameters() == {}
    with pytest.raises(ValueError, match="tau_applied"):
        wiring.links(tau_applied=True)


def test_the_fmi3_loop_with_tau_applied_gives_the_fmi2_bits(plant_fmu, controller_fmu, thrusters_fmu,
                                                            plant3_fmu, controller3_fmu, thrusters3_fmu):
    params = {"thruster_failed": 5}
    a = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=2.0, thrusters_fmu=thrusters_fmu,
                        thruster_params=params, tau_applied=True)
    b = run_closed_loop(plant3_fmu, controller3_fmu, 1, t_end=2.0, thrusters_fmu=thrusters3_fmu,
                        thruster_params=params, tau_applied=True)
    assert a.tau_alloc.shape == (len(a.t), 5)
    for x, y in ((a.eta, b.eta), (a.tau, b.tau), (a.tau_alloc, b.tau_alloc), (a.thrust, b.thrust)):
        assert np.array_equal(x.view(np.uint64), y.view(np.uint64))
    # the controller's anti-windup acted on it: another run than without the wiring
    c = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=2.0, thrusters_fmu=thrusters_fmu, thruster_params=params)
    assert c.tau_alloc.shape == (0, 5) and not np.array_equal(a.tau, c.tau)
