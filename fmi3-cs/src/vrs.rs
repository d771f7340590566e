//! FMI 3.0 value references. FMI 3.0 numbers all variables in one space and gives an array
//! one value reference; the core numbers each type densely from 0, one per element. The
//! mapping is fixed by a rule, so hosts and tests can compute it from the core's table:
//!
//! * `time` (the independent variable) is 0;
//! * a variable of core type `t` whose (first) element has core vr `v` is
//!   `1000 * (1 + t.index()) + v`: Float64 from 1000, Int32 from 2000, Boolean from 3000,
//!   String from 4000. An array has the vr of its first element.

use fmu_core::{ModelDescription, VarType};

/// The value reference of the independent variable `time`.
pub const TIME_VR: u32 = 0;
/// The size of each type's block of value references.
pub const BLOCK: u32 = 1000;

/// The FMI 3.0 value reference of the variable whose (first) element is core (`t`, `vr`).
pub const fn fmi3_vr(t: VarType, vr: u32) -> u32 {
    BLOCK * (1 + t as u32) + vr
}

/// What an FMI 3.0 value reference names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    Time,
    /// Core elements `first .. first + len` of type `t`.
    Var {
        t: VarType,
        first: u32,
        len: u32,
    },
}

/// The value references of one model: for each core type, the element count of the variable
/// that starts at each core vr (0 inside an array).
#[derive(Clone, Debug)]
pub struct VrMap {
    len_at: [Vec<u32>; 4],
}

const TYPES: [VarType; 4] = [
    VarType::Real,
    VarType::Integer,
    VarType::Boolean,
    VarType::String,
];

impl VrMap {
    /// # Panics
    /// If a type has [`BLOCK`] or more elements (the numbering would overlap).
    pub fn new(md: &ModelDescription) -> Self {
        let mut len_at: [Vec<u32>; 4] = TYPES.map(|t| vec![1; md.count(t)]);
        for t in TYPES {
            assert!(
                (md.count(t) as u32) < BLOCK,
                "model `{}`: {} {} elements do not fit FMI 3.0 value-reference block of {BLOCK}",
                md.identifier(),
                md.count(t),
                t.as_str()
            );
        }
        for a in md.arrays() {
            let lens = &mut len_at[VarType::Real.index()];
            lens[a.first_vr as usize] = a.len;
            for vr in a.first_vr + 1..a.first_vr + a.len {
                lens[vr as usize] = 0;
            }
        }
        VrMap { len_at }
    }

    /// What `vr` names (`None` for an unknown vr, including one inside an array).
    #[inline]
    pub fn resolve(&self, vr: u32) -> Option<Target> {
        if vr == TIME_VR {
            return Some(Target::Time);
        }
        let (block, first) = (vr / BLOCK, vr % BLOCK);
        let t = *TYPES.get((block as usize).checked_sub(1)?)?;
        match self.len_at[t.index()].get(first as usize) {
            Some(&len) if len > 0 => Some(Target::Var { t, first, len }),
            _ => None,
        }
    }
}

/// The FMI 3.0 type name of a core type.
pub fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// How messages name core element (`t`, `vr`): "vr 1010" for a scalar, "vr 1010, element 4"
/// for an array element (elements count from 1, as in the variable's name `eta[4]`).
pub fn label(md: &ModelDescription, t: VarType, vr: u32) -> String {
    match md.array_containing(vr).filter(|_| t == VarType::Real) {
        Some(a) => format!(
            "vr {}, element {}",
            fmi3_vr(t, a.first_vr),
            vr - a.first_vr + 1
        ),
        None => format!("vr {}", fmi3_vr(t, vr)),
    }
}
