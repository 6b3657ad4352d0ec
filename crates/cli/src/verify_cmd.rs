//! The `verify` subcommand (work in progress).

use std::process::ExitCode;

/// Arguments of `nonobtuse verify`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> Result<ExitCode, String> {
    Err("`verify` is not available yet".to_string())
}
