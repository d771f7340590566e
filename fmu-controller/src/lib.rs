//! # uuv_controller: FTDSMC (eqs. 10-18) and PD (eqs. 30-31) as an FMI 2.0 Co-Simulation FMU
//!
//! A short adapter: the variable table below, the output at a sample (direct feedthrough) and
//! the step that advances the controller's state, both from [`uuv::control`].

use std::sync::LazyLock;

use fmu_core::{
    BaseUnit, BooleanVar, CoSimulation, IntegerVar, Model, ModelDescription, Num, RealVar,
    StepCheck, StepError, Values,
};
use serde::{Deserialize, Serialize};
use uuv::control::{
    Controller, ControllerState, Ftdsmc, FtdsmcGains, Levant, Measurement, Pd, PdGains, Rho2Source,
    StepBound, tracking_error,
};
use uuv::scenario::{PaperReference, ReferenceSample};
use uuv::vehicle::{PITCH_MAX, VehicleParams};
use uuv::{AXIS_LABELS, Vector5, axis_unit};

pub use uuv_fmu_vr::controller::{MODE_FTDSMC, MODE_PD, REFERENCE_EXTERNAL, REFERENCE_PAPER, vr};

/// `what, surge/x` etc.: the description of entry `i` of a vector.
fn on_axis(what: &str, i: usize) -> String {
    format!("{what}, {}", AXIS_LABELS[i])
}

type UnitOf = fn(usize) -> &'static str;

static DESCRIPTION: LazyLock<ModelDescription> = LazyLock::new(|| {
    let ft = FtdsmcGains::default();
    let pd = PdGains::default();
    let nominal = VehicleParams::bluerov2_heavy();
    let lev = Levant::default();
    let pose: UnitOf = |i| axis_unit(i, "m", "rad");
    let rate: UnitOf = |i| axis_unit(i, "m/s", "rad/s");
    let accel: UnitOf = |i| axis_unit(i, "m/s2", "rad/s2");
    let force: UnitOf = |i| axis_unit(i, "N", "N.m");
    let per_second: UnitOf = |_| "1/s";
    let input = |what: &'static str, unit: UnitOf| {
        move |i, n: &str, v| {
            RealVar::input(n, v, &on_axis(what, i))
                .unit(unit(i))
                .start(0.0)
        }
    };
    let range = |first: u32| first..first + 5;
    let measured: Vec<u32> = range(vr::ETA).chain(range(vr::ETA_DOT)).collect();
    let reference: Vec<u32> = range(vr::ETA_REF).chain(range(vr::ETA_REF_DOT)).collect();
    // Structural dependencies (the union over mode, reference and rho2 source).
    let tau_deps: Vec<u32> = measured.iter().chain(&reference).copied().collect();
    let e_deps: Vec<u32> = range(vr::ETA).chain(range(vr::ETA_REF)).collect();
    let s_deps: Vec<u32> = tau_deps
        .iter()
        .copied()
        .chain(range(vr::ETA_DDOT))
        .collect();
    let eta_d_deps: Vec<u32> = range(vr::ETA_REF).collect();
    let output = |what: &'static str, unit: UnitOf, deps: Vec<u32>| {
        move |i, n: &str, v| {
            RealVar::output(n, v, &on_axis(what, i))
                .unit(unit(i))
                .depends_on(&deps)
        }
    };
    // Gains and nominal coefficients: non-negative, started at the library's defaults.
    let non_negative = |what: &'static str, unit: Option<UnitOf>, starts: [f64; 5]| {
        move |i, n: &str, v| {
            let var = RealVar::parameter(n, v, &on_axis(what, i))
                .start(starts[i])
                .min(0.0);
            match unit {
                Some(unit) => var.unit(unit(i)),
                None => var,
            }
        }
    };
    let positive = |what: &'static str, unit: UnitOf, start: f64| {
        move |i, n: &str, v| {
            RealVar::parameter(n, v, &on_axis(what, i))
                .unit(unit(i))
                .start(start)
                .positive()
        }
    };
    let gain = |v: Vector5| -> [f64; 5] { v.into() };

    ModelDescription::builder(
        uuv_fmu_vr::controller::ID,
        "Trajectory-tracking controller of a 5-DOF UUV: finite-time dynamic-surface second-order \
         sliding mode (FTDSMC, eqs. 10-18) or the PD baseline (eqs. 30-31), sampled at the \
         communication step",
    )
    .model_name(uuv_fmu_vr::controller::ID)
    .author("uuv-fmu")
    .version(env!("CARGO_PKG_VERSION"))
    .license("MIT OR Apache-2.0")
    .default_experiment(0.0, 100.0, 0.001)
    .doc_section("Wiring it to a plant", &[
        "Connect by equal names: the outputs `eta[1..5]`, `eta_dot[1..5]` and `eta_ddot[1..5]` of `uuv_plant` to this FMU's inputs of the same names, and this FMU's output `tau[1..5]` to the plant's input `tau[1..5]`. Index 1..5 is surge/x, sway/y, heave/z, pitch/theta, yaw/psi.",
        "Step this FMU first in a Gauss-Seidel master: at each communication point set the plant's outputs here, read `tau` (a direct feedthrough of the inputs), set it on the plant, then step the plant and this FMU. The plant's `eta_ddot` is itself a direct feedthrough of its `tau`. A Jacobi (parallel) master such as OSP libcosim adds a one-step delay.",
        "With `reference` = 2 the inputs `eta_ref`, `eta_ref_dot` replace the paper's trajectory; a heading reference may be wrapped into (-pi, pi]: angular errors are wrapped.",
        "With the thruster FMU `uuv_thrusters` between this FMU and the plant, connect this FMU's `tau` to its `tau_cmd` and its `tau_alloc[1..5]` (the force its allocation yields for that command, a direct feedthrough) to this FMU's input `tau_applied[1..5]`, and set the parameter `tau_applied_wired` = true (FMI cannot tell whether an input is connected). At each communication point set `tau_applied` after reading `tau` and before stepping this FMU. The FTDSMC's anti-windup (`anti_windup`) then acts on what the thrusters could not produce, with or without `saturation_enabled`. `tau` does not depend on `tau_applied` (only the step does), so wiring it makes no algebraic loop. With `tau_applied_wired` = false (the default) the input is ignored; PD always ignores it.",
    ])
    .doc_section("Sampled-controller semantics", &[
        "Both laws are sampled at the communication points: the outputs at a point are computed from the inputs at that point and the internal state; the step (fmi2DoStep, fmi3DoStep) advances the internal state (the FTDSMC filter, integrals and differentiator) over the step with those inputs held. The laws have a stability bound on the step h (docs/MODEL.md of the source repository); a longer step returns a warning status naming the bound.",
    ])
    .doc_section("Known limits", &[
        "- The paper's PD applies the earth-frame PD force directly as a body-frame force; it diverges once yaw moves far from 0. `pd_transpose_jacobian` = true maps it into the body frame.",
        "- The sampled PD is unstable above about 2 (Iy + Mq) / kd[4] = 3.6 ms with the default vehicle.",
        "- tau is a generalized force: no thruster allocation; the optional saturation clamps tau per axis. What a thruster allocation cannot produce reaches the anti-windup only through `tau_applied`.",
        "- Configurations known to fail (for example K2 <= 1) are accepted with a warning when initialization mode is left.",
    ])
    .doc_section("Source and licence", &[uuv::PAPER, "Licence: MIT OR Apache-2.0 (the uuv-fmu developers)."])
    // Units of the differentiator's bound on the derivative of e2_dot (jerk).
    .unit("m/s3", BaseUnit { kg: 0, m: 1, s: -3, a: 0, k: 0, mol: 0, cd: 0, rad: 0, factor: 1.0 })
    .unit("rad/s3", BaseUnit { kg: 0, m: 0, s: -3, a: 0, k: 0, mol: 0, cd: 0, rad: 1, factor: 1.0 })
    .real_vector::<5>("eta", vr::ETA, |i, n: &str, v| {
        let var = input("Measured earth-frame position and attitude", pose)(i, n, v);
        // the pitch domain of eq. 1: the law needs J(eta)^-1 (docs/MODEL.md, "Plant")
        if i == 3 { var.min(-PITCH_MAX).max(PITCH_MAX) } else { var }
    })
    .real_vector::<5>("eta_dot", vr::ETA_DOT, input("Measured earth-frame velocity", rate))
    .real_vector::<5>("eta_ddot", vr::ETA_DDOT, input("Measured earth-frame acceleration (used when rho2_source = 2)", accel))
    .real_vector::<5>("eta_ref", vr::ETA_REF, input("External reference (used when reference = 2)", pose))
    .real_vector::<5>("eta_ref_dot", vr::ETA_REF_DOT, input("External reference velocity (used when reference = 2)", rate))
    .real_vector::<5>("eta_ref_ddot", vr::ETA_REF_DDOT, input("External reference acceleration (reference = 2; neither law needs it: the dynamic-surface filter avoids differentiating sigma)", accel))
    .real_vector::<5>("tau", vr::TAU, output("Body-frame control force/moment", force, tau_deps))
    .real_vector::<5>("e", vr::E, output("Tracking error e1 = eta - eta_d", pose, e_deps))
    .real_vector::<5>("s", vr::S, output("Sliding variable of eq. 16 (0 in PD mode)", accel, s_deps))
    .real_vector::<5>("eta_d", vr::ETA_D, output("Reference in use", pose, eta_d_deps))
    .real_vector::<5>("K1", vr::K1, non_negative("FTDSMC virtual-control gain K1 (eq. 11)", Some(rate), gain(ft.k1)))
    .real_vector::<5>("mu", vr::MU, positive("FTDSMC tanh boundary-layer width mu (eq. 11; in the units of the error e1)", pose, ft.mu[0]))
    .real(RealVar::parameter("varsigma", vr::VARSIGMA, "FTDSMC filter time constant varsigma (eq. 12)").unit("s").start(ft.varsigma).positive())
    .real_vector::<5>("lambda", vr::LAMBDA, non_negative("FTDSMC sliding-surface gain lambda (eq. 16)", Some(per_second), gain(ft.lambda)))
    .real_vector::<5>("gamma", vr::GAMMA, non_negative("FTDSMC sliding-surface integral gain gamma (eq. 16)", Some(per_second), gain(ft.gamma)))
    .real_vector::<5>("K2", vr::K2, non_negative("FTDSMC switching gain K2 (eq. 18; > 1 and above the disturbance rate)", Some(|i| axis_unit(i, "m/s3", "rad/s3")), gain(ft.k2)))
    .real_vector::<5>("Ks", vr::KS, non_negative("FTDSMC linear reaching gain Ks (eq. 18)", Some(per_second), gain(ft.ks)))
    .real_vector::<5>("kp", vr::KP, non_negative("PD proportional gain kp (eq. 31)", Some(|i| axis_unit(i, "N/m", "N.m/rad")), gain(pd.kp)))
    .real_vector::<5>("kd", vr::KD, non_negative("PD derivative gain kd (eq. 31)", Some(|i| axis_unit(i, "N.s/m", "N.m.s/rad")), gain(pd.kd)))
    .real(RealVar::parameter("w", vr::W, "Frequency w of the paper's reference trajectory (eq. 29)").unit("rad/s").start(PaperReference::default().w))
    .real(RealVar::parameter("nominal.m", vr::NOMINAL_M, "Controller's nominal rigid-body mass").unit("kg").start(nominal.mass).positive())
    .real(RealVar::parameter("nominal.Iy", vr::NOMINAL_IY, "Controller's nominal pitch inertia").unit("kg.m2").start(nominal.iy).positive())
    .real(RealVar::parameter("nominal.Iz", vr::NOMINAL_IZ, "Controller's nominal yaw inertia").unit("kg.m2").start(nominal.iz).positive())
    .real_vector::<5>("nominal.added_mass", vr::NOMINAL_ADDED_MASS, non_negative("Controller's nominal added mass magnitude", Some(|i| axis_unit(i, "kg", "kg.m2")), nominal.added_mass))
    .real_vector::<5>("nominal.d_lin", vr::NOMINAL_D_LIN, non_negative("Controller's nominal linear damping", Some(|i| axis_unit(i, "N.s/m", "N.m.s/rad")), nominal.linear_damping))
    .real_vector::<5>("nominal.d_quad", vr::NOMINAL_D_QUAD, non_negative("Controller's nominal quadratic damping", Some(|i| axis_unit(i, "N.s2/m2", "N.m.s2/rad2")), nominal.quadratic_damping))
    .real(RealVar::parameter("nominal.W", vr::NOMINAL_W, "Controller's nominal weight").unit("N").start(nominal.weight).min(0.0))
    .real(RealVar::parameter("nominal.B", vr::NOMINAL_B, "Controller's nominal buoyancy").unit("N").start(nominal.buoyancy).min(0.0))
    .real(RealVar::parameter("nominal.zg", vr::NOMINAL_ZG, "Controller's nominal centre of gravity z").unit("m").start(nominal.zg))
    .real(RealVar::parameter("nominal.zb", vr::NOMINAL_ZB, "Controller's nominal centre of buoyancy z").unit("m").start(nominal.zb))
    .real_vector::<5>("tau_max", vr::TAU_MAX, positive("Per-axis saturation |tau| <= tau_max (when saturation_enabled)", force, 1000.0))
    .real_vector::<5>("levant_L", vr::LEVANT_L, positive("Lipschitz constant of Levant's differentiator (rho2_source = 3)", |i| axis_unit(i, "m/s3", "rad/s3"), lev.lipschitz[0]))
    .real_vector::<5>("tau_applied", vr::TAU_APPLIED, input("Body-frame force/moment the actuators produced for this sample's tau (wire the thrusters' tau_alloc here; read only by the FTDSMC step and only when tau_applied_wired: its anti-windup acts on the shortfall from the unsaturated command)", force))
    .integer(IntegerVar::parameter("mode", vr::MODE, "Control law: 1 = FTDSMC, 2 = PD").start(MODE_FTDSMC).min(1).max(2))
    .integer(IntegerVar::parameter("reference", vr::REFERENCE, "Reference: 1 = the paper's trajectory (eq. 29), 2 = the external inputs eta_ref*").start(REFERENCE_PAPER).min(1).max(2))
    .integer(IntegerVar::parameter("rho2_source", vr::RHO2_SOURCE, "FTDSMC rho2 = e2_dot: 1 = backward difference, 2 = measured acceleration eta_ddot, 3 = Levant differentiator").start(1).min(1).max(3))
    .boolean(BooleanVar::parameter("saturation_enabled", vr::SATURATION_ENABLED, "Clamp tau per axis to +-tau_max").start(false))
    .boolean(BooleanVar::parameter("pd_transpose_jacobian", vr::PD_TRANSPOSE_JACOBIAN, "PD only: apply tau = J(eta)^T tau_PD instead of tau_PD. The paper applies the earth-frame tau_PD directly as a body-frame force, which diverges once yaw moves far from 0 (e.g. on a circle); true maps it into the body frame").start(false))
    .boolean(BooleanVar::parameter("anti_windup", vr::ANTI_WINDUP, "FTDSMC with saturation_enabled or tau_applied_wired: condition the integral tau_s (eq. 18) on the tau actually applied (the saturated one, or tau_applied when wired) and integrate the surface integral (eq. 16) conditionally (docs/MODEL.md, Anti-windup)").start(true))
    .boolean(BooleanVar::parameter("tau_applied_wired", vr::TAU_APPLIED_WIRED, "The input tau_applied is connected (to the thrusters' tau_alloc): the FTDSMC anti-windup acts on its shortfall instead of on the saturation_enabled clamp. False: tau_applied is ignored").start(false))
    .build()
});

#[inline(always)]
fn v5(values: &Values, first: u32) -> Vector5 {
    Vector5::from(values.reals::<5>(first))
}

fn set_v5(values: &mut Values, first: u32, x: &Vector5) {
    values.set_reals_from(first, x.as_slice());
}

/// Where the reference comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ReferenceSource {
    Paper(PaperReference),
    External,
}

/// The model state the FMU carries between steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ControllerFmuState {
    pub controller: Controller,
    pub reference: ReferenceSource,
    pub state: ControllerState,
    /// The law's communication-step bound (computed once: docs/MODEL.md, "Communication step
    /// bounds"); a longer step is taken with a warning.
    pub step_bound: StepBound,
    /// The parameter `tau_applied_wired`: the step reads the input `tau_applied`.
    pub tau_applied_wired: bool,
}

impl ControllerFmuState {
    /// Inlined so that the measurement and the reference are built where the controller
    /// reads them (returned by value, the 30 values were copied twice more per call).
    #[inline(always)]
    fn inputs(&self, values: &Values, t: f64) -> (Measurement, ReferenceSample) {
        let meas = Measurement {
            eta: v5(values, vr::ETA),
            eta_dot: v5(values, vr::ETA_DOT),
            eta_ddot: v5(values, vr::ETA_DDOT),
        };
        let reference = match self.reference {
            ReferenceSource::Paper(r) => r.sample(t),
            ReferenceSource::External => ReferenceSample {
                eta_d: v5(values, vr::ETA_REF),
                eta_d_dot: v5(values, vr::ETA_REF_DOT),
                eta_d_ddot: v5(values, vr::ETA_REF_DDOT),
            },
        };
        (meas, reference)
    }
}

/// The controller FMU.
pub struct UuvController;

impl UuvController {
    fn nominal(values: &Values) -> VehicleParams {
        VehicleParams {
            mass: values.real(vr::NOMINAL_M),
            iy: values.real(vr::NOMINAL_IY),
            iz: values.real(vr::NOMINAL_IZ),
            added_mass: values.reals::<5>(vr::NOMINAL_ADDED_MASS),
            linear_damping: values.reals::<5>(vr::NOMINAL_D_LIN),
            quadratic_damping: values.reals::<5>(vr::NOMINAL_D_QUAD),
            weight: values.real(vr::NOMINAL_W),
            buoyancy: values.real(vr::NOMINAL_B),
            zg: values.real(vr::NOMINAL_ZG),
            zb: values.real(vr::NOMINAL_ZB),
        }
    }

    fn controller(values: &Values) -> Result<Controller, String> {
        let saturation = values
            .boolean(vr::SATURATION_ENABLED)
            .then(|| v5(values, vr::TAU_MAX));
        match values.integer(vr::MODE) {
            MODE_FTDSMC => {
                let gains = FtdsmcGains {
                    k1: v5(values, vr::K1),
                    mu: v5(values, vr::MU),
                    varsigma: values.real(vr::VARSIGMA),
                    lambda: v5(values, vr::LAMBDA),
                    gamma: v5(values, vr::GAMMA),
                    k2: v5(values, vr::K2),
                    ks: v5(values, vr::KS),
                };
                let rho2 = match values.integer(vr::RHO2_SOURCE) {
                    1 => Rho2Source::BackwardDifference,
                    2 => Rho2Source::MeasuredAcceleration,
                    3 => Rho2Source::Differentiator,
                    other => return Err(format!("rho2_source = {other}: expected 1, 2 or 3")),
                };
                let mut c = Ftdsmc::new(gains, Self::nominal(values), rho2, saturation)
                    .map_err(|e| e.to_string())?;
                c.differentiator.lipschitz = v5(values, vr::LEVANT_L);
                c.anti_windup = values.boolean(vr::ANTI_WINDUP);
                Ok(Controller::Ftdsmc(c))
            }
            MODE_PD => Ok(Controller::Pd(Pd {
                gains: PdGains {
                    kp: v5(values, vr::KP),
                    kd: v5(values, vr::KD),
                },
                transpose_jacobian: values.boolean(vr::PD_TRANSPOSE_JACOBIAN),
                saturation,
            })),
            other => Err(format!("mode = {other}: expected 1 (FTDSMC) or 2 (PD)")),
        }
    }
}

impl Model for UuvController {
    type State = ControllerFmuState;

    fn description() -> &'static ModelDescription {
        &DESCRIPTION
    }

    fn initialize(values: &Values, _start_time: f64) -> Result<ControllerFmuState, String> {
        let controller = Self::controller(values)?;
        let reference = match values.integer(vr::REFERENCE) {
            REFERENCE_PAPER => ReferenceSource::Paper(PaperReference {
                w: values.real(vr::W),
            }),
            REFERENCE_EXTERNAL => ReferenceSource::External,
            other => {
                return Err(format!(
                    "reference = {other}: expected 1 (paper) or 2 (external)"
                ));
            }
        };
        Ok(ControllerFmuState {
            state: controller.initial_state(),
            step_bound: controller.step_bound(&Self::nominal(values)),
            controller,
            reference,
            tau_applied_wired: values.boolean(vr::TAU_APPLIED_WIRED),
        })
    }

    fn init_warnings(st: &ControllerFmuState) -> Vec<String> {
        st.controller.tuning_warnings()
    }

    fn update_outputs(
        st: &ControllerFmuState,
        values: &mut Values,
        time: f64,
    ) -> Result<(), String> {
        let (meas, reference) = st.inputs(values, time);
        // Borrow the result in place (moving it would copy it).
        let r = st.controller.output(&st.state, &meas, &reference);
        match r.as_ref() {
            Ok(out) => {
                set_v5(values, vr::TAU, &out.tau);
                set_v5(values, vr::E, &out.e);
                set_v5(values, vr::S, &out.s);
                set_v5(values, vr::ETA_D, &out.eta_d);
                Ok(())
            }
            // e and eta_d do not depend on the law: they stay readable when tau or s cannot
            // be computed (an absurd input), which the layer then refuses as NaN.
            Err(e) => {
                set_v5(values, vr::TAU, &Vector5::repeat(f64::NAN));
                set_v5(values, vr::S, &Vector5::repeat(f64::NAN));
                set_v5(values, vr::E, &tracking_error(&meas.eta, &reference.eta_d));
                set_v5(values, vr::ETA_D, &reference.eta_d);
                Err(format!("the control law failed: {e}"))
            }
        }
    }
}

impl CoSimulation for UuvController {
    /// `Controller::advance` checks everything before it writes the state (the FTDSMC
    /// commits field by field after the checks; PD has no state).
    const STEP_LEAVES_STATE_ON_ERROR: bool = true;

    fn check_step(st: &ControllerFmuState, _values: &Values, h: f64) -> StepCheck {
        match st.step_bound.check(h) {
            Ok(()) => StepCheck::Accept,
            Err(m) => StepCheck::Warn(m),
        }
    }

    fn do_step(
        st: &mut ControllerFmuState,
        values: &Values,
        t: f64,
        h: f64,
    ) -> Result<(), StepError> {
        let (meas, reference) = st.inputs(values, t);
        let r = match (&st.controller, &mut st.state) {
            // The applied force: only the FTDSMC's state update reads it, only when wired.
            (Controller::Ftdsmc(c), ControllerState::Ftdsmc(s)) if st.tau_applied_wired => {
                let applied = v5(values, vr::TAU_APPLIED);
                c.advance_applied(s, &meas, &reference, h, Some(&applied))
            }
            _ => st.controller.advance(&mut st.state, &meas, &reference, h),
        };
        r.map_err(|e| StepError::Discard(format!("step from t = {} s: {e}", Num(t))))
    }
}

fmi2_export::export_fmi2!(UuvController);
fmi3_export::export_fmi3!(UuvController);

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_core::{Api, Failure, HostLog, Instance, MachineState, Status};
    use std::ffi::{CStr, CString};

    #[test]
    fn committed_model_description_and_variables_page_are_current() {
        let summary = UuvController::description().to_markdown_summary(&[
            ("FMI 2.0", fmi2_export::doc_name),
            ("FMI 3.0", fmi3_export::doc_name),
        ]);
        fmu_core::generated::check_committed(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".."),
            uuv_fmu_vr::controller::ID,
            <UuvController as fmi2_export::Fmi2Export>::fmi2_xml().xml(),
            <UuvController as fmi3_export::Fmi3Export>::fmi3_xml().xml(),
            &summary,
        )
        .unwrap();
    }

    /// The core's behaviour as the FMI 2.0 front end configures it (its `Api`), for driving
    /// this FMU through `fmu_core::Instance` without the C ABI.
    static FMI2: Api = Api {
        version: "FMI 2.0",
        exit_initialization_mode: "fmi2ExitInitializationMode",
        do_step: "fmi2DoStep",
        missing_experiment: None,
        after_discard: MachineState::StepFailed,
        after_error: MachineState::Error,
        always_log_warnings: true,
        vr_label: |_, _, vr| format!("vr {vr}"),
    };

    /// A host that drops the log: the calls' results carry the messages the tests check.
    struct Quiet;

    impl HostLog for Quiet {
        fn log(&self, _: &CStr, _: Status, _: &CStr, _: &str) {}
    }

    /// An initialized instance: `mode`, `tau_applied_wired` = `wired`.
    fn instance(mode: i32, wired: bool) -> Instance<UuvController> {
        let name = CString::new("controller").unwrap();
        let mut c = Instance::new(
            &FMI2,
            name,
            Box::new(Quiet),
            false,
            None,
            fmu_core::Interface::CoSimulation,
        );
        let ok = |r: fmu_core::Res, what: &str| match r {
            Ok(Status::Ok) => {}
            Ok(s) => panic!("{what}: {s:?}"),
            Err(Failure::Error(m) | Failure::Discard(m)) => panic!("{what}: {m}"),
        };
        ok(c.setup_experiment(0.0, None), "setup");
        ok(c.enter_initialization_mode(), "enter init");
        ok(c.set_integer(&[vr::MODE], &[mode]), "mode");
        ok(c.set_boolean(&[vr::TAU_APPLIED_WIRED], &[wired]), "wired");
        ok(c.exit_initialization_mode(), "exit init");
        c
    }

    fn set(c: &mut Instance<UuvController>, first: u32, x: &[f64]) {
        let vrs: Vec<u32> = (first..first + x.len() as u32).collect();
        assert!(
            matches!(c.set_real(&vrs, x), Ok(Status::Ok)),
            "set vr {first}"
        );
    }

    /// tau, e, s, eta_d.
    fn outputs(c: &mut Instance<UuvController>) -> [f64; 20] {
        let vrs: Vec<u32> = (vr::TAU..vr::TAU + 20).collect();
        let mut out = [0.0; 20];
        assert!(matches!(c.get_real(&vrs, &mut out), Ok(Status::Ok)));
        out
    }

    fn bits(x: &[f64]) -> Vec<u64> {
        x.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn tau_applied_changes_no_output_and_no_state_unless_wired() {
        // Unwired, any tau_applied is ignored; wired, it changes no output at its own
        // communication point (no direct feedthrough), and one that meets the command changes
        // nothing at all; a shortfall acts on the FTDSMC's later outputs only, never on PD's.
        const H: f64 = 1e-3;
        for mode in [MODE_FTDSMC, MODE_PD] {
            let mut plain = instance(mode, false);
            let mut ignored = instance(mode, false);
            let mut met = instance(mode, true);
            let mut short = instance(mode, true);
            let mut diverged = false;
            for k in 0..400 {
                let t = k as f64 * H;
                let inputs: Vec<f64> = (0..15)
                    .map(|i| 0.3 * (t * (i + 1) as f64 + 0.1 * i as f64).sin())
                    .collect();
                let mut outs = Vec::new();
                for c in [&mut plain, &mut ignored, &mut met, &mut short] {
                    set(c, vr::ETA, &inputs);
                    let out = outputs(c);
                    let tau = &out[..5];
                    let applied: Vec<f64> = if c.values().boolean(vr::TAU_APPLIED_WIRED) {
                        let keep = if outs.len() == 2 { 1.0 } else { 0.5 };
                        tau.iter().map(|x| keep * x).collect()
                    } else {
                        (0..5).map(|i| 1e4 * (k + i) as f64).collect()
                    };
                    set(c, vr::TAU_APPLIED, &applied);
                    assert_eq!(bits(&outputs(c)), bits(&out), "mode {mode}, t = {t}");
                    outs.push(out);
                }
                assert_eq!(
                    bits(&outs[1]),
                    bits(&outs[0]),
                    "ignored, mode {mode}, t = {t}"
                );
                assert_eq!(bits(&outs[2]), bits(&outs[0]), "met, mode {mode}, t = {t}");
                diverged |= bits(&outs[3]) != bits(&outs[0]);
                for c in [&mut plain, &mut ignored, &mut met, &mut short] {
                    assert!(matches!(c.do_step(t, H), Ok(Status::Ok)), "step, t = {t}");
                }
            }
            assert_eq!(
                diverged,
                mode == MODE_FTDSMC,
                "mode {mode}: shortfall acted"
            );
        }
    }

    #[test]
    fn a_non_finite_tau_applied_while_wired_is_refused_naming_it() {
        let mut c = instance(MODE_FTDSMC, true);
        for k in 0..10 {
            set(&mut c, vr::ETA, &[0.1; 5]);
            outputs(&mut c);
            assert!(matches!(c.do_step(k as f64 * 1e-3, 1e-3), Ok(Status::Ok)));
        }
        // The set refuses it, naming the variable, and stores nothing.
        for bad in [f64::NAN, f64::INFINITY] {
            match c.set_real(&[vr::TAU_APPLIED + 2], &[bad]) {
                Err(Failure::Error(m)) => assert!(m.contains("`tau_applied[3]`"), "{m}"),
                other => panic!("set tau_applied[3] = {bad}: {other:?}"),
            }
            assert_eq!(c.values().real(vr::TAU_APPLIED + 2), 0.0);
        }
        // A non-finite one that reaches the step anyway is a discard naming it, and the
        // step changes nothing; unwired, the same value is never read.
        let mut values = c.values().clone();
        values.set_real(vr::TAU_APPLIED + 2, f64::NAN);
        let mut state = c.model_state().cloned().unwrap();
        let before = format!("{state:?}");
        match UuvController::do_step(&mut state, &values, 0.01, 1e-3) {
            Err(StepError::Discard(m)) => assert!(m.contains("tau_applied"), "{m}"),
            other => panic!("step with tau_applied[3] = NaN: {other:?}"),
        }
        assert_eq!(format!("{state:?}"), before);
        state.tau_applied_wired = false;
        assert!(UuvController::do_step(&mut state, &values, 0.01, 1e-3).is_ok());
    }

    #[test]
    fn start_values_are_the_paper_controller() {
        let values = UuvController::description().start_values();
        let c = UuvController::controller(&values).unwrap();
        assert_eq!(c, Controller::Ftdsmc(Ftdsmc::paper_default()));
    }
}
