//! The directional derivatives against two independent checks: a re-evaluation of eqs. 1-2
//! in dual numbers (written here from the equations, sharing no code with the model, J_dot
//! included: it is the dual-number derivative of J along eta_dot), and central differences
//! of the model's own [`Plant::derivative`] and [`Plant::outputs`].

use super::*;
use crate::plant::PlantConfig;
use crate::plant::Stepper;
use crate::scenario::Disturbance;
use crate::vehicle::{VehicleParams, check_attitude};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic eqs. 1-2 need, for f64 and for dual numbers over it.
trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn constant(x: f64) -> Self;
    fn value(self) -> f64;
    fn sine(self) -> Self;
    fn cosine(self) -> Self;
    fn magnitude(self) -> Self {
        if self.value() < 0.0 { -self } else { self }
    }
}

impl Scalar for f64 {
    fn constant(x: f64) -> Self {
        x
    }
    fn value(self) -> f64 {
        self
    }
    fn sine(self) -> Self {
        crate::math::sin(self)
    }
    fn cosine(self) -> Self {
        crate::math::cos(self)
    }
}

/// v + d eps with eps^2 = 0: f(v + d eps) = f(v) + f'(v) d eps.
#[derive(Clone, Copy, Debug)]
struct Dual<T> {
    v: T,
    d: T,
}

impl<T: Scalar> Dual<T> {
    fn seeded(v: T, d: T) -> Self {
        Dual { v, d }
    }
}

impl<T: Scalar> Add for Dual<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual::seeded(self.v + o.v, self.d + o.d)
    }
}
impl<T: Scalar> Sub for Dual<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual::seeded(self.v - o.v, self.d - o.d)
    }
}
impl<T: Scalar> Mul for Dual<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual::seeded(self.v * o.v, self.v * o.d + self.d * o.v)
    }
}
impl<T: Scalar> Div for Dual<T> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        Dual::seeded(self.v / o.v, (self.d * o.v - self.v * o.d) / (o.v * o.v))
    }
}
impl<T: Scalar> Neg for Dual<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual::seeded(-self.v, -self.d)
    }
}
impl<T: Scalar> Scalar for Dual<T> {
    fn constant(x: f64) -> Self {
        Dual::seeded(T::constant(x), T::constant(0.0))
    }
    fn value(self) -> f64 {
        self.v.value()
    }
    fn sine(self) -> Self {
        Dual::seeded(self.v.sine(), self.v.cosine() * self.d)
    }
    fn cosine(self) -> Self {
        Dual::seeded(self.v.cosine(), -(self.v.sine() * self.d))
    }
}

/// The plant's constants as the equations name them.
struct Eqs {
    m: [f64; 5],
    dl: [f64; 5],
    dq: [f64; 5],
    w_minus_b: f64,
    bg: f64,
    current: Option<[f64; 3]>,
    tau_d: [f64; 5],
}

impl Eqs {
    fn of(p: &Plant, t: f64) -> Self {
        let v = &p.vehicle.params;
        let a = v.added_mass;
        Eqs {
            m: [
                v.mass + a[0],
                v.mass + a[1],
                v.mass + a[2],
                v.iy + a[3],
                v.iz + a[4],
            ],
            dl: v.linear_damping,
            dq: v.quadratic_damping,
            w_minus_b: v.weight - v.buoyancy,
            bg: v.zg * v.weight - v.zb * v.buoyancy,
            current: p.current,
            tau_d: p.disturbance.at(t).into(),
        }
    }

    /// J(eta) v of eq. 1, from the rotation R = Rz(psi) Ry(theta).
    fn j_mul<T: Scalar>(eta: &[T; 5], v: &[T; 5]) -> [T; 5] {
        let (sth, cth, sps, cps) = (
            eta[3].sine(),
            eta[3].cosine(),
            eta[4].sine(),
            eta[4].cosine(),
        );
        [
            cps * cth * v[0] - sps * v[1] + cps * sth * v[2],
            sps * cth * v[0] + cps * v[1] + sps * sth * v[2],
            -sth * v[0] + cth * v[2],
            v[3],
            v[4] / cth,
        ]
    }

    /// (eta_dot, nu_dot) of eqs. 1-2, with C' and D' of nu_r = nu - [R^T v_c; 0; 0].
    fn rhs<T: Scalar>(&self, eta: &[T; 5], nu: &[T; 5], tau: &[T; 5]) -> ([T; 5], [T; 5]) {
        let c = T::constant;
        let eta_dot = Self::j_mul(eta, nu);
        let mut nu_r = *nu;
        if let Some(vc) = self.current {
            let (sth, cth, sps, cps) = (
                eta[3].sine(),
                eta[3].cosine(),
                eta[4].sine(),
                eta[4].cosine(),
            );
            let vc = vc.map(c);
            // R^T's rows are R's columns.
            nu_r[0] = nu[0] - (cps * cth * vc[0] + sps * cth * vc[1] - sth * vc[2]);
            nu_r[1] = nu[1] - (-sps * vc[0] + cps * vc[1]);
            nu_r[2] = nu[2] - (cps * sth * vc[0] + sps * sth * vc[1] + cth * vc[2]);
        }
        let [m11, m22, m33, _, _] = self.m.map(c);
        let [u, v, w, q, r] = nu_r;
        let coriolis = [
            m33 * w * q - m22 * v * r,
            m11 * u * r,
            -(m11 * u * q),
            (m11 - m33) * u * w,
            (m22 - m11) * u * v,
        ];
        let (s, co) = (eta[3].sine(), eta[3].cosine());
        let g = [
            c(self.w_minus_b) * s,
            c(0.0),
            -(c(self.w_minus_b) * co),
            c(self.bg) * s,
            c(0.0),
        ];
        let nu_dot = std::array::from_fn(|i| {
            let damping = (c(self.dl[i]) + c(self.dq[i]) * nu_r[i].magnitude()) * nu_r[i];
            (tau[i] + c(self.tau_d[i]) - coriolis[i] - damping - g[i]) / c(self.m[i])
        });
        (eta_dot, nu_dot)
    }

    /// (eta_dot, eta_ddot) with eta_ddot = J nu_dot + J_dot nu, J_dot nu being the derivative
    /// of J(eta + s eta_dot) nu at s = 0, taken with a dual number in s.
    fn outputs<T: Scalar>(&self, eta: &[T; 5], nu: &[T; 5], tau: &[T; 5]) -> ([T; 5], [T; 5]) {
        let (eta_dot, nu_dot) = self.rhs(eta, nu, tau);
        let zero = T::constant(0.0);
        let eta_s: [Dual<T>; 5] = std::array::from_fn(|i| Dual::seeded(eta[i], eta_dot[i]));
        let nu_s: [Dual<T>; 5] = std::array::from_fn(|i| Dual::seeded(nu[i], zero));
        let j_dot_nu = Self::j_mul(&eta_s, &nu_s).map(|x| x.d);
        let j_nu_dot = Self::j_mul(eta, &nu_dot);
        (eta_dot, std::array::from_fn(|i| j_nu_dot[i] + j_dot_nu[i]))
    }
}

/// A small deterministic generator (xorshift), as in the other property tests.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn vector(&mut self, lo: f64, hi: f64) -> Vector5 {
        Vector5::from_fn(|_, _| self.uniform(lo, hi))
    }
}

/// A random plant (vehicle scaled by 0.5-2, disturbance on or off, a current or none) and a
/// random point (t, x, tau) of it.
fn random_case(rng: &mut Rng) -> (Plant, f64, PlantState, Vector5) {
    let current = if rng.uniform(0.0, 1.0) < 0.5 {
        [0.0; 3]
    } else {
        [
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
        ]
    };
    let config = PlantConfig {
        vehicle: VehicleParams::default().scaled(rng.uniform(0.5, 2.0)),
        disturbance: Disturbance {
            enabled: rng.uniform(0.0, 1.0) < 0.5,
            scale: rng.uniform(0.5, 1.5),
            phase: rng.uniform(0.0, 12.0),
        },
        current,
        ..Default::default()
    };
    let plant = Plant::new(&config).unwrap();
    let mut eta = rng.vector(-5.0, 5.0);
    eta[3] = rng.uniform(-1.4, 1.4);
    let mut nu = rng.vector(-2.0, 2.0);
    // Some velocities exactly at rest, where |nu| nu has the tangent dl (2 dq |nu| = 0).
    for i in 0..5 {
        if rng.uniform(0.0, 1.0) < 0.1 {
            nu[i] = 0.0;
        }
    }
    let x = PlantState { eta, nu };
    (plant, rng.uniform(0.0, 100.0), x, rng.vector(-200.0, 200.0))
}

/// The unit direction k of (x, tau): k < 10 is a state component, 10..15 an input.
fn direction(k: usize) -> (PlantState, Vector5) {
    let mut dx = [0.0; 10];
    let mut dtau = Vector5::zeros();
    if k < 10 {
        dx[k] = 1.0;
    } else {
        dtau[k - 10] = 1.0;
    }
    let dx = PlantState {
        eta: Vector5::from_fn(|i, _| dx[i]),
        nu: Vector5::from_fn(|i, _| dx[5 + i]),
    };
    (dx, dtau)
}

/// The 35 rows a direction gives: d eta_dot, d nu_dot (of the derivative), then the outputs'
/// d eta, d nu, d eta_dot, d eta_ddot, d tau_d.
type Rows = [f64; 35];

fn rows(d: &PlantState, y: &PlantOutputs) -> Rows {
    let parts = [d.eta, d.nu, y.eta, y.nu, y.eta_dot, y.eta_ddot, y.tau_d];
    std::array::from_fn(|r| parts[r / 5][r % 5])
}

fn same_bits(a: &Vector5, b: &Vector5) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The dual-number reference of the 35 rows in direction (dx, dtau).
fn dual_rows(eqs: &Eqs, x: &PlantState, tau: &Vector5, dx: &PlantState, dtau: &Vector5) -> Rows {
    let seed = |v: &Vector5, d: &Vector5| -> [Dual<f64>; 5] {
        std::array::from_fn(|i| Dual::seeded(v[i], d[i]))
    };
    let (eta, nu, tau) = (seed(&x.eta, &dx.eta), seed(&x.nu, &dx.nu), seed(tau, dtau));
    let (eta_dot, nu_dot) = eqs.rhs(&eta, &nu, &tau);
    let (out_eta_dot, eta_ddot) = eqs.outputs(&eta, &nu, &tau);
    let d = |a: [Dual<f64>; 5]| Vector5::from_fn(|i, _| a[i].d);
    rows(
        &PlantState {
            eta: d(eta_dot),
            nu: d(nu_dot),
        },
        &PlantOutputs {
            eta: dx.eta,
            nu: dx.nu,
            eta_dot: d(out_eta_dot),
            eta_ddot: d(eta_ddot),
            tau_d: Vector5::zeros(),
        },
    )
}

/// Central differences of the model's own derivative and outputs, step h along (dx, dtau).
fn central_rows(
    p: &Plant,
    t: f64,
    x: &PlantState,
    tau: &Vector5,
    dx: &PlantState,
    dtau: &Vector5,
    h: f64,
) -> Rows {
    let at = |s: f64| {
        let xs = PlantState {
            eta: x.eta + dx.eta * s,
            nu: x.nu + dx.nu * s,
        };
        let taus = tau + dtau * s;
        let d = p.derivative(t, &xs, &taus).unwrap();
        rows(&d, &p.outputs(t, &xs, &taus).unwrap().0)
    };
    let (ahead, behind) = (at(h), at(-h));
    std::array::from_fn(|r| (ahead[r] - behind[r]) / (2.0 * h))
}

/// At 1,000 random points, all 15 unit directions: the primal values are those of
/// `derivative` and `outputs` bit for bit; the directional derivatives equal the dual-number
/// re-evaluation to 1e-10 and the central differences to 1e-6, relative to the larger of
/// |reference| and the row's largest Jacobian entry.
///
/// The central differences use h = 1e-5. Their truncation error h^2/6 |f'''| is at most about
/// 1e-8 of the row scale for |theta| <= 1.4: the largest third derivatives, of sin/cos^2 and
/// 1/cos in theta, are about 12/cos^2(theta) < 420 times the first. Their rounding error
/// eps |f| / h is about 1e-8 of it too: |f| is at most a few hundred times the row's largest
/// entry (nu_dot under |tau| <= 200 against 1/m'). So 1e-6 leaves a margin of about 50 over
/// their sum.
#[test]
fn directional_derivatives_match_dual_numbers_and_central_differences() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let h = 1e-5;
    let (mut worst_dual, mut worst_central) = (0.0f64, 0.0f64);
    let (mut with_current, mut with_disturbance, mut compared_central) = (0, 0, 0);
    for point in 0..1000 {
        let (p, t, x, tau) = random_case(&mut rng);
        with_current += p.current.is_some() as usize;
        with_disturbance += p.disturbance.enabled as usize;
        let eqs = Eqs::of(&p, t);
        let (f0, y0) = (
            p.derivative(t, &x, &tau).unwrap(),
            p.outputs(t, &x, &tau).unwrap(),
        );
        let mut analytic = [[0.0; 15]; 35];
        let mut dual = [[0.0; 15]; 35];
        let mut central = [[0.0; 15]; 35];
        for k in 0..15 {
            let (dx, dtau) = direction(k);
            let (f, df) = p.derivative_directional(t, &x, &tau, &dx, &dtau).unwrap();
            let ((y, nu_dot), (dy, d_nu_dot)) =
                p.outputs_directional(t, &x, &tau, &dx, &dtau).unwrap();
            assert!(
                same_bits(&nu_dot, &y0.1) && same_bits(&d_nu_dot, &df.nu),
                "{point}"
            );
            let y0 = &y0.0;
            assert!(
                same_bits(&f.eta, &f0.eta) && same_bits(&f.nu, &f0.nu),
                "{point}"
            );
            let fields = |o: &PlantOutputs| [o.eta, o.nu, o.eta_dot, o.eta_ddot, o.tau_d];
            for (a, b) in fields(&y).iter().zip(fields(y0).iter()) {
                assert!(same_bits(a, b), "point {point}: outputs {a} vs {b}");
            }
            let r = rows(&df, &dy);
            let dr = dual_rows(&eqs, &x, &tau, &dx, &dtau);
            let cr = central_rows(&p, t, &x, &tau, &dx, &dtau, h);
            for row in 0..35 {
                analytic[row][k] = r[row];
                dual[row][k] = dr[row];
                central[row][k] = cr[row];
            }
        }
        // |nu_r| nu_r is not twice differentiable at nu_r = 0, where a central difference
        // is off by dq h / m instead of O(h^2): compared only away from rest.
        let nu_r = match p.current {
            None => x.nu,
            Some(v) => x.nu - Attitude::new(&x.eta).unwrap().current_in_body(&v),
        };
        let smooth = nu_r.iter().all(|v| v.abs() > 1e3 * h);
        compared_central += smooth as usize;
        for row in 0..35 {
            let scale = dual[row].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for k in 0..15 {
                let reference = dual[row][k];
                let denominator = reference.abs().max(scale).max(f64::MIN_POSITIVE);
                let e_dual = (analytic[row][k] - reference).abs() / denominator;
                let e_central = (analytic[row][k] - central[row][k]).abs() / denominator;
                assert!(
                    e_dual <= 1e-10,
                    "point {point}, row {row}, direction {k}: {} vs dual {reference} \
                     (x {x:?}, tau {tau})",
                    analytic[row][k]
                );
                let e_central = if smooth { e_central } else { 0.0 };
                assert!(
                    e_central <= 1e-6,
                    "point {point}, row {row}, direction {k}: {} vs central {}",
                    analytic[row][k],
                    central[row][k]
                );
                worst_dual = worst_dual.max(e_dual);
                worst_central = worst_central.max(e_central);
            }
        }
    }
    assert!(with_current > 300 && with_disturbance > 300 && compared_central > 500);
    println!(
        "worst relative error of the directional derivatives: {worst_dual:e} against dual \
         numbers (1000 points), {worst_central:e} against central differences (h = {h:e}, \
         {compared_central} points away from rest)"
    );
}

/// The dual-number transcription is eqs. 1-2: its primal values equal the model's to
/// rounding (a check of the check).
#[test]
fn the_dual_number_transcription_evaluates_the_model() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        let (p, t, x, tau) = random_case(&mut rng);
        let eqs = Eqs::of(&p, t);
        let arr = |v: &Vector5| -> [f64; 5] { (*v).into() };
        let (eta_dot, nu_dot) = eqs.rhs(&arr(&x.eta), &arr(&x.nu), &arr(&tau));
        let (_, eta_ddot) = eqs.outputs(&arr(&x.eta), &arr(&x.nu), &arr(&tau));
        let f = p.derivative(t, &x, &tau).unwrap();
        let (y, _) = p.outputs(t, &x, &tau).unwrap();
        for (mine, model) in [(eta_dot, f.eta), (nu_dot, f.nu), (eta_ddot, y.eta_ddot)] {
            let mine = Vector5::from(mine);
            let err = (mine - model).abs().max() / model.abs().max().max(1.0);
            assert!(err < 1e-12, "{mine} vs {model}");
            worst = worst.max(err);
        }
    }
    println!("max relative |transcription - model| {worst:e}");
}

/// Each indicator's sign against the check that refuses a Co-Simulation step: just inside
/// the bound, exactly at it and just beyond, for both signs of the component.
#[test]
fn event_indicators_change_sign_where_the_step_is_refused() {
    let p = Plant::new(&PlantConfig {
        nu_max: Vector5::new(10.0, 3.0, 0.7, 2.5, 1e-3),
        ..Default::default()
    })
    .unwrap();
    let inside_at_beyond = |bound: f64| {
        [
            (f64::from_bits(bound.to_bits() - 1), true),
            (bound, true),
            (f64::from_bits(bound.to_bits() + 1), false),
            (0.5 * bound, true),
            (2.0 * bound, false),
        ]
    };
    for (theta, valid) in inside_at_beyond(PITCH_MAX) {
        for sign in [1.0, -1.0] {
            let mut x = PlantState::default();
            x.eta[3] = sign * theta;
            let z = p.event_indicators(&x);
            assert_eq!(z[0] >= 0.0, valid, "theta {}: z_0 = {:e}", x.eta[3], z[0]);
            assert_eq!(check_attitude(&x.eta).is_ok(), valid);
            assert_eq!(z[0] == 0.0, theta == PITCH_MAX);
            assert!(z[1..].iter().all(|z| *z > 0.0));
        }
    }
    for i in 0..5 {
        for (speed, valid) in inside_at_beyond(p.nu_max[i]) {
            for sign in [1.0, -1.0] {
                let mut x = PlantState::default();
                x.nu[i] = sign * speed;
                let z = p.event_indicators(&x);
                assert_eq!(
                    z[1 + i] >= 0.0,
                    valid,
                    "nu[{i}] {}: {:e}",
                    x.nu[i],
                    z[1 + i]
                );
                assert_eq!(p.check_speed(&x.nu).is_ok(), valid);
                assert_eq!(z[1 + i] == 0.0, speed == p.nu_max[i]);
            }
        }
    }
    // A step that ends beyond the speed bound is refused, and the indicator at its end is
    // negative; one ending inside is accepted with every indicator positive.
    let p = Plant::new(&PlantConfig::default()).unwrap();
    let mut x = PlantState::default();
    x.nu[0] = 9.9;
    let push = Vector5::new(1e5, 0.0, 0.0, 0.0, 0.0);
    let err = Stepper::new(p, x).step(0.0, 1e-3, &push).unwrap_err();
    assert!(matches!(err, ModelError::SpeedLimit { axis: 0, .. }));
    // the step's one RK4 sub-step, without the checks at its end
    let end = p.rk4(&p.start(0.0, &x).unwrap(), 1e-3, &x, &push).unwrap();
    assert!(p.event_indicators(&end)[1] < 0.0, "{end:?}");
    let mut s = Stepper::new(p, x);
    s.step(0.0, 1e-3, &Vector5::zeros()).unwrap();
    let x = s.x;
    assert!(p.event_indicators(&x).iter().all(|z| *z > 0.0));
    let mut nan = PlantState::default();
    nan.eta[3] = f64::NAN;
    assert!(p.event_indicators(&nan)[0].is_nan());
}

#[test]
fn the_state_nominals_are_one_in_si_units() {
    let n = Plant::state_nominals();
    assert_eq!(n.eta, Vector5::repeat(1.0));
    assert_eq!(n.nu, Vector5::repeat(1.0));
    assert_eq!(Plant::EVENT_INDICATORS, 6);
}
