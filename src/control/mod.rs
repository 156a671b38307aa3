//! What a scheme decides: the controller interface, the reference trajectory, the
//! terms every scheme shares, and the five schemes.

pub mod neuroadaptive;
pub mod nussbaum;
pub mod rbf;
pub mod smc;
pub mod terms;

use crate::model::JointVector;

/// The desired trajectory of model spec §2: q_d = [sin(ω t), cos(ω t)], ω = 0.05 π.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// q_d in rad.
    pub q: JointVector,
    /// q̇_d in rad/s.
    pub dq: JointVector,
    /// q̈_d in rad/s².
    pub ddq: JointVector,
}

impl Reference {
    /// Angular frequency ω of the desired trajectory in rad/s.
    pub const OMEGA: f64 = 0.05 * core::f64::consts::PI;

    /// The reference and its analytic derivatives at time `t`.
    pub fn at(t: f64) -> Self {
        let w = Self::OMEGA;
        let (s, c) = (libm::sin(w * t), libm::cos(w * t));
        Self {
            q: JointVector::new(s, c),
            dq: JointVector::new(w * c, -w * s),
            ddq: JointVector::new(-w * w * s, -w * w * c),
        }
    }
}

/// What a controller sees at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Context {
    pub t: f64,
    pub q: JointVector,
    pub dq: JointVector,
    /// Tracking error e1 = q - q_d.
    pub e1: JointVector,
    /// Velocity error e2 = q̇ - q̇_d.
    pub e2: JointVector,
}

/// What a controller decides at one instant, besides the derivative of its state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Commanded torque τ_c in N·m (before the actuator).
    pub tau_c: JointVector,
    /// The filtered error the scheme drives to zero (χ; S for the sliding-mode law).
    pub chi: JointVector,
    /// The learned scalar: Θ̂ or θ̂; ||Ŵ|| (Frobenius) for the sliding-mode law.
    pub estimate: f64,
    /// The terms of a Nussbaum-gain law, for schemes that have one.
    pub nussbaum: Option<NussbaumTerms>,
}

/// The scalar terms of a neuroadaptive law at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NussbaumTerms {
    /// The Nussbaum variable ζ.
    pub zeta: f64,
    /// The gain N(ζ).
    pub n_zeta: f64,
    /// η = k + Θ̂ ς², eq. (32) / (43).
    pub eta: f64,
    /// ς(Z), eq. (26) / ς̄(Z), eq. (39).
    pub varsigma: f64,
}

/// A control scheme: gains plus its own adaptive state, which lives in the
/// closed loop's state vector so that the integrator advances it with the plant.
pub trait Controller {
    /// Length of the scheme's state vector.
    fn state_len(&self) -> usize;
    /// Writes the initial state into `z` (of length [`Controller::state_len`]).
    fn initial_state(&self, z: &mut [f64]);
    /// The bound κ on |e1,i| that the scheme needs respected, if it is constrained.
    fn error_bound(&self) -> Option<JointVector>;
    /// The command and the state derivative `dz` at context `ctx` and state `z`.
    /// `ctx.e1` is inside [`Controller::error_bound`] when the scheme has one.
    fn command(&mut self, ctx: &Context, z: &[f64], dz: &mut [f64]) -> Command;
}
