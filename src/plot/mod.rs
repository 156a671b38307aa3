//! The paper's figures as charts over any plotters `DrawingBackend`: one function
//! per figure, so the CLI draws SVG files and the page can draw the same charts.
//! Traces are decimated to min/max per pixel column before drawing, so the cost of
//! a chart does not grow with the horizon.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Run, Trace};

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
    // Only the window, and one point either side of it so lines reach its edges.
    let n = t.len().min(y.len());
    let start = t[..n].partition_point(|&tk| tk < t_range.0).saturating_sub(1);
    let end = (t[..n].partition_point(|&tk| tk <= t_range.1) + 1).min(n);
    let (t, y) = (&t[start..end], &y[start..end]);
    let n = t.len();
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

/// One scheme's trace, as the charts read it.
#[derive(Clone, Copy, Debug)]
pub struct Curves<'a> {
    pub scheme: Scheme,
    pub trace: &'a Trace,
}

impl<'a> Curves<'a> {
    /// The curves of every run.
    pub fn of(runs: &'a [Run]) -> Vec<Curves<'a>> {
        runs.iter()
            .map(|r| Curves {
                scheme: r.scheme,
                trace: &r.trace,
            })
            .collect()
    }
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

/// The y axis of a panel: its range, and whether values are shown as
/// sgn(y)·log10(1 + |y|) because they span too many orders of magnitude (a run
/// whose Θ̂ or ζ ran away) for a linear axis to show anything.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YAxis {
    pub lo: f64,
    pub hi: f64,
    pub symlog: bool,
}

/// Largest |y| a linear axis is used for.
const LINEAR_LIMIT: f64 = 1e6;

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
}

impl Panel<'_> {
    fn finite_values(&self) -> impl Iterator<Item = f64> + '_ {
        self.lines
            .iter()
            .flat_map(|l| l.y.iter().copied())
            .chain(self.bounds.iter().copied())
            .filter(|v| v.is_finite())
    }

    /// The axis that shows every finite value and bound, padded by 5 %.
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

/// Where a panel's plotting area landed, in backend pixels: x from `left` to
/// `right` covers the time window `t_range`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotArea {
    pub left: i32,
    pub right: i32,
    pub top: i32,
    pub bottom: i32,
    pub t_range: (f64, f64),
}

/// Draws `panel` into `area` over the time window `t_range`, on the given y axis
/// or the panel's own.
pub fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    t_range: (f64, f64),
    y_axis: Option<YAxis>,
) -> Result<PlotArea, DrawingAreaErrorKind<DB::ErrorType>> {
    let axis = y_axis.unwrap_or_else(|| panel.y_axis());
    let (width, _) = area.dim_in_pixel();
    let y_label = if axis.symlog {
        format!("{}, as sgn·log10(1+|·|)", panel.y_label)
    } else {
        panel.y_label.clone()
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(64)
        .build_cartesian_2d(t_range.0..t_range.1, axis.lo..axis.hi)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_label)
        .max_light_lines(2)
        .light_line_style(RGBColor(238, 238, 238))
        .draw()?;
    for &b in &panel.bounds {
        let b = axis.map(b);
        chart.draw_series(LineSeries::new(
            [(t_range.0, b), (t_range.1, b)],
            BOUND.stroke_width(1),
        ))?;
    }
    for line in &panel.lines {
        let points = decimate(line.t, line.y, t_range, width as usize)
            .into_iter()
            .map(|(t, y)| (t, axis.map(y)));
        let c = line.color;
        chart
            .draw_series(LineSeries::new(points, c.stroke_width(1)))?
            .label(line.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
    }
    if !panel.lines.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .draw()?;
    }
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    Ok(PlotArea {
        left: xs.start,
        right: xs.end,
        top: ys.start,
        bottom: ys.end,
        t_range,
    })
}

/// Draws panels stacked top to bottom.
pub fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    t_range: (f64, f64),
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    for (area, panel) in root.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
        draw_panel(area, panel, t_range, None)?;
    }
    Ok(())
}

/// A signal one panel shows, for every scheme given. Joints count from 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// q_i against q_d,i with ±κ_c,i.
    Tracking(usize),
    /// e1,i with ±κ_i.
    Error(usize),
    /// Applied τ_i with ±τ_m,i.
    Torque(usize),
    /// Θ̂ / θ̂ of the neuroadaptive schemes.
    Estimate,
    /// ζ.
    Zeta,
    /// N(ζ).
    NZeta,
}

impl Signal {
    /// Every signal of a plant with `dofs` degrees of freedom, in the page's order:
    /// tracking, error and torque per degree of freedom, then the adaptive signals.
    pub fn all(dofs: usize) -> Vec<Signal> {
        let per_dof = [Signal::Tracking, Signal::Error, Signal::Torque];
        per_dof
            .iter()
            .flat_map(|make| (0..dofs).map(make))
            .chain([Signal::Estimate, Signal::Zeta, Signal::NZeta])
            .collect()
    }

    /// The name used by the page and in URLs (`tracking1`, `error2`, `theta`, …).
    pub fn name(self) -> String {
        match self {
            Signal::Tracking(i) => format!("tracking{}", i + 1),
            Signal::Error(i) => format!("error{}", i + 1),
            Signal::Torque(i) => format!("torque{}", i + 1),
            Signal::Estimate => "theta".into(),
            Signal::Zeta => "zeta".into(),
            Signal::NZeta => "nzeta".into(),
        }
    }

    /// The signal called `name` for a plant with `dofs` degrees of freedom.
    pub fn from_name(name: &str, dofs: usize) -> Option<Signal> {
        Signal::all(dofs).into_iter().find(|s| s.name() == name)
    }

    /// The panel of this signal for `curves`.
    pub fn panel<'a>(self, scenario: &Scenario, curves: &[Curves<'a>]) -> Panel<'a> {
        let task = &scenario.task;
        let kappa = task.kappa();
        let dofs = scenario.plant.dof_names();
        let lines = |pick: &dyn Fn(&'a Trace) -> &'a [f64], only_nussbaum: bool| -> Vec<Line<'a>> {
            curves
                .iter()
                .filter(|c| !only_nussbaum || c.scheme.has_nussbaum())
                .map(|c| Line {
                    label: c.scheme.label().into(),
                    color: color(c.scheme),
                    t: &c.trace.t,
                    y: pick(c.trace),
                })
                .filter(|l| !l.y.is_empty())
                .collect()
        };
        match self {
            Signal::Tracking(i) => {
                let d = &dofs[i];
                let mut l = lines(&|t| &t.q[i], false);
                let longest = curves.iter().max_by_key(|c| c.trace.len());
                if let Some(c) = longest {
                    let reference = Line {
                        label: format!("{}_d", d.symbol),
                        color: REFERENCE,
                        t: &c.trace.t,
                        y: &c.trace.qd[i],
                    };
                    l.insert(0, reference);
                }
                Panel {
                    title: format!(
                        "{}: {} and {}_d, bounds ±κ_c = ±{}",
                        capitalised(d.name),
                        d.symbol,
                        d.symbol,
                        task.kappa_c[i]
                    ),
                    y_label: format!("{} [{}]", d.symbol, d.unit),
                    lines: l,
                    bounds: vec![task.kappa_c[i], -task.kappa_c[i]],
                }
            }
            Signal::Error(i) => {
                let d = &dofs[i];
                Panel {
                    title: format!(
                        "Tracking error e1,{} of {}, bounds ±κ = ±{:.3}",
                        d.index, d.name, kappa[i]
                    ),
                    y_label: format!("e1,{} [{}]", d.index, d.unit),
                    lines: lines(&|t| &t.e1[i], false),
                    bounds: vec![kappa[i], -kappa[i]],
                }
            }
            Signal::Torque(i) => {
                let d = &dofs[i];
                Panel {
                    title: format!(
                        "Applied {} on {}, limits ±τ_m = ±{}",
                        d.effort, d.name, scenario.actuator.tau_m[i]
                    ),
                    y_label: format!("{} [{}]", d.effort, d.effort_unit),
                    lines: lines(&|t| &t.tau[i], false),
                    bounds: vec![scenario.actuator.tau_m[i], -scenario.actuator.tau_m[i]],
                }
            }
            Signal::Estimate => Panel {
                title: "Virtual-parameter estimate Θ̂ (direct) / θ̂ (indirect)".into(),
                y_label: "Θ̂, θ̂".into(),
                lines: lines(&|t| &t.theta_hat, true),
                bounds: vec![],
            },
            Signal::Zeta => Panel {
                title: "Nussbaum variable ζ".into(),
                y_label: "ζ".into(),
                lines: lines(&|t| &t.zeta, true),
                bounds: vec![],
            },
            Signal::NZeta => Panel {
                title: format!("Nussbaum gain N(ζ) = {}", scenario.nussbaum.function.formula()),
                y_label: "N(ζ)".into(),
                lines: lines(&|t| &t.n_zeta, true),
                bounds: vec![],
            },
        }
    }
}

/// `text` with its first letter in upper case.
fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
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

    /// The panels of the figure for a plant with `dofs` degrees of freedom, top to
    /// bottom.
    pub fn signals(self, dofs: usize) -> Vec<Signal> {
        match self {
            Figure::Tracking | Figure::Constraint => (0..dofs).map(Signal::Tracking).collect(),
            Figure::Errors => (0..dofs).map(Signal::Error).collect(),
            Figure::Torques => (0..dofs).map(Signal::Torque).collect(),
            Figure::Estimates => vec![Signal::Estimate],
            Figure::Nussbaum => vec![Signal::Zeta, Signal::NZeta],
        }
    }

    /// The schemes the figure compares: all, but Fig. 6 leaves out SMC.
    pub fn shows(self, scheme: Scheme) -> bool {
        self != Figure::Constraint || scheme != Scheme::Smc
    }
}

/// The time window [0, longest end] of `curves`, or [0, t_f] when they are empty.
pub fn time_window(scenario: &Scenario, curves: &[Curves]) -> (f64, f64) {
    let t_end = curves
        .iter()
        .filter_map(|c| c.trace.last_time())
        .fold(0.0, f64::max);
    (0.0, if t_end > 0.0 { t_end } else { scenario.sim.t_f })
}

/// Draws `figure` for `runs` into `root`.
pub fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: Figure,
    scenario: &Scenario,
    runs: &[Run],
) -> DrawResult<DB> {
    let curves: Vec<Curves> = Curves::of(runs)
        .into_iter()
        .filter(|c| figure.shows(c.scheme))
        .collect();
    let panels: Vec<Panel> = figure
        .signals(scenario.dofs())
        .iter()
        .map(|s| s.panel(scenario, &curves))
        .collect();
    draw_panels(root, &panels, time_window(scenario, &curves))
}

/// `figure` as an SVG document.
pub fn figure_svg(figure: Figure, scenario: &Scenario, runs: &[Run]) -> Result<String, String> {
    let panels = figure.signals(scenario.dofs()).len() as u32;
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

#[cfg(test)]
mod tests {
    use super::decimate;

    #[test]
    fn decimation_keeps_the_extremes_of_every_column_in_time_order() {
        let t: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| (40.0 * t).sin() + if (t - 4.2).abs() < 5e-4 { 5.0 } else { 0.0 })
            .collect();
        let points = decimate(&t, &y, (0.0, 10.0), 200);
        assert!(
            points.len() <= 4 * 200 + 2 && points.len() > 200,
            "{} points",
            points.len()
        );
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0), "time order");
        assert_eq!(points.first(), Some(&(0.0, y[0])));
        assert_eq!(points.last(), Some(&(t[9999], y[9999])));
        let peak = points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert_eq!(
            peak,
            y.iter().copied().fold(f64::MIN, f64::max),
            "a one-sample spike survives"
        );
        let short = decimate(&t[..100], &y[..100], (0.0, 0.1), 200);
        assert_eq!(short.len(), 100, "few points are kept as they are");
    }
}
