//! Anytime and monotone: a session's run does not depend on its budget, so a longer budget
//! extends the same run (the shorter run's curve is a prefix of the longer one's) and its
//! best count is never worse. Checked on a small instance (where `exhaustive::SmallDriver`
//! interleaves the engine with short restarts and position annealing) and a larger one.

mod common;
use common::{assert_non_obtuse, challenge, steps_session};

use nonobtuse_model::Instance;
use nonobtuse_solver::HistoryPoint;
use nonobtuse_solver::internals::Engine;

fn run(instance: &Instance, seed: u64, steps: u64) -> (Vec<HistoryPoint>, Option<usize>) {
    let mut s = steps_session(instance, seed, steps);
    // Uneven slices: the slicing must not matter either.
    let mut k = 1;
    while !s.step_units(k).done {
        k = k % 97 + 13;
    }
    let p = s.progress();
    assert!(
        p.steps <= steps,
        "{}: {} steps > {steps}",
        instance.uid,
        p.steps
    );
    let best = s.best_solution().filter(|_| p.best_steiner.is_some());
    if let Some(sol) = &best {
        assert_non_obtuse(instance, sol);
        assert_eq!(Some(sol.steiner.len()), p.best_steiner);
    }
    (s.history().to_vec(), best.map(|b| b.steiner.len()))
}

fn assert_monotone(uid: &str, seed: u64, n: u64) {
    let inst = challenge(uid);
    let (h1, b1) = run(&inst, seed, n);
    let (h2, b2) = run(&inst, seed, 2 * n);
    assert!(b1.is_some(), "{uid}: nothing non-obtuse in {n} steps");
    assert!(
        b2 <= b1,
        "{uid}: {b2:?} after {} steps > {b1:?} after {n}",
        2 * n
    );
    assert_eq!(h1[..], h2[..h1.len()], "{uid}: the longer run diverged");
}

#[test]
fn small_instance_longer_budget_extends_the_same_run() {
    // Both runs go past the start of the restarts and the annealing (500 steps); in the
    // longer one a short restart ends below the main engine's best and takes over (9 -> 8
    // points between 15,000 and 20,000 steps).
    assert_monotone("simple-polygon-exterior-20_10_46c44a43", 1, 15_000);
}

#[test]
fn larger_instance_longer_budget_extends_the_same_run() {
    assert_monotone("simple-polygon-exterior-20_40_317d3f6d", 1, 600);
}

/// On a small instance the session runs the plain engine with its own seed first (it gets
/// the first 500 steps and every other one after them, so 4,600 session steps hold 2,550
/// of its steps), so its best is never worse than the engine's alone over those steps.
#[test]
fn small_session_is_never_worse_than_its_first_engine_round() {
    for uid in [
        "simple-polygon-exterior_10_a5f0f2fc",
        "point-set_10_c04b0024",
    ] {
        let inst = challenge(uid);
        let mut e = Engine::new(&inst, 4).unwrap();
        for _ in 0..2_500 {
            e.step();
        }
        let plain = e.best_feasible_steiner().expect("non-obtuse");
        let (_, best) = run(&inst, 4, 4_600);
        let best = best.unwrap();
        assert!(best <= plain, "{uid}: session {best} > engine {plain}");
    }
}
