//! Error transformation shared by the constrained schemes, eqs. (19)-(23).

use crate::model::Vector;

/// ψ(e1) = diag(δ_i / (κ_i² - e1,i²)), eq. (20), as the vector of its diagonal.
pub fn psi<const N: usize>(e1: &Vector<N>, delta: &Vector<N>, kappa: &Vector<N>) -> Vector<N> {
    Vector::<N>::from_fn(|i, _| delta[i] / (kappa[i] * kappa[i] - e1[i] * e1[i]))
}

/// ψ̆(e1) = diag(δ_i (κ_i² + e1,i²) / (κ_i² - e1,i²)²), eq. (23), as its diagonal.
pub fn psi_breve<const N: usize>(e1: &Vector<N>, delta: &Vector<N>, kappa: &Vector<N>) -> Vector<N> {
    Vector::<N>::from_fn(|i, _| {
        let (k2, e2) = (kappa[i] * kappa[i], e1[i] * e1[i]);
        let gap = k2 - e2;
        delta[i] * (k2 + e2) / (gap * gap)
    })
}

/// χ = e2 + ψ(e1) e1, eq. (19).
pub fn chi<const N: usize>(
    e1: &Vector<N>,
    e2: &Vector<N>,
    delta: &Vector<N>,
    kappa: &Vector<N>,
) -> Vector<N> {
    e2 + psi(e1, delta, kappa).component_mul(e1)
}
