//! Sampled-data control: the controller as a computer runs it. At each sampling
//! instant t_k = k T_s it reads the measured q (an encoder's counts) and q̇ (exact,
//! or the backward difference of the measured q), computes its command from its
//! own states and advances them by one forward-Euler step of their update laws;
//! the torque, saturated and quantised by the DAC, is held until the next sample
//! (or, with a one-sample computation delay, applied from the next sample on).
//! Between samples only the plant and the disturbance evolve, a smooth ODE taken
//! by RK4 steps of h = min(dt, T_s) that land on the samples, the output grid and
//! the noise grid's cell edges. Model readings: docs/model-readings.md.

use super::closed_loop::{all_finite, ClosedLoop, Sample};
use super::integrator::{Breach, System};
use super::recorder::{Grid, GridStepper, Recorder};
use super::{stop, Stats, Status};
use crate::control::{Command, Context};
use crate::model::{Plant, Reference, Vector};
use crate::scenario::digital::{DigitalParams, RateMeasure};
use crate::scenario::{Integrator, Scenario};

/// What the controller reads and applies.
struct Converters<const N: usize> {
    /// Encoder step of q, or None for exact.
    q_step: Option<f64>,
    rate: RateMeasure,
    /// DAC step of each degree of freedom, or None for exact.
    tau_step: Option<Vector<N>>,
    tau_m: Vector<N>,
}

impl<const N: usize> Converters<N> {
    fn new(d: &DigitalParams, tau_m: &[f64]) -> Self {
        let tau_m = Vector::<N>::from_column_slice(tau_m);
        Self {
            q_step: (d.q_counts > 0).then(|| std::f64::consts::TAU / d.q_counts as f64),
            rate: d.dq,
            tau_step: (d.tau_bits > 0).then(|| tau_m / 2f64.powi(d.tau_bits as i32 - 1)),
            tau_m,
        }
    }

    fn measure(&self, q: &Vector<N>) -> Vector<N> {
        match self.q_step {
            Some(step) => q.map(|v| (v / step).round() * step),
            None => *q,
        }
    }

    fn dac(&self, tau: &Vector<N>) -> Vector<N> {
        match &self.tau_step {
            Some(step) => Vector::<N>::from_fn(|i, _| {
                ((tau[i] / step[i]).round() * step[i]).clamp(-self.tau_m[i], self.tau_m[i])
            }),
            None => *tau,
        }
    }
}

/// The plant's state [q, q̇].
type PlantState<const N: usize> = (Vector<N>, Vector<N>);

/// One RK4 step of the plant from t to t + h under the torque `tau` held. Not the
/// integrator module's [`Rk4`](super::integrator::Rk4): that one sums the stages
/// as k1 + 2 (k2 + k3) + k4 over the whole closed-loop state and checks each
/// stage's domain, this one as k1 + 2 k2 + 2 k3 + k4 over the plant alone, which
/// rounds differently, and the sampled-data results are fixed with these bits.
fn rk4_step<const N: usize, P: Plant<N>>(
    sys: &ClosedLoop<N, P>,
    t: f64,
    h: f64,
    x: &PlantState<N>,
    tau: &Vector<N>,
) -> PlantState<N> {
    let rate = |t: f64, (q, dq): &PlantState<N>| sys.plant_rate(t, q, dq, tau);
    let at = |k: &PlantState<N>, c: f64| (x.0 + c * k.0, x.1 + c * k.1);
    let k1 = rate(t, x);
    let k2 = rate(t + 0.5 * h, &at(&k1, 0.5 * h));
    let k3 = rate(t + 0.5 * h, &at(&k2, 0.5 * h));
    let k4 = rate(t + h, &at(&k3, h));
    let w = h / 6.0;
    (
        x.0 + w * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
        x.1 + w * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
    )
}

/// A sampled-data controller (`scenario.digital` not all zero) on the closed
/// loop's plant: the plant's state, the controller's states and what is held
/// between samples.
pub(super) struct Digital<const N: usize, P: Plant<N>> {
    sys: ClosedLoop<N, P>,
    io: Converters<N>,
    /// T_s.
    ts: f64,
    /// Whether the command computed at a sample is applied from the next one.
    delayed: bool,
    /// Plant steps per sample.
    per_sample: u64,
    /// The plant step h = T_s / `per_sample`.
    h: f64,
    x: PlantState<N>,
    /// The controller's states and their rates.
    z: Vec<f64>,
    dz: Vec<f64>,
    /// The command shown in the trace (the latest one computed), the torque
    /// applied now, and with a delay the one computed last, to apply from the
    /// next sample.
    shown: Option<Command<N>>,
    applied: Vector<N>,
    waiting: Vector<N>,
    /// The measured q at the previous sample.
    q_before: Option<Vector<N>>,
    plant_evals: u64,
}

impl<const N: usize, P: Plant<N>> Digital<N, P> {
    /// The sampled-data controller of `scenario` on `sys`, with its run's grid:
    /// plant steps of h = T_s / k ≤ dt landing on every sample, on the output grid
    /// and on the noise grid's cell edges.
    pub(super) fn new(sys: ClosedLoop<N, P>, scenario: &Scenario) -> (Self, Grid) {
        let d = &scenario.digital;
        let sim = &scenario.sim;
        let per_sample = d.plant_steps(sim.dt);
        let h = d.ts / per_sample as f64;
        let steps = (sim.t_f / h).round() as u64;
        let every = ((sim.out_dt / h).round() as u64).max(1);
        let z = sys.initial_controller_state();
        let zero = Vector::<N>::zeros();
        let digital = Self {
            io: Converters::<N>::new(d, &scenario.actuator.tau_m),
            ts: d.ts,
            delayed: d.delay != 0,
            per_sample,
            h,
            x: (
                Vector::<N>::from_column_slice(&scenario.task.q0),
                Vector::<N>::from_column_slice(&scenario.task.dq0),
            ),
            dz: vec![0.0; z.len()],
            z,
            shown: None,
            applied: zero,
            waiting: zero,
            q_before: None,
            plant_evals: 0,
            sys,
        };
        (digital, Grid::new(steps, every, sim.t_f, true))
    }

    /// The sampling instant at `t`: the controller reads the converters, computes
    /// its command and advances its states by one forward-Euler step; the torque
    /// goes out through the DAC, now or at the next sample. A measured error at
    /// the bound or a non-finite command stops the run.
    fn sample(&mut self, t: f64, reference: &Reference<N>) -> Result<(), Status> {
        let q_m = self.io.measure(&self.x.0);
        let dq_m = match self.io.rate {
            RateMeasure::Exact => self.x.1,
            RateMeasure::Difference => self
                .q_before
                .map_or(Vector::<N>::zeros(), |before| (q_m - before) / self.ts),
        };
        self.q_before = Some(q_m);
        let ctx = Context {
            t,
            q: q_m,
            dq: dq_m,
            e1: q_m - reference.q,
            e2: dq_m - reference.dq,
        };
        if let Some(joint) = self.sys.breached_joint(&ctx.e1) {
            return Err(stop(t, Breach::Barrier { joint }));
        }
        let command = self.sys.command(&ctx, &self.z, &mut self.dz);
        self.shown = Some(command);
        if !all_finite(command.tau_c.as_slice()) || !all_finite(&self.dz) {
            return Err(stop(t, Breach::NonFinite));
        }
        for (zi, dzi) in self.z.iter_mut().zip(&self.dz) {
            *zi += self.ts * dzi; // forward Euler of the update laws
        }
        let tau = self.io.dac(&self.sys.actuate(&command.tau_c));
        if self.delayed {
            self.applied = self.waiting;
            self.waiting = tau;
        } else {
            self.applied = tau;
        }
        Ok(())
    }
}

impl<const N: usize, P: Plant<N>> GridStepper<N> for Digital<N, P> {
    /// The plant's state at the grid point, after the controller's sample when
    /// one falls there. Only finite samples enter the metrics; the trace ends on
    /// the sample a stop at a sampling instant reached, or after a non-finite
    /// state on the last finite one.
    fn arrive(&mut self, n: u64, t: f64, record: &mut Recorder<'_, N>) -> Result<(), Status> {
        self.sys.accept(t);
        let terms = self.sys.time_terms(t);
        let reference = terms.reference;
        if !all_finite(self.x.0.as_slice()) || !all_finite(self.x.1.as_slice()) {
            return Err(stop(t, Breach::NonFinite));
        }
        let sampled = if n % self.per_sample == 0 {
            self.sample(t, &reference)
        } else {
            Ok(())
        };
        // Without a first command (its measured error was outside the bound, and
        // `sampled` is that stop) there is nothing to show.
        let Some(command) = self.shown else {
            return sampled;
        };
        let sample = Sample {
            t,
            q: self.x.0,
            qd: reference.q,
            e1: self.x.0 - reference.q,
            e2: self.x.1 - reference.dq,
            tau: self.applied,
            taud: terms.taud,
            command,
        };
        if sample.is_finite() {
            record.measure(&sample);
        }
        record.reach(&sample, record.is_output(n) || sampled.is_err());
        sampled
    }

    /// One RK4 step of the plant alone under the torque held.
    fn advance(&mut self, t: f64, t_next: f64, _record: &mut Recorder<'_, N>) -> Result<(), Status> {
        self.x = rk4_step(&self.sys, t, t_next - t, &self.x, &self.applied);
        self.plant_evals += 4;
        Ok(())
    }

    /// A stop at a sampling instant has shown its sample already; a stop on a
    /// non-finite state has none to show.
    fn observe_stop(&mut self, _t_stop: f64) -> Option<Sample<N>> {
        None
    }

    fn stats(&self) -> Stats {
        Stats {
            integrator: Integrator::Rk4,
            dt: self.h,
            steps: self.plant_evals / 4,
            rejected: 0,
            rhs_evals: self.plant_evals,
            jacobians: 0,
        }
    }
}
