//! The verification report: counts plus every problem found, each with its location.

use nonobtuse_exact::{Point, format_rational};
use serde::Serialize;

/// Outcome of [`crate::verify`].
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// `instance_uid` of the instance verified against.
    pub instance_uid: String,
    /// No errors were found.
    pub valid: bool,
    /// Number of Steiner points in the file (`len(steiner_points_x)`).
    pub steiner_points: usize,
    /// Triangles of the triangulation inside the region.
    pub triangles: usize,
    /// Triangles with an angle above 90° (right angles are fine).
    pub obtuse_triangles: usize,
    /// The obtuse triangles as CCW point-index triples.
    pub obtuse: Vec<[usize; 3]>,
    /// Every problem found; empty iff `valid`.
    pub errors: Vec<Issue>,
}

impl Report {
    /// Valid and without obtuse triangles: a full-score solution.
    pub fn non_obtuse(&self) -> bool {
        self.valid && self.obtuse_triangles == 0
    }

    /// The first problem's message, or "" for a valid report (one-line summaries).
    pub fn first_error(&self) -> &str {
        self.errors.first().map_or("", |e| e.message.as_str())
    }

    /// Issues of one kind (convenient in tests and summaries).
    pub fn errors_of(&self, kind: IssueKind) -> impl Iterator<Item = &Issue> {
        self.errors.iter().filter(move |e| e.kind == kind)
    }
}

/// One problem, tied to point indices, edges and a location so a UI can show it.
#[derive(Debug, Clone, Serialize)]
pub struct Issue {
    /// What kind of problem.
    pub kind: IssueKind,
    /// A sentence with indices and exact coordinates.
    pub message: String,
    /// Point indices involved (input points first, then Steiner points at `n + k`).
    pub points: Vec<usize>,
    /// Edges involved, as point-index pairs.
    pub edges: Vec<[usize; 2]>,
    /// Where the problem is, exactly and approximately.
    pub at: Option<Location>,
}

/// An exact location with a float approximation for display.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Location {
    /// Exact x as `"p"` or `"p/q"`.
    pub x: String,
    /// Exact y as `"p"` or `"p/q"`.
    pub y: String,
    /// Float approximation `[x, y]`, for drawing only.
    pub approx: [f64; 2],
}

impl Location {
    /// The location of a point.
    pub fn of(p: &Point) -> Location {
        let (x, y) = p.to_f64();
        Location {
            x: format_rational(p.x()),
            y: format_rational(p.y()),
            approx: [x, y],
        }
    }
}

/// The kinds of problems the verifier reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IssueKind {
    /// The instance itself is invalid (see `nonobtuse_model::validate_instance`).
    InvalidInstance,
    /// The solution's `instance_uid` is not the instance's.
    WrongUid,
    /// Two points (input or Steiner) have the same coordinates.
    DuplicatePoint,
    /// An edge names a point index that does not exist.
    EdgeOutOfRange,
    /// An edge joins a point to itself.
    SelfLoop,
    /// Two edges cross in their interiors.
    Crossing,
    /// A point lies in the relative interior of an edge.
    TJunction,
    /// A boundary or constraint segment is crossed by an edge, so no chain of edges covers it.
    UncoveredSegment,
    /// A point is on no edge.
    IsolatedPoint,
    /// A connected component is not connected to the rest: some face has a hole.
    Hole,
    /// An edge has the same face on both sides.
    DanglingEdge,
    /// A face inside the region is not a triangle.
    NonTriangularFace,
    /// A triangular face has zero or negative area.
    DegenerateTriangle,
    /// A Steiner point, an edge or a face lies outside the region.
    OutsideRegion,
    /// The triangles' total area differs from the region's area.
    AreaMismatch,
}

/// Builds issues tersely.
pub(crate) fn issue(kind: IssueKind, message: String) -> Issue {
    Issue {
        kind,
        message,
        points: Vec::new(),
        edges: Vec::new(),
        at: None,
    }
}

impl Issue {
    pub(crate) fn points(mut self, p: impl IntoIterator<Item = usize>) -> Issue {
        self.points.extend(p);
        self
    }
    pub(crate) fn edges(mut self, e: impl IntoIterator<Item = [usize; 2]>) -> Issue {
        self.edges.extend(e);
        self
    }
    pub(crate) fn at(mut self, p: &Point) -> Issue {
        self.at = Some(Location::of(p));
        self
    }
}
