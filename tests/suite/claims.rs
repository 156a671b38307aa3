//! `els claims`, run as a user would: the three files' shape and verdicts on a
//! short horizon, the same bytes twice, the table spliced into a document, and
//! bad input refused in one line that names the flag.
#![cfg(not(target_arch = "wasm32"))]

use super::cli::{els, temp_dir};
use std::path::Path;

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

/// Seed 1 over 1 s: what each check finds there (the printed laws stop within
/// 0.23 s, the tight bound's within 0.06 s; nothing else stops, and SMC tracks
/// best), in the order of the checks.
const ONE_SECOND: [(&str, &str, &str); 21] = [
    ("C1.1", "fails", "refuted"),
    ("C1.2", "holds", "observed"),
    ("C1.3", "holds", "observed"),
    ("C2.1", "undecided", "not_testable"),
    ("C2.2", "undecided", "not_testable"),
    ("C2.3", "holds", "observed"),
    ("C3.1", "fails", "refuted"),
    ("C3.2", "fails", "refuted"),
    ("C3.3", "holds", "guaranteed"),
    ("C4.1", "holds", "observed"),
    ("C4.2", "holds", "observed"),
    ("C4.3", "holds", "observed"),
    ("C5.1", "holds", "observed"),
    ("C5.2", "holds", "observed"),
    ("C5.3", "holds", "observed"),
    ("C6.1", "holds", "observed"),
    ("C6.2", "holds", "observed"),
    ("C7.1", "fails", "refuted"),
    ("C7.2", "fails", "refuted"),
    ("C8.1", "fails", "refuted"),
    ("C8.2", "fails", "refuted"),
];

#[test]
fn claims_writes_a_verdict_per_check_with_its_runs_and_the_same_bytes_twice() {
    let (a, b) = (temp_dir("claims-a"), temp_dir("claims-b"));
    for dir in [&a, &b] {
        let out = els(&[
            "claims",
            "--seeds",
            "2",
            "--tf",
            "1",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert!(
            stdout.starts_with(&read(dir, "claims.md")),
            "stdout is the table, then the timing"
        );
    }
    for name in ["claims.csv", "claims.md", "claims.json"] {
        assert_eq!(read(&a, name), read(&b, name), "{name} differs between two runs");
    }
    let json: serde_json::Value = serde_json::from_str(&read(&a, "claims.json")).unwrap();
    assert_eq!(json["command"], "els claims --seeds 2 --tf 1");
    let claims = json["claims"].as_array().unwrap();
    let ids: Vec<&str> = claims.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8"]);
    let checks: Vec<&serde_json::Value> = claims
        .iter()
        .flat_map(|c| c["checks"].as_array().unwrap())
        .collect();
    assert_eq!(checks.len(), ONE_SECOND.len());
    for (check, (label, verdict, reading)) in checks.iter().zip(ONE_SECOND) {
        assert_eq!(check["check"], label);
        assert_eq!(
            (check["verdict"].as_str(), check["reading"].as_str()),
            (Some(verdict), Some(reading)),
            "{label}"
        );
        assert_eq!(check["t_f"], 1.0, "{label}");
        assert!(!check["evidence"].as_array().unwrap().is_empty(), "{label}");
        let runs = check["runs"].as_array().unwrap();
        let schemes = check["schemes"].as_array().unwrap();
        assert_eq!(runs.len(), 2 * schemes.len(), "{label}: two seeds of each scheme");
        for run in runs {
            assert_eq!(run["preset"], check["preset"], "{label}");
            assert!(schemes.contains(&run["scheme"]), "{label}");
            assert!([1, 2].contains(&run["seed"].as_u64().unwrap()), "{label}");
        }
        assert_eq!(check["scenario"]["sim"]["t_f"], 1.0, "{label}");
    }
    let csv = read(&a, "claims.csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "check,claim,preset,schemes,seeds,t_f,integrator,dt,verdict,reading,evidence"
    );
    assert_eq!(lines.len(), 1 + ONE_SECOND.len());
    for (line, (label, verdict, _)) in lines[1..].iter().zip(ONE_SECOND) {
        assert!(line.starts_with(&format!("{label},")), "{line}");
        assert!(line.contains(&format!(",{verdict},")), "{line}");
    }
    let md = read(&a, "claims.md");
    assert!(md.starts_with("Written by `els claims --seeds 2 --tf 1`"), "{md}");
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with("| C")).collect();
    assert_eq!(rows.len(), ONE_SECOND.len());
    assert!(
        rows[0].contains("paper-printed: direct, indirect; seeds 1-2; 1 s, rk4 at dt = 0.0001 s | refuted |"),
        "{}",
        rows[0]
    );
    assert!(
        md.contains("**C8.** \"the output q_i (i = 1, 2) under DAMWOOC/IAMWOOC violates"),
        "{md}"
    );
    for dir in [a, b] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn claims_writes_its_table_between_the_markers_of_a_document() {
    let dir = temp_dir("claims-doc");
    std::fs::create_dir_all(&dir).unwrap();
    let doc = dir.join("doc.md");
    let before = "# Study\n\ntext before\n<!-- claims: begin (written by els claims --doc) -->\nan old table\n<!-- claims: end -->\ntext after\n";
    std::fs::write(&doc, before).unwrap();
    let out_dir = dir.join("out");
    let args = [
        "claims",
        "--seeds",
        "1",
        "--tf",
        "0.5",
        "--doc",
        doc.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ];
    let out = els(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = read(&out_dir, "claims.md");
    let want = before.replace("an old table\n", &table);
    assert_eq!(std::fs::read_to_string(&doc).unwrap(), want);
    assert!(els(&args).status.success());
    assert_eq!(
        std::fs::read_to_string(&doc).unwrap(),
        want,
        "a second splice changes nothing"
    );
    std::fs::write(&doc, "no markers\n").unwrap();
    let out = els(&args);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("--doc needs the lines"), "{err}");
    assert_eq!(std::fs::read_to_string(&doc).unwrap(), "no markers\n");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn claims_refuses_bad_input_in_one_line_naming_the_flag_and_the_range() {
    let cases: [(&[&str], &str); 4] = [
        (&["--seeds", "0"], "--seeds 0: must be between 1 and 100"),
        (&["--seeds", "101"], "--seeds 101: must be between 1 and 100"),
        (
            &["--tf", "0"],
            "--tf 0: paper-printed: sim.t_f = 0 is not allowed: must be > 0",
        ),
        (
            &["--tf", "1e5"],
            "--tf 100000: paper-printed: sim.t_f = 100000 is not allowed",
        ),
    ];
    for (flags, needle) in cases {
        let mut args = vec!["claims", "--out", "out/never-written"];
        args.extend_from_slice(flags);
        let out = els(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(!Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("out/never-written")
        .exists());
}
