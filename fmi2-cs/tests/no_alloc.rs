//! The success paths of fmi2SetReal, fmi2GetReal and fmi2DoStep do not allocate when
//! logging is off (a counting global allocator, counting per thread).
#![allow(unsafe_code)]

mod support;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use support::*;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded contract.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded contract.
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn allocs() -> usize {
    ALLOCS.with(|c| c.get())
}

#[test]
fn set_get_step_do_not_allocate() {
    let f = Fmu::initialized("noalloc");
    let vr_in = [U];
    let vr_out = [Y, X];
    let mut out = [0.0; 2];
    let h = 0.01;
    // first step may set things up
    assert_eq!(f.step(0.0, h), OK);
    let mut t = h;
    let before = allocs();
    for i in 0..1000 {
        let u = [f64::from(i).sin()];
        // SAFETY: live component, arrays of the given lengths.
        unsafe {
            assert_eq!(fmi2SetReal(f.c, vr_in.as_ptr(), 1, u.as_ptr()), OK);
        }
        // SAFETY: as above.
        unsafe {
            assert_eq!(fmi2GetReal(f.c, vr_out.as_ptr(), 2, out.as_mut_ptr()), OK);
            assert_eq!(fmi2DoStep(f.c, t, h, 0), OK);
        }
        t += h;
    }
    let n = allocs() - before;
    assert_eq!(n, 0, "{n} allocations in 1000 set/get/step cycles");
    // the counter works (an error path allocates its message)
    let b = allocs();
    assert_eq!(f.set_real(&[U], &[f64::NAN]), ERROR);
    assert!(allocs() > b);
    assert!(out[1].is_finite());
}
