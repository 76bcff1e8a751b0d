//! Zero heap allocations: a counting global allocator over 100 000 `inverse` and
//! `forward` calls of every catalogue robot.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use wmr::{Posture, Robot, Velocity};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller upholds `alloc`'s contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller upholds `dealloc`'s contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

macro_rules! catalogue {
    ($(($module:ident, $path:tt)),* $(,)?) => {
        $(
            mod $module {
                /// A catalogue robot.
                #[derive(wmr::WmrController)]
                #[wmr(path = $path)]
                pub struct Bot;
            }
        )*
        fn each(f: &mut impl FnMut(&'static str, (usize, usize))) {
            $( f($path, calls::<$module::Bot>()); )*
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/catalogue.rs"));

/// Runs 100 000 inverse + forward pairs; returns the allocations they made and how
/// many pairs succeeded.
fn calls<R: Robot<Float = f64>>() -> (usize, usize) {
    let sensed = R::Sensed::default();
    let full = R::INFO.robot_type.full_maneuverability() || R::INFO.axle == wmr::AxleCase::OnAxle;
    let mut checksum = 0.0;
    let mut solved = 0;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for i in 0..100_000 {
        let t = i as f64 * 1e-4;
        let p = Posture::new(t, -t, t);
        // On-axle robots need a velocity along their rolling direction; an error is as
        // good a test of allocation as a solution.
        let v = if full {
            Velocity::new(t.cos(), t.sin(), 0.3)
        } else {
            Velocity::linear(t.cos(), t.sin())
        };
        if let Ok(sol) = R::inverse(&p, &v, &sensed)
            && let Ok(odo) = R::forward(p.theta, &sol.command)
        {
            checksum += odo.velocity.vx;
            solved += 1;
        }
    }
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(checksum.is_finite());
    (after - before, solved)
}

#[test]
fn no_allocation_in_inverse_or_forward() {
    let mut robots = 0;
    each(&mut |path, (allocations, solved)| {
        robots += 1;
        assert_eq!(allocations, 0, "{path}");
        assert_eq!(solved, 100_000, "{path}: every call solved");
    });
    assert!(robots >= 10);
}
