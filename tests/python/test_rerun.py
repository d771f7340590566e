"""A run that ends in a discarded step (the vehicle capsizes: the plant's doStep returns
Discard at its pitch limit) is recorded up to its last good sample, with where and why it
stopped: through uuvfmu.master.run_closed_loop (FMI 2.0 and 3.0), the results writers and
figures, and `uuvfmu rerun` of a tiny campaign whose every run capsizes.

Configurations that capsize within seconds:
  * the thruster FMU with thruster 5 failed and direct allocation (`allocation` = 1), FTDSMC
    without tau_applied: the plant's step from t = 4.479 s is discarded;
  * the centre of buoyancy below the centre of gravity (`zb` = 0.05) and no pitch authority
    (saturation at 0.001 N m in pitch), as test_campaign.py's capsizing campaign.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from uuvfmu import results
from uuvfmu.campaign import Config, config as cfg, rerun, run_campaign
from uuvfmu.campaign.execute import read_records
from uuvfmu.master import StepDiscarded, run_closed_loop

FAILED_5_DIRECT = {"thruster_failed": 5, "allocation": 1}
# pitch below the singularity of J(eta) by acos(1e-6): where the plant discards a step
PITCH_LIMIT = math.acos(1e-6)
UNSTABLE = {"plant": {"zb": 0.05},
            "controller": {"saturation_enabled": True, "tau_max": [1e9, 1e9, 1e9, 0.001, 1e9]}}


@pytest.fixture(scope="module")
def capsized(plant_fmu, controller_fmu, thrusters_fmu):
    return run_closed_loop(plant_fmu, controller_fmu, 1, t_end=10.0, h=1e-3, thrusters_fmu=thrusters_fmu,
                           thruster_params=FAILED_5_DIRECT)


def test_a_discarded_step_ends_the_run_with_its_time_fmu_and_message(capsized):
    r = capsized
    assert r.ended is not None and r.ended.status == "discard" and r.ended.instance == "plant"
    assert r.ended.function == "fmi2DoStep" and r.ended.h == 1e-3
    # the last sample is the one read before the discarded doStep(t_k, h)
    k = len(r.t) - 1
    assert 4.0 < r.end_time < 5.0 and r.end_time == r.t[-1] == k * 1e-3
    assert "pitch theta" in r.ended.message and "discarded" in r.ended.message
    assert r.end_reason.startswith(f"plant: discard at t = {r.end_time:.6g} s: ") and r.ended.message in r.end_reason
    for blk in ("eta", "eta_dot", "nu", "eta_d", "e", "tau", "s", "tau_applied", "thrust"):
        assert len(getattr(r, blk)) == len(r.t), blk
    assert len(r.power) == len(r.alpha) == len(r.t)
    assert np.all(np.isfinite(r.eta)) and abs(r.eta[-1, 3]) <= PITCH_LIMIT
    assert abs(r.eta[-1, 3]) > 1.4                            # capsizing: pitch near 90 degrees
    assert all(np.all(np.isnan(v)) for v in r.metrics.values())


def test_the_truncated_run_is_the_complete_runs_samples_bit_for_bit(capsized, plant_fmu, controller_fmu,
                                                                 thrusters_fmu):
    full = run_closed_loop(plant_fmu, controller_fmu, 1, t_end=4.0, h=1e-3, thrusters_fmu=thrusters_fmu,
                           thruster_params=FAILED_5_DIRECT)
    assert full.ended is None and full.end_time is None and full.end_reason is None
    assert np.all(np.isfinite(full.metrics["late_rms"]))
    n = len(full.t)
    for blk in ("t", "eta", "eta_dot", "nu", "eta_d", "e", "tau", "s", "tau_applied", "thrust", "power"):
        a, b = getattr(capsized, blk)[:n], getattr(full, blk)
        assert a.tobytes() == b.tobytes(), blk


def test_on_discard_raise_keeps_the_old_exception(plant_fmu, controller_fmu, thrusters_fmu):
    with pytest.raises(StepDiscarded) as e:
        run_closed_loop(plant_fmu, controller_fmu, 1, t_end=10.0, h=1e-3, thrusters_fmu=thrusters_fmu,
                        thruster_params=FAILED_5_DIRECT, on_discard="raise")
    assert isinstance(e.value, FMICallException) and e.value.status == 2
    assert str(e.value) == "fmi2DoStep failed with status 2 (discard)."
    assert e.value.instance == "plant" and 4.0 < e.value.time < 5.0 and "pitch theta" in e.value.message


def test_fmi3_discard_with_its_message(plant3_fmu, controller3_fmu):
    r = run_closed_loop(plant3_fmu, controller3_fmu, 1, t_end=2.0, h=1e-3, params=UNSTABLE)
    assert r.ended is not None and r.ended.function == "fmi3DoStep" and r.ended.instance == "plant"
    assert r.ended.status == "discard" and "pitch theta" in r.ended.message
    assert 0 < r.end_time < 2.0 and r.t[-1] == r.end_time and len(r.eta) == len(r.t)


def test_csv_figures_and_end_record_of_a_capsize(capsized, tmp_path):
    r = capsized
    data = results.read_csv(results.write_csv(tmp_path / "run.csv", r))
    assert len(data["t"]) == len(r.t) and data["t"][-1] == r.end_time
    assert data["eta"].tobytes() == r.eta.tobytes()
    end = json.loads(results.write_end(tmp_path / "end.json", r).read_text())
    assert end["reached_t_end"] is False and end["samples"] == len(r.t) and end["last_time"] == r.end_time
    assert end["end"]["time"] == r.end_time and end["end"]["instance"] == "plant"
    assert end["end"]["status"] == "discard" and "pitch theta" in end["end"]["message"]
    assert end["end"]["reason"] == r.end_reason
    title = results.end_title("t", r)
    assert title.startswith("t\nstopped at t = 4.479 s, discard by the plant: ") and "pitch" in title
    for fig in (results.fig_error, results.fig_trajectory, results.fig_thrusters):
        png = tmp_path / f"{fig.__name__}.png"
        fig(png, r, "capsize")
        assert png.stat().st_size > 10_000
    results.fig_effort(tmp_path / "effort.png", [("FTDSMC", r, "b-")])
    assert (tmp_path / "effort.png").is_file()


def test_rerun_of_a_capsizing_campaign_writes_each_run_up_to_the_discard(tmp_path, campaign_worker):
    config = Config(samples=2, t_end=2.0, curve=cfg.Curve(samples=0),
                    disturbance_curve=cfg.DisturbanceCurve(samples=0),
                    fixed={"plant": {"zb": 0.05},
                           "controller": {"saturation_enabled": True, "tau_max[4]": 0.001}})
    out = tmp_path / "c"
    s = run_campaign(config, out, workers=1, progress=False)
    assert s.complete
    records = read_records(out / "runs.jsonl")
    assert len(records) == 4 and all(r["outcome"] == "discarded" for r in records.values())
    written = rerun(out, 1)
    # every run stopped early: each also has its trajectory figure and end record
    assert [p.name for p in written] == [f"1-{c}{x}" for c in ("ftdsmc", "pd")
                                         for x in (".csv", "-error.png", "-trajectory.png", "-end.json")]
    for c in ("ftdsmc", "pd"):
        end = json.loads((out / "rerun" / f"1-{c}-end.json").read_text())
        assert end["reached_t_end"] is False and end["end"]["status"] == "discard"
        assert end["end"]["instance"] == "plant" and "pitch theta" in end["end"]["message"]
        data = results.read_csv(out / "rerun" / f"1-{c}.csv")
        assert len(data["t"]) == end["samples"] > 1 and data["t"][-1] == end["end"]["time"] < 2.0
        assert np.all(np.isfinite(data["eta"])) and abs(data["eta"][-1, 3]) > 1.4
        for kind in ("error", "trajectory"):
            assert (out / "rerun" / f"1-{c}-{kind}.png").stat().st_size > 10_000
