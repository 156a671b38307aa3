//! `els run` and `els figures`: the schemes of one scenario side by side, written
//! as traces, metrics and the Table-1 comparison, or drawn as the paper's figures.

use std::time::Instant;

use els_playground::{plot, report, simulate, Run, Scenario, Scheme};

use crate::cli::{parse_schemes, FiguresArgs, RunArgs};
use crate::files::{create, say, write};

/// Runs the schemes on their own threads; results come back in the order asked.
pub fn run_all(scenario: &Scenario, schemes: &[Scheme]) -> Result<Vec<Run>, String> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = schemes
            .iter()
            .map(|&s| scope.spawn(move || simulate(scenario, s)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .map_err(|_| "a simulation thread panicked".to_string())?
                    .map_err(|e| e.to_string())
            })
            .collect()
    })
}

/// `els run`: <scheme>.csv per scheme, metrics.json, and the comparison table on stdout.
pub fn run(args: &RunArgs) -> Result<(), String> {
    let scenario = args.setup.scenario()?;
    let schemes = parse_schemes(&args.schemes)?;
    let out = &args.out;
    create(out)?;
    let start = Instant::now();
    let runs = run_all(&scenario, &schemes)?;
    let wall = start.elapsed();
    for run in &runs {
        write(
            &out.join(format!("{}.csv", run.scheme.name())),
            &run.trace.to_csv(),
        )?;
    }
    write(&out.join("metrics.json"), &report::metrics_json(&runs))?;
    if !scenario.title.is_empty() {
        say(&format!("{}\n", scenario.title))?;
    }
    say(&report::comparison_table(&runs))?;
    say(&format!(
        "simulated {} scheme(s) in {:.3} s wall time; wrote {}\n",
        runs.len(),
        wall.as_secs_f64(),
        out.display()
    ))
}

/// `els figures`: every scheme, drawn as each of the paper's figures.
pub fn figures(args: &FiguresArgs) -> Result<(), String> {
    let scenario = args.setup.scenario()?;
    create(&args.out)?;
    let runs = run_all(&scenario, &Scheme::ALL)?;
    for figure in plot::Figure::ALL {
        let path = args.out.join(format!("{}.svg", figure.file_stem()));
        write(&path, &plot::figure_svg(figure, &scenario, &runs)?)?;
        say(&format!("wrote {}\n", path.display()))?;
    }
    Ok(())
}
