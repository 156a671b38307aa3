//! The "what to look for" lines under the charts, from real runs: each claim
//! against the trace or metrics it comes from, for both plants, over the whole run
//! and a time window, with stopped runs named with when and why they stopped.
#![cfg(not(target_arch = "wasm32"))]

use els_playground::report::{look_for, RunEnd};
use els_playground::sim::{Curves, Signal};
use els_playground::text::brief;
use els_playground::{simulate, Run, Scenario, Scheme};

fn preset(name: &str, t_f: f64) -> Scenario {
    let path = format!("{}/scenarios/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let mut s = Scenario::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    s.sim.t_f = t_f;
    s
}

fn runs(s: &Scenario, schemes: &[Scheme]) -> Vec<Run> {
    schemes.iter().map(|&k| simulate(s, k).unwrap()).collect()
}

fn line(signal: Signal, s: &Scenario, runs: &[Run], window: (f64, f64)) -> String {
    let ends: Vec<_> = runs.iter().map(|r| (r.scheme, RunEnd::of(r))).collect();
    look_for(signal, s, &Curves::of(runs), &ends, window)
}

/// max |v| of `v` over the samples at `from` and later.
fn tail_max(run: &Run, v: &[f64], from: f64) -> f64 {
    run.trace
        .t
        .iter()
        .zip(v)
        .filter(|(t, _)| **t >= from)
        .map(|(_, v)| v.abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_error_line_gives_the_bound_each_peak_and_the_error_left_at_the_end() {
    let s = preset("kappa-c", 4.0);
    let r = runs(&s, &[Scheme::Direct, Scheme::Smc]);
    let text = line(Signal::Error(0), &s, &r, (0.0, 4.0));
    assert!(
        text.starts_with("Bound κ = 1.22 rad. Largest |e1,1|: Direct (30) 0.2 rad and SMC [20] 0.2 rad (all inside, at least 1.02 rad below κ). In the last quarter of the window (from 3 s) |e1,1| stays below "),
        "{text}"
    );
    for (run, label) in r.iter().zip(["Direct (30)", "SMC [20]"]) {
        let end = brief(tail_max(run, &run.trace.e1[0], 3.0));
        assert!(
            text.contains(&format!("{end} rad for {label}")),
            "{label}'s {end} rad in: {text}"
        );
    }
    // Over another window, its own numbers.
    let early = line(Signal::Error(0), &s, &r, (0.0, 1.0));
    assert!(early.contains("(from 0.75 s)"), "{early}");
    assert_ne!(early, text);
    let end = brief(tail_max(&r[0], &r[0].trace.e1[0], 0.75).max(0.0));
    assert!(early.contains(&end), "{end} in {early}");
}

#[test]
fn the_torque_line_names_the_limit_and_the_chattering_from_the_integrators_steps() {
    // Under `auto` SMC is its sliding solution: its torque does not chatter, and
    // the line says where the chattering is to be seen.
    let s = preset("kappa-c", 4.0);
    let r = runs(&s, &[Scheme::Direct, Scheme::Smc]);
    let text = line(Signal::Torque(0), &s, &r, (0.0, 4.0));
    assert!(text.starts_with("Limits ±τ_m = ±25 N·m: "), "{text}");
    assert!(text.contains("No chattering"), "{text}");
    let sliding = "SMC [20] is drawn as its sliding solution, the exact motion of the continuous-time law, whose torque does not chatter; the chattering the paper reports is a sampled controller's: set the sampling period T_s to 1 ms to see it.";
    assert!(text.ends_with(sliding), "{text}");
    // Direct alone: no chattering, the largest change it has, and nothing of SMC.
    let direct = line(Signal::Torque(0), &s, &r[..1], (0.0, 4.0));
    assert!(
        direct.ends_with(&format!(
            "No chattering: over the runs the torque changes by at most {} N·m/s on average.",
            brief(r[0].metrics.chattering[0])
        )),
        "{direct}"
    );
    // Explicit Euler at 25 µs chatters at its own step, faster than the samples show.
    let mut euler = s.clone();
    euler.sim.integrator = els_playground::scenario::Integrator::Euler;
    euler.sim.dt = 2.5e-5;
    let e = runs(&euler, &[Scheme::Direct, Scheme::Smc]);
    let text = line(Signal::Torque(0), &euler, &e, (0.0, 4.0));
    let smc = brief(e[1].metrics.chattering[0]);
    assert!(
        text.contains(&format!(
            "SMC [20]'s τ1 chatters: over its run it changes by {smc} N·m/s on average"
        )),
        "{text}"
    );
    assert!(
        text.contains("switching at the integrator's step of 2.5e-5 s"),
        "{text}"
    );
    assert!(!text.contains("Direct (30)'s τ1 chatters"), "{text}");
    assert!(!text.contains("sliding solution"), "{text}");
}

#[test]
fn stopped_runs_are_named_with_when_and_why_and_only_once_the_window_reaches_the_stop() {
    let s = preset("paper-printed", 1.0);
    let r = runs(&s, &[Scheme::Direct, Scheme::Smc]);
    let stop = r[0].status.stop_time().unwrap();
    let said = format!("Direct (30) {}.", r[0].status.plain(r[0].dofs, r[0].t_end()));
    assert!(said.starts_with("Direct (30) stopped at 0.1"), "{said}");
    for signal in [
        Signal::Tracking(0),
        Signal::Error(1),
        Signal::Torque(0),
        Signal::Zeta,
    ] {
        let text = line(signal, &s, &r, (0.0, 1.0));
        assert!(text.ends_with(&said), "{}: {text}", signal.name());
    }
    // The error left at the end is the running scheme's only.
    let text = line(Signal::Error(0), &s, &r, (0.0, 1.0));
    assert!(text.contains("SMC [20]'s |e1,1| stays below"), "{text}");
    let before = line(Signal::Error(0), &s, &r, (0.0, stop / 2.0));
    assert!(!before.contains("stopped"), "{before}");
}

#[test]
fn the_tracking_line_gives_the_output_bound_and_the_gap_to_the_reference_on_the_vessel() {
    let s = preset("vessel-figure-eight", 4.0);
    let r = runs(&s, &[Scheme::Direct, Scheme::Indirect]);
    let text = line(Signal::Tracking(2), &s, &r, (0.0, 4.0));
    let closest = r
        .iter()
        .map(|run| s.task.kappa_c[2] - run.metrics.max_abs_q[2])
        .fold(f64::INFINITY, f64::min);
    assert!(
        text.starts_with("Every curve stays inside ±κ_c = ±3 rad; "),
        "{text}"
    );
    assert!(
        text.contains(&format!("{} rad from it", brief(closest))),
        "{text}"
    );
    assert!(text.contains("the gap to ψ_d stays below"), "{text}");
    let force = line(Signal::Torque(0), &s, &r, (0.0, 4.0));
    assert!(force.starts_with("Limits ±τ_m = ±5 N: "), "{force}");
}

#[test]
fn the_adaptive_lines_follow_the_estimates_and_say_when_no_scheme_has_them() {
    let s = preset("kappa-c", 4.0);
    let r = runs(&s, &[Scheme::Direct, Scheme::Indirect, Scheme::Smc]);
    let text = line(Signal::Estimate, &s, &r, (0.0, 4.0));
    let last = |run: &Run| brief(*run.trace.theta_hat.last().unwrap());
    assert!(
        text.starts_with(&format!(
            "Over the window Direct (30)'s Θ̂ from 0 to {}",
            last(&r[0])
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("Indirect (41)'s θ̂ from 0 to {}", last(&r[1]))),
        "{text}"
    );
    assert!(!text.contains("SMC"), "{text}");
    let n = line(Signal::NZeta, &s, &r, (0.0, 4.0));
    assert!(
        n.starts_with("N(ζ) = ζ² cos ζ scales the torque and sets its sign: "),
        "{n}"
    );
    let smc_only = line(Signal::Zeta, &s, &r[2..], (0.0, 4.0));
    assert!(smc_only.starts_with("Only the neuroadaptive laws"), "{smc_only}");
    assert_eq!(line(Signal::Zeta, &s, &[], (0.0, 4.0)), "");
}

#[test]
fn the_torque_chart_offers_the_sampled_view_while_smc_is_its_sliding_solution_and_the_way_back() {
    use els_playground::report::{sampled_view, SAMPLED_FIELD, SAMPLED_RATE};
    use els_playground::scenario::Integrator;
    let mut s = preset("kappa-c", 4.0);
    let drawn = [Scheme::Direct, Scheme::Smc];
    let sample = sampled_view(Signal::Torque(0), &s, &drawn).expect("offered in continuous time");
    assert_eq!(sample.label, "Sample the controllers at 1 kHz");
    assert_eq!((sample.path, sample.value), ("digital.ts", 1e-3));
    assert_eq!(sample.value, 1.0 / SAMPLED_RATE);
    assert!(sample.about.contains("T_s to 0.001 s"), "{}", sample.about);
    // The path is a field of both plants' scenarios, so the page can set it.
    assert!(s.fields().any(|f| f.path == SAMPLED_FIELD));
    let vessel = preset("vessel-figure-eight", 1.0);
    assert!(vessel.fields().any(|f| f.path == SAMPLED_FIELD));
    assert!(sampled_view(Signal::Torque(2), &vessel, &[Scheme::Smc]).is_some());
    // On every torque chart, on no other, and only with SMC drawn.
    assert_eq!(sampled_view(Signal::Torque(1), &s, &drawn), Some(sample.clone()));
    assert_eq!(sampled_view(Signal::Error(0), &s, &drawn), None);
    assert_eq!(sampled_view(Signal::Torque(0), &s, &[Scheme::Direct]), None);
    // Once sampled, the way back; the line no longer calls SMC its sliding solution.
    s.digital.ts = sample.value;
    let back = sampled_view(Signal::Torque(0), &s, &drawn).expect("the way back");
    assert_eq!(back.label, "Back to continuous time");
    assert_eq!((back.path, back.value), ("digital.ts", 0.0));
    // A fixed-step method draws SMC as that method's solution: nothing to offer.
    for integrator in [Integrator::Euler, Integrator::Rk4, Integrator::Ros2] {
        s.sim.integrator = integrator;
        assert_eq!(
            sampled_view(Signal::Torque(0), &s, &drawn),
            None,
            "{integrator:?}"
        );
        s.digital.ts = 0.0;
        assert_eq!(
            sampled_view(Signal::Torque(0), &s, &drawn),
            None,
            "{integrator:?}"
        );
        s.digital.ts = sample.value;
    }
}
