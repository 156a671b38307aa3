//! An ensemble's members as a page's worker runs them: a handle that holds the
//! parsed scenario and definition for the whole job and runs member k of a scheme,
//! giving its line and band signals as values for `EnsembleRuns.add`.

use js_sys::{Object, Reflect, Uint8Array};
use wasm_bindgen::prelude::*;

use super::ensemble::read_definition;
use super::{part_error, read_scenario, read_scheme, scenario_error, to_js};
use crate::ensemble::{BandGrid, Ensemble, RunLine};

/// The members of one ensemble, for a worker to run one at a time.
#[wasm_bindgen]
pub struct EnsembleMembers {
    ensemble: Ensemble,
    grid: BandGrid,
}

#[wasm_bindgen]
impl EnsembleMembers {
    /// The members of `definition` over `scenario`.
    #[wasm_bindgen(constructor)]
    pub fn new(scenario: JsValue, definition: JsValue) -> Result<EnsembleMembers, JsValue> {
        let scenario = read_scenario(scenario)?;
        let ensemble = read_definition(&scenario, definition)?;
        Ok(EnsembleMembers {
            grid: BandGrid::of(ensemble.base()),
            ensemble,
        })
    }

    /// Runs member `k` under `scheme`: { line (what runs.csv keeps of the run, as
    /// data), signals (its band signals as bytes) }.
    pub fn run(&self, scheme: &str, k: u32) -> Result<Object, JsValue> {
        let scheme = read_scheme(scheme)?;
        if u64::from(k) >= self.ensemble.size() {
            return Err(part_error(
                "seeds",
                &format!("member {k} of an ensemble of {}", self.ensemble.size()),
            ));
        }
        let member = self
            .ensemble
            .member(u64::from(k))
            .map_err(|e| part_error("perturb", &e.to_string()))?;
        let run = crate::simulate(&member.scenario, scheme).map_err(scenario_error)?;
        let mut bytes = Vec::new();
        self.grid.take(&run.trace).encode(&mut bytes);
        let out = Object::new();
        Reflect::set(&out, &"line".into(), &to_js(&RunLine::of(&run, &member))?)?;
        Reflect::set(&out, &"signals".into(), &Uint8Array::from(&bytes[..]))?;
        Ok(out)
    }
}
