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
