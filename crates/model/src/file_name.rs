//! File names derived from an `instance_uid`: the one rule shared by the CLI and the browser.
//!
//! An `instance_uid` is data from someone else's file, so it must never choose where a file
//! goes. [`solution_file_name`] turns any uid into a single plain file name that stays in its
//! folder on Linux, macOS and Windows:
//!
//! 1. every character other than ASCII letters, digits, `-`, `_` and `.` becomes `_`
//!    (separators `/` `\`, `:`, control characters, spaces, non-ASCII, …);
//! 2. a `.` that is first, last or next to another `.` becomes `_` (no `..`, no hidden files,
//!    no trailing dots);
//! 3. an empty uid becomes `unnamed`;
//! 4. a name reserved on Windows (`CON`, `PRN`, `AUX`, `NUL`, `COM0`–`COM9`, `LPT0`–`LPT9`,
//!    any case, before the first `.`) gets a leading `_`;
//! 5. a stem longer than [`MAX_STEM_CHARS`] keeps its first characters and ends in `~` plus
//!    16 hex digits of the FNV-1a 64-bit hash of the uid's UTF-8 bytes, so long uids that share
//!    a prefix still get different names.
//!
//! The result is `<stem>.solution.json`. Different uids can still map to one name (`a/b` and
//! `a_b`); writers must detect that in a batch and use [`SafeName::numbered`] for the later
//! ones. The solution file itself keeps the original uid. The test vectors in
//! `tests/fixtures/file-names.json` pin the rule for every implementation.

/// The longest stem kept as it is (the whole name is then at most 128 characters).
pub const MAX_STEM_CHARS: usize = 128 - SOLUTION_SUFFIX.len();

/// What every solution file name ends in.
pub const SOLUTION_SUFFIX: &str = ".solution.json";

/// A file name made from a uid, and why it differs from `<uid>.solution.json` if it does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SafeName {
    /// The stem (name without the suffix).
    pub stem: String,
    /// The full file name, `<stem>.solution.json`.
    pub name: String,
    /// `None` if the name is exactly `<uid>.solution.json`; otherwise what was changed, for a
    /// message to the user.
    pub changed: Option<String>,
}

impl SafeName {
    /// The name for the `k`-th (k ≥ 2) different uid that maps to the same name in one batch:
    /// `<stem>~k.solution.json`.
    pub fn numbered(&self, k: usize) -> String {
        format!("{}~{k}{SOLUTION_SUFFIX}", self.stem)
    }
}

const RESERVED: [&str; 4] = ["CON", "PRN", "AUX", "NUL"];

fn is_reserved(stem: &str) -> bool {
    let head = stem.split('.').next().unwrap_or("").to_ascii_uppercase();
    if RESERVED.contains(&head.as_str()) {
        return true;
    }
    let b = head.as_bytes();
    b.len() == 4 && (head.starts_with("COM") || head.starts_with("LPT")) && b[3].is_ascii_digit()
}

/// FNV-1a, 64 bits: tiny, stable across platforms and versions (unlike `std`'s hasher).
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The stem rule of the module docs (steps 1–5).
fn safe_stem(uid: &str) -> (String, Vec<&'static str>) {
    let mut why = Vec::new();
    let chars: Vec<char> = uid.chars().collect();
    let mut out: Vec<char> = chars
        .iter()
        .map(|&c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out != chars {
        why.push("characters other than A-Z a-z 0-9 . _ - replaced by _");
    }
    let dots_before = out.clone();
    for i in 0..out.len() {
        if dots_before[i] == '.' {
            let first_or_last = i == 0 || i + 1 == out.len();
            let next_to_dot = (i > 0 && dots_before[i - 1] == '.')
                || dots_before.get(i + 1).is_some_and(|&c| c == '.');
            if first_or_last || next_to_dot {
                out[i] = '_';
            }
        }
    }
    if out != dots_before {
        why.push("leading, trailing or repeated dots replaced by _");
    }
    let mut stem: String = out.into_iter().collect();
    if stem.is_empty() {
        why.push("empty uid");
        stem = "unnamed".to_string();
    }
    if is_reserved(&stem) {
        why.push("name reserved on Windows: _ prepended");
        stem.insert(0, '_');
    }
    if stem.chars().count() > MAX_STEM_CHARS {
        why.push("too long: shortened, with a hash of the uid");
        // All ASCII by now, so byte slicing is character slicing.
        let keep = MAX_STEM_CHARS - 17;
        stem = format!("{}~{:016x}", &stem[..keep], fnv1a64(uid.as_bytes()));
    }
    (stem, why)
}

/// The file name of `uid`'s solution (see the module docs for the rule).
pub fn solution_file_name(uid: &str) -> SafeName {
    let (stem, why) = safe_stem(uid);
    SafeName {
        name: format!("{stem}{SOLUTION_SUFFIX}"),
        stem,
        changed: (!why.is_empty()).then(|| why.join("; ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn official_uids_are_kept() {
        for uid in [
            "cgshop2025_examples_ortho_150_a39ede60",
            "simple-polygon-exterior-20_60_8221c868",
            "a.b",
        ] {
            let n = solution_file_name(uid);
            assert_eq!(n.name, format!("{uid}.solution.json"));
            assert_eq!(n.changed, None);
        }
    }

    #[test]
    fn reserved_names() {
        assert!(is_reserved("con") && is_reserved("LPT1.x") && is_reserved("Com9"));
        assert!(!is_reserved("COM10") && !is_reserved("CONSOLE") && !is_reserved("xCON"));
    }

    #[test]
    fn fnv_matches_the_published_vectors() {
        // From the FNV reference test suite.
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn numbered_names_keep_the_suffix() {
        assert_eq!(solution_file_name("a/b").numbered(2), "a_b~2.solution.json");
    }
}
