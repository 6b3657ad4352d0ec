//! Runs the built `nonobtuse` binary on the fixtures.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn nonobtuse(args: &[&Path]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nonobtuse"))
        .arg("verify")
        .args(args)
        .output()
        .expect("runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn no_panic(out: &Output) {
    let err = text(&out.stderr);
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "nonobtuse-verify-cli-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn valid_pair_prints_ok_and_exits_zero() {
    let f = fixtures();
    let out = nonobtuse(&[
        &f.join("instances/fixture-rect.instance.json"),
        &f.join("solutions/valid-rect-thirds-7-3.solution.json"),
    ]);
    assert_eq!(
        text(&out.stdout).trim(),
        "fixture-rect OK steiner=4 triangles=6"
    );
    assert_eq!(out.status.code(), Some(0));
    no_panic(&out);
}

#[test]
fn broken_solution_fails_with_its_reason() {
    let f = fixtures();
    let out = nonobtuse(&[
        &f.join("instances/fixture-square.instance.json"),
        &f.join("solutions/crossing-edges.solution.json"),
    ]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.starts_with("fixture-square FAIL crossing:"),
        "{stdout}"
    );
    assert!(stdout.contains("(2, 2)"), "{stdout}");
    assert_eq!(out.status.code(), Some(1));
    no_panic(&out);
}

#[test]
fn obtuse_solution_is_marked_and_exits_three() {
    let f = fixtures();
    let out = nonobtuse(&[
        &f.join("instances/fixture-constrained.instance.json"),
        &f.join("solutions/valid-constrained-obtuse.solution.json"),
    ]);
    assert_eq!(
        text(&out.stdout).trim(),
        "fixture-constrained OBTUSE obtuse=4 steiner=0 triangles=6"
    );
    assert_eq!(out.status.code(), Some(3));
}

#[test]
fn malformed_files_give_a_clean_error() {
    let f = fixtures();
    let out = nonobtuse(&[
        &f.join("bad-instances/malformed-json.instance.json"),
        &f.join("solutions/valid-square-diagonal.solution.json"),
    ]);
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("malformed-json.instance.json: JSON syntax error at line 3"),
        "{stderr}"
    );
    assert_ne!(out.status.code(), Some(0));
    no_panic(&out);

    let dir = temp_dir("malformed");
    let bad = dir.join("bad.solution.json");
    std::fs::write(
        &bad,
        b"{\"instance_uid\": \"fixture-square\", \"steiner_points_x\": [1.5]",
    )
    .unwrap();
    let out = nonobtuse(&[&f.join("instances/fixture-square.instance.json"), &bad]);
    let stderr = text(&out.stderr);
    assert!(stderr.contains("bad.solution.json:"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert_eq!(out.status.code(), Some(1));
    no_panic(&out);

    let out = nonobtuse(&[
        &f.join("instances/fixture-square.instance.json"),
        &dir.join("missing.json"),
    ]);
    assert!(
        text(&out.stderr).contains("no such file"),
        "{}",
        text(&out.stderr)
    );
    assert_ne!(out.status.code(), Some(0));
    no_panic(&out);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A zip of instances (in a subfolder, plus a hidden folder that must be skipped) and a folder
/// of solutions, matched by uid; then one zip holding both.
#[test]
fn zip_of_instances_and_folder_of_solutions() {
    let f = fixtures();
    let dir = temp_dir("zip");
    let zip_path = dir.join("instances.zip");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&zip_path).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    for uid in ["fixture-square", "fixture-rect"] {
        zip.start_file(format!("sub/{uid}.INSTANCE.json"), opts)
            .unwrap();
        zip.write_all(&std::fs::read(f.join(format!("instances/{uid}.instance.json"))).unwrap())
            .unwrap();
    }
    zip.start_file("__MACOSX/sub/fixture-square.instance.json", opts)
        .unwrap();
    zip.write_all(b"garbage").unwrap();
    zip.finish().unwrap();

    let sols = dir.join("solutions");
    std::fs::create_dir_all(sols.join(".hidden")).unwrap();
    for name in [
        "valid-square-diagonal",
        "valid-rect-thirds-7-3",
        "t-junction",
    ] {
        std::fs::copy(
            f.join(format!("solutions/{name}.solution.json")),
            sols.join(format!("{name}.solution.json")),
        )
        .unwrap();
    }
    std::fs::write(sols.join(".hidden/x.solution.json"), b"garbage").unwrap();

    let out = nonobtuse(&[&zip_path, &sols]);
    let stdout = text(&out.stdout);
    no_panic(&out);
    let mut lines: Vec<&str> = stdout.lines().collect();
    lines.sort();
    assert_eq!(
        lines,
        [
            "fixture-rect OK steiner=4 triangles=6",
            "fixture-square FAIL t_junction: point 4 at (2, 2) lies inside edge (0, 2)",
            "fixture-square OK steiner=0 triangles=2",
        ],
        "{stdout}\n{}",
        text(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(1));

    // One zip holding instances and solutions.
    let both = dir.join("both.zip");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&both).unwrap());
    zip.start_file("fixture-square.instance.json", opts)
        .unwrap();
    zip.write_all(&std::fs::read(f.join("instances/fixture-square.instance.json")).unwrap())
        .unwrap();
    zip.start_file("out/fixture-square.solution.json", opts)
        .unwrap();
    zip.write_all(
        &std::fs::read(f.join("solutions/valid-square-center-right-triangles.solution.json"))
            .unwrap(),
    )
    .unwrap();
    zip.finish().unwrap();
    let out = nonobtuse(&[&both]);
    assert_eq!(
        text(&out.stdout).trim(),
        "fixture-square OK steiner=1 triangles=4"
    );
    assert_eq!(out.status.code(), Some(0));

    // --json carries the full reports.
    let out = Command::new(env!("CARGO_BIN_EXE_nonobtuse"))
        .args(["verify", "--json"])
        .arg(&both)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v[0]["report"]["triangles"], 4);
    assert_eq!(v[0]["status"], "ok");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn solution_without_its_instance_is_reported() {
    let f = fixtures();
    let out = nonobtuse(&[
        &f.join("instances"),
        &f.join("solutions/wrong-uid.solution.json"),
    ]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("fixture-other FAIL no instance with uid"),
        "{stdout}"
    );
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn a_single_plain_file_is_a_usage_error() {
    let out = nonobtuse(&[&fixtures().join("instances/fixture-square.instance.json")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("give INSTANCE SOLUTION"),
        "{}",
        text(&out.stderr)
    );
    no_panic(&out);
}
