"""A campaign's description: a small TOML file, every key optional (docs/CAMPAIGN.md lists
them; `uuvfmu campaign --print-config` prints the defaults as TOML).

A key this module does not know, or a value of the wrong type or range, is a `ConfigError`
naming the key (`perturbation.size: must be in (0, 1), got 1.5`), before anything runs.
"""
from __future__ import annotations

import difflib
import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any, cast

from .. import PathArg

CONTROLLERS = {"ftdsmc": 1, "pd": 2}   # name -> the controller FMU's `mode`
MASTERS = ("rust", "fmpy")
COMPONENTS = ("plant", "controller", "thrusters")   # the [fixed.*] tables
# The thruster FMU's `thruster_failed` range (the BlueROV2 Heavy has 8; 0 = none).
MAX_THRUSTERS = 8
# The thruster FMU's `allocation`: its value -> the method's name.
ALLOCATIONS = {1: "direct", 2: "prioritized"}
# The plant parameters a campaign may perturb (relative to the controller's nominal model,
# the BlueROV2 Heavy data that both FMUs start from). Vectors are perturbed element by element.
VEHICLE = ("m", "Iy", "Iz", "added_mass", "d_lin", "d_quad", "W", "B", "zb")


class ConfigError(ValueError):
    """A campaign configuration that cannot run; the message names the key."""


@dataclass(frozen=True)
class Perturbation:
    # each vehicle parameter x0 becomes x0 * (1 + size * (2u - 1)), u uniform in [0, 1)
    size: float = 0.3
    vehicle: tuple[str, ...] = VEHICLE
    # uniform ranges [low, high]
    disturbance_scale: tuple[float, float] = (0.5, 1.5)
    disturbance_phase: tuple[float, float] = (0.0, 4.0 * math.pi)   # eq. 29's period
    # initial position eta_0[1..3] within +-position [m], pitch and yaw within +-attitude [rad]
    position: float = 0.5
    attitude: float = 0.1


@dataclass(frozen=True)
class Current:
    """The ocean current (the plant's `current[1..3]`, earth frame NED, and its Gauss-Markov
    part), off by default (empty ranges)."""
    # [low, high] horizontal speed [m/s], in the direction `heading`
    speed: tuple[float, ...] = ()
    # [low, high] direction the water flows to [rad], from north (0) towards east (pi / 2):
    # current[1] = speed cos(heading), current[2] = speed sin(heading); with `speed` only
    heading: tuple[float, float] = (0.0, 2.0 * math.pi)
    # [low, high] vertical component current[3] [m/s, positive down]
    down: tuple[float, ...] = ()
    # [low, high] stationary std of the Gauss-Markov current [m/s], on the north and east
    # axes (current_gm_std[1..2]; [3] stays the plant's, 0 unless fixed)
    gm_std: tuple[float, ...] = ()
    # its time constant [s] (current_gm_time_constant), set with gm_std
    gm_time_constant: float = 60.0


@dataclass(frozen=True)
class Noise:
    """Measurement noise: a factor in `scale` on a base specification (white-noise std and
    constant bias per channel of eta, eta_dot, eta_ddot: the plant's `*_noise_std[1..5]`,
    `*_bias[1..5]`); off by default (empty scale). With it the controller gets the plant's
    measured outputs (eta_meas, ...), the metrics are of the true error, and the plant's `seed`
    is the sample's. The base stds are uuvfmu.scenario.NAVIGATION_NOISE (docs/MODEL.md,
    "Measurement noise"), the biases 0."""
    scale: tuple[float, ...] = ()
    # [m, m, m, rad, rad], [m/s, ..., rad/s], [m/s2, ..., rad/s2]
    eta_std: tuple[float, ...] = (0.02, 0.02, 0.002, 0.002, 0.005)
    eta_bias: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    eta_dot_std: tuple[float, ...] = (0.01, 0.01, 0.005, 0.002, 0.002)
    eta_dot_bias: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    eta_ddot_std: tuple[float, ...] = (0.05, 0.05, 0.05, 0.01, 0.01)
    eta_ddot_bias: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)


NOISE_CHANNELS = ("eta", "eta_dot", "eta_ddot")


@dataclass(frozen=True)
class OptionalAxes:
    """Extra axes, off by default (empty / false)."""
    # communication steps to choose from [s] (each must divide t_end)
    h: tuple[float, ...] = ()
    # [low, high] factor on tau_max_base: the controller saturates at factor * tau_max_base
    saturation: tuple[float, ...] = ()
    tau_max_base: tuple[float, ...] = (20.0, 60.0, 80.0, 10.0, 8.0)
    # one-step coupling delay (Jacobi exchange) on half of the samples
    delay: bool = False
    # every run through the thruster FMU (controller -> uuv_thrusters -> plant)
    thrusters: bool = False
    # candidate failed thrusters (1..8; 0 = none): a sample fails one of them with probability
    # failure_probability, each equally likely; implies thrusters
    failed_thruster: tuple[int, ...] = ()
    failure_probability: float = 1.0
    # [low, high] the time [s] a failed thruster fails (the thruster FMU's `failure_time`);
    # needs failed_thruster, and has no effect on a sample without a failure
    failure_time: tuple[float, ...] = ()
    # candidate allocation methods (the thruster FMU's `allocation`, ALLOCATIONS), one per
    # sample, each equally likely; implies thrusters
    allocation: tuple[int, ...] = ()
    # with the thruster FMU: the worker wires the thrusters' `tau_alloc` (the force their
    # allocation yields) into the controller's `tau_applied` input
    tau_applied: bool = True
    current: Current = field(default_factory=Current)
    noise: Noise = field(default_factory=Noise)

    @property
    def uses_thrusters(self) -> bool:
        return self.thrusters or bool(self.failed_thruster) or bool(self.allocation)


@dataclass(frozen=True)
class Curve:
    """The robustness curve: `samples` vehicles, the same ones at every size."""
    sizes: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
    samples: int = 200


@dataclass(frozen=True)
class DisturbanceCurve:
    """The disturbance curve: `samples` vehicles at the perturbation size `perturbation.size`,
    the same ones at every scale of `scales` (the plant's `disturbance_scale`, which multiplies
    eq. 29: 1 = the paper's disturbance), in place of the sampled scale."""
    scales: tuple[float, ...] = (0.5, 1.0, 1.25, 1.5, 1.6, 1.7, 1.8, 2.0, 2.5, 3.0)
    samples: int = 50


@dataclass(frozen=True)
class Config:
    seed: int = 20261215
    samples: int = 1000
    controllers: tuple[str, ...] = ("ftdsmc", "pd")
    t_end: float = 100.0
    h: float = 1e-3
    # success: late RMS below `bound` on every axis
    bound: float = 1e-3
    master: str = "rust"
    # runs per Dask task
    chunk: int = 10
    perturbation: Perturbation = field(default_factory=Perturbation)
    optional: OptionalAxes = field(default_factory=OptionalAxes)
    curve: Curve = field(default_factory=Curve)
    disturbance_curve: DisturbanceCurve = field(default_factory=DisturbanceCurve)
    # parameter values every run gets, by FMU variable name: {"plant": {"zb": 0.05}, ...};
    # "thrusters" applies with the thruster FMU in the loop
    fixed: Mapping[str, Mapping[str, float | int | bool]] = field(
        default_factory=lambda: {"plant": {}, "controller": {}, "thrusters": {}})

    def with_(self, **changes: Any) -> Config:
        """A copy with top-level keys changed (and checked)."""
        return from_dict({**to_dict(self), **changes})


def _err(key: str, msg: str) -> ConfigError:
    return ConfigError(f"{key}: {msg}")


def _number(key: str, v: object) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise _err(key, f"must be a finite number, got {v!r}")
    return float(v)


def _int(key: str, v: object, lo: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise _err(key, f"must be an integer >= {lo}, got {v!r}")
    return v


def _range(key: str, v: object, lo: float = -math.inf, hi: float = math.inf) -> tuple[float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise _err(key, f"must be [low, high], got {v!r}")
    a, b = _number(key, v[0]), _number(key, v[1])
    if not (lo <= a <= b <= hi):
        raise _err(key, f"must be [low, high] with {lo} <= low <= high <= {hi}, got {v!r}")
    return a, b


def _optional_range(key: str, v: object, lo: float = -math.inf, hi: float = math.inf) -> tuple[float, ...]:
    """[] (off) or [low, high]."""
    return () if v == [] or v == () else _range(key, v, lo, hi)


def _vector(key: str, v: object, n: int, lo: float = -math.inf) -> tuple[float, ...]:
    if not isinstance(v, (list, tuple)) or len(v) != n:
        raise _err(key, f"must be {n} numbers, got {v!r}")
    out = tuple(_number(key, x) for x in v)
    if any(x < lo for x in out):
        raise _err(key, f"must be {n} numbers >= {lo}, got {v!r}")
    return out


def _section(key: str, v: object) -> dict[str, Any]:
    if not isinstance(v, dict):
        raise _err(key, f"must be a table, got {v!r}")
    return v


def did_you_mean(name: str, known: Sequence[str]) -> str:
    """"; did you mean `x`?" with the known names closest to `name` (difflib), or "" when none
    is close."""
    close = difflib.get_close_matches(name, list(known), n=3)
    return _suggestion(close)


def _suggestion(close: Sequence[str]) -> str:
    if not close:
        return ""
    return "; did you mean " + " or ".join(f"`{x}`" for x in close) + "?"


def _unknown_key(key: str, name: str, known: Sequence[str]) -> ConfigError:
    return _err(key, f"unknown key (known: {', '.join(sorted(known))}){did_you_mean(name, known)}")


def _known(prefix: str, d: Mapping[str, Any], cls: type) -> None:
    names = [f.name for f in fields(cls)]
    for k in d:
        if k not in names:
            raise _unknown_key(f"{prefix}{k}", k, names)


def from_dict(d: Mapping[str, Any]) -> Config:
    """The checked Config of a parsed TOML document."""
    _known("", d, Config)
    base = Config()
    p = _section("perturbation", d.get("perturbation", {}))
    _known("perturbation.", p, Perturbation)
    o = _section("optional", d.get("optional", {}))
    _known("optional.", o, OptionalAxes)
    c = _section("curve", d.get("curve", {}))
    _known("curve.", c, Curve)
    dc = _section("disturbance_curve", d.get("disturbance_curve", {}))
    _known("disturbance_curve.", dc, DisturbanceCurve)
    fx = _section("fixed", d.get("fixed", {}))
    for k, v in fx.items():
        if k not in COMPONENTS:
            raise _unknown_key(f"fixed.{k}", k, COMPONENTS)
        for name, x in _section(f"fixed.{k}", v).items():
            if not isinstance(x, (bool, int, float)):
                raise _err(f"fixed.{k}.{name}", f"must be a number or a boolean, got {x!r}")

    bp = base.perturbation
    size = _number("perturbation.size", p.get("size", bp.size))
    if not 0 < size < 1:
        raise _err("perturbation.size", f"must be in (0, 1), got {size}")
    vehicle = p.get("vehicle", list(bp.vehicle))
    if not isinstance(vehicle, list) or any(v not in VEHICLE for v in vehicle):
        wrong = next((v for v in vehicle if v not in VEHICLE), None) if isinstance(vehicle, list) else None
        hint = did_you_mean(wrong, VEHICLE) if isinstance(wrong, str) else ""
        raise _err("perturbation.vehicle", f"must be a list of {', '.join(VEHICLE)}, got {vehicle!r}{hint}")
    perturbation = Perturbation(
        size=size,
        vehicle=tuple(vehicle),
        disturbance_scale=_range("perturbation.disturbance_scale",
                                 p.get("disturbance_scale", bp.disturbance_scale)),
        disturbance_phase=_range("perturbation.disturbance_phase",
                                 p.get("disturbance_phase", bp.disturbance_phase)),
        position=_number("perturbation.position", p.get("position", bp.position)),
        attitude=_number("perturbation.attitude", p.get("attitude", bp.attitude)),
    )
    if not 0 <= perturbation.attitude < 1.5:
        raise _err("perturbation.attitude", f"must be in [0, 1.5) rad, got {perturbation.attitude}")
    if perturbation.position < 0:
        raise _err("perturbation.position", f"must be >= 0, got {perturbation.position}")

    t_end = _number("t_end", d.get("t_end", base.t_end))
    h = _number("h", d.get("h", base.h))
    if not (t_end > 0 and h > 0):
        raise _err("t_end" if t_end <= 0 else "h", "must be > 0")
    _check_divides("h", h, t_end)

    bo = base.optional
    hs = o.get("h", list(bo.h))
    if not isinstance(hs, list):
        raise _err("optional.h", f"must be a list of steps, got {hs!r}")
    for i, x in enumerate(hs):
        if _number(f"optional.h[{i}]", x) <= 0:
            raise _err(f"optional.h[{i}]", f"must be > 0, got {x}")
        _check_divides(f"optional.h[{i}]", float(x), t_end)
    sat = o.get("saturation", list(bo.saturation))
    saturation: tuple[float, ...] = () if sat == [] else _range("optional.saturation", sat, 0.0)
    if saturation and saturation[0] <= 0:
        raise _err("optional.saturation", f"factors must be > 0, got {sat!r}")
    base_tau = o.get("tau_max_base", list(bo.tau_max_base))
    if not isinstance(base_tau, list) or len(base_tau) != 5 or any(
            _number("optional.tau_max_base", x) <= 0 for x in base_tau):
        raise _err("optional.tau_max_base", f"must be 5 positive numbers, got {base_tau!r}")
    delay = o.get("delay", bo.delay)
    if not isinstance(delay, bool):
        raise _err("optional.delay", f"must be true or false, got {delay!r}")
    thrusters = o.get("thrusters", bo.thrusters)
    if not isinstance(thrusters, bool):
        raise _err("optional.thrusters", f"must be true or false, got {thrusters!r}")
    failed = o.get("failed_thruster", list(bo.failed_thruster))
    if (not isinstance(failed, list)
            or any(isinstance(x, bool) or not isinstance(x, int) or not 0 <= x <= MAX_THRUSTERS for x in failed)
            or len(set(failed)) != len(failed)):
        raise _err("optional.failed_thruster", f"must be a list of distinct thrusters 0..{MAX_THRUSTERS} "
                                               f"(0 = none), got {failed!r}")
    p_fail = _number("optional.failure_probability", o.get("failure_probability", bo.failure_probability))
    if not 0 < p_fail <= 1:
        raise _err("optional.failure_probability", f"must be in (0, 1], got {p_fail}")
    layout = fx.get("thrusters", {}).get("layout", 1)
    if layout == 2 and any(x > 5 for x in failed):
        raise _err("optional.failed_thruster", f"fixed.thrusters.layout = 2 has thrusters 1..5, got {failed!r}")
    failure_time = _optional_range("optional.failure_time", o.get("failure_time", list(bo.failure_time)),
                                   0.0, t_end)
    if failure_time and not failed:
        raise _err("optional.failure_time", "needs optional.failed_thruster: it is the time the sample's failed "
                                            "thruster fails")
    allocation = o.get("allocation", list(bo.allocation))
    if (not isinstance(allocation, list)
            or any(isinstance(x, bool) or not isinstance(x, int) or x not in ALLOCATIONS for x in allocation)
            or len(set(allocation)) != len(allocation)):
        raise _err("optional.allocation", "must be a list of distinct allocations "
                                          f"({', '.join(f'{k} = {v}' for k, v in ALLOCATIONS.items())}), "
                                          f"got {allocation!r}")
    for key, on in (("failure_time", bool(failure_time)), ("allocation", bool(allocation))):
        if on and key in fx.get("thrusters", {}):
            raise _err(f"optional.{key}", f"sampled, and fixed.thrusters.{key} would override it on every run "
                                          f"(keep one of them)")
    tau_applied = o.get("tau_applied", bo.tau_applied)
    if not isinstance(tau_applied, bool):
        raise _err("optional.tau_applied", f"must be true or false, got {tau_applied!r}")
    current = _current(_section("optional.current", o.get("current", {})), bo.current)
    noise = _noise(_section("optional.noise", o.get("noise", {})), bo.noise)
    optional = OptionalAxes(h=tuple(float(x) for x in hs), saturation=saturation,
                            tau_max_base=tuple(float(x) for x in base_tau), delay=delay,
                            thrusters=thrusters, failed_thruster=tuple(failed),
                            failure_probability=p_fail, failure_time=failure_time,
                            allocation=tuple(allocation), tau_applied=tau_applied,
                            current=current, noise=noise)

    bc = base.curve
    sizes = c.get("sizes", list(bc.sizes))
    if not isinstance(sizes, list) or not sizes or any(not 0 < _number("curve.sizes", x) < 1 for x in sizes):
        raise _err("curve.sizes", f"must be a non-empty list of sizes in (0, 1) (no curve: curve.samples = 0), "
                                  f"got {sizes!r}")
    curve = Curve(sizes=tuple(float(x) for x in sizes),
                  samples=_int("curve.samples", c.get("samples", bc.samples), 0))
    bd = base.disturbance_curve
    scales = dc.get("scales", list(bd.scales))
    if (not isinstance(scales, list) or not scales
            or any(_number("disturbance_curve.scales", x) < 0 for x in scales) or len(set(scales)) != len(scales)):
        raise _err("disturbance_curve.scales", "must be a non-empty list of distinct scales >= 0 (1 = the paper's "
                                               "disturbance; no curve: disturbance_curve.samples = 0), "
                                               f"got {scales!r}")
    disturbance_curve = DisturbanceCurve(
        scales=tuple(float(x) for x in scales),
        samples=_int("disturbance_curve.samples", dc.get("samples", bd.samples), 0))
    if disturbance_curve.samples and "disturbance_scale" in fx.get("plant", {}):
        raise _err("disturbance_curve", "fixed.plant.disturbance_scale would override the curve's scales on every "
                                        "run (no curve: disturbance_curve.samples = 0)")

    controllers = d.get("controllers", list(base.controllers))
    if (not isinstance(controllers, list) or not controllers
            or any(x not in CONTROLLERS for x in controllers) or len(set(controllers)) != len(controllers)):
        raise _err("controllers", f"must be a non-empty list of distinct {', '.join(CONTROLLERS)}, "
                                  f"got {controllers!r}")
    master = d.get("master", base.master)
    if master not in MASTERS:
        raise _err("master", f"must be one of {', '.join(MASTERS)}, got {master!r}")
    bound = _number("bound", d.get("bound", base.bound))
    if bound <= 0:
        raise _err("bound", f"must be > 0, got {bound}")
    if fx.get("thrusters") and not optional.uses_thrusters:
        raise _err("fixed.thrusters", "set without the thruster FMU in the loop (optional.thrusters = true, "
                                      "optional.failed_thruster or optional.allocation)")
    return Config(
        seed=_int("seed", d.get("seed", base.seed), 0),
        samples=_int("samples", d.get("samples", base.samples), 0),
        controllers=tuple(controllers),
        t_end=t_end, h=h, bound=bound, master=master,
        chunk=_int("chunk", d.get("chunk", base.chunk), 1),
        perturbation=perturbation, optional=optional, curve=curve, disturbance_curve=disturbance_curve,
        fixed={k: dict(fx.get(k, {})) for k in COMPONENTS},
    )


def check_fixed(c: Config, plant_fmu: PathArg, controller_fmu: PathArg,
                thrusters_fmu: PathArg | None = None) -> None:
    """Checks every `[fixed.*]` value against its FMU's model description.

    A name must be a variable of the FMU that can be set (a parameter or an input, not an
    output), its value of the variable's type (Real: a finite number; Integer: a whole number;
    Boolean: true or false) and within the model description's min and max.

    Parameters
    ----------
    c
        The configuration.
    plant_fmu, controller_fmu
        The FMUs of `fixed.plant` and `fixed.controller`.
    thrusters_fmu
        The FMU of `fixed.thrusters` (None: the campaign has no thruster FMU, and `from_dict`
        has refused a `fixed.thrusters` table).

    Raises
    ------
    ConfigError
        Naming the key (`fixed.plant.mass: ...`), with the nearest known names for a name the
        FMU does not have.
    """
    from .. import names
    fmu_of: dict[str, PathArg | None] = {"plant": plant_fmu, "controller": controller_fmu,
                                         "thrusters": thrusters_fmu}
    for comp in COMPONENTS:
        values = c.fixed.get(comp, {})
        fmu = fmu_of[comp]
        if not values or fmu is None:
            continue
        variables = names.variables(fmu)
        fmu_name = Path(fmu).name
        for name, value in values.items():
            key = f"fixed.{comp}.{name}"
            var = variables.get(name)
            if var is None:
                raise _err(key, f"{fmu_name} has no variable `{name}`{_variable_suggestion(name, variables)}")
            if var.causality == "output":
                raise _err(key, f"`{name}` is an output of {fmu_name}: only its parameters and inputs can be set")
            _check_fixed_value(key, f"{fmu_name}'s `{name}`", var, value)


def _variable_suggestion(name: str, variables: Mapping[str, Any]) -> str:
    """"; did you mean ...?" with the settable variables nearest to `name`: by spelling
    (difflib), else those whose description has one of its words (`mass` -> `m`, "Rigid-body
    mass"), one element per vector."""
    settable = [n for n, v in variables.items() if v.causality != "output"]
    close = difflib.get_close_matches(name, settable, n=3)
    if not close:
        words = {w for w in re.split(r"[^a-z0-9]+", name.lower()) if len(w) > 2}
        bases: set[str] = set()
        for n in settable:
            base = n.split("[")[0]
            desc = set(re.split(r"[^a-z0-9]+", (variables[n].description or "").lower()))
            if words & desc and base not in bases:
                close.append(n)
                bases.add(base)
            if len(close) == 3:
                break
    return _suggestion(close)


def _check_fixed_value(key: str, what: str, var: Any, value: object) -> None:
    """`value` of the FMI type of `var`, within its min and max (`what` names the variable)."""
    from ..names import FLOAT_TYPES, INTEGER_TYPES
    if var.type in FLOAT_TYPES:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise _err(key, f"{what} is a Real: must be a finite number, got {_toml(value)}")
    elif var.type in INTEGER_TYPES:
        if isinstance(value, bool) or not isinstance(value, int):
            raise _err(key, f"{what} is an Integer: must be a whole number (no decimal point), got {_toml(value)}")
    elif var.type == "Boolean":
        if not isinstance(value, bool):
            raise _err(key, f"{what} is a Boolean: must be true or false, got {_toml(value)}")
    else:
        raise _err(key, f"{what} is of type {var.type}: a campaign sets only Real, Integer and Boolean variables")
    if isinstance(value, bool):
        return
    lo = float(var.min) if var.min is not None else -math.inf
    hi = float(var.max) if var.max is not None else math.inf
    if not lo <= value <= hi:
        raise _err(key, f"{what} must be {_bounds(lo, hi)} (its model description's range), got {_toml(value)}")


# The smallest positive normal double: a model description's min of "> 0".
_TINY = 2.2250738585072014e-308


def _bounds(lo: float, hi: float) -> str:
    """A range in words: "> 0" for a min of the smallest positive double, "in [lo, hi]", ...."""
    low = "> 0" if 0 < lo <= _TINY else f">= {lo:g}"
    if math.isinf(hi):
        return low
    if math.isinf(lo):
        return f"<= {hi:g}"
    return f"in (0, {hi:g}]" if 0 < lo <= _TINY else f"in [{lo:g}, {hi:g}]"


def _toml(v: object) -> str:
    """A value as the TOML file spells it."""
    return _value(v) if isinstance(v, (bool, int, float, str, list)) else repr(v)


def _current(c: dict[str, Any], base: Current) -> Current:
    _known("optional.current.", c, Current)
    tc = _number("optional.current.gm_time_constant", c.get("gm_time_constant", base.gm_time_constant))
    if tc <= 0:
        raise _err("optional.current.gm_time_constant", f"must be > 0, got {tc}")
    return Current(
        speed=_optional_range("optional.current.speed", c.get("speed", list(base.speed)), 0.0),
        heading=_range("optional.current.heading", c.get("heading", list(base.heading))),
        down=_optional_range("optional.current.down", c.get("down", list(base.down))),
        gm_std=_optional_range("optional.current.gm_std", c.get("gm_std", list(base.gm_std)), 0.0),
        gm_time_constant=tc,
    )


def _noise(n: dict[str, Any], base: Noise) -> Noise:
    _known("optional.noise.", n, Noise)
    scale = _optional_range("optional.noise.scale", n.get("scale", list(base.scale)), 0.0)
    spec: dict[str, tuple[float, ...]] = {}
    for ch in NOISE_CHANNELS:
        for kind, lo in (("std", 0.0), ("bias", -math.inf)):
            k = f"{ch}_{kind}"
            spec[k] = _vector(f"optional.noise.{k}", n.get(k, list(getattr(base, k))), 5, lo)
    return Noise(scale=scale, **spec)


def _check_divides(key: str, h: float, t_end: float) -> None:
    n = round(t_end / h)
    if n < 1 or abs(n * h - t_end) > 1e-9 * t_end:
        raise _err(key, f"{h} s does not divide t_end = {t_end} s into whole steps")


def load(path: PathArg) -> Config:
    """The checked Config of a TOML file."""
    try:
        with open(path, "rb") as f:
            d = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: not valid TOML: {e}") from None
    try:
        return from_dict(d)
    except ConfigError as e:
        raise ConfigError(f"{path}: {e}") from None


def to_dict(c: Config) -> dict[str, Any]:
    d = asdict(c)
    d["fixed"] = {k: dict(v) for k, v in c.fixed.items()}
    return cast(dict[str, Any], _lists(d))


def _table(name: str, d: dict[str, Any]) -> str:
    """[name] with its plain keys, then its sub-tables as [name.key]."""
    out = f"\n[{name}]\n" + "".join(f"{k} = {_value(v)}\n" for k, v in d.items() if not isinstance(v, dict))
    for k, v in d.items():
        if isinstance(v, dict):
            out += _table(f"{name}.{k}", v)
    return out


def _lists(x: object) -> object:
    if isinstance(x, dict):
        return {k: _lists(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_lists(v) for v in x]
    if is_dataclass(x):
        raise TypeError(x)
    return x


def to_toml(c: Config) -> str:
    """The Config as TOML (tomllib reads it back to the same Config)."""
    d = to_dict(c)
    top = [f"{k} = {_value(v)}" for k, v in d.items() if not isinstance(v, dict)]
    out = "\n".join(top) + "\n"
    for sec in ("perturbation", "optional", "curve", "disturbance_curve"):
        out += _table(sec, d[sec])
    for comp in COMPONENTS:
        out += f"\n[fixed.{comp}]\n" + "".join(f'"{k}" = {_value(v)}\n' for k, v in d["fixed"].get(comp, {}).items())
    return out


def _value(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return str(v)


def write(c: Config, path: PathArg) -> Path:
    p = Path(path)
    p.write_text(to_toml(c))
    return p
