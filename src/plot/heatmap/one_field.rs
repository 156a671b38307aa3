//! The map over one field: the value against it as a line with a dot per cell,
//! coloured as the cells of a heat map would be, the cells that are not allowed
//! as hatched columns and those not run yet as faded ones.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::marks::draw_marks_across;
use super::scale::short;
use super::{drawn, edges, label, CellColors, MapArea, MapMark, NOT_ALLOWED, RAN};
use crate::plot::panel::{frame, Chart};
use crate::plot::theme::{text_style, NOT_RUN_OPACITY, TEXT_SIZE};
use crate::plot::{DrawResult, Theme};
use crate::sweep::{Cell, Sweep};

/// Draws the map of `cells` over the sweep's one field into `body`, with `marks`
/// on it; the line joins the cells that ran, and those `not_run` are faded
/// columns. Says where the cells landed.
pub(super) fn draw<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    sweep: &Sweep,
    (cells, not_run): (&[Cell], &[bool]),
    colors: &CellColors,
    theme: &Theme,
    marks: &[&MapMark],
) -> Result<MapArea, DrawingAreaErrorKind<DB::ErrorType>> {
    let x = &sweep.axes[0];
    let xe = edges(x);
    let pad = 0.05 * (colors.hi - colors.lo);
    let (y0, y1) = (colors.lo - pad, colors.hi + pad);
    let mut chart = frame(body, xe[0]..xe[xe.len() - 1], y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x.label())
        .y_desc(sweep.metric.describe(sweep.seeds))
        .label_style(text_style(TEXT_SIZE, theme.text))
        .axis_desc_style(text_style(TEXT_SIZE, theme.text))
        .x_label_formatter(&|p| label(x, *p))
        .y_label_formatter(&|v| short(*v))
        .bold_line_style(theme.grid)
        .light_line_style(theme.fine_grid)
        .draw()?;
    let waiting = |c: usize| not_run.get(c).copied().unwrap_or(false);
    draw_refused_columns(&mut chart, cells, &waiting, &xe, (y0, y1), theme)?;
    let points: Vec<(f64, f64)> = x
        .values
        .iter()
        .zip(cells)
        .enumerate()
        .filter(|&(c, (_, cell))| cell.metric.is_finite() && !waiting(c))
        .map(|(_, (&p, cell))| (drawn(x, p), cell.metric))
        .collect();
    chart.draw_series(LineSeries::new(points.clone(), RAN.stroke_width(1)))?;
    chart.draw_series(
        points
            .iter()
            .map(|&(p, v)| Circle::new((p, v), 3, colors.of(v).filled())),
    )?;
    draw_marks_across(&mut chart, marks, x, (y0, y1), theme)?;
    Ok(MapArea {
        x_edges: xe.iter().map(|&e| chart.backend_coord(&(e, y0)).0).collect(),
        y_edges: Vec::new(),
    })
}

/// The cells not run yet (`waiting`), each a faded grey column from `y0` to `y1`
/// between its edges `xe`; the cells that are not allowed, each a grey column
/// hatched square: the band's height as wide as a cell.
fn draw_refused_columns<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    cells: &[Cell],
    waiting: &dyn Fn(usize) -> bool,
    xe: &[f64],
    (y0, y1): (f64, f64),
    theme: &Theme,
) -> DrawResult<DB> {
    let unrun: Vec<usize> = (0..cells.len()).filter(|&i| waiting(i)).collect();
    if !unrun.is_empty() {
        chart.draw_series(unrun.iter().map(|&i| {
            Rectangle::new(
                [(xe[i], y0), (xe[i + 1], y1)],
                NOT_ALLOWED.mix(NOT_RUN_OPACITY).filled(),
            )
        }))?;
    }
    let refused: Vec<usize> = (0..cells.len())
        .filter(|&i| !cells[i].is_allowed() && !waiting(i))
        .collect();
    if refused.is_empty() {
        return Ok(());
    }
    let hatch = theme.background.stroke_width(1);
    chart.draw_series(
        refused
            .iter()
            .map(|&i| Rectangle::new([(xe[i], y0), (xe[i + 1], y1)], NOT_ALLOWED.filled())),
    )?;
    chart.draw_series(refused.iter().flat_map(|&i| {
        let h = y1 - y0;
        [
            PathElement::new(vec![(xe[i], y0), (xe[i + 1], y0 + 0.5 * h)], hatch),
            PathElement::new(vec![(xe[i], y0 + 0.5 * h), (xe[i + 1], y1)], hatch),
        ]
    }))?;
    Ok(())
}
