//! The paper's closed loop through the C ABI of the packaged FMI 3.0 FMUs equals
//! `uuv::sim::simulate` (and so the FMI 2.0 FMUs) bit for bit, through the harness's raw
//! calls and through the `fmi` crate's own FMI 3 instances.

use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use uuv::sim::{Sample, SimConfig, simulate};
use uuv_fmu_tests::Packaged;
use uuv_fmu_tests::fmi3::{CoreVariables, Fmu3, VarType, paper_instances3};
use uuv_fmu_tests::{
    ClosedLoop, CsSlave, DISCARD, ERROR, OK, Status, WARNING, controller, diff_runs, plant,
};

fn run_harness(mode: i32, cfg: &SimConfig, tag: &str) -> Vec<Sample> {
    let (p, c) = paper_instances3(
        &Fmu3::load(plant::ID),
        &Fmu3::load(controller::ID),
        mode,
        tag,
    );
    let mut lp = ClosedLoop::new(p, c, cfg.h);
    let samples = lp.run(cfg.steps()).unwrap_or_else(|(what, _)| {
        panic!(
            "{what}\nplant log:\n{}\ncontroller log:\n{}",
            lp.plant.log().dump(),
            lp.controller.log().dump()
        )
    });
    assert!(
        lp.plant.log().is_empty(),
        "plant: {}",
        lp.plant.log().dump()
    );
    assert!(
        lp.controller.log().is_empty(),
        "controller: {}",
        lp.controller.log().dump()
    );
    samples
}

/// The importer's safe instance, with the FMU's value references for element runs.
struct Importer<'a> {
    inst: InstanceCS,
    fmu: &'a Fmu3,
}

fn status(r: Result<fmi::fmi3::Fmi3Res, fmi::fmi3::Fmi3Error>) -> Status {
    use fmi::fmi3::{Fmi3Error, Fmi3Res};
    match r {
        Ok(Fmi3Res::OK) => OK,
        Ok(Fmi3Res::Warning) => WARNING,
        Err(Fmi3Error::Discard) => DISCARD,
        Err(_) => ERROR,
    }
}

impl CsSlave for Importer<'_> {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let v = self.fmu.vrs_of_elements(VarType::Real, vrs[0], vrs.len());
        status(self.inst.set_float64(&v, values))
    }
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let v = self.fmu.vrs_of_elements(VarType::Real, vrs[0], vrs.len());
        status(self.inst.get_float64(&v, out))
    }
    fn step(&mut self, t: f64, h: f64) -> Status {
        let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        let s = status(
            self.inst
                .do_step(t, h, true, &mut ev, &mut term, &mut early, &mut last),
        );
        assert!(
            !ev && !term && !early && last == t + h,
            "fmi3DoStep out-arguments"
        );
        s
    }
}

fn run_importer(mode: i32, cfg: &SimConfig) -> Vec<Sample> {
    let (pf, cf) = (Fmu3::load(plant::ID), Fmu3::load(controller::ID));
    let mut p = pf
        .import()
        .instantiate_cs("plant", false, false, false, false, &[])
        .unwrap();
    let mut c = cf
        .import()
        .instantiate_cs("controller", false, false, false, false, &[])
        .unwrap();
    Common::enter_initialization_mode(&mut p, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut p).unwrap();
    Common::enter_initialization_mode(&mut c, None, 0.0, None).unwrap();
    c.set_int32(&[cf.vr("mode")], &[mode]).unwrap();
    Common::exit_initialization_mode(&mut c).unwrap();
    let mut lp = ClosedLoop::new(
        Importer { inst: p, fmu: &pf },
        Importer { inst: c, fmu: &cf },
        cfg.h,
    );
    lp.run(cfg.steps())
        .unwrap_or_else(|(what, _)| panic!("{what}"))
}

#[test]
fn fmi3_runs_equal_uuv_sim_bit_for_bit() {
    for (mode, cfg, label) in [
        (controller::MODE_FTDSMC, SimConfig::paper_ftdsmc(), "FTDSMC"),
        (controller::MODE_PD, SimConfig::paper_pd(), "PD"),
    ] {
        let lib = simulate(&cfg).unwrap();
        let abi = run_harness(mode, &cfg, label);
        assert_eq!(abi.len(), lib.samples.len());
        let d = diff_runs(&abi, &lib.samples);
        assert_eq!(d.unequal(), 0, "{label} (FMI 3.0 harness): {:?}", d.fields);
    }
}

#[test]
fn the_fmi_crates_fmi3_instances_give_the_same_run() {
    for (mode, cfg, label) in [
        (controller::MODE_FTDSMC, SimConfig::paper_ftdsmc(), "FTDSMC"),
        (controller::MODE_PD, SimConfig::paper_pd(), "PD"),
    ] {
        let via_importer = run_importer(mode, &cfg);
        let d = diff_runs(&via_importer, &simulate(&cfg).unwrap().samples);
        assert_eq!(
            d.unequal(),
            0,
            "{label} (fmi crate FMI 3 instances): {:?}",
            d.fields
        );
    }
}
