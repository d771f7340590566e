#!/usr/bin/env python3
"""Write target/fmu/closed_loop.ssp (SSP 1.0: SystemStructure.ssd + resources/uuv_plant.fmu +
resources/uuv_controller.fmu) for the paper scenario; runs in fmpy.ssp and libcosim.
See python/uuvfmu/ssp.py for what each importer accepts."""
import argparse
from pathlib import Path

from uuvfmu import fmus, ssp


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mode", type=int, default=1, help="controller mode: 1 FTDSMC (default), 2 PD")
    ap.add_argument("--t-end", type=float, default=100.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--out", type=Path, default=None, help="default: target/fmu/closed_loop.ssp")
    a = ap.parse_args(argv)
    out = a.out or fmus.fmu_dir() / fmus.SSP
    p = ssp.build_ssp(fmus.plant(), fmus.controller(), out, mode=a.mode, t_end=a.t_end, h=a.step)
    print(p)


if __name__ == "__main__":
    main()
