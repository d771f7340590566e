//! The Rust master with the plant as Model Exchange (`uuv_master::exchange`): the packaged
//! plant FMU, FMI 2.0 and 3.0, integrated between communication points by Dormand-Prince
//! 5(4) (`uuv_master::solver`), beside the Co-Simulation controller, against the
//! Co-Simulation plant's RK4 runs: open loop to 1e-6 over 10 s, and the paper's closed loop
//! to within 5 % in late RMS on every axis.

use uuv::sim::{Sample, SimConfig, SimResult};
use uuv_fmu_tests::fmi3::{Fmu3, Instance3, paper_instances3};
use uuv_fmu_tests::{
    ClosedLoop, CsSlave, DISCARD, Fmu, Instance, OK, Packaged, consecutive, controller,
    paper_instances, plant,
};
use uuv_master::exchange::{ExchangeInstance, ModelExchangeSlave};

use plant::vr;

/// The solver's tolerances for the closed loop (tight: the comparison is with RK4 at 1 ms).
const RTOL: f64 = 1e-8;
const ATOL: f64 = 1e-10;

/// An FMI 2.0 Model Exchange plant in Continuous-Time Mode, `init` applied in
/// initialization mode.
fn plant2(fmu: &Fmu, init: impl Fn(&Instance)) -> Instance {
    let p = fmu.instantiate_model_exchange("plant-me");
    assert_eq!(p.enter_init(0.0, None), OK);
    init(&p);
    assert_eq!(p.exit_init(), OK, "{}", p.log().dump());
    let (s, info) = p.new_discrete_states();
    assert_eq!((s, info.terminateSimulation), (OK, 0));
    assert_eq!(p.enter_continuous_time_mode(), OK);
    p
}

/// The same in FMI 3.0.
fn plant3(fmu: &Fmu3, init: impl Fn(&mut Instance3)) -> Instance3 {
    let mut p = fmu.instantiate_model_exchange("plant-me");
    assert_eq!(p.enter_init(0.0, None), OK);
    init(&mut p);
    assert_eq!(p.exit_init(), OK, "{}", p.log().dump());
    let (s, o) = p.update_discrete_states();
    assert_eq!((s, o.terminate_simulation), (OK, false));
    assert_eq!(p.enter_continuous_time_mode(), OK);
    p
}

/// Open loop from a moving, pitched start under a constant force, the disturbance scaled to 0:
/// max |x_ME - x_CS| over 10 s at the 1 ms communication points.
fn open_loop<P: ExchangeInstance, C: CsSlave>(me: P, mut cs: C) -> f64 {
    let tau = [10.0, -5.0, 5.0, -0.4, 0.3];
    let mut me = ModelExchangeSlave::new(me, 1e-11, 1e-12);
    let (h, steps) = (1e-3, 10_000);
    let mut worst = 0.0f64;
    for k in 0..steps {
        let t = k as f64 * h;
        assert_eq!(me.set_reals(&consecutive::<5>(vr::TAU), &tau), OK);
        assert_eq!(cs.set_reals(&consecutive::<5>(vr::TAU), &tau), OK);
        assert_eq!(me.step(t, h), OK, "{:?}", me.failure);
        assert_eq!(cs.step(t, h), OK);
        let (mut a, mut b) = ([0.0; 10], [0.0; 10]);
        for (first, at) in [(vr::ETA, 0), (vr::NU, 5)] {
            assert_eq!(
                me.get_reals(&consecutive::<5>(first), &mut a[at..at + 5]),
                OK
            );
            assert_eq!(
                cs.get_reals(&consecutive::<5>(first), &mut b[at..at + 5]),
                OK
            );
        }
        let d = a.iter().zip(&b).map(|(a, b)| (a - b).abs());
        worst = d.fold(worst, f64::max);
    }
    println!("{:?}", me.solver.stats);
    worst
}

/// eta_0, nu_0 of the open-loop runs.
const ETA_0: [f64; 5] = [0.5, -0.3, 1.0, 0.4, 0.8];
const NU_0: [f64; 5] = [0.3, -0.2, 0.1, 0.2, -0.3];

#[test]
fn the_model_exchange_plant_follows_the_co_simulation_plant_open_loop() {
    let fmu = Fmu::load(plant::ID);
    let init = |p: &Instance| {
        assert_eq!(p.set_real(&consecutive::<5>(vr::ETA_0), &ETA_0), OK);
        assert_eq!(p.set_real(&consecutive::<5>(vr::NU_0), &NU_0), OK);
        assert_eq!(p.set_real(&[vr::DISTURBANCE_SCALE], &[0.0]), OK);
    };
    let cs = fmu.instantiate("plant-cs");
    assert_eq!(cs.enter_init(0.0, None), OK);
    init(&cs);
    assert_eq!(cs.exit_init(), OK);
    let d2 = open_loop(plant2(&fmu, init), cs);

    let fmu3 = Fmu3::load(plant::ID);
    let init3 = |p: &mut Instance3| {
        assert_eq!(p.set_reals(&consecutive::<5>(vr::ETA_0), &ETA_0), OK);
        assert_eq!(p.set_reals(&consecutive::<5>(vr::NU_0), &NU_0), OK);
        assert_eq!(p.set_reals(&[vr::DISTURBANCE_SCALE], &[0.0]), OK);
    };
    let mut cs3 = fmu3.instantiate("plant-cs");
    assert_eq!(cs3.enter_init(0.0, None), OK);
    init3(&mut cs3);
    assert_eq!(cs3.exit_init(), OK);
    let d3 = open_loop(plant3(&fmu3, init3), cs3);
    println!(
        "Dopri5 (rtol 1e-11) vs the Co-Simulation RK4 plant, 10 s open loop: max |dx| FMI 2.0 \
         {d2:e}, FMI 3.0 {d3:e}"
    );
    assert!(d2 <= 1e-6 && d3 <= 1e-6, "{d2:e} {d3:e}");
    // the versions share one model and one solver: the same bits
    assert_eq!(d2, d3);
}

fn late_rms(samples: Vec<Sample>) -> [f64; 5] {
    SimResult { samples }.metrics().late_rms
}

/// Each axis's |late RMS (ME) / late RMS (CS) - 1|, asserted <= 5 %.
fn compare(label: &str, me: [f64; 5], cs: [f64; 5]) {
    let rel: [f64; 5] = std::array::from_fn(|i| (me[i] / cs[i] - 1.0).abs());
    println!("{label}: late RMS ME {me:?}, CS {cs:?}, relative difference {rel:?}");
    assert!(rel.iter().all(|r| *r <= 0.05), "{label}: {rel:?}");
}

#[test]
fn the_paper_loop_with_the_plant_as_model_exchange() {
    let cfg = SimConfig::paper_ftdsmc();
    let mode = controller::MODE_FTDSMC;
    // FMI 2.0
    let (pf, cf) = (Fmu::load(plant::ID), Fmu::load(controller::ID));
    let (p, c) = paper_instances(&pf, &cf, mode, "-cs");
    let cs = ClosedLoop::new(p, c, cfg.h).run(cfg.steps()).unwrap();
    let (_, c) = paper_instances(&pf, &cf, mode, "-me");
    let me = ModelExchangeSlave::new(plant2(&pf, |_| {}), RTOL, ATOL);
    let mut lp = ClosedLoop::new(me, c, cfg.h);
    let run = lp.run(cfg.steps()).unwrap_or_else(|(what, _)| {
        panic!(
            "{what}: {:?}\n{}",
            lp.plant.failure,
            lp.plant.instance.log().dump()
        )
    });
    println!("FMI 2.0 solver: {:?}", lp.plant.solver.stats);
    compare("FMI 2.0", late_rms(run), late_rms(cs));
    // FMI 3.0
    let (pf, cf) = (Fmu3::load(plant::ID), Fmu3::load(controller::ID));
    let (p, c) = paper_instances3(&pf, &cf, mode, "-cs");
    let cs = ClosedLoop::new(p, c, cfg.h).run(cfg.steps()).unwrap();
    let (_, c) = paper_instances3(&pf, &cf, mode, "-me");
    let me = ModelExchangeSlave::new(plant3(&pf, |_| {}), RTOL, ATOL);
    let mut lp = ClosedLoop::new(me, c, cfg.h);
    let run = lp
        .run(cfg.steps())
        .unwrap_or_else(|(what, _)| panic!("{what}: {:?}", lp.plant.failure));
    compare("FMI 3.0", late_rms(run), late_rms(cs));
}

/// Uncontrolled under the paper's disturbance, the vehicle pitches over: the FMU's
/// completed integrator step asks to terminate, the step is a discard, the reason says so,
/// and the instance stays where the event was detected, at or just beyond the bound.
#[test]
fn the_pitch_event_ends_the_model_exchange_step_with_a_discard() {
    let fmu = Fmu::load(plant::ID);
    let mut me = ModelExchangeSlave::new(plant2(&fmu, |_| {}), RTOL, ATOL);
    let h = 1e-3;
    let mut k = 0;
    let status = loop {
        let s = me.step(k as f64 * h, h);
        if s != OK || k > 5_000 {
            break s;
        }
        k += 1;
    };
    assert_eq!(status, DISCARD);
    let why = me.failure.clone().unwrap();
    assert!(why.contains("asked to terminate"), "{why}");
    let mut margin = [0.0];
    assert_eq!(me.get_reals(&[vr::PITCH_MARGIN], &mut margin), OK);
    println!(
        "ended in step {k} (t = {} s): {why}; pitch margin {}",
        k as f64 * h,
        margin[0]
    );
    assert!((0.5..1.5).contains(&(k as f64 * h)), "t = {}", k as f64 * h);
    assert!((-1e-2..=0.0).contains(&margin[0]), "{}", margin[0]);
}
