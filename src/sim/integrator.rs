//! Integrators, separate from the model: a [`System`] gives derivatives, a stepper
//! advances its state. The caller evaluates the first stage itself (that evaluation
//! is also the observation of the state at the step's start), so no work is done
//! twice.

/// Why a state or a stage could not be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Breach {
    /// |e1,i| reached the error bound κ_i of a constrained scheme (0-based joint).
    Barrier { joint: usize },
    /// A state or derivative turned NaN or infinite.
    NonFinite,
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
}

/// Classic fourth-order Runge-Kutta with work buffers allocated once.
#[derive(Clone, Debug)]
pub struct Rk4 {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
    next: Vec<f64>,
}

impl Rk4 {
    pub fn new(dim: usize) -> Self {
        let z = vec![0.0; dim];
        Self {
            k2: z.clone(),
            k3: z.clone(),
            k4: z.clone(),
            stage: z.clone(),
            next: z,
        }
    }

    /// Number of derivative evaluations per step, the first (given) one included.
    pub const STAGES: u64 = 4;

    /// Advances `x` from `t` to `t + dt`, given k1 = f(t, x). On a breach in any
    /// stage or at the end, `x` is left as it was.
    pub fn step<S: System>(
        &mut self,
        sys: &mut S,
        t: f64,
        dt: f64,
        x: &mut [f64],
        k1: &[f64],
    ) -> Result<(), Breach> {
        fn axpy(out: &mut [f64], x: &[f64], h: f64, k: &[f64]) {
            for ((o, x), k) in out.iter_mut().zip(x).zip(k) {
                *o = x + h * k;
            }
        }
        let half = 0.5 * dt;
        axpy(&mut self.stage, x, half, k1);
        sys.derivatives(t + half, &self.stage, &mut self.k2)?;
        axpy(&mut self.stage, x, half, &self.k2);
        sys.derivatives(t + half, &self.stage, &mut self.k3)?;
        axpy(&mut self.stage, x, dt, &self.k3);
        sys.derivatives(t + dt, &self.stage, &mut self.k4)?;
        let sixth = dt / 6.0;
        for (i, next) in self.next.iter_mut().enumerate() {
            *next = x[i] + sixth * (k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        sys.admissible(t + dt, &self.next)?;
        x.copy_from_slice(&self.next);
        Ok(())
    }
}
