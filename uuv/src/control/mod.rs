//! Sampled trajectory-tracking controllers, shaped for a co-simulation slave: the output at a
//! sample is a function of that sample's inputs and the internal state
//! ([`Controller::output`], direct feedthrough), and a separate call advances the state over
//! the communication step ([`Controller::advance`]). The state is plain data (Clone, serde).

pub mod bounds;
pub mod ftdsmc;
pub mod levant;
pub mod pd;

use serde::{Deserialize, Serialize};

use crate::Vector5;
use crate::error::ModelError;
use crate::scenario::ReferenceSample;
use crate::vehicle::VehicleParams;

// Angle wrapping lives in `crate::angle`, below the scenario, which wraps its yaw reference
// too; `uuv::control::wrap_angle` stays its path next to `tracking_error`.
pub use crate::angle::wrap_angle;
pub use bounds::{AxisGains, StepBound, StepLimit};
pub use ftdsmc::{Ftdsmc, FtdsmcGains, FtdsmcState, Rho2Source};
pub use levant::{Levant, LevantState};
pub use pd::{Pd, PdGains};

/// What the controller measures at a sample (all earth frame).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Measurement {
    pub eta: Vector5,
    pub eta_dot: Vector5,
    /// Used only when rho2 comes from the measured acceleration.
    pub eta_ddot: Vector5,
}

/// What the controller produces at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlOutput {
    /// Body-frame generalized force [N, N, N, N.m, N.m].
    pub tau: Vector5,
    /// Tracking error e1 = eta - eta_d, pitch and yaw wrapped ([`tracking_error`]).
    pub e: Vector5,
    /// FTDSMC sliding variable s of eq. 16 (zero for PD).
    pub s: Vector5,
    /// The reference in use.
    pub eta_d: Vector5,
}

/// Either controller, selected at configuration time.
// Plain fixed-size data by design (no Box: no heap, trivially Copy into an FMU state).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Controller {
    Ftdsmc(Ftdsmc),
    Pd(Pd),
}

/// The internal state of either controller.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ControllerState {
    Ftdsmc(FtdsmcState),
    /// PD is static: no state.
    Pd,
}

impl Controller {
    pub fn initial_state(&self) -> ControllerState {
        match self {
            Controller::Ftdsmc(c) => ControllerState::Ftdsmc(c.initial_state()),
            Controller::Pd(_) => ControllerState::Pd,
        }
    }

    /// The output at a sample from its inputs and the current state.
    pub fn output(
        &self,
        state: &ControllerState,
        meas: &Measurement,
        reference: &ReferenceSample,
    ) -> Result<ControlOutput, ModelError> {
        match (self, state) {
            (Controller::Ftdsmc(c), ControllerState::Ftdsmc(s)) => c.output(s, meas, reference),
            (Controller::Pd(c), _) => c.output(meas, reference),
            (Controller::Ftdsmc(c), ControllerState::Pd) => {
                c.output(&c.initial_state(), meas, reference)
            }
        }
    }

    /// The largest stable communication step (docs/MODEL.md, "Communication step bounds"),
    /// with what sets it; `StepBound::check(h)` gives the warning for a step beyond it. PD's
    /// depends on the vehicle it drives (`vehicle`, e.g. the nominal parameters); the FTDSMC
    /// uses none (its nominal model cancels the vehicle, see there). Compute it once.
    pub fn step_bound(&self, vehicle: &VehicleParams) -> StepBound {
        match self {
            Controller::Ftdsmc(c) => c.step_bound(),
            Controller::Pd(c) => c.step_bound(vehicle),
        }
    }

    /// One message per tuning known to fail or to break a condition of the stability proof
    /// (docs/MODEL.md, "Tunings known to fail"), naming the FMU parameter (`K2[3]`, 1-based);
    /// empty for the defaults. Called once, at initialization.
    pub fn tuning_warnings(&self) -> Vec<String> {
        match self {
            Controller::Ftdsmc(c) => c.tuning_warnings(),
            Controller::Pd(c) => c.tuning_warnings(),
        }
    }

    /// Advances the state over a step of length h with the sample's inputs held.
    /// On error the state is unchanged.
    pub fn advance(
        &self,
        state: &mut ControllerState,
        meas: &Measurement,
        reference: &ReferenceSample,
        h: f64,
    ) -> Result<(), ModelError> {
        match (self, state) {
            (Controller::Ftdsmc(c), ControllerState::Ftdsmc(s)) => c.advance(s, meas, reference, h),
            (Controller::Pd(_), _) => Ok(()),
            (Controller::Ftdsmc(_), s @ ControllerState::Pd) => {
                *s = self.initial_state();
                self.advance(s, meas, reference, h)
            }
        }
    }
}

/// The tracking error e1 = eta - eta_d (eq. 10) with the angular entries, pitch (3) and yaw
/// (4), wrapped into (-pi, pi] by [`wrap_angle`]: a heading reference given in (-pi, pi]
/// (what guidance laws output) then never asks for an extra full turn when it jumps by 2 pi.
/// Both laws use it. The velocity error eta_dot - eta_d_dot and e2 = eta_dot - sigma_b
/// (eq. 10) are rates: they need no wrapping, and neither do the backward difference and
/// Levant's differentiator, which act on e2.
#[inline]
pub fn tracking_error(eta: &Vector5, eta_d: &Vector5) -> Vector5 {
    let mut e1 = eta - eta_d;
    e1[3] = wrap_angle(e1[3]);
    e1[4] = wrap_angle(e1[4]);
    e1
}

/// Clamps each component of `tau` to +-limit where a limit is given (per axis).
pub(crate) fn saturate(tau: &Vector5, limit: &Option<Vector5>) -> Vector5 {
    match limit {
        None => *tau,
        Some(l) => tau.zip_map(l, |t, l| t.clamp(-l, l)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn tracking_error_wraps_pitch_and_yaw_only() {
        let eta = Vector5::new(10.0, -10.0, 7.0, 0.1, 3.1);
        let eta_d = Vector5::new(-10.0, 10.0, 0.0, 0.2, -3.1);
        let e1 = tracking_error(&eta, &eta_d);
        assert_eq!(e1.fixed_rows::<3>(0), (eta - eta_d).fixed_rows::<3>(0));
        assert_eq!(e1[3], 0.1 - 0.2);
        // 3.1 - (-3.1) = 6.2 is 2 pi - 0.0832 away: the short way round.
        assert!((e1[4] - (6.2 - TAU)).abs() < 1e-15, "{}", e1[4]);
        // Inside (-pi, pi] the result is eta - eta_d to the bit.
        let eta = Vector5::new(1.0, 2.0, 3.0, -0.3, 0.4);
        assert_eq!(
            tracking_error(&eta, &eta_d.map(|x| 0.1 * x)),
            eta - eta_d.map(|x| 0.1 * x)
        );
    }
}
