//! The torque chart's sentences: each run's torque against its limit ±τ_m, and
//! whether it chatters, from the whole run's integrator steps.

use super::{Seen, Window};
use crate::catalog::Dof;
use crate::scenario::{Integrator, Scenario};
use crate::scheme::Scheme;
use crate::sim::Signal;
use crate::text::{brief, hertz, listed, percent, with_unit};

/// The sampling rate of the torque chart's one-step sampled view, in Hz: the
/// paper's chattering is a sampled controller's, and at 1 kHz it has converged
/// (docs/reproduction.md).
pub const SAMPLED_RATE: f64 = 1000.0;

/// The field the sampled view sets: the controllers' sampling period T_s.
pub const SAMPLED_FIELD: &str = "digital.ts";

/// A change of one field the page offers beside a chart, as a button: its words,
/// what it does (its tooltip and description), the field's path and the value it
/// sets.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Offer {
    pub label: String,
    pub about: String,
    pub path: &'static str,
    pub value: f64,
}

/// A torque that changes by this many times its limit per second on average
/// chatters.
const CHATTER_PER_LIMIT: f64 = 20.0;

/// The sentences under the torque chart of degree of freedom `i`.
pub(super) fn sentences(window: &Window, scenario: &Scenario, i: usize) -> Vec<String> {
    let d = &scenario.plant.dof_names()[i];
    let tau_m = scenario.actuator.tau_m[i];
    std::iter::once(limits(window, d.effort_unit, tau_m))
        .chain(chattering(window, d, i, tau_m))
        .chain(sliding(window, scenario))
        .collect()
}

/// What the sliding-mode law's torque is when it is drawn as its sliding solution
/// (continuous time under `auto`), and where its chattering is to be seen.
fn sliding(window: &Window, scenario: &Scenario) -> Option<String> {
    let smc = window.with_data.iter().find(|s| s.scheme == Scheme::Smc)?;
    let solved = scenario.digital.is_off() && scenario.sim.integrator.for_law(true) == Integrator::Sliding;
    solved.then(|| {
        format!(
            "{} is drawn as its sliding solution, the exact motion of the continuous-time law, whose torque does not chatter; the chattering the paper reports is a sampled controller's: set the sampling period T_s to 1 ms to see it.",
            smc.label
        )
    })
}

/// The one-step sampled view offered under the torque chart `signal` drawn for
/// `schemes`: while the sliding-mode law is drawn as its sliding solution
/// (continuous time under `auto`, when the chart's line says its torque does not
/// chatter), sampling the controllers at [`SAMPLED_RATE`]; once they are sampled
/// (T_s > 0, still under `auto`), the way back to continuous time. Nothing on
/// another chart, without SMC, or under a fixed-step method.
pub fn sampled_view(signal: Signal, scenario: &Scenario, schemes: &[Scheme]) -> Option<Offer> {
    let torque = matches!(signal, Signal::Torque(_));
    let solved = scenario.sim.integrator.for_law(true) == Integrator::Sliding;
    if !(torque && solved && schemes.contains(&Scheme::Smc)) {
        return None;
    }
    let ts = 1.0 / SAMPLED_RATE;
    if scenario.digital.is_off() {
        Some(Offer {
            label: format!("Sample the controllers at {}", hertz(SAMPLED_RATE)),
            about: format!(
                "Sets the sampling period T_s to {} s: every controller is then computed every {} ms and held in between, and {}'s torque chatters as the paper reports.",
                brief(ts),
                brief(ts * 1e3),
                Scheme::Smc.label()
            ),
            path: SAMPLED_FIELD,
            value: ts,
        })
    } else if scenario.digital.ts > 0.0 {
        Some(Offer {
            label: "Back to continuous time".into(),
            about: format!(
                "Sets the sampling period T_s to 0: the controllers act in continuous time, {} as its sliding solution.",
                Scheme::Smc.label()
            ),
            path: SAMPLED_FIELD,
            value: 0.0,
        })
    } else {
        None
    }
}

/// How long each torque is at its limit, or its peak when it never reaches it.
fn limits(window: &Window, unit: &str, tau_m: f64) -> String {
    let mut items: Vec<String> = Vec::new();
    let mut briefly: Vec<String> = Vec::new();
    for s in &window.with_data {
        let n = s.values().count().max(1);
        let at_limit = s.values().filter(|v| v.abs() >= 0.999 * tau_m).count() as f64 / n as f64;
        if at_limit >= 0.01 {
            items.push(format!(
                "{} is at a limit {} of the time",
                s.label,
                percent(at_limit)
            ));
        } else if at_limit > 0.0 {
            briefly.push(s.label.to_string());
        } else {
            items.push(format!("{} peaks at {}", s.label, with_unit(s.max_abs(), unit)));
        }
    }
    if !briefly.is_empty() {
        let verb = if briefly.len() == 1 { "touches" } else { "touch" };
        items.push(format!("{} {verb} a limit only briefly", listed(&briefly)));
    }
    format!("Limits ±τ_m = ±{}: {}.", with_unit(tau_m, unit), listed(&items))
}

/// Which torques chatter and how fast they change, or how fast the torque changes
/// at most when none does. Chattering is read from the whole run's steps, which
/// the chart's samples cannot show when the torque switches between them.
fn chattering(window: &Window, d: &Dof, i: usize, tau_m: f64) -> Option<String> {
    let unit = d.effort_unit;
    let rates: Vec<(&Seen, f64, f64)> = window
        .with_data
        .iter()
        .filter_map(|s| {
            s.end
                .map(|e| (*s, e.chattering.get(i).copied().unwrap_or(0.0), e.step))
        })
        .collect();
    let chattering: Vec<&(&Seen, f64, f64)> = rates
        .iter()
        .filter(|(_, c, _)| *c >= CHATTER_PER_LIMIT * tau_m)
        .collect();
    let switching = switching(&chattering);
    match &chattering[..] {
        [] if rates.is_empty() => None,
        [] => {
            let most = rates.iter().map(|(_, c, _)| *c).fold(0.0, f64::max);
            Some(format!(
                "No chattering: over the runs the torque changes by at most {}/s on average.",
                with_unit(most, unit)
            ))
        }
        [(s, c, _)] => Some(format!(
            "{}'s {} chatters: over its run it changes by {}/s on average{switching}.",
            s.label,
            d.effort,
            with_unit(*c, unit)
        )),
        many => {
            let names: Vec<String> = many.iter().map(|(s, _, _)| s.label.to_string()).collect();
            let values: Vec<String> = many.iter().map(|(_, c, _)| brief(*c)).collect();
            Some(format!(
                "{} chatters for {}: over their runs it changes by {} {unit}/s on average{switching}.",
                d.effort,
                listed(&names),
                listed(&values)
            ))
        }
    }
}

/// ", switching at the integrator's step of … s, …" when every chattering torque
/// (with its rate and step) varies ten times more at the steps than between the
/// chart's samples, all on one step; else nothing.
fn switching(chattering: &[&(&Seen, f64, f64)]) -> String {
    let faster = chattering
        .iter()
        .all(|(s, c, _)| *c >= 10.0 * s.sampled_variation());
    let step = chattering.first().map(|(_, _, step)| *step);
    match step {
        Some(step) if faster && chattering.iter().all(|(_, _, h)| *h == step) => format!(
            ", switching at the integrator's step of {} s, faster than the chart's samples show",
            brief(step)
        ),
        _ => String::new(),
    }
}
