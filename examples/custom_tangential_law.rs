//! A tangential contact law of one's own, written outside the library and run in a scene:
//! Coulomb friction smoothed near zero sliding speed, f_t = −μ·f_n·tanh(v_t/v₀).
//!
//! ```text
//! cargo run --release --example custom_tangential_law
//! ```
//!
//! A [`TangentialLaw`] gets the contact (its relative velocity, normal, pair) and the normal
//! force of this step, and returns the tangential force with the power it dissipates (the
//! energy ledger books it as friction). Its per-contact history is its associated `State`:
//! `()` here, the law has no memory.
//!
//! The scene: a flat block sliding on a floor under gravity. Coulomb friction brakes it at
//! μ·g, so it stops after v²/(2μg); the example prints the distance against that closed
//! form and the friction dissipation against the kinetic energy it started with, and its
//! tests check both.

mod common;

use dem_core::contact::{ContactInput, TangentialForce};
use dem_core::geom::InvalidValue;
use dem_core::prelude::*;

/// Coulomb friction with coefficient `mu`, smoothed over sliding speeds below `v0` (m/s in
/// SI): the force is continuous through zero speed, so a block comes to rest without
/// chattering, and it creeps at a speed ∝ v₀ under a load below the friction limit.
#[derive(Clone, Copy, Debug)]
struct SmoothCoulomb {
    mu: f64,
    v0: f64,
}

impl SmoothCoulomb {
    fn new(mu: f64, v0: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            mu: InvalidValue::non_negative("SmoothCoulomb", "mu", mu)?,
            v0: InvalidValue::positive("SmoothCoulomb", "v0", v0)?,
        })
    }
}

impl TangentialLaw for SmoothCoulomb {
    type State = ();

    fn tangential_force(&self, c: &ContactInput<'_>, normal: f64, _: &mut ()) -> TangentialForce {
        let v_t = c.tangential_velocity();
        let force = -self.mu * normal * (v_t / self.v0).tanh();
        TangentialForce {
            force,
            energy: 0.0,
            friction_power: -force * v_t,
        }
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        Self::new(self.mu, self.v0).map(|_| ())
    }
}

/// The block (4 cm × 1 cm, 1 kg per unit thickness), the friction and gravity.
const WIDTH: f64 = 0.04;
const HEIGHT: f64 = 0.01;
const DENSITY: f64 = 2500.0;
const MU: f64 = 0.3;
const G: f64 = 9.81;
const DT: f64 = 2e-6;

/// What one slide gave: the distance, the time to rest, and the friction dissipation.
struct Slide {
    distance: f64,
    time: f64,
    dissipated: f64,
}

/// Launches the block at `speed` along the floor and lets it come to rest.
fn slide(speed: f64) -> Result<Slide, DemError> {
    // Eq. 7 with k = E·w² = 1.6e8 N/m for the flat contact, damped at ζ ≈ 0.2.
    let law = Composite::new(FengOwen::new(1e11, 5e3)?, SmoothCoulomb::new(MU, 1e-3)?);
    let block = ConvexPolygon::rectangle(WIDTH, HEIGHT)?;
    let start = DVec2::new(0.0, 0.5 * HEIGHT - 1e-7);
    let mut sim = Simulation::builder(law)
        .particle(
            Particle::new(block, Pose::from_position(start), DENSITY)
                .with_velocity(DVec2::new(speed, 0.0), 0.0),
        )
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .gravity(DVec2::new(0.0, -G))
        // Smoothed friction is a stiff dashpot near zero speed (slope μ·f_n/v₀): velocity
        // Verlet takes it at this step, where the Gear corrector would not.
        .integrator(VelocityVerlet)
        .dt(DT)
        .build()?;
    let limit = (2.0 * speed / (MU * G) / DT) as u64;
    sim.run(limit, &mut |s: &Simulation<_, _, _>| {
        if s.velocity(0).x <= 1e-3 * speed {
            Flow::Stop
        } else {
            Flow::Continue
        }
    })?;
    Ok(Slide {
        distance: sim.position(0).x,
        time: sim.time(),
        dissipated: sim.energy().friction_dissipation,
    })
}

fn main() {
    common::cli::main_with(
        "custom_tangential_law",
        common::cli::no_options("usage: custom_tangential_law"),
        |_: &()| report(),
    );
}

fn report() -> Result<(), DemError> {
    println!("a flat block sliding on a floor, smoothed Coulomb friction μ = {MU}");
    println!(
        "{:>9} {:>14} {:>14} {:>18}",
        "v (m/s)", "distance (mm)", "v²/2μg (mm)", "dissipated / ½Mv²"
    );
    for speed in [0.1, 0.3, 0.5] {
        let s = slide(speed)?;
        let mass = DENSITY * WIDTH * HEIGHT;
        println!(
            "{speed:>9} {:>14.3} {:>14.3} {:>18.4}   ({:.3} s)",
            s.distance * 1e3,
            speed * speed / (2.0 * MU * G) * 1e3,
            s.dissipated / (0.5 * mass * speed * speed),
            s.time
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_block_stops_after_the_coulomb_distance() {
        let speed = 0.3;
        let s = slide(speed).unwrap();
        // v²/(2μg) = 15.3 mm, in v/(μg) = 0.102 s. The smoothing (v₀ = 1 mm/s) and the
        // stop criterion (v < 0.3 mm/s) leave well under 0.1 % of it; the block's slight
        // tilt and the normal dashpot under 1 %.
        let expected = speed * speed / (2.0 * MU * G);
        assert!(
            (s.distance - expected).abs() < 1e-2 * expected,
            "{} vs {expected}",
            s.distance
        );
        assert!(
            (s.time - speed / (MU * G)).abs() < 1e-2 * s.time,
            "{}",
            s.time
        );
    }

    #[test]
    fn friction_dissipates_the_kinetic_energy() {
        let speed = 0.3;
        let s = slide(speed).unwrap();
        let kinetic = 0.5 * DENSITY * WIDTH * HEIGHT * speed * speed;
        assert!(
            (s.dissipated - kinetic).abs() < 1e-2 * kinetic,
            "{} vs {kinetic}",
            s.dissipated
        );
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        assert_eq!(SmoothCoulomb::new(-0.1, 1.0).unwrap_err().name, "mu");
        assert_eq!(SmoothCoulomb::new(0.3, 0.0).unwrap_err().name, "v0");
    }
}
