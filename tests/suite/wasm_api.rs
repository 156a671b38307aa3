//! The JS boundary, under `wasm-pack test --node`: scenarios in, traces out,
//! errors as JS `Error`s with the Rust message, and the module still usable after.
#![cfg(target_arch = "wasm32")]

use els_playground::wasm::{presets, run_scheme, validate_scenario, Charts};
use js_sys::{Array, Float64Array, Object, Reflect, JSON};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test as test;

fn js(text: &str) -> JsValue {
    JSON::parse(text).unwrap()
}

fn message(err: JsValue) -> String {
    assert!(err.is_instance_of::<js_sys::Error>(), "a JS Error");
    Reflect::get(&err, &"message".into())
        .unwrap()
        .as_string()
        .unwrap()
}

/// The field a scenario error names, from its `field` property.
fn field_of(err: &JsValue) -> String {
    Reflect::get(err, &"field".into())
        .unwrap()
        .as_string()
        .unwrap_or_default()
}

fn refused<T>(result: Result<T, JsValue>) -> String {
    match result {
        Ok(_) => panic!("accepted"),
        Err(e) => message(e),
    }
}

fn short() -> JsValue {
    js(r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 0.5}}"#)
}

#[test]
fn a_scenario_in_gives_traces_and_metrics_out() {
    let run = run_scheme(short(), "direct", None, None, None).unwrap();
    assert_eq!(run.length(), 51);
    let t = run.column("t").unwrap();
    assert_eq!(t.length(), 51);
    assert_eq!(t.get_index(50), 0.5);
    let columns: Object = run.columns().unwrap();
    let q1: Float64Array = Reflect::get(&columns, &"q1".into()).unwrap().dyn_into().unwrap();
    assert_eq!(q1.get_index(0), 0.2);
    let metrics = run.metrics().unwrap();
    assert_eq!(
        Reflect::get(&metrics, &"status".into())
            .unwrap()
            .as_string()
            .unwrap(),
        "ok"
    );
    assert_eq!(
        Reflect::get(&metrics, &"plain".into())
            .unwrap()
            .as_string()
            .unwrap(),
        "ran the 0.5 s",
        "the status in plain words beside metrics.json's entry"
    );
    let iae = Array::from(&Reflect::get(&metrics, &"iae".into()).unwrap());
    assert!(iae.get(0).as_f64().unwrap() > 0.0);
    assert!(run.csv().starts_with("t,q1,q2,"));
}

#[test]
fn progress_is_reported() {
    let calls = std::rc::Rc::new(std::cell::Cell::new(0u32));
    let counter = calls.clone();
    let f =
        wasm_bindgen::closure::Closure::<dyn FnMut(f64)>::new(move |_: f64| counter.set(counter.get() + 1));
    run_scheme(
        short(),
        "smc",
        Some(f.as_ref().unchecked_ref::<js_sys::Function>().clone()),
        None,
        None,
    )
    .unwrap();
    assert!(calls.get() >= 50, "{} progress calls", calls.get());
}

#[test]
fn bad_values_are_errors_that_name_the_field_and_the_module_stays_usable() {
    for (scenario, field) in [
        (r#"{"plant": {"m1": "heavy"}}"#, "plant.m1"),
        (r#"{"plant": {"m1": null}}"#, "plant.m1"),
        (r#"{"task": {"q0": [1, 2, 3]}}"#, "task.q0"),
        (r#"{"sim": {"dt": -1}}"#, "sim.dt"),
        (r#"{"bogus": 1}"#, "bogus"),
    ] {
        let error = validate_scenario(js(scenario)).err().expect("refused");
        assert_eq!(field_of(&error), field, "{scenario}");
        let err = message(error);
        assert!(err.starts_with(field), "{scenario}: {err}");
    }
    let nan = Object::new();
    let plant = Object::new();
    Reflect::set(&plant, &"g".into(), &JsValue::from_f64(f64::NAN)).unwrap();
    Reflect::set(&nan, &"plant".into(), &plant).unwrap();
    let err = refused(run_scheme(nan.into(), "direct", None, None, None));
    assert!(err.starts_with("plant.g"), "{err}");
    let err = refused(run_scheme(short(), "pid", None, None, None));
    assert!(err.contains("pid"), "{err}");
    // The next valid call succeeds.
    assert!(run_scheme(short(), "indirect", None, None, None).is_ok());
}

#[test]
fn presets_and_charts() {
    let list = Array::from(&presets().unwrap());
    assert_eq!(list.length(), 5);
    let first = list.get(0);
    assert_eq!(
        Reflect::get(&first, &"name".into()).unwrap().as_string().unwrap(),
        "kappa-c"
    );
    let run = run_scheme(short(), "direct", None, None, None).unwrap();
    let mut charts = Charts::new(short()).unwrap();
    charts
        .set_run("direct", &run.columns().unwrap(), run.metrics().unwrap())
        .unwrap();
    assert_eq!(charts.csv("direct").unwrap(), run.csv());
    let look = charts
        .look_for("error1", JsValue::UNDEFINED, JsValue::UNDEFINED)
        .unwrap();
    assert!(
        look.starts_with("Bound κ = 1.22 rad. Largest |e1,1|: Direct (30) 0.2 rad"),
        "{look}"
    );
    let range = charts
        .y_range("tracking1", JsValue::UNDEFINED, JsValue::UNDEFINED)
        .unwrap();
    assert!(
        range[0] < -1.22 && range[1] > 1.22 && range[2] == 0.0,
        "tracking shows its bounds by default: {range:?}"
    );
    let fit = charts
        .y_range("error1", JsValue::UNDEFINED, JsValue::UNDEFINED)
        .unwrap();
    let bounds = charts
        .y_range("error1", JsValue::UNDEFINED, "bounds".into())
        .unwrap();
    assert!(
        fit[1] < 1.0 && bounds[1] > 1.0,
        "errors fit the data: {fit:?} {bounds:?}"
    );
    assert!(charts
        .y_range("error1", JsValue::UNDEFINED, "tight".into())
        .is_err());

    // A pin's curves are read beside the current run's, dashed, under its label.
    charts
        .pin(1, "k = 16", "direct", &run.columns().unwrap())
        .unwrap();
    let t = run.column("t").unwrap().get_index(5);
    let e1 = run.column("e1_1").unwrap().get_index(5);
    let readings = Array::from(&charts.readout("error1", t, JsValue::UNDEFINED).unwrap());
    assert_eq!(readings.length(), 2);
    let read = |k: u32, key: &str| Reflect::get(&readings.get(k), &key.into()).unwrap();
    assert_eq!(read(0, "value").as_f64(), Some(e1));
    assert_eq!(
        read(1, "label").as_string().as_deref(),
        Some("Direct (30), k = 16")
    );
    assert_eq!(read(1, "dashed").as_bool(), Some(true));
    charts.set_scenario(short()).unwrap();
    let readings = Array::from(&charts.readout("error1", t, JsValue::UNDEFINED).unwrap());
    assert_eq!(readings.length(), 1, "a new scenario keeps the pins only");
    charts.unpin(1);
    assert_eq!(
        Array::from(&charts.readout("error1", t, JsValue::UNDEFINED).unwrap()).length(),
        0
    );
    assert!(charts.csv("smc").is_err());
    assert!(
        charts
            .set_run("direct", &Object::new(), JsValue::UNDEFINED)
            .is_err(),
        "columns missing"
    );
}

fn get(value: &JsValue, key: &str) -> JsValue {
    Reflect::get(value, &key.into()).unwrap()
}

#[test]
fn an_ensemble_member_is_its_runs_csv_line_and_its_bands_join_the_charts() {
    use els_playground::wasm::{check_ensemble, ensemble_member, ensemble_table};
    let definition = || {
        js(r#"{"seeds": 3, "first_seed": 1, "fixed_seed": false, "perturb": ["plant=20%"], "draw_seed": 1}"#)
    };
    assert!(check_ensemble(short(), definition())
        .unwrap()
        .starts_with("3 members, noise seeds 1-3"));
    let mut charts = Charts::new(short()).unwrap();
    charts.start_bands("direct", 3).unwrap();
    let mut csv = String::new();
    for k in 0..3 {
        let member = ensemble_member(short(), definition(), "direct", k).unwrap();
        if k == 0 {
            csv = get(&member, "header").as_string().unwrap() + "\n";
        }
        csv += &(get(&member, "line").as_string().unwrap() + "\n");
        let signals: js_sys::Uint8Array = get(&member, "signals").dyn_into().unwrap();
        charts.add_bands("direct", &signals.to_vec()).unwrap();
    }
    assert!(csv.starts_with("scheme,seed,member,plant.m1,"), "{csv}");
    // The bands are over the three runs, every one present at the start.
    let bands = charts.bands_csv("direct").unwrap();
    assert!(bands.lines().nth(1).unwrap().starts_with("0,3,"), "{bands}");
    let table = Array::from(&ensemble_table(&csv, short()).unwrap());
    assert_eq!(table.length(), 1);
    assert_eq!(get(&table.get(0), "runs").as_f64(), Some(3.0));
    let rows = Array::from(&get(&table.get(0), "rows"));
    let iae1 = rows
        .iter()
        .find(|r| get(r, "name").as_string().unwrap() == "iae1")
        .unwrap();
    assert_eq!(get(&iae1, "label").as_string().unwrap(), "IAE e1,1 [rad·s]");
    assert!(get(&iae1, "p5").as_f64().unwrap() <= get(&iae1, "median").as_f64().unwrap());
    // A bad part is named.
    let err = check_ensemble(
        short(),
        js(r#"{"seeds": 0, "first_seed": 1, "fixed_seed": false, "perturb": [], "draw_seed": 1}"#),
    )
    .unwrap_err();
    assert_eq!(field_of(&err), "seeds");
    let err = check_ensemble(short(), js(r#"{"seeds": 2, "first_seed": 1, "fixed_seed": false, "perturb": ["plant=500%"], "draw_seed": 1}"#)).unwrap_err();
    assert_eq!(field_of(&err), "perturb");
}

#[test]
fn a_map_cell_runs_or_says_why_it_is_not_allowed() {
    use els_playground::wasm::{check_map, map_cell};
    let definition =
        || js(r#"{"vary": ["task.q0[0]=0.05:1.3:6"], "scheme": "direct", "metric": "iae1", "seeds": 1}"#);
    let info = check_map(short(), definition()).unwrap();
    assert_eq!(get(&info, "cells").as_f64(), Some(6.0));
    let ran = map_cell(short(), definition(), 0).unwrap();
    assert_eq!(get(&ran, "ran").as_f64(), Some(1.0));
    assert!(get(&ran, "not_allowed").is_null());
    // q0 = 1.3 puts the initial error past its bound κ = κ_c = 1.22 (κ_d = 0).
    let refused = map_cell(short(), definition(), 5).unwrap();
    assert_eq!(get(&refused, "not_allowed").as_string().unwrap(), "initial_error");
    assert!(get(&refused, "why").as_string().unwrap().contains("task.q0"));
    let err = check_map(
        short(),
        js(r#"{"vary": ["task.q0[0]=0:1:900"], "scheme": "direct", "metric": "iae", "seeds": 1}"#),
    )
    .unwrap_err();
    assert_eq!(field_of(&err), "map.vary1");
    let err = check_map(
        short(),
        js(r#"{"vary": ["direct.k=1:2:4"], "scheme": "direct", "metric": "speed", "seeds": 1}"#),
    )
    .unwrap_err();
    assert_eq!(field_of(&err), "map.metric");
}
