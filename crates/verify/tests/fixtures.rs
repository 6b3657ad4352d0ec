//! The hand-made fixtures in `tests/fixtures/solutions/`: valid ones pass with the right
//! counts, and each broken one reports exactly its defect.

use std::path::{Path, PathBuf};

use nonobtuse_model::{Instance, Solution, parse_instance, parse_solution};
use nonobtuse_verify::{IssueKind, Report, verify};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn instance(uid: &str) -> Instance {
    let path = fixtures().join(format!("instances/{uid}.instance.json"));
    parse_instance(&std::fs::read_to_string(&path).unwrap())
        .unwrap_or_else(|e| panic!("{uid}: {e}"))
}

fn solution(name: &str) -> Solution {
    let path = fixtures().join(format!("solutions/{name}.solution.json"));
    parse_solution(&std::fs::read_to_string(&path).unwrap())
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn run(uid: &str, name: &str) -> Report {
    verify(&instance(uid), &solution(name))
}

/// The sorted, deduplicated kinds of a report's errors.
fn kinds(r: &Report) -> Vec<IssueKind> {
    let mut k: Vec<IssueKind> = r.errors.iter().map(|e| e.kind).collect();
    k.dedup();
    k
}

const SQ: &str = "fixture-square";
const RECT: &str = "fixture-rect";
const CON: &str = "fixture-constrained";

#[test]
fn valid_fixtures_pass_with_the_right_counts() {
    // (instance, solution, steiner, triangles, obtuse)
    let cases = [
        (SQ, "valid-square-diagonal", 0, 2, 0),
        (SQ, "valid-square-center-right-triangles", 1, 4, 0),
        (RECT, "valid-rect-thirds-7-3", 4, 6, 0),
        (RECT, "valid-rect-thirds-listed-boundary", 4, 6, 0),
        (CON, "valid-constrained-obtuse", 0, 6, 4),
        ("grid-1000", "grid-1000", 1020, 2 * 31 * 31, 0),
    ];
    for (uid, name, steiner, triangles, obtuse) in cases {
        let r = run(uid, name);
        assert!(r.valid, "{name}: {:#?}", r.errors);
        assert_eq!(
            (r.steiner_points, r.triangles, r.obtuse_triangles),
            (steiner, triangles, obtuse),
            "{name}"
        );
        assert_eq!(r.obtuse.len(), obtuse);
        assert_eq!(r.non_obtuse(), obtuse == 0, "{name}");
    }
    let r = run(CON, "valid-constrained-obtuse");
    let mut obtuse = r.obtuse.clone();
    obtuse.sort();
    assert_eq!(obtuse, vec![[1, 2, 5], [2, 4, 5], [3, 0, 4], [4, 0, 5]]);
}

#[test]
fn crossing_edges() {
    let r = run(SQ, "crossing-edges");
    assert_eq!(kinds(&r), [IssueKind::Crossing]);
    let e = &r.errors[0];
    assert_eq!(e.edges, vec![[0, 2], [1, 3]]);
    let at = e.at.as_ref().unwrap();
    assert_eq!((at.x.as_str(), at.y.as_str()), ("2", "2"));
}

#[test]
fn t_junction() {
    let r = run(SQ, "t-junction");
    assert_eq!(kinds(&r), [IssueKind::TJunction]);
    assert_eq!(
        (r.errors[0].points.clone(), r.errors[0].edges.clone()),
        (vec![4], vec![[0, 2]])
    );
}

#[test]
fn non_triangular_face_and_gap() {
    let r = run(RECT, "non-triangular-face");
    assert_eq!(
        kinds(&r),
        [IssueKind::NonTriangularFace, IssueKind::AreaMismatch]
    );
    let mut face = r.errors[0].points.clone();
    face.sort();
    assert_eq!(face, vec![1, 2, 6, 7]);
    let r = run(SQ, "gap");
    assert_eq!(
        kinds(&r),
        [IssueKind::NonTriangularFace, IssueKind::AreaMismatch]
    );
    let mut face = r.errors[0].points.clone();
    face.sort();
    assert_eq!(face, vec![0, 2, 3, 4]);
    assert!(r.errors[1].message.contains("area 8") && r.errors[1].message.contains("area 16"));
}

#[test]
fn isolated_point() {
    let r = run(SQ, "isolated-point");
    assert_eq!(kinds(&r), [IssueKind::IsolatedPoint]);
    assert_eq!(r.errors[0].points, vec![4]);
}

#[test]
fn dangling_edge() {
    let r = run(SQ, "dangling-edge");
    assert_eq!(
        kinds(&r),
        [
            IssueKind::DanglingEdge,
            IssueKind::NonTriangularFace,
            IssueKind::AreaMismatch
        ]
    );
    assert_eq!(r.errors[0].edges, vec![[3, 4]]);
}

#[test]
fn hole() {
    let r = run(SQ, "hole");
    assert_eq!(kinds(&r), [IssueKind::Hole]);
    assert_eq!(r.errors[0].points, vec![4, 5]);
}

#[test]
fn overlap() {
    let r = run(SQ, "overlap");
    assert_eq!(kinds(&r), [IssueKind::Hole, IssueKind::AreaMismatch]);
    assert!(
        r.errors[1].message.contains("area 33/2"),
        "{}",
        r.errors[1].message
    );
}

#[test]
fn outside_region() {
    let r = run(SQ, "outside-region");
    assert_eq!(kinds(&r), [IssueKind::OutsideRegion]);
    assert!(
        r.errors
            .iter()
            .any(|e| e.points == vec![4] && e.message.contains("Steiner point 4"))
    );
    assert!(r.errors.iter().any(|e| {
        let mut p = e.points.clone();
        p.sort();
        p == vec![1, 2, 4]
    }));
}

#[test]
fn uncovered_constraint() {
    let r = run(CON, "uncovered-constraint");
    assert_eq!(kinds(&r), [IssueKind::UncoveredSegment]);
    assert_eq!(r.errors[0].edges, vec![[0, 2], [4, 5]]);
    assert!(r.errors[0].message.contains("constraint segment (4, 5)"));
}

#[test]
fn duplicate_point() {
    let r = run(SQ, "duplicate-point");
    assert_eq!(kinds(&r), [IssueKind::DuplicatePoint]);
    assert_eq!(r.errors[0].points, vec![2, 4]);
}

#[test]
fn edge_out_of_range_and_self_loop() {
    let r = run(SQ, "edge-out-of-range");
    assert_eq!(kinds(&r), [IssueKind::EdgeOutOfRange]);
    assert_eq!(r.errors[0].edges, vec![[1, 9]]);
    let r = run(SQ, "self-loop");
    assert_eq!(kinds(&r), [IssueKind::SelfLoop]);
    assert_eq!(r.errors[0].edges, vec![[1, 1]]);
}

#[test]
fn wrong_uid() {
    let r = run(SQ, "wrong-uid");
    assert_eq!(kinds(&r), [IssueKind::WrongUid]);
    // Apart from the uid the triangulation is fine and still counted.
    assert_eq!(r.triangles, 2);
}

#[test]
fn report_serializes_with_snake_case_kinds() {
    let r = run(SQ, "t-junction");
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["errors"][0]["kind"], "t_junction");
    assert_eq!(json["valid"], false);
}

#[test]
fn omitting_the_constraint_is_fine_but_a_missing_input_point_is_not() {
    // The verifier inserts boundary and constraint segments itself.
    let mut sol = solution("valid-constrained-obtuse");
    sol.edges.retain(|e| *e != [4, 5]);
    assert!(verify(&instance(CON), &sol).valid);
    // Dropping every edge at point 5 leaves it on the constraint only: still connected, but
    // faces are no longer triangles.
    sol.edges.retain(|e| !e.contains(&5));
    let r = verify(&instance(CON), &sol);
    assert!(
        kinds(&r).contains(&IssueKind::NonTriangularFace),
        "{:?}",
        kinds(&r)
    );
}

#[test]
fn invalid_instance_is_reported_not_panicked() {
    let mut inst = instance(SQ);
    inst.boundary = vec![0, 1, 7];
    let r = verify(&inst, &solution("valid-square-diagonal"));
    assert!(!r.valid);
    assert_eq!(kinds(&r), [IssueKind::InvalidInstance]);
}

/// Triangulations of official examples (made once with the CDT crate plus rational centroid
/// and midpoint Steiner points, then stored): valid, with the triangle count Euler's formula
/// gives, and every dropped edge that does not lie on a boundary or constraint segment is
/// caught.
#[test]
fn triangulations_of_official_examples() {
    use nonobtuse_exact::{AngleClass, PolygonPosition, SegmentPosition, angle_at, on_segment};
    use nonobtuse_model::geom::PolygonLocator;
    let uids = [
        "cgshop2025_examples_ortho_10_ff68423e",
        "cgshop2025_examples_simple-polygon-exterior_10_34daa0f6",
        "cgshop2025_examples_point-set_40_16c501a5",
        "cgshop2025_examples_simple-polygon_100_3b35441e",
    ];
    for uid in uids {
        let (inst, sol) = (instance(uid), solution(uid));
        let r = verify(&inst, &sol);
        assert!(r.valid, "{uid}: {:#?}", r.errors);
        assert!(
            sol.steiner.iter().any(|p| !p.is_integral()),
            "{uid}: want rational points"
        );
        let pts: Vec<_> = inst.points.iter().chain(&sol.steiner).cloned().collect();
        let locator = PolygonLocator::new(inst.boundary.iter().map(|&i| pts[i].clone()).collect());
        let on_boundary = pts
            .iter()
            .filter(|p| locator.locate(p) == PolygonPosition::Boundary)
            .count();
        // A triangulated polygon with V vertices, B of them on its boundary, has 2V − B − 2
        // triangles.
        assert_eq!(r.triangles, 2 * pts.len() - on_boundary - 2, "{uid}");
        for t in &r.obtuse {
            let [a, b, c] = t.map(|i| &pts[i]);
            assert!(
                [angle_at(c, a, b), angle_at(a, b, c), angle_at(b, c, a)]
                    .contains(&AngleClass::Obtuse),
                "{uid}: {t:?}"
            );
        }
        if pts.len() > 60 {
            continue;
        }
        let k = inst.boundary.len();
        let segments: Vec<[usize; 2]> = (0..k)
            .map(|i| [inst.boundary[i], inst.boundary[(i + 1) % k]])
            .chain(inst.constraints.iter().copied())
            .collect();
        for (pos, e) in sol.edges.iter().enumerate() {
            let covered = segments.iter().any(|s| {
                e.iter()
                    .all(|&v| on_segment(&pts[v], &pts[s[0]], &pts[s[1]]) != SegmentPosition::Off)
            });
            let mut cut = sol.clone();
            cut.edges.remove(pos);
            assert_eq!(
                verify(&inst, &cut).valid,
                covered,
                "{uid}: dropping edge {e:?}"
            );
        }
    }
}

#[test]
fn edge_along_collinear_boundary_vertices_is_harmless() {
    // Boundary 0 (0,0), 1 (2,0), 2 (4,0), 3 (4,4), 4 (0,4): vertex 1 is a straight corner.
    let inst = nonobtuse_model::parse_instance(
        r#"{"instance_uid": "c", "num_points": 5, "points_x": [0, 2, 4, 4, 0],
        "points_y": [0, 0, 0, 4, 4], "region_boundary": [0, 1, 2, 3, 4],
        "num_constraints": 0, "additional_constraints": []}"#,
    )
    .unwrap();
    let sol = |edges: Vec<[usize; 2]>| Solution {
        instance_uid: "c".into(),
        edges,
        ..Default::default()
    };
    // Listing (0, 2), which runs over boundary vertex 1, changes nothing.
    let r = verify(&inst, &sol(vec![[1, 3], [1, 4], [0, 2]]));
    assert!(r.valid, "{:?}", r.errors);
    assert_eq!(r.triangles, 3);
    // Listing plain boundary edges is harmless too, and a fan from vertex 4 is another valid
    // triangulation (vertex 1 still splits the bottom edge).
    let r = verify(&inst, &sol(vec![[1, 3], [1, 4], [0, 2], [3, 4], [1, 2]]));
    assert!(r.valid, "{:?}", r.errors);
    let r = verify(&inst, &sol(vec![[1, 4], [4, 2]]));
    assert!(r.valid && r.triangles == 3, "{:?}", r.errors);
    // (1, 4) crosses the diagonal (0, 3) at (1, 1).
    let r = verify(&inst, &sol(vec![[1, 3], [1, 4], [3, 1], [0, 3]]));
    assert!(kinds(&r).contains(&IssueKind::Crossing), "{:?}", r.errors);
}
