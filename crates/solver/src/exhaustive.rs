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

use crate::candidates::global::{GlobalPool, arrangement_points, steiner_feet};
use crate::candidates::hole::{components, hole_candidates};
use crate::candidates::local;
use crate::candidates::tidy;
use crate::engine::Engine;
use crate::screen::{Disk, in_all_disks, obtuse_disks, tri_disk};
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
    /// Configuration-independent candidates (see [`Search::with_global`]).
    global: Option<GlobalPool>,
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
            .obtuse_iter()
            .map(|t| (tri_disk(cdt, t).map_or(f64::INFINITY, |d| d.1), t))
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

/// What one [`Walk::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WalkStep {
    /// A cluster re-solve saved a point (or made a plateau move).
    Improved,
    /// One cluster was tried without success.
    Tried,
    /// No cluster is left to try (or the search's node budget ran out).
    Done,
}

/// The cluster walk of [`Search::improve`] one cluster at a time, so a caller can stop
/// between clusters (anytime): passes over the clusters of 1 to `max_cluster` nearby
/// Steiner points, keeping the first re-solve with one point fewer; when a pass finds
/// none, up to `plateau_moves` passes that keep the count but end in a state not visited
/// before (clusters of 2 and more), each followed by improving passes again.
#[derive(Debug, Clone)]
pub struct Walk {
    max_cluster: usize,
    cluster_nodes: u64,
    plateau_left: usize,
    visited: Vec<u64>,
    plateau: bool,
    m: usize,
    idx: usize,
    seen: Vec<Vec<VertexId>>,
    done: bool,
}

impl Walk {
    /// A walk from the non-obtuse `cdt`.
    pub fn new(cdt: &Cdt, max_cluster: usize, cluster_nodes: u64, plateau_moves: usize) -> Walk {
        Walk {
            max_cluster,
            cluster_nodes,
            plateau_left: plateau_moves,
            visited: vec![cdt.steiner_hash()],
            plateau: false,
            m: 1,
            idx: 0,
            seen: Vec::new(),
            done: cdt.obtuse_count() != 0,
        }
    }

    fn restart_pass(&mut self, plateau: bool) {
        self.plateau = plateau;
        self.m = if plateau { 2 } else { 1 };
        self.idx = 0;
        self.seen.clear();
    }

    /// The next untried cluster of the current pass, advancing the cursor; `None` when the
    /// pass is over.
    fn next_cluster(&mut self, cdt: &Cdt) -> Option<Vec<VertexId>> {
        let steiner = cdt.steiner_vertices();
        while self.m <= self.max_cluster && steiner.len() >= self.m {
            while self.idx < steiner.len() {
                let s = steiner[self.idx];
                self.idx += 1;
                let mut cluster = nearest(cdt, s, &steiner, self.m);
                cluster.sort_unstable();
                if !self.seen.contains(&cluster) {
                    self.seen.push(cluster.clone());
                    return Some(cluster);
                }
            }
            self.m += 1;
            self.idx = 0;
            self.seen.clear();
        }
        None
    }

    /// Tries the next cluster on `cdt` (which must be the state the walk left).
    pub fn step(&mut self, search: &mut Search, cdt: &mut Cdt) -> WalkStep {
        loop {
            if self.done {
                return WalkStep::Done;
            }
            if search.stats.nodes >= search.max_nodes {
                search.stats.exhausted = true;
                self.done = true;
                return WalkStep::Done;
            }
            let Some(cluster) = self.next_cluster(cdt) else {
                // Pass over: a plateau pass follows an improving one while moves are left.
                if self.plateau || self.plateau_left == 0 {
                    self.done = true;
                    return WalkStep::Done;
                }
                self.plateau_left -= 1;
                self.restart_pass(true);
                continue;
            };
            let plateau = self.plateau;
            if search.resolve_cluster(cdt, &cluster, self.cluster_nodes, plateau, &self.visited) {
                self.visited.push(cdt.steiner_hash());
                self.restart_pass(false);
                return WalkStep::Improved;
            }
            return WalkStep::Tried;
        }
    }

    /// The walk has nothing left to try.
    pub fn is_done(&self) -> bool {
        self.done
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
    /// Add the configuration-independent candidates ([`Search::with_global`]).
    pub global: bool,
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
            // Off by measurement: on the 9 challenge instances with n <= 20 that stay above
            // the best known, the global candidates gave the same counts (none better) at
            // 3-4x the CPU time and nodes (`small_search --global 1`).
            global: false,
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
    if options.global {
        let input = Cdt::new(
            instance.points.clone(),
            &instance.boundary,
            &instance.constraints,
        )
        .map_err(|source| SolverError::Triangulation {
            uid: instance.uid.clone(),
            source,
        })?;
        search = search.with_global(&input);
    }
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

/// Instances with at most this many input points get the systematic search inside every
/// [`Session`] (see [`SmallDriver`]). At 20 points a cluster re-solve of a few hundred
/// states takes a fraction of a second; the challenge's next size up (40) has states
/// several times larger, where the normal improver's cheaper moves make better use of time.
pub const SMALL_MAX_POINTS: usize = 30;

/// Sessions run the small-instance search: off by measurement. At `--steps 6000` (seed 0,
/// about 2-4 CPU s) on the 11 challenge instances with n <= 20 above the best known and 12
/// unseen generated ones (10-20 points), it matched the plain engine on 22 and lost a point
/// on one (`simple-polygon-exterior_20_92dcd467`, 21 vs 20): restarting the engine with a
/// new seed after each walk throws away the engine's own later gains. Follow-up: continue
/// the same engine between walks, then measure again.
const SMALL_IN_SESSION: bool = false;

/// Engine steps of each normal-solver run before its best solution is handed to the
/// cluster walk (the default of [`SmallOptions::steps`]).
const ENGINE_ROUND_STEPS: u64 = 3000;
/// States per cluster re-solve in the session's walk (one walk step tries one cluster).
const DRIVER_CLUSTER_NODES: u64 = 400;
/// Largest cluster of the session's walk.
const DRIVER_MAX_CLUSTER: usize = 4;
/// Plateau moves per walk.
const DRIVER_PLATEAU_MOVES: usize = 30;
/// The walk uses the global candidates: off, as [`SmallOptions::global`] (same counts at
/// several times the cost on the small challenge instances).
const DRIVER_GLOBAL: bool = false;

/// The systematic search wired into a [`Session`] on small instances: rounds of
/// the normal solver ([`ENGINE_ROUND_STEPS`] steps, a fresh seed each round after the
/// first), each round's best handed to a cluster [`Walk`], one cluster per session step. The best non-obtuse state over all rounds and walks is kept,
/// so the session is anytime; the schedule depends only on the seed and the steps done
/// (never on the budget), so a longer budget extends the same run.
pub(crate) struct SmallDriver {
    instance: Instance,
    seed: u64,
    round: u64,
    search: Search,
    walk: Option<(Walk, Cdt)>,
    best: Option<(usize, Solution)>,
    /// Steps of the driver's own (walk steps and hand-offs).
    steps: u64,
    /// Steps of the engines retired by restarts.
    retired: u64,
}

impl SmallDriver {
    /// A driver for `instance` when it is small enough, else `None`.
    pub(crate) fn for_instance(instance: &Instance, seed: u64) -> Option<SmallDriver> {
        if !SMALL_IN_SESSION || instance.points.len() > SMALL_MAX_POINTS {
            return None;
        }
        let mut search = Search::new(u64::MAX);
        if DRIVER_GLOBAL {
            let input = Cdt::new(
                instance.points.clone(),
                &instance.boundary,
                &instance.constraints,
            )
            .ok()?;
            search = search.with_global(&input);
        }
        search.plateau_moves = DRIVER_PLATEAU_MOVES;
        Some(SmallDriver {
            instance: instance.clone(),
            seed,
            round: 0,
            search,
            walk: None,
            best: None,
            steps: 0,
            retired: 0,
        })
    }

    /// Steps done outside the current engine.
    pub(crate) fn steps(&self) -> u64 {
        self.steps + self.retired
    }

    /// Steiner count of the best non-obtuse state the driver holds.
    pub(crate) fn best_steiner(&self) -> Option<usize> {
        self.best.as_ref().map(|b| b.0)
    }

    /// The best non-obtuse solution the driver holds (without solver meta).
    pub(crate) fn best_solution(&self) -> Option<&Solution> {
        self.best.as_ref().map(|b| &b.1)
    }

    fn offer(&mut self, cdt: &Cdt) {
        if cdt.obtuse_count() == 0 && self.best.as_ref().is_none_or(|b| cdt.steiner_count() < b.0) {
            self.best = Some((
                cdt.steiner_count(),
                solution_from_cdt(cdt, &self.instance.uid),
            ));
        }
    }

    /// One unit of work: an engine step, a hand-off of the engine's best to a new walk, one
    /// cluster of the walk, or a restart of the engine with the next seed.
    pub(crate) fn step(&mut self, engine: &mut Engine) {
        if let Some((walk, cdt)) = &mut self.walk {
            self.steps += 1;
            let r = walk.step(&mut self.search, cdt);
            if r == WalkStep::Improved {
                let c = cdt.clone();
                self.offer(&c);
            }
            if r == WalkStep::Done {
                self.walk = None;
                self.restart(engine);
            }
            return;
        }
        let feasible = engine.best_feasible_steiner().is_some();
        let round_over = engine.steps() >= ENGINE_ROUND_STEPS || engine.finished();
        // Without any non-obtuse state yet, the engine keeps going: a restart would lose it.
        if !round_over || (!feasible && self.best.is_none() && !engine.finished()) {
            engine.step();
            return;
        }
        self.steps += 1;
        let start = engine
            .best_solution()
            .filter(|_| feasible)
            .and_then(|sol| cdt_from_solution(&self.instance, &sol).ok());
        match start {
            Some(cdt) => {
                self.offer(&cdt);
                let walk = Walk::new(
                    &cdt,
                    DRIVER_MAX_CLUSTER,
                    DRIVER_CLUSTER_NODES,
                    DRIVER_PLATEAU_MOVES,
                );
                self.walk = Some((walk, cdt));
            }
            None => self.restart(engine),
        }
    }

    /// Replaces the engine by a fresh one with the next round's seed.
    fn restart(&mut self, engine: &mut Engine) {
        self.round += 1;
        let seed = self
            .seed
            .wrapping_add(self.round.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        if let Ok(e) = Engine::new(&self.instance, seed) {
            self.retired += engine.steps();
            *engine = e;
        }
    }
}
