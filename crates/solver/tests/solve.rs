//! End-to-end: the solver reaches a non-obtuse triangulation that the independent verifier
//! accepts, on small challenge instances of every type and on hand-made degenerate inputs.

mod common;
use common::{assert_non_obtuse, challenge};

use nonobtuse_exact::{BigInt, Point};
use nonobtuse_model::{Instance, Solution, solution_to_json};
use nonobtuse_solver::{Session, SolverError, SolverOptions, WarmStartError};

/// Runs construction to the end plus a bounded amount of improvement.
fn solve(instance: &Instance, seed: u64, max_steps: u64) -> (Session, Solution) {
    let options = SolverOptions {
        seed,
        time_limit_ms: f64::INFINITY,
        max_steps: Some(max_steps),
    };
    let mut s = Session::new(instance, options).unwrap();
    let mut feasible_at = None;
    loop {
        let p = s.step_units(20);
        if p.best_steiner.is_some() && feasible_at.is_none() {
            feasible_at = Some(p.steps);
        }
        // Construction to the first non-obtuse state, then a little improvement.
        if p.done || feasible_at.is_some_and(|f| p.steps > f + 100) {
            break;
        }
    }
    let sol = s.best_solution().expect("a solution");
    (s, sol)
}

#[test]
fn small_challenge_instances_of_every_type() {
    for uid in [
        "point-set_10_c04b0024",
        "point-set_20_0c4009d9",
        "ortho_10_d2723dcc",
        "ortho_20_5a9e8244",
        "simple-polygon_10_272aa6ea",
        "simple-polygon_20_0dda68ed",
        "simple-polygon-exterior_10_310dc6c7",
        "simple-polygon-exterior_20_2a7302a0",
        "simple-polygon-exterior-20_10_15783346",
        "simple-polygon-exterior-20_40_317d3f6d",
    ] {
        let inst = challenge(uid);
        let (s, sol) = solve(&inst, 1, 20_000);
        assert_non_obtuse(&inst, &sol);
        let p = s.progress();
        assert_eq!(p.best_steiner, Some(sol.steiner.len()), "{uid}");
        assert!(p.first_feasible_ms.is_some());
        assert_eq!(sol.meta["seed"], serde_json::json!(1));
        assert!(
            sol.meta["solver"]
                .as_str()
                .unwrap()
                .starts_with("nonobtuse ")
        );
    }
}

fn inst(uid: &str, pts: &[(i64, i64)], boundary: &[usize], constraints: &[[usize; 2]]) -> Instance {
    Instance {
        uid: uid.to_string(),
        points: pts.iter().map(|&(x, y)| Point::from_i64(x, y)).collect(),
        boundary: boundary.to_vec(),
        constraints: constraints.to_vec(),
        warnings: Vec::new(),
    }
}

#[test]
fn collinear_boundary_vertices() {
    // A 12 x 4 rectangle whose long sides pass through extra boundary vertices.
    let i = inst(
        "collinear",
        &[(0, 0), (5, 0), (12, 0), (12, 4), (7, 4), (3, 4), (0, 4)],
        &[0, 1, 2, 3, 4, 5, 6],
        &[],
    );
    let (_, sol) = solve(&i, 0, 20_000);
    assert_non_obtuse(&i, &sol);
}

#[test]
fn input_points_inside_boundary_edges() {
    // Points 4 and 5 lie inside boundary edges but are not on the boundary cycle.
    let i = inst(
        "on-edge",
        &[(0, 0), (20, 0), (20, 10), (0, 10), (7, 0), (20, 3), (9, 5)],
        &[0, 1, 2, 3],
        &[],
    );
    let (_, sol) = solve(&i, 0, 20_000);
    assert_non_obtuse(&i, &sol);
}

#[test]
fn lattice_instance() {
    let mut pts = Vec::new();
    for y in 0..4 {
        for x in 0..5 {
            pts.push((3 * x, 2 * y));
        }
    }
    // boundary: bottom row left to right, right column up, top row right to left, left down
    let id = |x: usize, y: usize| y * 5 + x;
    let mut b = Vec::new();
    for x in 0..5 {
        b.push(id(x, 0));
    }
    for y in 1..4 {
        b.push(id(4, y));
    }
    for x in (0..4).rev() {
        b.push(id(x, 3));
    }
    for y in (1..3).rev() {
        b.push(id(0, y));
    }
    let i = inst("lattice", &pts, &b, &[[id(1, 1), id(3, 2)]]);
    let (_, sol) = solve(&i, 0, 20_000);
    assert_non_obtuse(&i, &sol);
}

#[test]
fn thin_sliver_polygon() {
    let i = inst(
        "sliver",
        &[(0, 0), (400, 3), (800, 0), (800, 7), (0, 5)],
        &[0, 1, 2, 3, 4],
        &[],
    );
    let (_, sol) = solve(&i, 0, 50_000);
    assert_non_obtuse(&i, &sol);
}

#[test]
fn coordinates_near_2_pow_31() {
    let m = (1i64 << 31) - 1;
    let i = inst(
        "huge",
        &[
            (-m, -m),
            (m, -m + 12345),
            (m - 7, m),
            (-m + 3, m - 99),
            (1000, -77),
        ],
        &[0, 1, 2, 3],
        &[],
    );
    let (_, sol) = solve(&i, 0, 20_000);
    assert_non_obtuse(&i, &sol);
    let big = BigInt::from(m);
    assert!(i.points.iter().any(|p| p.x().numer() == &big));
}

#[test]
fn same_seed_same_budget_same_solution() {
    let inst = challenge("simple-polygon-exterior-20_10_15783346");
    let run = |seed: u64| {
        let options = SolverOptions {
            seed,
            time_limit_ms: f64::INFINITY,
            max_steps: Some(150),
        };
        let mut s = Session::new(&inst, options).unwrap();
        s.step_units(1000);
        solution_to_json(&s.best_solution().unwrap())
    };
    let a = run(7);
    assert_eq!(a, run(7));
    assert!(a.contains("\"seed\":7") || !a.contains("meta"));
}

#[test]
fn session_warm_start_continues_from_a_solution() {
    let inst = challenge("simple-polygon_20_0dda68ed");
    let (_, first) = solve(&inst, 1, 20_000);
    assert_non_obtuse(&inst, &first);
    let options = SolverOptions {
        seed: 4,
        time_limit_ms: f64::INFINITY,
        max_steps: Some(300),
    };
    let mut warm = Session::from_solution(&inst, &first, options).unwrap();
    // The start is already non-obtuse: the session reports it at once and never gets worse.
    assert_eq!(warm.progress().best_steiner, Some(first.steiner.len()));
    let p = warm.step_units(300);
    assert!(p.best_steiner.unwrap() <= first.steiner.len());
    assert_non_obtuse(&inst, &warm.best_solution().unwrap());
}

#[test]
fn session_warm_start_rejects_a_foreign_solution() {
    let inst = challenge("simple-polygon-exterior-20_10_15783346");
    let (_, mut sol) = solve(&inst, 3, 100);
    sol.instance_uid = "someone-else".into();
    let err = Session::from_solution(&inst, &sol, SolverOptions::default())
        .err()
        .expect("a foreign solution is refused")
        .to_string();
    assert!(err.contains("someone-else"), "{err}");
    // The typed cause is kept: BadStart's source is the warm start's WrongInstance.
    match Session::from_solution(&inst, &sol, SolverOptions::default()) {
        Err(e @ SolverError::BadStart { .. }) => {
            let source = std::error::Error::source(&e).expect("BadStart keeps its source");
            let w = source
                .downcast_ref::<WarmStartError>()
                .expect("a WarmStartError");
            assert!(matches!(w, WarmStartError::WrongInstance { .. }), "{w}");
        }
        other => panic!("expected BadStart, got {:?}", other.err()),
    }
}

#[test]
fn session_meta_records_the_run() {
    let inst = challenge("simple-polygon_20_0dda68ed");
    let (s, sol) = solve(&inst, 5, 400);
    let m = &sol.meta;
    assert_eq!(m["seed"], serde_json::json!(5));
    assert_eq!(m["max_steps"], serde_json::json!(400));
    assert_eq!(m["steps"], serde_json::json!(s.progress().steps));
    // An unlimited time budget is left out (JSON has no infinity); no warm start, no jobs.
    assert!(!m.contains_key("time_limit_ms") && !m.contains_key("warm_start_steiner"));
    assert!(!m.contains_key("jobs"));
    let options = SolverOptions {
        seed: 6,
        time_limit_ms: 5_000.0,
        max_steps: Some(10),
    };
    let mut warm = Session::from_solution(&inst, &sol, options).unwrap();
    warm.step_units(10);
    let m = warm.best_solution().unwrap().meta;
    assert_eq!(
        m["warm_start_steiner"],
        serde_json::json!(sol.steiner.len())
    );
    assert_eq!(m["time_limit_ms"], serde_json::json!(5_000.0));
    assert_eq!(serde_json::Value::Object(m), warm.run_meta().to_value());
}

#[test]
fn a_thousand_point_set_makes_steady_progress() {
    // Nothing may assume n <= 250: 1,000 uniform random points (like the challenge point
    // sets, four times larger) lose most of their obtuse triangles in a few hundred steps.
    use rand_core::{RngCore, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    let mut seen = std::collections::BTreeSet::new();
    let mut pts: Vec<(i64, i64)> = Vec::new();
    while pts.len() < 1000 {
        let p = (
            (rng.next_u64() % 10_000) as i64,
            (rng.next_u64() % 10_000) as i64,
        );
        if seen.insert(p) {
            pts.push(p);
        }
    }
    // The convex hull as boundary (monotone chain).
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    idx.sort_by_key(|&i| pts[i]);
    let cross = |o: (i64, i64), a: (i64, i64), b: (i64, i64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<usize> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let order: Vec<usize> = if pass == 0 {
            idx.clone()
        } else {
            idx.iter().rev().copied().collect()
        };
        for i in order {
            while hull.len() >= start + 2
                && cross(pts[hull[hull.len() - 2]], pts[hull[hull.len() - 1]], pts[i]) <= 0
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    let instance = inst("random-1000", &pts, &hull, &[]);
    let options = SolverOptions {
        seed: 0,
        time_limit_ms: f64::INFINITY,
        max_steps: Some(300),
    };
    let mut s = Session::new(&instance, options).unwrap();
    let initial = s.progress().obtuse;
    assert!(
        initial > 500,
        "a random point set starts with many obtuse triangles"
    );
    let p = s.step_units(300);
    assert!(
        p.obtuse * 2 < initial,
        "300 steps left {} of {initial} obtuse triangles",
        p.obtuse
    );
    // The best (still infeasible) state is one the independent verifier accepts as a valid
    // triangulation, with no more obtuse triangles than the current state.
    let sol = s.best_solution().expect("a best state");
    let report = nonobtuse_verify::verify(&instance, &sol);
    assert!(
        report.valid,
        "{:?}",
        report.errors.first().map(|e| &e.message)
    );
    assert!(report.obtuse_triangles <= p.obtuse);
    assert_eq!(report.steiner_points, sol.steiner.len());
}

/// A clock that reads +∞, as the CLI's clock does after SIGINT/SIGTERM.
struct AtInfinity;

impl nonobtuse_solver::Clock for AtInfinity {
    fn now_ms(&self) -> f64 {
        f64::INFINITY
    }
}

#[test]
fn a_clock_at_infinity_stops_the_session_and_keeps_its_best() {
    let instance = challenge("point-set_10_c04b0024");
    let mut s = Session::new(&instance, SolverOptions::default()).unwrap();
    let p = s.step(&AtInfinity, 50.0);
    assert!(
        p.done,
        "a session whose clock reads +inf is done after one call"
    );
    let before = s.progress().steps;
    s.step(&AtInfinity, 50.0);
    assert_eq!(
        s.progress().steps,
        before,
        "a done session does no more steps"
    );
    let sol = s
        .best_solution()
        .expect("the state so far is still offered");
    assert_eq!(sol.instance_uid, instance.uid);
}
