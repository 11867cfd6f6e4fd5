//! Editing a built simulation: a particle teleported onto another is in contact at the next
//! step (the neighbour list sees the jump), the ledger books the user's doing as driver
//! work, velocities set between steps, and errors that change nothing.

use dem_core::prelude::*;

type Law = Composite<FengOwen, Frictionless>;

const SIDE: f64 = 0.01;
const DENSITY: f64 = 1000.0;
/// Feng–Owen stiffness E_n (N/m⁴); the face contact of two squares has k = E_n·b₀² = 1e6 N/m.
const E_N: f64 = 1e10;

fn square() -> ConvexPolygon {
    ConvexPolygon::rectangle(SIDE, SIDE).unwrap()
}

/// Two squares at rest, 1 m apart (far beyond the skin), undamped and frictionless.
fn far_pair<I: Integrator>(integrator: I) -> Simulation<Law, NoCohesion, I> {
    let at = |x: f64| Pose::from_position(DVec2::new(x, 0.0));
    Simulation::builder(Composite::new(
        FengOwen::new(E_N, 0.0).unwrap(),
        Frictionless,
    ))
    .particle(Particle::new(square(), at(0.0), DENSITY))
    .particle(Particle::new(square(), at(1.0), DENSITY))
    .integrator(integrator)
    .dt(1e-6)
    .build()
    .unwrap()
}

fn teleported_onto_another<I: Integrator>(integrator: I) {
    let mut sim = far_pair(integrator);
    let rebuilds = sim.neighbour_rebuilds();
    let balance = sim.energy().balance();
    // A move of a quarter of the skin needs no rebuild (no pair can have closed in).
    let skin = sim.skin();
    sim.set_pose(1, Pose::from_position(DVec2::new(1.0 - 0.25 * skin, 0.0)))
        .unwrap();
    assert_eq!(sim.neighbour_rebuilds(), rebuilds);
    // Onto particle 0, face to face, overlapping by δ = 0.1 mm: the list rebuilds at once
    // and the contact is there before any step.
    let delta = 1e-4;
    sim.set_pose(1, Pose::from_position(DVec2::new(SIDE - delta, 0.0)))
        .unwrap();
    assert_eq!(sim.neighbour_rebuilds(), rebuilds + 1);
    assert_eq!(sim.contact_count(), 1);
    // W = ½·t·E_n·A₀² with A₀ = b₀·δ (eq. 7's potential); the overlap of the two squares
    // is computed from vertices at 1e-2 m, δ to ~1e-18 m: 1e-9 relative is ample.
    let w = 0.5 * E_N * (SIDE * delta).powi(2);
    let e = *sim.energy();
    assert!((e.elastic - w).abs() < 1e-9 * w, "{e:?} vs {w}");
    // The user put it in: driver work, and the balance is unchanged (to rounding).
    assert!((e.driver_work - e.elastic).abs() < 1e-15 * w);
    assert!((e.balance() - balance).abs() < 1e-15 * w);
    // At the next step both feel the contact, equal and opposite.
    sim.step().unwrap();
    assert_eq!(sim.contact_count(), 1);
    let (v0, v1) = (sim.velocity(0), sim.velocity(1));
    assert!(v0.x < 0.0 && v1.x > 0.0, "{v0} {v1}");
    assert!((v0 + v1).length() < 1e-15 * v1.length());
    // They spring apart (a quarter period, π/2·√(M/2k) = 0.35 ms) with the energy the move
    // put in: each at √(W/M). The integrators' energy error over the contact is of order
    // (ωΔt)² = 2e-5 of it, so 1e-4.
    sim.run(1_000, &mut ()).unwrap();
    assert_eq!(sim.contact_count(), 0);
    let mass = DENSITY * SIDE * SIDE;
    let speed = (w / mass).sqrt();
    assert!(
        (sim.velocity(1).x - speed).abs() < 1e-4 * speed,
        "{}",
        sim.velocity(1)
    );
    assert!((sim.energy().kinetic - w).abs() < 1e-4 * w);
    assert!((sim.energy().balance() - balance).abs() < 1e-4 * w);
}

#[test]
fn a_particle_moved_onto_another_is_in_contact_at_the_next_step() {
    teleported_onto_another(VelocityVerlet);
    teleported_onto_another(GearPc5::default());
}

#[test]
fn moving_a_particle_to_where_it_is_changes_nothing_with_a_conservative_law() {
    // Mid-collision, under velocity Verlet: the forces depend on the positions alone, so
    // evaluating them again (the histories kept) restarts the integrator where it was.
    let mut sim = far_pair(VelocityVerlet);
    sim.set_pose(1, Pose::from_position(DVec2::new(SIDE - 1e-4, 0.0)))
        .unwrap();
    sim.run(100, &mut ()).unwrap();
    let mut touched = sim.clone();
    touched.set_pose(1, touched.pose(1)).unwrap();
    touched.set_pose(0, touched.pose(0)).unwrap();
    for s in [&mut sim, &mut touched] {
        s.run(500, &mut ()).unwrap();
    }
    for i in 0..2 {
        assert_eq!(touched.pose(i), sim.pose(i));
        assert_eq!(touched.velocity(i), sim.velocity(i));
    }
}

#[test]
fn a_velocity_set_between_steps_is_followed_and_booked_as_driver_work() {
    let g = DVec2::new(0.0, -10.0);
    let mut sim = Simulation::builder(Composite::new(
        FengOwen::new(E_N, 0.0).unwrap(),
        Frictionless,
    ))
    .particle(Particle::new(square(), Pose::default(), DENSITY))
    .particle(
        Particle::new(square(), Pose::from_position(DVec2::new(1.0, 0.0)), DENSITY)
            .with_motion(Motion::Fixed),
    )
    .gravity(g)
    .integrator(VelocityVerlet)
    .dt(1e-5)
    .build()
    .unwrap();
    sim.run(100, &mut ()).unwrap();
    let balance = sim.energy().balance();
    let p0 = sim.pose(0);
    let (v, omega) = (DVec2::new(1.0, 2.0), 0.5);
    sim.set_velocity(0, v, omega).unwrap();
    // The fixed particle moves with the velocity given from now on.
    sim.set_velocity(1, DVec2::new(0.0, -0.3), 0.0).unwrap();
    let mass = DENSITY * SIDE * SIDE;
    let inertia = mass * SIDE * SIDE / 6.0;
    let kinetic = 0.5 * (mass * v.length_squared() + inertia * omega * omega);
    // Velocity Verlet is exact under a constant force: the closed forms of a throw, to the
    // rounding of 1000 steps (≤ 1e-12 of metres and m/s).
    sim.run(1_000, &mut ()).unwrap();
    let t = 1_000.0 * 1e-5;
    let expected = p0.position + v * t + 0.5 * g * t * t;
    assert!(
        (sim.position(0) - expected).length() < 1e-12,
        "{}",
        sim.position(0)
    );
    assert!((sim.velocity(0) - (v + g * t)).length() < 1e-12);
    assert!((sim.pose(0).angle - (p0.angle + omega * t)).abs() < 1e-12);
    assert!((sim.position(1) - DVec2::new(1.0, -0.3 * t)).length() < 1e-12);
    // The kinetic energy the change gave (the free particle's; the fixed one's is not the
    // ledger's) is the drivers' work, and the balance held.
    let e = sim.energy();
    let before = 0.5 * mass * (100.0 * 1e-5 * g).length_squared();
    assert!((e.driver_work - (kinetic - before)).abs() < 1e-12 * kinetic);
    assert!((e.balance() - balance).abs() < 1e-12 * kinetic);
}

#[test]
fn a_refused_edit_changes_nothing() {
    let mut sim = far_pair(VelocityVerlet);
    sim.run(10, &mut ()).unwrap();
    let state = |sim: &Simulation<Law, NoCohesion, VelocityVerlet>| {
        serde_json::to_string(&sim.to_checkpoint()).unwrap()
    };
    let before = state(&sim);
    let errors = [
        sim.set_pose(2, Pose::default()).unwrap_err(),
        sim.set_pose(0, Pose::new(DVec2::ZERO, f64::NAN))
            .unwrap_err(),
        sim.set_pose(0, Pose::from_position(DVec2::new(f64::INFINITY, 0.0)))
            .unwrap_err(),
        sim.set_velocity(5, DVec2::ZERO, 0.0).unwrap_err(),
        sim.set_velocity(1, DVec2::ZERO, f64::NAN).unwrap_err(),
        sim.remove_particles(&[0, 9]).unwrap_err(),
    ];
    let names: Vec<String> = errors
        .iter()
        .map(|e| match e {
            DemError::Invalid(v) => format!("{} = {}", v.name, v.value),
            other => panic!("{other}"),
        })
        .collect();
    assert_eq!(
        names,
        [
            "pose: particle index = 2",
            "pose angle = NaN",
            "pose position = inf",
            "velocity: particle index = 5",
            "angular velocity = NaN",
            "remove: particle index = 9",
        ]
    );
    assert_eq!(state(&sim), before);
}
