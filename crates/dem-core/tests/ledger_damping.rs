//! The energy ledger books the contact dashpots' work as the integrator takes it out of the
//! kinetic energy, to second order in Δt.
//!
//! A square rests on the floor under gravity, Feng–Owen (eq. 7) with strong damping, and
//! is struck downwards: a damped oscillation about the resting overlap that never lets go
//! of the floor (the contact force stays positive), so the motion is smooth and the only
//! error of the balance `kinetic + elastic + dissipated − work of gravity` is the
//! quadrature of the dashpot's work. Booking the law's power `−f_v·v*` at the velocity
//! `v*` the force pass saw (a fraction of a step behind the motion) errs by about
//! `γ_n·Δt/4` of the kinetic energy, first order; booking `−f_v·v_n` at the end-of-step
//! velocity with the trapezoid rule leaves a second-order error: halving Δt divides it by
//! about four.

use dem_core::integrate::GearPc5Damped;
use dem_core::prelude::*;

const SIDE: f64 = 0.01;
const DENSITY: f64 = 2500.0;
/// Damping rate γ_n (1/s): critical damping of this contact is about 2ω ≈ 1.2e5 1/s, so
/// the oscillation is underdamped and lasts a few periods.
const GAMMA: f64 = 3e4;
/// Downward speed of the strike (m/s): small enough that the contact never opens.
const STRIKE: f64 = 0.005;
/// E_n of eq. 7 (N/m⁴): k = t·E_n·b² = 1e9 N/m for the face, ω = √(k/m) = 6.3e4 rad/s.
const E_N: f64 = 1e13;
/// Gravity (m/s²), strong so that the resting overlap (2.5 µm) is far larger than the
/// oscillation (V/ω = 0.08 µm).
const G: f64 = 9.81e3;

fn builder() -> dem_core::SimulationBuilder<Composite<FengOwen, Frictionless>> {
    // At rest the contact carries the weight: t·E_n·b²·δ = m·g (k = t·E_n·b², eq. 7).
    let (mass, k) = (DENSITY * SIDE * SIDE, E_N * SIDE * SIDE);
    let rest = mass * G / k;
    let square = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    Simulation::builder(Composite::new(
        FengOwen::new(E_N, GAMMA).unwrap(),
        Frictionless,
    ))
    .particle(
        Particle::new(
            square,
            Pose::from_position(DVec2::new(0.0, 0.5 * SIDE - rest)),
            DENSITY,
        )
        .with_velocity(DVec2::new(0.0, -STRIKE), 0.0),
    )
    .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
    .gravity(DVec2::new(0.0, -G))
}

/// Strikes the square and returns the ledger's balance residual after `duration` seconds,
/// over the kinetic energy of the strike.
fn residual<I: Integrator + Clone>(integrator: I, dt: f64, duration: f64) -> f64 {
    let mut sim = builder().integrator(integrator).dt(dt).build().unwrap();
    let e0 = *sim.energy();
    let steps = (duration / dt).round() as u64;
    for _ in 0..steps {
        sim.step().unwrap();
        assert_eq!(sim.contact_count(), 1, "the square stays on the floor");
    }
    (sim.energy().balance() - e0.balance()) / e0.kinetic
}

#[test]
fn dashpot_work_is_booked_to_second_order() {
    for (name, estimate) in [
        ("Verlet", builder().stable_dt().unwrap().dt),
        (
            "GearPc5Damped",
            builder().integrator(GearPc5Damped).stable_dt().unwrap().dt,
        ),
    ] {
        let dt = 0.3 * estimate;
        let duration = 400.0 * dt;
        let (coarse, fine) = if name == "Verlet" {
            (
                residual(VelocityVerlet, dt, duration),
                residual(VelocityVerlet, 0.5 * dt, duration),
            )
        } else {
            (
                residual(GearPc5Damped, dt, duration),
                residual(GearPc5Damped, 0.5 * dt, duration),
            )
        };
        let gamma_dt = GAMMA * dt;
        println!("{name}: γΔt = {gamma_dt:.3}: residual {coarse:+.3e}, at Δt/2 {fine:+.3e}");
        // Second order: the residual is (γΔt)² times a constant of order one (measured
        // 0.25 for Verlet, 0.9 for GearPc5Damped; the lagged booking gave −1.9e-2 and
        // −7.5e-2 here, 11 and 7 times these bounds), and halving Δt divides it by about
        // four (the lagged booking: by 1.9 and 1.7).
        assert!(
            coarse.abs() <= gamma_dt * gamma_dt,
            "{name}: {coarse:e} at γΔt = {gamma_dt}"
        );
        assert!(
            fine.abs() * 3.0 <= coarse.abs(),
            "{name}: {coarse:e} then {fine:e}"
        );
    }
}
