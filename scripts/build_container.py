#!/usr/bin/env python3
"""Build target/fmu/closed_loop_container.fmu (plant + controller in fmpy's container FMU), or
with --thrusters target/fmu/closed_loop_thrusters_container.fmu (plant + controller +
thrusters: controller tau -> thrusters tau_cmd, thrusters tau -> plant tau), or with
--tau-applied target/fmu/closed_loop_tau_applied_container.fmu (the same + thrusters tau_alloc
-> controller tau_applied, the container parameter controller.tau_applied_wired = true).

Works around fmpy 0.3.32 writing FMI 2 connection types as "Real" where its container runtime
expects "Float64" (fmpy/container_fmu/__init__.py, write_configuration, connections loop): the
generated resources/container.json is patched inside the zip. Details and the coupling scheme
in python/uuvfmu/container.py, the connections in python/uuvfmu/wiring.py."""
import argparse
from pathlib import Path

from uuvfmu import container, fmus


def main(argv=None):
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
                    help="default: target/fmu/closed_loop_container.fmu "
                         "(--thrusters: closed_loop_thrusters_container.fmu, "
                         "--tau-applied: closed_loop_tau_applied_container.fmu)")
    a = ap.parse_args(argv)
    params = dict(kv.split("=", 1) for kv in a.thruster_param)
    thrusters = a.thrusters or bool(params) or a.tau_applied
    out = a.out or fmus.fmu_dir() / container.container_name(thrusters, a.tau_applied)
    print(container.build_container(fmus.plant(), fmus.controller(), out, mode=a.mode,
                                    thrusters_fmu=fmus.thrusters() if thrusters else None,
                                    thruster_params=params, tau_applied=a.tau_applied))


if __name__ == "__main__":
    main()
