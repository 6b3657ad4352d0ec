//! The systematic small-instance search: its results pass the independent verifier and are
//! never worse than the normal solver's from the same seeds, its lower bound never exceeds
//! the insertions of a known completion, and runs are reproducible.

mod common;
use common::{assert_non_obtuse, challenge, steps_session};

use std::path::PathBuf;

use nonobtuse_cdt::Cdt;
use nonobtuse_model::{Instance, parse_instance};
use nonobtuse_solver::exhaustive::{Search, SmallOptions, insertion_lower_bound, solve_small};
use nonobtuse_solver::internals::{cdt_from_solution, solution_from_cdt};

fn fixture(name: &str) -> Instance {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/instances")
        .join(format!("{name}.instance.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_instance(&text).unwrap()
}

fn small_options() -> SmallOptions {
    SmallOptions {
        seeds: vec![0, 1],
        steps: 400,
        max_cluster: 3,
        cluster_nodes: 200,
        max_nodes: 5_000,
        scratch_nodes: 500,
        plateau_moves: 3,
        global: true,
    }
}

/// The normal solver's best count from `seed` with `steps` steps.
fn normal(instance: &Instance, seed: u64, steps: u64) -> usize {
    let mut s = steps_session(instance, seed, steps);
    while !s.step_units(100).done {}
    s.best_solution().expect("non-obtuse").steiner.len()
}

#[test]
fn small_search_verifies_and_is_never_worse_than_the_normal_solver() {
    let o = small_options();
    for inst in [
        fixture("cgshop2025_examples_simple-polygon-exterior_10_34daa0f6"),
        challenge("point-set_10_d009159f"),
    ] {
        let r = solve_small(&inst, &o).unwrap();
        let sol = r.solution.expect("a solution");
        assert_non_obtuse(&inst, &sol);
        let plain = o
            .seeds
            .iter()
            .map(|&s| normal(&inst, s, o.steps))
            .min()
            .unwrap();
        assert_eq!(r.normal_best, Some(plain), "{}", inst.uid);
        assert!(
            sol.steiner.len() <= plain,
            "{}: {} > {plain}",
            inst.uid,
            sol.steiner.len()
        );
        // Reproducible: the same options give the same points.
        let again = solve_small(&inst, &o).unwrap().solution.unwrap();
        assert_eq!(again.steiner, sol.steiner, "{}", inst.uid);
    }
}

/// Deleting `m` Steiner points of a non-obtuse solution leaves a state that `m` insertions
/// (the deleted points) complete, so the bound there is at most `m`; from the input, at most
/// the solution's count. A bound that counted overlapping disks as disjoint fails here.
#[test]
fn lower_bound_never_exceeds_a_known_completion() {
    let mut checked_positive = 0;
    for uid in [
        "point-set_10_d009159f",
        "simple-polygon-exterior_20_ff791267",
        "point-set_20_34a047f7",
    ] {
        let inst = challenge(uid);
        let mut s = steps_session(&inst, 3, 400);
        while !s.step_units(100).done {}
        let sol = s.best_solution().unwrap();
        let input = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap();
        let lb = insertion_lower_bound(&input);
        assert!(input.obtuse_count() == 0 || lb >= 1, "{uid}");
        assert!(
            lb <= sol.steiner.len(),
            "{uid}: bound {lb} > {}",
            sol.steiner.len()
        );
        let mut cdt = cdt_from_solution(&inst, &sol).unwrap();
        assert_eq!(insertion_lower_bound(&cdt), 0);
        let steiner = cdt.steiner_vertices();
        for m in 1..=3usize {
            for w in steiner.windows(m) {
                let cp = cdt.checkpoint();
                for &v in w {
                    cdt.remove(v).unwrap();
                }
                let lb = insertion_lower_bound(&cdt);
                assert!(lb <= m, "{uid}: bound {lb} after deleting {m} points");
                checked_positive += usize::from(lb >= 2);
                cdt.rollback(cp);
            }
        }
    }
    // The bound is not trivially 0 or 1 on these states.
    assert!(checked_positive > 0);
}

/// Re-solving a deleted pair of Steiner points with up to two insertions: successes stay
/// within the budget and verify, failures leave the state exactly as it was.
#[test]
fn complete_stays_within_its_budget_and_rolls_back_on_failure() {
    let inst = challenge("point-set_20_34a047f7");
    let mut s = steps_session(&inst, 1, 400);
    while !s.step_units(100).done {}
    let sol = s.best_solution().unwrap();
    let mut cdt = cdt_from_solution(&inst, &sol).unwrap();
    let steiner = cdt.steiner_vertices();
    let mut search = Search::new(20_000);
    let (mut solved, mut failed) = (0, 0);
    for w in steiner.windows(2) {
        let cp = cdt.checkpoint();
        cdt.remove(w[0]).unwrap();
        cdt.remove(w[1]).unwrap();
        let holed = solution_from_cdt(&cdt, &inst.uid);
        if cdt.obtuse_count() == 0 {
            cdt.rollback(cp);
            continue;
        }
        assert!(!search.complete(&mut cdt, 0));
        if search.complete(&mut cdt, 2) {
            assert!(cdt.steiner_count() <= holed.steiner.len() + 2);
            assert_non_obtuse(&inst, &solution_from_cdt(&cdt, &inst.uid));
            solved += 1;
        } else {
            let after = solution_from_cdt(&cdt, &inst.uid);
            assert_eq!(after.steiner, holed.steiner);
            assert_eq!(after.edges, holed.edges);
            failed += 1;
        }
        cdt.check_invariants().unwrap();
        cdt.rollback(cp);
    }
    assert!(solved > 0, "no pair re-solved ({failed} failed)");
}
