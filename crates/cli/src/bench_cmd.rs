//! The `bench` subcommand (work in progress).

use std::process::ExitCode;

/// Arguments of `nonobtuse bench`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> Result<ExitCode, String> {
    Err("`bench` is not available yet".to_string())
}
