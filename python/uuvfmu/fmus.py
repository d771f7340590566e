"""Where the packaged FMUs (produced by scripts/build-fmus: FMI 2.0 in <dir>/*.fmu, FMI 3.0 in
<dir>/fmi3/*.fmu, same names, same shared library inside) and the campaign's worker program
are found.

One lookup rule, used by every command, script and function of the package; the first step
that gives a folder (or program) decides, and a file missing there is an error (never a
silent fallback to a later step):

1. an explicit path: `--fmu-dir DIR` on the commands and scripts (`set_fmu_dir`, or the
   `explicit` argument of the functions here); explicit file arguments, where a function
   takes them, bypass the lookup altogether;
2. the environment: `UUV_FMU_DIR` (the folder of the FMI 2.0 .fmu files, with fmi3/ inside)
   and `UUV_CAMPAIGN_WORKER` (the worker program itself);
3. the checkout that contains the current working directory (the nearest folder at or above
   it with a Cargo.toml declaring [workspace] and a python/uuvfmu/ folder): its target/fmu,
   and its target/release/uuv-campaign-worker, else target/debug/uuv-campaign-worker;
4. what the installed package carries (a wheel of scripts/dist): the FMUs in
   uuvfmu/_bundled/fmu/ (`packaged_fmu_dir`) and the worker in uuvfmu/_bundled/bin/
   (`packaged_worker`); a development install carries none.

Never the checkout this package happens to be installed from: a user working in another
checkout (or folder) gets that checkout's FMUs, or an error saying what was tried.
"""
from __future__ import annotations

import os
import platform
import sys
import zipfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

from . import PathArg

PLANT = "uuv_plant.fmu"
CONTROLLER = "uuv_controller.fmu"
THRUSTERS = "uuv_thrusters.fmu"
SSP = "closed_loop.ssp"
CONTAINER = "closed_loop_container.fmu"
FMI3_SUBDIR = "fmi3"

FMU_DIR_ENV = "UUV_FMU_DIR"
WORKER_ENV = "UUV_CAMPAIGN_WORKER"
WORKER_PROGRAM = "uuv-campaign-worker"
# A checkout's FMU folder and worker programs, relative to its root (the worker: first found wins).
CHECKOUT_FMU_DIR = Path("target") / "fmu"
CHECKOUT_WORKERS = (Path("target") / "release" / WORKER_PROGRAM, Path("target") / "debug" / WORKER_PROGRAM)
BUILD_FMUS = "scripts/build-fmus"
# What a wheel of scripts/dist carries, inside the installed package.
BUNDLED = Path(__file__).parent / "_bundled"
# The FMU ids, each in FMI 2.0 (<dir>/<id>.fmu) and FMI 3.0 (<dir>/fmi3/<id>.fmu).
FMU_IDS = ("uuv_plant", "uuv_controller", "uuv_thrusters")
BUILD_WORKER = f"cargo build --release -p uuv-master --bin {WORKER_PROGRAM}"

# The folder given with --fmu-dir (set_fmu_dir), for the functions called without `explicit`.
_explicit_dir: Path | None = None


class NotFoundError(FileNotFoundError):
    """An FMU, FMU folder or worker program the lookup rule did not find; the message names
    the paths tried and how to build what is missing."""


@dataclass(frozen=True)
class Found:
    """Where the lookup rule led.

    Attributes
    ----------
    path : Path
        The absolute folder (FMUs) or file (worker).
    source : str
        Which step of the rule chose it, e.g. "--fmu-dir", "$UUV_FMU_DIR", "checkout /x".
    checkout : Path or None
        The checkout of step 3, None for the other steps.
    """
    path: Path
    source: str
    checkout: Path | None = None


def set_fmu_dir(path: PathArg | None) -> None:
    """Sets (or, with None, clears) the explicit FMU folder of step 1, as `--fmu-dir` does.

    Parameters
    ----------
    path : str or os.PathLike or None
        The folder of the FMI 2.0 .fmu files (FMI 3.0 in its fmi3/), relative to the current
        directory or absolute; None returns to the environment and the checkout.
    """
    global _explicit_dir
    _explicit_dir = None if path is None else Path(path).absolute()


def is_checkout(folder: PathArg) -> bool:
    """Whether `folder` is the root of a checkout of this project.

    Parameters
    ----------
    folder : str or os.PathLike
        The folder to test.

    Returns
    -------
    bool
        True when it holds a Cargo.toml declaring [workspace] and a python/uuvfmu/ folder.
    """
    root = Path(folder)
    cargo = root / "Cargo.toml"
    if not (cargo.is_file() and (root / "python" / "uuvfmu").is_dir()):
        return False
    try:
        return any(line.strip() == "[workspace]" for line in cargo.read_text().splitlines())
    except (OSError, UnicodeDecodeError):
        return False


def find_checkout(start: PathArg | None = None) -> Path | None:
    """The checkout containing `start`: the nearest folder at or above it that `is_checkout`.

    Parameters
    ----------
    start : str or os.PathLike or None
        Where to start; None is the current working directory.

    Returns
    -------
    Path or None
        The checkout's root (absolute), or None when no folder up to the root qualifies.
    """
    here = Path(start if start is not None else Path.cwd()).absolute()
    for folder in (here, *here.parents):
        if is_checkout(folder):
            return folder
    return None


def packaged_fmu_dir() -> Path | None:
    """Step 4 of the rule: the FMUs shipped inside the installed package (a wheel).

    Returns
    -------
    Path or None
        uuvfmu/_bundled/fmu of the installed package, or None when it carries no FMUs (a
        development install).
    """
    d = BUNDLED / "fmu"
    return d if d.is_dir() else None


def _program_name() -> str:
    return WORKER_PROGRAM + (".exe" if sys.platform == "win32" else "")


def packaged_worker() -> Path | None:
    """Step 4 of the rule for the worker: the program shipped inside the installed package.

    Returns
    -------
    Path or None
        uuvfmu/_bundled/bin/uuv-campaign-worker of the installed package, or None when it
        carries none.
    """
    p = BUNDLED / "bin" / _program_name()
    return p if p.is_file() else None


def host_platform() -> str:
    """This machine's platform as the worker programs are named by: "<os>-<arch>".

    Returns
    -------
    str
        e.g. "linux-x86_64", "linux-aarch64", "windows-x86_64", "darwin-aarch64".
    """
    system = {"win32": "windows"}.get(sys.platform, sys.platform)
    machine = platform.machine().lower()
    machine = {"amd64": "x86_64", "arm64": "aarch64"}.get(machine, machine)
    return f"{system}-{machine}"


# ELF e_machine and PE Machine values of the architectures the worker is built for.
_ELF_MACHINES = {62: "x86_64", 183: "aarch64"}
_PE_MACHINES = {0x8664: "x86_64", 0xAA64: "aarch64"}


def program_platform(program: PathArg) -> str | None:
    """The platform an executable is built for, from its header ("<os>-<arch>").

    Parameters
    ----------
    program : str or os.PathLike
        The file.

    Returns
    -------
    str or None
        "linux-<arch>" for an ELF file, "windows-<arch>" for a PE file, None when the header
        is neither or names another architecture.
    """
    with open(program, "rb") as f:
        head = f.read(4096)
    if head[:4] == b"\x7fELF" and len(head) >= 20:
        arch = _ELF_MACHINES.get(int.from_bytes(head[18:20], "little"))
        return f"linux-{arch}" if arch else None
    if head[:2] == b"MZ" and len(head) >= 0x40:
        pe = int.from_bytes(head[0x3C:0x40], "little")
        if head[pe:pe + 4] == b"PE\0\0":
            arch = _PE_MACHINES.get(int.from_bytes(head[pe + 4:pe + 6], "little"))
            return f"windows-{arch}" if arch else None
    return None


def check_runs_here(program: PathArg, source: str) -> None:
    """Refuses a worker program built for another platform than this machine's.

    Parameters
    ----------
    program : str or os.PathLike
        The worker program.
    source : str
        Where it came from (for the message), e.g. "$UUV_CAMPAIGN_WORKER".

    Raises
    ------
    NotFoundError
        When its header names another platform (or none this package knows), naming both. A
        script (a file starting with "#!") runs wherever its interpreter does: accepted.
    """
    with open(program, "rb") as f:
        if f.read(2) == b"#!":
            return
    built, here = program_platform(program), host_platform()
    if built != here:
        raise NotFoundError(
            f"{program} (from {source}) is a program for {built or 'an unknown platform'}, and "
            f"this machine is {here}: install the uuvfmu wheel built for {here}, or build the "
            f"worker here with `{BUILD_WORKER}`")


def _no_checkout(cwd: Path) -> str:
    return (f"{cwd} is not inside a checkout of this project (no folder from it up to / has a "
            f"Cargo.toml with [workspace] and python/uuvfmu/)")


def locate_fmu_dir(explicit: PathArg | None = None) -> Found:
    """The FMU folder by the lookup rule (module docstring), without checking its files.

    Parameters
    ----------
    explicit : str or os.PathLike or None
        Step 1; None uses the folder of `set_fmu_dir`, if any.

    Returns
    -------
    Found
        The folder and the step that chose it.

    Raises
    ------
    NotFoundError
        When no step gives a folder (outside any checkout, no environment variable).
    """
    if explicit is not None:
        return Found(Path(explicit).absolute(), "--fmu-dir")
    if _explicit_dir is not None:
        return Found(_explicit_dir, "--fmu-dir")
    env = os.environ.get(FMU_DIR_ENV)
    if env:
        return Found(Path(env).absolute(), f"${FMU_DIR_ENV}")
    cwd = Path.cwd()
    root = find_checkout(cwd)
    if root is not None:
        return Found(root / CHECKOUT_FMU_DIR, f"checkout {root}", root)
    packaged = packaged_fmu_dir()
    if packaged is not None:
        return Found(packaged, "the installed package")
    raise NotFoundError(
        f"no FMUs: --fmu-dir not given, ${FMU_DIR_ENV} not set, and {_no_checkout(cwd)}. Run from a "
        f"checkout where {BUILD_FMUS} has built them (they go to its target/fmu/), or pass "
        f"--fmu-dir DIR, or set {FMU_DIR_ENV}=DIR (DIR: the FMI 2.0 .fmu files, FMI 3.0 in DIR/fmi3/)")


def fmu_dir(explicit: PathArg | None = None) -> Path:
    """The FMU folder by the lookup rule (see `locate_fmu_dir`).

    Parameters
    ----------
    explicit : str or os.PathLike or None
        Step 1; None uses the folder of `set_fmu_dir`, if any.

    Returns
    -------
    Path
        The absolute folder (not checked to exist).

    Raises
    ------
    NotFoundError
        When no step of the rule gives a folder.
    """
    return locate_fmu_dir(explicit).path


def _how_to_build(found: Found) -> str:
    if found.checkout is not None:
        return f"run {BUILD_FMUS} in {found.checkout}"
    return (f"point {found.source} at a folder that holds it ({BUILD_FMUS} writes them to a "
            f"checkout's target/fmu/)")


def require(name: str, explicit: PathArg | None = None) -> Path:
    """The FMU `name` (e.g. "uuv_plant.fmu", "fmi3/uuv_plant.fmu") in the rule's folder.

    Parameters
    ----------
    name : str
        The file, relative to the FMU folder.
    explicit : str or os.PathLike or None
        Step 1; None uses the folder of `set_fmu_dir`, if any.

    Returns
    -------
    Path
        The absolute path of the existing file.

    Raises
    ------
    NotFoundError
        When no step gives a folder, or the file is not in the folder chosen.
    """
    found = locate_fmu_dir(explicit)
    p = found.path / name
    if not p.is_file():
        raise NotFoundError(f"{p} does not exist (FMU folder from {found.source}; tried {p}): "
                            f"{_how_to_build(found)}")
    return p


def plant(explicit: PathArg | None = None) -> Path:
    """The FMI 2.0 plant, <FMU folder>/uuv_plant.fmu (see `require`)."""
    return require(PLANT, explicit)


def controller(explicit: PathArg | None = None) -> Path:
    """The FMI 2.0 controller, <FMU folder>/uuv_controller.fmu (see `require`)."""
    return require(CONTROLLER, explicit)


def thrusters(explicit: PathArg | None = None) -> Path:
    """The FMI 2.0 thruster FMU, <FMU folder>/uuv_thrusters.fmu (see `require`)."""
    return require(THRUSTERS, explicit)


def plant3(explicit: PathArg | None = None) -> Path:
    """The FMI 3.0 plant, <FMU folder>/fmi3/uuv_plant.fmu (see `require`)."""
    return require(f"{FMI3_SUBDIR}/{PLANT}", explicit)


def controller3(explicit: PathArg | None = None) -> Path:
    """The FMI 3.0 controller, <FMU folder>/fmi3/uuv_controller.fmu (see `require`)."""
    return require(f"{FMI3_SUBDIR}/{CONTROLLER}", explicit)


def locate_worker() -> Found:
    """The campaign's worker program by the lookup rule: $UUV_CAMPAIGN_WORKER, else the
    checkout of the current directory's target/release/, else its target/debug/ build, else
    the program the installed package carries; refused when built for another platform.

    Returns
    -------
    Found
        The existing program and the step that chose it.

    Raises
    ------
    NotFoundError
        When the step that applies gives no existing program, or one for another platform.
    """
    found = _locate_worker()
    check_runs_here(found.path, found.source)
    return found


def _locate_worker() -> Found:
    env = os.environ.get(WORKER_ENV)
    if env:
        p = Path(env).absolute()
        if not p.is_file():
            raise NotFoundError(f"{p} does not exist (from ${WORKER_ENV}; tried {p}): point "
                                f"{WORKER_ENV} at a built {WORKER_PROGRAM}, or build one with `{BUILD_WORKER}`")
        return Found(p, f"${WORKER_ENV}")
    cwd = Path.cwd()
    root = find_checkout(cwd)
    if root is None:
        packaged = packaged_worker()
        if packaged is not None:
            return Found(packaged, "the installed package")
        raise NotFoundError(f"no {WORKER_PROGRAM}: ${WORKER_ENV} not set, {_no_checkout(cwd)}, and "
                            f"the installed uuvfmu carries none (a development install; the wheels "
                            f"of scripts/dist do, for {host_platform()} among others). Run from a "
                            f"checkout where `{BUILD_WORKER}` has built it, or set {WORKER_ENV}")
    tried = [root / w for w in CHECKOUT_WORKERS]
    for p in tried:
        if p.is_file():
            return Found(p, f"checkout {root}", root)
    raise NotFoundError(f"no {WORKER_PROGRAM} in checkout {root} (tried {', '.join(map(str, tried))}): "
                        f"run scripts/campaign, or `{BUILD_WORKER}` in {root}")


def path(fmu: str, fmi: int = 2, explicit: PathArg | None = None) -> Path:
    """An FMU by id and FMI version, by the lookup rule.

    Parameters
    ----------
    fmu : str
        "uuv_plant", "uuv_controller" or "uuv_thrusters" (a ".fmu" suffix is accepted).
    fmi : int
        2 (FMI 2.0, <folder>/<id>.fmu) or 3 (FMI 3.0, <folder>/fmi3/<id>.fmu).
    explicit : str or os.PathLike or None
        Step 1; None uses the folder of `set_fmu_dir`, if any.

    Returns
    -------
    Path
        The absolute path of the existing file.

    Raises
    ------
    ValueError
        For an unknown id or version.
    NotFoundError
        When no step gives a folder, or the file is not in the folder chosen.
    """
    name = fmu.removesuffix(".fmu")
    if name not in FMU_IDS:
        raise ValueError(f"unknown FMU {fmu!r}: one of {', '.join(FMU_IDS)}")
    if fmi not in (2, 3):
        raise ValueError(f"fmi = {fmi!r}: 2 (FMI 2.0) or 3 (FMI 3.0)")
    return require(f"{name}.fmu" if fmi == 2 else f"{FMI3_SUBDIR}/{name}.fmu", explicit)


def listing(explicit: PathArg | None = None) -> str:
    """What `uuvfmu fmus --list` prints: the FMU folder and the step that chose it, each FMU of
    both versions (path and GUID, or "missing"), and the worker program (or why there is none).

    Parameters
    ----------
    explicit : str or os.PathLike or None
        Step 1; None uses the folder of `set_fmu_dir`, if any.

    Returns
    -------
    str
        Lines ending in a line break.

    Raises
    ------
    NotFoundError
        When no step of the rule gives an FMU folder.
    """
    found = locate_fmu_dir(explicit)
    lines = [f"FMU folder: {found.path} (from {found.source})"]
    for fmi in (2, 3):
        for fmu_id in FMU_IDS:
            p = found.path / (f"{fmu_id}.fmu" if fmi == 2 else f"{FMI3_SUBDIR}/{fmu_id}.fmu")
            what = f"{p} (guid {guid(p)})" if p.is_file() else f"{p}: missing"
            lines.append(f"  FMI {fmi}.0 {fmu_id}: {what}")
    try:
        w = locate_worker()
        lines.append(f"worker: {w.path} (from {w.source}, {host_platform()})")
    except NotFoundError as e:
        lines.append(f"worker: none ({e})")
    return "".join(line + "\n" for line in lines)


def guid(fmu: PathArg) -> str:
    """The token naming an FMU: the FMI 2.0 guid, or the FMI 3.0 instantiationToken.

    Parameters
    ----------
    fmu : str or os.PathLike
        The .fmu file.

    Returns
    -------
    str
        The attribute of its modelDescription.xml, or "?" when it has none.
    """
    with zipfile.ZipFile(fmu) as z:
        root = ElementTree.fromstring(z.read("modelDescription.xml"))
    return root.get("guid") or root.get("instantiationToken") or "?"


def describe(fmus: Iterable[PathArg], worker: PathArg | None = None) -> str:
    """The one line that says which FMUs (and worker) a command uses: each path and GUID.

    Parameters
    ----------
    fmus : iterable of str or os.PathLike
        The FMU files.
    worker : str or os.PathLike or None
        The worker program, when the command uses one.

    Returns
    -------
    str
        "FMUs: <path> (guid <g>), ...[; worker: <path>]", without a line break.
    """
    parts = ", ".join(f"{Path(f)} (guid {guid(f)})" for f in fmus)
    return f"FMUs: {parts}" + (f"; worker: {Path(worker)}" if worker is not None else "")


def loop(explicit: PathArg | None = None, with_thrusters: bool = False) -> tuple[Path, Path, Path | None]:
    """The FMI 2.0 FMUs of a closed loop by the lookup rule: plant, controller and, with
    `with_thrusters`, the thrusters.

    Parameters
    ----------
    explicit : str or os.PathLike or None
        Step 1 of the rule (`--fmu-dir`).
    with_thrusters : bool
        Also the thruster FMU.

    Returns
    -------
    tuple of Path
        (plant, controller, thrusters or None).

    Raises
    ------
    NotFoundError
        When one of them is missing, naming where it was looked for.
    """
    return (plant(explicit), controller(explicit), thrusters(explicit) if with_thrusters else None)
