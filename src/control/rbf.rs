//! Gaussian RBF network basis, eq. (13), on Z = x = [q, q̇] (2n coordinates for a
//! plant of n degrees of freedom).
//!
//! Node j has the centre c_j = a_j [1, …, 1] with a_j evenly spaced over
//! [center_min, center_max], and one width b for all nodes (model spec §3).
//! Because the centres lie on a line, ||x - a_j 1||² is quadratic in a_j and the
//! basis values form a sequence with geometric ratios: starting from the node
//! nearest the point, three exponentials give every node (see [`Rbf::visit`]).

use crate::catalog::{num, FieldKind, FieldSpec, Limit::Exclusive as Gt, Limit::Inclusive as Ge};
use serde::{Deserialize, Serialize};

/// RBF network settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RbfParams {
    /// Number of nodes ℓ per network (20).
    pub ell: usize,
    /// Width b of every node (2).
    pub width: f64,
    /// First centre coordinate a_1 (-2).
    pub center_min: f64,
    /// Last centre coordinate a_ℓ (2).
    pub center_max: f64,
}

impl Default for RbfParams {
    fn default() -> Self {
        Self {
            ell: 20,
            width: 2.0,
            center_min: -2.0,
            center_max: 2.0,
        }
    }
}

/// A network basis ready to evaluate.
#[derive(Clone, Debug)]
pub struct Rbf {
    ell: usize,
    /// Dimension d of the input Z.
    dim: usize,
    a0: f64,
    spacing: f64,
    inv_b2: f64,
    /// exp(-2 d Δ² / b²): the ratio between successive neighbour ratios.
    ratio_step: f64,
}

impl Rbf {
    /// The basis of `p` for inputs of dimension `dim`.
    pub fn new(p: &RbfParams, dim: usize) -> Self {
        let spacing = (p.center_max - p.center_min) / (p.ell - 1) as f64;
        let inv_b2 = 1.0 / (p.width * p.width);
        Self {
            ell: p.ell,
            dim,
            a0: p.center_min,
            spacing,
            inv_b2,
            ratio_step: libm::exp(-2.0 * dim as f64 * spacing * spacing * inv_b2),
        }
    }

    /// Number of nodes ℓ.
    pub fn nodes(&self) -> usize {
        self.ell
    }

    /// Centre coordinate a_j of node `j` (0-based).
    pub fn center(&self, j: usize) -> f64 {
        self.a0 + j as f64 * self.spacing
    }

    /// Calls `f(j, β_j(x))` for every node, in no particular order; `x` has the
    /// input dimension the basis was made for.
    ///
    /// With s = Σ x_k and E_j = ||x - a_j 1||², E_{j±1} - E_j = ∓2Δs + d(±2a_jΔ + Δ²),
    /// so β_{j±1} = β_j u_j with neighbour ratios u that change by the constant
    /// factor exp(-2dΔ²/b²) from node to node. Walking outward from the node nearest
    /// the peak a = s/d keeps every factor below one after the first, so nothing
    /// overflows and an underflow to zero is exact to the last representable bit.
    pub fn visit(&self, x: &[f64], mut f: impl FnMut(usize, f64)) {
        debug_assert_eq!(x.len(), self.dim);
        let d = self.dim as f64;
        let s: f64 = x.iter().sum();
        let energy = |a: f64| x.iter().map(|xk| (xk - a) * (xk - a)).sum::<f64>();
        let peak = ((s / d - self.a0) / self.spacing).round();
        let j0 = if peak.is_nan() || peak < 0.0 {
            0
        } else {
            (peak as usize).min(self.ell - 1)
        };
        let (a, h) = (self.center(j0), self.spacing);
        let beta0 = libm::exp(-energy(a) * self.inv_b2);
        f(j0, beta0);
        let mut up = libm::exp((2.0 * h * s - d * (2.0 * a * h + h * h)) * self.inv_b2);
        let mut beta = beta0;
        for j in j0 + 1..self.ell {
            beta *= up;
            up *= self.ratio_step;
            f(j, beta);
        }
        let mut down = libm::exp((-2.0 * h * s - d * (-2.0 * a * h + h * h)) * self.inv_b2);
        beta = beta0;
        for j in (0..j0).rev() {
            beta *= down;
            down *= self.ratio_step;
            f(j, beta);
        }
    }

    /// The basis vector β(x) written into `out` (length ℓ).
    pub fn basis(&self, x: &[f64], out: &mut [f64]) {
        self.visit(x, |j, b| out[j] = b);
    }

    /// The norm ||β(x)|| of one network's basis vector.
    pub fn norm(&self, x: &[f64]) -> f64 {
        let mut sum = 0.0;
        self.visit(x, |_, b| sum += b * b);
        sum.sqrt()
    }

    /// β_j(x) straight from eq. (13), one exponential per node: the reference the
    /// fast path is tested against.
    pub fn basis_direct(&self, x: &[f64], out: &mut [f64]) {
        for (j, o) in out.iter_mut().enumerate().take(self.ell) {
            let a = self.center(j);
            let e: f64 = x.iter().map(|xk| (xk - a) * (xk - a)).sum();
            *o = libm::exp(-e * self.inv_b2);
        }
    }
}

/// The control group of these fields on the page.
const GROUP: &str = "RBF network";

impl RbfParams {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        FieldSpec {
            path: "network.ell",
            group: GROUP,
            symbol: "ℓ",
            label: "ℓ, nodes per network",
            unit: "",
            kind: FieldKind::Integer,
            min: Some(Ge(2.0)),
            max: Some(Ge(1000.0)),
            per_joint: false,
        },
        num(
            "network.width",
            GROUP,
            "b",
            "b, node width",
            "",
            Gt(0.0),
            Ge(100.0),
            false,
        ),
        num(
            "network.center_min",
            GROUP,
            "a_1",
            "a_1, first centre coordinate",
            "",
            Ge(-100.0),
            Ge(100.0),
            false,
        ),
        num(
            "network.center_max",
            GROUP,
            "a_ℓ",
            "a_ℓ, last centre coordinate",
            "",
            Ge(-100.0),
            Ge(100.0),
            false,
        ),
    ];
}
