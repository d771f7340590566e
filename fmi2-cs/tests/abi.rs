//! The exported C functions of the toy model, called through their C signatures.
#![allow(unsafe_code)]

mod support;
use fmi2_cs::sys::*;
use std::ffi::CString;
use std::ptr;
use support::*;

#[test]
fn types_platform_and_version() {
    // SAFETY: no arguments; static strings.
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetTypesPlatform())
                .to_str()
                .unwrap(),
            "default"
        );
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(),
            "2.0"
        );
    }
}

#[test]
fn instantiate_rejections() {
    let log = Log::default();
    let cb = callbacks(&log);
    let g = guid();
    let cs = fmi2Type_fmi2CoSimulation;
    // NULL callbacks, NULL logger: NULL without logging (nowhere to log)
    assert!(instantiate_raw(Some("a"), cs, Some(&g), None, None, false).is_null());
    let mut no_logger = cb;
    no_logger.logger = None;
    assert!(instantiate_raw(Some("a"), cs, Some(&g), None, Some(&no_logger), false).is_null());
    assert_eq!(log.len(), 0);
    // NULL / empty name
    assert!(instantiate_raw(None, cs, Some(&g), None, Some(&cb), false).is_null());
    assert!(log.contains("instance name is NULL or empty"));
    assert!(instantiate_raw(Some(""), cs, Some(&g), None, Some(&cb), false).is_null());
    // GUID mismatch / NULL
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    assert!(instantiate_raw(Some("a"), cs, Some(&wrong), None, Some(&cb), false).is_null());
    assert!(log.contains("GUID mismatch"));
    assert!(instantiate_raw(Some("a"), cs, None, None, Some(&cb), false).is_null());
    assert!(log.contains("GUID is NULL"));
    // Model Exchange
    assert!(
        instantiate_raw(
            Some("a"),
            fmi2Type_fmi2ModelExchange,
            Some(&g),
            None,
            Some(&cb),
            false
        )
        .is_null()
    );
    assert!(log.contains("Co-Simulation only"));
    assert!(
        log.take()
            .iter()
            .all(|m| m.status == ERROR && m.category == "logStatusError")
    );
    // resource location forms never crash
    for r in [
        None,
        Some("file:/x"),
        Some("file:///x/"),
        Some("file://localhost/x%20y"),
        Some("garbage"),
        Some(""),
    ] {
        let c = instantiate_raw(Some("a"), cs, Some(&g), r, Some(&cb), false);
        assert!(!c.is_null());
        // SAFETY: live component, freed once.
        unsafe { fmi2FreeInstance(c) };
    }
    // the callbacks struct may die after instantiate: it is copied
    let c = {
        let tmp = callbacks(&log);
        instantiate_raw(Some("copy"), cs, Some(&g), None, Some(&tmp), false)
    };
    // SAFETY: live component.
    unsafe {
        assert_eq!(fmi2Reset(c), OK);
        fmi2FreeInstance(c);
        fmi2FreeInstance(ptr::null_mut()); // no-op
    }
}

#[test]
fn null_component() {
    let vr = [U];
    let mut x = [0.0];
    // SAFETY: NULL component is explicitly handled.
    unsafe {
        assert_eq!(fmi2DoStep(ptr::null_mut(), 0.0, 0.1, 0), ERROR);
        assert_eq!(
            fmi2GetReal(ptr::null_mut(), vr.as_ptr(), 1, x.as_mut_ptr()),
            ERROR
        );
        assert_eq!(
            fmi2SetReal(ptr::null_mut(), vr.as_ptr(), 1, x.as_ptr()),
            ERROR
        );
        assert_eq!(fmi2Reset(ptr::null_mut()), ERROR);
        assert_eq!(
            fmi2SetDebugLogging(ptr::null_mut(), 1, 0, ptr::null()),
            ERROR
        );
    }
}

#[test]
fn illegal_call_sequences_change_nothing() {
    let f = Fmu::new("seq");
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert!(
        f.log
            .contains("fmi2DoStep: illegal call sequence (state Instantiated)")
    );
    assert_eq!(f.exit_init(), ERROR);
    assert_eq!(f.get_real(&[Y]).0, ERROR);
    assert_eq!(f.terminate(), ERROR);
    assert_eq!(f.setup(0.0, Some(1.0)), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.enter_init(), ERROR);
    assert_eq!(f.setup(0.0, None), ERROR);
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert_eq!(f.exit_init(), OK);
    // SAFETY: live component.
    assert_eq!(unsafe { fmi2CancelStep(f.c) }, ERROR);
    assert!(
        f.log
            .contains("fmi2CancelStep: illegal call sequence (state StepComplete)")
    );
    assert_eq!(f.step(0.0, 0.5), OK);
    assert_eq!(f.terminate(), OK);
    assert_eq!(f.step(0.5, 0.1), ERROR);
    assert_eq!(f.set_real(&[U], &[1.0]), ERROR);
    // gets still work after terminate
    assert_eq!(f.get_real(&[U, Y]).0, OK);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.get_real(&[Y]).0, ERROR);
}

#[test]
fn argument_checks_are_all_or_nothing() {
    let f = Fmu::new("args");
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    // unknown vr, with vr of another type
    let (s, _) = f.get_real(&[U, 99]);
    assert_eq!(s, ERROR);
    assert!(
        f.last_error()
            .contains("fmi2GetReal: unknown Real value reference 99"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.get_integer(&[1]).0, ERROR);
    assert!(f.last_error().contains("unknown Integer value reference 1"));
    // NULL arrays with nvr > 0; nvr = 0 with NULL is fine
    // SAFETY: live component; NULL arrays are handled.
    unsafe {
        assert_eq!(fmi2SetReal(f.c, ptr::null(), 1, [1.0].as_ptr()), ERROR);
        assert!(f.last_error().contains("NULL"));
        assert_eq!(fmi2GetReal(f.c, [U].as_ptr(), 1, ptr::null_mut()), ERROR);
        assert_eq!(fmi2SetReal(f.c, ptr::null(), 0, ptr::null()), OK);
    }
    // a good value followed by a bad one: nothing is written
    assert_eq!(f.set_real(&[U, T], &[3.0, 0.0]), ERROR);
    assert!(
        f.last_error().contains("`T` (vr 2): value 0 must be > 0"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.real(U), 0.0);
    assert_eq!(f.set_real(&[U, K], &[3.0, 11.0]), ERROR);
    assert!(
        f.last_error()
            .contains("`k` (vr 3): value 11 outside [0, 10]"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.set_real(&[U], &[f64::NAN]), ERROR);
    assert!(
        f.last_error()
            .contains("`u` (vr 0): value NaN is not finite")
    );
    assert_eq!(f.set_real(&[X0], &[f64::INFINITY]), ERROR);
    assert_eq!(f.set_real(&[Y], &[1.0]), ERROR);
    assert!(f.last_error().contains("`y` (vr 1) is an output"));
    assert_eq!(f.real(U), 0.0);
    assert_eq!(f.real(K), 0.5);
    // integers
    assert_eq!(f.set_integer(&[SUBSTEPS], &[4]), ERROR);
    assert!(
        f.last_error()
            .contains("`substeps` (vr 0): value 4 outside [1, 3]")
    );
    assert_eq!(f.set_integer(&[SUBSTEPS], &[0]), ERROR);
    assert_eq!(f.set_integer(&[SUBSTEPS], &[3]), OK);
    assert_eq!(f.get_integer(&[SUBSTEPS]), (OK, vec![3]));
    // booleans: any non-zero is true
    assert_eq!(f.set_boolean(&[FEEDTHROUGH], &[0]), OK);
    assert_eq!(f.get_boolean(&[FEEDTHROUGH]), (OK, vec![0]));
    assert_eq!(f.set_boolean(&[FEEDTHROUGH], &[-7]), OK);
    assert_eq!(f.get_boolean(&[FEEDTHROUGH]), (OK, vec![1]));
    assert_eq!(f.set_boolean(&[1], &[1]), ERROR);
    // strings
    assert_eq!(f.get_string(&[LABEL]), (OK, vec!["toy".to_string()]));
    assert_eq!(f.set_string(&[LABEL], &["a % label %s"]), OK);
    assert_eq!(
        f.get_string(&[LABEL, LABEL]),
        (OK, vec!["a % label %s".to_string(); 2])
    );
    // SAFETY: live component; a NULL string element is rejected.
    unsafe {
        assert_eq!(
            fmi2SetString(f.c, [LABEL].as_ptr(), 1, [ptr::null()].as_ptr()),
            ERROR
        );
    }
    // setup experiment checks (new instance: setup is only allowed when instantiated)
    let g = Fmu::new("setup");
    assert_eq!(g.setup(f64::NAN, None), ERROR);
    assert_eq!(g.setup(1.0, Some(1.0)), ERROR);
    assert!(
        g.last_error()
            .contains("stopTime must be finite and > startTime")
    );
    assert_eq!(g.setup(1.0, Some(2.0)), OK);
    // unsupported functions
    // SAFETY: live component; these functions reject without touching the arrays.
    unsafe {
        assert_eq!(
            fmi2GetDirectionalDerivative(
                f.c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut()
            ),
            ERROR
        );
        assert!(f.last_error().contains("providesDirectionalDerivative"));
        assert_eq!(
            fmi2SetRealInputDerivatives(f.c, ptr::null(), 0, ptr::null(), ptr::null()),
            ERROR
        );
    }
}

#[test]
fn non_finite_outputs_are_an_error() {
    let f = Fmu::initialized("nan");
    assert_eq!(f.set_real(&[U], &[12345.0]), OK);
    assert_eq!(f.get_real(&[Y]).0, ERROR);
    assert!(
        f.last_error()
            .contains("output `y` (vr 1) is not available (NaN)"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.set_real(&[U], &[1.0]), OK);
    assert_eq!(f.get_real(&[Y]).0, OK);
}

#[test]
fn parameters_fixed_after_initialization() {
    let f = Fmu::initialized("fixed");
    assert_eq!(f.set_real(&[T], &[2.0]), ERROR);
    assert!(
        f.last_error().contains("`T` (vr 2) is a fixed parameter"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.set_integer(&[SUBSTEPS], &[2]), ERROR);
    assert_eq!(f.set_real(&[U], &[2.0]), OK);
    assert_eq!(f.real(T), 1.0);
}

#[test]
fn constants_are_readable_and_never_settable() {
    let f = Fmu::new("constant");
    // Instantiated: setting a constant is an error (no get yet: gets start in init mode).
    assert_eq!(f.set_real(&[G], &[1.0]), ERROR);
    assert!(
        f.last_error().contains(
            "fmi2SetReal: `g` (vr 7) is a constant (variability=\"constant\") and cannot be set"
        ),
        "{}",
        f.last_error()
    );
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    // All or nothing: the valid u in the same call is not written either.
    assert_eq!(f.set_real(&[U, G], &[3.0, 1.0]), ERROR);
    assert_eq!(f.real(U), 0.0);
    assert_eq!(f.real(G), 9.80665);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.set_real(&[G], &[9.81]), ERROR);
    assert!(f.last_error().contains("`g` (vr 7) is a constant"));
    assert_eq!(f.real(G), 9.80665);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.real(G), 9.80665);
    // The XML declares it as a local constant with its value.
    let xml = <Toy as fmi2_cs::Fmi2Export>::fmi2_xml().xml();
    assert!(
        xml.contains(r#"name="g" valueReference="7""#)
            && xml.contains(r#"causality="local" variability="constant" initial="exact""#),
        "{xml}"
    );
}

#[test]
fn status_functions_follow_the_state_table() {
    use fmi2_cs::sys::{fmi2StatusKind_fmi2LastSuccessfulTime, fmi2StatusKind_fmi2Terminated};
    let f = Fmu::new("status");
    let mut r = 0.0;
    let mut b = 0;
    // SAFETY: live component, valid out pointers.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut r),
            ERROR
        );
    }
    assert!(
        f.log
            .contains("fmi2GetRealStatus: illegal call sequence (state Instantiated)")
    );
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2GetBooleanStatus(f.c, fmi2StatusKind_fmi2Terminated, &mut b),
            ERROR
        );
    }
    assert!(
        f.log
            .contains("fmi2GetBooleanStatus: illegal call sequence (state InitializationMode)")
    );
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(0.0, 0.25), OK);
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut r),
            OK
        );
        assert_eq!(
            fmi2GetBooleanStatus(f.c, fmi2StatusKind_fmi2Terminated, &mut b),
            OK
        );
    }
    assert_eq!((r, b), (0.25, 0));
    // A model error puts the instance in the Error state, where the standard allows no
    // status query (only gets for diagnostics, FMU state, reset, free).
    assert_eq!(f.set_real(&[U], &[-999.0]), OK);
    assert_eq!(f.step(0.25, 0.25), ERROR);
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut r),
            ERROR
        );
    }
    assert!(
        f.log
            .contains("fmi2GetRealStatus: illegal call sequence (state Error)")
    );
    assert_eq!(f.get_real(&[U, X]).0, OK);
    assert_eq!(f.reset(), OK);
}

#[test]
fn fmu_states_can_be_freed_after_a_fatal_error() {
    let f = Fmu::new(fmi2_cs::PANIC_ON_STEP_INSTANCE_NAME);
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    let mut st: fmi2FMUstate = ptr::null_mut();
    // SAFETY: live component, valid out pointer.
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut st), OK);
    }
    assert_eq!(f.step(0.0, 0.1), FATAL);
    // SAFETY: as above; the state came from this FMU.
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut st), ERROR);
        assert_eq!(fmi2SetFMUstate(f.c, st), ERROR);
        assert_eq!(fmi2FreeFMUstate(f.c, &mut st), OK);
    }
    assert!(st.is_null());
}

#[test]
fn lazy_outputs_in_initialization_mode() {
    let f = Fmu::new("lazy");
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.set_real(&[X0, U, K], &[2.0, 4.0, 0.25]), OK);
    assert_eq!(f.get_real(&[Y, X]), (OK, vec![3.0, 2.0]));
    assert_eq!(f.set_real(&[U], &[8.0]), OK);
    assert_eq!(f.real(Y), 4.0);
    assert_eq!(f.set_boolean(&[FEEDTHROUGH], &[0]), OK);
    assert_eq!(f.real(Y), 2.0);
    // a cross-variable failure in initialize: error, still in initialization mode
    assert_eq!(f.set_real(&[X0], &[5000.0]), OK);
    assert_eq!(f.get_real(&[Y]).0, ERROR);
    assert!(
        f.last_error()
            .contains("initialization failed: |x0| = 5000 exceeds xmax")
    );
    assert_eq!(f.exit_init(), ERROR);
    assert_eq!(f.set_real(&[X0], &[1.0]), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.real(X), 1.0);
    // direct feedthrough after initialization
    assert_eq!(f.set_boolean(&[FEEDTHROUGH], &[1]), ERROR); // fixed parameter
    assert_eq!(f.set_real(&[U], &[2.0]), OK);
    assert_eq!(f.real(Y), 1.0);
}

#[test]
fn stepping_and_time_checks() {
    let f = Fmu::new("time");
    assert_eq!(f.setup(1.0, Some(2.0)), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.set_real(&[U], &[1.0]), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(1.0, 0.0), ERROR);
    assert_eq!(f.step(1.0, -0.1), ERROR);
    assert_eq!(f.step(1.0, f64::NAN), ERROR);
    assert!(f.last_error().contains("communicationStepSize"));
    assert_eq!(f.step(1.1, 0.1), ERROR);
    assert!(
        f.last_error().contains(
            "currentCommunicationPoint 1.1 is ahead of the instance time: the instance is at t = 1"
        ),
        "{}",
        f.last_error()
    );
    // accumulated round-off is accepted
    let mut t = 1.0;
    for _ in 0..10 {
        assert_eq!(f.step(t, 0.1), OK, "{:?}", f.log.texts());
        t += 0.1;
    }
    // t is now 1.9999999999999998 or so: the stop time tolerance accepts the end
    assert!((t - 2.0).abs() < 1e-12);
    assert_eq!(f.step(t, 0.1), ERROR);
    assert!(f.last_error().contains("past stopTime 2"));
    let x = f.real(X);
    let expect = 1.0 - 0.9f64.powi(10);
    assert!((x - expect).abs() < 1e-12, "{x} vs {expect}");
    let mut lst = 0.0;
    // SAFETY: live component.
    assert_eq!(
        unsafe { fmi2GetRealStatus(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut lst) },
        OK
    );
    assert!((lst - 2.0).abs() < 1e-12);
}

#[test]
fn discard_and_error_paths() {
    let f = Fmu::new("discard");
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.set_real(&[XMAX, U, T], &[1.0, 100.0, 0.1]), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(0.0, 0.001), OK);
    let good = f.get_real(&[X, Y]).1;
    assert_eq!(f.step(0.001, 1.0), DISCARD);
    let m = f.log.take().into_iter().last().unwrap();
    assert_eq!(
        (m.status, m.category.as_str()),
        (DISCARD, "logStatusDiscard")
    );
    assert!(
        m.text
            .contains("fmi2DoStep: step from t = 0.001 by h = 1 discarded")
    );
    // outputs stay at their last good values; status functions answer
    assert_eq!(f.get_real(&[X, Y]).1, good);
    let (mut st, mut term, mut lst) = (OK, 0, -1.0);
    // SAFETY: live component, valid out pointers.
    unsafe {
        assert_eq!(
            fmi2GetStatus(f.c, fmi2StatusKind_fmi2DoStepStatus, &mut st),
            OK
        );
        assert_eq!(st, DISCARD);
        assert_eq!(
            fmi2GetBooleanStatus(f.c, fmi2StatusKind_fmi2Terminated, &mut term),
            OK
        );
        assert_eq!(term, 1);
        assert_eq!(
            fmi2GetRealStatus(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut lst),
            OK
        );
        assert_eq!(lst, 0.001);
        assert_eq!(
            fmi2GetStatus(f.c, fmi2StatusKind_fmi2PendingStatus, &mut st),
            ERROR
        );
        let mut i = 0;
        assert_eq!(
            fmi2GetIntegerStatus(f.c, fmi2StatusKind_fmi2DoStepStatus, &mut i),
            ERROR
        );
        let mut s = ptr::null();
        assert_eq!(
            fmi2GetStringStatus(f.c, fmi2StatusKind_fmi2PendingStatus, &mut s),
            ERROR
        );
    }
    assert_eq!(f.step(0.001, 0.001), ERROR); // StepFailed: no more steps
    assert_eq!(f.terminate(), OK);

    let g = Fmu::initialized("error");
    // SAFETY: live component.
    unsafe {
        let mut st = OK;
        assert_eq!(
            fmi2GetStatus(g.c, fmi2StatusKind_fmi2DoStepStatus, &mut st),
            ERROR
        );
    }
    assert_eq!(g.set_real(&[U], &[-999.0]), OK);
    assert_eq!(g.step(0.0, 0.1), ERROR);
    assert!(g.last_error().contains("test error trigger"));
    assert_eq!(g.set_real(&[U], &[0.0]), ERROR); // Error state
    assert_eq!(g.get_real(&[X]).0, OK); // readable for debugging
    assert_eq!(g.reset(), OK);
    assert_eq!(g.setup(0.0, None), OK);
}

#[test]
fn fmu_state_round_trip_is_bit_exact() {
    let f = Fmu::initialized("state");
    assert_eq!(f.set_real(&[U], &[1.0]), OK);
    let mut t = 0.0;
    for _ in 0..7 {
        assert_eq!(f.step(t, 0.013), OK);
        t += 0.013;
    }
    let mut s: fmi2FMUstate = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), OK);
    assert!(!s.is_null());
    let run = |f: &Fmu, t0: f64| {
        let mut t = t0;
        let mut out = vec![];
        for i in 0..20 {
            assert_eq!(f.set_real(&[U], &[(i as f64).sin()]), OK);
            out.push(f.real(Y).to_bits());
            assert_eq!(f.step(t, 0.013), OK);
            t += 0.013;
        }
        out.push(f.real(X).to_bits());
        out
    };
    let a = run(&f, t);
    assert_eq!(f.set_state(s), OK);
    let b = run(&f, t);
    assert_eq!(a, b);
    // serialize, deserialize into a fresh state, restore on another instance
    let (st, blob) = f.serialize(s);
    assert_eq!(st, OK);
    let g = Fmu::new("other");
    let mut s2: fmi2FMUstate = ptr::null_mut();
    assert_eq!(g.deserialize(&blob, &mut s2), OK, "{:?}", g.log.texts());
    assert_eq!(g.set_state(s2), OK);
    let c = run(&g, t);
    assert_eq!(a, c);
    // GetFMUstate into an existing state overwrites it in place
    let before = s;
    assert_eq!(f.get_state(&mut s), OK);
    assert_eq!(s, before);
    assert_eq!(f.free_state(&mut s), OK);
    assert!(s.is_null());
    assert_eq!(f.free_state(&mut s), OK);
    assert_eq!(g.free_state(&mut s2), OK);
    // a state taken in initialization mode restores the machine state too
    let h = Fmu::new("init-state");
    assert_eq!(h.setup(0.0, None), OK);
    assert_eq!(h.enter_init(), OK);
    let mut s3 = ptr::null_mut();
    assert_eq!(h.get_state(&mut s3), OK);
    assert_eq!(h.exit_init(), OK);
    assert_eq!(h.set_state(s3), OK);
    assert_eq!(h.step(0.0, 0.1), ERROR);
    assert_eq!(h.exit_init(), OK);
    assert_eq!(h.free_state(&mut s3), OK);
}

#[test]
fn serialized_state_rejections() {
    let f = Fmu::initialized("blob");
    let mut s = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), OK);
    let (_, blob) = f.serialize(s);
    let mut out = ptr::null_mut();
    let mut reject = |b: &[u8], what: &str| {
        assert_eq!(f.deserialize(b, &mut out), ERROR, "{what}");
        assert!(f.last_error().contains(what), "{what}: {}", f.last_error());
        assert!(out.is_null());
    };
    for n in [0, 4, 8, 12, 20, blob.len() - 1] {
        reject(&blob[..n], "truncated");
    }
    let mut b = blob.clone();
    b[0] ^= 1;
    reject(&b, "wrong magic");
    let mut b = blob.clone();
    b[8] = 9;
    reject(&b, "format version 9");
    let mut b = blob.clone();
    b[17] ^= 1; // inside the GUID
    reject(&b, "belongs to another FMU");
    let mut b = blob.clone();
    b.push(0);
    reject(&b, "trailing bytes");
    // one flipped byte anywhere after the GUID (lengths, payload, checksum) is detected
    let guid_len = u32::from_le_bytes(blob[12..16].try_into().unwrap()) as usize;
    let header = 16 + guid_len + 8;
    for i in header..blob.len() {
        let mut b = blob.clone();
        b[i] ^= 0x10;
        let mut o = ptr::null_mut();
        assert_eq!(f.deserialize(&b, &mut o), ERROR, "byte {i}");
        assert!(o.is_null());
    }
    let mut b = blob.clone();
    b[header + 3] ^= 0x01;
    reject(&b, "checksum mismatch");
    // A re-framed blob with a valid checksum (the documented FNV-1a 64).
    let frame = |payload: &[u8]| {
        let mut b = blob[..16 + guid_len].to_vec();
        b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        b.extend_from_slice(payload);
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for &x in &b {
            h = (h ^ u64::from(x)).wrapping_mul(0x0000_0100_0000_01b3);
        }
        b.extend_from_slice(&h.to_le_bytes());
        b
    };
    let payload = blob[header..blob.len() - 8].to_vec();
    assert_eq!(frame(&payload), blob, "framing as documented");
    // a payload with the wrong value counts (GUID, framing and checksum right)
    let mut payload = payload;
    // postcard: machine (1 byte varint), start_time f64, stop_time Option (1 byte: None),
    // time f64, then the reals length varint
    let reals_len_at = 1 + 8 + 1 + 8;
    assert_eq!(payload[reals_len_at], 8);
    payload[reals_len_at] = 7;
    for _ in 0..8 {
        payload.remove(reals_len_at + 1); // drop the 8 bytes of one real
    }
    reject(&frame(&payload), "value counts");
    // garbage payload
    let b = frame(&[0xff, 0xff, 0xff]);
    reject(&b, "corrupt");
    assert_eq!(f.free_state(&mut s), OK);
}

#[test]
fn reset_returns_to_fresh_instance() {
    let f = Fmu::new("reset");
    assert_eq!(f.setup(0.5, Some(3.0)), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.set_real(&[U, X0], &[2.0, 1.0]), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(0.5, 0.5), OK);
    assert_eq!(f.reset(), OK);
    // a reset instance is as after fmi2Instantiate: fmi2SetupExperiment comes first again
    assert_eq!(f.enter_init(), ERROR);
    assert!(
        f.last_error()
            .contains("fmi2SetupExperiment has not been called")
    );
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.get_real(&[U, X0, X]), (OK, vec![0.0, 0.0, 0.0]));
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(0.5, 0.1), ERROR); // time is back to 0
    assert_eq!(f.step(0.0, 100.0), OK); // no stop time any more
}

#[test]
fn debug_logging_categories() {
    let f = Fmu::new("log");
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.log.len(), 0); // logging off: no debug messages
    assert_eq!(
        f.debug_logging(true, &["logEvents", "noSuchCategory"]),
        ERROR
    );
    let m = f.log.take().pop().unwrap();
    assert!(
        m.text
            .contains("fmi2SetDebugLogging: unknown log category \"noSuchCategory\"")
    );
    assert_eq!(m.instance, "log");
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.log.len(), 0); // the failed call enabled nothing
    assert_eq!(f.debug_logging(true, &["logEvents", "logToy"]), OK);
    assert_eq!(f.terminate(), OK);
    let m = f.log.take().pop().unwrap();
    assert_eq!((m.status, m.category.as_str()), (OK, "logEvents"));
    assert!(m.text.contains("terminated"));
    assert_eq!(f.debug_logging(false, &[]), OK);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.log.len(), 0);
    assert_eq!(f.debug_logging(true, &[]), OK);
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert!(f.log.contains("entered initialization mode"));
    // SAFETY: live component; NULL categories with n > 0 is rejected.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, 1, 1, ptr::null()) },
        ERROR
    );
    // logAll enables everything
    let g = Fmu::new("logall");
    assert_eq!(g.debug_logging(true, &["logAll"]), OK);
    assert_eq!(g.setup(0.0, None), OK);
    assert_eq!(g.enter_init(), OK);
    assert!(g.log.contains("entered initialization mode"));
    // loggingOn at instantiation, restored by reset
    let h = Fmu::with_logging("on", true);
    assert_eq!(h.debug_logging(false, &[]), OK);
    assert_eq!(h.reset(), OK);
    assert!(h.log.contains("reset"));
    // a % in a message never reaches the format string (the C logger would crash on %n)
    let s = Fmu::new("percent %s %n %d");
    assert_eq!(s.debug_logging(true, &["%s%n%s%n"]), ERROR);
    let m = s.log.take().pop().unwrap();
    assert_eq!(m.instance, "percent %s %n %d");
    assert!(
        m.text.contains("unknown log category \"%s%n%s%n\""),
        "{}",
        m.text
    );
}

#[test]
fn panic_becomes_fatal() {
    let f = Fmu::initialized(fmi2_cs::PANIC_ON_STEP_INSTANCE_NAME);
    assert_eq!(f.step(0.0, 0.1), FATAL);
    let m = f.log.take().pop().unwrap();
    assert_eq!((m.status, m.category.as_str()), (FATAL, "logStatusFatal"));
    assert!(
        m.text
            .contains("fmi2DoStep: internal error (panic): test panic"),
        "{}",
        m.text
    );
    // only fmi2FreeInstance is allowed now
    assert_eq!(f.reset(), ERROR);
    assert_eq!(f.get_real(&[U]).0, ERROR);
    assert!(
        f.last_error()
            .contains("illegal call sequence (state Fatal)")
    );
    let mut s = ptr::null_mut();
    assert_eq!(f.get_state(&mut s), ERROR);
    // Drop frees it.
}

#[test]
fn instances_are_independent_and_movable() {
    let a = Fmu::initialized("a");
    let b = Fmu::initialized("b");
    assert_eq!(a.set_real(&[U], &[1.0]), OK);
    assert_eq!(a.step(0.0, 1.0), OK);
    assert_eq!(b.real(X), 0.0);
    assert!(a.real(X) > 0.0);
    let a = std::thread::spawn(move || {
        assert_eq!(a.step(1.0, 1.0), OK);
        a
    })
    .join()
    .unwrap();
    assert!(a.real(X) > 0.5);
}
