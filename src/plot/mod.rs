//! The paper's figures as charts over any plotters `DrawingBackend`: the signals a
//! panel shows and one function per figure, so the CLI draws SVG files and the page
//! draws the same charts (`panel` draws one; `rates` the rate-study chart; `scale` the scale study's;
//! `heatmap` a parameter map; `theme` the colours and text they share; `svg` the
//! SVG they are drawn on, the same bytes on every target).

mod heatmap;
mod panel;
mod rates;
mod scale;
mod svg;
mod theme;

pub use heatmap::{describe_map, draw_map, map_svg, MapArea, MapMark, MARK_SYNTAX, NOT_ALLOWED};
pub use panel::{
    decimate, draw_panel, draw_panels, Band, LegendSpot, Line, Mark, Panel, PlotArea, Rect, Scale, YAxis,
};
pub use rates::{draw_rates, rates_svg};
pub use scale::{draw_scale, scale_svg};
pub use svg::Svg;
pub use theme::{color, Theme, REFERENCE};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Curves, Run, Signal, Trace};
use crate::text::capitalised;

/// A drawing error of backend `DB`.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// How the chart of `signal` is scaled unless the reader chooses: the tracking
/// charts show the output bounds, every other chart fits its curves.
pub fn default_scale(signal: Signal) -> Scale {
    match signal {
        Signal::Tracking(_) => Scale::Bounds,
        _ => Scale::Fit,
    }
}

/// The panel of `signal` for `curves`.
pub fn signal_panel<'a>(signal: Signal, scenario: &Scenario, curves: &[Curves<'a>]) -> Panel<'a> {
    let task = &scenario.task;
    let kappa = task.kappa();
    let dofs = scenario.plant.dof_names();
    // A digital controller holds its torque between samples.
    let held = matches!(signal, Signal::Torque(_)) && scenario.digital.ts > 0.0;
    let lines = |pick: &dyn Fn(&'a Trace) -> &'a [f64], only_nussbaum: bool| -> Vec<Line<'a>> {
        curves
            .iter()
            .filter(|c| !only_nussbaum || c.scheme.has_nussbaum())
            .map(|c| Line {
                label: c.pin.map_or_else(|| c.scheme.label().into(), String::from),
                about: c.pin.map_or_else(|| c.scheme.description().into(), pinned_about),
                name: c.pin.map_or_else(
                    || c.scheme.label().into(),
                    |pin| format!("{}, {pin}", c.scheme.label()),
                ),
                color: color(c.scheme),
                dashed: c.pin.is_some(),
                steps: held,
                t: &c.trace.t,
                y: pick(c.trace),
            })
            .filter(|l| !l.y.is_empty())
            .collect()
    };
    match signal {
        Signal::Tracking(i) => {
            let d = &dofs[i];
            let mut l = lines(&|t| &t.q[i], false);
            let longest = curves
                .iter()
                .filter(|c| c.pin.is_none())
                .max_by_key(|c| c.trace.len());
            if let Some(c) = longest {
                let reference = Line {
                    label: format!("{}_d", d.symbol),
                    about: format!(
                        "The reference {s}_d: where {} should be at each time, the desired trajectory the schemes make {s} follow.",
                        d.name,
                        s = d.symbol
                    ),
                    name: format!("{}_d", d.symbol),
                    color: REFERENCE,
                    dashed: false,
                    steps: false,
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
                scale: default_scale(signal),
                bands: Vec::new(),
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
                scale: default_scale(signal),
                bands: Vec::new(),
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
                scale: default_scale(signal),
                bands: Vec::new(),
            }
        }
        Signal::Estimate => Panel {
            title: "Virtual-parameter estimate Θ̂ (direct) / θ̂ (indirect)".into(),
            y_label: "Θ̂, θ̂".into(),
            lines: lines(&|t| &t.theta_hat, true),
            bounds: vec![],
            scale: default_scale(signal),
            bands: Vec::new(),
        },
        Signal::Zeta => Panel {
            title: "Nussbaum variable ζ".into(),
            y_label: "ζ".into(),
            lines: lines(&|t| &t.zeta, true),
            bounds: vec![],
            scale: default_scale(signal),
            bands: Vec::new(),
        },
        Signal::NZeta => Panel {
            title: format!("Nussbaum gain N(ζ) = {}", scenario.nussbaum.function.formula()),
            y_label: "N(ζ)".into(),
            lines: lines(&|t| &t.n_zeta, true),
            bounds: vec![],
            scale: default_scale(signal),
            bands: Vec::new(),
        },
    }
}

/// What the legend entry of a pin labelled `pin` means.
fn pinned_about(pin: &str) -> String {
    format!("{pin}: runs kept with Pin these runs, drawn dashed in each scheme's colour; the label says how their scenario differs from the current one.")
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
        .map(|&s| signal_panel(s, scenario, &curves))
        .collect();
    draw_panels(root, &panels, time_window(scenario, &curves))
}

/// `figure` as an SVG document.
pub fn figure_svg(figure: Figure, scenario: &Scenario, runs: &[Run]) -> Result<String, String> {
    let panels = figure.signals(scenario.dofs()).len() as u32;
    let mut svg = String::new();
    {
        let root = Svg::new(&mut svg, (900, 300 * panels)).into_drawing_area();
        draw_figure(&root, figure, scenario, runs)
            .map_err(|e| format!("drawing {}: {e}", figure.file_stem()))?;
        root.present()
            .map_err(|e| format!("drawing {}: {e}", figure.file_stem()))?;
    }
    Ok(svg)
}
