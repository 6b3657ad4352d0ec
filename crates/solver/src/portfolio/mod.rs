//! Parallel seeded searches on one instance that exchange their best solutions.
//!
//! A [`Portfolio`] holds `jobs` [`Worker`]s with seeds `seed, seed+1, …, seed+jobs-1`. Work
//! goes in *rounds*: every worker runs on its own (natively, one thread each; in the
//! browser, one web worker each), then the coordinator looks at what each worker reports and
//! sends each a [`Message`]:
//! - the worker holding the best non-obtuse solution `B` (fewest Steiner points, ties to the
//!   lowest index) continues undisturbed;
//! - every worker with a worse (or no) non-obtuse solution, and every worker whose search
//!   has finished, gets [`Message::Adopt`] with `B`. It first tries a disk
//!   [`crossover`](crate::crossover) of `B` with its own best solution `J` (and one pure
//!   removal from `B`); it then restarts (a warm start with a fresh seed derived from its
//!   own) from an accepted crossover result, which has fewer points than `B`, or else from
//!   `B` itself (on small instances the session adopts it in place and keeps its schedule,
//!   [`Session::adopt`](crate::Session::adopt)). Crossovers use at most a quarter of the
//!   next round (wall-clock runs);
//! - workers as good as `B` continue.
//!
//! Exchange passes [`Solution`] values only (no shared state), so the same scheme works
//! across web workers with serialized solutions: a worker needs only [`Worker::report`],
//! [`Worker::receive`] and its run methods, and the coordinator only [`plan`]. The browser
//! does exactly that: each web worker runs one [`Worker`] through the wasm bindings, and the
//! page's pool asks a worker's wasm module for the [`plan`] of each round. The meta of a
//! portfolio's solutions is a [`RunMeta`](crate::RunMeta), natively and in the browser.
//!
//! **Determinism.** With a step budget ([`PortfolioOptions::max_steps`]) rounds end at fixed
//! step counts (every [`PortfolioOptions::exchange_steps`] steps of each worker), messages
//! are planned in worker order, and crossovers use each worker's seeded RNG, so the seed,
//! `jobs` and the budget reproduce the result exactly, however the threads are scheduled.
//! With only a wall-clock budget, rounds end every [`PortfolioOptions::exchange_ms`]
//! milliseconds; how far each worker got by then depends on the machine's load, so the
//! result is not reproducible (the meta still records seeds, jobs and budget).

mod worker;

use nonobtuse_model::{Instance, Solution};
use serde::{Deserialize, Serialize};

pub use worker::Worker;

use crate::{Clock, HistoryPoint, PortfolioMeta, RunMeta, SolverError};

/// Share of a wall-clock round a worker may spend on crossovers before it restarts.
const CROSSOVER_SHARE: f64 = 0.25;

/// Options of a [`Portfolio`].
#[derive(Debug, Clone, PartialEq)]
pub struct PortfolioOptions {
    /// Seed of worker 0; worker `i` uses `seed + i`.
    pub seed: u64,
    /// Number of workers (at least 1).
    pub jobs: usize,
    /// Wall-clock budget in milliseconds (used by [`Portfolio::run`] when there is no step
    /// budget, and as an upper bound otherwise).
    pub time_limit_ms: f64,
    /// Deterministic budget: steps per worker (crossover repairs included).
    pub max_steps: Option<u64>,
    /// Steps per worker between exchanges (with a step budget).
    pub exchange_steps: u64,
    /// Milliseconds between exchanges (without a step budget).
    pub exchange_ms: f64,
    /// Try disk crossovers at exchanges (otherwise exchange is by warm start only).
    pub crossover: bool,
}

impl Default for PortfolioOptions {
    fn default() -> Self {
        PortfolioOptions {
            seed: 0,
            jobs: 2,
            time_limit_ms: 10_000.0,
            max_steps: None,
            exchange_steps: 500,
            exchange_ms: 1_000.0,
            crossover: true,
        }
    }
}

/// What the coordinator tells a worker after a round.
#[derive(Debug, Clone, PartialEq)]
pub enum Message {
    /// Keep going.
    Continue,
    /// Restart from this (better) solution, after trying to cross it with your own best.
    Adopt(Solution),
}

/// What a worker tells the coordinator after a round.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkerReport {
    /// Steiner count of the worker's best non-obtuse solution.
    pub best_steiner: Option<usize>,
    /// The worker's best solution (non-obtuse if `best_steiner` is set).
    pub best: Option<Solution>,
    /// The worker's search has nothing left to do (it can still be restarted).
    pub finished: bool,
}

/// What the coordinator needs of a worker's report to plan an exchange: the count of its
/// best non-obtuse solution and whether its search has finished. The browser's pool sends
/// these (deserialized through the wasm bindings) instead of whole solutions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReportSummary {
    /// Steiner count of the worker's best non-obtuse solution.
    pub best_steiner: Option<usize>,
    /// The worker's search has nothing left to do.
    pub finished: bool,
}

impl From<&WorkerReport> for ReportSummary {
    fn from(r: &WorkerReport) -> Self {
        ReportSummary {
            best_steiner: r.best_steiner,
            finished: r.finished,
        }
    }
}

/// The exchange plan for one worker: [`Message`] with the solution named by its worker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "camelCase")]
pub enum Plan {
    /// Keep going.
    Continue,
    /// Restart from the best solution of worker `from` (after trying a crossover with it).
    Adopt {
        /// Index of the worker holding the best non-obtuse solution.
        from: usize,
    },
}

/// The exchange policy (see the module docs), on report summaries in worker order. Pure and
/// deterministic; the one implementation both the native portfolio and the browser's pool
/// follow: the holder of the best non-obtuse solution `B` (fewest Steiner points, ties to the
/// lowest index) continues unless its search finished; every worker with a worse or no
/// non-obtuse solution, and every finished worker, adopts `B`; workers as good as `B`
/// continue. Without any non-obtuse solution everybody continues.
pub fn plan(reports: &[ReportSummary]) -> Vec<Plan> {
    let best = reports
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.best_steiner.map(|c| (c, i)))
        .min();
    let Some((count, holder)) = best else {
        return vec![Plan::Continue; reports.len()];
    };
    reports
        .iter()
        .enumerate()
        .map(|(i, r)| {
            if r.finished || (i != holder && r.best_steiner.is_none_or(|c| c > count)) {
                Plan::Adopt { from: holder }
            } else {
                Plan::Continue
            }
        })
        .collect()
}

/// Plans the messages after a round from the workers' reports (in worker order): [`plan`]
/// with the adopted solutions filled in.
pub fn plan_exchange(reports: &[WorkerReport]) -> Vec<Message> {
    let summaries: Vec<ReportSummary> = reports.iter().map(ReportSummary::from).collect();
    plan(&summaries)
        .into_iter()
        .map(|p| match p {
            Plan::Continue => Message::Continue,
            Plan::Adopt { from } => Message::Adopt(
                reports[from]
                    .best
                    .clone()
                    .expect("a report with a count has a solution"),
            ),
        })
        .collect()
}

/// The seed of a worker's `k`-th restart (SplitMix64 finaliser of its own seed and `k`): a
/// restart that reused the worker's seed from the same start would repeat the same search.
pub fn restart_seed(seed: u64, k: u64) -> u64 {
    let mut z = seed ^ k.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Seeded workers on one instance plus the exchange between them.
pub struct Portfolio {
    workers: Vec<Worker>,
    options: PortfolioOptions,
    rounds: u64,
    warm_start: Option<usize>,
}

impl Portfolio {
    /// Starts `options.jobs` workers (from scratch, or all from `start`).
    pub fn new(
        instance: &Instance,
        options: PortfolioOptions,
        start: Option<&Solution>,
    ) -> Result<Portfolio, SolverError> {
        let jobs = options.jobs.max(1);
        let workers = (0..jobs as u64)
            .map(|i| Worker::new(instance, options.seed.wrapping_add(i), start))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Portfolio {
            workers,
            options,
            rounds: 0,
            warm_start: start.map(|s| s.steiner.len()),
        })
    }

    /// The workers (for drivers that run them elsewhere).
    pub fn workers_mut(&mut self) -> &mut [Worker] {
        &mut self.workers
    }

    /// The workers.
    pub fn workers(&self) -> &[Worker] {
        &self.workers
    }

    /// Exchanges best solutions between the workers (see the module docs).
    pub fn exchange(&mut self) {
        let reports: Vec<WorkerReport> = self.workers.iter().map(Worker::report).collect();
        for (w, m) in self.workers.iter_mut().zip(plan_exchange(&reports)) {
            w.set_crossover(self.options.crossover);
            w.receive(m);
        }
        self.rounds += 1;
    }

    /// Runs the whole budget natively, one thread per worker per round, and returns the
    /// best solution. `clock` gives the wall time (it must be shareable between threads).
    /// `stop` (the CLI's interrupt flag; `&|| false` for none) ends the run early with the
    /// best so far: every worker asks it before each step and each crossover try, so a stop
    /// costs at most one more step or try per worker, in a round or between rounds.
    pub fn run(
        &mut self,
        clock: &(dyn Clock + Sync),
        stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<Solution> {
        let origin = clock.now_ms();
        let opts = self.options.clone();
        let deadline = origin + opts.time_limit_ms;
        let mut idle_rounds = 0;
        loop {
            let now = clock.now_ms();
            match opts.max_steps {
                Some(max) => {
                    let target = ((self.rounds + 1) * opts.exchange_steps.max(1)).min(max);
                    self.for_each_parallel(|w| {
                        w.run_round(clock, origin, deadline, Some(target), stop);
                    });
                    let all_done = self.workers.iter().all(|w| w.steps() >= max);
                    if stop() || all_done || clock.now_ms() >= deadline {
                        break;
                    }
                }
                None => {
                    let round_end = (now + opts.exchange_ms.max(1.0)).min(deadline);
                    self.for_each_parallel(|w| {
                        w.run_round(clock, origin, round_end, None, stop);
                    });
                    if stop() || clock.now_ms() >= deadline {
                        break;
                    }
                    // Every search finished again right after its restart: nothing to gain.
                    if self.workers.iter().all(Worker::finished) {
                        idle_rounds += 1;
                        if idle_rounds >= 3 {
                            break;
                        }
                    } else {
                        idle_rounds = 0;
                    }
                }
            }
            self.exchange();
        }
        self.best_solution()
    }

    /// Runs with a step budget on the current thread (deterministic; for tests and
    /// single-threaded hosts). Returns the best solution.
    pub fn run_steps(&mut self, clock: &dyn Clock) -> Option<Solution> {
        let origin = clock.now_ms();
        let max = self
            .options
            .max_steps
            .unwrap_or(self.options.exchange_steps);
        loop {
            let target = ((self.rounds + 1) * self.options.exchange_steps.max(1)).min(max);
            for w in &mut self.workers {
                w.run_steps(target, clock, origin);
            }
            if self.workers.iter().all(|w| w.steps() >= max) {
                break;
            }
            self.exchange();
        }
        self.best_solution()
    }

    fn for_each_parallel(&mut self, f: impl Fn(&mut Worker) + Sync) {
        if self.workers.len() == 1 {
            f(&mut self.workers[0]);
            return;
        }
        let f = &f;
        std::thread::scope(|scope| {
            let handles: Vec<_> = self
                .workers
                .iter_mut()
                .map(|w| {
                    std::thread::Builder::new()
                        .stack_size(64 << 20)
                        .spawn_scoped(scope, move || f(w))
                })
                .collect();
            for h in handles {
                match h {
                    Ok(h) => {
                        if let Err(e) = h.join() {
                            std::panic::resume_unwind(e);
                        }
                    }
                    Err(e) => panic!("cannot start a worker thread: {e}"),
                }
            }
        });
    }

    /// Exchange rounds done.
    pub fn rounds(&self) -> u64 {
        self.rounds
    }

    /// Steps done by all workers together.
    pub fn total_steps(&self) -> u64 {
        self.workers.iter().map(Worker::steps).sum()
    }

    /// The best-count curve over all workers: (elapsed ms since the run started, steps of
    /// the worker that found it, best count), one point per improvement of the overall best.
    pub fn history(&self) -> Vec<HistoryPoint> {
        let mut all: Vec<HistoryPoint> = self
            .workers
            .iter()
            .flat_map(|w| w.history().iter().copied())
            .collect();
        all.sort_by(|a, b| {
            a.elapsed_ms
                .total_cmp(&b.elapsed_ms)
                .then(a.steps.cmp(&b.steps))
                .then(a.best_steiner.cmp(&b.best_steiner))
        });
        let mut out: Vec<HistoryPoint> = Vec::new();
        for p in all {
            if out.last().is_none_or(|l| p.best_steiner < l.best_steiner) {
                out.push(p);
            }
        }
        out
    }

    /// The best solution of all workers (the non-obtuse one with the fewest Steiner points,
    /// ties to the lowest worker index; or the least obtuse if none is non-obtuse), with meta:
    /// solver, seed, seeds, jobs, budget, steps, rounds, restarts, crossovers.
    pub fn best_solution(&self) -> Option<Solution> {
        let reports: Vec<WorkerReport> = self.workers.iter().map(Worker::report).collect();
        let pick = reports
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.best_steiner.map(|c| (c, i)))
            .min()
            .map(|(_, i)| i);
        let (index, mut sol) = match pick {
            Some(i) => (i, reports[i].best.clone()?),
            None => {
                // No worker is non-obtuse yet: the session best of worker 0 (least obtuse).
                (0, reports.first()?.best.clone()?)
            }
        };
        let o = &self.options;
        let mut m = RunMeta::new(o.seed);
        m.seeds = Some(self.workers.iter().map(Worker::seed).collect());
        m.jobs = Some(self.workers.len());
        m.time_limit_ms = Some(o.time_limit_ms);
        m.max_steps = o.max_steps;
        m.steps = self.total_steps();
        m.warm_start_steiner = self.warm_start;
        m.portfolio = Some(PortfolioMeta {
            exchange_steps: o.max_steps.map(|_| o.exchange_steps),
            exchange_ms: o.max_steps.is_none().then_some(o.exchange_ms),
            crossover: o.crossover,
            rounds: self.rounds,
            found_by_worker: index,
            restarts: self.workers.iter().map(Worker::restarts).sum::<u64>(),
            crossovers: self.workers.iter().map(Worker::crossovers).sum::<u64>(),
        });
        m.write_to(&mut sol);
        Some(sol)
    }
}
