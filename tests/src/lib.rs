//! # uuv-fmu-tests: the integration tests' harness for the packaged FMUs
//!
//! The host itself is the workspace's shared one, [`fmu_host`] (re-exported here: [`Fmu`],
//! [`Instance`], [`fmi3::Fmu3`], [`Log`], the status codes, ...). This crate adds what only
//! these tests know:
//!
//! - [`Packaged::load`]: the packaged `uuv_plant` / `uuv_controller` of either FMI version
//!   by model identifier, refused with "run scripts/build-fmus" when missing or older than
//!   the sources (see [`fmu_host::workspace`]; `UUV_FMU_AUTOBUILD=1` runs the script once
//!   instead, `UUV_FMU_ALLOW_STALE=1` only warns);
//! - the FMUs' value references ([`plant`], [`controller`]) and, for FMI 3.0, their rule
//!   ([`fmi3::CoreVariables`]);
//! - [`ClosedLoop`], the closed-loop master of `docs/ARCHITECTURE.md` over any [`CsSlave`]
//!   (an FMI 2.0 [`Instance`], an FMI 3.0 [`fmi3::Instance3`], or the importer's own
//!   instances); it records [`uuv::sim::Sample`]s so results compare directly with
//!   `uuv::sim::simulate`;
//! - the misuse battery's runner ([`misuse`]).
//!
//! ```no_run
//! use uuv_fmu_tests::{ERROR, Fmu, OK, Packaged, plant};
//! let fmu = Fmu::load(plant::ID);                 // panics "run scripts/build-fmus" if stale
//! let p = fmu.instantiate("plant");               // CS, right GUID, capturing logger
//! assert_eq!(p.enter_init(0.0, None), OK);        // fmi2SetupExperiment + EnterInitializationMode
//! assert_eq!(p.set_real(&[plant::vr::ETA_0], &[1.0]), OK);
//! assert_eq!(p.reals::<5>(plant::vr::ETA)[0], 1.0); // outputs are right in init mode
//! assert_eq!(p.exit_init(), OK);
//! assert_eq!(p.do_step(0.0, 1e-3), OK);
//! assert_eq!(p.get_real(&[999], &mut [0.0]), ERROR);
//! assert!(p.log().contains("999"));               // the host's logger got the cause
//! ```

pub use fmu_host::fmi2::{FMI2_CS_FUNCTIONS, Fmi2ModelDescription, sys};
pub use fmu_host::{
    DISCARD, ERROR, FATAL, Log, Msg, OK, PENDING, Status, WARNING, status_name, status_name3,
    stray_messages,
};
use uuv::Vector5;
use uuv::control::ControlOutput;
use uuv::plant::PlantOutputs;
use uuv::scenario::ReferenceSample;
use uuv::sim::Sample;

/// The instance name that makes fmi2-cs panic inside `fmi2DoStep` (test hook).
pub const PANIC_ON_STEP_INSTANCE_NAME: &str = fmi2_cs::PANIC_ON_STEP_INSTANCE_NAME;

/// The FMUs' identifiers, value references and enumerations (the FMU crates' own table).
pub use uuv_fmu_vr::{controller, plant};

/// `[first, first + 1, ..., first + N - 1]`.
pub fn consecutive<const N: usize>(first: u32) -> [u32; N] {
    std::array::from_fn(|i| first + i as u32)
}

pub use fmu_host::workspace::{
    SOURCE_DIRS, build_fmus_once, check_fmu_fresh, checked_fmu_path, fmu_dir, fmu_path,
    newest_file_under, newest_source, workspace_root,
};

pub mod fmi2;
pub mod fmi3;
pub mod misuse;
pub use fmi2::*;

// ---- the closed-loop master -------------------------------------------------------------

/// The three calls a co-simulation master needs, over any instance type.
pub trait CsSlave {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status;
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status;
    fn step(&mut self, t: f64, h: f64) -> Status;
}

/// Plant outputs eta, eta_dot, eta_ddot, nu, tau_d (contiguous value references 10..35).
const PLANT_OUTPUTS: [u32; 25] = consecutive_const(plant::vr::ETA);
/// Controller inputs eta, eta_dot, eta_ddot (0..15).
const CONTROLLER_MEASUREMENT: [u32; 15] = consecutive_const(controller::vr::ETA);
/// Controller outputs tau, e, s, eta_d (30..50).
const CONTROLLER_OUTPUTS: [u32; 20] = consecutive_const(controller::vr::TAU);
const PLANT_TAU: [u32; 5] = consecutive_const(plant::vr::TAU);

const fn consecutive_const<const N: usize>(first: u32) -> [u32; N] {
    let mut a = [0; N];
    let mut i = 0;
    while i < N {
        a[i] = first + i as u32;
        i += 1;
    }
    a
}

fn v5(x: &[f64]) -> Vector5 {
    Vector5::from_column_slice(&x[..5])
}

/// The closed loop of `docs/ARCHITECTURE.md` (Gauss-Seidel, controller first) over two
/// initialized slaves. The master passes `currentCommunicationPoint = t_k = k h` (computed,
/// not accumulated); samples are stamped with the slaves' own time `t_state` = fl(t_(k-1) + h)
/// (the time an FMU evaluates its outputs at), exactly like `uuv::sim::ClosedLoop`.
pub struct ClosedLoop<P, C> {
    pub plant: P,
    pub controller: C,
    pub h: f64,
    /// Index of the next communication point.
    pub k: usize,
    /// The slaves' time: 0 at the start, then t_k + h after a step (restore it with `k` when
    /// rewinding through FMU states).
    pub t_state: f64,
    /// An external reference (the controller's `reference` = 2): set as its inputs
    /// `eta_ref`, `eta_ref_dot`, `eta_ref_ddot` at `t_state` before its outputs are read.
    pub reference: Option<Box<dyn Fn(f64) -> ReferenceSample + Send>>,
}

impl<P: CsSlave, C: CsSlave> ClosedLoop<P, C> {
    pub fn new(plant: P, controller: C, h: f64) -> Self {
        ClosedLoop {
            plant,
            controller,
            h,
            k: 0,
            t_state: 0.0,
            reference: None,
        }
    }

    /// Feeds the controller the reference `r` (it must be initialized with `reference` = 2).
    pub fn with_reference(mut self, r: impl Fn(f64) -> ReferenceSample + Send + 'static) -> Self {
        self.reference = Some(Box::new(r));
        self
    }

    /// The master's communication point t_k = k h.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.h
    }

    /// Protocol steps 1-2 at t_k: read the plant outputs, set the controller's inputs, read
    /// the controller's outputs. Err: which call failed and its status.
    pub fn sample(&mut self) -> Result<Sample, (String, Status)> {
        let t = self.t_state;
        let mut p = [0.0; 25];
        check(
            self.plant.get_reals(&PLANT_OUTPUTS, &mut p),
            "plant fmi2GetReal(outputs)",
            t,
        )?;
        // eta, eta_dot, eta_ddot: plant vrs 10..25 = p[0..15], the controller's inputs 0..15.
        check(
            self.controller.set_reals(&CONTROLLER_MEASUREMENT, &p[..15]),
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
                self.controller
                    .set_reals(&consecutive::<15>(controller::vr::ETA_REF), &x),
                "controller fmi2SetReal(eta_ref, eta_ref_dot, eta_ref_ddot)",
                t,
            )?;
        }
        let mut c = [0.0; 20];
        check(
            self.controller.get_reals(&CONTROLLER_OUTPUTS, &mut c),
            "controller fmi2GetReal(tau, e, s, eta_d)",
            t,
        )?;
        Ok(Sample {
            t,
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
        })
    }

    /// One communication step (protocol steps 1-4); returns the sample of t_k.
    pub fn step(&mut self) -> Result<Sample, (String, Status)> {
        let sample = self.sample()?;
        let t = self.time();
        let tau: [f64; 5] = sample.control.tau.into();
        check(
            self.plant.set_reals(&PLANT_TAU, &tau),
            "plant fmi2SetReal(tau)",
            t,
        )?;
        check(self.plant.step(t, self.h), "plant fmi2DoStep", t)?;
        check(self.controller.step(t, self.h), "controller fmi2DoStep", t)?;
        self.k += 1;
        self.t_state = t + self.h;
        Ok(sample)
    }

    /// `n` steps then a last sample: t_0 .. t_n, like `uuv::sim::simulate`.
    pub fn run(&mut self, n: usize) -> Result<Vec<Sample>, (String, Status)> {
        let mut out = Vec::with_capacity(n + 1);
        for _ in 0..n {
            out.push(self.step()?);
        }
        out.push(self.sample()?);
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

/// Element-wise comparison of two runs: the largest |difference| of each recorded quantity
/// and how many entries differ at all (bitwise).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunDiff {
    /// (name, max |a - b|, number of entries with a != b)
    pub fields: Vec<(&'static str, f64, usize)>,
}

impl RunDiff {
    pub fn max_abs(&self) -> f64 {
        self.fields.iter().map(|f| f.1).fold(0.0, f64::max)
    }
    pub fn unequal(&self) -> usize {
        self.fields.iter().map(|f| f.2).sum()
    }
    pub fn field(&self, name: &str) -> (f64, usize) {
        self.fields
            .iter()
            .find(|f| f.0 == name)
            .map(|f| (f.1, f.2))
            .unwrap_or_else(|| panic!("no field {name}"))
    }
}

/// Compares every recorded vector of two sample series of equal length (panics otherwise,
/// or if the times differ).
pub fn diff_runs(a: &[Sample], b: &[Sample]) -> RunDiff {
    assert_eq!(a.len(), b.len(), "runs of different lengths");
    type Get = fn(&Sample) -> Vector5;
    let fields: [(&'static str, Get); 9] = [
        ("eta", |s| s.plant.eta),
        ("nu", |s| s.plant.nu),
        ("eta_dot", |s| s.plant.eta_dot),
        ("eta_ddot", |s| s.plant.eta_ddot),
        ("tau_d", |s| s.plant.tau_d),
        ("tau", |s| s.control.tau),
        ("e", |s| s.control.e),
        ("s", |s| s.control.s),
        ("eta_d", |s| s.control.eta_d),
    ];
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.t.to_bits(), y.t.to_bits(), "sample times differ");
    }
    RunDiff {
        fields: fields
            .iter()
            .map(|(name, get)| {
                let mut max: f64 = 0.0;
                let mut unequal = 0;
                for (x, y) in a.iter().zip(b) {
                    let (u, v) = (get(x), get(y));
                    for i in 0..5 {
                        if u[i].to_bits() != v[i].to_bits() {
                            unequal += 1;
                            let d = (u[i] - v[i]).abs();
                            max = max.max(if d.is_nan() { f64::INFINITY } else { d });
                        }
                    }
                }
                (*name, max, unequal)
            })
            .collect(),
    }
}
