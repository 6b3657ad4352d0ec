//! Disk rebuilds in sessions of at most 100 points (`rebuild::RebuildLane`): destroy and repair
//! with the whole engine reaches states that the engine's own Phase B moves no longer find.

mod common;
use std::path::PathBuf;

use common::{assert_non_obtuse, challenge};
use nonobtuse_model::{Solution, parse_solution};
use nonobtuse_solver::internals::{Engine, cdt_from_solution};
use nonobtuse_solver::{Session, SolverOptions};

/// The 48-point result of a 60 s CPU run (session 14, seed 1) on
/// `simple-polygon-exterior-20_60_57cd1db6` (best known 46): its last improvement came in
/// the first 0.3 s, and 280,000 more engine steps found nothing.
fn stalled_start() -> Solution {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(
        "../../tests/fixtures/solutions/stalled-simple-polygon-exterior-20_60_57cd1db6.solution.json",
    );
    parse_solution(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// From the stalled start, a session warm-started with some seed gets below 48 points within
/// 9,000 steps (its rebuilds begin once the engine has not improved for 4,000), and the
/// engine alone from the same start with that seed does not. Along the way the session stays
/// monotone across takeovers (each replaces the main engine, whose own step count starts
/// again): steps and best never go back, and the history only falls.
#[test]
fn a_rebuild_lowers_a_state_the_engine_alone_keeps() {
    const STEPS: u64 = 9_000;
    let inst = challenge("simple-polygon-exterior-20_60_57cd1db6");
    let start = stalled_start();
    assert_non_obtuse(&inst, &start);
    assert_eq!(start.steiner.len(), 48);
    let options = |seed| SolverOptions {
        seed,
        time_limit_ms: f64::INFINITY,
        max_steps: Some(STEPS),
    };
    let found = (0..4).find(|&seed| {
        let mut s = Session::from_solution(&inst, &start, options(seed)).unwrap();
        let (mut steps, mut best) = (0, 48);
        while !s.progress().done {
            let p = s.step_units(250);
            let now = p.best_steiner.expect("non-obtuse from the start");
            assert!(
                p.steps >= steps,
                "seed {seed}: steps went back: {steps} -> {}",
                p.steps
            );
            assert!(now <= best, "seed {seed}: the best rose: {best} -> {now}");
            (steps, best) = (p.steps, now);
        }
        assert_eq!(steps, STEPS, "seed {seed}: the budget was not used exactly");
        let h = s.history();
        assert!(h.windows(2).all(|w| w[1].best_steiner < w[0].best_steiner));
        assert_eq!(h.last().map(|p| p.best_steiner), Some(best));
        let sol = s.best_solution().expect("non-obtuse");
        assert_non_obtuse(&inst, &sol);
        assert_eq!(sol.steiner.len(), best);
        best < 48
    });
    let seed = found.expect("no seed got below 48 points in 9,000 steps");
    let cdt = cdt_from_solution(&inst, &start).unwrap();
    let mut alone = Engine::from_cdt(&inst, seed, cdt).unwrap();
    for _ in 0..STEPS {
        alone.step();
    }
    assert_eq!(
        alone.best_feasible_steiner(),
        Some(48),
        "seed {seed}: the engine alone also got below 48, so the rebuilds were not needed"
    );
}
