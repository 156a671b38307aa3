//! What the world does: the plant, the disturbance acting on it and the actuator
//! between the controller and the plant.

pub mod actuator;
pub mod disturbance;
pub mod two_link;

pub use actuator::Actuator;
pub use disturbance::Disturbance;
pub use two_link::TwoLinkArm;

/// Number of joints of the simulated Euler-Lagrange system.
pub const N: usize = 2;

/// A vector with one entry per joint.
pub type JointVector = nalgebra::SVector<f64, N>;
/// A matrix acting on joint vectors.
pub type JointMatrix = nalgebra::SMatrix<f64, N, N>;

/// An Euler-Lagrange plant, eq. (1): `M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q, q̇) = τ + τ_d`.
///
/// The terms are separate methods so tests can check each one; the simulator calls
/// [`Plant::acceleration`], which a plant may override to share work between terms.
pub trait Plant {
    /// Inertia matrix M(q).
    fn mass_matrix(&self, q: &JointVector) -> JointMatrix;
    /// Coriolis and centripetal matrix C(q, q̇).
    fn coriolis(&self, q: &JointVector, dq: &JointVector) -> JointMatrix;
    /// Gravity vector G(q).
    fn gravity(&self, q: &JointVector) -> JointVector;
    /// Friction vector F(q, q̇).
    fn friction(&self, q: &JointVector, dq: &JointVector) -> JointVector;

    /// Joint accelerations q̈ for the total generalised force `force = τ + τ_d`;
    /// `None` when M(q) is singular.
    fn acceleration(&self, q: &JointVector, dq: &JointVector, force: &JointVector) -> Option<JointVector> {
        let rhs = force - self.coriolis(q, dq) * dq - self.gravity(q) - self.friction(q, dq);
        self.mass_matrix(q).try_inverse().map(|m_inv| m_inv * rhs)
    }
}
