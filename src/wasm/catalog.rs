//! What the page shows before any run: the schemes, the plants, every field of a
//! scenario with its range and default, the shipped presets, and validation.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{field_error, hex, read_scenario, scenario_error, to_js};
use crate::scenario::{PlantModel, Scenario};
use crate::scheme::Scheme;

/// The presets shipped in `scenarios/`, embedded at build time.
const PRESETS: [(&str, &str); 5] = [
    ("kappa-c", include_str!("../../scenarios/kappa-c.json")),
    (
        "paper-printed",
        include_str!("../../scenarios/paper-printed.json"),
    ),
    ("gentle-start", include_str!("../../scenarios/gentle-start.json")),
    (
        "vessel-figure-eight",
        include_str!("../../scenarios/vessel-figure-eight.json"),
    ),
    (
        "vessel-at-rest",
        include_str!("../../scenarios/vessel-at-rest.json"),
    ),
];

#[derive(Serialize)]
struct SchemeInfo {
    name: &'static str,
    label: &'static str,
    description: &'static str,
    constrained: bool,
    has_nussbaum: bool,
    color: String,
    paper: Option<crate::scheme::PaperMetrics>,
    inputs: Vec<&'static str>,
}

/// The five schemes: name, label, what each is (for students), colour, the paper's
/// Table 1 row if any, and the scenario groups each one's run reads.
#[wasm_bindgen]
pub fn schemes() -> Result<JsValue, JsError> {
    let list: Vec<SchemeInfo> = Scheme::ALL
        .iter()
        .map(|&s| SchemeInfo {
            name: s.name(),
            label: s.label(),
            description: s.description(),
            constrained: s.constrained(),
            has_nussbaum: s.has_nussbaum(),
            color: hex(s),
            paper: s.paper_metrics(),
            inputs: s.inputs(),
        })
        .collect();
    to_js(&list)
}

/// The plants: name, label, how their degrees of freedom are named, and whether
/// the paper speaks of them.
#[wasm_bindgen]
pub fn plants() -> Result<JsValue, JsError> {
    #[derive(Serialize)]
    struct PlantInfo {
        name: &'static str,
        label: &'static str,
        dofs: &'static [crate::catalog::Dof],
        /// Whether the paper speaks of it (its defaults are then the paper's).
        in_the_paper: bool,
    }
    let list: Vec<PlantInfo> = PlantModel::NAMES
        .iter()
        .filter_map(|&n| PlantModel::from_name(n))
        .map(|p| PlantInfo {
            name: p.name(),
            label: p.label(),
            dofs: p.dof_names(),
            in_the_paper: p.in_the_paper(),
        })
        .collect();
    to_js(&list)
}

/// Every field of a scenario of `plant` (the arm when undefined) with its group,
/// label, unit, kind, allowed range and the plant's default.
#[wasm_bindgen]
pub fn fields(plant: Option<String>) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Field<'a> {
        #[serde(flatten)]
        spec: &'a crate::scenario::FieldSpec,
        /// The unit on this plant (it replaces the spec's).
        unit: String,
        default: serde_json::Value,
    }
    let model = match plant.as_deref() {
        None => PlantModel::default(),
        Some(name) => PlantModel::from_name(name).ok_or_else(|| {
            field_error(
                "plant.model",
                &format!(
                    "plant.model: unknown plant {name:?}; choose one of {}",
                    PlantModel::NAMES.join(", ")
                ),
            )
        })?,
    };
    let scenario = Scenario::default_for(model);
    let defaults = serde_json::to_value(&scenario).map_err(|e| JsError::new(&e.to_string()))?;
    let list: Vec<Field> = scenario
        .fields()
        .map(|spec| Field {
            spec,
            unit: spec.unit_label(scenario.plant.dof_names()),
            default: defaults
                .pointer(&format!("/{}", spec.path.replace('.', "/")))
                .cloned()
                .unwrap_or_default(),
        })
        .collect();
    Ok(to_js(&list)?)
}

/// The full default scenario (the paper as printed).
#[wasm_bindgen(js_name = defaultScenario)]
pub fn default_scenario() -> Result<JsValue, JsError> {
    to_js(&Scenario::default())
}

/// The shipped presets: name, title, description, the fields they change
/// (`overrides`) and the full scenario.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Preset {
        name: &'static str,
        title: String,
        description: String,
        plant: &'static str,
        overrides: serde_json::Value,
        scenario: Scenario,
    }
    let mut list = Vec::new();
    for (name, text) in PRESETS {
        let scenario = Scenario::from_json(text).map_err(scenario_error)?;
        let mut overrides: serde_json::Value =
            serde_json::from_str(text).map_err(|e| JsError::new(&e.to_string()))?;
        if let Some(map) = overrides.as_object_mut() {
            map.remove("title");
            map.remove("description");
        }
        list.push(Preset {
            name,
            title: scenario.title.clone(),
            description: scenario.description.clone(),
            plant: scenario.plant.name(),
            overrides,
            scenario,
        });
    }
    Ok(to_js(&list)?)
}

/// Validates a scenario object and returns it in full, defaults filled in.
#[wasm_bindgen(js_name = validateScenario)]
pub fn validate_scenario(scenario: JsValue) -> Result<JsValue, JsValue> {
    Ok(to_js(&read_scenario(scenario)?)?)
}
