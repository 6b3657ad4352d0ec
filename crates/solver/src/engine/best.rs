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
    crate::warm_start::solution_of_parts(
        f.num_input(),
        f.max_vertex_id(),
        f.steiner().iter().map(|(v, p)| (*v, p)),
        f.region_edges(),
        uid,
    )
}
