#!/usr/bin/env python3
"""Write closed_loop.ssp (SSP 1.0: SystemStructure.ssd + resources/uuv_plant.fmu +
resources/uuv_controller.fmu) for the paper scenario, or with --thrusters
closed_loop_thrusters.ssp (+ resources/uuv_thrusters.fmu: controller tau ->
thrusters tau_cmd, thrusters tau -> plant tau), or with --tau-applied
closed_loop_tau_applied.ssp (the same + thrusters tau_alloc -> controller
tau_applied, the controller's tau_applied_wired = true); all run in fmpy.ssp and libcosim.
See python/uuvfmu/ssp.py for what each importer accepts, python/uuvfmu/wiring.py for the
connections.

The FMUs: --fmu-dir, else $UUV_FMU_DIR, else target/fmu of the checkout containing the
current directory (python/uuvfmu/fmus.py); the first line printed names them with their GUIDs.
The output goes to --out, else the current directory (never into the FMU folder)."""
import argparse
import sys
from pathlib import Path

from uuvfmu import fmus, ssp


def main(argv: list[str] | None = None) -> int:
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
                    help="default: closed_loop.ssp in the current directory (--thrusters: "
                         "closed_loop_thrusters.ssp, --tau-applied: closed_loop_tau_applied.ssp)")
    ap.add_argument("--fmu-dir", type=Path, default=None, metavar="DIR",
                    help="the FMI 2.0 .fmu files; default: $UUV_FMU_DIR, else target/fmu of the "
                         "checkout containing the current directory")
    a = ap.parse_args(argv)
    params = dict(kv.split("=", 1) for kv in a.thruster_param)
    thrusters = a.thrusters or bool(params) or a.tau_applied
    out = a.out or Path.cwd() / ssp.ssp_name(thrusters, a.tau_applied)
    try:
        plant, ctrl, thr = fmus.loop(a.fmu_dir, thrusters)
    except fmus.NotFoundError as e:
        print(f"build_ssp.py: {e}", file=sys.stderr)
        return 2
    print(fmus.describe([plant, ctrl] + ([thr] if thr else [])), flush=True)
    print(ssp.build_ssp(plant, ctrl, out, mode=a.mode, t_end=a.t_end, h=a.step, thrusters_fmu=thr,
                        thruster_params=params, tau_applied=a.tau_applied))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
