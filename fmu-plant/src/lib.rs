//! # uuv_plant: the 5-DOF underwater vehicle (eqs. 1-2) as an FMU, Co-Simulation and Model Exchange
//!
//! A short adapter: the variable table below, a step that calls [`uuv::plant::Plant`], and
//! the right-hand side, Jacobian-vector products and event indicators a Model Exchange host
//! integrates. Everything FMI (C ABI, state machines, checks, logging, FMU state) is in
//! `fmu-core` and the front ends `fmi2-export` and `fmi3-export`.

use std::sync::LazyLock;

use fmu_core::{
    BooleanVar, CoSimulation, IntegerVar, Interface, Model, ModelDescription, ModelExchange, Num,
    RealVar, StepCheck, StepError, Values,
};
use serde::{Deserialize, Serialize};
use uuv::ModelError;
use uuv::control::Measurement;
use uuv::noise::{CURRENT_TIME_CONSTANT_DEFAULT, Noise, NoiseConfig};
use uuv::plant::{NU_MAX_DEFAULT, Plant, PlantConfig, PlantState, Stepper};
use uuv::scenario::Disturbance;
use uuv::vehicle::{PITCH_MAX, VehicleParams};
use uuv::{AXIS_LABELS, Vector5, axis_unit};

pub use uuv_fmu_vr::plant::vr;

/// `what, surge/x` etc.: the description of entry `i` of a vector.
fn on_axis(what: &str, i: usize) -> String {
    format!("{what}, {}", AXIS_LABELS[i])
}

static DESCRIPTION: LazyLock<ModelDescription> = LazyLock::new(|| {
    let d = VehicleParams::bluerov2_heavy();
    let force = |i| axis_unit(i, "N", "N.m");
    let input = |what: &'static str, unit: fn(usize) -> &'static str| {
        move |i, n: &str, v| {
            RealVar::input(n, v, &on_axis(what, i))
                .unit(unit(i))
                .start(0.0)
        }
    };
    let output = |what: &'static str, unit: fn(usize) -> &'static str, deps: &'static [u32]| {
        move |i, n: &str, v| {
            RealVar::output(n, v, &on_axis(what, i))
                .unit(unit(i))
                .depends_on(deps)
        }
    };
    let param = |what: &'static str, unit: fn(usize) -> &'static str, starts: [f64; 5]| {
        move |i, n: &str, v| {
            RealVar::parameter(n, v, &on_axis(what, i))
                .unit(unit(i))
                .start(starts[i])
        }
    };
    let non_negative = |what, unit, starts| {
        let p = param(what, unit, starts);
        move |i, n: &str, v| p(i, n, v).min(0.0)
    };
    // Dependencies on the inputs (eta_ddot responds to tau and tau_ext within the same
    // communication point) and, for Model Exchange, on the continuous states eta and nu: J
    // depends on theta and psi, the forces on theta (and psi through a current) and nu.
    use uuv_fmu_vr::plant::vr::{ETA, NU};
    const THETA_PSI: [u32; 2] = [ETA + 3, ETA + 4];
    const NU_ALL: [u32; 5] = [NU, NU + 1, NU + 2, NU + 3, NU + 4];
    const KINEMATIC: [u32; 7] = [
        THETA_PSI[0],
        THETA_PSI[1],
        NU,
        NU + 1,
        NU + 2,
        NU + 3,
        NU + 4,
    ];
    const DYNAMIC: [u32; 17] = [
        0,
        1,
        2,
        3,
        4,
        5,
        6,
        7,
        8,
        9,
        THETA_PSI[0],
        THETA_PSI[1],
        NU,
        NU + 1,
        NU + 2,
        NU + 3,
        NU + 4,
    ];
    const ETA_ALL: [u32; 5] = [ETA, ETA + 1, ETA + 2, ETA + 3, ETA + 4];
    let itself = |all: &'static [u32; 5]| move |i: usize| &all[i..=i];
    ModelDescription::builder(
        uuv_fmu_vr::plant::ID,
        "5-DOF unmanned underwater vehicle (eqs. 1-2 of the FTDSMC paper; BlueROV2 Heavy defaults) \
         under the paper's ocean disturbance, integrated with classical RK4",
    )
    .model_name(uuv_fmu_vr::plant::ID)
    .author("uuv-fmu")
    .version(env!("CARGO_PKG_VERSION"))
    .license("MIT OR Apache-2.0")
    .default_experiment(0.0, 100.0, 0.001)
    .doc_section("Wiring it to a controller", &[
        "Connect by equal names: this FMU's outputs `eta[1..5]`, `eta_dot[1..5]` and `eta_ddot[1..5]` to the inputs of the same names of `uuv_controller`, and its output `tau[1..5]` to this FMU's input `tau[1..5]`. Index 1..5 is surge/x, sway/y, heave/z, pitch/theta, yaw/psi.",
        "`eta_ddot` responds to the `tau` currently set (direct feedthrough, declared in ModelStructure). Step the controller first in a Gauss-Seidel master: at each communication point read `eta`, `eta_dot`, `eta_ddot` here, set them on the controller, read its `tau`, set it here, then step this FMU and the controller. A Jacobi (parallel) master such as OSP libcosim adds a one-step delay.",
        "`tau_ext[1..5]` is an extra body-frame force added to `tau` and the disturbance (0 by default).",
        "To give the controller what a navigation system measures instead of the truth, connect `eta_meas`, `eta_dot_meas` and `eta_ddot_meas` to its `eta`, `eta_dot` and `eta_ddot` and set the noise parameters (`*_noise_std`, `*_bias`, `seed`). With them at 0 the measured outputs are the true ones, bit for bit.",
    ])
    .doc_section("What happens at a communication step", &[
        "`tau` and `tau_ext` are held over the step; the vehicle (eqs. 1-2 of the paper) is integrated with classical RK4 in ceil(h / max_step) equal sub-steps, the ocean disturbance (eq. 29) evaluated at the stage times. A step needing more than 1e6 sub-steps is refused with an error status (fmi2Error, fmi3Error) and changes nothing.",
        "The ocean current `v_c` is `current` plus an optional first-order Gauss-Markov component (`current_gm_std`, `current_gm_time_constant`), held over each step and advanced at its end by the exact discretization; the measurement noise is drawn once per communication point. Both come from `seed` and are part of the FMU state: the same seed and the same steps give the same run, and a restored state continues with the same draws. The realization depends on the step sizes, its statistics do not.",
    ])
    .doc_section("Known limits", &[
        "- Pitch must stay within |theta| <= acos(1e-6) (89.99994 degrees): the Euler-angle kinematics is singular at 90 degrees. A step that reaches it is discarded (fmi2Discard, fmi3Discard with terminateSimulation) and the outputs stay at the last good step.",
        "- A step that ends with a body-frame velocity |nu_i| above `nu_max[i]` (default 10 m/s, 10 rad/s) is discarded: the run is blowing up.",
        "- An absurd force (tau + tau_ext overflowing the accelerations) makes `eta_ddot` unreadable (an error status on the get); the other outputs stay readable.",
        "- Uncontrolled, the vehicle capsizes in pitch under the paper's disturbance within about a second.",
    ])
    .doc_section("Source and licence", &[uuv::PAPER, "Licence: MIT OR Apache-2.0 (the uuv-fmu developers)."])
    .real_vector::<5>("tau", vr::TAU, input("Body-frame control force/moment", force))
    .real_vector::<5>("tau_ext", vr::TAU_EXT, input("Extra external body-frame force/moment (added to tau and the disturbance)", force))
    .real_vector::<5>("eta", vr::ETA, |i, n: &str, v| output("Earth-frame (NED) position and attitude (a continuous state)", |i| axis_unit(i, "m", "rad"), itself(&ETA_ALL)(i))(i, n, v))
    .real_vector::<5>("eta_dot", vr::ETA_DOT, |i, n: &str, v| output("Earth-frame velocity J(eta) nu (the derivative of eta)", |i| axis_unit(i, "m/s", "rad/s"), &KINEMATIC)(i, n, v).derivative_of(ETA + i as u32))
    .real_vector::<5>("eta_ddot", vr::ETA_DDOT, output("Earth-frame acceleration with the current tau applied (direct feedthrough)", |i| axis_unit(i, "m/s2", "rad/s2"), &DYNAMIC))
    .real_vector::<5>("nu", vr::NU, |i, n: &str, v| output("Body-frame velocity (a continuous state)", |i| axis_unit(i, "m/s", "rad/s"), itself(&NU_ALL)(i))(i, n, v))
    .real_vector::<5>("tau_d", vr::TAU_D, output("Ocean disturbance being applied (eq. 29, times the scale)", force, &[]))
    .real(RealVar::parameter("m", vr::M, "Rigid-body mass").unit("kg").start(d.mass).positive())
    .real(RealVar::parameter("Iy", vr::IY, "Pitch moment of inertia").unit("kg.m2").start(d.iy).positive())
    .real(RealVar::parameter("Iz", vr::IZ, "Yaw moment of inertia").unit("kg.m2").start(d.iz).positive())
    .real_vector::<5>("added_mass", vr::ADDED_MASS, non_negative("Added mass magnitude (|X_udot|, |Y_vdot|, |Z_wdot|, |M_qdot|, |N_rdot|)", |i| axis_unit(i, "kg", "kg.m2"), d.added_mass))
    .real_vector::<5>("d_lin", vr::D_LIN, non_negative("Linear damping coefficient", |i| axis_unit(i, "N.s/m", "N.m.s/rad"), d.linear_damping))
    .real_vector::<5>("d_quad", vr::D_QUAD, non_negative("Quadratic damping coefficient", |i| axis_unit(i, "N.s2/m2", "N.m.s2/rad2"), d.quadratic_damping))
    .real(RealVar::parameter("W", vr::W, "Weight (m g for the default m): a parameter of its own, it does not follow m (ballast and foam trim W - B apart from the mass)").unit("N").start(d.weight).min(0.0))
    .real(RealVar::parameter("B", vr::B, "Buoyancy (rho g V for the default hull): a parameter of its own").unit("N").start(d.buoyancy).min(0.0))
    .real(RealVar::parameter("zg", vr::ZG, "Centre of gravity z (NED, positive down)").unit("m").start(d.zg))
    .real(RealVar::parameter("zb", vr::ZB, "Centre of buoyancy z (NED; -0.01 = 1 cm above the CG)").unit("m").start(d.zb))
    .real_vector::<5>("eta_0", vr::ETA_0, |i, n: &str, v| {
        let var = param("Initial position and attitude", |i| axis_unit(i, "m", "rad"), [0.0; 5])(i, n, v);
        // the pitch domain of eq. 1 (docs/MODEL.md, "Plant")
        if i == 3 { var.min(-PITCH_MAX).max(PITCH_MAX) } else { var }
    })
    .real_vector::<5>("nu_0", vr::NU_0, param("Initial body-frame velocity", |i| axis_unit(i, "m/s", "rad/s"), [0.0; 5]))
    .real(RealVar::parameter("disturbance_scale", vr::DISTURBANCE_SCALE, "Scale factor of the ocean disturbance of eq. 29").start(1.0))
    .real(RealVar::parameter("disturbance_phase", vr::DISTURBANCE_PHASE, "Time shift of the ocean disturbance: tau_d(t) = disturbance_scale * (eq. 29 at t + disturbance_phase); eq. 29 repeats every 4 pi s").unit("s").start(0.0))
    .real_vector::<3>("current", vr::CURRENT, |i, n: &str, v| {
        RealVar::parameter(n, v, &format!("Constant ocean current, earth frame (NED), {}: the damping and Coriolis terms act on the velocity relative to the water", ["north", "east", "down"][i]))
            .unit("m/s")
            .start(0.0)
    })
    .real_vector::<3>("current_gm_std", vr::CURRENT_GM_STD, |i, n: &str, v| {
        RealVar::parameter(n, v, &format!("Stationary standard deviation (0 = none) of the first-order Gauss-Markov ocean current, {}", ["north", "east", "down"][i]))
            .unit("m/s")
            .start(0.0)
            .min(0.0)
    })
    .real(RealVar::parameter("current_gm_time_constant", vr::CURRENT_GM_TIME_CONSTANT, "Time constant T of the Gauss-Markov current: its correlation is exp(-lag / T)").unit("s").start(CURRENT_TIME_CONSTANT_DEFAULT).positive())
    .real_vector::<5>("eta_noise_std", vr::ETA_NOISE_STD, non_negative("Standard deviation of the white noise on eta_meas (per sample)", |i| axis_unit(i, "m", "rad"), [0.0; 5]))
    .real_vector::<5>("eta_bias", vr::ETA_BIAS, param("Constant bias of eta_meas", |i| axis_unit(i, "m", "rad"), [0.0; 5]))
    .real_vector::<5>("eta_dot_noise_std", vr::ETA_DOT_NOISE_STD, non_negative("Standard deviation of the white noise on eta_dot_meas (per sample)", |i| axis_unit(i, "m/s", "rad/s"), [0.0; 5]))
    .real_vector::<5>("eta_dot_bias", vr::ETA_DOT_BIAS, param("Constant bias of eta_dot_meas", |i| axis_unit(i, "m/s", "rad/s"), [0.0; 5]))
    .real_vector::<5>("eta_ddot_noise_std", vr::ETA_DDOT_NOISE_STD, non_negative("Standard deviation of the white noise on eta_ddot_meas (per sample)", |i| axis_unit(i, "m/s2", "rad/s2"), [0.0; 5]))
    .real_vector::<5>("eta_ddot_bias", vr::ETA_DDOT_BIAS, param("Constant bias of eta_ddot_meas", |i| axis_unit(i, "m/s2", "rad/s2"), [0.0; 5]))
    .real_vector::<5>("eta_meas", vr::ETA_MEAS, |i, n: &str, v| output("Measured eta: eta + eta_bias + noise", |i| axis_unit(i, "m", "rad"), itself(&ETA_ALL)(i))(i, n, v))
    .real_vector::<5>("eta_dot_meas", vr::ETA_DOT_MEAS, output("Measured eta_dot: eta_dot + eta_dot_bias + noise", |i| axis_unit(i, "m/s", "rad/s"), &KINEMATIC))
    .real_vector::<5>("eta_ddot_meas", vr::ETA_DDOT_MEAS, output("Measured eta_ddot: eta_ddot + eta_ddot_bias + noise (direct feedthrough)", |i| axis_unit(i, "m/s2", "rad/s2"), &DYNAMIC))
    .real_vector::<3>("v_c", vr::V_C, |i, n: &str, v| {
        RealVar::output(n, v, &format!("Ocean current being applied (current + Gauss-Markov), earth frame, {}", ["north", "east", "down"][i]))
            .unit("m/s")
    })
    .integer(IntegerVar::parameter("seed", vr::SEED, "Seed of the Gauss-Markov current and the measurement noise").start(0))
    .real(RealVar::parameter("max_step", vr::MAX_STEP, "Largest internal RK4 step; a communication step uses ceil(h / max_step) equal sub-steps (at most 1e6 per step)").unit("s").start(1e-3).min(1e-6))
    .real_vector::<5>("nu_max", vr::NU_MAX, |i, n: &str, v| {
        RealVar::parameter(n, v, &on_axis("Validity bound of the body-frame velocity: a step ending with |nu| above it is discarded", i))
            .unit(axis_unit(i, "m/s", "rad/s"))
            .start(NU_MAX_DEFAULT)
            .positive()
    })
    .real_vector::<5>("nu_dot", vr::NU_DOT, |i, n: &str, v| output("Body-frame acceleration of eq. 2 with the current tau applied (the derivative of nu)", |i| axis_unit(i, "m/s2", "rad/s2"), &DYNAMIC)(i, n, v).derivative_of(NU + i as u32))
    .real(RealVar::output("pitch_margin", vr::PITCH_MARGIN, "Event indicator of the pitch domain: acos(1e-6) - |theta|, negative beyond it (Model Exchange ends the simulation there)").unit("rad").depends_on(&THETA_PSI[..1]).event_indicator())
    .real_vector::<5>("speed_margin", vr::SPEED_MARGIN, |i, n: &str, v| {
        RealVar::output(n, v, &on_axis("Event indicator of the speed bound: nu_max - |nu|, negative beyond it (Model Exchange ends the simulation there)", i))
            .unit(axis_unit(i, "m/s", "rad/s"))
            .depends_on(&NU_ALL[i..=i])
            .event_indicator()
    })
    .boolean(BooleanVar::parameter("disturbance_enabled", vr::DISTURBANCE_ENABLED, "Apply the ocean disturbance of eq. 29").start(true))
    .model_exchange()
    .directional_derivatives()
    .build()
});

fn v5(values: &Values, first: u32) -> Vector5 {
    Vector5::from(values.reals::<5>(first))
}

fn set_v5(values: &mut Values, first: u32, x: &Vector5) {
    values.set_reals_from(first, x.as_slice());
}

/// The model state the FMU carries between steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PlantFmuState {
    /// The plant's dynamics and state (`plant.x`, the continuous state of Model Exchange).
    pub plant: Stepper,
    /// The Gauss-Markov current held over the next step and the measurement noise now.
    pub noise: Noise,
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
                phase: values.real(vr::DISTURBANCE_PHASE),
            },
            max_step: values.real(vr::MAX_STEP),
            nu_max: v5(values, vr::NU_MAX),
            current: values.reals::<3>(vr::CURRENT),
        }
    }

    fn noise_config(values: &Values) -> NoiseConfig {
        let measurement = |eta, eta_dot, eta_ddot| Measurement {
            eta: v5(values, eta),
            eta_dot: v5(values, eta_dot),
            eta_ddot: v5(values, eta_ddot),
        };
        NoiseConfig {
            // every fmi2Integer is a seed of its own
            seed: u64::from(values.integer(vr::SEED) as u32),
            current_std: values.reals::<3>(vr::CURRENT_GM_STD),
            current_time_constant: values.real(vr::CURRENT_GM_TIME_CONSTANT),
            std: measurement(
                vr::ETA_NOISE_STD,
                vr::ETA_DOT_NOISE_STD,
                vr::ETA_DDOT_NOISE_STD,
            ),
            bias: measurement(vr::ETA_BIAS, vr::ETA_DOT_BIAS, vr::ETA_DDOT_BIAS),
        }
    }

    /// The current over the coming step: the constant one plus the Gauss-Markov one.
    fn apply_current(state: &mut PlantFmuState, values: &Values) {
        let (c, gm) = (values.reals::<3>(vr::CURRENT), state.noise.current());
        state
            .plant
            .set_current([c[0] + gm[0], c[1] + gm[1], c[2] + gm[2]]);
    }

    /// tau + tau_ext: every body-frame force except the disturbance, which the plant adds.
    /// The outputs of a state beyond the pitch bound, which only a Model Exchange host can set
    /// (a Co-Simulation step never ends there): the states, their derivatives (defined up to
    /// the singularity, as the host's solver sees them), the margins, the disturbance and the
    /// current; eta_ddot and the measured outputs are NaN, so a get of them is an error with
    /// the returned reason.
    #[cold]
    fn outputs_beyond_the_pitch_bound(
        state: &PlantFmuState,
        values: &mut Values,
        time: f64,
    ) -> String {
        let (p, x) = (state.plant.plant(), &state.plant.x);
        let nan = Vector5::repeat(f64::NAN);
        let force = Self::applied_force(values);
        let f = p.derivative_up_to_singularity(time, x, &force);
        let (eta_dot, nu_dot) = f.as_ref().map_or((nan, nan), |f| (f.eta, f.nu));
        set_v5(values, vr::ETA, &x.eta);
        set_v5(values, vr::NU, &x.nu);
        set_v5(values, vr::ETA_DOT, &eta_dot);
        set_v5(values, vr::NU_DOT, &nu_dot);
        set_v5(values, vr::ETA_DDOT, &nan);
        set_v5(values, vr::TAU_D, &p.disturbance.at(time));
        for first in [vr::ETA_MEAS, vr::ETA_DOT_MEAS, vr::ETA_DDOT_MEAS] {
            set_v5(values, first, &nan);
        }
        values.set_reals_from(vr::V_C, &p.current());
        values.set_reals_from(vr::PITCH_MARGIN, &p.event_indicators(x));
        let e = uuv::vehicle::check_attitude(&x.eta).err();
        format!(
            "the state is beyond the pitch bound: {}",
            e.map_or_else(|| "theta is not finite".into(), |e| e.to_string())
        )
    }

    fn applied_force(values: &Values) -> Vector5 {
        v5(values, vr::TAU) + v5(values, vr::TAU_EXT)
    }
}

impl Model for UuvPlant {
    type State = PlantFmuState;

    fn description() -> &'static ModelDescription {
        &DESCRIPTION
    }

    /// The Gauss-Markov current and the measurement noise are drawn per communication step
    /// (docs/MODEL.md): a host that integrates the plant itself has no such step, so Model
    /// Exchange refuses them rather than give them a meaning the documentation does not.
    fn check_interface(values: &Values, interface: Interface) -> Result<(), String> {
        if interface == Interface::CoSimulation {
            return Ok(());
        }
        let desc = Self::description();
        let random = [
            (vr::CURRENT_GM_STD, 3),
            (vr::ETA_NOISE_STD, 5),
            (vr::ETA_DOT_NOISE_STD, 5),
            (vr::ETA_DDOT_NOISE_STD, 5),
        ];
        for (first, n) in random {
            for vr in first..first + n {
                if values.real(vr) != 0.0 {
                    let name = desc
                        .variable(fmu_core::VarType::Real, vr)
                        .map_or("?", |v| v.name());
                    return Err(format!(
                        "{name} = {} but Model Exchange has no communication step to draw the \
                         Gauss-Markov current and the measurement noise at: set every \
                         current_gm_std and *_noise_std to 0, or use Co-Simulation",
                        Num(values.real(vr))
                    ));
                }
            }
        }
        Ok(())
    }

    fn initialize(values: &Values, _start_time: f64) -> Result<PlantFmuState, String> {
        let plant = Plant::new(&Self::config(values)).map_err(|e| e.to_string())?;
        let x = PlantState {
            eta: v5(values, vr::ETA_0),
            nu: v5(values, vr::NU_0),
        };
        uuv::vehicle::j_matrix(&x.eta).map_err(|e| format!("eta_0: {e}"))?;
        plant.check_speed(&x.nu).map_err(|e| format!("nu_0: {e}"))?;
        let noise = Noise::new(&Self::noise_config(values)).map_err(|e| e.to_string())?;
        let mut state = PlantFmuState {
            plant: Stepper::new(plant, x),
            noise,
        };
        Self::apply_current(&mut state, values);
        Ok(state)
    }

    fn update_outputs(state: &PlantFmuState, values: &mut Values, time: f64) -> Result<(), String> {
        let force = Self::applied_force(values);
        // Borrow the result in place: moving `Result<PlantOutputs>` costs three 200-byte copies.
        // Only the pitch check can fail here, and the state always passes it.
        let r = state.plant.outputs(time, &force);
        let Ok((out, nu_dot)) = r.as_ref() else {
            return Err(Self::outputs_beyond_the_pitch_bound(state, values, time));
        };
        set_v5(values, vr::ETA, &out.eta);
        set_v5(values, vr::NU, &out.nu);
        set_v5(values, vr::ETA_DOT, &out.eta_dot);
        set_v5(values, vr::ETA_DDOT, &out.eta_ddot);
        set_v5(values, vr::TAU_D, &out.tau_d);
        let m = state.noise.measure(out);
        set_v5(values, vr::ETA_MEAS, &m.eta);
        set_v5(values, vr::ETA_DOT_MEAS, &m.eta_dot);
        set_v5(values, vr::ETA_DDOT_MEAS, &m.eta_ddot);
        let (p, x) = (state.plant.plant(), &state.plant.x);
        values.set_reals_from(vr::V_C, &p.current());
        set_v5(values, vr::NU_DOT, nu_dot);
        values.set_reals_from(vr::PITCH_MARGIN, &p.event_indicators(x));
        // eta_ddot alone depends on tau + tau_ext: an absurd force makes it unreadable and
        // leaves the other outputs readable (the layer refuses non-finite values on a get).
        if out
            .eta_ddot
            .iter()
            .chain(nu_dot.iter())
            .all(|x| x.is_finite())
        {
            Ok(())
        } else {
            Err(applied_force_overflow(&force))
        }
    }
}

impl CoSimulation for UuvPlant {
    /// `Stepper::step` integrates into a local copy and writes the state only on success.
    const STEP_LEAVES_STATE_ON_ERROR: bool = true;

    fn check_step(state: &PlantFmuState, _values: &Values, h: f64) -> StepCheck {
        // Known from h and max_step before anything is computed: an argument error.
        match state.plant.plant().substeps(h) {
            Ok(_) => StepCheck::Accept,
            Err(e) => StepCheck::Reject(e.to_string()),
        }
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
            .step(t, h, &Self::applied_force(values))
            .map_err(|e| StepError::Discard(format!("step from t = {} s: {e}", Num(t))))?;
        state.noise.advance(h);
        // Without the Gauss-Markov part the current stays the one set at initialization.
        if state.noise.current_varies() {
            Self::apply_current(state, values);
        }
        Ok(())
    }
}

fn state_from(x: &[f64]) -> PlantState {
    PlantState {
        eta: Vector5::from_column_slice(&x[..5]),
        nu: Vector5::from_column_slice(&x[5..]),
    }
}

/// Model Exchange: x = (eta, nu), x' = (eta_dot, nu_dot) of eqs. 1-2 (`uuv::plant`), the
/// event indicators `pitch_margin` and `speed_margin` (docs/MODEL.md, "Model Exchange:
/// derivatives, Jacobian, events").
impl ModelExchange for UuvPlant {
    fn continuous_states(state: &PlantFmuState, x: &mut [f64]) {
        x[..5].copy_from_slice(state.plant.x.eta.as_slice());
        x[5..].copy_from_slice(state.plant.x.nu.as_slice());
    }

    fn set_continuous_states(state: &mut PlantFmuState, x: &[f64]) {
        state.plant.x = state_from(x);
    }

    fn derivatives(
        state: &PlantFmuState,
        values: &Values,
        time: f64,
        dx: &mut [f64],
    ) -> Result<(), String> {
        // defined a little beyond the pitch bound, where the host's solver looks for the event
        let f = state
            .plant
            .plant()
            .derivative_up_to_singularity(time, &state.plant.x, &Self::applied_force(values))
            .map_err(|e| e.to_string())?;
        dx[..5].copy_from_slice(f.eta.as_slice());
        dx[5..].copy_from_slice(f.nu.as_slice());
        Ok(())
    }

    fn event_indicators(state: &PlantFmuState, _values: &Values, _time: f64, z: &mut [f64]) {
        z.copy_from_slice(&state.plant.plant().event_indicators(&state.plant.x));
    }

    /// At or beyond a bound (an indicator <= 0): the error a Co-Simulation step that ends
    /// there is discarded with.
    fn termination(state: &PlantFmuState, _values: &Values, _time: f64) -> Option<String> {
        let (p, x) = (state.plant.plant(), &state.plant.x);
        let z = p.event_indicators(x);
        // at or beyond a bound, or a NaN indicator
        let ended = |z: f64| z <= 0.0 || z.is_nan();
        let e = if ended(z[0]) {
            ModelError::PitchSingular {
                theta: x.eta[3],
                limit: PITCH_MAX,
            }
        } else {
            let axis = (0..5).find(|&i| ended(z[1 + i]))?;
            ModelError::SpeedLimit {
                axis,
                value: x.nu[axis],
                limit: p.nu_max[axis],
            }
        };
        Some(e.to_string())
    }

    fn nominals(_values: &Values, nominals: &mut [f64]) {
        let n = Plant::state_nominals();
        nominals[..5].copy_from_slice(n.eta.as_slice());
        nominals[5..].copy_from_slice(n.nu.as_slice());
    }

    fn directional_derivative(
        state: &PlantFmuState,
        values: &Values,
        time: f64,
        dx: &[f64],
        dv: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let force = Self::applied_force(values);
        let dforce = Vector5::from_column_slice(&dv[vr::TAU as usize..][..5])
            + Vector5::from_column_slice(&dv[vr::TAU_EXT as usize..][..5]);
        let dx = state_from(dx);
        let x = &state.plant.x;
        let (_, (dy, d_nu_dot)) = state
            .plant
            .plant()
            .outputs_directional(time, x, &force, &dx, &dforce)
            .map_err(|e| e.to_string())?;
        let mut put = |first: u32, v: &Vector5| {
            out[first as usize..][..5].copy_from_slice(v.as_slice());
        };
        // The measured outputs are the true ones plus a bias and noise that depend on
        // neither the states nor the inputs.
        for (truth, meas, d) in [
            (vr::ETA, vr::ETA_MEAS, &dy.eta),
            (vr::ETA_DOT, vr::ETA_DOT_MEAS, &dy.eta_dot),
            (vr::ETA_DDOT, vr::ETA_DDOT_MEAS, &dy.eta_ddot),
        ] {
            put(truth, d);
            put(meas, d);
        }
        put(vr::NU, &dy.nu);
        put(vr::NU_DOT, &d_nu_dot);
        put(vr::TAU_D, &dy.tau_d);
        out[vr::V_C as usize..][..3].fill(0.0);
        // d|a|/da = sign(a) (the margins are not differentiable at 0; this is the
        // one-sided derivative from above)
        let sign = |a: f64| if a < 0.0 { -1.0 } else { 1.0 };
        out[vr::PITCH_MARGIN as usize] = -sign(x.eta[3]) * dx.eta[3];
        for i in 0..5 {
            out[vr::SPEED_MARGIN as usize + i] = -sign(x.nu[i]) * dx.nu[i];
        }
        Ok(())
    }
}

#[cold]
fn applied_force_overflow(force: &Vector5) -> String {
    let f: Vec<String> = force.iter().map(|&x| Num(x).to_string()).collect();
    format!(
        "a non-finite value appeared in eta_ddot: the applied force tau + tau_ext = [{}] is too \
         large for the vehicle",
        f.join(", ")
    )
}

fmi2_export::export_fmi2!(UuvPlant, model_exchange);
fmi3_export::export_fmi3!(UuvPlant, model_exchange);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_model_description_and_variables_page_are_current() {
        let summary = UuvPlant::description().to_markdown_summary(&[
            ("FMI 2.0", fmi2_export::doc_name),
            ("FMI 3.0", fmi3_export::doc_name),
        ]);
        fmu_core::generated::check_committed(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".."),
            uuv_fmu_vr::plant::ID,
            <UuvPlant as fmi2_export::Fmi2Export>::fmi2_xml().xml(),
            <UuvPlant as fmi3_export::Fmi3Export>::fmi3_xml().xml(),
            &summary,
        )
        .unwrap();
    }

    #[test]
    fn start_values_are_the_library_defaults() {
        let values = UuvPlant::description().start_values();
        assert_eq!(UuvPlant::config(&values), PlantConfig::default());
        assert_eq!(UuvPlant::noise_config(&values), NoiseConfig::default());
    }
}
