//! `els claims`: every run the claims' checks need, on every core, then each
//! check's verdict written as claims.csv, claims.md and claims.json, and
//! claims.md spliced into a document when asked.

use std::path::Path;
use std::time::Instant;

use els_playground::claims::{claims_csv, claims_json, claims_markdown, Outcome, Plan};
use els_playground::simulate;
use rayon::prelude::*;

use crate::cli::ClaimsArgs;
use crate::files::{about, create, read, say, write};

/// The line before the claims table in a document `--doc` writes into.
pub const BEGIN: &str = "<!-- claims: begin (written by els claims --doc) -->";
/// The line after it.
pub const END: &str = "<!-- claims: end -->";

/// `els claims`: the runs, the findings and their three files.
pub fn claims(args: &ClaimsArgs) -> Result<(), String> {
    let plan = Plan::new(args.seeds, args.tf).map_err(|e| e.to_string())?;
    let doc = match &args.doc {
        Some(path) => Some((path, read(path)?)),
        None => None,
    };
    create(&args.out)?;
    let start = Instant::now();
    let outcomes = plan
        .runs()
        .par_iter()
        .map(|(key, scenario)| {
            simulate(scenario, key.scheme)
                .map(|run| Outcome::of(&run))
                .map_err(|e| format!("{} {} seed {}: {e}", key.preset, key.scheme, key.seed))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let wall = start.elapsed().as_secs_f64();
    let findings = plan.judge(&outcomes).map_err(|e| e.to_string())?;
    let table = claims_markdown(&plan, &findings);
    write(&args.out.join("claims.csv"), &claims_csv(&findings))?;
    write(&args.out.join("claims.md"), &table)?;
    write(&args.out.join("claims.json"), &claims_json(&plan, &findings))?;
    if let Some((path, text)) = doc {
        write(path, &splice(path, &text, &table)?)?;
    }
    say(&table)?;
    say(&format!(
        "simulated {} runs for {} checks in {wall:.1} s wall time on {} threads; wrote {}\n",
        outcomes.len(),
        findings.len(),
        rayon::current_num_threads(),
        args.out.display()
    ))
}

/// `text` with the lines between [`BEGIN`] and [`END`] replaced by `table`.
fn splice(path: &Path, text: &str, table: &str) -> Result<String, String> {
    let missing = || {
        about(
            path,
            format!("--doc needs the lines {BEGIN} and {END}, in that order"),
        )
    };
    let (head, rest) = text.split_once(&format!("{BEGIN}\n")).ok_or_else(missing)?;
    let (_, tail) = rest.split_once(END).ok_or_else(missing)?;
    Ok(format!("{head}{BEGIN}\n{table}{END}{tail}"))
}
