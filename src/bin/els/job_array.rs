//! `--shard auto`: which shard this process is, read from the array index (and
//! count) that the job system which started it sets in its environment. A pure
//! function of the variables, so that any set of them can be tried without a job
//! system.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// What a shard read from its job system, as its shard.json records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// The job system (or systems, when more than one agreed).
    pub system: String,
    /// Every variable read, with its value.
    pub variables: BTreeMap<String, String>,
}

/// The shard a job system's variables name: shard `i` (from 1) of `n`, where the
/// count came from (a variable or `--shards`) and what was read.
#[derive(Debug, PartialEq)]
pub struct Found {
    pub i: u64,
    pub n: u64,
    pub count_from: String,
    pub job: Job,
}

/// A job system whose index counts from a fixed base, with its count in a
/// variable or, when it gives none, in `--shards`.
struct Convention {
    system: &'static str,
    index: &'static str,
    base: u64,
    count: Option<&'static str>,
}

const SLURM: &str = "Slurm job array";
const SLURM_ID: &str = "SLURM_ARRAY_TASK_ID";
const SLURM_MIN: &str = "SLURM_ARRAY_TASK_MIN";
const SLURM_MAX: &str = "SLURM_ARRAY_TASK_MAX";
const SLURM_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
const SLURM_STEP: &str = "SLURM_ARRAY_TASK_STEP";

const CONVENTIONS: [Convention; 4] = [
    Convention {
        system: "Kubernetes Indexed Job",
        index: "JOB_COMPLETION_INDEX",
        base: 0,
        count: None,
    },
    Convention {
        system: "AWS Batch array job",
        index: "AWS_BATCH_JOB_ARRAY_INDEX",
        base: 0,
        count: Some("AWS_BATCH_JOB_ARRAY_SIZE"),
    },
    Convention {
        system: "Google Cloud Batch",
        index: "BATCH_TASK_INDEX",
        base: 0,
        count: Some("BATCH_TASK_COUNT"),
    },
    Convention {
        system: "GNU parallel",
        index: "PARALLEL_SEQ",
        base: 1,
        count: None,
    },
];

/// The process's environment variable `name`, if set (not UTF-8: lossily, so
/// that it is refused as not a number).
pub fn env_var(name: &str) -> Option<String> {
    std::env::var_os(name).map(|v| v.to_string_lossy().into_owned())
}

/// The shard that the job system's variables (`var`) name; `shards` is
/// `--shards N`, the count for a system that gives none. Every index variable is
/// looked at: none set is an error, and so is more than one set unless they all
/// name the same shard.
pub fn find(var: impl Fn(&str) -> Option<String>, shards: Option<u64>) -> Result<Found, String> {
    let mut found = Vec::new();
    if let Some(id) = var(SLURM_ID) {
        found.push((SLURM_ID, slurm(&var, id, shards)));
    }
    for c in &CONVENTIONS {
        if let Some(index) = var(c.index) {
            found.push((c.index, c.read(&var, index, shards)));
        }
    }
    let looked_for = || {
        std::iter::once(SLURM_ID)
            .chain(CONVENTIONS.iter().map(|c| c.index))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if found.len() > 1 {
        return agree(found, looked_for());
    }
    match found.pop() {
        Some((_, one)) => one,
        None => Err(format!(
            "no job system's array index is set (looked for {}); outside a job array write --shard I/N, or --shard-index K --shards N with K from 0",
            looked_for()
        )),
    }
}

/// Several job systems' indices: one shard when they all name the same one.
fn agree(found: Vec<(&str, Result<Found, String>)>, looked_for: String) -> Result<Found, String> {
    let oks: Vec<&Found> = found.iter().filter_map(|(_, f)| f.as_ref().ok()).collect();
    match oks.first().copied() {
        Some(first) if oks.len() == found.len() && oks.iter().all(|f| (f.i, f.n) == (first.i, first.n)) => {
            Ok(Found {
                i: first.i,
                n: first.n,
                count_from: first.count_from.clone(),
                job: Job {
                    system: oks
                        .iter()
                        .map(|f| f.job.system.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                    variables: oks.iter().flat_map(|f| f.job.variables.clone()).collect(),
                },
            })
        }
        _ => {
            let said: Vec<String> = found
                .iter()
                .map(|(name, f)| match f {
                    Ok(f) => format!("{name} ({}: shard {}/{})", f.job.system, f.i, f.n),
                    Err(e) => format!("{name} ({e})"),
                })
                .collect();
            Err(format!(
                "the indices of more than one job system are set and do not name one shard: {}; looked for {looked_for}; write --shard I/N, or --shard-index K --shards N, instead",
                said.join(", ")
            ))
        }
    }
}

impl Convention {
    fn read(
        &self,
        var: &impl Fn(&str) -> Option<String>,
        index: String,
        shards: Option<u64>,
    ) -> Result<Found, String> {
        let mut read = BTreeMap::new();
        let k = number(self.index, &index)?;
        read.insert(self.index.to_string(), index);
        let count = match self.count.and_then(|name| Some((name, var(name)?))) {
            Some((name, text)) => {
                let n = number(name, &text)?;
                read.insert(name.to_string(), text);
                (format!("{name} = {n}"), n)
            }
            None => match (self.count, shards) {
                (_, Some(n)) => (format!("--shards {n}"), n),
                (None, None) => {
                    return Err(format!(
                        "{} comes without a count of the tasks ({}): add --shards N",
                        self.index, self.system
                    ))
                }
                (Some(name), None) => return Err(format!("{name} is not set: add --shards N")),
            },
        };
        settle(self.system, (self.index, k, self.base), count, shards, read)
    }
}

/// A Slurm array task: its shard is its index from the array's first,
/// SLURM_ARRAY_TASK_MIN, of the array's count (or MIN to MAX), the step 1.
fn slurm(var: &impl Fn(&str) -> Option<String>, id: String, shards: Option<u64>) -> Result<Found, String> {
    let mut read = BTreeMap::new();
    let id_n = number(SLURM_ID, &id)?;
    read.insert(SLURM_ID.to_string(), id);
    let mut get = |name: &str| -> Result<Option<u64>, String> {
        let Some(text) = var(name) else { return Ok(None) };
        let n = number(name, &text)?;
        read.insert(name.to_string(), text);
        Ok(Some(n))
    };
    if let Some(step) = get(SLURM_STEP)?.filter(|&s| s != 1) {
        return Err(format!(
            "{SLURM_STEP} = {step}: the array's step must be 1 (--array=MIN-MAX), so that its tasks are the shards in turn"
        ));
    }
    let min = get(SLURM_MIN)?.ok_or_else(|| {
        format!("{SLURM_MIN} is not set (the array's first index, from which its shards count)")
    })?;
    let (count, max) = (get(SLURM_COUNT)?, get(SLURM_MAX)?);
    let span = match max {
        Some(max) if max < min => return Err(format!("{SLURM_MAX} = {max} is below {SLURM_MIN} = {min}")),
        Some(max) => Some(((max - min).saturating_add(1), max)),
        None => None,
    };
    let count = match (count, span) {
        (Some(n), Some((span, max))) if n != span => {
            return Err(format!(
                "{SLURM_COUNT} = {n}, but {SLURM_MIN} = {min} to {SLURM_MAX} = {max} holds {span} indices: write the array as one range, --array=MIN-MAX"
            ))
        }
        (Some(n), _) => (format!("{SLURM_COUNT} = {n}"), n),
        (None, Some((span, max))) => (format!("{SLURM_MIN} = {min} to {SLURM_MAX} = {max}"), span),
        (None, None) => return Err(format!("neither {SLURM_COUNT} nor {SLURM_MAX} is set")),
    };
    settle(SLURM, (SLURM_ID, id_n, min), count, shards, read)
}

/// The shard of the task whose variable `index` is `k`, in an array whose
/// indices start at `base`, of `n` tasks (as `count_from` says), checked against
/// `--shards`.
fn settle(
    system: &str,
    (index, k, base): (&str, u64, u64),
    (count_from, n): (String, u64),
    shards: Option<u64>,
    variables: BTreeMap<String, String>,
) -> Result<Found, String> {
    if n == 0 {
        return Err(format!("{count_from}: a job array has at least 1 task"));
    }
    if let Some(s) = shards.filter(|&s| s != n) {
        return Err(format!("--shards {s}, but {count_from}"));
    }
    if k < base || k - base >= n {
        return Err(format!(
            "{index} = {k} is outside the array: {n} tasks ({count_from}), indices from {base}"
        ));
    }
    Ok(Found {
        i: k - base + 1,
        n,
        count_from,
        job: Job {
            system: system.into(),
            variables,
        },
    })
}

/// The value of variable `name`, a whole number.
fn number(name: &str, text: &str) -> Result<u64, String> {
    text.parse()
        .map_err(|_| format!("{name} = {text:?} is not a whole number ≥ 0"))
}
