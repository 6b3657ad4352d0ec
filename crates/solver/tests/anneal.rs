//! Position annealing (`exhaustive::Anneal`): a seed reproduces the walk, and a session
//! that runs it reaches, on a 10-point set, a count the candidate search misses, with a
//! solution the independent verifier accepts.

mod common;
use common::{assert_non_obtuse, challenge, steps_session};

use nonobtuse_cdt::Cdt;
use nonobtuse_model::Instance;
use nonobtuse_solver::exhaustive::Anneal;
use nonobtuse_solver::internals::{cdt_from_solution, solution_from_cdt};

fn input_cdt(inst: &Instance) -> Cdt {
    Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap()
}

/// Runs `a` in chunks of `chunk` iterations until it finds a state or has done `limit`.
fn run_until(a: &mut Anneal, chunk: u64, limit: u64) -> Option<Cdt> {
    while a.iterations() < limit {
        if let Some(found) = a.run(chunk.min(limit - a.iterations())) {
            return Some(found);
        }
    }
    None
}

#[test]
fn a_seed_reproduces_the_walk_whatever_the_chunks() {
    let inst = challenge("simple-polygon-exterior-20_10_46c44a43");
    let base = input_cdt(&inst);
    let walk = |chunk: u64| {
        let mut a = Anneal::new(base.clone(), inst.points.clone(), 5);
        a.set_target(8, &base);
        let found = run_until(&mut a, chunk, 30_000).map(|c| c.steiner_hash());
        (found, a.iterations(), a.energy().to_bits())
    };
    let one = walk(1_000);
    assert_eq!(one, walk(777), "the chunk size changed the walk");
    let mut other = Anneal::new(base.clone(), inst.points.clone(), 6);
    other.set_target(8, &base);
    run_until(&mut other, 1_000, 30_000);
    assert_ne!(
        one.2,
        other.energy().to_bits(),
        "two seeds gave the same walk"
    );
}

/// On this 10-point set the engine and the candidate searches stop at 8 Steiner points
/// (best known 7); annealing the positions of four free points, with the three altitude
/// feet they force, reaches 7 from the engine's 8. A session gives the annealing a quarter
/// of its steps; a walk succeeds in a fraction of its restarts, so the test tries a few
/// seeds (the first that reaches 7 ends it), each a deterministic budget.
#[test]
fn a_session_reaches_a_count_the_candidate_search_misses() {
    let inst = challenge("point-set_10_d009159f");
    let mut engine_alone = steps_session(&inst, 0, 500);
    while !engine_alone.step_units(256).done {}
    assert_eq!(engine_alone.progress().best_steiner, Some(8));
    let reached = (0..4).find_map(|seed| {
        let mut s = steps_session(&inst, seed, 60_000);
        while !s.step_units(256).done {}
        let sol = s.best_solution().unwrap();
        assert_non_obtuse(&inst, &sol);
        (sol.steiner.len() <= 7).then_some(sol)
    });
    let sol = reached.expect("no seed reached 7 points in 60,000 steps");
    let state = cdt_from_solution(&inst, &sol).unwrap();
    assert_eq!(state.obtuse_count(), 0);
    assert_eq!(
        solution_from_cdt(&state, &inst.uid).steiner.len(),
        sol.steiner.len()
    );
}
