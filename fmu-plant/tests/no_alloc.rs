//! No heap allocation in fmi2SetReal, fmi2DoStep and fmi2GetReal, and in fmi3SetFloat64,
//! fmi3DoStep and fmi3GetFloat64, of the real plant model after the first step (logging
//! off): the in-process hosts `fmi2_cs::host` and `fmi3_cs::host` call the same
//! `fmi2_cs::abi` / `fmi3_cs::abi` functions the exported `fmi2*` / `fmi3*` symbols forward
//! to, under a counting global allocator (one for both: `fmi3_cs::host` re-exports
//! `fmi2_cs::host`'s). (The packaged .so allocates through its own copy of the Rust
//! allocator, i.e. libc malloc, which a host's `#[global_allocator]` cannot see: hence this
//! in-process test.)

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

/// The same through the FMI 3.0 ABI: the plant's vectors are array variables, one value
/// reference each.
mod fmi3 {
    use super::{H, STEPS};
    use fmi3_cs::fmu_core::VarType;
    use fmi3_cs::host::{ERROR, HostInstance, OK, allocations, vrs_of_elements};
    use uuv_plant::{UuvPlant, vr};

    fn fmi3_vrs(first: u32, n: u32) -> Vec<u32> {
        vrs_of_elements::<UuvPlant>(VarType::Real, first, n)
    }

    #[test]
    fn fmi3_set_float64_do_step_get_float64_do_not_allocate_after_the_first_step() {
        let mut p =
            HostInstance::<UuvPlant>::instantiate("plant-no-alloc-fmi3", false).expect("instance");
        assert_eq!(p.enter_initialization_mode(0.0, None), OK);
        let eta_0 = fmi3_vrs(vr::ETA_0, 5);
        assert_eq!(eta_0.len(), 1, "eta_0 is one array variable");
        assert_eq!(p.set_float64(&eta_0, &[0.1, -0.2, 0.3, 0.05, 0.2]), OK);
        assert_eq!(
            p.set_float64(&fmi3_vrs(vr::DISTURBANCE_SCALE, 1), &[0.5]),
            OK
        );
        assert_eq!(p.exit_initialization_mode(), OK);

        let tau_vrs = fmi3_vrs(vr::TAU, 5);
        // eta, eta_dot, eta_ddot, nu, tau_d: every output, five arrays of five.
        let out_vrs = fmi3_vrs(vr::ETA, 25);
        assert_eq!((tau_vrs.len(), out_vrs.len()), (1, 5));
        let mut out = [0.0; 25];
        assert_eq!(p.set_float64(&tau_vrs, &[0.0; 5]), OK);
        assert_eq!(p.do_step(0.0, H), OK);
        assert_eq!(p.get_float64(&out_vrs, &mut out), OK);

        let before = allocations();
        let mut worst = 0.0f64;
        for k in 1..STEPS {
            let t = k as f64 * H;
            let tau = [
                (t).sin(),
                (2.0 * t).cos(),
                0.5,
                -20.0 * out[3] - 5.0 * out[8], // theta, theta_dot
                -2.0 * out[4],
            ];
            assert_eq!(p.set_float64(&tau_vrs, &tau), OK, "set tau at t = {t}");
            let (s, o) = p.do_step_out(t, H);
            assert_eq!(s, OK, "step at t = {t}");
            assert!(
                !o.event_handling_needed && !o.terminate_simulation && !o.early_return,
                "step out-arguments at t = {t}: {o:?}"
            );
            assert_eq!(o.last_successful_time, t + H);
            assert_eq!(p.get_float64(&out_vrs, &mut out), OK, "outputs at t = {t}");
            worst = out.iter().fold(worst, |m, x| m.max(x.abs()));
        }
        let n = allocations() - before;
        eprintln!(
            "plant (FMI 3.0): {n} allocations in {} set/step/get cycles",
            STEPS - 1
        );
        assert_eq!(n, 0, "{n} allocations in {} set/step/get cycles", STEPS - 1);
        assert!(worst.is_finite() && worst > 0.0);
        assert!(p.messages().is_empty(), "{:?}", p.messages());

        // The counter works: an error path formats (allocates) its message, and FMI 3.0 logs
        // errors with logging off.
        let b = allocations();
        assert_eq!(p.set_float64(&tau_vrs, &[f64::NAN; 5]), ERROR);
        assert!(allocations() > b, "the counting allocator counts nothing");
        assert_eq!(p.messages().len(), 1, "{:?}", p.messages());
    }
}
