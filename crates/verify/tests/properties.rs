//! Property tests: random grid triangulations verify with the right counts, targeted damage is
//! found, and random bytes or mutated JSON never make parsing or verification panic.

use std::path::{Path, PathBuf};

use nonobtuse_exact::{BigRational, Point};
use nonobtuse_model::{Instance, Solution, parse_instance, parse_solution};
use nonobtuse_verify::{IssueKind, verify};
use proptest::prelude::*;

fn fixture(rel: &str) -> String {
    let p: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures")
        .join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A cell's two diagonals: (used, unused).
type Diagonals = ([usize; 2], [usize; 2]);

/// A rectangle `[0, w] × [0, h]` cut into a `cols × rows` grid with spacing `w/cols`, `h/rows`
/// (rational), each cell split by a diagonal chosen by `flips`. Returns the instance, the
/// solution, and for each cell its two diagonals (as point-index pairs: used, unused).
fn grid(
    cols: usize,
    rows: usize,
    w: i64,
    h: i64,
    flips: &[bool],
) -> (Instance, Solution, Vec<Diagonals>) {
    let x = |i: usize| BigRational::new((w * i as i64).into(), (cols as i64).into());
    let y = |j: usize| BigRational::new((h * j as i64).into(), (rows as i64).into());
    let corners = [(0, 0), (cols, 0), (cols, rows), (0, rows)];
    let mut index = std::collections::BTreeMap::new();
    for (c, &ij) in corners.iter().enumerate() {
        index.insert(ij, c);
    }
    let mut steiner = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            if let std::collections::btree_map::Entry::Vacant(slot) = index.entry((i, j)) {
                slot.insert(4 + steiner.len());
                steiner.push(Point::new(x(i), y(j)));
            }
        }
    }
    let mut edges = Vec::new();
    let mut diagonals = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            if i < cols {
                edges.push([index[&(i, j)], index[&(i + 1, j)]]);
            }
            if j < rows {
                edges.push([index[&(i, j)], index[&(i, j + 1)]]);
            }
            if i < cols && j < rows {
                let a = [index[&(i, j)], index[&(i + 1, j + 1)]];
                let b = [index[&(i + 1, j)], index[&(i, j + 1)]];
                let (used, unused) = if flips[(j * cols + i) % flips.len()] {
                    (b, a)
                } else {
                    (a, b)
                };
                edges.push(used);
                diagonals.push((used, unused));
            }
        }
    }
    let inst = Instance {
        uid: "grid".into(),
        points: corners
            .iter()
            .map(|&(i, j)| Point::new(x(i), y(j)))
            .collect(),
        boundary: vec![0, 1, 2, 3],
        constraints: vec![],
        warnings: vec![],
    };
    (
        inst,
        Solution {
            instance_uid: "grid".into(),
            steiner,
            edges,
            meta: Default::default(),
        },
        diagonals,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn grid_triangulations_verify(
        cols in 1usize..7, rows in 1usize..7, w in 1i64..50, h in 1i64..50,
        flips in prop::collection::vec(any::<bool>(), 1..20), pick in any::<prop::sample::Index>(),
    ) {
        let (inst, sol, diagonals) = grid(cols, rows, w, h, &flips);
        let r = verify(&inst, &sol);
        prop_assert!(r.valid, "{:?}", r.errors);
        prop_assert_eq!(r.triangles, 2 * cols * rows);
        // Cells are rectangles, so every triangle has a right angle and none is obtuse.
        prop_assert_eq!(r.obtuse_triangles, 0);

        let (used, unused) = diagonals[pick.index(diagonals.len())];
        // Dropping a diagonal leaves a rectangle face.
        let mut gap = sol.clone();
        gap.edges.retain(|e| *e != used);
        let r = verify(&inst, &gap);
        prop_assert!(r.errors_of(IssueKind::NonTriangularFace).count() == 1, "{:?}", r.errors);
        prop_assert!(r.errors_of(IssueKind::AreaMismatch).count() == 1);
        // Adding the other diagonal makes a crossing at the cell's centre.
        let mut cross = sol.clone();
        cross.edges.push(unused);
        let r = verify(&inst, &cross);
        let kinds: Vec<IssueKind> = r.errors.iter().map(|e| e.kind).collect();
        prop_assert_eq!(kinds, vec![IssueKind::Crossing]);
    }

    /// An orientation-preserving affine map with big rational coefficients keeps a valid
    /// triangulation valid with the same triangles: exactness with ~60-digit coordinates.
    #[test]
    fn big_rational_affine_images_stay_valid(
        cols in 1usize..5, rows in 1usize..5,
        flips in prop::collection::vec(any::<bool>(), 1..10),
        m in prop::collection::vec((1i64..i64::MAX, 1i64..i64::MAX), 6),
    ) {
        let (inst, sol, _) = grid(cols, rows, 7, 3, &flips);
        let big = |(p, q): (i64, i64)| {
            let p = BigRational::new(p.into(), q.into());
            &p * &p * &p
        };
        let (a, b, c, d) = (big(m[0]), big(m[1]) / BigRational::from_integer(1000.into()), big(m[2]) / BigRational::from_integer(1000.into()), big(m[3]));
        // det = a d − b c > 0 with b, c scaled down relative to a, d unless a d is tiny.
        prop_assume!(&a * &d - &b * &c > BigRational::from_integer(0.into()));
        let (e, f) = (big(m[4]), big(m[5]));
        let map = |p: &Point| Point::new(&a * p.x() + &b * p.y() + &e, &c * p.x() + &d * p.y() + &f);
        let inst2 = Instance { points: inst.points.iter().map(map).collect(), ..inst.clone() };
        let sol2 = Solution { steiner: sol.steiner.iter().map(map).collect(), ..sol.clone() };
        let r = verify(&inst2, &sol2);
        prop_assert!(r.valid, "{:?}", r.errors);
        prop_assert_eq!(r.triangles, 2 * cols * rows);
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_instance(&text);
        if let Ok(sol) = parse_solution(&text) {
            let inst = parse_instance(&fixture("instances/fixture-rect.instance.json")).unwrap();
            let _ = verify(&inst, &sol);
        }
    }

    #[test]
    fn mutated_json_never_panics(
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..4, prop::sample::select(
            vec!["0", "1", "9", "-", "/", "\"", ",", "[", "]", "{", "}", ":", ".", "e", " ", "7/3", "99", "1e400"])), 1..6),
    ) {
        let inst_text = fixture("instances/fixture-constrained.instance.json");
        let sol_text = fixture("solutions/valid-constrained-obtuse.solution.json");
        let mutate = |s: &str| {
            let mut s = s.to_string();
            for (at, op, piece) in &edits {
                let mut i = at.index(s.len() + 1);
                while !s.is_char_boundary(i) { i -= 1; }
                match op {
                    0 => s.insert_str(i, piece),
                    1 => { let j = (i + piece.len()).min(s.len()); if s.is_char_boundary(j) { s.replace_range(i..j, piece) } }
                    2 => { let j = (i + 3).min(s.len()); if s.is_char_boundary(j) { s.replace_range(i..j, "") } }
                    _ => { let j = (i + 5).min(s.len()); if s.is_char_boundary(j) { let d = s[i..j].to_string(); s.insert_str(i, &d) } }
                }
            }
            s
        };
        let good_inst = parse_instance(&inst_text).unwrap();
        let good_sol = parse_solution(&sol_text).unwrap();
        if let Ok(sol) = parse_solution(&mutate(&sol_text)) {
            let _ = verify(&good_inst, &sol);
        }
        if let Ok(inst) = parse_instance(&mutate(&inst_text)) {
            let _ = verify(&inst, &good_sol);
        }
    }

    #[test]
    fn random_edges_and_points_never_panic(
        edges in prop::collection::vec((0usize..12, 0usize..12), 0..25),
        pts in prop::collection::vec((-3i64..10, -3i64..10, 1i64..4), 0..6),
    ) {
        let inst = parse_instance(&fixture("instances/fixture-constrained.instance.json")).unwrap();
        let sol = Solution {
            instance_uid: inst.uid.clone(),
            steiner: pts.iter().map(|&(x, y, d)| Point::new(
                BigRational::new(x.into(), d.into()), BigRational::new(y.into(), 1.into()))).collect(),
            edges: edges.iter().map(|&(a, b)| [a, b]).collect(),
            meta: Default::default(),
        };
        let r = verify(&inst, &sol);
        prop_assert_eq!(r.valid, r.errors.is_empty());
    }
}

/// Every official instance with no edges at all: invalid (the region is one big face), and no
/// panic on real geometry with constraints, collinear boundary points and large coordinates.
#[test]
fn empty_solutions_for_all_shared_instances_are_rejected() {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let mut count = 0;
    for sub in ["challenge", "examples"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(fixtures.join(sub))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for path in files {
            let inst = parse_instance(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let sol = Solution {
                instance_uid: inst.uid.clone(),
                ..Default::default()
            };
            let r = verify(&inst, &sol);
            assert!(!r.valid, "{}", inst.uid);
            assert!(
                r.errors_of(IssueKind::NonTriangularFace).count() >= 1,
                "{}: {:?}",
                inst.uid,
                r.errors
            );
            count += 1;
        }
    }
    assert_eq!(count, 190);
}
