//! From a prepared scene to the generic `Simulation<C, B, I>`, checked or run.
//!
//! The scene's choices (normal law × tangential law × cohesion model × integrator) are
//! mapped onto the library's types by one `match` per choice, each arm calling the next
//! stage with a concrete type, down to one generic [`simulate`]`::<C, B, I>`: every
//! combination is compiled as the library's own monomorphised `Simulation`, and the hot
//! loop has no trait objects.

use std::path::{Path, PathBuf};
use std::time::Instant;

use dem_core::cohesion::CohesionModel;
use dem_core::prelude::*;
use dem_core::{SimulationBuilder, StepEstimate, bonds_from_adjacency};
use dem_io::vtk::BondDamage;
use dem_io::{CsvSeries, Reference, VtkSeries};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::prepare::{Cohesion, Length, Normal, Prepared, Tangential};
use crate::scene::{IntegratorSpec, PlotKind, PlotsSpec};
use crate::{RunFile, SceneError};

/// What to do with the built simulation.
#[derive(Clone, Debug)]
pub(crate) enum Job {
    /// Build it only.
    Check,
    /// Run it.
    Run(RunOptions),
    /// Load the checkpoint as the built simulation's types and run it on.
    Resume {
        checkpoint: PathBuf,
        options: RunOptions,
    },
}

/// A contact law a checkpoint can hold.
pub(crate) trait SavedLaw:
    ContactLaw<State: Serialize + DeserializeOwned> + Clone + Serialize + DeserializeOwned
{
}
impl<T> SavedLaw for T where
    T: ContactLaw<State: Serialize + DeserializeOwned> + Clone + Serialize + DeserializeOwned
{
}

/// A cohesion model a checkpoint can hold, whose bonds report their damage to the VTK
/// output.
pub(crate) trait SavedModel:
    CohesionModel<Bond: Serialize + DeserializeOwned + BondDamage>
    + Clone
    + Serialize
    + DeserializeOwned
{
}
impl<T> SavedModel for T where
    T: CohesionModel<Bond: Serialize + DeserializeOwned + BondDamage>
        + Clone
        + Serialize
        + DeserializeOwned
{
}

/// An integrator a checkpoint can hold.
pub(crate) trait SavedIntegrator:
    Integrator<State: Serialize + DeserializeOwned> + Clone + Serialize + DeserializeOwned
{
}
impl<T> SavedIntegrator for T where
    T: Integrator<State: Serialize + DeserializeOwned> + Clone + Serialize + DeserializeOwned
{
}

/// How `dem run` runs a scene.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// The output folder (overrides the scene's `output.dir`).
    pub out: Option<PathBuf>,
    /// Whether to draw the progress bar (on stderr, when it is a terminal).
    pub progress: bool,
    /// Whether to print the scene as built (the [`CheckReport`]) to stdout before the run
    /// starts, as `dem run` does.
    pub announce: bool,
}

/// What `dem check` found: the scene as built.
#[derive(Clone, Debug)]
pub struct CheckReport {
    /// Particles.
    pub particles: usize,
    /// Bonds.
    pub bonds: usize,
    /// Walls.
    pub walls: usize,
    /// The names of the laws, model and integrator.
    pub model: String,
    /// The estimated largest stable step.
    pub estimate: StepEstimate,
    /// The time step the run uses.
    pub dt: f64,
    /// The steps the run takes.
    pub steps: u64,
}

impl std::fmt::Display for CheckReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} particles, {} bonds, {} walls; {}",
            self.particles, self.bonds, self.walls, self.model
        )?;
        writeln!(f, "stable step estimate: {}", self.estimate)?;
        write!(
            f,
            "Δt = {:.4e} s ({:.3} of the estimate), {} steps, {:.6} s simulated",
            self.dt,
            self.dt / self.estimate.dt,
            self.steps,
            self.dt * self.steps as f64
        )
    }
}

/// What `dem run` did.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// The scene as built.
    pub check: CheckReport,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time at the end (s).
    pub time: f64,
    /// Wall-clock time of the run (s).
    pub seconds: f64,
    /// The energy ledger at the end.
    pub energy: EnergyLedger,
    /// Broken bonds at the end.
    pub broken_bonds: u64,
    /// The step the run was resumed at (`dem resume`), if it was.
    pub resumed_at: Option<u64>,
    /// The CSV time series written, and its number of data rows.
    pub csv: Option<(PathBuf, usize)>,
    /// The VTK series written (its `.pvd`), and its number of frames.
    pub vtk: Option<(PathBuf, usize)>,
    /// The checkpoint written last.
    pub checkpoint: Option<PathBuf>,
    /// The plots written at the end (`[output] plots`).
    pub plots: Vec<PathBuf>,
}

impl std::fmt::Display for RunReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let e = &self.energy;
        if let Some(k) = self.resumed_at {
            write!(f, "resumed at step {k}: ")?;
        }
        writeln!(
            f,
            "{} steps, t = {:.6} s, in {:.2} s ({:.0} steps/s)",
            self.steps,
            self.time,
            self.seconds,
            self.steps as f64 / self.seconds.max(1e-9)
        )?;
        writeln!(f, "energy ledger at the end (J):")?;
        writeln!(f, "  kinetic              {:>13.6e}", e.kinetic)?;
        writeln!(f, "  elastic              {:>13.6e}", e.elastic)?;
        writeln!(f, "  work of gravity      {:>13.6e}", e.gravity_work)?;
        writeln!(f, "  work of drivers      {:>13.6e}", e.driver_work)?;
        writeln!(f, "  dissipated, damping  {:>13.6e}", e.damping_dissipation)?;
        writeln!(
            f,
            "  dissipated, friction {:>13.6e}",
            e.friction_dissipation
        )?;
        writeln!(f, "  dissipated, bonds    {:>13.6e}", e.bond_dissipation)?;
        if e.load_work != 0.0 {
            writeln!(f, "  work of loads        {:>13.6e}", e.load_work)?;
        }
        if e.numerical_damping != 0.0 {
            writeln!(f, "  numerical damping    {:>13.6e}", e.numerical_damping)?;
        }
        if e.removed != 0.0 {
            writeln!(f, "  removed particles    {:>13.6e}", e.removed)?;
        }
        write!(f, "  balance              {:>13.6e}", e.balance())?;
        if self.check.bonds > 0 {
            write!(
                f,
                "\nbroken bonds: {} of {}",
                self.broken_bonds, self.check.bonds
            )?;
        }
        if let Some((path, rows)) = &self.csv {
            write!(f, "\nwrote {} ({rows} rows)", path.display())?;
        }
        if let Some((path, frames)) = &self.vtk {
            write!(
                f,
                "\nwrote {} ({frames} frames; open it in ParaView)",
                path.display()
            )?;
        }
        if let Some(path) = &self.checkpoint {
            write!(
                f,
                "\nwrote {} (`dem resume {}` continues the run)",
                path.display(),
                path.display()
            )?;
        }
        for path in &self.plots {
            write!(f, "\nwrote {}", path.display())?;
        }
        Ok(())
    }
}

/// The outcome of a job.
pub(crate) enum Outcome {
    Checked(CheckReport),
    Ran(Box<RunReport>),
}

/// Where the output goes, and how often.
pub(crate) struct Output {
    pub dir: PathBuf,
    /// Steps between rows of the CSV, and its file name in `dir`.
    pub csv: Option<(u64, String)>,
    pub vtk_every: Option<u64>,
    pub checkpoint_every: Option<u64>,
    /// The plots written at the end, and the scene's title for them.
    pub plots: PlotsSpec,
    pub title: Option<String>,
    /// The scene's text, for the run file beside the checkpoint.
    pub scene: String,
    pub scene_path: Option<String>,
}

/// The checkpoint's file name in the output folder.
pub(crate) const CHECKPOINT_FILE: &str = "checkpoint.ckpt";
/// The VTK series' folder in the output folder.
pub(crate) const VTK_DIR: &str = "vtk";
/// The plots' file names in the output folder.
pub(crate) const ENERGY_PLOT: &str = "energy.svg";
pub(crate) const SPECIMEN_PLOT: &str = "specimen.svg";
pub(crate) const CRACKS_PLOT: &str = "cracks.svg";

/// The scene's choices onto the library's types: the normal law.
pub(crate) fn dispatch(
    p: Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError> {
    match p.normal {
        Normal::FengOwen(n) => with_normal(n, p, output, job),
        Normal::TillemansHerrmann(n) => with_normal(n, p, output, job),
    }
}

/// The tangential law.
fn with_normal<N>(
    n: N,
    p: Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError>
where
    N: NormalLaw<State: Serialize + DeserializeOwned> + Clone + Serialize + DeserializeOwned,
{
    match p.tangential {
        Tangential::Frictionless => with_law(Composite::new(n, Frictionless), p, output, job),
        Tangential::CoulombSpring(t) => with_law(Composite::new(n, t), p, output, job),
        Tangential::ViscousCoulomb(t) => with_law(Composite::new(n, t), p, output, job),
    }
}

/// The cohesion model and its bonds, from the specimen's adjacency.
fn with_law<C: SavedLaw>(
    law: C,
    p: Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError> {
    match p.cohesion.clone() {
        Cohesion::None => with_cohesion(law, NoCohesion, Vec::new(), p, output, job),
        Cohesion::BrittleBeam(m) => {
            let bonds = bonds(&m, &p)?;
            with_cohesion(law, m, bonds, p, output, job)
        }
        Cohesion::DamageBeam(m) => {
            let bonds = bonds(&m, &p)?;
            with_cohesion(law, m, bonds, p, output, job)
        }
        Cohesion::SofteningInterface(m) => {
            let bonds = bonds(&m, &p)?;
            with_cohesion(law, m, bonds, p, output, job)
        }
    }
}

fn bonds<B: CohesionModel>(model: &B, p: &Prepared) -> Result<dem_core::Bonds<B>, SceneError> {
    let specimen = p
        .specimen
        .as_ref()
        .expect("checked by prepare: cohesion needs a tessellation");
    bonds_from_adjacency(model, specimen, p.thickness)
        .map_err(|e| SceneError::simulation("`cohesion`: making the bonds", e.into()))
}

/// The integrator.
fn with_cohesion<C: SavedLaw, B: SavedModel>(
    law: C,
    model: B,
    bonds: dem_core::Bonds<B>,
    p: Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError> {
    let mut builder = Simulation::builder(law)
        .particles(p.particles.iter().cloned())
        .gravity(p.gravity)
        .cohesion(model, bonds);
    for (wall, motion) in &p.walls {
        builder = builder.moving_wall(*wall, *motion);
    }
    for (members, motion) in &p.motions {
        builder = builder.motion(members, *motion);
    }
    if let Some(plate) = p.plate {
        builder = builder.background_plate(plate);
    }
    match p.integrator {
        IntegratorSpec::Gear => simulate(builder.integrator(GearPc5::default()), &p, output, job),
        IntegratorSpec::Verlet => simulate(builder.integrator(VelocityVerlet), &p, output, job),
    }
}

fn model_name(p: &Prepared) -> String {
    let normal = match p.normal {
        Normal::FengOwen(_) => "FengOwen",
        Normal::TillemansHerrmann(_) => "TillemansHerrmann",
    };
    let tangential = match p.tangential {
        Tangential::Frictionless => "Frictionless",
        Tangential::CoulombSpring(_) => "CoulombSpring",
        Tangential::ViscousCoulomb(_) => "ViscousCoulomb",
    };
    let cohesion = match p.cohesion {
        Cohesion::None => "NoCohesion",
        Cohesion::BrittleBeam(_) => "BrittleBeam",
        Cohesion::DamageBeam(_) => "DamageBeam",
        Cohesion::SofteningInterface(_) => "SofteningInterface",
    };
    let integrator = match p.integrator {
        IntegratorSpec::Gear => "GearPc5",
        IntegratorSpec::Verlet => "VelocityVerlet",
    };
    format!("Simulation<Composite<{normal}, {tangential}>, {cohesion}, {integrator}>")
}

/// The one generic function every combination ends in: sets Δt (given, or a fraction of
/// the estimate), builds (which checks Δt and the initial overlaps), and checks or runs.
fn simulate<C: SavedLaw, B: SavedModel, I: SavedIntegrator>(
    builder: SimulationBuilder<C, B, I>,
    p: &Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError> {
    let dt = match p.dt {
        Some(dt) => dt,
        None => {
            let estimate = builder.stable_dt().map_err(|e| {
                SceneError::simulation(format!("`{}`: building the scene", p.specimen_key), e)
            })?;
            if !estimate.dt.is_finite() {
                return Err(SceneError::value(
                    "run.dt",
                    None,
                    "nothing in the scene is stiff, so there is no stable step to estimate: give `dt` in seconds",
                ));
            }
            p.fraction * estimate.dt
        }
    };
    let sim = builder.dt(dt).build().map_err(|e| {
        let context = match e {
            DemError::TimeStepTooLarge { .. } => "`run.dt`".to_owned(),
            DemError::Guard(_) => format!("`{}`: the initial state", p.specimen_key),
            _ => "building the scene".to_owned(),
        };
        SceneError::simulation(context, e)
    })?;
    let steps = match p.length {
        Length::Steps(n) => n,
        Length::Time(t) => (t / dt - 1e-9).ceil().max(0.0) as u64,
    };
    let check = CheckReport {
        particles: sim.particle_count(),
        bonds: sim.bond_count(),
        walls: sim.walls().len(),
        model: model_name(p),
        estimate: sim.stable_dt(),
        dt,
        steps,
    };
    let (options, checkpoint) = match job {
        Job::Check => return Ok(Outcome::Checked(check)),
        Job::Run(options) => (options, None),
        Job::Resume {
            checkpoint,
            options,
        } => (options, Some(checkpoint)),
    };
    if options.announce {
        println!("{check}");
    }
    run(sim, check, p, output, &options, checkpoint)
}

/// Runs `start` (the scene as built) or, with `checkpoint`, the state saved there, to the
/// run's end, writing the output.
fn run<C: SavedLaw, B: SavedModel, I: SavedIntegrator>(
    start: Simulation<C, B, I>,
    check: CheckReport,
    p: &Prepared,
    output: Option<Output>,
    options: &RunOptions,
    checkpoint: Option<PathBuf>,
) -> Result<Outcome, SceneError> {
    let steps = check.steps;
    // Displacements and broken bonds are measured from the start of the run, also when
    // it is resumed: the scene built again is that start.
    let mut reference = Reference::of(&start);
    let start_positions: Vec<DVec2> = (0..start.particle_count())
        .map(|i| start.position(i))
        .collect();
    let start_poses = dem_plot::poses(&start);
    let reference_bonds = reference.bonds().to_vec();
    if let Some(specimen) = &p.specimen {
        reference = reference.with_groups(specimen.groups())?;
    }
    let mut sim = match &checkpoint {
        None => start,
        Some(path) => {
            dem_io::load_checkpoint::<C, B, I>(path).map_err(|source| SceneError::Checkpoint {
                path: path.display().to_string(),
                source,
            })?
        }
    };
    let resumed_at = checkpoint.as_ref().map(|_| sim.step_count());
    let resumed = resumed_at.is_some();

    let dir = output.as_ref().map(|o| o.dir.clone());
    if let Some(dir) = &dir {
        std::fs::create_dir_all(dir).map_err(|source| SceneError::Io {
            path: dir.display().to_string(),
            source,
        })?;
    }
    let mut csv = match output
        .as_ref()
        .and_then(|o| Some((&o.dir, o.csv.as_ref()?)))
    {
        Some((dir, (every, name))) => {
            let path = dir.join(name);
            Some(if resumed {
                CsvSeries::continuing(&path, *every, &sim)?
            } else {
                let mut series = CsvSeries::create(&path, *every, &sim)?;
                series.write(&sim)?;
                series
            })
        }
        None => None,
    };
    let mut vtk = match output.as_ref().and_then(|o| Some((&o.dir, o.vtk_every?))) {
        Some((dir, every)) => {
            let series = VtkSeries::new(dir.join(VTK_DIR), every)?.with_reference(reference);
            Some(if resumed {
                series.continuing(&sim)?
            } else {
                let mut series = series;
                series.write(&sim)?;
                series
            })
        }
        None => None,
    };
    let saving = output
        .as_ref()
        .and_then(|o| Some((o.dir.join(CHECKPOINT_FILE), o.checkpoint_every?)));
    if let (Some(o), Some((path, _))) = (&output, &saving) {
        RunFile {
            steps,
            scene_path: o.scene_path.clone(),
            scene: o.scene.clone(),
        }
        .write(path)?;
    }
    let save = |path: &Path, s: &Simulation<C, B, I>| {
        dem_io::save_checkpoint(path, s).map_err(|source| SceneError::Checkpoint {
            path: path.display().to_string(),
            source,
        })
    };

    let start_step = sim.step_count();
    let to_go = steps.saturating_sub(start_step);
    let bar = if options.progress {
        let bar = ProgressBar::new(steps);
        bar.set_style(
            ProgressStyle::with_template(
                "{wide_bar} {pos}/{len} steps, t = {msg} s, {per_sec}, {eta} left",
            )
            .expect("a valid template"),
        );
        bar.set_position(start_step);
        bar.reset_eta();
        bar
    } else {
        ProgressBar::hidden()
    };
    let started = Instant::now();
    let tick = (to_go / 500).max(1);
    let interval = |every: Option<u64>| every.unwrap_or(u64::MAX);
    let csv_every = interval(output.as_ref().and_then(|o| Some(o.csv.as_ref()?.0)));
    let vtk_every = interval(output.as_ref().and_then(|o| o.vtk_every));
    let write_csv = Every::new(csv_every, |s: &Simulation<C, B, I>| match &mut csv {
        Some(c) => c.write(s),
        None => Ok(()),
    });
    let write_vtk = Every::new(vtk_every, |s: &Simulation<C, B, I>| match &mut vtk {
        Some(v) => v.write(s),
        None => Ok(()),
    });
    let write_checkpoint = Every::new(
        saving.as_ref().map_or(u64::MAX, |(_, every)| *every),
        |s: &Simulation<C, B, I>| match &saving {
            Some((path, _)) => save(path, s).map_err(|e| DemError::observer(e.to_string())),
            None => Ok(()),
        },
    );
    let progress = Every::new(tick, |s: &Simulation<C, B, I>| {
        bar.set_position(s.step_count());
        bar.set_message(format!("{:.5}", s.time()));
    });
    // The energy chart's samples: at the CSV's rows, else about 500 over the run.
    let plots = output.as_ref().map(|o| o.plots.clone()).unwrap_or_default();
    let mut energy: Vec<(f64, EnergyLedger)> = vec![(sim.time(), *sim.energy())];
    let energy_every = if plots.wants(PlotKind::Energy) {
        output
            .as_ref()
            .and_then(|o| Some(o.csv.as_ref()?.0))
            .unwrap_or((steps / 500).max(1))
    } else {
        u64::MAX
    };
    let record_energy = Every::new(energy_every, |s: &Simulation<C, B, I>| {
        energy.push((s.time(), *s.energy()));
    });
    let taken = sim.run(
        to_go,
        &mut (
            write_csv,
            write_vtk,
            write_checkpoint,
            progress,
            record_energy,
        ),
    );
    bar.finish_and_clear();
    let taken = taken.map_err(|e| SceneError::simulation("the run", e))?;
    // The state at the end, for `dem resume --steps` to go on from (unless just saved).
    if let Some((path, every)) = &saving
        && (taken == 0 || !sim.step_count().is_multiple_of(*every))
    {
        save(path, &sim)?;
    }
    let plots = match &dir {
        Some(dir) => {
            let csv_path = csv.as_ref().map(|c| c.path().to_path_buf());
            let title = output
                .as_ref()
                .and_then(|o| o.title.clone())
                .unwrap_or_else(|| "dem run".to_owned());
            let start = Start {
                positions: &start_positions,
                poses: &start_poses,
                bonds: reference_bonds,
            };
            write_plots(
                &sim,
                p,
                &plots,
                dir,
                &title,
                energy,
                csv_path.as_deref(),
                &start,
            )?
        }
        None => Vec::new(),
    };
    Ok(Outcome::Ran(Box::new(RunReport {
        check,
        steps: taken,
        time: sim.time(),
        seconds: started.elapsed().as_secs_f64(),
        energy: *sim.energy(),
        broken_bonds: sim.broken_bond_count(),
        resumed_at,
        csv: csv.map(|c| (c.path().to_path_buf(), c.rows())),
        vtk: vtk.map(|v| (v.pvd_path(), v.frame_count())),
        checkpoint: saving.map(|(path, _)| path),
        plots,
    })))
}

/// The state at the start of the run, which the plots compare with.
struct Start<'a> {
    positions: &'a [DVec2],
    poses: &'a [Pose],
    /// The bonds then, sorted.
    bonds: Vec<[u32; 2]>,
}

/// Writes the plots of `plots` into `dir` and returns their files: the energy chart
/// (from the CSV when the run wrote one, so that a resumed run's chart covers the whole
/// run; else from `energy`), the specimen at the end coloured by the displacement since
/// the start, and the crack pattern when the scene has bonds.
#[allow(clippy::too_many_arguments)]
fn write_plots<C: SavedLaw, B: SavedModel, I: SavedIntegrator>(
    sim: &Simulation<C, B, I>,
    p: &Prepared,
    plots: &PlotsSpec,
    dir: &Path,
    title: &str,
    energy: Vec<(f64, EnergyLedger)>,
    csv: Option<&Path>,
    start: &Start<'_>,
) -> Result<Vec<PathBuf>, SceneError> {
    let mut written = Vec::new();
    if plots.wants(PlotKind::Energy) {
        let samples = match csv {
            Some(path) => energy_from_csv(path)?,
            None => energy,
        };
        let path = dir.join(ENERGY_PLOT);
        let mut chart =
            dem_plot::LineChart::new(format!("{title}: energy"), "time (s)", "energy (J)");
        chart.series = dem_plot::energy_series(&samples);
        dem_plot::write_line_chart(&path, &chart)?;
        written.push(path);
    }
    let polygons = dem_plot::polygons(sim);
    if plots.wants(PlotKind::Specimen) {
        let path = dir.join(SPECIMEN_PLOT);
        let field = dem_plot::Field::new(
            dem_plot::displacements(sim, start.positions),
            "displacement since the start (m)",
        );
        let plot = dem_plot::SpecimenPlot::new(
            format!("{title}: t = {:.6} s", sim.time()),
            polygons.clone(),
        )
        .fill(dem_plot::Fill::Field(field))
        .clipped_walls(sim.walls());
        dem_plot::write_specimen(&path, &plot)?;
        written.push(path);
    }
    if plots.wants(PlotKind::Cracks) && !start.bonds.is_empty() {
        let path = dir.join(CRACKS_PLOT);
        let broken = dem_plot::broken_bonds(&start.bonds, sim);
        let cracks = match &p.specimen {
            Some(specimen) => dem_plot::shared_edge_segments(
                specimen.adjacency(),
                start.poses,
                &dem_plot::poses(sim),
                &broken,
            ),
            None => dem_plot::centroid_segments(sim, &broken),
        };
        let plot = dem_plot::crack_pattern(
            format!(
                "{title}: {} broken bonds at t = {:.6} s",
                broken.len(),
                sim.time()
            ),
            polygons,
            cracks,
        )
        .clipped_walls(sim.walls());
        dem_plot::write_specimen(&path, &plot)?;
        written.push(path);
    }
    Ok(written)
}

/// The energy ledger's rows of the CSV time series `path`.
fn energy_from_csv(path: &Path) -> Result<Vec<(f64, EnergyLedger)>, SceneError> {
    let csv_error = |source| dem_io::OutputError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::Reader::from_path(path).map_err(csv_error)?;
    reader
        .deserialize::<dem_io::Row>()
        .map(|row| {
            let r = row.map_err(csv_error)?;
            let e = EnergyLedger {
                kinetic: r.kinetic,
                elastic: r.elastic,
                gravity_work: r.gravity_work,
                driver_work: r.driver_work,
                damping_dissipation: r.damping_dissipation,
                friction_dissipation: r.friction_dissipation,
                bond_dissipation: r.bond_dissipation,
                load_work: r.load_work,
                numerical_damping: r.numerical_damping,
                removed: r.removed,
            };
            Ok((r.time_s, e))
        })
        .collect()
}
