//! ROS2, the two-stage L-stable Rosenbrock W-method of Verwer, Spee, Blom and
//! Hundsdorfer (SIAM J. Sci. Comput. 20, 1999), with step-size control from its
//! embedded first-order solution. The closed loop is stiff (model spec §5: rates
//! near 1e4 s⁻¹ once ζ is in a stabilising lobe), which caps an explicit method's
//! step near 1e-4 s; an L-stable method damps the fast modes at any step, so its
//! step is set by accuracy alone. As a W-method it keeps order two with an
//! approximate Jacobian, so a finite-difference Jacobian is reused over many steps.
//!
//! For y' = F(t, y), with W = I − γhJ, J ≈ ∂F/∂y, F_t ≈ ∂F/∂t and γ = 1 + 1/√2:
//!
//! ```text
//! W k1 = F(t, y) + γh F_t
//! W k2 = F(t + h, y + h k1) − 2 k1 − γh F_t
//! y⁺   = y + 3/2 h k1 + 1/2 h k2,  error estimate h/2 (k1 + k2)
//! ```
//!
//! (the time terms are those of the method applied to the autonomous form with t as
//! a state).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimMin, OMatrix, OVector, LU};

use super::integrator::{Breach, Stepper, System, Work};

const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
/// Accepted steps between Jacobian refreshes.
const JACOBIAN_AGE: u32 = 20;
/// Relative change of h within which the factorised W is kept: the grid's segments
/// differ in their last bits, and a W-method keeps its order with any W this close.
const H_REUSE: f64 = 1e-9;
/// Error norms of a rejected step below this keep the Jacobian.
const NEAR_MISS: f64 = 4.0;
/// Smallest step tried before a breach stops the run, in s.
const H_MIN: f64 = 1e-10;
/// Most step attempts within one segment of the run's grid: past this the loop is
/// too fast for the tolerance and the run stops rather than crawl.
const MAX_ATTEMPTS: u64 = 20_000;
/// Most step attempts in a whole run, the same budget as a fixed-step run's.
const MAX_RUN_ATTEMPTS: u64 = crate::scenario::MAX_STEPS as u64;

/// The LU of W = I − γhJ and the step h it was made for.
type Factored<D> = Option<(f64, LU<f64, D, D>)>;

/// ROS2 with its work buffers, Jacobian and factorised iteration matrix, for states
/// of dimension `D`: a `Const` dimension keeps every matrix on the stack, so a step
/// allocates nothing; `Dyn` takes any other size on the heap (a refactorisation then
/// allocates).
pub struct Ros2<D: Dim + DimMin<D, Output = D>>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    rtol: f64,
    atol: f64,
    /// The step the controller proposes next.
    h: f64,
    /// Step attempts so far in the run.
    attempts: u64,
    jac: OMatrix<f64, D, D>,
    ft: OVector<f64, D>,
    age: u32,
    lu: Factored<D>,
    f0: Vec<f64>,
    f2: Vec<f64>,
    probe: Vec<f64>,
    stage: Vec<f64>,
    next: Vec<f64>,
    k1: OVector<f64, D>,
    k2: OVector<f64, D>,
}

impl<D: Dim + DimMin<D, Output = D>> Ros2<D>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// A stepper for states of dimension `dim` (which `D` must admit), first trying
    /// steps of `h0`.
    pub fn new(dim: usize, rtol: f64, atol: f64, h0: f64) -> Self {
        let z = vec![0.0; dim];
        let d = D::from_usize(dim);
        Self {
            rtol,
            atol,
            h: h0,
            attempts: 0,
            jac: OMatrix::zeros_generic(d, d),
            ft: OVector::zeros_generic(d, nalgebra::U1),
            age: JACOBIAN_AGE,
            lu: None,
            f0: z.clone(),
            f2: z.clone(),
            probe: z.clone(),
            stage: z.clone(),
            next: z,
            k1: OVector::zeros_generic(d, nalgebra::U1),
            k2: OVector::zeros_generic(d, nalgebra::U1),
        }
    }

    /// Finite-difference J and F_t at (t, x), where f(t, x) = `self.f0`. A probe
    /// that leaves the domain is taken on the other side.
    fn refresh_jacobian<S: System>(&mut self, sys: &mut S, t: f64, x: &[f64]) -> u64 {
        let mut evals = 0;
        let n = x.len();
        for j in 0..n {
            let delta = 1e-7 * x[j].abs().max(1.0);
            let mut column = None;
            for d in [delta, -delta] {
                self.stage.copy_from_slice(x);
                self.stage[j] += d;
                evals += 1;
                if sys.derivatives(t, &self.stage, &mut self.probe).is_ok() {
                    column = Some(d);
                    break;
                }
            }
            for i in 0..n {
                self.jac[(i, j)] = column.map_or(0.0, |d| (self.probe[i] - self.f0[i]) / d);
            }
        }
        let dt = 1e-7 * t.abs().max(1.0);
        evals += 1;
        let ok = sys.derivatives(t + dt, x, &mut self.probe).is_ok();
        for i in 0..n {
            self.ft[i] = if ok {
                (self.probe[i] - self.f0[i]) / dt
            } else {
                0.0
            };
        }
        self.age = 0;
        self.lu = None;
        evals
    }

    /// LU of W = I − γhJ, kept while J stays and h changes by rounding only.
    fn factor(&mut self, h: f64) -> bool {
        if !matches!(&self.lu, Some((hf, _)) if (h - hf).abs() <= H_REUSE * hf) {
            let mut w = self.jac.clone() * (-GAMMA * h);
            for i in 0..w.nrows() {
                w[(i, i)] += 1.0;
            }
            self.lu = Some((h, LU::new(w)));
        }
        self.lu.as_ref().is_some_and(|(_, lu)| lu.is_invertible())
    }

    /// Solves W v = rhs in place with the factorised W.
    fn solve(lu: &Factored<D>, v: &mut OVector<f64, D>) -> bool {
        lu.as_ref().is_some_and(|(_, lu)| lu.solve_mut(v))
    }

    /// One trial step of size `h` from (t, x); on success `self.next` holds the new
    /// state and the scaled error norm is returned.
    fn attempt<S: System>(&mut self, sys: &mut S, t: f64, h: f64, x: &[f64]) -> Result<f64, Breach> {
        if !self.factor(h) {
            return Err(Breach::NonFinite);
        }
        let n = x.len();
        for i in 0..n {
            self.k1[i] = self.f0[i] + GAMMA * h * self.ft[i];
        }
        if !Self::solve(&self.lu, &mut self.k1) {
            return Err(Breach::NonFinite);
        }
        for ((stage, xi), k) in self.stage.iter_mut().zip(x).zip(self.k1.iter()) {
            *stage = xi + h * k;
        }
        sys.derivatives(t + h, &self.stage, &mut self.f2)?;
        for i in 0..n {
            self.k2[i] = self.f2[i] - 2.0 * self.k1[i] - GAMMA * h * self.ft[i];
        }
        if !Self::solve(&self.lu, &mut self.k2) {
            return Err(Breach::NonFinite);
        }
        let mut sum = 0.0;
        for (i, (next, xi)) in self.next.iter_mut().zip(x).enumerate() {
            *next = xi + 1.5 * h * self.k1[i] + 0.5 * h * self.k2[i];
            let scale = self.atol + self.rtol * xi.abs().max(next.abs());
            let e = 0.5 * h * (self.k1[i] + self.k2[i]) / scale;
            sum += e * e;
        }
        let norm = (sum / n as f64).sqrt();
        if !norm.is_finite() {
            return Err(Breach::NonFinite);
        }
        sys.admissible(t + h, &self.next)?;
        Ok(norm)
    }
}

impl<S: System, D: Dim + DimMin<D, Output = D>> Stepper<S> for Ros2<D>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    fn advance(
        &mut self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        x: &mut [f64],
        k1: &[f64],
        visit: &mut dyn FnMut(&S::Sample),
    ) -> Result<Work, (f64, Breach)> {
        let mut work = Work::default();
        self.f0.copy_from_slice(k1);
        let mut t = t0;
        loop {
            let remaining = t1 - t;
            // Stretch the step by up to 10 % to land on t1 rather than leave a sliver.
            let last = self.h * 1.1 >= remaining;
            let h = if last { remaining } else { self.h };
            if self.age >= JACOBIAN_AGE {
                work.rhs_evals += self.refresh_jacobian(sys, t, x);
                work.jacobians += 1;
            }
            work.rhs_evals += 1;
            self.attempts += 1;
            if self.attempts > MAX_RUN_ATTEMPTS {
                return Err((t, Breach::StepBudget));
            }
            match self.attempt(sys, t, h, x) {
                Ok(norm) if norm <= 1.0 => {
                    x.copy_from_slice(&self.next);
                    work.steps += 1;
                    self.age += 1;
                    let grow = if norm == 0.0 {
                        5.0
                    } else {
                        (0.9 / norm.sqrt()).clamp(0.2, 5.0)
                    };
                    // Keep the proposal of a full step when the last one was cut short.
                    self.h = if last { self.h.max(h) } else { h * grow };
                    if last {
                        return Ok(work);
                    }
                    t += h;
                    if work.steps > MAX_ATTEMPTS {
                        return Err((t, Breach::StepBudget));
                    }
                    sys.accept(t);
                    work.rhs_evals += 1;
                    let sample = sys.derivatives(t, x, &mut self.f0).map_err(|b| (t, b))?;
                    visit(&sample);
                }
                outcome => {
                    work.rejected += 1;
                    let shrink = match outcome {
                        Ok(norm) => (0.9 / norm.sqrt()).clamp(0.1, 0.5),
                        Err(_) => 0.25,
                    };
                    self.h = h * shrink;
                    // A step that failed outright or missed its tolerance by far
                    // suspects the Jacobian; a near miss only asks for a shorter step.
                    let near_miss = matches!(outcome, Ok(norm) if norm < NEAR_MISS);
                    if self.age > 0 && !near_miss {
                        self.age = JACOBIAN_AGE;
                    }
                    if self.h < H_MIN || work.steps + work.rejected > MAX_ATTEMPTS {
                        // The last attempt's own breach if it had one; a tolerance
                        // still missed at the smallest step is the budget's.
                        return Err((t, outcome.err().unwrap_or(Breach::StepBudget)));
                    }
                }
            }
        }
    }
}
