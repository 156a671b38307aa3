//! The predicates the checks apply to their runs: each reads only statuses and
//! metrics, returns a verdict and the numbers it rests on, and states its rule
//! (thresholds included) in words.

use serde::Serialize;

use super::Observed;
use crate::scheme::Scheme;
use crate::sim::metrics::SETTLING_BAND;

/// What a predicate found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The runs did what the claim says.
    Holds,
    /// A run did what the claim says cannot happen.
    Fails,
    /// The runs neither show it nor contradict it.
    Undecided,
}

impl Verdict {
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::Undecided => "undecided",
        }
    }
}

/// One number a verdict rests on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evidence {
    pub name: String,
    pub value: f64,
    /// Empty for a count or a ratio.
    pub unit: &'static str,
}

/// A verdict and its evidence.
#[derive(Clone, Debug, PartialEq)]
pub struct Judgement {
    pub verdict: Verdict,
    pub evidence: Vec<Evidence>,
}

/// A rule over a check's runs, with its thresholds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "rule", rename_all = "snake_case")]
pub enum Predicate {
    /// C1: every run reaches its horizon with |q_i| < κ_c,i at every step point.
    Tracks,
    /// C2: fails when a run stops before its horizon; holds when every run ends
    /// settled, |e1,i| below the settling band from some time on.
    Settles,
    /// C3: fails when a run's command τ_c is saturated more than `most` of its time.
    TorqueModerate { most: f64 },
    /// C4: fails when Θ̂ or θ̂ reaches `bound` in a run.
    EstimateBounded { bound: f64 },
    /// C5: fails when ζ reaches `zeta` or |N(ζ)| reaches `n_zeta` in a run.
    NussbaumBounded { zeta: f64, n_zeta: f64 },
    /// C6: the indirect law's median IAE within `iae` and MIAC within `miac`
    /// (relative) of the direct law's, per degree of freedom.
    SameAccuracy { iae: f64, miac: f64 },
    /// C7: SMC settles sooner, has the larger IAE on every degree of freedom, and
    /// at least `chattering` times the laws' chattering index on each.
    SmcFastCoarseChattering { chattering: f64 },
    /// C8: every unconstrained run breaks |q_i| < κ_c,i while every constrained one
    /// reaches its horizon keeping it.
    UnconstrainedBreaks,
}

fn ev(name: impl Into<String>, value: f64, unit: &'static str) -> Evidence {
    Evidence {
        name: name.into(),
        value,
        unit,
    }
}

/// The largest of `values`, a non-finite one counting as infinite; 0 when none.
fn largest(values: impl Iterator<Item = f64>) -> f64 {
    values
        .map(|v| if v.is_nan() { f64::INFINITY } else { v })
        .fold(0.0, f64::max)
}

/// The median of `values` (the mean of the middle two of an even count).
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

/// The runs, how many reached their horizon, and the earliest stop when one did not.
fn reach(runs: &[Observed]) -> (usize, Vec<Evidence>) {
    let ran = runs.iter().filter(|r| r.ran()).count();
    let mut out = vec![
        ev("runs", runs.len() as f64, ""),
        ev("reached the horizon", ran as f64, ""),
    ];
    let stops = runs.iter().filter_map(|r| r.outcome.status.stop_time());
    if let Some(first) = stops.reduce(f64::min) {
        out.push(ev("earliest stop", first, "s"));
    }
    (ran, out)
}

/// The seeds at which every one of `schemes` reached its horizon, and for each
/// scheme the median over those seeds of `metric`; None when there are none.
fn paired(
    runs: &[Observed],
    schemes: &[Scheme],
    metric: impl Fn(&Observed) -> Vec<f64>,
) -> Option<(usize, Vec<Vec<f64>>)> {
    let of = |scheme: Scheme, seed: u64| runs.iter().find(|r| r.scheme == scheme && r.seed == seed);
    let mut seeds: Vec<u64> = runs.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    seeds.retain(|&seed| schemes.iter().all(|&s| of(s, seed).is_some_and(|r| r.ran())));
    let first = of(schemes[0], *seeds.first()?)?;
    let dofs = metric(first).len();
    let medians = schemes
        .iter()
        .map(|&s| {
            (0..dofs)
                .map(|i| {
                    median(
                        seeds
                            .iter()
                            .filter_map(|&k| of(s, k))
                            .map(|r| metric(r)[i])
                            .collect(),
                    )
                })
                .collect()
        })
        .collect();
    Some((seeds.len(), medians))
}

impl Predicate {
    /// The rule in words, thresholds included.
    pub fn rule(&self) -> String {
        match *self {
            Predicate::Tracks => "holds when every run reaches its horizon with |q_i| < κ_c,i at every step point (\"satisfactory\" has no number in the paper: running the horizon is read as tracking); fails otherwise".into(),
            Predicate::Settles => format!("fails when a run stops before its horizon; holds when every run ends settled (|e1,i| < {SETTLING_BAND} rad from some time on, every degree of freedom); undecided otherwise, as a finite run cannot refute a limit"),
            Predicate::TorqueModerate { most } => format!("|τ_i| ≤ τ_m,i by the actuator's saturation; fails when the command τ_c is saturated more than {} % of a run's time; holds when no run does and every run reaches its horizon; undecided otherwise", most * 100.0),
            Predicate::EstimateBounded { bound } => format!("fails when Θ̂ or θ̂ reaches {bound} in a run; holds when it stays below in every run and every run reaches its horizon; undecided otherwise"),
            Predicate::NussbaumBounded { zeta, n_zeta } => format!("fails when ζ reaches {zeta} (ζ̇ = χᵀχ η ≥ 0, so its final value is its largest) or |N(ζ)| reaches {n_zeta} in a run; holds when neither does and every run reaches its horizon; undecided otherwise"),
            Predicate::SameAccuracy { iae, miac } => format!("over the seeds at which both laws reach the horizon, the indirect law's median IAE within {} % and median MIAC within {} % of the direct law's on every degree of freedom; undecided when no seed has both", iae * 100.0, miac * 100.0),
            Predicate::SmcFastCoarseChattering { chattering } => format!("over the seeds at which SMC, direct and indirect all reach the horizon: SMC's median settling time (the last degree of freedom's; the horizon when never) below both laws', its median IAE above both laws' on every degree of freedom, and its median chattering index at least {chattering} times both laws' on every degree of freedom; undecided when no seed has all three"),
            Predicate::UnconstrainedBreaks => "holds when every DAMWOOC and IAMWOOC run breaks |q_i| < κ_c,i and every direct and indirect run reaches its horizon keeping it; fails otherwise".into(),
        }
    }

    /// The verdict on `runs`, with its evidence.
    pub fn judge(&self, runs: &[Observed]) -> Judgement {
        let (ran, mut evidence) = reach(runs);
        let all_ran = ran == runs.len();
        let metrics = || runs.iter().map(|r| &r.outcome.metrics);
        let verdict = match *self {
            Predicate::Tracks => {
                let held = metrics().filter(|m| m.constraint_held).count();
                evidence.push(ev("constraint held", held as f64, ""));
                let margin = metrics()
                    .flat_map(|m| m.margin.iter().copied())
                    .fold(f64::INFINITY, f64::min);
                evidence.push(ev("smallest margin κ_c − max|q|", margin, "rad"));
                if all_ran && held == runs.len() {
                    Verdict::Holds
                } else {
                    Verdict::Fails
                }
            }
            Predicate::Settles => {
                let settled: Vec<f64> = metrics()
                    .filter_map(|m| m.settling_time.iter().copied().collect::<Option<Vec<f64>>>())
                    .map(|t| largest(t.into_iter()))
                    .collect();
                evidence.push(ev(
                    format!("settled within {SETTLING_BAND} rad"),
                    settled.len() as f64,
                    "",
                ));
                if !all_ran {
                    Verdict::Fails
                } else if settled.len() == runs.len() {
                    evidence.push(ev("latest settling time", largest(settled.into_iter()), "s"));
                    Verdict::Holds
                } else {
                    Verdict::Undecided
                }
            }
            Predicate::TorqueModerate { most } => {
                let sat = largest(metrics().flat_map(|m| m.saturation_fraction.iter().copied()));
                evidence.push(ev("largest saturated fraction", sat, ""));
                evidence.push(ev(
                    "largest MIAC",
                    largest(metrics().flat_map(|m| m.miac.iter().copied())),
                    "N·m",
                ));
                judge_bound(sat > most, all_ran)
            }
            Predicate::EstimateBounded { bound } => {
                let peak = largest(metrics().filter_map(|m| m.theta_hat_peak));
                evidence.push(ev("largest Θ̂ / θ̂", peak, ""));
                judge_bound(peak >= bound, all_ran)
            }
            Predicate::NussbaumBounded { zeta, n_zeta } => {
                let z = largest(metrics().filter_map(|m| m.zeta_final));
                let n = largest(metrics().filter_map(|m| m.n_zeta_peak));
                evidence.push(ev("largest ζ", z, ""));
                evidence.push(ev("largest |N(ζ)|", n, ""));
                judge_bound(z >= zeta || n >= n_zeta, all_ran)
            }
            Predicate::SameAccuracy { iae, miac } => same_accuracy(runs, iae, miac, &mut evidence),
            Predicate::SmcFastCoarseChattering { chattering } => {
                smc_compared(runs, chattering, &mut evidence)
            }
            Predicate::UnconstrainedBreaks => {
                let (free, bound): (Vec<&Observed>, Vec<&Observed>) =
                    runs.iter().partition(|r| !r.scheme.constrained());
                let broke = free.iter().filter(|r| !r.outcome.metrics.constraint_held).count();
                let kept = bound
                    .iter()
                    .filter(|r| r.ran() && r.outcome.metrics.constraint_held)
                    .count();
                evidence.push(ev(
                    "DAMWOOC / IAMWOOC runs that broke the constraint",
                    broke as f64,
                    "",
                ));
                evidence.push(ev("of DAMWOOC / IAMWOOC runs", free.len() as f64, ""));
                evidence.push(ev(
                    "direct / indirect runs that reached the horizon keeping it",
                    kept as f64,
                    "",
                ));
                evidence.push(ev("of direct / indirect runs", bound.len() as f64, ""));
                if broke == free.len() && kept == bound.len() {
                    Verdict::Holds
                } else {
                    Verdict::Fails
                }
            }
        };
        Judgement { verdict, evidence }
    }
}

/// A boundedness verdict: fails when a run crossed the line, holds when none did
/// and all reached their horizon.
fn judge_bound(crossed: bool, all_ran: bool) -> Verdict {
    match (crossed, all_ran) {
        (true, _) => Verdict::Fails,
        (false, true) => Verdict::Holds,
        (false, false) => Verdict::Undecided,
    }
}

/// The relative difference (b − a) / a, in %.
fn percent(a: f64, b: f64) -> f64 {
    100.0 * (b - a) / a
}

fn same_accuracy(runs: &[Observed], iae: f64, miac: f64, evidence: &mut Vec<Evidence>) -> Verdict {
    let laws = [Scheme::Direct, Scheme::Indirect];
    let Some((n, iaes)) = paired(runs, &laws, |r| r.outcome.metrics.iae.clone()) else {
        return Verdict::Undecided;
    };
    let (_, miacs) = paired(runs, &laws, |r| r.outcome.metrics.miac.clone()).expect("the same seeds");
    evidence.push(ev("seeds compared", n as f64, ""));
    let mut within = true;
    for (what, medians, tolerance) in [("IAE", &iaes, iae), ("MIAC", &miacs, miac)] {
        for (i, (d, k)) in medians[0].iter().zip(&medians[1]).enumerate() {
            let diff = percent(*d, *k);
            within &= diff.abs() <= 100.0 * tolerance;
            evidence.push(ev(
                format!("{what} {}: indirect against direct", i + 1),
                diff,
                "%",
            ));
        }
    }
    if within {
        Verdict::Holds
    } else {
        Verdict::Fails
    }
}

fn smc_compared(runs: &[Observed], chattering: f64, evidence: &mut Vec<Evidence>) -> Verdict {
    let schemes = [Scheme::Smc, Scheme::Direct, Scheme::Indirect];
    let settle = |r: &Observed| {
        vec![largest(
            r.outcome.metrics.settling_time.iter().map(|t| t.unwrap_or(r.t_f)),
        )]
    };
    let Some((n, settling)) = paired(runs, &schemes, settle) else {
        return Verdict::Undecided;
    };
    let (_, iae) = paired(runs, &schemes, |r| r.outcome.metrics.iae.clone()).expect("the same seeds");
    let (_, chat) = paired(runs, &schemes, |r| r.outcome.metrics.chattering.clone()).expect("the same seeds");
    evidence.push(ev("seeds compared", n as f64, ""));
    for (scheme, s) in schemes.iter().zip(&settling) {
        evidence.push(ev(format!("{scheme} median settling time"), s[0], "s"));
    }
    let fast = settling[0][0] < settling[1][0].min(settling[2][0]);
    let mut coarse = true;
    let mut chatters = true;
    for i in 0..iae[0].len() {
        let best = iae[1][i].min(iae[2][i]);
        coarse &= iae[0][i] > iae[1][i].max(iae[2][i]);
        evidence.push(ev(
            format!("IAE {}: SMC / the better law", i + 1),
            iae[0][i] / best,
            "",
        ));
        let most = chat[1][i].max(chat[2][i]);
        chatters &= chat[0][i] >= chattering * most;
        evidence.push(ev(
            format!("chattering {}: SMC / the larger law's", i + 1),
            chat[0][i] / most,
            "",
        ));
    }
    if fast && coarse && chatters {
        Verdict::Holds
    } else {
        Verdict::Fails
    }
}

#[cfg(test)]
mod tests;
