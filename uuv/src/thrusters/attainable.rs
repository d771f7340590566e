//! What the thrusters can produce at all (docs/MODEL.md, "Thrusters", "What the thrusters can
//! hold"): the extremes of one component of the generalized force over the attainable set,
//! with the roll moment at 0, the heave force held and the other components at 0. They are
//! computed exactly by the lexicographic program of prioritized allocation
//! ([`super::prioritized`]): the held components first, the extreme one last with a target
//! beyond reach.

use serde::{Deserialize, Serialize};

use super::{AXIS_ROWS, AllocationMethod, Allocator, ThrusterConfig, ThrusterLayout, Vector6};
use crate::Vector5;
use crate::error::ModelError;
use crate::scenario::{Disturbance, PaperReference};
use crate::vehicle::{Attitude, Vehicle, VehicleParams};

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
    alloc.lexicographic_force(&t, &rows)[row]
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
        alloc.lexicographic_force(&t, &rows)[AXIS_ROWS[2]]
    };
    Ok(KeyNumbers {
        heave_held: (z - heave).abs() <= 1e-9 * heave.abs().max(1.0),
        pitch: range(3),
        yaw: range(4),
        surge: range(0),
    })
}

/// The generalized force that holds the vehicle exactly on the paper's reference against its
/// disturbance (inverse dynamics of eq. 2): tau = M' nu_dot + C'(nu) nu + D'(nu) nu + g'(eta_d)
/// - tau_d(t), with nu = J^-1 eta_d_dot and nu_dot = J^-1 (eta_d_ddot - J_dot nu), at t.
pub fn paper_demand(vehicle: &Vehicle, t: f64) -> Result<Vector5, ModelError> {
    let r = PaperReference::default().sample(t);
    let att = Attitude::new(&r.eta_d)?;
    let nu = att.j_inverse_mul(&r.eta_d_dot);
    let nu_dot = att.j_inverse_mul(&(r.eta_d_ddot - att.j_dot_mul(&r.eta_d_dot, &nu)));
    Ok(nu_dot.component_mul(vehicle.m_diag())
        + vehicle.coriolis(&nu)
        + vehicle.damping(&nu)
        + vehicle.restoring_at(&att)
        - Disturbance::default().at(t))
}

/// What the thrusters of one configuration can do on the paper's scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Capability {
    pub numbers: KeyNumbers,
    /// The demand's range over the run, per component (X, Y, Z, M, N).
    pub demand: [Range; 5],
    /// Every instant's whole demand is attainable (with roll 0): a controller can track.
    pub tracks: bool,
    /// Every instant's pitch moment and heave force are attainable together (X, Y, N given
    /// up): a controller can keep the vehicle upright and at depth.
    pub holds: bool,
}

/// [`Capability`] of `config` on the paper's scenario with the default vehicle, the demand
/// sampled every `dt` s over [0, t_end].
pub fn paper_capability(
    config: &ThrusterConfig,
    t_end: f64,
    dt: f64,
) -> Result<Capability, ModelError> {
    let p = VehicleParams::default();
    let vehicle = Vehicle::new(p)?;
    let numbers = key_numbers(config, -(p.weight - p.buoyancy))?;
    let direct = Allocator::new(
        &ThrusterConfig {
            allocation: AllocationMethod::Direct,
            ..*config
        },
        &config.failed,
    )?;
    let mut demand = [Range {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    }; 5];
    let (mut tracks, mut holds) = (true, true);
    let n = (t_end / dt).round() as usize;
    for k in 0..=n {
        let tau = paper_demand(&vehicle, k as f64 * dt)?;
        for (d, x) in demand.iter_mut().zip(tau.iter()) {
            d.min = d.min.min(*x);
            d.max = d.max.max(*x);
        }
        tracks &= direct.allocate(&tau)?.alpha == 1.0;
        // Pitch, then heave, as prioritized allocation orders them by default.
        let mut t = Vector6::zeros();
        for (a, &row) in AXIS_ROWS.iter().enumerate() {
            t[row] = tau[a];
        }
        let rows = [
            AXIS_ROWS[3],
            AXIS_ROWS[2],
            AXIS_ROWS[4],
            AXIS_ROWS[0],
            AXIS_ROWS[1],
        ];
        let w = direct.lexicographic_force(&t, &rows);
        let met = |row: usize| (w[row] - t[row]).abs() <= 1e-9 * t.amax().max(1.0);
        holds &= met(AXIS_ROWS[3]) && met(AXIS_ROWS[2]);
    }
    Ok(Capability {
        numbers,
        demand,
        tracks,
        holds,
    })
}

/// The table of docs/MODEL.md, "What the thrusters can hold": every layout and single failure
/// with the default thruster limits, against the paper scenario's demand.
pub fn capability_table() -> Result<String, ModelError> {
    let mut md = String::from(
        "| layout | failed | M min / max [N m] | N min / max [N m] | X min / max [N] | tracks the paper's reference | holds pitch and depth |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let mut demand = None;
    for layout in [ThrusterLayout::BlueRov2Heavy, ThrusterLayout::FiveThrusters] {
        for failed in 0..=layout.count() {
            let mut c = ThrusterConfig::with_layout(layout);
            if failed > 0 {
                c.failed[failed - 1] = true;
            }
            let cap = paper_capability(&c, 100.0, 0.01)?;
            let n = &cap.numbers;
            let yes = |b: bool| if b { "yes" } else { "**no**" };
            md.push_str(&format!(
                "| {} | {} | {:.2} / {:.2} | {:.2} / {:.2} | {:.1} / {:.1} | {} | {} |\n",
                match layout {
                    ThrusterLayout::BlueRov2Heavy => "Heavy",
                    ThrusterLayout::FiveThrusters => "five",
                },
                if failed == 0 {
                    "none".to_owned()
                } else {
                    format!("T{failed}")
                },
                n.pitch.min,
                n.pitch.max,
                n.yaw.min,
                n.yaw.max,
                n.surge.min,
                n.surge.max,
                yes(cap.tracks),
                yes(cap.holds),
            ));
            demand = Some(cap.demand);
        }
    }
    let d = demand.unwrap_or([Range { min: 0.0, max: 0.0 }; 5]);
    md.push_str(&format!(
        "\nThe demand over the run: X {:.1} .. {:.1} N, Y {:.1} .. {:.1} N, Z {:.1} .. {:.1} N, \
         M {:.2} .. {:.2} N m, N {:.2} .. {:.2} N m.\n",
        d[0].min,
        d[0].max,
        d[1].min,
        d[1].max,
        d[2].min,
        d[2].max,
        d[3].min,
        d[3].max,
        d[4].min,
        d[4].max
    ));
    Ok(md)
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
