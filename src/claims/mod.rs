//! The paper's claims as data: each of the claims C1-C8 of the reproduction study
//! (docs/reproduction.md) with its statement quoted from the paper's Section IV,
//! the checks that test it (a shipped preset, the schemes, the noise seeds 1-N,
//! the horizon), the predicate over their runs' metrics and statuses, and what a
//! verdict means: observed over the horizon, guaranteed only under the stated
//! assumptions, refuted, or not testable by a finite run.
//!
//! Nothing here simulates or touches files: a [`Plan`] lists the runs the checks
//! need (each once, however many checks read it), whoever runs them (the CLI on its
//! cores, the page in its workers) hands back one [`Outcome`] per run, and
//! [`Plan::judge`] returns the [`Finding`] of every check.

mod definitions;
mod predicate;
mod table;

use serde::Serialize;

use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Metrics, Run, Status};
pub use definitions::{CLAIMS, SEEDS};
pub use predicate::{Judgement, Predicate, Verdict};
pub use table::{claims_csv, claims_json, claims_markdown, evidence};

/// The most noise seeds a check may take (`--seeds`).
pub const MAX_SEEDS: u64 = 100;

/// The presets the checks run, embedded so that the same definitions run on the
/// page: the shipped scenarios, and the study's tight-bound reading.
const PRESETS: [(&str, &str); 4] = [
    (
        "paper-printed",
        include_str!("../../scenarios/paper-printed.json"),
    ),
    ("kappa-c", include_str!("../../scenarios/kappa-c.json")),
    ("gentle-start", include_str!("../../scenarios/gentle-start.json")),
    (
        "tight-bound",
        include_str!("../../docs/readings/tight-bound.json"),
    ),
];

/// The embedded scenario called `name`, as its file holds it.
pub fn preset_json(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, json)| *json)
}

/// One claim of the paper.
#[derive(Debug)]
pub struct Claim {
    /// Its label in the study: "C1" to "C8".
    pub id: &'static str,
    /// The paper's words (its LaTeX written in Unicode).
    pub statement: &'static str,
    /// The claim in a few words, for a table.
    pub short: &'static str,
    /// What the claim means in numbers, applied to each check's runs.
    pub predicate: Predicate,
    /// What a verdict of [`Verdict::Holds`] means of it.
    pub if_holds: Reading,
    pub checks: &'static [Check],
}

/// One test of a claim: the runs its predicate reads, and how to read them.
#[derive(Debug)]
pub struct Check {
    /// The preset, by name ([`preset_json`]).
    pub preset: &'static str,
    pub schemes: &'static [Scheme],
    /// The noise seeds 1 to this, unless the plan sets another count.
    pub seeds: u64,
    /// The horizon in s; None keeps the preset's.
    pub t_f: Option<f64>,
    /// The honest reading in words: what the preset leaves out or assumes.
    pub note: &'static str,
}

/// What a check's verdict says of its claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reading {
    /// The runs did what the claim says over their horizon; a finite run shows no more.
    Observed,
    /// What the runs show holds by construction or by the paper's argument, under
    /// assumptions the check's note names.
    Guaranteed,
    /// A run did what the claim says cannot happen.
    Refuted,
    /// The runs can neither confirm nor refute it.
    NotTestable,
}

impl Reading {
    /// The reading in a few words.
    pub fn words(self) -> &'static str {
        match self {
            Reading::Observed => "observed over the horizon",
            Reading::Guaranteed => "guaranteed only under the stated assumptions",
            Reading::Refuted => "refuted",
            Reading::NotTestable => "not testable by these runs",
        }
    }
}

/// One run a plan needs: a preset's scenario with its horizon and a seed, and a scheme.
#[derive(Clone, Debug, PartialEq)]
pub struct RunKey {
    pub preset: &'static str,
    pub scheme: Scheme,
    pub seed: u64,
    pub t_f: f64,
}

/// What a check reads of a run: how it ended, when, and its metrics.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Outcome {
    pub status: Status,
    pub t_end: f64,
    pub metrics: Metrics,
}

impl Outcome {
    pub fn of(run: &Run) -> Self {
        Outcome {
            status: run.status,
            t_end: run.t_end(),
            metrics: run.metrics.clone(),
        }
    }
}

/// A run of a check with its outcome, as a predicate sees it.
#[derive(Clone, Copy, Debug)]
pub struct Observed<'a> {
    pub scheme: Scheme,
    pub seed: u64,
    /// The run's horizon in s.
    pub t_f: f64,
    pub outcome: &'a Outcome,
}

impl Observed<'_> {
    /// Whether the run reached its horizon.
    pub fn ran(&self) -> bool {
        self.outcome.status == Status::Ok
    }
}

/// Why a plan could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ClaimsError {
    #[error("--seeds {0}: must be between 1 and {MAX_SEEDS}")]
    Seeds(u64),
    #[error("--tf {t_f}: {preset}: {why}")]
    Horizon {
        t_f: f64,
        preset: &'static str,
        why: String,
    },
    #[error("{0} outcomes for {1} runs")]
    Outcomes(usize, usize),
}

/// The runs of every check, each once, and which checks read which.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The seed count that replaced each check's own, if any.
    pub seeds: Option<u64>,
    /// The horizon that replaced each check's own, if any.
    pub t_f: Option<f64>,
    runs: Vec<(RunKey, Scenario)>,
    /// For each check of [`CLAIMS`], in order: its claim, itself, its scenario
    /// (without the seed) and the indices of its runs.
    checks: Vec<(&'static Claim, &'static Check, Scenario, Vec<usize>)>,
}

/// The verdict of one check, with what it rests on.
#[derive(Clone, Debug)]
pub struct Finding {
    pub claim: &'static Claim,
    pub check: &'static Check,
    /// The check's label: the claim's id and the check's place, "C1.2".
    pub label: String,
    /// The scenario its runs share, but for the seed.
    pub scenario: Scenario,
    pub seeds: u64,
    pub judgement: Judgement,
    pub reading: Reading,
    /// Its runs, in order: scheme by scheme, seeds in order.
    pub runs: Vec<(RunKey, Outcome)>,
}

impl Plan {
    /// The runs of every claim's checks, with `seeds` noise seeds (1 to `seeds`) in
    /// place of each check's own count and `t_f` in place of its horizon, when given.
    pub fn new(seeds: Option<u64>, t_f: Option<f64>) -> Result<Plan, ClaimsError> {
        if let Some(n) = seeds.filter(|n| !(1..=MAX_SEEDS).contains(n)) {
            return Err(ClaimsError::Seeds(n));
        }
        let mut plan = Plan {
            seeds,
            t_f,
            runs: Vec::new(),
            checks: Vec::new(),
        };
        for claim in CLAIMS {
            for check in claim.checks {
                let json = preset_json(check.preset).expect("every check names an embedded preset");
                let mut scenario = Scenario::from_json(json).expect("the embedded presets are valid");
                if let Some(own) = t_f.or(check.t_f) {
                    scenario.sim.t_f = own;
                }
                scenario.validate().map_err(|e| ClaimsError::Horizon {
                    t_f: scenario.sim.t_f,
                    preset: check.preset,
                    why: e.to_string(),
                })?;
                let mut indices = Vec::new();
                for &scheme in check.schemes {
                    for seed in 1..=seeds.unwrap_or(check.seeds) {
                        let key = RunKey {
                            preset: check.preset,
                            scheme,
                            seed,
                            t_f: scenario.sim.t_f,
                        };
                        indices.push(plan.index_of(key, &scenario));
                    }
                }
                plan.checks.push((claim, check, scenario, indices));
            }
        }
        Ok(plan)
    }

    /// The index of the run `key`, added when no check has asked for it yet.
    fn index_of(&mut self, key: RunKey, scenario: &Scenario) -> usize {
        if let Some(i) = self.runs.iter().position(|(k, _)| *k == key) {
            return i;
        }
        let mut s = scenario.clone();
        s.disturbance.seed = key.seed;
        self.runs.push((key, s));
        self.runs.len() - 1
    }

    /// Every run the checks need, each once, with the scenario to simulate.
    pub fn runs(&self) -> &[(RunKey, Scenario)] {
        &self.runs
    }

    /// Every check's finding, from the outcomes of [`Plan::runs`] in their order.
    pub fn judge(&self, outcomes: &[Outcome]) -> Result<Vec<Finding>, ClaimsError> {
        if outcomes.len() != self.runs.len() {
            return Err(ClaimsError::Outcomes(outcomes.len(), self.runs.len()));
        }
        let mut place = 0;
        let mut last = "";
        let mut findings = Vec::new();
        for (claim, check, scenario, indices) in &self.checks {
            place = if claim.id == last { place + 1 } else { 1 };
            last = claim.id;
            let observed: Vec<Observed> = indices
                .iter()
                .map(|&i| Observed {
                    scheme: self.runs[i].0.scheme,
                    seed: self.runs[i].0.seed,
                    t_f: self.runs[i].0.t_f,
                    outcome: &outcomes[i],
                })
                .collect();
            let judgement = claim.predicate.judge(&observed);
            let reading = match judgement.verdict {
                Verdict::Holds => claim.if_holds,
                Verdict::Fails => Reading::Refuted,
                Verdict::Undecided => Reading::NotTestable,
            };
            findings.push(Finding {
                claim,
                check,
                label: format!("{}.{place}", claim.id),
                scenario: scenario.clone(),
                seeds: self.seeds.unwrap_or(check.seeds),
                judgement,
                reading,
                runs: indices
                    .iter()
                    .map(|&i| (self.runs[i].0.clone(), outcomes[i].clone()))
                    .collect(),
            });
        }
        Ok(findings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_runs_what_several_checks_read_once_and_wants_an_outcome_per_run() {
        let plan = Plan::new(Some(1), None).unwrap();
        // paper-printed 2, kappa-c 5 over 40 s and 2 over 400 s, gentle-start 3, tight-bound 4.
        assert_eq!(plan.runs().len(), 16);
        assert!(plan
            .runs()
            .iter()
            .all(|(key, s)| s.disturbance.seed == key.seed && s.sim.t_f == key.t_f));
        let one_horizon = Plan::new(Some(3), Some(1.0)).unwrap();
        assert_eq!(
            one_horizon.runs().len(),
            3 * 14,
            "the 400-s checks take the 40-s runs"
        );
        assert_eq!(plan.judge(&[]).unwrap_err(), ClaimsError::Outcomes(0, 16));
    }

    #[test]
    fn a_plan_refuses_a_seed_count_or_horizon_out_of_range() {
        assert_eq!(Plan::new(Some(0), None).unwrap_err(), ClaimsError::Seeds(0));
        assert_eq!(
            Plan::new(Some(MAX_SEEDS + 1), None).unwrap_err(),
            ClaimsError::Seeds(MAX_SEEDS + 1)
        );
        let err = Plan::new(None, Some(f64::NAN)).unwrap_err().to_string();
        assert!(err.starts_with("--tf NaN: paper-printed: sim.t_f"), "{err}");
    }
}
