//! No heap allocation in fmi2SetReal, fmi2DoStep and fmi2GetReal, and in fmi3SetFloat64,
//! fmi3GetFloat64 and fmi3DoStep, of the real controller model (FTDSMC and PD) after the
//! first step (logging off): the in-process hosts `fmi2_cs::host` and `fmi3_cs::host` call
//! the same `fmi2_cs::abi` / `fmi3_cs::abi` functions the exported `fmi2*` / `fmi3*` symbols
//! forward to, under a counting global allocator (one for both: `fmi3_cs::host` re-exports
//! `fmi2_cs::host`'s). (The packaged .so allocates through libc malloc, which a host's
//! `#[global_allocator]` cannot see: hence this in-process test.)

use fmi2_cs::host::{CountingAllocator, HostInstance, OK, allocations};
use uuv_controller::{MODE_FTDSMC, MODE_PD, UuvController, vr};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

const STEPS: usize = 2000;
const H: f64 = 1e-3;

fn vrs<const N: usize>(first: u32) -> [u32; N] {
    std::array::from_fn(|i| first + i as u32)
}

fn check_mode(mode: i32) {
    let mut c =
        HostInstance::<UuvController>::instantiate("controller-no-alloc", false).expect("instance");
    assert_eq!(c.setup_experiment(0.0, None), OK);
    assert_eq!(c.enter_initialization_mode(), OK);
    assert_eq!(c.set_integer(&[vr::MODE], &[mode]), OK);
    assert_eq!(c.exit_initialization_mode(), OK);

    // eta, eta_dot, eta_ddot (0..15) in; tau, e, s, eta_d (30..50) out.
    let in_vrs = vrs::<15>(vr::ETA);
    let out_vrs = vrs::<20>(vr::TAU);
    let mut inputs = [0.0; 15];
    let mut out = [0.0; 20];
    assert_eq!(c.set_real(&in_vrs, &inputs), OK);
    assert_eq!(c.get_real(&out_vrs, &mut out), OK);
    assert_eq!(c.do_step(0.0, H), OK);

    let before = allocations();
    for k in 1..STEPS {
        let t = k as f64 * H;
        for (i, x) in inputs.iter_mut().enumerate() {
            *x = 0.1 * (t * (i + 1) as f64).sin();
        }
        assert_eq!(c.set_real(&in_vrs, &inputs), OK, "set inputs at t = {t}");
        assert_eq!(c.get_real(&out_vrs, &mut out), OK, "outputs at t = {t}");
        assert_eq!(c.do_step(t, H), OK, "step at t = {t}");
    }
    let n = allocations() - before;
    eprintln!(
        "controller mode {mode}: {n} allocations in {} set/get/step cycles",
        STEPS - 1
    );
    assert_eq!(n, 0, "mode {mode}: {n} allocations in {} cycles", STEPS - 1);
    assert!(out.iter().all(|x| x.is_finite()));
    assert!(out[..5].iter().any(|x| *x != 0.0), "tau stayed zero");

    let b = allocations();
    assert_ne!(c.set_real(&[vr::ETA], &[f64::INFINITY]), OK);
    assert!(allocations() > b, "the counting allocator counts nothing");
}

#[test]
fn ftdsmc_set_get_step_do_not_allocate_after_the_first_step() {
    check_mode(MODE_FTDSMC);
}

#[test]
fn pd_set_get_step_do_not_allocate_after_the_first_step() {
    check_mode(MODE_PD);
}

/// The same through the FMI 3.0 ABI: the controller's vectors are array variables, one
/// value reference each.
mod fmi3 {
    use super::{H, STEPS};
    use fmi3_cs::fmu_core::VarType;
    use fmi3_cs::host::{ERROR, HostInstance, OK, allocations, vrs_of_elements};
    use fmi3_cs::vrs::fmi3_vr;
    use uuv_controller::{MODE_FTDSMC, MODE_PD, UuvController, vr};

    fn check_mode(mode: i32) {
        let mut c = HostInstance::<UuvController>::instantiate("controller-no-alloc-fmi3", false)
            .expect("instance");
        assert_eq!(c.enter_initialization_mode(0.0, None), OK);
        assert_eq!(
            c.set_int32(&[fmi3_vr(VarType::Integer, vr::MODE)], &[mode]),
            OK
        );
        assert_eq!(c.exit_initialization_mode(), OK);

        // eta, eta_dot, eta_ddot in; tau, e, s, eta_d out: three and four arrays of five.
        let in_vrs = vrs_of_elements::<UuvController>(VarType::Real, vr::ETA, 15);
        let out_vrs = vrs_of_elements::<UuvController>(VarType::Real, vr::TAU, 20);
        assert_eq!((in_vrs.len(), out_vrs.len()), (3, 4));
        let mut inputs = [0.0; 15];
        let mut out = [0.0; 20];
        assert_eq!(c.set_float64(&in_vrs, &inputs), OK);
        assert_eq!(c.get_float64(&out_vrs, &mut out), OK);
        assert_eq!(c.do_step(0.0, H), OK);

        let before = allocations();
        for k in 1..STEPS {
            let t = k as f64 * H;
            for (i, x) in inputs.iter_mut().enumerate() {
                *x = 0.1 * (t * (i + 1) as f64).sin();
            }
            assert_eq!(c.set_float64(&in_vrs, &inputs), OK, "set inputs at t = {t}");
            assert_eq!(c.get_float64(&out_vrs, &mut out), OK, "outputs at t = {t}");
            let (s, o) = c.do_step_out(t, H);
            assert_eq!(s, OK, "step at t = {t}");
            assert!(
                !o.event_handling_needed && !o.terminate_simulation && !o.early_return,
                "step out-arguments at t = {t}: {o:?}"
            );
            assert_eq!(o.last_successful_time, t + H);
        }
        let n = allocations() - before;
        eprintln!(
            "controller mode {mode} (FMI 3.0): {n} allocations in {} set/get/step cycles",
            STEPS - 1
        );
        assert_eq!(n, 0, "mode {mode}: {n} allocations in {} cycles", STEPS - 1);
        assert!(out.iter().all(|x| x.is_finite()));
        assert!(out[..5].iter().any(|x| *x != 0.0), "tau stayed zero");
        assert!(c.messages().is_empty(), "{:?}", c.messages());

        let b = allocations();
        assert_eq!(c.set_float64(&in_vrs[..1], &[f64::INFINITY; 5]), ERROR);
        assert!(allocations() > b, "the counting allocator counts nothing");
        assert_eq!(c.messages().len(), 1, "{:?}", c.messages());
    }

    #[test]
    fn fmi3_ftdsmc_set_get_step_do_not_allocate_after_the_first_step() {
        check_mode(MODE_FTDSMC);
    }

    #[test]
    fn fmi3_pd_set_get_step_do_not_allocate_after_the_first_step() {
        check_mode(MODE_PD);
    }
}
