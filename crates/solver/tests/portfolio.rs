//! Portfolio (seeded searches exchanging solutions), disk crossover and the anytime history.
//! Every solution is checked with the independent verifier.

mod common;
use common::{assert_non_obtuse, challenge, steps_session};

use nonobtuse_model::{Instance, Solution, solution_to_json};
use nonobtuse_solver::crossover::{CrossoverOptions, crossover};
use nonobtuse_solver::portfolio::{
    Message, Portfolio, PortfolioOptions, WorkerReport, plan_exchange,
};
use nonobtuse_solver::{Clock, Session, SolverOptions};
use rand_core::SeedableRng;

/// A clock that never advances (tests must not depend on time).
struct Frozen;
impl Clock for Frozen {
    fn now_ms(&self) -> f64 {
        0.0
    }
}

fn session_solution(instance: &Instance, seed: u64, steps: u64) -> (Session, Solution) {
    let mut s = steps_session(instance, seed, steps);
    while !s.step_units(50).done {}
    let sol = s.best_solution().unwrap();
    (s, sol)
}

/// A non-obtuse solution: construction to the first non-obtuse state plus `extra` steps.
fn feasible(instance: &Instance, seed: u64, extra: u64) -> Solution {
    let mut s = Session::new(
        instance,
        SolverOptions {
            seed,
            time_limit_ms: f64::INFINITY,
            max_steps: None,
        },
    )
    .unwrap();
    let mut at = None;
    loop {
        let p = s.step_units(10);
        if at.is_none() && p.best_steiner.is_some() {
            at = Some(p.steps);
        }
        if p.done || at.is_some_and(|a| p.steps >= a + extra) {
            break;
        }
    }
    s.best_solution().unwrap()
}

fn options(seed: u64, jobs: usize, steps: u64, exchange: u64) -> PortfolioOptions {
    PortfolioOptions {
        seed,
        jobs,
        time_limit_ms: f64::INFINITY,
        max_steps: Some(steps),
        exchange_steps: exchange,
        exchange_ms: 1000.0,
        crossover: true,
    }
}

#[test]
fn history_records_each_improvement_in_order() {
    let inst = challenge("simple-polygon_20_0dda68ed");
    let (s, sol) = session_solution(&inst, 3, 120);
    let h = s.history();
    assert!(!h.is_empty(), "a non-obtuse state was reached");
    for w in h.windows(2) {
        assert!(w[1].best_steiner < w[0].best_steiner, "{h:?}");
        assert!(w[1].steps >= w[0].steps, "{h:?}");
    }
    assert_eq!(h.last().unwrap().best_steiner, sol.steiner.len());
    assert_eq!(s.progress().best_steiner, Some(sol.steiner.len()));
    assert!(h.last().unwrap().steps <= s.progress().steps);
}

#[test]
fn warm_start_history_starts_at_the_given_count() {
    let inst = challenge("ortho_20_5a9e8244");
    let sol = feasible(&inst, 1, 20);
    assert_non_obtuse(&inst, &sol);
    let mut s = Session::from_solution(
        &inst,
        &sol,
        SolverOptions {
            seed: 9,
            time_limit_ms: f64::INFINITY,
            max_steps: Some(40),
        },
    )
    .unwrap();
    assert_eq!(s.history().len(), 1);
    assert_eq!(s.history()[0].steps, 0);
    assert_eq!(s.history()[0].best_steiner, sol.steiner.len());
    while !s.step_units(50).done {}
    let again = s.best_solution().unwrap();
    assert_non_obtuse(&inst, &again);
    assert!(again.steiner.len() <= sol.steiner.len());
}

#[test]
fn portfolio_with_a_step_budget_is_reproducible() {
    let inst = challenge("simple-polygon_20_0dda68ed");
    let run = |seed| {
        let mut p = Portfolio::new(&inst, options(seed, 3, 90, 30), None).unwrap();
        let sol = p.run(&Frozen, &|| false).unwrap();
        (solution_to_json(&sol), p.rounds(), p.total_steps(), sol)
    };
    let (a, rounds, steps, sol) = run(4);
    let (b, ..) = run(4);
    assert_eq!(a, b, "same seed, jobs and budget give the same file");
    assert_non_obtuse(&inst, &sol);
    assert_eq!(rounds, 2, "exchanges after 30 and 60 steps");
    assert!(steps >= 3 * 90, "{steps}");
    assert_eq!(sol.meta["jobs"], serde_json::json!(3));
    assert_eq!(sol.meta["seeds"], serde_json::json!([4, 5, 6]));
    assert_eq!(sol.meta["max_steps"], serde_json::json!(90));
    assert!(
        sol.meta["solver"]
            .as_str()
            .unwrap()
            .starts_with("nonobtuse ")
    );
    // The single-threaded driver takes the same decisions as the threaded one.
    let mut p = Portfolio::new(&inst, options(4, 3, 90, 30), None).unwrap();
    let c = solution_to_json(&p.run_steps(&Frozen).unwrap());
    assert_eq!(a, c);
}

#[test]
fn portfolio_best_is_the_best_of_its_workers_and_history_is_monotone() {
    let inst = challenge("point-set_20_0c4009d9");
    let mut p = Portfolio::new(&inst, options(0, 2, 120, 40), None).unwrap();
    let sol = p.run_steps(&Frozen).unwrap();
    assert_non_obtuse(&inst, &sol);
    for w in p.workers() {
        let r = w.report();
        if let Some(c) = r.best_steiner {
            assert!(sol.steiner.len() <= c);
            assert_non_obtuse(&inst, r.best.as_ref().unwrap());
        }
    }
    let h = p.history();
    assert_eq!(h.last().unwrap().best_steiner, sol.steiner.len());
    for w in h.windows(2) {
        assert!(w[1].best_steiner < w[0].best_steiner);
    }
}

#[test]
fn portfolio_warm_start_never_ends_worse() {
    let inst = challenge("ortho_20_5a9e8244");
    let start = feasible(&inst, 2, 20);
    assert_non_obtuse(&inst, &start);
    let mut p = Portfolio::new(&inst, options(1, 2, 60, 20), Some(&start)).unwrap();
    let sol = p.run(&Frozen, &|| false).unwrap();
    assert_non_obtuse(&inst, &sol);
    assert!(sol.steiner.len() <= start.steiner.len());
    assert_eq!(
        sol.meta["warm_start_steiner"],
        serde_json::json!(start.steiner.len())
    );
}

#[test]
fn plan_sends_the_best_to_worse_and_finished_workers() {
    let inst = challenge("ortho_20_5a9e8244");
    let a = feasible(&inst, 1, 0);
    let mut worse = a.clone();
    worse.steiner.push(worse.steiner[0].clone()); // only its count matters to the plan
    let report = |s: &Solution, finished| WorkerReport {
        best_steiner: Some(s.steiner.len()),
        best: Some(s.clone()),
        finished,
    };
    let none = WorkerReport {
        best_steiner: None,
        best: None,
        finished: false,
    };
    let plan = plan_exchange(&[report(&worse, false), report(&a, false), none.clone()]);
    assert_eq!(plan[0], Message::Adopt(a.clone()));
    assert_eq!(plan[2], Message::Adopt(a.clone()));
    assert_eq!(plan[1], Message::Continue);
    // Equal counts continue; a finished holder restarts from its own best.
    let plan = plan_exchange(&[report(&a, true), report(&a, false)]);
    assert_eq!(plan[0], Message::Adopt(a.clone()));
    assert_eq!(plan[1], Message::Continue);
    assert_eq!(
        plan_exchange(&[none.clone(), none]),
        vec![Message::Continue, Message::Continue]
    );
}

#[test]
fn crossover_results_verify_and_never_have_more_points() {
    let mut accepted = 0;
    let mut tries = 0;
    for uid in [
        "simple-polygon_20_0dda68ed",
        "point-set_20_0c4009d9",
        "ortho_20_5a9e8244",
    ] {
        let inst = challenge(uid);
        // B: right after construction (room to improve); J: another seed, improved a bit.
        let b = feasible(&inst, 11, 0);
        let j = feasible(&inst, 12, 30);
        assert_non_obtuse(&inst, &b);
        assert_non_obtuse(&inst, &j);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
        let opts = CrossoverOptions {
            tries: 3,
            equal_per_mille: 500,
            ..CrossoverOptions::default()
        };
        for partner in [Some(&j), None, Some(&b)] {
            for _ in 0..2 {
                let out = crossover(&inst, &b, partner, &mut rng, &opts);
                tries += out.tries;
                if let Some(s) = out.accepted {
                    accepted += 1;
                    assert_non_obtuse(&inst, &s);
                    assert!(s.steiner.len() <= b.steiner.len(), "{uid}");
                    assert_eq!(s.instance_uid, inst.uid);
                }
            }
        }
    }
    assert!(tries > 0, "admissible disks exist on these instances");
    eprintln!("crossover: {accepted} accepted");
}

#[test]
fn crossover_is_deterministic_and_safe_on_foreign_points() {
    let inst = challenge("simple-polygon_20_0dda68ed");
    let b = feasible(&inst, 11, 0);
    // J from another instance: its points may lie anywhere; they are skipped if they do not
    // fit, and only an exactly non-obtuse result is accepted.
    let other = challenge("point-set_20_0c4009d9");
    let j = feasible(&other, 1, 0);
    let opts = CrossoverOptions::default();
    let run = || {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(8);
        let out = crossover(&inst, &b, Some(&j), &mut rng, &opts);
        (
            out.accepted.map(|s| solution_to_json(&s)),
            out.tries,
            out.steps,
        )
    };
    let first = run();
    assert_eq!(first, run());
    if let Some(json) = first.0 {
        let s = nonobtuse_model::parse_solution(&json).unwrap();
        assert_non_obtuse(&inst, &s);
        assert!(s.steiner.len() <= b.steiner.len());
    }
}

/// A stop raised before a queued crossover begins ends the run at once: the crossover and
/// the restart after it never start, and the run does not go on to its step cap (without
/// the stop, it would run 2 × 200,000 steps).
#[test]
fn a_stop_before_a_crossover_ends_the_run_at_once() {
    let inst = challenge("point-set_20_0c4009d9");
    let b = feasible(&inst, 3, 0);
    let mut p = Portfolio::new(&inst, options(0, 2, 200_000, 40), None).unwrap();
    p.workers_mut()[1].receive(Message::Adopt(b));
    let sol = p.run(&Frozen, &|| true);
    assert!(sol.is_some(), "the best so far is still returned");
    assert_eq!(p.total_steps(), 0);
    assert_eq!(p.workers()[1].restarts(), 0, "the crossover did not start");
    assert_eq!(p.workers()[1].crossovers(), 0);
}

/// A stop raised in the middle of a step-capped run ends it within a step (or one crossover
/// try) per worker: far below the cap, whatever round or crossover was running.
#[test]
fn a_stop_during_a_run_ends_it_long_before_the_cap() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let inst = challenge("simple-polygon_20_0dda68ed");
    let mut p = Portfolio::new(&inst, options(5, 2, 200_000, 40), None).unwrap();
    // Every stop check before the 300th answers no; each lets at most one step, one
    // crossover try or one idle round (40 steps) happen.
    let calls = AtomicUsize::new(0);
    let stop = || calls.fetch_add(1, Ordering::SeqCst) >= 300;
    let sol = p.run(&Frozen, &stop).unwrap();
    assert!(
        calls.load(Ordering::SeqCst) > 300,
        "the stop was asked after it was raised"
    );
    assert!(p.total_steps() < 20_000, "{} steps", p.total_steps());
    assert!(p.rounds() >= 1, "the stop came after at least one exchange");
    assert_eq!(sol.meta["steps"], serde_json::json!(p.total_steps()));
}
