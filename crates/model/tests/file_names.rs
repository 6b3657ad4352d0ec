//! The shared file-name rule: the vectors in tests/fixtures/file-names.json (also checked by
//! the web app through wasm) and properties that hold for any uid.

use std::path::{Component, Path};

use nonobtuse_model::file_name::{SOLUTION_SUFFIX, solution_file_name};
use proptest::prelude::*;

/// A name is safe if it is one normal path component that cannot escape or hide.
fn assert_safe(uid: &str, name: &str) {
    let comps: Vec<Component> = Path::new(name).components().collect();
    assert!(
        matches!(comps[..], [Component::Normal(_)]),
        "{uid:?} -> {name:?} is not one plain component"
    );
    assert!(name.ends_with(SOLUTION_SUFFIX), "{name:?}");
    assert!(name.len() <= 128, "{uid:?} -> {} chars", name.len());
    assert!(!name.starts_with('.') && !name.contains(".."), "{name:?}");
    assert!(
        name.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"._-~".contains(&b)),
        "{name:?}"
    );
    let head = name.split('.').next().unwrap().to_ascii_uppercase();
    let reserved = ["CON", "PRN", "AUX", "NUL"].contains(&head.as_str())
        || (head.len() == 4
            && (head.starts_with("COM") || head.starts_with("LPT"))
            && head.as_bytes()[3].is_ascii_digit());
    assert!(!reserved, "{name:?} is reserved on Windows");
}

#[test]
fn the_shared_vectors() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/file-names.json");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let vectors = v["vectors"].as_array().unwrap();
    assert!(vectors.len() >= 30);
    for t in vectors {
        let uid = t["uid"].as_str().unwrap();
        let got = solution_file_name(uid);
        assert_eq!(got.name, t["name"].as_str().unwrap(), "uid {uid:?}");
        assert_eq!(
            got.changed.is_some(),
            t["changed"].as_bool().unwrap(),
            "uid {uid:?}: {:?}",
            got.changed
        );
        assert_eq!(got.name, format!("{}{SOLUTION_SUFFIX}", got.stem));
        assert_safe(uid, &got.name);
    }
}

#[test]
fn long_uids_with_one_prefix_get_different_names() {
    let a = solution_file_name(&format!("{}a", "x".repeat(5000)));
    let b = solution_file_name(&format!("{}b", "x".repeat(5000)));
    assert_ne!(a.name, b.name);
    assert!(a.changed.unwrap().contains("too long"));
}

proptest! {
    #[test]
    fn any_uid_gives_a_safe_name(uid in any::<String>()) {
        let got = solution_file_name(&uid);
        assert_safe(&uid, &got.name);
        prop_assert_eq!(got.changed.is_none(), got.name == format!("{uid}{SOLUTION_SUFFIX}"));
    }

    #[test]
    fn path_like_uids_give_safe_names(parts in proptest::collection::vec(
        prop_oneof![Just("..".to_string()), Just(".".to_string()), Just("".to_string()),
                    Just("CON".to_string()), Just("a b".to_string()), "[a-z]{0,3}"], 0..8),
        sep in prop_oneof![Just("/"), Just("\\"), Just(":"), Just("\u{0}")]) {
        let uid = parts.join(sep);
        assert_safe(&uid, &solution_file_name(&uid).name);
    }
}
