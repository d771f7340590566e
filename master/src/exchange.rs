//! A Model Exchange FMU as a co-simulation slave: [`ModelExchangeSlave`] integrates it with
//! [`Dopri5`] from one communication point to the next, so [`crate::ClosedLoop`] takes the
//! plant as Model Exchange (FMI 2.0 or 3.0) beside the Co-Simulation controller, as uuvfmu's
//! fmpy master does with CVode (`run_closed_loop(plant_interface="ModelExchange")`).
//!
//! Each communication step is one call of the solver from t_k to t_k + h: the inputs the
//! master set hold over it (tau is piecewise constant, so the first stage is evaluated
//! afresh), every stage is `SetTime`, `SetContinuousStates`, `GetDerivatives`, and every
//! accepted step ends with `CompletedIntegratorStep` at its end point; a terminateSimulation
//! there (the plant's event indicators: pitch bound, nu_max) ends the step with Discard, as
//! the Co-Simulation plant discards a step that ends beyond them. A refused derivative
//! evaluation (Discard or Error from `GetDerivatives`) is a rejected step, retried smaller.

use fmu_host::fmi2::Instance;
use fmu_host::fmi3::Instance3;
use fmu_host::{DISCARD, OK, Status};

use crate::CsSlave;
use crate::solver::Dopri5;

/// The Model Exchange calls the slave makes, over both versions' instances (initialized,
/// in Continuous-Time Mode).
pub trait ExchangeInstance: CsSlave {
    fn number_of_states(&self) -> usize;
    fn set_time(&mut self, t: f64) -> Status;
    fn set_continuous_states(&mut self, x: &[f64]) -> Status;
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Status;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Status;
    /// `CompletedIntegratorStep`: (status, terminateSimulation).
    fn completed_integrator_step(&mut self) -> (Status, bool);
}

/// An FMI 2.0 instance of `fmi2ModelExchange` (its CsSlave `step` is not used).
impl ExchangeInstance for Instance {
    fn number_of_states(&self) -> usize {
        self.fmu().description().num_states()
    }
    fn set_time(&mut self, t: f64) -> Status {
        Instance::set_time(self, t)
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        Instance::set_continuous_states(self, x)
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Status {
        Instance::get_continuous_states(self, x)
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        Instance::get_derivatives(self, dx)
    }
    fn completed_integrator_step(&mut self) -> (Status, bool) {
        let (s, _, terminate) = Instance::completed_integrator_step(self);
        (s, terminate)
    }
}

/// An FMI 3.0 instance of `fmi3InstantiateModelExchange`.
impl ExchangeInstance for Instance3 {
    fn number_of_states(&self) -> usize {
        let (s, n) = Instance3::number_of_continuous_states(self);
        assert_eq!(s, OK, "fmi3GetNumberOfContinuousStates");
        n
    }
    fn set_time(&mut self, t: f64) -> Status {
        Instance3::set_time(self, t)
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        Instance3::set_continuous_states(self, x)
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Status {
        Instance3::get_continuous_states(self, x)
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        Instance3::get_continuous_state_derivatives(self, dx)
    }
    fn completed_integrator_step(&mut self) -> (Status, bool) {
        let (s, _, terminate) = Instance3::completed_integrator_step(self);
        (s, terminate)
    }
}

/// A Model Exchange instance stepped like a co-simulation slave (module docs).
pub struct ModelExchangeSlave<I> {
    pub instance: I,
    pub solver: Dopri5,
    x: Vec<f64>,
    /// Why the last step failed (the solver's or the FMU's reason), None after a good one.
    pub failure: Option<String>,
}

impl<I: ExchangeInstance> ModelExchangeSlave<I> {
    /// `instance` in Continuous-Time Mode (initialized, the event iteration done), the solver
    /// at relative and absolute tolerances `rtol`, `atol`.
    pub fn new(instance: I, rtol: f64, atol: f64) -> Self {
        let n = instance.number_of_states();
        ModelExchangeSlave {
            instance,
            solver: Dopri5::new(n, rtol, atol),
            x: vec![0.0; n],
            failure: None,
        }
    }
}

impl<I: ExchangeInstance> CsSlave for ModelExchangeSlave<I> {
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.instance.set_reals(vrs, values)
    }
    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.instance.get_reals(vrs, out)
    }
    /// Integrates from t to t + h; Discard when the FMU asks to terminate or the solver
    /// cannot go on (the reason in `failure`), the instance then at the last accepted point.
    fn step(&mut self, t: f64, h: f64) -> Status {
        let inst = &mut self.instance;
        let s = inst.get_continuous_states(&mut self.x);
        if s != OK {
            return s;
        }
        // Both closures drive the one instance, one after the other.
        let inst = std::cell::RefCell::new(inst);
        let derivative = |t: f64, x: &[f64], dx: &mut [f64]| {
            let mut i = inst.borrow_mut();
            let s = match i.set_time(t) {
                OK => i.set_continuous_states(x),
                s => s,
            };
            match if s == OK { i.get_derivatives(dx) } else { s } {
                OK => Ok(()),
                s => Err(format!(
                    "the derivatives at t = {t} s were refused ({})",
                    fmu_host::status_name(s)
                )),
            }
        };
        let last = std::cell::Cell::new(t);
        let accepted = |t: f64, x: &[f64]| {
            last.set(t);
            let mut i = inst.borrow_mut();
            if i.set_time(t) != OK || i.set_continuous_states(x) != OK {
                return Err(format!("the state at t = {t} s was refused"));
            }
            match i.completed_integrator_step() {
                (OK, false) => Ok(()),
                (_, true) => Err(format!(
                    "the FMU asked to terminate at t = {t} s (an event indicator crossed zero)"
                )),
                (s, _) => Err(format!(
                    "fmiCompletedIntegratorStep at t = {t} s: {}",
                    fmu_host::status_name(s)
                )),
            }
        };
        let r = self
            .solver
            .integrate(t, t + h, &mut self.x, derivative, accepted);
        match r {
            Ok(()) => {
                self.failure = None;
                OK
            }
            Err(e) => {
                // Leave the instance at the last accepted point (a refused stage may have
                // been set last).
                let i = &mut self.instance;
                let _ = (i.set_time(last.get()), i.set_continuous_states(&self.x));
                self.failure = Some(e);
                DISCARD
            }
        }
    }
}
