//! Structured vector variables `name[1]` .. `name[N]` (FMI 2.0 structured naming convention).

use super::Array;
use crate::{ModelDescriptionBuilder, RealVar};

impl ModelDescriptionBuilder {
    /// Declares the Real variables `name[1]` .. `name[N]` at value references
    /// `first .. first + N`; `make(i, name, vr)` builds entry `i` (0-based), so units, starts
    /// and bounds can differ per entry.
    pub fn real_vector<const N: usize>(
        mut self,
        name: &str,
        first: u32,
        make: impl Fn(usize, &str, u32) -> RealVar,
    ) -> Self {
        self.arrays.push(Array {
            name: name.to_owned(),
            first_vr: first,
            len: N as u32,
        });
        for i in 0..N {
            self = self.real(make(i, &format!("{name}[{}]", i + 1), first + i as u32));
        }
        self
    }
}
