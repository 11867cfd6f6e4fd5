//! # CSV time series: the energy ledger, the walls and the counts, row by row
//!
//! ## Overview
//! A [`CsvSeries`] is an [`Observer`] that writes one row every n steps to a CSV file
//! (with the `csv` crate and serde): the step, the time, every term of the
//! [`EnergyLedger`] and its balance, the numbers of contacts,
//! bonds and broken bonds, and for each wall its position, displacement and the force of
//! the particles on it. Each column's name carries its unit:
//!
//! | columns | meaning |
//! | --- | --- |
//! | `step`, `time_s` | steps taken, simulated time (s) |
//! | `kinetic_J`, `elastic_J` | kinetic and stored elastic energy (J) |
//! | `gravity_work_J`, `driver_work_J`, `load_work_J` | work of gravity, of the prescribed motions and of the external loads (J) |
//! | `damping_dissipation_J`, `friction_dissipation_J`, `bond_dissipation_J`, `numerical_damping_J` | energy dissipated (J) |
//! | `removed_J` | energy carried out by removed particles (J) |
//! | `balance_J` | kinetic + elastic + dissipated + removed − external work (J): constant when the ledger accounts for everything |
//! | `contacts`, `bonds`, `broken_bonds` | active contacts, intact bonds, bonds broken since the start |
//! | `wall<k>_x_m`, `wall<k>_y_m` | wall k's point (a half-plane's `point`, a segment's `start`), m |
//! | `wall<k>_dx_m`, `wall<k>_dy_m` | how far wall k has moved since the start, m |
//! | `wall<k>_fx_N`, `wall<k>_fy_N` | the force of the particles on wall k at the last step, N |
//!
//! Every float is written as the shortest decimal that reads back to the same bits, so a
//! row holds exactly what the simulation reported. A [`Row`] reads the fixed columns back
//! with serde (`csv::Reader::deserialize`); the wall columns are read by name.
//!
//! ## When to use
//! For numbers to plot or analyse: load–displacement curves from the wall columns, the
//! energy balance, the count of broken bonds. A row is flushed to the file as it is
//! written, so a run that is stopped keeps every row up to its last.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//! use dem_io::{CsvSeries, Row};
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
//! let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::from_position(DVec2::new(0.0, 0.02)), 1000.0);
//! let mut sim = Simulation::builder(law).particle(p)
//!     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
//!     .gravity(DVec2::new(0.0, -9.81)).dt(1e-4).build().unwrap();
//! let path = std::env::temp_dir().join(format!("dem-io-csv-doc-{}.csv", std::process::id()));
//! let mut csv = CsvSeries::create(&path, 10, &sim).unwrap();
//! csv.write(&sim).unwrap(); // the row at step 0
//! sim.run(30, &mut csv).unwrap();
//! drop(csv);
//!
//! let mut reader = csv::Reader::from_path(&path).unwrap();
//! assert_eq!(&reader.headers().unwrap()[19], "wall0_dy_m");
//! let rows: Vec<Row> = reader.deserialize().map(Result::unwrap).collect();
//! assert_eq!(rows.iter().map(|r| r.step).collect::<Vec<_>>(), [0, 10, 20, 30]);
//! assert_eq!(rows[3].kinetic, sim.energy().kinetic);
//! # std::fs::remove_file(&path).unwrap();
//! ```

use std::fs::File;
use std::path::{Path, PathBuf};

use dem_core::cohesion::CohesionModel;
use dem_core::contact::ContactLaw;
use dem_core::geom::Wall;
use dem_core::integrate::Integrator;
use dem_core::{DemError, EnergyLedger, Flow, Observer, Simulation, SimulationView};
use serde::{Deserialize, Serialize};

use crate::OutputError;
use crate::atomic::write_atomically;

/// The fixed columns of a row: the step, the time, the energy ledger and the counts.
///
/// ```
/// # use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0)
///     .with_velocity(DVec2::X, 0.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-4).build().unwrap();
/// let row = dem_io::Row::of(&sim);
/// assert_eq!(row.kinetic, sim.energy().kinetic);
/// assert_eq!(row.balance, sim.energy().balance());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Steps taken.
    pub step: u64,
    /// Simulated time (s).
    pub time_s: f64,
    /// Kinetic energy (J).
    #[serde(rename = "kinetic_J")]
    pub kinetic: f64,
    /// Elastic energy stored in contacts and bonds (J).
    #[serde(rename = "elastic_J")]
    pub elastic: f64,
    /// Work done by gravity (J).
    #[serde(rename = "gravity_work_J")]
    pub gravity_work: f64,
    /// Work done by prescribed motions and moving walls (J).
    #[serde(rename = "driver_work_J")]
    pub driver_work: f64,
    /// Work done by the external loads (J).
    #[serde(rename = "load_work_J")]
    pub load_work: f64,
    /// Energy dissipated by viscous contact damping (J).
    #[serde(rename = "damping_dissipation_J")]
    pub damping_dissipation: f64,
    /// Energy dissipated by friction (J).
    #[serde(rename = "friction_dissipation_J")]
    pub friction_dissipation: f64,
    /// Energy dissipated by bond damage and failure (J).
    #[serde(rename = "bond_dissipation_J")]
    pub bond_dissipation: f64,
    /// Energy taken out by numerical damping (J).
    #[serde(rename = "numerical_damping_J")]
    pub numerical_damping: f64,
    /// Energy carried out by removed particles (J).
    #[serde(rename = "removed_J")]
    pub removed: f64,
    /// kinetic + elastic + dissipated + removed − external work (J).
    #[serde(rename = "balance_J")]
    pub balance: f64,
    /// Active contacts (particle–particle and particle–wall).
    pub contacts: usize,
    /// Intact bonds.
    pub bonds: usize,
    /// Bonds broken since the start.
    pub broken_bonds: u64,
}

/// The names of [`Row`]'s columns, in order.
pub const ROW_COLUMNS: [&str; 16] = [
    "step",
    "time_s",
    "kinetic_J",
    "elastic_J",
    "gravity_work_J",
    "driver_work_J",
    "load_work_J",
    "damping_dissipation_J",
    "friction_dissipation_J",
    "bond_dissipation_J",
    "numerical_damping_J",
    "removed_J",
    "balance_J",
    "contacts",
    "bonds",
    "broken_bonds",
];

/// The columns of each wall, after its prefix `wall<k>_`.
pub const WALL_COLUMNS: [&str; 6] = ["x_m", "y_m", "dx_m", "dy_m", "fx_N", "fy_N"];

impl Row {
    /// The row of `sim` now.
    pub fn of<C: ContactLaw, B: CohesionModel, I: Integrator>(sim: &Simulation<C, B, I>) -> Self {
        let e = sim.energy();
        // Written out in full, so that a new term of the ledger does not compile until it
        // has a column here.
        let EnergyLedger {
            kinetic,
            elastic,
            gravity_work,
            driver_work,
            damping_dissipation,
            friction_dissipation,
            bond_dissipation,
            load_work,
            numerical_damping,
            removed,
        } = *e;
        Self {
            step: sim.step_count(),
            time_s: sim.time(),
            kinetic,
            elastic,
            gravity_work,
            driver_work,
            load_work,
            damping_dissipation,
            friction_dissipation,
            bond_dissipation,
            numerical_damping,
            removed,
            balance: e.balance(),
            contacts: sim.contact_count(),
            bonds: sim.bond_count(),
            broken_bonds: sim.broken_bond_count(),
        }
    }
}

/// The wall columns of `sim` now: per wall, [`WALL_COLUMNS`].
fn wall_values<C: ContactLaw, B: CohesionModel, I: Integrator>(
    sim: &Simulation<C, B, I>,
) -> Vec<f64> {
    let mut v = Vec::with_capacity(6 * sim.walls().len());
    for (k, w) in sim.walls().iter().enumerate() {
        let point = match *w {
            Wall::HalfPlane { point, .. } => point,
            Wall::Segment { start, .. } => start,
        };
        let (d, f) = (sim.wall_displacement(k), sim.wall_force(k));
        v.extend([point.x, point.y, d.x, d.y, f.x, f.y]);
    }
    v
}

/// The header of a series of a scene with `walls` walls.
fn header(walls: usize) -> Vec<String> {
    let mut h: Vec<String> = ROW_COLUMNS.iter().map(|&c| c.to_owned()).collect();
    for k in 0..walls {
        h.extend(WALL_COLUMNS.iter().map(|c| format!("wall{k}_{c}")));
    }
    h
}

/// An [`Observer`] writing a row of the CSV time series every n steps (see the
/// [module docs](self) for the columns). Rows are written at the steps that are multiples
/// of n, counted from the start of the run.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
/// let mut sim = Simulation::builder(law).particle(p).dt(1e-4).build().unwrap();
/// let path = std::env::temp_dir().join(format!("dem-io-csv-series-{}.csv", std::process::id()));
/// let mut csv = dem_io::CsvSeries::create(&path, 5, &sim).unwrap();
/// sim.run(12, &mut csv).unwrap();
/// assert_eq!(csv.rows(), 2);
/// assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 3);
/// # std::fs::remove_file(&path).unwrap();
/// ```
#[derive(Debug)]
pub struct CsvSeries {
    writer: csv::Writer<File>,
    path: PathBuf,
    interval: u64,
    walls: usize,
    rows: usize,
}

impl CsvSeries {
    /// The header of a series of a scene with `walls` walls: [`ROW_COLUMNS`], then
    /// `wall<k>_` and each of [`WALL_COLUMNS`] for every wall.
    ///
    /// ```
    /// let h = dem_io::CsvSeries::header(1);
    /// assert_eq!(h.len(), 16 + 6);
    /// assert_eq!(h[16..], ["wall0_x_m", "wall0_y_m", "wall0_dx_m", "wall0_dy_m", "wall0_fx_N", "wall0_fy_N"]);
    /// ```
    pub fn header(walls: usize) -> Vec<String> {
        header(walls)
    }

    /// A new series in the file `path` (created or truncated, its folder created if
    /// needed) for the scene of `sim`, a row every `every` steps (at least 1). The header
    /// is written at once; no row is (call [`write`](Self::write) for one now).
    pub fn create<C, B, I>(
        path: impl AsRef<Path>,
        every: u64,
        sim: &Simulation<C, B, I>,
    ) -> Result<Self, OutputError>
    where
        C: ContactLaw,
        B: CohesionModel,
        I: Integrator,
    {
        let path = path.as_ref();
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
        }
        let file = File::create(path).map_err(|e| OutputError::io(path, e))?;
        let mut series = Self::over(file, path, every, sim.walls().len());
        series
            .writer
            .write_record(header(series.walls))
            .and_then(|()| series.writer.flush().map_err(csv::Error::from))
            .map_err(|e| series.csv_error(e))?;
        Ok(series)
    }

    /// The series already in the file `path`, continued for a run resumed from a
    /// checkpoint at the state of `sim`: its rows up to `sim`'s step are kept, later ones
    /// (written by the run after the checkpoint) dropped, and new rows are appended. The
    /// file is rewritten atomically first. Without a file at `path`, a new series is
    /// [created](Self::create). Fails with [`OutputError::Continue`] when the file's
    /// header is not the one of this scene.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-4).build().unwrap();
    /// let path = std::env::temp_dir().join(format!("dem-io-csv-continue-{}.csv", std::process::id()));
    /// let mut csv = dem_io::CsvSeries::create(&path, 10, &sim).unwrap();
    /// sim.run(20, &mut csv).unwrap();
    /// let at_20 = sim.clone();
    /// sim.run(10, &mut csv).unwrap();
    /// drop(csv);
    /// // Resumed from a checkpoint at step 20: the row of step 30 goes.
    /// let csv = dem_io::CsvSeries::continuing(&path, 10, &at_20).unwrap();
    /// assert_eq!(csv.rows(), 2);
    /// # std::fs::remove_file(&path).unwrap();
    /// ```
    pub fn continuing<C, B, I>(
        path: impl AsRef<Path>,
        every: u64,
        sim: &Simulation<C, B, I>,
    ) -> Result<Self, OutputError>
    where
        C: ContactLaw,
        B: CohesionModel,
        I: Integrator,
    {
        let path = path.as_ref();
        if !path.exists() {
            return Self::create(path, every, sim);
        }
        let walls = sim.walls().len();
        let expected = header(walls);
        let csv_error = |source| OutputError::Csv {
            path: path.to_path_buf(),
            source,
        };
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(path)
            .map_err(csv_error)?;
        let found: Vec<String> = reader
            .headers()
            .map_err(csv_error)?
            .iter()
            .map(str::to_owned)
            .collect();
        if found != expected {
            return Err(OutputError::Continue {
                path: path.to_path_buf(),
                reason: format!(
                    "its columns are `{}`, those of this scene `{}`",
                    found.join(","),
                    expected.join(",")
                ),
            });
        }
        // The rows up to the checkpoint's step; a last line cut short by a stop is
        // dropped like the rows after the checkpoint.
        let mut kept = Vec::new();
        for record in reader.records() {
            let Ok(record) = record else { break };
            if record.len() != expected.len() {
                break;
            }
            match record[0].parse::<u64>() {
                Ok(step) if step <= sim.step_count() => kept.push(record),
                _ => break,
            }
        }
        let mut out = csv::Writer::from_writer(Vec::new());
        out.write_record(&expected).map_err(csv_error)?;
        for r in &kept {
            out.write_record(r).map_err(csv_error)?;
        }
        let bytes = out
            .into_inner()
            .map_err(|e| OutputError::io(path, e.into_error()))?;
        write_atomically(path, &bytes).map_err(|e| OutputError::io(path, e))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| OutputError::io(path, e))?;
        let mut series = Self::over(file, path, every, walls);
        series.rows = kept.len();
        Ok(series)
    }

    fn over(file: File, path: &Path, every: u64, walls: usize) -> Self {
        Self {
            writer: csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(file),
            path: path.to_path_buf(),
            interval: every.max(1),
            walls,
            rows: 0,
        }
    }

    fn csv_error(&self, source: csv::Error) -> OutputError {
        OutputError::Csv {
            path: self.path.clone(),
            source,
        }
    }

    /// Writes the row of `sim` now, and flushes it to the file.
    pub fn write<C, B, I>(&mut self, sim: &Simulation<C, B, I>) -> Result<(), OutputError>
    where
        C: ContactLaw,
        B: CohesionModel,
        I: Integrator,
    {
        let walls = wall_values(sim);
        if walls.len() != 6 * self.walls {
            return Err(OutputError::Continue {
                path: self.path.clone(),
                reason: format!(
                    "the series has columns for {} walls, the simulation {}",
                    self.walls,
                    sim.walls().len()
                ),
            });
        }
        self.writer
            .serialize((Row::of(sim), walls))
            .and_then(|()| self.writer.flush().map_err(csv::Error::from))
            .map_err(|e| self.csv_error(e))?;
        self.rows += 1;
        Ok(())
    }

    /// The rows in the file (those kept by [`continuing`](Self::continuing) included).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl<C, B, I> Observer<Simulation<C, B, I>> for CsvSeries
where
    C: ContactLaw,
    B: CohesionModel,
    I: Integrator,
{
    fn observe(&mut self, sim: &Simulation<C, B, I>) -> Result<Flow, DemError> {
        self.write(sim)?;
        Ok(Flow::Continue)
    }

    fn interval(&self) -> u64 {
        self.interval
    }
}
