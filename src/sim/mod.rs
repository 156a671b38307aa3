//! The closed loop as one ODE (plant state plus the scheme's own state), the run
//! loop with its early stop (model spec §5), and the run's result. The loop is
//! generic over the plant and its number N of degrees of freedom; [`simulate`]
//! picks the scenario's plant and runs the loop compiled for it.

pub mod digital;
pub mod integrator;
pub mod metrics;
pub mod rosenbrock;
pub mod signal;
pub mod trace;

use std::cell::Cell;

use nalgebra::{Const, Dyn};
use serde::Serialize;

use crate::control::{Command, Context, Controller};
use crate::model::{Actuator, Disturbance, Plant, PlantVisitor, Reference, Vector};
use crate::scenario::{Integrator, Scenario, ScenarioError};
use crate::scheme::Scheme;
use integrator::{Breach, Euler, FixedStep, Rk4, Stepper, System, Work};
pub use metrics::Metrics;
use rosenbrock::Ros2;
pub use signal::{Curves, Signal};
pub use trace::Trace;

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
struct TimeTerms<const N: usize> {
    t: f64,
    reference: Reference<N>,
    taud: Vector<N>,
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

    /// The reference and the disturbance at `t`, from the cache when `t` is its time.
    fn time_terms(&self, t: f64) -> TimeTerms<N> {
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
        if let Some(kappa) = &self.bound {
            // Written so that a NaN error also counts as reaching the bound.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if let Some(joint) = (0..N).find(|&i| !(e1[i].abs() < kappa[i])) {
                return Err(Breach::Barrier { joint });
            }
        }
        Ok((terms, e1, e2))
    }

    /// The sample at (t, x) with f(t, x) written into `dx`, or the breach when the
    /// state itself is outside the domain. Values computed from an admissible state
    /// (the torque, the derivative) are returned as they are, finite or not; a
    /// singular M leaves NaN in the accelerations.
    fn evaluate(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<Sample<N>, Breach> {
        let (terms, e1, e2) = self.errors(t, x)?;
        let q = Vector::<N>::from_column_slice(&x[..N]);
        let dq = Vector::<N>::from_column_slice(&x[N..2 * N]);
        let ctx = Context { t, q, dq, e1, e2 };
        let command = self
            .controller
            .command(&ctx, &x[Self::PLANT_STATES..], &mut dx[Self::PLANT_STATES..]);
        let tau = self.actuator.apply(&command.tau_c);
        let taud = terms.taud;
        let ddq = self
            .plant
            .acceleration(&q, &dq, &(tau + taud))
            .unwrap_or(Vector::<N>::repeat(f64::NAN));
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
    fn observe(&mut self, t: f64, x: &[f64]) -> Option<Sample<N>> {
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
fn all_finite(v: &[f64]) -> bool {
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

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Status {
    /// The run reached t_f.
    Ok,
    /// |e1,joint| of a constrained scheme reached κ during the step that began at `t`
    /// (joint counted from 1).
    Barrier { t: f64, joint: usize },
    /// A quantity turned non-finite in the step that began at `t`: the state, its
    /// derivative or the control torque (which can overflow while the state is still
    /// finite, e.g. exp(ζ²) near ζ ≈ 27).
    Diverged { t: f64 },
    /// The adaptive integrator could not keep its tolerance in the step that began
    /// at `t` within its budget (steps above 1e-10 s, at most 20,000 attempts per
    /// grid segment and 10 million per run) while the state stayed finite.
    StepBudget { t: f64 },
}

impl Status {
    /// The status name written to metrics.json: `ok`, `barrier`, `diverged` or
    /// `step_budget`.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Barrier { .. } => "barrier",
            Status::Diverged { .. } => "diverged",
            Status::StepBudget { .. } => "step_budget",
        }
    }

    /// The start time of the step that stopped the run; None when it ran to t_f.
    pub fn stop_time(&self) -> Option<f64> {
        match *self {
            Status::Ok => None,
            Status::Barrier { t, .. } | Status::Diverged { t } | Status::StepBudget { t } => Some(t),
        }
    }

    /// The status in words, for tables and the page, naming the degree of freedom
    /// by the plant's own name (`dofs`).
    pub fn describe(&self, dofs: &[crate::catalog::Dof]) -> String {
        match self {
            Status::Ok => "ran to the horizon".into(),
            Status::Barrier { t, joint } => {
                let name = dofs
                    .get(joint.wrapping_sub(1))
                    .map_or_else(|| format!("degree of freedom {joint}"), |d| d.name.to_string());
                format!("stopped at t = {t:.4} s: {name} reached the error bound κ")
            }
            Status::Diverged { t } => {
                format!("stopped at t = {t:.4} s: the state, its derivative or the control torque turned non-finite")
            }
            Status::StepBudget { t } => {
                format!("stopped at t = {t:.4} s: the adaptive integrator could not keep its tolerance within its step budget (the state was still finite)")
            }
        }
    }

    /// The status in plain words for a student, as the page and the embed API say
    /// it: "ran the 40 s" (`t_end`, the run's last time), or "stopped at 0.11 s:
    /// joint 2 reached its error bound". Times to three significant digits.
    pub fn plain(&self, dofs: &[crate::catalog::Dof], t_end: f64) -> String {
        let seconds = |t: f64| format!("{} s", crate::text::sig3(t));
        let Some(t) = self.stop_time() else {
            return format!("ran the {}", seconds(t_end));
        };
        let why = match self {
            Status::Barrier { joint, .. } => {
                let name = dofs
                    .get(joint.wrapping_sub(1))
                    .map_or("a degree of freedom", |d| d.name);
                format!("{name} reached its error bound")
            }
            Status::Diverged { .. } => "the simulation blew up (a value became infinite)".into(),
            _ => "the integrator could not keep its accuracy".into(),
        };
        format!("stopped at {}: {why}", seconds(t))
    }
}

/// Work done by a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stats {
    pub integrator: Integrator,
    pub dt: f64,
    /// Accepted integrator steps.
    pub steps: u64,
    /// Rejected step attempts (adaptive integrators).
    pub rejected: u64,
    /// Evaluations of the closed-loop right-hand side.
    pub rhs_evals: u64,
    /// Jacobian evaluations (implicit integrators).
    pub jacobians: u64,
}

/// The result of simulating one scheme.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub scheme: Scheme,
    /// The plant's name (`plant.model`).
    pub plant: &'static str,
    /// How the plant's degrees of freedom are named.
    pub dofs: &'static [crate::catalog::Dof],
    /// Whether the paper's Table 1 speaks of this plant.
    pub in_the_paper: bool,
    pub status: Status,
    pub trace: Trace,
    pub metrics: Metrics,
    pub stats: Stats,
}

impl Run {
    /// The run of `scheme` on `scenario`'s plant that ended with `status`: the
    /// plant's names are taken from the scenario, so both run loops build it alike.
    pub fn new(
        scenario: &Scenario,
        scheme: Scheme,
        status: Status,
        trace: Trace,
        metrics: Metrics,
        stats: Stats,
    ) -> Run {
        Run {
            scheme,
            plant: scenario.plant.name(),
            dofs: scenario.plant.dof_names(),
            in_the_paper: scenario.plant.in_the_paper(),
            status,
            trace,
            metrics,
            stats,
        }
    }

    /// Time of the last step point the run reached.
    pub fn t_end(&self) -> f64 {
        self.trace.last_time().unwrap_or(0.0)
    }
}

/// Simulates `scheme` on `scenario`: a pure function of its arguments.
pub fn simulate(scenario: &Scenario, scheme: Scheme) -> Result<Run, ScenarioError> {
    simulate_with(scenario, scheme, &mut |_| {})
}

/// The closed loop evaluated at its initial state, as the run's first stage sees
/// it: a one-point trace of every signal at t = 0, and the derivative of the whole
/// state (the plant's q̇ and q̈, then the scheme's own states: ζ̇ and dΘ̂/dt, or dŴ/dt).
pub fn initial_evaluation(scenario: &Scenario, scheme: Scheme) -> Result<(Trace, Vec<f64>), ScenarioError> {
    scenario.validate()?;
    struct Initial<'a>(&'a Scenario, Scheme);
    impl PlantVisitor for Initial<'_> {
        type Output = Result<(Trace, Vec<f64>), ScenarioError>;
        fn visit<const N: usize, P: Plant<N> + Clone>(self, plant: &P) -> Self::Output {
            initial_evaluation_of::<N, P>(plant.clone(), self.0, self.1)
        }
    }
    scenario.plant.accept(Initial(scenario, scheme))
}

fn initial_evaluation_of<const N: usize, P: Plant<N>>(
    plant: P,
    scenario: &Scenario,
    scheme: Scheme,
) -> Result<(Trace, Vec<f64>), ScenarioError> {
    let mut sys = ClosedLoop::new(plant, scenario, scheme.controller::<N>(scenario)?);
    let x = sys.initial_state(scenario);
    let mut dx = vec![0.0; sys.dim()];
    let sample = sys
        .evaluate(0.0, &x, &mut dx)
        .map_err(|_| ScenarioError::Invalid {
            field: "task.q0".into(),
            value: format!("{:?}", scenario.task.q0),
            allowed: "must give a finite initial state inside the error bound".into(),
        })?;
    let mut trace = Trace::with_capacity(1, N);
    trace.push(&sample);
    Ok((trace, dx))
}

/// Forward-Euler steps per grid segment for a discontinuous law under
/// `Integrator::Auto`.
const AUTO_EULER_SUBSTEPS: u32 = 40;

/// How many times a run reports its progress.
const PROGRESS_REPORTS: u64 = 100;

/// What a run tells as it goes. Both methods only read: a watched run computes the
/// same bits as an unwatched one.
pub trait Watch {
    /// The fraction of the horizon done, about every hundredth of the run.
    fn progress(&mut self, _fraction: f64) {}
    /// The trace as far as the run has got: rows from `from` on are new. Called
    /// after every [`Watch::chunk_points`] new output points and once at the end
    /// (where the rows may include the state a stopped run ended on).
    fn chunk(&mut self, _trace: &Trace, _from: usize) {}
    /// How many new output points make a chunk; 0 sends none before the end.
    fn chunk_points(&self) -> usize {
        0
    }
}

/// Watches a run's progress only.
struct Progress<'a>(&'a mut dyn FnMut(f64));

impl Watch for Progress<'_> {
    fn progress(&mut self, fraction: f64) {
        (self.0)(fraction)
    }
}

/// [`simulate`], calling `progress` with the fraction of the horizon done, about
/// every hundredth of the run.
pub fn simulate_with(
    scenario: &Scenario,
    scheme: Scheme,
    progress: &mut dyn FnMut(f64),
) -> Result<Run, ScenarioError> {
    simulate_watched(scenario, scheme, &mut Progress(progress))
}

/// [`simulate`], telling `watch` its progress and its trace in chunks as it goes.
///
/// The run steps through the grid t_n = n t_f / N, N = t_f / dt, which holds the
/// output grid (and, for the adaptive integrator, the noise grid's cell edges):
/// RK4 takes one step per segment, ROS2 as many as its error control needs. Every
/// step point enters the metrics; the output grid points enter the trace.
pub fn simulate_watched(
    scenario: &Scenario,
    scheme: Scheme,
    watch: &mut dyn Watch,
) -> Result<Run, ScenarioError> {
    scenario.validate()?;
    struct Simulation<'a, 'b>(&'a Scenario, Scheme, &'b mut dyn Watch);
    impl PlantVisitor for Simulation<'_, '_> {
        type Output = Result<Run, ScenarioError>;
        fn visit<const N: usize, P: Plant<N> + Clone>(self, plant: &P) -> Self::Output {
            run::<N, P>(plant.clone(), self.0, self.1, self.2)
        }
    }
    scenario.plant.accept(Simulation(scenario, scheme, watch))
}

/// The integrator for a closed loop of dimension `dim`: a neuroadaptive law's
/// (2N + 2 states) runs ROS2 on fixed-size matrices.
fn stepper<const N: usize, P: Plant<N>>(
    integrator: Integrator,
    substeps: u32,
    dim: usize,
    sim: &crate::scenario::SimParams,
) -> Box<dyn Stepper<ClosedLoop<N, P>>> {
    let ros2 = |dim| -> Box<dyn Stepper<ClosedLoop<N, P>>> {
        match dim {
            6 => Box::new(Ros2::<Const<6>>::new(dim, sim.rtol, sim.atol, sim.dt)),
            8 => Box::new(Ros2::<Const<8>>::new(dim, sim.rtol, sim.atol, sim.dt)),
            _ => Box::new(Ros2::<Dyn>::new(dim, sim.rtol, sim.atol, sim.dt)),
        }
    };
    match integrator {
        Integrator::Rk4 => Box::new(FixedStep::new(Rk4::new(dim), dim, substeps)),
        Integrator::Euler => Box::new(FixedStep::new(Euler, dim, substeps)),
        // `for_law` has resolved `Auto`.
        Integrator::Ros2 | Integrator::Auto => ros2(dim),
    }
}

/// The run loop for the plant `plant` of N degrees of freedom.
fn run<const N: usize, P: Plant<N>>(
    plant: P,
    scenario: &Scenario,
    scheme: Scheme,
    watch: &mut dyn Watch,
) -> Result<Run, ScenarioError> {
    if !scenario.digital.is_off() {
        return digital::run(plant, scenario, scheme, watch);
    }
    let chunk = watch.chunk_points();
    let mut shown = 0;
    let controller = scheme.controller::<N>(scenario)?;
    let mut sys = ClosedLoop::new(plant, scenario, controller);
    let dim = sys.dim();
    let sim = &scenario.sim;
    let integrator = sim.integrator.for_law(scheme.discontinuous());
    // Under `auto` a discontinuous law takes forty Euler steps per grid segment.
    let substeps = if sim.integrator == Integrator::Auto {
        AUTO_EULER_SUBSTEPS
    } else {
        1
    };
    let mut stepper = stepper::<N, P>(integrator, substeps, dim, sim);
    let mut x = sys.initial_state(scenario);
    let mut k1 = vec![0.0; dim];
    let (steps, every) = (sim.steps(), sim.output_every());
    let mut trace = Trace::with_capacity((steps / every + 2) as usize, N);
    let mut acc = metrics::Accumulator::<N>::new(&scenario.task.kappa_c, &scenario.actuator.tau_m);
    let mut status = Status::Ok;
    let mut work = Work::default();
    // Whether the last step point (the accumulator's last) is in the trace.
    let mut recorded = false;
    let report_every = (steps / PROGRESS_REPORTS).max(1);
    // n t_f / N rather than n dt: the grid times are then the correctly rounded
    // decimals (144.98, not 144.98000000000002) and the last one is t_f exactly.
    let grid = |n: u64| n as f64 * sim.t_f / steps as f64;
    for n in 0..=steps {
        if n % report_every == 0 {
            watch.progress(n as f64 / steps as f64);
        }
        let t = grid(n);
        sys.accept(t);
        work.rhs_evals += 1;
        let sample = match sys.derivatives(t, &x, &mut k1) {
            Ok(s) => s,
            Err(breach) => {
                status = stop(t, breach);
                break;
            }
        };
        acc.add(&sample);
        let record = n % every == 0 || n == steps;
        if record {
            trace.push(&sample);
            if chunk > 0 && trace.len() - shown >= chunk {
                watch.chunk(&trace, shown);
                shown = trace.len();
            }
        }
        recorded = record;
        if n == steps {
            break;
        }
        let mut visit = |s: &Sample<N>| {
            acc.add(s);
            recorded = false;
        };
        match stepper.advance(&mut sys, t, grid(n + 1), &mut x, &k1, &mut visit) {
            Ok(w) => work += w,
            Err((t_fail, breach)) => {
                status = stop(t_fail, breach);
                break;
            }
        }
    }
    // A stop in the first stage of a step leaves the state it started from
    // unrecorded: the trace still ends on it, with the values that stopped the run.
    if let Some(t_stop) = status.stop_time() {
        if acc.last().is_none_or(|s| s.t < t_stop) {
            if let Some(sample) = sys.observe(t_stop, &x) {
                if let (Some(previous), false) = (acc.last(), recorded) {
                    trace.push(previous);
                }
                if sample.is_finite() {
                    acc.add(&sample);
                }
                trace.push(&sample);
                recorded = true;
            }
        }
    }
    if let (Some(sample), false) = (acc.last(), recorded) {
        trace.push(sample);
    }
    watch.chunk(&trace, shown);
    let stats = Stats {
        integrator,
        dt: if integrator == Integrator::Ros2 {
            sim.dt
        } else {
            sim.dt / f64::from(substeps)
        },
        steps: work.steps,
        rejected: work.rejected,
        rhs_evals: work.rhs_evals,
        jacobians: work.jacobians,
    };
    Ok(Run::new(scenario, scheme, status, trace, acc.finish(), stats))
}

fn stop(t: f64, breach: Breach) -> Status {
    match breach {
        Breach::Barrier { joint } => Status::Barrier { t, joint: joint + 1 },
        Breach::NonFinite => Status::Diverged { t },
        Breach::StepBudget => Status::StepBudget { t },
    }
}

#[cfg(test)]
mod tests {
    use super::{all_finite, Status};
    use crate::model::{two_link, vessel};

    #[test]
    fn statuses_in_plain_words_name_the_time_and_the_degree_of_freedom() {
        let arm = &two_link::DOFS[..];
        assert_eq!(Status::Ok.plain(arm, 40.0), "ran the 40 s");
        assert_eq!(Status::Ok.plain(arm, 2.5), "ran the 2.5 s");
        assert_eq!(
            Status::Barrier { t: 0.11049, joint: 2 }.plain(arm, 0.1105),
            "stopped at 0.11 s: joint 2 reached its error bound"
        );
        assert_eq!(
            Status::Barrier { t: 1.2345, joint: 3 }.plain(&vessel::DOFS, 1.24),
            "stopped at 1.23 s: heading reached its error bound"
        );
        assert_eq!(
            Status::Diverged { t: 12.0 }.plain(arm, 12.0),
            "stopped at 12 s: the simulation blew up (a value became infinite)"
        );
        assert_eq!(
            Status::StepBudget { t: 0.000123456 }.plain(arm, 0.0002),
            "stopped at 0.000123 s: the integrator could not keep its accuracy"
        );
        // metrics.json keeps its own wording.
        assert_eq!(
            Status::Barrier { t: 0.11049, joint: 2 }.describe(arm),
            "stopped at t = 0.1105 s: joint 2 reached the error bound κ"
        );
    }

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
