//! The paper's claims (Section IV) asserted on our own runs. Where our runs
//! disagree with the paper, the test asserts what we observe and says so; the
//! study (docs/reproduction.md) reports the numbers.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::{simulate, Run, Scenario, Scheme, Status};

fn preset(name: &str) -> Scenario {
    let text = match name {
        "paper-printed" => include_str!("../../scenarios/paper-printed.json"),
        "kappa-c" => include_str!("../../scenarios/kappa-c.json"),
        "gentle-start" => include_str!("../../scenarios/gentle-start.json"),
        _ => unreachable!(),
    };
    Scenario::from_json(text).unwrap()
}

fn run(s: &Scenario, scheme: Scheme) -> Run {
    simulate(s, scheme).unwrap()
}

fn finite(run: &Run) -> bool {
    run.trace
        .columns()
        .iter()
        .all(|(_, c)| c.iter().all(|v| v.is_finite()))
}

#[test]
fn kappa_c_all_five_run_keep_the_output_constraint_and_stay_bounded() {
    let s = preset("kappa-c");
    let runs: Vec<Run> = Scheme::ALL.iter().map(|&k| run(&s, k)).collect();
    for r in &runs {
        assert_eq!(r.status, Status::Ok, "{}", r.scheme);
        assert!(finite(r), "{}", r.scheme);
        assert!((r.t_end() - 40.0).abs() < 1e-9);
        assert!(r.metrics.constraint_held, "{} keeps |q_i| < κ_c,i", r.scheme);
        for i in 0..2 {
            assert!(r.metrics.max_abs_q[i] < s.task.kappa_c[i]);
        }
        if r.scheme.has_nussbaum() {
            // Θ̂ and ζ stay bounded over the 40 s, and ζ has not yet reached 3π/2,
            // where N(ζ) = ζ² cos ζ changes sign again.
            let m = &r.metrics;
            assert!(
                m.theta_hat_peak.unwrap() < 5.0,
                "{}: Θ̂ peak {:?}",
                r.scheme,
                m.theta_hat_peak
            );
            let zeta = m.zeta_final.unwrap();
            assert!(
                zeta > std::f64::consts::FRAC_PI_2 && zeta < 1.5 * std::f64::consts::PI,
                "{}: ζ = {zeta}",
                r.scheme
            );
            assert!(m.n_zeta_peak.unwrap() < 20.0);
        }
    }
    let by = |k: Scheme| runs.iter().find(|r| r.scheme == k).unwrap();
    // The paper: SMC chatters severely. Ours: in continuous time its sliding
    // solution's torque changes within a factor of two as fast as every
    // neuroadaptive scheme's (the noise's share, on both joints); the chattering is
    // the sampled controller's, over a hundred times more at 1 kHz.
    let smc = &by(Scheme::Smc).metrics.chattering;
    for k in [Scheme::Direct, Scheme::Indirect, Scheme::Damwooc, Scheme::Iamwooc] {
        for (i, (c, other)) in smc.iter().zip(&by(k).metrics.chattering).enumerate() {
            let ratio = c / other;
            assert!((0.5..2.0).contains(&ratio), "{k} joint {i}: {ratio}");
        }
    }
    let mut sampled = s.clone();
    sampled.digital.ts = 1e-3;
    let sampled = run(&sampled, Scheme::Smc);
    for (i, (c, continuous)) in sampled.metrics.chattering.iter().zip(smc).enumerate() {
        assert!(*c > 100.0 * continuous, "joint {i}");
    }
    // The paper: SMC's tracking accuracy is poorer than the proposed schemes'.
    // Ours disagrees: with these gains SMC's IAE is over 50 times smaller.
    for k in [Scheme::Direct, Scheme::Indirect] {
        assert!(
            by(Scheme::Smc).metrics.iae[0] * 50.0 < by(k).metrics.iae[0],
            "{k}"
        );
    }
    // The paper: direct and indirect reach basically the same accuracy (Table 1).
    // Ours agrees within 30 % on IAE and 1 % on MIAC.
    let (d, i) = (by(Scheme::Direct), by(Scheme::Indirect));
    for j in 0..2 {
        assert!(
            (d.metrics.iae[j] / i.metrics.iae[j] - 1.0).abs() < 0.3,
            "IAE joint {j}"
        );
        assert!(
            (d.metrics.miac[j] / i.metrics.miac[j] - 1.0).abs() < 0.01,
            "MIAC joint {j}"
        );
    }
    // The paper: DAMWOOC / IAMWOOC violate the output constraint (Fig. 6). Ours,
    // in this reading: they do not; they keep a wider margin than the constrained laws.
    for (u, c) in [
        (Scheme::Damwooc, Scheme::Direct),
        (Scheme::Iamwooc, Scheme::Indirect),
    ] {
        assert!(by(u).metrics.constraint_held);
        assert!(by(u).metrics.margin[0] > by(c).metrics.margin[0]);
    }
}

#[test]
fn paper_printed_direct_and_indirect_stop_at_the_barrier_and_keep_their_traces() {
    let s = preset("paper-printed");
    for scheme in [Scheme::Direct, Scheme::Indirect] {
        let r = run(&s, scheme);
        let Status::Barrier { t, joint } = r.status else {
            panic!("{scheme}: {:?}", r.status)
        };
        // Model spec §2: |e1,i| reaches κ_i between about 0.06 s and 0.21 s.
        assert!(t > 0.05 && t < 0.25, "{scheme} stopped at {t}");
        assert!(joint == 1 || joint == 2);
        // The trace runs up to the start of the discarded step and no further.
        assert!(
            (r.t_end() - t).abs() < 1e-12,
            "{scheme}: trace ends at {} for a stop at {t}",
            r.t_end()
        );
        assert!(r.trace.len() > (t / s.sim.out_dt) as usize);
        assert!(finite(&r));
        let kappa = s.task.kappa();
        for (e1, k) in r.trace.e1.iter().zip(kappa) {
            assert!(
                e1.iter().all(|e| e.abs() < k),
                "every recorded state is inside the bound"
            );
        }
        // Θ̂ and ζ ran away before the stop (spec §2: dΘ̂/dt ≈ 3.9e5 s⁻¹ at t = 0).
        assert!(r.metrics.theta_hat_final.unwrap() > 1e6);
        assert!(r.metrics.zeta_final.unwrap() > 1e3);
        // The saturated arm got ±τ_m nearly all the time.
        assert!(r.metrics.saturation_fraction[0] > 0.9);
        // Metrics are taken over [0, t_end].
        assert!(r.metrics.miac[0] <= s.actuator.tau_m[0] + 1e-9);
    }
    // Without the barrier, the unconstrained variants and SMC run the full 40 s.
    for scheme in [Scheme::Damwooc, Scheme::Iamwooc, Scheme::Smc] {
        let r = run(&s, scheme);
        assert_eq!(r.status, Status::Ok, "{scheme}");
        assert!(
            r.metrics.constraint_held,
            "{scheme}: in our runs the printed scenario's bound holds"
        );
    }
}

#[test]
fn paper_printed_initial_terms_are_as_the_spec_reports() {
    let s = Scenario {
        sim: els_playground::scenario::SimParams {
            t_f: 0.01,
            ..Default::default()
        },
        ..preset("paper-printed")
    };
    let r = run(&s, Scheme::Direct);
    let (chi1, chi2) = (r.trace.chi[0][0], r.trace.chi[1][0]);
    let (eta, varsigma) = (r.trace.eta[0], r.trace.varsigma[0]);
    let chi2sum = chi1 * chi1 + chi2 * chi2;
    // Model spec §2: χ(0) ≈ [6.99, 0.78], ς(0) ≈ 63, ζ̇ ≈ 790 s⁻¹, dΘ̂/dt ≈ 3.9e5 s⁻¹.
    assert!((chi1 - 6.99).abs() < 0.01 && (chi2 - 0.78).abs() < 0.01);
    assert!((varsigma - 63.0).abs() < 0.5);
    assert!((chi2sum * eta - 790.0).abs() < 5.0);
    assert!((s.direct.rho * chi2sum * varsigma * varsigma / 3.9e5 - 1.0).abs() < 0.02);
}

#[test]
fn the_initial_terms_the_study_quotes() {
    use els_playground::sim::initial_evaluation;
    let close = |a: f64, b: f64| (a - b).abs() < 5e-5;
    let printed = preset("paper-printed");
    // Without the barrier, χ(0) = e2(0) + δ e1(0) with e2(0) = -ω = -0.1571.
    for scheme in [Scheme::Damwooc, Scheme::Iamwooc] {
        let (s, _) = initial_evaluation(&printed, scheme).unwrap();
        assert!(close(s.e2[0][0], -0.05 * std::f64::consts::PI));
        assert!(
            close(s.chi[0][0], -0.0971) && close(s.chi[1][0], 0.03),
            "{:?}",
            s.chi
        );
    }
    // The gain the barrier puts on e1 at t = 0, ψ_i = δ_i / (κ_i² - e1,i²).
    let psi = |scenario: &Scenario| {
        let (s, _) = initial_evaluation(scenario, Scheme::Direct).unwrap();
        [0, 1].map(|i| (s.chi[i][0] - s.e2[i][0]) / s.e1[i][0])
    };
    let p = psi(&printed);
    assert!(close(p[0], 35.7143) && close(p[1], 7.8125), "{p:?}");
    let g = psi(&preset("gentle-start"));
    assert!(close(g[0], 6.5359) && close(g[1], 6.2794), "{g:?}");
    let k = psi(&preset("kappa-c"));
    assert!(close(k[0], 0.2071) && close(k[1], 0.2029), "{k:?}");
    // ζ̇(0) and dΘ̂/dt(0) of the printed direct law.
    let (_, dx) = initial_evaluation(&printed, Scheme::Direct).unwrap();
    assert!(
        (dx[4] - 790.583).abs() < 1e-3 && (dx[5] / 3.9029e5 - 1.0).abs() < 1e-4,
        "{dx:?}"
    );
}

#[test]
fn a_bound_tight_enough_for_the_unconstrained_variants_to_break() {
    // κ_c = 1.03 with the default κ_d = 1 (κ = 0.03) and a small initial error.
    let s = Scenario::from_json(r#"{"task": {"kappa_c": [1.03, 1.03], "q0": [0.005, 1.005]}}"#).unwrap();
    for scheme in [Scheme::Damwooc, Scheme::Iamwooc] {
        let r = run(&s, scheme);
        assert_eq!(r.status, Status::Ok);
        assert!(
            !r.metrics.constraint_held,
            "{scheme} leaves |q| < 1.03 (paper Fig. 6)"
        );
        assert!(r.metrics.margin.iter().any(|&m| m < 0.0));
    }
    // The constrained laws never leave the bound, but here they do not keep
    // running either: they stop at the barrier within a tenth of a second.
    for scheme in [Scheme::Direct, Scheme::Indirect] {
        let r = run(&s, scheme);
        assert!(
            matches!(r.status, Status::Barrier { t, .. } if t < 0.1),
            "{scheme}: {:?}",
            r.status
        );
        assert!(r.metrics.constraint_held);
    }
}

#[test]
fn gentle_start_direct_and_indirect_settle_fast() {
    let s = preset("gentle-start");
    for scheme in [Scheme::Direct, Scheme::Indirect] {
        let r = run(&s, scheme);
        assert_eq!(r.status, Status::Ok, "{scheme}");
        for i in 0..2 {
            let settle = r.metrics.settling_time[i].unwrap();
            // Model spec §2: they settle in about 0.12 s.
            assert!(
                settle > 0.05 && settle < 0.2,
                "{scheme} joint {i} settles at {settle}"
            );
        }
        assert!(r.metrics.constraint_held);
        assert!(r.metrics.theta_hat_peak.unwrap() < 10.0);
    }
}

#[test]
fn a_diverging_run_stops_with_its_time_and_keeps_a_finite_trace() {
    // With N(ζ) = exp(ζ²) cos(πζ/2) and too large a step, ζ runs away and exp(ζ²)
    // overflows: the state turns non-finite after a while.
    let s = Scenario::from_json(r#"{"nussbaum": {"function": "exp_cos"}, "sim": {"dt": 0.001, "t_f": 5}}"#)
        .unwrap();
    let r = run(&s, Scheme::Damwooc);
    let Status::Diverged { t } = r.status else {
        panic!("{:?}", r.status)
    };
    assert!(t > 0.05 && t < 1.0, "stopped at {t}");
    assert!((r.t_end() - t).abs() < 1e-12);
    assert!(r.trace.len() as f64 > t / s.sim.out_dt);
    assert!(finite(&r));
    assert!(r.metrics.iae.iter().chain(&r.metrics.miac).all(|v| v.is_finite()));
}

#[test]
fn ros2_matches_a_fine_rk4_run_with_a_tenth_of_the_work() {
    // kappa-c over 10 s: RK4 at 1e-5 (1 million steps) against the preset's ROS2.
    let mut fine = preset("kappa-c");
    fine.sim.t_f = 10.0;
    let fast = fine.clone();
    fine.sim.integrator = els_playground::scenario::Integrator::Rk4;
    fine.sim.dt = 1e-5;
    for scheme in [Scheme::Direct, Scheme::Indirect] {
        let (a, b) = (run(&fine, scheme), run(&fast, scheme));
        assert_eq!(b.stats.integrator, els_playground::scenario::Integrator::Ros2);
        for i in 0..2 {
            for (x, y) in [
                (a.metrics.iae[i], b.metrics.iae[i]),
                (a.metrics.miac[i], b.metrics.miac[i]),
            ] {
                assert!((x - y).abs() / x < 1e-3, "{scheme}: {x} vs {y}");
            }
        }
        assert!(
            b.stats.rhs_evals * 10 < a.stats.rhs_evals,
            "{} vs {}",
            b.stats.rhs_evals,
            a.stats.rhs_evals
        );
        // The trace holds the same output grid.
        assert_eq!(a.trace.t, b.trace.t);
    }
}

/// kappa-c over 2 s with noise off, integrated as `integrator` at step `dt`.
fn smc_short(integrator: els_playground::scenario::Integrator, dt: f64) -> Run {
    let mut s = preset("kappa-c");
    s.disturbance.v = vec![0.0; 2];
    s.sim.t_f = 2.0;
    s.sim.integrator = integrator;
    s.sim.dt = dt;
    run(&s, Scheme::Smc)
}

/// The largest relative difference over both joints of one metric.
fn gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_sliding_solution_converges_and_explicit_euler_approaches_it() {
    use els_playground::scenario::Integrator;
    // `auto` computes SMC as its sliding solution: two of its own resolutions agree
    // on IAE to 0.1 %, on MIAC to 0.5 %, and on the chattering index too (it no
    // longer grows as the step shrinks).
    let coarse = smc_short(Integrator::Auto, 1e-3);
    let fine = smc_short(Integrator::Auto, 2.5e-4);
    assert_eq!(coarse.stats.integrator, Integrator::Sliding);
    assert_eq!(coarse.stats.steps, 2000);
    for r in [&coarse, &fine] {
        assert_eq!(r.status, Status::Ok);
        assert!(finite(r));
    }
    let m = (&coarse.metrics, &fine.metrics);
    assert!(
        gap(&m.0.iae, &m.1.iae) < 1e-3,
        "IAE {:?} vs {:?}",
        m.0.iae,
        m.1.iae
    );
    assert!(
        gap(&m.0.miac, &m.1.miac) < 5e-3,
        "MIAC {:?} vs {:?}",
        m.0.miac,
        m.1.miac
    );
    assert!(
        gap(&m.0.chattering, &m.1.chattering) < 5e-3,
        "chattering {:?} vs {:?}",
        m.0.chattering,
        m.1.chattering
    );
    // Explicit Euler at 25, 12.5 and 6.25 µs approaches it: the IAE gap shrinks
    // and is within 0.1 % at the finest step.
    let gaps: Vec<f64> = [2.5e-5, 1.25e-5, 6.25e-6]
        .iter()
        .map(|&dt| gap(&smc_short(Integrator::Euler, dt).metrics.iae, &fine.metrics.iae))
        .collect();
    assert!(gaps[2] < 1e-3, "{gaps:?}");
    assert!(gaps[2] < gaps[0], "{gaps:?}");
}

#[test]
fn ros2_stops_early_on_paper_printed_too() {
    // As printed, the adaptation runs away within milliseconds; the error control
    // either shrinks the step until it gives up (below 1e-10 s) or the state
    // overflows; both are reported as diverged.
    let mut s = preset("paper-printed");
    s.sim.integrator = els_playground::scenario::Integrator::Ros2;
    s.sim.dt = 1e-3;
    let r = run(&s, Scheme::Direct);
    let t = match r.status {
        Status::Barrier { t, .. } | Status::Diverged { t } | Status::StepBudget { t } => t,
        Status::Ok => panic!("ran to the end"),
    };
    assert!(t < 0.5, "stopped at {t}");
    assert!(finite(&r));
    let kappa = s.task.kappa();
    for (e1, k) in r.trace.e1.iter().zip(kappa) {
        assert!(e1.iter().all(|e| e.abs() < k));
    }
}

/// `s` with every field of the top-level `group` moved to another valid value.
fn perturbed(s: &Scenario, group: &str) -> Scenario {
    use els_playground::scenario::FieldKind;
    let fields: Vec<els_playground::scenario::FieldSpec> = Scenario::default().fields().copied().collect();
    let mut tree: serde_json::Value = serde_json::from_str(&s.to_json()).unwrap();
    let mut changed = 0;
    for f in fields.iter().filter(|f| f.path.split('.').next() == Some(group)) {
        let key = f.path.split('.').nth(1).unwrap();
        let old = tree[group][key].clone();
        let candidates: Vec<serde_json::Value> = match f.kind {
            FieldKind::Choice(names) => names.iter().map(|n| serde_json::json!(n)).collect(),
            _ => {
                let v = old.as_f64().unwrap();
                [v * 1.25 + 0.05, v * 0.8, v + 0.01]
                    .map(|x| serde_json::json!(x))
                    .to_vec()
            }
        };
        for c in candidates.into_iter().filter(|c| *c != old) {
            let mut trial = tree.clone();
            trial[group][key] = c;
            if Scenario::from_json(&trial.to_string()).is_ok() {
                tree = trial;
                changed += 1;
                break;
            }
        }
    }
    assert!(changed > 0, "nothing in {group} changed");
    Scenario::from_json(&tree.to_string()).unwrap()
}

#[test]
fn a_run_reads_exactly_the_groups_its_scheme_lists() {
    // What the page's reuse of runs rests on: changing every field of a group that a
    // scheme does not list leaves its run as it was, bit for bit; changing one it
    // lists changes the run.
    let mut base = preset("kappa-c");
    base.sim.t_f = 0.3;
    for scheme in Scheme::ALL {
        let reference = run(&base, scheme).trace.to_csv();
        for group in ["nussbaum", "direct", "indirect", "smc"] {
            let same = run(&perturbed(&base, group), scheme).trace.to_csv() == reference;
            assert_eq!(same, !scheme.inputs().contains(&group), "{scheme}, {group}");
        }
    }
}

#[test]
fn a_torque_that_overflows_at_a_first_stage_stops_the_run_on_its_last_state() {
    // N(ζ) = exp(ζ²) cos(πζ/2) at ζ(0) = 26.6 is about -1.1e307; times η = 16 the
    // torque overflows while the state is finite. The run stops at once, diverged,
    // and its trace still holds that state, with the torque that stopped it.
    let s = Scenario::from_json(
        r#"{"task": {"kappa_d": [0, 0]}, "nussbaum": {"function": "exp_cos", "zeta0": 26.6}, "sim": {"t_f": 1}}"#,
    )
    .unwrap();
    let r = run(&s, Scheme::Damwooc);
    assert_eq!(r.status, Status::Diverged { t: 0.0 });
    assert_eq!(r.trace.len(), 1, "the state it stopped on is recorded");
    assert_eq!((r.trace.q[0][0], r.trace.q[1][0]), (0.2, 1.1));
    assert_eq!(r.trace.zeta[0], 26.6);
    assert!(r.trace.n_zeta[0].is_finite() && r.trace.tau_c[0][0].is_infinite());
    // The metrics take in samples with a finite torque only.
    assert!(r.metrics.iae.iter().chain(&r.metrics.miac).all(|v| v.is_finite()));
}

#[test]
fn an_exhausted_step_budget_is_its_own_stop_reason_and_ends_on_a_finite_state() {
    // ROS2 at a tolerance of 1e-12 cannot follow kappa-c's loop within 20,000
    // attempts per 1-ms segment: the state is finite, the budget is not.
    let mut s = preset("kappa-c");
    s.sim.t_f = 1.0;
    s.sim.rtol = 1e-12;
    s.sim.atol = 1e-12;
    let r = run(&s, Scheme::Direct);
    let Status::StepBudget { t } = r.status else {
        panic!("{:?}", r.status)
    };
    assert!(t > 0.0 && t < 0.01, "stopped at {t}");
    assert_eq!(r.status.name(), "step_budget");
    assert!(finite(&r));
    assert_eq!(r.t_end(), t, "the trace ends on the state the budget ran out at");
}

#[test]
fn a_streamed_run_is_the_unstreamed_run_and_its_chunks_make_up_its_trace() {
    use els_playground::sim::Trace;
    use els_playground::{simulate_watched, Watch};
    /// Collects every column of every chunk.
    struct Collect {
        every: usize,
        columns: std::collections::BTreeMap<String, Vec<f64>>,
        chunks: usize,
    }
    impl Watch for Collect {
        fn chunk(&mut self, trace: &Trace, from: usize) {
            self.chunks += 1;
            for (name, values) in trace.columns() {
                let new = values.get(from..).unwrap_or(&[]);
                self.columns.entry(name).or_default().extend_from_slice(new);
            }
        }
        fn chunk_points(&self) -> usize {
            self.every
        }
    }
    let mut kappa_c = preset("kappa-c");
    kappa_c.sim.t_f = 2.0;
    for (s, scheme) in [
        (&kappa_c, Scheme::Direct),
        (&kappa_c, Scheme::Smc),
        (&preset("paper-printed"), Scheme::Indirect),
    ] {
        let plain = run(s, scheme);
        let mut watch = Collect {
            every: 7,
            columns: Default::default(),
            chunks: 0,
        };
        let streamed = simulate_watched(s, scheme, &mut watch).unwrap();
        assert_eq!(streamed, plain, "{scheme}: the same run, bit for bit");
        assert!(
            watch.chunks > plain.trace.len() / 7,
            "{scheme}: {} chunks",
            watch.chunks
        );
        for (name, values) in plain.trace.columns() {
            assert_eq!(watch.columns[&name], values, "{scheme}: column {name}");
        }
    }
}
