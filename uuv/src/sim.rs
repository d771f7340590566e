//! The closed loop of the paper scenario in plain Rust (plant + either controller), with the
//! exact communication protocol of `docs/ARCHITECTURE.md`, so that the FMU masters reproduce
//! it to round-off.

use serde::{Deserialize, Serialize};

use crate::Vector5;
use crate::control::{ControlOutput, Controller, ControllerState, Ftdsmc, Measurement, Pd};
use crate::error::ModelError;
use crate::plant::{Plant, PlantConfig, PlantOutputs, PlantState, Stepper};
use crate::scenario::{PaperReference, ReferenceSample};

/// Settling threshold of the metrics [m or rad].
pub const SETTLING_BAND: f64 = 0.02;

/// A desired trajectory the closed loop samples at each communication point: the paper's
/// ([`PaperReference`], the default) or any other, e.g. a guidance law's output whose heading
/// is wrapped into (-pi, pi] (the controllers wrap the angular errors, `control::tracking_error`).
pub trait ReferenceTrajectory {
    /// eta_d and its first two derivatives at time t.
    fn sample(&self, t: f64) -> ReferenceSample;
}

impl ReferenceTrajectory for PaperReference {
    fn sample(&self, t: f64) -> ReferenceSample {
        PaperReference::sample(self, t)
    }
}

impl ReferenceTrajectory for crate::scenario::Circle {
    fn sample(&self, t: f64) -> ReferenceSample {
        crate::scenario::Circle::sample(self, t)
    }
}

/// Everything one run needs; `R` is the reference trajectory (the paper's by default).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimConfig<R = PaperReference> {
    pub plant: PlantConfig,
    pub initial: PlantState,
    pub controller: Controller,
    pub reference: R,
    /// Communication step [s].
    pub h: f64,
    /// Horizon [s].
    pub t_end: f64,
}

impl SimConfig {
    /// docs/MODEL.md, "The paper scenario": 100 s at 1 ms from rest with the given controller.
    pub fn paper(controller: Controller) -> Self {
        SimConfig {
            plant: PlantConfig::default(),
            initial: PlantState::default(),
            controller,
            reference: PaperReference::default(),
            h: 1e-3,
            t_end: 100.0,
        }
    }

    pub fn paper_ftdsmc() -> Self {
        Self::paper(Controller::Ftdsmc(Ftdsmc::paper_default()))
    }

    pub fn paper_pd() -> Self {
        Self::paper(Controller::Pd(Pd::default()))
    }

    /// The setting of the linearized step bounds (docs/MODEL.md, "Communication step
    /// bounds"): the paper scenario at step h without the disturbance, started 1e-3 off the
    /// reference on every axis and moving with it.
    pub fn small_signal(controller: Controller, h: f64) -> Self {
        let mut config = Self::paper(controller);
        config.h = h;
        config.plant.disturbance.enabled = false;
        let r = config.reference.sample(0.0);
        config.initial.eta = r.eta_d + Vector5::repeat(1e-3);
        config.initial.nu = crate::vehicle::j_inverse(&config.initial.eta)
            .expect("the paper reference's pitch is far from +-pi/2")
            * r.eta_d_dot;
        config
    }
}

impl<R> SimConfig<R> {
    /// The same run tracking another reference trajectory.
    pub fn with_reference<S>(self, reference: S) -> SimConfig<S> {
        SimConfig {
            plant: self.plant,
            initial: self.initial,
            controller: self.controller,
            reference,
            h: self.h,
            t_end: self.t_end,
        }
    }

    /// Number of communication steps.
    pub fn steps(&self) -> usize {
        (self.t_end / self.h).round() as usize
    }
}

/// What is recorded at each communication point t_k.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    pub plant: PlantOutputs,
    pub control: ControlOutput,
}

/// FNV-1a (64 bit) over the bits of every sample's eta, nu, eta_dot, eta_ddot, tau, e and s,
/// in that order: a run's fingerprint, equal only if every one of those numbers is equal bit
/// for bit. Fed one sample at a time, so a master can fingerprint a run without keeping it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrajectoryHash(u64);

impl Default for TrajectoryHash {
    fn default() -> Self {
        TrajectoryHash(0xcbf2_9ce4_8422_2325)
    }
}

impl TrajectoryHash {
    pub fn push(&mut self, s: &Sample) {
        let (p, c) = (&s.plant, &s.control);
        for v in [p.eta, p.nu, p.eta_dot, p.eta_ddot, c.tau, c.e, c.s] {
            for b in v.iter().flat_map(|x| x.to_bits().to_le_bytes()) {
                self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }

    pub fn value(&self) -> u64 {
        self.0
    }
}

/// The [`TrajectoryHash`] of a whole run.
pub fn trajectory_hash(samples: &[Sample]) -> u64 {
    let mut h = TrajectoryHash::default();
    samples.iter().for_each(|s| h.push(s));
    h.value()
}

/// The closed loop as a resumable machine: cloning it mid-run and continuing the clone gives
/// exactly the same samples as continuing the original.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoop<R = PaperReference> {
    pub config: SimConfig<R>,
    /// The plant and its state (`plant.x`), as the plant FMU holds them.
    pub plant: Stepper,
    pub controller_state: ControllerState,
    /// The tau the plant currently holds (tau_{k-1}); zero before the first step.
    pub tau_applied: Vector5,
    /// Index k of the next communication point.
    pub k: usize,
    /// The time the slaves' states are at: t_(k-1) + h in floating point (0 at the start).
    /// An FMU slave evaluates its outputs at this time, which can differ from k h by an
    /// ulp; mirroring it keeps this loop bit-identical to the FMUs under any master.
    pub t_state: f64,
}

impl<R: ReferenceTrajectory + Copy> ClosedLoop<R> {
    pub fn new(config: SimConfig<R>) -> Result<Self, ModelError> {
        Ok(ClosedLoop {
            plant: Stepper::new(Plant::new(&config.plant)?, config.initial),
            controller_state: config.controller.initial_state(),
            tau_applied: Vector5::zeros(),
            k: 0,
            t_state: 0.0,
            config,
        })
    }

    /// The master's communication point t_k = k h (computed, not accumulated).
    pub fn time(&self) -> f64 {
        self.k as f64 * self.config.h
    }

    /// Protocol steps 1-2 at t_k: plant outputs (with the held tau) and the controller's output,
    /// evaluated at the slaves' own time `t_state` as an FMU does.
    pub fn sample(&self) -> Result<Sample, ModelError> {
        let t = self.t_state;
        let (plant, _) = self.plant.outputs(t, &self.tau_applied)?;
        plant.check_finite()?;
        let meas = Measurement {
            eta: plant.eta,
            eta_dot: plant.eta_dot,
            eta_ddot: plant.eta_ddot,
        };
        let reference = self.config.reference.sample(t);
        let control = self
            .config
            .controller
            .output(&self.controller_state, &meas, &reference)?;
        Ok(Sample { t, plant, control })
    }

    /// One communication step: sample at t_k, then step the plant and the controller to t_k + h.
    /// Returns the sample of t_k.
    pub fn step(&mut self) -> Result<Sample, ModelError> {
        let sample = self.sample()?;
        // The step runs from the master's t_k, like fmi2DoStep(t_k, h).
        let (t, h) = (self.time(), self.config.h);
        self.tau_applied = sample.control.tau;
        self.plant.step(t, h, &self.tau_applied)?;
        let p = &sample.plant;
        let meas = Measurement {
            eta: p.eta,
            eta_dot: p.eta_dot,
            eta_ddot: p.eta_ddot,
        };
        let reference = self.config.reference.sample(t);
        self.config
            .controller
            .advance(&mut self.controller_state, &meas, &reference, h)?;
        self.k += 1;
        self.t_state = t + h;
        Ok(sample)
    }
}

/// Time series of one run: samples at t_0 ... t_N (the last one is read, not stepped from).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimResult {
    pub samples: Vec<Sample>,
}

/// Runs the closed loop to the horizon.
pub fn simulate<R: ReferenceTrajectory + Copy>(
    config: &SimConfig<R>,
) -> Result<SimResult, ModelError> {
    let mut lp = ClosedLoop::new(*config)?;
    let n = config.steps();
    let mut samples = Vec::with_capacity(n + 1);
    for _ in 0..n {
        samples.push(lp.step()?);
    }
    samples.push(lp.sample()?);
    Ok(SimResult { samples })
}

/// How a run that may fail ended: the samples before the failure, and the failure.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub result: SimResult,
    /// None when the run reached the horizon; else the master's time t_k of the step that
    /// failed and why (a pitch at the singularity, which the plant FMU reports as
    /// `fmi2Discard`, or a non-finite value).
    pub failure: Option<(f64, ModelError)>,
}

/// [`simulate`] that keeps what it has when a step fails (a run that capsizes or blows up),
/// for sweeps that look for the limits.
pub fn simulate_to_failure<R: ReferenceTrajectory + Copy>(
    config: &SimConfig<R>,
) -> Result<Outcome, ModelError> {
    let mut lp = ClosedLoop::new(*config)?;
    let n = config.steps();
    let mut samples = Vec::with_capacity(n + 1);
    let mut failure = None;
    for _ in 0..n {
        match lp.step() {
            Ok(sample) => samples.push(sample),
            Err(e) => {
                failure = Some((lp.time(), e));
                break;
            }
        }
    }
    if failure.is_none() {
        match lp.sample() {
            Ok(sample) => samples.push(sample),
            Err(e) => failure = Some((lp.time(), e)),
        }
    }
    Ok(Outcome {
        result: SimResult { samples },
        failure,
    })
}

/// The run's figures of merit, per axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// RMS of e over the second half of the run, t in [t_end / 2, t_end].
    pub late_rms: [f64; 5],
    /// max |e| over the same late window: the error left after the transient.
    pub late_max_abs_error: [f64; 5],
    /// max |e| over the whole run: the largest excursion (e.g. the pitch a failure costs).
    #[serde(default)]
    pub max_abs_error: [f64; 5],
    /// The time after which |e| stays below [`SETTLING_BAND`] (None: never settles).
    pub settling_time: [Option<f64>; 5],
    /// max |tau|.
    pub max_abs_tau: [f64; 5],
    /// Total variation sum_k |tau_k - tau_(k-1)|: a chattering measure.
    pub total_variation: [f64; 5],
}

/// [`Metrics`] computed sample by sample, without keeping the run: what a master that does
/// not record (the campaign worker) uses, and what [`SimResult::metrics`] is made of, so both
/// give the same bits. The late window is t >= `t_end` / 2 of the run's planned end.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    late_from: f64,
    late_sum_sq: [f64; 5],
    late_n: usize,
    late_max: [f64; 5],
    max_abs_error: [f64; 5],
    /// Time of the first sample after the last one outside the band; None while outside.
    settled_at: [Option<f64>; 5],
    max_abs_tau: [f64; 5],
    total_variation: [f64; 5],
    last_tau: Option<Vector5>,
}

impl MetricsAccumulator {
    pub fn new(t_end: f64) -> Self {
        MetricsAccumulator {
            late_from: 0.5 * t_end,
            late_sum_sq: [0.0; 5],
            late_n: 0,
            late_max: [0.0; 5],
            max_abs_error: [0.0; 5],
            settled_at: [Some(0.0); 5],
            max_abs_tau: [0.0; 5],
            total_variation: [0.0; 5],
            last_tau: None,
        }
    }

    pub fn push(&mut self, s: &Sample) {
        let late = s.t >= self.late_from;
        if late {
            self.late_n += 1;
        }
        for i in 0..5 {
            let (e, tau) = (s.control.e[i], s.control.tau[i]);
            if late {
                self.late_sum_sq[i] += e * e;
                self.late_max[i] = self.late_max[i].max(e.abs());
            }
            self.max_abs_error[i] = self.max_abs_error[i].max(e.abs());
            if e.abs() >= SETTLING_BAND {
                self.settled_at[i] = None;
            } else if self.settled_at[i].is_none() {
                self.settled_at[i] = Some(s.t);
            }
            self.max_abs_tau[i] = self.max_abs_tau[i].max(tau.abs());
            if let Some(last) = &self.last_tau {
                self.total_variation[i] += (tau - last[i]).abs();
            }
        }
        self.last_tau = Some(s.control.tau);
    }

    pub fn metrics(&self) -> Metrics {
        let n = self.late_n.max(1) as f64;
        Metrics {
            late_rms: self.late_sum_sq.map(|x| (x / n).sqrt()),
            late_max_abs_error: self.late_max,
            max_abs_error: self.max_abs_error,
            settling_time: self.settled_at,
            max_abs_tau: self.max_abs_tau,
            total_variation: self.total_variation,
        }
    }
}

impl SimResult {
    /// max |e| over t >= `t_from`, per axis (0 where no sample is that late).
    pub fn max_abs_error_after(&self, t_from: f64) -> [f64; 5] {
        let mut m = [0.0f64; 5];
        for s in self.samples.iter().filter(|s| s.t >= t_from) {
            for (m, e) in m.iter_mut().zip(s.control.e.iter()) {
                *m = m.max(e.abs());
            }
        }
        m
    }

    /// The metrics of the run, its end being the last sample's time.
    pub fn metrics(&self) -> Metrics {
        let mut acc = MetricsAccumulator::new(self.samples.last().map_or(0.0, |s| s.t));
        for s in &self.samples {
            acc.push(s);
        }
        acc.metrics()
    }

    /// CSV with columns t, eta_d_1..5, eta_1..5, e_1..5, tau_1..5, s_1..5, nu_1..5
    /// (`{:e}` formatting: shortest exact round-trip representation).
    pub fn to_csv(&self) -> String {
        let mut out = String::from("t");
        for name in ["eta_d", "eta", "e", "tau", "s", "nu"] {
            for i in 1..=5 {
                out.push_str(&format!(",{name}_{i}"));
            }
        }
        out.push('\n');
        for s in &self.samples {
            out.push_str(&format!("{:e}", s.t));
            for v in [
                &s.control.eta_d,
                &s.plant.eta,
                &s.control.e,
                &s.control.tau,
                &s.control.s,
                &s.plant.nu,
            ] {
                for x in v.iter() {
                    out.push_str(&format!(",{x:e}"));
                }
            }
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_on_a_known_series() {
        let mk = |t: f64, e: f64, tau: f64| Sample {
            t,
            plant: PlantOutputs::default(),
            control: ControlOutput {
                e: Vector5::repeat(e),
                tau: Vector5::repeat(tau),
                ..Default::default()
            },
        };
        let r = SimResult {
            samples: vec![
                mk(0.0, 1.0, 0.0),
                mk(1.0, 0.01, 2.0),
                mk(2.0, 0.03, -1.0),
                mk(3.0, 0.0, 0.0),
                mk(4.0, 0.0, 0.0),
            ],
        };
        let m = r.metrics();
        assert_eq!(m.settling_time[0], Some(3.0));
        assert_eq!(m.max_abs_tau[0], 2.0);
        assert_eq!(m.total_variation[0], 2.0 + 3.0 + 1.0);
        // late: t >= 2: e = 0.03, 0, 0
        assert!((m.late_rms[0] - (0.03f64 * 0.03 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(m.late_max_abs_error[0], 0.03);
        // never inside the band at the end: never settles; always inside: 0
        let mut r = r;
        r.samples[4].control.e[1] = 0.5;
        r.samples[0].control.e[2] = 0.0;
        r.samples[2].control.e[2] = 0.0;
        let m = r.metrics();
        assert_eq!(m.settling_time[1], None);
        assert_eq!(m.settling_time[2], Some(0.0));
    }
}
