//! What a scheme decides: the controller interface, the terms every scheme shares,
//! and the five schemes, for a plant of any number N of degrees of freedom.

pub mod neuroadaptive;
pub mod nussbaum;
pub mod rbf;
pub mod smc;
pub mod terms;

use crate::model::Vector;

/// What a controller sees at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Context<const N: usize> {
    pub t: f64,
    pub q: Vector<N>,
    pub dq: Vector<N>,
    /// Tracking error e1 = q - q_d.
    pub e1: Vector<N>,
    /// Velocity error e2 = q̇ - q̇_d.
    pub e2: Vector<N>,
}

/// What a controller decides at one instant, besides the derivative of its state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<const N: usize> {
    /// Commanded torque τ_c in N·m (before the actuator).
    pub tau_c: Vector<N>,
    /// The filtered error the scheme drives to zero (χ; S for the sliding-mode law).
    pub chi: Vector<N>,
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
pub trait Controller<const N: usize> {
    /// Length of the scheme's state vector.
    fn state_len(&self) -> usize;
    /// Writes the initial state into `z` (of length [`Controller::state_len`]).
    fn initial_state(&self, z: &mut [f64]);
    /// The bound κ on |e1,i| that the scheme needs respected, if it is constrained.
    fn error_bound(&self) -> Option<Vector<N>>;
    /// The command and the state derivative `dz` at context `ctx` and state `z`.
    /// `ctx.e1` is inside [`Controller::error_bound`] when the scheme has one.
    fn command(&mut self, ctx: &Context<N>, z: &[f64], dz: &mut [f64]) -> Command<N>;
}
