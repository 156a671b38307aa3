//! The implicit problem at the end of one step of the sliding solution: the sliding
//! case S = 0 first, then Newton's method in (p, ξ) with a line search, and in u alone
//! where that stalls; with the small dense solves and the terminal surface's scalar
//! root they need.

use crate::control::smc::{power, sig, torque};
use crate::model::{Actuator, Matrix, Vector};

use super::super::integrator::Breach;
use super::{Law, Smooth, Stage};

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

impl<const N: usize> Law<N> {
    /// Solves M (V - V*) = a τ(S) at the smooth terms `at`, with the position
    /// Q = `q_star` + a V, from the velocity `guess`, the switching direction `xi`
    /// the last solve ended on and whether it `slid` (S = 0), both updated to this
    /// one's.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve(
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
        let tau_c = torque(g, &s, &self.at.compensation);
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
