//! Allocation of a commanded generalized force to thrusts within their limits, with the roll
//! moment commanded to zero (docs/MODEL.md, "Thrusters", "Allocation" and "Saturation").
//!
//! Within the limits both methods give the weighted pseudo-inverse. Where it violates a limit,
//! direct allocation scales the whole command down in its direction (the LP below, by vertex
//! enumeration) and prioritized allocation meets the components one by one in priority order
//! ([`super::prioritized`]).

use serde::{Deserialize, Serialize};

use super::{AllocationMethod, ConfigMatrix, MAX_THRUSTERS, ThrusterConfig, Vector6, Vector8};
use crate::Vector5;
use crate::error::{ModelError, check_finite};
use nalgebra::SMatrix;

/// Rows of tau that are linearly dependent on the others, or the null space, are decided with
/// this relative tolerance (the layouts' entries are O(0.1..1): their rank is not close).
const RANK_TOL: f64 = 1e-9;
/// A command counts as producible in its direction when B u_p reproduces it to this relative
/// error (exact producible commands give ~1e-16).
const RANGE_TOL: f64 = 1e-9;
/// A vertex is feasible when no thrust exceeds its limit by more than this fraction of the
/// largest limit (rounding of the vertex solve is ~1e-15 of it).
const FEAS_TOL: f64 = 1e-9;
/// A d x d system of active constraints is singular below this relative pivot.
const PIVOT_TOL: f64 = 1e-12;
/// The null space of every selectable layout has at most this dimension (see `Thrusters::new`).
const MAX_NULL: usize = 2;

/// What [`Allocator::allocate`] decides for one command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Allocation {
    /// Thrust commands [N], within [-reverse_max, forward_max]; 0 for failed and unused.
    pub u: [f64; MAX_THRUSTERS],
    /// How much of the command is met. Direct allocation: the fraction alpha with
    /// B u = alpha [X, Y, Z, 0, M, N]. Prioritized: 1 - |tau_cmd - tau|_inf / |tau_cmd|_inf,
    /// clamped to [0, 1] (the same number for a command scaled in its direction); 1 when met.
    pub alpha: f64,
    /// B u, rows X, Y, Z, M, N.
    pub tau: Vector5,
    /// B u, row K (0 up to rounding: the allocation commands no roll).
    pub roll: f64,
}

/// What allocation precomputes from a configuration and the set of thrusters it counts on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Allocator {
    pub(crate) method: AllocationMethod,
    /// The rows of B in priority order (prioritized allocation).
    pub(crate) priority_rows: [usize; 5],
    /// B of the layout (columns of thrusters it does not count on kept: their limits are 0).
    pub(crate) b: ConfigMatrix,
    /// u_p = pinv t: the weighted minimum-norm solution of B_h u = t over the healthy
    /// thrusters, from the independent rows of B (columns of dependent rows are zero).
    pub(crate) pinv: SMatrix<f64, MAX_THRUSTERS, 6>,
    /// A basis of {u : B u = 0, u_k = 0 for failed k} in its first `null_dim` columns.
    pub(crate) null: SMatrix<f64, MAX_THRUSTERS, MAX_NULL>,
    pub(crate) null_dim: usize,
    /// Limits: [-reverse_max, forward_max], [0, 0] for failed and unused thrusters.
    pub(crate) lo: [f64; MAX_THRUSTERS],
    pub(crate) hi: [f64; MAX_THRUSTERS],
}

impl Allocator {
    /// Validates `config` and precomputes the allocation over the thrusters of its layout
    /// that are not `failed` (the set the allocator counts on, which during a detection delay
    /// is not `config.failed`): the weighted pseudo-inverse
    /// u = W^-1 B^T (B W^-1 B^T)^-1 t (Fossen 2021, ch. 11) over those thrusters and the rows
    /// of B that are linearly independent (the five-thruster layout's zero roll row, or rows a
    /// failure makes dependent, drop out), and the null space of the same B.
    pub fn new(
        config: &ThrusterConfig,
        failed: &[bool; MAX_THRUSTERS],
    ) -> Result<Self, ModelError> {
        config.validate()?;
        let n = config.layout.count();
        let b = config.layout.configuration_matrix();
        let healthy = |k: usize| k < n && !failed[k];
        // Scaled coordinates u' = W^1/2 u: then the weighted problem is the plain
        // minimum-norm one for A = B W^-1/2, with failed columns zeroed.
        let sw = Vector8::from_fn(|k, _| {
            if healthy(k) {
                1.0 / config.weights[k].sqrt()
            } else {
                0.0
            }
        });
        let mut a = b;
        for (k, mut col) in a.column_iter_mut().enumerate() {
            col *= sw[k];
        }
        let scale = a.abs().max();

        // Orthonormal basis q of A's row space by Gram-Schmidt (twice: "twice is enough"),
        // keeping the indices of the independent rows.
        let mut q = [Vector8::zeros(); 6];
        let mut rows = [0usize; 6];
        let mut rank = 0;
        for i in 0..6 {
            let mut v: Vector8 = a.row(i).transpose();
            for _ in 0..2 {
                for qj in q.iter().take(rank) {
                    v -= qj * qj.dot(&v);
                }
            }
            let norm = v.norm();
            if norm > RANK_TOL * scale {
                q[rank] = v / norm;
                rows[rank] = i;
                rank += 1;
            }
        }

        // pinv over the independent rows S: u' = A_S^T (A_S A_S^T)^-1 t_S, u = W^-1/2 u'.
        // The Gram matrix is padded to 6 x 6 with the identity so that it is invertible.
        let mut gram = SMatrix::<f64, 6, 6>::identity();
        for r in 0..rank {
            for c in 0..rank {
                gram[(r, c)] = a.row(rows[r]).dot(&a.row(rows[c]));
            }
        }
        let gram_inv = gram.try_inverse().ok_or(ModelError::InvalidParameter {
            name: "weights",
            value: f64::NAN,
        })?;
        let mut pinv = SMatrix::<f64, MAX_THRUSTERS, 6>::zeros();
        for c in 0..rank {
            let mut col = Vector8::zeros();
            for r in 0..rank {
                col += a.row(rows[r]).transpose() * gram_inv[(r, c)];
            }
            pinv.set_column(rows[c], &col.component_mul(&sw));
        }

        // Null space: the healthy unit vectors orthogonalized against the row space and each
        // other. Its dimension is (healthy thrusters) - rank: at most 2 for both layouts (the
        // Heavy's horizontal and vertical groups each have rank 3 with 4 columns, the five
        // thrusters are independent), so the LP below has at most 3 unknowns.
        let mut null = SMatrix::<f64, MAX_THRUSTERS, MAX_NULL>::zeros();
        let mut basis = [Vector8::zeros(); MAX_THRUSTERS];
        let mut null_dim = 0;
        for k in (0..MAX_THRUSTERS).filter(|&k| healthy(k)) {
            let mut v = Vector8::zeros();
            v[k] = 1.0;
            for _ in 0..2 {
                for qj in q.iter().take(rank).chain(basis.iter().take(null_dim)) {
                    v -= qj * qj.dot(&v);
                }
            }
            let norm = v.norm();
            if norm > RANK_TOL.sqrt() {
                if null_dim == MAX_NULL {
                    return Err(ModelError::InvalidParameter {
                        name: "layout",
                        value: (null_dim + 1) as f64,
                    });
                }
                basis[null_dim] = v / norm;
                null.set_column(null_dim, &basis[null_dim].component_mul(&sw));
                null_dim += 1;
            }
        }

        let mut lo = [0.0; MAX_THRUSTERS];
        let mut hi = [0.0; MAX_THRUSTERS];
        for k in (0..MAX_THRUSTERS).filter(|&k| healthy(k)) {
            lo[k] = -config.reverse_max[k];
            hi[k] = config.forward_max[k];
        }
        Ok(Allocator {
            method: config.allocation,
            priority_rows: config.priority_rows(),
            b,
            pinv,
            null,
            null_dim,
            lo,
            hi,
        })
    }

    /// The thrust configuration matrix B (6 x 8, rows X, Y, Z, K, M, N).
    pub fn configuration_matrix(&self) -> &ConfigMatrix {
        &self.b
    }

    /// The limits [lo_k, hi_k] of each thruster ([0, 0] for those it does not count on).
    pub fn limits(&self) -> (&[f64; MAX_THRUSTERS], &[f64; MAX_THRUSTERS]) {
        (&self.lo, &self.hi)
    }

    /// Allocates `tau_cmd` = [X, Y, Z, M, N] with the roll moment K commanded to 0.
    ///
    /// Within the limits this is the weighted pseudo-inverse (B u = [X, Y, Z, 0, M, N] to
    /// rounding), whichever the method. Otherwise:
    ///
    /// - [`AllocationMethod::Direct`] (W. C. Durham, *Constrained control allocation*,
    ///   J. Guidance, Control, and Dynamics 16(4), 1993): the largest alpha in [0, 1] for
    ///   which some u within the limits gives B u = alpha [X, Y, Z, 0, M, N], so the direction
    ///   of the command is kept and only its size is cut. Writing u = a u_p + N z (u_p the
    ///   pseudo-inverse of the normalized command, N the null-space basis), that is the LP
    ///   max a subject to lo <= a u_p + N z <= hi, a <= |tau|; its optimum is a vertex, and
    ///   with at most 3 unknowns (a, z) every vertex is enumerated (docs/MODEL.md,
    ///   "Thrusters"). A command the healthy thrusters cannot produce in its direction at all
    ///   gets alpha = 0.
    /// - [`AllocationMethod::Prioritized`]: the roll moment held at 0, then each component in
    ///   priority order as close to its command as the limits allow without moving an earlier
    ///   one ([`super::prioritized`]).
    pub fn allocate(&self, tau_cmd: &Vector5) -> Result<Allocation, ModelError> {
        check_finite(tau_cmd, "tau_cmd")?;
        let t6 = Vector6::new(
            tau_cmd[0], tau_cmd[1], tau_cmd[2], 0.0, tau_cmd[3], tau_cmd[4],
        );
        let s = t6.amax();
        if s == 0.0 {
            return Ok(self.allocation(Vector8::zeros(), 1.0));
        }
        // Normalized, so that no product below overflows for any finite command.
        let t_hat = t6 / s;
        let up = self.pinv * t_hat;
        let in_range = (self.b * up - t_hat).amax() <= RANGE_TOL;
        if in_range {
            let direct = self.pinv * t6;
            if direct
                .iter()
                .enumerate()
                .all(|(k, &x)| self.lo[k] <= x && x <= self.hi[k])
            {
                return Ok(self.allocation(direct, 1.0));
            }
        }
        Ok(match self.method {
            AllocationMethod::Direct if !in_range => self.allocation(Vector8::zeros(), 0.0),
            AllocationMethod::Direct => {
                let (a, u) = self.max_scaling(&up, s);
                self.allocation(u, (a / s).min(1.0))
            }
            AllocationMethod::Prioritized => {
                let u = self.prioritized(&t6);
                let mut a = self.allocation(u, 1.0);
                let short = (a.tau - tau_cmd).amax() / s;
                a.alpha = (1.0 - short).clamp(0.0, 1.0);
                a
            }
        })
    }

    pub(crate) fn allocation(&self, u: Vector8, alpha: f64) -> Allocation {
        let w = self.b * u;
        Allocation {
            u: u.into(),
            alpha,
            tau: Vector5::new(w[0], w[1], w[2], w[4], w[5]),
            roll: w[3],
        }
    }

    /// The LP of [`Thrusters::allocate`] by vertex enumeration: every set of d = 1 + null_dim
    /// active constraints (u_k at a limit, or a = s) is solved, and the feasible solution
    /// with the largest a is kept (at most 17 choose 3 = 680 sets; about 7 us on a 2020s
    /// x86-64 core for the Heavy, 0.4 us for five thrusters). Returns (a, u) with u clamped into the limits (it is
    /// inside them up to rounding). (0, 0) is always feasible, and the optimum of a bounded
    /// LP with a > 0 is a vertex at which a >= 0 is not active, so that bound is not listed.
    fn max_scaling(&self, up: &Vector8, s: f64) -> (f64, Vector8) {
        let d = 1 + self.null_dim;
        // Constraint rows c . (a, z) = rhs: two per healthy thruster, and a = s.
        let mut coef = [[0.0; 3]; 2 * MAX_THRUSTERS + 1];
        let mut rhs = [0.0; 2 * MAX_THRUSTERS + 1];
        let mut m = 0;
        let mut limit = 0.0f64;
        for k in (0..MAX_THRUSTERS).filter(|&k| self.hi[k] > self.lo[k]) {
            let mut c = [up[k], 0.0, 0.0];
            for j in 0..self.null_dim {
                c[1 + j] = self.null[(k, j)];
            }
            for bound in [self.hi[k], self.lo[k]] {
                coef[m] = c;
                rhs[m] = bound;
                m += 1;
            }
            limit = limit.max(self.hi[k]).max(-self.lo[k]);
        }
        coef[m] = [1.0, 0.0, 0.0];
        rhs[m] = s;
        m += 1;
        let tol = FEAS_TOL * limit;

        let thrusts = |x: &[f64; 3]| {
            let mut u = up * x[0];
            for j in 0..self.null_dim {
                u += self.null.column(j) * x[1 + j];
            }
            u
        };
        let feasible = |x: &[f64; 3]| {
            let u = thrusts(x);
            (0..MAX_THRUSTERS).all(|k| self.lo[k] - tol <= u[k] && u[k] <= self.hi[k] + tol)
        };
        let a_max = s * (1.0 + 1e-12);
        // A feasible start: z = 0, the pseudo-inverse solution scaled into the limits. Only
        // vertices above it are checked for feasibility.
        let mut a0 = s;
        for k in 0..MAX_THRUSTERS {
            if up[k] > 0.0 {
                a0 = a0.min(self.hi[k] / up[k]);
            } else if up[k] < 0.0 {
                a0 = a0.min(self.lo[k] / up[k]);
            }
        }
        let mut best = (a0, [a0, 0.0, 0.0]);
        if d == 3 {
            // Cramer's rule with the cross product of the pair (j, k) shared by all i: a
            // first (a few flops), the whole vertex only when a improves on the best.
            let amax3 = |r: &[f64; 3]| r[0].abs().max(r[1].abs()).max(r[2].abs());
            for k in 2..m {
                for j in 1..k {
                    let (rj, rk) = (&coef[j], &coef[k]);
                    let cjk = cross(rj, rk);
                    let scale_jk = amax3(rj) * amax3(rk);
                    for i in 0..j {
                        let ri = &coef[i];
                        let det = ri[0] * cjk[0] + ri[1] * cjk[1] + ri[2] * cjk[2];
                        if det.abs() <= PIVOT_TOL * scale_jk * amax3(ri) {
                            continue;
                        }
                        let cki0 = rk[1] * ri[2] - rk[2] * ri[1];
                        let cij0 = ri[1] * rj[2] - ri[2] * rj[1];
                        let a = (rhs[i] * cjk[0] + rhs[j] * cki0 + rhs[k] * cij0) / det;
                        if a > best.0 && a <= a_max {
                            let (cki, cij) = (cross(rk, ri), cross(ri, rj));
                            let x: [f64; 3] = std::array::from_fn(|c| {
                                (rhs[i] * cjk[c] + rhs[j] * cki[c] + rhs[k] * cij[c]) / det
                            });
                            if feasible(&x) {
                                best = (x[0].min(s), x);
                            }
                        }
                    }
                }
            }
        } else {
            // d <= 2: at most 17 choose 2 small systems. m >= d always (a = s is a row).
            let mut idx = [0, 1, 2];
            loop {
                if let Some(x) = solve(&coef, &rhs, &idx[..d])
                    && x[0] > best.0
                    && x[0] <= a_max
                    && feasible(&x)
                {
                    best = (x[0].min(s), x);
                }
                if !next_combination(&mut idx[..d], m) {
                    break;
                }
            }
        }
        let u = thrusts(&best.1);
        let u = Vector8::from_fn(|k, _| u[k].clamp(self.lo[k], self.hi[k]));
        (best.0, u)
    }
}

/// r x s.
fn cross(r: &[f64; 3], s: &[f64; 3]) -> [f64; 3] {
    [
        r[1] * s[2] - r[2] * s[1],
        r[2] * s[0] - r[0] * s[2],
        r[0] * s[1] - r[1] * s[0],
    ]
}

/// Solves the square system of the constraint rows `idx` by Gaussian elimination with partial
/// pivoting; `None` when it is singular (relative pivot below `PIVOT_TOL`).
fn solve(coef: &[[f64; 3]], rhs: &[f64], idx: &[usize]) -> Option<[f64; 3]> {
    let d = idx.len();
    let mut m = [[0.0; 4]; 3];
    let mut scale = 0.0f64;
    for (r, &i) in idx.iter().enumerate() {
        for c in 0..d {
            m[r][c] = coef[i][c];
            scale = scale.max(coef[i][c].abs());
        }
        m[r][3] = rhs[i];
    }
    for col in 0..d {
        let p = (col..d).max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))?;
        if m[p][col].abs() <= PIVOT_TOL * scale {
            return None;
        }
        m.swap(col, p);
        let pivot = m[col];
        for row in m.iter_mut().take(d).skip(col + 1) {
            let f = row[col] / pivot[col];
            for (x, p) in row.iter_mut().zip(pivot.iter()).skip(col) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0.0; 3];
    for r in (0..d).rev() {
        let mut acc = m[r][3];
        for c in r + 1..d {
            acc -= m[r][c] * x[c];
        }
        x[r] = acc / m[r][r];
    }
    Some(x)
}

/// The next d-subset of 0..m in lexicographic order (`idx` increasing); false after the last.
fn next_combination(idx: &mut [usize], m: usize) -> bool {
    let d = idx.len();
    for i in (0..d).rev() {
        if idx[i] < m - d + i {
            idx[i] += 1;
            for j in i + 1..d {
                idx[j] = idx[j - 1] + 1;
            }
            return true;
        }
    }
    false
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::thrusters::{T200_FORWARD_MAX, T200_REVERSE_MAX, ThrusterLayout};

    /// A small deterministic generator (xorshift64), so the tests need no extra crate.
    pub(crate) struct Rng(pub(crate) u64);
    impl Rng {
        pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
        /// A command with forces in +-f [N] and moments in +-m [N m].
        pub(crate) fn command(&mut self, f: f64, m: f64) -> Vector5 {
            Vector5::new(
                self.uniform(-f, f),
                self.uniform(-f, f),
                self.uniform(-f, f),
                self.uniform(-m, m),
                self.uniform(-m, m),
            )
        }
    }

    /// Direct allocation on `layout` (the tests of this module are those of the LP of
    /// direct allocation and of the pseudo-inverse both methods share).
    pub(crate) fn direct_config(layout: ThrusterLayout) -> ThrusterConfig {
        ThrusterConfig {
            allocation: AllocationMethod::Direct,
            ..ThrusterConfig::with_layout(layout)
        }
    }

    fn thrusters(layout: ThrusterLayout) -> Allocator {
        let c = direct_config(layout);
        Allocator::new(&c, &c.failed).unwrap()
    }

    fn with_failed(layout: ThrusterLayout, k: usize) -> Allocator {
        let mut c = direct_config(layout);
        c.failed[k] = true;
        Allocator::new(&c, &c.failed).unwrap()
    }

    pub(crate) const LAYOUTS: [ThrusterLayout; 2] =
        [ThrusterLayout::BlueRov2Heavy, ThrusterLayout::FiveThrusters];

    #[test]
    fn the_null_space_has_the_layouts_dimension() {
        for layout in LAYOUTS {
            let t = thrusters(layout);
            assert_eq!(
                t.null_dim,
                layout.count() - if layout.count() == 8 { 6 } else { 5 }
            );
            // The null-space basis is one.
            assert!((t.b * t.null).amax() < 1e-14);
        }
    }

    #[test]
    fn within_the_limits_the_command_is_met_exactly() {
        let mut rng = Rng(0x5eed_1234_abcd_0001);
        let mut worst = 0.0f64;
        for layout in LAYOUTS {
            let t = thrusters(layout);
            for _ in 0..10_000 {
                let cmd = rng.command(20.0, 3.0);
                let a = t.allocate(&cmd).unwrap();
                assert_eq!(a.alpha, 1.0, "{layout:?} {cmd}");
                let err = (a.tau - cmd).amax();
                assert!(err <= 1e-12, "{layout:?}: tau - cmd = {err:e}");
                assert!(a.roll.abs() <= 1e-12, "{layout:?}: roll {}", a.roll);
                worst = worst.max(err).max(a.roll.abs());
            }
        }
        println!("largest |tau - cmd|, |roll|: {worst:e}");
    }

    #[test]
    fn pseudo_inverse_is_the_weighted_formula() {
        // u = W^-1 B^T (B W^-1 B^T)^-1 t (Fossen 2021, ch. 11), for the Heavy's full-rank B.
        let c = ThrusterConfig {
            weights: [1.0, 2.0, 0.5, 1.5, 3.0, 1.0, 0.7, 1.2],
            ..direct_config(ThrusterLayout::BlueRov2Heavy)
        };
        let t = Allocator::new(&c, &c.failed).unwrap();
        let w_inv = nalgebra::SMatrix::<f64, 8, 8>::from_diagonal(&Vector8::from_fn(|k, _| {
            1.0 / c.weights[k]
        }));
        let b = t.b;
        let formula = w_inv * b.transpose() * (b * w_inv * b.transpose()).try_inverse().unwrap();
        assert!((formula - t.pinv).amax() < 1e-12, "{}", formula - t.pinv);
        let mut rng = Rng(77);
        for _ in 0..1000 {
            let cmd = rng.command(20.0, 3.0);
            let a = t.allocate(&cmd).unwrap();
            let t6 = Vector6::new(cmd[0], cmd[1], cmd[2], 0.0, cmd[3], cmd[4]);
            let expected = formula * t6;
            assert!((Vector8::from(a.u) - expected).amax() < 1e-12);
        }
    }

    /// Whether some z gives lo <= a up + N z <= hi: Fourier-Motzkin elimination of z (an
    /// exact test that shares nothing with the vertex enumeration).
    fn feasible(t: &Allocator, up: &Vector8, a: f64) -> bool {
        let mut rows: Vec<(Vec<f64>, f64)> = Vec::new(); // c . z <= rhs
        for k in 0..MAX_THRUSTERS {
            let c: Vec<f64> = (0..t.null_dim).map(|j| t.null[(k, j)]).collect();
            rows.push((c.clone(), t.hi[k] - a * up[k]));
            rows.push((c.iter().map(|x| -x).collect(), a * up[k] - t.lo[k]));
        }
        for v in (0..t.null_dim).rev() {
            let (mut pos, mut neg, mut rest) = (vec![], vec![], vec![]);
            for (c, r) in rows {
                let scale = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                if c[v].abs() <= 1e-13 * scale.max(1e-300) || c[v] == 0.0 {
                    rest.push((c[..v].to_vec(), r));
                } else if c[v] > 0.0 {
                    pos.push((c, r));
                } else {
                    neg.push((c, r));
                }
            }
            for (cp, rp) in &pos {
                for (cn, rn) in &neg {
                    let (fp, fn_) = (1.0 / cp[v], -1.0 / cn[v]);
                    let c = (0..v).map(|i| cp[i] * fp + cn[i] * fn_).collect();
                    rest.push((c, rp * fp + rn * fn_));
                }
            }
            rows = rest;
        }
        let tol = 1e-12 * T200_FORWARD_MAX;
        rows.iter().all(|(_, r)| *r >= -tol)
    }

    /// alpha* by bisection on the exact feasibility test.
    fn brute_force_alpha(t: &Allocator, cmd: &Vector5) -> f64 {
        let t6 = Vector6::new(cmd[0], cmd[1], cmd[2], 0.0, cmd[3], cmd[4]);
        let s = t6.amax();
        let up = t.pinv * (t6 / s);
        if (t.b * up - t6 / s).amax() > 1e-9 {
            return 0.0;
        }
        let (mut lo, mut hi) = (0.0, s);
        if feasible(t, &up, s) {
            return 1.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if feasible(t, &up, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo / s
    }

    /// The largest a for a given z (a 1-D problem in closed form), for a random search.
    fn alpha_for_z(t: &Allocator, up: &Vector8, s: f64, z: &[f64]) -> f64 {
        let (mut a_lo, mut a_hi) = (0.0f64, s);
        for k in 0..MAX_THRUSTERS {
            let nz: f64 = (0..t.null_dim).map(|j| t.null[(k, j)] * z[j]).sum();
            let (lo, hi) = (t.lo[k] - nz, t.hi[k] - nz);
            if up[k] > 0.0 {
                a_hi = a_hi.min(hi / up[k]);
                a_lo = a_lo.max(lo / up[k]);
            } else if up[k] < 0.0 {
                a_hi = a_hi.min(lo / up[k]);
                a_lo = a_lo.max(hi / up[k]);
            } else if lo > 0.0 || hi < 0.0 {
                return -1.0;
            }
        }
        if a_lo <= a_hi { a_hi / s } else { -1.0 }
    }

    fn check_saturated(t: &Allocator, rng: &mut Rng, n: usize, f: f64, m: f64) -> (usize, f64) {
        let mut saturated = 0;
        let mut worst = 0.0f64;
        for _ in 0..n {
            let cmd = rng.command(f, m);
            let a = t.allocate(&cmd).unwrap();
            for k in 0..MAX_THRUSTERS {
                assert!(a.u[k] <= t.hi[k], "u[{k}] = {} above {}", a.u[k], t.hi[k]);
                assert!(a.u[k] >= t.lo[k], "u[{k}] = {} below {}", a.u[k], t.lo[k]);
            }
            let scale = cmd.amax();
            let err = (a.tau - cmd * a.alpha).amax() / scale;
            assert!(err < 1e-9, "B u - alpha cmd = {err:e}");
            assert!(a.roll.abs() < 1e-9 * scale, "roll {}", a.roll);
            let exact = brute_force_alpha(t, &cmd);
            assert!(
                (a.alpha - exact).abs() < 1e-9,
                "alpha {} vs {exact}",
                a.alpha
            );
            worst = worst.max((a.alpha - exact).abs());
            // No random null-space point does better than the LP.
            let t6 = Vector6::new(cmd[0], cmd[1], cmd[2], 0.0, cmd[3], cmd[4]);
            let s = t6.amax();
            let up = t.pinv * (t6 / s);
            let producible = (t.b * up - t6 / s).amax() <= 1e-9;
            for _ in 0..if producible { 50 } else { 0 } {
                let z = [rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0)];
                assert!(alpha_for_z(t, &up, s, &z) <= a.alpha + 1e-12);
            }
            if a.alpha < 1.0 {
                saturated += 1;
            }
        }
        (saturated, worst)
    }

    #[test]
    fn at_the_limits_alpha_is_the_lp_optimum() {
        let mut rng = Rng(0xdead_beef_0042);
        for layout in LAYOUTS {
            let t = thrusters(layout);
            let (sat, worst) = check_saturated(&t, &mut rng, 1000, 400.0, 40.0);
            println!("{layout:?}: {sat}/1000 saturated, |alpha - brute force| <= {worst:e}");
            assert!(sat > 900, "{sat}");
            // Commands near the limits: the case where null-space use matters most.
            let (sat, worst) = check_saturated(&t, &mut rng, 1000, 100.0, 12.0);
            println!("{layout:?}: {sat}/1000 saturated, |alpha - brute force| <= {worst:e}");
            assert!(sat > 100 && sat < 1000, "{sat}");
        }
        // With a failed thruster (null space of dimension 1 for the Heavy, 0 for five).
        for layout in LAYOUTS {
            for k in 0..layout.count() {
                let t = with_failed(layout, k);
                check_saturated(&t, &mut rng, 100, 80.0, 10.0);
            }
        }
    }

    #[test]
    fn lp_uses_the_null_space_before_cutting_the_command() {
        // A pure surge force beyond what the pseudo-inverse gives within the limits, but not
        // beyond what the Heavy can produce: alpha = 1 through the null space. Four vectored
        // thrusters: X = (T3 + T4 - T1 - T2) / sqrt 2; the pseudo-inverse shares it equally,
        // so its limit is the reverse one, 4 * 39.91 / sqrt 2 = 112.9 N, while sharing
        // unequally reaches (2 * 51.48 + 2 * 39.91) / sqrt 2 = 129.2 N.
        let t = thrusters(ThrusterLayout::BlueRov2Heavy);
        let cmd = Vector5::new(120.0, 0.0, 0.0, 0.0, 0.0);
        let direct = t.pinv * Vector6::new(120.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!(direct.iter().any(|&x| x < -T200_REVERSE_MAX), "{direct}");
        let a = t.allocate(&cmd).unwrap();
        assert_eq!(a.alpha, 1.0);
        assert!((a.tau - cmd).amax() < 1e-9, "{}", a.tau);
        let a = t
            .allocate(&Vector5::new(200.0, 0.0, 0.0, 0.0, 0.0))
            .unwrap();
        let x_max = (2.0 * T200_FORWARD_MAX + 2.0 * T200_REVERSE_MAX) / 2f64.sqrt();
        assert!(
            (a.alpha * 200.0 - x_max).abs() < 1e-9,
            "{}",
            a.alpha * 200.0
        );
    }

    #[test]
    fn a_failed_thruster_produces_nothing() {
        let mut rng = Rng(99);
        for k in 0..8 {
            let t = with_failed(ThrusterLayout::BlueRov2Heavy, k);
            for _ in 0..500 {
                // Small commands: the remaining seven still produce them exactly.
                let cmd = rng.command(5.0, 0.5);
                let a = t.allocate(&cmd).unwrap();
                assert_eq!(a.u[k], 0.0);
                assert_eq!(a.alpha, 1.0, "T{} failed: {cmd}", k + 1);
                assert!((a.tau - cmd).amax() < 1e-12);
                assert!(a.roll.abs() < 1e-12);
            }
            // Large ones they cannot.
            let a = t
                .allocate(&Vector5::new(100.0, 100.0, 100.0, 10.0, 10.0))
                .unwrap();
            assert_eq!(a.u[k], 0.0);
            assert!(a.alpha < 1.0);
        }
        // All failed: nothing, and no error.
        let c = ThrusterConfig {
            failed: [true; 8],
            ..direct_config(ThrusterLayout::BlueRov2Heavy)
        };
        let a = Allocator::new(&c, &c.failed)
            .unwrap()
            .allocate(&Vector5::repeat(1.0))
            .unwrap();
        assert_eq!((a.alpha, a.u), (0.0, [0.0; 8]));
        // Five thrusters: without the sway thruster no command with sway can be produced in
        // its direction (alpha = 0), every other one still can.
        let t = with_failed(ThrusterLayout::FiveThrusters, 2);
        let a = t.allocate(&Vector5::new(5.0, 1.0, 5.0, 1.0, 1.0)).unwrap();
        assert_eq!((a.alpha, a.u), (0.0, [0.0; 8]));
        let cmd = Vector5::new(5.0, 0.0, 5.0, 1.0, 1.0);
        let a = t.allocate(&cmd).unwrap();
        assert_eq!((a.alpha, a.u[2]), (1.0, 0.0));
        assert!((a.tau - cmd).amax() < 1e-12);
    }
}
