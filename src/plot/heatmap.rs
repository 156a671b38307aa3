//! The chart of a parameter map: over two fields a heat map (one rectangle per
//! cell, a labelled colour bar for numbers, a legend in words for status), over
//! one field a line chart. A log-spaced axis is drawn in log10 of its values.
//! Cells that are not allowed are hatched grey, with their reason in the legend;
//! named points (the presets, say) can be marked and labelled on the map.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::panel::{draw_head, LegendEntry, Mark};
use super::{DrawResult, Theme};
use crate::scheme::Scheme;
use crate::sweep::{Axis, Cell, Metric, NotAllowed, Sweep};

const TEXT: f64 = 16.0;
/// A cell that ran to the end, and one that stopped (status maps).
pub const RAN: RGBColor = RGBColor(31, 119, 180);
pub const STOPPED: RGBColor = RGBColor(255, 127, 14);
/// A cell without a finite value.
pub const NO_VALUE: RGBColor = RGBColor(190, 190, 190);
/// A cell that is not allowed (hatched in the background colour).
pub const NOT_ALLOWED: RGBColor = RGBColor(128, 128, 128);
/// Viridis at nine even steps, low to high.
const SCALE: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of `u` in [0, 1] on the scale.
pub fn scale_color(u: f64) -> RGBColor {
    let x = u.clamp(0.0, 1.0) * (SCALE.len() - 1) as f64;
    let i = (x.floor() as usize).min(SCALE.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (SCALE[i], SCALE[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A number for a tick: three significant digits, no trailing zeros.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() >= 1e5 || v.abs() < 1e-3 {
        return format!("{v:.2e}");
    }
    let decimals = (2.0 - v.abs().log10().floor()).max(0.0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').into()
    } else {
        text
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

/// The range of the finite values, widened when they are all equal.
fn value_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if lo == hi {
        let pad = (0.05 * lo.abs()).max(0.5);
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    }
}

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

/// Where a map's cells landed, in backend pixels: the edges of the cells along
/// the first axis (left to right) and along the second (bottom to top; none for a
/// map over one field), so a page can tell which cell a pointer is over.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MapArea {
    pub x_edges: Vec<i32>,
    pub y_edges: Vec<i32>,
}

/// Draws the map of `cells` (in the sweep's cell order) for `scheme` into `root`
/// in `theme`'s colours, with `marks` drawn and labelled on it (a mark that does
/// not [fit](MapMark::fits) the map is left out); says where the cells landed.
pub fn draw_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sweep: &Sweep,
    cells: &[Cell],
    scheme: Scheme,
    theme: &Theme,
    marks: &[MapMark],
) -> Result<MapArea, DrawingAreaErrorKind<DB::ErrorType>> {
    let theme = *theme;
    root.fill(&theme.background)?;
    let words = sweep.metric == Metric::Status && sweep.seeds == 1;
    let values: Vec<f64> = cells.iter().map(|c| c.metric).collect();
    let marks: Vec<&MapMark> = marks.iter().filter(|m| m.fits(sweep).is_ok()).collect();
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
    let paths: Vec<&str> = sweep.axes.iter().map(|a| a.path.as_str()).collect();
    let title = format!(
        "{}: {} over {}",
        scheme.label(),
        sweep.metric.describe(sweep.seeds),
        paths.join(" × ")
    );
    let (head, _) = draw_head(root, &title, &legend, &theme)?;
    let (_, body) = root.split_vertically(head);
    let (lo, hi) = value_range(&values);
    let color = |v: f64| {
        if !v.is_finite() {
            NO_VALUE
        } else if words {
            if v == 1.0 {
                RAN
            } else {
                STOPPED
            }
        } else {
            scale_color((v - lo) / (hi - lo))
        }
    };
    let x = &sweep.axes[0];
    let xe = edges(x);
    let style = |size| ("sans-serif", size).into_font().color(&theme.text);
    let hatch = theme.background.stroke_width(1);
    // A not-allowed cell over [x0, x1] × [y0, y1]: grey, hatched by three
    // diagonals that join their neighbours' into lines across the region.
    let hatched = |x0: f64, x1: f64, y0: f64, y1: f64| {
        let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        [
            vec![(x0, y0), (x1, y1)],
            vec![(x0, ym), (xm, y1)],
            vec![(xm, y0), (x1, ym)],
        ]
        .map(|points| PathElement::new(points, hatch))
    };
    let Some(y) = sweep.axes.get(1) else {
        // One field: the value against it.
        let pad = 0.05 * (hi - lo);
        let (y0, y1) = (lo - pad, hi + pad);
        let mut chart = ChartBuilder::on(&body)
            .margin(8)
            .margin_top(0)
            .margin_right(20)
            .x_label_area_size(38)
            .y_label_area_size(74)
            .build_cartesian_2d(xe[0]..xe[xe.len() - 1], y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(x.label())
            .y_desc(sweep.metric.describe(sweep.seeds))
            .label_style(style(TEXT))
            .axis_desc_style(style(TEXT))
            .x_label_formatter(&|p| label(x, *p))
            .y_label_formatter(&|v| short(*v))
            .bold_line_style(theme.grid)
            .light_line_style(theme.fine_grid)
            .draw()?;
        let refused: Vec<usize> = (0..cells.len()).filter(|&i| !cells[i].is_allowed()).collect();
        if !refused.is_empty() {
            chart.draw_series(
                refused
                    .iter()
                    .map(|&i| Rectangle::new([(xe[i], y0), (xe[i + 1], y1)], NOT_ALLOWED.filled())),
            )?;
            // Square hatching: the band's height as wide as a cell.
            chart.draw_series(refused.iter().flat_map(|&i| {
                let h = y1 - y0;
                [
                    PathElement::new(vec![(xe[i], y0), (xe[i + 1], y0 + 0.5 * h)], hatch),
                    PathElement::new(vec![(xe[i], y0 + 0.5 * h), (xe[i + 1], y1)], hatch),
                ]
            }))?;
        }
        let points: Vec<(f64, f64)> = x
            .values
            .iter()
            .zip(&values)
            .filter(|(_, v)| v.is_finite())
            .map(|(&p, &v)| (drawn(x, p), v))
            .collect();
        chart.draw_series(LineSeries::new(points, RAN.stroke_width(1)))?;
        chart.draw_series(
            x.values
                .iter()
                .zip(&values)
                .filter(|(_, v)| v.is_finite())
                .map(|(&p, &v)| Circle::new((drawn(x, p), v), 3, color(v).filled())),
        )?;
        if !marks.is_empty() {
            let (right, _) = chart.plotting_area().get_pixel_range();
            for m in &marks {
                let px = drawn(x, m.at[0]);
                chart.draw_series(std::iter::once(DashedPathElement::new(
                    vec![(px, y0), (px, y1)],
                    5,
                    3,
                    theme.text.stroke_width(2),
                )))?;
                let (left, _) = chart.backend_coord(&(px, y1));
                draw_mark_label(&mut chart, (px, y1), &m.name, &theme, left, right.end, 12)?;
            }
        }
        return Ok(MapArea {
            x_edges: xe.iter().map(|&e| chart.backend_coord(&(e, y0)).0).collect(),
            y_edges: Vec::new(),
        });
    };
    let ye = edges(y);
    let (plot, bar) = if words {
        (body.clone(), None)
    } else {
        let (w, _) = body.dim_in_pixel();
        let (plot, bar) = body.split_horizontally(w.saturating_sub(150));
        (plot, Some(bar))
    };
    let mut chart = ChartBuilder::on(&plot)
        .margin(8)
        .margin_top(0)
        .margin_right(20)
        .x_label_area_size(38)
        .y_label_area_size(74)
        .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x.label())
        .y_desc(y.label())
        .label_style(style(TEXT))
        .axis_desc_style(style(TEXT))
        .x_label_formatter(&|p| label(x, *p))
        .y_label_formatter(&|p| label(y, *p))
        .draw()?;
    let ny = y.values.len();
    chart.draw_series(cells.iter().enumerate().map(|(c, cell)| {
        let (i, j) = (c / ny, c % ny);
        let fill = if cell.is_allowed() {
            color(cell.metric)
        } else {
            NOT_ALLOWED
        };
        Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], fill.filled())
    }))?;
    if cells.iter().any(|c| !c.is_allowed()) {
        chart.draw_series(
            cells
                .iter()
                .enumerate()
                .filter(|(_, cell)| !cell.is_allowed())
                .flat_map(|(c, _)| {
                    let (i, j) = (c / ny, c % ny);
                    hatched(xe[i], xe[i + 1], ye[j], ye[j + 1])
                }),
        )?;
    }
    if !marks.is_empty() {
        let (right, _) = chart.plotting_area().get_pixel_range();
        for m in &marks {
            let p = (drawn(x, m.at[0]), drawn(y, m.at[1]));
            chart.draw_series(std::iter::once(Circle::new(p, 6, theme.background.filled())))?;
            chart.draw_series(std::iter::once(Circle::new(p, 6, theme.text.stroke_width(2))))?;
            let (left, _) = chart.backend_coord(&p);
            draw_mark_label(&mut chart, p, &m.name, &theme, left, right.end, 0)?;
        }
    }
    let area = MapArea {
        x_edges: xe.iter().map(|&e| chart.backend_coord(&(e, ye[0])).0).collect(),
        y_edges: ye.iter().map(|&e| chart.backend_coord(&(xe[0], e)).1).collect(),
    };
    if let Some(bar) = bar {
        let steps = 128;
        let mut scale = ChartBuilder::on(&bar)
            .margin(8)
            .margin_top(0)
            .margin_right(16)
            .x_label_area_size(38)
            .y_label_area_size(96)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(sweep.metric.describe(sweep.seeds))
            .label_style(style(TEXT))
            .axis_desc_style(style(TEXT))
            .y_label_formatter(&|v| short(*v))
            .draw()?;
        scale.draw_series((0..steps).map(|k| {
            let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
                scale_color(0.5 * (a + b)).filled(),
            )
        }))?;
    }
    Ok(area)
}

/// A mark's name beside its point `p`, `down` pixels below it: on a box of the
/// background colour, right of the point, or left of it where the text would
/// pass `right` (the plot's right edge in pixels; the point is at `left`).
fn draw_mark_label<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    p: (f64, f64),
    name: &str,
    theme: &Theme,
    left: i32,
    right: i32,
    down: i32,
) -> DrawResult<DB> {
    let area = chart.plotting_area();
    let font = ("sans-serif", TEXT).into_font().color(&theme.text);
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

/// A text alternative for the map of `scheme` from the cells `finished` (in any
/// order) of `sweep`'s cells: how many finished, how many ran to the end, stopped
/// or were not allowed, and where the metric was lowest and highest.
pub fn describe_map(sweep: &Sweep, scheme: Scheme, finished: &[Cell]) -> String {
    let num = crate::text::num;
    let paths: Vec<&str> = sweep.axes.iter().map(|a| a.path.as_str()).collect();
    let mut out = format!(
        "{}: {} over {}. {} of {} cells finished",
        scheme.label(),
        sweep.metric.describe(sweep.seeds),
        paths.join(" × "),
        finished.len(),
        sweep.len()
    );
    let allowed: Vec<&Cell> = finished.iter().filter(|c| c.is_allowed()).collect();
    let all_ran = allowed.iter().filter(|c| c.ran == 1.0).count();
    let none_ran = allowed.iter().filter(|c| c.ran == 0.0).count();
    out.push_str(&format!(
        ": in {all_ran} every run reached the end, in {none_ran} none did"
    ));
    if finished.len() > allowed.len() {
        out.push_str(&format!(", {} are not allowed", finished.len() - allowed.len()));
    }
    out.push('.');
    let at = |c: &Cell| {
        paths
            .iter()
            .zip(&c.values)
            .map(|(p, v)| format!("{p} = {}", num(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let finite = allowed.iter().filter(|c| c.metric.is_finite());
    let lo = finite.clone().min_by(|a, b| a.metric.total_cmp(&b.metric));
    let hi = finite.max_by(|a, b| a.metric.total_cmp(&b.metric));
    if let (Some(lo), Some(hi), true) = (lo, hi, sweep.metric != Metric::Status) {
        out.push_str(&format!(
            " Lowest {} at {}; highest {} at {}.",
            num(lo.metric),
            at(lo),
            num(hi.metric),
            at(hi)
        ));
    }
    out
}

/// The map as an SVG document, with `marks` on it.
pub fn map_svg(
    sweep: &Sweep,
    cells: &[Cell],
    scheme: Scheme,
    theme: &Theme,
    marks: &[MapMark],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 720)).into_drawing_area();
        draw_map(&root, sweep, cells, scheme, theme, marks).map_err(|e| format!("drawing the map: {e}"))?;
        root.present().map_err(|e| format!("drawing the map: {e}"))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_runs_from_its_first_to_its_last_colour_and_ticks_are_short() {
        assert_eq!(scale_color(0.0), RGBColor(68, 1, 84));
        assert_eq!(scale_color(1.0), RGBColor(253, 231, 37));
        assert_eq!(scale_color(2.0), scale_color(1.0));
        assert_eq!(scale_color(0.0625), RGBColor(70, 23, 103));
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(1234.6), "1235");
        assert_eq!(short(0.123456), "0.123");
        assert_eq!(short(2e-5), "2.00e-5");
        assert_eq!(value_range(&[2.0, f64::NAN, 2.0]), (1.5, 2.5));
    }
}
