//! The FMI 3.0 host: the packaged `target/fmu/fmi3/<id>.fmu` through the `fmi` crate's FMI 3
//! importer (unzip, parse, dlopen `binaries/x86_64-linux/<id>.so`) and its raw
//! [`Fmi3Binding`](sys::Fmi3Binding), with a capturing logger of our own (FMI 3.0's logger
//! is not variadic, so it is plain Rust) that appends to the instance's [`Log`].
//!
//! ```no_run
//! use uuv_fmu_tests::fmi3::Fmu3;
//! use uuv_fmu_tests::{OK, plant};
//! let fmu = Fmu3::load(plant::ID);
//! let p = fmu.instantiate("plant");
//! assert_eq!(p.enter_init(0.0, None), OK);      // fmi3EnterInitializationMode
//! assert_eq!(p.exit_init(), OK);
//! let eta = fmu.vr("eta");                      // one value reference, five values
//! let mut x = [0.0; 5];
//! assert_eq!(p.get_float64(&[eta], &mut x), OK);
//! assert_eq!(p.do_step(0.0, 1e-3).0, OK);
//! ```
//!
//! [`Instance3`] is a [`CsSlave`], so [`ClosedLoop`] drives FMI 3.0 instances too: it speaks
//! in the core's element value references (those of `uuv_fmu_vr`), which the instance turns
//! into FMI 3.0 array references by the rule of `fmi3_cs::vrs` (each run of elements that
//! covers whole arrays becomes one reference per array).

use super::*;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::schema::{AbstractVariableTrait, ArrayableVariableTrait, Dimension, Variable};
use fmi::traits::FmiImport;
pub use fmi3_cs::fmu_core::VarType;
use fmi3_cs::vrs::fmi3_vr;
use std::collections::HashMap;
use std::ffi::{CStr, CString, c_char};
use std::sync::Arc;

/// The raw FMI 3.0 types, constants and the `Fmi3Binding`.
pub use fmi::fmi3::binding as sys;

/// The 75 functions of `fmi3Functions.h`, in the header's order: an FMI 3.0 FMU exports all
/// of them (importers such as fmpy bind every one at load time).
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Name of a status code under FMI 3.0 (`fmi3OK`, ...: the numbers are FMI 2.0's), for
/// messages.
pub fn status_name3(s: Status) -> &'static str {
    match s {
        OK => "fmi3OK",
        WARNING => "fmi3Warning",
        DISCARD => "fmi3Discard",
        ERROR => "fmi3Error",
        FATAL => "fmi3Fatal",
        _ => "<invalid fmi3Status>",
    }
}

/// The capturing FMI 3.0 logger. Never panics (it runs inside FMU calls).
unsafe extern "C" fn capture(
    env: sys::fmi3InstanceEnvironment,
    status: sys::fmi3Status,
    category: sys::fmi3String,
    message: sys::fmi3String,
) {
    let s = |p: *const c_char| {
        // SAFETY: the FMU passes NULL or NUL-terminated strings.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    };
    deliver(
        env,
        Msg {
            instance: None,
            status,
            category: s(category),
            text: s(message),
            truncated: false,
        },
    );
}

/// The capturing logger, as the callback type.
pub fn capturing_logger() -> sys::fmi3LogMessageCallback {
    Some(capture)
}

struct Inner {
    id: String,
    file: PathBuf,
    import: Fmi3Import,
    binding: sys::Fmi3Binding,
    token: CString,
    resource_path: CString,
    /// FMI 3.0 vr -> number of values (array length, 1 for a scalar).
    lens: HashMap<u32, usize>,
    names: HashMap<String, u32>,
}

/// An unpacked, loaded FMI 3.0 FMU (cheap to clone).
#[derive(Clone)]
pub struct Fmu3(Arc<Inner>);

impl std::fmt::Debug for Fmu3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Fmu3({} from {})", self.0.id, self.0.file.display())
    }
}

/// The path of the packaged FMI 3.0 `<id>.fmu` (`<fmu_dir>/fmi3/<id>.fmu`), checked like
/// [`fmu_path`].
pub fn fmu3_path(id: &str) -> PathBuf {
    checked_fmu_path(&fmu_dir().join("fmi3").join(format!("{id}.fmu")))
}

impl Fmu3 {
    /// Loads `<fmu_dir>/fmi3/<id>.fmu` (see [`fmu3_path`]).
    pub fn load(id: &str) -> Fmu3 {
        Self::load_path(&fmu3_path(id))
    }

    /// Loads the .fmu file at `path` (no freshness check).
    ///
    /// fmi-schema 0.8 (the `fmi` crate's XML reader) parses FMI 3.0 strictly but its
    /// `Float64` lacks the standard's `unit` attribute (FMI 3.0, section 2.4.7.4;
    /// `fmpy validate` checks it against the XSD), so it refuses any FMU with units. The
    /// importer therefore gets a copy of the archive whose modelDescription.xml has the
    /// `unit="..."` attributes removed ([`without_units`]); the binary and the
    /// instantiation token are the packaged ones.
    pub fn load_path(path: &Path) -> Fmu3 {
        let copy = without_units(path);
        let import: Fmi3Import = fmi::import::from_path(copy.path())
            .unwrap_or_else(|e| panic!("importing {}: {e}", path.display()));
        let md = import.model_description();
        let id = md
            .co_simulation
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no <CoSimulation> element", path.display()))
            .model_identifier
            .clone();
        let binding = import
            .binding(&id)
            .unwrap_or_else(|e| panic!("loading the library of {}: {e}", path.display()));
        let mut lens = HashMap::new();
        let mut names = HashMap::new();
        for v in &md.model_variables.variables {
            let dims: &[Dimension] = match v {
                Variable::Float64(x) => x.dimensions(),
                Variable::Int32(x) => x.dimensions(),
                Variable::Boolean(x) => x.dimensions(),
                Variable::String(x) => x.dimensions(),
                _ => panic!(
                    "{}: a variable of a type this FMU does not use",
                    path.display()
                ),
            };
            let n: u64 = dims
                .iter()
                .map(|d| d.as_fixed().expect("fixed dimensions"))
                .product();
            let v: &dyn AbstractVariableTrait = match v {
                Variable::Float64(x) => x,
                Variable::Int32(x) => x,
                Variable::Boolean(x) => x,
                Variable::String(x) => x,
                _ => unreachable!(),
            };
            lens.insert(v.value_reference(), n as usize);
            names.insert(v.name().to_owned(), v.value_reference());
        }
        let token = CString::new(md.instantiation_token.clone()).expect("token without NUL");
        // fmpy's form: the resources directory with a trailing separator
        let resource_path = CString::new(format!("{}/", import.resource_path().display()))
            .expect("path without NUL");
        Fmu3(Arc::new(Inner {
            id,
            file: path.to_path_buf(),
            import,
            binding,
            token,
            resource_path,
            lens,
            names,
        }))
    }

    pub fn id(&self) -> &str {
        &self.0.id
    }
    /// The importer.
    pub fn import(&self) -> &Fmi3Import {
        &self.0.import
    }
    /// The raw function pointers of the loaded library.
    pub fn binding(&self) -> &sys::Fmi3Binding {
        &self.0.binding
    }
    /// The instantiation token of the model description.
    pub fn token(&self) -> &str {
        self.0.token.to_str().expect("UTF-8 token")
    }
    /// The value reference of the variable `name`; panics if there is none.
    pub fn vr(&self, name: &str) -> u32 {
        *self
            .0
            .names
            .get(name)
            .unwrap_or_else(|| panic!("{}: no variable {name:?}", self.0.id))
    }
    /// The number of values of variable `vr` (its array length; 1 for a scalar).
    pub fn len_of(&self, vr: u32) -> usize {
        *self
            .0
            .lens
            .get(&vr)
            .unwrap_or_else(|| panic!("{}: no variable with vr {vr}", self.0.id))
    }
    /// The value references of every variable of core type `t` (`time` excluded), ascending.
    pub fn variables(&self, t: VarType) -> Vec<u32> {
        let block = fmi3_vr(t, 0);
        let mut v: Vec<u32> = self
            .0
            .lens
            .keys()
            .copied()
            .filter(|&vr| vr >= block && vr < block + fmi3_cs::vrs::BLOCK)
            .collect();
        v.sort_unstable();
        v
    }
    /// The number of values of all variables of core type `t` (`time` excluded).
    pub fn value_count(&self, t: VarType) -> usize {
        self.variables(t).iter().map(|&vr| self.len_of(vr)).sum()
    }
    /// The FMI 3.0 value references that hold the core elements `first .. first + n` of type
    /// `t`; panics unless they are whole variables.
    pub fn vrs_of_elements(&self, t: VarType, first: u32, n: usize) -> Vec<u32> {
        let mut out = Vec::new();
        let mut e = first;
        while e < first + n as u32 {
            let vr = fmi3_vr(t, e);
            out.push(vr);
            e += self.len_of(vr) as u32;
        }
        assert_eq!(e, first + n as u32, "elements {first}+{n} split an array");
        out
    }

    /// Default arguments for [`Fmu3::instantiate_with`].
    pub fn args(&self, name: &str) -> Instantiate3Args {
        Instantiate3Args {
            name: Some(name.to_owned()),
            token: Some(self.token().to_owned()),
            resource_path: Some(self.0.resource_path.to_str().expect("UTF-8").to_owned()),
            visible: false,
            logging_on: false,
            event_mode_used: false,
            early_return_allowed: false,
            required_intermediate: Vec::new(),
            logger: true,
        }
    }

    /// An instance with the default arguments; panics if instantiation fails.
    pub fn instantiate(&self, name: &str) -> Instance3 {
        self.instantiate_with(self.args(name))
            .unwrap_or_else(|log| {
                panic!(
                    "fmi3InstantiateCoSimulation({name:?}) returned NULL:\n{}",
                    log.dump()
                )
            })
    }

    /// `fmi3InstantiateCoSimulation` with arbitrary arguments: `Ok(instance)` or `Err(log)`.
    pub fn instantiate_with(&self, args: Instantiate3Args) -> Result<Instance3, Box<Log>> {
        let log = Log::new();
        let cstr = |s: &Option<String>| s.as_ref().map(|s| CString::new(s.as_str()).unwrap());
        let (name, token, res) = (
            cstr(&args.name),
            cstr(&args.token),
            cstr(&args.resource_path),
        );
        let p = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
        // SAFETY: every pointer is NULL or valid for the call; the log outlives the instance
        // (it moves into it), the FMU copies the strings.
        let c = unsafe {
            self.binding().fmi3InstantiateCoSimulation(
                p(&name),
                p(&token),
                p(&res),
                args.visible,
                args.logging_on,
                args.event_mode_used,
                args.early_return_allowed,
                args.required_intermediate.as_ptr(),
                args.required_intermediate.len(),
                log.env(),
                if args.logger {
                    capturing_logger()
                } else {
                    None
                },
                None,
            )
        };
        if c.is_null() {
            return Err(log);
        }
        Ok(Instance3 {
            fmu: self.clone(),
            c,
            log,
            name: args.name.unwrap_or_default(),
            vr_cache: HashMap::new(),
        })
    }
}

/// A temporary copy of the .fmu at `path` whose modelDescription.xml has no `unit="..."`
/// attributes (see [`Fmu3::load_path`]); every other entry is copied byte for byte.
pub fn without_units(path: &Path) -> tempfile::NamedTempFile {
    use std::io::{Read, Write};
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut zin = zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let out = tempfile::Builder::new()
        .suffix(".fmu")
        .tempfile()
        .expect("temporary file");
    let mut zout = zip::ZipWriter::new(out.reopen().expect("reopen"));
    for i in 0..zin.len() {
        let mut entry = zin.by_index(i).expect("zip entry");
        let name = entry.name().expect("UTF-8 entry name").into_owned();
        let mut data = Vec::new();
        entry.read_to_end(&mut data).expect("zip read");
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(data).expect("UTF-8 model description");
            let mut stripped = String::with_capacity(xml.len());
            let mut rest = xml.as_str();
            while let Some(i) = rest.find(" unit=\"") {
                stripped.push_str(&rest[..i]);
                let after = &rest[i + 7..];
                rest = &after[after.find('"').expect("closing quote") + 1..];
            }
            stripped.push_str(rest);
            data = stripped.into_bytes();
        }
        zout.start_file(name, zip::write::SimpleFileOptions::default())
            .expect("zip write");
        zout.write_all(&data).expect("zip write");
    }
    zout.finish().expect("zip finish");
    out
}

/// Every argument of `fmi3InstantiateCoSimulation` a test may vary.
#[derive(Clone, Debug)]
pub struct Instantiate3Args {
    pub name: Option<String>,
    pub token: Option<String>,
    pub resource_path: Option<String>,
    pub visible: bool,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub required_intermediate: Vec<u32>,
    /// Pass the capturing logger (false: a NULL `logMessage`).
    pub logger: bool,
}

/// The out-arguments of `fmi3DoStep`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOut {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// An `fmi3FMUState` handle (owned by the test; free it with [`Instance3::free_fmu_state`]).
#[derive(Debug)]
pub struct FmuState3(pub sys::fmi3FMUState);

impl Default for FmuState3 {
    fn default() -> Self {
        FmuState3(std::ptr::null_mut())
    }
}

/// One FMI 3.0 Co-Simulation instance; `fmi3FreeInstance` on drop.
pub struct Instance3 {
    fmu: Fmu3,
    c: sys::fmi3Instance,
    log: Box<Log>,
    name: String,
    /// (first element, count) -> FMI 3.0 vrs, for [`CsSlave`] calls.
    vr_cache: HashMap<(u32, usize), Vec<u32>>,
}

// SAFETY: an FMI 3.0 instance may be used from any thread, one at a time (section 2.2.1);
// `&mut self` / ownership gives exactly that.
unsafe impl Send for Instance3 {}

impl Drop for Instance3 {
    fn drop(&mut self) {
        // SAFETY: `c` came from fmi3InstantiateCoSimulation and is freed once.
        unsafe { self.fmu.binding().fmi3FreeInstance(self.c) }
    }
}

impl std::fmt::Debug for Instance3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Instance3({} of {})", self.name, self.fmu.id())
    }
}

macro_rules! get_set {
    ($get:ident, $set:ident, $t:ty, $fget:ident, $fset:ident) => {
        /// `fmi3Get*`: `nValues` = `out.len()`.
        pub fn $get(&self, vrs: &[u32], out: &mut [$t]) -> Status {
            // SAFETY: the arrays are valid for the lengths passed.
            unsafe {
                self.b()
                    .$fget(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
            }
        }
        /// `fmi3Set*`: `nValues` = `values.len()`.
        pub fn $set(&self, vrs: &[u32], values: &[$t]) -> Status {
            // SAFETY: the arrays are valid for the lengths passed.
            unsafe {
                self.b().$fset(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                )
            }
        }
    };
}

impl Instance3 {
    fn b(&self) -> &sys::Fmi3Binding {
        self.fmu.binding()
    }
    pub fn fmu(&self) -> &Fmu3 {
        &self.fmu
    }
    /// The raw instance pointer (for calls the wrapper cannot express).
    pub fn instance(&self) -> sys::fmi3Instance {
        self.c
    }
    pub fn log(&self) -> &Log {
        &self.log
    }
    /// The instance name it was instantiated with.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Panics with the log unless `status` is OK.
    #[track_caller]
    pub fn expect_ok(&self, status: Status, what: &str) {
        assert_eq!(
            status,
            OK,
            "{}: {what} returned {}:\n{}",
            self.name,
            status_name3(status),
            self.log.dump()
        );
    }
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let cs: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let ps: Vec<*const c_char> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ps` holds `ps.len()` valid strings.
        unsafe {
            self.b()
                .fmi3SetDebugLogging(self.c, on, ps.len(), ps.as_ptr())
        }
    }
    /// `fmi3EnterInitializationMode` (no tolerance).
    pub fn enter_init(&self, start: f64, stop: Option<f64>) -> Status {
        // SAFETY: plain values.
        unsafe {
            self.b().fmi3EnterInitializationMode(
                self.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn exit_init(&self) -> Status {
        // SAFETY: plain call.
        unsafe { self.b().fmi3ExitInitializationMode(self.c) }
    }
    /// Enter and exit initialization mode at `start`; panics unless both are OK.
    pub fn init(&self, start: f64) {
        let s = self.enter_init(start, None);
        self.expect_ok(s, "fmi3EnterInitializationMode");
        let s = self.exit_init();
        self.expect_ok(s, "fmi3ExitInitializationMode");
    }
    pub fn terminate(&self) -> Status {
        // SAFETY: plain call.
        unsafe { self.b().fmi3Terminate(self.c) }
    }
    pub fn reset(&self) -> Status {
        // SAFETY: plain call.
        unsafe { self.b().fmi3Reset(self.c) }
    }
    get_set!(
        get_float64,
        set_float64,
        f64,
        fmi3GetFloat64,
        fmi3SetFloat64
    );
    get_set!(get_int32, set_int32, i32, fmi3GetInt32, fmi3SetInt32);
    get_set!(
        get_boolean,
        set_boolean,
        bool,
        fmi3GetBoolean,
        fmi3SetBoolean
    );

    /// The values of variable `vr` (all its elements); panics on a non-OK status.
    pub fn float64s(&self, vr: u32) -> Vec<f64> {
        let mut out = vec![0.0; self.fmu.len_of(vr)];
        let s = self.get_float64(&[vr], &mut out);
        self.expect_ok(s, &format!("fmi3GetFloat64({vr})"));
        out
    }
    /// `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)` and its out-arguments.
    pub fn do_step(&self, t: f64, h: f64) -> (Status, StepOut) {
        let mut o = StepOut {
            event_handling_needed: true,
            terminate_simulation: true,
            early_return: true,
            last_successful_time: f64::NAN,
        };
        // SAFETY: the four out-pointers point to locals.
        let s = unsafe {
            self.b().fmi3DoStep(
                self.c,
                t,
                h,
                true,
                &mut o.event_handling_needed,
                &mut o.terminate_simulation,
                &mut o.early_return,
                &mut o.last_successful_time,
            )
        };
        (s, o)
    }
    pub fn get_fmu_state(&self, state: &mut FmuState3) -> Status {
        // SAFETY: `state.0` is NULL or a state of this FMU.
        unsafe { self.b().fmi3GetFMUState(self.c, &mut state.0) }
    }
    pub fn set_fmu_state(&self, state: &FmuState3) -> Status {
        // SAFETY: a state of this FMU (or NULL, which the FMU refuses).
        unsafe { self.b().fmi3SetFMUState(self.c, state.0) }
    }
    pub fn free_fmu_state(&self, state: &mut FmuState3) -> Status {
        // SAFETY: `state.0` is NULL or a state of this FMU.
        unsafe { self.b().fmi3FreeFMUState(self.c, &mut state.0) }
    }
    /// `fmi3SerializedFMUStateSize` + `fmi3SerializeFMUState`.
    pub fn serialize_fmu_state(&self, state: &FmuState3) -> Result<Vec<u8>, Status> {
        let mut n = 0usize;
        // SAFETY: `n` is a local.
        let s = unsafe { self.b().fmi3SerializedFMUStateSize(self.c, state.0, &mut n) };
        if s != OK {
            return Err(s);
        }
        let mut buf = vec![0u8; n];
        // SAFETY: `buf` has `n` bytes.
        let s = unsafe {
            self.b()
                .fmi3SerializeFMUState(self.c, state.0, buf.as_mut_ptr(), buf.len())
        };
        if s == OK { Ok(buf) } else { Err(s) }
    }
    pub fn deserialize_fmu_state(&self, bytes: &[u8], state: &mut FmuState3) -> Status {
        // SAFETY: `bytes` is valid for its length; `state.0` is NULL or a state of this FMU.
        unsafe {
            self.b()
                .fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut state.0)
        }
    }

    fn fmi3_vrs(&mut self, vrs: &[u32]) -> Vec<u32> {
        assert!(
            vrs.windows(2).all(|w| w[1] == w[0] + 1),
            "CsSlave calls pass consecutive element vrs"
        );
        let key = (vrs[0], vrs.len());
        let fmu = self.fmu.clone();
        self.vr_cache
            .entry(key)
            .or_insert_with(|| fmu.vrs_of_elements(VarType::Real, key.0, key.1))
            .clone()
    }
}

/// Element vrs of the core (as `uuv_fmu_vr` gives them) in, FMI 3.0 arrays on the wire.
impl CsSlave for Instance3 {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let v = self.fmi3_vrs(vrs);
        self.set_float64(&v, values)
    }
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let v = self.fmi3_vrs(vrs);
        self.get_float64(&v, out)
    }
    fn step(&mut self, t: f64, h: f64) -> Status {
        self.do_step(t, h).0
    }
}

/// A plant and a controller instance of the paper scenario, initialized (start time 0, no
/// stop time, every parameter at its start value except the controller's `mode`).
pub fn paper_instances3(
    plant: &Fmu3,
    controller: &Fmu3,
    mode: i32,
    tag: &str,
) -> (Instance3, Instance3) {
    let p = plant.instantiate(&format!("plant{tag}"));
    p.init(0.0);
    let c = controller.instantiate(&format!("controller{tag}"));
    let s = c.enter_init(0.0, None);
    c.expect_ok(s, "controller enter init");
    let mode_vr = fmi3_vr(VarType::Integer, controller::vr::MODE);
    let s = c.set_int32(&[mode_vr], &[mode]);
    c.expect_ok(s, "controller set mode");
    let s = c.exit_init();
    c.expect_ok(s, "controller exit init");
    (p, c)
}
