//! Owns the greedy construction move: every candidate of a few target triangles is inserted
//! on trial and priced (the move cost plus charges for needles, crowding and coordinate
//! bits), the best few get a depth-2 lookahead in the endgame, and a batch of further
//! clearly improving moves follows.

use nonobtuse_cdt::{Checkpoint, TriId, VertexId};
use nonobtuse_exact::Point;

use super::Engine;
use crate::Phase;
use crate::cost::{cost_from, trial_cost_ns};
use crate::rng::Seeded;
use crate::snap::inner_point;

/// Lookahead is on once at most this many obtuse triangles are left (or a quarter of the
/// input CDT's).
const LOOKAHEAD_FROM: usize = 8;

/// The most obtuse triangles at which the lookahead starts on large inputs (the challenge's
/// inputs start it at a quarter of at most 302).
const LOOKAHEAD_LARGE_FROM: usize = 64;

/// Root moves that get a second-level lookahead.
const LOOKAHEAD_ROOTS: usize = 4;

/// Follow-up moves evaluated per lookahead root.
const LOOKAHEAD_CHILDREN: usize = 12;

/// Extra improving moves applied in one construction step (for other targets).
const BATCH: usize = 6;

/// A new point closer than this fraction of its target's longest edge to a neighbour is
/// charged for crowding.
const CROWD_RATIO: f64 = 0.05;

/// Triangles with a smaller angle than this (degrees) count as needles in the move cost.
const SLIVER_DEG: f64 = 12.0;

impl Engine {
    /// The best greedy insertion for one of `targets` (with a depth-2 lookahead),
    /// then a batch of further clearly improving moves for other targets.
    pub(super) fn greedy_move(&mut self, targets: &[TriId]) {
        let base_ns = self.non_superseded_now();
        let base = cost_from(self.cdt.steiner_count(), base_ns, self.cdt.obtuse_count());
        // (cost, bits, order, point, obtuse vertex, hint, non-superseded count after it)
        let mut scored: Vec<(f64, u64, usize, Point, VertexId, TriId, usize)> = Vec::new();
        let mut order = 0usize;
        let mut seen: std::collections::BTreeSet<Point> = std::collections::BTreeSet::new();
        for &t in targets {
            let Some(k) = self.cdt.obtuse_corner(t) else {
                continue;
            };
            let qv = self.cdt.triangle(t)[k as usize];
            let mut cands = self.candidates(t);
            cands.sort();
            cands.dedup();
            for p in cands {
                let bits = p.bit_size();
                if bits > self.bit_cap || !seen.insert(p.clone()) {
                    continue;
                }
                if let Some((c, ns)) = self.trial(&p, t, base_ns) {
                    // Simpler coordinates win among near-equal moves (and keep later
                    // arithmetic fast).
                    let c = c + self.strategy().bit_weight * bits as f64;
                    scored.push((c, bits, order, p, qv, t, ns));
                    order += 1;
                }
            }
        }
        if scored.is_empty() {
            // Fallback that always makes progress: a point strictly inside an obtuse triangle.
            let obt = self.cdt.obtuse_triangles();
            let t = obt[self.rand_below(obt.len())];
            let tri = self.cdt.triangle(t);
            let [a, b, c] = tri.map(|v| self.cdt.point(v).clone());
            let p = inner_point(&a, &b, &c);
            self.apply(p, tri[0]);
            return;
        }
        scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        // Lookahead on the best few roots.
        let chosen = if scored.len() > 1 && self.cdt.obtuse_count() > 1 && self.lookahead() {
            let roots = scored.len().min(LOOKAHEAD_ROOTS);
            let mut best_i = 0;
            let mut best_v = f64::INFINITY;
            #[allow(clippy::needless_range_loop)]
            for i in 0..roots {
                let (c0, p, hint, ns) =
                    (scored[i].0, scored[i].3.clone(), scored[i].5, scored[i].6);
                let v = self.trial2(&p, c0, hint, ns);
                if v < best_v - 1e-9 {
                    best_v = v;
                    best_i = i;
                }
            }
            best_i
        } else {
            0
        };
        let (chosen_cost, _, _, p, qv, _, chosen_ns) = scored.remove(chosen);
        let mut used = vec![qv];
        let before = self.cdt.steiner_count();
        self.apply(p, qv);
        if self.cdt.steiner_count() > before {
            self.know_non_superseded(chosen_ns);
        }
        // Only a move that fixed nothing is followed (see `Engine::targets`).
        let follow = if chosen_cost >= base - 0.5 {
            std::mem::take(&mut self.follow)
        } else {
            Vec::new()
        };
        // Batch: other clearly improving moves for other targets, re-checked on the new
        // state (they were scored on the old one). The non-superseded count after a move is
        // the one its trial found (the same insertion into the same state): a full recount
        // per applied move was linear in the size of the state.
        let mut extra = 0;
        let mut now_ns = chosen_ns;
        for (c, bits, _, p, qv, hint, _) in scored {
            if extra >= BATCH || self.phase != Phase::Construct {
                break;
            }
            if c >= base - 0.5 || used.contains(&qv) {
                continue;
            }
            let now = cost_from(self.cdt.steiner_count(), now_ns, self.cdt.obtuse_count());
            let Some((c2, ns2)) = self.trial(&p, hint, now_ns) else {
                continue;
            };
            if c2 + self.strategy().bit_weight * (bits as f64) < now - 0.5 {
                used.push(qv);
                let before = self.cdt.steiner_count();
                self.apply(p, qv);
                now_ns = ns2;
                if self.cdt.steiner_count() > before {
                    self.know_non_superseded(ns2);
                }
                extra += 1;
            }
        }
        self.follow = follow;
    }

    /// Inserts `p` on trial and returns the cost afterwards and the non-superseded count
    /// (None if the insertion fails or adds no point).
    ///
    /// `base_ns` is the current state's non-superseded count: the trial recounts only the
    /// triangles the insertion touched (a full recount per trial dominated large states).
    pub(super) fn trial(&mut self, p: &Point, hint: TriId, base_ns: usize) -> Option<(f64, usize)> {
        let before = self.cdt.steiner_count();
        let scale = if self.cdt.is_triangle(hint) {
            self.longest_f64(hint)
        } else {
            0.0
        };
        let cp = self.cdt.checkpoint();
        let ok = self.cdt.insert_from(p.clone(), hint).is_ok() && self.cdt.steiner_count() > before;
        if !ok {
            self.cdt.rollback(cp);
            return None;
        }
        // Needles are charged net (made minus destroyed): splitting the long fans of a
        // point set's initial CDT into shorter needles is progress, not damage.
        let touched = self.cdt.touched_since(&cp);
        let needles_after = self.needles_among(&touched) as f64;
        let crowd = self.strategy().crowd_weight * self.crowding(p, &cp, scale);
        let (cost, ns) = trial_cost_ns(&mut self.cdt, cp, base_ns);
        let needles = needles_after - self.needles_among(&touched) as f64;
        Some((cost + self.strategy().sliver_weight * needles + crowd, ns))
    }

    /// Longest edge of triangle `t` (floats).
    fn longest_f64(&self, t: TriId) -> f64 {
        let [a, b, c] = self.cdt.triangle(t).map(|v| self.cdt.point(v).to_f64());
        [(a, b), (b, c), (c, a)]
            .iter()
            .map(|(p, q)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt())
            .fold(0.0, f64::max)
    }

    /// How much closer than [`CROWD_RATIO`] · `scale` the new point `p` comes to its
    /// nearest neighbour, in halvings (0 when it keeps its distance). Points crowded next
    /// to existing ones start cascades of ever smaller obtuse triangles.
    fn crowding(&self, p: &Point, cp: &Checkpoint, scale: f64) -> f64 {
        if scale <= 0.0 {
            return 0.0;
        }
        let (px, py) = p.to_f64();
        let mut nearest = f64::INFINITY;
        for t in self.cdt.created_since(cp) {
            for v in self.cdt.triangle(t) {
                let (x, y) = self.cdt.point(v).to_f64();
                let d = ((x - px).powi(2) + (y - py).powi(2)).sqrt();
                if d > 0.0 {
                    nearest = nearest.min(d);
                }
            }
        }
        let limit = CROWD_RATIO * scale;
        if nearest.is_finite() && nearest < limit {
            (limit / nearest).log2().min(8.0)
        } else {
            0.0
        }
    }

    /// Live region triangles among `ts` with a smallest angle under [`SLIVER_DEG`]
    /// (floats: a heuristic only). Needles are legal but hard to fix later: the winners'
    /// "largest empty circle" preference avoids them too.
    pub(super) fn needles_among(&self, ts: &[TriId]) -> usize {
        let cos_limit = SLIVER_DEG.to_radians().cos();
        ts.iter()
            .filter(|&&t| self.cdt.is_triangle(t) && self.cdt.in_region(t))
            .filter(|&&t| {
                let [a, b, c] = self.cdt.triangle(t).map(|v| self.cdt.point(v).to_f64());
                [(a, b, c), (b, c, a), (c, a, b)].iter().any(|&(p, q, r)| {
                    let u = (q.0 - p.0, q.1 - p.1);
                    let w = (r.0 - p.0, r.1 - p.1);
                    let nu = (u.0 * u.0 + u.1 * u.1).sqrt();
                    let nw = (w.0 * w.0 + w.1 * w.1).sqrt();
                    nu > 0.0 && nw > 0.0 && (u.0 * w.0 + u.1 * w.1) / (nu * nw) > cos_limit
                })
            })
            .count()
    }

    /// Best cost after inserting `p` and then one follow-up among triangles it created
    /// (`ns`: the non-superseded count after `p`, from its trial).
    fn trial2(&mut self, p: &Point, base: f64, hint: TriId, ns: usize) -> f64 {
        let cp = self.cdt.checkpoint();
        if self.cdt.insert_from(p.clone(), hint).is_err() {
            self.cdt.rollback(cp);
            return f64::INFINITY;
        }
        let created = self.cdt.created_since(&cp);
        let mut best = base;
        let mut kids: Vec<(Point, TriId)> = Vec::new();
        for &t in &created {
            if self.cdt.in_region(t) && self.cdt.obtuse_corner(t).is_some() {
                kids.extend(self.candidates(t).into_iter().map(|p| (p, t)));
            }
            if kids.len() >= LOOKAHEAD_CHILDREN {
                break;
            }
        }
        kids.truncate(LOOKAHEAD_CHILDREN);
        for (k, h) in &kids {
            if let Some((c, _)) = self.trial(k, *h, ns) {
                best = best.min(c);
            }
        }
        self.cdt.rollback(cp);
        best
    }

    /// Depth-2 lookahead pays off in the endgame (few obtuse triangles left, each fix likely
    /// to create another); early on, plain greedy steps are cheaper per obtuse triangle fixed.
    ///
    /// On large inputs "a quarter of the input's obtuse triangles" is no endgame (at 10,000
    /// points it is over a thousand): there the lookahead starts at
    /// [`LOOKAHEAD_LARGE_FROM`] at most.
    fn lookahead(&self) -> bool {
        let from = LOOKAHEAD_FROM.max(self.initial_obtuse / 4);
        let from = if self.n > super::LARGE_INPUT {
            from.min(LOOKAHEAD_LARGE_FROM)
        } else {
            from
        };
        self.cdt.obtuse_count() <= from
    }
}
