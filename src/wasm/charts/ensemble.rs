//! The bands of an ensemble of the current scenario on the charts: the charts ask
//! the ensemble (`EnsembleRuns.bands` of the explorer's module, through the
//! function `showBands` is given) for a band signal's series when a chart first
//! needs them, and keep them until the bands change.

use std::rc::Rc;

use js_sys::{Array, Float64Array, Function, Reflect};
use wasm_bindgen::prelude::*;

use super::Charts;
use crate::ensemble::BandSeries;
use crate::scheme::Scheme;
use crate::sim::Signal;

/// One scheme's band series of a chart, with the runs they are over.
#[derive(Clone)]
pub(super) struct BandCurves {
    pub(super) scheme: Scheme,
    pub(super) runs: u64,
    pub(super) series: Rc<BandSeries>,
}

/// The band curves in `value`, as `EnsembleRuns.bands` gives them.
fn read_bands(value: &JsValue) -> Result<Vec<BandCurves>, JsError> {
    let bad =
        || JsError::new("bands: expected [{ scheme, runs, t, n, values }] as EnsembleRuns.bands gives them");
    let get = |item: &JsValue, key: &str| Reflect::get(item, &key.into()).map_err(|_| bad());
    let numbers = |v: JsValue| {
        v.dyn_into::<Float64Array>()
            .map(|a| a.to_vec())
            .map_err(|_| bad())
    };
    let list = value.dyn_ref::<Array>().ok_or_else(bad)?;
    list.iter()
        .map(|item| {
            let name = get(&item, "scheme")?.as_string().ok_or_else(bad)?;
            let scheme = Scheme::from_name(&name).ok_or_else(bad)?;
            let runs = get(&item, "runs")?.as_f64().ok_or_else(bad)? as u64;
            let values = get(&item, "values")?.dyn_into::<Array>().map_err(|_| bad())?;
            if values.length() != 7 {
                return Err(bad());
            }
            let columns = values.iter().map(numbers).collect::<Result<Vec<_>, _>>()?;
            Ok(BandCurves {
                scheme,
                runs,
                series: Rc::new(BandSeries {
                    t: numbers(get(&item, "t")?)?,
                    n: numbers(get(&item, "n")?)?.into_iter().map(|n| n as u64).collect(),
                    values: columns.try_into().map_err(|_| bad())?,
                }),
            })
        })
        .collect()
}

#[wasm_bindgen]
impl Charts {
    /// Draws the bands `source` gives (a function of a band signal's name, such as
    /// `(name) => runs.bands(name)` for an `EnsembleRuns`) on every chart of a
    /// band signal; undefined draws none.
    #[wasm_bindgen(js_name = showBands)]
    pub fn show_bands(&mut self, source: Option<Function>) {
        self.bands = source;
        self.band_series.borrow_mut().clear();
    }

    /// The bands changed (members joined): they are asked for again.
    #[wasm_bindgen(js_name = bandsChanged)]
    pub fn bands_changed(&self) {
        self.band_series.borrow_mut().clear();
    }
}

impl Charts {
    /// The band series of `signal` for the schemes `chosen` picks, asked for once
    /// per change of the bands.
    pub(super) fn bands_of(
        &self,
        signal: Signal,
        chosen: &dyn Fn(&Scheme) -> bool,
    ) -> Result<Vec<BandCurves>, JsError> {
        let (Some(name), Some(source)) = (signal.band_name(), &self.bands) else {
            return Ok(Vec::new());
        };
        let mut cache = self.band_series.borrow_mut();
        let all = match cache.iter().find(|(n, _)| *n == name) {
            Some((_, all)) => all.clone(),
            None => {
                let given = source
                    .call1(&JsValue::UNDEFINED, &name.as_str().into())
                    .map_err(|e| {
                        let why = Reflect::get(&e, &"message".into())
                            .ok()
                            .and_then(|m| m.as_string())
                            .or_else(|| e.as_string())
                            .unwrap_or_default();
                        JsError::new(&format!("bands: the ensemble gave no bands of {name}: {why}"))
                    })?;
                let all = read_bands(&given)?;
                cache.push((name, all.clone()));
                all
            }
        };
        Ok(all.into_iter().filter(|b| chosen(&b.scheme)).collect())
    }
}
