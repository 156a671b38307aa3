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

/// FNV-1a, 64 bits, as the golden digests use.
fn digest(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A chart is the same SVG on every target: the page draws the CLI's bytes (plotters
/// alone would measure each label with the page's fonts on wasm32: src/plot/svg.rs).
/// The digest is the native build's; the WASM test run holds it to the same.
#[test]
fn a_chart_is_the_same_svg_bytes_on_every_target() {
    use els_playground::plot::{figure_svg, Figure};
    let s = Scenario::from_json(r#"{"sim": {"t_f": 0.5}}"#).unwrap();
    let runs: Vec<_> = [Scheme::Direct, Scheme::Smc]
        .map(|scheme| simulate(&s, scheme).unwrap())
        .into();
    let svg = figure_svg(Figure::Errors, &s, &runs).unwrap();
    assert!(svg.contains("<text"), "the chart has its labels");
    assert_eq!(digest(&svg), 0x77071da34c8a4930, "{svg}");
}
