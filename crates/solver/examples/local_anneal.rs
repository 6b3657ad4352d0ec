//! Developer probe (issue #12): how often does annealing the positions of a cluster of
//! Steiner points, with one point fewer, succeed on a solved state? Takes a solution,
//! removes random clusters of `k` nearby Steiner points and runs `Anneal::around` on each.
//!
//! `cargo run --release -p nonobtuse-solver --example local_anneal -- INSTANCE SOLUTION
//! [--k K] [--iters N] [--restarts R] [--attempts A] [--seed S]`

use std::time::Instant;

use nonobtuse_model::{Instance, Solution};
use nonobtuse_solver::exhaustive::Anneal;
use nonobtuse_solver::internals::cdt_from_solution;

fn main() {
    let mut args = std::env::args().skip(1);
    let inst_path = args.next().expect("INSTANCE");
    let sol_path = args.next().expect("SOLUTION");
    let (mut k, mut iters, mut restarts, mut attempts, mut seed) =
        (4usize, 20_000u64, 3u64, 20u64, 1u64);
    while let Some(a) = args.next() {
        let v = args.next().expect("value");
        match a.as_str() {
            "--k" => k = v.parse().unwrap(),
            "--iters" => iters = v.parse().unwrap(),
            "--restarts" => restarts = v.parse().unwrap(),
            "--attempts" => attempts = v.parse().unwrap(),
            "--seed" => seed = v.parse().unwrap(),
            _ => panic!("unknown option {a}"),
        }
    }
    let inst: Instance =
        nonobtuse_model::parse_instance(&std::fs::read_to_string(&inst_path).unwrap()).unwrap();
    let sol: Solution =
        nonobtuse_model::parse_solution(&std::fs::read_to_string(&sol_path).unwrap()).unwrap();
    let state = cdt_from_solution(&inst, &sol).unwrap();
    let steiner = state.steiner_vertices();
    let mut wins = 0;
    let start = Instant::now();
    for a in 0..attempts {
        let s = steiner[(a as usize * 7919 + seed as usize) % steiner.len()];
        let (sx, sy) = state.point(s).to_f64();
        let mut near: Vec<_> = steiner
            .iter()
            .map(|&v| {
                let (x, y) = state.point(v).to_f64();
                ((x - sx).hypot(y - sy), v)
            })
            .collect();
        near.sort_by(|p, q| p.0.total_cmp(&q.0));
        let cluster: Vec<_> = near.iter().take(k).map(|p| p.1).collect();
        let mut base = state.clone();
        let removed: Vec<_> = cluster.iter().map(|&v| base.point(v).clone()).collect();
        if cluster.iter().any(|&v| base.remove(v).is_err()) {
            println!("attempt {a}: cluster not removable");
            continue;
        }
        let before = base.obtuse_count();
        let mut ann = Anneal::around(base, inst.points.clone(), seed + a, &removed, iters);
        let t = Instant::now();
        let mut found = None;
        while ann.iterations() < iters * restarts {
            if let Some(f) = ann.run(1_000) {
                found = Some(f);
                break;
            }
        }
        let ok = found.as_ref().is_some_and(|f| f.obtuse_count() == 0);
        wins += ok as u32;
        println!(
            "attempt {a}: obtuse after removal {before}, best energy {:.3}, found {} ({} iters, {:.2}s){}",
            ann.energy(),
            ok,
            ann.iterations(),
            t.elapsed().as_secs_f64(),
            found
                .map(|f| format!(" -> {} Steiner", f.steiner_count()))
                .unwrap_or_default()
        );
    }
    println!(
        "wins {wins}/{attempts} in {:.1}s",
        start.elapsed().as_secs_f64()
    );
}
