//! The `best` subcommand: keep the best verified solution per instance across runs.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

use nonobtuse_model::{Instance, Solution};
use nonobtuse_verify::verify;

use crate::input::{load_instances, load_solutions};
use crate::output::{Writer, show};

/// Arguments of `nonobtuse best`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    nonobtuse best run1/ run2/ shard-*.zip --instances challenge/ -o best/\n  \
    nonobtuse best new/ --instances challenge.zip -o theirs/      # improve a folder in place\n  \
    nonobtuse best a.solution.json b.solution.json --instances a.instance.json\n\n\
    Every solution is verified exactly against its instance (matched by instance_uid); per\n\
    uid the non-obtuse one with the fewest Steiner points wins. The solutions already in\n\
    the -o folder take part too and win ties, so a rerun changes nothing and a worse run\n\
    never replaces a better file. Winners are written to the -o folder under the shared\n\
    file-name rule (atomically; an existing file is replaced only by a solution of the same\n\
    uid). Without -o only the table is printed.\n\
    Columns: uid, best Steiner count, where it came from, and what changed in the folder\n\
    (new, improved from K, kept).\n\
    Exit status: 0 if every uid got a non-obtuse best and every input was readable; 1 if an\n\
    input could not be read or verified, matched no instance, or a uid has no non-obtuse\n\
    solution; 2 on usage errors.")]
pub struct Args {
    /// Solutions: files, folders or zips (any number).
    #[arg(required = true)]
    solutions: Vec<PathBuf>,
    /// The instances the solutions belong to: files, folders or zips.
    #[arg(long, required = true, num_args = 1..)]
    instances: Vec<PathBuf>,
    /// Folder to keep the best solutions in (created if missing; its solutions take part).
    #[arg(short, long)]
    out: Option<PathBuf>,
}

/// One verified non-obtuse candidate.
struct Candidate {
    steiner: usize,
    source: String,
    solution: Solution,
}

pub fn run(args: Args) -> Result<ExitCode, String> {
    let mut failed = false;
    let mut instances: BTreeMap<String, Instance> = BTreeMap::new();
    for (source, inst) in load_instances(&args.instances) {
        match inst {
            Ok(i) => {
                instances.entry(i.uid.clone()).or_insert(i);
            }
            Err(e) => {
                eprintln!("error: {source}: {e}");
                failed = true;
            }
        }
    }
    // The folder's own solutions first, so they win ties.
    let mut paths = Vec::new();
    let mut current: BTreeMap<String, usize> = BTreeMap::new();
    if let Some(out) = &args.out
        && out.is_dir()
        && std::fs::read_dir(out).is_ok_and(|mut d| d.next().is_some())
    {
        paths.push(out.clone());
    }
    let folder_sources = paths.len();
    paths.extend(args.solutions.iter().cloned());
    let mut best: BTreeMap<String, Candidate> = BTreeMap::new();
    let mut obtuse_only: BTreeMap<String, usize> = BTreeMap::new();
    for (k, path) in paths.iter().enumerate() {
        let in_folder = k < folder_sources;
        for (source, sol) in load_solutions(std::slice::from_ref(path)) {
            let sol = match sol {
                Ok(s) => s,
                Err(e) if in_folder && e.starts_with("no *.solution.json") => continue,
                Err(e) => {
                    eprintln!("error: {source}: {e}");
                    failed = true;
                    continue;
                }
            };
            let uid = sol.instance_uid.clone();
            let Some(inst) = instances.get(&uid) else {
                eprintln!("error: {source}: no instance with uid {}", show(&uid));
                failed = true;
                continue;
            };
            let r = verify(inst, &sol);
            if !r.valid {
                let first = r.first_error();
                eprintln!("error: {source}: does not verify: {first}");
                failed = true;
                continue;
            }
            if r.obtuse_triangles > 0 {
                let o = obtuse_only.entry(uid).or_insert(usize::MAX);
                *o = (*o).min(r.obtuse_triangles);
                continue;
            }
            if in_folder {
                let c = current.entry(uid.clone()).or_insert(usize::MAX);
                *c = (*c).min(r.steiner_points);
            }
            let better = best.get(&uid).is_none_or(|b| r.steiner_points < b.steiner);
            if better {
                best.insert(
                    uid,
                    Candidate {
                        steiner: r.steiner_points,
                        source,
                        solution: sol,
                    },
                );
            }
        }
    }
    let writer = args.out.as_deref().map(Writer::new).transpose()?;
    println!(
        "{:<45} {:>7}  {:<12} source",
        "instance", "steiner", "change"
    );
    let (mut new, mut improved, mut kept) = (0, 0, 0);
    for (uid, c) in &best {
        let change = match current.get(uid) {
            Some(&old) if old <= c.steiner => {
                kept += 1;
                "kept".to_string()
            }
            Some(&old) => {
                improved += 1;
                format!("improved {old}")
            }
            None => {
                new += 1;
                "new".to_string()
            }
        };
        let mut source = c.source.clone();
        if let Some(w) = &writer
            && change != "kept"
        {
            match w.write(&c.solution) {
                Ok(p) => source = format!("{source} -> {}", p.display()),
                Err(e) => {
                    eprintln!("error: {}: {e}", show(uid));
                    failed = true;
                }
            }
        }
        println!("{:<45} {:>7}  {change:<12} {source}", show(uid), c.steiner);
    }
    for (uid, o) in &obtuse_only {
        if !best.contains_key(uid) {
            println!(
                "{:<45} {:>7}  {:<12} only obtuse solutions (fewest obtuse triangles: {o})",
                show(uid),
                "-",
                "none"
            );
            failed = true;
        }
    }
    let verb = if writer.is_some() {
        ""
    } else {
        " (not written: no -o)"
    };
    println!(
        "{} instances: {new} new, {improved} improved, {kept} kept{verb}",
        best.len()
    );
    Ok(if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}
