//! The communication-point rule of a step.

/// How far a master's `currentCommunicationPoint` may lie from the instance time `time`:
/// the rounding of the master's own time arithmetic, never a real step.
///
/// Masters form their points as `t += h` (the instance adopts the host's `t` and computes
/// `t + h` the same way: difference 0), `t0 + k h` (fmpy, the `uuv::sim` loop), or from
/// integer nanoseconds (libcosim: `ns / 1e9`). Each of these is a few correctly rounded
/// operations away from `t + h`, so they differ by a few ulps of the largest magnitude
/// involved; `16 eps max(|time|, |t0|)` (at least 8 ulps) covers them with margin (tested for
/// each scheme over long runs in this module's tests). The slack is also at most half the
/// last step's advance, so repeating the previous point or stepping back is refused at any
/// `t` and `h`.
pub fn point_slack(time: f64, start: f64, prev: Option<f64>) -> f64 {
    let rounding = 16.0 * f64::EPSILON * time.abs().max(start.abs());
    match prev {
        Some(p) => rounding.min(0.5 * (time - p)),
        None => rounding,
    }
}

#[cfg(test)]
mod tests {

    /// The communication-point rule of `do_step`: accepted iff `|t - time| <= slack`.
    fn accepted(t: f64, time: f64, start: f64, prev: Option<f64>) -> bool {
        (t - time).abs() <= super::point_slack(time, start, prev)
    }

    /// Runs a master for `n` steps: `point(k)` is its k-th communication point, `step(k)` the
    /// step it passes there; the instance, like `do_step`, adopts `t` and moves to `t + h`.
    /// Every point must be accepted, and repeating the previous one or stepping back by a
    /// quarter of the last step must be refused.
    fn run_master(
        name: &str,
        start: f64,
        n: u64,
        point: impl Fn(u64) -> f64,
        step: impl Fn(u64) -> f64,
    ) {
        let (mut time, mut prev) = (start, None::<f64>);
        for k in 0..n {
            let (t, h) = (point(k), step(k));
            assert!(
                accepted(t, time, start, prev),
                "{name}: step {k}: point {t:e} refused at instance time {time:e}"
            );
            if let Some(p) = prev {
                assert!(!accepted(p, time, start, prev), "{name}: repeat at {k}");
                let back = t - 0.25 * (time - p);
                if back < t {
                    assert!(!accepted(back, time, start, prev), "{name}: back at {k}");
                }
            }
            prev = Some(t);
            time = t + h;
        }
    }

    #[test]
    fn the_time_arithmetic_of_real_masters_is_accepted() {
        for start in [0.0, 1.0, -50.0, 1e3, 2e6] {
            for h in [1e-3, 1e-2, 0.1, 1.0 / 3.0, 1e-6, 0.128] {
                let n = 200_000;
                // t0 + k h (uuv::sim, many masters)
                run_master("t0 + k h", start, n, |k| start + k as f64 * h, |_| h);
                // t += h: the instance computes the same sum
                let acc = std::cell::Cell::new(start);
                run_master(
                    "t += h",
                    start,
                    n,
                    |_| {
                        let t = acc.get();
                        acc.set(t + h);
                        t
                    },
                    |_| h,
                );
                // fmpy: next = t0 + (k + 1) dt, h = next - t
                let dt = h;
                let fmpy_t = |k: u64| start + k as f64 * dt;
                run_master("fmpy", start, n, fmpy_t, |k| fmpy_t(k + 1) - fmpy_t(k));
            }
            // libcosim: integer nanoseconds, converted to seconds at each call
            for step_ns in [1_000_000i64, 10_000_000, 333_333_333, 1_000, 128_000_000] {
                let t0_ns = (start * 1e9) as i64;
                let sec = |ns: i64| ns as f64 / 1e9;
                run_master(
                    "libcosim",
                    sec(t0_ns),
                    200_000,
                    |k| sec(t0_ns + k as i64 * step_ns),
                    |_| sec(step_ns),
                );
            }
        }
    }

    #[test]
    fn repeats_back_steps_and_far_points_are_refused_at_any_scale() {
        // Three steps of 1e-12 from 0, and a step back of 1 ms at 2e6 s.
        assert!(!accepted(0.0, 1e-12, 0.0, Some(0.0)));
        assert!(!accepted(2e6 - 1e-3, 2e6, 0.0, Some(2e6 - 1e-3)));
        assert!(!accepted(2e6 - 1e-3, 2e6, 2e6, None));
        for time in [1e-300, 1e-9, 1.0, 1e6, 1e15, 1e300] {
            for h in [time * 1e-15, time * 1e-6, time, f64::MIN_POSITIVE] {
                let prev = time - h;
                if prev >= time {
                    continue;
                }
                assert!(!accepted(prev, time, 0.0, Some(prev)), "{time:e} {h:e}");
                assert!(
                    !accepted(time + 2.0 * h, time, 0.0, Some(prev)),
                    "{time:e} {h:e}"
                );
                assert!(accepted(time, time, 0.0, Some(prev)));
            }
        }
    }
}
