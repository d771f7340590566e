//! The Dormand-Prince 5(4) pair with local extrapolation and the standard step-size control
//! (Hairer, Norsett, Wanner, *Solving Ordinary Differential Equations I*, sections II.4-II.5),
//! the solver [`crate::exchange::ModelExchangeSlave`] integrates a Model Exchange FMU with
//! between communication points.
//!
//! Written here rather than taken from a crate because an FMU's right-hand side can refuse
//! an evaluation (a discard where the model is not defined): a refused stage rejects the
//! step and retries with a smaller one, as a rejected error estimate does. The buffers are
//! sized once; a step allocates nothing.

/// The nodes c_i, the coefficients a_ij (row i, j < i), the fifth-order weights b_i (the
/// last row of a: first same as last) and the error weights e_i = b_i - b*_i of the
/// embedded fourth-order solution.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Step-size factor bounds and safety factor of the controller (HNW II.4, eq. 4.13).
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const SAFETY: f64 = 0.9;
/// The factor a refused evaluation shrinks the step by.
const FAC_REFUSED: f64 = 0.25;

/// What a run of the solver did, summed over its calls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted: u64,
    pub rejected: u64,
    /// Right-hand-side evaluations (refused ones included).
    pub evaluations: u64,
}

/// Dormand-Prince 5(4) for x' = f(t, x), n states, with the mixed error test
/// |err_i| <= atol + rtol max(|x_i|, |x_new_i|) in the root-mean-square norm.
#[derive(Clone, Debug)]
pub struct Dopri5 {
    pub rtol: f64,
    pub atol: f64,
    /// The step to try next (kept from one call to the next); None before the first.
    h: Option<f64>,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    next: Vec<f64>,
    pub stats: Stats,
}

impl Dopri5 {
    pub fn new(n: usize, rtol: f64, atol: f64) -> Dopri5 {
        assert!(
            rtol > 0.0 && atol > 0.0,
            "Dopri5: rtol and atol must be positive"
        );
        Dopri5 {
            rtol,
            atol,
            h: None,
            k: std::array::from_fn(|_| vec![0.0; n]),
            stage: vec![0.0; n],
            next: vec![0.0; n],
            stats: Stats::default(),
        }
    }

    /// The weighted RMS norm of v with the scale atol + rtol |x_i| (and |y_i|).
    fn norm(&self, v: &[f64], x: &[f64], y: &[f64]) -> f64 {
        let sum: f64 = v
            .iter()
            .zip(x.iter().zip(y))
            .map(|(v, (x, y))| (v / (self.atol + self.rtol * x.abs().max(y.abs()))).powi(2))
            .sum();
        (sum / v.len() as f64).sqrt()
    }

    /// The starting step of HNW II.4 ("Starting Step Size"), from f0 = f(t, x) in `k[0]`.
    fn initial_step(
        &mut self,
        t: f64,
        x: &[f64],
        span: f64,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    ) -> f64 {
        let (d0, d1) = (self.norm(x, x, x), self.norm(&self.k[0], x, x));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(span);
        for ((s, x), k) in self.stage.iter_mut().zip(x).zip(&self.k[0]) {
            *s = x + h0 * k;
        }
        self.stats.evaluations += 1;
        let mut f1 = std::mem::take(&mut self.next);
        let h = match f(t + h0, &self.stage, &mut f1) {
            Ok(()) => {
                for (f1, k) in f1.iter_mut().zip(&self.k[0]) {
                    *f1 -= k;
                }
                let d2 = self.norm(&f1, x, x) / h0;
                let h1 = if d1.max(d2) <= 1e-15 {
                    (h0 * 1e-3).max(1e-6)
                } else {
                    (0.01 / d1.max(d2)).powf(1.0 / 5.0)
                };
                (100.0 * h0).min(h1)
            }
            Err(_) => h0 * FAC_REFUSED,
        };
        self.next = f1;
        h.min(span)
    }

    /// Integrates `x` from `t0` to `t1`. `f(t, x, dx)` is the right-hand side, `Err` where it
    /// is not defined (the step is retried smaller). `accepted(t, x)` is called after each
    /// accepted step with the new point, and an `Err` from it ends the integration there
    /// (an FMU's terminateSimulation). On `Ok`, `x` is x(t1) and the last call of `accepted`
    /// was at t1. On `Err`, `x` is the last accepted point (where `accepted` refused to go
    /// on, or before the refused step). A step shrinking below
    /// 1e-14 (1 + |t|) fails with the last refusal or "tolerance not met".
    pub fn integrate(
        &mut self,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
        mut accepted: impl FnMut(f64, &[f64]) -> Result<(), String>,
    ) -> Result<(), String> {
        let n = x.len();
        assert_eq!(n, self.stage.len(), "Dopri5: state length");
        let mut t = t0;
        // The inputs may have changed since the last call: k1 is evaluated afresh.
        self.stats.evaluations += 1;
        f(t, x, &mut self.k[0])?;
        let mut h = match self.h {
            Some(h) => h.min(t1 - t),
            None => self.initial_step(t, x, t1 - t, &mut f),
        };
        let mut after_rejection = false;
        while t < t1 {
            // The last step is stretched by up to 1 % rather than leave a sliver.
            let last = t + 1.01 * h >= t1;
            if last {
                h = t1 - t;
            }
            if h <= 1e-14 * (1.0 + t.abs()) {
                return Err(format!(
                    "the step size fell below 1e-14 s at t = {t} s (tolerance not met)"
                ));
            }
            match self.try_step(t, h, x, &mut f) {
                Ok(err) if err <= 1.0 => {
                    let t_new = if last { t1 } else { t + h };
                    x.copy_from_slice(&self.next);
                    self.k.swap(0, 6);
                    t = t_new;
                    self.stats.accepted += 1;
                    accepted(t, x)?;
                    let fac = if err == 0.0 {
                        FAC_MAX
                    } else {
                        (SAFETY * err.powf(-1.0 / 5.0)).clamp(FAC_MIN, FAC_MAX)
                    };
                    let fac = if after_rejection { fac.min(1.0) } else { fac };
                    after_rejection = false;
                    // The next call resumes with the step this one would have taken.
                    self.h = Some(h * fac);
                    h *= fac;
                }
                Ok(err) => {
                    self.stats.rejected += 1;
                    after_rejection = true;
                    h *= (SAFETY * err.powf(-1.0 / 5.0)).max(FAC_MIN);
                }
                Err(e) => {
                    self.stats.rejected += 1;
                    after_rejection = true;
                    h *= FAC_REFUSED;
                    if h <= 1e-14 * (1.0 + t.abs()) {
                        return Err(e);
                    }
                }
            }
        }
        Ok(())
    }

    /// One step of size h from (t, x) with k1 = f(t, x) in `k[0]`: the fifth-order solution in
    /// `next`, f there in `k[6]`, and the error estimate's norm.
    fn try_step(
        &mut self,
        t: f64,
        h: f64,
        x: &[f64],
        f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    ) -> Result<f64, String> {
        let n = x.len();
        for s in 1..7 {
            let target = if s == 6 {
                &mut self.next
            } else {
                &mut self.stage
            };
            for i in 0..n {
                let mut acc = 0.0;
                for (j, a) in A[s][..s].iter().enumerate() {
                    acc += a * self.k[j][i];
                }
                target[i] = x[i] + h * acc;
            }
            let point = if s == 6 { &self.next } else { &self.stage };
            self.stats.evaluations += 1;
            f(t + C[s] * h, point, &mut self.k[s])?;
        }
        // The error estimate h sum_i e_i k_i, formed in `stage`.
        for i in 0..n {
            let mut acc = 0.0;
            for (j, e) in E.iter().enumerate() {
                acc += e * self.k[j][i];
            }
            self.stage[i] = h * acc;
        }
        Ok(self.norm(&self.stage, x, &self.next))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = -y and the harmonic oscillator, against their closed forms: the error falls
    /// with the tolerance, and the accepted count stays far below a fixed step's.
    #[test]
    fn the_global_error_follows_the_tolerance() {
        for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let mut s = Dopri5::new(3, tol, tol);
            let mut x = [1.0, 1.0, 0.0];
            let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
                dx[0] = -x[0];
                dx[1] = x[2];
                dx[2] = -x[1];
                Ok(())
            };
            let mut points = 0;
            s.integrate(0.0, 10.0, &mut x, f, |_, _| {
                points += 1;
                Ok(())
            })
            .unwrap();
            let exact = [(-10.0f64).exp(), 10.0f64.cos(), -(10.0f64.sin())];
            let err = (0..3).map(|i| (x[i] - exact[i]).abs()).fold(0.0, f64::max);
            assert!(err < 20.0 * tol, "tol {tol}: error {err:e}");
            assert_eq!(points as u64, s.stats.accepted);
            assert!(s.stats.accepted < 2000, "{:?}", s.stats);
        }
    }

    /// Split into many calls (communication steps), the result ends at each t1 exactly and
    /// stays within the tolerance.
    #[test]
    fn calls_end_at_their_end_time() {
        let mut s = Dopri5::new(1, 1e-9, 1e-12);
        let mut x = [1.0];
        let mut last_t = 0.0;
        for k in 0..1000 {
            let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
            s.integrate(
                t0,
                t1,
                &mut x,
                |t, x, dx| {
                    dx[0] = t * x[0];
                    Ok(())
                },
                |t, _| {
                    last_t = t;
                    Ok(())
                },
            )
            .unwrap();
            assert_eq!(last_t, t1);
        }
        let exact = 0.5f64.exp();
        assert!((x[0] - exact).abs() < 1e-8, "{} vs {exact}", x[0]);
    }

    /// A right-hand side refused beyond x = 1 shrinks the steps instead of failing, and
    /// `accepted` ending the run leaves x at the last accepted point.
    #[test]
    fn refused_evaluations_and_termination() {
        let mut s = Dopri5::new(1, 1e-8, 1e-8);
        let mut x = [0.0];
        let f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            if x[0] > 1.0 + 1e-3 {
                return Err(format!("x = {} is beyond the domain", x[0]));
            }
            dx[0] = 1.0;
            Ok(())
        };
        let e = s
            .integrate(0.0, 2.0, &mut x, f, |_, x| {
                if x[0] >= 1.0 {
                    Err(format!("ended at x = {}", x[0]))
                } else {
                    Ok(())
                }
            })
            .unwrap_err();
        assert!(e.starts_with("ended at x = 1"), "{e}");
        assert!(x[0] >= 1.0 && x[0] <= 1.0 + 1e-3, "{}", x[0]);
        assert!(s.stats.rejected > 0, "{:?}", s.stats);
    }
}
