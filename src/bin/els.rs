//! `els`: the native command line of the playground. Runs the schemes of a
//! scenario, writes traces and metrics, prints the Table-1 comparison and draws the
//! paper's figures.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand};
use els_playground::{plot, report, simulate, Run, Scenario, Scheme};

#[derive(Parser)]
#[command(
    name = "els",
    version,
    about = "Neuroadaptive control of a two-link arm: the paper's five schemes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run schemes and write <scheme>.csv, metrics.json and the comparison table.
    Run {
        #[command(flatten)]
        setup: Setup,
        /// Scheme to run (repeatable): direct, indirect, smc, damwooc, iamwooc [default: all].
        #[arg(long = "scheme", value_name = "NAME")]
        schemes: Vec<String>,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Run all five schemes and draw the paper's Figures 1-6 as SVG.
    Figures {
        #[command(flatten)]
        setup: Setup,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Run schemes at several step sizes and print how IAE and MIAC converge.
    Convergence {
        #[command(flatten)]
        setup: Setup,
        /// Scheme to run (repeatable) [default: all].
        #[arg(long = "scheme", value_name = "NAME")]
        schemes: Vec<String>,
        /// Step sizes to compare (repeatable), coarsest first [default: 1e-3 1e-4 1e-5].
        #[arg(long = "step", value_name = "S")]
        steps: Vec<f64>,
    },
    /// Print the full default scenario as JSON (the shape a config file takes).
    Scenario,
}

/// The scenario and the overrides every command that simulates accepts.
#[derive(Args)]
struct Setup {
    /// Scenario JSON; omitted fields keep the paper's values [default: paper-printed].
    #[arg(long, value_name = "FILE.json")]
    config: Option<PathBuf>,
    /// Horizon t_f in s.
    #[arg(long, value_name = "S")]
    tf: Option<f64>,
    /// Integrator step dt in s.
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    /// Integrator: rk4, euler, ros2 or auto (ROS2 for the smooth laws, Euler at dt/40 for SMC).
    #[arg(long, value_name = "NAME")]
    integrator: Option<String>,
    /// Tolerance of an adaptive integrator (sets rtol and atol).
    #[arg(long, value_name = "TOL")]
    tol: Option<f64>,
    /// Output grid step in s, a multiple of dt.
    #[arg(long, value_name = "S")]
    out_dt: Option<f64>,
    /// Seed of the noise generator.
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// Switch the filtered noise off (v = 0); τ_det stays.
    #[arg(long)]
    no_noise: bool,
}

impl Setup {
    fn scenario(&self) -> Result<Scenario, String> {
        let mut s = match &self.config {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
                Scenario::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))?
            }
            None => Scenario::default(),
        };
        if let Some(tf) = self.tf {
            s.sim.t_f = tf;
        }
        if let Some(dt) = self.dt {
            s.sim.dt = dt;
        }
        if let Some(name) = &self.integrator {
            s.sim.integrator = serde_json::from_value(serde_json::Value::String(name.clone()))
                .map_err(|_| format!("--integrator {name}: choose rk4, euler, ros2 or auto"))?;
        }
        if let Some(tol) = self.tol {
            s.sim.rtol = tol;
            s.sim.atol = tol;
        }
        if let Some(out_dt) = self.out_dt {
            s.sim.out_dt = out_dt;
        }
        if let Some(seed) = self.seed {
            s.disturbance.seed = seed;
        }
        if self.no_noise {
            s.disturbance.v = [0.0, 0.0];
        }
        s.validate().map_err(|e| e.to_string())?;
        Ok(s)
    }
}

/// Runs the schemes on their own threads; results come back in the order asked.
fn run_all(scenario: &Scenario, schemes: &[Scheme]) -> Result<Vec<Run>, String> {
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

fn parse_schemes(names: &[String]) -> Result<Vec<Scheme>, String> {
    if names.is_empty() {
        return Ok(Scheme::ALL.to_vec());
    }
    names
        .iter()
        .map(|n| {
            Scheme::from_name(n).ok_or_else(|| {
                format!("--scheme {n}: unknown scheme; choose from direct, indirect, smc, damwooc, iamwooc")
            })
        })
        .collect()
}

/// One line per scheme and step: status, IAE and MIAC of both joints, and the
/// largest relative change of those four against the next finer step.
fn convergence_table(scenario: &Scenario, schemes: &[Scheme], steps: &[f64]) -> Result<String, String> {
    let mut rows = Vec::new();
    for &dt in steps {
        let mut s = scenario.clone();
        s.sim.dt = dt;
        s.validate().map_err(|e| format!("--step {dt}: {e}"))?;
        rows.push(run_all(&s, schemes)?);
    }
    let mut out = format!(
        "{:<9} {:>8} {:<28} {:>11} {:>11} {:>11} {:>11} {:>12}\n",
        "scheme", "dt", "status", "IAE1", "IAE2", "MIAC1", "MIAC2", "max Δ finer"
    );
    for (k, scheme) in schemes.iter().enumerate() {
        for (r, runs) in rows.iter().enumerate() {
            let run = &runs[k];
            let m = &run.metrics;
            let values = [m.iae[0], m.iae[1], m.miac[0], m.miac[1]];
            let change = rows.get(r + 1).map(|finer| {
                let f = &finer[k].metrics;
                let finer_values = [f.iae[0], f.iae[1], f.miac[0], f.miac[1]];
                values
                    .iter()
                    .zip(finer_values)
                    .map(|(a, b)| ((a - b) / b).abs())
                    .fold(0.0, f64::max)
            });
            let status = match run.status {
                els_playground::Status::Ok => "ok".to_string(),
                els_playground::Status::Barrier { t, joint } => format!("barrier t={t:.4} joint {joint}"),
                els_playground::Status::Diverged { t } => format!("diverged t={t:.4}"),
            };
            out.push_str(&format!(
                "{:<9} {:>8.0e} {:<28} {:>11.5} {:>11.5} {:>11.5} {:>11.5} {:>12}\n",
                scheme.name(),
                steps[r],
                status,
                values[0],
                values[1],
                values[2],
                values[3],
                change.map_or("-".to_string(), |c| format!("{:.3} %", 100.0 * c))
            ));
        }
    }
    Ok(out)
}

fn write(path: &Path, contents: &str) -> Result<(), String> {
    std::fs::write(path, contents).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn execute(command: Command) -> Result<(), String> {
    match command {
        Command::Scenario => println!("{}", Scenario::default().to_json()),
        Command::Run { setup, schemes, out } => {
            let scenario = setup.scenario()?;
            let schemes = parse_schemes(&schemes)?;
            std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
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
                println!("{}", scenario.title);
            }
            print!("{}", report::comparison_table(&runs));
            println!(
                "simulated {} scheme(s) in {:.3} s wall time; wrote {}",
                runs.len(),
                wall.as_secs_f64(),
                out.display()
            );
        }
        Command::Convergence {
            setup,
            schemes,
            steps,
        } => {
            let scenario = setup.scenario()?;
            let schemes = parse_schemes(&schemes)?;
            let steps = if steps.is_empty() {
                vec![1e-3, 1e-4, 1e-5]
            } else {
                steps
            };
            print!("{}", convergence_table(&scenario, &schemes, &steps)?);
        }
        Command::Figures { setup, out } => {
            let scenario = setup.scenario()?;
            std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
            let runs = run_all(&scenario, &Scheme::ALL)?;
            for figure in plot::Figure::ALL {
                let path = out.join(format!("{}.svg", figure.file_stem()));
                write(&path, &plot::figure_svg(figure, &scenario, &runs)?)?;
                println!("wrote {}", path.display());
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print(); // --help, --version
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let text = e.render().to_string();
            eprintln!("{}", text.lines().next().unwrap_or("invalid arguments"));
            return ExitCode::from(2);
        }
    };
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
