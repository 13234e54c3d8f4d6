//! `ssdo`: render, view, reference, compare and bench.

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
    /// Measure ssdo, ssao and none against the reference.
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
        Command::Compare(a) => {
            refuse_empty_scene_file(&a.scene.scene, "compare").and_then(|()| compare::run(a))
        }
        Command::Bench(a) => bench::run(a),
        Command::Tune(a) => tune::run(a),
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

/// Refuses a scene file without objects before `command` starts (nothing to
/// measure), from the file's `[[objects]]` alone: every entry there makes at
/// least one object, and built-in scenes and mesh files always have some.
/// A file that does not parse is left to the command to report.
fn refuse_empty_scene_file(spec: &str, command: &str) -> anyhow::Result<()> {
    let path = std::path::Path::new(spec);
    let is_toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        return Ok(());
    }
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let Ok(table) = text.parse::<toml::Table>() else {
        return Ok(());
    };
    let has_objects = table
        .get("objects")
        .and_then(toml::Value::as_array)
        .is_some_and(|a| !a.is_empty());
    if has_objects {
        return Ok(());
    }
    anyhow::bail!(
        "{}: the scene has no objects: nothing for {command} to measure \
         (render or view show its environment)",
        path.display()
    )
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
