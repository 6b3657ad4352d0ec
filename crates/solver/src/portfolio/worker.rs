//! Owns one portfolio member, [`Worker`]: a seeded search that runs in rounds, reports its
//! best to the coordinator and acts on its [`Message`] (a disk crossover of the adopted
//! solution with its own best, then a warm restart with a derived seed). Natively the
//! [`Portfolio`](super::Portfolio) drives the workers on threads; in the browser each web
//! worker drives one through the wasm bindings.

use nonobtuse_cdt::Cdt;
use nonobtuse_model::{Instance, Solution};
use rand_core::SeedableRng;
use rand_pcg::Pcg64;

use super::{CROSSOVER_SHARE, Message, WorkerReport, restart_seed};
use crate::crossover::{CrossoverOptions, crossover_until};
use crate::warm_start::input_cdt;
use crate::{Clock, HistoryPoint, Session, SolverError, SolverOptions};

fn session_options(seed: u64) -> SolverOptions {
    SolverOptions {
        seed,
        time_limit_ms: f64::INFINITY,
        max_steps: None,
    }
}

/// One seeded search of a portfolio.
pub struct Worker {
    instance: Instance,
    seed: u64,
    session: Session,
    /// Steps of earlier sessions and of crossover repairs (plus one per restart).
    steps_before: u64,
    restarts: u64,
    crossovers: u64,
    rng: Pcg64,
    /// Best-count improvements in portfolio terms (elapsed from the portfolio's start,
    /// this worker's total steps).
    history: Vec<HistoryPoint>,
    /// Session history entries already translated into `history`.
    seen: usize,
    pending: Message,
    /// Try crossovers when adopting a better solution.
    crossover: bool,
    /// The worker's best non-obtuse solution (kept across restarts).
    best: Option<Solution>,
    /// The CDT of the input alone, which every crossover starts from (built at the first
    /// crossover, then reused).
    base: Option<Cdt>,
}

impl Worker {
    /// A worker with `seed`, from scratch or from a start solution (warm start).
    pub fn new(
        instance: &Instance,
        seed: u64,
        start: Option<&Solution>,
    ) -> Result<Worker, SolverError> {
        let session = match start {
            Some(s) => Session::from_solution(instance, s, session_options(seed))?,
            None => Session::new(instance, session_options(seed))?,
        };
        let mut w = Worker {
            instance: instance.clone(),
            seed,
            session,
            steps_before: 0,
            restarts: 0,
            crossovers: 0,
            rng: Pcg64::seed_from_u64(restart_seed(seed, u64::MAX)),
            history: Vec::new(),
            seen: 0,
            pending: Message::Continue,
            crossover: true,
            best: None,
            base: None,
        };
        w.absorb(0.0, 0.0);
        Ok(w)
    }

    /// Whether to try crossovers when adopting a better solution (default: yes).
    pub fn set_crossover(&mut self, on: bool) {
        self.crossover = on;
    }

    /// Steps done by this worker (all sessions and crossover repairs).
    pub fn steps(&self) -> u64 {
        self.steps_before + self.session.progress().steps
    }

    /// The current session (for its progress and snapshot, e.g. to draw it).
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The worker's seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Restarts (warm starts from exchanged solutions) so far.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// Accepted crossovers so far.
    pub fn crossovers(&self) -> u64 {
        self.crossovers
    }

    /// The worker's anytime curve (elapsed ms from the portfolio's start, its total steps).
    pub fn history(&self) -> &[HistoryPoint] {
        &self.history
    }

    /// Steiner count of the worker's best non-obtuse solution (kept across restarts).
    pub fn best_steiner(&self) -> Option<usize> {
        self.best.as_ref().map(|s| s.steiner.len())
    }

    /// Ends the current session (a later restart starts a new one).
    pub fn stop(&mut self) {
        self.session.stop();
    }

    /// Takes new session history entries into the worker's history and best. `now_ms` is
    /// the portfolio time at the end of the last call, `offset_ms` what to add to the
    /// session's own elapsed time (`None`-like 0 when the session is driven by steps).
    fn absorb(&mut self, now_ms: f64, offset_ms: f64) {
        let h = self.session.history();
        if h.len() > self.seen {
            let new: Vec<HistoryPoint> = h[self.seen..].to_vec();
            self.seen = h.len();
            for p in new {
                let elapsed = if offset_ms.is_nan() {
                    now_ms
                } else {
                    (offset_ms + p.elapsed_ms).min(now_ms)
                };
                if self.best_steiner().is_none_or(|b| p.best_steiner < b) {
                    self.history.push(HistoryPoint {
                        elapsed_ms: elapsed,
                        steps: self.steps_before + p.steps,
                        best_steiner: p.best_steiner,
                    });
                }
            }
            if let Some(c) = self.session.progress().best_steiner
                && self.best_steiner().is_none_or(|b| c < b)
            {
                self.best = self.session.best_solution();
            }
        }
    }

    /// The current session has nothing left to do.
    pub fn finished(&self) -> bool {
        self.session.progress().done
    }

    /// Runs until this worker has done `target` steps in total or its session is done.
    /// `clock` and `origin_ms` only timestamp the history.
    pub fn run_steps(&mut self, target: u64, clock: &dyn Clock, origin_ms: f64) {
        self.handle_pending(clock, origin_ms, f64::INFINITY, &|| false);
        while self.steps() < target && !self.finished() {
            let n = (target - self.steps()).min(16);
            self.session.step_units(n);
            self.absorb(clock.now_ms() - origin_ms, f64::NAN);
        }
        self.idle_to(target);
    }

    /// A finished worker idles for the rest of the round: its step count catches up with
    /// the round's target, so that step-budgeted runs end after a fixed number of rounds.
    fn idle_to(&mut self, target: u64) {
        if self.finished() && self.steps() < target {
            self.steps_before += target - self.steps();
        }
    }

    /// Runs until `clock` reaches `deadline_ms`, `max_steps` steps in total, or the session
    /// is done.
    pub fn run_until(
        &mut self,
        clock: &dyn Clock,
        origin_ms: f64,
        deadline_ms: f64,
        max_steps: Option<u64>,
    ) {
        self.run_round(clock, origin_ms, deadline_ms, max_steps, &|| false);
    }

    /// [`Worker::run_until`] that also ends as soon as `stop` returns true: it is asked
    /// before the queued message is acted on, before each crossover try and before every
    /// step, so a stop raised at any point costs at most one more step or crossover try.
    pub(super) fn run_round(
        &mut self,
        clock: &dyn Clock,
        origin_ms: f64,
        deadline_ms: f64,
        max_steps: Option<u64>,
        stop: &dyn Fn() -> bool,
    ) {
        if stop() {
            return;
        }
        let now = clock.now_ms();
        self.handle_pending(
            clock,
            origin_ms,
            now + (deadline_ms - now) * CROSSOVER_SHARE,
            stop,
        );
        loop {
            let now = clock.now_ms();
            if stop()
                || now >= deadline_ms
                || self.finished()
                || max_steps.is_some_and(|m| self.steps() >= m)
            {
                break;
            }
            let before = self.session.progress().elapsed_ms;
            let offset = now - origin_ms - before;
            if let Some(m) = max_steps {
                // Step-capped: small deterministic chunks, checking the clock in between and
                // the stop before each step.
                for _ in 0..(m - self.steps()).min(16) {
                    if stop() {
                        break;
                    }
                    self.session.step_units(1);
                }
            } else {
                self.session.step(clock, (deadline_ms - now).min(200.0));
            }
            let offset = if max_steps.is_some() {
                f64::NAN
            } else {
                offset
            };
            self.absorb(clock.now_ms() - origin_ms, offset);
        }
        if let Some(m) = max_steps {
            self.idle_to(m);
        }
    }

    /// What this worker tells the coordinator.
    pub fn report(&self) -> WorkerReport {
        WorkerReport {
            best_steiner: self.best_steiner(),
            best: self.best_solution(),
            finished: self.finished(),
        }
    }

    /// Queues a message from the coordinator; it is acted on at the start of the next run
    /// call (so crossovers run on the worker's own thread).
    pub fn receive(&mut self, message: Message) {
        self.pending = message;
    }

    /// Acts on the queued message now, crossovers stopping when `clock` reaches `stop_ms`:
    /// for drivers that run the worker in short slices (the browser), so that a crossover
    /// gets its own budget instead of a share of one slice.
    pub fn act(&mut self, clock: &dyn Clock, origin_ms: f64, stop_ms: f64) {
        self.handle_pending(clock, origin_ms, stop_ms, &|| false);
    }

    /// The worker's best non-obtuse solution so far (kept across restarts), else the
    /// current session's best (least obtuse) state.
    pub fn best_solution(&self) -> Option<Solution> {
        self.best.clone().or_else(|| self.session.best_solution())
    }

    fn restart_from(&mut self, start: &Solution) {
        self.restarts += 1;
        let seed = restart_seed(self.seed, self.restarts);
        // On small instances the session keeps its schedule around the adopted solution:
        // a new session would start its short restarts over, and a member that adopts
        // every round would never finish one.
        if self.session.adopt(start, seed) {
            self.steps_before += 1;
            return;
        }
        if let Ok(s) = Session::from_solution(&self.instance, start, session_options(seed)) {
            self.steps_before = self.steps() + 1;
            self.session = s;
            self.seen = 0;
        }
    }

    /// Acts on the last message. Crossovers stop when `clock` reaches `stop_ms` or `stop`
    /// returns true.
    fn handle_pending(
        &mut self,
        clock: &dyn Clock,
        origin_ms: f64,
        stop_ms: f64,
        stop: &dyn Fn() -> bool,
    ) {
        match std::mem::replace(&mut self.pending, Message::Continue) {
            Message::Continue => {}
            Message::Adopt(b) => {
                let mut start = b;
                if self.crossover && self.base.is_none() {
                    self.base = input_cdt(&self.instance).ok();
                }
                if self.crossover
                    && let Some(base) = &self.base
                {
                    let options = CrossoverOptions::default();
                    let own = self.best.clone().filter(|j| j.steiner != start.steiner);
                    let mut spent = 0;
                    for j in [own.as_ref(), None] {
                        let until = || stop() || clock.now_ms() >= stop_ms;
                        let out = crossover_until(
                            &self.instance,
                            Some(base),
                            &start,
                            j,
                            &mut self.rng,
                            &options,
                            &until,
                        );
                        spent += out.steps;
                        if let Some(s) = out.accepted {
                            self.crossovers += 1;
                            start = s;
                            break;
                        }
                    }
                    self.steps_before += spent;
                }
                self.restart_from(&start);
                self.absorb(clock.now_ms() - origin_ms, f64::NAN);
            }
        }
    }
}
