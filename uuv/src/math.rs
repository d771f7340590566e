//! The transcendental functions the models call, all from the pure-Rust `libm` crate: one
//! implementation on every platform, so the plant, the controllers and the paper's closed loop
//! (docs/MODEL.md, "The paper scenario") give the same bits on linux64, win64 and aarch64.
//!
//! `f64::sin` and its kin call the platform's C library, and those differ: mingw-w64's `sin`
//! is the x87 `fsin` (sin(pi) off by about 1e11 ulp), zig's Windows libm differs from glibc
//! by an ulp on some inputs. An ulp in one `sin_cos` of one RK4 stage changes the trajectory
//! from there on. `uuv/clippy.toml` disallows the `f64` methods, so a direct call
//! fails `cargo clippy -- -D warnings` (scripts/test).
//!
//! What needs no wrapper, because IEEE 754 defines its result exactly (every conforming
//! implementation gives the same bits): `+ - * /`, `sqrt` (correctly rounded; `sqrtsd` on
//! x86-64, `fsqrt` on aarch64), `abs`, `signum`, `min`/`max`, `clamp`, `round`, and `%`
//! (`fmod`, `rem_euclid`: the remainder is exact).
//!
//! `powi` is not used and is disallowed as well: with a constant exponent LLVM expands it into
//! multiplications when optimizing (`x.powi(2)` is `mulsd x, x`), but at opt-level 0, or with
//! a variable exponent, it is a call, and the callee depends on the target: compiler-rt's
//! `__powidf2` (square-and-multiply) on Linux, the C library's `pow` on `x86_64-pc-windows-gnu`
//! (checked with `rustc --emit asm`). Write the products out instead (`c * c`).
//!
//! The functions are free functions, so the formulas read as in the paper: `sin(theta)`,
//! `tanh(e1 / mu)`, `exp(-h / varsigma)`.

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x) with one argument reduction (`libm::sincos`; bit for bit `(sin(x), cos(x))`).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// e^x - 1, accurate near 0.
#[inline]
pub fn exp_m1(x: f64) -> f64 {
    libm::expm1(x)
}

/// ln x (the Gaussian draws of `crate::noise`).
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// tanh x.
#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

/// sqrt(x^2 + y^2) without undue overflow (`num_complex::Complex::norm` calls `f64::hypot`).
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// x * a + b with one rounding (IEEE 754 fusedMultiplyAdd). The result is exactly defined, but
/// without the FMA instruction (baseline x86-64) `f64::mul_add` calls the platform's `fma`,
/// and mingw-w64's was for years not fused; `libm::fma` is a correct software one.
#[inline]
pub fn mul_add(x: f64, a: f64, b: f64) -> f64 {
    libm::fma(x, a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_is_sin_and_cos() {
        for k in -2000..=2000 {
            let x = k as f64 * 0.013_7 + 1e-3 * (k % 7) as f64;
            let (s, c) = sin_cos(x);
            assert_eq!(s.to_bits(), sin(x).to_bits(), "sin {x}");
            assert_eq!(c.to_bits(), cos(x).to_bits(), "cos {x}");
        }
    }

    /// Values that do not depend on the platform: if the `libm` crate changed its results, the
    /// paper's golden trajectories (uuv/tests/paper_scenario.rs) would move, and this says why.
    #[test]
    fn pinned_bits() {
        let pi = std::f64::consts::PI;
        assert_eq!(sin(pi).to_bits(), 0x3CA1_A626_3314_5C07); // 1.2246467991473532e-16
        assert_eq!(cos(pi), -1.0);
        assert_eq!(sin(1e22).to_bits(), (-0.852_200_849_767_188_8f64).to_bits());
        // One ulp above e (glibc gives e): libm is faithful, not correctly rounded; what
        // matters is that it is the same on every platform.
        assert_eq!(exp(1.0), f64::from_bits(std::f64::consts::E.to_bits() + 1));
        assert_eq!(tanh(0.5).to_bits(), 0.462_117_157_260_009_74f64.to_bits());
        assert_eq!(mul_add(0.1, 10.0, -1.0), 5.551_115_123_125_783e-17);
    }
}
