//! The FMU-state functions: a state is the core's [`Dynamic`] snapshot; serialized, it is the
//! core's versioned, checksummed blob with FMI 3.0's magic and this FMU's instantiation token,
//! so a blob of the FMI 2.0 build or of another FMU is refused.

use super::{slice, with_instance};
use crate::Fmi3Export;
use crate::machine::allowed;
use crate::sys::{fmi3Byte, fmi3FMUState, fmi3Instance, fmi3Status};
use fmu_core::state_blob::{FMI3_MAGIC, deserialize_state, serialize_state};
use fmu_core::{Dynamic, Failure, Model, Status};
use std::ptr;

/// `fmi3GetFMUState`: boxes a snapshot; overwrites `*state` in place if it is non-NULL.
///
/// # Safety
/// See the module docs; a non-NULL `*state` must come from this FMU and not be freed.
pub unsafe fn get_fmu_state<M: Fmi3Export>(
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi3GetFMUState",
            const { allowed::of("fmi3GetFMUState") },
            |i| {
                if state.is_null() {
                    return Err(Failure::Error("NULL FMUState pointer".into()));
                }
                // SAFETY: `state` is non-NULL and points to the host's fmi3FMUState variable.
                let existing = (*state).cast::<Dynamic<<M as Model>::State>>();
                if existing.is_null() {
                    *state = Box::into_raw(Box::new(i.snapshot())).cast();
                } else {
                    // SAFETY: a non-NULL state was created by this FMU (contract).
                    i.snapshot_into(&mut *existing);
                }
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi3SetFMUState`: restores a snapshot exactly; the snapshot is not changed.
///
/// # Safety
/// See the module docs; `state` must come from this FMU.
pub unsafe fn set_fmu_state<M: Fmi3Export>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi3SetFMUState",
            const { allowed::of("fmi3SetFMUState") },
            |i| {
                if state.is_null() {
                    return Err(Failure::Error("NULL FMUState".into()));
                }
                // SAFETY: created by get/deserialize of this FMU (contract).
                i.restore(&*state.cast::<Dynamic<<M as Model>::State>>())
            },
        )
    }
}

/// `fmi3FreeFMUState`: frees `*state` and sets it to NULL. A NULL `state` or `*state` is a
/// no-op ("If a null pointer is provided, the call is ignored", FMI 3.0 section 2.2.6.4).
///
/// # Safety
/// See the module docs.
pub unsafe fn free_fmu_state<M: Fmi3Export>(
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi3FreeFMUState",
            const { allowed::of("fmi3FreeFMUState") },
            |_| {
                if state.is_null() {
                    return Ok(Status::Ok);
                }
                // SAFETY: `state` is non-NULL and points to the host's fmi3FMUState variable.
                let p = (*state).cast::<Dynamic<<M as Model>::State>>();
                if !p.is_null() {
                    // SAFETY: created by Box::into_raw in this FMU and freed once.
                    drop(Box::from_raw(p));
                    *state = ptr::null_mut();
                }
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi3SerializedFMUStateSize`
///
/// # Safety
/// See the module docs.
pub unsafe fn serialized_fmu_state_size<M: Fmi3Export>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi3SerializedFMUStateSize",
            const { allowed::of("fmi3SerializedFMUStateSize") },
            |_| {
                if state.is_null() || size.is_null() {
                    return Err(Failure::Error("NULL FMUState or size pointer".into()));
                }
                // SAFETY: a non-NULL FMU state was created by this FMU (contract).
                let d = &*state.cast::<Dynamic<<M as Model>::State>>();
                *size = serialize_state(FMI3_MAGIC, M::fmi3().xml.token(), d)?.len();
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi3SerializeFMUState`: `size` must be at least what `fmi3SerializedFMUStateSize`
/// reported; exactly that many bytes are written.
///
/// # Safety
/// See the module docs; `buf` has `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Fmi3Export>(
    c: fmi3Instance,
    state: fmi3FMUState,
    buf: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi3SerializeFMUState",
            const { allowed::of("fmi3SerializeFMUState") },
            |_| {
                if state.is_null() || buf.is_null() {
                    return Err(Failure::Error("NULL FMUState or buffer".into()));
                }
                // SAFETY: a non-NULL FMU state was created by this FMU (contract).
                let d = &*state.cast::<Dynamic<<M as Model>::State>>();
                let bytes = serialize_state(FMI3_MAGIC, M::fmi3().xml.token(), d)?;
                if bytes.len() > size {
                    return Err(Failure::Error(format!(
                        "buffer of {size} bytes is too small: {} needed (use fmi3SerializedFMUStateSize)",
                        bytes.len()
                    )));
                }
                // SAFETY: `buf` has `size >= bytes.len()` writable bytes (contract + check).
                ptr::copy_nonoverlapping(bytes.as_ptr(), buf, bytes.len());
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi3DeserializeFMUState`: rejects truncated, foreign, other-version or corrupted blobs;
/// overwrites `*state` in place if it is non-NULL.
///
/// # Safety
/// See the module docs; `buf` has `size` readable bytes.
pub unsafe fn deserialize_fmu_state<M: Fmi3Export>(
    c: fmi3Instance,
    buf: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi3DeserializeFMUState",
            const { allowed::of("fmi3DeserializeFMUState") },
            |_| {
                if state.is_null() {
                    return Err(Failure::Error("NULL FMUState pointer".into()));
                }
                let Some(bytes) = slice(buf, size) else {
                    return Err(Failure::Error("NULL serializedState with size > 0".into()));
                };
                let d: Dynamic<<M as Model>::State> =
                    deserialize_state(FMI3_MAGIC, M::fmi3().xml.token(), M::description(), bytes)?;
                // SAFETY: `state` is non-NULL; a non-NULL `*state` was created by this FMU.
                let existing = (*state).cast::<Dynamic<<M as Model>::State>>();
                if existing.is_null() {
                    *state = Box::into_raw(Box::new(d)).cast();
                } else {
                    *existing = d;
                }
                Ok(Status::Ok)
            },
        )
    }
}
