//! # uuv: a 5-DOF underwater vehicle, the FTDSMC and PD trajectory-tracking controllers, and the paper's scenario
//!
//! Plain Rust, no FMI: this is the math the FMUs wrap. Equation numbers (eq. N) refer to the
//! paper cited in `docs/MODEL.md` ("The paper"); `docs/MODEL.md` is the specification
//! (vehicle data, gains, the errata of the paper).
//!
//! Coordinates (5 DOF, roll passively stable, phi = p = 0):
//! - `eta = [x, y, z, theta, psi]`: earth-frame (NED) position [m], pitch and yaw [rad];
//! - `nu = [u, v, w, q, r]`: body-frame velocities [m/s], pitch and yaw rates [rad/s];
//! - `tau = [X, Y, Z, M, N]`: body-frame generalized force [N, N, N, N.m, N.m].
//!
//! Everything is fixed-size ([`Vector5`], [`Matrix5`]): no heap allocation in a step.
//!
//! ## Module layers
//!
//! The modules are layered, bottom first: each imports (`use crate::...`, `crate::...` paths,
//! `super::...`) only from the modules before it in this list and from the crate root's own
//! items ([`Vector5`], [`Matrix5`], [`DOF_NAMES`], [`AXIS_LABELS`], [`axis_unit`], [`PAPER`]),
//! so there are no import circles. A shared fact lives in the lowest module that owns it, and
//! an error carries the limit its message quotes. `uuv/tests/layering.rs` reads the sources
//! and fails on an import from a module later in the list.
//!
//! 1. [`math`]: the libm wrappers every model calls;
//! 2. [`trig`]: sin/cos by angle addition;
//! 3. [`angle`]: angles wrapped into (-pi, pi];
//! 4. [`error`]: [`ModelError`] and the finiteness check;
//! 5. [`vehicle`]: kinematics and kinetics (eqs. 1-2) and their tangents, the pitch domain;
//! 6. [`scenario`]: the paper's reference trajectory and disturbance;
//! 7. [`plant`]: the vehicle under the disturbance: its dynamics at an instant (derivative,
//!    outputs, their directional derivatives, event indicators: what Model Exchange
//!    integrates) and the RK4 [`plant::Stepper`] (what a Co-Simulation step runs);
//! 8. [`control`]: the FTDSMC and PD controllers and their step bounds;
//! 9. [`noise`]: the optional current and measurement noise;
//! 10. [`thrusters`]: the thruster allocation and dynamics;
//! 11. [`sim`]: the closed loop of plant and controller.

pub mod angle;
pub mod control;
pub mod error;
pub mod math;
pub mod noise;
pub mod plant;
pub mod scenario;
pub mod sim;
pub mod thrusters;
pub mod trig;
pub mod vehicle;

pub use error::{ModelError, Num};

/// The paper this library implements, as far as its text identifies it (docs/MODEL.md,
/// "The paper": the text gives no authors, venue or year).
pub const PAPER: &str = "Finite-time Robust Trajectory Tracking Control of Unmanned Underwater \
     Vehicles (title only: the text of the paper gives no authors, venue, year or DOI). Vehicle \
     defaults: von Benzon et al., An Open-Source Benchmark Simulator: Control of a BlueROV2 \
     Underwater Robot, J. Mar. Sci. Eng. 10(12):1898, 2022.";

/// A 5-vector over the DOFs surge/x, sway/y, heave/z, pitch/theta, yaw/psi.
pub type Vector5 = nalgebra::SVector<f64, 5>;
/// A 5x5 matrix over the same DOFs.
pub type Matrix5 = nalgebra::SMatrix<f64, 5, 5>;

/// Names of the five degrees of freedom, in vector order.
pub const DOF_NAMES: [&str; 5] = ["x", "y", "z", "theta", "psi"];

/// Motion and coordinate of each degree of freedom, for labels and descriptions.
pub const AXIS_LABELS: [&str; 5] = ["surge/x", "sway/y", "heave/z", "pitch/theta", "yaw/psi"];

/// Picks the translational unit for axes 1-3 and the rotational one for axes 4-5.
pub fn axis_unit(
    axis: usize,
    translational: &'static str,
    rotational: &'static str,
) -> &'static str {
    if axis < 3 { translational } else { rotational }
}
