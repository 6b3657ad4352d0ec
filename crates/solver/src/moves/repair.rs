//! Owns the repair of a hole after removals: the remove/merge/triple moves and the bounded
//! search that re-solves a hole with at most a given number of insertions (single points
//! first, then the cheapest first insertions each followed by the rest of the repair).

use nonobtuse_cdt::{Cdt, Checkpoint, TriId, VertexId};
use nonobtuse_exact::Point;

use super::{
    BRANCHES_LAST, HOLE_LOCAL_TARGETS, Improver, MAX_HOLE_TRIALS, MAX_REPAIR_TRIALS,
    REPAIR_TARGETS, insert_hint, touched_since,
};
use crate::candidates::{axis, hole::hole_candidates, local, tidy};
use crate::cost::{non_superseded_count, superseded, trial_cost};
use crate::rng::Seeded;
use crate::screen::{Disk, disks_meet, in_all_disks, obtuse_disks, two_cover};
use crate::strategy::{HOLE_AXIS_TRIALS, REPAIR_CANDIDATES};

impl Improver {
    /// Removes the points `vs` and re-solves with at most `budget` insertions; keeps the
    /// result only if it is non-obtuse.
    pub(super) fn try_remove_set(&mut self, cdt: &mut Cdt, vs: &[VertexId], budget: usize) -> bool {
        let cp = cdt.checkpoint();
        for &v in vs {
            if cdt.remove(v).is_err() {
                cdt.rollback(cp);
                return false;
            }
        }
        if cdt.obtuse_count() == 0 || self.repair(cdt, &cp, budget) {
            self.touched = touched_since(cdt, &cp);
            cdt.commit(cp);
            true
        } else {
            cdt.rollback(cp);
            false
        }
    }

    /// After removals since `cp`: tries to reach zero obtuse triangles with at most `budget`
    /// insertions, first as single points for the hole (exact polygon centres, points on its
    /// constrained edges, local candidates of a few obtuse triangles), then, with two or more
    /// insertions, as a small search: the cheapest first insertions, each followed by the
    /// rest of the repair ([`Improver::repair_tail`]). Returns whether it reached zero; the
    /// caller rolls back otherwise.
    pub(super) fn repair(&mut self, cdt: &mut Cdt, cp: &Checkpoint, budget: usize) -> bool {
        if cdt.obtuse_count() == 0 {
            return true;
        }
        if budget == 0 {
            return false;
        }
        let hole: Vec<TriId> = cdt
            .created_since(cp)
            .into_iter()
            .filter(|&t| cdt.in_region(t))
            .collect();
        let disks = obtuse_disks(cdt);
        if budget == 1 && !disks_meet(&disks) || budget == 2 && !two_cover(&disks) {
            // No point lies in every obtuse triangle's circumdisk (no two points cover all
            // disks): one insertion (two) cannot destroy them all.
            return false;
        }
        // With one insertion left, the point must lie in every obtuse circumdisk: candidates
        // outside are dropped in floating point before they are built exactly.
        let need: &[Disk] = if budget == 1 { &disks } else { &[] };
        let hint = hole.first().copied();
        let base_ns = non_superseded_count(cdt);
        let mut scored: Vec<(f64, u64, usize)> = Vec::new();
        let mut seen: Vec<Point> = Vec::new();
        // Stage 0: one point for the whole hole; stage 1: local candidates of a few obtuse
        // triangles; stage 2: axis projections over the hole's vertices (each stage only
        // generated when the earlier ones did not succeed; stage 2 has its own trials).
        for stage in 0..3 {
            let cap = if stage == 2 {
                MAX_HOLE_TRIALS + HOLE_AXIS_TRIALS
            } else {
                MAX_HOLE_TRIALS
            };
            let cands = if stage == 0 {
                tidy(hole_candidates(cdt, &hole, need))
            } else if stage == 2 {
                if seen.len() >= cap {
                    break;
                }
                let verts = axis::hole_vertices(cdt, &hole);
                axis::axis_candidates(cdt, &verts, need, &disks, HOLE_AXIS_TRIALS)
            } else {
                let mut c = Vec::new();
                for t in cdt.obtuse_triangles().into_iter().take(HOLE_LOCAL_TARGETS) {
                    c.extend(local::candidates(
                        cdt,
                        t,
                        need,
                        0,
                        false,
                        &REPAIR_CANDIDATES,
                    ));
                }
                tidy(c)
            };
            for p in cands {
                if seen.len() >= cap {
                    break;
                }
                if seen.contains(&p) || (budget == 1 && !in_all_disks(&p, &disks)) {
                    continue;
                }
                let inner = cdt.checkpoint();
                if !insert_hint(cdt, p.clone(), hint) {
                    cdt.rollback(inner);
                } else if cdt.obtuse_count() == 0 {
                    cdt.commit(inner);
                    return true;
                } else if budget > 1 {
                    let c = trial_cost(cdt, inner, base_ns);
                    scored.push((c, p.bit_size(), seen.len()));
                } else {
                    cdt.rollback(inner);
                }
                seen.push(p);
            }
        }
        if budget == 1 {
            return false;
        }
        // The cheapest first insertions (random order among ties), each followed by the rest.
        scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let order = self.tie_shuffled(&scored.iter().map(|s| s.0).collect::<Vec<_>>());
        let branches = if budget == 2 { BRANCHES_LAST } else { 1 };
        for &i in order.iter().take(branches) {
            let inner = cdt.checkpoint();
            if insert_hint(cdt, seen[scored[i].2].clone(), hint)
                && self.repair_tail(cdt, cp, budget - 1)
            {
                cdt.commit(inner);
                return true;
            }
            cdt.rollback(inner);
        }
        false
    }

    /// The rest of a repair with `budget` insertions left: greedy insertions while more than
    /// two are left, then the cheapest [`BRANCHES_LAST`] choices for the second-to-last one,
    /// each followed by an exhaustive single-point search for the last one.
    pub(super) fn repair_tail(&mut self, cdt: &mut Cdt, cp: &Checkpoint, budget: usize) -> bool {
        if cdt.obtuse_count() == 0 {
            return true;
        }
        match budget {
            0 => false,
            1 => self.repair(cdt, cp, 1),
            2 => {
                if !two_cover(&obtuse_disks(cdt)) {
                    return false;
                }
                let cands = self.greedy_scored(cdt);
                for (p, t) in cands.into_iter().take(BRANCHES_LAST) {
                    let inner = cdt.checkpoint();
                    if insert_hint(cdt, p, Some(t)) && self.repair(cdt, cp, 1) {
                        cdt.commit(inner);
                        return true;
                    }
                    cdt.rollback(inner);
                }
                false
            }
            _ => self.greedy_insert(cdt) && self.repair_tail(cdt, cp, budget - 1),
        }
    }

    /// Indices `0..costs.len()` (costs sorted ascending) with runs of equal cost shuffled.
    pub(super) fn tie_shuffled(&mut self, costs: &[f64]) -> Vec<usize> {
        let mut order: Vec<usize> = (0..costs.len()).collect();
        let mut i = 0;
        while i < order.len() {
            let mut j = i + 1;
            while j < order.len() && costs[j] <= costs[i] + 1e-9 {
                j += 1;
            }
            self.shuffle(&mut order[i..j]);
            i = j;
        }
        order
    }

    /// Local candidates of a few obtuse triangles (non-superseded first), tried and ordered
    /// by cost (random among ties), with the triangle each was generated for.
    pub(super) fn greedy_scored(&mut self, cdt: &mut Cdt) -> Vec<(Point, TriId)> {
        let mut obt = cdt.obtuse_triangles();
        let ns: Vec<TriId> = obt
            .iter()
            .copied()
            .filter(|&t| !superseded(cdt, t))
            .collect();
        if !ns.is_empty() {
            obt = ns;
        }
        self.shuffle(&mut obt);
        obt.truncate(REPAIR_TARGETS);
        let mut cands: Vec<(Point, TriId)> = Vec::new();
        for &t in &obt {
            if cands.len() >= MAX_REPAIR_TRIALS {
                break;
            }
            for p in local::candidates(cdt, t, &[], 0, false, &REPAIR_CANDIDATES) {
                cands.push((p, t));
            }
        }
        cands.sort_by(|a, b| a.0.bit_size().cmp(&b.0.bit_size()).then(a.0.cmp(&b.0)));
        cands.dedup_by(|a, b| a.0 == b.0);
        cands.truncate(MAX_REPAIR_TRIALS);
        let mut scored: Vec<(f64, usize)> = Vec::new();
        let base_ns = non_superseded_count(cdt);
        for (i, (p, t)) in cands.iter().enumerate() {
            let inner = cdt.checkpoint();
            if insert_hint(cdt, p.clone(), Some(*t)) {
                scored.push((trial_cost(cdt, inner, base_ns), i));
            } else {
                cdt.rollback(inner);
            }
        }
        scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let order = self.tie_shuffled(&scored.iter().map(|s| s.0).collect::<Vec<_>>());
        let mut slots: Vec<Option<(Point, TriId)>> = cands.into_iter().map(Some).collect();
        order
            .into_iter()
            .filter_map(|i| slots[scored[i].1].take())
            .collect()
    }

    /// Inserts the candidate with the lowest cost among the local candidates of a few obtuse
    /// triangles. Returns false when nothing could be inserted.
    pub(super) fn greedy_insert(&mut self, cdt: &mut Cdt) -> bool {
        match self.greedy_scored(cdt).into_iter().next() {
            Some((p, t)) => insert_hint(cdt, p, Some(t)),
            None => false,
        }
    }
}
