//! The finite-time terminal sliding-mode baseline with NN compensation after the
//! paper's reference [20], eqs. (52)-(54), in the reading of model spec §4.

use serde::{Deserialize, Serialize};

use super::rbf::Rbf;
use super::{Command, Context, Controller};
use crate::model::{JointVector, N};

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
///
/// |x|^γ is taken as 2^(γ log2 |x|): within a few ulp of `pow` and less than half its
/// cost, which matters because four of these are the sliding-mode law's costliest terms.
pub fn sig(x: &JointVector, gamma: f64) -> JointVector {
    x.map(|v| {
        if v == 0.0 {
            0.0
        } else {
            libm::exp2(gamma * libm::log2(v.abs())).copysign(v)
        }
    })
}

/// The sliding-mode scheme. State: Ŵ ∈ R^{ℓ×n}, stored row by row (node j, joint i
/// at `j * n + i`).
#[derive(Clone, Debug)]
pub struct Smc {
    pub gains: SmcGains,
    pub rbf: Rbf,
    /// Scratch for β_1(x), sized once.
    beta: Vec<f64>,
}

impl Smc {
    pub fn new(gains: SmcGains, rbf: Rbf) -> Self {
        let beta = vec![0.0; rbf.nodes()];
        Self { gains, rbf, beta }
    }
}

impl Controller for Smc {
    fn state_len(&self) -> usize {
        self.rbf.nodes() * N
    }

    fn initial_state(&self, z: &mut [f64]) {
        z.fill(0.0);
    }

    fn error_bound(&self) -> Option<JointVector> {
        None
    }

    fn command(&mut self, ctx: &Context, z: &[f64], dz: &mut [f64]) -> Command {
        let g = &self.gains;
        let s = ctx.e2 + g.lambda * sig(&ctx.e1, g.gamma);
        let x = [ctx.q[0], ctx.q[1], ctx.dq[0], ctx.dq[1]];
        self.rbf.basis(&x, &mut self.beta);
        let mut compensation = JointVector::zeros(); // Ŵᵀ β
        let mut weight_norm2 = 0.0;
        let rows = z.chunks_exact(N).zip(dz.chunks_exact_mut(N));
        for (&b, (w, dw)) in self.beta.iter().zip(rows) {
            for i in 0..N {
                compensation[i] += w[i] * b;
                weight_norm2 += w[i] * w[i];
                dw[i] = g.phi * b * s[i]; // (53): dŴ/dt = Φ β Sᵀ
            }
        }
        let s_norm = s.norm();
        let robust = if s_norm > 0.0 {
            (g.b_delta / s_norm) * s
        } else {
            JointVector::zeros()
        };
        Command {
            tau_c: -g.a * sig(&s, g.h) - compensation - robust, // (52)
            chi: s,
            estimate: libm::sqrt(weight_norm2),
            nussbaum: None,
        }
    }
}
