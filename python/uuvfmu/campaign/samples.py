"""The campaign's samples: seeded Latin hypercube designs (scipy.stats.qmc) mapped onto the
perturbed parameters (docs/CAMPAIGN.md, "Samples").

Three stages share the mapping:
  * "main": `samples` vehicles at the perturbation size `perturbation.size`;
  * "curve": `curve.samples` vehicles (a design of their own), each at every size of
    `curve.sizes`: the same unit points scaled, so the robustness curve compares sizes on
    common samples;
  * "disturbance": `disturbance_curve.samples` vehicles (a design of their own) at the size
    `perturbation.size`, each at every scale of `disturbance_curve.scales`: the scale replaces
    the point's `disturbance_scale`, so the disturbance curve compares scales on common samples.
A unit point u in [0, 1)^d gives, per axis: a vehicle parameter x0 * (1 + size (2u - 1)),
where x0 is the plant FMU's start value (the controller's nominal model is the same data and
is not perturbed); a range [a, b] as a + (b - a) u; a list of choices as the
floor(u * len)-th (the communication step, the allocation); the delay as u >= 1/2; the failed
thruster, with probability p and candidates c_1..c_m, as c_(floor(u m / p) + 1) for u < p and
0 (none) otherwise.

Sample ids: main 0 .. samples-1, then curve size j, vehicle i at samples + j * curve.samples + i,
then disturbance scale k, vehicle i at samples + len(curve.sizes) * curve.samples
+ k * disturbance_curve.samples + i.
Each sample has its own seed, SeedSequence([campaign seed, id]), recorded with it; with the
Gauss-Markov current or measurement noise on, it is the plant's `seed` (as a signed 32-bit
integer, the same bits), so a sample's random components are those of its own seed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.stats import qmc

from .. import N_AXES, PathArg, names
from .. import scenario as sc
from .config import CONTROLLERS, NOISE_CHANNELS, Config, ConfigError

# The design's per-stage stream (SeedSequence([seed, stage])).
_STAGE = {"main": 0, "curve": 1, "disturbance": 2}


@dataclass(frozen=True)
class Axis:
    """One dimension of the design: a column of the sample table."""
    name: str
    # "relative" (x0 * (1 + size (2u - 1))), "range", "choice", "delay", "failed"
    kind: str
    nominal: float = 0.0
    low: float = 0.0
    high: float = 0.0
    choices: tuple[float, ...] = ()
    probability: float = 1.0      # "failed": the share of samples with a failure

    def value(self, u: float, size: float) -> float:
        if self.kind == "relative":
            return self.nominal * (1.0 + size * (2.0 * u - 1.0))
        if self.kind == "range":
            return self.low + (self.high - self.low) * u
        if self.kind == "choice":
            return self.choices[min(int(u * len(self.choices)), len(self.choices) - 1)]
        if self.kind == "failed":
            if u >= self.probability:
                return 0.0
            return self.choices[min(int(u / self.probability * len(self.choices)), len(self.choices) - 1)]
        return 1.0 if u >= 0.5 else 0.0          # delay: 1 = one-step coupling delay


# The axes whose values are categories, not quantities (the drivers leave them out).
CATEGORICAL = ("thruster_failed", "allocation")


@dataclass(frozen=True)
class Sample:
    id: int
    stage: str
    size: float
    seed: int
    values: dict[str, float]          # axis name -> value (the sample table's columns)


def axes(config: Config, plant_fmu: PathArg) -> list[Axis]:
    """The design's dimensions, in column order (plant names as in the FMI 2.0 FMU)."""
    vs = names.variables(plant_fmu)
    out: list[Axis] = []
    p = config.perturbation
    for base in p.vehicle:
        elements = [base] if base in vs else names.vector_names(plant_fmu, base)
        out += [Axis(nm, "relative", nominal=float(vs[nm].start)) for nm in elements]
    out.append(Axis("disturbance_scale", "range", low=p.disturbance_scale[0], high=p.disturbance_scale[1]))
    out.append(Axis("disturbance_phase", "range", low=p.disturbance_phase[0], high=p.disturbance_phase[1]))
    for i in range(N_AXES):
        r = p.position if i < 3 else p.attitude
        out.append(Axis(names.element_name("eta_0", i + 1), "range", low=-r, high=r))
    o = config.optional
    if o.h:
        out.append(Axis("h", "choice", choices=o.h))
    if o.saturation:
        out.append(Axis("saturation", "range", low=o.saturation[0], high=o.saturation[1]))
    if o.delay:
        out.append(Axis("delay", "delay"))
    c = o.current
    if c.speed:
        out.append(Axis("current_speed", "range", low=c.speed[0], high=c.speed[1]))
        out.append(Axis("current_heading", "range", low=c.heading[0], high=c.heading[1]))
    if c.down:
        out.append(Axis("current_down", "range", low=c.down[0], high=c.down[1]))
    if c.gm_std:
        out.append(Axis("current_gm_std", "range", low=c.gm_std[0], high=c.gm_std[1]))
    if o.noise.scale:
        out.append(Axis("noise_scale", "range", low=o.noise.scale[0], high=o.noise.scale[1]))
    if o.failed_thruster:
        out.append(Axis("thruster_failed", "failed", choices=tuple(float(x) for x in o.failed_thruster),
                        probability=o.failure_probability))
    if o.failure_time:
        out.append(Axis("failure_time", "range", low=o.failure_time[0], high=o.failure_time[1]))
    if o.allocation:
        out.append(Axis("allocation", "choice", choices=tuple(float(x) for x in o.allocation)))
    return out


def _design(config: Config, stage: str, n: int, d: int) -> np.ndarray:
    if n == 0:
        return np.empty((0, d))
    rng = np.random.default_rng(np.random.SeedSequence([config.seed, _STAGE[stage]]))
    return qmc.LatinHypercube(d=d, rng=rng).random(n)


def sample_seed(config: Config, sample_id: int) -> int:
    return int(np.random.SeedSequence([config.seed, sample_id]).generate_state(1)[0])


def samples(config: Config, plant_fmu: PathArg) -> list[Sample]:
    """Every sample of the campaign, by id: the main stage, the curve, the disturbance curve."""
    ax = axes(config, plant_fmu)
    out: list[Sample] = []

    def add(stage: str, size: float, u: np.ndarray, scale: float | None = None) -> None:
        sid = len(out)
        values = {a.name: a.value(float(x), size) for a, x in zip(ax, u)}
        if scale is not None:
            values["disturbance_scale"] = scale
        out.append(Sample(id=sid, stage=stage, size=size, seed=sample_seed(config, sid), values=values))

    for u in _design(config, "main", config.samples, len(ax)):
        add("main", config.perturbation.size, u)
    curve = _design(config, "curve", config.curve.samples, len(ax))
    for size in config.curve.sizes:
        for u in curve:
            add("curve", size, u)
    disturbance = _design(config, "disturbance", config.disturbance_curve.samples, len(ax))
    for scale in config.disturbance_curve.scales:
        for u in disturbance:
            add("disturbance", config.perturbation.size, u, scale)
    return out


def plant_seed(sample_seed: int) -> int:
    """The plant's Integer `seed` of a sample: its seed's 32 bits as a signed integer."""
    return sample_seed - (1 << 32) if sample_seed >= 1 << 31 else sample_seed


def request(config: Config, s: Sample, controller: str, plant_fmu: PathArg,
            controller_fmu: PathArg, thrusters_fmu: PathArg | None = None) -> dict[str, Any]:
    """The run of sample `s` under `controller` as the campaign worker takes it
    (uuv_master::campaign::RunRequest): the paper scenario's values, the sample's, the fixed
    ones, by FMI 2.0 name. With the thruster FMU in the loop the request has `thrusters`
    (its parameters; `thrusters_fmu` names them, the worker side adds the FMU's path) and, with
    `optional.tau_applied`, `tau_applied` (the worker wires the thrusters' tau_alloc into the
    controller's `tau_applied` input); with measurement noise `measured`; without them it has
    none of these keys."""
    v = dict(s.values)
    h = v.pop("h", config.h)
    factor = v.pop("saturation", None)
    delay = v.pop("delay", 0.0)
    speed, heading = v.pop("current_speed", None), v.pop("current_heading", None)
    down, gm = v.pop("current_down", None), v.pop("current_gm_std", None)
    noise = v.pop("noise_scale", None)
    failed = v.pop("thruster_failed", None)
    failure_time, allocation = v.pop("failure_time", None), v.pop("allocation", None)
    plant = {**sc.expand(plant_fmu, sc.PAPER["plant"]), **v}
    ctrl = {**sc.expand(controller_fmu, {**sc.PAPER["controller"], "mode": CONTROLLERS[controller]})}
    if factor is not None:
        ctrl["saturation_enabled"] = True
        for i, b in enumerate(config.optional.tau_max_base):
            ctrl[names.element_name("tau_max", i + 1)] = factor * b
    o = config.optional
    random: sc.Params = {}
    if speed is not None and heading is not None:
        random["current"] = [speed * math.cos(heading), speed * math.sin(heading)]
    if down is not None:
        random["current[3]"] = down
    if gm is not None:
        random["current_gm_std"] = [gm, gm]
        random["current_gm_time_constant"] = o.current.gm_time_constant
    if noise is not None:
        for ch in NOISE_CHANNELS:
            random[f"{ch}_noise_std"] = [noise * x for x in getattr(o.noise, f"{ch}_std")]
            random[f"{ch}_bias"] = [noise * x for x in getattr(o.noise, f"{ch}_bias")]
    if gm is not None or noise is not None:
        random["seed"] = plant_seed(s.seed)
    try:
        plant.update(sc.expand(plant_fmu, random))
    except KeyError as e:
        raise ConfigError(f"optional: the plant FMU has no parameter for an axis of this campaign: "
                          f"{e.args[0]}") from None
    plant.update(sc.expand(plant_fmu, config.fixed["plant"]))
    ctrl.update(sc.expand(controller_fmu, config.fixed["controller"]))
    req: dict[str, Any] = {
        "run": run_id(s.id, controller),
        "t_end": config.t_end,
        "h": h,
        "coupling": "jacobi" if delay else "gauss-seidel",
        "plant": plant,
        "controller": ctrl,
    }
    if o.uses_thrusters:
        if thrusters_fmu is None:
            raise ValueError("a campaign with the thruster FMU needs thrusters_fmu")
        thr: dict[str, Any] = {} if failed is None else {"thruster_failed": int(failed)}
        sampled: sc.Params = {}
        if failure_time is not None:
            sampled["failure_time"] = failure_time
        if allocation is not None:
            sampled["allocation"] = int(allocation)
        try:
            thr.update(sc.expand(thrusters_fmu, sampled))
        except KeyError as e:
            raise ConfigError(f"optional: the thruster FMU has no parameter for an axis of this campaign: "
                              f"{e.args[0]}") from None
        thr.update(sc.expand(thrusters_fmu, config.fixed.get("thrusters", {})))
        req["thrusters"] = thr
        if o.tau_applied:
            req["tau_applied"] = True
    if noise is not None:
        req["measured"] = True
    return req


def run_id(sample_id: int, controller: str) -> str:
    return f"{sample_id}/{controller}"
