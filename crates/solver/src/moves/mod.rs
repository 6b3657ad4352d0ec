//! Owns Phase B: the improvement moves on a non-obtuse state and their scheduling.
//!
//! An [`Improver`] works on a [`Cdt`] without obtuse region triangles and only ever leaves it
//! in such a state, with fewer (or, for plateau moves, as many) Steiner points. Every move is
//! a trial on the kernel between a checkpoint and a commit or rollback:
//!
//! - **remove**: delete one Steiner point;
//! - **merge** (2 → 1) and **triple** (3 → 2): delete adjacent Steiner points, then re-solve
//!   the hole: single points from the exact polygon-centre conditions over the hole's boundary
//!   polygon (and over each part of it cut by a constraint), simple points on the hole's
//!   constrained edges, the local candidates of the obtuse triangles left, and last the axis
//!   projections `(u.x, v.y)` of the hole's vertex pairs ([`crate::candidates::axis`]);
//! - **cluster** (Gwamegi's destroy-and-repair, second place, `slothetic/CG2025`): delete
//!   every Steiner point within `r = sqrt(U·w)·d` of a random seed point (d = distance to its nearest Steiner
//!   neighbour), then repair with at most k − 1 insertions (greedy while more than two are
//!   left, then the small search below); `w` starts at 2, grows by 1 after a full round of
//!   failures and is reset to 2 after a success;
//! - **relocate** (plateau): move one point to another exact fan centre of its hole (or an
//!   axis projection of the hole's vertices) that keeps the state non-obtuse.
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
//! reproduce a run. Repairs live in [`repair`], cluster and relocation moves in [`cluster`];
//! [`crate::polish`] simplifies coordinates (Phase C) before each round.

mod cluster;
mod repair;

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;
use rand_core::SeedableRng;
use rand_pcg::Pcg64Mcg;

use crate::polish::polish;
use crate::rng::Seeded;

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
/// use nonobtuse_solver::internals::{Improver, MoveOutcome};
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

impl Seeded for Improver {
    type Rng = Pcg64Mcg;

    fn rng(&mut self) -> &mut Pcg64Mcg {
        &mut self.rng
    }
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
pub(crate) fn insert_hint(cdt: &mut Cdt, p: Point, hint: Option<TriId>) -> bool {
    let r = match hint {
        Some(t) if cdt.is_triangle(t) => cdt.insert_from(p, t),
        _ => cdt.insert(p),
    };
    r.is_ok()
}
