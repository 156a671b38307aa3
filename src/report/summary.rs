//! metrics.json: one scheme's status, stop, metrics, integrator statistics and the
//! paper's Table 1 row, keyed by scheme name.

use serde::Serialize;

use super::paper_metrics;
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
    /// Degree of freedom (from 1) that reached its error bound, for `barrier`.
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
            message: run.status.describe(run.dofs),
            stop_t: run.status.stop_time(),
            stop_joint,
            t_end: run.t_end(),
            metrics: &run.metrics,
            stats: run.stats,
            paper: paper_metrics(run),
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
