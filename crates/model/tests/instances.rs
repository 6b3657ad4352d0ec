//! Every official instance loads and validates; hand-made broken ones fail with the right error.

use std::path::{Path, PathBuf};

use nonobtuse_model::{InstanceError, ModelError, instance_to_json, parse_instance};

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn instance_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".instance.json"))
        .collect();
    files.sort();
    files
}

#[test]
fn all_shared_instances_load_and_validate() {
    let fixtures = repo_root().join("tests/fixtures");
    let mut count = 0;
    for sub in ["challenge", "examples"] {
        for path in instance_files(&fixtures.join(sub)) {
            let text = std::fs::read_to_string(&path).unwrap();
            let inst = parse_instance(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(
                inst.warnings.is_empty(),
                "{}: {:?}",
                path.display(),
                inst.warnings
            );
            assert_eq!(
                format!("{}.instance.json", inst.uid),
                path.file_name().unwrap().to_string_lossy()
            );
            // The writer round-trips exactly.
            assert_eq!(parse_instance(&instance_to_json(&inst)).unwrap(), inst);
            count += 1;
        }
    }
    assert_eq!(count, 190);
}

fn bad(name: &str) -> ModelError {
    let path = repo_root().join(format!("tests/fixtures/bad-instances/{name}.instance.json"));
    let text = std::fs::read_to_string(&path).unwrap();
    parse_instance(&text).expect_err(name)
}

fn invalid(name: &str) -> Vec<InstanceError> {
    match bad(name) {
        ModelError::Invalid(v) => v,
        e => panic!("{name}: expected a validation error, got {e}"),
    }
}

#[test]
fn broken_instances_are_rejected_with_the_right_message() {
    let e = invalid("non-simple-boundary");
    assert!(
        matches!(
            &e[..],
            [InstanceError::BoundaryNotSimple {
                edge1: [1, 3],
                edge2: [2, 0],
                ..
            }]
        ),
        "{e:?}"
    );
    assert!(e[0].to_string().contains("meet at (5, 5)"), "{}", e[0]);

    let e = invalid("clockwise-boundary");
    assert!(
        matches!(&e[..], [InstanceError::BoundaryNotCcw { .. }]),
        "{e:?}"
    );
    assert!(e[0].to_string().contains("-200"), "{}", e[0]);

    let e = invalid("crossing-constraints");
    assert!(
        matches!(
            &e[..],
            [InstanceError::ConstraintsCross {
                first: 0,
                second: 1,
                ..
            }]
        ),
        "{e:?}"
    );
    assert!(e[0].to_string().contains("(5, 5)"), "{}", e[0]);

    let e = invalid("constraint-outside-region");
    assert!(
        matches!(
            &e[..],
            [InstanceError::ConstraintOutsideRegion { constraint: 0, .. }]
        ),
        "{e:?}"
    );

    let e = invalid("duplicate-points");
    assert!(
        e.iter().any(|x| matches!(
            x,
            InstanceError::DuplicatePoints {
                first: 2,
                second: 4,
                ..
            }
        )),
        "{e:?}"
    );
    assert!(
        e.iter().any(|x| x
            .to_string()
            .contains("points 2 and 4 are both at (10, 10)")),
        "{e:?}"
    );

    let e = invalid("index-out-of-range");
    assert!(
        matches!(
            &e[..],
            [InstanceError::IndexOutOfRange {
                index: 7,
                num_points: 4,
                ..
            }]
        ),
        "{e:?}"
    );
    assert!(e[0].to_string().contains("region_boundary[3]"), "{}", e[0]);

    let e = bad("malformed-json");
    assert!(matches!(e, ModelError::Syntax { line: 3, .. }), "{e}");

    let e = bad("float-coordinate");
    assert!(
        matches!(
            e,
            ModelError::Number {
                field: "points_x",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("10.5"), "{e}");

    let e = bad("huge-number");
    assert!(
        matches!(
            e,
            ModelError::Number {
                field: "points_x",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("5001 digits"), "{e}");
}
