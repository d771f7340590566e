//! The built-in catalogue of SI units used by the project, with their FMI `BaseUnit` exponents.

/// Exponents of the SI base units (plus `rad`) and the `factor` of a unit, as written into
/// `<UnitDefinitions><Unit name=".."><BaseUnit .../>`: `value_in_base = factor * value`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
}

impl BaseUnit {
    const ONE: BaseUnit = BaseUnit {
        kg: 0,
        m: 0,
        s: 0,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad: 0,
        factor: 1.0,
    };
}

const fn u(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
    BaseUnit {
        kg,
        m,
        s,
        rad,
        ..BaseUnit::ONE
    }
}

/// `(name, base unit)` of every unit a variable may use. Only the units actually used by a
/// model are written into its model description.
pub const CATALOGUE: &[(&str, BaseUnit)] = &[
    ("m", u(0, 1, 0, 0)),
    ("m2", u(0, 2, 0, 0)),
    ("m3", u(0, 3, 0, 0)),
    ("m/s", u(0, 1, -1, 0)),
    ("m/s2", u(0, 1, -2, 0)),
    ("rad", u(0, 0, 0, 1)),
    ("rad/s", u(0, 0, -1, 1)),
    ("rad/s2", u(0, 0, -2, 1)),
    ("s", u(0, 0, 1, 0)),
    ("1/s", u(0, 0, -1, 0)),
    ("1/s2", u(0, 0, -2, 0)),
    ("kg", u(1, 0, 0, 0)),
    ("kg.m", u(1, 1, 0, 0)),
    ("kg.m2", u(1, 2, 0, 0)),
    ("kg/m3", u(1, -3, 0, 0)),
    ("N", u(1, 1, -2, 0)),
    ("N.m", u(1, 2, -2, 0)),
    ("N/m", u(1, 0, -2, 0)),
    ("N.m/rad", u(1, 2, -2, -1)),
    ("N.s/m", u(1, 0, -1, 0)),
    ("N.s2/m2", u(1, -1, 0, 0)),
    ("N.m.s/rad", u(1, 2, -1, -1)),
    ("N.m.s2/rad2", u(1, 2, 0, -2)),
    ("m/s/rad", u(0, 1, -1, -1)),
    (
        "deg",
        BaseUnit {
            rad: 1,
            factor: std::f64::consts::PI / 180.0,
            ..BaseUnit::ONE
        },
    ),
];

/// Look a unit up in [`CATALOGUE`].
pub fn lookup(name: &str) -> Option<BaseUnit> {
    CATALOGUE.iter().find(|(n, _)| *n == name).map(|(_, b)| *b)
}

#[cfg(test)]
mod tests {
    #[test]
    fn names_unique() {
        let mut names: Vec<_> = super::CATALOGUE.iter().map(|(n, _)| *n).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(n, names.len());
    }
}
