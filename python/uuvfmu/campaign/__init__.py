"""Robustness campaigns: FTDSMC against PD over thousands of perturbed vehicles, every run
through the packaged FMUs, on Dask distributed (docs/CAMPAIGN.md).

    from uuvfmu.campaign import Config, run_campaign
    s = run_campaign(Config(samples=100), "results/campaign", workers=2)
    print(s.out / "report.md")

Modules: `config` (the TOML description and its checks), `samples` (the Latin hypercube
designs and the runs' requests), `execute` (Dask, the workers' masters, runs.jsonl),
`analysis` (tables, statistics, figures, report).
"""
from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .. import PathArg, fmus
from . import analysis
from . import config as cfg
from . import samples as smp
from .config import Config, ConfigError
from .execute import Execution, Payload, execute, read_records

__all__ = ["Config", "ConfigError", "Summary", "run_campaign", "rerun", "load_config"]

CONFIG_FILE = "config.toml"
RUNS_FILE = "runs.jsonl"
FMUS_FILE = "fmus.json"


def load_config(path: PathArg) -> Config:
    """The checked Config of a TOML file (ConfigError naming the key otherwise)."""
    return cfg.load(path)


@dataclass(frozen=True)
class Summary:
    out: Path
    runs: int                 # runs in the campaign
    recorded: int             # runs in runs.jsonl now
    computed: int             # runs this invocation computed
    interrupted: bool
    complete: bool
    wall_time: float
    workers: int

    @property
    def runs_per_second(self) -> float:
        return self.computed / self.wall_time if self.wall_time > 0 else math.nan


def _configuration(config: Config | None, out: Path, resume: bool) -> tuple[Config, bool]:
    """The campaign's configuration and whether it is a new campaign, writing nothing.

    Parameters
    ----------
    config
        The given configuration (None: the defaults, or the folder's when resuming).
    out
        The campaign folder.
    resume
        Continue the campaign in `out` with its own config.toml.

    Returns
    -------
    tuple[Config, bool]
        The configuration, and True when `out` holds no campaign yet: `run_campaign` then
        writes config.toml and fmus.json once every check has passed.

    Raises
    ------
    ConfigError
        `out` holds a campaign and `resume` is off, or its config.toml differs from `config`.
    """
    stored = out / CONFIG_FILE
    # A folder with a config.toml but neither fmus.json nor runs.jsonl never started a run
    # (an earlier version wrote config.toml before its checks): a new campaign replaces it.
    started = (out / FMUS_FILE).is_file() or (out / RUNS_FILE).is_file()
    if stored.is_file() and (resume or started):
        if not resume:
            raise ConfigError(f"{out} already holds a campaign: continue it with --resume, or choose "
                              f"another --out")
        have = cfg.load(stored)
        # (normalized: a Config made in code may leave out a [fixed.*] table the file has)
        if config is not None and cfg.from_dict(cfg.to_dict(config)) != have:
            raise ConfigError(f"{stored} differs from the given configuration: a campaign is resumed "
                              f"with its own configuration (leave out --config, or choose another --out)")
        return have, False
    if resume and (out / RUNS_FILE).is_file():
        raise ConfigError(f"{out} has {RUNS_FILE} but no {CONFIG_FILE}: not a campaign folder")
    return config or Config(), True


def requests(config: Config, samples: Sequence[smp.Sample], plant_fmu: PathArg,
             controller_fmu: PathArg, thrusters_fmu: PathArg | None = None) -> list[dict[str, Any]]:
    """Every run of the campaign (sample by sample, each controller); a `fixed` name the FMU
    does not have is a ConfigError naming it (so is an optional axis the plant FMU has no
    parameters for)."""
    try:
        return [smp.request(config, s, c, plant_fmu, controller_fmu, thrusters_fmu)
                for s in samples for c in config.controllers]
    except KeyError as e:
        raise ConfigError(f"fixed: {e.args[0]}") from None


def _fmu_digests(plant: Path, ctrl: Path, thrusters: Path | None = None) -> dict[str, str]:
    d = {"plant": hashlib.sha256(plant.read_bytes()).hexdigest(),
         "controller": hashlib.sha256(ctrl.read_bytes()).hexdigest()}
    if thrusters is not None:
        d["thrusters"] = hashlib.sha256(thrusters.read_bytes()).hexdigest()
    return d


def _check_fmus(out: Path, have: dict[str, str]) -> None:
    """A resumed campaign must run the FMUs it started with (`have`: their sha256 now), or its
    table would mix two models; a folder without fmus.json passes."""
    f = out / FMUS_FILE
    if not f.is_file():
        return
    want = json.loads(f.read_text())
    changed = [k for k in have if want.get(k) != have[k]]
    if changed:
        raise ConfigError(f"{out}: the {' and '.join(changed)} FMU differs from the one the campaign "
                          f"started with ({f}): resume it with those FMUs, or start a new campaign")


def _write_samples(path: Path, samples: Sequence[smp.Sample]) -> None:
    import csv
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        params = analysis.parameter_names(samples)
        w.writerow(["sample_id", "stage", "size", "seed", *params])
        for s in samples:
            w.writerow([s.id, s.stage, repr(s.size), s.seed, *(repr(s.values[p]) for p in params)])


def run_campaign(config: Config | None, out: PathArg, *, resume: bool = False,
                 scheduler: str | None = None, workers: int = 2, client: Any = None,
                 progress: bool = True, on_chunk: Callable[[int], None] | None = None,
                 plant_fmu: PathArg | None = None, controller_fmu: PathArg | None = None,
                 thrusters_fmu: PathArg | None = None, source: PathArg | None = None) -> Summary:
    """Runs (or, with resume, continues) the campaign `config` in the folder `out`, then
    writes its tables, figures and report once every run is recorded.

    config: None = the defaults (or, resuming, the folder's config.toml). scheduler: the
    address of an existing Dask scheduler; else `client` (a dask.distributed.Client); else a
    LocalCluster of `workers` processes. The FMUs default to the packaged FMI 2.0 ones
    (target/fmu; the thruster FMU only when the configuration puts it in the loop). Ctrl-C
    stops it cleanly: the finished runs stay in runs.jsonl and the Summary says interrupted.

    The whole configuration is checked before anything is written to `out`: its keys and
    values (`Config`), every `[fixed.*]` name, type and range against the FMUs' model
    descriptions (`config.check_fixed`), and every run's request. A configuration error
    leaves `out` as it was, so a corrected configuration runs into it without `resume`.

    source: the file `config` was read from; a configuration error then starts with it
    (`my.toml: fixed.plant.mass: ...`)."""
    out = Path(out)
    config, new = _configuration(config, out, resume)
    if not new:
        source = out / CONFIG_FILE
    plant = Path(plant_fmu) if plant_fmu else fmus.plant()
    ctrl = Path(controller_fmu) if controller_fmu else fmus.controller()
    thr = _thrusters_fmu(config, thrusters_fmu)
    try:
        cfg.check_fixed(config, plant, ctrl, thr)
        samples = smp.samples(config, plant)
        reqs = requests(config, samples, plant, ctrl, thr)
    except ConfigError as e:
        if source is None:
            raise
        raise ConfigError(f"{source}: {e}") from None
    digests = _fmu_digests(plant, ctrl, thr)
    _check_fmus(out, digests)
    out.mkdir(parents=True, exist_ok=True)
    if new:
        cfg.write(config, out / CONFIG_FILE)
    if not (out / FMUS_FILE).is_file():
        (out / FMUS_FILE).write_text(json.dumps(digests, indent=2) + "\n")
    _write_samples(out / "samples.csv", samples)
    ex: Execution = execute(config, reqs, out / RUNS_FILE, Payload.of(config.master, plant, ctrl, thr),
                            client=client, scheduler=scheduler, workers=workers, progress=progress,
                            on_chunk=on_chunk)
    records = read_records(out / RUNS_FILE)
    complete = all(r["run"] in records for r in reqs)
    if complete:
        walls = [records[r["run"]]["wall_time"] for r in reqs]
        execution = {"runs": len(reqs), "computed": ex.computed, "workers": ex.workers,
                     "wall_time": ex.wall_time, "mean_run_wall_time": sum(walls) / len(walls)}
        (out / "execution.json").write_text(json.dumps(execution, indent=2) + "\n")
        analysis.write_outputs(out, config, samples, records, execution)
    return Summary(out=out, runs=len(reqs), recorded=sum(r["run"] in records for r in reqs),
                   computed=ex.computed, interrupted=ex.interrupted, complete=complete,
                   wall_time=ex.wall_time, workers=ex.workers)


def _thrusters_fmu(config: Config, given: PathArg | None) -> Path | None:
    """The thruster FMU of a campaign that puts it in the loop (None otherwise)."""
    if not config.optional.uses_thrusters:
        return None
    return Path(given) if given else fmus.thrusters()


def rerun(out: PathArg, sample_id: int, controllers: Sequence[str] | None = None) -> list[Path]:
    """Reruns sample `sample_id` of the campaign in `out` through the fmpy master, recording
    the trajectory (with the thruster FMU, and the controller on the measured outputs, when the
    campaign had them): <out>/rerun/<id>-<controller>.csv and its `-error.png` figure. A run
    whose step is discarded (a capsize) is recorded up to its last good sample, the figure
    marks where it stopped and why, and it also gets `-trajectory.png` (marked the same way)
    and `-end.json` (results.end_record: the time, the FMU, its status and message). Prints
    its metrics (or where and why it stopped) next to the table's. Returns the files written.

    Raises
    ------
    ValueError
        `sample_id` not a sample of the campaign, or `controllers` naming an unknown controller.
    """
    from fmpy.fmi1 import FMICallException

    from .. import results
    from ..master import run_closed_loop
    out = Path(out)
    config = cfg.load(out / CONFIG_FILE)
    plant, ctrl = fmus.plant(), fmus.controller()
    thr = _thrusters_fmu(config, None)
    samples = smp.samples(config, plant)
    if isinstance(sample_id, bool) or not isinstance(sample_id, int) or not 0 <= sample_id < len(samples):
        raise ValueError(f"sample_id {sample_id!r}: the campaign has samples 0..{len(samples) - 1}")
    unknown = [c for c in controllers or () if c not in cfg.CONTROLLERS]
    if unknown:
        raise ValueError(f"controllers: {', '.join(map(repr, unknown))}: must be among "
                         f"{', '.join(cfg.CONTROLLERS)}")
    if (out / FMUS_FILE).is_file() and json.loads((out / FMUS_FILE).read_text()) != _fmu_digests(plant, ctrl, thr):
        print(f"warning: the FMUs in {plant.parent} are not the ones this campaign ran ({out / FMUS_FILE})")
    records = read_records(out / RUNS_FILE)
    d = out / "rerun"
    d.mkdir(exist_ok=True)
    written = []
    for c in controllers or config.controllers:
        req = smp.request(config, samples[sample_id], c, plant, ctrl, thr)
        rec = records.get(req["run"])
        table = (rec["outcome"] + ": " + str(rec["message"])) if rec else "not run"
        try:
            r = run_closed_loop(plant, ctrl, cfg.CONTROLLERS[c], t_end=req["t_end"], h=req["h"],
                                params={"plant": req["plant"], "controller": req["controller"]},
                                scenario=False, coupling=req["coupling"],
                                thrusters_fmu=thr, thruster_params=req.get("thrusters"),
                                measured=bool(req.get("measured")),
                                tau_applied=bool(req.get("tau_applied")))
        except FMICallException as e:
            # an Error or Fatal status: no trajectory to record (a discard returns one)
            print(f"sample {sample_id} {c.upper()}: {e} (campaign table: {table})")
            continue
        stem = d / f"{sample_id}-{c}"
        title = f"campaign sample {sample_id}, {c.upper()}"
        written.append(results.write_csv(stem.with_suffix(".csv"), r))
        results.fig_error(stem.with_name(f"{stem.name}-error.png"), r, title)
        written.append(stem.with_name(f"{stem.name}-error.png"))
        if r.ended is not None:
            # a run that stopped early: also its pose up to there, and when and why as JSON
            results.fig_trajectory(stem.with_name(f"{stem.name}-trajectory.png"), r, title)
            written.append(stem.with_name(f"{stem.name}-trajectory.png"))
            written.append(results.write_end(stem.with_name(f"{stem.name}-end.json"), r))
            print(f"sample {sample_id} {c.upper()}: stopped at t = {r.ended.time:.6g} s of {req['t_end']:g} s, "
                  f"{r.end_reason} (campaign table: {table})")
            continue
        was = rec["metrics"]["late_rms"] if rec and rec["metrics"] else None
        print(f"sample {sample_id} {c.upper()}: late RMS {[f'{x:.4e}' for x in r.metrics['late_rms']]}"
              f" (campaign table: {[f'{x:.4e}' for x in was] if was else rec['outcome'] if rec else 'not run'})")
    return written
