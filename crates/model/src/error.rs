//! Errors of reading and validating files. Every message says what is wrong and where.

use nonobtuse_exact::{BigRational, Point};
use num_traits::ToPrimitive;
use thiserror::Error;

/// Why a file could not be read as an instance or a solution.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// The text is not JSON.
    #[error("JSON syntax error at line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What the JSON parser expected.
        message: String,
    },
    /// Valid JSON, but a key is missing or a value has the wrong type.
    #[error("schema error at line {line}, column {column}: {message}")]
    Schema {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What is wrong (names the key when the JSON parser knows it).
        message: String,
    },
    /// A coordinate is not an exact number.
    #[error("{field}[{index}]: {message}")]
    Number {
        /// Key of the coordinate array.
        field: &'static str,
        /// Position in that array.
        index: usize,
        /// What is wrong with the value.
        message: String,
    },
    /// Two arrays that must have equal lengths do not.
    #[error("`{field}` has {found} entries but {expected_from} says {expected}")]
    Length {
        /// The array whose length is off.
        field: &'static str,
        /// Its length.
        found: usize,
        /// The key or array it must agree with.
        expected_from: &'static str,
        /// The length that key or array gives.
        expected: usize,
    },
    /// `content_type` is present but is not the official value.
    #[error("content_type is {found:?}, expected \"CG_SHOP_2025_Solution\"")]
    ContentType {
        /// The value found.
        found: String,
    },
    /// The text is longer than [`crate::limits::MAX_JSON_BYTES`].
    #[error("file is {bytes} bytes, more than the {limit} accepted (64 MiB)")]
    TooLarge {
        /// Its length.
        bytes: u64,
        /// The cap.
        limit: u64,
    },
    /// The instance is well-formed but geometrically invalid.
    #[error("invalid instance: {}", join(.0))]
    Invalid(Vec<InstanceError>),
}

fn join(errors: &[InstanceError]) -> String {
    const SHOWN: usize = 5;
    let mut parts: Vec<String> = errors.iter().take(SHOWN).map(|e| e.to_string()).collect();
    if errors.len() > SHOWN {
        parts.push(format!("and {} more", errors.len() - SHOWN));
    }
    parts.join("; ")
}

fn approx(r: &BigRational) -> f64 {
    r.to_f64().unwrap_or(f64::NAN)
}

/// A geometric or index problem of an instance, found by [`crate::validate_instance`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InstanceError {
    /// An index does not name an input point.
    #[error("{location} = {index} is out of range (num_points = {num_points})")]
    IndexOutOfRange {
        /// Where the index is, e.g. `region_boundary[4]` or `additional_constraints[2][1]`.
        location: String,
        /// The index.
        index: usize,
        /// Number of input points.
        num_points: usize,
    },
    /// A polygon needs at least three vertices.
    #[error("region_boundary has {count} vertices, at least 3 are needed")]
    TooFewBoundaryVertices {
        /// Number of boundary vertices.
        count: usize,
    },
    /// A point index appears twice in the boundary cycle.
    #[error("region_boundary repeats point {index} (positions {first} and {second})")]
    RepeatedBoundaryIndex {
        /// The repeated point index.
        index: usize,
        /// First position.
        first: usize,
        /// Second position.
        second: usize,
    },
    /// Two input points have the same coordinates.
    #[error("points {first} and {second} are both at {point}")]
    DuplicatePoints {
        /// Smaller index.
        first: usize,
        /// Larger index.
        second: usize,
        /// The shared coordinates.
        point: Point,
    },
    /// Two boundary edges meet other than at their shared corner.
    #[error(
        "boundary is not simple: edges ({}, {}) and ({}, {}) meet at {at}",
        edge1[0], edge1[1], edge2[0], edge2[1]
    )]
    BoundaryNotSimple {
        /// First edge (point indices).
        edge1: [usize; 2],
        /// Second edge.
        edge2: [usize; 2],
        /// A point where they meet.
        at: Point,
    },
    /// The boundary is clockwise or has zero area.
    #[error(
        "boundary is not counter-clockwise: twice its signed area is {} (≈ {:.6e})",
        nonobtuse_exact::format_rational(.area2), approx(.area2)
    )]
    BoundaryNotCcw {
        /// Twice the signed area (≤ 0).
        area2: BigRational,
    },
    /// A constraint joins a point to itself.
    #[error("additional_constraints[{position}] = ({index}, {index}) joins a point to itself")]
    DegenerateConstraint {
        /// Position in `additional_constraints`.
        position: usize,
        /// The point index.
        index: usize,
    },
    /// Two constraints cross in their interiors.
    #[error(
        "constraints {first} ({}, {}) and {second} ({}, {}) cross at {at}",
        seg1[0], seg1[1], seg2[0], seg2[1]
    )]
    ConstraintsCross {
        /// Position of the first constraint.
        first: usize,
        /// Position of the second constraint.
        second: usize,
        /// First constraint's point indices.
        seg1: [usize; 2],
        /// Second constraint's point indices.
        seg2: [usize; 2],
        /// The crossing point.
        at: Point,
    },
    /// Two constraints are collinear and share a piece of positive length.
    #[error(
        "constraints {first} ({}, {}) and {second} ({}, {}) overlap (collinear) near {at}",
        seg1[0], seg1[1], seg2[0], seg2[1]
    )]
    ConstraintsOverlap {
        /// Position of the first constraint.
        first: usize,
        /// Position of the second constraint.
        second: usize,
        /// First constraint's point indices.
        seg1: [usize; 2],
        /// Second constraint's point indices.
        seg2: [usize; 2],
        /// A point of the shared piece.
        at: Point,
    },
    /// A constraint crosses a boundary edge.
    #[error(
        "constraint {constraint} ({}, {}) crosses boundary edge ({}, {}) at {at}",
        seg[0], seg[1], boundary_edge[0], boundary_edge[1]
    )]
    ConstraintCrossesBoundary {
        /// Position of the constraint.
        constraint: usize,
        /// The constraint's point indices.
        seg: [usize; 2],
        /// The boundary edge's point indices.
        boundary_edge: [usize; 2],
        /// The crossing point.
        at: Point,
    },
    /// An input point lies outside the region, so no triangulation of the region has it as a
    /// vertex.
    #[error("point {index} at {point} lies outside the region")]
    PointOutsideRegion {
        /// The point index.
        index: usize,
        /// Its coordinates.
        point: Point,
    },
    /// Part of a constraint lies outside the region.
    #[error(
        "constraint {constraint} ({}, {}) leaves the region: {at} is outside",
        seg[0], seg[1]
    )]
    ConstraintOutsideRegion {
        /// Position of the constraint.
        constraint: usize,
        /// The constraint's point indices.
        seg: [usize; 2],
        /// A point of the constraint outside the region.
        at: Point,
    },
}
