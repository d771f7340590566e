"""The closed loop in OSP libcosim, loaded from the SSP (libcosimpy 0.0.6).

libcosimpy API used (read from the installed package; all times are integer nanoseconds):
  CosimExecution.from_ssp_file(path)            -> execution; the fixed-step algorithm and its
        base step come from the SSD's DefaultExperiment osp:FixedStepAlgorithm annotation
        (from_ssp_file(path, step_size=ns) overrides it); parameter sets of the components'
        ParameterBindings are applied as initial values
  execution.real_time_simulation_enabled(False) -> as fast as possible (it is off by default)
  execution.slave_index_from_instance_name("plant") -> slave index (None if absent)
  execution.slave_variables(index)              -> [CosimSlaveVariableDescription(name: bytes,
        reference, type, causality, variability)]
  CosimObserver.create_time_series(buffer_size=n) -> time-series observer keeping the last n
        samples (without buffer_size libcosim keeps only the last 10000: seen with 100 s at 1 ms);
        execution.add_observer(obs); obs.start_time_series(index, vr, CosimVariableType.REAL)
  execution.simulate_until(t_ns) / execution.step(n)
  obs.time_series_real_samples(index, vr, from_step, sample_count) -> (time_points_ns,
        step_numbers, values); step 0 is the initialized state. libcosimpy trims the result by
        the number of step numbers equal to 0, so a read that starts at step 0 loses its last
        sample: we read from step 1 on and take t=0 from nothing (the k=0 row is dropped).
  execution.status().current_time               -> ns

Coupling: libcosim's fixed_step_algorithm steps all slaves (in parallel worker threads) from
t_k with the inputs transferred after the previous step, then transfers outputs -> inputs.
So the plant integrates over [t_k, t_k+h] with the tau the controller produced from the plant
outputs of t_{k-1}: one step of delay compared with the Gauss-Seidel protocol of
docs/ARCHITECTURE.md. Values are recorded after each step.
"""
from __future__ import annotations

import time as _time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from . import N_AXES, PathArg
from .names import element_name

NS = 1_000_000_000


@dataclass
class CosimResult:
    t: np.ndarray
    series: dict[str, np.ndarray]     # "plant.eta[1]" -> values at t
    wall_time: float
    n_slaves: int
    slaves: dict[str, int] = field(default_factory=dict)     # instance name -> slave index

    def vector(self, comp: str, base: str, n: int = N_AXES) -> np.ndarray:
        keys = [f"{comp}." + element_name(base, i + 1) for i in range(n)]
        missing = [k for k in keys if k not in self.series]
        if missing:
            raise KeyError(f"{comp}.{base} not recorded (missing {missing})")
        return np.column_stack([self.series[k] for k in keys])


def run_ssp(ssp_path: PathArg, t_end: float = 100.0, h: float = 1e-3,
            record: Mapping[str, Sequence[str]] | None = None) -> CosimResult:
    """Run the SSP in libcosim to t_end; record the time series of `record`
    ({"plant": [names], "controller": [names]}; default: plant eta/nu, controller e/tau/eta_d)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp_path))
    execution.real_time_simulation_enabled(False)
    n_slaves = execution.num_slaves()
    slaves = {nm: execution.slave_index_from_instance_name(nm) for nm in ("plant", "controller")}
    if any(v is None for v in slaves.values()):
        raise RuntimeError(f"libcosim: slaves not found: {slaves}, infos {list(execution.slave_infos())}")

    obs = CosimObserver.create_time_series(buffer_size=int(round(t_end / h)) + 16)
    execution.add_observer(obs)
    if record is None:
        record = {"plant": ("eta", "nu"), "controller": ("e", "tau", "eta_d", "s")}
    wanted = {}
    for comp, bases in record.items():
        idx = slaves[comp]
        vars_ = {v.name.decode(): v.reference for v in execution.slave_variables(idx)}
        for base in bases:
            keys = [element_name(base, i + 1) for i in range(N_AXES)]
            missing = [k for k in keys if k not in vars_]
            if missing:
                raise KeyError(f"libcosim: {comp} has no vector {base} (missing {missing})")
            for k in keys:
                wanted[f"{comp}.{k}"] = (idx, vars_[k])
                obs.start_time_series(idx, vars_[k], CosimVariableType.REAL)

    n_steps = int(round(t_end / h))
    wall0 = _time.perf_counter()
    ok = execution.simulate_until(int(round(t_end * NS)))
    wall = _time.perf_counter() - wall0
    if not ok:
        raise RuntimeError(f"libcosim simulate_until failed: {execution.status()}")

    series, t = {}, None
    for key, (idx, vr) in wanted.items():
        tp, steps, values = obs.time_series_real_samples(idx, vr, from_step=1, sample_count=n_steps + 1)
        if t is None:
            t = np.asarray(tp, dtype=float) / NS
        series[key] = np.asarray(values, dtype=float)
    return CosimResult(t=t if t is not None else np.empty(0), series=series, wall_time=wall,
                       n_slaves=n_slaves, slaves=slaves)
