//! Helpers shared by the CLI's integration tests (each test file uses a subset).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A challenge instance file of the repository's fixtures (`tests/fixtures/challenge`).
pub fn challenge(uid: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/challenge")
        .join(format!("{uid}.instance.json"))
}

/// Runs the built `nonobtuse` binary.
pub fn nonobtuse(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nonobtuse"))
        .args(args)
        .output()
        .expect("runs")
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A fresh, empty folder `nonobtuse-<group>-<pid>-<name>` in the system's temporary folder.
pub fn temp_dir_of(group: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nonobtuse-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A path as `&str` for an argument list.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
