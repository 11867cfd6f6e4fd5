//! A cohesion model of one's own, written outside the library and run in a scene: a spring
//! between the centres of two glued particles that snaps at a critical strain.
//!
//! ```text
//! cargo run --release --example custom_cohesion
//! ```
//!
//! A [`CohesionModel`] makes a bond once from the rest geometry of its pair
//! ([`BondGeometry`]: centres, angles, shared edge, thickness) and returns each step the
//! bond's forces, torques, stored energy, dissipated power and status
//! ([`BondResponse`]). Its per-bond data is its associated `Bond` type (here the rest
//! length): the simulation keeps it in a contiguous array beside the bonded pairs. A bond
//! that reports [`BondStatus::Broken`] is removed; the energy it still held is booked as
//! dissipated, and the pair interacts by contact from then on.
//!
//! The scene: two squares glued face to face, one held, the other pulled away at constant
//! speed. The bond snaps when the extension reaches ε_c·L, at the force k·ε_c·L, and the
//! work of the pull is the energy the snap releases; the example prints these against the
//! closed forms, and its tests check them.

mod common;

use dem_core::cohesion::{
    BondGeometry, BondKinematics, BondResponse, BondStatus, BondStiffness, CohesionError,
};
use dem_core::geom::InvalidValue;
use dem_core::prelude::*;

/// A central spring of stiffness `stiffness` (N/m in SI) that breaks when stretched by
/// more than `critical_strain` of its rest length. It carries no torque and no shear: a
/// pair joined by it can still turn about each other.
#[derive(Clone, Copy, Debug)]
struct SnapSpring {
    stiffness: f64,
    critical_strain: f64,
}

impl SnapSpring {
    fn new(stiffness: f64, critical_strain: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            stiffness: InvalidValue::positive("SnapSpring", "stiffness", stiffness)?,
            critical_strain: InvalidValue::positive(
                "SnapSpring",
                "critical_strain",
                critical_strain,
            )?,
        })
    }
}

impl CohesionModel for SnapSpring {
    /// The rest length between the centres.
    type Bond = f64;

    fn bond(&self, g: &BondGeometry) -> Result<f64, CohesionError> {
        let rest = (g.centres[1] - g.centres[0]).length();
        Ok(InvalidValue::positive("SnapSpring", "rest length", rest)?)
    }

    fn bond_force(&self, rest: &mut f64, k: &BondKinematics) -> BondResponse {
        let d = k.position[1] - k.position[0];
        let stretch = d.length() - *rest;
        let energy = 0.5 * self.stiffness * stretch * stretch;
        if stretch > self.critical_strain * *rest {
            // Snapped: no force from now on; the energy it held is released.
            return BondResponse {
                energy,
                status: BondStatus::Broken,
                ..Default::default()
            };
        }
        BondResponse {
            force_on_j: -self.stiffness * stretch * d.normalize_or_zero(),
            energy,
            ..Default::default()
        }
    }

    /// The exact Hessian of ½k(|d| − L)², instead of the default's finite differences.
    fn tangent_stiffness(&self, rest: &f64, k: &BondKinematics) -> BondStiffness {
        let d = k.position[1] - k.position[0];
        let l = d.length();
        let n = d / l;
        // ∂F_j/∂x_j = −k[(1 − L/l) I + (L/l) n nᵀ]
        let a = self.stiffness * (1.0 - *rest / l);
        let b = self.stiffness * *rest / l;
        let kxx = [
            [a + b * n.x * n.x, b * n.x * n.y],
            [b * n.x * n.y, a + b * n.y * n.y],
        ];
        let mut out = [[0.0; 6]; 6];
        for (r, c, sign) in [(0, 0, 1.0), (0, 3, -1.0), (3, 0, -1.0), (3, 3, 1.0)] {
            for p in 0..2 {
                for q in 0..2 {
                    out[r + p][c + q] = sign * kxx[p][q];
                }
            }
        }
        out
    }
}

/// Side of the squares (m), the spring, the pull speed (m/s) and the time step (s).
const SIDE: f64 = 0.01;
const STIFFNESS: f64 = 1e6;
const CRITICAL_STRAIN: f64 = 0.01;
const SPEED: f64 = 0.01;
const DT: f64 = 1e-6;

/// What the pull gave.
struct Pull {
    /// Time of the step at which the bond broke.
    broke_at: f64,
    /// The largest bond force seen.
    peak: f64,
    ledger: EnergyLedger,
}

/// Pulls the right square away from the held left one until the bond snaps.
fn pull() -> Result<Pull, DemError> {
    let square = ConvexPolygon::rectangle(SIDE, SIDE)?;
    let (left, right) = (DVec2::ZERO, DVec2::new(SIDE + 1e-9, 0.0));
    let model = SnapSpring::new(STIFFNESS, CRITICAL_STRAIN)?;
    let geometry = BondGeometry {
        centres: [left, right],
        edge: [
            DVec2::new(0.5 * SIDE, -0.5 * SIDE),
            DVec2::new(0.5 * SIDE, 0.5 * SIDE),
        ],
        thickness: 1.0,
        ..Default::default()
    };
    let bonds = vec![([0, 1], model.bond(&geometry)?)];
    let pulled = Motion::Prescribed {
        velocity: DVec2::new(SPEED, 0.0),
        angular_velocity: 0.0,
    };
    let mut sim = Simulation::builder(Composite::new(FengOwen::new(1e10, 0.0)?, Frictionless))
        .particle(
            Particle::new(square.clone(), Pose::from_position(left), 2500.0)
                .with_motion(Motion::Fixed),
        )
        .particle(Particle::new(square, Pose::from_position(right), 2500.0).with_motion(pulled))
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(DT)
        .build()?;
    let (mut broke_at, mut peak) = (f64::NAN, 0.0f64);
    sim.run(20_000, &mut |s: &Simulation<_, _, _>| {
        for b in s.bonds() {
            peak = peak.max(b.force.length());
        }
        if s.bond_events()
            .iter()
            .any(|e| e.status == BondStatus::Broken)
        {
            broke_at = s.time();
            return Flow::Stop;
        }
        Flow::Continue
    })?;
    Ok(Pull {
        broke_at,
        peak,
        ledger: *sim.energy(),
    })
}

fn main() {
    common::cli::main_with(
        "custom_cohesion",
        common::cli::no_options("usage: custom_cohesion"),
        |_: &()| report(),
    );
}

fn report() -> Result<(), DemError> {
    let p = pull()?;
    let stretch = CRITICAL_STRAIN * (SIDE + 1e-9);
    println!("two squares glued by a snapping spring, pulled apart at {SPEED} m/s");
    println!(
        "snapped at t = {:.6} s (ε_c·L/v = {:.6} s)",
        p.broke_at,
        stretch / SPEED
    );
    println!(
        "peak force {:.3} N (k·ε_c·L = {:.3} N)",
        p.peak,
        STIFFNESS * stretch
    );
    println!(
        "work of the pull {:.4e} J, released by the snap {:.4e} J (½k(ε_c·L)² = {:.4e} J)",
        p.ledger.driver_work,
        p.ledger.bond_dissipation,
        0.5 * STIFFNESS * stretch * stretch
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_core::cohesion::central_difference_stiffness;

    #[test]
    fn the_bond_snaps_at_the_critical_strain() {
        let p = pull().unwrap();
        let stretch = CRITICAL_STRAIN * (SIDE + 1e-9);
        // The extension grows by v·Δt = 1e-8 m a step: the snap comes within one step of
        // ε_c·L/v, and the peak force within k·v·Δt = 0.01 N of k·ε_c·L = 100 N.
        assert!(
            (p.broke_at - stretch / SPEED).abs() <= 1.01 * DT,
            "{}",
            p.broke_at
        );
        assert!(
            (p.peak - STIFFNESS * stretch).abs() <= STIFFNESS * SPEED * DT * 1.01,
            "{}",
            p.peak
        );
    }

    #[test]
    fn the_work_of_the_pull_is_released_by_the_snap() {
        let p = pull().unwrap();
        let stretch = CRITICAL_STRAIN * (SIDE + 1e-9);
        let stored = 0.5 * STIFFNESS * stretch * stretch;
        // The driver work is integrated with the rectangle rule: O(v·Δt/(ε_c·L)) = 1e-4.
        assert!((p.ledger.bond_dissipation - stored).abs() < 1e-3 * stored);
        assert!((p.ledger.driver_work - stored).abs() < 1e-3 * stored);
        assert!(p.ledger.balance().abs() < 1e-3 * stored, "{:?}", p.ledger);
    }

    #[test]
    fn the_exact_tangent_matches_central_differences() {
        let model = SnapSpring::new(STIFFNESS, CRITICAL_STRAIN).unwrap();
        let k = BondKinematics {
            position: [DVec2::new(0.1, 0.2), DVec2::new(0.108, 0.206)],
            ..Default::default()
        };
        let rest = 0.00995;
        let exact = model.tangent_stiffness(&rest, &k);
        let numeric = central_difference_stiffness(&model, &rest, &k, [1e-9, 1e-6]);
        for (a, b) in exact.iter().flatten().zip(numeric.iter().flatten()) {
            assert!((a - b).abs() < 1e-4 * STIFFNESS, "{a} vs {b}");
        }
    }
}
