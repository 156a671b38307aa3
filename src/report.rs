//! Turning runs into what people read: the metrics summary (metrics.json) and the
//! Table-1-style comparison with the paper's reported numbers beside ours.

use serde::Serialize;

use crate::scheme::PaperMetrics;
use crate::sim::{Metrics, Run, Stats};
use crate::text::{brief, listed, num, opt, percent, with_unit};

/// One scheme's entry of metrics.json.
#[derive(Clone, Debug, Serialize)]
pub struct Summary<'a> {
    /// `ok`, `barrier`, `diverged` or `step_budget`.
    pub status: &'static str,
    /// The status in words.
    pub message: String,
    /// Start time of the step that stopped the run; None when it ran to t_f.
    pub stop_t: Option<f64>,
    /// Degree of freedom (from 1) that reached its error bound, for `barrier`.
    pub stop_joint: Option<usize>,
    /// Time of the last step point reached, in s.
    pub t_end: f64,
    #[serde(flatten)]
    pub metrics: &'a Metrics,
    pub stats: Stats,
    /// The paper's Table 1 row for the scheme, if it reports one.
    pub paper: Option<PaperMetrics>,
}

impl<'a> Summary<'a> {
    pub fn of(run: &'a Run) -> Self {
        let stop_joint = match run.status {
            crate::sim::Status::Barrier { joint, .. } => Some(joint),
            _ => None,
        };
        Self {
            status: run.status.name(),
            message: run.status.describe(run.dofs),
            stop_t: run.status.stop_time(),
            stop_joint,
            t_end: run.t_end(),
            metrics: &run.metrics,
            stats: run.stats,
            paper: run.in_the_paper.then(|| run.scheme.paper_metrics()).flatten(),
        }
    }
}

/// metrics.json: an object keyed by scheme name.
pub fn metrics_json(runs: &[Run]) -> String {
    let map: serde_json::Map<String, serde_json::Value> = runs
        .iter()
        .map(|r| {
            let v = serde_json::to_value(Summary::of(r)).expect("a summary always serialises");
            (r.scheme.name().to_string(), v)
        })
        .collect();
    serde_json::to_string_pretty(&map).expect("a map always serialises")
}

/// One cell of the metrics table: our text, the numbers it shows (unrounded, for
/// comparing runs), and the paper's number where its Table 1 has one.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    pub text: String,
    pub values: Vec<f64>,
    pub paper: Option<String>,
}

impl Cell {
    fn text(text: impl Into<String>) -> Cell {
        Cell {
            text: text.into(),
            values: Vec::new(),
            paper: None,
        }
    }

    /// Numbers joined by `separator`.
    fn numbers(values: Vec<f64>, separator: &str) -> Cell {
        let text = values.iter().map(|&v| num(v)).collect::<Vec<_>>().join(separator);
        Cell {
            text,
            values,
            paper: None,
        }
    }

    /// Optional numbers: "-" where one is missing, and no values to compare then.
    fn optional(values: &[Option<f64>], separator: &str) -> Cell {
        let text = values.iter().map(|&v| opt(v)).collect::<Vec<_>>().join(separator);
        Cell {
            text,
            values: values
                .iter()
                .copied()
                .collect::<Option<Vec<f64>>>()
                .unwrap_or_default(),
            paper: None,
        }
    }

    fn with_paper(mut self, paper: Option<f64>) -> Cell {
        self.paper = paper.map(|p| p.to_string());
        self
    }
}

/// One row of the metrics table: its label with the unit, one cell per run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub label: String,
    pub cells: Vec<Cell>,
}

/// "[rad]" when every degree of freedom shares the unit, "[m, m, rad]" when not.
fn units(dofs: &[crate::catalog::Dof], unit: impl Fn(&crate::catalog::Dof) -> String) -> String {
    let all: Vec<String> = dofs.iter().map(unit).collect();
    if all.windows(2).all(|w| w[0] == w[1]) {
        format!("[{}]", all.first().cloned().unwrap_or_default())
    } else {
        format!("[{}]", all.join(", "))
    }
}

/// How one row reads a run.
type Read = Box<dyn Fn(&Run) -> Cell>;

/// Every metric of model spec §6 as table rows, one cell per run, the paper's Table 1
/// numbers beside ours where it reports them: what the CLI prints and the page shows.
pub fn metric_rows(runs: &[Run]) -> Vec<Row> {
    let dofs = runs.first().map_or(&[][..], |r| r.dofs);
    let paper = |r: &Run| r.in_the_paper.then(|| r.scheme.paper_metrics()).flatten();
    let mut rows: Vec<(String, Read)> = vec![
        ("status".into(), Box::new(|r: &Run| Cell::text(r.status.name()))),
        (
            "t_end [s]".into(),
            Box::new(|r: &Run| Cell::numbers(vec![r.t_end()], "")),
        ),
    ];
    for (i, d) in dofs.iter().enumerate() {
        rows.push((
            format!("IAE e1,{} [{}·s]", d.index, d.unit),
            Box::new(move |r: &Run| {
                Cell::numbers(vec![r.metrics.iae[i]], "")
                    .with_paper(paper(r).and_then(|p| p.iae.get(i).copied()))
            }),
        ));
    }
    for (i, d) in dofs.iter().enumerate() {
        rows.push((
            format!("MIAC {} [{}]", d.effort, d.effort_unit),
            Box::new(move |r: &Run| {
                Cell::numbers(vec![r.metrics.miac[i]], "")
                    .with_paper(paper(r).and_then(|p| p.miac.get(i).copied()))
            }),
        ));
    }
    let per_dof = |get: fn(&Metrics) -> &[f64]| -> Read {
        Box::new(move |r: &Run| Cell::numbers(get(&r.metrics).to_vec(), ", "))
    };
    rows.extend([
        (
            format!("max |e1| {}", units(dofs, |d| d.unit.into())),
            per_dof(|m| &m.max_abs_e),
        ),
        (
            format!("max |q| {}", units(dofs, |d| d.unit.into())),
            per_dof(|m| &m.max_abs_q),
        ),
        (
            format!("margin κ_c − max|q| {}", units(dofs, |d| d.unit.into())),
            per_dof(|m| &m.margin),
        ),
        (
            "settling time (|e1| < 0.02) [s]".into(),
            Box::new(|r: &Run| Cell::optional(&r.metrics.settling_time, ", ")),
        ),
        (
            format!("chattering {}", units(dofs, |d| format!("{}/s", d.effort_unit))),
            per_dof(|m| &m.chattering),
        ),
        ("saturated fraction".into(), per_dof(|m| &m.saturation_fraction)),
        (
            "constraint held".into(),
            Box::new(|r: &Run| Cell::text(if r.metrics.constraint_held { "yes" } else { "no" })),
        ),
        (
            "Θ̂ final / peak".into(),
            Box::new(|r: &Run| {
                let m = &r.metrics;
                match (m.theta_hat_final, m.theta_hat_peak) {
                    (Some(f), Some(p)) => Cell::numbers(vec![f, p], " / "),
                    _ => {
                        let mut cell = Cell::optional(&[m.weight_norm_final, m.weight_norm_peak], " / ");
                        cell.text = format!("‖Ŵ‖ {}", cell.text);
                        cell
                    }
                }
            }),
        ),
        (
            "ζ final".into(),
            Box::new(|r: &Run| Cell::optional(&[r.metrics.zeta_final], "")),
        ),
        (
            "peak |N(ζ)|".into(),
            Box::new(|r: &Run| Cell::optional(&[r.metrics.n_zeta_peak], "")),
        ),
        (
            "integrator, step [s]".into(),
            Box::new(|r: &Run| {
                Cell::text(format!("{:?} {}", r.stats.integrator, num(r.stats.dt)).to_lowercase())
            }),
        ),
        (
            "steps / rhs evals".into(),
            Box::new(|r: &Run| Cell::text(format!("{} / {}", r.stats.steps, r.stats.rhs_evals))),
        ),
    ]);
    rows.into_iter()
        .map(|(label, read)| Row {
            label,
            cells: runs.iter().map(&read).collect(),
        })
        .collect()
}

/// The comparison of every metric, one column per scheme, with the paper's Table 1
/// numbers beside ours where it reports them.
pub fn comparison_table(runs: &[Run]) -> String {
    let mut cells: Vec<Vec<String>> = vec![std::iter::once("metric".to_string())
        .chain(runs.iter().map(|r| r.scheme.name().to_string()))
        .collect()];
    for row in metric_rows(runs) {
        cells.push(
            std::iter::once(row.label)
                .chain(row.cells.into_iter().map(|c| match c.paper {
                    Some(p) => format!("{} (paper {p})", c.text),
                    None => c.text,
                }))
                .collect(),
        );
    }
    let widths: Vec<usize> = (0..=runs.len())
        .map(|c| cells.iter().map(|row| row[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for (k, row) in cells.iter().enumerate() {
        let line: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}", w = *w))
            .collect();
        out.push_str(line.join(" | ").trim_end());
        out.push('\n');
        if k == 0 {
            out.push_str(
                &widths
                    .iter()
                    .map(|w| "-".repeat(*w))
                    .collect::<Vec<_>>()
                    .join("-|-"),
            );
            out.push('\n');
        }
    }
    for r in runs.iter().filter(|r| r.status != crate::sim::Status::Ok) {
        out.push_str(&format!("{}: {}\n", r.scheme.name(), r.status.describe(r.dofs)));
    }
    out
}

/// What the "what to look for" lines know of a finished run beyond its trace: how
/// it ended, and the whole run's chattering per degree of freedom with the
/// integrator step it was measured on (the trace holds the output grid only).
#[derive(Clone, Debug, PartialEq)]
pub struct RunEnd {
    pub status: crate::sim::Status,
    /// (1/t_end) Σ |Δτ_i| over the integrator's steps, as in the metrics.
    pub chattering: Vec<f64>,
    /// The integrator's step in s.
    pub step: f64,
}

impl RunEnd {
    pub fn of(run: &Run) -> RunEnd {
        RunEnd {
            status: run.status,
            chattering: run.metrics.chattering.clone(),
            step: run.stats.dt,
        }
    }
}

/// An adaptive signal this large (in absolute value) has run away.
const RUNAWAY: f64 = 1e6;

/// A torque that changes by this many times its limit per second on average
/// chatters.
const CHATTER_PER_LIMIT: f64 = 20.0;

/// One scheme's curve of a chart as the "what to look for" line reads it: the
/// samples inside the time window, and how its run ended if it stopped.
struct Seen<'a> {
    label: &'static str,
    scheme: crate::scheme::Scheme,
    t: &'a [f64],
    y: &'a [f64],
    /// The reference (tracking) or the error (for the gap to it), same samples.
    other: &'a [f64],
    stop: Option<crate::sim::Status>,
    end: Option<&'a RunEnd>,
}

impl Seen<'_> {
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.y.iter().copied().filter(|v| v.is_finite())
    }

    fn has_data(&self) -> bool {
        self.values().next().is_some()
    }

    fn max_abs(&self) -> f64 {
        self.values().fold(0.0, |m, v| m.max(v.abs()))
    }

    fn range(&self) -> (f64, f64) {
        self.values()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    }

    fn first(&self) -> f64 {
        self.values().next().unwrap_or(0.0)
    }

    fn last(&self) -> f64 {
        self.values().last().unwrap_or(0.0)
    }

    /// The largest |value| of `of` (the curve's or the other column) from `from` on.
    fn tail_max_abs(&self, of: &[f64], from: f64) -> Option<f64> {
        self.t
            .iter()
            .zip(of)
            .filter(|&(&t, v)| t >= from && v.is_finite())
            .map(|(_, v)| v.abs())
            .reduce(f64::max)
    }

    /// Σ |Δy| per second over the samples in the window: the variation the chart
    /// can show.
    fn sampled_variation(&self) -> f64 {
        let span = match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => return 0.0,
        };
        let total: f64 = self
            .y
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .filter(|v| v.is_finite())
            .sum();
        total / span
    }

    /// Whether the curve moves by at most 5 % of its range over the window from
    /// `from` on: it has levelled off.
    fn settled(&self, from: f64) -> bool {
        let (lo, hi) = self.range();
        let tail: Vec<f64> = self
            .t
            .iter()
            .zip(self.y)
            .filter(|&(&t, v)| t >= from && v.is_finite())
            .map(|(_, &v)| v)
            .collect();
        let (a, b) = tail
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        tail.is_empty() || b - a <= 0.05 * (hi - lo)
    }
}

/// The samples of `t` and `y` inside `range`.
fn inside<'a>(t: &'a [f64], y: &'a [f64], range: (f64, f64)) -> (&'a [f64], &'a [f64]) {
    let n = t.len().min(y.len());
    let a = t[..n].partition_point(|&x| x < range.0);
    let b = t[..n].partition_point(|&x| x <= range.1).max(a);
    (&t[a..b], &y[a..b])
}

/// How often `y` changes sign, zeros skipped.
fn sign_changes(y: &[f64]) -> usize {
    let signs: Vec<bool> = y
        .iter()
        .filter(|v| v.is_finite() && **v != 0.0)
        .map(|v| *v > 0.0)
        .collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

/// "What to look for" under the chart of `signal` drawn for `curves` (pinned
/// curves are left out) over `t_range`, in plain words from the runs' own numbers:
/// the output against its bound and how closely it follows the reference, the
/// error's room below its bound and its size at the end, the torque against its
/// limit and whether it chatters, how the adaptive signals move and settle, and
/// which runs stopped, when and why (`ends` of the finished runs). One or two
/// sentences, and one per stopped run; empty without curves.
pub fn look_for(
    signal: crate::sim::Signal,
    scenario: &crate::scenario::Scenario,
    curves: &[crate::sim::Curves],
    ends: &[(crate::scheme::Scheme, RunEnd)],
    t_range: (f64, f64),
) -> String {
    use crate::scheme::Scheme;
    use crate::sim::Signal;
    use crate::sim::Status;

    let dofs = scenario.plant.dof_names();
    let current: Vec<_> = curves.iter().filter(|c| c.pin.is_none()).collect();
    let adaptive = matches!(signal, Signal::Estimate | Signal::Zeta | Signal::NZeta);
    let shown: Vec<_> = current
        .iter()
        .filter(|c| !adaptive || c.scheme.has_nussbaum())
        .collect();
    if current.is_empty() {
        return String::new();
    }
    if shown.is_empty() {
        let names: Vec<String> = current.iter().map(|c| c.scheme.label().to_string()).collect();
        return format!(
            "Only the neuroadaptive laws learn Θ̂ or θ̂ and have ζ and N(ζ): {} has none of them (the size of its learned weights, ‖Ŵ‖, is in the metrics table).",
            listed(&names)
        );
    }
    let (t0, t1) = t_range;
    let tail_from = t0 + 0.75 * (t1 - t0);
    let tail = format!("In the last quarter of the window (from {} s)", brief(tail_from));
    let seen: Vec<Seen> = shown
        .iter()
        .map(|c| {
            let trace = c.trace;
            let (y, other): (&[f64], &[f64]) = match signal {
                Signal::Tracking(i) => (&trace.q[i], &trace.e1[i]),
                Signal::Error(i) => (&trace.e1[i], &[]),
                Signal::Torque(i) => (&trace.tau[i], &[]),
                Signal::Estimate => (&trace.theta_hat, &[]),
                Signal::Zeta => (&trace.zeta, &[]),
                Signal::NZeta => (&trace.n_zeta, &[]),
            };
            let (t, y) = inside(&trace.t, y, t_range);
            let start = t
                .first()
                .map_or(0, |&first| trace.t.partition_point(|&x| x < first));
            let other = other.get(start..start + t.len()).unwrap_or(&[]);
            let end = ends.iter().find(|(s, _)| *s == c.scheme).map(|(_, e)| e);
            Seen {
                label: c.scheme.label(),
                scheme: c.scheme,
                t,
                y,
                other,
                stop: end.map(|e| e.status).filter(|st| *st != Status::Ok),
                end,
            }
        })
        .collect();
    let with_data: Vec<&Seen> = seen.iter().filter(|s| s.has_data()).collect();
    // The runs that go on to the end of the window (or are still running).
    let going: Vec<&Seen> = with_data
        .iter()
        .copied()
        .filter(|s| s.stop.and_then(|st| st.stop_time()).is_none_or(|t| t > t1))
        .collect();
    let mut out: Vec<String> = Vec::new();
    if with_data.is_empty() {
        out.push("No curve has samples in this time window.".into());
    }
    match signal {
        _ if with_data.is_empty() => {}
        Signal::Tracking(i) => {
            let d = &dofs[i];
            let kc = scenario.task.kappa_c[i];
            let bound = format!("±κ_c = ±{}", with_unit(kc, d.unit));
            let leaving: Vec<&&Seen> = with_data.iter().filter(|s| s.max_abs() >= kc).collect();
            if leaving.is_empty() {
                let closest = with_data
                    .iter()
                    .max_by(|a, b| a.max_abs().total_cmp(&b.max_abs()))
                    .expect("with data");
                let room = with_unit(kc - closest.max_abs(), d.unit);
                out.push(if with_data.len() == 1 {
                    format!(
                        "{} stays inside {bound}, {room} from it at its closest.",
                        closest.label
                    )
                } else {
                    format!(
                        "Every curve stays inside {bound}; {} comes closest, {room} from it.",
                        closest.label
                    )
                });
            } else {
                let names: Vec<String> = leaving.iter().map(|s| s.label.to_string()).collect();
                let over = leaving.iter().map(|s| s.max_abs() - kc).fold(0.0, f64::max);
                out.push(format!(
                    "{} {} {bound}, by up to {}{}",
                    listed(&names),
                    if leaving.len() == 1 { "leaves" } else { "leave" },
                    with_unit(over, d.unit),
                    if leaving.len() < with_data.len() {
                        "; the others stay inside."
                    } else {
                        "."
                    }
                ));
            }
            let gaps: Vec<(&str, f64)> = going
                .iter()
                .filter_map(|s| s.tail_max_abs(s.other, tail_from).map(|g| (s.label, g)))
                .collect();
            match &gaps[..] {
                [] => {}
                [(label, g)] => out.push(format!(
                    "{tail} {label} stays within {} of {}_d.",
                    with_unit(*g, d.unit),
                    d.symbol
                )),
                _ => {
                    let items: Vec<String> = gaps
                        .iter()
                        .map(|(label, g)| format!("{} for {label}", with_unit(*g, d.unit)))
                        .collect();
                    out.push(format!(
                        "{tail} the gap to {}_d stays below {}.",
                        d.symbol,
                        listed(&items)
                    ));
                }
            }
        }
        Signal::Error(i) => {
            let d = &dofs[i];
            let kappa = scenario.task.kappa()[i];
            let sym = format!("|e1,{}|", d.index);
            let items: Vec<String> = with_data
                .iter()
                .map(|s| format!("{} {}", s.label, with_unit(s.max_abs(), d.unit)))
                .collect();
            let past: Vec<String> = with_data
                .iter()
                .filter(|s| s.max_abs() >= kappa)
                .map(|s| s.label.to_string())
                .collect();
            let room = with_data
                .iter()
                .map(|s| kappa - s.max_abs())
                .fold(f64::INFINITY, f64::min);
            let verdict = if past.is_empty() && with_data.len() == 1 {
                format!("inside, {} below κ at its closest", with_unit(room, d.unit))
            } else if past.is_empty() {
                format!("all inside, at least {} below κ", with_unit(room, d.unit))
            } else {
                format!(
                    "{} {} past κ, as no output constraint holds {} back",
                    listed(&past),
                    if past.len() == 1 { "goes" } else { "go" },
                    if past.len() == 1 { "it" } else { "them" }
                )
            };
            out.push(format!(
                "Bound κ = {}. Largest {sym}: {} ({verdict}).",
                with_unit(kappa, d.unit),
                listed(&items)
            ));
            let ends: Vec<(&str, f64)> = going
                .iter()
                .filter_map(|s| s.tail_max_abs(s.y, tail_from).map(|e| (s.label, e)))
                .collect();
            match &ends[..] {
                [] => {}
                [(label, e)] => out.push(format!(
                    "{tail} {label}'s {sym} stays below {}.",
                    with_unit(*e, d.unit)
                )),
                _ => {
                    let items: Vec<String> = ends
                        .iter()
                        .map(|(label, e)| format!("{} for {label}", with_unit(*e, d.unit)))
                        .collect();
                    out.push(format!("{tail} {sym} stays below {}.", listed(&items)));
                }
            }
        }
        Signal::Torque(i) => {
            let d = &dofs[i];
            let tau_m = scenario.actuator.tau_m[i];
            let unit = d.effort_unit;
            let mut items: Vec<String> = Vec::new();
            let mut briefly: Vec<String> = Vec::new();
            for s in &with_data {
                let n = s.values().count().max(1);
                let at_limit = s.values().filter(|v| v.abs() >= 0.999 * tau_m).count() as f64 / n as f64;
                if at_limit >= 0.01 {
                    items.push(format!(
                        "{} is at a limit {} of the time",
                        s.label,
                        percent(at_limit)
                    ));
                } else if at_limit > 0.0 {
                    briefly.push(s.label.to_string());
                } else {
                    items.push(format!("{} peaks at {}", s.label, with_unit(s.max_abs(), unit)));
                }
            }
            if !briefly.is_empty() {
                let verb = if briefly.len() == 1 { "touches" } else { "touch" };
                items.push(format!("{} {verb} a limit only briefly", listed(&briefly)));
            }
            out.push(format!(
                "Limits ±τ_m = ±{}: {}.",
                with_unit(tau_m, unit),
                listed(&items)
            ));
            // Chattering from the whole run's steps, which the chart's samples
            // cannot show when the torque switches between them.
            let rates: Vec<(&Seen, f64, f64)> = with_data
                .iter()
                .filter_map(|s| {
                    s.end
                        .map(|e| (*s, e.chattering.get(i).copied().unwrap_or(0.0), e.step))
                })
                .collect();
            let chattering: Vec<&(&Seen, f64, f64)> = rates
                .iter()
                .filter(|(_, c, _)| *c >= CHATTER_PER_LIMIT * tau_m)
                .collect();
            // Whether every chattering torque varies ten times more at the steps
            // than between the chart's samples, all on one step.
            let faster = chattering
                .iter()
                .all(|(s, c, _)| *c >= 10.0 * s.sampled_variation());
            let step = chattering.first().map(|(_, _, step)| *step);
            let switching = match step {
                Some(step) if faster && chattering.iter().all(|(_, _, h)| *h == step) => format!(
                    ", switching at the integrator's step of {} s, faster than the chart's samples show",
                    brief(step)
                ),
                _ => String::new(),
            };
            match &chattering[..] {
                [] => {}
                [(s, c, _)] => out.push(format!(
                    "{}'s {} chatters: over its run it changes by {}/s on average{switching}.",
                    s.label,
                    d.effort,
                    with_unit(*c, unit)
                )),
                many => {
                    let names: Vec<String> = many.iter().map(|(s, _, _)| s.label.to_string()).collect();
                    let values: Vec<String> = many.iter().map(|(_, c, _)| brief(*c)).collect();
                    out.push(format!(
                        "{} chatters for {}: over their runs it changes by {} {unit}/s on average{switching}.",
                        d.effort,
                        listed(&names),
                        listed(&values)
                    ));
                }
            }
            if chattering.is_empty() && !rates.is_empty() {
                let most = rates.iter().map(|(_, c, _)| *c).fold(0.0, f64::max);
                out.push(format!(
                    "No chattering: over the runs the torque changes by at most {}/s on average.",
                    with_unit(most, unit)
                ));
            }
        }
        Signal::Estimate | Signal::Zeta | Signal::NZeta => {
            let symbol = |s: Scheme| match signal {
                Signal::Zeta => "ζ",
                Signal::NZeta => "N(ζ)",
                _ if matches!(s, Scheme::Direct | Scheme::Damwooc) => "Θ̂",
                _ => "θ̂",
            };
            let items: Vec<String> = with_data
                .iter()
                .map(|s| {
                    let (lo, hi) = s.range();
                    let (first, last) = (s.first(), s.last());
                    let extreme = if signal == Signal::NZeta {
                        match sign_changes(s.y) {
                            0 => " (no change of sign)".to_string(),
                            1 => " (one change of sign)".to_string(),
                            n => format!(" ({n} changes of sign)"),
                        }
                    } else if hi > first.max(last) + 0.05 * (hi - lo) {
                        format!(" (highest {})", brief(hi))
                    } else if lo < first.min(last) - 0.05 * (hi - lo) {
                        format!(" (lowest {})", brief(lo))
                    } else {
                        String::new()
                    };
                    let runs_away = if s.max_abs() >= RUNAWAY {
                        ", running away"
                    } else {
                        ""
                    };
                    format!(
                        "{}'s {} from {} to {}{extreme}{runs_away}",
                        s.label,
                        symbol(s.scheme),
                        brief(first),
                        brief(last)
                    )
                })
                .collect();
            let lead = match signal {
                Signal::NZeta => format!(
                    "N(ζ) = {} scales the torque and sets its sign: ",
                    scenario.nussbaum.function.formula()
                ),
                _ => "Over the window ".into(),
            };
            out.push(format!("{lead}{}.", listed(&items)));
            let (settled, moving): (Vec<&&Seen>, Vec<&&Seen>) =
                going.iter().partition(|s| s.settled(tail_from));
            let names =
                |list: &[&&Seen]| listed(&list.iter().map(|s| s.label.to_string()).collect::<Vec<_>>());
            let rule = "under 5 % of its range in the last quarter";
            match (settled.len(), moving.len()) {
                (0, 0) => {}
                (1, 0) => out.push(format!("{} levels off by the end ({rule}).", names(&settled))),
                (_, 0) => out.push(format!("Each levels off by the end ({rule}).")),
                (0, _) => out.push(format!(
                    "{} still {} at the end.",
                    names(&moving),
                    if moving.len() == 1 { "changes" } else { "change" }
                )),
                _ => out.push(format!(
                    "{} {} off by the end ({rule}); {} still {}.",
                    names(&settled),
                    if settled.len() == 1 { "levels" } else { "level" },
                    names(&moving),
                    if moving.len() == 1 { "changes" } else { "change" }
                )),
            }
        }
    }
    for s in &seen {
        if let Some(stop) = s.stop.filter(|st| st.stop_time().is_some_and(|t| t <= t1)) {
            out.push(format!("{} {}.", s.label, stop.plain(dofs, 0.0)));
        }
    }
    out.join(" ")
}
