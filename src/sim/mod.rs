//! Simulating one scheme on one scenario: the entry points, how a run ended
//! (its early stop, model spec §5), the work it did and its result. The closed
//! loop, the one run loop with its recorder, and the two steppers that move it
//! (continuous-time and sampled-data control) live in the submodules; the loop is
//! generic over the plant and its number N of degrees of freedom, and
//! [`simulate`] picks the scenario's plant and runs the loop compiled for it.

mod closed_loop;
mod continuous;
mod digital;
pub mod integrator;
pub mod metrics;
mod recorder;
pub mod rosenbrock;
pub mod signal;
mod sliding;
pub mod trace;

use serde::Serialize;

use crate::model::{Plant, PlantVisitor};
use crate::scenario::{Integrator, Scenario, ScenarioError};
use crate::scheme::Scheme;
pub use closed_loop::{ClosedLoop, Sample};
use continuous::Continuous;
use digital::Digital;
use integrator::{Breach, System};
pub use metrics::Metrics;
use recorder::{run_on_grid, Recorder};
pub use signal::{Curves, Signal};
use sliding::Sliding;
pub use trace::Trace;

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
    /// The run of `scheme` on `scenario`'s plant that ended with `status`, with the
    /// plant's names taken from the scenario.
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
    scenario.plant.accept(Initial(scenario, scheme))?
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
    scenario.plant.accept(Simulation(scenario, scheme, watch))?
}

/// The run loop for the plant `plant` of N degrees of freedom, moved by the
/// continuous closed loop or, when the scenario asks for one, a sampled-data
/// controller.
fn run<const N: usize, P: Plant<N>>(
    plant: P,
    scenario: &Scenario,
    scheme: Scheme,
    watch: &mut dyn Watch,
) -> Result<Run, ScenarioError> {
    let sys = ClosedLoop::new(plant, scenario, scheme.controller::<N>(scenario)?);
    let integrator = scenario.sim.integrator.for_law(scheme.discontinuous());
    let (status, trace, metrics, stats) = if !scenario.digital.is_off() {
        let (stepper, grid) = Digital::new(sys, scenario);
        run_on_grid(stepper, Recorder::new(scenario, grid, watch))
    } else if integrator == Integrator::Sliding {
        let (stepper, grid) = Sliding::new(sys, scenario, sliding::AUTO_SUBSTEPS);
        run_on_grid(stepper, Recorder::new(scenario, grid, watch))
    } else {
        let (stepper, grid) = Continuous::new(sys, scenario, scheme.discontinuous());
        run_on_grid(stepper, Recorder::new(scenario, grid, watch))
    };
    Ok(Run::new(scenario, scheme, status, trace, metrics, stats))
}

/// The status of a run stopped by `breach` in the step that began at `t`.
fn stop(t: f64, breach: Breach) -> Status {
    match breach {
        Breach::Barrier { joint } => Status::Barrier { t, joint: joint + 1 },
        Breach::NonFinite => Status::Diverged { t },
        Breach::StepBudget => Status::StepBudget { t },
    }
}

#[cfg(test)]
mod tests {
    use super::Status;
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
}
