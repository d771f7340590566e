"""Where the commands and scripts find the FMUs and the campaign's worker program
(uuvfmu.fmus, docs/HOSTS.md, "Where the FMUs are found"), with two checkouts side by side: this
one and a second one made in tmp_path (the checkout markers and a target/fmu holding copies of this
checkout's FMUs, its plant given a GUID of its own so that the two builds can be told apart;
nothing is built there).

The rule: an explicit --fmu-dir, else $UUV_FMU_DIR ($UUV_CAMPAIGN_WORKER for the worker), else
the target/ of the checkout containing the current directory; outside any checkout, with no
environment, a clear error naming what was tried, never a traceback. Outputs go under the
current directory (or --out), never into another checkout.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import pytest

from uuvfmu import fmus
from uuvfmu.campaign.execute import worker_program

REPO = Path(__file__).resolve().parents[2]
BUILD_SSP = REPO / "scripts" / "build_ssp.py"
BUILD_CONTAINER = REPO / "scripts" / "build_container.py"
OTHER_GUID = "{00000000-0000-5000-8000-000000000002}"
ENV_VARS = (fmus.FMU_DIR_ENV, fmus.WORKER_ENV)


def _copy_with_guid(src: Path, dst: Path, new_guid: str) -> None:
    """A copy of the FMU `src` whose modelDescription.xml carries `new_guid`."""
    old = fmus.guid(src)
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = data.replace(old.encode(), new_guid.encode())
            zout.writestr(item, data)


def _make_checkout(root: Path) -> Path:
    """A second checkout at `root`: Cargo.toml with [workspace], python/uuvfmu/, target/fmu."""
    (root / "python" / "uuvfmu").mkdir(parents=True)
    (root / "Cargo.toml").write_text('[workspace]\nmembers = []\n')
    fmu = root / "target" / "fmu"
    (fmu / fmus.FMI3_SUBDIR).mkdir(parents=True)
    src = REPO / "target" / "fmu"
    for name in (fmus.CONTROLLER, fmus.THRUSTERS, *(f"{fmus.FMI3_SUBDIR}/{n}" for n in (fmus.PLANT, fmus.CONTROLLER))):
        shutil.copyfile(src / name, fmu / name)
    _copy_with_guid(src / fmus.PLANT, fmu / fmus.PLANT, OTHER_GUID)
    return root


@pytest.fixture(scope="module")
def other(tmp_path_factory) -> Path:
    """The second checkout (module-scoped: its copies are made once)."""
    for name in (fmus.PLANT, fmus.CONTROLLER, fmus.THRUSTERS):
        assert (REPO / "target" / "fmu" / name).is_file(), "run scripts/build-fmus"
    return _make_checkout(tmp_path_factory.mktemp("second") / "clone")


@pytest.fixture
def clean_env(monkeypatch):
    """No $UUV_FMU_DIR, no $UUV_CAMPAIGN_WORKER, no --fmu-dir left set."""
    for v in ENV_VARS:
        monkeypatch.delenv(v, raising=False)
    fmus.set_fmu_dir(None)
    yield monkeypatch
    fmus.set_fmu_dir(None)


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ENV_VARS}
    env.update(extra)
    return env


def _files(folder: Path) -> dict[Path, int]:
    """Every file under `folder` with its modification time (ns)."""
    return {p: p.stat().st_mtime_ns for p in folder.rglob("*") if p.is_file()}


def _run(cmd: list[str], cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


# ----------------------------------------------------------------------------- the lookup function

def test_each_checkout_finds_its_own_fmus_from_any_folder_inside(other, clean_env, tmp_path):
    clean_env.chdir(REPO / "python" / "uuvfmu")
    assert fmus.plant() == REPO / "target" / "fmu" / fmus.PLANT
    assert fmus.find_checkout() == REPO
    sub = other / "docs" / "deep"
    sub.mkdir(parents=True, exist_ok=True)
    clean_env.chdir(sub)
    assert fmus.find_checkout() == other
    assert fmus.plant() == other / "target" / "fmu" / fmus.PLANT
    assert fmus.plant3() == other / "target" / "fmu" / fmus.FMI3_SUBDIR / fmus.PLANT
    assert fmus.guid(fmus.plant()) == OTHER_GUID
    assert fmus.locate_fmu_dir().source == f"checkout {other}"


def test_the_environment_wins_over_the_checkout_and_an_explicit_path_over_both(other, clean_env):
    clean_env.chdir(other)
    clean_env.setenv(fmus.FMU_DIR_ENV, str(REPO / "target" / "fmu"))
    assert fmus.plant() == REPO / "target" / "fmu" / fmus.PLANT
    assert fmus.plant(other / "target" / "fmu") == other / "target" / "fmu" / fmus.PLANT
    fmus.set_fmu_dir(other / "target" / "fmu")
    assert fmus.plant() == other / "target" / "fmu" / fmus.PLANT
    assert fmus.locate_fmu_dir().source == "--fmu-dir"


def test_a_file_missing_where_the_rule_points_is_an_error_not_a_fallback(other, clean_env, tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    clean_env.chdir(other)
    clean_env.setenv(fmus.FMU_DIR_ENV, str(empty))
    with pytest.raises(fmus.NotFoundError, match=rf"{empty / fmus.PLANT}.*\$UUV_FMU_DIR"):
        fmus.plant()


def test_outside_any_checkout_without_the_environment_the_error_says_what_was_tried(clean_env, tmp_path):
    clean_env.chdir(tmp_path)
    with pytest.raises(fmus.NotFoundError) as e:
        fmus.plant()
    msg = str(e.value)
    assert str(tmp_path) in msg and "not inside a checkout" in msg
    assert fmus.BUILD_FMUS in msg and "--fmu-dir" in msg and fmus.FMU_DIR_ENV in msg
    with pytest.raises(fmus.NotFoundError, match=fmus.WORKER_ENV):
        worker_program()


def test_the_worker_comes_from_the_environment_else_the_checkouts_release_else_debug(other, clean_env, tmp_path):
    clean_env.chdir(other)
    with pytest.raises(fmus.NotFoundError, match="target/release.*target/debug.*cargo build"):
        worker_program()
    debug = other / "target" / "debug" / fmus.WORKER_PROGRAM
    release = other / "target" / "release" / fmus.WORKER_PROGRAM
    for p in (debug, release):
        p.parent.mkdir(parents=True, exist_ok=True)
    try:
        _program_here(debug)
        assert worker_program() == debug
        _program_here(release)
        assert worker_program() == release
        elsewhere = tmp_path / fmus.WORKER_PROGRAM
        _program_here(elsewhere)
        clean_env.setenv(fmus.WORKER_ENV, str(elsewhere))
        assert worker_program() == elsewhere
        clean_env.setenv(fmus.WORKER_ENV, str(tmp_path / "missing"))
        with pytest.raises(fmus.NotFoundError, match=rf"{tmp_path / 'missing'}.*\$UUV_CAMPAIGN_WORKER"):
            worker_program()
    finally:
        shutil.rmtree(other / "target" / "debug")
        shutil.rmtree(other / "target" / "release")


def _program_here(p: Path) -> None:
    """A file with the header of a program for this machine (the first bytes of the running
    Python's executable): what the lookup checks before it hands a worker out."""
    p.write_bytes(Path(sys.executable).resolve().read_bytes()[:4096])


def _program_for(p: Path, arch: str) -> None:
    """An ELF header for `arch` ("x86_64" or "aarch64")."""
    head = bytearray(Path(sys.executable).resolve().read_bytes()[:64])
    head[18:20] = {"x86_64": 62, "aarch64": 183}[arch].to_bytes(2, "little")
    p.write_bytes(bytes(head))


def test_a_worker_for_another_platform_is_refused_by_name(clean_env, tmp_path):
    clean_env.chdir(tmp_path)
    other_arch = "aarch64" if fmus.host_platform() == "linux-x86_64" else "x86_64"
    foreign = tmp_path / fmus.WORKER_PROGRAM
    _program_for(foreign, other_arch)
    clean_env.setenv(fmus.WORKER_ENV, str(foreign))
    with pytest.raises(fmus.NotFoundError) as e:
        worker_program()
    msg = str(e.value)
    assert f"a program for linux-{other_arch}" in msg and f"this machine is {fmus.host_platform()}" in msg
    (tmp_path / "data").write_bytes(bytes(range(256)))
    clean_env.setenv(fmus.WORKER_ENV, str(tmp_path / "data"))
    with pytest.raises(fmus.NotFoundError, match="a program for an unknown platform"):
        worker_program()
    # a script runs wherever its interpreter does (the campaign tests wrap the worker in one)
    script = tmp_path / "wrapper"
    script.write_text("#!/bin/sh\nexec true\n")
    clean_env.setenv(fmus.WORKER_ENV, str(script))
    assert worker_program() == script


def _bundle(folder: Path) -> Path:
    """A copy of what a wheel carries (uuvfmu/_bundled/) made from this checkout's build."""
    b = folder / "_bundled"
    (b / "fmu" / fmus.FMI3_SUBDIR).mkdir(parents=True)
    (b / "bin").mkdir()
    for fmu_id in fmus.FMU_IDS:
        shutil.copy(REPO / "target" / "fmu" / f"{fmu_id}.fmu", b / "fmu")
        shutil.copy(REPO / "target" / "fmu" / fmus.FMI3_SUBDIR / f"{fmu_id}.fmu", b / "fmu" / fmus.FMI3_SUBDIR)
    _program_here(b / "bin" / fmus.WORKER_PROGRAM)
    return b


def test_what_the_package_carries_is_the_last_step(other, clean_env, tmp_path):
    bundled = _bundle(tmp_path / "pkg")
    clean_env.setattr(fmus, "BUNDLED", bundled)
    outside = tmp_path / "outside"
    outside.mkdir()
    clean_env.chdir(outside)
    assert fmus.locate_fmu_dir().source == "the installed package"
    assert fmus.path("uuv_plant") == bundled / "fmu" / fmus.PLANT
    assert fmus.path("uuv_controller.fmu", fmi=3) == bundled / "fmu" / fmus.FMI3_SUBDIR / fmus.CONTROLLER
    assert worker_program() == bundled / "bin" / fmus.WORKER_PROGRAM
    listing = fmus.listing()
    assert f"FMU folder: {bundled / 'fmu'} (from the installed package)" in listing
    assert "missing" not in listing and "worker: " + str(bundled / "bin" / fmus.WORKER_PROGRAM) in listing
    with pytest.raises(ValueError, match="unknown FMU"):
        fmus.path("uuv_rudder")
    with pytest.raises(ValueError, match="fmi = 4"):
        fmus.path("uuv_plant", fmi=4)
    # a checkout, the environment and an explicit path all come before it
    clean_env.chdir(other)
    assert fmus.plant() == other / "target" / "fmu" / fmus.PLANT
    clean_env.chdir(outside)
    clean_env.setenv(fmus.FMU_DIR_ENV, str(other / "target" / "fmu"))
    assert fmus.plant() == other / "target" / "fmu" / fmus.PLANT
    assert fmus.plant(bundled / "fmu") == bundled / "fmu" / fmus.PLANT


def test_uuvfmu_fmus_lists_the_fmus_and_the_worker(other, tmp_path):
    r = _run([sys.executable, "-m", "uuvfmu.cli", "fmus", "--list"], cwd=other, env=_env())
    assert r.returncode == 0, r.stderr
    assert f"FMU folder: {other / 'target' / 'fmu'} (from checkout {other})" in r.stdout
    for fmu_id in fmus.FMU_IDS:
        assert f"FMI 2.0 {fmu_id}: {other / 'target' / 'fmu' / (fmu_id + '.fmu')} (guid " in r.stdout
        assert f"FMI 3.0 {fmu_id}: " in r.stdout
    assert "worker: none (no uuv-campaign-worker in checkout" in r.stdout


# ----------------------------------------------------------------------------- the scripts

def _first_line_names(out: str, folder: Path, names: list[str]) -> None:
    first = out.splitlines()[0]
    assert first.startswith("FMUs: "), out
    for n in names:
        f = folder / n
        assert f"{f} (guid {fmus.guid(f)})" in first, first


def test_build_ssp_in_each_checkout_uses_its_fmus_and_writes_only_there(other):
    repo_before = _files(REPO / "target" / "fmu")
    other_before = _files(other)
    # A folder of each checkout to work in (in this one under target/, which git ignores).
    for checkout, work in ((other, Path(tempfile.mkdtemp(dir=other))),
                           (REPO, Path(tempfile.mkdtemp(prefix="fmu-lookup-test-", dir=REPO / "target")))):
        try:
            p = _run([sys.executable, str(BUILD_SSP), "--t-end", "1"], work, _env())
            assert p.returncode == 0, p.stderr
            _first_line_names(p.stdout, checkout / "target" / "fmu", [fmus.PLANT, fmus.CONTROLLER])
            assert p.stdout.splitlines()[1] == str(work / fmus.SSP)
            assert [f.name for f in work.iterdir()] == [fmus.SSP]
            with zipfile.ZipFile(work / fmus.SSP) as z:
                plant_bytes = z.read(f"resources/{fmus.PLANT}")
            assert plant_bytes == (checkout / "target" / "fmu" / fmus.PLANT).read_bytes()
        finally:
            shutil.rmtree(work)
    # Nothing else written or touched in either checkout.
    assert _files(other) == other_before
    assert _files(REPO / "target" / "fmu") == repo_before


def test_build_container_with_an_explicit_fmu_dir_beats_the_environment_and_the_checkout(other, tmp_path):
    out = tmp_path / "c.fmu"
    p = _run([sys.executable, str(BUILD_CONTAINER), "--fmu-dir", str(other / "target" / "fmu"),
              "--out", str(out)], REPO, _env(**{fmus.FMU_DIR_ENV: str(REPO / "target" / "fmu")}))
    assert p.returncode == 0, p.stderr
    _first_line_names(p.stdout, other / "target" / "fmu", [fmus.PLANT, fmus.CONTROLLER])
    assert out.is_file()


def test_build_ssp_follows_the_environment_over_the_checkout(other, tmp_path):
    p = _run([sys.executable, str(BUILD_SSP), "--thrusters", "--out", str(tmp_path / "t.ssp")], other,
             _env(**{fmus.FMU_DIR_ENV: str(REPO / "target" / "fmu")}))
    assert p.returncode == 0, p.stderr
    _first_line_names(p.stdout, REPO / "target" / "fmu", [fmus.PLANT, fmus.CONTROLLER, fmus.THRUSTERS])


def test_the_scripts_outside_any_checkout_give_the_clear_error(tmp_path):
    for script in (BUILD_SSP, BUILD_CONTAINER):
        p = _run([sys.executable, str(script)], tmp_path, _env())
        assert p.returncode == 2, p.stdout + p.stderr
        assert "not inside a checkout" in p.stderr and fmus.BUILD_FMUS in p.stderr, p.stderr
        assert "Traceback" not in p.stderr
    assert list(tmp_path.iterdir()) == []


# ----------------------------------------------------------------------------- the uuvfmu command

CLI = [sys.executable, "-m", "uuvfmu.cli"]


def test_the_command_names_its_checkouts_fmus_on_its_first_line(other, tmp_path):
    # rerun of a campaign folder that does not exist: the FMU line, then the command's error.
    p = _run([*CLI, "rerun", str(tmp_path / "none"), "0"], other, _env())
    assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
    _first_line_names(p.stdout, other / "target" / "fmu", [fmus.PLANT, fmus.CONTROLLER])
    assert OTHER_GUID in p.stdout.splitlines()[0]
    p = _run([*CLI, "rerun", "--fmu-dir", str(REPO / "target" / "fmu"), str(tmp_path / "none"), "0"], other,
             _env(**{fmus.FMU_DIR_ENV: str(other / "target" / "fmu")}))
    _first_line_names(p.stdout, REPO / "target" / "fmu", [fmus.PLANT, fmus.CONTROLLER])


def test_the_campaign_names_the_worker_its_checkout_built(other, tmp_path):
    release = other / "target" / "release" / fmus.WORKER_PROGRAM
    release.parent.mkdir(parents=True)
    _program_here(release)
    try:
        # A configuration that is not TOML: the FMU line, then the command's own error.
        bad = tmp_path / "bad.toml"
        bad.write_text("[[[")
        p = _run([*CLI, "campaign", "--config", str(bad), "--out", str(tmp_path / "c")], other, _env())
        assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
        first = p.stdout.splitlines()[0]
        assert first.endswith(f"; worker: {release}"), first
        assert str(other / "target" / "fmu" / fmus.PLANT) in first
    finally:
        shutil.rmtree(release.parent)


def test_the_command_outside_any_checkout_gives_the_clear_error(tmp_path):
    for args in (["demo", "--out", str(tmp_path / "r")], ["campaign", "--out", str(tmp_path / "c")],
                 ["rerun", str(tmp_path / "c"), "0"]):
        p = _run([*CLI, *args], tmp_path, _env())
        assert p.returncode == 2, p.stdout + p.stderr
        assert p.stderr.startswith(f"uuvfmu {args[0]}: no FMUs:"), p.stderr
        assert "not inside a checkout" in p.stderr and fmus.BUILD_FMUS in p.stderr
        assert "Traceback" not in p.stderr
    assert list(tmp_path.iterdir()) == []


def test_print_config_prints_toml_only(tmp_path):
    p = _run([*CLI, "campaign", "--print-config"], tmp_path, _env())
    assert p.returncode == 0 and not p.stdout.startswith("FMUs:"), p.stdout
