//! Turning runs into what people read: the metrics summary (metrics.json) and the
//! Table-1-style comparison with the paper's reported numbers beside ours.

use serde::Serialize;

use crate::scheme::PaperMetrics;
use crate::sim::{Metrics, Run, Stats};

/// One scheme's entry of metrics.json.
#[derive(Clone, Debug, Serialize)]
pub struct Summary<'a> {
    /// `ok`, `barrier`, `diverged` or `step_budget`.
    pub status: &'static str,
    /// The status in words.
    pub message: String,
    /// Start time of the step that stopped the run; None when it ran to t_f.
    pub stop_t: Option<f64>,
    /// Joint (from 1) that reached its error bound, for `barrier`.
    pub stop_joint: Option<usize>,
    /// Time of the last step point reached, in s.
    pub t_end: f64,
    #[serde(flatten)]
    pub metrics: &'a Metrics,
    pub stats: Stats,
    /// The paper's Table 1 row for the scheme, if it reports one.
    pub paper: Option<PaperMetrics>,
}

impl<'a> Summary<'a> {
    pub fn of(run: &'a Run) -> Self {
        let stop_joint = match run.status {
            crate::sim::Status::Barrier { joint, .. } => Some(joint),
            _ => None,
        };
        Self {
            status: run.status.name(),
            message: run.status.describe(),
            stop_t: run.status.stop_time(),
            stop_joint,
            t_end: run.t_end(),
            metrics: &run.metrics,
            stats: run.stats,
            paper: run.scheme.paper_metrics(),
        }
    }
}

/// metrics.json: an object keyed by scheme name.
pub fn metrics_json(runs: &[Run]) -> String {
    let map: serde_json::Map<String, serde_json::Value> = runs
        .iter()
        .map(|r| {
            let v = serde_json::to_value(Summary::of(r)).expect("a summary always serialises");
            (r.scheme.name().to_string(), v)
        })
        .collect();
    serde_json::to_string_pretty(&map).expect("a map always serialises")
}

fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), num)
}

/// One row label and how to read its cell from a run.
type Row = (&'static str, Box<dyn Fn(&Run) -> String>);

/// The comparison of every metric of model spec §6, one column per scheme, with
/// the paper's Table 1 numbers beside ours where it reports them.
pub fn comparison_table(runs: &[Run]) -> String {
    let paper = |r: &Run, f: fn(&PaperMetrics) -> f64| {
        r.scheme.paper_metrics().map(|p| format!(" (paper {})", f(&p)))
    };
    let dofs = runs.first().map_or(0, |r| r.trace.dofs());
    let joint_rows = |name: &'static str, get: fn(&Metrics, usize) -> String| -> Vec<Row> {
        (0..dofs)
            .map(|i| -> Row {
                (
                    if i == 0 { name } else { "" },
                    Box::new(move |r: &Run| format!("{}: {}", i + 1, get(&r.metrics, i))),
                )
            })
            .collect()
    };
    let mut rows: Vec<Row> = vec![
        ("status", Box::new(|r: &Run| r.status.name().to_string())),
        ("t_end [s]", Box::new(|r: &Run| num(r.t_end()))),
        (
            "IAE e1,1 [rad·s]",
            Box::new(move |r: &Run| num(r.metrics.iae[0]) + &paper(r, |p| p.iae[0]).unwrap_or_default()),
        ),
        (
            "IAE e1,2 [rad·s]",
            Box::new(move |r: &Run| num(r.metrics.iae[1]) + &paper(r, |p| p.iae[1]).unwrap_or_default()),
        ),
        (
            "MIAC τ1 [N·m]",
            Box::new(move |r: &Run| num(r.metrics.miac[0]) + &paper(r, |p| p.miac[0]).unwrap_or_default()),
        ),
        (
            "MIAC τ2 [N·m]",
            Box::new(move |r: &Run| num(r.metrics.miac[1]) + &paper(r, |p| p.miac[1]).unwrap_or_default()),
        ),
    ];
    rows.extend(joint_rows("max |e1| [rad]", |m, i| num(m.max_abs_e[i])));
    rows.extend(joint_rows("max |q| [rad]", |m, i| num(m.max_abs_q[i])));
    rows.extend(joint_rows("margin κc-max|q|", |m, i| num(m.margin[i])));
    rows.extend(joint_rows("settling [s]", |m, i| opt(m.settling_time[i])));
    rows.extend(joint_rows("chattering [N·m/s]", |m, i| num(m.chattering[i])));
    rows.extend(joint_rows("saturated [frac]", |m, i| {
        num(m.saturation_fraction[i])
    }));
    rows.push((
        "constraint held",
        Box::new(|r: &Run| r.metrics.constraint_held.to_string()),
    ));
    rows.push((
        "Θ̂ final / peak",
        Box::new(
            |r: &Run| match (r.metrics.theta_hat_final, r.metrics.theta_hat_peak) {
                (Some(f), Some(p)) => format!("{} / {}", num(f), num(p)),
                _ => format!(
                    "||Ŵ|| {} / {}",
                    opt(r.metrics.weight_norm_final),
                    opt(r.metrics.weight_norm_peak)
                ),
            },
        ),
    ));
    rows.push(("ζ final", Box::new(|r: &Run| opt(r.metrics.zeta_final))));
    rows.push(("peak |N(ζ)|", Box::new(|r: &Run| opt(r.metrics.n_zeta_peak))));
    rows.push((
        "integrator, dt [s]",
        Box::new(|r: &Run| format!("{:?} {}", r.stats.integrator, num(r.stats.dt)).to_lowercase()),
    ));
    rows.push((
        "steps / rhs evals",
        Box::new(|r: &Run| format!("{} / {}", r.stats.steps, r.stats.rhs_evals)),
    ));

    let mut cells: Vec<Vec<String>> = vec![std::iter::once("metric".to_string())
        .chain(runs.iter().map(|r| r.scheme.name().to_string()))
        .collect()];
    for (label, get) in &rows {
        cells.push(
            std::iter::once(label.to_string())
                .chain(runs.iter().map(get))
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
    for r in runs.iter().filter(|r| r.status != crate::sim::Status::Ok) {
        out.push_str(&format!("{}: {}\n", r.scheme.name(), r.status.describe()));
    }
    out
}
