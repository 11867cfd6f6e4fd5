//! The simulation's handling of bonds, with a simple test model (a breakable spring
//! between the centres): energy of an undamped bonded lattice, breakage and its events,
//! contact between bonded particles, the energy a broken bond releases.

mod common;

use dem_core::bonds_from_adjacency;
use dem_core::cohesion::{BondGeometry, BondKinematics, BondResponse, BondStatus, CohesionError};
use dem_core::mesh::hexagon_packing;
use dem_core::prelude::*;

/// A linear spring between the centres that breaks beyond a stretch; optionally it hides
/// the contact of its pair while it holds.
#[derive(Clone, Copy)]
struct Spring {
    k: f64,
    breaks_at: f64,
    contact: bool,
}

impl CohesionModel for Spring {
    type Bond = f64;

    fn bond(&self, g: &BondGeometry) -> Result<f64, CohesionError> {
        Ok((g.centres[1] - g.centres[0]).length())
    }

    fn bond_force(&self, rest: &mut f64, k: &BondKinematics) -> BondResponse {
        let d = k.position[1] - k.position[0];
        let stretch = d.length() - *rest;
        BondResponse {
            force_on_j: -self.k * stretch * d.normalize(),
            torque: [0.0; 2],
            energy: 0.5 * self.k * stretch * stretch,
            dissipation_power: 0.0,
            status: if stretch > self.breaks_at {
                BondStatus::Broken
            } else {
                BondStatus::Intact
            },
        }
    }

    fn contact_while_bonded(&self) -> bool {
        self.contact
    }
}

fn law() -> Composite<FengOwen, Frictionless> {
    Composite::new(FengOwen::new(1e12, 0.0).unwrap(), Frictionless)
}

#[test]
fn undamped_bonded_lattice_conserves_energy() {
    // 4 × 5 touching hexagons bonded across every shared face, shaken by random initial
    // velocities; contacts (eq. 7, no damping) and bonds are both conservative.
    let specimen = hexagon_packing(4, 5, 0.013, 0.0).unwrap();
    let model = Spring {
        k: 2e6,
        breaks_at: f64::INFINITY,
        contact: true,
    };
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    assert!(bonds.len() > 30);
    let particles = common::shaken_cells(&specimen, 7850.0, 1, 0.05, 5.0);
    let mut sim = Simulation::builder(law())
        .particles(particles)
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
    let e0 = sim.energy().kinetic + sim.energy().elastic;
    let mut worst = 0.0f64;
    let mut touching = 0;
    sim.run(20_000, &mut |s: &Simulation<_, Spring, VelocityVerlet>| {
        let e = s.energy();
        worst = worst.max((e.kinetic + e.elastic - e0).abs() / e0);
        touching += s.contact_count();
    })
    .unwrap();
    assert_eq!(sim.broken_bond_count(), 0);
    assert!(touching > 0, "the faces must also come into contact");
    // Verlet: O((ωΔt)²) oscillation; ω ≈ √(k/M) ≈ 5e3 1/s gives ~1e-5.
    assert!(worst < 1e-4, "energy error {worst:e}");
}

#[test]
fn a_bond_breaks_reports_and_releases_its_energy() {
    // Two squares, bonded, pulled apart by the right one moving away at 1 m/s.
    let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    let model = Spring {
        k: 1e6,
        breaks_at: 1e-4,
        contact: true,
    };
    let bond = model
        .bond(&BondGeometry {
            centres: [DVec2::ZERO, DVec2::new(0.01, 0.0)],
            ..Default::default()
        })
        .unwrap();
    let mut sim = Simulation::builder(law())
        .particle(Particle::new(sq.clone(), Pose::default(), 2500.0).with_motion(Motion::Fixed))
        .particle(
            Particle::new(sq, Pose::from_position(DVec2::new(0.01, 0.0)), 2500.0).with_motion(
                Motion::Prescribed {
                    velocity: DVec2::X,
                    angular_velocity: 0.0,
                },
            ),
        )
        .cohesion(model, vec![([0, 1], bond)])
        .dt(1e-6)
        .build()
        .unwrap();
    let mut events = Vec::new();
    let mut last_force = 0.0;
    sim.run(300, &mut |s: &Simulation<_, Spring>| {
        events.extend_from_slice(s.bond_events());
        if let Some(b) = s.bonds().first() {
            last_force = b.force.length();
        }
    })
    .unwrap();
    // 1e-4 m of stretch at 1 m/s: it breaks at step 101.
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0].pair, [0, 1]);
    assert_eq!(events[0].status, BondStatus::Broken);
    assert_eq!(events[0].step, 101);
    assert_eq!(sim.bond_count(), 0);
    assert_eq!(sim.broken_bond_count(), 1);
    assert!((last_force - 1e6 * 1e-4).abs() < 1e6 * 1e-6);
    // The energy it held when it broke is booked as released.
    let released = 0.5 * 1e6 * (101e-6f64).powi(2);
    assert!(
        (sim.energy().bond_dissipation - released).abs() < 1e-9,
        "{}",
        sim.energy().bond_dissipation
    );
}

#[test]
fn contact_is_off_while_bonded_when_the_model_says_so() {
    // Two squares pressed 10 µm into each other and bonded at that position.
    let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    let x = 0.01 - 1e-5;
    let make = |contact: bool, breaks_at: f64| {
        let model = Spring {
            k: 1e3,
            breaks_at,
            contact,
        };
        let bond = model
            .bond(&BondGeometry {
                centres: [DVec2::ZERO, DVec2::new(x, 0.0)],
                ..Default::default()
            })
            .unwrap();
        Simulation::builder(law())
            .particle(Particle::new(sq.clone(), Pose::default(), 2500.0).with_motion(Motion::Fixed))
            .particle(
                Particle::new(sq.clone(), Pose::from_position(DVec2::new(x, 0.0)), 2500.0)
                    .with_motion(Motion::Fixed),
            )
            .cohesion(model, vec![([0, 1], bond)])
            // The fixed squares overlap: when the bond breaks, the contact starts with the
            // elastic energy of that overlap, which the run guard rightly sees as energy
            // without a source.
            .unguarded()
            .dt(1e-6)
            .build()
            .unwrap()
    };
    // Overlay model: the contact acts as well.
    let mut sim = make(true, f64::INFINITY);
    sim.step().unwrap();
    assert_eq!(sim.contact_count(), 1);
    // Carrying model: no contact while the bond holds.
    let mut sim = make(false, f64::INFINITY);
    sim.step().unwrap();
    assert_eq!(sim.contact_count(), 0);
    // A bond that breaks at once (any stretch ≥ 0 breaks it: threshold −1): contact from
    // the next step on.
    let mut sim = make(false, -1.0);
    sim.step().unwrap();
    assert_eq!(sim.bond_count(), 0);
    sim.step().unwrap();
    assert_eq!(sim.contact_count(), 1);
}

#[test]
fn bad_bonds_are_refused() {
    let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    let model = Spring {
        k: 1.0,
        breaks_at: 1.0,
        contact: true,
    };
    for (pairs, reason) in [
        (vec![[0u32, 5]], "no such particle"),
        (vec![[1, 0]], "a bond is given as [i, j] with i < j"),
        (vec![[0, 1], [0, 1]], "the pair is bonded twice"),
    ] {
        let r = Simulation::builder(law())
            .particle(Particle::new(sq.clone(), Pose::default(), 2500.0))
            .particle(Particle::new(
                sq.clone(),
                Pose::from_position(DVec2::X),
                2500.0,
            ))
            .cohesion(model, pairs.into_iter().map(|p| (p, 0.01)).collect())
            .dt(1e-6)
            .build();
        match r {
            Err(DemError::InvalidBond { reason: r, .. }) => assert_eq!(r, reason),
            other => panic!("expected {reason}, got {:?}", other.map(|_| ())),
        }
    }
}
