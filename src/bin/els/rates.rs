//! `els rates`: each scheme as a sampled-data controller over the 1-2-5 series of
//! sampling rates beside continuous time, on every core, written as rates.csv, a
//! summary and rates.svg.

use std::time::Instant;

use els_playground::rates::{member, rates_csv, summary, RateLine};
use els_playground::{plot, simulate, Scenario, Scheme};
use rayon::prelude::*;

use crate::cli::{parse_schemes, RatesArgs};
use crate::files::{create, say, write};

/// `els rates`: the study over the rates from `--from` to `--to`.
pub fn rates(args: &RatesArgs) -> Result<(), String> {
    let (from, to) = (args.from, args.to);
    if !(from.is_finite() && to.is_finite() && 0.0 < from && from <= to) {
        return Err(format!("--from {from} --to {to}: need 0 < from ≤ to, in Hz"));
    }
    let scenario = args.setup.scenario()?;
    let schemes = parse_schemes(&args.schemes)?;
    let rates = els_playground::rates::rates(&scenario, from, to);
    if rates.is_empty() {
        return Err(format!(
            "--from {from} --to {to}: no rate of the 1-2-5 series in that range gives a sampling period that is a whole multiple of sim.dt = {} s or divides it",
            scenario.sim.dt
        ));
    }
    let out = &args.out;
    create(out)?;
    let start = Instant::now();
    let lines = rate_study(&scenario, &schemes, &rates)?;
    write(&out.join("rates.csv"), &rates_csv(&lines))?;
    let text = summary(&lines);
    write(&out.join("summary.txt"), &text)?;
    let effort = scenario.plant.dof_names()[0].effort;
    write(
        &out.join("rates.svg"),
        &plot::rates_svg(&lines, effort, &plot::Theme::LIGHT)?,
    )?;
    say(&text)?;
    say(&format!(
        "simulated {} runs ({} rates, {} to {} Hz) in {:.1} s wall time on {} threads; wrote {}\n",
        lines.len(),
        rates.len(),
        rates[0],
        rates[rates.len() - 1],
        start.elapsed().as_secs_f64(),
        rayon::current_num_threads(),
        out.display()
    ))
}

/// Every scheme in continuous time (rate 0) and at each of `rates`, on every core;
/// lines come back scheme by scheme, continuous time first, then the rates in order.
fn rate_study(scenario: &Scenario, schemes: &[Scheme], rates: &[f64]) -> Result<Vec<RateLine>, String> {
    let jobs: Vec<(Scheme, f64)> = schemes
        .iter()
        .flat_map(|&k| {
            std::iter::once(0.0)
                .chain(rates.iter().copied())
                .map(move |r| (k, r))
        })
        .collect();
    jobs.par_iter()
        .map(|&(scheme, rate)| {
            let run = if rate > 0.0 {
                simulate(&member(scenario, rate), scheme)
            } else {
                let mut continuous = scenario.clone();
                continuous.digital = Default::default();
                simulate(&continuous, scheme)
            };
            Ok(RateLine::of(&run.map_err(|e| e.to_string())?, rate))
        })
        .collect()
}
