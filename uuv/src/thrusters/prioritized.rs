//! Prioritized allocation (docs/MODEL.md, "Thrusters", "Prioritized allocation"): where the
//! limits bind, the roll moment is held at 0 and the commanded components are met one by one
//! in priority order, each as closely as the limits allow without moving an earlier one.
//!
//! With u_k = p_k - n_k (0 <= p_k <= hi_k, 0 <= n_k <= -lo_k) and deviations d+_i, d-_i >= 0
//! per row i of B (X, Y, Z, K, M, N), the thrusts and the command t are tied by
//!
//! ```text
//! B (p - n) + d+ - d- = t,       d+_K = d-_K = 0 (no roll),
//! ```
//!
//! and level l of the priority order minimizes |t_i - B_i u| = d+_i + d-_i of its row i over
//! the solutions that keep every earlier level at its minimum: a lexicographic (preemptive)
//! goal program, T. A. Johansen and T. I. Fossen, *Control allocation - A survey*,
//! Automatica 49(5), 2013, section 2.3, solved exactly by the bounded-variable simplex method
//! with the lexicographic rule of preemptive goal programming: level l may only use columns
//! whose reduced cost is zero for every earlier level, which keeps those levels at their
//! optimum. The start u = 0, d = |t| is a basic feasible solution, so no phase 1 is needed.
//! Bland's smallest-index rule for the entering and the leaving variable makes the method
//! terminate on degenerate vertices. Fixed-size arrays: nothing is allocated.

use super::allocation::Allocator;
use super::{MAX_THRUSTERS, ROLL_ROW, Vector6, Vector8};

/// Rows of the tableau: the rows of B.
const ROWS: usize = 6;
/// The first deviation column: columns 2k and 2k + 1 are p_k and n_k, then 2i and 2i + 1
/// after `DEV` are d+_i and d-_i.
const DEV: usize = 2 * MAX_THRUSTERS;
const COLS: usize = DEV + 2 * ROWS;
/// A reduced cost or a pivot element at or below this is zero: the tableau's entries are
/// sums and ratios of B's entries (0.06 to 1 in magnitude) and +-1.
const TOL: f64 = 1e-9;
/// Pivots per level. Bland's rule terminates in far fewer; the bound only stops a cycle that
/// rounding could make, after which the current vertex (feasible, within the limits) is kept.
const MAX_PIVOTS: usize = 64;

/// The simplex tableau B_basis^-1 [A | t] with the values of all variables.
struct Tableau {
    a: [[f64; COLS]; ROWS],
    x: [f64; COLS],
    ub: [f64; COLS],
    basis: [usize; ROWS],
    basic: [bool; COLS],
}

impl Tableau {
    /// u = 0 and the deviations d = |t| basic: feasible for any t.
    fn new(alloc: &Allocator, t: &Vector6) -> Self {
        let mut a = [[0.0; COLS]; ROWS];
        let mut x = [0.0; COLS];
        let mut ub = [f64::INFINITY; COLS];
        let mut basis = [0; ROWS];
        let mut basic = [false; COLS];
        for k in 0..MAX_THRUSTERS {
            ub[2 * k] = alloc.hi[k];
            ub[2 * k + 1] = -alloc.lo[k];
        }
        ub[DEV + 2 * ROLL_ROW] = 0.0;
        ub[DEV + 2 * ROLL_ROW + 1] = 0.0;
        for (i, row) in a.iter_mut().enumerate() {
            // Row i of [A | t] times the sign of the basic deviation's column (+1 or -1).
            let sign = if t[i] >= 0.0 { 1.0 } else { -1.0 };
            for k in 0..MAX_THRUSTERS {
                row[2 * k] = sign * alloc.b[(i, k)];
                row[2 * k + 1] = -sign * alloc.b[(i, k)];
            }
            row[DEV + 2 * i] = sign;
            row[DEV + 2 * i + 1] = -sign;
            let j = if t[i] >= 0.0 {
                DEV + 2 * i
            } else {
                DEV + 2 * i + 1
            };
            basis[i] = j;
            basic[j] = true;
            x[j] = t[i].abs();
        }
        Tableau {
            a,
            x,
            ub,
            basis,
            basic,
        }
    }

    /// The tableau row in which a deviation of row `r` is basic, if one is.
    fn objective_row(&self, r: usize) -> Option<usize> {
        (0..ROWS).find(|&i| self.basis[i] == DEV + 2 * r || self.basis[i] == DEV + 2 * r + 1)
    }

    /// The reduced cost of column j for the objective d+_r + d-_r whose basic deviation is in
    /// tableau row `obj` (c_j - c_B B^-1 A_j).
    fn reduced_cost(&self, r: usize, obj: Option<usize>, j: usize) -> f64 {
        let c = if j == DEV + 2 * r || j == DEV + 2 * r + 1 {
            1.0
        } else {
            0.0
        };
        match obj {
            Some(i) => c - self.a[i][j],
            None => c,
        }
    }

    /// Minimizes the deviation of row `rows[level]` keeping the levels before it at their
    /// optimum. Returns whether it ended at an optimum (not at the pivot bound).
    fn minimize(&mut self, rows: &[usize; 5], level: usize) -> bool {
        for _ in 0..MAX_PIVOTS {
            let mut obj = [None; 5];
            for (l, o) in obj.iter_mut().enumerate().take(level + 1) {
                *o = self.objective_row(rows[l]);
            }
            // Bland: the smallest improving column that every earlier level allows.
            let entering = (0..COLS).find_map(|j| {
                if self.basic[j] || self.ub[j] <= 0.0 {
                    return None;
                }
                let d = self.reduced_cost(rows[level], obj[level], j);
                let dir = if self.x[j] <= 0.0 && d < -TOL {
                    1.0
                } else if self.x[j] >= self.ub[j] && d > TOL {
                    -1.0
                } else {
                    return None;
                };
                (0..level)
                    .all(|l| self.reduced_cost(rows[l], obj[l], j).abs() <= TOL)
                    .then_some((j, dir))
            });
            let Some((j, dir)) = entering else {
                return true;
            };
            self.move_along(j, dir);
        }
        false
    }

    /// Moves nonbasic column j (up for dir = 1, down for -1) as far as the bounds allow:
    /// either it reaches its other bound, or the first blocking basic variable (smallest
    /// index among ties, Bland) leaves the basis.
    fn move_along(&mut self, j: usize, dir: f64) {
        let mut theta = self.ub[j];
        let mut leaving: Option<(usize, f64)> = None;
        for i in 0..ROWS {
            let rate = -dir * self.a[i][j];
            let bi = self.basis[i];
            let limit = if rate > TOL {
                (self.ub[bi] - self.x[bi]) / rate
            } else if rate < -TOL {
                self.x[bi] / -rate
            } else {
                continue;
            };
            let limit = limit.max(0.0);
            let better = match leaving {
                _ if limit < theta => true,
                Some((p, _)) if limit == theta => bi < self.basis[p],
                None if limit == theta => true,
                _ => false,
            };
            if better {
                theta = limit;
                leaving = Some((i, rate));
            }
        }
        if !theta.is_finite() {
            // Cannot happen: an improving column lowers a deviation, which is >= 0, so some
            // bound blocks. Rounding aside, leave the vertex as it is.
            return;
        }
        for i in 0..ROWS {
            let bi = self.basis[i];
            self.x[bi] -= dir * self.a[i][j] * theta;
        }
        match leaving {
            None => {
                // j reaches its other bound; the basis stays.
                self.x[j] = if dir > 0.0 { self.ub[j] } else { 0.0 };
            }
            Some((p, rate)) => {
                self.x[j] += dir * theta;
                let out = self.basis[p];
                self.x[out] = if rate > 0.0 { self.ub[out] } else { 0.0 };
                self.pivot(p, j);
            }
        }
    }

    /// Column j enters the basis in row p.
    fn pivot(&mut self, p: usize, j: usize) {
        let inv = 1.0 / self.a[p][j];
        for v in self.a[p].iter_mut() {
            *v *= inv;
        }
        let pivot_row = self.a[p];
        for (i, row) in self.a.iter_mut().enumerate() {
            let f = row[j];
            if i != p && f != 0.0 {
                for (v, pv) in row.iter_mut().zip(pivot_row.iter()) {
                    *v -= f * pv;
                }
            }
        }
        self.basic[self.basis[p]] = false;
        self.basis[p] = j;
        self.basic[j] = true;
    }
}

impl Allocator {
    /// The thrusts of prioritized allocation for t = [X, Y, Z, 0, M, N] (any finite t),
    /// within the limits (clamped from at most rounding).
    pub(crate) fn prioritized(&self, t6: &Vector6) -> Vector8 {
        self.lexicographic(t6, &self.priority_rows)
    }

    /// Thrusts within the limits with roll 0 that bring row `rows[0]` of B u as close to t
    /// as possible, then `rows[1]` without moving `rows[0]`, and so on (any finite t; the
    /// five rows are those of X, Y, Z, M, N in some order).
    pub(crate) fn lexicographic(&self, t6: &Vector6, rows: &[usize; 5]) -> Vector8 {
        // Each component is first clamped to twice the largest magnitude any thrusts within
        // the limits can give it: that changes no nearest attainable value, and keeps every
        // number in the tableau of the order of the limits, however large the command.
        let t = Vector6::from_fn(|i, _| {
            let reach: f64 = (0..MAX_THRUSTERS)
                .map(|k| self.b[(i, k)].abs() * self.hi[k].max(-self.lo[k]))
                .sum();
            t6[i].clamp(-2.0 * reach, 2.0 * reach)
        });
        let mut tab = Tableau::new(self, &t);
        for level in 0..5 {
            if !tab.minimize(rows, level) {
                break;
            }
        }
        Vector8::from_fn(|k, _| (tab.x[2 * k] - tab.x[2 * k + 1]).clamp(self.lo[k], self.hi[k]))
    }

    /// B u of [`Allocator::lexicographic`]'s thrusts: the force it reaches, rows X, Y, Z, K,
    /// M, N.
    pub(crate) fn lexicographic_force(&self, t6: &Vector6, rows: &[usize; 5]) -> Vector6 {
        self.b * self.lexicographic(t6, rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vector5;
    use crate::thrusters::allocation::tests::{LAYOUTS, Rng};
    use crate::thrusters::{ThrusterConfig, ThrusterLayout};
    use nalgebra::{DMatrix, DVector};

    /// The smallest and largest value of `obj . u` over {lo <= u <= hi, rows . u = values} by
    /// enumerating the vertices in u-space: every choice of basic thrusters (as many as the
    /// equalities' rank), every bound pattern of the others. Shares nothing with the simplex.
    fn range_by_vertices(
        alloc: &Allocator,
        rows: &[usize],
        values: &[f64],
        obj: usize,
    ) -> (f64, f64) {
        let free: Vec<usize> = (0..MAX_THRUSTERS)
            .filter(|&k| alloc.hi[k] > alloc.lo[k])
            .collect();
        let n = free.len();
        // The independent equalities (Gram-Schmidt on the rows restricted to `free`).
        let mut eq: Vec<(Vec<f64>, f64)> = Vec::new();
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for (&r, &v) in rows.iter().zip(values) {
            let row: Vec<f64> = free.iter().map(|&k| alloc.b[(r, k)]).collect();
            let mut w = row.clone();
            for q in &basis {
                let d: f64 = w.iter().zip(q).map(|(a, b)| a * b).sum();
                w.iter_mut().zip(q).for_each(|(a, b)| *a -= d * b);
            }
            let norm = w.iter().map(|a| a * a).sum::<f64>().sqrt();
            if norm > 1e-9 {
                basis.push(w.iter().map(|a| a / norm).collect());
                eq.push((row, v));
            }
        }
        let m = eq.len();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let scale = free
            .iter()
            .map(|&k| alloc.hi[k].max(-alloc.lo[k]))
            .fold(0.0, f64::max);
        for set in 0u32..(1 << n) {
            if set.count_ones() as usize != m {
                continue;
            }
            let basic: Vec<usize> = (0..n).filter(|&i| set & (1 << i) != 0).collect();
            let nonbasic: Vec<usize> = (0..n).filter(|&i| set & (1 << i) == 0).collect();
            let a = DMatrix::from_fn(m, m, |r, c| eq[r].0[basic[c]]);
            let lu = a.clone().lu();
            if m > 0 && a.determinant().abs() < 1e-12 {
                continue;
            }
            for pattern in 0u32..(1 << nonbasic.len()) {
                let mut u = vec![0.0; n];
                for (bit, &i) in nonbasic.iter().enumerate() {
                    let k = free[i];
                    u[i] = if pattern & (1 << bit) != 0 {
                        alloc.hi[k]
                    } else {
                        alloc.lo[k]
                    };
                }
                if m > 0 {
                    let rhs = DVector::from_fn(m, |r, _| {
                        eq[r].1 - nonbasic.iter().map(|&i| eq[r].0[i] * u[i]).sum::<f64>()
                    });
                    let Some(x) = lu.solve(&rhs) else { continue };
                    for (c, &i) in basic.iter().enumerate() {
                        u[i] = x[c];
                    }
                }
                let inside = (0..n).all(|i| {
                    let k = free[i];
                    alloc.lo[k] - 1e-9 * scale <= u[i] && u[i] <= alloc.hi[k] + 1e-9 * scale
                });
                if inside {
                    let v: f64 = (0..n).map(|i| alloc.b[(obj, free[i])] * u[i]).sum();
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        (lo, hi)
    }

    /// The prioritized allocation's achieved values level by level, by vertex enumeration:
    /// roll 0, then each row clamped into its attainable range given the earlier ones.
    fn lexicographic_by_vertices(alloc: &Allocator, t6: &Vector6) -> Vector6 {
        let mut rows = vec![ROLL_ROW];
        let mut values = vec![0.0];
        let mut v = Vector6::zeros();
        for &r in &alloc.priority_rows {
            let (lo, hi) = range_by_vertices(alloc, &rows, &values, r);
            v[r] = t6[r].clamp(lo, hi);
            rows.push(r);
            values.push(v[r]);
        }
        v
    }

    fn prioritized(config: ThrusterConfig) -> Allocator {
        Allocator::new(&config, &config.failed).unwrap()
    }

    /// Checks `n` random commands; returns (saturated, largest level error [N or N m]).
    fn check(alloc: &Allocator, rng: &mut Rng, n: usize, f: f64, m: f64) -> (usize, f64) {
        let mut worst = 0.0f64;
        let mut saturated = 0;
        for _ in 0..n {
            let cmd = rng.command(f, m);
            let a = alloc.allocate(&cmd).unwrap();
            for k in 0..MAX_THRUSTERS {
                assert!(
                    alloc.lo[k] <= a.u[k] && a.u[k] <= alloc.hi[k],
                    "u[{k}] {}",
                    a.u[k]
                );
            }
            assert!(a.roll.abs() < 1e-9, "roll {}", a.roll);
            let t6 = Vector6::new(cmd[0], cmd[1], cmd[2], 0.0, cmd[3], cmd[4]);
            let expected = lexicographic_by_vertices(alloc, &t6);
            let got = Vector6::new(a.tau[0], a.tau[1], a.tau[2], a.roll, a.tau[3], a.tau[4]);
            let err = (got - expected).amax();
            assert!(err < 1e-8, "{cmd}: got {got}, vertices give {expected}");
            worst = worst.max(err);
            if a.alpha < 1.0 {
                saturated += 1;
            }
        }
        (saturated, worst)
    }

    #[test]
    fn every_level_gets_what_vertex_enumeration_gives() {
        let mut rng = Rng(0x0dd_ba11_2026);
        for layout in LAYOUTS {
            let alloc = prioritized(ThrusterConfig::with_layout(layout));
            let (sat, worst) = check(&alloc, &mut rng, 300, 200.0, 30.0);
            println!("{layout:?}: {sat}/300 saturated, largest level error {worst:e}");
            assert!(sat > 250, "{sat}");
            let (sat, worst) = check(&alloc, &mut rng, 300, 90.0, 12.0);
            println!("{layout:?}: {sat}/300 saturated near the limits, {worst:e}");
            assert!(sat > 30 && sat < 300, "{sat}");
        }
        // Every single failure, and another priority order.
        for layout in LAYOUTS {
            for k in 0..layout.count() {
                let mut c = ThrusterConfig::with_layout(layout);
                c.failed[k] = true;
                check(&prioritized(c), &mut rng, 40, 120.0, 15.0);
                c.priority = [1, 2, 3, 4, 5];
                check(&prioritized(c), &mut rng, 20, 120.0, 15.0);
            }
        }
    }

    #[test]
    fn within_the_limits_it_is_the_pseudo_inverse() {
        let mut rng = Rng(12);
        for layout in LAYOUTS {
            let p = prioritized(ThrusterConfig::with_layout(layout));
            let mut d = ThrusterConfig::with_layout(layout);
            d.allocation = crate::thrusters::AllocationMethod::Direct;
            let d = prioritized(d);
            for _ in 0..1000 {
                let cmd = rng.command(20.0, 3.0);
                assert_eq!(p.allocate(&cmd).unwrap(), d.allocate(&cmd).unwrap());
            }
        }
    }

    #[test]
    fn pitch_is_kept_where_direct_allocation_gives_it_up() {
        // Five thrusters with the sway thruster failed: a command with any sway cannot be
        // produced in its direction, so direct allocation gives nothing at all; prioritized
        // allocation gives everything but the sway.
        let mut c = ThrusterConfig::with_layout(ThrusterLayout::FiveThrusters);
        c.failed[2] = true;
        let cmd = Vector5::new(5.0, 1.0, 5.0, 1.0, 1.0);
        let a = prioritized(c).allocate(&cmd).unwrap();
        let expected = Vector5::new(5.0, 0.0, 5.0, 1.0, 1.0);
        assert!((a.tau - expected).amax() < 1e-12, "{}", a.tau);
        // alpha = 1 - |shortfall|_inf / |cmd|_inf = 1 - 1 / 5.
        assert!((a.alpha - 0.8).abs() < 1e-12, "{}", a.alpha);
    }

    #[test]
    fn huge_and_tiny_commands_give_finite_thrusts() {
        let alloc = prioritized(ThrusterConfig::default());
        for scale in [f64::MAX, 1e300, 1e-300, 5e-324] {
            let cmd = Vector5::new(1.0, -0.5, 0.25, 0.1, -0.1) * scale;
            let a = alloc.allocate(&cmd).unwrap();
            assert!(a.u.iter().all(|x| x.is_finite()), "{scale}");
            assert!((0.0..=1.0).contains(&a.alpha));
        }
    }
}
