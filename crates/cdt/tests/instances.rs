//! Builds the CDT of every shipped instance and checks it exactly.

use std::path::PathBuf;

use nonobtuse_cdt::Cdt;
use nonobtuse_exact::{BigRational, Point, polygon_area2};
use num_traits::Zero;

struct Inst {
    name: String,
    points: Vec<Point>,
    boundary: Vec<usize>,
    constraints: Vec<[usize; 2]>,
}

fn load_all() -> Vec<Inst> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let mut files = Vec::new();
    for sub in ["challenge", "examples"] {
        let dir = root.join(sub);
        for e in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = e.unwrap().path();
            if path.to_string_lossy().ends_with(".instance.json") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let j: serde_json::Value = serde_json::from_str(&text).unwrap();
            let xs = j["points_x"].as_array().unwrap();
            let ys = j["points_y"].as_array().unwrap();
            let points = xs
                .iter()
                .zip(ys)
                .map(|(x, y)| Point::from_i64(x.as_i64().unwrap(), y.as_i64().unwrap()))
                .collect();
            let boundary = j["region_boundary"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_u64().unwrap() as usize)
                .collect();
            let constraints = j["additional_constraints"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| {
                    let c = c.as_array().unwrap();
                    [
                        c[0].as_u64().unwrap() as usize,
                        c[1].as_u64().unwrap() as usize,
                    ]
                })
                .collect();
            Inst {
                name: path.file_name().unwrap().to_string_lossy().into_owned(),
                points,
                boundary,
                constraints,
            }
        })
        .collect()
}

fn tri_area2(cdt: &Cdt, t: u32) -> BigRational {
    let [a, b, c] = cdt.triangle_points(t);
    (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x())
}

#[test]
fn all_instances_build_exactly() {
    let insts = load_all();
    assert_eq!(insts.len(), 190, "expected 190 shipped instances");
    for inst in &insts {
        let cdt = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints)
            .unwrap_or_else(|e| panic!("{}: {e}", inst.name));
        cdt.check_invariants()
            .unwrap_or_else(|e| panic!("{}: {e}", inst.name));
        let mut area = BigRational::zero();
        for t in cdt.region_triangles() {
            area += tri_area2(&cdt, t);
        }
        let poly: Vec<Point> = inst
            .boundary
            .iter()
            .map(|&i| inst.points[i].clone())
            .collect();
        assert_eq!(area, polygon_area2(&poly), "{}: region area", inst.name);
        // Every input segment is covered by constrained edges of region triangles.
        let cons = cdt.constrained_edges();
        for k in 0..inst.boundary.len() {
            let (a, b) = (
                inst.boundary[k],
                inst.boundary[(k + 1) % inst.boundary.len()],
            );
            assert_segment_covered(&cdt, &cons, a as u32, b as u32, &inst.name);
        }
        for &[a, b] in &inst.constraints {
            assert_segment_covered(&cdt, &cons, a as u32, b as u32, &inst.name);
        }
        assert_eq!(cdt.obtuse_count(), cdt.obtuse_triangles().len());
        // Euler on the full hull triangulation: #triangles = 2n - h - 2.
        let n = inst.points.len();
        let live = cdt.live_triangles();
        let mut hull_edges = 0;
        for &t in &live {
            for i in 0..3 {
                if cdt.neighbor(t, i).is_none() {
                    hull_edges += 1;
                }
            }
        }
        assert_eq!(live.len(), 2 * n - hull_edges - 2, "{}: Euler", inst.name);
        // The exact builder (no spade) gives the same triangulation up to cocircular ties.
        let exact = Cdt::new_exact(inst.points.clone(), &inst.boundary, &inst.constraints)
            .unwrap_or_else(|e| panic!("{} (exact build): {e}", inst.name));
        exact
            .check_invariants()
            .unwrap_or_else(|e| panic!("{} (exact build): {e}", inst.name));
        assert_eq!(
            exact.region_triangles().len(),
            cdt.region_triangles().len(),
            "{}",
            inst.name
        );
        assert_eq!(exact.constrained_edges(), cons, "{}", inst.name);
        let (ea, eb) = (edges_of(&cdt), edges_of(&exact));
        assert_eq!(ea.len(), eb.len(), "{}", inst.name);
        for e in eb.difference(&ea) {
            assert!(
                is_tie(&exact, *e),
                "{}: exact build edge {e:?} is not a tie",
                inst.name
            );
        }
    }
}

fn edges_of(cdt: &Cdt) -> std::collections::BTreeSet<[u32; 2]> {
    let mut out = std::collections::BTreeSet::new();
    for t in cdt.live_triangles() {
        for i in 0..3 {
            let [a, b] = cdt.edge(t, i);
            out.insert([a.min(b), a.max(b)]);
        }
    }
    out
}

/// The edge is interior, not constrained, and its two triangles are cocircular.
fn is_tie(cdt: &Cdt, e: [u32; 2]) -> bool {
    for t in cdt.live_triangles() {
        for i in 0..3u8 {
            let [a, b] = cdt.edge(t, i);
            if [a.min(b), a.max(b)] == e {
                let (Some(u), Some(j)) = (cdt.neighbor(t, i), cdt.mirror_edge(t, i)) else {
                    return false;
                };
                let d = cdt.triangle(u)[j as usize];
                let [p, q, r] = cdt.triangle_points(t);
                return !cdt.is_constrained(t, i)
                    && nonobtuse_exact::incircle(p, q, r, cdt.point(d))
                        == nonobtuse_exact::CircleSide::On;
            }
        }
    }
    false
}

/// Collinear constrained edges chain from a to b.
fn assert_segment_covered(cdt: &Cdt, cons: &[[u32; 2]], a: u32, b: u32, name: &str) {
    let (pa, pb) = (cdt.point(a).clone(), cdt.point(b).clone());
    let mut on: Vec<u32> = (0..cdt.max_vertex_id() as u32)
        .filter(|&w| {
            w == a
                || w == b
                || nonobtuse_exact::on_segment(cdt.point(w), &pa, &pb)
                    == nonobtuse_exact::SegmentPosition::Interior
        })
        .collect();
    on.sort_by(|&u, &w| cdt.point(u).cmp(cdt.point(w)));
    for w in on.windows(2) {
        let e = [w[0].min(w[1]), w[0].max(w[1])];
        assert!(
            cons.binary_search(&e).is_ok(),
            "{name}: segment {a}-{b} piece {e:?} is not a constrained edge"
        );
    }
}

/// Public-API view of the state: live triangles with their vertices, flags and cache.
type TriView = (u32, [u32; 3], bool, Option<u8>, [bool; 3]);

fn public_state(cdt: &Cdt) -> Vec<TriView> {
    cdt.live_triangles()
        .into_iter()
        .map(|t| {
            (
                t,
                cdt.triangle(t),
                cdt.in_region(t),
                cdt.obtuse_corner(t),
                [0u8, 1, 2].map(|i| cdt.is_constrained(t, i)),
            )
        })
        .collect()
}

#[test]
fn random_edits_on_instances() {
    use rand_core::{RngCore, SeedableRng};
    let insts = load_all();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(2025);
    for inst in insts.iter().step_by(10) {
        let mut cdt = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap();
        let area0: BigRational = cdt
            .region_triangles()
            .iter()
            .map(|&t| tri_area2(&cdt, t))
            .sum();
        for step in 0..250 {
            let tris = cdt.region_triangles();
            let t = tris[(rng.next_u64() % tris.len() as u64) as usize];
            let [a, b, c] = cdt.triangle_points(t);
            let r = |n: u64, d: u64| BigRational::new((n as i64).into(), (d as i64).into());
            let q = match rng.next_u64() % 3 {
                // the midpoint of an edge (constrained edges get split)
                0 => Point::midpoint(a, b),
                // the foot of the altitude from the obtuse corner, if any
                1 => match cdt.obtuse_corner(t) {
                    Some(k) => {
                        let v = cdt.triangle(t);
                        let (p, u, w) = (
                            cdt.point(v[k as usize]),
                            cdt.point(v[(k as usize + 1) % 3]),
                            cdt.point(v[(k as usize + 2) % 3]),
                        );
                        Point::foot(p, u, w).unwrap()
                    }
                    None => Point::midpoint(b, c),
                },
                // a rational interior point
                _ => {
                    let (i, j) = (1 + rng.next_u64() % 5, 1 + rng.next_u64() % 5);
                    let ab = Point::lerp(a, b, &r(i, 7));
                    Point::lerp(&ab, c, &r(j, 11))
                }
            };
            if q.bit_size() > 400 {
                continue;
            }
            let before = public_state(&cdt);
            let obtuse_before = cdt.obtuse_count();
            let cp = cdt.checkpoint();
            let res = cdt.insert(q);
            if rng.next_u64() % 3 == 0 {
                cdt.rollback(cp);
                assert_eq!(public_state(&cdt), before, "{} step {step}", inst.name);
                assert_eq!(cdt.obtuse_count(), obtuse_before);
            } else {
                cdt.commit(cp);
                assert!(
                    matches!(res, Ok(_) | Err(nonobtuse_cdt::InsertError::Duplicate(_))),
                    "{} step {step}: {res:?}",
                    inst.name
                );
            }
            if rng.next_u64() % 4 == 0 {
                let s = cdt.steiner_vertices();
                if !s.is_empty() {
                    let v = s[(rng.next_u64() % s.len() as u64) as usize];
                    cdt.remove(v)
                        .unwrap_or_else(|e| panic!("{} step {step}: {e}", inst.name));
                }
            }
            if step % 25 == 0 {
                cdt.check_invariants()
                    .unwrap_or_else(|e| panic!("{} step {step}: {e}", inst.name));
            }
        }
        cdt.check_invariants()
            .unwrap_or_else(|e| panic!("{}: {e}", inst.name));
        let area: BigRational = cdt
            .region_triangles()
            .iter()
            .map(|&t| tri_area2(&cdt, t))
            .sum();
        assert_eq!(area, area0, "{}: region area is preserved", inst.name);
        // Removing every Steiner point gives back a triangulation of the input.
        for v in cdt.steiner_vertices() {
            cdt.remove(v).unwrap();
        }
        cdt.check_invariants().unwrap();
        let fresh = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap();
        assert_eq!(
            cdt.region_edges().len(),
            fresh.region_edges().len(),
            "{}",
            inst.name
        );
        assert_eq!(
            cdt.constrained_edges(),
            fresh.constrained_edges(),
            "{}",
            inst.name
        );
    }
}
