//! Long runs at rest: a settled pack and a bonded lattice left alone for 10⁶ steps must stay
//! at rest (no creep, no energy from nowhere, no bond broken).
//!
//! ```text
//! cargo run --release --example long_runs [-- --steps N] [--particles N] [--seed S]
//! ```
//!
//! Three scenes, each run with the run guard on (its defaults):
//!
//! * **pack**: `--particles` random polygons (5–8 vertices, 5 mm) dropped into a box under
//!   gravity, Feng–Owen contacts (eq. 7, damped) with elasto-plastic Coulomb friction
//!   (eq. 9), velocity Verlet; settled until the kinetic energy is below 10⁻⁹ of the pack's
//!   potential energy scale Σ M g d, then left for `--steps` steps;
//! * **brittle lattice**: a random Voronoi lattice of 1 cm cells on 10 × 10 cm, every shared
//!   edge bonded by a brittle beam (eq. 13), its bottom row fixed, hanging under gravity from
//!   its rest geometry for `--steps` steps (no damping: the sag's small oscillation goes on);
//! * **interface lattice**: the same lattice bonded by softening interfaces.
//!
//! Every tenth of the run it prints one row: the largest speed over the speed of a fall
//! through one particle size in one second, `v·1 s/d` (so that "at rest" reads as a small
//! pure number), the kinetic energy over the scene's energy scale Σ M g d, the largest
//! displacement since the rest phase began over the mean particle size d, the ledger's
//! residual (its balance minus the balance when the rest phase began) over Σ M g d, and
//! the bonds broken. `docs/reliability.md` ("Long runs") has the table of the full run.
//!
//! The test at the bottom (`cargo test --example long_runs`) runs the same scenes, shorter.

mod common;

use common::cli::{self, Args};
use common::random_polygon;
use dem_core::cohesion::{
    BrittleBeam, BrittleBeamParameters, InterfaceParameters, SofteningInterface,
};
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use dem_core::{SimulationBuilder, bonds_from_adjacency};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Options {
    steps: u64,
    particles: usize,
    seed: u64,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        steps: 1_000_000,
        particles: 300,
        seed: 1,
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--steps" => o.steps = args.parse(&flag)?,
            "--particles" => o.particles = args.parse(&flag)?,
            "--seed" => o.seed = args.parse(&flag)?,
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: long_runs [--steps N] [--particles N] [--seed S]",
                ));
            }
        }
    }
    if o.particles == 0 || o.steps < 10 {
        return Err("--particles must be at least 1 and --steps at least 10".into());
    }
    Ok(o)
}

fn main() {
    cli::main_with("long_runs", options, run);
}

const GRAVITY: f64 = 9.81;

/// One row of the table: the state of a scene at rest, in pure numbers (see the module
/// docs).
#[derive(Clone, Copy, Debug, Default)]
struct Row {
    step: u64,
    /// Largest ‖v‖ over d / (1 s).
    speed: f64,
    /// Kinetic energy over Σ M g d.
    kinetic: f64,
    /// Largest ‖x − x₀‖ over d.
    drift: f64,
    /// (balance − balance₀) over Σ M g d.
    residual: f64,
    broken: u64,
}

/// The state at the start of the rest phase, against which the rows are measured.
struct Rest {
    positions: Vec<DVec2>,
    balance: f64,
    /// Mean equal-area diameter d.
    size: f64,
    /// Σ M g d over the free particles.
    scale: f64,
    start_step: u64,
}

impl Rest {
    fn new<S: SimulationView>(sim: &S) -> Self {
        let n = sim.particle_count();
        let size = (0..n)
            .map(|i| sim.shape(i).equal_area_diameter())
            .sum::<f64>()
            / n as f64;
        let scale = (0..n).map(|i| sim.mass(i)).sum::<f64>() * GRAVITY * size;
        Self {
            positions: (0..n).map(|i| sim.position(i)).collect(),
            balance: sim.energy().balance(),
            size,
            scale,
            start_step: sim.step_count(),
        }
    }

    fn row<C: ContactLaw, B: CohesionModel, I: Integrator>(&self, s: &Simulation<C, B, I>) -> Row {
        let n = s.particle_count();
        let speed = (0..n).map(|i| s.velocity(i).length()).fold(0.0, f64::max);
        let drift = (0..n)
            .map(|i| (s.position(i) - self.positions[i]).length())
            .fold(0.0, f64::max);
        Row {
            step: s.step_count() - self.start_step,
            speed: speed / self.size,
            kinetic: s.energy().kinetic / self.scale,
            drift: drift / self.size,
            residual: (s.energy().balance() - self.balance) / self.scale,
            broken: s.broken_bond_count(),
        }
    }
}

/// Runs `sim` for `steps` steps at rest and returns `rows` rows, evenly spaced (the last
/// at the end), and the largest value of each column over all of them.
fn rest<C: ContactLaw, B: CohesionModel, I: Integrator>(
    sim: &mut Simulation<C, B, I>,
    steps: u64,
    rows: u64,
) -> Result<(Vec<Row>, Row), DemError> {
    let start = Rest::new(sim);
    let mut out = Vec::new();
    let every = (steps / rows).max(1);
    sim.run(
        steps,
        &mut Every::new(every, |s: &Simulation<C, B, I>| out.push(start.row(s))),
    )?;
    let mut worst = Row::default();
    for r in &out {
        worst.step = worst.step.max(r.step);
        worst.speed = worst.speed.max(r.speed);
        worst.kinetic = worst.kinetic.max(r.kinetic);
        worst.drift = worst.drift.max(r.drift);
        worst.residual = worst.residual.max(r.residual.abs());
        worst.broken = worst.broken.max(r.broken);
    }
    Ok((out, worst))
}

type PackSim = Simulation<Composite<FengOwen, CoulombSpring>, NoCohesion, VelocityVerlet>;

/// `particles` random polygons of 5 mm dropped into a box 20 particles wide, settled until
/// the kinetic energy is below 10⁻⁹ Σ M g d (or 40 000 steps). Returns the simulation and
/// the settling steps.
fn settled_pack(particles: usize, seed: u64) -> Result<(PackSim, u64), DemError> {
    let radius = 0.005;
    let pitch = 2.6 * radius;
    let columns = 20;
    let width = columns as f64 * pitch;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cells: Vec<Particle> = (0..particles)
        .map(|k| {
            let (row, col) = (k / columns, k % columns);
            let x = -0.5 * width + pitch * (col as f64 + 0.5);
            let y = pitch * (row as f64 + 0.5);
            Particle::new(
                random_polygon(&mut rng, radius),
                Pose::new(
                    DVec2::new(x, y),
                    rng.random_range(0.0..std::f64::consts::TAU),
                ),
                2500.0,
            )
        })
        .collect();
    // E = 6e9: a column of 15 particles of 0.15 kg presses the bottom contact with ~20 N,
    // an overlap of ~1 % of a particle's area (F = E·A₀·b₀, b₀ ≈ 5 mm). γ_n = 1e3 1/s damps
    // a contact (ω ≈ √(E b₀²/M) ≈ 1e3 1/s) at ζ ≈ 0.5; E_t = 5e4 is a third of E·b₀².
    let law = Composite::new(FengOwen::new(6e9, 1e3)?, CoulombSpring::new(5e4, 0.5)?);
    let half = 0.5 * width;
    let builder = Simulation::builder(law)
        .particles(cells)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .wall(Wall::half_plane(DVec2::new(-half, 0.0), DVec2::X)?)
        .wall(Wall::half_plane(DVec2::new(half, 0.0), -DVec2::X)?)
        .gravity(DVec2::new(0.0, -GRAVITY))
        .integrator(VelocityVerlet);
    let dt = 0.5 * builder.stable_dt()?.dt;
    let mut sim = builder.dt(dt).build()?;
    let scale = Rest::new(&sim).scale;
    let mut settling = 0;
    while settling < 40_000 {
        sim.run(1000, &mut ())?;
        settling += 1000;
        if sim.energy().kinetic < 1e-9 * scale {
            break;
        }
    }
    Ok((sim, settling))
}

/// A random Voronoi lattice of 1 cm cells on 10 × 10 cm, every shared edge bonded by
/// `model`, the bottom row fixed, under gravity, at rest in its rest geometry; Δt half the
/// stable step.
fn hanging_lattice<M: CohesionModel + Clone>(
    model: M,
    seed: u64,
) -> Result<Simulation<Composite<FengOwen, CoulombSpring>, M, VelocityVerlet>, DemError> {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.1, 0.1))?;
    let specimen = RandomLattice::new(0.01, 1.0, seed)?.build(&outline)?;
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0)?;
    let bottom = specimen.require_group("bottom")?.to_vec();
    let law = Composite::new(FengOwen::new(1e12, 1e4)?, CoulombSpring::new(1e8, 0.3)?);
    let builder: SimulationBuilder<_, M, VelocityVerlet> = Simulation::builder(law)
        .particles(
            specimen
                .cells()
                .iter()
                .map(|c| Particle::new(c.polygon.clone(), c.pose(), 2400.0)),
        )
        .motion(&bottom, Motion::Fixed)
        .cohesion(model, bonds)
        .gravity(DVec2::new(0.0, -GRAVITY))
        .integrator(VelocityVerlet);
    let dt = 0.5 * builder.stable_dt()?.dt;
    builder.dt(dt).build()
}

fn print_table(name: &str, dt: f64, rows: &[Row], worst: &Row) {
    println!("\n{name} (Δt = {dt:.3e} s)");
    println!(
        "{:>9} {:>11} {:>11} {:>11} {:>11} {:>7}",
        "step", "v·1s/d", "E_kin/Mgd", "drift/d", "residual", "broken"
    );
    for r in rows {
        println!(
            "{:>9} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e} {:>7}",
            r.step, r.speed, r.kinetic, r.drift, r.residual, r.broken
        );
    }
    println!(
        "{:>9} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e} {:>7}",
        "largest", worst.speed, worst.kinetic, worst.drift, worst.residual, worst.broken
    );
}

fn run(o: &Options) -> Result<(), DemError> {
    println!("long_runs: {} steps at rest per scene", o.steps);
    let (mut pack, settling) = settled_pack(o.particles, o.seed)?;
    println!("pack: {} polygons settled in {settling} steps", o.particles);
    let (rows, worst) = rest(&mut pack, o.steps, 10)?;
    print_table("pack at rest", pack.dt(), &rows, &worst);

    let brittle = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let mut lattice = hanging_lattice(brittle, o.seed)?;
    let bonds = lattice.bond_count();
    let (rows, worst) = rest(&mut lattice, o.steps, 10)?;
    print_table(
        &format!("brittle-beam lattice, {bonds} bonds"),
        lattice.dt(),
        &rows,
        &worst,
    );

    let interface = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let mut lattice = hanging_lattice(interface, o.seed)?;
    let bonds = lattice.bond_count();
    let (rows, worst) = rest(&mut lattice, o.steps, 10)?;
    print_table(
        &format!("interface lattice, {bonds} bonds"),
        lattice.dt(),
        &rows,
        &worst,
    );
    Ok(())
}

/// The same scenes, shortened so that `cargo test` can afford them (a few seconds each):
/// 150 polygons settled, then 2·10⁴ steps at rest; each lattice 2·10⁴ steps. The full
/// length (10⁶ steps) is `cargo run --release --example long_runs`.
///
/// The limits, each a pure number (see the module docs), and why:
/// * no energy from nowhere: the ledger's residual stays below 10⁻⁹ Σ M g d. At rest the
///   balance changes only by round-off of its terms (of order Σ M g h, some ten Σ M g d),
///   ~10⁻¹⁵ relative per step; 10⁴ steps measured 10⁻¹² for the pack and 3·10⁻¹⁰ for the
///   lattices, whose bonds carry the weight;
/// * no creep of the pack: no particle moves by more than 10⁻³ of its size in the rest
///   phase (the end of the settling moved them by 2·10⁻⁴); creep at that rate would move
///   them by 5·10⁻² d over 10⁶ steps;
/// * at rest: E_kin < 10⁻⁷ Σ M g d, an rms speed of √(2·10⁻⁷ g d) ≈ 0.1 mm/s, the speed of
///   a fall through 10⁻⁷ of a particle size;
/// * the lattices: no bond breaks, and no cell moves by more than 10⁻⁴ of its size (the sag
///   under the lattice's own weight, ~10⁻⁶ d, oscillates undamped about the rest geometry).
#[cfg(test)]
mod tests {
    use super::*;

    const STEPS: u64 = 20_000;

    #[test]
    fn a_settled_pack_stays_at_rest() {
        let (mut pack, _) = settled_pack(150, 1).unwrap();
        let (_, worst) = rest(&mut pack, STEPS, 20).unwrap();
        assert!(worst.residual < 1e-9, "{worst:?}");
        assert!(worst.drift < 1e-3, "{worst:?}");
        assert!(worst.kinetic < 1e-7, "{worst:?}");
    }

    fn lattice_stays_at_rest<M: CohesionModel + Clone>(model: M) {
        let mut lattice = hanging_lattice(model, 1).unwrap();
        let bonds = lattice.bond_count();
        assert!(bonds > 200, "{bonds} bonds");
        let (_, worst) = rest(&mut lattice, STEPS, 20).unwrap();
        assert_eq!(worst.broken, 0);
        assert_eq!(lattice.bond_count(), bonds);
        assert!(worst.residual < 1e-9, "{worst:?}");
        assert!(worst.drift < 1e-4, "{worst:?}");
    }

    #[test]
    fn a_brittle_beam_lattice_at_rest_breaks_no_bond() {
        lattice_stays_at_rest(BrittleBeam::new(BrittleBeamParameters::l_shape()));
    }

    #[test]
    fn an_interface_lattice_at_rest_breaks_no_bond() {
        lattice_stays_at_rest(SofteningInterface::new(
            InterfaceParameters::concrete_matrix(),
        ));
    }
}
