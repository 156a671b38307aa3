//! Continuous-time control: the closed loop as one ODE, advanced over each grid
//! segment by the scenario's integrator (RK4 or forward Euler at a fixed step, or
//! ROS2 with error control). Every step point enters the metrics.

use nalgebra::{Const, Dyn};

use super::closed_loop::{ClosedLoop, Sample};
use super::integrator::{Euler, FixedStep, Rk4, Stepper, System, Work};
use super::recorder::{Grid, GridStepper, Recorder};
use super::rosenbrock::Ros2;
use super::{stop, Stats, Status};
use crate::model::Plant;
use crate::scenario::{Integrator, Scenario, SimParams};

/// The closed loop, its state and the integrator that advances it.
pub(super) struct Continuous<const N: usize, P: Plant<N>> {
    sys: ClosedLoop<N, P>,
    integrator: Integrator,
    dt: f64,
    stepper: Box<dyn Stepper<ClosedLoop<N, P>>>,
    x: Vec<f64>,
    /// f at the current grid point: the first stage of the step from it.
    k1: Vec<f64>,
    work: Work,
}

impl<const N: usize, P: Plant<N>> Continuous<N, P> {
    /// The closed loop `sys` at its initial state, with the integrator the
    /// scenario asks for (`discontinuous`: the scheme's law switches), and its
    /// run's grid: t_f / dt segments, output every out_dt.
    pub(super) fn new(sys: ClosedLoop<N, P>, scenario: &Scenario, discontinuous: bool) -> (Self, Grid) {
        let sim = &scenario.sim;
        let integrator = sim.integrator.for_law(discontinuous);
        let dim = sys.dim();
        let continuous = Self {
            stepper: stepper::<N, P>(integrator, dim, sim),
            x: sys.initial_state(scenario),
            k1: vec![0.0; dim],
            sys,
            integrator,
            dt: sim.dt,
            work: Work::default(),
        };
        let grid = Grid::new(sim.steps(), sim.output_every(), sim.t_f, false);
        (continuous, grid)
    }
}

/// The integrator for a closed loop of dimension `dim`: a neuroadaptive law's
/// (2N + 2 states) runs ROS2 on fixed-size matrices.
fn stepper<const N: usize, P: Plant<N>>(
    integrator: Integrator,
    dim: usize,
    sim: &SimParams,
) -> Box<dyn Stepper<ClosedLoop<N, P>>> {
    let ros2 = |dim| -> Box<dyn Stepper<ClosedLoop<N, P>>> {
        match dim {
            6 => Box::new(Ros2::<Const<6>>::new(dim, sim.rtol, sim.atol, sim.dt)),
            8 => Box::new(Ros2::<Const<8>>::new(dim, sim.rtol, sim.atol, sim.dt)),
            _ => Box::new(Ros2::<Dyn>::new(dim, sim.rtol, sim.atol, sim.dt)),
        }
    };
    match integrator {
        Integrator::Rk4 => Box::new(FixedStep::new(Rk4::new(dim), dim, 1)),
        Integrator::Euler => Box::new(FixedStep::new(Euler, dim, 1)),
        // `for_law` has resolved `Auto`; the sliding solution has its own stepper.
        Integrator::Ros2 | Integrator::Auto | Integrator::Sliding => ros2(dim),
    }
}

impl<const N: usize, P: Plant<N>> GridStepper<N> for Continuous<N, P> {
    /// Evaluates the closed loop at the grid point: the observation there, and the
    /// first stage of the step from it.
    fn arrive(&mut self, n: u64, t: f64, record: &mut Recorder<'_, N>) -> Result<(), Status> {
        self.sys.accept(t);
        self.work.rhs_evals += 1;
        let sample = self
            .sys
            .derivatives(t, &self.x, &mut self.k1)
            .map_err(|breach| stop(t, breach))?;
        record.measure(&sample);
        record.reach(&sample, record.is_output(n));
        Ok(())
    }

    fn advance(&mut self, t: f64, t_next: f64, record: &mut Recorder<'_, N>) -> Result<(), Status> {
        let mut visit = |s: &Sample<N>| {
            record.measure(s);
            record.reach(s, false);
        };
        let work = self
            .stepper
            .advance(&mut self.sys, t, t_next, &mut self.x, &self.k1, &mut visit)
            .map_err(|(t_fail, breach)| stop(t_fail, breach))?;
        self.work += work;
        Ok(())
    }

    /// The state a stopped run ended on, evaluated when it is still admissible.
    fn observe_stop(&mut self, t_stop: f64) -> Option<Sample<N>> {
        self.sys.observe(t_stop, &self.x)
    }

    fn stats(&self) -> Stats {
        Stats {
            integrator: self.integrator,
            dt: self.dt,
            steps: self.work.steps,
            rejected: self.work.rejected,
            rhs_evals: self.work.rhs_evals,
            jacobians: self.work.jacobians,
        }
    }
}
