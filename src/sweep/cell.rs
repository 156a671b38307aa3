//! What a map keeps of its cells: the outcome of one run, a cell's reduction over
//! its seeds, and why a cell was not run.

use super::{Metric, Sweep};
use crate::ensemble::Spread;
use crate::scenario::{Scenario, ScenarioError};
use crate::scheme::Scheme;
use crate::sim::{Run, Status};

/// What a map keeps of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    pub ran: bool,
    pub t_end: f64,
    pub metric: f64,
}

/// Why a cell was not run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum NotAllowed {
    /// The cell's scenario breaks one of the scenario's own rules (κ_c ≤ κ_d,
    /// grids that do not line up, a value out of its range, …).
    Scenario,
    /// The scenario is valid, but the scheme is constrained and an initial error
    /// |q0,i - q_d,i(0)| is not below its bound κ_i (Assumption 3 / Lemma 7).
    InitialError,
}

impl NotAllowed {
    pub const ALL: [NotAllowed; 2] = [NotAllowed::Scenario, NotAllowed::InitialError];

    /// Why, in a few words (a map's legend: "not allowed: …").
    pub fn short(self) -> &'static str {
        match self {
            NotAllowed::Scenario => "not a valid scenario",
            NotAllowed::InitialError => "initial error ≥ its bound κ",
        }
    }
}

/// A cell refused: why, and the validation error, which names the field.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    pub why: NotAllowed,
    pub error: ScenarioError,
}

/// What a map keeps of one cell: its values on the axes, the share of its seeds
/// that ran to the end, and the medians over its seeds of t_end and the metric
/// (for status the share, for stop_time the median t_end). A cell that is not
/// allowed ran nothing: `not_allowed` says why, and `ran`, `t_end` and `metric`
/// are NaN.
///
/// Two cells are equal when they are the same to the bit (NaN equals NaN).
#[derive(Clone, Debug)]
pub struct Cell {
    pub values: Vec<f64>,
    pub ran: f64,
    pub t_end: f64,
    pub metric: f64,
    pub not_allowed: Option<NotAllowed>,
}

impl PartialEq for Cell {
    fn eq(&self, other: &Cell) -> bool {
        let bits = |c: &Cell| {
            let mut v: Vec<u64> = c.values.iter().map(|x| x.to_bits()).collect();
            v.extend([c.ran, c.t_end, c.metric].map(f64::to_bits));
            v
        };
        bits(self) == bits(other) && self.not_allowed == other.not_allowed
    }
}

impl Cell {
    /// Whether the cell ran (its scenario was allowed).
    pub fn is_allowed(&self) -> bool {
        self.not_allowed.is_none()
    }
}

impl Sweep {
    /// The scenario of cell `c` as `scheme` runs it, or why the cell is not
    /// allowed: its scenario fails validation, or the scheme is constrained and the
    /// initial error is not inside its bound.
    pub fn check(&self, c: usize, scheme: Scheme) -> Result<Scenario, Refusal> {
        let s = self.scenario(c).map_err(|error| Refusal {
            why: NotAllowed::Scenario,
            error,
        })?;
        if scheme.constrained() {
            s.validate_initial_error(scheme.name()).map_err(|error| Refusal {
                why: NotAllowed::InitialError,
                error,
            })?;
        }
        Ok(s)
    }

    /// Cell `c`, not allowed for the reason `why`.
    pub fn refused(&self, c: usize, why: NotAllowed) -> Cell {
        Cell {
            values: self.point(c),
            ran: f64::NAN,
            t_end: f64::NAN,
            metric: f64::NAN,
            not_allowed: Some(why),
        }
    }

    /// Seed `k` of a cell's scenario.
    pub fn seeded(&self, cell: &Scenario, k: u64) -> Scenario {
        let mut s = cell.clone();
        s.disturbance.seed += k;
        s
    }

    /// What a cell keeps of one of its runs.
    pub fn outcome(&self, run: &Run) -> Outcome {
        Outcome {
            ran: run.status == Status::Ok,
            t_end: run.t_end(),
            metric: self.metric.of(run),
        }
    }

    /// Cell `c` of the outcomes of its seeds, in seed order.
    pub fn cell(&self, c: usize, runs: &[Outcome]) -> Cell {
        let median = |get: &dyn Fn(&Outcome) -> f64| {
            let v: Vec<f64> = runs.iter().map(get).collect();
            Spread::of(&v).map_or(f64::NAN, |s| s.median)
        };
        let ran = runs.iter().filter(|r| r.ran).count() as f64 / runs.len().max(1) as f64;
        let t_end = median(&|r| r.t_end);
        let metric = match self.metric {
            Metric::Status => ran,
            Metric::StopTime => t_end,
            Metric::PerDof(..) => median(&|r| r.metric),
        };
        Cell {
            values: self.point(c),
            ran,
            t_end,
            metric,
            not_allowed: None,
        }
    }

    /// Runs cell `c` under `scheme`, the one way the CLI and the page do: its
    /// scenario checked (with the scheme's own precondition), each of its seeds
    /// simulated in order and their outcomes reduced. A cell that is not allowed
    /// runs nothing: it comes back refused, with the validation error that names
    /// the field.
    pub fn run_cell(&self, c: usize, scheme: Scheme) -> Result<(Cell, Option<Refusal>), SeedError> {
        let scenario = match self.check(c, scheme) {
            Ok(s) => s,
            Err(refusal) => return Ok((self.refused(c, refusal.why), Some(refusal))),
        };
        let outcomes = (0..self.seeds)
            .map(|k| {
                let s = self.seeded(&scenario, k);
                crate::simulate(&s, scheme)
                    .map(|run| self.outcome(&run))
                    .map_err(|error| SeedError {
                        seed: s.disturbance.seed,
                        error,
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok((self.cell(c, &outcomes), None))
    }
}

/// A run of a cell that could not be simulated: its noise seed, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct SeedError {
    pub seed: u64,
    pub error: ScenarioError,
}
