//! Per-instance storage of every variable's current value.

use serde::{Deserialize, Serialize};

/// The current value of every variable of an instance, indexed by value reference.
///
/// Value references are dense per type, starting at 0 (the description builder checks this),
/// so every accessor is an O(1) index. Accessors panic on an out-of-range value reference:
/// that is a bug in the model's code (the C-ABI layer checks host-supplied references before
/// it gets here), and the panic is turned into `fmi2Fatal` by the layer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    pub(crate) reals: Vec<f64>,
    pub(crate) integers: Vec<i32>,
    pub(crate) booleans: Vec<bool>,
    pub(crate) strings: Vec<String>,
}

impl Values {
    /// Value of Real variable `vr`.
    #[inline]
    pub fn real(&self, vr: u32) -> f64 {
        self.reals[vr as usize]
    }
    /// Set Real variable `vr`.
    #[inline]
    pub fn set_real(&mut self, vr: u32, x: f64) {
        self.reals[vr as usize] = x;
    }
    /// The `N` Real variables `first_vr .. first_vr + N`.
    #[inline]
    pub fn reals<const N: usize>(&self, first_vr: u32) -> [f64; N] {
        let i = first_vr as usize;
        let mut out = [0.0; N];
        out.copy_from_slice(&self.reals[i..i + N]);
        out
    }
    /// Set the `N` Real variables `first_vr .. first_vr + N`.
    #[inline]
    pub fn set_reals<const N: usize>(&mut self, first_vr: u32, x: &[f64; N]) {
        let i = first_vr as usize;
        self.reals[i..i + N].copy_from_slice(x);
    }
    /// Set the Real variables `first_vr .. first_vr + x.len()` from `x`, copied inline in
    /// blocks of 4 (no `memcpy` call: its dispatch costs more than copying 25 values).
    #[inline]
    pub fn set_reals_from(&mut self, first_vr: u32, x: &[f64]) {
        let i = first_vr as usize;
        crate::run::copy(&mut self.reals[i..i + x.len()], x);
    }
    /// Value of Integer variable `vr`.
    #[inline]
    pub fn integer(&self, vr: u32) -> i32 {
        self.integers[vr as usize]
    }
    /// Set Integer variable `vr`.
    #[inline]
    pub fn set_integer(&mut self, vr: u32, x: i32) {
        self.integers[vr as usize] = x;
    }
    /// The `N` Integer variables `first_vr .. first_vr + N`.
    #[inline]
    pub fn integers<const N: usize>(&self, first_vr: u32) -> [i32; N] {
        let i = first_vr as usize;
        let mut out = [0; N];
        out.copy_from_slice(&self.integers[i..i + N]);
        out
    }
    /// Set the `N` Integer variables `first_vr .. first_vr + N`.
    #[inline]
    pub fn set_integers<const N: usize>(&mut self, first_vr: u32, x: &[i32; N]) {
        let i = first_vr as usize;
        self.integers[i..i + N].copy_from_slice(x);
    }
    /// Value of Boolean variable `vr`.
    #[inline]
    pub fn boolean(&self, vr: u32) -> bool {
        self.booleans[vr as usize]
    }
    /// Set Boolean variable `vr`.
    #[inline]
    pub fn set_boolean(&mut self, vr: u32, x: bool) {
        self.booleans[vr as usize] = x;
    }
    /// The `N` Boolean variables `first_vr .. first_vr + N`.
    #[inline]
    pub fn booleans<const N: usize>(&self, first_vr: u32) -> [bool; N] {
        let i = first_vr as usize;
        let mut out = [false; N];
        out.copy_from_slice(&self.booleans[i..i + N]);
        out
    }
    /// Set the `N` Boolean variables `first_vr .. first_vr + N`.
    #[inline]
    pub fn set_booleans<const N: usize>(&mut self, first_vr: u32, x: &[bool; N]) {
        let i = first_vr as usize;
        self.booleans[i..i + N].copy_from_slice(x);
    }
    /// Value of String variable `vr`.
    #[inline]
    pub fn string(&self, vr: u32) -> &str {
        &self.strings[vr as usize]
    }
    /// Set String variable `vr` (reuses the existing buffer when it is large enough).
    #[inline]
    pub fn set_string(&mut self, vr: u32, x: &str) {
        let s = &mut self.strings[vr as usize];
        s.clear();
        s.push_str(x);
    }
    /// Number of Real, Integer, Boolean and String variables.
    pub fn counts(&self) -> [usize; 4] {
        [
            self.reals.len(),
            self.integers.len(),
            self.booleans.len(),
            self.strings.len(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::Values;

    #[test]
    fn accessors() {
        let mut v = Values {
            reals: vec![0.0; 5],
            integers: vec![0; 3],
            booleans: vec![false; 2],
            strings: vec![String::new(); 1],
        };
        v.set_reals::<3>(1, &[1.0, 2.0, 3.0]);
        assert_eq!(v.reals::<3>(1), [1.0, 2.0, 3.0]);
        assert_eq!(v.real(0), 0.0);
        v.set_real(4, 9.0);
        assert_eq!(v.reals::<2>(3), [3.0, 9.0]);
        v.set_reals_from(2, &[-1.5, f64::MIN_POSITIVE, 7.0]);
        assert_eq!(v.reals::<5>(0), [0.0, 1.0, -1.5, f64::MIN_POSITIVE, 7.0]);
        v.set_reals_from(0, &[]);
        assert_eq!(v.real(0), 0.0);
        v.set_integers::<2>(1, &[7, 8]);
        assert_eq!(v.integers::<3>(0), [0, 7, 8]);
        v.set_integer(0, -1);
        assert_eq!(v.integer(0), -1);
        v.set_booleans::<2>(0, &[true, false]);
        assert!(v.boolean(0) && !v.boolean(1));
        v.set_boolean(1, true);
        assert_eq!(v.booleans::<2>(0), [true, true]);
        v.set_string(0, "abc");
        assert_eq!(v.string(0), "abc");
        assert_eq!(v.counts(), [5, 3, 2, 1]);
    }
}
