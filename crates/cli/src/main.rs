//! `ssdo`: render, view, reference, compare and bench.

mod args;
mod output;
mod render;
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "ssdo",
    version,
    about = "Screen Space Directional Occlusion (Ritschel et al. 2009) on wgpu"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to a PNG (tonemapped) or EXR (linear) file.
    Render(render::RenderArgs),
    /// Open an interactive window on a scene.
    View(view::ViewArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(a) => render::run(a),
        Command::View(a) => view::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the chain of causes joined.
            let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            eprintln!("ssdo: error: {}", msg.join(": ").replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}
