//! Shared test support: a toy first-order model exported with `export_fmi2_cs!`, a
//! capturing logger (C, see test_logger.c) and a thin safe wrapper over the C functions.
#![allow(dead_code, unsafe_code)]

use fmi2_cs::Fmi2Export;
use fmi2_cs::sys::*;
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

mod toy;
pub use toy::*;

fmi2_cs::export_fmi2_cs!(Toy);

// ---- capturing logger ---------------------------------------------------------------

#[derive(Clone, Debug)]
pub struct Msg {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub text: String,
}

#[derive(Default)]
pub struct Log(pub Mutex<Vec<Msg>>);

impl Log {
    pub fn take(&self) -> Vec<Msg> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }
    pub fn texts(&self) -> Vec<String> {
        self.0
            .lock()
            .unwrap()
            .iter()
            .map(|m| m.text.clone())
            .collect()
    }
    pub fn contains(&self, s: &str) -> bool {
        self.0.lock().unwrap().iter().any(|m| m.text.contains(s))
    }
    pub fn len(&self) -> usize {
        self.0.lock().unwrap().len()
    }
}

unsafe extern "C" {
    fn fmi2cs_test_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

#[unsafe(no_mangle)]
extern "C" fn fmi2cs_test_log_sink(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    msg: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_owned()
        } else {
            // SAFETY: the C logger passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    assert!(!env.is_null(), "componentEnvironment not passed back");
    // SAFETY: every test passes a pointer to a live `Log` as componentEnvironment.
    let log = unsafe { &*(env as *const Log) };
    log.0.lock().unwrap().push(Msg {
        instance: s(instance),
        status,
        category: s(category),
        text: s(msg),
    });
}

pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(fmi2cs_test_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

pub fn guid() -> CString {
    CString::new(Toy::fmi2_xml().guid()).unwrap()
}

/// Raw instantiate with the given arguments.
pub fn instantiate_raw(
    name: Option<&str>,
    ty: fmi2Type,
    guid: Option<&CStr>,
    resources: Option<&str>,
    cb: Option<&fmi2CallbackFunctions>,
    logging_on: bool,
) -> fmi2Component {
    let name = name.map(|n| CString::new(n).unwrap());
    let res = resources.map(|r| CString::new(r).unwrap());
    // SAFETY: all pointers are NULL or valid for the call.
    unsafe {
        fmi2Instantiate(
            name.as_ref().map_or(std::ptr::null(), |n| n.as_ptr()),
            ty,
            guid.map_or(std::ptr::null(), |g| g.as_ptr()),
            res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
            cb.map_or(std::ptr::null(), |c| c as *const _),
            0,
            logging_on as fmi2Boolean,
        )
    }
}

/// A toy instance with a safe API over the exported C functions.
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
}

// SAFETY (test): instances may move between threads; the Log is Sync.
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn new(name: &str) -> Fmu {
        Self::with_logging(name, false)
    }
    pub fn with_logging(name: &str, on: bool) -> Fmu {
        let log = Box::new(Log::default());
        let cb = callbacks(&log);
        let g = guid();
        let c = instantiate_raw(
            Some(name),
            fmi2Type_fmi2CoSimulation,
            Some(&g),
            Some("file:///tmp/toy/resources"),
            Some(&cb),
            on,
        );
        assert!(!c.is_null(), "instantiate failed: {:?}", log.texts());
        Fmu { c, log }
    }
    /// Instantiated, experiment [0, stop), initialized.
    pub fn initialized(name: &str) -> Fmu {
        let f = Fmu::new(name);
        assert_eq!(f.setup(0.0, None), OK);
        assert_eq!(f.enter_init(), OK);
        assert_eq!(f.exit_init(), OK);
        f
    }
    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live component.
        unsafe {
            fmi2SetupExperiment(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { fmi2Terminate(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { fmi2Reset(self.c) }
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live component.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    pub fn set_real(&self, vr: &[u32], x: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), x.len());
        // SAFETY: live component, arrays of length vr.len().
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), x.as_ptr()) }
    }
    pub fn get_real(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vr.len()];
        // SAFETY: live component, arrays of length vr.len().
        let s = unsafe { fmi2GetReal(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_real(&[vr]);
        assert_eq!(s, OK, "{:?}", self.log.texts());
        v[0]
    }
    pub fn set_integer(&self, vr: &[u32], x: &[i32]) -> fmi2Status {
        // SAFETY: live component, arrays of length vr.len().
        unsafe { fmi2SetInteger(self.c, vr.as_ptr(), vr.len(), x.as_ptr()) }
    }
    pub fn get_integer(&self, vr: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![-1; vr.len()];
        // SAFETY: live component, arrays of length vr.len().
        let s = unsafe { fmi2GetInteger(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn set_boolean(&self, vr: &[u32], x: &[i32]) -> fmi2Status {
        // SAFETY: live component, arrays of length vr.len().
        unsafe { fmi2SetBoolean(self.c, vr.as_ptr(), vr.len(), x.as_ptr()) }
    }
    pub fn get_boolean(&self, vr: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![-1; vr.len()];
        // SAFETY: live component, arrays of length vr.len().
        let s = unsafe { fmi2GetBoolean(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn set_string(&self, vr: &[u32], x: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = x.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live component, arrays of length vr.len().
        unsafe { fmi2SetString(self.c, vr.as_ptr(), vr.len(), ps.as_ptr()) }
    }
    pub fn get_string(&self, vr: &[u32]) -> (fmi2Status, Vec<String>) {
        let mut out = vec![std::ptr::null(); vr.len()];
        // SAFETY: live component, arrays of length vr.len(); returned strings valid until next call.
        unsafe {
            let s = fmi2GetString(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr());
            let v = out
                .iter()
                .map(|&p| {
                    if p.is_null() {
                        "<NULL>".into()
                    } else {
                        CStr::from_ptr(p).to_string_lossy().into_owned()
                    }
                })
                .collect();
            (s, v)
        }
    }
    pub fn debug_logging(&self, on: bool, cats: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = cats.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live component, array of cats.len() strings.
        unsafe {
            fmi2SetDebugLogging(
                self.c,
                on as i32,
                ps.len(),
                if ps.is_empty() {
                    std::ptr::null()
                } else {
                    ps.as_ptr()
                },
            )
        }
    }
    pub fn get_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: live component.
        unsafe { fmi2GetFMUstate(self.c, s) }
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: live component, state from this FMU.
        unsafe { fmi2SetFMUstate(self.c, s) }
    }
    pub fn free_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: live component, state from this FMU.
        unsafe { fmi2FreeFMUstate(self.c, s) }
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut n = 0usize;
        // SAFETY: live component, state from this FMU, buffer of n bytes.
        unsafe {
            let st = fmi2SerializedFMUstateSize(self.c, s, &mut n);
            if st != OK {
                return (st, vec![]);
            }
            let mut buf = vec![0u8; n];
            let st = fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr().cast(), n);
            (st, buf)
        }
    }
    pub fn deserialize(&self, b: &[u8], s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: live component, buffer of b.len() bytes.
        unsafe { fmi2DeSerializeFMUstate(self.c, b.as_ptr().cast(), b.len(), s) }
    }
    pub fn last_error(&self) -> String {
        self.log
            .0
            .lock()
            .unwrap()
            .iter()
            .rev()
            .find(|m| m.status != OK)
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: live component, freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}
