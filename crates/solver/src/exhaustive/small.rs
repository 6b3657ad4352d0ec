//! Small instances end to end: [`solve_small`] (restarts, cluster walks, an optional
//! complete search, for tools) and the [`SmallDriver`] that every `Session` on a small
//! instance runs (the main engine, short restarts and position annealing).

use super::*;
use crate::rebuild::RebuildLane;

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
        search = search.with_global(&input_cdt(instance)?);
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
        let mut cdt = input_cdt(instance)?;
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

/// Instances with at most this many input points get the small-instance schedule inside
/// every [`Session`] (see [`SmallDriver`]). The challenge's next size up (40 points) has
/// states several times larger, where one long engine run makes better use of the time.
pub const SMALL_SESSION_MAX_POINTS: usize = 20;
/// Driver steps (all engine steps) before the other lanes start: the engine's first
/// non-obtuse states and its quick improvements come in its first few hundred steps.
const ENGINE_ALONE: u64 = 500;
/// Point insertions per annealing chunk: a chunk is `ANNEAL_CHUNK_INSERTS / (target + 1)`
/// iterations (an iteration inserts about `target` points), about as long as an engine step.
const ANNEAL_CHUNK_INSERTS: u64 = 100;
/// Steps of each short restart from scratch (see [`SmallDriver::restart_step`]). Over 32
/// seeds of the engine alone on the small challenge instances above the best known, 3,000
/// steps reached it as often as 1,000 on some and three times as often on others; in the
/// session, 2,000 and 3,000 gave the same results within noise (README).
const RESTART_STEPS: u64 = 2000;
/// Multiplier of the restart index in a restart's seed (an odd 64-bit constant).
const RESTART_SEED_MIX: u64 = 0xa076_1d64_78bd_642f;

/// What one driver step does after [`ENGINE_ALONE`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lane {
    /// A step of the main engine (the long run).
    Engine,
    /// A step of the current short restart.
    Restart,
    /// A chunk of position annealing.
    Anneal,
}

/// The lanes in turn, one per driver step: half the time to the main engine, a quarter
/// each to short restarts and to annealing. Measured at 5 CPU s on 14 small challenge
/// instances × 8 seeds (`bench/small-near-set.txt`, README "short restarts"): restarts in
/// place of half the annealing raised the runs at the best known from 22 to 36 of 112;
/// taking the time from the main engine instead cost the instances that need one long run.
const LANES: [Lane; 4] = [Lane::Restart, Lane::Engine, Lane::Anneal, Lane::Engine];

/// The small-instance schedule inside a [`Session`], on instances of at most
/// [`SMALL_SESSION_MAX_POINTS`] points. The main engine runs alone for [`ENGINE_ALONE`]
/// steps, then shares the steps by [`LANES`] with:
/// - short restarts from scratch with their own seeds ([`SmallDriver::restart_step`]): on
///   small instances the engine settles early in a seed-dependent basin, and a restart that
///   ends below the best takes over as the main engine;
/// - position annealing for one point fewer than the best ([`Anneal`]): a state it finds
///   becomes the best and the main engine restarts from it.
///
/// The best non-obtuse state over all of them is kept, so the session is anytime; the
/// schedule depends only on the seed and the steps done (never on the budget), so a
/// longer budget extends the same run.
pub(crate) struct SmallDriver {
    instance: Instance,
    seed: u64,
    /// Main engines started from annealing finds (their seeds' index).
    round: u64,
    best: Option<(usize, Solution)>,
    /// Steps of the driver's own (annealing chunks, and steps counted so a step budget
    /// runs out).
    steps: u64,
    /// Steps of the engines retired by restarts and takeovers.
    retired: u64,
    anneal: Anneal,
    /// Driver steps so far (the schedule's clock).
    tick: u64,
    /// The current short restart.
    fresh: Option<Engine>,
    /// Short restarts started so far (their seeds' index).
    fresh_runs: u64,
    /// The main engine's turns a disk rebuild has used up.
    rebuild_turns: u64,
}

impl SmallDriver {
    /// A driver for `instance` when it is small enough, else `None`.
    pub(crate) fn for_instance(instance: &Instance, seed: u64) -> Option<SmallDriver> {
        if instance.points.len() > SMALL_SESSION_MAX_POINTS {
            return None;
        }
        let anneal = Anneal::new(
            input_cdt(instance).ok()?,
            instance.points.clone(),
            seed ^ 0x5851_f42d_4c95_7f2d,
        );
        Some(SmallDriver {
            instance: instance.clone(),
            seed,
            round: 0,
            best: None,
            steps: 0,
            retired: 0,
            anneal,
            tick: 0,
            fresh: None,
            fresh_runs: 0,
            rebuild_turns: 0,
        })
    }

    /// Steps done outside the current main engine.
    pub(crate) fn steps(&self) -> u64 {
        self.steps + self.retired + self.fresh.as_ref().map_or(0, Engine::steps)
    }

    /// Steiner count of the best non-obtuse state the driver holds.
    pub(crate) fn best_steiner(&self) -> Option<usize> {
        self.best.as_ref().map(|b| b.0)
    }

    /// The best non-obtuse solution the driver holds (without solver meta).
    pub(crate) fn best_solution(&self) -> Option<&Solution> {
        self.best.as_ref().map(|b| &b.1)
    }

    fn offer(&mut self, k: usize, solution: Solution) {
        if self.best.as_ref().is_none_or(|b| k < b.0) {
            self.best = Some((k, solution));
        }
    }

    /// One driver step: the lane of this tick (see [`LANES`]). Before [`ENGINE_ALONE`]
    /// steps, and while nothing is non-obtuse, the main engine steps. A lane with nothing
    /// to do passes its step on: annealing needs a best of at least two points, and a
    /// finished main engine leaves its steps to the restarts.
    ///
    /// The session's disk rebuilds (`rebuild`, `left`: the step budget left) take the main
    /// engine's turns, and only those: they open when the main engine stalls, and the
    /// restarts and the annealing keep their share of the steps. A rebuild of k steps uses
    /// up the engine's next k turns.
    pub(crate) fn step(
        &mut self,
        engine: &mut Engine,
        rebuild: Option<&mut RebuildLane>,
        total: u64,
        left: u64,
    ) {
        self.tick += 1;
        let best = self.best_count(engine);
        match self.lane(best, engine.finished()) {
            Lane::Engine if self.rebuild_turns > 0 => self.rebuild_turns -= 1,
            Lane::Engine
                if let Some(r) = rebuild
                    && r.due(engine, total) =>
            {
                self.rebuild_turns = r.step(engine, left) - 1;
            }
            Lane::Engine => {
                if engine.finished() {
                    // Count the step so a step budget runs out (see `exhausted`).
                    self.steps += 1;
                }
                engine.step();
            }
            Lane::Restart => self.restart_step(engine),
            Lane::Anneal => self.anneal_step(engine, best.unwrap_or(1) - 1),
        }
    }

    /// The lane of this tick, given the best count and whether the main engine finished.
    fn lane(&self, best: Option<usize>, engine_finished: bool) -> Lane {
        let lane = match best {
            Some(_) if self.tick > ENGINE_ALONE => {
                LANES[((self.tick - ENGINE_ALONE) % LANES.len() as u64) as usize]
            }
            _ => Lane::Engine,
        };
        match lane {
            Lane::Anneal if best.is_some_and(|b| b > 1) => Lane::Anneal,
            Lane::Restart => Lane::Restart,
            _ if engine_finished && best.is_some_and(|b| b > 0) => Lane::Restart,
            _ => Lane::Engine,
        }
    }

    /// A chunk of annealing for `target` points. A state it finds becomes the best and the
    /// main engine restarts from it.
    fn anneal_step(&mut self, engine: &mut Engine, target: usize) {
        self.steps += 1;
        if self.anneal.target() != target {
            let sol = match &self.best {
                Some((k, s)) if *k == target + 1 => Some(s.clone()),
                _ => engine.best_solution(),
            };
            let Some(start) = sol.and_then(|s| cdt_from_solution(&self.instance, &s).ok()) else {
                return;
            };
            self.anneal.set_target(target, &start);
        }
        let chunk = (ANNEAL_CHUNK_INSERTS / (target as u64 + 1)).max(1);
        let Some(found) = self.anneal.run(chunk) else {
            return;
        };
        if found.obtuse_count() == 0 {
            self.offer(
                found.steiner_count(),
                solution_from_cdt(&found, &self.instance.uid),
            );
        }
        self.round += 1;
        let seed = self
            .seed
            .wrapping_add(self.round.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        if let Ok(e) = Engine::from_cdt(&self.instance, seed, found) {
            self.retired += engine.steps();
            *engine = e;
        }
    }

    /// One step of the current short restart: a fresh engine from the input with its own
    /// seed, run for [`RESTART_STEPS`] steps. On small instances the engine settles early
    /// in a seed-dependent basin that more steps rarely leave, so many short runs reach
    /// counts one long run does not. A restart that ends below the best count takes over
    /// as the main engine (and so becomes the annealing's start); else it is dropped.
    fn restart_step(&mut self, engine: &mut Engine) {
        let fresh = match self.fresh.as_mut() {
            Some(f) => f,
            None => {
                self.fresh_runs += 1;
                let seed = self.seed ^ self.fresh_runs.wrapping_mul(RESTART_SEED_MIX);
                let Ok(e) = Engine::new(&self.instance, seed) else {
                    self.steps += 1;
                    return;
                };
                self.fresh.insert(e)
            }
        };
        fresh.step();
        if fresh.steps() < RESTART_STEPS && !fresh.finished() {
            return;
        }
        let Some(fresh) = self.fresh.take() else {
            return;
        };
        let better = fresh
            .best_feasible_steiner()
            .is_some_and(|k| self.best_count(engine).is_none_or(|b| k < b));
        if better {
            self.retired += engine.steps();
            *engine = fresh;
        } else {
            self.retired += fresh.steps();
        }
    }

    /// Continues from `start`, a better solution found elsewhere (another portfolio
    /// member's): it becomes the main engine's start, with `seed`, while the schedule
    /// (its tick, the short restart in progress, the annealing) goes on. False, and nothing
    /// changes, if `start` does not fit the instance.
    pub(crate) fn adopt(&mut self, engine: &mut Engine, start: &Solution, seed: u64) -> bool {
        let Ok(e) = Engine::from_solution(&self.instance, seed, start) else {
            return false;
        };
        self.retired += engine.steps();
        *engine = e;
        true
    }

    /// Nothing is left to do: the main engine finished and nothing can beat the best (no
    /// non-obtuse state at all, or one with at most one point).
    pub(crate) fn exhausted(&self, engine: &Engine) -> bool {
        engine.finished() && self.best_count(engine).is_none_or(|b| b <= 1)
    }

    /// The best non-obtuse count of the main engine and the driver.
    fn best_count(&self, engine: &Engine) -> Option<usize> {
        engine
            .best_feasible_steiner()
            .into_iter()
            .chain(self.best_steiner())
            .min()
    }
}

/// The CDT of the input alone (no Steiner points), the start of the complete search and the
/// base of the global candidates.
fn input_cdt(instance: &Instance) -> Result<Cdt, SolverError> {
    crate::warm_start::input_cdt(instance).map_err(|source| SolverError::Triangulation {
        uid: instance.uid.clone(),
        source,
    })
}
