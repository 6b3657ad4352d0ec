//! Batch tools: `solve --shard K/N`, `best` across runs, and the GNU parallel recipe
//! (bench/parallel-solve.sh) merged with `best` and checked by the verifier.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{challenge, nonobtuse, s, text};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fixtures() -> PathBuf {
    repo().join("tests/fixtures")
}

const SMALL: [&str; 5] = [
    "ortho_10_d2723dcc",
    "point-set_10_c04b0024",
    "point-set_10_d009159f",
    "ortho_20_5a9e8244",
    "simple-polygon_10_272aa6ea",
];

fn temp_dir(name: &str) -> PathBuf {
    common::temp_dir_of("batch", name)
}

fn small_instances(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    for uid in SMALL {
        std::fs::copy(challenge(uid), dir.join(format!("{uid}.instance.json"))).unwrap();
    }
}

/// uid -> Steiner count of every solution file in `dir`.
fn uids_in(dir: &Path) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let sol = nonobtuse_model::parse_solution(&std::fs::read_to_string(&p).unwrap()).unwrap();
        out.push((sol.instance_uid, sol.steiner.len()));
    }
    out.sort();
    out
}

#[test]
fn shards_are_disjoint_and_cover_every_instance() {
    let dir = temp_dir("shard");
    let inst = dir.join("in");
    small_instances(&inst);
    let mut seen = Vec::new();
    for k in 1..=3 {
        let out = dir.join(format!("k{k}"));
        let shard = format!("{k}/3");
        let r = nonobtuse(&[
            "solve",
            s(&inst),
            "--shard",
            &shard,
            "-o",
            s(&out),
            "--steps",
            "200",
        ]);
        assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));
        assert!(
            text(&r.stderr).contains(&format!("shard {k}/3: ")),
            "{}",
            text(&r.stderr)
        );
        let got = uids_in(&out);
        // Sorted by uid and dealt out in turn: shard sizes differ by at most one.
        assert!((1..=2).contains(&got.len()), "{got:?}");
        seen.extend(got.into_iter().map(|(u, _)| u));
    }
    let n = seen.len();
    let set: BTreeSet<String> = seen.into_iter().collect();
    assert_eq!(n, SMALL.len(), "no instance is solved twice");
    assert_eq!(set, SMALL.iter().map(|u| u.to_string()).collect());
    for bad in ["0/3", "4/3", "1/0", "x", "1/2/3", "-1/2"] {
        let r = nonobtuse(&[
            "solve",
            s(&inst),
            &format!("--shard={bad}"),
            "--steps",
            "10",
        ]);
        assert_eq!(r.status.code(), Some(2), "{bad}");
        assert!(
            text(&r.stderr).contains("--shard takes K/N"),
            "{bad}: {}",
            text(&r.stderr)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn best_keeps_the_fewest_steiner_points_that_verify() {
    let dir = temp_dir("best");
    let sols = fixtures().join("solutions");
    let copy = |to: &Path, names: &[&str]| {
        std::fs::create_dir_all(to).unwrap();
        for n in names {
            let f = format!("{n}.solution.json");
            std::fs::copy(sols.join(&f), to.join(&f)).unwrap();
        }
    };
    let a = dir.join("runA");
    let b = dir.join("runB");
    copy(
        &a,
        &[
            "valid-square-center-right-triangles",
            "valid-rect-thirds-7-3",
        ],
    );
    copy(
        &b,
        &[
            "valid-square-diagonal",
            "crossing-edges",
            "valid-constrained-obtuse",
        ],
    );
    let insts = fixtures().join("instances");
    let out = dir.join("best");

    let r = nonobtuse(&["best", s(&a), "--instances", s(&insts), "-o", s(&out)]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));
    let t = text(&r.stdout);
    assert!(t.contains("2 instances: 2 new, 0 improved, 0 kept"), "{t}");
    assert_eq!(
        uids_in(&out),
        vec![("fixture-rect".into(), 4), ("fixture-square".into(), 1)]
    );

    // runB: a better square (0 Steiner points), a broken one and an obtuse one.
    let r = nonobtuse(&["best", s(&b), "--instances", s(&insts), "-o", s(&out)]);
    assert_eq!(r.status.code(), Some(1), "{}", text(&r.stdout));
    let t = text(&r.stdout);
    assert!(t.contains("improved 1"), "{t}");
    assert!(
        t.contains("fixture-constrained") && t.contains("only obtuse"),
        "{t}"
    );
    assert!(text(&r.stderr).contains("crossing-edges.solution.json: does not verify"));
    assert_eq!(
        uids_in(&out),
        vec![("fixture-rect".into(), 4), ("fixture-square".into(), 0)]
    );

    // A worse run changes nothing; the files stay byte for byte.
    let before = std::fs::read(out.join("fixture-square.solution.json")).unwrap();
    let r = nonobtuse(&["best", s(&a), "--instances", s(&insts), "-o", s(&out)]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));
    assert!(
        text(&r.stdout).contains("0 new, 0 improved, 2 kept"),
        "{}",
        text(&r.stdout)
    );
    assert_eq!(
        std::fs::read(out.join("fixture-square.solution.json")).unwrap(),
        before
    );

    let v = nonobtuse(&["verify", s(&insts), s(&out)]);
    assert_eq!(v.status.code(), Some(0), "{}", text(&v.stdout));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn find_in_path(name: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

#[test]
fn gnu_parallel_recipe_merges_into_verified_solutions() {
    if find_in_path("parallel").is_none() {
        if std::env::var("NONOBTUSE_SKIP_PARALLEL").as_deref() == Ok("1") {
            eprintln!(
                "SKIPPED: GNU parallel not found and NONOBTUSE_SKIP_PARALLEL=1 told setup not \
                 to install it (apt-get install parallel)"
            );
            return;
        }
        panic!("GNU parallel not found: scripts/setup.sh installs Debian's `parallel` package");
    }
    let dir = temp_dir("parallel");
    let inst = dir.join("in");
    small_instances(&inst);
    let best = dir.join("best");
    let r = Command::new("bash")
        .arg(repo().join("bench/parallel-solve.sh"))
        .args([s(&inst), s(&best), "3", "2", "--", "--steps", "200"])
        .env("NONOBTUSE", env!("CARGO_BIN_EXE_nonobtuse"))
        .output()
        .unwrap();
    assert_eq!(
        r.status.code(),
        Some(0),
        "{}\n{}",
        text(&r.stdout),
        text(&r.stderr)
    );
    assert!(
        text(&r.stdout).contains("5 instances: 5 new"),
        "{}",
        text(&r.stdout)
    );
    let runs = dir.join("best.runs");
    for k in 1..=3 {
        assert!(runs.join(format!("shard-{k}")).is_dir());
    }
    let v = nonobtuse(&["verify", s(&inst), s(&best)]);
    assert_eq!(v.status.code(), Some(0), "{}", text(&v.stdout));
    assert_eq!(
        text(&v.stdout)
            .lines()
            .filter(|l| l.contains(" OK "))
            .count(),
        SMALL.len()
    );
    // The Slurm script at least parses.
    let n = Command::new("bash")
        .args(["-n", s(&repo().join("bench/slurm-array.sh"))])
        .status()
        .unwrap();
    assert!(n.success());
    std::fs::remove_dir_all(&dir).unwrap();
}
