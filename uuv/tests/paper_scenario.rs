//! docs/MODEL.md, "The paper scenario": what a faithful implementation must show.

use uuv::control::{Controller, Ftdsmc, FtdsmcGains, Rho2Source};
use uuv::sim::{ClosedLoop, SimConfig, SimResult, simulate, trajectory_hash};
use uuv::vehicle::VehicleParams;

fn ftdsmc_with(nominal: VehicleParams, rho2: Rho2Source) -> SimConfig {
    let c = Ftdsmc::new(FtdsmcGains::default(), nominal, rho2, None).unwrap();
    SimConfig::paper(Controller::Ftdsmc(c))
}

fn late_rms(r: &SimResult) -> [f64; 5] {
    r.metrics().late_rms
}

fn assert_tracks(r: &SimResult, rms_bound: f64, label: &str) {
    let m = r.metrics();
    for (i, rms) in m.late_rms.iter().enumerate() {
        assert!(
            *rms < rms_bound,
            "{label}: axis {i} late RMS {rms:e} >= {rms_bound:e}"
        );
    }
    println!("{label}: late RMS {:?}", m.late_rms);
}

#[test]
fn ftdsmc_converges_fast_and_tracks_tightly() {
    let r = simulate(&SimConfig::paper_ftdsmc()).unwrap();
    for s in r.samples.iter().filter(|s| s.t >= 3.0) {
        for i in 0..5 {
            assert!(
                s.control.e[i].abs() < 0.02,
                "axis {i}: |e| = {} at t = {}",
                s.control.e[i],
                s.t
            );
        }
    }
    assert_tracks(&r, 1e-4, "FTDSMC, backward difference");
    for tau in r.samples.iter().map(|s| s.control.tau) {
        assert!(tau.iter().all(|x| x.is_finite()));
    }
}

#[test]
fn pd_is_at_least_fifty_times_worse() {
    let f = late_rms(&simulate(&SimConfig::paper_ftdsmc()).unwrap());
    let p = late_rms(&simulate(&SimConfig::paper_pd()).unwrap());
    for i in 0..5 {
        assert!(
            p[i] >= 50.0 * f[i],
            "axis {i}: PD {:e} vs FTDSMC {:e}",
            p[i],
            f[i]
        );
    }
    println!(
        "PD/FTDSMC late RMS ratios: {:?}",
        (0..5).map(|i| p[i] / f[i]).collect::<Vec<_>>()
    );
}

#[test]
fn ftdsmc_is_robust_to_twenty_percent_model_error() {
    for factor in [1.2, 0.8] {
        let nominal = VehicleParams::default().scaled(factor);
        let r = simulate(&ftdsmc_with(nominal, Rho2Source::BackwardDifference)).unwrap();
        assert_tracks(&r, 1e-3, &format!("FTDSMC, nominal x{factor}"));
    }
}

#[test]
fn rho2_sources_meet_their_bounds() {
    let nominal = VehicleParams::default();
    let measured = simulate(&ftdsmc_with(nominal, Rho2Source::MeasuredAcceleration)).unwrap();
    assert_tracks(&measured, 1e-4, "FTDSMC, measured acceleration");
    let levant = simulate(&ftdsmc_with(nominal, Rho2Source::Differentiator)).unwrap();
    assert_tracks(&levant, 1e-3, "FTDSMC, Levant differentiator");
}

#[test]
fn runs_are_bit_identical_and_resumable() {
    for config in [SimConfig::paper_ftdsmc(), SimConfig::paper_pd()] {
        let mut config = config;
        config.t_end = 20.0;
        let a = simulate(&config).unwrap();
        let b = simulate(&config).unwrap();
        assert_eq!(a, b, "two runs differ");

        // Split at t = 10 s: a fresh loop receives the plant and controller states, passed
        // through serde (JSON) as an FMU state save/restore would carry them, and continues.
        let mut first = ClosedLoop::new(config).unwrap();
        let mut samples = Vec::new();
        for _ in 0..config.steps() / 2 {
            samples.push(first.step().unwrap());
        }
        let mut second = ClosedLoop::new(config).unwrap();
        let saved = serde_json::to_string(&first).unwrap();
        let restored: ClosedLoop = serde_json::from_str(&saved).unwrap();
        second.plant.x = restored.plant.x;
        second.controller_state = restored.controller_state;
        second.tau_applied = restored.tau_applied;
        second.k = restored.k;
        second.t_state = restored.t_state;
        assert_eq!(restored, first);
        while second.k < config.steps() {
            samples.push(second.step().unwrap());
        }
        samples.push(second.sample().unwrap());
        assert_eq!(
            samples, a.samples,
            "split run differs from the unbroken run"
        );
    }
}

/// The paper runs, bit for bit. The hashes were recorded at commit 6b240d4, before the
/// angle wrap, anti-windup, step bounds, per-axis mu and nu_max, none of which may change a
/// bit of the paper scenario; and recorded again, deliberately, when the models' sin, cos,
/// exp and tanh moved from the platform's libm (glibc) to the `libm` crate, the same on
/// every platform (uuv/src/math.rs; before: FTDSMC 0xfde7_c006_f245_576b, PD
/// 0x4368_ad33_cfa7_052f). A deliberate change of its numbers updates them here, once, with
/// the metrics and figures of docs/DEMO.md regenerated. Being the `libm` crate's, these are the bits
/// on linux64, win64 and aarch64 alike.
#[test]
fn the_paper_runs_are_bit_for_bit_the_recorded_ones() {
    for (config, expect) in [
        (SimConfig::paper_ftdsmc(), 0x4436_e715_3530_be83_u64),
        (SimConfig::paper_pd(), 0xda76_93c6_55f9_e0f9),
    ] {
        let r = simulate(&config).unwrap();
        assert_eq!(r.samples.len(), 100_001);
        assert_eq!(
            trajectory_hash(&r.samples),
            expect,
            "{:?}",
            config.controller
        );
    }
}
