//! The `solve` subcommand: run the solver on instances and write verified solutions.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use nonobtuse_model::{Instance, Solution, solution_to_json};
use nonobtuse_solver::{Clock, Progress, Session, SolverOptions};
use nonobtuse_verify::{Report, verify};

use crate::input::load_instances;

/// Exit code when every instance was solved validly but some solutions still have obtuse
/// triangles.
const EXIT_OBTUSE: u8 = 3;

/// Arguments of `nonobtuse solve`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    nonobtuse solve a.instance.json -o a.solution.json --time 5\n  \
    nonobtuse solve instances/ -o solutions/ --seed 3\n  \
    nonobtuse solve challenge.zip -o out/\n\n\
    Each solution is verified exactly before it is written; one that fails is not written.\n\
    Exit status: 0 if every instance got a verified non-obtuse solution; 1 if any instance\n\
    could not be read or solved, or its solution failed verification; 2 on usage errors;\n\
    3 if all solutions are valid but some still have obtuse triangles (they are written).")]
pub struct Args {
    /// Instances: files, folders or zips.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// Output file (one instance) or folder (created if missing). Default: the current folder.
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Time budget per instance in seconds.
    #[arg(long, default_value_t = 10.0)]
    time: f64,
    /// Seed of the solver's random number generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

/// Wall-clock time for the solver session.
pub(crate) struct WallClock(Instant);

impl WallClock {
    pub(crate) fn start() -> WallClock {
        WallClock(Instant::now())
    }
}

impl Clock for WallClock {
    fn now_ms(&self) -> f64 {
        self.0.elapsed().as_secs_f64() * 1000.0
    }
}

/// The result of solving one instance: the final progress, the best solution and its
/// verification report.
pub(crate) struct Solved {
    pub progress: Progress,
    pub solution: Solution,
    pub report: Report,
}

/// Solves one instance within `time_s` seconds and verifies the best solution.
pub(crate) fn solve_one(instance: &Instance, time_s: f64, seed: u64) -> Result<Solved, String> {
    let options = SolverOptions {
        seed,
        time_limit_ms: time_s * 1000.0,
        max_steps: None,
    };
    let mut session = Session::new(instance, options).map_err(|e| e.to_string())?;
    let clock = WallClock::start();
    loop {
        let p = session.step(&clock, 250.0);
        if p.done {
            break;
        }
    }
    let progress = session.progress();
    let solution = session
        .best_solution()
        .ok_or_else(|| "the solver produced no solution".to_string())?;
    let report = verify(instance, &solution);
    Ok(Solved {
        progress,
        solution,
        report,
    })
}

fn target_path(out: Option<&Path>, uid: &str, many: bool) -> PathBuf {
    let name = format!("{uid}.solution.json");
    match out {
        None => PathBuf::from(name),
        Some(p) if many || p.is_dir() || p.to_string_lossy().ends_with('/') => p.join(name),
        Some(p) => p.to_path_buf(),
    }
}

pub fn run(args: Args) -> Result<ExitCode, String> {
    if !(args.time > 0.0 && args.time.is_finite()) {
        return Err(format!(
            "--time must be a positive number of seconds, got {}",
            args.time
        ));
    }
    let instances = load_instances(&args.inputs);
    if instances.is_empty() {
        return Err("no instance files found".to_string());
    }
    let many = instances.len() > 1;
    if let Some(out) = &args.out
        && (many || out.to_string_lossy().ends_with('/'))
    {
        std::fs::create_dir_all(out)
            .map_err(|e| format!("cannot create output folder {}: {e}", out.display()))?;
    }
    let mut failed = false;
    let mut obtuse_left = false;
    for (source, inst) in instances {
        let inst = match inst {
            Ok(i) => i,
            Err(e) => {
                println!("{source} FAIL {e}");
                failed = true;
                continue;
            }
        };
        for w in &inst.warnings {
            eprintln!("warning: {source}: {w}");
        }
        let solved = match solve_one(&inst, args.time, args.seed) {
            Ok(s) => s,
            Err(e) => {
                println!("{} FAIL {e}", inst.uid);
                failed = true;
                continue;
            }
        };
        let r = &solved.report;
        if !r.valid {
            let first = r
                .errors
                .first()
                .map(|e| e.message.clone())
                .unwrap_or_default();
            println!(
                "{} FAIL solution did not verify ({} issues; first: {first}); not written",
                inst.uid,
                r.errors.len()
            );
            failed = true;
            continue;
        }
        let path = target_path(args.out.as_deref(), &inst.uid, many);
        std::fs::write(&path, solution_to_json(&solved.solution))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let p = &solved.progress;
        let first = p
            .first_feasible_ms
            .map(|ms| format!("{:.2}s", ms / 1000.0))
            .unwrap_or_else(|| "-".into());
        let status = if r.non_obtuse() {
            "OK".to_string()
        } else {
            obtuse_left = true;
            format!("OBTUSE obtuse={}", r.obtuse_triangles)
        };
        println!(
            "{} {status} steiner={} first_non_obtuse={first} time={:.2}s -> {}",
            inst.uid,
            r.steiner_points,
            p.elapsed_ms / 1000.0,
            path.display()
        );
    }
    Ok(if failed {
        ExitCode::FAILURE
    } else if obtuse_left {
        ExitCode::from(EXIT_OBTUSE)
    } else {
        ExitCode::SUCCESS
    })
}
