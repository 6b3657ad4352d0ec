//! Owns the moves of a stalled construction: prunes (removing Steiner points that no longer
//! help, skipping points whose star did not change since a removal failed), kicks (destroy
//! and repair around a random obtuse triangle) and the terminal-edge (LEPP) refinement.

use nonobtuse_cdt::{Cdt, Location, TriId, VertexId, point_hash};
use nonobtuse_exact::Point;

use super::Engine;
use crate::Phase;
use crate::geom::foot_inside;
use crate::rng::Seeded;
use crate::snap::snap;

/// Steiner points removed by one kick.
const MAX_KICK: usize = 8;

impl Engine {
    /// Index of the longest edge of triangle `t` (exact; ties go to the lower index).
    fn longest_edge(&self, t: TriId) -> u8 {
        let tri = self.cdt.triangle(t);
        let len = |i: usize| {
            Point::distance2(
                self.cdt.point(tri[(i + 1) % 3]),
                self.cdt.point(tri[(i + 2) % 3]),
            )
        };
        let l = [len(0), len(1), len(2)];
        let mut best = 0usize;
        for i in 1..3 {
            if l[i] > l[best] {
                best = i;
            }
        }
        best as u8
    }

    /// Terminal-edge point of the longest-edge propagation path from `t` (Rivara): follow
    /// the neighbour across the longest edge while its longest edge differs. On a
    /// constrained (or region-boundary) terminal edge the point is the altitude foot of the
    /// opposite vertex (its midpoint when the foot is not inside); on a terminal pair it is
    /// the midpoint of the shared edge.
    pub(super) fn lepp_point(&self, t: TriId) -> Option<Point> {
        let mut cur = t;
        let mut seen: Vec<TriId> = vec![cur];
        for _ in 0..64 {
            let e = self.longest_edge(cur);
            let tri = self.cdt.triangle(cur);
            let eu = e as usize;
            let a = self.cdt.point(tri[(eu + 1) % 3]);
            let b = self.cdt.point(tri[(eu + 2) % 3]);
            let next = if self.cdt.is_constrained(cur, e) {
                None
            } else {
                self.cdt.neighbor(cur, e).filter(|&n| self.cdt.in_region(n))
            };
            let Some(n) = next else {
                let p = self.cdt.point(tri[eu]);
                return Some(foot_inside(p, a, b).unwrap_or_else(|| Point::midpoint(a, b)));
            };
            let ne = self.longest_edge(n);
            if self.cdt.neighbor(n, ne) == Some(cur) || seen.contains(&n) {
                let m = Point::midpoint(a, b);
                // A simple rational near the midpoint keeps coordinates small.
                let (mx, my) = m.to_f64();
                let r = Point::distance2_f64(a, b).sqrt() / 64.0;
                if let Some(s) = snap(mx, my, r)
                    && s.bit_size() < m.bit_size()
                {
                    return Some(s);
                }
                return Some(m);
            }
            seen.push(n);
            cur = n;
        }
        None
    }

    /// A stalled-state move: the terminal-edge point of a random obtuse triangle.
    pub(super) fn lepp_step(&mut self) -> bool {
        let obt = self.cdt.obtuse_triangles();
        if obt.is_empty() {
            return false;
        }
        let start = self.rand_below(obt.len());
        for j in 0..obt.len() {
            let t = obt[(start + j) % obt.len()];
            if let Some(p) = self.lepp_point(t)
                && p.bit_size() <= self.bit_cap
                && self.cdt.locate_from(&p, t) != Location::Outside
            {
                let qv = self.cdt.triangle(t)[self.cdt.obtuse_corner(t).unwrap_or(0) as usize];
                let before = self.cdt.steiner_count();
                self.apply(p, qv);
                if self.cdt.steiner_count() > before {
                    return true;
                }
            }
        }
        false
    }

    /// Removes every Steiner point (largest coordinates first) whose removal leaves no more
    /// obtuse triangles than before; returns how many went. Keeps a stalled construction
    /// from piling up points (and long coordinates) that no longer help.
    ///
    /// On large inputs only points whose [`Engine::star_signature`] may have changed since
    /// the last prune are looked at: those of stars that committed changes touched, and their
    /// neighbours (the signature includes the vertex across each link edge). Every other
    /// point was looked at by the last prune and would be skipped again.
    pub(super) fn prune(&mut self) -> usize {
        let changed = self.cdt.take_changed_vertices();
        let all = std::mem::replace(&mut self.prune_all, false);
        let pool: Vec<VertexId> = match changed {
            Some(changed) if !all && self.n > super::LARGE_INPUT => {
                let mut near = Vec::with_capacity(changed.len() * 7);
                for v in changed {
                    near.push(v);
                    near.extend(self.cdt.vertex_neighbors(v));
                }
                near.retain(|&v| self.cdt.is_steiner(v));
                near.sort_unstable();
                near.dedup();
                near
            }
            _ => self.cdt.steiner_vertices(),
        };
        let mut vs: Vec<(u64, VertexId)> = pool
            .into_iter()
            .map(|v| (self.cdt.point(v).bit_size(), v))
            .collect();
        self.shuffle(&mut vs);
        vs.sort_by_key(|x| std::cmp::Reverse(x.0));
        let mut removed = 0;
        for (_, v) in vs {
            if !self.cdt.is_vertex(v) {
                continue;
            }
            let sig = self.star_signature(v);
            let slot = v as usize;
            if self.prune_failed.get(slot) == Some(&sig) {
                continue;
            }
            let before = self.cdt.obtuse_count();
            let cp = self.cdt.checkpoint();
            if self.cdt.remove(v).is_ok() && self.cdt.obtuse_count() <= before {
                self.cdt.commit(cp);
                removed += 1;
            } else {
                self.cdt.rollback(cp);
                if self.prune_failed.len() <= slot {
                    self.prune_failed.resize(slot + 1, 0);
                }
                self.prune_failed[slot] = sig;
            }
        }
        if removed > 0 {
            self.record_best();
        }
        removed
    }

    /// A hash of what a removal of `v` depends on: its point, and around it each star
    /// triangle's vertices, constrained edges and region flag, plus the far vertex across
    /// each link edge (where re-legalisation starts). Neighbours go by id (cheap; an id
    /// reused for another point can at worst skip one removal until the star changes).
    /// Never 0.
    pub(super) fn star_signature(&self, v: VertexId) -> u64 {
        let mix = |h: u64, x: u64| {
            let z = (h ^ x).wrapping_mul(0x9e37_79b9_7f4a_7c15);
            z ^ (z >> 29)
        };
        // Per-triangle hashes are summed: the star's starting triangle may change.
        let mut sum = point_hash(self.cdt.point(v));
        for t in self.cdt.vertex_triangles(v) {
            let tri = self.cdt.triangle(t);
            let k = tri.iter().position(|&w| w == v).unwrap_or(0) as u8;
            let mut h = 0;
            for j in 0..3u8 {
                let e = (k + j) % 3;
                h = mix(h, tri[e as usize] as u64);
                h = mix(h, self.cdt.is_constrained(t, e) as u64);
            }
            h = mix(h, self.cdt.in_region(t) as u64);
            if let Some(o) = self.cdt.neighbor(t, k)
                && let Some(m) = self.cdt.mirror_edge(t, k)
            {
                h = mix(h, self.cdt.triangle(o)[m as usize] as u64);
            }
            sum = sum.wrapping_add(h);
        }
        sum.max(1)
    }

    /// Destroy and repair around a random obtuse triangle (a kick out of a stalled state,
    /// like the seed's deletion step run on infeasible states): remove the Steiner points
    /// near it, refill greedily with at most as many moves plus two, and keep the result
    /// only if it has fewer obtuse triangles, or as many with fewer points.
    pub(super) fn kick(&mut self) -> bool {
        let obt = self.cdt.obtuse_triangles();
        if obt.is_empty() {
            return false;
        }
        let t = obt[self.rand_below(obt.len())];
        let tri = self.cdt.triangle(t).map(|v| self.cdt.point(v).to_f64());
        let c = (
            (tri[0].0 + tri[1].0 + tri[2].0) / 3.0,
            (tri[0].1 + tri[1].1 + tri[2].1) / 3.0,
        );
        let long = (0..3)
            .map(|i| {
                let (p, q) = (tri[i], tri[(i + 1) % 3]);
                ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        let reach = long * (1.0 + (self.rand_below(1000) as f64 / 1000.0) * 2.0);
        let d2 = |v: VertexId, cdt: &Cdt| {
            let (x, y) = cdt.point(v).to_f64();
            (x - c.0).powi(2) + (y - c.1).powi(2)
        };
        let mut near: Vec<(f64, VertexId)> = self
            .cdt
            .steiner_vertices()
            .into_iter()
            .map(|v| (d2(v, &self.cdt), v))
            .filter(|&(d, _)| d <= reach * reach)
            .collect();
        if near.is_empty() {
            return false;
        }
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        near.truncate(MAX_KICK);
        let before = (self.cdt.obtuse_count(), self.cdt.steiner_count());
        let cp = self.cdt.checkpoint();
        let mut removed = 0;
        for &(_, v) in &near {
            if self.cdt.is_vertex(v) && self.cdt.remove(v).is_ok() {
                removed += 1;
            }
        }
        for _ in 0..removed + 2 {
            let local: Vec<TriId> = {
                let mut l: Vec<(f64, TriId)> = self
                    .cdt
                    .obtuse_triangles()
                    .into_iter()
                    .map(|t| {
                        let v = self.cdt.triangle(t)[0];
                        (d2(v, &self.cdt), t)
                    })
                    .collect();
                l.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                l.truncate(self.strategy().max_targets);
                l.into_iter().map(|x| x.1).collect()
            };
            if local.is_empty() || self.cdt.obtuse_count() == 0 {
                break;
            }
            self.greedy_move(&local);
        }
        let after = (self.cdt.obtuse_count(), self.cdt.steiner_count());
        if after < before {
            self.cdt.commit(cp);
            if self.cdt.obtuse_count() == 0 {
                self.phase = Phase::Improve;
            }
            true
        } else {
            // `best` keeps any better state met on the way: it was a real state.
            self.cdt.rollback(cp);
            if self.phase == Phase::Improve {
                self.phase = Phase::Construct;
            }
            false
        }
    }
}
