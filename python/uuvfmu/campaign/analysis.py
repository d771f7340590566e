"""A finished campaign's tables, statistics, figures and report (docs/CAMPAIGN.md, "Outputs").

  runs.parquet, runs.csv   one row per run: sample id, stage, size, seed, the sampled
                           parameters, controller, outcome, message, steps, the metrics per
                           axis, worst_late_rms, success (sorted by sample id, controller)
  worst_cases.csv          per controller the 10 worst main-stage runs (discarded and failed
                           first, then by worst_late_rms), with their parameters
  robustness.csv           per controller and size: runs, successes, P(success), its 95 %
                           Clopper-Pearson interval
  failed_thrusters.csv     (with the failed-thruster axis) per controller and failed thruster
                           (0 = none) over the main stage: runs, outcomes, P(success), interval
  ecdf.png, drivers.png, robustness.png, report.md
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from .. import AXES
from .config import Config
from .execute import THRUSTER_METRICS, Record, flat
from .samples import CATEGORICAL, Sample, run_id

Row = dict[str, Any]


def rows(config: Config, samples: Sequence[Sample], records: dict[str, Record]) -> list[Row]:
    """The per-run table, one row per (sample, controller) in that order."""
    out: list[Row] = []
    thrusters = config.optional.uses_thrusters
    for s in samples:
        for ctrl in config.controllers:
            r = records[run_id(s.id, ctrl)]
            row: Row = {"sample_id": s.id, "stage": s.stage, "size": s.size, "seed": s.seed,
                        **s.values, "controller": ctrl, "outcome": r["outcome"],
                        "message": r["message"] or "", "steps": r["steps"] if r["steps"] is not None else -1}
            row.update(flat(r, thrusters))
            row["success"] = bool(r["outcome"] == "ok" and all(
                row[f"late_rms_{ax}"] < config.bound for ax in AXES))
            out.append(row)
    return out


def write_tables(out: Path, table: list[Row]) -> None:
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq
    t = pa.Table.from_pylist(table)
    pq.write_table(t, out / "runs.parquet")
    pacsv.write_csv(t, out / "runs.csv")


def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """The exact (Clopper-Pearson) interval of a binomial proportion k / n."""
    from scipy.stats import beta
    if n == 0:
        return math.nan, math.nan
    a = (1 - level) / 2
    lo = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a, k + 1, n - k))
    return lo, hi


class SuccessShare:
    """What a success proportion has (the dataclasses below): successes of runs, the 95 %
    Clopper-Pearson interval [low, high], and the estimate p (NaN without runs)."""
    runs: int
    successes: int
    low: float
    high: float

    @property
    def p(self) -> float:
        return self.successes / self.runs if self.runs else math.nan


@dataclass(frozen=True)
class Proportion(SuccessShare):
    controller: str
    size: float
    runs: int
    successes: int
    low: float
    high: float


def proportion(table: Sequence[Row], controller: str, stage: str, size: float) -> Proportion:
    sel = [r for r in table if r["controller"] == controller and r["stage"] == stage and r["size"] == size]
    k = sum(r["success"] for r in sel)
    lo, hi = clopper_pearson(k, len(sel))
    return Proportion(controller, size, len(sel), k, lo, hi)


def robustness(config: Config, table: Sequence[Row]) -> list[Proportion]:
    """The robustness curve's points, per controller and size (none when `curve.samples` = 0)."""
    if not config.curve.samples:
        return []
    return [proportion(table, c, "curve", s) for c in config.controllers for s in config.curve.sizes]


def breaking_point(curve: Sequence[Proportion], controller: str, level: float = 0.95) -> float | None:
    """The smallest size whose estimated success probability is below `level` (None: none)."""
    for pr in sorted((p for p in curve if p.controller == controller), key=lambda p: p.size):
        if pr.p < level:
            return pr.size
    return None


def parameter_names(samples: Sequence[Sample]) -> list[str]:
    return list(samples[0].values) if samples else []


def driver_names(params: Sequence[str]) -> list[str]:
    """The sampled values the drivers rank: every one but the categorical (thruster_failed,
    which the report breaks down instead: `by_failed_thruster`)."""
    return [p for p in params if p not in CATEGORICAL]


def _badness(sel: Sequence[Row]) -> np.ndarray:
    """log10 of the worst-axis late RMS; a run that did not end OK counts as 10x the worst."""
    y = np.array([r["worst_late_rms"] if r["outcome"] == "ok" else math.nan for r in sel])
    worst = np.nanmax(y) if np.isfinite(y).any() else 1.0
    return np.log10(np.where(np.isfinite(y), y, 10 * worst))


def _driver_inputs(sel: Sequence[Row], params: Sequence[str]) -> dict[str, np.ndarray]:
    x = {p: np.array([r[p] for r in sel], dtype=float) for p in driver_names(params)}
    if "W" in x and "B" in x:
        # the net weight: what a controller without integral action must hold in heave
        x["W - B"] = x["W"] - x["B"]
    if "current_speed" in x and "current_heading" in x:
        # the current's north and east components (the plant's current[1], current[2])
        x["current[1]"] = x["current_speed"] * np.cos(x["current_heading"])
        x["current[2]"] = x["current_speed"] * np.sin(x["current_heading"])
    return x


def first_order_index(x: np.ndarray, y: np.ndarray, bins: int = 20) -> float:
    """The first-order Sobol index Var(E[y | x]) / Var(y), estimated from the given samples by
    binning x into `bins` equal-count bins (Plischke's given-data estimator; it sees effects
    that are not monotone, which a rank correlation misses; bias about bins / len(x))."""
    if len(x) < 2 * bins or np.ptp(x) == 0 or np.var(y) == 0:
        return 0.0
    order = np.argsort(x, kind="stable")
    parts = np.array_split(y[order], bins)
    mean = y.mean()
    return float(sum(len(p) * (p.mean() - mean) ** 2 for p in parts) / (len(y) * np.var(y)))


@dataclass(frozen=True)
class Driver:
    name: str
    sobol: float        # first-order index of log10(worst-axis late RMS)
    spearman: float     # rank correlation (sign: larger values give worse tracking when > 0)


def drivers(table: Sequence[Row], params: Sequence[str], controller: str) -> list[Driver]:
    """How much each sampled parameter (and the net weight W - B) explains of the worst-axis
    late RMS over the main stage, largest first-order index first."""
    from scipy.stats import spearmanr
    sel = [r for r in table if r["controller"] == controller and r["stage"] == "main"]
    if len(sel) < 3:
        return []
    y = _badness(sel)
    out = []
    for name, x in _driver_inputs(sel, params).items():
        rho = 0.0 if np.ptp(x) == 0 or np.ptp(y) == 0 else float(spearmanr(x, y).statistic)
        out.append(Driver(name, first_order_index(x, y), rho))
    return sorted(out, key=lambda d: (-d.sobol, d.name))


@dataclass(frozen=True)
class FailedThruster(SuccessShare):
    controller: str
    thruster: int         # 0 = none failed
    runs: int
    ok: int
    discarded: int
    failed: int
    successes: int
    low: float
    high: float


def by_failed_thruster(config: Config, table: Sequence[Row]) -> list[FailedThruster]:
    """Per controller and failed thruster (0 = none; the sampled categories only), over the
    main stage: the outcomes and P(success) with its 95 % Clopper-Pearson interval."""
    if not config.optional.failed_thruster:
        return []
    out = []
    cats = sorted({0, *config.optional.failed_thruster} if config.optional.failure_probability < 1
                  else set(config.optional.failed_thruster))
    for c in config.controllers:
        for k in cats:
            sel = [r for r in table if r["controller"] == c and r["stage"] == "main"
                   and int(r["thruster_failed"]) == k]
            n = {o: sum(r["outcome"] == o for r in sel) for o in ("ok", "discarded", "failed")}
            succ = sum(r["success"] for r in sel)
            lo, hi = clopper_pearson(succ, len(sel))
            out.append(FailedThruster(c, k, len(sel), n["ok"], n["discarded"], n["failed"], succ, lo, hi))
    return out


def worst_cases(table: Sequence[Row], controller: str, n: int = 10) -> list[Row]:
    sel = [r for r in table if r["controller"] == controller and r["stage"] == "main"]
    order = {"failed": 0, "discarded": 1, "ok": 2}
    return sorted(sel, key=lambda r: (order[r["outcome"]], -(r["worst_late_rms"] if r["outcome"] == "ok" else 0),
                                      r["sample_id"]))[:n]


# ------------------------------------------------------------------------------------ figures

def _plt() -> ModuleType:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


COLORS = {"ftdsmc": "tab:blue", "pd": "tab:orange"}


def fig_ecdf(path: Path, config: Config, table: Sequence[Row]) -> None:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for c in config.controllers:
        sel = [r for r in table if r["controller"] == c and r["stage"] == "main"]
        y = np.sort([r["worst_late_rms"] if r["outcome"] == "ok" else math.inf for r in sel])
        if len(y) == 0:
            continue
        finite = y[np.isfinite(y)]
        frac = np.arange(1, len(finite) + 1) / len(y)
        ax.step(finite, frac, where="post", color=COLORS.get(c), label=f"{c.upper()} ({len(y)} runs)")
    ax.axvline(config.bound, color="k", ls="--", lw=1, label=f"bound {config.bound:g}")
    ax.set_xscale("log")
    ax.set_xlabel("worst-axis late RMS of e (t >= t_end / 2)")
    ax.set_ylabel("fraction of runs at or below")
    ax.set_ylim(0, 1.02)
    ax.set_title(f"ECDF over {config.samples} perturbed vehicles (size {config.perturbation.size:g})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig_drivers(path: Path, config: Config, table: Sequence[Row], params: Sequence[str], top: int = 12) -> None:
    plt = _plt()
    fig, axes = plt.subplots(1, len(config.controllers), figsize=(5.2 * len(config.controllers), 4.8),
                             squeeze=False)
    for ax, c in zip(axes[0], config.controllers):
        d = drivers(table, params, c)[:top][::-1]
        ax.barh([x.name for x in d], [x.sobol for x in d], color=COLORS.get(c))
        for i, x in enumerate(d):
            ax.text(x.sobol + 0.01, i, f"rho {x.spearman:+.2f}", va="center", fontsize=8)
        ax.set_xlim(0, 1.15)
        ax.set_xlabel("first-order Sobol index of log10(worst-axis late RMS)")
        ax.set_title(f"{c.upper()}: what drives the worst cases")
        ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig_robustness(path: Path, config: Config, curve: Sequence[Proportion]) -> None:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for c in config.controllers:
        pts = sorted((p for p in curve if p.controller == c), key=lambda p: p.size)
        if not pts:
            continue
        x = np.array([100 * p.size for p in pts])
        y = np.array([p.p for p in pts])
        lo = np.array([p.low for p in pts])
        hi = np.array([p.high for p in pts])
        ax.plot(x, y, "o-", color=COLORS.get(c), label=f"{c.upper()}")
        ax.fill_between(x, lo, hi, color=COLORS.get(c), alpha=0.2)
    ax.set_xlabel("perturbation size p of every vehicle parameter [%]")
    ax.set_ylabel(f"P(late RMS < {config.bound:g} on every axis)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(f"Robustness curve ({config.curve.samples} vehicles per size, 95 % Clopper-Pearson)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ------------------------------------------------------------------------------------- report

def _fmt_p(p: SuccessShare) -> str:
    if not p.runs:
        return "-"
    return f"{p.successes}/{p.runs} = {p.p:.3f} [{p.low:.3f}, {p.high:.3f}]"


def _fmt_e(x: float) -> str:
    """A late RMS, or "-" where there is none (NaN: no run ended OK)."""
    return "-" if math.isnan(x) else f"{x:.3e}"


def _cell(x: float) -> str:
    """A CSV cell: the number, or empty where there is none (a proportion of no runs)."""
    return "" if math.isnan(x) else f"{x:.6f}"


def _breaking_point_text(config: Config, curve: Sequence[Proportion], controller: str) -> str:
    if not any(p.controller == controller for p in curve):
        return "-"
    bp = breaking_point(curve, controller)
    return f"none up to {max(config.curve.sizes):.0%}" if bp is None else f"{bp:.0%}"


def headline(config: Config, table: Sequence[Row], curve: Sequence[Proportion]) -> str:
    """The headline table (Markdown): per controller, the main stage's outcomes and success
    probability, the median and worst late RMS, the breaking point."""
    lines = ["| controller | runs | ok | discarded | failed | P(success) [95 % CI] | median worst-axis late RMS | "
             "max worst-axis late RMS | breaking point |",
             "|---|---|---|---|---|---|---|---|---|"]
    for c in config.controllers:
        sel = [r for r in table if r["controller"] == c and r["stage"] == "main"]
        ok = [r["worst_late_rms"] for r in sel if r["outcome"] == "ok"]
        n = {o: sum(r["outcome"] == o for r in sel) for o in ("ok", "discarded", "failed")}
        lines.append(
            f"| {c.upper()} | {len(sel)} | {n['ok']} | {n['discarded']} | {n['failed']} | "
            f"{_fmt_p(proportion(table, c, 'main', config.perturbation.size))} | "
            f"{_fmt_e(float(np.median(ok)) if ok else math.nan)} | {_fmt_e(max(ok) if ok else math.nan)} | "
            f"{_breaking_point_text(config, curve, c)} |")
    return "\n".join(lines)


def _optional_text(config: Config) -> str:
    """The optional axes that are on, in words ("" when none)."""
    o = config.optional
    parts = []
    if o.h:
        parts.append(f"communication step one of {list(o.h)} s")
    if o.saturation:
        parts.append(f"saturation at {list(o.saturation)} x tau_max_base")
    if o.delay:
        parts.append("a one-step coupling delay on half of the samples")
    c = o.current
    if c.speed:
        parts.append(f"a current of {list(c.speed)} m/s towards a heading in "
                     f"[{c.heading[0]:.3g}, {c.heading[1]:.3g}] rad")
    if c.down:
        parts.append(f"a vertical current in {list(c.down)} m/s")
    if c.gm_std:
        parts.append(f"a Gauss-Markov current of std {list(c.gm_std)} m/s north and east "
                     f"(time constant {c.gm_time_constant:g} s)")
    if o.noise.scale:
        parts.append(f"measurement noise at {list(o.noise.scale)} x the base specification (the controller "
                     f"gets the plant's measured outputs; the metrics are of the true error)")
    if o.failed_thruster:
        parts.append(f"the thruster FMU with one of thrusters {list(o.failed_thruster)} failed on "
                     f"{o.failure_probability:.0%} of the samples")
    elif o.thrusters:
        parts.append("the thruster FMU between the controller and the plant")
    return ("Optional axes: " + "; ".join(parts) + ".") if parts else ""


def failed_thruster_table(rows: Sequence[FailedThruster]) -> list[str]:
    lines = ["| controller | failed thruster | runs | ok | discarded | failed | P(success) [95 % CI] |",
             "|---|---|---|---|---|---|---|"]
    for f in rows:
        p = _fmt_p(f)
        lines.append(f"| {f.controller.upper()} | {f.thruster or 'none'} | {f.runs} | {f.ok} | {f.discarded} | "
                     f"{f.failed} | {p} |")
    return lines


def report(config: Config, table: Sequence[Row], params: Sequence[str], curve: Sequence[Proportion],
           execution: dict[str, Any]) -> str:
    n_main = sum(r["stage"] == "main" for r in table) // max(1, len(config.controllers))
    optional = _optional_text(config)
    md = [f"# Robustness campaign: {', '.join(c.upper() for c in config.controllers)}", "",
          f"{n_main} perturbed vehicles (every vehicle parameter within +-{config.perturbation.size:.0%} of "
          f"the controller's nominal BlueROV2 Heavy model; disturbance scale in "
          f"{list(config.perturbation.disturbance_scale)}, phase in "
          f"[{config.perturbation.disturbance_phase[0]:.3g}, {config.perturbation.disturbance_phase[1]:.3g}] s; "
          f"initial position within +-{config.perturbation.position} m, attitude within "
          f"+-{config.perturbation.attitude} rad), {config.t_end:g} s at h = {config.h:g} s, seed {config.seed}. "
          f"Success: late RMS of e (t >= t_end / 2) below {config.bound:g} on every axis.", "",
          *([optional, ""] if optional else []),
          "## Headline", "", headline(config, table, curve), "",
          "The breaking point is the smallest perturbation size of the robustness curve whose "
          "estimated success probability is below 95 %.", "",
          *(["![ECDF](ecdf.png)", ""] if n_main else []),
          "## Robustness curve", ""]
    if curve:
        md += ["| controller | size | P(success) [95 % CI] |", "|---|---|---|",
               *(f"| {p.controller.upper()} | {p.size:.0%} | {_fmt_p(p)} |" for p in curve),
               "", "![robustness](robustness.png)", ""]
    else:
        md += ["Not run (`curve.samples = 0`).", ""]
    md += ["## What drives the worst cases", "",
           "Per sampled parameter (and the net weight W - B; with a current, its north and east components "
           "current[1], current[2]; not the failed thruster, a category): the share of the variance of "
           "log10(worst-axis late RMS) it explains alone (first-order Sobol index, given-data "
           "estimator over the main stage; runs that did not end OK count as 10x the worst), and "
           "the Spearman rank correlation (its sign: > 0, larger values track worse).", ""]
    for c in config.controllers:
        d = drivers(table, params, c)[:5]
        md.append(f"- {c.upper()}: " + (", ".join(f"`{x.name}` S1 = {x.sobol:.2f} (rho {x.spearman:+.2f})"
                                                 for x in d) or "none (fewer than 3 main-stage runs)"))
    md += ["", *(["![drivers](drivers.png)", ""] if n_main else [])]
    failed = by_failed_thruster(config, table)
    if failed:
        md += ["## Failed thrusters", "",
               "The failed thruster is a category, not a quantity: not among the drivers above. Per "
               "thruster (none: no failure), over the main stage:", "", *failed_thruster_table(failed), ""]
    md += ["## Worst cases", "",
           "Rerun one with `uuvfmu rerun <this folder> <sample_id>` (trajectory CSV and figures).", ""]
    for c in config.controllers:
        md += [f"### {c.upper()}", "", "| sample_id | outcome | worst-axis late RMS | message |", "|---|---|---|---|"]
        for r in worst_cases(table, c):
            msg = (r["message"][:90] + "...") if len(r["message"]) > 90 else r["message"]
            md.append(f"| {r['sample_id']} | {r['outcome']} | {_fmt_e(r['worst_late_rms'])} | {msg} |")
        md.append("")
    md += ["## Execution", "",
           f"{execution.get('runs', 0)} runs with the {config.master} master on {execution.get('workers', 0)} Dask "
           f"workers in {execution.get('wall_time', 0.0):.1f} s of this invocation "
           f"({execution.get('computed', 0)} computed by it)."]
    return "\n".join(md) + "\n"


def write_outputs(out: Path, config: Config, samples: Sequence[Sample], records: dict[str, Record],
                  execution: dict[str, Any]) -> list[Row]:
    import csv
    table = rows(config, samples, records)
    write_tables(out, table)
    params = parameter_names(samples)
    curve = robustness(config, table)
    with open(out / "robustness.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", "size", "runs", "successes", "p_success", "ci_low", "ci_high"])
        for p in curve:
            w.writerow([p.controller, p.size, p.runs, p.successes, _cell(p.p), _cell(p.low), _cell(p.high)])
    failed = by_failed_thruster(config, table)
    if failed:
        with open(out / "failed_thrusters.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "thruster_failed", "runs", "ok", "discarded", "failed", "successes",
                        "p_success", "ci_low", "ci_high"])
            for ft in failed:
                w.writerow([ft.controller, ft.thruster, ft.runs, ft.ok, ft.discarded, ft.failed, ft.successes,
                            _cell(ft.p), _cell(ft.low), _cell(ft.high)])
    with open(out / "worst_cases.csv", "w", newline="") as f:
        keys = ["controller", "sample_id", "outcome", "worst_late_rms", "message", *params,
                *(THRUSTER_METRICS if config.optional.uses_thrusters else ())]
        w = csv.writer(f)
        w.writerow(keys)
        for c in config.controllers:
            for r in worst_cases(table, c):
                w.writerow(["" if isinstance(r[k], float) and math.isnan(r[k]) else r[k] for k in keys])
    if any(r["stage"] == "main" for r in table):   # the report links these two only then
        fig_ecdf(out / "ecdf.png", config, table)
        fig_drivers(out / "drivers.png", config, table, params)
    if curve:
        fig_robustness(out / "robustness.png", config, curve)
    (out / "report.md").write_text(report(config, table, params, curve, execution))
    return table
