//! What the page shows before any run: the schemes, the plants, every field of a
//! scenario with its range and default, the shipped presets, and validation.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{field_error, hex, read_scenario, scenario_error, to_js};
use crate::scenario::presets::{Shipped, PRESETS};
use crate::scenario::{PlantModel, Scenario};
use crate::scheme::Scheme;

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
    /// Whether the page runs it when it opens.
    shown_at_first: bool,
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
            shown_at_first: Scheme::SHOWN_AT_FIRST.contains(&s),
        })
        .collect();
    to_js(&list)
}

/// The plants the page offers (those with a shipped preset): name, label, how
/// their degrees of freedom are named, whether the paper speaks of them, and
/// whether this module simulates them.
#[wasm_bindgen]
pub fn plants() -> Result<JsValue, JsError> {
    #[derive(Serialize)]
    struct PlantInfo {
        name: &'static str,
        label: &'static str,
        dofs: &'static [crate::catalog::Dof],
        /// Whether the paper speaks of it (its defaults are then the paper's).
        in_the_paper: bool,
        /// How the animation draws it, with its default parameters.
        view: crate::scenario::PlantView,
        /// Whether this module simulates it (the first screen's and the explorer's
        /// modules leave the n-link arm to its own).
        simulates: bool,
    }
    let shipped: Vec<String> = PRESETS
        .iter()
        .map(|p| {
            let tree: serde_json::Value = serde_json::from_str(p.json).unwrap_or_default();
            let model = tree.pointer("/plant/model").and_then(serde_json::Value::as_str);
            model.unwrap_or(PlantModel::default().name()).to_string()
        })
        .collect();
    let list: Vec<PlantInfo> = PlantModel::NAMES
        .iter()
        .filter(|&&n| shipped.iter().any(|s| s == n))
        .filter_map(|&n| PlantModel::from_name(n))
        .map(|p| PlantInfo {
            simulates: p.simulated(),
            name: p.name(),
            label: p.label(),
            dofs: p.dof_names(),
            in_the_paper: p.in_the_paper(),
            view: p.view(),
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
        /// The default as the page's hints print it: numbers to four significant
        /// digits, one per degree of freedom joined by commas.
        default_text: String,
        /// Whether its group of controls is open when the page opens.
        open: bool,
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
        .map(|spec| {
            let default = defaults
                .pointer(&format!("/{}", spec.path.replace('.', "/")))
                .cloned()
                .unwrap_or_default();
            Field {
                spec,
                unit: spec.unit_label(scenario.plant.dof_names()),
                open: crate::scenario::OPEN_GROUPS.contains(&spec.group),
                default_text: value_text(&default),
                default,
            }
        })
        .collect();
    Ok(to_js(&list)?)
}

/// A field's value as a hint prints it: a number to four significant digits, a
/// list of them joined by commas, anything else as it is.
fn value_text(value: &serde_json::Value) -> String {
    match value {
        serde_json::Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), crate::text::sig4),
        serde_json::Value::Array(items) => items.iter().map(value_text).collect::<Vec<_>>().join(","),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The full default scenario (the paper as printed).
#[wasm_bindgen(js_name = defaultScenario)]
pub fn default_scenario() -> Result<JsValue, JsError> {
    to_js(&Scenario::default())
}

/// The shipped presets: name, title, description, the plain sentence the page
/// leads with (`lead`), the label of its menu entry (`menu`), the fields they
/// change (`overrides`) and the full scenario.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Preset {
        name: &'static str,
        title: String,
        description: String,
        lead: &'static str,
        menu: &'static str,
        plant: &'static str,
        overrides: serde_json::Value,
        scenario: Scenario,
    }
    let mut list = Vec::new();
    for Shipped {
        name,
        lead,
        menu,
        json,
    } in PRESETS
    {
        let scenario = Scenario::from_json(json).map_err(scenario_error)?;
        let mut overrides: serde_json::Value =
            serde_json::from_str(json).map_err(|e| JsError::new(&e.to_string()))?;
        if let Some(map) = overrides.as_object_mut() {
            map.remove("title");
            map.remove("description");
        }
        list.push(Preset {
            name,
            title: scenario.title.clone(),
            description: scenario.description.clone(),
            lead,
            menu,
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

/// The largest seed a page's form takes: JS numbers hold every whole number up to
/// 2^53 − 1 exactly, and a seed must reach the module unchanged.
pub const MAX_SEED: f64 = 9_007_199_254_740_991.0;

/// The most members of an ensemble on the page (`els ensemble` takes more).
pub const PAGE_MEMBERS: u64 = 1000;

/// The forms of the explorer and the rate study: every number's label and range,
/// every menu's choices and words, so that the page restates none of them.
/// { ensemble: { fields: [FormField], groups: [Choice], laws: [Choice], level:
/// FormField, parts: { perturb } (the label of that part of a definition) }, map: {
/// points, seeds: FormField, outcomes: [Choice], default: [[key, value]] (a
/// permalink's parts) }, rates: { from, to, label }, scales: the y-axis scales }.
#[wasm_bindgen]
pub fn forms() -> Result<JsValue, JsError> {
    use crate::catalog::{Choice, FormField};
    use crate::ensemble::perturb::{Group, Law};
    #[derive(Serialize)]
    struct EnsembleForm {
        fields: [FormField; 3],
        groups: Vec<Choice>,
        laws: Vec<Choice>,
        /// Each group's level p.
        level: FormField,
        /// Labels of the parts of a definition an error can name beyond the fields.
        parts: Parts,
    }
    #[derive(Serialize)]
    struct Parts {
        perturb: &'static str,
    }
    #[derive(Serialize)]
    struct MapForm {
        points: FormField,
        seeds: FormField,
        outcomes: Vec<Choice>,
        default: [[&'static str; 2]; 5],
    }
    #[derive(Serialize)]
    struct RatesForm {
        from: f64,
        to: f64,
        /// The range in words: "100 Hz to 20 kHz".
        label: String,
    }
    #[derive(Serialize)]
    struct Forms {
        ensemble: EnsembleForm,
        map: MapForm,
        rates: RatesForm,
        /// How a chart's y axis may be scaled.
        scales: [&'static str; 2],
    }
    let whole = |name, label, min, max| FormField {
        name,
        label,
        min,
        max,
        integer: true,
        unit: "",
    };
    let (from, to) = crate::rates::PAGE_RANGE;
    to_js(&Forms {
        ensemble: EnsembleForm {
            fields: [
                whole("seeds", "Runs per scheme", 1.0, PAGE_MEMBERS as f64),
                whole("first_seed", "First noise seed", 0.0, MAX_SEED),
                whole("draw_seed", "Draw seed", 0.0, MAX_SEED),
            ],
            groups: Group::ALL
                .map(|g| Choice {
                    name: g.name(),
                    label: g.label(),
                })
                .to_vec(),
            laws: Law::ALL
                .map(|l| Choice {
                    name: l.name(),
                    label: l.label(),
                })
                .to_vec(),
            level: FormField {
                name: "level",
                label: "level",
                min: 0.0,
                max: 100.0,
                integer: false,
                unit: "%",
            },
            parts: Parts {
                perturb: "Uncertainty",
            },
        },
        map: MapForm {
            points: whole(
                "points",
                "points",
                *crate::sweep::POINTS.start() as f64,
                *crate::sweep::POINTS.end() as f64,
            ),
            seeds: whole("seeds", "Seeds per cell", 1.0, crate::sweep::MAX_SEEDS as f64),
            outcomes: crate::sweep::MENU
                .map(|(name, label)| Choice { name, label })
                .to_vec(),
            // The study's map (docs/reproduction.md §8) on the page's opening
            // reading: where the direct law runs over the output bound and the
            // initial error's share of its bound; κ_c = 1.22, kappa-c's, is a column.
            default: [
                ["vary", "task.kappa_c=0.12:1.62:16"],
                ["vary", "e0/kappa=0.05:0.95:16"],
                ["scheme", "direct"],
                ["metric", "status"],
                ["seeds", "1"],
            ],
        },
        scales: crate::plot::Scale::NAMES,
        rates: RatesForm {
            from,
            to,
            label: format!("{} to {}", crate::text::hertz(from), crate::text::hertz(to)),
        },
    })
}

/// The fields a map of `scenario` can vary, as its field menus list them: [{
/// value (as `vary` takes it), label, sets (the scenario field a cell sets), from,
/// to, points, log }] with the range a
/// new choice starts from. First the initial error as a share of its bound
/// (`e0/kappa`, 0.05 to 0.95), then every numeric field of the plant, a per-DOF
/// field once per degree of freedom and once whole; a field's range runs from a
/// quarter to four times its value (log spaced) when positive, ±1 around it
/// otherwise.
#[cfg(feature = "explorer")]
#[wasm_bindgen(js_name = mapAxes)]
pub fn map_axes(scenario: JsValue) -> Result<JsValue, JsValue> {
    use crate::catalog::FieldKind;
    use crate::text::sig3;
    #[derive(Serialize)]
    struct AxisChoice {
        value: String,
        label: String,
        /// The scenario field a cell along it sets (whole, for a per-DOF field).
        sets: &'static str,
        from: String,
        to: String,
        points: u64,
        log: bool,
    }
    const POINTS: u64 = 16;
    let scenario = read_scenario(scenario)?;
    let tree = serde_json::to_value(&scenario).map_err(|e| JsError::new(&e.to_string()))?;
    let around = |value: String, label: String, sets: &'static str, v: f64| {
        let positive = v > 0.0;
        AxisChoice {
            value,
            label,
            sets,
            from: sig3(if positive { v / 4.0 } else { v - 1.0 }),
            to: sig3(if positive { v * 4.0 } else { v + 1.0 }),
            points: POINTS,
            log: positive,
        }
    };
    let dofs = scenario.plant.dof_names();
    let mut list = vec![AxisChoice {
        value: crate::sweep::ERROR_FRACTION.into(),
        label: format!(
            "initial error as a share of its bound ({})",
            crate::sweep::ERROR_FRACTION
        ),
        sets: crate::sweep::ERROR_FRACTION_SETS,
        from: "0.05".into(),
        to: "0.95".into(),
        points: POINTS,
        log: false,
    }];
    for spec in scenario
        .fields()
        .filter(|f| matches!(f.kind, FieldKind::Number | FieldKind::Integer))
    {
        let value = tree.pointer(&format!("/{}", spec.path.replace('.', "/")));
        let name = |index| crate::sweep::field_name(spec, dofs, index);
        if !spec.per_joint {
            let v = value.and_then(serde_json::Value::as_f64).unwrap_or(0.0);
            list.push(around(spec.path.into(), name(None), spec.path, v));
            continue;
        }
        let at = |i: usize| {
            value
                .and_then(|v| v.get(i))
                .and_then(serde_json::Value::as_f64)
                .unwrap_or(0.0)
        };
        for i in 0..dofs.len() {
            list.push(around(
                format!("{}[{i}]", spec.path),
                name(Some(i)),
                spec.path,
                at(i),
            ));
        }
        list.push(around(spec.path.into(), name(None), spec.path, at(0)));
    }
    Ok(to_js(&list)?)
}
