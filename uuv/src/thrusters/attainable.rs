//! What the thrusters can produce at all (docs/MODEL.md, "Thrusters", "What the thrusters can
//! hold"): the extremes of one component of the generalized force over the attainable set,
//! with the roll moment at 0, the heave force held and the other components at 0. They are
//! computed exactly by the lexicographic program of prioritized allocation
//! ([`super::prioritized`]): the held components first, the extreme one last with a target
//! beyond reach.

use serde::{Deserialize, Serialize};

use super::{AXIS_ROWS, Allocator, ThrusterConfig, Vector6};
use crate::error::ModelError;

/// The smallest and largest value of a component [N or N m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

/// The attainable set's key numbers for one configuration (its failed thrusters counted out).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KeyNumbers {
    /// Whether the heave force can be held at the given value at all (with everything else
    /// at 0); when not, the ranges below are those at the nearest heave force it can give.
    pub heave_held: bool,
    /// The pitch moment M with the heave held and X = Y = N = 0.
    pub pitch: Range,
    /// The yaw moment N with the heave held and X = Y = M = 0.
    pub yaw: Range,
    /// The surge force X with the heave held and Y = M = N = 0.
    pub surge: Range,
}

/// The extreme of component `axis` (0..5: X, Y, Z, M, N) in direction `dir` (+1 or -1) with
/// heave `z` first, the other components at 0 next.
fn extreme(alloc: &Allocator, z: f64, axis: usize, dir: f64) -> f64 {
    let row = AXIS_ROWS[axis];
    let mut t = Vector6::zeros();
    t[AXIS_ROWS[2]] = z;
    // Far beyond any thrust: the lexicographic program clamps it to the reach.
    t[row] = dir * 1e9;
    let mut rows = [AXIS_ROWS[2], 0, 0, 0, row];
    for (n, a) in (1..).zip([0, 1, 3, 4].into_iter().filter(|&a| a != axis)) {
        rows[n] = AXIS_ROWS[a];
    }
    let u = alloc.lexicographic(&t, &rows);
    let w = alloc.b * nalgebra::SVector::<f64, 8>::from(u);
    w[row]
}

/// The key numbers of `config` (its layout, limits and failed thrusters) with the heave force
/// Z held at `heave` [N] (e.g. -(W - B) for a vehicle at rest at zero pitch).
pub fn key_numbers(config: &ThrusterConfig, heave: f64) -> Result<KeyNumbers, ModelError> {
    let alloc = Allocator::new(config, &config.failed)?;
    let range = |axis| Range {
        min: extreme(&alloc, heave, axis, -1.0),
        max: extreme(&alloc, heave, axis, 1.0),
    };
    let z = {
        let mut t = Vector6::zeros();
        t[AXIS_ROWS[2]] = heave;
        let rows = [
            AXIS_ROWS[2],
            AXIS_ROWS[0],
            AXIS_ROWS[1],
            AXIS_ROWS[3],
            AXIS_ROWS[4],
        ];
        let u = alloc.lexicographic(&t, &rows);
        (alloc.b * nalgebra::SVector::<f64, 8>::from(u))[AXIS_ROWS[2]]
    };
    Ok(KeyNumbers {
        heave_held: (z - heave).abs() <= 1e-9 * heave.abs().max(1.0),
        pitch: range(3),
        yaw: range(4),
        surge: range(0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thrusters::{T200_FORWARD_MAX, T200_REVERSE_MAX, ThrusterLayout};

    #[test]
    fn the_heavy_and_the_five_give_their_geometry_s_extremes() {
        let (f, r) = (T200_FORWARD_MAX, T200_REVERSE_MAX);
        // Five thrusters, no heave: pitch from the two vertical ones at +-0.15 m. With Z = 0
        // they push opposite ways with the same thrust a <= min(f, r): |M| = 0.15 * 2a.
        let five = key_numbers(
            &ThrusterConfig::with_layout(ThrusterLayout::FiveThrusters),
            0.0,
        )
        .unwrap();
        assert!(five.heave_held);
        assert!(
            (five.pitch.max - 0.3 * r.min(f)).abs() < 1e-9,
            "{:?}",
            five.pitch
        );
        assert!(
            (five.pitch.min + 0.3 * r.min(f)).abs() < 1e-9,
            "{:?}",
            five.pitch
        );
        // Surge from two thrusters along +x: 2 f forward, 2 r backward.
        assert!((five.surge.max - 2.0 * f).abs() < 1e-9, "{:?}", five.surge);
        assert!((five.surge.min + 2.0 * r).abs() < 1e-9, "{:?}", five.surge);
        // Yaw with X = 0: the surge pair opposite, arm 0.2 m each: N = 0.4 a, a <= min(f, r).
        assert!(
            (five.yaw.max - 0.4 * r.min(f)).abs() < 1e-9,
            "{:?}",
            five.yaw
        );
        // The Heavy can hold 50 N of heave; 300 N it cannot.
        let heavy = key_numbers(&ThrusterConfig::default(), -50.0).unwrap();
        assert!(heavy.heave_held && heavy.pitch.max > 5.0 && heavy.pitch.min < -5.0);
        assert!(
            !key_numbers(&ThrusterConfig::default(), -300.0)
                .unwrap()
                .heave_held
        );
    }
}
