//! Continuous-time sliding-mode control computed as its sliding solution (model
//! spec §5). The law's non-smooth terms, the switching term b_δ S/‖S‖, the reaching
//! term A sig(S)^h and the terminal surface S = e2 + λ sig(e1)^γ, are solved
//! implicitly at the end of each step, as implicit discretisations of sliding-mode
//! control do; the smooth rest (the plant's forces, the disturbance's effect through
//! M⁻¹, the network and its weights) is explicit. The steps are those of the
//! second-order IMEX multistep scheme SBDF2 (Ascher, Ruuth and Wetton, SIAM J. Numer.
//! Anal. 32, 1995): BDF2 for the implicit part, which is L-stable and solves one
//! implicit problem per step, so the torque it selects on S = 0 (the equivalent
//! control) is not carried into later steps; the explicit part extrapolated from the
//! last two steps. The first step is the first-order IMEX Euler step.
//!
//! At the end of a step the unknown is the velocity V, with the position
//! Q = Q* + a V and the plant's inertia M and the network's compensation Ŵᵀβ taken at
//! the step's end extrapolated from the last two points (second-order accurate, so
//! the scheme keeps its order):
//!
//! ```text
//! M (V - V*) = a τ(S),   τ(S) = act(-A sig(S)^h - b_δ S/‖S‖ - Ŵᵀβ),
//! ```
//!
//! with S = (V - q̇_d) + λ sig(Q - q_d)^γ and act the actuator. It is solved in
//! u = sig(e1)^γ, in which the terminal term is smooth: first S = 0 (the relay
//! problem's sliding case, feasible when the torque it needs is inside the switching
//! term's reach), otherwise by Newton's method on (u, ξ), ξ ∈ ∂‖S‖.

use crate::control::rbf::Rbf;
use crate::control::smc::{power, sig, SmcGains};
use crate::control::Command;
use crate::model::{Actuator, Matrix, Plant, Vector};
use crate::scenario::{Integrator, Scenario};

use super::closed_loop::{all_finite, ClosedLoop, Sample};
use super::integrator::{Breach, System, Work};
use super::recorder::{Grid, GridStepper, Recorder};
use super::{stop, Stats, Status};

/// Steps per grid segment under `Integrator::Auto`.
pub(super) const AUTO_SUBSTEPS: u32 = 1;

/// The most degrees of freedom a plant has, for the solve's stack buffers.
const MAX_DOF: usize = 8;
/// Newton iterations a step's solve may take before the run is given up.
const MAX_NEWTON: u32 = 60;
/// A solve has converged when its last Newton step moved V by at most this share of
/// |V| + 1 rad/s.
const TOLERANCE: f64 = 1e-12;
/// A full Newton step of at most this share of |V| + 1 rad/s ends a solve: the next
/// would move V by its square.
const QUADRATIC: f64 = 1e-7;

/// The sliding-mode law's gains and network, as the implicit solve reads them.
struct Law<const N: usize> {
    gains: SmcGains,
    rbf: Rbf,
    /// β(x) at the last smooth evaluation, and the network input, sized once.
    beta: Vec<f64>,
    z: Vec<f64>,
}

/// The smooth terms at the predicted end of a step: what its solve freezes.
#[derive(Clone, Copy)]
struct Smooth<const N: usize> {
    t: f64,
    /// The reference at t.
    qd: Vector<N>,
    dqd: Vector<N>,
    /// τ_d at t.
    taud: Vector<N>,
    /// M at the predicted position, and its Cholesky factor.
    m: Matrix<N>,
    chol: nalgebra::Cholesky<f64, nalgebra::Const<N>>,
    /// C q̇ + G + F at the predicted state.
    forces: Vector<N>,
    /// The network's compensation Ŵᵀβ at the predicted state.
    compensation: Vector<N>,
}

/// A solved step's end: the state it reached and the law's terms there.
#[derive(Clone, Copy, Debug)]
struct Stage<const N: usize> {
    q: Vector<N>,
    v: Vector<N>,
    s: Vector<N>,
    tau_c: Vector<N>,
    tau: Vector<N>,
}

/// A step point: the state and the explicit rates there.
#[derive(Clone, Debug)]
struct Point<const N: usize> {
    q: Vector<N>,
    v: Vector<N>,
    /// Ŵ, row by row (node j, degree of freedom i at `j * N + i`).
    w: Vec<f64>,
    /// The explicit acceleration -M⁻¹(C q̇ + G + F).
    accel: Vector<N>,
    /// dŴ/dt = Φ β Sᵀ.
    w_rate: Vec<f64>,
}

/// The sliding-solution stepper: the closed loop's plant, actuator and disturbance,
/// the law, and the last two step points.
pub(super) struct Sliding<const N: usize, P: Plant<N>> {
    sys: ClosedLoop<N, P>,
    law: Law<N>,
    actuator: Actuator,
    substeps: u32,
    dt: f64,
    now: Point<N>,
    /// The point before, once a step has been taken.
    before: Option<Point<N>>,
    /// The switching direction ξ ∈ ∂‖S‖ of the last solve, the next one's first guess.
    xi: Vector<N>,
    /// Whether the last solve ended on S = 0.
    slid: bool,
    /// The sample the last step ended on, for the grid point it reached.
    last: Option<Sample<N>>,
    work: Work,
}

impl<const N: usize, P: Plant<N>> Sliding<N, P> {
    /// The sliding-mode closed loop `sys` of `scenario` at its initial state, and its
    /// run's grid: t_f / dt segments of `substeps` steps each.
    pub(super) fn new(sys: ClosedLoop<N, P>, scenario: &Scenario, substeps: u32) -> (Self, Grid) {
        let sim = &scenario.sim;
        let rbf = Rbf::new(&scenario.network, 2 * N);
        let nodes = rbf.nodes();
        let law = Law {
            gains: scenario.smc.clone(),
            rbf,
            beta: vec![0.0; nodes],
            z: Vec::with_capacity(2 * N),
        };
        let now = Point {
            q: Vector::<N>::from_column_slice(&scenario.task.q0),
            v: Vector::<N>::from_column_slice(&scenario.task.dq0),
            w: vec![0.0; nodes * N],
            accel: Vector::<N>::zeros(),
            w_rate: vec![0.0; nodes * N],
        };
        let stepper = Self {
            sys,
            law,
            actuator: scenario.actuator.clone(),
            substeps: substeps.max(1),
            dt: sim.dt,
            now,
            before: None,
            xi: Vector::<N>::zeros(),
            slid: false,
            last: None,
            work: Work::default(),
        };
        let grid = Grid::new(sim.steps(), sim.output_every(), sim.t_f, false);
        (stepper, grid)
    }

    /// The smooth terms at (t, q, v) with weights `w`, leaving β there in the law.
    fn smooth(&mut self, t: f64, q: &Vector<N>, v: &Vector<N>, w: &[f64]) -> Result<Smooth<N>, Breach> {
        let terms = self.sys.time_terms(t);
        let plant = self.sys.plant();
        let m = plant.mass_matrix(q);
        let chol = m.cholesky().ok_or(Breach::NonFinite)?;
        let forces = plant.coriolis(q, v) * v + plant.gravity(q) + plant.friction(q, v);
        let law = &mut self.law;
        crate::control::neuroadaptive::network_input(&mut law.z, q, v);
        law.rbf.basis(&law.z, &mut law.beta);
        let mut compensation = Vector::<N>::zeros();
        for (&b, row) in law.beta.iter().zip(w.chunks_exact(N)) {
            for (c, w) in compensation.iter_mut().zip(row) {
                *c += w * b;
            }
        }
        Ok(Smooth {
            t,
            qd: terms.reference.q,
            dqd: terms.reference.dq,
            taud: terms.taud,
            m,
            chol,
            forces,
            compensation,
        })
    }

    /// The step point at a solved end `stage` with weights `w`, its explicit rates
    /// from the smooth terms `at` (and β there).
    fn point(&self, at: &Smooth<N>, stage: &Stage<N>, w: Vec<f64>, mut w_rate: Vec<f64>) -> Point<N> {
        let phi = self.law.gains.phi;
        for (&b, row) in self.law.beta.iter().zip(w_rate.chunks_exact_mut(N)) {
            for (r, s) in row.iter_mut().zip(&stage.s) {
                *r = phi * b * s;
            }
        }
        Point {
            q: stage.q,
            v: stage.v,
            w,
            accel: -at.chol.solve(&at.forces),
            w_rate,
        }
    }

    /// The sample at a solved end.
    fn sample(&self, at: &Smooth<N>, stage: &Stage<N>, w: &[f64]) -> Sample<N> {
        Sample {
            t: at.t,
            q: stage.q,
            qd: at.qd,
            e1: stage.q - at.qd,
            e2: stage.v - at.dqd,
            tau: stage.tau,
            taud: at.taud,
            command: Command {
                tau_c: stage.tau_c,
                chi: stage.s,
                estimate: w.iter().map(|x| x * x).sum::<f64>().sqrt(),
                nussbaum: None,
            },
        }
    }

    /// One step from the current point to `t_next`, returning the sample it ends on;
    /// the current point is left as it was on a breach. SBDF2 from the last two
    /// points, IMEX Euler from the first:
    ///
    /// ```text
    /// (3 x⁺ - 4 x + x⁻) / 2h = 2 f_E(x) - f_E(x⁻) + f_I(x⁺),   x⁺ - x = h (f_E(x) + f_I(x⁺)),
    /// ```
    ///
    /// with f_I = (q̇, M⁻¹(τ + τ_d), 0) and f_E = (0, -M⁻¹(C q̇ + G + F), Φ β Sᵀ): the
    /// disturbance, a known function of time, is taken at the step's end.
    fn step(&mut self, t_next: f64, h: f64) -> Result<Sample<N>, Breach> {
        let now = &self.now;
        // x⁺ = c x + d x⁻ + a (e f_E(x) + g f_E(x⁻) + f_I(x⁺)).
        let (a, mix) = match &self.before {
            Some(before) => (2.0 * h / 3.0, Some(before)),
            None => (h, None),
        };
        let combine = |x: f64, x_before: Option<f64>| match x_before {
            Some(b) => (4.0 * x - b) / 3.0,
            None => x,
        };
        let extrapolate = |x: f64, x_before: Option<f64>| match x_before {
            Some(b) => 2.0 * x - b,
            None => x,
        };
        let rate = |r: f64, r_before: Option<f64>| match r_before {
            Some(b) => 2.0 * r - b,
            None => r,
        };
        let q_star = Vector::<N>::from_fn(|i, _| combine(now.q[i], mix.map(|b| b.q[i])));
        let v_star = Vector::<N>::from_fn(|i, _| {
            combine(now.v[i], mix.map(|b| b.v[i])) + a * rate(now.accel[i], mix.map(|b| b.accel[i]))
        });
        let w: Vec<f64> = (0..now.w.len())
            .map(|k| {
                combine(now.w[k], mix.map(|b| b.w[k])) + a * rate(now.w_rate[k], mix.map(|b| b.w_rate[k]))
            })
            .collect();
        // The end predicted from the last two points (from the first: one Euler step).
        let v_guess = match mix {
            Some(b) => Vector::<N>::from_fn(|i, _| extrapolate(now.v[i], Some(b.v[i]))),
            None => now.v + h * now.accel,
        };
        let q_guess = q_star + a * v_guess;
        let at = self.smooth(t_next, &q_guess, &v_guess, &w)?;
        let v_star = v_star + a * at.chol.solve(&at.taud);
        let (mut xi, mut slid) = (self.xi, self.slid);
        let end = self.law.solve(
            &self.actuator,
            &at,
            a,
            &q_star,
            &v_star,
            &v_guess,
            &mut xi,
            &mut slid,
        )?;
        let sample = self.sample(&at, &end, &w);
        if !sample.is_finite() || !all_finite(&w) {
            return Err(Breach::NonFinite);
        }
        let recycled = self.before.take().map(|b| b.w_rate);
        let w_rate = recycled.unwrap_or_else(|| vec![0.0; w.len()]);
        let next = self.point(&at, &end, w, w_rate);
        self.before = Some(std::mem::replace(&mut self.now, next));
        self.xi = xi;
        self.slid = slid;
        Ok(sample)
    }

    /// The law evaluated explicitly at the initial state, with the rates the first
    /// step needs.
    fn start(&mut self, t: f64) -> Result<Sample<N>, Breach> {
        let (q, v) = (self.now.q, self.now.v);
        let w = std::mem::take(&mut self.now.w);
        let at = self.smooth(t, &q, &v, &w);
        let w_rate = std::mem::take(&mut self.now.w_rate);
        let at = at?;
        let g = &self.law.gains;
        let s = (v - at.dqd) + g.lambda * sig(&(q - at.qd), g.gamma);
        let tau_c = self.law.command(&s, &at.compensation);
        let stage = Stage {
            q,
            v,
            s,
            tau_c,
            tau: self.actuator.apply(&tau_c),
        };
        let norm = s.norm();
        if norm > 0.0 {
            self.xi = s / norm;
        }
        let sample = self.sample(&at, &stage, &w);
        self.now = self.point(&at, &stage, w, w_rate);
        if sample.is_finite() {
            Ok(sample)
        } else {
            Err(Breach::NonFinite)
        }
    }
}

impl<const N: usize> Law<N> {
    /// τ_c = -A sig(S)^h - b_δ S/‖S‖ - Ŵᵀβ, with the switching term 0 at S = 0.
    fn command(&self, s: &Vector<N>, compensation: &Vector<N>) -> Vector<N> {
        let g = &self.gains;
        let norm = s.norm();
        let switching = if norm > 0.0 {
            (g.b_delta / norm) * s
        } else {
            Vector::<N>::zeros()
        };
        -g.a * sig(s, g.h) - switching - compensation
    }

    /// Solves M (V - V*) = a τ(S) at the smooth terms `at`, with the position
    /// Q = `q_star` + a V, from the velocity `guess`, the switching direction `xi`
    /// the last solve ended on and whether it `slid` (S = 0), both updated to this
    /// one's.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        actuator: &Actuator,
        at: &Smooth<N>,
        a: f64,
        q_star: &Vector<N>,
        v_star: &Vector<N>,
        guess: &Vector<N>,
        xi: &mut Vector<N>,
        slid: &mut bool,
    ) -> Result<Stage<N>, Breach> {
        let g = &self.gains;
        let problem = StageProblem {
            law: self,
            actuator,
            at,
            a,
            eps: q_star - at.qd,
            v_star: *v_star,
            // Any μ > 0 gives the same solution; b_δ = 0 leaves ξ out of the torque.
            mu: at.m.amax() / (a * if g.b_delta > 0.0 { g.b_delta } else { 1.0 }),
        };
        let e1 = problem.eps + a * guess;
        let u = sig(&e1, g.gamma);
        // Where the last end slid, this one most likely does too: S = 0 first.
        if *slid {
            if let Some((stage, direction)) = problem.sliding(&u) {
                *xi = direction;
                return Ok(stage);
            }
        }
        let s = (guess - at.dqd) + g.lambda * u;
        let (stage, direction) = match problem.newton(sig(&s, g.h), *xi, u) {
            Err(Breach::StepBudget) => problem.newton_in_error(&u)?,
            other => other?,
        };
        // Newton's method reaches S = 0 only to rounding: where it ends inside the
        // switching term's reach, the sliding case gives the end exactly.
        *slid = (direction + problem.mu * stage.s).norm() <= 1.0;
        if *slid {
            if let Some((stage, direction)) = problem.sliding(&u) {
                *xi = direction;
                return Ok(stage);
            }
            *slid = false;
        }
        *xi = direction;
        Ok(stage)
    }
}

/// The equation M (V - V*) = a τ(S) at a step's end, with e1 = eps + a V, in the
/// unknowns p = sig(S)^h and the switching direction ξ ∈ ∂‖S‖ (the unit ball at
/// S = 0), which ξ = P(ξ + μ S) (P the projection on the unit ball) pins. Given S,
/// the terminal surface S = e2 + λ sig(e1)^γ gives e1 per component (in
/// u = sig(e1)^γ: sig(u)^(1/γ) + a λ u = eps + a (q̇_d + S)). Every derivative of the
/// residuals is bounded in (p, ξ) and they are continuous, so Newton's method with a
/// line search crosses S = 0 and S_i = 0, where the law's terms are not Lipschitz.
struct StageProblem<'a, const N: usize> {
    law: &'a Law<N>,
    actuator: &'a Actuator,
    at: &'a Smooth<N>,
    a: f64,
    /// Q* - q_d: e1 = eps + a V.
    eps: Vector<N>,
    v_star: Vector<N>,
    /// The weight μ of S against ξ, the size of S a change of ξ over the unit ball
    /// makes in one step: ‖M‖ / (a b_δ).
    mu: f64,
}

/// The end at one (p, ξ), with the residuals there.
struct StagePoint<const N: usize> {
    stage: Stage<N>,
    /// M (V - V*) - a τ.
    momentum: Vector<N>,
    /// ξ - P(ξ + μ S).
    direction: Vector<N>,
    p: Vector<N>,
    xi: Vector<N>,
    /// u = sig(e1)^γ and e1.
    u: Vector<N>,
    e1: Vector<N>,
}

impl<const N: usize> StagePoint<N> {
    fn residual(&self) -> f64 {
        self.momentum.norm_squared() + self.direction.norm_squared()
    }
}

/// The projection of z on the unit ball.
fn project<const N: usize>(z: &Vector<N>) -> Vector<N> {
    let norm = z.norm();
    if norm > 1.0 {
        z / norm
    } else {
        *z
    }
}

impl<const N: usize> StageProblem<'_, N> {
    /// u on the terminal surface for S, from a guess of it.
    fn surface(&self, s: &Vector<N>, from: &Vector<N>) -> Vector<N> {
        let g = &self.law.gains;
        let rho = self.eps + self.a * (self.at.dqd + s);
        Vector::<N>::from_fn(|i, _| solve_surface(rho[i], self.a * g.lambda, 1.0 / g.gamma, from[i]))
    }

    /// The sliding case S = 0 when the torque it needs is inside the switching
    /// term's reach (‖τ_c + Ŵᵀβ‖ ≤ b_δ), with its ξ.
    fn sliding(&self, u_from: &Vector<N>) -> Option<(Stage<N>, Vector<N>)> {
        let g = &self.law.gains;
        if g.b_delta <= 0.0 {
            return None;
        }
        let zero = Vector::<N>::zeros();
        let u = self.surface(&zero, u_from);
        let v = self.at.dqd - g.lambda * u;
        let tau = self.at.m * (v - self.v_star) / self.a;
        let mut needed = Vector::<N>::zeros();
        for i in 0..N {
            needed[i] = self.actuator.command_for(tau[i], i)?;
        }
        let push = -(needed + self.at.compensation);
        if push.norm().is_nan() || push.norm() > g.b_delta {
            return None;
        }
        let stage = Stage {
            q: self.eps + self.a * v + self.at.qd,
            v,
            s: zero,
            tau_c: needed,
            tau,
        };
        Some((stage, push / g.b_delta))
    }

    /// The end and the residuals at (p, ξ), the surface solved from `u_from`.
    fn at(&self, p: &Vector<N>, xi: &Vector<N>, u_from: &Vector<N>) -> StagePoint<N> {
        let g = &self.law.gains;
        let s = sig(p, 1.0 / g.h);
        let u = self.surface(&s, u_from);
        let v = s + self.at.dqd - g.lambda * u;
        let tau_c = -g.a * p - g.b_delta * xi - self.at.compensation;
        let tau = self.actuator.apply(&tau_c);
        let e1 = self.eps + self.a * v;
        StagePoint {
            momentum: self.at.m * (v - self.v_star) - self.a * tau,
            direction: xi - project(&(xi + self.mu * s)),
            stage: Stage {
                q: e1 + self.at.qd,
                v,
                s,
                tau_c,
                tau,
            },
            p: *p,
            xi: *xi,
            u,
            e1,
        }
    }

    /// The Newton step (dp, dξ) at `p`, from the residuals' (generalised) Jacobian.
    fn newton_step(&self, pt: &StagePoint<N>) -> Option<(Vector<N>, Vector<N>)> {
        let g = &self.law.gains;
        let a = self.a;
        let identity = Matrix::<N>::identity();
        // dS/dp = (1/h) |p|^(1/h - 1) = |S| / (h |p|).
        let s = &pt.stage.s;
        let ds_dp = Vector::<N>::from_fn(|i, _| {
            if pt.p[i] == 0.0 {
                0.0
            } else {
                s[i] / (g.h * pt.p[i])
            }
        });
        // dV/dS = 1 - λ du/dS, du/dS = a / (de1/du + a λ), de1/du = |e1| / (γ |u|).
        let dv_ds = Vector::<N>::from_fn(|i, _| {
            let de1 = if pt.u[i] == 0.0 {
                0.0
            } else {
                pt.e1[i] / (g.gamma * pt.u[i])
            };
            1.0 - g.lambda * a / (de1 + a * g.lambda)
        });
        let dv_dp = Matrix::<N>::from_diagonal(&dv_ds.component_mul(&ds_dp));
        let slope = Matrix::<N>::from_diagonal(&Vector::<N>::from_fn(|i, _| {
            self.actuator.slope(&pt.stage.tau_c, i)
        }));
        // Momentum rows: M dV/dp + a A D, and a b_δ D.
        let j11 = self.at.m * dv_dp + slope * (a * g.a);
        let j12 = slope * (a * g.b_delta);
        // Direction rows: -dP μ dS/dp and I - dP, dP the projection's Jacobian.
        let z = pt.xi + self.mu * s;
        let norm = z.norm();
        let dp = if norm > 1.0 {
            let hat = z / norm;
            (identity - hat * hat.transpose()) / norm
        } else {
            identity
        };
        let j21 = -(dp * Matrix::<N>::from_diagonal(&ds_dp)) * self.mu;
        let j22 = identity - dp;
        let mut system = [0.0; 4 * MAX_DOF * MAX_DOF];
        let mut rhs = [0.0; 2 * MAX_DOF];
        let n2 = 2 * N;
        for i in 0..N {
            for k in 0..N {
                system[i * n2 + k] = j11[(i, k)];
                system[i * n2 + N + k] = j12[(i, k)];
                system[(N + i) * n2 + k] = j21[(i, k)];
                system[(N + i) * n2 + N + k] = j22[(i, k)];
            }
            rhs[i] = -pt.momentum[i];
            rhs[N + i] = -pt.direction[i];
        }
        let (system, rhs) = (&mut system[..n2 * n2], &mut rhs[..n2]);
        let jacobian: [f64; 4 * MAX_DOF * MAX_DOF] = {
            let mut copy = [0.0; 4 * MAX_DOF * MAX_DOF];
            copy[..n2 * n2].copy_from_slice(system);
            copy
        };
        let residual: [f64; 2 * MAX_DOF] = {
            let mut copy = [0.0; 2 * MAX_DOF];
            copy[..n2].copy_from_slice(rhs);
            copy
        };
        if solve_dense(system, rhs).is_none() {
            // A multiplier the equations leave free (ξ_i of a saturated torque, or
            // ξ with b_δ = 0): the least-squares step of smallest norm.
            least_squares(&jacobian[..n2 * n2], &residual[..n2], rhs)?;
        }
        Some((
            Vector::<N>::from_column_slice(&rhs[..N]),
            Vector::<N>::from_column_slice(&rhs[N..n2]),
        ))
    }

    /// Newton's method with a backtracking line search from (p, ξ), to the end and
    /// its ξ; `u` starts the surface's solves.
    fn newton(&self, p: Vector<N>, xi: Vector<N>, u: Vector<N>) -> Result<(Stage<N>, Vector<N>), Breach> {
        let mut point = self.at(&p, &project(&xi), &u);
        for _ in 0..MAX_NEWTON {
            let (dp, dxi) = self.newton_step(&point).ok_or(Breach::StepBudget)?;
            let residual = point.residual();
            let mut step = 1.0;
            let next = loop {
                let next = self.at(&(point.p + step * dp), &(point.xi + step * dxi), &point.u);
                if next.residual() < residual || step < 1e-8 {
                    break next;
                }
                step *= 0.5;
            };
            let moved = (next.stage.v - point.stage.v).amax();
            point = next;
            if !point.residual().is_finite() {
                return Err(Breach::NonFinite);
            }
            // A full step this small lands, Newton converging quadratically, within
            // rounding of the root; any step, once it is this small, ends the search.
            let converged = if step == 1.0 { QUADRATIC } else { TOLERANCE };
            if moved <= converged * (1.0 + point.stage.v.amax()) {
                return Ok((point.stage, point.xi));
            }
        }
        Err(Breach::StepBudget)
    }
}

impl<const N: usize> StageProblem<'_, N> {
    /// The end and the momentum residual at u = sig(e1)^γ, S ≠ 0 taking the
    /// switching term b_δ S/‖S‖ as it is.
    fn at_error(&self, u: &Vector<N>) -> (Stage<N>, Vector<N>, Vector<N>) {
        let g = &self.law.gains;
        let e1 = sig(u, 1.0 / g.gamma);
        let v = (e1 - self.eps) / self.a;
        let s = (v - self.at.dqd) + g.lambda * u;
        let tau_c = self.law.command(&s, &self.at.compensation);
        let tau = self.actuator.apply(&tau_c);
        let stage = Stage {
            q: e1 + self.at.qd,
            v,
            s,
            tau_c,
            tau,
        };
        (stage, self.at.m * (v - self.v_star) - self.a * tau, e1)
    }

    /// Newton's method in u alone, for the ends (S away from 0, a torque saturated)
    /// where the one in (p, ξ) stalls: the residual is smooth there in u.
    fn newton_in_error(&self, u: &Vector<N>) -> Result<(Stage<N>, Vector<N>), Breach> {
        let g = &self.law.gains;
        let a = self.a;
        let identity = Matrix::<N>::identity();
        let mut u = *u;
        let (mut stage, mut residual, mut e1) = self.at_error(&u);
        for _ in 0..MAX_NEWTON {
            let de1 = Vector::<N>::from_fn(|i, _| {
                if u[i] == 0.0 {
                    0.0
                } else {
                    e1[i] / (g.gamma * u[i])
                }
            });
            let dv_du = Matrix::<N>::from_diagonal(&(de1 / a));
            let ds_du = dv_du + identity * g.lambda;
            let s = &stage.s;
            let reach = sig(s, g.h);
            let reach_slope =
                Vector::<N>::from_fn(|i, _| if s[i] == 0.0 { 0.0 } else { g.h * reach[i] / s[i] });
            let mut dtau_ds = -g.a * Matrix::<N>::from_diagonal(&reach_slope);
            let norm = s.norm();
            if norm > 0.0 {
                let hat = s / norm;
                dtau_ds -= (g.b_delta / norm) * (identity - hat * hat.transpose());
            }
            let slope = Matrix::<N>::from_diagonal(&Vector::<N>::from_fn(|i, _| {
                self.actuator.slope(&stage.tau_c, i)
            }));
            let jacobian = self.at.m * dv_du - a * slope * dtau_ds * ds_du;
            let mut flat = [0.0; MAX_DOF * MAX_DOF];
            let mut du = [0.0; MAX_DOF];
            for i in 0..N {
                for k in 0..N {
                    flat[i * N + k] = jacobian[(i, k)];
                }
                du[i] = -residual[i];
            }
            solve_dense(&mut flat[..N * N], &mut du[..N]).ok_or(Breach::StepBudget)?;
            let du = Vector::<N>::from_column_slice(&du[..N]);
            let mut step = 1.0;
            let next = loop {
                let next = self.at_error(&(u + step * du));
                if next.1.norm() < residual.norm() || step < 1e-8 {
                    break next;
                }
                step *= 0.5;
            };
            let moved = (next.0.v - stage.v).amax();
            u += step * du;
            (stage, residual, e1) = next;
            if !residual.iter().all(|r| r.is_finite()) {
                return Err(Breach::NonFinite);
            }
            if moved <= TOLERANCE * (1.0 + stage.v.amax()) {
                let norm = stage.s.norm();
                let xi = if norm > 0.0 { stage.s / norm } else { stage.s };
                return Ok((stage, xi));
            }
        }
        Err(Breach::StepBudget)
    }
}

/// The step x minimising ‖a x - b‖² + ε‖x‖² (row-major a, n × n) for a tiny ε, into
/// `x`: the least-squares step of smallest norm where `a` is singular.
fn least_squares(a: &[f64], b: &[f64], x: &mut [f64]) -> Option<()> {
    let n = b.len();
    let mut normal = [0.0; 4 * MAX_DOF * MAX_DOF];
    let normal = &mut normal[..n * n];
    for i in 0..n {
        for j in 0..n {
            normal[i * n + j] = (0..n).map(|k| a[k * n + i] * a[k * n + j]).sum();
        }
        x[i] = (0..n).map(|k| a[k * n + i] * b[k]).sum();
    }
    let largest = (0..n).map(|i| normal[i * n + i]).fold(0.0, f64::max);
    for i in 0..n {
        normal[i * n + i] += 1e-13 * largest + f64::MIN_POSITIVE;
    }
    solve_dense(normal, x)
}

/// Solves the dense system `a` x = `b` (row-major, n × n) in place by Gaussian
/// elimination with partial pivoting, leaving x in `b`; None when `a` is singular.
fn solve_dense(a: &mut [f64], b: &mut [f64]) -> Option<()> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
        if a[pivot * n + col] == 0.0 || a[pivot * n + col].is_nan() {
            return None;
        }
        if pivot != col {
            for k in 0..n {
                a.swap(col * n + k, pivot * n + k);
            }
            b.swap(col, pivot);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            for k in col..n {
                a[row * n + k] -= f * a[col * n + k];
            }
            b[row] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let sum: f64 = (col + 1..n).map(|k| a[col * n + k] * b[k]).sum();
        b[col] = (b[col] - sum) / a[col * n + col];
    }
    Some(())
}

/// The u solving sig(u)^p + k u = r (p = 1/γ > 1, k > 0), from a guess `from`. The
/// left side is increasing and convex on the side of r's sign, so Newton's method
/// from anywhere on that side lands above the root after one step and then descends
/// to it without overshooting, converging quadratically: once a step moves u by at
/// most 1e-9 of it, the point it reaches is the root to rounding.
fn solve_surface(r: f64, k: f64, p: f64, from: f64) -> f64 {
    if r == 0.0 {
        return 0.0;
    }
    let target = r.abs();
    // Each term alone is at most the target: an upper bound, where a guess on the
    // right side is missing.
    let bound = (target / k).min(power(target, 1.0 / p));
    let mut u = if from * r > 0.0 {
        from.abs().min(bound)
    } else {
        bound
    };
    for _ in 0..100 {
        let up = power(u, p);
        let next = (u - (up + k * u - target) / (p * up / u + k)).min(bound);
        if next.is_nan() || next <= 0.0 {
            break;
        }
        let moved = (u - next).abs();
        u = next;
        if moved <= 1e-9 * u {
            break;
        }
    }
    u.copysign(r)
}

impl<const N: usize, P: Plant<N>> GridStepper<N> for Sliding<N, P> {
    /// At t = 0 the law is evaluated explicitly at the initial state; later grid
    /// points were reached by the step that ended there.
    fn arrive(&mut self, n: u64, t: f64, record: &mut Recorder<'_, N>) -> Result<(), Status> {
        self.sys.accept(t);
        let sample = match self.last.take() {
            Some(sample) => sample,
            None => {
                let sample = self.start(t).map_err(|breach| stop(t, breach))?;
                self.work.rhs_evals += 1;
                record.measure(&sample);
                sample
            }
        };
        record.reach(&sample, record.is_output(n));
        Ok(())
    }

    fn advance(&mut self, t: f64, t_next: f64, record: &mut Recorder<'_, N>) -> Result<(), Status> {
        let m = self.substeps;
        let h = (t_next - t) / f64::from(m);
        let time = |i: u32| if i == m { t_next } else { t + f64::from(i) * h };
        for i in 0..m {
            let (ts, te) = (time(i), time(i + 1));
            let sample = self
                .step(te, self.dt / f64::from(m))
                .map_err(|breach| stop(ts, breach))?;
            self.sys.accept(te);
            self.work.steps += 1;
            self.work.rhs_evals += 1;
            record.measure(&sample);
            if i + 1 == m {
                self.last = Some(sample);
            } else {
                record.reach(&sample, false);
            }
        }
        Ok(())
    }

    /// The state a stopped run ended on, evaluated by the law's explicit formula:
    /// only the initial state can stop a run before it is recorded.
    fn observe_stop(&mut self, t_stop: f64) -> Option<Sample<N>> {
        let now = &self.now;
        let x: Vec<f64> = now.q.iter().chain(&now.v).chain(&now.w).copied().collect();
        self.sys.observe(t_stop, &x)
    }

    fn stats(&self) -> Stats {
        Stats {
            integrator: Integrator::Sliding,
            dt: self.dt / f64::from(self.substeps),
            steps: self.work.steps,
            rejected: 0,
            rhs_evals: self.work.rhs_evals,
            jacobians: 0,
        }
    }
}
