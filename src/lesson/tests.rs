use super::*;
use crate::sim::{Metrics, Status};

/// A lesson of one step on `preset` running `schemes`, with `rest` (the step's
/// question or check) added to the step.
fn one_step(preset: &str, schemes: &str, rest: &str) -> String {
    format!(
        r#"{{ "title": "T", "steps": [ {{ "title": "S", "text": "Words.",
            "setup": {{ "preset": "{preset}", "schemes": [{schemes}] }} {rest} }} ] }}"#
    )
}

fn refused(text: &str) -> String {
    Lesson::from_json(text).unwrap_err().to_string()
}

/// An outcome of a run of the arm: `status`, ended at `t_end`, IAE `iae`.
fn outcome(status: Status, t_end: f64, iae: [f64; 2]) -> Outcome {
    Outcome {
        status,
        t_end,
        metrics: Metrics {
            iae: iae.to_vec(),
            miac: vec![6.0, 0.9],
            max_abs_e: vec![0.2, 0.1],
            max_abs_q: vec![1.07, 1.14],
            margin: vec![0.15, 0.08],
            settling_time: vec![None, Some(20.8)],
            chattering: vec![18.3, 24.8],
            saturation_fraction: vec![0.0, 0.0],
            constraint_held: true,
            theta_hat_final: Some(1.36),
            theta_hat_peak: Some(1.54),
            weight_norm_final: None,
            weight_norm_peak: None,
            zeta_final: Some(3.28),
            n_zeta_peak: Some(10.6),
        },
    }
}

fn observed(scheme: Scheme, outcome: &Outcome) -> Observed<'_> {
    Observed {
        scheme,
        seed: 1,
        t_f: 40.0,
        outcome,
    }
}

#[test]
fn a_lesson_reads_its_steps_and_carries_the_set_up_over() {
    let lesson = Lesson::from_json(
        r#"{ "title": "T", "summary": "S", "steps": [
            { "title": "one", "text": "a", "setup": { "preset": "paper-printed", "fields": { "direct.k": 20, "task.q0": [0.1, 1.1] },
              "schemes": ["smc", "direct"], "charts": ["error1", "status"], "window": "0,0.25", "locked": ["task.kappa_c"] } },
            { "title": "two", "text": "b" },
            { "title": "three", "text": "c", "setup": { "fields": { "sim.t_f": "1" } } },
            { "title": "four", "text": "d", "setup": { "preset": "kappa-c" } } ] }"#,
    )
    .unwrap();
    let scenes: Vec<&Scene> = lesson.steps.iter().map(|s| &s.scene).collect();
    assert_eq!(scenes[0].fields["direct.k"], "20");
    assert_eq!(scenes[0].fields["task.q0"], "0.1,1.1");
    assert_eq!(scenes[0].scenario.direct.k, 20.0);
    assert_eq!(
        scenes[0].schemes,
        [Scheme::Direct, Scheme::Smc],
        "the page's order"
    );
    assert!(!lesson.steps[1].sets_up && lesson.steps[2].sets_up);
    assert_eq!(scenes[1].fields, scenes[0].fields);
    assert_eq!(scenes[2].fields.len(), 3, "fields laid over the step before's");
    assert_eq!(scenes[2].scenario.sim.t_f, 1.0);
    assert_eq!(scenes[2].window.as_deref(), Some("0,0.25"));
    assert_eq!(scenes[3].preset, "kappa-c");
    assert!(scenes[3].fields.is_empty(), "a preset starts afresh");
    assert_eq!(scenes[3].locked, ["task.kappa_c"], "the rest carries over");
    assert_eq!(scenes[3].scenario.task.kappa_d, [0.0, 0.0]);
}

#[test]
fn a_lesson_is_refused_with_the_step_the_key_and_what_is_allowed() {
    let e = refused(&one_step("paper-printed", r#""direct""#, r#", "setup2": {}"#));
    assert!(e.starts_with("step 1: unknown field `setup2`"), "{e}");
    let e = refused(
        r#"{ "title": "T", "steps": [ { "title": "S", "text": "a", "setup": { "preset": "kappa-c" } },
            { "title": "S", "text": "b", "setup": { "fields": { "direct.kk": "3" } } } ] }"#,
    );
    assert!(
        e.starts_with("step 2, setup.fields: `direct.kk` is not a field of the two-link arm (the paper's); fields are plant.m1,"),
        "{e}"
    );
    let e = refused(&one_step("kappa-cc", r#""direct""#, ""));
    assert!(
        e.starts_with("step 1, setup.preset: `kappa-cc` is not a preset; presets are kappa-c, paper-printed"),
        "{e}"
    );
    let e = refused(&one_step("kappa-c", r#""smcc""#, ""));
    assert!(
        e.starts_with("step 1, setup.schemes: `smcc` is not a scheme; schemes are direct,"),
        "{e}"
    );
    let e = refused(
        &one_step("kappa-c", r#""direct""#, "")
            .replace(r#""schemes""#, r#""fields": { "direct.k": "-1" }, "schemes""#),
    );
    assert_eq!(
        e,
        "step 1, setup.fields: `direct.k` = \"-1\": must be > 0 and ≤ 1000000"
    );
    let e = refused(
        &one_step("kappa-c", r#""direct""#, "")
            .replace(r#""schemes""#, r#""fields": { "task.q0": "0.1" }, "schemes""#),
    );
    assert!(
        e.contains("needs 2 values, one per degree of freedom (joint 1, joint 2)"),
        "{e}"
    );
    let e = refused(
        &one_step("kappa-c", r#""direct""#, "")
            .replace(r#""schemes""#, r#""charts": ["torque3"], "schemes""#),
    );
    assert!(e.starts_with("step 1, setup.charts: `torque3` is not a chart of the two-link arm (the paper's); charts are tracking1,"), "{e}");
    assert!(
        e.ends_with("sections are arm, metrics, status, rates, ensemble, map, claims"),
        "{e}"
    );
    let e = refused(
        &one_step("kappa-c", r#""direct""#, "").replace(r#""schemes""#, r#""window": "0.25", "schemes""#),
    );
    assert!(
        e.starts_with("step 1, setup.window: \"0.25\": a window is \"from,to\""),
        "{e}"
    );
    let check = r#", "check": { "goal": "g", "hint": "h", "all": [ { "scheme": "smc", "status": "ran" } ] }"#;
    let e = refused(&one_step("kappa-c", r#""direct""#, check));
    assert!(
        e.starts_with("step 1, check.all[0]: scheme `smc` is not run by this step's set-up (it runs direct)"),
        "{e}"
    );
    let check =
        r#", "check": { "goal": "g", "hint": "h", "all": [ { "scheme": "smcc", "status": "ran" } ] }"#;
    let e = refused(&one_step("kappa-c", r#""direct""#, check));
    assert!(
        e.starts_with("step 1, check.all[0]: `smcc` is not a scheme"),
        "{e}"
    );
    let choice = r#", "question": { "kind": "choice", "prompt": "p", "options": ["a", "b"], "answer": 2, "hint": "h", "explain": "e" }"#;
    let e = refused(&one_step("kappa-c", r#""direct""#, choice));
    assert_eq!(
        e,
        "step 1, question.answer: 2 is out of range: the options are numbered 0 to 1"
    );
    let number = r#", "question": { "kind": "number", "prompt": "p", "metric": { "scheme": "direct", "name": "iae" },
        "tolerance": { "relative": 0.05 }, "hint": "h", "explain": "e" }"#;
    let e = refused(&one_step("kappa-c", r#""direct""#, number));
    assert!(e.starts_with("step 1, question.metric: `iae` has a value per degree of freedom: say which with joint, 1 (joint 1), 2 (joint 2)"), "{e}");
    let e = refused(&one_step(
        "kappa-c",
        r#""smc""#,
        &number.replace("direct", "smc").replace("iae", "zeta_final"),
    ));
    assert!(
        e.starts_with("step 1, question.metric: smc has no `zeta_final`; its metrics are t_end, stop_t, iae"),
        "{e}"
    );
    let e = refused(&one_step(
        "kappa-c",
        r#""direct""#,
        &number.replace("iae", "stop_time"),
    ));
    assert!(
        e.starts_with("step 1, question.metric: `stop_time` is not a metric; metrics are t_end, stop_t,"),
        "{e}"
    );
    let field =
        r#", "check": { "goal": "g", "hint": "h", "all": [ { "field": "sim.integrator", "at_most": 1 } ] }"#;
    let e = refused(&one_step("kappa-c", r#""direct""#, field));
    assert_eq!(
        e,
        "step 1, check.all[0]: `sim.integrator` is not a number: a check compares numbers"
    );
    let e = refused(r#"{ "title": "T", "steps": [ { "title": "S", "text": "a" } ] }"#);
    assert!(
        e.starts_with("step 1: the first step needs a set-up that names a preset"),
        "{e}"
    );
}

#[test]
fn a_status_condition_tells_a_run_that_stopped_from_one_that_ran() {
    let lesson = Lesson::from_json(&one_step(
        "paper-printed",
        r#""direct", "smc""#,
        r#", "check": { "goal": "g", "hint": "h", "all": [ { "scheme": "direct", "status": "ran" } ] }"#,
    ))
    .unwrap();
    let step = &lesson.steps[0];
    let check = step.check.as_ref().unwrap();
    let scenario = &step.scene.scenario;
    let stopped = outcome(Status::Barrier { t: 0.1958, joint: 1 }, 0.1958, [0.02, 0.03]);
    let result = check.judge(scenario, &[observed(Scheme::Direct, &stopped)]);
    assert_eq!(result.verdict, Verdict::Fails);
    assert_eq!(
        result.words,
        "The direct law stopped at 0.196 s: joint 1 reached its error bound; the goal asks it to run the 40 s."
    );
    let ran = outcome(Status::Ok, 40.0, [2.95, 0.92]);
    let result = check.judge(scenario, &[observed(Scheme::Direct, &ran)]);
    assert_eq!(result.verdict, Verdict::Holds);
    assert_eq!(result.words, "The direct law ran the 40 s.");
    let result = check.judge(scenario, &[observed(Scheme::Smc, &ran)]);
    assert_eq!(result.verdict, Verdict::Undecided);
    assert_eq!(result.words, "The direct law has not run: tick it to run it.");
    let barrier = Atom::Status {
        scheme: Scheme::Direct,
        ran: false,
        reason: Some(StopReason::Barrier),
    };
    let diverged = outcome(Status::Diverged { t: 0.1 }, 0.1, [0.0, 0.0]);
    assert_eq!(
        barrier.judge(scenario, &[observed(Scheme::Direct, &stopped)]).0,
        Verdict::Holds
    );
    let (verdict, words) = barrier.judge(scenario, &[observed(Scheme::Direct, &diverged)]);
    assert_eq!(verdict, Verdict::Fails, "it stopped, but not at its bound");
    assert!(
        words.ends_with("the goal asks it to stop at its error bound."),
        "{words}"
    );
    assert_eq!(
        barrier.judge(scenario, &[observed(Scheme::Direct, &ran)]).0,
        Verdict::Fails
    );
}

#[test]
fn metric_and_field_conditions_compare_with_their_bounds() {
    let lesson = Lesson::from_json(&one_step(
        "kappa-c",
        r#""direct""#,
        r#", "check": { "goal": "g", "hint": "h", "all": [
            { "scheme": "direct", "metric": "iae", "joint": 1, "at_least": 2.9, "at_most": 3.0 },
            { "field": "direct.k", "at_most": 20 } ] }"#,
    ))
    .unwrap();
    let step = &lesson.steps[0];
    let check = step.check.as_ref().unwrap();
    let mut scenario = step.scene.scenario.clone();
    let inside = outcome(Status::Ok, 40.0, [2.95, 0.92]);
    let result = check.judge(&scenario, &[observed(Scheme::Direct, &inside)]);
    assert_eq!(result.verdict, Verdict::Holds, "{}", result.words);
    assert_eq!(
        result.results,
        [
            "The direct law's IAE (integrated absolute error) of joint 1 is 2.95 rad·s, between 2.9 and 3 rad·s as the goal asks.",
            "k is 16: k ≤ 20, as the goal asks."
        ]
    );
    let above = outcome(Status::Ok, 40.0, [3.01, 0.92]);
    let result = check.judge(&scenario, &[observed(Scheme::Direct, &above)]);
    assert_eq!(result.verdict, Verdict::Fails);
    assert_eq!(
        result.words,
        "The direct law's IAE (integrated absolute error) of joint 1 is 3.01 rad·s; the goal asks between 2.9 and 3 rad·s."
    );
    scenario.direct.k = 24.0;
    let result = check.judge(&scenario, &[observed(Scheme::Direct, &inside)]);
    assert_eq!(result.verdict, Verdict::Fails);
    assert_eq!(result.words, "k is 24; the goal asks k ≤ 20.");
    let every = Atom::Field {
        path: "task.kappa_c",
        joint: None,
        bounds: Bounds {
            at_least: Some(1.22),
            at_most: None,
        },
    };
    scenario.task.kappa_c = vec![1.22, 1.0];
    let (verdict, words) = every.judge(&scenario, &[]);
    assert_eq!(verdict, Verdict::Fails, "one joint is below");
    assert_eq!(
        words,
        "κ_c is 1.22, 1; the goal asks κ_c ≥ 1.22 for every degree of freedom."
    );
    let first = Atom::Field {
        path: "task.kappa_c",
        joint: Some(1),
        bounds: Bounds {
            at_least: Some(1.22),
            at_most: None,
        },
    };
    assert_eq!(first.judge(&scenario, &[]).0, Verdict::Holds);
}

#[test]
fn a_number_question_is_right_within_its_tolerance_of_the_run() {
    let lesson = Lesson::from_json(&one_step(
        "paper-printed",
        r#""direct""#,
        r#", "question": { "kind": "number", "prompt": "When?", "metric": { "scheme": "direct", "name": "stop_t" },
            "tolerance": { "relative": 0.05 }, "hint": "h", "explain": "e" }"#,
    ))
    .unwrap();
    let step = &lesson.steps[0];
    let question = step.question.as_ref().unwrap();
    let scenario = &step.scene.scenario;
    let stopped = outcome(Status::Barrier { t: 0.2, joint: 1 }, 0.2, [0.02, 0.03]);
    let runs = [observed(Scheme::Direct, &stopped)];
    let grade = |answer: &str| question.grade(answer, scenario, &runs);
    assert_eq!(grade("0.2").verdict, Verdict::Holds);
    assert_eq!(grade("0.2").words, "Right: the run shows 0.2 s.");
    assert_eq!(grade("0.209 s").verdict, Verdict::Holds, "the unit may follow");
    assert_eq!(grade("0.211").verdict, Verdict::Fails, "5.5 % off");
    assert_eq!(grade("0.189").verdict, Verdict::Fails);
    assert_eq!(
        grade("0.211").words,
        "Not quite: 0.211 s is not within 5 % of what the run shows."
    );
    assert_eq!(grade("soon").verdict, Verdict::Undecided);
    assert_eq!(grade("soon").words, "“soon” is not a number: type a number in s.");
    let ran = outcome(Status::Ok, 40.0, [2.95, 0.92]);
    let g = question.grade("0.2", scenario, &[observed(Scheme::Direct, &ran)]);
    assert_eq!(g.verdict, Verdict::Undecided);
    assert_eq!(
        g.words,
        "The direct law's stop time has no value: it did not stop, so it has no stop time."
    );
    let choice = Question::Choice {
        prompt: "p".into(),
        options: vec!["a".into(), "b".into()],
        answer: 1,
        hint: "h".into(),
        explain: "e".into(),
    };
    assert_eq!(choice.grade("1", scenario, &[]).verdict, Verdict::Holds);
    assert_eq!(choice.grade("0", scenario, &[]).verdict, Verdict::Fails);
    assert_eq!(choice.grade("2", scenario, &[]).verdict, Verdict::Undecided);
}
