//! `nonobtuse`: verify, solve and benchmark CG:SHOP 2025 instances from the command line.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod bench_cmd;
mod best_cmd;
mod input;
mod interrupt;
mod output;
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
    ///
    /// Prints one line per solution: `UID OK steiner=K triangles=T`, `UID OBTUSE obtuse=N
    /// steiner=K triangles=T` (valid, but with obtuse triangles) or `UID FAIL kind: reason`.
    #[command(after_help = "Examples:\n  \
        nonobtuse verify a.instance.json a.solution.json\n  \
        nonobtuse verify instances/ solutions.zip\n  \
        nonobtuse verify everything.zip\n\n\
        Exit status: 0 if every solution is valid and non-obtuse; 1 if any solution is invalid,\n\
        unreadable or matches no instance (or an instance file is malformed); 2 on usage errors;\n\
        3 if all solutions are valid but some have obtuse triangles.")]
    Verify(verify_cmd::Args),
    /// Solve instances and write verified solutions.
    Solve(solve_cmd::Args),
    /// Solve a set of instances and print a table against the best known counts.
    Bench(bench_cmd::Args),
    /// Keep the best verified solution per instance across runs, files and zips.
    Best(best_cmd::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Verify(args) => verify_cmd::run(args),
        Command::Solve(args) => solve_cmd::run(args),
        Command::Bench(args) => bench_cmd::run(args),
        Command::Best(args) => best_cmd::run(args),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
