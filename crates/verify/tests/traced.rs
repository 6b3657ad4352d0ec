//! `verify_traced`: the triangles of valid solutions, with exact angle classes and edge kinds.

use std::path::Path;

use nonobtuse_exact::{AngleClass, BigRational, Point, SegmentPosition, on_segment, polygon_area2};
use nonobtuse_model::{parse_instance, parse_solution};
use nonobtuse_verify::{EdgeKind, Triangulation, verify_traced};

const SQUARE: &str = r#"{"instance_uid": "t_square", "num_points": 4,
    "points_x": [0, 4, 4, 0], "points_y": [0, 0, 4, 4],
    "region_boundary": [0, 1, 2, 3], "num_constraints": 0, "additional_constraints": []}"#;

const SQUARE_SOLUTION: &str = r#"{"content_type": "CG_SHOP_2025_Solution",
    "instance_uid": "t_square", "steiner_points_x": [], "steiner_points_y": [],
    "edges": [[0, 2]], "meta": {}}"#;

fn traced(inst: &str, sol: &str) -> (nonobtuse_verify::Report, Option<Triangulation>) {
    verify_traced(
        &parse_instance(inst).unwrap(),
        &parse_solution(sol).unwrap(),
    )
}

use AngleClass::{Acute as A, Obtuse as O, Right as R};
use EdgeKind::{Boundary as B, Constraint as C, Interior as I};

#[test]
fn the_square_has_two_right_triangles() {
    let (report, t) = traced(SQUARE, SQUARE_SOLUTION);
    assert!(report.valid, "{:?}", report.errors);
    let t = t.expect("a valid solution has triangles");
    // The diagonal 0-2 splits the square into (0, 1, 2) and (0, 2, 3), both CCW.
    assert_eq!(t.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(t.angles, vec![[A, R, A], [A, A, R]]);
    assert_eq!(t.edges, vec![[B, B, I], [I, B, B]]);
}

#[test]
fn constraints_and_obtuse_corners_are_classified() {
    // A 4x2 rectangle with a constraint from (0,0) to (4,2) split by the Steiner point (2,1);
    // the triangle (0,0) (4,0) (2,1) has an obtuse corner at (2,1).
    let inst = r#"{"instance_uid": "t_rect", "num_points": 4,
        "points_x": [0, 4, 4, 0], "points_y": [0, 0, 2, 2],
        "region_boundary": [0, 1, 2, 3], "num_constraints": 1, "additional_constraints": [[0, 2]]}"#;
    let sol = r#"{"content_type": "CG_SHOP_2025_Solution", "instance_uid": "t_rect",
        "steiner_points_x": [2], "steiner_points_y": [1],
        "edges": [[0, 4], [4, 2], [1, 4], [3, 4]], "meta": {}}"#;
    let (report, t) = traced(inst, sol);
    assert!(report.valid, "{:?}", report.errors);
    let t = t.unwrap();
    assert_eq!(t.triangles.len(), 4);
    let bottom = t
        .triangles
        .iter()
        .position(|v| *v == [0, 1, 4])
        .expect("triangle (0, 1, 4)");
    assert_eq!(t.angles[bottom], [A, A, O]);
    assert_eq!(t.edges[bottom], [B, I, C]);
    let obtuse = t.angles.iter().filter(|a| a.contains(&O)).count();
    assert_eq!(obtuse, report.obtuse_triangles);
}

#[test]
fn an_invalid_solution_has_no_triangulation() {
    let (report, t) = traced(SQUARE, &SQUARE_SOLUTION.replace("[[0, 2]]", "[]"));
    assert!(!report.valid);
    assert!(t.is_none());
}

/// Every valid fixture solution: as many triangles as the verifier counted, the same obtuse
/// ones, at most one obtuse corner each, areas that tile the region, and as many boundary
/// edges as points on the boundary (each boundary piece borders exactly one triangle).
#[test]
fn fixture_triangulations_agree_with_the_report() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let pairs = [
        (
            "cgshop2025_examples_ortho_10_ff68423e",
            "cgshop2025_examples_ortho_10_ff68423e",
        ),
        (
            "cgshop2025_examples_point-set_40_16c501a5",
            "cgshop2025_examples_point-set_40_16c501a5",
        ),
        (
            "cgshop2025_examples_simple-polygon-exterior_10_34daa0f6",
            "cgshop2025_examples_simple-polygon-exterior_10_34daa0f6",
        ),
        (
            "cgshop2025_examples_simple-polygon_100_3b35441e",
            "cgshop2025_examples_simple-polygon_100_3b35441e",
        ),
        ("fixture-constrained", "valid-constrained-obtuse"),
        ("fixture-rect", "valid-rect-thirds-7-3"),
        ("fixture-rect", "valid-rect-thirds-listed-boundary"),
        ("fixture-square", "valid-square-center-right-triangles"),
        ("grid-1000", "grid-1000"),
    ];
    for (i, s) in pairs {
        let read = |p: String| {
            std::fs::read_to_string(dir.join(&p)).unwrap_or_else(|e| panic!("{p}: {e}"))
        };
        let instance = parse_instance(&read(format!("instances/{i}.instance.json"))).unwrap();
        let solution = parse_solution(&read(format!("solutions/{s}.solution.json"))).unwrap();
        let (report, t) = verify_traced(&instance, &solution);
        assert!(report.valid, "{s}: {:?}", report.errors);
        let t = t.expect("valid");
        assert_eq!(t.triangles.len(), report.triangles, "{s}: triangle count");
        let mut obtuse: Vec<[usize; 3]> = t
            .triangles
            .iter()
            .zip(&t.angles)
            .filter(|(_, a)| a.contains(&O))
            .map(|(v, _)| *v)
            .collect();
        let mut listed: Vec<[usize; 3]> = report
            .obtuse
            .iter()
            .map(|v| {
                let r = (0..3).min_by_key(|&k| v[k]).unwrap();
                [v[r], v[(r + 1) % 3], v[(r + 2) % 3]]
            })
            .collect();
        obtuse.sort_unstable();
        listed.sort_unstable();
        assert_eq!(obtuse, listed, "{s}: obtuse triangles");
        assert!(
            t.angles
                .iter()
                .all(|a| a.iter().filter(|&&c| c == O).count() <= 1)
        );
        let pts: Vec<Point> = instance
            .points
            .iter()
            .chain(solution.steiner.iter())
            .cloned()
            .collect();
        let mut area = BigRational::from_integer(0.into());
        for v in &t.triangles {
            area += polygon_area2(&[pts[v[0]].clone(), pts[v[1]].clone(), pts[v[2]].clone()]);
        }
        let region: Vec<Point> = instance
            .boundary
            .iter()
            .map(|&b| instance.points[b].clone())
            .collect();
        assert_eq!(
            area,
            polygon_area2(&region),
            "{s}: triangles tile the region"
        );
        let boundary_edges = t.edges.iter().flatten().filter(|&&k| k == B).count();
        let on_boundary = pts
            .iter()
            .filter(|p| {
                (0..region.len()).any(|k| {
                    on_segment(p, &region[k], &region[(k + 1) % region.len()])
                        != SegmentPosition::Off
                })
            })
            .count();
        assert_eq!(boundary_edges, on_boundary, "{s}: boundary pieces");
    }
}
