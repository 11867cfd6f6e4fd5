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
//! ```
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
            Outcome::Ran(report) => Ok(report),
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

    fn job(&self, job: Job) -> Result<Outcome, SceneError> {
        let output = match (&job, &self.scene.output) {
            (Job::Run(options), Some(o)) => Some(Output {
                dir: self.output_dir(options),
                every: o.every,
                file: o.energy_csv.clone(),
                walls_file: o.walls_csv.clone(),
            }),
            _ => None,
        };
        let located = |e: SceneError| e.located(&self.text);
        let prepared = prepare::prepare(&self.scene).map_err(located)?;
        runner::dispatch(prepared, output, job).map_err(located)
    }
}
