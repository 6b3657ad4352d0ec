//! Incremental exact insertion agrees with spade's Delaunay triangulation on integer points
//! (up to cocircular ties, where any diagonal is Delaunay).

use std::collections::BTreeSet;

use nonobtuse_cdt::Cdt;
use nonobtuse_exact::{CircleSide, Point, incircle};
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;
use spade::{DelaunayTriangulation, Point2, Triangulation};

fn edges_of(cdt: &Cdt) -> BTreeSet<[u32; 2]> {
    let mut out = BTreeSet::new();
    for t in cdt.live_triangles() {
        for i in 0..3 {
            let [a, b] = cdt.edge(t, i);
            out.insert([a.min(b), a.max(b)]);
        }
    }
    out
}

/// The edge is interior and its two triangles are cocircular (a tie).
fn is_tie(cdt: &Cdt, e: [u32; 2]) -> bool {
    for t in cdt.live_triangles() {
        for i in 0..3u8 {
            let [a, b] = cdt.edge(t, i);
            if [a.min(b), a.max(b)] == e {
                let Some(u) = cdt.neighbor(t, i) else {
                    return false;
                };
                let j = cdt.mirror_edge(t, i).unwrap();
                let d = cdt.triangle(u)[j as usize];
                let [p, q, r] = cdt.triangle_points(t);
                return incircle(p, q, r, cdt.point(d)) == CircleSide::On;
            }
        }
    }
    false
}

fn spade_edges(pts: &[(i64, i64)]) -> BTreeSet<[u32; 2]> {
    let mut dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
    let mut map = std::collections::HashMap::new();
    for (i, &(x, y)) in pts.iter().enumerate() {
        let h = dt.insert(Point2::new(x as f64, y as f64)).unwrap();
        map.insert(h.index(), i as u32);
    }
    let mut out = BTreeSet::new();
    for e in dt.undirected_edges() {
        let [a, b] = e.vertices();
        let (a, b) = (map[&a.fix().index()], map[&b.fix().index()]);
        out.insert([a.min(b), a.max(b)]);
    }
    out
}

#[test]
fn incremental_insertion_matches_spade() {
    for seed in 0..25u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let size = 1000i64;
        let corners = [(0, 0), (size, 0), (size, size), (0, size)];
        let mut pts: Vec<(i64, i64)> = corners.to_vec();
        let mut seen: BTreeSet<(i64, i64)> = pts.iter().copied().collect();
        let n = 20 + (rng.next_u64() % 80) as usize;
        // Half of the seeds use a coarse grid to force many cocircular ties.
        let step = if seed % 2 == 0 { 1 } else { 100 };
        while pts.len() < n + 4 {
            let x = 1 + (rng.next_u64() % (size as u64 - 1)) as i64;
            let y = 1 + (rng.next_u64() % (size as u64 - 1)) as i64;
            let (x, y) = ((x / step).max(1) * step, (y / step).max(1) * step);
            if x >= size || y >= size {
                continue;
            }
            if seen.insert((x, y)) {
                pts.push((x, y));
            }
            if step == 100 && seen.len() >= 85 {
                break;
            }
        }
        let points: Vec<Point> = pts.iter().map(|&(x, y)| Point::from_i64(x, y)).collect();
        let mut inc = Cdt::new(points[..4].to_vec(), &[0, 1, 2, 3], &[]).unwrap();
        for (k, p) in points.iter().enumerate().skip(4) {
            let v = inc.insert(p.clone()).unwrap();
            assert_eq!(v as usize, k);
        }
        inc.check_invariants().unwrap();
        let built = Cdt::new(points.clone(), &[0, 1, 2, 3], &[]).unwrap();
        built.check_invariants().unwrap();
        let reference = spade_edges(&pts);
        for (name, cdt) in [("incremental", &inc), ("built", &built)] {
            let ours = edges_of(cdt);
            // Same number of edges: 3n - 3 - h for a triangulation with h hull vertices.
            assert_eq!(
                ours.len(),
                reference.len(),
                "seed {seed} {name}: edge count"
            );
            for e in ours.difference(&reference) {
                assert!(
                    is_tie(cdt, *e),
                    "seed {seed} {name}: edge {e:?} differs from spade and is not a tie"
                );
            }
            // Euler: triangles = 2n - h - 2 (h = 4 corners plus collinear boundary points).
            let tris = cdt.live_triangles().len();
            let mut hull = 0;
            for t in cdt.live_triangles() {
                for i in 0..3 {
                    if cdt.neighbor(t, i).is_none() {
                        hull += 1;
                    }
                }
            }
            assert_eq!(tris, 2 * pts.len() - hull - 2, "seed {seed} {name}: Euler");
            assert_eq!(cdt.region_triangles().len(), tris);
        }
    }
}

#[test]
fn exact_builder_matches_spade_on_scaled_inputs() {
    use nonobtuse_exact::{BigInt, BigRational};
    for seed in 100..110u64 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut pts: Vec<(i64, i64)> = vec![(0, 0), (1000, 0), (1000, 1000), (0, 1000)];
        let mut seen: BTreeSet<(i64, i64)> = pts.iter().copied().collect();
        let step = if seed % 2 == 0 { 1 } else { 50 };
        for _ in 0..60 {
            let x = (1 + (rng.next_u64() % 998) as i64) / step * step;
            let y = (1 + (rng.next_u64() % 998) as i64) / step * step;
            if x > 0 && y > 0 && seen.insert((x, y)) {
                pts.push((x, y));
            }
        }
        let reference = spade_edges(&pts);
        // A similarity preserves (co)circularity: huge integers (past 2^53) and rationals.
        let big = BigInt::from(1u64 << 62) * BigInt::from(12_345_679u64);
        let shift = BigInt::from(3u64).pow(50);
        let huge: Vec<Point> = pts
            .iter()
            .map(|&(x, y)| {
                Point::from_ints(
                    BigInt::from(x) * &big + &shift,
                    BigInt::from(y) * &big - &shift,
                )
            })
            .collect();
        let tiny: Vec<Point> = pts
            .iter()
            .map(|&(x, y)| {
                Point::new(
                    BigRational::new(BigInt::from(x), BigInt::from(7)),
                    BigRational::new(BigInt::from(y) - 5, BigInt::from(7)),
                )
            })
            .collect();
        for (name, points) in [("huge", huge), ("rational", tiny)] {
            let cdt = Cdt::new(points, &[0, 1, 2, 3], &[]).unwrap();
            cdt.check_invariants().unwrap();
            let ours = edges_of(&cdt);
            assert_eq!(ours.len(), reference.len(), "seed {seed} {name}");
            for e in ours.difference(&reference) {
                assert!(is_tie(&cdt, *e), "seed {seed} {name}: edge {e:?}");
            }
        }
    }
}
