//! A few hundred random convex polygons (5 to 8 vertices) fall into a box under gravity and
//! come to rest.
//!
//! ```text
//! cargo run --release --example settle [-- --particles N] [--seed S] [--time T]
//! ```
//!
//! Laws: Tillemans–Herrmann normal force (eq. 5) with the elasto-plastic Coulomb friction of
//! eq. 9 (which lets the pile stop, where eq. 8 would creep), Gear predictor–corrector.
//! Every 0.05 s it prints the kinetic energy, the mean and largest overlap ratio A₀/A
//! (overlap area over the smaller particle's area) and the contacts per particle.

mod common;

use common::cli::{self, Args};
use common::random_polygon;
use dem_core::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

struct Options {
    particles: usize,
    seed: u64,
    time: f64,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        particles: 300,
        seed: 1,
        time: 0.6,
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--particles" => o.particles = args.parse(&flag)?,
            "--seed" => o.seed = args.parse(&flag)?,
            "--time" => o.time = args.positive(&flag)?,
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: settle [--particles N] [--seed S] [--time T (s)]",
                ));
            }
        }
    }
    if o.particles == 0 {
        return Err("--particles must be at least 1".into());
    }
    Ok(o)
}

fn main() {
    cli::main_with("settle", options, run);
}

fn run(opts: &Options) -> Result<(), DemError> {
    let radius = 0.007;
    let pitch = 2.8 * radius;
    let columns = 16;
    let width = columns as f64 * pitch;
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let particles: Vec<Particle> = (0..opts.particles)
        .map(|k| {
            let (row, col) = (k / columns, k % columns);
            let x = -0.5 * width + pitch * (col as f64 + 0.5);
            let y = pitch * (row as f64 + 0.5) + 0.01;
            let v = DVec2::new(rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1));
            Particle::new(
                random_polygon(&mut rng, radius),
                Pose::new(
                    DVec2::new(x, y),
                    rng.random_range(0.0..std::f64::consts::TAU),
                ),
                2500.0,
            )
            .with_velocity(v, rng.random_range(-5.0..5.0))
        })
        .collect();

    // E_n = 1e7 Pa (soft, for speed): k ≈ E·b₀/d_c ≈ 1e7 N/m; with M ≈ 0.4 kg, ω ≈ 5e3 1/s,
    // so Δt = 1e-5 s resolves a contact with ~60 steps. γ_n damps it at ζ ≈ 0.3.
    let law = Composite::new(
        TillemansHerrmann::new(1e7, 3e3)?,
        CoulombSpring::new(5e6, 0.5)?,
    );
    let half = 0.5 * width;
    let dt = 5e-6;
    let mut sim = Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .wall(Wall::half_plane(DVec2::new(-half, 0.0), DVec2::X)?)
        .wall(Wall::half_plane(DVec2::new(half, 0.0), -DVec2::X)?)
        .gravity(DVec2::new(0.0, -9.81))
        .dt(dt)
        .build()?;

    println!(
        "settle: {} random polygons (5–8 vertices) into a box {:.0} cm wide, Δt = {dt:e} s",
        opts.particles,
        width * 100.0
    );
    println!(
        "{:>7} {:>13} {:>12} {:>12} {:>10}",
        "t (s)", "E_kin (J)", "mean A0/A", "max A0/A", "contacts"
    );
    let report = |s: &Simulation<_, _, _>| {
        let (mut sum, mut max, mut count) = (0.0f64, 0.0f64, 0usize);
        for c in s.contacts() {
            let a = match c.pair {
                dem_core::contact::ContactPair::Particles(i, j) => {
                    s.shape(i as usize).area().min(s.shape(j as usize).area())
                }
                dem_core::contact::ContactPair::Wall { particle, .. } => {
                    s.shape(particle as usize).area()
                }
            };
            let r = c.overlap_area / a;
            sum += r;
            max = max.max(r);
            count += 1;
        }
        // Each particle–particle contact touches two particles, a wall contact one.
        let ends: usize = s
            .contacts()
            .iter()
            .map(|c| match c.pair {
                dem_core::contact::ContactPair::Particles(..) => 2,
                dem_core::contact::ContactPair::Wall { .. } => 1,
            })
            .sum();
        println!(
            "{:>7.3} {:>13.4e} {:>12.3e} {:>12.3e} {:>10.2}",
            s.time(),
            s.energy().kinetic,
            if count > 0 { sum / count as f64 } else { 0.0 },
            max,
            ends as f64 / s.particle_count() as f64
        );
    };
    report(&sim);
    let started = Instant::now();
    let steps = (opts.time / dt).round() as u64;
    let every = (0.05 / dt).round() as u64;
    sim.run(steps, &mut Every::new(every, report))?;
    let seconds = started.elapsed().as_secs_f64();
    println!(
        "{} steps in {seconds:.2} s: {:.2} million particle-steps per second ({} cores)",
        steps,
        steps as f64 * opts.particles as f64 / seconds / 1e6,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    Ok(())
}
