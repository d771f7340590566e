"""Robustness campaigns on Dask (uuvfmu.campaign, docs/CAMPAIGN.md), end to end through the
packaged FMUs and the campaign worker (uuv-campaign-worker); the environment and thruster
axes: the ocean current (constant and Gauss-Markov), measurement noise, the thruster FMU and a
failed thruster.

The worker program is the one `worker_program()` finds ($UUV_CAMPAIGN_WORKER, which
scripts/test points at the build its `cargo test` made); it must be newer than its sources.
"""
from __future__ import annotations

import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from uuvfmu import AXES, names
from uuvfmu.campaign import Config, ConfigError, config as cfg, load_config, requests, rerun, run_campaign
from uuvfmu.campaign.execute import (PAYLOAD_KEEP, Payload, _materialize, payload_root, prune_payloads,
                                     read_records)
from uuvfmu.campaign.samples import axes as make_axes, plant_seed, sample_seed, samples as make_samples

REPO = Path(__file__).resolve().parents[2]

# The curves' CSV columns after their value's (size, disturbance_scale): P(success) with its
# interval, then the runs that reached t_end and the quantiles of their worst-axis late RMS.
CURVE_COLUMNS = "runs,successes,p_success,ci_low,ci_high,reached,q10,q25,q50,q75,q90"

# No disturbance curve: these tests' campaigns are of the other stages.
NO_DC = cfg.DisturbanceCurve(samples=0)
# 12 samples (6 main, 3 x 2 curve), 24 runs of 2 s
TINY = Config(samples=6, t_end=2.0, chunk=2, curve=cfg.Curve(sizes=(0.2, 0.6), samples=3), disturbance_curve=NO_DC)


@pytest.fixture(scope="session", autouse=True)
def fresh_worker(campaign_worker: Path) -> Path:
    """Every test here runs the worker: check it once, first."""
    return campaign_worker


def _campaign(out: Path, config: Config | None, **kw) -> tuple[object, Path]:
    s = run_campaign(config, out, progress=False, **kw)
    return s, out


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """TINY on one worker (chunks of 2 runs)."""
    s, out = _campaign(tmp_path_factory.mktemp("one") / "c", TINY, workers=1)
    assert s.complete and not s.interrupted and s.computed == s.runs == 24
    return out


def _same_tables(a: Path, b: Path) -> None:
    assert (a / "runs.csv").read_bytes() == (b / "runs.csv").read_bytes()
    ta, tb = pq.read_table(a / "runs.parquet"), pq.read_table(b / "runs.parquet")
    # repr: every float exactly, and a NaN (a run that did not end OK) equal to a NaN
    assert ta.schema == tb.schema and [repr(r) for r in ta.to_pylist()] == [repr(r) for r in tb.to_pylist()]


def test_a_tiny_campaign_end_to_end(reference, plant_fmu):
    out = reference
    for f in ("config.toml", "samples.csv", "runs.jsonl", "runs.parquet", "runs.csv", "robustness.csv",
              "worst_cases.csv", "ecdf.png", "drivers.png", "robustness.png", "report.md", "execution.json"):
        assert (out / f).is_file(), f
    t = pq.read_table(out / "runs.parquet").to_pylist()
    assert [(r["sample_id"], r["controller"]) for r in t] == [(i, c) for i in range(12) for c in ("ftdsmc", "pd")]
    assert {r["stage"] for r in t[:12]} == {"main"} and {r["size"] for r in t[12:]} == {0.2, 0.6}
    assert all(r["outcome"] == "ok" and r["steps"] == 2000 for r in t)
    for r in t:
        assert math.isfinite(r["worst_late_rms"]) and r["worst_late_rms"] == max(r[f"late_rms_{a}"] for a in AXES)
        assert r["success"] == all(r[f"late_rms_{a}"] < TINY.bound for a in AXES)
    # the samples are perturbed, each its own, and recorded with their seeds
    assert len({r["m"] for r in t[:12:2]}) == 6 and len({r["seed"] for r in t[::2]}) == 12
    nominal = float(names.variables(plant_fmu)["m"].start)   # the controller's model too: +-30 %
    assert all(abs(r["m"] / nominal - 1) <= 0.3 for r in t[:12])
    report = (out / "report.md").read_text()
    assert "| FTDSMC | 6 | 6 | 0 | 0 |" in report
    assert all(h in report for h in ("## Robustness curve", "## What drives the worst cases", "## Worst cases"))
    rob = (out / "robustness.csv").read_text().splitlines()
    assert rob[0] == f"controller,size,{CURVE_COLUMNS}" and len(rob) == 5
    # the figures' numbers next to them
    assert (out / "ecdf.csv").read_text().startswith("controller,worst_late_rms,fraction\n")
    assert (out / "drivers.csv").read_text().startswith("controller,rank,parameter,sobol,spearman\n")
    # no disturbance curve: its CSV is the header alone, no figure, and the report says so
    assert (out / "disturbance_curve.csv").read_text().splitlines() == [f"controller,disturbance_scale,{CURVE_COLUMNS}"]
    assert not (out / "disturbance_curve.png").exists()
    assert "Not run (`disturbance_curve.samples = 0`)." in report


def test_the_tables_do_not_depend_on_workers_or_chunks(reference, tmp_path):
    s, out = _campaign(tmp_path / "two", TINY.with_(chunk=5), workers=2)
    assert s.complete and s.workers == 2
    _same_tables(reference, out)


def test_resume_after_an_interruption_recomputes_nothing_finished(reference, tmp_path):
    out = tmp_path / "c"

    def stop(n: int) -> None:
        raise KeyboardInterrupt

    s1 = run_campaign(TINY, out, workers=1, progress=False, on_chunk=stop)
    assert s1.interrupted and not s1.complete and 0 < s1.recorded < s1.runs
    assert not (out / "runs.parquet").exists()
    before = (out / "runs.jsonl").read_text()
    with pytest.raises(ConfigError, match="--resume"):
        run_campaign(TINY, out, progress=False)
    # the same campaign, other FMUs (the test build: the same model description): refused
    other = Path(os.environ.get("UUV_FMU_TEST_DIR", REPO / "target" / "fmu-test")) / "uuv_plant.fmu"
    with pytest.raises(ConfigError, match="the plant FMU differs"):
        run_campaign(None, out, resume=True, progress=False, plant_fmu=other)
    s2 = run_campaign(None, out, resume=True, workers=1, progress=False)
    assert s2.complete and s2.computed == s2.runs - s1.recorded
    after = (out / "runs.jsonl").read_text()
    assert after.startswith(before) and len(after.splitlines()) == s2.runs
    _same_tables(reference, out)
    # resuming a finished campaign computes nothing
    assert run_campaign(None, out, resume=True, progress=False).computed == 0


HOLD = 3.0      # [s] the gated worker's wait before each run after its first


GATE = """#!{python}
# A campaign worker that answers its first request at once and every later one only after
# {hold} s, through the real worker: after its first run is recorded the campaign cannot finish
# for {hold} s per run left, and a held run still ends, so the cluster closes as usual.
import subprocess, sys, time
real = subprocess.Popen([{worker!r}, *sys.argv[1:]], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
first = True
for line in sys.stdin:
    if not first:
        time.sleep({hold})
    first = False
    real.stdin.write(line)
    real.stdin.flush()
    sys.stdout.write(real.stdout.readline())
    sys.stdout.flush()
real.stdin.close()
real.wait()
"""


def _gated_worker(real: Path, path: Path) -> Path:
    """A worker program (UUV_CAMPAIGN_WORKER) running `real`, holding every run after its
    first for HOLD seconds."""
    path.write_text(GATE.format(python=sys.executable, worker=str(real), hold=HOLD))
    path.chmod(0o755)
    return path


def test_ctrl_c_stops_the_command_cleanly_and_resume_continues(tmp_path, campaign_worker):
    # One worker, one run per chunk, every run after the first held for HOLD s: the SIGINT,
    # sent once the first run is in runs.jsonl, finds the campaign running unless it takes
    # 9 HOLD = 27 s to arrive. The resume runs the real worker.
    out = tmp_path / "c"
    tmp = tmp_path / "tmp"      # the payload folders and Dask's scratch space go here
    tmp.mkdir()
    cfg_file = cfg.write(Config(samples=10, t_end=10.0, chunk=1, controllers=("ftdsmc",),
                                curve=cfg.Curve(samples=0), disturbance_curve=NO_DC), tmp_path / "c.toml")
    cmd = [sys.executable, "-m", "uuvfmu.cli", "campaign", "--config", str(cfg_file), "--out", str(out),
           "--workers", "1", "--no-progress"]
    gated = dict(os.environ, TMPDIR=str(tmp),
                 UUV_CAMPAIGN_WORKER=str(_gated_worker(campaign_worker, tmp_path / "gated-worker")))
    # SIGINT at its default in the command: a Python started with SIGINT ignored (as a shell
    # starts a background job) keeps ignoring it and would never see the Ctrl-C.
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=gated,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 120
        while not (out / "runs.jsonl").is_file() or not (out / "runs.jsonl").read_text().endswith("\n"):
            assert p.poll() is None and time.monotonic() < deadline, p.communicate()
            time.sleep(0.02)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert p.returncode == 130, err
    assert "interrupted" in err and "--resume" in err
    n = len(read_records(out / "runs.jsonl"))
    assert 0 < n < 10
    r = subprocess.run([sys.executable, "-m", "uuvfmu.cli", "campaign", "--out", str(out), "--resume",
                        "--workers", "1", "--no-progress"], capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, TMPDIR=str(tmp), UUV_CAMPAIGN_WORKER=str(campaign_worker)))
    assert r.returncode == 0, r.stderr
    assert f"({10 - n} computed now" in r.stdout
    assert len((out / "runs.jsonl").read_text().splitlines()) == 10


def test_a_worker_killed_mid_campaign_and_every_run_exactly_once(reference, tmp_path):
    from dask.distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=50)
    client = Client(cluster)
    try:
        pids = client.run(os.getpid)
        killed: list[int] = []

        def kill_one(n: int) -> None:
            if not killed:
                victim = sorted(pids.values())[0]
                os.kill(victim, signal.SIGKILL)
                killed.append(n)

        config = TINY.with_(chunk=1)
        s, out = _campaign(tmp_path / "c", config, client=client, on_chunk=kill_one)
        assert killed and killed[0] < s.runs     # killed before the end
        assert s.complete and not s.interrupted
        lines = (out / "runs.jsonl").read_text().splitlines()
        ids = [json.loads(x)["run"] for x in lines]
        assert len(ids) == len(set(ids)) == s.runs
        _same_tables(reference, out)
        assert sorted(client.run(os.getpid).values()) != sorted(pids.values())   # a new worker
    finally:
        client.close()
        cluster.close()


def test_a_capsizing_sample_is_discarded_with_the_fmus_message(tmp_path):
    # Centre of buoyancy below the centre of gravity, no pitch authority: every vehicle capsizes.
    config = Config(samples=3, t_end=10.0, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                    fixed={"plant": {"zb": 0.05},
                           "controller": {"saturation_enabled": True, "tau_max[4]": 0.001}})
    s, out = _campaign(tmp_path / "c", config, workers=1)
    assert s.complete
    t = pq.read_table(out / "runs.parquet").to_pylist()
    assert len(t) == 6 and all(r["outcome"] == "discarded" for r in t)
    for r in t:
        assert "fmi2Discard" in r["message"] and "pitch theta" in r["message"], r["message"]
        assert 0 < r["steps"] < 10_000 and math.isnan(r["worst_late_rms"]) and not r["success"]
    report = (out / "report.md").read_text()
    # no run ended OK, and no curve: dashes, never a NaN
    assert "| FTDSMC | 3 | 0 | 3 | 0 | 0/3 = 0.000 [0.000, 0.708] | - | - | - |" in report
    assert "nan" not in report.lower() and "Not run (`curve.samples = 0`)." in report
    assert "robustness.png" not in report and not (out / "robustness.png").exists()
    assert (out / "robustness.csv").read_text().splitlines() == [f"controller,size,{CURVE_COLUMNS}"]


def test_a_campaign_of_the_curve_alone_links_only_the_figures_it_draws(tmp_path):
    config = Config(samples=0, t_end=2.0, controllers=("ftdsmc",), curve=cfg.Curve(sizes=(0.2,), samples=2),
                    disturbance_curve=NO_DC)
    s, out = _campaign(tmp_path / "c", config, workers=1)
    assert s.complete and s.runs == 2
    report = (out / "report.md").read_text()
    assert "nan" not in report.lower() and "| FTDSMC | 0 | 0 | 0 | 0 | - | - | - |" in report
    assert re.search(r"\| FTDSMC \| 20% \| [012]/2 = [01]\.\d{3} \[0\.\d{3}, [01]\.\d{3}\] \|", report)
    assert "none (fewer than 3 main-stage runs)" in report
    for fig in ("ecdf.png", "drivers.png"):
        assert fig not in report and not (out / fig).exists()
    assert "![robustness](robustness.png)" in report and (out / "robustness.png").is_file()


# The metrics that sum over the run (numpy sums pairwise, the worker in order: last bits only).
SUMMED = ("late_rms_", "total_variation_", "worst_late_rms", "energy")


def _same_runs(a: list[dict], b: list[dict]) -> None:
    """Two masters' tables of one campaign: the same runs, outcomes and sampled values; the
    summed metrics to 1e-9 relative; every other number bit for bit (max |tau|, late max |e|,
    settling time, max |thrust|, min alpha each pick one sample: equal only if the two
    trajectories are)."""
    for x, y in zip(a, b, strict=True):
        assert (x["sample_id"], x["controller"], x["outcome"]) == (y["sample_id"], y["controller"], y["outcome"])
        for k, v in x.items():
            if isinstance(v, float) and math.isfinite(v) and k.startswith(SUMMED):
                assert y[k] == pytest.approx(v, rel=1e-9, abs=1e-15), k
            elif k not in ("message", "worker"):
                assert repr(y[k]) == repr(v), (x["sample_id"], x["controller"], k)


def test_the_fmpy_master_gives_the_rust_masters_table(tmp_path):
    # Every optional axis on: communication steps, saturation, the one-step delay.
    config = Config(samples=4, t_end=2.0, chunk=2, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                    optional=cfg.OptionalAxes(h=(1e-3, 2e-3), saturation=(0.5, 2.0), delay=True))
    _, rust = _campaign(tmp_path / "rust", config, workers=1)
    _, fmpy = _campaign(tmp_path / "fmpy", config.with_(master="fmpy"), workers=1)
    a = pq.read_table(rust / "runs.parquet").to_pylist()
    b = pq.read_table(fmpy / "runs.parquet").to_pylist()
    assert {r["h"] for r in a} == {1e-3, 2e-3} and {r["delay"] for r in a} == {0.0, 1.0}
    _same_runs(a, b)
    # a worst case reruns by id through the fmpy master, with the table's metrics
    files = rerun(rust, 1, ["ftdsmc"])
    assert [f.name for f in files] == ["1-ftdsmc.csv", "1-ftdsmc-error.png"]
    assert all(f.is_file() for f in files)


def test_bad_configurations_are_errors_naming_the_key(tmp_path):
    cases = {
        "sample = 3\n": "sample: unknown key",
        "samples = -1\n": "samples: must be an integer >= 0",
        "[perturbation]\nsize = 1.5\n": "perturbation.size: must be in (0, 1)",
        "[perturbation]\nvehicle = [\"mass\"]\n": "perturbation.vehicle",
        "[perturbation]\ndisturbance_scale = [2, 1]\n": "perturbation.disturbance_scale",
        "[optional]\nh = [0.003]\n": "optional.h[0]: 0.003 s does not divide",
        "[curve]\nsize = [0.1]\n": "curve.size: unknown key",
        "[curve]\nsizes = []\n": "curve.sizes: must be a non-empty list",
        "master = \"matlab\"\n": "master: must be one of rust, fmpy",
        "[fixed.plant]\nmass = 1.0\n": "fixed.plant.mass: uuv_plant.fmu has no variable `mass`",
        # the environment and thruster axes
        "[optional]\nthrusters = 1\n": "optional.thrusters: must be true or false",
        "[optional]\nfailed_thruster = [9]\n": "optional.failed_thruster: must be a list of distinct thrusters 0..8",
        "[optional]\nfailed_thruster = [1, 1]\n": "optional.failed_thruster: must be a list of distinct",
        "[optional]\nfailure_probability = 0.0\n": "optional.failure_probability: must be in (0, 1]",
        "[optional]\nfailed_thruster = [7]\n[fixed.thrusters]\nlayout = 2\n":
            "optional.failed_thruster: fixed.thrusters.layout = 2 has thrusters 1..5",
        "[fixed.thrusters]\ntau_lag = 0.0\n": "fixed.thrusters: set without the thruster FMU",
        "[optional]\nthrusters = true\n[fixed.thrusters]\nlag = 0.0\n": "fixed.thrusters.lag: uuv_thrusters.fmu has no variable `lag`",
        "[fixed.pump]\nx = 1\n": "fixed.pump: unknown key (known: controller, plant, thrusters)",
        "[optional.current]\nsped = [0.1, 0.2]\n": "optional.current.sped: unknown key",
        "[optional.current]\nspeed = [0.5, 0.1]\n": "optional.current.speed: must be [low, high]",
        "[optional.current]\nspeed = [-0.1, 0.1]\n": "optional.current.speed: must be [low, high] with 0.0 <=",
        "[optional.current]\nheading = []\n": "optional.current.heading: must be [low, high]",
        "[optional.current]\ndown = [1]\n": "optional.current.down: must be [low, high]",
        "[optional.current]\ngm_std = [0.1, 0.05]\n": "optional.current.gm_std: must be [low, high]",
        "[optional.current]\ngm_time_constant = 0\n": "optional.current.gm_time_constant: must be > 0",
        "[optional]\ncurrent = 0.2\n": "optional.current: must be a table",
        "[optional.noise]\nscale = [1.0]\n": "optional.noise.scale: must be [low, high]",
        "[optional.noise]\neta_std = [0.1, 0.1]\n": "optional.noise.eta_std: must be 5 numbers",
        "[optional.noise]\neta_dot_std = [0.1, 0.1, 0.1, 0.1, -0.1]\n":
            "optional.noise.eta_dot_std: must be 5 numbers >= 0.0",
        "[optional.noise]\neta_ddot_bias = [0.1, 0.1, 0.1, 0.1, \"x\"]\n":
            "optional.noise.eta_ddot_bias: must be a finite number",
        "[optional.noise]\nstd = 0.1\n": "optional.noise.std: unknown key",
        # the disturbance curve
        "disturbance_curve = 3\n": "disturbance_curve: must be a table",
        "[disturbance_curve]\nscale = [1.0]\n": "disturbance_curve.scale: unknown key (known: samples, scales)",
        "[disturbance_curve]\nscales = []\n": "disturbance_curve.scales: must be a non-empty list of distinct "
                                                "scales >= 0",
        "[disturbance_curve]\nscales = [1.0, 2.0, 1.0]\n": "disturbance_curve.scales: must be a non-empty list of "
                                                            "distinct",
        "[disturbance_curve]\nscales = [-0.5, 1.0]\n": "disturbance_curve.scales: must be a non-empty list",
        "[disturbance_curve]\nscales = [1.0, \"x\"]\n": "disturbance_curve.scales: must be a finite number",
        "[disturbance_curve]\nsamples = 2.5\n": "disturbance_curve.samples: must be an integer >= 0",
        "[fixed.plant]\ndisturbance_scale = 2.0\n":
            "disturbance_curve: fixed.plant.disturbance_scale would override the curve's scales",
        # the thruster FMU's allocation, failure time and tau_applied
        "[optional]\nallocation = [3]\n":
            "optional.allocation: must be a list of distinct allocations (1 = direct, 2 = prioritized)",
        "[optional]\nallocation = [2, 2]\n": "optional.allocation: must be a list of distinct allocations",
        "[optional]\nallocation = [1.0]\n": "optional.allocation: must be a list of distinct allocations",
        "[optional]\nallocation = 2\n": "optional.allocation: must be a list of distinct allocations",
        "[optional]\nallocation = [1, 2]\n[fixed.thrusters]\nallocation = 1\n":
            "optional.allocation: sampled, and fixed.thrusters.allocation would override it",
        "[optional]\nthrusters = true\nfailure_time = [1.0, 2.0]\n": "optional.failure_time: needs "
                                                                      "optional.failed_thruster",
        "[optional]\nfailed_thruster = [3]\nfailure_time = [50.0, 150.0]\n":
            "optional.failure_time: must be [low, high] with 0.0 <= low <= high <= 100.0",
        "[optional]\nfailed_thruster = [3]\nfailure_time = [5.0]\n": "optional.failure_time: must be [low, high]",
        "[optional]\ntau_applied = \"yes\"\n": "optional.tau_applied: must be true or false",
        "seed = \n": "not valid TOML",     # last: the command below reads this file
    }
    for text, msg in cases.items():
        f = tmp_path / "c.toml"
        f.write_text(text)
        with pytest.raises(ConfigError) as e:
            run_campaign(load_config(f), tmp_path / "out", progress=False)
        assert msg in str(e.value), (text, str(e.value))
        assert not (tmp_path / "out" / "runs.jsonl").exists()
        for p in (tmp_path / "out").glob("*"):
            p.unlink()
    r = subprocess.run([sys.executable, "-m", "uuvfmu.cli", "campaign", "--config", str(tmp_path / "c.toml")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "not valid TOML" in r.stderr


def test_the_printed_defaults_read_back_and_the_designs_are_seeded(plant_fmu, tmp_path):
    f = tmp_path / "d.toml"
    r = subprocess.run([sys.executable, "-m", "uuvfmu.cli", "campaign", "--print-config"],
                       capture_output=True, text=True, check=True)
    f.write_text(r.stdout)
    assert load_config(f) == Config()
    a, b = make_samples(TINY, plant_fmu), make_samples(TINY, plant_fmu)
    assert a == b
    c = make_samples(TINY.with_(seed=1), plant_fmu)
    assert [s.values for s in c] != [s.values for s in a]
    # Latin hypercube: each of the 6 main samples in its own sixth of every range
    phase = sorted(s.values["disturbance_phase"] for s in a[:6])
    width = TINY.perturbation.disturbance_phase[1] / 6
    assert [int(x // width) for x in phase] == list(range(6))


def test_the_documented_defaults_are_the_codes():
    import re
    import tomllib
    doc = (REPO / "docs" / "CAMPAIGN.md").read_text()
    block = re.search(r"These are the defaults.*?```toml\n(.*?)```", doc, re.S)
    assert block, "docs/CAMPAIGN.md: no defaults block"
    assert cfg.from_dict(tomllib.loads(block.group(1))) == Config()


def test_stale_payload_folders_are_removed_and_those_in_use_kept(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    root = payload_root()
    now = time.time()
    for name, age in (("stale", PAYLOAD_KEEP + 60), ("recent", PAYLOAD_KEEP - 60)):
        (root / name).mkdir(parents=True)
        (root / name / "plant.fmu").write_bytes(b"x")
        os.utime(root / name, (now - age, now - age))
    payload = Payload({"plant.fmu": b"plant", "controller.fmu": b"controller"})
    d = _materialize(payload)
    assert sorted(p.name for p in root.iterdir()) == sorted(["recent", d.name])
    assert (d / "plant.fmu").read_bytes() == b"plant" and now - d.stat().st_mtime < 60
    # using a folder marks it: an old one in use is fresh again, and kept by another's pruning
    old = now - 2 * PAYLOAD_KEEP
    os.utime(d, (old, old))
    assert _materialize(payload) == d and now - d.stat().st_mtime < 60
    assert prune_payloads(root / "recent") == [] and d.is_dir()
    # left unused, it goes
    os.utime(d, (old, old))
    assert prune_payloads(root / "recent") == [d] and not d.exists()


def test_the_first_order_index_sees_what_a_rank_correlation_misses():
    import numpy as np
    from scipy.stats import spearmanr

    from uuvfmu.campaign.analysis import first_order_index
    rng = np.random.default_rng(1)
    x, z = rng.uniform(-1, 1, 1000), rng.uniform(-1, 1, 1000)
    y = x ** 2 + 0.01 * z                         # not monotone in x, nothing from z
    assert abs(spearmanr(x, y).statistic) < 0.1
    assert first_order_index(x, y) > 0.95
    assert first_order_index(z, y) < 0.05          # the estimator's bias: about bins / n


def test_a_campaign_on_an_existing_cluster_by_its_scheduler_address(reference, tmp_path):
    # `dask scheduler` and `dask worker` as docs/CAMPAIGN.md starts them
    dask = Path(sys.executable).with_name("dask")
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([str(dask), "scheduler", "--scheduler-file", str(sched_file), "--port", "0",
                               "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        # The scheduler writes its file in more than one step: wait until it parses.
        deadline = time.monotonic() + 60
        address = None
        while address is None:
            assert time.monotonic() < deadline and procs[0].poll() is None, "no scheduler"
            try:
                address = json.loads(sched_file.read_text())["address"]
            except (OSError, ValueError, KeyError):
                time.sleep(0.1)
        procs.append(subprocess.Popen([str(dask), "worker", address, "--nworkers", "2", "--nthreads", "1",
                                       "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        from dask.distributed import Client
        with Client(address) as c:
            c.wait_for_workers(2, timeout=60)
        s, out = _campaign(tmp_path / "c", TINY, scheduler=address)
        assert s.complete and s.workers == 2
        _same_tables(reference, out)
    finally:
        for p in reversed(procs):
            p.send_signal(signal.SIGINT)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


# ------------------------------------------------------------ the environment and thruster axes

# Every new axis on (and the thruster FMU with a failed thruster on half of the samples).
# tau_applied off: these tests pin the runs without the tau_alloc -> tau_applied wiring.
ENVIRONMENT_AXES = cfg.OptionalAxes(failed_thruster=(1, 2, 3, 4, 5, 6, 7, 8), failure_probability=0.5,
                           current=cfg.Current(speed=(0.0, 0.3), down=(-0.02, 0.02), gm_std=(0.0, 0.05)),
                           noise=cfg.Noise(scale=(0.0, 0.5)), tau_applied=False)
NEW_AXES = ["current_speed", "current_heading", "current_down", "current_gm_std", "noise_scale", "thruster_failed"]


def test_the_default_campaign_has_no_new_axis_and_its_requests_are_as_before(reference, plant_fmu,
                                                                             controller_fmu):
    # The design and the requests of the default configuration: the vehicle and scenario axes, the
    # request keys the worker took before (so the default campaign's results are unchanged).
    names_ = [a.name for a in make_axes(Config(), plant_fmu)]
    assert not set(NEW_AXES) & set(names_)
    assert names_[-5:] == [f"eta_0[{i}]" for i in range(1, 6)]
    reqs = requests(TINY, make_samples(TINY, plant_fmu), plant_fmu, controller_fmu)
    assert all(set(r) == {"run", "t_end", "h", "coupling", "plant", "controller"} for r in reqs)
    assert not any(k.startswith(("current", "seed", "eta_noise", "eta_bias")) for r in reqs for k in r["plant"])
    # nor its outputs: no thruster FMU, no thruster column
    assert set(json.loads((reference / "fmus.json").read_text())) == {"plant", "controller"}
    assert "energy" not in _table(reference)[0] and not (reference / "failed_thrusters.csv").exists()


def test_the_new_axes_are_sampled_and_reach_the_fmus_by_name(plant_fmu, controller_fmu, thrusters_fmu):
    config = Config(samples=40, t_end=2.0, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC, optional=ENVIRONMENT_AXES)
    ss = make_samples(config, plant_fmu)
    assert [a.name for a in make_axes(config, plant_fmu)][-6:] == NEW_AXES
    reqs = requests(config, ss, plant_fmu, controller_fmu, thrusters_fmu)
    noise = config.optional.noise
    for s, r in zip(ss, reqs[::2], strict=True):
        v, p = s.values, r["plant"]
        assert 0 <= v["current_speed"] <= 0.3 and 0 <= v["current_heading"] < 2 * math.pi
        assert p["current[1]"] == v["current_speed"] * math.cos(v["current_heading"])
        assert p["current[2]"] == v["current_speed"] * math.sin(v["current_heading"])
        assert p["current[3]"] == v["current_down"] and abs(v["current_down"]) <= 0.02
        assert p["current_gm_std[1]"] == p["current_gm_std[2]"] == v["current_gm_std"]
        assert "current_gm_std[3]" not in p and p["current_gm_time_constant"] == 60.0
        for ch in ("eta", "eta_dot", "eta_ddot"):
            for i in range(5):
                assert p[f"{ch}_noise_std[{i + 1}]"] == v["noise_scale"] * getattr(noise, f"{ch}_std")[i]
                assert p[f"{ch}_bias[{i + 1}]"] == 0.0
        # the sample's own seed drives the plant's random parts
        assert p["seed"] == plant_seed(s.seed) and -2 ** 31 <= p["seed"] < 2 ** 31
        assert (p["seed"] & 0xFFFFFFFF) == s.seed
        assert r["measured"] is True
        assert r["thrusters"] == {"thruster_failed": int(v["thruster_failed"])}
        assert isinstance(r["thrusters"]["thruster_failed"], int)
    # Latin hypercube: half of the samples fail a thruster, each of the 8 candidates 2 or 3 times
    failed = [int(s.values["thruster_failed"]) for s in ss]
    assert failed.count(0) == 20
    assert all(2 <= failed.count(k) <= 3 for k in range(1, 9)), failed
    # the thrusters alone, no failure axis: every run through the FMU, its parameters fixed
    only = config.with_(optional={"thrusters": True},
                        fixed={"thrusters": {"tau_lag": 0.02}, "plant": {}, "controller": {}})
    r = requests(only, make_samples(only, plant_fmu), plant_fmu, controller_fmu, thrusters_fmu)[0]
    assert r["thrusters"] == {"tau_lag": 0.02} and "measured" not in r and "seed" not in r["plant"]


def _table(out: Path) -> list[dict]:
    return pq.read_table(out / "runs.parquet").to_pylist()


@pytest.fixture(scope="module")
def environment_campaign(tmp_path_factory) -> Path:
    """Every new axis on: 16 main samples of 10 s, rust master."""
    config = Config(samples=16, t_end=10.0, chunk=4, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                    optional=ENVIRONMENT_AXES)
    s, out = _campaign(tmp_path_factory.mktemp("i16") / "c", config, workers=2)
    assert s.complete and s.computed == s.runs == 32
    return out


def test_a_campaign_with_every_new_axis_records_and_analyses_them(environment_campaign):
    out = environment_campaign
    header = (out / "samples.csv").read_text().splitlines()[0].split(",")
    assert header[-6:] == NEW_AXES
    # the thruster FMU's sha256 joins the others' (what --resume checks)
    assert set(json.loads((out / "fmus.json").read_text())) == {"plant", "controller", "thrusters"}
    t = _table(out)
    assert all(k in t[0] for k in (*NEW_AXES, "max_abs_thrust", "energy", "min_alpha"))
    ok = [r for r in t if r["outcome"] == "ok"]
    # alpha: the share of a command produced in its direction; the prioritized allocation (the
    # thruster FMU's default) may keep none of it
    assert ok and all(math.isfinite(r["energy"]) and r["energy"] > 0 and 0 <= r["min_alpha"] <= 1 for r in ok)
    assert all(math.isnan(r["energy"]) for r in t if r["outcome"] != "ok")
    for r in t:
        if r["outcome"] == "discarded":      # capsized
            assert "fmi2Discard" in r["message"]
        elif r["outcome"] == "failed":
            # capsizing with noise: the measured pitch beyond the controller's +-acos(1e-6)
            assert "controller fmi2SetReal(eta, eta_dot, eta_ddot)" in r["message"], r["message"]
            assert "`eta[4]` (vr 3)" in r["message"] and "outside" in r["message"], r["message"]
    # the success rate per failed thruster, in the report and its CSV
    report = (out / "report.md").read_text()
    assert "## Failed thrusters" in report and "Optional axes: a current of [0.0, 0.3] m/s" in report
    rows = (out / "failed_thrusters.csv").read_text().splitlines()
    assert rows[0] == "controller,thruster_failed,runs,ok,discarded,failed,successes,p_success,ci_low,ci_high"
    assert len(rows) == 1 + 2 * 9
    for line in rows[1:]:
        c, k, n, n_ok, n_disc, n_fail, succ = line.split(",")[:7]
        sel = [r for r in t if r["controller"] == c and int(r["thruster_failed"]) == int(k)]
        assert int(n) == len(sel) and int(n_ok) == sum(r["outcome"] == "ok" for r in sel)
        assert int(n_disc) + int(n_ok) + int(n_fail) == len(sel) and int(succ) == sum(r["success"] for r in sel)
        label = "none" if k == "0" else k
        assert f"| {c.upper()} | {label} | {n} | {n_ok} | {n_disc} | {n_fail} |" in report
    # the drivers: the new continuous inputs (and the current's components), not the category
    from uuvfmu.campaign.analysis import drivers
    names_ = {d.name for d in drivers(t, header[4:], "ftdsmc")}
    assert {"current_speed", "current_heading", "current_down", "current_gm_std", "noise_scale",
            "current[1]", "current[2]"} <= names_
    assert "thruster_failed" not in names_ and "W - B" in names_


def test_a_campaign_with_the_new_axes_is_deterministic(environment_campaign, tmp_path):
    # One worker, other chunks: the same table bit for bit (the noise and the Gauss-Markov
    # current are the sample seeds').
    config = load_config(environment_campaign / "config.toml")
    s, out = _campaign(tmp_path / "c", config.with_(chunk=3), workers=1)
    assert s.complete
    _same_tables(environment_campaign, out)


def test_the_noise_and_the_current_change_the_runs(tmp_path, plant_fmu, controller_fmu):
    # Measurement noise at the base specification: each run against the same request with the
    # noise std zeroed, through the worker directly.
    base = Config(samples=4, t_end=10.0, chunk=4, controllers=("ftdsmc",), curve=cfg.Curve(samples=0),
                  disturbance_curve=NO_DC)
    noisy = base.with_(optional={"noise": {"scale": [1.0, 1.0]}})
    _, out = _campaign(tmp_path / "noisy", noisy, workers=1)
    table = _table(out)
    reqs = requests(noisy, make_samples(noisy, plant_fmu), plant_fmu, controller_fmu)
    quiet = [{**r, "plant": {k: (0.0 if "noise_std" in k else v) for k, v in r["plant"].items()}} for r in reqs]
    from uuvfmu.campaign.execute import Payload, _materialize, _RustMaster
    m = _RustMaster(_materialize(Payload.of("rust", plant_fmu, controller_fmu)))
    try:
        loud, still = m.run(reqs), m.run(quiet)
    finally:
        assert m.proc.stdin is not None
        m.proc.stdin.close()
        m.proc.wait(timeout=30)
    for x, y, row in zip(loud, still, table, strict=True):
        assert x["outcome"] == y["outcome"] == row["outcome"] == "ok", (x["message"], y["message"])
        assert x["metrics"]["late_rms"] == [row[f"late_rms_{ax}"] for ax in AXES]
        # the base specification (1 cm and 2 mrad on eta, ...) costs FTDSMC much of its accuracy
        assert max(x["metrics"]["late_rms"]) > 2 * max(y["metrics"]["late_rms"])
        print(f"worst late RMS with noise {max(x['metrics']['late_rms']):.3e}, without "
              f"{max(y['metrics']['late_rms']):.3e}")
    # a constant current, every sample its own
    cur = base.with_(optional={"current": {"speed": [0.1, 0.3]}})
    _, c = _campaign(tmp_path / "current", cur, workers=1)
    t = _table(c)
    assert len({r["current_heading"] for r in t}) == 4 and all(r["outcome"] == "ok" for r in t)
    assert all(0.1 <= r["current_speed"] <= 0.3 for r in t)


def test_the_fmpy_master_gives_the_rust_masters_table_with_the_new_axes(tmp_path):
    # Every new axis (and the issue-15 ones) through both masters: the same trajectories.
    config = Config(samples=6, t_end=2.0, chunk=2, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                    optional=cfg.OptionalAxes(h=(1e-3, 2e-3), delay=True, failed_thruster=(0, 2, 7), tau_applied=False,
                                              current=cfg.Current(speed=(0.0, 0.3), gm_std=(0.0, 0.05)),
                                              noise=cfg.Noise(scale=(0.0, 1.0))))
    _, rust = _campaign(tmp_path / "rust", config, workers=1)
    _, fmpy = _campaign(tmp_path / "fmpy", config.with_(master="fmpy"), workers=1)
    a, b = _table(rust), _table(fmpy)
    assert {r["thruster_failed"] for r in a} == {0.0, 2.0, 7.0} and {r["delay"] for r in a} == {0.0, 1.0}
    _same_runs(a, b)
    # a sample reruns by id through the fmpy master, with the thrusters and the noise
    files = rerun(rust, 2, ["pd"])
    assert [f.name for f in files] == ["2-pd.csv", "2-pd-error.png"]


@pytest.mark.parametrize("path", sorted((REPO / "docs" / "campaigns").glob("*.toml")), ids=lambda p: p.name)
def test_the_documented_campaign_files_are_valid_configurations(path, plant_fmu):
    """docs/campaigns/*.toml, which docs/CAMPAIGN.md runs, load without a ConfigError, and have the
    number of runs their comment states."""
    c = cfg.load(path)
    assert c.samples > 0
    stated = re.search(r"^#.*?(\d[\d,]*) runs", path.read_text(), re.M)
    if stated:
        assert len(make_samples(c, plant_fmu)) * len(c.controllers) == int(stated.group(1).replace(",", ""))


# ----------------------------------------------------------------------- the disturbance curve

def test_the_default_campaign_has_a_disturbance_curve_after_the_robustness_curve(plant_fmu):
    c = Config()
    assert c.disturbance_curve.samples == 50 and min(c.disturbance_curve.scales) == 0.5
    assert max(c.disturbance_curve.scales) == 3.0 and 1.6 in c.disturbance_curve.scales
    ss = make_samples(c, plant_fmu)
    first = c.samples + len(c.curve.sizes) * c.curve.samples
    assert first == 2600 and [s.id for s in ss] == list(range(len(ss)))
    assert {s.stage for s in ss[first:]} == {"disturbance"} and "disturbance" not in {s.stage for s in ss[:first]}
    # the run count docs/CAMPAIGN.md states
    runs = len(ss) * len(c.controllers)
    assert runs == 6200
    assert "6,200 runs" in (REPO / "docs" / "CAMPAIGN.md").read_text()


def test_the_disturbance_curve_keeps_every_other_sample_and_request(plant_fmu, controller_fmu):
    # TINY with a disturbance curve of 4 vehicles at 3 scales: 12 samples after TINY's 12
    dc = TINY.with_(disturbance_curve={"scales": [0.5, 1.0, 2.0], "samples": 4})
    a, b = make_samples(TINY, plant_fmu), make_samples(dc, plant_fmu)
    assert len(b) == len(a) + 12 and b[:len(a)] == a
    ra, rb = (requests(x, y, plant_fmu, controller_fmu) for x, y in ((TINY, a), (dc, b)))
    assert json.dumps(rb[:len(ra)]) == json.dumps(ra)            # every existing request, bit for bit
    tail = b[len(a):]
    assert [s.id for s in tail] == list(range(12, 24))
    assert {s.stage for s in tail} == {"disturbance"} and {s.size for s in tail} == {TINY.perturbation.size}
    assert [s.values["disturbance_scale"] for s in tail] == [0.5] * 4 + [1.0] * 4 + [2.0] * 4
    # the same 4 vehicles at every scale: only the scale differs; a design of its own
    others = [{k: v for k, v in s.values.items() if k != "disturbance_scale"} for s in tail]
    assert others[:4] == others[4:8] == others[8:] and len({o["m"] for o in others[:4]}) == 4
    assert not {o["m"] for o in others} & {s.values["m"] for s in a}
    nominal = float(names.variables(plant_fmu)["m"].start)
    assert all(abs(o["m"] / nominal - 1) <= TINY.perturbation.size for o in others)
    # Latin hypercube: each of the 4 vehicles in its own quarter of the phase range
    width = TINY.perturbation.disturbance_phase[1] / 4
    assert sorted(int(o["disturbance_phase"] // width) for o in others[:4]) == [0, 1, 2, 3]
    # each sample its own seed; the plant gets the curve's scale
    assert [s.seed for s in tail] == [sample_seed(dc, i) for i in range(12, 24)]
    for s, r in zip(tail, rb[2 * len(a)::2], strict=True):
        assert r["run"] == f"{s.id}/ftdsmc" and r["plant"]["disturbance_scale"] == s.values["disturbance_scale"]
    # switched off, the campaign is TINY's
    assert make_samples(dc.with_(disturbance_curve={"samples": 0}), plant_fmu) == a


# 3 main samples and 3 vehicles at 3 disturbance scales: 12 samples, 24 runs of 4 s
DISTURBANCE = Config(samples=3, t_end=4.0, chunk=4, curve=cfg.Curve(samples=0),
                     disturbance_curve=cfg.DisturbanceCurve(scales=(0.5, 1.0, 3.0), samples=3))


def _curve_csv(path: Path) -> list[dict[str, str]]:
    import csv
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_a_campaign_with_the_disturbance_curve_writes_its_table_figure_and_report(tmp_path):
    import numpy as np
    from matplotlib.image import imread

    from uuvfmu.campaign.analysis import QUANTILES, breaking_point, clopper_pearson, disturbance
    s, out = _campaign(tmp_path / "c", DISTURBANCE, workers=2)
    assert s.complete and s.runs == 24
    t = _table(out)
    dist = [r for r in t if r["stage"] == "disturbance"]
    assert len(dist) == 18 and {r["sample_id"] for r in dist} == set(range(3, 12))
    samples_csv = (out / "samples.csv").read_text().splitlines()
    assert sum(",disturbance," in x for x in samples_csv) == 9
    # the CSV: the numbers of the figure, consistent with the run table
    rows_ = _curve_csv(out / "disturbance_curve.csv")
    assert ",".join(rows_[0]) == f"controller,disturbance_scale,{CURVE_COLUMNS}"
    assert [(r["controller"], float(r["disturbance_scale"])) for r in rows_] == [
        (c, x) for c in ("ftdsmc", "pd") for x in (0.5, 1.0, 3.0)]
    for r in rows_:
        sel = [x for x in dist if x["controller"] == r["controller"]
               and x["disturbance_scale"] == float(r["disturbance_scale"])]
        k, ok = sum(x["success"] for x in sel), [x["worst_late_rms"] for x in sel if x["outcome"] == "ok"]
        assert int(r["runs"]) == len(sel) == 3 and int(r["successes"]) == k and int(r["reached"]) == len(ok)
        lo, hi = clopper_pearson(k, 3)
        assert r["p_success"] == f"{k / 3:.6f}" and r["ci_low"] == f"{lo:.6f}" and r["ci_high"] == f"{hi:.6f}"
        want = np.quantile(ok, QUANTILES) if ok else [math.nan] * 5
        for q, w in zip(("q10", "q25", "q50", "q75", "q90"), want):
            assert (r[q] == "") if math.isnan(w) else float(r[q]) == w, (r, q)
        assert ok and float(r["q10"]) <= float(r["q50"]) <= float(r["q90"])
    # the figure: two panels side by side
    img = imread(out / "disturbance_curve.png")
    assert img.shape[1] > 2 * img.shape[0]
    # the report: the curve's table and breaking scale, as the robustness curve's
    report = (out / "report.md").read_text()
    assert "## Disturbance curve" in report and "![disturbance curve](disturbance_curve.png)" in report
    assert "breaking disturbance scale |" in report and "nan" not in report.lower()
    points = disturbance(DISTURBANCE, t)
    for c in DISTURBANCE.controllers:
        bp = breaking_point(points, c)
        text = "none up to 3" if bp is None else f"{bp:g}"
        assert f"- {c.upper()}: breaking disturbance scale {text}" in report
        assert re.search(rf"\| {c.upper()} \| 3 \| .* \| {re.escape(text)} \|\n", report), report
        for p in (p for p in points if p.controller == c):
            assert f"| {c.upper()} | {p.x:g} | {p.successes}/3 = " in report
    # the main stage is its own: 3 samples at the sampled scales
    assert {r["stage"] for r in t if r["sample_id"] < 3} == {"main"}


# ----------------------------------------------------------- the thruster FMU's new parameters

def test_tau_applied_is_sent_only_with_the_thrusters_and_the_option(plant_fmu, controller_fmu, thrusters_fmu):
    base = Config(samples=4, t_end=2.0, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC)

    def reqs(c: Config) -> list[dict]:
        return requests(c, make_samples(c, plant_fmu), plant_fmu, controller_fmu, thrusters_fmu)

    # without the thruster FMU: no key, whatever the option (the default campaign's requests)
    assert base.optional.tau_applied is True and not any("tau_applied" in r for r in reqs(base))
    for optional in ({"thrusters": True}, {"failed_thruster": [1, 2]}):
        on = reqs(base.with_(optional=optional))
        assert all(r["tau_applied"] is True and "thrusters" in r for r in on)
        off = reqs(base.with_(optional={**optional, "tau_applied": False}))
        assert not any("tau_applied" in r for r in off)
        # nothing else differs
        assert [{k: v for k, v in r.items() if k != "tau_applied"} for r in on] == off
    # the worker reads it from the line: JSON true
    assert '"tau_applied": true' in json.dumps(reqs(base.with_(optional={"thrusters": True}))[0])
    # it survives config.toml
    c = base.with_(optional={"thrusters": True, "tau_applied": False})
    assert cfg.from_dict(tomllib.loads(cfg.to_toml(c))) == c


def test_the_fmpy_master_wires_tau_applied_as_the_rust_master_does(tmp_path):
    # The thrusters' tau_alloc into the controller's tau_applied (the default with the
    # thrusters), with failed thrusters and noise, through both masters: the same trajectories.
    config = Config(samples=4, t_end=2.0, chunk=2, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                    optional=cfg.OptionalAxes(failed_thruster=(3, 5), noise=cfg.Noise(scale=(0.0, 1.0))))
    assert config.optional.tau_applied
    _, rust = _campaign(tmp_path / "rust", config, workers=1)
    _, fmpy = _campaign(tmp_path / "fmpy", config.with_(master="fmpy"), workers=1)
    _same_runs(_table(rust), _table(fmpy))
    from uuvfmu.campaign.execute import _FmpyMaster
    rec = _FmpyMaster(tmp_path)._one({"run": "0/ftdsmc", "t_end": 1.0, "h": 1e-3, "tau_applied": True})
    assert rec["outcome"] == "failed" and "tau_applied without thrusters_fmu" in rec["message"]


# The thruster FMU's allocation and failure time sampled; a failed thruster 3 or 5 on every sample.
THRUSTER_OPTIONS = cfg.OptionalAxes(failed_thruster=(3, 5), failure_time=(1.0, 3.0), allocation=(1, 2),
                                    tau_applied=False)


def test_the_allocation_and_the_failure_time_are_sampled_and_reach_the_thruster_fmu(plant_fmu, controller_fmu,
                                                                                     thrusters_fmu):
    config = Config(samples=40, t_end=4.0, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                    optional=THRUSTER_OPTIONS)
    assert config.optional.uses_thrusters
    assert [a.name for a in make_axes(config, plant_fmu)][-3:] == ["thruster_failed", "failure_time", "allocation"]
    ss = make_samples(config, plant_fmu)
    reqs = requests(config, ss, plant_fmu, controller_fmu, thrusters_fmu)
    for s, r in zip(ss, reqs[::2], strict=True):
        v = s.values
        assert 1.0 <= v["failure_time"] <= 3.0 and v["allocation"] in (1.0, 2.0)
        assert r["thrusters"] == {"thruster_failed": int(v["thruster_failed"]), "failure_time": v["failure_time"],
                                  "allocation": int(v["allocation"])}
        assert isinstance(r["thrusters"]["allocation"], int) and "allocation" not in r["plant"]
    # Latin hypercube: each method on half of the samples
    assert [s.values["allocation"] for s in ss].count(1.0) == 20
    # the allocation alone puts the thruster FMU in the loop; a fixed detection delay reaches it
    only = config.with_(optional={"allocation": [2]},
                        fixed={"thrusters": {"detection_delay": 0.5}, "plant": {}, "controller": {}})
    r = requests(only, make_samples(only, plant_fmu), plant_fmu, controller_fmu, thrusters_fmu)[0]
    assert r["thrusters"] == {"allocation": 2, "detection_delay": 0.5} and r["tau_applied"] is True


def test_a_campaign_with_the_allocation_and_the_failure_time_records_them(tmp_path):
    config = Config(samples=4, t_end=4.0, chunk=4, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                    optional=THRUSTER_OPTIONS)
    s, out = _campaign(tmp_path / "c", config, workers=1)
    assert s.complete
    header = (out / "samples.csv").read_text().splitlines()[0].split(",")
    assert header[-3:] == ["thruster_failed", "failure_time", "allocation"]
    t = _table(out)
    assert {r["allocation"] for r in t} == {1.0, 2.0} and all(1.0 <= r["failure_time"] <= 3.0 for r in t)
    # the allocation is a category: a table of its own, not a driver
    rows_ = (out / "allocation.csv").read_text().splitlines()
    assert rows_[0] == "controller,allocation,runs,ok,discarded,failed,successes,p_success,ci_low,ci_high"
    for line in rows_[1:]:
        c, k, n = line.split(",")[:3]
        assert int(n) == sum(r["controller"] == c and r["allocation"] == float(k) for r in t) == 2
    report = (out / "report.md").read_text()
    assert "## Allocation" in report and "| FTDSMC | 2 (prioritized) | 2 |" in report
    assert "at a time in [1.0, 3.0] s" in report
    from uuvfmu.campaign.analysis import drivers
    assert "allocation" not in {d.name for d in drivers(t, header[4:], "ftdsmc")}


def test_the_failure_time_and_the_allocation_change_the_runs(tmp_path):
    # One value per range or list: the same vehicles, thruster 3 failed from 0 s or from 3.5 s,
    # with the direct or the prioritized allocation. FTDSMC, tau_applied off.
    def table(name: str, failure_time: float, allocation: int) -> list[dict]:
        optional = cfg.OptionalAxes(failed_thruster=(3,), failure_time=(failure_time, failure_time),
                                    allocation=(allocation,), tau_applied=False)
        config = Config(samples=2, t_end=4.0, chunk=2, controllers=("ftdsmc",), curve=cfg.Curve(samples=0),
                        disturbance_curve=NO_DC, optional=optional)
        s, out = _campaign(tmp_path / name, config, workers=1)
        assert s.complete
        return _table(out)

    early, late, prioritized = table("early", 0.0, 1), table("late", 3.5, 1), table("prioritized", 0.0, 2)
    vehicle = [{k: v for k, v in r.items() if k in ("m", "W", "B", "disturbance_phase")} for r in early]
    assert vehicle == [{k: v for k, v in r.items() if k in vehicle[0]} for r in late]
    for a, b, c in zip(early, late, prioritized, strict=True):
        assert (a["failure_time"], b["failure_time"], c["allocation"]) == (0.0, 3.5, 2.0)
        metrics = [k for k in a if k.startswith(("late_rms_", "max_abs_tau_", "total_variation_"))]
        assert any(a[k] != b[k] for k in metrics) and any(a[k] != c[k] for k in metrics)


def test_a_campaign_with_tau_applied_runs_through_the_worker(tmp_path):
    # The thrusters' tau_alloc into the controller's tau_applied (the default with the thruster
    # FMU), thruster 3 failed: the worker takes the request; FTDSMC's anti-windup acts on the
    # shortfall, so its runs differ from those without it, and PD, which does not read the
    # input, runs bit for bit as without it.
    base = Config(samples=2, t_end=4.0, chunk=4, curve=cfg.Curve(samples=0), disturbance_curve=NO_DC,
                  optional=cfg.OptionalAxes(failed_thruster=(3,)))
    s, on = _campaign(tmp_path / "on", base, workers=1)
    assert s.complete
    a = _table(on)
    assert all(r["outcome"] == "ok" for r in a), [r["message"] for r in a]
    assert "tau_applied" in (on / "report.md").read_text()
    _, off = _campaign(tmp_path / "off", base.with_(optional={"failed_thruster": [3], "tau_applied": False}),
                       workers=1)
    b = _table(off)
    assert [(r["sample_id"], r["controller"]) for r in a] == [(r["sample_id"], r["controller"]) for r in b]
    for x, y in zip(a, b, strict=True):
        metrics = [k for k in x if k.startswith(("late_rms_", "max_abs_tau_", "total_variation_"))]
        if x["controller"] == "pd":
            assert all(repr(x[k]) == repr(y[k]) for k in metrics)
        else:
            assert any(x[k] != y[k] for k in metrics)
