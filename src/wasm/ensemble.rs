//! An ensemble definition as the page gives it: read for the charts' ensemble
//! (`Charts.startEnsemble`) and for the workers that run its members
//! (`members`, in the explorer's module).

use wasm_bindgen::prelude::*;

use super::part_error;
use crate::ensemble::{Definition, Ensemble};
use crate::scenario::Scenario;

/// The most members of an ensemble on the page (`els ensemble` takes more).
pub const PAGE_MEMBERS: u64 = 1000;

/// The ensemble `definition` (a JS object of [`Definition`]'s shape) of `scenario`,
/// or an `Error` whose `field` names the part refused.
pub(super) fn read_definition(scenario: &Scenario, definition: JsValue) -> Result<Ensemble, JsValue> {
    let def: Definition = serde_wasm_bindgen::from_value(definition)
        .map_err(|e| part_error("ensemble", &format!("not an ensemble definition: {e}")))?;
    def.build(scenario.clone(), PAGE_MEMBERS)
        .map_err(|e| part_error(e.part(), &e.to_string()))
}
