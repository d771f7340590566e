//! Slice helpers for the fast paths of `fmi2SetReal` / `fmi2GetReal` over a run of
//! consecutive value references (hosts pass a vector's entries in vr order).
//!
//! Runs are short (5-25 values here), so what matters is the fixed cost: each helper works in
//! blocks of 4 and covers the tail with one more block that overlaps the last full one,
//! instead of a scalar remainder loop; the copies are inline instead of a call to `memcpy`
//! (whose dispatch costs more than copying 20 values). Re-checking or re-copying an
//! overlapped value gives the same result, so the overlap is harmless.

use std::ops::Range;

/// Block width: four `u32` or two SSE2 pairs of `f64` per block.
const B: usize = 4;

/// The block `x[at..at + B]` as an array (one bounds check for the block, none per value).
#[inline(always)]
fn at_block<T>(x: &[T], at: usize) -> &[T; B] {
    x[at..at + B].try_into().expect("a block of B")
}

/// Calls `ok(at)` for the blocks `at = 0, B, 2B, ...` and, if `B` does not divide `n`, for
/// the last block `n - B` (overlapping), until one returns false; whether all returned true.
/// `n >= B`. Up to two blocks (the 5-value vectors here) need no loop at all.
#[inline(always)]
fn all_blocks(n: usize, mut ok: impl FnMut(usize) -> bool) -> bool {
    debug_assert!(n >= B);
    if n <= 2 * B {
        return ok(0) && (n == B || ok(n - B));
    }
    let mut at = 0;
    while at + B <= n {
        if !ok(at) {
            return false;
        }
        at += B;
    }
    at == n || ok(n - B)
}

/// Whether the block of `vrs` at `at` is `first + at, first + at + 1, ...` (one vector
/// compare: every entry that differs leaves a bit set, no early exit inside the block).
#[inline(always)]
fn block_is_run(vrs: &[u32], first: u32, at: usize) -> bool {
    let mut d = 0u32;
    for (j, &vr) in at_block(vrs, at).iter().enumerate() {
        d |= vr ^ first.wrapping_add((at + j) as u32);
    }
    d == 0
}

/// Whether every value of a block is finite (`|x| <= f64::MAX` fails for NaN and +-inf).
#[inline(always)]
fn block_is_finite(x: &[f64; B]) -> bool {
    let mut ok = true;
    for v in x {
        ok &= v.abs() <= f64::MAX;
    }
    ok
}

/// `vrs` as the range `first..first + n` when it is one and it lies below `count`; `None`
/// otherwise (including for an empty `vrs`), and the caller takes the per-value path.
#[inline(always)]
pub(crate) fn as_run(vrs: &[u32], count: usize) -> Option<Range<usize>> {
    let r = span(vrs, count)?;
    let (first, n) = (vrs[0], vrs.len());
    // Any entry that is not first + i leaves a bit set. The exit after each mismatching
    // block also keeps LLVM from vectorizing across blocks (which it does badly for SSE2
    // and these lengths): each block becomes one vector operation.
    if n < B {
        let mut d = 0u32;
        for (i, &vr) in vrs.iter().enumerate() {
            d |= vr ^ first.wrapping_add(i as u32);
        }
        return (d == 0).then_some(r);
    }
    all_blocks(
        n,
        #[inline(always)]
        |at: usize| block_is_run(vrs, first, at),
    )
    .then_some(r)
}

/// Whether `|x| <= f64::MAX` for every value, i.e. none is NaN or +-inf.
#[inline(always)]
pub(crate) fn all_finite(x: &[f64]) -> bool {
    let n = x.len();
    if n < B {
        let mut ok = true;
        for &v in x {
            ok &= v.abs() <= f64::MAX;
        }
        return ok;
    }
    all_blocks(
        n,
        #[inline(always)]
        |at: usize| block_is_finite(at_block(x, at)),
    )
}

/// `first..first + n` for `vrs = [first, ...]` of length `n > 0` when that span lies below
/// `count`; whether `vrs` really is that run is left to the caller ([`as_run`] checks it
/// first, [`copy_run_finite`] while it copies).
#[inline(always)]
pub(crate) fn span(vrs: &[u32], count: usize) -> Option<Range<usize>> {
    let &first = vrs.first()?;
    // end <= 2^32: first + i never wraps past u32::MAX for an accepted run
    let end = first as usize + vrs.len();
    (end <= count.min((u32::MAX as usize).saturating_add(1))).then_some(first as usize..end)
}

/// For a `vrs` whose [`span`] is the span of `src`: copies `src` into `dst` (same length)
/// while checking that `vrs` is that run and that every value is finite, in one pass. `false`
/// as soon as a block fails either check, with `dst` then partly written: the caller takes
/// its per-value path, which rewrites `dst` and names the problem.
#[inline(always)]
pub(crate) fn copy_run_finite(dst: &mut [f64], src: &[f64], vrs: &[u32]) -> bool {
    let n = dst.len();
    let (src, vrs) = (&src[..n], &vrs[..n]);
    let first = vrs[0];
    if n < B {
        let mut ok = true;
        for i in 0..n {
            dst[i] = src[i];
            ok &= (src[i].abs() <= f64::MAX) & (vrs[i] == first.wrapping_add(i as u32));
        }
        return ok;
    }
    all_blocks(
        n,
        #[inline(always)]
        |at: usize| {
            // two exits, not one combined mask: LLVM merges the masks with many shuffles
            if !block_is_run(vrs, first, at) {
                return false;
            }
            let s: [f64; B] = *at_block(src, at);
            let t: &mut [f64; B] = (&mut dst[at..at + B]).try_into().expect("a block of B");
            *t = s;
            block_is_finite(&s)
        },
    )
}

/// [`copy_run_finite`] for a `vrs` the caller already knows to be the run (FMI 3.0 arrays):
/// copies `src` into `dst` (same length) while checking that every value is finite; `false`
/// as soon as a block holds a non-finite value, with `dst` then partly written.
#[inline(always)]
pub(crate) fn copy_finite(dst: &mut [f64], src: &[f64]) -> bool {
    let n = dst.len();
    let src = &src[..n];
    if n < B {
        let mut ok = true;
        for i in 0..n {
            dst[i] = src[i];
            ok &= src[i].abs() <= f64::MAX;
        }
        return ok;
    }
    all_blocks(
        n,
        #[inline(always)]
        |at: usize| {
            let s: [f64; B] = *at_block(src, at);
            let t: &mut [f64; B] = (&mut dst[at..at + B]).try_into().expect("a block of B");
            *t = s;
            block_is_finite(&s)
        },
    )
}

/// Whether `lo[i] <= x[i] <= hi[i]` for every `i` (false for NaN); the three slices have
/// the same length.
#[inline(always)]
pub(crate) fn all_within(x: &[f64], lo: &[f64], hi: &[f64]) -> bool {
    let (lo, hi) = (&lo[..x.len()], &hi[..x.len()]);
    let mut ok = true;
    for i in 0..x.len() {
        ok &= (x[i] >= lo[i]) & (x[i] <= hi[i]);
    }
    ok
}

/// `dst.copy_from_slice(src)`, inline (the slices have the same length).
#[inline(always)]
pub(crate) fn copy(dst: &mut [f64], src: &[f64]) {
    let n = dst.len();
    let src = &src[..n];
    if n < B {
        // element by element: `copy_from_slice` would call memcpy
        for (d, &s) in dst.iter_mut().zip(src) {
            *d = s;
        }
        return;
    }
    all_blocks(
        n,
        #[inline(always)]
        |at| {
            let s: [f64; B] = *at_block(src, at);
            let d: &mut [f64; B] = (&mut dst[at..at + B]).try_into().expect("a block of B");
            *d = s;
            true
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn as_run_finds_exactly_the_runs_of_known_vrs() {
        assert_eq!(as_run(&[], 10), None);
        assert_eq!(as_run(&[3], 10), Some(3..4));
        assert_eq!(as_run(&[0, 1, 2, 3, 4], 5), Some(0..5));
        assert_eq!(as_run(&[5, 6, 7], 10), Some(5..8));
        assert_eq!(as_run(&[5, 6, 7], 7), None); // 7 is unknown
        assert_eq!(as_run(&[9], 9), None);
        assert_eq!(as_run(&[5, 7, 6], 10), None);
        assert_eq!(as_run(&[5, 6, 6], 10), None);
        assert_eq!(as_run(&[1, 0], 10), None);
        // wrapping past u32::MAX is never a run of known vrs
        assert_eq!(as_run(&[u32::MAX, 0], usize::MAX), None);
        assert_eq!(as_run(&[u32::MAX], 10), None);
        // every length 1..=25 and every single wrong entry, in the blocks and the overlap
        for n in 1..=25usize {
            let run: Vec<u32> = (7..7 + n as u32).collect();
            assert_eq!(as_run(&run, 40), Some(7..7 + n));
            assert_eq!(as_run(&run, 6 + n), None);
            for i in 0..n {
                for bad in [0, 6 + i as u32, 8 + i as u32, u32::MAX] {
                    let mut v = run.clone();
                    v[i] = bad;
                    // a new first entry starts another run, which a single vr always is
                    let expected =
                        (i == 0 && n == 1 && bad < 40).then(|| bad as usize..bad as usize + 1);
                    assert_eq!(as_run(&v, 40), expected, "n = {n}, v[{i}] = {bad}");
                }
            }
        }
    }

    #[test]
    fn all_finite_detects_every_non_finite_value() {
        assert!(all_finite(&[]));
        for n in 1..=25 {
            let base = vec![1.5; n];
            assert!(all_finite(&base));
            for i in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
                    let mut v = base.clone();
                    v[i] = bad;
                    assert!(!all_finite(&v), "n = {n}, i = {i}, x = {bad}");
                    assert!(all_finite(&v[..i]));
                }
                let mut v = base.clone();
                v[i] = -f64::MAX;
                v[n - 1 - i] = f64::MAX;
                assert!(all_finite(&v));
            }
        }
    }

    #[test]
    fn all_within_checks_every_value_against_its_bounds() {
        let lo = [0.0, -1.0, f64::from_bits(1), -f64::MAX, 2.0];
        let hi = [1.0, 1.0, f64::MAX, f64::MAX, 2.0];
        assert!(all_within(&[0.0, -1.0, 1e-300, -f64::MAX, 2.0], &lo, &hi));
        assert!(all_within(&[], &lo, &hi));
        for (i, bad) in [-1e-300, 1.5, 0.0, f64::INFINITY, 2.5]
            .into_iter()
            .enumerate()
        {
            let mut x = [1.0, 0.0, 1.0, 0.0, 2.0];
            assert!(all_within(&x, &lo, &hi));
            x[i] = bad;
            assert!(!all_within(&x, &lo, &hi), "x[{i}] = {bad}");
            x[i] = f64::NAN;
            assert!(!all_within(&x, &lo, &hi), "x[{i}] = NaN");
        }
    }

    #[test]
    fn copy_run_finite_copies_a_run_and_rejects_non_runs_and_non_finite_values() {
        for n in 1..=25usize {
            let src: Vec<f64> = (0..n).map(|i| i as f64 - 7.25).collect();
            let run: Vec<u32> = (3..3 + n as u32).collect();
            let mut dst = vec![-1.0; n];
            assert!(copy_run_finite(&mut dst, &src, &run));
            assert_eq!(dst, src);
            for i in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut s = src.clone();
                    s[i] = bad;
                    assert!(
                        !copy_run_finite(&mut vec![0.0; n], &s, &run),
                        "n = {n}, i = {i}, {bad}"
                    );
                }
                if i > 0 {
                    for wrong in [0, run[i] - 1, run[i] + 1, u32::MAX] {
                        let mut v = run.clone();
                        v[i] = wrong;
                        assert!(
                            !copy_run_finite(&mut vec![0.0; n], &src, &v),
                            "n = {n}, v[{i}] = {wrong}"
                        );
                    }
                }
            }
        }
        assert_eq!(span(&[], 10), None);
        assert_eq!(span(&[4, 0, 0], 7), Some(4..7));
        assert_eq!(span(&[4, 0, 0], 6), None);
        assert_eq!(span(&[u32::MAX, 0], usize::MAX), None);
    }

    #[test]
    fn copy_finite_copies_and_rejects_non_finite_values() {
        for n in 0..=25usize {
            let src: Vec<f64> = (0..n).map(|i| i as f64 - 7.25).collect();
            let mut dst = vec![-1.0; n];
            assert!(copy_finite(&mut dst, &src));
            assert_eq!(dst, src);
            for i in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
                    let mut s = src.clone();
                    s[i] = bad;
                    assert!(
                        !copy_finite(&mut vec![0.0; n], &s),
                        "n = {n}, i = {i}, {bad}"
                    );
                }
            }
        }
    }

    #[test]
    fn copy_copies_every_length() {
        for n in 0..=25 {
            let src: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
            let mut dst = vec![-1.0; n + 2];
            copy(&mut dst[1..n + 1], &src);
            assert_eq!(dst[0], -1.0);
            assert_eq!(&dst[1..n + 1], &src[..]);
            assert_eq!(dst[n + 1], -1.0);
        }
    }
}
