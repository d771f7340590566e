#!/usr/bin/env python3
"""Write target/fmu/closed_loop.ssp (SSP 1.0: SystemStructure.ssd + resources/uuv_plant.fmu +
resources/uuv_controller.fmu) for the paper scenario, or with --thrusters
target/fmu/closed_loop_thrusters.ssp (+ resources/uuv_thrusters.fmu: controller tau ->
thrusters tau_cmd, thrusters tau -> plant tau), or with --tau-applied
target/fmu/closed_loop_tau_applied.ssp (the same + thrusters tau_alloc -> controller
tau_applied, the controller's tau_applied_wired = true); all run in fmpy.ssp and libcosim.
See python/uuvfmu/ssp.py for what each importer accepts, python/uuvfmu/wiring.py for the
connections."""
import argparse
from pathlib import Path

from uuvfmu import fmus, ssp


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mode", type=int, default=1, help="controller mode: 1 FTDSMC (default), 2 PD")
    ap.add_argument("--t-end", type=float, default=100.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--thrusters", action="store_true",
                    help="the three-FMU loop: uuv_thrusters between the controller and the plant")
    ap.add_argument("--thruster-param", action="append", default=[], metavar="NAME=VALUE",
                    help="a parameter of the thruster FMU (e.g. tau_lag=0, thruster_failed=7, "
                         "forward_max[1]=40); repeatable; implies --thrusters")
    ap.add_argument("--tau-applied", action="store_true",
                    help="also wire the thrusters' tau_alloc to the controller's tau_applied (and set "
                         "its tau_applied_wired = true); implies --thrusters")
    ap.add_argument("--out", type=Path, default=None,
                    help="default: target/fmu/closed_loop.ssp (--thrusters: closed_loop_thrusters.ssp, "
                         "--tau-applied: closed_loop_tau_applied.ssp)")
    a = ap.parse_args(argv)
    params = dict(kv.split("=", 1) for kv in a.thruster_param)
    thrusters = a.thrusters or bool(params) or a.tau_applied
    out = a.out or fmus.fmu_dir() / ssp.ssp_name(thrusters, a.tau_applied)
    p = ssp.build_ssp(fmus.plant(), fmus.controller(), out, mode=a.mode, t_end=a.t_end, h=a.step,
                      thrusters_fmu=fmus.thrusters() if thrusters else None, thruster_params=params,
                      tau_applied=a.tau_applied)
    print(p)


if __name__ == "__main__":
    main()
