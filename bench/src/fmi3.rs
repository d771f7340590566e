//! The FMI 3.0 side of the benchmarks: value references by the FMI 3.0 rule, instances, the
//! single-FMU steps and the closed loop through the FMI 3.0 C ABI, next to the FMI 2.0 ones
//! of the crate root.

use super::*;
use fmi3_cs::fmu_core::VarType;
use fmi3_cs::vrs::fmi3_vr;

/// The FMI 3.0 value references of the Float64 variables whose (first) elements have core vrs
/// `firsts` (`fmi3_cs::vrs`: one reference per array).
const fn float64s<const N: usize>(firsts: [u32; N]) -> [u32; N] {
    let mut out = [0u32; N];
    let mut i = 0;
    while i < N {
        out[i] = fmi3_vr(VarType::Real, firsts[i]);
        i += 1;
    }
    out
}

/// FMI 3.0: the same values as [`PLANT_OUT`], [`PLANT_TAU`], [`CONTROLLER_IN`] and
/// [`CONTROLLER_OUT`], one value reference per 5-vector (20, 5, 15 and 20 values).
pub const PLANT_OUT3: [u32; 4] = float64s([
    plant_vr::ETA,
    plant_vr::ETA_DOT,
    plant_vr::ETA_DDOT,
    plant_vr::NU,
]);
pub const PLANT_TAU3: [u32; 1] = float64s([plant_vr::TAU]);
pub const CONTROLLER_IN3: [u32; 3] = float64s([
    controller_vr::ETA,
    controller_vr::ETA_DOT,
    controller_vr::ETA_DDOT,
]);
pub const CONTROLLER_OUT3: [u32; 4] = float64s([
    controller_vr::TAU,
    controller_vr::E,
    controller_vr::S,
    controller_vr::ETA_D,
]);

/// Both FMUs through their FMI 3.0 functions (the same `.so` files as [`Fmus`]), loaded once.
pub struct Fmus3 {
    pub plant: Fmu3,
    pub controller: Fmu3,
}

impl Fmus3 {
    pub fn load() -> Result<Fmus3, String> {
        Ok(Fmus3 {
            plant: Fmu3::load("uuv_plant")?,
            controller: Fmu3::load("uuv_controller")?,
        })
    }
}

/// [`plant_instance`] through FMI 3.0.
pub fn plant_instance3<'a>(
    fmu: &'a Fmu3,
    name: &str,
    stop: Option<f64>,
    max_step: Option<f64>,
) -> Result<Instance3<'a>, String> {
    let mut p = fmu.instantiate(name)?;
    p.enter_initialization_mode(0.0, stop)
        .map_err(|e| e.to_string())?;
    if let Some(m) = max_step {
        p.set_float64(&float64s([plant_vr::MAX_STEP]), &[m])
            .map_err(|e| e.to_string())?;
    }
    p.exit_initialization_mode().map_err(|e| e.to_string())?;
    Ok(p)
}

/// [`controller_instance`] through FMI 3.0.
pub fn controller_instance3<'a>(
    fmu: &'a Fmu3,
    name: &str,
    stop: Option<f64>,
    mode: Mode,
) -> Result<Instance3<'a>, String> {
    let mut c = fmu.instantiate(name)?;
    c.enter_initialization_mode(0.0, stop)
        .map_err(|e| e.to_string())?;
    c.set_int32(
        &[fmi3_vr(VarType::Integer, controller_vr::MODE)],
        &[mode as i32],
    )
    .map_err(|e| e.to_string())?;
    c.exit_initialization_mode().map_err(|e| e.to_string())?;
    Ok(c)
}

/// [`FmuPlant`] through FMI 3.0: `fmi3SetFloat64(tau)`, `fmi3DoStep`,
/// `fmi3GetFloat64(eta, eta_dot, eta_ddot, nu)` (4 value references, 20 values).
pub struct FmuPlant3<'a> {
    pub inst: Instance3<'a>,
    pub out: [f64; 20],
    pub k: u64,
    pub h: f64,
}

impl<'a> FmuPlant3<'a> {
    pub fn new(fmu: &'a Fmu3, h: f64, max_step: Option<f64>) -> Result<FmuPlant3<'a>, String> {
        Ok(FmuPlant3 {
            inst: plant_instance3(fmu, "plant", None, max_step)?,
            out: [0.0; 20],
            k: 0,
            h,
        })
    }

    #[inline]
    pub fn step(&mut self, tau: &Vector5) -> &[f64; 20] {
        let t = self.k as f64 * self.h;
        self.inst
            .set_float64(&PLANT_TAU3, tau.as_slice())
            .expect("set tau");
        self.inst.do_step(t, self.h).expect("plant step");
        self.k += 1;
        self.inst
            .get_float64(&PLANT_OUT3, &mut self.out)
            .expect("get outputs");
        &self.out
    }
}

/// [`FmuController`] through FMI 3.0: `fmi3SetFloat64(eta, eta_dot, eta_ddot)` (15 values),
/// `fmi3GetFloat64(tau, e, s, eta_d)` (20), `fmi3DoStep`.
pub struct FmuController3<'a> {
    pub inst: Instance3<'a>,
    pub out: [f64; 20],
    pub k: u64,
    pub h: f64,
}

impl<'a> FmuController3<'a> {
    pub fn new(fmu: &'a Fmu3, mode: Mode, h: f64) -> Result<FmuController3<'a>, String> {
        Ok(FmuController3 {
            inst: controller_instance3(fmu, "controller", None, mode)?,
            out: [0.0; 20],
            k: 0,
            h,
        })
    }

    #[inline]
    pub fn step(&mut self, input: &[f64; 15]) -> &[f64; 20] {
        let t = self.k as f64 * self.h;
        self.inst
            .set_float64(&CONTROLLER_IN3, input)
            .expect("set inputs");
        self.inst
            .get_float64(&CONTROLLER_OUT3, &mut self.out)
            .expect("get outputs");
        self.inst.do_step(t, self.h).expect("controller step");
        self.k += 1;
        &self.out
    }
}

/// [`FmuClosedLoop`] through FMI 3.0: the same protocol and the same values, one
/// `fmi3GetFloat64` / `fmi3SetFloat64` per FMU and direction, each 5-vector one value
/// reference (e.g. the plant's outputs: 4 value references, `nValues = 20`).
pub struct FmuClosedLoop3<'a> {
    pub plant: Instance3<'a>,
    pub controller: Instance3<'a>,
    pub p_buf: [f64; 20],
    pub c_buf: [f64; 20],
    pub h: f64,
    pub k: u64,
}

impl<'a> FmuClosedLoop3<'a> {
    /// Instantiated and initialized for a run to `t_end` (the stop time).
    pub fn new(fmus: &'a Fmus3, mode: Mode, t_end: f64) -> Result<FmuClosedLoop3<'a>, String> {
        Ok(FmuClosedLoop3 {
            plant: plant_instance3(&fmus.plant, "plant", Some(t_end), None)?,
            controller: controller_instance3(&fmus.controller, "controller", Some(t_end), mode)?,
            p_buf: [0.0; 20],
            c_buf: [0.0; 20],
            h: H,
            k: 0,
        })
    }

    /// Protocol steps 1-2 at t_k: plant outputs into `p_buf`, controller outputs into `c_buf`.
    #[inline]
    pub fn sample(&mut self) -> Result<(), CallError> {
        self.plant.get_float64(&PLANT_OUT3, &mut self.p_buf)?;
        self.controller
            .set_float64(&CONTROLLER_IN3, &self.p_buf[..15])?;
        self.controller
            .get_float64(&CONTROLLER_OUT3, &mut self.c_buf)
    }

    /// One communication step t_k -> t_k + h. (Inlined into [`run`](Self::run) always,
    /// as LLVM inlines [`FmuClosedLoop::step`] by itself: the two loops have the same shape.)
    #[inline(always)]
    pub fn step(&mut self) -> Result<(), CallError> {
        let t = self.k as f64 * self.h;
        self.sample()?;
        self.plant.set_float64(&PLANT_TAU3, &self.c_buf[..5])?;
        self.plant.do_step(t, self.h)?;
        self.controller.do_step(t, self.h)?;
        self.k += 1;
        Ok(())
    }

    /// `steps` communication steps then the sample at t_N; returns eta(t_N).
    pub fn run(&mut self, steps: u64) -> Result<[f64; 5], CallError> {
        for _ in 0..steps {
            self.step()?;
        }
        self.sample()?;
        let mut eta = [0.0; 5];
        eta.copy_from_slice(&self.p_buf[..5]);
        Ok(eta)
    }
}

/// Runs the FMI 2.0 and the FMI 3.0 closed loop side by side for `steps` steps (and the
/// sample at t_N) and checks that every value exchanged (the plant's 20 outputs, the
/// controller's 20) has the same bits in both at every step.
pub fn fmi3_loop_equals_fmi2(
    fmus: &Fmus,
    fmus3: &Fmus3,
    mode: Mode,
    steps: u64,
) -> Result<(), String> {
    let t_end = steps as f64 * H;
    let mut a = FmuClosedLoop::new(fmus, mode, t_end)?;
    let mut b = FmuClosedLoop3::new(fmus3, mode, t_end)?;
    let bits = |x: &[f64; 20]| x.map(f64::to_bits);
    for k in 0..=steps {
        if k < steps {
            a.step().map_err(|e| e.to_string())?;
            b.step().map_err(|e| e.to_string())?;
        } else {
            a.sample().map_err(|e| e.to_string())?;
            b.sample().map_err(|e| e.to_string())?;
        }
        if bits(&a.p_buf) != bits(&b.p_buf) || bits(&a.c_buf) != bits(&b.c_buf) {
            return Err(format!(
                "{}: FMI 3.0 loop differs from FMI 2.0 at step {k}:\n plant {:?}\n   vs  {:?}\n                  controller {:?}\n   vs  {:?}",
                mode.name(),
                b.p_buf,
                a.p_buf,
                b.c_buf,
                a.c_buf
            ));
        }
    }
    Ok(())
}
