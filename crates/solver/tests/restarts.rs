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
