//! The direct and indirect neuroadaptive schemes, control laws (30)-(33) and
//! (41)-(44), with and without the output constraint (DAMWOOC / IAMWOOC, Fig. 6).
//!
//! The four schemes are one law. Direct and indirect differ only in how many RBF
//! networks enter ς (n for direct, one for indirect: every network has the same
//! nodes, so ||β(x)|| = √n ||β_1(x)||); the variants without output constraint
//! differ only in how χ and the e2 term of ς are built ([`ErrorShaping`]).

use serde::{Deserialize, Serialize};

use crate::catalog::{num, FieldSpec, Limit::Exclusive as Gt, Limit::Inclusive as Ge};

use super::nussbaum::Nussbaum;
use super::rbf::Rbf;
use super::{terms, Command, Context, Controller, NussbaumTerms};
use crate::model::Vector;

/// Gains of the virtual-parameter learning law.
#[derive(Clone, Debug, PartialEq)]
pub struct LearningGains {
    /// k (direct) or k1 (indirect) > 0.
    pub k: f64,
    /// ρ or ρ̄ > 0.
    pub rho: f64,
    /// σ or σ̄ > 0.
    pub sigma: f64,
    /// Θ̂(0) or θ̂(0).
    pub theta0: f64,
}

/// Gains of the direct scheme, control law (30)-(33).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DirectGains {
    /// k (16).
    pub k: f64,
    /// ρ (2).
    pub rho: f64,
    /// σ (0.01).
    pub sigma: f64,
    /// Θ̂(0) (0).
    pub theta0: f64,
}

impl Default for DirectGains {
    fn default() -> Self {
        Self {
            k: 16.0,
            rho: 2.0,
            sigma: 0.01,
            theta0: 0.0,
        }
    }
}

/// Gains of the indirect scheme, control law (41)-(44).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IndirectGains {
    /// k1 (16).
    pub k1: f64,
    /// ρ̄ (2).
    pub rho_bar: f64,
    /// σ̄ (0.01).
    pub sigma_bar: f64,
    /// θ̂(0) (0).
    pub theta0: f64,
}

impl Default for IndirectGains {
    fn default() -> Self {
        Self {
            k1: 16.0,
            rho_bar: 2.0,
            sigma_bar: 0.01,
            theta0: 0.0,
        }
    }
}

/// The control group of the gains' fields on the page.
/// The control group of the neuroadaptive laws' gains.
pub const GROUP: &str = "Direct and indirect gains";

impl DirectGains {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "direct.k",
            GROUP,
            "k",
            "k, direct gain",
            "",
            Gt(0.0),
            Ge(1e6),
            false,
        ),
        num(
            "direct.rho",
            GROUP,
            "ρ",
            "ρ, direct learning rate",
            "",
            Ge(0.0),
            Ge(1e6),
            false,
        ),
        num(
            "direct.sigma",
            GROUP,
            "σ",
            "σ, direct leakage",
            "1/s",
            Gt(0.0),
            Ge(1e3),
            false,
        ),
        num(
            "direct.theta0",
            GROUP,
            "Θ̂(0)",
            "Θ̂(0), direct initial estimate",
            "",
            Ge(0.0),
            Ge(1e6),
            false,
        ),
    ];
}

impl IndirectGains {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "indirect.k1",
            GROUP,
            "k1",
            "k1, indirect gain",
            "",
            Gt(0.0),
            Ge(1e6),
            false,
        ),
        num(
            "indirect.rho_bar",
            GROUP,
            "ρ̄",
            "ρ̄, indirect learning rate",
            "",
            Ge(0.0),
            Ge(1e6),
            false,
        ),
        num(
            "indirect.sigma_bar",
            GROUP,
            "σ̄",
            "σ̄, indirect leakage",
            "1/s",
            Gt(0.0),
            Ge(1e3),
            false,
        ),
        num(
            "indirect.theta0",
            GROUP,
            "θ̂(0)",
            "θ̂(0), indirect initial estimate",
            "",
            Ge(0.0),
            Ge(1e6),
            false,
        ),
    ];
}

impl From<&DirectGains> for LearningGains {
    fn from(g: &DirectGains) -> Self {
        Self {
            k: g.k,
            rho: g.rho,
            sigma: g.sigma,
            theta0: g.theta0,
        }
    }
}

impl From<&IndirectGains> for LearningGains {
    fn from(g: &IndirectGains) -> Self {
        Self {
            k: g.k1,
            rho: g.rho_bar,
            sigma: g.sigma_bar,
            theta0: g.theta0,
        }
    }
}

/// How the tracking errors are combined into χ and the e2 term of ς.
#[derive(Clone, Debug, PartialEq)]
pub enum ErrorShaping<const N: usize> {
    /// χ = e2 + ψ(e1) e1 and ||ψ̆(e1) e2||, eqs. (19), (23), (26): keeps |e1,i| < κ_i.
    Constrained { delta: Vector<N>, kappa: Vector<N> },
    /// χ = e2 + δ e1 and ||δ e2||: the comparison of paper Fig. 6.
    Unconstrained { delta: Vector<N> },
}

impl<const N: usize> ErrorShaping<N> {
    /// (χ, the e2 term of ς).
    fn shape(&self, e1: &Vector<N>, e2: &Vector<N>) -> (Vector<N>, f64) {
        match self {
            ErrorShaping::Constrained { delta, kappa } => (
                terms::chi(e1, e2, delta, kappa),
                terms::psi_breve(e1, delta, kappa).component_mul(e2).norm(),
            ),
            ErrorShaping::Unconstrained { delta } => {
                (e2 + delta.component_mul(e1), delta.component_mul(e2).norm())
            }
        }
    }
}

/// One neuroadaptive scheme. State: [ζ, Θ̂].
#[derive(Clone, Debug)]
pub struct Neuroadaptive<const N: usize> {
    pub gains: LearningGains,
    pub shaping: ErrorShaping<N>,
    /// Number of RBF networks whose bases enter ς: n (direct) or 1 (indirect).
    pub networks: usize,
    /// The basis on Z = [q, q̇], of input dimension 2N.
    pub rbf: Rbf,
    pub nussbaum: Nussbaum,
    pub zeta0: f64,
    /// Scratch for Z, sized once.
    z: Vec<f64>,
}

impl<const N: usize> Neuroadaptive<N> {
    pub fn new(
        gains: LearningGains,
        shaping: ErrorShaping<N>,
        networks: usize,
        rbf: Rbf,
        nussbaum: Nussbaum,
        zeta0: f64,
    ) -> Self {
        Self {
            gains,
            shaping,
            networks,
            rbf,
            nussbaum,
            zeta0,
            z: Vec::with_capacity(2 * N),
        }
    }
}

/// Fills `z` with the network input Z = [q, q̇].
pub(crate) fn network_input<const N: usize>(z: &mut Vec<f64>, q: &Vector<N>, dq: &Vector<N>) {
    z.clear();
    z.extend_from_slice(q.as_slice());
    z.extend_from_slice(dq.as_slice());
}

impl<const N: usize> Controller<N> for Neuroadaptive<N> {
    fn state_len(&self) -> usize {
        2
    }

    fn initial_state(&self, z: &mut [f64]) {
        z[0] = self.zeta0;
        z[1] = self.gains.theta0;
    }

    fn error_bound(&self) -> Option<Vector<N>> {
        match &self.shaping {
            ErrorShaping::Constrained { kappa, .. } => Some(*kappa),
            ErrorShaping::Unconstrained { .. } => None,
        }
    }

    fn command(&mut self, ctx: &Context<N>, z: &[f64], dz: &mut [f64]) -> Command<N> {
        let (zeta, theta) = (z[0], z[1]);
        let (chi, e2_term) = self.shaping.shape(&ctx.e1, &ctx.e2);
        network_input(&mut self.z, &ctx.q, &ctx.dq);
        // ς(Z) of (26) / ς̄(Z) of (39).
        let varsigma = (self.networks as f64).sqrt() * self.rbf.norm(&self.z) + e2_term + 1.0;
        let varsigma2 = varsigma * varsigma;
        let eta = self.gains.k + theta * varsigma2; // (32) / (43)
        let n_zeta = self.nussbaum.value(zeta);
        let chi2 = chi.norm_squared();
        dz[0] = chi2 * eta; // (31) / (42)
        dz[1] = self.gains.rho * chi2 * varsigma2 - self.gains.sigma * theta; // (33) / (44)
        Command {
            tau_c: n_zeta * eta * chi, // (30) / (41)
            chi,
            estimate: theta,
            nussbaum: Some(NussbaumTerms {
                zeta,
                n_zeta,
                eta,
                varsigma,
            }),
        }
    }
}
