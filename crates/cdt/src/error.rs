//! Why building, inserting into or removing from a triangulation failed.

use thiserror::Error;

use crate::VertexId;

/// Failure to build the initial triangulation.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum CdtError {
    /// Two input points coincide.
    #[error("points {first} and {second} coincide at {point}")]
    DuplicatePoint {
        /// Smaller index.
        first: usize,
        /// Larger index.
        second: usize,
        /// The point.
        point: String,
    },
    /// The boundary cycle has fewer than three vertices.
    #[error("the region boundary has {0} vertices; at least 3 are needed")]
    BoundaryTooShort(usize),
    /// An index does not name an input point.
    #[error("{what} refers to point {index}, but there are only {count} points")]
    IndexOutOfRange {
        /// Which list held the index.
        what: String,
        /// The bad index.
        index: usize,
        /// Number of points.
        count: usize,
    },
    /// A segment has equal endpoints.
    #[error("{what} has both endpoints at point {index}")]
    DegenerateSegment {
        /// Which segment.
        what: String,
        /// The endpoint.
        index: usize,
    },
    /// Two segments cross (or overlap) away from input points.
    #[error("segment from point {a} to point {b} crosses another boundary or constraint segment")]
    CrossingSegments {
        /// First endpoint.
        a: usize,
        /// Second endpoint.
        b: usize,
    },
    /// All points are collinear.
    #[error("all input points are collinear: there is no triangle")]
    Collinear,
    /// The boundary does not enclose any triangle.
    #[error("the region boundary encloses no triangle")]
    EmptyRegion,
    /// A bug or an unexpected result from the initial triangulator.
    #[error("internal error while building the triangulation: {0}")]
    Internal(String),
}

/// Failure to insert a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum InsertError {
    /// The point is not in the closed region.
    #[error("the point lies outside the region")]
    Outside,
    /// The point coincides with an existing vertex.
    #[error("the point coincides with vertex {0}")]
    Duplicate(VertexId),
}

/// Failure to remove a vertex.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum RemoveError {
    /// Input vertices cannot be removed.
    #[error("vertex {0} is an input vertex and cannot be removed")]
    NotSteiner(VertexId),
    /// The vertex does not exist (never created or already removed).
    #[error("vertex {0} does not exist")]
    NoSuchVertex(VertexId),
    /// The vertex cannot be removed while keeping every segment covered.
    #[error("vertex {v} cannot be removed: {reason}")]
    NotRemovable {
        /// The vertex.
        v: VertexId,
        /// Why.
        reason: String,
    },
}
