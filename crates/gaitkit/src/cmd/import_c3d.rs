//! `gaitkit import_c3d` (being built).

use std::process::ExitCode;

use clap::Args;

#[derive(Args, Debug)]
pub struct ImportC3dArgs {}

pub fn run(_args: &ImportC3dArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`import_c3d` is not built yet")
}
