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
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use crate::SceneError;
use crate::prepare::{Cohesion, Length, Normal, Prepared, Tangential};
use crate::scene::IntegratorSpec;

/// What to do with the built simulation.
#[derive(Clone, Debug)]
pub(crate) enum Job {
    /// Build it only.
    Check,
    /// Run it.
    Run(RunOptions),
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
    /// The energy CSV written, and its number of data rows.
    pub csv: Option<(PathBuf, usize)>,
    /// The walls' CSV written (same rows).
    pub walls_csv: Option<PathBuf>,
}

impl std::fmt::Display for RunReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let e = &self.energy;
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
        if let Some(path) = &self.walls_csv {
            write!(f, "\nwrote {}", path.display())?;
        }
        Ok(())
    }
}

/// The outcome of a job.
pub(crate) enum Outcome {
    Checked(CheckReport),
    Ran(RunReport),
}

/// Where the output goes.
pub(crate) struct Output {
    pub dir: PathBuf,
    pub every: u64,
    pub file: String,
    pub walls_file: Option<String>,
}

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
fn with_normal<N: NormalLaw + Clone>(
    n: N,
    p: Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError> {
    match p.tangential {
        Tangential::Frictionless => with_law(Composite::new(n, Frictionless), p, output, job),
        Tangential::CoulombSpring(t) => with_law(Composite::new(n, t), p, output, job),
        Tangential::ViscousCoulomb(t) => with_law(Composite::new(n, t), p, output, job),
    }
}

/// The cohesion model and its bonds, from the specimen's adjacency.
fn with_law<C: ContactLaw + Clone>(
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
fn with_cohesion<C: ContactLaw + Clone, B: CohesionModel + Clone>(
    law: C,
    model: B,
    bonds: dem_core::Bonds<B>,
    p: Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError>
where
    B::Bond: Clone,
{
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

/// One row of the energy CSV.
#[derive(Serialize)]
struct EnergyRow {
    step: u64,
    time_s: f64,
    #[serde(rename = "kinetic_J")]
    kinetic: f64,
    #[serde(rename = "elastic_J")]
    elastic: f64,
    #[serde(rename = "gravity_work_J")]
    gravity_work: f64,
    #[serde(rename = "driver_work_J")]
    driver_work: f64,
    #[serde(rename = "damping_dissipation_J")]
    damping_dissipation: f64,
    #[serde(rename = "friction_dissipation_J")]
    friction_dissipation: f64,
    #[serde(rename = "bond_dissipation_J")]
    bond_dissipation: f64,
    #[serde(rename = "balance_J")]
    balance: f64,
    contacts: usize,
    bonds: usize,
    broken_bonds: u64,
}

fn energy_row<C: ContactLaw, B: CohesionModel, I: Integrator>(
    s: &Simulation<C, B, I>,
) -> EnergyRow {
    let e = s.energy();
    EnergyRow {
        step: s.step_count(),
        time_s: s.time(),
        kinetic: e.kinetic,
        elastic: e.elastic,
        gravity_work: e.gravity_work,
        driver_work: e.driver_work,
        damping_dissipation: e.damping_dissipation,
        friction_dissipation: e.friction_dissipation,
        bond_dissipation: e.bond_dissipation,
        balance: e.balance(),
        contacts: s.contact_count(),
        bonds: s.bond_count(),
        broken_bonds: s.broken_bond_count(),
    }
}

/// One row of the walls' CSV: step, time, and per wall its displacement and the force of
/// the particles on it.
fn wall_row<C: ContactLaw, B: CohesionModel, I: Integrator>(
    s: &Simulation<C, B, I>,
) -> Vec<String> {
    let mut row = vec![s.step_count().to_string(), s.time().to_string()];
    for k in 0..s.walls().len() {
        let (d, f) = (s.wall_displacement(k), s.wall_force(k));
        row.extend([d.x, d.y, f.x, f.y].map(|v| v.to_string()));
    }
    row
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
fn simulate<C, B, I>(
    builder: SimulationBuilder<C, B, I>,
    p: &Prepared,
    output: Option<Output>,
    job: Job,
) -> Result<Outcome, SceneError>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    I: Integrator + Clone,
{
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
    let mut sim = builder.dt(dt).build().map_err(|e| {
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
    let options = match job {
        Job::Check => return Ok(Outcome::Checked(check)),
        Job::Run(options) => options,
    };
    if options.announce {
        println!("{check}");
    }

    let mut writer = match &output {
        Some(o) => {
            std::fs::create_dir_all(&o.dir).map_err(|source| SceneError::Io {
                path: o.dir.display().to_string(),
                source,
            })?;
            let path = o.dir.join(&o.file);
            let w = csv::Writer::from_path(&path).map_err(|source| SceneError::Csv {
                path: path.display().to_string(),
                source,
            })?;
            Some((w, path))
        }
        None => None,
    };
    let csv_error = |path: &Path, source: csv::Error| SceneError::Csv {
        path: path.display().to_string(),
        source,
    };
    let walls_path = output
        .as_ref()
        .and_then(|o| Some(o.dir.join(o.walls_file.as_ref()?)));
    let mut walls_writer = match walls_path {
        Some(path) => {
            let mut w = csv::Writer::from_path(&path).map_err(|e| csv_error(&path, e))?;
            let mut header = vec!["step".to_owned(), "time_s".to_owned()];
            for k in 0..sim.walls().len() {
                for column in ["dx_m", "dy_m", "fx_N", "fy_N"] {
                    header.push(format!("wall{k}_{column}"));
                }
            }
            w.write_record(&header).map_err(|e| csv_error(&path, e))?;
            Some((w, path))
        }
        None => None,
    };
    let mut rows = 0usize;
    if let Some((w, path)) = &mut writer {
        w.serialize(energy_row(&sim))
            .map_err(|e| csv_error(path, e))?;
        rows += 1;
    }
    if let Some((w, path)) = &mut walls_writer {
        w.write_record(wall_row(&sim))
            .map_err(|e| csv_error(path, e))?;
    }
    let bar = if options.progress {
        let bar = ProgressBar::new(steps);
        bar.set_style(
            ProgressStyle::with_template(
                "{wide_bar} {pos}/{len} steps, t = {msg} s, {per_sec}, {eta} left",
            )
            .expect("a valid template"),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let started = Instant::now();
    let every = output.as_ref().map_or(u64::MAX, |o| o.every);
    let tick = (steps / 500).max(1);
    let mut failed: Option<(PathBuf, csv::Error)> = None;
    let record = Every::new(every, |s: &Simulation<C, B, I>| {
        if let Some((w, path)) = &mut writer
            && let Err(e) = w.serialize(energy_row(s))
        {
            failed = Some((path.clone(), e));
            return Flow::Stop;
        }
        if let Some((w, path)) = &mut walls_writer
            && let Err(e) = w.write_record(wall_row(s))
        {
            failed = Some((path.clone(), e));
            return Flow::Stop;
        }
        rows += 1;
        Flow::Continue
    });
    let progress = Every::new(tick, |s: &Simulation<C, B, I>| {
        bar.set_position(s.step_count());
        bar.set_message(format!("{:.5}", s.time()));
    });
    let taken = sim.run(steps, &mut (record, progress));
    bar.finish_and_clear();
    let taken = taken.map_err(|e| SceneError::simulation("the run", e))?;
    if let Some((path, e)) = failed {
        return Err(csv_error(&path, e));
    }
    let walls_csv = match walls_writer {
        Some((mut w, path)) => {
            w.flush().map_err(|source| SceneError::Io {
                path: path.display().to_string(),
                source,
            })?;
            Some(path)
        }
        None => None,
    };
    let csv = match writer {
        Some((mut w, path)) => {
            w.flush().map_err(|source| SceneError::Io {
                path: path.display().to_string(),
                source,
            })?;
            Some((path, rows))
        }
        None => None,
    };
    Ok(Outcome::Ran(RunReport {
        check,
        steps: taken,
        time: sim.time(),
        seconds: started.elapsed().as_secs_f64(),
        energy: *sim.energy(),
        broken_bonds: sim.broken_bond_count(),
        csv,
        walls_csv,
    }))
}
