//! The JS boundary: the only file with `#[wasm_bindgen]`. Scenarios come in as JS
//! objects of the CLI's JSON shape; runs go out as status, metrics and traces
//! copied into owned `Float64Array`s; charts go out as SVG text drawn by the same
//! chart functions the CLI uses; the names the page shows (fields, plants, signals
//! and their titles, metric rows with their numbers) come from the same Rust
//! sources as the CLI's. Every failure reaches JS as an `Error` carrying the Rust
//! message and, for a scenario's, a `field` property with the field's dotted path.

use js_sys::{Float64Array, Function, Object, Reflect, JSON};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use std::cell::RefCell;
use std::rc::Rc;

use crate::ensemble::{BandGrid, BandSeries, BandTrace, Bands};
use crate::plot::{self, Scale};
use crate::report::{RunEnd, Summary};
use crate::scenario::{PlantModel, Scenario, ScenarioError};
use crate::scheme::Scheme;
use crate::sim::{simulate_watched, Run, Status, Trace, Watch};
use crate::sim::{Curves, Signal};

/// Installs the panic hook, once, when the module starts.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The presets shipped in `scenarios/`, embedded at build time.
const PRESETS: [(&str, &str); 5] = [
    ("kappa-c", include_str!("../scenarios/kappa-c.json")),
    ("paper-printed", include_str!("../scenarios/paper-printed.json")),
    ("gentle-start", include_str!("../scenarios/gentle-start.json")),
    (
        "vessel-figure-eight",
        include_str!("../scenarios/vessel-figure-eight.json"),
    ),
    ("vessel-at-rest", include_str!("../scenarios/vessel-at-rest.json")),
];

fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    value
        .serialize(&serializer)
        .map_err(|e| JsError::new(&e.to_string()))
}

/// A JS `Error` whose `field` property names the scenario field it is about, so
/// that the page never has to read the field out of the message.
fn field_error(field: &str, message: &str) -> JsValue {
    let error = js_sys::Error::new(message);
    let _ = Reflect::set(&error, &"field".into(), &field.into());
    error.into()
}

fn scenario_error(e: ScenarioError) -> JsValue {
    // Line and column point into a JSON text the caller never saw.
    let message = e.to_string();
    field_error(e.field(), message.split(" at line ").next().unwrap_or(&message))
}

/// Reads and validates a scenario from a JS object; omitted fields keep defaults.
///
/// The object goes through `JSON.stringify` and then the same parser as the CLI's
/// config files, so unknown keys, arrays of the wrong length and non-numbers are
/// refused with the field named, exactly as in a file (NaN and ±Infinity become
/// null there and are refused as "invalid type: null"). A getter that throws or a
/// cyclic object is refused as unreadable.
fn read_scenario(value: JsValue) -> Result<Scenario, JsValue> {
    if value.is_undefined() || value.is_null() {
        return Ok(Scenario::default());
    }
    let text = JSON::stringify(&value)
        .map_err(|e| {
            let why = Reflect::get(&e, &"message".into())
                .ok()
                .and_then(|m| m.as_string())
                .unwrap_or_default();
            field_error(
                "scenario",
                &format!("scenario: the object cannot be read as JSON: {why}"),
            )
        })?
        .as_string()
        .ok_or_else(|| field_error("scenario", "scenario: expected an object"))?;
    Scenario::from_json(&text).map_err(scenario_error)
}

fn read_scheme(name: &str) -> Result<Scheme, JsError> {
    Scheme::from_name(name).ok_or_else(|| {
        JsError::new(&format!(
            "scheme: unknown scheme {name:?}; choose from direct, indirect, smc, damwooc, iamwooc"
        ))
    })
}

/// The chart colours called `name`: light when None.
fn read_theme(name: Option<&str>) -> Result<plot::Theme, JsError> {
    match name {
        None => Ok(plot::Theme::LIGHT),
        Some(name) => plot::Theme::from_name(name)
            .ok_or_else(|| JsError::new(&format!("theme: unknown theme {name:?}; choose light or dark"))),
    }
}

fn hex(scheme: Scheme) -> String {
    let c = plot::color(scheme);
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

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
        })
        .collect();
    to_js(&list)
}

/// The plants: name, label, how their degrees of freedom are named, and whether
/// the paper speaks of them.
#[wasm_bindgen]
pub fn plants() -> Result<JsValue, JsError> {
    #[derive(Serialize)]
    struct PlantInfo {
        name: &'static str,
        label: &'static str,
        dofs: &'static [crate::catalog::Dof],
        /// Whether the paper speaks of it (its defaults are then the paper's).
        in_the_paper: bool,
    }
    let list: Vec<PlantInfo> = PlantModel::NAMES
        .iter()
        .filter_map(|&n| PlantModel::from_name(n))
        .map(|p| PlantInfo {
            name: p.name(),
            label: p.label(),
            dofs: p.dof_names(),
            in_the_paper: p.in_the_paper(),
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
        .map(|spec| Field {
            spec,
            unit: spec.unit_label(scenario.plant.dof_names()),
            default: defaults
                .pointer(&format!("/{}", spec.path.replace('.', "/")))
                .cloned()
                .unwrap_or_default(),
        })
        .collect();
    Ok(to_js(&list)?)
}

/// The full default scenario (the paper as printed).
#[wasm_bindgen(js_name = defaultScenario)]
pub fn default_scenario() -> Result<JsValue, JsError> {
    to_js(&Scenario::default())
}

/// The shipped presets: name, title, description, the fields they change
/// (`overrides`) and the full scenario.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Preset {
        name: &'static str,
        title: String,
        description: String,
        plant: &'static str,
        overrides: serde_json::Value,
        scenario: Scenario,
    }
    let mut list = Vec::new();
    for (name, text) in PRESETS {
        let scenario = Scenario::from_json(text).map_err(scenario_error)?;
        let mut overrides: serde_json::Value =
            serde_json::from_str(text).map_err(|e| JsError::new(&e.to_string()))?;
        if let Some(map) = overrides.as_object_mut() {
            map.remove("title");
            map.remove("description");
        }
        list.push(Preset {
            name,
            title: scenario.title.clone(),
            description: scenario.description.clone(),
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

/// What a run tells JS as it goes: its progress, and its new trace rows.
struct JsWatch {
    progress: Option<Function>,
    chunk: Option<Function>,
    points: usize,
}

impl Watch for JsWatch {
    fn progress(&mut self, fraction: f64) {
        if let Some(f) = &self.progress {
            // A failing callback must not stop the run.
            let _ = f.call1(&JsValue::NULL, &JsValue::from_f64(fraction));
        }
    }

    fn chunk(&mut self, trace: &Trace, from: usize) {
        let Some(f) = &self.chunk else { return };
        let rows = Object::new();
        for (name, values) in trace.columns() {
            let new = values.get(from..).unwrap_or(&[]);
            let _ = Reflect::set(&rows, &JsValue::from_str(&name), &Float64Array::from(new));
        }
        let _ = f.call2(&JsValue::NULL, &rows, &JsValue::from_f64(from as f64));
    }

    fn chunk_points(&self) -> usize {
        if self.chunk.is_some() {
            self.points.max(1)
        } else {
            0
        }
    }
}

/// Simulates one scheme. `progress`, if given, is called with the fraction done;
/// `chunk`, if given, with the trace's new rows (an object of `Float64Array`
/// columns) and the index of the first, after every `chunk_points` output points
/// and at the end. The run is the same, bit for bit, with or without them.
#[wasm_bindgen(js_name = runScheme)]
pub fn run_scheme(
    scenario: JsValue,
    scheme: &str,
    progress: Option<Function>,
    chunk: Option<Function>,
    chunk_points: Option<u32>,
) -> Result<RunResult, JsValue> {
    let scenario = read_scenario(scenario)?;
    let scheme = read_scheme(scheme)?;
    let mut watch = JsWatch {
        progress,
        chunk,
        points: chunk_points.unwrap_or(1) as usize,
    };
    let run = simulate_watched(&scenario, scheme, &mut watch).map_err(scenario_error)?;
    Ok(RunResult { run })
}

/// A rate study of `scheme`: its run in continuous time and at every rate of the
/// 1-2-5 series from `from` to `to` Hz that the scenario's dt allows, as lines
/// [{ scheme, rate, status, t_end, iae, miac, chattering }] (rate 0: continuous time).
#[wasm_bindgen(js_name = rateStudy)]
pub fn rate_study(scenario: JsValue, scheme: &str, from: f64, to: f64) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let scheme = read_scheme(scheme)?;
    if !(from.is_finite() && to.is_finite() && 0.0 < from && from <= to) {
        return Err(JsError::new(&format!("rates: need 0 < from ≤ to, in Hz (got {from} and {to})")).into());
    }
    let rates = crate::rates::rates(&scenario, from, to);
    if rates.is_empty() {
        return Err(JsError::new(&format!(
            "rates: no rate of the 1-2-5 series from {from} to {to} Hz gives a sampling period that is a whole multiple of sim.dt = {} s or divides it",
            scenario.sim.dt
        ))
        .into());
    }
    let lines = crate::rates::study(&scenario, scheme, &rates).map_err(scenario_error)?;
    Ok(to_js(&lines)?)
}

/// The report of a rate study's `lines` (rateStudy's, of any schemes): the chart
/// as SVG, rates.csv and the summary, as `els rates` writes them; `effort` names the
/// first degree of freedom's generalised force ("τ1"); the chart is drawn in the
/// colours of `theme` ("light", the default and the CLI's, or "dark").
#[wasm_bindgen(js_name = rateReport)]
pub fn rate_report(lines: JsValue, effort: &str, theme: Option<String>) -> Result<JsValue, JsError> {
    let theme = read_theme(theme.as_deref())?;
    #[derive(Serialize)]
    struct Report {
        svg: String,
        csv: String,
        summary: String,
    }
    let lines: Vec<crate::rates::RateLine> =
        serde_wasm_bindgen::from_value(lines).map_err(|e| JsError::new(&format!("rate lines: {e}")))?;
    to_js(&Report {
        svg: plot::rates_svg(&lines, effort, &theme).map_err(|e| JsError::new(&e))?,
        csv: crate::rates::rates_csv(&lines),
        summary: crate::rates::summary(&lines),
    })
}

/// One finished run.
#[wasm_bindgen]
pub struct RunResult {
    run: Run,
}

#[wasm_bindgen]
impl RunResult {
    /// The scheme's name.
    #[wasm_bindgen(getter)]
    pub fn scheme(&self) -> String {
        self.run.scheme.name().into()
    }

    /// The metrics table's rows for this run, as the CLI prints them: a label and one
    /// cell with our number and, where Table 1 has one, the paper's.
    #[wasm_bindgen(js_name = metricRows)]
    pub fn metric_rows(&self) -> Result<JsValue, JsError> {
        to_js(&crate::report::metric_rows(std::slice::from_ref(&self.run)))
    }

    /// The metrics summary, as one entry of the CLI's metrics.json, with `plain`
    /// beside it: the status in plain words ("ran the 40 s", "stopped at 0.11 s:
    /// joint 2 reached its error bound"), which the page and the embed API show.
    pub fn metrics(&self) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct WithPlain<'a> {
            #[serde(flatten)]
            summary: Summary<'a>,
            plain: String,
        }
        to_js(&WithPlain {
            summary: Summary::of(&self.run),
            plain: self.run.status.plain(self.run.dofs, self.run.t_end()),
        })
    }

    /// Names of the trace columns, in CSV order.
    #[wasm_bindgen(js_name = columnNames)]
    pub fn column_names(&self) -> Vec<String> {
        self.run
            .trace
            .columns()
            .iter()
            .map(|(n, _)| n.to_string())
            .collect()
    }

    /// One trace column, copied out of WASM memory.
    pub fn column(&self, name: &str) -> Result<Float64Array, JsError> {
        let cols = self.run.trace.columns();
        let (_, values) = cols
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| JsError::new(&format!("no trace column {name:?}")))?;
        Ok(Float64Array::from(*values))
    }

    /// Every trace column as an object of owned `Float64Array`s.
    pub fn columns(&self) -> Result<Object, JsError> {
        let out = Object::new();
        for (name, values) in self.run.trace.columns() {
            Reflect::set(&out, &JsValue::from_str(&name), &Float64Array::from(values))
                .map_err(|_| JsError::new("cannot build the columns object"))?;
        }
        Ok(out)
    }

    /// The trace as CSV, byte for byte what `els run` writes.
    pub fn csv(&self) -> String {
        self.run.trace.to_csv()
    }

    /// Number of trace points.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> usize {
        self.run.trace.len()
    }
}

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
    /// The bands of an ensemble of the current scenario, per scheme.
    bands: Vec<(Scheme, Bands)>,
    /// The band series drawn so far since the bands last changed.
    band_series: RefCell<Vec<(Scheme, String, Rc<BandSeries>)>>,
}

/// One scheme's band series of a chart, with the runs they are over.
struct BandCurves {
    scheme: Scheme,
    runs: u64,
    series: Rc<BandSeries>,
}

/// What one chart shows: its signal, the runs' curves and the ensembles' bands.
struct View<'a> {
    signal: Signal,
    curves: Vec<Curves<'a>>,
    bands: Vec<BandCurves>,
}

impl View<'_> {
    /// The current runs' curves, without the pins.
    fn current(&self) -> Vec<Curves<'_>> {
        self.curves.iter().copied().filter(|c| c.pin.is_none()).collect()
    }

    fn panel(&self, scenario: &Scenario) -> plot::Panel<'_> {
        let mut panel = plot::signal_panel(self.signal, scenario, &self.curves);
        panel.bands = self
            .bands
            .iter()
            .map(|b| {
                let [_, p5, p25, p50, p75, p95, _] = &b.series.values;
                let label = b.scheme.label();
                plot::Band {
                    label: format!("{label}: median, 50 and 90 % of {} runs", b.runs),
                    name: format!("{label}, median of {} runs", b.runs),
                    about: format!(
                        "{label} over the {} runs of the ensemble: at each time, the dotted median, the darker band holding the middle 50 % of the runs and the lighter one the middle 90 % (5 to 95 %).",
                        b.runs
                    ),
                    color: plot::color(b.scheme),
                    t: &b.series.t,
                    outer: (p5, p95),
                    inner: (p25, p75),
                    median: p50,
                }
            })
            .collect();
        panel
    }
}

/// How a run ended, from its metrics object (`RunResult.metrics()`: `status`,
/// `stop_t`, `stop_joint`, `chattering` and `stats.dt`); None when undefined (a
/// run still in progress).
fn read_end(metrics: &JsValue) -> Result<Option<RunEnd>, JsError> {
    #[derive(serde::Deserialize)]
    struct Step {
        dt: f64,
    }
    #[derive(serde::Deserialize)]
    struct Ended {
        status: String,
        stop_t: Option<f64>,
        stop_joint: Option<usize>,
        chattering: Vec<f64>,
        stats: Step,
    }
    if metrics.is_undefined() || metrics.is_null() {
        return Ok(None);
    }
    let e: Ended = serde_wasm_bindgen::from_value(metrics.clone())
        .map_err(|e| JsError::new(&format!("metrics: {e}")))?;
    let t = || {
        e.stop_t
            .ok_or_else(|| JsError::new(&format!("metrics: a {} run needs stop_t", e.status)))
    };
    let status = match e.status.as_str() {
        "ok" => Status::Ok,
        "barrier" => Status::Barrier {
            t: t()?,
            joint: e.stop_joint.unwrap_or(0),
        },
        "diverged" => Status::Diverged { t: t()? },
        "step_budget" => Status::StepBudget { t: t()? },
        other => {
            return Err(JsError::new(&format!(
                "metrics: unknown status {other:?}; expected ok, barrier, diverged or step_budget"
            )))
        }
    };
    Ok(Some(RunEnd {
        status,
        chattering: e.chattering,
        step: e.stats.dt,
    }))
}

fn read_range(value: &JsValue, name: &str) -> Result<Option<Vec<f64>>, JsError> {
    if value.is_undefined() || value.is_null() {
        return Ok(None);
    }
    let v: Vec<f64> =
        serde_wasm_bindgen::from_value(value.clone()).map_err(|e| JsError::new(&format!("{name}: {e}")))?;
    match v[..] {
        [a, b, ..] if v.len() <= 3 && a.is_finite() && b.is_finite() && a < b => Ok(Some(v)),
        _ => Err(JsError::new(&format!(
            "{name}: expected [low, high] with low < high, both finite"
        ))),
    }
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

fn read_scale(value: &JsValue, signal: Signal) -> Result<Scale, JsError> {
    match value.as_string() {
        None if value.is_undefined() || value.is_null() => Ok(plot::default_scale(signal)),
        Some(name) => Scale::from_name(&name)
            .ok_or_else(|| JsError::new(&format!("scale: unknown scale {name:?}; choose fit or bounds"))),
        None => Err(JsError::new("scale: expected \"fit\" or \"bounds\"")),
    }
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
            bands: Vec::new(),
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
            self.clear_bands();
        }
        self.scenario = scenario;
        self.traces.clear();
        self.ends.clear();
        Ok(())
    }

    /// Starts the bands of `scheme` for an ensemble of `runs` runs of the current
    /// scenario (exact up to 200 runs, P² estimates above), replacing any it had.
    #[wasm_bindgen(js_name = startBands)]
    pub fn start_bands(&mut self, scheme: &str, runs: u32) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        if runs == 0 {
            return Err(JsError::new("bands: an ensemble has at least one run"));
        }
        self.bands.retain(|(s, _)| *s != scheme);
        self.bands
            .push((scheme, Bands::new(&BandGrid::of(&self.scenario), u64::from(runs))));
        self.band_series.borrow_mut().clear();
        Ok(())
    }

    /// Adds one run's band signals (as `ensembleMember` gives them) to the bands of
    /// `scheme`. Feed the runs in member order: P² estimates depend on it.
    #[wasm_bindgen(js_name = addBands)]
    pub fn add_bands(&mut self, scheme: &str, signals: &[u8]) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        let trace = BandTrace::decode(&mut &signals[..])
            .ok_or_else(|| JsError::new("bands: the band signals are not readable"))?;
        let (_, bands) = self
            .bands
            .iter_mut()
            .find(|(s, _)| *s == scheme)
            .ok_or_else(|| JsError::new(&format!("bands: no bands started for {scheme}")))?;
        bands.add(&trace);
        self.band_series.borrow_mut().clear();
        Ok(())
    }

    /// Drops every band.
    #[wasm_bindgen(js_name = clearBands)]
    pub fn clear_bands(&mut self) {
        self.bands.clear();
        self.band_series.borrow_mut().clear();
    }

    /// `bands-<scheme>.csv` of the bands of `scheme`, as `els ensemble` writes it.
    #[wasm_bindgen(js_name = bandsCsv)]
    pub fn bands_csv(&self, scheme: &str) -> Result<String, JsError> {
        let scheme = read_scheme(scheme)?;
        self.bands
            .iter()
            .find(|(s, _)| *s == scheme)
            .map(|(_, b)| b.to_csv())
            .ok_or_else(|| JsError::new(&format!("no bands of {scheme}")))
    }

    /// The band series of `signal` for the schemes `chosen` picks, computed once
    /// per change of the bands.
    fn bands_of(&self, signal: Signal, chosen: &dyn Fn(&Scheme) -> bool) -> Vec<BandCurves> {
        let Some(name) = signal.band_name() else {
            return Vec::new();
        };
        let mut cache = self.band_series.borrow_mut();
        self.bands
            .iter()
            .filter(|(s, b)| chosen(s) && b.runs() > 0)
            .filter_map(|(scheme, bands)| {
                let cached = cache.iter().find(|(s, n, _)| s == scheme && *n == name);
                let series = match cached {
                    Some((_, _, series)) => Rc::clone(series),
                    None => {
                        let series = Rc::new(bands.series(&name)?);
                        cache.push((*scheme, name.clone(), Rc::clone(&series)));
                        series
                    }
                };
                Some(BandCurves {
                    scheme: *scheme,
                    runs: bands.runs(),
                    series,
                })
            })
            .collect()
    }

    /// Adds or replaces the run of `scheme` from an object of trace columns (as
    /// `RunResult.columns()` gives them) and, once it has finished, its `metrics`
    /// (as `RunResult.metrics()` gives them: how it ended); undefined while it runs.
    #[wasm_bindgen(js_name = setRun)]
    pub fn set_run(&mut self, scheme: &str, columns: &JsValue, metrics: JsValue) -> Result<(), JsError> {
        let scheme = read_scheme(scheme)?;
        let trace = read_trace(scheme, columns)?;
        let end = read_end(&metrics)?;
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

    /// Which schemes `only` names (all when undefined).
    fn chosen(only: &JsValue) -> Result<impl Fn(&Scheme) -> bool, JsError> {
        let names: Option<Vec<String>> = if only.is_undefined() || only.is_null() {
            None
        } else {
            Some(
                serde_wasm_bindgen::from_value(only.clone())
                    .map_err(|e| JsError::new(&format!("schemes: {e}")))?,
            )
        };
        Ok(move |s: &Scheme| names.as_ref().is_none_or(|n| n.iter().any(|x| x == s.name())))
    }

    /// The current and pinned curves of the schemes named in `only` (all when
    /// undefined).
    fn curves(&self, only: &JsValue) -> Result<Vec<Curves<'_>>, JsError> {
        let chosen = Self::chosen(only)?;
        let current = self.traces.iter().map(|(scheme, trace)| (scheme, trace, None));
        let pinned = self.pins.iter().flat_map(|p| {
            p.traces
                .iter()
                .map(|(scheme, trace)| (scheme, trace, Some(p.label.as_str())))
        });
        Ok(current
            .chain(pinned)
            .filter(|(s, _, _)| chosen(s))
            .map(|(scheme, trace, pin)| Curves {
                scheme: *scheme,
                trace,
                pin,
            })
            .collect())
    }

    /// What the chart of `signal` shows for the schemes in `only`.
    fn view(&self, signal: &str, only: &JsValue) -> Result<View<'_>, JsError> {
        let signal = self.signal(signal)?;
        Ok(View {
            signal,
            curves: self.curves(only)?,
            bands: self.bands_of(signal, &Self::chosen(only)?),
        })
    }

    fn signal(&self, name: &str) -> Result<Signal, JsError> {
        Signal::from_name(name, self.scenario.dofs())
            .ok_or_else(|| JsError::new(&format!("unknown signal {name:?}")))
    }

    /// The y axis that `signal` needs to show every run in `schemes` (all when
    /// undefined) under `scale` ("fit", "bounds", or the signal's default when
    /// undefined), for side-by-side charts on the same axes: [low, high, symlog]
    /// with symlog 1 when values are drawn as sgn·log10(1+|y|).
    #[wasm_bindgen(js_name = yRange)]
    pub fn y_range(&self, signal: &str, schemes: JsValue, scale: JsValue) -> Result<Vec<f64>, JsError> {
        let view = self.view(signal, &schemes)?;
        let mut panel = view.panel(&self.scenario);
        panel.scale = read_scale(&scale, view.signal)?;
        let axis = panel.y_axis();
        Ok(vec![axis.lo, axis.hi, f64::from(u8::from(axis.symlog))])
    }

    /// A text alternative for the chart of `signal` for `schemes` (all when
    /// undefined) over `t_range` (the whole run when undefined): per curve its start,
    /// end, lowest and highest values with their times.
    pub fn describe(&self, signal: &str, schemes: JsValue, t_range: JsValue) -> Result<String, JsError> {
        let (view, t_range) = self.view_over(signal, &schemes, &t_range)?;
        Ok(view.panel(&self.scenario).describe(t_range))
    }

    /// What to look for in the chart of `signal` for `schemes` (all when undefined)
    /// over `t_range` (the whole run when undefined): one or two sentences in plain
    /// words from the runs' own numbers, and which runs stopped, when and why.
    #[wasm_bindgen(js_name = lookFor)]
    pub fn look_for(&self, signal: &str, schemes: JsValue, t_range: JsValue) -> Result<String, JsError> {
        let curves = self.curves(&schemes)?;
        let signal = self.signal(signal)?;
        let current: Vec<Curves> = curves.iter().copied().filter(|c| c.pin.is_none()).collect();
        let t_range = read_range(&t_range, "t_range")?
            .map_or_else(|| plot::time_window(&self.scenario, &current), |v| (v[0], v[1]));
        Ok(crate::report::look_for(
            signal,
            &self.scenario,
            &curves,
            &self.ends,
            t_range,
        ))
    }

    /// The curves of the chart of `signal` as a table of `rows` rows evenly spread over
    /// `t_range` (the whole run when undefined), each curve read at its sample nearest
    /// the row's time: { columns: [t, curve names…], rows: [[t, value or null…]] }.
    pub fn table(
        &self,
        signal: &str,
        schemes: JsValue,
        t_range: JsValue,
        rows: u32,
    ) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct Table {
            columns: Vec<String>,
            rows: Vec<Vec<Option<f64>>>,
        }
        if !(2..=2000).contains(&rows) {
            return Err(JsError::new("rows: must be 2-2000"));
        }
        let (view, t_range) = self.view_over(signal, &schemes, &t_range)?;
        let panel = view.panel(&self.scenario);
        let columns = std::iter::once("t [s]".to_string())
            .chain(panel.lines.iter().map(|l| l.name.clone()))
            .collect();
        let rows = panel
            .table(t_range, rows as usize)
            .into_iter()
            .map(|(t, values)| std::iter::once(Some(t)).chain(values).collect())
            .collect();
        to_js(&Table { columns, rows })
    }

    /// What the chart of `signal` shows for `schemes`, and the time window it is
    /// read over.
    fn view_over(
        &self,
        signal: &str,
        schemes: &JsValue,
        t_range: &JsValue,
    ) -> Result<(View<'_>, (f64, f64)), JsError> {
        let view = self.view(signal, schemes)?;
        let t_range = read_range(t_range, "t_range")?.map_or_else(
            || plot::time_window(&self.scenario, &view.current()),
            |v| (v[0], v[1]),
        );
        Ok((view, t_range))
    }

    /// Every curve of `signal` for `schemes` (all when undefined) read at time `t`:
    /// [{ label, color, dashed, value }] with value null where a curve has no
    /// sample there (a run that stopped earlier); a pinned curve's label names its
    /// scheme and its pin.
    pub fn readout(&self, signal: &str, t: f64, schemes: JsValue) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct Reading {
            label: String,
            color: String,
            dashed: bool,
            value: Option<f64>,
        }
        let view = self.view(signal, &schemes)?;
        let panel = view.panel(&self.scenario);
        let list: Vec<Reading> = panel
            .values_at(t)
            .into_iter()
            .map(|(line, value)| {
                let c = line.color;
                Reading {
                    label: line.name.clone(),
                    color: format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2),
                    dashed: line.dashed,
                    value,
                }
            })
            .collect();
        to_js(&list)
    }

    /// Draws `signal` for the runs in `schemes` (all when undefined) as SVG of
    /// `width` × `height` pixels, over `t_range` ([low, high]) and `y_range`
    /// ([low, high] or `yRange`'s [low, high, symlog]), each fitted to the data when
    /// undefined, under `scale` as for `yRange`, in the colours of `theme` ("light",
    /// the default, or "dark").
    #[allow(clippy::too_many_arguments)]
    pub fn svg(
        &self,
        signal: &str,
        width: u32,
        height: u32,
        schemes: JsValue,
        t_range: JsValue,
        y_range: JsValue,
        scale: JsValue,
        theme: Option<String>,
    ) -> Result<Chart, JsError> {
        let theme = read_theme(theme.as_deref())?;
        if !(100..=4000).contains(&width) || !(80..=4000).contains(&height) {
            return Err(JsError::new(
                "chart size: width must be 100-4000 and height 80-4000 pixels",
            ));
        }
        // plotters measures text with a DOM element on this target.
        if !Reflect::has(&js_sys::global(), &"document".into()).unwrap_or(false) {
            return Err(JsError::new(
                "charts are drawn on a page with a document, not in a worker or node",
            ));
        }
        let (view, t_range) = self.view_over(signal, &schemes, &t_range)?;
        let mut panel = view.panel(&self.scenario);
        panel.scale = read_scale(&scale, view.signal)?;
        let y_axis = read_range(&y_range, "y_range")?.map(|v| plot::YAxis {
            lo: v[0],
            hi: v[1],
            symlog: v.get(2).is_some_and(|&f| f != 0.0),
        });
        let mut svg = String::new();
        let area = {
            use plotters::prelude::*;
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            root.fill(&theme.background)
                .map_err(|e| JsError::new(&e.to_string()))?;
            let area = plot::draw_panel(&root, &panel, t_range, y_axis, &theme)
                .map_err(|e| JsError::new(&e.to_string()))?;
            root.present().map_err(|e| JsError::new(&e.to_string()))?;
            area
        };
        #[derive(Serialize)]
        struct Entry<'a> {
            label: &'a str,
            about: &'a str,
            left: i32,
            top: i32,
            right: i32,
            bottom: i32,
        }
        let entries: Vec<Entry> = area
            .entries
            .iter()
            .map(|e| Entry {
                label: &e.label,
                about: &e.about,
                left: e.rect.left,
                top: e.rect.top,
                right: e.rect.right,
                bottom: e.rect.bottom,
            })
            .collect();
        let entries = to_js(&entries)?;
        let legend = area.legend;
        Ok(Chart {
            svg,
            title: panel.title.clone(),
            scale: panel.scale.name().into(),
            left: area.plot.left,
            right: area.plot.right,
            top: area.plot.top,
            bottom: area.plot.bottom,
            legend: vec![legend.left, legend.top, legend.right, legend.bottom],
            entries,
            t0: area.t_range.0,
            t1: area.t_range.1,
        })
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

// The robustness explorer: ensembles run member by member in the workers and
// reduced here on the page, and maps run cell by cell.

/// The most members of an ensemble on the page (`els ensemble` takes more).
pub const PAGE_MEMBERS: u64 = 1000;

/// A JS `Error` about part `part` of an ensemble or a map definition.
fn part_error(part: &str, message: &str) -> JsValue {
    field_error(part, &format!("{part}: {message}"))
}

fn read_definition(scenario: &Scenario, definition: JsValue) -> Result<crate::ensemble::Ensemble, JsValue> {
    let def: crate::ensemble::Definition = serde_wasm_bindgen::from_value(definition)
        .map_err(|e| part_error("ensemble", &format!("not an ensemble definition: {e}")))?;
    def.build(scenario.clone(), PAGE_MEMBERS)
        .map_err(|e| part_error(e.part(), &e.to_string()))
}

/// Checks an ensemble `definition` ({ seeds, first_seed, fixed_seed, perturb:
/// ["plant=20%", …], draw_seed }) of `scenario`: its one-line description, or an
/// `Error` whose `field` names the part refused (`seeds`, `first_seed`, `perturb`).
/// Every member is drawn, so a perturbation that leaves no valid scenario is
/// refused here rather than in the middle of the run.
#[wasm_bindgen(js_name = checkEnsemble)]
pub fn check_ensemble(scenario: JsValue, definition: JsValue) -> Result<String, JsValue> {
    let scenario = read_scenario(scenario)?;
    let ensemble = read_definition(&scenario, definition)?;
    for k in 0..ensemble.size() {
        ensemble
            .member(k)
            .map_err(|e| part_error("perturb", &e.to_string()))?;
    }
    Ok(ensemble.describe())
}

/// One run of an ensemble: member `k` of `definition` of `scenario` under
/// `scheme`, as { header, line } (runs.csv's header and the run's line, as `els
/// ensemble` writes them), its status and end time, and its band signals as bytes
/// for `Charts.addBands`.
#[wasm_bindgen(js_name = ensembleMember)]
pub fn ensemble_member(
    scenario: JsValue,
    definition: JsValue,
    scheme: &str,
    k: u32,
) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct MemberRun {
        header: String,
        line: String,
        status: &'static str,
        t_end: f64,
    }
    let scenario = read_scenario(scenario)?;
    let scheme = read_scheme(scheme)?;
    let ensemble = read_definition(&scenario, definition)?;
    if u64::from(k) >= ensemble.size() {
        return Err(part_error(
            "seeds",
            &format!("member {k} of an ensemble of {}", ensemble.size()),
        ));
    }
    let member = ensemble
        .member(u64::from(k))
        .map_err(|e| part_error("perturb", &e.to_string()))?;
    let run = crate::simulate(&member.scenario, scheme).map_err(scenario_error)?;
    let line = crate::ensemble::RunLine::of(&run, &member);
    let csv = crate::ensemble::runs_csv(std::slice::from_ref(&line));
    let (header, line_text) = csv.split_once('\n').unwrap_or((&csv, ""));
    let mut bytes = Vec::new();
    BandGrid::of(ensemble.base()).take(&run.trace).encode(&mut bytes);
    let out = to_js(&MemberRun {
        header: header.into(),
        line: line_text.trim_end().into(),
        status: run.status.name(),
        t_end: run.t_end(),
    })?;
    Reflect::set(&out, &"signals".into(), &js_sys::Uint8Array::from(&bytes[..]))?;
    Ok(out)
}

/// The table of an ensemble from its runs.csv: per scheme { scheme, label, runs,
/// ran, rows: [{ name, label, median, p5, p95, min, max, count }] }, labelled for
/// the plant of `scenario`.
#[wasm_bindgen(js_name = ensembleTable)]
pub fn ensemble_table(runs_csv: &str, scenario: JsValue) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Row {
        name: String,
        label: String,
        #[serde(flatten)]
        spread: crate::ensemble::Spread,
    }
    #[derive(Serialize)]
    struct SchemeTable {
        scheme: &'static str,
        label: &'static str,
        runs: usize,
        ran: usize,
        rows: Vec<Row>,
    }
    let scenario = read_scenario(scenario)?;
    let dofs = scenario.plant.dof_names();
    let spreads = crate::ensemble::spreads(runs_csv)
        .ok_or_else(|| JsError::new("runs.csv: not a file `els ensemble` writes"))?;
    let table: Vec<SchemeTable> = spreads
        .into_iter()
        .map(|s| SchemeTable {
            scheme: s.scheme.name(),
            label: s.scheme.label(),
            runs: s.runs,
            ran: s.ran,
            rows: s
                .spreads
                .into_iter()
                .map(|(name, spread)| Row {
                    label: crate::ensemble::column_label(&name, dofs),
                    name,
                    spread,
                })
                .collect(),
        })
        .collect();
    Ok(to_js(&table)?)
}

/// A map as the page defines it, in the CLI's words: `vary` as `--vary` takes it
/// (one or two), the scheme, the metric and the seeds per cell.
#[derive(serde::Deserialize)]
struct MapDefinition {
    vary: Vec<String>,
    scheme: String,
    metric: String,
    seeds: u64,
}

fn read_map(scenario: &Scenario, definition: JsValue) -> Result<(crate::sweep::Sweep, Scheme), JsValue> {
    use crate::sweep::{Axis, Metric, Sweep, SweepError};
    let def: MapDefinition = serde_wasm_bindgen::from_value(definition)
        .map_err(|e| part_error("map", &format!("not a map definition: {e}")))?;
    let scheme = read_scheme(&def.scheme).map_err(|_| {
        part_error(
            "map.scheme",
            &format!(
                "unknown scheme {:?}; choose from direct, indirect, smc, damwooc, iamwooc",
                def.scheme
            ),
        )
    })?;
    let axes = def
        .vary
        .iter()
        .enumerate()
        .map(|(i, v)| Axis::parse(v, scenario).map_err(|e| part_error(&format!("map.vary{}", i + 1), &e)))
        .collect::<Result<Vec<_>, _>>()?;
    let metric = Metric::parse(&def.metric, scenario.dofs()).map_err(|e| part_error("map.metric", &e))?;
    let sweep = Sweep::new(scenario.clone(), axes, metric, def.seeds).map_err(|e| match e {
        SweepError::Axes(m) => part_error("map.vary", &m),
        SweepError::Seeds(m) => part_error("map.seeds", &m),
    })?;
    Ok((sweep, scheme))
}

/// Checks a map `definition` ({ vary: ["task.q0[0]=0:0.2:32", …], scheme, metric,
/// seeds }) of `scenario`: { cells, shape: [nx, ny], order (the cells
/// coarse to fine), levels (how many of them make each full picture, coarsest
/// first), axes: [{
/// path, log, values }], metric }, or an `Error` whose
/// `field` names the part refused (`map.vary1`, `map.metric`, `map.seeds`, …).
#[wasm_bindgen(js_name = checkMap)]
pub fn check_map(scenario: JsValue, definition: JsValue) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct AxisInfo {
        path: String,
        log: bool,
        values: Vec<f64>,
    }
    #[derive(Serialize)]
    struct MapInfo {
        cells: usize,
        shape: [usize; 2],
        order: Vec<usize>,
        /// How many of `order`'s cells make each full picture, coarsest first.
        levels: Vec<usize>,
        axes: Vec<AxisInfo>,
        metric: String,
    }
    let scenario = read_scenario(scenario)?;
    let (sweep, _) = read_map(&scenario, definition)?;
    let nx = sweep.axes[0].values.len();
    let ny = sweep.axes.get(1).map_or(1, |a| a.values.len());
    Ok(to_js(&MapInfo {
        cells: sweep.len(),
        shape: [nx, ny],
        order: crate::sweep::coarse_to_fine(nx, ny),
        levels: crate::sweep::levels(nx, ny),
        axes: sweep
            .axes
            .iter()
            .map(|a| AxisInfo {
                path: a.path.clone(),
                log: a.log,
                values: a.values.clone(),
            })
            .collect(),
        metric: sweep.metric.describe(sweep.seeds),
    })?)
}

/// One cell of a map: { c, values, ran, t_end, metric } over its seeds, and, for
/// a cell that is not allowed, `not_allowed` ("scenario" or "initial_error") with
/// `why` (the validation's message, naming the field) and NaN numbers.
#[wasm_bindgen(js_name = mapCell)]
pub fn map_cell(scenario: JsValue, definition: JsValue, c: u32) -> Result<JsValue, JsValue> {
    let scenario = read_scenario(scenario)?;
    let (sweep, scheme) = read_map(&scenario, definition)?;
    let c = c as usize;
    if c >= sweep.len() {
        return Err(part_error(
            "map",
            &format!("cell {c} of a map of {} cells", sweep.len()),
        ));
    }
    let cell = match sweep.check(c, scheme) {
        Err(refusal) => MapCell::of(c, &sweep.refused(c, refusal.why), Some(refusal.error.to_string())),
        Ok(cell) => {
            let outcomes = (0..sweep.seeds)
                .map(|k| {
                    crate::simulate(&sweep.seeded(&cell, k), scheme)
                        .map(|run| sweep.outcome(&run))
                        .map_err(scenario_error)
                })
                .collect::<Result<Vec<_>, _>>()?;
            MapCell::of(c, &sweep.cell(c, &outcomes), None)
        }
    };
    Ok(to_js(&cell)?)
}

/// The fields cell `c` of a map sets, as [{ path, value }] with per-DOF fields
/// whole (an `e0/kappa` axis sets task.q0): what loading the cell into the view
/// changes. A cell that is not allowed has its fields too.
#[wasm_bindgen(js_name = mapCellFields)]
pub fn map_cell_fields(scenario: JsValue, definition: JsValue, c: u32) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Set {
        path: &'static str,
        value: serde_json::Value,
    }
    let scenario = read_scenario(scenario)?;
    let (sweep, _) = read_map(&scenario, definition)?;
    if c as usize >= sweep.len() {
        return Err(part_error(
            "map",
            &format!("cell {c} of a map of {} cells", sweep.len()),
        ));
    }
    let fields = sweep.fields_of(c as usize).map_err(scenario_error)?;
    Ok(to_js(
        &fields
            .into_iter()
            .map(|(path, value)| Set { path, value })
            .collect::<Vec<_>>(),
    )?)
}

/// A map's cell as JS sees it (NaN numbers go as null).
#[derive(Serialize, serde::Deserialize)]
struct MapCell {
    c: usize,
    values: Vec<f64>,
    ran: Option<f64>,
    t_end: Option<f64>,
    metric: Option<f64>,
    not_allowed: Option<String>,
    why: Option<String>,
}

fn not_allowed_name(why: crate::sweep::NotAllowed) -> &'static str {
    match why {
        crate::sweep::NotAllowed::Scenario => "scenario",
        crate::sweep::NotAllowed::InitialError => "initial_error",
    }
}

impl MapCell {
    fn of(c: usize, cell: &crate::sweep::Cell, why: Option<String>) -> MapCell {
        let finite = |v: f64| Some(v).filter(|v| !v.is_nan());
        MapCell {
            c,
            values: cell.values.clone(),
            ran: finite(cell.ran),
            t_end: finite(cell.t_end),
            metric: finite(cell.metric),
            not_allowed: cell.not_allowed.map(|w| not_allowed_name(w).to_string()),
            why,
        }
    }

    /// The cell back, to the bit (NaN where JS has null).
    fn cell(&self, sweep: &crate::sweep::Sweep) -> crate::sweep::Cell {
        let not_allowed = crate::sweep::NotAllowed::ALL
            .into_iter()
            .find(|w| self.not_allowed.as_deref() == Some(not_allowed_name(*w)));
        crate::sweep::Cell {
            values: sweep.point(self.c),
            ran: self.ran.unwrap_or(f64::NAN),
            t_end: self.t_end.unwrap_or(f64::NAN),
            metric: self.metric.unwrap_or(f64::NAN),
            not_allowed,
        }
    }
}

/// Draws the map of `definition` over `scenario` from the cells finished so far
/// (`cells`, as `mapCell` gives them, in any order) as SVG of `width` × `height`
/// in `theme` ("light" or "dark"): a cell not yet finished takes the value of the
/// finished cell that stands for it (`coarse_to_fine`'s blocks), so a coarse
/// picture comes first and refines. Gives { svg, x_edges, y_edges (the cells'
/// edges in SVG pixels), csv (grid.csv of the finished cells, as `els sweep` writes
/// it), description (a text alternative) }.
#[wasm_bindgen(js_name = mapSvg)]
pub fn map_svg(
    scenario: JsValue,
    definition: JsValue,
    cells: JsValue,
    width: u32,
    height: u32,
    theme: Option<String>,
) -> Result<JsValue, JsValue> {
    use plotters::prelude::*;
    #[derive(Serialize)]
    struct MapChart {
        svg: String,
        x_edges: Vec<i32>,
        y_edges: Vec<i32>,
        csv: String,
        description: String,
    }
    let scenario = read_scenario(scenario)?;
    let (sweep, scheme) = read_map(&scenario, definition)?;
    let theme = read_theme(theme.as_deref())?;
    if !(200..=4000).contains(&width) || !(160..=4000).contains(&height) {
        return Err(JsError::new("map size: width must be 200-4000 and height 160-4000 pixels").into());
    }
    let finished: Vec<MapCell> =
        serde_wasm_bindgen::from_value(cells).map_err(|e| JsError::new(&format!("cells: {e}")))?;
    let mut known: Vec<Option<crate::sweep::Cell>> = vec![None; sweep.len()];
    for cell in finished.iter().filter(|c| c.c < sweep.len()) {
        known[cell.c] = Some(cell.cell(&sweep));
    }
    let done: Vec<bool> = known.iter().map(Option::is_some).collect();
    let ny = sweep.axes.get(1).map_or(1, |a| a.values.len());
    // Before any cell finishes, every cell is drawn as having no value.
    let nothing = |c: usize| crate::sweep::Cell {
        values: sweep.point(c),
        ran: f64::NAN,
        t_end: f64::NAN,
        metric: f64::NAN,
        not_allowed: None,
    };
    let shown: Vec<crate::sweep::Cell> = (0..sweep.len())
        .map(
            |c| match crate::sweep::stand_in(c, ny, &done).and_then(|s| known[s].clone()) {
                Some(cell) => crate::sweep::Cell {
                    values: sweep.point(c),
                    ..cell
                },
                None => nothing(c),
            },
        )
        .collect();
    let mut svg = String::new();
    let area = {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let drawing = |e: &dyn std::fmt::Display| JsError::new(&format!("drawing the map: {e}"));
        let area = plot::draw_map(&root, &sweep, &shown, scheme, &theme, &[]).map_err(|e| drawing(&e))?;
        root.present().map_err(|e| drawing(&e))?;
        area
    };
    let finished: Vec<crate::sweep::Cell> = known.into_iter().flatten().collect();
    let mut csv = sweep.header();
    for cell in &finished {
        csv.push_str(&sweep.line(cell));
    }
    Ok(to_js(&MapChart {
        svg,
        x_edges: area.x_edges,
        y_edges: area.y_edges,
        csv,
        description: plot::describe_map(&sweep, scheme, &finished),
    })?)
}
