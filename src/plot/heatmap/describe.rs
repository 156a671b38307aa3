//! A map read in words, for readers who do not see it: how many of its cells
//! finished, how many ran to the end, stopped or were not allowed, and where the
//! metric was lowest and highest.

use super::map_title;
use crate::scheme::Scheme;
use crate::sweep::{Cell, Metric, Sweep};
use crate::text::num;

/// A text alternative for the map of `scheme` from the cells `finished` (in any
/// order) of `sweep`'s cells: how many finished, how many ran to the end, stopped
/// or were not allowed, and where the metric was lowest and highest.
pub fn describe_map(sweep: &Sweep, scheme: Scheme, finished: &[Cell]) -> String {
    let mut out = format!(
        "{}. {} of {} cells finished",
        map_title(sweep, scheme),
        finished.len(),
        sweep.len()
    );
    let allowed: Vec<&Cell> = finished.iter().filter(|c| c.is_allowed()).collect();
    let all_ran = allowed.iter().filter(|c| c.ran == 1.0).count();
    let none_ran = allowed.iter().filter(|c| c.ran == 0.0).count();
    out.push_str(&format!(
        ": in {all_ran} every run reached the end, in {none_ran} none did"
    ));
    if finished.len() > allowed.len() {
        out.push_str(&format!(", {} are not allowed", finished.len() - allowed.len()));
    }
    out.push('.');
    let at = |c: &Cell| {
        sweep
            .axes
            .iter()
            .zip(&c.values)
            .map(|(a, v)| format!("{} = {}", a.path, num(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let finite = allowed.iter().filter(|c| c.metric.is_finite());
    let lo = finite.clone().min_by(|a, b| a.metric.total_cmp(&b.metric));
    let hi = finite.max_by(|a, b| a.metric.total_cmp(&b.metric));
    if let (Some(lo), Some(hi), true) = (lo, hi, sweep.metric != Metric::Status) {
        out.push_str(&format!(
            " Lowest {} at {}; highest {} at {}.",
            num(lo.metric),
            at(lo),
            num(hi.metric),
            at(hi)
        ));
    }
    out
}
