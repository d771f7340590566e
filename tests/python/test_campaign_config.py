"""A campaign's configuration is checked whole before anything is written (docs/CAMPAIGN.md, "The
configuration file"); the report says what its drivers are when the main stage is too small for
the first-order indices; its worst cases keep the reason of a run's message.

Each configuration mistake runs `uuvfmu campaign --config F --out D`: exit status 2, a message
naming the file and the key, nothing written to D; then the corrected file runs into the same D
without --resume. The worker program is the one `worker_program()` finds ($UUV_CAMPAIGN_WORKER).
"""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from uuvfmu.campaign import Config, ConfigError, config as cfg, run_campaign
from uuvfmu.campaign import analysis
from uuvfmu.campaign.execute import read_records
from uuvfmu.campaign.samples import samples as make_samples

# A campaign of 2 vehicles of 10 steps, no curve: fast enough to run once per mistake.
TINY = """\
samples = 2
t_end = 0.01
chunk = 4
[curve]
samples = 0
[disturbance_curve]
samples = 0
"""

# (the mistake, what the message must say after "<file>: ", the corrected file's addition)
MISTAKES = {
    "unknown key": ("[perturbation]\nsise = 0.2\n",
                    ["perturbation.sise: unknown key", "did you mean `size`?"],
                    "[perturbation]\nsize = 0.2\n"),
    "unknown variable": ("[fixed.plant]\nmass = 16.2\n",
                         ["fixed.plant.mass: uuv_plant.fmu has no variable `mass`", "did you mean `m`"],
                         "[fixed.plant]\nm = 16.2\n"),
    "wrong type": ("[fixed.controller]\nsaturation_enabled = 1\n",
                   ["fixed.controller.saturation_enabled: uuv_controller.fmu's `saturation_enabled` is a "
                    "Boolean: must be true or false, got 1"],
                   "[fixed.controller]\nsaturation_enabled = false\n"),
    "out of range": ("[fixed.plant]\nIy = -0.5\n",
                     ["fixed.plant.Iy: uuv_plant.fmu's `Iy` must be > 0", "got -0.5"],
                     "[fixed.plant]\nIy = 0.5\n"),
}


@pytest.fixture(scope="module", autouse=True)
def fresh_worker(campaign_worker: Path) -> Path:
    """The corrected campaigns run the worker: check it once, first."""
    return campaign_worker


def _command(config: Path, out: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "uuvfmu.cli", "campaign", "--config", str(config),
                           "--out", str(out), "--workers", "1", "--no-progress"],
                          capture_output=True, text=True)


@pytest.mark.parametrize("mistake", list(MISTAKES))
def test_a_configuration_mistake_writes_nothing_and_the_corrected_file_runs(mistake: str, tmp_path: Path) -> None:
    bad, says, good = MISTAKES[mistake]
    f, out = tmp_path / "my.toml", tmp_path / "out"
    f.write_text(TINY + bad)
    r = _command(f, out)
    assert r.returncode == 2, r.stderr
    # the file and the key first, then what is wrong
    assert f"uuvfmu campaign: {f}: {says[0]}" in r.stderr, r.stderr
    assert all(text in r.stderr for text in says[1:]), r.stderr
    assert not out.exists()
    # an existing, empty --out stays empty
    out.mkdir()
    assert _command(f, out).returncode == 2 and not any(out.iterdir())
    # corrected: it runs into the same folder, without --resume
    f.write_text(TINY + good)
    r = _command(f, out)
    assert r.returncode == 0, r.stderr
    assert (out / "report.md").is_file() and cfg.load(out / "config.toml") == cfg.load(f)


def test_a_folder_whose_campaign_never_started_takes_a_new_configuration(tmp_path: Path) -> None:
    # config.toml alone (no fmus.json, no runs.jsonl): no run was started, nothing is lost
    out = tmp_path / "out"
    out.mkdir()
    cfg.write(Config(samples=5), out / "config.toml")
    good = Config(samples=1, t_end=0.01, controllers=("ftdsmc",), curve=cfg.Curve(samples=0),
                  disturbance_curve=cfg.DisturbanceCurve(samples=0))
    s = run_campaign(good, out, workers=1, progress=False)
    assert s.complete and s.runs == 1 and cfg.load(out / "config.toml") == good
    # once started, it is a campaign: another configuration is refused without --resume
    with pytest.raises(ConfigError, match="already holds a campaign"):
        run_campaign(good.with_(samples=2), out, workers=1, progress=False)


def test_the_python_api_checks_the_fixed_values_before_writing(tmp_path: Path) -> None:
    bad = Config(samples=1, t_end=0.01, curve=cfg.Curve(samples=0), disturbance_curve=cfg.DisturbanceCurve(samples=0),
                 fixed={"plant": {"zb ": 0.01}, "controller": {}, "thrusters": {}})
    with pytest.raises(ConfigError, match=r"^fixed\.plant\.zb : uuv_plant\.fmu has no variable `zb `; "
                                          r"did you mean `zb`"):
        run_campaign(bad, tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()


def test_the_drivers_say_when_there_are_too_few_samples_for_the_indices(tmp_path: Path, plant_fmu: Path,
                                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    config = Config(samples=6, t_end=0.5, controllers=("ftdsmc",), curve=cfg.Curve(samples=0),
                    disturbance_curve=cfg.DisturbanceCurve(samples=0))
    s = run_campaign(config, tmp_path / "c", workers=1, progress=False)
    assert s.complete
    report = (tmp_path / "c" / "report.md").read_text()
    line = next(x for x in report.splitlines() if x.startswith("- FTDSMC: "))
    assert "S1 =" not in line and "nan" not in report.lower()
    assert ("no first-order indices: 6 main-stage runs, fewer than the 40 the first-order Sobol indices need "
            "(20 bins of at least 2): ranked by the Spearman rank correlation instead") in line
    # ranked by |rho|, largest first
    rhos = [abs(float(x.split("rho ")[1].split(",")[0].split(" ")[0])) for x in line.split("`")[2::2]]
    assert len(rhos) == 5 and rhos == sorted(rhos, reverse=True)
    # drivers.csv: no index, an empty cell
    rows = (tmp_path / "c" / "drivers.csv").read_text().splitlines()[1:]
    assert rows and all(r.split(",")[3] == "" for r in rows)
    # the figure: rank correlations, and the reason in it
    plt = analysis._plt()
    figs: list = []
    monkeypatch.setattr(plt, "close", figs.append)
    samples = make_samples(config, plant_fmu)
    table = analysis.rows(config, samples, read_records(tmp_path / "c" / "runs.jsonl"))
    analysis.fig_drivers(tmp_path / "d.png", config, table, analysis.parameter_names(samples))
    (ax,) = figs[0].axes
    assert ax.get_xlabel() == "Spearman rank correlation with log10(worst-axis late RMS)"
    note = " ".join(t.get_text() for t in ax.texts).replace("\n", " ")
    assert "fewer than the 40 the first-order Sobol indices need" in note
    assert len(ax.patches) > 0


def test_the_drivers_rank_by_the_index_from_40_samples() -> None:
    rng = np.random.default_rng(3)

    def table(n: int) -> list[dict]:
        a, b = rng.random(n), rng.random(n)
        y = 10.0 ** (-3 + np.cos(6 * a) + 0.01 * b)   # a drives it, not monotonically
        return [{"controller": "ftdsmc", "stage": "main", "outcome": "ok", "worst_late_rms": y[i],
                 "a": a[i], "b": b[i]} for i in range(n)]

    d = analysis.drivers(table(40), ["a", "b"], "ftdsmc")
    assert [x.name for x in d] == ["a", "b"] and d[0].sobol > 0.8 and math.isfinite(d[1].sobol)
    few = analysis.drivers(table(39), ["a", "b"], "ftdsmc")
    assert all(math.isnan(x.sobol) for x in few) and abs(few[0].spearman) >= abs(few[1].spearman)
    assert analysis.drivers_caveat(40) == "" and "fewer than the 40" in analysis.drivers_caveat(39)


# The plant's discard as the campaign worker reports it.
DISCARD = ("plant fmi2DoStep at t = 0.608: fmi2Discard: fmi2DoStep: step from t = 0.608 by h = 0.001 discarded: "
           "step from t = 0.608 s: pitch theta = 1.5730849639312356 rad is outside |theta| <= 1.5707953267948966 "
           "(acos 1e-6, next to the +-pi/2 singularity of J(eta), eq. 1)")


def test_the_worst_cases_message_keeps_the_reason() -> None:
    short = analysis.short_message(DISCARD)
    assert short == ("plant fmi2DoStep at t = 0.608: fmi2Discard: pitch theta = 1.5730849639312356 rad is outside "
                     "|theta| <= 1.5707953267948966 (acos 1e-6, next to the +-pi/2 singularity of J(eta), eq. 1)")
    # a message of another shape, too long: its middle elided, its end (the reason) kept
    other = "controller fmi2SetReal(eta) failed: " + "x" * 300 + " because `eta[4]` is outside its range"
    s = analysis.short_message(other)
    assert len(s) <= 200 and s.startswith("controller fmi2SetReal") and s.endswith("is outside its range")
    assert " ... " in s
    assert analysis.short_message("ok") == "ok"


def test_the_report_shows_the_reason_of_a_discard_in_its_table() -> None:
    config = Config(samples=1, controllers=("ftdsmc",), curve=cfg.Curve(samples=0),
                    disturbance_curve=cfg.DisturbanceCurve(samples=0))
    row = {"sample_id": 0, "stage": "main", "size": 0.3, "controller": "ftdsmc", "outcome": "discarded",
           "message": DISCARD, "worst_late_rms": math.nan, "success": False, "m": 1.0}
    md = analysis.report(config, [row], ["m"], [], {})
    line = next(x for x in md.splitlines() if x.startswith("| 0 | discarded |"))
    # the table's pipes escaped: the message is one cell, the pitch limit in it
    assert line.endswith(r"rad is outside \|theta\| <= 1.5707953267948966 (acos 1e-6, next to the +-pi/2 "
                         r"singularity of J(eta), eq. 1) |")
    assert "by h = " not in line


def test_the_campaign_commands_help_says_what_they_do() -> None:
    for command, opening in (("campaign", "Run a robustness campaign"), ("rerun", "Rerun one sample")):
        r = subprocess.run([sys.executable, "-m", "uuvfmu.cli", command, "--help"], capture_output=True,
                           text=True, check=True)
        description = r.stdout.split("\n\n")[1]
        assert description.startswith(opening), r.stdout
        assert "command-line side" not in r.stdout
