//! The error chart's sentences: each run's largest error against its bound κ, and
//! its size in the last quarter of the window.

use super::Window;
use crate::catalog::Dof;
use crate::scenario::Scenario;
use crate::text::{listed, with_unit};

/// The sentences under the error chart of degree of freedom `i`.
pub(super) fn sentences(window: &Window, scenario: &Scenario, i: usize) -> Vec<String> {
    let d = &scenario.plant.dof_names()[i];
    let kappa = scenario.task.kappa()[i];
    let sym = format!("|e1,{}|", d.index);
    std::iter::once(largest(window, d, kappa, &sym))
        .chain(at_the_end(window, d, &sym))
        .collect()
}

/// The bound, each curve's largest error, and whether they stay inside it.
fn largest(window: &Window, d: &Dof, kappa: f64, sym: &str) -> String {
    let with_data = &window.with_data;
    let items: Vec<String> = with_data
        .iter()
        .map(|s| format!("{} {}", s.label, with_unit(s.max_abs(), d.unit)))
        .collect();
    let past: Vec<String> = with_data
        .iter()
        .filter(|s| s.max_abs() >= kappa)
        .map(|s| s.label.to_string())
        .collect();
    let room = with_data
        .iter()
        .map(|s| kappa - s.max_abs())
        .fold(f64::INFINITY, f64::min);
    let verdict = if past.is_empty() && with_data.len() == 1 {
        format!("inside, {} below κ at its closest", with_unit(room, d.unit))
    } else if past.is_empty() {
        format!("all inside, at least {} below κ", with_unit(room, d.unit))
    } else {
        format!(
            "{} {} past κ, as no output constraint holds {} back",
            listed(&past),
            if past.len() == 1 { "goes" } else { "go" },
            if past.len() == 1 { "it" } else { "them" }
        )
    };
    format!(
        "Bound κ = {}. Largest {sym}: {} ({verdict}).",
        with_unit(kappa, d.unit),
        listed(&items)
    )
}

/// The largest error in the last quarter of the window, for the runs that go on
/// to its end.
fn at_the_end(window: &Window, d: &Dof, sym: &str) -> Option<String> {
    let tail = &window.tail;
    let ends: Vec<(&str, f64)> = window
        .going
        .iter()
        .filter_map(|s| s.tail_max_abs(s.y, window.tail_from).map(|e| (s.label, e)))
        .collect();
    match &ends[..] {
        [] => None,
        [(label, e)] => Some(format!(
            "{tail} {label}'s {sym} stays below {}.",
            with_unit(*e, d.unit)
        )),
        _ => {
            let items: Vec<String> = ends
                .iter()
                .map(|(label, e)| format!("{} for {label}", with_unit(*e, d.unit)))
                .collect();
            Some(format!("{tail} {sym} stays below {}.", listed(&items)))
        }
    }
}
