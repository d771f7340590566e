"""Locate the packaged FMUs (target/fmu/*.fmu, produced by scripts/build-fmus)."""
from __future__ import annotations

import os
from pathlib import Path

from . import FMU_DIR

PLANT = "uuv_plant.fmu"
CONTROLLER = "uuv_controller.fmu"
SSP = "closed_loop.ssp"
CONTAINER = "closed_loop_container.fmu"


def fmu_dir() -> Path:
    """target/fmu, or $UUV_FMU_DIR when set (lets the hosts be tried against other builds)."""
    return Path(os.environ.get("UUV_FMU_DIR", FMU_DIR))


def require(name: str) -> Path:
    p = fmu_dir() / name
    if not p.is_file():
        raise FileNotFoundError(f"{p} does not exist: run scripts/build-fmus first")
    return p


def plant() -> Path:
    return require(PLANT)


def controller() -> Path:
    return require(CONTROLLER)
