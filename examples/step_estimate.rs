//! How far the step estimate is from the step at which a run goes wrong, measured.
//!
//! ```text
//! cargo run --release --example step_estimate [-- --steps N]
//! ```
//!
//! For three scenes it prints the estimate (`SimulationBuilder::stable_dt`, with the mode
//! that sets it), then runs the scene at multiples of it, built with `unchecked_dt` and
//! `unguarded` (the run guard would stop the runs it measures), every particle kicked
//! with a random velocity of 1 mm/s, and reports the largest kinetic energy
//! over the run relative to the energy it starts with (the kick's and the elastic energy
//! of the contacts it is pressed into), and the bonds broken: a stable run keeps the ratio
//! at or below 1 and breaks nothing; an unstable one grows by orders of magnitude, or
//! breaks bonds of a cell whose mode runs away. The scenes:
//!
//! * `lattice`: the L-shape's brittle beam lattice (1876 cells of 1 cm, `BrittleBeam`,
//!   E = 10 GPa) at rest, bottom row fixed, eq. 5 contact with γ_n = 1e5 1/s; velocity
//!   Verlet;
//! * `pack`: 8 × 8 hexagons pressed face to face by 0.1 % and let go, eq. 7 without
//!   damping; velocity Verlet;
//! * `damped pack`: the same with the paper's damping γ_n = 1e5 1/s on eq. 7 (which keeps
//!   the elastic energy in the ledger, where eq. 5 keeps none); the Gear corrector, which
//!   damping limits.
//!
//! `docs/stability.md` quotes its table.

mod common;

use common::cli::{self, Args};
use dem_core::SimulationBuilder;
use dem_core::bonds_from_adjacency;
use dem_core::cohesion::{BrittleBeam, BrittleBeamParameters, CohesionModel, NoCohesion};
use dem_core::mesh::{Outline, Quadrant, RandomLattice};
use dem_core::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Options {
    steps: u64,
}

fn options() -> Result<Options, String> {
    let mut o = Options { steps: 20_000 };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--steps" => o.steps = args.parse(&flag)?,
            other => return Err(cli::unknown(other, "usage: step_estimate [--steps N]")),
        }
    }
    Ok(o)
}

/// The multiples of the estimate each scene runs at.
const FACTORS: [f64; 6] = [0.5, 1.0, 1.1, 1.2, 1.4, 2.0];

/// `particles` kicked with random velocities of 1 mm/s (seeded: the same kick each run).
fn kicked(particles: Vec<Particle>) -> Vec<Particle> {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    particles
        .into_iter()
        .map(|p| {
            let v = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU)) * 1e-3;
            p.with_velocity(v, 0.0)
        })
        .collect()
}

/// Runs `builder` at each multiple of its estimate and prints a row for each.
fn measure<C, B, I>(
    name: &str,
    builder: SimulationBuilder<C, B, I>,
    steps: u64,
) -> Result<(), DemError>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    I: Integrator,
{
    let estimate = builder.stable_dt()?;
    println!("\n{name}: estimate {estimate}");
    println!(
        "{:>7} {:>11} {:>14} {:>8}",
        "Δt/est", "Δt (s)", "max KE / E₀", "broken"
    );
    for factor in FACTORS {
        let dt = factor * estimate.dt;
        let mut sim = builder.clone().dt(dt).unchecked_dt().unguarded().build()?;
        let e0 = sim.energy().kinetic + sim.energy().elastic;
        let mut worst = 0.0f64;
        let run = sim.run(steps, &mut |s: &Simulation<C, B, I>| {
            worst = worst.max(s.energy().kinetic);
            if worst > 1e6 * e0 {
                Flow::Stop
            } else {
                Flow::Continue
            }
        });
        let growth = if run.is_err() {
            f64::INFINITY
        } else {
            worst / e0
        };
        println!(
            "{factor:>7.2} {dt:>11.3e} {growth:>14.3e} {:>8}",
            sim.broken_bond_count()
        );
    }
    Ok(())
}

/// Regular hexagons of circumradius `r` on a triangular lattice, face to face with their
/// six neighbours and pressed into them by 0.1 % of the across-flats size.
fn hexagon_pack(r: f64, rows: usize, cols: usize) -> Result<Vec<Particle>, DemError> {
    let hex = ConvexPolygon::regular(6, r)?;
    let s = r * 3f64.sqrt() * (1.0 - 1e-3);
    let (a1, a2) = (
        DVec2::new(0.5 * 3f64.sqrt(), 0.5) * s,
        DVec2::new(0.0, 1.0) * s,
    );
    Ok((0..rows * cols)
        .map(|k| {
            let (i, j) = ((k / cols) as f64, (k % cols) as f64);
            let centre = j * a1 + (i - (j / 2.0).floor()) * a2;
            Particle::new(hex.clone(), Pose::from_position(centre), 2500.0)
        })
        .collect())
}

fn main() {
    cli::main_with("step_estimate", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    println!(
        "runs of {} steps from a kick of 1 mm/s per particle",
        o.steps
    );
    // The L-shape lattice.
    let outline = Outline::l_shape(
        DVec2::ZERO,
        DVec2::splat(0.5),
        DVec2::splat(0.25),
        Quadrant::LowerRight,
    )?;
    let specimen = RandomLattice::new(0.01, 1.0, 2001)?.build(&outline)?;
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0)?;
    let fixed = cli::group(&specimen, "bottom")?;
    let particles = specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), 5000.0))
        .collect();
    let lattice = Simulation::builder(Composite::new(
        TillemansHerrmann::new(1e9, 1e5)?,
        Frictionless,
    ))
    .particles(kicked(particles))
    .motion(&fixed, Motion::Fixed)
    .cohesion(model, bonds)
    .integrator(VelocityVerlet);
    measure("lattice", lattice, o.steps)?;
    // The pack, undamped and damped, released from its pre-compression.
    let hexagons = hexagon_pack(0.005, 8, 8)?;
    let pack = Simulation::builder(Composite::new(FengOwen::new(1e11, 0.0)?, Frictionless))
        .particles(kicked(hexagons.clone()))
        .cohesion(NoCohesion, Vec::new())
        .integrator(VelocityVerlet);
    let law = Composite::new(FengOwen::new(1e11, 1e5)?, Frictionless);
    let damped = Simulation::builder(law).particles(kicked(hexagons));
    measure("pack", pack, o.steps)?;
    measure("damped pack", damped, o.steps)?;
    Ok(())
}
