"""CSV files, comparisons and the figures of the demo (matplotlib, Agg backend)."""
from __future__ import annotations

import csv
import json
import textwrap
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from . import AXES, N_AXES, PathArg

if TYPE_CHECKING:
    from .master import Result

CSV_BLOCKS = ("eta_d", "eta", "e", "tau", "s", "nu")
UNITS = ("m", "m", "m", "rad", "rad")
TAU_UNITS = ("N", "N", "N", "N m", "N m")


def csv_header() -> list[str]:
    return ["t"] + [f"{b}_{i + 1}" for b in CSV_BLOCKS for i in range(N_AXES)]


def _check_blocks(r: Result, blocks: Sequence[str]) -> None:
    """ValueError naming the first of `blocks` that is not one row of N_AXES per sample of r.t."""
    for b in blocks:
        x = np.asarray(getattr(r, b))
        if x.shape != (len(r.t), N_AXES):
            raise ValueError(f"r.{b}: must have shape ({len(r.t)}, {N_AXES}) (one row per sample of r.t), "
                             f"got {x.shape}")


def write_csv(path: PathArg, r: Result) -> Path:
    """Columns t, eta_d_i, eta_i, e_i, tau_i, s_i, nu_i (i = 1..5), as uuv::sim::SimResult::to_csv;
    full double precision. A run that stopped before t_end (r.ended) has its samples up to
    r.end_time; write_end records why."""
    path = Path(path)
    _check_blocks(r, CSV_BLOCKS)
    data = np.column_stack([r.t] + [getattr(r, b) for b in CSV_BLOCKS])
    np.savetxt(path, data, delimiter=",", header=",".join(csv_header()), comments="", fmt="%.17g")
    return path


def end_record(r: Result) -> dict[str, object]:
    """How a run ended, for write_end: `reached_t_end`, `samples`, `last_time` (of the last
    sample) and `end` (None, or the RunEnd's time, h, instance, function, status, message and
    reason)."""
    end: dict[str, object] | None = None
    if r.ended is not None:
        end = {**asdict(r.ended), "reason": r.ended.reason}
    return {"reached_t_end": r.ended is None, "samples": int(len(r.t)),
            "last_time": float(r.t[-1]) if len(r.t) else None, "end": end}


def write_end(path: PathArg, r: Result) -> Path:
    """end_record(r) as a JSON file."""
    path = Path(path)
    path.write_text(json.dumps(end_record(r), indent=2) + "\n")
    return path


def end_title(title: str, r: Result, width: int = 100) -> str:
    """`title`, and for a run that stopped before t_end when and why: the time, the FMU, its
    status and the message it logged (wrapped at `width` characters)."""
    if r.ended is None:
        return title
    e = r.ended
    why = f"stopped at t = {e.time:.6g} s, {e.status} by the {e.instance}" + (f": {e.message}" if e.message else "")
    return title + "\n" + textwrap.fill(why, width)


def _suptitle(fig: Any, title: str, r: Result, width: int) -> None:
    fig.suptitle(end_title(title, r, width), fontsize="medium" if r.ended is not None else None)


def _mark_end(axes: Iterable[Any], r: Result, label: bool = True) -> None:
    """A vertical line at the end of a run that stopped before t_end, on every axes."""
    if r.ended is None:
        return
    for i, ax in enumerate(axes):
        ax.axvline(r.ended.time, color="m", ls="-.", lw=1.2,
                   label=f"{r.ended.status} ({r.ended.instance})" if label and i == 0 else None)


def read_csv(path: PathArg) -> dict[str, np.ndarray]:
    """{'t': (N,), 'eta': (N, 5), ...} from a CSV with the columns of write_csv, in any order."""
    with open(path, newline="") as f:
        header = [h.strip() for h in next(csv.reader(f))]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    col = {h: data[:, j] for j, h in enumerate(header)}
    out = {"t": col["t"]}
    for b in CSV_BLOCKS:
        keys = [f"{b}_{i + 1}" for i in range(N_AXES)]
        if all(k in col for k in keys):
            out[b] = np.column_stack([col[k] for k in keys])
    return out


def align(t_ref: np.ndarray, h: float, t_other: np.ndarray,
          x_other: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (index into the reference run, rows of x_other) for samples at equal t_k = k h."""
    k = np.rint(np.asarray(t_other) / h).astype(int)
    ok = (k >= 0) & (k < len(t_ref)) & (np.abs(np.asarray(t_other) - k * h) < 0.25 * h)
    return k[ok], np.asarray(x_other)[ok]


def max_abs_diff(ref: Result, h: float, t_other: np.ndarray,
                 eta_other: np.ndarray) -> tuple[np.ndarray, int]:
    """Per-axis max |eta_other - eta_ref| over the common samples, and how many there were."""
    k, x = align(ref.t, h, t_other, eta_other)
    if len(k) == 0:
        return np.full(N_AXES, np.nan), 0
    return np.max(np.abs(x - ref.eta[k]), axis=0), len(k)


COMPARED_BLOCKS = ("eta", "eta_dot", "nu", "eta_d", "e", "tau", "s")


@dataclass
class RunDifference:
    """How two runs of the same scenario differ, per recorded signal (`COMPARED_BLOCKS`)."""
    samples: int
    same_time_grid: bool
    bit_identical: dict[str, bool]        # block -> every sample has the same IEEE-754 bits (0.0 vs -0.0 counts)
    max_abs_diff: dict[str, np.ndarray]   # block -> per-axis max |a - b| (N_AXES,)

    @property
    def all_bit_identical(self) -> bool:
        return self.same_time_grid and all(self.bit_identical.values())

    def max_abs(self) -> float:
        """Largest |a - b| over every block, axis and sample."""
        return max(float(np.max(d)) for d in self.max_abs_diff.values())


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def run_difference(a: Result, b: Result, blocks: Sequence[str] = COMPARED_BLOCKS) -> RunDifference:
    """Compare two master Results (e.g. the FMI 3.0 run against the FMI 2.0 run) sample by
    sample; no alignment, no tolerance: both must have the same time grid t_k = k h."""
    if a.t.shape != b.t.shape:
        raise ValueError(f"different sample counts: {len(a.t)} vs {len(b.t)}")
    return RunDifference(
        samples=len(a.t),
        same_time_grid=_same_bits(a.t, b.t),
        bit_identical={blk: _same_bits(getattr(a, blk), getattr(b, blk)) for blk in blocks},
        max_abs_diff={blk: np.max(np.abs(getattr(a, blk) - getattr(b, blk)), axis=0) for blk in blocks},
    )


def write_run_differences(path: PathArg, rows: Iterable[tuple[str, RunDifference]]) -> Path:
    """rows: [(controller, RunDifference)] -> CSV: controller, signal, samples, bit_identical,
    max_abs_diff (over the axes) and max_abs_diff_<axis>."""
    path = Path(path)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", "signal", "samples", "bit_identical", "max_abs_diff"]
                   + [f"max_abs_diff_{ax}" for ax in AXES])
        for name, d in rows:
            for blk, m in d.max_abs_diff.items():
                w.writerow([name, blk, d.samples, str(d.bit_identical[blk] and d.same_time_grid).lower(),
                            f"{float(np.max(m)):.6e}"] + [f"{x:.6e}" for x in m])
    return path


def write_metrics(path: PathArg, rows: Iterable[tuple[str, Result]]) -> Path:
    """rows: [(controller, Result)] -> metrics.csv (controller, axis, late_rms, settling_time,
    max_abs_tau, total_variation)."""
    path = Path(path)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", "axis", "late_rms", "settling_time", "max_abs_tau", "total_variation"])
        for name, r in rows:
            m = r.metrics
            for i in range(N_AXES):
                w.writerow([name, AXES[i], f"{m['late_rms'][i]:.6e}", f"{m['settling_time'][i]:.4f}",
                            f"{m['max_abs_tau'][i]:.6g}", f"{m['total_variation'][i]:.6g}"])
    return path


def metrics_table(rows: Iterable[tuple[str, Result]]) -> str:
    """The metrics of [(controller, Result)] as a text table, one line per controller and axis."""
    lines = [f"{'controller':<10} {'axis':<6} {'late RMS':>12} {'settling [s]':>12} {'max|tau|':>10} {'total var.':>11}"]
    for name, r in rows:
        m = r.metrics
        for i in range(N_AXES):
            lines.append(f"{name:<10} {AXES[i]:<6} {m['late_rms'][i]:12.3e} {m['settling_time'][i]:12.3f} "
                         f"{m['max_abs_tau'][i]:10.3f} {m['total_variation'][i]:11.2f}")
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------ figures

def _plt() -> ModuleType:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def fig_trajectory(path: PathArg, r: Result, title: str) -> None:
    """eta_d and eta per DOF; a run that stopped before t_end is marked where it stopped
    (a vertical line, the reason under the title)."""
    _check_blocks(r, ("eta", "eta_d"))
    plt = _plt()
    fig, axs = plt.subplots(N_AXES, 1, figsize=(8, 11), sharex=True)
    labels = ("x", "y", "z", r"$\theta$", r"$\psi$")
    for i, ax in enumerate(axs):
        ax.plot(r.t, r.eta_d[:, i], "b-", lw=1.4, label="desired")
        ax.plot(r.t, r.eta[:, i], "r--", lw=1.2, label="actual")
        ax.set_ylabel(f"{labels[i]} [{UNITS[i]}]")
        ax.grid(alpha=0.3)
    _mark_end(axs, r)
    axs[0].legend(loc="best")
    axs[-1].set_xlabel("t [s]")
    _suptitle(fig, title, r, 90)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_error(path: PathArg, r: Result, title: str) -> None:
    """Left: e_i(t) (linear); right: |e_i(t)| on a log axis, so that the convergence to a tiny
    neighbourhood (FTDSMC ~1e-5) is visible next to the PD's ~1e-2. A run that stopped before
    t_end is marked where it stopped (a vertical line, the reason under the title)."""
    _check_blocks(r, ("e",))
    plt = _plt()
    fig, axs = plt.subplots(N_AXES, 2, figsize=(12, 11), sharex=True)
    labels = ("$e_x$", "$e_y$", "$e_z$", r"$e_\theta$", r"$e_\psi$")
    for i in range(N_AXES):
        axs[i, 0].plot(r.t, r.e[:, i], "k-", lw=1.0)
        axs[i, 0].set_ylabel(f"{labels[i]} [{UNITS[i]}]")
        axs[i, 0].grid(alpha=0.3)
        axs[i, 1].semilogy(r.t, np.maximum(np.abs(r.e[:, i]), 1e-12), "k-", lw=0.8)
        axs[i, 1].axhline(0.02, color="g", ls=":", lw=1.0, label="0.02")
        axs[i, 1].set_ylabel(f"|{labels[i]}|")
        axs[i, 1].grid(alpha=0.3, which="both")
    _mark_end(axs[:, 0], r)
    _mark_end(axs[:, 1], r)
    if r.ended is not None:
        axs[0, 0].legend(loc="best")
    axs[0, 1].legend(loc="upper right")
    axs[-1, 0].set_xlabel("t [s]")
    axs[-1, 1].set_xlabel("t [s]")
    _suptitle(fig, title, r, 140)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_effort(path: PathArg, runs: Sequence[tuple[str, Result, str]]) -> None:
    """runs: [(name, Result, style)]; tau per DOF for every controller."""
    plt = _plt()
    fig, axs = plt.subplots(N_AXES, 1, figsize=(8, 11), sharex=True)
    for i, ax in enumerate(axs):
        for name, r, style in runs:
            ax.plot(r.t, r.tau[:, i], style, lw=0.9, label=name)
            if r.ended is not None:
                ax.axvline(r.ended.time, color="m", ls="-.", lw=1.0,
                           label=f"{name}: {r.ended.status} ({r.ended.instance})" if i == 0 else None)
        ax.set_ylabel(fr"$\tau_{i + 1}$ [{TAU_UNITS[i]}]")
        ax.grid(alpha=0.3)
    axs[0].legend(loc="best")
    axs[-1].set_xlabel("t [s]")
    fig.suptitle("Control effort (body-frame generalized force)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ------------------------------------------------------------------ with the thruster FMU

def thruster_metrics(r: Result) -> dict[str, float]:
    """A run's worst-axis late RMS and settling time (of the true error with measurement noise)
    and, with the thruster FMU (NaN without), the largest |thrust| [N], the electrical energy
    [J] (the power held over each step, as the thrusts are) and the smallest alpha (1: every
    command produced in full)."""
    with_thrusters = len(r.thrust) > 0
    nan = float("nan")
    return {
        "worst_late_rms": float(np.max(r.metrics["late_rms"])),
        "worst_settling_time": float(np.max(r.metrics["settling_time"])),
        "max_abs_thrust": float(np.max(np.abs(r.thrust))) if with_thrusters else nan,
        "energy": float(np.sum(r.power[:-1]) * r.h) if with_thrusters else nan,
        "min_alpha": float(np.min(r.alpha)) if with_thrusters else nan,
    }


# A row of thrusters_metrics.csv: (controller, environment, with thrusters, note, Result).
EnvironmentRow = tuple[str, str, bool, str, "Result"]
THRUSTER_METRICS_HEADER = ["controller", "environment", "thrusters", "note", "worst_late_rms",
                           "worst_settling_time", "max_abs_thrust", "energy", "min_alpha"]


def _cell(x: float) -> str:
    """A metric of thrusters_metrics.csv: empty for a run without the thrusters (NaN)."""
    return "" if np.isnan(x) else f"{x:.6g}"


def write_thruster_metrics(path: PathArg, rows: Iterable[EnvironmentRow]) -> Path:
    """rows: [(controller, environment, thrusters, note, Result)] -> CSV (those columns, then
    thruster_metrics; empty where a run has no thrusters)."""
    path = Path(path)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(THRUSTER_METRICS_HEADER)
        for controller, environment, thrusters, note, r in rows:
            m = thruster_metrics(r)
            w.writerow([controller, environment, "yes" if thrusters else "no", note,
                        f"{m['worst_late_rms']:.6e}", f"{m['worst_settling_time']:.4f}",
                        _cell(m["max_abs_thrust"]), _cell(m["energy"]), _cell(m["min_alpha"])])
    return path


def thruster_metrics_markdown(path: PathArg) -> str:
    """The table of the runs with thrusters, currents and noise in docs/DEMO.md ("With
    thrusters, a current and measurement noise"), from thrusters_metrics.csv."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    lines = ["| controller | environment | thrusters | worst-axis late RMS | settling [s] "
             "| max \\|thrust\\| [N] | energy [J] | min alpha |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        settling = float(r["worst_settling_time"])
        thrusters = r["thrusters"] + (f" ({r['note']})" if r["note"] else "")
        extra = [f"{float(r['max_abs_thrust']):.1f}", f"{float(r['energy']):,.0f}",
                 f"{float(r['min_alpha']):.2g}"] if r["max_abs_thrust"] else ["-", "-", "-"]
        lines.append("| " + " | ".join([r["controller"], r["environment"], thrusters,
                                         f"{float(r['worst_late_rms']):.2e}",
                                         "never" if np.isinf(settling) else f"{settling:.2f}", *extra]) + " |")
    return "\n".join(lines) + "\n"


def fig_errors(path: PathArg, runs: Sequence[tuple[str, np.ndarray, np.ndarray, str]], title: str) -> None:
    """runs: [(label, t, e, style)]; |e_i(t)| per DOF on a log axis, every run on each."""
    plt = _plt()
    fig, axs = plt.subplots(N_AXES, 1, figsize=(11, 11), sharex=True)
    labels = ("$e_x$", "$e_y$", "$e_z$", r"$e_\theta$", r"$e_\psi$")
    for i in range(N_AXES):
        for label, t, e, style in runs:
            axs[i].semilogy(t, np.maximum(np.abs(e[:, i]), 1e-12), style, lw=0.7, label=label)
        axs[i].set_ylabel(f"|{labels[i]}| [{UNITS[i]}]")
        axs[i].grid(alpha=0.3, which="both")
    axs[0].legend(loc="upper right", fontsize=8)
    axs[-1].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_thrusters(path: PathArg, r: Result, title: str) -> None:
    """A run with the thruster FMU: per DOF the controller's command and the force the
    thrusters produced (left); the eight thrusts and the electrical power (right). A run that
    stopped before t_end is marked where it stopped."""
    plt = _plt()
    fig, axs = plt.subplots(N_AXES, 2, figsize=(13, 11), sharex=True)
    for i in range(N_AXES):
        ax = axs[i, 0]
        ax.plot(r.t, r.tau[:, i], "b-", lw=0.9, label="commanded (controller)")
        ax.plot(r.t, r.tau_applied[:, i], "r--", lw=0.9, label="achieved (thrusters)")
        ax.set_ylabel(fr"$\tau_{i + 1}$ [{TAU_UNITS[i]}]")
        ax.grid(alpha=0.3)
    _mark_end(axs[:, 0], r)
    axs[0, 0].legend(loc="best", fontsize=8)
    gs = axs[0, 1].get_gridspec()
    for ax in axs[:, 1]:
        ax.remove()
    ax_t = fig.add_subplot(gs[0:3, 1])
    for k in range(r.thrust.shape[1]):
        ax_t.plot(r.t, r.thrust[:, k], lw=0.8, label=f"T{k + 1}")
    ax_t.set_ylabel("thrust [N]")
    ax_t.grid(alpha=0.3)
    ax_t.legend(loc="best", ncol=4, fontsize=8)
    ax_p = fig.add_subplot(gs[3:5, 1], sharex=ax_t)
    ax_p.plot(r.t, r.power, "k-", lw=0.8)
    ax_p.set_ylabel("electrical power [W]")
    ax_p.set_xlabel("t [s]")
    ax_p.grid(alpha=0.3)
    _mark_end((ax_t, ax_p), r, label=False)
    axs[-1, 0].set_xlabel("t [s]")
    _suptitle(fig, title, r, 150)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
