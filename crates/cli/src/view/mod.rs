//! `ssdo view`: the interactive viewer.

use anyhow::{bail, Result};
use clap::Args;

use crate::args::{ParamArgs, SceneArgs, SizeArgs};

#[derive(Args, Debug)]
pub struct ViewArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub size: SizeArgs,
    #[command(flatten)]
    pub params: ParamArgs,
}

pub fn run(_a: ViewArgs) -> Result<()> {
    bail!("the viewer is not built yet")
}
