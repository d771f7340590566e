"""The closed loop through the FMUs with the fmpy master (docs/ARCHITECTURE.md protocol),
100 s at 1 ms, compared with the paper's claims (docs/MODEL.md, "The paper scenario") and with the plain
Rust library's closed loop.

Contract with the Rust side (not yet there when this was written):
  cargo run --release -p uuv --example paper -- --csv <dir>
writes <dir>/ftdsmc.csv and <dir>/pd.csv with a header line and the columns
  t, eta_d_i, eta_i, e_i, tau_i, s_i[, nu_i]   (i = 1..5, any order, full precision)
one row per t_k = k h, k = 0..N (the last one read, not stepped from: uuv::sim::simulate),
recording the values of protocol steps 1-2 at t_k, exactly
as results/ftdsmc.csv from `uuvfmu demo` (scripts/demo). Equality: |fmu - rust| <= 1e-9 (1 + |rust|)
for every column, every row.
"""
import shutil
import subprocess

import numpy as np
import pytest

from conftest import H, REPO, T_END, timed
from uuvfmu import master, results

TOL_EQ = 1e-9


def test_time_grid_and_error_definition(ftdsmc_run):
    r = ftdsmc_run
    n = int(round(T_END / H))
    assert len(r.t) == n + 1                               # t_0 .. t_N, like uuv::sim
    assert np.array_equal(r.t, np.arange(n + 1) * H)      # t_k = k h, not accumulated
    assert np.allclose(r.e, r.eta - r.eta_d, atol=1e-12, rtol=0)
    # eta(0) = 0 and the paper reference at t = 0: e(0) = [0, -1, -1, 0.2, -0.2]
    assert np.allclose(r.e[0], [0.0, -1.0, -1.0, 0.2, -0.2], atol=1e-12)


def test_everything_finite(ftdsmc_run, pd_run):
    for r in (ftdsmc_run, pd_run):
        for name in ("eta", "eta_d", "e", "tau", "s", "nu"):
            assert np.all(np.isfinite(getattr(r, name))), name


def test_ftdsmc_late_rms_below_1e_4(ftdsmc_run):
    rms = ftdsmc_run.metrics["late_rms"]
    print("FTDSMC late RMS", rms)
    assert np.all(rms < 1e-4), rms


def test_ftdsmc_error_below_0_02_after_3_s(ftdsmc_run):
    r = ftdsmc_run
    worst = np.max(np.abs(r.e[r.t >= 3.0]), axis=0)
    print("FTDSMC max |e| for t >= 3 s", worst, "settling", r.metrics["settling_time"])
    assert np.all(worst < 0.02), worst


def test_pd_at_least_50_times_worse(ftdsmc_run, pd_run):
    f, p = ftdsmc_run.metrics["late_rms"], pd_run.metrics["late_rms"]
    print("PD late RMS", p, "ratio PD/FTDSMC", p / f)
    assert np.all(p >= 50.0 * f), p / f


def test_metrics_helpers():
    t = np.arange(10) * 0.5
    e = np.zeros((10, 5))
    e[:4, 1] = 1.0
    e[:, 2] = 1.0
    st = master.settling_time(t, e)
    assert st[0] == 0.0 and st[1] == 2.0 and st[2] == np.inf
    rms = master.late_rms(t, e, t_from=2.5)
    assert rms[2] == 1.0 and rms[1] == 0.0


@pytest.fixture(scope="module")
def rust_csv(tmp_path_factory):
    cargo = shutil.which("cargo")
    assert cargo, "cargo not on PATH: the Rust comparison needs it"
    out = tmp_path_factory.mktemp("rust_paper")
    with timed("cargo run --release -p uuv --example paper"):
        p = subprocess.run([cargo, "run", "--release", "-q", "-p", "uuv", "--example", "paper", "--",
                            "--csv", str(out)], cwd=REPO, capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, f"cargo example failed:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    return out


@pytest.mark.parametrize("name", ["ftdsmc", "pd"])
def test_equals_rust_library(name, rust_csv, request):
    r = request.getfixturevalue(f"{name}_run")
    path = rust_csv / f"{name}.csv"
    assert path.is_file(), f"{path} not written by the Rust example"
    rust = results.read_csv(path)
    assert len(rust["t"]) == len(r.t), (len(rust["t"]), len(r.t))
    assert np.allclose(rust["t"], r.t, rtol=0, atol=1e-12)
    for block in results.CSV_BLOCKS:
        if block == "nu" and block not in rust:
            continue
        assert block in rust, f"{path}: no columns {block}_1..5"
        d = np.abs(getattr(r, block) - rust[block])
        bound = TOL_EQ * (1.0 + np.abs(rust[block]))
        k, i = np.unravel_index(np.argmax(d - bound), d.shape)
        assert np.all(d <= bound), (f"{name} {block}_{i + 1}: |fmu - rust| = {d[k, i]:.3e} at t = {r.t[k]:.3f} "
                                    f"(max over all {d.max():.3e})")
