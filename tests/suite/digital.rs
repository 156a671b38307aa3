//! Sampled-data control (`digital`): the zero-order hold, the computation delay,
//! the DAC's grid, controller states that change only at samples, the approach to
//! continuous time as T_s → 0, and the errors for values a digital run cannot take.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::{simulate, Run, Scenario, ScenarioError, Scheme, Status};

/// kappa-c with the digital fields of `digital` (a JSON object's body) and the
/// horizon `t_f`.
fn scenario(digital: &str, t_f: f64) -> Scenario {
    let mut tree: serde_json::Value =
        serde_json::from_str(include_str!("../../scenarios/kappa-c.json")).unwrap();
    tree["digital"] = serde_json::from_str(&format!("{{{digital}}}")).unwrap();
    tree["sim"]["t_f"] = t_f.into();
    Scenario::from_json(&tree.to_string()).unwrap()
}

fn run(s: &Scenario, scheme: Scheme) -> Run {
    simulate(s, scheme).unwrap()
}

/// Rows k whose time lies strictly inside a sample of period `ts` (not on its start).
fn inside_samples(run: &Run, ts: f64) -> Vec<usize> {
    let t = &run.trace.t;
    (1..t.len())
        .filter(|&k| {
            let phase = t[k] / ts;
            (phase - phase.round()).abs() > 1e-6
        })
        .collect()
}

#[test]
fn the_torque_and_the_controller_states_are_held_between_samples() {
    // A 4-ms sample, the plant and the output at 1 ms: four rows per sample.
    let mut s = scenario(r#""ts": 0.004"#, 2.0);
    s.sim.out_dt = 0.001;
    for scheme in [Scheme::Smc, Scheme::Direct] {
        let r = run(&s, scheme);
        let inside = inside_samples(&r, 0.004);
        assert!(
            inside.len() > 10,
            "{scheme}: {} rows inside samples",
            inside.len()
        );
        for &k in &inside {
            for i in 0..2 {
                assert_eq!(
                    r.trace.tau[i][k],
                    r.trace.tau[i][k - 1],
                    "{scheme}: τ{} held at t = {}",
                    i + 1,
                    r.trace.t[k]
                );
                assert_eq!(r.trace.tau_c[i][k], r.trace.tau_c[i][k - 1]);
            }
            assert_eq!(
                r.trace.theta_hat[k],
                r.trace.theta_hat[k - 1],
                "{scheme}: estimate held"
            );
            if scheme.has_nussbaum() {
                assert_eq!(r.trace.zeta[k], r.trace.zeta[k - 1], "ζ held");
            }
        }
        // …and they do change at the samples.
        let changes = (1..r.trace.len())
            .filter(|&k| r.trace.tau[0][k] != r.trace.tau[0][k - 1])
            .count();
        assert!(changes > 5, "{scheme}: the torque changes at samples ({changes})");
    }
}

#[test]
fn a_one_sample_delay_applies_each_command_one_sample_later() {
    // Output at the sampling period: one row per sample.
    let mut s = scenario(r#""ts": 0.001, "delay": 1"#, 1.0);
    s.sim.out_dt = 0.001;
    let r = run(&s, Scheme::Smc);
    assert!(r.trace.len() > 500);
    for i in 0..2 {
        assert_eq!(
            r.trace.tau[i][0], 0.0,
            "nothing is applied before the first command"
        );
        for k in 1..r.trace.len() {
            let tau_c = nalgebra::Vector2::new(r.trace.tau_c[0][k - 1], r.trace.tau_c[1][k - 1]);
            assert_eq!(
                r.trace.tau[i][k],
                s.actuator.apply(&tau_c)[i],
                "τ{} at row {k}",
                i + 1
            );
        }
    }
}

#[test]
fn the_dac_puts_every_torque_on_its_grid() {
    let s = scenario(r#""ts": 0.001, "tau_bits": 6"#, 2.0);
    let r = run(&s, Scheme::Smc);
    for i in 0..2 {
        let step = s.actuator.tau_m[i] / 32.0;
        let mut levels: Vec<i64> = Vec::new();
        for &tau in &r.trace.tau[i] {
            let n = tau / step;
            assert!(
                (n - n.round()).abs() < 1e-9,
                "τ{} = {tau} is on the grid of {step}",
                i + 1
            );
            levels.push(n.round() as i64);
        }
        levels.sort();
        levels.dedup();
        assert!(levels.len() > 3, "several levels used: {levels:?}");
    }
}

#[test]
fn a_coarse_encoder_and_a_differenced_rate_change_the_run_and_stay_finite() {
    let exact = run(&scenario(r#""ts": 0.0001"#, 2.0), Scheme::Smc);
    let coarse = run(
        &scenario(r#""ts": 0.0001, "q_counts": 4096, "dq": "difference""#, 2.0),
        Scheme::Smc,
    );
    assert_eq!(coarse.status, Status::Ok);
    assert_ne!(exact.trace.tau, coarse.trace.tau);
    assert!(coarse.trace.tau.iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn digital_off_is_the_continuous_time_run_bit_for_bit() {
    let plain = Scenario::from_json(include_str!("../../scenarios/kappa-c.json")).unwrap();
    let mut s = plain.clone();
    s.sim.t_f = 2.0;
    let explicit = scenario(
        r#""ts": 0, "delay": 0, "q_counts": 0, "dq": "exact", "tau_bits": 0"#,
        2.0,
    );
    for scheme in Scheme::ALL {
        assert_eq!(run(&s, scheme), run(&explicit, scheme), "{scheme}");
    }
}

#[test]
fn both_run_loops_name_the_plant_of_their_scenario() {
    // The vessel, off the paper, with three degrees of freedom: a run loop that
    // named the arm, or the paper, would be caught on either field.
    let mut vessel = Scenario::from_json(include_str!("../../scenarios/vessel-figure-eight.json")).unwrap();
    vessel.sim.t_f = 0.2;
    let mut sampled = vessel.clone();
    sampled.digital.ts = 0.01;
    for s in [&vessel, &sampled] {
        let r = run(s, Scheme::Smc);
        assert_eq!(r.plant, "vessel");
        assert_eq!(r.dofs, s.plant.dof_names());
        assert_eq!(r.dofs.len(), 3);
        assert!(!r.in_the_paper);
        assert_eq!(r.trace.q.len(), 3);
    }
    let arm = scenario(r#""ts": 0.01"#, 0.2);
    let r = run(&arm, Scheme::Smc);
    assert_eq!((r.plant, r.in_the_paper, r.dofs.len()), ("two_link_arm", true, 2));
}

/// At T_s = 1e-5 s every scheme's IAE on kappa-c is within 1 % of continuous time.
fn approaches_continuous_time(scheme: Scheme) {
    let continuous = run(
        &Scenario::from_json(include_str!("../../scenarios/kappa-c.json")).unwrap(),
        scheme,
    );
    let digital = run(&scenario(r#""ts": 1e-5"#, 40.0), scheme);
    assert_eq!(digital.status, Status::Ok, "{scheme}");
    for i in 0..2 {
        let (a, b) = (digital.metrics.iae[i], continuous.metrics.iae[i]);
        assert!(
            (a - b).abs() <= 0.01 * b,
            "{scheme}: IAE e1,{} {a} against {b} in continuous time",
            i + 1
        );
    }
}

#[test]
fn the_direct_law_approaches_continuous_time_as_the_sample_shrinks() {
    approaches_continuous_time(Scheme::Direct);
}

#[test]
fn the_indirect_law_approaches_continuous_time_as_the_sample_shrinks() {
    approaches_continuous_time(Scheme::Indirect);
}

#[test]
fn the_sliding_mode_law_approaches_continuous_time_as_the_sample_shrinks() {
    approaches_continuous_time(Scheme::Smc);
}

#[test]
fn the_unconstrained_laws_approach_continuous_time_as_the_sample_shrinks() {
    approaches_continuous_time(Scheme::Damwooc);
    approaches_continuous_time(Scheme::Iamwooc);
}

#[test]
fn values_a_digital_run_cannot_take_are_named_errors() {
    let base: serde_json::Value = serde_json::from_str(include_str!("../../scenarios/kappa-c.json")).unwrap();
    let refused = |digital: &str| -> ScenarioError {
        let mut tree = base.clone();
        tree["digital"] = serde_json::from_str(&format!("{{{digital}}}")).unwrap();
        Scenario::from_json(&tree.to_string()).unwrap_err()
    };
    let field = |e: &ScenarioError| match e {
        ScenarioError::Invalid { field, .. } | ScenarioError::Parse { field, .. } => field.clone(),
    };
    for (digital, named, says) in [
        (r#""ts": -0.001"#, "digital.ts", "≥ 0"),
        (r#""ts": 0.0015"#, "digital.ts", "whole multiple of sim.dt"),
        (r#""ts": 2"#, "digital.ts", "≤ 1"),
        (r#""ts": 0.001, "delay": 2"#, "digital.delay", "≤ 1"),
        (r#""ts": 0.001, "tau_bits": 40"#, "digital.tau_bits", "≤ 32"),
        (r#""delay": 1"#, "digital.delay", "needs a sampling period"),
        (r#""tau_bits": 8"#, "digital.tau_bits", "needs a sampling period"),
        (r#""ts": 0.001, "dq": "tacho""#, "digital.dq", "unknown variant"),
        (
            r#""ts": 1e-8"#,
            "digital.ts",
            "plant steps is more than the limit",
        ),
    ] {
        let e = refused(digital);
        assert_eq!(field(&e), named, "{digital}: {e}");
        assert!(e.to_string().contains(says), "{digital}: {e}");
    }
}
