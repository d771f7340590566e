//! Thruster layouts and their thrust configuration matrix B (docs/MODEL.md, "Thrusters",
//! "Layout").
//!
//! Body axes are NED (x forward, y starboard, z down). A thruster k at r_k with unit thrust
//! direction d_k contributes the column t_k = [d_k; r_k x d_k] to the 6 x 8 matrix B (rows X,
//! Y, Z, K, M, N; T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2nd ed., Wiley 2021, ch. 11: tau = T(alpha) K u, here with K = I and u the thrusts in N).
//! Positive thrust is along d_k, which is the thruster's *forward* (stronger) direction.

use serde::{Deserialize, Serialize};

use super::{ConfigMatrix, MAX_THRUSTERS};

/// One thruster: body position [m] and unit direction of positive (forward) thrust.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thruster {
    pub position: [f64; 3],
    pub direction: [f64; 3],
}

/// The thruster arrangements. docs/MODEL.md, "Thrusters", has the numbers and their sources.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ThrusterLayout {
    /// BlueROV2 Heavy: four horizontal thrusters vectored at 45 degrees in the corners
    /// (T1-T4) and four vertical ones (T5-T8). Positions: C.-J. Wu, *6-DoF Modelling and
    /// Control of a Remotely Operated Vehicle*, Flinders University 2018, Table 4.2, which
    /// von Benzon et al. 2022, Table A1, give as rotations (both as reproduced by public
    /// reimplementations); the direction signs are ours (docs/MODEL.md, "Thrusters").
    #[default]
    BlueRov2Heavy,
    /// Five thrusters, one per controlled DOF like the paper's vehicle ("synergistically
    /// propelled by five propellers"; its geometry is not given): our own layout with a roll
    /// row identically zero and an invertible 5 x 5 matrix.
    FiveThrusters,
}

impl ThrusterLayout {
    /// How many of the [`MAX_THRUSTERS`] columns the layout uses.
    pub fn count(self) -> usize {
        match self {
            ThrusterLayout::BlueRov2Heavy => 8,
            ThrusterLayout::FiveThrusters => 5,
        }
    }

    /// The thrusters in column order; entries from [`ThrusterLayout::count`] on are zero.
    pub fn thrusters(self) -> [Thruster; MAX_THRUSTERS] {
        let t = |position, direction| Thruster {
            position,
            direction,
        };
        let none = t([0.0; 3], [0.0; 3]);
        match self {
            ThrusterLayout::BlueRov2Heavy => {
                // Horizontal ones face outwards; the front pair's forward (stronger) thrust
                // points aft, the rear pair's forward (Blue Robotics, forum answer on T200
                // orientation, docs/MODEL.md). Vertical ones push up (-z).
                let c = std::f64::consts::FRAC_1_SQRT_2;
                let up = [0.0, 0.0, -1.0];
                [
                    t([0.156, 0.111, 0.085], [-c, c, 0.0]),
                    t([0.156, -0.111, 0.085], [-c, -c, 0.0]),
                    t([-0.156, 0.111, 0.085], [c, c, 0.0]),
                    t([-0.156, -0.111, 0.085], [c, -c, 0.0]),
                    t([0.120, 0.218, 0.0], up),
                    t([0.120, -0.218, 0.0], up),
                    t([-0.120, 0.218, 0.0], up),
                    t([-0.120, -0.218, 0.0], up),
                ]
            }
            ThrusterLayout::FiveThrusters => {
                // Everything in the plane z = 0 and the vertical ones on the centre line, so
                // no thruster has a roll arm: K = r_y d_z - r_z d_y = 0 for all five.
                let up = [0.0, 0.0, -1.0];
                [
                    t([-0.10, -0.20, 0.0], [1.0, 0.0, 0.0]), // surge, port: X and +N
                    t([-0.10, 0.20, 0.0], [1.0, 0.0, 0.0]),  // surge, starboard: X and -N
                    t([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),     // sway, at the origin
                    t([0.15, 0.0, 0.0], up),                 // heave, front: -Z and +M
                    t([-0.15, 0.0, 0.0], up),                // heave, rear: -Z and -M
                    none,
                    none,
                    none,
                ]
            }
        }
    }

    /// B with columns t_k = [d_k; r_k x d_k] (Fossen 2021, ch. 11); unused columns zero.
    pub fn configuration_matrix(self) -> ConfigMatrix {
        let mut b = ConfigMatrix::zeros();
        for (k, th) in self.thrusters().iter().enumerate() {
            let ([rx, ry, rz], [dx, dy, dz]) = (th.position, th.direction);
            let col = [
                dx,
                dy,
                dz,
                ry * dz - rz * dy,
                rz * dx - rx * dz,
                rx * dy - ry * dx,
            ];
            for (i, v) in col.into_iter().enumerate() {
                b[(i, k)] = v;
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_have_the_documented_geometry() {
        let b = ThrusterLayout::BlueRov2Heavy.configuration_matrix();
        let c = std::f64::consts::FRAC_1_SQRT_2;
        // Yaw arm of the vectored thrusters: (0.156 + 0.111) / sqrt 2 = 0.1888 m.
        for (k, sign) in [(0, 1.0), (1, -1.0), (2, -1.0), (3, 1.0)] {
            assert!(
                (b[(5, k)] - sign * 0.267 * c).abs() < 1e-15,
                "N of T{}",
                k + 1
            );
            assert!(
                (b[(3, k)].abs() - 0.085 * c).abs() < 1e-15,
                "K of T{}",
                k + 1
            );
        }
        for k in 4..8 {
            assert_eq!(b[(2, k)], -1.0);
            assert_eq!(b[(3, k)].abs(), 0.218);
            assert_eq!(b[(4, k)].abs(), 0.120);
        }
        let five = ThrusterLayout::FiveThrusters.configuration_matrix();
        assert!(
            five.row(3).iter().all(|&x| x == 0.0),
            "roll row {}",
            five.row(3)
        );
        assert!(five.columns(5, 3).iter().all(|&x| x == 0.0));
        let rows = [0, 1, 2, 4, 5];
        let m5 = nalgebra::Matrix5::from_fn(|i, j| five[(rows[i], j)]);
        assert!(m5.determinant().abs() > 1e-3, "{m5}");
    }
}
