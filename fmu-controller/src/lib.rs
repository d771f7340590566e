//! # uuv_controller: FTDSMC (eqs. 10-18) and PD (eqs. 30-31) as an FMI 2.0 Co-Simulation FMU
//!
//! A short adapter: the variable table below, the output at a sample (direct feedthrough) and
//! the step that advances the controller's state, both from [`uuv::control`].

use std::sync::LazyLock;

use fmi2_cs::{
    BaseUnit, BooleanVar, Fmi2Model, IntegerVar, ModelDescription, RealVar, StepError, Values,
};
use serde::{Deserialize, Serialize};
use uuv::Vector5;
use uuv::control::{
    Controller, ControllerState, Ftdsmc, FtdsmcGains, Levant, Measurement, Pd, PdGains, Rho2Source,
};
use uuv::scenario::{PaperReference, ReferenceSample};
use uuv::vehicle::VehicleParams;

/// Value references (dense from 0 per type); a 5-vector `x[1..5]` takes `X .. X + 5`.
pub mod vr {
    pub const ETA: u32 = 0;
    pub const ETA_DOT: u32 = 5;
    pub const ETA_DDOT: u32 = 10;
    pub const ETA_REF: u32 = 15;
    pub const ETA_REF_DOT: u32 = 20;
    pub const ETA_REF_DDOT: u32 = 25;
    pub const TAU: u32 = 30;
    pub const E: u32 = 35;
    pub const S: u32 = 40;
    pub const ETA_D: u32 = 45;
    pub const K1: u32 = 50;
    pub const MU: u32 = 55;
    pub const VARSIGMA: u32 = 56;
    pub const LAMBDA: u32 = 57;
    pub const GAMMA: u32 = 62;
    pub const K2: u32 = 67;
    pub const KS: u32 = 72;
    pub const KP: u32 = 77;
    pub const KD: u32 = 82;
    pub const W: u32 = 87;
    pub const NOMINAL_M: u32 = 88;
    pub const NOMINAL_IY: u32 = 89;
    pub const NOMINAL_IZ: u32 = 90;
    pub const NOMINAL_ADDED_MASS: u32 = 91;
    pub const NOMINAL_D_LIN: u32 = 96;
    pub const NOMINAL_D_QUAD: u32 = 101;
    pub const NOMINAL_W: u32 = 106;
    pub const NOMINAL_B: u32 = 107;
    pub const NOMINAL_ZG: u32 = 108;
    pub const NOMINAL_ZB: u32 = 109;
    pub const TAU_MAX: u32 = 110;
    pub const LEVANT_L: u32 = 115;
    /// Integer value references.
    pub const MODE: u32 = 0;
    pub const REFERENCE: u32 = 1;
    pub const RHO2_SOURCE: u32 = 2;
    /// Boolean value references.
    pub const SATURATION_ENABLED: u32 = 0;
    pub const PD_TRANSPOSE_JACOBIAN: u32 = 1;
}

/// `mode` values.
pub const MODE_FTDSMC: i32 = 1;
pub const MODE_PD: i32 = 2;
/// `reference` values.
pub const REFERENCE_PAPER: i32 = 1;
pub const REFERENCE_EXTERNAL: i32 = 2;

const AXES: [&str; 5] = ["surge/x", "sway/y", "heave/z", "pitch/theta", "yaw/psi"];

fn per_axis(lin: &'static str, ang: &'static str) -> [&'static str; 5] {
    [lin, lin, lin, ang, ang]
}

/// Declares the Real 5-vector `name[1..5]` at `first .. first + 5`, `make` building each entry
/// from (name, vr, description, axis index).
fn vector5(
    mut b: fmi2_cs::ModelDescriptionBuilder,
    name: &str,
    first: u32,
    what: &str,
    units: [&str; 5],
    make: impl Fn(&str, u32, &str, usize) -> RealVar,
) -> fmi2_cs::ModelDescriptionBuilder {
    for (i, unit) in units.iter().enumerate() {
        let n = format!("{name}[{}]", i + 1);
        let d = format!("{what}, {}", AXES[i]);
        let var = make(&n, first + i as u32, &d, i);
        b = b.real(if unit.is_empty() { var } else { var.unit(unit) });
    }
    b
}

static DESCRIPTION: LazyLock<ModelDescription> = LazyLock::new(|| {
    let ft = FtdsmcGains::default();
    let pd = PdGains::default();
    let nominal = VehicleParams::bluerov2_heavy();
    let lev = Levant::default();
    let pose = per_axis("m", "rad");
    let rate = per_axis("m/s", "rad/s");
    let accel = per_axis("m/s2", "rad/s2");
    let force = per_axis("N", "N.m");
    let none = [""; 5];
    let input = |n: &str, v: u32, d: &str, _: usize| RealVar::input(n, v, d).start(0.0);
    let gain = |starts: Vector5| {
        move |n: &str, v: u32, d: &str, i: usize| {
            RealVar::parameter(n, v, d).start(starts[i]).min(0.0)
        }
    };
    let range = |first: u32| first..first + 5;
    let measured: Vec<u32> = range(vr::ETA).chain(range(vr::ETA_DOT)).collect();
    let reference: Vec<u32> = range(vr::ETA_REF).chain(range(vr::ETA_REF_DOT)).collect();
    // Structural dependencies (union over mode, reference and rho2 source).
    let tau_deps: Vec<u32> = measured.iter().chain(&reference).copied().collect();
    let e_deps: Vec<u32> = range(vr::ETA).chain(range(vr::ETA_REF)).collect();
    let s_deps: Vec<u32> = tau_deps
        .iter()
        .copied()
        .chain(range(vr::ETA_DDOT))
        .collect();
    let eta_d_deps: Vec<u32> = range(vr::ETA_REF).collect();
    let output = |deps: Vec<u32>| {
        move |n: &str, v: u32, d: &str, _: usize| RealVar::output(n, v, d).depends_on(&deps)
    };

    let mut b = ModelDescription::builder(
        "uuv_controller",
        "Trajectory-tracking controller of a 5-DOF UUV: finite-time dynamic-surface second-order \
         sliding mode (FTDSMC, eqs. 10-18) or the PD baseline (eqs. 30-31), sampled at the \
         communication step",
    )
    .model_name("uuv_controller")
    .author("uuv-fmu")
    .version(env!("CARGO_PKG_VERSION"))
    .license("MIT OR Apache-2.0")
    .default_experiment(0.0, 100.0, 0.001)
    // Units of the differentiator's bound on the derivative of e2_dot (jerk).
    .unit(
        "m/s3",
        BaseUnit {
            kg: 0,
            m: 1,
            s: -3,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
            factor: 1.0,
        },
    )
    .unit(
        "rad/s3",
        BaseUnit {
            kg: 0,
            m: 0,
            s: -3,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 1,
            factor: 1.0,
        },
    );
    b = vector5(
        b,
        "eta",
        vr::ETA,
        "Measured earth-frame position and attitude",
        pose,
        input,
    );
    b = vector5(
        b,
        "eta_dot",
        vr::ETA_DOT,
        "Measured earth-frame velocity",
        rate,
        input,
    );
    b = vector5(
        b,
        "eta_ddot",
        vr::ETA_DDOT,
        "Measured earth-frame acceleration (used when rho2_source = 2)",
        accel,
        input,
    );
    b = vector5(
        b,
        "eta_ref",
        vr::ETA_REF,
        "External reference (used when reference = 2)",
        pose,
        input,
    );
    b = vector5(
        b,
        "eta_ref_dot",
        vr::ETA_REF_DOT,
        "External reference velocity (used when reference = 2)",
        rate,
        input,
    );
    b = vector5(
        b,
        "eta_ref_ddot",
        vr::ETA_REF_DDOT,
        "External reference acceleration (reference = 2; neither law needs it: the dynamic-surface filter avoids differentiating sigma)",
        accel,
        input,
    );
    b = vector5(
        b,
        "tau",
        vr::TAU,
        "Body-frame control force/moment",
        force,
        output(tau_deps),
    );
    b = vector5(
        b,
        "e",
        vr::E,
        "Tracking error e1 = eta - eta_d",
        pose,
        output(e_deps),
    );
    b = vector5(
        b,
        "s",
        vr::S,
        "Sliding variable of eq. 16 (0 in PD mode)",
        rate.map(|u| if u == "m/s" { "m/s2" } else { "rad/s2" }),
        output(s_deps),
    );
    b = vector5(
        b,
        "eta_d",
        vr::ETA_D,
        "Reference in use",
        pose,
        output(eta_d_deps),
    );
    b = vector5(
        b,
        "K1",
        vr::K1,
        "FTDSMC virtual-control gain K1 (eq. 11)",
        per_axis("m/s", "rad/s"),
        gain(ft.k1),
    );
    b = b
        .real(
            RealVar::parameter("mu", vr::MU, "FTDSMC tanh boundary-layer width mu (eq. 11)")
                .start(ft.mu)
                .positive(),
        )
        .real(
            RealVar::parameter(
                "varsigma",
                vr::VARSIGMA,
                "FTDSMC filter time constant varsigma (eq. 12)",
            )
            .unit("s")
            .start(ft.varsigma)
            .positive(),
        );
    b = vector5(
        b,
        "lambda",
        vr::LAMBDA,
        "FTDSMC sliding-surface gain lambda (eq. 16)",
        per_axis("1/s", "1/s"),
        gain(ft.lambda),
    );
    b = vector5(
        b,
        "gamma",
        vr::GAMMA,
        "FTDSMC sliding-surface integral gain gamma (eq. 16)",
        per_axis("1/s", "1/s"),
        gain(ft.gamma),
    );
    b = vector5(
        b,
        "K2",
        vr::K2,
        "FTDSMC switching gain K2 (eq. 18; > 1 and above the disturbance rate)",
        none,
        gain(ft.k2),
    );
    b = vector5(
        b,
        "Ks",
        vr::KS,
        "FTDSMC linear reaching gain Ks (eq. 18)",
        per_axis("1/s", "1/s"),
        gain(ft.ks),
    );
    b = vector5(
        b,
        "kp",
        vr::KP,
        "PD proportional gain kp (eq. 31)",
        per_axis("N/m", "N.m/rad"),
        gain(pd.kp),
    );
    b = vector5(
        b,
        "kd",
        vr::KD,
        "PD derivative gain kd (eq. 31)",
        per_axis("N.s/m", "N.m.s/rad"),
        gain(pd.kd),
    );
    b = b.real(
        RealVar::parameter(
            "w",
            vr::W,
            "Frequency w of the paper's reference trajectory (eq. 29)",
        )
        .unit("rad/s")
        .start(PaperReference::default().w),
    );
    b = b
        .real(
            RealVar::parameter(
                "nominal.m",
                vr::NOMINAL_M,
                "Controller's nominal rigid-body mass",
            )
            .unit("kg")
            .start(nominal.mass)
            .positive(),
        )
        .real(
            RealVar::parameter(
                "nominal.Iy",
                vr::NOMINAL_IY,
                "Controller's nominal pitch inertia",
            )
            .unit("kg.m2")
            .start(nominal.iy)
            .positive(),
        )
        .real(
            RealVar::parameter(
                "nominal.Iz",
                vr::NOMINAL_IZ,
                "Controller's nominal yaw inertia",
            )
            .unit("kg.m2")
            .start(nominal.iz)
            .positive(),
        );
    let nonneg = |starts: [f64; 5]| {
        move |n: &str, v: u32, d: &str, i: usize| {
            RealVar::parameter(n, v, d).start(starts[i]).min(0.0)
        }
    };
    b = vector5(
        b,
        "nominal.added_mass",
        vr::NOMINAL_ADDED_MASS,
        "Controller's nominal added mass magnitude",
        per_axis("kg", "kg.m2"),
        nonneg(nominal.added_mass),
    );
    b = vector5(
        b,
        "nominal.d_lin",
        vr::NOMINAL_D_LIN,
        "Controller's nominal linear damping",
        per_axis("N.s/m", "N.m.s/rad"),
        nonneg(nominal.linear_damping),
    );
    b = vector5(
        b,
        "nominal.d_quad",
        vr::NOMINAL_D_QUAD,
        "Controller's nominal quadratic damping",
        per_axis("N.s2/m2", "N.m.s2/rad2"),
        nonneg(nominal.quadratic_damping),
    );
    b = b
        .real(
            RealVar::parameter("nominal.W", vr::NOMINAL_W, "Controller's nominal weight")
                .unit("N")
                .start(nominal.weight)
                .min(0.0),
        )
        .real(
            RealVar::parameter("nominal.B", vr::NOMINAL_B, "Controller's nominal buoyancy")
                .unit("N")
                .start(nominal.buoyancy)
                .min(0.0),
        )
        .real(
            RealVar::parameter(
                "nominal.zg",
                vr::NOMINAL_ZG,
                "Controller's nominal centre of gravity z",
            )
            .unit("m")
            .start(nominal.zg),
        )
        .real(
            RealVar::parameter(
                "nominal.zb",
                vr::NOMINAL_ZB,
                "Controller's nominal centre of buoyancy z",
            )
            .unit("m")
            .start(nominal.zb),
        );
    b = vector5(
        b,
        "tau_max",
        vr::TAU_MAX,
        "Per-axis saturation |tau| <= tau_max (when saturation_enabled)",
        force,
        |n, v, d, _| RealVar::parameter(n, v, d).start(1000.0).positive(),
    );
    b = vector5(
        b,
        "levant_L",
        vr::LEVANT_L,
        "Lipschitz constant of Levant's differentiator (rho2_source = 3)",
        per_axis("m/s3", "rad/s3"),
        |n, v, d, _| {
            RealVar::parameter(n, v, d)
                .start(lev.lipschitz[0])
                .positive()
        },
    );
    b.integer(IntegerVar::parameter("mode", vr::MODE, "Control law: 1 = FTDSMC, 2 = PD").start(MODE_FTDSMC).min(1).max(2))
        .integer(IntegerVar::parameter("reference", vr::REFERENCE, "Reference: 1 = the paper's trajectory (eq. 29), 2 = the external inputs eta_ref*").start(REFERENCE_PAPER).min(1).max(2))
        .integer(IntegerVar::parameter("rho2_source", vr::RHO2_SOURCE, "FTDSMC rho2 = e2_dot: 1 = backward difference, 2 = measured acceleration eta_ddot, 3 = Levant differentiator").start(1).min(1).max(3))
        .boolean(BooleanVar::parameter("saturation_enabled", vr::SATURATION_ENABLED, "Clamp tau per axis to +-tau_max").start(false))
        .boolean(BooleanVar::parameter("pd_transpose_jacobian", vr::PD_TRANSPOSE_JACOBIAN, "PD only: apply tau = J(eta)^T tau_PD instead of tau_PD (the paper applies tau_PD directly)").start(false))
        .build()
});

fn v5(values: &Values, first: u32) -> Vector5 {
    Vector5::from(values.reals::<5>(first))
}

fn set_v5(values: &mut Values, first: u32, x: &Vector5) {
    values.set_reals::<5>(first, &(*x).into());
}

/// Writes `modelDescription.xml` and the documentation page `index.html` into `dir`.
pub fn write_description(dir: &std::path::Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(
        dir.join("modelDescription.xml"),
        UuvController::description().to_xml(),
    )?;
    std::fs::write(
        dir.join("index.html"),
        UuvController::description().to_html(),
    )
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
}

impl ControllerFmuState {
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
                    mu: values.real(vr::MU),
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

impl Fmi2Model for UuvController {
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
            controller,
            reference,
        })
    }

    fn update_outputs(
        st: &ControllerFmuState,
        values: &mut Values,
        time: f64,
    ) -> Result<(), String> {
        let (meas, reference) = st.inputs(values, time);
        let out = st
            .controller
            .output(&st.state, &meas, &reference)
            .map_err(|e| e.to_string())?;
        set_v5(values, vr::TAU, &out.tau);
        set_v5(values, vr::E, &out.e);
        set_v5(values, vr::S, &out.s);
        set_v5(values, vr::ETA_D, &out.eta_d);
        Ok(())
    }

    fn do_step(
        st: &mut ControllerFmuState,
        values: &Values,
        t: f64,
        h: f64,
    ) -> Result<(), StepError> {
        let (meas, reference) = st.inputs(values, t);
        st.controller
            .advance(&mut st.state, &meas, &reference, h)
            .map_err(|e| StepError::Discard(format!("step from t = {t} s: {e}")))
    }
}

fmi2_cs::export_fmi2_cs!(UuvController);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_model_description_and_readme_tables_are_current() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let description = UuvController::description();
        let xml = root.join("modelDescription/uuv_controller.xml");
        fmi2_cs::generated::check_file(&xml, description.to_xml()).unwrap();
        let summary = description.to_markdown_summary();
        fmi2_cs::generated::check_section(
            &root.join("README.md"),
            "uuv_controller variables",
            &summary,
        )
        .unwrap();
    }

    #[test]
    fn start_values_are_the_paper_controller() {
        let values = UuvController::description().start_values();
        let c = UuvController::controller(&values).unwrap();
        assert_eq!(c, Controller::Ftdsmc(Ftdsmc::paper_default()));
    }
}
