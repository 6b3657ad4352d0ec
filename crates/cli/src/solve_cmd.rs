//! The `solve` subcommand: run the solver on instances and write verified solutions.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use std::collections::BTreeMap;

use nonobtuse_model::{Instance, Solution, solution_to_json};
use nonobtuse_solver::portfolio::{Portfolio, PortfolioOptions};
use nonobtuse_solver::{Clock, HistoryPoint, Session, SolverOptions};
use nonobtuse_verify::{Report, verify};

use crate::input::{load_instances, load_solutions};

/// Exit code when every instance was solved validly but some solutions still have obtuse
/// triangles.
const EXIT_OBTUSE: u8 = 3;

/// Arguments of `nonobtuse solve`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    nonobtuse solve a.instance.json -o a.solution.json --time 5\n  \
    nonobtuse solve instances/ -o solutions/ --seed 3\n  \
    nonobtuse solve challenge.zip -o out/\n  \
    nonobtuse solve a.instance.json --from a.solution.json -o better.solution.json\n  \
    nonobtuse solve instances/ --from solutions.zip -o out/ --jobs 2\n  \
    nonobtuse solve a.instance.json --jobs 2 --steps 20000 --seed 5 -o a.solution.json\n\n\
    Each solution is verified exactly before it is written; one that fails is not written.\n\
    --from warm-starts from existing solutions (ours or anyone's; only their Steiner points are\n\
    used). A file given with one instance is used for it; otherwise solutions are matched to\n\
    the instances by instance_uid (several for one uid: the one with the fewest Steiner\n\
    points; instances without one start from scratch). An unreadable or unparsable --from file is an error and\n\
    nothing is written; a solution that does not fit its instance (other uid, point outside\n\
    the region, bad index) fails that instance, which is not written.\n\
    With --steps the run is deterministic: the same seed, --jobs and --steps give the same\n\
    file (unless --time is also given and runs out first). With --jobs N > 1 the searches\n\
    use seeds seed..seed+N-1 and exchange their best solutions every --exchange-steps steps\n\
    (with --steps) or every --exchange seconds (wall clock, not reproducible).\n\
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
    /// Time budget per instance in seconds. Default: 10, or none if --steps is given.
    #[arg(long)]
    time: Option<f64>,
    /// Deterministic budget: solver steps per instance (per search with --jobs).
    #[arg(long)]
    steps: Option<u64>,
    /// Seed of the solver's random number generator (first seed with --jobs).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Warm start: a solution file, or a folder/zip of solutions matched by instance_uid.
    #[arg(long, value_name = "SOLUTIONS")]
    from: Option<PathBuf>,
    /// Seeded searches per instance (threads) that exchange their best solutions.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Steps per search between exchanges (with --steps and --jobs > 1).
    #[arg(long, default_value_t = 500)]
    exchange_steps: u64,
    /// Seconds between exchanges (without --steps, with --jobs > 1).
    #[arg(long, default_value_t = 1.0)]
    exchange: f64,
    /// Exchange by warm start only (no disk crossover of the best with a worse search's own).
    #[arg(long)]
    no_crossover: bool,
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

/// How to solve one instance.
#[derive(Clone, Debug)]
pub(crate) struct SolveConfig {
    /// Wall-clock budget in seconds (`None`: unlimited; then `steps` must be set).
    pub time_s: Option<f64>,
    /// Step budget (per search).
    pub steps: Option<u64>,
    /// Seed (of the first search).
    pub seed: u64,
    /// Seeded searches (1: a plain session; more: a portfolio).
    pub jobs: usize,
    /// Steps between exchanges (step budget).
    pub exchange_steps: u64,
    /// Seconds between exchanges (wall clock).
    pub exchange_s: f64,
    /// Disk crossover at exchanges.
    pub crossover: bool,
}

impl SolveConfig {
    /// One search with a wall-clock budget.
    pub(crate) fn timed(time_s: f64, seed: u64) -> SolveConfig {
        SolveConfig {
            time_s: Some(time_s),
            steps: None,
            seed,
            jobs: 1,
            exchange_steps: 500,
            exchange_s: 1.0,
            crossover: true,
        }
    }

    fn time_limit_ms(&self) -> f64 {
        self.time_s.map_or(f64::INFINITY, |t| t * 1000.0)
    }
}

/// The result of solving one instance: the best solution, its verification report, and the
/// anytime curve.
pub(crate) struct Solved {
    pub solution: Solution,
    pub report: Report,
    pub first_feasible_ms: Option<f64>,
    pub elapsed_ms: f64,
    pub history: Vec<HistoryPoint>,
}

/// Solves one instance (from scratch, or from `start`) and verifies the best solution.
pub(crate) fn solve_one(
    instance: &Instance,
    config: &SolveConfig,
    start: Option<&Solution>,
) -> Result<Solved, String> {
    let clock = WallClock::start();
    let (solution, history, first, elapsed) = if config.jobs <= 1 {
        let options = SolverOptions {
            seed: config.seed,
            time_limit_ms: config.time_limit_ms(),
            max_steps: config.steps,
        };
        let mut session = match start {
            Some(s) => Session::from_solution(instance, s, options),
            None => Session::new(instance, options),
        }
        .map_err(|e| e.to_string())?;
        loop {
            let p = session.step(&clock, 250.0);
            if p.done {
                break;
            }
        }
        let mut solution = session
            .best_solution()
            .ok_or_else(|| "the solver produced no solution".to_string())?;
        let mut meta = session.run_meta();
        meta.jobs = Some(1);
        meta.write_to(&mut solution);
        let p = session.progress();
        (
            solution,
            session.history().to_vec(),
            p.first_feasible_ms,
            p.elapsed_ms,
        )
    } else {
        let options = PortfolioOptions {
            seed: config.seed,
            jobs: config.jobs,
            time_limit_ms: config.time_limit_ms(),
            max_steps: config.steps,
            exchange_steps: config.exchange_steps.max(1),
            exchange_ms: config.exchange_s * 1000.0,
            crossover: config.crossover,
        };
        let mut portfolio = Portfolio::new(instance, options, start).map_err(|e| e.to_string())?;
        let solution = portfolio
            .run(&clock)
            .ok_or_else(|| "the solver produced no solution".to_string())?;
        let history = portfolio.history();
        let first = history.first().map(|h| h.elapsed_ms);
        (solution, history, first, clock.now_ms())
    };
    let report = verify(instance, &solution);
    Ok(Solved {
        solution,
        report,
        first_feasible_ms: first,
        elapsed_ms: elapsed,
        history,
    })
}

/// Warm-start solutions by instance uid, with the source each came from.
pub(crate) type Starts = BTreeMap<String, (String, Solution)>;

/// Loads `--from`: one file (used whatever its name), or a folder/zip of `*.solution.json`.
/// Any unreadable or unparsable file is an error naming it. For several solutions of one
/// uid, the one with the fewest Steiner points is kept (the first in name order on ties).
pub(crate) fn load_starts(path: &Path) -> Result<Starts, String> {
    let loaded = load_solutions(&[path.to_path_buf()]);
    let mut out: Starts = BTreeMap::new();
    let mut errors = Vec::new();
    for (source, sol) in loaded {
        match sol {
            Ok(s) => {
                let keep = out
                    .get(&s.instance_uid)
                    .is_none_or(|(_, old)| s.steiner.len() < old.steiner.len());
                if keep {
                    out.insert(s.instance_uid.clone(), (source, s));
                }
            }
            Err(e) => errors.push(format!("--from {source}: {e}")),
        }
    }
    // A folder or zip without solution files is an error entry too (see `input::load`).
    if !errors.is_empty() {
        return Err(errors.join("\n"));
    }
    Ok(out)
}

/// Says on stderr what the verifier thinks of a warm-start solution (it is used anyway as
/// long as its Steiner points fit the instance: the edges are rebuilt).
fn describe_start(instance: &Instance, source: &str, start: &Solution) {
    let r = verify(instance, start);
    let status = if r.non_obtuse() {
        "verifies OK".to_string()
    } else if r.valid {
        format!("valid with {} obtuse triangles", r.obtuse_triangles)
    } else {
        format!(
            "does not verify ({}); its Steiner points are reused, its edges rebuilt",
            r.errors
                .first()
                .map(|e| e.message.clone())
                .unwrap_or_default()
        )
    };
    eprintln!(
        "{}: warm start from {source}: {} Steiner points, {status}",
        instance.uid,
        start.steiner.len()
    );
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
    if let Some(t) = args.time
        && !(t > 0.0 && t.is_finite())
    {
        return Err(format!(
            "--time must be a positive number of seconds, got {t}"
        ));
    }
    if args.steps == Some(0) {
        return Err("--steps must be at least 1".into());
    }
    if args.jobs == 0 || args.jobs > 256 {
        return Err(format!(
            "--jobs must be between 1 and 256, got {}",
            args.jobs
        ));
    }
    if !(args.exchange > 0.0 && args.exchange.is_finite()) {
        return Err(format!(
            "--exchange must be a positive number of seconds, got {}",
            args.exchange
        ));
    }
    let config = SolveConfig {
        time_s: match (args.time, args.steps) {
            (Some(t), _) => Some(t),
            (None, Some(_)) => None,
            (None, None) => Some(10.0),
        },
        steps: args.steps,
        seed: args.seed,
        jobs: args.jobs,
        exchange_steps: args.exchange_steps.max(1),
        exchange_s: args.exchange,
        crossover: !args.no_crossover,
    };
    let starts = match &args.from {
        None => None,
        Some(p) => match load_starts(p) {
            Ok(s) => Some(s),
            Err(e) => {
                eprintln!("error: {e}");
                eprintln!("nothing written");
                return Ok(ExitCode::FAILURE);
            }
        },
    };
    let instances = load_instances(&args.inputs);
    // A --from file given with one instance goes with it (a uid mismatch is then reported
    // as that instance's error); folders and zips, or a file with several instances, are
    // matched by uid.
    let single_from = instances.len() == 1
        && args.from.as_ref().is_some_and(|p| {
            p.is_file() && !p.extension().is_some_and(|e| e.eq_ignore_ascii_case("zip"))
        });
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
    if let Some(starts) = &starts
        && !single_from
    {
        let uids: std::collections::BTreeSet<&str> = instances
            .iter()
            .filter_map(|(_, i)| i.as_ref().ok().map(|i| i.uid.as_str()))
            .collect();
        for (uid, (source, _)) in starts {
            if !uids.contains(uid.as_str()) {
                eprintln!("warning: --from {source}: no instance with uid {uid}; ignored");
            }
        }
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
        let start: Option<&(String, Solution)> = match &starts {
            None => None,
            Some(s) if single_from => s.values().next(),
            Some(s) => s.get(&inst.uid),
        };
        match start {
            Some((from, sol)) => {
                if sol.instance_uid != inst.uid {
                    println!(
                        "{} FAIL --from {from}: the solution is for instance '{}', not '{}'; not written",
                        inst.uid, sol.instance_uid, inst.uid
                    );
                    failed = true;
                    continue;
                }
                describe_start(&inst, from, sol);
            }
            None if starts.is_some() => {
                eprintln!(
                    "{}: no --from solution with this uid; starting from scratch",
                    inst.uid
                );
            }
            None => {}
        }
        let solved = match solve_one(&inst, &config, start.map(|(_, s)| s)) {
            Ok(s) => s,
            Err(e) => {
                let from = start
                    .map(|(f, _)| format!("--from {f}: "))
                    .unwrap_or_default();
                println!("{} FAIL {from}{e}; not written", inst.uid);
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
        let first = solved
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
            solved.elapsed_ms / 1000.0,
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
