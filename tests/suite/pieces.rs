//! The building blocks against hand values and direct formulas.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use els_playground::control::nussbaum::Nussbaum;
use els_playground::control::rbf::{Rbf, RbfParams};
use els_playground::control::smc::sig;
use els_playground::control::terms;
use els_playground::model::actuator::{Actuator, ActuatorModel};
use els_playground::model::disturbance::{Disturbance, DisturbanceParams};
use els_playground::model::two_link::JointVector;
use els_playground::model::two_link::{deterministic, reference};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn psi_psi_breve_and_chi_match_hand_values() {
    let (delta, kappa) = (JointVector::new(0.3, 0.3), JointVector::new(0.22, 0.22));
    let e1 = JointVector::new(0.2, -0.1);
    let e2 = JointVector::new(1.0, 2.0);
    // ψ1 = 0.3 / (0.0484 - 0.04) = 35.714285..., ψ2 = 0.3 / (0.0484 - 0.01) = 7.8125
    let psi = terms::psi(&e1, &delta, &kappa);
    assert!(
        close(psi[0], 0.3 / 0.0084, 1e-12) && close(psi[1], 7.8125, 1e-12),
        "{psi}"
    );
    // ψ̆1 = 0.3 · 0.0884 / 0.0084², ψ̆2 = 0.3 · 0.0584 / 0.0384²
    let pb = terms::psi_breve(&e1, &delta, &kappa);
    assert!(close(pb[0], 0.3 * 0.0884 / (0.0084 * 0.0084), 1e-12), "{pb}");
    assert!(close(pb[1], 0.3 * 0.0584 / (0.0384 * 0.0384), 1e-12), "{pb}");
    // χ = e2 + ψ e1 = [1 + 7.142857..., 2 - 0.78125]
    let chi = terms::chi(&e1, &e2, &delta, &kappa);
    assert!(
        close(chi[0], 1.0 + 0.2 * 0.3 / 0.0084, 1e-12) && close(chi[1], 1.21875, 1e-12),
        "{chi}"
    );
}

#[test]
fn paper_printed_initial_chi_is_as_the_spec_reports() {
    // Model spec §2: at t = 0, χ(0) ≈ [6.99, 0.78].
    let e1 = JointVector::new(0.2, 0.1);
    let e2 = JointVector::new(0.0, 0.0) - reference(0.0).dq;
    let chi = terms::chi(
        &e1,
        &e2,
        &JointVector::new(0.3, 0.3),
        &JointVector::new(0.22, 0.22),
    );
    assert!(
        (chi[0] - 6.99).abs() < 0.01 && (chi[1] - 0.78).abs() < 0.01,
        "{chi}"
    );
}

#[test]
fn rbf_fast_path_matches_the_direct_formula() {
    let mut seed = 3u64;
    let mut next = |lo: f64, hi: f64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
    };
    for params in [
        RbfParams::default(),
        RbfParams {
            ell: 2,
            width: 0.5,
            center_min: -1.0,
            center_max: 3.0,
        },
        RbfParams {
            ell: 200,
            width: 7.0,
            center_min: -20.0,
            center_max: 20.0,
        },
    ] {
        let rbf = Rbf::new(&params, 4);
        let (mut fast, mut direct) = (vec![0.0; params.ell], vec![0.0; params.ell]);
        for scale in [0.1, 1.0, 3.0, 30.0] {
            for _ in 0..500 {
                let x = [
                    next(-scale, scale),
                    next(-scale, scale),
                    next(-scale, scale),
                    next(-scale, scale),
                ];
                rbf.basis(&x, &mut fast);
                rbf.basis_direct(&x, &mut direct);
                for j in 0..params.ell {
                    assert!(
                        (fast[j] - direct[j]).abs() <= 1e-12,
                        "node {j} at {x:?}: {} vs {}",
                        fast[j],
                        direct[j]
                    );
                }
                let norm: f64 = direct.iter().map(|b| b * b).sum::<f64>().sqrt();
                assert!((rbf.norm(&x) - norm).abs() <= 1e-12);
            }
        }
    }
}

#[test]
fn rbf_centres_and_a_hand_value() {
    let rbf = Rbf::new(&RbfParams::default(), 4);
    assert_eq!(rbf.nodes(), 20);
    assert_eq!(rbf.center(0), -2.0);
    assert!((rbf.center(19) - 2.0).abs() < 1e-15);
    let mut b = vec![0.0; 20];
    rbf.basis(&[0.0; 4], &mut b);
    // Node 0 at a = -2: ||x - c||² = 16, b² = 4 → e^-4.
    assert!((b[0] - (-4.0f64).exp()).abs() < 1e-15);
}

#[test]
fn nussbaum_functions() {
    let z = 2.5f64;
    assert!(close(Nussbaum::Zeta2Cos.value(z), z * z * z.cos(), 1e-15));
    assert!(close(Nussbaum::Zeta2Sin.value(z), z * z * z.sin(), 1e-15));
    assert!(close(
        Nussbaum::ExpCos.value(z),
        (z * z).exp() * (std::f64::consts::FRAC_PI_2 * z).cos(),
        1e-14
    ));
    // ζ² cos ζ changes sign at π/2 and 3π/2: the lobe structure the study discusses.
    let n = Nussbaum::Zeta2Cos;
    assert!(n.value(1.5) > 0.0 && n.value(1.6) < 0.0 && n.value(4.7) < 0.0 && n.value(4.8) > 0.0);
    // The Nussbaum property: (1/s)∫0^s N swings to both signs without bound; in
    // closed form it is (s² sin s + 2s cos s - 2 sin s)/s, ≈ ±s at s = 2πk + π/2, 2πk + 3π/2.
    let mean = |s: f64| {
        let steps = 200_000;
        let h = s / steps as f64;
        (0..steps).map(|k| n.value((k as f64 + 0.5) * h) * h).sum::<f64>() / s
    };
    let pi = std::f64::consts::PI;
    assert!((mean(20.5 * pi) - 64.3716).abs() < 1e-3 && (mean(21.5 * pi) + 67.5146).abs() < 1e-3);
}

#[test]
fn saturation_clamps_and_erf_is_smooth_and_bounded() {
    let sat = Actuator {
        tau_m: vec![25.0, 10.0],
        model: ActuatorModel::Saturation,
    };
    let t = sat.apply(&JointVector::new(40.0, -3.0));
    assert_eq!((t[0], t[1]), (25.0, -3.0));
    assert_eq!(sat.apply(&JointVector::new(-40.0, 10.0))[0], -25.0);
    assert!(
        sat.saturated(&JointVector::new(25.0, 0.0), 0) && !sat.saturated(&JointVector::new(24.9, 0.0), 0)
    );
    let erf = Actuator {
        tau_m: vec![25.0, 10.0],
        model: ActuatorModel::Erf,
    };
    // ξ = τ_m erf(√π τ_c / (2 τ_m)): slope one at zero, never past τ_m.
    let small = erf.apply(&JointVector::new(1e-4, 0.0))[0];
    assert!(close(small, 1e-4, 1e-7));
    assert!(erf.apply(&JointVector::new(1e6, 0.0))[0] <= 25.0);
    // erf(√π/2) = 0.7899085945560627 at τ_c = τ_m.
    assert!(close(
        erf.apply(&JointVector::new(25.0, 0.0))[0],
        25.0 * 0.789_908_594_556_062_7,
        1e-12
    ));
}

#[test]
fn sig_is_signed_power() {
    let s = sig(&JointVector::new(-8.0, 0.0), 1.0 / 3.0);
    assert!(close(s[0], -2.0, 1e-14) && s[1] == 0.0);
    for k in 1..200 {
        let x = 1e-9 * 1.2f64.powi(k);
        for gamma in [0.05, 0.6, 0.7, 0.95] {
            let s = sig(&JointVector::new(x, -x), gamma);
            let exact = x.powf(gamma);
            assert!(
                (s[0] - exact).abs() <= 1e-14 * exact && s[1] == -s[0],
                "{x} ^ {gamma}"
            );
        }
    }
}

#[test]
fn deterministic_disturbance_is_eq_51() {
    let t = 3.7f64;
    let d = deterministic(t);
    let pi = std::f64::consts::PI;
    assert!(close(d[0], 0.25 * (0.1 * pi * t).cos() * (0.5 * t).sin(), 1e-14));
    assert!(close(
        d[1],
        0.125 * (0.15 * t).sin() * (t / 3.0).sin() * (0.02 * t).cos(),
        1e-14
    ));
}

#[test]
fn noise_is_seeded_and_deterministic() {
    let p = DisturbanceParams::default();
    let a = Disturbance::<2>::new(&p);
    let b = Disturbance::<2>::new(&p);
    let other = Disturbance::<2>::new(&DisturbanceParams { seed: 2, ..p.clone() });
    assert_eq!(a.noise(0.5234).as_slice(), b.noise(0.5234).as_slice());
    assert_ne!(a.noise(0.5234).as_slice(), other.noise(0.5234).as_slice());
    assert_eq!(a.noise(0.0).as_slice(), &[0.0, 0.0], "τ_w(0) = 0");
    let off = Disturbance::<2>::new(&DisturbanceParams {
        v: vec![0.0, 0.0],
        ..p
    });
    assert_eq!(off.noise(3.0).as_slice(), &[0.0, 0.0]);
    assert_ne!(
        off.torque(3.0, deterministic).as_slice(),
        &[0.0, 0.0],
        "τ_det stays when the noise is off"
    );
}

#[test]
fn noise_does_not_depend_on_the_step_size() {
    let p = DisturbanceParams::default();
    let probe = [0.25, 0.6667, 1.0, 1.2345];
    let mut values = Vec::new();
    for dt in [1e-3, 2.5e-4, 1e-4, 3e-3] {
        let mut d = Disturbance::<2>::new(&p);
        let mut seen = Vec::new();
        let mut t = 0.0;
        for &target in &probe {
            while t + dt <= target {
                t += dt;
                d.advance_to(t);
            }
            seen.push(d.noise(target));
        }
        values.push(seen);
    }
    for other in &values[1..] {
        for (a, b) in values[0].iter().zip(other) {
            assert_eq!(
                a.as_slice(),
                b.as_slice(),
                "τ_w at a probe time must not depend on the path"
            );
        }
    }
    // A cold query (no cursor moves) agrees too.
    assert_eq!(
        Disturbance::<2>::new(&p).noise(1.2345).as_slice(),
        values[0][3].as_slice()
    );
}

#[test]
fn noise_has_the_variance_the_filter_implies() {
    let p = DisturbanceParams {
        h_w: 1e-3,
        ..DisturbanceParams::default()
    };
    let mut d = Disturbance::<2>::new(&p);
    let (mut n, mut sum, mut sum2) = (0.0, [0.0; 2], [0.0; 2]);
    // Sample every 0.5 s (past the 1-s filter memory, nearly independent) over 4000 s.
    for k in 1..=8000u32 {
        let t = 20.0 + k as f64 * 0.5;
        d.advance_to(t);
        let w = d.noise(t);
        n += 1.0;
        for i in 0..2 {
            sum[i] += w[i];
            sum2[i] += w[i] * w[i];
        }
    }
    for i in 0..2 {
        let mean = sum[i] / n;
        let var = sum2[i] / n - mean * mean;
        let expected = d.stationary_variance(i);
        // v²(1-a)/((1+a)h) is v²/2 to 1e-7 at h = 1 ms.
        assert!((expected - p.v[i] * p.v[i] / 2.0).abs() < 1e-6);
        // 8000 samples: the variance estimate has a relative standard error near 2 %.
        assert!(
            (var / expected - 1.0).abs() < 0.08,
            "joint {i}: variance {var} vs {expected}"
        );
        assert!(
            mean.abs() < 4.0 * (expected / n).sqrt() * 1.5,
            "joint {i}: mean {mean}"
        );
    }
}
