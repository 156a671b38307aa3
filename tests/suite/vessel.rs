//! The surface vessel against what must be true of an Euler-Lagrange system in the
//! earth-fixed frame, and against a derivation written here from its kinetic energy
//! and the body-frame model, without the plant's own earth-frame formulas.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::model::vessel::{rotation, Matrix3, Vector3, Vessel};
use els_playground::model::Plant;
use els_playground::sim::integrator::{Breach, FixedStep, Rk4, Stepper, System, Work};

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

    fn state(&mut self) -> (Vector3, Vector3) {
        (
            Vector3::new(self.next(-5.0, 5.0), self.next(-5.0, 5.0), self.next(-7.0, 7.0)),
            Vector3::new(self.next(-1.0, 1.0), self.next(-1.0, 1.0), self.next(-1.0, 1.0)),
        )
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_at_every_heading() {
    let vessel = Vessel::default();
    for k in 0..=72 {
        let q = Vector3::new(0.3, -1.0, -6.3 + k as f64 * 0.175);
        let m = vessel.mass_matrix(&q);
        assert!((m - m.transpose()).abs().max() < 1e-14, "M symmetric at {q:?}");
        let eigen = m.symmetric_eigenvalues();
        assert!(eigen.min() > 2.0, "M positive definite at {q:?}: {eigen}");
    }
}

#[test]
fn m_dot_minus_two_c_is_skew_symmetric_in_the_earth_frame() {
    let vessel = Vessel::default();
    let mut rng = Lcg(5);
    for _ in 0..200 {
        let (q, dq) = rng.state();
        let h = 1e-6;
        let m_dot = (vessel.mass_matrix(&(q + h * dq)) - vessel.mass_matrix(&(q - h * dq))) / (2.0 * h);
        let n = m_dot - 2.0 * vessel.coriolis(&q, &dq);
        assert!(
            (n + n.transpose()).abs().max() < 1e-7,
            "Ṁ - 2C not skew at q = {q:?}, q̇ = {dq:?}: {n}"
        );
    }
}

/// The kinetic energy written from its definition: ½ νᵀ M ν with ν the body-frame
/// velocity, M the rigid-body plus added-mass inertia built here from the
/// coefficients.
fn kinetic_energy(v: &Vessel, q: &Vector3, dq: &Vector3) -> f64 {
    let (s, c) = q[2].sin_cos();
    let nu = Vector3::new(c * dq[0] + s * dq[1], -s * dq[0] + c * dq[1], dq[2]);
    let m = Matrix3::new(
        v.m - v.x_udot,
        0.0,
        0.0,
        0.0,
        v.m - v.y_vdot,
        v.m * v.xg - v.y_rdot,
        0.0,
        v.m * v.xg - v.y_rdot,
        v.iz - v.n_rdot,
    );
    0.5 * nu.dot(&(m * nu))
}

#[test]
fn inertia_and_coriolis_match_lagranges_equations_of_the_kinetic_energy() {
    let vessel = Vessel::default();
    let mut rng = Lcg(9);
    let h = 1e-5;
    for _ in 0..100 {
        let (q, dq) = rng.state();
        let t = |q: &Vector3, dq: &Vector3| kinetic_energy(&vessel, q, dq);
        // M* = ∂²T/∂q̇², by central differences (T is quadratic in q̇, so exactly).
        let unit = |j: usize| Vector3::from_fn(|i, _| if i == j { 1.0 } else { 0.0 });
        let mass = Matrix3::from_fn(|i, j| {
            let (ei, ej) = (unit(i), unit(j));
            (t(&q, &(dq + ei + ej)) - t(&q, &(dq + ei - ej)) - t(&q, &(dq - ei + ej))
                + t(&q, &(dq - ei - ej)))
                / 4.0
        });
        assert!((mass - vessel.mass_matrix(&q)).abs().max() < 1e-9, "M at {q:?}");
        // Lagrange: C q̇ = Ṁ q̇ - ∂T/∂q, with Ṁ along the motion.
        let m_at = |q: &Vector3| vessel.mass_matrix(q);
        let m_dot = (m_at(&(q + h * dq)) - m_at(&(q - h * dq))) / (2.0 * h);
        let dt_dq =
            Vector3::from_fn(|j, _| (t(&(q + h * unit(j)), &dq) - t(&(q - h * unit(j)), &dq)) / (2.0 * h));
        let expected = m_dot * dq - dt_dq;
        let ours = vessel.coriolis(&q, &dq) * dq;
        assert!(
            (expected - ours).abs().max() < 1e-6,
            "C q̇ at {q:?}, {dq:?}: {expected} vs {ours}"
        );
        assert_eq!(vessel.gravity(&q), Vector3::zeros());
    }
}

#[test]
fn damping_is_the_body_frame_model_rotated_to_the_earth_frame() {
    let vessel = Vessel::default();
    let v = &vessel;
    let mut rng = Lcg(13);
    for _ in 0..100 {
        let (q, dq) = rng.state();
        let (s, c) = q[2].sin_cos();
        let (u, vv, r) = (c * dq[0] + s * dq[1], -s * dq[0] + c * dq[1], dq[2]);
        // Skjetne, Smogeli and Fossen (2004), their eq. for D(ν) ν, term by term.
        let x = -(v.x_u + v.x_uu * u.abs() + v.x_uuu * u * u) * u;
        let y = -(v.y_v + v.y_vv * vv.abs() + v.y_rv * r.abs()) * vv
            - (v.y_r + v.y_vr * vv.abs() + v.y_rr * r.abs()) * r;
        let n = -(v.n_v + v.n_vv * vv.abs() + v.n_rv * r.abs()) * vv
            - (v.n_r + v.n_vr * vv.abs() + v.n_rr * r.abs()) * r;
        let expected = Vector3::new(c * x - s * y, s * x + c * y, n);
        let ours = vessel.friction(&q, &dq);
        assert!((expected - ours).abs().max() < 1e-12, "D q̇ at {q:?}, {dq:?}");
    }
    let linear = Vessel {
        quadratic: false,
        ..Vessel::default()
    };
    let (q, dq) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.5, 0.0, 0.0));
    assert!((linear.friction(&q, &dq)[0] - 0.72253 * 0.5).abs() < 1e-15);
}

/// The free vessel driven by a constant body-frame force, for the energy balance.
struct Driven {
    vessel: Vessel,
    force: Vector3,
}

impl System for Driven {
    type Sample = ();
    fn dim(&self) -> usize {
        7 // q, q̇, and the work done by force minus damping
    }
    fn derivatives(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Breach> {
        let (q, dq) = (Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5]));
        let tau = rotation(q[2]) * self.force;
        let ddq = self.vessel.acceleration(&q, &dq, &tau).ok_or(Breach::NonFinite)?;
        dx[..3].copy_from_slice(dq.as_slice());
        dx[3..6].copy_from_slice(ddq.as_slice());
        dx[6] = tau.dot(&dq) - self.vessel.friction(&q, &dq).dot(&dq);
        Ok(())
    }
    fn admissible(&self, _t: f64, _x: &[f64]) -> Result<(), Breach> {
        Ok(())
    }
}

#[test]
fn energy_changes_by_the_work_of_the_force_less_the_damping() {
    // dT/dt = τᵀq̇ - q̇ᵀ D* q̇: the Coriolis terms do no work. Integrate the motion and
    // the power over 20 s of a turning, accelerating vessel.
    let mut sys = Driven {
        vessel: Vessel::default(),
        force: Vector3::new(1.0, 0.3, 0.2),
    };
    let mut x = [0.0, 0.0, 0.3, 0.2, -0.1, 0.05, 0.0];
    let plant = sys.vessel.clone();
    let energy = |x: &[f64]| {
        kinetic_energy(
            &plant,
            &Vector3::new(x[0], x[1], x[2]),
            &Vector3::new(x[3], x[4], x[5]),
        )
    };
    let e0 = energy(&x);
    let mut stepper = FixedStep::new(Rk4::new(7), 7, 1);
    let mut k1 = [0.0; 7];
    let dt = 1e-3;
    let mut work = Work::default();
    for n in 0..20_000 {
        let t = n as f64 * dt;
        sys.derivatives(t, &x, &mut k1).unwrap();
        work += stepper
            .advance(&mut sys, t, t + dt, &mut x, &k1, &mut |_| {})
            .unwrap();
    }
    let gained = energy(&x) - e0;
    assert!(gained.abs() > 0.1, "the test moves energy: {gained}");
    assert!(
        (gained - x[6]).abs() < 1e-8 * gained.abs().max(1.0),
        "ΔT = {gained}, work = {}",
        x[6]
    );
    assert_eq!(work.steps, 20_000);
}

#[test]
fn the_figure_of_eight_has_the_derivatives_it_claims_and_a_bounded_heading() {
    let vessel = Vessel::default();
    let h = 1e-5;
    let mut max_heading: f64 = 0.0;
    for k in 0..600 {
        let t = k as f64 * 0.1;
        let r = vessel.reference(t);
        let (a, b) = (vessel.reference(t - h), vessel.reference(t + h));
        let dq = (b.q - a.q) / (2.0 * h);
        let ddq = (b.dq - a.dq) / (2.0 * h);
        assert!((dq - r.dq).abs().max() < 1e-6, "q̇_d at {t}: {dq} vs {}", r.dq);
        assert!((ddq - r.ddq).abs().max() < 1e-6, "q̈_d at {t}: {ddq} vs {}", r.ddq);
        // The heading points along the path.
        let along = r.q[2].sin_cos();
        let speed = (r.dq[0] * r.dq[0] + r.dq[1] * r.dq[1]).sqrt();
        assert!((r.dq[0] - speed * along.1).abs() < 1e-12 && (r.dq[1] - speed * along.0).abs() < 1e-12);
        max_heading = max_heading.max(r.q[2].abs());
        assert!(r.q[0].abs() <= 1.0 + 1e-12 && r.q[1].abs() <= 2.0 + 1e-12);
    }
    assert!(
        (max_heading - 0.75 * std::f64::consts::PI).abs() < 1e-3,
        "{max_heading}"
    );
}

#[test]
fn a_scenario_picks_the_vessel_with_one_field_and_gets_its_defaults() {
    use els_playground::scenario::PlantModel;
    use els_playground::{simulate, Scenario, Scheme};
    let s = Scenario::from_json(r#"{"plant": {"model": "vessel"}, "sim": {"t_f": 1}}"#).unwrap();
    assert!(matches!(s.plant, PlantModel::Vessel(_)));
    assert_eq!(s.dofs(), 3);
    assert_eq!(s.task.q0.len(), 3);
    assert_eq!(s.actuator.tau_m, vec![2.0, 2.0, 1.5]);
    let e = Scenario::from_json(r#"{"plant": {"model": "vessel", "m": "heavy"}}"#).unwrap_err();
    assert_eq!(e.field(), "plant.m", "{e}");
    let e = Scenario::from_json(r#"{"plant": {"model": "vessel", "m1": 1}}"#).unwrap_err();
    assert_eq!(e.field(), "plant.m1", "an arm field on the vessel: {e}");
    let e = Scenario::from_json(r#"{"plant": {"model": "raft"}}"#).unwrap_err();
    assert_eq!(e.field(), "plant.model", "{e}");
    let e = Scenario::from_json(r#"{"plant": {"model": "vessel"}, "task": {"q0": [0, 0]}}"#).unwrap_err();
    assert_eq!(e.field(), "task.q0", "{e}");
    let e = Scenario::from_json(r#"{"plant": {"model": "vessel", "xg": 5}}"#).unwrap_err();
    assert_eq!(
        e.field(),
        "plant.Iz",
        "the sway-yaw inertia must stay positive definite: {e}"
    );
    // Every scheme runs on it with three degrees of freedom in its trace.
    for scheme in Scheme::ALL {
        let run = simulate(&s, scheme).unwrap();
        assert_eq!(run.trace.dofs(), 3, "{scheme}");
        assert!(run
            .trace
            .to_csv()
            .starts_with("t,q1,q2,q3,qd1,qd2,qd3,e1_1,e1_2,e1_3,"));
        assert_eq!(run.metrics.iae.len(), 3);
    }
}

#[test]
fn the_vessel_presets_do_what_the_study_says() {
    use els_playground::{simulate, Scenario, Scheme, Status};
    let eight = Scenario::from_json(include_str!("../../scenarios/vessel-figure-eight.json")).unwrap();
    for scheme in Scheme::ALL {
        let run = simulate(&eight, scheme).unwrap();
        assert_eq!(run.status, Status::Ok, "{scheme} runs the minute");
        if scheme != Scheme::Smc {
            assert!(run.metrics.constraint_held, "{scheme}");
            let zeta = run.metrics.zeta_final.unwrap();
            assert!(
                zeta > 2.5 && zeta < 3.5,
                "{scheme}: ζ settles in the stabilising lobe, {zeta}"
            );
        }
    }
    let rest = Scenario::from_json(include_str!("../../scenarios/vessel-at-rest.json")).unwrap();
    for scheme in [Scheme::Direct, Scheme::Indirect] {
        let run = simulate(&rest, scheme).unwrap();
        assert!(
            matches!(run.status, Status::StepBudget { t } if t < 2.0),
            "{scheme}: {:?}",
            run.status
        );
    }
}

/// The path's extent the page's view draws to (`Vessel::path_extent`) is how far the
/// reference really reaches: |x_d| up to a/2 north, |y_d| up to a east.
#[test]
fn the_path_extent_is_the_reach_of_the_reference() {
    for a in [2.0, 0.7] {
        let vessel = Vessel {
            path_a: a,
            ..Vessel::default()
        };
        let (north, east) = vessel.path_extent();
        let (mut x, mut y) = (0.0_f64, 0.0_f64);
        for k in 0..=4000 {
            let r = vessel.reference(vessel.path_period * f64::from(k) / 4000.0);
            x = x.max(r.q[0].abs());
            y = y.max(r.q[1].abs());
        }
        assert!((x - north).abs() < 1e-6 * a, "north: reaches {x}, extent {north}");
        assert!((y - east).abs() < 1e-6 * a, "east: reaches {y}, extent {east}");
    }
}
