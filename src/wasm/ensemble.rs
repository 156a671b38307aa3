//! An ensemble of the page's current scenario on the main thread: started with its
//! definition, fed the members the workers finish (as values, in any order: they
//! join in member order), and read as runs.csv, bands-<scheme>.csv, the table of
//! each metric's spread and the band series the charts draw (`Charts.showBands`).
//! The definition is read here for the workers that run its members too
//! ([`super::members`]).

use js_sys::{Array, Float64Array, Object, Reflect, Uint8Array};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{part_error, read_scenario, read_scheme, to_js, PAGE_MEMBERS};
use crate::ensemble::{BandTrace, Definition, Ensemble, Reduction, RunLine, Spread};
use crate::scenario::Scenario;
use crate::text::sig4;

/// The ensemble `definition` (a JS object of [`Definition`]'s shape) of `scenario`,
/// or an `Error` whose `field` names the part refused.
pub(super) fn read_definition(scenario: &Scenario, definition: JsValue) -> Result<Ensemble, JsValue> {
    let def: Definition = serde_wasm_bindgen::from_value(definition)
        .map_err(|e| part_error("ensemble", &format!("not an ensemble definition: {e}")))?;
    def.build(scenario.clone(), PAGE_MEMBERS)
        .map_err(|e| part_error(e.part(), &e.to_string()))
}

/// One row of the ensemble's table for one scheme: how many ran to the end, or a
/// metric's spread.
#[derive(Serialize)]
struct Row {
    name: String,
    label: String,
    #[serde(flatten)]
    spread: Option<Spread>,
    /// The cell as the table shows it: "3 of 4 (75 %)", or "median [p5, p95]".
    text: String,
}

/// One scheme's column of the ensemble's table.
#[derive(Serialize)]
struct SchemeTable {
    scheme: &'static str,
    label: &'static str,
    runs: usize,
    ran: usize,
    rows: Vec<Row>,
}

/// The runs of one ensemble of a scenario, reduced as they come.
#[wasm_bindgen]
pub struct EnsembleRuns {
    scenario: Scenario,
    reduction: Reduction,
    description: String,
}

#[wasm_bindgen]
impl EnsembleRuns {
    /// An ensemble of `scenario`: `definition` ({ seeds, first_seed, fixed_seed,
    /// perturb: ["plant=20%", …], draw_seed }) run for the schemes named in
    /// `schemes`, with no member joined yet. Every member is drawn first, so a
    /// perturbation that leaves no valid scenario is refused here rather than in
    /// the middle of the run. An `Error` whose `field` names the part refused
    /// (`scenario`'s field, `seeds`, `first_seed`, `perturb`, `schemes`).
    #[wasm_bindgen(constructor)]
    pub fn new(scenario: JsValue, definition: JsValue, schemes: JsValue) -> Result<EnsembleRuns, JsValue> {
        let scenario = read_scenario(scenario)?;
        let ensemble = read_definition(&scenario, definition)?;
        for k in 0..ensemble.size() {
            ensemble
                .member(k)
                .map_err(|e| part_error("perturb", &e.to_string()))?;
        }
        let names: Vec<String> = serde_wasm_bindgen::from_value(schemes)
            .map_err(|e| part_error("schemes", &format!("expected a list of scheme names: {e}")))?;
        let schemes = names
            .iter()
            .map(|n| read_scheme(n).map_err(JsValue::from))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(EnsembleRuns {
            reduction: Reduction::new(&ensemble, &schemes),
            description: ensemble.describe(),
            scenario,
        })
    }

    /// The ensemble's one-line description.
    #[wasm_bindgen(getter)]
    pub fn description(&self) -> String {
        self.description.clone()
    }

    /// Takes member `k` of `scheme` as a worker's `EnsembleMembers.run` gave it
    /// ({ line, signals }), or null for a member whose run failed. Members join the
    /// runs.csv and the bands in member order, whatever order they come in.
    pub fn add(&mut self, scheme: &str, k: u32, member: JsValue) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        let finished = if member.is_null() || member.is_undefined() {
            None
        } else {
            let part = |name: &str| Reflect::get(&member, &name.into()).unwrap_or(JsValue::UNDEFINED);
            let line: RunLine = serde_wasm_bindgen::from_value(part("line"))
                .map_err(|e| JsError::new(&format!("member: its line: {e}")))?;
            let bytes = part("signals")
                .dyn_into::<Uint8Array>()
                .map_err(|_| JsError::new("member: its signals are not bytes"))?
                .to_vec();
            let signals = BandTrace::decode(&mut &bytes[..])
                .ok_or_else(|| JsError::new("member: the band signals are not readable"))?;
            Some((line, signals))
        };
        self.reduction
            .add(scheme, u64::from(k), finished)
            .map_err(|e| JsError::new(&format!("member: {e}")))?;
        Ok(())
    }

    /// After a stop: the members that finished past a gap join too, in order.
    pub fn flush(&mut self) {
        self.reduction.flush();
    }

    /// runs.csv of the members joined so far, as `els ensemble` writes it; undefined
    /// before the first.
    #[wasm_bindgen(js_name = runsCsv)]
    pub fn runs_csv(&self) -> Option<String> {
        self.reduction.runs_csv()
    }

    /// The ensemble's table over the members joined so far: per scheme { scheme,
    /// label, runs, ran, rows: [{ name, label, text, and for a metric median, p5,
    /// p95, min, max, count }] }, the first row how many ran to the end, labelled
    /// for the current plant.
    pub fn table(&self) -> Result<JsValue, JsError> {
        let dofs = self.scenario.plant.dof_names();
        let spreads = self.reduction.spreads();
        let table: Vec<SchemeTable> = spreads
            .into_iter()
            .map(|s| SchemeTable {
                scheme: s.scheme.name(),
                label: s.scheme.label(),
                runs: s.runs,
                ran: s.ran,
                rows: std::iter::once(Row {
                    name: "ran".into(),
                    label: "ran to the end".into(),
                    spread: None,
                    text: format!(
                        "{} of {} ({} %)",
                        s.ran,
                        s.runs,
                        (100.0 * s.ran as f64 / s.runs as f64).round()
                    ),
                })
                .chain(s.spreads.into_iter().map(|(name, spread)| Row {
                    label: crate::ensemble::column_label(&name, dofs),
                    text: format!(
                        "{} [{}, {}]",
                        sig4(spread.median),
                        sig4(spread.p5),
                        sig4(spread.p95)
                    ),
                    name,
                    spread: Some(spread),
                }))
                .collect(),
            })
            .collect();
        to_js(&table)
    }

    /// `bands-<scheme>.csv` of the ensemble's bands of `scheme`, as `els ensemble`
    /// writes it.
    #[wasm_bindgen(js_name = bandsCsv)]
    pub fn bands_csv(&self, scheme: &str) -> Result<String, JsError> {
        let scheme = read_scheme(scheme)?;
        self.reduction
            .bands(scheme)
            .map(|b| b.to_csv())
            .ok_or_else(|| JsError::new(&format!("no bands of {scheme}")))
    }

    /// The band series of the band signal `name` (`q1`, `e1_2`, `tau1`, …) of
    /// every scheme with a run joined, for `Charts.showBands`: [{ scheme, runs, t,
    /// n, values: [min, p5, p25, p50, p75, p95, max] }] (Float64Arrays over t);
    /// the charts keep them until told the bands changed.
    pub fn bands(&self, name: &str) -> Result<Array, JsValue> {
        let out = Array::new();
        for (scheme, bands) in self.reduction.all_bands().filter(|(_, b)| b.runs() > 0) {
            let Some(series) = bands.series(name) else {
                continue;
            };
            let item = Object::new();
            let n: Vec<f64> = series.n.iter().map(|&n| n as f64).collect();
            let values = Array::new();
            for column in &series.values {
                values.push(&Float64Array::from(&column[..]));
            }
            Reflect::set(&item, &"scheme".into(), &scheme.name().into())?;
            Reflect::set(&item, &"runs".into(), &(bands.runs() as f64).into())?;
            Reflect::set(&item, &"t".into(), &Float64Array::from(&series.t[..]))?;
            Reflect::set(&item, &"n".into(), &Float64Array::from(&n[..]))?;
            Reflect::set(&item, &"values".into(), &values)?;
            out.push(&item);
        }
        Ok(out)
    }
}
