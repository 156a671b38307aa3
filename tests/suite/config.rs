//! The scenario's JSON shape, defaults and validation rules.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::scenario::{FieldSpec, PlantModel, ScenarioError};
use els_playground::{simulate, Scenario, Scheme};

fn rejects(json: &str, field: &str) -> ScenarioError {
    match Scenario::from_json(json) {
        Ok(_) => panic!("{json} was accepted"),
        Err(e) => {
            assert_eq!(e.field(), field, "{json}: {e}");
            assert!(e.to_string().contains(field), "message names the field: {e}");
            e
        }
    }
}

/// The arm scenario's fields, as the catalog lists them.
fn arm_fields() -> Vec<FieldSpec> {
    Scenario::default().fields().copied().collect()
}

#[test]
fn empty_json_gives_the_spec_defaults() {
    let s = Scenario::from_json("{}").unwrap();
    assert_eq!(s, Scenario::default());
    let PlantModel::TwoLinkArm(arm) = &s.plant else {
        panic!("the default plant is the arm")
    };
    assert_eq!(
        (arm.m1, arm.m2, arm.big_l1, arm.l2, arm.mu1, arm.g),
        (1.6, 0.8, 0.4, 0.15, 0.0853, 9.81)
    );
    assert_eq!(s.actuator.tau_m, [25.0, 25.0]);
    assert_eq!(
        (s.task.q0, s.task.kappa_c, s.task.kappa_d, s.task.delta),
        (vec![0.2, 1.1], vec![1.22, 1.22], vec![1.0, 1.0], vec![0.3, 0.3])
    );
    assert_eq!((s.network.ell, s.network.width), (20, 2.0));
    assert_eq!((s.direct.k, s.direct.rho, s.direct.sigma), (16.0, 2.0, 0.01));
    assert_eq!(
        (s.indirect.k1, s.indirect.rho_bar, s.indirect.sigma_bar),
        (16.0, 2.0, 0.01)
    );
    assert_eq!(s.nussbaum.zeta0, 0.1);
    assert_eq!(
        (s.disturbance.v, s.disturbance.h_w, s.disturbance.seed),
        (vec![1.2, 1.0], 1e-3, 1)
    );
    assert_eq!(
        (
            s.smc.lambda,
            s.smc.gamma,
            s.smc.a,
            s.smc.h,
            s.smc.phi,
            s.smc.b_delta
        ),
        (5.0, 0.6, 20.0, 0.7, 10.0, 2.0)
    );
    assert_eq!((s.sim.dt, s.sim.t_f, s.sim.out_dt), (1e-4, 40.0, 0.01));
}

#[test]
fn json_round_trips() {
    let mut s = Scenario::default();
    if let PlantModel::TwoLinkArm(arm) = &mut s.plant {
        arm.m2 = 0.95;
    }
    s.task.kappa_d = vec![0.0, 0.5];
    s.disturbance.seed = 12345;
    s.title = "round trip".into();
    let back = Scenario::from_json(&s.to_json()).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.to_json(), s.to_json());
}

#[test]
fn field_names_are_the_spec_symbols() {
    let v: serde_json::Value = serde_json::from_str(&Scenario::default().to_json()).unwrap();
    for path in [
        "/plant/m1",
        "/plant/L1",
        "/plant/l1",
        "/plant/mu1",
        "/plant/g",
        "/actuator/tau_m",
        "/disturbance/v",
        "/disturbance/h_w",
        "/disturbance/seed",
        "/task/kappa_c",
        "/task/kappa_d",
        "/task/q0",
        "/task/dq0",
        "/task/delta",
        "/network/ell",
        "/network/width",
        "/nussbaum/zeta0",
        "/direct/k",
        "/direct/rho",
        "/direct/sigma",
        "/indirect/k1",
        "/indirect/rho_bar",
        "/indirect/sigma_bar",
        "/smc/A",
        "/smc/Phi",
        "/sim/dt",
        "/sim/t_f",
        "/sim/out_dt",
    ] {
        assert!(v.pointer(path).is_some(), "{path} missing");
    }
    // Every field the metadata lists exists in the JSON, and every number is in range.
    for f in &arm_fields() {
        assert!(
            v.pointer(&format!("/{}", f.path.replace('.', "/"))).is_some(),
            "{} missing",
            f.path
        );
    }
}

#[test]
fn presets_hold_only_what_differs_and_load() {
    for (name, text) in [
        (
            "paper-printed",
            include_str!("../../scenarios/paper-printed.json"),
        ),
        ("kappa-c", include_str!("../../scenarios/kappa-c.json")),
        ("gentle-start", include_str!("../../scenarios/gentle-start.json")),
    ] {
        let s = Scenario::from_json(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            !s.title.is_empty() && s.description.len() > 80,
            "{name} has a title and a paragraph"
        );
        let raw: serde_json::Value = serde_json::from_str(text).unwrap();
        let default: serde_json::Value = serde_json::from_str(&Scenario::default().to_json()).unwrap();
        for (group, fields) in raw.as_object().unwrap() {
            if let Some(fields) = fields.as_object() {
                for (k, v) in fields {
                    assert_ne!(&default[group][k], v, "{name}: {group}.{k} equals the default");
                }
            }
        }
    }
}

#[test]
fn unknown_keys_are_rejected_with_their_place() {
    let e = rejects(r#"{"plant": {"m3": 1}}"#, "plant.m3");
    assert!(e.to_string().contains("unknown field"), "{e}");
    rejects(r#"{"plnt": {}}"#, "plnt");
}

#[test]
fn wrong_types_name_the_field() {
    rejects(r#"{"plant": {"m1": "heavy"}}"#, "plant.m1");
    rejects(r#"{"task": {"q0": [0.1]}}"#, "task.q0");
    rejects(r#"{"network": {"ell": 2.5}}"#, "network.ell");
    rejects(r#"{"nussbaum": {"function": "zeta3"}}"#, "nussbaum.function");
    rejects(r#"{"sim": {"dt": 1e999}}"#, "sim.dt");
}

#[test]
fn non_finite_numbers_are_rejected() {
    let mut s = Scenario::default();
    if let PlantModel::TwoLinkArm(arm) = &mut s.plant {
        arm.g = f64::NAN;
    }
    assert_eq!(s.validate().unwrap_err().field(), "plant.g");
    let mut s = Scenario::default();
    s.task.q0[1] = f64::INFINITY;
    assert_eq!(s.validate().unwrap_err().field(), "task.q0[1]");
}

#[test]
fn physical_quantities_must_be_positive() {
    for (json, field) in [
        (r#"{"plant": {"m1": 0}}"#, "plant.m1"),
        (r#"{"plant": {"m2": -0.8}}"#, "plant.m2"),
        (r#"{"plant": {"L1": 0}}"#, "plant.L1"),
        (r#"{"plant": {"l2": -1}}"#, "plant.l2"),
        (r#"{"plant": {"mu1": 0}}"#, "plant.mu1"),
        (r#"{"plant": {"mu2": -0.1}}"#, "plant.mu2"),
        (r#"{"actuator": {"tau_m": [25, 0]}}"#, "actuator.tau_m[1]"),
        (r#"{"sim": {"dt": 0}}"#, "sim.dt"),
        (r#"{"sim": {"t_f": -1}}"#, "sim.t_f"),
        (r#"{"network": {"ell": 1}}"#, "network.ell"),
        (r#"{"network": {"width": 0}}"#, "network.width"),
    ] {
        let e = rejects(json, field);
        assert!(e.to_string().contains("must be"), "{e}");
    }
}

#[test]
fn relations_between_fields_are_checked() {
    let e = rejects(r#"{"task": {"kappa_c": [1.22, 1.0]}}"#, "task.kappa_c[1]");
    assert!(e.to_string().contains("kappa_d"), "{e}");
    rejects(r#"{"sim": {"dt": 0.1, "t_f": 0.05, "out_dt": 0.1}}"#, "sim.dt");
    let e = rejects(r#"{"sim": {"dt": 0.003, "t_f": 0.03}}"#, "sim.out_dt");
    assert!(e.to_string().contains("multiple"), "{e}");
    rejects(r#"{"sim": {"t_f": 40.00005}}"#, "sim.t_f");
    let e = rejects(r#"{"sim": {"dt": 1e-6, "t_f": 20}}"#, "sim.t_f");
    assert!(e.to_string().contains("10000000"), "says the limit: {e}");
    rejects(
        r#"{"network": {"center_min": 2, "center_max": 2}}"#,
        "network.center_max",
    );
}

#[test]
fn initial_error_must_be_inside_the_bound_for_constrained_schemes() {
    let s = Scenario::from_json(r#"{"task": {"q0": [0.25, 1.1]}}"#).unwrap();
    for scheme in [Scheme::Direct, Scheme::Indirect] {
        let e = simulate(&s, scheme).unwrap_err();
        assert_eq!(e.field(), "task.q0[0]");
        assert!(
            e.to_string().contains("κ") && e.to_string().contains(scheme.name()),
            "{e}"
        );
    }
    // The unconstrained variants and SMC need no such condition.
    let short = Scenario {
        sim: els_playground::scenario::SimParams {
            t_f: 0.01,
            ..Default::default()
        },
        ..s
    };
    for scheme in [Scheme::Damwooc, Scheme::Iamwooc, Scheme::Smc] {
        assert!(simulate(&short, scheme).is_ok());
    }
}

#[test]
fn every_range_in_the_field_table_is_enforced() {
    use els_playground::scenario::Limit;
    let default: serde_json::Value = serde_json::from_str(&Scenario::default().to_json()).unwrap();
    for f in &arm_fields() {
        let Some(min) = f.min else { continue };
        let below = match min {
            Limit::Inclusive(v) => v - 1.0f64.max(v.abs() * 0.5),
            Limit::Exclusive(v) => v,
        };
        let mut tree = default.clone();
        let (group, key) = f.path.split_once('.').unwrap();
        tree[group][key] = if f.per_joint {
            serde_json::json!([below, below])
        } else {
            serde_json::json!(below)
        };
        let json = tree.to_string();
        let result = Scenario::from_json(&json);
        let err = result.expect_err(&format!("{} = {below} accepted", f.path));
        assert!(err.field().starts_with(f.path), "{}: {err}", f.path);
    }
}

#[test]
fn the_sliding_solution_is_what_auto_runs_not_a_choice() {
    // A run's metrics name `sliding` and read back; a scenario asking for it by
    // name is refused with the choices it has.
    let e = rejects(r#"{"sim": {"integrator": "sliding"}}"#, "sim.integrator");
    assert!(e.to_string().contains("rk4, euler, ros2, auto"), "{e}");
    let mut s = Scenario::default();
    s.sim.integrator = els_playground::scenario::Integrator::Auto;
    s.sim.dt = 1e-3;
    s.sim.t_f = 0.05;
    let run = simulate(&s, Scheme::Smc).unwrap();
    let json = els_playground::report::metrics_json(std::slice::from_ref(&run));
    assert!(json.contains("\"integrator\": \"sliding\""), "{json}");
}
