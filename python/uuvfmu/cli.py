"""The `uuvfmu` command: `uuvfmu demo` runs the paper's closed loop through the packaged FMUs
and writes the figures and metrics (what `scripts/demo` runs); `uuvfmu campaign` runs a
robustness campaign on Dask (what `scripts/campaign` runs); `uuvfmu rerun` reruns one of its
samples with the trajectory recorded; `uuvfmu linearize` linearizes the plant at an operating
point through its Model Exchange directional derivatives (A, B, C, D, eigenvalues); `uuvfmu
fmus --list` says where the FMUs and the worker program are found.

The FMUs come from --fmu-dir, else $UUV_FMU_DIR, else the target/fmu of the checkout that
contains the current directory, else those the installed wheel carries (the campaign's worker
program: $UUV_CAMPAIGN_WORKER, else that checkout's target/release or target/debug build, else
the wheel's); every command prints them (paths and GUIDs) on its first line."""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from . import demo, fmus, linearize
from .campaign import command as campaign


def parser() -> argparse.ArgumentParser:
    """The `uuvfmu` argument parser, with its subcommands.

    Returns
    -------
    argparse.ArgumentParser
        Each subcommand's namespace has `run` (its function) and `fmu_dir`.
    """
    ap = argparse.ArgumentParser(prog="uuvfmu", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--fmu-dir", type=Path, default=None, metavar="DIR",
                        help=f"the FMI 2.0 .fmu files (FMI 3.0 in DIR/{fmus.FMI3_SUBDIR}/); default: "
                             f"${fmus.FMU_DIR_ENV}, else target/fmu of the checkout containing the "
                             f"current directory")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    d = sub.add_parser("demo", parents=[common], help="the paper scenario through the FMUs: figures, metrics",
                       description=demo.__doc__)
    demo.add_arguments(d)
    d.set_defaults(run=demo.run, uses=_demo_uses)
    c = sub.add_parser("campaign", parents=[common], help="a robustness campaign through the FMUs on Dask",
                       description=campaign.__doc__)
    campaign.add_arguments(c)
    c.set_defaults(run=campaign.run, uses=_campaign_uses)
    r = sub.add_parser("rerun", parents=[common],
                       help="rerun one sample of a campaign, recording its trajectory")
    campaign.add_rerun_arguments(r)
    r.set_defaults(run=campaign.run_rerun, uses=_rerun_uses)
    lz = sub.add_parser("linearize", parents=[common],
                        help="the plant linearized at an operating point (directional derivatives)",
                        description=linearize.__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    linearize.add_arguments(lz)
    lz.set_defaults(run=linearize.run, uses=_linearize_uses)
    f = sub.add_parser("fmus", parents=[common], help="where the FMUs and the worker program are found",
                       description="Prints the FMU folder the lookup rule chooses (and which step chose "
                                   "it), each FMU of both FMI versions with its GUID, and the campaign's "
                                   "worker program.")
    f.add_argument("--list", action="store_true", help="list them (the default)")
    f.set_defaults(run=_list_fmus, uses=lambda a: None)
    return ap


def _list_fmus(a: argparse.Namespace) -> int:
    print(fmus.listing(), end="")
    return 0


# What each command uses: the FMUs (names in the FMU folder) and whether the worker program.
Uses = tuple[list[str], bool]


def _demo_uses(a: argparse.Namespace) -> Uses:
    names = [fmus.PLANT, fmus.CONTROLLER]
    if not a.skip_thrusters:
        names.append(fmus.THRUSTERS)
    if not a.skip_fmi3:
        names += [f"{fmus.FMI3_SUBDIR}/{fmus.PLANT}", f"{fmus.FMI3_SUBDIR}/{fmus.CONTROLLER}"]
    return names, False


def _linearize_uses(a: argparse.Namespace) -> Uses | None:
    return None if a.plant is not None else ([fmus.PLANT], False)   # --plant: the command names it


def _config_uses(config: object | None) -> Uses:
    """The FMI 2.0 plant and controller, the thrusters and the worker as `config` needs them."""
    from .campaign import config as cfg
    c = config if isinstance(config, cfg.Config) else cfg.Config()
    names = [fmus.PLANT, fmus.CONTROLLER] + ([fmus.THRUSTERS] if c.optional.uses_thrusters else [])
    return names, c.master == "rust"


def _campaign_uses(a: argparse.Namespace) -> Uses | None:
    if a.print_config:
        return None                      # prints TOML only: no FMUs
    from .campaign import CONFIG_FILE, load_config
    from .campaign import config as cfg
    try:
        if a.config:
            config = load_config(a.config)
        elif a.resume and (a.out / CONFIG_FILE).is_file():
            config = cfg.load(a.out / CONFIG_FILE)
        else:
            config = cfg.Config()
        if a.master is not None:
            config = config.with_(master=a.master)
    except Exception:                    # the command itself reports a bad configuration
        config = None
    return _config_uses(config)


def _rerun_uses(a: argparse.Namespace) -> Uses:
    from .campaign import CONFIG_FILE
    from .campaign import config as cfg
    try:
        config = cfg.load(a.campaign / CONFIG_FILE)
    except Exception:                    # the command itself reports a missing campaign
        config = None
    names, _ = _config_uses(config)
    return names, False                  # rerun runs the fmpy master


def fmu_line(names: Sequence[str], worker: bool = False) -> str:
    """The first line of every command: the FMUs `names` found by the lookup rule, and the
    worker program when `worker`.

    Parameters
    ----------
    names : sequence of str
        FMU files relative to the FMU folder (e.g. "uuv_plant.fmu", "fmi3/uuv_plant.fmu").
    worker : bool
        Whether to name the campaign's worker program too.

    Returns
    -------
    str
        The line of `uuvfmu.fmus.describe`.

    Raises
    ------
    uuvfmu.fmus.NotFoundError
        When an FMU (or the worker) is not found.
    """
    return fmus.describe([fmus.require(n) for n in names],
                         fmus.locate_worker().path if worker else None)


def main(argv: Sequence[str] | None = None) -> int:
    """Runs `uuvfmu` with the arguments `argv` (None: the command line).

    Parameters
    ----------
    argv : sequence of str or None
        The arguments after the program name.

    Returns
    -------
    int
        The exit status: 0 on success, 2 when an FMU or the worker program is not found.
    """
    args = parser().parse_args(argv)
    fmus.set_fmu_dir(args.fmu_dir)
    try:
        uses = args.uses(args)
        if uses is not None:
            print(fmu_line(*uses), flush=True)
        return int(args.run(args))
    except fmus.NotFoundError as e:
        print(f"uuvfmu {args.command}: {e}", file=sys.stderr)
        return 2
    finally:
        fmus.set_fmu_dir(None)


if __name__ == "__main__":
    raise SystemExit(main())
