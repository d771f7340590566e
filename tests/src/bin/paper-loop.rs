//! `paper-loop`: the paper's closed loop (100 s at 1 ms) through two packaged FMUs, with the
//! harness's master ([`ClosedLoop`]), printing the run's fingerprint
//! ([`uuv::sim::TrajectoryHash`]) instead of the run. Built for every host platform the FMUs
//! carry binaries for (`scripts/cross-hosts`), it is how `tests/tests/platforms.rs` checks
//! that the win64 DLLs under wine and the aarch64 libraries under qemu give the linux64 bits.
//!
//! ```text
//! paper-loop <2|3> <plant.fmu> <controller.fmu> <ftdsmc|pd>
//! ```
//!
//! The FMI importer picks the binary of the platform this program was built for
//! (`binaries/win64/` for a Windows build, `binaries/aarch64-linux/` for an aarch64 one).
//! Output, one line each: `block <k> <hash>` with the fingerprint of the samples so far after
//! every 1000th step (so a difference is located to a second of simulated time), then
//! `run <samples> <hash>` for the whole run t_0 .. t_N.

use std::path::Path;
use std::process::ExitCode;

use uuv::sim::{SimConfig, TrajectoryHash};
use uuv_fmu_tests::fmi3::{Fmu3, paper_instances3};
use uuv_fmu_tests::{ClosedLoop, CsSlave, Fmu, Status, controller, paper_instances};

const USAGE: &str = "usage: paper-loop <2|3> <plant.fmu> <controller.fmu> <ftdsmc|pd>";

/// Samples per `block` line: one second of simulated time at the paper's 1 ms.
const BLOCK: usize = 1000;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("paper-loop: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let [version, plant, controller, law] = args else {
        return Err(USAGE.into());
    };
    let (mode, config) = match law.as_str() {
        "ftdsmc" => (controller::MODE_FTDSMC, SimConfig::paper_ftdsmc()),
        "pd" => (controller::MODE_PD, SimConfig::paper_pd()),
        other => return Err(format!("unknown control law {other:?}; {USAGE}")),
    };
    let (plant, controller) = (Path::new(plant), Path::new(controller));
    match version.as_str() {
        "2" => {
            let (p, c) = paper_instances(&Fmu::open(plant)?, &Fmu::open(controller)?, mode, "");
            fingerprint(ClosedLoop::new(p, c, config.h), config.steps())
        }
        "3" => {
            let (pf, cf) = (Fmu3::open(plant)?, Fmu3::open(controller)?);
            let (p, c) = paper_instances3(&pf, &cf, mode, "");
            fingerprint(ClosedLoop::new(p, c, config.h), config.steps())
        }
        other => Err(format!("unknown FMI version {other:?}; {USAGE}")),
    }
}

/// Runs `n` steps and the last sample, printing the fingerprints.
fn fingerprint<P: CsSlave, C: CsSlave>(mut lp: ClosedLoop<P, C>, n: usize) -> Result<(), String> {
    let failed = |(what, _): (String, Status)| what;
    let mut hash = TrajectoryHash::default();
    for k in 1..=n {
        hash.push(lp.step().map_err(failed)?);
        if k % BLOCK == 0 {
            println!("block {k} {:016x}", hash.value());
        }
    }
    hash.push(lp.sample().map_err(failed)?);
    println!("run {} {:016x}", n + 1, hash.value());
    Ok(())
}
