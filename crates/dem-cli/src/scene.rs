//! The scene file: what a TOML scene may hold, key by key.
//!
//! Every struct and enum here is read with `#[serde(deny_unknown_fields)]`: a key the
//! format does not know is an error that names the key and its line. Numbers are read as
//! they are written; their ranges are checked afterwards by the library's own checked
//! constructors (see [`SceneFile::check`](crate::SceneFile::check)), and an out-of-range number is reported under
//! its scene key. `docs/scene-files.md` in the repository is the reference page with an
//! example for each table.
//!
//! Enums are *externally tagged*: the choice is a key, its parameters a table under it,
//! e.g. `[contact.normal.feng_owen]` with `stiffness = 1e10`; a choice without parameters
//! is a string, e.g. `tangential = "frictionless"`. Units are SI throughout.

use serde::Deserialize;
use serde::de::{self, Deserializer, Visitor};

/// A whole scene file.
///
/// Top-level keys (`title`, `gravity`) come before the first table, as TOML requires.
///
/// ```
/// let scene: dem_cli::scene::Scene = toml::from_str(r#"
///     gravity = [0.0, -9.81]
///     [specimen.hexagons]
///     lines = 2
///     per_line = 3
///     across_flats = 0.01
///     [material]
///     density = 2500.0
///     [contact.normal.feng_owen]
///     stiffness = 1e10
///     [run]
///     dt = "estimate"
///     steps = 10
/// "#).unwrap();
/// assert_eq!(scene.gravity, [0.0, -9.81]);
/// ```
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A free-text title, printed by `dem run` and `dem check` (optional).
    #[serde(default)]
    pub title: Option<String>,
    /// Gravitational acceleration `[gx, gy]` (m/s²; default `[0, 0]`).
    #[serde(default)]
    pub gravity: [f64; 2],
    /// The particles: a generator and its parameters (`[specimen.NAME]`).
    pub specimen: SpecimenSpec,
    /// Density and out-of-plane thickness of every particle (`[material]`).
    pub material: MaterialSpec,
    /// The contact law: a normal and a tangential part (`[contact]`).
    pub contact: ContactSpec,
    /// Bonds between the cells of the specimen that share an edge (`[cohesion.MODEL]`;
    /// default: none).
    #[serde(default)]
    pub cohesion: CohesionSpec,
    /// Walls, in order (`[[walls]]`); servo targets refer to walls by this order, from 0.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Prescribed motion of named groups of the specimen (`[[motion]]`).
    #[serde(default)]
    pub motion: Vec<GroupMotionSpec>,
    /// Friction on a background plate under the specimen, eq. 10 (`[plate]`; default:
    /// none).
    #[serde(default)]
    pub plate: Option<PlateSpec>,
    /// Integrator, time step and run length (`[run]`).
    pub run: RunSpec,
    /// What is written while the run goes (`[output]`; default: nothing but the log).
    #[serde(default)]
    pub output: Option<OutputSpec>,
}

/// The specimen generator, one of three keys.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SpecimenSpec {
    /// `[specimen.random_lattice]`: the Voronoi random lattice of Moukarzel & Herrmann
    /// (`dem_mesh::RandomLattice`) clipped to the rectangle `[0, width] × [0, height]`.
    /// Its groups `top`, `bottom`, `left`, `right` name the cells touching each side.
    RandomLattice(LatticeSpec),
    /// `[specimen.hexagons]`: a honeycomb of regular hexagons (`dem_mesh::HexagonPacking`),
    /// lower-left corner at the origin, with the side groups as above.
    Hexagons(HexagonSpec),
    /// `[specimen.random_polygons]`: random convex polygons on a grid, with random
    /// orientations and velocities, to drop into a box (no adjacency, no groups).
    RandomPolygons(RandomPolygonsSpec),
}

/// `[specimen.random_lattice]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSpec {
    /// Width of the rectangle (m), > 0.
    pub width: f64,
    /// Height of the rectangle (m), > 0.
    pub height: f64,
    /// Grid spacing: the typical particle diameter (m), > 0; about width·height/spacing²
    /// particles.
    pub spacing: f64,
    /// Central fraction of each grid cell the Voronoi site may lie in, in [0, 1]
    /// (default 1: the most irregular).
    #[serde(default = "one")]
    pub jitter: f64,
    /// Seed of the ChaCha8 stream: the same seed gives the same specimen on every machine.
    pub seed: u64,
    /// Pieces below this fraction of spacing² are slivers (merged or redrawn), in [0, 1)
    /// (default 0.05).
    #[serde(default)]
    pub sliver_fraction: Option<f64>,
}

/// `[specimen.hexagons]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HexagonSpec {
    /// Number of lines (rows, or columns with `layout = "columns"`), ≥ 1.
    pub lines: usize,
    /// Hexagons per (long) line, ≥ 1 (≥ 2 with `short_even_lines`).
    pub per_line: usize,
    /// Across-flats size of each hexagon (m), > 0 (an M8 nut: 0.013).
    pub across_flats: f64,
    /// Distance between facing faces (m), ≥ 0 (default 0: touching).
    #[serde(default)]
    pub gap: f64,
    /// `"rows"` (pointy-top hexagons in horizontal rows, the default) or `"columns"`
    /// (flat-top hexagons in vertical columns).
    #[serde(default)]
    pub layout: LayoutSpec,
    /// Whether the even lines (0, 2, …) hold one hexagon fewer, so that both ends are
    /// straight (default false).
    #[serde(default)]
    pub short_even_lines: bool,
}

/// The lines of a hexagon packing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LayoutSpec {
    /// Horizontal rows of pointy-top hexagons.
    #[default]
    Rows,
    /// Vertical columns of flat-top hexagons.
    Columns,
}

/// `[specimen.random_polygons]`: `count` polygons on a grid of `columns` columns whose
/// lower-left cell corner is `origin`, one per cell of size `pitch`, filled row by row.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomPolygonsSpec {
    /// Number of polygons, ≥ 1.
    pub count: usize,
    /// Mean radius of the polygons (m), > 0: vertices on an ellipse of this mean radius,
    /// stretched by a random factor in [0.75, 1.25].
    pub radius: f64,
    /// Grid columns, ≥ 1.
    pub columns: usize,
    /// Grid cell size (m), > 2·1.25·radius so that no two polygons start overlapping
    /// (default 2.8·radius).
    #[serde(default)]
    pub pitch: Option<f64>,
    /// Lower-left corner of the grid `[x, y]` (m; default `[0, 0]`).
    #[serde(default)]
    pub origin: [f64; 2],
    /// Fewest vertices of a polygon, ≥ 3 (default 5).
    #[serde(default = "five")]
    pub min_vertices: usize,
    /// Most vertices of a polygon, ≥ `min_vertices` and ≤ 16 (default 8).
    #[serde(default = "eight")]
    pub max_vertices: usize,
    /// Each velocity component is drawn from [−speed, speed] (m/s), ≥ 0 (default 0).
    #[serde(default)]
    pub speed: f64,
    /// The angular velocity is drawn from [−spin, spin] (rad/s), ≥ 0 (default 0).
    #[serde(default)]
    pub spin: f64,
    /// Seed of the ChaCha8 stream.
    pub seed: u64,
}

/// `[material]`: one material for every particle.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Density ρ (kg/m³), > 0: mass = ρ·A·t.
    pub density: f64,
    /// Out-of-plane thickness t (m), > 0 (default 1): of the particles, the bonds and the
    /// servo pressures.
    #[serde(default = "one")]
    pub thickness: f64,
}

/// `[contact]`: the normal law and the tangential law, composed (`Composite<N, T>`).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// `[contact.normal.feng_owen]` or `[contact.normal.tillemans_herrmann]`.
    pub normal: NormalSpec,
    /// `tangential = "frictionless"` (the default), `[contact.tangential.coulomb_spring]`
    /// or `[contact.tangential.viscous_coulomb]`.
    #[serde(default)]
    pub tangential: TangentialSpec,
}

/// The normal contact law.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum NormalSpec {
    /// Feng & Owen's energy-conserving law (eq. 7): `stiffness` E_n (N/m⁴), > 0;
    /// `damping` γ_n (1/s), ≥ 0 (default 0).
    FengOwen {
        /// E_n, > 0.
        stiffness: f64,
        /// γ_n (1/s), ≥ 0 (default 0).
        #[serde(default)]
        damping: f64,
    },
    /// Tillemans & Herrmann's law (eq. 5): `stiffness` E_n (Pa), > 0; `damping` γ_n (1/s),
    /// ≥ 0 (default 0).
    TillemansHerrmann {
        /// E_n (Pa), > 0.
        stiffness: f64,
        /// γ_n (1/s), ≥ 0 (default 0).
        #[serde(default)]
        damping: f64,
    },
}

/// The tangential contact law.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TangentialSpec {
    /// No tangential force: `tangential = "frictionless"`.
    #[default]
    Frictionless,
    /// The elasto-plastic Coulomb spring of eq. 9: `stiffness` E_t (Pa), > 0, and
    /// `friction` μ, ≥ 0.
    CoulombSpring {
        /// E_t (Pa), > 0.
        stiffness: f64,
        /// μ, ≥ 0.
        friction: f64,
    },
    /// Viscous friction capped by Coulomb (eq. 8): `friction` μ, ≥ 0, and `damping` γ_t
    /// (1/s), ≥ 0.
    ViscousCoulomb {
        /// μ, ≥ 0.
        friction: f64,
        /// γ_t (1/s), ≥ 0.
        damping: f64,
    },
}

/// The cohesion model; bonds are made between every pair of cells that share an edge
/// (the specimen's adjacency), so it needs a `random_lattice` or `hexagons` specimen.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum CohesionSpec {
    /// No bonds: `cohesion = "none"`, or no `cohesion` key at all.
    #[default]
    None,
    /// `[cohesion.brittle_beam]`: Timoshenko beams that break at ε_max or φ_max (eq. 13,
    /// Section 4.1).
    BrittleBeam {
        /// Young's modulus E (Pa), > 0.
        youngs_modulus: f64,
        /// Shear modulus G (Pa), > 0; give it or `poisson_ratio`.
        #[serde(default)]
        shear_modulus: Option<f64>,
        /// Poisson's ratio ν in (−1, 0.5], G = E/(2(1 + ν)); give it or `shear_modulus`.
        #[serde(default)]
        poisson_ratio: Option<f64>,
        /// ε_max, > 0.
        max_strain: f64,
        /// φ_max (rad), > 0.
        max_rotation: f64,
    },
    /// `[cohesion.damage_beam]`: beams with damage between ε₀ and ε_m (eqs. 14–16,
    /// Section 4.2).
    DamageBeam {
        /// Young's modulus E (Pa), > 0.
        youngs_modulus: f64,
        /// Shear modulus G (Pa), > 0; give it or `poisson_ratio`.
        #[serde(default)]
        shear_modulus: Option<f64>,
        /// Poisson's ratio ν in (−1, 0.5]; give it or `shear_modulus`.
        #[serde(default)]
        poisson_ratio: Option<f64>,
        /// ε₀, > 0: damage starts.
        damage_strain: f64,
        /// ε_m, > ε₀: the bond breaks.
        failure_strain: f64,
    },
    /// `[cohesion.softening_interface]`: the Mohr–Coulomb interface with softening of
    /// Section 4.3 (`dem_cohesion::InterfaceSpec` for the meaning of each key).
    SofteningInterface(InterfaceKeys),
}

/// `[cohesion.softening_interface]`: stiffnesses per unit area, strengths tension-positive,
/// angles in radians.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterfaceKeys {
    /// k_n (N/m³), > 0.
    pub normal_stiffness: f64,
    /// k_t (N/m³), > 0.
    pub tangential_stiffness: f64,
    /// σ_n^max (Pa), > 0.
    pub tensile_strength: f64,
    /// σ_t^max (Pa), > tensile_strength·tan(friction_angle).
    pub shear_strength: f64,
    /// G_f,n (J/m²), > 0.
    pub normal_fracture_energy: f64,
    /// G_f,t (J/m²), > 0.
    pub shear_fracture_energy: f64,
    /// φ (rad) in [0, π/2).
    pub friction_angle: f64,
    /// γ (rad), ≥ 0, γ + φ < π/2.
    pub cutoff_angle: f64,
    /// ψ (rad) in [0, φ] (default 0).
    #[serde(default)]
    pub dilatancy_angle: f64,
    /// Integration points along the interface (default: the model's).
    #[serde(default)]
    pub points: Option<usize>,
}

/// One `[[walls]]` entry: exactly one of `half_plane` and `segment`, and its motion.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// `half_plane = { point = [x, y], normal = [nx, ny] }`: the wall through `point`
    /// whose free side lies along `normal` (normalised; must not be zero).
    #[serde(default)]
    pub half_plane: Option<HalfPlaneSpec>,
    /// `segment = { start = [x, y], end = [x, y] }`: a finite face, free space on its left.
    #[serde(default)]
    pub segment: Option<SegmentSpec>,
    /// `motion = "fixed"` (the default), `motion = { velocity = [vx, vy] }` (m/s), or
    /// `[walls.motion.servo]` (a table, see [`ServoSpec`]).
    #[serde(default)]
    pub motion: WallMotionSpec,
}

/// A half-plane wall.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HalfPlaneSpec {
    /// A point on the wall's face (m).
    pub point: [f64; 2],
    /// The direction of the free side.
    pub normal: [f64; 2],
}

/// A segment wall.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// First end (m).
    pub start: [f64; 2],
    /// Second end (m); the free side is on the left going from `start` to `end`.
    pub end: [f64; 2],
}

/// How a wall moves.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum WallMotionSpec {
    /// Does not move.
    #[default]
    Fixed,
    /// Moves with this constant velocity `[vx, vy]` (m/s).
    Velocity([f64; 2]),
    /// Moves along its normal to hold a force or a pressure (`dem_core::Servo`).
    Servo(ServoSpec),
}

/// `motion.servo`: v = clamp(gain·(e + ∫e dt / integral_time), ±max_speed) along the
/// wall's normal, e = target − push. The target is `force`, or `pressure` over the
/// distance between the two walls `between` times the material's thickness.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSpec {
    /// Target normal force (N), ≥ 0; give it or `pressure`.
    #[serde(default)]
    pub force: Option<f64>,
    /// Target pressure (Pa), ≥ 0; give it and `between`, or `force`.
    #[serde(default)]
    pub pressure: Option<f64>,
    /// The two walls (indices into `walls`, from 0) whose distance is the loaded length.
    #[serde(default)]
    pub between: Option<[usize; 2]>,
    /// Velocity per unit force error (m/(N·s)), > 0.
    pub gain: f64,
    /// Largest speed (m/s), > 0.
    pub max_speed: f64,
    /// Integral time (s), > 0 (default: none, a proportional servo).
    #[serde(default)]
    pub integral_time: Option<f64>,
}

/// One `[[motion]]` entry: the velocity components prescribed to a named group of the
/// specimen (`top`, `bottom`, `left`, `right` for the lattice and the hexagons); the
/// components left out stay free.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupMotionSpec {
    /// The group's name.
    pub group: String,
    /// Prescribed x velocity (m/s).
    #[serde(default)]
    pub x: Option<f64>,
    /// Prescribed y velocity (m/s).
    #[serde(default)]
    pub y: Option<f64>,
    /// Prescribed angular velocity (rad/s).
    #[serde(default)]
    pub rotation: Option<f64>,
}

/// `[plate]`: the background plate's friction (eq. 10).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlateSpec {
    /// Shear stiffness E_b (N/m³), > 0.
    pub stiffness: f64,
    /// Friction coefficient μ_b, ≥ 0.
    pub friction: f64,
    /// `pressure = { weight = g }`: the particles' own weight under an out-of-plane
    /// gravity g (m/s², ≥ 0); or `pressure = { uniform = p }` (Pa, ≥ 0).
    pub pressure: PlatePressureSpec,
}

/// The pressure between particles and plate.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PlatePressureSpec {
    /// σ_b = ρ·g·t for each particle; the value is g (m/s²).
    Weight(f64),
    /// The same pressure (Pa) under every particle.
    Uniform(f64),
}

/// `[run]`: integrator, time step, run length.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// `"gear"` (the fifth-order Gear predictor–corrector, the default) or `"verlet"`
    /// (velocity Verlet; the one for strongly damped scenes).
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// The time step: a number of seconds, checked against the scene's stable step, or
    /// `"estimate"`: `fraction` × the estimated stable step.
    pub dt: DtSpec,
    /// With `dt = "estimate"`: the fraction of the stable step, in (0, 1] (default 0.5).
    #[serde(default)]
    pub fraction: Option<f64>,
    /// Run length in steps; give it or `time`.
    #[serde(default)]
    pub steps: Option<u64>,
    /// Run length in simulated seconds, > 0 (rounded up to whole steps); give it or
    /// `steps`.
    #[serde(default)]
    pub time: Option<f64>,
}

/// The integrator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorSpec {
    /// `dem_integrate::GearPc5`.
    #[default]
    Gear,
    /// `dem_integrate::VelocityVerlet`.
    Verlet,
}

/// `dt`: a number of seconds or the string `"estimate"`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DtSpec {
    /// This time step (s).
    Seconds(f64),
    /// A fraction of the estimated stable step.
    Estimate,
}

impl<'de> Deserialize<'de> for DtSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = DtSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a time step in seconds or the string \"estimate\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<DtSpec, E> {
                Ok(DtSpec::Seconds(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<DtSpec, E> {
                Ok(DtSpec::Seconds(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<DtSpec, E> {
                Ok(DtSpec::Seconds(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<DtSpec, E> {
                if v == "estimate" {
                    Ok(DtSpec::Estimate)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// `[output]`: the CSV time series, the VTK series for ParaView, the checkpoints and the
/// plots.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// The folder written into (created if needed; default `out/<scene file name>`;
    /// `dem run --out DIR` overrides it). Relative to the working directory.
    #[serde(default)]
    pub dir: Option<String>,
    /// Steps between rows of the CSV time series, ≥ 1 (`every` is accepted for it, as in
    /// older scenes). A row is also written at step 0. Default: no CSV.
    #[serde(default, alias = "every")]
    pub csv_every: Option<u64>,
    /// The CSV's file name in `dir` (default `energy.csv`).
    #[serde(default = "energy_csv")]
    pub energy_csv: String,
    /// Steps between frames of the VTK series (`dir/vtk/series.pvd`), ≥ 1. A frame is also
    /// written at step 0. Default: no VTK output.
    #[serde(default)]
    pub vtk_every: Option<u64>,
    /// Steps between checkpoints (`dir/checkpoint.ckpt`, replaced each time, and once more
    /// at the end of the run), ≥ 1, which `dem resume` continues. Default: none.
    #[serde(default)]
    pub checkpoint_every: Option<u64>,
    /// The SVG plots written at the end of the run: `true` for all that apply, or a list
    /// of `"energy"`, `"specimen"`, `"cracks"`. Default: none.
    #[serde(default)]
    pub plots: PlotsSpec,
}

/// A plot `dem run` can write at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlotKind {
    /// `energy.svg`: the energy ledger's terms against time.
    Energy,
    /// `specimen.svg`: the particles at the end, coloured by their displacement.
    Specimen,
    /// `cracks.svg`: the broken bonds over the pale specimen (scenes with bonds).
    Cracks,
}

/// `plots`: `true` (all that apply), `false` (none) or a list of [`PlotKind`]s.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PlotsSpec(pub Vec<PlotKind>);

impl PlotsSpec {
    /// Whether `kind` is asked for.
    pub fn wants(&self, kind: PlotKind) -> bool {
        self.0.contains(&kind)
    }
}

impl<'de> Deserialize<'de> for PlotsSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PlotsSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("true, false or a list of \"energy\", \"specimen\", \"cracks\"")
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<PlotsSpec, E> {
                Ok(PlotsSpec(if v {
                    vec![PlotKind::Energy, PlotKind::Specimen, PlotKind::Cracks]
                } else {
                    Vec::new()
                }))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<PlotsSpec, A::Error> {
                let mut kinds = Vec::new();
                while let Some(k) = seq.next_element::<PlotKind>()? {
                    if !kinds.contains(&k) {
                        kinds.push(k);
                    }
                }
                Ok(PlotsSpec(kinds))
            }
        }
        d.deserialize_any(V)
    }
}

fn one() -> f64 {
    1.0
}
fn five() -> usize {
    5
}
fn eight() -> usize {
    8
}
fn energy_csv() -> String {
    "energy.csv".into()
}
