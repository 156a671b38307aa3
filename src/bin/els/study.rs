//! `els convergence` and `els initial`: tables for checking the numerics, how the
//! metrics converge as the step or tolerance shrinks, and every term of each law
//! at its first evaluation.

use els_playground::sim::Trace;
use els_playground::{Run, Scenario, Scheme, Status};

use crate::cli::{parse_schemes, ConvergenceArgs, InitialArgs, DEFAULT_STEPS};
use crate::files::say;
use crate::run::run_all;

/// `els convergence`: the table over the given steps or tolerances.
pub fn convergence(args: &ConvergenceArgs) -> Result<(), String> {
    let scenario = args.setup.scenario()?;
    let schemes = parse_schemes(&args.schemes)?;
    let settings: Vec<Setting> = if !args.tols.is_empty() {
        args.tols.iter().copied().map(Setting::Tol).collect()
    } else if args.steps.is_empty() {
        DEFAULT_STEPS.map(Setting::Step).to_vec()
    } else {
        args.steps.iter().copied().map(Setting::Step).collect()
    };
    say(&convergence_table(&scenario, &schemes, &settings)?)
}

/// `els initial`: the table of every term at t = 0.
pub fn initial(args: &InitialArgs) -> Result<(), String> {
    let scenario = args.setup.scenario()?;
    say(&initial_table(&scenario, &parse_schemes(&args.schemes)?)?)
}

/// One setting a convergence table compares: a step or a tolerance.
#[derive(Clone, Copy)]
enum Setting {
    Step(f64),
    Tol(f64),
}

impl Setting {
    fn apply(self, s: &mut Scenario) {
        match self {
            Setting::Step(dt) => s.sim.dt = dt,
            Setting::Tol(tol) => {
                s.sim.rtol = tol;
                s.sim.atol = tol;
            }
        }
    }

    fn label(self) -> String {
        match self {
            Setting::Step(dt) => format!("dt {dt:e}"),
            Setting::Tol(tol) => format!("tol {tol:e}"),
        }
    }
}

/// The numbers a convergence table follows: IAE, then MIAC, of every degree of
/// freedom.
fn followed(run: &Run) -> Vec<f64> {
    let m = &run.metrics;
    m.iae.iter().chain(&m.miac).copied().collect()
}

/// How a run ended, with the time and joint where it stopped.
fn ending(status: Status) -> String {
    match status {
        Status::Barrier { t, joint } => format!("barrier t={t:.4} joint {joint}"),
        other => match other.stop_time() {
            Some(t) => format!("{} t={t:.4}", other.name()),
            None => other.name().to_string(),
        },
    }
}

/// One line per scheme and setting: status, IAE and MIAC of every degree of
/// freedom, and the largest relative change of those against the next finer setting.
fn convergence_table(
    scenario: &Scenario,
    schemes: &[Scheme],
    settings: &[Setting],
) -> Result<String, String> {
    let mut rows = Vec::new();
    for &setting in settings {
        let mut s = scenario.clone();
        setting.apply(&mut s);
        s.validate().map_err(|e| format!("{}: {e}", setting.label()))?;
        rows.push(run_all(&s, schemes)?);
    }
    let dof = scenario.task.q0.len();
    let mut out = format!("{:<9} {:>10} {:<26}", "scheme", "setting", "status");
    for name in ["IAE", "MIAC"] {
        for i in 1..=dof {
            out.push_str(&format!(" {:>11}", format!("{name}{i}")));
        }
    }
    out.push_str(&format!(" {:>12}\n", "max Δ finer"));
    for (k, scheme) in schemes.iter().enumerate() {
        for (r, runs) in rows.iter().enumerate() {
            let values = followed(&runs[k]);
            let change = rows.get(r + 1).map(|finer| {
                values
                    .iter()
                    .zip(followed(&finer[k]))
                    .map(|(a, b)| ((a - b) / b).abs())
                    .fold(0.0, f64::max)
            });
            out.push_str(&format!(
                "{:<9} {:>10} {:<26}",
                scheme.name(),
                settings[r].label(),
                ending(runs[k].status)
            ));
            for v in &values {
                out.push_str(&format!(" {v:>11.5}"));
            }
            out.push_str(&format!(
                " {:>12}\n",
                change.map_or("-".to_string(), |c| format!("{:.3} %", 100.0 * c))
            ));
        }
    }
    Ok(out)
}

/// The rows of the initial table, one per term.
const TERMS: [&str; 13] = [
    "e1 = q - q_d [rad]",
    "e2 = q̇ - q̇_d [rad/s]",
    "(χ - e2)/e1: ψ, δ or λ|e1|^(γ-1)",
    "χ (S for SMC)",
    "χᵀχ",
    "τ_c [N·m]",
    "τ applied [N·m]",
    "ς",
    "η = k + Θ̂ς²",
    "ζ",
    "N(ζ)",
    "dζ/dt = χᵀχ η [1/s]",
    "dΘ̂/dt = ρ χᵀχ ς² - σΘ̂ [1/s]",
];

/// Every term of each scheme's law at t = 0: one column per scheme.
fn initial_table(scenario: &Scenario, schemes: &[Scheme]) -> Result<String, String> {
    let mut columns = Vec::new();
    for &scheme in schemes {
        let (trace, dx) =
            els_playground::sim::initial_evaluation(scenario, scheme).map_err(|e| e.to_string())?;
        columns.push((scheme, initial_terms(&trace, &dx)));
    }
    let width = TERMS.iter().map(|l| shown_width(l)).max().unwrap_or(0);
    let widths: Vec<usize> = columns
        .iter()
        .map(|(_, cells)| cells.iter().map(|c| shown_width(c)).max().unwrap_or(0).max(8))
        .collect();
    let mut out = pad("t = 0", width);
    for ((scheme, _), w) in columns.iter().zip(&widths) {
        out.push_str(&format!(" | {}", pad(scheme.name(), *w)));
    }
    out.push('\n');
    for (row, label) in TERMS.iter().enumerate() {
        out.push_str(&pad(label, width));
        for ((_, cells), w) in columns.iter().zip(&widths) {
            out.push_str(&format!(" | {}", pad(&cells[row], *w)));
        }
        out.push('\n');
    }
    Ok(out)
}

/// One scheme's column of the initial table, a cell per row of [`TERMS`], from
/// its first trace point and its state's derivative `dx` there.
fn initial_terms(trace: &Trace, dx: &[f64]) -> Vec<String> {
    let list = |v: &[f64]| v.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(", ");
    let at_start = |columns: &[Vec<f64>]| columns.iter().map(|c| c[0]).collect::<Vec<f64>>();
    let (e1, e2, chi) = (at_start(&trace.e1), at_start(&trace.e2), at_start(&trace.chi));
    // (χ - e2)/e1 per DOF: ψ(e1) for the constrained laws, δ without, λ|e1|^(γ-1) for SMC.
    let gain: Vec<f64> = (0..e1.len())
        .map(|i| {
            if e1[i] == 0.0 {
                f64::NAN
            } else {
                (chi[i] - e2[i]) / e1[i]
            }
        })
        .collect();
    let chi2: f64 = chi.iter().map(|c| c * c).sum();
    let own = 2 * trace.dofs();
    let mut cells = vec![
        list(&e1),
        list(&e2),
        list(&gain),
        list(&chi),
        format!("{:.4}", chi2),
        list(&at_start(&trace.tau_c)),
        list(&at_start(&trace.tau)),
    ];
    match trace.zeta.first() {
        Some(zeta) => cells.extend([
            format!("{:.4}", trace.varsigma[0]),
            format!("{:.4}", trace.eta[0]),
            format!("{zeta:.4}"),
            format!("{:.4}", trace.n_zeta[0]),
            format!("{:.4}", dx[own]),
            format!("{:.4}", dx[own + 1]),
        ]),
        None => {
            let weights = dx[own..].iter().map(|w| w * w).sum::<f64>().sqrt();
            cells.extend(["-", "-", "-", "-", "-"].map(String::from));
            cells.push(format!("‖dŴ/dt‖ {weights:.4}"));
        }
    }
    cells
}

/// Columns a text takes in a terminal: combining marks (the dot of q̇, the hat of
/// Θ̂) take none.
fn shown_width(text: &str) -> usize {
    text.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

/// `text` followed by spaces to fill `width` shown columns.
fn pad(text: &str, width: usize) -> String {
    format!("{text}{}", " ".repeat(width.saturating_sub(shown_width(text))))
}
