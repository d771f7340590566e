//! Issue 5b: randomized call sequences. Random sequences of all 34 FMI 2.0 CS functions on
//! both packaged FMUs, with random and mostly invalid arguments: NULL arrays with `nvr > 0`,
//! unknown value references, NaN/inf/huge/subnormal values, calls in every state, `h <= 0`
//! or NaN, FMU-state blobs truncated, bit-flipped, extended or random, bad instantiation
//! arguments. Never a NULL or dangling component, never an `nvr` larger than its array: that
//! is undefined behaviour the host is responsible for.
//!
//! Invariants after each call: the status is one of the FMI statuses and never
//! `fmi2Pending`; `fmi2Fatal` (a panic inside the FMU) only for the deliberate
//! panic-on-step instance; a `fmi2GetReal` that returns OK returns finite values; strings
//! returned with OK are non-NULL; the instance can always be freed; no call takes longer
//! than `UUV_FUZZ_CALL_TIMEOUT_S` (default 60 s; a watchdog aborts with the seed).
//!
//! * `UUV_FUZZ_CALLS` (default 500000, about 1 s): calls to make in total (split over the FMUs).
//! * `UUV_FUZZ_SEED` (default fixed): the base seed; case `k` uses `mix(seed, k)`.
//! * `UUV_FUZZ_CASE=k`: replay only case `k` (with `UUV_FUZZ_TRACE=1`: print every call).
//!
//! A failure message names the seed, the case and the call index, and the replay command.

use std::ffi::{CStr, CString, c_char};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use uuv_fmu_tests::{
    CallbackMode, DISCARD, ERROR, FATAL, Fmu, FmuState, Instance, OK, PANIC_ON_STEP_INSTANCE_NAME,
    WARNING, controller, plant, status_name, sys,
};

const DEFAULT_CALLS: u64 = 500_000;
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

// ---- one fuzzed instance -------------------------------------------------------------------

/// An FMU state handle with the instance time it was taken at (to aim DoStep right after a
/// restore).
struct Held {
    state: FmuState,
    time: f64,
}

struct Case<'a> {
    fmu: &'a Fmu,
    rng: Rng,
    seed: u64,
    case: u64,
    trace: bool,
    inst: Option<Instance>,
    panic_instance: bool,
    /// Our best guess of the instance time (start time, then t + h after each OK step).
    time: f64,
    start: f64,
    states: Vec<Held>,
    blobs: Vec<(Vec<u8>, f64)>,
    calls: u64,
    /// Calls that returned fmi2OK, and fmi2DoStep calls that did.
    ok: u64,
    ok_steps: u64,
    progress: Arc<AtomicU64>,
    /// Valid value references of the FMU by type (for plausible calls).
    n_real: u32,
}

const STATUSES: [sys::fmi2Status; 5] = [OK, WARNING, DISCARD, ERROR, FATAL];

impl Case<'_> {
    fn fail(&self, what: &str) -> ! {
        let log = self
            .inst
            .as_ref()
            .map(|i| i.log().dump())
            .unwrap_or_default();
        panic!(
            "fuzz failure on {} (seed {:#x}, case {}, call {}): {what}\n\
             replay: UUV_FUZZ_SEED={:#x} UUV_FUZZ_CASE={} UUV_FUZZ_TRACE=1 cargo test -p uuv-fmu-tests --test fuzz -- --nocapture\n\
             instance log (last 40 lines):\n{}",
            self.fmu.id(),
            self.seed,
            self.case,
            self.calls,
            self.seed,
            self.case,
            log.lines()
                .rev()
                .take(40)
                .collect::<Vec<_>>()
                .into_iter()
                .rev()
                .collect::<Vec<_>>()
                .join("\n")
        )
    }

    /// Counts a call and checks its status.
    fn check(&mut self, func: &str, s: sys::fmi2Status) -> sys::fmi2Status {
        self.calls += 1;
        self.progress.fetch_add(1, Ordering::Relaxed);
        if self.trace {
            eprintln!("  #{} {func} -> {}", self.calls, status_name(s));
        }
        self.ok += u64::from(s == OK);
        if !STATUSES.contains(&s) {
            self.fail(&format!("{func} returned {s} ({})", status_name(s)));
        }
        if s == FATAL && !self.panic_instance {
            self.fail(&format!(
                "{func} returned fmi2Fatal (a panic inside the FMU)"
            ));
        }
        s
    }

    fn c(&self) -> sys::fmi2Component {
        self.inst.as_ref().expect("live instance").component()
    }

    /// fmi2Instantiate with random (often bad) arguments until one succeeds.
    fn instantiate(&mut self) {
        loop {
            let mut args = self.fmu.args(&format!("fuzz-{}", self.case));
            let mut expect_null = false;
            match self.rng.below(20) {
                0 => {
                    args.guid = Some("{00000000-0000-0000-0000-000000000000}".into());
                    expect_null = true;
                }
                1 => {
                    args.guid = None;
                    expect_null = true;
                }
                2 => {
                    args.name = Some(String::new());
                    expect_null = true;
                }
                3 => {
                    args.name = None;
                    expect_null = true;
                }
                4 => {
                    args.fmu_type = self.rng.pick(&[0, 2, 7, u32::MAX]);
                    expect_null = true;
                }
                5 => {
                    args.callbacks = CallbackMode::Null;
                    expect_null = true;
                }
                6 => {
                    args.callbacks = CallbackMode::NoLogger;
                    expect_null = true;
                }
                7 => {
                    args.resource_location = self
                        .rng
                        .pick(&[
                            None,
                            Some(""),
                            Some("file:"),
                            Some("file:///nonexistent%20dir/%zz%"),
                            Some("http://example.invalid/x"),
                            Some("file://host/only"),
                            Some("\u{1}\u{2}\u{ff}"),
                        ])
                        .map(str::to_owned);
                }
                8 => args.name = Some(PANIC_ON_STEP_INSTANCE_NAME.into()),
                9 => args.name = Some("x%s%n%d%%".repeat(200)),
                _ => {}
            }
            args.logging_on = self.rng.pct(30);
            args.visible = self.rng.pct(10);
            args.memory_functions = self.rng.pct(80);
            let panic = args.name.as_deref() == Some(PANIC_ON_STEP_INSTANCE_NAME);
            self.calls += 1;
            self.progress.fetch_add(1, Ordering::Relaxed);
            match self.fmu.instantiate_with(args) {
                Ok(i) => {
                    if expect_null {
                        self.fail("fmi2Instantiate accepted invalid arguments");
                    }
                    self.inst = Some(i);
                    self.panic_instance = panic;
                    self.time = 0.0;
                    self.start = 0.0;
                    if self.rng.pct(60) {
                        // Often a proper start, so that stepping gets covered too.
                        let i = self.inst.as_ref().unwrap();
                        let (s1, s2) =
                            (i.setup_experiment(0.0, None), i.enter_initialization_mode());
                        let s3 = i.exit_initialization_mode();
                        self.check("fmi2SetupExperiment", s1);
                        self.check("fmi2EnterInitializationMode", s2);
                        self.check("fmi2ExitInitializationMode", s3);
                    }
                    return;
                }
                Err(_) if expect_null => {}
                Err(log) => self.fail(&format!(
                    "fmi2Instantiate returned NULL for valid arguments:\n{}",
                    log.dump()
                )),
            }
        }
    }

    fn free_states(&mut self) {
        for mut h in std::mem::take(&mut self.states) {
            let s = self.inst.as_ref().unwrap().free_fmu_state(&mut h.state);
            self.check("fmi2FreeFMUstate", s);
            // Freeing a state is allowed in every state but Fatal (a panic instance may
            // leak its states: that is the one case the FMU cannot honour the call).
            if s != OK && !self.panic_instance {
                self.fail(&format!("fmi2FreeFMUstate -> {}", status_name(s)));
            }
        }
    }

    fn free_instance(&mut self) {
        self.free_states();
        if let Some(i) = self.inst.take() {
            i.free();
            self.calls += 1;
        }
    }

    fn vrs(&mut self) -> Vec<u32> {
        let n = self.rng.len();
        if self.rng.pct(40) {
            // a plausible contiguous block
            let first = self.rng.below(self.n_real as usize) as u32;
            (first..first + n as u32).collect()
        } else {
            (0..n).map(|_| self.rng.vr()).collect()
        }
    }

    /// A pointer to `v`, or NULL (sometimes, and only then) when `v` is non-empty.
    fn ptr<T>(&mut self, v: &[T]) -> *const T {
        if !v.is_empty() && self.rng.pct(8) {
            std::ptr::null()
        } else {
            v.as_ptr()
        }
    }
    fn ptr_mut<T>(&mut self, v: &mut [T]) -> *mut T {
        if !v.is_empty() && self.rng.pct(8) {
            std::ptr::null_mut()
        } else {
            v.as_mut_ptr()
        }
    }

    fn step_size(&mut self) -> f64 {
        match self.rng.below(12) {
            0 => self.rng.pick(&[0.0, -0.0, -1e-3, -1.0]),
            1 => self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            2 => self.rng.pick(&[5e-324, 1e-300, 1e300, f64::MAX]),
            3 => self.rng.unit() * 0.5,
            _ => self.rng.pick(&[1e-3, 2e-3, 1e-2, 0.05]),
        }
    }

    /// A mutation of a serialized FMU state.
    fn corrupt(&mut self, mut b: Vec<u8>) -> Vec<u8> {
        match self.rng.below(8) {
            0 => b.truncate(self.rng.below(b.len() + 1)),
            1 if !b.is_empty() => {
                let i = self.rng.below(b.len());
                b[i] ^= 1 << self.rng.below(8);
            }
            2 if !b.is_empty() => {
                let i = self.rng.below(b.len());
                b[i] = self.rng.next() as u8;
            }
            3 => b.extend((0..1 + self.rng.below(16)).map(|_| self.rng.next() as u8)),
            4 => {
                b = (0..self.rng.below(200))
                    .map(|_| self.rng.next() as u8)
                    .collect()
            }
            5 => b.clear(),
            _ => {} // intact
        }
        b
    }

    fn one_call(&mut self) {
        let f = self.rng.below(40);
        let fmu: &Fmu = self.fmu;
        let b = fmu.binding();
        let c = self.c();
        match f {
            0 => {
                // SAFETY: no arguments; returns a static string.
                let p = unsafe { b.fmi2GetTypesPlatform() };
                self.calls += 1;
                // SAFETY: non-NULL checked, NUL-terminated per the standard.
                if p.is_null() || unsafe { CStr::from_ptr(p) } != c"default" {
                    self.fail("fmi2GetTypesPlatform");
                }
            }
            1 => {
                // SAFETY: as above.
                let p = unsafe { b.fmi2GetVersion() };
                self.calls += 1;
                // SAFETY: as above.
                if p.is_null() || unsafe { CStr::from_ptr(p) } != c"2.0" {
                    self.fail("fmi2GetVersion");
                }
            }
            2 => {
                let names = [
                    "logEvents",
                    "logStatusError",
                    "logAll",
                    "logStatusWarning",
                    "nonsense",
                    "",
                    "logEventsX",
                ];
                let n = self.rng.below(4);
                let cs: Vec<CString> = (0..n)
                    .map(|_| CString::new(self.rng.pick(&names)).unwrap())
                    .collect();
                let mut ptrs: Vec<*const c_char> = cs.iter().map(|s| s.as_ptr()).collect();
                if n > 0 && self.rng.pct(10) {
                    let i = self.rng.below(n);
                    ptrs[i] = std::ptr::null();
                }
                let p = self.ptr(&ptrs);
                let on = self.rng.boolean();
                // SAFETY: `ptrs` has n entries (or NULL), each NULL or a live C string.
                let s = unsafe { b.fmi2SetDebugLogging(c, on, n, p) };
                self.check("fmi2SetDebugLogging", s);
            }
            3 => {
                // re-instantiation: free everything, then a new instance
                self.free_instance();
                self.instantiate();
            }
            4 => {
                let start = if self.rng.pct(80) {
                    self.rng.pick(&[0.0, 0.0, 1.0, 10.0])
                } else {
                    self.rng.real()
                };
                let stop_defined = self.rng.boolean();
                let stop = if self.rng.pct(60) {
                    start + self.rng.unit() * 2.0
                } else {
                    self.rng.real()
                };
                let tol = self.rng.real();
                let tol_defined = self.rng.boolean();
                // SAFETY: live component.
                let s = unsafe {
                    b.fmi2SetupExperiment(c, tol_defined, tol, start, stop_defined, stop)
                };
                if self.check("fmi2SetupExperiment", s) == OK {
                    self.start = start;
                    self.time = start;
                }
            }
            5 => {
                // SAFETY: live component.
                let s = unsafe { b.fmi2EnterInitializationMode(c) };
                self.check("fmi2EnterInitializationMode", s);
            }
            6 | 35 => {
                // SAFETY: live component.
                let s = unsafe { b.fmi2ExitInitializationMode(c) };
                if self.check("fmi2ExitInitializationMode", s) == OK {
                    self.time = self.start;
                }
            }
            7 => {
                // SAFETY: live component.
                let s = unsafe { b.fmi2Terminate(c) };
                self.check("fmi2Terminate", s);
            }
            8 => {
                // SAFETY: live component.
                let s = unsafe { b.fmi2Reset(c) };
                if self.check("fmi2Reset", s) == OK {
                    self.time = 0.0;
                    self.start = 0.0;
                }
            }
            9 | 36 | 37 => {
                let vrs = self.vrs();
                let mut out = vec![f64::NAN; vrs.len()];
                let (pv, po) = (self.ptr(&vrs), self.ptr_mut(&mut out));
                // SAFETY: arrays of vrs.len() elements or NULL.
                let s = unsafe { b.fmi2GetReal(c, pv, vrs.len(), po) };
                if self.check("fmi2GetReal", s) == OK
                    && let Some((vr, x)) = vrs.iter().zip(&out).find(|(_, x)| !x.is_finite())
                {
                    self.fail(&format!("fmi2GetReal OK but vr {vr} = {x}"));
                }
            }
            10 => {
                let vrs = self.vrs();
                let mut out = vec![0; vrs.len()];
                let (pv, po) = (self.ptr(&vrs), self.ptr_mut(&mut out));
                // SAFETY: as above.
                let s = unsafe { b.fmi2GetInteger(c, pv, vrs.len(), po) };
                self.check("fmi2GetInteger", s);
            }
            11 => {
                let vrs = self.vrs();
                let mut out = vec![0; vrs.len()];
                let (pv, po) = (self.ptr(&vrs), self.ptr_mut(&mut out));
                // SAFETY: as above.
                let s = unsafe { b.fmi2GetBoolean(c, pv, vrs.len(), po) };
                if self.check("fmi2GetBoolean", s) == OK && out.iter().any(|&x| x != 0 && x != 1) {
                    self.fail(&format!("fmi2GetBoolean returned {out:?}"));
                }
            }
            12 => {
                let vrs = self.vrs();
                let mut out: Vec<sys::fmi2String> = vec![std::ptr::null(); vrs.len()];
                let (pv, po) = (self.ptr(&vrs), self.ptr_mut(&mut out));
                // SAFETY: as above.
                let s = unsafe { b.fmi2GetString(c, pv, vrs.len(), po) };
                if self.check("fmi2GetString", s) == OK {
                    for p in &out {
                        if p.is_null() {
                            self.fail("fmi2GetString OK with a NULL string");
                        }
                        // SAFETY: non-NULL, valid until the next call on this instance.
                        let _ = unsafe { CStr::from_ptr(*p) }.to_bytes().len();
                    }
                }
            }
            13 | 38 | 39 => {
                let vrs = self.vrs();
                let vals: Vec<f64> = vrs
                    .iter()
                    .map(|_| {
                        if self.rng.pct(50) {
                            (self.rng.unit() - 0.5) * 2.0
                        } else {
                            self.rng.real()
                        }
                    })
                    .collect();
                let (pv, px) = (self.ptr(&vrs), self.ptr(&vals));
                if self.trace {
                    eprintln!("  fmi2SetReal({vrs:?}, {vals:?}) ...");
                }
                // SAFETY: as above.
                let s = unsafe { b.fmi2SetReal(c, pv, vrs.len(), px) };
                self.check("fmi2SetReal", s);
            }
            14 => {
                let vrs = self.vrs();
                let vals: Vec<i32> = vrs.iter().map(|_| self.rng.integer()).collect();
                let (pv, px) = (self.ptr(&vrs), self.ptr(&vals));
                // SAFETY: as above.
                let s = unsafe { b.fmi2SetInteger(c, pv, vrs.len(), px) };
                self.check("fmi2SetInteger", s);
            }
            15 => {
                let vrs = self.vrs();
                let vals: Vec<i32> = vrs.iter().map(|_| self.rng.boolean()).collect();
                let (pv, px) = (self.ptr(&vrs), self.ptr(&vals));
                // SAFETY: as above.
                let s = unsafe { b.fmi2SetBoolean(c, pv, vrs.len(), px) };
                self.check("fmi2SetBoolean", s);
            }
            16 => {
                let vrs = self.vrs();
                let cs: Vec<CString> = vrs
                    .iter()
                    .map(|_| CString::new(self.rng.pick(&["", "x", "%s%n", "label"])).unwrap())
                    .collect();
                let strs: Vec<sys::fmi2String> = cs
                    .iter()
                    .map(|s| {
                        if self.rng.pct(10) {
                            std::ptr::null()
                        } else {
                            s.as_ptr()
                        }
                    })
                    .collect();
                let (pv, px) = (self.ptr(&vrs), self.ptr(&strs));
                // SAFETY: arrays of vrs.len() elements or NULL; strings NULL or live.
                let s = unsafe { b.fmi2SetString(c, pv, vrs.len(), px) };
                self.check("fmi2SetString", s);
            }
            17 => {
                // get: a new state, or update a held one
                let inst = self.inst.as_ref().unwrap();
                if !self.states.is_empty() && self.rng.pct(30) {
                    let i = self.rng.below(self.states.len());
                    let s = inst.get_fmu_state(&mut self.states[i].state);
                    if self.check("fmi2GetFMUstate", s) == OK {
                        self.states[i].time = self.time;
                    }
                } else if self.rng.pct(5) {
                    // SAFETY: NULL FMUstate pointer: the FMU must reject it.
                    let s = unsafe { b.fmi2GetFMUstate(c, std::ptr::null_mut()) };
                    self.check("fmi2GetFMUstate", s);
                } else if self.states.len() < 8 {
                    let mut st = FmuState::NULL;
                    let s = inst.get_fmu_state(&mut st);
                    if self.check("fmi2GetFMUstate", s) == OK {
                        self.states.push(Held {
                            state: st,
                            time: self.time,
                        });
                    } else if !st.is_null() {
                        self.fail("fmi2GetFMUstate failed but returned a state");
                    }
                }
            }
            18 => {
                let (st, time) = if self.states.is_empty() || self.rng.pct(5) {
                    (FmuState::NULL, self.time)
                } else {
                    let h = &self.states[self.rng.below(self.states.len())];
                    (h.state, h.time)
                };
                let s = self.inst.as_ref().unwrap().set_fmu_state(st);
                if self.check("fmi2SetFMUstate", s) == OK {
                    self.time = time;
                }
            }
            19 => {
                if self.states.is_empty() || self.rng.pct(10) {
                    // NULL *state: a no-op; a NULL pointer: an error
                    let mut st = FmuState::NULL;
                    let s = self.inst.as_ref().unwrap().free_fmu_state(&mut st);
                    self.check("fmi2FreeFMUstate", s);
                } else {
                    let i = self.rng.below(self.states.len());
                    let mut h = self.states.swap_remove(i);
                    let s = self.inst.as_ref().unwrap().free_fmu_state(&mut h.state);
                    self.check("fmi2FreeFMUstate", s);
                    if !h.state.is_null() {
                        // not freed (a Fatal instance): keep it to retry at the end
                        self.states.push(h);
                    }
                }
            }
            20 | 21 => {
                let Some(h) = (!self.states.is_empty())
                    .then(|| &self.states[self.rng.below(self.states.len())])
                else {
                    return;
                };
                let (st, time) = (h.state, h.time);
                let mut size = 0usize;
                let null_size = self.rng.pct(5);
                let psize: *mut usize = if null_size {
                    std::ptr::null_mut()
                } else {
                    &mut size
                };
                // SAFETY: a held state of this instance; size pointer valid or NULL.
                let s = unsafe { b.fmi2SerializedFMUstateSize(c, st.0, psize) };
                if self.check("fmi2SerializedFMUstateSize", s) != OK {
                    return;
                }
                if size > 1 << 20 {
                    self.fail(&format!("serialized size {size}"));
                }
                // sometimes a buffer that is too small (its true length is passed)
                let len = if self.rng.pct(15) {
                    self.rng.below(size + 1)
                } else {
                    size
                };
                let mut buf = vec![0u8; len];
                let p = self.ptr_mut(&mut buf);
                // SAFETY: `buf` has `len` writable bytes (or p is NULL).
                let s = unsafe { b.fmi2SerializeFMUstate(c, st.0, p.cast(), len) };
                if self.check("fmi2SerializeFMUstate", s) == OK && self.blobs.len() < 8 {
                    self.blobs.push((buf, time));
                }
            }
            22 | 23 => {
                let (blob, time) = if self.blobs.is_empty() || self.rng.pct(10) {
                    (
                        (0..self.rng.below(300))
                            .map(|_| self.rng.next() as u8)
                            .collect(),
                        self.time,
                    )
                } else {
                    let (b0, t) = self.blobs[self.rng.below(self.blobs.len())].clone();
                    (self.corrupt(b0), t)
                };
                let into_existing = !self.states.is_empty() && self.rng.pct(25);
                let p = self.ptr(&blob);
                let s = if into_existing {
                    let i = self.rng.below(self.states.len());
                    let mut st = self.states[i].state;
                    // SAFETY: `blob.len()` readable bytes (or NULL); a held state.
                    let s =
                        unsafe { b.fmi2DeSerializeFMUstate(c, p.cast(), blob.len(), &mut st.0) };
                    if st != self.states[i].state {
                        self.fail("fmi2DeSerializeFMUstate into an existing state replaced it");
                    }
                    if s == OK {
                        self.states[i].time = time;
                    }
                    s
                } else {
                    let mut st = FmuState::NULL;
                    // SAFETY: as above; a NULL handle to fill in.
                    let s =
                        unsafe { b.fmi2DeSerializeFMUstate(c, p.cast(), blob.len(), &mut st.0) };
                    if s == OK {
                        self.states.push(Held { state: st, time });
                    } else if !st.is_null() {
                        self.fail("fmi2DeSerializeFMUstate failed but returned a state");
                    }
                    s
                };
                self.check("fmi2DeSerializeFMUstate", s);
            }
            24 => {
                let (u, k) = (self.vrs(), self.vrs());
                let dv = vec![self.rng.real(); k.len()];
                let mut out = vec![0.0; u.len()];
                let (pu, pk, pdv, po) = (
                    self.ptr(&u),
                    self.ptr(&k),
                    self.ptr(&dv),
                    self.ptr_mut(&mut out),
                );
                // SAFETY: arrays of the given lengths or NULL.
                let s =
                    unsafe { b.fmi2GetDirectionalDerivative(c, pu, u.len(), pk, k.len(), pdv, po) };
                self.check("fmi2GetDirectionalDerivative", s);
            }
            25 => {
                let vrs = self.vrs();
                let order: Vec<i32> = vrs.iter().map(|_| self.rng.integer()).collect();
                let vals: Vec<f64> = vrs.iter().map(|_| self.rng.real()).collect();
                let (pv, po, px) = (self.ptr(&vrs), self.ptr(&order), self.ptr(&vals));
                // SAFETY: arrays of vrs.len() elements or NULL.
                let s = unsafe { b.fmi2SetRealInputDerivatives(c, pv, vrs.len(), po, px) };
                self.check("fmi2SetRealInputDerivatives", s);
            }
            26 => {
                let vrs = self.vrs();
                let order: Vec<i32> = vrs.iter().map(|_| self.rng.integer()).collect();
                let mut out = vec![0.0; vrs.len()];
                let (pv, po, px) = (self.ptr(&vrs), self.ptr(&order), self.ptr_mut(&mut out));
                // SAFETY: as above.
                let s = unsafe { b.fmi2GetRealOutputDerivatives(c, pv, vrs.len(), po, px) };
                self.check("fmi2GetRealOutputDerivatives", s);
            }
            27 | 32 | 33 | 34 => {
                let t = if self.rng.pct(85) {
                    self.time
                } else if self.rng.pct(50) {
                    self.time + self.rng.pick(&[1e-12, -1e-12, 1e-3, -1e-3, 1.0])
                } else {
                    self.rng.real()
                };
                let h = self.step_size();
                let no_prior = self.rng.boolean();
                if self.trace {
                    eprintln!("  fmi2DoStep(t = {t:e}, h = {h:e}) ...");
                }
                let started = Instant::now();
                // SAFETY: live component.
                let s = unsafe { b.fmi2DoStep(c, t, h, no_prior) };
                let dt = started.elapsed();
                if dt > Duration::from_secs(5) {
                    eprintln!(
                        "fuzz: slow fmi2DoStep(t = {t}, h = {h}) took {:.1} s (seed {:#x}, case {})",
                        dt.as_secs_f64(),
                        self.seed,
                        self.case
                    );
                }
                if self.check("fmi2DoStep", s) == OK {
                    self.ok_steps += 1;
                    self.time = t + h;
                }
                if self.panic_instance && s == OK {
                    self.fail("the panic-on-step instance stepped without panicking");
                }
            }
            28 => {
                // SAFETY: live component.
                let s = unsafe { b.fmi2CancelStep(c) };
                self.check("fmi2CancelStep", s);
            }
            29..=31 => {
                let kind = if self.rng.pct(80) {
                    self.rng.below(5) as sys::fmi2StatusKind
                } else {
                    self.rng.next() as u32
                };
                let null = self.rng.pct(8);
                let name;
                let s = match self.rng.below(5) {
                    0 => {
                        let mut v: sys::fmi2Status = 99;
                        let p = if null { std::ptr::null_mut() } else { &mut v };
                        name = "fmi2GetStatus";
                        // SAFETY: out pointer valid or NULL.
                        let s = unsafe { b.fmi2GetStatus(c, kind, p) };
                        if s == OK && !STATUSES.contains(&v) {
                            self.fail(&format!("fmi2GetStatus value {v}"));
                        }
                        s
                    }
                    1 => {
                        let mut v = f64::NAN;
                        let p = if null { std::ptr::null_mut() } else { &mut v };
                        name = "fmi2GetRealStatus";
                        // SAFETY: as above.
                        let s = unsafe { b.fmi2GetRealStatus(c, kind, p) };
                        if s == OK && !v.is_finite() {
                            self.fail(&format!("fmi2GetRealStatus value {v}"));
                        }
                        s
                    }
                    2 => {
                        let mut v = 0;
                        let p = if null { std::ptr::null_mut() } else { &mut v };
                        name = "fmi2GetIntegerStatus";
                        // SAFETY: as above.
                        unsafe { b.fmi2GetIntegerStatus(c, kind, p) }
                    }
                    3 => {
                        let mut v = 0;
                        let p = if null { std::ptr::null_mut() } else { &mut v };
                        name = "fmi2GetBooleanStatus";
                        // SAFETY: as above.
                        unsafe { b.fmi2GetBooleanStatus(c, kind, p) }
                    }
                    _ => {
                        let mut v: sys::fmi2String = std::ptr::null();
                        let p = if null { std::ptr::null_mut() } else { &mut v };
                        name = "fmi2GetStringStatus";
                        // SAFETY: as above.
                        unsafe { b.fmi2GetStringStatus(c, kind, p) }
                    }
                };
                self.check(name, s);
            }
            _ => unreachable!(),
        }
    }

    fn run(&mut self, n: usize) {
        self.instantiate();
        for _ in 0..n {
            self.one_call();
        }
        self.free_instance();
    }
}

/// Runs `calls` calls on `fmu` in cases of [`CASE_LEN`]; returns the calls made.
fn fuzz_fmu(
    fmu: &Fmu,
    seed: u64,
    stream: u64,
    calls: u64,
    only_case: Option<u64>,
    progress: &Arc<AtomicU64>,
) -> u64 {
    let trace = std::env::var_os("UUV_FUZZ_TRACE").is_some_and(|v| v != "0");
    let n_real = if fmu.id() == plant::ID { 69 } else { 120 };
    let (mut made, mut ok, mut ok_steps) = (0, 0, 0);
    let mut k = 0u64;
    while made < calls {
        if only_case.is_none_or(|c| c == k) {
            let mut case = Case {
                fmu,
                rng: Rng(mix(seed.wrapping_add(stream), k)),
                seed,
                case: k,
                trace,
                inst: None,
                panic_instance: false,
                time: 0.0,
                start: 0.0,
                states: Vec::new(),
                blobs: Vec::new(),
                calls: 0,
                ok: 0,
                ok_steps: 0,
                progress: progress.clone(),
                n_real,
            };
            CURRENT_CASE.store(stream << 48 | k, Ordering::Relaxed);
            if trace {
                eprintln!("{} case {k}:", fmu.id());
            }
            case.run(CASE_LEN);
            made += case.calls;
            ok += case.ok;
            ok_steps += case.ok_steps;
            if only_case.is_some() {
                break;
            }
        }
        k += 1;
    }
    eprintln!(
        "fuzz: {made} calls on {} in {k} cases: {ok} returned fmi2OK, {ok_steps} of them fmi2DoStep",
        fmu.id()
    );
    made
}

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

    let fmus = [Fmu::load(plant::ID), Fmu::load(controller::ID)];
    let started = Instant::now();
    let mut made = 0;
    for (i, fmu) in fmus.iter().enumerate() {
        let n = fuzz_fmu(fmu, seed, i as u64, total.div_ceil(2), only_case, &progress);
        made += n;
    }
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "fuzz: {made} calls in {secs:.2} s ({:.0} calls/s), seed {seed:#x}",
        made as f64 / secs
    );
    if only_case.is_none() {
        assert!(made >= total, "only {made} of {total} calls made");
    }
}

// ---- the FMI 3.0 ABI ---------------------------------------------------------------------

/// Issue 13: the same through the FMI 3.0 ABI of the packaged FMI 3.0 FMUs: random sequences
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
mod fmi3 {
    use super::{CASE_LEN, DEFAULT_CALLS, DEFAULT_SEED, Rng, env_u64, mix, watchdog};
    use fmi::fmi3::schema::{
        AbstractVariableTrait, ArrayableVariableTrait, Causality, Dimension, Variable,
    };
    use fmi::traits::FmiImport;
    use std::ffi::{CStr, CString, c_char};
    use std::sync::Arc;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::time::{Duration, Instant};
    use uuv_fmu_tests::fmi3::{Fmu3, FmuState3, Instance3, VarType, sys};
    use uuv_fmu_tests::{
        DISCARD, ERROR, FATAL, OK, PANIC_ON_STEP_INSTANCE_NAME, Status, WARNING, controller, plant,
    };

    static CURRENT_CASE: AtomicU64 = AtomicU64::new(0);
    const STATUSES: [Status; 5] = [OK, WARNING, DISCARD, ERROR, FATAL];
    /// Elements after each output array that the FMU must not touch.
    const GUARD: usize = 3;
    const GUARD_F64: u64 = 0x7ff8_dead_beef_f00d;
    const GUARD_I32: i32 = 0x5a5a_5a5a;
    const GUARD_U8: u8 = 0xa5;
    /// The steps of the end-of-case check.
    const CHECK_STEPS: usize = 3;
    const H: f64 = 1e-3;

    fn name3(s: Status) -> &'static str {
        match s {
            OK => "fmi3OK",
            WARNING => "fmi3Warning",
            DISCARD => "fmi3Discard",
            ERROR => "fmi3Error",
            FATAL => "fmi3Fatal",
            _ => "<invalid fmi3Status>",
        }
    }

    /// A variable of the FMU's FMI 3.0 model description.
    #[derive(Clone, Copy, Debug)]
    struct Var {
        vr: u32,
        t: VarType,
        len: usize,
        /// An input or a parameter (settable in some state).
        settable: bool,
    }

    fn variables(fmu: &Fmu3) -> Vec<Var> {
        let md = fmu.import().model_description();
        md.model_variables
            .variables
            .iter()
            .filter_map(|v| {
                let (t, dims, a): (VarType, &[Dimension], &dyn AbstractVariableTrait) = match v {
                    Variable::Float64(x) => (
                        VarType::Real,
                        x.dimensions(),
                        x as &dyn AbstractVariableTrait,
                    ),
                    Variable::Int32(x) => (
                        VarType::Integer,
                        x.dimensions(),
                        x as &dyn AbstractVariableTrait,
                    ),
                    Variable::Boolean(x) => (
                        VarType::Boolean,
                        x.dimensions(),
                        x as &dyn AbstractVariableTrait,
                    ),
                    Variable::String(x) => (
                        VarType::String,
                        x.dimensions(),
                        x as &dyn AbstractVariableTrait,
                    ),
                    _ => return None,
                };
                let len: u64 = dims
                    .iter()
                    .map(|d| d.as_fixed().expect("fixed dimensions"))
                    .product();
                let settable = matches!(a.causality(), Causality::Input | Causality::Parameter);
                (a.causality() != Causality::Independent).then_some(Var {
                    vr: a.value_reference(),
                    t,
                    len: len as usize,
                    settable,
                })
            })
            .collect()
    }

    /// A held FMU state with the instance time and start time it was taken at (an FMU
    /// state restores both: fmi3ExitInitializationMode of a state taken in Initialization
    /// Mode starts at its start time).
    struct Held {
        state: FmuState3,
        time: (f64, f64),
    }

    struct Case<'a> {
        fmu: &'a Fmu3,
        vars: &'a [Var],
        /// Every Float64 value after [`CHECK_STEPS`] steps of a fresh instance.
        fresh: &'a [f64],
        rng: Rng,
        seed: u64,
        case: u64,
        trace: bool,
        inst: Option<Instance3>,
        panic_instance: bool,
        /// The host's model of the instance time.
        time: f64,
        start: f64,
        states: Vec<Held>,
        blobs: Vec<(Vec<u8>, (f64, f64))>,
        calls: u64,
        ok: u64,
        ok_steps: u64,
        progress: Arc<AtomicU64>,
    }

    /// Every Float64 variable's values (`time` first), after a reset or instantiation,
    /// initialization at 0 and [`CHECK_STEPS`] steps; `Err` with the failed call.
    fn check_run(i: &Instance3, all_f64: &[u32], n: usize) -> Result<Vec<f64>, String> {
        let s = i.enter_init(0.0, None);
        if s != OK {
            return Err(format!("fmi3EnterInitializationMode -> {}", name3(s)));
        }
        let s = i.exit_init();
        if s != OK {
            return Err(format!("fmi3ExitInitializationMode -> {}", name3(s)));
        }
        for k in 0..CHECK_STEPS {
            let (s, _) = i.do_step(k as f64 * H, H);
            if s != OK {
                return Err(format!("fmi3DoStep #{k} -> {}", name3(s)));
            }
        }
        let mut out = vec![0.0; n];
        let s = i.get_float64(all_f64, &mut out);
        if s != OK {
            return Err(format!("fmi3GetFloat64(all) -> {}", name3(s)));
        }
        Ok(out)
    }

    fn all_float64(vars: &[Var]) -> (Vec<u32>, usize) {
        let mut vrs = vec![0];
        let mut n = 1;
        for v in vars.iter().filter(|v| v.t == VarType::Real) {
            vrs.push(v.vr);
            n += v.len;
        }
        (vrs, n)
    }

    impl Case<'_> {
        fn fail(&self, what: &str) -> ! {
            let log = self
                .inst
                .as_ref()
                .map(|i| i.log().dump())
                .unwrap_or_default();
            let tail: Vec<&str> = log.lines().rev().take(40).collect();
            panic!(
                "FMI 3.0 fuzz failure on {} (seed {:#x}, case {}, call {}): {what}\n\
                 replay: UUV_FUZZ_SEED={:#x} UUV_FUZZ_CASE={} UUV_FUZZ_TRACE=1 cargo test -p uuv-fmu-tests --test fuzz fmi3 -- --nocapture\n\
                 instance log (last 40 lines):\n{}",
                self.fmu.id(),
                self.seed,
                self.case,
                self.calls,
                self.seed,
                self.case,
                tail.into_iter().rev().collect::<Vec<_>>().join("\n")
            )
        }

        /// Counts a call and checks its status.
        fn check(&mut self, func: &str, s: Status) -> Status {
            self.calls += 1;
            self.progress.fetch_add(1, Ordering::Relaxed);
            if self.trace {
                eprintln!("  #{} {func} -> {}", self.calls, name3(s));
            }
            self.ok += u64::from(s == OK);
            if !STATUSES.contains(&s) {
                self.fail(&format!("{func} returned {s} ({})", name3(s)));
            }
            if s == FATAL && !self.panic_instance {
                self.fail(&format!(
                    "{func} returned fmi3Fatal (a panic inside the FMU)"
                ));
            }
            s
        }

        fn inst(&self) -> &Instance3 {
            self.inst.as_ref().expect("live instance")
        }

        fn c(&self) -> sys::fmi3Instance {
            self.inst().instance()
        }

        /// fmi3InstantiateCoSimulation with random (often bad) arguments until one succeeds.
        fn instantiate(&mut self) {
            loop {
                let mut args = self.fmu.args(&format!("fuzz3-{}", self.case));
                let mut expect_null = false;
                match self.rng.below(20) {
                    0 => {
                        args.token = Some("{00000000-0000-0000-0000-000000000000}".into());
                        expect_null = true;
                    }
                    1 => {
                        args.token = None;
                        expect_null = true;
                    }
                    2 => {
                        args.name = Some(String::new());
                        expect_null = true;
                    }
                    3 => {
                        args.name = None;
                        expect_null = true;
                    }
                    4 => {
                        args.event_mode_used = true;
                        expect_null = true;
                    }
                    5 => {
                        args.required_intermediate =
                            (0..1 + self.rng.below(3)).map(|_| self.rng.vr()).collect();
                        expect_null = true;
                    }
                    6 => args.logger = false,
                    7 => {
                        args.resource_path = self
                            .rng
                            .pick(&[
                                None,
                                Some(""),
                                Some("/nonexistent dir/"),
                                Some("file:///x/resources/"),
                                Some("\u{1}\u{2}\u{ff}"),
                            ])
                            .map(str::to_owned);
                    }
                    8 => args.name = Some(PANIC_ON_STEP_INSTANCE_NAME.into()),
                    9 => args.name = Some("x%s%n#1001#%d".repeat(200)),
                    _ => {}
                }
                if expect_null && self.rng.pct(20) {
                    args.logger = false;
                }
                args.logging_on = self.rng.pct(30);
                let panic = args.name.as_deref() == Some(PANIC_ON_STEP_INSTANCE_NAME);
                self.calls += 1;
                self.progress.fetch_add(1, Ordering::Relaxed);
                match self.fmu.instantiate_with(args) {
                    Ok(i) => {
                        if expect_null {
                            self.fail("fmi3InstantiateCoSimulation accepted invalid arguments");
                        }
                        self.inst = Some(i);
                        self.panic_instance = panic;
                        self.time = 0.0;
                        self.start = 0.0;
                        if self.rng.pct(60) {
                            let i = self.inst();
                            let (s1, s2) = (i.enter_init(0.0, None), i.exit_init());
                            self.check("fmi3EnterInitializationMode", s1);
                            self.check("fmi3ExitInitializationMode", s2);
                        }
                        return;
                    }
                    Err(_) if expect_null => {}
                    Err(log) => self.fail(&format!(
                        "fmi3InstantiateCoSimulation returned NULL for valid arguments:\n{}",
                        log.dump()
                    )),
                }
            }
        }

        fn free_states(&mut self) {
            for mut h in std::mem::take(&mut self.states) {
                let s = self.inst().free_fmu_state(&mut h.state);
                self.check("fmi3FreeFMUState", s);
                // Freeing a state is allowed in every state, Fatal included.
                if s != OK || !h.state.0.is_null() {
                    self.fail(&format!("fmi3FreeFMUState -> {}", name3(s)));
                }
            }
        }

        /// Reset, re-run and compare with a fresh instance; then free everything.
        fn finish(&mut self) {
            self.free_states();
            if !self.panic_instance {
                let s = self.inst().reset();
                if self.check("fmi3Reset", s) != OK {
                    self.fail(&format!("fmi3Reset at the end -> {}", name3(s)));
                }
                let (vrs, n) = all_float64(self.vars);
                match check_run(self.inst(), &vrs, n) {
                    Err(e) => self.fail(&format!("after fmi3Reset: {e}")),
                    Ok(v) => {
                        if let Some(k) = (0..n).find(|&k| v[k].to_bits() != self.fresh[k].to_bits())
                        {
                            self.fail(&format!(
                                "after fmi3Reset and {CHECK_STEPS} steps, Float64 value #{k} is {} \
                                 where a fresh instance has {}",
                                v[k], self.fresh[k]
                            ));
                        }
                    }
                }
                self.calls += 2 + CHECK_STEPS as u64 + 1;
            }
            self.inst = None;
            self.calls += 1;
        }

        /// A value reference for a function of type `t`: mostly a variable of that type,
        /// sometimes of another type, `time`, inside an array, or far out.
        fn vr_for(&mut self, t: VarType) -> u32 {
            match self.rng.below(20) {
                0 => 0,
                1 => self
                    .rng
                    .pick(&[u32::MAX, 1 << 31, 999, 1999, 5000, 1_000_000]),
                2 => self.rng.next() as u32,
                3 => {
                    let arrays: Vec<Var> =
                        self.vars.iter().filter(|v| v.len > 1).copied().collect();
                    if arrays.is_empty() {
                        self.rng.vr()
                    } else {
                        let a = arrays[self.rng.below(arrays.len())];
                        a.vr + 1 + self.rng.below(a.len - 1) as u32
                    }
                }
                4..=6 => self.vars[self.rng.below(self.vars.len())].vr,
                _ => {
                    let settable = self.rng.pct(50);
                    let of_t: Vec<Var> = self
                        .vars
                        .iter()
                        .filter(|v| v.t == t && (!settable || v.settable))
                        .copied()
                        .collect();
                    if of_t.is_empty() {
                        self.rng.vr()
                    } else {
                        of_t[self.rng.below(of_t.len())].vr
                    }
                }
            }
        }

        fn vrs_for(&mut self, t: VarType) -> Vec<u32> {
            let n = match self.rng.below(10) {
                0 => 0,
                1 => 20 + self.rng.below(60),
                _ => 1 + self.rng.below(6),
            };
            (0..n).map(|_| self.vr_for(t)).collect()
        }

        /// The number of values `vrs` hold for type `t`, if they are all valid (`time` counts
        /// for Float64 gets only).
        fn count(&self, t: VarType, vrs: &[u32], get: bool) -> Option<usize> {
            let mut n = 0;
            for &vr in vrs {
                if vr == 0 && t == VarType::Real && get {
                    n += 1;
                } else {
                    n += self.vars.iter().find(|v| v.vr == vr && v.t == t)?.len;
                }
            }
            Some(n)
        }

        /// `nValues` for `vrs`: mostly right, sometimes off.
        fn n_values(&mut self, t: VarType, vrs: &[u32], get: bool) -> usize {
            let exact = self.count(t, vrs, get).unwrap_or(vrs.len());
            match self.rng.below(12) {
                0 => exact + 1,
                1 => exact.saturating_sub(1),
                2 => self.rng.below(30),
                _ => exact,
            }
        }

        /// A pointer to `v`, or NULL (sometimes, and only then) when `n > 0`.
        fn ptr<T>(&mut self, v: &[T], n: usize) -> *const T {
            if n > 0 && self.rng.pct(6) {
                std::ptr::null()
            } else {
                v.as_ptr()
            }
        }
        fn ptr_mut<T>(&mut self, v: &mut [T], n: usize) -> *mut T {
            if n > 0 && self.rng.pct(6) {
                std::ptr::null_mut()
            } else {
                v.as_mut_ptr()
            }
        }

        /// An OK get or set must have had valid arguments.
        fn check_valid(&self, func: &str, t: VarType, vrs: &[u32], n: usize, get: bool) {
            if self.count(t, vrs, get) != Some(n) {
                self.fail(&format!(
                    "{func}({vrs:?}, nValues = {n}) returned OK for invalid arguments"
                ));
            }
        }

        fn step_size(&mut self) -> f64 {
            match self.rng.below(12) {
                0 => self.rng.pick(&[0.0, -0.0, -1e-3, -1.0]),
                1 => self.rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
                2 => self.rng.pick(&[5e-324, 1e-300, 1e300, f64::MAX]),
                3 => self.rng.unit() * 0.5,
                _ => self.rng.pick(&[1e-3, 2e-3, 1e-2, 0.05]),
            }
        }

        fn corrupt(&mut self, mut b: Vec<u8>) -> Vec<u8> {
            match self.rng.below(8) {
                0 => b.truncate(self.rng.below(b.len() + 1)),
                1 if !b.is_empty() => {
                    let i = self.rng.below(b.len());
                    b[i] ^= 1 << self.rng.below(8);
                }
                2 if !b.is_empty() => {
                    let i = self.rng.below(b.len());
                    b[i] = self.rng.next() as u8;
                }
                3 => b.extend((0..1 + self.rng.below(16)).map(|_| self.rng.next() as u8)),
                4 => {
                    b = (0..self.rng.below(200))
                        .map(|_| self.rng.next() as u8)
                        .collect()
                }
                5 => b.clear(),
                _ => {}
            }
            b
        }

        fn get_float64(&mut self) {
            let vrs = self.vrs_for(VarType::Real);
            let n = self.n_values(VarType::Real, &vrs, true);
            let mut out = vec![f64::from_bits(GUARD_F64); n + GUARD];
            let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
            let c = self.c();
            // SAFETY: `vrs` has vrs.len() and `out` n + GUARD elements (or NULL).
            let s = unsafe { self.fmu.binding().fmi3GetFloat64(c, pv, vrs.len(), po, n) };
            if out[n..].iter().any(|x| x.to_bits() != GUARD_F64) {
                self.fail(&format!("fmi3GetFloat64({vrs:?}, {n}) wrote past nValues"));
            }
            if self.check("fmi3GetFloat64", s) != OK {
                return;
            }
            self.check_valid("fmi3GetFloat64", VarType::Real, &vrs, n, true);
            if let Some(x) = out[..n].iter().find(|x| !x.is_finite()) {
                self.fail(&format!("fmi3GetFloat64({vrs:?}) OK with a value {x}"));
            }
            let mut k = 0;
            for &vr in &vrs {
                if vr == 0 && out[k].to_bits() != self.time.to_bits() {
                    self.fail(&format!(
                        "fmi3GetFloat64(time) = {:e}, but the instance should be at {:e}",
                        out[k], self.time
                    ));
                }
                k += self.count(VarType::Real, &[vr], true).unwrap();
            }
        }

        fn set_float64(&mut self) {
            let vrs = self.vrs_for(VarType::Real);
            let n = self.n_values(VarType::Real, &vrs, false);
            let vals: Vec<f64> = (0..n)
                .map(|_| {
                    if self.rng.pct(50) {
                        (self.rng.unit() - 0.5) * 2.0
                    } else {
                        self.rng.real()
                    }
                })
                .collect();
            let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&vals, n));
            if self.trace {
                eprintln!("  fmi3SetFloat64({vrs:?}, {vals:?}) ...");
            }
            let c = self.c();
            // SAFETY: arrays of the counts passed (or NULL).
            let s = unsafe { self.fmu.binding().fmi3SetFloat64(c, pv, vrs.len(), px, n) };
            if self.check("fmi3SetFloat64", s) == OK {
                self.check_valid("fmi3SetFloat64", VarType::Real, &vrs, n, false);
            }
        }

        fn int32(&mut self, set: bool) {
            let vrs = self.vrs_for(VarType::Integer);
            let n = self.n_values(VarType::Integer, &vrs, !set);
            let b = self.fmu.binding();
            let c = self.c();
            let s = if set {
                let vals: Vec<i32> = (0..n).map(|_| self.rng.integer()).collect();
                let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&vals, n));
                // SAFETY: arrays of the counts passed (or NULL).
                unsafe { b.fmi3SetInt32(c, pv, vrs.len(), px, n) }
            } else {
                let mut out = vec![GUARD_I32; n + GUARD];
                let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
                // SAFETY: arrays of the counts passed, `out` with guard elements (or NULL).
                let s = unsafe { b.fmi3GetInt32(c, pv, vrs.len(), po, n) };
                if out[n..].iter().any(|&x| x != GUARD_I32) {
                    self.fail("fmi3GetInt32 wrote past nValues");
                }
                s
            };
            let func = if set { "fmi3SetInt32" } else { "fmi3GetInt32" };
            if self.check(func, s) == OK {
                self.check_valid(func, VarType::Integer, &vrs, n, !set);
            }
        }

        fn boolean(&mut self, set: bool) {
            let vrs = self.vrs_for(VarType::Boolean);
            let n = self.n_values(VarType::Boolean, &vrs, !set);
            let b = self.fmu.binding();
            let c = self.c();
            let s = if set {
                // Only 0 and 1: any other byte is not a C `bool` (the host's undefined
                // behaviour, not the FMU's).
                let vals: Vec<bool> = (0..n).map(|_| self.rng.pct(50)).collect();
                let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&vals, n));
                // SAFETY: arrays of the counts passed (or NULL).
                unsafe { b.fmi3SetBoolean(c, pv, vrs.len(), px, n) }
            } else {
                // Bytes, so that whatever the FMU writes can be inspected soundly.
                let mut out = vec![GUARD_U8; n + GUARD];
                let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
                // SAFETY: arrays of the counts passed (or NULL); the FMU writes `bool`s
                // into bytes, which are read back as bytes.
                let s = unsafe { b.fmi3GetBoolean(c, pv, vrs.len(), po.cast(), n) };
                if out[n..].iter().any(|&x| x != GUARD_U8) {
                    self.fail("fmi3GetBoolean wrote past nValues");
                }
                if s == OK && out[..n].iter().any(|&x| x > 1) {
                    self.fail(&format!("fmi3GetBoolean returned {:?}", &out[..n]));
                }
                s
            };
            let func = if set {
                "fmi3SetBoolean"
            } else {
                "fmi3GetBoolean"
            };
            if self.check(func, s) == OK {
                self.check_valid(func, VarType::Boolean, &vrs, n, !set);
            }
        }

        fn string(&mut self, set: bool) {
            let vrs = self.vrs_for(VarType::String);
            let n = self.n_values(VarType::String, &vrs, !set);
            let b = self.fmu.binding();
            let c = self.c();
            let s = if set {
                let cs: Vec<CString> = (0..n)
                    .map(|_| {
                        CString::new(self.rng.pick(&["", "x", "%s%n", "#1000#", "label"])).unwrap()
                    })
                    .collect();
                let strs: Vec<sys::fmi3String> = cs
                    .iter()
                    .map(|s| {
                        if self.rng.pct(10) {
                            std::ptr::null()
                        } else {
                            s.as_ptr()
                        }
                    })
                    .collect();
                let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&strs, n));
                // SAFETY: arrays of the counts passed (or NULL); strings NULL or live.
                unsafe { b.fmi3SetString(c, pv, vrs.len(), px, n) }
            } else {
                let guard = std::ptr::dangling::<c_char>();
                let mut out: Vec<sys::fmi3String> = vec![guard; n + GUARD];
                let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
                // SAFETY: arrays of the counts passed (or NULL).
                let s = unsafe { b.fmi3GetString(c, pv, vrs.len(), po, n) };
                if out[n..].iter().any(|&p| p != guard) {
                    self.fail("fmi3GetString wrote past nValues");
                }
                if s == OK {
                    for &p in &out[..n] {
                        if p.is_null() || p == guard {
                            self.fail("fmi3GetString OK without a string");
                        }
                        // SAFETY: non-NULL, valid until the next call on this instance.
                        let _ = unsafe { CStr::from_ptr(p) }.to_bytes().len();
                    }
                }
                s
            };
            let func = if set {
                "fmi3SetString"
            } else {
                "fmi3GetString"
            };
            if self.check(func, s) == OK {
                self.check_valid(func, VarType::String, &vrs, n, !set);
            }
        }

        /// A get or set of a type the FMUs have no variables of.
        fn no_such_type(&mut self) {
            let vrs = self.vrs_for(VarType::Real);
            let nvr = vrs.len();
            let n = if self.rng.pct(80) {
                nvr
            } else {
                self.rng.below(10)
            };
            let m = n.max(nvr) + GUARD;
            let pv = self.ptr(&vrs, nvr);
            let b = self.fmu.binding();
            let c = self.c();
            let (mut f32s, mut i8s, mut u8s) = (vec![0f32; m], vec![0i8; m], vec![0u8; m]);
            let (mut i16s, mut u16s) = (vec![0i16; m], vec![0u16; m]);
            let (mut u32s, mut i64s, mut u64s) = (vec![0u32; m], vec![0i64; m], vec![0u64; m]);
            let mut sizes = vec![0usize; m];
            let mut bins: Vec<sys::fmi3Binary> = vec![std::ptr::null(); m];
            let mut clocks = vec![false; m];
            let k = self.rng.below(28);
            // SAFETY: every array has at least max(nvr, nValues) elements (or is NULL);
            // these functions read only the value references.
            let (func, s) = unsafe {
                match k {
                    0 => (
                        "fmi3GetFloat32",
                        b.fmi3GetFloat32(c, pv, nvr, f32s.as_mut_ptr(), n),
                    ),
                    1 => (
                        "fmi3SetFloat32",
                        b.fmi3SetFloat32(c, pv, nvr, f32s.as_ptr(), n),
                    ),
                    2 => (
                        "fmi3GetInt8",
                        b.fmi3GetInt8(c, pv, nvr, i8s.as_mut_ptr(), n),
                    ),
                    3 => ("fmi3SetInt8", b.fmi3SetInt8(c, pv, nvr, i8s.as_ptr(), n)),
                    4 => (
                        "fmi3GetUInt8",
                        b.fmi3GetUInt8(c, pv, nvr, u8s.as_mut_ptr(), n),
                    ),
                    5 => ("fmi3SetUInt8", b.fmi3SetUInt8(c, pv, nvr, u8s.as_ptr(), n)),
                    6 => (
                        "fmi3GetInt16",
                        b.fmi3GetInt16(c, pv, nvr, i16s.as_mut_ptr(), n),
                    ),
                    7 => ("fmi3SetInt16", b.fmi3SetInt16(c, pv, nvr, i16s.as_ptr(), n)),
                    8 => (
                        "fmi3GetUInt16",
                        b.fmi3GetUInt16(c, pv, nvr, u16s.as_mut_ptr(), n),
                    ),
                    9 => (
                        "fmi3SetUInt16",
                        b.fmi3SetUInt16(c, pv, nvr, u16s.as_ptr(), n),
                    ),
                    10 => (
                        "fmi3GetUInt32",
                        b.fmi3GetUInt32(c, pv, nvr, u32s.as_mut_ptr(), n),
                    ),
                    11 => (
                        "fmi3SetUInt32",
                        b.fmi3SetUInt32(c, pv, nvr, u32s.as_ptr(), n),
                    ),
                    12 => (
                        "fmi3GetInt64",
                        b.fmi3GetInt64(c, pv, nvr, i64s.as_mut_ptr(), n),
                    ),
                    13 => ("fmi3SetInt64", b.fmi3SetInt64(c, pv, nvr, i64s.as_ptr(), n)),
                    14 => (
                        "fmi3GetUInt64",
                        b.fmi3GetUInt64(c, pv, nvr, u64s.as_mut_ptr(), n),
                    ),
                    15 => (
                        "fmi3SetUInt64",
                        b.fmi3SetUInt64(c, pv, nvr, u64s.as_ptr(), n),
                    ),
                    16 => (
                        "fmi3GetBinary",
                        b.fmi3GetBinary(c, pv, nvr, sizes.as_mut_ptr(), bins.as_mut_ptr(), n),
                    ),
                    17 => (
                        "fmi3SetBinary",
                        b.fmi3SetBinary(c, pv, nvr, sizes.as_ptr(), bins.as_ptr(), n),
                    ),
                    18 => (
                        "fmi3GetClock",
                        b.fmi3GetClock(c, pv, nvr, clocks.as_mut_ptr()),
                    ),
                    19 => ("fmi3SetClock", b.fmi3SetClock(c, pv, nvr, clocks.as_ptr())),
                    20 => (
                        "fmi3GetIntervalDecimal",
                        b.fmi3GetIntervalDecimal(
                            c,
                            pv,
                            nvr,
                            vec![0.0; m].as_mut_ptr(),
                            u32s.as_mut_ptr(),
                        ),
                    ),
                    21 => (
                        "fmi3GetIntervalFraction",
                        b.fmi3GetIntervalFraction(
                            c,
                            pv,
                            nvr,
                            u64s.as_mut_ptr(),
                            vec![0u64; m].as_mut_ptr(),
                            u32s.as_mut_ptr(),
                        ),
                    ),
                    22 => (
                        "fmi3GetShiftDecimal",
                        b.fmi3GetShiftDecimal(c, pv, nvr, vec![0.0; m].as_mut_ptr()),
                    ),
                    23 => (
                        "fmi3GetShiftFraction",
                        b.fmi3GetShiftFraction(
                            c,
                            pv,
                            nvr,
                            u64s.as_mut_ptr(),
                            vec![0u64; m].as_mut_ptr(),
                        ),
                    ),
                    24 => (
                        "fmi3SetIntervalDecimal",
                        b.fmi3SetIntervalDecimal(c, pv, nvr, vec![1.0; m].as_ptr()),
                    ),
                    25 => (
                        "fmi3SetIntervalFraction",
                        b.fmi3SetIntervalFraction(
                            c,
                            pv,
                            nvr,
                            u64s.as_ptr(),
                            vec![1u64; m].as_ptr(),
                        ),
                    ),
                    26 => (
                        "fmi3SetShiftDecimal",
                        b.fmi3SetShiftDecimal(c, pv, nvr, vec![1.0; m].as_ptr()),
                    ),
                    _ => (
                        "fmi3SetShiftFraction",
                        b.fmi3SetShiftFraction(c, pv, nvr, u64s.as_ptr(), vec![1u64; m].as_ptr()),
                    ),
                }
            };
            // Get/SetClock are those of a type without variables (OK for no references); the
            // interval and shift functions do not apply at all (no clocks).
            let ok_if_empty = k < 20;
            if self.check(func, s) == OK && !(ok_if_empty && nvr == 0) {
                self.fail(&format!("{func} with {nvr} value references returned OK"));
            }
        }

        /// A function that does not apply to these FMUs: always fmi3Error.
        fn not_applicable(&mut self) {
            let b = self.fmu.binding();
            let c = self.c();
            let n = self.rng.below(4);
            let vrs: Vec<u32> = (0..n).map(|_| self.vr_for(VarType::Real)).collect();
            let mut f = vec![0.0; n + GUARD];
            let mut z = vec![0usize; n + GUARD];
            let mut z2 = vec![0usize; n + GUARD];
            let seed = vec![1.0; n + GUARD];
            let mut vr_out = vec![0u32; n + GUARD];
            let mut kinds: Vec<sys::fmi3DependencyKind> = vec![0; n + GUARD];
            let (mut b1, mut b2, mut b3, mut b4, mut b5) = (false, false, false, false, false);
            let mut t = 0.0;
            let orders = vec![1i32; n + GUARD];
            let x = self.rng.real();
            // SAFETY: every array has at least the count passed; out-pointers point to locals.
            let (func, s) = unsafe {
                match self.rng.below(20) {
                    0 => ("fmi3EnterEventMode", b.fmi3EnterEventMode(c)),
                    1 => (
                        "fmi3EnterConfigurationMode",
                        b.fmi3EnterConfigurationMode(c),
                    ),
                    2 => ("fmi3ExitConfigurationMode", b.fmi3ExitConfigurationMode(c)),
                    3 => ("fmi3EnterStepMode", b.fmi3EnterStepMode(c)),
                    4 => (
                        "fmi3EnterContinuousTimeMode",
                        b.fmi3EnterContinuousTimeMode(c),
                    ),
                    5 => (
                        "fmi3EvaluateDiscreteStates",
                        b.fmi3EvaluateDiscreteStates(c),
                    ),
                    6 => (
                        "fmi3UpdateDiscreteStates",
                        b.fmi3UpdateDiscreteStates(
                            c, &mut b1, &mut b2, &mut b3, &mut b4, &mut b5, &mut t,
                        ),
                    ),
                    7 => (
                        "fmi3CompletedIntegratorStep",
                        b.fmi3CompletedIntegratorStep(c, true, &mut b1, &mut b2),
                    ),
                    8 => ("fmi3SetTime", b.fmi3SetTime(c, x)),
                    9 => (
                        "fmi3SetContinuousStates",
                        b.fmi3SetContinuousStates(c, f.as_ptr(), n),
                    ),
                    10 => (
                        "fmi3GetContinuousStateDerivatives",
                        b.fmi3GetContinuousStateDerivatives(c, f.as_mut_ptr(), n),
                    ),
                    11 => (
                        "fmi3GetEventIndicators",
                        b.fmi3GetEventIndicators(c, f.as_mut_ptr(), n),
                    ),
                    12 => (
                        "fmi3GetContinuousStates",
                        b.fmi3GetContinuousStates(c, f.as_mut_ptr(), n),
                    ),
                    13 => (
                        "fmi3GetNominalsOfContinuousStates",
                        b.fmi3GetNominalsOfContinuousStates(c, f.as_mut_ptr(), n),
                    ),
                    14 => (
                        "fmi3GetNumberOfEventIndicators",
                        b.fmi3GetNumberOfEventIndicators(c, z.as_mut_ptr()),
                    ),
                    15 => (
                        "fmi3GetNumberOfContinuousStates",
                        b.fmi3GetNumberOfContinuousStates(c, z.as_mut_ptr()),
                    ),
                    16 => (
                        "fmi3GetDirectionalDerivative",
                        b.fmi3GetDirectionalDerivative(
                            c,
                            vrs.as_ptr(),
                            n,
                            vrs.as_ptr(),
                            n,
                            seed.as_ptr(),
                            n,
                            f.as_mut_ptr(),
                            n,
                        ),
                    ),
                    17 => (
                        "fmi3GetAdjointDerivative",
                        b.fmi3GetAdjointDerivative(
                            c,
                            vrs.as_ptr(),
                            n,
                            vrs.as_ptr(),
                            n,
                            seed.as_ptr(),
                            n,
                            f.as_mut_ptr(),
                            n,
                        ),
                    ),
                    18 => {
                        let dep = vrs.first().copied().unwrap_or(1000);
                        if self.rng.pct(50) {
                            (
                                "fmi3GetNumberOfVariableDependencies",
                                b.fmi3GetNumberOfVariableDependencies(c, dep, z.as_mut_ptr()),
                            )
                        } else {
                            (
                                "fmi3GetVariableDependencies",
                                b.fmi3GetVariableDependencies(
                                    c,
                                    dep,
                                    z.as_mut_ptr(),
                                    vr_out.as_mut_ptr(),
                                    z2.as_mut_ptr(),
                                    kinds.as_mut_ptr(),
                                    n,
                                ),
                            )
                        }
                    }
                    _ => {
                        if self.rng.pct(50) {
                            (
                                "fmi3GetOutputDerivatives",
                                b.fmi3GetOutputDerivatives(
                                    c,
                                    vrs.as_ptr(),
                                    n,
                                    orders.as_ptr(),
                                    f.as_mut_ptr(),
                                    n,
                                ),
                            )
                        } else {
                            (
                                "fmi3ActivateModelPartition",
                                b.fmi3ActivateModelPartition(
                                    c,
                                    vrs.first().copied().unwrap_or(0),
                                    x,
                                ),
                            )
                        }
                    }
                }
            };
            if self.check(func, s) != ERROR {
                self.fail(&format!("{func} returned {}", name3(s)));
            }
        }

        fn do_step(&mut self) {
            let t = if self.rng.pct(85) {
                self.time
            } else if self.rng.pct(50) {
                self.time + self.rng.pick(&[1e-12, -1e-12, 1e-3, -1e-3, 1.0])
            } else {
                self.rng.real()
            };
            let h = self.step_size();
            let no_prior = self.rng.pct(50);
            let null_out = self.rng.pct(3);
            let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
            let p = |r: &mut bool| -> *mut bool { if null_out { std::ptr::null_mut() } else { r } };
            let (pe, pt, pr) = (p(&mut ev), p(&mut term), p(&mut early));
            if self.trace {
                eprintln!("  fmi3DoStep(t = {t:e}, h = {h:e}) ...");
            }
            let c = self.c();
            let started = Instant::now();
            // SAFETY: out-pointers to locals (or NULL, which the FMU must refuse).
            let s = unsafe {
                self.fmu
                    .binding()
                    .fmi3DoStep(c, t, h, no_prior, pe, pt, pr, &mut last)
            };
            let dt = started.elapsed();
            if dt > Duration::from_secs(5) {
                eprintln!(
                    "fuzz: slow fmi3DoStep(t = {t}, h = {h}) took {:.1} s (seed {:#x}, case {})",
                    dt.as_secs_f64(),
                    self.seed,
                    self.case
                );
            }
            let s = self.check("fmi3DoStep", s);
            if matches!(s, OK | WARNING) {
                self.ok_steps += u64::from(s == OK);
                self.time = t + h;
            }
            if self.panic_instance && s == OK {
                self.fail("the panic-on-step instance stepped without panicking");
            }
            if null_out {
                if s != ERROR {
                    self.fail(&format!(
                        "fmi3DoStep with NULL out-arguments -> {}",
                        name3(s)
                    ));
                }
                return;
            }
            let what = format!(
                "fmi3DoStep(t = {t:e}, h = {h:e}) -> {}: eventHandlingNeeded = {ev}, \
                 terminateSimulation = {term}, earlyReturn = {early}, lastSuccessfulTime = {last:e} \
                 (instance time {:e})",
                name3(s),
                self.time
            );
            if ev || early || last.to_bits() != self.time.to_bits() {
                self.fail(&what);
            }
            if (matches!(s, OK | WARNING) && term) || (matches!(s, DISCARD | FATAL) && !term) {
                self.fail(&what);
            }
        }

        fn one_call(&mut self) {
            let f = self.rng.below(44);
            let b = self.fmu.binding();
            let c = self.c();
            match f {
                0 => {
                    // SAFETY: no arguments; a static string.
                    let p = unsafe { b.fmi3GetVersion() };
                    self.calls += 1;
                    // SAFETY: non-NULL checked, NUL-terminated per the standard.
                    if p.is_null() || unsafe { CStr::from_ptr(p) } != c"3.0" {
                        self.fail("fmi3GetVersion");
                    }
                }
                1 => {
                    let names = [
                        "logEvents",
                        "logStatusError",
                        "logAll",
                        "logStatusWarning",
                        "nonsense",
                        "",
                    ];
                    let n = self.rng.below(4);
                    let cs: Vec<CString> = (0..n)
                        .map(|_| CString::new(self.rng.pick(&names)).unwrap())
                        .collect();
                    let mut ptrs: Vec<*const c_char> = cs.iter().map(|s| s.as_ptr()).collect();
                    if n > 0 && self.rng.pct(10) {
                        let i = self.rng.below(n);
                        ptrs[i] = std::ptr::null();
                    }
                    let p = self.ptr(&ptrs, n);
                    let on = self.rng.pct(50);
                    // SAFETY: `ptrs` has n entries (or NULL), each NULL or a live C string.
                    let s = unsafe { b.fmi3SetDebugLogging(c, on, n, p) };
                    self.check("fmi3SetDebugLogging", s);
                }
                2 => {
                    self.finish();
                    self.instantiate();
                }
                3 => {
                    let start = if self.rng.pct(80) {
                        self.rng.pick(&[0.0, 0.0, 1.0, 10.0])
                    } else {
                        self.rng.real()
                    };
                    let stop_defined = self.rng.pct(50);
                    let stop = if self.rng.pct(60) {
                        start + self.rng.unit() * 2.0
                    } else {
                        self.rng.real()
                    };
                    let (tol_defined, tol) = (self.rng.pct(30), self.rng.real());
                    // SAFETY: plain values.
                    let s = unsafe {
                        b.fmi3EnterInitializationMode(
                            c,
                            tol_defined,
                            tol,
                            start,
                            stop_defined,
                            stop,
                        )
                    };
                    if self.check("fmi3EnterInitializationMode", s) == OK {
                        self.start = start;
                        self.time = start;
                    }
                }
                4 | 5 => {
                    // SAFETY: plain call.
                    let s = unsafe { b.fmi3ExitInitializationMode(c) };
                    if matches!(self.check("fmi3ExitInitializationMode", s), OK | WARNING) {
                        self.time = self.start;
                    }
                }
                6 => {
                    // SAFETY: plain call.
                    let s = unsafe { b.fmi3Terminate(c) };
                    self.check("fmi3Terminate", s);
                }
                7 => {
                    // SAFETY: plain call.
                    let s = unsafe { b.fmi3Reset(c) };
                    if self.check("fmi3Reset", s) == OK {
                        self.time = 0.0;
                        self.start = 0.0;
                    }
                }
                8..=11 => self.get_float64(),
                12..=15 => self.set_float64(),
                16 => self.int32(false),
                17 => self.int32(true),
                18 => self.boolean(false),
                19 => self.boolean(true),
                20 => self.string(false),
                21 => self.string(true),
                22 => self.no_such_type(),
                23 => self.not_applicable(),
                24 => {
                    let inst = self.inst.as_ref().expect("live instance");
                    if !self.states.is_empty() && self.rng.pct(30) {
                        let i = self.rng.below(self.states.len());
                        let held = self.states[i].state.0;
                        let s = inst.get_fmu_state(&mut self.states[i].state);
                        if self.check("fmi3GetFMUState", s) == OK {
                            self.states[i].time = (self.time, self.start);
                        }
                        if self.states[i].state.0 != held {
                            self.fail("fmi3GetFMUState into an existing state replaced it");
                        }
                    } else if self.rng.pct(5) {
                        // SAFETY: a NULL FMUState pointer: the FMU must reject it.
                        let s = unsafe { b.fmi3GetFMUState(c, std::ptr::null_mut()) };
                        if self.check("fmi3GetFMUState", s) == OK {
                            self.fail("fmi3GetFMUState(NULL) returned OK");
                        }
                    } else if self.states.len() < 8 {
                        let mut st = FmuState3::default();
                        let s = inst.get_fmu_state(&mut st);
                        if self.check("fmi3GetFMUState", s) == OK {
                            if st.0.is_null() {
                                self.fail("fmi3GetFMUState OK without a state");
                            }
                            self.states.push(Held {
                                state: st,
                                time: (self.time, self.start),
                            });
                        } else if !st.0.is_null() {
                            self.fail("fmi3GetFMUState failed but returned a state");
                        }
                    }
                }
                25 | 26 => {
                    let (st, time) = if self.states.is_empty() || self.rng.pct(5) {
                        (std::ptr::null_mut(), (self.time, self.start))
                    } else {
                        let h = &self.states[self.rng.below(self.states.len())];
                        (h.state.0, h.time)
                    };
                    // SAFETY: a held state of this instance, or NULL (refused).
                    let s = unsafe { b.fmi3SetFMUState(c, st) };
                    if self.check("fmi3SetFMUState", s) == OK {
                        (self.time, self.start) = time;
                    }
                }
                27 => {
                    if self.states.is_empty() || self.rng.pct(10) {
                        let mut st = FmuState3::default();
                        let s = self.inst().free_fmu_state(&mut st);
                        if self.check("fmi3FreeFMUState", s) != OK {
                            self.fail("fmi3FreeFMUState of a NULL state is a no-op");
                        }
                    } else {
                        let i = self.rng.below(self.states.len());
                        let mut h = self.states.swap_remove(i);
                        let s = self.inst().free_fmu_state(&mut h.state);
                        if self.check("fmi3FreeFMUState", s) != OK || !h.state.0.is_null() {
                            self.fail(&format!("fmi3FreeFMUState -> {}", name3(s)));
                        }
                    }
                }
                28 | 29 => {
                    let Some(h) = (!self.states.is_empty())
                        .then(|| &self.states[self.rng.below(self.states.len())])
                    else {
                        return;
                    };
                    let (st, time) = (h.state.0, h.time);
                    let mut size = 0usize;
                    let psize: *mut usize = if self.rng.pct(5) {
                        std::ptr::null_mut()
                    } else {
                        &mut size
                    };
                    // SAFETY: a held state of this instance; size pointer valid or NULL.
                    let s = unsafe { b.fmi3SerializedFMUStateSize(c, st, psize) };
                    if self.check("fmi3SerializedFMUStateSize", s) != OK {
                        return;
                    }
                    if size > 1 << 20 {
                        self.fail(&format!("serialized size {size}"));
                    }
                    let len = if self.rng.pct(15) {
                        self.rng.below(size + 1)
                    } else {
                        size
                    };
                    let mut buf = vec![GUARD_U8; len + GUARD];
                    let p = self.ptr_mut(&mut buf, len);
                    // SAFETY: `buf` has `len` writable bytes (and a guard), or p is NULL.
                    let s = unsafe { b.fmi3SerializeFMUState(c, st, p, len) };
                    if buf[len..].iter().any(|&x| x != GUARD_U8) {
                        self.fail("fmi3SerializeFMUState wrote past its size");
                    }
                    if self.check("fmi3SerializeFMUState", s) == OK {
                        if len < size {
                            self.fail("fmi3SerializeFMUState OK into a too-small buffer");
                        }
                        if self.blobs.len() < 8 {
                            buf.truncate(len);
                            self.blobs.push((buf, time));
                        }
                    }
                }
                30 | 31 => {
                    let (blob, time) = if self.blobs.is_empty() || self.rng.pct(10) {
                        (
                            (0..self.rng.below(300))
                                .map(|_| self.rng.next() as u8)
                                .collect(),
                            (self.time, self.start),
                        )
                    } else {
                        let (b0, t) = self.blobs[self.rng.below(self.blobs.len())].clone();
                        (self.corrupt(b0), t)
                    };
                    let into_existing = !self.states.is_empty() && self.rng.pct(25);
                    let p = self.ptr(&blob, blob.len());
                    let s = if into_existing {
                        let i = self.rng.below(self.states.len());
                        let mut st = self.states[i].state.0;
                        // SAFETY: `blob.len()` readable bytes (or NULL); a held state.
                        let s = unsafe { b.fmi3DeserializeFMUState(c, p, blob.len(), &mut st) };
                        if st != self.states[i].state.0 {
                            self.fail("fmi3DeserializeFMUState into an existing state replaced it");
                        }
                        if s == OK {
                            self.states[i].time = time;
                        }
                        s
                    } else {
                        let mut st = FmuState3::default();
                        // SAFETY: as above; a NULL handle to fill in.
                        let s = unsafe { b.fmi3DeserializeFMUState(c, p, blob.len(), &mut st.0) };
                        if s == OK {
                            self.states.push(Held { state: st, time });
                        } else if !st.0.is_null() {
                            self.fail("fmi3DeserializeFMUState failed but returned a state");
                        }
                        s
                    };
                    self.check("fmi3DeserializeFMUState", s);
                }
                32 => {
                    let name = CString::new("other").unwrap();
                    let token = CString::new(self.fmu.token()).unwrap();
                    // SAFETY: NUL-terminated strings, NULL environment and callbacks.
                    let i = unsafe {
                        if self.rng.pct(50) {
                            b.fmi3InstantiateModelExchange(
                                name.as_ptr(),
                                token.as_ptr(),
                                std::ptr::null(),
                                false,
                                self.rng.pct(50),
                                std::ptr::null_mut(),
                                None,
                            )
                        } else {
                            b.fmi3InstantiateScheduledExecution(
                                name.as_ptr(),
                                token.as_ptr(),
                                std::ptr::null(),
                                false,
                                self.rng.pct(50),
                                std::ptr::null_mut(),
                                None,
                                None,
                                None,
                                None,
                            )
                        }
                    };
                    self.calls += 1;
                    if !i.is_null() {
                        self.fail("a Model Exchange or Scheduled Execution instance");
                    }
                }
                _ => self.do_step(),
            }
        }

        fn run(&mut self, n: usize) {
            self.instantiate();
            for _ in 0..n {
                self.one_call();
            }
            self.finish();
        }
    }

    fn fuzz_fmu(
        fmu: &Fmu3,
        seed: u64,
        stream: u64,
        calls: u64,
        only_case: Option<u64>,
        progress: &Arc<AtomicU64>,
    ) -> u64 {
        let trace = std::env::var_os("UUV_FUZZ_TRACE").is_some_and(|v| v != "0");
        let vars = variables(fmu);
        assert!(vars.iter().any(|v| v.len > 1), "{}: no arrays", fmu.id());
        let fresh = {
            let (vrs, n) = all_float64(&vars);
            let i = fmu.instantiate("fuzz3-fresh");
            check_run(&i, &vrs, n).unwrap_or_else(|e| panic!("fresh instance: {e}"))
        };
        let (mut made, mut ok, mut ok_steps) = (0, 0, 0);
        let mut k = 0u64;
        while made < calls {
            if only_case.is_none_or(|c| c == k) {
                let mut case = Case {
                    fmu,
                    vars: &vars,
                    fresh: &fresh,
                    rng: Rng(mix(seed.wrapping_add(stream), k)),
                    seed,
                    case: k,
                    trace,
                    inst: None,
                    panic_instance: false,
                    time: 0.0,
                    start: 0.0,
                    states: Vec::new(),
                    blobs: Vec::new(),
                    calls: 0,
                    ok: 0,
                    ok_steps: 0,
                    progress: progress.clone(),
                };
                CURRENT_CASE.store(stream << 48 | k, Ordering::Relaxed);
                if trace {
                    eprintln!("{} (FMI 3.0) case {k}:", fmu.id());
                }
                case.run(CASE_LEN);
                made += case.calls;
                ok += case.ok;
                ok_steps += case.ok_steps;
                if only_case.is_some() {
                    break;
                }
            }
            k += 1;
        }
        eprintln!(
            "fuzz: {made} FMI 3.0 calls on {} in {k} cases: {ok} returned fmi3OK, {ok_steps} of \
             them fmi3DoStep",
            fmu.id()
        );
        made
    }

    #[test]
    fn fmi3_random_call_sequences_never_crash_hang_or_return_nan() {
        let total = env_u64("UUV_FUZZ_CALLS").unwrap_or(DEFAULT_CALLS);
        // Another stream than the FMI 2.0 fuzz's, from the same base seed.
        let seed = env_u64("UUV_FUZZ_SEED").unwrap_or(DEFAULT_SEED);
        let only_case = env_u64("UUV_FUZZ_CASE");
        let progress = watchdog(seed, &CURRENT_CASE, "FMI 3.0");
        let fmus = [Fmu3::load(plant::ID), Fmu3::load(controller::ID)];
        let started = Instant::now();
        let mut made = 0;
        for (i, fmu) in fmus.iter().enumerate() {
            made += fuzz_fmu(
                fmu,
                seed,
                3 + i as u64,
                total.div_ceil(2),
                only_case,
                &progress,
            );
        }
        let secs = started.elapsed().as_secs_f64();
        eprintln!(
            "fuzz: {made} FMI 3.0 calls in {secs:.2} s ({:.0} calls/s), seed {seed:#x}",
            made as f64 / secs
        );
        if only_case.is_none() {
            assert!(made >= total, "only {made} of {total} calls made");
        }
    }
}
