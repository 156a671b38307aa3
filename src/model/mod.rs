//! What the world does: the plant with the task it is set, the disturbance acting
//! on it and the actuator between the controller and the plant.
//!
//! Every plant is an Euler-Lagrange system with `N` degrees of freedom; `N` is a
//! type parameter, so the simulation of each plant is compiled for its own size
//! and the hot path stays on fixed-size vectors.

pub mod actuator;
pub mod disturbance;
pub mod nlink;
pub mod two_link;
pub mod vessel;

pub use actuator::Actuator;
pub use disturbance::Disturbance;
pub use two_link::TwoLinkArm;

/// A vector with one entry per degree of freedom.
pub type Vector<const N: usize> = nalgebra::SVector<f64, N>;
/// A matrix acting on such vectors.
pub type Matrix<const N: usize> = nalgebra::SMatrix<f64, N, N>;

/// The desired trajectory at one time, with its analytic derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<const N: usize> {
    /// q_d.
    pub q: Vector<N>,
    /// q̇_d.
    pub dq: Vector<N>,
    /// q̈_d.
    pub ddq: Vector<N>,
}

/// An Euler-Lagrange plant, eq. (1): `M(q) q̈ + C(q, q̇) q̇ + G(q) + F(q, q̇) = τ + τ_d`,
/// with the task the playground sets it (its desired trajectory) and the
/// deterministic part of the disturbance its environment applies.
///
/// The terms are separate methods so tests can check each one; the simulator calls
/// [`Plant::acceleration`], which a plant may override to share work between terms.
pub trait Plant<const N: usize> {
    /// Inertia matrix M(q).
    fn mass_matrix(&self, q: &Vector<N>) -> Matrix<N>;
    /// Coriolis and centripetal matrix C(q, q̇).
    fn coriolis(&self, q: &Vector<N>, dq: &Vector<N>) -> Matrix<N>;
    /// The Coriolis and centripetal forces C(q, q̇) q̇, which a plant may compute
    /// without the matrix.
    fn coriolis_forces(&self, q: &Vector<N>, dq: &Vector<N>) -> Vector<N> {
        self.coriolis(q, dq) * dq
    }
    /// Gravity vector G(q).
    fn gravity(&self, q: &Vector<N>) -> Vector<N>;
    /// Friction and damping vector F(q, q̇).
    fn friction(&self, q: &Vector<N>, dq: &Vector<N>) -> Vector<N>;

    /// Accelerations q̈ for the total generalised force `force = τ + τ_d`; `None`
    /// when M(q) is not positive definite.
    fn acceleration(&self, q: &Vector<N>, dq: &Vector<N>, force: &Vector<N>) -> Option<Vector<N>> {
        let rhs = force - self.coriolis(q, dq) * dq - self.gravity(q) - self.friction(q, dq);
        self.mass_matrix(q).cholesky().map(|m| m.solve(&rhs))
    }

    /// The desired trajectory q_d(t) and its derivatives.
    fn reference(&self, t: f64) -> Reference<N>;

    /// The deterministic part τ_det(t) of the disturbance.
    fn deterministic_disturbance(&self, t: f64) -> Vector<N>;
}

/// Something done with a plant whatever its number of degrees of freedom, such as the
/// simulation compiled for the plant's N: the list of plants
/// ([`crate::scenario::PlantModel::accept`]) hands each plant to it.
pub trait PlantVisitor {
    type Output;
    fn visit<const N: usize, P: Plant<N> + Clone>(self, plant: &P) -> Self::Output;
}
