//! Owns the search control: an [`Engine`] holds the exact CDT and runs Phase A (greedy
//! construction until nothing is obtuse, with resets, restarts, prunes, kicks and the LEPP
//! fallback when stalled) and hands non-obtuse states to Phase B (the
//! [`Improver`](crate::moves::Improver)), one deterministic step at a time.
//!
//! The greedy move and its trial scoring live in [`greedy`], the stalled-state moves
//! (prunes, kicks, LEPP) in [`stall`]; candidates come from [`crate::candidates::local`] and
//! the weights of each attempt from [`Strategy`].

mod best;
mod greedy;
mod stall;
#[cfg(test)]
pub(crate) mod tests;

use nonobtuse_cdt::{Cdt, CdtError, TriId, VertexId};
use nonobtuse_exact::Point;
use nonobtuse_model::{Instance, Solution};
use rand_core::SeedableRng;
use rand_pcg::Pcg64;

use crate::candidates::local;
use crate::cost::{cost_of, non_superseded_count, superseded};
use crate::geom::MAX_CANDIDATE_BITS;
use crate::moves::{Improver, MoveOutcome};
use crate::ortho::is_axis_parallel;
use crate::rect::rectangle_points;
use crate::rng::Seeded;
use crate::strategy::{CONSTRUCTION_CANDIDATES, Strategy};
use crate::warm_start::{cdt_from_solution, input_cdt, solution_from_cdt};
use crate::{Phase, Snapshot, SolverError};
use best::{Best, solution_of};

/// Returns to an attempt's best state before a full restart.
const MAX_RESETS: u32 = 4;

/// Construction steps between prunes (removals of Steiner points that no longer help).
/// Every 10 steps took 7 of 8 stalling instances to a non-obtuse state in 10 s, against 4
/// without pruning; every 5 or 20 steps, pruning only once stalled, or only when the move
/// cost does not rise all did worse on the hardest ones.
const PRUNE_EVERY: u64 = 10;

/// A state with at most this many obtuse triangles is copied whenever it is a new best (of
/// the run, or of the attempt for resets), on inputs of at most [`COPY_EVERY_BEST_MAX_INPUT`]
/// points. Otherwise a new best is copied only once it has a tenth fewer obtuse triangles
/// than the last copy (or none): a copy costs time linear in the size of the state, and
/// early in a large construction nearly every step is a new best (copying each was quadratic
/// in the size). The challenge's instances (at most 250 points) start with at most 302
/// obtuse triangles, so for them every best is copied as before.
const COPY_EVERY_BEST_FROM: usize = 512;

/// Inputs up to this many points copy every new best below [`COPY_EVERY_BEST_FROM`] obtuse
/// triangles. Above it a copy costs more than a step: at 2,000 points, copying each new best
/// (sorting all edges into a solution) was a fifth of the construction's time, so only
/// geometrically fewer obtuse triangles are copied (about 30 copies from 300 obtuse).
const COPY_EVERY_BEST_MAX_INPUT: usize = 500;

/// Inputs with more points than this are *large*: their construction works locally where the
/// default scans the whole state. Prunes consider only Steiner points near committed changes
/// ([`Cdt::take_changed_vertices`]) and targets are drawn at random from the obtuse set
/// instead of classifying every obtuse triangle (see [`Engine::targets`]). Each per-step scan
/// was linear in the state (at 10,000 points prunes alone cost about a millisecond per
/// step); the challenge's instances (at most 250 points) keep the scans, so their runs are
/// unchanged.
const LARGE_INPUT: usize = 500;

/// Smaller axis-parallel polygons without constraints start with the greedy construction
/// (slightly better on the challenge's orthogonal instances: 341 against 343 at 20 s) and
/// switch to the rectangle construction after this many construction steps per input point
/// without a non-obtuse state. The greedy construction usually gets there within 0.7 steps
/// per point, but on some of the official generator's 250-vertex polygons it took 1.3-5.3
/// (9 s on one); the rectangle construction is immediate and about as good after Phase B
/// (3,060 against 3,061 Steiner points on 39 such polygons at 5 s).
const RECT_FALLBACK_STEPS_PER_POINT: u64 = 1;

/// Random draws from the obtuse set per target on large inputs (enough to meet the rarer
/// kinds: triangles facing a constrained edge, non-superseded ones).
const TARGET_DRAWS_PER_TARGET: usize = 8;

/// A new best with `obtuse` triangles is worth copying when the last copy had `copied`
/// (`n`: input points).
fn worth_copy(obtuse: usize, copied: usize, n: usize) -> bool {
    (obtuse <= COPY_EVERY_BEST_FROM && n <= COPY_EVERY_BEST_MAX_INPUT)
        || obtuse == 0
        || obtuse.saturating_mul(10) <= copied.saturating_mul(9)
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
    /// The state with the fewest obtuse triangles in this attempt (see [`worth_copy`]).
    attempt_best: Option<Cdt>,
    /// Obtuse triangles of `attempt_best`.
    attempt_copied: usize,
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
    /// Steiner hash after the last prune that removed points, consecutive prunes that
    /// came back to it, and the construction step before which prunes pause.
    prune_cycle: (u64, u32, u64),
    /// The non-superseded count of the state with this [`Cdt::generation`] (a full recount
    /// per construction step was linear in the size of the state).
    ns_cache: (u64, usize),
    /// Prunes must look at every Steiner point: the state was replaced (reset, restart)
    /// since the last prune, so the CDT's changed-vertex record does not describe it.
    prune_all: bool,
    /// On large inputs, the obtuse triangles at the last inserted point when its move fixed
    /// nothing (see `greedy_move`): the next step's first targets (see [`Engine::targets`]).
    follow: Vec<TriId>,
    /// An axis-parallel input without constraints, for the rectangle construction (see
    /// [`Engine::use_rectangles`]): taken by the first construction step on large inputs, on
    /// others by the step after `rect_after` without a non-obtuse state.
    rect_input: Option<Instance>,
    /// Construction steps after which `rect_input` is used.
    rect_after: u64,
    /// Construction steps are prune passes over the rectangle construction's points.
    thin: bool,
}

impl Engine {
    /// Builds the initial CDT.
    pub fn new(instance: &Instance, seed: u64) -> Result<Engine, CdtError> {
        Engine::start(instance, seed, None)
    }

    /// Starts from a given state of `instance` (a warm start, for example
    /// [`cdt_from_solution`](crate::internals::cdt_from_solution)): construction continues if it has obtuse triangles,
    /// improvement otherwise. Restarts still go back to the plain CDT of the input.
    pub fn from_cdt(instance: &Instance, seed: u64, start: Cdt) -> Result<Engine, CdtError> {
        Engine::start(instance, seed, Some(start))
    }

    /// [`Engine::from_cdt`] from a solution of `instance` (ours or anyone's); errors say
    /// what is wrong with it and where.
    pub fn from_solution(
        instance: &Instance,
        seed: u64,
        solution: &Solution,
    ) -> Result<Engine, SolverError> {
        let uid = || instance.uid.clone();
        let start = cdt_from_solution(instance, solution)
            .map_err(|source| SolverError::BadStart { uid: uid(), source })?;
        Engine::from_cdt(instance, seed, start)
            .map_err(|source| SolverError::Triangulation { uid: uid(), source })
    }

    fn start(instance: &Instance, seed: u64, start: Option<Cdt>) -> Result<Engine, CdtError> {
        let cdt_initial = input_cdt(instance)?;
        let warm = start.is_some();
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
            attempt_copied: usize::MAX,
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
            prune_cycle: (0, 0, 0),
            ns_cache: (0, 0),
            prune_all: true,
            follow: Vec::new(),
            thin: false,
            rect_input: (!warm && instance.constraints.is_empty() && is_axis_parallel(instance))
                .then(|| instance.clone()),
            rect_after: if n as usize > LARGE_INPUT {
                0
            } else {
                RECT_FALLBACK_STEPS_PER_POINT * n
            },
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

    /// The non-superseded count of the current state (cached per state generation).
    pub(super) fn non_superseded_now(&mut self) -> usize {
        let g = self.cdt.generation();
        if self.ns_cache.0 != g {
            self.ns_cache = (g, non_superseded_count(&self.cdt));
        }
        self.ns_cache.1
    }

    /// Records that the current state has `ns` non-superseded triangles (found by a trial
    /// of the same change).
    pub(super) fn know_non_superseded(&mut self, ns: usize) {
        self.ns_cache = (self.cdt.generation(), ns);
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

    /// The best solution so far (without solver meta): the best copy, or the current state
    /// when it is better (a large state's new bests are not all copied, see [`worth_copy`]).
    pub fn best_solution(&self) -> Option<Solution> {
        let now = (self.cdt.obtuse_count(), self.cdt.steiner_count());
        match &self.best {
            Some(b) if (b.obtuse, b.steiner) <= now => Some(solution_of(&b.state, &self.uid)),
            _ => Some(solution_from_cdt(&self.cdt, &self.uid)),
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
            Some(b) => {
                (obtuse, steiner) < (b.obtuse, b.steiner) && worth_copy(obtuse, b.obtuse, self.n)
            }
        };
        if better {
            self.best = Some(Best {
                obtuse,
                steiner,
                state: self.cdt.freeze(),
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

    /// The obtuse triangles one construction step works on: up to half the strategy's
    /// `max_targets` facing a constrained edge at their obtuse corner, then non-superseded
    /// ones, each kind in random order; superseded ones only when there is nothing else. On
    /// large inputs the candidates are random draws from the obtuse set (see
    /// [`LARGE_INPUT`]), so a step's cost does not grow with the number of obtuse triangles.
    fn targets(&mut self) -> Vec<TriId> {
        let limit = self.strategy().max_targets;
        let draws = TARGET_DRAWS_PER_TARGET * limit;
        let obt = if self.n > LARGE_INPUT && self.cdt.obtuse_count() > draws {
            self.draw_obtuse(draws)
        } else {
            self.cdt.obtuse_triangles()
        };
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
        let limit = self.strategy().max_targets;
        // An insertion that splits a triangle across its long edge often leaves an obtuse
        // triangle next to the new point: fixing that one next follows the chain, where a
        // fresh random draw left the point useless until a prune took it out again (at
        // 10,000 points most steps added such a point and fixed nothing).
        for t in std::mem::take(&mut self.follow) {
            if out.len() < limit / 2
                && self.cdt.is_triangle(t)
                && self.cdt.in_region(t)
                && self.cdt.obtuse_corner(t).is_some()
                && !out.contains(&t)
            {
                out.push(t);
            }
        }
        facing.retain(|t| !out.contains(t));
        ns.retain(|t| !out.contains(t));
        rest.retain(|t| !out.contains(t));
        let room = limit.saturating_sub(out.len());
        facing.truncate(room.min(limit / 2));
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

    /// `k` distinct obtuse triangles drawn uniformly at random (`k` below the obtuse count).
    fn draw_obtuse(&mut self, k: usize) -> Vec<TriId> {
        let m = self.cdt.obtuse_count();
        let mut picked: Vec<usize> = Vec::with_capacity(k);
        while picked.len() < k {
            let i = self.rand_below(m);
            if !picked.contains(&i) {
                picked.push(i);
            }
        }
        let all = self.cdt.obtuse_slice();
        let mut out: Vec<TriId> = picked.into_iter().map(|i| all[i]).collect();
        out.sort_unstable();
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

    /// The constructor's candidates for obtuse triangle `t` (see
    /// [`local::candidates`] at the construction's effort).
    fn candidates(&self, t: TriId) -> Vec<Point> {
        let threat = self
            .cdt
            .obtuse_corner(t)
            .map_or(0, |k| self.threat_of(self.cdt.triangle(t)[k as usize]));
        local::candidates(
            &self.cdt,
            t,
            &[],
            threat,
            self.axis,
            &CONSTRUCTION_CANDIDATES,
        )
    }

    fn construct_step(&mut self) {
        self.construct_steps += 1;
        if self.construct_steps > self.rect_after
            && self.best.as_ref().is_none_or(|b| b.obtuse > 0)
            && let Some(instance) = self.rect_input.take()
            && self.use_rectangles(&instance)
        {
            return;
        }
        if self.thin {
            if self.prune() == 0 || self.cdt.obtuse_count() > 0 {
                self.thin = false;
            }
            return;
        }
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
            if self.attempt_best.is_none() || worth_copy(obt, self.attempt_copied, self.n) {
                self.attempt_best = Some(self.cdt.clone());
                self.attempt_copied = obt;
            }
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
                self.prune_all = true;
                self.threat.clear();
                self.follow.clear();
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
        if prune_now
            && self.construct_steps >= self.prune_cycle.2
            && self.construct_steps.is_multiple_of(PRUNE_EVERY)
            && self.prune() > 0
        {
            // A prune that returns to the Steiner set of the previous one undid every point
            // since: the greedy moves and the prunes are cycling. Let the points stay for a
            // while (twice as long each time it happens again).
            let h = self.cdt.steiner_hash();
            if h == self.prune_cycle.0 {
                self.prune_cycle.1 += 1;
                let pause = PRUNE_EVERY << self.prune_cycle.1.min(8);
                self.prune_cycle.2 = self.construct_steps + pause;
            } else {
                self.prune_cycle = (h, 0, 0);
            }
            return;
        }
        let targets = self.targets();
        self.greedy_move(&targets);
    }

    /// The weights of the current construction attempt.
    fn strategy(&self) -> Strategy {
        Strategy::for_attempt(self.attempt, self.axis)
    }

    /// The initial CDT with the points of the rectangle construction ([`rectangle_points`]),
    /// when the input allows it and the result has no obtuse triangle.
    fn rectangle_state(&self, instance: &Instance) -> Option<Cdt> {
        let pts = rectangle_points(instance)?;
        let mut c = self.initial.clone();
        for p in pts {
            c.insert(p).ok()?;
        }
        (c.obtuse_count() == 0).then_some(c)
    }

    /// Replaces the state by the rectangle construction (see [`Engine::rectangle_state`]) and
    /// thins it with prunes, one pass per step, until a pass removes nothing.
    fn use_rectangles(&mut self, instance: &Instance) -> bool {
        let Some(c) = self.rectangle_state(instance) else {
            return false;
        };
        self.cdt = c;
        self.prune_all = true;
        self.changed.clear();
        self.follow.clear();
        self.record_best();
        self.thin = true;
        true
    }

    /// Starts a new construction attempt from the initial CDT with the next strategy.
    fn restart(&mut self) {
        self.attempt += 1;
        self.cdt = self.initial.clone();
        self.prune_all = true;
        self.threat.clear();
        self.follow.clear();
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
        // On large inputs the walk starts at the repaired corner: the new point is near it,
        // and a walk from the last insertion crossed the state. (Small inputs keep the old
        // start: a point on an edge may then be split from the other side, which changes
        // the search path under cocircular ties.)
        let hint = if self.n > LARGE_INPUT {
            self.cdt.vertex_triangle(target_vertex).unwrap_or(u32::MAX)
        } else {
            u32::MAX
        };
        match self.cdt.insert_from(p, hint) {
            Ok(v) => {
                self.changed.push(v);
                if self.n > LARGE_INPUT {
                    self.follow = self
                        .cdt
                        .vertex_triangles(v)
                        .into_iter()
                        .filter(|&t| self.cdt.in_region(t) && self.cdt.obtuse_corner(t).is_some())
                        .collect();
                }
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

    /// A one-line description of the current state (for debugging tools; see
    /// [`Engine::obtuse_listing`] for the obtuse triangles).
    pub fn debug_state(&self) -> String {
        let bits = self
            .cdt
            .steiner_vertices()
            .iter()
            .map(|&v| self.cdt.point(v).bit_size())
            .max()
            .unwrap_or(0);
        format!(
            "phase={:?} steps={} steiner={} obtuse={} cost={:.1} maxbits={} attempt={}",
            self.phase,
            self.steps,
            self.cdt.steiner_count(),
            self.cdt.obtuse_count(),
            cost_of(&self.cdt),
            bits,
            self.attempt,
        )
    }

    /// One line per obtuse region triangle: id, obtuse corner, whether it is superseded,
    /// which edges are constrained, and its corners in floats (for debugging tools).
    pub fn obtuse_listing(&self) -> String {
        let mut out = String::new();
        for t in self.cdt.obtuse_triangles() {
            let tri = self.cdt.triangle(t);
            let k = self.cdt.obtuse_corner(t).unwrap_or(0);
            out.push_str(&format!(
                "tri {t} corner {k} sup={} constrained={:?}: {:?}\n",
                superseded(&self.cdt, t),
                (0..3u8)
                    .map(|i| self.cdt.is_constrained(t, i))
                    .collect::<Vec<_>>(),
                tri.map(|v| self.cdt.point(v).to_f64())
            ));
        }
        out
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

impl Seeded for Engine {
    type Rng = Pcg64;

    fn rng(&mut self) -> &mut Pcg64 {
        &mut self.rng
    }
}
