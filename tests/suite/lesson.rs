//! `els lesson check`, run as an instructor would: every shipped lesson is valid
//! and its set-ups run as its text says (its number questions answered, its
//! checks failing as set up, for the student to make pass), and an invalid
//! lesson is refused in words that name the file, the step and the key.
#![cfg(not(target_arch = "wasm32"))]

use super::cli::{els, temp_dir};

fn lessons() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/lessons"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_lesson_passes_els_lesson_check() {
    let files = lessons();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["barrier-or-gain", "printed-parameters", "sampling"]);
    for path in &files {
        let name = path.file_stem().unwrap().to_string_lossy();
        assert!(
            name.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
            "{name}: a lesson's name is [a-z0-9-]+, as ?lesson= takes it"
        );
        let out = els(&["lesson", "check", path.to_str().unwrap()]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(stdout.lines().next().unwrap().ends_with("valid"), "{stdout}");
        assert!(
            stdout.contains("fails as set up: the student has to change something"),
            "{name}: every lesson has a check the student makes pass:\n{stdout}"
        );
        assert!(
            !stdout.contains("passes as set up"),
            "{name}: a check that passes as set up asks nothing:\n{stdout}"
        );
    }
}

#[test]
fn the_printed_parameters_lesson_asks_for_the_stop_the_runs_show() {
    let out = els(&["lesson", "check", "lessons/printed-parameters.json"]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    for line in [
        "  runs: The direct law stopped at 0.196 s: joint 1 reached its error bound; the indirect law stopped at 0.21 s: joint 1 reached its error bound; SMC ran the 40 s",
        "  question (number): the run shows 0.196 s; answers from 0.186 to 0.206 s are right",
        "  question (number): the run shows 2.95 rad·s; answers from 2.8 to 3.1 rad·s are right",
    ] {
        assert!(stdout.lines().any(|l| l == line), "no line {line:?} in\n{stdout}");
    }
}

#[test]
fn an_invalid_lesson_is_refused_with_its_file_step_and_key() {
    let dir = temp_dir("lesson");
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string("lessons/printed-parameters.json").unwrap();
    let cases = [
        ("field", good.replacen("\"sim.t_f\"", "\"sim.tf\"", 1), "step 3, setup.locked: `sim.tf` is not a field of the two-link arm (the paper's); fields are plant.m1,"),
        ("scheme", good.replacen("\"scheme\": \"indirect\"", "\"scheme\": \"indirekt\"", 1), "step 3, check.all[1]: `indirekt` is not a scheme; schemes are direct, indirect, smc, damwooc, iamwooc"),
        ("answer", good.replacen("\"answer\": 1", "\"answer\": 4", 1), "step 2, question.answer: 4 is out of range: the options are numbered 0 to 3"),
        ("key", good.replacen("\"hint\"", "\"hints\"", 1), "step 1, question: unknown field `hints`"),
    ];
    for (name, text, expected) in &cases {
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, text).unwrap();
        let out = els(&["lesson", "check", "lessons/sampling.json", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let stderr = String::from_utf8(out.stderr).unwrap();
        let want = format!("error: {}: {expected}", path.display());
        assert!(stderr.starts_with(&want), "{name}: {stderr}\nwanted {want}");
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("sampling.json"),
            "the valid file is still reported"
        );
    }
    // A number question whose run has no such value as set up has no answer.
    let path = dir.join("no-answer.json");
    std::fs::write(
        &path,
        good.replacen(
            "\"name\": \"stop_t\"",
            "\"name\": \"settling_time\", \"joint\": 1",
            1,
        ),
    )
    .unwrap();
    let out = els(&["lesson", "check", path.to_str().unwrap()]);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("step 1, question: as set up, The direct law's settling time of joint 1 has no value: it never settled"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_sections_a_lesson_may_show_are_the_pages() {
    let state = std::fs::read_to_string("www/js/state.js").unwrap();
    let quoted: Vec<String> = els_playground::lesson::SECTIONS
        .iter()
        .map(|s| format!("'{s}'"))
        .collect();
    let line = format!("export const SECTIONS = [{}];", quoted.join(", "));
    assert!(state.contains(&line), "www/js/state.js lacks {line}");
}
