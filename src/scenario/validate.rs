//! Validation of a scenario: every field against its range, the rules that tie
//! fields together, and the constrained schemes' Assumption 3.

use super::digital::RateMeasure;
use super::{PlantModel, Scenario, ScenarioError, MAX_OUTPUT_POINTS, MAX_STEPS, MAX_TEXT};
use crate::scenario::Integrator;

/// Whether `x` is a whole multiple of `step`, to rounding.
fn is_multiple(x: f64, step: f64) -> bool {
    let n = (x / step).round();
    n >= 1.0 && (n * step - x).abs() <= 1e-9 * x.abs().max(step)
}

impl Scenario {
    /// Checks every field against [`FIELDS`] and the rules that tie fields together.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for (name, text) in [("title", &self.title), ("description", &self.description)] {
            let len = text.chars().count();
            if len > MAX_TEXT {
                return Err(ScenarioError::Invalid {
                    field: name.into(),
                    value: format!("a text of {len} characters"),
                    allowed: format!("must be at most {MAX_TEXT} characters"),
                });
            }
        }
        let tree = serde_json::to_value(self).expect("a scenario always serialises");
        for spec in self.fields().filter(|s| s.min.is_some() || s.max.is_some()) {
            let pointer = format!("/{}", spec.path.replace('.', "/"));
            let values: Vec<f64> = match tree.pointer(&pointer) {
                Some(serde_json::Value::Array(items)) => items.iter().map(number).collect(),
                Some(v) => vec![number(v)],
                None => continue,
            };
            if spec.per_joint && values.len() != self.dofs() {
                return Err(ScenarioError::Invalid {
                    field: spec.path.into(),
                    value: tree.pointer(&pointer).map_or_else(String::new, |v| v.to_string()),
                    allowed: format!(
                        "needs {} values, one per degree of freedom of the plant",
                        self.dofs()
                    ),
                });
            }
            for (i, &v) in values.iter().enumerate() {
                if !spec.allows(v) {
                    let field = if spec.per_joint {
                        format!("{}[{i}]", spec.path)
                    } else {
                        spec.path.to_string()
                    };
                    let unit = spec.unit_of(self.plant.dof_names(), i);
                    return Err(ScenarioError::invalid(field, v, spec.describe_range(&unit)));
                }
            }
        }
        self.validate_relations()
    }

    fn validate_relations(&self) -> Result<(), ScenarioError> {
        let t = &self.task;
        for i in 0..self.dofs() {
            if t.kappa_c[i] <= t.kappa_d[i] {
                return Err(ScenarioError::invalid(
                    format!("task.kappa_c[{i}]"),
                    t.kappa_c[i],
                    format!(
                        "must be > task.kappa_d[{i}] = {} (the error bound κ = κ_c - κ_d must be positive)",
                        t.kappa_d[i]
                    ),
                ));
            }
        }
        if let PlantModel::Vessel(v) = &self.plant {
            if let Some((field, why)) = v.inertia_problem() {
                return Err(ScenarioError::Invalid {
                    field: field.into(),
                    value: "this value".into(),
                    allowed: why,
                });
            }
        }
        let n = &self.network;
        if n.center_max <= n.center_min {
            return Err(ScenarioError::invalid(
                "network.center_max",
                n.center_max,
                format!("must be > network.center_min = {}", n.center_min),
            ));
        }
        let s = &self.sim;
        if s.integrator == Integrator::Sliding {
            return Err(ScenarioError::Invalid {
                field: "sim.integrator".into(),
                value: "sliding".into(),
                allowed: format!(
                    "one of {}: the sliding-mode law's sliding solution is what `auto` runs it with",
                    Integrator::NAMES.join(", ")
                ),
            });
        }
        if s.dt > s.t_f {
            return Err(ScenarioError::invalid(
                "sim.dt",
                s.dt,
                format!("must be ≤ the horizon sim.t_f = {} s", s.t_f),
            ));
        }
        let steps = s.t_f / s.dt;
        if steps > MAX_STEPS {
            return Err(ScenarioError::invalid(
                "sim.t_f",
                s.t_f,
                format!(
                    "t_f / dt = {steps:.0} steps is more than the limit of {MAX_STEPS:.0}: shorten t_f to ≤ {} s or raise dt",
                    MAX_STEPS * s.dt
                ),
            ));
        }
        if !is_multiple(s.t_f, s.dt) {
            return Err(ScenarioError::invalid(
                "sim.t_f",
                s.t_f,
                format!("must be a whole multiple of sim.dt = {} s", s.dt),
            ));
        }
        if !is_multiple(s.out_dt, s.dt) {
            return Err(ScenarioError::invalid(
                "sim.out_dt",
                s.out_dt,
                format!("must be a whole multiple of sim.dt = {} s", s.dt),
            ));
        }
        let noisy = self.disturbance.v.iter().any(|&v| v != 0.0);
        if s.integrator != Integrator::Rk4 && noisy && !is_multiple(self.disturbance.h_w, s.dt) {
            return Err(ScenarioError::invalid(
                "sim.dt",
                s.dt,
                format!(
                    "must divide the noise grid period disturbance.h_w = {} s for the {:?} integrator, so that its steps land on the cell edges",
                    self.disturbance.h_w,
                    s.integrator
                ),
            ));
        }
        let points = s.t_f / s.out_dt;
        if points > MAX_OUTPUT_POINTS {
            return Err(ScenarioError::invalid(
                "sim.out_dt",
                s.out_dt,
                format!(
                    "t_f / out_dt = {points:.0} output points is more than the limit of {MAX_OUTPUT_POINTS:.0}: raise out_dt to ≥ {} s",
                    s.t_f / MAX_OUTPUT_POINTS
                ),
            ));
        }
        self.validate_digital(noisy)
    }

    /// The rules of a sampled-data controller: its fields need a sampling period,
    /// and the samples, the output grid and the noise grid's cell edges all land on
    /// the plant's steps of min(dt, T_s).
    fn validate_digital(&self, noisy: bool) -> Result<(), ScenarioError> {
        let (d, s) = (&self.digital, &self.sim);
        if d.ts == 0.0 {
            let set = [
                ("digital.delay", d.delay != 0, d.delay.to_string()),
                ("digital.q_counts", d.q_counts != 0, d.q_counts.to_string()),
                ("digital.dq", d.dq != RateMeasure::Exact, "difference".into()),
                ("digital.tau_bits", d.tau_bits != 0, d.tau_bits.to_string()),
            ];
            return match set.into_iter().find(|(_, on, _)| *on) {
                Some((field, _, value)) => Err(ScenarioError::Invalid {
                    field: field.into(),
                    value,
                    allowed:
                        "needs a sampling period digital.ts > 0 (0 runs the controller in continuous time)"
                            .into(),
                }),
                None => Ok(()),
            };
        }
        if d.ts > s.t_f {
            return Err(ScenarioError::invalid(
                "digital.ts",
                d.ts,
                format!("must be ≤ the horizon sim.t_f = {} s", s.t_f),
            ));
        }
        if !is_multiple(d.ts, s.dt) && !is_multiple(s.dt, d.ts) {
            return Err(ScenarioError::invalid(
                "digital.ts",
                d.ts,
                format!(
                    "must be a whole multiple of sim.dt = {} s or divide it, so that the plant's steps land on the samples",
                    s.dt
                ),
            ));
        }
        let h = d.ts / d.plant_steps(s.dt) as f64;
        let steps = s.t_f / h;
        if steps > MAX_STEPS {
            return Err(ScenarioError::invalid(
                "digital.ts",
                d.ts,
                format!(
                    "t_f / T_s = {steps:.0} plant steps is more than the limit of {MAX_STEPS:.0}: raise T_s to ≥ {} s or shorten t_f",
                    s.t_f / MAX_STEPS
                ),
            ));
        }
        if noisy && !is_multiple(self.disturbance.h_w, h) {
            return Err(ScenarioError::invalid(
                "disturbance.h_w",
                self.disturbance.h_w,
                format!(
                    "must be a whole multiple of the plant step min(dt, T_s) = {h} s of a digital run, so that its steps land on the noise grid's cell edges"
                ),
            ));
        }
        Ok(())
    }

    /// The desired position q_d(0) of the plant's reference at t = 0.
    pub fn reference_start(&self) -> Vec<f64> {
        self.plant.reference_start()
    }

    /// The initial error e1(0) = q0 - q_d(0).
    pub fn initial_error(&self) -> Vec<f64> {
        let qd0 = self.reference_start();
        self.task.q0.iter().zip(&qd0).map(|(q, d)| q - d).collect()
    }

    /// Checks Assumption 3 / Lemma 7 for a constrained scheme: |e1,i(0)| < κ_i.
    pub fn validate_initial_error(&self, scheme_name: &str) -> Result<(), ScenarioError> {
        let qd0 = self.reference_start();
        let kappa = self.task.kappa();
        for i in 0..self.dofs() {
            let e = self.task.q0[i] - qd0[i];
            if e.abs() >= kappa[i] {
                return Err(ScenarioError::invalid(
                    format!("task.q0[{i}]"),
                    self.task.q0[i],
                    format!(
                        "the initial error |q0 - q_d(0)| = {:.4} rad must be < κ = κ_c - κ_d = {:.4} rad for the constrained scheme {scheme_name}",
                        e.abs(),
                        kappa[i]
                    ),
                ));
            }
        }
        Ok(())
    }
}

fn number(v: &serde_json::Value) -> f64 {
    // serde_json writes NaN and ±∞ as null.
    v.as_f64().unwrap_or(f64::NAN)
}
