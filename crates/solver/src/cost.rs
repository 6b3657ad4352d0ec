//! The move cost of construction and repair (the `eval` of the first-place team's
//! `QualityImprover`, `JacobusTheSecond/nonObtuseTri`):
//! `#Steiner + 2·#non-superseded + 1.1·#obtuse`, and how a trial insertion is priced
//! without recounting the whole triangulation.

use nonobtuse_cdt::{Cdt, Checkpoint, TriId};

/// The cost from its three counts.
pub(crate) fn cost_from(steiner: usize, non_superseded: usize, obtuse: usize) -> f64 {
    steiner as f64 + 2.0 * non_superseded as f64 + 1.1 * obtuse as f64
}

/// The cost of the current state (a full recount).
pub(crate) fn cost_of(cdt: &Cdt) -> f64 {
    cost_from(
        cdt.steiner_count(),
        non_superseded_count(cdt),
        cdt.obtuse_count(),
    )
}

/// An obtuse triangle is superseded when a neighbour across one of the two edges at its
/// obtuse vertex is obtuse with its obtuse corner facing that shared edge (fixing the
/// neighbour splits this one too).
pub(crate) fn superseded(cdt: &Cdt, t: TriId) -> bool {
    let Some(k) = cdt.obtuse_corner(t) else {
        return false;
    };
    for e in [(k + 1) % 3, (k + 2) % 3] {
        if let Some(n) = cdt.neighbor(t, e)
            && cdt.in_region(n)
            && let Some(c) = cdt.obtuse_corner(n)
            && cdt.neighbor(n, c) == Some(t)
        {
            return true;
        }
    }
    false
}

/// Obtuse region triangles that are not superseded.
pub(crate) fn non_superseded_count(cdt: &Cdt) -> usize {
    cdt.obtuse_slice()
        .iter()
        .filter(|&&t| !superseded(cdt, t))
        .count()
}

/// Non-superseded obtuse region triangles among `ts` (ids may be dead or out of range).
fn non_superseded_among(cdt: &Cdt, ts: &[TriId]) -> usize {
    ts.iter()
        .filter(|&&t| {
            cdt.is_triangle(t)
                && cdt.in_region(t)
                && cdt.obtuse_corner(t).is_some()
                && !superseded(cdt, t)
        })
        .count()
}

/// The slots whose superseded status may differ from the state at `cp`: those written
/// since, and the live neighbours of the live ones (an untouched triangle keeps its
/// neighbour slots, so this set is the same seen from either state).
fn affected_since(cdt: &Cdt, cp: &Checkpoint) -> Vec<TriId> {
    let touched = cdt.touched_since(cp);
    let mut out = touched.clone();
    for &t in &touched {
        if cdt.is_triangle(t) {
            out.extend((0..3).filter_map(|i| cdt.neighbor(t, i)));
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The cost of the state now, where `base_ns` was the non-superseded count at `cp`; rolls
/// back to `cp`. Recounts only the triangles changed since `cp` and their neighbours, so
/// pricing a trial costs time proportional to what it touched.
pub(crate) fn trial_cost(cdt: &mut Cdt, cp: Checkpoint, base_ns: usize) -> f64 {
    trial_cost_ns(cdt, cp, base_ns).0
}

/// [`trial_cost`] and the non-superseded count of the state before the rollback (so that a
/// caller who then makes the same change knows the new count without a full recount).
pub(crate) fn trial_cost_ns(cdt: &mut Cdt, cp: Checkpoint, base_ns: usize) -> (f64, usize) {
    let affected = affected_since(cdt, &cp);
    let after = non_superseded_among(cdt, &affected);
    let (steiner, obtuse) = (cdt.steiner_count(), cdt.obtuse_count());
    cdt.rollback(cp);
    let before = non_superseded_among(cdt, &affected);
    let ns = base_ns + after - before;
    (cost_from(steiner, ns, obtuse), ns)
}
