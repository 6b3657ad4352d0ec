//! Small instances end to end: [`solve_small`] (restarts, cluster walks, an optional
//! complete search) and the [`SmallDriver`] that runs the same inside a `Session`.

use super::*;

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

/// Instances with at most this many input points get the systematic search inside every
/// [`Session`] (see [`SmallDriver`]). At 20 points a cluster re-solve of a few hundred
/// states takes a fraction of a second; the challenge's next size up (40) has states
/// several times larger, where the normal improver's cheaper moves make better use of time.
pub const SMALL_MAX_POINTS: usize = 30;

/// Sessions run the small-instance search: off by measurement, in all three forms.
/// - Cluster walks with a fresh engine seed after each walk: at `--steps 6000` (seed 0, about
///   2-4 CPU s) on the 11 challenge instances with n <= 20 above the best known and 12 unseen
///   generated ones (10-20 points), it matched the plain engine on 22 and lost a point on one
///   (`simple-polygon-exterior_20_92dcd467`, 21 vs 20).
/// - Cluster walks with the engine continued between walks ([`CONTINUE_ENGINE`]): at
///   `solve --steps 20000 --seed 0` (about 5 CPU s each) on the 50 challenge instances with
///   n <= 20, 575 points against the plain engine's 576 (10 above the best known against 11),
///   at the same CPU time: within run-to-run noise.
/// - Seed-halving restarts ([`HALVING`]): at `--steps 20000`, seeds 0 and 1, on the same 50:
///   575 and 575 against 576 and 575 (12 above the best known against 11 on both seeds); it
///   reaches the best known on some instances the single run misses
///   (`simple-polygon-exterior-20_20_0f96fb2c` 18 vs 20, `point-set_20_0c4009d9` 21 vs 22) and
///   loses on others that need one long run (`simple-polygon-exterior_10_74050e4d` 8 vs 7);
///   at `bench --time 5` on a loaded machine (fewer steps) 593 against 589.
const SMALL_IN_SESSION: bool = false;

/// Instances with at most this many input points get position annealing inside every
/// [`Session`] (see [`Anneal`]), whatever [`SMALL_IN_SESSION`] says.
pub const ANNEAL_MAX_POINTS: usize = 20;
/// Driver steps (all engine steps) before annealing starts: the engine's first non-obtuse
/// states and its quick improvements come in its first few hundred steps.
const ANNEAL_AFTER: u64 = 500;
/// Point insertions per annealing chunk: a chunk is `ANNEAL_CHUNK_INSERTS / (target + 1)`
/// iterations (an iteration inserts about `target` points), about as long as an engine step.
const ANNEAL_CHUNK_INSERTS: u64 = 100;
/// Annealing chunks per engine step once annealing runs: one, so the two share the time
/// about equally. Two chunks of 64 iterations (nine tenths of the time to annealing) lost a
/// point on `simple-polygon-exterior_10_c5616894`, where the engine alone needs 20,000-40,000
/// steps (5-9 s) to reach the best known.
const ANNEAL_SHARE: u64 = 1;

/// With [`SMALL_IN_SESSION`], sessions on small instances restart with diverse seeds by
/// successive halving ([`Halving`]) instead of the cluster walks.
const HALVING: bool = true;
/// The cluster-walk driver keeps its engine running between walks instead of restarting
/// it with a new seed.
const CONTINUE_ENGINE: bool = true;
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

/// The small-instance search wired into a [`Session`]. On instances of at most
/// [`ANNEAL_MAX_POINTS`] points: the engine interleaved with position annealing (see
/// [`SmallDriver::anneal_step`]). With [`SMALL_IN_SESSION`] on larger small instances:
/// rounds of the normal solver ([`ENGINE_ROUND_STEPS`] steps, a fresh seed each round after
/// the first), each round's best handed to a cluster [`Walk`], one cluster per session
/// step. The best non-obtuse state over all rounds, walks and annealing is kept, so the
/// session is anytime; the schedule depends only on the seed and the steps done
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
    /// Engine step at which the current round ends (the engine continues between walks).
    round_end: u64,
    /// Steiner hash of the last state handed to a walk (the same state is not walked twice).
    walked: Option<u64>,
    /// Restarts with diverse seeds by successive halving (with [`HALVING`], instead of the
    /// cluster walks).
    halving: Option<Halving>,
    /// Position annealing for one point fewer than the best (instances of at most
    /// [`ANNEAL_MAX_POINTS`] points), interleaved with the engine.
    anneal: Option<Anneal>,
    /// Driver steps so far (the annealing schedule's clock).
    tick: u64,
}

impl SmallDriver {
    /// A driver for `instance` when it is small enough, else `None`.
    pub(crate) fn for_instance(instance: &Instance, seed: u64) -> Option<SmallDriver> {
        let n = instance.points.len();
        let anneal = n <= ANNEAL_MAX_POINTS;
        if !anneal && (!SMALL_IN_SESSION || n > SMALL_MAX_POINTS) {
            return None;
        }
        let anneal = match anneal {
            true => Some(Anneal::new(
                input_cdt(instance).ok()?,
                instance.points.clone(),
                seed ^ 0x5851_f42d_4c95_7f2d,
            )),
            false => None,
        };
        let mut search = Search::new(u64::MAX);
        if DRIVER_GLOBAL {
            search = search.with_global(&input_cdt(instance).ok()?);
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
            round_end: ENGINE_ROUND_STEPS,
            walked: None,
            halving: (anneal.is_none() && HALVING).then(|| Halving::new(seed)),
            anneal,
            tick: 0,
        })
    }

    /// Steps done outside the current engine.
    pub(crate) fn steps(&self) -> u64 {
        self.steps + self.retired + self.halving.as_ref().map_or(0, Halving::steps)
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

    /// One unit of work: an engine step, a hand-off of the engine's best to a new walk, or
    /// one cluster of the walk. With [`CONTINUE_ENGINE`] the engine keeps running between
    /// walks (a new round every [`ENGINE_ROUND_STEPS`] of its steps, walking its best only
    /// if that changed); otherwise it restarts with the next seed after each walk.
    pub(crate) fn step(&mut self, engine: &mut Engine) {
        if self.anneal.is_some() {
            self.anneal_step(engine);
            return;
        }
        if let Some(h) = &mut self.halving {
            match h.step(&self.instance, engine) {
                Some(e) => {
                    if let Some(k) = e.best_feasible_steiner()
                        && self.best.as_ref().is_none_or(|b| k < b.0)
                        && let Some(sol) = e.best_solution()
                    {
                        self.best = Some((k, sol));
                    }
                }
                // Every member finished: count a step so the session's budget runs out.
                None => self.steps += 1,
            }
            return;
        }
        if let Some((walk, cdt)) = &mut self.walk {
            self.steps += 1;
            let r = walk.step(&mut self.search, cdt);
            if r == WalkStep::Improved {
                let c = cdt.clone();
                self.offer(&c);
            }
            if r == WalkStep::Done {
                self.walk = None;
                self.end_round(engine);
            }
            return;
        }
        let feasible = engine.best_feasible_steiner().is_some();
        let round_over = engine.steps() >= self.round_end || engine.finished();
        // Without any non-obtuse state yet, the engine keeps going: a restart would lose it.
        if !round_over || (!feasible && self.best.is_none() && !engine.finished()) {
            engine.step();
            return;
        }
        self.steps += 1;
        let start = engine
            .best_solution()
            .filter(|_| feasible)
            .and_then(|sol| cdt_from_solution(&self.instance, &sol).ok())
            .filter(|c| self.walked != Some(c.steiner_hash()));
        match start {
            Some(cdt) => {
                self.offer(&cdt);
                self.walked = Some(cdt.steiner_hash());
                let walk = Walk::new(
                    &cdt,
                    DRIVER_MAX_CLUSTER,
                    DRIVER_CLUSTER_NODES,
                    DRIVER_PLATEAU_MOVES,
                );
                self.walk = Some((walk, cdt));
            }
            None => self.end_round(engine),
        }
    }

    /// One unit of the annealing schedule: engine steps only for the first [`ANNEAL_AFTER`]
    /// steps and while nothing is non-obtuse (or the best has one point), then one engine
    /// step per [`ANNEAL_SHARE`] chunks of annealing for one point fewer than the best
    /// (chunks of [`ANNEAL_CHUNK_INSERTS`] point insertions). A
    /// state the annealing finds becomes the best and the engine restarts from it.
    fn anneal_step(&mut self, engine: &mut Engine) {
        self.tick += 1;
        let best = self.best_count(engine);
        let engine_turn = self.tick <= ANNEAL_AFTER || self.tick.is_multiple_of(ANNEAL_SHARE + 1);
        let nothing_to_anneal = best.is_none_or(|b| b <= 1);
        if nothing_to_anneal || (engine_turn && !engine.finished()) {
            if engine.finished() {
                // Count the step so a step budget runs out (see `exhausted`).
                self.steps += 1;
            }
            engine.step();
            return;
        }
        self.steps += 1;
        let target = best.unwrap_or(1) - 1;
        let Some(anneal) = self.anneal.as_mut() else {
            return;
        };
        if anneal.target() != target {
            let sol = match &self.best {
                Some((k, s)) if Some(*k) == best => Some(s.clone()),
                _ => engine.best_solution(),
            };
            let Some(start) = sol.and_then(|s| cdt_from_solution(&self.instance, &s).ok()) else {
                return;
            };
            anneal.set_target(target, &start);
        }
        let chunk = (ANNEAL_CHUNK_INSERTS / (target as u64 + 1)).max(1);
        if let Some(found) = anneal.run(chunk) {
            self.offer(&found);
            self.round += 1;
            let seed = self
                .seed
                .wrapping_add(self.round.wrapping_mul(0x9e37_79b9_7f4a_7c15));
            if let Ok(e) = Engine::from_cdt(&self.instance, seed, found) {
                self.retired += engine.steps();
                *engine = e;
            }
        }
    }

    /// Nothing is left to do: with annealing, the engine finished and there is no target
    /// below the best (no non-obtuse state, or one with at most one point).
    pub(crate) fn exhausted(&self, engine: &Engine) -> bool {
        self.anneal.is_some() && engine.finished() && self.best_count(engine).is_none_or(|b| b <= 1)
    }

    /// The best non-obtuse count of the engine and the driver.
    fn best_count(&self, engine: &Engine) -> Option<usize> {
        engine
            .best_feasible_steiner()
            .into_iter()
            .chain(self.best_steiner())
            .min()
    }

    /// After a round: the next round of the same engine, or (if it finished, or without
    /// [`CONTINUE_ENGINE`]) a fresh engine with the next seed.
    fn end_round(&mut self, engine: &mut Engine) {
        if CONTINUE_ENGINE && !engine.finished() {
            self.round_end = engine.steps() + ENGINE_ROUND_STEPS;
        } else {
            self.restart(engine);
            self.round_end = ENGINE_ROUND_STEPS;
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

/// The CDT of the input alone (no Steiner points), the start of the complete search and the
/// base of the global candidates.
fn input_cdt(instance: &Instance) -> Result<Cdt, SolverError> {
    Cdt::new(
        instance.points.clone(),
        &instance.boundary,
        &instance.constraints,
    )
    .map_err(|source| SolverError::Triangulation {
        uid: instance.uid.clone(),
        source,
    })
}
