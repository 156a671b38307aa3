//! A fully actuated three-degree-of-freedom surface vessel, q = η = (x, y, ψ) in the
//! earth-fixed frame, written as an Euler-Lagrange system, with a figure-of-eight
//! path whose heading follows the path as its task.
//!
//! Body frame (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2011, ch. 6-7): M ν̇ + C(ν) ν + D(ν) ν = τ_b with ν = (u, v, r), η̇ = R(ψ) ν, and
//!
//! ```text
//! M = M_RB + M_A = [[m - X_u̇, 0, 0], [0, m - Y_v̇, m x_g - Y_ṙ], [0, m x_g - N_v̇, I_z - N_ṙ]]
//! C(ν) = [[0, 0, -m22 v - m23 r], [0, 0, m11 u], [m22 v + m23 r, -m11 u, 0]]   (rigid body + added mass)
//! D(ν) = -[[X_u, 0, 0], [0, Y_v, Y_r], [0, N_v, N_r]] + D_n(ν)                (linear + optional quadratic)
//! ```
//!
//! In the earth-fixed frame (R⁻¹ = Rᵀ, Ṙ = R S(r)): M*(ψ) = R M Rᵀ,
//! C*(ψ, η̇) = R (C(ν) − M S(r)) Rᵀ, D*(ψ, η̇) = R D(ν) Rᵀ, with ν = Rᵀ η̇, so that
//! M* η̈ + C* η̇ + D* η̇ = τ*, M* is symmetric positive definite and Ṁ* − 2C* is
//! skew-symmetric, as the paper's eq. (1) asks. G = 0, and F(q, q̇) = D* q̇.
//!
//! Parameters: CyberShip II, the 1:70 model of a supply ship at NTNU's marine
//! cybernetics laboratory (R. Skjetne, Ø. Smogeli, T. I. Fossen, "A nonlinear ship
//! manoeuvering model: identification and adaptive control with experiments for a
//! model ship", *Modeling, Identification and Control* 25(1), 3-27, 2004).

use serde::{Deserialize, Serialize};

use super::{Matrix, Plant, Reference, Vector};
use crate::catalog::{flag, num, Dof, FieldSpec, Limit::Exclusive as Gt, Limit::Inclusive as Ge};

/// Degrees of freedom of the vessel: x, y (north, east positions) and the heading ψ.
pub const DOF: usize = 3;
/// The degrees of freedom as the page and the CLI name them.
pub const DOFS: [Dof; DOF] = [
    Dof {
        name: "x position",
        index: "x",
        symbol: "x",
        unit: "m",
        effort: "X",
        effort_unit: "N",
    },
    Dof {
        name: "y position",
        index: "y",
        symbol: "y",
        unit: "m",
        effort: "Y",
        effort_unit: "N",
    },
    Dof {
        name: "heading",
        index: "ψ",
        symbol: "ψ",
        unit: "rad",
        effort: "N",
        effort_unit: "N·m",
    },
];
/// A vector in the vessel's coordinates (x, y, ψ) or (u, v, r).
pub type Vector3 = Vector<DOF>;
/// A matrix acting on such vectors.
pub type Matrix3 = Matrix<DOF>;

/// The vessel's defaults for the scenario groups shared with other plants.
pub struct Defaults {
    /// Force limits per axis, τ_m: surge-like x and y forces in N, yaw moment in N·m.
    pub tau_m: [f64; DOF],
    /// Noise amplitudes v in N and N·m.
    pub noise: [f64; DOF],
    /// Initial pose q(0): 0.2 m and 0.2 rad off the path's start (0, 0, -3π/4).
    pub q0: [f64; DOF],
    /// Output bounds |q_i| < κ_c,i in m, m and rad.
    pub kappa_c: [f64; DOF],
    /// Bounds on |q_d,i|: the path spans x ±a/2, y ±a and ψ ±3π/4 for a = 2 m.
    pub kappa_d: [f64; DOF],
    /// Horizon in s: one figure of eight.
    pub t_f: f64,
}

/// The vessel's defaults: error bounds κ = κ_c - κ_d of 0.5 m on the positions and
/// 0.644 rad on the heading.
pub const DEFAULTS: Defaults = Defaults {
    tau_m: [2.0, 2.0, 1.5],
    noise: [0.1, 0.1, 0.02],
    q0: [0.2, -0.2, -2.156_194_490_192_345],
    kappa_c: [1.5, 2.5, 3.0],
    kappa_d: [1.0, 2.0, 2.356_194_490_192_345],
    t_f: 60.0,
};

/// CyberShip II's parameters and the figure-of-eight task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Vessel {
    /// Mass m in kg (23.8).
    pub m: f64,
    /// Moment of inertia about the vertical axis I_z in kg·m² (1.76).
    #[serde(rename = "Iz")]
    pub iz: f64,
    /// Longitudinal position x_g of the centre of gravity in m (0.046).
    pub xg: f64,
    /// Added mass X_u̇ in kg (-2.0).
    pub x_udot: f64,
    /// Added mass Y_v̇ in kg (-10.0).
    pub y_vdot: f64,
    /// Added mass Y_ṙ = N_v̇ in kg·m (0.0).
    pub y_rdot: f64,
    /// Added inertia N_ṙ in kg·m² (-1.0).
    pub n_rdot: f64,
    /// Linear surge damping X_u in kg/s (-0.72253).
    pub x_u: f64,
    /// Linear sway damping Y_v in kg/s (-0.88965).
    pub y_v: f64,
    /// Sway force from yaw rate Y_r in kg·m/s (-7.250).
    pub y_r: f64,
    /// Yaw moment from sway N_v in kg·m/s (0.03130).
    pub n_v: f64,
    /// Linear yaw damping N_r in kg·m²/s (-1.900).
    pub n_r: f64,
    /// Whether the quadratic and cubic damping terms act (true).
    pub quadratic: bool,
    /// X_|u|u in kg/m (-1.32742).
    pub x_uu: f64,
    /// X_uuu in kg·s/m² (-5.86643).
    pub x_uuu: f64,
    /// Y_|v|v in kg/m (-36.47287).
    pub y_vv: f64,
    /// Y_|r|v in kg (-0.805).
    pub y_rv: f64,
    /// Y_|v|r in kg (-0.845).
    pub y_vr: f64,
    /// Y_|r|r in kg·m (-3.450).
    pub y_rr: f64,
    /// N_|v|v in kg (3.95645).
    pub n_vv: f64,
    /// N_|r|v in kg·m (0.130).
    pub n_rv: f64,
    /// N_|v|r in kg·m (0.080).
    pub n_vr: f64,
    /// N_|r|r in kg·m² (-0.750).
    pub n_rr: f64,
    /// Half-width a of the figure of eight in m: y_d (east) spans ±a, x_d (north)
    /// ±a/2 (2): the path is 2a wide (east-west) and a high (north-south).
    pub path_a: f64,
    /// Period of one figure of eight in s (60).
    pub path_period: f64,
}

impl Default for Vessel {
    fn default() -> Self {
        Self {
            m: 23.8,
            iz: 1.76,
            xg: 0.046,
            x_udot: -2.0,
            y_vdot: -10.0,
            y_rdot: 0.0,
            n_rdot: -1.0,
            x_u: -0.72253,
            y_v: -0.88965,
            y_r: -7.250,
            n_v: 0.03130,
            n_r: -1.900,
            quadratic: true,
            x_uu: -1.32742,
            x_uuu: -5.86643,
            y_vv: -36.47287,
            y_rv: -0.805,
            y_vr: -0.845,
            y_rr: -3.450,
            n_vv: 3.95645,
            n_rv: 0.130,
            n_vr: 0.080,
            n_rr: -0.750,
            path_a: 2.0,
            path_period: 60.0,
        }
    }
}

const VESSEL: &str = "Vessel (CyberShip II)";
const PATH: &str = "Figure-of-eight path";

/// The rotation R(ψ) from the body frame to the earth-fixed frame.
pub fn rotation(psi: f64) -> Matrix3 {
    let (s, c) = libm::sincos(psi);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

impl Vessel {
    /// The vessel's fields with their ranges: hydrodynamic coefficients keep the sign
    /// convention of Skjetne et al. (added mass and damping derivatives negative where
    /// they oppose the motion).
    pub const FIELDS: &'static [FieldSpec] = &[
        num("plant.m", VESSEL, "m", "m, mass", "kg", Gt(0.0), Ge(1e4), false),
        num(
            "plant.Iz",
            VESSEL,
            "I_z",
            "I_z, yaw moment of inertia",
            "kg·m²",
            Gt(0.0),
            Ge(1e4),
            false,
        ),
        num(
            "plant.xg",
            VESSEL,
            "x_g",
            "x_g, centre of gravity ahead of the origin",
            "m",
            Ge(-10.0),
            Ge(10.0),
            false,
        ),
        num(
            "plant.x_udot",
            VESSEL,
            "X_u̇",
            "X_u̇, surge added mass",
            "kg",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.y_vdot",
            VESSEL,
            "Y_v̇",
            "Y_v̇, sway added mass",
            "kg",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.y_rdot",
            VESSEL,
            "Y_ṙ",
            "Y_ṙ = N_v̇, sway-yaw added mass",
            "kg·m",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.n_rdot",
            VESSEL,
            "N_ṙ",
            "N_ṙ, yaw added inertia",
            "kg·m²",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.x_u",
            VESSEL,
            "X_u",
            "X_u, linear surge damping",
            "kg/s",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.y_v",
            VESSEL,
            "Y_v",
            "Y_v, linear sway damping",
            "kg/s",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.y_r",
            VESSEL,
            "Y_r",
            "Y_r, sway force from yaw rate",
            "kg·m/s",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.n_v",
            VESSEL,
            "N_v",
            "N_v, yaw moment from sway",
            "kg·m/s",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.n_r",
            VESSEL,
            "N_r",
            "N_r, linear yaw damping",
            "kg·m²/s",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        flag("plant.quadratic", VESSEL, "quadratic and cubic damping on"),
        num(
            "plant.x_uu",
            VESSEL,
            "X_|u|u",
            "X_|u|u, quadratic surge damping",
            "kg/m",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.x_uuu",
            VESSEL,
            "X_uuu",
            "X_uuu, cubic surge damping",
            "kg·s/m²",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.y_vv",
            VESSEL,
            "Y_|v|v",
            "Y_|v|v, quadratic sway damping",
            "kg/m",
            Ge(-1e4),
            Ge(0.0),
            false,
        ),
        num(
            "plant.y_rv",
            VESSEL,
            "Y_|r|v",
            "Y_|r|v",
            "kg",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.y_vr",
            VESSEL,
            "Y_|v|r",
            "Y_|v|r",
            "kg",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.y_rr",
            VESSEL,
            "Y_|r|r",
            "Y_|r|r",
            "kg·m",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.n_vv",
            VESSEL,
            "N_|v|v",
            "N_|v|v",
            "kg",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.n_rv",
            VESSEL,
            "N_|r|v",
            "N_|r|v",
            "kg·m",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.n_vr",
            VESSEL,
            "N_|v|r",
            "N_|v|r",
            "kg·m",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.n_rr",
            VESSEL,
            "N_|r|r",
            "N_|r|r, quadratic yaw damping",
            "kg·m²",
            Ge(-1e4),
            Ge(1e4),
            false,
        ),
        num(
            "plant.path_a",
            PATH,
            "a",
            "a, half-width of the figure of eight (east-west; north-south ±a/2)",
            "m",
            Gt(0.0),
            Ge(100.0),
            false,
        ),
        num(
            "plant.path_period",
            PATH,
            "",
            "period of one figure of eight",
            "s",
            Ge(1.0),
            Ge(1e4),
            false,
        ),
    ];
    /// The body-frame inertia M = M_RB + M_A (constant).
    pub fn body_mass(&self) -> Matrix3 {
        let m23 = self.m * self.xg - self.y_rdot;
        Matrix3::new(
            self.m - self.x_udot,
            0.0,
            0.0,
            0.0,
            self.m - self.y_vdot,
            m23,
            0.0,
            m23,
            self.iz - self.n_rdot,
        )
    }

    /// The body-frame Coriolis and centripetal matrix C(ν), rigid body and added mass.
    pub fn body_coriolis(&self, nu: &Vector3) -> Matrix3 {
        let mass = self.body_mass();
        let (m11, m22, m23) = (mass[(0, 0)], mass[(1, 1)], mass[(1, 2)]);
        let (u, v, r) = (nu[0], nu[1], nu[2]);
        let a = m22 * v + m23 * r;
        Matrix3::new(0.0, 0.0, -a, 0.0, 0.0, m11 * u, a, -m11 * u, 0.0)
    }

    /// The body-frame damping matrix D(ν): linear, plus the quadratic and cubic terms
    /// when they are on.
    pub fn body_damping(&self, nu: &Vector3) -> Matrix3 {
        let mut d = Matrix3::new(
            -self.x_u, 0.0, 0.0, 0.0, -self.y_v, -self.y_r, 0.0, -self.n_v, -self.n_r,
        );
        if self.quadratic {
            let (u, v, r) = (nu[0].abs(), nu[1].abs(), nu[2].abs());
            d[(0, 0)] -= self.x_uu * u + self.x_uuu * nu[0] * nu[0];
            d[(1, 1)] -= self.y_vv * v + self.y_rv * r;
            d[(1, 2)] -= self.y_vr * v + self.y_rr * r;
            d[(2, 1)] -= self.n_vv * v + self.n_rv * r;
            d[(2, 2)] -= self.n_vr * v + self.n_rr * r;
        }
        d
    }

    /// Why the inertia M = M_RB + M_A is not positive definite, if it is not: the
    /// field to name and what is wrong. (Its surge entry m - X_u̇ is positive within
    /// the fields' ranges; the sway-yaw block can lose definiteness.)
    pub fn inertia_problem(&self) -> Option<(&'static str, String)> {
        let mass = self.body_mass();
        let block = mass.fixed_view::<2, 2>(1, 1);
        (block[(0, 0)] <= 0.0 || block.determinant() <= 0.0).then(|| {
            (
                "plant.Iz",
                "the sway-yaw inertia [[m - Y_v̇, m x_g - Y_ṙ], [m x_g - Y_ṙ, I_z - N_ṙ]] must be positive definite"
                    .into(),
            )
        })
    }

    /// How far the figure of eight reaches from its centre, north (x) and east (y),
    /// in m: |x_d| ≤ a/2 and |y_d| ≤ a (see [`Plant::reference`]).
    pub fn path_extent(&self) -> (f64, f64) {
        (0.5 * self.path_a, self.path_a)
    }

    /// Angular frequency of the figure of eight in rad/s.
    fn omega(&self) -> f64 {
        2.0 * core::f64::consts::PI / self.path_period
    }
}

impl Plant<DOF> for Vessel {
    fn mass_matrix(&self, q: &Vector3) -> Matrix3 {
        let r = rotation(q[2]);
        r * self.body_mass() * r.transpose()
    }

    fn coriolis(&self, q: &Vector3, dq: &Vector3) -> Matrix3 {
        let rot = rotation(q[2]);
        let nu = rot.transpose() * dq;
        let r = nu[2];
        // Rᵀ Ṙ = S(r), the skew-symmetric matrix of the yaw rate.
        let s = Matrix3::new(0.0, -r, 0.0, r, 0.0, 0.0, 0.0, 0.0, 0.0);
        rot * (self.body_coriolis(&nu) - self.body_mass() * s) * rot.transpose()
    }

    fn gravity(&self, _q: &Vector3) -> Vector3 {
        Vector3::zeros()
    }

    /// The hydrodynamic damping D*(ψ, η̇) η̇ = R D(ν) ν.
    fn friction(&self, q: &Vector3, dq: &Vector3) -> Vector3 {
        let rot = rotation(q[2]);
        let nu = rot.transpose() * dq;
        rot * (self.body_damping(&nu) * nu)
    }

    /// The figure of eight x_d = -(a/2) sin 2s, y_d = -a sin s, s = ω t, with the
    /// heading along the path, ψ_d = atan2(ẏ_d, ẋ_d), which stays within ±3π/4 (it
    /// never reaches the branch cut of atan2, so it is continuous).
    fn reference(&self, t: f64) -> Reference<DOF> {
        let (a, w) = (self.path_a, self.omega());
        let s = w * t;
        let (s1, c1) = libm::sincos(s);
        let (s2, c2) = libm::sincos(2.0 * s);
        // ψ̇_d = ω f/g and ψ̈_d = ω² (f' g - f g')/g² with f = 2 c1 s2 - c2 s1,
        // g = c1² + c2², f' = 3 c1 c2, g' = -2 c1 s1 - 4 c2 s2 (derivatives in s).
        let f = 2.0 * c1 * s2 - c2 * s1;
        let g = c1 * c1 + c2 * c2;
        let df = 3.0 * c1 * c2;
        let dg = -2.0 * c1 * s1 - 4.0 * c2 * s2;
        Reference {
            q: Vector3::new(-0.5 * a * s2, -a * s1, libm::atan2(-c1, -c2)),
            dq: Vector3::new(-a * w * c2, -a * w * c1, w * f / g),
            ddq: Vector3::new(
                2.0 * a * w * w * s2,
                a * w * w * s1,
                w * w * (df * g - f * dg) / (g * g),
            ),
        }
    }

    /// A slowly turning environmental load (mean wind and wave drift) in N and N·m:
    /// the project's choice, of about 5 % of the default force limits.
    fn deterministic_disturbance(&self, t: f64) -> Vector3 {
        Vector3::new(
            0.1 * libm::cos(0.1 * t),
            0.1 * libm::sin(0.08 * t),
            0.02 * libm::sin(0.05 * t),
        )
    }
}
