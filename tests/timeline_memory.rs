//! The viewer's recording of an hour at 100 Hz, with a second robot and edits along the way, measured by the
//! bytes it allocates (a counting allocator wraps the system's in this test binary): at most 90 MB with RK4 and
//! 120 MB with the adaptive integrator, and at least what its moments need (so that the count is of the
//! recording, not of nothing).

use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::Simulation;
use mecanum_mrac::viewer::timeline::{FRAMES_PER_S, MAX_FRAMES, Moment, Timeline};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

/// Bytes allocated and not yet freed, by this whole process.
static LIVE: AtomicIsize = AtomicIsize::new(0);

struct Counting;

// SAFETY: every call is forwarded to the system allocator unchanged; only a counter is added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE.fetch_add(layout.size() as isize, Ordering::Relaxed);
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_add(
            new_size as isize - layout.size() as isize,
            Ordering::Relaxed,
        );
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Bytes an hour of `circle-slope` on a 10 ms grid allocates in the timeline, with a second robot and an
/// edit every 36 s, with `overrides` on both robots.
fn an_hour(overrides: &[&str]) -> isize {
    let mut all = vec!["sim.dt=0.01".to_string()];
    all.extend(overrides.iter().map(|s| s.to_string()));
    let scenario = Scenario::load("circle-slope", &all).expect("scenario");
    let mut robot = Simulation::new(scenario.config.clone()).expect("robot");
    let mut second = Simulation::new(scenario.config.clone()).expect("second");
    let mut timeline = Timeline::new(scenario.config.dt_s);
    assert_eq!(
        MAX_FRAMES as f64 / FRAMES_PER_S,
        3600.0,
        "the cap is one hour"
    );
    let before = LIVE.load(Ordering::Relaxed);
    let mut gains = scenario.config.controller.gains.clone();
    for k in 0..MAX_FRAMES + 1000 {
        // An edit every 36 simulated seconds: 100 configurations over the hour, shared between edits.
        if k % 3600 == 0 {
            gains.k[0] = 80.0 + (k / 3600) as f64;
            robot.set_gains(gains.clone()).expect("gains");
        }
        robot.step().expect("step");
        second.step().expect("step");
        timeline.record(&robot, Some(&second));
    }
    let bytes = LIVE.load(Ordering::Relaxed) - before;
    assert_eq!(timeline.len(), MAX_FRAMES, "full, the oldest dropped");
    let floor = (MAX_FRAMES * std::mem::size_of::<Moment>()) as isize;
    println!(
        "an hour with a second robot: {bytes} bytes allocated ({} per moment; the moments alone {floor})",
        bytes / MAX_FRAMES as isize
    );
    assert!(
        bytes >= floor,
        "{bytes} bytes counted, below the moments' {floor}"
    );
    bytes
}

// One test: the counter is the whole process's, so the two hours must not overlap.
#[test]
fn an_hour_with_a_second_robot_allocates_at_most_90_mb_and_120_mb_adaptive() {
    // dt = 10 ms: every step is a recorded moment, so an hour is 360,000 steps of each robot.
    let bytes = an_hour(&[]);
    assert!(bytes <= 90_000_000, "{bytes} bytes for an hour");
    // An adaptive run's key moments (every tenth, and at each edit) also hold the substeps that cover them
    // (measured 108,579,744 bytes, 2026-12-24).
    let adaptive = an_hour(&["sim.integrator=\"dopri5\""]);
    assert!(
        adaptive <= 120_000_000,
        "{adaptive} bytes for an hour of dopri5"
    );
}
