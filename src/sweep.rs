//! Parameter maps: one scheme over a grid of one or two scenario fields, one
//! outcome per cell. A cell's scenario is the base with the field set to the
//! cell's value, exactly as a config file setting it reads; with K seeds, seed k
//! (from 0) of a cell takes the noise seed of the cell's scenario + k. The cells
//! are plain scenarios, so any caller can map them over cores. A cell whose
//! scenario is not allowed (it fails validation, or puts a constrained scheme's
//! initial error outside its bound) is not run: it is kept as [`NotAllowed`].

use std::fmt::Write;

use crate::catalog::{FieldKind, FieldSpec};
use crate::ensemble::Spread;
use crate::scenario::{Scenario, ScenarioError};
use crate::scheme::Scheme;
use crate::sim::{Run, Status};

/// Fewest and most points of one axis.
pub const POINTS: std::ops::RangeInclusive<u64> = 2..=256;
/// Most seeds per cell.
pub const MAX_SEEDS: u64 = 1000;
/// The form of an axis, for error messages and help.
pub const SYNTAX: &str = "PATH=FROM:TO:N or PATH=FROM:TO:N:log, N from 2 to 256";

/// The name of the derived axis that sets the initial error as a fraction of its
/// bound (see [`AxisKind::ErrorFraction`]).
pub const ERROR_FRACTION: &str = "e0/kappa";
/// The fractions an [`ERROR_FRACTION`] axis may take.
pub const ERROR_FRACTIONS: std::ops::RangeInclusive<f64> = 0.0..=10.0;

/// What an axis's values set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxisKind {
    /// The field (or its element) takes the value.
    Field,
    /// `e0/kappa`: the initial error as a fraction f of its bound. With e = q0 -
    /// q_d(0) the base scenario's initial error, κ_i = κ_c,i - κ_d,i the cell's
    /// bounds (after the other axis is set) and r = max_i |e_i| / κ_i, the cell's
    /// q0 is q_d(0) + (f / r) e: the base's initial error, in its direction,
    /// scaled so that its largest ratio to its bound, max_i |e1,i(0)| / κ_i, is f.
    /// A constrained scheme may start from f < 1 only (Assumption 3).
    ErrorFraction,
}

/// One varied field: its path as written (`task.q0[0]`, or `e0/kappa` for the
/// derived axis), its catalog entry (for `e0/kappa` task.q0, the field it
/// sets), the element (None: every element of a per-DOF field), what its values
/// set, and the grid values.
#[derive(Clone, Debug)]
pub struct Axis {
    pub path: String,
    pub field: &'static FieldSpec,
    pub index: Option<usize>,
    pub log: bool,
    pub values: Vec<f64>,
    pub kind: AxisKind,
}

impl Axis {
    /// Reads `PATH=FROM:TO:N[:log]` against the fields of `base`: a numeric field,
    /// FROM < TO both inside its range, N points, log spacing only above 0. PATH
    /// may also be `e0/kappa` ([`AxisKind::ErrorFraction`]), FROM and TO within
    /// [`ERROR_FRACTIONS`], when the base's initial error is not zero. The error
    /// says why, without the spec.
    pub fn parse(spec: &str, base: &Scenario) -> Result<Axis, String> {
        let (path, range) = spec
            .split_once('=')
            .ok_or_else(|| format!("no '=' (write {SYNTAX})"))?;
        let path = path.trim();
        if path == ERROR_FRACTION {
            return Self::error_fraction(range, base);
        }
        let (name, index) = match path.split_once('[') {
            Some((name, rest)) => {
                let i = rest
                    .strip_suffix(']')
                    .and_then(|i| i.parse::<usize>().ok())
                    .ok_or_else(|| format!("{path}: write an element as PATH[i], i from 0"))?;
                (name, Some(i))
            }
            None => (path, None),
        };
        let field = base
            .fields()
            .find(|f| f.path == name)
            .ok_or_else(|| format!("unknown field {name:?} (els scenario prints the fields)"))?;
        if !matches!(field.kind, FieldKind::Number | FieldKind::Integer) {
            return Err(format!("{name} is not a numeric field"));
        }
        match index {
            Some(_) if !field.per_joint => return Err(format!("{name} has no elements")),
            Some(i) if i >= base.dofs() => {
                return Err(format!(
                    "{path}: the plant has {} degrees of freedom, elements 0 to {}",
                    base.dofs(),
                    base.dofs() - 1
                ))
            }
            _ => {}
        }
        let (from, to, values, log) = grid(range)?;
        let unit = field.unit_of(base.plant.dof_names(), index.unwrap_or(0));
        for v in [from, to] {
            if !field.allows(v) {
                return Err(format!(
                    "{name} = {v} is outside its range: {}",
                    field.describe_range(&unit)
                ));
            }
        }
        if let Some(v) = values.iter().find(|&&v| !field.allows(v)) {
            return Err(format!(
                "{name} = {v}, a point of the grid, is not allowed: {}",
                field.describe_range(&unit)
            ));
        }
        Ok(Axis {
            path: path.to_string(),
            field,
            index,
            log,
            values,
            kind: AxisKind::Field,
        })
    }

    /// The `e0/kappa` axis over `range`.
    fn error_fraction(range: &str, base: &Scenario) -> Result<Axis, String> {
        let (from, to, values, log) = grid(range)?;
        let (lo, hi) = (*ERROR_FRACTIONS.start(), *ERROR_FRACTIONS.end());
        for v in [from, to] {
            if !ERROR_FRACTIONS.contains(&v) {
                return Err(format!(
                    "{ERROR_FRACTION} = {v} is outside its range: must be ≥ {lo} and ≤ {hi} (a fraction of the bound κ)"
                ));
            }
        }
        if base.initial_error().iter().all(|&e| e == 0.0) {
            return Err(format!(
                "{ERROR_FRACTION} scales the scenario's initial error q0 - q_d(0), which is zero: set task.q0 off the reference's start {:?}",
                base.reference_start()
            ));
        }
        let field = base
            .fields()
            .find(|f| f.path == "task.q0")
            .ok_or_else(|| format!("{ERROR_FRACTION}: the scenario has no task.q0"))?;
        Ok(Axis {
            path: ERROR_FRACTION.into(),
            field,
            index: None,
            log,
            values,
            kind: AxisKind::ErrorFraction,
        })
    }

    /// The axis's name on a chart: the path, and for `e0/kappa` what it is.
    pub fn label(&self) -> String {
        match self.kind {
            AxisKind::Field => self.path.clone(),
            AxisKind::ErrorFraction => {
                format!("{ERROR_FRACTION}: initial error / its bound κ (largest over the DOFs)")
            }
        }
    }

    /// Whether the two axes set a common element (`e0/kappa` sets every element
    /// of task.q0).
    fn overlaps(&self, other: &Axis) -> bool {
        self.field.path == other.field.path
            && (self.index.is_none() || other.index.is_none() || self.index == other.index)
    }
}

/// Reads `FROM:TO:N[:log]`: FROM < TO, N points from [`POINTS`], log spacing only
/// above 0; FROM, TO, the points (the ends exact) and whether they are log-spaced.
fn grid(range: &str) -> Result<(f64, f64, Vec<f64>, bool), String> {
    let parts: Vec<&str> = range.split(':').map(str::trim).collect();
    let log = match parts[..] {
        [_, _, _] => false,
        [_, _, _, "log"] => true,
        _ => return Err(format!("the range {range:?} is not FROM:TO:N or FROM:TO:N:log")),
    };
    let number = |text: &str| {
        text.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{text:?} is not a finite number"))
    };
    let (from, to) = (number(parts[0])?, number(parts[1])?);
    let n: u64 = parts[2]
        .parse()
        .ok()
        .filter(|n| POINTS.contains(n))
        .ok_or_else(|| format!("N = {} must be a whole number from 2 to 256", parts[2]))?;
    if from >= to {
        return Err(format!("FROM = {from} must be below TO = {to}"));
    }
    if log && from <= 0.0 {
        return Err(format!("log spacing needs FROM > 0, not {from}"));
    }
    let last = (n - 1) as f64;
    let values: Vec<f64> = (0..n)
        .map(|i| match i {
            0 => from,
            i if i == n - 1 => to,
            i if log => from * (to / from).powf(i as f64 / last),
            i => from + (to - from) * (i as f64 / last),
        })
        .collect();
    Ok((from, to, values, log))
}

/// The outcome a map shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// 1 when the run reached the horizon, else 0 (a cell: the share of its seeds).
    Status,
    /// The time the run ended, t_f when it ran to the end.
    StopTime,
    /// A per-DOF metric: one element, or all of them reduced as [`PerDof::reduce`].
    PerDof(PerDof, Option<usize>),
}

/// The per-DOF metrics a map can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PerDof {
    Iae,
    Miac,
    MaxE1,
    Margin,
    Chattering,
}

impl PerDof {
    const ALL: [PerDof; 5] = [
        PerDof::Iae,
        PerDof::Miac,
        PerDof::MaxE1,
        PerDof::Margin,
        PerDof::Chattering,
    ];

    fn name(self) -> &'static str {
        match self {
            PerDof::Iae => "iae",
            PerDof::Miac => "miac",
            PerDof::MaxE1 => "max_e1",
            PerDof::Margin => "margin",
            PerDof::Chattering => "chattering",
        }
    }

    fn values(self, run: &Run) -> &[f64] {
        let m = &run.metrics;
        match self {
            PerDof::Iae => &m.iae,
            PerDof::Miac => &m.miac,
            PerDof::MaxE1 => &m.max_abs_e,
            PerDof::Margin => &m.margin,
            PerDof::Chattering => &m.chattering,
        }
    }

    /// All degrees of freedom in one number: the sum of the integrals (IAE, MIAC,
    /// chattering), the largest |e1|, the smallest margin.
    fn reduce(self, v: &[f64]) -> f64 {
        match self {
            PerDof::MaxE1 => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            PerDof::Margin => v.iter().copied().fold(f64::INFINITY, f64::min),
            _ => v.iter().sum(),
        }
    }
}

/// The metric names, for error messages and help.
pub const METRICS: &str = "status, stop_time, iae, miac, max_e1, margin, chattering (all DOFs: the sums of iae, miac and chattering, the largest max_e1, the smallest margin), or one DOF as iae1, miac2, max_e1_1, margin1, chattering2";

impl Metric {
    /// Reads a metric name for a plant with `dofs` degrees of freedom.
    pub fn parse(name: &str, dofs: usize) -> Result<Metric, String> {
        match name {
            "status" => return Ok(Metric::Status),
            "stop_time" => return Ok(Metric::StopTime),
            _ => {}
        }
        for m in PerDof::ALL {
            let Some(rest) = name.strip_prefix(m.name()) else {
                continue;
            };
            if rest.is_empty() {
                return Ok(Metric::PerDof(m, None));
            }
            let digits = if m == PerDof::MaxE1 {
                rest.strip_prefix('_')
            } else {
                Some(rest)
            };
            if let Some(i) = digits.and_then(|d| d.parse::<usize>().ok()) {
                if (1..=dofs).contains(&i) {
                    return Ok(Metric::PerDof(m, Some(i - 1)));
                }
                return Err(format!("{name}: the plant has degrees of freedom 1 to {dofs}"));
            }
        }
        Err(format!("unknown metric {name:?}; choose {METRICS}"))
    }

    /// The name as given to `--metric` and as the column of grid.csv.
    pub fn name(self) -> String {
        match self {
            Metric::Status => "status".into(),
            Metric::StopTime => "stop_time".into(),
            Metric::PerDof(PerDof::MaxE1, Some(i)) => format!("max_e1_{}", i + 1),
            Metric::PerDof(m, Some(i)) => format!("{}{}", m.name(), i + 1),
            Metric::PerDof(m, None) => m.name().into(),
        }
    }

    /// What a cell of a map over `seeds` seeds shows, in words.
    pub fn describe(self, seeds: u64) -> String {
        let what = match self {
            Metric::Status if seeds == 1 => return "ran to the end".into(),
            Metric::Status => return format!("share of {seeds} seeds that ran to the end"),
            Metric::StopTime => "t_end [s]".into(),
            Metric::PerDof(m, None) => format!(
                "{}, {} over the DOFs",
                m.name(),
                match m {
                    PerDof::MaxE1 => "largest",
                    PerDof::Margin => "smallest",
                    _ => "sum",
                }
            ),
            m => m.name(),
        };
        if seeds == 1 {
            what
        } else {
            format!("{what}, median of {seeds} seeds")
        }
    }

    /// The metric of one run.
    pub fn of(self, run: &Run) -> f64 {
        match self {
            Metric::Status => f64::from(u8::from(run.status == Status::Ok)),
            Metric::StopTime => run.t_end(),
            Metric::PerDof(m, Some(i)) => m.values(run)[i],
            Metric::PerDof(m, None) => m.reduce(m.values(run)),
        }
    }

    /// Whether grid.csv has a column of its own for it (status and stop_time are
    /// the `ran` and `t_end` columns).
    fn has_column(self) -> bool {
        matches!(self, Metric::PerDof(..))
    }
}

/// Why a map's definition was refused: its axes, or its seeds.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SweepError {
    #[error("{0}")]
    Axes(String),
    #[error("{0}")]
    Seeds(String),
}

/// A map's definition: the base scenario, one or two axes, the metric and the
/// seeds per cell.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub base: Scenario,
    pub axes: Vec<Axis>,
    pub metric: Metric,
    pub seeds: u64,
}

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
    /// Checks the definition: one or two axes on different elements, 1 to
    /// [`MAX_SEEDS`] seeds whose noise seeds stay below `u64::MAX`.
    pub fn new(base: Scenario, axes: Vec<Axis>, metric: Metric, seeds: u64) -> Result<Sweep, SweepError> {
        if !(1..=2).contains(&axes.len()) {
            return Err(SweepError::Axes(format!(
                "a map takes one or two fields, not {}",
                axes.len()
            )));
        }
        if axes.len() == 2 && axes[0].overlaps(&axes[1]) {
            return Err(SweepError::Axes(format!(
                "{} and {} set the same value",
                axes[0].path, axes[1].path
            )));
        }
        if !(1..=MAX_SEEDS).contains(&seeds) || base.disturbance.seed.checked_add(seeds - 1).is_none() {
            return Err(SweepError::Seeds(format!(
                "{seeds} seeds: must be between 1 and {MAX_SEEDS}, the noise seeds {} + k within {}",
                base.disturbance.seed,
                u64::MAX
            )));
        }
        Ok(Sweep {
            base,
            axes,
            metric,
            seeds,
        })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Always false: every axis has at least two points.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The axis values of cell `c`; the first axis varies slowest.
    pub fn point(&self, c: usize) -> Vec<f64> {
        match &self.axes[..] {
            [x] => vec![x.values[c]],
            [x, y] => vec![x.values[c / y.values.len()], y.values[c % y.values.len()]],
            _ => Vec::new(),
        }
    }

    /// The scenario of cell `c` with seed 0 (the base's noise seed): the base with
    /// each axis's field (every element of a per-DOF field without an index) set,
    /// validated.
    pub fn scenario(&self, c: usize) -> Result<Scenario, ScenarioError> {
        self.scenario_at(&self.point(c))
    }

    /// The scenario at the axis values `point`, validated.
    fn scenario_at(&self, point: &[f64]) -> Result<Scenario, ScenarioError> {
        let s = self.unchecked_at(point)?;
        s.validate()?;
        Ok(s)
    }

    /// The fields cell `c` sets, each whole (every element of a per-DOF field) as
    /// its cell's scenario holds it, in axis order: what loading the cell into a
    /// view changes. The scenario need not be valid.
    pub fn fields_of(&self, c: usize) -> Result<Vec<(&'static str, serde_json::Value)>, ScenarioError> {
        let tree =
            serde_json::to_value(self.unchecked_at(&self.point(c))?).expect("a scenario always serialises");
        let mut out: Vec<(&'static str, serde_json::Value)> = Vec::new();
        for axis in &self.axes {
            let path = match axis.kind {
                AxisKind::Field => axis.field.path,
                AxisKind::ErrorFraction => "task.q0",
            };
            if out.iter().all(|(p, _)| *p != path) {
                let value = tree
                    .pointer(&format!("/{}", path.replace('.', "/")))
                    .cloned()
                    .unwrap_or_default();
                out.push((path, value));
            }
        }
        Ok(out)
    }

    /// The scenario at the axis values `point`, not validated: the fields set
    /// first, then an `e0/kappa` axis's q0 from the bounds they leave.
    fn unchecked_at(&self, point: &[f64]) -> Result<Scenario, ScenarioError> {
        let mut tree = serde_json::to_value(&self.base).expect("a scenario always serialises");
        for (axis, &v) in self.axes.iter().zip(point) {
            if axis.kind != AxisKind::Field {
                continue;
            }
            let pointer = format!("/{}", axis.field.path.replace('.', "/"));
            match (tree.pointer_mut(&pointer), axis.index) {
                (Some(serde_json::Value::Array(items)), Some(i)) => items[i] = v.into(),
                (Some(serde_json::Value::Array(items)), None) => items.iter_mut().for_each(|x| *x = v.into()),
                (Some(slot), _) => *slot = v.into(),
                (None, _) => {}
            }
        }
        let mut s: Scenario = serde_json::from_value(tree).map_err(|e| ScenarioError::Parse {
            field: "scenario".into(),
            message: e.to_string(),
        })?;
        for (axis, &f) in self.axes.iter().zip(point) {
            if axis.kind == AxisKind::ErrorFraction {
                let e = self.base.initial_error();
                let kappa = s.task.kappa();
                let r = e.iter().zip(&kappa).map(|(e, k)| e.abs() / k).fold(0.0, f64::max);
                // Without a positive bound the scenario is refused below.
                if r.is_finite() && r > 0.0 {
                    let qd0 = s.reference_start();
                    s.task.q0 = qd0.iter().zip(&e).map(|(q, e)| q + f / r * e).collect();
                }
            }
        }
        Ok(s)
    }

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

    /// The header of grid.csv: the axis paths, `ran`, `t_end` and the metric's
    /// column (none for status and stop_time).
    pub fn header(&self) -> String {
        let mut out: Vec<String> = self.axes.iter().map(|a| a.path.clone()).collect();
        out.extend(["ran".into(), "t_end".into()]);
        if self.metric.has_column() {
            out.push(self.metric.name());
        }
        out.join(",") + "\n"
    }

    /// The line of `cell` in grid.csv. A cell that is not allowed has its values
    /// and empty `ran`, `t_end` and metric fields.
    pub fn line(&self, cell: &Cell) -> String {
        let mut out = String::new();
        for v in &cell.values {
            let _ = write!(out, "{v},");
        }
        if cell.is_allowed() {
            let _ = write!(out, "{},{}", cell.ran, cell.t_end);
            if self.metric.has_column() {
                let _ = write!(out, ",{}", cell.metric);
            }
        } else {
            out.push(',');
            if self.metric.has_column() {
                out.push(',');
            }
        }
        out.push('\n');
        out
    }

    /// Reads back a line [`Sweep::line`] wrote: the same cell, to the bit. For a
    /// cell that is not allowed the line holds no reason: it is the scenario's own
    /// rules when the scenario at those values fails validation, else (the scheme
    /// being constrained) the initial error.
    pub fn parse_line(&self, line: &str) -> Option<Cell> {
        let fields: Vec<&str> = line.split(',').collect();
        let n = self.axes.len();
        let want = n + 2 + usize::from(self.metric.has_column());
        if fields.len() != want {
            return None;
        }
        let number = |f: &str| f.parse::<f64>().ok();
        let values: Vec<f64> = fields[..n].iter().map(|f| number(f)).collect::<Option<_>>()?;
        if fields[n..].iter().all(|f| f.is_empty()) {
            let why = match self.scenario_at(&values) {
                Ok(_) => NotAllowed::InitialError,
                Err(_) => NotAllowed::Scenario,
            };
            return Some(Cell {
                values,
                ran: f64::NAN,
                t_end: f64::NAN,
                metric: f64::NAN,
                not_allowed: Some(why),
            });
        }
        let rest: Vec<f64> = fields[n..].iter().map(|f| number(f)).collect::<Option<_>>()?;
        Some(Cell {
            values,
            ran: rest[0],
            t_end: rest[1],
            metric: match self.metric {
                Metric::Status => rest[0],
                Metric::StopTime => rest[1],
                Metric::PerDof(..) => rest[2],
            },
            not_allowed: None,
        })
    }
}

/// The cells of an `nx` × `ny` grid (cell i·ny + j, as [`Sweep::point`] counts) in
/// the order a map fills in best: every s-th point of each axis first, s the largest
/// power of two that leaves at least two points on the longer axis, then the new
/// cells of every s/2-th point, and so on down to every cell. Each of these lattices
/// is a full picture of the map ([`levels`] counts them).
pub fn coarse_to_fine(nx: usize, ny: usize) -> Vec<usize> {
    let mut step = coarsest_step(nx, ny);
    let mut taken = vec![false; nx * ny];
    let mut order = Vec::with_capacity(nx * ny);
    loop {
        for i in (0..nx).step_by(step) {
            for j in (0..ny).step_by(step) {
                let c = i * ny + j;
                if !taken[c] {
                    taken[c] = true;
                    order.push(c);
                }
            }
        }
        if step == 1 {
            return order;
        }
        step /= 2;
    }
}

/// Every how many points of each axis the first picture of [`coarse_to_fine`] takes.
fn coarsest_step(nx: usize, ny: usize) -> usize {
    let mut step = 1;
    while step * 2 * 2 <= nx.max(ny) {
        step *= 2;
    }
    step
}

/// How many of [`coarse_to_fine`]'s cells make each of its pictures, coarsest
/// first: the last is every cell.
pub fn levels(nx: usize, ny: usize) -> Vec<usize> {
    let mut step = coarsest_step(nx, ny);
    let mut out = Vec::new();
    loop {
        out.push(nx.div_ceil(step) * ny.div_ceil(step));
        if step == 1 {
            return out;
        }
        step /= 2;
    }
}

/// The finished cell that stands for cell `c` of an `nx` × `ny` grid while the map
/// fills in: `c` itself when `done`, else the cell at the lower corner of the
/// smallest coarser block of [`coarse_to_fine`] that holds `c` and is done.
pub fn stand_in(c: usize, ny: usize, done: &[bool]) -> Option<usize> {
    let (i, j) = (c / ny, c % ny);
    let mut step = 1;
    while step <= done.len() {
        let corner = (i - i % step) * ny + (j - j % step);
        if done.get(corner).copied().unwrap_or(false) {
            return Some(corner);
        }
        step *= 2;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_fills_coarse_cells_first_and_every_cell_once() {
        let order = coarse_to_fine(32, 32);
        // A 2 × 2 lattice first, then 4 × 4, 8 × 8, 16 × 16, 32 × 32.
        assert_eq!(levels(32, 32), vec![4, 16, 64, 256, 1024]);
        assert_eq!(&order[..4], &[0, 16, 16 * 32, 16 * 32 + 16]);
        assert_eq!(order[4], 8);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..1024).collect::<Vec<_>>());
        for (level, step) in [(16, 8), (64, 4), (256, 2)] {
            assert!(order[..level]
                .iter()
                .all(|&c| (c / 32) % step == 0 && (c % 32) % step == 0));
        }
        // One axis, and grids too small to coarsen.
        assert_eq!(coarse_to_fine(9, 1)[..3], [0, 4, 8]);
        assert_eq!(levels(9, 1), vec![3, 5, 9]);
        assert_eq!(coarse_to_fine(3, 2), vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(levels(3, 2), vec![6]);
    }

    #[test]
    fn an_unfinished_cell_stands_in_for_by_its_coarse_block_corner() {
        let mut done = vec![false; 64];
        assert_eq!(stand_in(9, 8, &done), None);
        done[0] = true;
        assert_eq!(stand_in(9, 8, &done), Some(0));
        done[2 * 8 + 2] = true;
        // Cell (3, 3): its 2-block corner (2, 2) is done.
        assert_eq!(stand_in(3 * 8 + 3, 8, &done), Some(2 * 8 + 2));
        done[3 * 8 + 3] = true;
        assert_eq!(stand_in(3 * 8 + 3, 8, &done), Some(3 * 8 + 3));
    }
}
