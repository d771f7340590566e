"""Running a campaign's runs on Dask distributed (docs/CAMPAIGN.md, "How it runs").

Client side (`execute`): the runs not yet in the campaign's `runs.jsonl` are cut into chunks
of `config.chunk` runs, one Dask task each; every finished chunk is appended to `runs.jsonl`
(flushed and fsynced) as it arrives, which is what `--resume` and an interrupted campaign
keep. A task lost with its worker is rerun by Dask on another one; a run id already recorded
is never recorded again.

Worker side (`run_chunk`): the FMUs and the Rust worker program travel with the tasks, as one
`Payload` scattered to every worker once, and are written to a per-user temporary folder on
the worker (keyed by their sha256), so a remote cluster needs only this Python package. Every
chunk marks its folder as used; a folder no chunk used for PAYLOAD_KEEP seconds (a campaign
long finished, FMUs since rebuilt) is removed when a worker on that machine writes another.
Each worker process keeps one master for its life:
  * "rust": a `uuv-campaign-worker` process (uuv_master::campaign), one JSON line per run
    each way; it exits when its Dask worker does (its stdin closes);
  * "fmpy": fmpy FMU2Slave instances driven by uuvfmu.master's loop.
With the thruster FMU (a request with `thrusters`) it travels in the payload too
(thrusters.fmu), and both masters put it between the controller and the plant; only the rust
master wires the thrusters' tau_alloc into the controller's `tau_applied` (a request with
`tau_applied`), as the Rust one does.
Both start every run from fmi2Reset of the kept instances (fresh ones after a run that did not
end OK). A run's record depends on its request only: the tables do not depend on the number of
workers, the chunking or the order of completion.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import socket
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import AXES, PathArg, fmus
from .config import Config

Record = dict[str, Any]
Request = dict[str, Any]

WORKER_PROGRAM = fmus.WORKER_PROGRAM
METRICS = ("late_rms", "late_max_abs_error", "settling_time", "max_abs_tau", "total_variation")
# A run with the thruster FMU: uuv_master::campaign::ThrusterMetrics (results.thruster_metrics).
THRUSTER_METRICS = ("max_abs_thrust", "energy", "min_alpha")


def worker_program() -> Path:
    """The Rust worker program, by the lookup rule of `uuvfmu.fmus.locate_worker`.

    Returns
    -------
    Path
        $UUV_CAMPAIGN_WORKER, else the current directory's checkout's
        target/release/uuv-campaign-worker, else its target/debug/ one.

    Raises
    ------
    uuvfmu.fmus.NotFoundError
        A FileNotFoundError naming the paths tried and how to build the program.
    """
    return fmus.locate_worker().path


@dataclass(frozen=True)
class Payload:
    """The files every worker needs, by role: plant.fmu, controller.fmu, (with the thrusters)
    thrusters.fmu and (rust) the worker."""
    files: dict[str, bytes]
    digest: str = field(init=False)

    def __post_init__(self) -> None:
        h = hashlib.sha256()
        for name in sorted(self.files):
            h.update(name.encode() + b"\0" + hashlib.sha256(self.files[name]).digest())
        object.__setattr__(self, "digest", h.hexdigest())

    @staticmethod
    def of(master: str, plant_fmu: PathArg, controller_fmu: PathArg,
           thrusters_fmu: PathArg | None = None) -> Payload:
        files = {"plant.fmu": Path(plant_fmu).read_bytes(),
                 "controller.fmu": Path(controller_fmu).read_bytes()}
        if thrusters_fmu is not None:
            files["thrusters.fmu"] = Path(thrusters_fmu).read_bytes()
        if master == "rust":
            files[WORKER_PROGRAM] = worker_program().read_bytes()
        return Payload(files)


# ----------------------------------------------------------------------------- worker side

# A payload folder unused this long is stale (a day: far longer than any pause between the
# chunks of a running campaign, which mark their folder at every chunk).
PAYLOAD_KEEP = 24 * 3600.0


def payload_root() -> Path:
    """This machine's payload folders, one per payload digest."""
    return Path(tempfile.gettempdir()) / f"uuvfmu-campaign-{os.getuid()}"


def prune_payloads(keep: Path, now: float | None = None) -> list[Path]:
    """Removes the payload folders beside `keep` that no chunk has used for PAYLOAD_KEEP
    seconds; returns them. Folders are shared by every campaign with the same files, so one
    in use is never removed: its mark is fresh."""
    now = time.time() if now is None else now
    gone = []
    for d in keep.parent.iterdir():
        try:
            stale = d != keep and d.is_dir() and now - d.stat().st_mtime > PAYLOAD_KEEP
        except FileNotFoundError:   # another worker removed it just now
            continue
        if stale:
            shutil.rmtree(d, ignore_errors=True)
            gone.append(d)
    return gone


def _mark_used(d: Path) -> None:
    try:
        os.utime(d)
    except FileNotFoundError:   # removed as stale: the next chunk writes it again
        pass


def _materialize(p: Payload) -> Path:
    """The payload's files in a folder of this machine (written once, atomically); removes
    the stale folders beside it."""
    d = payload_root() / p.digest[:24]
    d.mkdir(parents=True, exist_ok=True)
    _mark_used(d)
    prune_payloads(d)
    for name, data in p.files.items():
        target = d / name
        if not target.is_file() or target.stat().st_size != len(data):
            tmp = d / f".{name}.{os.getpid()}.{threading.get_ident()}"
            tmp.write_bytes(data)
            if name == WORKER_PROGRAM:
                tmp.chmod(0o755)
            os.replace(tmp, target)
    return d


class _RustMaster:
    """One uuv-campaign-worker process."""

    def __init__(self, d: Path) -> None:
        self.dir = d
        # The client ships its own program: refuse one this machine cannot run, by name.
        fmus.check_runs_here(d / WORKER_PROGRAM, "the campaign's payload")
        self.proc = subprocess.Popen(
            [str(d / WORKER_PROGRAM), str(d / "plant.fmu"), str(d / "controller.fmu")],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.thrusters_fmu = str(d / "thrusters.fmu")

    def alive(self) -> bool:
        return self.proc.poll() is None

    def _wire(self, r: Request) -> Request:
        """A run with the thrusters names this machine's copy of their FMU."""
        return {**r, "thrusters_fmu": self.thrusters_fmu} if "thrusters" in r else r

    def run(self, requests: Sequence[Request]) -> list[Record]:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write("".join(json.dumps(self._wire(r)) + "\n" for r in requests))
        self.proc.stdin.flush()
        out = []
        for r in requests:
            line = self.proc.stdout.readline()
            if not line:
                err = self.proc.stderr.read() if self.proc.stderr else ""
                raise RuntimeError(f"{WORKER_PROGRAM} ended during run {r['run']}: {err.strip()}")
            rep = json.loads(line)
            if rep["run"] != r["run"]:
                raise RuntimeError(f"{WORKER_PROGRAM} answered {rep['run']!r} to {r['run']!r}")
            out.append(rep)
        return out


class _FmpyMaster:
    """fmpy FMU2Slave instances kept between runs, stepped by uuvfmu.master's loop."""

    def __init__(self, d: Path) -> None:
        self.dir = d
        self.plant_fmu, self.controller_fmu = str(d / "plant.fmu"), str(d / "controller.fmu")
        self.thrusters_fmu = str(d / "thrusters.fmu")
        self.slaves: tuple[Any, Any] | None = None
        self.thrusters: Any = None

    def alive(self) -> bool:
        return True

    def _ready(self) -> tuple[Any, Any]:
        from ..master import _adapter
        if self.slaves is not None:
            try:
                self.slaves[0].slave.reset()
                self.slaves[1].slave.reset()
                return self.slaves
            except Exception:
                self._free()
        p = _adapter(self.plant_fmu, "plant")
        c = _adapter(self.controller_fmu, "controller")
        self.slaves = (p, c)
        return p, c

    def _ready_thrusters(self) -> Any:
        from ..master import _adapter
        if self.thrusters is not None:
            try:
                self.thrusters.slave.reset()
                return self.thrusters
            except Exception:
                self._free()
        self.thrusters = _adapter(self.thrusters_fmu, "thrusters")
        return self.thrusters

    def _free(self) -> None:
        for s in (*(self.slaves or ()), *((self.thrusters,) if self.thrusters is not None else ())):
            try:
                s.free()
            except Exception:
                pass
        self.slaves = None
        self.thrusters = None

    def run(self, requests: Sequence[Request]) -> list[Record]:
        return [self._one(r) for r in requests]

    def _one(self, r: Request) -> Record:
        from fmpy.fmi1 import FMICallException

        from ..master import PLANT_OUTPUTS, PLANT_OUTPUTS_MEASURED, _loop, tracking_error
        from ..wiring import controller_parameters
        w0 = time.perf_counter()
        tau_applied = bool(r.get("tau_applied"))
        if tau_applied and "thrusters" not in r:
            return {"run": r["run"], "outcome": "failed",
                    "message": "tau_applied without thrusters_fmu: no thruster FMU to take it from",
                    "steps": None, "metrics": None, "wall_time": 0.0}
        n = int(round(r["t_end"] / r["h"]))
        p = c = thr = None
        measured = bool(r.get("measured"))
        try:
            p, c = self._ready()
            p.initialize(r["t_end"], r["plant"])
            c.initialize(r["t_end"], {**r["controller"], **controller_parameters(tau_applied)})
            if "thrusters" in r:
                thr = self._ready_thrusters()
                thr.initialize(r["t_end"], r["thrusters"])
            rec_p, rec_c, rec_t, _ = _loop(p, c, n, r["h"], r["coupling"] == "jacobi", None, 10.0, thr,
                                           PLANT_OUTPUTS_MEASURED if measured else PLANT_OUTPUTS,
                                           tau_applied=tau_applied)
        except FMICallException as e:
            self._free()
            outcome = "discarded" if e.status == 2 else "failed"
            return {"run": r["run"], "outcome": outcome, "message": f"fmpy: {e}", "steps": None,
                    "metrics": None, "wall_time": time.perf_counter() - w0}
        except Exception as e:
            self._free()
            return {"run": r["run"], "outcome": "failed", "message": f"{type(e).__name__}: {e}",
                    "steps": None, "metrics": None, "wall_time": time.perf_counter() - w0}
        t = np.arange(n + 1) * r["h"]
        # the slaves' own clock, as the Rust master stamps samples: t_0 = 0, t_k = fl(t_(k-1) + h)
        t[1:] = np.arange(n) * r["h"] + r["h"]
        err, tau = rec_c[:, 5:10], rec_c[:, 0:5]
        if measured:
            # the vehicle's true error, as the Rust worker scores it: eta (after eta_meas,
            # eta_dot_meas, eta_ddot_meas, nu in the recorded block) against eta_d
            err = tracking_error(rec_p[:, 20:25], rec_c[:, 15:20])
        out: Record = {"run": r["run"], "outcome": "ok", "message": None, "steps": n,
                       "metrics": metrics(t, err, tau, n * r["h"]), "wall_time": time.perf_counter() - w0}
        if rec_t is not None:
            out["thrusters"] = thruster_metrics(rec_t, r["h"])
        return out


def metrics(t: np.ndarray, e: np.ndarray, tau: np.ndarray, t_end: float) -> dict[str, list[float | None]]:
    """uuv::sim::Metrics of a recorded run, as the Rust worker reports them: the late window is
    t >= t_end / 2 exactly, on the slaves' clock (uuv::sim::MetricsAccumulator); the settling
    time is uuvfmu.master's (None for never). numpy sums pairwise: last bits may differ."""
    from ..master import settling_time
    late = t >= 0.5 * t_end
    settle = settling_time(t, e)
    return {
        "late_rms": np.sqrt(np.mean(e[late] ** 2, axis=0)).tolist(),
        "late_max_abs_error": np.max(np.abs(e[late]), axis=0).tolist(),
        "settling_time": [None if math.isinf(x) else float(x) for x in settle],
        "max_abs_tau": np.max(np.abs(tau), axis=0).tolist(),
        "total_variation": np.sum(np.abs(np.diff(tau, axis=0)), axis=0).tolist(),
    }


def thruster_metrics(rec_t: np.ndarray, h: float) -> dict[str, float]:
    """uuv_master::campaign::ThrusterMetrics of a recorded run's thruster outputs (uuvfmu.master's
    columns: tau, thrust[1..8], power, alpha, roll_moment): as results.thruster_metrics."""
    thrust, power, alpha = rec_t[:, 5:13], rec_t[:, 13], rec_t[:, 14]
    return {"max_abs_thrust": float(np.max(np.abs(thrust))), "energy": float(np.sum(power[:-1]) * h),
            "min_alpha": float(np.min(alpha))}


_LOCAL = threading.local()


def run_chunk(payload: Payload, master: str, requests: list[Request]) -> list[Record]:
    """A Dask task: the runs of one chunk on this worker's kept master."""
    key = (payload.digest, master)
    m = getattr(_LOCAL, "masters", {}).get(key)
    if m is None or not m.alive() or not m.dir.is_dir():
        d = _materialize(payload)
        m = _RustMaster(d) if master == "rust" else _FmpyMaster(d)
        _LOCAL.masters = {**getattr(_LOCAL, "masters", {}), key: m}
    else:
        _mark_used(m.dir)
    try:
        out = m.run(requests)
    except RuntimeError as e:
        # The worker program died: these runs failed; the next chunk starts a new one.
        out = [{"run": r["run"], "outcome": "failed", "message": str(e), "steps": None,
                "metrics": None, "wall_time": 0.0} for r in requests]
    host = f"{socket.gethostname()}:{os.getpid()}"
    for r in out:
        r["worker"] = host
    return out


# ----------------------------------------------------------------------------- client side

def read_records(path: Path) -> dict[str, Record]:
    """The finished runs of runs.jsonl by run id (a torn last line, from a hard stop, is
    ignored: that run is simply not finished)."""
    out: dict[str, Record] = {}
    if not path.is_file():
        return out
    with open(path) as f:
        for line in f:
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                continue
            out.setdefault(r["run"], r)
    return out


def _append(path: Path, records: Iterable[Record]) -> None:
    with open(path, "a") as f:
        for r in records:
            f.write(json.dumps(r, allow_nan=True) + "\n")
        f.flush()
        os.fsync(f.fileno())


@dataclass
class Execution:
    total: int
    computed: int = 0
    interrupted: bool = False
    wall_time: float = 0.0
    workers: int = 0


def execute(config: Config, requests: Sequence[Request], runs_path: Path, payload: Payload, *,
            client: Any = None, scheduler: str | None = None, workers: int = 2,
            progress: bool = True, on_chunk: Callable[[int], None] | None = None) -> Execution:
    """Runs the requests whose run id is not in `runs_path` yet; see the module docs.
    on_chunk(n_recorded): called after each chunk is recorded (tests use it to interrupt
    or to kill a worker). Ctrl-C (KeyboardInterrupt) stops it, keeping what was recorded."""
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    done = read_records(runs_path)
    todo = [r for r in requests if r["run"] not in done]
    ex = Execution(total=len(requests))
    if not todo:
        return ex
    own: list[Any] = []
    t0 = time.perf_counter()
    bar = None
    futures: list[Any] = []
    try:
        if client is None:
            if scheduler:
                client = Client(scheduler)
            else:
                # The scheduler's HTTP endpoint on a free port: with None it still takes 8787
                # (and warns when another cluster, e.g. a second campaign, has it).
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=50)
                own.append(cluster)
                client = Client(cluster)
            own.insert(0, client)
        ex.workers = len(client.scheduler_info()["workers"])
        pay = client.scatter(payload, broadcast=True)
        chunks = [todo[i:i + config.chunk] for i in range(0, len(todo), config.chunk)]
        # pure=False: a chunk is a computation to do, whatever Dask has seen before.
        futures = [client.submit(run_chunk, pay, config.master, ch, pure=False) for ch in chunks]
        bar = tqdm(total=len(todo), unit="run", disable=not progress, smoothing=0.05,
                   desc=f"campaign ({config.master} master, {ex.workers} workers)")
        for fut in as_completed(futures):
            recs = [r for r in fut.result() if r["run"] not in done]
            _append(runs_path, recs)
            for r in recs:
                done[r["run"]] = r
            ex.computed += len(recs)
            bar.update(len(recs))
            if on_chunk is not None:
                on_chunk(ex.computed)
    except KeyboardInterrupt:
        ex.interrupted = True
        for f in futures:
            f.cancel()
    finally:
        if bar is not None:
            bar.close()
        for o in own:
            try:
                o.close()
            except Exception:
                pass
        ex.wall_time = time.perf_counter() - t0
    return ex


def flat(record: Record, thrusters: bool = False) -> dict[str, Any]:
    """A run record's metric columns: <metric>_<axis> (settling_time None = inf: never
    settles; every metric NaN when the run did not end OK) and worst_late_rms; with
    `thrusters`, the THRUSTER_METRICS too."""
    m = record.get("metrics")
    out: dict[str, Any] = {}
    for name in METRICS:
        vals = m[name] if m else [math.nan] * len(AXES)
        for ax, x in zip(AXES, vals):
            out[f"{name}_{ax}"] = math.inf if x is None else float(x)
    out["worst_late_rms"] = max(out[f"late_rms_{ax}"] for ax in AXES) if m else math.nan
    if thrusters:
        t = record.get("thrusters") if m else None
        for name in THRUSTER_METRICS:
            out[name] = float(t[name]) if t else math.nan
    return out
