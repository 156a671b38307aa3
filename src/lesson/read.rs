//! A lesson file read part by part, each part checked against the catalog, so that
//! an error names its step and key and lists what is allowed there.

use std::collections::BTreeMap;

use serde::de::DeserializeOwned;
use serde::Deserialize;
use serde_json::Value;

use super::{
    Atom, Bounds, Check, Lesson, LessonError, MetricDef, MetricRef, Question, Scene, Step, StopReason,
    Tolerance, SECTIONS,
};
use crate::catalog::{FieldKind, FieldSpec};
use crate::scenario::{presets, Scenario};
use crate::scheme::Scheme;
use crate::sim::signal::Signal;

/// The most steps a lesson may have.
pub const MAX_STEPS: usize = 50;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LessonFile {
    title: String,
    #[serde(default)]
    summary: String,
    steps: Vec<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepFile {
    title: String,
    text: String,
    setup: Option<Value>,
    question: Option<Value>,
    check: Option<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SetupFile {
    preset: Option<String>,
    #[serde(default)]
    fields: BTreeMap<String, Value>,
    schemes: Option<Vec<String>>,
    charts: Option<Vec<String>>,
    window: Option<String>,
    locked: Option<Vec<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChoiceFile {
    prompt: String,
    options: Vec<String>,
    answer: usize,
    hint: String,
    explain: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NumberFile {
    prompt: String,
    metric: MetricFile,
    tolerance: ToleranceFile,
    hint: String,
    explain: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MetricFile {
    scheme: String,
    name: String,
    joint: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ToleranceFile {
    relative: Option<f64>,
    absolute: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckFile {
    goal: String,
    all: Vec<Value>,
    hint: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AtomFile {
    scheme: Option<String>,
    status: Option<String>,
    reason: Option<String>,
    metric: Option<String>,
    field: Option<String>,
    joint: Option<usize>,
    at_least: Option<f64>,
    at_most: Option<f64>,
}

/// An error at `place`.
fn at(place: impl Into<String>, message: impl Into<String>) -> LessonError {
    LessonError {
        place: place.into(),
        message: message.into(),
    }
}

/// `value` read as a `T`, an error placed at `place`.
fn part<T: DeserializeOwned>(place: &str, value: Value) -> Result<T, LessonError> {
    serde_json::from_value(value).map_err(|e| at(place, e.to_string()))
}

/// A text that must say something.
fn said(place: &str, key: &str, text: String) -> Result<String, LessonError> {
    if text.trim().is_empty() {
        return Err(at(format!("{place}.{key}"), "is empty: write it for the student"));
    }
    Ok(text)
}

pub(super) fn lesson(text: &str) -> Result<Lesson, LessonError> {
    let tree: Value = serde_json::from_str(text).map_err(|e| at("lesson", e.to_string()))?;
    let file: LessonFile = part("lesson", tree)?;
    let title = said("lesson", "title", file.title)?;
    if file.steps.is_empty() || file.steps.len() > MAX_STEPS {
        return Err(at(
            "lesson.steps",
            format!("has {} steps: a lesson has 1 to {MAX_STEPS}", file.steps.len()),
        ));
    }
    let mut steps: Vec<Step> = Vec::new();
    for (i, value) in file.steps.into_iter().enumerate() {
        let place = format!("step {}", i + 1);
        let step: StepFile = part(&place, value)?;
        let (sets_up, scene) = match (step.setup, steps.last()) {
            (Some(setup), before) => (
                true,
                scene(
                    &place,
                    part(&format!("{place}, setup"), setup)?,
                    before.map(|s| &s.scene),
                )?,
            ),
            (None, Some(before)) => (false, before.scene.clone()),
            (None, None) => {
                return Err(at(
                    &place,
                    format!(
                        "the first step needs a set-up that names a preset; presets are {}",
                        presets::names()
                    ),
                ))
            }
        };
        let question = step.question.map(|q| question(&place, q, &scene)).transpose()?;
        let check = step.check.map(|c| check(&place, c, &scene)).transpose()?;
        steps.push(Step {
            title: said(&place, "title", step.title)?,
            text: said(&place, "text", step.text)?,
            sets_up,
            scene,
            question,
            check,
        });
    }
    Ok(Lesson {
        title,
        summary: file.summary,
        steps,
    })
}

/// The scene a set-up makes over the one `before` it.
fn scene(place: &str, setup: SetupFile, before: Option<&Scene>) -> Result<Scene, LessonError> {
    let here = |key: &str| format!("{place}, setup.{key}");
    let name = match (&setup.preset, before) {
        (Some(name), _) => name.as_str(),
        (None, Some(before)) => before.preset,
        (None, None) => {
            return Err(at(
                here("preset"),
                format!(
                    "the first step's set-up must name a preset; presets are {}",
                    presets::names()
                ),
            ))
        }
    };
    let preset = presets::shipped(name).ok_or_else(|| {
        at(
            here("preset"),
            format!("`{name}` is not a preset; presets are {}", presets::names()),
        )
    })?;
    let base = Scenario::from_json(preset.json).map_err(|e| at(here("preset"), e.to_string()))?;
    let mut fields = match (&setup.preset, before) {
        (None, Some(before)) => before.fields.clone(),
        _ => BTreeMap::new(),
    };
    for (path, value) in setup.fields {
        let text = field_text(&here("fields"), &path, &value)?;
        fields.insert(path, text);
    }
    let scenario = scenario_of(&here("fields"), &base, &fields)?;
    let schemes = match setup.schemes {
        Some(names) => schemes(&here("schemes"), &names)?,
        None => before.map_or_else(|| Scheme::SHOWN_AT_FIRST.to_vec(), |b| b.schemes.clone()),
    };
    // An empty list or text returns to the page's own charts or to the whole run.
    let charts = match setup.charts {
        Some(charts) => Some(charts).filter(|c| !c.is_empty()),
        None => before.and_then(|b| b.charts.clone()),
    };
    if let Some(charts) = &charts {
        check_charts(&here("charts"), charts, &scenario)?;
    }
    let window = match setup.window {
        Some(window) => Some(window).filter(|w| !w.trim().is_empty()),
        None => before.and_then(|b| b.window.clone()),
    };
    if let Some(window) = &window {
        check_window(&here("window"), window, scenario.sim.t_f)?;
    }
    let locked = setup
        .locked
        .unwrap_or_else(|| before.map_or_else(Vec::new, |b| b.locked.clone()));
    for path in &locked {
        spec_of(&here("locked"), &scenario, path)?;
    }
    Ok(Scene {
        preset: preset.name,
        fields,
        schemes,
        charts,
        window,
        locked,
        scenario,
    })
}

/// The field at `path` of the scenario's plant.
fn spec_of(place: &str, scenario: &Scenario, path: &str) -> Result<&'static FieldSpec, LessonError> {
    scenario.fields().find(|f| f.path == path).ok_or_else(|| {
        let all: Vec<&str> = scenario.fields().map(|f| f.path).collect();
        at(
            place,
            format!(
                "`{path}` is not a field of the {}; fields are {}",
                scenario.plant.label().to_lowercase(),
                all.join(", ")
            ),
        )
    })
}

/// A field's value as the page's controls hold it: a text, a number, true or false,
/// or a list of numbers (one per degree of freedom) written as "1.22,1.22".
fn field_text(place: &str, path: &str, value: &Value) -> Result<String, LessonError> {
    match value {
        Value::String(text) => Ok(text.clone()),
        Value::Number(n) => Ok(n.to_string()),
        Value::Bool(b) => Ok(b.to_string()),
        Value::Array(items) if items.iter().all(Value::is_number) => {
            Ok(items.iter().map(Value::to_string).collect::<Vec<_>>().join(","))
        }
        _ => Err(at(
            place,
            format!("`{path}`: a value is a text, a number, true or false, or a list of numbers"),
        )),
    }
}

/// `text` read as the field `spec` takes it, as the page's controls read it:
/// one number per degree of freedom, comma-separated, for a per-DOF field.
fn parse_value(place: &str, spec: &FieldSpec, text: &str, scenario: &Scenario) -> Result<Value, LessonError> {
    let dofs = scenario.plant.dof_names();
    let unit = spec.unit_label(dofs);
    let refuse = |why: String| at(place, format!("`{}` = \"{text}\": {why}", spec.path));
    let number = |t: &str| -> Result<f64, LessonError> {
        let v: f64 = t
            .trim()
            .parse()
            .map_err(|_| refuse(format!("\"{}\" is not a number", t.trim())))?;
        if spec.allows(v) {
            Ok(v)
        } else {
            Err(refuse(spec.describe_range(&unit)))
        }
    };
    match spec.kind {
        FieldKind::Choice(names) if names.contains(&text) => Ok(Value::String(text.into())),
        FieldKind::Choice(names) => Err(refuse(format!("choose one of {}", names.join(", ")))),
        FieldKind::Bool => match text {
            "true" => Ok(Value::Bool(true)),
            "false" => Ok(Value::Bool(false)),
            _ => Err(refuse("must be true or false".into())),
        },
        _ if spec.per_joint => {
            let parts: Vec<&str> = text.split(',').collect();
            if parts.len() != dofs.len() {
                return Err(refuse(format!(
                    "needs {} values, one per degree of freedom ({})",
                    dofs.len(),
                    dofs.iter().map(|d| d.name).collect::<Vec<_>>().join(", ")
                )));
            }
            let values = parts.into_iter().map(number).collect::<Result<Vec<f64>, _>>()?;
            Ok(Value::from(values))
        }
        _ => Ok(Value::from(number(text)?)),
    }
}

/// The preset `base` with `fields` changed, validated as the page validates it.
fn scenario_of(
    place: &str,
    base: &Scenario,
    fields: &BTreeMap<String, String>,
) -> Result<Scenario, LessonError> {
    let mut tree = serde_json::to_value(base).expect("a scenario always serialises");
    for (path, text) in fields {
        let spec = spec_of(place, base, path)?;
        let value = parse_value(place, spec, text, base)?;
        let pointer = format!("/{}", path.replace('.', "/"));
        if let Some(slot) = tree.pointer_mut(&pointer) {
            *slot = value;
        }
    }
    Scenario::from_json(&tree.to_string()).map_err(|e| at(place, e.to_string()))
}

fn scheme_named(place: &str, name: &str) -> Result<Scheme, LessonError> {
    Scheme::from_name(name).ok_or_else(|| {
        at(
            place,
            format!("`{name}` is not a scheme; schemes are {}", Scheme::names()),
        )
    })
}

/// The schemes `names` calls, in the page's order.
fn schemes(place: &str, names: &[String]) -> Result<Vec<Scheme>, LessonError> {
    let named = names
        .iter()
        .map(|n| scheme_named(place, n))
        .collect::<Result<Vec<_>, _>>()?;
    if named.is_empty() {
        return Err(at(
            place,
            format!("names no scheme; schemes are {}", Scheme::names()),
        ));
    }
    Ok(Scheme::ALL.into_iter().filter(|s| named.contains(s)).collect())
}

fn check_charts(place: &str, charts: &[String], scenario: &Scenario) -> Result<(), LessonError> {
    let signals: Vec<String> = Signal::all(scenario.dofs())
        .into_iter()
        .map(Signal::name)
        .collect();
    for chart in charts {
        if !signals.contains(chart) && !SECTIONS.contains(&chart.as_str()) {
            return Err(at(
                place,
                format!(
                    "`{chart}` is not a chart of the {}; charts are {}, sections are {}",
                    scenario.plant.label().to_lowercase(),
                    signals.join(", "),
                    SECTIONS.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// A time window as the page's `window=` takes it: "from,to" in s, an empty start
/// 0 and an empty end the run's end.
fn check_window(place: &str, window: &str, t_f: f64) -> Result<(), LessonError> {
    let refuse = |why: String| Err(at(place, format!("\"{window}\": {why}")));
    let Some((from, to)) = window.split_once(',') else {
        return refuse(
            "a window is \"from,to\" in seconds, as the page's window= takes it (\"0,0.25\")".into(),
        );
    };
    let read = |t: &str| (!t.trim().is_empty()).then(|| t.trim().parse::<f64>().unwrap_or(f64::NAN));
    let start = read(from).unwrap_or(0.0);
    if !(start.is_finite() && start >= 0.0 && start < t_f) {
        return refuse(format!(
            "the start must be a number of seconds ≥ 0 and before the horizon, {t_f} s"
        ));
    }
    if let Some(end) = read(to) {
        if !(end.is_finite() && end > start) {
            return refuse("the end must be a number of seconds after the start".into());
        }
    }
    Ok(())
}

/// A scheme a question or a check names, which its step's set-up must run.
fn run_scheme(place: &str, name: &str, scene: &Scene) -> Result<Scheme, LessonError> {
    let scheme = scheme_named(place, name)?;
    if !scene.schemes.contains(&scheme) {
        let run: Vec<&str> = scene.schemes.iter().map(|s| s.name()).collect();
        return Err(at(
            place,
            format!(
                "scheme `{name}` is not run by this step's set-up (it runs {}): add it to setup.schemes",
                run.join(", ")
            ),
        ));
    }
    Ok(scheme)
}

/// A metric of a scheme's run, with its degree of freedom when it has one per DOF.
fn metric_ref(
    place: &str,
    scheme: &str,
    name: &str,
    joint: Option<usize>,
    scene: &Scene,
) -> Result<MetricRef, LessonError> {
    let scheme = run_scheme(place, scheme, scene)?;
    let metric = MetricDef::named(name).ok_or_else(|| {
        at(
            place,
            format!("`{name}` is not a metric; metrics are {}", MetricDef::names()),
        )
    })?;
    if !metric.of(scheme) {
        let have: Vec<&str> = super::METRICS
            .iter()
            .filter(|m| m.of(scheme))
            .map(|m| m.name)
            .collect();
        return Err(at(
            place,
            format!(
                "{} has no `{name}`; its metrics are {}",
                scheme.name(),
                have.join(", ")
            ),
        ));
    }
    joint_of(place, name, metric.per_dof, joint, scene)?;
    Ok(MetricRef {
        scheme,
        metric,
        joint,
    })
}

/// Checks that `joint` is given exactly when `per_dof`, and is a degree of freedom.
fn joint_of(
    place: &str,
    name: &str,
    per_dof: bool,
    joint: Option<usize>,
    scene: &Scene,
) -> Result<(), LessonError> {
    let dofs = scene.scenario.plant.dof_names();
    let names = || {
        dofs.iter()
            .enumerate()
            .map(|(i, d)| format!("{} ({})", i + 1, d.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match joint {
        Some(j) if !per_dof => Err(at(
            place,
            format!("`{name}` has one value, not one per degree of freedom: leave out joint {j}"),
        )),
        Some(j) if j == 0 || j > dofs.len() => Err(at(
            place,
            format!("joint {j} is not a degree of freedom; they are {}", names()),
        )),
        None if per_dof => Err(at(
            place,
            format!(
                "`{name}` has a value per degree of freedom: say which with joint, {}",
                names()
            ),
        )),
        _ => Ok(()),
    }
}

fn question(place: &str, mut value: Value, scene: &Scene) -> Result<Question, LessonError> {
    let here = format!("{place}, question");
    let kind = match value.as_object_mut().and_then(|q| q.remove("kind")) {
        Some(Value::String(kind)) => kind,
        _ => return Err(at(format!("{here}.kind"), "missing: kinds are choice, number")),
    };
    match kind.as_str() {
        "choice" => {
            let q: ChoiceFile = part(&here, value)?;
            if q.options.len() < 2 {
                return Err(at(
                    format!("{here}.options"),
                    "a choice needs at least two options",
                ));
            }
            if q.answer >= q.options.len() {
                return Err(at(
                    format!("{here}.answer"),
                    format!(
                        "{} is out of range: the options are numbered 0 to {}",
                        q.answer,
                        q.options.len() - 1
                    ),
                ));
            }
            Ok(Question::Choice {
                prompt: said(&here, "prompt", q.prompt)?,
                options: q.options,
                answer: q.answer,
                hint: said(&here, "hint", q.hint)?,
                explain: said(&here, "explain", q.explain)?,
            })
        }
        "number" => {
            let q: NumberFile = part(&here, value)?;
            let metric = metric_ref(
                &format!("{here}.metric"),
                &q.metric.scheme,
                &q.metric.name,
                q.metric.joint,
                scene,
            )?;
            let tolerance = tolerance(&format!("{here}.tolerance"), q.tolerance)?;
            Ok(Question::Number {
                prompt: said(&here, "prompt", q.prompt)?,
                unit: metric.metric.unit(scene.scenario.plant.dof_names(), metric.joint),
                metric,
                tolerance,
                hint: said(&here, "hint", q.hint)?,
                explain: said(&here, "explain", q.explain)?,
            })
        }
        other => Err(at(
            format!("{here}.kind"),
            format!("`{other}` is not a kind of question; kinds are choice, number"),
        )),
    }
}

fn tolerance(place: &str, t: ToleranceFile) -> Result<Tolerance, LessonError> {
    let tolerance = match (t.relative, t.absolute) {
        (Some(r), None) if r > 0.0 && r < 1.0 => Tolerance::Relative(r),
        (Some(r), None) => {
            return Err(at(
                place,
                format!("relative {r}: must be > 0 and < 1 (0.05 is 5 %)"),
            ))
        }
        (None, Some(a)) if a > 0.0 && a.is_finite() => Tolerance::Absolute(a),
        (None, Some(a)) => return Err(at(place, format!("absolute {a}: must be a number > 0"))),
        _ => {
            return Err(at(
                place,
                "give one of relative (a share: 0.05 is 5 %) or absolute (in the metric's unit)",
            ))
        }
    };
    Ok(tolerance)
}

fn check(place: &str, value: Value, scene: &Scene) -> Result<Check, LessonError> {
    let here = format!("{place}, check");
    let c: CheckFile = part(&here, value)?;
    if c.all.is_empty() {
        return Err(at(format!("{here}.all"), "a check needs at least one condition"));
    }
    let all = c
        .all
        .into_iter()
        .enumerate()
        .map(|(i, a)| atom(&format!("{here}.all[{i}]"), a, scene))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Check {
        goal: said(&here, "goal", c.goal)?,
        all,
        hint: said(&here, "hint", c.hint)?,
    })
}

fn bounds(place: &str, a: &AtomFile) -> Result<Bounds, LessonError> {
    let b = Bounds {
        at_least: a.at_least,
        at_most: a.at_most,
    };
    match (b.at_least, b.at_most) {
        (None, None) => Err(at(place, "give at_most, at_least or both")),
        (Some(lo), Some(hi)) if lo > hi => Err(at(place, format!("at_least {lo} is above at_most {hi}"))),
        _ => Ok(b),
    }
}

const ATOM_FORMS: &str = "a condition is { scheme, status: ran | stopped, reason? }, { scheme, metric, joint?, at_most? , at_least? } or { field, joint?, at_most?, at_least? }";

fn atom(place: &str, value: Value, scene: &Scene) -> Result<Atom, LessonError> {
    let a: AtomFile = part(place, value)?;
    if let Some(path) = &a.field {
        if a.scheme.is_some() || a.status.is_some() || a.metric.is_some() || a.reason.is_some() {
            return Err(at(
                place,
                format!("a field's condition names no scheme, status or metric; {ATOM_FORMS}"),
            ));
        }
        let spec = spec_of(place, &scene.scenario, path)?;
        if !matches!(spec.kind, FieldKind::Number | FieldKind::Integer) {
            return Err(at(
                place,
                format!("`{path}` is not a number: a check compares numbers"),
            ));
        }
        if a.joint.is_some() && !spec.per_joint {
            return Err(at(place, format!("`{path}` has one value: leave out joint")));
        }
        if let Some(joint) = a.joint.filter(|_| spec.per_joint) {
            joint_of(place, path, true, Some(joint), scene)?;
        }
        let bounds = bounds(place, &a)?;
        return Ok(Atom::Field {
            path: spec.path,
            joint: a.joint,
            bounds,
        });
    }
    let scheme = a
        .scheme
        .as_deref()
        .ok_or_else(|| at(place, format!("names neither a scheme nor a field; {ATOM_FORMS}")))?;
    match (&a.status, &a.metric) {
        (Some(status), None) => {
            let scheme = run_scheme(place, scheme, scene)?;
            if a.joint.is_some() || a.at_least.is_some() || a.at_most.is_some() {
                return Err(at(
                    place,
                    format!("a status condition takes no joint or bounds; {ATOM_FORMS}"),
                ));
            }
            let ran = match status.as_str() {
                "ran" => true,
                "stopped" => false,
                other => {
                    return Err(at(
                        place,
                        format!("status `{other}`: choose ran (the horizon) or stopped"),
                    ))
                }
            };
            let reason = match a.reason.as_deref() {
                None => None,
                Some(_) if ran => {
                    return Err(at(
                        place,
                        "a run that ran the horizon has no reason to stop: leave out reason",
                    ))
                }
                Some("barrier") => Some(StopReason::Barrier),
                Some("diverged") => Some(StopReason::Diverged),
                Some("step_budget") => Some(StopReason::StepBudget),
                Some(other) => {
                    return Err(at(
                        place,
                        format!("reason `{other}`: choose barrier, diverged or step_budget"),
                    ))
                }
            };
            Ok(Atom::Status { scheme, ran, reason })
        }
        (None, Some(metric)) => {
            if a.reason.is_some() {
                return Err(at(place, "reason goes with status stopped"));
            }
            let of = metric_ref(place, scheme, metric, a.joint, scene)?;
            Ok(Atom::Metric {
                of,
                bounds: bounds(place, &a)?,
            })
        }
        _ => Err(at(
            place,
            format!("give status or metric, one of them; {ATOM_FORMS}"),
        )),
    }
}
