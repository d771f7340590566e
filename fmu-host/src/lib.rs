//! # fmu-host: the FMI host of this workspace's tests and benchmarks
//!
//! One host per FMI version, written once and used by every test and benchmark:
//! [`fmi2::Fmu`] / [`fmi2::Instance`] and [`fmi3::Fmu3`] / [`fmi3::Instance3`]. They load an
//! FMU with the `fmi` crate's importer (unzip, parse `modelDescription.xml`, dlopen the
//! binary) and call its C functions through the importer's raw bindings (`Fmi2Binding`,
//! `Fmi3Binding`), with callbacks of their own: a capturing logger that appends every message
//! to the instance's [`Log`], reachable through the instance environment pointer.
//!
//! ```no_run
//! use fmu_host::fmi2::Fmu;
//! use fmu_host::{ERROR, OK};
//! let fmu = Fmu::load_path("target/fmu/uuv_plant.fmu".as_ref());
//! let p = fmu.instantiate("plant");               // CS, right GUID, capturing logger
//! assert_eq!(p.enter_init(0.0, None), OK);        // fmi2SetupExperiment + EnterInitializationMode
//! assert_eq!(p.exit_init(), OK);
//! assert_eq!(p.do_step(0.0, 1e-3), OK);
//! assert_eq!(p.get_real(&[999], &mut [0.0]), ERROR);
//! assert!(p.log().contains("999"));               // the host's logger got the cause
//! ```
//!
//! * **Where the FMU comes from.** `load_path` / `open` take a `.fmu` file; each call unpacks
//!   its own copy (own temporary directory, own dlopen'ed library, so own globals). To test
//!   instances that share one library, instantiate twice from one `Fmu` (a cheap `Clone`,
//!   `Send` and `Sync`). `in_process` takes the model description as text and the FMI
//!   functions from the running executable itself: an FMU crate's own tests drive its
//!   exported functions without packaging it. The test binary must link the FMU crate
//!   (`use fmu_plant as _;`) and export its symbols dynamically (the crate's build script
//!   prints `cargo:rustc-link-arg-tests=-rdynamic`).
//! * **Status codes.** Instance methods return the raw [`Status`] (compare with [`OK`],
//!   [`ERROR`], ...), so misuse tests can assert exact codes; the convenience getters panic
//!   on a non-OK status with the logged messages. For what the wrapper cannot express (NULL
//!   pointers, mismatched lengths, a NULL instance) use the raw binding and instance pointer
//!   (`Fmu::binding`, `Instance::component`, `Instance3::instance`); `instantiate_with`
//!   takes every instantiation argument.
//! * **Memory.** [`alloc`] counts allocations (in-process FMUs) and reads the libc heap
//!   (FMUs loaded from a `.so`).
//!
//! This is the only crate of the test and benchmark side with `unsafe`: every FMI call is
//! one, and each says what makes it sound.
#![allow(unsafe_code)]

pub mod alloc;
pub mod fmi2;
pub mod fmi3;
mod log;
pub mod workspace;

pub use log::{Log, Msg, stray_messages};

/// A raw status code. FMI 2.0 and FMI 3.0 number OK, Warning, Discard, Error and Fatal alike
/// (0 to 4); FMI 2.0 adds Pending (5).
pub type Status = fmi::fmi2::binding::fmi2Status;
pub const OK: Status = fmi::fmi2::binding::fmi2Status_fmi2OK;
pub const WARNING: Status = fmi::fmi2::binding::fmi2Status_fmi2Warning;
pub const DISCARD: Status = fmi::fmi2::binding::fmi2Status_fmi2Discard;
pub const ERROR: Status = fmi::fmi2::binding::fmi2Status_fmi2Error;
pub const FATAL: Status = fmi::fmi2::binding::fmi2Status_fmi2Fatal;
pub const PENDING: Status = fmi::fmi2::binding::fmi2Status_fmi2Pending;

/// Name of a status code under FMI 2.0 (`fmi2OK`, ...), for messages.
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

/// Name of a status code under FMI 3.0 (`fmi3OK`, ...), for messages.
pub fn status_name3(s: Status) -> &'static str {
    match s {
        OK => "fmi3OK",
        WARNING => "fmi3Warning",
        DISCARD => "fmi3Discard",
        ERROR => "fmi3Error",
        FATAL => "fmi3Fatal",
        _ => "<invalid fmi3Status>",
    }
}

/// A non-OK status of one call, as an error (for hosts that propagate with `?`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CallError {
    pub function: &'static str,
    pub status: Status,
}

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} returned status {}", self.function, self.status)
    }
}

impl std::error::Error for CallError {}

/// `Ok(())` for [`OK`], else the [`CallError`] of `function`.
#[inline]
pub fn check(status: Status, function: &'static str) -> Result<(), CallError> {
    if status == OK {
        Ok(())
    } else {
        Err(CallError { function, status })
    }
}

/// `f`, or a panic naming the function the library does not export (the hosts' per-step
/// function pointers, resolved at instantiation).
#[inline]
fn resolved<F>(f: Option<F>, name: &str) -> F {
    f.unwrap_or_else(|| panic!("the FMU does not export {name}"))
}

/// The running executable as a library: what `in_process` loads the FMI functions from.
#[cfg(unix)]
fn this_executable() -> libloading::Library {
    libloading::os::unix::Library::this().into()
}

/// The running executable as a library (Windows: its module handle).
#[cfg(windows)]
fn this_executable() -> libloading::Library {
    libloading::os::windows::Library::this()
        .expect("the executable's own module handle")
        .into()
}
