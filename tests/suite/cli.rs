//! The `els` command line, run as a user would.
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

pub(crate) fn els(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_els"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

pub(crate) fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("els-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn run_writes_five_csvs_metrics_and_the_table() {
    let dir = temp_dir("run");
    let out = els(&[
        "run",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8(out.stdout).unwrap();
    for word in [
        "IAE e1,1",
        "MIAC τ2",
        "paper 0.782",
        "chattering",
        "settling",
        "constraint held",
        "smc",
        "iamwooc",
    ] {
        assert!(table.contains(word), "table lacks {word}:\n{table}");
    }
    let header = "t,q1,q2,qd1,qd2,e1_1,e1_2,e2_1,e2_2,chi1,chi2,tau_c1,tau_c2,tau1,tau2,taud1,taud2,theta_hat,zeta,n_zeta";
    for scheme in ["direct", "indirect", "smc", "damwooc", "iamwooc"] {
        let csv = std::fs::read_to_string(dir.join(format!("{scheme}.csv"))).unwrap();
        assert!(
            csv.starts_with(header),
            "{scheme}: {}",
            csv.lines().next().unwrap()
        );
        assert_eq!(
            csv.lines().count(),
            1 + 101,
            "{scheme}: header + t = 0, 0.01, …, 1"
        );
        let last = csv.lines().last().unwrap();
        let fields: Vec<&str> = last.split(',').collect();
        assert_eq!(fields[0], "1");
        if scheme == "smc" {
            assert!(
                fields[18].is_empty() && fields[19].is_empty(),
                "SMC leaves ζ and N(ζ) empty"
            );
        } else {
            assert!(fields[18].parse::<f64>().is_ok());
        }
    }
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    for scheme in ["direct", "indirect", "smc", "damwooc", "iamwooc"] {
        let m = &metrics[scheme];
        assert_eq!(m["status"], "ok");
        assert_eq!(m["t_end"], 1.0);
        for key in [
            "iae",
            "miac",
            "max_abs_e",
            "max_abs_q",
            "margin",
            "settling_time",
            "chattering",
            "saturation_fraction",
        ] {
            assert_eq!(m[key].as_array().map(Vec::len), Some(2), "{scheme}.{key}");
        }
        assert!(m["constraint_held"].is_boolean());
        for key in ["theta_hat_final", "theta_hat_peak", "zeta_final", "n_zeta_peak"] {
            assert_eq!(m[key].is_null(), scheme == "smc", "{scheme}.{key}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_without_config_is_paper_printed_and_reports_the_barrier() {
    let dir = temp_dir("pp");
    let out = els(&[
        "run",
        "--scheme",
        "direct",
        "--scheme",
        "smc",
        "--tf",
        "0.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics.as_object().unwrap().len(), 2);
    assert_eq!(metrics["direct"]["status"], "barrier");
    assert!(metrics["direct"]["stop_t"].as_f64().unwrap() < 0.25);
    assert_eq!(metrics["smc"]["status"], "ok");
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("reached the error bound"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn overrides_change_the_run() {
    let dir = temp_dir("ovr");
    let d = dir.to_str().unwrap();
    let read = || std::fs::read_to_string(dir.join("smc.csv")).unwrap();
    assert!(els(&["run", "--scheme", "smc", "--tf", "0.2", "--out", d])
        .status
        .success());
    let base = read();
    assert!(
        els(&["run", "--scheme", "smc", "--tf", "0.2", "--seed", "9", "--out", d])
            .status
            .success()
    );
    assert_ne!(read(), base, "--seed changes the noise");
    assert!(
        els(&["run", "--scheme", "smc", "--tf", "0.2", "--no-noise", "--out", d])
            .status
            .success()
    );
    assert_ne!(read(), base, "--no-noise removes the noise");
    assert!(
        els(&["run", "--scheme", "smc", "--tf", "0.2", "--dt", "0.001", "--out", d])
            .status
            .success()
    );
    assert!(els(&["run", "--scheme", "smc", "--tf", "0.2", "--out", d])
        .status
        .success());
    assert_eq!(read(), base, "the same arguments give the same bytes");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_and_configs_give_one_line_and_exit_code_2() {
    let dir = temp_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"plant": {"m1": -1}}"#).unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", "--out", "x", "--bogus"], "--bogus"),
        (vec!["run", "--scheme", "pid", "--out", "x"], "pid"),
        (vec!["run", "--tf", "abc", "--out", "x"], "abc"),
        (vec!["run", "--dt", "0", "--out", "x"], "sim.dt"),
        (
            vec!["run", "--config", bad.to_str().unwrap(), "--out", "x"],
            "plant.m1",
        ),
        (
            vec!["run", "--config", "no/such/file.json", "--out", "x"],
            "no/such/file.json",
        ),
        (vec!["frobnicate"], "frobnicate"),
    ];
    for (args, needle) in cases {
        let out = els(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scenario_prints_the_defaults_as_json() {
    let out = els(&["scenario"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let parsed = els_playground::Scenario::from_json(&text).unwrap();
    assert_eq!(parsed, els_playground::Scenario::default());
}

/// `args` run with its stdout closed before it prints, as `els ARGS | head -1`
/// leaves it once head has its line.
fn els_with_stdout_closed(args: &[&str]) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_els"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

#[test]
fn a_closed_stdout_ends_a_command_quietly_with_its_files_written() {
    let out = els_with_stdout_closed(&["scenario"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    let dir = temp_dir("closed-stdout");
    let out = els_with_stdout_closed(&["figures", "--tf", "0.2", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        6,
        "every figure is drawn"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn figures_writes_six_svgs() {
    let dir = temp_dir("fig");
    let out = els(&[
        "figures",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let names = [
        "fig1-tracking",
        "fig2-errors",
        "fig3-torques",
        "fig4-estimates",
        "fig5-nussbaum",
        "fig6-constraint",
    ];
    for name in names {
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("<polyline"), "{name}");
    }
    // Each scheme's colour is drawn in the tracking figure.
    let svg = std::fs::read_to_string(dir.join("fig1-tracking.svg")).unwrap();
    for c in ["#0B75BC", "#BB5227", "#17A271", "#D06A9F", "#B88600"] {
        assert!(svg.to_uppercase().contains(c), "colour {c}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn convergence_follows_every_degree_of_freedom() {
    let table = |config: &str| {
        let out = els(&[
            "convergence",
            "--config",
            config,
            "--tf",
            "0.5",
            "--scheme",
            "direct",
            "--integrator",
            "rk4",
            "--step",
            "1e-3",
            "--step",
            "5e-4",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    // The vessel's heading (the third degree of freedom) is compared too.
    let vessel = table("scenarios/vessel-figure-eight.json");
    let header: Vec<&str> = vessel.lines().next().unwrap().split_whitespace().collect();
    for name in ["IAE1", "IAE2", "IAE3", "MIAC1", "MIAC2", "MIAC3"] {
        assert!(header.contains(&name), "{vessel}");
    }
    // After the status: six values, then the change against the finer step ("0.012 %").
    let values = |table: &str| -> usize {
        let row = table.lines().nth(1).unwrap();
        let after: Vec<&str> = row
            .split_whitespace()
            .skip_while(|w| *w != "ok")
            .skip(1)
            .collect();
        assert_eq!(after.last(), Some(&"%"), "{row}");
        assert!(
            after.iter().rev().skip(1).all(|w| w.parse::<f64>().is_ok()),
            "{row}"
        );
        after.len() - 2
    };
    assert_eq!(values(&vessel), 6, "IAE and MIAC of x, y and ψ in\n{vessel}");
    // The arm keeps its two joints' columns.
    let arm = table("scenarios/kappa-c.json");
    assert!(
        arm.lines().next().unwrap().contains("IAE2") && !arm.contains("IAE3"),
        "{arm}"
    );
}

#[test]
fn initial_prints_each_law_at_t_zero() {
    let out = els(&["initial", "--config", "scenarios/paper-printed.json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8(out.stdout).unwrap();
    let row = |label: &str| {
        table
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("no row {label}:\n{table}"))
            .to_string()
    };
    // χ(0) of the direct law and of DAMWOOC, e2(0) = -ω included.
    let chi = row("χ (S for SMC)");
    assert!(
        chi.contains("6.9858, 0.7813") && chi.contains("-0.0971, 0.0300"),
        "{chi}"
    );
    assert!(row("(χ - e2)/e1").contains("35.7143, 7.8125"));
    assert!(row("dζ/dt").contains("790.5830"));
}

#[test]
fn ensemble_writes_one_line_per_run_and_a_summary() {
    let dir = temp_dir("ensemble");
    let out = els(&[
        "ensemble",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "0.5",
        "--seeds",
        "4",
        "--first-seed",
        "3",
        "--scheme",
        "direct",
        "--scheme",
        "smc",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let lines: Vec<&str> = runs.lines().collect();
    assert!(lines[0].starts_with("scheme,seed,status,stop_t,t_end,iae1,iae2,miac1,miac2"));
    assert_eq!(lines.len(), 1 + 8, "two schemes × four seeds");
    assert!(lines[1].starts_with("direct,3,ok,,0.5,"), "{}", lines[1]);
    assert!(lines[8].starts_with("smc,6,ok,"), "{}", lines[8]);
    // A member is the single run of the same scenario with that seed, to the bit.
    let single = temp_dir("ensemble-single");
    let one = els(&[
        "run",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "0.5",
        "--seed",
        "5",
        "--scheme",
        "direct",
        "--out",
        single.to_str().unwrap(),
    ]);
    assert!(one.status.success());
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(single.join("metrics.json")).unwrap()).unwrap();
    let iae1 = metrics["direct"]["iae"][0].as_f64().unwrap();
    let member: Vec<&str> = lines[3].split(',').collect();
    assert_eq!(member[1], "5");
    assert_eq!(member[5].parse::<f64>().unwrap(), iae1);
    let summary = std::fs::read_to_string(dir.join("summary.txt")).unwrap();
    assert!(
        summary.contains("direct: 4 runs (seeds 3-6), 4 ran to the horizon"),
        "{summary}"
    );
    assert!(summary.contains("iae1") && summary.contains("median"));
    let bad = els(&["ensemble", "--seeds", "0", "--out", dir.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--seeds 0: must be between 1 and 100000"));
}

#[test]
fn rates_writes_one_line_per_rate_a_summary_and_a_chart() {
    let dir = temp_dir("rates");
    let out = els(&[
        "rates",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "1",
        "--from",
        "500",
        "--to",
        "20000",
        "--scheme",
        "direct",
        "--scheme",
        "smc",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("rates.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("scheme,rate_hz,ts,status,t_end,iae1,iae2,iae_rel1"));
    // Continuous time, then 500, 1000, 2000, 5000, 10000 and 20000 Hz, per scheme.
    assert_eq!(lines.len(), 1 + 2 * 7, "{csv}");
    assert!(lines[1].starts_with("direct,0,0,ok,1,"), "{}", lines[1]);
    assert!(lines[2].starts_with("direct,500,0.002,"), "{}", lines[2]);
    assert!(lines[8].starts_with("smc,0,0,ok,"), "{}", lines[8]);
    // The 20-kHz line is the single digital run of that scenario, to the bit.
    let mut tree: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string("scenarios/kappa-c.json").unwrap()).unwrap();
    tree["digital"] = serde_json::json!({ "ts": 1.0 / 20000.0 });
    tree["sim"]["t_f"] = 1.0.into();
    let config = dir.join("digital.json");
    std::fs::write(&config, tree.to_string()).unwrap();
    let single = temp_dir("rates-single");
    let one = els(&[
        "run",
        "--config",
        config.to_str().unwrap(),
        "--scheme",
        "smc",
        "--out",
        single.to_str().unwrap(),
    ]);
    assert!(one.status.success(), "{}", String::from_utf8_lossy(&one.stderr));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(single.join("metrics.json")).unwrap()).unwrap();
    let line: Vec<&str> = lines[14].split(',').collect();
    assert_eq!(line[1], "20000");
    assert_eq!(
        line[5].parse::<f64>().unwrap(),
        metrics["smc"]["iae"][0].as_f64().unwrap()
    );
    let summary = std::fs::read_to_string(dir.join("summary.txt")).unwrap();
    assert!(
        summary.contains("smc: runs the horizon down to 500 Hz"),
        "{summary}"
    );
    assert!(std::fs::read_to_string(dir.join("rates.svg"))
        .unwrap()
        .starts_with("<svg"));
    let bad = els(&[
        "rates",
        "--config",
        "scenarios/kappa-c.json",
        "--from",
        "3",
        "--to",
        "4",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no rate of the 1-2-5 series"));
}

#[test]
fn perturbed_ensemble_writes_drawn_values_and_bands_the_same_bytes_every_time() {
    use els_playground::ensemble::{Ensemble, Seeds};
    let ensemble = |name: &str, extra: &[&str]| {
        let dir = temp_dir(name);
        let mut args = vec![
            "ensemble",
            "--config",
            "scenarios/kappa-c.json",
            "--tf",
            "0.5",
            "--perturb",
            "plant=10%",
            "--perturb",
            "actuator=normal:5%",
            "--scheme",
            "direct",
            "--scheme",
            "smc",
            "--out",
            dir.to_str().unwrap(),
        ];
        args.extend(extra);
        let out = els(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let read = |file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
        (
            read("runs.csv"),
            read("bands-direct.csv"),
            read("bands-smc.csv"),
            read("summary.txt"),
        )
    };
    let a = ensemble("perturbed-a", &["--seeds", "6"]);
    let b = ensemble("perturbed-b", &["--seeds", "6"]);
    assert_eq!(a, b, "the same definition gives the same bytes");
    let (runs, bands, _, summary) = &a;
    let lines: Vec<&str> = runs.lines().collect();
    assert!(
        lines[0].starts_with("scheme,seed,member,plant.m1,plant.m2,plant.L1,plant.L2,plant.l1,plant.l2,plant.mu1,plant.mu2,plant.g,actuator.tau_m[0],actuator.tau_m[1],status,stop_t,t_end,iae1"),
        "{}",
        lines[0]
    );
    assert_eq!(lines.len(), 1 + 12);
    assert!(lines[5].starts_with("direct,5,4,"), "{}", lines[5]);
    assert!(
        summary.starts_with("6 members, noise seeds 1-6; perturbed: plant uniform ±10 %, actuator normal, standard deviation 5 % (draw seed 1)\n"),
        "{summary}"
    );
    assert!(bands.starts_with("t,n,q1_min,q1_p5,q1_p25,q1_p50,q1_p75,q1_p95,q1_max,q2_min,"));
    assert!(bands.lines().nth(1).unwrap().starts_with("0,6,0.2,0.2,"));
    assert_eq!(bands.lines().count(), 1 + 51, "t = 0, 0.01, …, 0.5");
    // A smaller ensemble holds the same first members.
    let (small, ..) = ensemble("perturbed-small", &["--seeds", "3"]);
    let small: Vec<&str> = small.lines().collect();
    assert_eq!(small[..4], lines[..4]);
    // Member 4 drawn on its own is the scenario the ensemble ran, to the bit.
    let mut base =
        els_playground::Scenario::from_json(&std::fs::read_to_string("scenarios/kappa-c.json").unwrap())
            .unwrap();
    base.sim.t_f = 0.5;
    let specs = vec![
        "plant=10%".parse().unwrap(),
        "actuator=normal:5%".parse().unwrap(),
    ];
    let member = Ensemble::new(base, 6, Seeds::From(1), 1, specs)
        .unwrap()
        .member(4)
        .unwrap();
    let fields: Vec<&str> = lines[5].split(',').collect();
    for (i, (_, v)) in member.drawn.iter().enumerate() {
        assert_eq!(fields[3 + i].parse::<f64>().unwrap(), *v);
    }
    let dir = temp_dir("perturbed-member");
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("member.json");
    std::fs::write(&config, member.scenario.to_json()).unwrap();
    let one = els(&[
        "run",
        "--config",
        config.to_str().unwrap(),
        "--scheme",
        "direct",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(one.status.success(), "{}", String::from_utf8_lossy(&one.stderr));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    let iae = fields[lines[0].split(',').position(|c| c == "iae1").unwrap()];
    assert_eq!(
        iae.parse::<f64>().unwrap(),
        metrics["direct"]["iae"][0].as_f64().unwrap()
    );
    // A fixed seed: every member keeps the scenario's noise seed.
    let (fixed, _, _, summary) = ensemble(
        "perturbed-fixed",
        &["--seeds", "3", "--fixed-seed", "--seed", "9"],
    );
    assert!(
        fixed.lines().skip(1).all(|l| l.split(',').nth(1) == Some("9")),
        "{fixed}"
    );
    assert!(
        summary.starts_with("3 members, noise seed 9 for every member;"),
        "{summary}"
    );
}

#[test]
fn ensemble_refuses_bad_perturbations_naming_the_flag() {
    let dir = temp_dir("perturb-bad");
    let out = dir.to_str().unwrap();
    for (args, message) in [
        (
            vec!["--perturb", "plant=0%"],
            "--perturb plant=0%: the level 0 % is outside (0, 100] % (write GROUP=P% or GROUP=normal:P%",
        ),
        (
            vec!["--perturb", "mass=5%"],
            "--perturb mass=5%: unknown group \"mass\"",
        ),
        (
            vec!["--perturb", "plant=1%", "--perturb", "plant=normal:2%"],
            "--perturb: the group plant is perturbed twice",
        ),
        (vec!["--fixed-seed", "--first-seed", "2"], "cannot be used with"),
    ] {
        let mut all = vec!["ensemble", "--seeds", "2", "--out", out];
        all.extend(&args);
        let bad = els(&all);
        assert_eq!(bad.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&bad.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}

/// Every file of an output folder, by name.
pub(crate) fn files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().into_string().unwrap(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

/// Runs `args` plus `--out DIR` unsharded and as three shards merged (given out
/// of order); both folders hold the same files, byte for byte.
fn sharded_equals_unsharded(name: &str, args: &[&str], expected: &[&str]) -> Vec<(String, Vec<u8>)> {
    let whole = temp_dir(&format!("{name}-whole"));
    let mut all = args.to_vec();
    all.extend(["--out", whole.to_str().unwrap()]);
    let out = els(&all);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let shards: Vec<_> = (1..=3).map(|i| temp_dir(&format!("{name}-shard{i}"))).collect();
    for (i, dir) in shards.iter().enumerate() {
        let shard = format!("{}/3", i + 1);
        let mut all = args.to_vec();
        all.extend(["--shard", &shard, "--out", dir.to_str().unwrap()]);
        let out = els(&all);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let merged = temp_dir(&format!("{name}-merged"));
    let order = [&shards[2], &shards[0], &shards[1]];
    let mut all = vec!["merge", "--out", merged.to_str().unwrap()];
    all.extend(order.iter().map(|d| d.to_str().unwrap()));
    let out = els(&all);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (a, b) = (files(&whole), files(&merged));
    let names: Vec<&str> = a.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(names, expected);
    for (x, y) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{} differs between the sharded and the unsharded run",
            x.0
        );
    }
    assert_eq!(a.len(), b.len());
    // A missing shard is an error naming what is there.
    let out = els(&[
        "merge",
        "--out",
        merged.to_str().unwrap(),
        shards[0].to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("need each of shards 1 to 3 once, got 1"));
    a
}

#[test]
fn sweep_writes_a_grid_and_a_map_and_three_shards_merge_to_the_same_bytes() {
    let args = [
        "sweep",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "0.3",
        "--vary",
        "actuator.tau_m[0]=2:40:4:log",
        "--vary",
        "task.delta=0.1:1:3",
        "--scheme",
        "damwooc",
        "--metric",
        "iae1",
        "--seeds",
        "2",
    ];
    let out = sharded_equals_unsharded("sweep", &args, &["grid.csv", "heatmap.svg"]);
    let grid = String::from_utf8(out[0].1.clone()).unwrap();
    let lines: Vec<&str> = grid.lines().collect();
    assert_eq!(lines[0], "actuator.tau_m[0],task.delta,ran,t_end,iae1");
    assert_eq!(lines.len(), 1 + 12);
    assert!(lines[1].starts_with("2,0.1,"), "{}", lines[1]);
    assert!(lines[12].starts_with("40,1,"), "{}", lines[12]);
    let svg = String::from_utf8(out[1].1.clone()).unwrap();
    // The title names the paths; the axes the fields' names in the catalog.
    for text in [
        "over actuator.tau_m[0] × task.delta",
        ">\nδ, error-shaping constant, every DOF\n<",
        "iae1, median of 2 seeds",
    ] {
        assert!(svg.contains(text), "the map lacks {text}");
    }
    // One field: a line chart; status: the legend in words.
    let dir = temp_dir("sweep-status");
    let out = els(&[
        "sweep",
        "--tf",
        "0.2",
        "--vary",
        "task.delta=0.1:1:2",
        "--vary",
        "plant.m1=0.5:2:2",
        "--scheme",
        "damwooc",
        "--metric",
        "status",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = std::fs::read_to_string(dir.join("heatmap.svg")).unwrap();
    assert!(svg.contains("ran to the end") && svg.contains("stopped"));
    assert_eq!(
        std::fs::read_to_string(dir.join("grid.csv"))
            .unwrap()
            .lines()
            .next(),
        Some("task.delta,plant.m1,ran,t_end")
    );
}

#[test]
fn sweep_refuses_bad_flags_naming_them() {
    let dir = temp_dir("sweep-bad");
    let out = dir.to_str().unwrap();
    for (args, message) in [
        (
            vec!["--vary", "task.q9=0:1:3"],
            "--vary task.q9=0:1:3: unknown field",
        ),
        (
            vec!["--vary", "task.q0=0:9:3"],
            "--vary task.q0=0:9:3: task.q0 = 9 is outside its range: must be ≥ -3.2 and ≤ 3.2 rad",
        ),
        (
            vec![
                "--vary",
                "plant.m1=1:2:2",
                "--vary",
                "plant.m2=1:2:2",
                "--vary",
                "plant.g=1:2:2",
            ],
            "--vary: a map takes one or two fields, not 3",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--metric", "iae9"],
            "--metric iae9: the plant has degrees of freedom 1 to 2",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--seeds", "0"],
            "--seeds 0 seeds: must be between 1 and 1000",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--shard", "0/2"],
            "--shard 0/2: write I/N with 1 ≤ I ≤ N",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--shard", "1/3"],
            "--shard 1/3: N = 3 is more than the 2 cells",
        ),
        (
            vec!["--vary", "e0/kappa=0:11:3"],
            "--vary e0/kappa=0:11:3: e0/kappa = 11 is outside its range: must be ≥ 0 and ≤ 10 (a fraction of the bound κ)",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--mark", "1.5"],
            "--mark 1.5: no '=' (write NAME=X for a map over one field, NAME=X,Y over two)",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--mark", "=1.5"],
            "--mark =1.5: the mark has no name",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--mark", "a=1.5,2"],
            "--mark a=1.5,2: the map has 1 axes, so a mark takes 1 values, not 2",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--mark", "a=x"],
            "--mark a=x: \"x\" is not a list of finite numbers",
        ),
        (
            vec!["--vary", "plant.m1=1:2:2", "--mark", "a=2.5"],
            "--mark a=2.5: plant.m1 = 2.5 lies off the map, whose plant.m1 runs from 1 to 2",
        ),
    ] {
        let mut all = vec!["sweep", "--tf", "0.1", "--scheme", "direct", "--out", out];
        all.extend(&args);
        if !args.contains(&"--metric") {
            all.extend(["--metric", "iae"]);
        }
        let bad = els(&all);
        assert_eq!(bad.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&bad.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
}

#[test]
fn a_perturbed_ensemble_in_three_shards_merges_to_the_same_bytes() {
    let args = [
        "ensemble",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "0.3",
        "--seeds",
        "7",
        "--perturb",
        "plant=10%",
        "--scheme",
        "direct",
        "--scheme",
        "smc",
    ];
    sharded_equals_unsharded(
        "ensemble-shards",
        &args,
        &["bands-direct.csv", "bands-smc.csv", "runs.csv", "summary.txt"],
    );
}

/// FNV-1a, 64 bits, as golden.rs digests its texts.
fn digest(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

#[test]
fn maps_whose_cells_all_ran_are_the_bytes_they_were() {
    // Recorded before cells could be refused and maps take a theme and marks; the
    // maps again when their axes took the fields' names in the catalog.
    let cases: [(&[&str], u64, u64); 3] = [
        (
            &[
                "--config",
                "scenarios/kappa-c.json",
                "--tf",
                "0.3",
                "--vary",
                "actuator.tau_m[0]=2:40:4:log",
                "--vary",
                "task.delta=0.1:1:3",
                "--metric",
                "iae1",
                "--seeds",
                "2",
            ],
            0x9c3fcdbef99ccda3,
            0xcf469795bc8000ca,
        ),
        (
            &[
                "--tf",
                "0.2",
                "--vary",
                "task.delta=0.1:1:2",
                "--vary",
                "plant.m1=0.5:2:2",
                "--metric",
                "status",
            ],
            0x14a55d0730bf4fb6,
            0xe2622a457b531475,
        ),
        (
            &[
                "--tf",
                "0.2",
                "--vary",
                "task.delta=0.1:1:5",
                "--metric",
                "stop_time",
            ],
            0xb88dce1d4377ab25,
            0xe9e1e3e3e29324b3,
        ),
    ];
    for (k, (args, grid, map)) in cases.into_iter().enumerate() {
        let dir = temp_dir(&format!("sweep-bytes-{k}"));
        let mut all = vec!["sweep", "--scheme", "damwooc", "--out", dir.to_str().unwrap()];
        all.extend(args);
        let out = els(&all);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
        let read = |name: &str| digest(&std::fs::read(dir.join(name)).unwrap());
        assert_eq!((read("grid.csv"), read("heatmap.svg")), (grid, map), "{args:?}");
    }
}

#[test]
fn a_sweep_keeps_the_cells_that_are_not_allowed_and_says_why() {
    // kappa-c: κ = κ_c and e1(0) = [0.2, 0.1], so the direct law may not start
    // from κ_c = 0.1 or 0.2.
    let args = [
        "sweep",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "0.2",
        "--vary",
        "task.kappa_c=0.1:0.4:4",
        "--vary",
        "task.delta=0.2:0.6:2",
        "--scheme",
        "direct",
        "--metric",
        "iae",
        "--mark",
        "a point=0.3,0.4",
        "--mark",
        "b=0.4,0.6",
    ];
    let files = sharded_equals_unsharded("sweep-refused", &args, &["grid.csv", "heatmap.svg"]);
    let grid = String::from_utf8(files[0].1.clone()).unwrap();
    let lines: Vec<&str> = grid.lines().collect();
    assert_eq!(lines[0], "task.kappa_c,task.delta,ran,t_end,iae");
    assert_eq!(lines.len(), 1 + 8);
    for (c, line) in lines[1..].iter().enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 5, "{line}");
        if c < 4 {
            assert_eq!(fields[2..], ["", "", ""], "cell {c}: {line}");
        } else {
            let ran: f64 = fields[2].parse().unwrap();
            let t_end: f64 = fields[3].parse().unwrap();
            assert!(
                (ran == 0.0 || ran == 1.0) && 0.0 < t_end && t_end <= 0.2,
                "{line}"
            );
            assert!(fields[4].parse::<f64>().unwrap() > 0.0);
        }
    }
    assert!(lines[1].starts_with("0.1,0.2,"), "{}", lines[1]);
    let svg = String::from_utf8(files[1].1.clone()).unwrap();
    for text in ["not allowed: initial error ≥ its bound κ", "\na point\n", "\nb\n"] {
        assert!(svg.contains(text), "the map lacks {text}");
    }
    // stdout counts them; stderr says why, with the first one's error in full.
    let dir = temp_dir("sweep-refused-again");
    let mut all = args.to_vec();
    all.extend(["--out", dir.to_str().unwrap()]);
    let out = els(&all);
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(" of 8 cells ran to the end, 4 not allowed; simulated 4 runs"),
        "{stdout}"
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        stderr.trim_end(),
        "direct: 4 of 8 cells not allowed, not run (4 initial error ≥ its bound κ); the first, at task.kappa_c = 0.1, task.delta = 0.2: task.q0[0] = 0.2 is not allowed: the initial error |q0 - q_d(0)| = 0.2000 rad must be < κ = κ_c - κ_d = 0.1000 rad for the constrained scheme direct"
    );
    // The unconstrained variant runs every cell; a κ_c below the default κ_d = 1
    // is no scenario at all, for any scheme.
    let out = els(&[
        "sweep",
        "--tf",
        "0.1",
        "--vary",
        "task.kappa_c=0.5:1.5:3",
        "--scheme",
        "smc",
        "--metric",
        "status",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("smc: 2 of 3 cells not allowed, not run (2 not a valid scenario); the first, at task.kappa_c = 0.5: task.kappa_c[0] = 0.5 is not allowed: must be > task.kappa_d[0] = 1"),
        "{stderr}"
    );
    let svg = std::fs::read_to_string(dir.join("heatmap.svg")).unwrap();
    assert!(svg.contains("not allowed: not a valid scenario"));
    // The derived axis: the printed initial error scaled to half its bound, and
    // past it (refused for the constrained law).
    let out = els(&[
        "sweep",
        "--tf",
        "0.1",
        "--vary",
        "e0/kappa=0.5:1.3:2",
        "--scheme",
        "direct",
        "--metric",
        "status",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let grid = std::fs::read_to_string(dir.join("grid.csv")).unwrap();
    let lines: Vec<&str> = grid.lines().collect();
    assert_eq!(lines[0], "e0/kappa,ran,t_end");
    assert!(lines[1].starts_with("0.5,") && lines[1] != "0.5,,", "{grid}");
    assert_eq!(lines[2], "1.3,,");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("the first, at e0/kappa = 1.3: task.q0[0] = 0.286"),
        "{stderr}"
    );
    let svg = std::fs::read_to_string(dir.join("heatmap.svg")).unwrap();
    assert!(svg.contains("e0/kappa: initial error / its bound κ (largest over the DOFs)"));
}

/// Sends SIGINT to a child process, as Ctrl-C in its terminal does.
#[cfg(unix)]
fn interrupt(child: &std::process::Child) {
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success(), "kill -INT");
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_an_ensemble_which_writes_the_members_that_finished() {
    // About ten seconds of runs on two cores, interrupted after 1.5 s.
    let args = [
        "ensemble",
        "--config",
        "scenarios/kappa-c.json",
        "--tf",
        "10",
        "--seeds",
        "200",
        "--perturb",
        "plant=10%",
        "--scheme",
        "direct",
        "--scheme",
        "indirect",
    ];
    let dir = temp_dir("ensemble-interrupted");
    let child = Command::new(env!("CARGO_BIN_EXE_els"))
        .args(args)
        .args(["--out", dir.to_str().unwrap()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    interrupt(&child);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted: the runs in flight finish"),
        "{stderr}"
    );
    let summary = std::fs::read_to_string(dir.join("summary.txt")).unwrap();
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let note = summary.lines().next().unwrap();
    // Members 0 to m - 1, every scheme's run of each, scheme by scheme.
    let m = runs.lines().skip(1).filter(|l| l.starts_with("direct,")).count();
    assert!(m < 200, "the ensemble ended before the interrupt");
    assert_eq!(runs.lines().count(), 1 + 2 * m, "{runs}");
    assert!(
        stderr.contains(&format!(
            "interrupted: wrote the runs of members 0 to {m} (exclusive) of the 200 asked for"
        )),
        "{stderr}"
    );
    if m == 0 {
        assert!(note.starts_with("interrupted (Ctrl-C) before any of the 200 members finished"));
        return;
    }
    assert_eq!(
        note,
        format!(
            "interrupted (Ctrl-C): members 0-{} of 200 finished every scheme; runs.csv, the bands and this summary are theirs",
            m - 1
        )
    );
    // They are the first m members of any ensemble of this definition: the
    // same lines, bands and numbers as the ensemble of m members.
    let whole = temp_dir("ensemble-interrupted-whole");
    let seeds = m.to_string();
    let mut all = args.to_vec();
    let at = all.iter().position(|a| *a == "--seeds").unwrap() + 1;
    all[at] = &seeds;
    all.extend(["--out", whole.to_str().unwrap()]);
    let done = els(&all);
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));
    for name in ["runs.csv", "bands-direct.csv", "bands-indirect.csv"] {
        assert!(
            std::fs::read(dir.join(name)).unwrap() == std::fs::read(whole.join(name)).unwrap(),
            "{name} differs from the {m}-member ensemble's"
        );
    }
    // The summary: its note, the definition (of 200 members), then the same text.
    let rest = std::fs::read_to_string(whole.join("summary.txt")).unwrap();
    let tail = |text: &str, skip: usize| text.lines().skip(skip).collect::<Vec<_>>().join("\n");
    assert_eq!(tail(&summary, 2), tail(&rest, 1));
    assert!(summary.lines().nth(1).unwrap().starts_with("200 members"));
}
