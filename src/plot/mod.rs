//! The paper's figures as charts over any plotters `DrawingBackend`: one function
//! per figure, so the CLI draws SVG files and the page can draw the same charts.
//! Traces are decimated to min/max per pixel column before drawing, so the cost of
//! a chart does not grow with the horizon.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::Run;

/// A drawing error of backend `DB`.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The colour of a scheme in every chart and legend (the page uses the same).
pub fn color(scheme: Scheme) -> RGBColor {
    match scheme {
        Scheme::Direct => RGBColor(31, 119, 180),
        Scheme::Indirect => RGBColor(214, 39, 40),
        Scheme::Smc => RGBColor(44, 160, 44),
        Scheme::Damwooc => RGBColor(148, 103, 189),
        Scheme::Iamwooc => RGBColor(255, 127, 14),
    }
}

const BOUND: RGBColor = RGBColor(120, 120, 120);
const REFERENCE: RGBColor = RGBColor(0, 0, 0);

/// Keeps the first and last point and, per pixel column, the points holding the
/// column's minimum and maximum, in time order: what a line chart `width` pixels
/// wide can show.
pub fn decimate(t: &[f64], y: &[f64], t_range: (f64, f64), width: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 2 * width.max(1) {
        return (0..n)
            .filter(|&k| y[k].is_finite())
            .map(|k| (t[k], y[k]))
            .collect();
    }
    let span = (t_range.1 - t_range.0).max(f64::MIN_POSITIVE);
    let column = |tk: f64| (((tk - t_range.0) / span) * width as f64).floor() as i64;
    let mut out = Vec::with_capacity(2 * width + 2);
    let mut k = 0;
    while k < n {
        let c = column(t[k]);
        let (mut lo, mut hi) = (k, k);
        let mut j = k;
        while j < n && column(t[j]) == c {
            if y[j] < y[lo] {
                lo = j;
            }
            if y[j] > y[hi] {
                hi = j;
            }
            j += 1;
        }
        let first = if k == 0 { Some(0) } else { None };
        let last = if j == n { Some(n - 1) } else { None };
        let mut picks = [first, Some(lo.min(hi)), Some(lo.max(hi)), last];
        picks.sort();
        let mut prev = None;
        for p in picks.into_iter().flatten() {
            if Some(p) != prev && y[p].is_finite() {
                out.push((t[p], y[p]));
            }
            prev = Some(p);
        }
        k = j;
    }
    out
}

/// One line of a panel.
pub struct Line<'a> {
    pub label: String,
    pub color: RGBColor,
    pub t: &'a [f64],
    pub y: &'a [f64],
}

/// One chart panel: lines over time plus horizontal bounds (drawn grey).
pub struct Panel<'a> {
    pub title: String,
    pub y_label: String,
    pub lines: Vec<Line<'a>>,
    pub bounds: Vec<f64>,
}

fn y_range(panel: &Panel) -> (f64, f64) {
    let values = panel
        .lines
        .iter()
        .flat_map(|l| l.y.iter().copied())
        .chain(panel.bounds.iter().copied());
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// Draws `panel` into `area` over the time window `t_range`.
pub fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    t_range: (f64, f64),
) -> DrawResult<DB> {
    let (y0, y1) = y_range(panel);
    let (width, _) = area.dim_in_pixel();
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(64)
        .build_cartesian_2d(t_range.0..t_range.1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(panel.y_label.as_str())
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for &b in &panel.bounds {
        chart.draw_series(LineSeries::new(
            [(t_range.0, b), (t_range.1, b)],
            BOUND.stroke_width(1),
        ))?;
    }
    for line in &panel.lines {
        let points = decimate(line.t, line.y, t_range, width as usize);
        let c = line.color;
        chart
            .draw_series(LineSeries::new(points, c.stroke_width(1)))?
            .label(line.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(200, 200, 200))
        .draw()?;
    Ok(())
}

/// Draws panels stacked top to bottom.
pub fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    t_range: (f64, f64),
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    for (area, panel) in root.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
        draw_panel(area, panel, t_range)?;
    }
    Ok(())
}

/// The paper's figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Figure {
    /// Fig. 1: q_i against q_d,i with the output bounds ±κ_c,i.
    Tracking,
    /// Fig. 2: e1,i with the error bounds ±κ_i.
    Errors,
    /// Fig. 3: applied torques τ_i with ±τ_m,i.
    Torques,
    /// Fig. 4: Θ̂ and θ̂.
    Estimates,
    /// Fig. 5: ζ and N(ζ).
    Nussbaum,
    /// Fig. 6: constrained against unconstrained schemes, q_i with ±κ_c,i.
    Constraint,
}

impl Figure {
    pub const ALL: [Figure; 6] = [
        Figure::Tracking,
        Figure::Errors,
        Figure::Torques,
        Figure::Estimates,
        Figure::Nussbaum,
        Figure::Constraint,
    ];

    pub fn file_stem(self) -> &'static str {
        match self {
            Figure::Tracking => "fig1-tracking",
            Figure::Errors => "fig2-errors",
            Figure::Torques => "fig3-torques",
            Figure::Estimates => "fig4-estimates",
            Figure::Nussbaum => "fig5-nussbaum",
            Figure::Constraint => "fig6-constraint",
        }
    }
}

fn scheme_lines<'a>(runs: &'a [Run], pick: impl Fn(&'a Run) -> Option<&'a [f64]>) -> Vec<Line<'a>> {
    runs.iter()
        .filter_map(|r| {
            pick(r).filter(|y| !y.is_empty()).map(|y| Line {
                label: r.scheme.label().into(),
                color: color(r.scheme),
                t: &r.trace.t,
                y,
            })
        })
        .collect()
}

/// The panels of `figure` for `runs`.
pub fn figure_panels<'a>(figure: Figure, scenario: &Scenario, runs: &'a [Run]) -> Vec<Panel<'a>> {
    let task = &scenario.task;
    let kappa = task.kappa();
    let tracking = |i: usize, runs: Vec<&'a Run>, title: String| {
        let mut lines: Vec<Line> = runs
            .iter()
            .map(|r| Line {
                label: r.scheme.label().into(),
                color: color(r.scheme),
                t: &r.trace.t,
                y: &r.trace.q[i],
            })
            .collect();
        if let Some(r) = runs.iter().max_by(|a, b| a.t_end().total_cmp(&b.t_end())) {
            lines.insert(
                0,
                Line {
                    label: format!("q_d,{}", i + 1),
                    color: REFERENCE,
                    t: &r.trace.t,
                    y: &r.trace.qd[i],
                },
            );
        }
        Panel {
            title,
            y_label: format!("q{} [rad]", i + 1),
            lines,
            bounds: vec![task.kappa_c[i], -task.kappa_c[i]],
        }
    };
    match figure {
        Figure::Tracking => (0..2)
            .map(|i| {
                tracking(
                    i,
                    runs.iter().collect(),
                    format!(
                        "Joint {} tracking, bounds ±κ_c,{} = ±{}",
                        i + 1,
                        i + 1,
                        task.kappa_c[i]
                    ),
                )
            })
            .collect(),
        Figure::Constraint => (0..2)
            .map(|i| {
                tracking(
                    i,
                    runs.iter().filter(|r| r.scheme != Scheme::Smc).collect(),
                    format!(
                        "Joint {}: with and without the output constraint, ±κ_c,{}",
                        i + 1,
                        i + 1
                    ),
                )
            })
            .collect(),
        Figure::Errors => (0..2)
            .map(|i| Panel {
                title: format!(
                    "Tracking error e1,{}, bounds ±κ_{} = ±{:.3}",
                    i + 1,
                    i + 1,
                    kappa[i]
                ),
                y_label: format!("e1,{} [rad]", i + 1),
                lines: scheme_lines(runs, |r| Some(&r.trace.e1[i])),
                bounds: vec![kappa[i], -kappa[i]],
            })
            .collect(),
        Figure::Torques => (0..2)
            .map(|i| Panel {
                title: format!(
                    "Applied torque τ{}, limits ±τ_m,{} = ±{}",
                    i + 1,
                    i + 1,
                    scenario.actuator.tau_m[i]
                ),
                y_label: format!("τ{} [N·m]", i + 1),
                lines: scheme_lines(runs, |r| Some(&r.trace.tau[i])),
                bounds: vec![scenario.actuator.tau_m[i], -scenario.actuator.tau_m[i]],
            })
            .collect(),
        Figure::Estimates => vec![Panel {
            title: "Virtual-parameter estimates Θ̂ (direct) and θ̂ (indirect)".into(),
            y_label: "Θ̂, θ̂".into(),
            lines: scheme_lines(runs, |r| {
                r.scheme.has_nussbaum().then_some(&r.trace.theta_hat[..])
            }),
            bounds: vec![],
        }],
        Figure::Nussbaum => vec![
            Panel {
                title: "Nussbaum variable ζ".into(),
                y_label: "ζ".into(),
                lines: scheme_lines(runs, |r| Some(&r.trace.zeta)),
                bounds: vec![],
            },
            Panel {
                title: format!("Nussbaum gain N(ζ) = {}", scenario.nussbaum.function.formula()),
                y_label: "N(ζ)".into(),
                lines: scheme_lines(runs, |r| Some(&r.trace.n_zeta)),
                bounds: vec![],
            },
        ],
    }
}

/// Draws `figure` for `runs` into `root`, over [0, the longest run's end].
pub fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: Figure,
    scenario: &Scenario,
    runs: &[Run],
) -> DrawResult<DB> {
    let t_end = runs.iter().map(Run::t_end).fold(0.0, f64::max);
    let t_range = (0.0, if t_end > 0.0 { t_end } else { scenario.sim.t_f });
    draw_panels(root, &figure_panels(figure, scenario, runs), t_range)
}

/// `figure` as an SVG document.
pub fn figure_svg(figure: Figure, scenario: &Scenario, runs: &[Run]) -> Result<String, String> {
    let panels = figure_panels(figure, scenario, runs).len() as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 300 * panels)).into_drawing_area();
        draw_figure(&root, figure, scenario, runs)
            .map_err(|e| format!("drawing {}: {e}", figure.file_stem()))?;
        root.present()
            .map_err(|e| format!("drawing {}: {e}", figure.file_stem()))?;
    }
    Ok(svg)
}
