//! Sampled trajectory-tracking controllers, shaped for a co-simulation slave: the output at a
//! sample is a function of that sample's inputs and the internal state
//! ([`Controller::output`], direct feedthrough), and a separate call advances the state over
//! the communication step ([`Controller::advance`]). The state is plain data (Clone, serde).

pub mod ftdsmc;
pub mod levant;
pub mod pd;

use serde::{Deserialize, Serialize};

use crate::Vector5;
use crate::error::ModelError;
use crate::scenario::ReferenceSample;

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
    /// Tracking error e1 = eta - eta_d.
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

/// Clamps each component of `tau` to +-limit where a limit is given (per axis).
pub(crate) fn saturate(tau: &Vector5, limit: &Option<Vector5>) -> Vector5 {
    match limit {
        None => *tau,
        Some(l) => tau.zip_map(l, |t, l| t.clamp(-l, l)),
    }
}
