//! The ways the model can refuse to produce a number.

use std::fmt;

/// An `f64` in a message: shortest round-trip decimal for 1e-4 <= |x| < 1e16 (and 0),
/// shortest round-trip scientific form otherwise, so a huge value is never hundreds of digits.
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e16).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// A state or input the model cannot represent. Returned instead of ever producing a NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelError {
    /// Pitch at (or numerically at) +-90 degrees: J(eta) of eq. 1 is singular there. `limit`
    /// is the bound of the pitch domain the check used, `crate::vehicle::PITCH_MAX`.
    PitchSingular { theta: f64, limit: f64 },
    /// A non-finite value appeared in the named quantity.
    NonFinite { quantity: &'static str },
    /// A parameter outside its physical range.
    InvalidParameter { name: &'static str, value: f64 },
    /// A communication step that would need more RK4 sub-steps than `max_substeps`, the
    /// plant's bound `crate::plant::MAX_SUBSTEPS`.
    TooManySubsteps {
        h: f64,
        max_step: f64,
        max_substeps: u64,
    },
    /// A body-frame velocity beyond the plant's validity bound `nu_max` (a run that blows up).
    SpeedLimit { axis: usize, value: f64, limit: f64 },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::PitchSingular { theta, limit } => write!(
                f,
                "pitch theta = {} rad is outside |theta| <= {} (acos 1e-6, next to the +-pi/2 \
                 singularity of J(eta), eq. 1)",
                Num(*theta),
                limit
            ),
            ModelError::TooManySubsteps {
                h,
                max_step,
                max_substeps,
            } => write!(
                f,
                "a communication step of {} s needs more than {} RK4 sub-steps of max_step = \
                 {} s: take shorter steps or a larger max_step",
                Num(*h),
                max_substeps,
                Num(*max_step)
            ),
            ModelError::SpeedLimit { axis, value, limit } => write!(
                f,
                "nu[{}] = {} is beyond nu_max[{}] = {} (the run is blowing up; the model's \
                 damping data do not hold there)",
                axis + 1,
                Num(*value),
                axis + 1,
                Num(*limit)
            ),
            ModelError::NonFinite { quantity } => {
                write!(f, "a non-finite value appeared in {quantity}")
            }
            ModelError::InvalidParameter { name, value } => {
                write!(
                    f,
                    "parameter {name} = {} is outside its physical range",
                    Num(*value)
                )
            }
        }
    }
}

impl std::error::Error for ModelError {}

/// Returns `Err(NonFinite)` when any component of `v` is NaN or infinite.
pub(crate) fn check_finite(v: &crate::Vector5, quantity: &'static str) -> Result<(), ModelError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFinite { quantity })
    }
}
