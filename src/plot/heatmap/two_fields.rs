//! The map over two fields: a heat map of one rectangle per cell, the cells that
//! are not allowed hatched, those not run yet faded, and for numbers a colour bar
//! at its right.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::marks::draw_marks_on_cells;
use super::scale::draw_colour_bar;
use super::{edges, label, CellColors, MapArea, MapMark, NOT_ALLOWED};
use crate::plot::panel::{frame, Chart};
use crate::plot::theme::{text_style, NOT_RUN_OPACITY, TEXT_SIZE};
use crate::plot::{DrawResult, Theme};
use crate::sweep::{Cell, Sweep};

/// Draws the heat map of `cells` over the sweep's two fields into `body` (those
/// `not_run` faded), with `marks` on it; says where the cells landed.
pub(super) fn draw<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    sweep: &Sweep,
    cells: (&[Cell], &[bool]),
    colors: &CellColors,
    theme: &Theme,
    marks: &[&MapMark],
) -> Result<MapArea, DrawingAreaErrorKind<DB::ErrorType>> {
    let (x, y) = (&sweep.axes[0], &sweep.axes[1]);
    let (xe, ye) = (edges(x), edges(y));
    let (plot, bar) = if colors.words {
        (body.clone(), None)
    } else {
        let (w, _) = body.dim_in_pixel();
        let (plot, bar) = body.split_horizontally(w.saturating_sub(150));
        (plot, Some(bar))
    };
    let mut chart = frame(&plot, xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x.label())
        .y_desc(y.label())
        .label_style(text_style(TEXT_SIZE, theme.text))
        .axis_desc_style(text_style(TEXT_SIZE, theme.text))
        .x_label_formatter(&|p| label(x, *p))
        .y_label_formatter(&|p| label(y, *p))
        .draw()?;
    draw_cells(&mut chart, cells, (&xe, &ye), colors, theme)?;
    draw_marks_on_cells(&mut chart, marks, (x, y), theme)?;
    let area = MapArea {
        x_edges: xe.iter().map(|&e| chart.backend_coord(&(e, ye[0])).0).collect(),
        y_edges: ye.iter().map(|&e| chart.backend_coord(&(xe[0], e)).1).collect(),
    };
    if let Some(bar) = bar {
        draw_colour_bar(
            &bar,
            sweep.metric.describe(sweep.seeds),
            (colors.lo, colors.hi),
            theme,
        )?;
    }
    Ok(area)
}

/// One rectangle per cell between its edges `xe` × `ye` (cells in the sweep's
/// order, the second axis fastest), faded for a cell `not_run`, then the hatching
/// of those not allowed that ran: three diagonals a cell that join their
/// neighbours' into lines across a region.
fn draw_cells<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    (cells, not_run): (&[Cell], &[bool]),
    (xe, ye): (&[f64], &[f64]),
    colors: &CellColors,
    theme: &Theme,
) -> DrawResult<DB> {
    let ny = ye.len() - 1;
    let waiting = |c: usize| not_run.get(c).copied().unwrap_or(false);
    chart.draw_series(cells.iter().enumerate().map(|(c, cell)| {
        let (i, j) = (c / ny, c % ny);
        let fill = if cell.is_allowed() {
            colors.of(cell.metric)
        } else {
            NOT_ALLOWED
        };
        let style = if waiting(c) {
            fill.mix(NOT_RUN_OPACITY).filled()
        } else {
            fill.filled()
        };
        Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], style)
    }))?;
    let hatched_cells: Vec<usize> = (0..cells.len())
        .filter(|&c| !cells[c].is_allowed() && !waiting(c))
        .collect();
    if hatched_cells.is_empty() {
        return Ok(());
    }
    let hatch = theme.background.stroke_width(1);
    let hatched = |x0: f64, x1: f64, y0: f64, y1: f64| {
        let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        [
            vec![(x0, y0), (x1, y1)],
            vec![(x0, ym), (xm, y1)],
            vec![(xm, y0), (x1, ym)],
        ]
        .map(|points| PathElement::new(points, hatch))
    };
    chart.draw_series(hatched_cells.into_iter().flat_map(|c| {
        let (i, j) = (c / ny, c % ny);
        hatched(xe[i], xe[i + 1], ye[j], ye[j + 1])
    }))?;
    Ok(())
}
