//! The metrics table: every metric of model spec §6 as rows of cells, one per run,
//! with the paper's Table 1 numbers beside ours, as the page shows it and as the
//! CLI prints it (`comparison_table`).

use serde::Serialize;

use super::paper_metrics;
use crate::catalog::Dof;
use crate::sim::{Metrics, Run, Status};
use crate::text::{num, opt};

/// One cell of the metrics table: our text, the numbers it shows (unrounded, for
/// comparing runs), and the paper's number where its Table 1 has one.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    pub text: String,
    pub values: Vec<f64>,
    pub paper: Option<String>,
}

impl Cell {
    fn text(text: impl Into<String>) -> Cell {
        Cell {
            text: text.into(),
            values: Vec::new(),
            paper: None,
        }
    }

    /// Numbers joined by `separator`.
    fn numbers(values: Vec<f64>, separator: &str) -> Cell {
        let text = values.iter().map(|&v| num(v)).collect::<Vec<_>>().join(separator);
        Cell {
            text,
            values,
            paper: None,
        }
    }

    /// Optional numbers: "-" where one is missing, and no values to compare then.
    fn optional(values: &[Option<f64>], separator: &str) -> Cell {
        let text = values.iter().map(|&v| opt(v)).collect::<Vec<_>>().join(separator);
        Cell {
            text,
            values: values
                .iter()
                .copied()
                .collect::<Option<Vec<f64>>>()
                .unwrap_or_default(),
            paper: None,
        }
    }

    fn with_paper(mut self, paper: Option<f64>) -> Cell {
        self.paper = paper.map(|p| p.to_string());
        self
    }
}

/// One row of the metrics table: its label with the unit, one cell per run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub label: String,
    pub cells: Vec<Cell>,
}

/// "[rad]" when every degree of freedom shares the unit, "[m, m, rad]" when not.
fn units(dofs: &[Dof], unit: impl Fn(&Dof) -> String) -> String {
    let all: Vec<String> = dofs.iter().map(unit).collect();
    if all.windows(2).all(|w| w[0] == w[1]) {
        format!("[{}]", all.first().cloned().unwrap_or_default())
    } else {
        format!("[{}]", all.join(", "))
    }
}

/// How one row reads a run.
type Read = Box<dyn Fn(&Run) -> Cell>;

/// Every metric of model spec §6 as table rows, one cell per run, the paper's Table 1
/// numbers beside ours where it reports them: what the CLI prints and the page shows.
pub fn metric_rows(runs: &[Run]) -> Vec<Row> {
    let dofs = runs.first().map_or(&[][..], |r| r.dofs);
    let mut rows = ending_rows();
    rows.extend(paper_rows(dofs));
    rows.extend(per_dof_rows(dofs));
    rows.extend(adaptive_rows());
    rows.extend(integrator_rows());
    rows.into_iter()
        .map(|(label, read)| Row {
            label,
            cells: runs.iter().map(&read).collect(),
        })
        .collect()
}

/// How the run ended: its status and the time it reached.
fn ending_rows() -> Vec<(String, Read)> {
    vec![
        ("status".into(), Box::new(|r: &Run| Cell::text(r.status.name()))),
        (
            "t_end [s]".into(),
            Box::new(|r: &Run| Cell::numbers(vec![r.t_end()], "")),
        ),
    ]
}

/// IAE and MIAC per degree of freedom, the metrics the paper's Table 1 reports.
fn paper_rows(dofs: &[Dof]) -> Vec<(String, Read)> {
    let mut rows: Vec<(String, Read)> = Vec::new();
    for (i, d) in dofs.iter().enumerate() {
        rows.push((
            format!("IAE e1,{} [{}·s]", d.index, d.unit),
            Box::new(move |r: &Run| {
                Cell::numbers(vec![r.metrics.iae[i]], "")
                    .with_paper(paper_metrics(r).and_then(|p| p.iae.get(i).copied()))
            }),
        ));
    }
    for (i, d) in dofs.iter().enumerate() {
        rows.push((
            format!("MIAC {} [{}]", d.effort, d.effort_unit),
            Box::new(move |r: &Run| {
                Cell::numbers(vec![r.metrics.miac[i]], "")
                    .with_paper(paper_metrics(r).and_then(|p| p.miac.get(i).copied()))
            }),
        ));
    }
    rows
}

/// The error, output, margin, settling, torque and constraint of every degree of
/// freedom, one cell listing them all.
fn per_dof_rows(dofs: &[Dof]) -> Vec<(String, Read)> {
    let per_dof = |get: fn(&Metrics) -> &[f64]| -> Read {
        Box::new(move |r: &Run| Cell::numbers(get(&r.metrics).to_vec(), ", "))
    };
    vec![
        (
            format!("max |e1| {}", units(dofs, |d| d.unit.into())),
            per_dof(|m| &m.max_abs_e),
        ),
        (
            format!("max |q| {}", units(dofs, |d| d.unit.into())),
            per_dof(|m| &m.max_abs_q),
        ),
        (
            format!("margin κ_c − max|q| {}", units(dofs, |d| d.unit.into())),
            per_dof(|m| &m.margin),
        ),
        (
            "settling time (|e1| < 0.02) [s]".into(),
            Box::new(|r: &Run| Cell::optional(&r.metrics.settling_time, ", ")),
        ),
        (
            format!("chattering {}", units(dofs, |d| format!("{}/s", d.effort_unit))),
            per_dof(|m| &m.chattering),
        ),
        ("saturated fraction".into(), per_dof(|m| &m.saturation_fraction)),
        (
            "constraint held".into(),
            Box::new(|r: &Run| Cell::text(if r.metrics.constraint_held { "yes" } else { "no" })),
        ),
    ]
}

/// The adaptive signals: Θ̂ (or the learned weights' size ‖Ŵ‖), ζ and N(ζ).
fn adaptive_rows() -> Vec<(String, Read)> {
    vec![
        (
            "Θ̂ final / peak".into(),
            Box::new(|r: &Run| {
                let m = &r.metrics;
                match (m.theta_hat_final, m.theta_hat_peak) {
                    (Some(f), Some(p)) => Cell::numbers(vec![f, p], " / "),
                    _ => {
                        let mut cell = Cell::optional(&[m.weight_norm_final, m.weight_norm_peak], " / ");
                        cell.text = format!("‖Ŵ‖ {}", cell.text);
                        cell
                    }
                }
            }),
        ),
        (
            "ζ final".into(),
            Box::new(|r: &Run| Cell::optional(&[r.metrics.zeta_final], "")),
        ),
        (
            "peak |N(ζ)|".into(),
            Box::new(|r: &Run| Cell::optional(&[r.metrics.n_zeta_peak], "")),
        ),
    ]
}

/// The integrator, its step and how much work the run took.
fn integrator_rows() -> Vec<(String, Read)> {
    vec![
        (
            "integrator, step [s]".into(),
            Box::new(|r: &Run| {
                Cell::text(format!("{:?} {}", r.stats.integrator, num(r.stats.dt)).to_lowercase())
            }),
        ),
        (
            "steps / rhs evals".into(),
            Box::new(|r: &Run| Cell::text(format!("{} / {}", r.stats.steps, r.stats.rhs_evals))),
        ),
    ]
}

/// The comparison of every metric, one column per scheme, with the paper's Table 1
/// numbers beside ours where it reports them.
pub fn comparison_table(runs: &[Run]) -> String {
    let mut cells: Vec<Vec<String>> = vec![std::iter::once("metric".to_string())
        .chain(runs.iter().map(|r| r.scheme.name().to_string()))
        .collect()];
    for row in metric_rows(runs) {
        cells.push(
            std::iter::once(row.label)
                .chain(row.cells.into_iter().map(|c| match c.paper {
                    Some(p) => format!("{} (paper {p})", c.text),
                    None => c.text,
                }))
                .collect(),
        );
    }
    let widths: Vec<usize> = (0..=runs.len())
        .map(|c| cells.iter().map(|row| row[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for (k, row) in cells.iter().enumerate() {
        let line: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}", w = *w))
            .collect();
        out.push_str(line.join(" | ").trim_end());
        out.push('\n');
        if k == 0 {
            out.push_str(
                &widths
                    .iter()
                    .map(|w| "-".repeat(*w))
                    .collect::<Vec<_>>()
                    .join("-|-"),
            );
            out.push('\n');
        }
    }
    for r in runs.iter().filter(|r| r.status != Status::Ok) {
        out.push_str(&format!("{}: {}\n", r.scheme.name(), r.status.describe(r.dofs)));
    }
    out
}
