//! Numbers in log messages: short and exact.

use std::fmt;

/// Displays an `f64` as its shortest round-trip decimal (`0.001`, `1.5707963267948966`) when
/// 1e-4 <= |x| < 1e16 (and 0), in shortest round-trip scientific form otherwise (`6.8e101`,
/// `2.5e-7`), so a huge time or value is never printed as hundreds of digits. NaN and
/// infinities print as `NaN`, `inf`, `-inf`.
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-4..1e16).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Num;

    #[test]
    fn moderate_numbers_are_plain_and_extreme_ones_scientific() {
        let s = |x: f64| Num(x).to_string();
        assert_eq!(s(0.0), "0");
        assert_eq!(s(-1.0), "-1");
        assert_eq!(s(0.001), "0.001");
        assert_eq!(s(1e-4), "0.0001");
        assert_eq!(s(2.5e-7), "2.5e-7");
        assert_eq!(s(2e6), "2000000");
        assert_eq!(s(1e16), "1e16");
        assert_eq!(s(6.8e101), "6.8e101");
        assert_eq!(s(f64::MAX), "1.7976931348623157e308");
        assert_eq!(s(f64::MIN_POSITIVE), "2.2250738585072014e-308");
        assert_eq!(s(f64::NAN), "NaN");
        assert_eq!(s(f64::NEG_INFINITY), "-inf");
        // round trip, and never long
        for x in [
            1.0 / 3.0,
            std::f64::consts::PI * 1e200,
            -7.1e-300,
            123456.789,
        ] {
            let t = s(x);
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{t}");
            assert!(t.len() <= 24, "{t}");
        }
    }
}
