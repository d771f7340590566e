//! The plant: the dynamics of eqs. 1-2 (docs/MODEL.md, "Plant") and their RK4 integration
//! over a communication step.
//!
//! [`Plant`] is the dynamics at an instant: the state derivative ([`Plant::derivative`]), the
//! outputs ([`Plant::outputs`]), their directional derivatives and the event indicators of the
//! validity bounds (`exchange`, what a Model Exchange host integrates). [`Stepper`] integrates
//! a [`Plant`] with classical RK4 (`stepper`, what a Co-Simulation step runs): one
//! [`Stepper::step`] and one [`Stepper::outputs`].

use serde::{Deserialize, Serialize};

use crate::Vector5;
use crate::error::{ModelError, check_finite};
use crate::scenario::Disturbance;
use crate::vehicle::{Attitude, Vehicle, VehicleParams};

mod exchange;
mod stepper;

pub use stepper::Stepper;

/// Plant configuration: the true vehicle, the ocean disturbance and the integrator's maximum
/// internal step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantConfig {
    pub vehicle: VehicleParams,
    pub disturbance: Disturbance,
    /// Largest RK4 sub-step [s]; a communication step h uses ceil(h / max_step) equal sub-steps.
    pub max_step: f64,
    /// Validity bound of the body-frame velocity [m/s, rad/s]: a step that ends with
    /// |nu_i| > nu_max_i is refused (a run blowing up is stopped before its numbers are absurd).
    pub nu_max: Vector5,
    /// A constant ocean current, earth-frame (NED) velocity [m/s] (docs/MODEL.md, "Ocean
    /// current"); zero by default.
    pub current: [f64; 3],
}

/// The default `nu_max`: 10 m/s and 10 rad/s, about seven times the BlueROV2 Heavy's top
/// speed (its damping was identified below 1.5 m/s).
pub const NU_MAX_DEFAULT: f64 = 10.0;

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            vehicle: VehicleParams::default(),
            disturbance: Disturbance::default(),
            max_step: 1e-3,
            nu_max: Vector5::repeat(NU_MAX_DEFAULT),
            current: [0.0; 3],
        }
    }
}

/// The most RK4 sub-steps one communication step may take (about a second of work): a tiny
/// max_step or a huge h is refused instead of hanging the host.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// `Some(v)` unless `v` is zero: the paper's plant, bit for bit, forms no relative velocity.
fn current_if_any(v: [f64; 3]) -> Option<[f64; 3]> {
    v.iter().any(|x| *x != 0.0).then_some(v)
}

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

/// What every evaluation of the plant at (t, x) computes with libm: sin/cos of the attitude
/// of `x.eta` and of t/2 (the phase of the disturbance, eq. 29). The outputs at (t, x) and a
/// step from (t, x) both begin with it, so the [`Stepper`] keeps the one at the end of its
/// last step for the outputs there and the next step. It depends on t, theta, psi and whether
/// the disturbance is on (fixed for a plant), and holds exactly the values a fresh evaluation
/// computes: results do not depend on whether a start was kept.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Start {
    t: f64,
    theta: f64,
    psi: f64,
    attitude: Attitude,
    /// sin(t/2), cos(t/2); (0, 1) when the disturbance is off.
    half: (f64, f64),
}

impl Start {
    /// Whether this is the start at time `t` for pose `eta` (exact equality).
    fn is_at(&self, t: f64, eta: &Vector5) -> bool {
        self.t == t && self.theta == eta[3] && self.psi == eta[4]
    }
}

/// The vehicle plus its environment, ready to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub vehicle: Vehicle,
    pub disturbance: Disturbance,
    pub max_step: f64,
    pub nu_max: Vector5,
    /// The earth-frame current [m/s] being applied; None when it is zero (the paper's plant,
    /// bit for bit: no relative velocity is formed).
    pub current: Option<[f64; 3]>,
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
        if !config.disturbance.phase.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "disturbance_phase",
                value: config.disturbance.phase,
            });
        }
        if let Some(&value) = config.nu_max.iter().find(|x| !(**x > 0.0 && x.is_finite())) {
            return Err(ModelError::InvalidParameter {
                name: "nu_max",
                value,
            });
        }
        if let Some(&value) = config.current.iter().find(|x| !x.is_finite()) {
            return Err(ModelError::InvalidParameter {
                name: "current",
                value,
            });
        }
        Ok(Plant {
            vehicle: Vehicle::new(config.vehicle)?,
            disturbance: config.disturbance,
            max_step: config.max_step,
            nu_max: config.nu_max,
            current: current_if_any(config.current),
        })
    }

    /// Sets the earth-frame current of the steps and outputs to come (a constant one plus a
    /// Gauss-Markov one held over a step, `crate::noise`); zero is no current, as in
    /// [`Plant::new`].
    pub fn set_current(&mut self, current: [f64; 3]) {
        self.current = current_if_any(current);
    }

    /// The earth-frame current [m/s] being applied.
    pub fn current(&self) -> [f64; 3] {
        self.current.unwrap_or([0.0; 3])
    }

    /// The number of RK4 sub-steps of a communication step h, ceil(h / max_step), or
    /// `TooManySubsteps` beyond [`MAX_SUBSTEPS`] (known before anything is computed).
    pub fn substeps(&self, h: f64) -> Result<u64, ModelError> {
        let n = (h / self.max_step).ceil().max(1.0);
        // Bound the work of one call: a tiny max_step or a huge h must not hang the host.
        if n.is_nan() || n > MAX_SUBSTEPS as f64 {
            return Err(ModelError::TooManySubsteps {
                h,
                max_step: self.max_step,
                max_substeps: MAX_SUBSTEPS,
            });
        }
        Ok(n as u64)
    }

    /// `Err(SpeedLimit)` for the first |nu_i| > nu_max_i.
    pub fn check_speed(&self, nu: &Vector5) -> Result<(), ModelError> {
        match (0..5).find(|&i| nu[i].is_nan() || nu[i].abs() > self.nu_max[i]) {
            None => Ok(()),
            Some(axis) => Err(ModelError::SpeedLimit {
                axis,
                value: nu[axis],
                limit: self.nu_max[axis],
            }),
        }
    }

    /// [`Plant::derivative`] on the whole domain of the Euler-angle kinematics, |theta| <= pi/2
    /// ([`Attitude::up_to_singularity`]): the same bits within the pitch bound, and defined a
    /// little beyond it, where a Model Exchange solver steps to locate the pitch event.
    pub fn derivative_up_to_singularity(
        &self,
        t: f64,
        state: &PlantState,
        tau: &Vector5,
    ) -> Result<PlantState, ModelError> {
        let att = Attitude::up_to_singularity(&state.eta)?;
        Ok(self.derivative_at(&att, state, &(tau + self.disturbance.at(t))))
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
    /// disturbance: eta_dot = J nu, nu_dot = M'^-1 (tau_total - C' nu - D' nu - g'). With a
    /// current, C' and D' act on the velocity relative to the water, nu_r = nu - nu_c
    /// (docs/MODEL.md, "Ocean current").
    fn derivative_at(&self, att: &Attitude, state: &PlantState, tau_total: &Vector5) -> PlantState {
        let nu_dot = match &self.current {
            None => self.vehicle.nu_dot_at(att, &state.nu, tau_total),
            Some(v) => {
                let nu_r = state.nu - att.current_in_body(v);
                self.vehicle.nu_dot_relative_at(att, &nu_r, tau_total)
            }
        };
        PlantState {
            eta: att.j_mul(&state.nu),
            nu: nu_dot,
        }
    }

    /// The [`Start`] at (t, state): the pitch check and three libm calls.
    fn start(&self, t: f64, state: &PlantState) -> Result<Start, ModelError> {
        Ok(Start {
            t,
            theta: state.eta[3],
            psi: state.eta[4],
            attitude: Attitude::new(&state.eta)?,
            half: if self.disturbance.enabled {
                self.disturbance.half_angle(t)
            } else {
                (0.0, 1.0)
            },
        })
    }

    /// The outputs at time t with `tau` (control plus any extra external force) currently
    /// applied, and the body-frame acceleration nu_dot of eq. 2 they are computed with (the
    /// derivative of the state nu). eta_ddot and nu_dot alone depend on `tau`: an absurd tau
    /// overflows them while the rest, which depends on the state alone, stays valid, so they
    /// are not checked here ([`PlantOutputs::check_finite`]). Fails only for a pitch outside
    /// the domain.
    pub fn outputs(
        &self,
        t: f64,
        state: &PlantState,
        tau: &Vector5,
    ) -> Result<(PlantOutputs, Vector5), ModelError> {
        Ok(self.outputs_at(&self.start(t, state)?, state, tau))
    }

    /// [`Plant::outputs`] from the start at (t, state).
    #[inline(always)]
    fn outputs_at(
        &self,
        start: &Start,
        state: &PlantState,
        tau: &Vector5,
    ) -> (PlantOutputs, Vector5) {
        let att = &start.attitude;
        let tau_d = self.disturbance.at_half_angle(start.half);
        let d = self.derivative_at(att, state, &(tau + tau_d));
        // eta_ddot = J nu_dot + J_dot nu (time derivative of eq. 1).
        let eta_ddot = att.j_mul(&d.nu) + att.j_dot_mul(&d.eta, &state.nu);
        let out = PlantOutputs {
            eta: state.eta,
            nu: state.nu,
            eta_dot: d.eta,
            eta_ddot,
            tau_d,
        };
        (out, d.nu)
    }
}

impl PlantOutputs {
    /// `Err(NonFinite)` when eta_ddot, the one output that depends on the applied force, is
    /// not finite (an absurd force overflowed it).
    pub fn check_finite(&self) -> Result<(), ModelError> {
        check_finite(&self.eta_ddot, "eta_ddot")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_config_is_rejected() {
        let config = PlantConfig {
            max_step: 0.0,
            ..Default::default()
        };
        assert!(Plant::new(&config).is_err());
    }
}
