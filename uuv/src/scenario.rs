//! The paper's scenario (eq. 29, MODEL-NOTES 7): the ocean disturbance and the reference
//! trajectory, both analytic functions of time.

use serde::{Deserialize, Serialize};

use crate::Vector5;
use std::f64::consts::PI;

/// The body-frame disturbance tau'_d(t) of eq. 29 [N, N, N, N.m, N.m], with an on/off switch
/// and a scale factor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Disturbance {
    pub enabled: bool,
    pub scale: f64,
}

impl Default for Disturbance {
    fn default() -> Self {
        Disturbance {
            enabled: true,
            scale: 1.0,
        }
    }
}

impl Disturbance {
    /// tau'_d(t) (eq. 29).
    pub fn at(&self, t: f64) -> Vector5 {
        if !self.enabled {
            return Vector5::zeros();
        }
        Vector5::new(
            2.0 + 6.0 * (4.0 * t - PI / 3.0).sin(),
            3.0 + 2.0 * (2.0 * t - PI / 6.0).cos(),
            5.0 + 4.0 * (3.0 * t - PI / 4.0).sin(),
            4.0 + 2.0 * (0.5 * t - PI / 4.0).cos(),
            3.0 + 2.0 * (0.5 * t + PI / 6.0).sin(),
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
        let (s, c) = (w * t).sin_cos();
        let (s2, c2) = (2.0 * w * t).sin_cos();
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

    #[test]
    fn disturbance_matches_eq_29() {
        let d = Disturbance::default().at(1.0);
        let expected = 2.0 + 6.0 * (4.0 - PI / 3.0).sin();
        assert_eq!(d[0], expected);
        let off = Disturbance {
            enabled: false,
            scale: 1.0,
        }
        .at(1.0);
        assert_eq!(off, Vector5::zeros());
        let half = Disturbance {
            enabled: true,
            scale: 0.5,
        }
        .at(1.0);
        assert_eq!(half, d * 0.5);
    }
}
