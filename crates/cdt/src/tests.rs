use super::*;
use nonobtuse_exact::{BigInt, BigRational};
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;
use std::collections::BTreeSet;

fn p(x: i64, y: i64) -> Point {
    Point::from_i64(x, y)
}

fn rat(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

fn below(rng: &mut Pcg64, n: u64) -> u64 {
    rng.next_u64() % n
}

#[derive(Debug, PartialEq)]
struct State {
    points: Vec<Point>,
    vtri: Vec<u32>,
    tris: Vec<Tri>,
    free_tris: Vec<u32>,
    free_verts: Vec<u32>,
    obtuse: usize,
    steiner: usize,
    hint: u32,
}

fn state(c: &Cdt) -> State {
    State {
        points: c.points.clone(),
        vtri: c.vtri.clone(),
        tris: c.tris.clone(),
        free_tris: c.free_tris.clone(),
        free_verts: c.free_verts.clone(),
        obtuse: c.obtuse,
        steiner: c.steiner,
        hint: c.hint,
    }
}

fn square() -> Cdt {
    Cdt::new(vec![p(0, 0), p(4, 0), p(4, 4), p(0, 4)], &[0, 1, 2, 3], &[]).unwrap()
}

/// An L-shaped region with a constraint, a collinear boundary vertex and an interior point.
fn l_shape() -> Cdt {
    l_shape_with(Cdt::new)
}

type Builder = fn(Vec<Point>, &[usize], &[[usize; 2]]) -> Result<Cdt, CdtError>;

fn l_shape_with(build: Builder) -> Cdt {
    let pts = vec![
        p(0, 0),
        p(50, 0),
        p(100, 0),
        p(100, 40),
        p(40, 40),
        p(40, 100),
        p(0, 100),
        p(20, 20),
        p(70, 0), // on boundary edge 1-2
        p(10, 80),
        p(30, 30), // inside constraint 4-7
    ];
    // Constraint 1-0 repeats a boundary edge.
    build(pts, &[0, 1, 2, 3, 4, 5, 6], &[[7, 9], [4, 7], [1, 0]]).unwrap()
}

#[test]
fn square_build_insert_remove() {
    let mut cdt = square();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.region_triangles().len(), 2);
    let v = cdt.insert(p(1, 1)).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.region_triangles().len(), 4);
    assert_eq!(cdt.steiner_vertices(), vec![v]);
    assert_eq!(cdt.insert(p(1, 1)), Err(InsertError::Duplicate(v)));
    assert_eq!(cdt.insert(p(5, 1)), Err(InsertError::Outside));
    assert_eq!(cdt.insert(p(-1, 2)), Err(InsertError::Outside));
    cdt.remove(v).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.region_triangles().len(), 2);
    assert_eq!(cdt.steiner_count(), 0);
    assert!(matches!(cdt.remove(0), Err(RemoveError::NotSteiner(0))));
    assert!(matches!(cdt.remove(v), Err(RemoveError::NoSuchVertex(_))));
}

#[test]
fn cocircular_tie_prefers_no_obtuse() {
    // A, D, C, B on the circle x² + y² = 25; AC is a diameter, BD is not. Diagonal AC gives
    // two right triangles, diagonal BD one obtuse triangle: the tie rule must pick AC.
    let pts = vec![p(-5, 0), p(-4, -3), p(5, 0), p(3, 4)];
    let cdt = Cdt::new(pts.clone(), &[0, 1, 2, 3], &[]).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.obtuse_count(), 0);
    assert!(cdt.region_edges().contains(&[0, 2]));
    // Reached by insertion: D, C, B and a far point E; DCB is Delaunay, so DB is an edge.
    // Inserting A makes DB a tie (A, D, C, B cocircular) whose flip to AC removes the
    // obtuse triangle ADB: the rule must flip it.
    let (a_, d_, c_, b_, e_) = (p(-5, 0), p(-4, -3), p(5, 0), p(3, 4), p(-30, 10));
    let mut cdt = Cdt::new(vec![d_, c_, b_, e_], &[0, 1, 2, 3], &[]).unwrap();
    assert!(cdt.region_edges().contains(&[0, 2]));
    let obtuse_before = cdt.obtuse_count();
    let a = cdt.insert(a_).unwrap();
    cdt.check_invariants().unwrap();
    let edges = cdt.region_edges();
    assert!(edges.contains(&[1, a]), "tie flip to the diameter AC");
    assert!(!edges.contains(&[0, 2]));
    assert!(cdt.obtuse_count() <= obtuse_before + 1);
    // The square's two diagonals are both fine; no tie flip is needed or done.
    let cdt = square();
    assert_eq!(cdt.obtuse_count(), 0);
}

#[test]
fn insert_on_boundary_edge_then_remove_rejoins() {
    let mut cdt = square();
    let before = cdt.constrained_edges();
    let v = cdt.insert(Point::new(rat(4, 1), rat(7, 3))).unwrap();
    cdt.check_invariants().unwrap();
    let mid = cdt.constrained_edges();
    assert!(mid.contains(&[1, v]) && mid.contains(&[2, v]));
    assert!(!mid.contains(&[1, 2]));
    // Segment endpoints are found through the Steiner vertex.
    let t = cdt.vertex_triangles(v)[0];
    let k = cdt.triangle(t).iter().position(|&w| w == v).unwrap();
    let e = (0..3u8)
        .find(|&e| e as usize != k && cdt.is_constrained(t, e))
        .unwrap();
    let mut ends = cdt.segment_endpoints(t, e).unwrap();
    ends.sort();
    assert_eq!(ends, [1, 2]);
    assert!(cdt.edge_is_boundary(t, e));
    cdt.remove(v).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.constrained_edges(), before);
}

#[test]
fn insert_on_constraint_then_remove_rejoins() {
    let mut cdt = l_shape();
    cdt.check_invariants().unwrap();
    let before = cdt.constrained_edges();
    assert!(before.contains(&[7, 9]));
    // (20,20)-(10,80): point at parameter 1/3 = (50/3, 40).
    let q = Point::lerp(cdt.point(7), cdt.point(9), &rat(1, 3));
    let v = cdt.insert(q).unwrap();
    cdt.check_invariants().unwrap();
    let mid = cdt.constrained_edges();
    assert!(mid.contains(&[7, v]) && mid.contains(&[9, v]) && !mid.contains(&[7, 9]));
    cdt.remove(v).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.constrained_edges(), before);
}

#[test]
fn nonconvex_region_excludes_outer_triangles() {
    let cdt = l_shape();
    // The hull triangle region above/right of the notch at (40,40) is not in the region.
    assert!(cdt.live_triangles().len() > cdt.region_triangles().len());
    assert!(matches!(cdt.locate(&p(80, 80)), Location::Outside));
    assert!(matches!(cdt.locate(&p(10, 5)), Location::Triangle(_)));
    assert!(matches!(cdt.locate(&p(40, 70)), Location::Edge { .. }));
    assert!(matches!(cdt.locate(&p(40, 40)), Location::Vertex(4)));
    // Boundary (70,0) is an input point on a boundary edge: it split the edge.
    let cons = cdt.constrained_edges();
    assert!(cons.contains(&[1, 8]) && cons.contains(&[2, 8]) && !cons.contains(&[1, 2]));
    // (30,30) is an input point inside constraint 4-7: it split it.
    assert!(cons.contains(&[4, 10]) && cons.contains(&[7, 10]) && !cons.contains(&[4, 7]));
    // Boundary edges are told apart from interior constraints.
    for t in cdt.region_triangles() {
        for i in 0..3u8 {
            let [a, b] = cdt.edge(t, i);
            let e = [a.min(b), a.max(b)];
            let expect_boundary = [
                [0, 1],
                [1, 8],
                [2, 8],
                [2, 3],
                [3, 4],
                [4, 5],
                [5, 6],
                [0, 6],
            ]
            .contains(&e);
            assert_eq!(cdt.edge_is_boundary(t, i), expect_boundary, "edge {e:?}");
            assert_eq!(
                cdt.is_constrained(t, i),
                expect_boundary || [[4, 10], [7, 10], [7, 9]].contains(&e)
            );
        }
    }
}

/// A random point: in the bounding box, on a random edge, on a lattice, or on a circle.
fn random_point(rng: &mut Pcg64, cdt: &Cdt, bbox: i64) -> Point {
    match below(rng, 6) {
        5 => {
            // On a random edge at a parameter with a huge denominator, or near it.
            let tris = cdt.region_triangles();
            let t = tris[below(rng, tris.len() as u64) as usize];
            let [a, b] = cdt.edge(t, below(rng, 3) as u8);
            if cdt.point(a).bit_size() + cdt.point(b).bit_size() > 300 {
                return p(
                    below(rng, bbox as u64) as i64,
                    below(rng, bbox as u64) as i64,
                );
            }
            let m: BigInt = BigInt::from(rng.next_u64()) * BigInt::from(rng.next_u64()) + 2;
            let k: BigInt = BigInt::from(rng.next_u64()) % (&m - 1) + 1;
            let q = Point::lerp(cdt.point(a), cdt.point(b), &BigRational::new(k, m.clone()));
            if below(rng, 2) == 0 {
                q
            } else {
                let eps = BigRational::new(BigInt::from(1), m);
                Point::new(q.x() + &eps, q.y() - &eps)
            }
        }
        0 => {
            let d = 1 + below(rng, 1000) as i64;
            let x = below(rng, (bbox * d) as u64) as i64;
            let y = below(rng, (bbox * d) as u64) as i64;
            Point::new(rat(x, d), rat(y, d))
        }
        1 | 2 => {
            let tris = cdt.region_triangles();
            let t = tris[below(rng, tris.len() as u64) as usize];
            // prefer constrained edges half of the time
            let mut e = below(rng, 3) as u8;
            if below(rng, 2) == 0
                && let Some(c) = (0..3u8).find(|&i| cdt.is_constrained(t, i))
            {
                e = c;
            }
            let [a, b] = cdt.edge(t, e);
            let m = 2 + below(rng, 7) as i64;
            let k = 1 + below(rng, (m - 1) as u64) as i64;
            Point::lerp(cdt.point(a), cdt.point(b), &rat(k, m))
        }
        3 => {
            let x = below(rng, bbox as u64 + 1) as i64;
            let y = below(rng, bbox as u64 + 1) as i64;
            p(x, y)
        }
        _ => {
            // rational point on the circle of radius r around (c, c)
            let c = bbox / 2;
            let r = bbox / 3;
            let m = 1 + below(rng, 12) as i64;
            let k = below(rng, 2 * m as u64 + 1) as i64 - m;
            let t = rat(k, m);
            let one = rat(1, 1);
            let den = &one + &t * &t;
            let cx = (&one - &t * &t) / &den;
            let cy = (rat(2, 1) * &t) / &den;
            let rr = rat(r, 1);
            let (sx, sy) = if below(rng, 2) == 0 { (1, 1) } else { (-1, -1) };
            Point::new(
                rat(c, 1) + rat(sx, 1) * &rr * cx,
                rat(c, 1) + rat(sy, 1) * &rr * cy,
            )
        }
    }
}

/// Per vertex id: its star by content (vertices, region bit and constrained edges of each
/// triangle, sorted), `None` for dead ids.
type Stars = Vec<Option<Vec<([u32; 3], bool, [bool; 3])>>>;

fn stars(c: &Cdt) -> Stars {
    (0..c.max_vertex_id() as u32)
        .map(|v| {
            c.is_vertex(v).then(|| {
                let mut s: Vec<_> = c
                    .vertex_triangles(v)
                    .into_iter()
                    .map(|t| {
                        let cons = [0u8, 1, 2].map(|i| c.is_constrained(t, i));
                        (c.triangle(t), c.in_region(t), cons)
                    })
                    .collect();
                s.sort();
                s
            })
        })
        .collect()
}

/// Every live vertex whose star changed since `before` is in `changed` (unless the record
/// overflowed), and `changed` holds live vertices only.
fn assert_changed_cover(before: &Stars, c: &Cdt, changed: Option<Vec<u32>>, what: &str) {
    let Some(changed) = changed else {
        return;
    };
    assert!(
        changed.iter().all(|&v| c.is_vertex(v)),
        "{what}: dead vertex"
    );
    let after = stars(c);
    for (v, star) in after.iter().enumerate() {
        if star.is_some() && before.get(v).cloned().flatten() != *star {
            assert!(
                changed.binary_search(&(v as u32)).is_ok(),
                "{what}: vertex {v} changed its star but is not reported"
            );
        }
    }
}

fn state_changed(before: &Stars, c: &Cdt) -> bool {
    *before != stars(c)
}

/// The region's edges (or its constrained ones) by the plain method: every triangle's, by a
/// comparison sort and dedup: the oracle for the bucketed `region_edges`/`constrained_edges`.
fn edges_by_sort(c: &Cdt, constrained: bool) -> Vec<[VertexId; 2]> {
    let mut out = Vec::new();
    for t in c.tris.iter().filter(|t| t.alive() && t.region()) {
        for i in (0..3).filter(|&i| !constrained || t.cons(i)) {
            let (a, b) = (t.v[nx(i)], t.v[pv(i)]);
            out.push([a.min(b), a.max(b)]);
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The live Steiner vertices of a state and their points.
type FrozenPoints = Vec<(VertexId, Point)>;

fn random_session(mut cdt: Cdt, seed: u64, steps: usize, bbox: i64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    cdt.check_invariants().unwrap();
    let mut inserted = 0;
    let mut removed = 0;
    // A frozen copy and what the state it was taken from had (see `Cdt::freeze`).
    let mut frozen: Option<(Frozen, Vec<[VertexId; 2]>, FrozenPoints)> = None;
    for step in 0..steps {
        if step % 7 == 0 {
            if let Some((f, edges, steiner)) = &frozen {
                assert_eq!(&f.region_edges(), edges, "step {step}: frozen edges");
                assert_eq!(f.steiner(), &steiner[..], "step {step}: frozen points");
                assert_eq!(f.num_input(), cdt.num_input());
            }
            let steiner = cdt
                .steiner_vertices()
                .into_iter()
                .map(|v| (v, cdt.point(v).clone()))
                .collect();
            let f = cdt.freeze();
            assert_eq!(f.max_vertex_id(), cdt.max_vertex_id());
            frozen = Some((f, cdt.region_edges(), steiner));
        }
        let action = below(&mut rng, 10);
        let _ = cdt.take_changed_vertices();
        let stars_before = stars(&cdt);
        let generation = cdt.generation();
        if action < 6 {
            let q = random_point(&mut rng, &cdt, bbox);
            let loc = cdt.locate(&q);
            match cdt.insert(q.clone()) {
                Ok(v) => {
                    inserted += 1;
                    assert_eq!(cdt.point(v), &q);
                    assert!(!matches!(loc, Location::Outside | Location::Vertex(_)));
                }
                Err(InsertError::Outside) => assert_eq!(loc, Location::Outside),
                Err(InsertError::Duplicate(v)) => {
                    assert_eq!(cdt.point(v), &q);
                    assert_eq!(loc, Location::Vertex(v));
                }
            }
        } else if action < 8 {
            let s = cdt.steiner_vertices();
            if !s.is_empty() {
                let v = s[below(&mut rng, s.len() as u64) as usize];
                cdt.remove(v).unwrap_or_else(|e| panic!("step {step}: {e}"));
                removed += 1;
            }
        } else {
            // trial: a few operations then rollback (sometimes nested, sometimes committed)
            let before = state(&cdt);
            let c = cdt.checkpoint();
            for _ in 0..1 + below(&mut rng, 4) {
                let q = random_point(&mut rng, &cdt, bbox);
                let _ = cdt.insert(q);
            }
            let inner = cdt.checkpoint();
            let s = cdt.steiner_vertices();
            if let Some(&v) = s.last() {
                cdt.remove(v).unwrap();
            }
            let created = cdt.created_since(&inner);
            for &t in &created {
                assert!(cdt.is_triangle(t));
            }
            if below(&mut rng, 2) == 0 {
                cdt.rollback(inner);
            } else {
                cdt.commit(inner);
            }
            cdt.check_invariants()
                .unwrap_or_else(|e| panic!("step {step} inside trial: {e}"));
            if below(&mut rng, 3) == 0 {
                let mid = state(&cdt);
                let mid_obtuse = cdt.obtuse_count();
                cdt.commit(c);
                assert_eq!(state(&cdt), mid);
                assert_eq!(cdt.obtuse_count(), mid_obtuse);
            } else {
                cdt.rollback(c);
                assert_eq!(state(&cdt), before, "step {step}: rollback");
                assert_ne!(cdt.generation(), generation);
                // A rolled-back trial is no change.
                assert_eq!(cdt.take_changed_vertices(), Some(vec![]));
            }
        }
        if state_changed(&stars_before, &cdt) {
            assert_ne!(cdt.generation(), generation, "step {step}: same generation");
        }
        let changed = cdt.take_changed_vertices();
        assert_changed_cover(&stars_before, &cdt, changed, &format!("step {step}"));
        cdt.check_invariants()
            .unwrap_or_else(|e| panic!("seed {seed} step {step}: {e}"));
        assert_eq!(
            cdt.region_edges(),
            edges_by_sort(&cdt, false),
            "step {step}"
        );
        assert_eq!(
            cdt.constrained_edges(),
            edges_by_sort(&cdt, true),
            "step {step}"
        );
    }
    assert!(
        inserted > steps / 10,
        "too few successful inserts: {inserted}"
    );
    let _ = removed;
}

#[test]
fn random_square() {
    for seed in 0..6 {
        let cdt = Cdt::new(
            vec![p(0, 0), p(60, 0), p(60, 60), p(0, 60)],
            &[0, 1, 2, 3],
            &[],
        )
        .unwrap();
        random_session(cdt, seed, 300, 60);
    }
}

#[test]
fn random_l_shape() {
    for seed in 10..16 {
        random_session(l_shape(), seed, 300, 100);
    }
}

#[test]
fn random_l_shape_exact_build() {
    for seed in 40..43 {
        random_session(l_shape_with(Cdt::new_exact), seed, 200, 100);
    }
}

#[test]
fn random_sliver() {
    // A thin sliver polygon with collinear boundary vertices.
    let pts = vec![p(0, 0), p(50, 1), p(100, 2), p(100, 3), p(0, 1)];
    for seed in 20..23 {
        let cdt = Cdt::new(pts.clone(), &[0, 1, 2, 3, 4], &[]).unwrap();
        random_session(cdt, seed, 150, 100);
    }
}

#[test]
fn random_lattice() {
    // A 6x6 lattice grid inside a square: many cocircular quadruples.
    let mut pts = Vec::new();
    for y in 0..6 {
        for x in 0..6 {
            pts.push(p(x * 10, y * 10));
        }
    }
    let boundary: Vec<usize> = (0..6)
        .chain((1..6).map(|y| y * 6 + 5))
        .chain((0..5).rev().map(|x| 30 + x))
        .chain((1..5).rev().map(|y| y * 6))
        .collect();
    let cdt = Cdt::new(pts.clone(), &boundary, &[]).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.region_triangles().len(), 50);
    assert_eq!(cdt.obtuse_count(), 0);
    for seed in 30..33 {
        random_session(
            Cdt::new(pts.clone(), &boundary, &[]).unwrap(),
            seed,
            200,
            50,
        );
    }
}

#[test]
fn large_coordinates() {
    let m = (1i64 << 31) - 1;
    let pts = vec![
        p(-m, -m),
        p(m, -m),
        p(m, m),
        p(-m, m),
        p(3, -m),
        p(12345, 6789),
    ];
    let mut cdt = Cdt::new(pts, &[0, 4, 1, 2, 3], &[]).unwrap();
    cdt.check_invariants().unwrap();
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..100 {
        let d = 1 + below(&mut rng, 1 << 20) as i64;
        let x = (below(&mut rng, 1 << 62) as i64 % m) * 2 - m;
        let y = (below(&mut rng, 1 << 62) as i64 % m) * 2 - m;
        let q = Point::new(rat(x, d), rat(y, d));
        let _ = cdt.insert(q);
        cdt.check_invariants().unwrap();
    }
    for v in cdt.steiner_vertices() {
        cdt.remove(v).unwrap();
        cdt.check_invariants().unwrap();
    }
    assert_eq!(cdt.steiner_count(), 0);
}

#[test]
fn vertex_outside_region_is_outside() {
    // An input point outside the (non-convex) boundary is a vertex of outside triangles only.
    let pts = vec![p(0, 0), p(10, 0), p(10, 10), p(5, 2), p(0, 10), p(5, 8)];
    let cdt = Cdt::new(pts, &[0, 1, 2, 3, 4], &[]).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.locate(&p(5, 8)), Location::Outside);
    assert_eq!(cdt.locate(&p(5, 2)), Location::Vertex(3));
    assert!(matches!(cdt.locate(&p(5, 1)), Location::Triangle(_)));
}

#[test]
fn steiner_hash_is_a_set_hash() {
    let pts = [p(1, 1), p(2, 3), p(3, 1)];
    let mut a = square();
    let mut b = square();
    assert_eq!(a.steiner_hash(), 0);
    for q in &pts {
        a.insert(q.clone()).unwrap();
    }
    for q in pts.iter().rev() {
        b.insert(q.clone()).unwrap();
    }
    assert_eq!(a.steiner_hash(), b.steiner_hash());
    assert_ne!(a.steiner_hash(), 0);
    let h = a.steiner_hash();
    let c = a.checkpoint();
    let v = a.insert(Point::new(rat(1, 3), rat(1, 2))).unwrap();
    assert_ne!(a.steiner_hash(), h);
    a.remove(v).unwrap();
    assert_eq!(a.steiner_hash(), h);
    a.insert(p(1, 2)).unwrap();
    a.rollback(c);
    assert_eq!(a.steiner_hash(), h);
    // Removing one point of each gives equal hashes again.
    let va = (a.num_input() as u32..a.max_vertex_id() as u32)
        .find(|&v| a.is_vertex(v) && a.point(v) == &pts[1])
        .unwrap();
    let vb = (b.num_input() as u32..b.max_vertex_id() as u32)
        .find(|&v| b.is_vertex(v) && b.point(v) == &pts[1])
        .unwrap();
    a.remove(va).unwrap();
    b.remove(vb).unwrap();
    assert_eq!(a.steiner_hash(), b.steiner_hash());
    a.check_invariants().unwrap();
    b.check_invariants().unwrap();
}

#[test]
fn rejects_bad_input() {
    let sq = vec![p(0, 0), p(4, 0), p(4, 4), p(0, 4)];
    assert!(matches!(
        Cdt::new(sq.clone(), &[0, 1], &[]),
        Err(CdtError::BoundaryTooShort(2))
    ));
    assert!(matches!(
        Cdt::new(sq.clone(), &[0, 1, 7], &[]),
        Err(CdtError::IndexOutOfRange { index: 7, .. })
    ));
    let mut dup = sq.clone();
    dup.push(p(4, 4));
    assert!(matches!(
        Cdt::new(dup, &[0, 1, 2, 3], &[]),
        Err(CdtError::DuplicatePoint {
            first: 2,
            second: 4,
            ..
        })
    ));
    // Non-integer input takes the exact builder.
    let half = vec![Point::new(rat(1, 2), rat(0, 1)), p(4, 0), p(4, 4)];
    let cdt = Cdt::new(half, &[0, 1, 2], &[]).unwrap();
    cdt.check_invariants().unwrap();
    assert_eq!(cdt.region_triangles().len(), 1);
    for build in [Cdt::new, Cdt::new_exact] {
        assert!(matches!(
            build(vec![p(0, 0), p(1, 1), p(2, 2)], &[0, 1, 2], &[]),
            Err(CdtError::Collinear)
        ));
        assert!(matches!(
            build(sq.clone(), &[0, 1, 2, 3], &[[0, 2], [1, 3]]),
            Err(CdtError::CrossingSegments { .. })
        ));
        // A constraint through an input point's interior? No: through a point *not* split
        // (overlapping constraints) is fine; a constraint crossing the boundary is not.
        let mut pts = sq.clone();
        pts.push(p(2, 2));
        pts.push(p(6, 2));
        assert!(matches!(
            build(pts, &[0, 1, 2, 3], &[[4, 5]]),
            Err(CdtError::CrossingSegments { .. })
        ));
    }
    assert!(matches!(
        Cdt::new(vec![p(0, 0), p(1, 1), p(2, 2)], &[0, 1, 2], &[]),
        Err(CdtError::Collinear)
    ));
    let cross = vec![p(0, 0), p(4, 0), p(4, 4), p(0, 4)];
    assert!(matches!(
        Cdt::new(cross, &[0, 1, 2, 3], &[[0, 2], [1, 3]]),
        Err(CdtError::CrossingSegments { .. })
    ));
}

/// Input points on a segment split it, whichever way the segment runs (the build tests only
/// the points in the narrower of a segment's coordinate ranges): the constrained edges are
/// the consecutive input points on each boundary edge and constraint, found here by a scan.
#[test]
fn points_on_segments_split_them() {
    let mut rng = Pcg64::seed_from_u64(11);
    let w = 60;
    for round in 0..20 {
        let mut at: BTreeSet<(i64, i64)> = BTreeSet::new();
        let mut pts = vec![
            p(0, 0),
            p(w, 0),
            p(w, w),
            p(0, w),
            p(w - 10, 0),
            p(w - 10, w - 20),
        ];
        for q in [
            (0, 0),
            (w, 0),
            (w, w),
            (0, w),
            (w - 10, 0),
            (w - 10, w - 20),
        ] {
            at.insert(q);
        }
        for _ in 0..40 {
            let k = 1 + below(&mut rng, (w - 21) as u64) as i64;
            let q = match below(&mut rng, 5) {
                0 => (k, 0),
                1 => (w, k),
                2 => (k, k),
                3 => (w - 10, k),
                _ => (k, 1 + below(&mut rng, (w - 1) as u64) as i64),
            };
            if at.insert(q) {
                pts.push(p(q.0, q.1));
            }
        }
        let boundary = [0, 1, 2, 3];
        let constraints = [[0, 2], [4, 5]];
        let cdt = Cdt::new(pts.clone(), &boundary, &constraints).unwrap();
        let mut expected: Vec<[VertexId; 2]> = Vec::new();
        let segs = (0..4).map(|k| [boundary[k], boundary[(k + 1) % 4]]);
        for [a, b] in segs.chain(constraints) {
            let mut chain: Vec<usize> = (0..pts.len())
                .filter(|&v| {
                    nonobtuse_exact::on_segment(&pts[v], &pts[a], &pts[b])
                        == nonobtuse_exact::SegmentPosition::Interior
                })
                .collect();
            chain.push(a);
            chain.push(b);
            chain.sort_by(|&u, &v| pts[u].cmp(&pts[v]));
            for e in chain.windows(2) {
                let (u, v) = (e[0] as VertexId, e[1] as VertexId);
                expected.push([u.min(v), u.max(v)]);
            }
        }
        expected.sort_unstable();
        expected.dedup();
        assert_eq!(cdt.constrained_edges(), expected, "round {round}");
    }
}

/// `point_hash` keys the Zobrist hash of the Steiner set, so it must agree with equality
/// whatever form a point is built in (short or big, homogeneous or from ratios) and should
/// separate distinct points: no two of some 19,000 nearby rationals, integers and points
/// far beyond machine integers collide.
#[test]
fn point_hash_agrees_with_equality_and_separates_points() {
    let big = BigInt::from(1u8) << 80;
    for (xn, xd, yn, yd) in [(3, 4, -1, 2), (0, 1, 5, 1), (-7, 3, 0, 9)] {
        let a = Point::from_ratios(xn, xd, yn, yd).unwrap();
        let b = Point::new(
            BigRational::new(BigInt::from(xn), BigInt::from(xd)),
            BigRational::new(BigInt::from(yn), BigInt::from(yd)),
        );
        let c = Point::from_homogeneous(
            BigInt::from(xn * yd) * &big,
            BigInt::from(yn * xd) * &big,
            BigInt::from(xd * yd) * &big,
        )
        .unwrap();
        assert_eq!(a, b);
        assert_eq!(a, c);
        assert_eq!(point_hash(&a), point_hash(&b));
        assert_eq!(point_hash(&a), point_hash(&c));
    }
    let mut seen = std::collections::HashMap::new();
    let mut points = BTreeSet::new();
    let mut add = |p: Point| {
        if let Some(q) = seen.insert(point_hash(&p), p.clone()) {
            assert_eq!(q, p, "hash collision");
        }
        points.insert(p);
    };
    for x in -40..40 {
        for y in -40..40 {
            add(Point::from_i64(x, y));
            add(Point::from_ratios(x, 3, y, 7).unwrap());
            add(Point::from_ints(
                BigInt::from(x) + &big,
                BigInt::from(y) - &big,
            ));
        }
    }
    assert_eq!(seen.len(), points.len());
    assert!(points.len() > 18_000, "{} distinct points", points.len());
}
