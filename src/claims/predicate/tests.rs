//! Each predicate on runs built by hand: it holds on runs that do what its claim
//! says, and not on a run built to violate it.

use super::*;
use crate::claims::Outcome;
use crate::sim::{Metrics, Status};

/// The metrics of a run that went well: the study's kappa-c direct run, rounded.
fn good() -> Metrics {
    Metrics {
        iae: vec![2.95, 0.92],
        miac: vec![6.04, 0.91],
        max_abs_e: vec![0.2, 0.14],
        max_abs_q: vec![1.07, 1.14],
        margin: vec![0.15, 0.08],
        settling_time: vec![Some(0.5), Some(20.8)],
        chattering: vec![18.3, 24.8],
        saturation_fraction: vec![0.0005, 0.0],
        constraint_held: true,
        theta_hat_final: Some(1.36),
        theta_hat_peak: Some(1.54),
        weight_norm_final: None,
        weight_norm_peak: None,
        zeta_final: Some(3.28),
        n_zeta_peak: Some(10.6),
    }
}

fn ran(metrics: Metrics) -> Outcome {
    Outcome {
        status: Status::Ok,
        t_end: 40.0,
        metrics,
    }
}

/// The runs of `outcomes`, scheme by scheme, seeds from 1.
fn runs<'a>(outcomes: &'a [(Scheme, Outcome)]) -> Vec<Observed<'a>> {
    outcomes
        .iter()
        .enumerate()
        .map(|(k, (scheme, outcome))| Observed {
            scheme: *scheme,
            seed: 1 + k as u64 % 2,
            t_f: 40.0,
            outcome,
        })
        .collect()
}

/// Two seeds of each of `schemes`, every run made by `make`.
fn each(schemes: &[Scheme], make: impl Fn(Scheme, u64) -> Outcome) -> Vec<(Scheme, Outcome)> {
    schemes
        .iter()
        .flat_map(|&s| [(s, make(s, 1)), (s, make(s, 2))])
        .collect()
}

const LAWS: [Scheme; 2] = [Scheme::Direct, Scheme::Indirect];

fn verdict(p: Predicate, outcomes: &[(Scheme, Outcome)]) -> Verdict {
    p.judge(&runs(outcomes)).verdict
}

#[test]
fn tracking_fails_on_a_stopped_run_and_on_a_broken_constraint() {
    let fine = each(&LAWS, |_, _| ran(good()));
    assert_eq!(verdict(Predicate::Tracks, &fine), Verdict::Holds);
    let mut stopped = fine.clone();
    stopped[1].1.status = Status::Barrier { t: 0.2, joint: 1 };
    assert_eq!(verdict(Predicate::Tracks, &stopped), Verdict::Fails);
    let mut broke = fine;
    broke[3].1.metrics.constraint_held = false;
    broke[3].1.metrics.margin[1] = -0.01;
    let j = Predicate::Tracks.judge(&runs(&broke));
    assert_eq!(j.verdict, Verdict::Fails);
    assert!(j.evidence.iter().any(|e| e.value == -0.01), "{:?}", j.evidence);
}

#[test]
fn settling_fails_on_a_stopped_run_and_is_undecided_on_one_that_never_settles() {
    let mut settled = good();
    settled.settling_time = vec![Some(0.12), Some(0.11)];
    let fine = each(&LAWS, |_, _| ran(settled.clone()));
    assert_eq!(verdict(Predicate::Settles, &fine), Verdict::Holds);
    let mut stopped = fine.clone();
    stopped[2].1.status = Status::StepBudget { t: 145.3 };
    assert_eq!(verdict(Predicate::Settles, &stopped), Verdict::Fails);
    let mut unsettled = fine;
    unsettled[0].1.metrics.settling_time[0] = None;
    assert_eq!(verdict(Predicate::Settles, &unsettled), Verdict::Undecided);
}

#[test]
fn torque_fails_on_a_command_saturated_most_of_the_time() {
    let p = Predicate::TorqueModerate { most: 0.01 };
    let fine = each(&LAWS, |_, _| ran(good()));
    assert_eq!(verdict(p, &fine), Verdict::Holds);
    let mut saturated = fine.clone();
    saturated[0].1.status = Status::Barrier { t: 0.1958, joint: 1 };
    saturated[0].1.metrics.saturation_fraction = vec![0.9995, 0.9995];
    assert_eq!(verdict(p, &saturated), Verdict::Fails);
    let mut stopped = fine;
    stopped[0].1.status = Status::Barrier { t: 0.1958, joint: 1 };
    assert_eq!(verdict(p, &stopped), Verdict::Undecided);
}

#[test]
fn estimates_fail_when_they_run_away() {
    let p = Predicate::EstimateBounded { bound: 100.0 };
    let fine = each(&LAWS, |_, _| ran(good()));
    assert_eq!(verdict(p, &fine), Verdict::Holds);
    let mut away = fine.clone();
    away[1].1.status = Status::StepBudget { t: 118.8 };
    away[1].1.metrics.theta_hat_peak = Some(1.1e4);
    assert_eq!(verdict(p, &away), Verdict::Fails);
    let mut nan = fine;
    nan[1].1.metrics.theta_hat_peak = Some(f64::NAN);
    assert_eq!(verdict(p, &nan), Verdict::Fails);
}

#[test]
fn nussbaum_fails_when_zeta_or_its_gain_runs_away() {
    let p = Predicate::NussbaumBounded {
        zeta: 100.0,
        n_zeta: 1e4,
    };
    let fine = each(&LAWS, |_, _| ran(good()));
    assert_eq!(verdict(p, &fine), Verdict::Holds);
    let mut zeta = fine.clone();
    zeta[0].1.metrics.zeta_final = Some(2.8e7);
    assert_eq!(verdict(p, &zeta), Verdict::Fails);
    let mut gain = fine;
    gain[3].1.metrics.n_zeta_peak = Some(7.9e14);
    assert_eq!(verdict(p, &gain), Verdict::Fails);
}

#[test]
fn same_accuracy_fails_on_a_30_percent_gap_and_skips_seeds_that_stopped() {
    let p = Predicate::SameAccuracy { iae: 0.1, miac: 0.01 };
    let fine = each(&LAWS, |_, _| ran(good()));
    let j = p.judge(&runs(&fine));
    assert_eq!(j.verdict, Verdict::Holds);
    assert_eq!(
        j.evidence
            .iter()
            .find(|e| e.name == "seeds compared")
            .map(|e| e.value),
        Some(2.0)
    );
    let apart = each(&LAWS, |s, _| {
        let mut m = good();
        if s == Scheme::Indirect {
            m.iae[0] *= 1.3;
        }
        ran(m)
    });
    assert_eq!(verdict(p, &apart), Verdict::Fails);
    let mut one_stopped = apart;
    one_stopped[2].1.status = Status::StepBudget { t: 5.77 };
    one_stopped[3].1.status = Status::StepBudget { t: 8.78 };
    assert_eq!(verdict(p, &one_stopped), Verdict::Undecided);
}

#[test]
fn smc_comparison_fails_when_smc_tracks_better() {
    let p = Predicate::SmcFastCoarseChattering { chattering: 10.0 };
    let as_claimed = each(&[Scheme::Smc, Scheme::Direct, Scheme::Indirect], |s, _| {
        let mut m = good();
        if s == Scheme::Smc {
            m.settling_time = vec![Some(0.13), Some(0.1)];
            m.iae = vec![5.0, 2.0];
            m.chattering = vec![2e4, 8e4];
        }
        ran(m)
    });
    assert_eq!(verdict(p, &as_claimed), Verdict::Holds);
    let mut accurate = as_claimed.clone();
    for (s, o) in &mut accurate {
        if *s == Scheme::Smc {
            o.metrics.iae = vec![0.016, 0.006];
        }
    }
    assert_eq!(verdict(p, &accurate), Verdict::Fails);
    let mut smooth = as_claimed;
    for (s, o) in &mut smooth {
        if *s == Scheme::Smc {
            o.metrics.chattering = vec![26.2, 24.8];
        }
    }
    assert_eq!(verdict(p, &smooth), Verdict::Fails);
}

#[test]
fn fig_6_fails_when_the_unconstrained_laws_keep_the_bound_or_the_laws_stop() {
    let schemes = [Scheme::Direct, Scheme::Indirect, Scheme::Damwooc, Scheme::Iamwooc];
    let as_claimed = each(&schemes, |s, _| {
        let mut m = good();
        if !s.constrained() {
            m.constraint_held = false;
            m.margin = vec![-0.011, -0.014];
        }
        ran(m)
    });
    assert_eq!(
        verdict(Predicate::UnconstrainedBreaks, &as_claimed),
        Verdict::Holds
    );
    let kept = each(&schemes, |_, _| ran(good()));
    assert_eq!(verdict(Predicate::UnconstrainedBreaks, &kept), Verdict::Fails);
    let mut stopped = as_claimed;
    stopped[0].1.status = Status::Barrier { t: 0.054, joint: 1 };
    assert_eq!(verdict(Predicate::UnconstrainedBreaks, &stopped), Verdict::Fails);
}
