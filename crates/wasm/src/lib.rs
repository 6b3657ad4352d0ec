//! WebAssembly bindings for the browser worker: instance parsing, the exact verifier and a
//! stateful solver handle.
//!
//! The crate is deliberately thin. Every export has a pure-Rust core (`*_core` functions and the
//! `Out*` structs) that is unit-tested on the host; the `#[wasm_bindgen]` wrappers only convert to
//! JS values. Exact numbers cross the boundary as strings (solution JSON, `Location.x/y`), drawing
//! data as typed arrays (`Float64Array` positions, `Uint32Array` indices, `Uint8Array` flags).
//! Record-like values are serialized with `serde_wasm_bindgen`'s JSON-compatible serializer, so
//! they are plain objects with camelCase keys that survive `JSON.stringify` and `postMessage`.

use nonobtuse_exact::{
    AngleClass, Orientation, Point, SegmentPosition, angle_at, on_segment, orient,
};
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
    /// The solution's triangles (3 CCW point indices each), only when the report is valid.
    pub triangles: Vec<u32>,
    /// Per triangle corner (same order as `triangles`): the exact angle class,
    /// 0 acute, 1 right, 2 obtuse (sign of the dot product, `nonobtuse_exact::angle_at`).
    pub angles: Vec<u8>,
    /// Per triangle edge k = (corner k, corner k+1): 0 interior, 1 on the region boundary,
    /// 2 on a constraint segment (exact: both ends on the closed segment).
    pub edge_kinds: Vec<u8>,
}

pub const EDGE_INTERIOR: u8 = 0;
pub const EDGE_BOUNDARY: u8 = 1;
pub const EDGE_CONSTRAINT: u8 = 2;

fn angle_code(c: AngleClass) -> u8 {
    match c {
        AngleClass::Acute => 0,
        AngleClass::Right => 1,
        AngleClass::Obtuse => 2,
    }
}

/// Lower half-plane test for the angular order around a centre: 0 for directions in
/// [0°, 180°), 1 for [180°, 360°). Exact comparisons only.
fn half(centre: &Point, p: &Point) -> u8 {
    if p.y() > centre.y() || (p.y() == centre.y() && p.x() > centre.x()) {
        0
    } else {
        1
    }
}

/// Boundary and constraint segments of an instance as (a, b, kind).
fn segments_of(inst: &Instance) -> Vec<(usize, usize, u8)> {
    let b = &inst.boundary;
    let mut segments: Vec<(usize, usize, u8)> = (0..b.len())
        .map(|i| (b[i], b[(i + 1) % b.len()], EDGE_BOUNDARY))
        .collect();
    segments.extend(
        inst.constraints
            .iter()
            .map(|c| (c[0], c[1], EDGE_CONSTRAINT)),
    );
    segments
}

/// For every point, the segments (indices into `segments`) whose closed segment it lies on.
/// Exact; a float bounding-box test only skips segments (rounding to f64 is monotone, so a
/// point inside the exact box is inside the rounded box).
fn membership(
    inst: &Instance,
    points: &[Point],
    segments: &[(usize, usize, u8)],
) -> Vec<Vec<usize>> {
    let boxes: Vec<[f64; 4]> = segments
        .iter()
        .map(|s| {
            let (ax, ay) = inst.points[s.0].to_f64();
            let (bx, by) = inst.points[s.1].to_f64();
            [ax.min(bx), ay.min(by), ax.max(bx), ay.max(by)]
        })
        .collect();
    points
        .iter()
        .map(|p| {
            let (x, y) = p.to_f64();
            segments
                .iter()
                .enumerate()
                .filter(|(k, s)| {
                    let b = &boxes[*k];
                    x >= b[0]
                        && x <= b[2]
                        && y >= b[1]
                        && y <= b[3]
                        && on_segment(p, &inst.points[s.0], &inst.points[s.1])
                            != SegmentPosition::Off
                })
                .map(|(k, _)| k)
                .collect()
        })
        .collect()
}

/// The edges of a solution's planar graph as the verifier builds it: every boundary and
/// constraint segment split at the points on it, plus the solution's other edges (an edge
/// along a segment is covered by the segment's pieces).
fn graph_edges(
    points: &[Point],
    sol_edges: &[[usize; 2]],
    segments: &[(usize, usize, u8)],
    on: &[Vec<usize>],
) -> Vec<[usize; 2]> {
    let mut out = Vec::new();
    for k in 0..segments.len() {
        let mut chain: Vec<usize> = (0..points.len()).filter(|&p| on[p].contains(&k)).collect();
        chain.sort_by(|&a, &b| {
            points[a]
                .x()
                .cmp(points[b].x())
                .then_with(|| points[a].y().cmp(points[b].y()))
        });
        out.extend(chain.windows(2).map(|w| [w[0], w[1]]));
    }
    let n = points.len();
    for e in sol_edges {
        let (a, b) = (e[0], e[1]);
        if a >= n || b >= n || on[a].iter().any(|s| on[b].contains(s)) {
            continue;
        }
        out.push([a, b]);
    }
    out
}

/// The bounded faces of a straight-line graph that are triangles, each once, CCW, found by
/// walking faces with exact angular order (no floats). Edges naming missing points, loops and
/// duplicates are ignored; the caller only uses the result for a verified solution.
pub fn graph_triangles(points: &[Point], edges: &[[usize; 2]]) -> Vec<[u32; 3]> {
    let n = points.len();
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for e in edges {
        let (a, b) = (e[0], e[1]);
        if a >= n || b >= n || a == b {
            continue;
        }
        adj[a].push(b);
        adj[b].push(a);
    }
    for (v, list) in adj.iter_mut().enumerate() {
        list.sort_unstable();
        list.dedup();
        let c = &points[v];
        // CCW angular order around v.
        list.sort_by(|&a, &b| {
            let (ha, hb) = (half(c, &points[a]), half(c, &points[b]));
            ha.cmp(&hb)
                .then_with(|| match orient(c, &points[a], &points[b]) {
                    Orientation::CounterClockwise => std::cmp::Ordering::Less,
                    Orientation::Clockwise => std::cmp::Ordering::Greater,
                    Orientation::Collinear => std::cmp::Ordering::Equal,
                })
        });
    }
    // next(u -> v) = v -> w, w the neighbour of v just clockwise of u: walks the face on the left.
    let next = |u: usize, v: usize| -> Option<usize> {
        let list = &adj[v];
        let i = list.iter().position(|&x| x == u)?;
        Some(list[(i + list.len() - 1) % list.len()])
    };
    let mut out = Vec::new();
    for a in 0..n {
        for &b in &adj[a] {
            // Report each triangle once, from its smallest vertex.
            if b < a {
                continue;
            }
            let Some(c) = next(a, b) else { continue };
            if c < a || c == b {
                continue;
            }
            if next(b, c) != Some(a) || next(c, a) != Some(b) {
                continue;
            }
            if orient(&points[a], &points[b], &points[c]) != Orientation::CounterClockwise {
                continue;
            }
            out.push([a as u32, b as u32, c as u32]);
        }
    }
    out.sort_unstable();
    out
}

/// A solution's triangles (CCW) with exact per-corner angle classes and per-edge kinds.
/// `points` are the input points followed by the Steiner points.
pub fn solution_triangles(
    inst: &Instance,
    points: &[Point],
    sol_edges: &[[usize; 2]],
) -> (Vec<[u32; 3]>, Vec<u8>, Vec<u8>) {
    let segments = segments_of(inst);
    let on = membership(inst, points, &segments);
    let triangles = graph_triangles(points, &graph_edges(points, sol_edges, &segments, &on));
    let mut angles = Vec::with_capacity(triangles.len() * 3);
    let mut kinds = Vec::with_capacity(triangles.len() * 3);
    for t in &triangles {
        let v = [t[0] as usize, t[1] as usize, t[2] as usize];
        for k in 0..3 {
            let (prev, here, next) = (v[(k + 2) % 3], v[k], v[(k + 1) % 3]);
            angles.push(angle_code(angle_at(
                &points[prev],
                &points[here],
                &points[next],
            )));
            let (p, q) = (v[k], v[(k + 1) % 3]);
            let kind = on[p]
                .iter()
                .filter(|s| on[q].contains(s))
                .map(|&s| segments[s].2)
                .min()
                .unwrap_or(EDGE_INTERIOR);
            kinds.push(kind);
        }
    }
    (triangles, angles, kinds)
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
    let (mut triangles, mut angles, mut edge_kinds) = (Vec::new(), Vec::new(), Vec::new());
    if report.valid {
        let all: Vec<Point> = inst
            .points
            .iter()
            .chain(sol.steiner.iter())
            .cloned()
            .collect();
        let (tris, a, k) = solution_triangles(&inst, &all, &sol.edges);
        triangles = tris.iter().flatten().copied().collect();
        (angles, edge_kinds) = (a, k);
    }
    Ok(OutVerification {
        report,
        positions,
        edges,
        num_input: index_u32(inst.points.len()),
        triangles,
        angles,
        edge_kinds,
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
/// edges: Uint32Array, numInput, triangles: Uint32Array, angles: Uint8Array,
/// edgeKinds: Uint8Array}`: the verifier's report plus the solution's geometry; for a valid
/// solution also its triangles with exact angle classes and edge kinds (see `OutVerification`).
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
    set(
        &obj,
        "triangles",
        &js_sys::Uint32Array::from(&out.triangles[..]).into(),
    )?;
    set(
        &obj,
        "angles",
        &js_sys::Uint8Array::from(&out.angles[..]).into(),
    )?;
    set(
        &obj,
        "edgeKinds",
        &js_sys::Uint8Array::from(&out.edge_kinds[..]).into(),
    )?;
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

/// Builds a warm-started session: the search starts from `solution_json` (improving it, or
/// first repairing its obtuse triangles). Errors say what does not fit and where.
pub fn session_from_solution_core(
    instance_json: &str,
    solution_json: &str,
    opts: &JsSolverOptions,
) -> Result<Session, String> {
    let inst = parse_instance(instance_json).map_err(|e| format!("instance: {e}"))?;
    let sol = parse_solution(solution_json).map_err(|e| format!("solution: {e}"))?;
    let options = opts.to_options()?;
    Session::from_solution(&inst, &sol, options).map_err(|e| format!("solver: {e}"))
}

fn options_from_js(options: JsValue) -> Result<JsSolverOptions, JsError> {
    if options.is_undefined() || options.is_null() {
        Ok(JsSolverOptions::default())
    } else {
        serde_wasm_bindgen::from_value(options)
            .map_err(|e| JsError::new(&format!("solver options: {e}")))
    }
}

/// Stateful solver handle: `new Solver(instanceJson, {seed, timeLimitMs, maxSteps})`, or
/// `Solver.fromSolution(instanceJson, solutionJson, options)` to start from a solution.
#[wasm_bindgen]
pub struct Solver {
    session: Session,
    clock: JsClock,
}

#[wasm_bindgen]
impl Solver {
    #[wasm_bindgen(constructor)]
    pub fn new(instance_json: &str, options: JsValue) -> Result<Solver, JsError> {
        let opts = options_from_js(options)?;
        let session = new_session_core(instance_json, &opts).map_err(|e| JsError::new(&e))?;
        Ok(Solver {
            session,
            clock: JsClock::new(),
        })
    }

    /// Warm start: a session that continues from the given solution (official JSON).
    #[wasm_bindgen(js_name = fromSolution)]
    pub fn from_solution(
        instance_json: &str,
        solution_json: &str,
        options: JsValue,
    ) -> Result<Solver, JsError> {
        let opts = options_from_js(options)?;
        let session = session_from_solution_core(instance_json, solution_json, &opts)
            .map_err(|e| JsError::new(&e))?;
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
    fn verify_core_lists_triangles_with_exact_angles_and_edge_kinds() {
        let out = verify_core(SQUARE, SQUARE_SOLUTION).expect("parsable");
        // The diagonal 0-2 splits the square into (0, 1, 2) and (0, 2, 3), both CCW.
        assert_eq!(out.triangles, vec![0, 1, 2, 0, 2, 3]);
        // Corners 0, 1, 2 of (0, 1, 2): 45°, 90°, 45°; of (0, 2, 3): 45°, 45°, 90°.
        assert_eq!(out.angles, vec![0, 1, 0, 0, 0, 1]);
        // Edges (0,1) (1,2) boundary, (2,0) interior; (0,2) interior, (2,3) (3,0) boundary.
        assert_eq!(out.edge_kinds, vec![1, 1, 0, 0, 1, 1]);
    }

    #[test]
    fn triangles_see_constraints_and_obtuse_corners() {
        // A 4x2 rectangle with a constraint from (0,0) to (4,2) split by the Steiner point (2,1);
        // the triangle (0,0) (4,0) (2,1) has an obtuse corner at (2,1).
        let inst = r#"{"instance_uid": "t_rect", "num_points": 4,
            "points_x": [0, 4, 4, 0], "points_y": [0, 0, 2, 2],
            "region_boundary": [0, 1, 2, 3], "num_constraints": 1, "additional_constraints": [[0, 2]]}"#;
        let sol = r#"{"content_type": "CG_SHOP_2025_Solution", "instance_uid": "t_rect",
            "steiner_points_x": [2], "steiner_points_y": [1],
            "edges": [[0, 4], [4, 2], [1, 4], [3, 4]], "meta": {}}"#;
        let out = verify_core(inst, sol).expect("parsable");
        assert!(out.report.valid, "{:?}", out.report.errors);
        assert_eq!(out.triangles.len(), 12);
        let tris: Vec<&[u32]> = out.triangles.chunks(3).collect();
        let bottom = tris
            .iter()
            .position(|t| *t == [0, 1, 4])
            .expect("triangle (0, 1, 4)");
        assert_eq!(&out.angles[3 * bottom..3 * bottom + 3], &[0, 0, 2]);
        assert_eq!(&out.edge_kinds[3 * bottom..3 * bottom + 3], &[1, 0, 2]);
        let obtuse = out.angles.iter().filter(|&&a| a == 2).count();
        assert_eq!(obtuse, out.report.obtuse_triangles);
    }

    /// Every valid fixture solution: the triangles found by the face walk are as many as the
    /// verifier counted, their obtuse corners match its obtuse count, the areas add up to the
    /// region's, and every boundary segment is split into exactly as many boundary edges as
    /// there are points on the boundary.
    #[test]
    fn fixture_solutions_triangles_agree_with_the_verifier() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
        let pairs = [
            (
                "cgshop2025_examples_ortho_10_ff68423e",
                "cgshop2025_examples_ortho_10_ff68423e",
            ),
            (
                "cgshop2025_examples_point-set_40_16c501a5",
                "cgshop2025_examples_point-set_40_16c501a5",
            ),
            (
                "cgshop2025_examples_simple-polygon-exterior_10_34daa0f6",
                "cgshop2025_examples_simple-polygon-exterior_10_34daa0f6",
            ),
            (
                "cgshop2025_examples_simple-polygon_100_3b35441e",
                "cgshop2025_examples_simple-polygon_100_3b35441e",
            ),
            ("fixture-constrained", "valid-constrained-obtuse"),
            ("fixture-rect", "valid-rect-thirds-7-3"),
            ("fixture-rect", "valid-rect-thirds-listed-boundary"),
            ("fixture-square", "valid-square-center-right-triangles"),
            ("grid-1000", "grid-1000"),
        ];
        for (i, s) in pairs {
            let inst =
                std::fs::read_to_string(dir.join(format!("instances/{i}.instance.json"))).unwrap();
            let sol =
                std::fs::read_to_string(dir.join(format!("solutions/{s}.solution.json"))).unwrap();
            let out = verify_core(&inst, &sol).expect("parsable");
            assert!(out.report.valid, "{s}: {:?}", out.report.errors);
            assert_eq!(
                out.triangles.len() / 3,
                out.report.triangles,
                "{s}: triangle count"
            );
            let obtuse = out.angles.chunks(3).filter(|c| c.contains(&2)).count();
            assert_eq!(obtuse, out.report.obtuse_triangles, "{s}: obtuse triangles");
            assert!(
                out.angles
                    .chunks(3)
                    .all(|c| c.iter().filter(|&&a| a == 2).count() <= 1)
            );
            let instance = parse_instance(&inst).unwrap();
            let solution = parse_solution(&sol).unwrap();
            let pts: Vec<Point> = instance
                .points
                .iter()
                .chain(solution.steiner.iter())
                .cloned()
                .collect();
            let mut area = nonobtuse_exact::BigRational::from_integer(0.into());
            for t in out.triangles.chunks(3) {
                let tri = [
                    pts[t[0] as usize].clone(),
                    pts[t[1] as usize].clone(),
                    pts[t[2] as usize].clone(),
                ];
                area += nonobtuse_exact::polygon_area2(&tri);
            }
            let region: Vec<Point> = instance
                .boundary
                .iter()
                .map(|&b| instance.points[b].clone())
                .collect();
            assert_eq!(
                area,
                nonobtuse_exact::polygon_area2(&region),
                "{s}: triangles tile the region"
            );
            // Each boundary piece borders exactly one triangle.
            let boundary_edges = out
                .edge_kinds
                .iter()
                .filter(|&&k| k == EDGE_BOUNDARY)
                .count();
            let on_boundary = pts
                .iter()
                .filter(|p| {
                    (0..region.len()).any(|k| {
                        on_segment(p, &region[k], &region[(k + 1) % region.len()])
                            != SegmentPosition::Off
                    })
                })
                .count();
            assert_eq!(boundary_edges, on_boundary, "{s}: boundary pieces");
        }
    }

    #[test]
    fn an_invalid_solution_has_no_triangles() {
        let broken = SQUARE_SOLUTION.replace("[[0, 2]]", "[]");
        let out = verify_core(SQUARE, &broken).expect("parsable");
        assert!(out.triangles.is_empty() && out.angles.is_empty() && out.edge_kinds.is_empty());
    }

    #[test]
    fn warm_start_continues_from_a_solution_and_explains_a_bad_one() {
        let opts = JsSolverOptions {
            seed: Some(3),
            time_limit_ms: None,
            max_steps: Some(2_000),
        };
        let mut s = session_from_solution_core(SQUARE, SQUARE_SOLUTION, &opts).expect("warm start");
        let p = s.progress();
        assert_eq!(p.obtuse, 0);
        assert_eq!(p.steiner, 0);
        let p = s.step_units(50);
        assert_eq!(
            p.obtuse, 0,
            "a non-obtuse start stays non-obtuse in the best solution"
        );
        let best = s.best_solution().expect("the start is a solution");
        let checked = verify_core(SQUARE, &solution_to_json(&best)).expect("parsable");
        assert!(checked.report.valid && checked.report.obtuse_triangles == 0);
        let other = SQUARE_SOLUTION.replace("\"t_square\"", "\"other\"");
        let err = session_from_solution_core(SQUARE, &other, &opts)
            .err()
            .expect("a solution of another instance is refused");
        assert!(err.contains("other"), "{err}");
        let far = SQUARE_SOLUTION
            .replace("\"steiner_points_x\": []", "\"steiner_points_x\": [9]")
            .replace("\"steiner_points_y\": []", "\"steiner_points_y\": [9]");
        let err = session_from_solution_core(SQUARE, &far, &opts)
            .err()
            .expect("a Steiner point outside is refused");
        assert!(err.contains("outside"), "{err}");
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
