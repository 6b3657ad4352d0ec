//! The `verify` subcommand: check solutions against their instances, exactly.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

use nonobtuse_model::{Instance, Solution};
use nonobtuse_verify::{Report, verify};
use serde::Serialize;

use crate::input::{load_instances, load_solutions};
use crate::output::show;

/// Exit code when every solution is valid but some have obtuse triangles.
const EXIT_OBTUSE: u8 = 3;

/// Arguments of `nonobtuse verify`.
#[derive(clap::Args)]
pub struct Args {
    /// Instances: a file, a folder or a zip. With a single argument (a folder or a zip),
    /// both instances and solutions are taken from it.
    instances: PathBuf,
    /// Solutions: a file, a folder or a zip. They are matched to instances by
    /// `instance_uid`.
    solutions: Option<PathBuf>,
    /// Print the full reports as JSON instead of one line per solution.
    #[arg(long)]
    json: bool,
    /// Also print every issue of a failing solution, one per line.
    #[arg(long, short)]
    details: bool,
}

/// One solution's outcome, as printed with `--json`.
#[derive(Serialize)]
struct Entry {
    solution: String,
    instance: Option<String>,
    status: &'static str,
    error: Option<String>,
    report: Option<Report>,
}

pub fn run(args: Args) -> Result<ExitCode, String> {
    let single_arg_is_file = args.solutions.is_none()
        && args.instances.is_file()
        && !args
            .instances
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("zip"));
    if single_arg_is_file {
        return Err(format!(
            "{} is a single file: give INSTANCE SOLUTION, or one folder or zip holding both",
            args.instances.display()
        ));
    }
    let sol_path = args
        .solutions
        .clone()
        .unwrap_or_else(|| args.instances.clone());
    let instances = load_instances(std::slice::from_ref(&args.instances));
    let solutions = load_solutions(std::slice::from_ref(&sol_path));
    let mut failed = false;
    let mut by_uid: BTreeMap<String, (String, Instance)> = BTreeMap::new();
    for (source, inst) in instances {
        match inst {
            Ok(inst) => {
                if let Some((first, _)) = by_uid.get(&inst.uid) {
                    eprintln!(
                        "warning: {source}: instance {} already read from {first}; ignored",
                        show(&inst.uid)
                    );
                    continue;
                }
                for w in &inst.warnings {
                    eprintln!("warning: {source}: {w}");
                }
                by_uid.insert(inst.uid.clone(), (source, inst));
            }
            Err(e) => {
                failed = true;
                eprintln!("error: {source}: {e}");
            }
        }
    }
    if solutions.is_empty() {
        return Err(format!(
            "no solutions (*.solution.json) found in {}",
            sol_path.display()
        ));
    }
    // One instance file and one solution file given explicitly: verify them against each
    // other even if the uids differ (the report then says so).
    let single = (by_uid.len() == 1 && solutions.len() == 1 && args.solutions.is_some())
        .then(|| by_uid.values().next().cloned())
        .flatten();

    let mut entries = Vec::new();
    let mut obtuse = false;
    for (source, sol) in solutions {
        let sol: Solution = match sol {
            Ok(s) => s,
            Err(e) => {
                failed = true;
                if !args.json {
                    eprintln!("error: {source}: {e}");
                }
                entries.push(Entry {
                    solution: source,
                    instance: None,
                    status: "error",
                    error: Some(e),
                    report: None,
                });
                continue;
            }
        };
        let found = by_uid
            .get(&sol.instance_uid)
            .cloned()
            .or_else(|| single.clone());
        let Some((inst_source, inst)) = found else {
            failed = true;
            let e = format!("no instance with uid {:?} was given", sol.instance_uid);
            if !args.json {
                println!("{} FAIL {e} ({source})", show(&sol.instance_uid));
            }
            entries.push(Entry {
                solution: source,
                instance: None,
                status: "fail",
                error: Some(e),
                report: None,
            });
            continue;
        };
        let report = verify(&inst, &sol);
        let status = if !report.valid {
            failed = true;
            "fail"
        } else if report.obtuse_triangles > 0 {
            obtuse = true;
            "obtuse"
        } else {
            "ok"
        };
        if !args.json {
            print_line(&show(&sol.instance_uid), &report, args.details);
        }
        entries.push(Entry {
            solution: source,
            instance: Some(inst_source),
            status,
            error: None,
            report: Some(report),
        });
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&entries).map_err(|e| e.to_string())?
        );
    }
    Ok(if failed {
        ExitCode::FAILURE
    } else if obtuse {
        ExitCode::from(EXIT_OBTUSE)
    } else {
        ExitCode::SUCCESS
    })
}

fn print_line(uid: &str, r: &Report, details: bool) {
    if r.valid && r.obtuse_triangles == 0 {
        println!(
            "{uid} OK steiner={} triangles={}",
            r.steiner_points, r.triangles
        );
    } else if r.valid {
        println!(
            "{uid} OBTUSE obtuse={} steiner={} triangles={}",
            r.obtuse_triangles, r.steiner_points, r.triangles
        );
    } else {
        let first = &r.errors[0];
        let more = match r.errors.len() {
            1 => String::new(),
            k => format!(" (+{} more)", k - 1),
        };
        let kind = serde_json::to_value(first.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string));
        println!(
            "{uid} FAIL {}: {}{more}",
            kind.unwrap_or_default(),
            first.message
        );
        if details {
            for e in &r.errors[1..] {
                let kind = serde_json::to_value(e.kind)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string));
                println!("  {}: {}", kind.unwrap_or_default(), e.message);
            }
        }
    }
}
