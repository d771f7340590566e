//! The campaign worker against a minimal C host, side by side (BENCHMARKS.md, "The campaign
//! worker against a minimal C host"): the paper's FTDSMC closed loop, 100 s at 1 ms, through
//! the packaged FMI 2.0 plant and controller, once in `uuv-campaign-worker` (the reported wall
//! time of a 100 s request less that of a one-step request, over the steps between) and once in `bench/c/closed_loop.c` (the same calls on
//! fixed arrays, dlopen'ed from the same .fmu files' libraries), alternating, `REPEATS` times;
//! beside them the bench's Rust host `uuv_bench::FmuClosedLoop` (the same calls through
//! `fmu_host`, no metrics), which shows how much of the difference is the master's own work.
//!
//! ```text
//! scripts/dist                                   # the FMUs and the wheels' worker
//! cargo run --release -p uuv-bench --bin worker_vs_c [-- REPEATS [WORKER]]
//! ```
//!
//! WORKER defaults to the worker the x86_64 wheel carries (scripts/dist builds it in
//! `target/fmu-build`, `[profile.fmu]`). The C host is compiled with `cc -O2`. Prints each
//! pair and the medians, and the ratio worker / C host of the medians.

use std::hint::black_box;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

use fmu_host::fmi2::Fmu;
use fmu_host::workspace::{fmu_path, workspace_root};
use uuv_bench::{FmuClosedLoop, FmuPair, Mode, controller_instance, plant_instance};
use uuv_fmu_vr::{controller, plant};

const H: f64 = 1e-3;
const STEPS: usize = 100_000;
/// The values the Rust master reads per step (`uuv_master`'s PLANT_OUTPUTS and
/// CONTROLLER_OUTPUTS): eta, eta_dot, eta_ddot, nu, tau_d; tau, e, s, eta_d.
const PLANT_OUTPUTS: usize = 25;
const CONTROLLER_OUTPUTS: usize = 20;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn compile_c_host(root: &Path) -> PathBuf {
    let out = root.join("target/bench-c");
    std::fs::create_dir_all(&out).expect("target/bench-c");
    let exe = out.join("closed_loop");
    let src = root.join("bench/c/closed_loop.c");
    let ok = Command::new("cc")
        .args(["-O2", "-std=c99", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(&exe)
        .arg(&src)
        .arg("-ldl")
        .status()
        .expect("cc");
    assert!(ok.success(), "cc {} failed", src.display());
    exe
}

/// One run of the C host: its ns per step.
fn c_host(exe: &Path, p: &Fmu, c: &Fmu) -> f64 {
    let args: Vec<String> = vec![
        p.library_path().display().to_string(),
        p.guid().to_owned(),
        c.library_path().display().to_string(),
        c.guid().to_owned(),
        STEPS.to_string(),
        H.to_string(),
        "1".into(),
        plant::vr::ETA.to_string(),
        PLANT_OUTPUTS.to_string(),
        plant::vr::TAU.to_string(),
        controller::vr::ETA.to_string(),
        controller::vr::TAU.to_string(),
        CONTROLLER_OUTPUTS.to_string(),
        controller::vr::E.to_string(),
    ];
    let out = Command::new(exe).args(&args).output().expect("the C host");
    assert!(
        out.status.success(),
        "C host: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("ns_per_step "))
        .expect("ns_per_step");
    line.trim().parse().unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let repeats: usize = args.first().map_or(7, |a| a.parse().expect("REPEATS"));
    let root = workspace_root();
    let worker = args.get(1).map_or_else(
        || root.join("target/fmu-build/x86_64-unknown-linux-gnu/fmu/uuv-campaign-worker"),
        PathBuf::from,
    );
    assert!(
        worker.is_file(),
        "{} missing: run scripts/dist",
        worker.display()
    );
    let (pf, cf) = (fmu_path(plant::ID), fmu_path(controller::ID));
    // Unpacked by the host; the C host loads the libraries from there.
    let (p, c) = (Fmu::load_path(&pf), Fmu::load_path(&cf));
    let exe = compile_c_host(&root);

    let mut proc = Command::new(&worker)
        .arg(&pf)
        .arg(&cf)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the worker");
    let mut stdin = proc.stdin.take().unwrap();
    let mut stdout = BufReader::new(proc.stdout.take().unwrap());
    // One request of `steps` steps: its reported wall time [s].
    let mut request = |k: usize, steps: usize| -> f64 {
        let req = format!(
            "{{\"run\": \"{k}\", \"t_end\": {}, \"h\": {H}, \"controller\": {{\"mode\": {}}}}}\n",
            steps as f64 * H,
            controller::MODE_FTDSMC
        );
        stdin.write_all(req.as_bytes()).unwrap();
        stdin.flush().unwrap();
        let mut line = String::new();
        stdout.read_line(&mut line).unwrap();
        let rep: serde_json::Value = serde_json::from_str(&line).expect("a report");
        assert_eq!(rep["outcome"], "ok", "{line}");
        assert_eq!(rep["steps"], steps, "{line}");
        rep["wall_time"].as_f64().unwrap()
    };
    // A run's wall time includes fmi2Reset, initialization and the parameters (about a
    // millisecond), which the C host's clock leaves out: the time per step is the difference
    // of a full run and a one-step run, over the steps between them.
    let mut worker_run = |k: usize| -> f64 {
        let full = request(k, STEPS);
        let one = request(k, 1);
        (full - one) * 1e9 / (STEPS - 1) as f64
    };
    // The bench's own Rust host over the same C ABI (fmu_host, 20 + 20 values read, no
    // metrics, no records): where the worker's time goes, between the C host and the worker.
    let pair = FmuPair::<Fmu>::load().expect("the packaged FMUs");
    let rust_host = || -> f64 {
        let mut lp = FmuClosedLoop::new(&pair, Mode::Ftdsmc, STEPS as f64 * H).expect("instances");
        let t0 = Instant::now();
        black_box(lp.run(STEPS as u64).expect("the loop"));
        t0.elapsed().as_secs_f64() * 1e9 / STEPS as f64
    };
    // The master's loop alone (uuv_master::ClosedLoop: its 25 + 20 values and a Sample per
    // step, without the worker's metrics).
    let master = || -> f64 {
        let t_end = Some(STEPS as f64 * H);
        let pi = plant_instance(&pair.plant, "plant", t_end, None).expect("plant");
        let ci = controller_instance(&pair.controller, "controller", t_end, Mode::Ftdsmc)
            .expect("controller");
        let mut lp = uuv_master::ClosedLoop::new(pi, ci, H);
        let t0 = Instant::now();
        for _ in 0..STEPS {
            black_box(lp.step().expect("the loop"));
        }
        t0.elapsed().as_secs_f64() * 1e9 / STEPS as f64
    };
    // A warm-up of each, then the rounds.
    worker_run(0);
    c_host(&exe, &p, &c);
    rust_host();
    master();
    let mut t: [Vec<f64>; 4] = Default::default();
    for k in 0..repeats {
        let r = [
            worker_run(k + 1),
            c_host(&exe, &p, &c),
            rust_host(),
            master(),
        ];
        println!(
            "run {k}: worker {:.1} ns/step, C host {:.1}, Rust host {:.1}, master loop {:.1}",
            r[0], r[1], r[2], r[3]
        );
        for (v, x) in t.iter_mut().zip(r) {
            v.push(x);
        }
    }
    drop(stdin);
    let _ = proc.wait();
    let [mw, mc, mr, mm] = t.map(|mut v| median(&mut v));
    println!(
        "median of {repeats} (ns/step): C host {mc:.1}, Rust host {mr:.1} ({:.3}), master loop \
         {mm:.1} ({:.3}), worker {mw:.1} ({:.3}); in parentheses: / C host (FTDSMC, paper \
         scenario, 100 s at 1 ms)",
        mr / mc,
        mm / mc,
        mw / mc
    );
}
