//! The chart of a parameter map: over two fields a heat map (one rectangle per
//! cell, a labelled colour bar for numbers, a legend in words for status), over
//! one field a line chart. A log-spaced axis is drawn in log10 of its values.
//! Cells that are not allowed are hatched grey, with their reason in the legend;
//! cells not run yet (a map stopped or still filling in) are drawn faded, with
//! their count in the legend; named points (the presets, say) can be marked and labelled on the map. Its
//! parts: `one_field` and `two_fields` (the two charts), `scale` (the colour
//! scale and its bar), `marks` (the named points), `describe` (the map in words).

mod describe;
mod marks;
mod one_field;
mod scale;
mod two_fields;

pub use describe::describe_map;
pub use marks::{MapMark, MARK_SYNTAX};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::panel::{draw_head, LegendEntry, Mark};
use super::{Svg, Theme};
use crate::scheme::Scheme;
use crate::sweep::{Axis, Cell, Metric, NotAllowed, Sweep};
use scale::{scale_color, short, value_range};

/// A cell that ran to the end, and one that stopped (status maps).
pub const RAN: RGBColor = RGBColor(31, 119, 180);
pub const STOPPED: RGBColor = RGBColor(255, 127, 14);
/// A cell without a finite value.
pub const NO_VALUE: RGBColor = RGBColor(190, 190, 190);
/// A cell that is not allowed (hatched in the background colour).
pub const NOT_ALLOWED: RGBColor = RGBColor(128, 128, 128);

/// Where a map's cells landed, in backend pixels: the edges of the cells along
/// the first axis (left to right) and along the second (bottom to top; none for a
/// map over one field), so a page can tell which cell a pointer is over.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MapArea {
    pub x_edges: Vec<i32>,
    pub y_edges: Vec<i32>,
}

/// How a map colours a cell's value: in words (ran or stopped) on a status map
/// of one seed, else on the scale from `lo` to `hi`; grey without a finite value.
struct CellColors {
    words: bool,
    lo: f64,
    hi: f64,
}

impl CellColors {
    fn of(&self, v: f64) -> RGBColor {
        if !v.is_finite() {
            NO_VALUE
        } else if self.words {
            if v == 1.0 {
                RAN
            } else {
                STOPPED
            }
        } else {
            scale_color((v - self.lo) / (self.hi - self.lo))
        }
    }
}

/// An axis as drawn: log10 of the values of a log-spaced axis.
fn drawn(axis: &Axis, v: f64) -> f64 {
    if axis.log {
        v.log10()
    } else {
        v
    }
}

/// The tick label at `p` on an axis as drawn: the value it stands for.
fn label(axis: &Axis, p: f64) -> String {
    short(if axis.log { 10f64.powf(p) } else { p })
}

/// The cell edges of an axis as drawn: midway between neighbours, half a step
/// beyond the ends.
fn edges(axis: &Axis) -> Vec<f64> {
    let p: Vec<f64> = axis.values.iter().map(|&v| drawn(axis, v)).collect();
    let n = p.len();
    let mut out = vec![p[0] - 0.5 * (p[1] - p[0])];
    out.extend(p.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    out.push(p[n - 1] + 0.5 * (p[n - 1] - p[n - 2]));
    out
}

/// The title of the map of `scheme`: its metric over its fields.
fn map_title(sweep: &Sweep, scheme: Scheme) -> String {
    let paths: Vec<&str> = sweep.axes.iter().map(|a| a.path.as_str()).collect();
    format!(
        "{}: {} over {}",
        scheme.label(),
        sweep.metric.describe(sweep.seeds),
        paths.join(" × ")
    )
}

/// The legend of a map of `cells`, those `not_run` standing in for cells not run
/// yet: the status words when `words`, then the cells without a finite value,
/// those not allowed and those not run, where there are any.
fn map_legend(cells: &[Cell], not_run: &[bool], words: bool) -> Vec<LegendEntry> {
    let run: Vec<Cell> = cells
        .iter()
        .zip(not_run)
        .filter(|(_, &n)| !n)
        .map(|(c, _)| c.clone())
        .collect();
    let cells = &run[..];
    let mut legend = Vec::new();
    if words {
        legend.push(LegendEntry {
            label: "ran to the end".into(),
            color: RAN,
            mark: Mark::Block,
        });
        legend.push(LegendEntry {
            label: "stopped".into(),
            color: STOPPED,
            mark: Mark::Block,
        });
    }
    if cells.iter().any(|c| c.is_allowed() && !c.metric.is_finite()) {
        legend.push(LegendEntry {
            label: "no finite value".into(),
            color: NO_VALUE,
            mark: Mark::Block,
        });
    }
    legend.extend(not_allowed_entry(cells));
    let waiting = not_run.iter().filter(|&&n| n).count();
    if waiting > 0 {
        legend.push(LegendEntry {
            label: format!("not run ({waiting} of {} cells)", not_run.len()),
            color: NOT_ALLOWED,
            mark: Mark::Faded,
        });
    }
    legend
}

/// The legend entry of the cells that are not allowed, with their reasons.
fn not_allowed_entry(cells: &[Cell]) -> Option<LegendEntry> {
    let why: Vec<&str> = NotAllowed::ALL
        .into_iter()
        .filter(|w| cells.iter().any(|c| c.not_allowed == Some(*w)))
        .map(NotAllowed::short)
        .collect();
    if why.is_empty() {
        return None;
    }
    Some(LegendEntry {
        label: format!("not allowed: {}", why.join(", or ")),
        color: NOT_ALLOWED,
        mark: Mark::Hatched,
    })
}

/// Draws the map of `cells` (in the sweep's cell order) for `scheme` into `root`
/// in `theme`'s colours, with `marks` drawn and labelled on it (a mark that does
/// not [fit](MapMark::fits) the map is left out); says where the cells landed.
/// Cell `c` has not run yet when `not_run[c]`: `cells[c]` is then the finished
/// cell that stands in for it (or a cell with no value), drawn faded and counted
/// in the legend. A map whose every cell ran is drawn as [`map_svg`] draws it.
pub fn draw_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sweep: &Sweep,
    cells: &[Cell],
    not_run: &[bool],
    scheme: Scheme,
    theme: &Theme,
    marks: &[MapMark],
) -> Result<MapArea, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&theme.background)?;
    let words = sweep.metric == Metric::Status && sweep.seeds == 1;
    let marks: Vec<&MapMark> = marks.iter().filter(|m| m.fits(sweep).is_ok()).collect();
    let legend = map_legend(cells, not_run, words);
    let (head, _) = draw_head(root, &map_title(sweep, scheme), &legend, theme)?;
    let (_, body) = root.split_vertically(head);
    let values: Vec<f64> = cells.iter().map(|c| c.metric).collect();
    let (lo, hi) = value_range(&values);
    let colors = CellColors { words, lo, hi };
    if sweep.axes.len() == 1 {
        one_field::draw(&body, sweep, (cells, not_run), &colors, theme, &marks)
    } else {
        two_fields::draw(&body, sweep, (cells, not_run), &colors, theme, &marks)
    }
}

/// The map of every cell of the sweep, run, as an SVG document, with `marks` on it.
pub fn map_svg(
    sweep: &Sweep,
    cells: &[Cell],
    scheme: Scheme,
    theme: &Theme,
    marks: &[MapMark],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = Svg::new(&mut svg, (900, 720)).into_drawing_area();
        let run = vec![false; cells.len()];
        draw_map(&root, sweep, cells, &run, scheme, theme, marks)
            .map_err(|e| format!("drawing the map: {e}"))?;
        root.present().map_err(|e| format!("drawing the map: {e}"))?;
    }
    Ok(svg)
}
