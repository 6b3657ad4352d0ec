//! Runs the built `nonobtuse solve` on small challenge instances: warm start round trip,
//! clear errors for broken or foreign `--from` files, and reproducible portfolio runs.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{challenge, nonobtuse, s, text};

fn temp_dir(name: &str) -> PathBuf {
    common::temp_dir_of("solve-cli", name)
}

fn steiner_count(path: &Path) -> usize {
    let sol = nonobtuse_model::parse_solution(&std::fs::read_to_string(path).unwrap()).unwrap();
    sol.steiner.len()
}

fn assert_verifies(instance: &Path, solution: &Path) {
    let out = nonobtuse(&["verify", s(instance), s(solution)]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert!(text(&out.stdout).contains(" OK "), "{}", text(&out.stdout));
}

fn no_panic(out: &Output) {
    let err = text(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn warm_start_round_trip_never_gets_worse() {
    let dir = temp_dir("roundtrip");
    let inst = challenge("simple-polygon_20_0dda68ed");
    let first = dir.join("first.solution.json");
    let out = nonobtuse(&["solve", s(&inst), "-o", s(&first), "--steps", "150"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_verifies(&inst, &first);
    let second = dir.join("second.solution.json");
    let out = nonobtuse(&[
        "solve",
        s(&inst),
        "--from",
        s(&first),
        "-o",
        s(&second),
        "--steps",
        "150",
        "--seed",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("warm start from"));
    assert_verifies(&inst, &second);
    assert!(steiner_count(&second) <= steiner_count(&first));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&second).unwrap()).unwrap();
    assert_eq!(
        meta["meta"]["warm_start_steiner"],
        serde_json::json!(steiner_count(&first))
    );
    assert_eq!(meta["meta"]["seed"], serde_json::json!(3));
    assert_eq!(meta["meta"]["max_steps"], serde_json::json!(150));

    // A folder of solutions is matched by uid: the other instance starts from scratch.
    let sols = dir.join("sols");
    std::fs::create_dir_all(&sols).unwrap();
    std::fs::copy(&second, sols.join("x.solution.json")).unwrap();
    let insts = dir.join("insts");
    std::fs::create_dir_all(&insts).unwrap();
    std::fs::copy(&inst, insts.join("a.instance.json")).unwrap();
    std::fs::copy(
        challenge("ortho_20_5a9e8244"),
        insts.join("b.instance.json"),
    )
    .unwrap();
    let outdir = dir.join("out");
    let out = nonobtuse(&[
        "solve",
        s(&insts),
        "--from",
        s(&sols),
        "-o",
        s(&outdir),
        "--steps",
        "100",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains("simple-polygon_20_0dda68ed: warm start from"),
        "{err}"
    );
    assert!(
        err.contains("ortho_20_5a9e8244: no --from solution with this uid"),
        "{err}"
    );
    let a = outdir.join("simple-polygon_20_0dda68ed.solution.json");
    assert_verifies(&inst, &a);
    assert!(steiner_count(&a) <= steiner_count(&second));
    assert!(outdir.join("ortho_20_5a9e8244.solution.json").exists());
}

#[test]
fn broken_or_foreign_from_file_is_a_clear_error_and_writes_nothing() {
    let dir = temp_dir("broken");
    let inst = challenge("ortho_20_5a9e8244");
    let target = dir.join("out.solution.json");

    // Not JSON at all.
    let broken = dir.join("broken.solution.json");
    std::fs::write(&broken, "{\"content_type\": \"CG_SHOP_2025_Solution\", ").unwrap();
    let out = nonobtuse(&["solve", s(&inst), "--from", s(&broken), "-o", s(&target)]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("broken.solution.json"), "{err}");
    assert!(!target.exists());
    no_panic(&out);

    // A valid solution of another instance.
    let other = dir.join("other.solution.json");
    let out = nonobtuse(&[
        "solve",
        s(&challenge("point-set_20_0c4009d9")),
        "-o",
        s(&other),
        "--steps",
        "500",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let out = nonobtuse(&["solve", s(&inst), "--from", s(&other), "-o", s(&target)]);
    assert_eq!(out.status.code(), Some(1));
    let msg = text(&out.stdout);
    assert!(msg.contains("other.solution.json"), "{msg}");
    assert!(msg.contains("point-set_20_0c4009d9"), "{msg}");
    assert!(msg.contains("not written"), "{msg}");
    assert!(!target.exists());
    no_panic(&out);

    // Right uid, but a Steiner point outside the region.
    let mut sol =
        nonobtuse_model::parse_solution(&std::fs::read_to_string(&other).unwrap()).unwrap();
    sol.instance_uid = "ortho_20_5a9e8244".into();
    sol.steiner = vec![nonobtuse_exact::Point::from_i64(-1_000_000, -1_000_000)];
    sol.edges = vec![[0, 1]];
    let outside = dir.join("outside.solution.json");
    std::fs::write(&outside, nonobtuse_model::solution_to_json(&sol)).unwrap();
    let out = nonobtuse(&["solve", s(&inst), "--from", s(&outside), "-o", s(&target)]);
    assert_eq!(out.status.code(), Some(1));
    let msg = text(&out.stdout);
    assert!(msg.contains("outside.solution.json"), "{msg}");
    assert!(msg.contains("outside the region"), "{msg}");
    assert!(!target.exists());
    no_panic(&out);

    // A missing file.
    let out = nonobtuse(&[
        "solve",
        s(&inst),
        "--from",
        s(&dir.join("missing.solution.json")),
        "-o",
        s(&target),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("missing.solution.json"));
    assert!(!target.exists());
}

#[test]
fn portfolio_with_a_step_budget_gives_identical_files() {
    let dir = temp_dir("portfolio");
    let inst = challenge("point-set_20_0c4009d9");
    let run = |name: &str| {
        let path = dir.join(name);
        let out = nonobtuse(&[
            "solve",
            s(&inst),
            "--jobs",
            "2",
            "--steps",
            "200",
            "--exchange-steps",
            "60",
            "--seed",
            "7",
            "-o",
            s(&path),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        assert_verifies(&inst, &path);
        std::fs::read_to_string(&path).unwrap()
    };
    let a = run("a.solution.json");
    let b = run("b.solution.json");
    assert_eq!(a, b);
    let v: serde_json::Value = serde_json::from_str(&a).unwrap();
    assert_eq!(v["meta"]["jobs"], serde_json::json!(2));
    assert_eq!(v["meta"]["seeds"], serde_json::json!([7, 8]));
    assert_eq!(v["meta"]["max_steps"], serde_json::json!(200));
    assert_eq!(v["meta"]["exchange_steps"], serde_json::json!(60));
    assert!(
        v["meta"]["solver"]
            .as_str()
            .unwrap()
            .starts_with("nonobtuse ")
    );
}

/// The result line and the meta say after how many steps the first non-obtuse state came, and
/// it is that step: a run capped one step earlier still has obtuse triangles (exit 3).
#[test]
fn first_non_obtuse_steps_are_reported_and_exact() {
    let dir = temp_dir("first-steps");
    let inst = challenge("point-set_80_1675b331");
    let run = |steps: u64, name: &str| {
        let out_file = dir.join(name);
        let k = steps.to_string();
        let out = nonobtuse(&[
            "solve",
            s(&inst),
            "-o",
            s(&out_file),
            "--steps",
            &k,
            "--seed",
            "1",
        ]);
        no_panic(&out);
        (out, out_file)
    };
    let (out, file) = run(3000, "full.solution.json");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let line = text(&out.stdout);
    let field = |key: &str| -> String {
        line.split_whitespace()
            .find_map(|w| w.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key} in {line}"))
            .to_string()
    };
    let k: u64 = field("first_steps=").parse().unwrap();
    assert!(field("first_cpu=").ends_with('s'), "{line}");
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(meta["meta"]["first_non_obtuse_steps"], serde_json::json!(k));
    assert!(k >= 1 && k <= meta["meta"]["steps"].as_u64().unwrap());
    let (at, _) = run(k, "at.solution.json");
    assert_eq!(at.status.code(), Some(0), "{}", text(&at.stdout));
    if k > 1 {
        let (before, _) = run(k - 1, "before.solution.json");
        assert_eq!(before.status.code(), Some(3), "{}", text(&before.stdout));
    }
}
