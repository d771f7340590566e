"""A finished campaign's tables, statistics, figures and report (docs/CAMPAIGN.md, "Outputs").

  runs.parquet, runs.csv   one row per run: sample id, stage, size, seed, the sampled
                           parameters, controller, outcome, message, steps, the metrics per
                           axis, worst_late_rms, success (sorted by sample id, controller)
  worst_cases.csv          per controller the 10 worst main-stage runs (discarded and failed
                           first, then by worst_late_rms), with their parameters
  robustness.csv           per controller and size of the robustness curve: runs, successes,
                           P(success), its 95 % Clopper-Pearson interval, then the runs that
                           reached t_end and the QUANTILES of their worst-axis late RMS
  disturbance_curve.csv    the same per controller and scale of the disturbance curve
  failed_thrusters.csv     (with the failed-thruster axis) per controller and failed thruster
                           (0 = none) over the main stage: runs, outcomes, P(success), interval
  allocation.csv           (with the allocation axis) the same per allocation method
  ecdf.png, drivers.png, robustness.png, disturbance_curve.png, report.md; next to each figure
  a CSV of the numbers it plots (ecdf.csv, drivers.csv; the curves' CSVs above)
"""
from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from textwrap import fill
from types import ModuleType
from typing import Any

import numpy as np

from .. import AXES
from .config import ALLOCATIONS, Config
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


# The quantiles of the worst-axis late RMS a curve draws as bands (10-90 %, 25-75 %, median).
QUANTILES = (0.1, 0.25, 0.5, 0.75, 0.9)


@dataclass(frozen=True)
class CurveSpec:
    """One of the campaign's curves: the runs of `stage`, grouped by their value of `column`
    (a perturbation size, or the disturbance scale) at `values`, `samples` vehicles each."""
    stage: str
    column: str
    values: tuple[float, ...]
    samples: int
    name: str         # the stem of its CSV and figure

    @property
    def percent(self) -> bool:
        """Its values are shown as percentages (the perturbation sizes)."""
        return self.column == "size"

    def label(self, x: float) -> str:
        return f"{x:.0%}" if self.percent else f"{x:g}"


def size_curve(config: Config) -> CurveSpec:
    """The robustness curve: the perturbation sizes of `curve`."""
    return CurveSpec("curve", "size", config.curve.sizes, config.curve.samples, "robustness")


def disturbance_spec(config: Config) -> CurveSpec:
    """The disturbance curve: the disturbance scales of `disturbance_curve`."""
    dc = config.disturbance_curve
    return CurveSpec("disturbance", "disturbance_scale", dc.scales, dc.samples, "disturbance_curve")


@dataclass(frozen=True)
class CurvePoint(SuccessShare):
    """A curve's point: one controller at one value `x` of the curve."""
    controller: str
    x: float
    runs: int
    successes: int
    low: float
    high: float
    reached: int                  # runs that reached t_end (outcome ok), successful or not
    quantiles: tuple[float, ...]  # of their worst-axis late RMS at QUANTILES (NaN: none reached)


def curve_points(config: Config, spec: CurveSpec, table: Sequence[Row]) -> list[CurvePoint]:
    """The curve's points, per controller and value (none when its `samples` = 0): P(success)
    over all its runs, the quantiles over those that reached t_end."""
    if not spec.samples:
        return []
    out = []
    for c in config.controllers:
        for x in spec.values:
            sel = [r for r in table if r["controller"] == c and r["stage"] == spec.stage and r[spec.column] == x]
            k = sum(r["success"] for r in sel)
            lo, hi = clopper_pearson(k, len(sel))
            y = [r["worst_late_rms"] for r in sel if r["outcome"] == "ok"]
            q = tuple(float(v) for v in np.quantile(y, QUANTILES)) if y else (math.nan,) * len(QUANTILES)
            out.append(CurvePoint(c, x, len(sel), k, lo, hi, len(y), q))
    return out


def robustness(config: Config, table: Sequence[Row]) -> list[CurvePoint]:
    """The robustness curve's points, per controller and size (none when `curve.samples` = 0)."""
    return curve_points(config, size_curve(config), table)


def disturbance(config: Config, table: Sequence[Row]) -> list[CurvePoint]:
    """The disturbance curve's points, per controller and scale (none when
    `disturbance_curve.samples` = 0)."""
    return curve_points(config, disturbance_spec(config), table)


def breaking_point(curve: Sequence[CurvePoint], controller: str, level: float = 0.95) -> float | None:
    """The curve's smallest value whose estimated success probability is below `level` (None:
    none)."""
    for pr in sorted((p for p in curve if p.controller == controller), key=lambda p: p.x):
        if pr.p < level:
            return pr.x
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


# The first-order indices' bins, and the main-stage runs per controller they need (two per
# bin); with fewer, the drivers are ranked by the rank correlation and have no index.
SOBOL_BINS = 20
MIN_SOBOL_SAMPLES = 2 * SOBOL_BINS


def first_order_index(x: np.ndarray, y: np.ndarray, bins: int = SOBOL_BINS) -> float:
    """The first-order Sobol index Var(E[y | x]) / Var(y), estimated from the given samples by
    binning x into `bins` equal-count bins (Plischke's given-data estimator; it sees effects
    that are not monotone, which a rank correlation misses; bias about bins / len(x)).

    Returns NaN with fewer than 2 `bins` samples (too few to estimate it), 0 when x or y is
    constant."""
    if len(x) < 2 * bins:
        return math.nan
    if np.ptp(x) == 0 or np.var(y) == 0:
        return 0.0
    order = np.argsort(x, kind="stable")
    parts = np.array_split(y[order], bins)
    mean = y.mean()
    return float(sum(len(p) * (p.mean() - mean) ** 2 for p in parts) / (len(y) * np.var(y)))


@dataclass(frozen=True)
class Driver:
    name: str
    sobol: float        # first-order index of log10(worst-axis late RMS); NaN: too few samples
    spearman: float     # rank correlation (sign: larger values give worse tracking when > 0)


def main_runs(table: Sequence[Row], controller: str) -> int:
    """The controller's main-stage runs."""
    return sum(r["controller"] == controller and r["stage"] == "main" for r in table)


def has_indices(runs: int) -> bool:
    """Whether `runs` main-stage runs are enough for the first-order indices
    (MIN_SOBOL_SAMPLES)."""
    return runs >= MIN_SOBOL_SAMPLES


def drivers(table: Sequence[Row], params: Sequence[str], controller: str) -> list[Driver]:
    """How much each sampled parameter (and the net weight W - B) explains of the worst-axis
    late RMS over the main stage: largest first-order index first, or, with fewer than
    MIN_SOBOL_SAMPLES runs (no index: NaN), largest |rank correlation| first. None with fewer
    than 3 runs."""
    from scipy.stats import spearmanr
    sel = [r for r in table if r["controller"] == controller and r["stage"] == "main"]
    if len(sel) < 3:
        return []
    y = _badness(sel)
    out = []
    for name, x in _driver_inputs(sel, params).items():
        rho = 0.0 if np.ptp(x) == 0 or np.ptp(y) == 0 else float(spearmanr(x, y).statistic)
        out.append(Driver(name, first_order_index(x, y), rho))
    if has_indices(len(sel)):
        return sorted(out, key=lambda d: (-d.sobol, d.name))
    return sorted(out, key=lambda d: (-abs(d.spearman), d.name))


def drivers_caveat(runs: int) -> str:
    """What the drivers are with `runs` main-stage runs, when they are not the first-order
    indices ("" when they are)."""
    if runs < 3:
        return f"no drivers: {runs} main-stage runs, fewer than the 3 a rank correlation needs"
    if has_indices(runs):
        return ""
    return (f"{runs} main-stage runs, fewer than the {MIN_SOBOL_SAMPLES} the first-order Sobol indices need "
            f"({SOBOL_BINS} bins of at least 2): ranked by the Spearman rank correlation instead")


@dataclass(frozen=True)
class Category(SuccessShare):
    """The main-stage runs of one controller in one category of a categorical axis."""
    controller: str
    value: int            # the failed thruster (0 = none), the allocation method
    runs: int
    ok: int
    discarded: int
    failed: int
    successes: int
    low: float
    high: float


def _by_category(config: Config, table: Sequence[Row], column: str, cats: Sequence[int]) -> list[Category]:
    out = []
    for c in config.controllers:
        for k in cats:
            sel = [r for r in table if r["controller"] == c and r["stage"] == "main" and int(r[column]) == k]
            n = {o: sum(r["outcome"] == o for r in sel) for o in ("ok", "discarded", "failed")}
            succ = sum(r["success"] for r in sel)
            lo, hi = clopper_pearson(succ, len(sel))
            out.append(Category(c, k, len(sel), n["ok"], n["discarded"], n["failed"], succ, lo, hi))
    return out


def by_failed_thruster(config: Config, table: Sequence[Row]) -> list[Category]:
    """Per controller and failed thruster (0 = none; the sampled categories only), over the
    main stage: the outcomes and P(success) with its 95 % Clopper-Pearson interval."""
    if not config.optional.failed_thruster:
        return []
    cats = sorted({0, *config.optional.failed_thruster} if config.optional.failure_probability < 1
                  else set(config.optional.failed_thruster))
    return _by_category(config, table, "thruster_failed", cats)


def by_allocation(config: Config, table: Sequence[Row]) -> list[Category]:
    """Per controller and allocation method (the sampled candidates), over the main stage: the
    outcomes and P(success) with its 95 % Clopper-Pearson interval."""
    return _by_category(config, table, "allocation", sorted(config.optional.allocation))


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


def ecdf(table: Sequence[Row], controller: str) -> tuple[np.ndarray, np.ndarray, int]:
    """The ECDF of the main stage's worst-axis late RMS: the values of the runs that ended OK,
    sorted, the fraction of all the controller's runs at or below each, and that number of runs
    (a run that did not end OK is in it, never at or below a value)."""
    sel = [r for r in table if r["controller"] == controller and r["stage"] == "main"]
    y = np.sort([r["worst_late_rms"] for r in sel if r["outcome"] == "ok"])
    return y, np.arange(1, len(y) + 1) / max(1, len(sel)), len(sel)


def fig_ecdf(path: Path, config: Config, table: Sequence[Row]) -> None:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for c in config.controllers:
        finite, frac, n = ecdf(table, c)
        if n == 0:
            continue
        ax.step(finite, frac, where="post", color=COLORS.get(c), label=f"{c.upper()} ({n} runs)")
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
        n = main_runs(table, c)
        d = drivers(table, params, c)[:top][::-1]
        if has_indices(n):
            ax.barh([x.name for x in d], [x.sobol for x in d], color=COLORS.get(c))
            for i, x in enumerate(d):
                ax.text(x.sobol + 0.01, i, f"rho {x.spearman:+.2f}", va="center", fontsize=8)
            ax.set_xlim(0, 1.15)
            ax.set_xlabel("first-order Sobol index of log10(worst-axis late RMS)")
        else:
            # too few runs for the indices: the bars are the rank correlations, and say so
            ax.barh([x.name for x in d], [x.spearman for x in d], color=COLORS.get(c))
            ax.axvline(0.0, color="k", lw=0.8)
            ax.set_xlim(-1.1, 1.1)
            ax.set_xlabel("Spearman rank correlation with log10(worst-axis late RMS)")
            ax.text(0.5, 0.98, fill(drivers_caveat(n), 48, break_on_hyphens=False), transform=ax.transAxes,
                    ha="center", va="top", fontsize=8, bbox={"facecolor": "white", "edgecolor": "0.6", "alpha": 0.9})
        ax.set_title(f"{c.upper()}: what drives the worst cases")
        ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig_curve(path: Path, config: Config, spec: CurveSpec, curve: Sequence[CurvePoint]) -> None:
    """A curve in two panels over its values: P(success) with its 95 % Clopper-Pearson interval
    (left), and the median, 25-75 % and 10-90 % bands of the worst-axis late RMS of the runs
    that reached t_end, on a log scale, with the bound (right)."""
    plt = _plt()
    fig, (ax_p, ax_e) = plt.subplots(1, 2, figsize=(12.5, 4.6))
    scale = 100.0 if spec.percent else 1.0
    drawn = False
    for c in config.controllers:
        pts = sorted((p for p in curve if p.controller == c), key=lambda p: p.x)
        if not pts:
            continue
        col = COLORS.get(c)
        x = np.array([scale * p.x for p in pts])
        ax_p.plot(x, [p.p for p in pts], "o-", color=col, label=c.upper())
        ax_p.fill_between(x, [p.low for p in pts], [p.high for p in pts], color=col, alpha=0.2)
        q = np.array([p.quantiles for p in pts])
        ax_e.fill_between(x, q[:, 0], q[:, 4], color=col, alpha=0.15, lw=0, label=f"{c.upper()} 10-90 %")
        ax_e.fill_between(x, q[:, 1], q[:, 3], color=col, alpha=0.35, lw=0, label=f"{c.upper()} 25-75 %")
        ax_e.plot(x, q[:, 2], "o-", color=col, label=f"{c.upper()} median")
        drawn = drawn or bool(np.isfinite(q).any())
    ax_e.axhline(config.bound, color="k", ls="--", lw=1, label=f"bound {config.bound:g}")
    if drawn:
        ax_e.set_yscale("log")
    if spec.percent:
        xlabel = "perturbation size p of every vehicle parameter [%]"
        title = f"Robustness curve: {spec.samples} vehicles per size"
    else:
        xlabel = "disturbance scale (1 = the paper's eq. 29)"
        title = (f"Disturbance curve: {spec.samples} vehicles (size {config.perturbation.size:.0%}) "
                 f"per disturbance scale")
        if min(spec.values) <= 1.0 <= max(spec.values):
            for ax in (ax_p, ax_e):
                ax.axvline(1.0, color="0.5", ls=":", lw=1)
    ax_p.set_ylabel(f"P(late RMS < {config.bound:g} on every axis)")
    ax_p.set_ylim(-0.02, 1.02)
    ax_p.set_title("P(success), 95 % Clopper-Pearson interval", fontsize=10)
    ax_e.set_ylabel("worst-axis late RMS of e")
    ax_e.set_title("worst-axis late RMS of the runs that reached t_end", fontsize=10)
    for ax in (ax_p, ax_e):
        ax.set_xlabel(xlabel)
        ax.grid(True, which="both", alpha=0.3)
    ax_p.legend()
    ax_e.legend(fontsize=7, ncol=2)
    fig.suptitle(title)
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


def _cell_x(x: float) -> str:
    """A CSV cell of a measured value (a late RMS): every digit, or empty where there is none."""
    return "" if math.isnan(x) else repr(x)


# A run's message: "<component> <call> at t = <t>: <status>: <what the FMU logged>", where the
# FMU's log repeats the call and the step before its reason.
_MESSAGE = re.compile(r"(?P<head>\S+ fmi[23]\w+(?:\([^)]*\))? at t = [^:]+: fmi[23]\w+): (?P<rest>.*)", re.S)
_REPEATED = (re.compile(r"fmi[23]\w+: "),                                      # the call again
             re.compile(r"step from t = \S+ by h = \S+ (?:discarded|failed): "),  # the step again
             re.compile(r"step from t = \S+ s: "))                             # and the FMU's own


def short_message(message: str, width: int = 200) -> str:
    """A run's message for the report: the repeated front dropped (the call and the step the
    FMU's log restates), then, when still longer than `width`, its middle elided; the reason at
    its end is kept."""
    m = _MESSAGE.fullmatch(message)
    if m:
        rest = m["rest"]
        for p in _REPEATED:
            rest = p.sub("", rest, count=1) if p.match(rest) else rest
        message = f"{m['head']}: {rest}"
    if len(message) <= width:
        return message
    tail = (width - 5) // 2
    return f"{message[:width - 5 - tail]} ... {message[-tail:]}"


def _breaking_point_text(spec: CurveSpec, curve: Sequence[CurvePoint], controller: str) -> str:
    if not any(p.controller == controller for p in curve):
        return "-"
    bp = breaking_point(curve, controller)
    return f"none up to {spec.label(max(spec.values))}" if bp is None else spec.label(bp)


def headline(config: Config, table: Sequence[Row], curve: Sequence[CurvePoint],
             disturbance_curve: Sequence[CurvePoint] = ()) -> str:
    """The headline table (Markdown): per controller, the main stage's outcomes and success
    probability, the median and worst late RMS, the breaking points of the two curves."""
    lines = ["| controller | runs | ok | discarded | failed | P(success) [95 % CI] | median worst-axis late RMS | "
             "max worst-axis late RMS | breaking point | breaking disturbance scale |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for c in config.controllers:
        sel = [r for r in table if r["controller"] == c and r["stage"] == "main"]
        ok = [r["worst_late_rms"] for r in sel if r["outcome"] == "ok"]
        n = {o: sum(r["outcome"] == o for r in sel) for o in ("ok", "discarded", "failed")}
        lines.append(
            f"| {c.upper()} | {len(sel)} | {n['ok']} | {n['discarded']} | {n['failed']} | "
            f"{_fmt_p(proportion(table, c, 'main', config.perturbation.size))} | "
            f"{_fmt_e(float(np.median(ok)) if ok else math.nan)} | {_fmt_e(max(ok) if ok else math.nan)} | "
            f"{_breaking_point_text(size_curve(config), curve, c)} | "
            f"{_breaking_point_text(disturbance_spec(config), disturbance_curve, c)} |")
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
                     f"{o.failure_probability:.0%} of the samples"
                     + (f", at a time in {list(o.failure_time)} s" if o.failure_time else ""))
    elif o.uses_thrusters:
        parts.append("the thruster FMU between the controller and the plant")
    if o.allocation:
        parts.append("the allocation one of " + ", ".join(f"{k} ({ALLOCATIONS[k]})" for k in o.allocation))
    if o.uses_thrusters and o.tau_applied:
        parts.append("the thrusters' tau_alloc wired to the controller's tau_applied")
    return ("Optional axes: " + "; ".join(parts) + ".") if parts else ""


def category_table(column: str, rows: Sequence[Category], names: Mapping[int, str]) -> list[str]:
    """A breakdown by category (Markdown): `names` labels the values (the value itself
    otherwise)."""
    lines = [f"| controller | {column} | runs | ok | discarded | failed | P(success) [95 % CI] |",
             "|---|---|---|---|---|---|---|"]
    for f in rows:
        lines.append(f"| {f.controller.upper()} | {names.get(f.value, f.value)} | {f.runs} | {f.ok} | "
                     f"{f.discarded} | {f.failed} | {_fmt_p(f)} |")
    return lines


def failed_thruster_table(rows: Sequence[Category]) -> list[str]:
    return category_table("failed thruster", rows, {0: "none"})


def _curve_table(spec: CurveSpec, curve: Sequence[CurvePoint]) -> list[str]:
    head = "size" if spec.percent else "disturbance scale"
    lines = [f"| controller | {head} | P(success) [95 % CI] | reached t_end | "
             f"median worst-axis late RMS [10 %, 90 %] |", "|---|---|---|---|---|"]
    for p in curve:
        q = dict(zip(QUANTILES, p.quantiles))
        band = "-" if not p.reached else f"{_fmt_e(q[0.5])} [{_fmt_e(q[0.1])}, {_fmt_e(q[0.9])}]"
        lines.append(f"| {p.controller.upper()} | {spec.label(p.x)} | {_fmt_p(p)} | {p.reached}/{p.runs} | {band} |")
    return lines


def report(config: Config, table: Sequence[Row], params: Sequence[str], curve: Sequence[CurvePoint],
           execution: dict[str, Any], disturbance_curve: Sequence[CurvePoint] = ()) -> str:
    n_main = sum(r["stage"] == "main" for r in table) // max(1, len(config.controllers))
    optional = _optional_text(config)
    dc = config.disturbance_curve
    md = [f"# Robustness campaign: {', '.join(c.upper() for c in config.controllers)}", "",
          f"{n_main} perturbed vehicles (every vehicle parameter within +-{config.perturbation.size:.0%} of "
          f"the controller's nominal BlueROV2 Heavy model; disturbance scale in "
          f"{list(config.perturbation.disturbance_scale)}, phase in "
          f"[{config.perturbation.disturbance_phase[0]:.3g}, {config.perturbation.disturbance_phase[1]:.3g}] s; "
          f"initial position within +-{config.perturbation.position} m, attitude within "
          f"+-{config.perturbation.attitude} rad), {config.t_end:g} s at h = {config.h:g} s, seed {config.seed}. "
          f"Success: late RMS of e (t >= t_end / 2) below {config.bound:g} on every axis.", "",
          *([optional, ""] if optional else []),
          "## Headline", "", headline(config, table, curve, disturbance_curve), "",
          "The breaking point is the smallest perturbation size of the robustness curve whose "
          "estimated success probability is below 95 %; the breaking disturbance scale, the smallest "
          "scale of the disturbance curve whose estimated success probability is below 95 %.", "",
          *(["![ECDF](ecdf.png)", ""] if n_main else []),
          "## Robustness curve", ""]
    quantiles = ("The late RMS columns are over the runs that reached t_end (ended OK), successful or not; "
                 "P(success) is over all the runs (one that did not reach t_end is not a success).")
    if curve:
        md += [*_curve_table(size_curve(config), curve), "", quantiles, "", "![robustness](robustness.png)", ""]
    else:
        md += ["Not run (`curve.samples = 0`).", ""]
    md += ["## Disturbance curve", ""]
    if disturbance_curve:
        md += [f"{dc.samples} vehicles at size {config.perturbation.size:.0%}, each at every disturbance scale "
               f"(the plant's `disturbance_scale` in place of the sampled one; 1 = the paper's eq. 29).", "",
               *_curve_table(disturbance_spec(config), disturbance_curve), "", quantiles, "",
               *(f"- {c.upper()}: breaking disturbance scale "
                 f"{_breaking_point_text(disturbance_spec(config), disturbance_curve, c)}"
                 for c in config.controllers),
               "", "![disturbance curve](disturbance_curve.png)", ""]
    else:
        md += ["Not run (`disturbance_curve.samples = 0`).", ""]
    md += ["## What drives the worst cases", "",
           "Per sampled parameter (and the net weight W - B; with a current, its north and east components "
           "current[1], current[2]; not the failed thruster nor the allocation, categories): the share of the "
           "variance of log10(worst-axis late RMS) it explains alone (first-order Sobol index, given-data "
           "estimator over the main stage; runs that did not end OK count as 10x the worst), and "
           "the Spearman rank correlation (its sign: > 0, larger values track worse).", ""]
    for c in config.controllers:
        n = main_runs(table, c)
        d = drivers(table, params, c)[:5]
        if not d:
            md.append(f"- {c.upper()}: none (fewer than 3 main-stage runs)")
        elif has_indices(n):
            md.append(f"- {c.upper()}: " + ", ".join(f"`{x.name}` S1 = {x.sobol:.2f} (rho {x.spearman:+.2f})"
                                                     for x in d))
        else:
            md.append(f"- {c.upper()}: " + ", ".join(f"`{x.name}` rho {x.spearman:+.2f}" for x in d)
                      + f" (no first-order indices: {drivers_caveat(n)})")
    md += ["", *(["![drivers](drivers.png)", ""] if n_main else [])]
    failed = by_failed_thruster(config, table)
    if failed:
        md += ["## Failed thrusters", "",
               "The failed thruster is a category, not a quantity: not among the drivers above. Per "
               "thruster (none: no failure), over the main stage:", "", *failed_thruster_table(failed), ""]
    allocation = by_allocation(config, table)
    if allocation:
        md += ["## Allocation", "",
               "The thruster FMU's allocation method is a category: not among the drivers above. Per "
               "method, over the main stage:", "",
               *category_table("allocation", allocation, {k: f"{k} ({v})" for k, v in ALLOCATIONS.items()}), ""]
    md += ["## Worst cases", "",
           "Rerun one with `uuvfmu rerun <this folder> <sample_id>` (trajectory CSV and figures).", ""]
    for c in config.controllers:
        md += [f"### {c.upper()}", "", "| sample_id | outcome | worst-axis late RMS | message |", "|---|---|---|---|"]
        for r in worst_cases(table, c):
            msg = short_message(r["message"]).replace("|", "\\|")
            md.append(f"| {r['sample_id']} | {r['outcome']} | {_fmt_e(r['worst_late_rms'])} | {msg} |")
        md.append("")
    md += ["## Execution", "",
           f"{execution.get('runs', 0)} runs with the {config.master} master on {execution.get('workers', 0)} Dask "
           f"workers in {execution.get('wall_time', 0.0):.1f} s of this invocation "
           f"({execution.get('computed', 0)} computed by it)."]
    return "\n".join(md) + "\n"


def write_curve(out: Path, config: Config, spec: CurveSpec, curve: Sequence[CurvePoint]) -> None:
    """<spec.name>.csv: per controller and value, P(success) and its interval, the runs that
    reached t_end and the QUANTILES of their worst-axis late RMS (the header alone without the
    curve); <spec.name>.png, the figure of those numbers, with the curve."""
    import csv
    with open(out / f"{spec.name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", spec.column, "runs", "successes", "p_success", "ci_low", "ci_high", "reached",
                    *(f"q{round(100 * q)}" for q in QUANTILES)])
        for p in curve:
            w.writerow([p.controller, p.x, p.runs, p.successes, _cell(p.p), _cell(p.low), _cell(p.high), p.reached,
                        *(_cell_x(x) for x in p.quantiles)])
    if curve:
        fig_curve(out / f"{spec.name}.png", config, spec, curve)


def _write_categories(path: Path, column: str, cats: Sequence[Category]) -> None:
    import csv
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", column, "runs", "ok", "discarded", "failed", "successes",
                    "p_success", "ci_low", "ci_high"])
        for ft in cats:
            w.writerow([ft.controller, ft.value, ft.runs, ft.ok, ft.discarded, ft.failed, ft.successes,
                        _cell(ft.p), _cell(ft.low), _cell(ft.high)])


def write_outputs(out: Path, config: Config, samples: Sequence[Sample], records: dict[str, Record],
                  execution: dict[str, Any]) -> list[Row]:
    import csv
    table = rows(config, samples, records)
    write_tables(out, table)
    params = parameter_names(samples)
    curve = robustness(config, table)
    write_curve(out, config, size_curve(config), curve)
    dist = disturbance(config, table)
    write_curve(out, config, disturbance_spec(config), dist)
    failed = by_failed_thruster(config, table)
    if failed:
        _write_categories(out / "failed_thrusters.csv", "thruster_failed", failed)
    allocation = by_allocation(config, table)
    if allocation:
        _write_categories(out / "allocation.csv", "allocation", allocation)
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
        with open(out / "ecdf.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "worst_late_rms", "fraction"])
            for c in config.controllers:
                y, frac, _ = ecdf(table, c)
                w.writerows([c, repr(float(a)), repr(float(b))] for a, b in zip(y, frac))
        fig_drivers(out / "drivers.png", config, table, params)
        with open(out / "drivers.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "rank", "parameter", "sobol", "spearman"])
            for c in config.controllers:
                w.writerows([c, i + 1, d.name, _cell_x(d.sobol), repr(d.spearman)]
                            for i, d in enumerate(drivers(table, params, c)))
    (out / "report.md").write_text(report(config, table, params, curve, execution, dist))
    return table
