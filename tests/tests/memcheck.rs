//! Issue 5b: a short C-ABI session for `scripts/valgrind-check` (valgrind memcheck must report
//! 0 errors and 0 bytes definitely or indirectly lost). It also runs as an ordinary test.
//!
//! Both FMUs are loaded through the importer (unzipped into a temporary directory, dlopen'ed),
//! then: a closed loop of 1000 steps, misuse (unknown vrs, NaN, NULL arrays, bad steps,
//! illegal call sequences, unknown log categories), logging on, FMU state get / update /
//! set / serialize / deserialize (also corrupted blobs) / free, a discarded step, reset and
//! re-initialization, the panic-on-step instance (fmi2Fatal, freed afterwards, with an FMU
//! state held across the panic), and at the end every instance, the libraries and the
//! temporary directories are released. Kept short: valgrind runs it ~50x slower.

use uuv_fmu_tests::{
    ClosedLoop, DISCARD, ERROR, FATAL, Fmu, FmuState, OK, PANIC_ON_STEP_INSTANCE_NAME, controller,
    paper_instances, plant, sys,
};

const STEPS: usize = 1000;
const H: f64 = 1e-3;

fn misuse(fmu: &Fmu) {
    let i = fmu.instantiate(&format!("{}-misuse", fmu.id()));
    // Before initialization: a step, a get and an exit are illegal.
    assert_eq!(i.do_step(0.0, H), ERROR);
    assert_eq!(i.exit_init(), ERROR);
    assert_eq!(i.enter_init(0.0, Some(1.0)), OK);
    assert_eq!(i.enter_init(0.0, None), ERROR, "setup twice");
    assert_eq!(i.get_real(&[9999], &mut [0.0]), ERROR);
    assert_eq!(i.set_real(&[0], &[f64::NAN]), ERROR);
    assert_eq!(i.set_real(&[u32::MAX], &[1.0]), ERROR);
    assert_eq!(i.set_integer(&[77], &[1]), ERROR);
    assert_eq!(i.set_boolean(&[77], &[true]), ERROR);
    assert_eq!(i.set_string(&[0], &["x"]), ERROR);
    let b = i.binding();
    // SAFETY: live component; NULL arrays with nvr > 0 must be rejected.
    unsafe {
        assert_eq!(
            b.fmi2GetReal(i.component(), std::ptr::null(), 3, std::ptr::null_mut()),
            ERROR
        );
        assert_eq!(
            b.fmi2SetReal(i.component(), [0u32].as_ptr(), 1, std::ptr::null()),
            ERROR
        );
        let cat = c"noSuchCategory";
        assert_eq!(
            b.fmi2SetDebugLogging(i.component(), 1, 1, &cat.as_ptr()),
            ERROR
        );
        assert_eq!(
            b.fmi2SetDebugLogging(i.component(), 1, 0, std::ptr::null()),
            OK
        );
    }
    assert_eq!(i.exit_init(), OK);
    assert_eq!(i.do_step(0.0, -1.0), ERROR);
    assert_eq!(i.do_step(0.0, f64::NAN), ERROR);
    assert_eq!(i.do_step(0.5, H), ERROR, "wrong communication point");
    assert_eq!(i.do_step(0.0, 2.0), ERROR, "past the stop time");
    assert_eq!(i.cancel_step(), ERROR);
    assert_eq!(i.do_step(0.0, H), OK, "logging on");
    // A truncated and a foreign FMU-state blob.
    let mut st = FmuState::NULL;
    assert_eq!(i.get_fmu_state(&mut st), OK);
    let blob = i.serialize_fmu_state(st).unwrap();
    let mut other = FmuState::NULL;
    assert_eq!(
        i.deserialize_fmu_state(&blob[..blob.len() / 2], &mut other),
        ERROR
    );
    assert_eq!(
        i.deserialize_fmu_state(b"not a state at all", &mut other),
        ERROR
    );
    assert!(other.is_null());
    assert_eq!(i.free_fmu_state(&mut st), OK);
    assert!(!i.log().is_empty());
    i.free();
}

fn fmu_state_round_trip(p: &Fmu, c: &Fmu) {
    let (pi, ci) = paper_instances(p, c, controller::MODE_FTDSMC, "-state");
    let mut lp = ClosedLoop::new(pi, ci, H);
    lp.run(100).unwrap();
    let (mut sp, mut sc) = (FmuState::NULL, FmuState::NULL);
    assert_eq!(lp.plant.get_fmu_state(&mut sp), OK);
    assert_eq!(lp.controller.get_fmu_state(&mut sc), OK);
    let k = lp.k;
    lp.run(50).unwrap();
    // Update the held states in place, then serialize, deserialize into new and existing.
    assert_eq!(lp.plant.get_fmu_state(&mut sp), OK);
    let bp = lp.plant.serialize_fmu_state(sp).unwrap();
    let bc = {
        let mut tmp = FmuState::NULL;
        assert_eq!(lp.controller.get_fmu_state(&mut tmp), OK);
        let b = lp.controller.serialize_fmu_state(tmp).unwrap();
        assert_eq!(lp.controller.free_fmu_state(&mut tmp), OK);
        b
    };
    let mut dp = FmuState::NULL;
    assert_eq!(lp.plant.deserialize_fmu_state(&bp, &mut dp), OK);
    assert_eq!(
        lp.controller.deserialize_fmu_state(&bc, &mut sc),
        OK,
        "into existing"
    );
    assert_eq!(lp.plant.set_fmu_state(dp), OK);
    assert_eq!(lp.controller.set_fmu_state(sc), OK);
    lp.k = k + 50;
    lp.run(10).unwrap();
    for (inst, st) in [
        (&lp.plant, &mut sp),
        (&lp.plant, &mut dp),
        (&lp.controller, &mut sc),
    ] {
        assert_eq!(inst.free_fmu_state(st), OK);
        assert!(st.is_null());
    }
    // Reset and run again.
    assert_eq!(lp.plant.reset(), OK);
    assert_eq!(lp.controller.reset(), OK);
    lp.plant.init(0.0);
    lp.controller.init(0.0);
    lp.k = 0;
    lp.run(20).unwrap();
    assert_eq!(lp.plant.terminate(), OK);
    assert_eq!(lp.controller.terminate(), OK);
}

fn discard(p: &Fmu) {
    let i = p.instantiate("plant-discard");
    i.init(0.0);
    // A huge pitch moment capsizes the vehicle within a step: fmi2Discard.
    assert_eq!(i.set_real(&[plant::vr::TAU + 3], &[1e9]), OK);
    assert_eq!(i.do_step(0.0, 0.1), DISCARD);
    let (s, terminated) = i.get_boolean_status(sys::fmi2StatusKind_fmi2Terminated);
    assert_eq!((s, terminated), (OK, true));
    assert!(i.reals::<5>(plant::vr::ETA).iter().all(|x| x.is_finite()));
    assert_eq!(i.terminate(), OK);
    i.free();
}

fn panic_instance(fmu: &Fmu) {
    let i = fmu.instantiate(PANIC_ON_STEP_INSTANCE_NAME);
    i.init(0.0);
    let mut st = FmuState::NULL;
    assert_eq!(i.get_fmu_state(&mut st), OK);
    assert_eq!(i.do_step(0.0, H), FATAL);
    assert_eq!(i.do_step(0.0, H), ERROR, "only freeing after fmi2Fatal");
    // Freeing memory after fmi2Fatal must still work (else the host leaks the state).
    assert_eq!(i.free_fmu_state(&mut st), OK, "{}", i.log().dump());
    i.free();
}

/// Keeps the FMU's shared library mapped after the importer's dlclose (RTLD_NODELETE).
///
/// Each FMU builds its model description once, in a `LazyLock` static (about 90 KB per FMU,
/// never dropped: Rust does not run destructors of statics). When the library is unmapped,
/// the only pointers to those blocks vanish with its data segment and valgrind counts them
/// as "definitely lost" although nothing leaks per instance or per call. Pinning the
/// library keeps them "still reachable"; a real leak (an instance, an FMU state, a log
/// message) has no pointer anywhere and is still reported.
fn pin(fmu: &Fmu) {
    let path = std::ffi::CString::new(fmu.library_path().into_os_string().into_encoded_bytes())
        .expect("path without NUL");
    // SAFETY: a NUL-terminated path of a library that is already loaded (no initializers
    // run again); the handle is deliberately never closed.
    let h = unsafe { libc::dlopen(path.as_ptr(), libc::RTLD_NOW | libc::RTLD_NODELETE) };
    assert!(
        !h.is_null(),
        "dlopen({}) failed",
        fmu.library_path().display()
    );
}

#[test]
fn a_c_abi_session_that_valgrind_finds_clean() {
    let (p, c) = (Fmu::load(plant::ID), Fmu::load(controller::ID));
    pin(&p);
    pin(&c);
    {
        let (pi, ci) = paper_instances(&p, &c, controller::MODE_FTDSMC, "-memcheck");
        let samples = ClosedLoop::new(pi, ci, H).run(STEPS).unwrap();
        assert_eq!(samples.len(), STEPS + 1);
    }
    for fmu in [&p, &c] {
        misuse(fmu);
        panic_instance(fmu);
    }
    fmu_state_round_trip(&p, &c);
    discard(&p);
    drop((p, c));
}
