//! Per-contact output (normal and tangential parts) and contact events, against closed
//! forms: a head-on collision of two squares on a linear spring, and a frictional pile.

use dem_core::contact::ContactPair;
use dem_core::geom::overlap;
use dem_core::prelude::*;
use dem_core::{ContactChange, ContactEvent};

/// Side of the squares (m), density (kg/m³), time step (s), approach speed of each (m/s).
const H: f64 = 0.01;
const RHO: f64 = 1000.0;
const DT: f64 = 1e-6;
const V: f64 = 0.5;

#[test]
fn a_collision_starts_and_ends_one_contact_at_the_steps_the_overlap_begins_and_ends() {
    // Face to face, Feng–Owen without damping is a linear spring: f = E·A₀·b₀ = E·H²·δ.
    // Two masses m closing at 2V give δ(t) = (2V/ω)·sin(ω(t − t₀)), ω² = 2k/m, for a
    // contact of π/ω. E is chosen so that π/ω = 200 steps.
    let m = RHO * H * H;
    let omega = std::f64::consts::PI / (200.0 * DT);
    let e = 0.5 * m * omega * omega / (H * H);
    let law = Composite::new(FengOwen::new(e, 0.0).unwrap(), Frictionless);
    // The gap closes after 10.5 steps: the force pass of step 11 is the first to see an
    // overlap (velocity Verlet evaluates forces at the positions of the step's end, which
    // before contact are x₀ ± V·k·Δt), and the contact lasts until 10.5 + 200 steps, so
    // step 211 is the first without. Half a step of margin on both sides; Verlet's phase
    // error is (ωΔt)²/24 of the period, 0.002 steps here.
    let gap = 2.0 * V * DT * 10.5;
    let x0 = 0.5 * (H + gap);
    let sq = ConvexPolygon::rectangle(H, H).unwrap();
    let mut sim = Simulation::builder(law)
        .particle(
            Particle::new(sq.clone(), Pose::from_position(DVec2::new(-x0, 0.0)), RHO)
                .with_velocity(DVec2::new(V, 0.0), 0.0),
        )
        .particle(
            Particle::new(sq, Pose::from_position(DVec2::new(x0, 0.0)), RHO)
                .with_velocity(DVec2::new(-V, 0.0), 0.0),
        )
        .integrator(VelocityVerlet)
        .dt(DT)
        .build()
        .unwrap();
    assert!(sim.contact_events().is_empty(), "no contact at the start");
    let mut events: Vec<ContactEvent> = Vec::new();
    // Also check, every step, that the normal part is the law's force E·A₀·b₀ from an
    // overlap computed here from the poses (the positions of Verlet's force pass).
    let mut worst = 0.0f64;
    sim.run(600, &mut |s: &Simulation<_, _, _>| {
        events.extend_from_slice(s.contact_events());
        for c in s.active_contacts() {
            let o = overlap(s.shape(0), &s.pose(0), s.shape(1), &s.pose(1)).unwrap();
            let f_n = e * o.area * o.contact_line_length;
            worst = worst.max((c.normal_force - f_n).abs() / f_n);
            assert!(c.tangential_force.abs() <= 1e-12 * c.normal_force);
        }
    })
    .unwrap();
    let pair = ContactPair::Particles(0, 1);
    let expected = [
        ContactEvent {
            step: 11,
            pair,
            change: ContactChange::Started,
        },
        ContactEvent {
            step: 211,
            pair,
            change: ContactChange::Ended,
        },
    ];
    assert_eq!(events, expected);
    // The overlap computed here and the one of the force pass differ by round-off in the
    // vertices (≈ 1e-16·H) over depths of at least V·Δt/2 = 2.5e-7 m: 1e-8 relative.
    assert!(worst < 1e-8, "normal part off the law's force by {worst:e}");
    // They separated: momentum is back to zero, the squares move apart.
    assert!(sim.velocity(0).x < 0.0 && sim.velocity(1).x > 0.0);
}

#[test]
fn contact_forces_sum_to_each_particles_total_minus_gravity() {
    // A small frictional pile of hexagons and squares on a floor, run until contacts have
    // formed and slid: every free particle's total force is gravity plus the contacts'.
    let law = Composite::new(
        FengOwen::new(1e9, 0.0).unwrap(),
        CoulombSpring::new(1e6, 0.4).unwrap(),
    );
    let hex = ConvexPolygon::regular(6, 0.006).unwrap();
    let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    let g = DVec2::new(0.0, -9.81);
    let particles = (0..12).map(|k| {
        let (row, col) = (k / 4, k % 4);
        let x = 0.0115 * col as f64 + 0.004 * (row % 2) as f64;
        let y = 0.0062 + 0.0118 * row as f64;
        let shape = if k % 3 == 0 { sq.clone() } else { hex.clone() };
        Particle::new(shape, Pose::new(DVec2::new(x, y), 0.1 * k as f64), 2500.0)
    });
    let mut sim = Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Wall::half_plane(DVec2::new(-0.007, 0.0), DVec2::X).unwrap())
        .wall(Wall::half_plane(DVec2::new(0.05, 0.0), -DVec2::X).unwrap())
        .gravity(g)
        .integrator(VelocityVerlet)
        .dt(2e-6)
        .build()
        .unwrap();
    sim.run(20_000, &mut ()).unwrap();
    let contacts: Vec<_> = sim.active_contacts().collect();
    assert_eq!(contacts, sim.contacts());
    let walls = contacts
        .iter()
        .filter(|c| matches!(c.pair, ContactPair::Wall { .. }))
        .count();
    assert!(walls >= 4 && contacts.len() >= walls + 8, "{contacts:?}");
    let n = sim.particle_count();
    let mut sums = vec![DVec2::ZERO; n];
    let mut largest = 0.0f64;
    let mut sliding_or_stuck = 0;
    for c in &contacts {
        // Normal and tangential parts rebuild the force; Coulomb bounds the tangential.
        let rebuilt = c.normal_force * c.normal + c.tangential_force * c.normal.perp();
        assert!((rebuilt - c.force).length() <= 1e-12 * c.force.length());
        assert!(c.normal_force >= 0.0);
        assert!(c.tangential_force.abs() <= 0.4 * c.normal_force * (1.0 + 1e-12));
        sliding_or_stuck += usize::from(c.tangential_force != 0.0);
        largest = largest.max(c.force.length());
        match c.pair {
            ContactPair::Particles(i, j) => {
                sums[i as usize] -= c.force;
                sums[j as usize] += c.force;
            }
            ContactPair::Wall { particle, .. } => sums[particle as usize] -= c.force,
        }
    }
    assert!(sliding_or_stuck > 0, "friction acts somewhere");
    for (i, sum) in sums.iter().enumerate() {
        let total = sim.force(i).truncate() - sim.mass(i) * g;
        // The same terms summed in another order (the simulation starts from M·g): a few
        // ulp of the largest force per term.
        assert!(
            (total - *sum).length() <= 1e-12 * largest,
            "particle {i}: total − Mg = {total}, contacts {sum}"
        );
    }
}
