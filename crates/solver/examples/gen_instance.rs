//! Synthetic instance generator for scaling tests.
//!
//! `cargo run --release -p nonobtuse-solver --example gen_instance -- KIND N SEED > file.json`
//!
//! KIND, shaped like the challenge types (uniform random points in a square; polygons are
//! untangled random tours, as the official generators make them):
//! - `point-set`: points and their convex hull;
//! - `ortho`: an axis-parallel histogram polygon;
//! - `simple-polygon`: a random simple polygon through all points;
//! - `exterior`: that polygon as constraints inside the convex hull;
//! - `exterior-20`: the same with a fifth of the polygon edges deleted.
//!
//! Stress kinds, harder than any challenge type: `star` and `star-exterior` use a star-shaped
//! polygon whose vertices have random radii, so its spikes get thinner as N grows.
//!
//! Output is validated before printing.

use nonobtuse_exact::{Orientation, Point, orient};
use nonobtuse_model::{Instance, instance_to_json, validate_instance};
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

fn below(rng: &mut Pcg64, n: u64) -> i64 {
    (rng.next_u64() % n) as i64
}

fn hull(pts: &[(i64, i64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    idx.sort_by_key(|&i| pts[i]);
    let p = |i: usize| Point::from_i64(pts[i].0, pts[i].1);
    let mut lower: Vec<usize> = Vec::new();
    for &i in &idx {
        while lower.len() >= 2
            && orient(
                &p(lower[lower.len() - 2]),
                &p(lower[lower.len() - 1]),
                &p(i),
            ) != Orientation::CounterClockwise
        {
            lower.pop();
        }
        lower.push(i);
    }
    let mut upper: Vec<usize> = Vec::new();
    for &i in idx.iter().rev() {
        while upper.len() >= 2
            && orient(
                &p(upper[upper.len() - 2]),
                &p(upper[upper.len() - 1]),
                &p(i),
            ) != Orientation::CounterClockwise
        {
            upper.pop();
        }
        upper.push(i);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

fn distinct(pts: &mut Vec<(i64, i64)>) {
    let mut seen = std::collections::BTreeSet::new();
    pts.retain(|p| seen.insert(*p));
}

fn star(rng: &mut Pcg64, n: usize, cx: i64, cy: i64, rmin: f64, rmax: f64) -> Vec<(i64, i64)> {
    let mut angles: Vec<f64> = (0..n)
        .map(|_| (rng.next_u64() % 1_000_000) as f64 / 1_000_000.0 * std::f64::consts::TAU)
        .collect();
    angles.sort_by(f64::total_cmp);
    angles
        .into_iter()
        .map(|a| {
            let r = rmin + (rng.next_u64() % 1000) as f64 / 1000.0 * (rmax - rmin);
            (
                cx + (r * a.cos()).round() as i64,
                cy + (r * a.sin()).round() as i64,
            )
        })
        .collect()
}

/// `n` distinct uniform random points in `[0, scale)²`.
fn random_points(rng: &mut Pcg64, n: usize, scale: u64) -> Vec<(i64, i64)> {
    let mut pts: Vec<(i64, i64)> = (0..n)
        .map(|_| (below(rng, scale), below(rng, scale)))
        .collect();
    distinct(&mut pts);
    pts
}

/// Whether the closed segments `pq` and `rs` meet (properly or by touching).
fn segments_meet(p: (i64, i64), q: (i64, i64), r: (i64, i64), s: (i64, i64)) -> bool {
    let o = |a: (i64, i64), b: (i64, i64), c: (i64, i64)| {
        ((b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)).signum()
    };
    let on = |a: (i64, i64), b: (i64, i64), c: (i64, i64)| {
        o(a, b, c) == 0
            && c.0 >= a.0.min(b.0)
            && c.0 <= a.0.max(b.0)
            && c.1 >= a.1.min(b.1)
            && c.1 <= a.1.max(b.1)
    };
    let (d1, d2, d3, d4) = (o(p, q, r), o(p, q, s), o(r, s, p), o(r, s, q));
    (d1 * d2 < 0 && d3 * d4 < 0) || on(p, q, r) || on(p, q, s) || on(r, s, p) || on(r, s, q)
}

/// A random tour through all points made simple by 2-opt moves: while two tour edges meet,
/// reverse the path between them (each move on a proper crossing shortens the tour; the pass
/// cap stops rare collinear cycles, and validation then rejects the result).
fn untangled_tour(pts: &[(i64, i64)], rng: &mut Pcg64) -> Vec<usize> {
    let n = pts.len();
    // A greedy nearest-neighbour tour from a random start: few crossings to untangle.
    let mut left: Vec<usize> = (0..n).collect();
    let mut tour = vec![left.swap_remove(below(rng, n as u64) as usize)];
    while !left.is_empty() {
        let last = pts[*tour.last().unwrap()];
        let d = |i: usize| (pts[i].0 - last.0).pow(2) + (pts[i].1 - last.1).pow(2);
        let k = (0..left.len())
            .min_by_key(|&k| (d(left[k]), left[k]))
            .unwrap();
        tour.push(left.swap_remove(k));
    }
    for _pass in 0..10 * n {
        let mut moved = false;
        for i in 0..n {
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                let (a, b) = (pts[tour[i]], pts[tour[i + 1]]);
                let (c, d) = (pts[tour[j]], pts[tour[(j + 1) % n]]);
                if segments_meet(a, b, c, d) {
                    tour[i + 1..=j].reverse();
                    moved = true;
                }
            }
        }
        if !moved {
            break;
        }
    }
    tour
}

/// The cycle `tour` oriented counter-clockwise.
fn ccw(mut tour: Vec<usize>, pts: &[(i64, i64)]) -> Vec<usize> {
    let area2: i128 = (0..tour.len())
        .map(|i| {
            let (p, q) = (pts[tour[i]], pts[tour[(i + 1) % tour.len()]]);
            p.0 as i128 * q.1 as i128 - q.0 as i128 * p.1 as i128
        })
        .sum();
    if area2 < 0 {
        tour.reverse();
    }
    tour
}

/// Points, boundary cycle and constraints before conversion.
type Raw = (Vec<(i64, i64)>, Vec<usize>, Vec<[usize; 2]>);

fn generate(kind: &str, n: usize, seed: u64, rng: &mut Pcg64) -> Instance {
    let scale = 10 * n as u64 + 100;
    let (pts, boundary, constraints): Raw = match kind {
        "point-set" => {
            let pts = random_points(rng, n, scale);
            let b = hull(&pts);
            (pts, b, vec![])
        }
        "ortho" => {
            let k = (n.max(4) - 2) / 2;
            let mut xs = vec![0i64];
            for _ in 0..k {
                let last = *xs.last().unwrap();
                xs.push(last + 1000 + below(rng, 9000));
            }
            let mut hs: Vec<i64> = Vec::new();
            for i in 0..k {
                loop {
                    let h = 1000 + below(rng, 20_000);
                    if i == 0 || hs[i - 1] != h {
                        hs.push(h);
                        break;
                    }
                }
            }
            let mut pts = vec![(0, 0), (xs[k], 0)];
            for i in (0..k).rev() {
                pts.push((xs[i + 1], hs[i]));
                pts.push((xs[i], hs[i]));
            }
            let b = (0..pts.len()).collect();
            (pts, b, vec![])
        }
        "simple-polygon" => {
            let pts = random_points(rng, n, scale);
            let tour = ccw(untangled_tour(&pts, rng), &pts);
            (pts, tour, vec![])
        }
        "exterior" | "exterior-20" => {
            let pts = random_points(rng, n, scale);
            let tour = untangled_tour(&pts, rng);
            let b = hull(&pts);
            let on_hull: std::collections::BTreeSet<(usize, usize)> = (0..b.len())
                .map(|i| {
                    let (u, v) = (b[i], b[(i + 1) % b.len()]);
                    (u.min(v), u.max(v))
                })
                .collect();
            let mut cons: Vec<[usize; 2]> = (0..tour.len())
                .map(|i| [tour[i], tour[(i + 1) % tour.len()]])
                .filter(|&[u, v]| !on_hull.contains(&(u.min(v), u.max(v))))
                .collect();
            if kind == "exterior-20" {
                cons.retain(|_| below(rng, 5) != 0);
            }
            (pts, b, cons)
        }
        "star" => {
            let r = scale as f64;
            let mut pts = star(rng, n, 0, 0, 0.3 * r, r);
            distinct(&mut pts);
            let b = (0..pts.len()).collect();
            (pts, b, vec![])
        }
        "star-exterior" => {
            let r = scale as f64;
            let outer = (n / 5).max(4);
            let mut pts = star(rng, outer, 0, 0, 0.95 * r, r);
            let inner = star(rng, n - outer, 0, 0, 0.2 * r, 0.6 * r);
            pts.extend(inner);
            distinct(&mut pts);
            let b = hull(&pts);
            let first_inner = pts.len() - (n - outer);
            let m = pts.len() - first_inner;
            let cons = (0..m)
                .map(|i| [first_inner + i, first_inner + (i + 1) % m])
                .collect();
            (pts, b, cons)
        }
        other => panic!("unknown kind {other}"),
    };
    Instance {
        uid: format!("synthetic-{kind}_{n}_{seed:08x}"),
        points: pts.iter().map(|&(x, y)| Point::from_i64(x, y)).collect(),
        boundary,
        constraints,
        warnings: vec![],
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: gen_instance KIND N [SEED]");
        std::process::exit(2);
    }
    let kind = &args[1];
    let n: usize = args[2].parse().expect("N");
    let seed: u64 = args.get(3).map(|s| s.parse().expect("SEED")).unwrap_or(0);
    let mut rng = Pcg64::seed_from_u64(seed);
    for _ in 0..100 {
        let inst = generate(kind, n, seed, &mut rng);
        if validate_instance(&inst).is_ok() {
            println!("{}", instance_to_json(&inst));
            return;
        }
    }
    eprintln!("could not generate a valid {kind} instance");
    std::process::exit(1);
}
