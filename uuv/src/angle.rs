//! Angles moved by whole turns into (-pi, pi] (docs/MODEL.md, "Angle wrapping"): the tracking
//! error of both control laws (`crate::control::tracking_error`) and the wrapped yaw reference
//! of the scenario's circle (`crate::scenario::Circle`).

use crate::math::mul_add;

/// The angle x wrapped into (-pi, pi] (docs/MODEL.md, "Angle wrapping"): x itself, with no
/// floating-point operation at all, when it is already in (-pi, pi] (so the paper scenario's
/// errors are untouched); otherwise x - 2 pi n with the integer n = round(x / 2 pi), reduced
/// with 2 pi split into the double `TAU` and the remainder `TAU_LO` (Cody and Waite), so
/// x - wrap_angle(x) is a multiple of 2 pi to a rounding of the result (not of x) for
/// |x| < 2^50; beyond that x has no digit below 0.25 rad and the exact remainder modulo the
/// double `TAU` is used. NaN and +-inf give NaN.
#[inline]
pub fn wrap_angle(x: f64) -> f64 {
    use std::f64::consts::PI;
    if x > -PI && x <= PI {
        x
    } else {
        wrap_outside(x)
    }
}

/// [`wrap_angle`] for x outside (-pi, pi] (out of line: the tracking error rarely is).
#[cold]
#[inline(never)]
fn wrap_outside(x: f64) -> f64 {
    use std::f64::consts::{FRAC_1_PI, PI, TAU};
    /// 2 pi - TAU (TAU = 2 pi rounded to a double), to 16 digits.
    const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;
    let r = if x.abs() < 1.125_899_906_842_624e15 {
        // |x / 2 pi - n| <= 1/2 + 2^-5 here, so one correction below is enough.
        let n = (0.5 * FRAC_1_PI * x).round();
        mul_add(-n, TAU_LO, mul_add(-n, TAU, x))
    } else {
        x.rem_euclid(TAU)
    };
    // Both corrections are exact (Sterbenz) and keep the result inside (-pi, pi].
    if r <= -PI {
        r + TAU
    } else if r > PI {
        r - TAU
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, sin};
    use std::f64::consts::{PI, TAU};

    #[test]
    fn wrap_angle_is_the_identity_inside() {
        let below_pi = f64::from_bits(PI.to_bits() - 1);
        let above_minus_pi = f64::from_bits((-PI).to_bits() - 1);
        for x in [
            0.0,
            -0.0,
            1e-300,
            -5e-324,
            0.2,
            -3.0,
            below_pi,
            PI,
            above_minus_pi,
        ] {
            assert_eq!(wrap_angle(x).to_bits(), x.to_bits(), "wrap_angle({x:e})");
        }
        for k in 0..=100_000 {
            let x = PI * (k as f64 / 50_000.0 - 1.0);
            if x > -PI {
                assert_eq!(wrap_angle(x).to_bits(), x.to_bits(), "wrap_angle({x:e})");
            }
        }
    }

    /// 2 pi n for an integer n, to a rounding of the result (2 pi = TAU + TAU_LO).
    fn two_pi_times(n: f64) -> f64 {
        mul_add(n, TAU, n * 2.449_293_598_294_706_4e-16)
    }

    #[test]
    fn wrap_angle_lands_in_range_and_removes_whole_turns() {
        let mut worst = 0.0f64;
        let mut xs = vec![
            -PI,
            PI + 1e-15,
            3.5,
            -3.5,
            TAU,
            -TAU,
            7.0,
            -100.0,
            1e6,
            -1e9,
        ];
        for k in -2000..=2000 {
            xs.push(0.013_7 * k as f64 * (1.0 + 1e-7 * (k % 11) as f64));
            xs.push(k as f64 * PI);
        }
        let (mut a, mut b) = (1.0, 1.0);
        for _ in 0..60 {
            xs.push(a);
            xs.push(-b);
            (a, b) = (a * 1.7, b * 1.9);
        }
        for x in xs {
            let w = wrap_angle(x);
            assert!(w > -PI && w <= PI, "wrap_angle({x:e}) = {w:e}");
            // x - w is a whole number of turns: the integer n is exact, the remainder is
            // the rounding of x - w and of 2 pi n (both on the order of an ulp of x).
            let n = ((x - w) / TAU).round();
            let off = (x - w - two_pi_times(n)).abs();
            assert!(
                off <= 4.0 * f64::EPSILON * x.abs().max(1.0),
                "wrap_angle({x:e}) = {w:e}, {n} turns off by {off:e}"
            );
            // And against libm's exact (Payne-Hanek) reduction, independently: sin and cos
            // agree to an ulp of the reduced angle.
            if x.abs() < 1e15 {
                let d = (sin(w) - sin(x)).abs().max((cos(w) - cos(x)).abs());
                assert!(
                    d <= 1e-15,
                    "wrap_angle({x:e}) = {w:e}: sin/cos off by {d:e}"
                );
                worst = worst.max(d);
            }
        }
        println!("max |sin/cos(wrap x) - sin/cos(x)|: {worst:e}");
    }

    #[test]
    fn wrap_angle_handles_huge_and_non_finite_values() {
        for x in [1.2e15, -3e17, 1e300, -f64::MAX, f64::MAX] {
            let w = wrap_angle(x);
            assert!(w > -PI && w <= PI, "wrap_angle({x:e}) = {w:e}");
            // The exact remainder modulo the double TAU, moved into (-pi, pi] (x - w itself
            // is rounded at this magnitude, so it cannot be checked directly).
            let r = x.rem_euclid(TAU);
            assert!(
                w == r || w == r - TAU,
                "wrap_angle({x:e}) = {w:e}, remainder {r:e}"
            );
        }
        assert!(wrap_angle(f64::NAN).is_nan());
        assert!(wrap_angle(f64::INFINITY).is_nan());
        assert!(wrap_angle(f64::NEG_INFINITY).is_nan());
    }
}
