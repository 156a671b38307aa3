//! Lessons an instructor writes: a file in `lessons/` with a title and steps, each
//! with its text, an optional set-up of the page (a preset, changed fields, schemes,
//! charts, a time window, locked fields), an optional question (a choice, or a
//! number read off the current run's metrics within a tolerance) and an optional
//! check (a goal over the current runs: a scheme ran the horizon or stopped, a
//! metric or a field at most or at least a value).
//!
//! [`Lesson::from_json`] reads a lesson and checks it against the catalog (every
//! field, value, scheme, chart and metric it names, with the allowed ones in the
//! message); [`Check::judge`] and [`Question::grade`] read an observation of the
//! current runs ([`Observed`], as the claims' predicates do) and say the result in
//! words a student understands. The CLI (`els lesson check`) and the page share
//! them. The format is documented in docs/embedding.md, "Lessons".

mod judge;
mod metric;
mod read;

use serde::Serialize;

pub use crate::claims::{Observed, Outcome, Verdict};
use crate::scenario::Scenario;
use crate::scheme::Scheme;
pub use judge::{CheckResult, Grade};
pub use metric::{MetricDef, METRICS};

/// The page's sections a set-up's `charts` may name beside the plant's charts, as
/// `plots=` takes them (www/js/state.js's `SECTIONS`).
pub const SECTIONS: [&str; 7] = ["arm", "metrics", "status", "rates", "ensemble", "map", "claims"];

/// A lesson, read and checked.
#[derive(Clone, Debug, Serialize)]
pub struct Lesson {
    pub title: String,
    /// What the lesson is about, in a sentence or two.
    pub summary: String,
    pub steps: Vec<Step>,
}

/// One step of a lesson.
#[derive(Clone, Debug, Serialize)]
pub struct Step {
    pub title: String,
    /// Plain paragraphs separated by blank lines; `code` spans allowed.
    pub text: String,
    /// Whether the step has a set-up of its own: the page applies [`Step::scene`]
    /// when the step is shown; a step without one leaves the page as it is.
    pub sets_up: bool,
    /// The page as the step's set-up leaves it, with what it leaves out carried over
    /// from the steps before.
    pub scene: Scene,
    pub question: Option<Question>,
    pub check: Option<Check>,
}

/// What the page shows for a step: a preset with its changed fields, the schemes
/// run, the charts and sections shown, the time window and the locked fields.
#[derive(Clone, Debug, Serialize)]
pub struct Scene {
    pub preset: &'static str,
    /// The fields changed from the preset, as the page's controls hold them (text).
    pub fields: std::collections::BTreeMap<String, String>,
    pub schemes: Vec<Scheme>,
    /// The charts and sections shown; None shows the page's own.
    pub charts: Option<Vec<String>>,
    /// The time window as the page's `window=` takes it ("0,0.25"); None for the
    /// whole run.
    pub window: Option<String>,
    pub locked: Vec<String>,
    /// The scenario the preset and fields make.
    #[serde(skip)]
    pub scenario: Scenario,
}

/// A question of a step.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Question {
    /// Pick one of the options.
    Choice {
        prompt: String,
        options: Vec<String>,
        /// The right option's index, from 0.
        answer: usize,
        hint: String,
        explain: String,
    },
    /// A number read off the current run, right within the tolerance.
    Number {
        prompt: String,
        metric: MetricRef,
        tolerance: Tolerance,
        /// The metric's unit on the step's plant ("s", "rad·s"), empty for a ratio.
        unit: String,
        hint: String,
        explain: String,
    },
}

/// One metric of one scheme's run, as metrics.json names it.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct MetricRef {
    pub scheme: Scheme,
    #[serde(rename = "name", serialize_with = "metric_name")]
    pub metric: &'static MetricDef,
    /// The degree of freedom, from 1, of a per-DOF metric.
    pub joint: Option<usize>,
}

fn metric_name<S: serde::Serializer>(m: &&'static MetricDef, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(m.name)
}

/// How near a number answer must be to the run's value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tolerance {
    /// Within this share of the value (0.05: 5 %).
    Relative(f64),
    /// Within this much of it, in the metric's unit.
    Absolute(f64),
}

/// A goal over the current runs: every atom must hold.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// The goal in words, shown to the student.
    pub goal: String,
    pub all: Vec<Atom>,
    /// Shown after a failing result.
    pub hint: String,
}

/// One condition of a check.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "on", rename_all = "snake_case")]
pub enum Atom {
    /// The scheme ran the horizon (`ran`), or stopped, for `reason` when given.
    Status {
        scheme: Scheme,
        ran: bool,
        reason: Option<StopReason>,
    },
    /// A metric of the scheme's run within the bounds.
    Metric {
        #[serde(flatten)]
        of: MetricRef,
        bounds: Bounds,
    },
    /// A field of the current scenario (one degree of freedom's, or every one's)
    /// within the bounds.
    Field {
        path: &'static str,
        joint: Option<usize>,
        bounds: Bounds,
    },
}

/// Why a run stopped, as metrics.json's `status` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    Barrier,
    Diverged,
    StepBudget,
}

/// A value's allowed range: at most, at least, or both.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bounds {
    pub at_least: Option<f64>,
    pub at_most: Option<f64>,
}

/// Why a lesson was refused: where (the step and the key) and what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{place}: {message}")]
pub struct LessonError {
    /// "step 2, setup.fields", or "lesson" for the file as a whole.
    pub place: String,
    pub message: String,
}

impl Lesson {
    /// Reads a lesson from its JSON and checks it against the catalog.
    pub fn from_json(text: &str) -> Result<Lesson, LessonError> {
        read::lesson(text)
    }
}

/// The scheme as a sentence names it: "the direct law", "SMC".
pub fn scheme_words(scheme: Scheme) -> &'static str {
    match scheme {
        Scheme::Direct => "the direct law",
        Scheme::Indirect => "the indirect law",
        Scheme::Smc => "SMC",
        Scheme::Damwooc => "DAMWOOC",
        Scheme::Iamwooc => "IAMWOOC",
    }
}

#[cfg(test)]
mod tests;
