//! # VTK XML output: particles, bonds and walls for ParaView
//!
//! ## Overview
//! Each frame is up to three VTK XML unstructured-grid files (`.vtu`), and a `.pvd`
//! collection lists them with their simulated time, so that ParaView opens the whole run
//! as one time series (File → Open → `series.pvd`; each frame is a multiblock of the three
//! parts, which Extract Block splits apart):
//!
//! | part | file | cells | cell data |
//! | --- | --- | --- | --- |
//! | 0, particles | `particles_<step>.vtu` | one polygon (`VTK_POLYGON`, 7) per particle, its vertices in the world frame | `id`; `velocity` (m/s); `angular_velocity` (rad/s); `displacement` (m) and `rotation` (rad) from the [`Reference`]; `force` (N) and `torque` (N·m) of the last step; with groups, `group` (index of the first group, in name order, listing the particle; −1 for none) and one `group_<name>` (1 if listed) per group; with phases, `phase` (0 matrix, 1 aggregate, 2 bond) |
//! | 1, bonds | `bonds_<step>.vtu` | one line (`VTK_LINE`, 3) per bond, between the two particles' centroids (the points are all the centroids, in particle order) | `state` (0 intact, 1 damaged, 2 broken); `damage` in [0, 1] ([`BondDamage`]); `force` (N, on the second particle; 0 once broken); `pair` (the two particle ids) |
//! | 2, walls | `walls_<step>.vtu` | one line per wall: a segment's two ends, a half-plane drawn across the particles' bounding box | `wall` (its index); `kind` (0 half-plane, 1 segment); `displacement` (m); `velocity` (m/s); `force` (N, of the particles on it) |
//!
//! Vectors have three components (z = 0), as ParaView's glyphs and calculators expect.
//! Every file also carries the field data `TimeValue` (the simulated time, which ParaView
//! reads as the time of a file opened alone) and `step`.
//!
//! Bonds are written when the scene has any (now or in its reference), walls when it has
//! walls. Broken bonds are the bonds of the reference that the simulation no longer holds:
//! they stay in the file as lines in state 2, so that the crack pattern shows in every
//! later frame, and every bond keeps its cell index from frame to frame (the cells are
//! sorted by pair).
//!
//! ## When to use
//! To look at a run: colour the particles by velocity or displacement, the bonds by state
//! or damage, play the series, plot a field over time. For numbers to analyse, the CSV
//! time series ([`CsvSeries`](crate::CsvSeries)) is smaller.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//! use dem_io::vtk::{Reference, VtkSeries};
//!
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
//! let hex = ConvexPolygon::regular(6, 0.005).unwrap();
//! let mut sim = Simulation::builder(law)
//!     .particles((0..3).map(|k| Particle::new(hex.clone(),
//!         Pose::from_position(DVec2::new(0.0, 0.006 + 0.011 * k as f64)), 2500.0)))
//!     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
//!     .gravity(DVec2::new(0.0, -9.81))
//!     .dt(1e-6)
//!     .build()
//!     .unwrap();
//!
//! let dir = std::env::temp_dir().join(format!("dem-io-vtk-doc-{}", std::process::id()));
//! // A frame every 100 steps; displacements from the state at the start.
//! let mut vtk = VtkSeries::new(&dir, 100).unwrap().with_reference(Reference::of(&sim));
//! vtk.write(&sim).unwrap(); // the frame at step 0
//! sim.run(300, &mut vtk).unwrap();
//! assert_eq!(vtk.frame_count(), 4); // steps 0, 100, 200, 300
//! assert!(dir.join("series.pvd").exists() && dir.join("particles_000000300.vtu").exists());
//!
//! // Or one file at a time.
//! dem_io::vtk::write_particles(dir.join("now.vtu"), &sim, &Reference::of(&sim)).unwrap();
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```
//!
//! ## The format, and why it is written by hand
//! The files follow the VTK XML file-format specification for `UnstructuredGrid`
//! (version 1.0): a `Piece` with `NumberOfPoints` and `NumberOfCells`, its `CellData`,
//! the `Points` (Float64, three components) and the `Cells` (`connectivity` and
//! `offsets` as Int64, the offsets being the end of each cell's run in the connectivity;
//! `types` as UInt8). That is a small, stable subset, which a hundred lines write: the
//! crate needs no VTK dependency (vtkio 0.6 is unmaintained and the slowest crate of the
//! workspace to build, 0.7 a release candidate), and the tests read every file back with
//! an XML parser and check its counts, its indices and its values.
//!
//! The data is ASCII, inline. Every float is written as the shortest decimal that reads
//! back to the same bits (Rust's `{:e}`), so a file holds exactly what the simulation
//! held, a test can compare values with `==`, and a person can read a file. Base64 or raw
//! appended binary would be two to three times smaller and faster to write, which matters
//! for series of millions of particles; at the sizes of the paper's tests (10² to 10⁵
//! particles) a frame is at most a few megabytes.
//!
//! Every file (each `.vtu`, and the `.pvd` each time a frame is added) is written
//! atomically, like the checkpoints: a temporary file, flushed, renamed over the target.
//! A run stopped at any moment leaves whole files.
//!
//! ## Implementing your own
//! A cohesion model of your own needs its bond type to implement [`BondDamage`] (one
//! line, `impl dem_io::vtk::BondDamage for MyBond {}`, for a model without damage).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use dem_core::cohesion::{
    BondStatus, BrittleBeamBond, CohesionModel, DamageBeamBond, InterfaceBond, NoBond,
};
use dem_core::contact::ContactLaw;
use dem_core::geom::{Pose, Wall, glam::DVec2};
use dem_core::integrate::Integrator;
use dem_core::mesh::{Groups, Phase};
use dem_core::{DemError, Flow, Observer, Simulation, SimulationView};

use crate::OutputError;
use crate::atomic::write_atomically;

/// The VTK cell type of a line (two points).
pub const VTK_LINE: u8 = 3;
/// The VTK cell type of a polygon (its points in order around it).
pub const VTK_POLYGON: u8 = 7;
/// The name of a series' collection file in its folder.
pub const SERIES_FILE: &str = "series.pvd";

/// The damage of a bond, for the `damage` field of the bonds' file: 0 intact, 1 failed.
///
/// Implemented for the bonds of the library's models: a damage beam's d, an interface's
/// softening κ averaged over its integration points (weighted by their quadrature
/// weights), 0 for a brittle beam (which has no damage before it breaks). The default
/// method returns 0, so a model without damage implements it in one line:
///
/// ```
/// #[derive(Clone, Debug)]
/// struct MyBond { rest_length: f64 }
/// impl dem_io::vtk::BondDamage for MyBond {}
/// use dem_io::vtk::BondDamage;
/// assert_eq!(MyBond { rest_length: 1.0 }.damage(), 0.0);
/// ```
pub trait BondDamage {
    /// The damage in [0, 1].
    fn damage(&self) -> f64 {
        0.0
    }
}

impl BondDamage for NoBond {
    fn damage(&self) -> f64 {
        match *self {}
    }
}

impl BondDamage for BrittleBeamBond {}

impl BondDamage for DamageBeamBond {
    fn damage(&self) -> f64 {
        DamageBeamBond::damage(self)
    }
}

impl BondDamage for InterfaceBond {
    fn damage(&self) -> f64 {
        let (mut sum, mut weights) = (0.0, 0.0);
        for p in (0..self.points()).filter_map(|k| self.point(k)) {
            sum += p.weight * p.softening;
            weights += p.weight;
        }
        if weights > 0.0 { sum / weights } else { 0.0 }
    }
}

/// What a frame is compared with and labelled by: the particles' places and the bonds at
/// the start of the run (for `displacement`, `rotation` and the broken bonds), and
/// optionally the particles' groups and phases.
///
/// The default is empty: displacements and rotations are then zero, and no bond shows as
/// broken.
///
/// ```
/// use dem_core::prelude::*;
/// use dem_core::mesh::HexagonPacking;
/// use dem_io::vtk::Reference;
/// let specimen = HexagonPacking::new(2, 3, 0.01, 0.0).build().unwrap();
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let sim = Simulation::builder(law)
///     .particles(specimen.cells().iter().map(|c| Particle::new(c.polygon.clone(), c.pose(), 1000.0)))
///     .dt(1e-6).build().unwrap();
/// let reference = Reference::of(&sim).with_groups(specimen.groups()).unwrap();
/// assert_eq!(reference.particle_count(), 6);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reference {
    positions: Vec<DVec2>,
    angles: Vec<f64>,
    bonds: Vec<[u32; 2]>,
    /// Each group's name and, per particle, whether the group lists it.
    groups: Vec<(String, Vec<u8>)>,
    phases: Option<Vec<u8>>,
}

impl Reference {
    /// The current state of `sim` as the reference: its particles' places and its bonds.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
    /// assert_eq!(dem_io::vtk::Reference::of(&sim).particle_count(), 1);
    /// ```
    pub fn of<S: SimulationView + ?Sized>(sim: &S) -> Self {
        let n = sim.particle_count();
        let mut bonds: Vec<[u32; 2]> = sim.bonds().iter().map(|b| b.pair).collect();
        bonds.sort_unstable();
        Self {
            positions: (0..n).map(|i| sim.position(i)).collect(),
            angles: (0..n).map(|i| sim.angle(i)).collect(),
            bonds,
            groups: Vec::new(),
            phases: None,
        }
    }

    /// The same reference with the particles' groups (a specimen's
    /// [`groups`](dem_core::mesh::Specimen::groups)): the fields `group` and
    /// `group_<name>`. Fails with [`OutputError::GroupIndex`] if a group lists a particle
    /// the reference does not have.
    ///
    /// ```
    /// let specimen = dem_core::mesh::HexagonPacking::new(1, 2, 0.01, 0.0).build().unwrap();
    /// // The default reference has no particles: the specimen's groups do not fit it.
    /// let e = dem_io::vtk::Reference::default().with_groups(specimen.groups()).unwrap_err();
    /// assert!(e.to_string().contains("lists particle"), "{e}");
    /// ```
    pub fn with_groups(mut self, groups: &Groups) -> Result<Self, OutputError> {
        let n = self.positions.len();
        self.groups = groups
            .iter()
            .map(|(name, members)| {
                let mut flags = vec![0u8; n];
                for &i in members {
                    *flags
                        .get_mut(i as usize)
                        .ok_or_else(|| OutputError::GroupIndex {
                            group: name.to_owned(),
                            index: i,
                            count: n,
                        })? = 1;
                }
                Ok((name.to_owned(), flags))
            })
            .collect::<Result<_, OutputError>>()?;
        Ok(self)
    }

    /// The same reference with the particles' phases (a
    /// [`PhaseMap`](dem_core::mesh::PhaseMap)'s `particle_phases`): the field `phase`.
    /// Fails with [`OutputError::Mismatch`] unless there is one phase per particle.
    ///
    /// ```
    /// use dem_core::mesh::Phase;
    /// let e = dem_io::vtk::Reference::default().with_phases(&[Phase::Matrix]).unwrap_err();
    /// assert!(matches!(e, dem_io::OutputError::Mismatch { reference: 0, simulation: 1 }));
    /// ```
    pub fn with_phases(mut self, phases: &[Phase]) -> Result<Self, OutputError> {
        if phases.len() != self.positions.len() {
            return Err(OutputError::Mismatch {
                reference: self.positions.len(),
                simulation: phases.len(),
            });
        }
        self.phases = Some(phases.iter().map(|&p| phase_code(p)).collect());
        Ok(self)
    }

    /// The number of particles of the reference (0 for the default).
    pub fn particle_count(&self) -> usize {
        self.positions.len()
    }

    /// The bonds of the reference, sorted by pair.
    ///
    /// ```
    /// assert!(dem_io::vtk::Reference::default().bonds().is_empty());
    /// ```
    pub fn bonds(&self) -> &[[u32; 2]] {
        &self.bonds
    }

    /// Checks the reference against a simulation of `n` particles (an empty reference
    /// fits any).
    fn check(&self, n: usize) -> Result<(), OutputError> {
        if self.positions.is_empty() || self.positions.len() == n {
            Ok(())
        } else {
            Err(OutputError::Mismatch {
                reference: self.positions.len(),
                simulation: n,
            })
        }
    }
}

/// The code of a phase in the `phase` field.
fn phase_code(p: Phase) -> u8 {
    match p {
        Phase::Matrix => 0,
        Phase::Aggregate => 1,
        Phase::Bond => 2,
    }
}

/// The values of one data array.
enum Values {
    F64(Vec<f64>),
    I64(Vec<i64>),
    I32(Vec<i32>),
    U8(Vec<u8>),
}

/// A named data array of `components` values per tuple.
struct Array {
    name: String,
    components: usize,
    values: Values,
}

impl Array {
    fn scalars(name: &str, values: Vec<f64>) -> Self {
        Self {
            name: name.to_owned(),
            components: 1,
            values: Values::F64(values),
        }
    }

    /// Two-dimensional vectors as three components, z = 0.
    fn vectors(name: &str, values: impl Iterator<Item = DVec2>) -> Self {
        Self {
            name: name.to_owned(),
            components: 3,
            values: Values::F64(values.flat_map(|v| [v.x, v.y, 0.0]).collect()),
        }
    }

    fn ints(name: &str, components: usize, values: Values) -> Self {
        Self {
            name: name.to_owned(),
            components,
            values,
        }
    }
}

/// An unstructured grid of one piece, built cell by cell.
#[derive(Default)]
struct Grid {
    points: Vec<DVec2>,
    connectivity: Vec<usize>,
    offsets: Vec<usize>,
    types: Vec<u8>,
    cell_data: Vec<Array>,
}

impl Grid {
    /// Adds a cell of type `kind` over the points `ids`.
    fn cell(&mut self, kind: u8, ids: impl IntoIterator<Item = usize>) {
        self.connectivity.extend(ids);
        self.offsets.push(self.connectivity.len());
        self.types.push(kind);
    }

    /// The file's text.
    fn render(&self, time: f64, step: u64, comment: &'static str) -> String {
        let mut s = String::with_capacity(64 * (self.points.len() + self.connectivity.len()));
        s.push_str("<?xml version=\"1.0\"?>\n");
        let _ = writeln!(s, "<!-- {comment} -->");
        s.push_str(
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
             header_type=\"UInt64\">\n",
        );
        s.push_str("  <UnstructuredGrid>\n    <FieldData>\n");
        let _ = writeln!(
            s,
            "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" \
             format=\"ascii\">{time:e}</DataArray>"
        );
        let _ = writeln!(
            s,
            "      <DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" \
             format=\"ascii\">{step}</DataArray>"
        );
        s.push_str("    </FieldData>\n");
        let _ = writeln!(
            s,
            "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
            self.points.len(),
            self.types.len()
        );
        if !self.cell_data.is_empty() {
            s.push_str("      <CellData>\n");
            for a in &self.cell_data {
                data_array(&mut s, a);
            }
            s.push_str("      </CellData>\n");
        }
        s.push_str("      <Points>\n");
        data_array(
            &mut s,
            &Array::vectors("Points", self.points.iter().copied()),
        );
        s.push_str("      </Points>\n      <Cells>\n");
        // Each cell's point ids on a line of their own.
        s.push_str("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
        let mut start = 0;
        for &end in &self.offsets {
            s.push_str("         ");
            for id in &self.connectivity[start..end] {
                let _ = write!(s, " {id}");
            }
            s.push('\n');
            start = end;
        }
        s.push_str("        </DataArray>\n");
        let offsets: Vec<i64> = self.offsets.iter().map(|&o| o as i64).collect();
        data_array(&mut s, &Array::ints("offsets", 1, Values::I64(offsets)));
        data_array(
            &mut s,
            &Array::ints("types", 1, Values::U8(self.types.clone())),
        );
        s.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
        s
    }
}

/// Writes one `DataArray` element.
fn data_array(s: &mut String, a: &Array) {
    let kind = match a.values {
        Values::F64(_) => "Float64",
        Values::I64(_) => "Int64",
        Values::I32(_) => "Int32",
        Values::U8(_) => "UInt8",
    };
    let _ = write!(s, "        <DataArray type=\"{kind}\"");
    // The points' array is the only one without a name.
    if a.name != "Points" {
        let _ = write!(s, " Name=\"{}\"", escape(&a.name));
    }
    if a.components != 1 {
        let _ = write!(s, " NumberOfComponents=\"{}\"", a.components);
    }
    s.push_str(" format=\"ascii\">\n");
    fn rows<T>(s: &mut String, values: &[T], per: usize, put: impl Fn(&mut String, &T)) {
        for tuple in values.chunks(per) {
            s.push_str("         ");
            for v in tuple {
                s.push(' ');
                put(s, v);
            }
            s.push('\n');
        }
    }
    // A tuple per line; scalars ten to a line.
    let per = if a.components > 1 { a.components } else { 10 };
    match &a.values {
        Values::F64(v) => rows(s, v, per, |s, x| {
            let _ = write!(s, "{x:e}");
        }),
        Values::I64(v) => rows(s, v, per, |s, x| {
            let _ = write!(s, "{x}");
        }),
        Values::I32(v) => rows(s, v, per, |s, x| {
            let _ = write!(s, "{x}");
        }),
        Values::U8(v) => rows(s, v, per, |s, x| {
            let _ = write!(s, "{x}");
        }),
    }
    s.push_str("        </DataArray>\n");
}

/// `text` with the five XML special characters escaped.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn write_file(path: &Path, text: &str) -> Result<(), OutputError> {
    write_atomically(path, text.as_bytes()).map_err(|e| OutputError::io(path, e))
}

/// The particles' grid.
fn particles_grid<S: SimulationView + ?Sized>(
    sim: &S,
    reference: &Reference,
) -> Result<Grid, OutputError> {
    let n = sim.particle_count();
    reference.check(n)?;
    let mut g = Grid::default();
    for i in 0..n {
        let pose = Pose::new(sim.position(i), sim.angle(i));
        let first = g.points.len();
        g.points.extend(
            sim.shape(i)
                .vertices()
                .iter()
                .map(|&v| pose.transform_point(v)),
        );
        let last = g.points.len();
        g.cell(VTK_POLYGON, first..last);
    }
    let has_reference = !reference.positions.is_empty();
    let displacement = |i: usize| {
        if has_reference {
            sim.position(i) - reference.positions[i]
        } else {
            DVec2::ZERO
        }
    };
    let rotation = |i: usize| {
        if has_reference {
            sim.angle(i) - reference.angles[i]
        } else {
            0.0
        }
    };
    g.cell_data = vec![
        Array::ints("id", 1, Values::I64((0..n as i64).collect())),
        Array::vectors("velocity", (0..n).map(|i| sim.velocity(i))),
        Array::scalars(
            "angular_velocity",
            (0..n).map(|i| sim.angular_velocity(i)).collect(),
        ),
        Array::vectors("displacement", (0..n).map(displacement)),
        Array::scalars("rotation", (0..n).map(rotation).collect()),
        Array::vectors("force", (0..n).map(|i| sim.force(i).truncate())),
        Array::scalars("torque", (0..n).map(|i| sim.force(i).z).collect()),
    ];
    if !reference.groups.is_empty() {
        let first = (0..n)
            .map(|i| {
                reference
                    .groups
                    .iter()
                    .position(|(_, flags)| flags[i] != 0)
                    .map_or(-1, |k| k as i32)
            })
            .collect();
        g.cell_data
            .push(Array::ints("group", 1, Values::I32(first)));
        for (name, flags) in &reference.groups {
            g.cell_data.push(Array::ints(
                &format!("group_{name}"),
                1,
                Values::U8(flags.clone()),
            ));
        }
    }
    if let Some(phases) = &reference.phases {
        g.cell_data
            .push(Array::ints("phase", 1, Values::U8(phases.clone())));
    }
    Ok(g)
}

/// Writes the particles of `sim` to the `.vtu` file `path` (see the
/// [module docs](self) for its cells and fields), with displacements and rotations from
/// `reference`. Fails with [`OutputError::Mismatch`] if the reference has another number
/// of particles.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0)
///     .with_velocity(DVec2::new(0.5, 0.0), 0.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// let path = std::env::temp_dir().join(format!("dem-io-particles-{}.vtu", std::process::id()));
/// dem_io::vtk::write_particles(&path, &sim, &Default::default()).unwrap();
/// let text = std::fs::read_to_string(&path).unwrap();
/// assert!(text.contains(r#"<Piece NumberOfPoints="5" NumberOfCells="1">"#));
/// assert!(text.contains("5e-1 0e0 0e0")); // the velocity
/// # std::fs::remove_file(&path).unwrap();
/// ```
pub fn write_particles<S: SimulationView + ?Sized>(
    path: impl AsRef<Path>,
    sim: &S,
    reference: &Reference,
) -> Result<(), OutputError> {
    let grid = particles_grid(sim, reference)?;
    let text = grid.render(sim.time(), sim.step_count(), "dem-io: particles");
    write_file(path.as_ref(), &text)
}

/// The bonds' grid.
fn bonds_grid<C, B, I>(
    sim: &Simulation<C, B, I>,
    reference: &Reference,
) -> Result<Grid, OutputError>
where
    C: ContactLaw,
    B: CohesionModel,
    B::Bond: BondDamage,
    I: Integrator,
{
    let n = sim.particle_count();
    reference.check(n)?;
    let mut g = Grid {
        points: (0..n).map(|i| sim.position(i)).collect(),
        ..Grid::default()
    };
    // The current bonds, sorted by pair, and the reference's: merged, a pair of the
    // reference that is gone being broken.
    let current: Vec<_> = sim
        .bonds()
        .into_iter()
        .zip(sim.bond_states())
        .map(|(info, (pair, bond))| {
            debug_assert_eq!(info.pair, pair);
            let damage = bond.damage();
            let state = match info.status {
                BondStatus::Broken => 2u8,
                _ if damage > 0.0 || info.status == BondStatus::Damaged => 1,
                _ => 0,
            };
            (pair, state, damage, info.force)
        })
        .collect();
    let (mut state, mut damage, mut force, mut pairs) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut push = |g: &mut Grid, (pair, s, d, f): ([u32; 2], u8, f64, DVec2)| {
        g.cell(VTK_LINE, pair.map(|p| p as usize));
        state.push(s);
        damage.push(d);
        force.push(f);
        pairs.extend(pair.map(i64::from));
    };
    let (mut a, mut b) = (0, 0);
    let old = &reference.bonds;
    while a < current.len() || b < old.len() {
        let next = match (current.get(a), old.get(b)) {
            (Some(c), Some(&o)) if c.0 == o => {
                a += 1;
                b += 1;
                *c
            }
            (Some(c), Some(&o)) if c.0 < o => {
                a += 1;
                *c
            }
            (Some(c), None) => {
                a += 1;
                *c
            }
            (_, Some(&o)) => {
                b += 1;
                (o, 2, 1.0, DVec2::ZERO)
            }
            (None, None) => unreachable!("the loop runs while one is left"),
        };
        push(&mut g, next);
    }
    g.cell_data = vec![
        Array::ints("state", 1, Values::U8(state)),
        Array::scalars("damage", damage),
        Array::vectors("force", force.into_iter()),
        Array::ints("pair", 2, Values::I64(pairs)),
    ];
    Ok(g)
}

/// Writes the bonds of `sim` to the `.vtu` file `path` (see the [module docs](self)):
/// the current bonds and, in state 2, those of `reference` that have broken since.
///
/// ```
/// use dem_core::prelude::*;
/// use dem_core::bonds_from_adjacency;
/// use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
/// use dem_core::mesh::glued_nut_specimen;
/// let specimen = glued_nut_specimen().unwrap();
/// let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
/// let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let sim = Simulation::builder(law)
///     .particles(specimen.cells().iter().map(|c| Particle::new(c.polygon.clone(), c.pose(), 3300.0)))
///     .cohesion(model, bonds).integrator(VelocityVerlet).dt(1e-6).build().unwrap();
/// let path = std::env::temp_dir().join(format!("dem-io-bonds-{}.vtu", std::process::id()));
/// dem_io::vtk::write_bonds(&path, &sim, &dem_io::vtk::Reference::of(&sim)).unwrap();
/// let text = std::fs::read_to_string(&path).unwrap();
/// let cells = format!("NumberOfCells=\"{}\"", sim.bond_count());
/// assert!(text.contains(&cells));
/// # std::fs::remove_file(&path).unwrap();
/// ```
pub fn write_bonds<C, B, I>(
    path: impl AsRef<Path>,
    sim: &Simulation<C, B, I>,
    reference: &Reference,
) -> Result<(), OutputError>
where
    C: ContactLaw,
    B: CohesionModel,
    B::Bond: BondDamage,
    I: Integrator,
{
    let grid = bonds_grid(sim, reference)?;
    let text = grid.render(sim.time(), sim.step_count(), "dem-io: bonds");
    write_file(path.as_ref(), &text)
}

/// The walls' grid.
fn walls_grid<C: ContactLaw, B: CohesionModel, I: Integrator>(sim: &Simulation<C, B, I>) -> Grid {
    // The box a half-plane is drawn across: the particles and the walls' own points.
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    let mut grow = |p: DVec2, r: f64| {
        lo = lo.min(p - DVec2::splat(r));
        hi = hi.max(p + DVec2::splat(r));
    };
    for i in 0..sim.particle_count() {
        grow(sim.position(i), sim.shape(i).bounding_radius());
    }
    for w in sim.walls() {
        match *w {
            Wall::HalfPlane { point, .. } => grow(point, 0.0),
            Wall::Segment { start, end } => {
                grow(start, 0.0);
                grow(end, 0.0);
            }
        }
    }
    let centre = 0.5 * (lo + hi);
    let half = match 0.5 * (hi - lo).length() {
        h if h.is_finite() && h > 0.0 => h,
        _ => 1.0,
    };
    let mut g = Grid::default();
    let mut kinds = Vec::new();
    for w in sim.walls() {
        let (a, b, kind) = match *w {
            Wall::HalfPlane { point, normal } => {
                // From start to end with the free side on the left, as a segment.
                let t = -normal.perp();
                let foot = point + t * (centre - point).dot(t);
                (foot - half * t, foot + half * t, 0u8)
            }
            Wall::Segment { start, end } => (start, end, 1),
        };
        let first = g.points.len();
        g.points.extend([a, b]);
        g.cell(VTK_LINE, [first, first + 1]);
        kinds.push(kind);
    }
    let m = sim.walls().len();
    g.cell_data = vec![
        Array::ints("wall", 1, Values::I64((0..m as i64).collect())),
        Array::ints("kind", 1, Values::U8(kinds)),
        Array::vectors("displacement", (0..m).map(|w| sim.wall_displacement(w))),
        Array::vectors("velocity", (0..m).map(|w| sim.wall_velocity(w))),
        Array::vectors("force", (0..m).map(|w| sim.wall_force(w))),
    ];
    g
}

/// Writes the walls of `sim` to the `.vtu` file `path` (see the [module docs](self)).
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
/// let sim = Simulation::builder(law).particle(p)
///     .wall(Wall::half_plane(DVec2::new(0.0, -0.02), DVec2::Y).unwrap())
///     .dt(1e-5).build().unwrap();
/// let path = std::env::temp_dir().join(format!("dem-io-walls-{}.vtu", std::process::id()));
/// dem_io::vtk::write_walls(&path, &sim).unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains(r#"NumberOfPoints="2" NumberOfCells="1""#));
/// # std::fs::remove_file(&path).unwrap();
/// ```
pub fn write_walls<C: ContactLaw, B: CohesionModel, I: Integrator>(
    path: impl AsRef<Path>,
    sim: &Simulation<C, B, I>,
) -> Result<(), OutputError> {
    let text = walls_grid(sim).render(sim.time(), sim.step_count(), "dem-io: walls");
    write_file(path.as_ref(), &text)
}

/// The parts of a frame, numbered as in the `.pvd` (`part="0"` …).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Part {
    /// The particles, part 0.
    Particles,
    /// The bonds, part 1.
    Bonds,
    /// The walls, part 2.
    Walls,
}

impl Part {
    /// The part's number in the `.pvd`.
    ///
    /// ```
    /// assert_eq!(dem_io::vtk::Part::Walls.index(), 2);
    /// ```
    pub fn index(self) -> u32 {
        self as u32
    }

    /// The part's name (the block name in ParaView, the prefix of its files).
    ///
    /// ```
    /// assert_eq!(dem_io::vtk::Part::Bonds.name(), "bonds");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Part::Particles => "particles",
            Part::Bonds => "bonds",
            Part::Walls => "walls",
        }
    }

    fn from_index(index: u32) -> Option<Self> {
        [Part::Particles, Part::Bonds, Part::Walls]
            .into_iter()
            .find(|p| p.index() == index)
    }
}

/// One entry of a `.pvd` collection: the file of one part at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct DataSet {
    /// The simulated time (s).
    pub time: f64,
    /// Which part the file holds.
    pub part: Part,
    /// The file, relative to the `.pvd`'s folder.
    pub file: String,
}

/// The text of a `.pvd` collection listing `datasets`.
fn pvd_text(datasets: &[DataSet]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" \
         byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for d in datasets {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{:e}\" group=\"\" part=\"{}\" name=\"{}\" file=\"{}\"/>",
            d.time,
            d.part.index(),
            d.part.name(),
            escape(&d.file)
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}

/// Writes the `.pvd` collection `path` listing `datasets`, atomically. ParaView opens it
/// as one time series, the datasets of one time forming one frame.
///
/// ```
/// use dem_io::vtk::{DataSet, Part};
/// let path = std::env::temp_dir().join(format!("dem-io-pvd-doc-{}.pvd", std::process::id()));
/// let sets = [DataSet { time: 0.5, part: Part::Particles, file: "p.vtu".into() }];
/// dem_io::vtk::write_pvd(&path, &sets).unwrap();
/// assert_eq!(dem_io::vtk::read_pvd(&path).unwrap(), sets);
/// # std::fs::remove_file(&path).unwrap();
/// ```
pub fn write_pvd(path: impl AsRef<Path>, datasets: &[DataSet]) -> Result<(), OutputError> {
    write_file(path.as_ref(), &pvd_text(datasets))
}

/// Reads the datasets of a `.pvd` collection written by [`write_pvd`] (or by a
/// [`VtkSeries`]). Fails with [`OutputError::Continue`] on a file that is not such a
/// collection.
///
/// ```
/// let path = std::env::temp_dir().join(format!("dem-io-pvd-bad-{}.pvd", std::process::id()));
/// std::fs::write(&path, "<VTKFile type=\"UnstructuredGrid\"/>").unwrap();
/// assert!(matches!(dem_io::vtk::read_pvd(&path), Err(dem_io::OutputError::Continue { .. })));
/// # std::fs::remove_file(&path).unwrap();
/// ```
pub fn read_pvd(path: impl AsRef<Path>) -> Result<Vec<DataSet>, OutputError> {
    use quick_xml::XmlVersion;
    use quick_xml::events::Event;
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    let bad = |reason: String| OutputError::Continue {
        path: path.to_path_buf(),
        reason,
    };
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut collection = false;
    let mut datasets = Vec::new();
    loop {
        match reader.read_event() {
            Err(e) => return Err(bad(format!("not well-formed XML: {e}"))),
            Ok(Event::Eof) => break,
            Ok(Event::Start(e) | Event::Empty(e)) => match e.name().as_ref() {
                "VTKFile" => {
                    let kind = e.try_get_attribute("type").ok().flatten().and_then(|a| {
                        a.normalized_value(XmlVersion::Explicit1_0)
                            .ok()
                            .map(|v| v.into_owned())
                    });
                    if kind.as_deref() != Some("Collection") {
                        return Err(bad("not a VTK collection (type=\"Collection\")".into()));
                    }
                    collection = true;
                }
                "DataSet" if collection => {
                    let mut time = None;
                    let mut part = Some(Part::Particles);
                    let mut file = None;
                    for a in e.attributes() {
                        let a = a.map_err(|e| bad(format!("a bad attribute: {e}")))?;
                        let value = a
                            .normalized_value(XmlVersion::Explicit1_0)
                            .map_err(|e| bad(format!("a bad attribute: {e}")))?;
                        match a.key.as_ref() {
                            "timestep" => time = value.parse::<f64>().ok(),
                            "part" => part = value.parse().ok().and_then(Part::from_index),
                            "file" => file = Some(value.into_owned()),
                            _ => {}
                        }
                    }
                    match (time, part, file) {
                        (Some(time), Some(part), Some(file)) => {
                            datasets.push(DataSet { time, part, file })
                        }
                        _ => {
                            return Err(bad(
                                "a DataSet without a numeric timestep, a part 0 to 2 or a file"
                                    .into(),
                            ));
                        }
                    }
                }
                _ => {}
            },
            Ok(_) => {}
        }
    }
    if !collection {
        return Err(bad("no VTKFile element".into()));
    }
    Ok(datasets)
}

/// An [`Observer`] writing a frame every n steps (particles, bonds, walls; see the
/// [module docs](self)) into a folder, and the folder's `series.pvd` listing them all.
///
/// Frames are written at the steps that are multiples of n, counted from the start of
/// the run (a resumed run writes at the same steps as one that never stopped); the first
/// frame written without a [`Reference`] takes the state at that frame as the reference.
/// Call [`write`](Self::write) for a frame at any other moment, such as step 0.
///
/// ```
/// use dem_core::prelude::*;
/// use dem_io::vtk::{Part, VtkSeries};
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
/// let mut sim = Simulation::builder(law).particle(p).gravity(DVec2::new(0.0, -9.81))
///     .dt(1e-4).build().unwrap();
/// let dir = std::env::temp_dir().join(format!("dem-io-series-doc-{}", std::process::id()));
/// let mut vtk = VtkSeries::new(&dir, 10).unwrap();
/// sim.run(25, &mut vtk).unwrap();
/// // Steps 10 and 20, particles only (no bonds, no walls).
/// let times: Vec<f64> = vtk.datasets().iter().map(|d| d.time).collect();
/// assert_eq!(times.len(), 2);
/// assert!(vtk.datasets().iter().all(|d| d.part == Part::Particles));
/// assert_eq!(dem_io::vtk::read_pvd(vtk.pvd_path()).unwrap(), vtk.datasets());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Clone, Debug)]
pub struct VtkSeries {
    dir: PathBuf,
    interval: u64,
    reference: Option<Reference>,
    datasets: Vec<DataSet>,
}

impl VtkSeries {
    /// A series writing into `dir` (created if needed) every `every` steps (at least 1).
    /// An existing `series.pvd` there is replaced when the first frame is written; to
    /// add to it, see [`continuing`](Self::continuing).
    ///
    /// ```
    /// let e = dem_io::vtk::VtkSeries::new("/dev/null/cannot", 10).unwrap_err();
    /// assert!(e.to_string().starts_with("/dev/null/cannot: "));
    /// ```
    pub fn new(dir: impl Into<PathBuf>, every: u64) -> Result<Self, OutputError> {
        let dir = dir.into();
        std::fs::create_dir_all(&dir).map_err(|e| OutputError::io(&dir, e))?;
        Ok(Self {
            dir,
            interval: every.max(1),
            reference: None,
            datasets: Vec::new(),
        })
    }

    /// The same series with `reference` for the displacements, the broken bonds and the
    /// labels.
    pub fn with_reference(mut self, reference: Reference) -> Self {
        self.reference = Some(reference);
        self
    }

    /// The same series continuing the one already in its folder, for a run resumed from a
    /// checkpoint at the state of `sim`: the `series.pvd` there is read and its frames up
    /// to `sim`'s time kept (later ones, written by the run after the checkpoint, are
    /// dropped: the resumed run writes them again). Without a `series.pvd`, the series
    /// starts empty. Give the series the [`Reference`] of the run's start, not of the
    /// resumed state.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// use dem_io::vtk::VtkSeries;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-4).build().unwrap();
    /// let dir = std::env::temp_dir().join(format!("dem-io-continue-doc-{}", std::process::id()));
    /// let mut first = VtkSeries::new(&dir, 10).unwrap();
    /// sim.run(20, &mut first).unwrap();
    /// let at_20 = sim.clone();
    /// sim.run(10, &mut first).unwrap();
    /// assert_eq!(first.frame_count(), 3);
    /// // As if the run were resumed from a checkpoint at step 20: frame 30 is dropped.
    /// let again = VtkSeries::new(&dir, 10).unwrap().continuing(&at_20).unwrap();
    /// assert_eq!(again.frame_count(), 2);
    /// # std::fs::remove_dir_all(&dir).unwrap();
    /// ```
    pub fn continuing<S: SimulationView + ?Sized>(mut self, sim: &S) -> Result<Self, OutputError> {
        let path = self.pvd_path();
        if path.exists() {
            let mut datasets = read_pvd(&path)?;
            datasets.retain(|d| d.time <= sim.time());
            self.datasets = datasets;
        }
        Ok(self)
    }

    /// The series' folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The `.pvd` collection of the series (`series.pvd` in its folder).
    pub fn pvd_path(&self) -> PathBuf {
        self.dir.join(SERIES_FILE)
    }

    /// The datasets listed so far.
    pub fn datasets(&self) -> &[DataSet] {
        &self.datasets
    }

    /// The number of frames (distinct times) listed so far.
    pub fn frame_count(&self) -> usize {
        let mut times: Vec<u64> = self.datasets.iter().map(|d| d.time.to_bits()).collect();
        times.sort_unstable();
        times.dedup();
        times.len()
    }

    /// The reference, once set (by [`with_reference`](Self::with_reference) or by the
    /// first frame).
    pub fn reference(&self) -> Option<&Reference> {
        self.reference.as_ref()
    }

    /// Writes a frame of `sim` now and adds it to the `.pvd`. A frame of a step already
    /// listed replaces it.
    pub fn write<C, B, I>(&mut self, sim: &Simulation<C, B, I>) -> Result<(), OutputError>
    where
        C: ContactLaw,
        B: CohesionModel,
        B::Bond: BondDamage,
        I: Integrator,
    {
        let reference = self.reference.get_or_insert_with(|| Reference::of(sim));
        let step = sim.step_count();
        let name = |part: Part| format!("{}_{step:09}.vtu", part.name());
        let mut written = vec![Part::Particles];
        write_particles(self.dir.join(name(Part::Particles)), sim, reference)?;
        if sim.bond_count() > 0 || !reference.bonds.is_empty() {
            write_bonds(self.dir.join(name(Part::Bonds)), sim, reference)?;
            written.push(Part::Bonds);
        }
        if !sim.walls().is_empty() {
            write_walls(self.dir.join(name(Part::Walls)), sim)?;
            written.push(Part::Walls);
        }
        for part in written {
            let file = name(part);
            self.datasets.retain(|d| d.file != file);
            self.datasets.push(DataSet {
                time: sim.time(),
                part,
                file,
            });
        }
        write_pvd(self.pvd_path(), &self.datasets)
    }
}

impl<C, B, I> Observer<Simulation<C, B, I>> for VtkSeries
where
    C: ContactLaw,
    B: CohesionModel,
    B::Bond: BondDamage,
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
