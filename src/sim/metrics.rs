//! Performance metrics of model spec §6 (paper Table 1 and more), accumulated on
//! the integrator's step points rather than the output grid.

use serde::Serialize;

use super::Sample;

/// |e1,i| below this counts as settled, in rad.
pub const SETTLING_BAND: f64 = 0.02;

/// The metrics of one run. Per-joint arrays are indexed by joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// ∫ |e1,i| dt over [0, t_end] (trapezoid rule on step points), in rad·s.
    pub iae: [f64; 2],
    /// (1/t_end) ∫ |τ_i| dt, in N·m.
    pub miac: [f64; 2],
    /// max |e1,i| in rad.
    pub max_abs_e: [f64; 2],
    /// max |q_i| in rad.
    pub max_abs_q: [f64; 2],
    /// κ_c,i - max |q_i| in rad; negative when the output constraint was broken.
    pub margin: [f64; 2],
    /// First time after which |e1,i| stays below [`SETTLING_BAND`], in s.
    pub settling_time: [Option<f64>; 2],
    /// (1/t_end) Σ |τ_i(t_k+1) - τ_i(t_k)| over steps, in N·m/s; depends on dt.
    pub chattering: [f64; 2],
    /// Fraction of time with |τ_c,i| ≥ τ_m,i.
    pub saturation_fraction: [f64; 2],
    /// Whether |q_i| < κ_c,i held at every step point for both joints.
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
pub(crate) struct Accumulator {
    kappa_c: [f64; 2],
    tau_m: [f64; 2],
    prev: Option<Sample>,
    iae: [f64; 2],
    abs_tau: [f64; 2],
    max_abs_e: [f64; 2],
    max_abs_q: [f64; 2],
    settled_since: [Option<f64>; 2],
    variation: [f64; 2],
    saturated_time: [f64; 2],
    theta_peak: f64,
    n_peak: Option<f64>,
}

impl Accumulator {
    pub fn new(kappa_c: [f64; 2], tau_m: [f64; 2]) -> Self {
        Self {
            kappa_c,
            tau_m,
            prev: None,
            iae: [0.0; 2],
            abs_tau: [0.0; 2],
            max_abs_e: [0.0; 2],
            max_abs_q: [0.0; 2],
            settled_since: [None; 2],
            variation: [0.0; 2],
            saturated_time: [0.0; 2],
            theta_peak: f64::NEG_INFINITY,
            n_peak: None,
        }
    }

    /// Adds the step point `s` (step points come in time order).
    pub fn add(&mut self, s: &Sample) {
        for i in 0..2 {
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
            for i in 0..2 {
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
        let pair = |f: &dyn Fn(usize) -> f64| [f(0), f(1)];
        // The learned scalar is Θ̂ for schemes with a Nussbaum gain, ||Ŵ|| otherwise.
        let theta = self.n_peak.is_some();
        let estimate_final = last.map_or(0.0, |p| p.command.estimate);
        let estimate_peak = if self.theta_peak.is_finite() {
            self.theta_peak
        } else {
            0.0
        };
        Metrics {
            iae: self.iae,
            miac: pair(&|i| per_time(self.abs_tau[i], last.map_or(0.0, |p| p.tau[i].abs()))),
            max_abs_e: self.max_abs_e,
            max_abs_q: self.max_abs_q,
            margin: pair(&|i| self.kappa_c[i] - self.max_abs_q[i]),
            settling_time: self.settled_since,
            chattering: pair(&|i| per_time(self.variation[i], 0.0)),
            saturation_fraction: pair(&|i| {
                let at_start = last.map_or(0.0, |p| {
                    f64::from(u8::from(p.command.tau_c[i].abs() >= self.tau_m[i]))
                });
                per_time(self.saturated_time[i], at_start)
            }),
            constraint_held: (0..2).all(|i| self.max_abs_q[i] < self.kappa_c[i]),
            theta_hat_final: theta.then_some(estimate_final),
            theta_hat_peak: theta.then_some(estimate_peak),
            weight_norm_final: (!theta).then_some(estimate_final),
            weight_norm_peak: (!theta).then_some(estimate_peak),
            zeta_final: last.and_then(|p| p.command.nussbaum.map(|n| n.zeta)),
            n_zeta_peak: self.n_peak,
        }
    }
}
