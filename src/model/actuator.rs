//! The actuator between command and plant: hard saturation, eq. (2), or its smooth
//! Gaussian-error-function model, eq. (3).

use serde::{Deserialize, Serialize};

use super::Vector;
use crate::catalog::{num, FieldKind, FieldSpec, Limit::Exclusive as Gt, Limit::Inclusive as Ge, EFFORT};

/// Which actuator model turns the command τ_c into the applied torque τ.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorModel {
    /// τ_i = clamp(τ_c,i, -τ_m,i, τ_m,i), eq. (2) as read in model spec §7.
    #[default]
    Saturation,
    /// ξ_i = τ_m,i erf(√π τ_c,i / (2 τ_m,i)), eq. (3).
    Erf,
}

impl ActuatorModel {
    /// The names the field takes, in the order of the variants (as serde writes them).
    pub const NAMES: &'static [&'static str] = &["saturation", "erf"];
}

/// Actuator settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Actuator {
    /// Torque limits τ_m,i in N·m, one per degree of freedom ([25, 25]).
    pub tau_m: Vec<f64>,
    /// The actuator model (`saturation`).
    pub model: ActuatorModel,
}

impl Default for Actuator {
    fn default() -> Self {
        Self {
            tau_m: vec![25.0, 25.0],
            model: ActuatorModel::Saturation,
        }
    }
}

impl Actuator {
    /// The torque the plant receives for the command `tau_c`.
    pub fn apply<const N: usize>(&self, tau_c: &Vector<N>) -> Vector<N> {
        Vector::<N>::from_fn(|i, _| {
            let (c, m) = (tau_c[i], self.tau_m[i]);
            match self.model {
                ActuatorModel::Saturation => c.clamp(-m, m),
                ActuatorModel::Erf => m * libm::erf(core::f64::consts::PI.sqrt() * c / (2.0 * m)),
            }
        })
    }

    /// Whether the command to joint `i` is at or beyond its limit.
    pub fn saturated<const N: usize>(&self, tau_c: &Vector<N>, i: usize) -> bool {
        tau_c[i].abs() >= self.tau_m[i]
    }
}

/// The control group of these fields on the page.
const GROUP: &str = "Plant and actuator";

impl Actuator {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "actuator.tau_m",
            GROUP,
            "τ_m",
            "τ_m, force or torque limit",
            EFFORT,
            Gt(0.0),
            Ge(1e4),
            true,
        ),
        FieldSpec {
            path: "actuator.model",
            group: GROUP,
            symbol: "",
            label: "actuator model",
            unit: "",
            kind: FieldKind::Choice(ActuatorModel::NAMES),
            min: None,
            max: None,
            per_joint: false,
        },
    ];
}
