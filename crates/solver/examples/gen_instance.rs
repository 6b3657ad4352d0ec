//! Synthetic instance generator for scaling tests.
//!
//! `cargo run --release -p nonobtuse-solver --example gen_instance -- KIND N SEED > file.json`
//! KIND: point-set | ortho | simple-polygon | exterior. Output is validated before printing.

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

/// Points, boundary cycle and constraints before conversion.
type Raw = (Vec<(i64, i64)>, Vec<usize>, Vec<[usize; 2]>);

fn generate(kind: &str, n: usize, rng: &mut Pcg64) -> Instance {
    let scale = 10 * n as u64 + 100;
    let (pts, boundary, constraints): Raw = match kind {
        "point-set" => {
            let mut pts: Vec<(i64, i64)> = (0..n)
                .map(|_| (below(rng, scale), below(rng, scale)))
                .collect();
            distinct(&mut pts);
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
            let r = scale as f64;
            let mut pts = star(rng, n, 0, 0, 0.3 * r, r);
            distinct(&mut pts);
            let b = (0..pts.len()).collect();
            (pts, b, vec![])
        }
        "exterior" => {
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
        uid: format!("synthetic-{kind}_{n}"),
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
        let inst = generate(kind, n, &mut rng);
        if validate_instance(&inst).is_ok() {
            println!("{}", instance_to_json(&inst));
            return;
        }
    }
    eprintln!("could not generate a valid {kind} instance");
    std::process::exit(1);
}
