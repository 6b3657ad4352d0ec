//! [`Frozen`]: a copy of what a solution file needs of a state (its triangles and live
//! Steiner points), cheap to take and written out only when asked for. The Steiner points
//! alone would not do: under cocircular ties the triangulation depends on the state's
//! history, so a CDT rebuilt from them may pick other diagonals.

use nonobtuse_exact::Point;

use crate::{Cdt, NONE, Tri, VertexId, sorted_region_edges};

/// A frozen copy of a [`Cdt`]'s triangulation (see the module documentation); see
/// [`Cdt::freeze`].
#[derive(Debug, Clone)]
pub struct Frozen {
    num_input: usize,
    num_ids: usize,
    steiner: Vec<(VertexId, Point)>,
    tris: Vec<Tri>,
}

impl Cdt {
    /// A frozen copy of the current triangulation: the triangle slots (a plain copy) and the
    /// live Steiner points. Its [`Frozen::region_edges`] and [`Frozen::steiner`] are this
    /// state's [`Cdt::region_edges`] and Steiner points, later changes notwithstanding.
    pub fn freeze(&self) -> Frozen {
        let steiner = (self.num_input..self.vtri.len())
            .filter(|&v| self.vtri[v] != NONE)
            .map(|v| (v as VertexId, self.points[v].clone()))
            .collect();
        Frozen {
            num_input: self.num_input,
            num_ids: self.points.len(),
            steiner,
            tris: self.tris.clone(),
        }
    }
}

impl Frozen {
    /// Number of input vertices (ids `0..num_input`).
    pub fn num_input(&self) -> usize {
        self.num_input
    }

    /// One past the largest vertex id of the state ([`Cdt::max_vertex_id`]).
    pub fn max_vertex_id(&self) -> usize {
        self.num_ids
    }

    /// The live Steiner vertices with their points, ascending by id.
    pub fn steiner(&self) -> &[(VertexId, Point)] {
        &self.steiner
    }

    /// Edges of region triangles, each once as `[min, max]`, sorted (as
    /// [`Cdt::region_edges`] was when frozen).
    pub fn region_edges(&self) -> Vec<[VertexId; 2]> {
        sorted_region_edges(&self.tris, self.num_ids, |_, _| true)
    }
}
