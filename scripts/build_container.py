#!/usr/bin/env python3
"""Build target/fmu/closed_loop_container.fmu (plant + controller in fmpy's container FMU).

Works around fmpy 0.3.32 writing FMI 2 connection types as "Real" where its container runtime
expects "Float64" (fmpy/container_fmu/__init__.py, write_configuration, connections loop): the
generated resources/container.json is patched inside the zip. Details and the coupling scheme
in python/uuvfmu/container.py."""
import argparse
from pathlib import Path

from uuvfmu import container, fmus


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mode", type=int, default=1, help="start value of controller mode (1 FTDSMC)")
    ap.add_argument("--out", type=Path, default=None, help="default: target/fmu/closed_loop_container.fmu")
    a = ap.parse_args(argv)
    out = a.out or fmus.fmu_dir() / fmus.CONTAINER
    print(container.build_container(fmus.plant(), fmus.controller(), out, mode=a.mode))


if __name__ == "__main__":
    main()
