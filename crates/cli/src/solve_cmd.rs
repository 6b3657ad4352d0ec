//! The `solve` subcommand: run the solver on instances and write verified solutions.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use cpu_time::ThreadTime;
use nonobtuse_model::{Instance, Solution, solution_to_json};
use nonobtuse_solver::portfolio::{Portfolio, PortfolioOptions};
use nonobtuse_solver::{HistoryPoint, Session, SolverOptions};
use nonobtuse_verify::{Report, verify};

use crate::input::{Loaded, load_instances, load_solutions};
use crate::interrupt::{self, ClockKind, InterruptClock};
use crate::output::{Writer, show, write_atomic};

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
    Output names come from the uid through the shared file-name rule (unsafe characters,\n\
    `..`, reserved and over-long names are changed, and stderr says so; the file keeps the\n\
    uid); two uids that map to one name get `~2`, `~3`, …; files are written atomically.\n\
    One instance that cannot be read, solved, verified or written never stops the batch.\n\
    SIGINT (Ctrl-C) or SIGTERM: the running search stops within about a second, its best\n\
    state is verified and written, later instances are not started; a second signal ends\n\
    at once.\n\
    Exit status: 0 if every instance got a verified non-obtuse solution; 1 if any instance\n\
    could not be read or solved, or its solution failed verification or could not be\n\
    written; 2 on usage errors; 3 if all solutions are valid but some still have obtuse\n\
    triangles (they are written); 130 after SIGINT, 143 after SIGTERM.")]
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
    /// Solve only the K-th of N slices of the inputs (K is 1-based: 1/4 … 4/4). Instances
    /// are sorted by uid and dealt out in turn, so N runs with K = 1..N cover every instance
    /// once; output always goes to a folder.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// What --time counts: `wall` (elapsed time) or `cpu` (CPU time of the solving thread,
    /// for comparable runs on a loaded machine; needs --jobs 1). Recorded as `meta.clock`.
    #[arg(long, value_enum, default_value_t = ClockKind::Wall)]
    clock: ClockKind,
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
    /// What the time budget counts (CPU time only for one search).
    pub clock: ClockKind,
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
            clock: ClockKind::Wall,
        }
    }

    fn time_limit_ms(&self) -> f64 {
        self.time_s.map_or(f64::INFINITY, |t| t * 1000.0)
    }
}

/// A CPU clock is per thread, and a portfolio's searches run on several threads.
pub(crate) fn check_clock(clock: ClockKind, searches: usize) -> Result<(), String> {
    if clock == ClockKind::Cpu && searches > 1 {
        return Err(format!(
            "--clock cpu counts one thread's CPU time and needs one search per instance; \
             got {searches} searches (use --clock wall with several searches)"
        ));
    }
    Ok(())
}

/// The result of solving one instance: the best solution, its verification report, and the
/// anytime curve.
pub(crate) struct Solved {
    pub solution: Solution,
    pub report: Report,
    pub first_feasible_ms: Option<f64>,
    /// Steps and solver CPU time to the first non-obtuse state (see [`FirstFeasible`]).
    pub first: FirstFeasible,
    pub elapsed_ms: f64,
    pub history: Vec<HistoryPoint>,
}

/// What it took to reach the first non-obtuse state: deterministic steps, and the solving
/// thread's CPU milliseconds (a single session only). Wall time on a loaded
/// machine says little; steps and CPU time do.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct FirstFeasible {
    pub steps: Option<u64>,
    pub cpu_ms: Option<f64>,
}

impl FirstFeasible {
    /// From the anytime curve: its first point is the first non-obtuse state.
    fn from_history(history: &[HistoryPoint], cpu_ms: Option<f64>) -> FirstFeasible {
        FirstFeasible {
            steps: history.first().map(|h| h.steps),
            cpu_ms,
        }
    }

    /// ` first_steps=K first_cpu=Xs ms_per_step=Y` for the result line (`-` where unknown).
    fn log_fields(&self) -> String {
        let steps = self.steps.map_or("-".into(), |k| k.to_string());
        let cpu = self
            .cpu_ms
            .map_or("-".into(), |ms| format!("{:.2}s", ms / 1000.0));
        let per_step = match (self.steps, self.cpu_ms) {
            (Some(k), Some(ms)) if k > 0 => format!("{:.3}", ms / k as f64),
            _ => "-".into(),
        };
        format!(" first_steps={steps} first_cpu={cpu} ms_per_step={per_step}")
    }
}

/// Solves one instance (from scratch, or from `start`) and verifies the best solution.
pub(crate) fn solve_one(
    instance: &Instance,
    config: &SolveConfig,
    start: Option<&Solution>,
) -> Result<Solved, String> {
    // Stops at the first SIGINT/SIGTERM with the best state so far (see `interrupt`).
    let clock = interrupt::start_clock(config.clock);
    let (mut solution, history, first, first_work, elapsed) = if config.jobs <= 1 {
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
        let mut told = false;
        let cpu_start = ThreadTime::now();
        let mut first_cpu = None;
        loop {
            // One step per call until the first non-obtuse state, so that the CPU time read
            // after it is that state's (slices only group steps: the run is the same).
            let slice = if first_cpu.is_some() { 250.0 } else { 0.0 };
            let p = session.step(&clock, slice);
            if first_cpu.is_none() && p.first_feasible_ms.is_some() {
                first_cpu = Some(cpu_start.elapsed().as_secs_f64() * 1000.0);
            }
            if !told && let Some(k) = p.best_steiner {
                // Tells a watcher (or a test) that a signal from now on keeps a non-obtuse result.
                eprintln!(
                    "{}: non-obtuse after {:.2}s ({k} Steiner points), searching on",
                    show(&instance.uid),
                    clock.real_ms() / 1000.0
                );
                told = true;
            }
            // The +∞ clock ends a step at once; stop explicitly too, because a step that
            // starts after the signal measures ∞ - ∞ and would not stop the session.
            if p.done || interrupt::received().is_some() {
                session.stop();
                break;
            }
        }
        let mut solution = session
            .best_solution()
            .ok_or_else(|| "the solver produced no solution".to_string())?;
        let mut meta = session.run_meta();
        meta.jobs = Some(1);
        meta.write_to(&mut solution);
        let first = FirstFeasible::from_history(session.history(), first_cpu);
        if let Some(k) = first.steps {
            // Deterministic (unlike the CPU time), so `--steps` runs still give equal files.
            solution
                .meta
                .insert("first_non_obtuse_steps".into(), serde_json::Value::from(k));
        }
        let p = session.progress();
        (
            solution,
            session.history().to_vec(),
            p.first_feasible_ms,
            first,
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
        // The clock reads +∞ after a signal; the explicit stop also ends a crossover or a
        // step-capped round that began before it. Wall time: its threads share one clock
        // (`check_clock` refuses a CPU clock here).
        let wall = InterruptClock::start();
        let solution = portfolio
            .run(&wall, &|| interrupt::received().is_some())
            .ok_or_else(|| "the solver produced no solution".to_string())?;
        let history = portfolio.history();
        let first = history.first().map(|h| h.elapsed_ms);
        let work = FirstFeasible::from_history(&history, None);
        (solution, history, first, work, clock.real_ms())
    };
    // After a signal the clock read +∞: put real times back.
    let real = clock.real_ms();
    let finite = |ms: f64| if ms.is_finite() { ms } else { real };
    let mut history = history;
    for h in &mut history {
        h.elapsed_ms = finite(h.elapsed_ms);
    }
    let first = first.map(finite);
    let elapsed = finite(elapsed);
    if config.clock == ClockKind::Cpu {
        solution
            .meta
            .insert("clock".into(), serde_json::Value::from(config.clock.name()));
    }
    if let Some(signal) = interrupt::received() {
        solution
            .meta
            .insert("interrupted".into(), serde_json::Value::from(signal));
    }
    let report = verify(instance, &solution);
    Ok(Solved {
        solution,
        report,
        first_feasible_ms: first,
        first: first_work,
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
            r.first_error()
        )
    };
    eprintln!(
        "{}: warm start from {source}: {} Steiner points, {status}",
        show(&instance.uid),
        start.steiner.len()
    );
}

/// `--shard K/N`: 1-based K of N.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shard {
    pub k: usize,
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard takes K/N with 1 <= K <= N (K is 1-based), got {s:?}");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

/// The K-th of N slices of `items`: sorted by instance uid (unreadable files by their path),
/// ties by path, then every N-th item starting at the K-th. The same inputs give the same
/// slices on every machine, however the files are laid out, and the slices are disjoint and
/// cover everything.
pub(crate) fn take_shard<T>(
    items: Vec<Loaded<T>>,
    uid: impl Fn(&T) -> &str,
    shard: Shard,
) -> Vec<Loaded<T>> {
    let mut keyed: Vec<(String, Loaded<T>)> = items
        .into_iter()
        .map(|(source, item)| {
            let key = match &item {
                Ok(t) => uid(t).to_string(),
                Err(_) => source.clone(),
            };
            (key, (source, item))
        })
        .collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0).then_with(|| a.1.0.cmp(&b.1.0)));
    keyed
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % shard.n == shard.k - 1)
        .map(|(_, (_, item))| item)
        .collect()
}

/// Where solutions go: one named file, or a folder through the shared [`Writer`].
enum Target {
    File(PathBuf),
    Folder(Writer),
}

impl Target {
    fn write(&self, solution: &Solution) -> Result<PathBuf, String> {
        match self {
            Target::File(p) => {
                write_atomic(p, &solution_to_json(solution))?;
                Ok(p.clone())
            }
            Target::Folder(w) => w.write(solution),
        }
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
    interrupt::install()?;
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
        clock: args.clock,
    };
    check_clock(config.clock, config.jobs)?;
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
    let mut instances = load_instances(&args.inputs);
    if instances.is_empty() {
        return Err("no instance files found".to_string());
    }
    if let Some(shard) = args.shard {
        let total = instances.len();
        instances = take_shard(instances, |i: &Instance| i.uid.as_str(), shard);
        eprintln!(
            "shard {}/{}: {} of {total} instance files",
            shard.k,
            shard.n,
            instances.len()
        );
    }
    // A --from file given with one instance goes with it (a uid mismatch is then reported
    // as that instance's error); folders and zips, or a file with several instances, are
    // matched by uid.
    let single_from = instances.len() == 1
        && args.from.as_ref().is_some_and(|p| {
            p.is_file() && !p.extension().is_some_and(|e| e.eq_ignore_ascii_case("zip"))
        });
    // One named file only for one instance given as a file; a shard always writes a folder.
    let to_folder = instances.len() > 1 || args.shard.is_some();
    let target = match &args.out {
        Some(p) if !to_folder && !p.is_dir() && !p.to_string_lossy().ends_with('/') => {
            Target::File(p.clone())
        }
        Some(p) => Target::Folder(Writer::new(p)?),
        None => Target::Folder(Writer::new(Path::new("."))?),
    };
    if let Some(starts) = &starts
        && !single_from
    {
        let uids: std::collections::BTreeSet<&str> = instances
            .iter()
            .filter_map(|(_, i)| i.as_ref().ok().map(|i| i.uid.as_str()))
            .collect();
        for (uid, (source, _)) in starts {
            if !uids.contains(uid.as_str()) {
                eprintln!(
                    "warning: --from {source}: no instance with uid {}; ignored",
                    show(uid)
                );
            }
        }
    }
    let mut failed = false;
    let mut obtuse_left = false;
    let mut skipped = 0;
    for (source, inst) in instances {
        if interrupt::received().is_some() {
            skipped += 1;
            continue;
        }
        let inst = match inst {
            Ok(i) => i,
            Err(e) => {
                println!("{source} FAIL {e}");
                failed = true;
                continue;
            }
        };
        let uid = show(&inst.uid);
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
                        "{uid} FAIL --from {from}: the solution is for instance {}, not {uid}; not written",
                        show(&sol.instance_uid)
                    );
                    failed = true;
                    continue;
                }
                describe_start(&inst, from, sol);
            }
            None if starts.is_some() => {
                eprintln!("{uid}: no --from solution with this uid; starting from scratch");
            }
            None => {}
        }
        let solved = match solve_one(&inst, &config, start.map(|(_, s)| s)) {
            Ok(s) => s,
            Err(e) => {
                let from = start
                    .map(|(f, _)| format!("--from {f}: "))
                    .unwrap_or_default();
                println!("{uid} FAIL {from}{e}; not written");
                failed = true;
                continue;
            }
        };
        let r = &solved.report;
        if !r.valid {
            let first = r.first_error();
            println!(
                "{uid} FAIL solution did not verify ({} issues; first: {first}); not written",
                r.errors.len()
            );
            failed = true;
            continue;
        }
        let path = match target.write(&solved.solution) {
            Ok(p) => p,
            Err(e) => {
                // One unwritable file never stops the batch.
                println!("{uid} FAIL {e}");
                failed = true;
                continue;
            }
        };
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
        let cut = solved
            .solution
            .meta
            .get("interrupted")
            .and_then(|v| v.as_str())
            .map(|s| format!(" (stopped by {s})"))
            .unwrap_or_default();
        println!(
            "{uid} {status} steiner={} first_non_obtuse={first}{} time={:.2}s -> {}{cut}",
            r.steiner_points,
            solved.first.log_fields(),
            solved.elapsed_ms / 1000.0,
            path.display()
        );
    }
    if let Some(signal) = interrupt::received() {
        eprintln!(
            "stopped by {signal}: the best verified solution of the running instance was written; \
             {skipped} instance(s) not started"
        );
        return Ok(ExitCode::from(interrupt::exit_status(signal)));
    }
    Ok(if failed {
        ExitCode::FAILURE
    } else if obtuse_left {
        ExitCode::from(EXIT_OBTUSE)
    } else {
        ExitCode::SUCCESS
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A signal that arrives before a session's next step (the clock then reads +∞ at the
    /// start and the end of the step) still stops the search and keeps its best. This test
    /// signals its own process, so nothing else in this binary may depend on signals.
    #[test]
    fn a_signal_before_the_next_step_stops_the_search() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/fixtures/challenge/point-set_80_1675b331.instance.json");
        let inst =
            nonobtuse_model::parse_instance(&std::fs::read_to_string(path).unwrap()).unwrap();
        interrupt::install().unwrap();
        let kill = std::process::Command::new("kill")
            .args(["-TERM", &std::process::id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        // The handler runs asynchronously: wait until it has (a bound, not a timing assertion).
        for _ in 0..1000 {
            if interrupt::received().is_some() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        assert_eq!(interrupt::received(), Some("SIGTERM"));
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let config = SolveConfig::timed(3600.0, 1);
            let _ = tx.send(solve_one(&inst, &config, None).map(|s| s.solution.meta));
        });
        let meta = rx
            .recv_timeout(std::time::Duration::from_secs(300))
            .expect("the search stops after a signal")
            .unwrap();
        assert_eq!(meta["interrupted"], serde_json::json!("SIGTERM"));
    }
}
