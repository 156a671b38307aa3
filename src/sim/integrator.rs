//! Integrators, separate from the model: a [`System`] gives derivatives, a stepper
//! advances its state over one segment of the run's time grid. The caller evaluates
//! the first stage at the segment's start itself (that evaluation is also the
//! observation of the state there), so no work is done twice.

/// Why a state or a stage could not be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Breach {
    /// |e1,i| reached the error bound κ_i of a constrained scheme (0-based joint).
    Barrier { joint: usize },
    /// A state, a derivative or the control torque turned NaN or infinite.
    NonFinite,
    /// Not a property of the state: an adaptive integrator ran out of its step
    /// budget (steps below its smallest, or too many attempts) while the state
    /// stayed finite and inside its domain.
    StepBudget,
}

/// An ODE x' = f(t, x) whose domain may be bounded.
pub trait System {
    /// What one evaluation reports besides the derivative.
    type Sample;
    /// Dimension of the state.
    fn dim(&self) -> usize;
    /// Writes f(t, x) into `dx`, or says why `x` is outside the domain.
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<Self::Sample, Breach>;
    /// Whether `x` is inside the domain at `t`.
    fn admissible(&self, t: f64, x: &[f64]) -> Result<(), Breach>;
    /// Told when a step has been accepted and the state now stands at `t`.
    fn accept(&mut self, _t: f64) {}
}

/// Work a stepper did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Work {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Evaluations of the right-hand side, the caller's first stages included.
    pub rhs_evals: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
}

impl std::ops::AddAssign for Work {
    fn add_assign(&mut self, o: Work) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evals += o.rhs_evals;
        self.jacobians += o.jacobians;
    }
}

/// Advances a system over one segment [t0, t1] of the run's time grid.
pub trait Stepper<S: System> {
    /// Moves `x` from `t0` to `t1`, given k1 = f(t0, x). Step points strictly inside
    /// the segment are shown to `visit`. On a breach, returns the start time of the
    /// step that could not be taken, with `x` the last accepted state.
    fn advance(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        k1: &[f64],
        visit: &mut dyn FnMut(&S::Sample),
    ) -> Result<Work, (f64, Breach)>;
}

/// A one-step explicit method, driven at a fixed step by [`FixedStep`].
pub trait Method {
    /// Right-hand-side evaluations per step besides the given first stage.
    const EXTRA_EVALS: u64;
    /// Writes into `next` the state at `t + dt` reached from `x` at `t`, given
    /// k1 = f(t, x), or says which stage could not be used. The caller checks the
    /// domain of `next`.
    fn step<S: System>(
        &mut self,
        sys: &mut S,
        t: f64,
        dt: f64,
        x: &[f64],
        k1: &[f64],
        next: &mut [f64],
    ) -> Result<(), Breach>;
}

/// out = x + h k.
fn axpy(out: &mut [f64], x: &[f64], h: f64, k: &[f64]) {
    for ((o, x), k) in out.iter_mut().zip(x).zip(k) {
        *o = x + h * k;
    }
}

/// Classic fourth-order Runge-Kutta, with work buffers allocated once.
#[derive(Clone, Debug)]
pub struct Rk4 {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
}

impl Rk4 {
    /// RK4 for states of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        let z = vec![0.0; dim];
        Self {
            k2: z.clone(),
            k3: z.clone(),
            k4: z.clone(),
            stage: z,
        }
    }
}

impl Method for Rk4 {
    const EXTRA_EVALS: u64 = 3;

    fn step<S: System>(
        &mut self,
        sys: &mut S,
        t: f64,
        dt: f64,
        x: &[f64],
        k1: &[f64],
        next: &mut [f64],
    ) -> Result<(), Breach> {
        let half = 0.5 * dt;
        axpy(&mut self.stage, x, half, k1);
        sys.derivatives(t + half, &self.stage, &mut self.k2)?;
        axpy(&mut self.stage, x, half, &self.k2);
        sys.derivatives(t + half, &self.stage, &mut self.k3)?;
        axpy(&mut self.stage, x, dt, &self.k3);
        sys.derivatives(t + dt, &self.stage, &mut self.k4)?;
        let sixth = dt / 6.0;
        for (i, next) in next.iter_mut().enumerate() {
            *next = x[i] + sixth * (k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        Ok(())
    }
}

/// Forward Euler. On a right-hand side that switches (the sliding-mode law's
/// b_δ S/||S||) every explicit method is first order near the switching surface,
/// and the numerical chattering there is set by the step alone; spending the
/// evaluations on shorter steps than RK4's then buys more accuracy per evaluation.
#[derive(Clone, Copy, Debug)]
pub struct Euler;

impl Method for Euler {
    const EXTRA_EVALS: u64 = 0;

    fn step<S: System>(
        &mut self,
        _sys: &mut S,
        _t: f64,
        dt: f64,
        x: &[f64],
        k1: &[f64],
        next: &mut [f64],
    ) -> Result<(), Breach> {
        axpy(next, x, dt, k1);
        Ok(())
    }
}

/// A one-step method taking a fixed number of equal steps per segment.
///
/// The end of a step inside the segment is the next step's first stage, and that
/// evaluation checks the state's domain before anything else: the state is checked
/// once, and the buffers of the current and the next point are swapped, not copied.
#[derive(Clone, Debug)]
pub struct FixedStep<M> {
    method: M,
    substeps: u32,
    /// The last accepted state and f there.
    x: Vec<f64>,
    k: Vec<f64>,
    /// The end of the step being taken and f there.
    next: Vec<f64>,
    k_next: Vec<f64>,
}

impl<M> FixedStep<M> {
    /// `method` on states of dimension `dim`, with `substeps` steps per segment.
    pub fn new(method: M, dim: usize, substeps: u32) -> Self {
        let z = vec![0.0; dim];
        Self {
            method,
            substeps: substeps.max(1),
            x: z.clone(),
            k: z.clone(),
            next: z.clone(),
            k_next: z,
        }
    }
}

impl<M: Method> FixedStep<M> {
    /// The steps of [`Stepper::advance`] from `self.x`, leaving the last accepted
    /// state in `self.x`.
    fn steps<S: System>(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        visit: &mut dyn FnMut(&S::Sample),
    ) -> Result<(), (f64, Breach)> {
        let m = self.substeps;
        let h = (t1 - t0) / f64::from(m);
        let time = |i: u32| if i == m { t1 } else { t0 + f64::from(i) * h };
        for i in 0..m {
            let (t, t_next) = (time(i), time(i + 1));
            // t + (t_next - t) is t_next exactly (Sterbenz), so a step ends on the
            // time its successor starts from.
            self.method
                .step(sys, t, t_next - t, &self.x, &self.k, &mut self.next)
                .map_err(|b| (t, b))?;
            if i + 1 == m {
                // The caller evaluates the segment's end.
                sys.admissible(t_next, &self.next).map_err(|b| (t, b))?;
                std::mem::swap(&mut self.x, &mut self.next);
                break;
            }
            let evaluation = sys.derivatives(t_next, &self.next, &mut self.k_next);
            if evaluation.is_err() {
                // Outside the domain, the step was not taken; otherwise its end was
                // reached and the evaluation there failed.
                sys.admissible(t_next, &self.next).map_err(|b| (t, b))?;
            }
            std::mem::swap(&mut self.x, &mut self.next);
            std::mem::swap(&mut self.k, &mut self.k_next);
            sys.accept(t_next);
            visit(&evaluation.map_err(|b| (t_next, b))?);
        }
        Ok(())
    }
}

impl<S: System, M: Method> Stepper<S> for FixedStep<M> {
    /// `substeps` equal steps over the segment.
    fn advance(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        k1: &[f64],
        visit: &mut dyn FnMut(&S::Sample),
    ) -> Result<Work, (f64, Breach)> {
        self.x.copy_from_slice(x);
        self.k.copy_from_slice(k1);
        let result = self.steps(sys, t0, t1, visit);
        x.copy_from_slice(&self.x);
        result?;
        let m = u64::from(self.substeps);
        Ok(Work {
            steps: m,
            rejected: 0,
            rhs_evals: M::EXTRA_EVALS * m + (m - 1),
            jacobians: 0,
        })
    }
}
