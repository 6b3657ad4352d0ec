//! The search engine: greedy construction (Phase A) and point removal (Phase B) on an exact
//! CDT, one deterministic step at a time.

use nonobtuse_cdt::{Cdt, TriId, VertexId, point_hash};
use nonobtuse_exact::Point;
use nonobtuse_model::{Instance, Solution};
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

use crate::cost::{cost_from, cost_of, non_superseded_count, superseded, trial_cost};
use crate::geom::{
    self, MAX_CANDIDATE_BITS, circumcenter, foot_inside, inner_point, polygon_center_candidates,
    segment_candidates,
};
use crate::improve::{Improver, MoveOutcome};
use crate::ortho::{grid_candidate, is_axis_parallel};
use crate::{Phase, Snapshot};

/// Obtuse triangles targeted per construction step.
const MAX_TARGETS: usize = 8;
/// Lookahead is on once at most this many obtuse triangles are left (or a quarter of the
/// input CDT's).
const LOOKAHEAD_FROM: usize = 8;
/// Root moves that get a second-level lookahead.
const LOOKAHEAD_ROOTS: usize = 4;
/// Follow-up moves evaluated per lookahead root.
const LOOKAHEAD_CHILDREN: usize = 12;
/// Returns to an attempt's best state before a full restart.
const MAX_RESETS: u32 = 4;
/// Extra improving moves applied in one construction step (for other targets).
const BATCH: usize = 6;
/// A new point closer than this fraction of its target's longest edge to a neighbour is
/// charged for crowding.
const CROWD_RATIO: f64 = 0.05;
/// Cost per halving of the distance below the crowding limit.
const CROWD_WEIGHT: f64 = 0.3;
/// Steiner points removed by one kick.
const MAX_KICK: usize = 8;
/// Triangles with a smaller angle than this (degrees) count as needles in the move cost.
const SLIVER_DEG: f64 = 12.0;
/// Cost per needle triangle a move creates (net of the needles it destroys).
const SLIVER_WEIGHT: f64 = 0.7;
/// Construction steps between prunes (removals of Steiner points that no longer help).
/// Every 10 steps took 7 of 8 stalling instances to a non-obtuse state in 10 s, against 4
/// without pruning; every 5 or 20 steps, pruning only once stalled, or only when the move
/// cost does not rise all did worse on the hardest ones.
const PRUNE_EVERY: u64 = 10;
/// Cost per bit of a candidate's coordinates (a tie-breaker that keeps numbers small).
const BIT_WEIGHT: f64 = 0.004;

#[derive(Clone)]
struct Best {
    obtuse: usize,
    steiner: usize,
    solution: Solution,
}

/// The search state and its bookkeeping.
pub struct Engine {
    cdt: Cdt,
    uid: String,
    rng: Pcg64,
    steps: u64,
    phase: Phase,
    axis: bool,
    threat: Vec<u32>,
    construct_steps: u64,
    construct_budget: u64,
    best: Option<Best>,
    changed: Vec<u32>,
    finished: bool,
    /// The initial CDT, for restarts.
    initial: Cdt,
    /// Construction attempts started so far (each restart varies the strategy).
    attempt: u32,
    /// Fewest obtuse triangles in this attempt, and the construction step it was reached.
    attempt_min: (usize, u64),
    n: usize,
    /// The state with the fewest obtuse triangles in this attempt.
    attempt_best: Option<Cdt>,
    /// Returns to `attempt_best` in this attempt.
    resets: u32,
    /// Phase B search (remove, merge, triple, cluster moves).
    improver: Improver,
    /// Candidates with more bits than this are skipped (scaled with the input's size).
    bit_cap: u64,
    /// Use the terminal-edge (LEPP) fallback when stalled. Off on axis-parallel inputs
    /// without constraints, where the grid candidates do better; with prunes it took the
    /// last stalling point sets to non-obtuse states (without prunes it hurt them).
    lepp: bool,
    /// Obtuse triangles in the CDT of the input.
    initial_obtuse: usize,
    /// Per vertex id: the [`Engine::star_signature`] at which a prune last failed to remove
    /// it (0: none). Removal only depends on the star, so an unchanged star is skipped: on
    /// large states most Steiner points are far from recent moves.
    prune_failed: Vec<u64>,
}

impl Engine {
    /// Builds the initial CDT.
    pub fn new(instance: &Instance, seed: u64) -> Result<Engine, String> {
        Engine::start(instance, seed, None)
    }

    /// Starts from a given state of `instance` (a warm start, for example
    /// `improve::cdt_from_solution`): construction continues if it has obtuse triangles,
    /// improvement otherwise. Restarts still go back to the plain CDT of the input.
    pub fn from_cdt(instance: &Instance, seed: u64, start: Cdt) -> Result<Engine, String> {
        Engine::start(instance, seed, Some(start))
    }

    fn start(instance: &Instance, seed: u64, start: Option<Cdt>) -> Result<Engine, String> {
        let cdt_initial = Cdt::new(
            instance.points.clone(),
            &instance.boundary,
            &instance.constraints,
        )
        .map_err(|e| e.to_string())?;
        let cdt = start.unwrap_or_else(|| cdt_initial.clone());
        let cdt_initial_obtuse = cdt_initial.obtuse_count();
        let n = instance.points.len() as u64;
        let mut e = Engine {
            cdt,
            uid: instance.uid.clone(),
            rng: Pcg64::seed_from_u64(seed),
            steps: 0,
            phase: Phase::Construct,
            axis: is_axis_parallel(instance),
            threat: Vec::new(),
            construct_steps: 0,
            construct_budget: 400 * n + 20_000,
            best: None,
            changed: Vec::new(),
            finished: false,
            initial: cdt_initial,
            attempt: 0,
            attempt_min: (usize::MAX, 0),
            n: n as usize,
            attempt_best: None,
            resets: 0,
            improver: Improver::new(seed ^ 0x9e37_79b9_7f4a_7c15),
            bit_cap: instance
                .points
                .iter()
                .map(|p| 6 * p.bit_size())
                .max()
                .unwrap_or(0)
                .max(MAX_CANDIDATE_BITS),
            lepp: !instance.constraints.is_empty() || !is_axis_parallel(instance),
            initial_obtuse: cdt_initial_obtuse,
            prune_failed: Vec::new(),
        };
        e.record_best();
        if e.cdt.obtuse_count() == 0 {
            e.phase = Phase::Improve;
        }
        Ok(e)
    }

    /// Steps done.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Obtuse triangles now.
    pub fn obtuse(&self) -> usize {
        self.cdt.obtuse_count()
    }
    /// Steiner points now.
    pub fn steiner(&self) -> usize {
        self.cdt.steiner_count()
    }
    /// Current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }
    /// Nothing left to do.
    pub fn finished(&self) -> bool {
        self.finished
    }
    /// The read-only CDT (for tests and tools).
    pub fn cdt(&self) -> &Cdt {
        &self.cdt
    }

    /// Steiner count of the best non-obtuse state.
    pub fn best_feasible_steiner(&self) -> Option<usize> {
        self.best
            .as_ref()
            .filter(|b| b.obtuse == 0)
            .map(|b| b.steiner)
    }

    /// The best solution so far (without solver meta).
    pub fn best_solution(&self) -> Option<Solution> {
        self.best.as_ref().map(|b| b.solution.clone())
    }

    fn rand_below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.rng.next_u64() % n as u64) as usize
        }
    }

    fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            let j = self.rand_below(i + 1);
            v.swap(i, j);
        }
    }

    fn solution(&self) -> Solution {
        let n = self.cdt.num_input();
        let steiner = self.cdt.steiner_vertices();
        let mut index = vec![usize::MAX; self.max_id() + 1];
        for (i, slot) in index.iter_mut().enumerate().take(n) {
            *slot = i;
        }
        for (k, &v) in steiner.iter().enumerate() {
            index[v as usize] = n + k;
        }
        let edges = self
            .cdt
            .region_edges()
            .into_iter()
            .map(|[a, b]| [index[a as usize], index[b as usize]])
            .collect();
        Solution {
            instance_uid: self.uid.clone(),
            steiner: steiner.iter().map(|&v| self.cdt.point(v).clone()).collect(),
            edges,
            meta: serde_json::Map::new(),
        }
    }

    fn max_id(&self) -> usize {
        let n = self.cdt.num_input();
        let s = self
            .cdt
            .steiner_vertices()
            .last()
            .map(|&v| v as usize)
            .unwrap_or(0);
        s.max(n.saturating_sub(1))
    }

    fn record_best(&mut self) {
        let obtuse = self.cdt.obtuse_count();
        let steiner = self.cdt.steiner_count();
        let better = match &self.best {
            None => true,
            Some(b) => (obtuse, steiner) < (b.obtuse, b.steiner),
        };
        if better {
            let solution = self.solution();
            self.best = Some(Best {
                obtuse,
                steiner,
                solution,
            });
        }
    }

    /// One unit of work.
    pub fn step(&mut self) {
        if self.finished {
            return;
        }
        self.steps += 1;
        match self.phase {
            Phase::Construct => self.construct_step(),
            Phase::Improve => self.improve_step(),
            Phase::Done => self.finished = true,
        }
    }

    // ---------------------------------------------------------------- Phase A

    fn targets(&mut self) -> Vec<TriId> {
        let obt = self.cdt.obtuse_triangles();
        let mut ns: Vec<TriId> = Vec::new();
        let mut facing: Vec<TriId> = Vec::new();
        let mut rest: Vec<TriId> = Vec::new();
        for &t in &obt {
            let k = self.cdt.obtuse_corner(t).unwrap_or(0);
            if self.cdt.is_constrained(t, k) {
                facing.push(t);
            } else if !superseded(&self.cdt, t) {
                ns.push(t);
            } else {
                rest.push(t);
            }
        }
        self.shuffle(&mut ns);
        self.shuffle(&mut facing);
        self.shuffle(&mut rest);
        let mut out: Vec<TriId> = Vec::new();
        let limit = self.max_targets();
        facing.truncate(limit / 2);
        out.extend(facing);
        let room = limit.saturating_sub(out.len());
        ns.truncate(room);
        out.extend(ns);
        if out.is_empty() {
            rest.truncate(limit);
            out = rest;
        }
        out
    }

    /// The CCW cycle of triangle `t` starting at corner `k`, with the owner (triangle, edge
    /// index) of each cycle edge `cycle[i] -> cycle[i + 1]`.
    fn tri_cycle(&self, t: TriId, k: u8) -> Vec<(VertexId, Option<(TriId, u8)>)> {
        let tri = self.cdt.triangle(t);
        let k = k as usize;
        (0..3)
            .map(|j| (tri[(k + j) % 3], Some((t, ((k + j + 2) % 3) as u8))))
            .collect()
    }

    /// Grows a CCW cycle across its unconstrained edges (those selected by `pick`) by the
    /// triangle on the other side, keeping the cycle simple.
    fn expand(
        &self,
        cycle: &[(VertexId, Option<(TriId, u8)>)],
        used: &mut Vec<TriId>,
        pick: &dyn Fn(usize) -> bool,
    ) -> Vec<(VertexId, Option<(TriId, u8)>)> {
        let mut next: Vec<(VertexId, Option<(TriId, u8)>)> = Vec::new();
        let m = cycle.len();
        for (i, &(v, e)) in cycle.iter().enumerate() {
            next.push((v, e));
            if !pick(i) {
                continue;
            }
            let Some((owner, ei)) = e else {
                continue;
            };
            if self.cdt.is_constrained(owner, ei) {
                continue;
            }
            let Some(n) = self.cdt.neighbor(owner, ei) else {
                continue;
            };
            if !self.cdt.in_region(n) || used.contains(&n) {
                continue;
            }
            let w = cycle[(i + 1) % m].0;
            let nt = self.cdt.triangle(n);
            let Some(r) = nt.iter().copied().find(|&x| x != v && x != w) else {
                continue;
            };
            if cycle.iter().any(|c| c.0 == r) || next.iter().any(|c| c.0 == r) {
                continue;
            }
            let idx = |x: VertexId| (0..3).find(|&j| nt[j] == x).map(|j| j as u8);
            let (Some(iv), Some(iw)) = (idx(v), idx(w)) else {
                continue;
            };
            used.push(n);
            // edge v -> r is opposite w; edge r -> w is opposite v.
            let last = next.len() - 1;
            next[last].1 = Some((n, iw));
            next.push((r, Some((n, iv))));
        }
        next
    }

    fn cycle_points(&self, cycle: &[(VertexId, Option<(TriId, u8)>)]) -> Vec<Point> {
        cycle.iter().map(|c| self.cdt.point(c.0).clone()).collect()
    }

    /// Chain edges (p, q) bounding the one-ring of segment edge `i` of triangle `t`.
    fn side_chain(&self, t: TriId, i: u8) -> Vec<(Point, Point)> {
        let tri = self.cdt.triangle(t);
        let i = i as usize;
        let apex = tri[i];
        let u = tri[(i + 1) % 3];
        let w = tri[(i + 2) % 3];
        let mut out = Vec::new();
        // edges w -> apex (opposite u) and apex -> u (opposite w)
        for (p, q, e) in [(w, apex, (i + 1) % 3), (apex, u, (i + 2) % 3)] {
            let e = e as u8;
            let mut expanded = false;
            if !self.cdt.is_constrained(t, e)
                && let Some(n) = self.cdt.neighbor(t, e)
                && self.cdt.in_region(n)
            {
                let nt = self.cdt.triangle(n);
                if let Some(r) = nt.iter().copied().find(|&x| x != p && x != q) {
                    out.push((self.cdt.point(p).clone(), self.cdt.point(r).clone()));
                    out.push((self.cdt.point(r).clone(), self.cdt.point(q).clone()));
                    expanded = true;
                }
            }
            if !expanded {
                out.push((self.cdt.point(p).clone(), self.cdt.point(q).clone()));
            }
        }
        out
    }

    fn threat_of(&self, v: VertexId) -> u32 {
        self.threat.get(v as usize).copied().unwrap_or(0)
    }

    fn bump_threat(&mut self, v: VertexId) {
        let i = v as usize;
        if self.threat.len() <= i {
            self.threat.resize(i + 1, 0);
        }
        self.threat[i] += 1;
    }

    /// Candidate points for fixing triangle `t` (obtuse at corner `k`).
    fn candidates(&self, t: TriId) -> Vec<Point> {
        let Some(k) = self.cdt.obtuse_corner(t) else {
            return Vec::new();
        };
        let tri = self.cdt.triangle(t);
        let ku = k as usize;
        let qv = tri[ku];
        let q = self.cdt.point(qv);
        let a = self.cdt.point(tri[(ku + 1) % 3]);
        let b = self.cdt.point(tri[(ku + 2) % 3]);
        let threat = self.threat_of(qv);
        let mut out: Vec<Point> = Vec::new();
        let centroid = inner_point(q, a, b);
        if threat >= 20 {
            out.push(centroid);
            return out;
        }
        let cc = {
            let (qx, qy) = q.to_f64();
            let (ax, ay) = a.to_f64();
            let (bx, by) = b.to_f64();
            let (ux, uy) = (ax - qx, ay - qy);
            let (vx, vy) = (bx - qx, by - qy);
            let d = 2.0 * (ux * vy - uy * vx);
            let (u2, v2) = (ux * ux + uy * uy, vx * vx + vy * vy);
            let cx = qx + (vy * u2 - uy * v2) / d;
            let cy = qy + (ux * v2 - vx * u2) / d;
            let r = ((cx - qx).powi(2) + (cy - qy).powi(2)).sqrt();
            geom::snap(cx, cy, r / 64.0).or_else(|| circumcenter(q, a, b))
        };
        if threat >= 10 {
            if let Some(c) = cc
                && c.bit_size() <= MAX_CANDIDATE_BITS
            {
                out.push(c);
            }
            if let Some(f) = foot_inside(q, a, b) {
                out.push(f);
            }
            out.push(Point::midpoint(a, b));
            out.push(centroid);
            return out;
        }
        // 1. Altitude foot of the obtuse vertex on its long edge.
        if let Some(f) = foot_inside(q, a, b) {
            out.push(f);
        }
        // 2. Points on the long edge when it is a constrained segment.
        if self.cdt.is_constrained(t, k) {
            let mut chain = self.side_chain(t, k);
            if let Some(n) = self.cdt.neighbor(t, k)
                && self.cdt.in_region(n)
                && let Some(j) = (0..3u8).find(|&j| self.cdt.neighbor(n, j) == Some(t))
            {
                chain.extend(self.side_chain(n, j));
            }
            out.extend(segment_candidates(a, b, &chain));
        } else {
            // 3. Polygon centres of T with its neighbour(s).
            let tc = self.tri_cycle(t, k);
            let mut used = vec![t];
            // tri_cycle starts at q: edge 1 (a -> b) is the long edge.
            let quad = self.expand(&tc, &mut used, &|i| i == 1);
            let hex = self.expand(&quad, &mut used, &|_| true);
            for poly in [&quad, &hex] {
                let pts = self.cycle_points(poly);
                for (v, x) in polygon_center_candidates(&pts, 4) {
                    if v <= 1 {
                        out.push(x);
                    }
                }
            }
        }
        // 4. Other constrained edges of T: feet of the opposite vertex.
        for e in 0..3u8 {
            if e != k && self.cdt.is_constrained(t, e) {
                let p = self.cdt.point(tri[e as usize]);
                let u = self.cdt.point(tri[(e as usize + 1) % 3]);
                let w = self.cdt.point(tri[(e as usize + 2) % 3]);
                if let Some(f) = foot_inside(p, u, w) {
                    out.push(f);
                }
            }
        }
        // 5. Grid point on axis-parallel inputs.
        if self.axis
            && let Some(g) = grid_candidate(&self.cdt, t, k)
        {
            out.push(g);
        }
        // 6. Circumcentre, midpoint of the long edge, centroid.
        if let Some(c) = cc
            && c.bit_size() <= MAX_CANDIDATE_BITS
        {
            out.push(c);
        }
        out.push(Point::midpoint(a, b));
        out.push(centroid);
        out
    }

    /// Inserts `p` on trial and returns the cost afterwards (None if the insertion fails or
    /// adds no point).
    ///
    /// `base_ns` is the current state's non-superseded count: the trial recounts only the
    /// triangles the insertion touched (a full recount per trial dominated large states).
    fn trial(&mut self, p: &Point, hint: TriId, base_ns: usize) -> Option<f64> {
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
        let crowd = self.crowd_weight() * self.crowding(p, &cp, scale);
        let cost = trial_cost(&mut self.cdt, cp, base_ns);
        let needles = needles_after - self.needles_among(&touched) as f64;
        Some(cost + self.sliver_weight() * needles + crowd)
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
    fn crowding(&self, p: &Point, cp: &nonobtuse_cdt::Checkpoint, scale: f64) -> f64 {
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
    fn needles_among(&self, ts: &[TriId]) -> usize {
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

    /// Best cost after inserting `p` and then one follow-up among triangles it created.
    fn trial2(&mut self, p: &Point, base: f64, hint: TriId) -> f64 {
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
        let ns = non_superseded_count(&self.cdt);
        for (k, h) in &kids {
            if let Some(c) = self.trial(k, *h, ns) {
                best = best.min(c);
            }
        }
        self.cdt.rollback(cp);
        best
    }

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
    fn lepp_point(&self, t: TriId) -> Option<Point> {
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
                if let Some(s) = geom::snap(mx, my, r)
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
    fn lepp_step(&mut self) -> bool {
        let obt = self.cdt.obtuse_triangles();
        if obt.is_empty() {
            return false;
        }
        let start = self.rand_below(obt.len());
        for j in 0..obt.len() {
            let t = obt[(start + j) % obt.len()];
            if let Some(p) = self.lepp_point(t)
                && p.bit_size() <= self.bit_cap
                && self.cdt.locate(&p) != nonobtuse_cdt::Location::Outside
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

    fn construct_step(&mut self) {
        self.construct_steps += 1;
        if self.cdt.obtuse_count() == 0 {
            self.phase = Phase::Improve;
            return;
        }
        if self.construct_steps > self.construct_budget {
            self.phase = Phase::Done;
            self.finished = true;
            return;
        }
        let obt = self.cdt.obtuse_count();
        if obt < self.attempt_min.0 {
            self.attempt_min = (obt, self.construct_steps);
            self.attempt_best = Some(self.cdt.clone());
        }
        let stall = 40 + self.n as u64 / 2;
        if self.construct_steps - self.attempt_min.1 > stall
            || self.cdt.steiner_count() > 6 * self.n + 100
        {
            if self.resets < MAX_RESETS
                && let Some(best) = self.attempt_best.clone()
            {
                // Go back to this attempt's best state and continue with another strategy.
                self.resets += 1;
                self.attempt += 1;
                self.cdt = best;
                self.threat.clear();
                self.changed.clear();
                self.attempt_min.1 = self.construct_steps;
            } else {
                self.restart();
            }
            return;
        }
        let since_best = self.construct_steps - self.attempt_min.1;
        if self.lepp {
            // Stalled: every other step refines at the terminal edge of an obtuse
            // triangle's longest-edge path instead of the greedy move.
            if since_best > stall / 3 && self.construct_steps.is_multiple_of(2) && self.lepp_step()
            {
                return;
            }
        }
        if since_best > stall / 3 && self.construct_steps % 3 == 1 && self.kick() {
            return;
        }
        // On axis-parallel inputs only once stalled: grid points that look redundant now
        // are often needed later (pruning them always cost 5 points on the 13 ortho
        // instances).
        let prune_now = !self.axis || since_best > stall / 3;
        if prune_now && self.construct_steps.is_multiple_of(PRUNE_EVERY) && self.prune() > 0 {
            return;
        }
        let targets = self.targets();
        self.greedy_move(&targets);
    }

    /// Removes every Steiner point (largest coordinates first) whose removal leaves no more
    /// obtuse triangles than before; returns how many went. Keeps a stalled construction
    /// from piling up points (and long coordinates) that no longer help.
    fn prune(&mut self) -> usize {
        let mut vs: Vec<(u64, VertexId)> = self
            .cdt
            .steiner_vertices()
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
    fn star_signature(&self, v: VertexId) -> u64 {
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
    fn kick(&mut self) -> bool {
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
                l.truncate(self.max_targets());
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

    /// The best greedy insertion for one of `targets` (with a depth-2 lookahead),
    /// then a batch of further clearly improving moves for other targets.
    fn greedy_move(&mut self, targets: &[TriId]) {
        let base_ns = non_superseded_count(&self.cdt);
        let base = cost_from(self.cdt.steiner_count(), base_ns, self.cdt.obtuse_count());
        let mut scored: Vec<(f64, u64, usize, Point, VertexId, TriId)> = Vec::new();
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
                if let Some(c) = self.trial(&p, t, base_ns) {
                    // Simpler coordinates win among near-equal moves (and keep later
                    // arithmetic fast).
                    let c = c + self.bit_weight() * bits as f64;
                    scored.push((c, bits, order, p, qv, t));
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
        if std::env::var_os("NONOBTUSE_DEBUG_CANDS").is_some() {
            for s in &scored {
                eprintln!(
                    "   cand cost={:.2} bits={} target_v={} {}",
                    s.0, s.1, s.4, s.3
                );
            }
        }
        // Lookahead on the best few roots.
        let chosen = if scored.len() > 1 && self.cdt.obtuse_count() > 1 && self.lookahead() {
            let roots = scored.len().min(LOOKAHEAD_ROOTS);
            let mut best_i = 0;
            let mut best_v = f64::INFINITY;
            #[allow(clippy::needless_range_loop)]
            for i in 0..roots {
                let (c0, p, hint) = (scored[i].0, scored[i].3.clone(), scored[i].5);
                let v = self.trial2(&p, c0, hint);
                if v < best_v - 1e-9 {
                    best_v = v;
                    best_i = i;
                }
            }
            best_i
        } else {
            0
        };
        let (_, _, _, p, qv, _) = scored.remove(chosen);
        let mut used = vec![qv];
        self.apply(p, qv);
        // Batch: other clearly improving moves for other targets, re-checked on the new
        // state (they were scored on the old one).
        let mut extra = 0;
        let mut now_ns = non_superseded_count(&self.cdt);
        for (c, bits, _, p, qv, hint) in scored {
            if extra >= BATCH || self.phase != Phase::Construct {
                break;
            }
            if c >= base - 0.5 || used.contains(&qv) {
                continue;
            }
            let now = cost_from(self.cdt.steiner_count(), now_ns, self.cdt.obtuse_count());
            let Some(c2) = self.trial(&p, hint, now_ns) else {
                continue;
            };
            if c2 + self.bit_weight() * (bits as f64) < now - 0.5 {
                used.push(qv);
                self.apply(p, qv);
                now_ns = non_superseded_count(&self.cdt);
                extra += 1;
            }
        }
    }

    /// Cost per coordinate bit in this attempt.
    fn bit_weight(&self) -> f64 {
        [BIT_WEIGHT, 0.0, 5.0 * BIT_WEIGHT][(self.attempt as usize / 2) % 3]
    }

    /// Off on axis-parallel inputs, like the needle charge (grid points sit close together).
    fn crowd_weight(&self) -> f64 {
        if self.axis { 0.0 } else { CROWD_WEIGHT }
    }

    /// Depth-2 lookahead pays off in the endgame (few obtuse triangles left, each fix likely
    /// to create another); early on, plain greedy steps are cheaper per obtuse triangle fixed.
    fn lookahead(&self) -> bool {
        self.cdt.obtuse_count() <= LOOKAHEAD_FROM.max(self.initial_obtuse / 4)
    }

    /// Cost per needle triangle created (net), in this attempt.
    /// Off on axis-parallel inputs: the grid method's thin rectangles split into needles
    /// that are right-angled and final.
    fn sliver_weight(&self) -> f64 {
        if self.axis {
            return 0.0;
        }
        [SLIVER_WEIGHT, 2.0 * SLIVER_WEIGHT, 0.5 * SLIVER_WEIGHT][self.attempt as usize % 3]
    }

    /// Obtuse triangles targeted per step in this attempt.
    fn max_targets(&self) -> usize {
        [MAX_TARGETS, MAX_TARGETS / 2, MAX_TARGETS * 3 / 2][self.attempt as usize % 3]
    }

    /// Starts a new construction attempt from the initial CDT with the next strategy.
    fn restart(&mut self) {
        self.attempt += 1;
        self.cdt = self.initial.clone();
        self.threat.clear();
        self.changed.clear();
        self.attempt_min = (usize::MAX, self.construct_steps);
        self.attempt_best = None;
        self.resets = 0;
        self.phase = if self.cdt.obtuse_count() == 0 {
            Phase::Improve
        } else {
            Phase::Construct
        };
    }

    fn apply(&mut self, p: Point, target_vertex: VertexId) {
        self.bump_threat(target_vertex);
        self.changed.clear();
        match self.cdt.insert(p) {
            Ok(v) => {
                self.changed.push(v);
                self.bump_threat(v);
                if let Some(t) = self.threat.get_mut(v as usize) {
                    *t = 0;
                }
            }
            Err(_) => {
                // Nothing inserted: raise the threat so the next attempt uses fallbacks.
                self.bump_threat(target_vertex);
            }
        }
        self.record_best();
        if self.cdt.obtuse_count() == 0 {
            self.phase = Phase::Improve;
        }
    }

    // ---------------------------------------------------------------- Phase B

    fn improve_step(&mut self) {
        if self.cdt.obtuse_count() > 0 {
            // Not expected (the improver keeps the state non-obtuse): construct again.
            self.phase = Phase::Construct;
            return;
        }
        self.changed.clear();
        match self.improver.step(&mut self.cdt) {
            MoveOutcome::Improved { .. } | MoveOutcome::Plateau { .. } => self.record_best(),
            MoveOutcome::Failed { .. } => {}
            MoveOutcome::Idle => {
                self.phase = Phase::Done;
                self.finished = true;
            }
        }
    }

    /// A one-line description of the current state (set `NONOBTUSE_DEBUG_TRIS` to list
    /// the obtuse triangles too).
    pub fn debug_state(&self) -> String {
        let bits = self
            .cdt
            .steiner_vertices()
            .iter()
            .map(|&v| self.cdt.point(v).bit_size())
            .max()
            .unwrap_or(0);
        let mut extra = String::new();
        if std::env::var_os("NONOBTUSE_DEBUG_TRIS").is_some() {
            for t in self.cdt.obtuse_triangles() {
                let tri = self.cdt.triangle(t);
                let k = self.cdt.obtuse_corner(t).unwrap_or(0);
                extra.push_str(&format!(
                    "\n   tri {t} corner {k} sup={} constrained={:?}: {:?}",
                    superseded(&self.cdt, t),
                    (0..3u8)
                        .map(|i| self.cdt.is_constrained(t, i))
                        .collect::<Vec<_>>(),
                    tri.map(|v| self.cdt.point(v).to_f64())
                ));
            }
        }
        format!(
            "phase={:?} steps={} steiner={} obtuse={} cost={:.1} maxbits={} attempt={}{extra}",
            self.phase,
            self.steps,
            self.cdt.steiner_count(),
            self.cdt.obtuse_count(),
            cost_of(&self.cdt),
            bits,
            self.attempt,
        )
    }

    /// The current triangulation for drawing.
    pub fn snapshot(&self) -> Snapshot {
        let max = self.max_id();
        let mut positions = vec![f64::NAN; 2 * (max + 1)];
        let n = self.cdt.num_input();
        let live = (0..n as VertexId).chain(self.cdt.steiner_vertices());
        for v in live {
            let (x, y) = self.cdt.point(v).to_f64();
            positions[2 * v as usize] = x;
            positions[2 * v as usize + 1] = y;
        }
        let mut triangles = Vec::new();
        let mut obtuse = Vec::new();
        let mut constrained_edges = Vec::new();
        for t in self.cdt.region_triangles() {
            let tri = self.cdt.triangle(t);
            triangles.extend_from_slice(&tri);
            obtuse.push(self.cdt.obtuse_corner(t).map(|c| c + 1).unwrap_or(0));
            for i in 0..3u8 {
                if self.cdt.is_constrained(t, i) {
                    let a = tri[(i as usize + 1) % 3];
                    let b = tri[(i as usize + 2) % 3];
                    let neighbour_in = self
                        .cdt
                        .neighbor(t, i)
                        .is_some_and(|n| self.cdt.in_region(n));
                    // each constrained edge once: from the lower id side, or when alone
                    if !neighbour_in || a < b {
                        constrained_edges.push(a);
                        constrained_edges.push(b);
                    }
                }
            }
        }
        Snapshot {
            positions,
            triangles,
            obtuse,
            constrained_edges,
            num_input: n as u32,
            changed: self.changed.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inst(points: &[(i64, i64)], boundary: &[usize]) -> Instance {
        Instance {
            uid: "t".into(),
            points: points.iter().map(|&(x, y)| Point::from_i64(x, y)).collect(),
            boundary: boundary.to_vec(),
            constraints: Vec::new(),
            warnings: Vec::new(),
        }
    }

    #[test]
    fn lepp_point_on_constrained_long_edge_is_the_foot() {
        // One triangle obtuse at (4, 1) over the boundary edge (0,0)-(10,0).
        let e = Engine::new(&inst(&[(0, 0), (10, 0), (4, 1)], &[0, 1, 2]), 0).unwrap();
        let t = e.cdt.obtuse_triangles()[0];
        assert_eq!(e.lepp_point(t), Some(Point::from_i64(4, 0)));
    }

    #[test]
    fn lepp_follows_the_path_to_the_terminal_pair() {
        // Obtuse triangle (0,0),(20,0),(10,9) (96°) above an acute one whose longest edge is
        // the shared one: the terminal pair's shared edge gets a point near its midpoint.
        let e = Engine::new(
            &inst(&[(0, 0), (10, -12), (20, 0), (10, 9)], &[0, 1, 2, 3]),
            0,
        )
        .unwrap();
        let obt = e.cdt.obtuse_triangles();
        assert_eq!(obt.len(), 1);
        let p = e.lepp_point(obt[0]).unwrap();
        assert_eq!(p.y(), &nonobtuse_exact::BigRational::from_integer(0.into()));
        let (x, _) = p.to_f64();
        assert!((x - 10.0).abs() <= 20.0 / 64.0);
    }

    fn challenge(uid: &str) -> Instance {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/instances/challenge")
            .join(format!("{uid}.instance.json"));
        nonobtuse_model::parse_instance(&std::fs::read_to_string(path).unwrap()).unwrap()
    }

    #[test]
    fn kicks_never_make_the_state_worse_and_keep_the_kernel_valid() {
        let inst = challenge("simple-polygon-exterior_20_2a7302a0");
        let mut e = Engine::new(&inst, 5).unwrap();
        // A partly constructed state with obtuse triangles left.
        for _ in 0..6 {
            e.construct_step();
        }
        let mut accepted = 0;
        for _ in 0..40 {
            if e.cdt.obtuse_count() == 0 {
                break;
            }
            let before = (e.cdt.obtuse_count(), e.cdt.steiner_count());
            let ok = e.kick();
            let after = (e.cdt.obtuse_count(), e.cdt.steiner_count());
            e.cdt.check_invariants().unwrap();
            if ok {
                accepted += 1;
                assert!(after < before, "{before:?} -> {after:?}");
            } else {
                assert_eq!(after, before);
            }
        }
        assert!(accepted > 0, "no kick was ever accepted");
    }

    #[test]
    fn trial_cost_matches_a_full_recount() {
        let inst = challenge("point-set_60_27bc003d");
        let mut e = Engine::new(&inst, 2).unwrap();
        for _ in 0..5 {
            e.construct_step();
        }
        let base = non_superseded_count(&e.cdt);
        let mut checked = 0;
        for t in e.cdt.obtuse_triangles().into_iter().take(12) {
            for p in e.candidates(t) {
                let cp = e.cdt.checkpoint();
                if e.cdt.insert_from(p, t).is_err() {
                    e.cdt.rollback(cp);
                    continue;
                }
                let full = cost_of(&e.cdt);
                assert_eq!(trial_cost(&mut e.cdt, cp, base), full);
                checked += 1;
            }
        }
        assert!(checked >= 20, "only {checked} trial insertions");
    }

    #[test]
    fn prunes_remove_points_without_adding_obtuse_triangles() {
        let inst = challenge("point-set_60_27bc003d");
        let mut e = Engine::new(&inst, 3).unwrap();
        // Plain greedy steps (no prunes, kicks or resets) pile up some points first.
        for _ in 0..40 {
            let targets = e.targets();
            if targets.is_empty() {
                break;
            }
            e.greedy_move(&targets);
        }
        let (obtuse, steiner) = (e.cdt.obtuse_count(), e.cdt.steiner_count());
        let removed = e.prune();
        e.cdt.check_invariants().unwrap();
        assert!(e.cdt.obtuse_count() <= obtuse);
        assert_eq!(e.cdt.steiner_count(), steiner - removed);
        assert!(
            removed > 0,
            "greedy steps always leave some points that no longer help"
        );
    }

    #[test]
    fn prunes_skip_only_points_whose_removal_still_fails() {
        let inst = challenge("point-set_60_27bc003d");
        let mut e = Engine::new(&inst, 5).unwrap();
        let mut checked = 0;
        for round in 0..6 {
            for _ in 0..15 {
                let targets = e.targets();
                if targets.is_empty() {
                    break;
                }
                e.greedy_move(&targets);
            }
            e.prune();
            // Every point the next prune would skip really stays: removing it fails or adds
            // an obtuse triangle.
            for v in e.cdt.steiner_vertices() {
                if e.prune_failed.get(v as usize) != Some(&e.star_signature(v)) {
                    continue;
                }
                let before = e.cdt.obtuse_count();
                let cp = e.cdt.checkpoint();
                let removable = e.cdt.remove(v).is_ok() && e.cdt.obtuse_count() <= before;
                e.cdt.rollback(cp);
                assert!(
                    !removable,
                    "round {round}: vertex {v} was skipped but removable"
                );
                checked += 1;
            }
        }
        assert!(checked > 0, "some points were skipped");
    }

    #[test]
    fn needles_are_counted() {
        // A right triangle split by a point next to its hypotenuse: the flat triangle on the
        // hypotenuse is a needle, the other two are not.
        let mut e = Engine::new(&inst(&[(0, 0), (100, 0), (0, 100)], &[0, 1, 2]), 0).unwrap();
        let cp = e.cdt.checkpoint();
        e.cdt.insert(Point::from_i64(49, 50)).unwrap();
        assert_eq!(e.needles_among(&e.cdt.created_since(&cp)), 1);
        e.cdt.rollback(cp);
        let cp = e.cdt.checkpoint();
        e.cdt.insert(Point::from_i64(30, 30)).unwrap();
        assert_eq!(e.needles_among(&e.cdt.created_since(&cp)), 0);
    }
}
