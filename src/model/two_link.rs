//! The paper's two-link planar manipulator, eqs. (47)-(50) as read in model spec §1,
//! §7, with the paper's task for it: the desired trajectory of model spec §2 and the
//! deterministic disturbance of eq. (51).

use serde::{Deserialize, Serialize};

use super::{Matrix, Plant, Reference, Vector};
use crate::catalog::Dof;
use crate::catalog::{num, FieldSpec, Limit::Exclusive as Gt, Limit::Inclusive as Ge};

/// Degrees of freedom of the arm: its two joint angles.
pub const DOF: usize = 2;
/// The joints as the page and the CLI name them.
pub const DOFS: [Dof; DOF] = [
    Dof {
        name: "joint 1",
        index: "1",
        symbol: "q1",
        unit: "rad",
        effort: "τ1",
        effort_unit: "N·m",
    },
    Dof {
        name: "joint 2",
        index: "2",
        symbol: "q2",
        unit: "rad",
        effort: "τ2",
        effort_unit: "N·m",
    },
];
/// A vector with one entry per joint.
pub type JointVector = Vector<DOF>;
/// A matrix acting on joint vectors.
pub type JointMatrix = Matrix<DOF>;

/// Angular frequency ω of the desired trajectory q_d = [sin(ω t), cos(ω t)] in rad/s.
pub const OMEGA: f64 = 0.05 * core::f64::consts::PI;

/// The desired trajectory of model spec §2 and its analytic derivatives at `t`.
pub fn reference(t: f64) -> Reference<DOF> {
    let w = OMEGA;
    let (s, c) = libm::sincos(w * t);
    Reference {
        q: JointVector::new(s, c),
        dq: JointVector::new(w * c, -w * s),
        ddq: JointVector::new(-w * w * s, -w * w * c),
    }
}

/// The deterministic part τ_det(t) of eq. (51), in N·m.
pub fn deterministic(t: f64) -> JointVector {
    use core::f64::consts::PI;
    JointVector::new(
        0.25 * libm::cos(0.1 * PI * t) * libm::sin(0.5 * t),
        0.125 * libm::sin(0.15 * t) * libm::sin(t / 3.0) * libm::cos(0.02 * t),
    )
}

/// Physical parameters of the two-link arm (paper Section IV).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TwoLinkArm {
    /// Mass of link 1 in kg (1.6).
    pub m1: f64,
    /// Mass of link 2 in kg (0.8).
    pub m2: f64,
    /// Length of link 1 in m (0.4).
    #[serde(rename = "L1")]
    pub big_l1: f64,
    /// Length of link 2 in m (0.3); it only draws the arm.
    #[serde(rename = "L2")]
    pub big_l2: f64,
    /// Distance from joint 1 to the centre of mass of link 1 in m (0.25).
    pub l1: f64,
    /// Distance from joint 2 to the centre of mass of link 2 in m (0.15).
    pub l2: f64,
    /// Moment of inertia of link 1 in kg·m² (0.0853).
    pub mu1: f64,
    /// Moment of inertia of link 2 in kg·m² (0.024).
    pub mu2: f64,
    /// Gravitational acceleration in m/s² (9.81).
    pub g: f64,
}

impl Default for TwoLinkArm {
    fn default() -> Self {
        Self {
            m1: 1.6,
            m2: 0.8,
            big_l1: 0.4,
            big_l2: 0.3,
            l1: 0.25,
            l2: 0.15,
            mu1: 0.0853,
            mu2: 0.024,
            g: 9.81,
        }
    }
}

/// The trigonometric terms of q that every part of the dynamics uses, computed once.
struct Angles {
    c1: f64,
    c2: f64,
    s2: f64,
    c12: f64,
}

impl Angles {
    fn of(q: &JointVector) -> Self {
        let (s2, c2) = libm::sincos(q[1]);
        Self {
            c1: libm::cos(q[0]),
            c2,
            s2,
            c12: libm::cos(q[0] + q[1]),
        }
    }
}

impl TwoLinkArm {
    fn mass(&self, a: &Angles) -> JointMatrix {
        let (m2, l2) = (self.m2, self.l2);
        let m11 = self.m1 * self.l1 * self.l1
            + m2 * (self.big_l1 * self.big_l1 + l2 * l2 + 2.0 * self.big_l1 * l2 * a.c2)
            + self.mu1
            + self.mu2;
        let m12 = m2 * (l2 * l2 + self.big_l1 * l2 * a.c2) + self.mu2;
        let m22 = m2 * l2 * l2 + self.mu2;
        JointMatrix::new(m11, m12, m12, m22)
    }

    fn coriolis_of(&self, a: &Angles, dq: &JointVector) -> JointMatrix {
        let h = self.m2 * self.big_l1 * self.l2 * a.s2;
        JointMatrix::new(-h * dq[1], -h * (dq[0] + dq[1]), h * dq[0], 0.0)
    }

    fn gravity_of(&self, a: &Angles) -> JointVector {
        let g2 = self.m2 * self.l2 * self.g * a.c12;
        JointVector::new(
            (self.m1 * self.l1 + self.m2 * self.big_l1) * self.g * a.c1 + g2,
            g2,
        )
    }

    fn friction_of(a: &Angles, dq: &JointVector) -> JointVector {
        JointVector::new(0.5 * libm::tanh(dq[0]), 0.5 * libm::tanh(dq[1]) * a.c12)
    }

    /// Total kinetic energy ½ q̇ᵀ M(q) q̇ in J.
    pub fn kinetic_energy(&self, q: &JointVector, dq: &JointVector) -> f64 {
        0.5 * dq.dot(&(self.mass_matrix(q) * dq))
    }
}

impl Plant<DOF> for TwoLinkArm {
    fn mass_matrix(&self, q: &JointVector) -> JointMatrix {
        self.mass(&Angles::of(q))
    }

    fn coriolis(&self, q: &JointVector, dq: &JointVector) -> JointMatrix {
        self.coriolis_of(&Angles::of(q), dq)
    }

    fn gravity(&self, q: &JointVector) -> JointVector {
        self.gravity_of(&Angles::of(q))
    }

    fn friction(&self, q: &JointVector, dq: &JointVector) -> JointVector {
        Self::friction_of(&Angles::of(q), dq)
    }

    fn acceleration(&self, q: &JointVector, dq: &JointVector, force: &JointVector) -> Option<JointVector> {
        let a = Angles::of(q);
        let rhs = force - self.coriolis_of(&a, dq) * dq - self.gravity_of(&a) - Self::friction_of(&a, dq);
        // M is symmetric 2x2: solve by Cramer's rule.
        let m = self.mass(&a);
        let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        if det.is_nan() || det <= 0.0 {
            return None;
        }
        Some(JointVector::new(
            (m[(1, 1)] * rhs[0] - m[(0, 1)] * rhs[1]) / det,
            (m[(0, 0)] * rhs[1] - m[(1, 0)] * rhs[0]) / det,
        ))
    }

    fn reference(&self, t: f64) -> Reference<DOF> {
        reference(t)
    }

    fn deterministic_disturbance(&self, t: f64) -> JointVector {
        deterministic(t)
    }
}

/// The control group of these fields on the page.
const GROUP: &str = "Plant and actuator";

impl TwoLinkArm {
    /// Every field of the group, with its label, unit and range.
    pub const FIELDS: &'static [FieldSpec] = &[
        num(
            "plant.m1",
            GROUP,
            "m1",
            "m1, mass of link 1",
            "kg",
            Gt(0.0),
            Ge(100.0),
            false,
        ),
        num(
            "plant.m2",
            GROUP,
            "m2",
            "m2, mass of link 2",
            "kg",
            Gt(0.0),
            Ge(100.0),
            false,
        ),
        num(
            "plant.L1",
            GROUP,
            "L1",
            "L1, length of link 1",
            "m",
            Gt(0.0),
            Ge(10.0),
            false,
        ),
        num(
            "plant.L2",
            GROUP,
            "L2",
            "L2, length of link 2 (drawing only)",
            "m",
            Gt(0.0),
            Ge(10.0),
            false,
        ),
        num(
            "plant.l1",
            GROUP,
            "l1",
            "l1, joint 1 to centre of mass of link 1",
            "m",
            Gt(0.0),
            Ge(10.0),
            false,
        ),
        num(
            "plant.l2",
            GROUP,
            "l2",
            "l2, joint 2 to centre of mass of link 2",
            "m",
            Gt(0.0),
            Ge(10.0),
            false,
        ),
        num(
            "plant.mu1",
            GROUP,
            "μ1",
            "μ1, inertia of link 1",
            "kg·m²",
            Gt(0.0),
            Ge(100.0),
            false,
        ),
        num(
            "plant.mu2",
            GROUP,
            "μ2",
            "μ2, inertia of link 2",
            "kg·m²",
            Gt(0.0),
            Ge(100.0),
            false,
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
