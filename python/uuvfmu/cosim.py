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
docs/ARCHITECTURE.md. Values are recorded after each step. Before the first step (in
initialization) libcosim transfers the connections too, so the first step starts from the
FMUs' initial outputs: the exchange of uuvfmu.master's coupling="jacobi" (Gauss-Seidel at
k = 0). With the thrusters (the three-FMU SSP, uuvfmu.ssp.SSP_THRUSTERS) the same holds: their
outputs have no direct feedthrough, so what the plant gets at t_k (the thrusts reached at t_k)
is the same in both exchanges.

With the tau_applied wiring (the SSP of uuvfmu.ssp with `tau_applied=True`: thrusters
tau_alloc -> controller tau_applied, the controller's tau_applied_wired = true) the exchanges
differ. tau_alloc is a direct feedthrough of tau_cmd, and libcosim reads every output at t_k
before it sets any input, so the controller steps from t_k with the tau_alloc of the command the
thrusters held over [t_(k-1), t_k], one step older than their new one; the masters'
coupling="jacobi" reads tau_alloc after setting the new command (uuvfmu.master,
uuv_master::ClosedLoop). Its anti-windup then takes every change of tau over a step for a
shortfall: FTDSMC tracks far worse than in a Gauss-Seidel host with the same wiring
(tests/python/test_libcosim.py measures both). libcosim's run equals, bit for bit at
EXACT_STEP, a master that reads every connected output of uuvfmu.wiring's links before setting
any input (the reference loop of that test).

The slaves are the SSP's components, found by instance name (uuvfmu.wiring: plant,
controller and, in the three-FMU SSP, thrusters).
"""
from __future__ import annotations

import time as _time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from . import N_AXES, PathArg, wiring
from .names import element_name

NS = 1_000_000_000

# A communication step at which libcosim's integer-nanosecond clock, fmpy.ssp's accumulated time
# and the fmpy master's k h are the same doubles: 2^-9 s = 1953125 ns (1.953125 ms), exact in
# binary and in nanoseconds, so (k * 1953125) / 1e9 == k * 2^-9 == 2^-9 + ... + 2^-9 exactly.
# At the paper's 1 ms they differ by an ulp at some t_k (0.001 is not a binary fraction), and
# the FMUs evaluate the reference and the disturbance at their own time t_k + h: libcosim then
# differs from the Jacobi master by round-off (5e-11 m with the thrusters over 20 s), at this
# step not at all.
EXACT_STEP = 2.0 ** -9

# What run_ssp records: per instance name, the variables by base name, either a 5-vector
# ("eta": eta[1]..eta[5]) or (base, n): n elements base[1]..base[n], n = 0 the scalar `base`.
Signal = str | tuple[str, int]
Record = Mapping[str, Sequence[Signal]]

# run_ssp's default record, per component present in the SSP.
DEFAULT_RECORD: dict[str, tuple[Signal, ...]] = {
    wiring.PLANT: ("eta", "nu"),
    wiring.CONTROLLER: ("e", "tau", "eta_d", "s"),
    wiring.THRUSTERS: ("tau", ("thrust", 8), ("power", 0), ("alpha", 0)),
}


def _element_names(signal: Signal) -> list[str]:
    """The FMI 2.0 names of a recorded signal: eta -> eta[1]..eta[5], (thrust, 8) ->
    thrust[1]..thrust[8], (power, 0) -> power."""
    base, n = (signal, N_AXES) if isinstance(signal, str) else signal
    return [base] if n == 0 else [element_name(base, i + 1) for i in range(n)]


@dataclass
class CosimResult:
    """A libcosim run: the time points t_n = n h (n = 1..N) and the recorded values there."""

    t: np.ndarray
    series: dict[str, np.ndarray]     # "plant.eta[1]" -> values at t
    wall_time: float
    n_slaves: int
    slaves: dict[str, int] = field(default_factory=dict)     # instance name -> slave index

    def vector(self, comp: str, base: str, n: int = N_AXES) -> np.ndarray:
        """The recorded vector `base` of `comp` (n elements), shape (len(t), n)."""
        keys = [f"{comp}." + element_name(base, i + 1) for i in range(n)]
        missing = [k for k in keys if k not in self.series]
        if missing:
            raise KeyError(f"{comp}.{base} not recorded (missing {missing})")
        return np.column_stack([self.series[k] for k in keys])

    def scalar(self, comp: str, name: str) -> np.ndarray:
        """The recorded scalar variable `name` of `comp`, shape (len(t),)."""
        key = f"{comp}.{name}"
        if key not in self.series:
            raise KeyError(f"{key} not recorded")
        return self.series[key]


def run_ssp(ssp_path: PathArg, t_end: float = 100.0, h: float = 1e-3,
            record: Record | None = None) -> CosimResult:
    """Run the SSP (two- or three-FMU, uuvfmu.ssp) in libcosim to t_end and record the time
    series of `record` ({instance name: [Signal, ...]}; default: `DEFAULT_RECORD` for every
    component of the SSP: plant eta/nu, controller e/tau/eta_d/s, thrusters tau, thrust,
    power, alpha)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp_path))
    execution.real_time_simulation_enabled(False)
    n_slaves = execution.num_slaves()
    slaves = {info.name.decode(): int(info.index) for info in execution.slave_infos()}
    if record is None:
        record = {comp: DEFAULT_RECORD[comp] for comp in wiring.components(wiring.THRUSTERS in slaves)}
    missing_slaves = sorted(set(record) - set(slaves))
    if missing_slaves:
        raise RuntimeError(f"libcosim: no slave named {missing_slaves} in {ssp_path} (slaves: {slaves})")

    obs = CosimObserver.create_time_series(buffer_size=int(round(t_end / h)) + 16)
    execution.add_observer(obs)
    wanted = {}
    for comp, signals in record.items():
        idx = slaves[comp]
        vars_ = {v.name.decode(): v.reference for v in execution.slave_variables(idx)}
        for signal in signals:
            keys = _element_names(signal)
            missing = [k for k in keys if k not in vars_]
            if missing:
                raise KeyError(f"libcosim: {comp} has no variable {signal} (missing {missing})")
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
