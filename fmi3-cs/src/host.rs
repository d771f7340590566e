//! A safe in-process host over [`abi`](crate::abi) (cargo feature `host`, meant for
//! dev-dependencies): tests of an FMU crate drive its real model through the very functions
//! the exported `fmi3*` symbols forward to, without `unsafe` and without loading the .so.
//! It mirrors `fmi2_cs::host`.
//!
//! ```
//! # #[cfg(feature = "host")] {
//! use fmi3_cs::host::{HostInstance, OK};
//! use fmi3_cs::vrs::fmi3_vr;
//! # use fmi3_cs::fmu_core::{Model, ModelDescription, RealVar, StepError, Values, VarType};
//! # use std::sync::LazyLock;
//! # static D: LazyLock<ModelDescription> = LazyLock::new(|| {
//! #     ModelDescription::builder("m", "m").author("a").version("1")
//! #         .real(RealVar::input("u", 0, "u").start(0.0))
//! #         .real(RealVar::output("y", 1, "y").depends_on(&[0]))
//! #         .default_experiment(0.0, 1.0, 0.1).build()
//! # });
//! # struct M;
//! # impl Model for M {
//! #     type State = ();
//! #     fn description() -> &'static ModelDescription { &D }
//! #     fn initialize(_: &Values, _: f64) -> Result<(), String> { Ok(()) }
//! #     fn update_outputs(_: &(), v: &mut Values, _: f64) -> Result<(), String> {
//! #         v.set_real(1, 2.0 * v.real(0)); Ok(()) }
//! #     fn do_step(_: &mut (), _: &Values, _: f64, _: f64) -> Result<(), StepError> { Ok(()) }
//! # }
//! # fmi3_cs::export_fmi3_cs!(M);
//! let (u, y) = (fmi3_vr(VarType::Real, 0), fmi3_vr(VarType::Real, 1));
//! let mut i = HostInstance::<M>::instantiate("m1", false).unwrap();
//! assert_eq!(i.enter_initialization_mode(0.0, None), OK);
//! assert_eq!(i.exit_initialization_mode(), OK);
//! assert_eq!(i.set_float64(&[u], &[1.5]), OK);
//! let mut out = [0.0];
//! assert_eq!(i.get_float64(&[y], &mut out), OK);
//! assert_eq!(out, [3.0]);
//! assert_eq!(i.do_step(0.0, 0.1), OK);
//! assert!(i.messages().is_empty());
//! # }
//! ```
//!
//! The instance's `logMessage` callback appends every message to the instance
//! ([`HostInstance::messages`]); with logging off FMI 3.0 reports only errors and fatals, so
//! a success path logs (and allocates) nothing. [`CountingAllocator`] and [`allocations`]
//! are `fmi2_cs::host`'s, re-exported (this feature enables `fmi2-cs/host`): one counting
//! allocator, so a test binary that drives both APIs installs one `#[global_allocator]` and
//! reads one per-thread counter, whichever module it names them through.

use crate::sys::{self, fmi3Instance, fmi3InstanceEnvironment, fmi3Status};
use crate::vrs::{Target, fmi3_vr};
use crate::{Fmi3Export as Fmi3Model, abi};
use fmu_core::VarType;
use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::marker::PhantomData;
use std::ptr;
use std::rc::Rc;

pub use fmi2_cs::host::{CountingAllocator, allocations};

pub const OK: fmi3Status = sys::fmi3Status_fmi3OK;
pub const WARNING: fmi3Status = sys::fmi3Status_fmi3Warning;
pub const DISCARD: fmi3Status = sys::fmi3Status_fmi3Discard;
pub const ERROR: fmi3Status = sys::fmi3Status_fmi3Error;
pub const FATAL: fmi3Status = sys::fmi3Status_fmi3Fatal;

/// One message the instance sent to the host's `logMessage`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Message {
    pub status: fmi3Status,
    pub category: String,
    pub text: String,
}

/// The out-arguments of `fmi3DoStep`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOut {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

type Messages = RefCell<Vec<Message>>;

/// The host's `logMessage`: appends to the [`Messages`] that `env` points to. Never panics
/// (it runs inside FMU calls, behind an `extern "C"` boundary).
unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings that live for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: every instance of this host passes a pointer to its own `Messages` (in an
    // `Rc` that outlives the instance); nobody borrows it mutably during an FMU call.
    let log = unsafe { &*env.cast::<Messages>() };
    if let Ok(mut log) = log.try_borrow_mut() {
        log.push(Message {
            status,
            category: s(category),
            text: s(message),
        });
    }
}

/// One co-simulation instance of model `M`, created with `M`'s instantiation token, a NULL
/// resource path and a capturing logger; `fmi3FreeInstance` on drop. Every method is the
/// `abi` function of the same name with slices instead of pointers (`nValues` is the length
/// of the values slice: an array variable's reference counts all its elements).
pub struct HostInstance<M: Fmi3Model> {
    c: fmi3Instance,
    /// The instance environment: lives as long as the instance (an `Rc`, not a `Box`, so
    /// the pointer the FMU holds stays valid however the host value moves).
    log: Rc<Messages>,
    _model: PhantomData<fn() -> M>,
}

impl<M: Fmi3Model> std::fmt::Debug for HostInstance<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "HostInstance({})", M::description().identifier())
    }
}

impl<M: Fmi3Model> HostInstance<M> {
    /// `fmi3InstantiateCoSimulation` (`M`'s token, no event mode, no early return, no
    /// intermediate variables); `None` if it returned NULL.
    pub fn instantiate(name: &str, logging_on: bool) -> Option<Self> {
        let name = CString::new(name).ok()?;
        let token = CString::new(M::fmi3_xml().token()).ok()?;
        let log: Rc<Messages> = Rc::default();
        let env: fmi3InstanceEnvironment = Rc::as_ptr(&log).cast_mut().cast();
        // SAFETY: NUL-terminated strings alive for the call, no required intermediate
        // variables, and an environment that outlives the instance (it moves with it).
        let c = unsafe {
            abi::instantiate_co_simulation::<M>(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                logging_on,
                false,
                false,
                ptr::null(),
                0,
                env,
                Some(log_message),
                None,
            )
        };
        (!c.is_null()).then_some(HostInstance {
            c,
            log,
            _model: PhantomData,
        })
    }

    /// The messages logged so far.
    pub fn messages(&self) -> Vec<Message> {
        self.log.borrow().clone()
    }
    /// Removes and returns the messages logged so far.
    pub fn take_messages(&mut self) -> Vec<Message> {
        std::mem::take(&mut *self.log.borrow_mut())
    }

    /// `fmi3SetDebugLogging(on, 0, NULL)`: all categories on or off.
    pub fn set_debug_logging(&mut self, on: bool) -> fmi3Status {
        // SAFETY: live instance; no categories.
        unsafe { abi::set_debug_logging::<M>(self.c, on, 0, ptr::null()) }
    }
    /// `fmi3EnterInitializationMode` (no tolerance): the experiment and the mode change.
    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> fmi3Status {
        // SAFETY: live instance.
        unsafe {
            abi::enter_initialization_mode::<M>(
                self.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn exit_initialization_mode(&mut self) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { abi::exit_initialization_mode::<M>(self.c) }
    }
    pub fn terminate(&mut self) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { abi::terminate::<M>(self.c) }
    }
    pub fn reset(&mut self) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { abi::reset::<M>(self.c) }
    }
    /// `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi3Status {
        self.do_step_out(t, h).0
    }
    /// `fmi3DoStep` and its four out-arguments.
    pub fn do_step_out(&mut self, t: f64, h: f64) -> (fmi3Status, StepOut) {
        let mut o = StepOut {
            event_handling_needed: true,
            terminate_simulation: true,
            early_return: true,
            last_successful_time: f64::NAN,
        };
        // SAFETY: live instance; the four out-pointers point to fields of a local.
        let s = unsafe {
            abi::do_step::<M>(
                self.c,
                t,
                h,
                true,
                &mut o.event_handling_needed,
                &mut o.terminate_simulation,
                &mut o.early_return,
                &mut o.last_successful_time,
            )
        };
        (s, o)
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> fmi3Status {
        // SAFETY: live instance, arrays of the lengths passed.
        unsafe {
            abi::get_float64::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        }
    }
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        // SAFETY: live instance, arrays of the lengths passed.
        unsafe {
            abi::set_float64::<M>(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }
    pub fn get_int32(&mut self, vrs: &[u32], out: &mut [i32]) -> fmi3Status {
        // SAFETY: live instance, arrays of the lengths passed.
        unsafe { abi::get_int32::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }
    }
    pub fn set_int32(&mut self, vrs: &[u32], values: &[i32]) -> fmi3Status {
        // SAFETY: live instance, arrays of the lengths passed.
        unsafe {
            abi::set_int32::<M>(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> fmi3Status {
        // SAFETY: live instance, arrays of the lengths passed (fmi3Boolean is bool).
        unsafe {
            abi::get_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        }
    }
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> fmi3Status {
        // SAFETY: live instance, arrays of the lengths passed (fmi3Boolean is bool).
        unsafe {
            abi::set_boolean::<M>(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }
    /// `fmi3GetString`, copied out (allocates): one string per value, or the status.
    pub fn get_string(&mut self, vrs: &[u32], n_values: usize) -> Result<Vec<String>, fmi3Status> {
        let mut raw: Vec<sys::fmi3String> = vec![ptr::null(); n_values];
        // SAFETY: live instance, arrays of the lengths passed.
        let s = unsafe {
            abi::get_string::<M>(self.c, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr(), n_values)
        };
        if s != OK {
            return Err(s);
        }
        Ok(raw
            .iter()
            .map(|&p| {
                if p.is_null() {
                    String::new()
                } else {
                    // SAFETY: an OK fmi3GetString returns NUL-terminated strings valid
                    // until the next call on this instance; copied at once.
                    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
                }
            })
            .collect())
    }

    /// `fmi3GetFMUState` + `fmi3SerializedFMUStateSize` + `fmi3SerializeFMUState` +
    /// `fmi3FreeFMUState`: the serialized snapshot, or the first non-OK status.
    pub fn snapshot(&mut self) -> Result<Vec<u8>, fmi3Status> {
        let mut state: sys::fmi3FMUState = ptr::null_mut();
        // SAFETY: live instance; `state` is a NULL handle the call fills in.
        let s = unsafe { abi::get_fmu_state::<M>(self.c, &mut state) };
        if s != OK {
            return Err(s);
        }
        let mut size = 0usize;
        // SAFETY: live instance, a state of this model, a valid out pointer.
        let mut s = unsafe { abi::serialized_fmu_state_size::<M>(self.c, state, &mut size) };
        let mut buf = vec![0u8; size];
        if s == OK {
            // SAFETY: `buf` has `size` writable bytes.
            s = unsafe { abi::serialize_fmu_state::<M>(self.c, state, buf.as_mut_ptr(), size) };
        }
        // SAFETY: the state was created above and is freed once.
        let f = unsafe { abi::free_fmu_state::<M>(self.c, &mut state) };
        match (s, f) {
            (OK, OK) => Ok(buf),
            (OK, f) => Err(f),
            (s, _) => Err(s),
        }
    }

    /// `fmi3DeserializeFMUState` + `fmi3SetFMUState` + `fmi3FreeFMUState`.
    pub fn restore(&mut self, bytes: &[u8]) -> fmi3Status {
        let mut state: sys::fmi3FMUState = ptr::null_mut();
        // SAFETY: live instance, `bytes.len()` readable bytes, a NULL handle to fill in.
        let s = unsafe {
            abi::deserialize_fmu_state::<M>(self.c, bytes.as_ptr(), bytes.len(), &mut state)
        };
        if s != OK {
            return s;
        }
        // SAFETY: a state of this model, created above.
        let s = unsafe { abi::set_fmu_state::<M>(self.c, state) };
        // SAFETY: freed once.
        let f = unsafe { abi::free_fmu_state::<M>(self.c, &mut state) };
        if s != OK { s } else { f }
    }
}

/// The FMI 3.0 value references that hold `M`'s core elements `first .. first + n` of type
/// `t`, in order: one per array or scalar (by the rule of [`crate::vrs`]). Panics if the
/// elements do not exist or split an array.
pub fn vrs_of_elements<M: Fmi3Model>(t: VarType, first: u32, n: u32) -> Vec<u32> {
    let map = &M::fmi3().vrs;
    let mut out = Vec::new();
    let mut e = first;
    while e < first + n {
        let vr = fmi3_vr(t, e);
        match map.resolve(vr) {
            Some(Target::Var { len, .. }) => e += len,
            _ => panic!(
                "{}: no {} variable starts at element {e}",
                M::description().identifier(),
                crate::vrs::type_name(t)
            ),
        }
        out.push(vr);
    }
    assert_eq!(e, first + n, "elements {first}+{n} split an array");
    out
}

impl<M: Fmi3Model> Drop for HostInstance<M> {
    fn drop(&mut self) {
        // SAFETY: the instance came from `instantiate` and is freed exactly once; its
        // environment (`self.log`) is dropped after this.
        unsafe { abi::free_instance::<M>(self.c) }
    }
}
