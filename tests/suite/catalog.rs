//! The catalog against the scenario it describes: every field of every plant's
//! scenario has an entry (label, unit, range), every entry names a field, and the
//! choices a field lists are the names serde reads.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::control::nussbaum::Nussbaum;
use els_playground::model::actuator::ActuatorModel;
use els_playground::scenario::{FieldKind, Integrator, PlantModel, Scenario};

/// Dotted paths of the leaves of a JSON tree; arrays are leaves (one per-DOF field).
fn leaves(prefix: &str, value: &serde_json::Value, out: &mut Vec<String>) {
    match value {
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&path, v, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

#[test]
fn every_field_of_every_plant_has_an_entry_and_every_entry_a_field() {
    for name in PlantModel::NAMES {
        let scenario = Scenario::default_for(PlantModel::from_name(name).unwrap());
        let mut paths = Vec::new();
        leaves("", &serde_json::to_value(&scenario).unwrap(), &mut paths);
        // Free text, and the plant's discriminator (the page's plant selector).
        paths.retain(|p| !["title", "description", "plant.model"].contains(&p.as_str()));
        let listed: Vec<&str> = scenario.fields().map(|f| f.path).collect();
        for p in &paths {
            assert!(
                listed.contains(&p.as_str()),
                "{name}: the field {p} has no catalog entry"
            );
        }
        for l in &listed {
            assert!(
                paths.iter().any(|p| p == l),
                "{name}: the entry {l} names no field"
            );
        }
        for f in scenario.fields() {
            assert!(!f.label.is_empty() && !f.group.is_empty(), "{}", f.path);
            if matches!(f.kind, FieldKind::Number | FieldKind::Integer) {
                assert!(f.min.is_some() && f.max.is_some(), "{} has a range", f.path);
            }
            let value = scenario_value(&scenario, f.path);
            assert_eq!(value.is_array(), f.per_joint, "{}: per-DOF or scalar", f.path);
        }
    }
}

fn scenario_value(s: &Scenario, path: &str) -> serde_json::Value {
    serde_json::to_value(s)
        .unwrap()
        .pointer(&format!("/{}", path.replace('.', "/")))
        .cloned()
        .unwrap()
}

#[test]
fn choices_are_the_names_serde_reads() {
    let names = |values: Vec<serde_json::Value>| -> Vec<String> {
        values
            .into_iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(
        names(
            [ActuatorModel::Saturation, ActuatorModel::Erf]
                .iter()
                .map(|m| serde_json::to_value(m).unwrap())
                .collect()
        ),
        ActuatorModel::NAMES
    );
    assert_eq!(
        names(
            [Nussbaum::Zeta2Cos, Nussbaum::Zeta2Sin, Nussbaum::ExpCos]
                .iter()
                .map(|m| serde_json::to_value(m).unwrap())
                .collect()
        ),
        Nussbaum::NAMES
    );
    assert_eq!(
        names(
            [
                Integrator::Rk4,
                Integrator::Euler,
                Integrator::Ros2,
                Integrator::Auto
            ]
            .iter()
            .map(|m| serde_json::to_value(m).unwrap())
            .collect()
        ),
        Integrator::NAMES
    );
    for name in PlantModel::NAMES {
        let plant = PlantModel::from_name(name).unwrap();
        assert_eq!(serde_json::to_value(&plant).unwrap()["model"], name);
        assert_eq!(plant.name(), name);
    }
    // And a choice field offers exactly those names.
    let s = Scenario::default();
    let choices = |path: &str| match s.fields().find(|f| f.path == path).unwrap().kind {
        FieldKind::Choice(c) => c,
        other => panic!("{path}: {other:?}"),
    };
    assert_eq!(choices("actuator.model"), ActuatorModel::NAMES);
    assert_eq!(choices("nussbaum.function"), Nussbaum::NAMES);
    assert_eq!(choices("sim.integrator"), Integrator::NAMES);
}

#[test]
fn each_field_carries_its_symbol_which_its_label_starts_with_and_no_two_share() {
    for name in PlantModel::NAMES {
        let scenario = Scenario::default_for(PlantModel::from_name(name).unwrap());
        let mut seen = std::collections::HashMap::new();
        for f in scenario.fields().filter(|f| !f.symbol.is_empty()) {
            assert!(
                f.label == f.symbol
                    || f.label.starts_with(&format!("{}, ", f.symbol))
                    || f.label.starts_with(&format!("{} = ", f.symbol)),
                "{name}: {} labelled {:?} has the symbol {:?}",
                f.path,
                f.label,
                f.symbol
            );
            if let Some(other) = seen.insert(f.symbol, f.path) {
                panic!("{name}: {other} and {} share the symbol {:?}", f.path, f.symbol);
            }
        }
        let symbol = |path: &str| scenario.fields().find(|f| f.path == path).unwrap().symbol;
        assert_eq!(symbol("task.kappa_c"), "κ_c");
        assert_eq!(symbol("sim.out_dt"), "", "a field without a symbol says so");
    }
    let arm = Scenario::default();
    let symbol = |path: &str| arm.fields().find(|f| f.path == path).unwrap().symbol;
    assert_eq!((symbol("direct.k"), symbol("indirect.k1")), ("k", "k1"));
    assert_eq!(symbol("direct.theta0"), "Θ̂(0)");
}

#[test]
fn every_menu_choice_the_page_offers_is_a_name_the_module_reads() {
    use els_playground::ensemble::perturb::{Group, Law, Perturbation};
    use els_playground::plot::Scale;
    use els_playground::sweep::{Metric, MENU};
    for plant in PlantModel::NAMES.map(|n| PlantModel::from_name(n).unwrap()) {
        let s = Scenario::default_for(plant);
        for (name, label) in MENU {
            let metric = Metric::parse(name, s.dofs()).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(metric.name(), name);
            assert!(!label.is_empty());
        }
        // The groups that open first hold fields of the plant's scenario.
        for group in els_playground::scenario::OPEN_GROUPS {
            assert!(s.fields().any(|f| f.group == group), "{group} holds no field");
        }
    }
    for group in Group::ALL {
        for law in Law::ALL {
            let spec = match law {
                Law::Uniform => format!("{}=10%", group.name()),
                Law::Normal => format!("{}={}:10%", group.name(), law.name()),
            };
            let p: Perturbation = spec.parse().unwrap_or_else(|e| panic!("{spec}: {e:?}"));
            assert_eq!((p.group, p.law), (group, law));
            assert!(!law.label().is_empty());
        }
        assert!(!group.label().is_empty());
    }
    for name in Scale::NAMES {
        assert_eq!(Scale::from_name(name).map(Scale::name), Some(name));
    }
    let shown = els_playground::Scheme::SHOWN_AT_FIRST;
    assert!(!shown.is_empty() && shown.iter().all(|s| els_playground::Scheme::ALL.contains(s)));
}
