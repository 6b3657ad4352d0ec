//! The stateful solver handle of a browser worker: one portfolio member
//! (`nonobtuse_solver::portfolio::Worker`) driven in slices. A job searched alone is a
//! portfolio of one. Restarts from a better solution (crossover, restart seed), step counts
//! across restarts and the run meta of every solution are decided in Rust.

use nonobtuse_model::{Instance, Solution, parse_instance, parse_solution, solution_to_json};
use nonobtuse_solver::portfolio::{Message, Worker};
use nonobtuse_solver::{Clock, Phase, PortfolioMeta, RunMeta, SOLVER_VERSION, SolverError};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

use crate::{js_error, set, to_js};

/// Options object of `new Solver(json, options)`; every key is optional.
#[derive(Debug, Default, Clone, Deserialize, PartialEq)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsSolverOptions {
    /// This member's seed (default 0).
    pub seed: Option<u64>,
    /// The job's whole budget in ms (recorded in meta; the worker enforces it).
    pub time_limit_ms: Option<f64>,
    /// Stop after this many steps of this member.
    pub max_steps: Option<u64>,
    /// Set when several workers search the job together.
    pub group: Option<JsGroup>,
}

/// A job's portfolio group as a member sees it.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsGroup {
    /// Every member's seed, in member order.
    pub seeds: Vec<u64>,
    /// This member's index in `seeds`.
    pub member: usize,
    /// Wall-clock period of the pool's exchanges.
    pub exchange_ms: f64,
}

/// Why a solver handle could not be made.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    #[error("solver options: {0}")]
    Options(String),
    #[error("instance: {0}")]
    Instance(#[source] nonobtuse_model::ModelError),
    #[error("solution: {0}")]
    Solution(#[source] nonobtuse_model::ModelError),
    #[error("solver: {0}")]
    Solver(#[source] SolverError),
}

impl JsSolverOptions {
    fn check(&self) -> Result<(), StartError> {
        if let Some(t) = self.time_limit_ms
            && (!t.is_finite() || t <= 0.0)
        {
            return Err(StartError::Options(format!(
                "timeLimitMs must be a positive number, got {t}"
            )));
        }
        if let Some(g) = &self.group {
            if g.member >= g.seeds.len() {
                return Err(StartError::Options(format!(
                    "group.member {} is not an index into {} seeds",
                    g.member,
                    g.seeds.len()
                )));
            }
            if !g.exchange_ms.is_finite() || g.exchange_ms < 0.0 {
                return Err(StartError::Options(format!(
                    "group.exchangeMs must be a number >= 0, got {}",
                    g.exchange_ms
                )));
            }
        }
        Ok(())
    }
}

/// Progress as the page reads it (camelCase keys); `steps` count every session of the member.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct OutProgress {
    pub phase: Phase,
    pub steiner: usize,
    pub obtuse: usize,
    pub best_steiner: Option<usize>,
    pub elapsed_ms: f64,
    pub steps: u64,
    pub first_feasible_ms: Option<f64>,
    pub done: bool,
}

/// A member's search plus what its solutions' meta records.
pub struct Member {
    instance: Instance,
    worker: Worker,
    options: JsSolverOptions,
    warm_start: Option<usize>,
    /// Clock reading when the member was made (the origin of its history times).
    origin_ms: f64,
}

impl Member {
    /// A member from scratch (`start` = None) or warm-started from a solution file.
    pub fn new(
        instance_json: &str,
        start_json: Option<&str>,
        options: JsSolverOptions,
        clock: &dyn Clock,
    ) -> Result<Member, StartError> {
        options.check()?;
        let instance = parse_instance(instance_json).map_err(StartError::Instance)?;
        let start: Option<Solution> = start_json
            .map(parse_solution)
            .transpose()
            .map_err(StartError::Solution)?;
        let seed = options.seed.unwrap_or(0);
        let worker = Worker::new(&instance, seed, start.as_ref()).map_err(StartError::Solver)?;
        Ok(Member {
            instance,
            worker,
            warm_start: start.map(|s| s.steiner.len()),
            options,
            origin_ms: clock.now_ms(),
        })
    }

    fn steps_left(&self) -> Option<u64> {
        self.options
            .max_steps
            .map(|m| m.saturating_sub(self.worker.steps()))
    }

    /// Searches for about `slice_ms` (by `clock`), or until done.
    pub fn step(&mut self, clock: &dyn Clock, slice_ms: f64) -> OutProgress {
        if self.steps_left() != Some(0) {
            let deadline = clock.now_ms() + slice_ms.max(0.0);
            self.worker
                .run_until(clock, self.origin_ms, deadline, self.options.max_steps);
        }
        self.progress()
    }

    /// `n` deterministic steps (independent of the clock).
    pub fn step_units(&mut self, clock: &dyn Clock, n: u64) -> OutProgress {
        let target = self.worker.steps().saturating_add(n);
        let target = self.options.max_steps.map_or(target, |m| target.min(m));
        self.worker.run_steps(target, clock, self.origin_ms);
        self.progress()
    }

    pub fn progress(&self) -> OutProgress {
        let p = self.worker.session().progress();
        let done = p.done || self.steps_left() == Some(0);
        OutProgress {
            phase: if done { Phase::Done } else { p.phase },
            steiner: p.steiner,
            obtuse: p.obtuse,
            best_steiner: self.worker.best_steiner(),
            elapsed_ms: p.elapsed_ms,
            steps: self.worker.steps(),
            first_feasible_ms: self.worker.history().first().map(|h| h.elapsed_ms),
            done,
        }
    }

    /// Restarts from a better solution (official JSON) after trying a crossover with the
    /// member's own best for up to `crossover_ms`; the restart's seed is derived from the
    /// member's seed and its restart count (`portfolio::restart_seed`).
    pub fn adopt(
        &mut self,
        solution_json: &str,
        clock: &dyn Clock,
        crossover_ms: f64,
    ) -> Result<(), StartError> {
        let best = parse_solution(solution_json).map_err(StartError::Solution)?;
        if best.instance_uid != self.instance.uid {
            return Err(StartError::Options(format!(
                "the solution is for instance {:?}, not {:?}",
                best.instance_uid, self.instance.uid
            )));
        }
        self.worker.receive(Message::Adopt(best));
        self.worker.act(
            clock,
            self.origin_ms,
            clock.now_ms() + crossover_ms.max(0.0),
        );
        Ok(())
    }

    pub fn stop(&mut self) {
        self.worker.stop();
    }

    pub fn snapshot(&self) -> nonobtuse_solver::Snapshot {
        self.worker.session().snapshot()
    }

    /// The member's best solution with the meta that replays its run: seed(s), jobs, budget,
    /// steps (a group's `steps` are this member's; the pool adds the others' with [`run_meta_core`]).
    pub fn best_solution(&self) -> Option<Solution> {
        let mut sol = self.worker.best_solution()?;
        self.run().write_to(&mut sol);
        Some(sol)
    }

    /// This member's run as `nonobtuse_solver::RunMeta` records it (a job alone: what `solve`
    /// without `--jobs` writes; a group member: the portfolio's fields as it knows them).
    fn run(&self) -> RunMeta {
        let mut m = RunMeta::new(self.worker.seed());
        m.jobs = Some(1);
        m.time_limit_ms = self.options.time_limit_ms;
        m.max_steps = self.options.max_steps;
        m.steps = self.worker.steps();
        m.warm_start_steiner = self.warm_start;
        if let Some(g) = &self.options.group {
            m.seed = g.seeds[0];
            m.seeds = Some(g.seeds.clone());
            m.jobs = Some(g.seeds.len());
            m.portfolio = Some(PortfolioMeta {
                exchange_steps: None,
                exchange_ms: Some(g.exchange_ms),
                crossover: true,
                rounds: 0,
                found_by_worker: g.member,
                restarts: self.worker.restarts(),
                crossovers: self.worker.crossovers(),
            });
        }
        m
    }

    /// `(restarts, accepted crossovers)` of this member so far.
    pub fn counters(&self) -> (u64, u64) {
        (self.worker.restarts(), self.worker.crossovers())
    }
}

/// What the pool knows of a finished group run, to complete the meta of its best solution.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsGroupRun {
    /// Steps of every member (all sessions), in member order.
    pub steps: Vec<u64>,
    /// Restarts and accepted crossovers of every member, in member order.
    pub restarts: Vec<u64>,
    pub crossovers: Vec<u64>,
    /// Exchange rounds the pool ran.
    pub rounds: u64,
}

/// Rewrites the meta of a group member's solution (as written by [`Member::best_solution`])
/// with the whole group's steps, restarts, crossovers and rounds.
pub fn run_meta_core(solution_json: &str, run: &JsGroupRun) -> Result<String, StartError> {
    let mut sol = parse_solution(solution_json).map_err(StartError::Solution)?;
    let m = &mut sol.meta;
    if m.get("solver").and_then(|v| v.as_str()) != Some(SOLVER_VERSION) {
        return Err(StartError::Options(
            "the solution's meta was not written by this solver".into(),
        ));
    }
    let n = m.get("jobs").and_then(|v| v.as_u64()).unwrap_or(0) as usize;
    if [run.steps.len(), run.restarts.len(), run.crossovers.len()] != [n; 3] {
        return Err(StartError::Options(format!("expected {n} members' counts")));
    }
    m.insert("steps".into(), run.steps.iter().sum::<u64>().into());
    m.insert("worker_steps".into(), run.steps.clone().into());
    m.insert("restarts".into(), run.restarts.iter().sum::<u64>().into());
    m.insert(
        "crossovers".into(),
        run.crossovers.iter().sum::<u64>().into(),
    );
    m.insert("rounds".into(), run.rounds.into());
    Ok(solution_to_json(&sol))
}

/// `runMeta(solutionJson, {steps, restarts, crossovers, rounds}) -> solutionJson` (see
/// [`run_meta_core`]).
#[wasm_bindgen(js_name = runMeta)]
pub fn run_meta_js(solution_json: &str, run: JsValue) -> Result<String, JsError> {
    let run: JsGroupRun =
        serde_wasm_bindgen::from_value(run).map_err(|e| js_error(format!("group run: {e}")))?;
    run_meta_core(solution_json, &run).map_err(js_error)
}

#[wasm_bindgen]
extern "C" {
    /// `performance.now()` (workers and Node have it): imported directly, a cheap call.
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

struct JsClock;

impl Clock for JsClock {
    fn now_ms(&self) -> f64 {
        performance_now()
    }
}

fn options_from_js(options: JsValue) -> Result<JsSolverOptions, JsError> {
    if options.is_undefined() || options.is_null() {
        return Ok(JsSolverOptions::default());
    }
    serde_wasm_bindgen::from_value(options).map_err(|e| js_error(format!("solver options: {e}")))
}

/// Stateful solver handle: `new Solver(instanceJson, {seed, timeLimitMs, maxSteps, group})`, or
/// `Solver.fromSolution(instanceJson, solutionJson, options)` to start from a solution.
#[wasm_bindgen]
pub struct Solver {
    member: Member,
}

#[wasm_bindgen]
impl Solver {
    #[wasm_bindgen(constructor)]
    pub fn new(instance_json: &str, options: JsValue) -> Result<Solver, JsError> {
        let member = Member::new(instance_json, None, options_from_js(options)?, &JsClock)
            .map_err(js_error)?;
        Ok(Solver { member })
    }

    /// Warm start: a search that continues from the given solution (official JSON).
    #[wasm_bindgen(js_name = fromSolution)]
    pub fn from_solution(
        instance_json: &str,
        solution_json: &str,
        options: JsValue,
    ) -> Result<Solver, JsError> {
        let options = options_from_js(options)?;
        let member =
            Member::new(instance_json, Some(solution_json), options, &JsClock).map_err(js_error)?;
        Ok(Solver { member })
    }

    /// Works for about `sliceMs` milliseconds (or until done) and returns the progress.
    pub fn step(&mut self, slice_ms: f64) -> Result<JsValue, JsError> {
        to_js(&self.member.step(&JsClock, slice_ms))
    }

    /// Performs `n` deterministic steps (independent of the clock).
    #[wasm_bindgen(js_name = stepUnits)]
    pub fn step_units(&mut self, n: u32) -> Result<JsValue, JsError> {
        to_js(&self.member.step_units(&JsClock, u64::from(n)))
    }

    pub fn progress(&self) -> Result<JsValue, JsError> {
        to_js(&self.member.progress())
    }

    /// Portfolio: restart from this better solution (crossover first, at most `crossoverMs`).
    pub fn adopt(&mut self, solution_json: &str, crossover_ms: f64) -> Result<(), JsError> {
        self.member
            .adopt(solution_json, &JsClock, crossover_ms)
            .map_err(js_error)
    }

    /// `{positions: Float64Array, triangles: Uint32Array, obtuse: Uint8Array,
    /// constrainedEdges: Uint32Array, numInput, changed: Uint32Array}`.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        let s = self.member.snapshot();
        let obj = js_sys::Object::new();
        set(
            &obj,
            "positions",
            &js_sys::Float64Array::from(&s.positions[..]).into(),
        )?;
        set(
            &obj,
            "triangles",
            &js_sys::Uint32Array::from(&s.triangles[..]).into(),
        )?;
        set(
            &obj,
            "obtuse",
            &js_sys::Uint8Array::from(&s.obtuse[..]).into(),
        )?;
        set(
            &obj,
            "constrainedEdges",
            &js_sys::Uint32Array::from(&s.constrained_edges[..]).into(),
        )?;
        set(&obj, "numInput", &JsValue::from(s.num_input))?;
        set(
            &obj,
            "changed",
            &js_sys::Uint32Array::from(&s.changed[..]).into(),
        )?;
        Ok(obj.into())
    }

    /// The best solution so far (official JSON, with run meta), or `undefined` before the first.
    #[wasm_bindgen(js_name = bestSolutionJson)]
    pub fn best_solution_json(&self) -> Option<String> {
        self.member.best_solution().map(|s| solution_to_json(&s))
    }

    /// `{restarts, crossovers}` of this member so far.
    pub fn counters(&self) -> Result<JsValue, JsError> {
        let (restarts, crossovers) = self.member.counters();
        to_js(&serde_json::json!({ "restarts": restarts, "crossovers": crossovers }))
    }

    /// Ends the search; the best solution stays available.
    pub fn stop(&mut self) {
        self.member.stop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::verify_core;

    const SQUARE: &str = r#"{"instance_uid": "t_square", "num_points": 4,
        "points_x": [0, 4, 4, 0], "points_y": [0, 0, 4, 4],
        "region_boundary": [0, 1, 2, 3], "num_constraints": 0, "additional_constraints": []}"#;

    const SQUARE_SOLUTION: &str = r#"{"content_type": "CG_SHOP_2025_Solution",
        "instance_uid": "t_square", "steiner_points_x": [], "steiner_points_y": [],
        "edges": [[0, 2]], "meta": {}}"#;

    fn fixture(path: &str) -> String {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
        std::fs::read_to_string(dir.join(path)).unwrap()
    }

    /// A clock that advances 1 ms per reading: slices end after a few steps, deterministically.
    struct Ticking(std::cell::Cell<f64>);
    impl Clock for Ticking {
        fn now_ms(&self) -> f64 {
            let t = self.0.get() + 1.0;
            self.0.set(t);
            t
        }
    }

    fn opts(seed: u64, max_steps: Option<u64>) -> JsSolverOptions {
        JsSolverOptions {
            seed: Some(seed),
            time_limit_ms: Some(20_000.0),
            max_steps,
            group: None,
        }
    }

    #[test]
    fn options_are_checked() {
        let clock = Ticking(0.0.into());
        let bad = JsSolverOptions {
            time_limit_ms: Some(-1.0),
            ..Default::default()
        };
        let err = Member::new(SQUARE, None, bad, &clock)
            .err()
            .expect("refused");
        assert!(err.to_string().contains("timeLimitMs"), "{err}");
        let group = JsGroup {
            seeds: vec![1, 2],
            member: 2,
            exchange_ms: 2000.0,
        };
        let bad = JsSolverOptions {
            group: Some(group),
            ..Default::default()
        };
        let err = Member::new(SQUARE, None, bad, &clock)
            .err()
            .expect("refused");
        assert!(err.to_string().contains("group.member 2"), "{err}");
    }

    /// A page run that stops after N steps is the CLI's `solve --seed S --steps N`: the same
    /// solution, whatever the slices were, and its meta says so.
    #[test]
    fn slices_do_not_change_the_search_and_meta_replays_it() {
        let inst = fixture("instances/cgshop2025_examples_point-set_40_16c501a5.instance.json");
        let clock = Ticking(0.0.into());
        let mut sliced = Member::new(&inst, None, opts(3, Some(400)), &clock).unwrap();
        while !sliced.step(&clock, 5.0).done {}
        let mut units = Member::new(&inst, None, opts(3, Some(400)), &clock).unwrap();
        while !units.step_units(&clock, 64).done {}
        let (a, b) = (
            sliced.best_solution().unwrap(),
            units.best_solution().unwrap(),
        );
        assert_eq!(sliced.progress().steps, 400);
        assert_eq!(solution_to_json(&a), solution_to_json(&b));
        let m = &a.meta;
        assert_eq!(m["seed"], 3);
        assert_eq!(m["jobs"], 1);
        assert_eq!(m["steps"], 400);
        assert_eq!(m["max_steps"], 400);
        assert_eq!(m["time_limit_ms"], 20_000.0);
        // The solver's own session with that seed and budget finds the same solution.
        let instance = parse_instance(&inst).unwrap();
        let options = nonobtuse_solver::SolverOptions {
            seed: 3,
            time_limit_ms: f64::INFINITY,
            max_steps: Some(400),
        };
        let mut s = nonobtuse_solver::Session::new(&instance, options).unwrap();
        while !s.step_units(100).done {}
        let native = s.best_solution().unwrap();
        assert_eq!(
            (native.steiner, native.edges),
            (a.steiner.clone(), a.edges.clone())
        );
        let checked = verify_core(&inst, &solution_to_json(&a)).unwrap();
        assert!(checked.report.valid, "{:?}", checked.report.errors);
    }

    #[test]
    fn warm_start_continues_from_a_solution_and_explains_a_bad_one() {
        let clock = Ticking(0.0.into());
        let mut m = Member::new(SQUARE, Some(SQUARE_SOLUTION), opts(3, Some(2_000)), &clock)
            .expect("warm start");
        assert_eq!(m.progress().obtuse, 0);
        let p = m.step_units(&clock, 50);
        assert_eq!(p.best_steiner, Some(0), "a non-obtuse start stays the best");
        let best = m.best_solution().expect("the start is a solution");
        assert_eq!(best.meta["warm_start_steiner"], 0);
        let checked = verify_core(SQUARE, &solution_to_json(&best)).expect("parsable");
        assert!(checked.report.valid && checked.report.obtuse_triangles == 0);
        let other = SQUARE_SOLUTION.replace("\"t_square\"", "\"other\"");
        let err = Member::new(SQUARE, Some(&other), opts(3, None), &clock)
            .err()
            .expect("another instance");
        assert!(
            matches!(err, StartError::Solver(_)) && err.to_string().contains("other"),
            "{err}"
        );
        let far = SQUARE_SOLUTION
            .replace("\"steiner_points_x\": []", "\"steiner_points_x\": [9]")
            .replace("\"steiner_points_y\": []", "\"steiner_points_y\": [9]");
        let err = Member::new(SQUARE, Some(&far), opts(3, None), &clock)
            .err()
            .expect("outside");
        assert!(err.to_string().contains("outside"), "{err}");
        assert!(matches!(
            m.adopt("{", &clock, 10.0),
            Err(StartError::Solution(_))
        ));
    }

    /// A group member that adopts a better solution restarts from it: its best is never worse
    /// than what it adopted, its steps keep counting, and the pool's run meta sums the group.
    #[test]
    fn a_member_adopts_a_better_solution_and_the_group_meta_sums_its_members() {
        let inst = fixture("instances/cgshop2025_examples_point-set_40_16c501a5.instance.json");
        let clock = Ticking(0.0.into());
        let group = |member| JsSolverOptions {
            group: Some(JsGroup {
                seeds: vec![5, 6],
                member,
                exchange_ms: 2000.0,
            }),
            ..opts(5 + member as u64, None)
        };
        let mut a = Member::new(&inst, None, group(0), &clock).unwrap();
        let mut b = Member::new(&inst, None, group(1), &clock).unwrap();
        while a.progress().best_steiner.is_none() || a.progress().steps < 600 {
            a.step_units(&clock, 50);
        }
        b.step_units(&clock, 5);
        let best_a = a.best_solution().unwrap();
        let before = b.progress().steps;
        b.adopt(&solution_to_json(&best_a), &clock, 50.0).unwrap();
        let p = b.step_units(&clock, 20);
        assert!(p.steps >= before + 20, "steps count across the restart");
        assert!(p.best_steiner.is_some_and(|c| c <= best_a.steiner.len()));
        let json = solution_to_json(&b.best_solution().unwrap());
        let meta = parse_solution(&json).unwrap().meta;
        assert_eq!(meta["seeds"], serde_json::json!([5, 6]));
        assert_eq!(
            (
                meta["jobs"].clone(),
                meta["found_by_worker"].clone(),
                meta["restarts"].clone()
            ),
            (2.into(), 1.into(), 1.into())
        );
        let run = JsGroupRun {
            steps: vec![a.progress().steps, p.steps],
            restarts: vec![0, 1],
            crossovers: vec![0, 0],
            rounds: 3,
        };
        let full = parse_solution(&run_meta_core(&json, &run).unwrap()).unwrap();
        assert_eq!(full.meta["steps"], a.progress().steps + p.steps);
        assert_eq!(
            full.meta["worker_steps"],
            serde_json::json!([a.progress().steps, p.steps])
        );
        assert_eq!(full.meta["rounds"], 3);
        assert_eq!(
            full.steiner,
            parse_solution(&json).unwrap().steiner,
            "only meta changes"
        );
        let short = JsGroupRun {
            steps: vec![1],
            ..run
        };
        assert!(run_meta_core(&json, &short).is_err());
    }
}
