//! The 480 Hz loop does not allocate: with a counting allocator, a control
//! step allocates the same at 480 Hz and at 960 Hz (16 and 32 simulation
//! steps), in torque mode and in muscle mode with the exact QP, on the
//! shipped model. What a control step allocates once (the PD target, the
//! observation it returns) is outside the loop.

use csn_runtime::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of the calling thread (tests run on threads of their own).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the counter is a const thread-local Cell, which does not allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

/// Allocations of each of a few control steps in steady state (after warm-up steps).
fn allocations_per_control_step(actuation: Actuation, sim_hz: f64) -> Vec<usize> {
    let anatomy = anatomy::Anatomy::shipped().unwrap();
    let cfg = EnvConfig {
        actuation,
        sim_hz,
        pose_optimization: None,
        ..Default::default()
    };
    let mut env = Env::with_anatomy(anatomy, cfg, Domain::gait_only()).unwrap();
    let n = env.muscles().map_or(0, |m| m.len());
    env.reset(Conditions::healthy(n), 0.1).unwrap();
    let action = vec![0.0; env.action_dim()];
    for _ in 0..3 {
        env.step(&action).unwrap();
    }
    (0..4)
        .map(|_| {
            allocations_during(|| {
                let out = env.step(&action).unwrap();
                assert!(
                    out.terminated.is_none(),
                    "the zero-action walk fell during the test"
                );
            })
        })
        .collect()
}

#[test]
fn the_simulation_steps_of_a_control_step_do_not_allocate() {
    for actuation in [Actuation::Torques, Actuation::Muscles] {
        let at_480 = allocations_per_control_step(actuation, 480.0);
        let at_960 = allocations_per_control_step(actuation, 960.0);
        assert_eq!(
            at_480, at_960,
            "{actuation:?}: allocations per control step with 16 and with 32 simulation steps"
        );
    }
}
