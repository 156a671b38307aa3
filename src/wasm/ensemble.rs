//! The robustness explorer's ensembles: a definition checked, one member run in a
//! worker, and the table of a finished ensemble.

use js_sys::Reflect;
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{part_error, read_scenario, read_scheme, scenario_error, to_js};
use crate::ensemble::BandGrid;
use crate::scenario::Scenario;

/// The most members of an ensemble on the page (`els ensemble` takes more).
pub const PAGE_MEMBERS: u64 = 1000;

fn read_definition(scenario: &Scenario, definition: JsValue) -> Result<crate::ensemble::Ensemble, JsValue> {
    let def: crate::ensemble::Definition = serde_wasm_bindgen::from_value(definition)
        .map_err(|e| part_error("ensemble", &format!("not an ensemble definition: {e}")))?;
    def.build(scenario.clone(), PAGE_MEMBERS)
        .map_err(|e| part_error(e.part(), &e.to_string()))
}

/// Checks an ensemble `definition` ({ seeds, first_seed, fixed_seed, perturb:
/// ["plant=20%", …], draw_seed }) of `scenario`: its one-line description, or an
/// `Error` whose `field` names the part refused (`seeds`, `first_seed`, `perturb`).
/// Every member is drawn, so a perturbation that leaves no valid scenario is
/// refused here rather than in the middle of the run.
#[wasm_bindgen(js_name = checkEnsemble)]
pub fn check_ensemble(scenario: JsValue, definition: JsValue) -> Result<String, JsValue> {
    let scenario = read_scenario(scenario)?;
    let ensemble = read_definition(&scenario, definition)?;
    for k in 0..ensemble.size() {
        ensemble
            .member(k)
            .map_err(|e| part_error("perturb", &e.to_string()))?;
    }
    Ok(ensemble.describe())
}

/// One run of an ensemble: member `k` of `definition` of `scenario` under
/// `scheme`, as { header, line } (runs.csv's header and the run's line, as `els
/// ensemble` writes them), its status and end time, and its band signals as bytes
/// for `Charts.addBands`.
#[wasm_bindgen(js_name = ensembleMember)]
pub fn ensemble_member(
    scenario: JsValue,
    definition: JsValue,
    scheme: &str,
    k: u32,
) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct MemberRun {
        header: String,
        line: String,
        status: &'static str,
        t_end: f64,
    }
    let scenario = read_scenario(scenario)?;
    let scheme = read_scheme(scheme)?;
    let ensemble = read_definition(&scenario, definition)?;
    if u64::from(k) >= ensemble.size() {
        return Err(part_error(
            "seeds",
            &format!("member {k} of an ensemble of {}", ensemble.size()),
        ));
    }
    let member = ensemble
        .member(u64::from(k))
        .map_err(|e| part_error("perturb", &e.to_string()))?;
    let run = crate::simulate(&member.scenario, scheme).map_err(scenario_error)?;
    let line = crate::ensemble::RunLine::of(&run, &member);
    let csv = crate::ensemble::runs_csv(std::slice::from_ref(&line));
    let (header, line_text) = csv.split_once('\n').unwrap_or((&csv, ""));
    let mut bytes = Vec::new();
    BandGrid::of(ensemble.base()).take(&run.trace).encode(&mut bytes);
    let out = to_js(&MemberRun {
        header: header.into(),
        line: line_text.trim_end().into(),
        status: run.status.name(),
        t_end: run.t_end(),
    })?;
    Reflect::set(&out, &"signals".into(), &js_sys::Uint8Array::from(&bytes[..]))?;
    Ok(out)
}

/// The table of an ensemble from its runs.csv: per scheme { scheme, label, runs,
/// ran, rows: [{ name, label, median, p5, p95, min, max, count }] }, labelled for
/// the plant of `scenario`.
#[wasm_bindgen(js_name = ensembleTable)]
pub fn ensemble_table(runs_csv: &str, scenario: JsValue) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Row {
        name: String,
        label: String,
        #[serde(flatten)]
        spread: crate::ensemble::Spread,
    }
    #[derive(Serialize)]
    struct SchemeTable {
        scheme: &'static str,
        label: &'static str,
        runs: usize,
        ran: usize,
        rows: Vec<Row>,
    }
    let scenario = read_scenario(scenario)?;
    let dofs = scenario.plant.dof_names();
    let spreads = crate::ensemble::spreads(runs_csv)
        .ok_or_else(|| JsError::new("runs.csv: not a file `els ensemble` writes"))?;
    let table: Vec<SchemeTable> = spreads
        .into_iter()
        .map(|s| SchemeTable {
            scheme: s.scheme.name(),
            label: s.scheme.label(),
            runs: s.runs,
            ran: s.ran,
            rows: s
                .spreads
                .into_iter()
                .map(|(name, spread)| Row {
                    label: crate::ensemble::column_label(&name, dofs),
                    name,
                    spread,
                })
                .collect(),
        })
        .collect();
    Ok(to_js(&table)?)
}
