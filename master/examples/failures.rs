//! The paper scenario through the packaged FMUs with the thruster FMU between controller and
//! plant, for every layout and single failure, from the start and during the run, with both
//! controllers and each actuation: direct allocation, prioritized allocation, prioritized
//! allocation with the thrusters' `tau_alloc` wired to the controller's `tau_applied`
//! (docs/DEMO.md, "Failures"; docs/MODEL.md, "What the thrusters can hold").
//!
//! ```text
//! cargo run --release -p uuv-master --example failures -- [OUT_DIR]
//! ```
//!
//! reads target/fmu/{uuv_plant,uuv_controller,uuv_thrusters}.fmu (scripts/build-fmus) and
//! writes OUT_DIR/failures.csv (default docs/figures) and prints the Markdown tables.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use uuv_master::campaign::{Outcome, RunReport, RunRequest, Worker};

/// The communication step [s].
const H: f64 = 1e-3;
/// When a failure during the run happens, and how long until the allocator knows.
const FAILURE_TIME: f64 = 30.0;
const DETECTION_DELAY: f64 = 0.5;

#[derive(Clone, Copy)]
struct Actuation {
    name: &'static str,
    allocation: i32,
    tau_applied: bool,
}

const ACTUATIONS: [Actuation; 3] = [
    Actuation {
        name: "direct",
        allocation: 1,
        tau_applied: false,
    },
    Actuation {
        name: "prioritized",
        allocation: 2,
        tau_applied: false,
    },
    Actuation {
        name: "prioritized + tau_applied",
        allocation: 2,
        tau_applied: true,
    },
];

struct Row {
    layout: &'static str,
    failed: usize,
    from_start: bool,
    controller: &'static str,
    actuation: &'static str,
    report: RunReport,
}

impl Row {
    /// The worst axis's late RMS and its index, or None for a run that did not end.
    fn worst(&self) -> Option<(usize, f64)> {
        let m = self.report.metrics.as_ref()?;
        (0..5)
            .map(|i| (i, m.late_rms[i]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }

    fn cell(&self) -> String {
        const AXES: [&str; 5] = ["x", "y", "z", "theta", "psi"];
        match (&self.report.outcome, self.report.metrics.as_ref()) {
            (Outcome::Ok, Some(m)) => {
                let (i, rms) = self.worst().unwrap();
                format!("{rms:.2e} ({}) / {:.3}", AXES[i], m.max_abs_error[3])
            }
            (Outcome::Discarded, _) => {
                format!("capsizes at {:.2} s", self.report.steps as f64 * H)
            }
            _ => format!(
                "failed: {}",
                self.report.message.clone().unwrap_or_default()
            ),
        }
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let fmu = |id: &str| root.join("target/fmu").join(format!("{id}.fmu"));
    let out: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("docs/figures"));
    let mut worker = Worker::open(&fmu("uuv_plant"), &fmu("uuv_controller"))
        .unwrap_or_else(|e| panic!("{e} (build the FMUs with scripts/build-fmus)"));
    let thrusters = fmu("uuv_thrusters");

    let mut rows = Vec::new();
    for (layout, id, count) in [("BlueROV2 Heavy", 1, 8), ("five thrusters", 2, 5)] {
        for failed in 0..=count {
            for from_start in [true, false] {
                if failed == 0 && !from_start {
                    continue;
                }
                for (controller, mode) in [("FTDSMC", 1), ("PD", 2)] {
                    for a in ACTUATIONS {
                        // PD has no anti-windup: tau_applied changes nothing for it.
                        if mode == 2 && a.tau_applied {
                            continue;
                        }
                        let mut thr = serde_json::json!({
                            "layout": id,
                            "thruster_failed": failed,
                            "allocation": a.allocation,
                        });
                        if !from_start {
                            thr["failure_time"] = FAILURE_TIME.into();
                            thr["detection_delay"] = DETECTION_DELAY.into();
                        }
                        let req: RunRequest = serde_json::from_value(serde_json::json!({
                            "run": format!("{layout}/{failed}/{controller}/{}", a.name),
                            "t_end": 100.0,
                            "h": H,
                            "controller": {"mode": mode},
                            "thrusters_fmu": thrusters,
                            "thrusters": thr,
                            "tau_applied": a.tau_applied,
                        }))
                        .unwrap();
                        let report = worker.run(&req);
                        eprintln!(
                            "{}: {:?} ({:.2} s)",
                            req.run, report.outcome, report.wall_time
                        );
                        rows.push(Row {
                            layout,
                            failed,
                            from_start,
                            controller,
                            actuation: a.name,
                            report,
                        });
                    }
                }
            }
        }
    }

    let mut csv = String::from(
        "layout,failed_thruster,failure_time,detection_delay,controller,actuation,outcome,\
         end_time,worst_late_rms,worst_axis,max_abs_pitch_error\n",
    );
    for r in &rows {
        let (ft, dd) = if r.from_start {
            (0.0, 0.0)
        } else {
            (FAILURE_TIME, DETECTION_DELAY)
        };
        let (rms, axis) = r.worst().map_or((String::new(), String::new()), |(i, x)| {
            (format!("{x:e}"), (i + 1).to_string())
        });
        let pitch = r
            .report
            .metrics
            .as_ref()
            .map_or(String::new(), |m| format!("{:e}", m.max_abs_error[3]));
        writeln!(
            csv,
            "{},{},{ft},{dd},{},{},{:?},{},{rms},{axis},{pitch}",
            r.layout,
            r.failed,
            r.controller,
            r.actuation,
            r.report.outcome,
            r.report.steps as f64 * H,
        )
        .unwrap();
    }
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("failures.csv"), csv).unwrap();

    // One table per layout and timing: a row per failed thruster, a column per controller
    // and actuation.
    let columns: Vec<(&str, &str)> = [
        ("FTDSMC", 0),
        ("FTDSMC", 1),
        ("FTDSMC", 2),
        ("PD", 0),
        ("PD", 1),
    ]
    .iter()
    .map(|&(c, a)| (c, ACTUATIONS[a].name))
    .collect();
    for layout in ["BlueROV2 Heavy", "five thrusters"] {
        for from_start in [true, false] {
            println!(
                "\n{layout}, {}:\n",
                if from_start {
                    "failed from t = 0".to_owned()
                } else {
                    format!("failing at t = {FAILURE_TIME} s, detected {DETECTION_DELAY} s later")
                }
            );
            let mut head = String::from("| failed |");
            let mut rule = String::from("|---|");
            for (c, a) in &columns {
                write!(head, " {c}, {a} |").unwrap();
                rule.push_str("---|");
            }
            println!("{head}\n{rule}");
            let failures: Vec<usize> = rows
                .iter()
                .filter(|r| r.layout == layout && r.from_start == from_start)
                .map(|r| r.failed)
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect();
            for f in failures {
                let mut line = format!(
                    "| {} |",
                    if f == 0 {
                        "none".into()
                    } else {
                        format!("T{f}")
                    }
                );
                for (c, a) in &columns {
                    let r = rows.iter().find(|r| {
                        r.layout == layout
                            && r.from_start == from_start
                            && r.failed == f
                            && r.controller == *c
                            && r.actuation == *a
                    });
                    write!(line, " {} |", r.map_or(String::new(), Row::cell)).unwrap();
                }
                println!("{line}");
            }
        }
    }
}
