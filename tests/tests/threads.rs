//! Issue 5b: instances move between threads. 16 instances (8 closed loops: a plant and a
//! controller each, with different parameters) are stepped on a pool of 8 threads, each loop
//! handed to a different thread at every communication step, and the results are compared
//! bit for bit with the same 8 runs done one after another on one thread.
//!
//! Moving an instance is sound: `uuv_fmu_tests::Instance` is `Send` (not `Sync`) because the
//! FMUs keep no thread affinity (no thread-locals, no thread-bound handles) and no global
//! mutable state (everything lives in the `fmi2Component`'s heap block), and FMI 2.0 only
//! forbids *concurrent* calls on one instance. Here an instance is owned by exactly one
//! thread at a time (it travels by value through channels, which also give the
//! happens-before edge between the last call on the old thread and the first on the new).

use std::collections::HashSet;
use std::sync::mpsc;
use std::thread::{self, ThreadId};
use std::time::{Duration, Instant};

use uuv::sim::Sample;
use uuv_fmu_tests::{ClosedLoop, Fmu, Instance, OK, controller, diff_runs, plant};

const LOOPS: usize = 8;
const THREADS: usize = 8;
const H: f64 = 1e-3;
/// 2 simulated seconds per loop.
const STEPS: usize = 2000;

type Loop = ClosedLoop<Instance, Instance>;

/// Loop `i`: its own initial pose, disturbance scale, reference frequency and control law.
fn make_loop(p: &Fmu, c: &Fmu, i: usize, tag: &str) -> Loop {
    let x = i as f64;
    let pi = p.instantiate(&format!("plant-{tag}-{i}"));
    assert_eq!(pi.enter_init(0.0, None), OK);
    let eta_0 = [0.1 * x, -0.05 * x, 0.02 * x, 0.01 * (x - 4.0), -0.03 * x];
    assert_eq!(pi.set_reals(plant::vr::ETA_0, &eta_0), OK);
    assert_eq!(
        pi.set_real(&[plant::vr::DISTURBANCE_SCALE], &[0.2 + 0.1 * x]),
        OK
    );
    assert_eq!(pi.exit_init(), OK);
    let ci = c.instantiate(&format!("controller-{tag}-{i}"));
    assert_eq!(ci.enter_init(0.0, None), OK);
    let mode = if i.is_multiple_of(2) {
        controller::MODE_FTDSMC
    } else {
        controller::MODE_PD
    };
    assert_eq!(ci.set_integer(&[controller::vr::MODE], &[mode]), OK);
    assert_eq!(ci.set_real(&[controller::vr::W], &[0.2 + 0.05 * x]), OK);
    assert_eq!(ci.exit_init(), OK);
    ClosedLoop::new(pi, ci, H)
}

fn fail(lp: &Loop, what: &str) -> ! {
    panic!(
        "{what}\nplant log:\n{}\ncontroller log:\n{}",
        lp.plant.log().dump(),
        lp.controller.log().dump()
    )
}

/// A loop travelling between threads with what it recorded so far.
struct Job {
    index: usize,
    lp: Loop,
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

#[test]
fn sixteen_instances_moving_between_eight_threads_equal_the_sequential_runs() {
    let (p, c) = (Fmu::load(plant::ID), Fmu::load(controller::ID));

    let start = Instant::now();
    let sequential: Vec<Vec<Sample>> = (0..LOOPS)
        .map(|i| {
            let mut lp = make_loop(&p, &c, i, "seq");
            lp.run(STEPS).unwrap_or_else(|(what, _)| fail(&lp, &what))
        })
        .collect();
    let t_seq = start.elapsed();

    let start = Instant::now();
    let (done_tx, done_rx) = mpsc::channel::<Job>();
    let mut to_worker = Vec::new();
    let mut workers = Vec::new();
    for _ in 0..THREADS {
        let (tx, rx) = mpsc::channel::<Job>();
        let done = done_tx.clone();
        to_worker.push(tx);
        workers.push(thread::spawn(move || {
            for mut job in rx {
                job.threads.push(thread::current().id());
                match job.lp.step() {
                    Ok(s) => job.samples.push(s),
                    Err((what, _)) => fail(&job.lp, &what),
                }
                if done.send(job).is_err() {
                    return;
                }
            }
        }));
    }
    drop(done_tx);

    let mut jobs: Vec<Option<Job>> = (0..LOOPS)
        .map(|i| {
            Some(Job {
                index: i,
                lp: make_loop(&p, &c, i, "par"),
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
        samples.push(lp.sample().unwrap_or_else(|(what, _)| fail(&lp, &what)));
        let distinct: HashSet<ThreadId> = threads.iter().copied().collect();
        let moves = threads.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(
            distinct.len() >= 2 && !distinct.contains(&main_thread),
            "loop {i} was stepped by {} thread(s) only",
            distinct.len()
        );
        eprintln!(
            "loop {i}: stepped by {} threads, moved {moves} times in {STEPS} steps",
            distinct.len()
        );
        let d = diff_runs(&samples, seq);
        assert_eq!(
            d.unequal(),
            0,
            "loop {i}: the threaded run differs from the sequential one: {:?}",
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
            "loop {i} equals loop 0: the parameters did not take"
        );
    }
    eprintln!(
        "{LOOPS} loops x {STEPS} steps: sequential {:.2} s, on {THREADS} threads {:.2} s",
        t_seq.as_secs_f64(),
        t_par.as_secs_f64()
    );
}
