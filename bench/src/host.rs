//! A minimal FMI 2.0 Co-Simulation host over the C ABI of the built `.so` files (dlopen via
//! `libloading`, function-pointer types from `fmi-sys`). With its FMI 3.0 twin
//! [`crate::host3`] the only module of the benchmark crate with `unsafe`: everything outside
//! them uses the safe [`Fmu`] / [`Instance`] (and `Fmu3` / `Instance3`) API.
//!
//! The host does what any C host does per call and nothing more: one indirect call through a
//! function pointer resolved once at load time, with the caller's arrays passed as pointers.

use std::ffi::{CString, c_void};
use std::path::{Path, PathBuf};
use std::ptr;

use fmi_sys::fmi2 as sys;

/// The function type inside fmi-sys's `Option<unsafe extern "C" fn ...>` aliases.
pub trait FnInOption {
    type F: Copy;
}
impl<F: Copy> FnInOption for Option<F> {
    type F = F;
}
type Fp<T> = <T as FnInOption>::F;

/// An FMI call that did not return `fmi2OK`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CallError {
    pub function: &'static str,
    pub status: sys::fmi2Status,
}

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} returned status {}", self.function, self.status)
    }
}

impl std::error::Error for CallError {}

fn check(function: &'static str, status: sys::fmi2Status) -> Result<(), CallError> {
    if status == sys::fmi2Status_fmi2OK {
        Ok(())
    } else {
        Err(CallError { function, status })
    }
}

/// Directory of the built `.so` files: `$UUV_FMU_LIB_DIR`, else `<workspace>/target/release`.
pub fn lib_dir() -> PathBuf {
    match std::env::var_os("UUV_FMU_LIB_DIR") {
        Some(d) => PathBuf::from(d),
        None => workspace_root().join("target/release"),
    }
}

/// The workspace root (the parent of this crate's directory).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("bench/ has a parent")
        .to_path_buf()
}

/// The GUID in `modelDescription/<id>.xml` (the committed copy, checked against the variable
/// table by the FMU crates' tests).
pub fn guid_of(model_identifier: &str) -> Result<String, String> {
    let path = workspace_root().join(format!("modelDescription/{model_identifier}.xml"));
    let xml = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let start = xml
        .find("guid=\"")
        .ok_or_else(|| format!("{}: no guid attribute", path.display()))?
        + 6;
    let len = xml[start..]
        .find('"')
        .ok_or_else(|| format!("{}: unterminated guid", path.display()))?;
    Ok(xml[start..start + len].to_owned())
}

/// A loaded FMU binary: its function pointers, GUID and callbacks.
pub struct Fmu {
    pub model_identifier: String,
    pub path: PathBuf,
    guid: CString,
    callbacks: Box<sys::fmi2CallbackFunctions>,
    instantiate: Fp<sys::fmi2InstantiateTYPE>,
    free_instance: Fp<sys::fmi2FreeInstanceTYPE>,
    setup_experiment: Fp<sys::fmi2SetupExperimentTYPE>,
    enter_initialization_mode: Fp<sys::fmi2EnterInitializationModeTYPE>,
    exit_initialization_mode: Fp<sys::fmi2ExitInitializationModeTYPE>,
    terminate: Fp<sys::fmi2TerminateTYPE>,
    get_real: Fp<sys::fmi2GetRealTYPE>,
    set_real: Fp<sys::fmi2SetRealTYPE>,
    set_integer: Fp<sys::fmi2SetIntegerTYPE>,
    do_step: Fp<sys::fmi2DoStepTYPE>,
    // Last: the function pointers above point into this library.
    _lib: libloading::Library,
}

// SAFETY: the callbacks struct holds only function pointers and a NULL environment pointer,
// never mutated after `load`; the library handle and the function pointers are immutable.
// FMI 2.0 allows different instances of an FMU (with
// canBeInstantiatedOnlyOncePerProcess="false", as ours declare) to be used from different
// threads at the same time.
unsafe impl Sync for Fmu {}
// SAFETY: as above; nothing in `Fmu` is tied to the thread that loaded it.
unsafe impl Send for Fmu {}

impl Fmu {
    /// Loads `<lib_dir()>/lib<model_identifier>.so` with the GUID of the committed model
    /// description.
    pub fn load(model_identifier: &str) -> Result<Fmu, String> {
        let path = lib_dir().join(format!("lib{model_identifier}.so"));
        Self::load_from(model_identifier, &path)
    }

    pub fn load_from(model_identifier: &str, path: &Path) -> Result<Fmu, String> {
        let guid = CString::new(guid_of(model_identifier)?).map_err(|e| e.to_string())?;
        if !path.exists() {
            return Err(format!(
                "{} not found: build it with `cargo build --release -p fmu-plant -p fmu-controller` \
                 or point UUV_FMU_LIB_DIR at the directory holding it",
                path.display()
            ));
        }
        // SAFETY: loading runs the library's initializers; ours are Rust cdylibs built from
        // this workspace whose initializers only set up the Rust runtime.
        let lib = unsafe { libloading::Library::new(path) }
            .map_err(|e| format!("{}: {e}", path.display()))?;
        macro_rules! sym {
            ($ty:ty, $name:literal) => {{
                // SAFETY: the symbol is one of the standard FMI 2.0 functions, whose C
                // signature is exactly fmi-sys's `...TYPE` (fmi2-cs checks this at compile
                // time); the Option is None only for a NULL symbol address.
                let s: libloading::Symbol<$ty> =
                    unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                        .map_err(|e| format!("{}: {}: {e}", path.display(), $name))?;
                (*s).ok_or_else(|| format!("{}: {} is NULL", path.display(), $name))?
            }};
        }
        let callbacks = Box::new(sys::fmi2CallbackFunctions {
            // fmi-sys's C logger (variadic; formats and forwards to the `log` facade, which
            // has no logger installed here: a no-op sink). The layer calls it on errors only.
            logger: Some(sys::logger::callback_logger_handler),
            allocateMemory: Some(calloc_cb),
            freeMemory: Some(free_cb),
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        });
        Ok(Fmu {
            model_identifier: model_identifier.to_owned(),
            path: path.to_path_buf(),
            guid,
            callbacks,
            instantiate: sym!(sys::fmi2InstantiateTYPE, "fmi2Instantiate"),
            free_instance: sym!(sys::fmi2FreeInstanceTYPE, "fmi2FreeInstance"),
            setup_experiment: sym!(sys::fmi2SetupExperimentTYPE, "fmi2SetupExperiment"),
            enter_initialization_mode: sym!(
                sys::fmi2EnterInitializationModeTYPE,
                "fmi2EnterInitializationMode"
            ),
            exit_initialization_mode: sym!(
                sys::fmi2ExitInitializationModeTYPE,
                "fmi2ExitInitializationMode"
            ),
            terminate: sym!(sys::fmi2TerminateTYPE, "fmi2Terminate"),
            get_real: sym!(sys::fmi2GetRealTYPE, "fmi2GetReal"),
            set_real: sym!(sys::fmi2SetRealTYPE, "fmi2SetReal"),
            set_integer: sym!(sys::fmi2SetIntegerTYPE, "fmi2SetInteger"),
            do_step: sym!(sys::fmi2DoStepTYPE, "fmi2DoStep"),
            _lib: lib,
        })
    }

    /// `fmi2Instantiate` (Co-Simulation, not visible, logging off).
    pub fn instantiate(&self, name: &str) -> Result<Instance<'_>, String> {
        let cname = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: every pointer is a valid NUL-terminated string or the callbacks struct,
        // all of which outlive the call (the callbacks live as long as `self`, which outlives
        // the instance through the borrow); a NULL resource location is allowed.
        let c = unsafe {
            (self.instantiate)(
                cname.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                ptr::null(),
                &*self.callbacks,
                0,
                0,
            )
        };
        if c.is_null() {
            Err(format!(
                "fmi2Instantiate of {} failed",
                self.model_identifier
            ))
        } else {
            Ok(Instance { fmu: self, c })
        }
    }
}

extern "C" fn calloc_cb(n: usize, size: usize) -> *mut c_void {
    // SAFETY: libc calloc has no preconditions.
    unsafe { libc::calloc(n, size) }
}

extern "C" fn free_cb(p: *mut c_void) {
    // SAFETY: FMI 2.0 passes only pointers obtained from `allocateMemory` (calloc) or NULL.
    unsafe { libc::free(p) }
}

/// One FMU instance; freed on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    c: sys::fmi2Component,
}

// SAFETY: FMI 2.0 lets a host call an instance from any thread as long as calls are not
// concurrent; `&mut self` on every call guarantees that (fmi2-cs proves its instance Send).
unsafe impl Send for Instance<'_> {}

impl Instance<'_> {
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CallError> {
        // SAFETY: `self.c` is a live component of this FMU (freed only on drop).
        let s = unsafe {
            (self.fmu.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        };
        check("fmi2SetupExperiment", s)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        // SAFETY: live component.
        check("fmi2EnterInitializationMode", unsafe {
            (self.fmu.enter_initialization_mode)(self.c)
        })
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        // SAFETY: live component.
        check("fmi2ExitInitializationMode", unsafe {
            (self.fmu.exit_initialization_mode)(self.c)
        })
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        // SAFETY: live component.
        check("fmi2Terminate", unsafe { (self.fmu.terminate)(self.c) })
    }

    /// `fmi2GetReal` of `vr` into `out` (same length).
    #[inline]
    pub fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        assert_eq!(vr.len(), out.len());
        // SAFETY: live component; both arrays have `vr.len()` elements, `out` is writable
        // and not aliased (exclusive borrow).
        check("fmi2GetReal", unsafe {
            (self.fmu.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr())
        })
    }

    /// `fmi2SetReal` of `vr` to `x` (same length).
    #[inline]
    pub fn set_real(&mut self, vr: &[u32], x: &[f64]) -> Result<(), CallError> {
        assert_eq!(vr.len(), x.len());
        // SAFETY: live component; both arrays have `vr.len()` readable elements.
        check("fmi2SetReal", unsafe {
            (self.fmu.set_real)(self.c, vr.as_ptr(), vr.len(), x.as_ptr())
        })
    }

    /// `fmi2SetInteger` of `vr` to `x` (same length).
    pub fn set_integer(&mut self, vr: &[u32], x: &[i32]) -> Result<(), CallError> {
        assert_eq!(vr.len(), x.len());
        // SAFETY: live component; both arrays have `vr.len()` readable elements.
        check("fmi2SetInteger", unsafe {
            (self.fmu.set_integer)(self.c, vr.as_ptr(), vr.len(), x.as_ptr())
        })
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        // SAFETY: live component.
        check("fmi2DoStep", unsafe { (self.fmu.do_step)(self.c, t, h, 1) })
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: `self.c` came from this FMU's fmi2Instantiate and is freed exactly once.
        unsafe { (self.fmu.free_instance)(self.c) }
    }
}

/// glibc's heap statistics: bytes currently allocated with malloc (`uordblks`) and in
/// mmapped chunks (`hblkhd`). The `.so` files allocate through libc malloc, which a Rust
/// `#[global_allocator]` of the host would not see.
pub fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 has no preconditions and returns a plain struct.
    let m = unsafe { libc::mallinfo2() };
    m.uordblks + m.hblkhd
}
