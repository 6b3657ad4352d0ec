//! Helpers shared by the solver's integration tests (each test file uses a subset).
#![allow(dead_code)]

use std::path::PathBuf;

use nonobtuse_model::{Instance, Solution, parse_instance};
use nonobtuse_solver::{Session, SolverOptions};

/// A challenge instance copied into `tests/fixtures/challenge` (repository root).
pub fn challenge(uid: &str) -> Instance {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/challenge")
        .join(format!("{uid}.instance.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    parse_instance(&text).unwrap()
}

/// The independent verifier accepts `sol` as valid and non-obtuse, with its Steiner count.
pub fn assert_non_obtuse(instance: &Instance, sol: &Solution) {
    let report = nonobtuse_verify::verify(instance, sol);
    assert!(
        report.non_obtuse(),
        "{}: valid={} obtuse={} errors={:?}",
        instance.uid,
        report.valid,
        report.obtuse_triangles,
        report
            .errors
            .iter()
            .map(|e| e.message.clone())
            .collect::<Vec<_>>()
    );
    assert_eq!(report.steiner_points, sol.steiner.len());
}

/// A session of `instance` from `seed` that ends after `steps` steps (no time limit, so the
/// run is deterministic).
pub fn steps_session(instance: &Instance, seed: u64, steps: u64) -> Session {
    Session::new(
        instance,
        SolverOptions {
            seed,
            time_limit_ms: f64::INFINITY,
            max_steps: Some(steps),
        },
    )
    .unwrap()
}
