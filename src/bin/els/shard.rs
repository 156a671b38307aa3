//! Sharding: `--shard I/N` (or `--shard auto` from a job array's variables, or
//! `--shard-index K --shards N` from 0) runs the I-th of N contiguous slices of an
//! ensemble's members or a sweep's cells and writes shard.json beside its partial
//! files; `els merge` reads the manifests back, checks that they are the shards of
//! one run, each of 1..N once, and hands each shard's slice to its family to join.

use std::ops::Range;
use std::path::{Path, PathBuf};

use els_playground::Scenario;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::cli::Sharding;
use crate::files::{about, read, write};
use crate::job_array::{self, Job};

/// shard.json, beside a shard's partial files: which shard of how many, of which
/// definition, and for `--shard auto` what the job system said.
#[derive(Serialize, Deserialize)]
struct Manifest {
    command: String,
    shard: u64,
    of: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    job: Option<Job>,
    definition: serde_json::Value,
}

/// One shard: the `i`-th (from 1) of `n`, and under `--shard auto` the job
/// system's variables it was read from.
pub struct Shard {
    pub i: u64,
    pub n: u64,
    pub job: Option<Job>,
}

/// The shard the flags name against `work` items (`what`), None without any;
/// `var` reads the job system's variables for `--shard auto`.
pub fn pick(
    flags: &Sharding,
    var: impl Fn(&str) -> Option<String>,
    work: u64,
    what: &str,
) -> Result<Option<Shard>, String> {
    let more = |flag: String, n: u64| format!("{flag}: N = {n} is more than the {work} {what}");
    if flags.shards == Some(0) {
        return Err("--shards 0: the count of shards must be at least 1".into());
    }
    let shard = match (flags.shard.as_deref(), flags.shard_index, flags.shards) {
        (None, None, None) => return Ok(None),
        (Some(_), Some(k), _) => return Err(format!("--shard-index {k}: give it or --shard, not both")),
        (None, None, Some(n)) => {
            return Err(format!("--shards {n}: goes with --shard auto or --shard-index K"))
        }
        (None, Some(k), None) => return Err(format!("--shard-index {k}: give the count with --shards N")),
        (None, Some(k), Some(n)) if k >= n => {
            return Err(format!(
                "--shard-index {k}: must be below --shards {n} (it counts from 0)"
            ))
        }
        (None, Some(_), Some(n)) if n > work => return Err(more(format!("--shards {n}"), n)),
        (None, Some(k), Some(n)) => Shard {
            i: k + 1,
            n,
            job: None,
        },
        (Some("auto"), None, shards) => {
            let found = job_array::find(var, shards).map_err(|e| format!("--shard auto: {e}"))?;
            if found.n > work {
                return Err(more(format!("--shard auto ({})", found.count_from), found.n));
            }
            Shard {
                i: found.i,
                n: found.n,
                job: Some(found.job),
            }
        }
        (Some(text), None, Some(n)) => {
            return Err(format!(
                "--shards {n}: goes with --shard auto or --shard-index K, not with --shard {text}"
            ))
        }
        (Some(text), None, None) => {
            let (i, n) = parse_shard(text, work, what)?;
            Shard { i, n, job: None }
        }
    };
    Ok(Some(shard))
}

/// `--shard I/N` against `work` items (`what`): I and N.
fn parse_shard(text: &str, work: u64, what: &str) -> Result<(u64, u64), String> {
    let parsed = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse::<u64>().ok()?, n.trim().parse::<u64>().ok()?)));
    match parsed {
        Some((i, n)) if 1 <= i && i <= n && n <= work => Ok((i, n)),
        Some((_, n)) if n > work => Err(format!("--shard {text}: N = {n} is more than the {work} {what}")),
        _ => Err(format!("--shard {text}: write I/N with 1 ≤ I ≤ N, or auto")),
    }
}

/// The I-th of N contiguous slices of `len` items.
pub fn slice(i: u64, n: u64, len: u64) -> Range<u64> {
    (i - 1) * len / n..i * len / n
}

/// Writes shard.json into `out`: `shard` of `command` under `definition`.
pub fn write_manifest(
    out: &Path,
    command: &str,
    shard: &Shard,
    definition: &impl Serialize,
) -> Result<(), String> {
    let manifest = Manifest {
        command: command.into(),
        shard: shard.i,
        of: shard.n,
        job: shard.job.clone(),
        definition: serde_json::to_value(definition).expect("a definition serialises"),
    };
    let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
    write(&out.join("shard.json"), &text)
}

/// A scenario as a definition keeps it, checked again when read.
pub fn read_scenario(tree: &serde_json::Value) -> Result<Scenario, String> {
    let s: Scenario = serde_json::from_value(tree.clone()).map_err(|e| format!("scenario: {e}"))?;
    s.validate().map_err(|e| e.to_string())?;
    Ok(s)
}

/// The shards of one run, read from their folders: the command and definition
/// they share, and each shard's folder, shards 1 to N in order.
pub struct Shards {
    pub command: String,
    pub of: u64,
    definition: serde_json::Value,
    dirs: Vec<PathBuf>,
}

impl Shards {
    /// The manifests in `dirs` (in any order), checked to be of one run and to
    /// hold each of shards 1 to N once.
    pub fn read(dirs: &[PathBuf]) -> Result<Shards, String> {
        let mut shards = Vec::new();
        for dir in dirs {
            let path = dir.join("shard.json");
            let manifest: Manifest = serde_json::from_str(&read(&path)?)
                .map_err(|e| about(&path, format!("not a shard manifest: {e}")))?;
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
        Ok(Shards {
            command,
            of,
            definition,
            dirs: shards.into_iter().map(|(_, dir)| dir.clone()).collect(),
        })
    }

    /// The definition the shards share, as its family reads it.
    pub fn definition<T: DeserializeOwned>(&self) -> Result<T, String> {
        serde_json::from_value(self.definition.clone()).map_err(|e| e.to_string())
    }

    /// Each shard's slice of `len` items, with its folder, in order.
    pub fn slices(&self, len: u64) -> impl Iterator<Item = (Range<u64>, &Path)> {
        (1..=self.of)
            .zip(&self.dirs)
            .map(move |(i, dir)| (slice(i, self.of, len), dir.as_path()))
    }
}
