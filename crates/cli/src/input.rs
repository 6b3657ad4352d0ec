//! Loading instances and solutions from files, folders and zips (shared by all subcommands).
//!
//! A path may be
//! - a **file**: taken as the requested kind, whatever its name;
//! - a **folder**: searched recursively for `*.instance.json` / `*.solution.json`
//!   (case-insensitive), skipping hidden folders (names starting with `.` or `__`);
//! - a **zip** (`*.zip`): its entries are filtered the same way, like the official zip reader
//!   (subfolders allowed, hidden folders skipped, absolute paths and `..` refused).
//!
//! Nothing here panics on bad input: every unreadable or malformed file becomes an `Err`
//! entry whose message names the problem, next to the file's source name.

use std::io::Read;
use std::path::{Path, PathBuf};

use nonobtuse_model::limits::{MAX_JSON_BYTES, MAX_ZIP_ENTRIES, MAX_ZIP_TOTAL_BYTES};
use nonobtuse_model::{Instance, Solution, parse_instance, parse_solution};

/// Which files to pick from folders and zips.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `*.instance.json`
    Instance,
    /// `*.solution.json`
    Solution,
}

impl Kind {
    fn suffix(self) -> &'static str {
        match self {
            Kind::Instance => ".instance.json",
            Kind::Solution => ".solution.json",
        }
    }

    /// The name ends in this kind's suffix (case-insensitive).
    pub(crate) fn matches(self, name: &str) -> bool {
        name.to_ascii_lowercase().ends_with(self.suffix())
    }
}

/// The text of one file, or why it could not be read. `source` names it for messages:
/// a path, or `archive.zip:entry/path` for zip entries.
pub(crate) struct TextFile {
    pub source: String,
    pub text: Result<String, String>,
}

/// One loaded item with its source name.
pub(crate) type Loaded<T> = (String, Result<T, String>);

/// Loads every instance found under `paths` (see the module docs), in a stable order:
/// paths in the given order, files within a folder or zip sorted by name.
pub(crate) fn load_instances(paths: &[PathBuf]) -> Vec<Loaded<Instance>> {
    load(paths, Kind::Instance, |t| {
        parse_instance(t).map_err(|e| e.to_string())
    })
}

/// Loads every solution found under `paths`; see [`load_instances`].
pub(crate) fn load_solutions(paths: &[PathBuf]) -> Vec<Loaded<Solution>> {
    load(paths, Kind::Solution, |t| {
        parse_solution(t).map_err(|e| e.to_string())
    })
}

fn load<T>(
    paths: &[PathBuf],
    kind: Kind,
    parse: impl Fn(&str) -> Result<T, String>,
) -> Vec<Loaded<T>> {
    let mut out = Vec::new();
    for path in paths {
        let files = gather(path, kind);
        if files.is_empty() {
            // A folder or zip without a single matching file: say so rather than run on
            // nothing (file names must end in the suffix).
            out.push((
                path.display().to_string(),
                Err(format!(
                    "no *{} files found (folders and zips are searched recursively; \
                     hidden folders are skipped)",
                    kind.suffix()
                )),
            ));
        }
        for file in files {
            let item = file.text.and_then(|t| parse(&t));
            out.push((file.source, item));
        }
    }
    out
}

/// The files of `kind` at `path` with their text (see the module docs for how paths are read).
/// A path that does not exist or cannot be read yields one `Err` entry.
pub(crate) fn gather(path: &Path, kind: Kind) -> Vec<TextFile> {
    let source = path.display().to_string();
    if path.is_dir() {
        let mut files = Vec::new();
        walk(path, kind, &mut files);
        files.sort();
        return files
            .into_iter()
            .map(|p| TextFile {
                source: p.display().to_string(),
                text: read_file(&p),
            })
            .collect();
    }
    if !path.exists() {
        return vec![TextFile {
            source,
            text: Err("no such file or folder".to_string()),
        }];
    }
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("zip"))
    {
        return read_zip(path, kind);
    }
    vec![TextFile {
        source,
        text: read_file(path),
    }]
}

/// Hidden folders (`.git`, `__MACOSX`, …) are skipped, as by the official zip reader.
fn is_hidden(name: &str) -> bool {
    name.starts_with('.') || name.starts_with("__")
}

fn walk(dir: &Path, kind: Kind, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let p = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if p.is_dir() {
            if !is_hidden(&name) {
                walk(&p, kind, out);
            }
        } else if kind.matches(&name) {
            out.push(p);
        }
    }
}

fn too_big(what: &str, bytes: impl std::fmt::Display) -> String {
    format!("{what} is {bytes} bytes, more than the {MAX_JSON_BYTES} (64 MiB) accepted")
}

fn read_file(path: &Path) -> Result<String, String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if meta.len() > MAX_JSON_BYTES {
        return Err(too_big("file", meta.len()));
    }
    // Read through a cap too: a pipe or device has no length up front.
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(MAX_JSON_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_JSON_BYTES {
        return Err(too_big("file", format!("more than {MAX_JSON_BYTES}")));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))
}

fn read_zip(path: &Path, kind: Kind) -> Vec<TextFile> {
    let zip_name = path.display().to_string();
    let fail = |msg: String| {
        vec![TextFile {
            source: zip_name.clone(),
            text: Err(msg),
        }]
    };
    let file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) => return fail(e.to_string()),
    };
    let mut archive = match zip::ZipArchive::new(file) {
        Ok(a) => a,
        Err(e) => return fail(format!("not a readable zip: {e}")),
    };
    if archive.len() > MAX_ZIP_ENTRIES {
        return fail(format!(
            "zip has {} entries, more than the {MAX_ZIP_ENTRIES} accepted",
            archive.len()
        ));
    }
    // Uncompressed bytes read so far: entry sizes in a zip can lie, so count what is read.
    let mut total: u64 = 0;
    let mut out = Vec::new();
    for i in 0..archive.len() {
        let mut entry = match archive.by_index(i) {
            Ok(e) => e,
            Err(e) => {
                out.push(TextFile {
                    source: format!("{zip_name}:#{i}"),
                    text: Err(e.to_string()),
                });
                continue;
            }
        };
        let name = entry.name().to_string();
        if entry.is_dir() || !kind.matches(&name) {
            continue;
        }
        let folders: Vec<&str> = name.split('/').collect();
        if folders[..folders.len() - 1].iter().any(|f| is_hidden(f)) {
            continue;
        }
        // Entry names are data too: escaped, so they cannot forge output lines.
        let source = format!("{zip_name}:{}", crate::output::show(&name));
        if entry.enclosed_name().is_none() {
            out.push(TextFile {
                source,
                text: Err("unsafe path in zip (absolute or with ..)".to_string()),
            });
            continue;
        }
        if entry.size() > MAX_JSON_BYTES {
            out.push(TextFile {
                source,
                text: Err(too_big("entry (uncompressed)", entry.size())),
            });
            continue;
        }
        let budget = MAX_ZIP_TOTAL_BYTES - total;
        let mut bytes = Vec::new();
        let read = (&mut entry)
            .take(MAX_JSON_BYTES.min(budget) + 1)
            .read_to_end(&mut bytes);
        total += bytes.len() as u64;
        let text = match read {
            Err(e) => Err(format!("cannot read zip entry: {e}")),
            Ok(_) if bytes.len() as u64 > budget => {
                // A zip bomb, or just too much: stop reading this zip here.
                out.push(TextFile {
                    source,
                    text: Err(format!(
                        "the zip's uncompressed entries add up to more than the \
                         {MAX_ZIP_TOTAL_BYTES} bytes (256 MiB) accepted; the rest of \
                         {zip_name} is not read"
                    )),
                });
                break;
            }
            Ok(_) if bytes.len() as u64 > MAX_JSON_BYTES => Err(too_big(
                "entry (uncompressed)",
                format!("more than {MAX_JSON_BYTES}"),
            )),
            Ok(_) => String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}")),
        };
        out.push(TextFile { source, text });
    }
    out.sort_by(|a, b| a.source.cmp(&b.source));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_are_case_insensitive() {
        assert!(Kind::Solution.matches("dir/X.Solution.JSON"));
        assert!(!Kind::Solution.matches("x.instance.json"));
        assert!(is_hidden("__MACOSX") && is_hidden(".git") && !is_hidden("sub"));
    }

    #[test]
    fn folder_without_matching_files_is_an_error_entry() {
        let dir =
            std::env::temp_dir().join(format!("nonobtuse-no-instances-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A JSON file whose name lacks the suffix is not picked up.
        std::fs::write(dir.join("points.json"), "{}").unwrap();
        let got = load_instances(std::slice::from_ref(&dir));
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].0, dir.display().to_string());
        assert!(
            got[0]
                .1
                .as_ref()
                .unwrap_err()
                .contains("no *.instance.json files"),
            "{:?}",
            got[0].1.as_ref().err()
        );
    }

    #[test]
    fn missing_path_is_an_error_entry() {
        let got = load_instances(&[PathBuf::from("/definitely/not/here.instance.json")]);
        assert_eq!(got.len(), 1);
        assert!(got[0].1.as_ref().unwrap_err().contains("no such file"));
    }
}
