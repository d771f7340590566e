//! # uuv_plant: the 5-DOF underwater vehicle (eqs. 1-2) as an FMI 2.0 Co-Simulation FMU
//!
//! A short adapter: the variable table below and a step that calls [`uuv::plant::Plant`].
//! Everything FMI (C ABI, state machine, checks, logging, FMU state) is in `fmi2-cs`.

use std::sync::LazyLock;

use fmi2_cs::{BooleanVar, Fmi2Model, ModelDescription, RealVar, StepError, Values};
use serde::{Deserialize, Serialize};
use uuv::Vector5;
use uuv::plant::{Plant, PlantConfig, PlantState};
use uuv::scenario::Disturbance;
use uuv::vehicle::VehicleParams;

/// Real value references (dense from 0); a 5-vector `x[1..5]` takes `X .. X + 5`.
pub mod vr {
    pub const TAU: u32 = 0;
    pub const TAU_EXT: u32 = 5;
    pub const ETA: u32 = 10;
    pub const NU: u32 = 15;
    pub const ETA_DOT: u32 = 20;
    pub const ETA_DDOT: u32 = 25;
    pub const TAU_D: u32 = 30;
    pub const M: u32 = 35;
    pub const IY: u32 = 36;
    pub const IZ: u32 = 37;
    pub const ADDED_MASS: u32 = 38;
    pub const D_LIN: u32 = 43;
    pub const D_QUAD: u32 = 48;
    pub const W: u32 = 53;
    pub const B: u32 = 54;
    pub const ZG: u32 = 55;
    pub const ZB: u32 = 56;
    pub const ETA_0: u32 = 57;
    pub const NU_0: u32 = 62;
    pub const DISTURBANCE_SCALE: u32 = 67;
    pub const MAX_STEP: u32 = 68;
    /// Boolean value references.
    pub const DISTURBANCE_ENABLED: u32 = 0;
}

const AXES: [&str; 5] = ["surge/x", "sway/y", "heave/z", "pitch/theta", "yaw/psi"];

/// Units per axis: translational for 1..3, rotational for 4..5.
fn per_axis(lin: &'static str, ang: &'static str) -> [&'static str; 5] {
    [lin, lin, lin, ang, ang]
}

/// Declares the Real 5-vector `name[1..5]` at value references `first .. first + 5`.
pub(crate) fn vector5(
    mut b: fmi2_cs::ModelDescriptionBuilder,
    make: impl Fn(String, u32, String) -> RealVar,
    name: &str,
    first: u32,
    what: &str,
    units: [&str; 5],
) -> fmi2_cs::ModelDescriptionBuilder {
    for i in 0..5 {
        let var = make(
            format!("{name}[{}]", i + 1),
            first + i as u32,
            format!("{what}, {}", AXES[i]),
        );
        b = b.real(var.unit(units[i]));
    }
    b
}

static DESCRIPTION: LazyLock<ModelDescription> = LazyLock::new(|| {
    let d = VehicleParams::bluerov2_heavy();
    let force = per_axis("N", "N.m");
    let input = |start: f64| {
        move |n: String, v: u32, desc: String| RealVar::input(&n, v, &desc).start(start)
    };
    let output = |deps: &'static [u32]| {
        move |n: String, v: u32, desc: String| RealVar::output(&n, v, &desc).depends_on(deps)
    };
    let param = |starts: [f64; 5]| {
        move |n: String, v: u32, desc: String| {
            RealVar::parameter(&n, v, &desc).start(starts[index_of(&n)])
        }
    };
    const TAU_INPUTS: [u32; 10] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9];
    let mut b = ModelDescription::builder(
        "uuv_plant",
        "5-DOF unmanned underwater vehicle (eqs. 1-2 of the FTDSMC paper; BlueROV2 Heavy defaults) \
         under the paper's ocean disturbance, integrated with classical RK4",
    )
    .model_name("uuv_plant")
    .author("uuv-fmu")
    .version(env!("CARGO_PKG_VERSION"))
    .license("MIT OR Apache-2.0")
    .default_experiment(0.0, 100.0, 0.001);
    b = vector5(
        b,
        input(0.0),
        "tau",
        vr::TAU,
        "Body-frame control force/moment",
        force,
    );
    b = vector5(
        b,
        input(0.0),
        "tau_ext",
        vr::TAU_EXT,
        "Extra external body-frame force/moment (added to tau and the disturbance)",
        force,
    );
    b = vector5(
        b,
        output(&[]),
        "eta",
        vr::ETA,
        "Earth-frame (NED) position and attitude",
        per_axis("m", "rad"),
    );
    b = vector5(
        b,
        output(&[]),
        "nu",
        vr::NU,
        "Body-frame velocity",
        per_axis("m/s", "rad/s"),
    );
    b = vector5(
        b,
        output(&[]),
        "eta_dot",
        vr::ETA_DOT,
        "Earth-frame velocity J(eta) nu",
        per_axis("m/s", "rad/s"),
    );
    b = vector5(
        b,
        output(&TAU_INPUTS),
        "eta_ddot",
        vr::ETA_DDOT,
        "Earth-frame acceleration with the current tau applied (direct feedthrough)",
        per_axis("m/s2", "rad/s2"),
    );
    b = vector5(
        b,
        output(&[]),
        "tau_d",
        vr::TAU_D,
        "Ocean disturbance being applied (eq. 29, times the scale)",
        force,
    );
    b = b
        .real(
            RealVar::parameter("m", vr::M, "Rigid-body mass")
                .unit("kg")
                .start(d.mass)
                .positive(),
        )
        .real(
            RealVar::parameter("Iy", vr::IY, "Pitch moment of inertia")
                .unit("kg.m2")
                .start(d.iy)
                .positive(),
        )
        .real(
            RealVar::parameter("Iz", vr::IZ, "Yaw moment of inertia")
                .unit("kg.m2")
                .start(d.iz)
                .positive(),
        );
    b = vector5(
        b,
        param(d.added_mass),
        "added_mass",
        vr::ADDED_MASS,
        "Added mass magnitude (|X_udot|, |Y_vdot|, |Z_wdot|, |M_qdot|, |N_rdot|)",
        per_axis("kg", "kg.m2"),
    );
    b = vector5(
        b,
        param(d.linear_damping),
        "d_lin",
        vr::D_LIN,
        "Linear damping coefficient",
        per_axis("N.s/m", "N.m.s/rad"),
    );
    b = vector5(
        b,
        param(d.quadratic_damping),
        "d_quad",
        vr::D_QUAD,
        "Quadratic damping coefficient",
        per_axis("N.s2/m2", "N.m.s2/rad2"),
    );
    b = b
        .real(
            RealVar::parameter("W", vr::W, "Weight m g")
                .unit("N")
                .start(d.weight)
                .min(0.0),
        )
        .real(
            RealVar::parameter("B", vr::B, "Buoyancy rho g V")
                .unit("N")
                .start(d.buoyancy)
                .min(0.0),
        )
        .real(
            RealVar::parameter("zg", vr::ZG, "Centre of gravity z (NED, positive down)")
                .unit("m")
                .start(d.zg),
        )
        .real(
            RealVar::parameter(
                "zb",
                vr::ZB,
                "Centre of buoyancy z (NED; -0.01 = 1 cm above the CG)",
            )
            .unit("m")
            .start(d.zb),
        );
    b = vector5(
        b,
        param([0.0; 5]),
        "eta_0",
        vr::ETA_0,
        "Initial position and attitude (|theta| < pi/2)",
        per_axis("m", "rad"),
    );
    b = vector5(
        b,
        param([0.0; 5]),
        "nu_0",
        vr::NU_0,
        "Initial body-frame velocity",
        per_axis("m/s", "rad/s"),
    );
    b.real(RealVar::parameter("disturbance_scale", vr::DISTURBANCE_SCALE, "Scale factor of the ocean disturbance of eq. 29").start(1.0))
        .real(RealVar::parameter("max_step", vr::MAX_STEP, "Largest internal RK4 step; a communication step uses ceil(h / max_step) equal sub-steps").unit("s").start(1e-3).positive())
        .boolean(BooleanVar::parameter("disturbance_enabled", vr::DISTURBANCE_ENABLED, "Apply the ocean disturbance of eq. 29").start(true))
        .build()
});

/// Axis index (0-based) of a structured name `x[i]`.
fn index_of(name: &str) -> usize {
    let open = name.rfind('[').expect("vector names end in [i]");
    name[open + 1..name.len() - 1]
        .parse::<usize>()
        .expect("index")
        - 1
}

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
        UuvPlant::description().to_xml(),
    )?;
    std::fs::write(dir.join("index.html"), UuvPlant::description().to_html())
}

/// The model state the FMU carries between steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PlantFmuState {
    pub plant: Plant,
    pub x: PlantState,
}

/// The plant FMU.
pub struct UuvPlant;

impl UuvPlant {
    fn config(values: &Values) -> PlantConfig {
        let a5 = |first| values.reals::<5>(first);
        PlantConfig {
            vehicle: VehicleParams {
                mass: values.real(vr::M),
                iy: values.real(vr::IY),
                iz: values.real(vr::IZ),
                added_mass: a5(vr::ADDED_MASS),
                linear_damping: a5(vr::D_LIN),
                quadratic_damping: a5(vr::D_QUAD),
                weight: values.real(vr::W),
                buoyancy: values.real(vr::B),
                zg: values.real(vr::ZG),
                zb: values.real(vr::ZB),
            },
            disturbance: Disturbance {
                enabled: values.boolean(vr::DISTURBANCE_ENABLED),
                scale: values.real(vr::DISTURBANCE_SCALE),
            },
            max_step: values.real(vr::MAX_STEP),
        }
    }

    /// tau + tau_ext: every body-frame force except the disturbance, which the plant adds.
    fn applied_force(values: &Values) -> Vector5 {
        v5(values, vr::TAU) + v5(values, vr::TAU_EXT)
    }
}

impl Fmi2Model for UuvPlant {
    type State = PlantFmuState;

    fn description() -> &'static ModelDescription {
        &DESCRIPTION
    }

    fn initialize(values: &Values, _start_time: f64) -> Result<PlantFmuState, String> {
        let plant = Plant::new(&Self::config(values)).map_err(|e| e.to_string())?;
        let x = PlantState {
            eta: v5(values, vr::ETA_0),
            nu: v5(values, vr::NU_0),
        };
        uuv::vehicle::j_matrix(&x.eta).map_err(|e| format!("eta_0: {e}"))?;
        Ok(PlantFmuState { plant, x })
    }

    fn update_outputs(state: &PlantFmuState, values: &mut Values, time: f64) -> Result<(), String> {
        let out = state
            .plant
            .outputs(time, &state.x, &Self::applied_force(values))
            .map_err(|e| e.to_string())?;
        set_v5(values, vr::ETA, &out.eta);
        set_v5(values, vr::NU, &out.nu);
        set_v5(values, vr::ETA_DOT, &out.eta_dot);
        set_v5(values, vr::ETA_DDOT, &out.eta_ddot);
        set_v5(values, vr::TAU_D, &out.tau_d);
        Ok(())
    }

    fn do_step(
        state: &mut PlantFmuState,
        values: &Values,
        t: f64,
        h: f64,
    ) -> Result<(), StepError> {
        // The state cannot be represented beyond the pitch singularity or with non-finite
        // values: discard the step (the layer keeps the last good state and outputs).
        state
            .plant
            .step(&mut state.x, t, h, &Self::applied_force(values))
            .map_err(|e| StepError::Discard(format!("step from t = {t} s: {e}")))
    }
}

fmi2_cs::export_fmi2_cs!(UuvPlant);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_model_description_and_readme_tables_are_current() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let description = UuvPlant::description();
        let xml = root.join("modelDescription/uuv_plant.xml");
        fmi2_cs::generated::check_file(&xml, description.to_xml()).unwrap();
        let summary = description.to_markdown_summary();
        fmi2_cs::generated::check_section(&root.join("README.md"), "uuv_plant variables", &summary)
            .unwrap();
    }

    #[test]
    fn start_values_are_the_library_defaults() {
        let values = UuvPlant::description().start_values();
        assert_eq!(UuvPlant::config(&values), PlantConfig::default());
    }
}
