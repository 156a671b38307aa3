//! `els`: the native command line of the playground. Runs the schemes of a
//! scenario, writes traces and metrics, prints the Table-1 comparison and draws the
//! paper's figures.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand};
use els_playground::ensemble::perturb::MAX_MEMBERS;
use els_playground::ensemble::{
    BandGrid, BandTrace, Bands, Definition, DefinitionError, Ensemble, Member, RunLine,
};
use els_playground::plot::{MapMark, Theme};
use els_playground::rates::RateLine;
use els_playground::sweep::{Axis, Cell, Metric, NotAllowed, Outcome, Sweep, SweepError};
use els_playground::{plot, report, simulate, Run, Scenario, Scheme};
use serde::{Deserialize, Serialize};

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
        #[arg(long = "step", value_name = "S", conflicts_with = "tols")]
        steps: Vec<f64>,
        /// Tolerances of the adaptive integrator to compare instead (repeatable), loosest first.
        #[arg(long = "tolerance", value_name = "TOL")]
        tols: Vec<f64>,
    },
    /// Print every term of each scheme's law at t = 0, as its first evaluation sees them.
    Initial {
        #[command(flatten)]
        setup: Setup,
        /// Scheme to show (repeatable) [default: all].
        #[arg(long = "scheme", value_name = "NAME")]
        schemes: Vec<String>,
    },
    /// Run every scheme over an ensemble of members (noise seeds and perturbed
    /// parameters); write runs.csv, bands-<scheme>.csv and summary.txt.
    ///
    /// bands-<scheme>.csv holds, per output point, the runs still going (n) and
    /// the min, 5/25/50/75/95 % quantiles and max of q, e1 and τ per degree of
    /// freedom: exact up to 200 members, P² estimates above.
    Ensemble {
        #[command(flatten)]
        setup: Setup,
        /// Scheme to run (repeatable) [default: all].
        #[arg(long = "scheme", value_name = "NAME")]
        schemes: Vec<String>,
        /// Number of members; member k (from 0) gets the noise seed first + k.
        #[arg(long, value_name = "N")]
        seeds: u64,
        /// First seed; the ensemble takes seeds first..first+N [default: 1].
        #[arg(long, value_name = "N", default_value_t = 1)]
        first_seed: u64,
        /// Keep the scenario's noise seed for every member (with --perturb).
        #[arg(long, conflicts_with = "first_seed")]
        fixed_seed: bool,
        /// Perturb a group (repeatable): GROUP=P% multiplies each of its values by
        /// 1 + p·u, u uniform on [-1, 1); GROUP=normal:P% takes u standard normal
        /// (p the standard deviation). GROUP: plant (every plant parameter),
        /// actuator (τ_m) or disturbance (the noise amplitudes v); P in (0, 100].
        /// Example: --perturb plant=10% --perturb actuator=normal:5%.
        #[arg(long = "perturb", value_name = "GROUP=SPEC")]
        perturb: Vec<String>,
        /// Seed of the perturbation draws.
        #[arg(long, value_name = "N", default_value_t = 1)]
        draw_seed: u64,
        /// Run only the I-th of N contiguous slices of the members and write a
        /// partial output for `els merge`.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Run one scheme over a grid of one or two scenario fields; write grid.csv
    /// (one line per cell, written as cells finish) and heatmap.svg.
    ///
    /// grid.csv: the varied values, `ran` (the share of the cell's seeds that ran
    /// to the end), the median t_end and the median metric (no column of its own
    /// for status and stop_time). Seed k of a cell takes the scenario's noise seed
    /// + k.
    ///
    /// A cell whose scenario is not allowed (it fails validation, or puts a
    /// constrained scheme's initial error outside its bound) is not run: its line
    /// has empty `ran`, `t_end` and metric fields, the map hatches it grey, and
    /// stderr says how many there were and why the first was refused.
    Sweep {
        #[command(flatten)]
        setup: Setup,
        /// A field to vary (once or twice): PATH=FROM:TO:N, or PATH=FROM:TO:N:log for
        /// log spacing; PATH as `els scenario` prints it, one element of a per-DOF
        /// field as task.q0[0] (without an index every element); N from 2 to 256.
        /// PATH e0/kappa (FROM, TO from 0 to 10) sets q0 instead so that the initial
        /// error, in the scenario's direction, is that fraction of its bound κ in its
        /// largest DOF: q0 = q_d(0) + (f / r) e, e the scenario's q0 - q_d(0), r =
        /// max_i |e_i| / κ_i with the cell's κ = κ_c - κ_d.
        /// Example: --vary actuator.tau_m[0]=5:40:32 --vary task.delta=0.05:2:32:log.
        #[arg(long = "vary", value_name = "PATH=FROM:TO:N[:log]", required = true)]
        vary: Vec<String>,
        /// The scheme to run: direct, indirect, smc, damwooc or iamwooc.
        #[arg(long, value_name = "NAME")]
        scheme: String,
        /// The outcome: status, stop_time, iae, miac, max_e1, margin or chattering
        /// (over all DOFs: the sums of iae, miac and chattering, the largest max_e1,
        /// the smallest margin), or one DOF as iae1, miac2, max_e1_1, margin1.
        #[arg(long, value_name = "NAME")]
        metric: String,
        /// Noise seeds per cell (medians over them).
        #[arg(long, value_name = "K", default_value_t = 1)]
        seeds: u64,
        /// A named point to mark and label on the map (repeatable): NAME=X for a
        /// map over one field, NAME=X,Y over two, each value within its axis.
        /// Example: --mark paper-printed=1.22,0.909.
        #[arg(long = "mark", value_name = "NAME=X[,Y]")]
        marks: Vec<String>,
        /// Run only the I-th of N contiguous slices of the cells and write a
        /// partial output for `els merge`.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Join the outputs of `--shard I/N` runs of one ensemble or sweep into the files
    /// the run without --shard writes.
    Merge {
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The shards' output folders, in any order.
        #[arg(value_name = "SHARD_DIR", required = true)]
        shards: Vec<PathBuf>,
    },
    /// Run schemes as sampled-data controllers over a range of sampling rates beside
    /// continuous time; write rates.csv, summary.txt and rates.svg.
    Rates {
        #[command(flatten)]
        setup: Setup,
        /// Scheme to run (repeatable) [default: all].
        #[arg(long = "scheme", value_name = "NAME")]
        schemes: Vec<String>,
        /// Slowest sampling rate in Hz (the study takes the 1-2-5 series).
        #[arg(long, value_name = "HZ", default_value_t = 100.0)]
        from: f64,
        /// Fastest sampling rate in Hz.
        #[arg(long, value_name = "HZ", default_value_t = 100_000.0)]
        to: f64,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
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
            s.disturbance.v = vec![0.0; s.dofs()];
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

/// Members drawn and run at a time: the memory in flight is their band signals.
const MEMBERS_PER_BATCH: u64 = 64;

/// Set by the first Ctrl-C while an ensemble runs: no run starts after it, and
/// the members that finished are written.
static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

fn interrupted() -> bool {
    INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
}

/// From here on a first Ctrl-C (SIGINT, or SIGTERM) sets [`INTERRUPTED`] and
/// says so on stderr; a second one ends the process at once (exit code 130).
fn catch_interrupt() -> Result<(), String> {
    #[cfg(not(target_arch = "wasm32"))]
    ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, std::sync::atomic::Ordering::SeqCst) {
            std::process::exit(130);
        }
        // After the progress line, on a terminal.
        use std::io::IsTerminal;
        let end_line = if std::io::stderr().is_terminal() { "\n" } else { "" };
        eprintln!(
            "{end_line}interrupted: the runs in flight finish, then the members that finished are written (Ctrl-C again to quit at once and write nothing)"
        );
    })
    .map_err(|e| format!("cannot catch Ctrl-C: {e}"))?;
    Ok(())
}

/// `f` of 0..n on every core, started in index order, none started once
/// [`INTERRUPTED`] is set: each index's result, None for those never started.
/// Started in order, the finished runs of an interrupted batch are a prefix but
/// for the few in flight.
fn in_order<T: Send + Sync>(n: usize, f: impl Fn(usize) -> T + Sync) -> Vec<Option<T>> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::OnceLock;
    let next = AtomicUsize::new(0);
    let slots: Vec<OnceLock<T>> = (0..n).map(|_| OnceLock::new()).collect();
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads().min(n) {
            scope.spawn(|_| loop {
                if interrupted() {
                    break;
                }
                let j = next.fetch_add(1, Ordering::SeqCst);
                if j >= n {
                    break;
                }
                let _ = slots[j].set(f(j));
            });
        }
    });
    slots.into_iter().map(OnceLock::into_inner).collect()
}

/// An ensemble's lines (scheme by scheme, members in order) and, when Ctrl-C
/// stopped it, the end of the members that finished (every scheme's run of
/// members `range.start..end`, and nothing of the members after).
struct EnsembleRuns {
    lines: Vec<RunLine>,
    interrupted_at: Option<u64>,
}

/// Every scheme over the members `range` of `def`, on every core, a batch of
/// members at a time; lines come back scheme by scheme, members in order, and
/// `keep` takes each run's band signals, each scheme's in member order. After
/// Ctrl-C no run starts: the members all of whose runs finished, from the first
/// on, are kept, and the runs of later members dropped.
fn ensemble(
    def: &Ensemble,
    schemes: &[Scheme],
    range: std::ops::Range<u64>,
    mut keep: impl FnMut(usize, &BandTrace) -> Result<(), String>,
) -> Result<EnsembleRuns, String> {
    use rayon::prelude::*;
    use std::io::IsTerminal;
    let grid = BandGrid::of(def.base());
    let mut lines: Vec<Vec<RunLine>> = vec![Vec::new(); schemes.len()];
    let show = std::io::stderr().is_terminal();
    let mut interrupted_at = None;
    for start in range.clone().step_by(MEMBERS_PER_BATCH as usize) {
        if interrupted() {
            interrupted_at = Some(start);
            break;
        }
        let end = (start + MEMBERS_PER_BATCH).min(range.end);
        let members: Vec<Member> = (start..end)
            .into_par_iter()
            .map(|k| def.member(k))
            .collect::<Result<_, _>>()
            .map_err(|e| e.to_string())?;
        // Member by member, so that an interrupted batch has finished whole
        // members from its first on.
        let n = schemes.len();
        let done = in_order(members.len() * n, |j| {
            let (member, s) = (&members[j / n], j % n);
            let run = simulate(&member.scenario, schemes[s])
                .map_err(|e| format!("member {}, {}: {e}", member.k, schemes[s].name()))?;
            Ok::<_, String>((RunLine::of(&run, member), grid.take(&run.trace)))
        });
        let mut runs = Vec::with_capacity(done.len());
        for r in done {
            match r {
                Some(r) => runs.push(r?),
                None => break,
            }
        }
        let whole = runs.len() / n;
        for (j, (line, trace)) in runs.into_iter().take(whole * n).enumerate() {
            lines[j % n].push(line);
            keep(j % n, &trace)?;
        }
        let finished = start + whole as u64;
        if show {
            eprint!("\r{finished}/{} members", range.end);
        }
        if finished < end {
            interrupted_at = Some(finished);
            break;
        }
    }
    if show {
        eprintln!();
    }
    Ok(EnsembleRuns {
        lines: lines.concat(),
        interrupted_at,
    })
}

/// Cells run at a time, as runs: each batch's lines are written when it is done,
/// so an interrupted sweep keeps the cells it finished.
const RUNS_PER_BATCH: usize = 256;

/// The cells `range` of `sweep` under `scheme`, every scenario checked first (with
/// the scheme's own precondition; a cell that fails is kept as not allowed), on
/// every core; `done` takes each batch of cells in cell order.
fn sweep_cells(
    sweep: &Sweep,
    scheme: Scheme,
    range: std::ops::Range<usize>,
    mut done: impl FnMut(&[Cell]) -> Result<(), String>,
) -> Result<Vec<Cell>, String> {
    use rayon::prelude::*;
    use std::io::IsTerminal;
    let checked: Vec<Result<Scenario, NotAllowed>> = range
        .clone()
        .into_par_iter()
        .map(|c| sweep.check(c, scheme).map_err(|r| r.why))
        .collect();
    let seeds = sweep.seeds as usize;
    let per_batch = (RUNS_PER_BATCH / seeds).max(1);
    let show = std::io::stderr().is_terminal();
    let mut cells = Vec::with_capacity(range.len());
    for start in range.clone().step_by(per_batch) {
        let end = (start + per_batch).min(range.end);
        let jobs: Vec<(usize, &Scenario)> = (start..end)
            .filter_map(|c| checked[c - range.start].as_ref().ok().map(|s| (c, s)))
            .collect();
        let outcomes: Vec<Outcome> = (0..jobs.len() * seeds)
            .into_par_iter()
            .map(|job| {
                let ((c, cell), k) = (jobs[job / seeds], job % seeds);
                let s = sweep.seeded(cell, k as u64);
                let run = simulate(&s, scheme)
                    .map_err(|e| format!("at {}, seed {}: {e}", at(sweep, c), s.disturbance.seed))?;
                Ok(sweep.outcome(&run))
            })
            .collect::<Result<_, String>>()?;
        let mut runs = outcomes.chunks(seeds);
        let batch: Vec<Cell> = (start..end)
            .map(|c| match checked[c - range.start] {
                Ok(_) => sweep.cell(c, runs.next().unwrap_or_default()),
                Err(why) => sweep.refused(c, why),
            })
            .collect();
        done(&batch)?;
        cells.extend(batch);
        if show {
            eprint!("\r{}/{} cells", end - range.start, range.len());
        }
    }
    if show {
        eprintln!();
    }
    Ok(cells)
}

/// Cell `c`'s values, as `task.delta = 0.3, plant.m1 = 2`.
fn at(sweep: &Sweep, c: usize) -> String {
    let point: Vec<String> = sweep
        .axes
        .iter()
        .zip(sweep.point(c))
        .map(|(a, v)| format!("{} = {v}", a.path))
        .collect();
    point.join(", ")
}

/// What stderr says of the cells `cells` (from cell `first` on) that were not
/// allowed: how many, why, and the first one's error in full; None when every
/// cell ran.
fn refusals(sweep: &Sweep, scheme: Scheme, first: usize, cells: &[Cell]) -> Option<String> {
    let refused = cells.iter().filter(|c| !c.is_allowed()).count();
    let c = first + cells.iter().position(|c| !c.is_allowed())?;
    let why: Vec<String> = NotAllowed::ALL
        .into_iter()
        .filter_map(|w| {
            let n = cells.iter().filter(|c| c.not_allowed == Some(w)).count();
            (n > 0).then(|| format!("{n} {}", w.short()))
        })
        .collect();
    let reason = match sweep.check(c, scheme) {
        Err(r) => r.error.to_string(),
        Ok(_) => "(allowed when checked again)".into(),
    };
    Some(format!(
        "{}: {refused} of {} cells not allowed, not run ({}); the first, at {}: {reason}",
        scheme.name(),
        cells.len(),
        why.join(", "),
        at(sweep, c)
    ))
}

/// Every scheme in continuous time (rate 0) and at each of `rates`, on every core;
/// lines come back scheme by scheme, continuous time first, then the rates in order.
fn rate_study(scenario: &Scenario, schemes: &[Scheme], rates: &[f64]) -> Result<Vec<RateLine>, String> {
    use rayon::prelude::*;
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
            let member = if rate > 0.0 {
                els_playground::rates::member(scenario, rate)
            } else {
                let mut s = scenario.clone();
                s.digital = Default::default();
                s
            };
            let run = simulate(&member, scheme).map_err(|e| e.to_string())?;
            Ok(RateLine::of(&run, rate))
        })
        .collect()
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

/// One line per scheme and setting: status, IAE and MIAC of both joints, and the
/// largest relative change of those four against the next finer setting.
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
    let mut out = format!(
        "{:<9} {:>10} {:<26} {:>11} {:>11} {:>11} {:>11} {:>12}\n",
        "scheme", "setting", "status", "IAE1", "IAE2", "MIAC1", "MIAC2", "max Δ finer"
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
                els_playground::Status::Barrier { t, joint } => format!("barrier t={t:.4} joint {joint}"),
                other => match other.stop_time() {
                    Some(t) => format!("{} t={t:.4}", other.name()),
                    None => other.name().to_string(),
                },
            };
            out.push_str(&format!(
                "{:<9} {:>10} {:<26} {:>11.5} {:>11.5} {:>11.5} {:>11.5} {:>12}\n",
                scheme.name(),
                settings[r].label(),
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

/// Columns a text takes in a terminal: combining marks (the dot of q̇, the hat of
/// Θ̂) take none.
fn shown_width(text: &str) -> usize {
    text.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

/// Every term of each scheme's law at t = 0: one column per scheme.
fn initial_table(scenario: &Scenario, schemes: &[Scheme]) -> Result<String, String> {
    let list = |v: &[f64]| v.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(", ");
    let at_start = |columns: &[Vec<f64>]| columns.iter().map(|c| c[0]).collect::<Vec<f64>>();
    let mut columns = Vec::new();
    for &scheme in schemes {
        let (trace, dx) =
            els_playground::sim::initial_evaluation(scenario, scheme).map_err(|e| e.to_string())?;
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
                cells.extend([
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    format!("‖dŴ/dt‖ {weights:.4}"),
                ]);
            }
        }
        columns.push((scheme, cells));
    }
    let labels = [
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
    let pad = |text: &str, w: usize| format!("{text}{}", " ".repeat(w.saturating_sub(shown_width(text))));
    let width = labels.iter().map(|l| shown_width(l)).max().unwrap_or(0);
    let widths: Vec<usize> = columns
        .iter()
        .map(|(_, cells)| cells.iter().map(|c| shown_width(c)).max().unwrap_or(0).max(8))
        .collect();
    let mut out = pad("t = 0", width);
    for ((scheme, _), w) in columns.iter().zip(&widths) {
        out.push_str(&format!(" | {}", pad(scheme.name(), *w)));
    }
    out.push('\n');
    for (row, label) in labels.iter().enumerate() {
        out.push_str(&pad(label, width));
        for ((_, cells), w) in columns.iter().zip(&widths) {
            out.push_str(&format!(" | {}", pad(&cells[row], *w)));
        }
        out.push('\n');
    }
    Ok(out)
}

/// A scenario as a definition keeps it, checked again when read.
fn read_scenario(tree: &serde_json::Value) -> Result<Scenario, String> {
    let s: Scenario = serde_json::from_value(tree.clone()).map_err(|e| format!("scenario: {e}"))?;
    s.validate().map_err(|e| e.to_string())?;
    Ok(s)
}

/// Everything an ensemble's files depend on: what a shard's manifest keeps.
#[derive(Clone, PartialEq, Serialize, Deserialize)]
struct EnsembleSpec {
    scenario: serde_json::Value,
    #[serde(flatten)]
    definition: Definition,
    schemes: Vec<String>,
}

impl EnsembleSpec {
    fn build(&self) -> Result<(Ensemble, Vec<Scheme>), String> {
        let scenario = read_scenario(&self.scenario)?;
        let schemes = parse_schemes(&self.schemes)?;
        let def = self
            .definition
            .build(scenario, MAX_MEMBERS)
            .map_err(|e| match e {
                DefinitionError::Size { runs, max } => format!("--seeds {runs}: must be between 1 and {max}"),
                DefinitionError::Spec(e) => format!("--perturb {e}"),
                e => format!("--{}: {e}", e.part().replace('_', "-")),
            })?;
        Ok((def, schemes))
    }
}

/// Everything a sweep's files depend on: what a shard's manifest keeps.
#[derive(Clone, PartialEq, Serialize, Deserialize)]
struct SweepSpec {
    scenario: serde_json::Value,
    vary: Vec<String>,
    scheme: String,
    metric: String,
    seeds: u64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    marks: Vec<String>,
}

impl SweepSpec {
    fn build(&self) -> Result<(Sweep, Scheme, Vec<MapMark>), String> {
        let base = read_scenario(&self.scenario)?;
        let scheme = parse_schemes(std::slice::from_ref(&self.scheme))?[0];
        let axes = self
            .vary
            .iter()
            .map(|v| Axis::parse(v, &base).map_err(|e| format!("--vary {v}: {e}")))
            .collect::<Result<Vec<_>, _>>()?;
        let metric = Metric::parse(&self.metric, base.dofs()).map_err(|e| format!("--metric {e}"))?;
        let sweep = Sweep::new(base, axes, metric, self.seeds).map_err(|e| match e {
            SweepError::Axes(e) => format!("--vary: {e}"),
            SweepError::Seeds(e) => format!("--seeds {e}"),
        })?;
        let marks = self
            .marks
            .iter()
            .map(|m| MapMark::parse(m, &sweep).map_err(|e| format!("--mark {m}: {e}")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((sweep, scheme, marks))
    }
}

/// shard.json, beside a shard's partial files: which shard of how many, of which
/// definition. `els merge` checks that its shards share the definition and that
/// each of 1..N is there once.
#[derive(Serialize, Deserialize)]
struct Manifest {
    command: String,
    shard: u64,
    of: u64,
    definition: serde_json::Value,
}

/// `--shard I/N` against `work` items (`what`): I and N.
fn parse_shard(text: &str, work: u64, what: &str) -> Result<(u64, u64), String> {
    let parsed = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse::<u64>().ok()?, n.trim().parse::<u64>().ok()?)));
    match parsed {
        Some((i, n)) if 1 <= i && i <= n && n <= work => Ok((i, n)),
        Some((_, n)) if n > work => Err(format!("--shard {text}: N = {n} is more than the {work} {what}")),
        _ => Err(format!("--shard {text}: write I/N with 1 ≤ I ≤ N")),
    }
}

/// The I-th of N contiguous slices of `len` items.
fn slice(i: u64, n: u64, len: u64) -> std::ops::Range<u64> {
    (i - 1) * len / n..i * len / n
}

fn create(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

fn write_manifest(
    out: &Path,
    command: &str,
    (i, n): (u64, u64),
    definition: &impl Serialize,
) -> Result<(), String> {
    let manifest = Manifest {
        command: command.into(),
        shard: i,
        of: n,
        definition: serde_json::to_value(definition).expect("a definition serialises"),
    };
    let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
    write(&out.join("shard.json"), &text)
}

/// The first line of an interrupted ensemble's summary: which members it holds.
fn interrupted_note(end: u64, size: u64) -> String {
    match end {
        0 => format!("interrupted (Ctrl-C) before any of the {size} members finished: no runs"),
        _ => format!(
            "interrupted (Ctrl-C): members 0-{} of {size} finished every scheme; runs.csv, the bands and this summary are theirs",
            end - 1
        ),
    }
}

/// An ensemble's files from its runs.csv and bands: runs.csv, bands-<scheme>.csv
/// and summary.txt; returns the summary.
fn write_ensemble(
    out: &Path,
    spec: &EnsembleSpec,
    def: &Ensemble,
    schemes: &[Scheme],
    runs: &str,
    bands: &[Bands],
) -> Result<String, String> {
    write(&out.join("runs.csv"), runs)?;
    for (scheme, bands) in schemes.iter().zip(bands) {
        write(&out.join(format!("bands-{}.csv", scheme.name())), &bands.to_csv())?;
    }
    let mut summary = els_playground::ensemble::summary(runs).ok_or("runs.csv is not an ensemble's")?;
    if !def.perturbations().is_empty() || spec.definition.fixed_seed {
        summary.insert_str(0, &format!("{}\n", def.describe()));
    }
    write(&out.join("summary.txt"), &summary)?;
    Ok(summary)
}

/// The file of one scheme's band signals in an ensemble shard.
fn signals_file(scheme: Scheme) -> String {
    format!("band-signals-{}.bin", scheme.name())
}

/// A file written a piece at a time (a batch of grid lines, a run's band
/// signals), each piece flushed.
struct Appender(std::io::BufWriter<std::fs::File>, PathBuf);

impl Appender {
    fn create(path: PathBuf, header: &[u8]) -> Result<Self, String> {
        let file =
            std::fs::File::create(&path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut w = Appender(std::io::BufWriter::new(file), path);
        w.put(header)?;
        Ok(w)
    }

    fn put(&mut self, bytes: &[u8]) -> Result<(), String> {
        use std::io::Write;
        self.0
            .write_all(bytes)
            .and_then(|()| self.0.flush())
            .map_err(|e| format!("cannot write {}: {e}", self.1.display()))
    }
}

/// Joins shard folders into the files of the run without --shard.
fn merge(out: &Path, dirs: &[PathBuf]) -> Result<(), String> {
    let mut shards = Vec::new();
    for dir in dirs {
        let path = dir.join("shard.json");
        let manifest: Manifest = serde_json::from_str(&read(&path)?)
            .map_err(|e| format!("{}: not a shard manifest: {e}", path.display()))?;
        shards.push((manifest, dir));
    }
    let (first, first_dir) = &shards[0];
    for (m, dir) in &shards {
        if m.command != first.command || m.of != first.of || m.definition != first.definition {
            return Err(format!(
                "{} and {} are shards of different runs",
                first_dir.display(),
                dir.display()
            ));
        }
    }
    let (command, of, definition) = (first.command.clone(), first.of, first.definition.clone());
    shards.sort_by_key(|(m, _)| m.shard);
    let found: Vec<u64> = shards.iter().map(|(m, _)| m.shard).collect();
    if found != (1..=of).collect::<Vec<_>>() {
        return Err(format!(
            "need each of shards 1 to {of} once, got {}",
            found.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", ")
        ));
    }
    let bad = |dir: &Path, why: String| format!("{}: {why}", dir.display());
    create(out)?;
    match command.as_str() {
        "ensemble" => {
            let spec: EnsembleSpec = serde_json::from_value(definition).map_err(|e| e.to_string())?;
            let (def, schemes) = spec.build()?;
            let grid = BandGrid::of(def.base());
            let mut bands: Vec<Bands> = schemes.iter().map(|_| Bands::new(&grid, def.size())).collect();
            let mut lines: Vec<String> = vec![String::new(); schemes.len()];
            let mut header = None;
            for (m, dir) in &shards {
                let members = slice(m.shard, of, def.size());
                let runs = read(&dir.join("runs.csv"))?;
                let mut text = runs.lines();
                let head = text.next().unwrap_or_default().to_string();
                if *header.get_or_insert_with(|| head.clone()) != head {
                    return Err(bad(dir, "runs.csv has another header".into()));
                }
                let mut count = vec![0; schemes.len()];
                for line in text {
                    let name = line.split(',').next().unwrap_or_default();
                    let s = schemes
                        .iter()
                        .position(|s| s.name() == name)
                        .ok_or_else(|| bad(dir, format!("runs.csv has a line of scheme {name:?}")))?;
                    lines[s].push_str(line);
                    lines[s].push('\n');
                    count[s] += 1;
                }
                for (s, &scheme) in schemes.iter().enumerate() {
                    let path = dir.join(signals_file(scheme));
                    let bytes =
                        std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
                    let mut rest = &bytes[..];
                    let mut traces = 0;
                    while !rest.is_empty() {
                        let trace = BandTrace::decode(&mut rest)
                            .ok_or_else(|| bad(&path, "ends inside a run".into()))?;
                        bands[s].add(&trace);
                        traces += 1;
                    }
                    if count[s] != members.end - members.start || traces != count[s] {
                        return Err(bad(
                            dir,
                            format!(
                                "{}: {} lines and {traces} band signals for {} members (an interrupted shard?)",
                                scheme.name(),
                                count[s],
                                members.end - members.start
                            ),
                        ));
                    }
                }
            }
            let runs = header.unwrap_or_default() + "\n" + &lines.concat();
            print!("{}", write_ensemble(out, &spec, &def, &schemes, &runs, &bands)?);
        }
        "sweep" => {
            let spec: SweepSpec = serde_json::from_value(definition).map_err(|e| e.to_string())?;
            let (sweep, scheme, marks) = spec.build()?;
            let mut cells = Vec::with_capacity(sweep.len());
            for (m, dir) in &shards {
                let range = slice(m.shard, of, sweep.len() as u64);
                let grid = read(&dir.join("grid.csv"))?;
                let mut text = grid.lines();
                if text.next().map(|h| format!("{h}\n")) != Some(sweep.header()) {
                    return Err(bad(dir, "grid.csv has another header".into()));
                }
                let mut count = 0;
                for (c, line) in (range.start as usize..).zip(text) {
                    let cell = sweep
                        .parse_line(line)
                        .filter(|cell| c < range.end as usize && cell.values == sweep.point(c))
                        .ok_or_else(|| {
                            bad(dir, format!("grid.csv: {line:?} is not cell {c} of the sweep"))
                        })?;
                    cells.push(cell);
                    count += 1;
                }
                if count != range.end - range.start {
                    return Err(bad(
                        dir,
                        format!(
                            "grid.csv has {count} of its {} cells (an interrupted shard?)",
                            range.end - range.start
                        ),
                    ));
                }
            }
            let grid: String = std::iter::once(sweep.header())
                .chain(cells.iter().map(|c| sweep.line(c)))
                .collect();
            write(&out.join("grid.csv"), &grid)?;
            write(
                &out.join("heatmap.svg"),
                &plot::map_svg(&sweep, &cells, scheme, &Theme::LIGHT, &marks)?,
            )?;
            if let Some(text) = refusals(&sweep, scheme, 0, &cells) {
                eprintln!("{text}");
            }
        }
        other => return Err(format!("shard.json: unknown command {other:?}")),
    }
    println!("merged {of} shards; wrote {}", out.display());
    Ok(())
}

fn write(path: &Path, contents: &str) -> Result<(), String> {
    std::fs::write(path, contents).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn execute(command: Command) -> Result<ExitCode, String> {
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
            tols,
        } => {
            let scenario = setup.scenario()?;
            let schemes = parse_schemes(&schemes)?;
            let settings: Vec<Setting> = if !tols.is_empty() {
                tols.into_iter().map(Setting::Tol).collect()
            } else if steps.is_empty() {
                vec![Setting::Step(1e-3), Setting::Step(1e-4), Setting::Step(1e-5)]
            } else {
                steps.into_iter().map(Setting::Step).collect()
            };
            print!("{}", convergence_table(&scenario, &schemes, &settings)?);
        }
        Command::Initial { setup, schemes } => {
            let scenario = setup.scenario()?;
            print!("{}", initial_table(&scenario, &parse_schemes(&schemes)?)?);
        }
        Command::Ensemble {
            setup,
            schemes,
            seeds,
            first_seed,
            fixed_seed,
            perturb,
            draw_seed,
            shard,
            out,
        } => {
            if !(1..=MAX_MEMBERS).contains(&seeds) {
                return Err(format!("--seeds {seeds}: must be between 1 and {MAX_MEMBERS}"));
            }
            let spec = EnsembleSpec {
                scenario: serde_json::to_value(setup.scenario()?).expect("a scenario serialises"),
                definition: Definition {
                    seeds,
                    first_seed,
                    fixed_seed,
                    perturb,
                    draw_seed,
                },
                schemes,
            };
            let (def, schemes) = spec.build()?;
            let shard = shard
                .map(|s| parse_shard(&s, def.size(), "members"))
                .transpose()?;
            create(&out)?;
            catch_interrupt()?;
            let start = Instant::now();
            let grid = BandGrid::of(def.base());
            let (runs, exact) = match shard {
                Some((i, n)) => {
                    write_manifest(&out, "ensemble", (i, n), &spec)?;
                    let mut files = schemes
                        .iter()
                        .map(|&s| Appender::create(out.join(signals_file(s)), b""))
                        .collect::<Result<Vec<_>, _>>()?;
                    let mut bytes = Vec::new();
                    let runs = ensemble(&def, &schemes, slice(i, n, def.size()), |s, trace| {
                        bytes.clear();
                        trace.encode(&mut bytes);
                        files[s].put(&bytes)
                    })?;
                    write(
                        &out.join("runs.csv"),
                        &els_playground::ensemble::runs_csv(&runs.lines),
                    )?;
                    println!("shard {i}/{n}: members {:?}", slice(i, n, def.size()));
                    (runs, Bands::new(&grid, def.size()).is_exact())
                }
                None => {
                    let mut bands: Vec<Bands> =
                        schemes.iter().map(|_| Bands::new(&grid, def.size())).collect();
                    let runs = ensemble(&def, &schemes, 0..def.size(), |s, trace| {
                        bands[s].add(trace);
                        Ok(())
                    })?;
                    let csv = els_playground::ensemble::runs_csv(&runs.lines);
                    let mut summary = write_ensemble(&out, &spec, &def, &schemes, &csv, &bands)?;
                    if let Some(end) = runs.interrupted_at {
                        summary.insert_str(0, &format!("{}\n", interrupted_note(end, def.size())));
                        write(&out.join("summary.txt"), &summary)?;
                    }
                    if !def.base().title.is_empty() {
                        println!("{}", def.base().title);
                    }
                    print!("{summary}");
                    (runs, bands.iter().all(Bands::is_exact))
                }
            };
            println!(
                "simulated {} runs in {:.1} s wall time on {} threads; bands: {}; wrote {}",
                runs.lines.len(),
                start.elapsed().as_secs_f64(),
                rayon::current_num_threads(),
                if exact { "exact quantiles" } else { "P² estimates" },
                out.display()
            );
            if let Some(end) = runs.interrupted_at {
                let first = shard.map_or(0, |(i, n)| slice(i, n, def.size()).start);
                eprintln!(
                    "interrupted: wrote the runs of members {first} to {end} (exclusive) of the {} asked for",
                    def.size()
                );
                return Ok(ExitCode::from(130));
            }
        }
        Command::Sweep {
            setup,
            vary,
            scheme,
            metric,
            seeds,
            marks,
            shard,
            out,
        } => {
            let spec = SweepSpec {
                scenario: serde_json::to_value(setup.scenario()?).expect("a scenario serialises"),
                vary,
                scheme,
                metric,
                seeds,
                marks,
            };
            let (sweep, scheme, marks) = spec.build()?;
            let shard = shard
                .map(|s| parse_shard(&s, sweep.len() as u64, "cells"))
                .transpose()?;
            create(&out)?;
            let start = Instant::now();
            let range = match shard {
                Some((i, n)) => {
                    write_manifest(&out, "sweep", (i, n), &spec)?;
                    let r = slice(i, n, sweep.len() as u64);
                    r.start as usize..r.end as usize
                }
                None => 0..sweep.len(),
            };
            let mut grid = Appender::create(out.join("grid.csv"), sweep.header().as_bytes())?;
            let cells = sweep_cells(&sweep, scheme, range.clone(), |batch| {
                grid.put(batch.iter().map(|c| sweep.line(c)).collect::<String>().as_bytes())
            })?;
            if shard.is_none() {
                write(
                    &out.join("heatmap.svg"),
                    &plot::map_svg(&sweep, &cells, scheme, &Theme::LIGHT, &marks)?,
                )?;
            }
            if let Some(text) = refusals(&sweep, scheme, range.start, &cells) {
                eprintln!("{text}");
            }
            let ran = cells.iter().filter(|c| c.ran == 1.0).count();
            let allowed = cells.iter().filter(|c| c.is_allowed()).count();
            println!(
                "{}: {ran} of {} cells ran to the end{}{}; simulated {} runs in {:.1} s wall time on {} threads; wrote {}",
                scheme.name(),
                cells.len(),
                if sweep.seeds > 1 { " on every seed" } else { "" },
                match cells.len() - allowed {
                    0 => String::new(),
                    n => format!(", {n} not allowed"),
                },
                allowed * sweep.seeds as usize,
                start.elapsed().as_secs_f64(),
                rayon::current_num_threads(),
                out.display()
            );
        }
        Command::Merge { out, shards } => merge(&out, &shards)?,
        Command::Rates {
            setup,
            schemes,
            from,
            to,
            out,
        } => {
            if !(from.is_finite() && to.is_finite() && 0.0 < from && from <= to) {
                return Err(format!("--from {from} --to {to}: need 0 < from ≤ to, in Hz"));
            }
            let scenario = setup.scenario()?;
            let schemes = parse_schemes(&schemes)?;
            let rates = els_playground::rates::rates(&scenario, from, to);
            if rates.is_empty() {
                return Err(format!(
                    "--from {from} --to {to}: no rate of the 1-2-5 series in that range gives a sampling period that is a whole multiple of sim.dt = {} s or divides it",
                    scenario.sim.dt
                ));
            }
            std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
            let start = Instant::now();
            let lines = rate_study(&scenario, &schemes, &rates)?;
            write(&out.join("rates.csv"), &els_playground::rates::rates_csv(&lines))?;
            let summary = els_playground::rates::summary(&lines);
            write(&out.join("summary.txt"), &summary)?;
            let effort = scenario.plant.dof_names()[0].effort;
            write(
                &out.join("rates.svg"),
                &plot::rates_svg(&lines, effort, &plot::Theme::LIGHT)?,
            )?;
            print!("{summary}");
            println!(
                "simulated {} runs ({} rates, {} to {} Hz) in {:.1} s wall time on {} threads; wrote {}",
                lines.len(),
                rates.len(),
                rates[0],
                rates[rates.len() - 1],
                start.elapsed().as_secs_f64(),
                rayon::current_num_threads(),
                out.display()
            );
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
    Ok(ExitCode::SUCCESS)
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
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
