//! A minimal FMI 3.0 Co-Simulation host over the C ABI of the built `.so` files, next to the
//! FMI 2.0 one in [`crate::host`] and in its style: dlopen via `libloading`, function-pointer
//! types from `fmi-sys` (`fmi3`), each function resolved once at load time. With
//! [`crate::host`] the only module of the benchmark crate with `unsafe`.
//!
//! The same `.so` exports both APIs. An FMI 3.0 value reference names a whole array (rule:
//! `fmi3_cs::vrs`), so a host passes e.g. the plant's eta, eta_dot, eta_ddot and nu as four
//! value references holding 20 values (`nValues = 20`).

use std::ffi::{CStr, CString, c_char};
use std::path::{Path, PathBuf};
use std::ptr;

use fmi_sys::fmi3 as sys;

use crate::host::{CallError, FnInOption, lib_dir, workspace_root};

type Fp<T> = <T as FnInOption>::F;

fn check(function: &'static str, status: sys::fmi3Status) -> Result<(), CallError> {
    if status == sys::fmi3Status_fmi3OK {
        Ok(())
    } else {
        Err(CallError { function, status })
    }
}

/// The instantiation token in `modelDescription/fmi3/<id>.xml` (the committed copy, checked
/// against the FMU's variable table by the FMU crates' tests).
pub fn token_of(model_identifier: &str) -> Result<String, String> {
    let path = workspace_root().join(format!("modelDescription/fmi3/{model_identifier}.xml"));
    let xml = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let key = "instantiationToken=\"";
    let start = xml
        .find(key)
        .ok_or_else(|| format!("{}: no instantiationToken attribute", path.display()))?
        + key.len();
    let len = xml[start..]
        .find('"')
        .ok_or_else(|| format!("{}: unterminated instantiationToken", path.display()))?;
    Ok(xml[start..start + len].to_owned())
}

/// A loaded FMU binary, seen through its FMI 3.0 functions.
pub struct Fmu3 {
    pub model_identifier: String,
    pub path: PathBuf,
    token: CString,
    instantiate: Fp<sys::fmi3InstantiateCoSimulationTYPE>,
    free_instance: Fp<sys::fmi3FreeInstanceTYPE>,
    enter_initialization_mode: Fp<sys::fmi3EnterInitializationModeTYPE>,
    exit_initialization_mode: Fp<sys::fmi3ExitInitializationModeTYPE>,
    terminate: Fp<sys::fmi3TerminateTYPE>,
    get_float64: Fp<sys::fmi3GetFloat64TYPE>,
    set_float64: Fp<sys::fmi3SetFloat64TYPE>,
    set_int32: Fp<sys::fmi3SetInt32TYPE>,
    do_step: Fp<sys::fmi3DoStepTYPE>,
    // Last: the function pointers above point into this library.
    _lib: libloading::Library,
}

// SAFETY: only immutable data (the token, the library handle, function pointers). FMI 3.0
// allows different instances of an FMU (canBeInstantiatedOnlyOncePerProcess="false", as ours
// declare) to be used from different threads at the same time.
unsafe impl Sync for Fmu3 {}
// SAFETY: as above; nothing in `Fmu3` is tied to the thread that loaded it.
unsafe impl Send for Fmu3 {}

impl Fmu3 {
    /// Loads `<lib_dir()>/lib<model_identifier>.so` with the instantiation token of the
    /// committed FMI 3.0 model description.
    pub fn load(model_identifier: &str) -> Result<Fmu3, String> {
        let path = lib_dir().join(format!("lib{model_identifier}.so"));
        Self::load_from(model_identifier, &path)
    }

    pub fn load_from(model_identifier: &str, path: &Path) -> Result<Fmu3, String> {
        let token = CString::new(token_of(model_identifier)?).map_err(|e| e.to_string())?;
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
                // SAFETY: the symbol is one of the standard FMI 3.0 functions, whose C
                // signature is exactly fmi-sys's `...TYPE` (fmi3-cs checks this at compile
                // time); the Option is None only for a NULL symbol address.
                let s: libloading::Symbol<$ty> =
                    unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                        .map_err(|e| format!("{}: {}: {e}", path.display(), $name))?;
                (*s).ok_or_else(|| format!("{}: {} is NULL", path.display(), $name))?
            }};
        }
        Ok(Fmu3 {
            model_identifier: model_identifier.to_owned(),
            path: path.to_path_buf(),
            token,
            instantiate: sym!(
                sys::fmi3InstantiateCoSimulationTYPE,
                "fmi3InstantiateCoSimulation"
            ),
            free_instance: sym!(sys::fmi3FreeInstanceTYPE, "fmi3FreeInstance"),
            enter_initialization_mode: sym!(
                sys::fmi3EnterInitializationModeTYPE,
                "fmi3EnterInitializationMode"
            ),
            exit_initialization_mode: sym!(
                sys::fmi3ExitInitializationModeTYPE,
                "fmi3ExitInitializationMode"
            ),
            terminate: sym!(sys::fmi3TerminateTYPE, "fmi3Terminate"),
            get_float64: sym!(sys::fmi3GetFloat64TYPE, "fmi3GetFloat64"),
            set_float64: sym!(sys::fmi3SetFloat64TYPE, "fmi3SetFloat64"),
            set_int32: sym!(sys::fmi3SetInt32TYPE, "fmi3SetInt32"),
            do_step: sym!(sys::fmi3DoStepTYPE, "fmi3DoStep"),
            _lib: lib,
        })
    }

    /// `fmi3InstantiateCoSimulation` (not visible, logging off, no event mode, no early
    /// return, no intermediate update; errors go to [`log_message`]).
    pub fn instantiate(&self, name: &str) -> Result<Instance3<'_>, String> {
        let cname = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: both strings are valid and NUL-terminated and outlive the call; a NULL
        // resource path and NULL required-intermediate-variables array (with count 0) are
        // allowed; the callback has the FMI 3.0 signature.
        let c = unsafe {
            (self.instantiate)(
                cname.as_ptr(),
                self.token.as_ptr(),
                ptr::null(),
                false,
                false,
                false,
                false,
                ptr::null(),
                0,
                ptr::null_mut(),
                Some(log_message),
                None,
            )
        };
        if c.is_null() {
            Err(format!(
                "fmi3InstantiateCoSimulation of {} failed",
                self.model_identifier
            ))
        } else {
            Ok(Instance3 { fmu: self, c })
        }
    }
}

/// The logger: writes the message to stderr. With logging off the FMUs call it only for
/// errors, which fail the benchmark anyway.
unsafe extern "C" fn log_message(
    _env: sys::fmi3InstanceEnvironment,
    status: sys::fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: FMI 3.0 passes NUL-terminated strings valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    eprintln!("fmi3 [{status}] {}: {}", text(category), text(message));
}

/// One FMI 3.0 instance; freed on drop.
pub struct Instance3<'a> {
    fmu: &'a Fmu3,
    c: sys::fmi3Instance,
}

// SAFETY: FMI 3.0 lets a host call an instance from any thread as long as calls are not
// concurrent; `&mut self` on every call guarantees that (fmi3-cs proves its instance Send).
unsafe impl Send for Instance3<'_> {}

impl Instance3<'_> {
    /// `fmi3EnterInitializationMode` (no tolerance; `stop` if given).
    pub fn enter_initialization_mode(
        &mut self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        // SAFETY: `self.c` is a live instance of this FMU (freed only on drop).
        let s = unsafe {
            (self.fmu.enter_initialization_mode)(
                self.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        check("fmi3EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        // SAFETY: live instance.
        check("fmi3ExitInitializationMode", unsafe {
            (self.fmu.exit_initialization_mode)(self.c)
        })
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        // SAFETY: live instance.
        check("fmi3Terminate", unsafe { (self.fmu.terminate)(self.c) })
    }

    /// `fmi3GetFloat64` of the variables `vr` (scalars or whole arrays) into `out`, which
    /// holds all their values (`nValues = out.len()`).
    #[inline]
    pub fn get_float64(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        // SAFETY: live instance; `vr` has `vr.len()` and `out` `out.len()` elements, `out`
        // is writable and not aliased (exclusive borrow). The FMU checks that `nValues`
        // matches the variables.
        check("fmi3GetFloat64", unsafe {
            (self.fmu.get_float64)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
        })
    }

    /// `fmi3SetFloat64` of the variables `vr` to `x` (all their values).
    #[inline]
    pub fn set_float64(&mut self, vr: &[u32], x: &[f64]) -> Result<(), CallError> {
        // SAFETY: live instance; both arrays have the lengths passed.
        check("fmi3SetFloat64", unsafe {
            (self.fmu.set_float64)(self.c, vr.as_ptr(), vr.len(), x.as_ptr(), x.len())
        })
    }

    /// `fmi3SetInt32` of the variables `vr` to `x` (all their values).
    pub fn set_int32(&mut self, vr: &[u32], x: &[i32]) -> Result<(), CallError> {
        // SAFETY: live instance; both arrays have the lengths passed.
        check("fmi3SetInt32", unsafe {
            (self.fmu.set_int32)(self.c, vr.as_ptr(), vr.len(), x.as_ptr(), x.len())
        })
    }

    /// `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`. An OK step that sets
    /// `terminateSimulation` is an error here. The instance was created with
    /// `eventModeUsed = false` and `earlyReturnAllowed = false`, so `eventHandlingNeeded` and
    /// `earlyReturn` need no check (`tests/` checks all four).
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        // SAFETY: live instance; the four out-pointers point to writable locals.
        let s = unsafe {
            (self.fmu.do_step)(
                self.c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        check("fmi3DoStep", s)?;
        if terminate {
            return Err(CallError {
                function: "fmi3DoStep (terminateSimulation = true)",
                status: s,
            });
        }
        Ok(())
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: `self.c` came from this FMU's fmi3InstantiateCoSimulation and is freed
        // exactly once.
        unsafe { (self.fmu.free_instance)(self.c) }
    }
}
