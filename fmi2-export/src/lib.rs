//! # fmi2-export: the FMI 2.0 front end (Co-Simulation, and Model Exchange for continuous models)
//!
//! This crate owns every `extern "C"` fmi2* function of an FMU and its FMI 2.0
//! modelDescription.xml ([`ModelXml`]); everything else (variables and their checks, the state
//! machines' semantics, logging, FMU state) is the version-neutral `fmu_core`. An FMU crate
//! implements [`fmu_core::Model`] and [`fmu_core::CoSimulation`] and calls [`export_fmi2!`]
//! once (see the `fmu_core` docs); a continuous model that also implements
//! [`fmu_core::ModelExchange`] calls `export_fmi2!(T, model_exchange)`;
//! no `unsafe` is needed in the FMU crate. Its build.rs hides the symbols of static libraries
//! (any `#[no_mangle]` function of a dependency, or a C library's), so that
//! `nm -D --defined-only` shows only fmi* functions:
//! `println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");`
//!
//! The FMI 2.0 C types are this crate's own declarations ([`sys`], transcribed from the
//! standard headers), so building an FMU needs only the Rust toolchain: no C header parser, no
//! libclang. `tests/sys.rs` checks them against a bindgen translation of the headers.
//!
//! The modelDescription.xml is [`ModelXml::xml`] (write it from a small binary of the FMU
//! crate with [`write_fmu_files`]); its GUID ([`ModelXml::guid`]) is a UUID v5 of the XML
//! content and `fmi2Instantiate` compares the host's GUID with it, so the binary and the XML
//! can never disagree silently.
//!
//! ## Model Exchange (FMI 2.0 chapter 3)
//!
//! * `fmi2Instantiate` with `fmuType` fmi2ModelExchange gives a Model Exchange instance of a
//!   model exported with `model_exchange` (a Co-Simulation-only FMU refuses it with a message).
//!   `fmi2ExitInitializationMode` goes to EventMode; `fmi2NewDiscreteStates` (no discrete
//!   states, no time events: `newDiscreteStatesNeeded` false, `nextEventTimeDefined` false),
//!   `fmi2EnterContinuousTimeMode`, `fmi2SetTime`, `fmi2SetContinuousStates`,
//!   `fmi2GetDerivatives`, `fmi2GetEventIndicators`, `fmi2GetContinuousStates`,
//!   `fmi2GetNominalsOfContinuousStates`, `fmi2CompletedIntegratorStep` (never asks for an
//!   event), `fmi2EnterEventMode`, each in the states of the Model Exchange table (section
//!   3.2.3), which is one table with Co-Simulation's (`machine::allowed::TABLE`).
//! * The counts (`nx`, `ni`) must be the model's, states finite, arrays non-NULL: otherwise
//!   `fmi2Error` naming the call and the number. A Model Exchange function on a Co-Simulation
//!   instance (or a Co-Simulation one, such as `fmi2GetStatus`, on a Model Exchange instance)
//!   is `fmi2Error` saying so.
//! * Where the model is not defined (the plant beyond its pitch domain) `fmi2GetDerivatives`
//!   returns `fmi2Discard` and leaves the host's array untouched: the solver retries with a
//!   smaller step (section 2.1.3). An event indicator reaching its bound makes the event
//!   update (and a completed integrator step) return `fmi2Warning` with `terminateSimulation`
//!   and the message a Co-Simulation step gives there.
//! * `fmi2GetDirectionalDerivative` (`providesDirectionalDerivative="true"`, both interfaces)
//!   is exact, from the model's own equations: unknowns are Real outputs (the derivatives
//!   among them), knowns Real inputs and, under Model Exchange, continuous states.
//! * FMU state, reset, logging and the error rule below are the same as for Co-Simulation; a
//!   state of a Co-Simulation instance is refused by a Model Exchange one and the other way
//!   round.
//!
//! ## Behaviour (FMI 2.0 CS)
//!
//! * **State machine** (section 4.2.4): Instantiated, InitializationMode, StepComplete,
//!   StepFailed, StepCanceled (never entered), Terminated, Error, Fatal (StepInProgress is
//!   never entered either: no step is ever asynchronous). Which function is allowed in which
//!   state is one table, `machine::allowed::TABLE`, unit-tested against a transcription of
//!   the standard's table; every exported function takes its mask from it. A call in a state
//!   the standard does not allow logs `"fmi2XXX: illegal call sequence (state ...)"` and
//!   returns `fmi2Error`. Two deliberate extensions: `fmi2FreeInstance` and
//!   `fmi2FreeFMUstate` are accepted in every state, Fatal included (releasing memory is
//!   always safe, and a host cleaning up after `fmi2Fatal` must not leak).
//! * **What an error does to the instance** (section 2.1.3: after `fmi2Error` "the
//!   simulation cannot be continued"; the state machine of section 4.2.4). Every call on an
//!   instance that returns `fmi2Error` moves it to the state Error, whatever the cause: an
//!   argument error (NULL pointers, unknown vrs, a constant, output or fixed parameter set,
//!   NaN/inf, min/max, bad step arguments, a foreign FMU state, an unknown log category), an
//!   illegal call sequence, a failed `fmi2ExitInitializationMode` (the model's `initialize`
//!   refuses the parameters) or a model error in `fmi2DoStep` (`StepError::Error`). One rule
//!   in the guarded call every function goes through (`fmu_ffi::with_instance`, with the
//!   state `fmu_core::Api::after_error`). In Error only the gets, the FMU-state functions,
//!   `fmi2Reset`, `fmi2FreeInstance` and `fmi2SetDebugLogging` are allowed (the table); a
//!   call there that fails leaves it in Error. An argument error still changes no value: the
//!   values, the time and the model state stay what they were, only the machine state
//!   changes. A host recovers with `fmi2Reset` (back to Instantiated with the start values)
//!   or `fmi2SetFMUstate` of a state taken before (which restores that state's machine state
//!   too), or frees the instance. Besides:
//!   - a *discard* (`StepError::Discard`, e.g. the plant at pitch ±90°): StepFailed with
//!     `fmi2Terminated` = true and `fmi2LastSuccessfulTime` = the last good time; state and
//!     outputs stay at the last good step (gets, status, `fmi2Terminate`, FMU state, reset);
//!     a warning changes no state either;
//!   - a panic: Fatal (then only `fmi2FreeInstance` and `fmi2FreeFMUstate`); an error in
//!     Fatal leaves it Fatal.
//! * **Outputs before initialization**: an output has no start value (`initial="calculated"`);
//!   a get of one while the outputs were never computed (in Error after an error before
//!   initialization) is `fmi2Error` "output `x` (vr n) has no start value before
//!   initialization".
//! * **Checks** (each `fmi2Error` + a log message naming the call and the variable; arrays
//!   are checked completely before anything is written): NULL arrays with `nvr > 0`,
//!   unknown value references (value references are per type: an Integer vr passed to
//!   `fmi2GetReal` is simply an unknown Real vr), setting an output, setting a constant
//!   (`RealVar::constant` etc.: `causality="local" variability="constant"`), setting a
//!   parameter after initialization, NaN/inf, values outside min/max (inclusive), `positive()`
//!   violations. `fmi2Boolean`: any non-zero value is true.
//! * **Time**: `fmi2EnterInitializationMode` requires a prior `fmi2SetupExperiment` (as
//!   the standard's calling sequence does; after `fmi2Reset` too). `fmi2DoStep` requires
//!   `h > 0` finite, a step that advances time (`t + h > t` in double precision),
//!   `currentCommunicationPoint` equal to the instance time up to the rounding of a master's
//!   time arithmetic (`16 eps max(|time|, |t0|)`, and less than half the last step, so a
//!   repeated or earlier point is refused at any scale; `instance::point_slack`), and not
//!   stepping past a defined stopTime. The model's [`fmu_core::Model::check_step`] then refuses
//!   (argument error) or warns about `h`. On success the instance time is `t + h`.
//! * **Lazy outputs**: a set of an input/parameter, a step or a state restore marks the
//!   outputs dirty; the next get of an output recomputes them once (in initialization mode
//!   through `initialize` into a scratch state that is not committed). Gets of inputs and
//!   parameters return the stored value. A get never hands out NaN/inf: a non-finite value
//!   among those requested is fmi2Error naming the output and the model's reason, while the
//!   outputs that could be computed stay readable (see [`fmu_core::Model::update_outputs`]).
//! * **Warnings**: [`fmu_core::Model::init_warnings`] at `fmi2ExitInitializationMode` and
//!   [`fmu_core::Model::check_step`] warnings are logged with `fmi2Warning` (category
//!   `logStatusWarning`, always on) and make the call return `fmi2Warning`.
//! * **Fast paths**: a `fmi2SetReal` / `fmi2GetReal` whose value references form one run
//!   of consecutive vrs (hosts pass vectors in order) is checked with prefix counts (is an
//!   output in it, is every vr settable in this state, has any a bound beyond finiteness)
//!   and with block-wise checks and inline copies of 4 values at a time; any other list is
//!   checked value by value. Both give the same results and the same errors.
//! * **Steps are transactional**: a failed step leaves the model state as it was before
//!   it (the layer steps the state in place after backing it up, and restores the backup on
//!   failure; a model whose `do_step` is itself transactional can declare
//!   `fmu_core::Model::STEP_LEAVES_STATE_ON_ERROR` and skip the copy). The success paths of `fmi2SetReal`, `fmi2GetReal` and `fmi2DoStep` do
//!   not allocate when logging is off (tested with a counting allocator).
//! * **Logging**: categories `logEvents`, `logStatusWarning`, `logStatusDiscard`,
//!   `logStatusError`, `logStatusFatal`, `logAll` plus the model's. Errors, discards and
//!   fatals are always logged; debug messages (`logEvents`) only when enabled. The host
//!   logger is called with the format `"%s"` and the message as its argument.
//! * **FMU state**: get/set/free/serialize/deserialize. A state is plain data: machine
//!   state, start/stop/current time, every variable value, the model's `State`, the status
//!   flags; restoring it and stepping on is bit-identical to never having left. The
//!   serialized form (format version [`STATE_FORMAT_VERSION`] = 3) is
//!   `b"FMI2CSst" | version u32 LE | GUID length u32 LE | GUID | payload length u64 LE |
//!   postcard payload | FNV-1a 64 of all preceding bytes (u64 LE)`; deserialization rejects
//!   truncated blobs, wrong magic, other versions, other GUIDs (another FMU's state),
//!   trailing bytes, any corrupted byte (checksum) and payloads whose value counts do not
//!   match the model, each with `fmi2Error` and a message, leaving `*FMUstate` untouched.
//! * **Test hook**: with the cargo feature `test-hooks` (of fmu-core; never in the FMUs users
//!   get), an instance named [`PANIC_ON_STEP_INSTANCE_NAME`] (`__fmi2cs_panic_on_step__`)
//!   panics inside `fmi2DoStep`, so tests can prove that a panic comes back as `fmi2Fatal`
//!   instead of unwinding into the host.

pub mod abi;
mod machine;
mod resource;
pub mod sys;
mod xml;

pub use fmu_core;
pub use fmu_core::state_blob::FMI2_MAGIC as STATE_MAGIC;
pub use fmu_core::{STATE_FORMAT_VERSION, Status};
pub use resource::parse_resource_location;
pub use xml::ModelXml;

/// The test hook's instance name (see the crate docs).
pub const PANIC_ON_STEP_INSTANCE_NAME: &str = fmu_core::PANIC_ON_STEP_INSTANCE_NAME;

/// A model exported through this front end: [`export_fmi2!`] implements it, caching the
/// rendered model description.
pub trait Fmi2Export: fmu_core::CoSimulation {
    /// The FMI 2.0 model description and GUID of this model (rendered once).
    fn fmi2_xml() -> &'static ModelXml;
}

/// How docs/VARIABLES.md names a variable under FMI 2.0 (a [`fmu_core::DocName`]):
/// `` `tau[1..5]` Real, vr 0..4 ``.
pub fn doc_name(t: fmu_core::VarType, vr: u32, n: u32, base: &str) -> String {
    if n == 1 {
        format!("`{base}` {}, vr {vr}", t.as_str())
    } else {
        format!("`{base}[1..{n}]` {}, vr {vr}..{}", t.as_str(), vr + n - 1)
    }
}

/// Writes the FMI 2.0 `modelDescription.xml` and `documentation/index.html` of `M` into
/// `dir` (the FMU crate's describe binary calls it; `scripts/build-fmus` packs them).
pub fn write_fmu_files<M: Fmi2Export>(dir: &std::path::Path) -> std::io::Result<()> {
    let x = M::fmi2_xml();
    let html = M::description().to_html("FMI 2.0", "GUID", x.guid(), None);
    fmu_core::generated::write_fmu_files(x.xml(), &html, dir)
}

/// Expands to the 34 FMI 2.0 Co-Simulation functions for model type `$model`, each a
/// `#[unsafe(no_mangle)] pub unsafe extern "C" fn` forwarding to [`abi`], plus a
/// compile-time check of every signature against the standard's function types ([`sys`]).
/// `export_fmi2!(T, model_exchange)`, for a `T` that implements
/// [`fmu_core::ModelExchange`] and whose description declares `model_exchange()`, adds the 10
/// Model Exchange functions and the directional derivative of [`abi::exchange`]: one
/// library serves `fmuType` fmi2ModelExchange and fmi2CoSimulation.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__fmi2_common!($model);
        $crate::__fmi2_directional!($crate::abi::get_directional_derivative::<$model>);
    };
    ($model:ty, model_exchange) => {
        $crate::__fmi2_common!($model);
        $crate::__fmi2_directional!($crate::abi::exchange::get_directional_derivative::<$model>);
        $crate::__fmi2_fn!(unsafe fmi2EnterEventMode / fmi2EnterEventModeTYPE(c: $crate::sys::fmi2Component)
            -> $crate::sys::fmi2Status; $crate::abi::exchange::enter_event_mode::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2NewDiscreteStates / fmi2NewDiscreteStatesTYPE(c: $crate::sys::fmi2Component,
            fmi2eventInfo: *mut $crate::sys::fmi2EventInfo) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::new_discrete_states::<$model>(c, fmi2eventInfo));
        $crate::__fmi2_fn!(unsafe fmi2EnterContinuousTimeMode / fmi2EnterContinuousTimeModeTYPE(c: $crate::sys::fmi2Component)
            -> $crate::sys::fmi2Status; $crate::abi::exchange::enter_continuous_time_mode::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2CompletedIntegratorStep / fmi2CompletedIntegratorStepTYPE(c: $crate::sys::fmi2Component,
            noSetFMUStatePriorToCurrentPoint: $crate::sys::fmi2Boolean,
            enterEventMode: *mut $crate::sys::fmi2Boolean,
            terminateSimulation: *mut $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::completed_integrator_step::<$model>(c,
                noSetFMUStatePriorToCurrentPoint, enterEventMode, terminateSimulation));
        $crate::__fmi2_fn!(unsafe fmi2SetTime / fmi2SetTimeTYPE(c: $crate::sys::fmi2Component,
            time: $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::set_time::<$model>(c, time));
        $crate::__fmi2_fn!(unsafe fmi2SetContinuousStates / fmi2SetContinuousStatesTYPE(c: $crate::sys::fmi2Component,
            x: *const $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::set_continuous_states::<$model>(c, x, nx));
        $crate::__fmi2_fn!(unsafe fmi2GetDerivatives / fmi2GetDerivativesTYPE(c: $crate::sys::fmi2Component,
            derivatives: *mut $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::get_derivatives::<$model>(c, derivatives, nx));
        $crate::__fmi2_fn!(unsafe fmi2GetEventIndicators / fmi2GetEventIndicatorsTYPE(c: $crate::sys::fmi2Component,
            eventIndicators: *mut $crate::sys::fmi2Real, ni: usize) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::get_event_indicators::<$model>(c, eventIndicators, ni));
        $crate::__fmi2_fn!(unsafe fmi2GetContinuousStates / fmi2GetContinuousStatesTYPE(c: $crate::sys::fmi2Component,
            x: *mut $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::get_continuous_states::<$model>(c, x, nx));
        $crate::__fmi2_fn!(unsafe fmi2GetNominalsOfContinuousStates / fmi2GetNominalsOfContinuousStatesTYPE(c: $crate::sys::fmi2Component,
            x_nominal: *mut $crate::sys::fmi2Real, nx: usize) -> $crate::sys::fmi2Status;
            $crate::abi::exchange::get_nominals_of_continuous_states::<$model>(c, x_nominal, nx));
    };
}

/// Implementation detail of [`export_fmi2!`]: `fmi2GetDirectionalDerivative` forwarding
/// its arguments to `$f`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_directional {
    ($($f:tt)+) => {
        $crate::__fmi2_fn!(unsafe fmi2GetDirectionalDerivative / fmi2GetDirectionalDerivativeTYPE(c: $crate::sys::fmi2Component,
            vUnknown_ref: *const $crate::sys::fmi2ValueReference, nUnknown: usize,
            vKnown_ref: *const $crate::sys::fmi2ValueReference, nKnown: usize,
            dvKnown: *const $crate::sys::fmi2Real, dvUnknown: *mut $crate::sys::fmi2Real)
            -> $crate::sys::fmi2Status;
            $($f)+(c, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown));
    };
}

/// Implementation detail of [`export_fmi2!`]: the functions every FMU exports (common and
/// Co-Simulation), but `fmi2GetDirectionalDerivative`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_common {
    ($model:ty) => {
        impl $crate::Fmi2Export for $model {
            fn fmi2_xml() -> &'static $crate::ModelXml {
                static XML: ::std::sync::LazyLock<$crate::ModelXml> = ::std::sync::LazyLock::new(|| {
                    $crate::ModelXml::new(<$model as $crate::fmu_core::Model>::description())
                });
                &XML
            }
        }
        $crate::__fmi2_fn!(unsafe fmi2GetTypesPlatform / fmi2GetTypesPlatformTYPE() -> *const ::std::ffi::c_char;
            $crate::abi::get_types_platform());
        $crate::__fmi2_fn!(unsafe fmi2GetVersion / fmi2GetVersionTYPE() -> *const ::std::ffi::c_char;
            $crate::abi::get_version());
        $crate::__fmi2_fn!(unsafe fmi2SetDebugLogging / fmi2SetDebugLoggingTYPE(c: $crate::sys::fmi2Component,
            loggingOn: $crate::sys::fmi2Boolean, nCategories: usize,
            categories: *const $crate::sys::fmi2String) -> $crate::sys::fmi2Status;
            $crate::abi::set_debug_logging::<$model>(c, loggingOn, nCategories, categories));
        $crate::__fmi2_fn!(unsafe fmi2Instantiate / fmi2InstantiateTYPE(instanceName: $crate::sys::fmi2String,
            fmuType: $crate::sys::fmi2Type, fmuGUID: $crate::sys::fmi2String,
            fmuResourceLocation: $crate::sys::fmi2String,
            functions: *const $crate::sys::fmi2CallbackFunctions,
            visible: $crate::sys::fmi2Boolean, loggingOn: $crate::sys::fmi2Boolean)
            -> $crate::sys::fmi2Component;
            $crate::abi::instantiate::<$model>(instanceName, fmuType, fmuGUID,
                fmuResourceLocation, functions, visible, loggingOn));
        $crate::__fmi2_fn!(unsafe fmi2FreeInstance / fmi2FreeInstanceTYPE(c: $crate::sys::fmi2Component) -> ();
            $crate::abi::free_instance::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2SetupExperiment / fmi2SetupExperimentTYPE(c: $crate::sys::fmi2Component,
            toleranceDefined: $crate::sys::fmi2Boolean, tolerance: $crate::sys::fmi2Real,
            startTime: $crate::sys::fmi2Real, stopTimeDefined: $crate::sys::fmi2Boolean,
            stopTime: $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
            $crate::abi::setup_experiment::<$model>(c, toleranceDefined, tolerance, startTime,
                stopTimeDefined, stopTime));
        $crate::__fmi2_fn!(unsafe fmi2EnterInitializationMode / fmi2EnterInitializationModeTYPE(c: $crate::sys::fmi2Component)
            -> $crate::sys::fmi2Status; $crate::abi::enter_initialization_mode::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2ExitInitializationMode / fmi2ExitInitializationModeTYPE(c: $crate::sys::fmi2Component)
            -> $crate::sys::fmi2Status; $crate::abi::exit_initialization_mode::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2Terminate / fmi2TerminateTYPE(c: $crate::sys::fmi2Component)
            -> $crate::sys::fmi2Status; $crate::abi::terminate::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2Reset / fmi2ResetTYPE(c: $crate::sys::fmi2Component)
            -> $crate::sys::fmi2Status; $crate::abi::reset::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2GetReal / fmi2GetRealTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *mut $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
            $crate::abi::get_real::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2GetInteger / fmi2GetIntegerTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *mut $crate::sys::fmi2Integer) -> $crate::sys::fmi2Status;
            $crate::abi::get_integer::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2GetBoolean / fmi2GetBooleanTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *mut $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status;
            $crate::abi::get_boolean::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2GetString / fmi2GetStringTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *mut $crate::sys::fmi2String) -> $crate::sys::fmi2Status;
            $crate::abi::get_string::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2SetReal / fmi2SetRealTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *const $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
            $crate::abi::set_real::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2SetInteger / fmi2SetIntegerTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *const $crate::sys::fmi2Integer) -> $crate::sys::fmi2Status;
            $crate::abi::set_integer::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2SetBoolean / fmi2SetBooleanTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *const $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status;
            $crate::abi::set_boolean::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2SetString / fmi2SetStringTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            value: *const $crate::sys::fmi2String) -> $crate::sys::fmi2Status;
            $crate::abi::set_string::<$model>(c, vr, nvr, value));
        $crate::__fmi2_fn!(unsafe fmi2GetFMUstate / fmi2GetFMUstateTYPE(c: $crate::sys::fmi2Component,
            FMUstate: *mut $crate::sys::fmi2FMUstate) -> $crate::sys::fmi2Status;
            $crate::abi::get_fmu_state::<$model>(c, FMUstate));
        $crate::__fmi2_fn!(unsafe fmi2SetFMUstate / fmi2SetFMUstateTYPE(c: $crate::sys::fmi2Component,
            FMUstate: $crate::sys::fmi2FMUstate) -> $crate::sys::fmi2Status;
            $crate::abi::set_fmu_state::<$model>(c, FMUstate));
        $crate::__fmi2_fn!(unsafe fmi2FreeFMUstate / fmi2FreeFMUstateTYPE(c: $crate::sys::fmi2Component,
            FMUstate: *mut $crate::sys::fmi2FMUstate) -> $crate::sys::fmi2Status;
            $crate::abi::free_fmu_state::<$model>(c, FMUstate));
        $crate::__fmi2_fn!(unsafe fmi2SerializedFMUstateSize / fmi2SerializedFMUstateSizeTYPE(c: $crate::sys::fmi2Component,
            FMUstate: $crate::sys::fmi2FMUstate, size: *mut usize) -> $crate::sys::fmi2Status;
            $crate::abi::serialized_fmu_state_size::<$model>(c, FMUstate, size));
        $crate::__fmi2_fn!(unsafe fmi2SerializeFMUstate / fmi2SerializeFMUstateTYPE(c: $crate::sys::fmi2Component,
            FMUstate: $crate::sys::fmi2FMUstate, serializedState: *mut $crate::sys::fmi2Byte,
            size: usize) -> $crate::sys::fmi2Status;
            $crate::abi::serialize_fmu_state::<$model>(c, FMUstate, serializedState, size));
        $crate::__fmi2_fn!(unsafe fmi2DeSerializeFMUstate / fmi2DeSerializeFMUstateTYPE(c: $crate::sys::fmi2Component,
            serializedState: *const $crate::sys::fmi2Byte, size: usize,
            FMUstate: *mut $crate::sys::fmi2FMUstate) -> $crate::sys::fmi2Status;
            $crate::abi::deserialize_fmu_state::<$model>(c, serializedState, size, FMUstate));
        $crate::__fmi2_fn!(unsafe fmi2SetRealInputDerivatives / fmi2SetRealInputDerivativesTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            order: *const $crate::sys::fmi2Integer, value: *const $crate::sys::fmi2Real)
            -> $crate::sys::fmi2Status;
            $crate::abi::set_real_input_derivatives::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2GetRealOutputDerivatives / fmi2GetRealOutputDerivativesTYPE(c: $crate::sys::fmi2Component,
            vr: *const $crate::sys::fmi2ValueReference, nvr: usize,
            order: *const $crate::sys::fmi2Integer, value: *mut $crate::sys::fmi2Real)
            -> $crate::sys::fmi2Status;
            $crate::abi::get_real_output_derivatives::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2DoStep / fmi2DoStepTYPE(c: $crate::sys::fmi2Component,
            currentCommunicationPoint: $crate::sys::fmi2Real,
            communicationStepSize: $crate::sys::fmi2Real,
            noSetFMUStatePriorToCurrentPoint: $crate::sys::fmi2Boolean)
            -> $crate::sys::fmi2Status;
            $crate::abi::do_step::<$model>(c, currentCommunicationPoint, communicationStepSize,
                noSetFMUStatePriorToCurrentPoint));
        $crate::__fmi2_fn!(unsafe fmi2CancelStep / fmi2CancelStepTYPE(c: $crate::sys::fmi2Component)
            -> $crate::sys::fmi2Status; $crate::abi::cancel_step::<$model>(c));
        $crate::__fmi2_fn!(unsafe fmi2GetStatus / fmi2GetStatusTYPE(c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind, value: *mut $crate::sys::fmi2Status)
            -> $crate::sys::fmi2Status; $crate::abi::get_status::<$model>(c, s, value));
        $crate::__fmi2_fn!(unsafe fmi2GetRealStatus / fmi2GetRealStatusTYPE(c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind, value: *mut $crate::sys::fmi2Real)
            -> $crate::sys::fmi2Status; $crate::abi::get_real_status::<$model>(c, s, value));
        $crate::__fmi2_fn!(unsafe fmi2GetIntegerStatus / fmi2GetIntegerStatusTYPE(c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind, value: *mut $crate::sys::fmi2Integer)
            -> $crate::sys::fmi2Status; $crate::abi::get_integer_status::<$model>(c, s, value));
        $crate::__fmi2_fn!(unsafe fmi2GetBooleanStatus / fmi2GetBooleanStatusTYPE(c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind, value: *mut $crate::sys::fmi2Boolean)
            -> $crate::sys::fmi2Status; $crate::abi::get_boolean_status::<$model>(c, s, value));
        $crate::__fmi2_fn!(unsafe fmi2GetStringStatus / fmi2GetStringStatusTYPE(c: $crate::sys::fmi2Component,
            s: $crate::sys::fmi2StatusKind, value: *mut $crate::sys::fmi2String)
            -> $crate::sys::fmi2Status; $crate::abi::get_string_status::<$model>(c, s, value));
    };
}

/// Implementation detail of [`export_fmi2!`]: one exported function plus its signature
/// check against `fmi2_export::sys::<name>TYPE`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_fn {
    (unsafe $name:ident / $ty:ident($($arg:ident: $t:ty),* $(,)?) -> $ret:ty; $body:expr) => {
        #[doc = concat!("FMI 2.0 `", stringify!($name), "` (generated by `fmi2_export::export_fmi2!`).")]
        ///
        /// # Safety
        /// The caller upholds the FMI 2.0 calling contract (see `fmi2_export::abi`).
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, unused_variables, unused_unsafe)]
        pub unsafe extern "C" fn $name($($arg: $t),*) -> $ret {
            // SAFETY: the host upholds the FMI 2.0 contract for these arguments, which is
            // exactly the contract of the fmi2_export::abi function (it checks NULLs itself).
            unsafe { $body }
        }
        // Compile-time check: the signature is exactly the standard header's (`sys`, whose
        // declarations tests/sys.rs checks against a translation of the header).
        const _: $crate::sys::$ty = Some($name);
    };
}
