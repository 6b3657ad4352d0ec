//! Writing solutions: names from the shared rule, no silent overwrites, atomic files.
//!
//! Every solution file whose name comes from an `instance_uid` (`solve`, `bench --out`,
//! `best`) is written by [`Writer`]:
//! - the name is [`solution_file_name`] of the uid (the rule the browser uses too); when it
//!   differs from `<uid>.solution.json`, stderr says so and why;
//! - in one run each name is used once: a later solution that maps to a name already written
//!   (another uid, or the same uid from another file) gets `<stem>~2.solution.json`, `~3`, …;
//! - an existing file is replaced only if it is a solution of the same uid (an earlier run's);
//!   anything else there is kept and the numbered name is used;
//! - [`write_atomic`] writes a temporary file in the same folder and renames it, so a killed
//!   run never leaves a truncated solution.
//!
//! The file keeps the original uid inside its JSON.

use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use nonobtuse_model::file_name::solution_file_name;
use nonobtuse_model::limits::MAX_JSON_BYTES;
use nonobtuse_model::{Solution, parse_solution, solution_to_json};

/// A uid for messages: as it is if plain, else escaped and cut, so a hostile uid cannot
/// forge output lines or send terminal escapes.
pub(crate) fn show(uid: &str) -> String {
    if !uid.is_empty() && uid.len() <= 120 && uid.chars().all(|c| c.is_ascii_graphic() || c == ' ')
    {
        return uid.to_string();
    }
    let quoted = format!("{uid:?}");
    if quoted.chars().count() > 80 {
        let cut: String = quoted.chars().take(60).collect();
        format!("{cut}…\" ({} bytes)", uid.len())
    } else {
        quoted
    }
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `text` to `path` through a temporary file in the same folder and a rename.
pub(crate) fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "solution".into());
    let tmp = dir.join(format!(
        ".{name}.tmp-{}-{}",
        std::process::id(),
        TEMP_COUNTER.fetch_add(1, Ordering::SeqCst)
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot write {}: {e}", path.display())
    })
}

/// The uid of the solution stored at `path`, if it is one we can read.
fn stored_uid(path: &Path) -> Option<String> {
    let f = std::fs::File::open(path).ok()?;
    let mut bytes = Vec::new();
    f.take(MAX_JSON_BYTES).read_to_end(&mut bytes).ok()?;
    parse_solution(std::str::from_utf8(&bytes).ok()?)
        .ok()
        .map(|s| s.instance_uid)
}

/// Writes solutions into one folder (see the module docs). Shared between threads.
pub(crate) struct Writer {
    dir: PathBuf,
    /// File name -> uid written under it in this run.
    used: Mutex<BTreeMap<String, String>>,
}

impl Writer {
    /// A writer into `dir`, created if missing.
    pub(crate) fn new(dir: &Path) -> Result<Writer, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create output folder {}: {e}", dir.display()))?;
        Ok(Writer {
            dir: dir.to_path_buf(),
            used: Mutex::new(BTreeMap::new()),
        })
    }

    /// Picks the file for `uid` (and claims it for this run); messages go to stderr.
    pub(crate) fn claim(&self, uid: &str) -> PathBuf {
        let safe = solution_file_name(uid);
        if let Some(why) = &safe.changed {
            eprintln!(
                "warning: uid {} is written as {} ({why}); the file keeps the uid",
                show(uid),
                safe.name
            );
        }
        let mut used = self.used.lock().expect("no panics while holding the lock");
        for k in 1.. {
            let name = if k == 1 {
                safe.name.clone()
            } else {
                safe.numbered(k)
            };
            if let Some(other) = used.get(&name) {
                let what = if other == uid {
                    "the same uid from another file".to_string()
                } else {
                    format!("uid {}", show(other))
                };
                eprintln!(
                    "warning: {name} is already written in this run for {what}; trying the next name"
                );
                continue;
            }
            let path = self.dir.join(&name);
            if path.exists() && stored_uid(&path).as_deref() != Some(uid) {
                eprintln!(
                    "warning: {} exists and is not a solution of uid {}; kept, trying the next name",
                    path.display(),
                    show(uid)
                );
                continue;
            }
            used.insert(name, uid.to_string());
            return path;
        }
        unreachable!("the loop returns")
    }

    /// Writes `solution` under its uid's name; returns the path written.
    pub(crate) fn write(&self, solution: &Solution) -> Result<PathBuf, String> {
        let path = self.claim(&solution.instance_uid);
        write_atomic(&path, &solution_to_json(solution))?;
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("nonobtuse-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn sol(uid: &str) -> Solution {
        Solution {
            instance_uid: uid.into(),
            ..Solution::default()
        }
    }

    #[test]
    fn colliding_uids_get_numbered_names_and_keep_their_uids() {
        let dir = temp_dir("collide");
        let w = Writer::new(&dir).unwrap();
        let a = w.write(&sol("a/b")).unwrap();
        let b = w.write(&sol("a_b")).unwrap();
        let c = w.write(&sol("a:b")).unwrap();
        assert_eq!(a, dir.join("a_b.solution.json"));
        assert_eq!(b, dir.join("a_b~2.solution.json"));
        assert_eq!(c, dir.join("a_b~3.solution.json"));
        for (p, uid) in [(&a, "a/b"), (&b, "a_b"), (&c, "a:b")] {
            assert_eq!(stored_uid(p).as_deref(), Some(uid));
        }
        // A new run replaces its own uid's file but not another uid's.
        let w = Writer::new(&dir).unwrap();
        assert_eq!(w.write(&sol("a/b")).unwrap(), a);
        assert_eq!(w.write(&sol("a_b")).unwrap(), b);
        std::fs::write(dir.join("x.solution.json"), "not mine").unwrap();
        assert_eq!(w.write(&sol("x")).unwrap(), dir.join("x~2.solution.json"));
        assert_eq!(
            std::fs::read_to_string(dir.join("x.solution.json")).unwrap(),
            "not mine"
        );
        // No temporary files are left behind.
        let names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| !n.contains(".tmp-")), "{names:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn shown_uids_cannot_forge_lines() {
        assert_eq!(show("ortho_10_x"), "ortho_10_x");
        assert_eq!(show("a\nb OK"), "\"a\\nb OK\"");
        assert!(show(&"x".repeat(5000)).contains("5000 bytes"));
        assert!(!show("\u{1b}[31m").contains('\u{1b}'));
    }
}
