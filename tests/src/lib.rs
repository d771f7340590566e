//! # uuv-fmu-tests: a small host harness for the packaged FMUs
//!
//! The integration tests load `uuv_plant.fmu` and `uuv_controller.fmu` through the `fmi`
//! crate's importer (which unzips the archive, parses `modelDescription.xml` and dlopens
//! `binaries/linux64/<id>.so`), then call the C ABI through the importer's raw
//! [`Fmi2Binding`](sys::Fmi2Binding) with callbacks of their own: a capturing logger (C, see
//! `src/logger.c`: the FMI logger is C-variadic) that appends every message to a per-instance
//! [`Log`] reachable through `componentEnvironment`.
//!
//! ```no_run
//! use uuv_fmu_tests::{Fmu, OK, ERROR, plant};
//! let fmu = Fmu::load(plant::ID);                 // panics "run scripts/build-fmus" if stale
//! let p = fmu.instantiate("plant");               // CS, right GUID, capturing logger
//! assert_eq!(p.enter_init(0.0, None), OK);        // fmi2SetupExperiment + EnterInitializationMode
//! assert_eq!(p.set_real(&[plant::vr::ETA_0], &[1.0]), OK);
//! assert_eq!(p.reals::<5>(plant::vr::ETA)[0], 1.0); // outputs are right in init mode
//! assert_eq!(p.exit_init(), OK);
//! assert_eq!(p.do_step(0.0, 1e-3), OK);
//! assert_eq!(p.get_real(&[999], &mut [0.0]), ERROR);
//! assert!(p.log().contains("999"));               // the host's logger got the cause
//! ```
//!
//! * Locating the FMUs: [`fmu_dir`] is `$UUV_FMU_DIR`, else `<workspace>/target/fmu` (where
//!   `scripts/build-fmus` writes them, whatever `CARGO_TARGET_DIR` is). [`fmu_path`]
//!   panics with "run scripts/build-fmus" when the file is missing or older than any source
//!   file of `fmu-plant/src`, `fmu-controller/src`, `fmi2-cs/src` or `uuv/src`
//!   (`UUV_FMU_AUTOBUILD=1` runs `scripts/build-fmus` once instead; `UUV_FMU_ALLOW_STALE=1`
//!   turns the staleness panic into a warning).
//! * Each [`Fmu::load`] unpacks its own copy (own temporary directory, own dlopen'ed library,
//!   so own globals). To test instances that share one library, instantiate twice from one
//!   [`Fmu`] (it is a cheap `Clone`, `Send` and `Sync`).
//! * [`Instance`] methods return the raw [`Status`] (compare with [`OK`], [`ERROR`], ...), so
//!   misuse tests can assert exact codes; the convenience getters ([`Instance::reals`],
//!   [`Instance::real`], ...) panic on a non-OK status with the logged messages. For cases the
//!   wrapper cannot express (NULL pointers, mismatched lengths, a NULL component) use
//!   [`Fmu::binding`] and [`Instance::component`] directly; [`Fmu::instantiate_with`] takes
//!   every `fmi2Instantiate` argument ([`InstantiateArgs`]).
//! * [`ClosedLoop`] is the closed-loop master of `docs/ARCHITECTURE.md` over any [`CsSlave`]
//!   (the harness [`Instance`], or the importer's own `fmi::fmi2::instance::InstanceCS`); it
//!   records [`uuv::sim::Sample`]s so results compare directly with `uuv::sim::simulate`.
#![allow(unsafe_code)]

use std::ffi::c_void;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::SystemTime;

/// The raw FMI 2.0 types, constants and the `Fmi2Binding` (bindgen over the standard header).
pub use fmi::fmi2::binding as sys;
/// The parsed model description type (fmi-schema).
pub use fmi::fmi2::schema::Fmi2ModelDescription;
use uuv::Vector5;
use uuv::control::ControlOutput;
use uuv::plant::PlantOutputs;
use uuv::scenario::ReferenceSample;
use uuv::sim::Sample;

/// A raw `fmi2Status`.
pub type Status = sys::fmi2Status;
pub const OK: Status = sys::fmi2Status_fmi2OK;
pub const WARNING: Status = sys::fmi2Status_fmi2Warning;
pub const DISCARD: Status = sys::fmi2Status_fmi2Discard;
pub const ERROR: Status = sys::fmi2Status_fmi2Error;
pub const FATAL: Status = sys::fmi2Status_fmi2Fatal;
pub const PENDING: Status = sys::fmi2Status_fmi2Pending;

/// Name of a status code, for messages.
pub fn status_name(s: Status) -> &'static str {
    match s {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        PENDING => "fmi2Pending",
        _ => "<invalid fmi2Status>",
    }
}

/// The instance name that makes fmi2-cs panic inside `fmi2DoStep` (test hook).
pub const PANIC_ON_STEP_INSTANCE_NAME: &str = fmi2_cs::PANIC_ON_STEP_INSTANCE_NAME;

/// The 34 functions of the FMI 2.0 Co-Simulation API (fmi2Functions.h, CS + common).
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The FMUs' identifiers, value references and enumerations (the FMU crates' own table).
pub use uuv_fmu_vr::{controller, plant};

/// `[first, first + 1, ..., first + N - 1]`.
pub fn consecutive<const N: usize>(first: u32) -> [u32; N] {
    std::array::from_fn(|i| first + i as u32)
}

// ---- locating the FMUs ------------------------------------------------------------------

/// The workspace root (the parent of this crate).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// Where the packaged FMUs are: `$UUV_FMU_DIR`, else `<workspace>/target/fmu`, exactly where
/// `scripts/build-fmus` writes them (it does so whatever `CARGO_TARGET_DIR` is: only cargo's
/// build output follows `CARGO_TARGET_DIR`).
pub fn fmu_dir() -> PathBuf {
    match std::env::var_os("UUV_FMU_DIR").filter(|d| !d.is_empty()) {
        Some(d) => PathBuf::from(d),
        None => workspace_root().join("target").join("fmu"),
    }
}

/// The source directories whose changes make a packaged FMU stale.
pub const SOURCE_DIRS: [&str; 8] = [
    "fmu-plant/src",
    "fmu-controller/src",
    "fmu-vr/src",
    "fmu-core/src",
    "fmu-ffi/src",
    "fmi2-cs/src",
    "fmi3-cs/src",
    "uuv/src",
];

/// The most recently modified file under [`SOURCE_DIRS`] and its modification time.
pub fn newest_source() -> Option<(PathBuf, SystemTime)> {
    fn walk(dir: &Path, best: &mut Option<(PathBuf, SystemTime)>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let path = e.path();
            let Ok(meta) = e.metadata() else { continue };
            if meta.is_dir() {
                walk(&path, best);
            } else if let Ok(m) = meta.modified()
                && best.as_ref().is_none_or(|(_, t)| m > *t)
            {
                *best = Some((path, m));
            }
        }
    }
    let root = workspace_root();
    let mut best = None;
    for d in SOURCE_DIRS {
        walk(&root.join(d), &mut best);
    }
    best
}

/// Checks that `fmu` exists and is not older than any source file.
pub fn check_fmu_fresh(fmu: &Path) -> Result<(), String> {
    let meta = std::fs::metadata(fmu).map_err(|e| {
        format!(
            "{} not found ({e}): run scripts/build-fmus (or set UUV_FMU_DIR to a directory \
             holding uuv_plant.fmu and uuv_controller.fmu)",
            fmu.display()
        )
    })?;
    let built = meta
        .modified()
        .map_err(|e| format!("{}: {e}", fmu.display()))?;
    if let Some((src, changed)) = newest_source()
        && changed > built
    {
        return Err(format!(
            "{} is older than {} (modified after the FMU was packaged): run scripts/build-fmus",
            fmu.display(),
            src.display()
        ));
    }
    Ok(())
}

/// Runs `scripts/build-fmus` once per process (later calls return the first result).
/// Feasible from inside `cargo test`: cargo releases the build-directory lock while the test
/// binaries run (checked), and the inner build uses the same `CARGO_TARGET_DIR`.
pub fn build_fmus_once() -> Result<(), String> {
    static RESULT: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    RESULT
        .get_or_init(|| {
            let script = workspace_root().join("scripts/build-fmus");
            eprintln!("running {} (UUV_FMU_AUTOBUILD is set)", script.display());
            let out = std::process::Command::new(&script)
                .current_dir(workspace_root())
                .output()
                .map_err(|e| format!("{}: {e}", script.display()))?;
            if out.status.success() {
                Ok(())
            } else {
                Err(format!(
                    "{} failed ({}):\n{}",
                    script.display(),
                    out.status,
                    String::from_utf8_lossy(&out.stderr)
                ))
            }
        })
        .clone()
}

fn env_flag(name: &str) -> bool {
    std::env::var_os(name).is_some_and(|v| !v.is_empty() && v != "0")
}

/// The path of the packaged `<id>.fmu`; panics with "run scripts/build-fmus" if it is
/// missing or stale (see [`check_fmu_fresh`]). `UUV_FMU_AUTOBUILD=1`: run
/// `scripts/build-fmus` first in that case (once per test process). `UUV_FMU_ALLOW_STALE=1`:
/// only warn when the file exists but is stale.
pub fn fmu_path(id: &str) -> PathBuf {
    checked_fmu_path(&fmu_dir().join(format!("{id}.fmu")))
}

/// `path`, checked as [`fmu_path`] describes.
pub fn checked_fmu_path(path: &Path) -> PathBuf {
    let mut fresh = check_fmu_fresh(path);
    if fresh.is_err() && env_flag("UUV_FMU_AUTOBUILD") {
        if let Err(e) = build_fmus_once() {
            panic!("{e}");
        }
        fresh = check_fmu_fresh(path);
    }
    if let Err(msg) = fresh {
        if env_flag("UUV_FMU_ALLOW_STALE") && path.exists() {
            eprintln!("warning: {msg} (UUV_FMU_ALLOW_STALE is set: testing it anyway)");
        } else {
            panic!("{msg}");
        }
    }
    path.to_path_buf()
}

// ---- the capturing logger ---------------------------------------------------------------

/// One message the FMU sent to the host's logger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Msg {
    /// `None` when the FMU passed a NULL pointer.
    pub instance: Option<String>,
    pub status: Status,
    pub category: Option<String>,
    /// The formatted message (`None`: NULL format string).
    pub text: Option<String>,
    /// The message was longer than the C logger's 8 KiB buffer.
    pub truncated: bool,
}

impl Msg {
    /// The text, `""` for a NULL message.
    pub fn text(&self) -> &str {
        self.text.as_deref().unwrap_or("")
    }
}

const LOG_MAGIC: u64 = 0x5555_565f_4c4f_4721;

/// The messages of one instance (its `componentEnvironment` points here).
#[derive(Debug)]
pub struct Log {
    magic: u64,
    msgs: Mutex<Vec<Msg>>,
}

impl Default for Log {
    fn default() -> Self {
        Log {
            magic: LOG_MAGIC,
            msgs: Mutex::new(Vec::new()),
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

impl Log {
    pub fn new() -> Box<Log> {
        Box::default()
    }
    /// The `componentEnvironment` pointer that designates this log.
    pub fn env(&self) -> *mut c_void {
        self as *const Log as *mut c_void
    }
    /// A copy of every message so far.
    pub fn messages(&self) -> Vec<Msg> {
        lock(&self.msgs).clone()
    }
    /// Removes and returns every message so far.
    pub fn take(&self) -> Vec<Msg> {
        std::mem::take(&mut *lock(&self.msgs))
    }
    pub fn clear(&self) {
        lock(&self.msgs).clear();
    }
    /// Appends messages received elsewhere (a test that moves another instance's messages
    /// into the log it checks).
    pub fn extend(&self, msgs: impl IntoIterator<Item = Msg>) {
        lock(&self.msgs).extend(msgs);
    }
    /// The message texts.
    pub fn texts(&self) -> Vec<String> {
        lock(&self.msgs)
            .iter()
            .map(|m| m.text().to_owned())
            .collect()
    }
    /// Some message contains `needle`.
    pub fn contains(&self, needle: &str) -> bool {
        lock(&self.msgs).iter().any(|m| m.text().contains(needle))
    }
    /// Some message with this status contains `needle`.
    pub fn contains_with_status(&self, status: Status, needle: &str) -> bool {
        lock(&self.msgs)
            .iter()
            .any(|m| m.status == status && m.text().contains(needle))
    }
    pub fn len(&self) -> usize {
        lock(&self.msgs).len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// All texts, one a line (for assertion messages).
    pub fn dump(&self) -> String {
        lock(&self.msgs)
            .iter()
            .map(|m| format!("[{}] {}", status_name(m.status), m.text()))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// Messages that arrived with a NULL or foreign `componentEnvironment` (an FMU bug: it must
/// pass the host's pointer back unchanged).
static STRAY: Mutex<Vec<Msg>> = Mutex::new(Vec::new());

/// Appends `m` to the [`Log`] that `env` designates (or to the stray messages). Never
/// panics: it runs inside FMU calls.
fn deliver(env: *const c_void, m: Msg) {
    let env = env as *const Log;
    // SAFETY: the harness only passes pointers to live `Log`s; anything else is detected by
    // the magic number (an FMU that passes back garbage could still crash here, as it would
    // crash any host).
    if !env.is_null() && env.is_aligned() && unsafe { (*env).magic } == LOG_MAGIC {
        lock(unsafe { &(*env).msgs }).push(m);
    } else {
        lock(&STRAY).push(m);
    }
}

/// Messages logged with a NULL or unknown `componentEnvironment` so far, process-wide.
pub fn stray_messages() -> Vec<Msg> {
    lock(&STRAY).clone()
}

pub mod fmi2;
pub mod fmi3;
pub mod misuse;
pub use fmi2::*;

// ---- the closed-loop master -------------------------------------------------------------

/// The three calls a co-simulation master needs, over any instance type.
pub trait CsSlave {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status;
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status;
    fn step(&mut self, t: f64, h: f64) -> Status;
}

/// Plant outputs eta, eta_dot, eta_ddot, nu, tau_d (contiguous value references 10..35).
const PLANT_OUTPUTS: [u32; 25] = consecutive_const(plant::vr::ETA);
/// Controller inputs eta, eta_dot, eta_ddot (0..15).
const CONTROLLER_MEASUREMENT: [u32; 15] = consecutive_const(controller::vr::ETA);
/// Controller outputs tau, e, s, eta_d (30..50).
const CONTROLLER_OUTPUTS: [u32; 20] = consecutive_const(controller::vr::TAU);
const PLANT_TAU: [u32; 5] = consecutive_const(plant::vr::TAU);

const fn consecutive_const<const N: usize>(first: u32) -> [u32; N] {
    let mut a = [0; N];
    let mut i = 0;
    while i < N {
        a[i] = first + i as u32;
        i += 1;
    }
    a
}

fn v5(x: &[f64]) -> Vector5 {
    Vector5::from_column_slice(&x[..5])
}

/// The closed loop of `docs/ARCHITECTURE.md` (Gauss-Seidel, controller first) over two
/// initialized slaves. The master passes `currentCommunicationPoint = t_k = k h` (computed,
/// not accumulated); samples are stamped with the slaves' own time `t_state` = fl(t_(k-1) + h)
/// (the time an FMU evaluates its outputs at), exactly like `uuv::sim::ClosedLoop`.
pub struct ClosedLoop<P, C> {
    pub plant: P,
    pub controller: C,
    pub h: f64,
    /// Index of the next communication point.
    pub k: usize,
    /// The slaves' time: 0 at the start, then t_k + h after a step (restore it with `k` when
    /// rewinding through FMU states).
    pub t_state: f64,
    /// An external reference (the controller's `reference` = 2): set as its inputs
    /// `eta_ref`, `eta_ref_dot`, `eta_ref_ddot` at `t_state` before its outputs are read.
    pub reference: Option<Box<dyn Fn(f64) -> ReferenceSample + Send>>,
}

impl<P: CsSlave, C: CsSlave> ClosedLoop<P, C> {
    pub fn new(plant: P, controller: C, h: f64) -> Self {
        ClosedLoop {
            plant,
            controller,
            h,
            k: 0,
            t_state: 0.0,
            reference: None,
        }
    }

    /// Feeds the controller the reference `r` (it must be initialized with `reference` = 2).
    pub fn with_reference(mut self, r: impl Fn(f64) -> ReferenceSample + Send + 'static) -> Self {
        self.reference = Some(Box::new(r));
        self
    }

    /// The master's communication point t_k = k h.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.h
    }

    /// Protocol steps 1-2 at t_k: read the plant outputs, set the controller's inputs, read
    /// the controller's outputs. Err: which call failed and its status.
    pub fn sample(&mut self) -> Result<Sample, (String, Status)> {
        let t = self.t_state;
        let mut p = [0.0; 25];
        check(
            self.plant.get_reals(&PLANT_OUTPUTS, &mut p),
            "plant fmi2GetReal(outputs)",
            t,
        )?;
        // eta, eta_dot, eta_ddot: plant vrs 10..25 = p[0..15], the controller's inputs 0..15.
        check(
            self.controller.set_reals(&CONTROLLER_MEASUREMENT, &p[..15]),
            "controller fmi2SetReal(eta, eta_dot, eta_ddot)",
            t,
        )?;
        if let Some(reference) = &self.reference {
            let r = reference(t);
            let mut x = [0.0; 15];
            x[..5].copy_from_slice(r.eta_d.as_slice());
            x[5..10].copy_from_slice(r.eta_d_dot.as_slice());
            x[10..].copy_from_slice(r.eta_d_ddot.as_slice());
            check(
                self.controller
                    .set_reals(&consecutive::<15>(controller::vr::ETA_REF), &x),
                "controller fmi2SetReal(eta_ref, eta_ref_dot, eta_ref_ddot)",
                t,
            )?;
        }
        let mut c = [0.0; 20];
        check(
            self.controller.get_reals(&CONTROLLER_OUTPUTS, &mut c),
            "controller fmi2GetReal(tau, e, s, eta_d)",
            t,
        )?;
        Ok(Sample {
            t,
            plant: PlantOutputs {
                eta: v5(&p[0..]),
                eta_dot: v5(&p[5..]),
                eta_ddot: v5(&p[10..]),
                nu: v5(&p[15..]),
                tau_d: v5(&p[20..]),
            },
            control: ControlOutput {
                tau: v5(&c[0..]),
                e: v5(&c[5..]),
                s: v5(&c[10..]),
                eta_d: v5(&c[15..]),
            },
        })
    }

    /// One communication step (protocol steps 1-4); returns the sample of t_k.
    pub fn step(&mut self) -> Result<Sample, (String, Status)> {
        let sample = self.sample()?;
        let t = self.time();
        let tau: [f64; 5] = sample.control.tau.into();
        check(
            self.plant.set_reals(&PLANT_TAU, &tau),
            "plant fmi2SetReal(tau)",
            t,
        )?;
        check(self.plant.step(t, self.h), "plant fmi2DoStep", t)?;
        check(self.controller.step(t, self.h), "controller fmi2DoStep", t)?;
        self.k += 1;
        self.t_state = t + self.h;
        Ok(sample)
    }

    /// `n` steps then a last sample: t_0 .. t_n, like `uuv::sim::simulate`.
    pub fn run(&mut self, n: usize) -> Result<Vec<Sample>, (String, Status)> {
        let mut out = Vec::with_capacity(n + 1);
        for _ in 0..n {
            out.push(self.step()?);
        }
        out.push(self.sample()?);
        Ok(out)
    }
}

fn check(s: Status, what: &str, t: f64) -> Result<(), (String, Status)> {
    if s == OK {
        Ok(())
    } else {
        Err((format!("{what} at t = {t}: {}", status_name(s)), s))
    }
}

/// Element-wise comparison of two runs: the largest |difference| of each recorded quantity
/// and how many entries differ at all (bitwise).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunDiff {
    /// (name, max |a - b|, number of entries with a != b)
    pub fields: Vec<(&'static str, f64, usize)>,
}

impl RunDiff {
    pub fn max_abs(&self) -> f64 {
        self.fields.iter().map(|f| f.1).fold(0.0, f64::max)
    }
    pub fn unequal(&self) -> usize {
        self.fields.iter().map(|f| f.2).sum()
    }
    pub fn field(&self, name: &str) -> (f64, usize) {
        self.fields
            .iter()
            .find(|f| f.0 == name)
            .map(|f| (f.1, f.2))
            .unwrap_or_else(|| panic!("no field {name}"))
    }
}

/// Compares every recorded vector of two sample series of equal length (panics otherwise,
/// or if the times differ).
pub fn diff_runs(a: &[Sample], b: &[Sample]) -> RunDiff {
    assert_eq!(a.len(), b.len(), "runs of different lengths");
    type Get = fn(&Sample) -> Vector5;
    let fields: [(&'static str, Get); 9] = [
        ("eta", |s| s.plant.eta),
        ("nu", |s| s.plant.nu),
        ("eta_dot", |s| s.plant.eta_dot),
        ("eta_ddot", |s| s.plant.eta_ddot),
        ("tau_d", |s| s.plant.tau_d),
        ("tau", |s| s.control.tau),
        ("e", |s| s.control.e),
        ("s", |s| s.control.s),
        ("eta_d", |s| s.control.eta_d),
    ];
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.t.to_bits(), y.t.to_bits(), "sample times differ");
    }
    RunDiff {
        fields: fields
            .iter()
            .map(|(name, get)| {
                let mut max: f64 = 0.0;
                let mut unequal = 0;
                for (x, y) in a.iter().zip(b) {
                    let (u, v) = (get(x), get(y));
                    for i in 0..5 {
                        if u[i].to_bits() != v[i].to_bits() {
                            unequal += 1;
                            let d = (u[i] - v[i]).abs();
                            max = max.max(if d.is_nan() { f64::INFINITY } else { d });
                        }
                    }
                }
                (*name, max, unequal)
            })
            .collect(),
    }
}
