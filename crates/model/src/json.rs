//! Reading and writing the official JSON formats.
//!
//! Coordinates are read from their raw JSON text so that integers of any length stay exact:
//! a JSON integer, or a string in the official `"p"` / `"p/q"` syntax. JSON floats (`1.5`,
//! `1e3`) are refused: they are not exact and the official schema does not allow them.

use nonobtuse_exact::{BigRational, Point, format_rational, parse_rational};
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive};
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;

use crate::error::ModelError;
use crate::limits::{MAX_EDGES, MAX_JSON_BYTES, MAX_POINTS};
use crate::{Instance, Solution, validate_instance};

/// The `content_type` of every solution file.
pub const CONTENT_TYPE: &str = "CG_SHOP_2025_Solution";

/// Largest integer that JSON readers in JavaScript keep exact (2^53).
const SAFE_INT: i64 = 1 << 53;

fn from_serde(e: serde_json::Error) -> ModelError {
    let full = e.to_string();
    let message = match full.rsplit_once(" at line ") {
        Some((m, _)) => m.to_string(),
        None => full,
    };
    let (line, column) = (e.line(), e.column());
    match e.classify() {
        serde_json::error::Category::Data => ModelError::Schema {
            line,
            column,
            message,
        },
        _ => ModelError::Syntax {
            line,
            column,
            message,
        },
    }
}

fn shorten(s: &str) -> String {
    const MAX: usize = 40;
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(MAX).collect::<String>())
    }
}

/// One coordinate from its raw JSON text.
fn read_number(
    raw: &RawValue,
    field: &'static str,
    index: usize,
) -> Result<BigRational, ModelError> {
    let text = raw.get().trim();
    let err = |message: String| ModelError::Number {
        field,
        index,
        message,
    };
    if text.starts_with('"') {
        let s: String = serde_json::from_str(text).map_err(|e| err(e.to_string()))?;
        return parse_rational(&s).map_err(|e| err(format!("{e} in {:?}", shorten(&s))));
    }
    let digits = text.strip_prefix('-').unwrap_or(text);
    if !digits.is_empty() && digits.bytes().all(|c| c.is_ascii_digit()) {
        return parse_rational(text).map_err(|e| err(e.to_string()));
    }
    if text
        .bytes()
        .next()
        .is_some_and(|c| c == b'-' || c.is_ascii_digit())
    {
        return Err(err(format!(
            "{} is not an exact coordinate: write an integer or a \"p/q\" string",
            shorten(text)
        )));
    }
    Err(err(format!(
        "expected an integer or a \"p/q\" string, found {}",
        shorten(text)
    )))
}

fn read_coords(
    xs: &[&RawValue],
    ys: &[&RawValue],
    fx: &'static str,
    fy: &'static str,
) -> Result<Vec<Point>, ModelError> {
    if xs.len() != ys.len() {
        return Err(ModelError::Length {
            field: fy,
            found: ys.len(),
            expected_from: fx,
            expected: xs.len(),
        });
    }
    xs.iter()
        .zip(ys)
        .enumerate()
        .map(|(i, (x, y))| Ok(Point::new(read_number(x, fx, i)?, read_number(y, fy, i)?)))
        .collect()
}

/// A JSON array read with a cap on its length, so a hostile file cannot make us allocate
/// more than the caps in [`crate::limits`] allow (the error names the array and the cap).
struct Capped<T> {
    max: usize,
    what: &'static str,
    _t: std::marker::PhantomData<T>,
}

impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for Capped<T> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "an array of at most {} {}", self.max, self.what)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1024));
        while let Some(item) = seq.next_element()? {
            if out.len() == self.max {
                return Err(serde::de::Error::custom(format!(
                    "more than {} {}: the limit is {}",
                    self.max, self.what, self.max
                )));
            }
            out.push(item);
        }
        Ok(out)
    }
}

fn capped<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
    max: usize,
    what: &'static str,
) -> Result<Vec<T>, D::Error> {
    d.deserialize_seq(Capped {
        max,
        what,
        _t: std::marker::PhantomData,
    })
}

fn capped_points<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    capped(d, MAX_POINTS, "coordinates (points per file)")
}

fn capped_indices<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    capped(d, MAX_EDGES, "entries")
}

/// Refuses text longer than [`MAX_JSON_BYTES`] before parsing it.
fn check_size(json: &str) -> Result<(), ModelError> {
    if json.len() as u64 > MAX_JSON_BYTES {
        return Err(ModelError::TooLarge {
            bytes: json.len() as u64,
            limit: MAX_JSON_BYTES,
        });
    }
    Ok(())
}

#[derive(Deserialize)]
struct RawInstance<'a> {
    instance_uid: String,
    num_points: usize,
    #[serde(borrow, deserialize_with = "capped_points")]
    points_x: Vec<&'a RawValue>,
    #[serde(borrow, deserialize_with = "capped_points")]
    points_y: Vec<&'a RawValue>,
    #[serde(deserialize_with = "capped_indices")]
    region_boundary: Vec<usize>,
    #[serde(default)]
    num_constraints: Option<usize>,
    #[serde(default, deserialize_with = "capped_indices")]
    additional_constraints: Vec<[usize; 2]>,
}

/// Reads an instance without the geometric checks of [`validate_instance`] (syntax, schema,
/// exact integer coordinates and array lengths only). Useful to show an invalid instance.
pub fn parse_instance_unvalidated(json: &str) -> Result<Instance, ModelError> {
    check_size(json)?;
    let raw: RawInstance = serde_json::from_str(json).map_err(from_serde)?;
    if raw.points_x.len() != raw.num_points {
        return Err(ModelError::Length {
            field: "points_x",
            found: raw.points_x.len(),
            expected_from: "num_points",
            expected: raw.num_points,
        });
    }
    let points = read_coords(&raw.points_x, &raw.points_y, "points_x", "points_y")?;
    // Input points are integers by definition; `"p/q"` is for Steiner points only.
    for (i, p) in points.iter().enumerate() {
        if !p.is_integral() {
            let (field, value) = if p.x().is_integer() {
                ("points_y", p.y())
            } else {
                ("points_x", p.x())
            };
            return Err(ModelError::Number {
                field,
                index: i,
                message: format!(
                    "instance coordinates must be integers, found {}",
                    format_rational(value)
                ),
            });
        }
    }
    let mut warnings = Vec::new();
    match raw.num_constraints {
        Some(k) if k != raw.additional_constraints.len() => warnings.push(format!(
            "num_constraints is {k} but additional_constraints has {} entries; using the list",
            raw.additional_constraints.len()
        )),
        None => warnings.push("num_constraints is missing; using the list".to_string()),
        _ => {}
    }
    Ok(Instance {
        uid: raw.instance_uid,
        points,
        boundary: raw.region_boundary,
        constraints: raw.additional_constraints,
        warnings,
    })
}

/// Reads an instance file: syntax, schema, exact coordinates, then [`validate_instance`].
pub fn parse_instance(json: &str) -> Result<Instance, ModelError> {
    let inst = parse_instance_unvalidated(json)?;
    validate_instance(&inst).map_err(ModelError::Invalid)?;
    Ok(inst)
}

#[derive(Deserialize)]
struct RawSolution<'a> {
    #[serde(default)]
    content_type: Option<String>,
    instance_uid: String,
    #[serde(borrow, deserialize_with = "capped_points")]
    steiner_points_x: Vec<&'a RawValue>,
    #[serde(borrow, deserialize_with = "capped_points")]
    steiner_points_y: Vec<&'a RawValue>,
    #[serde(deserialize_with = "capped_indices")]
    edges: Vec<[usize; 2]>,
    #[serde(default)]
    meta: Option<serde_json::Map<String, serde_json::Value>>,
}

/// Reads a solution file: syntax, schema and exact coordinates (no geometry; see the verifier).
pub fn parse_solution(json: &str) -> Result<Solution, ModelError> {
    check_size(json)?;
    let raw: RawSolution = serde_json::from_str(json).map_err(from_serde)?;
    if let Some(ct) = &raw.content_type
        && ct != CONTENT_TYPE
    {
        return Err(ModelError::ContentType { found: ct.clone() });
    }
    let steiner = read_coords(
        &raw.steiner_points_x,
        &raw.steiner_points_y,
        "steiner_points_x",
        "steiner_points_y",
    )?;
    Ok(Solution {
        instance_uid: raw.instance_uid,
        steiner,
        edges: raw.edges,
        meta: raw.meta.unwrap_or_default(),
    })
}

/// A coordinate as written: a plain integer when JavaScript keeps it exact, else a string.
#[derive(Serialize)]
#[serde(untagged)]
enum Coord {
    Int(i64),
    Text(String),
}

fn coord(r: &BigRational) -> Coord {
    if r.denom().is_one()
        && r.numer().abs() <= BigInt::from(SAFE_INT)
        && let Some(v) = r.numer().to_i64()
    {
        return Coord::Int(v);
    }
    Coord::Text(format_rational(r))
}

#[derive(Serialize)]
struct OutInstance<'a> {
    instance_uid: &'a str,
    num_points: usize,
    points_x: Vec<Coord>,
    points_y: Vec<Coord>,
    region_boundary: &'a [usize],
    num_constraints: usize,
    additional_constraints: &'a [[usize; 2]],
}

/// Writes an instance in the official format (official keys only, in the official order).
pub fn instance_to_json(inst: &Instance) -> String {
    let out = OutInstance {
        instance_uid: &inst.uid,
        num_points: inst.points.len(),
        points_x: inst.points.iter().map(|p| coord(p.x())).collect(),
        points_y: inst.points.iter().map(|p| coord(p.y())).collect(),
        region_boundary: &inst.boundary,
        num_constraints: inst.constraints.len(),
        additional_constraints: &inst.constraints,
    };
    serde_json::to_string(&out).expect("invariant: plain data serializes")
}

#[derive(Serialize)]
struct OutSolution<'a> {
    content_type: &'static str,
    instance_uid: &'a str,
    steiner_points_x: Vec<Coord>,
    steiner_points_y: Vec<Coord>,
    edges: &'a [[usize; 2]],
    meta: &'a serde_json::Map<String, serde_json::Value>,
}

/// Writes a solution in the official format: the six official keys only, coordinates as
/// reduced `"p/q"` strings unless they are safe integers.
pub fn solution_to_json(sol: &Solution) -> String {
    let out = OutSolution {
        content_type: CONTENT_TYPE,
        instance_uid: &sol.instance_uid,
        steiner_points_x: sol.steiner.iter().map(|p| coord(p.x())).collect(),
        steiner_points_y: sol.steiner.iter().map(|p| coord(p.y())).collect(),
        edges: &sol.edges,
        meta: &sol.meta,
    };
    serde_json::to_string(&out).expect("invariant: plain data serializes")
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: &str = r#"{"instance_uid": "t", "num_points": 3, "points_x": [0, 4, 0],
        "points_y": [0, 0, 4], "region_boundary": [0, 1, 2], "num_constraints": 0,
        "additional_constraints": []}"#;

    fn sol(xs: &str, ys: &str) -> Result<Solution, ModelError> {
        parse_solution(&format!(
            r#"{{"content_type": "CG_SHOP_2025_Solution", "instance_uid": "t",
            "steiner_points_x": {xs}, "steiner_points_y": {ys}, "edges": []}}"#
        ))
    }

    #[test]
    fn reads_30_digit_integers_exactly() {
        let s = sol("[123456789012345678901234567890]", "[\"-2/-4\"]").unwrap();
        assert_eq!(
            format_rational(s.steiner[0].x()),
            "123456789012345678901234567890"
        );
        assert_eq!(format_rational(s.steiner[0].y()), "1/2");
    }

    #[test]
    fn refuses_floats_and_names_the_place() {
        let e = sol("[1, 1.5]", "[0, 0]").unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::Number {
                    field: "steiner_points_x",
                    index: 1,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("1.5"), "{e}");
        let e = sol("[1e3]", "[0]").unwrap_err();
        assert!(matches!(e, ModelError::Number { index: 0, .. }), "{e}");
        let e = sol("[null]", "[0]").unwrap_err();
        assert!(e.to_string().contains("null"), "{e}");
        let e = sol("[\"1/0\"]", "[0]").unwrap_err();
        assert!(e.to_string().contains("zero denominator"), "{e}");
    }

    #[test]
    fn syntax_and_schema_errors_have_line_and_column() {
        let e = parse_instance("{\n  \"instance_uid\": \"t\",\n  oops\n}").unwrap_err();
        assert!(matches!(e, ModelError::Syntax { line: 3, .. }), "{e}");
        let e = parse_instance(r#"{"instance_uid": "t"}"#).unwrap_err();
        assert!(matches!(e, ModelError::Schema { .. }), "{e}");
        assert!(e.to_string().contains("num_points"), "{e}");
    }

    #[test]
    fn num_constraints_mismatch_is_a_warning() {
        let json = TRI.replace("\"num_constraints\": 0", "\"num_constraints\": 5");
        let inst = parse_instance(&json).unwrap();
        assert_eq!(inst.warnings.len(), 1, "{:?}", inst.warnings);
        assert!(parse_instance(TRI).unwrap().warnings.is_empty());
    }

    #[test]
    fn instance_round_trip() {
        let inst = parse_instance(TRI).unwrap();
        let again = parse_instance(&instance_to_json(&inst)).unwrap();
        assert_eq!(inst, again);
    }

    #[test]
    fn writer_uses_ints_only_when_safe() {
        let big = "9007199254740993"; // 2^53 + 1
        let s = sol(&format!("[9007199254740992, {big}, \"6/4\"]"), "[0, -3, 0]").unwrap();
        let out = solution_to_json(&s);
        assert!(
            out.contains(r#""steiner_points_x":[9007199254740992,"9007199254740993","3/2"]"#),
            "{out}"
        );
        assert!(out.contains(r#""steiner_points_y":[0,-3,0]"#), "{out}");
        assert_eq!(parse_solution(&out).unwrap(), s);
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v.as_object().unwrap().len(), 6);
    }

    #[test]
    fn wrong_content_type_is_an_error() {
        let e = parse_solution(
            r#"{"content_type": "x", "instance_uid": "t", "steiner_points_x": [],
            "steiner_points_y": [], "edges": []}"#,
        )
        .unwrap_err();
        assert!(matches!(e, ModelError::ContentType { .. }));
    }

    #[test]
    fn instance_coordinates_must_be_integers() {
        let json = TRI.replace("[0, 4, 0]", "[0, \"7/2\", 0]");
        let e = parse_instance(&json).unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::Number {
                    field: "points_x",
                    index: 1,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn caps_on_points_and_size_are_clear_errors() {
        let many = format!("[{}]", vec!["0"; crate::limits::MAX_POINTS + 1].join(","));
        let json = format!(
            r#"{{"instance_uid": "t", "num_points": 3, "points_x": {many}, "points_y": [0],
            "region_boundary": [0, 1, 2], "num_constraints": 0, "additional_constraints": []}}"#
        );
        let e = parse_instance(&json).unwrap_err();
        assert!(matches!(e, ModelError::Schema { .. }), "{e}");
        assert!(
            e.to_string().contains("more than 200000 coordinates"),
            "{e}"
        );
        let e = sol(&many, "[0]").unwrap_err();
        assert!(e.to_string().contains("more than 200000"), "{e}");
        // Exactly at the cap is fine for the reader (the length check then speaks).
        let at = format!("[{}]", vec!["0"; crate::limits::MAX_POINTS].join(","));
        let e = sol(&at, "[0]").unwrap_err();
        assert!(matches!(e, ModelError::Length { .. }), "{e}");

        let huge = " ".repeat(crate::limits::MAX_JSON_BYTES as usize + 1);
        let e = parse_instance(&huge).unwrap_err();
        assert!(matches!(e, ModelError::TooLarge { .. }), "{e}");
        assert!(e.to_string().contains("64 MiB"), "{e}");
        assert!(matches!(
            parse_solution(&huge).unwrap_err(),
            ModelError::TooLarge { .. }
        ));
    }

    /// Found by the fuzzer (examples/fuzz.rs): an integer in `meta` too big for u64 is read
    /// as a float, and without correctly rounded float parsing writing and re-reading it
    /// changed its value.
    #[test]
    fn meta_numbers_round_trip_exactly() {
        let json = r#"{"content_type":"CG_SHOP_2025_Solution","edges":[],"instance_uid":"t",
            "meta":{"fixture":18446744446744073709551615,"f":0.1,"g":1.7976931348623157e308,
            "h":-2.2250738585072014e-308,"i":123456789012345678901234567890},
            "steiner_points_x":[],"steiner_points_y":[]}"#;
        let s = parse_solution(json).unwrap();
        let again = parse_solution(&solution_to_json(&s)).unwrap();
        assert_eq!(again, s);
        assert_eq!(solution_to_json(&again), solution_to_json(&s));
    }
}
