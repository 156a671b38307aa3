//! One scheme's run for the page's workers: progress and trace rows streamed to
//! JS as it goes, and the finished run's metrics, table rows and trace columns.

use std::collections::BTreeMap;

use js_sys::{Float64Array, Function, Object, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{read_scenario, read_scheme, scenario_error, to_js};
use crate::report::{summaries_json, Summary};
use crate::sim::{simulate_watched, Run, Status, Trace, Watch};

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

/// metrics.json, byte for byte as `els run` writes it, of `metrics`: an object of
/// scheme name → that scheme's `RunResult.metrics()`, as the page keeps them.
#[wasm_bindgen(js_name = metricsJson)]
pub fn metrics_json(metrics: JsValue) -> Result<String, JsValue> {
    let by_scheme: BTreeMap<String, Summary<'static>> = serde_wasm_bindgen::from_value(metrics)
        .map_err(|e| JsError::new(&format!("metrics: not the metrics of runs: {e}")))?;
    for name in by_scheme.keys() {
        read_scheme(name)?;
    }
    Ok(summaries_json(by_scheme))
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
    /// joint 2 reached its error bound"), which the page and the embed API show,
    /// and `stopped`, a stopped run's end as its legend entry says it.
    pub fn metrics(&self) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct WithPlain<'a> {
            #[serde(flatten)]
            summary: Summary<'a>,
            plain: String,
            /// For a run that stopped, when, as a legend says it: "stopped at 1.328 s".
            stopped: Option<String>,
        }
        let t_end = self.run.t_end();
        to_js(&WithPlain {
            summary: Summary::of(&self.run),
            plain: self.run.status.plain(self.run.dofs, t_end),
            stopped: self
                .run
                .status
                .stop_time()
                .map(|_| format!("stopped at {} s", crate::text::sig4(t_end))),
        })
    }

    /// How the run ended, as `Charts.setRun` takes it: { status (as data: {
    /// status: "ok" } or { status: "barrier", t, joint }, …), chattering (per
    /// degree of freedom, over the integrator's steps), step (the integrator's) }.
    pub fn end(&self) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct Ended<'a> {
            status: Status,
            chattering: &'a [f64],
            step: f64,
        }
        to_js(&Ended {
            status: self.run.status,
            chattering: &self.run.metrics.chattering,
            step: self.run.stats.dt,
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
