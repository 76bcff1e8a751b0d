//! A global allocator that counts allocations per thread, to prove a loop allocates
//! nothing (other threads, such as the test harness's, do not count).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts every allocation of the calling thread, then forwards to the system allocator.
pub struct Counting;

thread_local! {
    // `const` initialisation: reading it never allocates.
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far by this thread.
pub fn allocations() -> usize {
    COUNT.with(Cell::get)
}

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the thread's counter may be gone while the thread exits.
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller upholds `alloc`'s contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller upholds `dealloc`'s contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}
