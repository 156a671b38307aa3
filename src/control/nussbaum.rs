//! Nussbaum gain functions (paper Definition 1 and Section II-B).

use crate::catalog::{num, FieldKind, FieldSpec, Limit::Inclusive as Ge};
use serde::{Deserialize, Serialize};

/// A Nussbaum function N(ζ).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Nussbaum {
    /// N(ζ) = ζ² cos ζ, the paper's choice.
    #[default]
    Zeta2Cos,
    /// N(ζ) = ζ² sin ζ.
    Zeta2Sin,
    /// N(ζ) = exp(ζ²) cos(π ζ / 2).
    ExpCos,
}

impl Nussbaum {
    /// The names the field takes, in the order of the variants (as serde writes them).
    pub const NAMES: &'static [&'static str] = &["zeta2_cos", "zeta2_sin", "exp_cos"];

    /// N(ζ).
    pub fn value(self, zeta: f64) -> f64 {
        match self {
            Nussbaum::Zeta2Cos => zeta * zeta * libm::cos(zeta),
            Nussbaum::Zeta2Sin => zeta * zeta * libm::sin(zeta),
            Nussbaum::ExpCos => libm::exp(zeta * zeta) * libm::cos(core::f64::consts::FRAC_PI_2 * zeta),
        }
    }

    /// The formula, for labels.
    pub fn formula(self) -> &'static str {
        match self {
            Nussbaum::Zeta2Cos => "ζ² cos ζ",
            Nussbaum::Zeta2Sin => "ζ² sin ζ",
            Nussbaum::ExpCos => "exp(ζ²) cos(πζ/2)",
        }
    }
}

/// Nussbaum settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NussbaumParams {
    /// The function N (`zeta2_cos`).
    pub function: Nussbaum,
    /// Initial value ζ(0) (0.1).
    pub zeta0: f64,
}

impl Default for NussbaumParams {
    fn default() -> Self {
        Self {
            function: Nussbaum::Zeta2Cos,
            zeta0: 0.1,
        }
    }
}

/// The control group of these fields on the page.
const GROUP: &str = "Nussbaum gain";

impl NussbaumParams {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        FieldSpec {
            path: "nussbaum.function",
            group: GROUP,
            symbol: "N(ζ)",
            label: "N(ζ), Nussbaum function",
            unit: "",
            kind: FieldKind::Choice(Nussbaum::NAMES),
            min: None,
            max: None,
            per_joint: false,
        },
        num(
            "nussbaum.zeta0",
            GROUP,
            "ζ(0)",
            "ζ(0), initial Nussbaum variable",
            "",
            Ge(-1e3),
            Ge(1e3),
            false,
        ),
    ];
}
