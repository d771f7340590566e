"""`pip install` and go: the wheel of scripts/dist in a fresh virtual environment, on a
machine state without the Rust toolchain.

The environment holds only the wheel for this machine's platform and its dependencies (pinned to
requirements.txt's versions by a constraints file, fetched from the package index). Every
command runs from a folder outside any checkout, with cargo, rustc and zig hidden: PATH keeps
only the folders that hold none of them (asserted), and no UUV_* variable is set, so the
package can only use what the wheel carries. Checked: `uuvfmu fmus --list` names the wheel's
FMUs and worker; `uuvfmu demo` writes the committed metrics (docs/figures/metrics.csv) byte for
byte; `uuvfmu campaign` runs a 40-run campaign (LocalCluster); the same campaign on a real
cluster (`dask scheduler`, `dask worker` from that environment) with a worker killed by
SIGKILL as soon as the first run is recorded loses no run and gives the LocalCluster's tables
bit for bit.

scripts/test runs this module after scripts/dist (`pytest tests/wheel`): the wheels are taken
from $UUV_DIST_DIR, else the checkout's dist/.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from uuvfmu import fmus

REPO = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
TOOLCHAIN = ("cargo", "rustc", "zig")
PLATFORM_TAGS = {"linux-x86_64": "manylinux2014_x86_64", "linux-aarch64": "manylinux2014_aarch64"}


def _wheel() -> Path:
    dist = Path(os.environ.get("UUV_DIST_DIR", REPO / "dist"))
    tag = PLATFORM_TAGS[fmus.host_platform()]
    found = sorted(dist.glob(f"uuvfmu-*-py3-none-{tag}.whl"))
    assert len(found) == 1, f"one uuvfmu wheel for {tag} in {dist} (run scripts/dist): {found}"
    return found[0]


def _hidden_path(extra: Path) -> str:
    """PATH without any folder that holds cargo, rustc or zig, with `extra` first."""
    keep = [d for d in os.environ.get("PATH", "").split(os.pathsep)
            if d and not any((Path(d) / t).exists() for t in TOOLCHAIN)]
    path = os.pathsep.join([str(extra), *keep])
    for t in TOOLCHAIN:
        assert shutil.which(t, path=path) is None, f"{t} still on PATH"
    return path


@pytest.fixture(scope="module")
def env(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Path, dict[str, str], Path]]:
    """(the fresh environment's bin/, the environment variables, a working folder)."""
    root = tmp_path_factory.mktemp("wheel")
    venv = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    bindir = venv / "bin"
    environ = {k: v for k, v in os.environ.items() if not k.startswith("UUV_")}
    environ["PATH"] = _hidden_path(bindir)
    environ.pop("PYTHONPATH", None)
    environ.pop("VIRTUAL_ENV", None)
    subprocess.run([str(bindir / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                    "-c", str(REPO / "requirements.txt"), str(_wheel())], check=True, env=environ)
    work = root / "work"
    work.mkdir()
    assert fmus.find_checkout(work) is None
    yield bindir, environ, work


def _run(env: tuple[Path, dict[str, str], Path], *args: str, timeout: float = 900) -> str:
    bindir, environ, work = env
    r = subprocess.run([str(bindir / args[0]), *args[1:]], cwd=work, env=environ, text=True,
                       capture_output=True, timeout=timeout)
    assert r.returncode == 0, f"{' '.join(args)}: exit {r.returncode}\n{r.stdout}\n{r.stderr}"
    return r.stdout


def test_the_package_finds_what_the_wheel_carries(env):
    listing = _run(env, "uuvfmu", "fmus", "--list")
    print(listing)
    site = _run(env, "python", "-c", "import uuvfmu, pathlib; print(pathlib.Path(uuvfmu.__file__).parent)").strip()
    assert f"FMU folder: {site}/_bundled/fmu (from the installed package)" in listing
    assert "missing" not in listing
    assert f"worker: {site}/_bundled/bin/uuv-campaign-worker (from the installed package, " in listing
    p3 = _run(env, "python", "-c", "from uuvfmu import fmus; print(fmus.path('uuv_plant', fmi=3))").strip()
    assert p3 == f"{site}/_bundled/fmu/fmi3/uuv_plant.fmu"


def test_the_demo_from_the_wheel_writes_the_committed_metrics(env):
    out = env[2] / "demo"
    _run(env, "uuvfmu", "demo", "--out", str(out))
    assert (out / "metrics.csv").read_bytes() == (REPO / "docs" / "figures" / "metrics.csv").read_bytes()


def _same_tables(a: Path, b: Path) -> None:
    assert (a / "runs.csv").read_bytes() == (b / "runs.csv").read_bytes()
    ta, tb = pq.read_table(a / "runs.parquet"), pq.read_table(b / "runs.parquet")
    assert ta.schema == tb.schema and [repr(r) for r in ta.to_pylist()] == [repr(r) for r in tb.to_pylist()]


@pytest.fixture(scope="module")
def local_campaign(env) -> Path:
    out = env[2] / "local"
    text = _run(env, "uuvfmu", "campaign", "--config", str(HERE / "campaign-40.toml"), "--out", str(out),
                "--no-progress")
    print(text)
    assert "worker" in text.splitlines()[0] and "_bundled/bin/uuv-campaign-worker" in text.splitlines()[0]
    return out


def test_a_40_run_campaign_from_the_wheel(local_campaign):
    runs = (local_campaign / "runs.csv").read_text().splitlines()
    assert len(runs) == 1 + 40, f"{len(runs) - 1} runs"


def test_a_real_cluster_of_wheel_only_workers_loses_no_run_to_a_killed_worker(env, local_campaign):
    out = env[2] / "cluster"
    report = json.loads(_run(env, "python", str(HERE / "cluster_campaign.py"), str(HERE / "campaign-40.toml"),
                             str(out)).splitlines()[-1])
    print(report["stdout"], report["stderr"])
    assert report["status"] == 0, report["stderr"]
    assert report["killed"] and report["killed"][0] in report["before"]
    assert 0 < report["recorded_at_kill"] < 40, report["recorded_at_kill"]   # killed mid-run
    assert report["after"] != report["before"]            # the nanny started a new worker
    assert len(report["recorded"]) == len(set(report["recorded"])) == 40
    _same_tables(local_campaign, out / "campaign")
