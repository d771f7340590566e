//! [`Stepper`]: the plant integrated with classical RK4 over a communication step
//! (docs/MODEL.md, "Plant"), what a Co-Simulation step of the plant FMU runs.

use serde::{Deserialize, Serialize};

use super::{Plant, PlantOutputs, PlantState, Start};
use crate::Vector5;
use crate::error::{ModelError, check_finite};
use crate::vehicle::Attitude;

/// A [`Plant`] and its state, advanced by [`Stepper::step`] and seen through
/// [`Stepper::outputs`]. It keeps the [`Start`] at the end of its last step, where its
/// outputs and its next step begin, so those pay for the start's libm calls once; a kept
/// start is used only while it is the start at (t, x), so results are the same bits as
/// [`Plant::outputs`] and a fresh step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stepper {
    plant: Plant,
    /// The state. A caller may set it (a Model Exchange host does): a start kept for another
    /// pose is then not used.
    pub x: PlantState,
    start: Option<Start>,
}

impl Stepper {
    pub fn new(plant: Plant, x: PlantState) -> Stepper {
        Stepper {
            plant,
            x,
            start: None,
        }
    }

    /// The dynamics being integrated.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// [`Plant::set_current`] (a start does not depend on the current).
    pub fn set_current(&mut self, current: [f64; 3]) {
        self.plant.set_current(current);
    }

    /// Advances the state from t to t + h with `tau` (control plus any extra external force)
    /// held, in ceil(h / max_step) RK4 sub-steps, the disturbance evaluated at the sub-step
    /// stage times. A step that would end beyond the pitch bound, with a non-finite value or
    /// beyond `nu_max` is refused, and on error nothing changes. Updated in place: returned
    /// by value, the 72-byte start goes through two return slots.
    pub fn step(&mut self, t: f64, h: f64, tau: &Vector5) -> Result<(), ModelError> {
        let p = &self.plant;
        let mut fresh = None;
        let first = match &self.start {
            Some(s) if s.is_at(t, &self.x.eta) => s,
            _ => fresh.insert(p.start(t, &self.x)?),
        };
        let x = p.integrate(first, &self.x, h, tau)?;
        // The end's start is the pitch check: the next evaluation cannot fail.
        let end = p.start(t + h, &x)?;
        self.x = x;
        self.start = Some(end);
        Ok(())
    }

    /// [`Plant::outputs`] at time t of the state, from the kept start when it is the one at
    /// (t, x). Inlined: called, its 240-byte result is copied.
    #[inline(always)]
    pub fn outputs(&self, t: f64, tau: &Vector5) -> Result<(PlantOutputs, Vector5), ModelError> {
        match &self.start {
            Some(s) if s.is_at(t, &self.x.eta) => Ok(self.plant.outputs_at(s, &self.x, tau)),
            _ => self.plant.outputs(t, &self.x, tau),
        }
    }
}

impl Plant {
    /// The state after h from `start` (at time t and `state`) in ceil(h / max_step) sub-steps.
    fn integrate(
        &self,
        start: &Start,
        state: &PlantState,
        h: f64,
        tau: &Vector5,
    ) -> Result<PlantState, ModelError> {
        let n = self.substeps(h)?;
        let dt = h / n as f64;
        let mut x = self.rk4(start, dt, state, tau)?;
        for i in 1..n {
            let ti = start.t + i as f64 * dt;
            x = self.rk4(&self.start(ti, &x)?, dt, &x, tau)?;
        }
        check_finite(&x.eta, "eta")?;
        check_finite(&x.nu, "nu")?;
        self.check_speed(&x.nu)?;
        Ok(x)
    }

    /// One classical fourth-order Runge-Kutta step. k2 and k3 share the stage time t + dt/2,
    /// so the disturbance is evaluated at three times, from one libm call
    /// (`Disturbance::at_rk4_stages`); the stages' attitudes follow from the first stage's by
    /// angle addition (`Attitude::moved`), so a sub-step makes 3 libm calls instead of 11.
    pub(super) fn rk4(
        &self,
        start: &Start,
        dt: f64,
        x: &PlantState,
        tau: &Vector5,
    ) -> Result<PlantState, ModelError> {
        let [d0, d_mid, d_end] = self.disturbance.at_rk4_stages(start.half, start.t, dt);
        let tau_mid = tau + d_mid;
        let att1 = start.attitude;
        let k1 = self.derivative_at(&att1, x, &(tau + d0));
        // x + c k, and its attitude moved from the first stage's by c k_theta, c k_psi
        let stage = |k: &PlantState, c: f64| -> Result<(PlantState, Attitude), ModelError> {
            let dk = k.eta * c;
            let xs = PlantState {
                eta: x.eta + dk,
                nu: x.nu + k.nu * c,
            };
            let att = att1.moved(&xs.eta, dk[3], dk[4])?;
            Ok((xs, att))
        };
        let (x2, att2) = stage(&k1, 0.5 * dt)?;
        let k2 = self.derivative_at(&att2, &x2, &tau_mid);
        let (x3, att3) = stage(&k2, 0.5 * dt)?;
        let k3 = self.derivative_at(&att3, &x3, &tau_mid);
        let (x4, att4) = stage(&k3, dt)?;
        let k4 = self.derivative_at(&att4, &x4, &(tau + d_end));
        Ok(PlantState {
            eta: x.eta + (k1.eta + (k2.eta + k3.eta) * 2.0 + k4.eta) * (dt / 6.0),
            nu: x.nu + (k1.nu + (k2.nu + k3.nu) * 2.0 + k4.nu) * (dt / 6.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, sin};
    use crate::plant::{MAX_SUBSTEPS, PlantConfig};
    use crate::scenario::Disturbance;
    use crate::vehicle::Attitude;

    /// One step from a fresh start: a new stepper at `x`.
    fn step(
        p: &Plant,
        x: &mut PlantState,
        t: f64,
        h: f64,
        tau: &Vector5,
    ) -> Result<(), ModelError> {
        let mut s = Stepper::new(*p, *x);
        s.step(t, h, tau)?;
        *x = s.x;
        Ok(())
    }

    fn plant() -> Plant {
        Plant::new(&PlantConfig::default()).unwrap()
    }

    fn run(plant: &Plant, t_end: f64, h: f64) -> PlantState {
        let mut x = PlantState {
            eta: Vector5::new(0.0, 0.0, 0.0, 0.3, 0.2),
            nu: Vector5::new(0.3, -0.1, 0.05, 0.2, -0.3),
        };
        let tau = Vector5::new(10.0, -5.0, 20.0, -0.4, -0.3);
        let n = (t_end / h).round() as usize;
        for k in 0..n {
            step(plant, &mut x, k as f64 * h, h, &tau).unwrap();
        }
        x
    }

    #[test]
    fn rk4_is_fourth_order() {
        // Error against a fine reference falls ~16x when the step is halved.
        // A tenth of the paper's disturbance keeps the time dependence without driving the
        // pitch to the singularity within the horizon.
        let config = PlantConfig {
            max_step: 1.0, // one sub-step per call, so h is the RK4 step
            disturbance: crate::scenario::Disturbance {
                enabled: true,
                scale: 0.1,
                phase: 0.0,
            },
            ..Default::default()
        };
        let p = Plant::new(&config).unwrap();
        let reference = run(&p, 1.0, 1.0 / 3200.0);
        let err = |h: f64| {
            let x = run(&p, 1.0, h);
            (x.eta - reference.eta)
                .abs()
                .max()
                .max((x.nu - reference.nu).abs().max())
        };
        let (e1, e2, e3) = (err(0.04), err(0.02), err(0.01));
        for ratio in [e1 / e2, e2 / e3] {
            assert!(
                (12.0..20.0).contains(&ratio),
                "error ratio {ratio} (errors {e1} {e2} {e3})"
            );
        }
    }

    /// Classical RK4 as in the textbook: every stage evaluates its own attitude and the
    /// disturbance at its own time with libm.
    fn rk4_textbook(p: &Plant, t: f64, dt: f64, x: &PlantState, tau: &Vector5) -> PlantState {
        let f = |t: f64, x: &PlantState| p.derivative(t, x, tau).unwrap();
        let add = |k: &PlantState, c: f64| PlantState {
            eta: x.eta + k.eta * c,
            nu: x.nu + k.nu * c,
        };
        let k1 = f(t, x);
        let k2 = f(t + 0.5 * dt, &add(&k1, 0.5 * dt));
        let k3 = f(t + 0.5 * dt, &add(&k2, 0.5 * dt));
        let k4 = f(t + dt, &add(&k3, dt));
        PlantState {
            eta: x.eta + (k1.eta + (k2.eta + k3.eta) * 2.0 + k4.eta) * (dt / 6.0),
            nu: x.nu + (k1.nu + (k2.nu + k3.nu) * 2.0 + k4.nu) * (dt / 6.0),
        }
    }

    #[test]
    fn rk4_with_moved_attitudes_is_the_textbook_rk4() {
        // From a range of states and step sizes (dt = 0.1 takes the libm fallback for the
        // disturbance and, at these rates, for some attitudes), one step each way.
        let p = plant();
        let tau = Vector5::new(10.0, -5.0, 20.0, -0.4, -0.3);
        let mut worst = 0.0f64;
        for k in 0..2000 {
            let a = k as f64 * 0.37;
            let x = PlantState {
                eta: Vector5::new(sin(a), cos(a), 0.1 * a, 1.2 * sin(0.7 * a), 3.0 * cos(a)),
                nu: Vector5::new(
                    0.5 * cos(a),
                    -0.3,
                    0.2 * sin(a),
                    0.8 * cos(1.3 * a),
                    -1.5 * sin(a),
                ),
            };
            for dt in [1e-4, 1e-3, 1e-2, 0.1] {
                let t = 0.5 * a;
                let fast = p.rk4(&p.start(t, &x).unwrap(), dt, &x, &tau).unwrap();
                let slow = rk4_textbook(&p, t, dt, &x, &tau);
                let scale = 1.0 + x.eta.abs().max() + x.nu.abs().max();
                let d = (fast.eta - slow.eta)
                    .abs()
                    .max()
                    .max((fast.nu - slow.nu).abs().max());
                assert!(d <= 1e-15 * scale, "k = {k}, dt = {dt}: {d:e}");
                worst = worst.max(d / scale);
            }
        }
        println!("max relative |rk4 - textbook rk4| {worst:e}");
    }

    /// Over a trajectory, `Stepper::step` and the textbook RK4 over `Plant::derivative` with
    /// the same sub-step stay apart by rounding only, but not bit for bit: the stage attitudes
    /// (`Attitude::moved`) and disturbance phases (`Disturbance::at_rk4_stages`) come from
    /// angle addition, which agrees with libm of the rounded stage angle to about an ulp, not
    /// in every bit. The bound is the steps' count times the one-step bound of
    /// `rk4_with_moved_attitudes_is_the_textbook_rk4` (1e-15 of 1 + |eta| + |nu|): the
    /// dynamics is damped, so one step's difference is carried forward without growing.
    #[test]
    fn textbook_rk4_over_derivative_differs_from_step_by_rounding_only() {
        let p = plant();
        let (h, n) = (1e-3, 10_000);
        let start = PlantState {
            eta: Vector5::new(0.5, -0.3, 1.0, 0.6, 0.4),
            nu: Vector5::new(0.4, -0.2, 0.1, 0.3, -0.5),
        };
        // The mean of eq. 29 taken out and a pitch moment that holds theta near 0, so that
        // the paper's disturbance does not turn the vehicle over within the horizon.
        let tau_of = |x: &PlantState| {
            Vector5::new(8.0, -3.0, -5.0, -4.0 - 4.0 * x.eta[3] - 2.0 * x.nu[3], -2.0)
        };
        let (mut a, mut b) = (start, start);
        let (mut d_eta, mut d_nu, mut scale) = (0.0f64, 0.0f64, 0.0f64);
        let (mut bitwise, mut first_apart) = (0, None);
        for k in 0..n {
            let t = k as f64 * h;
            let tau_a = tau_of(&a);
            step(&p, &mut a, t, h, &tau_a).unwrap();
            b = rk4_textbook(&p, t, h, &b, &tau_of(&b));
            d_eta = d_eta.max((a.eta - b.eta).abs().max());
            d_nu = d_nu.max((a.nu - b.nu).abs().max());
            scale = scale.max(1.0 + a.eta.abs().max() + a.nu.abs().max());
            bitwise += (a == b) as usize;
            if a != b && first_apart.is_none() {
                first_apart = Some(k + 1);
            }
        }
        let bound = n as f64 * 1e-15 * scale;
        assert!(d_eta.max(d_nu) <= bound, "{d_eta:e} {d_nu:e} > {bound:e}");
        assert!(a.eta[3].abs() < 1.0, "pitch {}", a.eta[3]);
        assert!(
            first_apart.is_some(),
            "the trajectories agree bit for bit: the doc comment no longer holds"
        );
        println!(
            "10 s, h = 1e-3: max |eta - eta_textbook| {d_eta:e}, max |nu - nu_textbook| \
             {d_nu:e} (bound {bound:e}); equal after {bitwise} of {n} steps, first apart \
             after step {first_apart:?}; at 10 s |eta - eta_textbook| {:e}, |nu - \
             nu_textbook| {:e}",
            (a.eta - b.eta).abs().max(),
            (a.nu - b.nu).abs().max()
        );
    }

    #[test]
    fn a_kept_start_changes_no_bit() {
        // Steps and outputs from kept starts equal fresh ones bit for bit, with the
        // disturbance on and off and with several sub-steps; a start for another time or
        // pose is not used.
        for (enabled, max_step) in [(true, 1e-3), (false, 1e-3), (true, 2.5e-4)] {
            let config = PlantConfig {
                disturbance: Disturbance {
                    enabled,
                    scale: 0.1,
                    phase: 0.0,
                },
                max_step,
                ..Default::default()
            };
            let p = Plant::new(&config).unwrap();
            let mut fresh = PlantState::default();
            let mut kept = Stepper::new(p, fresh);
            let mut hits = 0;
            for k in 0..3000 {
                let (t, h) = (k as f64 * 1e-3, 1e-3);
                let tau = Vector5::new(5.0 * sin(0.01 * k as f64), 1.0, -2.0, 0.2, -0.1);
                // used when it is at (t, x), recomputed when t is an ulp off
                hits += kept.start.is_some_and(|s| s.is_at(t, &kept.x.eta)) as usize;
                assert_eq!(
                    kept.outputs(t, &tau).unwrap(),
                    p.outputs(t, &fresh, &tau).unwrap()
                );
                step(&p, &mut fresh, t, h, &tau).unwrap();
                kept.step(t, h, &tau).unwrap();
                assert_eq!(fresh, kept.x, "k = {k}");
                assert_eq!(kept.start, Some(p.start(t + h, &kept.x).unwrap()));
            }
            assert!(hits > 1000, "the kept start was used {hits} times");
            // a start for another time is not used
            kept.start = Some(p.start(1.0, &kept.x).unwrap());
            let tau = Vector5::new(1.0, 2.0, 3.0, 0.1, 0.2);
            assert_eq!(
                kept.outputs(2.0, &tau).unwrap(),
                p.outputs(2.0, &kept.x, &tau).unwrap()
            );
            // nor one for another pose, set as a Model Exchange host sets the state
            kept.x.eta[3] += 0.25;
            assert_eq!(
                kept.outputs(1.0, &tau).unwrap(),
                p.outputs(1.0, &kept.x, &tau).unwrap()
            );
        }
    }

    #[test]
    fn a_step_needing_too_many_sub_steps_is_refused() {
        let config = PlantConfig {
            max_step: 1e-300,
            ..Default::default()
        };
        let p = Plant::new(&config).unwrap();
        let mut x = PlantState::default();
        let err = step(&p, &mut x, 0.0, 2e-3, &Vector5::zeros()).unwrap_err();
        assert!(matches!(err, ModelError::TooManySubsteps { .. }));
        // The message quotes the bound, MAX_SUBSTEPS.
        assert_eq!(
            err.to_string(),
            "a communication step of 0.002 s needs more than 1000000 RK4 sub-steps of \
             max_step = 1e-300 s: take shorter steps or a larger max_step"
        );
        assert_eq!(x, PlantState::default());
        // The largest allowed count still runs (checked on the count, not by running it).
        let config = PlantConfig {
            max_step: 1e-3,
            ..Default::default()
        };
        let p = Plant::new(&config).unwrap();
        assert!(
            step(
                &p,
                &mut x,
                0.0,
                1e-3 * MAX_SUBSTEPS as f64 * 1.5,
                &Vector5::zeros()
            )
            .is_err()
        );
    }

    #[test]
    fn sub_steps_follow_max_step() {
        // One 10 ms call with max_step 1 ms equals ten 1 ms calls exactly.
        let p = plant();
        let tau = Vector5::new(1.0, 2.0, 3.0, 0.1, 0.2);
        let mut a = PlantState::default();
        let mut b = PlantState::default();
        step(&p, &mut a, 0.0, 0.01, &tau).unwrap();
        for k in 0..10 {
            step(&p, &mut b, k as f64 * 0.001, 0.001, &tau).unwrap();
        }
        assert!((a.eta - b.eta).abs().max() < 1e-15);
        assert!((a.nu - b.nu).abs().max() < 1e-14);
    }

    #[test]
    fn kinetic_energy_never_increases_without_forces() {
        let mut config = PlantConfig::default();
        config.vehicle.buoyancy = config.vehicle.weight;
        config.vehicle.zg = 0.0;
        config.vehicle.zb = 0.0;
        config.disturbance.enabled = false;
        let p = Plant::new(&config).unwrap();
        let mut x = PlantState {
            eta: Vector5::new(0.0, 0.0, 0.0, 0.2, 0.0),
            nu: Vector5::new(1.0, -0.8, 0.6, 0.9, -1.2),
        };
        let mut energy = p.vehicle.kinetic_energy(&x.nu);
        for k in 0..20_000 {
            step(&p, &mut x, k as f64 * 1e-3, 1e-3, &Vector5::zeros()).unwrap();
            let e = p.vehicle.kinetic_energy(&x.nu);
            assert!(
                e <= energy,
                "kinetic energy rose from {energy} to {e} at step {k}"
            );
            energy = e;
        }
        assert!(energy < 1e-2);
    }

    #[test]
    fn reaching_the_singularity_is_an_error_and_changes_nothing() {
        let mut config = PlantConfig::default();
        config.disturbance.enabled = false;
        let p = Plant::new(&config).unwrap();
        let mut x = PlantState {
            eta: Vector5::new(0.0, 0.0, 0.0, 1.5, 0.0),
            nu: Vector5::zeros(),
        };
        let pitch_up = Vector5::new(0.0, 0.0, 0.0, 5.0, 0.0);
        let mut t = 0.0;
        let err = loop {
            let before = x;
            match step(&p, &mut x, t, 1e-3, &pitch_up) {
                Ok(()) => t += 1e-3,
                Err(e) => {
                    assert_eq!(x, before);
                    break e;
                }
            }
            assert!(t < 1.0, "never reached the singularity");
        };
        assert!(matches!(
            err,
            ModelError::PitchSingular { .. } | ModelError::NonFinite { .. }
        ));
    }

    #[test]
    fn a_neutral_vehicle_drifts_with_the_current() {
        // No force, no disturbance, W = B and zb = zg: the only force is the damping of the
        // relative velocity, so the vehicle comes to move with the water: eta_dot -> v_c.
        // Linear damping on every axis (the BlueROV2 data has none in sway and yaw, where the
        // quadratic term alone makes the approach algebraic, not exponential).
        let mut config = PlantConfig {
            current: [0.2, -0.1, 0.05],
            ..Default::default()
        };
        config.disturbance.enabled = false;
        config.vehicle.buoyancy = config.vehicle.weight;
        config.vehicle.linear_damping = [13.7, 10.0, 33.0, 0.8, 1.0];
        let p = Plant::new(&config).unwrap();
        let mut x = PlantState::default();
        x.eta[4] = 0.7; // a heading, so that the body and earth frames differ
        let mut s = Stepper::new(p, x);
        for k in 0..200_000 {
            s.step(k as f64 * 1e-3, 1e-3, &Vector5::zeros()).unwrap();
        }
        let x = s.x;
        let att = Attitude::new(&x.eta).unwrap();
        let eta_dot = att.j_mul(&x.nu);
        for i in 0..3 {
            assert!(
                (eta_dot[i] - config.current[i]).abs() < 1e-9,
                "{i}: {eta_dot}"
            );
        }
        // and a zero current is the plant without one, bit for bit
        let zero = Plant::new(&PlantConfig::default()).unwrap();
        assert_eq!(zero.current, None);
    }
}
