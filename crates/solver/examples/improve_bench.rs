//! Benchmark of the improvement moves: for each instance, run the session to its first
//! non-obtuse state, then the [`Improver`] for a fixed time, and print a table against the
//! best known counts.
//!
//! `cargo run --release -p nonobtuse-solver --example improve_bench -- [--time S] [--seed N]
//! [--set FILE] [--out DIR] [--cache DIR] [--cpu] [INSTANCE_FILE_OR_UID...]`
//!
//! With `--cpu` the time budget counts this process's CPU time instead of wall time (steadier
//! on a shared machine; clock ticks of 10 ms).
//!
//! With `--cache DIR` the constructed solutions are stored in (and later read from)
//! `DIR/<uid>.seed<N>.constructed.json`, so repeated runs skip construction (`c_ms` is then
//! the load time).
//!
//! With `--out DIR` each verified improved solution is written to
//! `DIR/<uid>.solution.json`.
//!
//! Without instances it reads `bench/quick-set.txt`. Uids are looked up in
//! `../shared/instances/challenge/` and best known counts in
//! `../shared/reference/best_known.csv` (relative to the repository root).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use nonobtuse_model::Instance;
use nonobtuse_solver::internals::{
    Improver, MoveKind, MoveOutcome, cdt_from_solution, polish, solution_from_cdt,
};
use nonobtuse_solver::{Phase, Session, SolverOptions};

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(arg: &str) -> Result<Instance, String> {
    let path = if Path::new(arg).exists() {
        PathBuf::from(arg)
    } else {
        repo_root()
            .join("../shared/instances/challenge")
            .join(format!("{arg}.instance.json"))
    };
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    nonobtuse_model::parse_instance(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn best_known() -> BTreeMap<String, usize> {
    let path = repo_root().join("../shared/reference/best_known.csv");
    let mut out = BTreeMap::new();
    if let Ok(text) = std::fs::read_to_string(path) {
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            if f.len() >= 5
                && let Ok(v) = f[4].parse()
            {
                out.insert(f[0].to_string(), v);
            }
        }
    }
    out
}

/// CPU time of this process in seconds (user + system, from `/proc/self/stat`; Linux only).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may contain spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// Runs the session to its first non-obtuse state (or the end of construction).
fn construct(inst: &Instance, seed: u64) -> Option<nonobtuse_model::Solution> {
    let mut session = Session::new(
        inst,
        SolverOptions {
            seed,
            time_limit_ms: f64::INFINITY,
            max_steps: None,
        },
    )
    .expect("session");
    loop {
        let p = session.step_units(1);
        if p.phase != Phase::Construct || p.done {
            break;
        }
    }
    session.best_solution()
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut time_s = 10.0;
    let mut seed = 0u64;
    let mut set: Option<String> = None;
    let mut out_dir: Option<PathBuf> = None;
    let mut cache: Option<PathBuf> = None;
    let mut cpu = false;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--time" => {
                time_s = args[i + 1].parse().expect("--time S");
                args.drain(i..i + 2);
            }
            "--seed" => {
                seed = args[i + 1].parse().expect("--seed N");
                args.drain(i..i + 2);
            }
            "--out" => {
                out_dir = Some(PathBuf::from(&args[i + 1]));
                args.drain(i..i + 2);
            }
            "--cpu" => {
                cpu = true;
                args.remove(i);
            }
            "--cache" => {
                cache = Some(PathBuf::from(&args[i + 1]));
                args.drain(i..i + 2);
            }
            "--set" => {
                set = Some(args[i + 1].clone());
                args.drain(i..i + 2);
            }
            _ => i += 1,
        }
    }
    if args.is_empty() || set.is_some() {
        let file = set
            .map(PathBuf::from)
            .unwrap_or_else(|| repo_root().join("bench/quick-set.txt"));
        let text = std::fs::read_to_string(&file).expect("quick set file");
        args.extend(
            text.lines()
                .map(str::trim)
                .filter(|l| !l.is_empty() && !l.starts_with('#'))
                .map(String::from),
        );
    }
    let known = best_known();
    println!(
        "{:<44} {:>4} {:>6} {:>6} {:>5} {:>6} {:>6} {:>7}  moves tried/improved(+plateau)",
        "instance", "n", "constr", "impr", "best", "ratio", "c_ms", "steps"
    );
    let (mut sum_c, mut sum_i, mut sum_b) = (0usize, 0usize, 0usize);
    for arg in &args {
        let inst = match load(arg) {
            Ok(i) => i,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        let t0 = Instant::now();
        let cached = cache
            .as_ref()
            .map(|d| d.join(format!("{}.seed{seed}.constructed.json", inst.uid)));
        let from_cache = cached
            .as_ref()
            .and_then(|p| std::fs::read_to_string(p).ok())
            .and_then(|t| nonobtuse_model::parse_solution(&t).ok());
        let sol = match from_cache {
            Some(s) => s,
            None => {
                let Some(s) = construct(&inst, seed) else {
                    println!("{:<44} no solution", inst.uid);
                    continue;
                };
                if let Some(p) = &cached {
                    let _ = std::fs::create_dir_all(p.parent().unwrap_or(Path::new(".")));
                    let _ = std::fs::write(p, nonobtuse_model::solution_to_json(&s));
                }
                s
            }
        };
        let construct_ms = t0.elapsed().as_secs_f64() * 1000.0;
        let mut cdt = match cdt_from_solution(&inst, &sol) {
            Ok(c) => c,
            Err(e) => {
                println!("{:<44} warm start failed: {e}", inst.uid);
                continue;
            }
        };
        if cdt.obtuse_count() != 0 {
            println!(
                "{:<44} construction not non-obtuse ({} obtuse)",
                inst.uid,
                cdt.obtuse_count()
            );
            continue;
        }
        let constructed = cdt.steiner_count();
        let mut imp = Improver::new(seed);
        let t1 = Instant::now();
        let c1 = cpu_seconds();
        let elapsed = || {
            if cpu && let (Some(a), Some(b)) = (c1, cpu_seconds()) {
                b - a
            } else {
                t1.elapsed().as_secs_f64()
            }
        };
        // Wall time per move kind (ms).
        let mut kind_ms = [0.0f64; 5];
        while elapsed() < time_s {
            let ts = Instant::now();
            let kind = match imp.step(&mut cdt) {
                MoveOutcome::Idle => break,
                MoveOutcome::Improved { kind, .. }
                | MoveOutcome::Plateau { kind }
                | MoveOutcome::Failed { kind } => kind,
            };
            kind_ms[kind.index()] += ts.elapsed().as_secs_f64() * 1000.0;
        }
        let polished = polish(&mut cdt);
        let improved = cdt.steiner_count();
        let out = solution_from_cdt(&cdt, &inst.uid);
        let report = nonobtuse_verify::verify(&inst, &out);
        if let Some(dir) = &out_dir
            && report.non_obtuse()
        {
            let path = dir.join(format!("{}.solution.json", inst.uid));
            if let Err(e) = std::fs::create_dir_all(dir)
                .and_then(|_| std::fs::write(&path, nonobtuse_model::solution_to_json(&out)))
            {
                eprintln!("{}: {e}", path.display());
            }
        }
        let best = known.get(&inst.uid).copied();
        let st = imp.stats();
        let moves: Vec<String> = MoveKind::ALL
            .iter()
            .map(|k| {
                let i = k.index();
                format!(
                    "{}:{}/{}(+{})@{:.1}s",
                    k.name(),
                    st.tried[i],
                    st.improved[i],
                    st.plateau[i],
                    kind_ms[i] / 1000.0
                )
            })
            .collect();
        let maxbits = cdt
            .steiner_vertices()
            .iter()
            .map(|&v| cdt.point(v).bit_size())
            .max()
            .unwrap_or(0);
        println!(
            "{:<44} {:>4} {:>6} {:>6} {:>5} {:>6} {:>6.0} {:>7}  {} polish={} maxbits={} {}",
            inst.uid,
            inst.points.len(),
            constructed,
            improved,
            best.map(|b| b.to_string()).unwrap_or("-".into()),
            best.map(|b| format!("{:.2}", improved as f64 / b.max(1) as f64))
                .unwrap_or("-".into()),
            construct_ms,
            st.steps,
            moves.join(" "),
            polished,
            maxbits,
            if report.non_obtuse() {
                "verified"
            } else {
                "VERIFY-FAILED"
            }
        );
        sum_c += constructed;
        sum_i += improved;
        sum_b += best.unwrap_or(0);
    }
    println!(
        "total: constructed {sum_c}, improved {sum_i}, best known {sum_b}, ratio {:.3}",
        sum_i as f64 / sum_b.max(1) as f64
    );
}
