//! The packaged thruster FMU (`uuv_thrusters`) through its C ABI, driven alone by a
//! command that sweeps from within the T200 limits to well beyond them. Its FMU state
//! restores bit for bit (on the same instance, and serialized into a fresh one), instances on
//! threads give the bits of sequential ones, and the outputs are the library's
//! (`uuv::thrusters::Thrusters`) bit for bit.

use uuv::Vector5;
use uuv::thrusters::{ThrusterConfig, Thrusters};
use uuv_fmu_tests::Fmu;
use uuv_fmu_tests::{FmuState, Instance, OK, Packaged, consecutive, thrusters};

const H: f64 = 1e-3;
const STEPS: usize = 3000;
const SAVE_K: usize = 1500;
/// tau, thrust, power, alpha, roll_moment: 16 consecutive outputs.
const OUTPUTS: usize = 16;

/// The command at step k: from well within the limits to several times beyond them.
fn command(k: usize) -> [f64; 5] {
    let t = k as f64 * H;
    std::array::from_fn(|i| {
        let scale = if i < 3 { 150.0 } else { 15.0 };
        scale * t * (3.0 * t + i as f64).sin()
    })
}

fn instance(fmu: &Fmu, name: &str, failed: i32) -> Instance {
    let i = fmu.instantiate(name);
    i.expect_ok(i.enter_init(0.0, None), "enter init");
    i.expect_ok(
        i.set_integer(&[thrusters::vr::THRUSTER_FAILED], &[failed]),
        "thruster_failed",
    );
    i.expect_ok(i.exit_init(), "exit init");
    i
}

/// Steps `from .. to` with [`command`], returning the outputs read before each step and after
/// the last.
fn drive(i: &Instance, from: usize, to: usize) -> Vec<[f64; OUTPUTS]> {
    let (cmd_vrs, out_vrs) = (
        consecutive::<5>(thrusters::vr::TAU_CMD),
        consecutive::<OUTPUTS>(thrusters::vr::TAU),
    );
    let mut out = Vec::with_capacity(to - from + 1);
    for k in from..to {
        let mut o = [0.0; OUTPUTS];
        assert_eq!(i.get_real(&out_vrs, &mut o), OK, "{}", i.log().dump());
        out.push(o);
        assert_eq!(i.set_real(&cmd_vrs, &command(k)), OK);
        assert_eq!(i.do_step(k as f64 * H, H), OK, "{}", i.log().dump());
    }
    let mut o = [0.0; OUTPUTS];
    assert_eq!(i.get_real(&out_vrs, &mut o), OK);
    out.push(o);
    out
}

fn bits(x: &[[f64; OUTPUTS]]) -> Vec<u64> {
    x.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn the_fmu_gives_the_librarys_bits_and_saturates() {
    let fmu = Fmu::load(thrusters::ID);
    for failed in [0, 3] {
        let got = drive(&instance(&fmu, "lib", failed), 0, STEPS);
        let mut config = ThrusterConfig::default();
        if failed > 0 {
            config.failed[failed as usize - 1] = true;
        }
        let mut lib = Thrusters::new(config).unwrap();
        let mut alpha = 1.0;
        let mut saturated = 0;
        for (k, o) in got.iter().enumerate() {
            let out = lib.outputs(alpha);
            let mut want = [0.0; OUTPUTS];
            want[..5].copy_from_slice(out.tau.as_slice());
            want[5..13].copy_from_slice(&out.thrust);
            (want[13], want[14], want[15]) = (out.power, out.alpha, out.roll);
            assert_eq!(bits(&[*o]), bits(&[want]), "failed = {failed}, step {k}");
            if k < STEPS {
                alpha = lib
                    .step(&Vector5::from(command(k)), k as f64 * H, H)
                    .unwrap()
                    .alpha;
                saturated += usize::from(alpha < 1.0);
            }
        }
        assert!(
            saturated > 500,
            "failed = {failed}: only {saturated} saturated steps"
        );
        if failed > 0 {
            assert!(got.iter().all(|o| o[5 + failed as usize - 1] == 0.0));
        }
    }
}

#[test]
fn fmu_state_restores_bit_exactly_and_survives_serialization() {
    let fmu = Fmu::load(thrusters::ID);
    let reference = drive(&instance(&fmu, "ref", 0), 0, STEPS);

    let a = instance(&fmu, "a", 0);
    drive(&a, 0, SAVE_K);
    let mut saved = FmuState::NULL;
    a.expect_ok(a.get_fmu_state(&mut saved), "fmi2GetFMUstate");
    let after_save = drive(&a, SAVE_K, STEPS);
    assert_eq!(bits(&after_save), bits(&reference[SAVE_K..]));

    a.expect_ok(a.set_fmu_state(saved), "fmi2SetFMUstate");
    assert_eq!(bits(&drive(&a, SAVE_K, STEPS)), bits(&reference[SAVE_K..]));

    let blob = a.serialize_fmu_state(saved).unwrap();
    let fresh = instance(&fmu, "fresh", 0);
    let mut d = FmuState::NULL;
    fresh.expect_ok(
        fresh.deserialize_fmu_state(&blob, &mut d),
        "fmi2DeSerializeFMUstate",
    );
    fresh.expect_ok(fresh.set_fmu_state(d), "fmi2SetFMUstate");
    assert_eq!(
        bits(&drive(&fresh, SAVE_K, STEPS)),
        bits(&reference[SAVE_K..])
    );
    for (i, mut s) in [(&a, saved), (&fresh, d)] {
        i.expect_ok(i.free_fmu_state(&mut s), "fmi2FreeFMUstate");
    }
    eprintln!(
        "thrusters: FMU state of {} B restores bit for bit",
        blob.len()
    );
}

#[test]
fn instances_on_threads_give_the_sequential_bits() {
    let fmu = Fmu::load(thrusters::ID);
    let sequential: Vec<Vec<u64>> = (0..4)
        .map(|f| bits(&drive(&instance(&fmu, "seq", f), 0, STEPS)))
        .collect();
    let threaded: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|f| {
                let fmu = fmu.clone();
                s.spawn(move || bits(&drive(&instance(&fmu, "thread", f), 0, STEPS)))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, threaded);
}
