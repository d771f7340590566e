//! The plant as FMI 2.0 and FMI 3.0 Model Exchange through the packaged FMU's C ABI: its
//! derivatives are the library's right-hand side bit for bit, RK4 over them follows the Co-Simulation plant
//! to rounding, its directional derivatives are the library's exact ones and agree with
//! central differences of its own derivatives, the pitch bound is a state event that ends
//! the simulation with the Co-Simulation discard's message, and misuse is refused by name.

use uuv::plant::{Plant, PlantConfig, PlantState};
use uuv::{ModelError, Vector5};
use uuv_fmu_tests::{DISCARD, ERROR, Fmu, Instance, OK, Packaged, WARNING, plant};

use plant::vr;

const NX: usize = 10;

/// A tiny deterministic generator (xorshift64*), uniform in [lo, hi).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    fn vector(&mut self, lo: f64, hi: f64) -> Vector5 {
        Vector5::from_fn(|_, _| self.uniform(lo, hi))
    }
}

fn run(first: u32, n: u32) -> Vec<u32> {
    (first..first + n).collect()
}

/// A Model Exchange instance in Continuous-Time Mode with `params` set at initialization.
fn me_instance(fmu: &Fmu, params: &[(u32, f64)]) -> Instance {
    let p = fmu.instantiate_model_exchange("plant");
    assert_eq!(p.enter_init(0.0, None), OK);
    for &(vr, x) in params {
        assert_eq!(p.set_real(&[vr], &[x]), OK, "{}", p.log().dump());
    }
    assert_eq!(p.exit_init(), OK, "{}", p.log().dump());
    let (s, info) = p.new_discrete_states();
    assert_eq!((s, info.terminateSimulation), (OK, 0));
    assert_eq!(p.enter_continuous_time_mode(), OK);
    p
}

fn state(x: &[f64]) -> PlantState {
    PlantState {
        eta: Vector5::from_column_slice(&x[..5]),
        nu: Vector5::from_column_slice(&x[5..]),
    }
}

fn flat(s: &PlantState) -> [f64; NX] {
    let mut x = [0.0; NX];
    x[..5].copy_from_slice(s.eta.as_slice());
    x[5..].copy_from_slice(s.nu.as_slice());
    x
}

/// A random state (pitch within +-1.4 rad), force and time.
fn random_point(rng: &mut Rng) -> (f64, PlantState, Vector5, Vector5) {
    let mut eta = rng.vector(-5.0, 5.0);
    eta[3] = rng.uniform(-1.4, 1.4);
    eta[4] = rng.uniform(-3.0, 3.0);
    let x = PlantState {
        eta,
        nu: rng.vector(-2.0, 2.0),
    };
    (
        rng.uniform(0.0, 100.0),
        x,
        rng.vector(-200.0, 200.0),
        rng.vector(-20.0, 20.0),
    )
}

fn set_point(p: &Instance, t: f64, x: &PlantState, tau: &Vector5, tau_ext: &Vector5) {
    assert_eq!(p.set_time(t), OK);
    assert_eq!(p.set_continuous_states(&flat(x)), OK);
    assert_eq!(p.set_real(&run(vr::TAU, 5), tau.as_slice()), OK);
    assert_eq!(p.set_real(&run(vr::TAU_EXT, 5), tau_ext.as_slice()), OK);
}

const CURRENT: [f64; 3] = [0.3, -0.2, 0.1];

#[test]
fn the_derivatives_are_the_right_hand_side_bit_for_bit() {
    let fmu = Fmu::load(plant::ID);
    for current in [false, true] {
        let params: Vec<(u32, f64)> = if current {
            (0..3)
                .map(|i| (vr::CURRENT + i, CURRENT[i as usize]))
                .collect()
        } else {
            Vec::new()
        };
        let p = me_instance(&fmu, &params);
        let library = Plant::new(&PlantConfig {
            current: if current { CURRENT } else { [0.0; 3] },
            ..Default::default()
        })
        .unwrap();
        let mut rng = Rng(0x5eed_0001 + current as u64);
        for _ in 0..1000 {
            let (t, x, tau, tau_ext) = random_point(&mut rng);
            set_point(&p, t, &x, &tau, &tau_ext);
            let mut dx = [0.0; NX];
            assert_eq!(p.get_derivatives(&mut dx), OK);
            let f = library.derivative(t, &x, &(tau + tau_ext)).unwrap();
            assert_eq!(dx, flat(&f), "t = {t}, x = {x:?}");
            // the derivative variables read the same values
            let (mut eta_dot, mut nu_dot) = ([0.0; 5], [0.0; 5]);
            assert_eq!(p.get_real(&run(vr::ETA_DOT, 5), &mut eta_dot), OK);
            assert_eq!(p.get_real(&run(vr::NU_DOT, 5), &mut nu_dot), OK);
            assert_eq!((&eta_dot[..], &nu_dot[..]), (&dx[..5], &dx[5..]));
            let mut back = [0.0; NX];
            assert_eq!(p.get_continuous_states(&mut back), OK);
            assert_eq!(back, flat(&x));
        }
    }
}

/// Classical RK4 over the FMU's derivatives with the plant's own sub-step (max_step = h)
/// against the Co-Simulation plant stepping h: the Co-Simulation RK4 takes its stage
/// attitudes and disturbance phases by angle addition (`uuv::plant`, a speed measure that
/// matches libm to about an ulp), so the two agree to rounding, not bit for bit.
#[test]
fn rk4_over_the_derivatives_follows_the_co_simulation_plant_to_rounding() {
    let fmu = Fmu::load(plant::ID);
    let (h, steps) = (1e-3, 10_000);
    let eta_0 = [0.5, -0.3, 1.0, 0.4, 0.8];
    let nu_0 = [0.3, -0.2, 0.1, 0.2, -0.3];
    // a constant force that keeps the pitched vehicle moving without capsizing (the
    // disturbance off: uncontrolled, it capsizes within a second)
    let tau = [10.0, -5.0, 5.0, -0.4, 0.3];
    let mut params: Vec<(u32, f64)> = Vec::new();
    params.extend((0..5).map(|i| (vr::ETA_0 + i, eta_0[i as usize])));
    params.extend((0..5).map(|i| (vr::NU_0 + i, nu_0[i as usize])));
    let me = fmu.instantiate_model_exchange("plant");
    assert_eq!(me.enter_init(0.0, None), OK);
    for &(vr, x) in &params {
        assert_eq!(me.set_real(&[vr], &[x]), OK);
    }
    assert_eq!(me.set_boolean(&[vr::DISTURBANCE_ENABLED], &[false]), OK);
    assert_eq!(me.exit_init(), OK);
    assert_eq!(me.new_discrete_states().0, OK);
    assert_eq!(me.enter_continuous_time_mode(), OK);
    assert_eq!(me.set_real(&run(vr::TAU, 5), &tau), OK);
    let cs = fmu.instantiate("plant");
    assert_eq!(cs.enter_init(0.0, None), OK);
    for &(vr, x) in &params {
        assert_eq!(cs.set_real(&[vr], &[x]), OK);
    }
    assert_eq!(cs.set_boolean(&[vr::DISTURBANCE_ENABLED], &[false]), OK);
    assert_eq!(cs.exit_init(), OK);
    assert_eq!(cs.set_real(&run(vr::TAU, 5), &tau), OK);

    let f = |t: f64, x: &[f64; NX]| {
        assert_eq!(me.set_time(t), OK);
        assert_eq!(me.set_continuous_states(x), OK);
        let mut dx = [0.0; NX];
        assert_eq!(me.get_derivatives(&mut dx), OK);
        dx
    };
    let add = |x: &[f64; NX], k: &[f64; NX], c: f64| std::array::from_fn(|i| x[i] + k[i] * c);
    let mut x = [0.0; NX];
    assert_eq!(me.get_continuous_states(&mut x), OK);
    let (mut worst, mut identical) = (0.0f64, 0);
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = f(t, &x);
        let k2 = f(t + 0.5 * h, &add(&x, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &add(&x, &k2, 0.5 * h));
        let k4 = f(t + h, &add(&x, &k3, h));
        x = std::array::from_fn(|i| x[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0));
        assert_eq!(cs.do_step(t, h), OK);
        let (eta, nu) = (cs.reals::<5>(vr::ETA), cs.reals::<5>(vr::NU));
        let y: [f64; NX] = std::array::from_fn(|i| if i < 5 { eta[i] } else { nu[i - 5] });
        let d = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        worst = worst.max(d);
        identical += (x == y) as usize;
    }
    println!(
        "RK4 over the Model Exchange derivatives vs the Co-Simulation plant, {steps} steps: max \
         |difference| {worst:e}, bit-identical at {identical} step ends"
    );
    // a one-step difference of at most 1e-15 relative (uuv's test of the stage attitudes),
    // accumulated over the steps
    assert!(worst <= steps as f64 * 1e-15 * 10.0, "{worst:e}");
}

/// The directional derivatives of the derivatives (and of eta_ddot) with respect to every
/// state and input: the library's exact ones (`uuv::plant`, whose own tests check them
/// against an independent dual-number transcription to 1e-15) bit for bit, and central
/// differences of the FMU's own derivatives to the accuracy central differences have.
#[test]
fn the_directional_derivatives_are_exact_and_agree_with_central_differences() {
    let fmu = Fmu::load(plant::ID);
    let p = me_instance(&fmu, &[]);
    let library = Plant::new(&PlantConfig::default()).unwrap();
    let unknowns: Vec<u32> = run(vr::ETA_DOT, 5)
        .into_iter()
        .chain(run(vr::NU_DOT, 5))
        .collect();
    let states: Vec<u32> = run(vr::ETA, 5).into_iter().chain(run(vr::NU, 5)).collect();
    let mut rng = Rng(0xd1ff);
    let (mut worst_cd, mut compared) = (0.0f64, 0);
    for _ in 0..1000 {
        let (t, x, tau, tau_ext) = random_point(&mut rng);
        set_point(&p, t, &x, &tau, &tau_ext);
        let force = tau + tau_ext;
        // (known vr, direction in x, direction in tau)
        let mut directions: Vec<(u32, PlantState, Vector5)> = Vec::new();
        for j in 0..NX {
            let mut e = [0.0; NX];
            e[j] = 1.0;
            directions.push((states[j], state(&e), Vector5::zeros()));
        }
        for j in 0..5 {
            let mut e = Vector5::zeros();
            e[j] = 1.0;
            directions.push((vr::TAU + j as u32, PlantState::default(), e));
            directions.push((vr::TAU_EXT + j as u32, PlantState::default(), e));
        }
        for (known, dx, dtau) in &directions {
            let mut sens = [0.0; NX];
            assert_eq!(
                p.get_directional_derivative(&unknowns, &[*known], &[1.0], &mut sens),
                OK
            );
            let (_, df) = library
                .derivative_directional(t, &x, &force, dx, dtau)
                .unwrap();
            assert_eq!(sens, flat(&df), "d/d vr {known} at t = {t}");
            let mut ddot = [0.0; 5];
            assert_eq!(
                p.get_directional_derivative(&run(vr::ETA_DDOT, 5), &[*known], &[1.0], &mut ddot),
                OK
            );
            let (_, (dy, _)) = library
                .outputs_directional(t, &x, &force, dx, dtau)
                .unwrap();
            assert_eq!(&ddot[..], dy.eta_ddot.as_slice());
        }
        // Central differences through the FMU's own derivatives, away from the kink of the
        // quadratic damping |nu| nu at nu = 0 (not twice differentiable there).
        if x.nu.iter().any(|v| v.abs() < 1e-2) {
            continue;
        }
        compared += 1;
        let h = 1e-5;
        for j in 0..NX {
            let mut sens = [0.0; NX];
            assert_eq!(
                p.get_directional_derivative(&unknowns, &[states[j]], &[1.0], &mut sens),
                OK
            );
            let at = |s: f64| {
                let mut xs = flat(&x);
                xs[j] += s * h;
                assert_eq!(p.set_continuous_states(&xs), OK);
                let mut dx = [0.0; NX];
                assert_eq!(p.get_derivatives(&mut dx), OK);
                dx
            };
            let (hi, lo) = (at(1.0), at(-1.0));
            let scale = sens.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for i in 0..NX {
                let cd = (hi[i] - lo[i]) / (2.0 * h);
                worst_cd = worst_cd.max((cd - sens[i]).abs() / scale);
            }
            assert_eq!(p.set_continuous_states(&flat(&x)), OK);
        }
    }
    println!(
        "central differences (h = 1e-5) vs the directional derivatives at {compared} points: \
         worst relative difference {worst_cd:e}"
    );
    assert!(compared > 500, "{compared}");
    // truncation O(h^2 f''') and rounding O(eps |f| / h) are each about 1e-8 here
    assert!(worst_cd < 1e-6, "{worst_cd:e}");
}

/// Uncontrolled under the paper's disturbance the vehicle pitches over within seconds: the
/// pitch margin crosses zero, and the event update ends the simulation with the message the
/// Co-Simulation discard gives at that pitch.
#[test]
fn the_pitch_bound_is_a_state_event_that_ends_the_simulation() {
    let fmu = Fmu::load(plant::ID);
    let p = me_instance(&fmu, &[]);
    let mut z = [0.0; Plant::EVENT_INDICATORS];
    assert_eq!(p.get_event_indicators(&mut z), OK);
    assert!(z.iter().all(|z| *z > 0.0), "{z:?}");
    // explicit Euler with small steps until the pitch margin changes sign, then bisect it
    let h = 1e-4;
    let (mut t, mut x) = (0.0, [0.0; NX]);
    assert_eq!(p.get_continuous_states(&mut x), OK);
    let mut crossed = false;
    for _ in 0..200_000 {
        let mut dx = [0.0; NX];
        assert_eq!(p.get_derivatives(&mut dx), OK);
        let next: [f64; NX] = std::array::from_fn(|i| x[i] + h * dx[i]);
        assert_eq!(p.set_time(t + h), OK);
        assert_eq!(p.set_continuous_states(&next), OK);
        assert_eq!(p.get_event_indicators(&mut z), OK);
        if z[0] <= 0.0 {
            crossed = true;
            x = next;
            t += h;
            break;
        }
        let (s, enter, terminate) = p.completed_integrator_step();
        assert_eq!((s, enter, terminate), (OK, false, false));
        x = next;
        t += h;
    }
    assert!(crossed, "the pitch bound was not reached by t = {t}");
    assert_eq!(p.enter_event_mode(), OK);
    let (s, info) = p.new_discrete_states();
    assert_eq!(
        (s, info.terminateSimulation),
        (WARNING, 1),
        "{}",
        p.log().dump()
    );
    let expected = ModelError::PitchSingular {
        theta: x[3],
        limit: uuv::vehicle::PITCH_MAX,
    }
    .to_string();
    assert!(
        p.log().contains(&expected),
        "{}\nexpected {expected}",
        p.log().dump()
    );
    assert_eq!(p.terminate(), OK);
    // beyond the bound the derivatives are undefined: a discard, and the array untouched
    let p = me_instance(&fmu, &[]);
    let mut beyond = x;
    // past pi/2 (the next double above FRAC_PI_2, which is just below pi/2)
    beyond[3] = f64::from_bits(std::f64::consts::FRAC_PI_2.to_bits() + 1);
    assert_eq!(p.set_continuous_states(&beyond), OK);
    let mut dx = [7.0; NX];
    assert_eq!(p.get_derivatives(&mut dx), DISCARD);
    assert_eq!(dx, [7.0; NX]);
    // a solver without root finding learns it at its completed step
    let (s, _, terminate) = p.completed_integrator_step();
    assert_eq!((s, terminate), (WARNING, true));
}

#[test]
fn misuse_is_refused_by_name() {
    let fmu = Fmu::load(plant::ID);
    // a Model Exchange function on a Co-Simulation instance, and the other way round
    let cs = fmu.instantiate("plant");
    assert_eq!(cs.enter_init(0.0, None), OK);
    assert_eq!(cs.exit_init(), OK);
    let mut n = [0.0; NX];
    assert_eq!(cs.get_nominals_of_continuous_states(&mut n), ERROR);
    assert!(
        cs.log().contains("fmi2GetNominalsOfContinuousStates"),
        "{}",
        cs.log().dump()
    );
    let p = me_instance(&fmu, &[]);
    assert_eq!(p.do_step(0.0, 1e-3), ERROR);
    assert!(
        p.log()
            .contains("illegal call sequence (state ContinuousTimeMode)"),
        "{}",
        p.log().dump()
    );
    // wrong counts, NaN states, NULL arrays
    let p = me_instance(&fmu, &[]);
    assert_eq!(p.set_continuous_states(&[0.0; 9]), ERROR);
    assert!(
        p.log().contains("nx: the host passed 9, the model has 10"),
        "{}",
        p.log().dump()
    );
    let p = me_instance(&fmu, &[]);
    let mut bad = [0.0; NX];
    bad[6] = f64::NAN;
    assert_eq!(p.set_continuous_states(&bad), ERROR);
    assert!(
        p.log()
            .contains("continuous state 6 (`nu[2]`) must be finite"),
        "{}",
        p.log().dump()
    );
    let p = me_instance(&fmu, &[]);
    let mut z = [0.0; 5];
    assert_eq!(p.get_event_indicators(&mut z), ERROR);
    assert!(
        p.log()
            .contains("the number of event indicators: the host passed 5, the model has 6")
    );
    let p = me_instance(&fmu, &[]);
    // SAFETY: a live component; NULL with nx > 0 is the misuse under test.
    let s = unsafe {
        p.binding()
            .fmi2GetDerivatives(p.component(), std::ptr::null_mut(), NX)
    };
    assert_eq!(s, ERROR);
    assert!(p.log().contains("NULL"), "{}", p.log().dump());
    // the per-communication-step randomness has no Model Exchange meaning
    let p = fmu.instantiate_model_exchange("plant");
    assert_eq!(p.enter_init(0.0, None), OK);
    assert_eq!(p.set_real(&[vr::ETA_NOISE_STD], &[0.01]), OK);
    assert_eq!(p.exit_init(), ERROR);
    assert!(
        p.log()
            .contains("eta_noise_std[1] = 0.01 but Model Exchange has no communication step"),
        "{}",
        p.log().dump()
    );
    // fmuType outside the enumeration
    let args = uuv_fmu_tests::InstantiateArgs {
        fmu_type: 7,
        ..fmu.args("plant")
    };
    let log = fmu.instantiate_with(args).unwrap_err();
    assert!(log.contains("fmuType 7 is not supported"), "{}", log.dump());
}

// ---- FMI 3.0 ---------------------------------------------------------------------------

mod fmi3 {
    use super::*;
    use uuv_fmu_tests::fmi3::{Fmu3, Instance3};

    /// An FMI 3.0 Model Exchange instance in Continuous-Time Mode.
    fn me_instance(fmu: &Fmu3) -> Instance3 {
        let p = fmu.instantiate_model_exchange("plant");
        assert_eq!(p.enter_init(0.0, None), OK);
        assert_eq!(p.exit_init(), OK, "{}", p.log().dump());
        let (s, out) = p.update_discrete_states();
        assert_eq!(s, OK);
        assert!(!out.terminate_simulation);
        assert_eq!(p.enter_continuous_time_mode(), OK);
        p
    }

    fn set_point(
        p: &Instance3,
        fmu: &Fmu3,
        t: f64,
        x: &PlantState,
        tau: &Vector5,
        tau_ext: &Vector5,
    ) {
        assert_eq!(p.set_time(t), OK);
        assert_eq!(p.set_continuous_states(&flat(x)), OK);
        assert_eq!(p.set_float64(&[fmu.vr("tau")], tau.as_slice()), OK);
        assert_eq!(p.set_float64(&[fmu.vr("tau_ext")], tau_ext.as_slice()), OK);
    }

    #[test]
    fn the_derivatives_are_the_right_hand_side_bit_for_bit() {
        let fmu = Fmu3::load(plant::ID);
        let p = me_instance(&fmu);
        let library = Plant::new(&PlantConfig::default()).unwrap();
        let mut rng = Rng(0x5eed_0003);
        for _ in 0..1000 {
            let (t, x, tau, tau_ext) = random_point(&mut rng);
            set_point(&p, &fmu, t, &x, &tau, &tau_ext);
            let mut dx = [0.0; NX];
            assert_eq!(p.get_continuous_state_derivatives(&mut dx), OK);
            let f = library.derivative(t, &x, &(tau + tau_ext)).unwrap();
            assert_eq!(dx, flat(&f), "t = {t}, x = {x:?}");
            let mut derivatives = [0.0; NX];
            assert_eq!(
                p.get_float64(&[fmu.vr("eta_dot"), fmu.vr("nu_dot")], &mut derivatives),
                OK
            );
            assert_eq!(derivatives, dx);
        }
    }

    /// FMI 3.0 knowns are whole arrays: the direction of state j is the seed e_j over the
    /// array's elements. The sensitivities are the library's exact tangents bit for bit.
    #[test]
    fn the_directional_derivatives_are_the_librarys_exact_ones() {
        let fmu = Fmu3::load(plant::ID);
        let p = me_instance(&fmu);
        let library = Plant::new(&PlantConfig::default()).unwrap();
        let unknowns = [fmu.vr("eta_dot"), fmu.vr("nu_dot")];
        let mut rng = Rng(0xd1ff_0003);
        for _ in 0..1000 {
            let (t, x, tau, tau_ext) = random_point(&mut rng);
            set_point(&p, &fmu, t, &x, &tau, &tau_ext);
            let force = tau + tau_ext;
            for (array, is_state) in [
                ("eta", true),
                ("nu", true),
                ("tau", false),
                ("tau_ext", false),
            ] {
                for j in 0..5 {
                    let mut seed = [0.0; 5];
                    seed[j] = 1.0;
                    let (mut dx, mut dtau) = (PlantState::default(), Vector5::zeros());
                    match (array, is_state) {
                        ("eta", _) => dx.eta[j] = 1.0,
                        ("nu", _) => dx.nu[j] = 1.0,
                        _ => dtau[j] = 1.0,
                    }
                    let mut sens = [0.0; NX];
                    assert_eq!(
                        p.get_directional_derivative(&unknowns, &[fmu.vr(array)], &seed, &mut sens),
                        OK,
                        "{}",
                        p.log().dump()
                    );
                    let (_, df) = library
                        .derivative_directional(t, &x, &force, &dx, &dtau)
                        .unwrap();
                    assert_eq!(sens, flat(&df), "d/d {array}[{}] at t = {t}", j + 1);
                }
            }
        }
    }

    #[test]
    fn the_pitch_bound_ends_the_simulation() {
        let fmu = Fmu3::load(plant::ID);
        let p = me_instance(&fmu);
        let mut x = [0.0; NX];
        assert_eq!(p.get_continuous_states(&mut x), OK);
        x[3] = uuv::vehicle::PITCH_MAX + 1e-9;
        assert_eq!(p.set_continuous_states(&x), OK);
        let mut z = [0.0; Plant::EVENT_INDICATORS];
        assert_eq!(p.get_event_indicators(&mut z), OK);
        assert!(z[0] < 0.0, "{z:?}");
        // defined a little beyond the bound, where a solver locates the event
        let mut dx = [0.0; NX];
        assert_eq!(p.get_continuous_state_derivatives(&mut dx), OK);
        assert!(dx.iter().all(|v| v.is_finite()));
        assert_eq!(p.enter_event_mode(), OK);
        let (s, out) = p.update_discrete_states();
        assert_eq!((s, out.terminate_simulation), (WARNING, true));
    }
}
