//! The paper scenario through the C ABI of the packaged FMUs equals the plain-Rust
//! closed loop `uuv::sim::simulate` (same protocol, docs/ARCHITECTURE.md), and the paper's
//! claims hold through the ABI.

use std::time::Instant;
use uuv_fmu_tests::Packaged;

use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::traits::FmiInstance;
use uuv::sim::{Sample, SimConfig, SimResult, simulate};
use uuv_fmu_tests::{
    ClosedLoop, Fmu, OK, controller, diff_runs, paper_instances, plant, status_of,
};

/// Tolerance of the contract (in fact the runs are expected to be bit-identical).
const TOL: f64 = 1e-12;

fn run_abi(mode: i32, cfg: &SimConfig, tag: &str) -> Vec<Sample> {
    let (p, c) = paper_instances(&Fmu::load(plant::ID), &Fmu::load(controller::ID), mode, tag);
    let mut lp = ClosedLoop::new(p, c, cfg.h);
    let start = Instant::now();
    let samples = lp.run(cfg.steps()).unwrap_or_else(|(what, _)| {
        panic!(
            "{what}\nplant log:\n{}\ncontroller log:\n{}",
            lp.plant.log().dump(),
            lp.controller.log().dump()
        )
    });
    eprintln!(
        "{tag}: {} steps through the ABI in {:.2} s",
        cfg.steps(),
        start.elapsed().as_secs_f64()
    );
    assert!(
        lp.plant.log().is_empty(),
        "plant logged: {}",
        lp.plant.log().dump()
    );
    assert!(
        lp.controller.log().is_empty(),
        "controller logged: {}",
        lp.controller.log().dump()
    );
    samples
}

/// The same loop through the importer's own safe instances (`fmi::fmi2::instance::InstanceCS`,
/// default callbacks), not the harness's raw calls.
fn run_importer(mode: i32, cfg: &SimConfig) -> Vec<Sample> {
    let (pf, cf) = (Fmu::load(plant::ID), Fmu::load(controller::ID));
    let mut p: InstanceCS = pf.import().instantiate_cs("plant", false, false).unwrap();
    let mut c: InstanceCS = cf
        .import()
        .instantiate_cs("controller", false, false)
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut p, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut p).unwrap();
    FmiInstance::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    assert_eq!(
        status_of(c.set_integer(&[controller::vr::MODE], &[mode])),
        OK
    );
    FmiInstance::exit_initialization_mode(&mut c).unwrap();
    let mut lp = ClosedLoop::new(p, c, cfg.h);
    lp.run(cfg.steps())
        .unwrap_or_else(|(what, _)| panic!("{what}"))
}

/// Prints the differences; returns the fields beyond [`TOL`].
fn compare(label: &str, abi: &[Sample], lib: &SimResult) -> Vec<String> {
    assert_eq!(
        abi.len(),
        lib.samples.len(),
        "{label}: number of samples t_0..t_N"
    );
    let d = diff_runs(abi, &lib.samples);
    eprintln!(
        "{label}: max |ABI - library| = {:e} over {} samples; entries not bit-identical: {}; per field: {:?}",
        d.max_abs(),
        abi.len(),
        d.unequal(),
        d.fields
    );
    ["eta", "tau", "e", "s", "eta_d", "eta_dot", "eta_ddot"]
        .into_iter()
        .filter_map(|name| {
            let (max, _) = d.field(name);
            (max > TOL).then(|| format!("{label}: max |{name}_ABI - {name}_lib| = {max:e}"))
        })
        .collect()
}

fn late_rms(samples: &[Sample]) -> [f64; 5] {
    SimResult {
        samples: samples.to_vec(),
    }
    .metrics()
    .late_rms
}

struct Runs {
    ft_cfg: SimConfig,
    pd_cfg: SimConfig,
    ft_abi: Vec<Sample>,
    pd_abi: Vec<Sample>,
}

fn runs() -> Runs {
    let ft_cfg = SimConfig::paper_ftdsmc();
    let pd_cfg = SimConfig::paper_pd();
    Runs {
        ft_abi: run_abi(controller::MODE_FTDSMC, &ft_cfg, "FTDSMC"),
        pd_abi: run_abi(controller::MODE_PD, &pd_cfg, "PD"),
        ft_cfg,
        pd_cfg,
    }
}

/// The issue-3 contract: the ABI runs equal `uuv::sim::simulate` within 1e-12 (absolute) in
/// every recorded eta, tau, e, s (and eta_d, eta_dot, eta_ddot); in fact bit for bit (this
/// needs `uuv::sim` to evaluate the outputs at the slaves' own time fl(t_(k-1) + h), as the
/// FMUs do: before that change tau differed by 3.3e-12). The paper's claims hold on the
/// series recorded through the ABI.
#[test]
fn abi_runs_equal_uuv_sim_simulate_and_meet_the_paper_claims() {
    let r = runs();
    let ft_lib = simulate(&r.ft_cfg).unwrap();
    let pd_lib = simulate(&r.pd_cfg).unwrap();
    let mut beyond = compare("FTDSMC", &r.ft_abi, &ft_lib);
    beyond.extend(compare("PD", &r.pd_abi, &pd_lib));
    assert!(
        beyond.is_empty(),
        "ABI vs uuv::sim::simulate beyond {TOL:e}: {beyond:?}"
    );
    for (label, abi, lib) in [("FTDSMC", &r.ft_abi, &ft_lib), ("PD", &r.pd_abi, &pd_lib)] {
        let d = diff_runs(abi, &lib.samples);
        assert_eq!(d.unequal(), 0, "{label}: not bit-identical: {:?}", d.fields);
    }

    let ft = late_rms(&r.ft_abi);
    let pd = late_rms(&r.pd_abi);
    eprintln!("late RMS through the ABI: FTDSMC {ft:?}, PD {pd:?}");
    for i in 0..5 {
        assert!(
            ft[i] < 1e-4,
            "FTDSMC axis {i}: late RMS {:e} >= 1e-4",
            ft[i]
        );
        assert!(
            pd[i] >= 50.0 * ft[i],
            "axis {i}: PD late RMS {:e} is not >= 50 x FTDSMC {:e}",
            pd[i],
            ft[i]
        );
    }
    assert_eq!(ft, ft_lib.metrics().late_rms);
    assert_eq!(pd, pd_lib.metrics().late_rms);
}

#[test]
fn the_importers_own_instances_give_the_same_run() {
    for (mode, cfg, label) in [
        (controller::MODE_FTDSMC, SimConfig::paper_ftdsmc(), "FTDSMC"),
        (controller::MODE_PD, SimConfig::paper_pd(), "PD"),
    ] {
        let via_importer = run_importer(mode, &cfg);
        let d = diff_runs(&via_importer, &simulate(&cfg).unwrap().samples);
        assert_eq!(
            d.unequal(),
            0,
            "{label} (importer instances): {:?}",
            d.fields
        );
    }
}
