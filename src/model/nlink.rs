//! A planar arm of n revolute links (n from 2 to 8) in a vertical plane: the plant
//! that shows what the schemes and their RBF network do as the number of degrees of
//! freedom grows.
//!
//! Joint i turns link i relative to link i−1, so link i's absolute angle is
//! θ_i = q_1 + … + q_i, measured from the horizontal as the two-link arm's. Link i has
//! a mass m_i, a length L_i, its centre of mass l_c,i from joint i along the link, an
//! inertia I_i about that centre, and a joint friction f_v,i q̇_i + f_c,i tanh(q̇_i)
//! (viscous and Coulomb-like). M(q) comes from the composite-rigid-body method,
//! C(q, q̇) q̇ + G(q) from recursive Newton-Euler (gravity entering as an upward
//! acceleration of the base), and the matrix C(q, q̇) from the Christoffel symbols of M.
//! With the two-link arm's parameters, n = 2 has its M, C and G (its friction on
//! joint 2 carries the paper's factor cos(q1 + q2), this chain's does not).
//!
//! The task generalises the two-link arm's: q_d,i = sin(ω t + (i − 1) π/2), i.e.
//! [sin, cos, −sin, −cos, …] at ω = 0.05π rad/s, and the deterministic disturbance of
//! eq. (51) on joints 1 and 2, repeated on every following pair.

use serde::{Deserialize, Serialize};

use super::{two_link, Matrix, Plant, Reference, Vector};
use crate::catalog::{num, Dof, FieldSpec, Limit::Exclusive as Gt, Limit::Inclusive as Ge};

/// Fewest links.
pub const MIN_LINKS: usize = 2;
/// Most links.
pub const MAX_LINKS: usize = 8;

const fn joint(name: &'static str, index: &'static str, symbol: &'static str, effort: &'static str) -> Dof {
    Dof {
        name,
        index,
        symbol,
        unit: "rad",
        effort,
        effort_unit: "N·m",
    }
}

/// The joints as the page and the CLI name them; an arm of n links has the first n.
pub const DOFS: [Dof; MAX_LINKS] = [
    joint("joint 1", "1", "q1", "τ1"),
    joint("joint 2", "2", "q2", "τ2"),
    joint("joint 3", "3", "q3", "τ3"),
    joint("joint 4", "4", "q4", "τ4"),
    joint("joint 5", "5", "q5", "τ5"),
    joint("joint 6", "6", "q6", "τ6"),
    joint("joint 7", "7", "q7", "τ7"),
    joint("joint 8", "8", "q8", "τ8"),
];

/// The chain's reach when every link is stretched out in the defaults, in m (the two-link arm's 0.4 + 0.3).
pub const REACH: f64 = 0.7;
/// The chain's total mass in the defaults, in kg (the two-link arm's 1.6 + 0.8).
pub const MASS: f64 = 2.4;

/// The parameters of every link, one entry per link (joint 1's link first).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NLinkArm {
    /// Number of links n, from 2 to 8: set by the plant's name (`nlink_arm_N`), not a
    /// key of its own; every other field holds n values.
    #[serde(skip)]
    pub links: usize,
    /// Mass m_i of each link in kg (2.4/n).
    pub m: Vec<f64>,
    /// Length L_i of each link in m (0.7/n).
    #[serde(rename = "L")]
    pub length: Vec<f64>,
    /// Distance l_c,i from joint i to link i's centre of mass in m (L_i/2).
    pub lc: Vec<f64>,
    /// Inertia I_i of link i about its centre of mass in kg·m² (m_i L_i²/12, a slender rod).
    #[serde(rename = "I")]
    pub inertia: Vec<f64>,
    /// Viscous friction f_v,i at joint i in N·m·s/rad (0.1: a geared joint's damping).
    pub viscous: Vec<f64>,
    /// Coulomb-like friction f_c,i at joint i, the factor of tanh(q̇_i), in N·m (0.5, the two-link arm's).
    pub coulomb: Vec<f64>,
    /// Gravitational acceleration in m/s² (9.81).
    pub g: f64,
}

impl Default for NLinkArm {
    fn default() -> Self {
        Self::uniform(3)
    }
}

/// A 2-vector of the plane.
type Planar = [f64; 2];

fn cross(a: Planar, b: Planar) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot(a: Planar, b: Planar) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl NLinkArm {
    /// A chain of `n` equal slender links with the defaults' reach and mass.
    pub fn uniform(n: usize) -> Self {
        let (m, length) = (MASS / n as f64, REACH / n as f64);
        Self {
            links: n,
            m: vec![m; n],
            length: vec![length; n],
            lc: vec![length / 2.0; n],
            inertia: vec![m * length * length / 12.0; n],
            viscous: vec![0.1; n],
            coulomb: vec![0.5; n],
            g: 9.81,
        }
    }

    /// The chain of two links with the two-link arm's masses, lengths and inertias.
    pub fn of_two_link(arm: &two_link::TwoLinkArm) -> Self {
        Self {
            links: 2,
            m: vec![arm.m1, arm.m2],
            length: vec![arm.big_l1, arm.big_l2],
            lc: vec![arm.l1, arm.l2],
            inertia: vec![arm.mu1, arm.mu2],
            viscous: vec![0.0; 2],
            coulomb: vec![0.5; 2],
            g: arm.g,
        }
    }

    /// The unit vector along each link, u_i = (cos θ_i, sin θ_i).
    fn directions<const N: usize>(q: &Vector<N>) -> [Planar; N] {
        let mut theta = 0.0;
        core::array::from_fn(|i| {
            theta += q[i];
            let (s, c) = libm::sincos(theta);
            [c, s]
        })
    }

    /// Joint positions p_0 (the base) … p_{N−1} and the centres of mass r_0 … r_{N−1}.
    fn points<const N: usize>(&self, u: &[Planar; N]) -> ([Planar; N], [Planar; N]) {
        let (mut p, mut r) = ([[0.0; 2]; N], [[0.0; 2]; N]);
        let mut at = [0.0; 2];
        for i in 0..N {
            p[i] = at;
            r[i] = [at[0] + self.lc[i] * u[i][0], at[1] + self.lc[i] * u[i][1]];
            at = [at[0] + self.length[i] * u[i][0], at[1] + self.length[i] * u[i][1]];
        }
        (p, r)
    }

    /// Recursive Newton-Euler: the joint torques that give the accelerations `ddq` at
    /// (q, q̇), the links along `u`, under gravity `g` (entering as an upward
    /// acceleration of the base).
    fn inverse_dynamics<const N: usize>(
        &self,
        u: &[Planar; N],
        dq: &Vector<N>,
        ddq: &Vector<N>,
        g: f64,
    ) -> Vector<N> {
        let (mut omega, mut alpha) = (0.0, 0.0);
        let mut joint_acc: Planar = [0.0, g];
        let mut com_acc = [[0.0; 2]; N];
        let mut alphas = [0.0; N];
        for i in 0..N {
            omega += dq[i];
            alpha += ddq[i];
            let [c, s] = u[i];
            let w2 = omega * omega;
            let along = |r: f64| {
                [
                    joint_acc[0] - alpha * r * s - w2 * r * c,
                    joint_acc[1] + alpha * r * c - w2 * r * s,
                ]
            };
            com_acc[i] = along(self.lc[i]);
            joint_acc = along(self.length[i]);
            alphas[i] = alpha;
        }
        let (mut force, mut moment) = ([0.0; 2], 0.0);
        let mut tau = Vector::<N>::zeros();
        for i in (0..N).rev() {
            let own = [self.m[i] * com_acc[i][0], self.m[i] * com_acc[i][1]];
            moment += self.inertia[i] * alphas[i]
                + self.lc[i] * cross(u[i], own)
                + self.length[i] * cross(u[i], force);
            force = [own[0] + force[0], own[1] + force[1]];
            tau[i] = moment;
        }
        tau
    }

    /// M(q) by the composite-rigid-body method: the bodies beyond joint i lumped into
    /// their mass, first moment and inertia about joint i, from the tip inwards.
    fn mass_of<const N: usize>(&self, u: &[Planar; N]) -> Matrix<N> {
        let mut m = Matrix::<N>::zeros();
        let (mut mass, mut moment, mut inertia) = (0.0, [0.0; 2], 0.0);
        let mut moments = [[0.0; 2]; N];
        for i in (0..N).rev() {
            let (l, lc) = (self.length[i], self.lc[i]);
            inertia += self.inertia[i] + self.m[i] * lc * lc + 2.0 * l * dot(u[i], moment) + mass * l * l;
            let beyond = mass * l;
            moment = [
                self.m[i] * lc * u[i][0] + moment[0] + beyond * u[i][0],
                self.m[i] * lc * u[i][1] + moment[1] + beyond * u[i][1],
            ];
            mass += self.m[i];
            moments[i] = moment;
            m[(i, i)] = inertia;
        }
        for i in 0..N {
            let mut offset = [0.0; 2];
            for j in (0..i).rev() {
                offset = [
                    offset[0] + self.length[j] * u[j][0],
                    offset[1] + self.length[j] * u[j][1],
                ];
                let mij = m[(i, i)] + dot(offset, moments[i]);
                m[(i, j)] = mij;
                m[(j, i)] = mij;
            }
        }
        m
    }

    /// ∂M_ij/∂q_k for every k, i, j, from M_ij = Σ_{l ≥ max(i, j)} I_l + m_l (r_l − p_i)·(r_l − p_j):
    /// turning joint k moves every point beyond it about p_k.
    fn mass_derivatives<const N: usize>(&self, q: &Vector<N>) -> [Matrix<N>; N] {
        let (p, r) = self.points(&Self::directions(q));
        // The velocity of a point `x` that moves with joints 0..=last when joint k turns at unit rate.
        let moved = |x: Planar, last: Option<usize>, k: usize| -> Planar {
            match last {
                Some(last) if k <= last => [-(x[1] - p[k][1]), x[0] - p[k][0]],
                _ => [0.0; 2],
            }
        };
        core::array::from_fn(|k| {
            Matrix::<N>::from_fn(|i, j| {
                (i.max(j)..N)
                    .map(|l| {
                        let (a, b) = (
                            [r[l][0] - p[i][0], r[l][1] - p[i][1]],
                            [r[l][0] - p[j][0], r[l][1] - p[j][1]],
                        );
                        let dr = moved(r[l], Some(l), k);
                        let (dpi, dpj) = (moved(p[i], i.checked_sub(1), k), moved(p[j], j.checked_sub(1), k));
                        let da = [dr[0] - dpi[0], dr[1] - dpi[1]];
                        let db = [dr[0] - dpj[0], dr[1] - dpj[1]];
                        self.m[l] * (dot(da, b) + dot(a, db))
                    })
                    .sum()
            })
        })
    }

    /// The potential energy Σ m_i g y(r_i) in J.
    pub fn potential_energy<const N: usize>(&self, q: &Vector<N>) -> f64 {
        let (_, r) = self.points(&Self::directions(q));
        (0..N).map(|i| self.m[i] * self.g * r[i][1]).sum()
    }

    /// The tip's position (x, y) in m, the base at the origin.
    pub fn tip<const N: usize>(&self, q: &Vector<N>) -> (f64, f64) {
        let u = Self::directions(q);
        (0..N).fold((0.0, 0.0), |(x, y), i| {
            (x + self.length[i] * u[i][0], y + self.length[i] * u[i][1])
        })
    }

    /// q_d(0), the reference's start, for `n` joints.
    pub fn reference_start(n: usize) -> Vec<f64> {
        (0..n).map(|i| phase(i).0).collect()
    }
}

/// sin and cos of joint i's phase (i π/2): the reference of joint i is sin(ω t + i π/2).
fn phase(i: usize) -> (f64, f64) {
    [(0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0)][i % 4]
}

impl<const N: usize> Plant<N> for NLinkArm {
    fn mass_matrix(&self, q: &Vector<N>) -> Matrix<N> {
        self.mass_of(&Self::directions(q))
    }

    fn coriolis(&self, q: &Vector<N>, dq: &Vector<N>) -> Matrix<N> {
        let dm = self.mass_derivatives(q);
        Matrix::<N>::from_fn(|i, j| {
            (0..N)
                .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * dq[k])
                .sum()
        })
    }

    fn coriolis_forces(&self, q: &Vector<N>, dq: &Vector<N>) -> Vector<N> {
        self.inverse_dynamics(&Self::directions(q), dq, &Vector::zeros(), 0.0)
    }

    fn gravity(&self, q: &Vector<N>) -> Vector<N> {
        self.inverse_dynamics(&Self::directions(q), &Vector::zeros(), &Vector::zeros(), self.g)
    }

    fn friction(&self, _q: &Vector<N>, dq: &Vector<N>) -> Vector<N> {
        Vector::<N>::from_fn(|i, _| self.viscous[i] * dq[i] + self.coulomb[i] * libm::tanh(dq[i]))
    }

    fn acceleration(&self, q: &Vector<N>, dq: &Vector<N>, force: &Vector<N>) -> Option<Vector<N>> {
        let u = Self::directions(q);
        let rhs = force - self.inverse_dynamics(&u, dq, &Vector::zeros(), self.g) - self.friction(q, dq);
        self.mass_of(&u).cholesky().map(|m| m.solve(&rhs))
    }

    fn reference(&self, t: f64) -> Reference<N> {
        let w = two_link::OMEGA;
        let (s, c) = libm::sincos(w * t);
        // sin(ωt + φ) and its derivatives from sin φ and cos φ.
        let at = |i: usize| {
            let (sp, cp) = phase(i);
            (s * cp + c * sp, c * cp - s * sp)
        };
        Reference {
            q: Vector::<N>::from_fn(|i, _| at(i).0),
            dq: Vector::<N>::from_fn(|i, _| w * at(i).1),
            ddq: Vector::<N>::from_fn(|i, _| -w * w * at(i).0),
        }
    }

    fn deterministic_disturbance(&self, t: f64) -> Vector<N> {
        let pair = two_link::deterministic(t);
        Vector::<N>::from_fn(|i, _| pair[i % 2])
    }
}

/// The plant's values for the shared per-joint fields, for `n` links.
pub struct Defaults {
    /// Torque limit of every joint, τ_m in N·m (the two-link arm's 25).
    pub tau_m: f64,
    /// Noise amplitudes v in N·m: the two-link arm's pair, repeated.
    pub noise: [f64; 2],
    /// The initial error e1(0) = q(0) − q_d(0) of every joint in rad.
    pub e0: f64,
    /// Output bound κ_c in rad (the two-link arm's 1.22).
    pub kappa_c: f64,
    /// Bound on |q_d| in rad (1: the reference's amplitude).
    pub kappa_d: f64,
}

/// The n-link arm's defaults for the shared fields.
pub const DEFAULTS: Defaults = Defaults {
    tau_m: 25.0,
    noise: [1.2, 1.0],
    e0: 0.1,
    kappa_c: 1.22,
    kappa_d: 1.0,
};

/// The control group of these fields on the page.
const GROUP: &str = "Plant and actuator";

impl NLinkArm {
    /// Every field of the group, with its label, unit and range; each holds one value per link.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "plant.m",
            GROUP,
            "m",
            "m, mass of each link",
            "kg",
            Gt(0.0),
            Ge(100.0),
            true,
        ),
        num(
            "plant.L",
            GROUP,
            "L",
            "L, length of each link",
            "m",
            Gt(0.0),
            Ge(10.0),
            true,
        ),
        num(
            "plant.lc",
            GROUP,
            "l_c",
            "l_c, joint to the link's centre of mass",
            "m",
            Gt(0.0),
            Ge(10.0),
            true,
        ),
        num(
            "plant.I",
            GROUP,
            "I",
            "I, inertia of each link about its centre of mass",
            "kg·m²",
            Gt(0.0),
            Ge(100.0),
            true,
        ),
        num(
            "plant.viscous",
            GROUP,
            "f_v",
            "f_v, viscous friction of each joint",
            "N·m·s/rad",
            Ge(0.0),
            Ge(100.0),
            true,
        ),
        num(
            "plant.coulomb",
            GROUP,
            "f_c",
            "f_c, Coulomb-like friction of each joint (f_c tanh q̇)",
            "N·m",
            Ge(0.0),
            Ge(100.0),
            true,
        ),
        num(
            "plant.g",
            GROUP,
            "g",
            "g, gravitational acceleration",
            "m/s²",
            Ge(0.0),
            Ge(100.0),
            false,
        ),
    ];
}
