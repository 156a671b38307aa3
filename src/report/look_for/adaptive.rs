//! The sentences under the adaptive charts (Θ̂ or θ̂, ζ, N(ζ)): where each curve
//! starts and ends, its extremes or changes of sign, whether it runs away, and
//! whether it levels off by the end of the window.

use super::{Seen, Window};
use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::Signal;
use crate::text::{brief, listed};

/// An adaptive signal this large (in absolute value) has run away.
const RUNAWAY: f64 = 1e6;

/// The sentences under the chart of the adaptive `signal`.
pub(super) fn sentences(window: &Window, scenario: &Scenario, signal: Signal) -> Vec<String> {
    std::iter::once(movement(window, scenario, signal))
        .chain(levelling(window))
        .collect()
}

/// How each curve moves over the window; for N(ζ), after the formula that makes
/// it scale the torque.
fn movement(window: &Window, scenario: &Scenario, signal: Signal) -> String {
    let items: Vec<String> = window.with_data.iter().map(|s| from_to(s, signal)).collect();
    let lead = match signal {
        Signal::NZeta => format!(
            "N(ζ) = {} scales the torque and sets its sign: ",
            scenario.nussbaum.function.formula()
        ),
        _ => "Over the window ".into(),
    };
    format!("{lead}{}.", listed(&items))
}

/// "DAMWOOC's Θ̂ from 0 to 1.2 (highest 2.5)": one curve's first and last value,
/// its extreme or changes of sign, and whether it runs away.
fn from_to(s: &Seen, signal: Signal) -> String {
    let symbol = match signal {
        Signal::Zeta => "ζ",
        Signal::NZeta => "N(ζ)",
        _ if matches!(s.scheme, Scheme::Direct | Scheme::Damwooc) => "Θ̂",
        _ => "θ̂",
    };
    let runs_away = if s.max_abs() >= RUNAWAY {
        ", running away"
    } else {
        ""
    };
    format!(
        "{}'s {} from {} to {}{}{runs_away}",
        s.label,
        symbol,
        brief(s.first()),
        brief(s.last()),
        extreme(s, signal)
    )
}

/// For N(ζ) how often it changes sign; for the others its highest or lowest value
/// when that lies clearly beyond both ends.
fn extreme(s: &Seen, signal: Signal) -> String {
    let (lo, hi) = s.range();
    let (first, last) = (s.first(), s.last());
    if signal == Signal::NZeta {
        match sign_changes(s.y) {
            0 => " (no change of sign)".to_string(),
            1 => " (one change of sign)".to_string(),
            n => format!(" ({n} changes of sign)"),
        }
    } else if hi > first.max(last) + 0.05 * (hi - lo) {
        format!(" (highest {})", brief(hi))
    } else if lo < first.min(last) - 0.05 * (hi - lo) {
        format!(" (lowest {})", brief(lo))
    } else {
        String::new()
    }
}

/// How often `y` changes sign, zeros skipped.
fn sign_changes(y: &[f64]) -> usize {
    let signs: Vec<bool> = y
        .iter()
        .filter(|v| v.is_finite() && **v != 0.0)
        .map(|v| *v > 0.0)
        .collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

/// Which of the runs that go on to the end of the window level off in its last
/// quarter, and which still change.
fn levelling(window: &Window) -> Option<String> {
    let (settled, moving): (Vec<&&Seen>, Vec<&&Seen>) =
        window.going.iter().partition(|s| s.settled(window.tail_from));
    let names = |list: &[&&Seen]| listed(&list.iter().map(|s| s.label.to_string()).collect::<Vec<_>>());
    let rule = "under 5 % of its range in the last quarter";
    match (settled.len(), moving.len()) {
        (0, 0) => None,
        (1, 0) => Some(format!("{} levels off by the end ({rule}).", names(&settled))),
        (_, 0) => Some(format!("Each levels off by the end ({rule}).")),
        (0, _) => Some(format!(
            "{} still {} at the end.",
            names(&moving),
            if moving.len() == 1 { "changes" } else { "change" }
        )),
        _ => Some(format!(
            "{} {} off by the end ({rule}); {} still {}.",
            names(&settled),
            if settled.len() == 1 { "levels" } else { "level" },
            names(&moving),
            if moving.len() == 1 { "changes" } else { "change" }
        )),
    }
}
