//! `els ensemble`: every scheme over an ensemble's members on every core, a batch
//! of members at a time, written as runs.csv, per-scheme bands and a summary; as
//! one shard of the members, or joined from the shards by `els merge`.

use std::io::IsTerminal;
use std::ops::Range;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use els_playground::ensemble::perturb::MAX_MEMBERS;
use els_playground::ensemble::{
    runs_csv, summary, BandGrid, BandTrace, Bands, Definition, DefinitionError, Ensemble, Member, RunLine,
};
use els_playground::{simulate, Scheme};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cli::{parse_schemes, EnsembleArgs};
use crate::files::{about, create, read, read_bytes, say, write, Appender};
use crate::interrupt::{catch_interrupt, in_order, interrupted};
use crate::job_array::env_var;
use crate::shard::{pick, read_scenario, slice, write_manifest, Shard, Shards};

/// The command a shard manifest names for an ensemble.
pub const COMMAND: &str = "ensemble";

/// Members drawn and run at a time: the memory in flight is their band signals.
const MEMBERS_PER_BATCH: u64 = 64;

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

/// An ensemble's lines (scheme by scheme, members in order) and, when Ctrl-C
/// stopped it, the end of the members that finished (every scheme's run of
/// members `range.start..end`, and nothing of the members after).
struct EnsembleRuns {
    lines: Vec<RunLine>,
    interrupted_at: Option<u64>,
}

/// `els ensemble`: the whole ensemble, or with `--shard` one slice of its members;
/// exit code 130 when Ctrl-C stopped it.
pub fn ensemble(args: &EnsembleArgs) -> Result<ExitCode, String> {
    let seeds = args.seeds;
    if !(1..=MAX_MEMBERS).contains(&seeds) {
        return Err(format!("--seeds {seeds}: must be between 1 and {MAX_MEMBERS}"));
    }
    let spec = EnsembleSpec {
        scenario: serde_json::to_value(args.setup.scenario()?).expect("a scenario serialises"),
        definition: Definition {
            seeds,
            first_seed: args.first_seed,
            fixed_seed: args.fixed_seed,
            perturb: args.perturb.clone(),
            draw_seed: args.draw_seed,
        },
        schemes: args.schemes.clone(),
    };
    let (def, schemes) = spec.build()?;
    let shard = pick(&args.sharding, env_var, def.size(), "members")?;
    let out = &args.out;
    create(out)?;
    catch_interrupt()?;
    let start = Instant::now();
    let (runs, exact) = match &shard {
        Some(shard) => run_shard(out, &spec, &def, &schemes, shard)?,
        None => run_whole(out, &spec, &def, &schemes)?,
    };
    say(&format!(
        "simulated {} runs in {:.1} s wall time on {} threads; bands: {}; wrote {}\n",
        runs.lines.len(),
        start.elapsed().as_secs_f64(),
        rayon::current_num_threads(),
        if exact { "exact quantiles" } else { "P² estimates" },
        out.display()
    ))?;
    let Some(end) = runs.interrupted_at else {
        return Ok(ExitCode::SUCCESS);
    };
    let first = shard.map_or(0, |s| slice(s.i, s.n, def.size()).start);
    eprintln!(
        "interrupted: wrote the runs of members {first} to {end} (exclusive) of the {} asked for",
        def.size()
    );
    Ok(ExitCode::from(130))
}

/// One shard: its manifest, its runs.csv and each scheme's band signals for
/// `els merge`; the runs, and whether the whole ensemble's bands are exact.
fn run_shard(
    out: &Path,
    spec: &EnsembleSpec,
    def: &Ensemble,
    schemes: &[Scheme],
    shard: &Shard,
) -> Result<(EnsembleRuns, bool), String> {
    write_manifest(out, COMMAND, shard, spec)?;
    let (i, n) = (shard.i, shard.n);
    let mut files = schemes
        .iter()
        .map(|&s| Appender::create(out.join(signals_file(s)), b""))
        .collect::<Result<Vec<_>, _>>()?;
    let mut bytes = Vec::new();
    let members = slice(i, n, def.size());
    let runs = run_members(def, schemes, members.clone(), |s, trace| {
        bytes.clear();
        trace.encode(&mut bytes);
        files[s].put(&bytes)
    })?;
    write(&out.join("runs.csv"), &runs_csv(&runs.lines))?;
    say(&format!("shard {i}/{n}: members {members:?}\n"))?;
    let exact = Bands::new(&BandGrid::of(def.base()), def.size()).is_exact();
    Ok((runs, exact))
}

/// The whole ensemble: its files, and its summary on stdout; the runs, and
/// whether every scheme's bands are exact.
fn run_whole(
    out: &Path,
    spec: &EnsembleSpec,
    def: &Ensemble,
    schemes: &[Scheme],
) -> Result<(EnsembleRuns, bool), String> {
    let grid = BandGrid::of(def.base());
    let mut bands: Vec<Bands> = schemes.iter().map(|_| Bands::new(&grid, def.size())).collect();
    let runs = run_members(def, schemes, 0..def.size(), |s, trace| {
        bands[s].add(trace);
        Ok(())
    })?;
    let mut summary = write_ensemble(out, spec, def, schemes, &runs_csv(&runs.lines), &bands)?;
    if let Some(end) = runs.interrupted_at {
        summary.insert_str(0, &format!("{}\n", interrupted_note(end, def.size())));
        write(&out.join("summary.txt"), &summary)?;
    }
    if !def.base().title.is_empty() {
        say(&format!("{}\n", def.base().title))?;
    }
    say(&summary)?;
    Ok((runs, bands.iter().all(Bands::is_exact)))
}

/// Every scheme over the members `range` of `def`, on every core, a batch of
/// members at a time; lines come back scheme by scheme, members in order, and
/// `keep` takes each run's band signals, each scheme's in member order. After
/// Ctrl-C no run starts: the members all of whose runs finished, from the first
/// on, are kept, and the runs of later members dropped.
fn run_members(
    def: &Ensemble,
    schemes: &[Scheme],
    range: Range<u64>,
    mut keep: impl FnMut(usize, &BandTrace) -> Result<(), String>,
) -> Result<EnsembleRuns, String> {
    let grid = BandGrid::of(def.base());
    let n = schemes.len();
    let mut lines: Vec<Vec<RunLine>> = vec![Vec::new(); n];
    let show = std::io::stderr().is_terminal();
    let mut interrupted_at = None;
    for start in range.clone().step_by(MEMBERS_PER_BATCH as usize) {
        if interrupted() {
            interrupted_at = Some(start);
            break;
        }
        let end = (start + MEMBERS_PER_BATCH).min(range.end);
        let runs = run_batch(def, schemes, &grid, start..end)?;
        let finished = start + (runs.len() / n) as u64;
        for (j, (line, trace)) in runs.into_iter().enumerate() {
            lines[j % n].push(line);
            keep(j % n, &trace)?;
        }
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

/// The runs of the members `batch`, member by member and each member's scheme by
/// scheme, with their band signals; after Ctrl-C only the members all of whose
/// runs finished, from the batch's first on.
fn run_batch(
    def: &Ensemble,
    schemes: &[Scheme],
    grid: &BandGrid,
    batch: Range<u64>,
) -> Result<Vec<(RunLine, BandTrace)>, String> {
    let members: Vec<Member> = batch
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
    runs.truncate(runs.len() / n * n);
    Ok(runs)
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
    let mut text = summary(runs).ok_or("runs.csv is not an ensemble's")?;
    if !def.perturbations().is_empty() || spec.definition.fixed_seed {
        text.insert_str(0, &format!("{}\n", def.describe()));
    }
    write(&out.join("summary.txt"), &text)?;
    Ok(text)
}

/// The file of one scheme's band signals in an ensemble shard.
fn signals_file(scheme: Scheme) -> String {
    format!("band-signals-{}.bin", scheme.name())
}

/// Joins the shards of one ensemble into the files of the run without --shard,
/// and prints its summary.
pub fn merge(out: &Path, shards: &Shards) -> Result<(), String> {
    let spec: EnsembleSpec = shards.definition()?;
    let (def, schemes) = spec.build()?;
    let grid = BandGrid::of(def.base());
    let mut bands: Vec<Bands> = schemes.iter().map(|_| Bands::new(&grid, def.size())).collect();
    let mut lines: Vec<String> = vec![String::new(); schemes.len()];
    let mut header = None;
    for (members, dir) in shards.slices(def.size()) {
        let runs = read(&dir.join("runs.csv"))?;
        let mut text = runs.lines();
        let head = text.next().unwrap_or_default().to_string();
        if *header.get_or_insert_with(|| head.clone()) != head {
            return Err(about(dir, "runs.csv has another header"));
        }
        let count = sort_lines(text, &schemes, &mut lines).map_err(|why| about(dir, why))?;
        for (s, &scheme) in schemes.iter().enumerate() {
            let traces = add_signals(&dir.join(signals_file(scheme)), &mut bands[s])?;
            let size = members.end - members.start;
            if count[s] != size || traces != count[s] {
                return Err(about(
                    dir,
                    format!(
                        "{}: {} lines and {traces} band signals for {size} members (an interrupted shard?)",
                        scheme.name(),
                        count[s],
                    ),
                ));
            }
        }
    }
    let runs = header.unwrap_or_default() + "\n" + &lines.concat();
    say(&write_ensemble(out, &spec, &def, &schemes, &runs, &bands)?)
}

/// Appends each of a shard's runs.csv lines (past its header) to its scheme's
/// text in `lines`; how many lines each scheme had.
fn sort_lines<'a>(
    text: impl Iterator<Item = &'a str>,
    schemes: &[Scheme],
    lines: &mut [String],
) -> Result<Vec<u64>, String> {
    let mut count = vec![0; schemes.len()];
    for line in text {
        let name = line.split(',').next().unwrap_or_default();
        let s = schemes
            .iter()
            .position(|s| s.name() == name)
            .ok_or_else(|| format!("runs.csv has a line of scheme {name:?}"))?;
        lines[s].push_str(line);
        lines[s].push('\n');
        count[s] += 1;
    }
    Ok(count)
}

/// Adds every run's band signals in the file `path` to `bands`; how many runs it held.
fn add_signals(path: &Path, bands: &mut Bands) -> Result<u64, String> {
    let bytes = read_bytes(path)?;
    let mut rest = &bytes[..];
    let mut traces = 0;
    while !rest.is_empty() {
        let trace = BandTrace::decode(&mut rest).ok_or_else(|| about(path, "ends inside a run"))?;
        bands.add(&trace);
        traces += 1;
    }
    Ok(traces)
}
