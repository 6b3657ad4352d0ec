//! The `bench` subcommand: solve a set of instances in parallel and compare with the best
//! known Steiner counts (CG:SHOP score included).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use nonobtuse_model::Instance;

use nonobtuse_solver::HistoryPoint;

use crate::input::load_instances;
use crate::interrupt::{self, ClockKind};
use crate::output::{Writer, show};
use crate::solve_cmd::{SolveConfig, check_clock, solve_one};

/// Arguments of `nonobtuse bench`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    nonobtuse bench ../shared/instances/challenge --time 5 --jobs 2\n  \
    nonobtuse bench --set bench/quick-set.txt\n  \
    nonobtuse bench --set bench/quick-set.txt --time 10 --seeds 2 --curve curve.csv\n\n\
    --jobs runs that many instances at once (one thread each); --seeds N gives each instance\n\
    N threads (a portfolio of seeds seed..seed+N-1 exchanging best solutions every --exchange\n\
    seconds), so jobs x seeds threads run at once. Compare runs with the same number of\n\
    threads per core.\n\n\
    Columns: type (family prefix of the uid, for grouping only), n, Steiner points, best known,\n\
    ratio ours/best, time to the first non-obtuse state, total time, verification status,\n\
    CG:SHOP score (0.5 + 0.5 best/ours if non-obtuse, 0.5 * 0.97^obtuse otherwise).\n\n\
    SIGINT/SIGTERM: running searches stop and keep their best (written with --out), no new\n\
    instance starts, the table shows what finished; exit status 130 / 143.")]
pub struct Args {
    /// Instances: files, folders or zips.
    inputs: Vec<PathBuf>,
    /// A set file: one instance uid (or path) per line, `#` starts a comment. Uids are looked
    /// up in --dir.
    #[arg(long)]
    set: Option<PathBuf>,
    /// Folder holding `<uid>.instance.json` for --set. Default: ../shared/instances/challenge
    /// next to the repository.
    #[arg(long)]
    dir: Option<PathBuf>,
    /// Best-known counts (CSV with instance_uid and best_known_steiner columns). Default:
    /// ../shared/reference/best_known.csv relative to the repository root.
    #[arg(long)]
    best: Option<PathBuf>,
    /// Time budget per instance in seconds.
    #[arg(long, default_value_t = 10.0)]
    time: f64,
    /// Instances solved in parallel (one thread each).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Seed of the solver's random number generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Seeded searches per instance (a portfolio, one thread each, exchanging solutions).
    #[arg(long, default_value_t = 1)]
    seeds: usize,
    /// Seconds between exchanges with --seeds > 1.
    #[arg(long, default_value_t = 1.0)]
    exchange: f64,
    /// Portfolio exchange by warm start only (no crossover).
    #[arg(long)]
    no_crossover: bool,
    /// Write the anytime curve (every improvement of the best count) as CSV
    /// `instance_uid,elapsed_ms,steps,best_steiner`, and print the summed best counts at
    /// 1, 2, 5, 10, 20, 30, 60 s … within the budget, and at the budget.
    #[arg(long, value_name = "FILE")]
    curve: Option<PathBuf>,
    /// Also write each verified solution into this folder (named as by `solve`).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// What --time counts: `wall` (elapsed time) or `cpu` (CPU time of each instance's
    /// solving thread, so runs on a loaded machine compare with runs on a quiet one; needs
    /// --seeds 1). The time columns then show CPU seconds.
    #[arg(long, value_enum, default_value_t = ClockKind::Wall)]
    clock: ClockKind,
}

/// The repository root as built (`crates/cli/../..`), used to find the shared data by
/// default; paths are also tried relative to the current folder first.
fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn default_path(rel: &str) -> PathBuf {
    let here = PathBuf::from(rel);
    if here.exists() {
        here
    } else {
        repo_root().join(rel)
    }
}

/// Instance family from `<family>_<n>_<hex>` (also inside longer uids such as
/// `cgshop2025_examples_<family>_<n>_<hex>`); used only to group table rows.
fn family(uid: &str) -> String {
    let parts: Vec<&str> = uid.split('_').collect();
    if parts.len() >= 3 && parts[parts.len() - 2].chars().all(|c| c.is_ascii_digit()) {
        parts[parts.len() - 3].to_string()
    } else {
        "other".to_string()
    }
}

fn read_best(path: &Path) -> Result<BTreeMap<String, usize>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read best-known file {}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| format!("{}: empty file", path.display()))?
        .split(',')
        .map(str::trim)
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("{}: no column {name} in the header", path.display()))
    };
    let (ci, cb) = (col("instance_uid")?, col("best_known_steiner")?);
    let mut out = BTreeMap::new();
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let (Some(uid), Some(b)) = (f.get(ci), f.get(cb)) else {
            return Err(format!("{}:{}: too few columns", path.display(), k + 2));
        };
        let b: usize = b.parse().map_err(|_| {
            format!(
                "{}:{}: best_known_steiner {b:?} is not a count",
                path.display(),
                k + 2
            )
        })?;
        out.insert(uid.to_string(), b);
    }
    Ok(out)
}

fn read_set(path: &Path, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read set file {}: {e}", path.display()))?;
    Ok(text
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(|l| {
            if l.ends_with(".json") || l.contains('/') {
                PathBuf::from(l)
            } else {
                dir.join(format!("{l}.instance.json"))
            }
        })
        .collect())
}

struct Row {
    family: String,
    uid: String,
    n: usize,
    steiner: Option<usize>,
    obtuse: Option<usize>,
    best: Option<usize>,
    first_ms: Option<f64>,
    total_ms: f64,
    status: String,
    ok: bool,
    history: Vec<HistoryPoint>,
}

impl Row {
    /// CG:SHOP score against the best known count; `None` for a non-obtuse solution
    /// without a best-known count.
    fn score(&self) -> Option<f64> {
        match (self.ok, self.obtuse, self.steiner, self.best) {
            (true, Some(0), Some(k), Some(b)) => Some(if k == 0 {
                1.0
            } else {
                0.5 + 0.5 * (b as f64 / k as f64).min(1.0)
            }),
            (true, Some(0), _, None) => None,
            (true, Some(o), _, _) if o > 0 => Some(0.5 * 0.97f64.powi(o as i32)),
            _ => Some(0.0),
        }
    }
}

fn solve_row(
    inst: &Instance,
    best: Option<usize>,
    config: &SolveConfig,
    out: Option<&Writer>,
) -> Row {
    let mut row = Row {
        family: family(&inst.uid),
        uid: show(&inst.uid),
        n: inst.points.len(),
        steiner: None,
        obtuse: None,
        best,
        first_ms: None,
        total_ms: 0.0,
        status: String::new(),
        ok: false,
        history: Vec::new(),
    };
    match solve_one(inst, config, None) {
        Err(e) => row.status = format!("FAIL {e}"),
        Ok(s) => {
            row.steiner = Some(s.report.steiner_points);
            row.obtuse = Some(s.report.obtuse_triangles);
            row.first_ms = s.first_feasible_ms;
            row.total_ms = s.elapsed_ms;
            row.history = s.history;
            row.ok = s.report.valid;
            row.status = if !s.report.valid {
                "FAIL".into()
            } else if s.report.obtuse_triangles > 0 {
                format!("OBTUSE({})", s.report.obtuse_triangles)
            } else {
                "OK".into()
            };
            if let Some(w) = out
                && s.report.valid
                && let Err(e) = w.write(&s.solution)
            {
                eprintln!("error: {}: {e}", show(&inst.uid));
                row.ok = false;
                row.status = "NOT-WRITTEN".into();
            }
        }
    }
    row
}

fn fmt_opt(v: Option<usize>) -> String {
    v.map(|v| v.to_string()).unwrap_or_else(|| "-".into())
}

fn fmt_s(ms: Option<f64>) -> String {
    ms.map(|m| format!("{:.2}", m / 1000.0))
        .unwrap_or_else(|| "-".into())
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

fn print_total(label: &str, rows: &[&Row]) {
    let n: usize = rows.iter().map(|r| r.n).sum();
    let steiner: usize = rows.iter().filter_map(|r| r.steiner).sum();
    let best: usize = rows.iter().filter_map(|r| r.best).sum();
    let ok = rows.iter().filter(|r| r.ok && r.obtuse == Some(0)).count();
    let scores: Vec<f64> = rows.iter().filter_map(|r| r.score()).collect();
    // Rows without a best-known count (and non-obtuse) have no score: leave them out.
    let score = if scores.is_empty() {
        "-".to_string()
    } else {
        format!("{:.2}/{}", scores.iter().sum::<f64>(), scores.len())
    };
    let mut firsts: Vec<f64> = rows.iter().filter_map(|r| r.first_ms).collect();
    let max_first = firsts
        .iter()
        .copied()
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
    let med = median(&mut firsts);
    let ratio = if best > 0 {
        format!("{:.3}", steiner as f64 / best as f64)
    } else {
        "-".into()
    };
    println!(
        "{label:<28} {:>4} inst {n:>6} pts  steiner {steiner:>6}  best {best:>6}  ratio {ratio:>6}  non-obtuse {ok}/{}  first median {}s max {}s  score {score}",
        rows.len(),
        rows.len(),
        fmt_s(med),
        fmt_s(max_first),
    );
}

/// Best count of `row` at `ms` from its curve (`None` before the first non-obtuse state).
fn best_at(row: &Row, ms: f64) -> Option<usize> {
    row.history
        .iter()
        .take_while(|h| h.elapsed_ms <= ms)
        .last()
        .map(|h| h.best_steiner)
}

/// Where the anytime table samples the curve: round times (1, 2, 5, 10, 20, 30, 60 s, …) within
/// the budget, so runs of different budgets share rows, and the budget itself.
fn curve_checkpoints_ms(time_s: f64) -> Vec<f64> {
    const ROUND_S: [f64; 12] = [
        1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0, 1800.0, 3600.0,
    ];
    let mut at: Vec<f64> = ROUND_S
        .iter()
        .filter(|&&t| t < time_s)
        .map(|t| t * 1000.0)
        .collect();
    at.push(time_s * 1000.0);
    at
}

fn write_curve(path: &Path, rows: &[Row], time_s: f64) -> Result<(), String> {
    let mut csv = String::from("instance_uid,elapsed_ms,steps,best_steiner\n");
    for r in rows {
        for h in &r.history {
            csv.push_str(&format!(
                "{},{:.1},{},{}\n",
                r.uid, h.elapsed_ms, h.steps, h.best_steiner
            ));
        }
    }
    crate::output::write_atomic(path, &csv)?;
    println!();
    println!(
        "anytime: instances non-obtuse by time t, the sum of their best Steiner counts, and the \
         score at t (0 for an instance not yet non-obtuse; instances without a best-known count \
         left out)"
    );
    for ms in curve_checkpoints_ms(time_s) {
        let at: Vec<usize> = rows.iter().filter_map(|r| best_at(r, ms)).collect();
        let score: f64 = rows
            .iter()
            .filter_map(|r| {
                let b = r.best?;
                Some(match best_at(r, ms) {
                    Some(0) => 1.0,
                    Some(k) => 0.5 + 0.5 * (b as f64 / k as f64).min(1.0),
                    None => 0.0,
                })
            })
            .sum();
        println!(
            "  t={:>7.2}s  non-obtuse {:>4}/{}  steiner sum {:>7}  score {score:.2}",
            ms / 1000.0,
            at.len(),
            rows.len(),
            at.iter().sum::<usize>()
        );
    }
    println!("curve written to {}", path.display());
    Ok(())
}

pub fn run(args: Args) -> Result<ExitCode, String> {
    if !(args.time > 0.0 && args.time.is_finite()) {
        return Err(format!(
            "--time must be a positive number of seconds, got {}",
            args.time
        ));
    }
    if args.seeds == 0 || args.seeds > 256 {
        return Err(format!(
            "--seeds must be between 1 and 256, got {}",
            args.seeds
        ));
    }
    if !(args.exchange > 0.0 && args.exchange.is_finite()) {
        return Err(format!(
            "--exchange must be a positive number of seconds, got {}",
            args.exchange
        ));
    }
    interrupt::install()?;
    let writer = args.out.as_deref().map(Writer::new).transpose()?;
    let config = SolveConfig {
        jobs: args.seeds,
        exchange_s: args.exchange,
        crossover: !args.no_crossover,
        clock: args.clock,
        ..SolveConfig::timed(args.time, args.seed)
    };
    check_clock(config.clock, config.jobs)?;
    let mut paths = args.inputs.clone();
    if let Some(set) = &args.set {
        let dir = args
            .dir
            .clone()
            .unwrap_or_else(|| default_path("../shared/instances/challenge"));
        paths.extend(read_set(set, &dir)?);
    }
    if paths.is_empty() {
        return Err("give instance files, folders or zips, or --set FILE".into());
    }
    let best_path = args
        .best
        .clone()
        .unwrap_or_else(|| default_path("../shared/reference/best_known.csv"));
    let best = if args.best.is_some() || best_path.exists() {
        read_best(&best_path)?
    } else {
        eprintln!(
            "warning: no best-known file at {}; ratios and scores are left out",
            best_path.display()
        );
        BTreeMap::new()
    };
    let mut instances: Vec<Instance> = Vec::new();
    let mut failed = false;
    for (source, inst) in load_instances(&paths) {
        match inst {
            Ok(i) => instances.push(i),
            Err(e) => {
                eprintln!("error: {source}: {e}");
                failed = true;
            }
        }
    }
    let jobs = args.jobs.max(1).min(instances.len().max(1));
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<Row>>> = Mutex::new((0..instances.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                loop {
                    if interrupt::received().is_some() {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(inst) = instances.get(i) else {
                        break;
                    };
                    let row =
                        solve_row(inst, best.get(&inst.uid).copied(), &config, writer.as_ref());
                    eprintln!(
                        "[{}/{}] {} {} steiner={}",
                        i + 1,
                        instances.len(),
                        row.uid,
                        row.status,
                        fmt_opt(row.steiner)
                    );
                    rows.lock().expect("no panics while holding the lock")[i] = Some(row);
                }
            });
        }
    });
    let rows: Vec<Row> = rows
        .into_inner()
        .expect("threads joined")
        .into_iter()
        .flatten()
        .collect();
    println!(
        "{:<28} {:<45} {:>5} {:>7} {:>6} {:>6} {:>8} {:>8} {:<10} {:>6}",
        "type",
        "instance",
        "n",
        "steiner",
        "best",
        "ratio",
        "first_s",
        "total_s",
        "verified",
        "score"
    );
    for r in &rows {
        let ratio = match (r.steiner, r.best) {
            (Some(s), Some(b)) if b > 0 => format!("{:.3}", s as f64 / b as f64),
            _ => "-".into(),
        };
        println!(
            "{:<28} {:<45} {:>5} {:>7} {:>6} {:>6} {:>8} {:>8.2} {:<10} {:>6}",
            r.family,
            r.uid,
            r.n,
            fmt_opt(r.steiner),
            fmt_opt(r.best),
            ratio,
            fmt_s(r.first_ms),
            r.total_ms / 1000.0,
            r.status,
            r.score()
                .map(|s| format!("{s:.3}"))
                .unwrap_or_else(|| "-".into())
        );
        if !(r.ok && r.obtuse == Some(0)) {
            failed = true;
        }
    }
    println!();
    let mut families: Vec<&str> = rows.iter().map(|r| r.family.as_str()).collect();
    families.sort();
    families.dedup();
    for f in families {
        let group: Vec<&Row> = rows.iter().filter(|r| r.family == f).collect();
        print_total(f, &group);
    }
    print_total("all", &rows.iter().collect::<Vec<_>>());
    if let Some(path) = &args.curve {
        write_curve(path, &rows, args.time)?;
    }
    if let Some(signal) = interrupt::received() {
        eprintln!(
            "stopped by {signal}: {} of {} instances in the table",
            rows.len(),
            instances.len()
        );
        return Ok(ExitCode::from(interrupt::exit_status(signal)));
    }
    Ok(if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn family_prefix() {
        assert_eq!(
            family("simple-polygon-exterior-20_60_8221c868"),
            "simple-polygon-exterior-20"
        );
        assert_eq!(family("cgshop2025_examples_ortho_150_a39ede60"), "ortho");
        assert_eq!(family("weird"), "other");
    }

    #[test]
    fn score_rules() {
        let mut r = Row {
            family: "x".into(),
            uid: "x".into(),
            n: 1,
            steiner: Some(20),
            obtuse: Some(0),
            best: Some(10),
            first_ms: None,
            total_ms: 0.0,
            status: String::new(),
            ok: true,
            history: Vec::new(),
        };
        assert!((r.score().unwrap() - 0.75).abs() < 1e-12);
        r.best = None;
        assert_eq!(r.score(), None);
        r.obtuse = Some(2);
        assert!((r.score().unwrap() - 0.5 * 0.97 * 0.97).abs() < 1e-12);
        r.ok = false;
        assert_eq!(r.score(), Some(0.0));
    }

    /// The curve points (1, 5, 20, 60 s) are rows of a 60 s run; every row lies
    /// within the budget, in order, and the budget itself is the last.
    #[test]
    fn curve_rows_are_round_times_within_the_budget() {
        let s = |t: f64| -> Vec<f64> {
            curve_checkpoints_ms(t)
                .iter()
                .map(|ms| ms / 1000.0)
                .collect()
        };
        assert_eq!(s(60.0), vec![1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0]);
        assert_eq!(s(7.5), vec![1.0, 2.0, 5.0, 7.5]);
        assert_eq!(s(0.5), vec![0.5]);
        for t in [0.1, 1.0, 3.0, 45.0, 90.0, 5000.0] {
            let v = s(t);
            assert!(v.windows(2).all(|w| w[0] < w[1]), "{t}: {v:?}");
            assert_eq!(*v.last().unwrap(), t);
        }
    }
}
