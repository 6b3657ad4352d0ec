//! Developer probe (issue #12; the move of `solver::rebuild`): does destroy and repair with
//! the whole engine (a pure-removal disk [`crossover`]: drop every Steiner point in a random
//! disk, rebuild the exact CDT, repair with the engine's construction, then run its
//! improver) lower a solution that the session's own Phase B no longer improves? Loops
//! crossovers from the current solution for a wall-clock budget, accepting fewer points
//! (and, with the crossover's small probability, as many), and prints each improvement.
//!
//! `cargo run --release -p nonobtuse-solver --example rebuild_probe -- INSTANCE SOLUTION
//! [--secs S] [--seed N] [--improve STEPS] [--equal PER_MILLE] [--out FILE]`

use std::time::Instant;

use nonobtuse_model::{Instance, Solution};
use nonobtuse_solver::crossover::{CrossoverOptions, crossover};
use rand_core::SeedableRng;

fn main() {
    let mut args = std::env::args().skip(1);
    let inst_path = args.next().expect("INSTANCE");
    let sol_path = args.next().expect("SOLUTION");
    let (mut secs, mut seed, mut improve, mut equal) = (30.0f64, 1u64, 200u64, 50u32);
    let mut out_path = None;
    while let Some(a) = args.next() {
        let v = args.next().expect("value");
        match a.as_str() {
            "--secs" => secs = v.parse().expect("--secs: seconds"),
            "--seed" => seed = v.parse().expect("--seed: a number"),
            "--improve" => improve = v.parse().expect("--improve: steps"),
            "--equal" => equal = v.parse().expect("--equal: per mille"),
            "--out" => out_path = Some(v),
            _ => panic!("unknown option {a}"),
        }
    }
    let inst: Instance =
        nonobtuse_model::parse_instance(&std::fs::read_to_string(&inst_path).unwrap()).unwrap();
    let mut best: Solution =
        nonobtuse_model::parse_solution(&std::fs::read_to_string(&sol_path).unwrap()).unwrap();
    let start = best.steiner.len();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let options = CrossoverOptions {
        tries: 1,
        improve_steps: improve,
        equal_per_mille: equal,
        ..CrossoverOptions::default()
    };
    let t = Instant::now();
    let (mut tries, mut steps, mut plateaus) = (0usize, 0u64, 0usize);
    while t.elapsed().as_secs_f64() < secs {
        let out = crossover(&inst, &best, None, &mut rng, &options);
        tries += out.tries;
        steps += out.steps;
        if let Some(s) = out.accepted {
            if s.steiner.len() < best.steiner.len() {
                println!(
                    "{:7.2}s try {tries}: {} -> {}",
                    t.elapsed().as_secs_f64(),
                    best.steiner.len(),
                    s.steiner.len()
                );
            } else {
                plateaus += 1;
            }
            best = s;
        }
    }
    if let Some(p) = out_path {
        std::fs::write(p, nonobtuse_model::solution_to_json(&best)).unwrap();
    }
    println!(
        "{} {start} -> {} in {tries} tries, {steps} steps, {plateaus} plateau moves, {:.1}s",
        inst.uid,
        best.steiner.len(),
        t.elapsed().as_secs_f64()
    );
}
