//! Systematic search for small instances and small clusters (issue #12).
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

use crate::candidates::hole::{components, hole_candidates};
use crate::candidates::local;
use crate::candidates::tidy;
use crate::screen::{Disk, obtuse_disks, tri_disk};
use crate::strategy::REPAIR_CANDIDATES;
use crate::warm_start::{cdt_from_solution, solution_from_cdt};
use crate::{Session, SolverError, SolverOptions};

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
    stats: SearchStats,
}

/// A lower bound on the insertions that make `cdt` non-obtuse (no removals): the size of a
/// greedy set of obtuse triangles with pairwise disjoint closed circumdisks, smallest disks
/// first.
pub fn insertion_lower_bound(cdt: &Cdt) -> usize {
    let mut disks: Vec<Disk> = cdt.obtuse_iter().filter_map(|t| tri_disk(cdt, t)).collect();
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
            stats: SearchStats::default(),
        }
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
            .obtuse_iter()
            .map(|t| (tri_disk(cdt, t).map_or(f64::INFINITY, |d| d.1), t))
            .collect();
        obtuse.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let all: Vec<TriId> = obtuse.iter().map(|o| o.1).collect();
        let parts = components(cdt, &all);
        let mut best: Option<Vec<Point>> = None;
        for &(_, t) in obtuse.iter().take(TARGET_CHOICES) {
            let mut c = local::candidates(cdt, t, &need, 0, false, &REPAIR_CANDIDATES);
            if let Some(part) = parts.iter().find(|p| p.contains(&t)) {
                let hole = grow(cdt, part);
                if hole.len() <= MAX_HOLE {
                    c.extend(hole_candidates(cdt, &hole, &need));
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
        let mut visited: Vec<u64> = vec![cdt.steiner_hash()];
        let mut plateau_left = self.plateau_moves;
        // Plateau moves keep the count, so wherever the walk ends is as good as its start.
        loop {
            match self.cluster_pass(cdt, max_cluster, cluster_nodes, false, &visited) {
                Pass::Improved => {
                    visited.push(cdt.steiner_hash());
                    continue;
                }
                Pass::OutOfNodes => break,
                Pass::Nothing => {}
            }
            if plateau_left == 0 {
                break;
            }
            plateau_left -= 1;
            if !matches!(
                self.cluster_pass(cdt, max_cluster, cluster_nodes, true, &visited),
                Pass::Improved
            ) {
                break;
            }
            visited.push(cdt.steiner_hash());
        }
        self.call_limit = u64::MAX;
        self.pool.clear();
        let saved = start.saturating_sub(cdt.steiner_count());
        self.stats.saved += saved as u64;
        saved
    }

    /// One pass over the clusters of 1 to `max_cluster` nearby Steiner points: the first
    /// re-solve with one point fewer (or, with `plateau`, as many points, ending in a state
    /// not in `visited`) is kept.
    fn cluster_pass(
        &mut self,
        cdt: &mut Cdt,
        max_cluster: usize,
        cluster_nodes: u64,
        plateau: bool,
        visited: &[u64],
    ) -> Pass {
        let first = if plateau { 2 } else { 1 };
        for m in first..=max_cluster {
            let steiner = cdt.steiner_vertices();
            if steiner.len() < m {
                break;
            }
            let mut seen: Vec<Vec<VertexId>> = Vec::new();
            for &s in &steiner {
                if self.stats.nodes >= self.max_nodes {
                    self.stats.exhausted = true;
                    return Pass::OutOfNodes;
                }
                let mut cluster = nearest(cdt, s, &steiner, m);
                cluster.sort_unstable();
                if seen.contains(&cluster) {
                    continue;
                }
                seen.push(cluster.clone());
                let before = cdt.steiner_count();
                let cp = cdt.checkpoint();
                self.pool = cluster.iter().map(|&v| cdt.point(v).clone()).collect();
                if cluster.iter().any(|&v| cdt.remove(v).is_err()) {
                    cdt.rollback(cp);
                    continue;
                }
                self.stats.clusters += 1;
                let budget = if plateau { m } else { m - 1 };
                if plateau {
                    self.forbid = visited.to_vec();
                }
                let found = self.complete_within(cdt, budget, cluster_nodes);
                self.forbid.clear();
                if found && (plateau || cdt.steiner_count() < before) {
                    cdt.commit(cp);
                    return Pass::Improved;
                }
                cdt.rollback(cp);
            }
        }
        Pass::Nothing
    }
}

/// The outcome of one cluster pass.
enum Pass {
    Improved,
    Nothing,
    OutOfNodes,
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

/// `s` and the `m − 1` Steiner points nearest to it (float distance, ties by id).
fn nearest(cdt: &Cdt, s: VertexId, steiner: &[VertexId], m: usize) -> Vec<VertexId> {
    let (sx, sy) = cdt.point(s).to_f64();
    let mut by: Vec<(f64, VertexId)> = steiner
        .iter()
        .map(|&v| {
            let (x, y) = cdt.point(v).to_f64();
            ((x - sx).powi(2) + (y - sy).powi(2), v)
        })
        .collect();
    by.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    by.into_iter().take(m).map(|b| b.1).collect()
}

/// Settings of [`solve_small`]. All budgets are deterministic.
#[derive(Debug, Clone, PartialEq)]
pub struct SmallOptions {
    /// Seeds of the normal-solver restarts.
    pub seeds: Vec<u64>,
    /// Steps of each normal-solver run.
    pub steps: u64,
    /// Largest cluster re-solved by the large-neighbourhood move.
    pub max_cluster: usize,
    /// States per cluster re-solve.
    pub cluster_nodes: u64,
    /// States of the cluster re-solves over the whole call (shared equally by the restarts).
    pub max_nodes: u64,
    /// States for the search from the input triangulation (0: skip it).
    pub scratch_nodes: u64,
    /// Plateau moves per improvement run (see [`Search::plateau_moves`]).
    pub plateau_moves: usize,
}

impl Default for SmallOptions {
    fn default() -> Self {
        SmallOptions {
            // Two restarts of 3,000 steps beat four of 1,500 on the 13 challenge instances
            // with n <= 20 that were above the best known (204 against 208 points), and 4,500
            // steps gained one more point at up to 7 CPU seconds.
            seeds: vec![0, 1],
            steps: 3000,
            max_cluster: 4,
            cluster_nodes: 400,
            max_nodes: 24_000,
            scratch_nodes: 0,
            plateau_moves: 30,
        }
    }
}

/// The result of [`solve_small`].
#[derive(Debug, Clone)]
pub struct SmallResult {
    /// The best non-obtuse solution found (None if no run reached one).
    pub solution: Option<Solution>,
    /// Best Steiner count of the normal solver alone, over the seeds.
    pub normal_best: Option<usize>,
    /// The search's counters.
    pub stats: SearchStats,
}

/// Restarts of the normal solver from `options.seeds`, each followed by the exhaustive
/// cluster re-solves of [`Search::improve`]; the best result over all restarts (never
/// worse than the normal solver's best).
pub fn solve_small(
    instance: &Instance,
    options: &SmallOptions,
) -> Result<SmallResult, SolverError> {
    let mut search = Search::new(options.max_nodes);
    search.plateau_moves = options.plateau_moves;
    let mut best: Option<Cdt> = None;
    let mut normal_best: Option<usize> = None;
    for &seed in &options.seeds {
        let mut session = Session::new(
            instance,
            SolverOptions {
                seed,
                time_limit_ms: f64::INFINITY,
                max_steps: Some(options.steps),
            },
        )?;
        while !session.step_units(256).done {}
        let Some(sol) = session.best_solution() else {
            continue;
        };
        normal_best = Some(normal_best.map_or(sol.steiner.len(), |b| b.min(sol.steiner.len())));
        let mut cdt =
            cdt_from_solution(instance, &sol).map_err(|source| SolverError::BadStart {
                uid: instance.uid.clone(),
                source,
            })?;
        // Each restart gets an equal share of the states, so early ones cannot starve the rest.
        let share = options.max_nodes / options.seeds.len().max(1) as u64;
        search.max_nodes = search.stats.nodes.saturating_add(share);
        search.improve(&mut cdt, options.max_cluster, options.cluster_nodes);
        if best
            .as_ref()
            .is_none_or(|b| cdt.steiner_count() < b.steiner_count())
        {
            best = Some(cdt);
        }
    }
    search.max_nodes = u64::MAX;
    if options.scratch_nodes > 0 {
        let mut cdt = Cdt::new(
            instance.points.clone(),
            &instance.boundary,
            &instance.constraints,
        )
        .map_err(|source| SolverError::Triangulation {
            uid: instance.uid.clone(),
            source,
        })?;
        // From one below the best count down: each success is a new best; iterative
        // deepening from the lower bound spent the whole budget on hopeless small budgets.
        let mut left = options.scratch_nodes;
        let mut k = best
            .as_ref()
            .map_or(usize::MAX, |b| b.steiner_count())
            .saturating_sub(1);
        while left > 0 && k >= insertion_lower_bound(&cdt) {
            let start = search.stats.nodes;
            let found = search.complete_within(&mut cdt, k, left);
            left = left.saturating_sub(search.stats.nodes - start);
            if !found {
                break;
            }
            k = cdt.steiner_count().saturating_sub(1);
            best = Some(cdt.clone());
            let cp = cdt.checkpoint();
            for v in cdt.steiner_vertices() {
                let _ = cdt.remove(v);
            }
            cdt.commit(cp);
        }
        search.call_limit = u64::MAX;
    }
    Ok(SmallResult {
        solution: best.map(|c| solution_from_cdt(&c, &instance.uid)),
        normal_best,
        stats: search.stats.clone(),
    })
}
