//! CG:SHOP 2025 instance and solution files.
//!
//! [`parse_instance`] and [`parse_solution`] read the official JSON formats exactly like the
//! official tools do (coordinates are JSON integers of any length or `"p"` / `"p/q"` strings;
//! floats are refused because they are not exact), and [`instance_to_json`] /
//! [`solution_to_json`] write them back with only the official keys. [`validate_instance`]
//! checks the geometric promises of an instance (simple CCW boundary, constraints inside the
//! region and pairwise non-crossing), reporting every problem with indices and coordinates.
//!
//! ```
//! use nonobtuse_model::{parse_instance, parse_solution, solution_to_json};
//! let inst = parse_instance(r#"{"instance_uid": "t", "num_points": 3,
//!     "points_x": [0, 4, 0], "points_y": [0, 0, 4], "region_boundary": [0, 1, 2],
//!     "num_constraints": 0, "additional_constraints": []}"#)?;
//! assert_eq!(inst.points.len(), 3);
//! let sol = parse_solution(r#"{"content_type": "CG_SHOP_2025_Solution", "instance_uid": "t",
//!     "steiner_points_x": ["7/3"], "steiner_points_y": [1], "edges": [[0, 3]]}"#)?;
//! assert_eq!(sol.steiner[0].to_string(), "(7/3, 1) ≈ (2.333333, 1.000000)");
//! assert!(solution_to_json(&sol).contains(r#""steiner_points_x":["7/3"]"#));
//! # Ok::<(), nonobtuse_model::ModelError>(())
//! ```
//!
//! *See also* [`geom`] for the bounding-box sweep and the fast point-in-polygon test that the
//! validator and the verifier use to avoid all-pairs exact tests.

#![deny(rustdoc::broken_intra_doc_links)]
#![warn(missing_docs)]

mod error;
pub mod file_name;
pub mod geom;
mod json;
pub mod limits;
mod validate;

use nonobtuse_exact::Point;

pub use error::{InstanceError, ModelError};
pub use json::{
    CONTENT_TYPE, instance_to_json, parse_instance, parse_instance_unvalidated, parse_solution,
    solution_to_json,
};
pub use validate::validate_instance;

/// A problem instance: input points, the region boundary and constraint segments.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Instance {
    /// `instance_uid` from the file.
    pub uid: String,
    /// Input points (integers in every official file), index `i` = `(points_x[i], points_y[i])`.
    pub points: Vec<Point>,
    /// Point indices of the boundary polygon, counter-clockwise, first index not repeated.
    pub boundary: Vec<usize>,
    /// Constraint segments as pairs of point indices.
    pub constraints: Vec<[usize; 2]>,
    /// Non-fatal oddities found while reading (e.g. a wrong `num_constraints`).
    pub warnings: Vec<String>,
}

/// A solution: Steiner points and edges of a triangulation of an instance's region.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Solution {
    /// `instance_uid` of the instance this solves.
    pub instance_uid: String,
    /// Steiner points; Steiner point `k` has index `num_points + k` in `edges`.
    pub steiner: Vec<Point>,
    /// Edges as pairs of indices into input points followed by Steiner points.
    pub edges: Vec<[usize; 2]>,
    /// Free-form metadata (solver, seed, parameters).
    pub meta: serde_json::Map<String, serde_json::Value>,
}
