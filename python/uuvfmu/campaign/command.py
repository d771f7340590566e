"""Run a robustness campaign: FTDSMC and PD on the same perturbed vehicles (Monte Carlo,
Latin hypercube), every run through the packaged FMUs, on Dask (a LocalCluster, or --scheduler).
The run table, figures and report.md go into the campaign folder --out (docs/CAMPAIGN.md). The
configuration is checked against the FMUs before anything is written; Ctrl-C stops cleanly and
--resume continues."""
# This module's docstring is `uuvfmu campaign --help`'s description: it says what the command
# does. `uuvfmu rerun`'s is RERUN_DESCRIPTION.
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import ConfigError, load_config, rerun, run_campaign
from . import config as cfg

RERUN_DESCRIPTION = ("Rerun one sample of a campaign through the fmpy master, recording its trajectory: "
                     "writes <campaign>/rerun/<id>-<controller>.csv and its error figure, and prints the "
                     "metrics next to the campaign table's.")
EPILOG = ("exit status: 0 done; 1 runs missing; 2 a configuration error (nothing written to --out); "
          "130 interrupted (the finished runs are kept: --resume continues)")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    """The options of `uuvfmu campaign`, and its exit statuses as the epilog."""
    ap.epilog = EPILOG
    ap.add_argument("--config", type=Path, help="the campaign's configuration (TOML), checked before anything "
                    "is written; default: the defaults (see --print-config)")
    ap.add_argument("--out", type=Path, default=Path("results/campaign"),
                    help="campaign folder (default: results/campaign under the current directory)")
    ap.add_argument("--resume", action="store_true",
                    help="continue the campaign in --out: finished runs are not recomputed")
    ap.add_argument("--scheduler", metavar="ADDRESS",
                    help="an existing Dask scheduler (e.g. tcp://10.0.0.5:8786); default: a "
                    "LocalCluster on this machine")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--samples", type=int, help="vehicles of the main stage (overrides the configuration's "
                    "`samples`)")
    ap.add_argument("--t-end", type=float, help="simulated time per run [s] (overrides the configuration's "
                    "`t_end`)")
    ap.add_argument("--master", choices=cfg.MASTERS, help="override the configuration's `master`")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument("--print-config", action="store_true",
                    help="print the configuration (defaults, or --config's) as TOML and exit")


def run(args: argparse.Namespace) -> int:
    """Runs `uuvfmu campaign`; returns its exit status (EPILOG)."""
    try:
        config = load_config(args.config) if args.config else None
        overrides = {k: v for k, v in (("samples", args.samples), ("t_end", args.t_end),
                                       ("master", args.master)) if v is not None}
        if overrides:
            config = (config or cfg.Config()).with_(**overrides)
        if args.print_config:
            print(cfg.to_toml(config or cfg.Config()), end="")
            return 0
        s = run_campaign(config, args.out, resume=args.resume, scheduler=args.scheduler,
                         workers=args.workers, progress=not args.no_progress, source=args.config)
    except (ConfigError, FileNotFoundError) as e:
        print(f"uuvfmu campaign: {e}", file=sys.stderr)
        return 2
    if s.interrupted or not s.complete:
        print(f"uuvfmu campaign: {'interrupted: ' if s.interrupted else ''}{s.recorded} of {s.runs} runs "
              f"recorded in {s.out / 'runs.jsonl'}; `uuvfmu campaign --out {s.out} --resume` continues",
              file=sys.stderr)
        return 130 if s.interrupted else 1
    print(f"campaign: {s.runs} runs ({s.computed} computed now, {s.workers} workers, {s.wall_time:.1f} s); "
          f"report: {s.out / 'report.md'}")
    return 0


def add_rerun_arguments(ap: argparse.ArgumentParser) -> None:
    """The arguments of `uuvfmu rerun`, and its description when the parser has none."""
    ap.description = ap.description or RERUN_DESCRIPTION
    ap.add_argument("campaign", type=Path, help="the campaign folder")
    ap.add_argument("sample_id", type=int, help="the sample's id (samples.csv, worst_cases.csv, report.md)")
    ap.add_argument("--controller", choices=tuple(cfg.CONTROLLERS), action="append",
                    help="only this controller (repeatable; default: the campaign's)")


def run_rerun(args: argparse.Namespace) -> int:
    """Runs `uuvfmu rerun`; returns its exit status (2: an error)."""
    try:
        for p in rerun(args.campaign, args.sample_id, args.controller):
            print(f"wrote {p}")
    except (ConfigError, FileNotFoundError, ValueError) as e:
        print(f"uuvfmu rerun: {e}", file=sys.stderr)
        return 2
    return 0
