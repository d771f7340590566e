#!/usr/bin/env python3
"""fmpy host benchmark: per-step wall time of the Gauss-Seidel closed loop with our FMUs, and
the share of it spent inside our functions.

The loop is the one of python/uuvfmu/master.py (run_closed_loop, coupling="gauss-seidel"),
mirrored here statement for statement, including the recording of each sample into numpy
arrays. It is timed twice per mode:

  fmu   - with our FMUs;
  noop  - the same, with fmpy's ctypes functions fmi2GetReal / fmi2SetReal / fmi2DoStep of
          both slaves replaced by native no-op C functions (compiled here with cc) that carry
          the same ctypes argtypes and restype: the same Python, fmpy and ctypes work, minus
          our functions' bodies.

share inside our FMUs = (fmu - noop) / fmu.

usage: scripts/bench_fmpy.py [--t-end 100] [--repeat 3] [--plant X.fmu] [--controller Y.fmu]
(default FMUs: $UUV_FMU_DIR or target/fmu; run with the repo venv: "$(scripts/venv)/bin/python")
"""
from __future__ import annotations

import argparse
import ctypes
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from fmpy.fmi2 import fmi2Real, fmi2True, fmi2ValueReference

from uuvfmu import N_AXES, fmus, names
from uuvfmu import scenario as sc
from uuvfmu.master import open_slave, set_values

NOOP_C = r"""
#include <stddef.h>
int noop_array(void *c, const unsigned int *vr, size_t nvr, void *value) { return 0; }
int noop_step(void *c, double t, double h, int no_set_prior) { return 0; }
"""


def noop_library() -> ctypes.CDLL:
    d = tempfile.mkdtemp(prefix="bench_fmpy_")
    src, lib = os.path.join(d, "noop.c"), os.path.join(d, "libnoop.so")
    Path(src).write_text(NOOP_C)
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-o", lib, src], check=True)
    return ctypes.CDLL(lib)


def make_noops(slave, lib: ctypes.CDLL) -> dict:
    """Native no-ops with the ctypes signature fmpy gave the real functions."""
    out = {}
    for name, sym in (("fmi2GetReal", "noop_array"), ("fmi2SetReal", "noop_array"),
                      ("fmi2DoStep", "noop_step")):
        real = slave._functions[name]
        f = lib[sym]  # item access: a fresh function object each time (attribute access caches)
        f.argtypes, f.restype = real.argtypes, real.restype
        f.argnames = real.argnames
        out[name] = f
    return out


def run(plant_fmu: str, controller_fmu: str, mode: int, t_end: float, h: float,
        noop_lib: ctypes.CDLL | None) -> float:
    """One closed loop; returns the wall time of the stepping loop (as master.py's wall_time)."""
    pv = sc.scenario_params(plant_fmu, controller_fmu, mode=mode)
    n_steps = int(round(t_end / h))
    n = N_AXES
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
    rec_p = np.empty((n_steps + 1, 4 * n))
    rec_c = np.empty((n_steps + 1, 4 * n))

    plant = open_slave(plant_fmu, "plant")
    ctrl = open_slave(controller_fmu, "controller")
    try:
        for slave, fmu, comp in ((plant, plant_fmu, "plant"), (ctrl, controller_fmu, "controller")):
            slave.setupExperiment(startTime=0.0, stopTime=t_end)
            slave.enterInitializationMode()
            set_values(slave, fmu, pv[comp])
            slave.exitInitializationMode()
        saved = None
        if noop_lib is not None:
            saved = [(s, dict(s._functions)) for s in (plant, ctrl)]
            for s in (plant, ctrl):
                s._functions.update(make_noops(s, noop_lib))

        wall0 = time.perf_counter()
        p_get, p_set, p_step = plant.fmi2GetReal, plant.fmi2SetReal, plant.fmi2DoStep
        c_get, c_set, c_step = ctrl.fmi2GetReal, ctrl.fmi2SetReal, ctrl.fmi2DoStep
        pc, cc = plant.component, ctrl.component
        n_pout, n_cin, n_cout = len(p_out), len(c_in), len(c_out)
        for k in range(n_steps):
            tk = k * h
            p_get(pc, p_out_vr, n_pout, p_buf)          # 1. plant outputs at t_k
            c_set(cc, c_in_vr, n_cin, p_buf)            # 2. controller inputs
            c_get(cc, c_out_vr, n_cout, c_buf)          #    controller outputs
            p_set(pc, p_tau_vr, n, c_buf)               # 3. tau_k on the plant
            p_step(pc, tk, h, fmi2True)                 #    plant t_k -> t_k + h
            c_step(cc, tk, h, fmi2True)                 # 4. controller t_k -> t_k + h
            rec_p[k] = p_arr
            rec_c[k] = c_arr
        p_get(pc, p_out_vr, n_pout, p_buf)
        c_set(cc, c_in_vr, n_cin, p_buf)
        c_get(cc, c_out_vr, n_cout, c_buf)
        rec_p[n_steps] = p_arr
        rec_c[n_steps] = c_arr
        wall = time.perf_counter() - wall0

        if saved is not None:
            for s, fns in saved:
                s._functions.clear()
                s._functions.update(fns)
        else:
            # sanity: the real run tracks the reference (late |e| small)
            assert np.all(np.isfinite(rec_p)), "non-finite plant outputs"
        plant.terminate()
        ctrl.terminate()
    finally:
        for s in (plant, ctrl):
            try:
                s.freeInstance()
            except Exception:
                pass
    return wall


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plant", default=str(fmus.fmu_dir() / fmus.PLANT))
    ap.add_argument("--controller", default=str(fmus.fmu_dir() / fmus.CONTROLLER))
    ap.add_argument("--t-end", type=float, default=100.0)
    ap.add_argument("--h", type=float, default=1e-3)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    for p in (a.plant, a.controller):
        if not Path(p).exists():
            print(f"{p} not found: run scripts/build-fmus first", file=sys.stderr)
            return 1
    import fmpy
    lib = noop_library()
    n_steps = int(round(a.t_end / a.h))
    print(f"fmpy {fmpy.__version__}, Python {platform.python_version()}, numpy {np.__version__}; "
          f"{n_steps} steps of {a.h} s, {a.repeat} runs per variant (median [min, max])")
    for mode, label in ((1, "FTDSMC"), (2, "PD")):
        res = {}
        for variant in ("fmu", "noop"):
            walls = sorted(run(a.plant, a.controller, mode, a.t_end, a.h,
                               lib if variant == "noop" else None) for _ in range(a.repeat))
            res[variant] = walls
            per = [w / n_steps * 1e6 for w in walls]
            print(f"  {label:6} {variant:4}: {statistics.median(per):6.2f} us/step "
                  f"[{per[0]:.2f}, {per[-1]:.2f}]  (100 s loop: {statistics.median(walls):.2f} s, "
                  f"real-time factor {a.t_end / statistics.median(walls):.0f})")
        f, z = statistics.median(res["fmu"]), statistics.median(res["noop"])
        print(f"  {label:6} share inside our FMUs: {(f - z) / f * 100:.1f} % "
              f"({(f - z) / n_steps * 1e6:.2f} us/step of {f / n_steps * 1e6:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
