//! `gaitkit params` (being built).

use std::process::ExitCode;

use clap::Args;

#[derive(Args, Debug)]
pub struct ParamsArgs {}

pub fn run(_args: &ParamsArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`params` is not built yet")
}
