//! A map's axes: the scenario field (or element) each varies, read from
//! `PATH=FROM:TO:N[:log]`, and the derived `e0/kappa` axis that scales the
//! initial error against its bound.

use crate::catalog::{Dof, FieldKind, FieldSpec};
use crate::scenario::Scenario;

/// Fewest and most points of one axis.
pub const POINTS: std::ops::RangeInclusive<u64> = 2..=256;
/// The form of an axis, for error messages and help: "PATH=FROM:TO:N or
/// PATH=FROM:TO:N:log, N from 2 to 256".
pub fn syntax() -> String {
    format!(
        "PATH=FROM:TO:N or PATH=FROM:TO:N:log, N from {} to {}",
        POINTS.start(),
        POINTS.end()
    )
}

/// The name of the derived axis that sets the initial error as a fraction of its
/// bound (see [`AxisKind::ErrorFraction`]).
pub const ERROR_FRACTION: &str = "e0/kappa";
/// The field an [`ERROR_FRACTION`] axis sets: the initial position.
pub const ERROR_FRACTION_SETS: &str = "task.q0";
/// The fractions an [`ERROR_FRACTION`] axis may take.
pub const ERROR_FRACTIONS: std::ops::RangeInclusive<f64> = 0.0..=10.0;

/// A field's name in a map's field menus: its catalog label, with the degree of
/// freedom for element `index` of a per-DOF field, or "every DOF" ("every one" on
/// a plant of one) for the whole of one.
pub fn field_name(field: &FieldSpec, dofs: &[Dof], index: Option<usize>) -> String {
    match (field.per_joint, index) {
        (false, _) => field.label.into(),
        (true, Some(i)) => format!("{}, {}", field.label, dofs.get(i).map_or("", |d| d.name)),
        (true, None) => {
            let every = if dofs.len() > 1 { "DOF" } else { "one" };
            format!("{}, every {every}", field.label)
        }
    }
}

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
/// derived axis), its name on a chart, its catalog entry (for `e0/kappa`
/// task.q0, the field it sets), the element (None: every element of a per-DOF
/// field), what its values set, and the grid values.
#[derive(Clone, Debug)]
pub struct Axis {
    pub path: String,
    /// The axis's title on a chart ([`Axis::label`]).
    pub name: String,
    pub field: &'static FieldSpec,
    pub index: Option<usize>,
    pub log: bool,
    pub values: Vec<f64>,
    pub kind: AxisKind,
}

impl Axis {
    /// The scenario field whose value (whole, for a per-DOF field) the axis sets.
    pub fn sets(&self) -> &'static str {
        match self.kind {
            AxisKind::Field => self.field.path,
            AxisKind::ErrorFraction => ERROR_FRACTION_SETS,
        }
    }

    /// Reads `PATH=FROM:TO:N[:log]` against the fields of `base`: a numeric field,
    /// FROM < TO both inside its range, N points, log spacing only above 0. PATH
    /// may also be `e0/kappa` ([`AxisKind::ErrorFraction`]), FROM and TO within
    /// [`ERROR_FRACTIONS`], when the base's initial error is not zero. The error
    /// says why, without the spec.
    pub fn parse(spec: &str, base: &Scenario) -> Result<Axis, String> {
        let (path, range) = spec
            .split_once('=')
            .ok_or_else(|| format!("no '=' (write {})", syntax()))?;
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
        let unit = match index {
            Some(_) => unit,
            None => field.unit_label(base.plant.dof_names()),
        };
        let name = field_name(field, base.plant.dof_names(), index);
        Ok(Axis {
            path: path.to_string(),
            name: if unit.is_empty() {
                name
            } else {
                format!("{name} ({unit})")
            },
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
            name: format!("{ERROR_FRACTION}: initial error / its bound κ (largest over the DOFs)"),
            field,
            index: None,
            log,
            values,
            kind: AxisKind::ErrorFraction,
        })
    }

    /// The axis's name on a chart: the field's name in the map's menus and its
    /// unit ("κ_c, output bound |q| < κ_c, every DOF (rad)"), and for `e0/kappa`
    /// the path and what it is.
    pub fn label(&self) -> String {
        self.name.clone()
    }

    /// Whether the two axes set a common element (`e0/kappa` sets every element
    /// of task.q0).
    pub(super) fn overlaps(&self, other: &Axis) -> bool {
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
        .ok_or_else(|| {
            format!(
                "N = {} must be a whole number from {} to {}",
                parts[2],
                POINTS.start(),
                POINTS.end()
            )
        })?;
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
