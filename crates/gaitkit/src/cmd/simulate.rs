//! `gaitkit simulate` (being built).

use std::process::ExitCode;

use clap::Args;

#[derive(Args, Debug)]
pub struct SimulateArgs {}

pub fn run(_args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`simulate` is not built yet")
}
