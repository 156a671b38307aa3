//! `els sweep`: one scheme over a map of one or two scenario fields on every
//! core, each cell checked before it runs, written as grid.csv (a batch of cells
//! at a time) and heatmap.svg; as one shard of the cells, or joined from the
//! shards by `els merge`.

use std::io::IsTerminal;
use std::ops::Range;
use std::path::Path;
use std::time::{Duration, Instant};

use els_playground::plot::{self, MapMark, Theme};
use els_playground::sweep::{Axis, Cell, Metric, NotAllowed, Sweep, SweepError};
use els_playground::Scheme;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cli::{parse_schemes, SweepArgs};
use crate::files::{about, create, read, say, write, Appender};
use crate::job_array::env_var;
use crate::shard::{pick, read_scenario, slice, write_manifest, Shards};

/// The command a shard manifest names for a sweep.
pub const COMMAND: &str = "sweep";

/// Cells run at a time, as runs: each batch's lines are written when it is done,
/// so an interrupted sweep keeps the cells it finished.
const RUNS_PER_BATCH: usize = 256;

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

/// `els sweep`: the whole map, or with `--shard` one slice of its cells.
pub fn sweep(args: &SweepArgs) -> Result<(), String> {
    let spec = SweepSpec {
        scenario: serde_json::to_value(args.setup.scenario()?).expect("a scenario serialises"),
        vary: args.vary.clone(),
        scheme: args.scheme.clone(),
        metric: args.metric.clone(),
        seeds: args.seeds,
        marks: args.marks.clone(),
    };
    let (sweep, scheme, marks) = spec.build()?;
    let shard = pick(&args.sharding, env_var, sweep.len() as u64, "cells")?;
    let out = &args.out;
    create(out)?;
    let start = Instant::now();
    let range = match &shard {
        Some(shard) => {
            write_manifest(out, COMMAND, shard, &spec)?;
            let r = slice(shard.i, shard.n, sweep.len() as u64);
            r.start as usize..r.end as usize
        }
        None => 0..sweep.len(),
    };
    let mut grid = Appender::create(out.join("grid.csv"), sweep.header().as_bytes())?;
    let cells = run_cells(&sweep, scheme, range.clone(), |batch| {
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
    say(&format!(
        "{}; wrote {}\n",
        ran(&sweep, scheme, &cells, start.elapsed()),
        out.display()
    ))
}

/// What stdout says of the cells run: how many ran to the end, how many were not
/// allowed, and how long the runs took.
fn ran(sweep: &Sweep, scheme: Scheme, cells: &[Cell], wall: Duration) -> String {
    let ran = cells.iter().filter(|c| c.ran == 1.0).count();
    let allowed = cells.iter().filter(|c| c.is_allowed()).count();
    format!(
        "{}: {ran} of {} cells ran to the end{}{}; simulated {} runs in {:.1} s wall time on {} threads",
        scheme.name(),
        cells.len(),
        if sweep.seeds > 1 { " on every seed" } else { "" },
        match cells.len() - allowed {
            0 => String::new(),
            n => format!(", {n} not allowed"),
        },
        allowed * sweep.seeds as usize,
        wall.as_secs_f64(),
        rayon::current_num_threads(),
    )
}

/// The cells `range` of `sweep` under `scheme`, each run as the library runs a
/// cell (checked first, a cell that fails kept as not allowed), on every core;
/// `done` takes each batch of cells in cell order.
fn run_cells(
    sweep: &Sweep,
    scheme: Scheme,
    range: Range<usize>,
    mut done: impl FnMut(&[Cell]) -> Result<(), String>,
) -> Result<Vec<Cell>, String> {
    // A batch holds about RUNS_PER_BATCH runs, and a cell for every thread.
    let per_batch = (RUNS_PER_BATCH / sweep.seeds as usize).max(rayon::current_num_threads());
    let show = std::io::stderr().is_terminal();
    let mut cells = Vec::with_capacity(range.len());
    for start in range.clone().step_by(per_batch) {
        let end = (start + per_batch).min(range.end);
        let batch: Vec<Cell> = (start..end)
            .into_par_iter()
            .map(|c| {
                sweep
                    .run_cell(c, scheme)
                    .map(|(cell, _)| cell)
                    .map_err(|e| format!("at {}, seed {}: {}", at(sweep, c), e.seed, e.error))
            })
            .collect::<Result<_, String>>()?;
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

/// Joins the shards of one sweep into the files of the run without --shard.
pub fn merge(out: &Path, shards: &Shards) -> Result<(), String> {
    let spec: SweepSpec = shards.definition()?;
    let (sweep, scheme, marks) = spec.build()?;
    let mut cells = Vec::with_capacity(sweep.len());
    for (range, dir) in shards.slices(sweep.len() as u64) {
        let range = range.start as usize..range.end as usize;
        cells.extend(read_cells(&sweep, range, dir)?);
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
    Ok(())
}

/// The cells `range` of `sweep` from the grid.csv of the shard in `dir`, each
/// line checked to be its cell and every cell of the range there.
fn read_cells(sweep: &Sweep, range: Range<usize>, dir: &Path) -> Result<Vec<Cell>, String> {
    let grid = read(&dir.join("grid.csv"))?;
    let mut text = grid.lines();
    if text.next().map(|h| format!("{h}\n")) != Some(sweep.header()) {
        return Err(about(dir, "grid.csv has another header"));
    }
    let mut cells = Vec::with_capacity(range.len());
    for (c, line) in (range.start..).zip(text) {
        let cell = sweep
            .parse_line(line)
            .filter(|cell| c < range.end && cell.values == sweep.point(c))
            .ok_or_else(|| about(dir, format!("grid.csv: {line:?} is not cell {c} of the sweep")))?;
        cells.push(cell);
    }
    if cells.len() != range.len() {
        return Err(about(
            dir,
            format!(
                "grid.csv has {} of its {} cells (an interrupted shard?)",
                cells.len(),
                range.len()
            ),
        ));
    }
    Ok(cells)
}
