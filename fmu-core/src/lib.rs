//! # fmu-core: the version-neutral core of the FMI export layer
//!
//! An FMU crate supplies a variable table (a [`ModelDescription`]) and a model (an
//! implementation of [`Model`]); nothing in it names an FMI version. The front ends
//! (`fmi2-export` for FMI 2.0, `fmi3-export` for FMI 3.0) own the `extern "C"` functions and the XML
//! writers, and drive an [`Instance`] of this crate, which holds everything the two versions
//! share:
//!
//! * **Variables and their checks** (`description`, `values`, `run`): the table, its
//!   validation, the per-type value storage (value references dense per type from 0), the
//!   settability and min/max checks of every set (with O(1) fast paths for runs of
//!   consecutive value references), the lazy refresh of outputs and the "never hand out
//!   NaN" rule of every get.
//! * **The state machine's semantics** (`machine`, `instance`): the states, what each call
//!   does to them, the communication-point rule of a step, transactional steps, warnings,
//!   discards and errors. *Which* function may be called in which state is each front
//!   end's table (the two standards' tables differ).
//! * **Logging**: categories, debug switches, the always-logged statuses; the host callback
//!   is behind [`HostLog`], implemented by each front end.
//! * **FMU state** (`state_blob`): the snapshot ([`Dynamic`]) and its versioned, checksummed
//!   serialized form, tagged with the front end's magic bytes and token (GUID or
//!   instantiation token), so a blob of the other FMI version or the other FMU is refused.
//! * **The model description as data**: each front end renders its own XML from it; the
//!   documentation page and the tables of docs/VARIABLES.md are rendered here (`docs`).
//!
//! This crate contains no `unsafe` code.
//!
//! ## Writing an FMU crate
//!
//! ```no_run
//! use fmu_core::{CoSimulation, Model, ModelDescription, RealVar, StepError, Values};
//! use std::sync::LazyLock;
//!
//! // value references, dense per type from 0
//! const U: u32 = 0; const Y: u32 = 1; const T: u32 = 2;
//!
//! static DESC: LazyLock<ModelDescription> = LazyLock::new(|| {
//!     ModelDescription::builder("lag", "first-order lag")
//!         .author("me").version("1.0")
//!         .real(RealVar::input("u", U, "input").unit("N").start(0.0))
//!         .real(RealVar::output("y", Y, "lagged input").unit("N").depends_on(&[]))
//!         .real(RealVar::parameter("T", T, "time constant").unit("s").start(1.0).positive())
//!         .default_experiment(0.0, 10.0, 0.01)
//!         .build() // panics with a clear message if the table is wrong
//! });
//!
//! pub struct Lag;
//! impl Model for Lag {
//!     type State = f64; // plain data
//!     fn description() -> &'static ModelDescription { &DESC }
//!     fn initialize(v: &Values, _t0: f64) -> Result<f64, String> { Ok(v.real(U)) }
//!     fn update_outputs(x: &f64, v: &mut Values, _t: f64) -> Result<(), String> {
//!         v.set_real(Y, *x);
//!         Ok(())
//!     }
//! }
//! impl CoSimulation for Lag {
//!     fn do_step(x: &mut f64, v: &Values, _t: f64, h: f64) -> Result<(), StepError> {
//!         *x += h / v.real(T) * (v.real(U) - *x);
//!         Ok(())
//!     }
//! }
//! // then, once per FMI version the cdylib exports:
//! //     fmi2_export::export_fmi2!(Lag);
//! //     fmi3_export::export_fmi3!(Lag);
//! ```

mod description;
pub use description::xml_common;
pub mod generated;
mod instance;
mod machine;
mod num;
mod run;
pub mod state_blob;
pub mod units;
mod values;

pub use description::{
    Array, BooleanVar, Causality, DefaultExperiment, DocName, IntegerVar, Kind, ModelDescription,
    ModelDescriptionBuilder, RealVar, STANDARD_LOG_CATEGORIES, StringVar, VarType, Variable,
    fmt_f64,
};
pub use instance::{
    Api, Dynamic, EventInfo, Failure, FmiBool, HostLog, Instance, LogCategory,
    PANIC_ON_STEP_INSTANCE_NAME, Res, err,
};
pub use machine::MachineState;
pub use num::Num;
pub use state_blob::{FMI2_MAGIC, FMI3_MAGIC, STATE_FORMAT_VERSION, StateMagic};
pub use units::BaseUnit;
pub use values::Values;

/// The status of a call, with the numeric values that FMI 2.0 (`fmi2Status`) and FMI 3.0
/// (`fmi3Status`) both give it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u8)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Which FMI interface an instance was instantiated for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    /// "Co-Simulation" or "Model Exchange".
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}

/// What every exported model has, whatever the interface: its variable table, its
/// initialization and its outputs. A model implements [`CoSimulation`], and also
/// [`ModelExchange`] if it is a continuous system that a host may integrate itself.
pub trait Model: Sized + 'static {
    /// Internal (non-variable) state captured by an FMU-state snapshot: plain data.
    type State: Clone + serde::Serialize + serde::de::DeserializeOwned + Send + 'static;
    /// The static interface (built once, e.g. in a `std::sync::LazyLock` in the FMU crate).
    fn description() -> &'static ModelDescription;
    /// Build the internal state from the current parameter and input values at `start_time`.
    /// Called when initialization mode is left, and lazily in initialization mode when an
    /// output is read (so outputs are right there). Cross-variable checks go here
    /// (`Err` => an error status + log; the instance goes to its error state, from which a reset
    /// or the restore of an FMU state brings it back).
    fn initialize(values: &Values, start_time: f64) -> Result<Self::State, String>;
    /// What the configuration in `values` cannot mean under `interface` (a quantity defined
    /// per communication step has no Model Exchange meaning, say): `Err` refuses
    /// initialization with that message. Called before [`Self::initialize`].
    fn check_interface(_values: &Values, _interface: Interface) -> Result<(), String> {
        Ok(())
    }
    /// Write every output into `values` from the state and the current inputs at `time`
    /// (direct feedthrough). Called lazily when an output is read after an input changed, a
    /// step, a change of time or continuous states, or a state restore. Must not allocate on
    /// success.
    ///
    /// `Err(reason)` means that some outputs could not be computed: the model must have
    /// written NaN (or whatever non-finite value it got) into each of them and valid values
    /// into the others. Outputs that do not depend on the offending input stay readable; a get
    /// of a non-finite output is refused with an error naming it and giving `reason`.
    fn update_outputs(state: &Self::State, values: &mut Values, time: f64) -> Result<(), String>;
    /// Warnings about the configuration that [`Self::initialize`] accepted (a tuning known to
    /// fail, say): each is logged as a warning when initialization mode is left, which then
    /// returns a warning status.
    fn init_warnings(_state: &Self::State) -> Vec<String> {
        Vec::new()
    }
}

/// A model exported as Co-Simulation: it advances itself over a communication step.
pub trait CoSimulation: Model {
    /// Checks the arguments of a step before anything is computed (called after the core's
    /// own checks of `t` and `h`, with the committed state). [`StepCheck::Reject`] is an
    /// argument error: an error status, no value changes (the instance goes to its error
    /// state; a master that restores an FMU state taken before can retry with another `h`).
    /// [`StepCheck::Warn`] lets the step run and makes it return a warning (logged when it
    /// differs from the last one logged). Must not allocate when it accepts.
    fn check_step(_state: &Self::State, _values: &Values, _h: f64) -> StepCheck {
        StepCheck::Accept
    }
    /// Advance the internal state over `[t, t + h]` with the inputs held. Must not allocate.
    /// On `Err` the core discards the changes: it backs the state up before the step and
    /// restores it on failure (unless [`Self::STEP_LEAVES_STATE_ON_ERROR`] is `true`).
    fn do_step(state: &mut Self::State, values: &Values, t: f64, h: f64) -> Result<(), StepError>;
    /// `true` promises that [`Self::do_step`] is itself transactional: when it returns `Err`,
    /// `state` is exactly what it was before the call. The core then steps the state in place
    /// without the per-step backup copy. Debug builds still take the backup and check the
    /// promise on every failed step (a broken promise panics, i.e. a fatal status); release
    /// builds trust it. Default `false`: one backup copy per step, always correct.
    const STEP_LEAVES_STATE_ON_ERROR: bool = false;
}

/// A model exported as Model Exchange too: a continuous system x' = f(t, x, u) with state
/// events, integrated by the host. The continuous states and their order are declared in
/// the description ([`RealVar::derivative_of`], `ModelDescriptionBuilder::model_exchange`);
/// slices here have exactly that many elements (the core checks the host's counts). None of
/// these may allocate.
pub trait ModelExchange: Model {
    /// The continuous states x, in the declared order.
    fn continuous_states(state: &Self::State, x: &mut [f64]);
    /// Take x as the continuous states (all finite: the core checks).
    fn set_continuous_states(state: &mut Self::State, x: &[f64]);
    /// x' = f(t, x, u) at `time`. `Err(reason)`: the model is not defined at this point (a
    /// state outside its domain): a discard, the host's solver retries with a smaller step.
    fn derivatives(
        state: &Self::State,
        values: &Values,
        time: f64,
        dx: &mut [f64],
    ) -> Result<(), String>;
    /// The event indicators z, one per variable the description declares one
    /// ([`RealVar::event_indicator`], the values `update_outputs` writes there): a state
    /// event where one changes sign.
    fn event_indicators(state: &Self::State, values: &Values, time: f64, z: &mut [f64]);
    /// Why the state can no longer be simulated (an indicator at or beyond its bound), with
    /// the message a Co-Simulation step would give; `None` while valid. The event update and
    /// completed integrator steps end the simulation (`terminateSimulation`) with it.
    fn termination(state: &Self::State, values: &Values, time: f64) -> Option<String>;
    /// Nominal magnitudes of the continuous states (from the parameters alone: the host may
    /// ask before initialization).
    fn nominals(values: &Values, nominals: &mut [f64]);
    /// Exact directional derivatives: with seeds `dx` of the continuous states and `dv` of
    /// the Real inputs (indexed by Real value reference; other entries 0), writes into `out`
    /// (indexed by Real value reference) the directional derivative of every Real output,
    /// derivatives included. `Err`: not defined at this point (as [`Self::derivatives`]).
    fn directional_derivative(
        state: &Self::State,
        values: &Values,
        time: f64,
        dx: &[f64],
        dv: &[f64],
        out: &mut [f64],
    ) -> Result<(), String>;
}

/// What [`Model::check_step`] says of a step's arguments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StepCheck {
    /// Take the step.
    Accept,
    /// Take the step and return a warning with this message.
    Warn(String),
    /// Refuse it with an error and this message; nothing changes.
    Reject(String),
}

/// Why a step failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StepError {
    /// The model cannot represent the state (e.g. pitch at ±90°): a discard; the instance
    /// keeps its last good state and outputs.
    Discard(String),
    /// Anything else: an error status, the instance goes to the Error state.
    Error(String),
}
