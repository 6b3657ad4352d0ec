//! Unit tests of the engine's Phase A moves on small and copied challenge instances.

use super::*;
use crate::cost::{non_superseded_count, trial_cost, trial_cost_ns};

fn inst(points: &[(i64, i64)], boundary: &[usize]) -> Instance {
    Instance {
        uid: "t".into(),
        points: points.iter().map(|&(x, y)| Point::from_i64(x, y)).collect(),
        boundary: boundary.to_vec(),
        constraints: Vec::new(),
        warnings: Vec::new(),
    }
}

#[test]
fn lepp_point_on_constrained_long_edge_is_the_foot() {
    // One triangle obtuse at (4, 1) over the boundary edge (0,0)-(10,0).
    let e = Engine::new(&inst(&[(0, 0), (10, 0), (4, 1)], &[0, 1, 2]), 0).unwrap();
    let t = e.cdt.obtuse_triangles()[0];
    assert_eq!(e.lepp_point(t), Some(Point::from_i64(4, 0)));
}

#[test]
fn lepp_follows_the_path_to_the_terminal_pair() {
    // Obtuse triangle (0,0),(20,0),(10,9) (96°) above an acute one whose longest edge is
    // the shared one: the terminal pair's shared edge gets a point near its midpoint.
    let e = Engine::new(
        &inst(&[(0, 0), (10, -12), (20, 0), (10, 9)], &[0, 1, 2, 3]),
        0,
    )
    .unwrap();
    let obt = e.cdt.obtuse_triangles();
    assert_eq!(obt.len(), 1);
    let p = e.lepp_point(obt[0]).unwrap();
    assert_eq!(p.y(), &nonobtuse_exact::BigRational::from_integer(0.into()));
    let (x, _) = p.to_f64();
    assert!((x - 10.0).abs() <= 20.0 / 64.0);
}

/// A challenge instance from the test fixtures (for the crate's unit tests).
pub(crate) fn challenge(uid: &str) -> Instance {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/challenge")
        .join(format!("{uid}.instance.json"));
    nonobtuse_model::parse_instance(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn kicks_never_make_the_state_worse_and_keep_the_kernel_valid() {
    let inst = challenge("simple-polygon-exterior_20_2a7302a0");
    let mut e = Engine::new(&inst, 5).unwrap();
    // A partly constructed state with obtuse triangles left.
    for _ in 0..6 {
        e.construct_step();
    }
    let mut accepted = 0;
    for _ in 0..40 {
        if e.cdt.obtuse_count() == 0 {
            break;
        }
        let before = (e.cdt.obtuse_count(), e.cdt.steiner_count());
        let ok = e.kick();
        let after = (e.cdt.obtuse_count(), e.cdt.steiner_count());
        e.cdt.check_invariants().unwrap();
        if ok {
            accepted += 1;
            assert!(after < before, "{before:?} -> {after:?}");
        } else {
            assert_eq!(after, before);
        }
    }
    assert!(accepted > 0, "no kick was ever accepted");
}

#[test]
fn trial_cost_matches_a_full_recount() {
    let inst = challenge("point-set_60_27bc003d");
    let mut e = Engine::new(&inst, 2).unwrap();
    for _ in 0..5 {
        e.construct_step();
    }
    let base = non_superseded_count(&e.cdt);
    let mut checked = 0;
    for t in e.cdt.obtuse_triangles().into_iter().take(12) {
        for p in e.candidates(t) {
            let cp = e.cdt.checkpoint();
            if e.cdt.insert_from(p, t).is_err() {
                e.cdt.rollback(cp);
                continue;
            }
            let full = cost_of(&e.cdt);
            assert_eq!(trial_cost(&mut e.cdt, cp, base), full);
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} trial insertions");
}

#[test]
fn a_trial_predicts_the_count_after_the_same_insertion() {
    // greedy_move carries a trial's non-superseded count over to the move it applies
    // (inserted without a hint, as `apply` does) instead of recounting the whole state.
    let inst = challenge("point-set_60_27bc003d");
    let mut e = Engine::new(&inst, 2).unwrap();
    for _ in 0..5 {
        e.construct_step();
    }
    let base = non_superseded_count(&e.cdt);
    let mut checked = 0;
    for t in e.cdt.obtuse_triangles().into_iter().take(12) {
        for p in e.candidates(t) {
            let cp = e.cdt.checkpoint();
            if e.cdt.insert_from(p.clone(), t).is_err() {
                e.cdt.rollback(cp);
                continue;
            }
            let (_, ns) = trial_cost_ns(&mut e.cdt, cp, base);
            let cp = e.cdt.checkpoint();
            if e.cdt.insert(p).is_ok() {
                assert_eq!(ns, non_superseded_count(&e.cdt));
                checked += 1;
            }
            e.cdt.rollback(cp);
        }
    }
    assert!(checked >= 20, "only {checked} insertions");
}

#[test]
fn bests_are_copied_each_time_up_to_the_threshold_then_per_tenth() {
    use super::{COPY_EVERY_BEST_FROM, COPY_EVERY_BEST_MAX_INPUT, worth_copy};
    let m = COPY_EVERY_BEST_FROM;
    let small = COPY_EVERY_BEST_MAX_INPUT;
    assert!(worth_copy(0, 1, small) && worth_copy(m, m + 1, small) && worth_copy(m - 1, m, small));
    // Above the threshold: only once a tenth fewer than the last copy.
    assert!(!worth_copy(m + 1, m + 2, small));
    assert!(!worth_copy(1000, 1100, small));
    assert!(worth_copy(990, 1100, small));
    assert!(worth_copy(5000, usize::MAX, small));
    // Large inputs: per tenth at every count, and always the first non-obtuse state.
    let large = small + 1;
    assert!(!worth_copy(m, m + 1, large) && !worth_copy(20, 21, large));
    assert!(worth_copy(18, 20, large) && worth_copy(0, 1, large));
}

#[test]
fn prunes_remove_points_without_adding_obtuse_triangles() {
    let inst = challenge("point-set_60_27bc003d");
    let mut e = Engine::new(&inst, 3).unwrap();
    // Plain greedy steps (no prunes, kicks or resets) pile up some points first.
    for _ in 0..40 {
        let targets = e.targets();
        if targets.is_empty() {
            break;
        }
        e.greedy_move(&targets);
    }
    let (obtuse, steiner) = (e.cdt.obtuse_count(), e.cdt.steiner_count());
    let removed = e.prune();
    e.cdt.check_invariants().unwrap();
    assert!(e.cdt.obtuse_count() <= obtuse);
    assert_eq!(e.cdt.steiner_count(), steiner - removed);
    assert!(
        removed > 0,
        "greedy steps always leave some points that no longer help"
    );
}

#[test]
fn prunes_skip_only_points_whose_removal_still_fails() {
    let inst = challenge("point-set_60_27bc003d");
    let mut e = Engine::new(&inst, 5).unwrap();
    let mut checked = 0;
    for round in 0..6 {
        for _ in 0..15 {
            let targets = e.targets();
            if targets.is_empty() {
                break;
            }
            e.greedy_move(&targets);
        }
        e.prune();
        // Every point the next prune would skip really stays: removing it fails or adds
        // an obtuse triangle.
        for v in e.cdt.steiner_vertices() {
            if e.prune_failed.get(v as usize) != Some(&e.star_signature(v)) {
                continue;
            }
            let before = e.cdt.obtuse_count();
            let cp = e.cdt.checkpoint();
            let removable = e.cdt.remove(v).is_ok() && e.cdt.obtuse_count() <= before;
            e.cdt.rollback(cp);
            assert!(
                !removable,
                "round {round}: vertex {v} was skipped but removable"
            );
            checked += 1;
        }
    }
    assert!(checked > 0, "some points were skipped");
}

#[test]
fn needles_are_counted() {
    // A right triangle split by a point next to its hypotenuse: the flat triangle on the
    // hypotenuse is a needle, the other two are not.
    let mut e = Engine::new(&inst(&[(0, 0), (100, 0), (0, 100)], &[0, 1, 2]), 0).unwrap();
    let cp = e.cdt.checkpoint();
    e.cdt.insert(Point::from_i64(49, 50)).unwrap();
    assert_eq!(e.needles_among(&e.cdt.created_since(&cp)), 1);
    e.cdt.rollback(cp);
    let cp = e.cdt.checkpoint();
    e.cdt.insert(Point::from_i64(30, 30)).unwrap();
    assert_eq!(e.needles_among(&e.cdt.created_since(&cp)), 0);
}

#[test]
fn large_inputs_target_the_obtuse_triangles_at_the_last_point_first() {
    // 600 scattered points in a square: a large input.
    let mut pts = vec![(0, 0), (100_000, 0), (100_000, 100_000), (0, 100_000)];
    let mut x: u64 = 12_345;
    while pts.len() < 604 {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let p = (
            1 + ((x >> 33) % 99_998) as i64,
            1 + ((x >> 13) % 99_998) as i64,
        );
        if !pts.contains(&p) {
            pts.push(p);
        }
    }
    let mut e = Engine::new(&inst(&pts, &[0, 1, 2, 3]), 3).unwrap();
    assert!(e.n > LARGE_INPUT);
    let limit = e.strategy().max_targets;
    // Early moves nearly all fix something; the followed ones come later.
    let mut followed = 0;
    for _ in 0..3000 {
        if followed >= 3 {
            break;
        }
        if e.cdt.obtuse_count() == 0 {
            break;
        }
        let targets = e.targets();
        e.greedy_move(&targets);
        let Some(&v) = e.changed.last() else {
            continue;
        };
        let follow = e.follow.clone();
        for &t in &follow {
            assert!(e.cdt.triangle(t).contains(&v));
            assert!(e.cdt.in_region(t) && e.cdt.obtuse_corner(t).is_some());
        }
        if follow.is_empty() {
            continue;
        }
        followed += 1;
        let next = e.targets();
        let k = follow.len().min(limit / 2);
        assert_eq!(&next[..k], &follow[..k]);
        e.follow = follow;
    }
    assert!(followed > 0);
}

#[test]
fn large_orthogonal_polygons_start_from_the_rectangle_construction() {
    let inst = crate::rect::tests::histogram(140, 3);
    assert!(inst.points.len() > LARGE_INPUT);
    let mut e = Engine::new(&inst, 1).unwrap();
    assert!(e.cdt.obtuse_count() > 0);
    e.step();
    let first = e.steiner();
    assert_eq!(e.obtuse(), 0);
    assert!(e.best_feasible_steiner().is_some());
    // Prune passes thin it without losing non-obtuseness, then Phase B takes over.
    while e.thin {
        e.step();
        assert_eq!(e.obtuse(), 0);
    }
    assert!(e.steiner() < first);
    e.step();
    e.step();
    assert_eq!(e.phase(), Phase::Improve);
    // A small input keeps the greedy construction while it makes progress: it reaches a
    // non-obtuse state on its own, and the rectangle construction never replaces it.
    let small = crate::rect::tests::histogram(20, 3);
    let mut e = Engine::new(&small, 1).unwrap();
    e.step();
    assert!(!e.thin);
    assert!(e.steiner() < 10, "{}", e.steiner());
    while e.best_feasible_steiner().is_none() {
        assert!(!e.thin);
        e.step();
    }
    for _ in 0..5 * small.points.len() {
        e.step();
        assert!(!e.thin);
    }
}

#[test]
fn a_small_orthogonal_polygon_falls_back_to_the_rectangle_construction() {
    let small = crate::rect::tests::histogram(20, 3);
    assert!(small.points.len() <= LARGE_INPUT);
    let mut e = Engine::new(&small, 1).unwrap();
    assert_eq!(e.rect_after, small.points.len() as u64);
    // As if the greedy construction had spent its steps without a non-obtuse state.
    e.rect_after = 0;
    e.step();
    assert!(e.thin && e.rect_input.is_none());
    assert_eq!(e.obtuse(), 0);
    assert!(e.best_feasible_steiner().is_some());
}
