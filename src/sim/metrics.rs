//! Performance metrics of model spec §6 (paper Table 1 and more), accumulated on
//! the integrator's step points rather than the output grid.

use serde::{Deserialize, Serialize};

use super::Sample;

/// |e1,i| below this counts as settled, in rad.
pub const SETTLING_BAND: f64 = 0.02;

/// The metrics of one run. Per-DOF vectors hold one entry per degree of freedom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// ∫ |e1,i| dt over [0, t_end] (trapezoid rule on step points), in rad·s.
    pub iae: Vec<f64>,
    /// (1/t_end) ∫ |τ_i| dt, in N·m.
    pub miac: Vec<f64>,
    /// max |e1,i| in rad.
    pub max_abs_e: Vec<f64>,
    /// max |q_i| in rad.
    pub max_abs_q: Vec<f64>,
    /// κ_c,i - max |q_i| in rad; negative when the output constraint was broken.
    pub margin: Vec<f64>,
    /// First time after which |e1,i| stays below [`SETTLING_BAND`], in s.
    pub settling_time: Vec<Option<f64>>,
    /// (1/t_end) Σ |τ_i(t_k+1) - τ_i(t_k)| over steps, in N·m/s; depends on dt.
    pub chattering: Vec<f64>,
    /// Fraction of time with |τ_c,i| ≥ τ_m,i.
    pub saturation_fraction: Vec<f64>,
    /// Whether |q_i| < κ_c,i held at every step point for every degree of freedom.
    pub constraint_held: bool,
    /// Final Θ̂ / θ̂; None for the sliding-mode law.
    pub theta_hat_final: Option<f64>,
    /// Largest Θ̂ / θ̂; None for the sliding-mode law.
    pub theta_hat_peak: Option<f64>,
    /// Final ||Ŵ|| of the sliding-mode law; None for the other schemes.
    pub weight_norm_final: Option<f64>,
    /// Largest ||Ŵ|| of the sliding-mode law; None for the other schemes.
    pub weight_norm_peak: Option<f64>,
    /// Final ζ; None without a Nussbaum gain.
    pub zeta_final: Option<f64>,
    /// Largest |N(ζ)|; None without a Nussbaum gain.
    pub n_zeta_peak: Option<f64>,
}

/// Running sums over step points.
#[derive(Clone, Debug)]
pub(crate) struct Accumulator<const N: usize> {
    kappa_c: Vec<f64>,
    tau_m: Vec<f64>,
    prev: Option<Sample<N>>,
    iae: [f64; N],
    abs_tau: [f64; N],
    max_abs_e: [f64; N],
    max_abs_q: [f64; N],
    settled_since: [Option<f64>; N],
    variation: [f64; N],
    saturated_time: [f64; N],
    theta_peak: f64,
    n_peak: Option<f64>,
}

impl<const N: usize> Accumulator<N> {
    pub fn new(kappa_c: &[f64], tau_m: &[f64]) -> Self {
        Self {
            kappa_c: kappa_c.to_vec(),
            tau_m: tau_m.to_vec(),
            prev: None,
            iae: [0.0; N],
            abs_tau: [0.0; N],
            max_abs_e: [0.0; N],
            max_abs_q: [0.0; N],
            settled_since: [None; N],
            variation: [0.0; N],
            saturated_time: [0.0; N],
            theta_peak: f64::NEG_INFINITY,
            n_peak: None,
        }
    }

    /// Adds the step point `s` (step points come in time order).
    pub fn add(&mut self, s: &Sample<N>) {
        for i in 0..N {
            let e = s.e1[i].abs();
            self.max_abs_e[i] = self.max_abs_e[i].max(e);
            self.max_abs_q[i] = self.max_abs_q[i].max(s.q[i].abs());
            if e >= SETTLING_BAND {
                self.settled_since[i] = None;
            } else if self.settled_since[i].is_none() {
                self.settled_since[i] = Some(s.t);
            }
        }
        if let Some(p) = &self.prev {
            let h = s.t - p.t;
            for i in 0..N {
                self.iae[i] += 0.5 * h * (p.e1[i].abs() + s.e1[i].abs());
                self.abs_tau[i] += 0.5 * h * (p.tau[i].abs() + s.tau[i].abs());
                self.variation[i] += (s.tau[i] - p.tau[i]).abs();
                if p.command.tau_c[i].abs() >= self.tau_m[i] {
                    self.saturated_time[i] += h;
                }
            }
        }
        self.theta_peak = self.theta_peak.max(s.command.estimate);
        if let Some(n) = s.command.nussbaum {
            self.n_peak = Some(self.n_peak.unwrap_or(0.0).max(n.n_zeta.abs()));
        }
        self.prev = Some(*s);
    }

    /// The last step point added.
    pub fn last(&self) -> Option<&Sample<N>> {
        self.prev.as_ref()
    }

    /// Time of the last step point added.
    pub fn t_end(&self) -> f64 {
        self.prev.map_or(0.0, |p| p.t)
    }

    pub fn finish(&self) -> Metrics {
        let t_end = self.t_end();
        // A run that stopped at its first point has no interval to average over:
        // its rates are the values at that point.
        let per_time = |sum: f64, at_start: f64| if t_end > 0.0 { sum / t_end } else { at_start };
        let last = self.prev;
        let each = |f: &dyn Fn(usize) -> f64| (0..N).map(f).collect::<Vec<f64>>();
        // The learned scalar is Θ̂ for schemes with a Nussbaum gain, ||Ŵ|| otherwise.
        let theta = self.n_peak.is_some();
        let estimate_final = last.map_or(0.0, |p| p.command.estimate);
        let estimate_peak = if self.theta_peak.is_finite() {
            self.theta_peak
        } else {
            0.0
        };
        Metrics {
            iae: self.iae.to_vec(),
            miac: each(&|i| per_time(self.abs_tau[i], last.map_or(0.0, |p| p.tau[i].abs()))),
            max_abs_e: self.max_abs_e.to_vec(),
            max_abs_q: self.max_abs_q.to_vec(),
            margin: each(&|i| self.kappa_c[i] - self.max_abs_q[i]),
            settling_time: self.settled_since.to_vec(),
            chattering: each(&|i| per_time(self.variation[i], 0.0)),
            saturation_fraction: each(&|i| {
                let at_start = last.map_or(0.0, |p| {
                    f64::from(u8::from(p.command.tau_c[i].abs() >= self.tau_m[i]))
                });
                per_time(self.saturated_time[i], at_start)
            }),
            constraint_held: (0..N).all(|i| self.max_abs_q[i] < self.kappa_c[i]),
            theta_hat_final: theta.then_some(estimate_final),
            theta_hat_peak: theta.then_some(estimate_peak),
            weight_norm_final: (!theta).then_some(estimate_final),
            weight_norm_peak: (!theta).then_some(estimate_peak),
            zeta_final: last.and_then(|p| p.command.nussbaum.map(|n| n.zeta)),
            n_zeta_peak: self.n_peak,
        }
    }
}
