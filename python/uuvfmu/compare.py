"""The other hosts of the same closed loop, each returning (t_k, eta(t_k)) to compare with the
fmpy master (uuvfmu.master): libcosim from the SSP, fmpy.ssp.simulate_ssp from the SSP, and
fmpy.simulate_fmu of the container FMU.

Time labels: every series is returned labelled with the time at which the plant outputs hold,
so that uuvfmu.results.align can pair it with the master's t_k = k h.
  * libcosim: samples after each step n carry their time point t_n = n h.
  * fmpy.ssp: the row written in the step that starts at `time` holds the outputs read *after*
    that step, i.e. at time + h (and `time` is accumulated), so we relabel it time + h.
  * container: simulate_fmu records at t_k after the container's doStep to t_k (the container's
    outputs are the plant's outputs at t_k).
"""
from __future__ import annotations

import time as _time
from typing import TYPE_CHECKING

import numpy as np

from . import PathArg, names

if TYPE_CHECKING:
    from .cosim import CosimResult


def _eta_cols(plant_fmu: PathArg, prefix: str = "plant.") -> list[str]:
    return [prefix + nm for nm in names.vector_names(plant_fmu, "eta")]


def libcosim_eta(ssp_path: PathArg, plant_fmu: PathArg, t_end: float,
                 h: float) -> tuple[np.ndarray, np.ndarray, CosimResult]:
    from .cosim import run_ssp
    r = run_ssp(ssp_path, t_end=t_end, h=h)
    return r.t, r.vector("plant", "eta"), r


def fmpy_ssp_eta(ssp_path: PathArg, plant_fmu: PathArg, t_end: float,
                 h: float) -> tuple[np.ndarray, np.ndarray, dict[str, float | np.ndarray]]:
    from fmpy.ssp.simulation import simulate_ssp
    from .ssp import fmpy_parameter_set
    w0 = _time.perf_counter()
    res = simulate_ssp(str(ssp_path), start_time=0.0, stop_time=t_end, step_size=h,
                       parameter_set=fmpy_parameter_set(ssp_path))
    wall = _time.perf_counter() - w0
    eta = np.column_stack([res[c] for c in _eta_cols(plant_fmu)])
    return res["time"] + h, eta, {"wall_time": wall, "result": res}


def container_eta(container_fmu: PathArg, plant_fmu: PathArg, t_end: float,
                  h: float) -> tuple[np.ndarray, np.ndarray, dict[str, float | np.ndarray]]:
    from fmpy import simulate_fmu
    w0 = _time.perf_counter()
    cols = _eta_cols(plant_fmu)
    res = simulate_fmu(str(container_fmu), start_time=0.0, stop_time=t_end, step_size=h,
                       output_interval=h, output=cols)
    wall = _time.perf_counter() - w0
    eta = np.column_stack([res[c] for c in cols])
    return res["time"], eta, {"wall_time": wall, "result": res}
