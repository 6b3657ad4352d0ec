//! `nonobtuse`: verify, solve and benchmark CG:SHOP 2025 instances from the command line.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod bench_cmd;
mod solve_cmd;
mod verify_cmd;

/// Non-obtuse triangulations with few Steiner points (CG:SHOP 2025), verified exactly.
#[derive(Parser)]
#[command(name = "nonobtuse", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Verify solutions against their instances with exact arithmetic.
    Verify(verify_cmd::Args),
    /// Solve instances and write verified solutions.
    Solve(solve_cmd::Args),
    /// Solve a set of instances and print a table against the best known counts.
    Bench(bench_cmd::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Verify(args) => verify_cmd::run(args),
        Command::Solve(args) => solve_cmd::run(args),
        Command::Bench(args) => bench_cmd::run(args),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
