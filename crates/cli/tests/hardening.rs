//! Hostile input and interrupted runs: crafted uids never write outside the output folder and
//! never stop a batch; SIGINT/SIGTERM keep a verified best solution; zip bombs and oversized
//! files are refused with clear errors.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::mpsc;
use std::time::Duration;

mod common;
use common::{challenge, nonobtuse, s, text};

fn temp_dir(name: &str) -> PathBuf {
    common::temp_dir_of("hardening", name)
}

fn no_panic(out: &Output) {
    let err = text(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

/// Every file under `dir`, relative to it.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn crafted_uids_stay_in_the_output_folder_and_the_batch_goes_on() {
    let root = temp_dir("uids");
    let inputs = root.join("in");
    std::fs::create_dir_all(&inputs).unwrap();
    let abs = root.join("abs-target");
    let long = "y".repeat(5000);
    let uids: Vec<String> = vec![
        "../x".into(),
        "../../escaped".into(),
        format!("{}/x", s(&abs)),
        "a/b".into(),
        "a_b".into(),
        String::new(),
        long.clone(),
        "ctl\u{1}\n\u{1b}[31m\t".into(),
        "CON".into(),
    ];
    let base: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(challenge("ortho_10_d2723dcc")).unwrap())
            .unwrap();
    for (i, uid) in uids.iter().enumerate() {
        let mut v = base.clone();
        v["instance_uid"] = serde_json::json!(uid);
        // A broken file in the middle must not stop the batch either.
        std::fs::write(inputs.join(format!("{i}.instance.json")), v.to_string()).unwrap();
    }
    std::fs::write(inputs.join("4b.instance.json"), "{\"instance_uid\": ").unwrap();
    let work = root.join("work");
    let out_dir = work.join("out");
    std::fs::create_dir_all(&work).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_nonobtuse"))
        .current_dir(&work)
        .args(["solve", s(&inputs), "-o", "out", "--steps", "100"])
        .output()
        .unwrap();
    no_panic(&out);
    // The broken file fails the run; everything else is solved and written.
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("4b.instance.json FAIL JSON syntax error"),
        "{stdout}"
    );
    assert_eq!(
        stdout.lines().filter(|l| l.contains(" OK ")).count(),
        uids.len(),
        "{stdout}"
    );
    // Nothing outside out/: not next to it, not above it, not at the absolute path.
    assert!(!abs.exists());
    assert_eq!(
        files_under(&work)
            .iter()
            .filter(|p| !p.starts_with("out"))
            .count(),
        0
    );
    assert_eq!(
        files_under(&root)
            .iter()
            .filter(|p| !p.starts_with("in") && !p.starts_with("work"))
            .count(),
        0,
        "{:?}",
        files_under(&root)
    );
    let written = files_under(&out_dir);
    assert_eq!(written.len(), uids.len(), "{written:?}");
    let mut got_uids = Vec::new();
    for p in &written {
        let name = p.to_str().unwrap();
        assert!(
            p.components().count() == 1 && !name.starts_with('.'),
            "{name}"
        );
        assert!(
            name.len() <= 128 && name.ends_with(".solution.json"),
            "{name}"
        );
        let sol =
            nonobtuse_model::parse_solution(&std::fs::read_to_string(out_dir.join(p)).unwrap())
                .unwrap();
        got_uids.push(sol.instance_uid);
    }
    // Each solution keeps its original uid, and a/b and a_b did not overwrite each other.
    got_uids.sort();
    let mut want = uids.clone();
    want.sort();
    assert_eq!(got_uids, want);
    let err = text(&out.stderr);
    assert!(err.contains("is written as unnamed.solution.json"), "{err}");
    assert!(err.contains("is written as _CON.solution.json"), "{err}");
    assert!(err.contains("already written in this run"), "{err}");
    // A hostile uid cannot forge output lines or send terminal escapes.
    assert!(!stdout.contains('\u{1b}') && !err.contains('\u{1b}'));
    // The folder verifies against the inputs.
    let v = nonobtuse(&["verify", s(&inputs), s(&out_dir)]);
    assert_eq!(
        text(&v.stdout)
            .lines()
            .filter(|l| l.contains(" OK "))
            .count(),
        uids.len(),
        "{}",
        text(&v.stdout)
    );
    std::fs::remove_dir_all(&root).unwrap();
}

/// Starts `solve`, waits (polling its stderr) until a non-obtuse state exists, sends
/// `signal`, and returns the exit status and the output.
fn interrupted_solve(signal: &str, extra: &[&str], out_path: &Path) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_nonobtuse"))
        .args([
            "solve",
            s(&challenge("point-set_80_1675b331")),
            "-o",
            s(out_path),
        ])
        .args(["--time", "3600"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (tx, rx) = mpsc::channel();
    let stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines() {
            let line = line.unwrap();
            if line.contains("non-obtuse after") {
                let _ = tx.send(());
            }
            all.push_str(&line);
            all.push('\n');
        }
        all
    });
    // A bound so a broken build cannot hang the test suite; no timing is asserted.
    let ready = rx.recv_timeout(Duration::from_secs(600));
    assert!(ready.is_ok(), "no non-obtuse state reported");
    assert!(!out_path.exists(), "nothing is written before the end");
    let kill = Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    let mut stdout = String::new();
    std::io::Read::read_to_string(&mut child.stdout.take().unwrap(), &mut stdout).unwrap();
    let stderr = reader.join().unwrap();
    (status.code(), format!("{stdout}{stderr}"))
}

fn assert_verified_non_obtuse(solution: &Path, signal: &str) {
    let out = nonobtuse(&[
        "verify",
        s(&challenge("point-set_80_1675b331")),
        s(solution),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(solution).unwrap()).unwrap();
    assert_eq!(v["meta"]["interrupted"], serde_json::json!(signal));
    // No temporary file is left next to it.
    let dir = solution.parent().unwrap();
    assert_eq!(files_under(dir).len(), 1, "{:?}", files_under(dir));
}

#[test]
fn sigint_keeps_the_verified_best_and_exits_130() {
    let dir = temp_dir("sigint");
    let path = dir.join("best.solution.json");
    let (code, log) = interrupted_solve("INT", &[], &path);
    assert_eq!(code, Some(130), "{log}");
    assert!(log.contains("stopped by SIGINT"), "{log}");
    assert_verified_non_obtuse(&path, "SIGINT");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sigterm_keeps_the_verified_best_and_exits_143() {
    let dir = temp_dir("sigterm");
    let path = dir.join("best.solution.json");
    let (code, log) = interrupted_solve("TERM", &[], &path);
    assert_eq!(code, Some(143), "{log}");
    assert!(log.contains("OK steiner="), "{log}");
    assert_verified_non_obtuse(&path, "SIGTERM");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn oversized_file_is_a_clear_error() {
    let dir = temp_dir("oversized");
    let big = dir.join("big.instance.json");
    let mut f = std::fs::File::create(&big).unwrap();
    let chunk = vec![b' '; 1 << 20];
    for _ in 0..65 {
        f.write_all(&chunk).unwrap();
    }
    drop(f);
    let out = nonobtuse(&[
        "solve",
        s(&big),
        s(&challenge("ortho_10_d2723dcc")),
        "-o",
        s(&dir),
        "--steps",
        "50",
    ]);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("big.instance.json FAIL file is 68157440 bytes, more than the 67108864 (64 MiB) accepted"), "{stdout}");
    // The batch went on.
    assert!(stdout.contains("ortho_10_d2723dcc OK"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn zip_bombs_are_refused_with_clear_errors() {
    let dir = temp_dir("zipbomb");
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(1));
    // Too many entries.
    let many = dir.join("many.zip");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&many).unwrap());
    for i in 0..10_001 {
        zip.start_file(format!("e{i}.txt"), opts).unwrap();
    }
    zip.finish().unwrap();
    // One entry over the per-file cap, then entries adding up to more than 256 MiB.
    let bomb = dir.join("bomb.zip");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&bomb).unwrap());
    let chunk = vec![b' '; 1 << 20];
    let entry = |zip: &mut zip::ZipWriter<std::fs::File>, name: &str, mib: usize| {
        zip.start_file(name, opts).unwrap();
        for _ in 0..mib {
            zip.write_all(&chunk).unwrap();
        }
    };
    entry(&mut zip, "a-huge.instance.json", 65);
    for k in 0..5 {
        entry(&mut zip, &format!("b{k}.instance.json"), 60);
    }
    zip.finish().unwrap();
    assert!(std::fs::metadata(&bomb).unwrap().len() < 4 << 20);

    let out = nonobtuse(&["solve", s(&many), "-o", s(&dir), "--steps", "10"]);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stdout).contains("zip has 10001 entries, more than the 10000 accepted"),
        "{}",
        text(&out.stdout)
    );
    let out = nonobtuse(&["verify", s(&bomb), s(&bomb)]);
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains("a-huge.instance.json: entry (uncompressed) is 68157440 bytes, more than the 67108864 (64 MiB) accepted"),
        "{err}"
    );
    assert!(
        err.contains("b4.instance.json: the zip's uncompressed entries add up to more than the 268435456 bytes (256 MiB) accepted"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
