//! The "what to look for" line under each chart, in plain words from the runs' own
//! numbers: one reader of each curve (`seen`), one set of sentences per kind of
//! signal (`tracking`, `error`, `torque`, `adaptive`), and one sentence per run
//! that stopped inside the window.

mod adaptive;
mod error;
mod seen;
mod torque;
mod tracking;

use seen::Seen;
pub use torque::{sampled_view, Offer, SAMPLED_FIELD, SAMPLED_RATE};

use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Curves, Run, Signal, Status};
use crate::text::{brief, listed};

/// What the "what to look for" lines know of a finished run beyond its trace: how
/// it ended, and the whole run's chattering per degree of freedom with the
/// integrator step it was measured on (the trace holds the output grid only).
#[derive(Clone, Debug, PartialEq)]
pub struct RunEnd {
    pub status: Status,
    /// (1/t_end) Σ |Δτ_i| over the integrator's steps, as in the metrics.
    pub chattering: Vec<f64>,
    /// The integrator's step in s.
    pub step: f64,
}

impl RunEnd {
    pub fn of(run: &Run) -> RunEnd {
        RunEnd {
            status: run.status,
            chattering: run.metrics.chattering.clone(),
            step: run.stats.dt,
        }
    }
}

/// The curves of one chart with samples in its time window, and the last quarter
/// of the window, where the sentences judge how the runs end.
struct Window<'a> {
    /// The curves with samples in the window.
    with_data: Vec<&'a Seen<'a>>,
    /// Of those, the runs that go on to the end of the window (or are still running).
    going: Vec<&'a Seen<'a>>,
    /// Where the last quarter of the window begins, in s.
    tail_from: f64,
    /// "In the last quarter of the window (from … s)", to begin a sentence.
    tail: String,
}

/// "What to look for" under the chart of `signal` drawn for `curves` (pinned
/// curves are left out) over `t_range`, in plain words from the runs' own numbers:
/// the output against its bound and how closely it follows the reference, the
/// error's room below its bound and its size at the end, the torque against its
/// limit and whether it chatters, how the adaptive signals move and settle, and
/// which runs stopped, when and why (`ends` of the finished runs). One or two
/// sentences, and one per stopped run; empty without curves.
pub fn look_for(
    signal: Signal,
    scenario: &Scenario,
    curves: &[Curves],
    ends: &[(Scheme, RunEnd)],
    t_range: (f64, f64),
) -> String {
    let current: Vec<&Curves> = curves.iter().filter(|c| c.pin.is_none()).collect();
    if current.is_empty() {
        return String::new();
    }
    let adaptive = matches!(signal, Signal::Estimate | Signal::Zeta | Signal::NZeta);
    let shown: Vec<&Curves> = current
        .iter()
        .copied()
        .filter(|c| !adaptive || c.scheme.has_nussbaum())
        .collect();
    if shown.is_empty() {
        return without_adaptive_signals(&current);
    }
    let (t0, t1) = t_range;
    let seen: Vec<Seen> = shown.iter().map(|c| Seen::of(c, signal, ends, t_range)).collect();
    let with_data: Vec<&Seen> = seen.iter().filter(|s| s.has_data()).collect();
    let going: Vec<&Seen> = with_data
        .iter()
        .copied()
        .filter(|s| s.stop.and_then(|st| st.stop_time()).is_none_or(|t| t > t1))
        .collect();
    let tail_from = t0 + 0.75 * (t1 - t0);
    let window = Window {
        with_data,
        going,
        tail_from,
        tail: format!("In the last quarter of the window (from {} s)", brief(tail_from)),
    };
    let mut out: Vec<String> = match signal {
        _ if window.with_data.is_empty() => vec!["No curve has samples in this time window.".into()],
        Signal::Tracking(i) => tracking::sentences(&window, scenario, i),
        Signal::Error(i) => error::sentences(&window, scenario, i),
        Signal::Torque(i) => torque::sentences(&window, scenario, i),
        Signal::Estimate | Signal::Zeta | Signal::NZeta => adaptive::sentences(&window, scenario, signal),
    };
    out.extend(stopped(&seen, scenario, t1));
    out.join(" ")
}

/// Why an adaptive chart shows none of the `current` curves: their laws do not
/// learn Θ̂ or θ̂ and have no ζ.
fn without_adaptive_signals(current: &[&Curves]) -> String {
    let names: Vec<String> = current.iter().map(|c| c.scheme.label().to_string()).collect();
    format!(
        "Only the neuroadaptive laws learn Θ̂ or θ̂ and have ζ and N(ζ): {} has none of them (the size of its learned weights, ‖Ŵ‖, is in the metrics table).",
        listed(&names)
    )
}

/// One sentence for each run that stopped by the end of the window (`t1`): when
/// and why.
fn stopped(seen: &[Seen], scenario: &Scenario, t1: f64) -> Vec<String> {
    let dofs = scenario.plant.dof_names();
    seen.iter()
        .filter_map(|s| {
            let stop = s.stop.filter(|st| st.stop_time().is_some_and(|t| t <= t1))?;
            Some(format!("{} {}.", s.label, stop.plain(dofs, 0.0)))
        })
        .collect()
}
