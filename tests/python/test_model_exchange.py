"""The plant as FMI 2.0 Model Exchange (docs/MODEL.md, "Model Exchange: derivatives, Jacobian,
events"; docs/HOSTS.md, "Model Exchange and linearization"): fmpy validates it and simulates it with
CVode, its validity events end a simulation, CVode at a tight tolerance gives the Co-Simulation
RK4 trajectory, the paper's closed loop with the ME plant gives the RK4 run's late RMS, and the
linearization through its directional derivatives (uuvfmu.linearize) equals central differences
and has the documented eigenvalues (docs/MODEL.md, "Linearization")."""
import json
import math
import shutil
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import H, T_END, timed
from uuvfmu import cli, exchange, names
from uuvfmu.linearize import central_differences, linearize
from uuvfmu.master import StepDiscarded, run_closed_loop

# A moving, pitched start (disturbance off) under a constant force, for the open-loop checks.
START = {"eta_0": [0.5, -0.3, 2.0, 0.3, 0.4], "nu_0": [0.6, 0.1, -0.05, 0.1, 0.2]}
TAU = [8.0, 3.0, -2.0, 0.4, 0.3]


def _start_values(fmu, extra=None):
    """simulate_fmu start values: START expanded to element names, disturbance off, TAU."""
    v = {"disturbance_enabled": False}
    for base, vec in START.items():
        v.update(zip(names.vector_names(fmu, base), vec))
    v.update(zip(names.vector_names(fmu, "tau"), TAU))
    v.update(extra or {})
    return v


def _eta(res, fmu):
    return np.column_stack([res[nm] for nm in names.vector_names(fmu, "eta")])


def _default(fmu, name):
    return float(names.variable(fmu, name).start)


def test_fmpy_validates_the_model_exchange_plant(plant_fmu, plant3_fmu):
    md = read_model_description(str(plant_fmu))
    assert md.modelExchange is not None and md.modelExchange.providesDirectionalDerivative
    assert md.numberOfContinuousStates == 10 and md.numberOfEventIndicators == 6
    assert validate_fmu(str(plant_fmu)) == []
    md3 = read_model_description(str(plant3_fmu))
    assert md3.modelExchange is not None
    assert md3.numberOfContinuousStates == 10 and md3.numberOfEventIndicators == 6
    assert validate_fmu(str(plant3_fmu)) == []


BOTH_VERSIONS = pytest.mark.parametrize("fixture", ["plant_fmu", "plant3_fmu"])


def _element(res, base: str, i: int) -> np.ndarray:
    """Element i (0-based) of vector `base` in a simulate_fmu result: FMI 2.0 names the
    scalars base[i+1], FMI 3.0 records the array as one field."""
    if f"{base}[{i + 1}]" in res.dtype.names:
        return res[f"{base}[{i + 1}]"]
    return res[base][:, i]


def _outputs(fmu, *bases: str) -> list[str]:
    """The simulate_fmu output names of the vectors `bases` (elements under FMI 2.0)."""
    if read_model_description(str(fmu)).fmiVersion.startswith("2"):
        return [n for b in bases for n in names.vector_names(fmu, b)]
    return list(bases)


@BOTH_VERSIONS
def test_simulate_fmu_model_exchange_default_experiment(fixture, request):
    """The default experiment (100 s) under CVode with the disturbance off, FMI 2.0 and 3.0:
    it reaches the stop time, and the vehicle, heavier than its buoyancy (W > B), sinks: z
    grows, theta stays 0."""
    plant_fmu = request.getfixturevalue(fixture)
    res = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode",
                       start_values={"disturbance_enabled": False},
                       output=_outputs(plant_fmu, "eta", "nu"))
    stop = read_model_description(str(plant_fmu)).defaultExperiment.stopTime
    assert math.isclose(res["time"][-1], float(stop), rel_tol=1e-12)
    z, theta = _element(res, "eta", 2), _element(res, "eta", 3)
    assert z[-1] > 1.0 and np.all(np.diff(z) >= 0)
    assert np.max(np.abs(theta)) == 0.0
    assert _element(res, "nu", 2)[-1] > 0


@BOTH_VERSIONS
def test_uncontrolled_disturbed_vehicle_ends_at_the_pitch_event(fixture, request):
    """The disturbance on and no control, FMI 2.0 and 3.0: the pitch moment of eq. 29
    overcomes the restoring moment, pitch_margin crosses zero (CVode locates the root, the
    derivatives being defined a little beyond the bound), the event update says
    terminateSimulation and simulate_fmu stops there, before the stop time, without an
    exception."""
    plant_fmu = request.getfixturevalue(fixture)
    stop = 100.0
    messages: list[str] = []
    res = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode", stop_time=stop,
                       output=_outputs(plant_fmu, "eta") + ["pitch_margin"],
                       debug_logging=True,  # FMI 3.0 logs warnings only with logging on
                       logger=lambda *args: messages.append(args[-1].decode()))
    # the event update's warning: when, and the Co-Simulation discard's reason
    ends = [m for m in messages if m.startswith("terminateSimulation at t = ")]
    assert len(ends) == 1, messages
    t_event = float(ends[0].split("t = ")[1].split(":")[0])
    assert "pitch theta = " in ends[0] and "acos 1e-6" in ends[0], ends[0]
    # simulate_fmu stops at the event: its last output point is the one before it
    assert res["time"][-1] <= t_event < stop
    assert res["time"][-1] > t_event - 0.1
    theta = _element(res, "eta", 3)
    limit = abs(theta) + res["pitch_margin"]       # PITCH_MAX at every point
    assert np.allclose(limit, 1.5707953267948966, rtol=0, atol=1e-15)
    assert np.all(res["pitch_margin"] > 0)


def test_the_masters_model_exchange_step_ends_the_uncontrolled_capsize(plant_fmu):
    """The same capsize through the master's ME plant (uuvfmu.exchange.MePlant, CVode, 1 ms
    steps): the step that reaches the pitch limit raises StepDiscarded (terminateSimulation at
    the located event, or the derivatives refused past it) instead of a solver error, as the
    Co-Simulation plant discards the step; the pitch at the last sample is past 1.5 rad."""
    plant = exchange.MePlant(str(plant_fmu), "capsize")
    step = plant.stepper(H)
    vrs = names.vector_vrs(plant_fmu, "eta")
    try:
        plant.initialize(10.0, {})
        for k in range(10000):
            theta = plant.me.get_reals(vrs)[3]            # at t_k, before the step
            try:
                step(k * H)
            except StepDiscarded as e:
                ended = e
                break
        else:
            raise AssertionError("no capsize in 10 s")
    finally:
        plant.free()
    assert ended.instance == "capsize" and 0.5 < ended.time < 1.0
    assert "pitch" in ended.message
    assert 1.5 < abs(theta) < math.acos(1e-6), theta


def test_cvode_at_tight_tolerance_equals_the_cosimulation_rk4(plant_fmu):
    """10 s open loop from a moving, pitched start, constant tau, disturbance off: CVode at
    rtol 1e-10 and the plant's RK4 (h = 1 ms) agree to 1e-6 in eta at every output point."""
    sv = _start_values(plant_fmu)
    out = names.vector_names(plant_fmu, "eta")
    with timed("CVode rtol 1e-10, 10 s open loop (simulate_fmu ME)"):
        me = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode", stop_time=10.0,
                          relative_tolerance=1e-10, output_interval=H, start_values=sv, output=out)
    cs = simulate_fmu(str(plant_fmu), fmi_type="CoSimulation", stop_time=10.0, step_size=H,
                      output_interval=H, start_values=sv, output=out)
    assert len(me["time"]) == len(cs["time"]) == 10001
    assert np.allclose(me["time"], cs["time"], rtol=0, atol=1e-12)
    d = np.max(np.abs(_eta(me, plant_fmu) - _eta(cs, plant_fmu)), axis=0)
    assert np.all(d < 1e-6), d
    assert np.max(np.abs(_eta(cs, plant_fmu)[-1] - START["eta_0"])) > 1.0       # it did move


def test_the_masters_integrators_with_restarts_equal_the_rk4(plant_fmu):
    """The master's ME step (uuvfmu.exchange.advance_to: restart, integrate, set the states)
    with CVode and with solve_ivp (DOP853), restarted every 10 ms over 10 s, tau held: eta at
    every step within 1e-6 of the plant's RK4."""
    sv = _start_values(plant_fmu)
    out = names.vector_names(plant_fmu, "eta")
    cs = simulate_fmu(str(plant_fmu), fmi_type="CoSimulation", stop_time=10.0, step_size=H,
                      output_interval=0.01, start_values=sv, output=out)
    ref = _eta(cs, plant_fmu)
    vrs = names.vector_vrs(plant_fmu, "eta")
    values = {k: v for k, v in sv.items() if not k.startswith("tau[")}
    for solver in ("CVode", "scipy"):
        model = exchange.Model(plant_fmu, f"restarts {solver}")
        try:
            model.initialize(0.0, 10.0, values)
            model.set_reals(names.vector_vrs(plant_fmu, "tau"), TAU)
            integ = exchange.integrator(solver, model, 0.0, 1e-10, 1e-10)
            got = [model.get_reals(vrs)]
            with timed(f"exchange.advance_to ({solver}, rtol 1e-10), 1000 restarts over 10 s"):
                for k in range(1000):
                    assert exchange.advance_to(model, integ, k * 0.01, (k + 1) * 0.01) is None
                    got.append(model.get_reals(vrs))
            integ.free()
            model.terminate()
        finally:
            model.free()
        d = np.max(np.abs(np.array(got) - ref), axis=0)
        assert np.all(d < 1e-6), (solver, d)


def test_paper_loop_with_the_model_exchange_plant_gives_the_rk4_late_rms(plant_fmu, controller_fmu, ftdsmc_run):
    """The paper's FTDSMC loop (100 s, 1 ms) with the plant as Model Exchange under CVode
    (rtol 1e-6, atol 1e-8) and the controller as Co-Simulation: it reaches t_end, and its late
    RMS is within 5 % of the Co-Simulation RK4 run's on every axis."""
    with timed(f"fmpy master, FTDSMC, plant as Model Exchange (CVode), {T_END:g} s at {H:g} s"):
        r = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=T_END, h=H, plant_interface="ModelExchange",
                            solver="CVode", rtol=1e-6, atol=1e-8)
    assert r.ended is None
    assert type(r) is type(ftdsmc_run) and r.eta.shape == ftdsmc_run.eta.shape
    assert np.array_equal(r.t, ftdsmc_run.t)
    a, b = ftdsmc_run.metrics["late_rms"], r.metrics["late_rms"]
    rel = np.abs(b - a) / a
    assert np.all(rel < 0.05), (a, b, rel)
    assert np.max(np.abs(r.eta - ftdsmc_run.eta)) < 1e-3


def test_a_capsize_ends_the_model_exchange_loop_like_a_discard(plant_fmu, controller_fmu):
    """FTDSMC saturated without anti-windup capsizes the vehicle (docs/MODEL.md, "Anti-windup"):
    the Co-Simulation plant discards the step, the Model Exchange plant's pitch event
    terminates the simulation; both runs end there (Result.ended), at the same sample to
    within 0.1 s, with NaN metrics, and on_discard="raise" raises."""
    params = {"controller": {"saturation_enabled": True, "tau_max": [20.0, 20.0, 20.0, 5.0, 5.0],
                             "anti_windup": False}}
    cs = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=20.0, h=H, params=params)
    me = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=20.0, h=H, params=params,
                         plant_interface="ModelExchange")
    assert cs.ended is not None and me.ended is not None
    assert me.ended.instance == "plant" and me.ended.status == "terminateSimulation"
    assert me.ended.function == "fmi2NewDiscreteStates" and "terminateSimulation at t =" in me.ended.message
    assert abs(me.end_time - cs.end_time) < 0.1, (me.end_time, cs.end_time)
    assert len(me.t) == int(round(me.end_time / H)) + 1
    assert all(np.all(np.isnan(v)) for v in me.metrics.values())
    try:
        run_closed_loop(plant_fmu, controller_fmu, 1, t_end=20.0, h=H, params=params,
                        plant_interface="ModelExchange", on_discard="raise")
    except exchange.SimulationTerminated as e:
        assert e.instance == "plant" and e.event_time > e.time
    else:
        raise AssertionError("on_discard='raise' did not raise")


def test_model_exchange_arguments_are_checked(plant_fmu, controller_fmu):
    for kw, word in (({"plant_interface": "ME"}, "plant_interface"), ({"solver": "Euler"}, "solver"),
                     ({"rtol": 0.0}, "rtol"), ({"atol": math.nan}, "atol")):
        args = {"plant_interface": "ModelExchange", **kw}
        try:
            run_closed_loop(plant_fmu, controller_fmu, 1, t_end=0.01, h=H, **args)
        except ValueError as e:
            assert word in str(e), (kw, e)
        else:
            raise AssertionError(f"{kw}: no ValueError")


def test_linearization_equals_central_differences(plant_fmu):
    """A and B from the directional derivatives equal central differences of
    fmi2GetDerivatives to 1e-6, at the default point and at a moving, pitched, disturbed one."""
    for kw in ({}, {"eta": START["eta_0"], "nu": START["nu_0"], "tau": TAU, "tau_ext": [1, 0, 0, 0, 0.1],
                    "t": 3.7, "parameters": {"disturbance_enabled": True}}):
        lin = linearize(plant_fmu, **kw)
        # |nu_i| nu_i is not twice differentiable at nu_i = 0: there a central difference errs by
        # d_quad_i step / m'_i, so at rest the step is 1e-9 (1e-6 elsewhere)
        a_fd, b_fd = central_differences(plant_fmu, lin, step=1e-9 if not kw else 1e-6)
        assert np.allclose(lin.A, a_fd, rtol=1e-6, atol=1e-6), np.max(np.abs(lin.A - a_fd))
        assert np.allclose(lin.B, b_fd, rtol=1e-6, atol=1e-6), np.max(np.abs(lin.B - b_fd))
        assert lin.A.shape == (10, 10) and lin.B.shape == (10, 5)
        assert lin.C.shape == (10, 10) and lin.D.shape == (10, 5)
        assert np.array_equal(lin.D, np.zeros((10, 5)))        # eta, eta_dot: no feedthrough of tau
        assert np.array_equal(lin.C[:5], np.eye(10)[:5])       # d eta / d x


def test_default_linearization_eigenvalues(plant_fmu):
    """At rest at eta = 0 under the balancing force (docs/MODEL.md, "Linearization"): tau =
    (0, 0, -(W - B), 0, 0) holds the vehicle (x_dot = 0); the eigenvalues are 0 six times
    (x, y, z, psi and the undamped sway and yaw: d_lin = 0), -d_lin/m' for surge and heave, and
    the pitch pendulum s^2 + (d_lin_4 / I') s + (zg W - zb B) / I' = 0."""
    lin = linearize(plant_fmu)
    p = {nm: _default(plant_fmu, nm) for nm in ("m", "Iy", "W", "B", "zg", "zb")}
    d = [_default(plant_fmu, f"d_lin[{i}]") for i in range(1, 6)]
    am = [_default(plant_fmu, f"added_mass[{i}]") for i in range(1, 6)]
    assert lin.balanced and np.array_equal(lin.x, np.zeros(10))
    assert np.allclose(lin.tau, [0, 0, -(p["W"] - p["B"]), 0, 0], rtol=1e-14, atol=1e-15)
    assert np.max(np.abs(lin.x_dot)) <= 1e-12
    ev = lin.eigenvalues
    assert np.sum(np.abs(ev) <= 1e-12) == 6, ev
    assert d[1] == 0.0 and d[4] == 0.0
    surge, heave = -d[0] / (p["m"] + am[0]), -d[2] / (p["m"] + am[2])
    i_pitch = p["Iy"] + am[3]
    pendulum = np.roots([1.0, d[3] / i_pitch, (p["zg"] * p["W"] - p["zb"] * p["B"]) / i_pitch])
    expected = np.concatenate([[surge, heave], pendulum])
    rest = ev[np.abs(ev) > 1e-12]
    assert len(rest) == 4
    for z in expected:
        assert np.min(np.abs(rest - z)) < 1e-12 * max(1.0, abs(z)), (z, rest)
    assert np.all(pendulum.imag != 0)                          # an oscillating, damped pair


def test_linearize_command_writes_the_files(plant_fmu, tmp_path, capsys):
    out = tmp_path / "lin"
    rc = cli.main(["linearize", "--fmu-dir", str(plant_fmu.parent), "--eta", "0", "0", "1", "0.2", "0",
                   "--nu", "0.5", "0", "0", "0", "0", "--out", str(out)])
    assert rc == 0
    text = capsys.readouterr().out
    assert text.startswith("FMUs: ") and "eigenvalues of A" in text
    for f in ("A.csv", "B.csv", "C.csv", "D.csv", "eigenvalues.csv", "operating_point.json"):
        assert (out / f).is_file() and (out / f).stat().st_size > 0, f
    lin = linearize(plant_fmu, eta=[0, 0, 1, 0.2, 0], nu=[0.5, 0, 0, 0, 0])
    a = np.genfromtxt(out / "A.csv", delimiter=",", skip_header=1)[:, 1:]
    assert np.array_equal(a, lin.A)                             # %.17g: read back exactly
    header = (out / "A.csv").read_text().splitlines()[0].split(",")
    assert header[1:] == list(lin.state_names)
    ev = np.genfromtxt(out / "eigenvalues.csv", delimiter=",", skip_header=1)
    assert np.array_equal(ev[:, 1] + 1j * ev[:, 2], lin.eigenvalues)
    op = json.loads((out / "operating_point.json").read_text())
    assert op["balanced"] and op["state"]["eta[4]"] == 0.2 and op["state"]["nu[1]"] == 0.5
    assert max(abs(v) for k, v in op["state_derivative"].items() if k.startswith("nu_dot")) <= 1e-12
    lin.to_json(tmp_path / "lin.json")
    doc = json.loads((tmp_path / "lin.json").read_text())
    assert np.array_equal(np.array(doc["B"]), lin.B)


@pytest.mark.skipif(shutil.which("fmi-sim") is None,
                    reason="fmi-sim (rust-fmi's simulator, `cargo install fmi-sim`) is not on PATH")
def test_fmi_sim_runs_the_model_exchange_plant(plant_fmu, tmp_path):
    """rust-fmi's simulator drives the FMI 2.0 plant as Model Exchange with its own solver: it
    runs to the pitch event of the uncontrolled, disturbed vehicle (terminateSimulation),
    writing the trajectory up to there. (fmi-sim 0.7 cannot run the FMI 3.0 plant: its schema
    refuses `unit` on Float64 variables, and it reads an array variable with nValues = 1,
    which the FMU refuses as the standard says, section 2.2.7.)"""
    out = tmp_path / "out.csv"
    done = subprocess.run(["fmi-sim", "--model", str(plant_fmu), "-o", str(out), "model-exchange"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = out.read_text().splitlines()
    assert rows[0].split(",")[:3] == ["time", "eta[1]", "eta[2]"]
    times = [float(r.split(",")[0]) for r in rows[1:]]
    # (an event instant is recorded before and after the event)
    assert times[0] == 0.0 and all(b >= a for a, b in zip(times, times[1:]))
    assert 0.5 < times[-1] < 1.0, "the uncontrolled, disturbed vehicle reaches the pitch bound within a second"
    theta = float(rows[-1].split(",")[4])
    assert 1.5 < theta < 1.5707963267948966
