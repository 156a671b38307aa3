//! The paper's claims on the page: the plan of `els claims` (src/claims) for a seed
//! count, each of its runs simulated as the CLI simulates it, and the verdicts of
//! the runs' outcomes, by the library's own predicates, written as the CLI's
//! claims.json (with each check's evidence as its claims.csv words it). The main thread holds a plan for the run list and the verdicts; each
//! worker holds one to run its share.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{field_error, scenario_error, to_js};
use crate::claims::{claims_json, evidence, Outcome, Plan, MAX_SEEDS, SEEDS};
use crate::scenario::Scenario;

/// The claims' seed field: its label, range and the library's default count.
#[wasm_bindgen(js_name = claimSeeds)]
pub fn claim_seeds() -> Result<JsValue, JsError> {
    #[derive(Serialize)]
    struct SeedField {
        label: &'static str,
        min: u64,
        max: u64,
        default: u64,
        integer: bool,
    }
    to_js(&SeedField {
        label: "Noise seeds per check",
        min: 1,
        max: MAX_SEEDS,
        default: SEEDS,
        integer: true,
    })
}

/// The runs of every claim's checks for noise seeds 1 to a count.
#[wasm_bindgen]
pub struct ClaimPlan {
    plan: Plan,
}

#[wasm_bindgen]
impl ClaimPlan {
    /// The plan of `els claims --seeds <seeds>`, every check at its own horizon.
    #[wasm_bindgen(constructor)]
    pub fn new(seeds: f64) -> Result<ClaimPlan, JsValue> {
        let refuse = || {
            field_error(
                "seeds",
                &format!("seeds = {seeds}: must be a whole number from 1 to {MAX_SEEDS}"),
            )
        };
        if seeds.fract() != 0.0 || !(1.0..=MAX_SEEDS as f64).contains(&seeds) {
            return Err(refuse());
        }
        let plan = Plan::new(Some(seeds as u64), None).map_err(|_| refuse())?;
        Ok(ClaimPlan { plan })
    }

    /// Every run, each once, in the order `judge` takes their outcomes:
    /// [{ preset, scheme, seed, t_f, scenario }], the scenario with its seed set.
    pub fn runs(&self) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct PlannedRun<'a> {
            preset: &'static str,
            scheme: &'static str,
            seed: u64,
            t_f: f64,
            scenario: &'a Scenario,
        }
        let list: Vec<PlannedRun> = self
            .plan
            .runs()
            .iter()
            .map(|(key, scenario)| PlannedRun {
                preset: key.preset,
                scheme: key.scheme.name(),
                seed: key.seed,
                t_f: key.t_f,
                scenario,
            })
            .collect();
        to_js(&list)
    }

    /// Simulates run `i` of `runs()` as `els claims` does: { outcome (its status,
    /// t_end and metrics, for `judge`), plain (how it ended, in words) }.
    pub fn run(&self, i: u32) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct Ran {
            outcome: Outcome,
            plain: String,
        }
        let runs = self.plan.runs();
        let (key, scenario) = runs
            .get(i as usize)
            .ok_or_else(|| field_error("run", &format!("run {i}: the plan has {} runs", runs.len())))?;
        let run = crate::simulate(scenario, key.scheme).map_err(scenario_error)?;
        Ok(to_js(&Ran {
            plain: run.status.plain(run.dofs, run.t_end()),
            outcome: Outcome::of(&run),
        })?)
    }

    /// The verdict of every check from `outcomes` (`run`'s, one per run in order):
    /// { json (the text of the claims.json `els claims` writes for the same seeds),
    /// evidence (each check's evidence in a line, as its claims.csv writes it) }.
    pub fn judge(&self, outcomes: JsValue) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct Judged {
            json: String,
            evidence: Vec<String>,
        }
        let outcomes: Vec<Outcome> =
            serde_wasm_bindgen::from_value(outcomes).map_err(|e| JsError::new(&format!("outcomes: {e}")))?;
        let findings = self
            .plan
            .judge(&outcomes)
            .map_err(|e| JsError::new(&e.to_string()))?;
        to_js(&Judged {
            json: claims_json(&self.plan, &findings),
            evidence: findings.iter().map(|f| evidence(&f.judgement.evidence)).collect(),
        })
    }
}
