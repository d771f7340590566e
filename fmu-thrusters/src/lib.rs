//! # uuv_thrusters: thruster allocation, limits and lag between a controller and the plant
//!
//! A short adapter: the variable table below and a step that calls
//! [`uuv::thrusters::Thrusters`] (docs/MODEL.md, "Thrusters"). Everything FMI is in `fmi2-export`
//! and `fmi3-export`.

use std::cell::Cell;
use std::sync::LazyLock;

use fmu_core::{
    BaseUnit, CoSimulation, IntegerVar, Model, ModelDescription, Num, RealVar, StepCheck,
    StepError, Values,
};
use serde::{Deserialize, Serialize};
use uuv::ModelError;
use uuv::thrusters::{
    Allocation, AllocationMethod, MAX_THRUSTERS, ThrusterConfig, ThrusterLayout, Thrusters,
    WEIGHT_MAX, WEIGHT_MIN,
};
use uuv::{AXIS_LABELS, Vector5, axis_unit};

pub use uuv_fmu_vr::thrusters::{
    ALLOCATION_DIRECT, ALLOCATION_PRIORITIZED, LAYOUT_BLUEROV2_HEAVY, LAYOUT_FIVE, vr,
};

const N: usize = MAX_THRUSTERS;

/// `what, surge/x` etc.: the description of entry `i` of a generalized force.
fn on_axis(what: &str, i: usize) -> String {
    format!("{what}, {}", AXIS_LABELS[i])
}

/// The priority parameters of X, Y, Z, M, N: value references and names.
pub const PRIORITY_VRS: [u32; 5] = [
    vr::PRIORITY_SURGE,
    vr::PRIORITY_SWAY,
    vr::PRIORITY_HEAVE,
    vr::PRIORITY_PITCH,
    vr::PRIORITY_YAW,
];
pub const PRIORITY_NAMES: [&str; 5] = [
    "priority_surge",
    "priority_sway",
    "priority_heave",
    "priority_pitch",
    "priority_yaw",
];

/// `what, thruster k` (1-based).
fn on_thruster(what: &str, i: usize) -> String {
    format!("{what}, thruster {}", i + 1)
}

static DESCRIPTION: LazyLock<ModelDescription> = LazyLock::new(|| {
    let d = ThrusterConfig::default();
    let force = |i| axis_unit(i, "N", "N.m");
    let tau_cmd_vrs: Vec<u32> = (vr::TAU_CMD..vr::TAU_CMD + 5).collect();
    // Scalars rather than an array: FMI 3.0 arrays here are Float64 only.
    let priority = |i: usize| {
        IntegerVar::parameter(
            PRIORITY_NAMES[i],
            PRIORITY_VRS[i],
            &format!(
                "Priority rank of the {} component in prioritized allocation (1 = met first; equal ranks in the order surge, sway, heave, pitch, yaw)",
                AXIS_LABELS[i]
            ),
        )
        .start(i32::from(d.priority[i]))
        .min(1)
        .max(5)
    };
    let per_thruster = |what: &'static str, unit: &'static str, starts: [f64; N]| {
        move |i, n: &str, v| {
            RealVar::parameter(n, v, &on_thruster(what, i))
                .unit(unit)
                .start(starts[i])
                .positive()
        }
    };
    ModelDescription::builder(
        uuv_fmu_vr::thrusters::ID,
        "Thrusters of a 5-DOF UUV (BlueROV2 Heavy by default): allocation of the commanded \
         generalized force with the roll moment at zero, T200 limits with prioritized or direct \
         allocation, failures during a run, dead band, first-order lag and electrical power",
    )
    .model_name(uuv_fmu_vr::thrusters::ID)
    .author("uuv-fmu")
    .version(env!("CARGO_PKG_VERSION"))
    .license("MIT OR Apache-2.0")
    .default_experiment(0.0, 100.0, 0.001)
    .doc_section("Wiring it between a controller and a plant", &[
        "Connect the controller's output `tau[1..5]` to this FMU's input `tau_cmd[1..5]`, and this FMU's output `tau[1..5]` to the plant's input `tau[1..5]`. Index 1..5 is surge/x, sway/y, heave/z, pitch/theta, yaw/psi.",
        "Step the controller first in a Gauss-Seidel master: at each communication point read the controller's `tau`, set it here as `tau_cmd`, read this FMU's `tau` and set it on the plant (and its `tau_alloc` on the controller's `tau_applied`), then step the plant, the controller and this FMU.",
        "The outputs at a communication point except `tau_alloc` are those of the actual thrusts at that point (no direct feedthrough): the command set at t_k is allocated and held over the step, and the thrusts follow it with the first-order lag `tau_lag` (with `tau_lag` = 0 they reach it at t_k + h). So the thrusters add a one-step delay to the loop, as an actuator does in a sampled system.",
    ])
    .doc_section("What happens at a communication step", &[
        "The command [X, Y, Z, M, N] with the roll moment K = 0 is allocated by the weighted pseudo-inverse of the thrust configuration matrix. When that violates a limit (-reverse_max <= thrust <= forward_max), `allocation` decides: 2 (prioritized, the default) meets the components one by one in the order of `priority_surge` .. `priority_yaw` (by default pitch, heave, yaw, surge, sway), each as closely as the limits allow without giving up an earlier one, the roll moment held at 0 (an exact lexicographic program); 1 (direct) scales the whole command down in its direction to the largest fraction the healthy thrusters can produce (Durham 1993). Thrusts below `dead_band` are dropped; each thrust then follows its command with the exact solution of the first-order lag over the step.",
        "`thruster_failed` = k (1..8) makes thruster k produce nothing from `failure_time` on (default 0: from the start). The allocation learns of it `detection_delay` seconds later (default 0); until then it still counts on the dead thruster. `power` is the electrical power of the actual thrusts, P = c |T|^1.5 fitted to Blue Robotics' T200 data at 16 V.",
        "`tau_alloc` is a direct feedthrough of `tau_cmd`: the force the thrusts settle at for this command (the allocation after the limits, the dead band and a failure). Wire it to the controller's `tau_applied` (and set the controller's `tau_applied_wired` = true) so that the FTDSMC's anti-windup acts on what the thrusters really cannot give; set it there before the controller's step.",
    ])
    .doc_section("Which allocation, and what a failure leaves", &[
        "Use `allocation` = 2 (prioritized, the default) and wire `tau_alloc` to the controller's `tau_applied` in a Gauss-Seidel master (a parallel master delivers the `tau_alloc` of the previous command). Then, in the paper scenario through these FMUs, FTDSMC survives every single failed thruster of the BlueROV2 Heavy, failed from the start or failing during the run, and tracks as without a failure (1.2e-4 m late RMS); with direct allocation it capsizes with thruster 3, 5 or 6 failed. Under heavy measurement noise without a failure, leave `tau_applied` unwired: there the wiring costs tracking.",
        "What the thrusters can hold (docs/MODEL.md, \"What the thrusters can hold\", of the source repository, for the default T200 limits): every single failure of the BlueROV2 Heavy leaves the paper scenario's demand attainable (at least 9.6 N.m of pitch moment either way against 6.3 N.m needed). With `layout` = 2 (five thrusters) every failure makes the demand unattainable, and a failed vertical thruster also leaves pitch and heave coupled: no controller can then hold both, and the vehicle keeps upright at the cost of depth.",
    ])
    .doc_section("Known limits", &[
        "- With direct allocation, a saturating command shrinks in every component, pitch included: with FTDSMC in the paper scenario a failed thruster 3, 5 or 6 capsizes the vehicle. Use prioritized allocation (the default) and wire `tau_alloc` to the controller's `tau_applied`: then FTDSMC survives every single failure of the BlueROV2 Heavy (docs/MODEL.md, \"What the thrusters can hold\", of the source repository).",
        "- Thrust is a first-order lag of the command; there is no propeller speed state, no thruster-hull interaction and no dependence on the vehicle's speed.",
        "- The roll moment is commanded to zero; roll itself is not modelled by the plant.",
    ])
    .doc_section("Source and licence", &[
        "The layout, the T200 data and the allocation method and their sources: docs/MODEL.md, \"Thrusters\", of the source repository. Not part of the FTDSMC paper, whose tau is a generalized force.",
        uuv::PAPER,
        "Licence: MIT OR Apache-2.0 (the uuv-fmu developers).",
    ])
    .unit("W", BaseUnit { kg: 1, m: 2, s: -3, a: 0, k: 0, mol: 0, cd: 0, rad: 0, factor: 1.0 })
    .real_vector::<5>("tau_cmd", vr::TAU_CMD, |i, n: &str, v| {
        RealVar::input(n, v, &on_axis("Commanded body-frame force/moment (the controller's tau)", i))
            .unit(force(i))
            .start(0.0)
    })
    .real_vector::<5>("tau", vr::TAU, |i, n: &str, v| {
        RealVar::output(n, v, &on_axis("Body-frame force/moment of the actual thrusts (the plant's tau)", i))
            .unit(force(i))
            .depends_on(&[])
    })
    .real_vector::<8>("thrust", vr::THRUST, |i, n: &str, v| {
        RealVar::output(n, v, &on_thruster("Actual thrust along the thruster's forward direction (0 for failed and unused thrusters)", i))
            .unit("N")
            .depends_on(&[])
    })
    .real(RealVar::output("power", vr::POWER, "Electrical power of the actual thrusts").unit("W").depends_on(&[]))
    .real(RealVar::output("alpha", vr::ALPHA, "Fraction of the last command the limits allowed in its direction (1: produced in full)").depends_on(&[]))
    .real(RealVar::output("roll_moment", vr::ROLL_MOMENT, "Roll moment of the actual thrusts (commanded 0; nonzero only through the dead band)").unit("N.m").depends_on(&[]))
    .real_vector::<8>("forward_max", vr::FORWARD_MAX, per_thruster("Largest forward thrust", "N", d.forward_max))
    .real_vector::<8>("reverse_max", vr::REVERSE_MAX, per_thruster("Largest reverse thrust (a magnitude)", "N", d.reverse_max))
    .real_vector::<8>("weights", vr::WEIGHTS, |i, n: &str, v| {
        RealVar::parameter(n, v, &on_thruster("Allocation weight (the pseudo-inverse minimizes sum w_k u_k^2)", i))
            .start(d.weights[i])
            .min(WEIGHT_MIN)
            .max(WEIGHT_MAX)
    })
    .real(RealVar::parameter("dead_band", vr::DEAD_BAND, "Allocated thrusts below this magnitude are not applied").unit("N").start(d.dead_band).min(0.0))
    .real(RealVar::parameter("tau_lag", vr::TAU_LAG, "Time constant of the first-order thrust lag (0: none)").unit("s").start(d.tau_lag).min(0.0))
    .real(RealVar::parameter("power_forward", vr::POWER_FORWARD, "Power coefficient c in P = c |T|^1.5, forward thrust [W/N^1.5]").start(d.power_forward).min(0.0))
    .real(RealVar::parameter("power_reverse", vr::POWER_REVERSE, "Power coefficient c in P = c |T|^1.5, reverse thrust [W/N^1.5]").start(d.power_reverse).min(0.0))
    .real(RealVar::parameter("failure_time", vr::FAILURE_TIME, "When the failed thruster stops producing thrust (at or before the start: from the start)").unit("s").start(d.failure_time))
    .real(RealVar::parameter("detection_delay", vr::DETECTION_DELAY, "How long after failure_time the allocation learns of the failure (until then it still counts on the failed thruster)").unit("s").start(d.detection_delay).min(0.0))
    .real_vector::<5>("tau_alloc", vr::TAU_ALLOC, |i, n: &str, v| {
        RealVar::output(n, v, &on_axis("Body-frame force/moment the thrusts settle at for the command tau_cmd held (the allocation after limits, dead band and failures: what the actuators can give; wire to the controller's tau_applied)", i))
            .unit(force(i))
            .depends_on(&tau_cmd_vrs)
    })
    .integer(IntegerVar::parameter("layout", vr::LAYOUT, "Thruster layout: 1 = BlueROV2 Heavy (8 thrusters), 2 = five thrusters, one per controlled DOF").start(LAYOUT_BLUEROV2_HEAVY).min(1).max(2))
    .integer(IntegerVar::parameter("thruster_failed", vr::THRUSTER_FAILED, "The failed thruster (1..8; it produces nothing from failure_time on), 0 = none").start(0).min(0).max(8))
    .integer(IntegerVar::parameter("allocation", vr::ALLOCATION, "Where the limits bind: 1 = direct (the command scaled down in its direction), 2 = prioritized (the components met in the order of priority)").start(ALLOCATION_PRIORITIZED).min(1).max(2))
    .integer(priority(0))
    .integer(priority(1))
    .integer(priority(2))
    .integer(priority(3))
    .integer(priority(4))
    .build()
});

/// The model state the FMU carries between steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ThrustersFmuState {
    pub thrusters: Thrusters,
    /// alpha of the last allocation (1 before the first step).
    pub alpha: f64,
    /// The command that the outputs' `tau_alloc` allocated, for the step from the same point
    /// with the same `tau_cmd` to reuse (a masters sets the command, reads the outputs, then
    /// steps). A memo of a pure function: not part of the FMU state's content.
    #[serde(skip)]
    allocated: Cell<Option<Allocated>>,
}

/// [`Thrusters::command`] of `tau_cmd` (its bits) at `t`.
#[derive(Debug, Clone, Copy)]
struct Allocated {
    tau_cmd: [u64; 5],
    t: f64,
    command: Allocation,
}

fn bits(x: &Vector5) -> [u64; 5] {
    std::array::from_fn(|i| x[i].to_bits())
}

/// The thruster FMU.
pub struct UuvThrusters;

impl UuvThrusters {
    fn config(values: &Values) -> Result<ThrusterConfig, String> {
        let layout = match values.integer(vr::LAYOUT) {
            LAYOUT_BLUEROV2_HEAVY => ThrusterLayout::BlueRov2Heavy,
            LAYOUT_FIVE => ThrusterLayout::FiveThrusters,
            other => {
                return Err(format!(
                    "layout = {other}: expected 1 (BlueROV2 Heavy) or 2 (five)"
                ));
            }
        };
        let mut failed = [false; N];
        match values.integer(vr::THRUSTER_FAILED) {
            0 => {}
            k if (1..=layout.count() as i32).contains(&k) => failed[k as usize - 1] = true,
            k => {
                return Err(format!(
                    "thruster_failed = {k}: this layout has thrusters 1..{} (0 = none)",
                    layout.count()
                ));
            }
        }
        let allocation = match values.integer(vr::ALLOCATION) {
            ALLOCATION_DIRECT => AllocationMethod::Direct,
            ALLOCATION_PRIORITIZED => AllocationMethod::Prioritized,
            other => {
                return Err(format!(
                    "allocation = {other}: expected 1 (direct) or 2 (prioritized)"
                ));
            }
        };
        let mut priority = [0u8; 5];
        for (i, p) in priority.iter_mut().enumerate() {
            let rank = values.integer(PRIORITY_VRS[i]);
            *p = u8::try_from(rank)
                .ok()
                .filter(|r| (1..=5).contains(r))
                .ok_or_else(|| format!("{} = {rank}: expected 1..5", PRIORITY_NAMES[i]))?;
        }
        Ok(ThrusterConfig {
            layout,
            forward_max: values.reals::<N>(vr::FORWARD_MAX),
            reverse_max: values.reals::<N>(vr::REVERSE_MAX),
            weights: values.reals::<N>(vr::WEIGHTS),
            failed,
            failure_time: values.real(vr::FAILURE_TIME),
            detection_delay: values.real(vr::DETECTION_DELAY),
            allocation,
            priority,
            dead_band: values.real(vr::DEAD_BAND),
            tau_lag: values.real(vr::TAU_LAG),
            power_forward: values.real(vr::POWER_FORWARD),
            power_reverse: values.real(vr::POWER_REVERSE),
        })
    }
}

impl Model for UuvThrusters {
    type State = ThrustersFmuState;

    fn description() -> &'static ModelDescription {
        &DESCRIPTION
    }

    fn initialize(values: &Values, _start_time: f64) -> Result<ThrustersFmuState, String> {
        let thrusters = Thrusters::new(Self::config(values)?).map_err(|e| e.to_string())?;
        Ok(ThrustersFmuState {
            thrusters,
            alpha: 1.0,
            allocated: Cell::new(None),
        })
    }

    fn update_outputs(
        st: &ThrustersFmuState,
        values: &mut Values,
        time: f64,
    ) -> Result<(), String> {
        let out = st.thrusters.outputs(st.alpha);
        values.set_reals_from(vr::TAU, out.tau.as_slice());
        values.set_reals_from(vr::THRUST, &out.thrust);
        values.set_real(vr::POWER, out.power);
        values.set_real(vr::ALPHA, out.alpha);
        values.set_real(vr::ROLL_MOMENT, out.roll);
        // tau_alloc: a direct feedthrough of tau_cmd, the allocation the next step will hold.
        let tau_cmd = Vector5::from(values.reals::<5>(vr::TAU_CMD));
        match st.thrusters.command(&tau_cmd, time) {
            Ok(command) => {
                values.set_reals_from(vr::TAU_ALLOC, command.tau.as_slice());
                st.allocated.set(Some(Allocated {
                    tau_cmd: bits(&tau_cmd),
                    t: time,
                    command,
                }));
                Ok(())
            }
            Err(e) => {
                values.set_reals_from(vr::TAU_ALLOC, &[f64::NAN; 5]);
                Err(e.to_string())
            }
        }
    }
}

impl CoSimulation for UuvThrusters {
    /// `Thrusters::step` checks its inputs before it writes the thrusts.
    const STEP_LEAVES_STATE_ON_ERROR: bool = true;

    fn check_step(_st: &ThrustersFmuState, _values: &Values, _h: f64) -> StepCheck {
        StepCheck::Accept
    }

    fn do_step(
        st: &mut ThrustersFmuState,
        values: &Values,
        t: f64,
        h: f64,
    ) -> Result<(), StepError> {
        let tau_cmd = Vector5::from(values.reals::<5>(vr::TAU_CMD));
        let error = |e: ModelError| StepError::Error(format!("step from t = {} s: {e}", Num(t)));
        let command = match st.allocated.take() {
            Some(m) if m.t == t && m.tau_cmd == bits(&tau_cmd) => m.command,
            _ => st.thrusters.command(&tau_cmd, t).map_err(error)?,
        };
        let out = st.thrusters.advance(&command, t, h).map_err(error)?;
        st.alpha = out.alpha;
        Ok(())
    }
}

fmi2_export::export_fmi2!(UuvThrusters);
fmi3_export::export_fmi3!(UuvThrusters);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_model_description_and_variables_page_are_current() {
        let summary = UuvThrusters::description().to_markdown_summary(&[
            ("FMI 2.0", fmi2_export::doc_name),
            ("FMI 3.0", fmi3_export::doc_name),
        ]);
        fmu_core::generated::check_committed(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".."),
            uuv_fmu_vr::thrusters::ID,
            <UuvThrusters as fmi2_export::Fmi2Export>::fmi2_xml().xml(),
            <UuvThrusters as fmi3_export::Fmi3Export>::fmi3_xml().xml(),
            &summary,
        )
        .unwrap();
    }

    #[test]
    fn start_values_are_the_library_defaults() {
        let values = UuvThrusters::description().start_values();
        assert_eq!(
            UuvThrusters::config(&values).unwrap(),
            ThrusterConfig::default()
        );
    }

    #[test]
    fn a_failed_thruster_outside_the_layout_is_refused_naming_the_parameter() {
        let mut values = UuvThrusters::description().start_values();
        values.set_integer(vr::LAYOUT, LAYOUT_FIVE);
        values.set_integer(vr::THRUSTER_FAILED, 7);
        let e = UuvThrusters::config(&values).unwrap_err();
        assert!(
            e.contains("thruster_failed = 7") && e.contains("1..5"),
            "{e}"
        );
    }
}
