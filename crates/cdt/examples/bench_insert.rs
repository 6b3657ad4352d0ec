//! Rough throughput of trial insertions (insert + rollback) and of insert/remove pairs.
//!
//! `cargo run --release -p nonobtuse-cdt --example bench_insert -- <instance.json>`

use std::time::Instant;

use nonobtuse_cdt::Cdt;
use nonobtuse_exact::{BigInt, BigRational, Point};
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: bench_insert <instance.json>");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("read")).expect("json");
    let xs = j["points_x"].as_array().expect("points_x");
    let ys = j["points_y"].as_array().expect("points_y");
    let pts: Vec<Point> = xs
        .iter()
        .zip(ys)
        .map(|(x, y)| Point::from_i64(x.as_i64().expect("int"), y.as_i64().expect("int")))
        .collect();
    let boundary: Vec<usize> = j["region_boundary"]
        .as_array()
        .expect("boundary")
        .iter()
        .map(|v| v.as_u64().expect("index") as usize)
        .collect();
    let cons: Vec<[usize; 2]> = j["additional_constraints"]
        .as_array()
        .expect("constraints")
        .iter()
        .map(|c| {
            [
                c[0].as_u64().expect("i") as usize,
                c[1].as_u64().expect("i") as usize,
            ]
        })
        .collect();
    let t0 = Instant::now();
    let mut cdt = Cdt::new(pts.clone(), &boundary, &cons).expect("build");
    println!(
        "build: {:.2} ms, {} region triangles, {} obtuse",
        t0.elapsed().as_secs_f64() * 1e3,
        cdt.region_triangles().len(),
        cdt.obtuse_count()
    );
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for p in &pts {
        let (x, y) = p.to_f64();
        lo = [lo[0].min(x), lo[1].min(y)];
        hi = [hi[0].max(x), hi[1].max(y)];
    }
    let mut rng = Pcg64::seed_from_u64(1);
    // Candidate points: random rationals (denominator up to 1000) in the bounding box, plus
    // midpoints of random region edges (exactly on edges, often constrained).
    let mut cands = Vec::new();
    let edges = cdt.region_edges();
    for k in 0..20_000 {
        if k % 4 == 0 {
            let e = edges[(rng.next_u64() % edges.len() as u64) as usize];
            cands.push(Point::midpoint(cdt.point(e[0]), cdt.point(e[1])));
        } else {
            let d = 1 + (rng.next_u64() % 1000) as i64;
            let fx = lo[0] + (hi[0] - lo[0]) * (rng.next_u64() as f64 / u64::MAX as f64);
            let fy = lo[1] + (hi[1] - lo[1]) * (rng.next_u64() as f64 / u64::MAX as f64);
            let r = |f: f64| BigRational::new(BigInt::from((f * d as f64) as i64), BigInt::from(d));
            cands.push(Point::new(r(fx), r(fy)));
        }
    }
    // Grow a state with 100 Steiner points first.
    for p in cands.iter().take(400) {
        if cdt.steiner_count() >= 100 {
            break;
        }
        let _ = cdt.insert(p.clone());
    }
    let t = Instant::now();
    let mut ok = 0usize;
    for p in &cands {
        let c = cdt.checkpoint();
        if cdt.insert(p.clone()).is_ok() {
            ok += 1;
        }
        cdt.rollback(c);
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "trial insert+rollback: {} tries ({} inside) in {:.1} ms: {:.0} per second",
        cands.len(),
        ok,
        dt * 1e3,
        cands.len() as f64 / dt
    );
    let t = Instant::now();
    let mut pairs = 0usize;
    for p in &cands {
        if let Ok(v) = cdt.insert(p.clone()) {
            cdt.remove(v).expect("remove");
            pairs += 1;
        }
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "insert+remove: {pairs} pairs in {:.1} ms: {:.0} per second",
        dt * 1e3,
        pairs as f64 / dt
    );
    cdt.check_invariants().expect("invariants");
}
