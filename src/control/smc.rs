//! The finite-time terminal sliding-mode baseline with NN compensation after the
//! paper's reference [20], eqs. (52)-(54), in the reading of model spec §4.

use serde::{Deserialize, Serialize};

use super::neuroadaptive::network_input;
use super::rbf::Rbf;
use super::{Command, Context, Controller};
use crate::catalog::{num, FieldSpec, Limit::Exclusive as Gt, Limit::Inclusive as Ge};
use crate::model::Vector;

/// Gains of the sliding-mode law (the project's choice; the paper gives none).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmcGains {
    /// λ of the sliding surface (5).
    pub lambda: f64,
    /// Exponent γ of the sliding surface, in (0, 1) (0.6).
    pub gamma: f64,
    /// Reaching gain A in N·m (20).
    #[serde(rename = "A")]
    pub a: f64,
    /// Reaching exponent h, in (0, 1) (0.7).
    pub h: f64,
    /// Weight learning rate Φ (10).
    #[serde(rename = "Phi")]
    pub phi: f64,
    /// Robust gain b_δ in N·m (2).
    pub b_delta: f64,
}

impl Default for SmcGains {
    fn default() -> Self {
        Self {
            lambda: 5.0,
            gamma: 0.6,
            a: 20.0,
            h: 0.7,
            phi: 10.0,
            b_delta: 2.0,
        }
    }
}

/// sig(x)^γ = |x|^γ sgn(x), per component.
pub fn sig<const N: usize>(x: &Vector<N>, gamma: f64) -> Vector<N> {
    x.map(|v| {
        if v == 0.0 {
            0.0
        } else {
            power(v.abs(), gamma).copysign(v)
        }
    })
}

/// x^γ for x > 0, taken as 2^(γ log2 x): within a few ulp of `pow` and less than
/// half its cost, which matters because these are the sliding-mode law's costliest
/// terms.
pub fn power(x: f64, gamma: f64) -> f64 {
    libm::exp2(gamma * libm::log2(x))
}

/// The commanded torque (52) at the surface value `s` with the network's
/// compensation Ŵᵀβ: τ_c = -A sig(S)^h - Ŵᵀβ - b_δ S/‖S‖, the switching term 0 at S = 0.
pub fn torque<const N: usize>(g: &SmcGains, s: &Vector<N>, compensation: &Vector<N>) -> Vector<N> {
    let s_norm = s.norm();
    let robust = if s_norm > 0.0 {
        (g.b_delta / s_norm) * s
    } else {
        Vector::<N>::zeros()
    };
    -g.a * sig(s, g.h) - compensation - robust
}

/// The sliding-mode scheme. State: Ŵ ∈ R^{ℓ×n}, stored row by row (node j, degree
/// of freedom i at `j * n + i`).
#[derive(Clone, Debug)]
pub struct Smc<const N: usize> {
    pub gains: SmcGains,
    /// The basis on Z = [q, q̇], of input dimension 2N.
    pub rbf: Rbf,
    /// Scratch for β_1(x) and for Z, sized once.
    beta: Vec<f64>,
    z: Vec<f64>,
}

impl<const N: usize> Smc<N> {
    pub fn new(gains: SmcGains, rbf: Rbf) -> Self {
        let beta = vec![0.0; rbf.nodes()];
        Self {
            gains,
            rbf,
            beta,
            z: Vec::with_capacity(2 * N),
        }
    }
}

impl<const N: usize> Controller<N> for Smc<N> {
    fn state_len(&self) -> usize {
        self.rbf.nodes() * N
    }

    fn initial_state(&self, z: &mut [f64]) {
        z.fill(0.0);
    }

    fn error_bound(&self) -> Option<Vector<N>> {
        None
    }

    fn command(&mut self, ctx: &Context<N>, z: &[f64], dz: &mut [f64]) -> Command<N> {
        let g = &self.gains;
        let s = ctx.e2 + g.lambda * sig(&ctx.e1, g.gamma);
        network_input(&mut self.z, &ctx.q, &ctx.dq);
        self.rbf.basis(&self.z, &mut self.beta);
        let mut compensation = Vector::<N>::zeros(); // Ŵᵀ β
        let mut weight_norm2 = 0.0;
        let rows = z.chunks_exact(N).zip(dz.chunks_exact_mut(N));
        for (&b, (w, dw)) in self.beta.iter().zip(rows) {
            for i in 0..N {
                compensation[i] += w[i] * b;
                weight_norm2 += w[i] * w[i];
                dw[i] = g.phi * b * s[i]; // (53): dŴ/dt = Φ β Sᵀ
            }
        }
        Command {
            tau_c: torque(g, &s, &compensation),
            chi: s,
            estimate: weight_norm2.sqrt(),
            nussbaum: None,
        }
    }
}

/// The control group of these fields on the page.
const GROUP: &str = "Sliding-mode gains";

impl SmcGains {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "smc.lambda",
            GROUP,
            "λ",
            "λ, sliding-surface gain",
            "",
            Gt(0.0),
            Ge(1e3),
            false,
        ),
        num(
            "smc.gamma",
            GROUP,
            "γ",
            "γ, sliding-surface exponent",
            "",
            Gt(0.0),
            Gt(1.0),
            false,
        ),
        num(
            "smc.A",
            GROUP,
            "A",
            "A, reaching gain",
            "N·m",
            Ge(0.0),
            Ge(1e4),
            false,
        ),
        num(
            "smc.h",
            GROUP,
            "h",
            "h, reaching exponent",
            "",
            Gt(0.0),
            Gt(1.0),
            false,
        ),
        num(
            "smc.Phi",
            GROUP,
            "Φ",
            "Φ, weight learning rate",
            "",
            Ge(0.0),
            Ge(1e4),
            false,
        ),
        num(
            "smc.b_delta",
            GROUP,
            "b_δ",
            "b_δ, robust gain",
            "N·m",
            Ge(0.0),
            Ge(1e4),
            false,
        ),
    ];
}
