//! The names the page and the CLI show for scenario fields: what a field holds, its
//! label, unit and allowed range. Each parameter struct keeps the entries of its
//! own fields beside it; the scenario assembles them.

use serde::Serialize;

/// How the page and the CLI name one degree of freedom of a plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Dof {
    /// In words, for titles and tables ("joint 1", "heading").
    pub name: &'static str,
    /// Its index in the paper's notation e1,i ("1", "x").
    pub index: &'static str,
    /// Its coordinate's symbol ("q1", "ψ").
    pub symbol: &'static str,
    /// The coordinate's unit ("rad", "m").
    pub unit: &'static str,
    /// The symbol of the generalised force on it ("τ1", "X").
    pub effort: &'static str,
    /// That force's unit ("N·m", "N").
    pub effort_unit: &'static str,
}

/// One end of an allowed range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum Limit {
    /// The value may equal the limit.
    Inclusive(f64),
    /// The value must stay strictly beyond the limit.
    Exclusive(f64),
}

/// What kind of value a field holds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldKind {
    Number,
    Integer,
    Bool,
    /// One of the listed names.
    Choice(&'static [&'static str]),
}

/// Description of one scenario field, for validation and for building controls.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct FieldSpec {
    /// Dotted path in the JSON (`plant.m1`); array fields hold one value per joint.
    pub path: &'static str,
    /// The group of controls it belongs to.
    pub group: &'static str,
    /// The paper's symbol alone ("k", "κ_c"), for short mentions such as a pin's
    /// "k = 16"; empty for a field without one (the output step, the seed).
    pub symbol: &'static str,
    /// The paper's symbol and meaning ("k, direct gain").
    pub label: &'static str,
    /// SI unit, empty when dimensionless; for a per-DOF field one of [`COORDINATE`],
    /// [`RATE`] or [`EFFORT`] when the unit is the plant's. Exported resolved for the
    /// plant ([`FieldSpec::unit_label`]), not as written here.
    #[serde(skip)]
    pub unit: &'static str,
    pub kind: FieldKind,
    /// Lowest allowed value (numbers only).
    pub min: Option<Limit>,
    /// Highest allowed value (numbers only).
    pub max: Option<Limit>,
    /// Whether the field is a per-joint pair.
    pub per_joint: bool,
}

/// The unit of a per-DOF field whose unit is each degree of freedom's coordinate's.
pub const COORDINATE: &str = "@coordinate";
/// … its coordinate's rate's.
pub const RATE: &str = "@rate";
/// … the generalised force's on it.
pub const EFFORT: &str = "@effort";

impl FieldSpec {
    /// The unit of element `i` on a plant whose degrees of freedom are `dofs`.
    pub fn unit_of(&self, dofs: &[Dof], i: usize) -> String {
        let Some(d) = dofs.get(i) else {
            return self.unit.into();
        };
        match self.unit {
            COORDINATE => d.unit.into(),
            RATE => format!("{}/s", d.unit),
            EFFORT => d.effort_unit.into(),
            unit => unit.into(),
        }
    }

    /// Whether `v` is an allowed value: finite, within the range, whole for an
    /// integer field.
    pub fn allows(&self, v: f64) -> bool {
        let lo = match self.min {
            Some(Limit::Inclusive(m)) => v >= m,
            Some(Limit::Exclusive(m)) => v > m,
            None => true,
        };
        let hi = match self.max {
            Some(Limit::Inclusive(m)) => v <= m,
            Some(Limit::Exclusive(m)) => v < m,
            None => true,
        };
        let whole = self.kind != FieldKind::Integer || v.fract() == 0.0;
        v.is_finite() && lo && hi && whole
    }

    /// The allowed range in words ("must be > 0 and ≤ 3.2 rad"), in `unit`.
    pub fn describe_range(&self, unit: &str) -> String {
        let lo = match self.min {
            Some(Limit::Inclusive(v)) => format!("≥ {v}"),
            Some(Limit::Exclusive(v)) => format!("> {v}"),
            None => String::new(),
        };
        let hi = match self.max {
            Some(Limit::Inclusive(v)) => format!("≤ {v}"),
            Some(Limit::Exclusive(v)) => format!("< {v}"),
            None => String::new(),
        };
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        let whole = if self.kind == FieldKind::Integer {
            "a whole number "
        } else {
            ""
        };
        format!("must be {whole}{lo} and {hi}{unit}")
    }

    /// The unit as a label shows it: one unit, or one per degree of freedom
    /// ("m, m, rad") when they differ.
    pub fn unit_label(&self, dofs: &[Dof]) -> String {
        if !self.per_joint {
            return self.unit.into();
        }
        let all: Vec<String> = (0..dofs.len()).map(|i| self.unit_of(dofs, i)).collect();
        if all.windows(2).all(|w| w[0] == w[1]) {
            all.first().cloned().unwrap_or_default()
        } else {
            all.join(", ")
        }
    }
}

/// A numeric field with its symbol (or "") and label, its unit and its range.
#[allow(clippy::too_many_arguments)]
pub const fn num(
    path: &'static str,
    group: &'static str,
    symbol: &'static str,
    label: &'static str,
    unit: &'static str,
    min: Limit,
    max: Limit,
    per_joint: bool,
) -> FieldSpec {
    FieldSpec {
        path,
        group,
        symbol,
        label,
        unit,
        kind: FieldKind::Number,
        min: Some(min),
        max: Some(max),
        per_joint,
    }
}

/// A true/false field (a switch, with no symbol of its own).
pub const fn flag(path: &'static str, group: &'static str, label: &'static str) -> FieldSpec {
    FieldSpec {
        path,
        group,
        symbol: "",
        label,
        unit: "",
        kind: FieldKind::Bool,
        min: None,
        max: None,
        per_joint: false,
    }
}

/// One number of a form beyond the scenario's (an ensemble's runs, a map's points),
/// as the page reads and checks it: its name in the form's definition, its label,
/// its range and unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FormField {
    pub name: &'static str,
    pub label: &'static str,
    pub min: f64,
    pub max: f64,
    /// Whether only whole numbers are allowed.
    pub integer: bool,
    /// The unit the form shows after the number, empty when none.
    pub unit: &'static str,
}

/// A choice of a form's menu: its name in the definition and its words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Choice {
    pub name: &'static str,
    pub label: &'static str,
}
