//! The portfolio's exchange plan for the page's pool: `nonobtuse_solver::portfolio::plan`,
//! the same policy `solve --jobs N` follows, on report summaries converted from JS.

use nonobtuse_solver::portfolio::{Plan, ReportSummary, plan};
use serde::Deserialize;
use wasm_bindgen::prelude::*;

use crate::{js_error, to_js};

/// One member's report as the pool sends it (camelCase keys).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsReport {
    /// Steiner count of the member's best non-obtuse solution, `null` if it has none.
    pub best_steiner: Option<usize>,
    /// The member's search has nothing left to do.
    pub finished: bool,
}

/// The plan for reports given in member order.
pub fn plan_core(reports: &[JsReport]) -> Vec<Plan> {
    let summaries: Vec<ReportSummary> = reports
        .iter()
        .map(|r| ReportSummary {
            best_steiner: r.best_steiner,
            finished: r.finished,
        })
        .collect();
    plan(&summaries)
}

/// `planExchange([{bestSteiner, finished}, …]) -> [{kind: 'continue'} | {kind: 'adopt', from}, …]`.
#[wasm_bindgen(js_name = planExchange)]
pub fn plan_exchange_js(reports: JsValue) -> Result<JsValue, JsError> {
    let reports: Vec<JsReport> = serde_wasm_bindgen::from_value(reports)
        .map_err(|e| js_error(format!("exchange reports: {e}")))?;
    to_js(&plan_core(&reports))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(best_steiner: Option<usize>, finished: bool) -> JsReport {
        JsReport {
            best_steiner,
            finished,
        }
    }

    #[test]
    fn worse_and_finished_members_adopt_the_best() {
        let p = plan_core(&[
            r(Some(9), false),
            r(Some(7), false),
            r(None, false),
            r(Some(7), false),
        ]);
        assert_eq!(
            p,
            vec![
                Plan::Adopt { from: 1 },
                Plan::Continue,
                Plan::Adopt { from: 1 },
                Plan::Continue
            ]
        );
        // A finished holder restarts from its own best (with a fresh seed).
        assert_eq!(
            plan_core(&[r(Some(5), true), r(Some(6), false)])[0],
            Plan::Adopt { from: 0 }
        );
        assert_eq!(
            plan_core(&[r(None, false), r(None, true)]),
            vec![Plan::Continue; 2]
        );
    }

    #[test]
    fn plans_serialize_as_the_pool_reads_them() {
        let json =
            serde_json::to_string(&plan_core(&[r(Some(3), false), r(Some(4), false)])).unwrap();
        assert_eq!(json, r#"[{"kind":"continue"},{"kind":"adopt","from":0}]"#);
    }
}
