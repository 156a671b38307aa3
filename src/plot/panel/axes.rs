//! A panel's axes: the y axis that fits the curves (or the bounds too, or a
//! sign-preserving log when values run away), the frame and mesh with tick labels,
//! and the bounds: grey lines on the axis, arrows at the edge for those off it.

use std::ops::Range;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Panel, Rect, Scale};
use crate::plot::theme::{text_style, TEXT_SIZE};
use crate::plot::{DrawResult, Theme};

/// The margin around a chart, the room right of its plot for half of the last
/// time label, and the room left of and below the plot for the tick labels and
/// axis titles, in pixels.
pub(super) const MARGIN: i32 = 8;
const RIGHT_MARGIN: i32 = 20;
pub(super) const Y_LABEL_AREA: i32 = 74;
const X_LABEL_AREA: i32 = 38;

/// The colour of the bounds, their arrows and their legend note.
pub(super) const BOUND: RGBColor = RGBColor(120, 120, 120);

/// Largest |y| a linear axis is used for.
const LINEAR_LIMIT: f64 = 1e6;

/// A chart with numbers along both axes.
pub(in crate::plot) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The y axis of a panel: its range, and whether values are shown as
/// sgn(y)·log10(1 + |y|) because they span too many orders of magnitude (a run
/// whose Θ̂ or ζ ran away) for a linear axis to show anything.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YAxis {
    pub lo: f64,
    pub hi: f64,
    pub symlog: bool,
}

fn symlog(v: f64) -> f64 {
    v.signum() * (1.0 + v.abs()).log10()
}

impl YAxis {
    /// A value as drawn on this axis.
    pub fn map(&self, v: f64) -> f64 {
        if self.symlog {
            symlog(v)
        } else {
            v
        }
    }

    fn contains(&self, v: f64) -> bool {
        (self.lo..=self.hi).contains(&self.map(v))
    }

    /// The `bounds` that lie above or below the axis.
    pub(super) fn off_scale(&self, bounds: &[f64]) -> Vec<f64> {
        bounds.iter().copied().filter(|&b| !self.contains(b)).collect()
    }
}

impl Panel<'_> {
    fn finite_values(&self) -> impl Iterator<Item = f64> + '_ {
        let bounds = match self.scale {
            Scale::Bounds => &self.bounds[..],
            Scale::Fit => &[],
        };
        self.lines
            .iter()
            .flat_map(|l| l.y.iter().copied())
            .chain(
                self.bands
                    .iter()
                    .flat_map(|b| b.outer.0.iter().chain(b.outer.1).copied()),
            )
            .chain(bounds.iter().copied())
            .filter(|v| v.is_finite())
    }

    /// The axis that shows every finite value (and, under `Scale::Bounds`, every
    /// bound), padded by 5 %.
    pub fn y_axis(&self) -> YAxis {
        let symlog = self.finite_values().any(|v| v.abs() > LINEAR_LIMIT);
        let axis = YAxis {
            lo: 0.0,
            hi: 0.0,
            symlog,
        };
        let (lo, hi) = self
            .finite_values()
            .map(|v| axis.map(v))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            return YAxis {
                lo: -1.0,
                hi: 1.0,
                symlog,
            };
        }
        let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
        YAxis {
            lo: lo - pad,
            hi: hi + pad,
            symlog,
        }
    }
}

/// A tick label on an axis spanning `span`: the decimals the tick spacing needs
/// (plotters puts about ten ticks on an axis) without trailing zeros, never "-0".
pub(super) fn tick(v: f64, span: f64) -> String {
    let decimals = (2.0 - (span / 10.0).log10().ceil()).clamp(0.0, 12.0) as usize;
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

/// The chart of `area` over `x` by `y`, with the margins and label room every
/// line chart and map of the crate leaves.
pub(in crate::plot) fn frame<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x: Range<f64>,
    y: Range<f64>,
) -> Result<Chart<'_, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    ChartBuilder::on(area)
        .margin(MARGIN as u32)
        .margin_top(0)
        .margin_right(RIGHT_MARGIN as u32)
        .x_label_area_size(X_LABEL_AREA as u32)
        .y_label_area_size(Y_LABEL_AREA as u32)
        .build_cartesian_2d(x, y)
}

/// The chart of a panel's plot in `body`, its mesh and axes drawn: time across
/// `t_range`, `axis` up, labelled `y_label` (saying so when the axis is a log).
pub(super) fn draw_axes<'a, DB: DrawingBackend>(
    body: &'a DrawingArea<DB, Shift>,
    y_label: &str,
    t_range: (f64, f64),
    axis: YAxis,
    theme: &Theme,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let y_label = if axis.symlog {
        format!("{y_label}, as sgn·log10(1+|·|)")
    } else {
        y_label.to_string()
    };
    let mut chart = frame(body, t_range.0..t_range.1, axis.lo..axis.hi)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_label)
        .label_style(text_style(TEXT_SIZE, theme.text))
        .x_label_formatter(&|t| tick(*t, t_range.1 - t_range.0))
        .y_label_formatter(&|v| tick(*v, axis.hi - axis.lo))
        .axis_desc_style(text_style(TEXT_SIZE, theme.text))
        .axis_style(theme.text)
        .bold_line_style(theme.grid)
        .max_light_lines(2)
        .light_line_style(theme.fine_grid)
        .draw()?;
    Ok(chart)
}

/// A grey line across `t_range` at each of the `bounds` the axis shows.
pub(super) fn draw_bounds<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    bounds: &[f64],
    axis: YAxis,
    t_range: (f64, f64),
) -> DrawResult<DB> {
    for &b in bounds.iter().filter(|&&b| axis.contains(b)) {
        let b = axis.map(b);
        chart.draw_series(LineSeries::new(
            [(t_range.0, b), (t_range.1, b)],
            BOUND.stroke_width(1),
        ))?;
    }
    Ok(())
}

/// An arrow at the right end of `plot` (in backend pixels) for each bound of
/// `off_scale`, pointing up for those above the axis and down for those below.
pub(super) fn draw_off_scale_arrows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    off_scale: &[f64],
    axis: YAxis,
    plot: Rect,
) -> DrawResult<DB> {
    let (base_x, base_y) = area.get_base_pixel();
    for &b in off_scale {
        let x = plot.right - base_x - 8;
        let (tip, foot) = if axis.map(b) > axis.hi {
            (plot.top - base_y + 1, plot.top - base_y + 8)
        } else {
            (plot.bottom - base_y - 1, plot.bottom - base_y - 8)
        };
        area.draw(&Polygon::new(
            vec![(x - 4, foot), (x + 4, foot), (x, tip)],
            BOUND.filled(),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::Line;
    use super::*;

    #[test]
    fn tick_labels_have_the_decimals_the_spacing_needs_and_no_negative_zero() {
        assert_eq!(tick(35.0, 40.0), "35");
        assert_eq!(tick(0.15, 0.3), "0.15");
        assert_eq!(tick(-1e-17, 0.3), "0");
        assert_eq!(tick(-0.05, 0.3), "-0.05");
        assert_eq!(tick(2.5e-5, 1e-4), "0.000025");
    }

    #[test]
    fn fitting_leaves_bounds_out_of_the_axis_and_showing_them_puts_them_in() {
        let t = [0.0, 1.0];
        let y = [-0.1, 0.1];
        let mut panel = Panel {
            title: "e".into(),
            y_label: "e".into(),
            lines: vec![Line {
                label: "x".into(),
                about: String::new(),
                name: "x".into(),
                color: BLACK,
                dashed: false,
                steps: false,
                t: &t,
                y: &y,
            }],
            bounds: vec![1.2, -1.2],
            scale: Scale::Fit,
            bands: Vec::new(),
        };
        let fit = panel.y_axis();
        assert!(fit.hi < 0.2 && fit.lo > -0.2, "{fit:?}");
        panel.scale = Scale::Bounds;
        let shown = panel.y_axis();
        assert!(shown.hi > 1.2 && shown.lo < -1.2, "{shown:?}");
    }
}
