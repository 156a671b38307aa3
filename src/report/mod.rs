//! Turning runs into what people read: the metrics summary (metrics.json), the
//! Table-1-style comparison with the paper's reported numbers beside ours, and the
//! "what to look for" line under each chart.

mod look_for;
mod summary;
mod table;

pub use look_for::{look_for, sampled_view, Offer, RunEnd, SAMPLED_FIELD, SAMPLED_RATE};
pub use summary::{metrics_json, summaries_json, Summary};
pub use table::{comparison_table, metric_rows, Cell, Row};

use crate::scheme::PaperMetrics;
use crate::sim::Run;

/// The paper's Table 1 row for the run's scheme, when the run is on the paper's
/// plant and the paper reports one.
fn paper_metrics(run: &Run) -> Option<PaperMetrics> {
    run.in_the_paper.then(|| run.scheme.paper_metrics()).flatten()
}
