//! The campaign worker's runs (docs/CAMPAIGN.md): one closed loop per [`RunRequest`] through
//! the packaged FMI 2.0 FMUs, over instances the [`Worker`] keeps from run to run.
//!
//! A run: `fmi2Reset` of the kept instances (the first run instantiates them), then
//! `fmi2SetupExperiment(0, t_end)`, `fmi2EnterInitializationMode`, the request's parameter
//! values by name (typed by the model description), `fmi2ExitInitializationMode`, and
//! round(t_end / h) steps of [`ClosedLoop`] with its last sample, folded into
//! [`uuv::sim::Metrics`] as they come ([`MetricsAccumulator`]: nothing is recorded). The
//! outcome is `ok`, `discarded` (a step returned fmi2Discard: the run left the model's
//! domain, e.g. the vehicle capsized; the message is the FMU's) or `failed` (any other
//! non-OK status, including parameter values the FMU refuses). After a run that did not end
//! OK the next one instantiates afresh, so a broken instance never carries over.
//!
//! A request with `thrusters_fmu` puts that thruster FMU (`uuv_thrusters`, FMI 2.0) between
//! the controller and the plant, with its parameters `thrusters` by name; the worker opens it
//! once and keeps its instance like the others, and the report adds [`ThrusterMetrics`]. A
//! request with `measured` feeds the controller the plant's measured outputs (`eta_meas`,
//! `eta_dot_meas`, `eta_ddot_meas`, found by name) instead of the true ones; its metrics are
//! then those of the true tracking error, eta - eta_d (`uuv::control::tracking_error` of the
//! plant's `eta` and the controller's `eta_d`), not the controller's measured `e`.
//!
//! A run's report depends only on its request: the same request gives the same bits on any
//! worker, after any earlier runs (the tests check this through `uuvfmu campaign`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmu_host::fmi2::{Fmu, Instance};
use fmu_host::{DISCARD, OK, Status, WARNING, status_name};
use serde::{Deserialize, Serialize};
use uuv::control::tracking_error;
use uuv::sim::{Metrics, MetricsAccumulator};
use uuv::thrusters::ThrusterOutputs;

use crate::{ClosedLoop, Coupling, CsSlave};

/// One run, as `uuvfmu campaign` sends it (a JSON line).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRequest {
    /// The caller's name for the run, returned in its report.
    pub run: String,
    /// Simulated time [s] and communication step [s]; round(t_end / h) steps.
    pub t_end: f64,
    pub h: f64,
    /// "gauss-seidel" (default) or "jacobi" (a one-step coupling delay, [`Coupling`]).
    #[serde(default)]
    pub coupling: CouplingName,
    /// Parameter values by the FMI 2.0 model descriptions' names (`m`, `added_mass[1]`,
    /// `mode`, `saturation_enabled`, ...): numbers for Real and Integer variables, true/false
    /// for Boolean ones. Every other parameter keeps its start value.
    #[serde(default)]
    pub plant: BTreeMap<String, serde_json::Value>,
    #[serde(default)]
    pub controller: BTreeMap<String, serde_json::Value>,
    /// The thruster FMU (an FMI 2.0 `uuv_thrusters.fmu`) between the controller and the
    /// plant; none: the controller's tau goes to the plant directly.
    #[serde(default)]
    pub thrusters_fmu: Option<PathBuf>,
    /// The thruster FMU's parameter values by name (`layout`, `thruster_failed`, `tau_lag`,
    /// ...), as for the plant and the controller; only with `thrusters_fmu`.
    #[serde(default)]
    pub thrusters: BTreeMap<String, serde_json::Value>,
    /// Feed the controller the plant's measured outputs `eta_meas`, `eta_dot_meas`,
    /// `eta_ddot_meas` (15 consecutive Reals) instead of the true `eta`..`eta_ddot`.
    #[serde(default)]
    pub measured: bool,
    /// Wire the thruster FMU's `tau_alloc` to the controller's `tau_applied` (and set the
    /// controller's `tau_applied_wired` = true); only with `thrusters_fmu`.
    #[serde(default)]
    pub tau_applied: bool,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CouplingName {
    #[default]
    GaussSeidel,
    Jacobi,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Ok,
    Discarded,
    Failed,
}

/// What a run gives back (a JSON line).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunReport {
    pub run: String,
    pub outcome: Outcome,
    /// Why the run did not end OK: the call, its status and what the FMU logged.
    pub message: Option<String>,
    /// The communication steps completed.
    pub steps: usize,
    /// The run's metrics (only when `ok`).
    pub metrics: Option<Metrics>,
    /// Wall time of the run [s], set-up included.
    pub wall_time: f64,
    /// With the thruster FMU (only when `ok`): its figures of merit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrusters: Option<ThrusterMetrics>,
}

/// A run's thruster figures, as uuvfmu's `results.thruster_metrics` computes them from a
/// recorded fmpy run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThrusterMetrics {
    /// max |thrust| over the thrusters and every sample t_0 .. t_N [N].
    pub max_abs_thrust: f64,
    /// The electrical energy, the power of t_k held over each step: h sum_(k < N) P_k [J].
    pub energy: f64,
    /// The smallest alpha over t_0 .. t_N (1: every command produced in full).
    pub min_alpha: f64,
}

/// [`ThrusterMetrics`] folded sample by sample.
#[derive(Debug, Clone)]
pub struct ThrusterAccumulator {
    h: f64,
    max_abs_thrust: f64,
    power_sum: f64,
    min_alpha: f64,
}

impl ThrusterAccumulator {
    pub fn new(h: f64) -> Self {
        ThrusterAccumulator {
            h,
            max_abs_thrust: 0.0,
            power_sum: 0.0,
            min_alpha: f64::INFINITY,
        }
    }

    /// The outputs of one sample; `stepped`: the plant stepped with them (every sample but
    /// the last).
    pub fn push(&mut self, o: &ThrusterOutputs, stepped: bool) {
        for x in o.thrust {
            self.max_abs_thrust = self.max_abs_thrust.max(x.abs());
        }
        self.min_alpha = self.min_alpha.min(o.alpha);
        if stepped {
            self.power_sum += o.power;
        }
    }

    pub fn metrics(&self) -> ThrusterMetrics {
        ThrusterMetrics {
            max_abs_thrust: self.max_abs_thrust,
            energy: self.power_sum * self.h,
            min_alpha: self.min_alpha,
        }
    }
}

/// A worker's FMUs and the instances it keeps between runs.
pub struct Worker {
    plant: Fmu,
    controller: Fmu,
    instances: Option<(Instance, Instance)>,
    /// The thruster FMU of the last request that named one (reopened when a request names
    /// another file), and its kept instance.
    thruster_fmu: Option<Fmu>,
    thruster_instance: Option<Instance>,
}

/// What a loop gives back: the metrics (and the thruster figures), or the failed call.
type Folded = Result<(Metrics, Option<ThrusterMetrics>), (String, Status)>;

impl Worker {
    /// Loads the two FMI 2.0 FMUs (unpacked once, their libraries loaded once).
    pub fn open(plant: &Path, controller: &Path) -> Result<Worker, String> {
        Ok(Worker {
            plant: Fmu::open(plant)?,
            controller: Fmu::open(controller)?,
            instances: None,
            thruster_fmu: None,
            thruster_instance: None,
        })
    }

    /// Runs one request; never panics on bad values (they are a `failed` report).
    pub fn run(&mut self, req: &RunRequest) -> RunReport {
        let start = Instant::now();
        let (outcome, message, steps, metrics, thrusters) = match self.run_inner(req) {
            Ok((steps, m, t)) => (Outcome::Ok, None, steps, Some(m), t),
            Err(f) => {
                // Start the next run from fresh instances.
                self.instances = None;
                self.thruster_instance = None;
                (f.outcome, Some(f.message), f.steps, None, None)
            }
        };
        RunReport {
            run: req.run.clone(),
            outcome,
            message,
            steps,
            metrics,
            wall_time: start.elapsed().as_secs_f64(),
            thrusters,
        }
    }

    fn run_inner(
        &mut self,
        req: &RunRequest,
    ) -> Result<(usize, Metrics, Option<ThrusterMetrics>), Failure> {
        let n = steps_of(req)?;
        if req.thrusters_fmu.is_none() && !req.thrusters.is_empty() {
            return Err(failed(
                "thruster parameters without thrusters_fmu: no thruster FMU to set them on".into(),
            ));
        }
        if req.thrusters_fmu.is_none() && req.tau_applied {
            return Err(failed(
                "tau_applied without thrusters_fmu: no thruster FMU to take it from".into(),
            ));
        }
        if let Some(path) = &req.thrusters_fmu {
            self.open_thrusters(path)?;
        }
        let (p, c) = self.ready_instances()?;
        let t = match &req.thrusters_fmu {
            Some(_) => Some(self.ready_thrusters()?),
            None => None,
        };
        let mut inits = vec![
            (&p, &req.plant, "plant"),
            (&c, &req.controller, "controller"),
        ];
        if let Some(t) = &t {
            inits.push((t, &req.thrusters, "thrusters"));
        }
        for (inst, values, what) in inits {
            inst.log().clear();
            call(
                inst,
                inst.enter_init(0.0, Some(req.t_end)),
                what,
                "initialization",
            )?;
            set_parameters(inst, values, what)?;
            if req.tau_applied && what == "controller" {
                let wired = BTreeMap::from([("tau_applied_wired".to_owned(), true.into())]);
                set_parameters(inst, &wired, what)?;
            }
            call(inst, inst.exit_init(), what, "fmi2ExitInitializationMode")?;
        }
        let measured = if req.measured {
            Some(measured_block(&p)?)
        } else {
            None
        };
        let coupling = match req.coupling {
            CouplingName::GaussSeidel => Coupling::GaussSeidel,
            CouplingName::Jacobi => Coupling::Jacobi,
        };
        let mut lp = ClosedLoop::new(p, c, req.h).with_coupling(coupling);
        if let Some(first) = measured {
            lp = lp.with_measured(first);
        }
        let (result, steps, log, kept) = match t {
            None => {
                let r = fold(&mut lp, n, req.t_end);
                let log = logs(&[&lp.plant, &lp.controller]);
                (r, lp.k, log, (lp.plant, lp.controller, None))
            }
            Some(t) => {
                let mut lp = lp.with_thrusters(t);
                if req.tau_applied {
                    lp = lp.with_tau_applied();
                }
                let r = fold(&mut lp, n, req.t_end);
                let log = logs(&[&lp.plant, &lp.controller, lp.thrusters.as_ref().unwrap()]);
                (r, lp.k, log, (lp.plant, lp.controller, lp.thrusters))
            }
        };
        match result {
            Ok((m, tm)) => {
                let (plant, controller, thrusters) = kept;
                self.instances = Some((plant, controller));
                if thrusters.is_some() {
                    self.thruster_instance = thrusters;
                }
                Ok((n, m, tm))
            }
            Err((what, status)) => Err(Failure {
                outcome: if status == DISCARD {
                    Outcome::Discarded
                } else {
                    Outcome::Failed
                },
                message: format!("{what}: {log}"),
                steps,
            }),
        }
    }

    /// The thruster FMU at `path`, opened once (again when a request names another file;
    /// its kept instance goes with the old one).
    fn open_thrusters(&mut self, path: &Path) -> Result<(), Failure> {
        if self.thruster_fmu.as_ref().map(|f| f.file()) != Some(path) {
            self.thruster_instance = None;
            self.thruster_fmu = None;
            let fmu = Fmu::open(path).map_err(|e| failed(format!("thrusters_fmu: {e}")))?;
            self.thruster_fmu = Some(fmu);
        }
        Ok(())
    }

    /// The kept instances after fmi2Reset, or new ones.
    fn ready_instances(&mut self) -> Result<(Instance, Instance), Failure> {
        if let Some((p, c)) = self.instances.take()
            && p.reset() == OK
            && c.reset() == OK
        {
            return Ok((p, c));
        }
        Ok((
            instantiate(&self.plant, "plant")?,
            instantiate(&self.controller, "controller")?,
        ))
    }

    /// The kept thruster instance after fmi2Reset, or a new one (after `open_thrusters`).
    fn ready_thrusters(&mut self) -> Result<Instance, Failure> {
        if let Some(t) = self.thruster_instance.take()
            && t.reset() == OK
        {
            return Ok(t);
        }
        let fmu = self.thruster_fmu.as_ref().expect("open_thrusters first");
        instantiate(fmu, "thrusters")
    }
}

fn instantiate(fmu: &Fmu, name: &str) -> Result<Instance, Failure> {
    fmu.instantiate_with(fmu.args(name)).map_err(|log| Failure {
        outcome: Outcome::Failed,
        message: format!("fmi2Instantiate({name}) returned NULL: {}", log.dump()),
        steps: 0,
    })
}

/// Every message the instances logged, joined.
fn logs(instances: &[&Instance]) -> String {
    let texts: Vec<String> = instances.iter().flat_map(|i| i.log().texts()).collect();
    texts.join("; ")
}

/// n steps and the last sample of `lp`, folded into the metrics as they come. With measured
/// outputs the metrics take the true tracking error (see the module docs).
fn fold<T: CsSlave>(lp: &mut ClosedLoop<Instance, Instance, T>, n: usize, t_end: f64) -> Folded {
    let mut acc = MetricsAccumulator::new(t_end);
    let mut thr = lp
        .thrusters
        .as_ref()
        .map(|_| ThrusterAccumulator::new(lp.h));
    let measured = lp.measured_outputs().is_some();
    for k in 0..=n {
        let s = if k < n { lp.step()? } else { lp.sample()? };
        if measured {
            let mut s = *s;
            s.control.e = tracking_error(&s.plant.eta, &s.control.eta_d);
            acc.push(&s);
        } else {
            acc.push(s);
        }
        if let (Some(a), Some(o)) = (thr.as_mut(), lp.thruster_outputs()) {
            a.push(&o, k < n);
        }
    }
    Ok((acc.metrics(), thr.map(|a| a.metrics())))
}

/// The plant's measured block: the value reference of `eta_meas[1]`, after checking that
/// `eta_meas`, `eta_dot_meas`, `eta_ddot_meas` are 15 consecutive Real outputs from it.
fn measured_block(plant: &Instance) -> Result<u32, Failure> {
    let md = plant.fmu().description();
    let mut first = None;
    for (i, base) in ["eta_meas", "eta_dot_meas", "eta_ddot_meas"]
        .iter()
        .enumerate()
    {
        for j in 0..5 {
            let name = format!("{base}[{}]", j + 1);
            let var = md.model_variable_by_name(&name).map_err(|_| {
                failed(format!(
                    "measured: the plant has no variable '{name}' (no measured outputs)"
                ))
            })?;
            let vr = var.value_reference;
            let want = *first.get_or_insert(vr) + (5 * i + j) as u32;
            if !matches!(var.elem, ScalarVariableElement::Real(_))
                || var.causality != Causality::Output
                || vr != want
            {
                return Err(failed(format!(
                    "measured: the plant's '{name}' (vr {vr}) is not the Real output at vr {want} \
                     (eta_meas, eta_dot_meas, eta_ddot_meas must be 15 consecutive Real outputs)"
                )));
            }
        }
    }
    Ok(first.expect("15 names"))
}

struct Failure {
    outcome: Outcome,
    message: String,
    steps: usize,
}

fn failed(message: String) -> Failure {
    Failure {
        outcome: Outcome::Failed,
        message,
        steps: 0,
    }
}

/// round(t_end / h), refusing what is not a whole, positive number of steps.
fn steps_of(req: &RunRequest) -> Result<usize, Failure> {
    let n = (req.t_end / req.h).round();
    if !(req.h > 0.0
        && (1.0..1e9).contains(&n)
        && ((n * req.h - req.t_end).abs() <= 1e-9 * req.t_end))
    {
        return Err(failed(format!(
            "t_end = {} s is not a whole number of steps h = {} s",
            req.t_end, req.h
        )));
    }
    Ok(n as usize)
}

/// OK, or a warning (the call did its work; the FMU said something about it).
fn call(inst: &Instance, s: Status, what: &str, function: &str) -> Result<(), Failure> {
    if s == OK || s == WARNING {
        Ok(())
    } else {
        Err(failed(format!(
            "{what} {function}: {}: {}",
            status_name(s),
            inst.log().texts().join("; ")
        )))
    }
}

/// Sets `values` by name, typed by the model description (Real, Integer, Boolean).
fn set_parameters(
    inst: &Instance,
    values: &BTreeMap<String, serde_json::Value>,
    what: &str,
) -> Result<(), Failure> {
    for (name, value) in values {
        let var = inst
            .fmu()
            .description()
            .model_variable_by_name(name)
            .map_err(|_| failed(format!("{what} has no variable '{name}'")))?;
        let vr = var.value_reference;
        let bad = |kind: &str| failed(format!("{what} '{name}' takes {kind}, got {value}"));
        let s = match &var.elem {
            ScalarVariableElement::Real(_) => {
                let x = value.as_f64().ok_or_else(|| bad("a number"))?;
                inst.set_real(&[vr], &[x])
            }
            ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => {
                let x = value
                    .as_i64()
                    .and_then(|x| i32::try_from(x).ok())
                    .ok_or_else(|| bad("a 32-bit integer"))?;
                inst.set_integer(&[vr], &[x])
            }
            ScalarVariableElement::Boolean(_) => {
                let x = value.as_bool().ok_or_else(|| bad("true or false"))?;
                inst.set_boolean(&[vr], &[x])
            }
            ScalarVariableElement::String => return Err(bad("no value from a campaign")),
        };
        call(inst, s, what, &format!("set '{name}' = {value}"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A request's numbers are Python's repr of each double (the shortest text that reads back
    /// as it); the worker must read back the same double, or the FMUs get a parameter an ulp
    /// off the campaign's (serde_json's default float parser misreads about 1 in 7 of them).
    #[test]
    fn request_numbers_parse_to_the_double_they_print() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = 100.0 + (x >> 11) as f64 / (1u64 << 53) as f64 * 200.0;
            let line =
                format!(r#"{{"run": "r", "t_end": {v:?}, "h": 1e-3, "plant": {{"m": {v:?}}}}}"#);
            let req: RunRequest = serde_json::from_str(&line).unwrap();
            assert_eq!(req.t_end.to_bits(), v.to_bits(), "{v:?}");
            assert_eq!(
                req.plant["m"].as_f64().unwrap().to_bits(),
                v.to_bits(),
                "{v:?}"
            );
        }
        // 207.11728082906714: one the default parser reads as 207.1172808290671.
        let req: RunRequest =
            serde_json::from_str(r#"{"run": "", "t_end": 207.11728082906714, "h": 1}"#).unwrap();
        assert_eq!(req.t_end.to_bits(), 0x4069_e3c0_c3b9_a951);
    }
}
