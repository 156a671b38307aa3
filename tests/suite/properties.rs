//! Property tests over the scenario space: valid scenarios always simulate to
//! finite traces or a clean stop; invalid input always gives an error naming the
//! field. The number of generated cases is printed (run with --nocapture).
#![cfg(not(target_arch = "wasm32"))]

use els_playground::scenario::{FieldSpec, Limit};
use els_playground::{simulate, Scenario, Scheme, Status};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use serde_json::{json, Value};

/// The arm scenario's fields, as the catalog lists them.
fn arm_fields() -> Vec<FieldSpec> {
    Scenario::default().fields().copied().collect()
}

/// Runs `test` on `cases` draws of `strategy`, panicking with the smallest failing
/// input, and prints how many cases ran.
fn check<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{name}: {e}");
    }
    println!("# property {name}: {cases} generated cases passed");
}

/// A value inside a field's range, from a uniform draw u in [0, 1).
fn inside(min: Option<Limit>, max: Option<Limit>, integer: bool, u: f64) -> f64 {
    let lo = match min {
        Some(Limit::Inclusive(v)) => v,
        Some(Limit::Exclusive(v)) => v + 1e-6_f64.max(v.abs() * 1e-6),
        None => -1e3,
    };
    let hi = match max {
        Some(Limit::Inclusive(v)) => v,
        Some(Limit::Exclusive(v)) => v - 1e-6_f64.max(v.abs() * 1e-6),
        None => 1e3,
    };
    // Spread draws over orders of magnitude for wide positive ranges.
    let v = if lo > 0.0 && hi / lo > 1e3 {
        lo * (hi / lo).powf(u)
    } else {
        lo + (hi - lo) * u
    };
    if integer {
        v.round().clamp(lo.ceil(), hi.floor())
    } else {
        v.clamp(lo, hi)
    }
}

fn set(tree: &mut Value, path: &str, v: Value) {
    let (group, key) = path.split_once('.').unwrap();
    tree[group][key] = v;
}

/// A random valid scenario: every ranged field drawn inside its range, then the
/// rules between fields made true, on a horizon of at most 60 steps.
fn valid_scenario() -> impl Strategy<Value = Value> {
    (
        prop::collection::vec(0.0..1.0f64, arm_fields().len() * 2),
        0usize..4,
        1u64..60,
        1u64..6,
        prop::sample::select(vec![1e-3, 5e-4, 2e-4, 1e-4]),
        0usize..3,
        any::<bool>(),
        (0usize..3, 1u64..4),
    )
        .prop_map(
            |(u, integrator, steps, every, dt, model, deterministic, (digital, ratio))| {
                let mut tree: Value = serde_json::from_str(&Scenario::default().to_json()).unwrap();
                for (k, f) in arm_fields().iter().enumerate() {
                    if f.min.is_none() && f.max.is_none() {
                        continue;
                    }
                    let integer = f.kind == els_playground::scenario::FieldKind::Integer;
                    let draw = |i: usize| inside(f.min, f.max, integer, u[2 * k + i]);
                    let v = if integer {
                        json!(draw(0) as u64)
                    } else if f.per_joint {
                        json!([draw(0), draw(1)])
                    } else {
                        json!(draw(0))
                    };
                    set(&mut tree, f.path, v);
                }
                // The rules that tie fields together.
                for i in 0..2 {
                    let kd = tree["task"]["kappa_d"][i].as_f64().unwrap().min(2.0);
                    let kc = (kd + 0.05 + tree["task"]["kappa_c"][i].as_f64().unwrap() * 0.3).min(3.2);
                    tree["task"]["kappa_d"][i] = json!(kd);
                    tree["task"]["kappa_c"][i] = json!(kc);
                    // Keep the initial error inside the bound so constrained schemes run.
                    let qd0 = if i == 0 { 0.0 } else { 1.0 };
                    let kappa = kc - kd;
                    let frac = tree["task"]["q0"][i].as_f64().unwrap() / 3.2;
                    tree["task"]["q0"][i] = json!(qd0 + 0.9 * kappa * frac);
                }
                let lo = tree["network"]["center_min"].as_f64().unwrap();
                let hi = tree["network"]["center_max"].as_f64().unwrap();
                if hi <= lo {
                    tree["network"]["center_min"] = json!(hi.min(lo).min(99.0));
                    tree["network"]["center_max"] = json!(hi.min(lo).min(99.0) + 1.0);
                }
                tree["network"]["ell"] = json!(tree["network"]["ell"].as_u64().unwrap().min(24));
                let integrator = ["rk4", "euler", "ros2", "auto"][integrator];
                tree["sim"] = json!({
                    "integrator": integrator,
                    "dt": dt, "t_f": dt * steps as f64, "out_dt": dt * every.min(steps) as f64,
                    "rtol": tree["sim"]["rtol"], "atol": tree["sim"]["atol"],
                });
                tree["disturbance"]["h_w"] = json!(dt * (1 + steps % 5) as f64);
                tree["disturbance"]["deterministic"] = json!(deterministic);
                let model = ["saturation", "erf", "saturation"][model];
                tree["actuator"]["model"] = json!(model);
                // Continuous time, or a sampling period a whole multiple of dt or dividing
                // it (then h_w, a multiple of dt, is one of T_s too).
                match digital {
                    0 => tree["digital"] = json!({}),
                    1 => tree["digital"]["ts"] = json!(dt * ratio.min(steps) as f64),
                    _ => tree["digital"]["ts"] = json!(dt / ratio as f64),
                }
                if digital == 1 {
                    tree["disturbance"]["h_w"] = json!(dt * ratio.min(steps) as f64 * (1 + steps % 3) as f64);
                }
                tree
            },
        )
}

fn finite_or_stopped(scenario: &Scenario, scheme: Scheme) -> Result<(), TestCaseError> {
    match simulate(scenario, scheme) {
        Ok(run) => {
            // A run that diverged ends on the last state reached, whose torque or
            // scheme terms may be the non-finite values that stopped it; every other
            // value, and every state, is finite.
            let diverged = matches!(run.status, Status::Diverged { .. });
            let rows = run.trace.len();
            for (name, column) in run.trace.columns() {
                // q, q_d, e1, e2 and the scheme's own state are computed from the state.
                let state = ["t", "theta_hat", "zeta"].contains(&name.as_str())
                    || ["q", "e1_", "e2_"].iter().any(|stem| {
                        name.strip_prefix(stem)
                            .is_some_and(|i| i.parse::<usize>().is_ok())
                    });
                let checked = if diverged && !state {
                    rows.saturating_sub(1)
                } else {
                    rows
                };
                prop_assert!(
                    column.iter().take(checked).all(|v| v.is_finite()),
                    "{scheme}: non-finite {name}"
                );
            }
            let m = &run.metrics;
            prop_assert!(m
                .iae
                .iter()
                .chain(&m.miac)
                .chain(&m.chattering)
                .all(|v| v.is_finite()));
            match run.status {
                Status::Ok => prop_assert!((run.t_end() - scenario.sim.t_f).abs() < 1e-9),
                Status::Barrier { t, .. } | Status::Diverged { t } | Status::StepBudget { t } => {
                    // A stop at t_f itself: the final state was reached, but its
                    // torque or derivative was not finite.
                    prop_assert!((0.0..=scenario.sim.t_f).contains(&t))
                }
            }
        }
        // The only refusal left for a validated scenario: an extreme initial error
        // of a constrained scheme, named as such.
        Err(e) => prop_assert!(e.field().starts_with("task.q0"), "{scheme}: {e}"),
    }
    Ok(())
}

#[test]
fn valid_scenarios_simulate_to_finite_traces_or_a_clean_stop() {
    check(
        "valid scenarios simulate",
        2000,
        (valid_scenario(), 0usize..5),
        |(tree, pick)| {
            let scenario = Scenario::from_json(&tree.to_string());
            prop_assert!(scenario.is_ok(), "{:?}", scenario.err());
            finite_or_stopped(&scenario.unwrap(), Scheme::ALL[pick])
        },
    );
}

/// A field path and a value that breaks it.
fn bad_value() -> impl Strategy<Value = (String, Value, String)> {
    let ranged: Vec<usize> = (0..arm_fields().len())
        .filter(|&k| arm_fields()[k].min.is_some())
        .collect();
    (prop::sample::select(ranged), 0usize..9, -1e300..1e300f64).prop_map(|(k, how, r)| {
        let f = &arm_fields()[k];
        let below = match f.min.unwrap() {
            Limit::Inclusive(v) => v - 1.0 - r.abs().min(1e6),
            Limit::Exclusive(v) => v - r.abs().min(1e6),
        };
        let above = match f.max.unwrap() {
            Limit::Inclusive(v) | Limit::Exclusive(v) => v + 1.0 + r.abs(),
        };
        let (value, field) = match how {
            0 => (
                json!(below),
                if f.per_joint {
                    format!("{}[0]", f.path)
                } else {
                    f.path.to_string()
                },
            ),
            1 => (
                json!(above),
                if f.per_joint {
                    format!("{}[0]", f.path)
                } else {
                    f.path.to_string()
                },
            ),
            2 => (json!("12"), f.path.to_string()),
            3 => (Value::Null, f.path.to_string()),
            4 => (json!(true), f.path.to_string()),
            5 => (json!({"value": 1}), f.path.to_string()),
            6 => (json!(vec![1.0; 1000]), f.path.to_string()),
            7 => (json!([]), f.path.to_string()),
            _ => (json!([[1.0, 2.0]]), f.path.to_string()),
        };
        let value = if f.per_joint && how < 2 {
            json!([value, 0.5])
        } else {
            value
        };
        (f.path.to_string(), value, field)
    })
}

fn nested(depth: usize) -> String {
    format!("{}1{}", "[".repeat(depth), "]".repeat(depth))
}

#[test]
fn invalid_values_are_refused_naming_the_field() {
    check(
        "invalid values refused",
        60000,
        bad_value(),
        |(path, value, field)| {
            let mut tree = json!({});
            let (group, key) = path.split_once('.').unwrap();
            tree[group] = json!({ key: value });
            let err = Scenario::from_json(&tree.to_string());
            prop_assert!(err.is_err(), "{tree} accepted");
            let err = err.unwrap_err();
            // A wrong value is refused at the field (or, for an out-of-range pair, at
            // its entry); a wrong type at the field or inside it.
            let at = err.field();
            prop_assert!(
                at.starts_with(&field) || field.starts_with(at) || at.starts_with(&path),
                "{tree}: {err}"
            );
            Ok(())
        },
    );
}

#[test]
fn hostile_shapes_are_refused_naming_where() {
    let groups = vec![
        "plant",
        "task",
        "sim",
        "smc",
        "__proto__",
        "constructor",
        "prototype",
    ];
    let strategy = (
        prop::sample::select(groups),
        "[a-zA-Z_]{1,12}",
        1usize..200,
        0usize..4,
    );
    check(
        "hostile shapes refused",
        40000,
        strategy,
        |(group, key, depth, how)| {
            let text = match how {
                // An unknown key in a known group, or an unknown group.
                0 => format!(r#"{{"{group}": {{"{key}x": 1}}}}"#),
                // A deeply nested value where a number goes.
                1 => format!(r#"{{"plant": {{"m1": {}}}}}"#, nested(depth)),
                // A huge array where a pair goes.
                2 => format!(r#"{{"task": {{"q0": [{}]}}}}"#, vec!["0.1"; depth * 50].join(",")),
                // Not an object at all.
                _ => nested(depth),
            };
            let err = Scenario::from_json(&text);
            prop_assert!(err.is_err(), "{text} accepted");
            let err = err.unwrap_err();
            let expected = match how {
                0 if ["plant", "task", "sim", "smc"].contains(&group) => format!("{group}.{key}x"),
                0 => group.to_string(),
                1 => "plant.m1".to_string(),
                2 => "task.q0".to_string(),
                _ => String::new(),
            };
            prop_assert!(err.field().starts_with(&expected), "{text}: {err}");
            Ok(())
        },
    );
}
