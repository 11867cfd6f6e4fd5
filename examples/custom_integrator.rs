//! A time integrator of one's own, written outside the library and run in a scene:
//! symplectic Euler (kick, then drift).
//!
//! ```text
//! cargo run --release --example custom_integrator
//! ```
//!
//! An [`Integrator`] works in two phases around the simulation's force pass: `predict`
//! moves a particle's degrees of freedom to t + Δt before the forces are computed, and
//! `correct` finishes the step with the accelerations they give. Whatever it carries from
//! step to step per particle is its associated `State`, kept in a contiguous array beside
//! the degrees of freedom. Symplectic Euler does the whole step in `predict` with the last
//! step's acceleration and only stores the new one in `correct`: one force evaluation per
//! step, first order, no energy drift for conservative forces.
//!
//! The scene: a square falling onto a floor and bouncing off an undamped contact (eq. 7).
//! In free flight the method's positions follow a closed form of its own, and its energy
//! error grows at first order in Δt; at the bounce it gives the impact speed back up to an
//! error that shrinks with the step. The example prints the rebound beside Verlet's; its
//! tests check all three.

mod common;

use dem_core::integrate::Dof;
use dem_core::prelude::*;

/// Symplectic Euler: v ← v + a·Δt, then q ← q + v·Δt, with the acceleration of the last
/// step.
#[derive(Clone, Copy, Debug, Default)]
struct SymplecticEuler;

impl Integrator for SymplecticEuler {
    /// The last step's acceleration.
    type State = DVec3;

    fn initialize(&self, _dof: &Dof, state: &mut DVec3, accel: DVec3) {
        *state = accel;
    }

    fn predict(&self, dof: &mut Dof, state: &mut DVec3, dt: f64) {
        dof.v += *state * dt;
        dof.q += dof.v * dt;
    }

    fn correct(&self, _dof: &mut Dof, state: &mut DVec3, accel: DVec3, _dt: f64) {
        *state = accel;
    }
}

const SIDE: f64 = 0.01;
const G: f64 = 9.81;
/// Height of the square's bottom face above the floor at the start (m).
const DROP: f64 = 0.005;

/// The square above the floor, integrated by `integrator` with step `dt`.
fn scene<I: Integrator>(
    integrator: I,
    dt: f64,
) -> Result<Simulation<Composite<FengOwen, Frictionless>, NoCohesion, I>, DemError> {
    let square = ConvexPolygon::rectangle(SIDE, SIDE)?;
    let start = Pose::from_position(DVec2::new(0.0, 0.5 * SIDE + DROP));
    Simulation::builder(Composite::new(FengOwen::new(1e12, 0.0)?, Frictionless))
        .particle(Particle::new(square, start, 1000.0))
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .gravity(DVec2::new(0.0, -G))
        .integrator(integrator)
        .dt(dt)
        .build()
}

/// The upward speed right after the first bounce, as a fraction of the impact speed
/// √(2·g·DROP).
fn rebound<I: Integrator>(integrator: I, dt: f64) -> Result<f64, DemError> {
    let mut sim = scene(integrator, dt)?;
    let mut touched = false;
    sim.run((0.1 / dt) as u64, &mut |s: &Simulation<_, _, _>| {
        touched |= s.contact_count() > 0;
        if touched && s.contact_count() == 0 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    })?;
    Ok(sim.velocity(0).y / (2.0 * G * DROP).sqrt())
}

fn main() {
    common::cli::main_with(
        "custom_integrator",
        common::cli::no_options("usage: custom_integrator"),
        |_: &()| report(),
    );
}

fn report() -> Result<(), DemError> {
    println!("a square dropped 5 mm on an undamped floor (eq. 7): rebound speed / impact speed");
    println!(
        "{:>9} {:>18} {:>16}",
        "Δt (s)", "symplectic Euler", "velocity Verlet"
    );
    for dt in [4e-6, 2e-6, 1e-6] {
        println!(
            "{dt:>9.0e} {:>18.6} {:>16.6}",
            rebound(SymplecticEuler, dt)?,
            rebound(VelocityVerlet, dt)?
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_flight_follows_the_methods_own_closed_form() {
        // v_n = −n·g·Δt and y_n = y₀ − g·Δt²·n(n+1)/2: exact for symplectic Euler under a
        // constant force, so the simulation must reproduce it to round-off.
        let dt = 1e-5;
        let mut sim = scene(SymplecticEuler, dt).unwrap();
        let y0 = sim.position(0).y;
        let n = 2000u64;
        sim.run(n, &mut ()).unwrap();
        let nf = n as f64;
        assert!((sim.velocity(0).y + nf * G * dt).abs() < 1e-12);
        assert!((sim.position(0).y - (y0 - G * dt * dt * nf * (nf + 1.0) / 2.0)).abs() < 1e-12);
        assert_eq!(sim.contact_count(), 0, "still in flight");
    }

    #[test]
    fn free_flight_loses_energy_at_first_order() {
        // From the closed form: E_n − E₀ = −½·g²·Δt²·n per unit mass, so at a fixed time T
        // the energy error −½·g²·Δt·T halves with the step.
        let t = 0.02;
        let error = |dt: f64| {
            let mut sim = scene(SymplecticEuler, dt).unwrap();
            let e0 = 0.5 * sim.velocity(0).length_squared() + G * sim.position(0).y;
            sim.run((t / dt).round() as u64, &mut ()).unwrap();
            0.5 * sim.velocity(0).length_squared() + G * sim.position(0).y - e0
        };
        for dt in [1e-5, 5e-6] {
            let expected = -0.5 * G * G * dt * t;
            assert!(
                (error(dt) - expected).abs() < 1e-9 * expected.abs().max(1.0),
                "{dt}"
            );
        }
    }

    #[test]
    fn the_undamped_bounce_gives_the_energy_back() {
        // The contact (ωΔt ≈ 0.03 at Δt = 1e-6 s) returns the impact speed up to the
        // method's error, which shrinks with the step; nothing grows.
        for dt in [2e-6, 1e-6] {
            let e = rebound(SymplecticEuler, dt).unwrap();
            assert!((e - 1.0).abs() < 5e-4 * (dt / 1e-6), "Δt = {dt}: {e}");
        }
    }
}
