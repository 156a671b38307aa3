//! The rate-study chart: IAE and chattering of each scheme against the sampling
//! rate (log-log), its continuous-time value as a dashed line of the same colour.
//! Runs that stopped before the horizon are left out of the curves.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::panel::{draw_head, LegendEntry, Mark, Theme};
use super::{color, DrawResult};
use crate::rates::RateLine;
use crate::sim::Status;

/// One quantity of the chart, read off a run line.
struct Quantity {
    title: String,
    y_label: String,
    get: fn(&RateLine) -> f64,
}

/// Draws the chart of `lines` (a rate study, continuous-time runs at rate 0) into
/// `root`: IAE e1,1 above, chattering of the first effort below.
pub fn draw_rates<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[RateLine],
    effort: &str,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let quantities = [
        Quantity {
            title: "IAE of e1,1 against the sampling rate (dashed: continuous time)".into(),
            y_label: "IAE e1,1".into(),
            get: |l| l.iae[0],
        },
        Quantity {
            title: format!("Chattering of {effort} against the sampling rate (dashed: continuous time)"),
            y_label: format!("chattering {effort}"),
            get: |l| l.chattering[0],
        },
    ];
    let mut schemes: Vec<_> = lines.iter().map(|l| l.scheme).collect();
    schemes.dedup();
    let rates: Vec<f64> = lines.iter().filter(|l| l.rate > 0.0).map(|l| l.rate).collect();
    let (lo, hi) = rates
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
            (a.min(r), b.max(r))
        });
    if !lo.is_finite() {
        return Ok(());
    }
    let x_range = (lo / 1.5)..(hi * 1.5);
    for (area, q) in root.split_evenly((2, 1)).iter().zip(&quantities) {
        let shown = |l: &&RateLine| l.status == Status::Ok && (q.get)(l) > 0.0 && (q.get)(l).is_finite();
        let values: Vec<f64> = lines.iter().filter(shown).map(|l| (q.get)(l)).collect();
        let (y_lo, y_hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let (y_lo, y_hi) = if y_lo.is_finite() {
            (y_lo / 2.0, y_hi * 2.0)
        } else {
            (1e-3, 1.0)
        };
        let legend: Vec<LegendEntry> = schemes
            .iter()
            .map(|&s| LegendEntry {
                label: s.label().into(),
                color: color(s),
                mark: Mark::Solid,
            })
            .collect();
        let (head, _) = draw_head(area, &q.title, &legend, &Theme::LIGHT)?;
        let (_, body) = area.split_vertically(head);
        let mut chart = ChartBuilder::on(&body)
            .margin(8)
            .margin_top(0)
            .margin_right(20)
            .x_label_area_size(38)
            .y_label_area_size(74)
            .build_cartesian_2d(x_range.clone().log_scale(), (y_lo..y_hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("sampling rate [Hz]")
            .y_desc(q.y_label.as_str())
            .label_style(("sans-serif", 16.0))
            .axis_desc_style(("sans-serif", 16.0))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()?;
        for &scheme in &schemes {
            let c = color(scheme);
            let mut points: Vec<(f64, f64)> = lines
                .iter()
                .filter(|l| l.scheme == scheme && l.rate > 0.0)
                .filter(shown)
                .map(|l| (l.rate, (q.get)(l)))
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart.draw_series(LineSeries::new(points.clone(), c.stroke_width(2)))?;
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
            if let Some(reference) = lines
                .iter()
                .find(|l| l.scheme == scheme && l.rate == 0.0)
                .filter(shown)
            {
                let v = (q.get)(reference);
                chart.draw_series(std::iter::once(DashedPathElement::new(
                    vec![(x_range.start, v), (x_range.end, v)],
                    6,
                    4,
                    c.stroke_width(1),
                )))?;
            }
        }
    }
    Ok(())
}

/// The rate-study chart as an SVG document.
pub fn rates_svg(lines: &[RateLine], effort: &str) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 640)).into_drawing_area();
        draw_rates(&root, lines, effort).map_err(|e| format!("drawing the rate study: {e}"))?;
        root.present()
            .map_err(|e| format!("drawing the rate study: {e}"))?;
    }
    Ok(svg)
}
