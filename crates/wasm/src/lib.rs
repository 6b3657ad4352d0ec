//! WebAssembly bindings for the browser worker: instance parsing, the exact verifier and a
//! stateful solver handle.
//!
//! The crate is deliberately thin. Every export has a pure-Rust core (`*_core` functions and the
//! `Out*` structs) that is unit-tested on the host; the `#[wasm_bindgen]` wrappers only convert to
//! JS values. Exact numbers cross the boundary as strings (solution JSON, `Location.x/y`), drawing
//! data as typed arrays (`Float64Array` positions, `Uint32Array` indices, `Uint8Array` flags).
//! Record-like values are serialized with `serde_wasm_bindgen`'s JSON-compatible serializer, so
//! they are plain objects with camelCase keys that survive `JSON.stringify` and `postMessage`.

use nonobtuse_model::{Instance, Solution, parse_instance, parse_solution, solution_to_json};
use nonobtuse_solver::{Clock, Phase, Progress, Session, SolverOptions};
use nonobtuse_verify::{Report, verify};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// Version string of the solver linked into this module (for `meta` and the UI's about line).
#[wasm_bindgen(js_name = solverVersion)]
pub fn solver_version() -> String {
    nonobtuse_solver::SOLVER_VERSION.to_string()
}

fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| {
            JsError::new(&format!(
                "internal error: cannot convert a result to JS: {e}"
            ))
        })
}

fn set(obj: &js_sys::Object, key: &str, value: &JsValue) -> Result<(), JsError> {
    js_sys::Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new(&format!("internal error: cannot set property {key}")))
}

// ---------------------------------------------------------------------------------------------
// Instances

/// Drawing data of a parsed instance (coordinates as floats: input coordinates are integers).
#[derive(Debug, Clone, PartialEq)]
pub struct OutInstance {
    pub uid: String,
    pub warnings: Vec<String>,
    /// x0, y0, x1, y1, ...
    pub points: Vec<f64>,
    pub boundary: Vec<u32>,
    /// a0, b0, a1, b1, ...
    pub constraints: Vec<u32>,
}

fn index_u32(i: usize) -> u32 {
    u32::try_from(i).unwrap_or(u32::MAX)
}

fn instance_out(inst: &Instance) -> OutInstance {
    let mut points = Vec::with_capacity(inst.points.len() * 2);
    for p in &inst.points {
        let (x, y) = p.to_f64();
        points.push(x);
        points.push(y);
    }
    OutInstance {
        uid: inst.uid.clone(),
        warnings: inst.warnings.clone(),
        points,
        boundary: inst.boundary.iter().map(|&i| index_u32(i)).collect(),
        constraints: inst
            .constraints
            .iter()
            .flat_map(|c| [index_u32(c[0]), index_u32(c[1])])
            .collect(),
    }
}

/// Parses and validates an instance file; the error message says what is wrong and where.
pub fn parse_instance_core(json: &str) -> Result<OutInstance, String> {
    parse_instance(json)
        .map(|inst| instance_out(&inst))
        .map_err(|e| e.to_string())
}

/// `parseInstance(json) -> {uid, warnings, points: Float64Array, boundary: Uint32Array,
/// constraints: Uint32Array}`; throws an `Error` naming the problem on bad input.
#[wasm_bindgen(js_name = parseInstance)]
pub fn parse_instance_js(json: &str) -> Result<JsValue, JsError> {
    let out = parse_instance_core(json).map_err(|e| JsError::new(&e))?;
    let obj = js_sys::Object::new();
    set(&obj, "uid", &JsValue::from_str(&out.uid))?;
    set(&obj, "warnings", &to_js(&out.warnings)?)?;
    set(
        &obj,
        "points",
        &js_sys::Float64Array::from(&out.points[..]).into(),
    )?;
    set(
        &obj,
        "boundary",
        &js_sys::Uint32Array::from(&out.boundary[..]).into(),
    )?;
    set(
        &obj,
        "constraints",
        &js_sys::Uint32Array::from(&out.constraints[..]).into(),
    )?;
    Ok(obj.into())
}

// ---------------------------------------------------------------------------------------------
// Verification

/// Verifier result plus what is needed to draw the checked solution.
#[derive(Debug)]
pub struct OutVerification {
    pub report: Report,
    /// Input points followed by Steiner points, as floats (for drawing only).
    pub positions: Vec<f64>,
    /// Solution edges, pairs of indices into `positions`.
    pub edges: Vec<u32>,
    pub num_input: u32,
}

/// Parses both files and runs the exact verifier. `Err` only when a file cannot be read at all
/// (syntax or schema); every geometric problem is an `Issue` in the report.
pub fn verify_core(instance_json: &str, solution_json: &str) -> Result<OutVerification, String> {
    let inst = parse_instance(instance_json).map_err(|e| format!("instance: {e}"))?;
    let sol: Solution = parse_solution(solution_json).map_err(|e| format!("solution: {e}"))?;
    let report = verify(&inst, &sol);
    let mut positions = Vec::with_capacity((inst.points.len() + sol.steiner.len()) * 2);
    for p in inst.points.iter().chain(sol.steiner.iter()) {
        let (x, y) = p.to_f64();
        positions.push(x);
        positions.push(y);
    }
    let edges = sol
        .edges
        .iter()
        .flat_map(|e| [index_u32(e[0]), index_u32(e[1])])
        .collect();
    Ok(OutVerification {
        report,
        positions,
        edges,
        num_input: index_u32(inst.points.len()),
    })
}

/// `verifySolution(instanceJson, solutionJson) -> Report` (plain object, snake_case keys as in
/// the verifier: `instance_uid, valid, steiner_points, triangles, obtuse_triangles, obtuse,
/// errors`). Throws when a file cannot be parsed.
#[wasm_bindgen(js_name = verifySolution)]
pub fn verify_solution_js(instance_json: &str, solution_json: &str) -> Result<JsValue, JsError> {
    let out = verify_core(instance_json, solution_json).map_err(|e| JsError::new(&e))?;
    to_js(&out.report)
}

/// `verifyAndDraw(instanceJson, solutionJson) -> {report, positions: Float64Array,
/// edges: Uint32Array, numInput}`: the verifier's report plus the solution's geometry.
#[wasm_bindgen(js_name = verifyAndDraw)]
pub fn verify_and_draw_js(instance_json: &str, solution_json: &str) -> Result<JsValue, JsError> {
    let out = verify_core(instance_json, solution_json).map_err(|e| JsError::new(&e))?;
    let obj = js_sys::Object::new();
    set(&obj, "report", &to_js(&out.report)?)?;
    set(
        &obj,
        "positions",
        &js_sys::Float64Array::from(&out.positions[..]).into(),
    )?;
    set(
        &obj,
        "edges",
        &js_sys::Uint32Array::from(&out.edges[..]).into(),
    )?;
    set(&obj, "numInput", &JsValue::from(out.num_input))?;
    Ok(obj.into())
}

// ---------------------------------------------------------------------------------------------
// Solver

/// Options object accepted by `new Solver(json, options)`; every key is optional.
#[derive(Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsSolverOptions {
    pub seed: Option<u64>,
    pub time_limit_ms: Option<f64>,
    pub max_steps: Option<u64>,
}

impl JsSolverOptions {
    pub fn to_options(&self) -> Result<SolverOptions, String> {
        let mut opts = SolverOptions::default();
        if let Some(seed) = self.seed {
            opts.seed = seed;
        }
        if let Some(t) = self.time_limit_ms {
            if !t.is_finite() || t <= 0.0 {
                return Err(format!("timeLimitMs must be a positive number, got {t}"));
            }
            opts.time_limit_ms = t;
        }
        if self.max_steps.is_some() {
            opts.max_steps = self.max_steps;
        }
        Ok(opts)
    }
}

/// Progress as the UI sees it (camelCase keys).
#[derive(Debug, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct OutProgress<'a> {
    pub phase: &'a Phase,
    pub steiner: usize,
    pub obtuse: usize,
    pub best_steiner: Option<usize>,
    pub elapsed_ms: f64,
    pub steps: u64,
    pub first_feasible_ms: Option<f64>,
    pub done: bool,
}

impl<'a> From<&'a Progress> for OutProgress<'a> {
    fn from(p: &'a Progress) -> Self {
        OutProgress {
            phase: &p.phase,
            steiner: p.steiner,
            obtuse: p.obtuse,
            best_steiner: p.best_steiner,
            elapsed_ms: p.elapsed_ms,
            steps: p.steps,
            first_feasible_ms: p.first_feasible_ms,
            done: p.done,
        }
    }
}

/// Wall clock of the worker: `performance.now()` when available, else `Date.now()`.
struct JsClock {
    now: Option<js_sys::Function>,
    performance: JsValue,
}

impl JsClock {
    fn new() -> JsClock {
        let performance =
            js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
                .unwrap_or(JsValue::UNDEFINED);
        let now = if performance.is_object() {
            js_sys::Reflect::get(&performance, &JsValue::from_str("now"))
                .ok()
                .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        } else {
            None
        };
        JsClock { now, performance }
    }
}

impl Clock for JsClock {
    fn now_ms(&self) -> f64 {
        if let Some(f) = &self.now
            && let Some(t) = f.call0(&self.performance).ok().and_then(|v| v.as_f64())
        {
            return t;
        }
        js_sys::Date::now()
    }
}

/// Builds a session from an instance file and parsed options.
pub fn new_session_core(instance_json: &str, opts: &JsSolverOptions) -> Result<Session, String> {
    let inst = parse_instance(instance_json).map_err(|e| e.to_string())?;
    let options = opts.to_options()?;
    Session::new(&inst, options).map_err(|e| format!("solver: {e}"))
}

/// Stateful solver handle: `new Solver(instanceJson, {seed, timeLimitMs, maxSteps})`.
#[wasm_bindgen]
pub struct Solver {
    session: Session,
    clock: JsClock,
}

#[wasm_bindgen]
impl Solver {
    #[wasm_bindgen(constructor)]
    pub fn new(instance_json: &str, options: JsValue) -> Result<Solver, JsError> {
        let opts: JsSolverOptions = if options.is_undefined() || options.is_null() {
            JsSolverOptions::default()
        } else {
            serde_wasm_bindgen::from_value(options)
                .map_err(|e| JsError::new(&format!("solver options: {e}")))?
        };
        let session = new_session_core(instance_json, &opts).map_err(|e| JsError::new(&e))?;
        Ok(Solver {
            session,
            clock: JsClock::new(),
        })
    }

    /// Works for about `sliceMs` milliseconds (or until done) and returns the progress.
    pub fn step(&mut self, slice_ms: f64) -> Result<JsValue, JsError> {
        let p = self.session.step(&self.clock, slice_ms.max(0.0));
        to_js(&OutProgress::from(&p))
    }

    /// Performs `n` deterministic units of work (independent of the clock).
    #[wasm_bindgen(js_name = stepUnits)]
    pub fn step_units(&mut self, n: u32) -> Result<JsValue, JsError> {
        let p = self.session.step_units(u64::from(n));
        to_js(&OutProgress::from(&p))
    }

    pub fn progress(&self) -> Result<JsValue, JsError> {
        let p = self.session.progress();
        to_js(&OutProgress::from(&p))
    }

    /// `{positions: Float64Array, triangles: Uint32Array, obtuse: Uint8Array,
    /// constrainedEdges: Uint32Array, numInput, changed: Uint32Array}`.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        let s = self.session.snapshot();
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

    /// The best solution so far in the official JSON format, or `undefined` before the first one.
    #[wasm_bindgen(js_name = bestSolutionJson)]
    pub fn best_solution_json(&self) -> Option<String> {
        self.session.best_solution().map(|s| solution_to_json(&s))
    }

    /// Ends the search; the best solution stays available.
    pub fn stop(&mut self) {
        self.session.stop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: &str = r#"{"instance_uid": "t_square", "num_points": 4,
        "points_x": [0, 4, 4, 0], "points_y": [0, 0, 4, 4],
        "region_boundary": [0, 1, 2, 3], "num_constraints": 0, "additional_constraints": []}"#;

    const SQUARE_SOLUTION: &str = r#"{"content_type": "CG_SHOP_2025_Solution",
        "instance_uid": "t_square", "steiner_points_x": [], "steiner_points_y": [],
        "edges": [[0, 2]], "meta": {}}"#;

    #[test]
    fn parse_instance_gives_flat_drawing_arrays() {
        let out = parse_instance_core(SQUARE).expect("valid instance");
        assert_eq!(out.uid, "t_square");
        assert_eq!(out.points, vec![0.0, 0.0, 4.0, 0.0, 4.0, 4.0, 0.0, 4.0]);
        assert_eq!(out.boundary, vec![0, 1, 2, 3]);
        assert!(out.constraints.is_empty());
    }

    #[test]
    fn parse_instance_reports_bad_input() {
        let err = parse_instance_core("{not json").unwrap_err();
        assert!(!err.is_empty());
        let err = parse_instance_core(&SQUARE.replace("[0, 1, 2, 3]", "[0, 1, 2, 9]")).unwrap_err();
        assert!(err.contains('9'), "error should name the bad index: {err}");
    }

    #[test]
    fn verify_core_accepts_a_valid_triangulation() {
        let out = verify_core(SQUARE, SQUARE_SOLUTION).expect("parsable");
        assert!(out.report.valid, "{:?}", out.report.errors);
        assert_eq!(out.report.triangles, 2);
        assert_eq!(out.report.obtuse_triangles, 0);
        assert_eq!(out.num_input, 4);
        assert_eq!(out.edges, vec![0, 2]);
        assert_eq!(out.positions.len(), 8);
    }

    #[test]
    fn verify_core_reports_a_missing_diagonal() {
        let broken = SQUARE_SOLUTION.replace("[[0, 2]]", "[]");
        let out = verify_core(SQUARE, &broken).expect("parsable");
        assert!(!out.report.valid);
        assert!(!out.report.errors.is_empty());
    }

    #[test]
    fn verify_core_names_the_unreadable_file() {
        let err = verify_core(SQUARE, "[]").unwrap_err();
        assert!(err.starts_with("solution:"), "{err}");
        let err = verify_core("{}", SQUARE_SOLUTION).unwrap_err();
        assert!(err.starts_with("instance:"), "{err}");
    }

    #[test]
    fn options_are_checked() {
        let o = JsSolverOptions {
            seed: Some(7),
            time_limit_ms: Some(250.0),
            max_steps: None,
        };
        let opts = o.to_options().unwrap();
        assert_eq!(opts.seed, 7);
        assert_eq!(opts.time_limit_ms, 250.0);
        let bad = JsSolverOptions {
            time_limit_ms: Some(-1.0),
            ..Default::default()
        };
        assert!(bad.to_options().is_err());
    }

    #[test]
    fn session_solves_the_square_deterministically() {
        let opts = JsSolverOptions {
            seed: Some(1),
            time_limit_ms: None,
            max_steps: Some(5_000),
        };
        let mut a = new_session_core(SQUARE, &opts).expect("session");
        let mut b = new_session_core(SQUARE, &opts).expect("session");
        let mut pa = a.step_units(1);
        let mut pb = b.step_units(1);
        for _ in 0..10_000 {
            if pa.done {
                break;
            }
            pa = a.step_units(100);
            pb = b.step_units(100);
        }
        assert_eq!(pa.steiner, pb.steiner);
        assert_eq!(pa.obtuse, pb.obtuse);
        let sol = a.best_solution().expect("a solution for a square");
        let json = solution_to_json(&sol);
        let checked = verify_core(SQUARE, &json).expect("parsable");
        assert!(checked.report.valid, "{:?}", checked.report.errors);
        assert_eq!(checked.report.obtuse_triangles, 0);
        let snap = a.snapshot();
        assert_eq!(snap.num_input, 4);
        assert_eq!(snap.triangles.len() % 3, 0);
        assert_eq!(snap.obtuse.len() * 3, snap.triangles.len());
    }
}
