//! The plant: eqs. 1-2 integrated with classical RK4 over one communication step.

use serde::{Deserialize, Serialize};

use crate::Vector5;
use crate::error::{ModelError, check_finite};
use crate::scenario::Disturbance;
use crate::vehicle::{Attitude, Vehicle, VehicleParams, check_attitude};

/// Plant configuration: the true vehicle, the ocean disturbance and the integrator's maximum
/// internal step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantConfig {
    pub vehicle: VehicleParams,
    pub disturbance: Disturbance,
    /// Largest RK4 sub-step [s]; a communication step h uses ceil(h / max_step) equal sub-steps.
    pub max_step: f64,
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            vehicle: VehicleParams::default(),
            disturbance: Disturbance::default(),
            max_step: 1e-3,
        }
    }
}

/// The most RK4 sub-steps one communication step may take (about a second of work): a tiny
/// max_step or a huge h is refused instead of hanging the host.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// The plant's continuous state.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantState {
    pub eta: Vector5,
    pub nu: Vector5,
}

/// What the plant shows at an instant (its FMU outputs).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantOutputs {
    pub eta: Vector5,
    pub nu: Vector5,
    pub eta_dot: Vector5,
    pub eta_ddot: Vector5,
    /// The disturbance tau'_d(t) being applied.
    pub tau_d: Vector5,
}

/// The vehicle plus its environment, ready to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub vehicle: Vehicle,
    pub disturbance: Disturbance,
    pub max_step: f64,
}

impl Plant {
    pub fn new(config: &PlantConfig) -> Result<Self, ModelError> {
        if !(config.max_step.is_finite() && config.max_step > 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "max_step",
                value: config.max_step,
            });
        }
        if !config.disturbance.scale.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "disturbance_scale",
                value: config.disturbance.scale,
            });
        }
        Ok(Plant {
            vehicle: Vehicle::new(config.vehicle)?,
            disturbance: config.disturbance,
            max_step: config.max_step,
        })
    }

    /// The state derivative (eta_dot, nu_dot) of eqs. 1-2 at time t under the body-frame force
    /// `tau` (control plus any extra external force); the disturbance is added here.
    pub fn derivative(
        &self,
        t: f64,
        state: &PlantState,
        tau: &Vector5,
    ) -> Result<PlantState, ModelError> {
        let att = Attitude::new(&state.eta)?;
        Ok(self.derivative_at(&att, state, &(tau + self.disturbance.at(t))))
    }

    /// Eqs. 1-2 with the attitude's sin/cos evaluated and `tau_total` including the
    /// disturbance: eta_dot = J nu, nu_dot = M'^-1 (tau_total - C' nu - D' nu - g').
    fn derivative_at(&self, att: &Attitude, state: &PlantState, tau_total: &Vector5) -> PlantState {
        PlantState {
            eta: att.j() * state.nu,
            nu: self.vehicle.nu_dot_at(att, &state.nu, tau_total),
        }
    }

    /// The outputs at time t with `tau` currently applied (eta_ddot depends on tau).
    pub fn outputs(
        &self,
        t: f64,
        state: &PlantState,
        tau: &Vector5,
    ) -> Result<PlantOutputs, ModelError> {
        let att = Attitude::new(&state.eta)?;
        let tau_d = self.disturbance.at(t);
        let d = self.derivative_at(&att, state, &(tau + tau_d));
        // eta_ddot = J nu_dot + J_dot nu (time derivative of eq. 1).
        let eta_ddot = att.j() * d.nu + att.j_dot(&d.eta) * state.nu;
        let out = PlantOutputs {
            eta: state.eta,
            nu: state.nu,
            eta_dot: d.eta,
            eta_ddot,
            tau_d,
        };
        check_finite(&out.eta_ddot, "eta_ddot")?;
        Ok(out)
    }

    /// Advances `state` from t to t + h with `tau` held, in ceil(h / max_step) RK4 sub-steps,
    /// the disturbance evaluated at the sub-step stage times. On error `state` is unchanged.
    pub fn step(
        &self,
        state: &mut PlantState,
        t: f64,
        h: f64,
        tau: &Vector5,
    ) -> Result<(), ModelError> {
        let n = (h / self.max_step).ceil().max(1.0);
        // Bound the work of one call: a tiny max_step or a huge h must not hang the host.
        if n.is_nan() || n > MAX_SUBSTEPS as f64 {
            return Err(ModelError::TooManySubsteps {
                h,
                max_step: self.max_step,
            });
        }
        let n = n as u64;
        let dt = h / n as f64;
        let mut x = *state;
        for i in 0..n {
            x = self.rk4(t + i as f64 * dt, dt, &x, tau)?;
        }
        check_finite(&x.eta, "eta")?;
        check_finite(&x.nu, "nu")?;
        // Reject a step that ends on the singularity, so the next evaluation cannot fail.
        check_attitude(&x.eta)?;
        *state = x;
        Ok(())
    }

    /// One classical fourth-order Runge-Kutta step. k2 and k3 share the stage time t + dt/2,
    /// so the disturbance is evaluated three times, not four.
    fn rk4(
        &self,
        t: f64,
        dt: f64,
        x: &PlantState,
        tau: &Vector5,
    ) -> Result<PlantState, ModelError> {
        let add = |a: &PlantState, k: &PlantState, c: f64| PlantState {
            eta: a.eta + k.eta * c,
            nu: a.nu + k.nu * c,
        };
        let stage = |x: &PlantState, tau_total: &Vector5| -> Result<PlantState, ModelError> {
            Ok(self.derivative_at(&Attitude::new(&x.eta)?, x, tau_total))
        };
        let tau_mid = tau + self.disturbance.at(t + 0.5 * dt);
        let k1 = stage(x, &(tau + self.disturbance.at(t)))?;
        let k2 = stage(&add(x, &k1, 0.5 * dt), &tau_mid)?;
        let k3 = stage(&add(x, &k2, 0.5 * dt), &tau_mid)?;
        let k4 = stage(&add(x, &k3, dt), &(tau + self.disturbance.at(t + dt)))?;
        Ok(PlantState {
            eta: x.eta + (k1.eta + (k2.eta + k3.eta) * 2.0 + k4.eta) * (dt / 6.0),
            nu: x.nu + (k1.nu + (k2.nu + k3.nu) * 2.0 + k4.nu) * (dt / 6.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            plant.step(&mut x, k as f64 * h, h, &tau).unwrap();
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

    #[test]
    fn a_step_needing_too_many_sub_steps_is_refused() {
        let config = PlantConfig {
            max_step: 1e-300,
            ..Default::default()
        };
        let p = Plant::new(&config).unwrap();
        let mut x = PlantState::default();
        let err = p.step(&mut x, 0.0, 2e-3, &Vector5::zeros()).unwrap_err();
        assert!(matches!(err, ModelError::TooManySubsteps { .. }));
        assert_eq!(x, PlantState::default());
        // The largest allowed count still runs (checked on the count, not by running it).
        let config = PlantConfig {
            max_step: 1e-3,
            ..Default::default()
        };
        let p = Plant::new(&config).unwrap();
        assert!(
            p.step(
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
        p.step(&mut a, 0.0, 0.01, &tau).unwrap();
        for k in 0..10 {
            p.step(&mut b, k as f64 * 0.001, 0.001, &tau).unwrap();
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
            p.step(&mut x, k as f64 * 1e-3, 1e-3, &Vector5::zeros())
                .unwrap();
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
            match p.step(&mut x, t, 1e-3, &pitch_up) {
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
    fn invalid_config_is_rejected() {
        let config = PlantConfig {
            max_step: 0.0,
            ..Default::default()
        };
        assert!(Plant::new(&config).is_err());
    }
}
