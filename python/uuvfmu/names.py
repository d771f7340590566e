"""Resolve variable names and value references from a modelDescription.xml.

Every name the Python side uses is looked up here, by the one naming rule of the FMUs'
variable tables (docs/VARIABLES.md): a name that is not in the model description
is an error naming it, never a guess at another spelling.

FMI 2.0 and FMI 3.0: in the FMI 2.0 FMUs a 5-vector is five scalar variables `x[1]`..`x[5]`
(`vector_names`, `vector_vrs`); in the FMI 3.0 FMUs it is one array variable `x` with
`<Dimension start="5"/>` and one value reference (`array_variable`). `group_vrs` gives, for
either version, the value references and the value count of one get/set call over several
vectors.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from collections.abc import Sequence

from fmpy import read_model_description
from fmpy.model_description import ModelDescription, ModelVariable

from . import N_AXES, PathArg

# A parameter or start value as the hosts pass it.
Scalar = float | int | bool | str


@lru_cache(maxsize=None)
def _md(fmu_path: str) -> ModelDescription:
    return read_model_description(fmu_path, validate=False)


def model_description(fmu_path: PathArg) -> ModelDescription:
    return _md(str(Path(fmu_path).resolve()))


def variables(fmu_path: PathArg) -> dict[str, ModelVariable]:
    return {v.name: v for v in model_description(fmu_path).modelVariables}


def element_name(base: str, i: int) -> str:
    """FMI 2.0: the name of element i (1-based) of the vector `base`, e.g. eta[1]."""
    return f"{base}[{i}]"


def vector_names(fmu_path: PathArg, base: str, n: int = N_AXES) -> list[str]:
    """FMI 2.0: the names of the n scalar elements of a vector variable, eta -> eta[1]..eta[5]."""
    vs = variables(fmu_path)
    names = [element_name(base, i + 1) for i in range(n)]
    missing = [nm for nm in names if nm not in vs]
    if missing:
        candidates = sorted(nm for nm in vs if nm.startswith(base))
        raise KeyError(f"{Path(fmu_path).name}: no vector '{base}' with {n} elements "
                       f"(missing {missing}); names starting with '{base}': {candidates[:12]}")
    return names


def vector_vrs(fmu_path: PathArg, base: str, n: int = N_AXES) -> list[int]:
    vs = variables(fmu_path)
    return [vs[nm].valueReference for nm in vector_names(fmu_path, base, n)]


def fmi_version(fmu_path: PathArg) -> str:
    """The model description's fmiVersion: "2.0" or "3.0"."""
    return model_description(fmu_path).fmiVersion


def is_fmi3(fmu_path: PathArg) -> bool:
    return fmi_version(fmu_path).startswith("3.")


def array_variable(fmu_path: PathArg, base: str, n: int = N_AXES) -> ModelVariable:
    """The FMI 3.0 array variable `base` of n elements (one value reference for all of them)."""
    vs = variables(fmu_path)
    v = vs.get(base)
    if v is None:
        candidates = sorted(nm for nm in vs if nm.startswith(base))
        raise KeyError(f"{Path(fmu_path).name}: no array variable '{base}'; "
                       f"names starting with '{base}': {candidates[:12]}")
    shape = tuple(v.shape or ())
    if shape != (n,):
        raise KeyError(f"{Path(fmu_path).name}: '{base}' has shape {shape}, expected ({n},)")
    return v


def group_vrs(fmu_path: PathArg, bases: Sequence[str], n: int = N_AXES) -> tuple[list[int], int]:
    """Value references of the vectors `bases` (in that order) for ONE get/set call, and how
    many values that call moves: FMI 2.0 n scalar references per vector (count = their number),
    FMI 3.0 one array reference per vector (count = n per array: nValues counts elements)."""
    if is_fmi3(fmu_path):
        vrs = [array_variable(fmu_path, b, n).valueReference for b in bases]
        return vrs, n * len(vrs)
    vrs = sum((vector_vrs(fmu_path, b, n) for b in bases), [])
    return vrs, len(vrs)


def scalar_name(fmu_path: PathArg, name: str) -> str:
    """`name`, checked: a variable of the FMU."""
    if name not in variables(fmu_path):
        raise KeyError(f"{Path(fmu_path).name}: no variable '{name}'")
    return name


def variable(fmu_path: PathArg, name: str) -> ModelVariable:
    return variables(fmu_path)[scalar_name(fmu_path, name)]


def causality_names(fmu_path: PathArg, causality: str) -> list[str]:
    return [v.name for v in model_description(fmu_path).modelVariables if v.causality == causality]


FLOAT_TYPES = ("Real", "Float64", "Float32")
INTEGER_TYPES = ("Integer", "Enumeration", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32",
                 "Int64", "UInt64")


def coerce(var: ModelVariable, value: Scalar) -> Scalar:
    """Python value of the FMI type of `var` (Real/Float64 -> float, Integer/Int32/Enumeration
    -> int, Boolean -> bool)."""
    if var.type in FLOAT_TYPES:
        return float(value)
    if var.type in INTEGER_TYPES:
        return int(value)
    if var.type == "Boolean":
        if isinstance(value, str):
            return value.strip().lower() in ("1", "true")
        return bool(value)
    return str(value)

