//! `ssdo`: render, view, reference, compare and bench.

mod accumulate;
mod args;
mod bench;
mod compare;
mod figure;
mod output;
mod reference;
mod render;
mod tune;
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
    /// Compute the CPU ground truth of one term.
    Reference(reference::ReferenceArgs),
    /// Measure ssdo, ssao, vb and none against the reference.
    Compare(compare::CompareArgs),
    /// Time every pass over sizes, sample counts and methods.
    Bench(bench::BenchArgs),
    /// Search the SSDO defaults against the reference (docs/quality.md).
    #[command(hide = true)]
    Tune(tune::TuneArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(a) => render::run(a),
        Command::View(a) => view::run(a),
        Command::Reference(a) => reference::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Tune(a) => tune::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the chain of causes joined.
            // A cause that its error's own message already ends with (an
            // I/O error a loader names) is said once.
            let mut msg: Vec<String> = Vec::new();
            for cause in e.chain().map(|c| c.to_string()) {
                if !msg.last().is_some_and(|m| m.ends_with(&cause)) {
                    msg.push(cause);
                }
            }
            eprintln!("ssdo: error: {}", msg.join(": ").replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    /// Clap checks option names only in debug builds: two options of one
    /// command sharing `--samples` would go unnoticed in release.
    #[test]
    fn the_command_line_definition_is_consistent() {
        super::Cli::command().debug_assert();
    }
}
