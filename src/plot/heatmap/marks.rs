//! Named points on a map (the presets, say): how one is written and checked
//! against the map's axes, and how it is drawn and labelled on either chart.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::drawn;
use crate::plot::panel::Chart;
use crate::plot::theme::{text_style, TEXT_SIZE};
use crate::plot::{DrawResult, Theme};
use crate::sweep::{Axis, Sweep};

/// A named point to mark on a map: its values on the map's axes, in the axes'
/// order (one value for a map over one field).
#[derive(Clone, Debug, PartialEq)]
pub struct MapMark {
    pub name: String,
    pub at: Vec<f64>,
}

/// The form of a mark, for error messages and help.
pub const MARK_SYNTAX: &str = "NAME=X for a map over one field, NAME=X,Y over two";

impl MapMark {
    /// Reads `NAME=X` or `NAME=X,Y` (the name may hold any text; the last '='
    /// ends it) and checks it against `sweep`: one value per axis, each within
    /// its axis's range.
    pub fn parse(spec: &str, sweep: &Sweep) -> Result<MapMark, String> {
        let (name, values) = spec
            .rsplit_once('=')
            .ok_or_else(|| format!("no '=' (write {MARK_SYNTAX})"))?;
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("the mark has no name (write {MARK_SYNTAX})"));
        }
        let at = values
            .split(',')
            .map(|v| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| format!("{values:?} is not a list of finite numbers (write {MARK_SYNTAX})"))?;
        let mark = MapMark {
            name: name.into(),
            at,
        };
        mark.fits(sweep)?;
        Ok(mark)
    }

    /// Whether the mark lies on the map of `sweep`: one value per axis, each from
    /// the axis's first to its last value. The error says which does not.
    pub fn fits(&self, sweep: &Sweep) -> Result<(), String> {
        if self.at.len() != sweep.axes.len() {
            return Err(format!(
                "the map has {} axes, so a mark takes {} values, not {} (write {MARK_SYNTAX})",
                sweep.axes.len(),
                sweep.axes.len(),
                self.at.len()
            ));
        }
        for (axis, &v) in sweep.axes.iter().zip(&self.at) {
            let (lo, hi) = (axis.values[0], axis.values[axis.values.len() - 1]);
            if !(lo <= v && v <= hi) {
                return Err(format!(
                    "{} = {v} lies off the map, whose {} runs from {lo} to {hi}",
                    axis.path, axis.path
                ));
            }
        }
        Ok(())
    }
}

/// Each mark on the chart of a map over the field `x`: a dashed line from `y0`
/// up to `y1`, labelled just below its top.
pub(super) fn draw_marks_across<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    marks: &[&MapMark],
    x: &Axis,
    (y0, y1): (f64, f64),
    theme: &Theme,
) -> DrawResult<DB> {
    let (right, _) = chart.plotting_area().get_pixel_range();
    for m in marks {
        let px = drawn(x, m.at[0]);
        chart.draw_series(std::iter::once(DashedPathElement::new(
            vec![(px, y0), (px, y1)],
            5,
            3,
            theme.text.stroke_width(2),
        )))?;
        let (left, _) = chart.backend_coord(&(px, y1));
        draw_mark_label(chart, (px, y1), &m.name, theme, left, right.end, 12)?;
    }
    Ok(())
}

/// Each mark on the heat map over the fields `x` and `y`: a ring in the text
/// colour on the background, labelled beside it.
pub(super) fn draw_marks_on_cells<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    marks: &[&MapMark],
    (x, y): (&Axis, &Axis),
    theme: &Theme,
) -> DrawResult<DB> {
    let (right, _) = chart.plotting_area().get_pixel_range();
    for m in marks {
        let p = (drawn(x, m.at[0]), drawn(y, m.at[1]));
        chart.draw_series(std::iter::once(Circle::new(p, 6, theme.background.filled())))?;
        chart.draw_series(std::iter::once(Circle::new(p, 6, theme.text.stroke_width(2))))?;
        let (left, _) = chart.backend_coord(&p);
        draw_mark_label(chart, p, &m.name, theme, left, right.end, 0)?;
    }
    Ok(())
}

/// A mark's name beside its point `p`, `down` pixels below it: on a box of the
/// background colour, right of the point, or left of it where the text would
/// pass `right` (the plot's right edge in pixels; the point is at `left`).
fn draw_mark_label<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: (f64, f64),
    name: &str,
    theme: &Theme,
    left: i32,
    right: i32,
    down: i32,
) -> DrawResult<DB> {
    let area = chart.plotting_area();
    let font = text_style(TEXT_SIZE, theme.text);
    // The native build's estimate runs wide of the text as browsers set it.
    let (w, h) = area
        .estimate_text_size(name, &font)
        .map_or((0, 16), |(w, h)| (w as i32, h as i32));
    let (w, h) = (w + 6, h + 4);
    let gap = 10;
    let x0 = if left + gap + w > right { -gap - w } else { gap };
    let (y0, y1) = (down - h / 2, down + h / 2);
    let anchor = Pos::new(HPos::Left, VPos::Center);
    chart.draw_series(std::iter::once(
        EmptyElement::at(p)
            + Rectangle::new([(x0, y0), (x0 + w, y1)], theme.background.mix(0.85).filled())
            + Text::new(name.to_string(), (x0 + 3, down), font.pos(anchor)),
    ))?;
    Ok(())
}
