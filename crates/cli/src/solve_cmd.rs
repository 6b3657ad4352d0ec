//! The `solve` subcommand (work in progress).

use std::process::ExitCode;

/// Arguments of `nonobtuse solve`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> Result<ExitCode, String> {
    Err("`solve` is not available yet".to_string())
}
