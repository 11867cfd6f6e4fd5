//! The settled pile of random polygons that `stability_table` and `pack_speed` run on:
//! random convex 5–8-gons of mean radius 5.6 mm (about 1 cm², the cells of the paper's
//! biaxial test), ρ = 5000 kg/m³, poured into a box 40 cm wide under 100 g and settled.

use super::random_polygon;
use dem_core::SimulationBuilder;
use dem_core::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Mean radius of the random polygons (m).
pub const RADIUS: f64 = 0.0056;
/// Density (kg/m³): the paper's 5 g/cm³.
pub const DENSITY: f64 = 5000.0;
/// Gravity (m/s²): 100 g, so that the pile settles ten times sooner than under 1 g and its
/// deepest overlaps (about 0.3 % of a diameter) are of the order of those of the paper's
/// biaxial test under q = 1 kN/cm² (about 1 %).
pub const GRAVITY: f64 = 981.0;
/// Width of the box (m), the paper's 40 cm.
pub const WIDTH: f64 = 0.4;

/// The random polygons on a grid over the box, a little apart, with small random
/// velocities (seeded).
pub fn pour(n: usize) -> Vec<Particle> {
    let mut rng = ChaCha8Rng::seed_from_u64(2500);
    // The polygons reach out to 1.25 radii: a pitch of 2.5 radii keeps them apart.
    let pitch = 2.5 * RADIUS;
    let columns = (WIDTH / pitch).floor() as usize;
    (0..n)
        .map(|k| {
            let (row, col) = (k / columns, k % columns);
            let x = -0.5 * WIDTH + pitch * (col as f64 + 0.5);
            let y = pitch * (row as f64 + 0.5) + 0.3 * RADIUS;
            let v = DVec2::new(rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05));
            Particle::new(
                random_polygon(&mut rng, RADIUS),
                Pose::new(
                    DVec2::new(x, y),
                    rng.random_range(0.0..std::f64::consts::TAU),
                ),
                DENSITY,
            )
            .with_velocity(v, 0.0)
        })
        .collect()
}

/// Floor and side walls of the box.
pub fn walls() -> Result<[Wall; 3], DemError> {
    Ok([
        Wall::half_plane(DVec2::ZERO, DVec2::Y)?,
        Wall::half_plane(DVec2::new(-0.5 * WIDTH, 0.0), DVec2::X)?,
        Wall::half_plane(DVec2::new(0.5 * WIDTH, 0.0), -DVec2::X)?,
    ])
}

/// A pack builder of `particles` with `law` in the box under gravity.
pub fn builder<C: ContactLaw + Clone>(
    law: C,
    particles: &[Particle],
) -> Result<SimulationBuilder<C>, DemError> {
    let mut b = Simulation::builder(law)
        .particles(particles.iter().cloned())
        .gravity(DVec2::new(0.0, -GRAVITY));
    for w in walls()? {
        b = b.wall(w);
    }
    Ok(b)
}

/// Pours and settles the pack with `law` (damped), velocity Verlet at 0.8 times its
/// estimate, until the kinetic energy per particle is below 10⁻⁷·M̄gd̄ (or 0.5 s); returns
/// the particles at rest where they settled.
pub fn settle<C: ContactLaw + Clone>(law: C, n: usize) -> Result<Vec<Particle>, DemError> {
    let particles = pour(n);
    let builder = builder(law, &particles)?.integrator(VelocityVerlet);
    let estimate = builder.stable_dt()?;
    let dt = 0.8 * estimate.dt;
    let mut sim = builder.dt(dt).build()?;
    let mean_mass = particles.iter().map(Particle::mass).sum::<f64>() / n as f64;
    let threshold = 1e-7 * mean_mass * GRAVITY * 2.0 * RADIUS * n as f64;
    let started = Instant::now();
    let chunk = 2000;
    while sim.time() < 0.5 {
        sim.run(chunk, &mut ())?;
        if sim.energy().kinetic < threshold {
            break;
        }
    }
    println!(
        "  settled in {:.3} s simulated ({} steps of {dt:.2e} s, {:.0} s wall), kinetic energy {:.2e} J (rest below {threshold:.2e} J), {} contacts",
        sim.time(),
        sim.step_count(),
        started.elapsed().as_secs_f64(),
        sim.energy().kinetic,
        sim.contact_count()
    );
    Ok(particles
        .into_iter()
        .enumerate()
        .map(|(i, p)| Particle {
            pose: sim.pose(i),
            velocity: DVec2::ZERO,
            angular_velocity: 0.0,
            ..p
        })
        .collect())
}
