//! External disturbance τ_d = τ_det(t) + τ_w(t), eq. (51) and model spec §1. The
//! deterministic part τ_det belongs to the plant ([`super::Plant`]); this module
//! holds the noise and its settings.
//!
//! τ_w is Gaussian white noise through the first-order filter τ̇_w + τ_w = v w. The
//! white noise is held constant on each cell of a fixed grid of period h_w, drawn
//! from a seeded counter-based generator, so that inside a cell τ_w has a closed
//! form: any integrator and any step size see the same disturbance, and the value at
//! a time does not depend on how the run got there.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};

use super::Vector;
use crate::catalog::{num, FieldKind, FieldSpec, Limit::Inclusive as Ge, EFFORT};

/// Disturbance settings (model spec §1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceParams {
    /// Whether the plant's deterministic part τ_det (eq. (51) for the arm) acts (true).
    pub deterministic: bool,
    /// Noise amplitudes v_i in N·m, one per degree of freedom (v = [1.2, 1.0]); zero
    /// switches the noise off.
    pub v: Vec<f64>,
    /// Period of the noise grid in s (0.001).
    pub h_w: f64,
    /// Seed of the noise generator (1).
    pub seed: u64,
}

impl Default for DisturbanceParams {
    fn default() -> Self {
        Self {
            deterministic: true,
            v: vec![1.2, 1.0],
            h_w: 1e-3,
            seed: 1,
        }
    }
}

/// Standard normal pairs for noise cell `k`: Box-Muller on uniforms taken from the
/// generator's stream at a position fixed by `k` (four 32-bit words per pair, `pairs`
/// pairs per cell), so any cell can be drawn directly.
fn standard_normals(seed: u64, k: u64, pairs: usize, mut each: impl FnMut(f64, f64)) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_word_pos(u128::from(k) * 4 * pairs as u128);
    let unit = |bits: u64| (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    for _ in 0..pairs {
        let u1 = 1.0 - unit(rng.next_u64()); // in (0, 1], so the logarithm is finite
        let u2 = unit(rng.next_u64());
        let r = (-2.0 * libm::log(u1)).sqrt();
        let angle = 2.0 * core::f64::consts::PI * u2;
        let (sin, cos) = libm::sincos(angle);
        each(r * cos, r * sin);
    }
}

/// One cell of the noise grid: τ_w at its start and the forcing v∘w on it.
#[derive(Clone, Copy, Debug)]
struct Cell<const N: usize> {
    index: u64,
    start: Vector<N>,
    forcing: Vector<N>,
}

/// The disturbance of one run: a forward cursor over the noise grid.
///
/// [`Disturbance::torque`] may be asked for any time; times in the cursor's cell or
/// the next are answered in O(1), which is every query of an integrator whose steps
/// are no longer than h_w once [`Disturbance::advance_to`] follows accepted steps.
#[derive(Clone, Debug)]
pub struct Disturbance<const N: usize> {
    params: DisturbanceParams,
    decay: f64,
    noise: bool,
    current: Cell<N>,
    next: Cell<N>,
}

impl<const N: usize> Disturbance<N> {
    pub fn new(params: &DisturbanceParams) -> Self {
        let noise = params.v.iter().any(|&v| v != 0.0);
        let mut d = Self {
            params: params.clone(),
            decay: libm::exp(-params.h_w),
            noise,
            current: Cell {
                index: 0,
                start: Vector::<N>::zeros(),
                forcing: Vector::<N>::zeros(),
            },
            next: Cell {
                index: 1,
                start: Vector::<N>::zeros(),
                forcing: Vector::<N>::zeros(),
            },
        };
        d.current.forcing = d.forcing(0);
        d.next = d.following(&d.current);
        d
    }

    fn forcing(&self, k: u64) -> Vector<N> {
        if !self.noise {
            return Vector::<N>::zeros();
        }
        let mut z = Vector::<N>::zeros();
        let mut i = 0;
        standard_normals(self.params.seed, k, N.div_ceil(2), |a, b| {
            for v in [a, b] {
                if i < N {
                    z[i] = v;
                }
                i += 1;
            }
        });
        let scale = 1.0 / self.params.h_w.sqrt();
        Vector::<N>::from_fn(|i, _| self.params.v[i] * z[i] * scale)
    }

    fn following(&self, cell: &Cell<N>) -> Cell<N> {
        let index = cell.index + 1;
        Cell {
            index,
            start: self.decay * cell.start + (1.0 - self.decay) * cell.forcing,
            forcing: self.forcing(index),
        }
    }

    fn cell_index(&self, t: f64) -> u64 {
        // Times are never negative; `as` saturates, and NaN maps to cell 0.
        (t / self.params.h_w).floor() as u64
    }

    /// The filtered noise τ_w(t) in N·m.
    pub fn noise(&self, t: f64) -> Vector<N> {
        if !self.noise {
            return Vector::<N>::zeros();
        }
        let k = self.cell_index(t);
        let in_cell = |cell: &Cell<N>| {
            let a = libm::exp(-(t - cell.index as f64 * self.params.h_w));
            a * cell.start + (1.0 - a) * cell.forcing
        };
        if k == self.current.index {
            in_cell(&self.current)
        } else if k == self.next.index {
            in_cell(&self.next)
        } else {
            in_cell(&self.walk(k))
        }
    }

    /// The whole disturbance τ_d(t) = τ_det(t) + τ_w(t) in N·m, given the plant's
    /// τ_det(t) (which is left out when the settings switch it off).
    pub fn torque(&self, t: f64, deterministic: impl FnOnce(f64) -> Vector<N>) -> Vector<N> {
        let det = if self.params.deterministic {
            deterministic(t)
        } else {
            Vector::<N>::zeros()
        };
        det + self.noise(t)
    }

    /// The cell with index `k`, reached from the cursor (or from the start of the
    /// grid for a cell behind it).
    fn walk(&self, k: u64) -> Cell<N> {
        let mut cell = if k >= self.current.index {
            self.current
        } else {
            Cell {
                index: 0,
                start: Vector::<N>::zeros(),
                forcing: self.forcing(0),
            }
        };
        while cell.index < k {
            cell = self.following(&cell);
        }
        cell
    }

    /// Moves the cursor to the cell that holds `t`; call it as accepted steps go by.
    pub fn advance_to(&mut self, t: f64) {
        let k = self.cell_index(t);
        if k == self.current.index {
            return;
        }
        self.current = if k == self.next.index {
            self.next
        } else {
            self.walk(k)
        };
        self.next = self.following(&self.current);
    }

    /// Stationary variance of τ_w,i implied by the zero-order-held noise:
    /// v_i² (1 - e^-h) / ((1 + e^-h) h), which tends to v_i²/2 as h → 0.
    pub fn stationary_variance(&self, joint: usize) -> f64 {
        let v = self.params.v[joint];
        v * v * (1.0 - self.decay) / ((1.0 + self.decay) * self.params.h_w)
    }
}

/// The control group of these fields on the page.
const GROUP: &str = "Disturbance and seed";

impl DisturbanceParams {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        FieldSpec {
            path: "disturbance.deterministic",
            group: GROUP,
            symbol: "τ_det",
            label: "τ_det, deterministic disturbance on",
            unit: "",
            kind: FieldKind::Bool,
            min: None,
            max: None,
            per_joint: false,
        },
        num(
            "disturbance.v",
            GROUP,
            "v",
            "v, noise amplitude",
            EFFORT,
            Ge(0.0),
            Ge(100.0),
            true,
        ),
        num(
            "disturbance.h_w",
            GROUP,
            "h_w",
            "h_w, noise grid period",
            "s",
            Ge(1e-5),
            Ge(1.0),
            false,
        ),
        FieldSpec {
            path: "disturbance.seed",
            group: GROUP,
            symbol: "",
            label: "seed of the noise generator",
            unit: "",
            kind: FieldKind::Integer,
            min: Some(Ge(0.0)),
            max: Some(Ge(9007199254740991.0)),
            per_joint: false,
        },
    ];
}
