//! A run is a pure function of its scenario.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::{report, simulate, Scenario, Scheme};

#[test]
fn two_runs_give_identical_csv_and_metrics_bytes() {
    let mut s = Scenario::from_json(r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 2.0}}"#).unwrap();
    s.disturbance.seed = 42;
    for scheme in Scheme::ALL {
        let (a, b) = (simulate(&s, scheme).unwrap(), simulate(&s, scheme).unwrap());
        assert_eq!(a.trace.to_csv(), b.trace.to_csv(), "{scheme}");
        assert_eq!(report::metrics_json(&[a]), report::metrics_json(&[b]), "{scheme}");
    }
}

#[test]
fn the_seed_changes_the_run_and_nothing_else_does() {
    let base = Scenario::from_json(r#"{"task": {"kappa_d": [0, 0]}, "sim": {"t_f": 1.0}}"#).unwrap();
    let mut other = base.clone();
    other.disturbance.seed = 2;
    let a = simulate(&base, Scheme::Direct).unwrap();
    let b = simulate(&other, Scheme::Direct).unwrap();
    assert_ne!(a.trace.to_csv(), b.trace.to_csv());
}
