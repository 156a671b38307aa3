//! The rate-study chart: IAE and chattering of each scheme against the sampling
//! rate (log-log), its continuous-time value as a dashed line of the same colour.
//! Runs that stopped before the horizon are left out of the curves. Drawn in the
//! colours of a `Theme`: light for the CLI's file, the page's own under a dark
//! colour scheme.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::panel::{draw_head, LegendEntry, Mark};
use super::theme::text_style;
use super::Svg;
use super::{color, DrawResult, Theme};
use crate::rates::RateLine;
use crate::sim::Status;

/// One quantity of the chart, read off a run line.
struct Quantity {
    title: String,
    y_label: String,
    get: fn(&RateLine) -> f64,
}

/// Draws the chart of `lines` (a rate study, continuous-time runs at rate 0) into
/// `root` in the colours of `theme`: IAE e1,1 above, chattering of the first
/// effort below.
pub fn draw_rates<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[RateLine],
    effort: &str,
    theme: &Theme,
) -> DrawResult<DB> {
    root.fill(&theme.background)?;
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
        let (head, _) = draw_head(area, &q.title, &legend, theme)?;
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
            .label_style(text_style(16.0, theme.text))
            .axis_desc_style(text_style(16.0, theme.text))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .axis_style(theme.text)
            // The text colour at a fifth of its strength: on the light theme
            // plotters' own default (black at 0.2).
            .bold_line_style(theme.text.mix(0.2))
            .light_line_style(theme.fine_grid)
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

/// The rate-study chart as an SVG document in the colours of `theme` (the CLI
/// draws `Theme::LIGHT`).
pub fn rates_svg(lines: &[RateLine], effort: &str, theme: &Theme) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = Svg::new(&mut svg, (900, 640)).into_drawing_area();
        draw_rates(&root, lines, effort, theme).map_err(|e| format!("drawing the rate study: {e}"))?;
        root.present()
            .map_err(|e| format!("drawing the rate study: {e}"))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scheme::Scheme;

    fn lines() -> Vec<RateLine> {
        [0.0, 100.0, 1000.0]
            .iter()
            .enumerate()
            .map(|(k, &rate)| RateLine {
                scheme: Scheme::Smc,
                rate,
                status: Status::Ok,
                t_end: 1.0,
                iae: vec![0.1 / (k + 1) as f64, 0.2],
                miac: vec![1.0, 1.0],
                chattering: vec![50.0 / (k + 1) as f64, 5.0],
            })
            .collect()
    }

    /// The colours an SVG paints with: its fill and stroke values.
    fn paints(svg: &str) -> Vec<String> {
        ["fill=\"", "stroke=\""]
            .iter()
            .flat_map(|key| svg.split(key).skip(1).map(|rest| rest[..7].to_uppercase()))
            .collect()
    }

    #[test]
    fn the_dark_theme_paints_a_dark_background_light_text_and_no_white() {
        let dark = rates_svg(&lines(), "τ1", &Theme::DARK).unwrap();
        let light = rates_svg(&lines(), "τ1", &Theme::LIGHT).unwrap();
        let hex = |c: RGBColor| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
        let dark_paints = paints(&dark);
        assert!(
            dark_paints.contains(&hex(Theme::DARK.background)),
            "dark background"
        );
        assert!(
            dark_paints.contains(&hex(Theme::DARK.text)),
            "light text and axes"
        );
        assert!(!dark_paints.contains(&"#FFFFFF".to_string()), "nothing white");
        assert!(!dark_paints.contains(&"#000000".to_string()), "nothing black");
        let light_paints = paints(&light);
        assert!(
            light_paints.contains(&"#FFFFFF".to_string()) && light_paints.contains(&"#000000".to_string())
        );
        assert!(!light_paints.contains(&hex(Theme::DARK.background)));
        // The curves keep their scheme's colour on both.
        let smc = hex(color(Scheme::Smc));
        assert!(dark_paints.contains(&smc) && light_paints.contains(&smc));
    }
}
