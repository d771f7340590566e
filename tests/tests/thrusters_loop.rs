//! The Rust master with the thruster FMU between the controller and the plant
//! (`uuv_master::ClosedLoop::with_thrusters`), through the packaged FMUs' C ABI. Every run
//! is compared bit for bit with a plain-Rust reference built from the library
//! (`uuv::plant::Plant`, `uuv::control::Controller`, `uuv::thrusters::Thrusters`) and stepped
//! in the call order of uuvfmu's fmpy master (`run_closed_loop(..., thrusters_fmu=...)`, its
//! Gauss-Seidel and Jacobi variants): every recorded plant and controller output and every
//! thruster output (tau, thrust, power, alpha, roll moment) of every sample, and where a run
//! capsizes, the step it ends at. The FMI 3.0 FMUs give the FMI 2.0 bits; `with_measured`
//! wiring the plant's true outputs again changes nothing, wiring its `eta_meas` block gives the
//! controller the plant's noise; and no step of the master allocates.

use fmu_host::alloc::{CountingAllocator, allocations};
use uuv::Vector5;
use uuv::control::{ControlOutput, Controller, ControllerState, Ftdsmc, Measurement, Pd};
use uuv::plant::{Plant, PlantOutputs, Stepper};
use uuv::scenario::PaperReference;
use uuv::sim::{Sample, SimConfig};
use uuv::thrusters::{AllocationMethod, ThrusterConfig, ThrusterOutputs, Thrusters};
use uuv_fmu_tests::fmi3::{Fmu3, Instance3, VarType, paper_instances3};
use uuv_fmu_tests::{
    ClosedLoop, Coupling, CsSlave, DISCARD, Fmu, Instance, Packaged, Status, controller, diff_runs,
    plant, thrusters,
};

// Counts the host side's allocations (the master's, fmu-host's); the FMUs' own go through
// their libraries' malloc (their no-alloc tests are the FMU crates').
#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

const H: f64 = 1e-3;

/// One closed loop with the thrusters.
#[derive(Clone, Copy, Debug)]
struct Case {
    mode: i32,
    coupling: Coupling,
    /// `thruster_failed` (0: none).
    failed: i32,
    /// `allocation` (the thruster FMU's 1 direct, 2 prioritized).
    allocation: i32,
    tau_lag: f64,
    /// The plant's constant current, earth frame [m/s].
    current: [f64; 3],
    t_end: f64,
}

const BASE: Case = Case {
    mode: controller::MODE_FTDSMC,
    coupling: Coupling::GaussSeidel,
    failed: 0,
    allocation: thrusters::ALLOCATION_PRIORITIZED,
    tau_lag: 0.05,
    current: [0.0; 3],
    t_end: 20.0,
};

/// What a run recorded: the samples, the thruster outputs at each, and where it stopped
/// (the step k whose plant step failed, with the status), if it did.
#[derive(Debug)]
struct Recorded {
    samples: Vec<Sample>,
    thrusters: Vec<ThrusterOutputs>,
    stopped: Option<(usize, Status)>,
}

fn steps(case: &Case) -> usize {
    (case.t_end / H).round() as usize
}

impl Recorded {
    /// Empty, with room for the n + 1 samples of a `case` of n steps.
    fn for_case(case: &Case) -> Recorded {
        let n = steps(case);
        Recorded {
            samples: Vec::with_capacity(n + 1),
            thrusters: Vec::with_capacity(n + 1),
            stopped: None,
        }
    }
}

/// Steps `lp` through `case`, recording what the master returns.
fn drive<P: CsSlave, C: CsSlave, T: CsSlave>(mut lp: ClosedLoop<P, C, T>, case: &Case) -> Recorded {
    let n = steps(case);
    let mut r = Recorded::for_case(case);
    for k in 0..=n {
        let s = if k < n { lp.step() } else { lp.sample() };
        match s {
            Ok(s) => {
                r.samples.push(*s);
                r.thrusters.push(lp.thruster_outputs().expect("thrusters"));
            }
            Err((_, status)) => {
                r.stopped = Some((k, status));
                break;
            }
        }
    }
    r
}

/// The three FMI 2.0 FMUs, initialized for `case` (plant and controller otherwise at their
/// start values: the paper scenario).
fn instances(fmus: &(Fmu, Fmu, Fmu), case: &Case) -> (Instance, Instance, Instance) {
    let p = fmus.0.instantiate("plant");
    p.expect_ok(p.enter_init(0.0, None), "plant enter init");
    p.expect_ok(
        p.set_real(
            &uuv_fmu_tests::consecutive::<3>(plant::vr::CURRENT),
            &case.current,
        ),
        "current",
    );
    p.expect_ok(p.exit_init(), "plant exit init");
    let c = fmus.1.instantiate("controller");
    c.expect_ok(c.enter_init(0.0, None), "controller enter init");
    c.expect_ok(c.set_integer(&[controller::vr::MODE], &[case.mode]), "mode");
    c.expect_ok(c.exit_init(), "controller exit init");
    let t = fmus.2.instantiate("thrusters");
    t.expect_ok(t.enter_init(0.0, None), "thrusters enter init");
    t.expect_ok(
        t.set_integer(&[thrusters::vr::THRUSTER_FAILED], &[case.failed]),
        "thruster_failed",
    );
    t.expect_ok(
        t.set_real(&[thrusters::vr::TAU_LAG], &[case.tau_lag]),
        "tau_lag",
    );
    t.expect_ok(
        t.set_integer(&[thrusters::vr::ALLOCATION], &[case.allocation]),
        "allocation",
    );
    t.expect_ok(t.exit_init(), "thrusters exit init");
    (p, c, t)
}

fn fmus() -> (Fmu, Fmu, Fmu) {
    (
        Fmu::load(plant::ID),
        Fmu::load(controller::ID),
        Fmu::load(thrusters::ID),
    )
}

fn through_fmus(fmus: &(Fmu, Fmu, Fmu), case: &Case) -> Recorded {
    let (p, c, t) = instances(fmus, case);
    drive(
        ClosedLoop::new(p, c, H)
            .with_coupling(case.coupling)
            .with_thrusters(t),
        case,
    )
}

/// The plain-Rust reference of the three-FMU loop: the library's plant, controller and
/// thrusters, each holding what its FMU holds, called in the fmpy master's order.
struct Reference {
    plant: Stepper,
    law: Controller,
    law_state: ControllerState,
    reference: PaperReference,
    thr: Thrusters,
    /// The thruster FMU's alpha output (1 before its first step).
    alpha: f64,
    /// The plant's tau input (the thrusters' tau of the last step).
    tau_plant: Vector5,
    /// The controller's eta, eta_dot, eta_ddot inputs (0 before the first set).
    inputs: Measurement,
    jacobi: bool,
    k: usize,
    t_state: f64,
}

impl Reference {
    fn new(case: &Case) -> Self {
        let law = match case.mode {
            controller::MODE_FTDSMC => Controller::Ftdsmc(Ftdsmc::paper_default()),
            _ => Controller::Pd(Pd::default()),
        };
        let mut config = SimConfig::paper(law);
        config.plant.current = case.current;
        let mut tc = ThrusterConfig {
            tau_lag: case.tau_lag,
            allocation: match case.allocation {
                thrusters::ALLOCATION_DIRECT => AllocationMethod::Direct,
                _ => AllocationMethod::Prioritized,
            },
            ..ThrusterConfig::default()
        };
        if case.failed > 0 {
            tc.failed[case.failed as usize - 1] = true;
        }
        Reference {
            plant: Stepper::new(Plant::new(&config.plant).unwrap(), config.initial),
            law,
            law_state: law.initial_state(),
            reference: config.reference,
            thr: Thrusters::new(tc).unwrap(),
            alpha: 1.0,
            tau_plant: Vector5::zeros(),
            inputs: Measurement {
                eta: Vector5::zeros(),
                eta_dot: Vector5::zeros(),
                eta_ddot: Vector5::zeros(),
            },
            jacobi: case.coupling == Coupling::Jacobi,
            k: 0,
            t_state: 0.0,
        }
    }

    /// The plant's outputs at t_state.
    fn plant_outputs(&self) -> PlantOutputs {
        let (out, _) = self.plant.outputs(self.t_state, &self.tau_plant).unwrap();
        out.check_finite().unwrap();
        out
    }

    fn controller_outputs(&self) -> ControlOutput {
        let r = self.reference.sample(self.t_state);
        self.law.output(&self.law_state, &self.inputs, &r).unwrap()
    }

    fn set_inputs(&mut self, p: &PlantOutputs) {
        self.inputs = Measurement {
            eta: p.eta,
            eta_dot: p.eta_dot,
            eta_ddot: p.eta_ddot,
        };
    }

    /// Steps 1-2 (and the thrusters' command and outputs): plant outputs, controller inputs
    /// and outputs (Jacobi after t_0: outputs first), the thrusters' outputs.
    fn sample(&mut self, stepping: bool) -> (Sample, ThrusterOutputs) {
        let p = self.plant_outputs();
        let c = if self.jacobi && self.k > 0 && stepping {
            let c = self.controller_outputs();
            self.set_inputs(&p);
            c
        } else {
            self.set_inputs(&p);
            self.controller_outputs()
        };
        // The thrusters' outputs do not depend on the command just set (no feedthrough).
        let t = self.thr.outputs(self.alpha);
        let sample = Sample {
            t: self.t_state,
            plant: p,
            control: c,
        };
        (sample, t)
    }

    /// One communication step; Err: the plant refused it (the FMU's discard).
    fn step(&mut self) -> Result<(Sample, ThrusterOutputs), ()> {
        let (s, t) = self.sample(true);
        let tk = self.k as f64 * H;
        self.tau_plant = t.tau;
        self.plant.step(tk, H, &self.tau_plant).map_err(|_| ())?;
        let r = self.reference.sample(tk);
        self.law
            .advance(&mut self.law_state, &self.inputs, &r, H)
            .unwrap();
        self.alpha = self.thr.step(&s.control.tau, tk, H).unwrap().alpha;
        self.k += 1;
        self.t_state = tk + H;
        Ok((s, t))
    }

    fn run(case: &Case) -> Recorded {
        let mut lib = Reference::new(case);
        let n = steps(case);
        let mut r = Recorded::for_case(case);
        for k in 0..=n {
            let x = if k < n {
                lib.step()
            } else {
                Ok(lib.sample(false))
            };
            match x {
                Ok((s, t)) => {
                    r.samples.push(s);
                    r.thrusters.push(t);
                }
                Err(()) => {
                    r.stopped = Some((k, DISCARD));
                    break;
                }
            }
        }
        r
    }
}

fn thruster_bits(x: &[ThrusterOutputs]) -> Vec<u64> {
    x.iter()
        .flat_map(|o| {
            o.tau
                .iter()
                .chain(o.thrust.iter())
                .chain([o.power, o.alpha, o.roll].iter())
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Bit for bit: every sample (time, plant and controller outputs), every thruster output, and
/// where the run stopped.
fn assert_same(got: &Recorded, want: &Recorded, what: &str) {
    assert_eq!(got.stopped, want.stopped, "{what}: where the run stopped");
    let d = diff_runs(&got.samples, &want.samples);
    assert_eq!(d.unequal(), 0, "{what}: {d:?}");
    // diff_runs compares the 5-vectors; tau_d and the sample times are in it too.
    assert_eq!(
        thruster_bits(&got.thrusters),
        thruster_bits(&want.thrusters),
        "{what}: thruster outputs"
    );
}

#[test]
fn the_three_fmu_loop_gives_the_plain_rust_references_bits() {
    let fmus = fmus();
    let cases = [
        // The demo's run: FTDSMC through the Heavy with the 50 ms lag, the full 100 s.
        Case {
            t_end: 100.0,
            ..BASE
        },
        // PD saturates the T200s in its first second (direct allocation, alpha < 1).
        Case {
            mode: controller::MODE_PD,
            ..BASE
        },
        // A one-step coupling delay on top, a failed thruster that is survived, a current.
        Case {
            coupling: Coupling::Jacobi,
            failed: 7,
            current: [0.2, -0.1, 0.05],
            ..BASE
        },
        Case {
            mode: controller::MODE_PD,
            coupling: Coupling::Jacobi,
            tau_lag: 0.0,
            ..BASE
        },
    ];
    for case in &cases {
        let got = through_fmus(&fmus, case);
        let want = Reference::run(case);
        assert_same(&got, &want, &format!("{case:?}"));
        assert_eq!(got.stopped, None, "{case:?}");
        let min_alpha = got.thrusters.iter().map(|o| o.alpha).fold(1.0, f64::min);
        if case.mode == controller::MODE_PD {
            assert!(min_alpha < 0.5, "{case:?}: PD saturates, alpha {min_alpha}");
        }
        if case.failed > 0 {
            let i = case.failed as usize - 1;
            assert!(got.thrusters.iter().all(|o| o.thrust[i] == 0.0));
        }
        // The plant got the thrusters' tau, not the command: the loops differ from the
        // two-FMU one (lag and delay), yet FTDSMC still tracks.
        let late = got.samples.iter().filter(|s| s.t >= case.t_end / 2.0);
        let worst = late
            .flat_map(|s| s.control.e.iter().copied().collect::<Vec<_>>())
            .fold(0.0, |m: f64, e| m.max(e.abs()));
        if case.mode == controller::MODE_FTDSMC {
            assert!(worst < 1e-3, "{case:?}: late max |e| {worst}");
        }
        eprintln!(
            "{case:?}: {} samples equal bit for bit, min alpha {min_alpha:.3}, late max |e| {worst:.2e}",
            got.samples.len()
        );
    }
}

#[test]
fn a_capsizing_failure_ends_at_the_references_step() {
    // With thruster 5 failed and direct allocation, FTDSMC in the paper scenario capsizes in
    // pitch within seconds (docs/DEMO.md, "Failures"): the plant discards the same step the
    // library refuses.
    let fmus = fmus();
    for coupling in [Coupling::GaussSeidel, Coupling::Jacobi] {
        let case = Case {
            failed: 5,
            allocation: thrusters::ALLOCATION_DIRECT,
            coupling,
            t_end: 10.0,
            ..BASE
        };
        let got = through_fmus(&fmus, &case);
        let want = Reference::run(&case);
        assert_same(&got, &want, &format!("{case:?}"));
        let (k, status) = got.stopped.expect("it capsizes");
        assert_eq!(status, DISCARD);
        assert!(k > 100 && k < 10_000, "{case:?}: stopped at step {k}");
    }
}

#[test]
fn the_fmi3_thrusters_loop_gives_the_fmi2_bits() {
    let case = Case {
        failed: 2,
        t_end: 5.0,
        ..BASE
    };
    let fmi2 = through_fmus(&fmus(), &case);
    let (pf, cf, tf) = (
        Fmu3::load(plant::ID),
        Fmu3::load(controller::ID),
        Fmu3::load(thrusters::ID),
    );
    let (p, c) = paper_instances3(&pf, &cf, case.mode, "");
    let t: Instance3 = tf.instantiate("thrusters");
    t.expect_ok(t.enter_init(0.0, None), "enter init");
    let failed = fmi3_export::vrs::fmi3_vr(VarType::Integer, thrusters::vr::THRUSTER_FAILED);
    t.expect_ok(t.set_int32(&[failed], &[case.failed]), "thruster_failed");
    t.expect_ok(t.exit_init(), "exit init");
    let fmi3 = drive(ClosedLoop::new(p, c, H).with_thrusters(t), &case);
    assert_same(&fmi3, &fmi2, "FMI 3.0 against FMI 2.0");
}

#[test]
fn measured_wiring_of_the_true_outputs_changes_no_bit() {
    // `with_measured(first)` takes the controller's inputs from the plant's 15 Reals at
    // `first`; pointed at the true eta..eta_ddot it must be the plain loop, bit for bit,
    // with and without thrusters.
    let fmus = fmus();
    let case = Case {
        mode: controller::MODE_PD,
        t_end: 5.0,
        ..BASE
    };
    let (p, c, t) = instances(&fmus, &case);
    let measured = drive(
        ClosedLoop::new(p, c, H)
            .with_measured(plant::vr::ETA)
            .with_thrusters(t),
        &case,
    );
    assert_same(&measured, &through_fmus(&fmus, &case), "measured = true");

    let (p, c, _) = instances(&fmus, &case);
    let mut lp = ClosedLoop::new(p, c, H).with_measured(plant::vr::ETA);
    let a = lp.run(steps(&case)).unwrap();
    assert_eq!(
        lp.measured_outputs().unwrap()[..5],
        a.last().unwrap().plant.eta.as_slice()[..]
    );
    let (p, c, _) = instances(&fmus, &case);
    let b = ClosedLoop::new(p, c, H).run(steps(&case)).unwrap();
    assert_eq!(diff_runs(&a, &b).unequal(), 0);
}

/// A two-FMU loop whose plant measures with `std` and `bias` on eta (seed 7), wired to the
/// plant's eta_meas block: the samples, and the measured block at each.
fn noisy_run(
    fmus: &(Fmu, Fmu, Fmu),
    std: f64,
    bias: f64,
    n: usize,
) -> (Vec<Sample>, Vec<[f64; 15]>) {
    let p = fmus.0.instantiate("plant");
    p.expect_ok(p.enter_init(0.0, None), "plant enter init");
    p.expect_ok(p.set_integer(&[plant::vr::SEED], &[7]), "seed");
    let five = uuv_fmu_tests::consecutive::<5>;
    p.expect_ok(
        p.set_real(&five(plant::vr::ETA_NOISE_STD), &[std; 5]),
        "std",
    );
    p.expect_ok(p.set_real(&five(plant::vr::ETA_BIAS), &[bias; 5]), "bias");
    p.expect_ok(p.exit_init(), "plant exit init");
    let c = fmus.1.instantiate("controller");
    c.init(0.0);
    let mut lp = ClosedLoop::new(p, c, H).with_measured(plant::vr::ETA_MEAS);
    let mut samples = Vec::with_capacity(n);
    let mut meas = Vec::with_capacity(n);
    for _ in 0..n {
        samples.push(*lp.step().unwrap());
        meas.push(*lp.measured_outputs().unwrap());
    }
    (samples, meas)
}

#[test]
fn measured_wiring_feeds_the_controller_the_plants_noisy_measurement() {
    let fmus = fmus();
    let n = 5000;
    // Zero noise and bias: the measured block is the true outputs, so the same run.
    let (quiet, quiet_meas) = noisy_run(&fmus, 0.0, 0.0, n);
    let (p, c, _) = instances(&fmus, &BASE);
    let plain = ClosedLoop::new(p, c, H).run(n).unwrap();
    assert_eq!(diff_runs(&quiet, &plain[..n]).unequal(), 0);
    for (s, m) in quiet.iter().zip(&quiet_meas) {
        assert_eq!(m[..5], s.plant.eta.as_slice()[..]);
    }
    // Noise and a bias on eta: the controller gets them (its e is measured minus desired),
    // the samples keep the true eta.
    let (std, bias) = (0.01, 0.003);
    let (noisy, meas) = noisy_run(&fmus, std, bias, n);
    for (s, m) in noisy.iter().zip(&meas) {
        let e_meas =
            uuv::control::tracking_error(&Vector5::from_column_slice(&m[..5]), &s.control.eta_d);
        assert_eq!(s.control.e, e_meas, "t = {}", s.t);
    }
    for i in 0..5 {
        let d: Vec<f64> = noisy
            .iter()
            .zip(&meas)
            .map(|(s, m)| m[i] - s.plant.eta[i])
            .collect();
        let mean = d.iter().sum::<f64>() / n as f64;
        let sd = (d.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt();
        // n = 5000 draws: the mean within 4 standard errors, the std within 5 %.
        assert!(
            (mean - bias).abs() < 4.0 * std / (n as f64).sqrt(),
            "axis {i}: mean {mean}"
        );
        assert!((sd / std - 1.0).abs() < 0.05, "axis {i}: std {sd}");
    }
    assert_ne!(diff_runs(&noisy, &plain[..n]).unequal(), 0);
}

#[test]
fn no_step_of_the_master_allocates() {
    let fmus = fmus();
    let case = Case {
        mode: controller::MODE_PD,
        ..BASE
    };
    let (p, c, t) = instances(&fmus, &case);
    let mut two = ClosedLoop::new(p, c, H);
    let (p, c, t2) = instances(&fmus, &case);
    drop(t);
    let mut three = ClosedLoop::new(p, c, H)
        .with_coupling(Coupling::Jacobi)
        .with_measured(plant::vr::ETA_MEAS)
        .with_thrusters(t2);
    for _ in 0..10 {
        two.step().unwrap();
        three.step().unwrap();
    }
    let before = allocations();
    for _ in 0..2000 {
        std::hint::black_box(two.step().unwrap());
        let s = *three.step().unwrap();
        std::hint::black_box((s, three.thruster_outputs(), three.measured_outputs()));
    }
    std::hint::black_box((*two.sample().unwrap(), *three.sample().unwrap()));
    assert_eq!(allocations() - before, 0, "allocations in 2 x 2000 steps");
}
