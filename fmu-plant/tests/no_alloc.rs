//! No heap allocation in fmi2SetReal, fmi2DoStep and fmi2GetReal of the real plant model
//! after the first step: the in-process host `fmi2_cs::host` calls the same `fmi2_cs::abi`
//! functions the exported `fmi2*` symbols forward to, under a counting global allocator.
//! (The packaged .so allocates through its own copy of the Rust allocator, i.e. libc malloc,
//! which a host's `#[global_allocator]` cannot see: hence this in-process test.)

use fmi2_cs::host::{CountingAllocator, HostInstance, OK, allocations};
use uuv_plant::{UuvPlant, vr};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

const STEPS: usize = 2000;
const H: f64 = 1e-3;

fn vrs<const N: usize>(first: u32) -> [u32; N] {
    std::array::from_fn(|i| first + i as u32)
}

#[test]
fn set_real_do_step_get_real_do_not_allocate_after_the_first_step() {
    let mut p = HostInstance::<UuvPlant>::instantiate("plant-no-alloc", false).expect("instance");
    assert_eq!(p.setup_experiment(0.0, None), OK);
    assert_eq!(p.enter_initialization_mode(), OK);
    assert_eq!(
        p.set_real(&vrs::<5>(vr::ETA_0), &[0.1, -0.2, 0.3, 0.05, 0.2]),
        OK
    );
    assert_eq!(p.set_real(&[vr::DISTURBANCE_SCALE], &[0.5]), OK);
    assert_eq!(p.exit_initialization_mode(), OK);

    let tau_vrs = vrs::<5>(vr::TAU);
    // eta, eta_dot, eta_ddot, nu, tau_d: every output (10..35).
    let out_vrs = vrs::<25>(vr::ETA);
    let mut out = [0.0; 25];
    assert_eq!(p.set_real(&tau_vrs, &[0.0; 5]), OK);
    assert_eq!(p.do_step(0.0, H), OK);
    assert_eq!(p.get_real(&out_vrs, &mut out), OK);

    let before = allocations();
    let mut worst = 0.0f64;
    for k in 1..STEPS {
        let t = k as f64 * H;
        // A bounded PD-like force on pitch and yaw keeps the vehicle upright.
        let tau = [
            (t).sin(),
            (2.0 * t).cos(),
            0.5,
            -20.0 * out[3] - 5.0 * out[8], // theta, theta_dot
            -2.0 * out[4],
        ];
        assert_eq!(p.set_real(&tau_vrs, &tau), OK, "set tau at t = {t}");
        assert_eq!(p.do_step(t, H), OK, "step at t = {t}");
        assert_eq!(p.get_real(&out_vrs, &mut out), OK, "outputs at t = {t}");
        worst = out.iter().fold(worst, |m, x| m.max(x.abs()));
    }
    let n = allocations() - before;
    eprintln!(
        "plant: {n} allocations in {} set/step/get cycles",
        STEPS - 1
    );
    assert_eq!(n, 0, "{n} allocations in {} set/step/get cycles", STEPS - 1);
    assert!(worst.is_finite() && worst > 0.0);

    // The counter works: an error path formats (allocates) its message.
    let b = allocations();
    assert_ne!(p.set_real(&[vr::TAU], &[f64::NAN]), OK);
    assert!(allocations() > b, "the counting allocator counts nothing");
}
