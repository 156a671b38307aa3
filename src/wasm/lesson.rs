//! Lessons on the page: a lesson file read and checked by the library, its steps
//! given to the page, and a step's check and question judged over the page's
//! current runs (the scenario and the metrics of `run-finished`), so that the page
//! and `els lesson check` share one implementation.

use std::collections::BTreeMap;

use serde::Deserialize;
use wasm_bindgen::prelude::*;

use super::{field_error, read_scenario, to_js};
use crate::lesson::{Lesson, Observed, Outcome, Step};
use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Metrics, Status};

/// A lesson read and checked: `new LessonPlan(text)` throws an `Error` naming the
/// step and the key (its `field` property is the place, "step 2, setup.fields").
#[wasm_bindgen]
pub struct LessonPlan {
    lesson: Lesson,
}

/// One scheme's entry of the page's metrics (as metrics.json writes it), as far as
/// a check reads it.
#[derive(Deserialize)]
struct Ended {
    status: String,
    stop_t: Option<f64>,
    stop_joint: Option<usize>,
    t_end: f64,
    #[serde(flatten)]
    metrics: Metrics,
}

impl Ended {
    fn outcome(self) -> Result<Outcome, String> {
        let t = self.stop_t.unwrap_or(self.t_end);
        let status = match self.status.as_str() {
            "ok" => Status::Ok,
            "barrier" => Status::Barrier {
                t,
                joint: self.stop_joint.unwrap_or(0),
            },
            "diverged" => Status::Diverged { t },
            "step_budget" => Status::StepBudget { t },
            other => return Err(format!("metrics: unknown status {other:?}")),
        };
        Ok(Outcome {
            status,
            t_end: self.t_end,
            metrics: self.metrics,
        })
    }
}

/// The scenario and the outcomes of the page's current runs.
fn observe(scenario: JsValue, metrics: JsValue) -> Result<(Scenario, Vec<(Scheme, Outcome)>), JsValue> {
    let scenario = read_scenario(scenario)?;
    let text = js_sys::JSON::stringify(&metrics)
        .ok()
        .and_then(|t| t.as_string())
        .ok_or_else(|| JsError::new("metrics: expected an object of the runs' metrics"))?;
    let ended: BTreeMap<String, Ended> =
        serde_json::from_str(&text).map_err(|e| JsError::new(&format!("metrics: {e}")))?;
    let mut outcomes = Vec::new();
    for (name, end) in ended {
        let scheme = super::read_scheme(&name)?;
        outcomes.push((scheme, end.outcome().map_err(|e| JsError::new(&e))?));
    }
    Ok((scenario, outcomes))
}

fn observed<'a>(scenario: &Scenario, outcomes: &'a [(Scheme, Outcome)]) -> Vec<Observed<'a>> {
    outcomes
        .iter()
        .map(|(scheme, outcome)| Observed {
            scheme: *scheme,
            seed: scenario.disturbance.seed,
            t_f: scenario.sim.t_f,
            outcome,
        })
        .collect()
}

#[wasm_bindgen]
impl LessonPlan {
    #[wasm_bindgen(constructor)]
    pub fn new(text: &str) -> Result<LessonPlan, JsValue> {
        Lesson::from_json(text)
            .map(|lesson| LessonPlan { lesson })
            .map_err(|e| field_error(&e.place, &e.to_string()))
    }

    /// The lesson: { title, summary, steps: [{ title, text, sets_up, scene: {
    /// preset, fields, schemes, charts, window, locked }, question, check }] }.
    pub fn lesson(&self) -> Result<JsValue, JsError> {
        to_js(&self.lesson)
    }

    fn step(&self, index: usize) -> Result<&Step, JsError> {
        self.lesson.steps.get(index).ok_or_else(|| {
            JsError::new(&format!(
                "step {index}: the lesson has {} steps",
                self.lesson.steps.len()
            ))
        })
    }

    /// Step `index`'s check (counted from 0) on the current `scenario` and its runs'
    /// `metrics` (scheme → metrics.json entry): { verdict (holds, fails or
    /// undecided), results (a sentence per condition), words }; null when the step
    /// has no check.
    pub fn check(&self, index: usize, scenario: JsValue, metrics: JsValue) -> Result<JsValue, JsValue> {
        let Some(check) = &self.step(index)?.check else {
            return Ok(JsValue::NULL);
        };
        let (scenario, outcomes) = observe(scenario, metrics)?;
        Ok(to_js(&check.judge(&scenario, &observed(&scenario, &outcomes)))?)
    }

    /// The student's `answer` to step `index`'s question graded on the current
    /// runs: { verdict (holds: right, fails: wrong, undecided: not an answer),
    /// words, expected }; null when the step has no question.
    pub fn grade(
        &self,
        index: usize,
        answer: &str,
        scenario: JsValue,
        metrics: JsValue,
    ) -> Result<JsValue, JsValue> {
        let Some(question) = &self.step(index)?.question else {
            return Ok(JsValue::NULL);
        };
        let (scenario, outcomes) = observe(scenario, metrics)?;
        Ok(to_js(&question.grade(
            answer,
            &scenario,
            &observed(&scenario, &outcomes),
        ))?)
    }
}
