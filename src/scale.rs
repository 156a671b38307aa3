//! What the number of links does (`els scale`): a scenario of the n-link arm carried
//! to every n of a range, each scheme's run there summarised with its cost, and the
//! RBF network's reach: its input dimension, how far the states a run visits lie
//! from the network's centres, and the same law with the network's weights held
//! at zero beside it. Timing is the caller's (the CLI measures it natively); all
//! else here is a pure function of the scenario.

use std::fmt::Write;

use serde::Serialize;

use crate::control::rbf::RbfParams;
use crate::model::nlink;
use crate::scenario::{PlantModel, Scenario, ScenarioError};
use crate::scheme::Scheme;
use crate::sim::{Run, Status, Trace};
use crate::text::num;

/// `base`, an n-link arm's scenario, carried to an arm of `links` links. Each
/// per-joint field keeps its meaning: one that holds the plant's default takes the
/// default for `links` (the chain of the same reach and mass, its start 0.1 rad off
/// the reference), one whose joints all hold the same value holds it at every
/// joint; any other cannot be carried, and is refused by name.
pub fn arm_of(base: &Scenario, links: usize) -> Result<Scenario, ScenarioError> {
    let PlantModel::NLinkArm(_) = &base.plant else {
        return Err(ScenarioError::Invalid {
            field: "plant.model".into(),
            value: base.plant.name().into(),
            allowed: "must be an n-link arm (nlink_arm_N): scale varies its number of links".into(),
        });
    };
    let target = PlantModel::NAMES
        .get(links)
        .filter(|_| (nlink::MIN_LINKS..=nlink::MAX_LINKS).contains(&links))
        .and_then(|name| PlantModel::from_name(name))
        .ok_or_else(|| ScenarioError::Invalid {
            field: "links".into(),
            value: links.to_string(),
            allowed: format!("must be from {} to {}", nlink::MIN_LINKS, nlink::MAX_LINKS),
        })?;
    let defaults = |plant: PlantModel| {
        serde_json::to_value(Scenario::default_for(plant)).expect("a scenario always serialises")
    };
    let own = PlantModel::from_name(base.plant.name()).expect("a plant's name names it");
    let (was, will) = (defaults(own), defaults(target.clone()));
    let mut tree = serde_json::to_value(base).expect("a scenario always serialises");
    for spec in base.fields().filter(|f| f.per_joint) {
        let pointer = format!("/{}", spec.path.replace('.', "/"));
        let Some(given) = tree.pointer(&pointer).cloned() else {
            continue;
        };
        let carried = if Some(&given) == was.pointer(&pointer) {
            will.pointer(&pointer).cloned().unwrap_or_default()
        } else {
            let values = given.as_array().cloned().unwrap_or_default();
            match values.first() {
                Some(first) if values.iter().all(|v| v == first) => serde_json::Value::Array(vec![first.clone(); links]),
                _ => {
                    return Err(ScenarioError::Invalid {
                        field: spec.path.into(),
                        value: given.to_string(),
                        allowed: "must hold the plant's default or one value for every joint, so that it can be carried to another number of links".into(),
                    })
                }
            }
        };
        if let Some(slot) = tree.pointer_mut(&pointer) {
            *slot = carried;
        }
    }
    tree["plant"]["model"] = target.name().into();
    Scenario::from_json(&tree.to_string())
}

/// `scenario` with every network's weights held at zero: the learning rates ρ, ρ̄
/// and Φ at 0 and the estimates' starts Θ̂(0) at 0, so that the laws run without
/// their network's term (the neuroadaptive laws' η is then k, SMC's Ŵ stays 0).
pub fn without_network(scenario: &Scenario) -> Scenario {
    let mut s = scenario.clone();
    (s.direct.rho, s.direct.theta0) = (0.0, 0.0);
    (s.indirect.rho_bar, s.indirect.theta0) = (0.0, 0.0);
    s.smc.phi = 0.0;
    s
}

/// The mean distance, in node widths b, from the states Z = [q, q̇] a run visits
/// (its output points; q̇ from central differences of q on that grid, one-sided at
/// its ends) to the network's nearest centre a_j [1, …, 1].
pub fn coverage(trace: &Trace, network: &RbfParams) -> f64 {
    let (n, points) = (trace.dofs(), trace.t.len());
    if points < 2 {
        return f64::NAN;
    }
    let rate = |i: usize, k: usize| {
        let (a, b) = (k.saturating_sub(1), (k + 1).min(points - 1));
        (trace.q[i][b] - trace.q[i][a]) / (trace.t[b] - trace.t[a])
    };
    let spacing = (network.center_max - network.center_min) / (network.ell - 1) as f64;
    let mut total = 0.0;
    let mut z = vec![0.0; 2 * n];
    for k in 0..points {
        for i in 0..n {
            z[i] = trace.q[i][k];
            z[n + i] = rate(i, k);
        }
        let nearest = (0..network.ell)
            .map(|j| {
                let a = network.center_min + j as f64 * spacing;
                z.iter().map(|x| (x - a) * (x - a)).sum::<f64>()
            })
            .fold(f64::INFINITY, f64::min);
        total += nearest.sqrt() / network.width;
    }
    total / points as f64
}

/// The exponent p of the least-squares fit y ≈ c xᵖ through `points` (x, y > 0),
/// or None with fewer than two distinct x.
pub fn fitted_exponent(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let m = logs.len() as f64;
    let (sx, sy) = logs.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    (logs.len() >= 2 && sxx > 0.0).then(|| sxy / sxx)
}

/// One run of a scale study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScaleLine {
    pub links: usize,
    pub scheme: Scheme,
    /// Whether the network learns (false: its weights held at zero).
    pub network: bool,
    pub status: Status,
    pub t_end: f64,
    pub steps: u64,
    pub rhs_evals: u64,
    /// The run's wall time in s, measured by the caller.
    pub seconds: f64,
    /// Dimension of the network's input Z = [q, q̇].
    pub input_dim: usize,
    /// [`coverage`] of the run's visited states.
    pub coverage: f64,
    pub iae: Vec<f64>,
    pub miac: Vec<f64>,
}

impl ScaleLine {
    /// The line of `run` on an arm of `links` links, which took `seconds`.
    pub fn of(run: &Run, links: usize, network: bool, seconds: f64, rbf: &RbfParams) -> Self {
        Self {
            links,
            scheme: run.scheme,
            network,
            status: run.status,
            t_end: run.t_end(),
            steps: run.stats.steps,
            rhs_evals: run.stats.rhs_evals,
            seconds,
            input_dim: 2 * links,
            coverage: coverage(&run.trace, rbf),
            iae: run.metrics.iae.clone(),
            miac: run.metrics.miac.clone(),
        }
    }

    /// The wall time per accepted step in µs.
    pub fn step_us(&self) -> f64 {
        1e6 * self.seconds / self.steps.max(1) as f64
    }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// The study as CSV, one line per run. The columns `seconds` and `step_us` are
/// measurements of this machine; every other column is the same on every run.
pub fn scale_csv(lines: &[ScaleLine]) -> String {
    let mut out = String::from(
        "links,scheme,network,status,t_end,steps,rhs_evals,seconds,step_us,input_dim,coverage,iae_mean,iae_max,miac_mean,miac_max\n",
    );
    for l in lines {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.4},{:.3},{},{},{},{},{},{}",
            l.links,
            l.scheme.name(),
            if l.network { "learns" } else { "zero" },
            l.status.name(),
            l.t_end,
            l.steps,
            l.rhs_evals,
            l.seconds,
            l.step_us(),
            l.input_dim,
            l.coverage,
            mean(&l.iae),
            max(&l.iae),
            mean(&l.miac),
            max(&l.miac),
        );
    }
    out
}

/// The study in words: per scheme and number of links, whether the law ran the
/// horizon (and when it stopped), its mean IAE with the network learning and with
/// its weights at zero, the states' distance from the centres, the cost per step,
/// and each scheme's fitted exponent of the cost per step against n.
pub fn summary(lines: &[ScaleLine]) -> String {
    let mut out = String::from(
        "| scheme | links | Z dim | status | IAE mean, learning | IAE mean, weights at 0 | distance to centres [widths] | µs per step |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let schemes: Vec<Scheme> = Scheme::ALL
        .into_iter()
        .filter(|s| lines.iter().any(|l| l.scheme == *s))
        .collect();
    let status = |l: &ScaleLine| match l.status.stop_time() {
        None => "ran".to_string(),
        Some(t) => format!("{} at {} s", l.status.name(), crate::text::sig3(t)),
    };
    let iae =
        |l: Option<&ScaleLine>| l.map_or("-".into(), |l| format!("{} ({})", num(mean(&l.iae)), status(l)));
    for &scheme in &schemes {
        for learning in lines.iter().filter(|l| l.scheme == scheme && l.network) {
            let zero = lines
                .iter()
                .find(|l| l.scheme == scheme && !l.network && l.links == learning.links);
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                scheme.name(),
                learning.links,
                learning.input_dim,
                status(learning),
                num(mean(&learning.iae)),
                iae(zero),
                num(learning.coverage),
                num(learning.step_us()),
            );
        }
    }
    out.push_str("\nCost per step against the number of links n, fitted as c nᵖ over the runs with the network learning:\n\n");
    for &scheme in &schemes {
        let points: Vec<(f64, f64)> = lines
            .iter()
            .filter(|l| l.scheme == scheme && l.network && l.steps > 0)
            .map(|l| (l.links as f64, l.step_us()))
            .collect();
        let p = fitted_exponent(&points).map_or("-".into(), |p| format!("{p:.2}"));
        let _ = writeln!(out, "- {}: p = {p}", scheme.name());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_power_law_fits_its_own_exponent() {
        let points: Vec<(f64, f64)> = (2..=8).map(|n| (n as f64, 3.0 * (n as f64).powf(1.7))).collect();
        assert!((fitted_exponent(&points).unwrap() - 1.7).abs() < 1e-12);
        assert_eq!(
            fitted_exponent(&[(2.0, 1.0), (2.0, 3.0)]),
            None,
            "one x alone fits nothing"
        );
        assert_eq!(fitted_exponent(&[(2.0, 1.0)]), None);
    }

    #[test]
    fn the_distance_to_the_centres_is_the_nearest_centres_in_widths() {
        // Centres a_j [1, 1, 1, 1] for a_j = −2 + 4j/19, width 2; an arm at rest
        // (q̇ = 0) holding q = [c, c] is at Z = [c, c, 0, 0].
        let network = RbfParams::default();
        let mut trace = Trace::with_capacity(3, 2);
        trace.t = vec![0.0, 0.5, 1.0];
        let at = |trace: &mut Trace, c: f64| {
            trace.q = vec![vec![c; 3], vec![c; 3]];
            coverage(trace, &network)
        };
        // Z = 0: the nearest centres are ±2/19 [1, 1, 1, 1], 4/19 away.
        assert!((at(&mut trace, 0.0) - 2.0 / 19.0).abs() < 1e-15);
        // Z = [2, 2, 0, 0]: the nearest centre is a = 18/19 (the line's nearest
        // point is a = 1), √(2 (20/19)² + 2 (18/19)²) away.
        let expected = (2.0 * (20.0f64 / 19.0).powi(2) + 2.0 * (18.0f64 / 19.0).powi(2)).sqrt() / 2.0;
        assert!((at(&mut trace, 2.0) - expected).abs() < 1e-14);
        // Motion counts: a joint moving at 1 rad/s moves Z off the line.
        trace.q = vec![vec![0.0, 0.5, 1.0], vec![0.0; 3]];
        assert!(coverage(&trace, &network) > 2.0 / 19.0);
    }

    #[test]
    fn a_scenario_is_carried_to_another_number_of_links_field_by_field() {
        let three = Scenario::from_json(r#"{"plant": {"model": "nlink_arm_3", "g": 9.0, "viscous": [0, 0, 0]}, "task": {"kappa_d": [0, 0, 0]}, "direct": {"k": 8}}"#).unwrap();
        let six = arm_of(&three, 6).unwrap();
        assert_eq!(six.plant.name(), "nlink_arm_6");
        assert_eq!(
            six.task.kappa_d,
            vec![0.0; 6],
            "one value for every joint, carried"
        );
        assert_eq!(
            six.task.q0,
            Scenario::default_for(six.plant.clone()).task.q0,
            "a default takes the new arm's"
        );
        assert_eq!((six.direct.k, six.dofs()), (8.0, 6));
        let PlantModel::NLinkArm(arm) = &six.plant else {
            unreachable!()
        };
        assert_eq!(
            (arm.g, arm.m.len(), arm.m[0]),
            (9.0, 6, nlink::MASS / 6.0),
            "the chain of the same mass, its g kept"
        );
        assert_eq!(arm.viscous, vec![0.0; 6], "a plant's own per-link field, carried");
        let uneven = Scenario::from_json(
            r#"{"plant": {"model": "nlink_arm_3"}, "task": {"kappa_c": [1.2, 1.3, 1.2]}}"#,
        )
        .unwrap();
        assert_eq!(arm_of(&uneven, 4).unwrap_err().field(), "task.kappa_c");
        assert_eq!(arm_of(&three, 9).unwrap_err().field(), "links");
        assert_eq!(
            arm_of(&Scenario::default(), 3).unwrap_err().field(),
            "plant.model"
        );
    }

    #[test]
    fn without_the_network_the_estimates_stay_at_zero() {
        let s = without_network(
            &Scenario::from_json(
                r#"{"plant": {"model": "nlink_arm_3"}, "task": {"kappa_d": [0, 0, 0]}, "sim": {"t_f": 0.5}}"#,
            )
            .unwrap(),
        );
        for scheme in [Scheme::Direct, Scheme::Indirect, Scheme::Smc] {
            let run = crate::simulate(&s, scheme).unwrap();
            assert!(run.trace.theta_hat.iter().all(|&v| v == 0.0), "{scheme}");
        }
    }
}
