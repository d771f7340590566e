//! Measuring memory from the host side.
//!
//! - [`CountingAllocator`] counts the allocations of the current thread, for "this call does
//!   not allocate" tests of FMUs loaded in process ([`crate::fmi2::Fmu::in_process`]): their
//!   Rust code allocates through the test binary's global allocator.
//! - [`heap_in_use`] reads glibc's heap statistics, for FMUs loaded from a `.so`: those
//!   allocate through libc malloc, which the host's global allocator does not see.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

/// A global allocator that forwards to [`System`] and counts `alloc`, `alloc_zeroed` and
/// `realloc` calls per thread. In a test binary:
/// `#[global_allocator] static A: fmu_host::alloc::CountingAllocator = fmu_host::alloc::CountingAllocator;`
/// then compare [`allocations`] before and after the code under test (same thread).
pub struct CountingAllocator;

/// Allocations made by the current thread so far (through [`CountingAllocator`]).
pub fn allocations() -> u64 {
    ALLOCATIONS.with(|c| c.get())
}

fn count() {
    // try_with: the thread-local may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards to the system allocator with the same arguments; counting
// touches only a const-initialized thread-local Cell (no allocation, no reentrancy).
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(p, layout) }
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.realloc(p, layout, new_size) }
    }
}

/// glibc's heap statistics: bytes currently allocated with malloc (`uordblks`) and in
/// mmapped chunks (`hblkhd`). glibc only: the memory benchmark's measure of the FMUs' heap.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 has no preconditions and returns a plain struct.
    let m = unsafe { libc::mallinfo2() };
    m.uordblks + m.hblkhd
}
