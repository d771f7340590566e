"""The fmpy master: one communication step exactly as docs/ARCHITECTURE.md "The closed-loop
protocol" (Gauss-Seidel, controller first):

  at t_k = k*h (k = 0..N-1; t_k computed as k*h, never accumulated), plant input tau = tau_{k-1}:
    1. get plant eta, eta_dot, eta_ddot (and nu, recorded) at t_k
    2. set them on the controller; get controller tau = tau_k, e, s, eta_d
    3. set tau_k on the plant; plant.doStep(t_k, h)
    4. controller.doStep(t_k, h)
  the values of 1-2 are recorded at t_k; after the last step, steps 1-2 are done once more at
  t_N = N h and recorded (read, not stepped from): N + 1 samples t_0..t_N, like uuv::sim.

Set-up per FMU: instantiate, setupExperiment(0, t_end), enterInitializationMode, set the
parameters, exitInitializationMode.

Speed: each FMU is extracted once per process; the value-reference lists are precomputed and
ordered so that one fmi2GetReal/fmi2SetReal per FMU and direction moves all vectors through
preallocated ctypes buffers (the plant output buffer is passed unchanged as the controller's
input buffer, the first 5 entries of the controller output buffer are tau).
"""
from __future__ import annotations

import atexit
import ctypes
import math
import shutil
import time as _time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract
from fmpy.fmi2 import FMU2Slave, fmi2Real, fmi2ValueReference, fmi2True

from . import N_AXES, names

_EXTRACTED: dict[str, str] = {}


def _cleanup():
    for d in _EXTRACTED.values():
        shutil.rmtree(d, ignore_errors=True)
    _EXTRACTED.clear()


atexit.register(_cleanup)


def extracted(fmu_path) -> str:
    """Unzip directory of an FMU, extracted once per process (keyed by path and mtime)."""
    p = Path(fmu_path).resolve()
    key = f"{p}:{p.stat().st_mtime_ns}"
    if key not in _EXTRACTED:
        _EXTRACTED[key] = extract(str(p))
    return _EXTRACTED[key]


def open_slave(fmu_path, instance_name: str) -> FMU2Slave:
    md = names.model_description(fmu_path)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extracted(fmu_path),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
    slave.instantiate()
    return slave


def set_values(slave: FMU2Slave, fmu_path, values: dict) -> None:
    """Set {name: value} by the FMI type of each variable."""
    vs = names.variables(fmu_path)
    groups = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], [])}
    for nm, value in values.items():
        v = vs[nm]
        t = "Integer" if v.type == "Enumeration" else v.type
        groups[t][0].append(v.valueReference)
        groups[t][1].append(names.coerce(v, value))
    if groups["Real"][0]:
        slave.setReal(*groups["Real"])
    if groups["Integer"][0]:
        slave.setInteger(*groups["Integer"])
    if groups["Boolean"][0]:
        slave.setBoolean(*groups["Boolean"])


@dataclass
class Result:
    mode: int
    h: float
    t: np.ndarray
    eta: np.ndarray
    eta_dot: np.ndarray
    nu: np.ndarray
    eta_d: np.ndarray
    e: np.ndarray
    tau: np.ndarray
    s: np.ndarray
    wall_time: float = 0.0
    metrics: dict = field(default_factory=dict)


def _split_params(params):
    """Accept {'plant': {...}, 'controller': {...}} and/or {'plant.x': v, 'controller.y': v}."""
    out = {"plant": {}, "controller": {}}
    for k, v in (params or {}).items():
        if k in out and isinstance(v, dict):
            out[k].update(v)
        elif "." in k and k.split(".", 1)[0] in out:
            comp, nm = k.split(".", 1)
            out[comp][nm] = v
        else:
            raise KeyError(f"parameter '{k}': use 'plant.<name>' / 'controller.<name>'")
    return out


def run_closed_loop(plant_fmu, controller_fmu, mode: int, t_end: float = 100.0, h: float = 1e-3,
                    params: dict | None = None, progress=None, progress_every: float = 10.0,
                    scenario: bool = True, coupling: str = "gauss-seidel") -> Result:
    """Run the closed loop plant+controller with fmpy's FMU2Slave.

    mode: controller `mode` (1 FTDSMC, 2 PD). params: extra parameter values (names as in the
    model descriptions; vectors may be given by base name, e.g. {'plant': {'eta_0': [...]}}).
    scenario: start from the paper scenario's explicit values (uuvfmu.scenario.PAPER).
    progress(t, wall_seconds): called every `progress_every` seconds of simulated time.
    coupling: "gauss-seidel" (default: the protocol of docs/ARCHITECTURE.md) or "jacobi", a
    diagnostic that reproduces libcosim's / fmpy.ssp's exchange: the plant gets the tau the
    controller computed from the plant outputs of t_{k-1} (controller outputs read before its
    inputs are updated to t_k).
    """
    if coupling not in ("gauss-seidel", "jacobi"):
        raise ValueError(coupling)
    jacobi = coupling == "jacobi"
    from . import scenario as sc

    plant_fmu, controller_fmu = str(plant_fmu), str(controller_fmu)
    extra = _split_params(params)
    if scenario:
        pv = sc.scenario_params(plant_fmu, controller_fmu, mode=mode)
    else:
        pv = {"plant": {}, "controller": sc.expand(controller_fmu, {"mode": mode}, strict=True)}
    pv["plant"].update(sc.expand(plant_fmu, extra["plant"], strict=True))
    pv["controller"].update(sc.expand(controller_fmu, extra["controller"], strict=True))

    n_steps = int(round(t_end / h))
    n = N_AXES

    # value references, ordered for single calls
    p_out = sum((names.vector_vrs(plant_fmu, b) for b in ("eta", "eta_dot", "eta_ddot", "nu")), [])
    p_tau = names.vector_vrs(plant_fmu, "tau")
    c_in = sum((names.vector_vrs(controller_fmu, b) for b in ("eta", "eta_dot", "eta_ddot")), [])
    c_out = sum((names.vector_vrs(controller_fmu, b) for b in ("tau", "e", "s", "eta_d")), [])

    VR = fmi2ValueReference
    p_out_vr = (VR * len(p_out))(*p_out)
    p_tau_vr = (VR * n)(*p_tau)
    c_in_vr = (VR * len(c_in))(*c_in)
    c_out_vr = (VR * len(c_out))(*c_out)
    p_buf = (fmi2Real * len(p_out))()
    c_buf = (fmi2Real * len(c_out))()
    p_arr = np.ctypeslib.as_array(p_buf)
    c_arr = np.ctypeslib.as_array(c_buf)

    t = np.arange(n_steps + 1, dtype=float) * h
    rec_p = np.empty((n_steps + 1, 4 * n))
    rec_c = np.empty((n_steps + 1, 4 * n))

    plant = open_slave(plant_fmu, "plant")
    ctrl = open_slave(controller_fmu, "controller")
    wall0 = _time.perf_counter()
    try:
        for slave, fmu, comp in ((plant, plant_fmu, "plant"), (ctrl, controller_fmu, "controller")):
            slave.setupExperiment(startTime=0.0, stopTime=t_end)
            slave.enterInitializationMode()
            set_values(slave, fmu, pv[comp])
            slave.exitInitializationMode()

        p_get, p_set, p_step = plant.fmi2GetReal, plant.fmi2SetReal, plant.fmi2DoStep
        c_get, c_set, c_step = ctrl.fmi2GetReal, ctrl.fmi2SetReal, ctrl.fmi2DoStep
        pc, cc = plant.component, ctrl.component
        n_pout, n_cin, n_cout = len(p_out), len(c_in), len(c_out)
        every = max(1, int(round(progress_every / h)))
        for k in range(n_steps):
            tk = k * h
            p_get(pc, p_out_vr, n_pout, p_buf)          # 1. plant outputs at t_k
            if jacobi and k > 0:                        #    (diagnostic: outputs of old inputs)
                c_get(cc, c_out_vr, n_cout, c_buf)
                c_set(cc, c_in_vr, n_cin, p_buf)
            else:
                c_set(cc, c_in_vr, n_cin, p_buf)        # 2. controller inputs (first 15 entries)
                c_get(cc, c_out_vr, n_cout, c_buf)      #    controller outputs tau_k, e, s, eta_d
            p_set(pc, p_tau_vr, n, c_buf)               # 3. tau_k (first 5 entries) on the plant
            p_step(pc, tk, h, fmi2True)                 #    plant t_k -> t_k + h
            c_step(cc, tk, h, fmi2True)                 # 4. controller t_k -> t_k + h
            rec_p[k] = p_arr
            rec_c[k] = c_arr
            if progress is not None and (k + 1) % every == 0:
                progress((k + 1) * h, _time.perf_counter() - wall0)
        # the sample at t_N: steps 1-2 only
        p_get(pc, p_out_vr, n_pout, p_buf)
        c_set(cc, c_in_vr, n_cin, p_buf)
        c_get(cc, c_out_vr, n_cout, c_buf)
        rec_p[n_steps] = p_arr
        rec_c[n_steps] = c_arr
        wall = _time.perf_counter() - wall0
        plant.terminate()
        ctrl.terminate()
    finally:
        for s in (plant, ctrl):
            try:
                s.freeInstance()
            except Exception:
                pass

    r = Result(mode=mode, h=h, t=t,
               eta=rec_p[:, 0:n], eta_dot=rec_p[:, n:2 * n], nu=rec_p[:, 3 * n:4 * n],
               tau=rec_c[:, 0:n], e=rec_c[:, n:2 * n], s=rec_c[:, 2 * n:3 * n], eta_d=rec_c[:, 3 * n:4 * n],
               wall_time=wall)
    r.metrics = metrics(r.t, r.e, r.tau, t_end=t_end)
    return r


# ---------------------------------------------------------------------------------------- metrics

SETTLE_BAND = 0.02


def late_rms(t, e, t_from=None):
    """Per-axis RMS of e over t >= t_from (default: the second half of the horizon)."""
    t = np.asarray(t)
    if t_from is None:
        t_from = 0.5 * (t[-1] + (t[1] - t[0] if len(t) > 1 else 0.0))
    m = t >= t_from - 1e-12
    return np.sqrt(np.mean(np.asarray(e)[m] ** 2, axis=0))


def settling_time(t, e, band=SETTLE_BAND):
    """Per axis: the time after which |e_i| stays below `band` (0 if always, inf if never)."""
    t = np.asarray(t)
    out = np.empty(e.shape[1])
    for i in range(e.shape[1]):
        bad = np.nonzero(np.abs(e[:, i]) >= band)[0]
        if len(bad) == 0:
            out[i] = t[0]
        elif bad[-1] == len(t) - 1:
            out[i] = math.inf
        else:
            out[i] = t[bad[-1] + 1]
    return out


def metrics(t, e, tau, t_end=None):
    t_from = 0.5 * t_end if t_end is not None else None
    return {
        "late_rms": late_rms(t, e, t_from),
        "settling_time": settling_time(t, e),
        "max_abs_tau": np.max(np.abs(tau), axis=0),
        "total_variation": np.sum(np.abs(np.diff(tau, axis=0)), axis=0),
    }
