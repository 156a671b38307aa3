//! Rate studies on the page: a scheme over sampling rates, and their chart, CSV
//! and summary as `els rates` writes them.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{read_scenario, read_scheme, read_theme, scenario_error, to_js};
use crate::plot;

/// A rate study of `scheme`: its run in continuous time and at every rate of the
/// 1-2-5 series from `from` to `to` Hz that the scenario's dt allows, as lines
/// [{ scheme, rate, status, t_end, iae, miac, chattering }] (rate 0: continuous time).
#[wasm_bindgen(js_name = rateStudy)]
pub fn rate_study(scenario: JsValue, scheme: &str, from: f64, to: f64) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let scheme = read_scheme(scheme)?;
    if !(from.is_finite() && to.is_finite() && 0.0 < from && from <= to) {
        return Err(JsError::new(&format!("rates: need 0 < from ≤ to, in Hz (got {from} and {to})")).into());
    }
    let rates = crate::rates::rates(&scenario, from, to);
    if rates.is_empty() {
        return Err(JsError::new(&format!(
            "rates: no rate of the 1-2-5 series from {from} to {to} Hz gives a sampling period that is a whole multiple of sim.dt = {} s or divides it",
            scenario.sim.dt
        ))
        .into());
    }
    let lines = crate::rates::study(&scenario, scheme, &rates).map_err(scenario_error)?;
    Ok(to_js(&lines)?)
}

/// The report of a rate study's `lines` (rateStudy's, of any schemes): the chart
/// as SVG, rates.csv and the summary, as `els rates` writes them; `effort` names the
/// first degree of freedom's generalised force ("τ1"); the chart is drawn in the
/// colours of `theme` ("light", the default and the CLI's, or "dark").
#[wasm_bindgen(js_name = rateReport)]
pub fn rate_report(lines: JsValue, effort: &str, theme: Option<String>) -> Result<JsValue, JsError> {
    let theme = read_theme(theme.as_deref())?;
    #[derive(Serialize)]
    struct Report {
        svg: String,
        csv: String,
        summary: String,
    }
    let lines: Vec<crate::rates::RateLine> =
        serde_wasm_bindgen::from_value(lines).map_err(|e| JsError::new(&format!("rate lines: {e}")))?;
    to_js(&Report {
        svg: plot::rates_svg(&lines, effort, &theme).map_err(|e| JsError::new(&e))?,
        csv: crate::rates::rates_csv(&lines),
        summary: crate::rates::summary(&lines),
    })
}
