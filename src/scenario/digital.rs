//! The `digital` group of a scenario: how the controller is implemented on a
//! computer (sampling period, computation delay, encoder, measured rate, DAC), with
//! its fields' names and ranges. `sim::digital` runs it.

use serde::{Deserialize, Serialize};

use crate::catalog::{num, FieldKind, FieldSpec, Limit::Inclusive as Ge};

/// How the controller measures q̇.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RateMeasure {
    /// The true q̇ at the sample.
    #[default]
    Exact,
    /// (q_k − q_{k−1}) / T_s of the measured q, as a drive without a tachometer
    /// computes it (0 at the first sample).
    Difference,
}

impl RateMeasure {
    pub const NAMES: &'static [&'static str] = &["exact", "difference"];
}

/// The `digital` group: how the controller is implemented on a computer. All zero
/// (the default) is the continuous-time controller of the paper.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DigitalParams {
    /// Sampling period T_s in s; 0 runs the controller in continuous time (0).
    pub ts: f64,
    /// Computation delay in samples: 0, or 1 (the command computed at t_k is
    /// applied from t_{k+1}; zero torque before the first) (0).
    pub delay: u32,
    /// Encoder counts per revolution: q is measured in steps of 2π / q_counts (in
    /// each coordinate's unit); 0 measures it exactly (0).
    pub q_counts: u64,
    /// How q̇ is measured (exact).
    pub dq: RateMeasure,
    /// Resolution of the torque DAC in bits over ±τ_m: steps of τ_m / 2^(bits−1);
    /// 0 applies the torque exactly (0).
    pub tau_bits: u32,
}

impl DigitalParams {
    /// Whether the controller runs in continuous time (every field at its default).
    pub fn is_off(&self) -> bool {
        *self == DigitalParams::default()
    }

    /// Plant steps per sample and the step h = T_s / steps ≤ dt: a sample shorter
    /// than dt is one step.
    pub fn plant_steps(&self, dt: f64) -> u64 {
        ((self.ts / dt).round() as u64).max(1)
    }
}

/// The control group of these fields on the page.
const GROUP: &str = "Digital implementation";

impl DigitalParams {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "digital.ts",
            GROUP,
            "T_s",
            "T_s, sampling period (0: continuous time)",
            "s",
            Ge(0.0),
            Ge(1.0),
            false,
        ),
        FieldSpec {
            path: "digital.delay",
            group: GROUP,
            symbol: "",
            label: "computation delay in samples",
            unit: "",
            kind: FieldKind::Integer,
            min: Some(Ge(0.0)),
            max: Some(Ge(1.0)),
            per_joint: false,
        },
        FieldSpec {
            path: "digital.q_counts",
            group: GROUP,
            symbol: "",
            label: "encoder counts per revolution (0: exact q)",
            unit: "",
            kind: FieldKind::Integer,
            min: Some(Ge(0.0)),
            max: Some(Ge(4294967296.0)),
            per_joint: false,
        },
        FieldSpec {
            path: "digital.dq",
            group: GROUP,
            symbol: "",
            label: "measured q̇",
            unit: "",
            kind: FieldKind::Choice(RateMeasure::NAMES),
            min: None,
            max: None,
            per_joint: false,
        },
        FieldSpec {
            path: "digital.tau_bits",
            group: GROUP,
            symbol: "",
            label: "torque DAC bits over ±τ_m (0: exact)",
            unit: "",
            kind: FieldKind::Integer,
            min: Some(Ge(0.0)),
            max: Some(Ge(32.0)),
            per_joint: false,
        },
    ];
}
