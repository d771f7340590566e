"""The README's fmpy snippet (section "A closed loop in fmpy"), run as printed; and the table of
docs/DEMO.md that the demo's CSV makes.

The snippet is taken from README.md (the first ```python block under the fmpy heading), run in
a fresh interpreter from the repository root with the FMU paths pointed at the fixtures' files,
and its printed tracking error e(100 s) is compared with the error recomputed from the plant's
eta at t = 100 s (the last sample of the fmpy master's run, uuvfmu.master) and the paper's
reference (docs/MODEL.md, "Reference"). A snippet that read `e` before giving the controller
the plant outputs of t = 100 s would print eta(99.999 s) - eta_d(100 s) and fail here.
It also checks that the snippet leaves no temporary directory behind.
"""
import ast
import math
import os
import subprocess
import sys

import numpy as np

from conftest import REPO, T_END, timed

README = REPO / "README.md"
DEMO = REPO / "docs" / "DEMO.md"
HEADING = "## A closed loop in fmpy"
PRINTED = "tracking error e(100 s):"
PATHS = {"plant": '"target/fmu/uuv_plant.fmu"', "controller": '"target/fmu/uuv_controller.fmu"'}


def readme_snippet() -> str:
    text = README.read_text()
    assert text.count(HEADING) == 1, f"README.md: no single {HEADING!r} heading"
    section = text.split(HEADING, 1)[1].split("\n## ", 1)[0].split("\n### ", 1)[0]
    assert "```python\n" in section, f"README.md: no ```python block under {HEADING!r}"
    return section.split("```python\n", 1)[1].split("\n```", 1)[0] + "\n"


def eta_d(t: float, w: float = 0.01) -> np.ndarray:
    """The paper's reference trajectory (eq. 29), docs/MODEL.md "Reference"."""
    s, c = math.sin(w * t), math.cos(w * t)
    return np.array([s, math.cos(2 * w * t), 2 * s + c, -0.2 * c + 0.1 * s, 0.2 * c - 0.2 * s])


def test_snippet_is_found():
    code = readme_snippet()
    for quoted in PATHS.values():
        assert quoted in code, quoted
    assert PRINTED in code
    compile(code, "README.md snippet", "exec")


def test_snippet_prints_the_error_at_100_s(plant_fmu, controller_fmu, ftdsmc_run, tmp_path):
    code = readme_snippet()
    code = code.replace(PATHS["plant"], repr(str(plant_fmu)))
    code = code.replace(PATHS["controller"], repr(str(controller_fmu)))
    tmp = tmp_path / "tmp"           # the snippet's temporary directories go here
    tmp.mkdir()
    env = dict(os.environ, TMPDIR=str(tmp))
    with timed("README fmpy snippet, 100 s at 1 ms"):
        p = subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env,
                           capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith(PRINTED)]
    assert len(lines) == 1, p.stdout
    printed = np.array(ast.literal_eval(lines[0][len(PRINTED):].strip()), dtype=float)
    assert printed.shape == (5,)

    r = ftdsmc_run
    assert r.t[-1] == T_END
    expected = r.eta[-1] - eta_d(T_END)
    print("README snippet e(100 s):", printed.tolist(), "recomputed:", expected.tolist())
    assert np.all(np.abs(printed - expected) <= 1e-12), printed - expected
    # the error of the stale inputs (plant eta of t = 99.999 s) is distinguishable from it
    stale = r.eta[-2] - eta_d(T_END)
    assert np.max(np.abs(stale - expected)) > 1e-7

    assert list(tmp.iterdir()) == [], f"left behind: {list(tmp.iterdir())}"


def test_thrusters_metrics_table_is_the_committed_csv():
    """docs/DEMO.md's table of the runs with thrusters, a current and noise is
    docs/figures/thrusters_metrics.csv (the demo's file) formatted, not typed by hand."""
    from uuvfmu import results

    text = DEMO.read_text()
    begin, end = "<!-- BEGIN thrusters metrics -->\n", "<!-- END thrusters metrics -->"
    assert text.count(begin) == 1 and text.count(end) == 1
    table = text.split(begin, 1)[1].split(end, 1)[0]
    assert table == results.thruster_metrics_markdown(REPO / "docs/figures/thrusters_metrics.csv")
