//! Sampled-data control: the controller as a computer runs it. At each sampling
//! instant t_k = k T_s it reads the measured q (an encoder's counts) and q̇ (exact,
//! or the backward difference of the measured q), computes its command from its
//! own states and advances them by one forward-Euler step of their update laws;
//! the torque, saturated and quantised by the DAC, is held until the next sample
//! (or, with a one-sample computation delay, applied from the next sample on).
//! Between samples only the plant and the disturbance evolve, a smooth ODE taken
//! by RK4 steps of h = min(dt, T_s) that land on the samples, the output grid and
//! the noise grid's cell edges. Model readings: docs/model-readings.md.

use super::integrator::{Breach, System};
use super::{all_finite, metrics, stop, ClosedLoop, Run, Sample, Stats, Status, Trace, Watch};
use crate::control::{Command, Context};
use crate::model::{Plant, Vector};
use crate::scenario::digital::{DigitalParams, RateMeasure};
use crate::scenario::{Integrator, Scenario, ScenarioError};
use crate::scheme::Scheme;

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

/// One plant state's derivative under the torque `tau` held: (q̇, q̈).
fn plant_rate<const N: usize, P: Plant<N>>(
    sys: &ClosedLoop<N, P>,
    t: f64,
    (q, dq): &PlantState<N>,
    tau: &Vector<N>,
) -> PlantState<N> {
    let taud = sys.time_terms(t).taud;
    let ddq = sys
        .plant
        .acceleration(q, dq, &(tau + taud))
        .unwrap_or(Vector::<N>::repeat(f64::NAN));
    (*dq, ddq)
}

/// One RK4 step of the plant from t to t + h under the torque `tau` held.
fn rk4_step<const N: usize, P: Plant<N>>(
    sys: &ClosedLoop<N, P>,
    t: f64,
    h: f64,
    x: &PlantState<N>,
    tau: &Vector<N>,
) -> PlantState<N> {
    let at = |k: &PlantState<N>, c: f64| (x.0 + c * k.0, x.1 + c * k.1);
    let k1 = plant_rate(sys, t, x, tau);
    let k2 = plant_rate(sys, t + 0.5 * h, &at(&k1, 0.5 * h), tau);
    let k3 = plant_rate(sys, t + 0.5 * h, &at(&k2, 0.5 * h), tau);
    let k4 = plant_rate(sys, t + h, &at(&k3, h), tau);
    let w = h / 6.0;
    (
        x.0 + w * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
        x.1 + w * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
    )
}

/// The run loop of a sampled-data controller (`scenario.digital.ts > 0`).
pub(super) fn run<const N: usize, P: Plant<N>>(
    plant: P,
    scenario: &Scenario,
    scheme: Scheme,
    watch: &mut dyn Watch,
) -> Result<Run, ScenarioError> {
    let d = &scenario.digital;
    let sim = &scenario.sim;
    let mut sys = ClosedLoop::new(plant, scenario, scheme.controller::<N>(scenario)?);
    let per_sample = d.plant_steps(sim.dt);
    let h = d.ts / per_sample as f64;
    let steps = (sim.t_f / h).round() as u64;
    let every = ((sim.out_dt / h).round() as u64).max(1);
    // n t_f / N as in continuous time, and t_f itself at the end.
    let grid = |n: u64| {
        if n == steps {
            sim.t_f
        } else {
            n as f64 * sim.t_f / steps as f64
        }
    };
    let io = Converters::<N>::new(d, &scenario.actuator.tau_m);

    let mut x: PlantState<N> = (
        Vector::<N>::from_column_slice(&scenario.task.q0),
        Vector::<N>::from_column_slice(&scenario.task.dq0),
    );
    let mut z = vec![0.0; sys.controller.state_len()];
    sys.controller.initial_state(&mut z);
    let mut dz = vec![0.0; z.len()];
    let zero = Vector::<N>::zeros();
    // The command shown in the trace (the latest one computed), the torque applied
    // now, and with a delay the one computed last, to apply from the next sample.
    let mut shown: Option<Command<N>> = None;
    let mut applied = zero;
    let mut waiting = zero;
    let mut q_before: Option<Vector<N>> = None;

    let chunk = watch.chunk_points();
    let mut chunked = 0;
    let mut trace = Trace::with_capacity((steps / every + 2) as usize, N);
    let mut acc = metrics::Accumulator::<N>::new(&scenario.task.kappa_c, &scenario.actuator.tau_m);
    let mut status = Status::Ok;
    let mut unrecorded: Option<Sample<N>> = None;
    let mut plant_evals = 0u64;
    let report_every = (steps / super::PROGRESS_REPORTS).max(1);
    for n in 0..=steps {
        if n % report_every == 0 {
            watch.progress(n as f64 / steps as f64);
        }
        let t = grid(n);
        sys.accept(t);
        let terms = sys.time_terms(t);
        let reference = terms.reference;
        if !all_finite(x.0.as_slice()) || !all_finite(x.1.as_slice()) {
            status = stop(t, Breach::NonFinite);
            // The trace ends on the last finite state.
            if let Some(sample) = unrecorded.take() {
                trace.push(&sample);
            }
            break;
        }
        if n % per_sample == 0 {
            let q_m = io.measure(&x.0);
            let dq_m = match io.rate {
                RateMeasure::Exact => x.1,
                RateMeasure::Difference => q_before.map_or(zero, |before| (q_m - before) / d.ts),
            };
            q_before = Some(q_m);
            let ctx = Context {
                t,
                q: q_m,
                dq: dq_m,
                e1: q_m - reference.q,
                e2: dq_m - reference.dq,
            };
            if let Some(kappa) = &sys.bound {
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                if let Some(joint) = (0..N).find(|&i| !(ctx.e1[i].abs() < kappa[i])) {
                    status = stop(t, Breach::Barrier { joint });
                }
            }
            if status == Status::Ok {
                let command = sys.controller.command(&ctx, &z, &mut dz);
                if !all_finite(command.tau_c.as_slice()) || !all_finite(&dz) {
                    status = stop(t, Breach::NonFinite);
                } else {
                    for (zi, dzi) in z.iter_mut().zip(&dz) {
                        *zi += d.ts * dzi; // forward Euler of the update laws
                    }
                    let tau = io.dac(&sys.actuator.apply(&command.tau_c));
                    if d.delay == 0 {
                        applied = tau;
                    } else {
                        applied = waiting;
                        waiting = tau;
                    }
                }
                shown = Some(command);
            }
        }
        // Without a first command (its measured error outside the bound) there is
        // nothing to show.
        let Some(command) = shown else { break };
        let sample = Sample {
            t,
            q: x.0,
            qd: reference.q,
            e1: x.0 - reference.q,
            e2: x.1 - reference.dq,
            tau: applied,
            taud: terms.taud,
            command,
        };
        if sample.is_finite() {
            acc.add(&sample);
        }
        // The trace ends on the state a stopped run reached.
        if n % every == 0 || n == steps || status != Status::Ok {
            trace.push(&sample);
            unrecorded = None;
            if chunk > 0 && trace.len() - chunked >= chunk {
                watch.chunk(&trace, chunked);
                chunked = trace.len();
            }
        } else {
            unrecorded = Some(sample);
        }
        if n == steps || status != Status::Ok {
            break;
        }
        x = rk4_step(&sys, t, grid(n + 1) - t, &x, &applied);
        plant_evals += 4;
    }
    watch.chunk(&trace, chunked);
    let stats = Stats {
        integrator: Integrator::Rk4,
        dt: h,
        steps: plant_evals / 4,
        rejected: 0,
        rhs_evals: plant_evals,
        jacobians: 0,
    };
    Ok(Run::new(scenario, scheme, status, trace, acc.finish(), stats))
}
