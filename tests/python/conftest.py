"""Shared fixtures for the Python host tests.

The FMUs come from scripts/build-fmus (target/fmu/*.fmu, FMI 3.0 in target/fmu/fmi3/*.fmu;
$UUV_FMU_DIR overrides the folder). Nothing is skipped when they are missing: the fixtures fail
with "run scripts/build-fmus". The full 100 s fmpy runs (FTDSMC and PD, through the FMI 2.0 and
the FMI 3.0 FMUs) are session-scoped, so each runs once per session; their wall times are
printed in the terminal summary.
"""
from __future__ import annotations

import time
from pathlib import Path

import pytest

from uuvfmu import fmus

REPO = Path(__file__).resolve().parents[2]

T_END = 100.0
H = 1e-3
TIMINGS: dict[str, float] = {}


@pytest.fixture(scope="session")
def campaign_worker() -> Path:
    """The campaign's worker program (`uuvfmu.campaign.execute.worker_program`:
    $UUV_CAMPAIGN_WORKER, which scripts/test points at the dev build, else the release build);
    fails when it is older than its sources."""
    from uuvfmu.campaign.execute import worker_program

    p = worker_program()
    sources = [REPO / "master" / "Cargo.toml",
               *(f for d in ("master/src", "fmu-host/src", "uuv/src") for f in (REPO / d).rglob("*")
                 if f.is_file())]
    if p.stat().st_mtime < max(f.stat().st_mtime for f in sources):
        pytest.fail(f"{p} is older than its sources: cargo build -p uuv-master --bin uuv-campaign-worker "
                    f"(or set UUV_CAMPAIGN_WORKER)", pytrace=False)
    return p


def _require(name: str) -> Path:
    p = fmus.fmu_dir() / name
    if not p.is_file():
        pytest.fail(f"{p} is missing: run scripts/build-fmus", pytrace=False)
    return p


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    return _require(fmus.PLANT)


@pytest.fixture(scope="session")
def controller_fmu() -> Path:
    return _require(fmus.CONTROLLER)


@pytest.fixture(scope="session")
def thrusters_fmu() -> Path:
    return _require(fmus.THRUSTERS)


@pytest.fixture(scope="session")
def thrusters3_fmu() -> Path:
    return _require(f"{fmus.FMI3_SUBDIR}/{fmus.THRUSTERS}")


@pytest.fixture(scope="session")
def plant3_fmu() -> Path:
    return _require(f"{fmus.FMI3_SUBDIR}/{fmus.PLANT}")


@pytest.fixture(scope="session")
def controller3_fmu() -> Path:
    return _require(f"{fmus.FMI3_SUBDIR}/{fmus.CONTROLLER}")


def _run(plant_fmu, controller_fmu, mode, label):
    from uuvfmu.master import run_closed_loop
    w0 = time.perf_counter()
    r = run_closed_loop(plant_fmu, controller_fmu, mode, t_end=T_END, h=H)
    TIMINGS[f"fmpy master, {label}, {T_END:g} s at {H:g} s"] = time.perf_counter() - w0
    return r


@pytest.fixture(scope="session")
def ftdsmc_run(plant_fmu, controller_fmu):
    return _run(plant_fmu, controller_fmu, 1, "FTDSMC")


@pytest.fixture(scope="session")
def pd_run(plant_fmu, controller_fmu):
    return _run(plant_fmu, controller_fmu, 2, "PD")


@pytest.fixture(scope="session")
def ftdsmc3_run(plant3_fmu, controller3_fmu):
    return _run(plant3_fmu, controller3_fmu, 1, "FTDSMC, FMI 3.0 (FMU3Slave)")


@pytest.fixture(scope="session")
def pd3_run(plant3_fmu, controller3_fmu):
    return _run(plant3_fmu, controller3_fmu, 2, "PD, FMI 3.0 (FMU3Slave)")


@pytest.fixture(scope="session")
def ssp_path(plant_fmu, controller_fmu, tmp_path_factory) -> Path:
    from uuvfmu.ssp import build_ssp
    return build_ssp(plant_fmu, controller_fmu, tmp_path_factory.mktemp("ssp") / fmus.SSP, mode=1,
                     t_end=T_END, h=H)


@pytest.fixture(scope="session")
def container_path(plant_fmu, controller_fmu, tmp_path_factory) -> Path:
    from uuvfmu.container import build_container
    return build_container(plant_fmu, controller_fmu,
                           tmp_path_factory.mktemp("container") / fmus.CONTAINER, mode=1, t_end=T_END, h=H)


def timed(label: str):
    """Context manager recording a wall time for the terminal summary."""
    class _T:
        def __enter__(self):
            self.w0 = time.perf_counter()
            return self

        def __exit__(self, *exc):
            TIMINGS[label] = time.perf_counter() - self.w0
            return False
    return _T()


_REPORTED: set[str] = set()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Hand the wall times measured so far to the test's report: with pytest-xdist
    (scripts/test runs `-n auto`) they are measured in the workers, and the reports are what
    reaches the controller that prints the summary."""
    outcome = yield
    report = outcome.get_result()
    if report.when == "teardown":
        new = {k: v for k, v in TIMINGS.items() if k not in _REPORTED}
        report.user_properties.extend(("wall time", kv) for kv in new.items())
        _REPORTED.update(new)


def pytest_runtest_logreport(report):
    for name, value in report.user_properties:
        if name == "wall time":
            label, seconds = value
            TIMINGS[label] = seconds


def pytest_terminal_summary(terminalreporter):
    if TIMINGS:
        terminalreporter.section("wall times")
        for k, v in TIMINGS.items():
            terminalreporter.write_line(f"{v:8.2f} s  {k}")
