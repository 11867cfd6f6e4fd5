//! Energy conservation of the two normal laws without damping or friction, against the
//! time step: a gas of 36 random polygons colliding and rotating in a closed box.
//!
//! ```text
//! cargo run --release --example energy_drift
//! ```
//!
//! Feng–Owen (eq. 7) has the potential ½E_n·A₀², so kinetic + elastic energy is conserved
//! up to the integrator's error. Tillemans–Herrmann (eq. 5) has none: its energy is
//! measured at the instants when no two bodies touch (then it is all kinetic).

mod common;

use common::random_polygon;
use dem_core::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const HALF: f64 = 0.06;

fn gas(seed: u64) -> Vec<Particle> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pitch = 2.0 * HALF / 6.0;
    (0..36)
        .map(|k| {
            let c = DVec2::new(
                -HALF + pitch * ((k % 6) as f64 + 0.5),
                -HALF + pitch * ((k / 6) as f64 + 0.5),
            );
            let v = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU)) * 0.5;
            Particle::new(
                random_polygon(&mut rng, 0.005),
                Pose::new(c, rng.random_range(0.0..6.3)),
                2500.0,
            )
            .with_velocity(v, rng.random_range(-25.0..25.0))
        })
        .collect()
}

/// Runs for `duration`; returns (largest |E − E₀|/E₀ with E = kinetic + elastic, the
/// change of the contact-free energy from start to the last contact-free instant).
fn run<N: NormalLaw>(normal: N, dt: f64, duration: f64) -> Result<(f64, f64), DemError> {
    let mut b = Simulation::builder(Composite::new(normal, Frictionless))
        .particles(gas(7))
        .integrator(VelocityVerlet)
        .dt(dt);
    for n in [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y] {
        b = b.wall(Wall::half_plane(-n * HALF, n)?);
    }
    let mut sim = b.build()?;
    let e0 = sim.energy().kinetic;
    let (mut worst, mut free) = (0.0f64, 0.0);
    sim.run((duration / dt).round() as u64, &mut |s: &Simulation<
        _,
        _,
        _,
    >| {
        let e = s.energy();
        worst = worst.max(((e.kinetic + e.elastic - e0) / e0).abs());
        if s.contact_count() == 0 {
            free = (e.kinetic - e0) / e0;
        }
    })?;
    Ok((worst, free))
}

fn main() {
    common::cli::main_with(
        "energy_drift",
        common::cli::no_options("usage: energy_drift"),
        report,
    );
}

/// Runs both laws at three steps and prints the table.
fn report(_: &()) -> Result<(), DemError> {
    let duration = 0.3;
    println!("36 random polygons in a box, no damping or friction, velocity Verlet, {duration} s");
    println!(
        "{:>22} {:>9} {:>16} {:>22}",
        "normal law", "Δt (s)", "max |ΔE|/E₀", "ΔE/E₀ (contact-free)"
    );
    for dt in [2e-6, 1e-6, 5e-7] {
        let (w, f) = run(FengOwen::new(2e11, 0.0)?, dt, duration)?;
        println!(
            "{:>22} {:>9.1e} {:>16.3e} {:>22.3e}",
            "Feng–Owen (eq. 7)", dt, w, f
        );
    }
    for dt in [2e-6, 1e-6, 5e-7] {
        // Stiffness giving the same contact duration for a flat contact of 1 cm.
        let (w, f) = run(
            TillemansHerrmann::new(2e11 * 0.01 * 0.0056, 0.0)?,
            dt,
            duration,
        )?;
        println!(
            "{:>22} {:>9.1e} {:>16.3e} {:>22.3e}",
            "Tillemans–Herrmann (5)", dt, w, f
        );
    }
    Ok(())
}
