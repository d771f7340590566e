//! A safe in-process host over [`abi`](crate::abi) (cargo feature `host`, meant for
//! dev-dependencies): tests of an FMU crate drive its real model through the very functions
//! the exported `fmi2*` symbols forward to, without `unsafe` and without loading the .so.
//!
//! ```
//! # #[cfg(feature = "host")] {
//! use fmi2_cs::host::{HostInstance, OK};
//! # use fmi2_cs::fmu_core::{Model, ModelDescription, RealVar, StepError, Values};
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
//! # fmi2_cs::export_fmi2_cs!(M);
//! let mut i = HostInstance::<M>::instantiate("m1", false).unwrap();
//! assert_eq!(i.setup_experiment(0.0, None), OK);
//! assert_eq!(i.enter_initialization_mode(), OK);
//! assert_eq!(i.exit_initialization_mode(), OK);
//! assert_eq!(i.set_real(&[0], &[1.5]), OK);
//! let mut y = [0.0];
//! assert_eq!(i.get_real(&[1], &mut y), OK);
//! assert_eq!(y, [3.0]);
//! assert_eq!(i.do_step(0.0, 0.1), OK);
//! # }
//! ```
//!
//! The instance's logger is fmi-sys's C logger (`callback_logger_handler`), which forwards
//! every message to the [`log`](https://docs.rs/log) facade (dropped unless the test
//! installs a logger). [`CountingAllocator`] is a global allocator that counts allocations
//! per thread, for "this call does not allocate" tests; `fmi3_cs::host` re-exports it (and
//! [`allocations`]), so a test binary that drives both APIs has one allocator and one counter.

use crate::sys::{self, fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2Status};
use crate::{Fmi2Export as Fmi2Model, abi};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::marker::PhantomData;
use std::ptr;

pub const OK: fmi2Status = sys::fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = sys::fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = sys::fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = sys::fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = sys::fmi2Status_fmi2Fatal;

/// One co-simulation instance of model `M`, created with `M`'s GUID, a NULL resource
/// location and a logger; `fmi2FreeInstance` on drop. Every method is the `abi` function of
/// the same name with slices instead of pointers (lengths are checked: a mismatch panics
/// before the call).
pub struct HostInstance<M: Fmi2Model> {
    c: fmi2Component,
    /// The callbacks live as long as the instance (the layer copies them, but a host must
    /// not assume that).
    _callbacks: Box<fmi2CallbackFunctions>,
    _model: PhantomData<fn() -> M>,
}

impl<M: Fmi2Model> std::fmt::Debug for HostInstance<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "HostInstance({})", M::description().identifier())
    }
}

fn same_len(a: usize, b: usize) {
    assert_eq!(a, b, "fmi2_cs::host: as many values as value references");
}

impl<M: Fmi2Model> HostInstance<M> {
    /// `fmi2Instantiate` (co-simulation, `M`'s GUID); `None` if it returned NULL.
    pub fn instantiate(name: &str, logging_on: bool) -> Option<Self> {
        let name = CString::new(name).ok()?;
        let guid = CString::new(M::fmi2_xml().guid()).ok()?;
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(sys::logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        });
        // SAFETY: NUL-terminated strings and a valid callbacks struct, all alive for the call.
        let c = unsafe {
            abi::instantiate::<M>(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &*callbacks,
                0,
                logging_on as fmi2Boolean,
            )
        };
        (!c.is_null()).then_some(HostInstance {
            c,
            _callbacks: callbacks,
            _model: PhantomData,
        })
    }

    /// `fmi2SetDebugLogging(on, 0, NULL)`: all categories on or off.
    pub fn set_debug_logging(&mut self, on: bool) -> fmi2Status {
        // SAFETY: live component; no categories.
        unsafe { abi::set_debug_logging::<M>(self.c, on as fmi2Boolean, 0, ptr::null()) }
    }
    /// `fmi2SetupExperiment` (no tolerance).
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live component.
        unsafe {
            abi::setup_experiment::<M>(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_initialization_mode(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { abi::enter_initialization_mode::<M>(self.c) }
    }
    pub fn exit_initialization_mode(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { abi::exit_initialization_mode::<M>(self.c) }
    }
    pub fn terminate(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { abi::terminate::<M>(self.c) }
    }
    pub fn reset(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { abi::reset::<M>(self.c) }
    }
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live component.
        unsafe { abi::do_step::<M>(self.c, t, h, 1) }
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        same_len(vrs.len(), out.len());
        // SAFETY: live component, arrays of vrs.len() elements.
        unsafe { abi::get_real::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        same_len(vrs.len(), values.len());
        // SAFETY: live component, arrays of vrs.len() elements.
        unsafe { abi::set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
        same_len(vrs.len(), out.len());
        // SAFETY: live component, arrays of vrs.len() elements.
        unsafe { abi::get_integer::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        same_len(vrs.len(), values.len());
        // SAFETY: live component, arrays of vrs.len() elements.
        unsafe { abi::set_integer::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    /// `fmi2GetBoolean` through an `fmi2Boolean` buffer (allocates).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> fmi2Status {
        same_len(vrs.len(), out.len());
        let mut raw: Vec<fmi2Boolean> = vec![0; vrs.len()];
        // SAFETY: live component, arrays of vrs.len() elements.
        let s = unsafe { abi::get_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr()) };
        for (o, r) in out.iter_mut().zip(raw) {
            *o = r != 0;
        }
        s
    }
    /// `fmi2SetBoolean` through an `fmi2Boolean` buffer (allocates).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> fmi2Status {
        same_len(vrs.len(), values.len());
        let raw: Vec<fmi2Boolean> = values.iter().map(|&b| b as fmi2Boolean).collect();
        // SAFETY: live component, arrays of vrs.len() elements.
        unsafe { abi::set_boolean::<M>(self.c, vrs.as_ptr(), vrs.len(), raw.as_ptr()) }
    }

    /// `fmi2GetFMUstate` + `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate` +
    /// `fmi2FreeFMUstate`: the serialized snapshot, or the first non-OK status.
    pub fn snapshot(&mut self) -> Result<Vec<u8>, fmi2Status> {
        let mut state: sys::fmi2FMUstate = ptr::null_mut();
        // SAFETY: live component; `state` is a NULL handle the call fills in.
        let s = unsafe { abi::get_fmu_state::<M>(self.c, &mut state) };
        if s != OK {
            return Err(s);
        }
        let mut size = 0usize;
        // SAFETY: live component, a state of this model, a valid out pointer.
        let mut s = unsafe { abi::serialized_fmu_state_size::<M>(self.c, state, &mut size) };
        let mut buf = vec![0u8; size];
        if s == OK {
            // SAFETY: `buf` has `size` writable bytes.
            s = unsafe {
                abi::serialize_fmu_state::<M>(self.c, state, buf.as_mut_ptr().cast(), size)
            };
        }
        // SAFETY: the state was created above and is freed once.
        let f = unsafe { abi::free_fmu_state::<M>(self.c, &mut state) };
        match (s, f) {
            (OK, OK) => Ok(buf),
            (OK, f) => Err(f),
            (s, _) => Err(s),
        }
    }

    /// `fmi2DeSerializeFMUstate` + `fmi2SetFMUstate` + `fmi2FreeFMUstate`.
    pub fn restore(&mut self, bytes: &[u8]) -> fmi2Status {
        let mut state: sys::fmi2FMUstate = ptr::null_mut();
        // SAFETY: live component, `bytes.len()` readable bytes, a NULL handle to fill in.
        let s = unsafe {
            abi::deserialize_fmu_state::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state)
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

impl<M: Fmi2Model> Drop for HostInstance<M> {
    fn drop(&mut self) {
        // SAFETY: the component came from `instantiate` and is freed exactly once.
        unsafe { abi::free_instance::<M>(self.c) }
    }
}

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

/// A global allocator that forwards to [`System`] and counts `alloc`, `alloc_zeroed` and
/// `realloc` calls per thread. In a test binary:
/// `#[global_allocator] static A: fmi2_cs::host::CountingAllocator = fmi2_cs::host::CountingAllocator;`
/// then compare [`allocations`] before and after the code under test (same thread).
pub struct CountingAllocator;

/// Allocations made by the current thread so far (through [`CountingAllocator`]).
pub fn allocations() -> u64 {
    ALLOCATIONS.with(|c| c.get())
}

fn count() {
    // try_with: the thread-local may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards to the system allocator with the same arguments; counting
// touches only a const-initialized thread-local Cell (no allocation, no reentrancy).
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(p, layout) }
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.realloc(p, layout, new_size) }
    }
}
