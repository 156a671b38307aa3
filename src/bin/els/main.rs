//! `els`: the native command line of the playground. Runs the schemes of a
//! scenario, writes traces and metrics, prints the Table-1 comparison and draws the
//! paper's figures; runs ensembles, parameter maps and rate studies on every core,
//! whole or in shards that `els merge` joins; checks the paper's claims and
//! the lessons an instructor writes.
//!
//! This file is the entry: it parses the arguments, hands each subcommand to its
//! family's module and turns the outcome into an exit code (2 for a usage or input
//! error, 130 for an ensemble stopped by Ctrl-C).

mod claims;
mod cli;
mod ensemble;
mod files;
mod interrupt;
mod job_array;
mod lesson;
mod rates;
mod run;
mod scale;
mod shard;
mod study;
mod sweep;

use std::process::ExitCode;

use clap::Parser;
use els_playground::Scenario;

use cli::{Cli, Command, MergeArgs};
use files::{create, say};
use shard::Shards;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print(); // --help, --version
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let text = e.render().to_string();
            eprintln!("{}", text.lines().next().unwrap_or("invalid arguments"));
            return ExitCode::from(2);
        }
    };
    match execute(&cli.command) {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn execute(command: &Command) -> Result<ExitCode, String> {
    match command {
        Command::Scenario => say(&format!("{}\n", Scenario::default().to_json()))?,
        Command::Run(args) => run::run(args)?,
        Command::Figures(args) => run::figures(args)?,
        Command::Convergence(args) => study::convergence(args)?,
        Command::Initial(args) => study::initial(args)?,
        Command::Ensemble(args) => return ensemble::ensemble(args),
        Command::Sweep(args) => sweep::sweep(args)?,
        Command::Merge(args) => merge(args)?,
        Command::Rates(args) => rates::rates(args)?,
        Command::Scale(args) => scale::scale(args)?,
        Command::Claims(args) => claims::claims(args)?,
        Command::Lesson(args) => lesson::lesson(args)?,
    }
    Ok(ExitCode::SUCCESS)
}

/// `els merge`: the shards' manifests read and checked, then joined by the
/// family that wrote them.
fn merge(args: &MergeArgs) -> Result<(), String> {
    let shards = Shards::read(&args.shards)?;
    create(&args.out)?;
    match shards.command.as_str() {
        ensemble::COMMAND => ensemble::merge(&args.out, &shards)?,
        sweep::COMMAND => sweep::merge(&args.out, &shards)?,
        other => return Err(format!("shard.json: unknown command {other:?}")),
    }
    say(&format!(
        "merged {} shards; wrote {}\n",
        shards.of,
        args.out.display()
    ))
}
