//! Non-obtuse triangulation search for CG:SHOP 2025 instances.
//!
//! This crate root is the facade: a [`Session`] (one seeded search, driven step by step),
//! [`portfolio`] (several sessions exchanging solutions by value, so web workers can do the
//! same), [`crossover`] (two solutions combined by swapping the Steiner points inside a
//! disk), [`RunMeta`] (what a solution's `meta` records) and the error types. Parts below
//! that, for tools and tests, are re-exported from [`internals`].
//!
//! A session holds an exact CDT (`nonobtuse-cdt`) as its search state and works in two
//! phases:
//! - **construct** (Phase A, `engine`): greedy insertion of Steiner points (altitude drops
//!   onto constrained segments, polygon-centre points, simple points on segments, grid points
//!   on axis-parallel inputs, circumcentre/centroid fallbacks), each chosen by exact trial
//!   insertion under the cost `S + 2·B_ns + 1.1·B` plus needle, crowding and bit charges,
//!   until no triangle is obtuse; prunes, kicks, LEPP refinement, resets and restarts (each
//!   with the next `Strategy`) when it stalls;
//! - **improve** (Phase B, `moves`): remove one point, merge two into one, replace three by
//!   two, cluster destroy-and-repair and relocations, each accepted only when the result is
//!   still non-obtuse with fewer (plateau moves: as many) points; coordinate polish
//!   (`polish`) between rounds.
//!
//! Around the engine, a session on at most 20 points runs the small-instance schedule
//! (`exhaustive::SmallDriver`: short restarts, position annealing), and every session on
//! at most 100 points the disk rebuilds (`rebuild`: destroy and repair with a whole engine
//! once the engine's own moves stall).
//!
//! Modules by concept: `candidates` (where a point might go), `snap` (simple rationals),
//! `screen` (float pre-tests), `geom` (exact constructions), `cost` (the move cost),
//! `warm_start` (solution ↔ CDT), `meta`, `rng`. [`Session::history`] is the anytime curve
//! (best count against steps and time).
//!
//! Work is counted in deterministic *steps*; a seed plus a step budget reproduces a run.
//! Time enters only through the [`Clock`] trait (no `std::time` inside, so it runs on wasm).
//!
//! ```no_run
//! # fn demo(instance: &nonobtuse_model::Instance) {
//! use nonobtuse_solver::{Session, SolverOptions};
//! let mut s = Session::new(instance, SolverOptions::default()).unwrap();
//! while !s.step_units(100).done {}
//! let solution = s.best_solution().unwrap();
//! # }
//! ```

#![deny(rustdoc::broken_intra_doc_links)]

mod candidates;
mod cost;
pub mod crossover;
mod engine;
mod error;
pub mod exhaustive;
mod geom;
mod meta;
mod moves;
mod ortho;
mod polish;
pub mod portfolio;
mod rebuild;
mod rect;
mod rng;
mod screen;
mod snap;
mod strategy;
mod warm_start;

use nonobtuse_model::{Instance, Solution};
use serde::Serialize;

use engine::Engine;
pub use error::{SolverError, WarmStartError};
pub use meta::{PortfolioMeta, RunMeta};

/// Solver parts below the [`Session`] API, for tools, benchmarks and tests: the engine, the
/// Phase B improver, the polish and the solution ↔ CDT conversions. Not a stable API.
pub mod internals {
    pub use crate::engine::Engine;
    pub use crate::moves::{ImproveStats, Improver, MoveKind, MoveOutcome};
    pub use crate::ortho::is_axis_parallel;
    pub use crate::polish::polish;
    pub use crate::warm_start::{cdt_from_solution, solution_from_cdt};
}

/// Name and version written into every solution's `meta.solver`.
pub const SOLVER_VERSION: &str = concat!("nonobtuse ", env!("CARGO_PKG_VERSION"));

/// Options of a solver session.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverOptions {
    /// Seed of the session's random number generator.
    pub seed: u64,
    /// Total time budget in milliseconds (measured by the caller's [`Clock`] in [`Session::step`]).
    pub time_limit_ms: f64,
    /// Optional cap on the number of steps (deterministic budget).
    pub max_steps: Option<u64>,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            seed: 0,
            time_limit_ms: 10_000.0,
            max_steps: None,
        }
    }
}

/// A source of wall-clock time in milliseconds (native: `Instant`; wasm: `performance.now()`).
pub trait Clock {
    /// Milliseconds since an arbitrary fixed origin.
    fn now_ms(&self) -> f64;
}

/// The phase a session is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Phase A: inserting points until nothing is obtuse.
    Construct,
    /// Phase B: removing points while staying non-obtuse.
    Improve,
    /// Finished (budget used up, stopped, or nothing left to try).
    Done,
}

/// A summary of a session's state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Progress {
    /// Current phase.
    pub phase: Phase,
    /// Steiner points in the current state.
    pub steiner: usize,
    /// Obtuse triangles in the current state.
    pub obtuse: usize,
    /// Steiner count of the best non-obtuse solution so far.
    pub best_steiner: Option<usize>,
    /// Time spent in [`Session::step`] calls so far.
    pub elapsed_ms: f64,
    /// Steps done so far.
    pub steps: u64,
    /// Elapsed time when the first non-obtuse state was reached.
    pub first_feasible_ms: Option<f64>,
    /// No more work will be done.
    pub done: bool,
}

/// One point of a session's anytime curve: recorded whenever the best non-obtuse Steiner
/// count improves (see [`Session::history`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryPoint {
    /// Time spent in [`Session::step`] calls when the improvement was found (0 when only
    /// [`Session::step_units`] drives the session).
    pub elapsed_ms: f64,
    /// Steps done when the improvement was found.
    pub steps: u64,
    /// The new best Steiner count.
    pub best_steiner: usize,
}

/// The current triangulation in a drawing-friendly form.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Snapshot {
    /// `x0, y0, x1, y1, …` for vertex ids `0..=max id` (dead ids are NaN).
    pub positions: Vec<f64>,
    /// Region triangles, three vertex ids each (CCW).
    pub triangles: Vec<u32>,
    /// Per triangle: 0 if not obtuse, else the obtuse corner + 1.
    pub obtuse: Vec<u8>,
    /// Constrained (boundary/constraint) edges as vertex id pairs.
    pub constrained_edges: Vec<u32>,
    /// Input vertices are ids `0..num_input`.
    pub num_input: u32,
    /// Vertices touched by the last step.
    pub changed: Vec<u32>,
}

fn validate(instance: &Instance) -> Result<(), SolverError> {
    nonobtuse_model::validate_instance(instance).map_err(|errors| SolverError::InvalidInstance {
        uid: instance.uid.clone(),
        errors,
    })
}

/// A solver run on one instance, driven step by step.
pub struct Session {
    engine: Engine,
    options: SolverOptions,
    elapsed_ms: f64,
    first_feasible_ms: Option<f64>,
    stopped: bool,
    history: Vec<HistoryPoint>,
    /// Steiner count of the solution a warm start began from.
    warm_start: Option<usize>,
    /// The small-instance schedule (see [`exhaustive::SMALL_SESSION_MAX_POINTS`]).
    small: Option<exhaustive::SmallDriver>,
    /// The disk rebuilds of instances of at most 100 points (see [`rebuild`]).
    rebuild: Option<rebuild::RebuildLane>,
}

impl Session {
    /// Starts a session: validates the instance and builds the initial CDT.
    pub fn new(instance: &Instance, options: SolverOptions) -> Result<Session, SolverError> {
        validate(instance)?;
        let engine =
            Engine::new(instance, options.seed).map_err(|source| SolverError::Triangulation {
                uid: instance.uid.clone(),
                source,
            })?;
        Ok(Session::with_engine(instance, engine, options, None))
    }

    /// Starts a session from an existing solution of `instance` (ours or anyone's): the
    /// search improves it, or first repairs it if it has obtuse triangles. Errors say what
    /// is wrong with the solution and where.
    pub fn from_solution(
        instance: &Instance,
        solution: &Solution,
        options: SolverOptions,
    ) -> Result<Session, SolverError> {
        validate(instance)?;
        let engine = Engine::from_solution(instance, options.seed, solution)?;
        Ok(Session::with_engine(
            instance,
            engine,
            options,
            Some(solution.steiner.len()),
        ))
    }

    /// A session around `engine`: small instances get the small-instance schedule, and all
    /// of at most 100 points the disk rebuilds.
    fn with_engine(
        instance: &Instance,
        engine: Engine,
        options: SolverOptions,
        warm_start: Option<usize>,
    ) -> Session {
        let small = exhaustive::SmallDriver::for_instance(instance, options.seed);
        let rebuild = rebuild::RebuildLane::for_instance(instance, options.seed);
        let mut s = Session {
            engine,
            options,
            elapsed_ms: 0.0,
            first_feasible_ms: None,
            stopped: false,
            history: Vec::new(),
            warm_start,
            small,
            rebuild,
        };
        if s.engine.obtuse() == 0 {
            s.first_feasible_ms = Some(0.0);
        }
        s.record_history();
        s
    }

    /// Appends a history point if the best non-obtuse count improved.
    fn record_history(&mut self) {
        if let Some(best) = self.best_feasible_steiner()
            && self.history.last().is_none_or(|h| best < h.best_steiner)
        {
            self.history.push(HistoryPoint {
                elapsed_ms: self.elapsed_ms,
                steps: self.steps(),
                best_steiner: best,
            });
        }
    }

    /// The anytime curve: one point each time the best non-obtuse Steiner count improved
    /// (the first point is the first non-obtuse state, at step 0 for a non-obtuse warm
    /// start), in order. Steps are deterministic; times are the caller's clock.
    pub fn history(&self) -> &[HistoryPoint] {
        &self.history
    }

    /// The options the session was started with.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// Steps done (over all engines: the main one, the small-instance schedule's and the
    /// rebuilds').
    fn steps(&self) -> u64 {
        self.engine.steps()
            + self.small.as_ref().map_or(0, |d| d.steps())
            + self.rebuild.as_ref().map_or(0, |r| r.steps())
    }

    /// The best non-obtuse count: the engine's, the small-instance schedule's or the
    /// rebuild lane's.
    fn best_feasible_steiner(&self) -> Option<usize> {
        self.engine
            .best_feasible_steiner()
            .into_iter()
            .chain(self.small.as_ref().and_then(|d| d.best_steiner()))
            .chain(self.rebuild.as_ref().and_then(|r| r.best()).map(|b| b.0))
            .min()
    }

    fn budget_left(&self) -> bool {
        !self.stopped
            && self.options.max_steps.is_none_or(|m| self.steps() < m)
            // The small-instance schedule restarts and anneals on after the main engine
            // finished; nothing beats 0 points.
            && match (&self.small, &self.rebuild) {
                (Some(d), _) => self.best_feasible_steiner() != Some(0) && !d.exhausted(&self.engine),
                // Rebuilds go on after the engine finished while a disk can hold 3 points.
                (None, Some(_)) => {
                    !self.engine.finished() || self.best_feasible_steiner().is_some_and(|b| b >= 3)
                }
                (None, None) => !self.engine.finished(),
            }
    }

    /// One unit of work: the small-instance search's on small instances, else the engine's
    /// or a disk rebuild's.
    fn advance(&mut self) {
        let total = self.steps();
        let left = self
            .options
            .max_steps
            .map_or(u64::MAX, |m| m.saturating_sub(total));
        if let Some(d) = self.small.as_mut() {
            // The small-instance schedule gives the rebuilds the main engine's turns.
            d.step(&mut self.engine, self.rebuild.as_mut(), total, left);
        } else if let Some(r) = self.rebuild.as_mut()
            && r.due(&self.engine, total)
        {
            r.step(&mut self.engine, left);
        } else {
            self.engine.step();
        }
    }

    fn one_step(&mut self) {
        self.advance();
        if self.first_feasible_ms.is_none() && self.engine.obtuse() == 0 {
            self.first_feasible_ms = Some(self.elapsed_ms);
        }
        self.record_history();
    }

    /// Does up to `n` deterministic steps of work.
    pub fn step_units(&mut self, n: u64) -> Progress {
        for _ in 0..n {
            if !self.budget_left() {
                break;
            }
            self.one_step();
        }
        self.progress()
    }

    /// Works until `slice_ms` (by `clock`) is used up, the time limit is reached, or the
    /// session is done.
    pub fn step(&mut self, clock: &dyn Clock, slice_ms: f64) -> Progress {
        let start = clock.now_ms();
        let base = self.elapsed_ms;
        while self.budget_left() && self.elapsed_ms < self.options.time_limit_ms {
            // Time is recorded before the step so that first_feasible_ms includes it.
            self.advance();
            self.elapsed_ms = base + (clock.now_ms() - start);
            if self.first_feasible_ms.is_none() && self.engine.obtuse() == 0 {
                self.first_feasible_ms = Some(self.elapsed_ms);
            }
            self.record_history();
            if clock.now_ms() - start >= slice_ms {
                break;
            }
        }
        self.elapsed_ms = base + (clock.now_ms() - start);
        // A clock that jumped to +∞ (the CLI's answer to a signal) makes the elapsed time NaN
        // (∞ − ∞): that stops the session too, instead of leaving it neither running nor done.
        if self.elapsed_ms.is_nan() || self.elapsed_ms >= self.options.time_limit_ms {
            self.stopped = true;
        }
        self.progress()
    }

    /// The current progress.
    pub fn progress(&self) -> Progress {
        let done = !self.budget_left();
        Progress {
            phase: if done {
                Phase::Done
            } else {
                self.engine.phase()
            },
            steiner: self.engine.steiner(),
            obtuse: self.engine.obtuse(),
            best_steiner: self.best_feasible_steiner(),
            elapsed_ms: self.elapsed_ms,
            steps: self.steps(),
            first_feasible_ms: self.first_feasible_ms,
            done,
        }
    }

    /// A one-line description of the current state (for debugging tools).
    #[doc(hidden)]
    pub fn debug_state(&self) -> String {
        self.engine.debug_state()
    }

    /// The obtuse triangles, one line each (for debugging tools).
    #[doc(hidden)]
    pub fn debug_obtuse(&self) -> String {
        self.engine.obtuse_listing()
    }

    /// The current triangulation for drawing.
    pub fn snapshot(&self) -> Snapshot {
        self.engine.snapshot()
    }

    /// Continues a small-instance session (see [`exhaustive::SMALL_SESSION_MAX_POINTS`])
    /// from `start`, a better solution found elsewhere: its main engine restarts from
    /// `start` with `seed` and the rest of its schedule goes on (short restarts with the
    /// session's own seeds, annealing). False, and nothing changes, on larger instances
    /// (start a new session there), on a stopped session, or if `start` does not fit the
    /// instance.
    pub fn adopt(&mut self, start: &Solution, seed: u64) -> bool {
        let Some(d) = self.small.as_mut().filter(|_| !self.stopped) else {
            return false;
        };
        let adopted = d.adopt(&mut self.engine, start, seed);
        if adopted {
            self.record_history();
        }
        adopted
    }

    /// Stops the session: later steps do nothing.
    pub fn stop(&mut self) {
        self.stopped = true;
    }

    /// The best solution so far: the non-obtuse one with the fewest Steiner points, or the
    /// state with the fewest obtuse triangles if none is non-obtuse yet.
    pub fn best_solution(&self) -> Option<Solution> {
        // The best held beside the main engine: the schedule's or the rebuild lane's.
        let beside = self
            .small
            .as_ref()
            .and_then(|d| Some((d.best_steiner()?, d.best_solution()?)))
            .into_iter()
            .chain(
                self.rebuild
                    .as_ref()
                    .and_then(|r| r.best())
                    .map(|(k, s)| (*k, s)),
            )
            .min_by_key(|b| b.0);
        let mut sol = match (beside, self.engine.best_feasible_steiner()) {
            (Some((k, s)), e) if e.is_none_or(|e| k < e) => s.clone(),
            _ => self.engine.best_solution()?,
        };
        self.run_meta().write_to(&mut sol);
        Some(sol)
    }

    /// What [`Session::best_solution`] writes into `meta`: solver, seed, budget, steps done
    /// and the warm start's size (`jobs` is left to the driver).
    pub fn run_meta(&self) -> RunMeta {
        let mut m = RunMeta::new(self.options.seed);
        m.time_limit_ms = Some(self.options.time_limit_ms);
        m.max_steps = self.options.max_steps;
        m.steps = self.steps();
        m.warm_start_steiner = self.warm_start;
        m
    }
}
