//! `uuv_thrusters`: its model identifier, value references and enumerations.

/// The model identifier (and the shared library's name).
pub const ID: &str = "uuv_thrusters";

/// The most thrusters a layout has (`thrust[1..8]` and the per-thruster parameters).
pub const MAX_THRUSTERS: u32 = 8;

/// Real value references (dense from 0); a vector `x[1..N]` takes `X .. X + N`.
pub mod vr {
    pub const TAU_CMD: u32 = 0;
    pub const TAU: u32 = 5;
    pub const THRUST: u32 = 10;
    pub const POWER: u32 = 18;
    pub const ALPHA: u32 = 19;
    pub const ROLL_MOMENT: u32 = 20;
    pub const FORWARD_MAX: u32 = 21;
    pub const REVERSE_MAX: u32 = 29;
    pub const WEIGHTS: u32 = 37;
    pub const DEAD_BAND: u32 = 45;
    pub const TAU_LAG: u32 = 46;
    pub const POWER_FORWARD: u32 = 47;
    pub const POWER_REVERSE: u32 = 48;
    pub const FAILURE_TIME: u32 = 49;
    pub const DETECTION_DELAY: u32 = 50;
    pub const TAU_ALLOC: u32 = 51;
    /// Integer value references.
    pub const LAYOUT: u32 = 0;
    pub const THRUSTER_FAILED: u32 = 1;
    pub const ALLOCATION: u32 = 2;
    pub const PRIORITY_SURGE: u32 = 3;
    pub const PRIORITY_SWAY: u32 = 4;
    pub const PRIORITY_HEAVE: u32 = 5;
    pub const PRIORITY_PITCH: u32 = 6;
    pub const PRIORITY_YAW: u32 = 7;
}

/// `layout`: the BlueROV2 Heavy's eight thrusters.
pub const LAYOUT_BLUEROV2_HEAVY: i32 = 1;
/// `layout`: five thrusters, one per controlled DOF (the paper's vehicle).
pub const LAYOUT_FIVE: i32 = 2;

/// `allocation`: the command scaled down in its direction where the limits bind.
pub const ALLOCATION_DIRECT: i32 = 1;
/// `allocation`: the components met in priority order where the limits bind.
pub const ALLOCATION_PRIORITIZED: i32 = 2;

/// The number of Real value references (0 .. N_REALS): the first one that names no variable.
pub const N_REALS: u32 = vr::TAU_ALLOC + 5;
