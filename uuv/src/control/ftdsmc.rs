//! The finite-time dynamic-surface second-order sliding-mode controller (FTDSMC), eqs. 10-18,
//! sampled at the communication step (docs/MODEL.md, "FTDSMC").

use serde::{Deserialize, Serialize};

use super::levant::{Levant, LevantState, sgn};
use super::{ControlOutput, Measurement, saturate, tracking_error};
use crate::Vector5;
use crate::error::{ModelError, check_finite};
use crate::math::{self, exp};
use crate::scenario::ReferenceSample;
use crate::vehicle::{Attitude, Vehicle, VehicleParams, check_attitude};

/// Where rho2 = e2_dot (eq. 15) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Rho2Source {
    /// Backward difference of e2 between samples (rho2 = 0 at the first sample).
    #[default]
    BackwardDifference,
    /// The plant's measured acceleration: rho2 = eta_ddot + eps / varsigma.
    MeasuredAcceleration,
    /// Levant's robust exact differentiator on e2.
    Differentiator,
}

/// The FTDSMC gains (diagonal matrices stored as their diagonals), docs/MODEL.md "FTDSMC" defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FtdsmcGains {
    /// K1 of the virtual control law (eq. 11).
    pub k1: Vector5,
    /// mu of tanh(e1 / mu) (eq. 11), per axis in the units of e1 (m, rad): the paper's mu_l,
    /// mu_1, mu are one scalar (erratum 2), the default on every axis.
    pub mu: Vector5,
    /// Filter time constant varsigma [s] (eq. 12).
    pub varsigma: f64,
    /// lambda of the sliding surface (eq. 16).
    pub lambda: Vector5,
    /// gamma of the sliding surface integral (eq. 16).
    pub gamma: Vector5,
    /// K2 of the switching term (eq. 18); must exceed the disturbance rate and 1.
    pub k2: Vector5,
    /// Ks of the linear reaching term (eq. 18).
    pub ks: Vector5,
}

impl Default for FtdsmcGains {
    fn default() -> Self {
        FtdsmcGains {
            k1: Vector5::repeat(0.5),
            mu: Vector5::repeat(0.1),
            varsigma: 0.05,
            lambda: Vector5::repeat(5.0),
            gamma: Vector5::repeat(2.0),
            k2: Vector5::repeat(3.0),
            ks: Vector5::repeat(10.0),
        }
    }
}

/// The controller: gains, its *nominal* vehicle (kept apart from the plant's true one),
/// the rho2 source and an optional per-axis saturation of tau.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ftdsmc {
    pub gains: FtdsmcGains,
    pub nominal: Vehicle,
    pub rho2_source: Rho2Source,
    pub differentiator: Levant,
    /// |tau_i| <= saturation_i when set.
    pub saturation: Option<Vector5>,
    /// Anti-windup of tau_s (eq. 18) and of the surface integral (eq. 16) while tau
    /// saturates (docs/MODEL.md, "Anti-windup"): on the shortfall of the applied force that
    /// [`Ftdsmc::advance_applied`] is given, otherwise on the clamp of `saturation` (and not
    /// at all without one).
    pub anti_windup: bool,
}

/// The rounding tolerance of a reported shortfall, relative to the command: an axis whose
/// applied force differs from the unsaturated command tau_c by at most
/// `APPLIED_ROUNDING_RTOL * max(|tau_c|_inf, f64::MIN_POSITIVE)` counts as met
/// ([`Ftdsmc::advance_applied`]). An allocator that meets its command tau returns `B u = tau`
/// to rounding relative to `|tau|_inf` on every axis, not to `|tau_i|`: its products and sums
/// mix the axes, so the error of a small entry scales with the largest one. The command it
/// gets is tau_c or its clamp, no larger than `|tau_c|_inf`, so the bound scales with that.
/// At 1e-9 it covers the rounding (about 1e-16 times the allocation's condition number) for
/// any condition number up to 1e5 and stays far below any force an actuator can fail to
/// produce. The floor keeps the bound positive for a zero command.
pub const APPLIED_ROUNDING_RTOL: f64 = 1e-9;

/// Internal state, advanced once per communication step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FtdsmcState {
    /// False until the first sample has been taken (sigma_b(0) = sigma(0), eq. 12).
    pub started: bool,
    /// Filter output sigma_b (eq. 12).
    pub sigma_b: Vector5,
    /// tau_s, the integral of eq. 18.
    pub tau_s: Vector5,
    /// integral_0^t (lambda rho1 + rho2) of eq. 16.
    pub integral: Vector5,
    /// e2 at the previous sample and the step since then (backward difference).
    pub e2_prev: Vector5,
    pub h_prev: f64,
    /// Levant differentiator on e2.
    pub levant: LevantState,
}

/// The signals of eqs. 10-16 at one sample: everything but tau (eq. 17), which only the
/// output needs ([`Ftdsmc::advance`] uses these alone).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Signals {
    sigma: Vector5,
    e1: Vector5,
    e2: Vector5,
    /// eps / varsigma = (sigma_b - sigma) / varsigma (eq. 12).
    eps_over_varsigma: Vector5,
    rho1: Vector5,
    rho2: Vector5,
    s: Vector5,
}

impl Ftdsmc {
    pub fn new(
        gains: FtdsmcGains,
        nominal: VehicleParams,
        rho2_source: Rho2Source,
        saturation: Option<Vector5>,
    ) -> Result<Self, ModelError> {
        let g = &gains;
        let positive = |x: &f64| x.is_finite() && *x > 0.0;
        if !positive(&g.varsigma) {
            return Err(ModelError::InvalidParameter {
                name: "varsigma",
                value: g.varsigma,
            });
        }
        if let Some(&value) = g.mu.iter().find(|x| !positive(x)) {
            return Err(ModelError::InvalidParameter { name: "mu", value });
        }
        for (name, v) in [
            ("k1", g.k1),
            ("lambda", g.lambda),
            ("gamma", g.gamma),
            ("k2", g.k2),
            ("ks", g.ks),
        ] {
            if let Some(&value) = v.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                return Err(ModelError::InvalidParameter { name, value });
            }
        }
        if let Some(limit) = saturation
            && let Some(&value) = limit.iter().find(|x| x.is_nan() || **x <= 0.0)
        {
            return Err(ModelError::InvalidParameter {
                name: "saturation",
                value,
            });
        }
        Ok(Ftdsmc {
            gains,
            nominal: Vehicle::new(nominal)?,
            rho2_source,
            differentiator: Levant::default(),
            saturation,
            anti_windup: true,
        })
    }

    /// The paper's controller: default gains, nominal = the default vehicle, backward difference.
    pub fn paper_default() -> Self {
        Self::new(
            FtdsmcGains::default(),
            VehicleParams::default(),
            Rho2Source::default(),
            None,
        )
        .expect("the default parameters are valid")
    }

    pub fn initial_state(&self) -> FtdsmcState {
        FtdsmcState::default()
    }

    /// Eqs. 10-16. Rejects a pitch at the singularity (the same error as J(eta)).
    fn signals(
        &self,
        st: &FtdsmcState,
        meas: &Measurement,
        reference: &ReferenceSample,
    ) -> Result<Signals, ModelError> {
        check_attitude(&meas.eta)?;
        let g = &self.gains;
        // Eq. 10-11: tracking error (pitch and yaw wrapped) and virtual control law.
        let e1 = tracking_error(&meas.eta, &reference.eta_d);
        // Divisions once, then multiplications (the law runs every sample).
        let (inv_mu, inv_varsigma) = (g.mu.map(|m| 1.0 / m), 1.0 / g.varsigma);
        let sigma = -g
            .k1
            .component_mul(&e1.zip_map(&inv_mu, |x, im| tanh(x * im)))
            + reference.eta_d_dot;
        // Eq. 12: sigma_b(0) = sigma(0).
        let sigma_b = if st.started { st.sigma_b } else { sigma };
        let e2 = meas.eta_dot - sigma_b;
        let eps = sigma_b - sigma;
        let eps_over_varsigma = eps * inv_varsigma;
        // Eq. 15.
        let rho1 = e2;
        let rho2 = match self.rho2_source {
            Rho2Source::BackwardDifference if st.started && st.h_prev > 0.0 => {
                (e2 - st.e2_prev) * (1.0 / st.h_prev)
            }
            Rho2Source::BackwardDifference => Vector5::zeros(),
            // e2_dot = eta_ddot - sigma_b_dot = eta_ddot + eps / varsigma (eq. 12).
            Rho2Source::MeasuredAcceleration => meas.eta_ddot + eps_over_varsigma,
            Rho2Source::Differentiator if st.started => st.levant.z1,
            Rho2Source::Differentiator => Vector5::zeros(),
        };
        // Eq. 16.
        let s = g.lambda.component_mul(&rho1) + rho2 + g.gamma.component_mul(&st.integral);
        Ok(Signals {
            sigma,
            e1,
            e2,
            eps_over_varsigma,
            rho1,
            rho2,
            s,
        })
    }

    /// Eq. 17: tau_c = G^-1 (-F - eps / varsigma + tau_s), G^-1 = M' J^-1, with the
    /// nominal vehicle and nu = J^-1 eta_dot; sin/cos of the attitude evaluated once.
    fn tau(
        &self,
        st: &FtdsmcState,
        meas: &Measurement,
        sig: &Signals,
    ) -> Result<Vector5, ModelError> {
        let att = Attitude::new(&meas.eta)?;
        let tau = saturate(&self.commanded_tau(&att, st, meas, sig)?, &self.saturation);
        check_finite(&tau, "tau")?;
        Ok(tau)
    }

    /// The unsaturated tau_c of eq. 17 at the attitude `att` of `meas.eta`. (Returning the
    /// attitude with it made the result a 72-byte copy through memcpy, twice per sample.)
    #[inline(always)]
    fn commanded_tau(
        &self,
        att: &Attitude,
        st: &FtdsmcState,
        meas: &Measurement,
        sig: &Signals,
    ) -> Result<Vector5, ModelError> {
        let nu = att.j_inverse_mul(&meas.eta_dot);
        let f = self.nominal.earth_frame_f(att, &nu)?;
        let accel = -f - sig.eps_over_varsigma + st.tau_s;
        let tau = att
            .j_inverse_mul(&accel)
            .component_mul(self.nominal.m_diag());
        Ok(tau)
    }

    /// The earth-frame acceleration the saturation takes away from the command (nominal
    /// model, eq. 9): delta = J M'^-1 (sat(tau_c) - tau_c), zero on every axis that is not
    /// saturated, and None without a saturation.
    fn saturation_deficit(
        &self,
        st: &FtdsmcState,
        meas: &Measurement,
        sig: &Signals,
    ) -> Result<Option<Vector5>, ModelError> {
        if self.saturation.is_none() {
            return Ok(None);
        }
        let att = Attitude::new(&meas.eta)?;
        let tau_c = self.commanded_tau(&att, st, meas, sig)?;
        let cut = saturate(&tau_c, &self.saturation) - tau_c;
        let delta = att.j_mul(&cut.component_div(self.nominal.m_diag()));
        check_finite(&delta, "anti-windup deficit")?;
        Ok(Some(delta))
    }

    /// The earth-frame acceleration the actuators did not produce (nominal model, eq. 9):
    /// delta = J M'^-1 (tau_applied - tau_c), with the unsaturated tau_c of eq. 17 at this
    /// sample, after each body axis whose shortfall is within the rounding tolerance
    /// ([`APPLIED_ROUNDING_RTOL`]) is set to zero; None when every axis is.
    fn applied_deficit(
        &self,
        st: &FtdsmcState,
        meas: &Measurement,
        sig: &Signals,
        tau_applied: &Vector5,
    ) -> Result<Option<Vector5>, ModelError> {
        let att = Attitude::new(&meas.eta)?;
        let tau_c = self.commanded_tau(&att, st, meas, sig)?;
        // Without a finite command the shortfall and its tolerance are undefined.
        check_finite(&tau_c, "tau")?;
        let tol = APPLIED_ROUNDING_RTOL * tau_c.amax().max(f64::MIN_POSITIVE);
        let cut = (tau_applied - tau_c).map(|d| if d.abs() <= tol { 0.0 } else { d });
        if cut.iter().all(|&d| d == 0.0) {
            return Ok(None);
        }
        let delta = att.j_mul(&cut.component_div(self.nominal.m_diag()));
        check_finite(&delta, "anti-windup deficit")?;
        Ok(Some(delta))
    }

    /// tau, e, s, eta_d at a sample.
    pub fn output(
        &self,
        st: &FtdsmcState,
        meas: &Measurement,
        reference: &ReferenceSample,
    ) -> Result<ControlOutput, ModelError> {
        let sig = self.signals(st, meas, reference)?;
        let tau = self.tau(st, meas, &sig)?;
        check_finite(&sig.s, "s")?;
        Ok(ControlOutput {
            tau,
            e: sig.e1,
            s: sig.s,
            eta_d: reference.eta_d,
        })
    }

    /// Advances the internal state from this sample over h (forward Euler for eqs. 16 and 18,
    /// the exact zero-order-hold update for the filter of eq. 12).
    #[inline]
    pub fn advance(
        &self,
        st: &mut FtdsmcState,
        meas: &Measurement,
        reference: &ReferenceSample,
        h: f64,
    ) -> Result<(), ModelError> {
        self.advance_applied(st, meas, reference, h, None)
    }

    /// [`Ftdsmc::advance`] told the generalized force the actuators actually produced for
    /// this sample's command, `tau_applied` (body frame; `None`: not known, which is
    /// [`Ftdsmc::advance`]). With it and `anti_windup`, the anti-windup acts on the real
    /// shortfall, `delta = J M'^-1 (tau_applied - tau_c)` with the unsaturated tau_c of eq. 17,
    /// instead of on the clamp of `saturation`, whether or not one is set; an axis short by no
    /// more than rounding ([`APPLIED_ROUNDING_RTOL`]) counts as met, and with every axis met
    /// the state advances exactly as without anti-windup. The output (eq. 17 and the clamp)
    /// does not depend on it. A non-finite `tau_applied` is an error, also without
    /// anti-windup; on any error the state is unchanged.
    pub fn advance_applied(
        &self,
        st: &mut FtdsmcState,
        meas: &Measurement,
        reference: &ReferenceSample,
        h: f64,
        tau_applied: Option<&Vector5>,
    ) -> Result<(), ModelError> {
        let g = &self.gains;
        if let Some(applied) = tau_applied {
            check_finite(applied, "tau_applied")?;
        }
        // The state update needs the surface signals only, not tau (eq. 17): that is the
        // output's, which reports a non-finite F or tau.
        let sig = self.signals(st, meas, reference)?;
        check_finite(&sig.s, "s")?;
        // Eq. 12: sigma_b(0) = sigma(0); the differentiator starts on e2(0).
        let (sigma_b, mut levant) = if st.started {
            (st.sigma_b, st.levant)
        } else {
            (sig.sigma, self.differentiator.start(&sig.e2))
        };
        let surface = g.lambda.component_mul(&sig.rho1) + sig.rho2;
        // Eq. 18.
        let tau_s_dot = -g.lambda.component_mul(&sig.rho2)
            - g.k2.component_mul(&sig.s.map(sgn))
            - g.gamma.component_mul(&surface)
            - g.ks.component_mul(&sig.s);
        // Anti-windup (docs/MODEL.md, "Anti-windup"): on the reported shortfall when there is
        // one, otherwise only while a saturation is set.
        let deficit = match (self.anti_windup, tau_applied) {
            (false, _) => None,
            (true, Some(applied)) => self.applied_deficit(st, meas, &sig, applied)?,
            (true, None) => self.saturation_deficit(st, meas, &sig)?,
        };
        let (tau_s, integral) = match deficit {
            None => (st.tau_s + tau_s_dot * h, st.integral + surface * h),
            Some(delta) => {
                // Conditioning: eq. 18 restarts from the realizable tau_s + delta, the state
                // for which eq. 17 commands exactly the tau that was applied.
                let tau_s = st.tau_s + delta + tau_s_dot * h;
                // Conditional integration of eq. 16: an axis whose acceleration is cut does
                // not integrate in the direction that asks for still more of it.
                let integral = Vector5::from_fn(|i, _| {
                    if delta[i] * surface[i] > 0.0 {
                        st.integral[i]
                    } else {
                        st.integral[i] + surface[i] * h
                    }
                });
                (tau_s, integral)
            }
        };
        // Eq. 12 over the step with sigma held: exact exponential decay towards sigma.
        let sigma_b = sig.sigma + (sigma_b - sig.sigma) * exp(-h / g.varsigma);
        if self.rho2_source == Rho2Source::Differentiator {
            self.differentiator.advance(&mut levant, &sig.e2, h);
        }
        check_finite(&tau_s, "tau_s")?;
        check_finite(&sigma_b, "sigma_b")?;
        check_finite(&levant.z1, "differentiator")?;
        // Only now, with every check passed, the state changes (field by field, no copy).
        st.started = true;
        st.sigma_b = sigma_b;
        st.tau_s = tau_s;
        st.integral = integral;
        st.e2_prev = sig.e2;
        st.h_prev = h;
        st.levant = levant;
        Ok(())
    }
}

/// tanh(x) as libm's ([`math::tanh`]) to within an ulp, cheaper for the small arguments the
/// law sees once the vehicle tracks (|e1 / mu| ~ 1e-3): for |x| < 2^-6 the Taylor series
/// x - x^3/3 + 2x^5/15 - 17x^7/315 + 62x^9/2835 (next term below 1e-20 |x|); libm otherwise.
fn tanh(x: f64) -> f64 {
    if x.abs() < 0.015_625 && x != 0.0 {
        let x2 = x * x;
        let tail =
            x2 * (-1.0 / 3.0 + x2 * (2.0 / 15.0 + x2 * (-17.0 / 315.0 + x2 * (62.0 / 2835.0))));
        x + x * tail
    } else {
        math::tanh(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::PaperReference;

    #[test]
    fn tanh_is_libm_tanh_to_an_ulp() {
        let mut worst = 0.0f64;
        for k in 0..=200_000 {
            let x = 0.016 * (k as f64 / 100_000.0 - 1.0) * (1.0 + 1e-9 * (k % 13) as f64);
            let (fast, libm) = (tanh(x), math::tanh(x));
            let ulps = (fast - libm).abs() / (libm.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            worst = worst.max(ulps);
            assert!(ulps <= 1.0, "tanh({x:e}) = {fast:e}, libm {libm:e}");
        }
        for x in [0.0, -0.0, 1e-300, -1e-30, 0.5, -3.0, 30.0, f64::INFINITY] {
            assert_eq!(tanh(x).to_bits(), math::tanh(x).to_bits(), "tanh({x:e})");
        }
        assert!(tanh(f64::NAN).is_nan());
        println!("max deviation from libm tanh: {worst} ulp");
    }

    #[test]
    fn first_sample_has_no_filter_error() {
        // sigma_b(0) = sigma(0): eps = 0, so with eta_dot = sigma the e2 part vanishes too.
        let c = Ftdsmc::paper_default();
        let r = PaperReference::default().sample(0.0);
        let meas = Measurement::default();
        let st = c.initial_state();
        let sig = c.signals(&st, &meas, &r).unwrap();
        assert_eq!(sig.rho2, Vector5::zeros());
        assert_eq!(sig.e1, -r.eta_d);
        assert_eq!(sig.e2, -sig.sigma);
    }

    #[test]
    fn output_does_not_change_state_and_is_repeatable() {
        let c = Ftdsmc::paper_default();
        let r = PaperReference::default().sample(0.3);
        let meas = Measurement {
            eta: Vector5::repeat(0.1),
            ..Default::default()
        };
        let mut st = c.initial_state();
        c.advance(&mut st, &meas, &r, 1e-3).unwrap();
        let before = st;
        let a = c.output(&st, &meas, &r).unwrap();
        let b = c.output(&st, &meas, &r).unwrap();
        assert_eq!(a, b);
        assert_eq!(st, before);
    }

    /// A state some way into the paper run with the given saturation, its measurement and
    /// reference (the vehicle pushed off the reference so that tau saturates).
    fn saturated_sample(c: &Ftdsmc) -> (FtdsmcState, Measurement, ReferenceSample) {
        let reference = PaperReference::default();
        let mut st = c.initial_state();
        let mut meas = Measurement {
            eta: Vector5::new(0.5, -0.4, 0.3, 0.2, -0.3),
            eta_dot: Vector5::new(0.2, 0.1, -0.3, 0.05, 0.1),
            ..Default::default()
        };
        for k in 0..50 {
            let t = k as f64 * 1e-3;
            c.advance(&mut st, &meas, &reference.sample(t), 1e-3)
                .unwrap();
            meas.eta += meas.eta_dot * 1e-3;
        }
        (st, meas, reference.sample(0.05))
    }

    #[test]
    fn anti_windup_restarts_tau_s_from_the_realizable_state() {
        // Conditioning: with h = 0 the advance leaves only the correction, and the state it
        // leaves commands (unsaturated, eq. 17) exactly the saturated tau that was applied.
        let mut c = Ftdsmc::paper_default();
        c.saturation = Some(Vector5::new(20.0, 20.0, 20.0, 5.0, 5.0));
        let (st, meas, r) = saturated_sample(&c);
        let sig = c.signals(&st, &meas, &r).unwrap();
        let att = Attitude::new(&meas.eta).unwrap();
        let tau_c = c.commanded_tau(&att, &st, &meas, &sig).unwrap();
        let applied = c.output(&st, &meas, &r).unwrap().tau;
        let clamped = (0..5).filter(|&i| tau_c[i] != applied[i]).count();
        assert!(
            clamped >= 2,
            "the sample should saturate: tau_c = {tau_c:?}"
        );
        let mut conditioned = st;
        c.advance(&mut conditioned, &meas, &r, 0.0).unwrap();
        let sig = c.signals(&conditioned, &meas, &r).unwrap();
        let tau_r = c.commanded_tau(&att, &conditioned, &meas, &sig).unwrap();
        for i in 0..5 {
            let tol = 1e-12 * tau_c.abs().max();
            assert!(
                (tau_r[i] - applied[i]).abs() <= tol,
                "axis {i}: realizable command {} vs applied {} (tau_c {})",
                tau_r[i],
                applied[i],
                tau_c[i]
            );
        }
        // Without anti-windup the state keeps the unrealizable command.
        let mut plain = st;
        c.anti_windup = false;
        c.advance(&mut plain, &meas, &r, 0.0).unwrap();
        assert_eq!(plain.tau_s, st.tau_s);
    }

    #[test]
    fn anti_windup_freezes_the_surface_integral_only_against_the_cut() {
        let mut c = Ftdsmc::paper_default();
        c.saturation = Some(Vector5::new(20.0, 20.0, 20.0, 5.0, 5.0));
        let (st, meas, r) = saturated_sample(&c);
        let sig = c.signals(&st, &meas, &r).unwrap();
        let delta = c.saturation_deficit(&st, &meas, &sig).unwrap().unwrap();
        let surface = c.gains.lambda.component_mul(&sig.rho1) + sig.rho2;
        let h = 1e-3;
        let mut next = st;
        c.advance(&mut next, &meas, &r, h).unwrap();
        let (mut frozen, mut integrated) = (0, 0);
        for i in 0..5 {
            if delta[i] * surface[i] > 0.0 {
                assert_eq!(
                    next.integral[i], st.integral[i],
                    "axis {i} should be frozen"
                );
                frozen += 1;
            } else {
                assert_eq!(
                    next.integral[i],
                    st.integral[i] + surface[i] * h,
                    "axis {i}"
                );
                integrated += 1;
            }
        }
        assert!(
            frozen > 0 && integrated > 0,
            "{frozen} frozen, {integrated} integrated"
        );
    }

    #[test]
    fn anti_windup_is_inert_while_nothing_saturates() {
        // No saturation, or one never reached: the state evolves to the bit as without it.
        for limit in [None, Some(Vector5::repeat(1e6))] {
            let mut on = Ftdsmc::paper_default();
            on.saturation = limit;
            let off = Ftdsmc {
                anti_windup: false,
                ..on
            };
            let (a, _, _) = saturated_sample(&on);
            let (b, _, _) = saturated_sample(&off);
            assert_eq!(a, b, "saturation {limit:?}");
        }
        assert!(Ftdsmc::paper_default().anti_windup);
    }

    /// Bit-for-bit equality of two states (`PartialEq` takes -0.0 for 0.0; `Debug` prints
    /// every double so that it reads back to the same bits).
    fn assert_same_bits(a: &FtdsmcState, b: &FtdsmcState, what: &str) {
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{what}");
    }

    /// The unsaturated command tau_c of eq. 17 at this sample.
    fn unsaturated(
        c: &Ftdsmc,
        st: &FtdsmcState,
        meas: &Measurement,
        r: &ReferenceSample,
    ) -> Vector5 {
        let sig = c.signals(st, meas, r).unwrap();
        let att = Attitude::new(&meas.eta).unwrap();
        c.commanded_tau(&att, st, meas, &sig).unwrap()
    }

    #[test]
    fn applied_clamp_conditions_exactly_as_the_saturation_model() {
        // Reported as the applied force, the clamp of the internal model gives its states to
        // the bit, whether the controller clamps its own output or not.
        let limit = Vector5::new(20.0, 20.0, 20.0, 5.0, 5.0);
        let mut model = Ftdsmc::paper_default();
        model.saturation = Some(limit);
        let (start, meas0, _) = saturated_sample(&model);
        let reference = PaperReference::default();
        for own in [None, Some(limit)] {
            let wired = Ftdsmc {
                saturation: own,
                ..model
            };
            let (mut a, mut b, mut meas) = (start, start, meas0);
            let mut clamped = 0;
            for k in 50..250 {
                let r = reference.sample(k as f64 * 1e-3);
                let tau_c = unsaturated(&wired, &b, &meas, &r);
                let applied = saturate(&tau_c, &Some(limit));
                clamped += usize::from(applied != tau_c);
                model.advance(&mut a, &meas, &r, 1e-3).unwrap();
                wired
                    .advance_applied(&mut b, &meas, &r, 1e-3, Some(&applied))
                    .unwrap();
                assert_same_bits(&a, &b, &format!("step {k}, own saturation {own:?}"));
                meas.eta += meas.eta_dot * 1e-3;
            }
            assert!(clamped > 100, "only {clamped} of 200 samples clamp");
        }
    }

    #[test]
    fn applied_command_met_to_rounding_leaves_the_state_as_unwired() {
        // Nothing cut, or cut at rounding level (relative to the entry, and relative to the
        // largest entry on every axis): the state evolves to the bit as without the input.
        type Perturb = fn(&Vector5) -> Vector5;
        let perturbations: [(&str, Perturb); 4] = [
            ("exact", |t| *t),
            ("1e-15 relative", |t| t * (1.0 + 1e-15)),
            ("-3e-16 relative", |t| t * (1.0 - 3e-16)),
            ("1e-14 of the largest", |t| {
                let u = 1e-14 * t.amax();
                t + Vector5::new(u, -u, u, -u, u)
            }),
        ];
        let reference = PaperReference::default();
        for limit in [None, Some(Vector5::repeat(1e6))] {
            let mut c = Ftdsmc::paper_default();
            c.saturation = limit;
            let (start, meas0, _) = saturated_sample(&c);
            for (what, perturb) in perturbations {
                let (mut a, mut b, mut meas) = (start, start, meas0);
                for k in 50..250 {
                    let r = reference.sample(k as f64 * 1e-3);
                    let applied = perturb(&unsaturated(&c, &b, &meas, &r));
                    c.advance(&mut a, &meas, &r, 1e-3).unwrap();
                    c.advance_applied(&mut b, &meas, &r, 1e-3, Some(&applied))
                        .unwrap();
                    assert_same_bits(&a, &b, &format!("{what}, step {k}, saturation {limit:?}"));
                    meas.eta += meas.eta_dot * 1e-3;
                }
            }
        }
    }

    #[test]
    fn applied_shortfall_on_one_axis_conditions_tau_s_and_freezes_that_integral_only() {
        // Pitch falls short by 0.5 N.m: through J the earth-frame deficit is on pitch alone.
        const PITCH: usize = 3;
        let c = Ftdsmc::paper_default();
        let (st, meas, r) = saturated_sample(&c);
        let tau_c = unsaturated(&c, &st, &meas, &r);
        let sig = c.signals(&st, &meas, &r).unwrap();
        let surface = c.gains.lambda.component_mul(&sig.rho1) + sig.rho2;
        assert!(surface[PITCH] != 0.0);
        let mut unwired = st;
        c.advance(&mut unwired, &meas, &r, 1e-3).unwrap();
        // The cut in the direction of the surface integrand asks for more of what is cut.
        for (sign, frozen) in [(1.0, true), (-1.0, false)] {
            let mut applied = tau_c;
            applied[PITCH] += sign * surface[PITCH].signum() * 0.5;
            // h = 0 leaves the conditioning alone: the state commands the applied tau.
            let mut conditioned = st;
            c.advance_applied(&mut conditioned, &meas, &r, 0.0, Some(&applied))
                .unwrap();
            let tau_r = unsaturated(&c, &conditioned, &meas, &r);
            for i in 0..5 {
                let tol = 1e-12 * tau_c.amax();
                assert!(
                    (tau_r[i] - applied[i]).abs() <= tol,
                    "axis {i}: realizable command {} vs applied {}",
                    tau_r[i],
                    applied[i]
                );
            }
            let mut next = st;
            c.advance_applied(&mut next, &meas, &r, 1e-3, Some(&applied))
                .unwrap();
            for i in 0..5 {
                if i == PITCH {
                    assert_ne!(next.tau_s[i], unwired.tau_s[i], "pitch tau_s conditioned");
                    let expected = if frozen {
                        st.integral[i]
                    } else {
                        unwired.integral[i]
                    };
                    assert_eq!(
                        next.integral[i].to_bits(),
                        expected.to_bits(),
                        "pitch integral"
                    );
                } else {
                    assert_eq!(
                        next.tau_s[i].to_bits(),
                        unwired.tau_s[i].to_bits(),
                        "tau_s {i}"
                    );
                    assert_eq!(
                        next.integral[i].to_bits(),
                        unwired.integral[i].to_bits(),
                        "integral {i}"
                    );
                }
            }
            assert_eq!(next.sigma_b, unwired.sigma_b);
            assert_eq!(next.e2_prev, unwired.e2_prev);
            // Without anti-windup the report changes nothing.
            let plain = Ftdsmc {
                anti_windup: false,
                ..c
            };
            let (mut a, mut b) = (st, st);
            plain.advance(&mut a, &meas, &r, 1e-3).unwrap();
            plain
                .advance_applied(&mut b, &meas, &r, 1e-3, Some(&applied))
                .unwrap();
            assert_same_bits(&a, &b, "anti_windup = false");
        }
    }

    #[test]
    fn applied_force_non_finite_is_an_error_that_changes_nothing() {
        let c = Ftdsmc::paper_default();
        let (st, meas, r) = saturated_sample(&c);
        for anti_windup in [true, false] {
            let c = Ftdsmc { anti_windup, ..c };
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut applied = unsaturated(&c, &st, &meas, &r);
                applied[2] = bad;
                let mut next = st;
                let e = c
                    .advance_applied(&mut next, &meas, &r, 1e-3, Some(&applied))
                    .unwrap_err();
                assert_eq!(
                    e,
                    ModelError::NonFinite {
                        quantity: "tau_applied"
                    }
                );
                assert!(e.to_string().contains("tau_applied"), "{e}");
                assert_same_bits(&next, &st, "after the error");
            }
        }
    }

    #[test]
    fn saturation_bounds_tau() {
        let limit = Vector5::repeat(1.0);
        let c = Ftdsmc::new(
            FtdsmcGains::default(),
            VehicleParams::default(),
            Rho2Source::default(),
            Some(limit),
        )
        .unwrap();
        let r = PaperReference::default().sample(0.0);
        let meas = Measurement {
            eta_dot: Vector5::repeat(5.0),
            ..Default::default()
        };
        let out = c.output(&c.initial_state(), &meas, &r).unwrap();
        assert!(out.tau.iter().all(|t| t.abs() <= 1.0));
    }

    #[test]
    fn invalid_gains_are_rejected() {
        let gains = FtdsmcGains {
            varsigma: 0.0,
            ..Default::default()
        };
        assert!(Ftdsmc::new(gains, VehicleParams::default(), Rho2Source::default(), None).is_err());
        let gains = FtdsmcGains {
            k2: Vector5::repeat(-1.0),
            ..Default::default()
        };
        assert!(Ftdsmc::new(gains, VehicleParams::default(), Rho2Source::default(), None).is_err());
    }

    #[test]
    fn singular_pitch_is_an_error() {
        let c = Ftdsmc::paper_default();
        let mut meas = Measurement::default();
        meas.eta[3] = std::f64::consts::FRAC_PI_2;
        let r = PaperReference::default().sample(0.0);
        assert!(c.output(&c.initial_state(), &meas, &r).is_err());
    }
}
