//! What a Model Exchange host pays per evaluation, against what a Co-Simulation step does
//! (BENCHMARKS.md, "Model Exchange"): one derivative evaluation x' = f(t, x, u), one exact
//! directional derivative (the 10 derivatives along one direction), and one RK4 sub-step
//! (four derivative evaluations and the stage updates), in the library and through the C ABI
//! of the packaged plant (`target/fmu/uuv_plant.fmu`; run `scripts/build-fmus` first), side by
//! side. The states are 1,024 fixed pseudo-random ones (pitch within +-1, velocities within
//! +-1), cycled, with the paper's disturbance on and a fixed force.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fmu_host::fmi2::Fmu;
use uuv::Vector5;
use uuv::plant::{Plant, PlantConfig, PlantState, Stepper};
use uuv::scenario::Disturbance;
use uuv_fmu_vr::plant::vr;

const N: usize = 1024;
const H: f64 = 1e-3;

fn states() -> Vec<PlantState> {
    let mut s = 0x5eed_u64;
    let mut uniform = |lo: f64, hi: f64| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    };
    (0..N)
        .map(|_| PlantState {
            eta: Vector5::from_fn(|i, _| uniform(-1.0, 1.0) * if i < 3 { 5.0 } else { 1.0 }),
            nu: Vector5::from_fn(|_, _| uniform(-1.0, 1.0)),
        })
        .collect()
}

fn flat(x: &PlantState) -> [f64; 10] {
    std::array::from_fn(|i| if i < 5 { x.eta[i] } else { x.nu[i - 5] })
}

fn bench(c: &mut Criterion) {
    let xs = states();
    let tau = Vector5::new(10.0, -5.0, 20.0, -0.4, -0.3);
    let dx = PlantState {
        eta: Vector5::new(0.0, 0.0, 0.0, 1.0, 0.0),
        nu: Vector5::zeros(),
    };
    let plant = Plant::new(&PlantConfig::default()).unwrap();
    let mut g = c.benchmark_group("exchange");
    let mut i = 0;
    g.bench_function("library/derivative", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(plant.derivative(0.3, black_box(&xs[i]), &tau).unwrap())
        })
    });
    g.bench_function("library/directional_derivative", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(
                plant
                    .derivative_directional(0.3, black_box(&xs[i]), &tau, &dx, &Vector5::zeros())
                    .unwrap(),
            )
        })
    });
    // One step of h = max_step (one RK4 sub-step) along the trajectory under the fixed force,
    // the disturbance off, restarted every 1,000 steps: what `c_abi/do_step_one_substep`
    // below runs inside the FMU.
    let calm = Plant::new(&PlantConfig {
        disturbance: Disturbance {
            enabled: false,
            ..Disturbance::default()
        },
        ..PlantConfig::default()
    })
    .unwrap();
    let mut stepper = Stepper::new(calm, PlantState::default());
    let mut k = 0;
    g.bench_function("library/rk4_substep", |b| {
        b.iter(|| {
            if k == 1000 {
                stepper = Stepper::new(calm, PlantState::default());
                k = 0;
            }
            stepper.step(k as f64 * H, H, &tau).unwrap();
            k += 1;
            black_box(stepper.x.eta)
        })
    });

    let fmu = Fmu::open(&fmu_host::workspace::fmu_path(uuv_fmu_vr::plant::ID))
        .unwrap_or_else(|e| panic!("{e}"));
    let me = fmu.instantiate_model_exchange("plant");
    assert_eq!(me.enter_init(0.0, None), fmu_host::OK);
    assert_eq!(me.exit_init(), fmu_host::OK);
    assert_eq!(me.new_discrete_states().0, fmu_host::OK);
    assert_eq!(me.enter_continuous_time_mode(), fmu_host::OK);
    let tau_vrs: Vec<u32> = (vr::TAU..vr::TAU + 5).collect();
    assert_eq!(me.set_real(&tau_vrs, tau.as_slice()), fmu_host::OK);
    assert_eq!(me.set_time(0.3), fmu_host::OK);
    let flats: Vec<[f64; 10]> = xs.iter().map(flat).collect();
    let unknowns: Vec<u32> = (vr::ETA_DOT..vr::ETA_DOT + 5)
        .chain(vr::NU_DOT..vr::NU_DOT + 5)
        .collect();
    let mut out = [0.0; 10];
    g.bench_function("c_abi/set_states_get_derivatives", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            me.set_continuous_states(black_box(&flats[i]));
            me.get_derivatives(&mut out);
            black_box(out)
        })
    });
    g.bench_function("c_abi/set_states_get_directional_derivative", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            me.set_continuous_states(black_box(&flats[i]));
            me.get_directional_derivative(&unknowns, &[vr::ETA + 3], &[1.0], &mut out);
            black_box(out)
        })
    });
    // One Co-Simulation step of h = max_step (one RK4 sub-step) with the outputs read, from
    // the trajectory the plant follows under the fixed force (restarted every 1,000 steps).
    let new_cs = || {
        let cs = fmu.instantiate("plant");
        assert_eq!(cs.enter_init(0.0, None), fmu_host::OK);
        assert_eq!(
            cs.set_boolean(&[vr::DISTURBANCE_ENABLED], &[false]),
            fmu_host::OK
        );
        assert_eq!(cs.exit_init(), fmu_host::OK);
        assert_eq!(cs.set_real(&tau_vrs, tau.as_slice()), fmu_host::OK);
        cs
    };
    let mut cs = new_cs();
    let mut k = 0;
    let eta_vrs: Vec<u32> = (vr::ETA..vr::ETA + 5).collect();
    let mut eta = [0.0; 5];
    g.bench_function("c_abi/do_step_one_substep", |b| {
        b.iter(|| {
            if k == 1000 {
                cs = new_cs();
                k = 0;
            }
            cs.do_step(k as f64 * H, H);
            cs.get_real(&eta_vrs, &mut eta);
            k += 1;
            black_box(eta)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
