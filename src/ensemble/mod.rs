//! Many runs of one scenario: the members of an ensemble (noise seeds and, in
//! [`perturb`], drawn plant, actuator and noise parameters), one result line per
//! run, per-scheme summaries (median and range of every metric) and, in [`bands`],
//! pointwise quantile bands of the traces. A run stays a pure function of its
//! scenario; an ensemble is a list of scenarios plus these reducers, whose memory
//! is one line per run and the bands' cells. The native CLI maps the members over
//! every core.

use std::fmt::Write;

use crate::catalog::Dof;
use crate::scenario::Scenario;
use crate::scheme::Scheme;
use crate::sim::{Metrics, Run, Status};
use crate::text::num;

pub mod bands;
pub mod perturb;
pub mod reduce;

pub use bands::{BandGrid, BandSeries, BandTrace, Bands};
pub use perturb::{Ensemble, EnsembleError, Member, Perturbation, Seeds};
pub use reduce::{Finished, Reduction, ReductionError};

/// An ensemble as the page and the CLI write it, before it is checked: the number
/// of members, their noise seeds (first + k, or the base's for every member when
/// `fixed_seed`), the perturbations in their `GROUP=P%` form and the draw seed.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Definition {
    pub seeds: u64,
    pub first_seed: u64,
    pub fixed_seed: bool,
    pub perturb: Vec<String>,
    pub draw_seed: u64,
}

/// Why a [`Definition`] was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DefinitionError {
    #[error("{runs} runs: must be between 1 and {max}")]
    Size { runs: u64, max: u64 },
    #[error("{0}")]
    Spec(perturb::SpecError),
    #[error("{0}")]
    Ensemble(EnsembleError),
}

impl DefinitionError {
    /// The part of the definition it is about: `seeds`, `first_seed` or `perturb`.
    pub fn part(&self) -> &'static str {
        match self {
            DefinitionError::Size { .. } | DefinitionError::Ensemble(EnsembleError::Size(_)) => "seeds",
            DefinitionError::Ensemble(EnsembleError::SeedOverflow { .. }) => "first_seed",
            _ => "perturb",
        }
    }
}

impl Definition {
    /// The ensemble of `base` (assumed valid) this defines, its members limited to
    /// `max_members`.
    pub fn build(&self, base: Scenario, max_members: u64) -> Result<Ensemble, DefinitionError> {
        if !(1..=max_members).contains(&self.seeds) {
            return Err(DefinitionError::Size {
                runs: self.seeds,
                max: max_members,
            });
        }
        let perturbations = self
            .perturb
            .iter()
            .map(|p| p.parse::<Perturbation>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(DefinitionError::Spec)?;
        let seeding = if self.fixed_seed {
            Seeds::Fixed
        } else {
            Seeds::From(self.first_seed)
        };
        Ensemble::new(base, self.seeds, seeding, self.draw_seed, perturbations)
            .map_err(DefinitionError::Ensemble)
    }
}

/// What an ensemble keeps of one run: what a page's worker hands back for one
/// member, as a value.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunLine {
    pub scheme: Scheme,
    /// The member's index k in its ensemble.
    pub member: u64,
    pub seed: u64,
    /// The member's drawn values, as [`Member::drawn`].
    pub drawn: Vec<(String, f64)>,
    pub status: Status,
    pub t_end: f64,
    pub metrics: Metrics,
}

impl RunLine {
    /// The line of `run`, the run of `member`.
    pub fn of(run: &Run, member: &Member) -> Self {
        Self {
            scheme: run.scheme,
            member: member.k,
            seed: member.scenario.disturbance.seed,
            drawn: member.drawn.clone(),
            status: run.status,
            t_end: run.t_end(),
            metrics: run.metrics.clone(),
        }
    }
}

/// Reads one number of a run line, if the run has it.
type Getter = Box<dyn Fn(&RunLine) -> Option<f64>>;

/// A per-run number the summary reports, with its CSV column name.
struct Column {
    name: String,
    get: Getter,
}

/// The reported numbers of runs on a plant with `dofs` degrees of freedom.
fn columns(dofs: usize) -> Vec<Column> {
    let mut out: Vec<Column> = vec![
        Column {
            name: "stop_t".into(),
            get: Box::new(|l| l.status.stop_time()),
        },
        Column {
            name: "t_end".into(),
            get: Box::new(|l| Some(l.t_end)),
        },
    ];
    type PerDof = fn(&Metrics) -> &[f64];
    let per_dof: [(&str, PerDof); 6] = [
        ("iae", |m| &m.iae),
        ("miac", |m| &m.miac),
        ("max_abs_e", |m| &m.max_abs_e),
        ("margin", |m| &m.margin),
        ("chattering", |m| &m.chattering),
        ("saturation", |m| &m.saturation_fraction),
    ];
    for (name, get) in per_dof {
        for i in 0..dofs {
            out.push(Column {
                name: format!("{name}{}", i + 1),
                get: Box::new(move |l| Some(get(&l.metrics)[i])),
            });
        }
    }
    out.push(Column {
        name: "theta_hat_final".into(),
        get: Box::new(|l| l.metrics.theta_hat_final.or(l.metrics.weight_norm_final)),
    });
    out.push(Column {
        name: "zeta_final".into(),
        get: Box::new(|l| l.metrics.zeta_final),
    });
    out
}

fn dofs(lines: &[RunLine]) -> usize {
    lines.first().map_or(0, |l| l.metrics.iae.len())
}

/// runs.csv: one line per run of one ensemble, in the order given. With drawn
/// values, the member index and one column per drawn value follow the seed.
pub fn runs_csv(lines: &[RunLine]) -> String {
    let cols = columns(dofs(lines));
    let drawn: Vec<&str> = lines
        .first()
        .map_or(Vec::new(), |l| l.drawn.iter().map(|d| d.0.as_str()).collect());
    let mut out = String::from("scheme,seed");
    if !drawn.is_empty() {
        out.push_str(",member");
    }
    for name in &drawn {
        out.push(',');
        out.push_str(name);
    }
    out.push_str(",status");
    for c in &cols {
        out.push(',');
        out.push_str(&c.name);
    }
    out.push_str(",constraint_held\n");
    for l in lines {
        let _ = write!(out, "{},{}", l.scheme.name(), l.seed);
        if !drawn.is_empty() {
            let _ = write!(out, ",{}", l.member);
        }
        for (_, v) in &l.drawn {
            let _ = write!(out, ",{v}");
        }
        let _ = write!(out, ",{}", l.status.name());
        for c in &cols {
            out.push(',');
            if let Some(v) = (c.get)(l) {
                let _ = write!(out, "{v}");
            }
        }
        let _ = writeln!(out, ",{}", l.metrics.constraint_held);
    }
    out
}

/// Median, 5 and 95 % quantiles (as [`bands::quantile`]), smallest and largest of
/// a set of numbers.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Spread {
    pub median: f64,
    pub p5: f64,
    pub p95: f64,
    pub min: f64,
    pub max: f64,
    pub count: usize,
}

impl Spread {
    /// The spread of `values`; None when there are none. The median of an even
    /// count is the mean of the two middle values.
    pub fn of(values: &[f64]) -> Option<Spread> {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n == 0 {
            return None;
        }
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Spread {
            median,
            p5: bands::quantile(&v, 0.05),
            p95: bands::quantile(&v, 0.95),
            min: v[0],
            max: v[n - 1],
            count: n,
        })
    }
}

/// What a runs.csv column holds, in the words and units of the metrics table, for
/// a plant whose degrees of freedom are `dofs`; the name itself when unknown.
pub fn column_label(name: &str, dofs: &[Dof]) -> String {
    let per_dof = |stem: &str| {
        let i: usize = name.strip_prefix(stem)?.parse().ok()?;
        dofs.get(i.checked_sub(1)?)
    };
    type Label = fn(&Dof) -> String;
    let stems: [(&str, Label); 6] = [
        ("iae", |d| format!("IAE e1,{} [{}·s]", d.index, d.unit)),
        ("miac", |d| format!("MIAC {} [{}]", d.effort, d.effort_unit)),
        ("max_abs_e", |d| format!("max |e1,{}| [{}]", d.index, d.unit)),
        ("margin", |d| {
            format!("margin κ_c − max|{}| [{}]", d.symbol, d.unit)
        }),
        ("chattering", |d| {
            format!("chattering {} [{}/s]", d.effort, d.effort_unit)
        }),
        ("saturation", |d| format!("saturated fraction {}", d.effort)),
    ];
    if let Some(label) = stems.iter().find_map(|(stem, label)| per_dof(stem).map(label)) {
        return label;
    }
    match name {
        "stop_t" => "stop time [s]".into(),
        "t_end" => "t_end [s]".into(),
        "theta_hat_final" => "Θ̂ final, or ‖Ŵ‖".into(),
        "zeta_final" => "ζ final".into(),
        _ => name.into(),
    }
}

/// One line of a runs.csv, as [`read_runs`] reads it.
struct RunRow<'a> {
    scheme: Scheme,
    seed: u64,
    status: &'a str,
    /// The reported numbers, in [`columns`] order (None where a run has none).
    values: Vec<Option<f64>>,
}

/// The reported numbers' names and the lines of a runs.csv as [`runs_csv`] writes
/// it; None when `csv` is not such a file.
fn read_runs(csv: &str) -> Option<(Vec<String>, Vec<RunRow<'_>>)> {
    let mut text = csv.lines();
    let header: Vec<&str> = text.next()?.split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name);
    let dofs = header
        .iter()
        .filter(|h| h.strip_prefix("iae").is_some_and(|i| i.parse::<usize>().is_ok()))
        .count();
    let names: Vec<String> = columns(dofs).into_iter().map(|c| c.name).collect();
    let places: Vec<usize> = names.iter().map(|n| at(n)).collect::<Option<_>>()?;
    let (scheme, seed, status) = (at("scheme")?, at("seed")?, at("status")?);
    let mut rows = Vec::new();
    for line in text {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != header.len() {
            return None;
        }
        let values = places
            .iter()
            .map(|&i| match fields[i] {
                "" => Some(None),
                v => v.parse::<f64>().ok().map(Some),
            })
            .collect::<Option<_>>()?;
        rows.push(RunRow {
            scheme: Scheme::from_name(fields[scheme])?,
            seed: fields[seed].parse().ok()?,
            status: fields[status],
            values,
        });
    }
    Some((names, rows))
}

/// One scheme's runs in an ensemble: how many, how many reached the horizon, and
/// the spread of each reported number (named as runs.csv's columns) over the runs
/// that have it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SchemeSpread {
    pub scheme: Scheme,
    pub runs: usize,
    pub ran: usize,
    pub spreads: Vec<(String, Spread)>,
}

/// One run as the spreads read it: its scheme, whether it reached the horizon, and
/// its reported numbers in [`columns`] order (None where it has none).
struct Reported {
    scheme: Scheme,
    ran: bool,
    values: Vec<Option<f64>>,
}

/// Per scheme (in the schemes' order), the spread of each of its runs' reported
/// numbers (named `names`).
fn spreads_of_reported(names: &[String], runs: &[Reported]) -> Vec<SchemeSpread> {
    Scheme::ALL
        .into_iter()
        .filter_map(|scheme| {
            let of: Vec<&Reported> = runs.iter().filter(|r| r.scheme == scheme).collect();
            (!of.is_empty()).then(|| SchemeSpread {
                scheme,
                runs: of.len(),
                ran: of.iter().filter(|r| r.ran).count(),
                spreads: names
                    .iter()
                    .enumerate()
                    .filter_map(|(c, name)| {
                        let values: Vec<f64> = of.iter().filter_map(|r| r.values[c]).collect();
                        Spread::of(&values).map(|s| (name.clone(), s))
                    })
                    .collect(),
            })
        })
        .collect()
}

/// Per scheme (in the schemes' order), the spread of its runs in a runs.csv; None
/// when `csv` is not such a file.
pub fn spreads(csv: &str) -> Option<Vec<SchemeSpread>> {
    let (names, rows) = read_runs(csv)?;
    let reported: Vec<Reported> = rows
        .into_iter()
        .map(|r| Reported {
            scheme: r.scheme,
            ran: r.status == Status::Ok.name(),
            values: r.values,
        })
        .collect();
    Some(spreads_of_reported(&names, &reported))
}

/// Per scheme (in the schemes' order), the spread of its runs' `lines`: the same
/// numbers as [`spreads`] of their runs.csv, whose numbers read back to the bit.
pub fn spreads_of(lines: &[RunLine]) -> Vec<SchemeSpread> {
    let cols = columns(dofs(lines));
    let names: Vec<String> = cols.iter().map(|c| c.name.clone()).collect();
    let reported: Vec<Reported> = lines
        .iter()
        .map(|l| Reported {
            scheme: l.scheme,
            ran: l.status == Status::Ok,
            values: cols.iter().map(|c| (c.get)(l)).collect(),
        })
        .collect();
    spreads_of_reported(&names, &reported)
}

/// The summary of an ensemble from its runs.csv (as [`runs_csv`] writes it): per
/// scheme, how many runs reached the horizon, and each metric's median with its
/// range over the runs. Reading the file rather than the runs makes the summary of
/// merged shards the summary of the whole ensemble, to the byte. None when `csv`
/// is not such a file.
pub fn summary(csv: &str) -> Option<String> {
    let (_, rows) = read_runs(csv)?;
    let mut out = String::new();
    for spread in spreads(csv)? {
        let scheme = spread.scheme;
        let of: Vec<&RunRow> = rows.iter().filter(|l| l.scheme == scheme).collect();
        let seeds: Vec<u64> = of.iter().map(|l| l.seed).collect();
        let _ = writeln!(
            out,
            "{}: {} runs (seeds {}-{}), {} ran to the horizon",
            scheme.name(),
            spread.runs,
            seeds.iter().min().unwrap_or(&0),
            seeds.iter().max().unwrap_or(&0),
            spread.ran
        );
        let mut statuses: Vec<&str> = of.iter().map(|l| l.status).collect();
        statuses.sort_unstable();
        statuses.dedup();
        for name in statuses {
            let n = of.iter().filter(|l| l.status == name).count();
            let _ = writeln!(out, "  status {name}: {n}");
        }
        for (name, s) in &spread.spreads {
            let _ = writeln!(
                out,
                "  {:<16} median {:>11}  range [{}, {}]  (n = {})",
                name,
                num(s.median),
                num(s.min),
                num(s.max),
                s.count
            );
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::{runs_csv, spreads, spreads_of, Definition, RunLine, Spread};
    use crate::scenario::Scenario;
    use crate::scheme::Scheme;

    #[test]
    fn the_spreads_of_run_lines_are_those_of_their_runs_csv() {
        let mut base = Scenario::default();
        base.sim.t_f = 0.3; // long enough for the printed direct law to stop
        let ensemble = Definition {
            seeds: 3,
            first_seed: 1,
            fixed_seed: false,
            perturb: vec!["plant=10%".into()],
            draw_seed: 1,
        }
        .build(base, 10)
        .unwrap();
        let mut lines = Vec::new();
        for k in 0..3 {
            let member = ensemble.member(k).unwrap();
            for scheme in [Scheme::Direct, Scheme::Smc] {
                lines.push(RunLine::of(
                    &crate::simulate(&member.scenario, scheme).unwrap(),
                    &member,
                ));
            }
        }
        assert!(
            lines.iter().any(|l| l.status.stop_time().is_some()),
            "a stopped run is among them"
        );
        assert_eq!(Some(spreads_of(&lines)), spreads(&runs_csv(&lines)));
        // A line crosses a boundary as a value and comes back to the bit.
        let text = serde_json::to_string(&lines).unwrap();
        assert_eq!(serde_json::from_str::<Vec<RunLine>>(&text).unwrap(), lines);
    }

    #[test]
    fn a_definition_names_the_part_it_is_refused_for() {
        let def = |seeds, first_seed, perturb: &[&str]| Definition {
            seeds,
            first_seed,
            fixed_seed: false,
            perturb: perturb.iter().map(|p| p.to_string()).collect(),
            draw_seed: 1,
        };
        let refused = |d: Definition| d.build(Scenario::default(), 1000).unwrap_err();
        let e = refused(def(0, 1, &[]));
        assert_eq!(
            (e.part(), e.to_string().as_str()),
            ("seeds", "0 runs: must be between 1 and 1000")
        );
        assert_eq!(refused(def(1001, 1, &[])).part(), "seeds");
        assert_eq!(refused(def(5, u64::MAX, &[])).part(), "first_seed");
        assert_eq!(refused(def(5, 1, &["plant=0%"])).part(), "perturb");
        assert_eq!(refused(def(5, 1, &["plant=1%", "plant=2%"])).part(), "perturb");
        let ensemble = def(5, 3, &["plant=10%"])
            .build(Scenario::default(), 1000)
            .unwrap();
        assert_eq!(ensemble.size(), 5);
        assert_eq!(ensemble.member(2).unwrap().scenario.disturbance.seed, 5);
    }

    #[test]
    fn spread_takes_the_middle_of_the_sorted_values() {
        let s = Spread::of(&[3.0, 1.0, 2.0]).unwrap();
        assert_eq!((s.median, s.min, s.max, s.count), (2.0, 1.0, 3.0, 3));
        // Type-7 quantiles: (n - 1)p = 0.1 and 1.9 of the way along the sorted values.
        assert_eq!((s.p5, s.p95), (1.1, 2.9));
        let s = Spread::of(&[4.0, 1.0, 3.0, 2.0]).unwrap();
        assert_eq!(s.median, 2.5);
        assert!(Spread::of(&[]).is_none());
    }
}
