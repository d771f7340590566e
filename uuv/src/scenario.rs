//! Eq. 29 (docs/MODEL.md, "The paper scenario"): the paper's ocean disturbance and the reference
//! trajectory, both analytic functions of time.

use serde::{Deserialize, Serialize};

use crate::math::sin_cos;
use crate::{Vector5, trig};
use std::f64::consts::FRAC_1_SQRT_2;

/// The body-frame disturbance tau'_d(t) of eq. 29 [N, N, N, N.m, N.m], with an on/off switch,
/// a scale factor and a phase: the disturbance applied at time t is `scale * tau'_d(t + phase)`
/// (docs/MODEL.md, "Plant"). Eq. 29 is periodic in 4 pi s, so phases in [0, 4 pi) cover every
/// shift; a phase of 0 gives the paper's disturbance bit for bit (t + 0 = t).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Disturbance {
    pub enabled: bool,
    pub scale: f64,
    /// Time shift [s].
    pub phase: f64,
}

impl Default for Disturbance {
    fn default() -> Self {
        Disturbance {
            enabled: true,
            scale: 1.0,
            phase: 0.0,
        }
    }
}

/// The period of eq. 29 [s]: every frequency in it is a multiple of 1/2 rad/s.
pub const DISTURBANCE_PERIOD: f64 = 4.0 * std::f64::consts::PI;

/// sin(pi/6) = cos(pi/3) = 1/2 and cos(pi/6) = sin(pi/3) = sqrt(3)/2 (correctly rounded).
const SIN_PI_6: f64 = 0.5;
const COS_PI_6: f64 = 0.866_025_403_784_438_6;

impl Disturbance {
    /// tau'_d(t) (eq. 29):
    ///
    /// ```text
    ///     [2 + 6 sin(4t - pi/3), 3 + 2 cos(2t - pi/6), 5 + 4 sin(3t - pi/4),
    ///      4 + 2 cos(t/2 - pi/4), 3 + 2 sin(t/2 + pi/6)]
    /// ```
    ///
    /// evaluated with one libm call instead of five: `sin_cos(t/2)`, then t, 2t, 4t by the
    /// double-angle formulas, 3t = 2t + t and the constant phases by angle addition. This is
    /// closer to the exact value than the printed formula in floating point, whose arguments
    /// `k t - phase` are rounded before the sine (see the tests).
    pub fn at(&self, t: f64) -> Vector5 {
        if !self.enabled {
            return Vector5::zeros();
        }
        self.eq_29(self.half_angle(t))
    }

    /// (sin, cos) of (t + phase) / 2: the one libm call eq. 29 needs at time t.
    pub fn half_angle(&self, t: f64) -> (f64, f64) {
        sin_cos(0.5 * (t + self.phase))
    }

    /// [`Disturbance::at`] at the time t whose (sin t/2, cos t/2) is `half`.
    pub fn at_half_angle(&self, half: (f64, f64)) -> Vector5 {
        if !self.enabled {
            return Vector5::zeros();
        }
        self.eq_29(half)
    }

    /// [`Disturbance::at`] at the three RK4 stage times t, t + dt/2 and t + dt, from
    /// `half` = sin/cos(t/2). The later two half angles follow from it by angle addition
    /// (`trig::advance_small`; libm when dt/2 exceeds `trig::SMALL_ANGLE`), so a plant
    /// sub-step needs no libm call here.
    pub fn at_rk4_stages(&self, half: (f64, f64), t: f64, dt: f64) -> [Vector5; 3] {
        if !self.enabled {
            return [Vector5::zeros(); 3];
        }
        let later =
            |d: f64, t1: f64| trig::advance_small(half, d).unwrap_or_else(|| self.half_angle(t1));
        [
            self.eq_29(half),
            self.eq_29(later(0.25 * dt, t + 0.5 * dt)),
            self.eq_29(later(0.5 * dt, t + dt)),
        ]
    }

    /// Eq. 29 from (sin t/2, cos t/2).
    fn eq_29(&self, (s_half, c_half): (f64, f64)) -> Vector5 {
        let (s1, c1) = trig::double_angle((s_half, c_half));
        let (s2, c2) = trig::double_angle((s1, c1));
        let (s4, c4) = trig::double_angle((s2, c2));
        let (s3, c3) = trig::add_angles((s2, c2), (s1, c1));
        Vector5::new(
            // sin(4t - pi/3) = sin 4t cos(pi/3) - cos 4t sin(pi/3)
            2.0 + 6.0 * (s4 * SIN_PI_6 - c4 * COS_PI_6),
            // cos(2t - pi/6) = cos 2t cos(pi/6) + sin 2t sin(pi/6)
            3.0 + 2.0 * (c2 * COS_PI_6 + s2 * SIN_PI_6),
            // sin(3t - pi/4) = (sin 3t - cos 3t) / sqrt 2
            5.0 + 4.0 * ((s3 - c3) * FRAC_1_SQRT_2),
            // cos(t/2 - pi/4) = (cos t/2 + sin t/2) / sqrt 2
            4.0 + 2.0 * ((c_half + s_half) * FRAC_1_SQRT_2),
            // sin(t/2 + pi/6) = sin t/2 cos(pi/6) + cos t/2 sin(pi/6)
            3.0 + 2.0 * (s_half * COS_PI_6 + c_half * SIN_PI_6),
        ) * self.scale
    }
}

/// The desired trajectory and its first two derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ReferenceSample {
    pub eta_d: Vector5,
    pub eta_d_dot: Vector5,
    pub eta_d_ddot: Vector5,
}

/// A horizontal circle of radius `r` at depth `z`, flown at yaw rate `w` with the heading
/// along the path: eta_d = [r sin wt, r (1 - cos wt), z, 0, psi_d] with psi_d = wrap(w t) in
/// (-pi, pi] as guidance laws output it (`wrapped`), or w t itself. Not the paper's scenario:
/// the test of large yaw angles (docs/MODEL.md, "Angle wrapping").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Circle {
    pub r: f64,
    pub w: f64,
    pub z: f64,
    pub wrapped: bool,
}

impl Circle {
    /// eta_d and its analytic derivatives at t.
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let (r, w) = (self.r, self.w);
        let (s, c) = sin_cos(w * t);
        let psi = if self.wrapped {
            crate::angle::wrap_angle(w * t)
        } else {
            w * t
        };
        ReferenceSample {
            eta_d: Vector5::new(r * s, r * (1.0 - c), self.z, 0.0, psi),
            eta_d_dot: Vector5::new(r * w * c, r * w * s, 0.0, 0.0, w),
            eta_d_ddot: Vector5::new(-r * w * w * s, r * w * w * c, 0.0, 0.0, 0.0),
        }
    }
}

/// The paper's reference trajectory eta_d(t) (eq. 29) with frequency `w` [rad/s]
/// (the paper uses w = 0.01).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaperReference {
    pub w: f64,
}

impl Default for PaperReference {
    fn default() -> Self {
        PaperReference { w: 0.01 }
    }
}

impl PaperReference {
    /// eta_d = [sin wt, cos 2wt, 2 sin wt + cos wt, -0.2 cos wt + 0.1 sin wt,
    /// 0.2 cos wt - 0.2 sin wt] and its analytic derivatives.
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let w = self.w;
        let (s, c) = sin_cos(w * t);
        // sin(2wt), cos(2wt) by the double-angle formulas.
        let (s2, c2) = (2.0 * s * c, (c - s) * (c + s));
        let (w2, ww) = (2.0 * w, w * w);
        // Every entry is a*sin(wt) + b*cos(wt) except y = cos(2wt).
        let lin = |a: f64, b: f64| (a * s + b * c, w * (a * c - b * s), -ww * (a * s + b * c));
        let x = lin(1.0, 0.0);
        let z = lin(2.0, 1.0);
        let th = lin(0.1, -0.2);
        let ps = lin(-0.2, 0.2);
        let y = (c2, -w2 * s2, -w2 * w2 * c2);
        ReferenceSample {
            eta_d: Vector5::new(x.0, y.0, z.0, th.0, ps.0),
            eta_d_dot: Vector5::new(x.1, y.1, z.1, th.1, ps.1),
            eta_d_ddot: Vector5::new(x.2, y.2, z.2, th.2, ps.2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, sin};
    use std::f64::consts::PI;

    #[test]
    fn reference_matches_paper_at_zero() {
        let r = PaperReference::default().sample(0.0);
        assert_eq!(r.eta_d, Vector5::new(0.0, 1.0, 1.0, -0.2, 0.2));
    }

    #[test]
    fn reference_derivatives_match_finite_differences() {
        let reference = PaperReference { w: 0.3 };
        for k in 0..50 {
            let t = 0.37 * k as f64;
            let dt = 1e-5;
            let (a, b) = (reference.sample(t + dt), reference.sample(t - dt));
            let r = reference.sample(t);
            let d1 = (a.eta_d - b.eta_d) / (2.0 * dt);
            let d2 = (a.eta_d_dot - b.eta_d_dot) / (2.0 * dt);
            assert!((d1 - r.eta_d_dot).abs().max() < 1e-8);
            assert!((d2 - r.eta_d_ddot).abs().max() < 1e-8);
        }
    }

    /// Eq. 29 as printed, one libm call per term.
    fn eq_29(t: f64) -> Vector5 {
        Vector5::new(
            2.0 + 6.0 * sin(4.0 * t - PI / 3.0),
            3.0 + 2.0 * cos(2.0 * t - PI / 6.0),
            5.0 + 4.0 * sin(3.0 * t - PI / 4.0),
            4.0 + 2.0 * cos(0.5 * t - PI / 4.0),
            3.0 + 2.0 * sin(0.5 * t + PI / 6.0),
        )
    }

    /// Eq. 29 with the phases expanded and libm's sin/cos of the exact angles t/2, t, 2t, 4t
    /// (multiplying by a power of two is exact; 3t = 2t + t by angle addition, as 3t itself
    /// is rounded): free of the rounding of k t - phase that [`eq_29`] has, so it checks the
    /// double-angle chain alone.
    fn eq_29_expanded(t: f64) -> Vector5 {
        let sc = |x: f64| sin_cos(x);
        let ((s4, c4), (s2, c2), (s1, c1), (sh, ch)) =
            (sc(4.0 * t), sc(2.0 * t), sc(t), sc(0.5 * t));
        let (s3, c3) = (s2 * c1 + c2 * s1, c2 * c1 - s2 * s1);
        let (sp6, cp6) = sin_cos(PI / 6.0);
        let (sp4, cp4) = sin_cos(PI / 4.0);
        let (sp3, cp3) = sin_cos(PI / 3.0);
        Vector5::new(
            2.0 + 6.0 * (s4 * cp3 - c4 * sp3),
            3.0 + 2.0 * (c2 * cp6 + s2 * sp6),
            5.0 + 4.0 * (s3 * cp4 - c3 * sp4),
            4.0 + 2.0 * (ch * cp4 + sh * sp4),
            3.0 + 2.0 * (sh * cp6 + ch * sp6),
        )
    }

    #[test]
    fn rk4_stage_disturbances_are_eq_29_at_the_stage_times() {
        let d = Disturbance::default();
        let mut worst = 0.0f64;
        // dt = 0.2: dt/2 > trig::SMALL_ANGLE, the libm fallback
        for dt in [1e-6, 1e-3, 0.01, 0.05, 0.2] {
            for k in 0..20_000 {
                let t = 0.05 * k as f64;
                let [a, b, c] = d.at_rk4_stages(sin_cos(0.5 * t), t, dt);
                assert_eq!(a, d.at(t));
                // angle addition of the exact t/2 + dt/4 against libm of the rounded
                // t + dt/2: differ by that rounding (an ulp of t) times |d tau_d/dt| <= 24
                let tol = 1e-14 + 24.0 * t * f64::EPSILON;
                let (eb, ec) = (
                    (b - d.at(t + 0.5 * dt)).abs().max(),
                    (c - d.at(t + dt)).abs().max(),
                );
                assert!(eb <= tol && ec <= tol, "t = {t}, dt = {dt}: {eb:e} {ec:e}");
                worst = worst.max(eb).max(ec);
            }
        }
        let off = Disturbance {
            enabled: false,
            scale: 1.0,
            phase: 0.0,
        };
        assert_eq!(
            off.at_rk4_stages((0.0, 1.0), 3.0, 1e-3),
            [Vector5::zeros(); 3]
        );
        println!("max |stage - at(stage time)| {worst:e}");
    }

    #[test]
    fn phase_constants_are_correctly_rounded() {
        assert_eq!(COS_PI_6, 3f64.sqrt() / 2.0);
        assert!((COS_PI_6 - cos(PI / 6.0)).abs() <= f64::EPSILON);
        assert!((SIN_PI_6 - sin(PI / 6.0)).abs() <= f64::EPSILON);
    }

    #[test]
    fn disturbance_by_angle_addition_matches_eq_29() {
        let d = Disturbance::default();
        let (mut worst, mut worst_printed) = (0.0f64, 0.0f64);
        for k in 0..=1_000_000 {
            let t = k as f64 * 1e-3 + 1e-7 * (k % 7) as f64;
            let fast = d.at(t);
            worst = worst.max((fast - eq_29_expanded(t)).abs().max());
            // As printed, 4t - pi/3 etc. are rounded to an ulp of k t (4.5e-13 for 4t at
            // t = 1000) before the sine: allow that rounding times the amplitude.
            let printed = (fast - eq_29(t)).abs().max();
            let arg_rounding = 6.0 * (4.0 * t).max(1.0) * f64::EPSILON;
            assert!(printed <= 1e-14 + arg_rounding, "t = {t}: {printed:e}");
            worst_printed = worst_printed.max(printed);
        }
        assert!(worst < 1e-14, "max deviation {worst:e}");
        println!("max |fast - eq. 29| {worst:e} (expanded), {worst_printed:e} (as printed)");
    }

    /// Eq. 29 at a few times, from mpmath at 40 digits of the exact double t
    /// (`2 + 6*sin(4*T - pi/3)` etc. with `T = mpf(float(t))`), as printed to 25 digits (the
    /// compiler rounds each to the nearest double).
    #[allow(clippy::excessive_precision)]
    const EXACT: [(f64, [f64; 5]); 5] = [
        (
            1.0,
            [
                3.126024398213407448843957,
                3.188509962516970144368029,
                8.199269289320829738910658,
                5.919099259969580889032306,
                4.707971953198926479180548,
            ],
        ),
        (
            0.25,
            [
                1.716919818792975680271657,
                4.999443123634787301408353,
                4.858436914530784006133911,
                5.579496096389302843532366,
                4.208140639872647140318076,
            ],
        ),
        (
            12.345,
            [
                -3.611389546564840672348456,
                4.136629632640039828320018,
                1.029384694835320480072173,
                5.249346231644428903950375,
                3.802559270002978908145096,
            ],
        ),
        (
            100.0,
            [
                2.176761763758807208379104,
                2.970536508719493741948607,
                2.234762141633198592957809,
                4.993613968189096269151445,
                3.510519451248457384690651,
            ],
        ),
        (
            999.999,
            [
                3.765356003311222873457735,
                3.297536976295269225296364,
                8.386012699557277314378909,
                2.08881358935884058856405,
                1.306477955157583366162203,
            ],
        ),
    ];

    #[test]
    fn disturbance_matches_eq_29() {
        let d = Disturbance::default();
        for (t, exact) in EXACT {
            let (fast, printed) = (d.at(t), eq_29(t));
            for i in 0..5 {
                // The double-angle chain multiplies the angle error of sin_cos(t/2) by up
                // to 8 (4t): a few ulp of the amplitude, growing with t only through libm.
                let err = (fast[i] - exact[i]).abs();
                assert!(err <= 8.0 * f64::EPSILON * 6.0, "t = {t}, [{i}]: {err:e}");
                println!(
                    "t = {t:8}, [{i}]: |at - exact| = {err:.1e}, |printed - exact| = {:.1e}",
                    (printed[i] - exact[i]).abs()
                );
            }
        }
        let d = d.at(1.0);
        let off = Disturbance {
            enabled: false,
            scale: 1.0,
            phase: 0.0,
        }
        .at(1.0);
        assert_eq!(off, Vector5::zeros());
        let half = Disturbance {
            enabled: true,
            scale: 0.5,
            phase: 0.0,
        }
        .at(1.0);
        assert_eq!(half, d * 0.5);
    }

    #[test]
    fn phase_shifts_time_and_the_period_is_4_pi() {
        // at(t) with phase p is at(t + p) without; one period later the same values (to
        // rounding of t + 4 pi); phase 0 is the paper's disturbance bit for bit.
        let d = Disturbance::default();
        let shifted = Disturbance { phase: 0.7, ..d };
        for t in [0.0, 0.25, 3.0, 41.5, 99.999] {
            assert_eq!(shifted.at(t), d.at(t + 0.7));
            let a = Disturbance { phase: 0.0, ..d }.at(t);
            assert_eq!(a, d.at(t));
            let b = d.at(t + DISTURBANCE_PERIOD);
            assert!(
                (a - b).abs().max() < 1e-12,
                "t = {t}: {:e}",
                (a - b).abs().max()
            );
        }
        let [s0, s1, s2] = shifted.at_rk4_stages(shifted.half_angle(2.0), 2.0, 0.2);
        for (x, t) in [(s0, 2.0), (s1, 2.1), (s2, 2.2)] {
            assert!((x - d.at(t + 0.7)).abs().max() < 1e-13);
        }
    }
}
