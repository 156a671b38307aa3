//! The n-link arm (2 to 8 links) against what must be true of an Euler-Lagrange
//! system, and against a derivation written here from its kinetic and potential
//! energy, without the plant's composite-body or Newton-Euler recursions; for two
//! links, against the two-link arm's model.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::model::nlink::NLinkArm;
use els_playground::model::{Matrix, Plant, TwoLinkArm, Vector};
use els_playground::sim::integrator::{Breach, FixedStep, Rk4, Stepper, System};

/// Deterministic pseudo-random numbers in [lo, hi) for test states and links.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn vector<const N: usize>(&mut self, lo: f64, hi: f64) -> Vector<N> {
        Vector::<N>::from_fn(|_, _| self.next(lo, hi))
    }

    /// An arm of N unequal links, with friction.
    fn arm<const N: usize>(&mut self) -> NLinkArm {
        let mut arm = NLinkArm::uniform(N);
        for i in 0..N {
            arm.m[i] = self.next(0.1, 2.0);
            arm.length[i] = self.next(0.05, 0.5);
            arm.lc[i] = arm.length[i] * self.next(0.2, 0.8);
            arm.inertia[i] = self.next(1e-4, 0.05);
            arm.viscous[i] = self.next(0.0, 0.3);
            arm.coulomb[i] = self.next(0.0, 0.6);
        }
        arm.g = self.next(1.0, 12.0);
        arm
    }
}

fn unit<const N: usize>(j: usize) -> Vector<N> {
    Vector::<N>::from_fn(|i, _| if i == j { 1.0 } else { 0.0 })
}

/// Each link's centre of mass, written from the geometry: link i at the absolute
/// angle q_1 + … + q_i, its centre l_c,i along it from the end of link i − 1.
fn centres<const N: usize>(arm: &NLinkArm, q: &Vector<N>) -> Vec<(f64, f64, f64)> {
    let (mut x, mut y, mut theta) = (0.0, 0.0, 0.0);
    (0..N)
        .map(|i| {
            theta += q[i];
            let centre = (x + arm.lc[i] * theta.cos(), y + arm.lc[i] * theta.sin(), theta);
            x += arm.length[i] * theta.cos();
            y += arm.length[i] * theta.sin();
            centre
        })
        .collect()
}

/// T = Σ ½ m_i |ṙ_i|² + ½ I_i θ̇_i², with ṙ_i = Σ_{k<i} L_k θ̇_k (−sin θ_k, cos θ_k)
/// + l_c,i θ̇_i (−sin θ_i, cos θ_i) and θ̇_i = q̇_1 + … + q̇_i.
fn kinetic<const N: usize>(arm: &NLinkArm, q: &Vector<N>, dq: &Vector<N>) -> f64 {
    let (mut theta, mut rate) = (0.0, 0.0);
    let (mut vx, mut vy) = (0.0, 0.0);
    (0..N)
        .map(|i| {
            theta += q[i];
            rate += dq[i];
            let (s, c) = f64::sin_cos(theta);
            let (cx, cy) = (vx - arm.lc[i] * rate * s, vy + arm.lc[i] * rate * c);
            vx -= arm.length[i] * rate * s;
            vy += arm.length[i] * rate * c;
            0.5 * arm.m[i] * (cx * cx + cy * cy) + 0.5 * arm.inertia[i] * rate * rate
        })
        .sum()
}

fn potential<const N: usize>(arm: &NLinkArm, q: &Vector<N>) -> f64 {
    centres(arm, q)
        .iter()
        .zip(&arm.m)
        .map(|(c, m)| m * arm.g * c.1)
        .sum()
}

fn symmetric_positive_definite<const N: usize>(seed: u64) {
    let mut rng = Lcg(seed);
    for _ in 0..50 {
        let arm = rng.arm::<N>();
        let q = rng.vector::<N>(-3.2, 3.2);
        let m = arm.mass_matrix(&q);
        assert!(
            (m - m.transpose()).abs().max() < 1e-14 * m.abs().max(),
            "M symmetric, n = {N}"
        );
        let eigen = nalgebra::DMatrix::from_column_slice(N, N, m.as_slice()).symmetric_eigenvalues();
        assert!(eigen.min() > 0.0, "M positive definite, n = {N}: {eigen}");
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_for_2_to_8_links() {
    symmetric_positive_definite::<2>(1);
    symmetric_positive_definite::<3>(2);
    symmetric_positive_definite::<4>(3);
    symmetric_positive_definite::<5>(4);
    symmetric_positive_definite::<6>(5);
    symmetric_positive_definite::<7>(6);
    symmetric_positive_definite::<8>(7);
}

fn skew<const N: usize>(seed: u64) {
    let mut rng = Lcg(seed);
    for _ in 0..30 {
        let arm = rng.arm::<N>();
        let (q, dq) = (rng.vector::<N>(-3.2, 3.2), rng.vector::<N>(-2.0, 2.0));
        let h = 1e-6;
        let m_dot = (arm.mass_matrix(&(q + h * dq)) - arm.mass_matrix(&(q - h * dq))) / (2.0 * h);
        let c = arm.coriolis(&q, &dq);
        let n = m_dot - 2.0 * c;
        assert!(
            (n + n.transpose()).abs().max() < 1e-7,
            "Ṁ − 2C not skew, n = {N}: {n}"
        );
        // The matrix and the Newton-Euler forces are two computations of C q̇.
        let (ours, forces) = (c * dq, arm.coriolis_forces(&q, &dq));
        assert!(
            (ours - forces).abs().max() < 1e-11 * forces.abs().max().max(1.0),
            "C q̇, n = {N}: {ours} vs {forces}"
        );
    }
}

#[test]
fn m_dot_minus_two_c_is_skew_symmetric_and_c_q_dot_is_the_newton_euler_forces() {
    skew::<2>(11);
    skew::<3>(12);
    skew::<4>(13);
    skew::<5>(14);
    skew::<6>(15);
    skew::<7>(16);
    skew::<8>(17);
}

fn lagrange<const N: usize>(seed: u64) {
    let mut rng = Lcg(seed);
    let h = 1e-4;
    for _ in 0..10 {
        let arm = rng.arm::<N>();
        let (q, dq) = (rng.vector::<N>(-3.2, 3.2), rng.vector::<N>(-2.0, 2.0));
        let t = |q: &Vector<N>, dq: &Vector<N>| kinetic(&arm, q, dq);
        // M = ∂²T/∂q̇² (T is quadratic in q̇: a difference of unit steps is exact).
        let mass = Matrix::<N>::from_fn(|i, j| {
            let (ei, ej) = (unit::<N>(i), unit::<N>(j));
            (t(&q, &(dq + ei + ej)) - t(&q, &(dq + ei - ej)) - t(&q, &(dq - ei + ej))
                + t(&q, &(dq - ei - ej)))
                / 4.0
        });
        let ours = arm.mass_matrix(&q);
        assert!(
            (mass - ours).abs().max() < 1e-12 * ours.abs().max(),
            "M, n = {N}: {mass} vs {ours}"
        );
        // C q̇ = Ṁ q̇ − ∂T/∂q, Ṁ along the motion; G = ∂V/∂q.
        let m_dot = (arm.mass_matrix(&(q + h * dq)) - arm.mass_matrix(&(q - h * dq))) / (2.0 * h);
        let dt_dq = Vector::<N>::from_fn(|j, _| {
            (t(&(q + h * unit::<N>(j)), &dq) - t(&(q - h * unit::<N>(j)), &dq)) / (2.0 * h)
        });
        let expected = m_dot * dq - dt_dq;
        let forces = arm.coriolis_forces(&q, &dq);
        assert!(
            (expected - forces).abs().max() < 1e-5 * forces.abs().max().max(1.0),
            "C q̇, n = {N}: {expected} vs {forces}"
        );
        let dv = Vector::<N>::from_fn(|j, _| {
            (potential(&arm, &(q + h * unit::<N>(j))) - potential(&arm, &(q - h * unit::<N>(j)))) / (2.0 * h)
        });
        let gravity = arm.gravity(&q);
        assert!(
            (dv - gravity).abs().max() < 1e-6 * gravity.abs().max().max(1.0),
            "G, n = {N}: {dv} vs {gravity}"
        );
        // Friction: b q̇ + c tanh(q̇) at each joint.
        let f = arm.friction(&q, &dq);
        for i in 0..N {
            let expected = arm.viscous[i] * dq[i] + arm.coulomb[i] * dq[i].tanh();
            assert!((f[i] - expected).abs() <= 1e-15, "friction, n = {N}: {f}");
        }
    }
}

#[test]
fn inertia_coriolis_and_gravity_match_lagranges_equations_of_the_energies() {
    lagrange::<2>(21);
    lagrange::<3>(22);
    lagrange::<4>(23);
    lagrange::<5>(24);
    lagrange::<6>(25);
    lagrange::<7>(26);
    lagrange::<8>(27);
}

/// The arm without friction under a constant torque, with the work that torque does.
struct Driven<const N: usize> {
    arm: NLinkArm,
    torque: Vector<N>,
}

impl<const N: usize> System for Driven<N> {
    type Sample = ();
    fn dim(&self) -> usize {
        2 * N + 1
    }
    fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Breach> {
        let q = Vector::<N>::from_column_slice(&x[..N]);
        let dq = Vector::<N>::from_column_slice(&x[N..2 * N]);
        let ddq = self
            .arm
            .acceleration(&q, &dq, &self.torque)
            .ok_or(Breach::NonFinite)?;
        dx[..N].copy_from_slice(dq.as_slice());
        dx[N..2 * N].copy_from_slice(ddq.as_slice());
        dx[2 * N] = self.torque.dot(&dq);
        Ok(())
    }
    fn admissible(&self, _t: f64, _x: &[f64]) -> Result<(), Breach> {
        Ok(())
    }
}

fn energy_balance<const N: usize>(seed: u64) {
    // d(T + V)/dt = τᵀ q̇ without friction: integrate a swinging, driven chain for 1 s.
    let mut rng = Lcg(seed);
    let mut arm = rng.arm::<N>();
    arm.viscous = vec![0.0; N];
    arm.coulomb = vec![0.0; N];
    let torque = rng.vector::<N>(-0.3, 0.3);
    let mut sys = Driven {
        arm: arm.clone(),
        torque,
    };
    let mut x = vec![0.0; 2 * N + 1];
    for i in 0..N {
        x[i] = rng.next(-1.0, 1.0);
        x[N + i] = rng.next(-0.5, 0.5);
    }
    let energy = |x: &[f64]| {
        let (q, dq) = (
            Vector::<N>::from_column_slice(&x[..N]),
            Vector::<N>::from_column_slice(&x[N..2 * N]),
        );
        0.5 * dq.dot(&(arm.mass_matrix(&q) * dq)) + arm.potential_energy(&q)
    };
    let e0 = energy(&x);
    let dim = 2 * N + 1;
    let mut stepper = FixedStep::new(Rk4::new(dim), dim, 1);
    let mut k1 = vec![0.0; dim];
    let dt = 2e-5;
    for n in 0..50_000 {
        let t = n as f64 * dt;
        sys.derivatives(t, &x, &mut k1).unwrap();
        stepper
            .advance(&mut sys, t, t + dt, &mut x, &k1, &mut |_| {})
            .unwrap();
    }
    let gained = energy(&x) - e0;
    let moved: f64 = (0..N).map(|i| x[N + i].abs()).sum();
    assert!(moved > 0.1, "the chain moves, n = {N}");
    assert!(
        (gained - x[2 * N]).abs() < 1e-7 * e0.abs().max(1.0),
        "n = {N}: Δ(T + V) = {gained}, work = {}",
        x[2 * N]
    );
}

#[test]
fn energy_changes_by_the_work_of_the_torque_without_friction() {
    energy_balance::<2>(31);
    energy_balance::<3>(32);
    energy_balance::<4>(33);
    energy_balance::<6>(35);
    energy_balance::<8>(37);
}

#[test]
fn two_links_with_the_two_link_arms_parameters_have_its_dynamics() {
    let two = TwoLinkArm::default();
    let chain = NLinkArm::of_two_link(&two);
    let mut rng = Lcg(41);
    for _ in 0..200 {
        let (q, dq, tau) = (
            rng.vector::<2>(-3.2, 3.2),
            rng.vector::<2>(-3.0, 3.0),
            rng.vector::<2>(-25.0, 25.0),
        );
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * a.abs().max(b.abs()).max(1.0);
        let (m, m2) = (chain.mass_matrix(&q), two.mass_matrix(&q));
        let (c, c2) = (chain.coriolis(&q, &dq), two.coriolis(&q, &dq));
        let (g, g2) = (chain.gravity(&q), two.gravity(&q));
        for k in 0..4 {
            assert!(
                close(m[k], m2[k]) && close(c[k], c2[k]),
                "M, C at {q}, {dq}: {m} {m2} {c} {c2}"
            );
        }
        assert!(close(g[0], g2[0]) && close(g[1], g2[1]), "G at {q}: {g} vs {g2}");
        // The two-link arm's friction on joint 2 carries the paper's cos(q1 + q2): give
        // each plant the other's friction, and the accelerations agree.
        let f = tau + chain.friction(&q, &dq) - two.friction(&q, &dq);
        let (a, a2) = (
            chain.acceleration(&q, &dq, &f).unwrap(),
            two.acceleration(&q, &dq, &tau).unwrap(),
        );
        assert!(
            (a - a2).abs().max() <= 1e-10 * a2.abs().max().max(1.0),
            "q̈ at {q}, {dq}: {a} vs {a2}"
        );
    }
    // The same task: reference and deterministic disturbance.
    for k in 0..400 {
        let t = k as f64 * 0.1;
        assert_eq!(Plant::<2>::reference(&chain, t), two.reference(t), "q_d at {t}");
        assert_eq!(
            Plant::<2>::deterministic_disturbance(&chain, t),
            two.deterministic_disturbance(t)
        );
    }
}

#[test]
fn the_reference_has_the_derivatives_it_claims() {
    let arm = NLinkArm::uniform(8);
    let h = 1e-5;
    for k in 0..400 {
        let t = k as f64 * 0.1;
        let r = Plant::<8>::reference(&arm, t);
        let (a, b) = (
            Plant::<8>::reference(&arm, t - h),
            Plant::<8>::reference(&arm, t + h),
        );
        assert!(((b.q - a.q) / (2.0 * h) - r.dq).abs().max() < 1e-8, "q̇_d at {t}");
        assert!(
            ((b.dq - a.dq) / (2.0 * h) - r.ddq).abs().max() < 1e-8,
            "q̈_d at {t}"
        );
        assert!(r.q.abs().max() <= 1.0);
    }
    assert_eq!(NLinkArm::reference_start(5), vec![0.0, 1.0, 0.0, -1.0, 0.0]);
}

#[test]
fn a_scenario_picks_an_arm_of_n_links_by_name_and_gets_its_defaults() {
    use els_playground::scenario::PlantModel;
    use els_playground::{simulate, Scenario, Scheme};
    let s = Scenario::from_json(
        r#"{"plant": {"model": "nlink_arm_4"}, "sim": {"t_f": 0.5, "integrator": "auto", "dt": 0.001}}"#,
    )
    .unwrap();
    assert!(matches!(&s.plant, PlantModel::NLinkArm(a) if a.links == 4));
    assert_eq!(
        (
            s.dofs(),
            s.task.q0.len(),
            s.actuator.tau_m.len(),
            s.disturbance.v.len()
        ),
        (4, 4, 4, 4)
    );
    assert!(
        s.initial_error().iter().all(|e| (e - 0.1).abs() < 1e-15),
        "e1(0) = 0.1 at every joint"
    );
    // It reads back as itself.
    assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    let refused = |json: &str| Scenario::from_json(json).unwrap_err();
    let e = refused(r#"{"plant": {"model": "nlink_arm_4", "m": [1, 1, 1]}}"#);
    assert_eq!(e.field(), "plant.m", "{e}");
    assert!(e.to_string().contains("needs 4 values"), "{e}");
    assert_eq!(
        refused(r#"{"plant": {"model": "nlink_arm_4", "L": [0.2, 0.2, -0.1, 0.2]}}"#).field(),
        "plant.L[2]"
    );
    assert_eq!(
        refused(r#"{"plant": {"model": "nlink_arm_9"}}"#).field(),
        "plant.model"
    );
    assert_eq!(
        refused(r#"{"plant": {"model": "nlink_arm_3", "links": 3}}"#).field(),
        "plant.links"
    );
    assert_eq!(
        refused(r#"{"plant": {"model": "nlink_arm_3"}, "task": {"q0": [0, 0]}}"#).field(),
        "task.q0"
    );
    // Every scheme runs on it, with four joints in its trace and its metrics.
    for scheme in Scheme::ALL {
        let run = simulate(&s, scheme).unwrap();
        assert_eq!(run.trace.dofs(), 4, "{scheme}");
        assert!(run.trace.to_csv().starts_with("t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,"));
        assert_eq!(run.metrics.iae.len(), 4);
        assert_eq!(run.dofs[3].name, "joint 4");
    }
}
