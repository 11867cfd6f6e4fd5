//! `dem`: check, run and resume TOML scene files of the polygonal DEM (see the `dem_cli`
//! docs and `docs/scene-files.md`).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use dem_cli::{RunOptions, SceneError, SceneFile};

/// Check, run and resume scene files of the polygonal discrete element method.
#[derive(Debug, Parser)]
#[command(name = "dem", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Read, check, build and run a scene; without a file, the embedded default scene.
    Run {
        /// The scene file (TOML).
        scene: Option<PathBuf>,
        /// The output folder (default: the scene's `output.dir`, else out/NAME for NAME.toml).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Run this many steps instead of the scene's `run.steps` or `run.time`.
        #[arg(long, value_name = "N")]
        steps: Option<u64>,
        /// Do not draw the progress bar.
        #[arg(long)]
        no_progress: bool,
    },
    /// Continue a run from its checkpoint (written by `dem run` with
    /// `output.checkpoint_every`), to the end of the run, with the same output.
    Resume {
        /// The checkpoint file (`<output dir>/checkpoint.ckpt`; its scene is read from
        /// `checkpoint.toml` beside it).
        checkpoint: PathBuf,
        /// Make the run this many steps long in all (counted from its start, not from the
        /// checkpoint) instead of the scene's length.
        #[arg(long, value_name = "N")]
        steps: Option<u64>,
        /// Do not draw the progress bar.
        #[arg(long)]
        no_progress: bool,
    },
    /// Read, check and build a scene without running it; print the step estimate.
    Check {
        /// The scene file (TOML); without it, the embedded default scene.
        scene: Option<PathBuf>,
    },
}

fn load(scene: Option<&PathBuf>) -> Result<SceneFile, SceneError> {
    match scene {
        Some(path) => SceneFile::read(path),
        None => Ok(SceneFile::default_scene()),
    }
}

fn name(scene: Option<&PathBuf>) -> String {
    scene.map_or_else(|| "the default scene".into(), |p| p.display().to_string())
}

fn title(file: &SceneFile, scene: Option<&PathBuf>) -> String {
    match &file.scene().title {
        Some(t) => format!("{}: {t}", name(scene)),
        None => name(scene),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check { scene } => load(scene.as_ref()).and_then(|file| {
            let report = file.check()?;
            println!("{}", title(&file, scene.as_ref()));
            println!("{report}");
            println!("ok: the scene is valid");
            Ok(())
        }),
        Command::Run {
            scene,
            out,
            steps,
            no_progress,
        } => load(scene.as_ref()).and_then(|file| {
            let file = match steps {
                Some(n) => file.with_steps(*n),
                None => file,
            };
            let options = RunOptions {
                out: out.clone(),
                progress: !no_progress && std::io::stderr().is_terminal(),
                announce: true,
            };
            println!("{}", title(&file, scene.as_ref()));
            let report = file.run(&options)?;
            println!("{report}");
            Ok(())
        }),
        Command::Resume {
            checkpoint,
            steps,
            no_progress,
        } => {
            let options = RunOptions {
                out: None,
                progress: !no_progress && std::io::stderr().is_terminal(),
                announce: true,
            };
            println!("resuming {}", checkpoint.display());
            SceneFile::resume(checkpoint, *steps, &options).map(|report| println!("{report}"))
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("dem: {e}");
            ExitCode::FAILURE
        }
    }
}
