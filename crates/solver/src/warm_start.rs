//! Owns the conversions between a solution file and the search state: the CDT of a given
//! solution's Steiner points (warm starts) and a state written out as a solution.

use nonobtuse_cdt::{Cdt, CdtError, Location, VertexId};
use nonobtuse_exact::Point;
use nonobtuse_model::{Instance, Solution};

use crate::WarmStartError;

/// The CDT of `instance`'s input alone (no Steiner points): where every search, warm start,
/// crossover and rebuild starts.
pub(crate) fn input_cdt(instance: &Instance) -> Result<Cdt, CdtError> {
    Cdt::new(
        instance.points.clone(),
        &instance.boundary,
        &instance.constraints,
    )
}

/// The CDT of `instance` with the Steiner points of `solution` inserted (a non-obtuse
/// solution is the CDT of its points up to cocircular ties, so its edges are not needed; the
/// kernel's tie rule picks the non-obtuse diagonal). Errors name what is wrong and where:
/// a different instance uid, edge indices out of range, Steiner points outside the region or
/// on an existing point. The result may still have obtuse triangles if the solution had.
pub fn cdt_from_solution(instance: &Instance, solution: &Solution) -> Result<Cdt, WarmStartError> {
    if solution.instance_uid != instance.uid {
        return Err(WarmStartError::WrongInstance {
            solution: solution.instance_uid.clone(),
            instance: instance.uid.clone(),
        });
    }
    let (input, steiner) = (instance.points.len(), solution.steiner.len());
    for (k, e) in solution.edges.iter().enumerate() {
        if let Some(&index) = e.iter().find(|&&i| i >= input + steiner) {
            return Err(WarmStartError::EdgeOutOfRange {
                edge: k,
                ends: *e,
                index,
                input,
                steiner,
            });
        }
    }
    let mut cdt = input_cdt(instance).map_err(|source| WarmStartError::Triangulation {
        uid: instance.uid.clone(),
        source,
    })?;
    let at = |p: &Point| {
        (
            nonobtuse_exact::format_rational(p.x()),
            nonobtuse_exact::format_rational(p.y()),
        )
    };
    for (k, p) in solution.steiner.iter().enumerate() {
        if let Location::Outside = cdt.locate(p) {
            let (x, y) = at(p);
            return Err(WarmStartError::Outside { index: k, x, y });
        }
        if let Err(source) = cdt.insert(p.clone()) {
            let (x, y) = at(p);
            return Err(WarmStartError::Insert {
                index: k,
                x,
                y,
                source,
            });
        }
    }
    Ok(cdt)
}

/// The state as a solution of instance `uid` (Steiner points in ascending vertex id order,
/// edges of all region triangles).
pub fn solution_from_cdt(cdt: &Cdt, uid: &str) -> Solution {
    let steiner = cdt.steiner_vertices();
    solution_of_parts(
        cdt.num_input(),
        cdt.max_vertex_id(),
        steiner.iter().map(|&v| (v, cdt.point(v))),
        cdt.region_edges(),
        uid,
    )
}

/// A solution from a state's parts: its input count, vertex id range, live Steiner vertices
/// (ascending ids, with their points) and region edges (vertex ids). Vertex ids become file
/// indices: input points keep theirs, Steiner points follow in id order. Shared by
/// [`solution_from_cdt`] and the engine's frozen best, so both write the same file.
pub(crate) fn solution_of_parts<'a>(
    num_input: usize,
    max_vertex_id: usize,
    steiner: impl Iterator<Item = (VertexId, &'a Point)>,
    region_edges: Vec<[VertexId; 2]>,
    uid: &str,
) -> Solution {
    let n = num_input;
    let mut index = vec![usize::MAX; max_vertex_id.max(n)];
    for (i, slot) in index.iter_mut().enumerate().take(n) {
        *slot = i;
    }
    let mut points = Vec::new();
    for (k, (v, p)) in steiner.enumerate() {
        index[v as usize] = n + k;
        points.push(p.clone());
    }
    let edges = region_edges
        .into_iter()
        .map(|[a, b]| [index[a as usize], index[b as usize]])
        .collect();
    Solution {
        instance_uid: uid.to_string(),
        steiner: points,
        edges,
        meta: serde_json::Map::new(),
    }
}
