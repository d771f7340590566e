//! # uuv-master: the closed loop over the packaged FMUs, in Rust
//!
//! [`ClosedLoop`] is the protocol of `docs/ARCHITECTURE.md` ("The closed-loop protocol":
//! Gauss-Seidel, controller first) over two initialized co-simulation slaves, anything that
//! is a [`CsSlave`]: an FMI 2.0 [`fmu_host::fmi2::Instance`], an FMI 3.0
//! [`fmu_host::fmi3::Instance3`] or the `fmi` importer's own instances. Optionally a third
//! slave, the thruster FMU `uuv_thrusters`, sits between them
//! ([`ClosedLoop::with_thrusters`]: controller `tau` -> thrusters `tau_cmd`, thrusters `tau`
//! -> plant `tau`, in the call order of uuvfmu's fmpy master), and the controller may be fed
//! the plant's measured outputs instead of the true ones ([`ClosedLoop::with_measured`]). It
//! records [`uuv::sim::Sample`]s, so its runs compare directly with `uuv::sim::simulate`, and
//! with thrusters the thrusters' outputs as [`uuv::thrusters::ThrusterOutputs`]
//! ([`ClosedLoop::thruster_outputs`], [`ClosedLoop::run_recorded`]). The integration tests,
//! `paper-loop` and the campaign worker ([`campaign`], the binary `uuv-campaign-worker`
//! behind `uuvfmu campaign`) all step the FMUs with it.
//!
//! The master speaks in the FMUs' element value references (`uuv_fmu_vr`, those of the FMI
//! 2.0 model descriptions); an FMI 3.0 instance turns each run of elements into its array
//! references by the rule of `fmi3_export::vrs`.

pub mod campaign;
pub mod exchange;
pub mod solver;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi3_export::fmu_core::VarType;
use fmi3_export::vrs::fmi3_vr;
use fmu_host::fmi2::{Instance, status_of};
use fmu_host::fmi3::{Fmu3, Instance3};
use fmu_host::{OK, Status, status_name};
use uuv::Vector5;
use uuv::control::ControlOutput;
use uuv::plant::PlantOutputs;
use uuv::scenario::ReferenceSample;
use uuv::sim::Sample;
use uuv::thrusters::{MAX_THRUSTERS, ThrusterOutputs};
use uuv_fmu_vr::{controller, plant, thrusters};

/// The three calls a co-simulation master needs, over any instance type.
pub trait CsSlave {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status;
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status;
    fn step(&mut self, t: f64, h: f64) -> Status;
}

impl CsSlave for Instance {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_real(vrs, values)
    }
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get_real(vrs, out)
    }
    fn step(&mut self, t: f64, h: f64) -> Status {
        self.do_step(t, h)
    }
}

/// The importer's own co-simulation instance (its default callbacks: logging through `log`).
impl CsSlave for InstanceCS {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        status_of(Common::set_real(self, vrs, values))
    }
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        status_of(Common::get_real(self, vrs, out))
    }
    fn step(&mut self, t: f64, h: f64) -> Status {
        status_of(CoSimulation::do_step(self, t, h, true))
    }
}

/// The FMI 3.0 value references of the consecutive Real elements `vrs` (each run of
/// elements must cover whole arrays).
fn arrays_of(fmu: &Fmu3, vrs: &[u32]) -> Vec<u32> {
    assert!(
        vrs.windows(2).all(|w| w[1] == w[0] + 1),
        "CsSlave calls pass consecutive element vrs"
    );
    let (first, n) = (vrs[0], vrs.len() as u32);
    let mut out = Vec::new();
    let mut e = first;
    while e < first + n {
        let vr = fmi3_vr(VarType::Real, e);
        out.push(vr);
        e += fmu.len_of(vr) as u32;
    }
    assert_eq!(e, first + n, "elements {first}+{n} split an array");
    out
}

/// Element vrs of the core (as `uuv_fmu_vr` gives them) in, FMI 3.0 arrays on the wire.
impl CsSlave for Instance3 {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let v = arrays_of(self.fmu(), vrs);
        self.set_float64(&v, values)
    }
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let v = arrays_of(self.fmu(), vrs);
        self.get_float64(&v, out)
    }
    fn step(&mut self, t: f64, h: f64) -> Status {
        self.do_step(t, h).0
    }
}

/// The value references of a vector (`uuv_fmu_vr`'s, re-exported for the master's users).
pub use uuv_fmu_vr::consecutive;

/// Plant outputs eta, eta_dot, eta_ddot, nu, tau_d (contiguous value references 10..35).
const PLANT_OUTPUTS: [u32; 25] = consecutive(plant::vr::ETA);
/// Controller inputs eta, eta_dot, eta_ddot (0..15).
const CONTROLLER_MEASUREMENT: [u32; 15] = consecutive(controller::vr::ETA);
/// Controller inputs eta_ref, eta_ref_dot, eta_ref_ddot.
const CONTROLLER_REFERENCE: [u32; 15] = consecutive(controller::vr::ETA_REF);
/// Controller outputs tau, e, s, eta_d (30..50).
const CONTROLLER_OUTPUTS: [u32; 20] = consecutive(controller::vr::TAU);
const PLANT_TAU: [u32; 5] = consecutive(plant::vr::TAU);
/// Thruster input tau_cmd.
const THRUSTERS_TAU_CMD: [u32; 5] = consecutive(thrusters::vr::TAU_CMD);
/// The number of thruster outputs the loop reads: tau, thrust[1..8], power, alpha,
/// roll_moment (consecutive from `tau`, vr 5..21), what the fmpy master records.
pub const THRUSTER_OUTPUTS: usize = 16;
const THRUSTERS_OUT: [u32; THRUSTER_OUTPUTS] = consecutive(thrusters::vr::TAU);
/// Thruster output tau_alloc, wired to the controller's input tau_applied.
const THRUSTERS_TAU_ALLOC: [u32; 5] = consecutive(thrusters::vr::TAU_ALLOC);
const CONTROLLER_TAU_APPLIED: [u32; 5] = consecutive(controller::vr::TAU_APPLIED);

fn v5(x: &[f64]) -> Vector5 {
    Vector5::from_column_slice(&x[..5])
}

/// How the controller's force reaches the plant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Coupling {
    /// The protocol of `docs/ARCHITECTURE.md`: the plant steps from t_k with the tau the
    /// controller computed from the plant's outputs at t_k.
    #[default]
    GaussSeidel,
    /// A one-step coupling delay, as a Jacobi master (OSP libcosim, fmpy's SSP runner) has
    /// it: from t_1 on, the controller's outputs are read before its inputs are set to the
    /// plant's outputs of t_k, so the plant steps from t_k with the tau computed from
    /// t_(k-1) (t_0 is as Gauss-Seidel). The same exchange, in the same call order, as
    /// `coupling="jacobi"` of uuvfmu's fmpy master.
    Jacobi,
}

/// The type of a loop without a thruster slave ([`ClosedLoop`]'s default third parameter):
/// it has no values, so `Option<NoThrusters>` is always `None` and the two-FMU loop compiles
/// to what it was before the thruster slave existed.
#[derive(Debug)]
pub enum NoThrusters {}

impl CsSlave for NoThrusters {
    fn set_reals(&mut self, _: &[u32], _: &[f64]) -> Status {
        match *self {}
    }
    fn get_reals(&mut self, _: &[u32], _: &mut [f64]) -> Status {
        match *self {}
    }
    fn step(&mut self, _: f64, _: f64) -> Status {
        match *self {}
    }
}

/// The thruster outputs of one communication point as the loop read them (the 16 values of
/// [`THRUSTER_OUTPUTS`]), in the library's type.
fn thruster_outputs_of(x: &[f64; THRUSTER_OUTPUTS]) -> ThrusterOutputs {
    let mut thrust = [0.0; MAX_THRUSTERS];
    thrust.copy_from_slice(&x[5..13]);
    ThrusterOutputs {
        tau: v5(&x[0..]),
        thrust,
        power: x[13],
        alpha: x[14],
        roll: x[15],
    }
}

/// A recorded run with the thruster slave: the samples t_0 .. t_n and, at each, the thruster
/// outputs the plant's tau came from (empty without thrusters).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Run {
    pub samples: Vec<Sample>,
    pub thrusters: Vec<ThrusterOutputs>,
}

/// The closed loop of `docs/ARCHITECTURE.md` (Gauss-Seidel, controller first) over two
/// initialized slaves, optionally with a thruster slave between them
/// ([`ClosedLoop::with_thrusters`]). The master passes `currentCommunicationPoint = t_k = k h`
/// (computed, not accumulated); samples are stamped with the slaves' own time `t_state` =
/// fl(t_(k-1) + h) (the time an FMU evaluates its outputs at), exactly like
/// `uuv::sim::ClosedLoop`.
///
/// With thrusters, one communication step makes the calls of uuvfmu's fmpy master
/// (`run_closed_loop(..., thrusters_fmu=...)`) in its order: plant outputs; controller inputs
/// and outputs (Jacobi: outputs, then inputs); the controller's tau as the thrusters'
/// `tau_cmd`; the thrusters' outputs (tau, thrust, power, alpha, roll_moment); their tau as
/// the plant's; then the plant, the controller and the thrusters step from t_k.
pub struct ClosedLoop<P, C, T = NoThrusters> {
    pub plant: P,
    pub controller: C,
    /// The thruster slave (an initialized `uuv_thrusters`): controller `tau` -> its `tau_cmd`,
    /// its `tau` -> plant `tau`.
    pub thrusters: Option<T>,
    pub h: f64,
    /// Index of the next communication point.
    pub k: usize,
    /// The slaves' time: 0 at the start, then t_k + h after a step (restore it with `k` when
    /// rewinding through FMU states).
    pub t_state: f64,
    /// An external reference (the controller's `reference` = 2): set as its inputs
    /// `eta_ref`, `eta_ref_dot`, `eta_ref_ddot` at `t_state` before its outputs are read.
    pub reference: Option<Box<dyn Fn(f64) -> ReferenceSample + Send>>,
    pub coupling: Coupling,
    /// The plant's 15 consecutive Real outputs the controller's eta, eta_dot, eta_ddot come
    /// from: None = the true `eta`..`eta_ddot` (vr 10..25); Some = a measured block
    /// (`eta_meas`, `eta_dot_meas`, `eta_ddot_meas`), [`ClosedLoop::with_measured`].
    measured: Option<[u32; 15]>,
    /// The measured block read at the last sample (with `measured`).
    meas: [f64; 15],
    /// The thruster outputs read at the last sample (with thrusters).
    thruster_out: [f64; THRUSTER_OUTPUTS],
    /// The plant's and the controller's outputs read at the last sample ([`PLANT_OUTPUTS`],
    /// [`CONTROLLER_OUTPUTS`]).
    p: [f64; 25],
    c: [f64; 20],
    /// The last sample ([`ClosedLoop::sample`] and [`ClosedLoop::step`] lend it out).
    last: Sample,
    /// Wire the thrusters' `tau_alloc` to the controller's `tau_applied` at every sample
    /// ([`ClosedLoop::with_tau_applied`]).
    tau_applied: bool,
}

impl<P: CsSlave, C: CsSlave> ClosedLoop<P, C> {
    pub fn new(plant: P, controller: C, h: f64) -> Self {
        ClosedLoop {
            plant,
            controller,
            thrusters: None,
            h,
            k: 0,
            t_state: 0.0,
            reference: None,
            coupling: Coupling::GaussSeidel,
            measured: None,
            meas: [0.0; 15],
            thruster_out: [0.0; THRUSTER_OUTPUTS],
            tau_applied: false,
            p: [0.0; 25],
            c: [0.0; 20],
            last: Sample {
                t: 0.0,
                plant: PlantOutputs::default(),
                control: ControlOutput::default(),
            },
        }
    }

    /// The same loop with the thruster slave `thrusters` between the controller and the plant
    /// (before the first step).
    pub fn with_thrusters<T: CsSlave>(self, thrusters: T) -> ClosedLoop<P, C, T> {
        assert_eq!(self.k, 0, "with_thrusters: the loop has already stepped");
        ClosedLoop {
            plant: self.plant,
            controller: self.controller,
            thrusters: Some(thrusters),
            h: self.h,
            k: self.k,
            t_state: self.t_state,
            reference: self.reference,
            coupling: self.coupling,
            measured: self.measured,
            meas: self.meas,
            thruster_out: self.thruster_out,
            tau_applied: self.tau_applied,
            p: self.p,
            c: self.c,
            last: self.last,
        }
    }
}

impl<P: CsSlave, C: CsSlave, T: CsSlave> ClosedLoop<P, C, T> {
    /// Feeds the controller the reference `r` (it must be initialized with `reference` = 2).
    pub fn with_reference(mut self, r: impl Fn(f64) -> ReferenceSample + Send + 'static) -> Self {
        self.reference = Some(Box::new(r));
        self
    }

    /// The same loop with `coupling`.
    pub fn with_coupling(mut self, coupling: Coupling) -> Self {
        self.coupling = coupling;
        self
    }

    /// The controller's eta, eta_dot, eta_ddot from the plant's 15 consecutive Real outputs
    /// at `first` (the plant's `eta_meas[1]`: eta_meas, eta_dot_meas, eta_ddot_meas) instead
    /// of its true `eta`..`eta_ddot`. The samples still record the true plant outputs.
    pub fn with_measured(mut self, first: u32) -> Self {
        self.measured = Some(consecutive(first));
        self
    }

    /// With thrusters: at every sample, after the command, the thrusters' `tau_alloc` (what
    /// their allocation yields for it) goes to the controller's `tau_applied`, before the
    /// controller steps. The controller must have been initialized with
    /// `tau_applied_wired` = true for its anti-windup to use it.
    pub fn with_tau_applied(mut self) -> Self {
        self.tau_applied = true;
        self
    }

    /// The master's communication point t_k = k h.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.h
    }

    /// The thruster outputs of the last sample (those whose tau the plant got at its t_k);
    /// None without thrusters.
    pub fn thruster_outputs(&self) -> Option<ThrusterOutputs> {
        self.thrusters
            .as_ref()
            .map(|_| thruster_outputs_of(&self.thruster_out))
    }

    /// The last measured block the controller got (with [`ClosedLoop::with_measured`]).
    pub fn measured_outputs(&self) -> Option<&[f64; 15]> {
        self.measured.as_ref().map(|_| &self.meas)
    }

    /// Protocol steps 1-2 at t_k: read the plant outputs, set the controller's inputs, read
    /// the controller's outputs (and, with thrusters, set their command and read their
    /// outputs). Err: which call failed and its status.
    pub fn sample(&mut self) -> Result<&Sample, (String, Status)> {
        self.plant_outputs()?;
        self.set_controller_inputs()?;
        self.controller_outputs()?;
        self.command_thrusters()?;
        self.record();
        Ok(&self.last)
    }

    /// The plant's outputs into `p` (read in place: returned by value, the 200-byte array
    /// went through the Result and was copied).
    fn plant_outputs(&mut self) -> Result<(), (String, Status)> {
        check(
            self.plant.get_reals(&PLANT_OUTPUTS, &mut self.p),
            "plant fmi2GetReal(outputs)",
            self.t_state,
        )?;
        if let Some(vrs) = &self.measured {
            check(
                self.plant.get_reals(vrs, &mut self.meas),
                "plant fmi2GetReal(eta_meas, eta_dot_meas, eta_ddot_meas)",
                self.t_state,
            )?;
        }
        Ok(())
    }

    fn set_controller_inputs(&mut self) -> Result<(), (String, Status)> {
        let t = self.t_state;
        // eta, eta_dot, eta_ddot: plant vrs 10..25 = p[0..15] (or the measured block), the
        // controller's inputs 0..15.
        let meas = if self.measured.is_some() {
            &self.meas[..]
        } else {
            &self.p[..15]
        };
        check(
            self.controller.set_reals(&CONTROLLER_MEASUREMENT, meas),
            "controller fmi2SetReal(eta, eta_dot, eta_ddot)",
            t,
        )?;
        if let Some(reference) = &self.reference {
            let r = reference(t);
            let mut x = [0.0; 15];
            x[..5].copy_from_slice(r.eta_d.as_slice());
            x[5..10].copy_from_slice(r.eta_d_dot.as_slice());
            x[10..].copy_from_slice(r.eta_d_ddot.as_slice());
            check(
                self.controller.set_reals(&CONTROLLER_REFERENCE, &x),
                "controller fmi2SetReal(eta_ref, eta_ref_dot, eta_ref_ddot)",
                t,
            )?;
        }
        Ok(())
    }

    /// The controller's outputs into `c`.
    fn controller_outputs(&mut self) -> Result<(), (String, Status)> {
        check(
            self.controller.get_reals(&CONTROLLER_OUTPUTS, &mut self.c),
            "controller fmi2GetReal(tau, e, s, eta_d)",
            self.t_state,
        )
    }

    /// With thrusters: the controller's tau (c[0..5]) as their `tau_cmd`, then their outputs
    /// read into `thruster_out`.
    fn command_thrusters(&mut self) -> Result<(), (String, Status)> {
        if let Some(thr) = self.thrusters.as_mut() {
            let t = self.t_state;
            check(
                thr.set_reals(&THRUSTERS_TAU_CMD, &self.c[..5]),
                "thrusters fmi2SetReal(tau_cmd)",
                t,
            )?;
            check(
                thr.get_reals(&THRUSTERS_OUT, &mut self.thruster_out),
                "thrusters fmi2GetReal(tau, thrust, power, alpha, roll_moment)",
                t,
            )?;
            if self.tau_applied {
                let mut applied = [0.0; 5];
                check(
                    thr.get_reals(&THRUSTERS_TAU_ALLOC, &mut applied),
                    "thrusters fmi2GetReal(tau_alloc)",
                    t,
                )?;
                check(
                    self.controller.set_reals(&CONTROLLER_TAU_APPLIED, &applied),
                    "controller fmi2SetReal(tau_applied)",
                    t,
                )?;
            }
        }
        Ok(())
    }

    /// The sample of `p` and `c` into `last` (written in place and lent out: a 368-byte
    /// Sample returned by value was copied at every step).
    fn record(&mut self) {
        let (p, c) = (&self.p, &self.c);
        self.last = Sample {
            t: self.t_state,
            plant: PlantOutputs {
                eta: v5(&p[0..]),
                eta_dot: v5(&p[5..]),
                eta_ddot: v5(&p[10..]),
                nu: v5(&p[15..]),
                tau_d: v5(&p[20..]),
            },
            control: ControlOutput {
                tau: v5(&c[0..]),
                e: v5(&c[5..]),
                s: v5(&c[10..]),
                eta_d: v5(&c[15..]),
            },
        };
    }

    /// One communication step (protocol steps 1-4); returns the sample of t_k: the plant's
    /// outputs at t_k and the controller's outputs whose tau the plant steps with (with
    /// thrusters: whose tau the thrusters were commanded; [`ClosedLoop::thruster_outputs`]
    /// has what the plant got).
    pub fn step(&mut self) -> Result<&Sample, (String, Status)> {
        match self.coupling {
            Coupling::Jacobi if self.k > 0 => {
                // The controller's outputs before its inputs move to t_k: those of t_(k-1).
                self.plant_outputs()?;
                self.controller_outputs()?;
                self.set_controller_inputs()?;
                self.command_thrusters()?;
                self.record();
            }
            _ => {
                self.sample()?;
            }
        }
        let t = self.time();
        let tau: [f64; 5] = match self.thrusters {
            Some(_) => std::array::from_fn(|i| self.thruster_out[i]),
            None => std::array::from_fn(|i| self.c[i]),
        };
        check(
            self.plant.set_reals(&PLANT_TAU, &tau),
            "plant fmi2SetReal(tau)",
            t,
        )?;
        check(self.plant.step(t, self.h), "plant fmi2DoStep", t)?;
        check(self.controller.step(t, self.h), "controller fmi2DoStep", t)?;
        if let Some(thr) = self.thrusters.as_mut() {
            check(thr.step(t, self.h), "thrusters fmi2DoStep", t)?;
        }
        self.k += 1;
        self.t_state = t + self.h;
        Ok(&self.last)
    }

    /// `n` steps then a last sample: t_0 .. t_n, like `uuv::sim::simulate`.
    pub fn run(&mut self, n: usize) -> Result<Vec<Sample>, (String, Status)> {
        let mut out = Vec::with_capacity(n + 1);
        for _ in 0..n {
            out.push(*self.step()?);
        }
        out.push(*self.sample()?);
        Ok(out)
    }

    /// [`ClosedLoop::run`], also recording the thruster outputs of every sample (none
    /// without thrusters).
    pub fn run_recorded(&mut self, n: usize) -> Result<Run, (String, Status)> {
        let with = self.thrusters.is_some();
        let mut out = Run {
            samples: Vec::with_capacity(n + 1),
            thrusters: Vec::with_capacity(if with { n + 1 } else { 0 }),
        };
        for k in 0..=n {
            out.samples.push(if k < n {
                *self.step()?
            } else {
                *self.sample()?
            });
            if let Some(o) = self.thruster_outputs() {
                out.thrusters.push(o);
            }
        }
        Ok(out)
    }
}

fn check(s: Status, what: &str, t: f64) -> Result<(), (String, Status)> {
    if s == OK {
        Ok(())
    } else {
        Err((format!("{what} at t = {t}: {}", status_name(s)), s))
    }
}
