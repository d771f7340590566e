//! The thrusts over time: failures that take effect during a run and the delay before the
//! allocator learns of them, dead band, first-order lag and electrical power (docs/MODEL.md,
//! "Thrusters", "Failures", "Dead band, lag" and "Power").

use serde::{Deserialize, Serialize};

use super::allocation::{Allocation, Allocator};
use super::{ConfigMatrix, MAX_THRUSTERS, ThrusterConfig, Vector8};
use crate::Vector5;
use crate::error::ModelError;
use crate::math::exp;

/// What [`Thrusters::step`] produces.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThrusterOutputs {
    /// The generalized force of the actual (lagged) thrusts, B T, rows X, Y, Z, M, N.
    pub tau: Vector5,
    /// Its roll moment (row K): 0 up to rounding, except through the dead band.
    pub roll: f64,
    /// The actual thrusts [N]; 0 for failed and unused thrusters.
    pub thrust: [f64; MAX_THRUSTERS],
    /// Total electrical power of the actual thrusts [W].
    pub power: f64,
    /// The allocation's alpha for this step's command.
    pub alpha: f64,
}

/// The thrusters: configuration, the allocation before and after the allocator knows of the
/// failures, and the actual thrusts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thrusters {
    config: ThrusterConfig,
    /// The allocation that counts on every thruster of the layout (until the failures are
    /// detected).
    unaware: Allocator,
    /// The allocation without the failed thrusters (from `failure_time + detection_delay`).
    aware: Allocator,
    /// The actual thrusts (the lag's state).
    thrust: [f64; MAX_THRUSTERS],
}

/// Whether the communication point t has reached the instant `at`, to a relative 1e-9: a
/// master's clock that sums its steps lands within rounding of k h, on either side.
fn reached(t: f64, at: f64) -> bool {
    t >= at - 1e-9 * at.abs().max(1.0)
}

impl Thrusters {
    /// Validates `config` and precomputes both allocations ([`Allocator::new`]).
    pub fn new(config: ThrusterConfig) -> Result<Self, ModelError> {
        config.validate()?;
        let aware = Allocator::new(&config, &config.failed)?;
        let unaware = if config.failed.contains(&true) {
            Allocator::new(&config, &[false; MAX_THRUSTERS])?
        } else {
            aware
        };
        Ok(Thrusters {
            config,
            unaware,
            aware,
            thrust: [0.0; MAX_THRUSTERS],
        })
    }

    pub fn config(&self) -> &ThrusterConfig {
        &self.config
    }

    /// The thrust configuration matrix B (6 x 8, rows X, Y, Z, K, M, N).
    pub fn configuration_matrix(&self) -> &ConfigMatrix {
        &self.aware.b
    }

    /// The allocation once the failures are known (without failures: the only one).
    pub fn allocator(&self) -> &Allocator {
        &self.aware
    }

    /// The actual thrusts [N].
    pub fn thrust(&self) -> &[f64; MAX_THRUSTERS] {
        &self.thrust
    }

    /// All thrusts back to 0.
    pub fn reset(&mut self) {
        self.thrust = [0.0; MAX_THRUSTERS];
    }

    /// Whether the failed thrusters produce nothing at communication point t (from
    /// `failure_time` on).
    pub fn failed_at(&self, t: f64) -> bool {
        reached(t, self.config.failure_time)
    }

    /// Whether the allocator knows of the failures at communication point t (from
    /// `failure_time + detection_delay` on).
    pub fn detected_at(&self, t: f64) -> bool {
        reached(t, self.config.failure_time + self.config.detection_delay)
    }

    /// Allocates `tau_cmd` as the allocator does once it knows of the failures.
    pub fn allocate(&self, tau_cmd: &Vector5) -> Result<Allocation, ModelError> {
        self.aware.allocate(tau_cmd)
    }

    /// The thrust commands for `tau_cmd` at communication point t: the allocation with what
    /// the allocator knows at t, then the dead band, and the failed thrusters at 0 once their
    /// failure has taken effect. Its `tau` and `roll` are B of these commands: the force the
    /// thrusts settle at when the command is held (what the actuators can actually give).
    pub fn command(&self, tau_cmd: &Vector5, t: f64) -> Result<Allocation, ModelError> {
        let allocator = if self.detected_at(t) {
            &self.aware
        } else {
            &self.unaware
        };
        let alloc = allocator.allocate(tau_cmd)?;
        let dead = self.failed_at(t);
        let mut changed = false;
        let u = Vector8::from_fn(|k, _| {
            let c = alloc.u[k];
            if c.abs() < self.config.dead_band || (dead && self.config.failed[k]) {
                changed |= c != 0.0;
                0.0
            } else {
                c
            }
        });
        Ok(if changed {
            self.aware.allocation(u, alloc.alpha)
        } else {
            alloc
        })
    }

    /// Allocates `tau_cmd` at communication point t ([`Thrusters::command`]) and advances the
    /// actual thrusts over a step h [s] with that command held ([`Thrusters::advance`]). On
    /// error the state is unchanged.
    pub fn step(
        &mut self,
        tau_cmd: &Vector5,
        t: f64,
        h: f64,
    ) -> Result<ThrusterOutputs, ModelError> {
        let cmd = self.command(tau_cmd, t)?;
        self.advance(&cmd, t, h)
    }

    /// Advances the actual thrusts from communication point t over a step h [s] with `cmd`,
    /// the [`Thrusters::command`] at t, held: T <- T_c + (T - T_c) exp(-h / tau_lag), the
    /// exact solution of tau_lag T' = T_c - T over the step. A failed thruster's thrust is 0
    /// at every point from `failure_time` on. On error the state is unchanged.
    pub fn advance(
        &mut self,
        cmd: &Allocation,
        t: f64,
        h: f64,
    ) -> Result<ThrusterOutputs, ModelError> {
        if !h.is_finite() {
            return Err(ModelError::NonFinite { quantity: "h" });
        }
        if h < 0.0 {
            return Err(ModelError::InvalidParameter {
                name: "h",
                value: h,
            });
        }
        if !t.is_finite() {
            return Err(ModelError::NonFinite { quantity: "t" });
        }
        let decay = if self.config.tau_lag > 0.0 {
            exp(-h / self.config.tau_lag)
        } else {
            0.0
        };
        for (x, &c) in self.thrust.iter_mut().zip(cmd.u.iter()) {
            *x = c + (*x - c) * decay;
        }
        if self.failed_at(t + h) {
            for (x, &failed) in self.thrust.iter_mut().zip(self.config.failed.iter()) {
                if failed {
                    *x = 0.0;
                }
            }
        }
        Ok(self.outputs(cmd.alpha))
    }

    /// Outputs of the actual thrusts, reporting `alpha`.
    pub fn outputs(&self, alpha: f64) -> ThrusterOutputs {
        let t = Vector8::from(self.thrust);
        let w = self.aware.b * t;
        let power = self
            .thrust
            .iter()
            .map(|&x| {
                let c = if x >= 0.0 {
                    self.config.power_forward
                } else {
                    self.config.power_reverse
                };
                // |T|^1.5 as |T| sqrt|T|: sqrt is exactly rounded, pow is not (uuv::math).
                c * x.abs() * x.abs().sqrt()
            })
            .sum();
        ThrusterOutputs {
            tau: Vector5::new(w[0], w[1], w[2], w[4], w[5]),
            roll: w[3],
            thrust: self.thrust,
            power,
            alpha,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thrusters::allocation::tests::Rng;
    use crate::thrusters::{
        T200_FORWARD_MAX, T200_POWER_FORWARD, T200_POWER_REVERSE, T200_REVERSE_MAX, ThrusterLayout,
    };

    fn thrusters(layout: ThrusterLayout) -> Thrusters {
        Thrusters::new(ThrusterConfig::with_layout(layout)).unwrap()
    }

    #[test]
    fn lag_step_response_is_exact() {
        let tau_lag = 0.05;
        let cmd = Vector5::new(10.0, -5.0, 8.0, 1.0, -0.5);
        for h in [1e-3, 7e-3, 0.02] {
            let mut t = thrusters(ThrusterLayout::BlueRov2Heavy);
            let u = t.allocate(&cmd).unwrap().u;
            let mut worst = 0.0f64;
            for n in 1..=(0.5 / h) as usize {
                let out = t.step(&cmd, (n - 1) as f64 * h, h).unwrap();
                let step = 1.0 - exp(-(n as f64) * h / tau_lag);
                for (k, (&tk, &uk)) in out.thrust.iter().zip(u.iter()).enumerate() {
                    let err = (tk / uk - step).abs();
                    assert!(err < 1e-12, "h {h}, step {n}, T{}: {err:e}", k + 1);
                    worst = worst.max(err);
                }
                assert!((out.tau - cmd * step).amax() < 1e-12 * cmd.amax());
            }
            println!("h = {h}: largest |T/u - (1 - exp(-t/tau))| = {worst:e}");
        }
        // tau_lag = 0: the thrust is the command at once.
        let c = ThrusterConfig {
            tau_lag: 0.0,
            ..Default::default()
        };
        let mut t = Thrusters::new(c).unwrap();
        let out = t.step(&cmd, 0.0, 1e-3).unwrap();
        assert_eq!(out.thrust, t.allocate(&cmd).unwrap().u);
    }

    #[test]
    fn dead_band_drops_small_thrusts() {
        let c = ThrusterConfig {
            tau_lag: 0.0,
            dead_band: 2.0,
            ..Default::default()
        };
        let mut t = Thrusters::new(c).unwrap();
        let mut rng = Rng(5);
        let mut dropped = 0;
        for _ in 0..200 {
            let cmd = rng.command(10.0, 1.0);
            let u = t.allocate(&cmd).unwrap().u;
            let out = t.step(&cmd, 0.0, 1e-3).unwrap();
            for (&tk, &uk) in out.thrust.iter().zip(u.iter()) {
                let expected = if uk.abs() < 2.0 { 0.0 } else { uk };
                assert_eq!(tk, expected);
                dropped += usize::from(expected == 0.0);
            }
        }
        assert!(dropped > 100, "{dropped}");
    }

    #[test]
    fn power_follows_the_t200_fit() {
        let c = ThrusterConfig {
            tau_lag: 0.0,
            ..Default::default()
        };
        let mut t = Thrusters::new(c).unwrap();
        let out = t
            .step(&Vector5::new(30.0, 10.0, -20.0, 1.0, 2.0), 0.0, 1e-3)
            .unwrap();
        let expected: f64 = out
            .thrust
            .iter()
            .map(|&x| {
                let c = if x >= 0.0 { 0.997 } else { 1.450 };
                c * x.abs() * x.abs().sqrt()
            })
            .sum();
        assert!((out.power - expected).abs() < 1e-12 * expected);
        // At full thrust the fit is within 4 % (forward: 368 W vs 381 W measured) and 6 %
        // (reverse: 366 W vs 389 W) of Blue Robotics' 16 V data.
        let fwd = T200_POWER_FORWARD * T200_FORWARD_MAX * T200_FORWARD_MAX.sqrt();
        let rev = T200_POWER_REVERSE * T200_REVERSE_MAX * T200_REVERSE_MAX.sqrt();
        assert!((fwd / 381.3 - 1.0).abs() < 0.04, "{fwd}");
        assert!((rev / 388.8 - 1.0).abs() < 0.06, "{rev}");
        assert_eq!(t.step(&Vector5::zeros(), 0.0, 1e-3).unwrap().power, 0.0);
    }

    #[test]
    fn no_input_gives_a_nan() {
        let mut t = thrusters(ThrusterLayout::BlueRov2Heavy);
        let bad = Vector5::new(1.0, f64::NAN, 0.0, 0.0, 0.0);
        assert!(matches!(
            t.allocate(&bad),
            Err(ModelError::NonFinite {
                quantity: "tau_cmd"
            })
        ));
        assert!(t.step(&Vector5::repeat(f64::INFINITY), 0.0, 1e-3).is_err());
        assert!(t.step(&Vector5::zeros(), 0.0, f64::NAN).is_err());
        assert!(matches!(
            t.step(&Vector5::zeros(), 0.0, -1e-3),
            Err(ModelError::InvalidParameter { name: "h", .. })
        ));
        assert_eq!(t.thrust(), &[0.0; 8], "a refused step leaves the state");
        // Huge and tiny finite commands: finite outputs, the direction kept.
        for scale in [f64::MAX, 1e300, 1e-300, 5e-324] {
            let cmd = Vector5::new(1.0, -0.5, 0.25, 0.1, -0.1) * scale;
            let a = t.allocate(&cmd).unwrap();
            assert!(
                a.u.iter().all(|x| x.is_finite()) && a.alpha.is_finite(),
                "{scale}"
            );
            assert!((0.0..=1.0).contains(&a.alpha));
            let out = t.step(&cmd, 0.0, 1e-3).unwrap();
            assert!(out.tau.iter().all(|x| x.is_finite()) && out.power.is_finite());
        }
        let a = t.allocate(&Vector5::zeros()).unwrap();
        assert_eq!((a.alpha, a.u, a.roll), (1.0, [0.0; 8], 0.0));
    }

    #[test]
    fn a_failure_during_the_run_is_detected_after_the_delay() {
        let h = 1e-3;
        let cmd = Vector5::new(10.0, -5.0, 8.0, 1.0, -0.5);
        let healthy = thrusters(ThrusterLayout::BlueRov2Heavy);
        for k in 0..8 {
            let c = ThrusterConfig {
                failure_time: 0.2,
                detection_delay: 0.05,
                failed: std::array::from_fn(|j| j == k),
                ..Default::default()
            };
            let mut t = Thrusters::new(c).unwrap();
            let mut reference = healthy;
            for n in 0..1000 {
                let tk = n as f64 * h;
                let cmd_now = t.command(&cmd, tk).unwrap();
                let out = t.step(&cmd, tk, h).unwrap();
                let ref_out = reference.step(&cmd, tk, h).unwrap();
                if n < 199 {
                    // Before the failure: the healthy thrusters' bits.
                    assert_eq!(out, ref_out, "T{} at {tk}", k + 1);
                } else if n == 199 {
                    // The step that ends at the failure: thruster k reads 0 from there.
                    assert_eq!(out.thrust[k], 0.0);
                    for j in (0..8).filter(|&j| j != k) {
                        assert_eq!(out.thrust[j], ref_out.thrust[j]);
                    }
                } else if n < 250 {
                    // Failed, not yet detected: the allocation still counts on thruster k
                    // (the healthy one's), which produces nothing.
                    assert_eq!(out.thrust[k], 0.0);
                    assert_eq!(cmd_now.u[k], 0.0);
                    let healthy_alloc = healthy.allocate(&cmd).unwrap();
                    for j in (0..8).filter(|&j| j != k) {
                        assert_eq!(cmd_now.u[j], healthy_alloc.u[j]);
                    }
                    // The force it settles at falls short of the command.
                    assert!(
                        (cmd_now.tau - cmd).amax() > 1e-3,
                        "T{} {}",
                        k + 1,
                        cmd_now.tau
                    );
                } else {
                    // Detected: the others produce the command again.
                    assert_eq!(out.thrust[k], 0.0);
                    assert!((cmd_now.tau - cmd).amax() < 1e-12, "T{}", k + 1);
                }
            }
            // At the end the thrusts have settled on the reallocated command.
            assert!((t.outputs(1.0).tau - cmd).amax() < 1e-4, "T{}", k + 1);
        }
    }

    #[test]
    fn a_failure_from_the_start_is_the_configured_failure() {
        // failure_time = 0 and no delay: the allocator without the thruster from the first
        // step, as a `failed` configuration has always meant.
        let cmd = Vector5::new(30.0, 10.0, -20.0, 1.0, 2.0);
        for k in 0..8 {
            let c = ThrusterConfig {
                failed: std::array::from_fn(|j| j == k),
                ..Default::default()
            };
            let mut t = Thrusters::new(c).unwrap();
            let aware = Allocator::new(&c, &c.failed).unwrap();
            for n in 0..50 {
                let tk = n as f64 * 1e-3;
                assert_eq!(t.command(&cmd, tk).unwrap(), aware.allocate(&cmd).unwrap());
                t.step(&cmd, tk, 1e-3).unwrap();
                assert_eq!(t.thrust()[k], 0.0);
            }
        }
    }
}
