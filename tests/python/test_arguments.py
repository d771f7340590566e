"""Bad arguments of the Python layer's public functions are ValueErrors that name the argument
and its value, raised before any FMU is instantiated (as the FMUs name theirs), instead of
failing somewhere inside numpy or fmpy."""
from __future__ import annotations

import math

import numpy as np
import pytest

from uuvfmu import results
from uuvfmu.campaign import Config, config as cfg, rerun
from uuvfmu.master import Result, check_arguments, metrics, run_closed_loop

# (keyword arguments of run_closed_loop over the defaults, what the message must match)
BAD_RUNS = [
    ({"h": -1e-3}, r"^h = -0\.001: the communication step must be > 0"),
    ({"h": 0.0}, r"^h = 0\.0: "),
    ({"h": math.nan}, r"^h = nan: must be a finite number"),
    ({"h": math.inf}, r"^h = inf: must be a finite number"),
    ({"h": "1e-3"}, r"^h = '1e-3': must be a finite number"),
    ({"t_end": 0.0}, r"^t_end = 0\.0: must be at least one step \(h = 0\.001\)"),
    ({"t_end": -5.0}, r"^t_end = -5\.0: "),
    ({"t_end": 1e-4}, r"^t_end = 0\.0001: must be at least one step"),
    ({"t_end": math.inf}, r"^t_end = inf: must be a finite number"),
    ({"t_end": 1.0005}, r"^t_end = 1\.0005: not a whole number of steps h = 0\.001"),
    ({"mode": 3}, r"^mode = 3: must be 1 \(FTDSMC\) or 2 \(PD\)"),
    ({"mode": True}, r"^mode = True: "),
    ({"mode": 1.0}, r"^mode = 1\.0: "),
    ({"coupling": "jacobbi"}, r"^coupling = 'jacobbi': must be one of 'gauss-seidel', 'jacobi'"),
    ({"progress_every": 0.0}, r"^progress_every = 0\.0: must be > 0"),
    ({"tau_applied": True}, r"tau_applied.*thrusters_fmu"),
    ({"on_discard": "ignore"}, r"^on_discard = 'ignore': must be one of 'truncate', 'raise'"),
    ({"params": {"plant": {"no_such_name": 1.0}}}, r"^params\['plant'\]: .*no_such_name"),
    ({"params": {"controller.no_such_gain": 1.0}}, r"^params\['controller'\]: .*no_such_gain"),
    ({"params": {"vehicle.m": 1.0}}, r"^params: key 'vehicle\.m'"),
    ({"params": [("plant.m", 1.0)]}, r"^params = \[\('plant\.m', 1\.0\)\]: a mapping"),
    ({"plant_fmu": "no/such/plant.fmu"}, r"^plant_fmu = 'no/such/plant\.fmu': no such FMU file"),
    ({"controller_fmu": "no/such/controller.fmu"}, r"^controller_fmu = 'no/such/controller\.fmu'"),
    ({"thrusters_fmu": "no/such/thrusters.fmu"}, r"^thrusters_fmu = 'no/such/thrusters\.fmu'"),
]


@pytest.mark.parametrize("kw,message", BAD_RUNS, ids=[",".join(k) + f"={v!r}"[:30] for k, v in
                                                    ((next(iter(kw)), next(iter(kw.values()))) for kw, _ in BAD_RUNS)])
def test_a_bad_argument_of_run_closed_loop_is_named(kw, message, plant_fmu, controller_fmu):
    args = {"plant_fmu": plant_fmu, "controller_fmu": controller_fmu, "mode": 1, "t_end": 1.0, "h": 1e-3, **kw}
    with pytest.raises(ValueError, match=message):
        run_closed_loop(**args)


def test_thruster_parameter_names_are_checked(plant_fmu, controller_fmu, thrusters_fmu):
    with pytest.raises(ValueError, match=r"^thruster_params: .*thruster_failled"):
        run_closed_loop(plant_fmu, controller_fmu, 1, t_end=1.0, thrusters_fmu=thrusters_fmu,
                        thruster_params={"thruster_failled": 5})


def test_measured_needs_a_plant_with_measured_outputs(controller_fmu):
    # the controller FMU as the plant: it has no eta_meas
    with pytest.raises(ValueError, match=r"^measured = True: the plant FMU uuv_controller\.fmu has no eta_meas"):
        run_closed_loop(controller_fmu, controller_fmu, 1, t_end=1.0, measured=True)


def test_good_arguments_pass_and_give_the_step_count():
    assert check_arguments(1, 100.0, 1e-3) == 100_000
    assert check_arguments(2, 0.3, 0.1, coupling="jacobi") == 3        # 0.3 / 0.1 = 2.9999999999999996
    assert check_arguments(np.int64(1), np.float64(1.0), 1e-3, on_discard="raise") == 1000


def test_metrics_name_a_bad_signal():
    t = np.arange(11) * 0.1
    with pytest.raises(ValueError, match=r"^e: must have one row per sample of t \(11\), got shape \(10, 5\)"):
        metrics(t, np.zeros((10, 5)), np.zeros((11, 5)))
    with pytest.raises(ValueError, match=r"^tau: "):
        metrics(t, np.zeros((11, 5)), np.zeros(11))
    with pytest.raises(ValueError, match=r"^t: must be a non-empty vector"):
        metrics(np.zeros(0), np.zeros((0, 5)), np.zeros((0, 5)))
    with pytest.raises(ValueError, match=r"^t_end = nan: "):
        metrics(t, np.zeros((11, 5)), np.zeros((11, 5)), t_end=math.nan)


def test_the_writers_name_a_signal_of_the_wrong_length(tmp_path):
    z = np.zeros((3, 5))
    r = Result(mode=1, h=0.1, t=np.arange(3) * 0.1, eta=z, eta_dot=z, nu=z, eta_d=z, e=z, tau=z[:2], s=z)
    with pytest.raises(ValueError, match=r"^r\.tau: must have shape \(3, 5\)"):
        results.write_csv(tmp_path / "r.csv", r)
    with pytest.raises(ValueError, match=r"^r\.eta: "):
        results.fig_trajectory(tmp_path / "r.png", Result(mode=1, h=0.1, t=np.arange(4) * 0.1, eta=z, eta_dot=z,
                                                           nu=z, eta_d=z, e=z, tau=z, s=z), "x")


def test_rerun_names_a_bad_sample_or_controller(tmp_path, plant_fmu):
    cfg.write(Config(samples=2, t_end=2.0, curve=cfg.Curve(samples=0),
                     disturbance_curve=cfg.DisturbanceCurve(samples=0)), tmp_path / "config.toml")
    with pytest.raises(ValueError, match=r"^sample_id 2: the campaign has samples 0\.\.1"):
        rerun(tmp_path, 2)
    with pytest.raises(ValueError, match=r"^sample_id -1: "):
        rerun(tmp_path, -1)
    with pytest.raises(ValueError, match=r"^controllers: 'lqr': must be among ftdsmc, pd"):
        rerun(tmp_path, 0, ["lqr"])
