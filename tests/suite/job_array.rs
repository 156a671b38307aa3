//! `els sweep` and `els ensemble` sharded by a job array (`--shard auto`, and
//! `--shard-index K --shards N`): each job system's variables, run as it starts the
//! command, and the merges equal to the unsharded run.
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

use super::cli::{files, temp_dir};

/// `els args` with only PATH and `vars` in its environment, as a job system
/// starts it (whatever started the test sets nothing els reads).
fn els_in(vars: &[(&str, String)], args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_els"))
        .args(args)
        .env_clear()
        .env("PATH", std::env::var_os("PATH").unwrap_or_default())
        .envs(vars.iter().map(|(k, v)| (k, v)))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// A small sweep of 3 cells, to run as 3 shards.
const SMALL_SWEEP: [&str; 11] = [
    "sweep",
    "--config",
    "scenarios/kappa-c.json",
    "--tf",
    "0.2",
    "--vary",
    "task.delta=0.1:1:3",
    "--scheme",
    "damwooc",
    "--metric",
    "iae",
];

/// The variables and the flags of task k (from 0) of an array of 3 tasks.
type Task = fn(u64) -> (Vec<(&'static str, String)>, Vec<String>);

/// Runs `args` as 3 shards, task k with `task(k)`'s variables and flags, and
/// merges them (given in reverse): with `--shard auto` when `system` names the job
/// system, whose variables each shard.json records, else with the flags alone
/// and no record; returns the merged folder and the shards'.
fn run_as_array(
    name: &str,
    args: &[&str],
    task: Task,
    system: Option<&str>,
) -> (std::path::PathBuf, Vec<std::path::PathBuf>) {
    let dirs: Vec<_> = (0..3).map(|k| temp_dir(&format!("{name}-task{k}"))).collect();
    for (k, dir) in (0..).zip(&dirs) {
        let (vars, flags) = task(k);
        let mut all = args.to_vec();
        all.extend(flags.iter().map(String::as_str));
        if system.is_some() {
            all.extend(["--shard", "auto"]);
        }
        all.extend(["--out", dir.to_str().unwrap()]);
        let out = els_in(&vars, &all);
        assert!(
            out.status.success(),
            "{name}, task {k}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let manifest: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("shard.json")).unwrap()).unwrap();
        assert_eq!(manifest["shard"], k + 1, "{name}");
        assert_eq!(manifest["of"], 3, "{name}");
        let recorded = match system {
            Some(system) => serde_json::json!({
                "system": system,
                "variables": vars.iter().cloned().collect::<std::collections::BTreeMap<_, _>>(),
            }),
            None => serde_json::Value::Null,
        };
        assert_eq!(manifest["job"], recorded, "{name}");
    }
    let merged = temp_dir(&format!("{name}-merged"));
    let mut all = vec!["merge", "--out", merged.to_str().unwrap()];
    all.extend(dirs.iter().rev().map(|d| d.to_str().unwrap()));
    let out = els_in(&[], &all);
    assert!(
        out.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (merged, dirs)
}

#[test]
fn shard_auto_reads_each_job_systems_array_and_the_shards_merge_to_the_same_bytes() {
    let whole = temp_dir("auto-whole");
    let mut all = SMALL_SWEEP.to_vec();
    all.extend(["--out", whole.to_str().unwrap()]);
    let out = els_in(&[], &all);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let arrays: [(&str, Task, Option<&str>); 9] = [
        (
            "slurm-from-0",
            |k| {
                let vars = vec![
                    ("SLURM_ARRAY_TASK_ID", k.to_string()),
                    ("SLURM_ARRAY_TASK_MIN", "0".into()),
                    ("SLURM_ARRAY_TASK_MAX", "2".into()),
                    ("SLURM_ARRAY_TASK_COUNT", "3".into()),
                    ("SLURM_ARRAY_TASK_STEP", "1".into()),
                ];
                (vars, vec![])
            },
            Some("Slurm job array"),
        ),
        (
            "slurm-from-1-without-count",
            |k| {
                let vars = vec![
                    ("SLURM_ARRAY_TASK_ID", (k + 1).to_string()),
                    ("SLURM_ARRAY_TASK_MIN", "1".into()),
                    ("SLURM_ARRAY_TASK_MAX", "3".into()),
                ];
                (vars, vec![])
            },
            Some("Slurm job array"),
        ),
        (
            "slurm-from-5-without-max",
            |k| {
                let vars = vec![
                    ("SLURM_ARRAY_TASK_ID", (k + 5).to_string()),
                    ("SLURM_ARRAY_TASK_MIN", "5".into()),
                    ("SLURM_ARRAY_TASK_COUNT", "3".into()),
                ];
                (vars, vec![])
            },
            Some("Slurm job array"),
        ),
        (
            "kubernetes",
            |k| {
                (
                    vec![("JOB_COMPLETION_INDEX", k.to_string())],
                    vec!["--shards".into(), "3".into()],
                )
            },
            Some("Kubernetes Indexed Job"),
        ),
        (
            "aws-batch",
            |k| {
                let vars = vec![
                    ("AWS_BATCH_JOB_ARRAY_INDEX", k.to_string()),
                    ("AWS_BATCH_JOB_ARRAY_SIZE", "3".into()),
                ];
                (vars, vec![])
            },
            Some("AWS Batch array job"),
        ),
        (
            "google-batch",
            |k| {
                let vars = vec![
                    ("BATCH_TASK_INDEX", k.to_string()),
                    ("BATCH_TASK_COUNT", "3".into()),
                ];
                (vars, vec![])
            },
            Some("Google Cloud Batch"),
        ),
        (
            "gnu-parallel",
            |k| {
                (
                    vec![("PARALLEL_SEQ", (k + 1).to_string())],
                    vec!["--shards".into(), "3".into()],
                )
            },
            Some("GNU parallel"),
        ),
        (
            "kubernetes-and-parallel-agreeing",
            |k| {
                let vars = vec![
                    ("JOB_COMPLETION_INDEX", k.to_string()),
                    ("PARALLEL_SEQ", (k + 1).to_string()),
                ];
                (vars, vec!["--shards".into(), "3".into()])
            },
            Some("Kubernetes Indexed Job, GNU parallel"),
        ),
        (
            "htcondor-process",
            |k| {
                (
                    vec![],
                    vec![
                        "--shard-index".into(),
                        k.to_string(),
                        "--shards".into(),
                        "3".into(),
                    ],
                )
            },
            None,
        ),
    ];
    let mut slurm_shards = Vec::new();
    for (name, task, system) in arrays {
        let (merged, dirs) = run_as_array(&format!("auto-{name}"), &SMALL_SWEEP, task, system);
        assert!(
            files(&merged) == files(&whole),
            "{name}: the merge differs from the unsharded run"
        );
        if slurm_shards.is_empty() {
            slurm_shards = dirs;
        }
    }
    // An ensemble reads them the same way.
    let ensemble = ["ensemble", "--tf", "0.2", "--seeds", "3", "--scheme", "direct"];
    let whole = temp_dir("auto-ensemble-whole");
    let mut all = ensemble.to_vec();
    all.extend(["--out", whole.to_str().unwrap()]);
    assert!(els_in(&[], &all).status.success());
    let (merged, _) = run_as_array("auto-ensemble", &ensemble, arrays[1].1, Some("Slurm job array"));
    assert!(
        files(&merged) == files(&whole),
        "the ensemble's merge differs from the unsharded run"
    );
    // An auto shard of another run (2 seeds a cell) in place of shard 2 is refused.
    let other = temp_dir("auto-other");
    let (vars, _) = arrays[0].1(1);
    let mut all = SMALL_SWEEP.to_vec();
    all.extend([
        "--seeds",
        "2",
        "--shard",
        "auto",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(els_in(&vars, &all).status.success());
    let merged = temp_dir("auto-other-merged");
    let mut all = vec!["merge", "--out", merged.to_str().unwrap()];
    all.extend([&slurm_shards[0], &other, &slurm_shards[2]].map(|d| d.to_str().unwrap()));
    let out = els_in(&[], &all);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("are shards of different runs"));
}

#[test]
fn shard_auto_refuses_variables_that_name_no_one_shard_naming_them() {
    let dir = temp_dir("auto-bad");
    let slurm = |id: &'static str, min: &'static str, count: &'static str, max: &'static str| {
        [
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_MIN", min),
            ("SLURM_ARRAY_TASK_COUNT", count),
            ("SLURM_ARRAY_TASK_MAX", max),
        ]
        .into_iter()
        .filter(|(_, v)| !v.is_empty())
        .collect::<Vec<_>>()
    };
    let auto: &[&str] = &["--shard", "auto"];
    for (vars, flags, message) in [
        (
            vec![("SLURM_JOB_ID", "7")],
            auto,
            "--shard auto: no job system's array index is set (looked for SLURM_ARRAY_TASK_ID, \
             JOB_COMPLETION_INDEX, AWS_BATCH_JOB_ARRAY_INDEX, BATCH_TASK_INDEX, PARALLEL_SEQ); outside \
             a job array write --shard I/N, or --shard-index K --shards N with K from 0",
        ),
        (
            [slurm("0", "0", "3", "2"), vec![("PARALLEL_SEQ", "2")]].concat(),
            &["--shard", "auto", "--shards", "3"],
            "--shard auto: the indices of more than one job system are set and do not name one shard: \
             SLURM_ARRAY_TASK_ID (Slurm job array: shard 1/3), PARALLEL_SEQ (GNU parallel: shard 2/3); \
             looked for SLURM_ARRAY_TASK_ID,",
        ),
        (
            [slurm("0", "0", "3", "2"), vec![("JOB_COMPLETION_INDEX", "0")]].concat(),
            auto,
            "SLURM_ARRAY_TASK_ID (Slurm job array: shard 1/3), JOB_COMPLETION_INDEX (JOB_COMPLETION_INDEX \
             comes without a count of the tasks (Kubernetes Indexed Job): add --shards N)",
        ),
        (
            [slurm("0", "0", "2", "2"), vec![("SLURM_ARRAY_TASK_STEP", "2")]].concat(),
            auto,
            "--shard auto: SLURM_ARRAY_TASK_STEP = 2: the array's step must be 1 (--array=MIN-MAX)",
        ),
        (
            slurm("1", "", "3", ""),
            auto,
            "--shard auto: SLURM_ARRAY_TASK_MIN is not set (the array's first index, from which its shards count)",
        ),
        (
            slurm("1", "0", "", ""),
            auto,
            "--shard auto: neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX is set",
        ),
        (
            slurm("1", "0", "2", "4"),
            auto,
            "--shard auto: SLURM_ARRAY_TASK_COUNT = 2, but SLURM_ARRAY_TASK_MIN = 0 to SLURM_ARRAY_TASK_MAX \
             = 4 holds 5 indices: write the array as one range, --array=MIN-MAX",
        ),
        (
            slurm("1", "2", "", "1"),
            auto,
            "--shard auto: SLURM_ARRAY_TASK_MAX = 1 is below SLURM_ARRAY_TASK_MIN = 2",
        ),
        (
            slurm("0", "1", "", "3"),
            auto,
            "--shard auto: SLURM_ARRAY_TASK_ID = 0 is outside the array: 3 tasks (SLURM_ARRAY_TASK_MIN = 1 \
             to SLURM_ARRAY_TASK_MAX = 3), indices from 1",
        ),
        (
            slurm("4", "1", "3", ""),
            auto,
            "--shard auto: SLURM_ARRAY_TASK_ID = 4 is outside the array: 3 tasks (SLURM_ARRAY_TASK_COUNT = 3), \
             indices from 1",
        ),
        (
            slurm("1", "1", "3", ""),
            &["--shard", "auto", "--shards", "2"],
            "--shard auto: --shards 2, but SLURM_ARRAY_TASK_COUNT = 3",
        ),
        (
            vec![("JOB_COMPLETION_INDEX", "1")],
            auto,
            "--shard auto: JOB_COMPLETION_INDEX comes without a count of the tasks (Kubernetes Indexed Job): \
             add --shards N",
        ),
        (
            vec![("JOB_COMPLETION_INDEX", "3")],
            &["--shard", "auto", "--shards", "3"],
            "--shard auto: JOB_COMPLETION_INDEX = 3 is outside the array: 3 tasks (--shards 3), indices from 0",
        ),
        (
            vec![("JOB_COMPLETION_INDEX", "-1")],
            &["--shard", "auto", "--shards", "3"],
            "--shard auto: JOB_COMPLETION_INDEX = \"-1\" is not a whole number ≥ 0",
        ),
        (
            vec![("PARALLEL_SEQ", "0")],
            &["--shard", "auto", "--shards", "3"],
            "--shard auto: PARALLEL_SEQ = 0 is outside the array: 3 tasks (--shards 3), indices from 1",
        ),
        (
            vec![("BATCH_TASK_INDEX", "0"), ("BATCH_TASK_COUNT", "three")],
            auto,
            "--shard auto: BATCH_TASK_COUNT = \"three\" is not a whole number ≥ 0",
        ),
        (
            vec![("BATCH_TASK_INDEX", "0")],
            auto,
            "--shard auto: BATCH_TASK_COUNT is not set: add --shards N",
        ),
        (
            vec![("AWS_BATCH_JOB_ARRAY_INDEX", "0"), ("AWS_BATCH_JOB_ARRAY_SIZE", "0")],
            auto,
            "--shard auto: AWS_BATCH_JOB_ARRAY_SIZE = 0: a job array has at least 1 task",
        ),
        (
            vec![("AWS_BATCH_JOB_ARRAY_INDEX", "0"), ("AWS_BATCH_JOB_ARRAY_SIZE", "4")],
            auto,
            "--shard auto (AWS_BATCH_JOB_ARRAY_SIZE = 4): N = 4 is more than the 3 cells",
        ),
        (
            vec![],
            &["--shard", "auto", "--shards", "0"],
            "--shards 0: the count of shards must be at least 1",
        ),
        (
            vec![],
            &["--shard-index", "3", "--shards", "3"],
            "--shard-index 3: must be below --shards 3 (it counts from 0)",
        ),
        (
            vec![],
            &["--shard-index", "0", "--shards", "4"],
            "--shards 4: N = 4 is more than the 3 cells",
        ),
        (
            vec![],
            &["--shard-index", "1"],
            "--shard-index 1: give the count with --shards N",
        ),
        (
            vec![],
            &["--shard-index", "1", "--shard", "2/3"],
            "--shard-index 1: give it or --shard, not both",
        ),
        (
            vec![],
            &["--shards", "3"],
            "--shards 3: goes with --shard auto or --shard-index K",
        ),
        (
            vec![],
            &["--shard", "1/3", "--shards", "3"],
            "--shards 3: goes with --shard auto or --shard-index K, not with --shard 1/3",
        ),
    ] {
        let vars: Vec<(&str, String)> = vars.iter().map(|&(k, v)| (k, v.to_string())).collect();
        let mut all = SMALL_SWEEP.to_vec();
        all.extend(flags);
        all.extend(["--out", dir.to_str().unwrap()]);
        let bad = els_in(&vars, &all);
        assert_eq!(bad.status.code(), Some(2), "{vars:?} {flags:?}");
        let stderr = String::from_utf8_lossy(&bad.stderr);
        assert!(stderr.contains(message), "{vars:?} {flags:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
    assert!(!dir.exists(), "a refused shard writes nothing");
}
