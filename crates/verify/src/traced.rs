//! The triangles of a verified solution, as a viewer needs them: corners, exact angle classes
//! and edge kinds, read off the faces the verifier traced (no second face walk).

use nonobtuse_exact::AngleClass;
use serde::Serialize;

use crate::graph::Graph;

/// What an edge of a triangle lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeKind {
    /// Neither the region boundary nor a constraint.
    Interior,
    /// A piece of the region boundary (also when a constraint runs along it).
    Boundary,
    /// A piece of a constraint segment.
    Constraint,
}

/// The triangles of a valid solution, sorted, each listed from its smallest corner.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Triangulation {
    /// Counter-clockwise corners: indices into the input points followed by the Steiner points.
    pub triangles: Vec<[usize; 3]>,
    /// The exact class of the angle at each corner (same order as `triangles`).
    pub angles: Vec<[AngleClass; 3]>,
    /// The kind of edge `k` = (corner `k`, corner `k + 1`) of each triangle.
    pub edges: Vec<[EdgeKind; 3]>,
}

/// Builds the triangulation of a valid solution from the inside triangles found by
/// `region::check` (vertices, angle classes, half-edges).
pub(crate) fn triangulation(
    g: &Graph,
    faces: Vec<([usize; 3], [AngleClass; 3], [usize; 3])>,
) -> Triangulation {
    let kind = |h: usize| {
        let e = &g.edges[h / 2];
        if e.boundary {
            EdgeKind::Boundary
        } else if e.constraint {
            EdgeKind::Constraint
        } else {
            EdgeKind::Interior
        }
    };
    let mut rows: Vec<([usize; 3], [AngleClass; 3], [EdgeKind; 3])> = faces
        .into_iter()
        .map(|(vs, angles, hs)| {
            // Rotate so the smallest corner comes first (rotation keeps the orientation).
            let r = (0..3).min_by_key(|&k| vs[k]).unwrap_or(0);
            let at = |k: usize| (k + r) % 3;
            (
                [vs[at(0)], vs[at(1)], vs[at(2)]],
                [angles[at(0)], angles[at(1)], angles[at(2)]],
                [kind(hs[at(0)]), kind(hs[at(1)]), kind(hs[at(2)])],
            )
        })
        .collect();
    rows.sort_unstable_by_key(|r| r.0);
    let mut t = Triangulation::default();
    for (vs, angles, kinds) in rows {
        t.triangles.push(vs);
        t.angles.push(angles);
        t.edges.push(kinds);
    }
    t
}
