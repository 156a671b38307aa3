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
use crate::control::smc::{sig, torque, SmcGains};
use crate::control::Command;
use crate::model::{Actuator, Matrix, Plant, Vector};
use crate::scenario::{Integrator, Scenario};

use super::closed_loop::{all_finite, ClosedLoop, Sample};
use super::integrator::{Breach, System, Work};
use super::recorder::{Grid, GridStepper, Recorder};
use super::{stop, Stats, Status};

mod solve;

/// Steps per grid segment under `Integrator::Auto`.
pub(super) const AUTO_SUBSTEPS: u32 = 1;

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
        let forces = plant.coriolis_forces(q, v) + plant.gravity(q) + plant.friction(q, v);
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
        let tau_c = torque(g, &s, &at.compensation);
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
