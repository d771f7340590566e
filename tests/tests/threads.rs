//! Issues 5b and 13: instances move between threads. 16 instances (8 closed loops: a plant
//! and a controller each, with different parameters) are stepped on a pool of 8 threads,
//! each loop handed to a different thread at every communication step, and the results are
//! compared bit for bit with the same 8 runs done one after another on one thread: once
//! through the FMI 2.0 ABI, once through the FMI 3.0 ABI (whose sequential runs must also
//! equal the FMI 2.0 ones bit for bit: one model behind two front ends). The same for Model
//! Exchange: 8 plant instances of each version, each integrated (explicit Euler over its
//! derivatives, event indicators read) on a thread of its own, all at once, equal the same
//! runs one after another, and the two versions give the same bits.
//!
//! Moving an instance is sound: `uuv_fmu_tests::Instance` and `fmi3::Instance3` are `Send`
//! (not `Sync`) because the FMUs keep no thread affinity (no thread-locals, no thread-bound
//! handles) and no global mutable state (everything lives in the `fmi2Component` /
//! `fmi3Instance` heap block), and FMI 2.0 and FMI 3.0 (section 2.2.1) only forbid
//! *concurrent* calls on one instance. Here an instance is owned by exactly one thread at a
//! time (it travels by value through channels, which also give the happens-before edge
//! between the last call on the old thread and the first on the new).

use std::collections::HashSet;
use std::sync::mpsc;
use std::thread::{self, ThreadId};
use std::time::{Duration, Instant};
use uuv_fmu_tests::Packaged;

use fmi3_export::vrs::fmi3_vr;
use uuv::sim::Sample;
use uuv_fmu_tests::fmi3::{Fmu3, Instance3, VarType};
use uuv_fmu_tests::{ClosedLoop, CsSlave, Fmu, Instance, Log, OK, controller, diff_runs, plant};

const LOOPS: usize = 8;
const THREADS: usize = 8;
const H: f64 = 1e-3;
/// 2 simulated seconds per loop.
const STEPS: usize = 2000;

/// An instance of either FMI version, as this test needs it.
trait Slave: CsSlave + Send + 'static {
    fn log(&self) -> &Log;
}
impl Slave for Instance {
    fn log(&self) -> &Log {
        Instance::log(self)
    }
}
impl Slave for Instance3 {
    fn log(&self) -> &Log {
        Instance3::log(self)
    }
}

type Loop<S> = ClosedLoop<S, S>;

/// Loop `i`'s parameters: its own initial pose, disturbance scale, reference frequency and
/// control law.
fn params(i: usize) -> ([f64; 5], f64, i32, f64) {
    let x = i as f64;
    let eta_0 = [0.1 * x, -0.05 * x, 0.02 * x, 0.01 * (x - 4.0), -0.03 * x];
    let mode = if i.is_multiple_of(2) {
        controller::MODE_FTDSMC
    } else {
        controller::MODE_PD
    };
    (eta_0, 0.2 + 0.1 * x, mode, 0.2 + 0.05 * x)
}

/// Loop `i` through the FMI 2.0 ABI.
fn make_loop(p: &Fmu, c: &Fmu, i: usize, tag: &str) -> Loop<Instance> {
    let (eta_0, scale, mode, w) = params(i);
    let pi = p.instantiate(&format!("plant-{tag}-{i}"));
    assert_eq!(pi.enter_init(0.0, None), OK);
    assert_eq!(pi.set_reals(plant::vr::ETA_0, &eta_0), OK);
    assert_eq!(pi.set_real(&[plant::vr::DISTURBANCE_SCALE], &[scale]), OK);
    assert_eq!(pi.exit_init(), OK);
    let ci = c.instantiate(&format!("controller-{tag}-{i}"));
    assert_eq!(ci.enter_init(0.0, None), OK);
    assert_eq!(ci.set_integer(&[controller::vr::MODE], &[mode]), OK);
    assert_eq!(ci.set_real(&[controller::vr::W], &[w]), OK);
    assert_eq!(ci.exit_init(), OK);
    ClosedLoop::new(pi, ci, H)
}

/// Loop `i` through the FMI 3.0 ABI (`eta_0` is one array variable).
fn make_loop3(p: &Fmu3, c: &Fmu3, i: usize, tag: &str) -> Loop<Instance3> {
    let (eta_0, scale, mode, w) = params(i);
    let real = |vr| fmi3_vr(VarType::Real, vr);
    let pi = p.instantiate(&format!("plant-{tag}-{i}"));
    assert_eq!(pi.enter_init(0.0, None), OK);
    assert_eq!(pi.set_float64(&[real(plant::vr::ETA_0)], &eta_0), OK);
    assert_eq!(
        pi.set_float64(&[real(plant::vr::DISTURBANCE_SCALE)], &[scale]),
        OK
    );
    assert_eq!(pi.exit_init(), OK);
    let ci = c.instantiate(&format!("controller-{tag}-{i}"));
    assert_eq!(ci.enter_init(0.0, None), OK);
    assert_eq!(
        ci.set_int32(&[fmi3_vr(VarType::Integer, controller::vr::MODE)], &[mode]),
        OK
    );
    assert_eq!(ci.set_float64(&[real(controller::vr::W)], &[w]), OK);
    assert_eq!(ci.exit_init(), OK);
    ClosedLoop::new(pi, ci, H)
}

fn fail<S: Slave>(lp: &Loop<S>, what: &str) -> ! {
    panic!(
        "{what}\nplant log:\n{}\ncontroller log:\n{}",
        lp.plant.log().dump(),
        lp.controller.log().dump()
    )
}

/// A loop travelling between threads with what it recorded so far.
struct Job<S> {
    index: usize,
    lp: Loop<S>,
    samples: Vec<Sample>,
    /// The thread of every step (the plant and the controller of a loop travel together).
    threads: Vec<ThreadId>,
}

/// A fixed-seed permutation of the workers per step (xorshift), so each loop visits many
/// threads in an irregular order rather than a fixed cycle.
fn worker_of(step: usize, index: usize, rng: &mut u64) -> usize {
    if index == 0 {
        *rng ^= *rng << 13;
        *rng ^= *rng >> 7;
        *rng ^= *rng << 17;
    }
    // A rotation by a per-step random offset is a permutation: no two loops share a worker
    // within a step, and a loop changes worker whenever the offset changes.
    (index + step + (*rng % THREADS as u64) as usize) % THREADS
}

/// The 8 loops one after another on this thread.
fn sequential_runs<S: Slave>(make: &impl Fn(usize, &str) -> Loop<S>) -> Vec<Vec<Sample>> {
    (0..LOOPS)
        .map(|i| {
            let mut lp = make(i, "seq");
            lp.run(STEPS).unwrap_or_else(|(what, _)| fail(&lp, &what))
        })
        .collect()
}

/// Runs the 8 loops of `make` sequentially, then moving between 8 threads, and checks that
/// both give the same bits; returns the sequential runs. `api` names the ABI in messages.
fn check_moving_between_threads<S: Slave>(
    api: &str,
    make: impl Fn(usize, &str) -> Loop<S>,
) -> Vec<Vec<Sample>> {
    let start = Instant::now();
    let sequential = sequential_runs(&make);
    let t_seq = start.elapsed();

    let start = Instant::now();
    let (done_tx, done_rx) = mpsc::channel::<Job<S>>();
    let mut to_worker = Vec::new();
    let mut workers = Vec::new();
    for _ in 0..THREADS {
        let (tx, rx) = mpsc::channel::<Job<S>>();
        let done = done_tx.clone();
        to_worker.push(tx);
        workers.push(thread::spawn(move || {
            for mut job in rx {
                job.threads.push(thread::current().id());
                match job.lp.step() {
                    Ok(s) => job.samples.push(*s),
                    Err((what, _)) => fail(&job.lp, &what),
                }
                if done.send(job).is_err() {
                    return;
                }
            }
        }));
    }
    drop(done_tx);

    let mut jobs: Vec<Option<Job<S>>> = (0..LOOPS)
        .map(|i| {
            Some(Job {
                index: i,
                lp: make(i, "par"),
                samples: Vec::with_capacity(STEPS + 1),
                threads: Vec::with_capacity(STEPS),
            })
        })
        .collect();
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    for step in 0..STEPS {
        // All 8 loops are in flight at once, on 8 different workers.
        for i in 0..LOOPS {
            let job = jobs[i].take().expect("job is home");
            to_worker[worker_of(step, i, &mut rng)]
                .send(job)
                .expect("worker alive");
        }
        for _ in 0..LOOPS {
            // A worker that panicked never answers (the others keep the channel open).
            let job = done_rx
                .recv_timeout(Duration::from_secs(120))
                .expect("no answer from the workers: one panicked (see its message above)");
            let i = job.index;
            jobs[i] = Some(job);
        }
    }
    drop(to_worker);
    for w in workers {
        w.join().expect("worker thread");
    }
    let t_par = start.elapsed();

    let main_thread = thread::current().id();
    for (i, (job, seq)) in jobs
        .into_iter()
        .map(Option::unwrap)
        .zip(&sequential)
        .enumerate()
    {
        let Job {
            mut lp,
            mut samples,
            threads,
            ..
        } = job;
        // The last sample (t_N) is read on the main thread: one more move.
        let last = match lp.sample() {
            Ok(s) => *s,
            Err((what, _)) => fail(&lp, &what),
        };
        samples.push(last);
        let distinct: HashSet<ThreadId> = threads.iter().copied().collect();
        let moves = threads.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(
            distinct.len() >= 2 && !distinct.contains(&main_thread),
            "{api} loop {i} was stepped by {} thread(s) only",
            distinct.len()
        );
        eprintln!(
            "{api} loop {i}: stepped by {} threads, moved {moves} times in {STEPS} steps",
            distinct.len()
        );
        let d = diff_runs(&samples, seq);
        assert_eq!(
            d.unequal(),
            0,
            "{api} loop {i}: the threaded run differs from the sequential one: {:?}",
            d.fields
        );
        assert!(lp.plant.log().is_empty(), "{}", lp.plant.log().dump());
        assert!(
            lp.controller.log().is_empty(),
            "{}",
            lp.controller.log().dump()
        );
    }
    // The 8 loops really are 8 different runs.
    for i in 1..LOOPS {
        assert!(
            diff_runs(&sequential[i], &sequential[0]).max_abs() > 1e-3,
            "{api} loop {i} equals loop 0: the parameters did not take"
        );
    }
    eprintln!(
        "{api}: {LOOPS} loops x {STEPS} steps: sequential {:.2} s, on {THREADS} threads {:.2} s",
        t_seq.as_secs_f64(),
        t_par.as_secs_f64()
    );
    sequential
}

#[test]
fn sixteen_instances_moving_between_eight_threads_equal_the_sequential_runs() {
    let (p, c) = (Fmu::load(plant::ID), Fmu::load(controller::ID));
    check_moving_between_threads("FMI 2.0", |i, tag| make_loop(&p, &c, i, tag));
}

#[test]
fn fmi3_sixteen_instances_moving_between_eight_threads_equal_the_sequential_runs() {
    let (p, c) = (Fmu3::load(plant::ID), Fmu3::load(controller::ID));
    let runs3 = check_moving_between_threads("FMI 3.0", |i, tag| make_loop3(&p, &c, i, tag));
    // ... and the FMI 2.0 ABI of the same binaries gives the same bits.
    let (p2, c2) = (Fmu::load(plant::ID), Fmu::load(controller::ID));
    let runs2 = sequential_runs(&|i, tag: &str| make_loop(&p2, &c2, i, tag));
    for (i, (a, b)) in runs3.iter().zip(&runs2).enumerate() {
        let d = diff_runs(a, b);
        assert_eq!(
            d.unequal(),
            0,
            "loop {i}: FMI 3.0 differs from FMI 2.0: {:?}",
            d.fields
        );
    }
}

// ---- Model Exchange ------------------------------------------------------------------------

/// Explicit Euler steps of each Model Exchange run.
const ME_STEPS: usize = 500;
const NX: usize = 10;

/// The ME calls both versions share, as this test needs them.
trait MeSlave: Send + 'static {
    fn time(&self, t: f64);
    fn states(&self, x: &[f64]);
    fn derivatives(&self, dx: &mut [f64]);
    fn indicators(&self, z: &mut [f64]);
    fn completed(&self);
}
impl MeSlave for Instance {
    fn time(&self, t: f64) {
        assert_eq!(self.set_time(t), OK);
    }
    fn states(&self, x: &[f64]) {
        assert_eq!(self.set_continuous_states(x), OK);
    }
    fn derivatives(&self, dx: &mut [f64]) {
        assert_eq!(self.get_derivatives(dx), OK, "{}", self.log().dump());
    }
    fn indicators(&self, z: &mut [f64]) {
        assert_eq!(self.get_event_indicators(z), OK);
    }
    fn completed(&self) {
        assert_eq!(self.completed_integrator_step(), (OK, false, false));
    }
}
impl MeSlave for Instance3 {
    fn time(&self, t: f64) {
        assert_eq!(self.set_time(t), OK);
    }
    fn states(&self, x: &[f64]) {
        assert_eq!(self.set_continuous_states(x), OK);
    }
    fn derivatives(&self, dx: &mut [f64]) {
        assert_eq!(
            self.get_continuous_state_derivatives(dx),
            OK,
            "{}",
            self.log().dump()
        );
    }
    fn indicators(&self, z: &mut [f64]) {
        assert_eq!(self.get_event_indicators(z), OK);
    }
    fn completed(&self) {
        assert_eq!(self.completed_integrator_step(), (OK, false, false));
    }
}

/// Run `i`'s initial state: loop `i`'s pose, a small body velocity.
fn me_start(i: usize) -> [f64; NX] {
    let (eta_0, ..) = params(i);
    let mut x = [0.0; NX];
    x[..5].copy_from_slice(&eta_0);
    x[5] = 0.05 * i as f64;
    x
}

/// Explicit Euler over the plant's derivatives from `x0` (h = 1 ms, the event indicators read
/// at every step); every state and event indicator, as bits.
fn me_run<S: MeSlave>(p: &S, x0: [f64; NX], nz: usize) -> Vec<u64> {
    let mut x = x0;
    let (mut dx, mut z) = ([0.0; NX], vec![0.0; nz]);
    let mut out = Vec::with_capacity(ME_STEPS * (NX + nz));
    for k in 0..ME_STEPS {
        p.time(k as f64 * H);
        p.states(&x);
        p.derivatives(&mut dx);
        p.indicators(&mut z);
        p.completed();
        for j in 0..NX {
            x[j] += H * dx[j];
        }
        out.extend(x.iter().chain(&z).map(|v| v.to_bits()));
    }
    out
}

/// Model Exchange instance `i` of the FMI 2.0 plant in Continuous-Time Mode.
fn me_instance(p: &Fmu, i: usize, tag: &str) -> Instance {
    let (_, scale, ..) = params(i);
    let pi = p.instantiate_model_exchange(&format!("plant-me-{tag}-{i}"));
    assert_eq!(pi.enter_init(0.0, None), OK);
    assert_eq!(pi.set_real(&[plant::vr::DISTURBANCE_SCALE], &[scale]), OK);
    assert_eq!(pi.exit_init(), OK, "{}", pi.log().dump());
    assert_eq!(pi.new_discrete_states().0, OK);
    assert_eq!(pi.enter_continuous_time_mode(), OK);
    pi
}

/// The same through FMI 3.0.
fn me_instance3(p: &Fmu3, i: usize, tag: &str) -> Instance3 {
    let (_, scale, ..) = params(i);
    let pi = p.instantiate_model_exchange(&format!("plant-me3-{tag}-{i}"));
    assert_eq!(pi.enter_init(0.0, None), OK);
    let vr = fmi3_vr(VarType::Real, plant::vr::DISTURBANCE_SCALE);
    assert_eq!(pi.set_float64(&[vr], &[scale]), OK);
    assert_eq!(pi.exit_init(), OK, "{}", pi.log().dump());
    assert_eq!(pi.update_discrete_states().0, OK);
    assert_eq!(pi.enter_continuous_time_mode(), OK);
    pi
}

/// Runs `LOOPS` Model Exchange instances of `make` one after another, then each moved to a
/// thread of its own, all at once: the same bits. Returns the sequential runs.
fn check_me_threads<S: MeSlave>(
    api: &str,
    nz: usize,
    make: impl Fn(usize, &str) -> S,
) -> Vec<Vec<u64>> {
    let sequential: Vec<Vec<u64>> = (0..LOOPS)
        .map(|i| me_run(&make(i, "seq"), me_start(i), nz))
        .collect();
    let instances: Vec<S> = (0..LOOPS).map(|i| make(i, "par")).collect();
    let threads: Vec<_> = instances
        .into_iter()
        .enumerate()
        .map(|(i, p)| thread::spawn(move || me_run(&p, me_start(i), nz)))
        .collect();
    for (i, (t, seq)) in threads.into_iter().zip(&sequential).enumerate() {
        let par = t.join().expect("Model Exchange thread");
        assert!(
            par == *seq,
            "{api} Model Exchange run {i}: threaded differs from sequential"
        );
    }
    for i in 1..LOOPS {
        assert!(
            sequential[i] != sequential[0],
            "{api}: run {i} equals run 0"
        );
    }
    sequential
}

/// Model Exchange instances of both versions in parallel threads give the sequential bits,
/// and the two versions give the same bits (one model behind both front ends).
#[test]
fn model_exchange_instances_in_parallel_threads_equal_the_sequential_runs() {
    let p = Fmu::load(plant::ID);
    let nz = p.description().num_event_indicators();
    assert!(nz > 0, "the plant declares event indicators");
    let runs2 = check_me_threads("FMI 2.0", nz, |i, tag| me_instance(&p, i, tag));
    let p3 = Fmu3::load(plant::ID);
    let n3 = me_instance3(&p3, 0, "count").number_of_event_indicators();
    assert_eq!(n3, (OK, nz), "fmi3GetNumberOfEventIndicators");
    let runs3 = check_me_threads("FMI 3.0", nz, |i, tag| me_instance3(&p3, i, tag));
    for (i, (a, b)) in runs2.iter().zip(&runs3).enumerate() {
        assert!(
            a == b,
            "Model Exchange run {i}: FMI 3.0 differs from FMI 2.0"
        );
    }
}
