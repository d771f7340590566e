//! One communication step of 1 ms, directly in the library and through the C ABI of the
//! packaged FMU (`target/fmu/*.fmu`, loaded by the shared host `fmu_host`; run
//! `scripts/build-fmus` first), side by side (the ratio is the FMI layer's overhead), and the plant step's
//! growth with the number of RK4 sub-steps.
//!
//! Inputs are replayed from the paper's 100 s closed loop (`Recorded`), identical on both
//! sides; every 100,000 steps the instance (or the library state) starts over from t = 0, so
//! the state follows the paper's trajectory (the re-instantiation costs ~0.1 ns per step).

mod common;

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use uuv::plant::PlantConfig;
use uuv_bench::floor::{Checked, CheckedCalls, Floor, FloorCalls};
use uuv_bench::{
    CONTROLLER_IN, CONTROLLER_OUT, Calls, DirectController, DirectPlant, FmuController, FmuPlant,
    Fmus, H, Instance, Mode, PLANT_OUT, PLANT_TAU, Recorded,
};

const REPLAY: usize = 100_000;

fn fmus() -> Fmus {
    Fmus::load().unwrap_or_else(|e| panic!("{e}"))
}

/// Benchmarks `step(&mut it, i)` over the replayed inputs i = 0, 1, ...; `it` starts over
/// from `new()` every `REPLAY` steps, so the state keeps following the paper's trajectory.
fn replayed<T, R>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    id: &str,
    new: impl Fn() -> T,
    mut step: impl FnMut(&mut T, usize) -> R,
) {
    let mut it = new();
    let mut i = 0usize;
    g.bench_function(id, |b| {
        b.iter(|| {
            if i == REPLAY {
                it = new();
                i = 0;
            }
            let out = step(&mut it, i);
            i += 1;
            black_box(out)
        })
    });
}

/// The plant's direct / C-ABI pair with `n` RK4 sub-steps per 1 ms step, as `direct{id}`
/// and `fmu_c_abi{id}`.
fn plant_pair(g: &mut BenchmarkGroup<'_, WallTime>, fmus: &Fmus, rec: &Recorded, n: u32, id: &str) {
    let max_step = H / n as f64;
    let config = PlantConfig {
        max_step,
        ..Default::default()
    };
    replayed(
        g,
        &format!("direct{id}"),
        || DirectPlant::new(&config, H),
        |d, i| d.step(black_box(&rec.tau[i])),
    );
    replayed(
        g,
        &format!("fmu_c_abi{id}"),
        || FmuPlant::new(&fmus.plant, H, Some(max_step)).unwrap(),
        |f, i| f.step(black_box(&rec.tau[i]))[0],
    );
}

fn plant_step(c: &mut Criterion) {
    let fmus = fmus();
    let rec = Recorded::paper(Mode::Ftdsmc, REPLAY);
    let mut g = c.benchmark_group("plant_step_1ms");
    plant_pair(&mut g, &fmus, &rec, 1, "");
    g.finish();
}

fn controller_step(c: &mut Criterion) {
    let fmus = fmus();
    for mode in [Mode::Ftdsmc, Mode::Pd] {
        let rec = Recorded::paper(mode, REPLAY);
        let mut g = c.benchmark_group(format!("controller_step_{}", mode.name()));
        replayed(
            &mut g,
            "direct",
            || DirectController::new(mode, H),
            |d, i| d.step(black_box(&rec.meas[i])),
        );
        replayed(
            &mut g,
            "fmu_c_abi",
            || FmuController::new(&fmus.controller, mode, H).unwrap(),
            |f, i| f.step(black_box(&rec.inputs[i]))[0],
        );
        g.finish();
    }
}

fn plant_substeps(c: &mut Criterion) {
    let fmus = fmus();
    let rec = Recorded::paper(Mode::Ftdsmc, REPLAY);
    let mut g = c.benchmark_group("plant_substeps_per_1ms_step");
    for n in [1u32, 2, 4, 8, 16, 32] {
        plant_pair(&mut g, &fmus, &rec, n, &format!("/{n}"));
    }
    g.finish();
}

/// The plant step taken apart, to say where the layer's time goes: each C-ABI call on its
/// own next to the library call it wraps (inputs replayed as in `plant_step`).
fn plant_calls(c: &mut Criterion) {
    let fmus = fmus();
    let rec = Recorded::paper(Mode::Ftdsmc, REPLAY);
    let mut g = c.benchmark_group("plant_calls");
    let config = PlantConfig::default();
    replayed(
        &mut g,
        "direct_step_only",
        || DirectPlant::new(&config, H),
        |d, i| {
            d.plant
                .step(i as f64 * H, H, black_box(&rec.tau[i]))
                .expect("plant step");
        },
    );
    replayed(
        &mut g,
        "fmu_set_tau_and_do_step",
        || FmuPlant::new(&fmus.plant, H, None).unwrap(),
        |f, i| f.set_tau_and_step(black_box(&rec.tau[i])),
    );
    let direct = DirectPlant::new(&PlantConfig::default(), H);
    let mut i = 0usize;
    g.bench_function("direct_outputs_only", |b| {
        b.iter(|| {
            i = (i + 1) % REPLAY;
            black_box(direct.plant.outputs(0.0, black_box(&rec.tau[i])))
        })
    });
    let mut fmu = FmuPlant::new(&fmus.plant, H, None).unwrap();
    let mut i = 0usize;
    g.bench_function("fmu_set_tau_and_get_outputs", |b| {
        b.iter(|| {
            i = (i + 1) % REPLAY;
            fmu.inst
                .set(&PLANT_TAU, black_box(rec.tau[i].as_slice()))
                .unwrap();
            fmu.inst.get(&PLANT_OUT, &mut fmu.out).unwrap();
            black_box(fmu.out[0])
        })
    });
    let tau: Vec<f64> = rec.tau[1].iter().copied().collect();
    set_only_and_clean_get(
        &mut g,
        &fmu.inst,
        ("fmu_set_tau_only", &PLANT_TAU, &tau),
        &PLANT_OUT,
    );
    g.finish();
}

/// `fmi2SetReal` alone (`set` = bench name, vrs, values), then `fmi2GetReal` of `get` on
/// outputs that are already computed ("fmu_get_outputs_clean").
fn set_only_and_clean_get(
    g: &mut BenchmarkGroup<'_, WallTime>,
    inst: &Instance,
    (name, vrs, x): (&str, &[u32], &[f64]),
    get: &[u32],
) {
    g.bench_function(name, |b| b.iter(|| inst.set(vrs, black_box(x)).unwrap()));
    let mut out = vec![0.0; get.len()];
    g.bench_function("fmu_get_outputs_clean", |b| {
        b.iter(|| {
            inst.get(get, &mut out).unwrap();
            black_box(out[0])
        })
    });
}

/// The FTDSMC controller step taken apart like the plant's (`plant_calls`).
fn controller_calls(c: &mut Criterion) {
    let fmus = fmus();
    let rec = Recorded::paper(Mode::Ftdsmc, REPLAY);
    let mut g = c.benchmark_group("controller_calls_ftdsmc");
    let direct = DirectController::new(Mode::Ftdsmc, H);
    let mut i = 0usize;
    g.bench_function("direct_output_only", |b| {
        b.iter(|| {
            i = (i + 1) % REPLAY;
            let r = direct.reference.sample(0.0);
            black_box(
                direct
                    .controller
                    .output(&direct.state, black_box(&rec.meas[i]), &r),
            )
        })
    });
    let mut fmu = FmuController::new(&fmus.controller, Mode::Ftdsmc, H).unwrap();
    let mut i = 0usize;
    g.bench_function("fmu_set_inputs_and_get_outputs", |b| {
        b.iter(|| {
            i = (i + 1) % REPLAY;
            fmu.inst
                .set(&CONTROLLER_IN, black_box(&rec.inputs[i]))
                .unwrap();
            fmu.inst.get(&CONTROLLER_OUT, &mut fmu.out).unwrap();
            black_box(fmu.out[0])
        })
    });
    let input = rec.inputs[1];
    set_only_and_clean_get(
        &mut g,
        &fmu.inst,
        ("fmu_set_inputs_only", &CONTROLLER_IN, &input),
        &CONTROLLER_OUT,
    );
    g.finish();
}

/// The plant step with the 20 outputs requested in an order that is not one run of
/// consecutive value references (eta, nu, eta_dot, eta_ddot), so `fmi2GetReal` takes the
/// per-value path instead of the run fast path.
fn plant_step_scattered_vrs(c: &mut Criterion) {
    let fmus = fmus();
    let rec = Recorded::paper(Mode::Ftdsmc, REPLAY);
    let mut g = c.benchmark_group("plant_step_1ms_scattered_vrs");
    let scattered: Vec<u32> = [0usize, 3, 1, 2]
        .iter()
        .flat_map(|&b| PLANT_OUT[5 * b..5 * b + 5].to_vec())
        .collect();
    replayed(
        &mut g,
        "fmu_c_abi",
        || FmuPlant::new(&fmus.plant, H, None).unwrap(),
        |f, i| {
            f.set_tau_and_step(black_box(&rec.tau[i]));
            f.inst.get(&scattered, &mut f.out).unwrap();
            f.out[0]
        },
    );
    g.finish();
}

/// The floors of `uuv_bench::floor`, both shapes, with and without the checks.
fn c_abi_floor(c: &mut Criterion) {
    let rec = Recorded::paper(Mode::Ftdsmc, REPLAY);
    let mut g = c.benchmark_group("c_abi_floor");
    let calls = FloorCalls::default();
    let checked = CheckedCalls::default();
    let new = || (Floor::default(), [0.0; 20]);
    // what the harness and the replayed input cost alone (subtract from the others)
    replayed(&mut g, "harness_only", new, |(_, out), i| {
        let tau: [f64; 5] = rec.tau[i].into();
        out[0] = black_box(&tau)[0];
        out[0]
    });
    replayed(&mut g, "plant_set5_step_get20", new, |(f, out), i| {
        let tau: [f64; 5] = rec.tau[i].into();
        let s = calls.plant_step(f, black_box(&tau), i as f64 * H, H, out);
        (s, out[0])
    });
    replayed(&mut g, "controller_set15_get20_step", new, |(f, out), i| {
        let s = calls.controller_step(f, black_box(&rec.inputs[i]), i as f64 * H, H, out);
        (s, out[0])
    });
    replayed(
        &mut g,
        "checked_plant_set5_step_get20",
        || (Checked::new(5), [0.0; 20]),
        |(c, out), i| {
            let tau: [f64; 5] = rec.tau[i].into();
            let s = checked.plant_step(c, black_box(&tau), H, out);
            (s, out[0])
        },
    );
    replayed(
        &mut g,
        "checked_controller_set15_get20_step",
        || (Checked::new(15), [0.0; 20]),
        |(c, out), i| {
            let s = checked.controller_step(c, black_box(&rec.inputs[i]), H, out);
            (s, out[0])
        },
    );
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = plant_step, controller_step, plant_substeps, plant_calls, controller_calls,
        plant_step_scattered_vrs, c_abi_floor
}
criterion_main!(benches);
