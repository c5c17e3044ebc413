//! The per-sample path does not allocate (ARCHITECTURE's invariant): `Simulation::step` on the
//! paper scenario, PID and fuzzy, counted by a global allocator on this thread only.

use halfstep::scenario::{LocalKind, Scenario};
use halfstep::sim::Simulation;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ON: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ON.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ON.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static A: Counting = Counting;

/// Allocations during `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    ON.with(|o| o.set(true));
    f();
    ON.with(|o| o.set(false));
    COUNT.with(Cell::get)
}

#[test]
fn a_sample_does_not_allocate() {
    for kind in [LocalKind::Pid, LocalKind::Fuzzy] {
        let sc = Scenario::paper();
        let model = sc.build_model().unwrap();
        let reference = std::sync::Arc::new(halfstep::gait::reference(&sc, &model).unwrap());
        let mut sim = Simulation::with_reference(&sc, model, reference, kind).unwrap();
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let n = allocations(|| {
            for _ in 0..200 {
                sim.step().unwrap();
            }
        });
        assert!(!sim.done(), "{kind:?}: the run ended early");
        assert_eq!(n, 0, "{kind:?}: {n} allocations in 200 samples");
    }
}

/// `capture_step` too, over 200 samples of its first swing (t = 0.03–0.23 s) in the walk
/// scenario: its re-planning every 20 ms (the landing IK, the ramps) reuses its buffers.
#[test]
fn a_capture_step_sample_does_not_allocate() {
    let sc = Scenario::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/walk-pid.toml"
    )))
    .unwrap();
    let model = sc.build_model().unwrap();
    let reference = std::sync::Arc::new(halfstep::gait::reference(&sc, &model).unwrap());
    let mut sim = Simulation::with_reference(
        &sc,
        model,
        reference,
        halfstep::sim::Controller::CaptureStep,
    )
    .unwrap();
    for _ in 0..30 {
        sim.step().unwrap();
    }
    let n = allocations(|| {
        for _ in 0..200 {
            sim.step().unwrap();
        }
    });
    assert_eq!(sim.recording.steps.len(), 1, "still in the first step");
    assert_eq!(n, 0, "capture_step: {n} allocations in 200 samples");
}

/// A double support's samples too (`scenarios/walk-ds-pid.toml`, its second step's phase: the
/// closed-chain solve reuses its workspace, the recording was reserved for the phases).
#[test]
fn a_double_support_sample_does_not_allocate() {
    let mut sc = Scenario::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/walk-ds-pid.toml"
    )))
    .unwrap();
    for v in sc.perturbation.offsets_deg.values_mut() {
        *v = 0.0;
    }
    let model = sc.build_model().unwrap();
    let reference = std::sync::Arc::new(halfstep::gait::reference(&sc, &model).unwrap());
    let mut sim = Simulation::with_reference(
        &sc,
        model,
        reference,
        halfstep::sim::Controller::CaptureStep,
    )
    .unwrap();
    while sim.recording.steps.len() < 2 {
        sim.step().unwrap();
    }
    for _ in 0..3 {
        sim.step().unwrap();
    }
    let n = allocations(|| {
        for _ in 0..80 {
            sim.step().unwrap();
        }
    });
    let s2 = &sim.recording.steps[1];
    assert!(
        s2.double_support_s.is_none(),
        "the phase ended: {:?}",
        s2.double_support_note
    );
    assert_eq!(n, 0, "double support: {n} allocations in 80 samples");
}
