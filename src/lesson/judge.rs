//! A check judged and a question graded over the current runs, each result in
//! sentences a student reads: what the run did, and what the goal asks when it
//! did not.

use serde::Serialize;

use super::{
    scheme_words, Atom, Bounds, Check, MetricRef, Observed, Question, StopReason, Tolerance, Verdict,
};
use crate::catalog::Dof;
use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::Status;
use crate::text::{brief, capitalised, sig3, with_unit};

/// A check's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckResult {
    #[serde(serialize_with = "verdict_name")]
    pub verdict: Verdict,
    /// Each condition's result in a sentence, in the check's order.
    pub results: Vec<String>,
    /// What the student reads: every condition's sentence when the check passes,
    /// else those of the conditions not met.
    pub words: String,
}

/// A question's grade.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Grade {
    /// Holds for a right answer, Fails for a wrong one, Undecided when the answer
    /// cannot be graded (not a number, or the run it reads is missing).
    #[serde(serialize_with = "verdict_name")]
    pub verdict: Verdict,
    pub words: String,
    /// The value the run shows, for a number question whose run has it.
    pub expected: Option<f64>,
}

fn verdict_name<S: serde::Serializer>(v: &Verdict, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(v.name())
}

/// The run of `scheme` among `runs`.
fn run_of<'a>(runs: &'a [Observed<'a>], scheme: Scheme) -> Option<&'a Observed<'a>> {
    runs.iter().find(|r| r.scheme == scheme)
}

fn not_run(scheme: Scheme) -> String {
    format!(
        "{} has not run: tick it to run it.",
        capitalised(scheme_words(scheme))
    )
}

/// "the direct law's IAE (integrated absolute error) of joint 1".
fn metric_words(m: &MetricRef, dofs: &[Dof]) -> String {
    let of = m
        .joint
        .and_then(|j| dofs.get(j - 1))
        .map_or_else(String::new, |d| format!(" of {}", d.name));
    format!("{}'s {}{of}", scheme_words(m.scheme), m.metric.words)
}

/// Whether `v` is within `b`.
fn within(b: &Bounds, v: f64) -> bool {
    b.at_least.is_none_or(|lo| v >= lo) && b.at_most.is_none_or(|hi| v <= hi)
}

/// "at most 3 rad·s", "at least 1", "between 2.9 and 3 rad·s".
fn range_words(b: &Bounds, unit: &str) -> String {
    let u = |v: f64| with_unit(v, unit);
    match (b.at_least, b.at_most) {
        (Some(lo), Some(hi)) => format!("between {} and {}", brief(lo), u(hi)),
        (Some(lo), None) => format!("at least {}", u(lo)),
        (_, Some(hi)) => format!("at most {}", u(hi)),
        (None, None) => String::new(),
    }
}

/// "k ≤ 20", "κ_c ≥ 1.5", "0.0001 ≤ T_s ≤ 0.001".
fn field_range(b: &Bounds, name: &str) -> String {
    match (b.at_least, b.at_most) {
        (Some(lo), Some(hi)) if lo == hi => format!("{name} = {lo}"),
        (Some(lo), Some(hi)) => format!("{lo} ≤ {name} ≤ {hi}"),
        (Some(lo), None) => format!("{name} ≥ {lo}"),
        (_, Some(hi)) => format!("{name} ≤ {hi}"),
        (None, None) => String::new(),
    }
}

/// Why a run stopped, in words.
fn reason_words(reason: StopReason) -> &'static str {
    match reason {
        StopReason::Barrier => "at its error bound",
        StopReason::Diverged => "because the simulation blew up",
        StopReason::StepBudget => "because the integrator could not keep its accuracy",
    }
}

fn reason_of(status: &Status) -> Option<StopReason> {
    match status {
        Status::Ok => None,
        Status::Barrier { .. } => Some(StopReason::Barrier),
        Status::Diverged { .. } => Some(StopReason::Diverged),
        Status::StepBudget { .. } => Some(StopReason::StepBudget),
    }
}

impl Atom {
    /// Whether the condition holds on `runs` of `scenario`, and the result in a sentence.
    pub fn judge(&self, scenario: &Scenario, runs: &[Observed]) -> (Verdict, String) {
        let dofs = scenario.plant.dof_names();
        match self {
            Atom::Status { scheme, ran, reason } => {
                let Some(r) = run_of(runs, *scheme) else {
                    return (Verdict::Undecided, not_run(*scheme));
                };
                let did = format!(
                    "{} {}",
                    capitalised(scheme_words(*scheme)),
                    r.outcome.status.plain(dofs, r.outcome.t_end)
                );
                let stopped_for = reason_of(&r.outcome.status);
                let holds = if *ran {
                    r.ran()
                } else {
                    stopped_for.is_some() && (reason.is_none() || *reason == stopped_for)
                };
                if holds {
                    return (Verdict::Holds, format!("{did}."));
                }
                let asks = match (ran, reason) {
                    (true, _) => format!("to run the {} s", sig3(r.t_f)),
                    (false, None) => "to stop".into(),
                    (false, Some(reason)) => format!("to stop {}", reason_words(*reason)),
                };
                (Verdict::Fails, format!("{did}; the goal asks it {asks}."))
            }
            Atom::Metric { of, bounds } => {
                let Some(r) = run_of(runs, of.scheme) else {
                    return (Verdict::Undecided, not_run(of.scheme));
                };
                let what = capitalised(&metric_words(of, dofs));
                let unit = of.metric.unit(dofs, of.joint);
                let asks = range_words(bounds, &unit);
                match of.metric.value(r.outcome, of.joint) {
                    None => (
                        Verdict::Fails,
                        format!(
                            "{what} has no value: {}; the goal asks {asks}.",
                            of.metric.missing()
                        ),
                    ),
                    Some(v) if within(bounds, v) => (
                        Verdict::Holds,
                        format!("{what} is {}, {asks} as the goal asks.", with_unit(v, &unit)),
                    ),
                    Some(v) => (
                        Verdict::Fails,
                        format!("{what} is {}; the goal asks {asks}.", with_unit(v, &unit)),
                    ),
                }
            }
            Atom::Field { path, joint, bounds } => {
                let tree = serde_json::to_value(scenario).expect("a scenario always serialises");
                let value = tree.pointer(&format!("/{}", path.replace('.', "/")));
                let values: Vec<f64> = match value {
                    Some(serde_json::Value::Array(items)) => {
                        items.iter().filter_map(serde_json::Value::as_f64).collect()
                    }
                    Some(v) => v.as_f64().into_iter().collect(),
                    None => Vec::new(),
                };
                let spec = scenario.fields().find(|f| f.path == *path);
                let symbol = spec.map_or(*path, |s| if s.symbol.is_empty() { s.label } else { s.symbol });
                let (name, read) = match joint.and_then(|j| dofs.get(j - 1).map(|d| (j, d))) {
                    Some((j, d)) => (
                        format!("{symbol} of {}", d.name),
                        values.get(j - 1).copied().into_iter().collect(),
                    ),
                    None => (symbol.to_string(), values),
                };
                let shown = read.iter().map(f64::to_string).collect::<Vec<_>>().join(", ");
                let asks = field_range(bounds, &name);
                let every = if read.len() > 1 {
                    " for every degree of freedom"
                } else {
                    ""
                };
                if !read.is_empty() && read.iter().all(|&v| within(bounds, v)) {
                    (
                        Verdict::Holds,
                        format!("{name} is {shown}: {asks}{every}, as the goal asks."),
                    )
                } else {
                    (
                        Verdict::Fails,
                        format!("{name} is {shown}; the goal asks {asks}{every}."),
                    )
                }
            }
        }
    }
}

impl Check {
    /// The check on `runs` of `scenario`: it passes when every condition holds.
    pub fn judge(&self, scenario: &Scenario, runs: &[Observed]) -> CheckResult {
        let judged: Vec<(Verdict, String)> = self.all.iter().map(|a| a.judge(scenario, runs)).collect();
        let verdict = if judged.iter().any(|(v, _)| *v == Verdict::Fails) {
            Verdict::Fails
        } else if judged.iter().any(|(v, _)| *v == Verdict::Undecided) {
            Verdict::Undecided
        } else {
            Verdict::Holds
        };
        let words = judged
            .iter()
            .filter(|(v, _)| verdict == Verdict::Holds || *v != Verdict::Holds)
            .map(|(_, w)| w.as_str())
            .collect::<Vec<_>>()
            .join(" ");
        CheckResult {
            verdict,
            results: judged.into_iter().map(|(_, w)| w).collect(),
            words,
        }
    }
}

/// "5 %", "0.01 s".
fn tolerance_words(t: Tolerance, unit: &str) -> String {
    match t {
        Tolerance::Relative(r) => format!("{} %", sig3(100.0 * r)),
        Tolerance::Absolute(a) => with_unit(a, unit),
    }
}

/// The value `metric` has on `runs`, or why there is none.
fn value_of(metric: &MetricRef, scenario: &Scenario, runs: &[Observed]) -> Result<f64, String> {
    let r = run_of(runs, metric.scheme).ok_or_else(|| not_run(metric.scheme))?;
    metric.metric.value(r.outcome, metric.joint).ok_or_else(|| {
        format!(
            "{} has no value: {}.",
            capitalised(&metric_words(metric, scenario.plant.dof_names())),
            metric.metric.missing()
        )
    })
}

/// The longest part of an answer a sentence quotes, in characters.
const QUOTED: usize = 24;

impl Question {
    /// The value a number question expects on `runs` of `scenario`, or why there is
    /// none (its run is missing or has no such value); None for a choice.
    pub fn expected(&self, scenario: &Scenario, runs: &[Observed]) -> Option<Result<f64, String>> {
        match self {
            Question::Number { metric, .. } => Some(value_of(metric, scenario, runs)),
            Question::Choice { .. } => None,
        }
    }

    /// The student's `answer` (a choice's index from 0, or a number, with or
    /// without the unit) graded on `runs` of `scenario`.
    pub fn grade(&self, answer: &str, scenario: &Scenario, runs: &[Observed]) -> Grade {
        let answer = answer.trim();
        let graded = |verdict, words: String, expected| Grade {
            verdict,
            words,
            expected,
        };
        match self {
            Question::Choice {
                options,
                answer: right,
                ..
            } => match answer.parse::<usize>() {
                Ok(i) if i == *right => graded(Verdict::Holds, format!("Right: {}", options[i]), None),
                Ok(i) if i < options.len() => graded(Verdict::Fails, "Not quite.".into(), None),
                _ => graded(Verdict::Undecided, "Choose one of the options.".into(), None),
            },
            Question::Number {
                metric,
                tolerance,
                unit,
                ..
            } => {
                let expected = match value_of(metric, scenario, runs) {
                    Ok(v) => v,
                    Err(why) => return graded(Verdict::Undecided, why, None),
                };
                let number = match answer.strip_suffix(unit.as_str()) {
                    Some(rest) if !unit.is_empty() => rest.trim(),
                    _ => answer,
                };
                let Some(given) = number.parse::<f64>().ok().filter(|v| v.is_finite()) else {
                    let unit = if unit.is_empty() {
                        String::new()
                    } else {
                        format!(" in {unit}")
                    };
                    let quoted: String = answer.chars().take(QUOTED).collect();
                    return graded(
                        Verdict::Undecided,
                        format!("“{quoted}” is not a number: type a number{unit}."),
                        Some(expected),
                    );
                };
                let room = match *tolerance {
                    Tolerance::Relative(r) => r * expected.abs(),
                    Tolerance::Absolute(a) => a,
                };
                if (given - expected).abs() <= room {
                    graded(
                        Verdict::Holds,
                        format!("Right: the run shows {}.", with_unit(expected, unit)),
                        Some(expected),
                    )
                } else {
                    graded(
                        Verdict::Fails,
                        format!(
                            "Not quite: {} is not within {} of what the run shows.",
                            with_unit(given, unit),
                            tolerance_words(*tolerance, unit)
                        ),
                        Some(expected),
                    )
                }
            }
        }
    }
}
