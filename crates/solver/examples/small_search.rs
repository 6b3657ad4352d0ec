//! Developer tool: the systematic small-instance search ([`nonobtuse_solver::exhaustive`])
//! against the normal solver, one table row per instance file.
//!
//! `cargo run --release -p nonobtuse-solver --example small_search -- [--seeds N]
//! [--steps S] [--cluster M] [--cluster-nodes C] [--nodes T] [--scratch X] [--plateau P] [--global 0|1] [--best CSV] FILE...`
//!
//! Columns: uid, n, best known (from `--best`, the reference CSV), the normal solver's best
//! over the seeds, the search's result, its node count, wall and CPU seconds.
//! Every result is checked by the independent verifier; a failure is printed as such.

use std::collections::HashMap;
use std::time::Instant;

use nonobtuse_solver::exhaustive::{SmallOptions, solve_small};

/// CPU seconds of this process (Linux `/proc`; None elsewhere): wall time means little on a
/// shared machine.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are the 12th and 13th.
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn main() {
    let mut o = SmallOptions::default();
    let mut best_csv: Option<String> = None;
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = |name: &str| -> u64 {
            let v = args
                .next()
                .unwrap_or_else(|| panic!("{name} needs a value"));
            v.parse()
                .unwrap_or_else(|_| panic!("{name}: '{v}' is not a number"))
        };
        match a.as_str() {
            "--seeds" => o.seeds = (0..val("--seeds")).collect(),
            "--steps" => o.steps = val("--steps"),
            "--cluster" => o.max_cluster = val("--cluster") as usize,
            "--cluster-nodes" => o.cluster_nodes = val("--cluster-nodes"),
            "--nodes" => o.max_nodes = val("--nodes"),
            "--scratch" => o.scratch_nodes = val("--scratch"),
            "--plateau" => o.plateau_moves = val("--plateau") as usize,
            "--global" => o.global = val("--global") != 0,
            "--best" => best_csv = args.next(),
            _ => files.push(a),
        }
    }
    let mut best: HashMap<String, usize> = HashMap::new();
    if let Some(path) = best_csv {
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            if f.len() > 4
                && let Ok(b) = f[4].parse()
            {
                best.insert(f[0].to_string(), b);
            }
        }
    }
    println!("uid\tn\tbest\tnormal\tsearch\tnodes\twall_s\tcpu_s");
    let (mut sb, mut sn, mut ss) = (0, 0, 0);
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{f}: {e}"));
        let inst = match nonobtuse_model::parse_instance(&text) {
            Ok(i) => i,
            Err(e) => {
                println!("{f}\terror: {e}");
                continue;
            }
        };
        let t0 = Instant::now();
        let c0 = cpu_seconds();
        let r = match solve_small(&inst, &o) {
            Ok(r) => r,
            Err(e) => {
                println!("{}\terror: {e}", inst.uid);
                continue;
            }
        };
        let secs = t0.elapsed().as_secs_f64();
        let cpu = c0.zip(cpu_seconds()).map(|(a, b)| b - a);
        let count = match &r.solution {
            Some(sol) => {
                let rep = nonobtuse_verify::verify(&inst, sol);
                if rep.non_obtuse() {
                    sol.steiner.len().to_string()
                } else {
                    format!("NOT VERIFIED ({} obtuse)", rep.obtuse_triangles)
                }
            }
            None => "-".to_string(),
        };
        let b = best.get(&inst.uid).copied();
        sb += b.unwrap_or(0);
        sn += r.normal_best.unwrap_or(0);
        ss += r.solution.as_ref().map_or(0, |s| s.steiner.len());
        println!(
            "{}\t{}\t{}\t{}\t{}\t{}\t{:.2}\t{}",
            inst.uid,
            inst.points.len(),
            b.map_or("-".to_string(), |b| b.to_string()),
            r.normal_best.map_or("-".to_string(), |b| b.to_string()),
            count,
            r.stats.nodes,
            secs,
            cpu.map_or("-".to_string(), |c| format!("{c:.2}"))
        );
    }
    println!("total\t\t{sb}\t{sn}\t{ss}");
}
