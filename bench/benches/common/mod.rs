//! Settings shared by the criterion benches.

use std::time::Duration;

use criterion::Criterion;

/// Short warm-up and measurement: each sample of the closed loop is a whole 100 s run.
pub fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .noise_threshold(0.03)
}
