"""The `uuvfmu` command: `uuvfmu demo` runs the paper's closed loop through the packaged FMUs
and writes the figures and metrics (what `scripts/demo` runs)."""
from __future__ import annotations

import argparse
from collections.abc import Sequence

from . import demo


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="uuvfmu", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    d = sub.add_parser("demo", help="the paper scenario through the FMUs: figures, metrics",
                       description=demo.__doc__)
    demo.add_arguments(d)
    d.set_defaults(run=demo.run)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    return int(args.run(args))


if __name__ == "__main__":
    raise SystemExit(main())
