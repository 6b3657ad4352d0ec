//! Search for small instances and small clusters (issue #12): systematic over candidates,
//! and position annealing beyond them.
//!
//! The normal solver (constructor + improver) is a randomised local search; on small
//! instances it stalls one or two Steiner points above the best known, and more steps do
//! not help. This module adds a depth-limited, exhaustive-over-candidates search on the
//! exact CDT:
//!
//! - [`Search::complete`]: insert at most `k` points until nothing is obtuse. Branches on
//!   one obtuse triangle — every completion must destroy it — over its exact candidate
//!   fixes (the improver's local candidates and the hole candidates of the obtuse part
//!   around it), the most constrained triangle first (fewest candidates). Children are
//!   ordered by their lower bound, then by their obtuse count. A transposition table keyed
//!   by the Steiner set's hash remembers the largest budget that failed from a state.
//! - [`insertion_lower_bound`]: obtuse triangles whose closed circumdisks are pairwise
//!   disjoint need distinct new points (an inserted point changes only triangles whose
//!   circumdisk holds it), so a greedy packing of such disks bounds the insertions needed.
//!   The disjointness test is in floating point with a relative margin, so a pair is only
//!   counted as disjoint when it clearly is: the bound prunes only where it is valid.
//! - [`Search::improve`]: a large-neighbourhood move: delete a cluster of `m` Steiner
//!   points that lie near each other and re-solve with at most `m − 1` insertions; repeat
//!   until no cluster up to the size limit improves.
//! - [`solve_small`]: runs the normal solver from several seeds (restarts), applies
//!   `improve` to each result and keeps the best; optionally also runs `complete` from the
//!   input triangulation with one point fewer than the best so far (then fewer again).
//!
//! - [`Anneal`] (`anneal.rs`): simulated annealing over the positions of a few free
//!   Steiner points (with the altitude feet they force), for one point fewer than the best;
//!   it reaches configurations no candidate generator proposes.
//! - [`SmallDriver`] (`small.rs`): what every session on an instance of at most
//!   [`SMALL_SESSION_MAX_POINTS`] points runs: the main engine, short restarts from scratch
//!   with their own seeds, and position annealing, in turn.
//!
//! Everything is counted in deterministic nodes (one node = one state expanded), so a node
//! budget reproduces a run. "Exhaustive" is relative to the candidate generators: a
//! completion that needs a point none of them proposes is not found.
//!
//! Dependencies on solver internals: `candidates::{local, hole, tidy}`, `strategy::REPAIR_CANDIDATES`,
//! `screen::{obtuse_disks, tri_disk, Disk}`, `warm_start` and the public session API.

use std::collections::HashMap;

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;
use nonobtuse_model::{Instance, Solution};

use crate::candidates::global::{GlobalPool, arrangement_points, steiner_feet};
use crate::candidates::hole::{components, hole_candidates};
use crate::candidates::local;
use crate::candidates::tidy;
use crate::engine::Engine;
use crate::screen::{Disk, in_all_disks, obtuse_disks, tri_disk};
use crate::strategy::REPAIR_CANDIDATES;
use crate::warm_start::{cdt_from_solution, solution_from_cdt};
use crate::{Session, SolverError, SolverOptions};

mod anneal;
mod small;
mod walk;

pub use anneal::Anneal;

pub(crate) use small::SmallDriver;
pub use small::{SMALL_SESSION_MAX_POINTS, SmallOptions, SmallResult, solve_small};
pub use walk::{Walk, WalkStep};

/// Obtuse triangles whose candidate lists are compared when choosing the branching one.
const TARGET_CHOICES: usize = 6;
/// Largest hole (triangles) whose polygon-centre candidates join a target's candidates.
const MAX_HOLE: usize = 14;
/// Relative margin of the float disjointness test in the lower bound.
const DISJOINT_MARGIN: f64 = 1e-6;

/// Counters of a search.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SearchStats {
    /// States expanded.
    pub nodes: u64,
    /// States cut by the lower bound.
    pub bound_cuts: u64,
    /// States cut by the transposition table.
    pub table_cuts: u64,
    /// Clusters re-solved by [`Search::improve`].
    pub clusters: u64,
    /// Steiner points saved by [`Search::improve`].
    pub saved: u64,
    /// The node budget ran out at least once.
    pub exhausted: bool,
}

/// A depth-limited search with a shared transposition table and a node budget.
pub struct Search {
    /// Steiner-set hash -> largest insertion budget known to fail from that state.
    failed: HashMap<u64, usize>,
    max_nodes: u64,
    /// Node limit of the current call (for per-cluster limits).
    call_limit: u64,
    /// The current call ran out of nodes (its failures prove nothing).
    aborted: bool,
    /// Extra candidates of the current call (the points a cluster move deleted): those in
    /// a target's circumdisk join its candidates, so a re-solve can keep some of them.
    pool: Vec<Point>,
    /// Non-obtuse states (Steiner-set hashes) that do not count as completions: a plateau
    /// move must end somewhere new.
    forbid: Vec<u64>,
    /// Plateau moves (re-solves with as many points, to a state not seen before) that
    /// [`Search::improve`] may make when no cluster improves.
    pub plateau_moves: usize,
    /// Configuration-independent candidates (see [`Search::with_global`]).
    global: Option<GlobalPool>,
    stats: SearchStats,
}

/// A lower bound on the insertions that make `cdt` non-obtuse (no removals): the size of a
/// greedy set of obtuse triangles with pairwise disjoint closed circumdisks, smallest disks
/// first.
pub fn insertion_lower_bound(cdt: &Cdt) -> usize {
    let mut disks: Vec<Disk> = cdt
        .obtuse_triangles()
        .into_iter()
        .filter_map(|t| tri_disk(cdt, t))
        .collect();
    // A degenerate obtuse triangle has no disk; it still needs a point.
    let degenerate = cdt.obtuse_count() - disks.len();
    disks.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut chosen: Vec<Disk> = Vec::new();
    for d in disks {
        if chosen.iter().all(|&c| clearly_disjoint(c, d)) {
            chosen.push(d);
        }
    }
    chosen.len() + usize::from(degenerate > 0 && chosen.is_empty())
}

/// The closed disks are disjoint, with a margin far above float error.
fn clearly_disjoint(a: Disk, b: Disk) -> bool {
    let (ra, rb) = (a.1.sqrt(), b.1.sqrt());
    let dx = a.0.0 - b.0.0;
    let dy = a.0.1 - b.0.1;
    let d = (dx * dx + dy * dy).sqrt();
    d.is_finite() && ra.is_finite() && rb.is_finite() && d > (ra + rb) * (1.0 + DISJOINT_MARGIN)
}

impl Search {
    /// A search that expands at most `max_nodes` states over its lifetime.
    pub fn new(max_nodes: u64) -> Search {
        Search {
            failed: HashMap::new(),
            max_nodes,
            call_limit: u64::MAX,
            aborted: false,
            pool: Vec::new(),
            forbid: Vec::new(),
            plateau_moves: 0,
            global: None,
            stats: SearchStats::default(),
        }
    }

    /// Adds the configuration-independent candidates of [`crate::candidates::global`] (built
    /// from `input`, the CDT of the instance without Steiner points) to every branching:
    /// input feet, Thales points and segment midpoints in the target's circumdisk, feet of the
    /// current Steiner points, and circle-arrangement cells.
    pub fn with_global(mut self, input: &Cdt) -> Search {
        self.global = Some(GlobalPool::new(input));
        self
    }

    /// The counters so far.
    pub fn stats(&self) -> &SearchStats {
        &self.stats
    }

    fn out_of_nodes(&mut self) -> bool {
        if self.stats.nodes >= self.max_nodes || self.stats.nodes >= self.call_limit {
            self.stats.exhausted = true;
            self.aborted = true;
            true
        } else {
            false
        }
    }

    /// Inserts at most `budget` points so that no triangle is obtuse. On success the
    /// insertions stay (true); otherwise `cdt` is as before (false: no completion among the
    /// candidates within the budget, or the node budget ran out — see [`SearchStats`]).
    pub fn complete(&mut self, cdt: &mut Cdt, budget: usize) -> bool {
        self.complete_within(cdt, budget, u64::MAX)
    }

    fn complete_within(&mut self, cdt: &mut Cdt, budget: usize, nodes: u64) -> bool {
        self.call_limit = self.stats.nodes.saturating_add(nodes);
        self.aborted = false;
        let cp = cdt.checkpoint();
        if self.dfs(cdt, budget) {
            cdt.commit(cp);
            true
        } else {
            cdt.rollback(cp);
            false
        }
    }

    fn solved(&self, cdt: &Cdt) -> bool {
        cdt.obtuse_count() == 0 && !self.forbid.contains(&cdt.steiner_hash())
    }

    fn dfs(&mut self, cdt: &mut Cdt, budget: usize) -> bool {
        if self.solved(cdt) {
            return true;
        }
        if budget == 0 || self.out_of_nodes() {
            return false;
        }
        let key = cdt.steiner_hash();
        if self.failed.get(&key).is_some_and(|&b| b >= budget) {
            self.stats.table_cuts += 1;
            return false;
        }
        if insertion_lower_bound(cdt) > budget {
            self.stats.bound_cuts += 1;
            return false;
        }
        self.stats.nodes += 1;
        let cands = self.branch_candidates(cdt, budget);
        // Evaluate every child once: drop those the bound cuts, order the rest.
        let mut children: Vec<(usize, usize, u64, Point)> = Vec::new();
        for p in cands {
            let cp = cdt.checkpoint();
            let before = cdt.steiner_count();
            if cdt.insert(p.clone()).is_ok() && cdt.steiner_count() > before {
                if self.solved(cdt) {
                    cdt.commit(cp);
                    return true;
                }
                let lb = insertion_lower_bound(cdt);
                let h = cdt.steiner_hash();
                if lb < budget && self.failed.get(&h).is_none_or(|&b| b < budget - 1) {
                    children.push((lb, cdt.obtuse_count(), h, p));
                } else {
                    self.stats.bound_cuts += 1;
                }
            }
            cdt.rollback(cp);
        }
        children.sort_by_key(|c| (c.0, c.1));
        children.dedup_by_key(|c| c.2);
        for (_, _, _, p) in children {
            let cp = cdt.checkpoint();
            if cdt.insert(p).is_ok() && self.dfs(cdt, budget - 1) {
                cdt.commit(cp);
                return true;
            }
            cdt.rollback(cp);
            if self.aborted {
                return false;
            }
        }
        // Failures with forbidden completions prove nothing for later calls.
        if !self.aborted && self.forbid.is_empty() {
            let e = self.failed.entry(key).or_insert(0);
            *e = (*e).max(budget);
        }
        false
    }

    /// Candidate fixes of the most constrained obtuse triangle (fewest candidates, but at
    /// least one, among the few with the smallest circumdisks). With one insertion left, only points in every
    /// obtuse circumdisk are kept.
    fn branch_candidates(&self, cdt: &Cdt, budget: usize) -> Vec<Point> {
        let need: Vec<Disk> = if budget == 1 {
            obtuse_disks(cdt)
        } else {
            Vec::new()
        };
        let mut obtuse: Vec<(f64, TriId)> = cdt
            .obtuse_slice()
            .iter()
            .map(|&t| (tri_disk(cdt, t).map_or(f64::INFINITY, |d| d.1), t))
            .collect();
        obtuse.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let all: Vec<TriId> = obtuse.iter().map(|o| o.1).collect();
        let parts = components(cdt, &all);
        let disks: Vec<Disk> = if self.global.is_some() {
            obtuse_disks(cdt)
        } else {
            Vec::new()
        };
        let mut best: Option<Vec<Point>> = None;
        for &(_, t) in obtuse.iter().take(TARGET_CHOICES) {
            let mut c = local::candidates(cdt, t, &need, 0, false, &REPAIR_CANDIDATES);
            if let Some(part) = parts.iter().find(|p| p.contains(&t)) {
                let hole = grow(cdt, part);
                if hole.len() <= MAX_HOLE {
                    c.extend(hole_candidates(cdt, &hole, &need));
                }
            }
            if let (Some(g), Some(d)) = (&self.global, tri_disk(cdt, t)) {
                let before = c.len();
                c.extend(g.in_disk(d).cloned());
                c.extend(steiner_feet(cdt, g.segments(), d));
                c.extend(arrangement_points(cdt, d, &disks));
                if !need.is_empty() {
                    let mut i = before;
                    while i < c.len() {
                        if in_all_disks(&c[i], &need) {
                            i += 1;
                        } else {
                            c.swap_remove(i);
                        }
                    }
                }
            }
            if let Some((cf, r2)) = tri_disk(cdt, t) {
                c.extend(
                    self.pool
                        .iter()
                        .filter(|p| {
                            let (x, y) = p.to_f64();
                            (x - cf.0).powi(2) + (y - cf.1).powi(2) <= r2 * (1.0 + 1e-6)
                        })
                        .cloned(),
                );
            }
            let c = tidy(c);
            // A triangle without candidates of its own may still fall to another's points.
            if !c.is_empty() && best.as_ref().is_none_or(|b| c.len() < b.len()) {
                best = Some(c);
            }
        }
        best.unwrap_or_default()
    }

    /// Large-neighbourhood improvement of a non-obtuse `cdt`: deletes clusters of 2 to
    /// `max_cluster` nearby Steiner points and re-solves each with one point fewer (at most
    /// `cluster_nodes` states per cluster), until no cluster improves or the node budget
    /// runs out. Returns the number of Steiner points saved; `cdt` stays non-obtuse.
    pub fn improve(&mut self, cdt: &mut Cdt, max_cluster: usize, cluster_nodes: u64) -> usize {
        if cdt.obtuse_count() != 0 {
            return 0;
        }
        let start = cdt.steiner_count();
        let mut walk = Walk::new(cdt, max_cluster, cluster_nodes, self.plateau_moves);
        while walk.step(self, cdt) != WalkStep::Done {}
        let saved = start.saturating_sub(cdt.steiner_count());
        self.stats.saved += saved as u64;
        saved
    }

    /// Re-solves one cluster: deletes it and completes with `budget` insertions (states in
    /// `visited` do not count when `plateau`). Kept only if it improves (or, with
    /// `plateau`, ends somewhere new); otherwise `cdt` is as before.
    fn resolve_cluster(
        &mut self,
        cdt: &mut Cdt,
        cluster: &[VertexId],
        cluster_nodes: u64,
        plateau: bool,
        visited: &[u64],
    ) -> bool {
        let before = cdt.steiner_count();
        let cp = cdt.checkpoint();
        self.pool = cluster.iter().map(|&v| cdt.point(v).clone()).collect();
        if cluster.iter().any(|&v| cdt.remove(v).is_err()) {
            cdt.rollback(cp);
            self.pool.clear();
            return false;
        }
        self.stats.clusters += 1;
        let m = cluster.len();
        let budget = if plateau { m } else { m - 1 };
        if plateau {
            self.forbid = visited.to_vec();
        }
        let found = self.complete_within(cdt, budget, cluster_nodes);
        self.forbid.clear();
        self.pool.clear();
        self.call_limit = u64::MAX;
        if found && (plateau || cdt.steiner_count() < before) {
            cdt.commit(cp);
            true
        } else {
            cdt.rollback(cp);
            false
        }
    }
}

/// `part` plus the region triangles across its unconstrained edges.
fn grow(cdt: &Cdt, part: &[TriId]) -> Vec<TriId> {
    let mut out = part.to_vec();
    for &t in part {
        for i in 0..3u8 {
            if !cdt.is_constrained(t, i)
                && let Some(n) = cdt.neighbor(t, i)
                && cdt.in_region(n)
                && !out.contains(&n)
            {
                out.push(n);
            }
        }
    }
    out.sort_unstable();
    out
}
