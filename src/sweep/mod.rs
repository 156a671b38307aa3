//! Parameter maps: one scheme over a grid of one or two scenario fields, one
//! outcome per cell. A cell's scenario is the base with the field set to the
//! cell's value, exactly as a config file setting it reads; with K seeds, seed k
//! (from 0) of a cell takes the noise seed of the cell's scenario + k. The cells
//! are plain scenarios, so any caller can map them over cores. A cell whose
//! scenario is not allowed (it fails validation, or puts a constrained scheme's
//! initial error outside its bound) is not run: it is kept as [`NotAllowed`].
//!
//! This module holds the map's definition ([`Sweep`]) and the scenario of each
//! cell; `axis` reads the varied fields, `metric` the outcome a map shows, `cell`
//! what a map keeps of its cells, `csv` grid.csv, and `order` the order in which
//! a map fills in.

mod axis;
mod cell;
mod csv;
mod metric;
mod order;

pub use axis::{
    field_name, syntax, Axis, AxisKind, ERROR_FRACTION, ERROR_FRACTIONS, ERROR_FRACTION_SETS, POINTS,
};
pub use cell::{Cell, NotAllowed, Outcome, Refusal, SeedError};
pub use metric::{Metric, PerDof, MENU, METRICS};
pub use order::{coarse_to_fine, levels, stand_in};

use crate::scenario::{Scenario, ScenarioError};

/// Most seeds per cell.
pub const MAX_SEEDS: u64 = 1000;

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
            let path = axis.sets();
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
}
