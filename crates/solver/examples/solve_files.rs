//! Developer tool: solve instance files and print one line each (no verification; use the
//! CLI `nonobtuse solve` for verified output).
//!
//! `cargo run --release -p nonobtuse-solver --example solve_files -- [--ms T] [--seed N] [-v] [--construct] FILE...`

use std::time::Instant;

use nonobtuse_solver::{Clock, Phase, Session, SolverOptions};

struct Wall(Instant);
impl Clock for Wall {
    fn now_ms(&self) -> f64 {
        self.0.elapsed().as_secs_f64() * 1000.0
    }
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut ms = 2000.0;
    let mut seed = 0u64;
    let mut construct_only = false;
    let mut verbose = false;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--ms" {
            ms = args[i + 1].parse().unwrap();
            args.drain(i..i + 2);
        } else if args[i] == "--seed" {
            seed = args[i + 1].parse().unwrap();
            args.drain(i..i + 2);
        } else if args[i] == "-v" {
            verbose = true;
            args.remove(i);
        } else if args[i] == "--construct" {
            construct_only = true;
            args.remove(i);
        } else {
            i += 1;
        }
    }
    let mut total = 0;
    for f in &args {
        let text = std::fs::read_to_string(f).unwrap();
        let inst = nonobtuse_model::parse_instance(&text).unwrap();
        let clock = Wall(Instant::now());
        let options = SolverOptions {
            seed,
            time_limit_ms: ms,
            max_steps: None,
        };
        let mut s = Session::new(&inst, options).unwrap();
        loop {
            let p = s.step(&clock, if verbose { 0.0 } else { 100.0 });
            if verbose {
                eprintln!("{:8.1} {}", clock.now_ms(), s.debug_state());
            }
            if p.done || (construct_only && p.phase != Phase::Construct) {
                break;
            }
        }
        let p = s.progress();
        let sol = s.best_solution().unwrap();
        let bits = sol.steiner.iter().map(|p| p.bit_size()).max().unwrap_or(0);
        total += sol.steiner.len();
        println!(
            "{:45} n={:4} steiner={:4} obtuse={:3} first={:8.1}ms total={:8.1}ms steps={} maxbits={}",
            inst.uid,
            inst.points.len(),
            sol.steiner.len(),
            p.obtuse,
            p.first_feasible_ms.unwrap_or(f64::NAN),
            p.elapsed_ms,
            p.steps,
            bits
        );
    }
    println!("total steiner {total}");
}
