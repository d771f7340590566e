"""The Rust master with the thruster FMU (uuv_master::ClosedLoop::with_thrusters, behind
the campaign worker uuv-campaign-worker) against the fmpy master's three-FMU loop
(uuvfmu.master.run_closed_loop(..., thrusters_fmu=...)), on the same requests.

The worker folds its metrics sample by sample; here they are computed from the fmpy run's
recorded trajectory (uuvfmu.campaign.execute.metrics, results.thruster_metrics). The sums (late
RMS, total variation, energy) agree to 1e-9 relative, as test_campaign.py asks of the two-FMU
loop (numpy sums pairwise, the worker in order). The metrics that sum nothing (max |tau|, late
max |e|, settling time, max |thrust|, min alpha) are compared bit for bit: they pick one sample
of the trajectory each, so they agree only if the two masters' trajectories do.

With the request's "tau_applied": true the worker wires the thrusters' tau_alloc to the
controller's tau_applied (uuv_master::ClosedLoop::with_tau_applied), the fmpy master with
run_closed_loop(..., tau_applied=True): the same calls in the same order, so the same bits.

The worker program is the one `worker_program()` finds ($UUV_CAMPAIGN_WORKER, which
scripts/test points at its dev build); it must be newer than its sources.
"""
from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from uuvfmu import names, results
from uuvfmu import scenario as sc
from uuvfmu.campaign.execute import metrics
from uuvfmu.master import run_closed_loop

REPO = Path(__file__).resolve().parents[2]
# summed over the run: the order of summation shows in the last bits
SUMMED = {"late_rms", "total_variation", "energy"}


@pytest.fixture(scope="module")
def worker(plant_fmu, controller_fmu, campaign_worker):
    proc = subprocess.Popen([str(campaign_worker), str(plant_fmu), str(controller_fmu)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)

    def run(req: dict) -> dict:
        assert proc.stdin is not None and proc.stdout is not None
        proc.stdin.write(json.dumps(req) + "\n")
        proc.stdin.flush()
        return json.loads(proc.stdout.readline())

    yield run
    assert proc.stdin is not None
    proc.stdin.close()
    proc.wait(timeout=30)


def _request(plant_fmu, controller_fmu, thrusters_fmu, mode: int, t_end: float, plant: dict,
             thrusters: dict, coupling: str = "gauss-seidel", measured: bool = False,
             tau_applied: bool = False) -> dict:
    """A campaign request (uuvfmu.campaign.samples.request's shape) with the thruster FMU."""
    req = {
        "run": "t", "t_end": t_end, "h": 1e-3, "coupling": coupling,
        "plant": {**sc.expand(plant_fmu, sc.PAPER["plant"]), **sc.expand(plant_fmu, plant)},
        "controller": sc.expand(controller_fmu, {**sc.PAPER["controller"], "mode": mode}),
        "thrusters_fmu": str(thrusters_fmu), "thrusters": sc.expand(thrusters_fmu, thrusters),
    }
    if measured:
        req["measured"] = True
    if tau_applied:
        req["tau_applied"] = True
    return req


def _fmpy(plant_fmu, controller_fmu, thrusters_fmu, req: dict) -> tuple[dict, dict]:
    """The fmpy master's run of `req`: the worker's metrics and thruster figures, computed
    from the recorded trajectory on the slaves' clock (as the fmpy campaign master does)."""
    r = run_closed_loop(plant_fmu, controller_fmu, req["controller"]["mode"], t_end=req["t_end"], h=req["h"],
                        params={"plant": req["plant"], "controller": req["controller"]}, scenario=False,
                        coupling=req["coupling"], thrusters_fmu=thrusters_fmu, thruster_params=req["thrusters"],
                        measured=bool(req.get("measured")), tau_applied=bool(req.get("tau_applied")))
    n = len(r.t) - 1
    t = np.arange(n + 1) * req["h"]
    t[1:] = np.arange(n) * req["h"] + req["h"]
    # with measured outputs both score the vehicle's true error
    m = metrics(t, r.e_true if req.get("measured") else r.e, r.tau, n * req["h"])
    tm = results.thruster_metrics(r)
    return m, {k: tm[k] for k in ("max_abs_thrust", "energy", "min_alpha")}


def _compare(got: dict, want: dict, what: str) -> list[float]:
    """Asserts the agreement described in the module docs; returns the relative differences
    of the summed metrics."""
    rel = []
    for k, v in want.items():
        g = got[k]
        for x, y in zip(np.atleast_1d(g), np.atleast_1d(v), strict=True):
            if x is None or y is None:
                assert x is None and y is None, (what, k, x, y)
            elif k in SUMMED:
                assert x == pytest.approx(y, rel=1e-9, abs=1e-15), (what, k)
                if y != 0:
                    rel.append(abs(x - y) / abs(y))
            else:
                assert float(x).hex() == float(y).hex(), (what, k, x, y)
    return rel


CASES = {
    # the demo's run: FTDSMC through the BlueROV2 Heavy, 50 ms lag, the paper scenario, 100 s
    "ftdsmc heavy 100 s": (1, 100.0, {}, {}, "gauss-seidel"),
    # PD saturates the T200s (direct allocation); a failed thruster; the one-step delay
    "pd failed 7 jacobi": (2, 20.0, {"m": 12.4, "W": 128.0}, {"thruster_failed": 7}, "jacobi"),
    # a constant current with a Gauss-Markov part (the plant's seed), no lag, a failure
    "ftdsmc current failed 2": (1, 20.0, {"current": [0.15, -0.1, 0.02], "current_gm_std": [0.05, 0.05, 0.0],
                                          "seed": 123, "disturbance_scale": 1.2},
                                {"thruster_failed": 2, "tau_lag": 0.0}, "gauss-seidel"),
    # the five-thruster layout (FTDSMC capsizes with it at 6.8 s: the first 5 s)
    "ftdsmc five thrusters": (1, 5.0, {}, {"layout": 2}, "gauss-seidel"),
    # the controller on the plant's measured outputs: the navigation noise and a bias
    "ftdsmc measured noise": (1, 20.0, {**sc.NAVIGATION_NOISE, "eta_bias": [0.01, 0.0, -0.01, 0.0, 0.001],
                                        "seed": -7}, {}, "gauss-seidel"),
    "pd measured noise jacobi": (2, 10.0, {**sc.NAVIGATION_NOISE, "seed": 99}, {"thruster_failed": 4},
                                 "jacobi"),
    # the tau_applied wiring, thruster 5 failed (where it matters: docs/DEMO.md, "Failures"), either
    # coupling; a failure detected late under the five-thruster layout; and with noise
    "ftdsmc failed 5 tau_applied": (1, 8.0, {}, {"thruster_failed": 5}, "gauss-seidel"),
    "ftdsmc failed 5 tau_applied jacobi": (1, 8.0, {}, {"thruster_failed": 5}, "jacobi"),
    "ftdsmc five thrusters failed 4 late tau_applied": (1, 6.0, {}, {"layout": 2, "thruster_failed": 4,
                                                                    "failure_time": 2.0, "detection_delay": 0.5},
                                                        "gauss-seidel"),
    "ftdsmc measured noise direct tau_applied": (1, 5.0, {**sc.NAVIGATION_NOISE, "seed": 5},
                                                 {"allocation": 1, "thruster_failed": 7}, "gauss-seidel"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_the_rust_worker_with_thrusters_gives_the_fmpy_masters_metrics(case, worker, plant_fmu, controller_fmu,
                                                                       thrusters_fmu):
    mode, t_end, plant, thr, coupling = CASES[case]
    req = _request(plant_fmu, controller_fmu, thrusters_fmu, mode, t_end, plant, thr, coupling,
                   measured="measured" in case, tau_applied="tau_applied" in case)
    rep = worker(req)
    assert rep["outcome"] == "ok", rep["message"]
    assert rep["steps"] == round(t_end / 1e-3)
    m, tm = _fmpy(plant_fmu, controller_fmu, thrusters_fmu, req)
    rel = _compare(rep["metrics"], m, case) + _compare(rep["thrusters"], tm, case)
    print(f"{case}: summed metrics agree to {max(rel):.1e} relative, the others bit for bit")
    if mode == 1 and thr.get("layout", 1) == 1 and "measured" not in case and t_end >= 20.0:
        assert max(rep["metrics"]["late_rms"]) < 1e-3
    if mode == 2:
        assert rep["thrusters"]["min_alpha"] < 1.0     # PD saturates


def test_the_three_fmu_loop_is_not_the_two_fmu_loop(worker, plant_fmu, controller_fmu, thrusters_fmu):
    # the same request without the thruster FMU: another run, with no thruster figures
    req = _request(plant_fmu, controller_fmu, thrusters_fmu, 1, 5.0, {}, {})
    direct = {k: v for k, v in req.items() if k not in ("thrusters_fmu", "thrusters")}
    a, b = worker(req), worker(direct)
    assert "thrusters" in a and "thrusters" not in b
    assert a["metrics"]["late_rms"] != b["metrics"]["late_rms"]
    # and the fmpy two-FMU run is the worker's two-FMU run
    r = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=5.0, params={"plant": req["plant"]}, scenario=False)
    t = np.arange(len(r.t)) * 1e-3
    t[1:] = np.arange(len(r.t) - 1) * 1e-3 + 1e-3
    _compare(b["metrics"], metrics(t, r.e, r.tau, 5.0), "two FMUs")
    assert math.isfinite(a["thrusters"]["energy"]) and a["thrusters"]["energy"] > 0
    # the thruster FMU's parameter names are its model description's
    assert set(names.variables(thrusters_fmu)) >= {"layout", "thruster_failed", "tau_lag"}


def test_tau_applied_changes_the_run_as_in_the_rust_master(worker, plant_fmu, controller_fmu, thrusters_fmu):
    """Thruster 5 failed, 8 s: FTDSMC without the wiring winds up (docs/DEMO.md, "Failures": 8-10 m in
    surge over 100 s), with it it tracks; both masters agree on both runs (the cases above), and
    the wiring is what separates them. PD ignores tau_applied: the same bits either way."""
    runs = {}
    for mode in (1, 2):
        for wired in (False, True):
            req = _request(plant_fmu, controller_fmu, thrusters_fmu, mode, 8.0, {}, {"thruster_failed": 5},
                           tau_applied=wired)
            rep = worker(req)
            assert rep["outcome"] == "ok", rep["message"]
            m, tm = _fmpy(plant_fmu, controller_fmu, thrusters_fmu, req)
            _compare(rep["metrics"], m, f"mode {mode}, tau_applied {wired}")
            _compare(rep["thrusters"], tm, f"mode {mode}, tau_applied {wired}")
            runs[(mode, wired)] = rep["metrics"]
    print("FTDSMC, thruster 5 failed, worst late RMS: without tau_applied",
          max(runs[(1, False)]["late_rms"]), "with", max(runs[(1, True)]["late_rms"]))
    assert max(runs[(1, False)]["late_rms"]) > 1.0 > 0.1 > max(runs[(1, True)]["late_rms"])
    assert runs[(2, False)] == runs[(2, True)]


def test_tau_applied_needs_the_thruster_fmu(plant_fmu, controller_fmu):
    with pytest.raises(ValueError, match="tau_applied.*thrusters_fmu"):
        run_closed_loop(plant_fmu, controller_fmu, 1, t_end=0.01, tau_applied=True)
