//! Short restarts in small sessions (`exhaustive::SmallDriver`): on small instances the
//! engine settles in a seed-dependent basin, and a session's restarts with their own seeds
//! reach counts that the session's own engine, run alone for the same steps, does not.

mod common;
use common::{assert_non_obtuse, challenge, steps_session};

use nonobtuse_solver::internals::Engine;

/// On this 10-point instance (best known 8) the engine alone stays at 9 for the seeds
/// tried; a session with a quarter of its steps in 2,000-step restarts reaches 8 for some
/// seed (the first that does ends the test), and that seed's engine alone does not.
#[test]
fn a_restart_reaches_a_count_the_sessions_own_engine_misses() {
    const STEPS: u64 = 30_000;
    let inst = challenge("simple-polygon-exterior-20_10_46c44a43");
    let found = (0..4).find(|&seed| {
        let mut s = steps_session(&inst, seed, STEPS);
        while !s.step_units(256).done {}
        assert_eq!(
            s.progress().steps,
            STEPS,
            "seed {seed}: the budget was not used"
        );
        let sol = s.best_solution().expect("non-obtuse");
        assert_non_obtuse(&inst, &sol);
        sol.steiner.len() <= 8
    });
    let seed = found.expect("no seed reached 8 points in 30,000 steps");
    let mut alone = Engine::new(&inst, seed).unwrap();
    for _ in 0..STEPS {
        alone.step();
    }
    let plain = alone.best_feasible_steiner().expect("non-obtuse");
    assert!(
        plain > 8,
        "seed {seed}: the engine alone reached {plain}, so the restarts were not needed"
    );
}

/// A portfolio member that adopts another member's better solution keeps its small-instance
/// schedule (`Session::adopt`): seed 1's session, told to adopt a 9-point solution every
/// 1,000 steps (as a member that is behind at every exchange is), still reaches the 8 that
/// its own short restarts find in the run above, and its step count goes on. The adopted
/// engine always gets the same seed, so its 1,000 steps repeat and only the restarts can
/// find the 8; a new session from the adopted solution at every exchange would never finish
/// a restart.
#[test]
fn an_adopting_session_keeps_its_restarts() {
    const STEPS: u64 = 30_000;
    let inst = challenge("simple-polygon-exterior-20_10_46c44a43");
    let mut other = steps_session(&inst, 2, 3_000);
    while !other.step_units(256).done {}
    let start = other.best_solution().expect("non-obtuse");
    assert_non_obtuse(&inst, &start);
    assert!(start.steiner.len() > 8, "the start is already at 8");

    let mut s = steps_session(&inst, 1, STEPS);
    let mut adopted = 0;
    loop {
        let p = s.step_units(1_000);
        if p.done {
            break;
        }
        if p.best_steiner.is_some_and(|b| b > 8) {
            assert!(s.adopt(&start, 100), "a small session adopts");
            adopted += 1;
            let q = s.progress();
            assert!(
                q.steps >= p.steps,
                "steps went back: {} -> {}",
                p.steps,
                q.steps
            );
            assert!(q.best_steiner.is_some_and(|b| b <= start.steiner.len()));
        }
    }
    assert!(adopted >= 5, "adopted only {adopted} times");
    let sol = s.best_solution().expect("non-obtuse");
    assert_non_obtuse(&inst, &sol);
    assert_eq!(sol.steiner.len(), 8, "the session's restarts were lost");
}

/// Larger instances have no small-instance schedule: `adopt` declines and changes nothing.
#[test]
fn a_large_session_declines_to_adopt() {
    let inst = challenge("point-set_40_f511c8ce");
    let mut s = steps_session(&inst, 1, 50);
    s.step_units(20);
    let start = s.best_solution().expect("a best state");
    let before = s.progress();
    assert!(!s.adopt(&start, 5));
    assert_eq!(s.progress(), before);
}
