"""The paper scenario (docs/MODEL.md, "The paper scenario") as explicit parameter values.

Values are applied by name; a name the FMU does not have is an error naming it. The vehicle
constants are not listed: they stay at the FMUs' own defaults, which are the scenario's.
"""
from __future__ import annotations

from collections.abc import Mapping

from . import PathArg, names

# A parameter value: a scalar, or a vector (one value per element).
Value = names.Scalar | list[names.Scalar]
# {parameter name: value} of one FMU.
Params = dict[str, Value]

T_END = 100.0
H = 1e-3

# component -> {parameter: value}; vectors are expanded by `expand`.
PAPER: dict[str, Params] = {
    "plant": {
        "disturbance_enabled": True,
        "disturbance_scale": 1.0,
        "eta_0": [0.0] * 5,
        "nu_0": [0.0] * 5,
    },
    "controller": {
        "mode": 1,          # 1 = FTDSMC, 2 = PD
        "reference": 1,     # 1 = paper trajectory
        "w": 0.01,          # reference frequency [rad/s]
    },
}

# The measurement noise of the demo's and the campaign's noisy runs (docs/MODEL.md,
# "Measurement noise"): per-sample standard deviations of the plant's eta_meas, eta_dot_meas and
# eta_ddot_meas, of the order of a DVL-aided inertial navigation system with a pressure depth
# sensor (our choice, not a sensor's data sheet). eta: x, y 2 cm, depth 2 mm, pitch 0.002 rad,
# yaw 0.005 rad; eta_dot: 1 cm/s, 5 mm/s in depth, 0.002 rad/s; eta_ddot (used by the FTDSMC only
# with rho2_source = 2): 0.05 m/s2, 0.01 rad/s2.
NAVIGATION_NOISE: Params = {
    "eta_noise_std": [0.02, 0.02, 0.002, 0.002, 0.005],
    "eta_dot_noise_std": [0.01, 0.01, 0.005, 0.002, 0.002],
    "eta_ddot_noise_std": [0.05, 0.05, 0.05, 0.01, 0.01],
}


def expand(fmu_path: PathArg, params: Mapping[str, Value]) -> Params:
    """{'eta_0': [..5..], 'w': .01} -> {'eta_0[1]': 0.0, ..., 'w': 0.01}, typed by the FMU.

    FMI 3.0 FMUs keep a vector whole: {'eta_0': [0.0, ..., 0.0]} (one array variable).
    KeyError, naming the variable, for a name the FMU does not have."""
    vs = names.variables(fmu_path)
    fmi3 = names.is_fmi3(fmu_path)
    out: Params = {}
    for key, value in params.items():
        if isinstance(value, (list, tuple)):
            if fmi3:
                var = names.array_variable(fmu_path, key, len(value))
                out[key] = [names.coerce(var, v) for v in value]
            else:
                for nm, v in zip(names.vector_names(fmu_path, key, len(value)), value):
                    out[nm] = names.coerce(vs[nm], v)
        else:
            out[key] = names.coerce(vs[names.scalar_name(fmu_path, key)], value)
    return out


def scenario_params(plant_fmu: PathArg, controller_fmu: PathArg, mode: int = 1,
                    extra: Mapping[str, Mapping[str, Value]] | None = None) -> dict[str, Params]:
    """{'plant': {name: value}, 'controller': {name: value}} for the paper scenario with `mode`."""
    p = {"plant": dict(PAPER["plant"]), "controller": {**PAPER["controller"], "mode": mode}}
    for comp, values in (extra or {}).items():
        p.setdefault(comp, {}).update(values)
    return {
        "plant": expand(plant_fmu, p["plant"]),
        "controller": expand(controller_fmu, p["controller"]),
    }
