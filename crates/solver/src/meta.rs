//! Owns a solution's `meta` object: [`RunMeta`] is the one description of a run (solver
//! version, seeds, jobs, budget, work done) that every writer of `meta` goes through: a
//! [`Session`](crate::Session), a [`Portfolio`](crate::portfolio::Portfolio), the CLI and the
//! wasm bindings.

use nonobtuse_model::Solution;
use serde::Serialize;

use crate::SOLVER_VERSION;

/// What a solution's `meta` records about the run that found it. Serializes (serde) to the
/// `meta` object itself; unset optional parts are left out, except `max_steps`, which is
/// `null` when the run had no step budget. Keys come out in name order (serde_json's map).
///
/// ```
/// use nonobtuse_solver::RunMeta;
/// let mut m = RunMeta::new(7);
/// m.max_steps = Some(2000);
/// m.steps = 2000;
/// m.jobs = Some(1);
/// let v = m.to_value();
/// assert_eq!(v["seed"], 7);
/// assert_eq!(v["max_steps"], 2000);
/// assert!(v.get("time_limit_ms").is_none()); // no (finite) time limit
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMeta {
    /// Name and version of the solver ([`SOLVER_VERSION`]).
    pub solver: String,
    /// The run's seed (worker 0's for a portfolio).
    pub seed: u64,
    /// Every worker's seed, for runs of several workers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seeds: Option<Vec<u64>>,
    /// Workers (sessions) that searched together; unset for a bare session (its driver
    /// knows whether it ran alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jobs: Option<usize>,
    /// The wall-clock budget; left out when unlimited (JSON has no infinity).
    #[serde(skip_serializing_if = "not_finite")]
    pub time_limit_ms: Option<f64>,
    /// The deterministic step budget (per worker); `null` when there is none.
    pub max_steps: Option<u64>,
    /// Steps done (all workers together, crossover repairs included).
    pub steps: u64,
    /// Steiner count of the warm start, if the run started from a solution.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warm_start_steiner: Option<usize>,
    /// What a portfolio adds (exchange policy and what happened at exchanges).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub portfolio: Option<PortfolioMeta>,
}

/// The part of [`RunMeta`] only a [`Portfolio`](crate::portfolio::Portfolio) writes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PortfolioMeta {
    /// Steps per worker between exchanges (runs with a step budget).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exchange_steps: Option<u64>,
    /// Milliseconds between exchanges (runs without a step budget).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exchange_ms: Option<f64>,
    /// Crossovers were tried at exchanges.
    pub crossover: bool,
    /// Exchange rounds done.
    pub rounds: u64,
    /// Index of the worker whose solution this is.
    pub found_by_worker: usize,
    /// Warm restarts of all workers.
    pub restarts: u64,
    /// Accepted crossovers of all workers.
    pub crossovers: u64,
}

fn not_finite(x: &Option<f64>) -> bool {
    !x.is_some_and(f64::is_finite)
}

impl RunMeta {
    /// The meta of a run with seed `seed` and nothing else known yet.
    pub fn new(seed: u64) -> RunMeta {
        RunMeta {
            solver: SOLVER_VERSION.to_string(),
            seed,
            seeds: None,
            jobs: None,
            time_limit_ms: None,
            max_steps: None,
            steps: 0,
            warm_start_steiner: None,
            portfolio: None,
        }
    }

    /// The `meta` object as a JSON map.
    pub fn to_map(&self) -> serde_json::Map<String, serde_json::Value> {
        match self.to_value() {
            serde_json::Value::Object(m) => m,
            _ => unreachable!("a struct serializes to an object"),
        }
    }

    /// The `meta` object as a JSON value.
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("RunMeta has only plain fields")
    }

    /// Replaces `solution.meta` with this run's meta.
    pub fn write_to(&self, solution: &mut Solution) {
        solution.meta = self.to_map();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unlimited_time_is_left_out_and_no_step_budget_is_null() {
        let mut m = RunMeta::new(3);
        m.time_limit_ms = Some(f64::INFINITY);
        let v = m.to_value();
        assert!(v.get("time_limit_ms").is_none());
        assert_eq!(v["max_steps"], serde_json::Value::Null);
        assert!(v.get("jobs").is_none() && v.get("rounds").is_none());
        m.time_limit_ms = Some(10_000.0);
        assert_eq!(m.to_value()["time_limit_ms"], serde_json::json!(10_000.0));
    }

    #[test]
    fn portfolio_fields_are_flattened_into_meta() {
        let mut m = RunMeta::new(4);
        m.portfolio = Some(PortfolioMeta {
            exchange_steps: Some(60),
            exchange_ms: None,
            crossover: true,
            rounds: 2,
            found_by_worker: 1,
            restarts: 3,
            crossovers: 0,
        });
        let v = m.to_value();
        assert_eq!(v["exchange_steps"], 60);
        assert_eq!(v["found_by_worker"], 1);
        assert!(v.get("exchange_ms").is_none() && v.get("portfolio").is_none());
    }
}
