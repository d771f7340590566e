//! The FMU-state functions: the core's snapshot, and its blob with FMI 2.0's magic and the GUID.

use super::{slice, with_instance};
use crate::Fmi2Export as Fmi2Model;
use crate::machine::allowed;
use crate::sys::{fmi2Byte, fmi2Component, fmi2FMUstate, fmi2Status};
use fmu_core::state_blob::{FMI2_MAGIC, deserialize_state, serialize_state};
use fmu_core::{Dynamic, Failure, Status};
use std::ptr;

/// `fmi2GetFMUstate`: boxes a snapshot; reuses `*state` in place if it is non-NULL.
///
/// # Safety
/// See the module docs; a non-NULL `*state` must come from this FMU and not be freed.
pub unsafe fn get_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2GetFMUstate",
            const { allowed::of("fmi2GetFMUstate") },
            |i| {
                if state.is_null() {
                    return Err(Failure::Error("NULL FMUstate pointer".into()));
                }
                // SAFETY: `state` is non-NULL and points to the host's fmi2FMUstate variable.
                let existing = (*state).cast::<Dynamic<M::State>>();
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

/// `fmi2SetFMUstate`: restores a snapshot exactly (machine state, time, values, model
/// state, status flags).
///
/// # Safety
/// See the module docs; `state` must come from this FMU.
pub unsafe fn set_fmu_state<M: Fmi2Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2SetFMUstate",
            const { allowed::of("fmi2SetFMUstate") },
            |i| {
                if state.is_null() {
                    return Err(Failure::Error("NULL FMUstate".into()));
                }
                // SAFETY: created by get/deserialize of this FMU (contract).
                i.restore(&*state.cast::<Dynamic<M::State>>())
            },
        )
    }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL (NULL `*state` is a no-op).
///
/// # Safety
/// See the module docs.
pub unsafe fn free_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2FreeFMUstate",
            const { allowed::of("fmi2FreeFMUstate") },
            |_| {
                if state.is_null() {
                    return Err(Failure::Error("NULL FMUstate pointer".into()));
                }
                // SAFETY: `state` is non-NULL and points to the host's fmi2FMUstate variable.
                let p = (*state).cast::<Dynamic<M::State>>();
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

/// `fmi2SerializedFMUstateSize`
///
/// # Safety
/// See the module docs.
pub unsafe fn serialized_fmu_state_size<M: Fmi2Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2SerializedFMUstateSize",
            const { allowed::of("fmi2SerializedFMUstateSize") },
            |_| {
                if state.is_null() || size.is_null() {
                    return Err(Failure::Error("NULL FMUstate or size pointer".into()));
                }
                let d = &*state.cast::<Dynamic<M::State>>();
                *size = serialize_state(FMI2_MAGIC, M::fmi2_xml().guid(), d)?.len();
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least what `fmi2SerializedFMUstateSize`
/// reported; exactly that many bytes are written.
///
/// # Safety
/// See the module docs; `buf` has `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2SerializeFMUstate",
            const { allowed::of("fmi2SerializeFMUstate") },
            |_| {
                if state.is_null() || buf.is_null() {
                    return Err(Failure::Error("NULL FMUstate or buffer".into()));
                }
                // SAFETY: a non-NULL FMU state was created by this FMU (contract).
                let d = &*state.cast::<Dynamic<M::State>>();
                let bytes = serialize_state(FMI2_MAGIC, M::fmi2_xml().guid(), d)?;
                if bytes.len() > size {
                    return Err(Failure::Error(format!(
                        "buffer of {size} bytes is too small: {} needed (use fmi2SerializedFMUstateSize)",
                        bytes.len()
                    )));
                }
                // SAFETY: `buf` has `size >= bytes.len()` writable bytes (contract + check above).
                ptr::copy_nonoverlapping(bytes.as_ptr(), buf.cast::<u8>(), bytes.len());
                Ok(Status::Ok)
            },
        )
    }
}

/// `fmi2DeSerializeFMUstate`: rejects truncated, foreign, wrong-version or trailing-byte
/// blobs; reuses `*state` in place if it is non-NULL.
///
/// # Safety
/// See the module docs; `buf` has `size` readable bytes.
pub unsafe fn deserialize_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(
            c,
            "fmi2DeSerializeFMUstate",
            const { allowed::of("fmi2DeSerializeFMUstate") },
            |_| {
                if state.is_null() {
                    return Err(Failure::Error("NULL FMUstate pointer".into()));
                }
                let Some(bytes) = slice(buf.cast::<u8>(), size) else {
                    return Err(Failure::Error("NULL serializedState with size > 0".into()));
                };
                let d: Dynamic<M::State> =
                    deserialize_state(FMI2_MAGIC, M::fmi2_xml().guid(), M::description(), bytes)?;
                // SAFETY: `state` is non-NULL; a non-NULL `*state` was created by this FMU.
                let existing = (*state).cast::<Dynamic<M::State>>();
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
