//! The plant against what must be true of an Euler-Lagrange system, and against an
//! independent derivation from the arm's geometry.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::model::two_link::{JointMatrix, JointVector};
use els_playground::model::{Plant, TwoLinkArm};
use els_playground::sim::integrator::{Breach, Euler, FixedStep, Method, Rk4, Stepper, System, Work};
use els_playground::sim::rosenbrock::Ros2;
use nalgebra::{Const, Dyn};

/// Deterministic pseudo-random numbers in [lo, hi) for test states.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_over_a_grid() {
    let arm = TwoLinkArm::default();
    for a in 0..=24 {
        for b in 0..=24 {
            let q = JointVector::new(-3.2 + a as f64 * 0.27, -3.2 + b as f64 * 0.27);
            let m = arm.mass_matrix(&q);
            assert_eq!(m[(0, 1)], m[(1, 0)], "M symmetric at {q:?}");
            assert!(
                m[(0, 0)] > 0.0 && m.determinant() > 0.0,
                "M positive definite at {q:?}: {m}"
            );
        }
    }
}

#[test]
fn m_dot_minus_two_c_is_skew_symmetric() {
    let arm = TwoLinkArm::default();
    let mut rng = Lcg(7);
    for _ in 0..200 {
        let q = JointVector::new(rng.next(-3.0, 3.0), rng.next(-3.0, 3.0));
        let dq = JointVector::new(rng.next(-5.0, 5.0), rng.next(-5.0, 5.0));
        let h = 1e-6;
        let m_dot = (arm.mass_matrix(&(q + h * dq)) - arm.mass_matrix(&(q - h * dq))) / (2.0 * h);
        let n = m_dot - 2.0 * arm.coriolis(&q, &dq);
        let sym = n + n.transpose();
        assert!(
            sym.abs().max() < 1e-7,
            "Ṁ - 2C not skew at q = {q:?}, q̇ = {dq:?}: {n}"
        );
    }
}

/// The arm with no torque, friction, disturbance or gravity, for the energy test.
struct FreeArm(TwoLinkArm);
impl System for FreeArm {
    type Sample = ();
    fn dim(&self) -> usize {
        4
    }
    fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Breach> {
        let (q, dq) = (JointVector::new(x[0], x[1]), JointVector::new(x[2], x[3]));
        let rhs = -self.0.coriolis(&q, &dq) * dq - self.0.gravity(&q);
        let ddq = self.0.mass_matrix(&q).try_inverse().ok_or(Breach::NonFinite)? * rhs;
        dx.copy_from_slice(&[dq[0], dq[1], ddq[0], ddq[1]]);
        Ok(())
    }
    fn admissible(&self, _t: f64, _x: &[f64]) -> Result<(), Breach> {
        Ok(())
    }
}

#[test]
fn kinetic_energy_is_conserved_without_torque_friction_or_gravity() {
    let arm = TwoLinkArm {
        g: 0.0,
        ..TwoLinkArm::default()
    };
    let mut sys = FreeArm(arm.clone());
    let mut x = vec![0.3, -0.8, 2.0, -3.0];
    let energy = |x: &[f64]| arm.kinetic_energy(&JointVector::new(x[0], x[1]), &JointVector::new(x[2], x[3]));
    let e0 = energy(&x);
    let (mut rk4, mut k1, mut next, dt) = (Rk4::new(4), vec![0.0; 4], vec![0.0; 4], 1e-3);
    let mut worst: f64 = 0.0;
    for n in 0..10_000 {
        let t = n as f64 * dt;
        sys.derivatives(t, &x, &mut k1).unwrap();
        rk4.step(&mut sys, t, dt, &x, &k1, &mut next).unwrap();
        std::mem::swap(&mut x, &mut next);
        worst = worst.max((energy(&x) - e0).abs() / e0);
    }
    // RK4 at dt = 1 ms over 10 s of fast free motion: drift stays below 1e-9.
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
    assert!(x[0].abs() > 1.0, "the arm moved");
}

/// x'' = -x as a first-order system, for the order test.
struct Oscillator;
impl System for Oscillator {
    type Sample = ();
    fn dim(&self) -> usize {
        2
    }
    fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Breach> {
        dx.copy_from_slice(&[x[1], -x[0]]);
        Ok(())
    }
    fn admissible(&self, _t: f64, _x: &[f64]) -> Result<(), Breach> {
        Ok(())
    }
}

/// Error at t = 1 of `substeps` equal steps from x = [1, 0], and the steps seen.
fn oscillator_error<M: Method>(method: M, substeps: u32) -> (f64, usize) {
    let mut stepper = FixedStep::new(method, 2, substeps);
    let mut x = vec![1.0, 0.0];
    let mut seen = 0;
    let work = stepper
        .advance(&mut Oscillator, 0.0, 1.0, &mut x, &[0.0, -1.0], &mut |_| {
            seen += 1
        })
        .unwrap();
    assert_eq!(work.steps, u64::from(substeps));
    ((x[0] - 1f64.cos()).hypot(x[1] + 1f64.sin()), seen)
}

#[test]
fn fixed_step_methods_converge_at_their_order() {
    for (name, order, errors) in [
        ("euler", 1, [100, 200].map(|m| oscillator_error(Euler, m))),
        ("rk4", 4, [100, 200].map(|m| oscillator_error(Rk4::new(2), m))),
    ] {
        // Every step point inside the segment is shown to the caller.
        assert_eq!((errors[0].1, errors[1].1), (99, 199), "{name}");
        let observed = (errors[0].0 / errors[1].0).log2();
        assert!((observed - order as f64).abs() < 0.1, "{name}: order {observed}");
    }
}

/// Three damped rotations x' = A x, one of them stiff (rate 1e4 s⁻¹): block k turns
/// (x, y) at ω_k while it decays at a_k, so x(t) is known exactly.
struct Rotations;
const ROTATIONS: [(f64, f64); 3] = [(-1e4, 10.0), (-1.0, 2.0), (-0.1, 0.5)];
impl System for Rotations {
    type Sample = ();
    fn dim(&self) -> usize {
        6
    }
    fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Breach> {
        for (k, (a, w)) in ROTATIONS.iter().enumerate() {
            dx[2 * k] = a * x[2 * k] - w * x[2 * k + 1];
            dx[2 * k + 1] = w * x[2 * k] + a * x[2 * k + 1];
        }
        Ok(())
    }
    fn admissible(&self, _t: f64, _x: &[f64]) -> Result<(), Breach> {
        Ok(())
    }
}

/// ROS2 over [0, 1] in segments of 10 ms from x = [1, 0, 1, 0, 1, 0].
fn ros2_rotations<S: Stepper<Rotations>>(mut stepper: S) -> (Vec<f64>, Work) {
    let mut x = vec![1.0, 0.0, 1.0, 0.0, 1.0, 0.0];
    let mut k1 = vec![0.0; 6];
    let mut work = Work::default();
    for n in 0..100 {
        let (t0, t1) = (n as f64 * 0.01, (n + 1) as f64 * 0.01);
        Rotations.derivatives(t0, &x, &mut k1).unwrap();
        work += stepper
            .advance(&mut Rotations, t0, t1, &mut x, &k1, &mut |_| {})
            .unwrap();
    }
    (x, work)
}

#[test]
fn ros2_is_accurate_and_stable_on_a_stiff_system_in_either_storage() {
    let (x, work) = ros2_rotations(Ros2::<Const<6>>::new(6, 1e-5, 1e-5, 0.01));
    for (k, (a, w)) in ROTATIONS.iter().enumerate() {
        let decay = a.exp();
        assert!(
            (x[2 * k] - decay * w.cos()).abs() < 1e-4,
            "block {k}: {x:?} after {work:?}"
        );
        assert!((x[2 * k + 1] - decay * w.sin()).abs() < 1e-4, "block {k}: {x:?}");
    }
    // RK4 would need steps below 2.8e-4 s (3,600 of them) for the stiff block alone.
    assert!(work.steps < 2000, "{work:?}");
    // Stack and heap storage run the same arithmetic.
    let (y, dyn_work) = ros2_rotations(Ros2::<Dyn>::new(6, 1e-5, 1e-5, 0.01));
    assert_eq!((x, work), (y, dyn_work));
}

/// Centre-of-mass positions from the geometry alone.
fn com_positions(arm: &TwoLinkArm, q: &JointVector) -> [(f64, f64); 2] {
    let (q1, q12) = (q[0], q[0] + q[1]);
    [
        (arm.l1 * q1.cos(), arm.l1 * q1.sin()),
        (
            arm.big_l1 * q1.cos() + arm.l2 * q12.cos(),
            arm.big_l1 * q1.sin() + arm.l2 * q12.sin(),
        ),
    ]
}

/// M(q) = Σ m_k J_kᵀ J_k + rotational inertia, with the position Jacobians of the
/// centres of mass differentiated by hand from [`com_positions`]: no use of the
/// plant's formulas.
fn lagrangian_mass(arm: &TwoLinkArm, q: &JointVector) -> JointMatrix {
    let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), (q[0] + q[1]).sin(), (q[0] + q[1]).cos());
    let j1 = nalgebra::Matrix2::new(-arm.l1 * s1, 0.0, arm.l1 * c1, 0.0);
    let j2 = nalgebra::Matrix2::new(
        -arm.big_l1 * s1 - arm.l2 * s12,
        -arm.l2 * s12,
        arm.big_l1 * c1 + arm.l2 * c12,
        arm.l2 * c12,
    );
    // Link 1 turns at q̇1, link 2 at q̇1 + q̇2.
    let rotation = JointMatrix::new(arm.mu1 + arm.mu2, arm.mu2, arm.mu2, arm.mu2);
    rotation + arm.m1 * j1.transpose() * j1 + arm.m2 * j2.transpose() * j2
}

fn potential(arm: &TwoLinkArm, q: &JointVector) -> f64 {
    let p = com_positions(arm, q);
    arm.g * (arm.m1 * p[0].1 + arm.m2 * p[1].1)
}

#[test]
fn dynamics_match_an_independent_lagrangian_derivation() {
    let arm = TwoLinkArm::default();
    let mut rng = Lcg(11);
    let h = 1e-5;
    for _ in 0..100 {
        let q = JointVector::new(rng.next(-3.0, 3.0), rng.next(-3.0, 3.0));
        let dq = JointVector::new(rng.next(-4.0, 4.0), rng.next(-4.0, 4.0));
        let m = lagrangian_mass(&arm, &q);
        assert!((m - arm.mass_matrix(&q)).abs().max() < 1e-8, "M at {q:?}");
        // Euler-Lagrange: C(q, q̇) q̇ = Ṁ q̇ - ½ ∂(q̇ᵀ M q̇)/∂q.
        let m_dot = (lagrangian_mass(&arm, &(q + h * dq)) - lagrangian_mass(&arm, &(q - h * dq))) / (2.0 * h);
        let dt_dq = JointVector::from_fn(|j, _| {
            let mut e = JointVector::zeros();
            e[j] = h;
            let t = |q: JointVector| 0.5 * dq.dot(&(lagrangian_mass(&arm, &q) * dq));
            (t(q + e) - t(q - e)) / (2.0 * h)
        });
        let coriolis = m_dot * dq - dt_dq;
        let ours = arm.coriolis(&q, &dq) * dq;
        assert!(
            (coriolis - ours).abs().max() < 1e-5,
            "C q̇ at {q:?}, {dq:?}: {coriolis} vs {ours}"
        );
        let gravity = JointVector::from_fn(|j, _| {
            let mut e = JointVector::zeros();
            e[j] = h;
            (potential(&arm, &(q + e)) - potential(&arm, &(q - e))) / (2.0 * h)
        });
        assert!((gravity - arm.gravity(&q)).abs().max() < 1e-6, "G at {q:?}");
    }
}

#[test]
fn friction_is_the_read_of_eq_50() {
    let arm = TwoLinkArm::default();
    let (q, dq) = (JointVector::new(0.4, 0.7), JointVector::new(1.5, -2.0));
    let f = arm.friction(&q, &dq);
    assert!((f[0] - 0.5 * 1.5f64.tanh()).abs() < 1e-15);
    assert!((f[1] - 0.5 * (-2.0f64).tanh() * 1.1f64.cos()).abs() < 1e-15);
}

#[test]
fn acceleration_solves_the_equation_of_motion() {
    let arm = TwoLinkArm::default();
    let (q, dq, force) = (
        JointVector::new(0.2, 1.1),
        JointVector::new(0.3, -0.4),
        JointVector::new(5.0, -2.0),
    );
    let ddq = arm.acceleration(&q, &dq, &force).unwrap();
    let residual =
        arm.mass_matrix(&q) * ddq + arm.coriolis(&q, &dq) * dq + arm.gravity(&q) + arm.friction(&q, &dq)
            - force;
    assert!(residual.abs().max() < 1e-12, "{residual}");
}
