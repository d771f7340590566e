//! Issues 15 and 16: the campaign worker (`uuv_master::campaign`, behind
//! `uuv-campaign-worker`) over the packaged FMI 2.0 FMUs. A perturbed vehicle's run gives the
//! bits of the plain-Rust loop with the same perturbation; runs on kept instances
//! (fmi2Reset), after a discarded run and after a refused parameter, give the bits of a first
//! run; a capsizing run is `discarded` with the plant's message. With the thruster FMU (issue
//! 16) a run gives the bits of the three-FMU `ClosedLoop` (which tests/tests/thrusters_loop.rs
//! checks against the plain-Rust library) and its thruster figures; with `measured` the
//! controller gets the plant's noisy measurement and the metrics are those of the true error.

use std::collections::BTreeMap;

use fmu_host::alloc::{CountingAllocator, allocations};
use serde_json::{Value, json};
use uuv::control::{Controller, Ftdsmc, Pd, tracking_error};
use uuv::sim::{MetricsAccumulator, SimConfig, SimResult, simulate};
use uuv_fmu_tests::{ClosedLoop, Fmu, Instance, Packaged, controller, fmu_path, plant, thrusters};
use uuv_master::campaign::{CouplingName, Outcome, RunReport, RunRequest, Worker};

// Counts the host side's allocations (the worker's); the FMUs' own go through their libraries'.
#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

fn worker() -> Worker {
    Worker::open(&fmu_path(plant::ID), &fmu_path(controller::ID)).unwrap()
}

fn request(run: &str, t_end: f64, plant: Value, controller: Value) -> RunRequest {
    let map = |v: Value| -> BTreeMap<String, Value> {
        v.as_object().unwrap().clone().into_iter().collect()
    };
    RunRequest {
        run: run.into(),
        t_end,
        h: 1e-3,
        coupling: CouplingName::GaussSeidel,
        plant: map(plant),
        controller: map(controller),
        ..RunRequest::default()
    }
}

/// `request` with the thruster FMU and its parameters.
fn with_thrusters(mut r: RunRequest, params: Value) -> RunRequest {
    r.thrusters_fmu = Some(fmu_path(thrusters::ID));
    r.thrusters = params.as_object().unwrap().clone().into_iter().collect();
    r
}

/// A vehicle other than the controller's nominal one, in the paper's scenario otherwise.
fn perturbed_plant() -> Value {
    json!({"m": 13.2, "Iz": 0.31, "added_mass[2]": 4.1, "d_quad[3]": 120.0, "W": 125.0,
           "zb": -0.013, "disturbance_scale": 1.3, "disturbance_phase": 5.5, "eta_0[1]": 0.4,
           "eta_0[5]": -0.1})
}

fn perturbed_config(controller: Controller) -> SimConfig {
    let mut c = SimConfig::paper(controller);
    let v = &mut c.plant.vehicle;
    (v.mass, v.iz, v.weight, v.zb) = (13.2, 0.31, 125.0, -0.013);
    v.added_mass[1] = 4.1;
    v.quadratic_damping[2] = 120.0;
    c.plant.disturbance.scale = 1.3;
    c.plant.disturbance.phase = 5.5;
    c.initial.eta[0] = 0.4;
    c.initial.eta[4] = -0.1;
    c
}

fn same_bits(a: &RunReport, b: &RunReport) {
    assert_eq!(a.outcome, b.outcome);
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.message, b.message);
    let (ma, mb) = (a.metrics.unwrap(), b.metrics.unwrap());
    // Bitwise: f64 == would let -0.0 and 0.0 pass, Debug shows every bit that differs.
    assert_eq!(format!("{ma:?}"), format!("{mb:?}"));
    assert_eq!(format!("{:?}", a.thrusters), format!("{:?}", b.thrusters));
}

#[test]
fn a_perturbed_run_gives_the_plain_rust_loops_metrics() {
    let mut w = worker();
    for (mode, law) in [
        (
            controller::MODE_FTDSMC,
            Controller::Ftdsmc(Ftdsmc::paper_default()),
        ),
        (controller::MODE_PD, Controller::Pd(Pd::default())),
    ] {
        let r = w.run(&request(
            "p",
            100.0,
            perturbed_plant(),
            json!({"mode": mode}),
        ));
        assert_eq!(r.outcome, Outcome::Ok, "{:?}", r.message);
        assert_eq!(r.steps, 100_000);
        let lib = simulate(&perturbed_config(law)).unwrap().metrics();
        assert_eq!(format!("{:?}", r.metrics.unwrap()), format!("{lib:?}"));
        // The perturbation matters: not the nominal run's metrics.
        let nominal = w.run(&request("n", 100.0, json!({}), json!({"mode": mode})));
        assert_ne!(nominal.metrics.unwrap().late_rms, lib.late_rms);
    }
}

#[test]
fn kept_instances_give_first_run_bits_after_discards_and_refusals() {
    let ftdsmc = request("f", 20.0, perturbed_plant(), json!({"mode": 1}));
    let first = worker().run(&ftdsmc);
    assert_eq!(first.outcome, Outcome::Ok);

    let mut w = worker();
    assert_eq!(
        w.run(&request("pd", 5.0, json!({}), json!({"mode": 2})))
            .outcome,
        Outcome::Ok
    );
    same_bits(&w.run(&ftdsmc), &first);

    // Centre of buoyancy below the centre of gravity and no pitch authority: it capsizes.
    let capsize = request(
        "capsize",
        20.0,
        json!({"zb": 0.05}),
        json!({"mode": 2, "saturation_enabled": true, "tau_max[4]": 0.001}),
    );
    let r = w.run(&capsize);
    assert_eq!(r.outcome, Outcome::Discarded, "{r:?}");
    let msg = r.message.unwrap();
    assert!(
        msg.contains("plant fmi2DoStep") && msg.contains("pitch theta"),
        "{msg}"
    );
    assert!(r.steps > 0 && r.steps < 20_000 && r.metrics.is_none());
    same_bits(&w.run(&ftdsmc), &first);

    let refused = w.run(&request("m<0", 1.0, json!({"m": -1.0}), json!({})));
    assert_eq!(refused.outcome, Outcome::Failed);
    assert!(
        refused.message.as_deref().unwrap().contains("`m` (vr 35)"),
        "{refused:?}"
    );
    let unknown = w.run(&request("x", 1.0, json!({"mass": 1.0}), json!({})));
    assert_eq!(
        unknown.message.as_deref(),
        Some("plant has no variable 'mass'")
    );
    let mistyped = w.run(&request("x", 1.0, json!({}), json!({"mode": 1.5})));
    assert!(
        mistyped
            .message
            .unwrap()
            .contains("'mode' takes a 32-bit integer")
    );
    same_bits(&w.run(&ftdsmc), &first);
}

#[test]
fn a_one_step_delay_is_a_different_run_that_still_tracks() {
    let mut w = worker();
    let gs = w.run(&request("gs", 20.0, json!({}), json!({"mode": 1})));
    let mut delayed = request("j", 20.0, json!({}), json!({"mode": 1}));
    delayed.coupling = CouplingName::Jacobi;
    let j = w.run(&delayed);
    let (gs, j) = (gs.metrics.unwrap(), j.metrics.unwrap());
    assert_ne!(gs.late_rms, j.late_rms);
    assert!(j.late_rms.iter().all(|x| *x < 1e-3), "{:?}", j.late_rms);
}

/// An initialized instance of `fmu` with `values` by name (Real, or Integer where the model
/// description says so), as the worker sets them.
fn instance_with(fmu: &Fmu, name: &str, values: &Value) -> Instance {
    let i = fmu.instantiate(name);
    i.expect_ok(i.enter_init(0.0, Some(20.0)), "enter init");
    for (k, v) in values.as_object().unwrap() {
        let vr = fmu.vr(k);
        let s = match v.as_i64() {
            Some(x) if v.is_i64() => i.set_integer(&[vr], &[x as i32]),
            _ => i.set_real(&[vr], &[v.as_f64().unwrap()]),
        };
        i.expect_ok(s, k);
    }
    i.expect_ok(i.exit_init(), "exit init");
    i
}

const THRUSTER_PLANT: fn() -> Value = || {
    json!({"m": 13.2, "W": 125.0, "disturbance_scale": 1.3, "disturbance_phase": 5.5,
           "current[1]": 0.15, "current[2]": -0.1, "eta_0[1]": 0.4})
};

#[test]
fn a_thrusters_run_gives_the_three_fmu_loops_metrics_and_figures() {
    let mut w = worker();
    for (mode, params) in [
        (1, json!({"thruster_failed": 2, "tau_lag": 0.02})),
        (2, json!({})),
    ] {
        let req = with_thrusters(
            request("t", 20.0, THRUSTER_PLANT(), json!({"mode": mode})),
            params.clone(),
        );
        let r = w.run(&req);
        assert_eq!(r.outcome, Outcome::Ok, "{:?}", r.message);
        assert_eq!(r.steps, 20_000);

        let p = instance_with(&Fmu::load(plant::ID), "plant", &THRUSTER_PLANT());
        let c = instance_with(
            &Fmu::load(controller::ID),
            "controller",
            &json!({"mode": mode}),
        );
        let t = instance_with(&Fmu::load(thrusters::ID), "thrusters", &params);
        let run = ClosedLoop::new(p, c, 1e-3)
            .with_thrusters(t)
            .run_recorded(20_000)
            .unwrap();
        let want = SimResult {
            samples: run.samples.clone(),
        }
        .metrics();
        assert_eq!(format!("{:?}", r.metrics.unwrap()), format!("{want:?}"));
        // The thruster figures, restated: max |thrust| and min alpha over t_0 .. t_N, the
        // power of every stepped sample held over its step.
        let tm = r.thrusters.expect("thruster figures");
        let o = &run.thrusters;
        assert_eq!(o.len(), 20_001);
        let max_thrust = o
            .iter()
            .flat_map(|x| x.thrust)
            .fold(0.0, |m: f64, x| m.max(x.abs()));
        let min_alpha = o.iter().map(|x| x.alpha).fold(f64::INFINITY, f64::min);
        let energy = o[..20_000].iter().map(|x| x.power).fold(0.0, |s, p| s + p) * 1e-3;
        assert_eq!(tm.max_abs_thrust.to_bits(), max_thrust.to_bits());
        assert_eq!(tm.min_alpha.to_bits(), min_alpha.to_bits());
        assert_eq!(tm.energy.to_bits(), energy.to_bits());
        assert!(tm.max_abs_thrust <= 51.49 && tm.energy > 0.0);
        // Not the two-FMU run.
        let direct = w.run(&request("d", 20.0, THRUSTER_PLANT(), json!({"mode": mode})));
        assert!(direct.thrusters.is_none());
        assert_ne!(
            direct.metrics.unwrap().late_rms,
            r.metrics.unwrap().late_rms
        );
    }
}

#[test]
fn kept_thruster_instances_give_first_run_bits_after_discards_and_refusals() {
    let a = with_thrusters(
        request("a", 10.0, perturbed_plant(), json!({"mode": 1})),
        json!({"thruster_failed": 2}),
    );
    let first = worker().run(&a);
    assert_eq!(first.outcome, Outcome::Ok, "{:?}", first.message);
    let plain = request("plain", 10.0, perturbed_plant(), json!({"mode": 2}));
    let plain_first = worker().run(&plain);

    let mut w = worker();
    same_bits(&w.run(&plain), &plain_first);
    same_bits(&w.run(&a), &first);
    same_bits(&w.run(&plain), &plain_first);

    // Thruster 5 failed and direct allocation: FTDSMC capsizes in pitch (docs/DEMO.md,
    // "Failures").
    let capsize = with_thrusters(
        request("c", 10.0, json!({}), json!({"mode": 1})),
        json!({"thruster_failed": 5, "allocation": 1}),
    );
    let r = w.run(&capsize);
    assert_eq!(r.outcome, Outcome::Discarded, "{r:?}");
    assert!(
        r.message.as_deref().unwrap().contains("pitch theta"),
        "{r:?}"
    );
    assert!(r.thrusters.is_none() && r.metrics.is_none());
    same_bits(&w.run(&a), &first);

    // The five-thruster layout has no thruster 7: the FMU refuses it at initialization.
    let refused = w.run(&with_thrusters(
        request("r", 1.0, json!({}), json!({})),
        json!({"layout": 2, "thruster_failed": 7}),
    ));
    assert_eq!(refused.outcome, Outcome::Failed);
    let msg = refused.message.unwrap();
    assert!(
        msg.contains("thrusters fmi2ExitInitializationMode") && msg.contains("thruster_failed"),
        "{msg}"
    );
    let mistyped = w.run(&with_thrusters(
        request("m", 1.0, json!({}), json!({})),
        json!({"layout": 1.5}),
    ));
    assert!(
        mistyped
            .message
            .unwrap()
            .contains("thrusters 'layout' takes a 32-bit integer")
    );
    let mut orphan = request("o", 1.0, json!({}), json!({}));
    orphan.thrusters = [("tau_lag".to_string(), json!(0.0))].into_iter().collect();
    assert!(
        w.run(&orphan)
            .message
            .unwrap()
            .contains("without thrusters_fmu")
    );
    let mut missing = with_thrusters(request("x", 1.0, json!({}), json!({})), json!({}));
    missing.thrusters_fmu = Some("/nonexistent/uuv_thrusters.fmu".into());
    let r = w.run(&missing);
    assert_eq!(r.outcome, Outcome::Failed);
    assert!(r.message.unwrap().starts_with("thrusters_fmu: "));
    same_bits(&w.run(&a), &first);
    same_bits(&w.run(&plain), &plain_first);
}

/// The plant's eta noise and bias, and its seed.
fn noisy_plant(std: f64, bias: f64, seed: i64) -> Value {
    let mut v = perturbed_plant();
    let o = v.as_object_mut().unwrap();
    o.insert("seed".into(), json!(seed));
    for i in 1..=5 {
        o.insert(format!("eta_noise_std[{i}]"), json!(std));
        o.insert(format!("eta_bias[{i}]"), json!(bias));
        o.insert(format!("eta_dot_noise_std[{i}]"), json!(std));
    }
    v
}

#[test]
fn a_measured_run_feeds_the_noise_to_the_controller_and_scores_the_true_error() {
    let mut w = worker();
    let measured = |plant: Value| RunRequest {
        measured: true,
        ..request("n", 20.0, plant, json!({"mode": 1}))
    };
    // No noise: the measurement is the truth, the true error the controller's e: the same
    // bits as the unmeasured run.
    let plain = w.run(&request(
        "p",
        20.0,
        noisy_plant(0.0, 0.0, 1),
        json!({"mode": 1}),
    ));
    same_bits(&w.run(&measured(noisy_plant(0.0, 0.0, 1))), &plain);

    // Noise: the metrics are those of eta - eta_d on the true eta, folded from the same loop
    // through the C ABI (controller wired to eta_meas).
    let noisy = noisy_plant(1e-4, 2e-4, 11);
    let r = w.run(&measured(noisy.clone()));
    assert_eq!(r.outcome, Outcome::Ok, "{:?}", r.message);
    let p = instance_with(&Fmu::load(plant::ID), "plant", &noisy);
    let c = instance_with(
        &Fmu::load(controller::ID),
        "controller",
        &json!({"mode": 1}),
    );
    let mut lp = ClosedLoop::new(p, c, 1e-3).with_measured(plant::vr::ETA_MEAS);
    let samples = lp.run(20_000).unwrap();
    let mut truth = MetricsAccumulator::new(20.0);
    let mut controllers = MetricsAccumulator::new(20.0);
    for s in &samples {
        controllers.push(s);
        let mut t = *s;
        t.control.e = tracking_error(&s.plant.eta, &s.control.eta_d);
        truth.push(&t);
    }
    let m = r.metrics.unwrap();
    assert_eq!(format!("{m:?}"), format!("{:?}", truth.metrics()));
    // The controller's own e carries the bias and noise; the true error does not.
    let own = controllers.metrics();
    assert_ne!(own.late_rms, m.late_rms);
    assert_ne!(m.late_rms, plain.metrics.unwrap().late_rms);
    // The seed makes it: the same request, the same bits; another seed, another run.
    same_bits(&w.run(&measured(noisy.clone())), &r);
    let other = w.run(&measured(noisy_plant(1e-4, 2e-4, 12)));
    assert_ne!(other.metrics.unwrap().late_rms, m.late_rms);
    // With the thrusters too.
    let t = w.run(&with_thrusters(measured(noisy.clone()), json!({})));
    assert_eq!(t.outcome, Outcome::Ok, "{:?}", t.message);
    assert!(t.thrusters.is_some());
}

#[test]
fn a_measured_run_needs_the_plants_measured_block() {
    // A plant FMU without eta_meas (here: the controller FMU passed as the plant, which has
    // none) is refused by name before any step.
    let mut w = Worker::open(&fmu_path(controller::ID), &fmu_path(controller::ID)).unwrap();
    let r = w.run(&RunRequest {
        measured: true,
        ..request("x", 1.0, json!({}), json!({}))
    });
    assert_eq!(r.outcome, Outcome::Failed);
    assert_eq!(
        r.message.as_deref(),
        Some("measured: the plant has no variable 'eta_meas[1]' (no measured outputs)")
    );
    assert_eq!(r.steps, 0);
}

#[test]
fn a_runs_allocations_do_not_grow_with_its_steps() {
    // On kept instances, a run of 20,000 steps allocates what a run of 2,000 does (set-up and
    // report): nothing per step, with the thrusters and the measured outputs too.
    let mut w = worker();
    let plant = noisy_plant(1e-4, 0.0, 3);
    for thrusters in [false, true] {
        let req = |t_end: f64| {
            let r = RunRequest {
                measured: true,
                ..request("a", t_end, plant.clone(), json!({"mode": 1}))
            };
            if thrusters {
                with_thrusters(r, json!({"thruster_failed": 1}))
            } else {
                r
            }
        };
        let (short, long) = (req(2.0), req(20.0));
        assert_eq!(w.run(&short).outcome, Outcome::Ok);
        let count = |w: &mut Worker, r: &RunRequest| {
            let before = allocations();
            let rep = w.run(r);
            assert_eq!(rep.outcome, Outcome::Ok, "{:?}", rep.message);
            allocations() - before
        };
        let (a, b) = (count(&mut w, &short), count(&mut w, &long));
        assert_eq!(
            a, b,
            "thrusters = {thrusters}: {a} allocations in 2 s, {b} in 20 s"
        );
    }
}

/// The most buoyant of the +-30 % vehicles that capsized with the thrusters under direct
/// allocation (sample 44 of a 100-vehicle campaign with the default seed: W - B = -68.9 N,
/// the disturbance at 1.30 times the paper's).
fn buoyant_vehicle() -> Value {
    json!({"disturbance_enabled": true, "disturbance_scale": 1.3041908997962013,
           "eta_0[1]": 0.159279605483155, "eta_0[2]": -0.2114952596918146,
           "eta_0[3]": -0.0318391115147027, "eta_0[4]": 0.050756489007508704,
           "eta_0[5]": 0.015475185028944141, "m": 9.735311535156454, "Iy": 0.1619625070147559,
           "Iz": 0.4564144681710755, "added_mass[1]": 5.219551281584828,
           "added_mass[2]": 8.241092378002842, "added_mass[3]": 22.760225188517314,
           "added_mass[4]": 0.1152521032579293, "added_mass[5]": 0.19641499240694965,
           "d_lin[1]": 10.63743269378309, "d_lin[3]": 39.654179574067506,
           "d_lin[4]": 0.5794277011635582, "d_quad[1]": 129.4794278380526,
           "d_quad[2]": 268.73226167586176, "d_quad[3]": 161.3860485492736,
           "d_quad[4]": 0.5050988344170495, "d_quad[5]": 1.524192791539247,
           "W": 99.14879773273927, "B": 168.01705523907447, "zb": -0.008894987236233182,
           "disturbance_phase": 12.343656717210491})
}

#[test]
fn a_buoyant_vehicle_that_capsized_under_direct_allocation_now_tracks() {
    let mut w = worker();
    // Direct allocation, tau_applied unwired: the vertical thrusters push down in reverse,
    // saturate, and the command shrinks with its pitch moment: a capsize in pitch.
    let direct = with_thrusters(
        request("direct", 100.0, buoyant_vehicle(), json!({"mode": 1})),
        json!({"allocation": 1}),
    );
    let r = w.run(&direct);
    assert_eq!(r.outcome, Outcome::Discarded, "{r:?}");
    assert!(
        r.message.as_deref().unwrap().contains("pitch theta"),
        "{r:?}"
    );
    // The thrusters can hold it: 68.9 N down and the pitch moment either way.
    let heave = 168.01705523907447 - 99.14879773273927;
    let held = uuv::thrusters::attainable::key_numbers(&Default::default(), heave).unwrap();
    assert!(
        held.heave_held && held.pitch.min < -6.0 && held.pitch.max > 6.0,
        "{held:?}"
    );
    // Prioritized allocation and tau_applied (the defaults a user wires): it tracks.
    let prioritized = RunRequest {
        tau_applied: true,
        ..with_thrusters(
            request("prioritized", 100.0, buoyant_vehicle(), json!({"mode": 1})),
            json!({"allocation": 2}),
        )
    };
    let r = w.run(&prioritized);
    assert_eq!(r.outcome, Outcome::Ok, "{r:?}");
    let rms = r.metrics.unwrap().late_rms;
    assert!(rms.iter().all(|&x| x < 1e-3), "{rms:?}");
}
