//! Independent exact verifier of CG:SHOP 2025 solutions.
//!
//! [`verify`] rebuilds the planar graph of a solution from its points and edges plus the
//! instance's boundary and constraint segments (inserted by the verifier itself, like the
//! official one), and checks with exact rational arithmetic everything the official verifier
//! checks (duplicate points, edge indices, triangular faces, dangling edges, holes, isolated
//! points) and more: no crossings, no points inside edges, every boundary and constraint
//! segment covered, nothing outside the region, and triangle areas that add up to the region's
//! area exactly. Every problem is reported, each with indices and a location.
//!
//! [`verify_traced`] also returns what a viewer needs of a valid solution: its triangles with
//! each corner's exact angle class and each edge's kind ([`Triangulation`]), taken from the
//! same face tracing, so the page never traces faces again.
//!
//! This crate depends on `nonobtuse-exact` and `nonobtuse-model` only: the checker shares no
//! code with the solver it checks.
//!
//! ```
//! use nonobtuse_model::{parse_instance, parse_solution};
//! let inst = parse_instance(r#"{"instance_uid": "sq", "num_points": 4,
//!     "points_x": [0, 2, 2, 0], "points_y": [0, 0, 2, 2], "region_boundary": [0, 1, 2, 3],
//!     "num_constraints": 0, "additional_constraints": []}"#)?;
//! let sol = parse_solution(r#"{"content_type": "CG_SHOP_2025_Solution", "instance_uid": "sq",
//!     "steiner_points_x": [], "steiner_points_y": [], "edges": [[0, 2]]}"#)?;
//! let report = nonobtuse_verify::verify(&inst, &sol);
//! assert!(report.valid && report.non_obtuse());
//! assert_eq!(report.triangles, 2);
//! # Ok::<(), nonobtuse_model::ModelError>(())
//! ```

#![deny(rustdoc::broken_intra_doc_links)]
#![warn(missing_docs)]

mod faces;
mod graph;
mod order;
mod region;
mod report;
mod traced;

use nonobtuse_model::{Instance, Solution, validate_instance};

pub use report::{Issue, IssueKind, Location, Report};
pub use traced::{EdgeKind, Triangulation};

/// Verifies `solution` against `instance`; see the crate docs for what is checked.
///
/// Never panics on bad data: an invalid instance yields `invalid_instance` issues, and
/// out-of-range indices in the solution are reported, not followed.
pub fn verify(instance: &Instance, solution: &Solution) -> Report {
    verify_traced(instance, solution).0
}

/// [`verify`], plus the solution's triangles when it is valid (`None` otherwise: the faces of
/// a broken solution are not a triangulation).
pub fn verify_traced(instance: &Instance, solution: &Solution) -> (Report, Option<Triangulation>) {
    let mut report = Report {
        instance_uid: instance.uid.clone(),
        valid: false,
        steiner_points: solution.steiner.len(),
        triangles: 0,
        obtuse_triangles: 0,
        obtuse: Vec::new(),
        errors: Vec::new(),
    };
    if let Err(problems) = validate_instance(instance) {
        report.errors = problems
            .into_iter()
            .map(|p| {
                report::issue(
                    IssueKind::InvalidInstance,
                    format!("instance {}: {p}", instance.uid),
                )
            })
            .collect();
        return (report, None);
    }
    let mut errors = Vec::new();
    if solution.instance_uid != instance.uid {
        errors.push(report::issue(
            IssueKind::WrongUid,
            format!(
                "solution is for instance {:?}, not {:?}",
                solution.instance_uid, instance.uid
            ),
        ));
    }
    let g = graph::build(instance, solution, &mut errors);
    let f = faces::trace(&g);
    let counts = region::check(&g, &f, instance, &mut errors);
    errors.sort_by_key(|e| e.kind);
    report.triangles = counts.triangles;
    report.obtuse_triangles = counts.obtuse.len();
    report.obtuse = counts.obtuse;
    report.valid = errors.is_empty();
    report.errors = errors;
    let traced = report
        .valid
        .then(|| traced::triangulation(&g, counts.faces));
    (report, traced)
}
