"""The fmpy master: one communication step exactly as docs/ARCHITECTURE.md "The closed-loop
protocol" (Gauss-Seidel, controller first):

  at t_k = k*h (k = 0..N-1; t_k computed as k*h, never accumulated), plant input tau = tau_{k-1}:
    1. get plant eta, eta_dot, eta_ddot (and nu, recorded) at t_k
    2. set them on the controller; get controller tau = tau_k, e, s, eta_d
    3. set tau_k on the plant; plant.doStep(t_k, h)
    4. controller.doStep(t_k, h)
  the values of 1-2 are recorded at t_k; after the last step, steps 1-2 are done once more at
  t_N = N h and recorded (read, not stepped from): N + 1 samples t_0..t_N, like uuv::sim.

With the thruster FMU (`thrusters_fmu`), step 3 sets tau_k on the thrusters' tau_cmd, gets their
tau, thrust, power, alpha, roll_moment and sets their tau on the plant; they step after the
controller. With `tau_applied` (uuvfmu.wiring's tau_alloc -> tau_applied link), after their
outputs are read their tau_alloc (the force the allocation yields for tau_k) is got and set as
the controller's tau_applied, before any step: the calls of uuv_master::ClosedLoop with
`with_tau_applied`, in its order, and the controller is initialized with
wiring.controller_parameters(tau_applied=True).

One loop (`_loop`), two slave adapters, chosen per FMU by its model description's fmiVersion:
  * `_Fmi2Slave` (fmpy.fmi2.FMU2Slave): a vector is 5 scalar value references;
    set-up instantiate, setupExperiment(0, t_end), enterInitializationMode, parameters,
    exitInitializationMode.
  * `_Fmi3Slave` (fmpy.fmi3.FMU3Slave): a vector is ONE array value reference holding 5 values
    (e.g. fmi3GetFloat64([vr_eta, vr_eta_dot, vr_eta_ddot], nValues=15)); set-up
    instantiate(visible=False, loggingOn=False, eventModeUsed=False, earlyReturnAllowed=False),
    enterInitializationMode(startTime=0, stopTime=t_end), parameters, exitInitializationMode;
    every fmi3DoStep's out-arguments are checked: eventHandlingNeeded, terminateSimulation and
    earlyReturn false, lastSuccessfulTime == t_k + h (else `StepOutArgumentsError`).
Both make the same calls in the same order with the same doubles (t_k = k*h, h), so an FMI 3.0
run equals the FMI 2.0 run of the same FMUs bit for bit; a plant of one version and a
controller of the other also work. fmpy raises FMICallException for any status above warning
(an FMI 3.0 discard included: fmpy does not return the out-arguments then).

A discarded step (status Discard: the plant at its pitch limit, i.e. the vehicle capsized, or a
step outside another validity bound) ends the run where it happened, and is no error of the
caller: run_closed_loop returns the samples t_0..t_k read before the discarded doStep(t_k, h),
with Result.ended saying when, which FMU, its status and the message it logged (RunEnd), or,
with on_discard="raise", raises StepDiscarded (an FMICallException with status 2), as it did
before. An Error or Fatal status always raises FMICallException. Each instance's log messages
of status Discard and above are kept for that message: FMI 2.0 through the one logger proxy
(by instance name; every message still printed, as fmpy prints them), FMI 3.0 through a
logger of its own with loggingOn = true (only Error and Fatal printed, as with logging off).

Speed: each FMU is extracted once per process; the value-reference lists are precomputed and
ordered so that one get/set call per FMU and direction moves all vectors through preallocated
ctypes buffers (the plant output buffer is passed unchanged as the controller's input buffer,
the first 5 entries of the controller output buffer are tau). The loop calls fmpy's raw ctypes
functions (fmi2GetReal / fmi3GetFloat64, ...), which check the status like fmpy's wrappers,
without their per-call list conversions.
"""
from __future__ import annotations

import atexit
import ctypes
import functools
import math
import shutil
import time as _time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np
from fmpy import extract
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Real, fmi2True,
                       fmi2ValueReference, printLogMessage)
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.logging import addLoggerProxy
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64, fmi3ValueReference

from . import N_AXES, PathArg, names, wiring
from .scenario import Params, Value

_EXTRACTED: dict[str, str] = {}

# the vectors moved by the loop's calls, in buffer order
PLANT_OUTPUTS = (*wiring.MEASUREMENTS, "nu")               # first 3 = the controller's inputs
# measured=True: the controller gets what the navigation system measures; eta, eta_dot recorded
PLANT_OUTPUTS_MEASURED = (*wiring.MEASURED, "nu", "eta", "eta_dot")
CONTROLLER_INPUTS = wiring.MEASUREMENTS
CONTROLLER_OUTPUTS = ("tau", "e", "s", "eta_d")           # first = the plant's input
PLANT_INPUTS = ("tau",)
THRUSTER_INPUTS = ("tau_cmd",)
THRUSTER_VECTORS = (("tau", 5), ("thrust", 8))                  # then power, alpha, roll_moment
THRUSTER_SCALARS = ("power", "alpha", "roll_moment")
THRUSTER_ALLOCATED = ("tau_alloc",)                             # with tau_applied: -> ...
CONTROLLER_APPLIED = ("tau_applied",)                           # ... the controller's tau_applied


def _cleanup() -> None:
    for d in _EXTRACTED.values():
        shutil.rmtree(d, ignore_errors=True)
    _EXTRACTED.clear()


atexit.register(_cleanup)


def extracted(fmu_path: PathArg) -> str:
    """Unzip directory of an FMU, extracted once per process (keyed by path and mtime)."""
    p = Path(fmu_path).resolve()
    key = f"{p}:{p.stat().st_mtime_ns}"
    if key not in _EXTRACTED:
        _EXTRACTED[key] = extract(str(p))
    return _EXTRACTED[key]


# fmpy formats an FMI 2.0 FMU's log messages (C varargs) in a C proxy that holds ONE global
# pointer to the Python logger. fmpy.simulate_fmu(logger=...) points it at its own logger and
# leaves it dangling when it returns, so an FMU that logs through fmpy's default callbacks
# afterwards crashes the process. Our instances get callbacks of their own, and the proxy is
# pointed back at a logger that lives as long as the process before each instantiation.
# Every message is printed as fmpy prints it; an instance opened with a `log` sink (open_slave)
# also gets its own messages, by instance name.
_FMI2_SINKS: dict[bytes, Callable[[int, str], None]] = {}


def _fmi2_log(env: object, instance: bytes | None, status: int, category: bytes | None,
              message: bytes | None) -> None:
    printLogMessage(env, instance, status, category, message)
    sink = _FMI2_SINKS.get(instance or b"")
    if sink is not None:
        sink(int(status), (message or b"").decode("utf-8", "replace"))


_FMI2_LOGGER = fmi2CallbackLoggerTYPE(_fmi2_log)
_FMI2_CALLBACKS = fmi2CallbackFunctions()
_FMI2_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_FMI2_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)


def _fmi2_callbacks() -> fmi2CallbackFunctions:
    _FMI2_CALLBACKS.logger = _FMI2_LOGGER      # the proxy replaces it: restore before re-adding
    addLoggerProxy(ctypes.byref(_FMI2_CALLBACKS))
    return _FMI2_CALLBACKS


def open_slave(fmu_path: PathArg, instance_name: str,
               log: Callable[[int, str], None] | None = None) -> FMU2Slave | FMU3Slave:
    """An instantiated FMU2Slave or FMU3Slave, by the FMU's fmiVersion.

    Parameters
    ----------
    fmu_path, instance_name
        The FMU and the name of its instance.
    log
        Optional log(status, message) for every message the instance logs. FMI 2.0: the messages
        are printed as before, and also given to `log`; FMI 3.0: the instance is created with
        loggingOn = true, its Error and Fatal messages are printed (what it reports with
        logging off) and all go to `log`. Without it, FMI 3.0 logging stays off.
    """
    md = names.model_description(fmu_path)
    cls = FMU3Slave if names.is_fmi3(fmu_path) else FMU2Slave
    slave = cls(guid=md.guid, unzipDirectory=extracted(fmu_path),
                modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
    if cls is FMU3Slave:
        if log is None:
            slave.instantiate(visible=False, loggingOn=False, eventModeUsed=False, earlyReturnAllowed=False)
        else:
            sink = log

            def log3(env: object, status: int, category: bytes | None, message: bytes | None) -> None:
                text = (message or b"").decode("utf-8", "replace")
                if status >= 3:
                    print(f"[{('OK', 'WARNING', 'DISCARD', 'ERROR', 'FATAL', 'PENDING')[min(status, 5)]}] {text}")
                sink(int(status), text)
            slave.instantiate(visible=False, loggingOn=True, eventModeUsed=False, earlyReturnAllowed=False,
                              logMessage=log3)
    else:
        if log is None:
            _FMI2_SINKS.pop(instance_name.encode("utf-8"), None)
        else:
            _FMI2_SINKS[instance_name.encode("utf-8")] = log
        slave.instantiate(callbacks=_fmi2_callbacks())
    return slave


def set_values(slave: FMU2Slave | FMU3Slave, fmu_path: PathArg, values: Mapping[str, Value]) -> None:
    """Set {name: value} by the FMI type of each variable, one call per type.

    FMI 3.0: an array variable takes a list of all its elements ({'eta_0': [0.0] * 5}, as
    uuvfmu.scenario.expand gives it); FMI 2.0: scalars only ({'eta_0[1]': 0.0, ...})."""
    vs = names.variables(fmu_path)
    fmi3 = isinstance(slave, FMU3Slave)
    groups: dict[str, tuple[list[int], list[names.Scalar]]] = {}
    for nm, value in values.items():
        v = vs[nm]
        t = v.type
        if t == "Enumeration":
            t = "Int64" if fmi3 else "Integer"
        vrs, vals = groups.setdefault(t, ([], []))
        vrs.append(v.valueReference)
        if isinstance(value, (list, tuple, np.ndarray)):
            if not fmi3 or tuple(v.shape or ()) != (len(value),):
                raise ValueError(f"{Path(fmu_path).name}: '{nm}' takes {tuple(v.shape or ()) or 'a scalar'}, "
                                 f"got {len(value)} values")
            vals.extend(names.coerce(v, x) for x in value)
        else:
            vals.append(names.coerce(v, value))
    order = ("Real", "Float64", "Float32", "Integer", "Int32", "Int64", "Boolean")   # reals first, as always
    for t in sorted(groups, key=lambda t: order.index(t) if t in order else len(order)):
        vrs, vals = groups[t]
        setter = getattr(slave, f"set{t}", None)
        if setter is None:
            raise TypeError(f"{Path(fmu_path).name}: cannot set variables of type {t}")
        setter(vrs, vals)


class StepOutArgumentsError(RuntimeError):
    """An fmi3DoStep returned OK (or warning) with out-arguments this master cannot handle: it
    runs without event mode or early return, so each step must complete to t_k + h."""


def check_step_out_arguments(instance: str, t: float, h: float, event_handling_needed: bool,
                             terminate_simulation: bool, early_return: bool,
                             last_successful_time: float) -> None:
    """Raise StepOutArgumentsError unless the out-arguments of fmi3DoStep(t, h) say "complete":
    all False and lastSuccessfulTime == t + h (exactly, as the FMU computes it)."""
    if event_handling_needed or terminate_simulation or early_return or last_successful_time != t + h:
        raise StepOutArgumentsError(
            f"{instance}: fmi3DoStep(t = {t!r}, h = {h!r}) returned eventHandlingNeeded = "
            f"{event_handling_needed}, terminateSimulation = {terminate_simulation}, earlyReturn = "
            f"{early_return}, lastSuccessfulTime = {last_successful_time!r} (expected False, False, "
            f"False, {t + h!r})")


class StepDiscarded(FMICallException):
    """A doStep returned Discard (status 2): the FMU could not complete the step from `time`
    (e.g. the plant at its pitch limit: the vehicle capsized). An FMICallException with the
    same text and status as fmpy's, plus which instance, when, and the message it logged."""

    def __init__(self, function: str, status: int, instance: str, time: float, h: float,
                 message: str) -> None:
        super().__init__(function, status)
        self.instance, self.time, self.h, self.message = instance, time, h, message


STATUS_NAMES = ("ok", "warning", "discard", "error", "fatal", "pending")


@dataclass(frozen=True)
class RunEnd:
    """Where and why a run stopped before t_end: the step doStep(time, h) of `instance` returned
    `status` ("discard"), with the message it logged ("" if it logged none); the run's last
    sample is the one at `time`, read before that step."""
    time: float
    h: float
    instance: str             # "plant", "controller" or "thrusters"
    function: str             # "fmi2DoStep" or "fmi3DoStep"
    status: str
    message: str

    @property
    def reason(self) -> str:
        """One line: which FMU, which call, its status and message."""
        if self.message:
            return f"{self.instance}: {self.status} at t = {self.time:.6g} s: {self.message}"
        return f"{self.instance}: {self.function}(t = {self.time:.6g} s, h = {self.h:g} s) returned {self.status}"

    @classmethod
    def of(cls, e: StepDiscarded) -> RunEnd:
        status = getattr(e, "status_name", None) or (
            STATUS_NAMES[e.status] if 0 <= e.status < len(STATUS_NAMES) else str(e.status))
        return cls(time=e.time, h=e.h, instance=e.instance, function=e.function, status=status,
                   message=e.message)


class _Slave:
    """The loop's view of one FMU: initialize it, then get/set callables over preallocated
    buffers (one FMI call each) and a step callable; a subclass per FMI version. The last
    message it logged with status Discard or above is `last_message` ("" before any)."""

    fmi_version = ""

    def __init__(self, fmu_path: str, instance_name: str) -> None:
        self.fmu, self.name = fmu_path, instance_name
        self.last_message = ""
        self.slave = open_slave(fmu_path, instance_name, self._log)

    def _log(self, status: int, message: str) -> None:
        if status >= 2:
            self.last_message = message

    def _discarded(self, e: FMICallException, tk: float, h: float) -> StepDiscarded:
        """fmpy's exception `e` of a discarded doStep(tk, h), with this instance's message."""
        return StepDiscarded(e.function, e.status, self.name, tk, h, self.last_message)

    def initialize(self, t_end: float, values: Mapping[str, Value]) -> None:
        raise NotImplementedError

    def getter(self, bases: Sequence[str], buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        """get(): all values of the vectors `bases` into buf[0:count], one call."""
        raise NotImplementedError

    def setter(self, bases: Sequence[str], buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        """set(): buf[0:count] into the vectors `bases`, one call."""
        raise NotImplementedError

    def refs(self, parts: Sequence[tuple[str, int]]) -> tuple[list[int], int]:
        """Value references and value count of one call over `parts`: (vector base, length), a
        length of 0 for a scalar variable."""
        vrs: list[int] = []
        n_values = 0
        for base, n in parts:
            if n == 0:
                vrs.append(names.variable(self.fmu, base).valueReference)
                n_values += 1
            elif self.fmi_version == "3.0":
                vrs.append(names.array_variable(self.fmu, base, n).valueReference)
                n_values += n
            else:
                vrs += names.vector_vrs(self.fmu, base, n)
                n_values += n
        return vrs, n_values

    def raw_getter(self, parts: Sequence[tuple[str, int]],
                   buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        """get(): the values of `parts` (see refs) into buf, one call."""
        raise NotImplementedError

    def stepper(self, h: float) -> Callable[[float], None]:
        """step(t_k): one doStep(t_k, h)."""
        raise NotImplementedError

    def terminate(self) -> None:
        self.slave.terminate()

    def free(self) -> None:
        self.slave.freeInstance()


class _Fmi2Slave(_Slave):
    """The loop's view of an FMI 2.0 FMU (fmpy.fmi2.FMU2Slave, raw fmi2* ctypes functions)."""

    fmi_version = "2.0"

    def initialize(self, t_end: float, values: Mapping[str, Value]) -> None:
        s = self.slave
        s.setupExperiment(startTime=0.0, stopTime=t_end)
        s.enterInitializationMode()
        set_values(s, self.fmu, values)
        s.exitInitializationMode()

    def _refs(self, bases: Sequence[str]) -> tuple[ctypes.Array[ctypes.c_uint], int]:
        vrs, n_values = names.group_vrs(self.fmu, bases)
        return (fmi2ValueReference * len(vrs))(*vrs), n_values

    def getter(self, bases: Sequence[str], buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        """get(): fmi2GetReal of the 5 scalar references of each vector into buf."""
        vr, n = self._refs(bases)
        return functools.partial(self.slave.fmi2GetReal, self.slave.component, vr, n, buf)

    def setter(self, bases: Sequence[str], buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        vr, n = self._refs(bases)
        return functools.partial(self.slave.fmi2SetReal, self.slave.component, vr, n, buf)

    def raw_getter(self, parts: Sequence[tuple[str, int]],
                   buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        vrs, n = self.refs(parts)
        vr = (fmi2ValueReference * len(vrs))(*vrs)
        return functools.partial(self.slave.fmi2GetReal, self.slave.component, vr, n, buf)

    def stepper(self, h: float) -> Callable[[float], None]:
        """step(t_k): fmi2DoStep(t_k, h, noSetFMUStatePriorToCurrentPoint = true)."""
        do_step, c = self.slave.fmi2DoStep, self.slave.component

        def step(tk: float) -> None:
            try:
                do_step(c, tk, h, fmi2True)
            except FMICallException as e:
                if e.status != 2:
                    raise
                raise self._discarded(e, tk, h) from None
        return step


class _Fmi3Slave(_Slave):
    """The loop's view of an FMI 3.0 FMU (fmpy.fmi3.FMU3Slave, raw fmi3* ctypes functions):
    arrays move as arrays, one value reference per vector, nValues = the element count."""

    fmi_version = "3.0"

    def initialize(self, t_end: float, values: Mapping[str, Value]) -> None:
        s = self.slave
        s.enterInitializationMode(tolerance=None, startTime=0.0, stopTime=t_end)
        set_values(s, self.fmu, values)
        s.exitInitializationMode()

    def _refs(self, bases: Sequence[str]) -> tuple[ctypes.Array[ctypes.c_uint], int, int]:
        vrs, n_values = names.group_vrs(self.fmu, bases)
        return (fmi3ValueReference * len(vrs))(*vrs), len(vrs), n_values

    def getter(self, bases: Sequence[str], buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        """get(): fmi3GetFloat64([vr_a, vr_b, ...], nValues = all their elements) into buf."""
        vr, n_vr, n = self._refs(bases)
        return functools.partial(self.slave.fmi3GetFloat64, self.slave.component, vr, n_vr, buf, n)

    def setter(self, bases: Sequence[str], buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        vr, n_vr, n = self._refs(bases)
        return functools.partial(self.slave.fmi3SetFloat64, self.slave.component, vr, n_vr, buf, n)

    def raw_getter(self, parts: Sequence[tuple[str, int]],
                   buf: ctypes.Array[ctypes.c_double]) -> Callable[[], object]:
        vrs, n = self.refs(parts)
        vr = (fmi3ValueReference * len(vrs))(*vrs)
        return functools.partial(self.slave.fmi3GetFloat64, self.slave.component, vr, len(vrs), buf, n)

    def stepper(self, h: float) -> Callable[[float], None]:
        """step(t_k): fmi3DoStep(t_k, h, noSetFMUStatePriorToCurrentPoint = true), then the
        out-arguments checked (check_step_out_arguments)."""
        do_step, c, name = self.slave.fmi3DoStep, self.slave.component, self.name
        event, terminate, early = fmi3Boolean(), fmi3Boolean(), fmi3Boolean()
        last = fmi3Float64()
        refs = (ctypes.byref(event), ctypes.byref(terminate), ctypes.byref(early), ctypes.byref(last))

        def step(tk: float) -> None:
            try:
                do_step(c, tk, h, True, *refs)
            except FMICallException as e:
                if e.status != 2:
                    raise
                raise self._discarded(e, tk, h) from None
            if event.value or terminate.value or early.value or last.value != tk + h:
                check_step_out_arguments(name, tk, h, event.value, terminate.value, early.value, last.value)
        return step


def _adapter(fmu_path: str, instance_name: str) -> _Slave:
    return (_Fmi3Slave if names.is_fmi3(fmu_path) else _Fmi2Slave)(fmu_path, instance_name)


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
    metrics: dict[str, np.ndarray] = field(default_factory=dict)
    fmi_version: str = "2.0"      # the FMUs' FMI version ("2.0", "3.0"; "2.0/3.0" = plant/controller)
    # with the thruster FMU (empty without): the force the plant got (the thrusters' tau; tau
    # is then the controller's command), the 8 thrusts, the electrical power, alpha
    tau_applied: np.ndarray = field(default_factory=lambda: np.empty((0, N_AXES)))
    thrust: np.ndarray = field(default_factory=lambda: np.empty((0, 8)))
    power: np.ndarray = field(default_factory=lambda: np.empty(0))
    alpha: np.ndarray = field(default_factory=lambda: np.empty(0))
    # with tau_applied (empty without): the thrusters' tau_alloc the controller got as its
    # tau_applied at each sample (what their allocation yields for the command tau)
    tau_alloc: np.ndarray = field(default_factory=lambda: np.empty((0, N_AXES)))
    # with measured=True (empty without): what the controller got instead of eta; e is then
    # the controller's error of the measured eta, e_true = eta - eta_d that of the vehicle
    eta_meas: np.ndarray = field(default_factory=lambda: np.empty((0, N_AXES)))
    e_true: np.ndarray = field(default_factory=lambda: np.empty((0, N_AXES)))
    # None when the run reached t_end; else where and why it stopped (a discarded step): every
    # signal then ends at the sample t = ended.time, read before that step, and the metrics
    # are NaN (as the campaign's for a run that does not end ok)
    ended: RunEnd | None = None

    @property
    def end_time(self) -> float | None:
        """The time of the last sample of a run that stopped before t_end (None if it did not)."""
        return None if self.ended is None else self.ended.time

    @property
    def end_reason(self) -> str | None:
        """Why a run stopped before t_end (RunEnd.reason; None if it did not)."""
        return None if self.ended is None else self.ended.reason


def _split_params(params: Mapping[str, Value | dict[str, Value]] | None) -> dict[str, Params]:
    """Accept {'plant': {...}, 'controller': {...}} and/or {'plant.x': v, 'controller.y': v}."""
    out: dict[str, Params] = {"plant": {}, "controller": {}}
    if params is not None and not isinstance(params, Mapping):
        raise ValueError(f"params = {params!r}: a mapping {{'plant': {{...}}, 'controller': {{...}}}} "
                         f"or {{'plant.<name>': value, ...}}")
    for k, v in (params or {}).items():
        if k in out and isinstance(v, dict):
            out[k].update(v)
        elif "." in k and k.split(".", 1)[0] in out:
            comp, nm = k.split(".", 1)
            out[comp][nm] = cast(Value, v)     # a 'component.name' key takes one value
        else:
            raise ValueError(f"params: key '{k}': use 'plant.<name>' / 'controller.<name>', or "
                             f"'plant' / 'controller' with a dict")
    return out


ON_DISCARD = ("truncate", "raise")
COUPLINGS = ("gauss-seidel", "jacobi")
MODES = {1: "FTDSMC", 2: "PD"}


def _real(name: str, value: object) -> float:
    """`value` as a float: a real number (not a bool), finite; ValueError naming `name` otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not math.isfinite(float(value)):
        raise ValueError(f"{name} = {value!r}: must be a finite number")
    return float(value)


def check_arguments(mode: int, t_end: float, h: float, coupling: str = "gauss-seidel",
                    progress_every: float = 10.0, thrusters: bool = False, tau_applied: bool = False,
                    on_discard: str = "truncate") -> int:
    """Check run_closed_loop's arguments (ValueError naming the argument and its value); returns
    the number of steps N = t_end / h.

    Parameters
    ----------
    mode : 1 (FTDSMC) or 2 (PD).
    t_end, h : finite, h > 0, t_end >= h and a whole number of steps (|N h - t_end| <= 1e-9
        t_end, the campaign's rule: the FMUs' stop time is t_end, the last step ends at N h).
    coupling : one of COUPLINGS.
    progress_every : finite, > 0.
    thrusters, tau_applied : whether thrusters_fmu and tau_applied were given: tau_applied
        needs the thrusters.
    on_discard : one of ON_DISCARD.
    """
    if isinstance(mode, bool) or not isinstance(mode, (int, np.integer)) or int(mode) not in MODES:
        raise ValueError(f"mode = {mode!r}: must be 1 (FTDSMC) or 2 (PD)")
    h = _real("h", h)
    if h <= 0:
        raise ValueError(f"h = {h!r}: the communication step must be > 0")
    t_end = _real("t_end", t_end)
    if t_end < h:
        raise ValueError(f"t_end = {t_end!r}: must be at least one step (h = {h!r})")
    n = int(round(t_end / h))
    if abs(n * h - t_end) > 1e-9 * t_end:
        raise ValueError(f"t_end = {t_end!r}: not a whole number of steps h = {h!r} "
                         f"({t_end / h!r} steps)")
    if coupling not in COUPLINGS:
        raise ValueError(f"coupling = {coupling!r}: must be one of {', '.join(map(repr, COUPLINGS))}")
    if _real("progress_every", progress_every) <= 0:
        raise ValueError(f"progress_every = {progress_every!r}: must be > 0")
    wiring.check_tau_applied(thrusters, tau_applied, "tau_applied", "thrusters_fmu")
    if on_discard not in ON_DISCARD:
        raise ValueError(f"on_discard = {on_discard!r}: must be one of {', '.join(map(repr, ON_DISCARD))}")
    return n


def _expand(fmu_path: str, values: Mapping[str, Value], argument: str) -> dict[str, Value]:
    """scenario.expand, an unknown name or a bad value a ValueError naming `argument`."""
    from . import scenario as sc
    try:
        return sc.expand(fmu_path, values)
    except (KeyError, TypeError, ValueError) as e:
        text = e.args[0] if isinstance(e, KeyError) and e.args else str(e)
        raise ValueError(f"{argument}: {text}") from None


def _fmu_argument(name: str, value: PathArg) -> str:
    """The path of an FMU argument; ValueError naming it when it is no file."""
    if not isinstance(value, (str, Path)) or not Path(value).is_file():
        raise ValueError(f"{name} = {str(value)!r}: no such FMU file")
    return str(value)


def run_closed_loop(plant_fmu: PathArg, controller_fmu: PathArg, mode: int, t_end: float = 100.0, h: float = 1e-3,
                    params: Mapping[str, Value | dict[str, Value]] | None = None,
                    progress: Callable[[float, float], object] | None = None, progress_every: float = 10.0,
                    scenario: bool = True, coupling: str = "gauss-seidel",
                    thrusters_fmu: PathArg | None = None,
                    thruster_params: Mapping[str, Value] | None = None,
                    measured: bool = False, tau_applied: bool = False,
                    on_discard: str = "truncate", plant_interface: str = "CoSimulation",
                    solver: str = "CVode", rtol: float = 1e-6, atol: float = 1e-8) -> Result:
    """Run the closed loop plant+controller with fmpy's FMU2Slave (FMI 2.0 FMUs) or FMU3Slave
    (FMI 3.0 FMUs, e.g. target/fmu/fmi3/*.fmu), chosen per FMU by its fmiVersion.

    mode: controller `mode` (1 FTDSMC, 2 PD). params: extra parameter values (names as in the
    model descriptions; vectors may be given by base name, e.g. {'plant': {'eta_0': [...]}}).
    scenario: start from the paper scenario's explicit values (uuvfmu.scenario.PAPER).
    progress(t, wall_seconds): called every `progress_every` seconds of simulated time.
    coupling: "gauss-seidel" (default: the protocol of docs/ARCHITECTURE.md) or "jacobi", a
    diagnostic that reproduces libcosim's / fmpy.ssp's exchange: the plant gets the tau the
    controller computed from the plant outputs of t_{k-1} (controller outputs read before its
    inputs are updated to t_k). With `tau_applied` it is uuv_master's Jacobi coupling, not
    libcosim's exchange: libcosim and fmpy.ssp give the controller the tau_alloc of the
    previous command (uuvfmu.cosim).
    thrusters_fmu: put the thruster FMU between them (controller tau -> thrusters tau_cmd,
    thrusters tau -> plant tau), with `thruster_params` (ignored without `thrusters_fmu`).
    measured: give the controller the plant's eta_meas, eta_dot_meas, eta_ddot_meas (its
    measurement noise and bias, docs/MODEL.md) instead of the true eta, eta_dot, eta_ddot; the
    metrics are then those of the vehicle's true error e_true.
    tau_applied: with `thrusters_fmu` only (ValueError naming the argument otherwise): wire the
    thrusters' tau_alloc to the controller's tau_applied at every sample (uuvfmu.wiring;
    docs/DEMO.md, "Failures") and initialize the controller with
    wiring.controller_parameters(tau_applied=True) (tau_applied_wired = true, over any value of
    `params`); Result.tau_alloc records what the controller got.
    on_discard: what a discarded step does (an FMU's doStep returning Discard, e.g. the plant at
    its pitch limit: the vehicle capsized). "truncate" (default): the run ends there and the
    Result holds the samples t_0..t_k read before the discarded doStep(t_k, h), with
    Result.ended (RunEnd: the time t_k, the FMU, its status and logged message; end_time,
    end_reason) and NaN metrics. "raise": StepDiscarded (an FMICallException with status 2, as
    fmpy raises it) and no Result. A run that reaches t_end has ended = None and is the same
    either way. An Error or Fatal status raises FMICallException either way.
    plant_interface: "CoSimulation" (default: the plant's own RK4 doStep) or "ModelExchange"
    (an FMI 2.0 plant only): the plant instantiated as FMI 2.0 Model Exchange and integrated
    over each communication step, tau held, by `solver` ("CVode": fmpy's SUNDIALS CVode, BDF;
    "scipy" or "scipy:<method>": scipy.integrate.solve_ivp, DOP853 by default) with relative
    and absolute tolerances `rtol`, `atol` (uuvfmu.exchange); the same protocol and Result.
    An event indicator crossing at which the plant asks to terminate (its validity bounds)
    ends the run as a discarded step does (on_discard), Result.ended.status
    "terminateSimulation", its message the event time and the plant's warning. The plant's
    per-step randomness (noise, Gauss-Markov current) is refused under Model Exchange (the FMU
    fails at exit of initialization mode). solver, rtol, atol are ignored under Co-Simulation.

    Raises
    ------
    ValueError
        A bad argument, named with its value (check_arguments; an unknown parameter name in
        `params` or `thruster_params`; an FMU path that is no file; `measured` with a plant
        that has no measured outputs).
    fmpy.fmi1.FMICallException
        An FMU call returned Error or Fatal (or, with on_discard="raise", Discard).
    """
    n_steps = check_arguments(mode, t_end, h, coupling, progress_every, thrusters_fmu is not None,
                              tau_applied, on_discard)
    from . import scenario as sc
    model_exchange = plant_interface != "CoSimulation"
    if model_exchange:
        from . import exchange
        exchange.check_interface(plant_interface, solver, rtol, atol)

    plant_fmu = _fmu_argument("plant_fmu", plant_fmu)
    controller_fmu = _fmu_argument("controller_fmu", controller_fmu)
    if thrusters_fmu is not None:
        thrusters_fmu = _fmu_argument("thrusters_fmu", thrusters_fmu)
    if measured:
        vs = names.variables(plant_fmu)
        missing = [b for b in wiring.MEASURED if b not in vs and f"{b}[1]" not in vs]
        if missing:
            raise ValueError(f"measured = True: the plant FMU {Path(plant_fmu).name} has no "
                             f"{', '.join(missing)}")
    extra = _split_params(params)
    if scenario:
        pv = sc.scenario_params(plant_fmu, controller_fmu, mode=mode)
    else:
        pv = {"plant": {}, "controller": sc.expand(controller_fmu, {"mode": mode})}
    pv["plant"].update(_expand(plant_fmu, extra["plant"], "params['plant']"))
    pv["controller"].update(_expand(controller_fmu, extra["controller"], "params['controller']"))
    pv["controller"].update(sc.expand(controller_fmu, wiring.controller_parameters(tau_applied)))
    thr_values = (_expand(str(thrusters_fmu), dict(thruster_params or {}), "thruster_params")
                  if thrusters_fmu is not None else {})

    n = N_AXES
    slaves: list[_Slave] = []
    try:
        plant = (exchange.MePlant(plant_fmu, "plant", solver, rtol, atol) if model_exchange
                 else _adapter(plant_fmu, "plant"))
        slaves.append(plant)
        ctrl = _adapter(controller_fmu, "controller")
        slaves.append(ctrl)
        thr = None
        if thrusters_fmu is not None:
            thr = _adapter(str(thrusters_fmu), "thrusters")
            slaves.append(thr)
        plant.initialize(t_end, pv["plant"])
        ctrl.initialize(t_end, pv["controller"])
        if thr is not None:
            thr.initialize(t_end, thr_values)
        rec = _loop_until(plant, ctrl, n_steps, h, coupling == "jacobi", progress, progress_every, thr,
                          PLANT_OUTPUTS_MEASURED if measured else PLANT_OUTPUTS, tau_applied,
                          stop_on_discard=on_discard == "truncate")
        if rec.ended is None:
            for sl in slaves:
                sl.terminate()
    finally:
        for sl in slaves:
            try:
                sl.free()
            except Exception:
                pass

    rec_p, rec_c, rec_t, rec_a = rec.plant, rec.controller, rec.thrusters, rec.allocated
    t = np.arange(len(rec_p), dtype=float) * h
    versions = {plant.fmi_version, ctrl.fmi_version}
    eta_at = 4 * n if measured else 0      # the true eta, eta_dot in the recorded block
    r = Result(mode=mode, h=h, t=t,
               eta=rec_p[:, eta_at:eta_at + n], eta_dot=rec_p[:, eta_at + n:eta_at + 2 * n],
               nu=rec_p[:, 3 * n:4 * n],
               tau=rec_c[:, 0:n], e=rec_c[:, n:2 * n], s=rec_c[:, 2 * n:3 * n], eta_d=rec_c[:, 3 * n:4 * n],
               wall_time=rec.wall_time,
               fmi_version=plant.fmi_version if len(versions) == 1 else f"{plant.fmi_version}/{ctrl.fmi_version}",
               ended=rec.ended)
    if rec_t is not None:
        r.tau_applied, r.thrust = rec_t[:, 0:n], rec_t[:, n:n + 8]
        r.power, r.alpha = rec_t[:, n + 8], rec_t[:, n + 9]
    if rec_a is not None:
        r.tau_alloc = rec_a
    if measured:
        r.eta_meas = rec_p[:, 0:n]
        r.e_true = tracking_error(r.eta, r.eta_d)
    if r.ended is None:
        r.metrics = metrics(r.t, r.e_true if measured else r.e, r.tau, t_end=t_end)
    else:
        r.metrics = {k: np.full(n, math.nan) for k in METRIC_NAMES}
    return r


def tracking_error(eta: np.ndarray, eta_d: np.ndarray) -> np.ndarray:
    """e1 = eta - eta_d with pitch and yaw wrapped into (-pi, pi], as the controllers form it
    (uuv::control::tracking_error)."""
    e = np.asarray(eta, dtype=float) - np.asarray(eta_d, dtype=float)
    a = e[:, 3:5]
    e[:, 3:5] = np.where((a > -math.pi) & (a <= math.pi), a, math.pi - np.mod(math.pi - a, 2 * math.pi))
    return e


def _loop(plant: _Slave, ctrl: _Slave, n_steps: int, h: float, jacobi: bool,
          progress: Callable[[float, float], object] | None,
          progress_every: float,
          thr: _Slave | None = None,
          plant_outputs: Sequence[str] = PLANT_OUTPUTS,
          tau_applied: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, float]:
    """The stepping loop of the protocol over two initialized adapters (three with the
    thrusters); returns the recorded plant outputs (`plant_outputs`: the first three go to
    the controller's eta, eta_dot, eta_ddot; default eta, eta_dot, eta_ddot, nu), controller
    outputs (tau, e, s, eta_d) and thruster outputs (tau, thrust, power, alpha, roll_moment;
    None without) at t_0..t_N, and the loop's wall time. `tau_applied`: wire the thrusters'
    tau_alloc to the controller's tau_applied (the controller initialized with
    wiring.controller_parameters(tau_applied=True)); `_loop_until` also records what it
    got."""
    rec = _loop_until(plant, ctrl, n_steps, h, jacobi, progress, progress_every, thr, plant_outputs,
                      tau_applied, stop_on_discard=False)
    return rec.plant, rec.controller, rec.thrusters, rec.wall_time


@dataclass
class _Recorded:
    """What `_loop_until` recorded: one row per sample t_0..t_N (t_0..t_k when ended)."""
    plant: np.ndarray
    controller: np.ndarray
    thrusters: np.ndarray | None
    allocated: np.ndarray | None
    wall_time: float
    ended: RunEnd | None = None


def _loop_until(plant: _Slave, ctrl: _Slave, n_steps: int, h: float, jacobi: bool,
                progress: Callable[[float, float], object] | None,
                progress_every: float,
                thr: _Slave | None = None,
                plant_outputs: Sequence[str] = PLANT_OUTPUTS,
                tau_applied: bool = False,
                stop_on_discard: bool = False) -> _Recorded:
    """The loop of `_loop`, also recording the thrusters' tau_alloc set as the controller's
    tau_applied at each sample (`allocated`; None without `tau_applied`). stop_on_discard: a discarded doStep(t_k, h) (StepDiscarded)
    ends the loop instead of raising; the samples are then t_0..t_k (those of t_k were read
    before the step) and `ended` says where and why."""
    if tau_applied and thr is None:
        raise ValueError("tau_applied: the tau_applied wiring needs the thrusters (thr)")
    n = N_AXES
    p_buf = (fmi2Real * (len(plant_outputs) * n))()       # fmi2Real = fmi3Float64 = c_double
    c_buf = (fmi2Real * (len(CONTROLLER_OUTPUTS) * n))()
    p_arr = np.ctypeslib.as_array(p_buf)
    c_arr = np.ctypeslib.as_array(c_buf)
    rec_p = np.empty((n_steps + 1, len(p_arr)))
    rec_c = np.empty((n_steps + 1, len(c_arr)))

    p_get = plant.getter(plant_outputs, p_buf)            # plant outputs -> p_buf
    c_set = ctrl.setter(CONTROLLER_INPUTS, p_buf)         # p_buf[0:15] -> controller inputs
    c_get = ctrl.getter(CONTROLLER_OUTPUTS, c_buf)        # controller outputs -> c_buf
    p_step, c_step = plant.stepper(h), ctrl.stepper(h)
    if thr is None:
        p_set = plant.setter(PLANT_INPUTS, c_buf)         # c_buf[0:5] = tau -> plant

        def actuate(tk: float) -> None:
            p_set()

        def step_thrusters(tk: float) -> None:
            pass
    else:
        parts = [*THRUSTER_VECTORS, *((x, 0) for x in THRUSTER_SCALARS)]
        t_buf = (fmi2Real * sum(max(k, 1) for _, k in parts))()
        t_arr = np.ctypeslib.as_array(t_buf)
        rec_t = np.empty((n_steps + 1, len(t_arr)))
        t_set = thr.setter(THRUSTER_INPUTS, c_buf)        # c_buf[0:5] = tau -> tau_cmd
        t_get = thr.raw_getter(parts, t_buf)              # thrusters' tau, thrust, ... -> t_buf
        p_set = plant.setter(PLANT_INPUTS, t_buf)         # t_buf[0:5] = thrusters' tau -> plant
        t_step = thr.stepper(h)
        if tau_applied:
            a_buf = (fmi2Real * n)()
            a_arr = np.ctypeslib.as_array(a_buf)
            rec_a = np.empty((n_steps + 1, n))
            a_get = thr.getter(THRUSTER_ALLOCATED, a_buf)        # thrusters' tau_alloc -> a_buf
            a_set = ctrl.setter(CONTROLLER_APPLIED, a_buf)       # a_buf -> controller tau_applied

            def command() -> None:
                t_set()
                t_get()
                a_get()
                a_set()
        else:
            def command() -> None:
                t_set()
                t_get()

        def actuate(tk: float) -> None:
            command()
            p_set()

        def step_thrusters(tk: float) -> None:
            t_step(tk)

    every = max(1, int(round(progress_every / h)))
    ended: RunEnd | None = None
    wall0 = _time.perf_counter()
    for k in range(n_steps):
        tk = k * h
        p_get()                             # 1. plant outputs at t_k
        if jacobi and k > 0:                #    (diagnostic: outputs of old inputs)
            c_get()
            c_set()
        else:
            c_set()                         # 2. controller inputs (first 15 entries)
            c_get()                         #    controller outputs tau_k, e, s, eta_d
        actuate(tk)                         # 3. tau_k (first 5 entries) on the plant, or
                                            #    on the thrusters (their tau_alloc on the
                                            #    controller) and their tau on the plant
        try:
            p_step(tk)                      #    plant t_k -> t_k + h
            c_step(tk)                      # 4. controller t_k -> t_k + h
            step_thrusters(tk)              #    (thrusters t_k -> t_k + h)
        except StepDiscarded as e:
            if not stop_on_discard:
                raise
            ended = RunEnd.of(e)            # the buffers still hold the values of t_k
        rec_p[k] = p_arr
        rec_c[k] = c_arr
        if thr is not None:
            rec_t[k] = t_arr
            if tau_applied:
                rec_a[k] = a_arr
        if ended is not None:
            m = k + 1
            return _Recorded(rec_p[:m].copy(), rec_c[:m].copy(), rec_t[:m].copy() if thr is not None else None,
                             rec_a[:m].copy() if tau_applied else None, _time.perf_counter() - wall0, ended)
        if progress is not None and (k + 1) % every == 0:
            progress((k + 1) * h, _time.perf_counter() - wall0)
    # the sample at t_N: steps 1-2 only
    p_get()
    c_set()
    c_get()
    rec_p[n_steps] = p_arr
    rec_c[n_steps] = c_arr
    if thr is None:
        return _Recorded(rec_p, rec_c, None, None, _time.perf_counter() - wall0)
    command()
    rec_t[n_steps] = t_arr
    if not tau_applied:
        return _Recorded(rec_p, rec_c, rec_t, None, _time.perf_counter() - wall0)
    rec_a[n_steps] = a_arr
    return _Recorded(rec_p, rec_c, rec_t, rec_a, _time.perf_counter() - wall0)


# ---------------------------------------------------------------------------------------- metrics

SETTLE_BAND = 0.02


def late_rms(t: np.ndarray, e: np.ndarray, t_from: float | None = None) -> np.ndarray:
    """Per-axis RMS of e over t >= t_from (default: the second half of the horizon)."""
    t = np.asarray(t)
    if t_from is None:
        t_from = 0.5 * (t[-1] + (t[1] - t[0] if len(t) > 1 else 0.0))
    m = t >= t_from - 1e-12
    return np.sqrt(np.mean(np.asarray(e)[m] ** 2, axis=0))


def settling_time(t: np.ndarray, e: np.ndarray, band: float = SETTLE_BAND) -> np.ndarray:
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


METRIC_NAMES = ("late_rms", "settling_time", "max_abs_tau", "total_variation")


def metrics(t: np.ndarray, e: np.ndarray, tau: np.ndarray, t_end: float | None = None) -> dict[str, np.ndarray]:
    """Per-axis metrics of a run: late_rms (over t >= t_end / 2; default: late_rms's),
    settling_time, max_abs_tau and total_variation (of tau), keyed by METRIC_NAMES.

    Raises
    ------
    ValueError
        t not a non-empty vector, e or tau not one row per sample of t, t_end not finite > 0.
    """
    t, e, tau = np.asarray(t), np.asarray(e), np.asarray(tau)
    if t.ndim != 1 or len(t) == 0:
        raise ValueError(f"t: must be a non-empty vector, got shape {t.shape}")
    for name, x in (("e", e), ("tau", tau)):
        if x.ndim != 2 or len(x) != len(t):
            raise ValueError(f"{name}: must have one row per sample of t ({len(t)}), got shape {x.shape}")
    if t_end is not None and (not math.isfinite(t_end) or t_end <= 0):
        raise ValueError(f"t_end = {t_end!r}: must be finite and > 0")
    t_from = 0.5 * t_end if t_end is not None else None
    return {
        "late_rms": late_rms(t, e, t_from),
        "settling_time": settling_time(t, e),
        "max_abs_tau": np.max(np.abs(tau), axis=0),
        "total_variation": np.sum(np.abs(np.diff(tau, axis=0)), axis=0),
    }
