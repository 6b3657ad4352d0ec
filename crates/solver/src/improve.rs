//! Improvement moves on a non-obtuse state (algorithms.md §6.3 Phase B and C).
//!
//! An [`Improver`] works on a [`Cdt`] without obtuse region triangles and only ever leaves it
//! in such a state, with fewer (or, for plateau moves, as many) Steiner points. Every move is
//! a trial on the kernel between a checkpoint and a commit or rollback:
//!
//! - **remove**: delete one Steiner point;
//! - **merge** (2 → 1) and **triple** (3 → 2): delete adjacent Steiner points, then re-solve
//!   the hole: single points from the exact polygon-centre conditions over the hole's boundary
//!   polygon (and over each part of it cut by a constraint), simple points on the hole's
//!   constrained edges, and the local candidates of the obtuse triangles left;
//! - **cluster** (Gwamegi's destroy-and-repair, §1): delete every Steiner point within
//!   `r = sqrt(U·w)·d` of a random seed point (d = distance to its nearest Steiner
//!   neighbour), then repair with at most k − 1 insertions (greedy while more than two are
//!   left, then the small search below); `w` starts at 2, grows by 1 after a full round of
//!   failures and is reset to 2 after a success;
//! - **relocate** (plateau): move one point to another exact fan centre of its hole that
//!   keeps the state non-obtuse.
//!
//! The first unit of work queues a sweep: every removal, every merge of adjacent points and
//! some triples. After every accepted move the changed neighbourhood is queued again (local
//! re-examination); when the queue runs dry a round of cluster moves and relocations (half
//! each) follows, and coordinates are polished.
//!
//! Repairs with two insertions left are a depth-2 search: the cheapest few first insertions
//! (cost `#Steiner + 2·#non-superseded + 1.1·#obtuse`), each followed by an exhaustive
//! single-point search for the last one. Failed moves are kept cheap by necessary conditions
//! checked in floating point before any exact construction: a last point must lie in every
//! obtuse triangle's circumdisk (so the disks must meet pairwise, and two points need the
//! disks to split into two pairwise-meeting groups), and a candidate for one obtuse triangle
//! must lie in its circumdisk. Floats only prune; every acceptance is an exact insertion
//! into the kernel followed by its exact obtuse count.
//!
//! Work comes in cheap deterministic units ([`Improver::step`]); a seed and a number of steps
//! reproduce a run. [`polish`] simplifies coordinates (Phase C) and [`cdt_from_solution`] warm
//! starts from a solution.

use nonobtuse_cdt::{Cdt, Location, TriId, VertexId};
use nonobtuse_exact::{BigRational, Point, SegmentPosition, on_segment};
use nonobtuse_model::{Instance, Solution};
use num_traits::{One, Signed};
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::cost::{non_superseded_count, superseded, trial_cost};
use crate::geom::{
    self, MAX_CANDIDATE_BITS, build_recipe, fan_violations, foot_inside, strictly_inside,
};

/// Largest cluster removed by one destroy-and-repair move.
const MAX_CLUSTER: usize = 10;
/// Largest cluster weight `w` (the radius factor grows like sqrt(w)).
const MAX_WEIGHT: f64 = 40.0;
/// Probability that a cluster move may re-solve with as many points as it removed and
/// accepts an equal count (a plateau walk; otherwise it must save a point). Walking more
/// keeps the search moving once strict improvements get rare: on four 250-point instances
/// (2 seeds, 30 s CPU) 0.05 / 0.2 / 0.4 / 0.7 / 1.0 gave 1,645 / 1,622 / 1,614 / 1,602 /
/// 1,604 points, and on the quick set at 10 s 0.7 gave 997 against 1,008.
const PLATEAU_P: f64 = 0.7;
/// Probability that a cluster-round slot tries a relocation instead.
const RELOCATE_P: f64 = 0.5;
/// Candidates tried per re-solve of a hole.
const MAX_HOLE_TRIALS: usize = 96;
/// Candidates scored per greedy repair insertion.
const MAX_REPAIR_TRIALS: usize = 40;
/// Obtuse triangles targeted per greedy repair insertion.
const REPAIR_TARGETS: usize = 6;
/// Obtuse triangles whose local candidates join a hole's single-point candidates.
const HOLE_LOCAL_TARGETS: usize = 3;
/// First choices tried when two insertions are left (each followed by a full single-point
/// search for the last one).
const BRANCHES_LAST: usize = 4;
/// Triple tasks per sweep, as a multiple of the Steiner count.
const TRIPLES_PER_POINT: usize = 2;

/// The kinds of improvement moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum MoveKind {
    /// Delete one Steiner point.
    Remove,
    /// Delete two adjacent Steiner points, insert one.
    Merge,
    /// Delete three connected Steiner points, insert at most two.
    Triple,
    /// Delete a cluster of k points, repair with at most k − 1 insertions.
    Cluster,
    /// Move one point (equal count).
    Relocate,
}

impl MoveKind {
    /// All kinds, in the order used by [`ImproveStats`].
    pub const ALL: [MoveKind; 5] = [
        MoveKind::Remove,
        MoveKind::Merge,
        MoveKind::Triple,
        MoveKind::Cluster,
        MoveKind::Relocate,
    ];

    /// Index into the per-kind counters.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Short lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            MoveKind::Remove => "remove",
            MoveKind::Merge => "merge",
            MoveKind::Triple => "triple",
            MoveKind::Cluster => "cluster",
            MoveKind::Relocate => "relocate",
        }
    }
}

/// What one [`Improver::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MoveOutcome {
    /// A move was accepted and the Steiner count dropped by `removed`.
    Improved {
        /// The move.
        kind: MoveKind,
        /// How many points fewer.
        removed: usize,
    },
    /// A move with an equal count was accepted.
    Plateau {
        /// The move.
        kind: MoveKind,
    },
    /// The move failed; the state is unchanged.
    Failed {
        /// The move.
        kind: MoveKind,
    },
    /// Nothing was tried (no Steiner points, or the state is not non-obtuse).
    Idle,
}

/// Counters of an [`Improver`], indexed by [`MoveKind::index`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ImproveStats {
    /// Steps taken.
    pub steps: u64,
    /// Moves tried per kind.
    pub tried: [u64; 5],
    /// Moves accepted with fewer points per kind.
    pub improved: [u64; 5],
    /// Moves accepted with an equal count per kind.
    pub plateau: [u64; 5],
    /// Steiner points removed in total (net).
    pub removed: u64,
    /// Full sweeps of remove/merge/triple tasks started.
    pub sweeps: u64,
    /// Rounds of cluster moves started.
    pub cluster_rounds: u64,
    /// Points moved to simpler coordinates by the polish run before each sweep.
    pub polished: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Task {
    Remove(VertexId),
    Merge(VertexId, VertexId),
    Triple(VertexId, VertexId, VertexId),
    Cluster,
    Relocate,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Round {
    None,
    Sweep,
    Cluster,
}

/// The improvement search (see the module documentation).
///
/// ```
/// use nonobtuse_cdt::Cdt;
/// use nonobtuse_exact::Point;
/// use nonobtuse_solver::improve::{Improver, MoveOutcome};
/// let square = vec![
///     Point::from_i64(0, 0),
///     Point::from_i64(4, 0),
///     Point::from_i64(4, 4),
///     Point::from_i64(0, 4),
/// ];
/// let mut cdt = Cdt::new(square, &[0, 1, 2, 3], &[]).unwrap();
/// cdt.insert(Point::from_i64(2, 2)).unwrap(); // a needless Steiner point
/// let mut improver = Improver::new(7);
/// for _ in 0..10 {
///     if improver.step(&mut cdt) == MoveOutcome::Idle {
///         break; // no Steiner points left
///     }
/// }
/// assert_eq!(cdt.steiner_count(), 0);
/// assert_eq!(cdt.obtuse_count(), 0);
/// ```
pub struct Improver {
    rng: Pcg64Mcg,
    queue: Vec<Task>,
    /// A full sweep is due (only at the start: later changes are re-examined locally).
    dirty: bool,
    round: Round,
    round_success: bool,
    weight: f64,
    stats: ImproveStats,
    /// Steiner vertices near the last accepted move.
    touched: Vec<VertexId>,
}

impl Improver {
    /// A new improver with its own seeded random number generator.
    pub fn new(seed: u64) -> Improver {
        Improver {
            rng: Pcg64Mcg::seed_from_u64(seed),
            queue: Vec::new(),
            dirty: true,
            round: Round::None,
            round_success: false,
            weight: 2.0,
            stats: ImproveStats::default(),
            touched: Vec::new(),
        }
    }

    /// Forgets the queued work (keeps the random state and the counters): call it when the
    /// state was replaced or edited from outside, so the next step starts with a full sweep.
    pub fn reset(&mut self) {
        self.queue.clear();
        self.touched.clear();
        self.dirty = true;
        self.round = Round::None;
        self.round_success = false;
        self.weight = 2.0;
    }

    /// The counters so far.
    pub fn stats(&self) -> &ImproveStats {
        &self.stats
    }

    /// The current cluster weight `w`.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    fn rand_below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.rng.next_u64() % n as u64) as usize
        }
    }

    fn rand_unit(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            let j = self.rand_below(i + 1);
            v.swap(i, j);
        }
    }

    /// One unit of work: one move on `cdt`. Precondition and postcondition:
    /// `cdt.obtuse_count() == 0` (with obtuse triangles nothing is done). A failed move
    /// leaves the state exactly as it was.
    pub fn step(&mut self, cdt: &mut Cdt) -> MoveOutcome {
        if cdt.obtuse_count() != 0 || cdt.steiner_count() == 0 {
            return MoveOutcome::Idle;
        }
        self.stats.steps += 1;
        if self.queue.is_empty() {
            // Simpler coordinates make every later move cheaper.
            self.stats.polished += polish(cdt) as u64;
            self.refill(cdt);
        }
        let Some(task) = self.queue.pop() else {
            return MoveOutcome::Idle;
        };
        let before = cdt.steiner_count();
        let kind = match task {
            Task::Remove(_) => MoveKind::Remove,
            Task::Merge(..) => MoveKind::Merge,
            Task::Triple(..) => MoveKind::Triple,
            Task::Cluster => MoveKind::Cluster,
            Task::Relocate => MoveKind::Relocate,
        };
        let accepted = match task {
            Task::Remove(v) => live_steiner(cdt, &[v]) && self.try_remove_set(cdt, &[v], 0),
            Task::Merge(v, u) => live_steiner(cdt, &[v, u]) && self.try_remove_set(cdt, &[v, u], 1),
            Task::Triple(v, u, w) => {
                live_steiner(cdt, &[v, u, w]) && self.try_remove_set(cdt, &[v, u, w], 2)
            }
            Task::Cluster => self.try_cluster(cdt),
            Task::Relocate => self.try_relocate(cdt),
        };
        self.stats.tried[kind.index()] += 1;
        debug_assert_eq!(cdt.obtuse_count(), 0);
        let after = cdt.steiner_count();
        if !accepted {
            return MoveOutcome::Failed { kind };
        }
        // Re-examine the changed neighbourhood first.
        let touched = std::mem::take(&mut self.touched);
        let mut local = self.tasks_for(cdt, &touched);
        local.reverse();
        self.queue.extend(local);
        if after < before {
            self.stats.improved[kind.index()] += 1;
            self.stats.removed += (before - after) as u64;
            self.weight = 2.0;
            self.round_success = true;
            MoveOutcome::Improved {
                kind,
                removed: before - after,
            }
        } else {
            self.stats.plateau[kind.index()] += 1;
            MoveOutcome::Plateau { kind }
        }
    }

    /// Fills the task queue: the initial sweep of removals, merges and triples over all
    /// Steiner points, later rounds of cluster moves and relocations.
    fn refill(&mut self, cdt: &Cdt) {
        let mut s = cdt.steiner_vertices();
        if s.is_empty() {
            return;
        }
        let mut tasks: Vec<Task> = Vec::new();
        if self.dirty {
            self.dirty = false;
            self.round = Round::Sweep;
            self.stats.sweeps += 1;
            self.shuffle(&mut s);
            tasks = self.tasks_for(cdt, &s);
        } else {
            if self.round == Round::Cluster && !self.round_success {
                self.weight = (self.weight + 1.0).min(MAX_WEIGHT);
            }
            self.round = Round::Cluster;
            self.round_success = false;
            self.stats.cluster_rounds += 1;
            for _ in 0..s.len().max(8) {
                if self.rand_unit() < RELOCATE_P {
                    tasks.push(Task::Relocate);
                } else {
                    tasks.push(Task::Cluster);
                }
            }
        }
        tasks.reverse();
        self.queue = tasks;
    }

    /// Remove tasks for `vs`, then merges of each with its Steiner neighbours, then triples
    /// (paths centred at a point of `vs`), each group shuffled; triples are capped at
    /// [`TRIPLES_PER_POINT`] per point.
    fn tasks_for(&mut self, cdt: &Cdt, vs: &[VertexId]) -> Vec<Task> {
        let mut tasks: Vec<Task> = Vec::new();
        let live: Vec<VertexId> = vs
            .iter()
            .copied()
            .filter(|&v| cdt.is_vertex(v) && cdt.is_steiner(v))
            .collect();
        tasks.extend(live.iter().map(|&v| Task::Remove(v)));
        let mut pairs: Vec<(VertexId, VertexId)> = Vec::new();
        let mut triples: Vec<(VertexId, VertexId, VertexId)> = Vec::new();
        let mut sorted = live.clone();
        sorted.sort_unstable();
        for &v in &sorted {
            let nv = steiner_neighbors(cdt, v);
            for &u in &nv {
                pairs.push((v.min(u), v.max(u)));
            }
            // Paths u - v - w centred at v.
            for (i, &u) in nv.iter().enumerate() {
                for &w in &nv[i + 1..] {
                    let mut t = [u, v, w];
                    t.sort_unstable();
                    triples.push((t[0], t[1], t[2]));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        triples.sort_unstable();
        triples.dedup();
        self.shuffle(&mut pairs);
        self.shuffle(&mut triples);
        triples.truncate(TRIPLES_PER_POINT * live.len());
        tasks.extend(pairs.into_iter().map(|(v, u)| Task::Merge(v, u)));
        tasks.extend(triples.into_iter().map(|(a, b, c)| Task::Triple(a, b, c)));
        tasks
    }

    /// Removes the points `vs` and re-solves with at most `budget` insertions; keeps the
    /// result only if it is non-obtuse.
    fn try_remove_set(&mut self, cdt: &mut Cdt, vs: &[VertexId], budget: usize) -> bool {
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
    fn repair(&mut self, cdt: &mut Cdt, cp: &nonobtuse_cdt::Checkpoint, budget: usize) -> bool {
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
        // triangles (only generated when stage 0 did not succeed).
        for stage in 0..2 {
            let cands = if stage == 0 {
                tidy(hole_candidates(cdt, &hole, need))
            } else {
                let mut c = Vec::new();
                for t in cdt.obtuse_triangles().into_iter().take(HOLE_LOCAL_TARGETS) {
                    c.extend(local_candidates(cdt, t, need));
                }
                tidy(c)
            };
            for p in cands {
                if seen.len() >= MAX_HOLE_TRIALS {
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
    fn repair_tail(
        &mut self,
        cdt: &mut Cdt,
        cp: &nonobtuse_cdt::Checkpoint,
        budget: usize,
    ) -> bool {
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
    fn tie_shuffled(&mut self, costs: &[f64]) -> Vec<usize> {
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
    fn greedy_scored(&mut self, cdt: &mut Cdt) -> Vec<(Point, TriId)> {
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
            for p in local_candidates(cdt, t, &[]) {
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
    fn greedy_insert(&mut self, cdt: &mut Cdt) -> bool {
        match self.greedy_scored(cdt).into_iter().next() {
            Some((p, t)) => insert_hint(cdt, p, Some(t)),
            None => false,
        }
    }

    /// Gwamegi's cluster destroy-and-repair.
    fn try_cluster(&mut self, cdt: &mut Cdt) -> bool {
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
    fn try_relocate(&mut self, cdt: &mut Cdt) -> bool {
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

/// Circumdisks (f64 centre and squared radius) of the obtuse region triangles.
pub(crate) fn obtuse_disks(cdt: &Cdt) -> Vec<Disk> {
    cdt.obtuse_iter().filter_map(|t| tri_disk(cdt, t)).collect()
}

/// A disk as (f64 centre, squared radius).
pub(crate) type Disk = ((f64, f64), f64);

/// The circumdisk of triangle `t` in floating point.
pub(crate) fn tri_disk(cdt: &Cdt, t: TriId) -> Option<Disk> {
    let [a, b, c] = cdt.triangle_points(t).map(|p| p.to_f64());
    let (bx, by) = (b.0 - a.0, b.1 - a.1);
    let (cx, cy) = (c.0 - a.0, c.1 - a.1);
    let d = 2.0 * (bx * cy - by * cx);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    Some(((a.0 + ux, a.1 + uy), ux * ux + uy * uy))
}

/// `(x, y)` lies in every disk (closed, with the slack of [`in_all_disks`]).
pub(crate) fn in_all_f(x: (f64, f64), disks: &[Disk]) -> bool {
    disks
        .iter()
        .all(|&(c, r2)| (x.0 - c.0).powi(2) + (x.1 - c.1).powi(2) <= r2 * (1.0 + 1e-6))
}

/// Some point of the segment ab lies in every disk (floating point, with slack).
fn segment_meets_all(a: (f64, f64), b: (f64, f64), disks: &[Disk]) -> bool {
    let d = (b.0 - a.0, b.1 - a.1);
    let d2 = d.0 * d.0 + d.1 * d.1;
    if d2 <= 0.0 {
        return in_all_f(a, disks);
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for &(c, r2) in disks {
        // |a + t d - c|^2 <= r2: t^2 d2 + 2 t (a-c)·d + |a-c|^2 - r2 <= 0.
        let w = (a.0 - c.0, a.1 - c.1);
        let bq = w.0 * d.0 + w.1 * d.1;
        let cq = w.0 * w.0 + w.1 * w.1 - r2 * (1.0 + 1e-6);
        let disc = bq * bq - d2 * cq;
        if disc < 0.0 {
            return false;
        }
        let s = disc.sqrt();
        let slack = 1e-9;
        lo = lo.max((-bq - s) / d2 - slack);
        hi = hi.min((-bq + s) / d2 + slack);
        if lo > hi {
            return false;
        }
    }
    true
}

/// Points strictly inside the segment ab for a fan over `chain` (polygon edges seen from the
/// segment, with the segment on their left), like `geom::segment_candidates` but with the
/// float work first: the feasible parameter intervals (slab sides and diametral disks of
/// the chain edges, and every disk of `need`) give one simple rational each, and the exact
/// foot of a chain vertex on ab is only built when its float position violates at most one
/// fan condition and lies in every disk of `need`.
fn seg_candidates(a: &Point, b: &Point, chain: &[(Point, Point)], need: &[Disk]) -> Vec<Point> {
    let (af, bf) = (a.to_f64(), b.to_f64());
    let d = fsub(bf, af);
    let d2 = fdot(d, d);
    let mut out: Vec<Point> = Vec::new();
    if d2 <= 0.0 || !segment_meets_all(af, bf, need) {
        return out;
    }
    let cf: Vec<((f64, f64), (f64, f64))> = chain
        .iter()
        .map(|(p, q)| (p.to_f64(), q.to_f64()))
        .collect();
    // Feasible parameters as sorted disjoint closed intervals within [0, 1].
    let mut feas: Vec<(f64, f64)> = vec![(0.0, 1.0)];
    fn clip(feas: &mut Vec<(f64, f64)>, lo: f64, hi: f64) {
        feas.retain_mut(|iv| {
            iv.0 = iv.0.max(lo);
            iv.1 = iv.1.min(hi);
            iv.0 <= iv.1
        });
    }
    fn cut(feas: &mut Vec<(f64, f64)>, lo: f64, hi: f64) {
        let mut next = Vec::new();
        for &(l, h) in feas.iter() {
            if h <= lo || l >= hi {
                next.push((l, h));
                continue;
            }
            if l <= lo {
                next.push((l, lo));
            }
            if h >= hi {
                next.push((hi, h));
            }
        }
        *feas = next;
    }
    for &(c, r2) in need {
        let w = fsub(af, c);
        let bq = fdot(w, d);
        let cq = fdot(w, w) - r2 * (1.0 + 1e-6);
        let disc = bq * bq - d2 * cq;
        if disc < 0.0 {
            return out;
        }
        let sq = disc.sqrt();
        clip(&mut feas, (-bq - sq) / d2, (-bq + sq) / d2);
    }
    for &(pf, qf) in &cf {
        let e = fsub(qf, pf);
        for (base, dir) in [(pf, e), (qf, (-e.0, -e.1))] {
            let c0 = fdot(fsub(af, base), dir);
            let c1 = fdot(d, dir);
            if c1.abs() < 1e-300 {
                if c0 < 0.0 {
                    feas.clear();
                }
            } else if c1 > 0.0 {
                clip(&mut feas, -c0 / c1, f64::INFINITY);
            } else {
                clip(&mut feas, f64::NEG_INFINITY, -c0 / c1);
            }
        }
        let u = fsub(pf, af);
        let v = fsub(qf, af);
        let bq = -fdot(d, (u.0 + v.0, u.1 + v.1));
        let cq = fdot(u, v);
        let disc = bq * bq - 4.0 * d2 * cq;
        if disc > 0.0 {
            let sq = disc.sqrt();
            cut(&mut feas, (-bq - sq) / (2.0 * d2), (-bq + sq) / (2.0 * d2));
        }
    }
    for &(lo, hi) in &feas {
        let w = hi - lo;
        if w > 1e-9 {
            let m = w * 0.05;
            if let Some((p, q)) = simplest_f64(lo + m, hi - m, 0)
                && q != 0
                && let t = BigRational::new(p.into(), q.into())
                && t.is_positive()
                && t < BigRational::one()
            {
                out.push(Point::lerp(a, b, &t));
            }
        }
    }
    // Exact feet (right angles where an interval degenerates to a point).
    let pts: Vec<(f64, f64)> = cf
        .iter()
        .map(|e| e.0)
        .chain(cf.iter().map(|e| e.1))
        .collect();
    let chain_pts: Vec<&Point> = chain
        .iter()
        .map(|e| &e.0)
        .chain(chain.iter().map(|e| &e.1))
        .collect();
    let mut done: Vec<usize> = Vec::new();
    for (i, &vf) in pts.iter().enumerate() {
        let t = fdot(fsub(vf, af), d) / d2;
        if !(t > 0.0 && t < 1.0) {
            continue;
        }
        let x = (af.0 + t * d.0, af.1 + t * d.1);
        if !in_all_f(x, need) {
            continue;
        }
        let bad = cf
            .iter()
            .filter(|&&(p, q)| !fan_edge_ok_f(x, p, q, 1e-9))
            .count();
        if bad > 1 || done.iter().any(|&j| chain_pts[j] == chain_pts[i]) {
            continue;
        }
        done.push(i);
        if let Some(f) = foot_inside(chain_pts[i], a, b) {
            out.push(f);
        }
    }
    out.sort();
    out.dedup();
    out
}

/// The fan conditions of [`geom::fan_edge_ok`] in floating point with a relative slack.
fn fan_edge_ok_f(x: (f64, f64), p: (f64, f64), q: (f64, f64), tol: f64) -> bool {
    let e = fsub(q, p);
    let t = tol * fdot(e, e);
    let cross = e.0 * (x.1 - p.1) - e.1 * (x.0 - p.0);
    cross > t
        && fdot(fsub(x, p), e) >= -t
        && fdot(fsub(x, q), (-e.0, -e.1)) >= -t
        && fdot(fsub(p, x), fsub(q, x)) >= -t
}

/// The float foot of `q` on the line ab.
fn foot_f(q: (f64, f64), a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let e = (b.0 - a.0, b.1 - a.1);
    let l2 = e.0 * e.0 + e.1 * e.1;
    if l2 <= 0.0 {
        return a;
    }
    let t = ((q.0 - a.0) * e.0 + (q.1 - a.1) * e.1) / l2;
    (a.0 + t * e.0, a.1 + t * e.1)
}

/// Every two disks overlap (with a small relative slack): a necessary condition for one
/// point to lie in all of them.
fn disks_meet(disks: &[Disk]) -> bool {
    for (i, &(c1, r1)) in disks.iter().enumerate() {
        for &(c2, r2) in &disks[i + 1..] {
            let d = ((c1.0 - c2.0).powi(2) + (c1.1 - c2.1).powi(2)).sqrt();
            let (r1, r2) = (r1.sqrt(), r2.sqrt());
            if d > (r1 + r2) * (1.0 + 1e-6) {
                return false;
            }
        }
    }
    true
}

/// The disks split into two groups of pairwise overlapping disks (the complement of the
/// overlap graph is bipartite): a necessary condition for two points to meet every disk.
fn two_cover(disks: &[Disk]) -> bool {
    let n = disks.len();
    if n <= 2 {
        return true;
    }
    let meet = |i: usize, j: usize| {
        let ((c1, r1), (c2, r2)) = (disks[i], disks[j]);
        let d = ((c1.0 - c2.0).powi(2) + (c1.1 - c2.1).powi(2)).sqrt();
        d <= (r1.sqrt() + r2.sqrt()) * (1.0 + 1e-6)
    };
    let mut color = vec![0u8; n];
    for start in 0..n {
        if color[start] != 0 {
            continue;
        }
        color[start] = 1;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            for j in 0..n {
                if j == i || meet(i, j) {
                    continue;
                }
                if color[j] == 0 {
                    color[j] = 3 - color[i];
                    stack.push(j);
                } else if color[j] == color[i] {
                    return false;
                }
            }
        }
    }
    true
}

/// `p` lies in every disk (closed, with a small relative slack).
fn in_all_disks(p: &Point, disks: &[Disk]) -> bool {
    in_all_f(p.to_f64(), disks)
}

/// Live Steiner vertices of the region triangles created since `cp`, ascending.
fn touched_since(cdt: &Cdt, cp: &nonobtuse_cdt::Checkpoint) -> Vec<VertexId> {
    let mut out: Vec<VertexId> = cdt
        .created_since(cp)
        .into_iter()
        .filter(|&t| cdt.in_region(t))
        .flat_map(|t| cdt.triangle(t))
        .filter(|&v| cdt.is_steiner(v))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

fn live_steiner(cdt: &Cdt, vs: &[VertexId]) -> bool {
    vs.iter().all(|&v| cdt.is_vertex(v) && cdt.is_steiner(v))
}

/// Steiner neighbours of `v`, ascending.
fn steiner_neighbors(cdt: &Cdt, v: VertexId) -> Vec<VertexId> {
    let mut out: Vec<VertexId> = cdt
        .vertex_neighbors(v)
        .into_iter()
        .filter(|&u| cdt.is_steiner(u))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Inserts `p` (walking from `hint` when given); true if a new vertex was created.
fn insert_hint(cdt: &mut Cdt, p: Point, hint: Option<TriId>) -> bool {
    let r = match hint {
        Some(t) if cdt.is_triangle(t) => cdt.insert_from(p, t),
        _ => cdt.insert(p),
    };
    r.is_ok()
}

/// Drops oversized candidates, sorts by bit size (stable, deterministic) and removes
/// duplicates.
pub(crate) fn tidy(mut cands: Vec<Point>) -> Vec<Point> {
    cands.retain(|p| p.bit_size() <= MAX_CANDIDATE_BITS);
    cands.sort_by(|a, b| a.bit_size().cmp(&b.bit_size()).then(a.cmp(b)));
    cands.dedup();
    cands
}

/// Splits a set of triangles into parts connected across unconstrained edges.
pub(crate) fn components(cdt: &Cdt, tris: &[TriId]) -> Vec<Vec<TriId>> {
    let mut sorted = tris.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut seen = vec![false; sorted.len()];
    let mut out = Vec::new();
    for start in 0..sorted.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut comp = vec![sorted[start]];
        let mut stack = vec![sorted[start]];
        while let Some(t) = stack.pop() {
            for i in 0..3u8 {
                if cdt.is_constrained(t, i) {
                    continue;
                }
                if let Some(n) = cdt.neighbor(t, i)
                    && let Ok(j) = sorted.binary_search(&n)
                    && !seen[j]
                {
                    seen[j] = true;
                    comp.push(n);
                    stack.push(n);
                }
            }
        }
        comp.sort_unstable();
        out.push(comp);
    }
    out
}

/// The boundary of a set of triangles as one CCW vertex cycle; `None` unless it is a single
/// simple cycle. Edges between two triangles of the set count as inner unless constrained.
fn boundary_cycle(cdt: &Cdt, comp: &[TriId]) -> Option<Vec<VertexId>> {
    let mut edges: Vec<(VertexId, VertexId)> = Vec::new();
    for &t in comp {
        for i in 0..3u8 {
            let inner = !cdt.is_constrained(t, i)
                && cdt
                    .neighbor(t, i)
                    .is_some_and(|n| comp.binary_search(&n).is_ok());
            if !inner {
                let [a, b] = cdt.edge(t, i);
                edges.push((a, b));
            }
        }
    }
    edges.sort_unstable();
    if edges.windows(2).any(|w| w[0].0 == w[1].0) {
        return None;
    }
    let first = edges.first()?.0;
    let mut cycle = vec![first];
    let mut cur = first;
    loop {
        let i = edges.binary_search_by(|e| e.0.cmp(&cur)).ok()?;
        let next = edges[i].1;
        if next == first {
            break;
        }
        if cycle.len() > edges.len() {
            return None;
        }
        cycle.push(next);
        cur = next;
    }
    (cycle.len() == edges.len()).then_some(cycle)
}

/// Single-point candidates for a hole (a set of region triangles): exact polygon centres of
/// each part cut by constraints, and simple points / feet on the constrained edges of the
/// parts (seen by the adjacent parts).
///
/// Only points in every disk of `need` can help (floating-point prefilter; empty: no filter).
pub(crate) fn hole_candidates(cdt: &Cdt, hole: &[TriId], need: &[Disk]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::new();
    if hole.is_empty() {
        return out;
    }
    let comps = components(cdt, hole);
    let cycles: Vec<Vec<VertexId>> = comps
        .iter()
        .filter_map(|c| boundary_cycle(cdt, c))
        .collect();
    for cyc in &cycles {
        if cyc.len() > 40 {
            continue;
        }
        let poly: Vec<Point> = cyc.iter().map(|&v| cdt.point(v).clone()).collect();
        let cands = center_candidates(&poly, 24, need);
        let best = cands.first().map(|c| c.0).unwrap_or(0);
        for (v, x) in cands {
            if v == 0 || (v == best && v <= 1) {
                out.push(x);
            }
        }
    }
    // Constrained edges of the hole's parts.
    let mut cons: Vec<[VertexId; 2]> = Vec::new();
    for &t in hole {
        for i in 0..3u8 {
            if cdt.is_constrained(t, i) {
                let [a, b] = cdt.edge(t, i);
                cons.push([a.min(b), a.max(b)]);
            }
        }
    }
    cons.sort_unstable();
    cons.dedup();
    for [a, b] in cons {
        let mut chain: Vec<(Point, Point)> = Vec::new();
        for cyc in &cycles {
            let m = cyc.len();
            let has = (0..m).any(|i| {
                let (p, q) = (cyc[i], cyc[(i + 1) % m]);
                (p == a && q == b) || (p == b && q == a)
            });
            if !has {
                continue;
            }
            for i in 0..m {
                let (p, q) = (cyc[i], cyc[(i + 1) % m]);
                if (p == a && q == b) || (p == b && q == a) {
                    continue;
                }
                chain.push((cdt.point(p).clone(), cdt.point(q).clone()));
            }
        }
        if chain.is_empty() {
            continue;
        }
        out.extend(seg_candidates(cdt.point(a), cdt.point(b), &chain, need));
    }
    out
}

/// Candidates for fixing one obtuse triangle `t`: the altitude foot of the obtuse vertex,
/// points on the long edge when it is constrained, polygon centres of `t` with its
/// neighbours, feet on other constrained edges, the circumcentre and the midpoint.
///
/// A point outside `t`'s circumdisk leaves `t` as it is, and only points in every disk of
/// `need` can help the caller: others are dropped in floating point before they are built
/// exactly (the exact construction dominates the cost of a failed move).
pub(crate) fn local_candidates(cdt: &Cdt, t: TriId, need: &[Disk]) -> Vec<Point> {
    let mut out = Vec::new();
    let Some(k) = cdt.obtuse_corner(t) else {
        return out;
    };
    let own = tri_disk(cdt, t);
    let mut disks: Vec<Disk> = need.to_vec();
    disks.extend(own);
    let ok = |x: (f64, f64)| in_all_f(x, &disks);
    let tri = cdt.triangle(t);
    let ku = k as usize;
    let q = cdt.point(tri[ku]);
    let a = cdt.point(tri[(ku + 1) % 3]);
    let b = cdt.point(tri[(ku + 2) % 3]);
    let (qf, af, bf) = (q.to_f64(), a.to_f64(), b.to_f64());
    if ok(foot_f(qf, af, bf))
        && let Some(f) = foot_inside(q, a, b)
    {
        out.push(f);
    }
    let across = cdt.neighbor(t, k).filter(|&n| cdt.in_region(n));
    if cdt.is_constrained(t, k) {
        {
            let mut chain = vec![(b.clone(), q.clone()), (q.clone(), a.clone())];
            if let Some(n) = across
                && let Some(j) = (0..3u8).find(|&j| cdt.neighbor(n, j) == Some(t))
            {
                let nt = cdt.triangle(n);
                let ju = j as usize;
                let (r, u, w) = (
                    cdt.point(nt[ju]),
                    cdt.point(nt[(ju + 1) % 3]),
                    cdt.point(nt[(ju + 2) % 3]),
                );
                chain.push((w.clone(), r.clone()));
                chain.push((r.clone(), u.clone()));
            }
            out.extend(seg_candidates(a, b, &chain, &disks));
        }
    } else if let Some(n) = across {
        let mut quad = vec![t, n];
        quad.sort_unstable();
        let mut hex = quad.clone();
        for tt in [t, n] {
            for i in 0..3u8 {
                if !cdt.is_constrained(tt, i)
                    && let Some(m) = cdt.neighbor(tt, i)
                    && cdt.in_region(m)
                    && !hex.contains(&m)
                {
                    hex.push(m);
                }
            }
        }
        hex.sort_unstable();
        for set in [&quad, &hex] {
            if let Some(cyc) = boundary_cycle(cdt, set) {
                let poly: Vec<Point> = cyc.iter().map(|&v| cdt.point(v).clone()).collect();
                let cands = center_candidates(&poly, 6, &disks);
                let clean = cands.first().is_some_and(|c| c.0 == 0);
                for (v, x) in cands {
                    if v <= 1 {
                        out.push(x);
                    }
                }
                if clean {
                    // The quad already has an exact fan centre: skip the larger polygon.
                    break;
                }
            }
        }
    }
    for e in 0..3u8 {
        if e != k && cdt.is_constrained(t, e) {
            let eu = e as usize;
            let (p0, p1, p2) = (
                cdt.point(tri[eu]),
                cdt.point(tri[(eu + 1) % 3]),
                cdt.point(tri[(eu + 2) % 3]),
            );
            if ok(foot_f(p0.to_f64(), p1.to_f64(), p2.to_f64()))
                && let Some(f) = foot_inside(p0, p1, p2)
            {
                out.push(f);
            }
        }
    }
    // A simple point near the circumcentre (the exact centre costs more than it helps).
    if let Some((cf, r2)) = own
        && ok(cf)
        && let Some(s) = fast_snap(cf.0, cf.1, r2.sqrt() / 64.0)
    {
        out.push(s);
    }
    if ok(((af.0 + bf.0) / 2.0, (af.1 + bf.1) / 2.0)) {
        out.push(Point::midpoint(a, b));
    }
    if ok(((qf.0 + af.0 + bf.0) / 3.0, (qf.1 + af.1 + bf.1) / 3.0)) {
        out.push(inner_point(q, a, b));
    }
    out
}

// ------------------------------------------------------------------ fast candidate geometry

/// The simplest fraction `p/q` in the closed interval `[lo, hi]` (0 <= lo <= hi), by the
/// continued-fraction recursion in floating point. `None` when the recursion gets too deep
/// or the numbers too large.
fn simplest_f64(lo: f64, hi: f64, depth: u32) -> Option<(i128, i128)> {
    if depth > 40 || !lo.is_finite() || !hi.is_finite() || hi > 1e15 {
        return None;
    }
    let fl = lo.floor();
    if fl == lo {
        return Some((fl as i128, 1));
    }
    if fl + 1.0 <= hi {
        return Some((fl as i128 + 1, 1));
    }
    // lo, hi in (fl, fl + 1): fl + 1 / x with x in [1/(hi - fl), 1/(lo - fl)].
    let (p, q) = simplest_f64(1.0 / (hi - fl), 1.0 / (lo - fl), depth + 1)?;
    let num = (fl as i128).checked_mul(p)?.checked_add(q)?;
    if num.unsigned_abs() > 1 << 100 || p.unsigned_abs() > 1 << 100 {
        return None;
    }
    Some((num, p))
}

/// The simple rational near `v` that [`fast_simple_near`] builds, as numerator and
/// denominator (`None` inside: no simple one found, the caller falls back to `v` itself).
fn fast_simple_parts(v: f64, r: f64) -> Option<Option<(i128, i128)>> {
    if !v.is_finite() || !r.is_finite() || r <= 0.0 {
        return None;
    }
    let (lo, hi) = (v - r, v + r);
    let (neg, lo, hi) = if hi < 0.0 {
        (true, -hi, -lo)
    } else if lo <= 0.0 {
        return Some(Some((0, 1)));
    } else {
        (false, lo, hi)
    };
    Some(match simplest_f64(lo, hi, 0) {
        Some((p, q)) if q != 0 => Some((if neg { -p } else { p }, q)),
        _ => None,
    })
}

/// A simple rational within about `r` of `v` (floating-point search, so the bound is only
/// approximate; the result is exact and is checked by whoever uses it). Much cheaper than
/// the exact search over the float's full binary expansion.
pub fn fast_simple_near(v: f64, r: f64) -> Option<BigRational> {
    match fast_simple_parts(v, r)? {
        Some((p, q)) => Some(BigRational::new(p.into(), q.into())),
        None => BigRational::from_float(v),
    }
}

/// [`fast_simple_near`] in floating point, to test a snap before building it exactly.
fn fast_simple_f64(v: f64, r: f64) -> Option<f64> {
    Some(match fast_simple_parts(v, r)? {
        Some((p, q)) => p as f64 / q as f64,
        None => v,
    })
}

/// The simple point in the box of half-width `r` around `(x, y)` (see [`fast_simple_near`]).
pub fn fast_snap(x: f64, y: f64, r: f64) -> Option<Point> {
    Some(Point::new(fast_simple_near(x, r)?, fast_simple_near(y, r)?))
}

/// [`fast_snap`] through [`geom::screened`].
fn fast_snap_if(x: f64, y: f64, r: f64, pf: &[(f64, f64)], max_violations: usize) -> Option<Point> {
    let approx = (fast_simple_f64(x, r)?, fast_simple_f64(y, r)?);
    geom::screened(Some(approx), pf, max_violations, || fast_snap(x, y, r))
}

/// A simple point strictly inside the triangle abc, near its centroid (exact centroid as a
/// fallback).
fn inner_point(a: &Point, b: &Point, c: &Point) -> Point {
    let (ax, ay) = a.to_f64();
    let (bx, by) = b.to_f64();
    let (cx, cy) = c.to_f64();
    let gx = (ax + bx + cx) / 3.0;
    let gy = (ay + by + cy) / 3.0;
    let scale = [
        Point::distance2_f64(a, b),
        Point::distance2_f64(b, c),
        Point::distance2_f64(c, a),
    ]
    .iter()
    .fold(f64::INFINITY, |m, v| m.min(v.sqrt()));
    for div in [20.0, 200.0, 2000.0] {
        if let Some(p) = fast_snap(gx, gy, scale / div)
            && strictly_inside(&p, a, b, c)
        {
            return p;
        }
    }
    let three = BigRational::from_integer(3.into());
    Point::new(
        (a.x() + b.x() + c.x()) / &three,
        (a.y() + b.y() + c.y()) / &three,
    )
}

fn fsub(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 - b.0, a.1 - b.1)
}
fn fdot(a: (f64, f64), b: (f64, f64)) -> f64 {
    a.0 * b.0 + a.1 * b.1
}

/// Fan-centre candidates for the CCW polygon `poly` (algorithms.md §2.3), like
/// `geom::polygon_center_candidates` but with cheap snapping: the rational vertices of the
/// arrangement of slab sides and diametral circles, screened in floating point; the best
/// `keep` are built exactly, each with its exact violation count, plus simple points snapped
/// near them and into the middle of the best group. Sorted by (violations, bit size).
///
/// Arrangement vertices outside a disk of `need` are dropped before anything is built.
fn center_candidates(poly: &[Point], keep: usize, need: &[Disk]) -> Vec<(usize, Point)> {
    let m = poly.len();
    let mut out: Vec<(usize, Point)> = Vec::new();
    if m < 3 {
        return out;
    }
    let pf: Vec<(f64, f64)> = poly.iter().map(|p| p.to_f64()).collect();
    let scale = (0..m)
        .map(|i| Point::distance2_f64(&poly[i], &poly[(i + 1) % m]).sqrt())
        .fold(f64::INFINITY, f64::min);
    let recipes = geom::center_recipes(&pf);
    let mut scored: Vec<(usize, usize)> = recipes
        .iter()
        .enumerate()
        .filter(|(_, (_, x))| x.0.is_finite() && x.1.is_finite() && in_all_f(*x, need))
        .map(|(k, (_, x))| (geom::violations_f64(*x, &pf, 1e-9), k))
        .collect();
    scored.sort_unstable();
    let Some(&(best, _)) = scored.first() else {
        return out;
    };
    let group: Vec<(f64, f64)> = scored
        .iter()
        .take_while(|s| s.0 == best)
        .map(|s| recipes[s.1].1)
        .collect();
    if group.len() >= 2 {
        let k = group.len() as f64;
        let cx = group.iter().map(|p| p.0).sum::<f64>() / k;
        let cy = group.iter().map(|p| p.1).sum::<f64>() / k;
        for div in [20.0, 500.0] {
            if let Some(x) = fast_snap_if(cx, cy, scale / div, &pf, best) {
                let v = fan_violations(&x, poly);
                if v <= best {
                    out.push((v, x));
                    break;
                }
            }
        }
    }
    // Only promising recipes (no worse than the best group, at most one violation) are
    // turned into exact points: first as a simple point snapped close by (cheap, and simpler
    // output), and only when no snap keeps the violation count, built exactly (needed where
    // the feasible cell is a single point, e.g. an exact right angle).
    let limit = best.max(1);
    for &(fv, k) in scored.iter().take(keep) {
        if fv > limit {
            break;
        }
        let (fx, fy) = recipes[k].1;
        let mut snapped = false;
        for div in [50.0, 1000.0, 50000.0] {
            if let Some(s) = fast_snap_if(fx, fy, scale / div, &pf, fv)
                && s.bit_size() <= MAX_CANDIDATE_BITS
            {
                let v = fan_violations(&s, poly);
                if v <= fv {
                    out.push((v, s));
                    snapped = true;
                    break;
                }
            }
        }
        if snapped {
            continue;
        }
        let Some(x) = build_recipe(poly, recipes[k].0) else {
            continue;
        };
        if x.bit_size() > MAX_CANDIDATE_BITS || poly.contains(&x) {
            continue;
        }
        let v = fan_violations(&x, poly);
        out.push((v, x));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.bit_size().cmp(&b.1.bit_size())));
    out.dedup_by(|a, b| a.1 == b.1);
    out
}

// ------------------------------------------------------------------ warm start and export

/// The CDT of `instance` with the Steiner points of `solution` inserted (a non-obtuse
/// solution is the CDT of its points up to cocircular ties, so its edges are not needed; the
/// kernel's tie rule picks the non-obtuse diagonal). Errors name what is wrong and where:
/// a different instance uid, edge indices out of range, Steiner points outside the region or
/// on an existing point. The result may still have obtuse triangles if the solution had.
pub fn cdt_from_solution(instance: &Instance, solution: &Solution) -> Result<Cdt, String> {
    if solution.instance_uid != instance.uid {
        return Err(format!(
            "solution is for instance '{}', not '{}'",
            solution.instance_uid, instance.uid
        ));
    }
    let total = instance.points.len() + solution.steiner.len();
    for (k, e) in solution.edges.iter().enumerate() {
        for &i in e {
            if i >= total {
                return Err(format!(
                    "edge {k} [{}, {}] names point {i}, but there are only {total} points \
                     ({} input + {} Steiner)",
                    e[0],
                    e[1],
                    instance.points.len(),
                    solution.steiner.len()
                ));
            }
        }
    }
    let mut cdt = Cdt::new(
        instance.points.clone(),
        &instance.boundary,
        &instance.constraints,
    )
    .map_err(|e| format!("could not triangulate instance '{}': {e}", instance.uid))?;
    for (k, p) in solution.steiner.iter().enumerate() {
        if let Location::Outside = cdt.locate(p) {
            return Err(format!(
                "Steiner point {k} at ({}, {}) lies outside the region",
                nonobtuse_exact::format_rational(p.x()),
                nonobtuse_exact::format_rational(p.y())
            ));
        }
        if let Err(e) = cdt.insert(p.clone()) {
            return Err(format!(
                "Steiner point {k} at ({}, {}) cannot be inserted: {e}",
                nonobtuse_exact::format_rational(p.x()),
                nonobtuse_exact::format_rational(p.y())
            ));
        }
    }
    Ok(cdt)
}

/// The state as a solution of instance `uid` (Steiner points in ascending vertex id order,
/// edges of all region triangles).
pub fn solution_from_cdt(cdt: &Cdt, uid: &str) -> Solution {
    let n = cdt.num_input();
    let steiner = cdt.steiner_vertices();
    let mut index = vec![usize::MAX; cdt.max_vertex_id().max(n)];
    for (i, slot) in index.iter_mut().enumerate().take(n) {
        *slot = i;
    }
    for (k, &v) in steiner.iter().enumerate() {
        index[v as usize] = n + k;
    }
    let edges = cdt
        .region_edges()
        .into_iter()
        .map(|[a, b]| [index[a as usize], index[b as usize]])
        .collect();
    Solution {
        instance_uid: uid.to_string(),
        steiner: steiner.iter().map(|&v| cdt.point(v).clone()).collect(),
        edges,
        meta: serde_json::Map::new(),
    }
}

// ------------------------------------------------------------------ polish (Phase C)

/// If `v` lies inside a boundary/constraint segment: that segment's endpoints and the
/// nearest vertices on it on either side.
fn segment_of(cdt: &Cdt, v: VertexId) -> Option<([VertexId; 2], [VertexId; 2])> {
    let mut ends: Vec<VertexId> = Vec::new();
    let mut whole: Option<[VertexId; 2]> = None;
    for t in cdt.vertex_triangles(v) {
        let tri = cdt.triangle(t);
        let k = (0..3).find(|&j| tri[j] == v)?;
        // The two edges at v: opposite (k+1) and (k+2).
        for e in [(k + 1) % 3, (k + 2) % 3] {
            if cdt.is_constrained(t, e as u8) {
                let other = tri[3 - k - e];
                if !ends.contains(&other) {
                    ends.push(other);
                }
                if whole.is_none() {
                    whole = cdt.segment_endpoints(t, e as u8);
                }
            }
        }
    }
    if ends.len() != 2 {
        return None;
    }
    Some((whole?, [ends[0], ends[1]]))
}

/// Simpler positions for Steiner point `v`, simplest first.
fn simpler_positions(cdt: &Cdt, v: VertexId) -> Vec<Point> {
    let p = cdt.point(v);
    let mut out: Vec<Point> = Vec::new();
    if let Some(([a, b], [u, w])) = segment_of(cdt, v) {
        let (pa, pb) = (cdt.point(a), cdt.point(b));
        let (Some(t0), Some(tu), Some(tw)) = (
            Point::projection_parameter(p, pa, pb),
            Point::projection_parameter(cdt.point(u), pa, pb),
            Point::projection_parameter(cdt.point(w), pa, pb),
        ) else {
            return out;
        };
        let (lo, hi) = if tu < tw { (tu, tw) } else { (tw, tu) };
        if let Some(x) = crate::geom::simplest_on_segment(pa, pb, &lo, &hi) {
            out.push(x);
        }
        // Narrowing windows around the current parameter.
        let span = &hi - &lo;
        let mut frac = BigRational::new(1.into(), 4.into());
        for _ in 0..12 {
            let half = &span * &frac;
            let l = (&t0 - &half).max(lo.clone());
            let h = (&t0 + &half).min(hi.clone());
            if let Some(t) = nonobtuse_exact::simplest_between(&l, &h)
                && t.is_positive()
                && t < BigRational::one()
            {
                let x = Point::lerp(pa, pb, &t);
                if on_segment(&x, pa, pb) == SegmentPosition::Interior {
                    out.push(x);
                }
            }
            frac /= BigRational::from_integer(8.into());
        }
    } else {
        let (x, y) = p.to_f64();
        let scale = cdt
            .vertex_neighbors(v)
            .into_iter()
            .map(|u| Point::distance2_f64(p, cdt.point(u)).sqrt())
            .fold(f64::INFINITY, f64::min);
        if !scale.is_finite() || scale <= 0.0 {
            return out;
        }
        let mut r = scale / 4.0;
        for _ in 0..14 {
            if let Some(s) = fast_snap(x, y, r) {
                out.push(s);
            }
            r /= 4.0;
        }
    }
    let size = p.bit_size();
    out.retain(|x| x.bit_size() < size && x != p);
    out.sort_by(|a, b| a.bit_size().cmp(&b.bit_size()).then(a.cmp(b)));
    out.dedup();
    out
}

/// Coordinate polish: moves each Steiner point to a simpler rational (fewer bits) that
/// keeps the state non-obtuse with the same number of points; a point on a segment stays on
/// that segment. Does nothing if the state has obtuse triangles. Returns the number of
/// points simplified.
pub fn polish(cdt: &mut Cdt) -> usize {
    if cdt.obtuse_count() != 0 {
        return 0;
    }
    let mut moved = 0;
    let mut order: Vec<(VertexId, Point)> = cdt
        .steiner_vertices()
        .into_iter()
        .map(|v| (v, cdt.point(v).clone()))
        .collect();
    // Largest first: they gain most.
    order.sort_by(|a, b| b.1.bit_size().cmp(&a.1.bit_size()).then(a.0.cmp(&b.0)));
    for (v, p0) in order {
        // The id may have been reused by an earlier move; find the point again.
        let v = if cdt.is_vertex(v) && *cdt.point(v) == p0 {
            v
        } else {
            match cdt.locate(&p0) {
                Location::Vertex(u) if cdt.is_steiner(u) => u,
                _ => continue,
            }
        };
        if cdt.point(v).is_integral() && cdt.point(v).bit_size() <= 24 {
            continue;
        }
        let cands = simpler_positions(cdt, v);
        let count = cdt.steiner_count();
        let hint = cdt.vertex_triangle(v);
        for x in cands {
            let cp = cdt.checkpoint();
            if cdt.remove(v).is_ok()
                && insert_hint(cdt, x, hint.filter(|&t| cdt.is_triangle(t)))
                && cdt.obtuse_count() == 0
                && cdt.steiner_count() == count
            {
                cdt.commit(cp);
                moved += 1;
                break;
            }
            cdt.rollback(cp);
        }
    }
    moved
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Zero;

    #[test]
    fn boundary_cycle_of_two_triangles() {
        let pts = vec![
            Point::from_i64(0, 0),
            Point::from_i64(4, 0),
            Point::from_i64(4, 4),
            Point::from_i64(0, 4),
        ];
        let cdt = Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap();
        let tris = cdt.region_triangles();
        let cyc = boundary_cycle(&cdt, &tris).unwrap();
        assert_eq!(cyc.len(), 4);
        let poly: Vec<Point> = cyc.iter().map(|&v| cdt.point(v).clone()).collect();
        assert!(nonobtuse_exact::polygon_area2(&poly).is_positive());
        let c = hole_candidates(&cdt, &tris, &[]);
        assert!(c.contains(&Point::from_i64(2, 2)));
    }

    #[test]
    fn fast_simple_near_is_close_and_simple() {
        for (v, r) in [
            (3.17, 0.01),
            (-2.73, 0.01),
            (0.3333, 0.001),
            (1234.5678, 0.5),
            (-0.004, 0.01),
            (1e-7, 1e-9),
            (2.0, 1e-12),
        ] {
            let x = fast_simple_near(v, r).unwrap();
            let f = num_traits::ToPrimitive::to_f64(&x).unwrap();
            assert!((f - v).abs() <= r * 1.000001, "{v} {r}: {x}");
        }
        assert_eq!(
            fast_simple_near(0.3333, 0.001).unwrap(),
            BigRational::new(1.into(), 3.into())
        );
        assert_eq!(fast_simple_near(-0.004, 0.01).unwrap(), BigRational::zero());
        assert_eq!(
            fast_simple_near(1234.5678, 0.5).unwrap(),
            BigRational::from_integer(1235.into())
        );
        // The exact search agrees on simple cases.
        let s = crate::geom::simple_near(3.17, 0.01).unwrap();
        assert_eq!(fast_simple_near(3.17, 0.01).unwrap(), s);
    }

    #[test]
    fn two_cover_needs_two_groups_of_overlapping_disks() {
        let unit = |x: f64, y: f64| ((x, y), 1.0);
        // Two separated pairs: two points suffice.
        assert!(two_cover(&[
            unit(0.0, 0.0),
            unit(1.0, 0.0),
            unit(10.0, 0.0),
            unit(11.0, 0.0)
        ]));
        // Three pairwise far-apart disks: no two points meet all three.
        assert!(!two_cover(&[
            unit(0.0, 0.0),
            unit(10.0, 0.0),
            unit(20.0, 0.0)
        ]));
        assert!(two_cover(&[unit(0.0, 0.0), unit(10.0, 0.0)]));
        assert!(disks_meet(&[unit(0.0, 0.0), unit(1.5, 0.0)]));
        assert!(!disks_meet(&[unit(0.0, 0.0), unit(2.5, 0.0)]));
    }

    #[test]
    fn segment_candidates_lie_inside_the_segment_and_the_needed_disks() {
        let (a, b) = (Point::from_i64(0, 0), Point::from_i64(10, 0));
        // Chain above the segment (segment on the left of each edge): 10,0 -> 5,5 -> 0,0.
        let chain = vec![
            (Point::from_i64(10, 0), Point::from_i64(5, 5)),
            (Point::from_i64(5, 5), Point::from_i64(0, 0)),
        ];
        let c = seg_candidates(&a, &b, &chain, &[]);
        // The foot of the apex gives two right isosceles triangles.
        assert!(c.contains(&Point::from_i64(5, 0)));
        for x in &c {
            assert_eq!(on_segment(x, &a, &b), SegmentPosition::Interior);
        }
        // A needed disk around (2, 0) of radius 1 excludes the foot at (5, 0).
        let need = [((2.0, 0.0), 1.0)];
        for x in seg_candidates(&a, &b, &chain, &need) {
            let (fx, fy) = x.to_f64();
            assert!((fx - 2.0).powi(2) + fy * fy <= 1.0 + 1e-6, "{x}");
        }
        // A needed disk away from the segment leaves nothing.
        assert!(seg_candidates(&a, &b, &chain, &[((5.0, 20.0), 1.0)]).is_empty());
    }

    #[test]
    fn local_candidates_lie_in_the_circumdisk() {
        // An obtuse triangle (obtuse at (5, 1)) inside a square region.
        let pts = vec![
            Point::from_i64(0, 0),
            Point::from_i64(10, 0),
            Point::from_i64(10, 10),
            Point::from_i64(0, 10),
            Point::from_i64(5, 1),
        ];
        let cdt = Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap();
        let obt = cdt.obtuse_triangles();
        assert!(!obt.is_empty());
        for t in obt {
            let ((cx, cy), r2) = tri_disk(&cdt, t).unwrap();
            let c = local_candidates(&cdt, t, &[]);
            assert!(!c.is_empty());
            for x in c {
                let (fx, fy) = x.to_f64();
                assert!(
                    (fx - cx).powi(2) + (fy - cy).powi(2) <= r2 * (1.0 + 1e-6),
                    "{x}"
                );
            }
        }
    }

    #[test]
    fn center_candidates_of_a_square() {
        let sq = [
            Point::from_i64(0, 0),
            Point::from_i64(2, 0),
            Point::from_i64(2, 2),
            Point::from_i64(0, 2),
        ];
        let c = center_candidates(&sq, 6, &[]);
        assert_eq!(c[0], (0, Point::from_i64(1, 1)));
        for (v, x) in &c {
            assert_eq!(*v, fan_violations(x, &sq));
        }
    }
}
