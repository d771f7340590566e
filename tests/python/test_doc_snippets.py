"""Every code block of README.md and docs/*.md that is meant to run, run as printed.

A fenced block is classified by its language tag and by the line just before its opening fence:

- ```python, ```sh and ```bash blocks run, unless that line is `<!-- not run: <reason> -->`
  (long campaigns, cluster set-up, the full build and test: the reason says why);
- every other block names what it is (```text, ```toml, ...) and is not run;
- a block without a language tag is an error, so that a new block is classified explicitly.

Each runnable block runs as printed in a fresh process, with a timeout, in a temporary folder
laid out as the repository root for the blocks: `target/fmu` holds the built FMUs (links to
the repository's target/fmu, the FMI 3.0 ones under fmi3/; $UUV_FMU_DIR names it, since the
folder is no checkout), `closed_loop.ssp` is what scripts/build_ssp.py writes there, and `.venv`
links to the repository's venv. So a block that writes (results/...) writes into that folder,
and its TMPDIR is another temporary folder. Python blocks run in the interpreter
that runs the tests (the venv's), shell blocks in `bash -e`. The campaign's worker is the one
the campaign tests use ($UUV_CAMPAIGN_WORKER, checked by the `campaign_worker` fixture).
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from conftest import REPO, timed
from uuvfmu import fmus
from uuvfmu.ssp import build_ssp

DOCS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
RUN = {"python": [sys.executable], "sh": ["bash", "-e"], "bash": ["bash", "-e"]}
NOT_RUN = re.compile(r"<!-- not run: (?P<why>\S.*?) -->")
FENCE = re.compile(r"^```(?P<lang>\S*)\s*$")
TIMEOUT = 600


@dataclass(frozen=True)
class Block:
    path: Path
    line: int           # of the opening fence, 1-based
    lang: str
    code: str
    not_run: str | None   # the reason, when marked not run

    @property
    def id(self) -> str:
        return f"{self.path.relative_to(REPO)}:{self.line}"


def blocks(path: Path) -> list[Block]:
    """The fenced blocks of a Markdown file (fences at the start of a line)."""
    lines = path.read_text().splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and lines[j] != "```":
            j += 1
        assert j < len(lines), f"{path}:{i + 1}: the block is never closed"
        before = NOT_RUN.fullmatch(lines[i - 1].strip()) if i > 0 else None
        out.append(Block(path, i + 1, m["lang"], "\n".join(lines[i + 1:j]) + "\n",
                         before["why"] if before else None))
        i = j + 1
    return out


ALL = [b for p in DOCS for b in blocks(p)]
RUNNABLE = [b for b in ALL if b.lang in RUN and b.not_run is None]


def test_every_block_is_classified():
    assert ALL and RUNNABLE
    untagged = [b.id for b in ALL if not b.lang]
    assert not untagged, f"blocks without a language tag (```text for a listing): {untagged}"
    marked_elsewhere = [b.id for b in ALL if b.not_run is not None and b.lang not in RUN]
    assert not marked_elsewhere, f"a not-run mark on a block that would not run anyway: {marked_elsewhere}"
    for p in DOCS:
        marks = len(NOT_RUN.findall(p.read_text()))
        assert marks == sum(b.not_run is not None for b in ALL if b.path == p), \
            f"{p}: a `<!-- not run: ... -->` mark that is not the line just before a block"
    for b in ALL:
        print(f"{b.id:28} {b.lang or '-':8} {'not run: ' + b.not_run if b.not_run else ('runs' if b in RUNNABLE else 'not code to run')}")


def test_the_host_examples_are_among_the_runnable_blocks():
    """The README's fmpy loop and docs/HOSTS.md's FMI 3.0, libcosim and fmpy.ssp examples run."""
    expected = {REPO / "README.md": ("FMU2Slave(",),
                REPO / "docs" / "HOSTS.md": ("FMU3Slave(", "setInt32(", "time_series_real_samples(",
                                             "simulate_ssp(")}
    for path, needles in expected.items():
        code = [b.code for b in RUNNABLE if b.path == path]
        for needle in needles:
            assert any(needle in c for c in code), f"{path.relative_to(REPO)}: {needle}"


@pytest.fixture(scope="module")
def fmu_tree(tmp_path_factory, plant_fmu, controller_fmu, thrusters_fmu, plant3_fmu, controller3_fmu,
             thrusters3_fmu) -> Path:
    """target/fmu as the blocks expect it after scripts/build-fmus."""
    d = tmp_path_factory.mktemp("docs-target") / "fmu"
    (d / "fmi3").mkdir(parents=True)
    for f in (plant_fmu, controller_fmu, thrusters_fmu):
        (d / f.name).symlink_to(f)
    for f in (plant3_fmu, controller3_fmu, thrusters3_fmu):
        (d / "fmi3" / f.name).symlink_to(f)
    return d


@pytest.mark.parametrize("block", RUNNABLE, ids=[b.id for b in RUNNABLE])
def test_the_block_runs_as_printed(block: Block, fmu_tree: Path, campaign_worker: Path, tmp_path: Path):
    root = tmp_path / "root"
    (root / "target").mkdir(parents=True)
    (root / "target" / "fmu").symlink_to(fmu_tree)
    (root / ".venv").symlink_to(REPO / ".venv")
    build_ssp(fmu_tree / fmus.PLANT, fmu_tree / fmus.CONTROLLER, root / fmus.SSP)
    (tmp_path / "tmp").mkdir()
    script = tmp_path / ("snippet.py" if block.lang == "python" else "snippet.sh")
    script.write_text(block.code)
    env = dict(os.environ, TMPDIR=str(tmp_path / "tmp"), UUV_FMU_DIR=str(fmu_tree),
               UUV_CAMPAIGN_WORKER=str(campaign_worker), MPLBACKEND="Agg")
    with timed(f"doc block {block.id}"):
        p = subprocess.run([*RUN[block.lang], str(script)], cwd=root, env=env, capture_output=True,
                           text=True, timeout=TIMEOUT)
    print(p.stdout[-3000:])
    assert p.returncode == 0, f"{block.id} ({block.lang}) exited {p.returncode}:\n{block.code}\n" \
                              f"{p.stdout[-2000:]}{p.stderr[-3000:]}"
