//! Every fmi3 function that takes an instance, called by name with arguments that are valid
//! for these FMUs (value references of the function's type where the FMUs have one, arrays
//! of the right lengths, writable out-pointers), so that the instance's state, a NULL
//! instance or a missing feature is the only thing wrong with a generated case.

use super::*;
use std::ptr::{null, null_mut};

/// The value references and values a typed get/set passes by default: the first variable of
/// each type (`eta` / `tau`, 5 values; `mode`; `saturation_enabled` / `disturbance_enabled`)
/// and the first reference of the types these FMUs do not have.
fn default_vrs(func: &str) -> (&'static [u32], usize) {
    const FIRST: [u32; 1] = [vr::FIRST];
    const INT32: [u32; 1] = [vr::INT32];
    const BOOLEAN: [u32; 1] = [vr::BOOLEAN];
    const STRING: [u32; 1] = [vr::STRING];
    match func
        .trim_start_matches("fmi3Get")
        .trim_start_matches("fmi3Set")
    {
        "Float64" => (&FIRST, 5),
        "Int32" => (&INT32, 1),
        "Boolean" => (&BOOLEAN, 1),
        "String" => (&STRING, 1),
        _ => (&FIRST, 1),
    }
}

/// `func` on instance `c` (the case's own, or NULL) with the default arguments.
pub(crate) fn call(i: &Instance3, c: sys::fmi3Instance, func: &str) -> Status {
    let (vrs, n) = default_vrs(func);
    call_with(i, c, func, vrs, n)
}

/// `func` on `c` with value references `vrs` and `n` values (for the get/set functions).
#[allow(clippy::too_many_lines)]
pub(crate) fn call_with(
    i: &Instance3,
    c: sys::fmi3Instance,
    func: &str,
    vrs: &[u32],
    n: usize,
) -> Status {
    let b = i.fmu().binding();
    let (v, nv) = (vrs.as_ptr(), vrs.len());
    let mut f64s = vec![0.0f64; n.max(1)];
    let mut u64s = vec![0u64; n.max(1)];
    let mut sizes = vec![0usize; n.max(1)];
    let mut bools = vec![false; n.max(1)];
    let mut quals = vec![0 as sys::fmi3IntervalQualifier; n.max(1)];
    let mut bins: Vec<sys::fmi3Binary> = vec![null(); n.max(1)];
    let mut strs: Vec<sys::fmi3String> = vec![c"".as_ptr(); n.max(1)];
    let (mut a, mut z, mut m) = (false, false, false);
    let (mut x, mut y) = (false, false);
    let mut t = 0.0f64;
    let mut count = 0usize;
    let mut st: sys::fmi3FMUState = null_mut();
    macro_rules! typed {
        ($get:ident, $set:ident, $t:ty) => {{
            let mut buf = vec![<$t>::default(); n.max(1)];
            if func.starts_with("fmi3Get") {
                b.$get(c, v, nv, buf.as_mut_ptr(), n)
            } else {
                b.$set(c, v, nv, buf.as_ptr(), n)
            }
        }};
    }
    // SAFETY: every array has at least the length passed with it and every out-pointer points
    // to a local; `c` is the case's live instance or NULL (which the FMU must refuse).
    unsafe {
        match func {
            "fmi3SetDebugLogging" => b.fmi3SetDebugLogging(c, false, 0, null()),
            "fmi3FreeInstance" => {
                assert!(c.is_null(), "fmi3FreeInstance of the case's instance");
                b.fmi3FreeInstance(c);
                OK
            }
            "fmi3EnterInitializationMode" => {
                b.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            }
            "fmi3ExitInitializationMode" => b.fmi3ExitInitializationMode(c),
            "fmi3EnterEventMode" => b.fmi3EnterEventMode(c),
            "fmi3Terminate" => b.fmi3Terminate(c),
            "fmi3Reset" => b.fmi3Reset(c),
            "fmi3GetFloat32" | "fmi3SetFloat32" => typed!(fmi3GetFloat32, fmi3SetFloat32, f32),
            "fmi3GetFloat64" | "fmi3SetFloat64" => typed!(fmi3GetFloat64, fmi3SetFloat64, f64),
            "fmi3GetInt8" | "fmi3SetInt8" => typed!(fmi3GetInt8, fmi3SetInt8, i8),
            "fmi3GetUInt8" | "fmi3SetUInt8" => typed!(fmi3GetUInt8, fmi3SetUInt8, u8),
            "fmi3GetInt16" | "fmi3SetInt16" => typed!(fmi3GetInt16, fmi3SetInt16, i16),
            "fmi3GetUInt16" | "fmi3SetUInt16" => typed!(fmi3GetUInt16, fmi3SetUInt16, u16),
            "fmi3GetInt32" | "fmi3SetInt32" => typed!(fmi3GetInt32, fmi3SetInt32, i32),
            "fmi3GetUInt32" | "fmi3SetUInt32" => typed!(fmi3GetUInt32, fmi3SetUInt32, u32),
            "fmi3GetInt64" | "fmi3SetInt64" => typed!(fmi3GetInt64, fmi3SetInt64, i64),
            "fmi3GetUInt64" | "fmi3SetUInt64" => typed!(fmi3GetUInt64, fmi3SetUInt64, u64),
            "fmi3GetBoolean" => b.fmi3GetBoolean(c, v, nv, bools.as_mut_ptr(), n),
            "fmi3SetBoolean" => b.fmi3SetBoolean(c, v, nv, bools.as_ptr(), n),
            "fmi3GetString" => b.fmi3GetString(c, v, nv, strs.as_mut_ptr(), n),
            "fmi3SetString" => b.fmi3SetString(c, v, nv, strs.as_ptr(), n),
            "fmi3GetBinary" => b.fmi3GetBinary(c, v, nv, sizes.as_mut_ptr(), bins.as_mut_ptr(), n),
            "fmi3SetBinary" => b.fmi3SetBinary(c, v, nv, sizes.as_ptr(), bins.as_ptr(), n),
            "fmi3GetClock" => b.fmi3GetClock(c, v, nv, bools.as_mut_ptr()),
            "fmi3SetClock" => b.fmi3SetClock(c, v, nv, bools.as_ptr()),
            "fmi3GetNumberOfVariableDependencies" => {
                b.fmi3GetNumberOfVariableDependencies(c, vr::FIRST, &mut count)
            }
            "fmi3GetVariableDependencies" => b.fmi3GetVariableDependencies(
                c,
                vr::FIRST,
                sizes.as_mut_ptr(),
                vec![0u32; 1].as_mut_ptr(),
                vec![0usize; 1].as_mut_ptr(),
                vec![0 as sys::fmi3DependencyKind; 1].as_mut_ptr(),
                1,
            ),
            "fmi3GetFMUState" => {
                let s = b.fmi3GetFMUState(c, &mut st);
                if !st.is_null() {
                    b.fmi3FreeFMUState(c, &mut st);
                }
                s
            }
            "fmi3SetFMUState" => b.fmi3SetFMUState(c, null_mut()),
            "fmi3FreeFMUState" => b.fmi3FreeFMUState(c, &mut st),
            "fmi3SerializedFMUStateSize" => b.fmi3SerializedFMUStateSize(c, null_mut(), &mut count),
            "fmi3SerializeFMUState" => {
                b.fmi3SerializeFMUState(c, null_mut(), vec![0u8; 16].as_mut_ptr(), 16)
            }
            "fmi3DeserializeFMUState" => {
                let s = b.fmi3DeserializeFMUState(c, [0u8; 16].as_ptr(), 16, &mut st);
                assert!(st.is_null(), "{func} made a state of 16 zero bytes");
                s
            }
            "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => {
                let (k, seed) = ([vr::FIRST], [1.0; 5]);
                let mut out = [0.0; 5];
                let g = if func == "fmi3GetDirectionalDerivative" {
                    sys::Fmi3Binding::fmi3GetDirectionalDerivative
                } else {
                    sys::Fmi3Binding::fmi3GetAdjointDerivative
                };
                g(
                    b,
                    c,
                    k.as_ptr(),
                    1,
                    k.as_ptr(),
                    1,
                    seed.as_ptr(),
                    5,
                    out.as_mut_ptr(),
                    5,
                )
            }
            "fmi3EnterConfigurationMode" => b.fmi3EnterConfigurationMode(c),
            "fmi3ExitConfigurationMode" => b.fmi3ExitConfigurationMode(c),
            "fmi3GetIntervalDecimal" => {
                b.fmi3GetIntervalDecimal(c, v, nv, f64s.as_mut_ptr(), quals.as_mut_ptr())
            }
            "fmi3GetIntervalFraction" => {
                let mut r = u64s.clone();
                b.fmi3GetIntervalFraction(
                    c,
                    v,
                    nv,
                    u64s.as_mut_ptr(),
                    r.as_mut_ptr(),
                    quals.as_mut_ptr(),
                )
            }
            "fmi3GetShiftDecimal" => b.fmi3GetShiftDecimal(c, v, nv, f64s.as_mut_ptr()),
            "fmi3GetShiftFraction" => {
                let mut r = u64s.clone();
                b.fmi3GetShiftFraction(c, v, nv, u64s.as_mut_ptr(), r.as_mut_ptr())
            }
            "fmi3SetIntervalDecimal" => b.fmi3SetIntervalDecimal(c, v, nv, f64s.as_ptr()),
            "fmi3SetIntervalFraction" => {
                b.fmi3SetIntervalFraction(c, v, nv, u64s.as_ptr(), u64s.as_ptr())
            }
            "fmi3SetShiftDecimal" => b.fmi3SetShiftDecimal(c, v, nv, f64s.as_ptr()),
            "fmi3SetShiftFraction" => {
                b.fmi3SetShiftFraction(c, v, nv, u64s.as_ptr(), u64s.as_ptr())
            }
            "fmi3EvaluateDiscreteStates" => b.fmi3EvaluateDiscreteStates(c),
            "fmi3UpdateDiscreteStates" => {
                b.fmi3UpdateDiscreteStates(c, &mut a, &mut z, &mut m, &mut x, &mut y, &mut t)
            }
            "fmi3EnterContinuousTimeMode" => b.fmi3EnterContinuousTimeMode(c),
            "fmi3CompletedIntegratorStep" => b.fmi3CompletedIntegratorStep(c, true, &mut a, &mut z),
            "fmi3SetTime" => b.fmi3SetTime(c, 0.0),
            "fmi3SetContinuousStates" => b.fmi3SetContinuousStates(c, f64s.as_ptr(), 1),
            "fmi3GetContinuousStateDerivatives" => {
                b.fmi3GetContinuousStateDerivatives(c, f64s.as_mut_ptr(), 1)
            }
            "fmi3GetEventIndicators" => b.fmi3GetEventIndicators(c, f64s.as_mut_ptr(), 1),
            "fmi3GetContinuousStates" => b.fmi3GetContinuousStates(c, f64s.as_mut_ptr(), 1),
            "fmi3GetNominalsOfContinuousStates" => {
                b.fmi3GetNominalsOfContinuousStates(c, f64s.as_mut_ptr(), 1)
            }
            "fmi3GetNumberOfEventIndicators" => b.fmi3GetNumberOfEventIndicators(c, &mut count),
            "fmi3GetNumberOfContinuousStates" => b.fmi3GetNumberOfContinuousStates(c, &mut count),
            "fmi3EnterStepMode" => b.fmi3EnterStepMode(c),
            "fmi3GetOutputDerivatives" => {
                let mut out = [0.0; 5];
                b.fmi3GetOutputDerivatives(c, v, nv, [1; 1].as_ptr(), out.as_mut_ptr(), 5)
            }
            "fmi3DoStep" => {
                let mut last = 0.0;
                b.fmi3DoStep(c, 0.0, H, true, &mut a, &mut z, &mut m, &mut last)
            }
            "fmi3ActivateModelPartition" => b.fmi3ActivateModelPartition(c, vr::FIRST, 0.0),
            _ => panic!("raw::call: {func} is not an fmi3 function that takes an instance"),
        }
    }
}
