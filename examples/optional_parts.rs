//! What each optional part of a simulation costs on the same scene: the run guard, an
//! observer called every step, a cohesion model compiled in but holding no bond, the
//! background plate.
//!
//! ```text
//! cargo run --release --example optional_parts [-- --rounds N --steps K]
//! ```
//!
//! The scene is a settled pack of 2500 hexagons in a box under gravity (Feng–Owen with
//! damping, eq. 9 friction, Gear), the pack of `benches/step.rs`, run on one thread. Every
//! variant starts from the same settled state; the variants take turns, `K` steps each per
//! round (default 200), for `N` rounds (default 15), so that the load of a shared machine
//! falls on all of them alike. The table gives each variant's cost per particle-step in its
//! best round and its cost against the bare simulation (guard off, no observer,
//! `NoCohesion`, no plate): the ratio of the best rounds (the figure least touched by other
//! load), and the median, smallest and largest of the per-round ratios (against the
//! first variant run, `bare` unless `--only` leaves it out).
//!
//! On a shared machine wall time is noisy; instruction counts are not. `--only NAME` runs
//! only the variants whose name starts with NAME, so that under callgrind
//!
//! ```text
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/optional_parts --rounds 1 --steps 200 --only "run guard"
//! ```
//!
//! minus the same with `--steps 0` (the build and the settling) is the instruction count
//! of 200 steps (see `docs/performance.md`).

mod common;

use common::cli::{Args, main_with, unknown};
use common::honeycomb;
use dem_core::SimulationBuilder;
use dem_core::cohesion::{BeamElasticity, BrittleBeam, BrittleBeamParameters};
use dem_core::prelude::*;
use std::time::Instant;

/// Side of the pack in hexagons.
const SIDE: usize = 50;

type Law = Composite<FengOwen, CoulombSpring>;

/// The hexagons of `benches/step.rs`.
fn hexagons() -> Result<Vec<Particle>, DemError> {
    honeycomb::hexagons(SIDE)
}

/// `particles` in the box of `benches/step.rs` under gravity, on one thread.
fn pack(particles: Vec<Particle>) -> Result<SimulationBuilder<Law>, DemError> {
    let r = honeycomb::RADIUS;
    let width = honeycomb::box_width(SIDE);
    let law = Composite::new(FengOwen::new(1e12, 1e4)?, CoulombSpring::new(1e8, 0.29)?);
    Ok(Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .wall(Wall::half_plane(DVec2::new(-0.25 * r, 0.0), DVec2::X)?)
        .wall(Wall::half_plane(DVec2::new(width, 0.0), -DVec2::X)?)
        .gravity(DVec2::new(0.0, -9.81))
        .parallel(false)
        .dt(2e-7))
}

/// One way of stepping a copy of the scene: a name and `K` steps.
struct Variant {
    name: &'static str,
    step: Box<dyn FnMut(u64) -> Result<(), DemError>>,
    seconds: Vec<f64>,
}

fn variant<C, B, I>(name: &'static str, mut sim: Simulation<C, B, I>, every_step: bool) -> Variant
where
    C: ContactLaw + 'static,
    B: CohesionModel + 'static,
    I: Integrator + 'static,
{
    let step = move |k: u64| -> Result<(), DemError> {
        if every_step {
            let mut sum = 0.0;
            sim.run(k, &mut |s: &Simulation<C, B, I>| sum += s.energy().kinetic)?;
            std::hint::black_box(sum);
        } else {
            sim.run(k, &mut ())?;
        }
        Ok(())
    };
    Variant {
        name,
        step: Box::new(step),
        seconds: Vec::new(),
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The number of rounds and the steps per variant and round.
struct Options {
    rounds: usize,
    steps: u64,
    /// Run only the variants whose name starts with this (for instruction counts).
    only: Option<String>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        rounds: 15,
        steps: 200,
        only: None,
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--rounds" => o.rounds = args.parse(&flag)?,
            "--steps" => o.steps = args.parse(&flag)?,
            "--only" => o.only = Some(args.value(&flag)?),
            other => {
                return Err(unknown(
                    other,
                    "optional_parts [--rounds N] [--steps K] [--only NAME]",
                ));
            }
        }
    }
    if o.rounds == 0 {
        return Err("--rounds must be positive".into());
    }
    Ok(o)
}

fn main() {
    main_with("optional_parts", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    let (rounds, steps) = (o.rounds, o.steps);
    // Settle once, guard off; every variant starts from this state (rebuilt, so the
    // integrator's history starts afresh in all of them alike).
    let mut settled = pack(hexagons()?)?.unguarded().build()?;
    settled.run(300, &mut ())?;
    let n = settled.particle_count();
    let base = || pack(settled_particles(&settled));
    let beams = BrittleBeam::new(BrittleBeamParameters::new(
        BeamElasticity::new(1e10, 4e9)?,
        0.03,
        0.05,
    )?);
    let plate = BackgroundPlate {
        friction: PlateFriction::new(8.4e8, 0.26)?,
        pressure: PlatePressure::Weight { gravity: 9.81 },
    };
    let mut variants = vec![
        variant("bare", base()?.unguarded().build()?, false),
        variant("run guard", base()?.build()?, false),
        variant("observer every step", base()?.unguarded().build()?, true),
        variant(
            "brittle beam model, no bond",
            base()?.unguarded().cohesion(beams, Vec::new()).build()?,
            false,
        ),
        variant(
            "background plate (in use)",
            base()?.unguarded().background_plate(plate).build()?,
            false,
        ),
    ];
    if let Some(only) = &o.only {
        variants.retain(|v| v.name.starts_with(only.as_str()));
    }
    println!(
        "{n} hexagons, {} contacts, one thread, {rounds} rounds of {steps} steps per variant",
        settled.contact_count()
    );
    for _ in 0..rounds {
        for v in &mut variants {
            let t = Instant::now();
            (v.step)(steps)?;
            v.seconds.push(t.elapsed().as_secs_f64());
        }
    }
    if variants.is_empty() || steps == 0 {
        return Ok(());
    }
    let base_times = variants[0].seconds.clone();
    let base_best = base_times.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "\n| part | ns per particle-step (best round) | cost against bare: best rounds | \
         per-round ratios: median (min … max) |"
    );
    println!("| --- | --- | --- | --- |");
    for v in &mut variants {
        let mut ratios: Vec<f64> = v
            .seconds
            .iter()
            .zip(&base_times)
            .map(|(t, b)| t / b - 1.0)
            .collect();
        let best = v.seconds.iter().copied().fold(f64::INFINITY, f64::min);
        let per = best / (steps as f64 * n as f64) * 1e9;
        let mid = median(&mut ratios);
        let (lo, hi) = (ratios[0], ratios[ratios.len() - 1]);
        println!(
            "| {} | {per:.0} | {:+.1} % | {:+.1} % ({:+.1} … {:+.1} %) |",
            v.name,
            100.0 * (best / base_best - 1.0),
            100.0 * mid,
            100.0 * lo,
            100.0 * hi
        );
    }
    Ok(())
}

/// The particles of `sim` at their current poses and velocities.
fn settled_particles(sim: &Simulation<Law>) -> Vec<Particle> {
    (0..sim.particle_count())
        .map(|i| {
            Particle::new(sim.shape(i).clone(), sim.pose(i), 7850.0)
                .with_velocity(sim.velocity(i), sim.angular_velocity(i))
        })
        .collect()
}
