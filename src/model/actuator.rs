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

    /// d(applied)/d(commanded) for component `i` at the command `tau_c`: 1 inside
    /// the saturation and 0 beyond it, or the erf model's exp(-(√π c / 2τ_m)²).
    pub fn slope<const N: usize>(&self, tau_c: &Vector<N>, i: usize) -> f64 {
        let (c, m) = (tau_c[i], self.tau_m[i]);
        match self.model {
            ActuatorModel::Saturation => {
                if c.abs() < m {
                    1.0
                } else {
                    0.0
                }
            }
            ActuatorModel::Erf => {
                let x = core::f64::consts::PI.sqrt() * c / (2.0 * m);
                libm::exp(-x * x)
            }
        }
    }

    /// The command that makes component `i` apply the torque `tau`, when one does
    /// (|tau| < τ_m): the inverse of [`Actuator::apply`].
    pub fn command_for(&self, tau: f64, i: usize) -> Option<f64> {
        let m = self.tau_m[i];
        if tau.is_nan() || tau.abs() >= m {
            return None;
        }
        match self.model {
            ActuatorModel::Saturation => Some(tau),
            ActuatorModel::Erf => {
                // m erf(k c) is increasing and concave on the side of tau's sign:
                // Newton's method from 0 climbs to the root without overshooting.
                let k = core::f64::consts::PI.sqrt() / (2.0 * m);
                let (target, mut c) = (tau.abs(), 0.0_f64);
                for _ in 0..100 {
                    let f = m * libm::erf(k * c) - target;
                    let next = c - f / libm::exp(-(k * c) * (k * c));
                    if next <= c || !next.is_finite() {
                        break;
                    }
                    c = next;
                }
                Some(c.copysign(tau))
            }
        }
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
