#!/usr/bin/env python3
"""Build closed_loop_container.fmu (plant + controller in fmpy's container FMU), or
with --thrusters closed_loop_thrusters_container.fmu (plant + controller +
thrusters: controller tau -> thrusters tau_cmd, thrusters tau -> plant tau), or with
--tau-applied closed_loop_tau_applied_container.fmu (the same + thrusters tau_alloc
-> controller tau_applied, the container parameter controller.tau_applied_wired = true).

Works around fmpy 0.3.32 writing FMI 2 connection types as "Real" where its container runtime
expects "Float64" (fmpy/container_fmu/__init__.py, write_configuration, connections loop): the
generated resources/container.json is patched inside the zip. Details and the coupling scheme
in python/uuvfmu/container.py, the connections in python/uuvfmu/wiring.py.

The FMUs: --fmu-dir, else $UUV_FMU_DIR, else target/fmu of the checkout containing the
current directory (python/uuvfmu/fmus.py); the first line printed names them with their GUIDs.
The output goes to --out, else the current directory (never into the FMU folder)."""
import argparse
import sys
from pathlib import Path

from uuvfmu import container, fmus


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mode", type=int, default=1, help="start value of controller mode (1 FTDSMC)")
    ap.add_argument("--thrusters", action="store_true",
                    help="the three-FMU loop: uuv_thrusters between the controller and the plant")
    ap.add_argument("--thruster-param", action="append", default=[], metavar="NAME=VALUE",
                    help="a parameter of the thruster FMU, exposed as the container parameter "
                         "thrusters.NAME with this start value (Real and Integer parameters, e.g. "
                         "tau_lag=0, thruster_failed=7); repeatable; implies --thrusters")
    ap.add_argument("--tau-applied", action="store_true",
                    help="also wire the thrusters' tau_alloc to the controller's tau_applied (the "
                         "container parameter controller.tau_applied_wired = true); implies --thrusters")
    ap.add_argument("--out", type=Path, default=None,
                    help="default: closed_loop_container.fmu in the current directory "
                         "(--thrusters: closed_loop_thrusters_container.fmu, "
                         "--tau-applied: closed_loop_tau_applied_container.fmu)")
    ap.add_argument("--fmu-dir", type=Path, default=None, metavar="DIR",
                    help="the FMI 2.0 .fmu files; default: $UUV_FMU_DIR, else target/fmu of the "
                         "checkout containing the current directory")
    a = ap.parse_args(argv)
    params = dict(kv.split("=", 1) for kv in a.thruster_param)
    thrusters = a.thrusters or bool(params) or a.tau_applied
    out = a.out or Path.cwd() / container.container_name(thrusters, a.tau_applied)
    try:
        plant, ctrl, thr = fmus.loop(a.fmu_dir, thrusters)
    except fmus.NotFoundError as e:
        print(f"build_container.py: {e}", file=sys.stderr)
        return 2
    print(fmus.describe([plant, ctrl] + ([thr] if thr else [])), flush=True)
    print(container.build_container(plant, ctrl, out, mode=a.mode, thrusters_fmu=thr,
                                    thruster_params=params, tau_applied=a.tau_applied))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
