//! The engine's best state: kept frozen ([`Frozen`]) and written as a solution only when a
//! caller asks for it.

use nonobtuse_cdt::Frozen;
use nonobtuse_model::Solution;

/// The best state so far, frozen: its solution is written only when a caller asks
/// ([`Engine::best_solution`](super::Engine::best_solution)). Writing it on every improvement (sorting all edges) was about
/// a fifth of Phase B's time on states of 10,000 points; a frozen copy is a plain copy of
/// the triangle slots and the Steiner points.
#[derive(Clone)]
pub(super) struct Best {
    pub(super) obtuse: usize,
    pub(super) steiner: usize,
    pub(super) state: Frozen,
}

/// The solution of a frozen state of instance `uid`: the same file as
/// [`solution_from_cdt`](crate::warm_start::solution_from_cdt) of the state it was frozen from.
pub(super) fn solution_of(f: &Frozen, uid: &str) -> Solution {
    let n = f.num_input();
    let mut index = vec![usize::MAX; f.max_vertex_id().max(n)];
    for (i, slot) in index.iter_mut().enumerate().take(n) {
        *slot = i;
    }
    for (k, &(v, _)) in f.steiner().iter().enumerate() {
        index[v as usize] = n + k;
    }
    let edges = f
        .region_edges()
        .into_iter()
        .map(|[a, b]| [index[a as usize], index[b as usize]])
        .collect();
    Solution {
        instance_uid: uid.to_string(),
        steiner: f.steiner().iter().map(|(_, p)| p.clone()).collect(),
        edges,
        meta: serde_json::Map::new(),
    }
}
