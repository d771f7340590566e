//! # fmi3-export: the FMI 3.0 front end (Co-Simulation, and Model Exchange)
//!
//! This crate owns every `extern "C"` fmi3* function of an FMU and its FMI 3.0
//! modelDescription.xml ([`ModelXml`]); everything else (variables and their checks, the state
//! machine's semantics, logging, FMU state) is the version-neutral `fmu_core`, shared with the
//! FMI 2.0 front end `fmi2-export`. An FMU crate implements [`fmu_core::Model`] once and calls
//! [`export_fmi3!`] (and `fmi2_export::export_fmi2!`) once; the same binary then serves
//! both versions.
//!
//! ## What FMI 3.0 adds or changes over the FMI 2.0 front end
//!
//! * **Value references** ([`vrs`]): one space for all variables, `time` = 0, and a vector
//!   of the core table is one array variable (`<Dimension start="5"/>`) whose value
//!   reference is that of its first element; the rule is [`vrs::fmi3_vr`]. `nValues` must
//!   equal the number of values the references hold (an array counts all its elements),
//!   else `fmi3Error` and nothing is read or written.
//! * **Types**: Float64, Int32, Boolean and String variables; the get/set functions of the
//!   other types exist and refuse every value reference (an empty call is OK).
//! * **Instantiation**: `fmi3InstantiateCoSimulation` checks the instantiation token (a
//!   UUID v5 of the XML content, like the FMI 2.0 GUID), refuses `eventModeUsed = true` and
//!   required intermediate variables; `resourcePath` is a native path. The logger may be
//!   NULL. Scheduled Execution instantiation returns NULL, and so does Model Exchange
//!   instantiation unless the model is exported with Model Exchange (below).
//! * **State machine** ([`machine`]): Instantiated, Initialization Mode, Step Mode,
//!   Terminated (no event, configuration or intermediate-update mode in Co-Simulation; Model
//!   Exchange adds Event Mode and Continuous-Time Mode, below).
//!   `fmi3EnterInitializationMode` takes the experiment. A discarded step leaves the instance
//!   in Step Mode at its last good state, with `terminateSimulation = true`.
//! * **Errors** (section 2.3.1: "If any function called in super state FMU State Setable
//!   returns fmi3Error, the FMU enters state Terminated"): every `fmi3Error` returned for an
//!   instance moves it to Terminated: argument errors, illegal call sequences, a failed
//!   `fmi3ExitInitializationMode`, a model error in `fmi3DoStep`, the functions that do not
//!   apply (`fmu_core::Api::after_error`, applied by `fmu_ffi::with_instance`). There only
//!   gets, the FMU-state functions, `fmi3Reset`, `fmi3FreeInstance` and `fmi3SetDebugLogging`
//!   are allowed; a call that fails there leaves it there, and Fatal stays Fatal. Argument
//!   errors still change no value (values, time and model state stay; only the machine state
//!   changes). A host recovers with `fmi3Reset` (Instantiated, start values) or
//!   `fmi3SetFMUState` of a state taken before (section 2.2.3), or frees the instance. The
//!   core's Error state is never entered by FMI 3.0.
//! * **Gets in Instantiated** (section 2.3.2, "Get variable start values as defined in
//!   modelDescription.xml"): parameters and inputs return their start values or what was set;
//!   an output has no start value (`initial="calculated"`), so a get of one is `fmi3Error`
//!   "output `x` (...) has no start value before initialization", and so is `time` (set by
//!   `fmi3EnterInitializationMode`).
//! * **fmi3DoStep** writes all four out-arguments on every return, refused calls included:
//!   `eventHandlingNeeded` and `earlyReturn` false, `terminateSimulation` true after a
//!   discard, after any error (the instance is then Terminated) or in a state that cannot
//!   step again, `lastSuccessfulTime` =
//!   `t + h` after a step, else the instance time.
//! * **Logging**: `logMessage(env, status, category, message)` with a finished string (`#`
//!   doubled, as FMI 3.0 reads `#vr#` as a variable). With logging off only errors and
//!   fatals are reported (FMI 3.0, section 2.3.1); FMI 2.0 reports warnings too.
//! * **FMU state**: the core's blob with magic `FMI3CSst` and the instantiation token; an
//!   FMI 2.0 blob or another FMU's is refused, saying which.
//! * **Not applicable** (each exported, each `fmi3Error` with the reason): event mode of
//!   Co-Simulation, clocks, configuration mode, adjoint derivatives, per-element
//!   dependencies, output derivatives, Scheduled Execution functions; Model Exchange and
//!   directional derivatives unless the model has them.
//!
//! ## Model Exchange
//!
//! A model that implements [`fmu_core::ModelExchange`] and whose description declares
//! `.model_exchange()` is exported with `export_fmi3!(T, model_exchange)` (see
//! [`export_fmi3!`]) as Co-Simulation and Model Exchange
//! from one binary; the XML then has a `<ModelExchange>` element, the `derivative`
//! attribute of each derivative and `ContinuousStateDerivative` and `EventIndicator` in
//! `ModelStructure`. FMI 3.0 declares each event indicator as a variable, so the export form
//! names the scalar Float64 outputs that hold them.
//!
//! * `fmi3InstantiateModelExchange` checks the name and token as the Co-Simulation
//!   instantiation does; `fmi3ExitInitializationMode` goes to Event Mode.
//! * The state table (`machine`) adds Event Mode (`fmi3UpdateDiscreteStates`,
//!   `fmi3EnterContinuousTimeMode`) and Continuous-Time Mode (`fmi3SetTime`,
//!   `fmi3SetContinuousStates`, `fmi3CompletedIntegratorStep`, `fmi3EnterEventMode`); gets,
//!   sets, `fmi3Terminate` and the FMU-state functions work in both. A function of the other
//!   interface (fmi3DoStep on a Model Exchange instance, fmi3SetTime on a Co-Simulation one)
//!   answers `fmi3Error` saying so, in any state.
//! * The core checks counts, finiteness and evaluates the model; this crate checks NULL
//!   arrays and out-pointers (all required). `fmi3UpdateDiscreteStates` reports no discrete
//!   state change, no time event and `terminateSimulation` from the model's bounds;
//!   `fmi3CompletedIntegratorStep` never asks for an event but ends the simulation at a
//!   bound, so hosts must call it (`needsCompletedIntegratorStep="true"`).
//! * `fmi3GetDirectionalDerivative` (both interfaces, when the description says
//!   `.directional_derivatives()`): array value references expand to their elements, `nSeed`
//!   and `nSensitivity` count elements; under Co-Simulation only inputs are knowns.
//!   `fmi3GetAdjointDerivative` is not provided.
//! * No call of the integration loop allocates (`tests/no_alloc_me.rs`).
//!
//! Everything else (checks, lazy outputs, transactional steps, the communication-point rule,
//! warnings, the test hook) is as the `fmi2-export` crate docs describe.
//!
//! The FMI 3.0 C types are this crate's own declarations ([`sys`], transcribed from the
//! standard headers), so building an FMU needs only the Rust toolchain: no C header parser, no
//! libclang. `tests/sys.rs` checks them against a bindgen translation of the headers.

pub mod abi;
mod machine;
pub mod sys;
pub mod vrs;
mod xml;

pub use fmu_core;
pub use xml::ModelXml;

/// What this front end derives from a model once: its XML and token, and its value
/// references.
#[derive(Debug)]
pub struct Fmi3Description {
    pub xml: ModelXml,
    pub vrs: vrs::VrMap,
}

impl Fmi3Description {
    /// The view of a Co-Simulation-only model (`export_fmi3!(T)`).
    ///
    /// # Panics
    /// If the description declares Model Exchange (the export form must say so too).
    pub fn new(md: &fmu_core::ModelDescription) -> Self {
        assert!(
            !md.model_exchange(),
            "model `{}`: the description declares Model Exchange, so export it with \
             `export_fmi3!(T, model_exchange)`",
            md.identifier()
        );
        Fmi3Description {
            xml: ModelXml::new(md),
            vrs: vrs::VrMap::new(md),
        }
    }

    /// The view of a model with Model Exchange (`export_fmi3!(T, model_exchange)`).
    ///
    /// # Panics
    /// If the description does not declare Model Exchange, or an array holds event
    /// indicators and other variables.
    pub fn with_model_exchange(md: &fmu_core::ModelDescription) -> Self {
        Fmi3Description {
            xml: ModelXml::with_model_exchange(md),
            vrs: vrs::VrMap::new(md),
        }
    }
}

/// A model exported through this front end: [`export_fmi3!`] implements it, caching the
/// rendered model description.
pub trait Fmi3Export: fmu_core::CoSimulation {
    /// The FMI 3.0 view of this model (built once).
    fn fmi3() -> &'static Fmi3Description;
    /// The FMI 3.0 model description and instantiation token.
    fn fmi3_xml() -> &'static ModelXml {
        &Self::fmi3().xml
    }
}

/// How docs/VARIABLES.md and the documentation page name a variable under FMI 3.0 (a
/// [`fmu_core::DocName`]): `` `tau` Float64[5], vr 1000 ``.
pub fn doc_name(t: fmu_core::VarType, vr: u32, n: u32, base: &str) -> String {
    let dims = if n == 1 {
        String::new()
    } else {
        format!("[{n}]")
    };
    format!(
        "`{base}` {}{dims}, vr {}",
        vrs::type_name(t),
        vrs::fmi3_vr(t, vr)
    )
}

/// Writes the FMI 3.0 `modelDescription.xml` and `documentation/index.html` of `M` into
/// `dir` (the FMU crate's describe binary calls it; `scripts/build-fmus` packs them).
pub fn write_fmu_files<M: Fmi3Export>(dir: &std::path::Path) -> std::io::Result<()> {
    let x = M::fmi3_xml();
    let html =
        M::description().to_html("FMI 3.0", "Instantiation token", x.token(), Some(doc_name));
    fmu_core::generated::write_fmu_files(x.xml(), &html, dir)
}

/// Expands to the 75 functions of `fmi3Functions.h` for model type `$model`, each a
/// `#[unsafe(no_mangle)] pub unsafe extern "C" fn` forwarding to [`abi`], plus a
/// compile-time check of every signature against the standard's function types ([`sys`]).
///
/// Two forms:
/// * `export_fmi3!(T)`: Co-Simulation only (`T: fmu_core::CoSimulation`). The Model
///   Exchange functions answer `fmi3Error` ("this FMU implements Co-Simulation only") and
///   `fmi3InstantiateModelExchange` returns NULL. The description must not declare Model
///   Exchange.
/// * `export_fmi3!(T, model_exchange)`: Co-Simulation and Model Exchange from the same
///   binary (`T: CoSimulation + ModelExchange`, its description built with
///   `.model_exchange()`). FMI 3.0 names each event-indicator variable of the description
///   (`RealVar::event_indicator`) in `<EventIndicator valueReference=".."/>`; an array is one
///   such element for all of its elements.
///
/// The same 75 symbols are exported either way. A description and a form that disagree (or
/// a wrong list of event indicators) panic when the FMI 3.0 view is first built (the
/// describe binary, the first instantiation: NULL).
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::__export_fmi3!(
            $model,
            co_simulation,
            $crate::Fmi3Description::new(<$model as $crate::fmu_core::Model>::description())
        );
    };
    ($model:ty, model_exchange) => {
        // Compile-time check: the model implements Model Exchange.
        const _: fn() = || {
            fn is_me<T: $crate::fmu_core::ModelExchange>() {}
            is_me::<$model>();
        };
        $crate::__export_fmi3!(
            $model,
            model_exchange,
            $crate::Fmi3Description::with_model_exchange(
                <$model as $crate::fmu_core::Model>::description(),
            )
        );
    };
}

/// Implementation detail of [`export_fmi3!`]: `$interfaces` is `co_simulation` or
/// `model_exchange` (which picks the bodies of the Model Exchange functions, see
/// [`__fmi3_pick!`]), `$description` builds the [`Fmi3Description`].
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3 {
    ($model:ty, $interfaces:ident, $description:expr) => {
        impl $crate::Fmi3Export for $model {
            fn fmi3() -> &'static $crate::Fmi3Description {
                static D: ::std::sync::LazyLock<$crate::Fmi3Description> =
                    ::std::sync::LazyLock::new(|| $description);
                &D
            }
        }
        $crate::__fmi3_fn!(fmi3GetVersion / fmi3GetVersionTYPE() -> *const ::std::ffi::c_char;
            $crate::abi::get_version());
        $crate::__fmi3_fn!(fmi3SetDebugLogging / fmi3SetDebugLoggingTYPE(instance: $crate::sys::fmi3Instance, loggingOn: $crate::sys::fmi3Boolean, nCategories: usize, categories: *const $crate::sys::fmi3String) -> $crate::sys::fmi3Status;
            $crate::abi::set_debug_logging::<$model>(instance, loggingOn, nCategories, categories));
        $crate::__fmi3_fn!(fmi3InstantiateModelExchange / fmi3InstantiateModelExchangeTYPE(instanceName: $crate::sys::fmi3String, instantiationToken: $crate::sys::fmi3String, resourcePath: $crate::sys::fmi3String, visible: $crate::sys::fmi3Boolean, loggingOn: $crate::sys::fmi3Boolean, instanceEnvironment: $crate::sys::fmi3InstanceEnvironment, logMessage: $crate::sys::fmi3LogMessageCallback) -> $crate::sys::fmi3Instance;
            $crate::__fmi3_pick!($interfaces, $crate::abi::instantiate_other("fmi3InstantiateModelExchange", instanceName, instanceEnvironment, logMessage), $crate::abi::instantiate_model_exchange::<$model>(instanceName, instantiationToken, resourcePath, visible, loggingOn, instanceEnvironment, logMessage)));
        $crate::__fmi3_fn!(fmi3InstantiateCoSimulation / fmi3InstantiateCoSimulationTYPE(instanceName: $crate::sys::fmi3String, instantiationToken: $crate::sys::fmi3String, resourcePath: $crate::sys::fmi3String, visible: $crate::sys::fmi3Boolean, loggingOn: $crate::sys::fmi3Boolean, eventModeUsed: $crate::sys::fmi3Boolean, earlyReturnAllowed: $crate::sys::fmi3Boolean, requiredIntermediateVariables: *const $crate::sys::fmi3ValueReference, nRequiredIntermediateVariables: usize, instanceEnvironment: $crate::sys::fmi3InstanceEnvironment, logMessage: $crate::sys::fmi3LogMessageCallback, intermediateUpdate: $crate::sys::fmi3IntermediateUpdateCallback) -> $crate::sys::fmi3Instance;
            $crate::abi::instantiate_co_simulation::<$model>(instanceName, instantiationToken, resourcePath, visible, loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables, nRequiredIntermediateVariables, instanceEnvironment, logMessage, intermediateUpdate));
        $crate::__fmi3_fn!(fmi3InstantiateScheduledExecution / fmi3InstantiateScheduledExecutionTYPE(instanceName: $crate::sys::fmi3String, instantiationToken: $crate::sys::fmi3String, resourcePath: $crate::sys::fmi3String, visible: $crate::sys::fmi3Boolean, loggingOn: $crate::sys::fmi3Boolean, instanceEnvironment: $crate::sys::fmi3InstanceEnvironment, logMessage: $crate::sys::fmi3LogMessageCallback, clockUpdate: $crate::sys::fmi3ClockUpdateCallback, lockPreemption: $crate::sys::fmi3LockPreemptionCallback, unlockPreemption: $crate::sys::fmi3UnlockPreemptionCallback) -> $crate::sys::fmi3Instance;
            $crate::abi::instantiate_other("fmi3InstantiateScheduledExecution", instanceName, instanceEnvironment, logMessage));
        $crate::__fmi3_fn!(fmi3FreeInstance / fmi3FreeInstanceTYPE(instance: $crate::sys::fmi3Instance) -> ();
            $crate::abi::free_instance::<$model>(instance));
        $crate::__fmi3_fn!(fmi3EnterInitializationMode / fmi3EnterInitializationModeTYPE(instance: $crate::sys::fmi3Instance, toleranceDefined: $crate::sys::fmi3Boolean, tolerance: $crate::sys::fmi3Float64, startTime: $crate::sys::fmi3Float64, stopTimeDefined: $crate::sys::fmi3Boolean, stopTime: $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::abi::enter_initialization_mode::<$model>(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime));
        $crate::__fmi3_fn!(fmi3ExitInitializationMode / fmi3ExitInitializationModeTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::abi::exit_initialization_mode::<$model>(instance));
        $crate::__fmi3_fn!(fmi3EnterEventMode / fmi3EnterEventModeTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3EnterEventMode", $crate::abi::reason::EVENT_MODE), $crate::abi::enter_event_mode::<$model>(instance)));
        $crate::__fmi3_fn!(fmi3Terminate / fmi3TerminateTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::abi::terminate::<$model>(instance));
        $crate::__fmi3_fn!(fmi3Reset / fmi3ResetTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::abi::reset::<$model>(instance));
        $crate::__fmi3_fn!(fmi3GetFloat32 / fmi3GetFloat32TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Float32, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetFloat32", "Float32", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetFloat64 / fmi3GetFloat64TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Float64, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::get_float64::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3GetInt8 / fmi3GetInt8TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Int8, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetInt8", "Int8", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetUInt8 / fmi3GetUInt8TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3UInt8, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetUInt8", "UInt8", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetInt16 / fmi3GetInt16TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Int16, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetInt16", "Int16", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetUInt16 / fmi3GetUInt16TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3UInt16, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetUInt16", "UInt16", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetInt32 / fmi3GetInt32TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Int32, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::get_int32::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3GetUInt32 / fmi3GetUInt32TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3UInt32, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetUInt32", "UInt32", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetInt64 / fmi3GetInt64TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Int64, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetInt64", "Int64", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetUInt64 / fmi3GetUInt64TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3UInt64, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetUInt64", "UInt64", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetBoolean / fmi3GetBooleanTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Boolean, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::get_boolean::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3GetString / fmi3GetStringTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3String, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::get_string::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3GetBinary / fmi3GetBinaryTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, valueSizes: *mut usize, values: *mut $crate::sys::fmi3Binary, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetBinary", "Binary", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetClock / fmi3GetClockTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *mut $crate::sys::fmi3Clock) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3GetClock", "Clock", false, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetFloat32 / fmi3SetFloat32TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Float32, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetFloat32", "Float32", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetFloat64 / fmi3SetFloat64TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Float64, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::set_float64::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3SetInt8 / fmi3SetInt8TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Int8, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetInt8", "Int8", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetUInt8 / fmi3SetUInt8TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3UInt8, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetUInt8", "UInt8", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetInt16 / fmi3SetInt16TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Int16, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetInt16", "Int16", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetUInt16 / fmi3SetUInt16TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3UInt16, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetUInt16", "UInt16", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetInt32 / fmi3SetInt32TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Int32, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::set_int32::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3SetUInt32 / fmi3SetUInt32TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3UInt32, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetUInt32", "UInt32", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetInt64 / fmi3SetInt64TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Int64, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetInt64", "Int64", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetUInt64 / fmi3SetUInt64TYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3UInt64, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetUInt64", "UInt64", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetBoolean / fmi3SetBooleanTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Boolean, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::set_boolean::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3SetString / fmi3SetStringTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3String, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::set_string::<$model>(instance, valueReferences, nValueReferences, values, nValues));
        $crate::__fmi3_fn!(fmi3SetBinary / fmi3SetBinaryTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, valueSizes: *const usize, values: *const $crate::sys::fmi3Binary, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetBinary", "Binary", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3SetClock / fmi3SetClockTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, values: *const $crate::sys::fmi3Clock) -> $crate::sys::fmi3Status;
            $crate::abi::no_such_type::<$model>(instance, "fmi3SetClock", "Clock", true, valueReferences, nValueReferences));
        $crate::__fmi3_fn!(fmi3GetNumberOfVariableDependencies / fmi3GetNumberOfVariableDependenciesTYPE(instance: $crate::sys::fmi3Instance, valueReference: $crate::sys::fmi3ValueReference, nDependencies: *mut usize) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetNumberOfVariableDependencies", $crate::abi::reason::DEPENDENCIES));
        $crate::__fmi3_fn!(fmi3GetVariableDependencies / fmi3GetVariableDependenciesTYPE(instance: $crate::sys::fmi3Instance, dependent: $crate::sys::fmi3ValueReference, elementIndicesOfDependent: *mut usize, independents: *mut $crate::sys::fmi3ValueReference, elementIndicesOfIndependents: *mut usize, dependencyKinds: *mut $crate::sys::fmi3DependencyKind, nDependencies: usize) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetVariableDependencies", $crate::abi::reason::DEPENDENCIES));
        $crate::__fmi3_fn!(fmi3GetFMUState / fmi3GetFMUStateTYPE(instance: $crate::sys::fmi3Instance, FMUState: *mut $crate::sys::fmi3FMUState) -> $crate::sys::fmi3Status;
            $crate::abi::get_fmu_state::<$model>(instance, FMUState));
        $crate::__fmi3_fn!(fmi3SetFMUState / fmi3SetFMUStateTYPE(instance: $crate::sys::fmi3Instance, FMUState: $crate::sys::fmi3FMUState) -> $crate::sys::fmi3Status;
            $crate::abi::set_fmu_state::<$model>(instance, FMUState));
        $crate::__fmi3_fn!(fmi3FreeFMUState / fmi3FreeFMUStateTYPE(instance: $crate::sys::fmi3Instance, FMUState: *mut $crate::sys::fmi3FMUState) -> $crate::sys::fmi3Status;
            $crate::abi::free_fmu_state::<$model>(instance, FMUState));
        $crate::__fmi3_fn!(fmi3SerializedFMUStateSize / fmi3SerializedFMUStateSizeTYPE(instance: $crate::sys::fmi3Instance, FMUState: $crate::sys::fmi3FMUState, size: *mut usize) -> $crate::sys::fmi3Status;
            $crate::abi::serialized_fmu_state_size::<$model>(instance, FMUState, size));
        $crate::__fmi3_fn!(fmi3SerializeFMUState / fmi3SerializeFMUStateTYPE(instance: $crate::sys::fmi3Instance, FMUState: $crate::sys::fmi3FMUState, serializedState: *mut $crate::sys::fmi3Byte, size: usize) -> $crate::sys::fmi3Status;
            $crate::abi::serialize_fmu_state::<$model>(instance, FMUState, serializedState, size));
        $crate::__fmi3_fn!(fmi3DeserializeFMUState / fmi3DeserializeFMUStateTYPE(instance: $crate::sys::fmi3Instance, serializedState: *const $crate::sys::fmi3Byte, size: usize, FMUState: *mut $crate::sys::fmi3FMUState) -> $crate::sys::fmi3Status;
            $crate::abi::deserialize_fmu_state::<$model>(instance, serializedState, size, FMUState));
        $crate::__fmi3_fn!(fmi3GetDirectionalDerivative / fmi3GetDirectionalDerivativeTYPE(instance: $crate::sys::fmi3Instance, unknowns: *const $crate::sys::fmi3ValueReference, nUnknowns: usize, knowns: *const $crate::sys::fmi3ValueReference, nKnowns: usize, seed: *const $crate::sys::fmi3Float64, nSeed: usize, sensitivity: *mut $crate::sys::fmi3Float64, nSensitivity: usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3GetDirectionalDerivative", $crate::abi::reason::DIRECTIONAL), $crate::abi::get_directional_derivative::<$model>(instance, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)));
        $crate::__fmi3_fn!(fmi3GetAdjointDerivative / fmi3GetAdjointDerivativeTYPE(instance: $crate::sys::fmi3Instance, unknowns: *const $crate::sys::fmi3ValueReference, nUnknowns: usize, knowns: *const $crate::sys::fmi3ValueReference, nKnowns: usize, seed: *const $crate::sys::fmi3Float64, nSeed: usize, sensitivity: *mut $crate::sys::fmi3Float64, nSensitivity: usize) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetAdjointDerivative", $crate::abi::reason::ADJOINT));
        $crate::__fmi3_fn!(fmi3EnterConfigurationMode / fmi3EnterConfigurationModeTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3EnterConfigurationMode", $crate::abi::reason::CONFIGURATION));
        $crate::__fmi3_fn!(fmi3ExitConfigurationMode / fmi3ExitConfigurationModeTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3ExitConfigurationMode", $crate::abi::reason::CONFIGURATION));
        $crate::__fmi3_fn!(fmi3GetIntervalDecimal / fmi3GetIntervalDecimalTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, intervals: *mut $crate::sys::fmi3Float64, qualifiers: *mut $crate::sys::fmi3IntervalQualifier) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetIntervalDecimal", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3GetIntervalFraction / fmi3GetIntervalFractionTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, counters: *mut $crate::sys::fmi3UInt64, resolutions: *mut $crate::sys::fmi3UInt64, qualifiers: *mut $crate::sys::fmi3IntervalQualifier) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetIntervalFraction", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3GetShiftDecimal / fmi3GetShiftDecimalTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, shifts: *mut $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetShiftDecimal", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3GetShiftFraction / fmi3GetShiftFractionTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, counters: *mut $crate::sys::fmi3UInt64, resolutions: *mut $crate::sys::fmi3UInt64) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetShiftFraction", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3SetIntervalDecimal / fmi3SetIntervalDecimalTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, intervals: *const $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3SetIntervalDecimal", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3SetIntervalFraction / fmi3SetIntervalFractionTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, counters: *const $crate::sys::fmi3UInt64, resolutions: *const $crate::sys::fmi3UInt64) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3SetIntervalFraction", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3SetShiftDecimal / fmi3SetShiftDecimalTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, shifts: *const $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3SetShiftDecimal", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3SetShiftFraction / fmi3SetShiftFractionTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, counters: *const $crate::sys::fmi3UInt64, resolutions: *const $crate::sys::fmi3UInt64) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3SetShiftFraction", $crate::abi::reason::CLOCKS));
        $crate::__fmi3_fn!(fmi3EvaluateDiscreteStates / fmi3EvaluateDiscreteStatesTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3EvaluateDiscreteStates", $crate::abi::reason::EVENT_MODE));
        $crate::__fmi3_fn!(fmi3UpdateDiscreteStates / fmi3UpdateDiscreteStatesTYPE(instance: $crate::sys::fmi3Instance, discreteStatesNeedUpdate: *mut $crate::sys::fmi3Boolean, terminateSimulation: *mut $crate::sys::fmi3Boolean, nominalsOfContinuousStatesChanged: *mut $crate::sys::fmi3Boolean, valuesOfContinuousStatesChanged: *mut $crate::sys::fmi3Boolean, nextEventTimeDefined: *mut $crate::sys::fmi3Boolean, nextEventTime: *mut $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3UpdateDiscreteStates", $crate::abi::reason::EVENT_MODE), $crate::abi::update_discrete_states::<$model>(instance, discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime)));
        $crate::__fmi3_fn!(fmi3EnterContinuousTimeMode / fmi3EnterContinuousTimeModeTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3EnterContinuousTimeMode", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::enter_continuous_time_mode::<$model>(instance)));
        $crate::__fmi3_fn!(fmi3CompletedIntegratorStep / fmi3CompletedIntegratorStepTYPE(instance: $crate::sys::fmi3Instance, noSetFMUStatePriorToCurrentPoint: $crate::sys::fmi3Boolean, enterEventMode: *mut $crate::sys::fmi3Boolean, terminateSimulation: *mut $crate::sys::fmi3Boolean) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3CompletedIntegratorStep", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::completed_integrator_step::<$model>(instance, noSetFMUStatePriorToCurrentPoint, enterEventMode, terminateSimulation)));
        $crate::__fmi3_fn!(fmi3SetTime / fmi3SetTimeTYPE(instance: $crate::sys::fmi3Instance, time: $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3SetTime", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::set_time::<$model>(instance, time)));
        $crate::__fmi3_fn!(fmi3SetContinuousStates / fmi3SetContinuousStatesTYPE(instance: $crate::sys::fmi3Instance, continuousStates: *const $crate::sys::fmi3Float64, nContinuousStates: usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3SetContinuousStates", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::set_continuous_states::<$model>(instance, continuousStates, nContinuousStates)));
        $crate::__fmi3_fn!(fmi3GetContinuousStateDerivatives / fmi3GetContinuousStateDerivativesTYPE(instance: $crate::sys::fmi3Instance, derivatives: *mut $crate::sys::fmi3Float64, nContinuousStates: usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3GetContinuousStateDerivatives", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::get_continuous_state_derivatives::<$model>(instance, derivatives, nContinuousStates)));
        $crate::__fmi3_fn!(fmi3GetEventIndicators / fmi3GetEventIndicatorsTYPE(instance: $crate::sys::fmi3Instance, eventIndicators: *mut $crate::sys::fmi3Float64, nEventIndicators: usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3GetEventIndicators", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::get_event_indicators::<$model>(instance, eventIndicators, nEventIndicators)));
        $crate::__fmi3_fn!(fmi3GetContinuousStates / fmi3GetContinuousStatesTYPE(instance: $crate::sys::fmi3Instance, continuousStates: *mut $crate::sys::fmi3Float64, nContinuousStates: usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3GetContinuousStates", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::get_continuous_states::<$model>(instance, continuousStates, nContinuousStates)));
        $crate::__fmi3_fn!(fmi3GetNominalsOfContinuousStates / fmi3GetNominalsOfContinuousStatesTYPE(instance: $crate::sys::fmi3Instance, nominals: *mut $crate::sys::fmi3Float64, nContinuousStates: usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3GetNominalsOfContinuousStates", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::get_nominals_of_continuous_states::<$model>(instance, nominals, nContinuousStates)));
        $crate::__fmi3_fn!(fmi3GetNumberOfEventIndicators / fmi3GetNumberOfEventIndicatorsTYPE(instance: $crate::sys::fmi3Instance, nEventIndicators: *mut usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3GetNumberOfEventIndicators", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::get_number_of_event_indicators::<$model>(instance, nEventIndicators)));
        $crate::__fmi3_fn!(fmi3GetNumberOfContinuousStates / fmi3GetNumberOfContinuousStatesTYPE(instance: $crate::sys::fmi3Instance, nContinuousStates: *mut usize) -> $crate::sys::fmi3Status;
            $crate::__fmi3_pick!($interfaces, $crate::abi::unsupported::<$model>(instance, "fmi3GetNumberOfContinuousStates", $crate::abi::reason::MODEL_EXCHANGE), $crate::abi::get_number_of_continuous_states::<$model>(instance, nContinuousStates)));
        $crate::__fmi3_fn!(fmi3EnterStepMode / fmi3EnterStepModeTYPE(instance: $crate::sys::fmi3Instance) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3EnterStepMode", $crate::abi::reason::EVENT_MODE));
        $crate::__fmi3_fn!(fmi3GetOutputDerivatives / fmi3GetOutputDerivativesTYPE(instance: $crate::sys::fmi3Instance, valueReferences: *const $crate::sys::fmi3ValueReference, nValueReferences: usize, orders: *const $crate::sys::fmi3Int32, values: *mut $crate::sys::fmi3Float64, nValues: usize) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3GetOutputDerivatives", $crate::abi::reason::OUTPUT_DERIVATIVES));
        $crate::__fmi3_fn!(fmi3DoStep / fmi3DoStepTYPE(instance: $crate::sys::fmi3Instance, currentCommunicationPoint: $crate::sys::fmi3Float64, communicationStepSize: $crate::sys::fmi3Float64, noSetFMUStatePriorToCurrentPoint: $crate::sys::fmi3Boolean, eventHandlingNeeded: *mut $crate::sys::fmi3Boolean, terminateSimulation: *mut $crate::sys::fmi3Boolean, earlyReturn: *mut $crate::sys::fmi3Boolean, lastSuccessfulTime: *mut $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::abi::do_step::<$model>(instance, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime));
        $crate::__fmi3_fn!(fmi3ActivateModelPartition / fmi3ActivateModelPartitionTYPE(instance: $crate::sys::fmi3Instance, clockReference: $crate::sys::fmi3ValueReference, activationTime: $crate::sys::fmi3Float64) -> $crate::sys::fmi3Status;
            $crate::abi::unsupported::<$model>(instance, "fmi3ActivateModelPartition", $crate::abi::reason::SCHEDULED));
    };
}

/// Implementation detail of [`export_fmi3!`]: the body of a Model Exchange function, the
/// Co-Simulation-only one (`co_simulation`) or the one that forwards to the core
/// (`model_exchange`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_pick {
    (co_simulation, $cs:expr, $me:expr) => {
        $cs
    };
    (model_exchange, $cs:expr, $me:expr) => {
        $me
    };
}

/// Implementation detail of [`export_fmi3!`]: one exported function plus its signature
/// check against `fmi3_export::sys::<name>TYPE`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_fn {
    ($name:ident / $ty:ident($($arg:ident: $t:ty),* $(,)?) -> $ret:ty; $body:expr) => {
        #[doc = concat!("FMI 3.0 `", stringify!($name), "` (generated by `fmi3_export::export_fmi3!`).")]
        ///
        /// # Safety
        /// The caller upholds the FMI 3.0 calling contract (see `fmi3_export::abi`).
        #[unsafe(no_mangle)]
        #[allow(non_snake_case, unused_variables, unused_unsafe, clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name($($arg: $t),*) -> $ret {
            // SAFETY: the host upholds the FMI 3.0 contract for these arguments, which is
            // exactly the contract of the fmi3_export::abi function (it checks NULLs itself).
            unsafe { $body }
        }
        // Compile-time check: the signature is exactly the standard header's (`sys`, whose
        // declarations tests/sys.rs checks against a translation of the header).
        const _: $crate::sys::$ty = Some($name);
    };
}
