//! # uuv-bench: what the FMUs cost per step
//!
//! Shared by the criterion benches (`benches/`) and the binaries (`src/bin/`):
//! - the FMUs under test are the packaged `.fmu` files, loaded and called through the
//!   workspace's shared host [`fmu_host`] (FMI 2.0 [`Fmu`] / [`Instance`], FMI 3.0 [`Fmu3`] /
//!   [`Instance3`]); this crate has no host and no `unsafe` of its own. [`Host`] and [`Calls`]
//!   are the few things the benchmarks ask of a host, for both versions, so that one
//!   [`FmuPlant`], [`FmuController`] and [`FmuClosedLoop`] serve both (static dispatch: each
//!   call is the host's one C call and a status check);
//! - the same work two ways: [`DirectPlant`] / [`DirectController`] call `uuv` directly,
//!   [`FmuPlant`] / [`FmuController`] go through `fmi2SetReal` / `fmi2DoStep` /
//!   `fmi2GetReal` (and [`FmuPlant3`] / [`FmuController3`] through their FMI 3.0 twins);
//! - [`floor`]: the same three calls with no model behind them, with and without the
//!   checklist's checks: what any FMI layer costs at least;
//! - closed loops of the paper scenario through the C ABI ([`FmuClosedLoop`] for FMI 2.0,
//!   [`FmuClosedLoop3`] for FMI 3.0, which [`fmi3_loop_equals_fmi2`] checks bit for bit) and
//!   directly (`uuv::sim::ClosedLoop`).
//!
//! The FMUs are `target/fmu/uuv_plant.fmu` and `target/fmu/uuv_controller.fmu` (FMI 2.0) and
//! their FMI 3.0 twins in `target/fmu/fmi3/`, which `scripts/build-fmus` writes (one shared
//! library exporting both APIs, the same binary in both archives). Run it first: loading a
//! missing `.fmu`, or one older than the sources, panics with that advice
//! ([`fmu_host::workspace::fmu_path`]; `UUV_FMU_DIR` points elsewhere, `UUV_FMU_AUTOBUILD=1`
//! runs the script, `UUV_FMU_ALLOW_STALE=1` only warns).
#![forbid(unsafe_code)]

pub mod floor;
mod fmi3;

pub use fmi3::*;

pub use fmu_host::fmi2::{Fmu, Instance};
pub use fmu_host::fmi3::{Fmu3, Instance3};
pub use fmu_host::{CallError, check};

use uuv::Vector5;
use uuv::control::{ControlOutput, Controller, ControllerState, Measurement};
use uuv::plant::{Plant, PlantConfig, PlantOutputs, Stepper};
use uuv::scenario::PaperReference;
use uuv::sim::{ClosedLoop, SimConfig};

/// The communication step of the paper scenario [s].
pub const H: f64 = 1e-3;

/// Value references of the FMUs (their own table).
pub use uuv_fmu_vr::controller::vr as controller_vr;
pub use uuv_fmu_vr::plant::vr as plant_vr;

/// The 5-vectors starting at `firsts`, concatenated (`M` = 5 * `firsts.len()`).
const fn range5<const M: usize>(firsts: &[u32]) -> [u32; M] {
    assert!(M == 5 * firsts.len());
    let mut out = [0u32; M];
    let mut i = 0;
    while i < M {
        out[i] = firsts[i / 5] + (i % 5) as u32;
        i += 1;
    }
    out
}

/// What a master reads from the plant each step (as the fmpy master): eta, eta_dot,
/// eta_ddot, nu. The first 15 are the controller's inputs.
pub const PLANT_OUT: [u32; 20] = range5(&[
    plant_vr::ETA,
    plant_vr::ETA_DOT,
    plant_vr::ETA_DDOT,
    plant_vr::NU,
]);
pub const PLANT_TAU: [u32; 5] = range5(&[plant_vr::TAU]);
pub const CONTROLLER_IN: [u32; 15] = range5(&[
    controller_vr::ETA,
    controller_vr::ETA_DOT,
    controller_vr::ETA_DDOT,
]);
/// tau, e, s, eta_d; the first 5 are tau.
pub const CONTROLLER_OUT: [u32; 20] = range5(&[
    controller_vr::TAU,
    controller_vr::E,
    controller_vr::S,
    controller_vr::ETA_D,
]);

/// `mode` of the controller FMU (its values from the FMUs' table).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum Mode {
    Ftdsmc = uuv_fmu_vr::controller::MODE_FTDSMC,
    Pd = uuv_fmu_vr::controller::MODE_PD,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Ftdsmc => "ftdsmc",
            Mode::Pd => "pd",
        }
    }

    pub fn sim_config(self) -> SimConfig {
        match self {
            Mode::Ftdsmc => SimConfig::paper_ftdsmc(),
            Mode::Pd => SimConfig::paper_pd(),
        }
    }
}

/// The calls of a communication step on one instance, with the status checked: what
/// [`FmuPlant`], [`FmuController`] and [`FmuClosedLoop`] call, for both FMI versions. Each is
/// the host's one C call ([`Instance::get_real`], [`Instance3::get_float64`], ...) and
/// [`check`].
pub trait Calls {
    /// `fmi2GetReal` / `fmi3GetFloat64` of `vrs` into `out` (all their values).
    fn get(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError>;
    /// `fmi2SetReal` / `fmi3SetFloat64` of `vrs` to `values` (all their values).
    fn set(&self, vrs: &[u32], values: &[f64]) -> Result<(), CallError>;
    /// `fmi2SetInteger` / `fmi3SetInt32`.
    fn set_i32(&self, vrs: &[u32], values: &[i32]) -> Result<(), CallError>;
    /// `fmi2DoStep` / `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    fn step(&self, t: f64, h: f64) -> Result<(), CallError>;
}

/// One FMI version of the host, as the benchmarks use it: implemented by the FMI 2.0 [`Fmu`]
/// and the FMI 3.0 [`Fmu3`]. The value references of the four exchanges of a step follow the
/// version's rule (FMI 2.0: one per value; FMI 3.0: one per 5-vector).
pub trait Host: Sized {
    type Instance: Calls;
    /// The plant's eta, eta_dot, eta_ddot, nu (20 values).
    const PLANT_OUT: &'static [u32];
    /// The plant's tau (5 values).
    const PLANT_TAU: &'static [u32];
    /// The controller's eta, eta_dot, eta_ddot (15 values).
    const CONTROLLER_IN: &'static [u32];
    /// The controller's tau, e, s, eta_d (20 values).
    const CONTROLLER_OUT: &'static [u32];
    /// The plant's `max_step` and the controller's `mode`.
    const MAX_STEP: u32;
    const MODE: u32;

    /// Loads the packaged `<id>.fmu` of this version (panics if it is missing or stale, see
    /// the crate docs).
    fn load(id: &str) -> Result<Self, String>;

    /// A co-simulation instance (the host's default arguments), initialized from t = 0 with
    /// stop time `stop`: `init` runs in initialization mode. Errors carry the FMU's log.
    fn initialized(
        &self,
        name: &str,
        stop: Option<f64>,
        init: impl FnOnce(&Self::Instance) -> Result<(), CallError>,
    ) -> Result<Self::Instance, String>;
}

impl Calls for Instance {
    #[inline]
    fn get(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        check(self.get_real(vrs, out), "fmi2GetReal")
    }
    #[inline]
    fn set(&self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        check(self.set_real(vrs, values), "fmi2SetReal")
    }
    fn set_i32(&self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        check(self.set_integer(vrs, values), "fmi2SetInteger")
    }
    #[inline]
    fn step(&self, t: f64, h: f64) -> Result<(), CallError> {
        check(self.do_step(t, h), "fmi2DoStep")
    }
}

impl Host for Fmu {
    type Instance = Instance;
    const PLANT_OUT: &'static [u32] = &PLANT_OUT;
    const PLANT_TAU: &'static [u32] = &PLANT_TAU;
    const CONTROLLER_IN: &'static [u32] = &CONTROLLER_IN;
    const CONTROLLER_OUT: &'static [u32] = &CONTROLLER_OUT;
    const MAX_STEP: u32 = plant_vr::MAX_STEP;
    const MODE: u32 = controller_vr::MODE;

    fn load(id: &str) -> Result<Fmu, String> {
        Fmu::open(&fmu_host::workspace::fmu_path(id))
    }

    fn initialized(
        &self,
        name: &str,
        stop: Option<f64>,
        init: impl FnOnce(&Instance) -> Result<(), CallError>,
    ) -> Result<Instance, String> {
        let inst = self.instantiate_with(self.args(name)).map_err(|log| {
            format!(
                "fmi2Instantiate({name:?}) of {} returned NULL; log:\n{}",
                self.id(),
                log.dump()
            )
        })?;
        check(inst.setup_experiment(0.0, stop), "fmi2SetupExperiment")
            .and_then(|()| {
                check(
                    inst.enter_initialization_mode(),
                    "fmi2EnterInitializationMode",
                )
            })
            .and_then(|()| init(&inst))
            .and_then(|()| {
                check(
                    inst.exit_initialization_mode(),
                    "fmi2ExitInitializationMode",
                )
            })
            .map_err(|e| format!("{name}: {e}; log:\n{}", inst.log().dump()))?;
        Ok(inst)
    }
}

/// Both FMUs of one FMI version, loaded once: [`Fmus`] (FMI 2.0) or [`Fmus3`] (FMI 3.0).
pub struct FmuPair<F: Host> {
    pub plant: F,
    pub controller: F,
}

/// Both FMUs through FMI 2.0.
pub type Fmus = FmuPair<Fmu>;

impl<F: Host> FmuPair<F> {
    /// The packaged `uuv_plant.fmu` and `uuv_controller.fmu` of this version.
    pub fn load() -> Result<FmuPair<F>, String> {
        Ok(FmuPair {
            plant: F::load(uuv_fmu_vr::plant::ID)?,
            controller: F::load(uuv_fmu_vr::controller::ID)?,
        })
    }
}

/// A plant instance in step mode: start values (= the paper scenario), `max_step` if given.
pub fn plant_instance<F: Host>(
    fmu: &F,
    name: &str,
    stop: Option<f64>,
    max_step: Option<f64>,
) -> Result<F::Instance, String> {
    fmu.initialized(name, stop, |p| match max_step {
        Some(m) => p.set(&[F::MAX_STEP], &[m]),
        None => Ok(()),
    })
}

/// A controller instance in step mode with the paper's defaults and `mode`.
pub fn controller_instance<F: Host>(
    fmu: &F,
    name: &str,
    stop: Option<f64>,
    mode: Mode,
) -> Result<F::Instance, String> {
    fmu.initialized(name, stop, |c| c.set_i32(&[F::MODE], &[mode as i32]))
}

/// Inputs recorded from the paper's closed loop (direct library run), replayed cyclically by
/// the single-FMU benchmarks so that both sides see realistic, identical inputs.
pub struct Recorded {
    /// tau_k applied to the plant at t_k.
    pub tau: Vec<Vector5>,
    /// The controller's measurement at t_k (eta, eta_dot, eta_ddot).
    pub meas: Vec<Measurement>,
    /// The same 15 values as one array, as a master holds them after reading the plant's
    /// outputs (what it passes to the controller's `fmi2SetReal` without copying).
    pub inputs: Vec<[f64; 15]>,
}

impl Recorded {
    /// `steps` samples of the paper closed loop with `mode`.
    pub fn paper(mode: Mode, steps: usize) -> Recorded {
        let mut lp = ClosedLoop::new(mode.sim_config()).expect("paper config");
        let mut tau = Vec::with_capacity(steps);
        let mut meas = Vec::with_capacity(steps);
        let mut inputs = Vec::with_capacity(steps);
        for _ in 0..steps {
            let s = lp.step().expect("paper closed loop");
            tau.push(s.control.tau);
            let m = Measurement {
                eta: s.plant.eta,
                eta_dot: s.plant.eta_dot,
                eta_ddot: s.plant.eta_ddot,
            };
            let mut input = [0.0; 15];
            for (block, v) in input
                .chunks_exact_mut(5)
                .zip([&m.eta, &m.eta_dot, &m.eta_ddot])
            {
                block.copy_from_slice(v.as_slice());
            }
            meas.push(m);
            inputs.push(input);
        }
        Recorded { tau, meas, inputs }
    }
}

/// The plant stepped directly: exactly what the plant FMU's `fmi2DoStep` + `fmi2GetReal` of
/// the outputs compute (`Stepper::step`, then `Stepper::outputs` at the new time).
pub struct DirectPlant {
    pub plant: Stepper,
    pub k: u64,
    pub h: f64,
}

impl DirectPlant {
    pub fn new(config: &PlantConfig, h: f64) -> DirectPlant {
        DirectPlant {
            plant: Stepper::new(
                Plant::new(config).expect("plant config"),
                Default::default(),
            ),
            k: 0,
            h,
        }
    }

    /// One communication step with `tau` held; the outputs at the new time (what the FMU's
    /// `do_step` and lazy `update_outputs` run).
    #[inline]
    pub fn step(&mut self, tau: &Vector5) -> PlantOutputs {
        let t = self.k as f64 * self.h;
        self.plant.step(t, self.h, tau).expect("plant step");
        self.k += 1;
        // The FMU's own time after fmi2DoStep(t, h) is fl(t + h): the end's time.
        let (out, _) = self.plant.outputs(t + self.h, tau).expect("plant outputs");
        out.check_finite().expect("plant outputs");
        out
    }
}

/// The plant through the C ABI: `fmi2SetReal(tau)`, `fmi2DoStep`, `fmi2GetReal(eta, eta_dot,
/// eta_ddot, nu)`; [`FmuPlant3`]: the same through FMI 3.0 (`fmi3SetFloat64`, `fmi3DoStep`,
/// `fmi3GetFloat64`: 4 value references, 20 values).
pub struct FmuPlant<F: Host = Fmu> {
    pub inst: F::Instance,
    pub out: [f64; 20],
    pub k: u64,
    pub h: f64,
}

impl<F: Host> FmuPlant<F> {
    pub fn new(fmu: &F, h: f64, max_step: Option<f64>) -> Result<FmuPlant<F>, String> {
        Ok(FmuPlant {
            inst: plant_instance(fmu, "plant", None, max_step)?,
            out: [0.0; 20],
            k: 0,
            h,
        })
    }

    /// `fmi2SetReal(tau)` (`fmi3SetFloat64`) and the step from the instance's time, without
    /// reading outputs.
    #[inline]
    pub fn set_tau_and_step(&mut self, tau: &Vector5) {
        let t = self.k as f64 * self.h;
        self.inst
            .set(F::PLANT_TAU, tau.as_slice())
            .expect("set tau");
        self.inst.step(t, self.h).expect("plant step");
        self.k += 1;
    }

    #[inline]
    pub fn step(&mut self, tau: &Vector5) -> &[f64; 20] {
        self.set_tau_and_step(tau);
        self.inst
            .get(F::PLANT_OUT, &mut self.out)
            .expect("get outputs");
        &self.out
    }
}

/// The controller stepped directly: exactly what the controller FMU's `fmi2GetReal` of the
/// outputs and `fmi2DoStep` compute (reference sample + `Controller::output`, reference
/// sample + `Controller::advance`), which is also what `uuv::sim::ClosedLoop::step` does.
pub struct DirectController {
    pub controller: Controller,
    pub state: ControllerState,
    pub reference: PaperReference,
    pub k: u64,
    pub h: f64,
    /// The FMU's own time: fl(t_(k-1) + h), 0 at the start (outputs are evaluated there).
    pub t_state: f64,
}

impl DirectController {
    pub fn new(mode: Mode, h: f64) -> DirectController {
        let config = mode.sim_config();
        DirectController {
            controller: config.controller,
            state: config.controller.initial_state(),
            reference: config.reference,
            k: 0,
            h,
            t_state: 0.0,
        }
    }

    #[inline]
    pub fn step(&mut self, meas: &Measurement) -> ControlOutput {
        let t = self.k as f64 * self.h;
        let r = self.reference.sample(self.t_state);
        let out = self
            .controller
            .output(&self.state, meas, &r)
            .expect("controller output");
        let r = self.reference.sample(t);
        self.controller
            .advance(&mut self.state, meas, &r, self.h)
            .expect("controller advance");
        self.k += 1;
        self.t_state = t + self.h;
        out
    }
}

/// The controller through the C ABI: `fmi2SetReal(eta, eta_dot, eta_ddot)`,
/// `fmi2GetReal(tau, e, s, eta_d)`, `fmi2DoStep`; [`FmuController3`]: the same through
/// FMI 3.0 (15 and 20 values, 3 and 4 value references). The inputs come as the array a master
/// holds ([`Recorded::inputs`]), as in the closed loop, where they are the plant's outputs.
pub struct FmuController<F: Host = Fmu> {
    pub inst: F::Instance,
    pub out: [f64; 20],
    pub k: u64,
    pub h: f64,
}

impl<F: Host> FmuController<F> {
    pub fn new(fmu: &F, mode: Mode, h: f64) -> Result<FmuController<F>, String> {
        Ok(FmuController {
            inst: controller_instance(fmu, "controller", None, mode)?,
            out: [0.0; 20],
            k: 0,
            h,
        })
    }

    #[inline]
    pub fn step(&mut self, input: &[f64; 15]) -> &[f64; 20] {
        let t = self.k as f64 * self.h;
        self.inst.set(F::CONTROLLER_IN, input).expect("set inputs");
        self.inst
            .get(F::CONTROLLER_OUT, &mut self.out)
            .expect("get outputs");
        self.inst.step(t, self.h).expect("controller step");
        self.k += 1;
        &self.out
    }
}

/// The paper's closed loop through the C ABI of both FMUs, with the protocol of
/// `docs/ARCHITECTURE.md` (Gauss-Seidel, controller first), as the fmpy master does it: one
/// `fmi2GetReal` / `fmi2SetReal` per FMU and direction. [`FmuClosedLoop3`]: the same protocol
/// and the same values through FMI 3.0, one `fmi3GetFloat64` / `fmi3SetFloat64` per FMU and
/// direction, each 5-vector one value reference (e.g. the plant's outputs: 4 value
/// references, `nValues = 20`).
pub struct FmuClosedLoop<F: Host = Fmu> {
    pub plant: F::Instance,
    pub controller: F::Instance,
    pub p_buf: [f64; 20],
    pub c_buf: [f64; 20],
    pub h: f64,
    pub k: u64,
}

impl<F: Host> FmuClosedLoop<F> {
    /// Instantiated and initialized for a run to `t_end` (the stop time).
    pub fn new(fmus: &FmuPair<F>, mode: Mode, t_end: f64) -> Result<FmuClosedLoop<F>, String> {
        Ok(FmuClosedLoop {
            plant: plant_instance(&fmus.plant, "plant", Some(t_end), None)?,
            controller: controller_instance(&fmus.controller, "controller", Some(t_end), mode)?,
            p_buf: [0.0; 20],
            c_buf: [0.0; 20],
            h: H,
            k: 0,
        })
    }

    /// Protocol steps 1-2 at t_k: plant outputs into `p_buf`, controller outputs into `c_buf`.
    #[inline]
    pub fn sample(&mut self) -> Result<(), CallError> {
        self.plant.get(F::PLANT_OUT, &mut self.p_buf)?;
        self.controller.set(F::CONTROLLER_IN, &self.p_buf[..15])?;
        self.controller.get(F::CONTROLLER_OUT, &mut self.c_buf)
    }

    /// One communication step t_k -> t_k + h. (Inlined into [`run`](Self::run) always:
    /// LLVM inlined the FMI 2.0 step by itself but not the FMI 3.0 one, when they were two.)
    #[inline(always)]
    pub fn step(&mut self) -> Result<(), CallError> {
        let t = self.k as f64 * self.h;
        self.sample()?;
        self.plant.set(F::PLANT_TAU, &self.c_buf[..5])?;
        self.plant.step(t, self.h)?;
        self.controller.step(t, self.h)?;
        self.k += 1;
        Ok(())
    }

    /// `steps` communication steps then the sample at t_N; returns eta(t_N).
    pub fn run(&mut self, steps: u64) -> Result<[f64; 5], CallError> {
        for _ in 0..steps {
            self.step()?;
        }
        self.sample()?;
        let mut eta = [0.0; 5];
        eta.copy_from_slice(&self.p_buf[..5]);
        Ok(eta)
    }
}

/// The same closed loop in plain Rust (`uuv::sim::ClosedLoop`); returns eta(t_N).
pub fn direct_closed_loop(mode: Mode, steps: u64) -> [f64; 5] {
    let mut lp = ClosedLoop::new(mode.sim_config()).expect("paper config");
    for _ in 0..steps {
        lp.step().expect("closed loop step");
    }
    lp.sample().expect("sample").plant.eta.into()
}

/// Runs `f` `runs` times and returns the wall times in seconds, sorted.
pub fn time_runs(runs: usize, mut f: impl FnMut()) -> Vec<f64> {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let t0 = std::time::Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t
}

/// The median of sorted values.
pub fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// `VmRSS` and `VmHWM` of this process from `/proc/self/status`, in bytes.
pub fn rss_and_hwm() -> (u64, u64) {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            .map_or(0, |kb| kb * 1024)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi3_export::fmu_core::VarType;
    use fmi3_export::vrs::fmi3_vr;
    use fmu_host::workspace::workspace_root;

    /// The committed `modelDescription/<file>` (checked against the FMUs' variable tables by
    /// the FMU crates' tests).
    fn committed(file: &str) -> String {
        let path = workspace_root().join("modelDescription").join(file);
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    /// The value of the first `attr="..."` attribute in `xml`.
    fn attribute<'x>(xml: &'x str, attr: &str) -> &'x str {
        let key = format!(" {attr}=\"");
        let start = xml.find(&key).unwrap_or_else(|| panic!("no {attr}")) + key.len();
        &xml[start..start + xml[start..].find('"').unwrap()]
    }

    /// name -> (value reference, type element) from a committed model description.
    fn variables(id: &str) -> Vec<(String, u32, String)> {
        let xml = committed(&format!("{id}.xml"));
        xml.split("<ScalarVariable")
            .skip(1)
            .map(|v| {
                let ty = ["Real", "Integer", "Boolean", "String"]
                    .into_iter()
                    .find(|t| v.contains(&format!("<{t}")))
                    .unwrap();
                (
                    attribute(v, "name").to_owned(),
                    attribute(v, "valueReference").parse().unwrap(),
                    ty.to_owned(),
                )
            })
            .collect()
    }

    fn vr_of(vars: &[(String, u32, String)], name: &str, ty: &str) -> u32 {
        vars.iter()
            .find(|(n, _, t)| n == name && t == ty)
            .unwrap_or_else(|| panic!("no {ty} variable {name}"))
            .1
    }

    #[test]
    fn value_references_match_the_model_descriptions() {
        let p = variables("uuv_plant");
        for (base, vrs) in [
            ("eta", &PLANT_OUT[0..5]),
            ("eta_dot", &PLANT_OUT[5..10]),
            ("eta_ddot", &PLANT_OUT[10..15]),
            ("nu", &PLANT_OUT[15..20]),
            ("tau", &PLANT_TAU[..]),
        ] {
            for (i, &vr) in vrs.iter().enumerate() {
                assert_eq!(vr_of(&p, &format!("{base}[{}]", i + 1), "Real"), vr);
            }
        }
        assert_eq!(vr_of(&p, "max_step", "Real"), plant_vr::MAX_STEP);
        let c = variables("uuv_controller");
        for (base, vrs) in [
            ("eta", &CONTROLLER_IN[0..5]),
            ("eta_dot", &CONTROLLER_IN[5..10]),
            ("eta_ddot", &CONTROLLER_IN[10..15]),
            ("tau", &CONTROLLER_OUT[0..5]),
            ("e", &CONTROLLER_OUT[5..10]),
            ("s", &CONTROLLER_OUT[10..15]),
            ("eta_d", &CONTROLLER_OUT[15..20]),
        ] {
            for (i, &vr) in vrs.iter().enumerate() {
                assert_eq!(vr_of(&c, &format!("{base}[{}]", i + 1), "Real"), vr);
            }
        }
        assert_eq!(vr_of(&c, "mode", "Integer"), controller_vr::MODE);
    }

    /// The FMI 3.0 references name the same variables as the FMI 2.0 element lists: in the
    /// committed FMI 3.0 model descriptions, each is the array `x` whose elements `x[1..5]`
    /// the FMI 2.0 list holds, in the same order.
    #[test]
    fn fmi3_value_references_match_the_model_descriptions() {
        let fmi3_vr_of = |id: &str, name: &str| -> u32 {
            let xml = committed(&format!("fmi3/{id}.xml"));
            let key = format!("<Float64 name=\"{name}\" valueReference=\"");
            let start = xml.find(&key).unwrap_or_else(|| panic!("{id}: no {name}")) + key.len();
            xml[start..start + xml[start..].find('"').unwrap()]
                .parse()
                .unwrap()
        };
        for (id, names, vrs) in [
            (
                "uuv_plant",
                &["eta", "eta_dot", "eta_ddot", "nu"][..],
                &PLANT_OUT3[..],
            ),
            ("uuv_plant", &["tau"][..], &PLANT_TAU3[..]),
            (
                "uuv_controller",
                &["eta", "eta_dot", "eta_ddot"][..],
                &CONTROLLER_IN3[..],
            ),
            (
                "uuv_controller",
                &["tau", "e", "s", "eta_d"][..],
                &CONTROLLER_OUT3[..],
            ),
        ] {
            for (name, &vr) in names.iter().zip(vrs) {
                assert_eq!(fmi3_vr_of(id, name), vr, "{id} {name}");
            }
        }
        // the element lists of FMI 2.0 are these arrays' elements, in order
        for (fmi2, fmi3) in [
            (&PLANT_OUT[..], &PLANT_OUT3[..]),
            (&PLANT_TAU[..], &PLANT_TAU3[..]),
            (&CONTROLLER_IN[..], &CONTROLLER_IN3[..]),
            (&CONTROLLER_OUT[..], &CONTROLLER_OUT3[..]),
        ] {
            let firsts: Vec<u32> = fmi2
                .chunks(5)
                .map(|c| fmi3_vr(VarType::Real, c[0]))
                .collect();
            assert_eq!(firsts, fmi3);
        }
    }

    #[test]
    fn direct_steps_match_the_closed_loop() {
        // DirectPlant / DirectController replay the closed loop exactly when fed its inputs.
        let rec = Recorded::paper(Mode::Ftdsmc, 200);
        let mut p = DirectPlant::new(&PlantConfig::default(), H);
        let mut c = DirectController::new(Mode::Ftdsmc, H);
        for k in 0..200 {
            let m = &rec.meas[k];
            assert_eq!(rec.inputs[k][..5], *m.eta.as_slice());
            assert_eq!(rec.inputs[k][5..10], *m.eta_dot.as_slice());
            assert_eq!(rec.inputs[k][10..], *m.eta_ddot.as_slice());
            let out = c.step(m);
            assert_eq!(out.tau, rec.tau[k]);
            let po = p.step(&rec.tau[k]);
            if k + 1 < 200 {
                assert_eq!(po.eta, rec.meas[k + 1].eta);
                assert_eq!(po.eta_ddot, rec.meas[k + 1].eta_ddot);
            }
        }
    }

    /// Through the C ABI of the packaged FMUs, as the benchmarks load them (run
    /// `scripts/build-fmus` first, as for `tests/`). The C-ABI equality is covered by
    /// `tests/`; this checks what the benchmarks measure: the FMUs of the committed model
    /// descriptions (GUID, instantiation token, the value references of the exchanges), the
    /// FMI 3.0 loop equal to the FMI 2.0 loop bit for bit at every step, and the FMI 2.0 loop
    /// equal to the library.
    #[test]
    fn packaged_fmus_are_the_committed_ones_and_their_loops_equal_the_library() {
        let fmus = Fmus::load().unwrap_or_else(|e| panic!("{e}"));
        let fmus3 = Fmus3::load().unwrap_or_else(|e| panic!("{e}"));
        for (fmu, fmu3) in [
            (&fmus.plant, &fmus3.plant),
            (&fmus.controller, &fmus3.controller),
        ] {
            let id = fmu.id();
            assert_eq!(
                fmu.guid(),
                attribute(&committed(&format!("{id}.xml")), "guid")
            );
            assert_eq!(
                fmu3.token(),
                attribute(&committed(&format!("fmi3/{id}.xml")), "instantiationToken")
            );
        }
        let (p, p3, c, c3) = (
            &fmus.plant,
            &fmus3.plant,
            &fmus.controller,
            &fmus3.controller,
        );
        for (names, vrs, vrs3) in [
            (
                &["eta", "eta_dot", "eta_ddot", "nu"][..],
                &PLANT_OUT[..],
                &PLANT_OUT3[..],
            ),
            (&["tau"][..], &PLANT_TAU[..], &PLANT_TAU3[..]),
        ] {
            for (k, name) in names.iter().enumerate() {
                assert_eq!(p.vr(&format!("{name}[1]")), vrs[5 * k], "{name}");
                assert_eq!(p3.vr(name), vrs3[k], "{name}");
            }
        }
        for (names, vrs, vrs3) in [
            (
                &["eta", "eta_dot", "eta_ddot"][..],
                &CONTROLLER_IN[..],
                &CONTROLLER_IN3[..],
            ),
            (
                &["tau", "e", "s", "eta_d"][..],
                &CONTROLLER_OUT[..],
                &CONTROLLER_OUT3[..],
            ),
        ] {
            for (k, name) in names.iter().enumerate() {
                assert_eq!(c.vr(&format!("{name}[1]")), vrs[5 * k], "{name}");
                assert_eq!(c3.vr(name), vrs3[k], "{name}");
            }
        }
        assert_eq!(p.vr("max_step"), <Fmu as Host>::MAX_STEP);
        assert_eq!(p3.vr("max_step"), <Fmu3 as Host>::MAX_STEP);
        assert_eq!(c.vr("mode"), <Fmu as Host>::MODE);
        assert_eq!(c3.vr("mode"), <Fmu3 as Host>::MODE);

        for mode in [Mode::Ftdsmc, Mode::Pd] {
            fmi3_loop_equals_fmi2(&fmus, &fmus3, mode, 1000).unwrap_or_else(|e| panic!("{e}"));
            let mut lp = FmuClosedLoop::new(&fmus, mode, 1.0).unwrap();
            let a = lp.run(1000).unwrap();
            let b = direct_closed_loop(mode, 1000);
            for i in 0..5 {
                assert!(
                    (a[i] - b[i]).abs() <= 1e-12 * (1.0 + b[i].abs()),
                    "{a:?} {b:?}"
                );
            }
        }
    }
}
