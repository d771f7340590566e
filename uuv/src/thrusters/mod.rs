//! The thrusters between the controller's generalized force and the plant (docs/MODEL.md,
//! "Thrusters"), by concern:
//!
//! - [`layout`]: where the thrusters are and which way they push, the thrust configuration
//!   matrix B;
//! - [`allocation`]: from a commanded [X, Y, Z, M, N] (roll moment K = 0) to thrusts within
//!   the limits, by direct allocation (the command's direction kept) or prioritized
//!   allocation (the components met in priority order, [`prioritized`]);
//! - [`dynamics`]: failures during a run and their detection, dead band, first-order lag and
//!   electrical power of the actual thrusts;
//! - [`attainable`]: what the thrusters can produce at all, per layout and failure.
//!
//! Fixed-size throughout: a step allocates nothing on the heap.

pub mod allocation;
pub mod attainable;
pub mod dynamics;
pub mod layout;
pub mod prioritized;

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;

pub use allocation::{Allocation, Allocator};
pub use dynamics::{ThrusterOutputs, Thrusters};
pub use layout::{Thruster, ThrusterLayout};

/// The most thrusters a layout has; arrays are this long and unused entries are 0.
pub const MAX_THRUSTERS: usize = 8;

/// The thrust configuration matrix B: rows X, Y, Z, K (roll), M, N; one column per thruster.
pub type ConfigMatrix = SMatrix<f64, 6, MAX_THRUSTERS>;
pub(crate) type Vector6 = SVector<f64, 6>;
pub(crate) type Vector8 = SVector<f64, MAX_THRUSTERS>;

/// The row of B of each commanded component X, Y, Z, M, N (row 3 is the roll moment K).
pub const AXIS_ROWS: [usize; 5] = [0, 1, 2, 4, 5];
/// The row of B of the roll moment K.
pub const ROLL_ROW: usize = 3;

/// Standard gravity [N/kgf], to convert Blue Robotics' thrust data.
pub const NEWTONS_PER_KGF: f64 = 9.806_65;

/// T200 largest forward thrust at 16 V, 5.25 kgf = 51.48 N (Blue Robotics, T200 performance
/// data at 16 V as published on docs.bluerobotics.com, `thrusters/t200_thrust_power.js`: the
/// last point of `thrust_16v`; docs/MODEL.md, "Thrusters").
pub const T200_FORWARD_MAX: f64 = 5.25 * NEWTONS_PER_KGF;
/// T200 largest reverse thrust at 16 V, 4.07 kgf = 39.91 N (same data, first point).
pub const T200_REVERSE_MAX: f64 = 4.07 * NEWTONS_PER_KGF;
/// Power coefficient in forward thrust [W / N^1.5]: P = c |T|^1.5 fitted by least squares to
/// the 93 forward points of the same 16 V data (rms residual 4.1 W).
pub const T200_POWER_FORWARD: f64 = 0.997;
/// Power coefficient in reverse thrust [W / N^1.5] (93 reverse points, rms residual 7.7 W).
pub const T200_POWER_REVERSE: f64 = 1.450;
/// The range of the allocation weights: a ratio of up to 1e6 between them keeps the weighted
/// pseudo-inverse and the null space well conditioned (their rank decisions use a relative tolerance of 1e-9).
pub const WEIGHT_MIN: f64 = 1e-3;
pub const WEIGHT_MAX: f64 = 1e3;
/// Default thrust time constant [s]: our choice (no published T200 value found), the order of
/// a propeller spin-up through the ESC's input filter; docs/MODEL.md, "Thrusters".
pub const TAU_LAG_DEFAULT: f64 = 0.05;

/// How the command is allocated when the thrusters cannot produce all of it
/// (docs/MODEL.md, "Thrusters", "Saturation").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum AllocationMethod {
    /// The command scaled down in its direction (Durham 1993): every component shrinks by the
    /// same fraction.
    Direct,
    /// The components met one by one in priority order, each as closely as the limits allow
    /// without giving up any earlier one (a lexicographic goal program, [`prioritized`]).
    #[default]
    Prioritized,
}

/// The default priority ranks of X, Y, Z, M, N (1 is met first): pitch moment, then heave
/// force (what keeps the vehicle upright and at depth), yaw moment, surge, sway.
pub const PRIORITY_DEFAULT: [u8; 5] = [4, 5, 2, 1, 3];

/// Thruster parameters. Per-thruster arrays have [`MAX_THRUSTERS`] entries; those beyond the
/// layout's count are validated like the others but not used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThrusterConfig {
    pub layout: ThrusterLayout,
    /// Largest forward thrust of each thruster [N] (> 0), along its direction.
    pub forward_max: [f64; MAX_THRUSTERS],
    /// Largest reverse thrust of each thruster [N] (> 0, a magnitude): thrust >= -reverse_max.
    pub reverse_max: [f64; MAX_THRUSTERS],
    /// Allocation weights in [`WEIGHT_MIN`, `WEIGHT_MAX`]: the pseudo-inverse minimizes
    /// sum w_k u_k^2.
    pub weights: [f64; MAX_THRUSTERS],
    /// A failed thruster produces nothing from `failure_time` on; the others take over where
    /// they can once the allocator knows of it.
    pub failed: [bool; MAX_THRUSTERS],
    /// When the failures take effect [s] (finite; at or before the start: from the start).
    pub failure_time: f64,
    /// How long after `failure_time` the allocator learns of the failures [s] (>= 0); until
    /// then it still counts on the failed thrusters.
    pub detection_delay: f64,
    /// What the allocation does where the limits bind.
    pub allocation: AllocationMethod,
    /// Priority ranks of X, Y, Z, M, N for [`AllocationMethod::Prioritized`], each in 1..5:
    /// rank 1 is met first, equal ranks in the order X, Y, Z, M, N.
    pub priority: [u8; 5],
    /// Allocated thrusts with |u_k| below this are not applied [N] (>= 0).
    pub dead_band: f64,
    /// Time constant of the first-order thrust lag [s] (>= 0; 0: no lag).
    pub tau_lag: f64,
    /// Electrical power P = power_forward |T|^1.5 for T >= 0 [W / N^1.5] (>= 0).
    pub power_forward: f64,
    /// P = power_reverse |T|^1.5 for T < 0 [W / N^1.5] (>= 0).
    pub power_reverse: f64,
}

impl Default for ThrusterConfig {
    /// BlueROV2 Heavy with T200s at 16 V, unit weights, nothing failed, no dead band,
    /// prioritized allocation.
    fn default() -> Self {
        Self::with_layout(ThrusterLayout::default())
    }
}

impl ThrusterConfig {
    /// The defaults on `layout`.
    pub fn with_layout(layout: ThrusterLayout) -> Self {
        ThrusterConfig {
            layout,
            forward_max: [T200_FORWARD_MAX; MAX_THRUSTERS],
            reverse_max: [T200_REVERSE_MAX; MAX_THRUSTERS],
            weights: [1.0; MAX_THRUSTERS],
            failed: [false; MAX_THRUSTERS],
            failure_time: 0.0,
            detection_delay: 0.0,
            allocation: AllocationMethod::default(),
            priority: PRIORITY_DEFAULT,
            dead_band: 0.0,
            tau_lag: TAU_LAG_DEFAULT,
            power_forward: T200_POWER_FORWARD,
            power_reverse: T200_POWER_REVERSE,
        }
    }

    /// Every parameter in its range; the error names the first one that is not (per-thruster
    /// ones with their 1-based index, e.g. `forward_max[3]`).
    pub fn validate(&self) -> Result<(), ModelError> {
        const FWD: [&str; 8] = [
            "forward_max[1]",
            "forward_max[2]",
            "forward_max[3]",
            "forward_max[4]",
            "forward_max[5]",
            "forward_max[6]",
            "forward_max[7]",
            "forward_max[8]",
        ];
        const REV: [&str; 8] = [
            "reverse_max[1]",
            "reverse_max[2]",
            "reverse_max[3]",
            "reverse_max[4]",
            "reverse_max[5]",
            "reverse_max[6]",
            "reverse_max[7]",
            "reverse_max[8]",
        ];
        const WEIGHTS: [&str; 8] = [
            "weights[1]",
            "weights[2]",
            "weights[3]",
            "weights[4]",
            "weights[5]",
            "weights[6]",
            "weights[7]",
            "weights[8]",
        ];
        let positive = |names: &[&'static str; 8], values: &[f64; 8]| match (0..MAX_THRUSTERS)
            .find(|&k| !(values[k].is_finite() && values[k] > 0.0))
        {
            Some(k) => Err(ModelError::InvalidParameter {
                name: names[k],
                value: values[k],
            }),
            None => Ok(()),
        };
        positive(&FWD, &self.forward_max)?;
        positive(&REV, &self.reverse_max)?;
        if let Some(k) =
            (0..MAX_THRUSTERS).find(|&k| !(WEIGHT_MIN..=WEIGHT_MAX).contains(&self.weights[k]))
        {
            return Err(ModelError::InvalidParameter {
                name: WEIGHTS[k],
                value: self.weights[k],
            });
        }
        let non_negative = [
            ("dead_band", self.dead_band),
            ("tau_lag", self.tau_lag),
            ("power_forward", self.power_forward),
            ("power_reverse", self.power_reverse),
            ("detection_delay", self.detection_delay),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ModelError::InvalidParameter { name, value });
            }
        }
        if !self.failure_time.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "failure_time",
                value: self.failure_time,
            });
        }
        // Each rank in 1..5; equal ranks are allowed (see `priority_rows`).
        const PRIORITY: [&str; 5] = [
            "priority[1]",
            "priority[2]",
            "priority[3]",
            "priority[4]",
            "priority[5]",
        ];
        for (i, &rank) in self.priority.iter().enumerate() {
            if !(1..=5).contains(&rank) {
                return Err(ModelError::InvalidParameter {
                    name: PRIORITY[i],
                    value: f64::from(rank),
                });
            }
        }
        Ok(())
    }

    /// The rows of B (X, Y, Z, K, M, N = 0..6) of the five commanded components in the order
    /// of [`ThrusterConfig::priority`], first the one met first; equal ranks in the order X,
    /// Y, Z, M, N.
    pub fn priority_rows(&self) -> [usize; 5] {
        let mut axes = [0, 1, 2, 3, 4];
        // A stable sort: ties keep the axis order.
        axes.sort_by_key(|&a| self.priority[a]);
        axes.map(|a| AXIS_ROWS[a])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_errors_name_the_parameter() {
        let check = |c: ThrusterConfig, expected: &str| match Thrusters::new(c) {
            Err(ModelError::InvalidParameter { name, .. }) => assert_eq!(name, expected),
            other => panic!("{expected}: {other:?}"),
        };
        let d = ThrusterConfig::default;
        let mut c = d();
        c.forward_max[2] = -1.0;
        check(c, "forward_max[3]");
        let mut c = d();
        c.reverse_max[7] = f64::NAN;
        check(c, "reverse_max[8]");
        let mut c = d();
        c.weights[0] = 0.0;
        check(c, "weights[1]");
        let mut c = d();
        c.dead_band = -0.1;
        check(c, "dead_band");
        let mut c = d();
        c.tau_lag = f64::INFINITY;
        check(c, "tau_lag");
        let mut c = d();
        c.power_forward = -1.0;
        check(c, "power_forward");
        let mut c = d();
        c.power_reverse = f64::NAN;
        check(c, "power_reverse");
        let mut c = d();
        c.failure_time = f64::NAN;
        check(c, "failure_time");
        let mut c = d();
        c.detection_delay = -1e-3;
        check(c, "detection_delay");
        let mut c = d();
        c.priority = [1, 2, 3, 4, 6];
        check(c, "priority[5]");
        let mut c = d();
        c.priority = [0, 1, 2, 3, 4];
        check(c, "priority[1]");
    }

    #[test]
    fn priority_rows_follow_the_ranks() {
        let d = ThrusterConfig::default();
        // M first, then Z, N, X, Y.
        assert_eq!(d.priority_rows(), [4, 2, 5, 0, 1]);
        let c = ThrusterConfig {
            priority: [1, 2, 3, 4, 5],
            ..d
        };
        assert_eq!(c.priority_rows(), [0, 1, 2, 4, 5]);
        // Ties in the axis order: M and Z first, then X, Y, N.
        let c = ThrusterConfig {
            priority: [2, 2, 1, 1, 2],
            ..d
        };
        assert_eq!(c.priority_rows(), [2, 4, 0, 1, 5]);
    }
}
