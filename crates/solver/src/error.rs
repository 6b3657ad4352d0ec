//! Owns the solver's error types: why a session cannot start ([`SolverError`]) and why a
//! solution cannot serve as a warm start ([`WarmStartError`]). Each keeps the kernel's or the
//! validator's typed error as its source, and its message says what is wrong and where.

use nonobtuse_cdt::{CdtError, InsertError};
use nonobtuse_model::InstanceError;

/// Why a session could not start.
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    /// The instance failed validation.
    #[error("invalid instance {uid}: {}", join(.errors))]
    InvalidInstance {
        /// The instance uid.
        uid: String,
        /// Every problem the validator found.
        errors: Vec<InstanceError>,
    },
    /// The CDT of the input could not be built.
    #[error("could not triangulate instance {uid}: {source}")]
    Triangulation {
        /// The instance uid.
        uid: String,
        /// The kernel's error.
        #[source]
        source: CdtError,
    },
    /// A warm-start solution does not fit the instance.
    #[error("cannot start instance {uid} from the given solution: {source}")]
    BadStart {
        /// The instance uid.
        uid: String,
        /// What is wrong with the solution, and where.
        #[source]
        source: WarmStartError,
    },
}

fn join(errors: &[InstanceError]) -> String {
    errors
        .iter()
        .map(|e| e.to_string())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Why a solution cannot serve as a warm start of an instance
/// ([`cdt_from_solution`](crate::internals::cdt_from_solution)).
#[derive(Debug, thiserror::Error)]
pub enum WarmStartError {
    /// The solution names another instance.
    #[error("solution is for instance '{solution}', not '{instance}'")]
    WrongInstance {
        /// The solution's `instance_uid`.
        solution: String,
        /// The instance's uid.
        instance: String,
    },
    /// An edge names a point that does not exist.
    #[error(
        "edge {edge} [{}, {}] names point {index}, but there are only {} points \
         ({input} input + {steiner} Steiner)",
        .ends[0], .ends[1], .input + .steiner
    )]
    EdgeOutOfRange {
        /// Index of the edge in the solution.
        edge: usize,
        /// The edge's point indices.
        ends: [usize; 2],
        /// The first index out of range.
        index: usize,
        /// Input points.
        input: usize,
        /// Steiner points of the solution.
        steiner: usize,
    },
    /// The CDT of the instance could not be built.
    #[error("could not triangulate instance '{uid}': {source}")]
    Triangulation {
        /// The instance uid.
        uid: String,
        /// The kernel's error.
        #[source]
        source: CdtError,
    },
    /// A Steiner point lies outside the region.
    #[error("Steiner point {index} at ({x}, {y}) lies outside the region")]
    Outside {
        /// Index of the Steiner point in the solution.
        index: usize,
        /// Its x coordinate (CG:SHOP number syntax).
        x: String,
        /// Its y coordinate.
        y: String,
    },
    /// The kernel refused a Steiner point (for example, it coincides with an existing point).
    #[error("Steiner point {index} at ({x}, {y}) cannot be inserted: {source}")]
    Insert {
        /// Index of the Steiner point in the solution.
        index: usize,
        /// Its x coordinate (CG:SHOP number syntax).
        x: String,
        /// Its y coordinate.
        y: String,
        /// The kernel's error.
        #[source]
        source: InsertError,
    },
}
