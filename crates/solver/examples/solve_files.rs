//! Developer tool: solve instance files and print one line each (no verification; use the
//! CLI `nonobtuse solve` for verified output).
//!
//! `cargo run --release -p nonobtuse-solver --example solve_files -- [--ms T] [--seed N] [-v [--tris]] [--construct] [--svg PREFIX] FILE...`
//!
//! `-v` prints the state after every step; `--tris` adds the obtuse triangles.
//!
//! `--svg PREFIX` writes the final state of each run to `PREFIX<uid>.svg` (obtuse triangles
//! red, Steiner points blue), to look at where a construction stalls.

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
    let mut tris = false;
    let mut svg: Option<String> = None;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--ms" {
            ms = args[i + 1].parse().unwrap();
            args.drain(i..i + 2);
        } else if args[i] == "--seed" {
            seed = args[i + 1].parse().unwrap();
            args.drain(i..i + 2);
        } else if args[i] == "--svg" {
            svg = Some(args[i + 1].clone());
            args.drain(i..i + 2);
        } else if args[i] == "-v" {
            verbose = true;
            args.remove(i);
        } else if args[i] == "--tris" {
            tris = true;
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
                if tris {
                    eprint!("{}", s.debug_obtuse());
                }
            }
            if p.done || (construct_only && p.phase != Phase::Construct) {
                break;
            }
        }
        if let Some(prefix) = &svg {
            let path = std::path::PathBuf::from(format!("{prefix}{}.svg", inst.uid));
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir).unwrap();
            }
            std::fs::write(&path, to_svg(&s.snapshot())).unwrap();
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

/// The snapshot as an SVG drawing (y up), 1000 units wide.
fn to_svg(snap: &nonobtuse_solver::Snapshot) -> String {
    let pos = |v: u32| {
        (
            snap.positions[2 * v as usize],
            snap.positions[2 * v as usize + 1],
        )
    };
    let used: Vec<(f64, f64)> = snap.triangles.iter().map(|&v| pos(v)).collect();
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for &(x, y) in &used {
        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
    }
    let k = 1000.0 / (x1 - x0).max(y1 - y0).max(1e-9);
    let tr = |(x, y): (f64, f64)| ((x - x0) * k + 10.0, (y1 - y) * k + 10.0);
    let mut out = format!(
        "<svg xmlns='http://www.w3.org/2000/svg' width='1020' height='{:.0}' style='background:white'>\n",
        (y1 - y0) * k + 20.0
    );
    for (i, t) in snap.triangles.chunks(3).enumerate() {
        let pts: Vec<String> = t
            .iter()
            .map(|&v| {
                let (x, y) = tr(pos(v));
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let fill = if snap.obtuse[i] > 0 { "#f55" } else { "none" };
        out += &format!(
            "<polygon points='{}' fill='{fill}' stroke='#888' stroke-width='0.4'/>\n",
            pts.join(" ")
        );
    }
    for e in snap.constrained_edges.chunks(2) {
        let (a, b) = (tr(pos(e[0])), tr(pos(e[1])));
        out += &format!(
            "<line x1='{:.2}' y1='{:.2}' x2='{:.2}' y2='{:.2}' stroke='black' stroke-width='1.2'/>\n",
            a.0, a.1, b.0, b.1
        );
    }
    for v in 0..(snap.positions.len() / 2) as u32 {
        let (x, y) = pos(v);
        if x.is_nan() {
            continue;
        }
        let (x, y) = tr((x, y));
        let c = if v < snap.num_input { "black" } else { "#15f" };
        out += &format!("<circle cx='{x:.2}' cy='{y:.2}' r='1.6' fill='{c}'/>\n");
    }
    out + "</svg>\n"
}
