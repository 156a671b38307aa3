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

use crate::plot::{self, Curves, Scale, Signal};
use crate::report::{RunEnd, Summary};
use crate::scenario::{PlantModel, Scenario, ScenarioError};
use crate::scheme::Scheme;
use crate::sim::{simulate_watched, Run, Status, Trace, Watch};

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
        None if value.is_undefined() || value.is_null() => Ok(signal.default_scale()),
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
        })
    }

    /// Starts over with the runs of `scenario`: drops the current runs and keeps
    /// the pins. The scenario must be of the same plant as the pins'.
    #[wasm_bindgen(js_name = setScenario)]
    pub fn set_scenario(&mut self, scenario: JsValue) -> Result<(), JsValue> {
        let scenario = read_scenario(scenario)?;
        if scenario.dofs() != self.scenario.dofs() && !self.pins.is_empty() {
            return Err(JsError::new("a scenario of another plant needs new charts").into());
        }
        self.scenario = scenario;
        self.traces.clear();
        self.ends.clear();
        Ok(())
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
                let panel = s.panel(&self.scenario, &[]);
                SignalInfo {
                    name: s.name(),
                    title: panel.title,
                    scale: s.default_scale().name(),
                    bounded: !panel.bounds.is_empty(),
                }
            })
            .collect();
        to_js(&list)
    }

    /// The current and pinned curves of the schemes named in `only` (all when
    /// undefined).
    fn curves(&self, only: &JsValue) -> Result<Vec<Curves<'_>>, JsError> {
        let names: Option<Vec<String>> = if only.is_undefined() || only.is_null() {
            None
        } else {
            Some(
                serde_wasm_bindgen::from_value(only.clone())
                    .map_err(|e| JsError::new(&format!("schemes: {e}")))?,
            )
        };
        let chosen = |s: &Scheme| names.as_ref().is_none_or(|n| n.iter().any(|x| x == s.name()));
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
        let curves = self.curves(&schemes)?;
        let signal = self.signal(signal)?;
        let mut panel = signal.panel(&self.scenario, &curves);
        panel.scale = read_scale(&scale, signal)?;
        let axis = panel.y_axis();
        Ok(vec![axis.lo, axis.hi, f64::from(u8::from(axis.symlog))])
    }

    /// A text alternative for the chart of `signal` for `schemes` (all when
    /// undefined) over `t_range` (the whole run when undefined): per curve its start,
    /// end, lowest and highest values with their times.
    pub fn describe(&self, signal: &str, schemes: JsValue, t_range: JsValue) -> Result<String, JsError> {
        let (panel, t_range) = self.panel_over(signal, &schemes, &t_range)?;
        Ok(panel.describe(t_range))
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
        let (panel, t_range) = self.panel_over(signal, &schemes, &t_range)?;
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

    /// The panel of `signal` for `schemes` and the time window it is read over.
    fn panel_over(
        &self,
        signal: &str,
        schemes: &JsValue,
        t_range: &JsValue,
    ) -> Result<(plot::Panel<'_>, (f64, f64)), JsError> {
        let curves = self.curves(schemes)?;
        let panel = self.signal(signal)?.panel(&self.scenario, &curves);
        let current: Vec<Curves> = curves.iter().copied().filter(|c| c.pin.is_none()).collect();
        let t_range = read_range(t_range, "t_range")?
            .map_or_else(|| plot::time_window(&self.scenario, &current), |v| (v[0], v[1]));
        Ok((panel, t_range))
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
        let curves = self.curves(&schemes)?;
        let panel = self.signal(signal)?.panel(&self.scenario, &curves);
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
        let curves = self.curves(&schemes)?;
        let signal = self.signal(signal)?;
        let mut panel = signal.panel(&self.scenario, &curves);
        panel.scale = read_scale(&scale, signal)?;
        let current: Vec<Curves> = curves.iter().copied().filter(|c| c.pin.is_none()).collect();
        let t_range = read_range(&t_range, "t_range")?
            .map_or_else(|| plot::time_window(&self.scenario, &current), |v| (v[0], v[1]));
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
