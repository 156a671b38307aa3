//! The findings as people and pages read them: claims.csv (one line per check),
//! claims.md (a Markdown table, then each claim's words, rules and readings) and
//! claims.json (everything, with each run's preset, scheme and seed so that a page
//! can load it). Each is a pure function of the findings: the same findings give
//! the same bytes.

use std::fmt::Write;

use serde::Serialize;

use super::predicate::Evidence;
use super::{Finding, Plan};
use crate::text::{reading, sig4};

/// "seeds 1-20", or "seed 1".
fn seeds(n: u64) -> String {
    if n == 1 {
        "seed 1".into()
    } else {
        format!("seeds 1-{n}")
    }
}

/// A check's runs in a few words: preset, schemes, seeds, horizon, method and step.
fn runs(f: &Finding) -> String {
    let sim = &f.scenario.sim;
    let schemes: Vec<&str> = f.check.schemes.iter().map(|s| s.name()).collect();
    format!(
        "{}: {}; {}; {} s, {} at dt = {} s",
        f.check.preset,
        schemes.join(", "),
        seeds(f.seeds),
        sig4(sim.t_f),
        method(f),
        sig4(sim.dt)
    )
}

/// The integrator's name as the scenario writes it ("auto", "rk4").
fn method(f: &Finding) -> String {
    serde_json::to_value(f.scenario.sim.integrator)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// A check's evidence in a line, as claims.csv and claims.md write it.
pub fn evidence(items: &[Evidence]) -> String {
    let each: Vec<String> = items
        .iter()
        .map(|e| {
            let unit = if e.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", e.unit)
            };
            format!("{} {}{unit}", e.name, reading(e.value))
        })
        .collect();
    each.join("; ")
}

/// The command that wrote the files, for their headers.
fn command(plan: &Plan) -> String {
    let mut c = String::from("els claims");
    if let Some(n) = plan.seeds {
        let _ = write!(c, " --seeds {n}");
    }
    if let Some(t) = plan.t_f {
        let _ = write!(c, " --tf {}", sig4(t));
    }
    c
}

/// A CSV field, quoted when it holds a comma or a quote.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.into()
    }
}

/// claims.csv: one line per check.
pub fn claims_csv(findings: &[Finding]) -> String {
    let mut out =
        String::from("check,claim,preset,schemes,seeds,t_f,integrator,dt,verdict,reading,evidence\n");
    for f in findings {
        let schemes: Vec<&str> = f.check.schemes.iter().map(|s| s.name()).collect();
        let sim = &f.scenario.sim;
        let cells = [
            f.label.clone(),
            f.claim.short.into(),
            f.check.preset.into(),
            schemes.join(" "),
            f.seeds.to_string(),
            sig4(sim.t_f),
            method(f),
            sig4(sim.dt),
            f.judgement.verdict.name().into(),
            f.reading.words().into(),
            evidence(&f.judgement.evidence),
        ];
        let line: Vec<String> = cells.iter().map(|c| field(c)).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}

/// Text for a Markdown table cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// claims.md: the table, then each claim's statement and each check's rule and reading.
pub fn claims_markdown(plan: &Plan, findings: &[Finding]) -> String {
    let mut out = format!(
        "Written by `{}`: every check runs its preset as shipped (its integrator, step and horizon, as the runs column says) for each scheme and noise seed named; a verdict is about those runs and no others.\n\n",
        command(plan)
    );
    out.push_str("| check | claim | runs | verdict | evidence |\n| --- | --- | --- | --- | --- |\n");
    for f in findings {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            f.label,
            cell(f.claim.short),
            cell(&runs(f)),
            cell(f.reading.words()),
            cell(&evidence(&f.judgement.evidence))
        );
    }
    let mut last = "";
    for f in findings {
        if f.claim.id != last {
            last = f.claim.id;
            let _ = write!(
                out,
                "\n**{}.** \"{}\" (the paper, Section IV). The check: {}.\n\n",
                f.claim.id,
                f.claim.statement,
                f.claim.predicate.rule()
            );
        }
        let _ = writeln!(out, "- {} ({}): {}", f.label, f.reading.words(), f.check.note);
    }
    out
}

#[derive(Serialize)]
struct JsonRun {
    preset: &'static str,
    scheme: &'static str,
    seed: u64,
    t_f: f64,
    status: &'static str,
    t_end: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    stop_t: Option<f64>,
}

#[derive(Serialize)]
struct JsonCheck<'a> {
    check: &'a str,
    preset: &'static str,
    schemes: Vec<&'static str>,
    seeds: u64,
    t_f: f64,
    integrator: crate::scenario::Integrator,
    dt: f64,
    rule: String,
    note: &'static str,
    verdict: &'static str,
    reading: super::Reading,
    reading_words: &'static str,
    evidence: &'a [Evidence],
    /// The scenario its runs share; each run sets its own seed.
    scenario: &'a crate::scenario::Scenario,
    runs: Vec<JsonRun>,
}

#[derive(Serialize)]
struct JsonClaim<'a> {
    id: &'static str,
    statement: &'static str,
    short: &'static str,
    /// The rule and its thresholds, as data.
    predicate: super::Predicate,
    checks: Vec<JsonCheck<'a>>,
}

#[derive(Serialize)]
struct JsonClaims<'a> {
    command: String,
    seeds: Option<u64>,
    t_f: Option<f64>,
    claims: Vec<JsonClaim<'a>>,
}

/// claims.json: every claim, its checks with verdict, reading and evidence, and
/// every run with what a page needs to load it (preset, scheme, seed, horizon).
pub fn claims_json(plan: &Plan, findings: &[Finding]) -> String {
    let mut claims: Vec<JsonClaim> = Vec::new();
    for f in findings {
        if claims.last().is_none_or(|c| c.id != f.claim.id) {
            claims.push(JsonClaim {
                id: f.claim.id,
                statement: f.claim.statement,
                short: f.claim.short,
                predicate: f.claim.predicate,
                checks: Vec::new(),
            });
        }
        let check = JsonCheck {
            check: &f.label,
            preset: f.check.preset,
            schemes: f.check.schemes.iter().map(|s| s.name()).collect(),
            seeds: f.seeds,
            t_f: f.scenario.sim.t_f,
            integrator: f.scenario.sim.integrator,
            dt: f.scenario.sim.dt,
            rule: f.claim.predicate.rule(),
            note: f.check.note,
            verdict: f.judgement.verdict.name(),
            reading: f.reading,
            reading_words: f.reading.words(),
            evidence: &f.judgement.evidence,
            scenario: &f.scenario,
            runs: f
                .runs
                .iter()
                .map(|(key, outcome)| JsonRun {
                    preset: key.preset,
                    scheme: key.scheme.name(),
                    seed: key.seed,
                    t_f: key.t_f,
                    status: outcome.status.name(),
                    t_end: outcome.t_end,
                    stop_t: outcome.status.stop_time(),
                })
                .collect(),
        };
        if let Some(c) = claims.last_mut() {
            c.checks.push(check);
        }
    }
    let doc = JsonClaims {
        command: command(plan),
        seeds: plan.seeds,
        t_f: plan.t_f,
        claims,
    };
    serde_json::to_string_pretty(&doc).expect("the findings serialise") + "\n"
}
