//! The random parts of the plant's environment, both optional and off by default
//! (docs/MODEL.md, "Gauss-Markov current" and "Measurement noise"):
//!
//! - a first-order Gauss-Markov ocean current added to the constant one, held over each
//!   communication step and advanced by its exact discretization;
//! - white measurement noise and a constant bias on what a navigation system measures: `eta`,
//!   `eta_dot` and `eta_ddot`, one sample per communication point.
//!
//! Everything is drawn from seeded xoshiro256++ streams (`rand_xoshiro`) with Marsaglia's polar
//! method and libm's `ln`, so a seed gives the same numbers on every platform, and the whole
//! generator state is part of [`Noise`] (serde: the FMU state). Changing one channel's std does
//! not change the draws of another: every enabled process draws all its channels.

use serde::{Deserialize, Serialize};

use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::{Rng, SeedableRng};

use crate::Vector5;
use crate::control::Measurement;
use crate::error::ModelError;
use crate::math::{exp, exp_m1, ln};
use crate::plant::PlantOutputs;

/// Independent standard normal draws from one seeded xoshiro256++ stream.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Gaussian {
    rng: Xoshiro256PlusPlus,
}

impl Gaussian {
    /// Stream `k` of `seed`: the generator seeded from `seed` by SplitMix64 (rand_xoshiro's
    /// `seed_from_u64`), then jumped `k` times by 2^128 draws, so streams never overlap.
    pub fn stream(seed: u64, k: u32) -> Self {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        for _ in 0..k {
            rng.jump();
        }
        Gaussian { rng }
    }

    /// A uniform number in [-1, 1) from the top 53 bits of one draw.
    fn uniform_pm1(&mut self) -> f64 {
        const ULP: f64 = 1.0 / (1u64 << 53) as f64;
        (self.rng.next_u64() >> 11) as f64 * (2.0 * ULP) - 1.0
    }

    /// Fills `out` with independent N(0, 1) draws, a pair per accepted point of Marsaglia's
    /// polar method (Marsaglia and Bray, SIAM Review 6(3), 1964): (v1, v2) uniform in the unit
    /// disc, s = v1^2 + v2^2, the pair v1 f, v2 f with f = sqrt(-2 ln s / s). An odd length
    /// discards the last pair's second draw.
    pub fn fill(&mut self, out: &mut [f64]) {
        for pair in out.chunks_mut(2) {
            let (v1, v2, s) = loop {
                let (v1, v2) = (self.uniform_pm1(), self.uniform_pm1());
                let s = v1 * v1 + v2 * v2;
                if s < 1.0 && s > 0.0 {
                    break (v1, v2, s);
                }
            };
            let f = (-2.0 * ln(s) / s).sqrt();
            pair[0] = v1 * f;
            if let Some(second) = pair.get_mut(1) {
                *second = v2 * f;
            }
        }
    }
}

/// The 15 channels of a measurement (or of its stds or biases): eta, eta_dot, eta_ddot.
fn channels(m: &Measurement) -> impl Iterator<Item = f64> + '_ {
    m.eta
        .iter()
        .chain(m.eta_dot.iter())
        .chain(m.eta_ddot.iter())
        .copied()
}

/// The default time constant of the Gauss-Markov current [s]: our choice (docs/MODEL.md,
/// "Gauss-Markov current"), variations over minutes.
pub const CURRENT_TIME_CONSTANT_DEFAULT: f64 = 60.0;

/// What [`Noise`] does: all zero (the default) is off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NoiseConfig {
    /// The seed of both processes (independent streams 0 and 1).
    pub seed: u64,
    /// Stationary std of the Gauss-Markov current, per earth axis (N, E, D) [m/s]; 0 = none.
    pub current_std: [f64; 3],
    /// Its time constant T [s] (> 0).
    pub current_time_constant: f64,
    /// Std of the white measurement noise per channel (in the units of the plant's outputs
    /// of the same names); 0 = none.
    pub std: Measurement,
    /// Constant measurement bias per channel.
    pub bias: Measurement,
}

impl Default for NoiseConfig {
    fn default() -> Self {
        NoiseConfig {
            seed: 0,
            current_std: [0.0; 3],
            current_time_constant: CURRENT_TIME_CONSTANT_DEFAULT,
            std: Measurement::default(),
            bias: Measurement::default(),
        }
    }
}

/// The state of the random processes: the Gauss-Markov current held over the coming step
/// and the measurement noise of the current communication point, with their generators.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    config: NoiseConfig,
    current_draws: Gaussian,
    sensor_draws: Gaussian,
    /// The Gauss-Markov component of the current [m/s, earth frame].
    current: [f64; 3],
    /// The measurement noise now: std times unit normal draws, per channel.
    sample: Measurement,
    /// Which processes are on (from the config).
    current_on: bool,
    sensor_noise_on: bool,
    measurement_on: bool,
}

fn invalid(name: &'static str, value: f64) -> ModelError {
    ModelError::InvalidParameter { name, value }
}

fn check(
    name: &'static str,
    values: impl IntoIterator<Item = f64>,
    ok: fn(f64) -> bool,
) -> Result<(), ModelError> {
    match values.into_iter().find(|&x| !ok(x)) {
        Some(x) => Err(invalid(name, x)),
        None => Ok(()),
    }
}

fn std_ok(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}

impl Noise {
    /// The processes at their start: the Gauss-Markov current drawn from its stationary
    /// distribution N(0, std^2), the first measurement noise drawn.
    pub fn new(config: &NoiseConfig) -> Result<Self, ModelError> {
        check("current_gm_std", config.current_std, std_ok)?;
        check(
            "current_gm_time_constant",
            [config.current_time_constant],
            |t| t.is_finite() && t > 0.0,
        )?;
        check("eta_noise_std", config.std.eta.iter().copied(), std_ok)?;
        check(
            "eta_dot_noise_std",
            config.std.eta_dot.iter().copied(),
            std_ok,
        )?;
        check(
            "eta_ddot_noise_std",
            config.std.eta_ddot.iter().copied(),
            std_ok,
        )?;
        check("eta_bias", config.bias.eta.iter().copied(), f64::is_finite)?;
        check(
            "eta_dot_bias",
            config.bias.eta_dot.iter().copied(),
            f64::is_finite,
        )?;
        check(
            "eta_ddot_bias",
            config.bias.eta_ddot.iter().copied(),
            f64::is_finite,
        )?;
        let mut noise = Noise {
            config: *config,
            current_draws: Gaussian::stream(config.seed, 0),
            sensor_draws: Gaussian::stream(config.seed, 1),
            current: [0.0; 3],
            sample: Measurement::default(),
            current_on: config.current_std.iter().any(|&s| s != 0.0),
            sensor_noise_on: channels(&config.std).any(|s| s != 0.0),
            measurement_on: channels(&config.std).any(|s| s != 0.0)
                || channels(&config.bias).any(|b| b != 0.0),
        };
        if noise.current_on {
            let mut n = [0.0; 3];
            noise.current_draws.fill(&mut n);
            noise.current = std::array::from_fn(|i| config.current_std[i] * n[i]);
        }
        noise.draw_sample();
        Ok(noise)
    }

    /// Whether the Gauss-Markov current is on (else [`Noise::current`] stays zero).
    pub fn current_varies(&self) -> bool {
        self.current_on
    }

    /// Whether the measurements differ from the truth at all (noise or bias).
    pub fn measurement_on(&self) -> bool {
        self.measurement_on
    }

    fn draw_sample(&mut self) {
        if !self.sensor_noise_on {
            return;
        }
        let mut n = [0.0; 15];
        self.sensor_draws.fill(&mut n);
        let std = &self.config.std;
        let scaled = |s: &Vector5, k: usize| Vector5::from_fn(|i, _| s[i] * n[k + i]);
        self.sample = Measurement {
            eta: scaled(&std.eta, 0),
            eta_dot: scaled(&std.eta_dot, 5),
            eta_ddot: scaled(&std.eta_ddot, 10),
        };
    }

    /// The Gauss-Markov component of the current over the coming step [m/s, earth frame].
    pub fn current(&self) -> [f64; 3] {
        self.current
    }

    /// To the next communication point, h later: the current by the exact discretization of
    /// v_dot = -v / T + w (white w, stationary std sigma),
    ///     v(t + h) = a v(t) + sigma sqrt(1 - a^2) n,   a = exp(-h / T),   n ~ N(0, 1)
    /// (1 - a^2 = -expm1(-2 h / T), accurate for h << T), then a new measurement noise sample.
    pub fn advance(&mut self, h: f64) {
        if self.current_on {
            let t = self.config.current_time_constant;
            let a = exp(-h / t);
            let b = (-exp_m1(-2.0 * h / t)).sqrt();
            let mut n = [0.0; 3];
            self.current_draws.fill(&mut n);
            let (v, std) = (self.current, self.config.current_std);
            self.current = std::array::from_fn(|i| a * v[i] + std[i] * b * n[i]);
        }
        self.draw_sample();
    }

    /// What the navigation system reports for the plant's `out`: truth + bias + noise, or
    /// the truth itself (its bits) when measurement noise and bias are off.
    pub fn measure(&self, out: &PlantOutputs) -> Measurement {
        if !self.measurement_on {
            return Measurement {
                eta: out.eta,
                eta_dot: out.eta_dot,
                eta_ddot: out.eta_ddot,
            };
        }
        let (b, n) = (&self.config.bias, &self.sample);
        Measurement {
            eta: out.eta + b.eta + n.eta,
            eta_dot: out.eta_dot + b.eta_dot + n.eta_dot,
            eta_ddot: out.eta_ddot + b.eta_ddot + n.eta_ddot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mean_var(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        (
            m,
            x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0),
        )
    }

    #[test]
    fn gaussian_draws_are_seeded_standard_normal_and_streams_differ() {
        let draws = |seed, k| {
            let mut g = Gaussian::stream(seed, k);
            let mut x = vec![0.0; 200_001]; // odd: the last pair is cut
            g.fill(&mut x);
            x
        };
        let x = draws(7, 0);
        assert_eq!(x, draws(7, 0));
        assert_ne!(x[..8], draws(7, 1)[..8]);
        assert_ne!(x[..8], draws(8, 0)[..8]);
        let (m, v) = mean_var(&x);
        // Standard errors: mean 1/sqrt(n) = 2.2e-3, variance sqrt(2/n) = 3.2e-3; 5 of them.
        assert!(m.abs() < 0.011, "mean {m}");
        assert!((v - 1.0).abs() < 0.016, "variance {v}");
        // Tail mass beyond 2 sigma: 4.55 %, binomial std 0.047 %.
        let tail = x.iter().filter(|v| v.abs() > 2.0).count() as f64 / x.len() as f64;
        assert!((tail - 0.0455).abs() < 0.0025, "P(|x| > 2) = {tail}");
        // Lag-1 correlation of successive draws (within and across pairs): std 1/sqrt(n).
        let c = x.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / x.len() as f64;
        assert!(c.abs() < 0.011, "lag-1 correlation {c}");
    }

    fn current_config(std: [f64; 3], t: f64) -> NoiseConfig {
        NoiseConfig {
            seed: 3,
            current_std: std,
            current_time_constant: t,
            ..Default::default()
        }
    }

    /// The north component over `n` steps of h, from the stationary start.
    fn current_series(h: f64, n: usize) -> (Vec<f64>, Vec<[f64; 3]>) {
        let mut noise = Noise::new(&current_config([0.1, 0.2, 0.0], 10.0)).unwrap();
        let mut all = Vec::with_capacity(n);
        for _ in 0..n {
            all.push(noise.current());
            noise.advance(h);
        }
        (all.iter().map(|v| v[0]).collect(), all)
    }

    #[test]
    fn gauss_markov_current_is_stationary_with_exponential_correlation() {
        for h in [0.1, 1.0] {
            let (north, all) = current_series(h, 400_000);
            // The down component has std 0: exactly zero throughout.
            assert!(all.iter().all(|v| v[2] == 0.0));
            let (m, var) = mean_var(&north);
            // The series is correlated over T / h steps: about n h / (2 T) independent values
            // (2,000 for h = 0.1, 20,000 for h = 1); 5 standard errors.
            let n_eff = north.len() as f64 * h / 20.0;
            assert!(m.abs() < 5.0 * 0.1 / n_eff.sqrt(), "h {h}: mean {m}");
            assert!(
                (var / 0.01 - 1.0).abs() < 5.0 * (2.0 / n_eff).sqrt(),
                "h {h}: variance {var}"
            );
            let east = all.iter().map(|v| v[1]).collect::<Vec<_>>();
            let (_, var_e) = mean_var(&east);
            assert!((var_e / 0.04 - 1.0).abs() < 5.0 * (2.0 / n_eff).sqrt());
            // The autocorrelation at lag 5 s is exp(-5 / 10) = 0.607.
            let lag = (5.0 / h).round() as usize;
            let r = north
                .iter()
                .zip(&north[lag..])
                .map(|(a, b)| (a - m) * (b - m))
                .sum::<f64>()
                / ((north.len() - lag) as f64 * var);
            assert!(
                (r - exp(-0.5)).abs() < 5.0 / n_eff.sqrt(),
                "h {h}: correlation at 5 s {r}"
            );
        }
    }

    #[test]
    fn measurements_are_the_truth_bit_for_bit_when_off_and_truth_plus_bias_without_noise() {
        let out = PlantOutputs {
            eta: Vector5::new(1.0, -0.0, 3.0, 0.1, -0.2),
            eta_dot: Vector5::repeat(-0.0),
            eta_ddot: Vector5::new(1e-300, 2.0, 3.0, 4.0, 5.0),
            ..Default::default()
        };
        let bits = |v: &Vector5| v.map(f64::to_bits);
        let mut off = Noise::new(&NoiseConfig::default()).unwrap();
        let before = off.clone();
        off.advance(1e-3);
        assert_eq!(off, before, "nothing drawn, nothing changes");
        let m = off.measure(&out);
        assert_eq!(bits(&m.eta), bits(&out.eta));
        assert_eq!(bits(&m.eta_dot), bits(&out.eta_dot));
        assert_eq!(bits(&m.eta_ddot), bits(&out.eta_ddot));
        let bias = Measurement {
            eta: Vector5::new(0.5, 0.0, 0.0, 0.01, 0.0),
            ..Default::default()
        };
        let mut biased = Noise::new(&NoiseConfig {
            bias,
            ..Default::default()
        })
        .unwrap();
        biased.advance(1e-3);
        let m = biased.measure(&out);
        assert_eq!(m.eta, out.eta + bias.eta);
        assert_eq!(m.eta_ddot, out.eta_ddot);
    }

    #[test]
    fn measurement_noise_has_its_std_per_channel_and_leaves_other_channels_alone() {
        let std = Measurement {
            eta: Vector5::new(0.05, 0.05, 0.02, 0.0, 0.01),
            eta_dot: Vector5::new(0.0, 0.0, 0.0, 0.0, 0.0),
            eta_ddot: Vector5::new(0.1, 0.1, 0.1, 0.0, 0.0),
        };
        let config = NoiseConfig {
            seed: 11,
            std,
            ..Default::default()
        };
        let out = PlantOutputs {
            eta: Vector5::new(1.0, 2.0, 3.0, 0.1, 0.2),
            eta_dot: Vector5::new(0.1, 0.2, 0.3, 0.0, 0.0),
            ..Default::default()
        };
        let mut noise = Noise::new(&config).unwrap();
        let n = 100_000;
        let mut e: Vec<Vec<f64>> = (0..15).map(|_| Vec::with_capacity(n)).collect();
        for _ in 0..n {
            let m = noise.measure(&out);
            let d = [
                m.eta - out.eta,
                m.eta_dot - out.eta_dot,
                m.eta_ddot - out.eta_ddot,
            ];
            for (k, x) in d.iter().flat_map(|v| v.iter()).enumerate() {
                e[k].push(*x);
            }
            noise.advance(1e-3);
        }
        for (k, (series, s)) in e.iter().zip(channels(&std)).enumerate() {
            let (m, v) = mean_var(series);
            if s == 0.0 {
                assert!(series.iter().all(|x| *x == 0.0), "channel {k}");
            } else {
                // 5 standard errors of the mean and of the std (s / sqrt(2 n)).
                assert!(
                    m.abs() < 5.0 * s / (n as f64).sqrt(),
                    "channel {k}: mean {m}"
                );
                let r = v.sqrt() / s - 1.0;
                assert!(
                    r.abs() < 5.0 / (2.0 * n as f64).sqrt(),
                    "channel {k}: std {r}"
                );
            }
        }
        // Changing one channel's std leaves the others' draws as they were.
        let mut other = config;
        other.std.eta[0] = 0.2;
        let (mut a, mut b) = (Noise::new(&config).unwrap(), Noise::new(&other).unwrap());
        for _ in 0..10 {
            let (ma, mb) = (a.measure(&out), b.measure(&out));
            assert_eq!(ma.eta[1], mb.eta[1]);
            assert_eq!(ma.eta_ddot, mb.eta_ddot);
            // the same draw, scaled (to the rounding of 1 + noise)
            let ratio = (mb.eta[0] - 1.0) / (ma.eta[0] - 1.0);
            assert!((ratio - 4.0).abs() < 1e-12, "ratio {ratio}");
            a.advance(1e-3);
            b.advance(1e-3);
        }
    }

    #[test]
    fn the_state_round_trips_and_continues_with_the_same_draws() {
        let config = NoiseConfig {
            seed: 5,
            current_std: [0.1, 0.1, 0.05],
            std: Measurement {
                eta: Vector5::repeat(0.01),
                ..Default::default()
            },
            ..Default::default()
        };
        let mut a = Noise::new(&config).unwrap();
        a.advance(0.1);
        let json = serde_json::to_string(&a).unwrap();
        let mut b: Noise = serde_json::from_str(&json).unwrap();
        for _ in 0..5 {
            a.advance(0.1);
            b.advance(0.1);
        }
        assert_eq!(a, b);
        assert_ne!(a.current(), Noise::new(&config).unwrap().current());
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let refused = |c: NoiseConfig| Noise::new(&c).unwrap_err().to_string();
        let mut c = NoiseConfig::default();
        c.current_std[1] = -0.1;
        assert!(refused(c).contains("current_gm_std = -0.1"));
        let c = NoiseConfig {
            current_time_constant: 0.0,
            ..Default::default()
        };
        assert!(refused(c).contains("current_gm_time_constant = 0"));
        let mut c = NoiseConfig::default();
        c.std.eta_ddot[4] = f64::NAN;
        assert!(refused(c).contains("eta_ddot_noise_std = NaN"));
        let mut c = NoiseConfig::default();
        c.bias.eta_dot[0] = f64::INFINITY;
        assert!(refused(c).contains("eta_dot_bias = inf"));
    }
}
