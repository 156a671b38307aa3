//! The explorer's maps: a definition checked, one cell run in a worker, the fields
//! a cell sets, and the picture of the cells finished so far.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{part_error, read_scenario, read_scheme, read_theme, scenario_error, to_js};
use crate::plot;
use crate::scenario::Scenario;
use crate::scheme::Scheme;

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
