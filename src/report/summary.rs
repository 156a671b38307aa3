//! metrics.json: one scheme's status, stop, metrics, integrator statistics and the
//! paper's Table 1 row, keyed by scheme name.

use std::borrow::Cow;

use serde::{Deserialize, Deserializer, Serialize};

use super::paper_metrics;
use crate::model::two_link;
use crate::scenario::Integrator;
use crate::scheme::PaperMetrics;
use crate::sim::{Metrics, Run, Stats};

/// One scheme's entry of metrics.json. It reads back from the value it writes (the
/// page keeps its runs' summaries as JS objects and writes them again as metrics.json).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Summary<'a> {
    /// `ok`, `barrier`, `diverged` or `step_budget`.
    pub status: Cow<'static, str>,
    /// The status in words.
    pub message: String,
    /// Start time of the step that stopped the run; None when it ran to t_f.
    pub stop_t: Option<f64>,
    /// Degree of freedom (from 1) that reached its error bound, for `barrier`.
    pub stop_joint: Option<usize>,
    /// Time of the last step point reached, in s.
    pub t_end: f64,
    #[serde(flatten)]
    pub metrics: Cow<'a, Metrics>,
    #[serde(deserialize_with = "StatsFields::deserialize")]
    pub stats: Stats,
    /// The paper's Table 1 row for the scheme, if it reports one.
    #[serde(deserialize_with = "paper_row")]
    pub paper: Option<PaperMetrics>,
}

/// How [`Stats`] reads back: the fields it writes (the compiler checks they are all).
#[derive(Deserialize)]
#[serde(remote = "Stats")]
struct StatsFields {
    integrator: Integrator,
    dt: f64,
    steps: u64,
    rejected: u64,
    rhs_evals: u64,
    jacobians: u64,
}

/// How a [`PaperMetrics`] row reads back: the fields it writes.
#[derive(Deserialize)]
#[serde(remote = "PaperMetrics")]
struct PaperFields {
    iae: [f64; two_link::DOF],
    miac: [f64; two_link::DOF],
}

fn paper_row<'de, D: Deserializer<'de>>(d: D) -> Result<Option<PaperMetrics>, D::Error> {
    #[derive(Deserialize)]
    struct Row(#[serde(with = "PaperFields")] PaperMetrics);
    Ok(Option::<Row>::deserialize(d)?.map(|Row(row)| row))
}

impl<'a> Summary<'a> {
    pub fn of(run: &'a Run) -> Self {
        let stop_joint = match run.status {
            crate::sim::Status::Barrier { joint, .. } => Some(joint),
            _ => None,
        };
        Self {
            status: Cow::Borrowed(run.status.name()),
            message: run.status.describe(run.dofs),
            stop_t: run.status.stop_time(),
            stop_joint,
            t_end: run.t_end(),
            metrics: Cow::Borrowed(&run.metrics),
            stats: run.stats,
            paper: paper_metrics(run),
        }
    }
}

/// metrics.json: an object keyed by scheme name.
pub fn metrics_json(runs: &[Run]) -> String {
    summaries_json(runs.iter().map(|r| (r.scheme.name().to_string(), Summary::of(r))))
}

/// metrics.json of `summaries`, each with its scheme's name: the schemes in the
/// order of their names, each summary's keys in the order of theirs.
pub fn summaries_json<'a>(summaries: impl IntoIterator<Item = (String, Summary<'a>)>) -> String {
    let map: serde_json::Map<String, serde_json::Value> = summaries
        .into_iter()
        .map(|(name, s)| {
            let v = serde_json::to_value(s).expect("a summary always serialises");
            (name, v)
        })
        .collect();
    serde_json::to_string_pretty(&map).expect("a map always serialises")
}
