//! WebAssembly bindings for the browser's workers. This crate owns only the conversion
//! between Rust values and JS values; every decision lives in the crates it wraps:
//!
//! - [`draw`]: instance parsing (`nonobtuse-model`) and exact verification with the traced
//!   triangles, angle classes and edge kinds (`nonobtuse-verify`), as typed arrays;
//! - [`solver`]: a stateful handle on one portfolio member (`nonobtuse_solver::portfolio::Worker`):
//!   slices of search, snapshots, the best solution with its run meta, restarts from a better
//!   solution (crossover and restart seed decided in Rust);
//! - [`exchange`]: the portfolio's exchange plan (`nonobtuse_solver::portfolio::plan`), so the
//!   page's pool follows the same policy as `solve --jobs N`.
//!
//! Every export has a pure-Rust core that is unit-tested on the host; the `#[wasm_bindgen]`
//! wrappers only convert. Exact numbers cross the boundary as strings (solution JSON,
//! `Location.x/y`), drawing data as typed arrays. Record-like values go through
//! `serde_wasm_bindgen`'s JSON-compatible serializer, so they are plain objects that survive
//! `JSON.stringify` and `postMessage`.

pub mod draw;
pub mod exchange;
pub mod solver;

use serde::Serialize;
use wasm_bindgen::prelude::*;

/// Version string of the solver linked into this module (for `meta` and the UI's about line).
#[wasm_bindgen(js_name = solverVersion)]
pub fn solver_version() -> String {
    nonobtuse_solver::SOLVER_VERSION.to_string()
}

/// A solution file name made from an untrusted `instance_uid`: the CLI's rule
/// (`nonobtuse_model::file_name`), so that the page's downloads and zips are named exactly as
/// `solve` names its files. `k` ≥ 2 gives the name of the k-th different uid that maps to the
/// same name in one zip. Returns `{ stem, name, changed }`; `changed` says what was changed
/// (`null` when the name is `<uid>.solution.json`).
#[wasm_bindgen(js_name = solutionFileName)]
pub fn solution_file_name(uid: &str, k: u32) -> Result<JsValue, JsError> {
    to_js(&file_name_core(uid, k))
}

/// What [`solution_file_name`] returns, as a plain object.
#[derive(Debug, Serialize, PartialEq)]
pub struct FileName {
    pub stem: String,
    pub name: String,
    pub changed: Option<String>,
}

/// The pure core of [`solution_file_name`].
pub fn file_name_core(uid: &str, k: u32) -> FileName {
    let n = nonobtuse_model::file_name::solution_file_name(uid);
    let name = if k >= 2 {
        n.numbered(k as usize)
    } else {
        n.name
    };
    FileName {
        stem: n.stem,
        name,
        changed: n.changed,
    }
}

/// A plain JS value (objects, arrays, numbers, strings, null) of a serializable value.
pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| {
            JsError::new(&format!(
                "internal error: cannot convert a result to JS: {e}"
            ))
        })
}

/// Sets `obj[key] = value`.
pub(crate) fn set(obj: &js_sys::Object, key: &str, value: &JsValue) -> Result<(), JsError> {
    js_sys::Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new(&format!("internal error: cannot set property {key}")))
}

/// A JS error from any displayable error.
pub(crate) fn js_error(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_follow_the_model_rule_and_number_collisions() {
        let plain = file_name_core("ortho_10_d2723dcc", 1);
        assert_eq!(plain.name, "ortho_10_d2723dcc.solution.json");
        assert_eq!(plain.changed, None);
        let hostile = file_name_core("../x", 3);
        assert!(!hostile.name.contains('/') && !hostile.name.contains(".."));
        assert!(hostile.changed.is_some());
        assert_eq!(hostile.name, format!("{}~3.solution.json", hostile.stem));
    }
}
