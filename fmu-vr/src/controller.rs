//! `uuv_controller`: its model identifier, value references and enumerations.

/// The model identifier (and the shared library's name).
pub const ID: &str = "uuv_controller";

/// Value references (dense from 0 per type); a 5-vector `x[1..5]` takes `X .. X + 5`.
pub mod vr {
    pub const ETA: u32 = 0;
    pub const ETA_DOT: u32 = 5;
    pub const ETA_DDOT: u32 = 10;
    pub const ETA_REF: u32 = 15;
    pub const ETA_REF_DOT: u32 = 20;
    pub const ETA_REF_DDOT: u32 = 25;
    pub const TAU: u32 = 30;
    pub const E: u32 = 35;
    pub const S: u32 = 40;
    pub const ETA_D: u32 = 45;
    pub const K1: u32 = 50;
    pub const MU: u32 = 55;
    pub const VARSIGMA: u32 = 60;
    pub const LAMBDA: u32 = 61;
    pub const GAMMA: u32 = 66;
    pub const K2: u32 = 71;
    pub const KS: u32 = 76;
    pub const KP: u32 = 81;
    pub const KD: u32 = 86;
    pub const W: u32 = 91;
    pub const NOMINAL_M: u32 = 92;
    pub const NOMINAL_IY: u32 = 93;
    pub const NOMINAL_IZ: u32 = 94;
    pub const NOMINAL_ADDED_MASS: u32 = 95;
    pub const NOMINAL_D_LIN: u32 = 100;
    pub const NOMINAL_D_QUAD: u32 = 105;
    pub const NOMINAL_W: u32 = 110;
    pub const NOMINAL_B: u32 = 111;
    pub const NOMINAL_ZG: u32 = 112;
    pub const NOMINAL_ZB: u32 = 113;
    pub const TAU_MAX: u32 = 114;
    pub const LEVANT_L: u32 = 119;
    pub const TAU_APPLIED: u32 = 124;
    /// Integer value references.
    pub const MODE: u32 = 0;
    pub const REFERENCE: u32 = 1;
    pub const RHO2_SOURCE: u32 = 2;
    /// Boolean value references.
    pub const SATURATION_ENABLED: u32 = 0;
    pub const PD_TRANSPOSE_JACOBIAN: u32 = 1;
    pub const ANTI_WINDUP: u32 = 2;
    pub const TAU_APPLIED_WIRED: u32 = 3;
}

/// `mode` values.
pub const MODE_FTDSMC: i32 = 1;
pub const MODE_PD: i32 = 2;
/// `reference` values.
pub const REFERENCE_PAPER: i32 = 1;
pub const REFERENCE_EXTERNAL: i32 = 2;

/// The number of Real value references (0 .. N_REALS): the first one that names no variable.
pub const N_REALS: u32 = vr::TAU_APPLIED + 5;
