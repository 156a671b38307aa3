//! What one chart shows and what the page reads off it: its SVG with the plot
//! area and legend boxes, its y range, readout, table, text alternative and "what
//! to look for" line.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::ensemble::BandCurves;
use super::{Chart, Charts};
use crate::plot::{self, Scale};
use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Curves, Signal};
use crate::text::reading;
use crate::wasm::{read_theme, to_js};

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

    /// The change of one field offered beside the chart of `signal` for `schemes`
    /// (all when undefined), or undefined: under the torque chart while SMC is drawn
    /// as its sliding solution, sampling the controllers at 1 kHz, and once they are
    /// sampled the way back to continuous time (see `report::sampled_view`). {
    /// label, about, path, value }: the button's words, what it does, the field's
    /// path and the value to set, so that the page restates none of them.
    #[wasm_bindgen(js_name = sampledView)]
    pub fn sampled_view(&self, signal: &str, schemes: JsValue) -> Result<JsValue, JsError> {
        let signal = self.signal(signal)?;
        let drawn: Vec<Scheme> = self
            .curves(&schemes)?
            .iter()
            .filter(|c| c.pin.is_none())
            .map(|c| c.scheme)
            .collect();
        match crate::report::sampled_view(signal, &self.scenario, &drawn) {
            Some(offer) => to_js(&offer),
            None => Ok(JsValue::UNDEFINED),
        }
    }

    /// The curves of the chart of `signal` as a table of `rows` rows evenly spread over
    /// `t_range` (the whole run when undefined), each curve read at its sample nearest
    /// the row's time: { columns: [t, curve names…], rows: [[t, value or null…]],
    /// texts (the same as the table shows them) }.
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
            /// The rows as the table shows them ("–" where a curve has no sample).
            texts: Vec<Vec<String>>,
        }
        if !(2..=2000).contains(&rows) {
            return Err(JsError::new("rows: must be 2-2000"));
        }
        let (view, t_range) = self.view_over(signal, &schemes, &t_range)?;
        let panel = view.panel(&self.scenario);
        let columns = std::iter::once("t [s]".to_string())
            .chain(panel.lines.iter().map(|l| l.name.clone()))
            .collect();
        let rows: Vec<Vec<Option<f64>>> = panel
            .table(t_range, rows as usize)
            .into_iter()
            .map(|(t, values)| std::iter::once(Some(t)).chain(values).collect())
            .collect();
        let texts = rows
            .iter()
            .map(|row| {
                row.iter()
                    .map(|v| v.map_or_else(|| "–".into(), reading))
                    .collect()
            })
            .collect();
        to_js(&Table { columns, rows, texts })
    }

    /// Every curve of `signal` for `schemes` (all when undefined) read at time `t`:
    /// { time (in words), readings: [{ label, color, dashed, value, text }] } with
    /// value null where a curve has no sample there (a run that stopped earlier); a
    /// pinned curve's label names its scheme and its pin.
    pub fn readout(&self, signal: &str, t: f64, schemes: JsValue) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct Reading {
            label: String,
            color: String,
            dashed: bool,
            value: Option<f64>,
            /// "Direct (30): 0.1235", as the readout shows it.
            text: String,
        }
        #[derive(Serialize)]
        struct Readout {
            /// "t = 1.25 s".
            time: String,
            readings: Vec<Reading>,
        }
        let view = self.view(signal, &schemes)?;
        let panel = view.panel(&self.scenario);
        let list: Vec<Reading> = panel
            .values_at(t)
            .into_iter()
            .map(|(line, value)| {
                let c = line.color;
                Reading {
                    text: format!("{}: {}", line.name, value.map_or_else(|| "–".into(), reading)),
                    label: line.name.clone(),
                    color: format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2),
                    dashed: line.dashed,
                    value,
                }
            })
            .collect();
        to_js(&Readout {
            time: format!("t = {} s", reading(t)),
            readings: list,
        })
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
            let root = plot::Svg::new(&mut svg, (width, height)).into_drawing_area();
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
}

impl Charts {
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
            bands: self.bands_of(signal, &Self::chosen(only)?)?,
        })
    }

    fn signal(&self, name: &str) -> Result<Signal, JsError> {
        Signal::from_name(name, self.scenario.dofs())
            .ok_or_else(|| JsError::new(&format!("unknown signal {name:?}")))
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
}
