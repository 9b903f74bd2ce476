//! `gaitkit cohort` (being built).

use std::process::ExitCode;

use clap::Args;

#[derive(Args, Debug)]
pub struct CohortArgs {}

pub fn run(_args: &CohortArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`cohort` is not built yet")
}
