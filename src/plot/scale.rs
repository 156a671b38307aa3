//! The scale-study chart: each scheme's cost per integrator step against the number
//! of links, and its mean IAE against the number of links with the
//! network learning (solid) and with its weights held at zero (dashed). Runs that
//! stopped before the horizon are left out of the IAE curves.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::panel::{draw_head, LegendEntry, Mark};
use super::theme::text_style;
use super::Svg;
use super::{color, DrawResult, Theme};
use crate::scale::ScaleLine;
use crate::scheme::Scheme;
use crate::sim::Status;

/// The lowest and highest of `values`, widened by `pad` on a log axis; a default
/// range when there are none.
fn log_range(values: impl Iterator<Item = f64>, pad: f64) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo.is_finite() {
        (lo / pad)..(hi * pad)
    } else {
        1e-3..1.0
    }
}

/// A run's IAE averaged over its joints.
fn mean_iae(l: &ScaleLine) -> f64 {
    l.iae.iter().sum::<f64>() / l.iae.len() as f64
}

/// Draws the chart of `lines` into `root` in the colours of `theme`.
pub fn draw_scale<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[ScaleLine],
    theme: &Theme,
) -> DrawResult<DB> {
    root.fill(&theme.background)?;
    let schemes: Vec<Scheme> = Scheme::ALL
        .into_iter()
        .filter(|s| lines.iter().any(|l| l.scheme == *s))
        .collect();
    let links = lines.iter().map(|l| l.links as f64);
    let (lo, hi) = links.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), n| {
        (a.min(n), b.max(n))
    });
    if !lo.is_finite() {
        return Ok(());
    }
    let x_range = (lo - 0.3)..(hi + 0.3);
    let ticks = (hi - lo) as usize + 1;
    let legend: Vec<LegendEntry> = schemes
        .iter()
        .map(|&s| LegendEntry {
            label: s.label().into(),
            color: color(s),
            mark: Mark::Solid,
        })
        .collect();
    let areas = root.split_evenly((2, 1));
    // The cost on a linear axis from 0 (its growth's exponent is in the summary);
    // the IAE, which spans decades between SMC and the other laws, on a log axis.
    let cost_top = lines
        .iter()
        .filter(|l| l.network && l.steps > 0)
        .map(ScaleLine::step_us)
        .fold(0.0, f64::max);
    let shown_iae = |l: &&ScaleLine| l.status == Status::Ok && l.steps > 0;
    let iae_range = log_range(lines.iter().filter(shown_iae).map(mean_iae), 2.0);
    // Draws one panel: its title and legend, axes on the y coordinates `$y`, and
    // each scheme's curve of `$get` over the lines `$shown` keeps (dashed: weights at zero).
    macro_rules! panel {
        ($area:expr, $title:expr, $y_label:expr, $y:expr, $get:expr, $shown:expr, $both:expr) => {{
            let (head, _) = draw_head($area, $title, &legend, theme)?;
            let (_, body) = $area.split_vertically(head);
            let mut chart = ChartBuilder::on(&body)
                .margin(8)
                .margin_top(0)
                .margin_right(20)
                .x_label_area_size(38)
                .y_label_area_size(74)
                .build_cartesian_2d(x_range.clone(), $y)?;
            chart
                .configure_mesh()
                .x_desc("links n")
                .y_desc($y_label)
                .label_style(text_style(16.0, theme.text))
                .axis_desc_style(text_style(16.0, theme.text))
                .x_labels(ticks)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| crate::text::sig3(*v))
                .axis_style(theme.text)
                .bold_line_style(theme.text.mix(0.2))
                .light_line_style(theme.fine_grid)
                .draw()?;
            for &scheme in &schemes {
                let c = color(scheme);
                for network in [true, false].into_iter().filter(|&n| n || $both) {
                    let mut points: Vec<(f64, f64)> = lines
                        .iter()
                        .filter(|l| l.scheme == scheme && l.network == network)
                        .filter($shown)
                        .map(|l| (l.links as f64, $get(l)))
                        .collect();
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    if network {
                        chart.draw_series(LineSeries::new(points.clone(), c.stroke_width(2)))?;
                    } else {
                        chart.draw_series(std::iter::once(DashedPathElement::new(
                            points.clone(),
                            6,
                            4,
                            c.stroke_width(1),
                        )))?;
                    }
                    chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
                }
            }
        }};
    }
    panel!(
        &areas[0],
        "Cost per integrator step against the number of links, the network learning",
        "µs per step",
        0.0..(cost_top * 1.1).max(1e-3),
        ScaleLine::step_us,
        |l: &&ScaleLine| l.network && l.steps > 0,
        false
    );
    panel!(
        &areas[1],
        "Mean IAE of the joints of the runs that reached the horizon (dashed: the network's weights held at zero)",
        "IAE, mean over joints [rad·s]",
        iae_range.log_scale(),
        mean_iae,
        shown_iae,
        true
    );
    Ok(())
}

/// The scale-study chart as an SVG document in the colours of `theme`.
pub fn scale_svg(lines: &[ScaleLine], theme: &Theme) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = Svg::new(&mut svg, (900, 640)).into_drawing_area();
        draw_scale(&root, lines, theme).map_err(|e| format!("drawing the scale study: {e}"))?;
        root.present()
            .map_err(|e| format!("drawing the scale study: {e}"))?;
    }
    Ok(svg)
}
