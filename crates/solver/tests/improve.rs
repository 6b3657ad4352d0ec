//! Improvement moves: every step keeps a valid non-obtuse CDT and never adds points; runs are
//! reproducible; warm starts round-trip; redundant points are removed; the final states pass
//! the independent verifier.

mod common;
use common::{challenge, steps_session};

use nonobtuse_cdt::Cdt;
use nonobtuse_exact::Point;
use nonobtuse_model::{Instance, Solution};
use nonobtuse_solver::internals::{
    Improver, MoveKind, MoveOutcome, cdt_from_solution, polish, solution_from_cdt,
};
use nonobtuse_solver::{Phase, WarmStartError};

/// The session's first non-obtuse state, as a solution.
fn first_feasible(instance: &Instance, seed: u64) -> Solution {
    let mut s = steps_session(instance, seed, 200_000);
    loop {
        let p = s.step_units(1);
        if p.phase != Phase::Construct || p.done {
            break;
        }
    }
    let sol = s.best_solution().expect("a solution");
    assert!(
        nonobtuse_verify::verify(instance, &sol).non_obtuse(),
        "{}: construction did not reach a non-obtuse state",
        instance.uid
    );
    sol
}

/// Adds needless points (edge midpoints and circumcentres of region triangles) wherever the
/// state stays non-obtuse.
fn make_wasteful(cdt: &mut Cdt, max_extra: usize) -> usize {
    let mut added = 0;
    let tris = cdt.region_triangles();
    for t in tris {
        if added >= max_extra {
            break;
        }
        if !cdt.is_triangle(t) || !cdt.in_region(t) {
            continue;
        }
        let [a, b, c] = cdt.triangle_points(t).map(|p| p.clone());
        for p in [
            Point::midpoint(&a, &b),
            Point::midpoint(&b, &c),
            Point::midpoint(&c, &a),
        ] {
            let cp = cdt.checkpoint();
            if cdt.insert(p).is_ok() && cdt.obtuse_count() == 0 {
                cdt.commit(cp);
                added += 1;
                break;
            }
            cdt.rollback(cp);
        }
    }
    added
}

fn assert_verified(instance: &Instance, cdt: &Cdt) {
    let sol = solution_from_cdt(cdt, &instance.uid);
    common::assert_non_obtuse(instance, &sol);
    assert_eq!(sol.steiner.len(), cdt.steiner_count());
}

/// Runs `steps` steps, checking the invariants after each; returns the number of accepted
/// improvements.
fn run_checked(instance: &Instance, cdt: &mut Cdt, imp: &mut Improver, steps: usize) -> usize {
    let mut improved = 0;
    let mut count = cdt.steiner_count();
    for i in 0..steps {
        let out = imp.step(cdt);
        cdt.check_invariants()
            .unwrap_or_else(|e| panic!("{} step {i} ({out:?}): {e}", instance.uid));
        assert_eq!(cdt.obtuse_count(), 0, "{} step {i} ({out:?})", instance.uid);
        let now = cdt.steiner_count();
        match out {
            MoveOutcome::Improved { removed, .. } => {
                assert!(removed >= 1);
                assert_eq!(now + removed, count, "{} step {i}", instance.uid);
                improved += 1;
            }
            MoveOutcome::Plateau { .. } | MoveOutcome::Failed { .. } | MoveOutcome::Idle => {
                assert_eq!(now, count, "{} step {i} ({out:?})", instance.uid);
            }
        }
        count = now;
        if let MoveOutcome::Idle = out {
            break;
        }
    }
    improved
}

const SMALL: [&str; 5] = [
    "point-set_10_c04b0024",
    "ortho_20_5a9e8244",
    "simple-polygon_20_0dda68ed",
    "simple-polygon-exterior_10_a5f0f2fc",
    "simple-polygon-exterior-20_20_0f96fb2c",
];

#[test]
fn every_step_keeps_a_valid_non_obtuse_state_and_never_adds_points() {
    let mut tried = [0u64; 5];
    let mut plateau = 0;
    for (k, uid) in SMALL.iter().enumerate() {
        let inst = challenge(uid);
        let sol = first_feasible(&inst, k as u64);
        let mut cdt = cdt_from_solution(&inst, &sol).unwrap();
        assert_eq!(cdt.obtuse_count(), 0, "{uid}: warm start is obtuse");
        let start = cdt.steiner_count();
        let mut imp = Improver::new(k as u64);
        run_checked(&inst, &mut cdt, &mut imp, 120);
        assert!(cdt.steiner_count() <= start);
        let st = imp.stats();
        assert_eq!(st.steps, st.tried.iter().sum::<u64>());
        assert_eq!(st.removed as usize, start - cdt.steiner_count());
        for (t, n) in tried.iter_mut().zip(st.tried) {
            *t += n;
        }
        plateau += st.plateau.iter().sum::<u64>();
        assert_verified(&inst, &cdt);
        polish(&mut cdt);
        cdt.check_invariants().unwrap();
        assert_eq!(cdt.obtuse_count(), 0);
        assert_verified(&inst, &cdt);
    }
    // Every kind of move ran under the checks above, and some equal-count moves were taken.
    for kind in MoveKind::ALL {
        assert!(tried[kind.index()] > 0, "{} never tried", kind.name());
    }
    assert!(plateau > 0);
}

#[test]
fn wasteful_starts_lose_their_needless_points() {
    for uid in [
        "ortho_20_5a9e8244",
        "simple-polygon_20_0dda68ed",
        "point-set_10_c04b0024",
    ] {
        let inst = challenge(uid);
        let sol = first_feasible(&inst, 3);
        let mut cdt = cdt_from_solution(&inst, &sol).unwrap();
        let base = cdt.steiner_count();
        let extra = make_wasteful(&mut cdt, 8);
        assert!(extra > 0, "{uid}: no needless point could be added");
        assert_eq!(cdt.obtuse_count(), 0);
        let start = cdt.steiner_count();
        assert_eq!(start, base + extra);
        let mut imp = Improver::new(11);
        let improved = run_checked(&inst, &mut cdt, &mut imp, 150);
        assert!(improved >= 1, "{uid}: nothing removed");
        assert!(
            cdt.steiner_count() < start,
            "{uid}: {start} -> {}",
            cdt.steiner_count()
        );
        assert_verified(&inst, &cdt);
    }
}

#[test]
fn seeded_runs_are_reproducible() {
    let inst = challenge("simple-polygon_20_0dda68ed");
    let sol = first_feasible(&inst, 1);
    let run = |seed: u64| {
        let mut cdt = cdt_from_solution(&inst, &sol).unwrap();
        make_wasteful(&mut cdt, 5);
        let mut imp = Improver::new(seed);
        let outcomes: Vec<MoveOutcome> = (0..80).map(|_| imp.step(&mut cdt)).collect();
        let pts: Vec<Point> = cdt
            .steiner_vertices()
            .iter()
            .map(|&v| cdt.point(v).clone())
            .collect();
        (pts, outcomes, imp.stats().clone())
    };
    let a = run(5);
    let b = run(5);
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    assert_eq!(a.2, b.2);
}

#[test]
fn reset_restarts_with_a_sweep_on_a_replaced_state() {
    let (inst, mut cdt) = square(&[(2, 2)]);
    let mut imp = Improver::new(3);
    assert!(matches!(imp.step(&mut cdt), MoveOutcome::Improved { .. }));
    // A new state with needless points: after reset the sweep removes them.
    let (_, mut other) = square(&[(2, 2), (2, 0)]);
    imp.reset();
    run_checked(&inst, &mut other, &mut imp, 20);
    assert_eq!(other.steiner_count(), 0);
    assert_eq!(imp.stats().removed, 3);
}

fn sorted_steiner(cdt: &Cdt) -> Vec<Point> {
    let mut v: Vec<Point> = cdt
        .steiner_vertices()
        .iter()
        .map(|&v| cdt.point(v).clone())
        .collect();
    v.sort();
    v
}

#[test]
fn warm_start_round_trip() {
    for uid in SMALL {
        let inst = challenge(uid);
        let sol = first_feasible(&inst, 2);
        let cdt = cdt_from_solution(&inst, &sol).unwrap();
        cdt.check_invariants().unwrap();
        assert_eq!(cdt.obtuse_count(), 0, "{uid}");
        let mut want = sol.steiner.clone();
        want.sort();
        assert_eq!(sorted_steiner(&cdt), want, "{uid}");
        // Export and re-import: the same Steiner set, still verified.
        let back = solution_from_cdt(&cdt, &inst.uid);
        assert_verified(&inst, &cdt);
        let again = cdt_from_solution(&inst, &back).unwrap();
        assert_eq!(sorted_steiner(&again), want, "{uid}");
    }
}

fn err_of(r: Result<Cdt, WarmStartError>) -> String {
    match r {
        Ok(_) => panic!("a broken solution was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn broken_solutions_give_clear_errors() {
    let inst = challenge("ortho_20_5a9e8244");
    let sol = first_feasible(&inst, 0);
    assert!(!sol.steiner.is_empty());

    let mut wrong_uid = sol.clone();
    wrong_uid.instance_uid = "something-else".into();
    let e = err_of(cdt_from_solution(&inst, &wrong_uid));
    assert!(e.contains("something-else") && e.contains(&inst.uid), "{e}");

    let mut bad_edge = sol.clone();
    let total = inst.points.len() + sol.steiner.len();
    bad_edge.edges.push([0, total + 7]);
    let e = err_of(cdt_from_solution(&inst, &bad_edge));
    assert!(
        e.contains(&format!("{}", total + 7)) && e.contains("edge"),
        "{e}"
    );

    let mut outside = sol.clone();
    let max_x = inst
        .points
        .iter()
        .map(|p| p.to_f64().0)
        .fold(f64::MIN, f64::max);
    outside
        .steiner
        .push(Point::from_i64(max_x as i64 + 1000, 0));
    let e = err_of(cdt_from_solution(&inst, &outside));
    assert!(
        e.contains("outside") && e.contains(&format!("{}", sol.steiner.len())),
        "{e}"
    );

    let mut dup = sol.clone();
    dup.steiner.push(inst.points[0].clone());
    let e = err_of(cdt_from_solution(&inst, &dup));
    assert!(e.contains("Steiner point"), "{e}");
    // The kernel's refusal is kept as the typed source, not flattened into the message only.
    match cdt_from_solution(&inst, &dup) {
        Err(e @ WarmStartError::Insert { .. }) => {
            assert!(std::error::Error::source(&e).is_some())
        }
        other => panic!("expected an insertion error, got {:?}", other.err()),
    }
    assert!(matches!(
        cdt_from_solution(&inst, &wrong_uid),
        Err(WarmStartError::WrongInstance { .. })
    ));
}

fn square(steiner: &[(i64, i64)]) -> (Instance, Cdt) {
    let pts = vec![
        Point::from_i64(0, 0),
        Point::from_i64(4, 0),
        Point::from_i64(4, 4),
        Point::from_i64(0, 4),
    ];
    let inst = Instance {
        uid: "square".into(),
        points: pts.clone(),
        boundary: vec![0, 1, 2, 3],
        constraints: vec![],
        warnings: vec![],
    };
    let mut cdt = Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap();
    for &(x, y) in steiner {
        cdt.insert(Point::from_i64(x, y)).unwrap();
    }
    (inst, cdt)
}

#[test]
fn pure_removal_deletes_a_needless_centre() {
    let (inst, mut cdt) = square(&[(2, 2)]);
    assert_eq!(cdt.obtuse_count(), 0);
    assert_eq!(cdt.steiner_count(), 1);
    let mut imp = Improver::new(0);
    let out = imp.step(&mut cdt);
    assert_eq!(
        out,
        MoveOutcome::Improved {
            kind: MoveKind::Remove,
            removed: 1
        }
    );
    assert_eq!(cdt.steiner_count(), 0);
    cdt.check_invariants().unwrap();
    assert_verified(&inst, &cdt);
    // Nothing left to do.
    assert_eq!(imp.step(&mut cdt), MoveOutcome::Idle);
}

#[test]
fn redundant_points_on_the_boundary_and_inside_all_go() {
    let (inst, mut cdt) = square(&[(2, 2), (2, 0), (4, 2)]);
    assert_eq!(cdt.obtuse_count(), 0);
    assert_eq!(cdt.steiner_count(), 3);
    let mut imp = Improver::new(9);
    run_checked(&inst, &mut cdt, &mut imp, 50);
    assert_eq!(cdt.steiner_count(), 0);
    assert_verified(&inst, &cdt);
}

fn octagon() -> (Instance, Cdt) {
    // Eight cocircular points (r² = 29): every triangulation without Steiner points has
    // obtuse triangles; a single point near the centre fixes it with slack.
    let pts: Vec<Point> = [
        (5, 2),
        (2, 5),
        (-2, 5),
        (-5, 2),
        (-5, -2),
        (-2, -5),
        (2, -5),
        (5, -2),
    ]
    .iter()
    .map(|&(x, y)| Point::from_i64(x, y))
    .collect();
    let boundary: Vec<usize> = (0..8).collect();
    let inst = Instance {
        uid: "octagon".into(),
        points: pts.clone(),
        boundary: boundary.clone(),
        constraints: vec![],
        warnings: vec![],
    };
    let cdt = Cdt::new(pts, &boundary, &[]).unwrap();
    (inst, cdt)
}

fn q(n: i64, d: i64) -> nonobtuse_exact::BigRational {
    nonobtuse_exact::BigRational::new(n.into(), d.into())
}

#[test]
fn needed_points_are_kept() {
    let (inst, mut cdt) = octagon();
    assert!(cdt.obtuse_count() > 0);
    cdt.insert(Point::new(q(1, 3), q(2, 7))).unwrap();
    assert_eq!(cdt.obtuse_count(), 0);
    let mut imp = Improver::new(4);
    let improved = run_checked(&inst, &mut cdt, &mut imp, 40);
    assert_eq!(improved, 0);
    assert_eq!(cdt.steiner_count(), 1);
    assert_verified(&inst, &cdt);
}

#[test]
fn polish_simplifies_coordinates() {
    let (inst, mut cdt) = octagon();
    let messy = Point::new(q(1_234_567, 3_000_001), q(-2_000_003, 7_000_009));
    cdt.insert(messy.clone()).unwrap();
    assert_eq!(cdt.obtuse_count(), 0);
    let n = polish(&mut cdt);
    assert_eq!(n, 1);
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.obtuse_count(), 0);
    assert_eq!(cdt.steiner_count(), 1);
    let v = cdt.steiner_vertices()[0];
    assert!(cdt.point(v).bit_size() < messy.bit_size());
    assert!(cdt.point(v).is_integral(), "{}", cdt.point(v));
    assert_verified(&inst, &cdt);
    // Already simple: a second polish changes nothing.
    assert_eq!(polish(&mut cdt), 0);
}

#[test]
fn polish_keeps_points_on_their_segment() {
    // Triangle obtuse at (5, 4) over the base (0,0)-(10,0): the only one-point fix is the
    // exact foot (5, 0), which polish must not move off the base or away.
    let pts = vec![
        Point::from_i64(0, 0),
        Point::from_i64(10, 0),
        Point::from_i64(5, 4),
    ];
    let inst = Instance {
        uid: "tri".into(),
        points: pts.clone(),
        boundary: vec![0, 1, 2],
        constraints: vec![],
        warnings: vec![],
    };
    let mut cdt = Cdt::new(pts, &[0, 1, 2], &[]).unwrap();
    assert_eq!(cdt.obtuse_count(), 1);
    cdt.insert(Point::from_i64(5, 0)).unwrap();
    assert_eq!(cdt.obtuse_count(), 0);
    assert_eq!(polish(&mut cdt), 0);
    let v = cdt.steiner_vertices()[0];
    assert_eq!(*cdt.point(v), Point::from_i64(5, 0));
    assert_verified(&inst, &cdt);
}
