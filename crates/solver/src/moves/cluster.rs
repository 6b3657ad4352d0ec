//! Owns the plateau-walking moves of the cluster rounds: Gwamegi's cluster destroy-and-repair
//! and the relocation of one point to another fan centre of its hole.

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;

use super::{Improver, MAX_CLUSTER, MAX_HOLE_TRIALS, PLATEAU_P, insert_hint, touched_since};
use crate::candidates::{axis, hole::hole_candidates, tidy};
use crate::rng::Seeded;
use crate::screen::obtuse_disks;
use crate::strategy::HOLE_AXIS_TRIALS;

impl Improver {
    /// Gwamegi's cluster destroy-and-repair.
    pub(super) fn try_cluster(&mut self, cdt: &mut Cdt) -> bool {
        let s = cdt.steiner_vertices();
        if s.len() < 2 {
            return false;
        }
        let seed = s[self.rand_below(s.len())];
        let ps = cdt.point(seed).clone();
        let mut by_dist: Vec<(f64, VertexId)> = s
            .iter()
            .filter(|&&v| v != seed)
            .map(|&v| (Point::distance2_f64(&ps, cdt.point(v)), v))
            .collect();
        by_dist.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let d2 = by_dist[0].0;
        let r2 = self.rand_unit() * self.weight * d2;
        let mut cluster: Vec<VertexId> = vec![seed];
        for &(dist2, v) in &by_dist {
            if cluster.len() >= MAX_CLUSTER.min(s.len()) {
                break;
            }
            if dist2 <= r2 || cluster.len() < 2 {
                cluster.push(v);
            } else {
                break;
            }
        }
        let k = cluster.len();
        let plateau = self.rand_unit() < PLATEAU_P;
        let budget = if plateau { k } else { k - 1 };
        let cp = cdt.checkpoint();
        let mut removed = 0;
        for &v in &cluster {
            if cdt.remove(v).is_ok() {
                removed += 1;
            }
        }
        if removed == 0 {
            cdt.rollback(cp);
            return false;
        }
        let before = s.len();
        let budget = budget.min(removed);
        let ok = (cdt.obtuse_count() == 0 || self.repair(cdt, &cp, budget))
            && (cdt.steiner_count() < before || plateau && cdt.steiner_count() == before);
        if ok {
            self.touched = touched_since(cdt, &cp);
            cdt.commit(cp);
        } else {
            cdt.rollback(cp);
        }
        ok
    }

    /// Moves a random Steiner point to another position (equal count).
    pub(super) fn try_relocate(&mut self, cdt: &mut Cdt) -> bool {
        let s = cdt.steiner_vertices();
        if s.is_empty() {
            return false;
        }
        let v = s[self.rand_below(s.len())];
        let old = cdt.point(v).clone();
        let cp = cdt.checkpoint();
        if cdt.remove(v).is_err() {
            cdt.rollback(cp);
            return false;
        }
        if cdt.obtuse_count() == 0 {
            // A pure removal works: take it (fewer points).
            self.touched = touched_since(cdt, &cp);
            cdt.commit(cp);
            return true;
        }
        let hole: Vec<TriId> = cdt
            .created_since(&cp)
            .into_iter()
            .filter(|&t| cdt.in_region(t))
            .collect();
        let disks = obtuse_disks(cdt);
        let mut cands = hole_candidates(cdt, &hole, &disks);
        let verts = axis::hole_vertices(cdt, &hole);
        cands.extend(axis::axis_candidates(
            cdt,
            &verts,
            &disks,
            &[],
            HOLE_AXIS_TRIALS,
        ));
        // Keep coordinates small: no candidate more complicated than the old point (or 64
        // bits).
        let cap = old.bit_size().max(64);
        cands.retain(|p| *p != old && p.bit_size() <= cap);
        let mut cands = tidy(cands);
        self.shuffle(&mut cands);
        let hint = hole.first().copied();
        for p in cands.into_iter().take(MAX_HOLE_TRIALS) {
            let inner = cdt.checkpoint();
            if insert_hint(cdt, p, hint) && cdt.obtuse_count() == 0 {
                cdt.commit(inner);
                self.touched = touched_since(cdt, &cp);
                cdt.commit(cp);
                return true;
            }
            cdt.rollback(inner);
        }
        cdt.rollback(cp);
        false
    }
}
