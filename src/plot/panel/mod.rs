//! One chart panel over any plotters `DrawingBackend`: what it shows (lines, the
//! bands of ensembles, bounds) and how it is drawn, head strip first, then axes,
//! bands, lines and the arrows of bounds off the axis. Its parts live beside it:
//! `axes` (the y axis, the frame, the bounds), `legend` (title and legend),
//! `decimate` (samples to drawn points), `describe` (the panel in words).

mod axes;
mod decimate;
mod describe;
mod legend;

pub use axes::YAxis;
pub(super) use axes::{frame, Chart};
pub use decimate::decimate;
pub use legend::{draw_head, LegendEntry, LegendSpot, Mark};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DrawResult, Theme};
use axes::{draw_axes, draw_bounds, draw_off_scale_arrows};
use decimate::staircase;
use legend::draw_panel_head;

/// The opacities of an ensemble's 5-95 % and 25-75 % bands.
const OUTER_BAND: f64 = 0.16;
const INNER_BAND: f64 = 0.3;

/// One line of a panel: a run's curve (solid) or a pinned run's (dashed).
pub struct Line<'a> {
    /// The legend entry it belongs to: its scheme, or the pin's label.
    pub label: String,
    /// What that legend entry means, for a reader who asks (the scheme's
    /// description, what the reference or a pin is).
    pub about: String,
    /// What a value read off it is called: the label, with the scheme for a pin.
    pub name: String,
    pub color: RGBColor,
    pub dashed: bool,
    /// Drawn as a staircase: a signal held between samples (a digital torque).
    pub steps: bool,
    pub t: &'a [f64],
    pub y: &'a [f64],
}

/// How a panel's y axis is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Fitted to the curves; bounds outside the range are marked by arrows.
    Fit,
    /// Fitted to the curves and the bounds.
    Bounds,
}

impl Scale {
    pub const NAMES: [&'static str; 2] = ["fit", "bounds"];

    pub fn name(self) -> &'static str {
        match self {
            Scale::Fit => "fit",
            Scale::Bounds => "bounds",
        }
    }

    pub fn from_name(name: &str) -> Option<Scale> {
        match name {
            "fit" => Some(Scale::Fit),
            "bounds" => Some(Scale::Bounds),
            _ => None,
        }
    }
}

/// One scheme's spread over an ensemble of runs: the 5-95 % and 25-75 % bands,
/// shaded under the lines, and the median, dotted.
pub struct Band<'a> {
    /// Its legend entry.
    pub label: String,
    /// What a value read off its median is called.
    pub name: String,
    /// What its legend entry explains.
    pub about: String,
    pub color: RGBColor,
    pub t: &'a [f64],
    /// (low, high) of the outer and the inner band.
    pub outer: (&'a [f64], &'a [f64]),
    pub inner: (&'a [f64], &'a [f64]),
    pub median: &'a [f64],
}

/// One chart panel: lines over time plus horizontal bounds (drawn grey), and the
/// bands of ensembles under the lines.
pub struct Panel<'a> {
    pub title: String,
    pub y_label: String,
    pub lines: Vec<Line<'a>>,
    pub bounds: Vec<f64>,
    pub scale: Scale,
    pub bands: Vec<Band<'a>>,
}

/// A rectangle in backend pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
}

/// Where a panel's parts landed, in backend pixels: x from `plot.left` to
/// `plot.right` covers the time window `t_range`; the legend lies in `legend`, each
/// of its entries in its `entries` spot.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotArea {
    pub plot: Rect,
    pub legend: Rect,
    pub entries: Vec<LegendSpot>,
    pub t_range: (f64, f64),
}

/// How samples become points of a plot: decimated to its pixel columns over the
/// time window, then placed on its y axis.
struct Projection {
    t_range: (f64, f64),
    width: usize,
    axis: YAxis,
}

impl Projection {
    fn points(&self, t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
        decimate(t, y, self.t_range, self.width)
            .into_iter()
            .map(|(t, y)| (t, self.axis.map(y)))
            .collect()
    }
}

/// Draws `panel` into `area` over the time window `t_range`, on the given y axis
/// or the panel's own: the title, the legend strip below it, then the plot.
pub fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    t_range: (f64, f64),
    y_axis: Option<YAxis>,
    theme: &Theme,
) -> Result<PlotArea, DrawingAreaErrorKind<DB::ErrorType>> {
    let axis = y_axis.unwrap_or_else(|| panel.y_axis());
    let off_scale = axis.off_scale(&panel.bounds);
    let (head, legend, entries) = draw_panel_head(area, panel, &off_scale, theme)?;
    let (_, body) = area.split_vertically(head);
    let mut chart = draw_axes(&body, &panel.y_label, t_range, axis, theme)?;
    draw_bounds(&mut chart, &panel.bounds, axis, t_range)?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let plot = Rect {
        left: xs.start,
        top: ys.start,
        right: xs.end,
        bottom: ys.end,
    };
    let projection = Projection {
        t_range,
        width: (plot.right - plot.left).max(1) as usize,
        axis,
    };
    draw_bands(&mut chart, &panel.bands, &projection)?;
    draw_lines(&mut chart, &panel.lines, &projection, theme)?;
    draw_off_scale_arrows(area, &off_scale, axis, plot)?;
    Ok(PlotArea {
        plot,
        legend,
        entries,
        t_range,
    })
}

/// The ensembles' bands, each shaded outer then inner, then their medians dotted
/// over all of them.
fn draw_bands<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    bands: &[Band],
    projection: &Projection,
) -> DrawResult<DB> {
    for band in bands {
        for ((lo, hi), opacity) in [(band.outer, OUTER_BAND), (band.inner, INNER_BAND)] {
            let mut outline = projection.points(band.t, hi);
            outline.extend(projection.points(band.t, lo).into_iter().rev());
            if outline.len() > 2 {
                chart.draw_series(std::iter::once(Polygon::new(
                    outline,
                    band.color.mix(opacity).filled(),
                )))?;
            }
        }
    }
    for band in bands {
        chart.draw_series(DashedLineSeries::new(
            projection.points(band.t, band.median),
            2,
            3,
            band.color.stroke_width(2),
        ))?;
    }
    Ok(())
}

/// The lines in order, solid or dashed, held between samples where they step.
fn draw_lines<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    lines: &[Line],
    projection: &Projection,
    theme: &Theme,
) -> DrawResult<DB> {
    for line in lines {
        let points = projection.points(line.t, line.y);
        let points = if line.steps { staircase(&points) } else { points };
        let style = theme.ink(line.color).stroke_width(1);
        if line.dashed {
            chart.draw_series(DashedLineSeries::new(points, 6, 4, style))?;
        } else {
            chart.draw_series(LineSeries::new(points, style))?;
        }
    }
    Ok(())
}

/// Draws panels stacked top to bottom.
pub fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    t_range: (f64, f64),
) -> DrawResult<DB> {
    root.fill(&Theme::LIGHT.background)?;
    for (area, panel) in root.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
        draw_panel(area, panel, t_range, None, &Theme::LIGHT)?;
    }
    Ok(())
}
