//! Checks of the packaged FMUs through their C ABI (instantiation, independence of
//! instances, initialization mode, unknown value references, panics, exported symbols).

use fmu_host::workspace::fmu_test_path;
use object::{Object, ObjectSymbol};
use uuv::Vector5;
use uuv::control::Measurement;
use uuv::sim::{Sample, SimConfig, simulate};
use uuv_fmu_tests::Packaged;
use uuv_fmu_tests::Vectors;
use uuv_fmu_tests::{
    ClosedLoop, DISCARD, ERROR, FATAL, FMI2_CS_FUNCTIONS, Fmu, FmuState, Instance, OK,
    PANIC_ON_STEP_INSTANCE_NAME, controller, diff_runs, paper_instances, plant, status_name,
};

fn both() -> [Fmu; 2] {
    [Fmu::load(plant::ID), Fmu::load(controller::ID)]
}

/// The test build of both FMUs (target/fmu-test: with the `test-hooks` feature).
fn both_test_build() -> [Fmu; 2] {
    [plant::ID, controller::ID].map(|id| Fmu::load_path(&fmu_test_path(id)))
}

#[test]
fn a_wrong_guid_gives_null_and_a_log_message() {
    for fmu in both() {
        let mut args = fmu.args("wrong-guid");
        args.guid = Some("{00000000-0000-0000-0000-000000000000}".to_owned());
        let log = match fmu.instantiate_with(args) {
            Ok(_) => panic!("{}: fmi2Instantiate accepted a wrong GUID", fmu.id()),
            Err(log) => log,
        };
        let msgs = log.messages();
        assert!(!msgs.is_empty(), "{}: NULL but nothing logged", fmu.id());
        assert!(
            msgs.iter().any(|m| m.status == ERROR
                && m.text().contains("GUID")
                && m.text().contains("{00000000-0000-0000-0000-000000000000}")),
            "{}: no error message naming the GUID: {}",
            fmu.id(),
            log.dump()
        );
        assert_eq!(msgs[0].instance.as_deref(), Some("wrong-guid"));
        // The right GUID works (the XML and the binary agree).
        fmu.instantiate("right-guid").free();
    }
}

/// A plant/controller pair with non-default parameters: disturbance at half scale, a
/// non-zero initial pose, and the given controller mode.
fn custom_pair(p: &Fmu, c: &Fmu, mode: i32, eta_0: [f64; 5], tag: &str) -> (Instance, Instance) {
    let pi = p.instantiate(&format!("plant-{tag}"));
    assert_eq!(pi.enter_init(0.0, None), OK);
    assert_eq!(pi.set_reals(plant::vr::ETA_0, &eta_0), OK);
    assert_eq!(pi.set_real(&[plant::vr::DISTURBANCE_SCALE], &[0.5]), OK);
    assert_eq!(pi.exit_init(), OK);
    let ci = c.instantiate(&format!("controller-{tag}"));
    assert_eq!(ci.enter_init(0.0, None), OK);
    assert_eq!(ci.set_integer(&[controller::vr::MODE], &[mode]), OK);
    assert_eq!(ci.exit_init(), OK);
    (pi, ci)
}

const STEPS: usize = 3000;

#[test]
fn two_instances_of_each_fmu_in_one_process_are_independent() {
    let [p, c] = both();
    let a_eta0 = [0.5, -0.3, 0.2, 0.05, -0.1];
    let b_eta0 = [0.0; 5];
    let alone = |mode, eta0, tag| {
        let (pi, ci) = custom_pair(&p, &c, mode, eta0, tag);
        ClosedLoop::new(pi, ci, 1e-3).run(STEPS).unwrap()
    };
    let a_alone = alone(controller::MODE_FTDSMC, a_eta0, "a-alone");
    let b_alone = alone(controller::MODE_PD, b_eta0, "b-alone");

    // Interleaved: both pairs alive at once in the same libraries, stepped alternately.
    let (pa, ca) = custom_pair(&p, &c, controller::MODE_FTDSMC, a_eta0, "a");
    let (pb, cb) = custom_pair(&p, &c, controller::MODE_PD, b_eta0, "b");
    let mut a = ClosedLoop::new(pa, ca, 1e-3);
    let mut b = ClosedLoop::new(pb, cb, 1e-3);
    let (mut ra, mut rb): (Vec<Sample>, Vec<Sample>) = (Vec::new(), Vec::new());
    for _ in 0..STEPS {
        ra.push(*a.step().unwrap());
        rb.push(*b.step().unwrap());
    }
    ra.push(*a.sample().unwrap());
    rb.push(*b.sample().unwrap());

    let da = diff_runs(&ra, &a_alone);
    let db = diff_runs(&rb, &b_alone);
    assert_eq!(da.unequal(), 0, "pair A changed by pair B: {:?}", da.fields);
    assert_eq!(db.unequal(), 0, "pair B changed by pair A: {:?}", db.fields);
    // And the two pairs really are different runs.
    assert!(diff_runs(&ra, &rb).max_abs() > 0.1);
    assert_eq!(ra[0].plant.eta, Vector5::from(a_eta0));
}

#[test]
fn initialization_mode_values_and_outputs() {
    let [p, c] = both();

    // Plant: parameters and inputs set in initialization mode read back; eta = eta_0 there.
    let pi = p.instantiate("plant-init");
    assert_eq!(pi.enter_init(0.0, None), OK);
    let eta0 = [1.0, 2.0, 3.0, 0.1, -0.2];
    assert_eq!(pi.set_reals(plant::vr::ETA_0, &eta0), OK);
    assert_eq!(pi.set_real(&[plant::vr::M], &[20.0]), OK);
    assert_eq!(pi.set_reals(plant::vr::TAU, &[1.0, 2.0, 3.0, 4.0, 5.0]), OK);
    assert_eq!(
        pi.set_boolean(&[plant::vr::DISTURBANCE_ENABLED], &[false]),
        OK
    );
    assert_eq!(pi.reals::<5>(plant::vr::ETA_0), eta0);
    assert_eq!(pi.real(plant::vr::M), 20.0);
    assert_eq!(pi.reals::<5>(plant::vr::TAU), [1.0, 2.0, 3.0, 4.0, 5.0]);
    assert!(!pi.boolean(plant::vr::DISTURBANCE_ENABLED));
    assert_eq!(
        pi.reals::<5>(plant::vr::ETA),
        eta0,
        "eta in init mode is eta_0"
    );
    assert_eq!(pi.reals::<5>(plant::vr::TAU_D), [0.0; 5], "disturbance off");
    // Changing eta_0 again is seen by the next read (lazy outputs).
    assert_eq!(pi.set_real(&[plant::vr::ETA_0], &[-4.0]), OK);
    assert_eq!(pi.real(plant::vr::ETA), -4.0);
    assert_eq!(pi.exit_init(), OK);
    assert_eq!(pi.real(plant::vr::ETA), -4.0);

    // Controller: the first-sample output of the paper run, computed in initialization mode.
    let first = simulate(&SimConfig {
        t_end: 0.0,
        ..SimConfig::paper_ftdsmc()
    })
    .unwrap()
    .samples[0];
    let ci = c.instantiate("controller-init");
    assert_eq!(ci.enter_init(0.0, None), OK);
    assert_eq!(
        ci.set_integer(&[controller::vr::MODE], &[controller::MODE_FTDSMC]),
        OK
    );
    assert_eq!(ci.integer(controller::vr::MODE), controller::MODE_FTDSMC);
    let meas: Vec<f64> = [first.plant.eta, first.plant.eta_dot, first.plant.eta_ddot]
        .iter()
        .flat_map(|v| v.iter().copied())
        .collect();
    assert_eq!(ci.set_reals(controller::vr::ETA, &meas), OK);
    assert_eq!(
        ci.reals::<15>(controller::vr::ETA).as_slice(),
        meas.as_slice()
    );
    assert_eq!(ci.vector5(controller::vr::TAU), first.control.tau);
    assert_eq!(ci.vector5(controller::vr::E), first.control.e);
    assert_eq!(ci.vector5(controller::vr::S), first.control.s);
    assert_eq!(ci.vector5(controller::vr::ETA_D), first.control.eta_d);

    // Another measurement, and PD: still the library's output at the first sample.
    let m = Measurement {
        eta: Vector5::from([0.3, -0.2, 0.1, 0.02, -0.05]),
        eta_dot: Vector5::from([0.1, 0.0, -0.1, 0.0, 0.01]),
        eta_ddot: Vector5::zeros(),
    };
    let cfg = SimConfig::paper_pd();
    let expected = cfg
        .controller
        .output(
            &cfg.controller.initial_state(),
            &m,
            &cfg.reference.sample(0.0),
        )
        .unwrap();
    assert_eq!(
        ci.set_integer(&[controller::vr::MODE], &[controller::MODE_PD]),
        OK
    );
    assert_eq!(ci.set_reals(controller::vr::ETA, m.eta.as_slice()), OK);
    assert_eq!(
        ci.set_reals(controller::vr::ETA_DOT, m.eta_dot.as_slice()),
        OK
    );
    assert_eq!(
        ci.set_reals(controller::vr::ETA_DDOT, m.eta_ddot.as_slice()),
        OK
    );
    assert_eq!(ci.vector5(controller::vr::TAU), expected.tau);
    assert_eq!(ci.vector5(controller::vr::E), expected.e);
    assert_eq!(ci.exit_init(), OK);
    assert_eq!(ci.vector5(controller::vr::TAU), expected.tau);
    assert!(pi.log().is_empty() && ci.log().is_empty());
}

#[test]
fn unknown_value_references_are_errors_naming_the_reference() {
    let [p, c] = both();
    for (fmu, n_real) in [(&p, plant::N_REALS), (&c, controller::N_REALS)] {
        let i = fmu.instantiate("unknown-vr");
        // Each error puts the instance in the Error state (FMI 2.0 section 2.1.3): a reset and
        // a new initialization mode before the next case. Nothing is written on an error.
        let again = || {
            assert_eq!(i.reset(), OK);
            assert_eq!(i.enter_init(0.0, None), OK);
        };
        assert_eq!(i.enter_init(0.0, None), OK);
        // vr n_real is one past the last Real.
        let mut x = [7.0];
        assert_eq!(i.get_real(&[n_real], &mut x), ERROR);
        assert_eq!(x, [7.0], "nothing written on error");
        assert!(i.log().contains(&n_real.to_string()), "{}", i.log().dump());
        again();
        assert_eq!(i.set_real(&[0, 4_000_000], &[0.0, 0.0]), ERROR);
        assert!(i.log().contains("4000000"), "{}", i.log().dump());
        again();
        let mut k = [0];
        assert_eq!(i.get_integer(&[77], &mut k), ERROR);
        again();
        assert_eq!(i.set_integer(&[77], &[1]), ERROR);
        again();
        let mut b = [false];
        assert_eq!(i.get_boolean(&[55], &mut b), ERROR);
        assert!(i.log().contains("55"), "{}", i.log().dump());
        again();
        let (s, _) = i.get_string(&[0]);
        assert_eq!(s, ERROR, "neither FMU has String variables");
        // After a reset the instance initializes and steps as a fresh one.
        again();
        assert_eq!(i.exit_init(), OK);
        assert_eq!(i.do_step(0.0, 1e-3), OK);
        assert_eq!(i.get_real(&[n_real], &mut x), ERROR);
        assert_eq!(
            i.do_step(1e-3, 1e-3),
            ERROR,
            "after an error the simulation cannot go on"
        );
        assert!(
            i.log().contains("illegal call sequence (state Error)"),
            "{}",
            i.log().dump()
        );
        assert!(
            i.log().messages().iter().all(|m| m.status == ERROR),
            "{}",
            i.log().dump()
        );
    }
}

#[test]
fn a_panic_inside_a_model_is_fatal_and_the_host_survives() {
    // fmi2-export makes an instance with this exact name panic inside fmi2DoStep, in the test
    // build only (the binaries users get have no test hook: tests/binaries.rs).
    assert_eq!(PANIC_ON_STEP_INSTANCE_NAME, "__fmi2cs_panic_on_step__");
    for fmu in both_test_build() {
        let bystander = fmu.instantiate("bystander");
        bystander.init(0.0);
        let i = fmu.instantiate(PANIC_ON_STEP_INSTANCE_NAME);
        i.init(0.0);
        let s = i.do_step(0.0, 1e-3);
        assert_eq!(
            s,
            FATAL,
            "{}: {} instead of fmi2Fatal",
            fmu.id(),
            status_name(s)
        );
        assert!(
            i.log().contains_with_status(FATAL, "panic"),
            "{}: no fatal message naming the panic: {}",
            fmu.id(),
            i.log().dump()
        );
        // After fmi2Fatal only fmi2FreeInstance is allowed; other calls are refused.
        let mut x = [0.0];
        let s = i.get_real(&[0], &mut x);
        assert!(s == ERROR || s == FATAL, "{}", status_name(s));
        let s = i.do_step(0.0, 1e-3);
        assert!(s == ERROR || s == FATAL, "{}", status_name(s));
        i.free();
        // The process and the other instance of the same library are fine.
        assert_eq!(bystander.do_step(0.0, 1e-3), OK);
        assert_eq!(bystander.do_step(1e-3, 1e-3), OK);
        assert!(bystander.log().is_empty(), "{}", bystander.log().dump());
    }
}

#[test]
fn a_discarded_step_keeps_the_last_good_state() {
    // The plant at pitch close to 90 degrees with a large pitch rate cannot step.
    let p = Fmu::load(plant::ID);
    let i = p.instantiate("singular");
    assert_eq!(i.enter_init(0.0, None), OK);
    assert_eq!(
        i.set_reals(plant::vr::ETA_0, &[0.0, 0.0, 0.0, 1.5, 0.0]),
        OK
    );
    assert_eq!(
        i.set_reals(plant::vr::NU_0, &[0.0, 0.0, 0.0, 50.0, 0.0]),
        OK
    );
    // a pitch rate beyond the default nu_max[4] = 10 rad/s
    assert_eq!(i.set_reals(plant::vr::NU_MAX + 3, &[100.0]), OK);
    assert_eq!(i.exit_init(), OK);
    let eta = i.reals::<5>(plant::vr::ETA);
    let mut t = 0.0;
    let mut s = OK;
    for _ in 0..100 {
        s = i.do_step(t, 1e-2);
        if s != OK {
            break;
        }
        t += 1e-2;
    }
    assert_eq!(s, DISCARD, "{}: {}", status_name(s), i.log().dump());
    assert!(
        i.log().contains_with_status(DISCARD, "step"),
        "{}",
        i.log().dump()
    );
    let last = i.reals::<5>(plant::vr::ETA);
    assert!(last.iter().all(|x| x.is_finite()), "{last:?}");
    assert!(t == 0.0 || last != eta);
    let (st, lst) = i.get_real_status(uuv_fmu_tests::sys::fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!(st, OK);
    assert!((lst - t).abs() < 1e-12, "last successful time {lst} vs {t}");
}

#[test]
fn every_fmi2_and_fmi3_function_resolves_and_nothing_else_is_exported() {
    for fmu in both() {
        let so = fmu.library_path();
        // dlopen + dlsym of the 34 names of fmi2Functions.h and the 75 of fmi3Functions.h.
        // SAFETY: loading the FMU's library runs no initializers of consequence (Rust cdylib).
        let lib = unsafe { libloading::Library::new(&so) }.expect("dlopen");
        for name in FMI2_CS_FUNCTIONS
            .iter()
            .chain(&uuv_fmu_tests::fmi3::FMI3_FUNCTIONS)
        {
            // SAFETY: only the address is looked up, not called.
            let sym = unsafe { lib.get::<*const ()>(name.as_bytes()) };
            assert!(sym.is_ok(), "{}: {name} not exported", fmu.id());
        }
        // The importer's binding resolved every function too.
        let b = fmu.binding();
        assert!(b.fmi2DoStep.is_ok() && b.fmi2GetStringStatus.is_ok());

        // ELF dynamic symbol table: the defined, global symbols are exactly the 34 (44 with
        // Model Exchange) + 75 (one library serves the FMI 2.0 and the FMI 3.0 archive).
        let data = std::fs::read(&so).unwrap();
        let elf = object::File::parse(&*data).expect("ELF");
        let mut exported: Vec<String> = elf
            .dynamic_symbols()
            .filter(|s| !s.is_undefined() && s.is_global())
            .map(|s| s.name().unwrap().to_owned())
            .collect();
        exported.sort();
        // The plant also exports the 10 FMI 2.0 Model Exchange functions.
        let me: &[&str] = if fmu.id() == plant::ID {
            &uuv_fmu_tests::FMI2_ME_FUNCTIONS
        } else {
            &[]
        };
        let mut expected: Vec<String> = FMI2_CS_FUNCTIONS
            .iter()
            .chain(me)
            .chain(&uuv_fmu_tests::fmi3::FMI3_FUNCTIONS)
            .map(|s| s.to_string())
            .collect();
        expected.sort();
        assert_eq!(exported, expected, "{}: dynamic symbols", fmu.id());
        for s in elf.dynamic_symbols().filter(|s| !s.is_undefined()) {
            let n = s.name().unwrap();
            assert!(
                n.is_empty() || n.starts_with("fmi2") || n.starts_with("fmi3"),
                "{}: defined dynamic symbol {n} (kind {:?})",
                fmu.id(),
                s.kind()
            );
        }
    }
}

#[test]
fn version_and_types_platform() {
    for fmu in both() {
        // SAFETY: no arguments; the strings are static.
        let (v, tp) = unsafe {
            (
                std::ffi::CStr::from_ptr(fmu.binding().fmi2GetVersion()),
                std::ffi::CStr::from_ptr(fmu.binding().fmi2GetTypesPlatform()),
            )
        };
        assert_eq!(v.to_str().unwrap(), "2.0");
        assert_eq!(tp.to_str().unwrap(), "default");
    }
}

#[test]
fn fmu_state_round_trip_through_the_harness() {
    let [p, c] = both();
    let (pi, ci) = paper_instances(&p, &c, controller::MODE_FTDSMC, "-state");
    let mut lp = ClosedLoop::new(pi, ci, 1e-3);
    lp.run(499).unwrap();
    let (mut sp, mut sc) = (FmuState::NULL, FmuState::NULL);
    assert_eq!(lp.plant.get_fmu_state(&mut sp), OK);
    assert_eq!(lp.controller.get_fmu_state(&mut sc), OK);
    assert!(!sp.is_null() && !sc.is_null());
    let (k, t_state) = (lp.k, lp.t_state);
    let first = lp.run(500).unwrap();

    // Restore the in-memory states and replay.
    assert_eq!(lp.plant.set_fmu_state(sp), OK);
    assert_eq!(lp.controller.set_fmu_state(sc), OK);
    (lp.k, lp.t_state) = (k, t_state);
    let again = lp.run(500).unwrap();
    assert_eq!(diff_runs(&first, &again).unequal(), 0);

    // Serialize, free, deserialize into new handles, restore, replay.
    let bp = lp.plant.serialize_fmu_state(sp).unwrap();
    let bc = lp.controller.serialize_fmu_state(sc).unwrap();
    assert_eq!(lp.plant.free_fmu_state(&mut sp), OK);
    assert_eq!(lp.controller.free_fmu_state(&mut sc), OK);
    assert!(sp.is_null() && sc.is_null());
    let (mut dp, mut dc) = (FmuState::NULL, FmuState::NULL);
    assert_eq!(lp.plant.deserialize_fmu_state(&bp, &mut dp), OK);
    assert_eq!(lp.controller.deserialize_fmu_state(&bc, &mut dc), OK);
    assert_eq!(lp.plant.set_fmu_state(dp), OK);
    assert_eq!(lp.controller.set_fmu_state(dc), OK);
    (lp.k, lp.t_state) = (k, t_state);
    let third = lp.run(500).unwrap();
    assert_eq!(diff_runs(&first, &third).unequal(), 0);
    // A plant blob is not a controller state.
    let mut x = FmuState::NULL;
    assert_eq!(lp.controller.deserialize_fmu_state(&bp, &mut x), ERROR);
    assert_eq!(lp.plant.free_fmu_state(&mut dp), OK);
    assert_eq!(lp.controller.free_fmu_state(&mut dc), OK);
}
