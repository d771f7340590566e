//! Randomized call sequences. Random sequences of all 34 FMI 2.0 CS functions on
//! the three packaged FMUs (plant, controller, thrusters), with random and mostly invalid
//! arguments: NULL arrays with `nvr > 0`,
//! unknown value references, NaN/inf/huge/subnormal values, calls in every state, `h <= 0`
//! or NaN, FMU-state blobs truncated, bit-flipped, extended or random, bad instantiation
//! arguments. Never a NULL or dangling component, never an `nvr` larger than its array: that
//! is undefined behaviour the host is responsible for.
//!
//! Invariants after each call: the status is one of the FMI statuses and never
//! `fmi2Pending`; `fmi2Fatal` (a panic inside the FMU) only for the deliberate
//! panic-on-step instance of the test build (the fuzz runs on the binaries users get, where
//! that instance name is an ordinary one, and on a tenth as many calls on the test build); a `fmi2GetReal` that returns OK returns finite values; strings
//! returned with OK are non-NULL; the instance can always be freed; no call takes longer
//! than `UUV_FUZZ_CALL_TIMEOUT_S` (default 60 s; a watchdog aborts with the seed).
//!
//! * `UUV_FUZZ_CALLS` (default 750000, about 1.5 s): calls to make in total (split evenly over
//!   the FMUs: 250000 each by default).
//! * `UUV_FUZZ_SEED` (default fixed): the base seed; case `k` uses `mix(seed, k)`.
//! * `UUV_FUZZ_CASE=k`: replay only case `k` (with `UUV_FUZZ_TRACE=1`: print every call).
//!
//! A failure message names the seed, the case and the call index, and the replay command.

use fmu_host::workspace::fmu_test_path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use uuv_fmu_tests::{Fmu, Packaged, controller, plant, sys, thrusters};

/// The FMUs fuzzed, each with its random streams: (id, FMI 2.0 user build, FMI 2.0 test
/// build, FMI 3.0 user build, FMI 3.0 test build). Every FMU and API has its own stream, so
/// adding an FMU leaves the others' call sequences as they were.
const FMUS: [(&str, [u64; 4]); 3] = [
    (plant::ID, [0, 6, 3, 8]),
    (controller::ID, [1, 7, 4, 9]),
    (thrusters::ID, [2, 10, 5, 11]),
];
/// 250000 calls per FMU on the binaries users get.
const DEFAULT_CALLS: u64 = 250_000 * FMUS.len() as u64;
/// The test build (with the panic-on-step hook) gets `1 / TEST_BUILD_SHARE` of the calls on
/// top of those on the binaries users get.
const TEST_BUILD_SHARE: u64 = 10;
const DEFAULT_SEED: u64 = 0x5eed_f00d_2024_0005;
/// Calls per case (one instance lifetime, with re-instantiations inside).
const CASE_LEN: usize = 400;

/// The case being run (fmu index << 48 | case), for the watchdog's message.
static CURRENT_CASE: AtomicU64 = AtomicU64::new(0);

// ---- a small deterministic PRNG (splitmix64) ---------------------------------------------

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    /// True with probability `percent` / 100.
    fn pct(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
    /// A real, often a nasty one.
    fn real(&mut self) -> f64 {
        match self.below(16) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => self.pick(&[f64::MAX, f64::MIN, 1e300, -1e300, 1e30]),
            4 => self.pick(&[f64::MIN_POSITIVE, 5e-324, -5e-324, 1e-300, 0.0, -0.0]),
            5 => f64::from_bits(self.next()),
            6 => self.pick(&[1.0, -1.0, 2.0, 0.5, 1e-3, 1e-6, 10.0, 100.0]),
            7..=10 => (self.unit() - 0.5) * 4.0,
            11 => (self.unit() - 0.5) * 2000.0,
            _ => self.unit() * 20.0,
        }
    }
    fn integer(&mut self) -> i32 {
        match self.below(6) {
            0 => self.pick(&[i32::MIN, i32::MAX, -1, 0]),
            1 => self.next() as i32,
            _ => self.below(5) as i32,
        }
    }
    fn boolean(&mut self) -> sys::fmi2Boolean {
        match self.below(5) {
            0 => self.pick(&[-1, 2, i32::MIN, i32::MAX]),
            1 | 2 => 1,
            _ => 0,
        }
    }
    /// A value reference: mostly plausible, sometimes far out.
    fn vr(&mut self) -> u32 {
        match self.below(10) {
            0 => self.pick(&[u32::MAX, u32::MAX - 1, 1 << 31, 1000]),
            1 => self.next() as u32,
            2..=5 => self.below(8) as u32,
            _ => self.below(125) as u32,
        }
    }
    fn len(&mut self) -> usize {
        match self.below(10) {
            0 => 0,
            1 => 40 + self.below(90),
            _ => 1 + self.below(8),
        }
    }
}

fn mix(seed: u64, k: u64) -> u64 {
    let mut r = Rng(seed ^ k.wrapping_mul(0xd134_2543_de82_ef95));
    r.next()
}

fn env_u64(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| {
        let v = v.trim().replace('_', "");
        v.strip_prefix("0x")
            .map(|h| u64::from_str_radix(h, 16).ok())
            .unwrap_or_else(|| v.parse().ok())
    })
}

// ---- the FMI 2.0 ABI ---------------------------------------------------------------------

/// One fuzzed FMI 2.0 instance (`Case`) and the runner over an FMU (`fuzz_fmu`).
#[path = "fuzz/fmi2.rs"]
mod fmi2;

// ---- the watchdog and the FMI 2.0 test ----------------------------------------------------

/// Watchdog: no progress for `UUV_FUZZ_CALL_TIMEOUT_S` means a hang (abort, so the test
/// fails loudly even though the stuck call cannot be interrupted). `current` holds the case
/// being run (fmu stream << 48 | case). Returns the progress counter to bump per call.
fn watchdog(seed: u64, current: &'static AtomicU64, api: &'static str) -> Arc<AtomicU64> {
    let timeout = Duration::from_secs(env_u64("UUV_FUZZ_CALL_TIMEOUT_S").unwrap_or(60));
    let progress = Arc::new(AtomicU64::new(0));
    let p = progress.clone();
    std::thread::spawn(move || {
        let mut last = u64::MAX;
        let mut since = Instant::now();
        loop {
            std::thread::sleep(Duration::from_millis(500));
            let now = p.load(Ordering::Relaxed);
            if now != last {
                last = now;
                since = Instant::now();
            } else if since.elapsed() > timeout {
                let case = current.load(Ordering::Relaxed);
                eprintln!(
                    "fuzz ({api}): no call returned for {} s after call {now}: hang in case {} \
                     of FMU stream #{}; replay: UUV_FUZZ_SEED={seed:#x} UUV_FUZZ_CASE={} \
                     UUV_FUZZ_TRACE=1",
                    timeout.as_secs(),
                    case & 0xffff_ffff_ffff,
                    case >> 48,
                    case & 0xffff_ffff_ffff
                );
                std::process::abort();
            }
        }
    });
    progress
}

#[test]
fn random_call_sequences_never_crash_hang_or_return_nan() {
    let total = env_u64("UUV_FUZZ_CALLS").unwrap_or(DEFAULT_CALLS);
    let seed = env_u64("UUV_FUZZ_SEED").unwrap_or(DEFAULT_SEED);
    let only_case = env_u64("UUV_FUZZ_CASE");
    let progress = watchdog(seed, &CURRENT_CASE, "FMI 2.0");

    // The binaries users get, then the test build (target/fmu-test, a tenth as many calls),
    // where the instance named PANIC_ON_STEP_INSTANCE_NAME panics in fmi2DoStep.
    let user = FMUS.map(|(id, _)| Fmu::load(id));
    let test = FMUS.map(|(id, _)| Fmu::load_path(&fmu_test_path(id)));
    let n_fmus = FMUS.len() as u64;
    let started = Instant::now();
    let mut made = 0;
    for (fmu, (_, streams)) in user.iter().zip(FMUS) {
        let n = total.div_ceil(n_fmus);
        made += fmi2::fuzz_fmu(fmu, seed, streams[0], n, only_case, &progress, false);
    }
    for (fmu, (_, streams)) in test.iter().zip(FMUS) {
        let n = (total / TEST_BUILD_SHARE).div_ceil(n_fmus);
        made += fmi2::fuzz_fmu(fmu, seed, streams[1], n, only_case, &progress, true);
    }
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "fuzz: {made} calls in {secs:.2} s ({:.0} calls/s), seed {seed:#x}",
        made as f64 / secs
    );
    if only_case.is_none() {
        let want = total + total / TEST_BUILD_SHARE;
        assert!(made >= want, "only {made} of {want} calls made");
    }
}

// ---- the FMI 3.0 ABI ---------------------------------------------------------------------

/// The same through the FMI 3.0 ABI of the packaged FMI 3.0 FMUs: random sequences
/// of the fmi3* functions (the supported ones, the get/set of types the FMUs have no
/// variables of, the ones that do not apply, the other instantiation functions), with
/// random and mostly invalid arguments: unknown value references, references inside an
/// array, `time`, the wrong type, `nValues` off by one or random, NULL arrays, nasty reals,
/// calls in every state, bad steps, FMU-state blobs truncated, bit-flipped, extended, random
/// or of the other FMU, bad instantiation arguments (token, name, `eventModeUsed`, required
/// intermediate variables, no logger). Never a NULL or dangling instance, never an array
/// shorter than its count, never a `bool` other than 0 or 1: that is undefined behaviour the
/// host is responsible for.
///
/// Invariants after each call, beyond those of the FMI 2.0 fuzz (a valid status, `fmi3Fatal`
/// only for the panic-on-step instance, finite values from an OK `fmi3GetFloat64`, non-NULL
/// strings, always freeable):
/// * nothing is written past `nValues` (guard elements after every output array);
/// * an OK get or set had valid arguments (every reference a variable of the function's
///   type, `nValues` their number of values); a get/set of a type without variables is OK
///   only for no references; a function that does not apply is always `fmi3Error`;
/// * `time` read with OK is the host's model of the instance time (start, `t + h` after each
///   step, the time of a restored FMU state);
/// * fmi3DoStep writes its four out-arguments on every return (non-NULL pointers):
///   `eventHandlingNeeded` and `earlyReturn` false, `lastSuccessfulTime` the instance time
///   after the call, `terminateSimulation` false after OK and true after a discard;
/// * a held FMU state updated or deserialized in place keeps its handle;
/// * at the end of each case the instance, whatever it went through, is reset and re-run
///   for a few steps: every Float64 value equals that of a fresh instance bit for bit.
///
/// The environment variables are those of the FMI 2.0 fuzz (`UUV_FUZZ_CALLS`,
/// `UUV_FUZZ_SEED`, `UUV_FUZZ_CASE`, `UUV_FUZZ_TRACE`, `UUV_FUZZ_CALL_TIMEOUT_S`).
#[path = "fuzz/fmi3/mod.rs"]
mod fmi3;
