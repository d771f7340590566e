//! The ways the model can refuse to produce a number.

use std::fmt;

/// A state or input the model cannot represent. Returned instead of ever producing a NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelError {
    /// Pitch at (or numerically at) +-90 degrees: J(eta) of eq. 1 is singular there.
    PitchSingular { theta: f64 },
    /// A non-finite value appeared in the named quantity.
    NonFinite { quantity: &'static str },
    /// A parameter outside its physical range.
    InvalidParameter { name: &'static str, value: f64 },
    /// A communication step that would need more RK4 sub-steps than [`crate::plant::MAX_SUBSTEPS`].
    TooManySubsteps { h: f64, max_step: f64 },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::PitchSingular { theta } => write!(
                f,
                "pitch theta = {theta} rad is outside |theta| < pi/2 (the +-pi/2 singularity of J(eta), eq. 1)"
            ),
            ModelError::TooManySubsteps { h, max_step } => write!(
                f,
                "a communication step of {h} s needs more than {} RK4 sub-steps of max_step = \
                 {max_step} s: take shorter steps or a larger max_step",
                crate::plant::MAX_SUBSTEPS
            ),
            ModelError::NonFinite { quantity } => {
                write!(f, "a non-finite value appeared in {quantity}")
            }
            ModelError::InvalidParameter { name, value } => {
                write!(
                    f,
                    "parameter {name} = {value} is outside its physical range"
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
