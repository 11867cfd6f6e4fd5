//! # dem-cli: scene files and the `dem` runner
//!
//! ## Overview
//! A run of the polygonal DEM described in a TOML file — the specimen (a `dem-mesh`
//! generator with its seed, or random polygons to drop into a box), the material, the
//! contact law, the cohesion, the walls and their motion, the background plate, gravity,
//! the integrator and Δt, the run length and the output — and the binary `dem` that
//! checks and runs it:
//!
//! ```text
//! dem check scenes/settle.toml     # read, validate, build; print the step estimate
//! dem run scenes/settle.toml       # ... and run, with a progress bar and the energy ledger
//! dem run                          # the embedded default scene
//! dem resume out/settle/checkpoint.ckpt   # continue a run from its checkpoint
//! ```
//!
//! `[output]` asks for a CSV time series (`csv_every`), a VTK series for ParaView
//! (`vtk_every`) and checkpoints (`checkpoint_every`), all written by `dem-io`. Beside a
//! checkpoint, `dem run` writes a run file ([`run_file`]: the scene's text and the run's
//! length); [`SceneFile::resume`] (`dem resume`) reads it, builds the scene again through
//! the same `match` per choice to get the generic types, loads the checkpoint as them and
//! runs on to the end, continuing the CSV and VTK files: a stopped and resumed run ends
//! with the same bits and the same files as one that never stopped.
//!
//! This library part holds the scene model ([`scene`]), its checks and the runner, so
//! that they can be tested and used from Rust as well:
//!
//! ```
//! use dem_cli::SceneFile;
//! let file = SceneFile::parse(dem_cli::DEFAULT_SCENE, None).unwrap();
//! let report = file.check().unwrap();
//! assert!(report.particles > 0 && report.dt < report.estimate.dt);
//! ```
//!
//! ## When to use
//! To run a scene the format covers without writing Rust, to keep a run's description
//! beside its results, or to vary a parameter from a script. For what the format does not
//! cover (a loading programme that changes during the run, your own law, output of your
//! own), write a program against `dem-core`, as the examples do.
//!
//! ## How it fits
//! Reading is in two stages, and nothing is built or run before both have passed:
//! 1. toml and serde read the file into the structs of [`scene`], every one of them
//!    `#[serde(deny_unknown_fields)]`: a syntax error, an unknown or misspelled key, a
//!    missing key or a value of the wrong type is a [`SceneError::Syntax`] with toml's
//!    message, which names the key and shows its line and column.
//! 2. Every number then goes through the library's own checked constructor
//!    (`FengOwen::new`, `RandomLattice::new`, `BeamElasticity::new`, …); the
//!    `InvalidValue` it returns is reported as a [`SceneError::Value`] under the scene key
//!    (`contact.normal.feng_owen.stiffness`), with the key's line found in the file.
//!
//! Building the simulation checks the rest: Δt against the scene's stable step (with
//! `dt = "estimate"`, Δt is a fraction of it) and deep initial overlaps (the run guard).
//!
//! The laws stay compile-time generic: the runner maps the scene's choice onto the
//! library's types with one `match` per choice (normal law, tangential law, cohesion
//! model, integrator), each arm calling the next stage with concrete types, down to one
//! generic function that builds and runs a `Simulation<C, B, I>`. Every combination is a
//! monomorphised simulation, as if written by hand: no trait object in the hot loop.
//!
//! ## Implementing your own
//! To offer a new law in scene files: add a variant with its parameters to the enum of
//! [`scene`] (`NormalSpec`, `TangentialSpec`, `CohesionSpec`), its check to the
//! `prepare` stage (the library's constructor, with the errors mapped to the scene key)
//! and an arm to the matching `match` of the runner; document the key in the struct and
//! in `docs/scene-files.md`.

pub mod error;
mod prepare;
mod runner;
pub mod scene;

use std::path::{Path, PathBuf};

pub use error::SceneError;
/// The most particles a scene file's specimen may ask for (10⁷), estimated from the
/// generator's parameters before anything is built; beyond it the scene is refused with
/// the key.
///
/// ```
/// let text = dem_cli::DEFAULT_SCENE.replace("count = 120\n", "count = 20000000\n");
/// let err = dem_cli::SceneFile::parse(&text, None).unwrap().check().unwrap_err();
/// assert!(err.to_string().contains("specimen.random_polygons.count"), "{err}");
/// assert_eq!(dem_cli::MAX_PARTICLES, 1e7);
/// ```
pub use prepare::MAX_PARTICLES;
pub use runner::{CheckReport, RunOptions, RunReport};

use runner::{Job, Outcome, Output};

/// The default scene, run by `dem run` without a file: random polygons settling into a
/// box, a few seconds of computing (`scenes/default.toml` in the repository).
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.toml");

/// A scene file read and parsed (stage 1), with its text kept for locating keys in
/// messages.
#[derive(Clone, Debug)]
pub struct SceneFile {
    text: String,
    path: Option<PathBuf>,
    scene: scene::Scene,
}

impl SceneFile {
    /// Reads and parses the file at `path`.
    ///
    /// ```
    /// let err = dem_cli::SceneFile::read("no/such/scene.toml").unwrap_err();
    /// assert!(err.to_string().starts_with("no/such/scene.toml: "));
    /// ```
    pub fn read(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, Some(path))
    }

    /// Parses a scene from `text`; `path` names it (for the default output folder).
    ///
    /// ```
    /// let err = dem_cli::SceneFile::parse("[run]\ndt = \"soon\"\n", None).unwrap_err();
    /// assert!(err.to_string().contains("line 2"), "{err}");
    /// ```
    pub fn parse(text: &str, path: Option<&Path>) -> Result<Self, SceneError> {
        let scene = toml::from_str(text).map_err(|e| error::syntax(e, text))?;
        Ok(Self {
            text: text.to_owned(),
            path: path.map(Path::to_path_buf),
            scene,
        })
    }

    /// The embedded default scene ([`DEFAULT_SCENE`]).
    ///
    /// ```
    /// assert!(dem_cli::SceneFile::default_scene().scene().title.is_some());
    /// ```
    pub fn default_scene() -> Self {
        Self::parse(DEFAULT_SCENE, Some(Path::new("default.toml")))
            .expect("the embedded default scene parses")
    }

    /// The scene as read.
    pub fn scene(&self) -> &scene::Scene {
        &self.scene
    }

    /// The same scene run for `steps` steps instead of its `run.steps` or `run.time`
    /// (`dem run --steps N`).
    ///
    /// ```
    /// let file = dem_cli::SceneFile::default_scene().with_steps(10);
    /// assert_eq!(file.check().unwrap().steps, 10);
    /// ```
    pub fn with_steps(mut self, steps: u64) -> Self {
        self.scene.run.steps = Some(steps);
        self.scene.run.time = None;
        self
    }

    /// Checks every value (stage 2) and builds the simulation, without running it: the
    /// step estimate, Δt, the counts.
    ///
    /// ```
    /// let text = dem_cli::DEFAULT_SCENE
    ///     .replace("dt = \"estimate\"", "dt = 1.0")
    ///     .replace("fraction = 0.5", "");
    /// let err = dem_cli::SceneFile::parse(&text, None).unwrap().check().unwrap_err();
    /// assert!(err.to_string().contains("run.dt"), "{err}");
    /// ```
    pub fn check(&self) -> Result<CheckReport, SceneError> {
        match self.job(Job::Check)? {
            Outcome::Checked(report) => Ok(report),
            Outcome::Ran(report) => Ok(report.check),
        }
    }

    /// Checks, builds and runs the scene, writing its output.
    pub fn run(&self, options: &RunOptions) -> Result<RunReport, SceneError> {
        match self.job(Job::Run(options.clone()))? {
            Outcome::Ran(report) => Ok(*report),
            Outcome::Checked(_) => unreachable!("a run job runs"),
        }
    }

    /// The folder the output goes to: `--out`, else `output.dir`, else
    /// `out/<file name without extension>`.
    pub fn output_dir(&self, options: &RunOptions) -> PathBuf {
        if let Some(out) = &options.out {
            return out.clone();
        }
        if let Some(dir) = self.scene.output.as_ref().and_then(|o| o.dir.as_ref()) {
            return PathBuf::from(dir);
        }
        let stem = self
            .path
            .as_ref()
            .and_then(|p| p.file_stem())
            .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
        Path::new("out").join(stem)
    }

    /// Continues the run saved in `checkpoint` (`dem resume`): reads the run file beside
    /// it (see [`run_file`]: the scene's text and the run's length), builds the scene
    /// again for its types and its reference state, loads the checkpoint as that
    /// simulation and runs it to the end, continuing the CSV and VTK series in the
    /// checkpoint's folder. `steps` changes the run's length (in steps from the start of
    /// the run, not from the checkpoint).
    ///
    /// ```
    /// let e = dem_cli::SceneFile::resume("no/such/checkpoint.ckpt", None, &Default::default())
    ///     .unwrap_err();
    /// assert!(e.to_string().starts_with("no/such/checkpoint.toml: "), "{e}");
    /// ```
    pub fn resume(
        checkpoint: impl AsRef<Path>,
        steps: Option<u64>,
        options: &RunOptions,
    ) -> Result<RunReport, SceneError> {
        let checkpoint = checkpoint.as_ref();
        let run = RunFile::read(checkpoint)?;
        let mut file =
            Self::parse(&run.scene, run.scene_path.as_deref().map(Path::new)).map_err(|e| {
                SceneError::Resume {
                    path: run_file(checkpoint).display().to_string(),
                    reason: format!("its scene does not read: {e}"),
                }
            })?;
        file = file.with_steps(steps.unwrap_or(run.steps));
        let job = Job::Resume {
            checkpoint: checkpoint.to_path_buf(),
            options: options.clone(),
        };
        match file.job(job)? {
            Outcome::Ran(report) => Ok(*report),
            Outcome::Checked(_) => unreachable!("a resume job runs"),
        }
    }

    fn job(&self, job: Job) -> Result<Outcome, SceneError> {
        let dir = match &job {
            Job::Check => None,
            Job::Run(options) => Some(self.output_dir(options)),
            // A resumed run writes where its checkpoint is.
            Job::Resume { checkpoint, .. } => Some(match checkpoint.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            }),
        };
        let output = match (dir, &self.scene.output) {
            (Some(dir), Some(o)) => Some(Output {
                dir,
                csv: o.csv_every.map(|every| (every, o.energy_csv.clone())),
                vtk_every: o.vtk_every,
                checkpoint_every: o.checkpoint_every,
                plots: o.plots.clone(),
                title: self.scene.title.clone(),
                scene: self.text.clone(),
                scene_path: self.path.as_ref().map(|p| p.display().to_string()),
            }),
            _ => None,
        };
        let located = |e: SceneError| e.located(&self.text);
        let prepared = prepare::prepare(&self.scene).map_err(located)?;
        runner::dispatch(prepared, output, job).map_err(located)
    }
}

/// The run file beside a checkpoint: `checkpoint.toml` for `checkpoint.ckpt`. `dem run`
/// writes it when the scene asks for checkpoints; `dem resume` reads it to know which
/// scene (and so which laws) the checkpoint is of.
///
/// ```
/// use std::path::Path;
/// assert_eq!(dem_cli::run_file("out/a/checkpoint.ckpt"), Path::new("out/a/checkpoint.toml"));
/// ```
pub fn run_file(checkpoint: impl AsRef<Path>) -> PathBuf {
    checkpoint.as_ref().with_extension("toml")
}

/// What `dem resume` needs besides the checkpoint: the scene's text as it was run and the
/// run's length, in a TOML file of its own beside the checkpoint ([`run_file`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RunFile {
    /// The run's length in steps (from its start).
    pub steps: u64,
    /// The scene file it was read from, if any (for messages only).
    #[serde(default)]
    pub scene_path: Option<String>,
    /// The scene's text, verbatim.
    pub scene: String,
}

impl RunFile {
    /// Reads the run file of `checkpoint`.
    pub(crate) fn read(checkpoint: &Path) -> Result<Self, SceneError> {
        let path = run_file(checkpoint);
        let text = std::fs::read_to_string(&path).map_err(|source| SceneError::Io {
            path: path.display().to_string(),
            source,
        })?;
        toml::from_str(&text).map_err(|e| SceneError::Resume {
            path: path.display().to_string(),
            reason: format!("not a run file of `dem run`: {e}"),
        })
    }

    /// Writes the run file of `checkpoint`.
    pub(crate) fn write(&self, checkpoint: &Path) -> Result<(), SceneError> {
        let path = run_file(checkpoint);
        let text = format!(
            "# Written by `dem run`: the run that `dem resume {}` continues.\n{}",
            checkpoint.display(),
            toml::to_string(self).expect("a run file serializes")
        );
        std::fs::write(&path, text).map_err(|source| SceneError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}
