//! The runs the page shows, current and pinned, with the bands of an ensemble of
//! the current scenario: kept in WASM for drawing charts ([`view`]), reading
//! values off them and exporting CSV; the bands come from the explorer's module
//! ([`ensemble`]).

use std::cell::RefCell;

use js_sys::{Float64Array, Function, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{read_scenario, read_scheme, to_js};
use crate::plot;
use crate::report::RunEnd;
use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Signal, Status, Trace};

mod ensemble;
mod view;

/// A chart drawn as SVG, with where its plotting area and its legend lie (in SVG
/// pixels) so the page can place a time cursor over the one and check the other.
#[wasm_bindgen(getter_with_clone)]
pub struct Chart {
    pub svg: String,
    /// The chart's title, as drawn in the SVG.
    pub title: String,
    /// The y axis's scale: "fit" or "bounds".
    pub scale: String,
    pub left: i32,
    pub right: i32,
    pub top: i32,
    pub bottom: i32,
    /// The legend strip: [left, top, right, bottom].
    pub legend: Vec<i32>,
    /// Each legend entry as drawn: [{ label, about, left, top, right, bottom }],
    /// `about` saying what the entry means (a scheme's description, what the
    /// reference, a pin or the note on bounds off the axis is), the box in SVG
    /// pixels around its swatch and text.
    pub entries: JsValue,
    pub t0: f64,
    pub t1: f64,
}

/// A pinned set of runs: its id, its label (what differs from the current runs)
/// and its traces.
struct Pin {
    id: u32,
    label: String,
    traces: Vec<(Scheme, Trace)>,
}

/// The runs the page shows, current and pinned, kept for drawing charts, reading
/// values off them and exporting CSV.
#[wasm_bindgen]
pub struct Charts {
    scenario: Scenario,
    traces: Vec<(Scheme, Trace)>,
    /// How the finished current runs ended (a run still in progress has none).
    ends: Vec<(Scheme, RunEnd)>,
    pins: Vec<Pin>,
    /// Where the bands of an ensemble of the current scenario come from: a
    /// function of a band signal's name (see `showBands`).
    bands: Option<Function>,
    /// Per band signal, the band series drawn so far since the bands last changed.
    band_series: RefCell<Vec<(String, Vec<ensemble::BandCurves>)>>,
}

/// How a run ended, from `RunResult.end()`'s { status (the status as data),
/// chattering, step }; None when undefined (a run still in progress).
fn read_end(end: &JsValue) -> Result<Option<RunEnd>, JsError> {
    #[derive(serde::Deserialize)]
    struct Ended {
        status: Status,
        chattering: Vec<f64>,
        step: f64,
    }
    if end.is_undefined() || end.is_null() {
        return Ok(None);
    }
    let e: Ended =
        serde_wasm_bindgen::from_value(end.clone()).map_err(|e| JsError::new(&format!("end: {e}")))?;
    Ok(Some(RunEnd {
        status: e.status,
        chattering: e.chattering,
        step: e.step,
    }))
}

fn read_trace(scheme: Scheme, columns: &JsValue) -> Result<Trace, JsError> {
    Trace::from_columns(|name| {
        let v = Reflect::get(columns, &JsValue::from_str(name)).ok()?;
        v.dyn_ref::<Float64Array>().map(|a| a.to_vec())
    })
    .map_err(|e| JsError::new(&format!("{scheme}: {e}")))
}

/// Replaces the trace of `scheme` in `traces`, kept in the schemes' order.
fn put(traces: &mut Vec<(Scheme, Trace)>, scheme: Scheme, trace: Trace) {
    traces.retain(|(s, _)| *s != scheme);
    traces.push((scheme, trace));
    traces.sort_by_key(|(s, _)| Scheme::ALL.iter().position(|x| x == s));
}

#[wasm_bindgen]
impl Charts {
    /// Charts for `scenario`, with no runs yet.
    #[wasm_bindgen(constructor)]
    pub fn new(scenario: JsValue) -> Result<Charts, JsValue> {
        Ok(Charts {
            scenario: read_scenario(scenario)?,
            traces: Vec::new(),
            ends: Vec::new(),
            pins: Vec::new(),
            bands: None,
            band_series: RefCell::new(Vec::new()),
        })
    }

    /// Starts over with the runs of `scenario`: drops the current runs, keeps the
    /// pins, and keeps the bands only if the scenario is the same. The scenario must be of the same plant as the pins'.
    #[wasm_bindgen(js_name = setScenario)]
    pub fn set_scenario(&mut self, scenario: JsValue) -> Result<(), JsValue> {
        let scenario = read_scenario(scenario)?;
        if scenario.dofs() != self.scenario.dofs() && !self.pins.is_empty() {
            return Err(JsError::new("a scenario of another plant needs new charts").into());
        }
        // The bands belong to an ensemble of one scenario; they stay while it does.
        if scenario != self.scenario {
            self.show_bands(None);
        }
        self.scenario = scenario;
        self.traces.clear();
        self.ends.clear();
        Ok(())
    }

    /// Adds or replaces the run of `scheme` from an object of trace columns (as
    /// `RunResult.columns()` gives them) and, once it has finished, how it ended
    /// (as `RunResult.end()` gives it); undefined while it runs.
    #[wasm_bindgen(js_name = setRun)]
    pub fn set_run(&mut self, scheme: &str, columns: &JsValue, end: JsValue) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        let trace = read_trace(scheme, columns)?;
        let end = read_end(&end)?;
        put(&mut self.traces, scheme, trace);
        self.ends.retain(|(s, _)| *s != scheme);
        if let Some(end) = end {
            self.ends.push((scheme, end));
        }
        Ok(())
    }

    /// Adds the pinned run of `scheme` to the pin `id` (made when new), labelled
    /// `label` on every chart.
    pub fn pin(&mut self, id: u32, label: &str, scheme: &str, columns: &JsValue) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        let trace = read_trace(scheme, columns)?;
        if !self.pins.iter().any(|p| p.id == id) {
            self.pins.push(Pin {
                id,
                label: String::new(),
                traces: Vec::new(),
            });
        }
        let pin = self.pins.iter_mut().find(|p| p.id == id).expect("just added");
        pin.label = label.into();
        put(&mut pin.traces, scheme, trace);
        Ok(())
    }

    /// Renames the pin `id`.
    #[wasm_bindgen(js_name = labelPin)]
    pub fn label_pin(&mut self, id: u32, label: &str) {
        for pin in self.pins.iter_mut().filter(|p| p.id == id) {
            pin.label = label.into();
        }
    }

    /// Drops the pin `id`.
    pub fn unpin(&mut self, id: u32) {
        self.pins.retain(|p| p.id != id);
    }

    /// The signals a chart can show for this scenario's plant, in the page's order:
    /// name (as `svg` takes it and permalinks hold it), title, default scale and
    /// whether the chart has bounds to show.
    pub fn signals(&self) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct SignalInfo {
            name: String,
            title: String,
            scale: &'static str,
            bounded: bool,
        }
        let list: Vec<SignalInfo> = Signal::all(self.scenario.dofs())
            .into_iter()
            .map(|s| {
                let panel = plot::signal_panel(s, &self.scenario, &[]);
                SignalInfo {
                    name: s.name(),
                    title: panel.title,
                    scale: plot::default_scale(s).name(),
                    bounded: !panel.bounds.is_empty(),
                }
            })
            .collect();
        to_js(&list)
    }

    /// What the animation draws the plant with: { kind: "arm", links: [m, …] } or
    /// { kind: "vessel", size (the path's half-size, m) }.
    #[wasm_bindgen(js_name = plantView)]
    pub fn plant_view(&self) -> Result<JsValue, JsError> {
        to_js(&self.scenario.plant.view())
    }

    /// The CSV of the run of `scheme`.
    pub fn csv(&self, scheme: &str) -> Result<String, JsError> {
        let scheme = read_scheme(scheme)?;
        self.traces
            .iter()
            .find(|(s, _)| *s == scheme)
            .map(|(_, t)| t.to_csv())
            .ok_or_else(|| JsError::new(&format!("no run of {scheme} yet")))
    }
}
