//! The explorer's maps, as two handles that hold the parsed definition for the
//! whole job: [`MapCells`] runs one cell at a time in a worker; [`MapJob`] on the
//! page keeps the cells finished so far (fed as values, in any order) and draws
//! them, reads a cell under the pointer and says what it holds, and gives the
//! fields a cell sets and grid.csv.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{part_error, read_scenario, read_scheme, read_theme, scenario_error, to_js};
use crate::plot;
use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sweep::{Cell, Sweep};
use crate::text::sig4;

/// A map as the page defines it, in the CLI's words: `vary` as `--vary` takes it
/// (one or two), the scheme, the metric and the seeds per cell.
#[derive(serde::Deserialize)]
struct MapDefinition {
    vary: Vec<String>,
    scheme: String,
    metric: String,
    seeds: u64,
}

fn read_map(scenario: &Scenario, definition: JsValue) -> Result<(Sweep, Scheme), JsValue> {
    use crate::sweep::{Axis, Metric, SweepError};
    let def: MapDefinition = serde_wasm_bindgen::from_value(definition)
        .map_err(|e| part_error("map", &format!("not a map definition: {e}")))?;
    let scheme = read_scheme(&def.scheme).map_err(|_| {
        part_error(
            "map.scheme",
            &format!("unknown scheme {:?}; choose from {}", def.scheme, Scheme::names()),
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

/// The cells of one map, for a worker to run one at a time.
#[wasm_bindgen]
pub struct MapCells {
    sweep: Sweep,
    scheme: Scheme,
}

#[wasm_bindgen]
impl MapCells {
    /// The cells of the map `definition` ({ vary: ["task.q0[0]=0:0.2:32", …],
    /// scheme, metric, seeds }) over `scenario`.
    #[wasm_bindgen(constructor)]
    pub fn new(scenario: JsValue, definition: JsValue) -> Result<MapCells, JsValue> {
        let (sweep, scheme) = read_map(&read_scenario(scenario)?, definition)?;
        Ok(MapCells { sweep, scheme })
    }

    /// Runs cell `c` over its seeds: { c, values, ran, t_end, metric }, and, for a
    /// cell that is not allowed, `not_allowed` ("scenario" or "initial_error") with
    /// `why` (the validation's message, naming the field) and no numbers.
    pub fn run(&self, c: u32) -> Result<JsValue, JsValue> {
        let c = in_map(&self.sweep, c)?;
        let (cell, refusal) = self
            .sweep
            .run_cell(c, self.scheme)
            .map_err(|e| scenario_error(e.error))?;
        Ok(to_js(&MapCell::of(
            c,
            &cell,
            refusal.map(|r| r.error.to_string()),
        ))?)
    }
}

/// Cell `c` of `sweep`, or an `Error` when the map has no such cell.
fn in_map(sweep: &Sweep, c: u32) -> Result<usize, JsValue> {
    let c = c as usize;
    if c >= sweep.len() {
        return Err(part_error(
            "map",
            &format!("cell {c} of a map of {} cells", sweep.len()),
        ));
    }
    Ok(c)
}

/// A map on the page: its definition, checked, and the cells finished so far.
#[wasm_bindgen]
pub struct MapJob {
    sweep: Sweep,
    scheme: Scheme,
    /// Per cell, once it has finished: the cell and why it is not allowed.
    known: Vec<Option<(Cell, Option<String>)>>,
    /// The cells' edges in the pixels of the last picture drawn.
    edges: (Vec<i32>, Vec<i32>),
}

#[derive(Serialize)]
struct AxisInfo {
    path: String,
    label: String,
    log: bool,
    values: Vec<f64>,
}

#[wasm_bindgen]
impl MapJob {
    /// Checks the map `definition` ({ vary: ["task.q0[0]=0:0.2:32", …], scheme,
    /// metric, seeds }) over `scenario`, or gives an `Error` whose `field` names the
    /// part refused (`map.vary1`, `map.metric`, `map.seeds`, …).
    #[wasm_bindgen(constructor)]
    pub fn new(scenario: JsValue, definition: JsValue) -> Result<MapJob, JsValue> {
        let (sweep, scheme) = read_map(&read_scenario(scenario)?, definition)?;
        Ok(MapJob {
            known: vec![None; sweep.len()],
            sweep,
            scheme,
            edges: (Vec::new(), Vec::new()),
        })
    }

    /// The number of cells.
    #[wasm_bindgen(getter)]
    pub fn cells(&self) -> u32 {
        self.sweep.len() as u32
    }

    /// The cells in the order to run them, coarse to fine.
    pub fn order(&self) -> Vec<u32> {
        let (nx, ny) = self.shape();
        crate::sweep::coarse_to_fine(nx, ny)
            .into_iter()
            .map(|c| c as u32)
            .collect()
    }

    /// How many of [`MapJob::order`]'s first cells make each full picture,
    /// coarsest first.
    pub fn levels(&self) -> Vec<u32> {
        let (nx, ny) = self.shape();
        crate::sweep::levels(nx, ny)
            .into_iter()
            .map(|n| n as u32)
            .collect()
    }

    /// The axes: [{ path, label, log, values }].
    pub fn axes(&self) -> Result<JsValue, JsError> {
        let axes: Vec<AxisInfo> = self
            .sweep
            .axes
            .iter()
            .map(|a| AxisInfo {
                path: a.path.clone(),
                label: a.label(),
                log: a.log,
                values: a.values.clone(),
            })
            .collect();
        to_js(&axes)
    }

    /// The metric the cells are coloured by, in words.
    #[wasm_bindgen(getter)]
    pub fn metric(&self) -> String {
        self.sweep.metric.describe(self.sweep.seeds)
    }

    /// The cells finished so far.
    #[wasm_bindgen(getter)]
    pub fn finished(&self) -> u32 {
        self.known.iter().flatten().count() as u32
    }

    /// The cells not run yet: those of a map stopped early or still filling in
    /// (and any whose run failed), drawn faded and counted in the map's legend.
    #[wasm_bindgen(getter, js_name = notRun)]
    pub fn not_run(&self) -> u32 {
        self.known.iter().filter(|k| k.is_none()).count() as u32
    }

    /// The finished cells that are not allowed.
    #[wasm_bindgen(getter, js_name = notAllowed)]
    pub fn not_allowed(&self) -> u32 {
        self.known
            .iter()
            .flatten()
            .filter(|(c, _)| c.not_allowed.is_some())
            .count() as u32
    }

    /// Takes a cell as a worker's `MapCells.run` gave it.
    pub fn add(&mut self, cell: JsValue) -> Result<(), JsError> {
        let cell: MapCell =
            serde_wasm_bindgen::from_value(cell).map_err(|e| JsError::new(&format!("cell: {e}")))?;
        if cell.c >= self.sweep.len() {
            return Err(JsError::new(&format!(
                "cell: {} of a map of {} cells",
                cell.c,
                self.sweep.len()
            )));
        }
        self.known[cell.c] = Some((cell.cell(&self.sweep), cell.why.clone()));
        Ok(())
    }

    /// Draws the map as SVG of `width` × `height` in `theme` ("light" or "dark"): a
    /// cell not yet finished takes the value of the finished cell that stands for it
    /// (`coarse_to_fine`'s blocks), so a coarse picture comes first and refines,
    /// and is drawn faded, the legend counting such cells.
    /// Gives { svg, description (a text alternative) } and keeps the cells' edges
    /// for [`MapJob::cell_at`] and [`MapJob::cell_box`].
    pub fn draw(&mut self, width: u32, height: u32, theme: Option<String>) -> Result<JsValue, JsValue> {
        use plotters::prelude::*;
        #[derive(Serialize)]
        struct MapChart {
            svg: String,
            description: String,
        }
        let theme = read_theme(theme.as_deref())?;
        if !(200..=4000).contains(&width) || !(160..=4000).contains(&height) {
            return Err(JsError::new("map size: width must be 200-4000 and height 160-4000 pixels").into());
        }
        let shown = self.shown();
        let not_run: Vec<bool> = self.known.iter().map(Option::is_none).collect();
        let mut svg = String::new();
        let area = {
            let root = plot::Svg::new(&mut svg, (width, height)).into_drawing_area();
            let drawing = |e: &dyn std::fmt::Display| JsError::new(&format!("drawing the map: {e}"));
            let area = plot::draw_map(&root, &self.sweep, &shown, &not_run, self.scheme, &theme, &[])
                .map_err(|e| drawing(&e))?;
            root.present().map_err(|e| drawing(&e))?;
            area
        };
        self.edges = (area.x_edges, area.y_edges);
        let finished: Vec<Cell> = self.known.iter().flatten().map(|(c, _)| c.clone()).collect();
        Ok(to_js(&MapChart {
            svg,
            description: plot::describe_map(&self.sweep, self.scheme, &finished),
        })?)
    }

    /// The cells' edges in the pixels of the last picture drawn: { x, y } (y empty
    /// for a line map).
    pub fn edges(&self) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct Edges<'a> {
            x: &'a [i32],
            y: &'a [i32],
        }
        to_js(&Edges {
            x: &self.edges.0,
            y: &self.edges.1,
        })
    }

    /// grid.csv of the finished cells, as `els sweep` writes it.
    pub fn csv(&self) -> String {
        let mut csv = self.sweep.header();
        for (cell, _) in self.known.iter().flatten() {
            csv.push_str(&self.sweep.line(cell));
        }
        csv
    }

    /// The cell at (`x`, `y`) in the pixels of the last picture drawn, if any.
    #[wasm_bindgen(js_name = cellAt)]
    pub fn cell_at(&self, x: f64, y: f64) -> Option<u32> {
        let find = |edges: &[i32], v: f64| {
            edges.windows(2).position(|w| {
                let (a, b) = (w[0].min(w[1]) as f64, w[0].max(w[1]) as f64);
                v >= a && v < b
            })
        };
        let (nx, ny) = self.shape();
        let i = find(&self.edges.0, x)?;
        let j = if ny == 1 { 0 } else { find(&self.edges.1, y)? };
        (i < nx).then_some((i * ny + j) as u32)
    }

    /// The box of cell `c` in the pixels of the last picture drawn: [left, top,
    /// right, bottom] (a line map's cells span the picture's height, `height`).
    #[wasm_bindgen(js_name = cellBox)]
    pub fn cell_box(&self, c: u32, height: i32) -> Result<Vec<i32>, JsValue> {
        let c = in_map(&self.sweep, c)?;
        let (_, ny) = self.shape();
        let (i, j) = (c / ny, c % ny);
        let span = |edges: &[i32], k: usize| match (edges.get(k), edges.get(k + 1)) {
            (Some(&a), Some(&b)) => Some((a.min(b), a.max(b))),
            _ => None,
        };
        let (x0, x1) = span(&self.edges.0, i).ok_or_else(|| JsError::new("map: not drawn yet"))?;
        let (y0, y1) = span(&self.edges.1, j).unwrap_or((0, height));
        Ok(vec![x0, y0, x1, y1])
    }

    /// The cell `dx` columns right and `dy` rows up of cell `c`, kept on the map.
    pub fn step(&self, c: u32, dx: i32, dy: i32) -> Result<u32, JsValue> {
        let c = in_map(&self.sweep, c)?;
        let (nx, ny) = self.shape();
        let i = ((c / ny) as i64 + i64::from(dx)).clamp(0, nx as i64 - 1) as usize;
        let j = ((c % ny) as i64 + i64::from(dy)).clamp(0, ny as i64 - 1) as usize;
        Ok((i * ny + j) as u32)
    }

    /// What cell `c` holds, in words: its point, and how its runs went, why it
    /// is not allowed, or that it has not run yet.
    pub fn readout(&self, c: u32) -> Result<String, JsValue> {
        let c = in_map(&self.sweep, c)?;
        let point: Vec<String> = self
            .sweep
            .axes
            .iter()
            .zip(self.sweep.point(c))
            .map(|(a, v)| format!("{} = {}", a.path, sig4(v)))
            .collect();
        let point = point.join(", ");
        let Some((cell, why)) = &self.known[c] else {
            return Ok(format!(
                "{point}: not run yet (shown faded, with the value of a coarser cell)."
            ));
        };
        if cell.not_allowed.is_some() {
            return Ok(format!(
                "{point}: not allowed, so not run: {}",
                why.as_deref().unwrap_or_default()
            ));
        }
        let seeds = self.sweep.seeds;
        let ran = if seeds == 1 {
            if cell.ran == 1.0 {
                "ran to the end".to_string()
            } else {
                format!("stopped at {} s", sig4(cell.t_end))
            }
        } else {
            format!(
                "{} % of {seeds} seeds ran to the end, median end {} s",
                (cell.ran * 100.0).round(),
                sig4(cell.t_end)
            )
        };
        let metric = if !self.sweep.metric.has_column() {
            String::new()
        } else {
            format!("; {} {}", self.metric(), sig4(cell.metric))
        };
        Ok(format!("{point}: {ran}{metric}. Click (or Enter) to load it."))
    }

    /// The fields cell `c` sets, as [{ path, value }] with per-DOF fields whole (an
    /// `e0/kappa` axis sets task.q0): what loading the cell into the view changes.
    /// A cell that is not allowed has its fields too.
    #[wasm_bindgen(js_name = cellFields)]
    pub fn cell_fields(&self, c: u32) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct Set {
            path: &'static str,
            value: serde_json::Value,
        }
        let fields = self
            .sweep
            .fields_of(in_map(&self.sweep, c)?)
            .map_err(scenario_error)?;
        Ok(to_js(
            &fields
                .into_iter()
                .map(|(path, value)| Set { path, value })
                .collect::<Vec<_>>(),
        )?)
    }
}

impl MapJob {
    fn shape(&self) -> (usize, usize) {
        let nx = self.sweep.axes[0].values.len();
        (nx, self.sweep.axes.get(1).map_or(1, |a| a.values.len()))
    }

    /// Every cell as the picture shows it: a finished one as it is, any other with
    /// the value of the finished cell that stands for it, or with no value.
    fn shown(&self) -> Vec<Cell> {
        let (_, ny) = self.shape();
        let done: Vec<bool> = self.known.iter().map(Option::is_some).collect();
        (0..self.sweep.len())
            .map(|c| {
                let stand_in = crate::sweep::stand_in(c, ny, &done).and_then(|s| self.known[s].as_ref());
                match stand_in {
                    Some((cell, _)) => Cell {
                        values: self.sweep.point(c),
                        ..cell.clone()
                    },
                    None => Cell {
                        values: self.sweep.point(c),
                        ran: f64::NAN,
                        t_end: f64::NAN,
                        metric: f64::NAN,
                        not_allowed: None,
                    },
                }
            })
            .collect()
    }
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
    fn of(c: usize, cell: &Cell, why: Option<String>) -> MapCell {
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
    fn cell(&self, sweep: &Sweep) -> Cell {
        let not_allowed = crate::sweep::NotAllowed::ALL
            .into_iter()
            .find(|w| self.not_allowed.as_deref() == Some(not_allowed_name(*w)));
        Cell {
            values: sweep.point(self.c),
            ran: self.ran.unwrap_or(f64::NAN),
            t_end: self.t_end.unwrap_or(f64::NAN),
            metric: self.metric.unwrap_or(f64::NAN),
            not_allowed,
        }
    }
}
