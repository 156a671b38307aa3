//! `els scale`: the n-link arm's study over its number of links, run as a user would.
#![cfg(not(target_arch = "wasm32"))]

use super::cli::{els, temp_dir};

/// scale.csv without its two timing columns (`seconds`, `step_us`), the only ones
/// that differ between two runs.
fn untimed(csv: &str) -> String {
    csv.lines()
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            [&fields[..7], &fields[9..]].concat().join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn scale_runs_each_scheme_on_each_number_of_links_learning_and_with_its_weights_at_zero() {
    let dirs = [temp_dir("scale-a"), temp_dir("scale-b")];
    let mut tables = Vec::new();
    for dir in &dirs {
        let out = els(&[
            "scale",
            "--config",
            "scenarios/nlink-3.json",
            "--links",
            "2..4",
            "--tf",
            "0.5",
            "--repeat",
            "2",
            "--scheme",
            "direct",
            "--scheme",
            "smc",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        tables.push(std::fs::read_to_string(dir.join("scale.csv")).unwrap());
        let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
        assert!(summary.contains("| direct | 4 | 8 | ran |"), "{summary}");
        assert!(summary.contains("- smc: p = "), "{summary}");
        assert!(std::fs::read_to_string(dir.join("scale.svg"))
            .unwrap()
            .contains("links n"));
    }
    let csv = &tables[0];
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines.len(),
        1 + 3 * 2 * 2,
        "header + 3 arms × 2 schemes × (learning, at zero)"
    );
    assert!(lines[1].starts_with("2,direct,learns,ok,0.5,"), "{}", lines[1]);
    assert!(lines[2].starts_with("2,direct,zero,ok,0.5,"), "{}", lines[2]);
    // The network's input grows with the arm: Z = [q, q̇] has 2n coordinates.
    let dims: Vec<&str> = lines[1..].iter().map(|l| l.split(',').nth(9).unwrap()).collect();
    assert_eq!(dims, ["4", "4", "4", "4", "6", "6", "6", "6", "8", "8", "8", "8"]);
    // Learning changes the run; weights at zero change it back to the law without its network.
    let iae = |l: &str| l.split(',').nth(11).unwrap().to_string();
    assert_ne!(iae(lines[1]), iae(lines[2]));
    assert_eq!(
        untimed(&tables[0]),
        untimed(&tables[1]),
        "the same study gives the same numbers"
    );
    for (args, flag) in [
        (vec!["--links", "1..4"], "--links 1..4"),
        (vec!["--links", "5..3"], "--links 5..3"),
        (vec!["--links", "2,x"], "--links 2,x"),
    ] {
        let dir = temp_dir("scale-bad");
        let mut all = vec![
            "scale",
            "--config",
            "scenarios/nlink-3.json",
            "--out",
            dir.to_str().unwrap(),
        ];
        all.extend(args);
        let out = els(&all);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(flag) && err.contains("from 2 to 8") && err.lines().count() == 1,
            "{err}"
        );
    }
    let out = els(&[
        "scale",
        "--config",
        "scenarios/nlink-3.json",
        "--repeat",
        "0",
        "--out",
        dirs[0].to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--repeat 0: must be from 1 to 20"));
    let out = els(&[
        "scale",
        "--config",
        "scenarios/kappa-c.json",
        "--out",
        dirs[0].to_str().unwrap(),
    ]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("plant.model"),
        "the two-link arm has no number of links to vary"
    );
    for dir in dirs {
        let _ = std::fs::remove_dir_all(dir);
    }
}
