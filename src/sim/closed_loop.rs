//! The closed loop as one ODE: plant, actuator, disturbance and one scheme's
//! controller, with the state [q, q̇, the scheme's own states]; the [`Sample`] one
//! evaluation of it gives; and the pieces a sampled-data controller uses one at a
//! time (the time terms, the plant under a held torque, the controller, the bound).

use std::cell::Cell;

use crate::control::{Command, Context, Controller};
use crate::model::{Actuator, Disturbance, Plant, Reference, Vector};
use crate::scenario::Scenario;

use super::integrator::{Breach, System};

/// Everything one evaluation of the closed loop knows about an instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize> {
    pub t: f64,
    pub q: Vector<N>,
    pub qd: Vector<N>,
    pub e1: Vector<N>,
    pub e2: Vector<N>,
    /// Applied torque τ in N·m.
    pub tau: Vector<N>,
    /// Disturbance τ_d in N·m.
    pub taud: Vector<N>,
    pub command: Command<N>,
}

impl<const N: usize> Sample<N> {
    /// Whether every value of the sample is finite (the torque and the scheme's
    /// terms included): what the metrics take in.
    pub fn is_finite(&self) -> bool {
        let n = self.command.nussbaum.unwrap_or_default();
        all_finite(self.tau.as_slice())
            && all_finite(self.command.tau_c.as_slice())
            && all_finite(self.command.chi.as_slice())
            && all_finite(&[self.command.estimate, n.zeta, n.n_zeta, n.eta, n.varsigma])
    }
}

/// Plant, actuator, disturbance and one controller, closed into x' = f(t, x). The
/// state is [q, q̇, the scheme's own states].
pub struct ClosedLoop<const N: usize, P: Plant<N>> {
    plant: P,
    actuator: Actuator,
    disturbance: Disturbance<N>,
    controller: Box<dyn Controller<N>>,
    bound: Option<Vector<N>>,
    /// The terms that depend on time alone, at the last time asked for: integrators
    /// evaluate several stages, a domain check and the next step's first stage at one
    /// time, and these terms are pure functions of it.
    time_terms: Cell<Option<TimeTerms<N>>>,
}

/// The reference and the disturbance at time `t`.
#[derive(Clone, Copy)]
pub(super) struct TimeTerms<const N: usize> {
    t: f64,
    pub(super) reference: Reference<N>,
    pub(super) taud: Vector<N>,
}

impl<const N: usize, P: Plant<N>> ClosedLoop<N, P> {
    /// Plant states at the front of the closed-loop state: q and q̇.
    const PLANT_STATES: usize = 2 * N;

    pub fn new(plant: P, scenario: &Scenario, controller: Box<dyn Controller<N>>) -> Self {
        let bound = controller.error_bound();
        Self {
            plant,
            actuator: scenario.actuator.clone(),
            disturbance: Disturbance::new(&scenario.disturbance),
            controller,
            bound,
            time_terms: Cell::new(None),
        }
    }

    /// The initial closed-loop state.
    pub fn initial_state(&self, scenario: &Scenario) -> Vec<f64> {
        let mut x = vec![0.0; self.dim()];
        x[..N].copy_from_slice(&scenario.task.q0);
        x[N..2 * N].copy_from_slice(&scenario.task.dq0);
        self.controller.initial_state(&mut x[Self::PLANT_STATES..]);
        x
    }

    /// The plant.
    pub(super) fn plant(&self) -> &P {
        &self.plant
    }

    /// The reference and the disturbance at `t`, from the cache when `t` is its time.
    pub(super) fn time_terms(&self, t: f64) -> TimeTerms<N> {
        match self.time_terms.get() {
            Some(terms) if terms.t == t => terms,
            _ => {
                let terms = TimeTerms {
                    t,
                    reference: self.plant.reference(t),
                    taud: self
                        .disturbance
                        .torque(t, |t| self.plant.deterministic_disturbance(t)),
                };
                self.time_terms.set(Some(terms));
                terms
            }
        }
    }

    fn errors(&self, t: f64, x: &[f64]) -> Result<(TimeTerms<N>, Vector<N>, Vector<N>), Breach> {
        if !all_finite(x) {
            return Err(Breach::NonFinite);
        }
        let terms = self.time_terms(t);
        let r = &terms.reference;
        let e1 = Vector::<N>::from_column_slice(&x[..N]) - r.q;
        let e2 = Vector::<N>::from_column_slice(&x[N..2 * N]) - r.dq;
        if let Some(joint) = self.breached_joint(&e1) {
            return Err(Breach::Barrier { joint });
        }
        Ok((terms, e1, e2))
    }

    /// The first joint (0-based) whose error `e1` has reached the scheme's bound κ,
    /// if the scheme has one.
    pub(super) fn breached_joint(&self, e1: &Vector<N>) -> Option<usize> {
        let kappa = self.bound.as_ref()?;
        // Written so that a NaN error also counts as reaching the bound.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        (0..N).find(|&i| !(e1[i].abs() < kappa[i]))
    }

    /// The plant's derivative (q̇, q̈) at (q, q̇) under the applied torque `tau` and
    /// the disturbance at `t`; a singular M gives NaN accelerations.
    pub(super) fn plant_rate(
        &self,
        t: f64,
        q: &Vector<N>,
        dq: &Vector<N>,
        tau: &Vector<N>,
    ) -> (Vector<N>, Vector<N>) {
        let taud = self.time_terms(t).taud;
        (*dq, self.acceleration(q, dq, &(tau + taud)))
    }

    /// q̈ under the total torque `force`, NaN where M is singular.
    fn acceleration(&self, q: &Vector<N>, dq: &Vector<N>, force: &Vector<N>) -> Vector<N> {
        self.plant
            .acceleration(q, dq, force)
            .unwrap_or(Vector::<N>::repeat(f64::NAN))
    }

    /// The scheme's own initial states.
    pub(super) fn initial_controller_state(&self) -> Vec<f64> {
        let mut z = vec![0.0; self.controller.state_len()];
        self.controller.initial_state(&mut z);
        z
    }

    /// The scheme's command at `ctx` from its states `z`, writing their
    /// derivatives into `dz`.
    pub(super) fn command(&mut self, ctx: &Context<N>, z: &[f64], dz: &mut [f64]) -> Command<N> {
        self.controller.command(ctx, z, dz)
    }

    /// The torque the actuator applies for the commanded `tau_c`.
    pub(super) fn actuate(&self, tau_c: &Vector<N>) -> Vector<N> {
        self.actuator.apply(tau_c)
    }

    /// The sample at (t, x) with f(t, x) written into `dx`, or the breach when the
    /// state itself is outside the domain. Values computed from an admissible state
    /// (the torque, the derivative) are returned as they are, finite or not; a
    /// singular M leaves NaN in the accelerations.
    pub(super) fn evaluate(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<Sample<N>, Breach> {
        let (terms, e1, e2) = self.errors(t, x)?;
        let q = Vector::<N>::from_column_slice(&x[..N]);
        let dq = Vector::<N>::from_column_slice(&x[N..2 * N]);
        let ctx = Context { t, q, dq, e1, e2 };
        let command = self
            .controller
            .command(&ctx, &x[Self::PLANT_STATES..], &mut dx[Self::PLANT_STATES..]);
        let tau = self.actuator.apply(&command.tau_c);
        let taud = terms.taud;
        let ddq = self.acceleration(&q, &dq, &(tau + taud));
        dx[..N].copy_from_slice(dq.as_slice());
        dx[N..2 * N].copy_from_slice(ddq.as_slice());
        Ok(Sample {
            t,
            q,
            qd: terms.reference.q,
            e1,
            e2,
            tau,
            taud,
            command,
        })
    }

    /// The sample at an admissible state whose evaluation stopped the run (a
    /// non-finite torque or derivative, or an exhausted step budget), so that the
    /// trace ends on the last state reached; None when the state is not admissible.
    pub(super) fn observe(&mut self, t: f64, x: &[f64]) -> Option<Sample<N>> {
        let mut scratch = vec![0.0; self.dim()];
        self.evaluate(t, x, &mut scratch).ok()
    }
}

impl<const N: usize, P: Plant<N>> System for ClosedLoop<N, P> {
    type Sample = Sample<N>;

    fn dim(&self) -> usize {
        Self::PLANT_STATES + self.controller.state_len()
    }

    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<Sample<N>, Breach> {
        let sample = self.evaluate(t, x, dx)?;
        if !all_finite(dx) || !all_finite(sample.command.tau_c.as_slice()) {
            return Err(Breach::NonFinite);
        }
        Ok(sample)
    }

    fn admissible(&self, t: f64, x: &[f64]) -> Result<(), Breach> {
        self.errors(t, x).map(|_| ())
    }

    /// Moves the disturbance's noise cursor along with accepted steps.
    fn accept(&mut self, t: f64) {
        self.disturbance.advance_to(t);
    }
}

/// Whether every entry is finite, scanned without branches since it runs on every
/// state and derivative (the sliding-mode law's carry 44 entries): x·0 is ±0 for a
/// finite x and NaN otherwise, so a sum of them is NaN exactly when an entry is not
/// finite. Four partial sums keep the additions independent.
pub(super) fn all_finite(v: &[f64]) -> bool {
    let mut sums = [0.0; 4];
    let mut chunks = v.chunks_exact(4);
    for chunk in &mut chunks {
        for (sum, x) in sums.iter_mut().zip(chunk) {
            *sum += x * 0.0;
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
    sums.iter().sum::<f64>() + rest == 0.0
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn all_finite_finds_any_non_finite_entry() {
        for len in 0..10 {
            let v: Vec<f64> = (0..len).map(|i| [-0.0, 1e308, -3.5, 5e-324][i % 4]).collect();
            assert!(all_finite(&v), "{v:?}");
            for i in 0..len {
                for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                    let mut w = v.clone();
                    w[i] = bad;
                    assert!(!all_finite(&w), "{w:?}");
                }
            }
        }
    }
}
