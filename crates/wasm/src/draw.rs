//! Instances and verified solutions as drawing data: flat float positions and index arrays,
//! and for a valid solution the verifier's own triangles with exact angle classes and edge
//! kinds (`nonobtuse_verify::verify_traced`). Nothing is computed here.

use nonobtuse_exact::AngleClass;
use nonobtuse_model::{Instance, ModelError, parse_instance, parse_solution};
use nonobtuse_verify::{EdgeKind, Report, verify_traced};
use wasm_bindgen::prelude::*;

use crate::{js_error, set, to_js};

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

fn xy(points: impl Iterator<Item = (f64, f64)>) -> Vec<f64> {
    points.flat_map(|(x, y)| [x, y]).collect()
}

fn instance_out(inst: &Instance) -> OutInstance {
    OutInstance {
        uid: inst.uid.clone(),
        warnings: inst.warnings.clone(),
        points: xy(inst.points.iter().map(|p| p.to_f64())),
        boundary: inst.boundary.iter().map(|&i| index_u32(i)).collect(),
        constraints: inst
            .constraints
            .iter()
            .flat_map(|c| [index_u32(c[0]), index_u32(c[1])])
            .collect(),
    }
}

/// Parses and validates an instance file; the error says what is wrong and where.
pub fn parse_instance_core(json: &str) -> Result<OutInstance, ModelError> {
    parse_instance(json).map(|inst| instance_out(&inst))
}

/// `parseInstance(json) -> {uid, warnings, points: Float64Array, boundary: Uint32Array,
/// constraints: Uint32Array}`; throws an `Error` naming the problem on bad input.
#[wasm_bindgen(js_name = parseInstance)]
pub fn parse_instance_js(json: &str) -> Result<JsValue, JsError> {
    let out = parse_instance_core(json).map_err(js_error)?;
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

/// Which file of a verification request could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("instance: {0}")]
    Instance(#[source] ModelError),
    #[error("solution: {0}")]
    Solution(#[source] ModelError),
}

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
    /// Per triangle corner: [`ANGLE_ACUTE`], [`ANGLE_RIGHT`] or [`ANGLE_OBTUSE`] (exact).
    pub angles: Vec<u8>,
    /// Per triangle edge k = (corner k, corner k+1): [`EDGE_INTERIOR`], [`EDGE_BOUNDARY`] or
    /// [`EDGE_CONSTRAINT`].
    pub edge_kinds: Vec<u8>,
}

pub const ANGLE_ACUTE: u8 = 0;
pub const ANGLE_RIGHT: u8 = 1;
pub const ANGLE_OBTUSE: u8 = 2;
pub const EDGE_INTERIOR: u8 = 0;
pub const EDGE_BOUNDARY: u8 = 1;
pub const EDGE_CONSTRAINT: u8 = 2;

fn angle_code(c: AngleClass) -> u8 {
    match c {
        AngleClass::Acute => ANGLE_ACUTE,
        AngleClass::Right => ANGLE_RIGHT,
        AngleClass::Obtuse => ANGLE_OBTUSE,
    }
}

fn edge_code(k: EdgeKind) -> u8 {
    match k {
        EdgeKind::Interior => EDGE_INTERIOR,
        EdgeKind::Boundary => EDGE_BOUNDARY,
        EdgeKind::Constraint => EDGE_CONSTRAINT,
    }
}

/// Parses both files and runs the exact verifier. `Err` only when a file cannot be read at all
/// (syntax or schema); every geometric problem is an `Issue` in the report.
pub fn verify_core(instance_json: &str, solution_json: &str) -> Result<OutVerification, ReadError> {
    let inst = parse_instance(instance_json).map_err(ReadError::Instance)?;
    let sol = parse_solution(solution_json).map_err(ReadError::Solution)?;
    let (report, traced) = verify_traced(&inst, &sol);
    let traced = traced.unwrap_or_default();
    Ok(OutVerification {
        report,
        positions: xy(inst
            .points
            .iter()
            .chain(sol.steiner.iter())
            .map(|p| p.to_f64())),
        edges: sol
            .edges
            .iter()
            .flat_map(|e| [index_u32(e[0]), index_u32(e[1])])
            .collect(),
        num_input: index_u32(inst.points.len()),
        triangles: traced
            .triangles
            .iter()
            .flatten()
            .map(|&i| index_u32(i))
            .collect(),
        angles: traced
            .angles
            .iter()
            .flatten()
            .map(|&a| angle_code(a))
            .collect(),
        edge_kinds: traced
            .edges
            .iter()
            .flatten()
            .map(|&k| edge_code(k))
            .collect(),
    })
}

/// `verifySolution(instanceJson, solutionJson) -> Report` (plain object, snake_case keys as in
/// the verifier). Throws when a file cannot be parsed.
#[wasm_bindgen(js_name = verifySolution)]
pub fn verify_solution_js(instance_json: &str, solution_json: &str) -> Result<JsValue, JsError> {
    let out = verify_core(instance_json, solution_json).map_err(js_error)?;
    to_js(&out.report)
}

/// `verifyAndDraw(instanceJson, solutionJson) -> {report, positions: Float64Array,
/// edges: Uint32Array, numInput, triangles: Uint32Array, angles: Uint8Array,
/// edgeKinds: Uint8Array}` (see [`OutVerification`]).
#[wasm_bindgen(js_name = verifyAndDraw)]
pub fn verify_and_draw_js(instance_json: &str, solution_json: &str) -> Result<JsValue, JsError> {
    let out = verify_core(instance_json, solution_json).map_err(js_error)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const SQUARE: &str = r#"{"instance_uid": "t_square", "num_points": 4,
        "points_x": [0, 4, 4, 0], "points_y": [0, 0, 4, 4],
        "region_boundary": [0, 1, 2, 3], "num_constraints": 0, "additional_constraints": []}"#;

    pub(crate) const SQUARE_SOLUTION: &str = r#"{"content_type": "CG_SHOP_2025_Solution",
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
        assert!(
            !parse_instance_core("{not json")
                .unwrap_err()
                .to_string()
                .is_empty()
        );
        let err = parse_instance_core(&SQUARE.replace("[0, 1, 2, 3]", "[0, 1, 2, 9]")).unwrap_err();
        assert!(
            err.to_string().contains('9'),
            "error should name the bad index: {err}"
        );
    }

    #[test]
    fn verify_core_flattens_the_verifiers_triangles() {
        let out = verify_core(SQUARE, SQUARE_SOLUTION).expect("parsable");
        assert!(out.report.valid, "{:?}", out.report.errors);
        assert_eq!(out.report.triangles, 2);
        assert_eq!(out.num_input, 4);
        assert_eq!(out.edges, vec![0, 2]);
        assert_eq!(out.positions.len(), 8);
        // (0, 1, 2) and (0, 2, 3): corners 45°, 90°, 45° and 45°, 45°, 90°.
        assert_eq!(out.triangles, vec![0, 1, 2, 0, 2, 3]);
        assert_eq!(out.angles, vec![0, 1, 0, 0, 0, 1]);
        assert_eq!(out.edge_kinds, vec![1, 1, 0, 0, 1, 1]);
    }

    #[test]
    fn an_invalid_solution_has_a_report_and_no_triangles() {
        let broken = SQUARE_SOLUTION.replace("[[0, 2]]", "[]");
        let out = verify_core(SQUARE, &broken).expect("parsable");
        assert!(!out.report.valid && !out.report.errors.is_empty());
        assert!(out.triangles.is_empty() && out.angles.is_empty() && out.edge_kinds.is_empty());
    }

    #[test]
    fn verify_core_names_the_unreadable_file() {
        let err = verify_core(SQUARE, "[]").unwrap_err();
        assert!(
            matches!(err, ReadError::Solution(_)) && err.to_string().starts_with("solution:"),
            "{err}"
        );
        let err = verify_core("{}", SQUARE_SOLUTION).unwrap_err();
        assert!(
            matches!(err, ReadError::Instance(_)) && err.to_string().starts_with("instance:"),
            "{err}"
        );
    }
}
