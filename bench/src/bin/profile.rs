//! Runs N one-millisecond steps of one variant, for instruction counting with
//! `valgrind --tool=callgrind` (deterministic, unlike wall time):
//!
//! ```text
//! scripts/build-fmus                          # the packaged FMUs under test (target/fmu)
//! cargo build --release -p uuv-bench --bin profile
//! valgrind --tool=callgrind --toggle-collect='*measured*' target/release/profile pd-fmu 10000
//! ```
//!
//! `profile plant-fmu 2000 8`: 8 RK4 sub-steps per step. Variants: plant-direct, plant-fmu, ftdsmc-direct, ftdsmc-fmu, pd-direct, pd-fmu,
//! loop-direct, loop-fmu (the FTDSMC closed loop), and the floors of `uuv_bench::floor`:
//! floor-plant, floor-controller, checked-plant, checked-controller. `plant-fmu-noise`: plant-fmu
//! with the Gauss-Markov current and the measurement noise on every channel switched on.
//!
//! `alloc-{heavy,five}-{direct,prioritized}-{within,saturated}`: one thruster allocation per
//! step, direct or prioritized, on fixed commands within the limits or saturating.
//!
//! FMI 3.0 (the same shared libraries, packaged as FMI 3.0 in `target/fmu/fmi3/`): plant-fmu3, ftdsmc-fmu3,
//! pd-fmu3, loop-fmu3, pd-loop-fmu, pd-loop-fmu3, and both closed loops in one run,
//! `loops-fmi2-fmi3` (FTDSMC) and `pd-loops-fmi2-fmi3`: FMI 2.0 inside `measured_fmi2`, then
//! FMI 3.0 inside `measured_fmi3`, whose inclusive counts are read with
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='*measured*' --callgrind-out-file=cg.out \
//!     target/release/profile loops-fmi2-fmi3 100000
//! callgrind_annotate --inclusive=yes cg.out | grep measured_fmi
//! ```
//!
//! Every FMI 3.0 variant first checks that the FMI 3.0 closed loop gives the same bits as the
//! FMI 2.0 one (1,000 steps, outside the measured part).

use std::hint::black_box;

use uuv::plant::PlantConfig;
use uuv::thrusters::{AllocationMethod, Allocator, ThrusterConfig, ThrusterLayout};
use uuv_bench::floor::{Checked, CheckedCalls, FMI_OK, Floor, FloorCalls};
use uuv_bench::{
    Calls, DirectController, DirectPlant, Fmu, FmuClosedLoop, FmuClosedLoop3, FmuController,
    FmuController3, FmuPlant, FmuPlant3, Fmus, Fmus3, H, Host, Mode, Recorded, direct_closed_loop,
    fmi3_loop_equals_fmi2, plant_vr,
};
use uuv_fmu_vr::consecutive;

/// The measured part: `valgrind --tool=callgrind --toggle-collect='*measured*'` counts only
/// this (set-up and the recorded inputs excluded).
#[inline(never)]
fn measured(n: usize, mut f: impl FnMut(usize)) {
    for k in 0..n {
        f(k);
    }
}

/// The FMI 2.0 closed loop of `loops-fmi2-fmi3` (counted on its own by callgrind_annotate).
#[inline(never)]
fn measured_fmi2(lp: &mut FmuClosedLoop, n: u64) -> [f64; 5] {
    lp.run(n).unwrap()
}

/// The FMI 3.0 closed loop of `loops-fmi2-fmi3`.
#[inline(never)]
fn measured_fmi3(lp: &mut FmuClosedLoop3, n: u64) -> [f64; 5] {
    lp.run(n).unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: profile VARIANT STEPS [SUBSTEPS] (VARIANT: plant-direct plant-fmu \
                 plant-fmu-noise ftdsmc-direct \
                 ftdsmc-fmu pd-direct pd-fmu loop-direct loop-fmu floor-plant floor-controller \
                 checked-plant checked-controller plant-fmu3 ftdsmc-fmu3 pd-fmu3 loop-fmu3 \
                 pd-loop-fmu pd-loop-fmu3 loops-fmi2-fmi3 pd-loops-fmi2-fmi3 \
                 alloc-{heavy,five}-{direct,prioritized}-{within,saturated})";
    let (Some(variant), Some(n)) = (
        args.get(1),
        args.get(2).and_then(|s| s.parse::<usize>().ok()),
    ) else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    // plant variants: optional third argument, the number of RK4 sub-steps per 1 ms step
    let substeps: u32 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let fmus = Fmus::load().unwrap_or_else(|e| panic!("{e}"));
    let mode = if variant.starts_with("pd") {
        Mode::Pd
    } else {
        Mode::Ftdsmc
    };
    let fmus3 = Fmus3::load().unwrap_or_else(|e| panic!("{e}"));
    if variant.contains("fmu3") || variant.contains("fmi3") {
        fmi3_loop_equals_fmi2(&fmus, &fmus3, mode, 1000).unwrap_or_else(|e| panic!("{e}"));
    }
    let rec = Recorded::paper(mode, n.clamp(1, 100_000));
    let m = rec.tau.len();
    match variant.as_str() {
        "plant-direct" => {
            let config = PlantConfig {
                max_step: H / substeps as f64,
                ..Default::default()
            };
            let mut p = DirectPlant::new(&config, H);
            measured(n, |k| {
                black_box(p.step(&rec.tau[k % m]));
            });
        }
        "plant-fmu" => {
            let mut p = FmuPlant::new(&fmus.plant, H, Some(H / substeps as f64)).unwrap();
            measured(n, |k| {
                black_box(p.step(&rec.tau[k % m]));
            });
        }
        "plant-fmu-noise" => {
            // Every random path of a step: the current's Gauss-Markov part (3 draws) and the
            // noise of the 15 measured outputs (15 draws).
            let inst = fmus
                .plant
                .initialized("plant", None, |p| {
                    p.set(&[Fmu::MAX_STEP], &[H / substeps as f64])?;
                    p.set(&consecutive::<3>(plant_vr::CURRENT_GM_STD), &[0.05; 3])?;
                    for std in [
                        plant_vr::ETA_NOISE_STD,
                        plant_vr::ETA_DOT_NOISE_STD,
                        plant_vr::ETA_DDOT_NOISE_STD,
                    ] {
                        p.set(&consecutive::<5>(std), &[0.01; 5])?;
                    }
                    Ok(())
                })
                .unwrap();
            let mut p = FmuPlant::<Fmu> {
                inst,
                out: [0.0; 20],
                k: 0,
                h: H,
            };
            measured(n, |k| {
                black_box(p.step(&rec.tau[k % m]));
            });
        }
        "ftdsmc-direct" | "pd-direct" => {
            let mut c = DirectController::new(mode, H);
            measured(n, |k| {
                black_box(c.step(&rec.meas[k % m]));
            });
        }
        "ftdsmc-fmu" | "pd-fmu" => {
            let mut c = FmuController::new(&fmus.controller, mode, H).unwrap();
            measured(n, |k| {
                black_box(c.step(&rec.inputs[k % m]));
            });
        }
        "loop-direct" => {
            measured(1, |_| {
                black_box(direct_closed_loop(Mode::Ftdsmc, n as u64));
            });
        }
        "loop-fmu" | "pd-loop-fmu" => {
            let mut lp = FmuClosedLoop::new(&fmus, mode, n as f64 * H).unwrap();
            measured(1, |_| {
                black_box(lp.run(n as u64).unwrap());
            });
        }
        "loop-fmu3" | "pd-loop-fmu3" => {
            let mut lp = FmuClosedLoop3::new(&fmus3, mode, n as f64 * H).unwrap();
            measured(1, |_| {
                black_box(lp.run(n as u64).unwrap());
            });
        }
        "loops-fmi2-fmi3" | "pd-loops-fmi2-fmi3" => {
            let mut a = FmuClosedLoop::new(&fmus, mode, n as f64 * H).unwrap();
            let mut b = FmuClosedLoop3::new(&fmus3, mode, n as f64 * H).unwrap();
            let ea = measured_fmi2(&mut a, n as u64);
            let eb = measured_fmi3(&mut b, n as u64);
            assert_eq!(ea.map(f64::to_bits), eb.map(f64::to_bits), "eta(t_N)");
            black_box((ea, eb));
        }
        "plant-fmu3" => {
            let mut p = FmuPlant3::new(&fmus3.plant, H, Some(H / substeps as f64)).unwrap();
            measured(n, |k| {
                black_box(p.step(&rec.tau[k % m]));
            });
        }
        "ftdsmc-fmu3" | "pd-fmu3" => {
            let mut c = FmuController3::new(&fmus3.controller, mode, H).unwrap();
            measured(n, |k| {
                black_box(c.step(&rec.inputs[k % m]));
            });
        }
        "floor-plant" | "floor-controller" => {
            let calls = FloorCalls::default();
            let (mut f, mut out) = (Floor::default(), [0.0; 20]);
            let plant = variant == "floor-plant";
            measured(n, |k| {
                let t = k as f64 * H;
                let s = if plant {
                    calls.plant_step(&mut f, &rec.tau[k % m].into(), t, H, &mut out)
                } else {
                    calls.controller_step(&mut f, &rec.inputs[k % m], t, H, &mut out)
                };
                black_box((s, out[0]));
            });
        }
        "checked-plant" | "checked-controller" => {
            let calls = CheckedCalls::default();
            let plant = variant == "checked-plant";
            let (mut c, mut out) = (Checked::new(if plant { 5 } else { 15 }), [0.0; 20]);
            measured(n, |k| {
                let s = if plant {
                    calls.plant_step(&mut c, &rec.tau[k % m].into(), H, &mut out)
                } else {
                    calls.controller_step(&mut c, &rec.inputs[k % m], H, &mut out)
                };
                assert_eq!(s, FMI_OK);
                black_box(out[0]);
            });
        }
        v if v.starts_with("alloc-") => {
            let Some((alloc, cmds)) = allocation_variant(v) else {
                eprintln!("{usage}");
                std::process::exit(2);
            };
            measured(n, |k| {
                black_box(alloc.allocate(black_box(&cmds[k % cmds.len()])).unwrap());
            });
        }
        _ => {
            eprintln!("{usage}");
            std::process::exit(2);
        }
    }
}

/// `alloc-{heavy,five}-{direct,prioritized}-{within,saturated}`: the allocator and 1,024
/// fixed pseudo-random commands, forces within +-20 N and moments within +-3 N m (within the
/// limits) or +-200 N and +-30 N m (saturating), as `benches/allocation.rs` has them.
fn allocation_variant(v: &str) -> Option<(Allocator, Vec<uuv::Vector5>)> {
    let parts: Vec<&str> = v.split('-').collect();
    let [_, layout, method, class] = parts.as_slice() else {
        return None;
    };
    let layout = match *layout {
        "heavy" => ThrusterLayout::BlueRov2Heavy,
        "five" => ThrusterLayout::FiveThrusters,
        _ => return None,
    };
    let allocation = match *method {
        "direct" => AllocationMethod::Direct,
        "prioritized" => AllocationMethod::Prioritized,
        _ => return None,
    };
    let (f, m) = match *class {
        "within" => (20.0, 3.0),
        "saturated" => (200.0, 30.0),
        _ => return None,
    };
    let config = ThrusterConfig {
        allocation,
        ..ThrusterConfig::with_layout(layout)
    };
    let mut x: u64 = 0x5eed_a110c;
    let mut uniform = |r: f64| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        r * (2.0 * ((x >> 11) as f64 / (1u64 << 53) as f64) - 1.0)
    };
    let cmds = (0..1024)
        .map(|_| uuv::Vector5::new(uniform(f), uniform(f), uniform(f), uniform(m), uniform(m)))
        .collect();
    Some((Allocator::new(&config, &config.failed).ok()?, cmds))
}
