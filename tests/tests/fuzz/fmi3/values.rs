//! The gets and sets of `Case`: of each type the FMUs have variables of (with guard
//! elements and argument-validity checks), and of the types they have none of.

use std::ffi::{CStr, CString, c_char};

use uuv_fmu_tests::OK;
use uuv_fmu_tests::fmi3::{VarType, sys};

use super::{Case, GUARD, GUARD_F64, GUARD_I32, GUARD_U8};

impl Case<'_> {
    pub(super) fn get_float64(&mut self) {
        let vrs = self.vrs_for(VarType::Real);
        let n = self.n_values(VarType::Real, &vrs, true);
        let mut out = vec![f64::from_bits(GUARD_F64); n + GUARD];
        let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
        let c = self.c();
        // SAFETY: `vrs` has vrs.len() and `out` n + GUARD elements (or NULL).
        let s = unsafe { self.fmu.binding().fmi3GetFloat64(c, pv, vrs.len(), po, n) };
        if out[n..].iter().any(|x| x.to_bits() != GUARD_F64) {
            self.fail(&format!("fmi3GetFloat64({vrs:?}, {n}) wrote past nValues"));
        }
        if self.check("fmi3GetFloat64", s) != OK {
            return;
        }
        self.check_valid("fmi3GetFloat64", VarType::Real, &vrs, n, true);
        if let Some(x) = out[..n].iter().find(|x| !x.is_finite()) {
            self.fail(&format!("fmi3GetFloat64({vrs:?}) OK with a value {x}"));
        }
        let mut k = 0;
        for &vr in &vrs {
            if vr == 0 && out[k].to_bits() != self.time.to_bits() {
                self.fail(&format!(
                    "fmi3GetFloat64(time) = {:e}, but the instance should be at {:e}",
                    out[k], self.time
                ));
            }
            k += self.count(VarType::Real, &[vr], true).unwrap();
        }
    }

    pub(super) fn set_float64(&mut self) {
        let vrs = self.vrs_for(VarType::Real);
        let n = self.n_values(VarType::Real, &vrs, false);
        let vals: Vec<f64> = (0..n)
            .map(|_| {
                if self.rng.pct(50) {
                    (self.rng.unit() - 0.5) * 2.0
                } else {
                    self.rng.real()
                }
            })
            .collect();
        let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&vals, n));
        if self.trace {
            eprintln!("  fmi3SetFloat64({vrs:?}, {vals:?}) ...");
        }
        let c = self.c();
        // SAFETY: arrays of the counts passed (or NULL).
        let s = unsafe { self.fmu.binding().fmi3SetFloat64(c, pv, vrs.len(), px, n) };
        if self.check("fmi3SetFloat64", s) == OK {
            self.check_valid("fmi3SetFloat64", VarType::Real, &vrs, n, false);
        }
    }

    pub(super) fn int32(&mut self, set: bool) {
        let vrs = self.vrs_for(VarType::Integer);
        let n = self.n_values(VarType::Integer, &vrs, !set);
        let b = self.fmu.binding();
        let c = self.c();
        let s = if set {
            let vals: Vec<i32> = (0..n).map(|_| self.rng.integer()).collect();
            let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&vals, n));
            // SAFETY: arrays of the counts passed (or NULL).
            unsafe { b.fmi3SetInt32(c, pv, vrs.len(), px, n) }
        } else {
            let mut out = vec![GUARD_I32; n + GUARD];
            let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
            // SAFETY: arrays of the counts passed, `out` with guard elements (or NULL).
            let s = unsafe { b.fmi3GetInt32(c, pv, vrs.len(), po, n) };
            if out[n..].iter().any(|&x| x != GUARD_I32) {
                self.fail("fmi3GetInt32 wrote past nValues");
            }
            s
        };
        let func = if set { "fmi3SetInt32" } else { "fmi3GetInt32" };
        if self.check(func, s) == OK {
            self.check_valid(func, VarType::Integer, &vrs, n, !set);
        }
    }

    pub(super) fn boolean(&mut self, set: bool) {
        let vrs = self.vrs_for(VarType::Boolean);
        let n = self.n_values(VarType::Boolean, &vrs, !set);
        let b = self.fmu.binding();
        let c = self.c();
        let s = if set {
            // Only 0 and 1: any other byte is not a C `bool` (the host's undefined
            // behaviour, not the FMU's).
            let vals: Vec<bool> = (0..n).map(|_| self.rng.pct(50)).collect();
            let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&vals, n));
            // SAFETY: arrays of the counts passed (or NULL).
            unsafe { b.fmi3SetBoolean(c, pv, vrs.len(), px, n) }
        } else {
            // Bytes, so that whatever the FMU writes can be inspected soundly.
            let mut out = vec![GUARD_U8; n + GUARD];
            let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
            // SAFETY: arrays of the counts passed (or NULL); the FMU writes `bool`s
            // into bytes, which are read back as bytes.
            let s = unsafe { b.fmi3GetBoolean(c, pv, vrs.len(), po.cast(), n) };
            if out[n..].iter().any(|&x| x != GUARD_U8) {
                self.fail("fmi3GetBoolean wrote past nValues");
            }
            if s == OK && out[..n].iter().any(|&x| x > 1) {
                self.fail(&format!("fmi3GetBoolean returned {:?}", &out[..n]));
            }
            s
        };
        let func = if set {
            "fmi3SetBoolean"
        } else {
            "fmi3GetBoolean"
        };
        if self.check(func, s) == OK {
            self.check_valid(func, VarType::Boolean, &vrs, n, !set);
        }
    }

    pub(super) fn string(&mut self, set: bool) {
        let vrs = self.vrs_for(VarType::String);
        let n = self.n_values(VarType::String, &vrs, !set);
        let b = self.fmu.binding();
        let c = self.c();
        let s = if set {
            let cs: Vec<CString> = (0..n)
                .map(|_| {
                    CString::new(self.rng.pick(&["", "x", "%s%n", "#1000#", "label"])).unwrap()
                })
                .collect();
            let strs: Vec<sys::fmi3String> = cs
                .iter()
                .map(|s| {
                    if self.rng.pct(10) {
                        std::ptr::null()
                    } else {
                        s.as_ptr()
                    }
                })
                .collect();
            let (pv, px) = (self.ptr(&vrs, vrs.len()), self.ptr(&strs, n));
            // SAFETY: arrays of the counts passed (or NULL); strings NULL or live.
            unsafe { b.fmi3SetString(c, pv, vrs.len(), px, n) }
        } else {
            let guard = std::ptr::dangling::<c_char>();
            let mut out: Vec<sys::fmi3String> = vec![guard; n + GUARD];
            let (pv, po) = (self.ptr(&vrs, vrs.len()), self.ptr_mut(&mut out, n));
            // SAFETY: arrays of the counts passed (or NULL).
            let s = unsafe { b.fmi3GetString(c, pv, vrs.len(), po, n) };
            if out[n..].iter().any(|&p| p != guard) {
                self.fail("fmi3GetString wrote past nValues");
            }
            if s == OK {
                for &p in &out[..n] {
                    if p.is_null() || p == guard {
                        self.fail("fmi3GetString OK without a string");
                    }
                    // SAFETY: non-NULL, valid until the next call on this instance.
                    let _ = unsafe { CStr::from_ptr(p) }.to_bytes().len();
                }
            }
            s
        };
        let func = if set {
            "fmi3SetString"
        } else {
            "fmi3GetString"
        };
        if self.check(func, s) == OK {
            self.check_valid(func, VarType::String, &vrs, n, !set);
        }
    }

    /// A get or set of a type the FMUs have no variables of.
    pub(super) fn no_such_type(&mut self) {
        let vrs = self.vrs_for(VarType::Real);
        let nvr = vrs.len();
        let n = if self.rng.pct(80) {
            nvr
        } else {
            self.rng.below(10)
        };
        let m = n.max(nvr) + GUARD;
        let pv = self.ptr(&vrs, nvr);
        let b = self.fmu.binding();
        let c = self.c();
        let (mut f32s, mut i8s, mut u8s) = (vec![0f32; m], vec![0i8; m], vec![0u8; m]);
        let (mut i16s, mut u16s) = (vec![0i16; m], vec![0u16; m]);
        let (mut u32s, mut i64s, mut u64s) = (vec![0u32; m], vec![0i64; m], vec![0u64; m]);
        let mut sizes = vec![0usize; m];
        let mut bins: Vec<sys::fmi3Binary> = vec![std::ptr::null(); m];
        let mut clocks = vec![false; m];
        let k = self.rng.below(28);
        // SAFETY: every array has at least max(nvr, nValues) elements (or is NULL);
        // these functions read only the value references.
        let (func, s) = unsafe {
            match k {
                0 => (
                    "fmi3GetFloat32",
                    b.fmi3GetFloat32(c, pv, nvr, f32s.as_mut_ptr(), n),
                ),
                1 => (
                    "fmi3SetFloat32",
                    b.fmi3SetFloat32(c, pv, nvr, f32s.as_ptr(), n),
                ),
                2 => (
                    "fmi3GetInt8",
                    b.fmi3GetInt8(c, pv, nvr, i8s.as_mut_ptr(), n),
                ),
                3 => ("fmi3SetInt8", b.fmi3SetInt8(c, pv, nvr, i8s.as_ptr(), n)),
                4 => (
                    "fmi3GetUInt8",
                    b.fmi3GetUInt8(c, pv, nvr, u8s.as_mut_ptr(), n),
                ),
                5 => ("fmi3SetUInt8", b.fmi3SetUInt8(c, pv, nvr, u8s.as_ptr(), n)),
                6 => (
                    "fmi3GetInt16",
                    b.fmi3GetInt16(c, pv, nvr, i16s.as_mut_ptr(), n),
                ),
                7 => ("fmi3SetInt16", b.fmi3SetInt16(c, pv, nvr, i16s.as_ptr(), n)),
                8 => (
                    "fmi3GetUInt16",
                    b.fmi3GetUInt16(c, pv, nvr, u16s.as_mut_ptr(), n),
                ),
                9 => (
                    "fmi3SetUInt16",
                    b.fmi3SetUInt16(c, pv, nvr, u16s.as_ptr(), n),
                ),
                10 => (
                    "fmi3GetUInt32",
                    b.fmi3GetUInt32(c, pv, nvr, u32s.as_mut_ptr(), n),
                ),
                11 => (
                    "fmi3SetUInt32",
                    b.fmi3SetUInt32(c, pv, nvr, u32s.as_ptr(), n),
                ),
                12 => (
                    "fmi3GetInt64",
                    b.fmi3GetInt64(c, pv, nvr, i64s.as_mut_ptr(), n),
                ),
                13 => ("fmi3SetInt64", b.fmi3SetInt64(c, pv, nvr, i64s.as_ptr(), n)),
                14 => (
                    "fmi3GetUInt64",
                    b.fmi3GetUInt64(c, pv, nvr, u64s.as_mut_ptr(), n),
                ),
                15 => (
                    "fmi3SetUInt64",
                    b.fmi3SetUInt64(c, pv, nvr, u64s.as_ptr(), n),
                ),
                16 => (
                    "fmi3GetBinary",
                    b.fmi3GetBinary(c, pv, nvr, sizes.as_mut_ptr(), bins.as_mut_ptr(), n),
                ),
                17 => (
                    "fmi3SetBinary",
                    b.fmi3SetBinary(c, pv, nvr, sizes.as_ptr(), bins.as_ptr(), n),
                ),
                18 => (
                    "fmi3GetClock",
                    b.fmi3GetClock(c, pv, nvr, clocks.as_mut_ptr()),
                ),
                19 => ("fmi3SetClock", b.fmi3SetClock(c, pv, nvr, clocks.as_ptr())),
                20 => (
                    "fmi3GetIntervalDecimal",
                    b.fmi3GetIntervalDecimal(
                        c,
                        pv,
                        nvr,
                        vec![0.0; m].as_mut_ptr(),
                        u32s.as_mut_ptr(),
                    ),
                ),
                21 => (
                    "fmi3GetIntervalFraction",
                    b.fmi3GetIntervalFraction(
                        c,
                        pv,
                        nvr,
                        u64s.as_mut_ptr(),
                        vec![0u64; m].as_mut_ptr(),
                        u32s.as_mut_ptr(),
                    ),
                ),
                22 => (
                    "fmi3GetShiftDecimal",
                    b.fmi3GetShiftDecimal(c, pv, nvr, vec![0.0; m].as_mut_ptr()),
                ),
                23 => (
                    "fmi3GetShiftFraction",
                    b.fmi3GetShiftFraction(
                        c,
                        pv,
                        nvr,
                        u64s.as_mut_ptr(),
                        vec![0u64; m].as_mut_ptr(),
                    ),
                ),
                24 => (
                    "fmi3SetIntervalDecimal",
                    b.fmi3SetIntervalDecimal(c, pv, nvr, vec![1.0; m].as_ptr()),
                ),
                25 => (
                    "fmi3SetIntervalFraction",
                    b.fmi3SetIntervalFraction(c, pv, nvr, u64s.as_ptr(), vec![1u64; m].as_ptr()),
                ),
                26 => (
                    "fmi3SetShiftDecimal",
                    b.fmi3SetShiftDecimal(c, pv, nvr, vec![1.0; m].as_ptr()),
                ),
                _ => (
                    "fmi3SetShiftFraction",
                    b.fmi3SetShiftFraction(c, pv, nvr, u64s.as_ptr(), vec![1u64; m].as_ptr()),
                ),
            }
        };
        // Get/SetClock are those of a type without variables (OK for no references); the
        // interval and shift functions do not apply at all (no clocks).
        let ok_if_empty = k < 20;
        if self.check(func, s) == OK && !(ok_if_empty && nvr == 0) {
            self.fail(&format!("{func} with {nvr} value references returned OK"));
        }
    }
}
