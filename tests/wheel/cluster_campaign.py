"""The 40-run campaign on a real Dask cluster whose processes have only the wheel: run by the
Python of a virtual environment that holds only the uuvfmu wheel and its dependencies (see
test_wheel.py), from a folder outside any checkout, with cargo, rustc and zig off PATH.

Starts `dask scheduler` and `dask worker` (two worker processes, one thread each, under a
nanny) from that environment, runs `uuvfmu campaign --scheduler ADDRESS` against it, kills
one worker process with SIGKILL as soon as the first run is recorded, waits for the command,
and prints a JSON summary: its exit status and output, the killed pid and how many runs were
recorded then, the worker pids before and after,
and the run ids recorded in runs.jsonl (each must appear once).

usage: python cluster_campaign.py CONFIG.toml OUT_DIR
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from dask.distributed import Client

BIN = Path(sys.executable).parent


def _scheduler(folder: Path) -> tuple[subprocess.Popen[bytes], str]:
    sched_file = folder / "scheduler.json"
    proc = subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
                             "--scheduler-file", str(sched_file), "--no-dashboard"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while True:
        if proc.poll() is not None or time.monotonic() > deadline:
            raise RuntimeError("the dask scheduler did not start")
        try:
            return proc, str(json.loads(sched_file.read_text())["address"])
        except (OSError, ValueError, KeyError):   # written in more than one step
            time.sleep(0.1)


def _recorded(runs: Path) -> list[str]:
    try:
        lines = runs.read_text().splitlines()
    except FileNotFoundError:
        return []
    return [json.loads(line)["run"] for line in lines if line.endswith("}")]


def main(config_file: str, out_dir: str) -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    scheduler, address = _scheduler(out)
    workers = subprocess.Popen([str(BIN / "dask"), "worker", address, "--nworkers", "2", "--nthreads", "1",
                                "--host", "127.0.0.1", "--no-dashboard"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        with Client(address) as client:
            client.wait_for_workers(2, timeout=120)
            before = sorted(client.run(os.getpid).values())
            campaign = out / "campaign"
            cmd = subprocess.Popen([str(BIN / "uuvfmu"), "campaign", "--config", config_file, "--out",
                                    str(campaign), "--scheduler", address, "--no-progress"],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            killed: list[int] = []
            at_kill = 0
            while cmd.poll() is None and not killed:
                at_kill = len(_recorded(campaign / "runs.jsonl"))
                if at_kill:
                    os.kill(before[0], signal.SIGKILL)
                    killed.append(before[0])
                time.sleep(0.005)
            stdout, stderr = cmd.communicate(timeout=900)
            client.wait_for_workers(2, timeout=120)
            after = sorted(client.run(os.getpid).values())
        print(json.dumps({"status": cmd.returncode, "stdout": stdout, "stderr": stderr, "killed": killed,
                          "recorded_at_kill": at_kill, "before": before, "after": after, "recorded": _recorded(campaign / "runs.jsonl")}))
        return 0
    finally:
        for p in (workers, scheduler):
            p.send_signal(signal.SIGINT)
        for p in (workers, scheduler):
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


if __name__ == "__main__":
    raise SystemExit(main(*sys.argv[1:]))
