//! # uuv-fmu-vr: the value references of the uuv FMUs, in one place
//!
//! The FMU crates build their variable tables (and so their model descriptions) from these
//! constants; the test host (`tests/`) and the benchmarks (`bench/`) address the FMUs with
//! them. They cannot link the FMU crates themselves: those rlibs define the same `fmi2*`
//! symbols as the shared libraries under test. A 5-vector `x[1..5]` takes `X .. X + 5`.

pub mod controller;
pub mod plant;
pub mod thrusters;

/// `[first, first + 1, ..., first + N - 1]`: the value references of a vector `x[1..N]` that
/// starts at `first`.
pub const fn consecutive<const N: usize>(first: u32) -> [u32; N] {
    let mut a = [0; N];
    let mut i = 0;
    while i < N {
        a[i] = first + i as u32;
        i += 1;
    }
    a
}
