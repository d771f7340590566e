//! `uuv-campaign-worker`: the campaign's closed-loop runs through the packaged FMI 2.0 FMUs,
//! one JSON line in, one JSON line out (`uuv_master::campaign`). `uuvfmu campaign` starts one
//! per Dask worker and keeps it for the worker's life, so the FMUs are unpacked and loaded
//! once and every run starts from `fmi2Reset`.
//!
//! ```text
//! uuv-campaign-worker <plant.fmu> <controller.fmu>
//!   stdin:  {"run": "17/ftdsmc", "t_end": 100.0, "h": 0.001, "plant": {"m": 12.1, ...},
//!            "controller": {"mode": 1}}                               (one request a line)
//!   stdout: {"run": "17/ftdsmc", "outcome": "ok", "metrics": {...}, ...}   (one report a line)
//! ```
//!
//! A request may add the thruster FMU between the controller and the plant,
//! `"thrusters_fmu": "/path/uuv_thrusters.fmu", "thrusters": {"thruster_failed": 3}` (its
//! report then has `"thrusters": {"max_abs_thrust": ..., "energy": ..., "min_alpha": ...}`),
//! and `"measured": true` to feed the controller the plant's measured outputs.
//!
//! It exits when stdin closes (its Dask worker ended). A line that is not a request gets a
//! report with run "" and outcome "failed" naming the error.

use std::io::{BufRead, Write};
use std::path::Path;
use std::process::ExitCode;

use uuv_master::campaign::{Outcome, RunReport, RunRequest, Worker};

const USAGE: &str = "usage: uuv-campaign-worker <plant.fmu> <controller.fmu>";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [plant, controller] = args.as_slice() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let mut worker = match Worker::open(Path::new(plant), Path::new(controller)) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("uuv-campaign-worker: {e}");
            return ExitCode::FAILURE;
        }
    };
    let (stdin, stdout) = (std::io::stdin(), std::io::stdout());
    let mut out = stdout.lock();
    for line in stdin.lock().lines() {
        let Ok(line) = line else { break };
        if line.trim().is_empty() {
            continue;
        }
        let report = match serde_json::from_str::<RunRequest>(&line) {
            Ok(req) => worker.run(&req),
            Err(e) => RunReport {
                run: String::new(),
                outcome: Outcome::Failed,
                message: Some(format!("not a run request: {e}")),
                steps: 0,
                metrics: None,
                wall_time: 0.0,
                thrusters: None,
            },
        };
        let text = serde_json::to_string(&report).expect("a report serializes");
        // A closed stdout means the caller is gone: stop.
        if writeln!(out, "{text}").and_then(|()| out.flush()).is_err() {
            break;
        }
    }
    ExitCode::SUCCESS
}
