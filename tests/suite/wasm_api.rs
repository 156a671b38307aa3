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

/// The module reads a scenario text once (the page's model checks an edit, then its
/// charts take it): what it gives back is always that of the text read now.
#[test]
fn a_scenario_read_again_reads_as_itself_never_as_the_one_before() {
    let m2 = |scenario: &JsValue| {
        let plant = Reflect::get(scenario, &"plant".into()).unwrap();
        Reflect::get(&plant, &"m2".into()).unwrap().as_f64().unwrap()
    };
    let a = js(r#"{"plant": {"m2": 0.8}}"#);
    let b = js(r#"{"plant": {"m2": 0.9}}"#);
    for (scenario, expected) in [(&a, 0.8), (&a, 0.8), (&b, 0.9), (&a, 0.8)] {
        assert_eq!(m2(&validate_scenario(scenario.clone()).unwrap()), expected);
    }
    let bad = js(r#"{"plant": {"m2": -0.8}}"#);
    for _ in 0..2 {
        let error = validate_scenario(bad.clone()).expect_err("refused each time");
        assert_eq!(field_of(&error), "plant.m2");
    }
    assert_eq!(m2(&validate_scenario(a).unwrap()), 0.8);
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
        let error = validate_scenario(js(scenario)).expect_err("refused");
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
    assert_eq!(list.length(), 8);
    let first = list.get(0);
    assert_eq!(
        Reflect::get(&first, &"name".into()).unwrap().as_string().unwrap(),
        "kappa-c"
    );
    let run = run_scheme(short(), "direct", None, None, None).unwrap();
    let mut charts = Charts::new(short()).unwrap();
    charts
        .set_run("direct", &run.columns().unwrap(), run.end().unwrap())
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
    let readings_at = |charts: &Charts| {
        let readout = charts.readout("error1", t, JsValue::UNDEFINED).unwrap();
        Array::from(&Reflect::get(&readout, &"readings".into()).unwrap())
    };
    let readout = charts.readout("error1", t, JsValue::UNDEFINED).unwrap();
    assert_eq!(
        Reflect::get(&readout, &"time".into())
            .unwrap()
            .as_string()
            .unwrap(),
        format!("t = {} s", els_playground::text::reading(t))
    );
    let readings = readings_at(&charts);
    assert_eq!(readings.length(), 2);
    let read = |k: u32, key: &str| Reflect::get(&readings.get(k), &key.into()).unwrap();
    assert_eq!(read(0, "value").as_f64(), Some(e1));
    assert_eq!(
        read(0, "text").as_string().unwrap(),
        format!("Direct (30): {}", els_playground::text::reading(e1))
    );
    assert_eq!(
        read(1, "label").as_string().as_deref(),
        Some("Direct (30), k = 16")
    );
    assert_eq!(read(1, "dashed").as_bool(), Some(true));
    charts.set_scenario(short()).unwrap();
    assert_eq!(
        readings_at(&charts).length(),
        1,
        "a new scenario keeps the pins only"
    );
    charts.unpin(1);
    assert_eq!(readings_at(&charts).length(), 0);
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
fn ensemble_members_join_the_ensemble_in_member_order_whatever_order_they_come_in() {
    use els_playground::wasm::{EnsembleMembers, EnsembleRuns};
    let definition = || {
        js(r#"{"seeds": 3, "first_seed": 1, "fixed_seed": false, "perturb": ["plant=20%"], "draw_seed": 1}"#)
    };
    let schemes = || js(r#"["direct"]"#);
    let members = EnsembleMembers::new(short(), definition()).unwrap();
    let runs: Vec<JsValue> = (0..3).map(|k| members.run("direct", k).unwrap().into()).collect();
    let mut in_order = EnsembleRuns::new(short(), definition(), schemes()).unwrap();
    let description = in_order.description();
    assert!(
        description.starts_with("3 members, noise seeds 1-3"),
        "{description}"
    );
    assert!(
        in_order.runs_csv().is_none(),
        "no runs.csv before the first member"
    );
    for (k, run) in runs.iter().enumerate() {
        in_order.add("direct", k as u32, run.clone()).unwrap();
    }
    let csv = in_order.runs_csv().unwrap();
    assert!(csv.starts_with("scheme,seed,member,plant.m1,"), "{csv}");
    assert_eq!(csv.lines().count(), 4);
    // The bands are over the three runs, every one present at the start.
    let bands = in_order.bands_csv("direct").unwrap();
    assert!(bands.lines().nth(1).unwrap().starts_with("0,3,"), "{bands}");
    // Members that come out of order (one failed) join in their turn.
    let mut shuffled = EnsembleRuns::new(short(), definition(), schemes()).unwrap();
    shuffled.add("direct", 2, runs[2].clone()).unwrap();
    shuffled.add("direct", 1, JsValue::NULL).unwrap();
    assert!(shuffled.runs_csv().is_none(), "member 0 has not come");
    shuffled.add("direct", 0, runs[0].clone()).unwrap();
    let lines: Vec<String> = shuffled.runs_csv().unwrap().lines().map(String::from).collect();
    let expected: Vec<String> = csv.lines().map(String::from).collect();
    assert_eq!(lines, [&expected[..2], &expected[3..]].concat());
    assert!(
        shuffled.add("direct", 0, runs[0].clone()).is_err(),
        "a member twice"
    );
    let table = Array::from(&in_order.table().unwrap());
    assert_eq!(table.length(), 1);
    assert_eq!(get(&table.get(0), "runs").as_f64(), Some(3.0));
    let rows = Array::from(&get(&table.get(0), "rows"));
    assert_eq!(get(&rows.get(0), "text").as_string().unwrap(), "3 of 3 (100 %)");
    let iae1 = rows
        .iter()
        .find(|r| get(r, "name").as_string().unwrap() == "iae1")
        .unwrap();
    assert_eq!(get(&iae1, "label").as_string().unwrap(), "IAE e1,1 [rad·s]");
    assert!(get(&iae1, "p5").as_f64().unwrap() <= get(&iae1, "median").as_f64().unwrap());
    assert!(get(&iae1, "text").as_string().unwrap().contains(" ["));
    // A bad part is named.
    let refused = |definition: &str| {
        EnsembleRuns::new(short(), js(definition), schemes())
            .err()
            .expect("refused")
    };
    let err = refused(r#"{"seeds": 0, "first_seed": 1, "fixed_seed": false, "perturb": [], "draw_seed": 1}"#);
    assert_eq!(field_of(&err), "seeds");
    let err = refused(
        r#"{"seeds": 2, "first_seed": 1, "fixed_seed": false, "perturb": ["plant=500%"], "draw_seed": 1}"#,
    );
    assert_eq!(field_of(&err), "perturb");
    let err = EnsembleRuns::new(js(r#"{"plant": {"m1": -1}}"#), definition(), schemes())
        .err()
        .expect("refused");
    assert_eq!(field_of(&err), "plant.m1");
}

#[test]
fn the_charts_draw_the_bands_an_ensemble_gives_until_they_are_dropped() {
    use els_playground::wasm::{EnsembleMembers, EnsembleRuns};
    let definition =
        || js(r#"{"seeds": 2, "first_seed": 1, "fixed_seed": false, "perturb": [], "draw_seed": 1}"#);
    let members = EnsembleMembers::new(short(), definition()).unwrap();
    let mut runs = EnsembleRuns::new(short(), definition(), js(r#"["direct"]"#)).unwrap();
    for k in 0..2 {
        runs.add("direct", k, members.run("direct", k).unwrap().into())
            .unwrap();
    }
    let given = JsValue::from(runs.bands("e1_1").unwrap());
    assert_eq!(Array::from(&given).length(), 1, "one scheme's bands");
    assert_eq!(Array::from(&runs.bands("nope").unwrap()).length(), 0);
    // The bands of e1,1 as the ensemble gave them, from a source that hands them
    // over (a function of the band signal's name).
    let source = js_sys::Function::new_with_args("name", "return name === 'e1_1' ? this : [];").bind0(&given);
    let mut charts = Charts::new(short()).unwrap();
    let run = run_scheme(short(), "direct", None, None, None).unwrap();
    charts
        .set_run("direct", &run.columns().unwrap(), run.end().unwrap())
        .unwrap();
    let text = |charts: &Charts| {
        charts
            .describe("error1", JsValue::UNDEFINED, JsValue::UNDEFINED)
            .unwrap()
    };
    let plain = text(&charts);
    assert!(!plain.contains("band"), "{plain}");
    charts.show_bands(Some(source.clone()));
    let banded = text(&charts);
    assert!(
        banded.contains("median of 2 runs") && banded.contains("the 5-95 % band is widest"),
        "{banded}"
    );
    assert_eq!(text(&charts), banded, "asked once, kept");
    charts.show_bands(None);
    assert_eq!(text(&charts), plain);
    // Another scenario drops them; the same one keeps them (the runs go either way).
    charts.show_bands(Some(source.clone()));
    charts.set_scenario(short()).unwrap();
    charts
        .set_run("direct", &run.columns().unwrap(), run.end().unwrap())
        .unwrap();
    assert_eq!(text(&charts), banded);
    charts
        .set_scenario(js(r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 0.4}}"#))
        .unwrap();
    charts
        .set_run("direct", &run.columns().unwrap(), run.end().unwrap())
        .unwrap();
    assert!(!text(&charts).contains("band"));
    // A source that gives something else is refused by name.
    charts.show_bands(Some(js_sys::Function::new_with_args("name", "return 3;")));
    let err = charts
        .describe("error1", JsValue::UNDEFINED, JsValue::UNDEFINED)
        .unwrap_err();
    assert!(message(err.into()).starts_with("bands: expected"));
    charts.show_bands(Some(js_sys::Function::new_with_args(
        "name",
        "throw new Error('freed');",
    )));
    let err = charts
        .describe("error1", JsValue::UNDEFINED, JsValue::UNDEFINED)
        .unwrap_err();
    assert_eq!(
        message(err.into()),
        "bands: the ensemble gave no bands of e1_1: freed"
    );
}

#[test]
fn a_map_cell_runs_or_says_why_it_is_not_allowed() {
    use els_playground::wasm::{MapCells, MapJob};
    let definition =
        || js(r#"{"vary": ["task.q0[0]=0.05:1.3:6"], "scheme": "direct", "metric": "iae1", "seeds": 1}"#);
    let mut job = MapJob::new(short(), definition()).unwrap();
    assert_eq!(job.cells(), 6);
    let cells = MapCells::new(short(), definition()).unwrap();
    let ran = cells.run(0).unwrap();
    assert_eq!(get(&ran, "ran").as_f64(), Some(1.0));
    assert!(get(&ran, "not_allowed").is_null());
    // q0 = 1.3 puts the initial error past its bound κ = κ_c = 1.22 (κ_d = 0).
    let refused = cells.run(5).unwrap();
    assert_eq!(get(&refused, "not_allowed").as_string().unwrap(), "initial_error");
    assert!(get(&refused, "why").as_string().unwrap().contains("task.q0"));
    assert!(job
        .readout(0)
        .unwrap()
        .ends_with("not run yet (shown faded, with the value of a coarser cell)."));
    job.add(ran).unwrap();
    job.add(refused).unwrap();
    assert_eq!((job.finished(), job.not_allowed(), job.not_run()), (2, 1, 4));
    assert!(job
        .readout(0)
        .unwrap()
        .starts_with("task.q0[0] = 0.05: ran to the end; iae1 "));
    assert!(job
        .readout(5)
        .unwrap()
        .starts_with("task.q0[0] = 1.3: not allowed, so not run: "));
    assert_eq!(
        job.csv().lines().count(),
        3,
        "grid.csv: the header and the two cells"
    );
    let err = MapJob::new(
        short(),
        js(r#"{"vary": ["task.q0[0]=0:1:900"], "scheme": "direct", "metric": "iae", "seeds": 1}"#),
    )
    .err()
    .unwrap();
    assert_eq!(field_of(&err), "map.vary1");
    let err = MapJob::new(
        short(),
        js(r#"{"vary": ["direct.k=1:2:4"], "scheme": "direct", "metric": "speed", "seeds": 1}"#),
    )
    .err()
    .unwrap();
    assert_eq!(field_of(&err), "map.metric");
}

#[test]
fn each_map_axis_says_which_field_its_cells_set() {
    let axes = Array::from(&els_playground::wasm::map_axes(short()).unwrap());
    let find = |value: &str| {
        axes.iter()
            .find(|a| get(a, "value").as_string().as_deref() == Some(value))
            .unwrap_or_else(|| panic!("no axis {value}"))
    };
    assert_eq!(get(&find("e0/kappa"), "sets").as_string().unwrap(), "task.q0");
    assert_eq!(get(&find("task.q0[1]"), "sets").as_string().unwrap(), "task.q0");
    assert_eq!(get(&find("direct.k"), "sets").as_string().unwrap(), "direct.k");
}

#[test]
fn the_torque_chart_offers_the_sampled_view_as_data() {
    let auto = || js(r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 0.2, "integrator": "auto"}}"#);
    let run = run_scheme(auto(), "smc", None, None, None).unwrap();
    let mut charts = Charts::new(auto()).unwrap();
    let none = charts.sampled_view("torque1", JsValue::UNDEFINED).unwrap();
    assert!(none.is_undefined(), "nothing without SMC drawn");
    charts
        .set_run("smc", &run.columns().unwrap(), run.end().unwrap())
        .unwrap();
    let offer = charts.sampled_view("torque1", JsValue::UNDEFINED).unwrap();
    let get = |key: &str| Reflect::get(&offer, &key.into()).unwrap();
    assert_eq!(
        get("label").as_string().unwrap(),
        "Sample the controllers at 1 kHz"
    );
    assert_eq!(get("path").as_string().unwrap(), "digital.ts");
    assert_eq!(get("value").as_f64().unwrap(), 1e-3);
    assert!(get("about").as_string().is_some());
    assert!(charts
        .sampled_view("error1", JsValue::UNDEFINED)
        .unwrap()
        .is_undefined());
    assert!(charts.sampled_view("nope", JsValue::UNDEFINED).is_err());
}
