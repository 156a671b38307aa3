//! An ensemble of the current scenario on the charts: started with its definition,
//! fed the members the workers finish (as values, in any order: they join in
//! member order), and read as bands on the charts, runs.csv, bands-<scheme>.csv and
//! the table of each metric's spread.

use std::rc::Rc;

use js_sys::{Reflect, Uint8Array};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::Charts;
use crate::ensemble::{BandSeries, BandTrace, Reduction, RunLine, Spread};
use crate::scheme::Scheme;
use crate::sim::Signal;
use crate::text::sig4;
use crate::wasm::ensemble::read_definition;
use crate::wasm::{part_error, read_scheme, to_js};

/// One scheme's band series of a chart, with the runs they are over.
pub(super) struct BandCurves {
    pub(super) scheme: Scheme,
    pub(super) runs: u64,
    pub(super) series: Rc<BandSeries>,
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

#[wasm_bindgen]
impl Charts {
    /// Starts an ensemble of the current scenario: `definition` ({ seeds,
    /// first_seed, fixed_seed, perturb: ["plant=20%", …], draw_seed }) run for the
    /// schemes named in `schemes`, replacing any ensemble it had. Every member is
    /// drawn first, so a perturbation that leaves no valid scenario is refused here
    /// rather than in the middle of the run. Gives the ensemble's one-line
    /// description, or an `Error` whose `field` names the part refused (`seeds`,
    /// `first_seed`, `perturb`, `schemes`).
    #[wasm_bindgen(js_name = startEnsemble)]
    pub fn start_ensemble(&mut self, definition: JsValue, schemes: JsValue) -> Result<String, JsValue> {
        let ensemble = read_definition(&self.scenario, definition)?;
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
        self.clear_ensemble();
        self.ensemble = Some(Reduction::new(&ensemble, &schemes));
        Ok(ensemble.describe())
    }

    /// Takes member `k` of `scheme` as a worker's `EnsembleMembers.run` gave it
    /// ({ line, signals }), or null for a member whose run failed. Members join the
    /// runs.csv and the bands in member order, whatever order they come in.
    #[wasm_bindgen(js_name = addMember)]
    pub fn add_member(&mut self, scheme: &str, k: u32, member: JsValue) -> Result<(), JsError> {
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
        let reduction = self
            .ensemble
            .as_mut()
            .ok_or_else(|| JsError::new("member: no ensemble started"))?;
        reduction
            .add(scheme, u64::from(k), finished)
            .map_err(|e| JsError::new(&format!("member: {e}")))?;
        self.band_series.borrow_mut().clear();
        Ok(())
    }

    /// After a stop: the members that finished past a gap join too, in order.
    #[wasm_bindgen(js_name = flushEnsemble)]
    pub fn flush_ensemble(&mut self) {
        if let Some(reduction) = &mut self.ensemble {
            reduction.flush();
            self.band_series.borrow_mut().clear();
        }
    }

    /// Drops the ensemble and its bands.
    #[wasm_bindgen(js_name = clearEnsemble)]
    pub fn clear_ensemble(&mut self) {
        self.ensemble = None;
        self.band_series.borrow_mut().clear();
    }

    /// runs.csv of the members joined so far, as `els ensemble` writes it; undefined
    /// before the first.
    #[wasm_bindgen(js_name = runsCsv)]
    pub fn runs_csv(&self) -> Option<String> {
        self.ensemble.as_ref()?.runs_csv()
    }

    /// The ensemble's table over the members joined so far: per scheme { scheme,
    /// label, runs, ran, rows: [{ name, label, text, and for a metric median, p5,
    /// p95, min, max, count }] }, the first row how many ran to the end, labelled
    /// for the current plant.
    #[wasm_bindgen(js_name = ensembleTable)]
    pub fn ensemble_table(&self) -> Result<JsValue, JsError> {
        let dofs = self.scenario.plant.dof_names();
        let spreads = self.ensemble.as_ref().map(Reduction::spreads).unwrap_or_default();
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
        self.ensemble
            .as_ref()
            .and_then(|r| r.bands(scheme))
            .map(|b| b.to_csv())
            .ok_or_else(|| JsError::new(&format!("no bands of {scheme}")))
    }
}

impl Charts {
    /// The band series of `signal` for the schemes `chosen` picks, computed once
    /// per change of the bands.
    pub(super) fn bands_of(&self, signal: Signal, chosen: &dyn Fn(&Scheme) -> bool) -> Vec<BandCurves> {
        let (Some(name), Some(reduction)) = (signal.band_name(), &self.ensemble) else {
            return Vec::new();
        };
        let mut cache = self.band_series.borrow_mut();
        reduction
            .all_bands()
            .filter(|(s, b)| chosen(s) && b.runs() > 0)
            .filter_map(|(scheme, bands)| {
                let cached = cache.iter().find(|(s, n, _)| *s == scheme && *n == name);
                let series = match cached {
                    Some((_, _, series)) => Rc::clone(series),
                    None => {
                        let series = Rc::new(bands.series(&name)?);
                        cache.push((scheme, name.clone(), Rc::clone(&series)));
                        series
                    }
                };
                Some(BandCurves {
                    scheme,
                    runs: bands.runs(),
                    series,
                })
            })
            .collect()
    }
}
