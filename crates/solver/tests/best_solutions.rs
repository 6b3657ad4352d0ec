//! The kept solutions below the best known (`solutions/best/`): every solution there is
//! checked by the independent verifier against its instance (copied next to it) and must
//! use strictly fewer Steiner points than the best known count recorded beside it
//! (`solutions/best/best_known.csv`, rows copied from the CG:SHOP reference).

use std::collections::HashMap;
use std::path::PathBuf;

use nonobtuse_model::{parse_instance, parse_solution};

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../solutions/best")
}

/// uid -> best known Steiner count, from the CSV's `instance_uid` and `best_known_steiner`
/// columns.
fn best_known() -> HashMap<String, usize> {
    let path = dir().join("best_known.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("best_known.csv has no {name} column"))
    };
    let (u, b) = (col("instance_uid"), col("best_known_steiner"));
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[u].to_string(), f[b].parse().expect("a count"))
        })
        .collect()
}

#[test]
fn kept_solutions_verify_and_beat_the_best_known() {
    let best = best_known();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".solution.json"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no solutions in solutions/best");
    let mut uids = Vec::new();
    for f in &files {
        let sol = parse_solution(&std::fs::read_to_string(f).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let ipath = dir()
            .join("instances")
            .join(format!("{}.instance.json", sol.instance_uid));
        let inst = parse_instance(
            &std::fs::read_to_string(&ipath).unwrap_or_else(|e| panic!("{}: {e}", ipath.display())),
        )
        .unwrap();
        let report = nonobtuse_verify::verify(&inst, &sol);
        assert!(
            report.non_obtuse(),
            "{}: valid={} obtuse={} {:?}",
            f.display(),
            report.valid,
            report.obtuse_triangles,
            report.errors.iter().map(|e| &e.message).collect::<Vec<_>>()
        );
        let known = *best
            .get(&sol.instance_uid)
            .unwrap_or_else(|| panic!("{}: no best known count", sol.instance_uid));
        assert!(
            report.steiner_points < known,
            "{}: {} Steiner points, best known {known}",
            sol.instance_uid,
            report.steiner_points
        );
        uids.push(sol.instance_uid.clone());
    }
    // One solution per instance.
    let n = uids.len();
    uids.sort();
    uids.dedup();
    assert_eq!(uids.len(), n, "two solutions for one instance");
}
