//! The tracking chart's sentences: the output against its bound ±κ_c, and how
//! closely each run follows the reference in the last quarter of the window.

use super::{Seen, Window};
use crate::catalog::Dof;
use crate::scenario::Scenario;
use crate::text::{listed, with_unit};

/// The sentences under the tracking chart of degree of freedom `i`.
pub(super) fn sentences(window: &Window, scenario: &Scenario, i: usize) -> Vec<String> {
    let d = &scenario.plant.dof_names()[i];
    let kc = scenario.task.kappa_c[i];
    std::iter::once(against_bound(window, d, kc))
        .chain(gap_to_reference(window, d))
        .collect()
}

/// Which curves leave ±κ_c and by how much, or which comes closest to it.
fn against_bound(window: &Window, d: &Dof, kc: f64) -> String {
    let with_data = &window.with_data;
    let bound = format!("±κ_c = ±{}", with_unit(kc, d.unit));
    let leaving: Vec<&&Seen> = with_data.iter().filter(|s| s.max_abs() >= kc).collect();
    if leaving.is_empty() {
        let closest = with_data
            .iter()
            .max_by(|a, b| a.max_abs().total_cmp(&b.max_abs()))
            .expect("with data");
        let room = with_unit(kc - closest.max_abs(), d.unit);
        if with_data.len() == 1 {
            format!(
                "{} stays inside {bound}, {room} from it at its closest.",
                closest.label
            )
        } else {
            format!(
                "Every curve stays inside {bound}; {} comes closest, {room} from it.",
                closest.label
            )
        }
    } else {
        let names: Vec<String> = leaving.iter().map(|s| s.label.to_string()).collect();
        let over = leaving.iter().map(|s| s.max_abs() - kc).fold(0.0, f64::max);
        format!(
            "{} {} {bound}, by up to {}{}",
            listed(&names),
            if leaving.len() == 1 { "leaves" } else { "leave" },
            with_unit(over, d.unit),
            if leaving.len() < with_data.len() {
                "; the others stay inside."
            } else {
                "."
            }
        )
    }
}

/// The largest gap to the reference in the last quarter of the window, for the
/// runs that go on to its end.
fn gap_to_reference(window: &Window, d: &Dof) -> Option<String> {
    let tail = &window.tail;
    let gaps: Vec<(&str, f64)> = window
        .going
        .iter()
        .filter_map(|s| s.tail_max_abs(s.other, window.tail_from).map(|g| (s.label, g)))
        .collect();
    match &gaps[..] {
        [] => None,
        [(label, g)] => Some(format!(
            "{tail} {label} stays within {} of {}_d.",
            with_unit(*g, d.unit),
            d.symbol
        )),
        _ => {
            let items: Vec<String> = gaps
                .iter()
                .map(|(label, g)| format!("{} for {label}", with_unit(*g, d.unit)))
                .collect();
            Some(format!(
                "{tail} the gap to {}_d stays below {}.",
                d.symbol,
                listed(&items)
            ))
        }
    }
}
