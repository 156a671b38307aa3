//! `els lesson check`: each lesson file read and checked against the catalog, then
//! every step's set-up run as the page would show it (its preset with its fields,
//! what it leaves out carried over from the steps before, the student having
//! changed nothing), with what the student will face: how each run ended, the
//! number questions' answers, and whether each check passes as set up.

use std::path::PathBuf;

use els_playground::lesson::{scheme_words, Lesson, Observed, Outcome, Question, Scene, Tolerance, Verdict};
use els_playground::text::{brief, capitalised, with_unit};

use crate::cli::{LessonArgs, LessonCommand};
use crate::files::{about, read, say};
use crate::run::run_all;

/// `els lesson`.
pub fn lesson(args: &LessonArgs) -> Result<(), String> {
    match &args.command {
        LessonCommand::Check { files } => check_files(files),
    }
}

/// Every file checked, the valid ones reported; an error names each invalid one.
fn check_files(files: &[PathBuf]) -> Result<(), String> {
    let mut refused = Vec::new();
    for path in files {
        match read(path).and_then(|text| report(&text).map_err(|e| about(path, e))) {
            Ok(text) => say(&format!("{}: {text}", path.display()))?,
            Err(e) => refused.push(e),
        }
    }
    if refused.is_empty() {
        Ok(())
    } else {
        Err(refused.join("\nerror: "))
    }
}

/// The runs of a scene: its scenario's, one outcome per scheme, in its order.
fn run(scene: &Scene) -> Result<Vec<Outcome>, String> {
    Ok(run_all(&scene.scenario, &scene.schemes)?
        .iter()
        .map(Outcome::of)
        .collect())
}

/// What `text`'s lesson shows at each step, or why it is refused.
fn report(text: &str) -> Result<String, String> {
    let lesson = Lesson::from_json(text).map_err(|e| e.to_string())?;
    let n = lesson.steps.len();
    let mut out = format!("\"{}\", {n} step(s), valid\n", lesson.title);
    let mut runs: Option<(usize, Vec<Outcome>)> = None;
    for (i, step) in lesson.steps.iter().enumerate() {
        let scene = &step.scene;
        out += &format!("step {} of {n}: {}\n", i + 1, step.title);
        if step.sets_up {
            out += &format!("  set-up: {}\n", describe(scene));
            runs = Some((i, run(scene).map_err(|e| format!("step {}, setup: {e}", i + 1))?));
        } else {
            let from = runs.as_ref().map_or(0, |(j, _)| *j);
            out += &format!(
                "  no set-up: the page stays as the student left step {i}; as step {} set it up:\n",
                from + 1
            );
        }
        let Some((_, outcomes)) = &runs else {
            return Err(format!("step {}: no set-up before it", i + 1));
        };
        let observed: Vec<Observed> = scene
            .schemes
            .iter()
            .zip(outcomes)
            .map(|(&scheme, outcome)| Observed {
                scheme,
                seed: scene.scenario.disturbance.seed,
                t_f: scene.scenario.sim.t_f,
                outcome,
            })
            .collect();
        let dofs = scene.scenario.plant.dof_names();
        let ended: Vec<String> = observed
            .iter()
            .map(|r| {
                format!(
                    "{} {}",
                    scheme_words(r.scheme),
                    r.outcome.status.plain(dofs, r.outcome.t_end)
                )
            })
            .collect();
        out += &format!("  runs: {}\n", capitalised(&ended.join("; ")));
        match &step.question {
            Some(Question::Choice { options, answer, .. }) => {
                out += &format!(
                    "  question (choice): the answer is {answer}, \"{}\"\n",
                    options[*answer]
                );
            }
            Some(q @ Question::Number { tolerance, unit, .. }) => {
                let expected = q
                    .expected(&scene.scenario, &observed)
                    .unwrap_or_else(|| Err("a number question reads a run".into()))
                    .map_err(|why| {
                        format!(
                            "step {}, question: as set up, {why} The question has no answer",
                            i + 1
                        )
                    })?;
                let room = match *tolerance {
                    Tolerance::Relative(r) => r * expected.abs(),
                    Tolerance::Absolute(a) => a,
                };
                out += &format!(
                    "  question (number): the run shows {}; answers from {} to {} are right\n",
                    with_unit(expected, unit),
                    brief(expected - room),
                    with_unit(expected + room, unit)
                );
            }
            None => {}
        }
        if let Some(check) = &step.check {
            let result = check.judge(&scene.scenario, &observed);
            let state = match result.verdict {
                Verdict::Holds => "passes as set up",
                Verdict::Fails => "fails as set up: the student has to change something",
                Verdict::Undecided => {
                    return Err(format!("step {}, check: as set up, {}", i + 1, result.words));
                }
            };
            out += &format!("  check \"{}\": {state}: {}\n", check.goal, result.words);
        }
    }
    Ok(out)
}

/// A scene in a line: "preset paper-printed; fields …; schemes …; charts …; window …".
fn describe(scene: &Scene) -> String {
    let mut parts = vec![format!("preset {}", scene.preset)];
    if !scene.fields.is_empty() {
        let fields: Vec<String> = scene.fields.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        parts.push(format!("fields {}", fields.join(", ")));
    }
    parts.push(format!(
        "schemes {}",
        scene
            .schemes
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    if let Some(charts) = &scene.charts {
        parts.push(format!("charts {}", charts.join(", ")));
    }
    if let Some(window) = &scene.window {
        parts.push(format!("window {window} s"));
    }
    if !scene.locked.is_empty() {
        parts.push(format!("locked {}", scene.locked.join(", ")));
    }
    parts.join("; ")
}
