//! Times the verifier: `cargo run --release -p nonobtuse-verify --example verify_bench -- [--runs N] FILES...`
//!
//! FILES are instance and solution files, matched by `instance_uid`. Without files it times
//! generated grid triangulations (right triangles over a square, rational spacing) of growing
//! size. Prints instance, vertices, edges, and the median and minimum time over N runs.

use std::collections::BTreeMap;
use std::time::Instant;

use nonobtuse_exact::{BigRational, Point};
use nonobtuse_model::{Instance, Solution, parse_instance, parse_solution};
use nonobtuse_verify::verify;

/// A `k × k` grid over the square `[0, 100]²` (spacing `100/(k-1)`), cells split by diagonals.
fn grid(k: usize) -> (Instance, Solution) {
    let corners = [(0, 0), (k - 1, 0), (k - 1, k - 1), (0, k - 1)];
    let coord = |i: usize| BigRational::new((100 * i as i64).into(), ((k - 1) as i64).into());
    let mut index = BTreeMap::new();
    for (c, &ij) in corners.iter().enumerate() {
        index.insert(ij, c);
    }
    let mut steiner = Vec::new();
    for j in 0..k {
        for i in 0..k {
            if let std::collections::btree_map::Entry::Vacant(slot) = index.entry((i, j)) {
                slot.insert(4 + steiner.len());
                steiner.push(Point::new(coord(i), coord(j)));
            }
        }
    }
    let mut edges = Vec::new();
    for j in 0..k {
        for i in 0..k {
            let v = index[&(i, j)];
            if i + 1 < k {
                edges.push([v, index[&(i + 1, j)]]);
            }
            if j + 1 < k {
                edges.push([v, index[&(i, j + 1)]]);
            }
            if i + 1 < k && j + 1 < k {
                edges.push([v, index[&(i + 1, j + 1)]]);
            }
        }
    }
    let uid = format!("grid-{}", k * k);
    let inst = Instance {
        uid: uid.clone(),
        points: corners
            .iter()
            .map(|&(i, j)| Point::new(coord(i), coord(j)))
            .collect(),
        boundary: vec![0, 1, 2, 3],
        constraints: vec![],
        warnings: vec![],
    };
    let sol = Solution {
        instance_uid: uid,
        steiner,
        edges,
        meta: Default::default(),
    };
    (inst, sol)
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut runs = 15usize;
    if let Some(i) = args.iter().position(|a| a == "--runs") {
        runs = args
            .get(i + 1)
            .and_then(|s| s.parse().ok())
            .unwrap_or(runs)
            .max(1);
        args.drain(i..(i + 2).min(args.len()));
    }
    let mut cases: Vec<(Instance, Solution)> = Vec::new();
    if args.is_empty() {
        cases.extend([16, 32, 64, 100].map(grid));
    } else {
        let mut instances = BTreeMap::new();
        let mut solutions = Vec::new();
        for f in &args {
            let text = match std::fs::read_to_string(f) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("error: {f}: {e}");
                    std::process::exit(2);
                }
            };
            if let Ok(s) = parse_solution(&text) {
                solutions.push(s);
            } else {
                match parse_instance(&text) {
                    Ok(i) => {
                        instances.insert(i.uid.clone(), i);
                    }
                    Err(e) => {
                        eprintln!("error: {f}: {e}");
                        std::process::exit(2);
                    }
                }
            }
        }
        for s in solutions {
            match instances.get(&s.instance_uid) {
                Some(i) => cases.push((i.clone(), s)),
                None => eprintln!("warning: no instance for solution {}", s.instance_uid),
            }
        }
    }
    println!(
        "{:<40} {:>8} {:>8} {:>7} {:>11} {:>11}",
        "instance", "vertices", "edges", "valid", "median ms", "min ms"
    );
    for (inst, sol) in &cases {
        let mut times = Vec::with_capacity(runs);
        let mut valid = false;
        for _ in 0..runs {
            let t = Instant::now();
            let r = verify(inst, sol);
            times.push(t.elapsed().as_secs_f64() * 1e3);
            valid = r.valid;
        }
        times.sort_by(f64::total_cmp);
        println!(
            "{:<40} {:>8} {:>8} {:>7} {:>11.2} {:>11.2}",
            inst.uid,
            inst.points.len() + sol.steiner.len(),
            sol.edges.len(),
            valid,
            times[times.len() / 2],
            times[0]
        );
    }
}
