//! The FMI 3.0 fuzz (see the docs on its declaration): the types, the fuzzed instance
//! (`Case`, with its core helpers here, its typed gets and sets in `values` and its
//! calls in `calls`), the runner and the test.

use super::{
    CASE_LEN, DEFAULT_CALLS, DEFAULT_SEED, FMUS, Rng, TEST_BUILD_SHARE, env_u64, mix, watchdog,
};
use fmi::fmi3::schema::{
    AbstractVariableTrait, ArrayableVariableTrait, Causality, Dimension, Variable,
};
use fmi::traits::FmiImport;
use fmu_host::workspace::fmu3_test_path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;
use uuv_fmu_tests::fmi3::{Fmu3, FmuState3, Instance3, VarType, sys};
use uuv_fmu_tests::status_name3;
use uuv_fmu_tests::{
    DISCARD, ERROR, FATAL, OK, PANIC_ON_STEP_INSTANCE_NAME, Packaged, Status, WARNING,
};

mod calls;
mod values;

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
    /// The FMU is the test build: an instance named `PANIC_ON_STEP_INSTANCE_NAME` panics in
    /// its step. In the binaries users get, that name is a name like any other.
    hooks: bool,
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
        return Err(format!(
            "fmi3EnterInitializationMode -> {}",
            status_name3(s)
        ));
    }
    let s = i.exit_init();
    if s != OK {
        return Err(format!("fmi3ExitInitializationMode -> {}", status_name3(s)));
    }
    for k in 0..CHECK_STEPS {
        let (s, _) = i.do_step(k as f64 * H, H);
        if s != OK {
            return Err(format!("fmi3DoStep #{k} -> {}", status_name3(s)));
        }
    }
    let mut out = vec![0.0; n];
    let s = i.get_float64(all_f64, &mut out);
    if s != OK {
        return Err(format!("fmi3GetFloat64(all) -> {}", status_name3(s)));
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
            eprintln!("  #{} {func} -> {}", self.calls, status_name3(s));
        }
        self.ok += u64::from(s == OK);
        if !STATUSES.contains(&s) {
            self.fail(&format!("{func} returned {s} ({})", status_name3(s)));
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
            let panic = self.hooks && args.name.as_deref() == Some(PANIC_ON_STEP_INSTANCE_NAME);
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
                self.fail(&format!("fmi3FreeFMUState -> {}", status_name3(s)));
            }
        }
    }

    /// Reset, re-run and compare with a fresh instance; then free everything.
    fn finish(&mut self) {
        self.free_states();
        if !self.panic_instance {
            let s = self.inst().reset();
            if self.check("fmi3Reset", s) != OK {
                self.fail(&format!("fmi3Reset at the end -> {}", status_name3(s)));
            }
            let (vrs, n) = all_float64(self.vars);
            match check_run(self.inst(), &vrs, n) {
                Err(e) => self.fail(&format!("after fmi3Reset: {e}")),
                Ok(v) => {
                    if let Some(k) = (0..n).find(|&k| v[k].to_bits() != self.fresh[k].to_bits()) {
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
                let arrays: Vec<Var> = self.vars.iter().filter(|v| v.len > 1).copied().collect();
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
    hooks: bool,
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
                hooks,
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
    // The binaries users get, then the test build (target/fmu-test/fmi3, a tenth as many
    // calls), where the instance named PANIC_ON_STEP_INSTANCE_NAME panics in fmi3DoStep.
    let user = FMUS.map(|(id, _)| Fmu3::load(id));
    let test = FMUS.map(|(id, _)| Fmu3::load_path(&fmu3_test_path(id)));
    let n_fmus = FMUS.len() as u64;
    let started = Instant::now();
    let mut made = 0;
    for (fmu, (_, streams)) in user.iter().zip(FMUS) {
        let n = total.div_ceil(n_fmus);
        made += fuzz_fmu(fmu, seed, streams[2], n, only_case, &progress, false);
    }
    for (fmu, (_, streams)) in test.iter().zip(FMUS) {
        let n = (total / TEST_BUILD_SHARE).div_ceil(n_fmus);
        made += fuzz_fmu(fmu, seed, streams[3], n, only_case, &progress, true);
    }
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "fuzz: {made} FMI 3.0 calls in {secs:.2} s ({:.0} calls/s), seed {seed:#x}",
        made as f64 / secs
    );
    if only_case.is_none() {
        let want = total + total / TEST_BUILD_SHARE;
        assert!(made >= want, "only {made} of {want} calls made");
    }
}
