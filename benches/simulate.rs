//! `npm run bench`, native half: for every preset and scheme, the preset's own
//! integrator timed (median of 5-21 runs after a warm-up) and its IAE and MIAC
//! set against a reference run (cached in .bench-cache/), then a work-precision
//! table. Writes .bench-cache/cases.json for the WASM half (scripts/bench-wasm.mjs).

use std::time::Instant;

use els_playground::scenario::Integrator;
use els_playground::sim::Metrics;
use els_playground::{simulate, Scenario, Scheme};
use serde_json::json;

const MIN_RUNS: usize = 5;
const MAX_RUNS: usize = 21;
const BUDGET_MS: f64 = 2000.0;
const CACHE: &str = ".bench-cache";

fn preset(name: &str) -> Scenario {
    let text = std::fs::read_to_string(format!("scenarios/{name}.json")).expect("preset file");
    Scenario::from_json(&text).expect("valid preset")
}

/// The reference: the sliding solution at 1e-4 s (ten times finer than the
/// presets' step) for the discontinuous law, ROS2 at tolerance 1e-8 for the smooth
/// ones, the tightest that every preset's run completes within the step budget
/// (within 1.2e-7 of 1e-9 where that completes too).
fn reference_scenario(s: &Scenario, scheme: Scheme) -> Scenario {
    let mut r = s.clone();
    if scheme.discontinuous() {
        r.sim.integrator = Integrator::Auto;
        r.sim.dt = 1e-4;
    } else {
        r.sim.integrator = Integrator::Ros2;
        r.sim.dt = 1e-3;
        r.sim.rtol = 1e-8;
        r.sim.atol = 1e-8;
    }
    r
}

fn key(m: &Metrics) -> [f64; 4] {
    [m.iae[0], m.iae[1], m.miac[0], m.miac[1]]
}

fn reference(name: &str, s: &Scenario, scheme: Scheme) -> [f64; 4] {
    let r = reference_scenario(s, scheme);
    let text = serde_json::to_string(&r).unwrap();
    let hash = text.bytes().fold(0xcbf29ce484222325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    });
    let path = format!("{CACHE}/reference-{name}-{scheme}-{hash:016x}.json");
    if let Ok(cached) = std::fs::read_to_string(&path) {
        if let Ok(v) = serde_json::from_str::<[f64; 4]>(&cached) {
            return v;
        }
    }
    let run = simulate(&r, scheme).expect("reference runs");
    let v = key(&run.metrics);
    if run.status == els_playground::Status::Ok {
        std::fs::write(&path, serde_json::to_string(&v).unwrap()).expect("write cache");
    } else {
        println!(
            "note: the reference of {name} / {scheme} stopped early ({}); not cached",
            run.status.describe(run.dofs)
        );
    }
    v
}

/// Median wall time after a warm-up: at least `MIN_RUNS` runs, more for short cases
/// (up to `MAX_RUNS` within about `BUDGET_MS`), since this machine's timings are noisy.
fn median_ms(s: &Scenario, scheme: Scheme) -> (f64, els_playground::Run) {
    let mut run = simulate(s, scheme).unwrap(); // warm-up
    let mut times = Vec::new();
    while times.len() < MIN_RUNS || (times.len() < MAX_RUNS && times.iter().sum::<f64>() < BUDGET_MS) {
        let start = Instant::now();
        run = simulate(s, scheme).unwrap();
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], run)
}

/// Largest relative error of the IAE pair and of the MIAC pair.
fn errors(a: [f64; 4], b: [f64; 4]) -> (f64, f64) {
    let rel = |k: usize| ((a[k] - b[k]) / b[k]).abs();
    (rel(0).max(rel(1)), rel(2).max(rel(3)))
}

fn main() {
    std::fs::create_dir_all(CACHE).unwrap();
    let mut cases = Vec::new();
    println!(
        "preset         scheme    integrator        steps      rhs evals   native ms   IAE err    MIAC err"
    );
    for name in ["kappa-c", "gentle-start", "paper-printed"] {
        let s = preset(name);
        for scheme in Scheme::ALL {
            let (ms, run) = median_ms(&s, scheme);
            let refv = reference(name, &s, scheme);
            let (iae_err, miac_err) = errors(key(&run.metrics), refv);
            let err = iae_err.max(miac_err);
            let integrator = format!("{:?} {}", run.stats.integrator, run.stats.dt).to_lowercase();
            let stopped = run.status != els_playground::Status::Ok;
            let (errs, note) = if stopped {
                (
                    "      n/a        n/a".to_string(),
                    "  (stopped early at a chaotic time: no reference)",
                )
            } else {
                let note = if scheme.discontinuous() && run.stats.integrator != Integrator::Sliding {
                    "  (an explicit method's MIAC of a discontinuous law depends on dt)"
                } else {
                    ""
                };
                (
                    format!("{:>7.4} %  {:>7.4} %", 100.0 * iae_err, 100.0 * miac_err),
                    note,
                )
            };
            println!(
                "{name:<14} {:<9} {integrator:<15} {:>8} {:>12} {ms:>11.2}   {errs}{note}",
                scheme.name(),
                run.stats.steps,
                run.stats.rhs_evals,
            );
            cases.push(json!({
                "preset": name, "scheme": scheme.name(), "scenario": s, "native_ms": ms,
                "steps": run.stats.steps, "rhs_evals": run.stats.rhs_evals,
                "integrator": integrator, "reference": refv, "error": err,
            }));
        }
    }
    // Sampled-data control at 1 kHz: the controller held over each 1-ms sample, the
    // plant in RK4 steps of 1 ms between samples.
    println!("\ndigital, kappa-c at 1 kHz (T_s = 1 ms, plant RK4 at 1 ms)");
    let mut digital = preset("kappa-c");
    digital.digital.ts = 1e-3;
    for scheme in Scheme::ALL {
        let (ms, run) = median_ms(&digital, scheme);
        println!(
            "kappa-c-1khz   {:<9} {:>8} steps  native {ms:>8.2} ms  {}",
            scheme.name(),
            run.stats.steps,
            run.status.describe(run.dofs)
        );
        cases.push(json!({
            "preset": "kappa-c-1khz", "scheme": scheme.name(), "scenario": digital, "native_ms": ms,
            "steps": run.stats.steps, "rhs_evals": run.stats.rhs_evals,
            "integrator": format!("digital 1 kHz, rk4 {}", run.stats.dt), "reference": null, "error": null,
        }));
    }
    // A digital run converges as the plant's step shrinks at a fixed sampling period.
    println!(
        "\ndigital work-precision: kappa-c at 1 kHz, the plant's RK4 step refined (IAE e1 against dt = 1e-5)"
    );
    for scheme in [Scheme::Smc] {
        let at = |dt: f64| {
            let mut s = digital.clone();
            s.sim.dt = dt;
            s
        };
        let fine = els_playground::simulate(&at(1e-5), scheme).unwrap();
        for dt in [1e-3, 5e-4, 2.5e-4, 1e-4] {
            let (ms, run) = median_ms(&at(dt), scheme);
            let err = (0..2)
                .map(|i| (run.metrics.iae[i] / fine.metrics.iae[i] - 1.0).abs())
                .fold(0.0, f64::max);
            println!(
                "kappa-c-1khz   {:<9} rk4 dt={dt:e}   {:>8} steps  native {ms:>8.2} ms  IAE err {:.4} %",
                scheme.name(),
                run.stats.steps,
                100.0 * err
            );
        }
    }
    std::fs::write(
        format!("{CACHE}/cases.json"),
        serde_json::to_string(&cases).unwrap(),
    )
    .unwrap();
    if std::env::args().any(|a| a == "--table-only") {
        return;
    }

    println!("\nwork-precision (IAE err, MIAC err: the larger relative error of the two joints' values)");
    println!("preset         scheme    method                 rhs evals   native ms     IAE err    MIAC err");
    let mut rows: Vec<(&str, Scheme, String, Scenario)> = Vec::new();
    let with = |name: &str, integrator: Integrator, dt: f64, tol: f64| {
        let mut s = preset(name);
        s.sim.integrator = integrator;
        s.sim.dt = dt;
        s.sim.rtol = tol;
        s.sim.atol = tol;
        s
    };
    for dt in [2e-4, 1e-4, 5e-5] {
        rows.push((
            "kappa-c",
            Scheme::Direct,
            format!("rk4 dt={dt:e}"),
            with("kappa-c", Integrator::Rk4, dt, 1e-3),
        ));
    }
    for tol in [1e-3, 1e-4, 3e-5, 1e-5, 1e-6] {
        rows.push((
            "kappa-c",
            Scheme::Direct,
            format!("ros2 tol={tol:e}"),
            with("kappa-c", Integrator::Ros2, 1e-3, tol),
        ));
    }
    // The discontinuous law: its sliding solution, then RK4 and forward Euler, which
    // approach it only as their steps shrink.
    for name in ["kappa-c", "gentle-start"] {
        for dt in [1e-3, 5e-4, 2.5e-4] {
            rows.push((
                name,
                Scheme::Smc,
                format!("sliding dt={dt:e}"),
                with(name, Integrator::Auto, dt, 1e-3),
            ));
        }
        for dt in [2e-4, 1e-4, 5e-5] {
            rows.push((
                name,
                Scheme::Smc,
                format!("rk4 dt={dt:e}"),
                with(name, Integrator::Rk4, dt, 1e-3),
            ));
        }
        for dt in [1e-4, 5e-5, 2.5e-5, 1e-5] {
            rows.push((
                name,
                Scheme::Smc,
                format!("euler dt={dt:e}"),
                with(name, Integrator::Euler, dt, 1e-3),
            ));
        }
        rows.push((
            name,
            Scheme::Smc,
            "ros2 tol=1e-3".into(),
            with(name, Integrator::Ros2, 1e-3, 1e-3),
        ));
    }
    for (name, scheme, label, s) in rows {
        let refv = reference(name, &preset(name), scheme);
        let (ms, run) = median_ms(&s, scheme);
        let (iae_err, miac_err) = errors(key(&run.metrics), refv);
        let status = if run.status == els_playground::Status::Ok {
            String::new()
        } else {
            format!("  {}", run.status.describe(run.dofs))
        };
        println!(
            "{name:<14} {:<9} {label:<20} {:>11} {ms:>11.2}   {:>8.4} %  {:>8.4} %{status}",
            scheme.name(),
            run.stats.rhs_evals,
            100.0 * iae_err,
            100.0 * miac_err
        );
    }
}
