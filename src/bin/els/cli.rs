//! The command line's shape: the subcommands and their flags with their help, the
//! scenario every simulating command starts from, and the scheme names. Every
//! list and limit a help line names is read from the library.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use els_playground::ensemble::bands::EXACT_MAX;
use els_playground::plot::MARK_SYNTAX;
use els_playground::scenario::Integrator;
use els_playground::sweep::{ERROR_FRACTION, ERROR_FRACTIONS, POINTS};
use els_playground::{Scenario, Scheme};

use crate::files;

#[derive(Parser)]
#[command(
    name = "els",
    version,
    about = "Neuroadaptive control of a two-link arm: the paper's five schemes"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Run schemes and write <scheme>.csv, metrics.json and the comparison table.
    Run(RunArgs),
    /// Run all five schemes and draw the paper's Figures 1-6 as SVG.
    Figures(FiguresArgs),
    /// Run schemes at several step sizes and print how IAE and MIAC converge.
    Convergence(ConvergenceArgs),
    /// Print every term of each scheme's law at t = 0, as its first evaluation sees them.
    Initial(InitialArgs),
    #[command(about = ENSEMBLE_ABOUT, long_about = ensemble_long_about())]
    Ensemble(EnsembleArgs),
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
    Sweep(SweepArgs),
    /// Join the outputs of `--shard I/N` runs of one ensemble or sweep into the files
    /// the run without --shard writes.
    Merge(MergeArgs),
    /// Run schemes as sampled-data controllers over a range of sampling rates beside
    /// continuous time; write rates.csv, summary.txt and rates.svg.
    Rates(RatesArgs),
    /// Run every scheme on the n-link arm of each number of links in a range, with
    /// its network learning and with its weights held at zero; write scale.csv,
    /// summary.md and scale.svg.
    ///
    /// The config must be an n-link arm's (nlink_arm_N); it is carried to every n:
    /// a per-joint field at the plant's default takes the default for n, one with
    /// the same value at every joint keeps it. Runs go one after another, so that
    /// their wall times (the `seconds` and `step_us` columns, the only ones that
    /// differ between two runs of the command) are not shared with other runs.
    Scale(ScaleArgs),
    /// Run the checks of the paper's claims C1-C8 and write their verdicts with
    /// the evidence: claims.csv, claims.md and claims.json.
    Claims(ClaimsArgs),
    /// Lessons (files in lessons/): `els lesson check FILE…` validates each one and
    /// runs its steps' set-ups.
    Lesson(LessonArgs),
    /// Print the full default scenario as JSON (the shape a config file takes).
    Scenario,
}

#[derive(Args)]
pub struct LessonArgs {
    #[command(subcommand)]
    pub command: LessonCommand,
}

#[derive(Subcommand)]
pub enum LessonCommand {
    /// Validate each lesson against the catalog (every field, value, scheme, chart
    /// and metric it names), then run every step's set-up as the page shows it
    /// (the student having changed nothing) and print, per step, how each run
    /// ended, the answer of its question and whether its check passes as set up.
    /// Exits with 2, naming the step and the key, when a lesson is invalid.
    Check {
        /// Lesson files (JSON).
        #[arg(value_name = "FILE", required = true)]
        files: Vec<PathBuf>,
    },
}

#[derive(Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub setup: Setup,
    #[arg(long = "scheme", value_name = "NAME", help = format!(
        "Scheme to run (repeatable): {} [default: all]", Scheme::ALL.map(Scheme::name).join(", ")
    ))]
    pub schemes: Vec<String>,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct FiguresArgs {
    #[command(flatten)]
    pub setup: Setup,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The steps `els convergence` compares when given none, coarsest first.
pub const DEFAULT_STEPS: [f64; 3] = [1e-3, 1e-4, 1e-5];

#[derive(Args)]
pub struct ConvergenceArgs {
    #[command(flatten)]
    pub setup: Setup,
    /// Scheme to run (repeatable) [default: all].
    #[arg(long = "scheme", value_name = "NAME")]
    pub schemes: Vec<String>,
    #[arg(long = "step", value_name = "S", conflicts_with = "tols", help = format!(
        "Step sizes to compare (repeatable), coarsest first [default: {}]",
        DEFAULT_STEPS.map(|s| format!("{s:e}")).join(" ")
    ))]
    pub steps: Vec<f64>,
    /// Tolerances of the adaptive integrator to compare instead (repeatable), loosest first.
    #[arg(long = "tolerance", value_name = "TOL")]
    pub tols: Vec<f64>,
}

#[derive(Args)]
pub struct InitialArgs {
    #[command(flatten)]
    pub setup: Setup,
    /// Scheme to show (repeatable) [default: all].
    #[arg(long = "scheme", value_name = "NAME")]
    pub schemes: Vec<String>,
}

#[derive(Args)]
pub struct EnsembleArgs {
    #[command(flatten)]
    pub setup: Setup,
    /// Scheme to run (repeatable) [default: all].
    #[arg(long = "scheme", value_name = "NAME")]
    pub schemes: Vec<String>,
    /// Number of members; member k (from 0) gets the noise seed first + k.
    #[arg(long, value_name = "N")]
    pub seeds: u64,
    /// First seed; the ensemble takes seeds first..first+N [default: 1].
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub first_seed: u64,
    /// Keep the scenario's noise seed for every member (with --perturb).
    #[arg(long, conflicts_with = "first_seed")]
    pub fixed_seed: bool,
    /// Perturb a group (repeatable): GROUP=P% multiplies each of its values by
    /// 1 + p·u, u uniform on [-1, 1); GROUP=normal:P% takes u standard normal
    /// (p the standard deviation). GROUP: plant (every plant parameter),
    /// actuator (τ_m) or disturbance (the noise amplitudes v); P in (0, 100].
    /// Example: --perturb plant=10% --perturb actuator=normal:5%.
    #[arg(long = "perturb", value_name = "GROUP=SPEC")]
    pub perturb: Vec<String>,
    /// Seed of the perturbation draws.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub draw_seed: u64,
    #[command(flatten)]
    pub sharding: Sharding,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub setup: Setup,
    #[arg(
        long = "vary",
        value_name = "PATH=FROM:TO:N[:log]",
        required = true,
        help = vary_help()
    )]
    pub vary: Vec<String>,
    #[arg(long, value_name = "NAME", help = format!(
        "The scheme to run: {}", either(&Scheme::ALL.map(Scheme::name))
    ))]
    pub scheme: String,
    /// The outcome: status, stop_time, iae, miac, max_e1, margin or chattering
    /// (over all DOFs: the sums of iae, miac and chattering, the largest max_e1,
    /// the smallest margin), or one DOF as iae1, miac2, max_e1_1, margin1.
    #[arg(long, value_name = "NAME")]
    pub metric: String,
    /// Noise seeds per cell (medians over them).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub seeds: u64,
    #[arg(long = "mark", value_name = "NAME=X[,Y]", help = format!(
        "A named point to mark and label on the map (repeatable): {MARK_SYNTAX}, each value \
         within its axis. Example: --mark paper-printed=1.22,0.909"
    ))]
    pub marks: Vec<String>,
    #[command(flatten)]
    pub sharding: Sharding,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Which slice of an ensemble's members or a sweep's cells to run, for `els merge`.
#[derive(Args)]
pub struct Sharding {
    /// Run only the I-th of N contiguous slices of the work (the members or the
    /// cells) and write a partial output for `els merge`. I/N with I from 1; or
    /// `auto`: I and N from the job array that started els, read from its
    /// variables: a Slurm job array (SLURM_ARRAY_TASK_ID, counted from
    /// SLURM_ARRAY_TASK_MIN, of SLURM_ARRAY_TASK_COUNT or up to
    /// SLURM_ARRAY_TASK_MAX, step 1), a Kubernetes Indexed Job
    /// (JOB_COMPLETION_INDEX from 0, with --shards N), AWS Batch
    /// (AWS_BATCH_JOB_ARRAY_INDEX from 0 of AWS_BATCH_JOB_ARRAY_SIZE), Google Cloud
    /// Batch (BATCH_TASK_INDEX from 0 of BATCH_TASK_COUNT) or GNU parallel
    /// (PARALLEL_SEQ from 1, with --shards N). shard.json records what was read.
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// Run shard K of --shards N, counted from 0: an index a job system passes as
    /// an argument, such as HTCondor's $(Process).
    #[arg(long, value_name = "K")]
    pub shard_index: Option<u64>,
    /// The number of shards, for --shard-index and for --shard auto under a job
    /// system that gives no count (Kubernetes, GNU parallel).
    #[arg(long, value_name = "N")]
    pub shards: Option<u64>,
}

#[derive(Args)]
pub struct MergeArgs {
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The shards' output folders, in any order.
    #[arg(value_name = "SHARD_DIR", required = true)]
    pub shards: Vec<PathBuf>,
}

#[derive(Args)]
pub struct RatesArgs {
    #[command(flatten)]
    pub setup: Setup,
    /// Scheme to run (repeatable) [default: all].
    #[arg(long = "scheme", value_name = "NAME")]
    pub schemes: Vec<String>,
    /// Slowest sampling rate in Hz (the study takes the 1-2-5 series).
    #[arg(long, value_name = "HZ", default_value_t = els_playground::rates::RANGE.0)]
    pub from: f64,
    /// Fastest sampling rate in Hz.
    #[arg(long, value_name = "HZ", default_value_t = els_playground::rates::RANGE.1)]
    pub to: f64,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct ScaleArgs {
    #[command(flatten)]
    pub setup: Setup,
    /// Numbers of links: a range `A..B` (both included) or a list `A,B,C`, from 2 to 8.
    #[arg(long, value_name = "RANGE", default_value = "2..8")]
    pub links: String,
    /// Runs of each case whose fastest wall time is kept, from 1 to 20 (the results
    /// are the same bits each time; only the timing's noise drops).
    #[arg(long, value_name = "R", default_value_t = 1)]
    pub repeat: u32,
    /// Scheme to run (repeatable) [default: all].
    #[arg(long = "scheme", value_name = "NAME")]
    pub schemes: Vec<String>,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct ClaimsArgs {
    #[arg(long, value_name = "N", help = format!(
        "Noise seeds 1-N for every check, from 1 to {} [default: each check's own, {}]",
        els_playground::claims::MAX_SEEDS,
        els_playground::claims::SEEDS
    ))]
    pub seeds: Option<u64>,
    /// Horizon of every run in s, in place of each check's own (the files name it).
    #[arg(long, value_name = "S")]
    pub tf: Option<f64>,
    #[arg(long, value_name = "FILE.md", help = format!(
        "Also write claims.md into FILE between the lines {} and {}", crate::claims::BEGIN, crate::claims::END
    ))]
    pub doc: Option<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The scenario and the overrides every command that simulates accepts.
#[derive(Args)]
pub struct Setup {
    /// Scenario JSON; omitted fields keep the paper's values [default: paper-printed].
    #[arg(long, value_name = "FILE.json")]
    config: Option<PathBuf>,
    /// Horizon t_f in s.
    #[arg(long, value_name = "S")]
    tf: Option<f64>,
    /// Integrator step dt in s.
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    #[arg(long, value_name = "NAME", help = format!(
        "Integrator: {} (ROS2 for the smooth laws, the sliding solution for SMC)", either(Integrator::NAMES)
    ))]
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
    /// The config file (or the paper's scenario) with the overrides applied, validated.
    pub fn scenario(&self) -> Result<Scenario, String> {
        let mut s = match &self.config {
            Some(path) => {
                Scenario::from_json(&files::read(path)?).map_err(|e| format!("{}: {e}", path.display()))?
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
                .map_err(|_| format!("--integrator {name}: choose {}", either(Integrator::NAMES)))?;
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

/// The schemes `names` calls, in that order; every scheme when there are none.
pub fn parse_schemes(names: &[String]) -> Result<Vec<Scheme>, String> {
    if names.is_empty() {
        return Ok(Scheme::ALL.to_vec());
    }
    names
        .iter()
        .map(|n| {
            Scheme::from_name(n).ok_or_else(|| {
                format!(
                    "--scheme {n}: unknown scheme; choose from {}",
                    Scheme::ALL.map(Scheme::name).join(", ")
                )
            })
        })
        .collect()
}

/// "a", "a or b", "a, b or c".
fn either(names: &[&str]) -> String {
    match names {
        [rest @ .., last] if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.concat(),
    }
}

/// What `els ensemble` does, as its help's first line.
const ENSEMBLE_ABOUT: &str = "Run every scheme over an ensemble of members (noise seeds and perturbed \
     parameters); write runs.csv, bands-<scheme>.csv and summary.txt";

/// `els ensemble --help`: what it does, and what a band file holds.
fn ensemble_long_about() -> String {
    format!(
        "{ENSEMBLE_ABOUT}.\n\n\
         bands-<scheme>.csv holds, per output point, the runs still going (n) and the min, \
         5/25/50/75/95 % quantiles and max of q, e1 and τ per degree of freedom: exact up to \
         {EXACT_MAX} members, P² estimates above."
    )
}

/// `--vary`'s help, with the points an axis takes and the fractions of the derived
/// initial-error axis.
fn vary_help() -> String {
    format!(
        "A field to vary (once or twice): PATH=FROM:TO:N, or PATH=FROM:TO:N:log for log \
         spacing; PATH as `els scenario` prints it, one element of a per-DOF field as \
         task.q0[0] (without an index every element); N from {} to {}. PATH {ERROR_FRACTION} \
         (FROM, TO from {} to {}) sets q0 instead so that the initial error, in the \
         scenario's direction, is that fraction of its bound κ in its largest DOF: q0 = \
         q_d(0) + (f / r) e, e the scenario's q0 - q_d(0), r = max_i |e_i| / κ_i with the \
         cell's κ = κ_c - κ_d. Example: --vary actuator.tau_m[0]=5:40:32 --vary \
         task.delta=0.05:2:32:log",
        POINTS.start(),
        POINTS.end(),
        ERROR_FRACTIONS.start(),
        ERROR_FRACTIONS.end()
    )
}
