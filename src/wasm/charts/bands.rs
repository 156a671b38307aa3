//! An ensemble's bands on the charts: started per scheme, fed one member's band
//! signals at a time in member order, exported as `bands-<scheme>.csv`.

use std::rc::Rc;

use wasm_bindgen::prelude::*;

use super::Charts;
use crate::ensemble::{BandGrid, BandSeries, BandTrace, Bands};
use crate::scheme::Scheme;
use crate::sim::Signal;
use crate::wasm::read_scheme;

/// One scheme's band series of a chart, with the runs they are over.
pub(super) struct BandCurves {
    pub(super) scheme: Scheme,
    pub(super) runs: u64,
    pub(super) series: Rc<BandSeries>,
}

#[wasm_bindgen]
impl Charts {
    /// Starts the bands of `scheme` for an ensemble of `runs` runs of the current
    /// scenario (exact up to 200 runs, P² estimates above), replacing any it had.
    #[wasm_bindgen(js_name = startBands)]
    pub fn start_bands(&mut self, scheme: &str, runs: u32) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        if runs == 0 {
            return Err(JsError::new("bands: an ensemble has at least one run"));
        }
        self.bands.retain(|(s, _)| *s != scheme);
        self.bands
            .push((scheme, Bands::new(&BandGrid::of(&self.scenario), u64::from(runs))));
        self.band_series.borrow_mut().clear();
        Ok(())
    }

    /// Adds one run's band signals (as `ensembleMember` gives them) to the bands of
    /// `scheme`. Feed the runs in member order: P² estimates depend on it.
    #[wasm_bindgen(js_name = addBands)]
    pub fn add_bands(&mut self, scheme: &str, signals: &[u8]) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        let trace = BandTrace::decode(&mut &signals[..])
            .ok_or_else(|| JsError::new("bands: the band signals are not readable"))?;
        let (_, bands) = self
            .bands
            .iter_mut()
            .find(|(s, _)| *s == scheme)
            .ok_or_else(|| JsError::new(&format!("bands: no bands started for {scheme}")))?;
        bands.add(&trace);
        self.band_series.borrow_mut().clear();
        Ok(())
    }

    /// Drops every band.
    #[wasm_bindgen(js_name = clearBands)]
    pub fn clear_bands(&mut self) {
        self.bands.clear();
        self.band_series.borrow_mut().clear();
    }

    /// `bands-<scheme>.csv` of the bands of `scheme`, as `els ensemble` writes it.
    #[wasm_bindgen(js_name = bandsCsv)]
    pub fn bands_csv(&self, scheme: &str) -> Result<String, JsError> {
        let scheme = read_scheme(scheme)?;
        self.bands
            .iter()
            .find(|(s, _)| *s == scheme)
            .map(|(_, b)| b.to_csv())
            .ok_or_else(|| JsError::new(&format!("no bands of {scheme}")))
    }
}

impl Charts {
    /// The band series of `signal` for the schemes `chosen` picks, computed once
    /// per change of the bands.
    pub(super) fn bands_of(&self, signal: Signal, chosen: &dyn Fn(&Scheme) -> bool) -> Vec<BandCurves> {
        let Some(name) = signal.band_name() else {
            return Vec::new();
        };
        let mut cache = self.band_series.borrow_mut();
        self.bands
            .iter()
            .filter(|(s, b)| chosen(s) && b.runs() > 0)
            .filter_map(|(scheme, bands)| {
                let cached = cache.iter().find(|(s, n, _)| s == scheme && *n == name);
                let series = match cached {
                    Some((_, _, series)) => Rc::clone(series),
                    None => {
                        let series = Rc::new(bands.series(&name)?);
                        cache.push((*scheme, name.clone(), Rc::clone(&series)));
                        series
                    }
                };
                Some(BandCurves {
                    scheme: *scheme,
                    runs: bands.runs(),
                    series,
                })
            })
            .collect()
    }
}
