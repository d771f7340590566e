"""The paper scenario (100 s, 1 ms) through the FMUs: FTDSMC (mode 1) and PD (mode 2) with the
fmpy master on the FMI 2.0 FMUs, the same two runs on the FMI 3.0 FMUs (fmpy FMU3Slave) compared
with them bit for bit, then the same FTDSMC loop through libcosim (SSP), fmpy.ssp (SSP) and
fmpy's container FMU, compared with the fmpy run. Writes under --out (default results/):
ftdsmc.csv, pd.csv, fig3_ftdsmc_trajectory.png, fig4_ftdsmc_error.png, fig5_pd_trajectory.png,
fig6_pd_error.png, control_effort.png, metrics.csv, comparison.csv (every host against the
FMI 2.0 fmpy run of its controller: max |d eta| per axis) and fmi3_vs_fmi2.csv (per controller and signal: bit
identical or not, max |difference|); and both controllers with the thruster FMU between them and
the plant, wired as docs/DEMO.md, "Failures" recommends (the thrusters' tau_alloc to the
controller's tau_applied), calm, in a 0.2 m/s current and with measurement noise: thrusters_ftdsmc.csv / .png,
thrusters_pd.csv / .png (commanded vs achieved force, thrusts, power), noise_error.png and
thrusters_metrics.csv; and the FTDSMC loop once more with the plant as FMI 2.0 Model Exchange
integrated by CVode, compared with the Co-Simulation (RK4) run: model_exchange.csv (per axis the
late RMS of both, their relative difference, max |d eta|)."""
from __future__ import annotations

import argparse
import csv
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from . import AXES, compare, container, fmus, results, ssp
from .master import Result, run_closed_loop
from .results import RunDifference
from .scenario import NAVIGATION_NOISE, Value

# A row of comparison.csv: (host, max |d eta| per axis, samples, wall time [s], status).
ComparisonRow = tuple[str, np.ndarray | list[float], int, float, str]


def progress(label: str) -> Callable[[float, float], None]:
    def cb(t: float, wall: float) -> None:
        print(f"  [{label}] t = {t:7.2f} s simulated, {wall:6.2f} s wall", flush=True)
    return cb


def run_fmi3(name: str, mode: int, ref: Result, t_end: float, h: float,
             every: float) -> tuple[ComparisonRow, RunDifference | None]:
    """The same run through the FMI 3.0 FMUs (fmpy FMU3Slave), compared with the FMI 2.0 run
    `ref` sample by sample. Returns the comparison.csv row and the RunDifference (None if the
    run failed)."""
    label = f"fmpy FMU3Slave (FMI 3.0): {name.upper()}"
    print(f"{name.upper()} (mode {mode}) through fmpy (FMI 3.0), {t_end:g} s at h = {h:g} s", flush=True)
    w0 = time.perf_counter()
    try:
        r3 = run_closed_loop(fmus.plant3(), fmus.controller3(), mode, t_end=t_end, h=h,
                             progress=progress(f"{name} fmi3"), progress_every=every)
    except Exception as e:  # report, keep going
        wall = time.perf_counter() - w0
        print(f"  {name} fmi3: failed: {type(e).__name__}: {e}", flush=True)
        return (label, [float("nan")] * 5, 0, wall, f"failed: {type(e).__name__}: {e}"), None
    wall = time.perf_counter() - w0
    d = results.run_difference(r3, ref)
    print(f"  {name} fmi3: {len(r3.t)} steps in {r3.wall_time:.2f} s wall; equals the FMI 2.0 run bit for bit: "
          f"{'yes' if d.all_bit_identical else 'NO'} (max |difference| {d.max_abs():.3e})", flush=True)
    return (label, d.max_abs_diff["eta"], d.samples, wall, "ok"), d


# The environments of the runs with thrusters: (name, plant parameters, measured). With
# measurement noise the controller gets the plant's *_meas outputs, and the metrics are those
# of the vehicle's true error.
ENVIRONMENTS: tuple[tuple[str, dict[str, Value], bool], ...] = (
    ("calm", {}, False),
    ("current 0.2 m/s north", {"current": [0.2, 0.0, 0.0]}, False),
    ("measurement noise", {**NAVIGATION_NOISE, "seed": 1}, True),
)


def run_thrusters(out: Path, t_end: float, h: float, every: float, calm: Mapping[str, Result],
                  direct: bool = False) -> None:
    """Both controllers, without and with the thruster FMU between them and the plant
    (controller -> uuv_thrusters -> plant, its defaults: BlueROV2 Heavy, T200 limits,
    prioritized allocation, 50 ms lag; the thrusters' tau_alloc wired to the controller's
    tau_applied, as docs/DEMO.md, "Failures" recommends), in each of ENVIRONMENTS, plus FTDSMC with thrusters without lag: the metrics
    (thrusters_metrics.csv), the commanded vs achieved force, the thrusts and the power of the
    calm runs (thrusters_<controller>.png), the true errors under noise (noise_error.png).
    `calm`: the runs without thrusters already made, by controller name. `direct`: the
    thrusters with direct allocation (`allocation` = 1) and tau_applied unwired instead, the
    actuation of earlier versions (its numbers are kept as a reference by the tests)."""
    rows: list[results.EnvironmentRow] = []
    noisy: list[tuple[str, Result]] = []
    for name, mode in (("ftdsmc", 1), ("pd", 2)):
        label = name.upper()
        variants: list[tuple[str, dict[str, Value], bool, bool, dict[str, Value]]] = [
            (env, params, measured, thrusters, {})
            for env, params, measured in ENVIRONMENTS for thrusters in (False, True)]
        if mode == 1:
            variants.insert(2, ("calm", {}, False, True, {"tau_lag": 0.0}))
        for env, params, measured, thrusters, thruster_params in variants:
            note = ", ".join(f"{k} = {v:g}" for k, v in thruster_params.items())
            if env == "calm" and not thrusters:
                r = calm[name]
            else:
                wired = (f"with the thrusters, direct allocation {note}" if direct
                         else f"with the thrusters and tau_applied {note}").strip()
                what = f"{label} (mode {mode}), {env}, " + (wired if thrusters else "no thrusters")
                print(f"{what}, through fmpy (FMI 2.0)", flush=True)
                r = run_closed_loop(fmus.plant(), fmus.controller(), mode, t_end=t_end, h=h,
                                    params={"plant": params}, measured=measured,
                                    progress=progress(f"{name} {env}"), progress_every=every,
                                    thrusters_fmu=fmus.thrusters() if thrusters else None,
                                    thruster_params={**thruster_params, **({"allocation": 1} if direct else {})},
                                    tau_applied=thrusters and not direct)
            rows.append((label, env, thrusters, note, r))
            if env == "calm" and thrusters and not thruster_params:
                results.write_csv(out / f"thrusters_{name}.csv", r)
                results.fig_thrusters(out / f"thrusters_{name}.png", r,
                                      f"{label} with the BlueROV2 Heavy thrusters: commanded vs achieved "
                                      f"force, thrusts, power")
            if measured and not thrusters:
                noisy.append((label, r))
    results.write_thruster_metrics(out / "thrusters_metrics.csv", rows)
    results.fig_errors(out / "noise_error.png",
                       [(f"{label}, true error", r.t, r.e_true, style)
                        for (label, r), style in zip(noisy, ("b-", "r-"))],
                       "With measurement noise (docs/MODEL.md): the vehicle's true tracking error")
    for label, env, thrusters, note, r in rows:
        m = results.thruster_metrics(r)
        extra = (f", max |thrust| {m['max_abs_thrust']:.1f} N, energy {m['energy']:.0f} J, "
                 f"min alpha {m['min_alpha']:.3f}") if thrusters else ""
        print(f"  {label:<6} {env:<22} {'thrusters ' + note if thrusters else 'no thrusters':<22} "
              f"worst late RMS {m['worst_late_rms']:.3e}{extra}")
    print()


# The Model Exchange run of the demo: fmpy's CVode at these tolerances (uuvfmu.exchange).
ME_SOLVER, ME_RTOL, ME_ATOL = "CVode", 1e-6, 1e-8


def run_model_exchange(out: Path, ref: Result, t_end: float, h: float, every: float) -> bool:
    """The FTDSMC loop with the plant as FMI 2.0 Model Exchange under CVode (the controller
    as Co-Simulation, the same protocol), compared with the Co-Simulation run `ref` (the
    plant's RK4): per axis the late RMS of both, their relative difference and max |d eta|,
    written to out/model_exchange.csv and printed. Returns whether the run reached t_end."""
    print(f"FTDSMC (mode 1) through fmpy with the plant as Model Exchange ({ME_SOLVER}, rtol = {ME_RTOL:g}, "
          f"atol = {ME_ATOL:g}), {t_end:g} s at h = {h:g} s", flush=True)
    w0 = time.perf_counter()
    status = "ok"
    try:
        r = run_closed_loop(fmus.plant(), fmus.controller(), 1, t_end=t_end, h=h,
                            progress=progress("ftdsmc ME"), progress_every=every,
                            plant_interface="ModelExchange", solver=ME_SOLVER, rtol=ME_RTOL, atol=ME_ATOL)
        if r.ended is not None:
            status = f"ended: {r.end_reason}"
    except Exception as e:  # report, keep going
        r, status = None, f"failed: {type(e).__name__}: {e}"
    wall = time.perf_counter() - w0
    a = ref.metrics["late_rms"]
    if r is not None and r.ended is None:
        b = r.metrics["late_rms"]
        d_eta = np.max(np.abs(r.eta - ref.eta), axis=0)
    else:
        b = d_eta = np.full(len(AXES), np.nan)
    rel = (b - a) / a
    with open(out / "model_exchange.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["axis", "late_rms_cosimulation_rk4", "late_rms_model_exchange", "relative_difference",
                    "max_abs_d_eta", "solver", "rtol", "atol", "wall_s", "status"])
        for i, ax in enumerate(AXES):
            w.writerow([ax, f"{a[i]:.6e}", f"{b[i]:.6e}", f"{rel[i]:.6e}", f"{d_eta[i]:.6e}", ME_SOLVER,
                        f"{ME_RTOL:g}", f"{ME_ATOL:g}", f"{wall:.2f}", status])
    print(f"  Model Exchange ({ME_SOLVER}) vs Co-Simulation (RK4), FTDSMC, {wall:.1f} s wall: {status}")
    print(f"  {'axis':<6} {'late RMS RK4':>14} {'late RMS ME':>14} {'rel. diff':>11} {'max |d eta|':>12}")
    for i, ax in enumerate(AXES):
        print(f"  {ax:<6} {a[i]:14.6e} {b[i]:14.6e} {rel[i]:11.3e} {d_eta[i]:12.3e}")
    print()
    return status == "ok"


def add_arguments(ap: argparse.ArgumentParser) -> None:
    """The demo's options (`uuvfmu demo --help`)."""
    ap.add_argument("--t-end", type=float, default=100.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--out", type=Path, default=Path("results"),
                    help="output folder (default: results/ under the current directory)")
    ap.add_argument("--skip-hosts", action="store_true",
                    help="no libcosim / fmpy.ssp / container runs (the fmpy master runs only)")
    ap.add_argument("--skip-fmi3", action="store_true", help="no FMI 3.0 runs")
    ap.add_argument("--skip-thrusters", action="store_true", help="no runs with the thruster FMU")
    ap.add_argument("--skip-model-exchange", action="store_true",
                    help="no run with the plant as Model Exchange (CVode)")


def run(a: argparse.Namespace) -> int:
    """Runs the demo with the options of [`add_arguments`]; 0 if every host ran."""
    out, h, t_end = a.out, a.step, a.t_end
    out.mkdir(parents=True, exist_ok=True)
    plant, ctrl = fmus.plant(), fmus.controller()
    every = min(10.0, t_end / 2) if t_end < 20 else 10.0

    runs: dict[str, Result] = {}
    comp_rows: list[ComparisonRow] = []                 # (host, max |d eta| per axis, samples, wall, status)
    fmi3_rows: list[tuple[str, RunDifference]] = []     # (controller, RunDifference)
    d: RunDifference | np.ndarray | list[float]         # a RunDifference, then a max |d eta| per axis
    for name, mode in (("ftdsmc", 1), ("pd", 2)):
        print(f"{name.upper()} (mode {mode}) through fmpy (FMI 2.0), {t_end:g} s at h = {h:g} s", flush=True)
        r = run_closed_loop(plant, ctrl, mode, t_end=t_end, h=h, progress=progress(name), progress_every=every)
        print(f"  {name}: {len(r.t)} steps in {r.wall_time:.2f} s wall", flush=True)
        results.write_csv(out / f"{name}.csv", r)
        runs[name] = r
        if not a.skip_fmi3:
            row, diff = run_fmi3(name, mode, r, t_end, h, every)
            comp_rows.append(row)
            if diff is not None:
                fmi3_rows.append((name.upper(), diff))

    f, p = runs["ftdsmc"], runs["pd"]
    results.fig_trajectory(out / "fig3_ftdsmc_trajectory.png", f, "FTDSMC: desired (blue) vs actual (red dashed)")
    results.fig_error(out / "fig4_ftdsmc_error.png", f, "FTDSMC tracking error e = eta - eta_d")
    results.fig_trajectory(out / "fig5_pd_trajectory.png", p, "PD: desired (blue) vs actual (red dashed)")
    results.fig_error(out / "fig6_pd_error.png", p, "PD tracking error e = eta - eta_d")
    results.fig_effort(out / "control_effort.png", [("FTDSMC", f, "b-"), ("PD", p, "r--")])
    rows = [("FTDSMC", f), ("PD", p)]
    results.write_metrics(out / "metrics.csv", rows)
    print()
    print(results.metrics_table(rows))
    print()

    me_ok = a.skip_model_exchange or run_model_exchange(out, f, t_end, h, every)

    if not a.skip_thrusters:
        run_thrusters(out, t_end, h, every, runs)

    if fmi3_rows:
        results.write_run_differences(out / "fmi3_vs_fmi2.csv", fmi3_rows)
        for label, d in fmi3_rows:
            verdict = "bit for bit equal" if d.all_bit_identical else "DIFFERENT"
            print(f"FMI 3.0 vs FMI 2.0, {label:<6}: {verdict} over {d.samples} samples "
                  f"(max |difference| {d.max_abs():.3e}; "
                  + ", ".join(f"{b} {'=' if d.bit_identical[b] else '!='}" for b in d.bit_identical) + ")")
        print()

    if not a.skip_hosts:
        ssp_path = out / "closed_loop.ssp"
        cont_path = out / "closed_loop_container.fmu"
        ssp.build_ssp(plant, ctrl, ssp_path, mode=1, t_end=t_end, h=h)
        container.build_container(plant, ctrl, cont_path, mode=1, t_end=t_end, h=h)
        hosts = (
            ("libcosim (SSP, parallel Jacobi)", lambda: compare.libcosim_eta(ssp_path, plant, t_end, h)),
            ("fmpy.ssp (SSP, Jacobi)", lambda: compare.fmpy_ssp_eta(ssp_path, plant, t_end, h)),
            ("fmpy container FMU", lambda: compare.container_eta(cont_path, plant, t_end, h)),
        )
        for label, fn in hosts:
            w0 = time.perf_counter()
            try:
                t, eta, _ = fn()
                d, n = results.max_abs_diff(f, h, t, eta)
                status = "ok"
            except Exception as e:  # report, keep going: the other hosts still say something
                d, n, status = [float("nan")] * 5, 0, f"failed: {type(e).__name__}: {e}"
            wall = time.perf_counter() - w0
            comp_rows.append((label, d, n, wall, status))
            print(f"{label:<34} max|eta - eta_fmpy| = " + " ".join(f"{x:.3e}" for x in d)
                  + f"  ({n} samples, {wall:.1f} s) {status}", flush=True)
    with open(out / "comparison.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["host", "samples", "wall_s", "status"] + [f"max_abs_d_eta_{ax}" for ax in AXES])
        for label, d, n, wall, status in comp_rows:
            w.writerow([label, n, f"{wall:.2f}", status] + [f"{x:.6e}" for x in d])
    print(f"\nresults in {out}")
    if any(r[4] != "ok" for r in comp_rows) or not me_ok:
        return 1
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """`uuvfmu demo` as a function."""
    ap = argparse.ArgumentParser(description=__doc__)
    add_arguments(ap)
    return run(ap.parse_args(argv))
