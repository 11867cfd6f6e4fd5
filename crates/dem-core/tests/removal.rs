//! Particles that leave: removed at the step their centre leaves the guard's domain (when
//! the guard is told to), or by `remove_particles`; what the record says, what the ledger
//! books, the bonds they break, the run of the others, checkpoints; the default still
//! stops the run.

use dem_core::cohesion::{BondGeometry, BondKinematics, BondResponse, BondStatus, CohesionError};
use dem_core::contact::ContactPair;
use dem_core::prelude::*;
use dem_core::{DemError, Leaving, TripReason};

type Law = Composite<FengOwen, Frictionless>;
type Sim<B = NoCohesion> = Simulation<Law, B, VelocityVerlet>;

const SIDE: f64 = 0.01;
const DENSITY: f64 = 1000.0;
const DT: f64 = 1e-5;
const G: f64 = 10.0;
/// The thrown square's start height and speed (m, m/s).
const Y0: f64 = 0.05;
const V0: f64 = 3.0;
/// The top of the domain (m).
const TOP: f64 = 0.2;

fn square() -> ConvexPolygon {
    ConvexPolygon::rectangle(SIDE, SIDE).unwrap()
}

fn law() -> Law {
    Composite::new(FengOwen::new(1e10, 2e3).unwrap(), Frictionless)
}

/// Four squares on the floor of an open box (10 cm wide), with (`thrown`) a fifth, first,
/// thrown straight up from the middle, 5 cm above the floor, at 3 m/s: it clears the box
/// and leaves the domain (the box grown to y = 0.2 m) without touching anything.
fn box_scene(thrown: bool, leaving: Leaving) -> Sim {
    let mut particles = Vec::new();
    if thrown {
        particles.push(
            Particle::new(square(), Pose::from_position(DVec2::new(0.0, Y0)), DENSITY)
                .with_velocity(DVec2::new(0.0, V0), 0.0),
        );
    }
    for x in [-0.03, -0.015, 0.015, 0.03] {
        let pose = Pose::from_position(DVec2::new(x, 0.5 * SIDE));
        particles.push(Particle::new(square(), pose, DENSITY));
    }
    let guard = RunGuard::default()
        .with_domain(Domain::Box {
            min: DVec2::new(-0.1, -0.1),
            max: DVec2::new(0.1, TOP),
        })
        .unwrap()
        .with_leaving(leaving);
    Simulation::builder(law())
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Wall::half_plane(DVec2::new(-0.05, 0.0), DVec2::X).unwrap())
        .wall(Wall::half_plane(DVec2::new(0.05, 0.0), -DVec2::X).unwrap())
        .gravity(DVec2::new(0.0, -G))
        .guard(guard)
        .integrator(VelocityVerlet)
        .dt(DT)
        .build()
        .unwrap()
}

/// The first step after which the thrown square's centre is above the domain, with its
/// height and speed then. Velocity Verlet is exact under a constant force, so these are
/// the closed forms y = y₀ + v₀t − ½gt², v = v₀ − gt at t = kΔt.
fn leaving_step() -> (u64, f64, f64) {
    let at = |k: u64| {
        let t = k as f64 * DT;
        (Y0 + V0 * t - 0.5 * G * t * t, V0 - G * t)
    };
    let k = (1..).find(|&k| at(k).0 > TOP).unwrap();
    let (y, v) = at(k);
    (k, y, v)
}

fn bits(sim: &Sim, skip: usize) -> Vec<u64> {
    sim.dofs()[skip..]
        .iter()
        .flat_map(|d| d.q.to_array().into_iter().chain(d.v.to_array()))
        .map(f64::to_bits)
        .collect()
}

#[test]
fn a_particle_thrown_out_of_a_box_is_removed_at_the_step_its_centre_leaves() {
    let (k, y, v) = leaving_step();
    // t* = (v₀ − √(v₀² − 2g(0.2 − y₀)))/g = 55.05 ms.
    assert_eq!(k, 5506);
    let mut sim = box_scene(true, Leaving::Remove);
    let mass = DENSITY * SIDE * SIDE;
    sim.run(k - 1, &mut ()).unwrap();
    assert!(sim.removed().is_empty());
    let kinetic_pack = sim.energy().kinetic - 0.5 * mass * sim.velocity(0).length_squared();
    sim.step().unwrap();
    let &[r] = sim.removed() else {
        panic!("{:?}", sim.removed())
    };
    assert_eq!((r.step, r.particle), (k, 0));
    // Rounding of the sums over 5506 steps: the velocity takes 11 012 half kicks, each
    // rounded by at most half an ulp of 3 m/s (2.2e-16), ≤ 2.4e-12 m/s; the position and
    // the time 5506 additions rounded by at most 1.4e-17 each.
    assert!((r.time - k as f64 * DT).abs() < 1e-12);
    assert!(r.position.x.abs() < 1e-12 && (r.position.y - y).abs() < 1e-12);
    assert!(
        r.velocity.x == 0.0 && (r.velocity.y - v).abs() < 3e-12,
        "{r:?} vs {v}"
    );
    assert_eq!(r.angular_velocity, 0.0);
    // Left where it was, fixed and at rest, in no contact.
    assert!(sim.is_removed(0));
    assert_eq!(sim.pose(0).position, r.position);
    assert_eq!(sim.velocity(0), DVec2::ZERO);
    // The ledger booked its kinetic energy ½Mv² as removed, and no longer counts it; the
    // pack's kinetic energy (of order 1e-9 J at most) is unchanged by the removal.
    let e = *sim.energy();
    // ½Mv² from the closed-form v, which the simulated one meets to 3e-12 m/s (above):
    // M·v·δv = 0.1 · 2.45 · 3e-12 J.
    let removed = 0.5 * mass * v * v;
    assert!((e.removed - removed).abs() < 1e-12, "{e:?} vs {removed}");
    assert!(
        (e.kinetic - kinetic_pack).abs() < 1e-12 * removed,
        "{e:?} vs {kinetic_pack}"
    );
    sim.run(2_000, &mut ()).unwrap();
    assert_eq!(sim.removed().len(), 1);
    assert_eq!(sim.pose(0).position, r.position);
    let involves_0 = |c: &dem_core::ContactInfo| match c.pair {
        ContactPair::Particles(i, j) => i == 0 || j == 0,
        ContactPair::Wall { particle, .. } => particle == 0,
    };
    assert!(!sim.contacts().iter().any(involves_0));
}

#[test]
fn the_ledger_balances_across_the_removal_and_the_others_run_as_without_it() {
    let (k, ..) = leaving_step();
    let mut removed = box_scene(true, Leaving::Remove);
    // The same scene where the square flies on (no domain), and the scene without it.
    let mut flying = box_scene(true, Leaving::Stop);
    flying.set_guard(Some(
        RunGuard::default().with_domain(Domain::Unbounded).unwrap(),
    ));
    let mut without = box_scene(false, Leaving::Remove);
    let start = removed.energy().balance();
    for steps in [k - 1, 1, 1, 3_000] {
        removed.run(steps, &mut ()).unwrap();
        flying.run(steps, &mut ()).unwrap();
        without.run(steps, &mut ()).unwrap();
        // Its kinetic energy moved to `removed`: the balance is that of the run in which
        // it flies on. Under gravity alone velocity Verlet keeps ½Mv² − Mg·Δx exactly but
        // for rounding: its velocity takes two rounded half kicks a step (≤ 2.2e-16 m/s
        // each), so after 8 507 steps δv ≤ 3.8e-12 m/s and M·v·δv ≤ 1.2e-12 J.
        let (a, b) = (removed.energy().balance(), flying.energy().balance());
        assert!(
            (a - b).abs() < 2e-12,
            "step {}: {a} vs {b}",
            removed.step_count()
        );
        // And the balance is what it was at the start, within the pack's integration
        // error (the pack settles with damping; the energy its settling moves is of order
        // Σ ½kδ² with δ = Mg/k, 2e-6 J, and the thrown square's rounding as above).
        assert!((a - start).abs() < 1e-8, "{a} vs {start}");
        // The pack never touched the thrown square: its run is the same, bit for bit, as
        // in the scene that never had it, before the removal and after it (the thrown
        // square is particle 0, so every other index moved by one).
        assert_eq!(bits(&removed, 1), bits(&without, 0));
        assert_eq!(removed.contact_count(), without.contact_count());
    }
    assert_eq!(removed.removed()[0].step, k);
    assert_eq!(flying.removed().len(), 0);
}

#[test]
fn by_default_a_particle_that_leaves_stops_the_run() {
    let (k, y, _) = leaving_step();
    let mut sim = box_scene(true, Leaving::Stop);
    let err = sim.run(10_000, &mut ()).unwrap_err();
    let DemError::Guard(trip) = err else {
        panic!("{err}")
    };
    assert_eq!(trip.step, k);
    let TripReason::LeftDomain { particle, position } = trip.reason else {
        panic!("{trip}")
    };
    assert_eq!(particle, 0);
    assert!((position.y - y).abs() < 1e-12);
    assert!(sim.removed().is_empty() && !sim.is_removed(0));
}

/// A linear spring between the centres, which never breaks by itself.
#[derive(Clone, Copy, Debug)]
struct Spring(f64);

impl CohesionModel for Spring {
    type Bond = f64;
    fn bond(&self, g: &BondGeometry) -> Result<f64, CohesionError> {
        Ok((g.centres[1] - g.centres[0]).length())
    }
    fn bond_force(&self, rest: &mut f64, k: &BondKinematics) -> BondResponse {
        let d = k.position[1] - k.position[0];
        let stretch = d.length() - *rest;
        BondResponse {
            force_on_j: -self.0 * stretch * d.normalize(),
            torque: [0.0; 2],
            energy: 0.5 * self.0 * stretch * stretch,
            dissipation_power: 0.0,
            status: BondStatus::Intact,
        }
    }
}

/// Three squares in a row: 0 and 1 bonded by a spring (rest length 12 mm, stretched by
/// their motion), 1 and 2 pressed 0.2 mm into each other; no gravity, no damping.
fn bonded_row() -> Sim<Spring> {
    let at = |x: f64| Pose::from_position(DVec2::new(x, 0.0));
    Simulation::builder(Composite::new(
        FengOwen::new(1e10, 0.0).unwrap(),
        Frictionless,
    ))
    .particle(
        Particle::new(square(), at(-0.012), DENSITY).with_velocity(DVec2::new(-0.2, 0.0), 0.0),
    )
    .particle(Particle::new(square(), at(0.0), DENSITY).with_velocity(DVec2::new(0.1, 0.05), 3.0))
    .particle(Particle::new(square(), at(0.0098), DENSITY))
    .cohesion(Spring(1e4), vec![([0, 1], 0.012)])
    .guard(RunGuard::default().with_overlap_limit(1.0).unwrap())
    .integrator(VelocityVerlet)
    .dt(1e-6)
    .build()
    .unwrap()
}

#[test]
fn removing_a_bonded_particle_in_contact_breaks_its_bond_and_keeps_the_balance() {
    let mut sim = bonded_row();
    sim.run(200, &mut ()).unwrap();
    let before = *sim.energy();
    let bond = sim.bonds()[0];
    assert!(bond.energy > 0.0 && sim.contact_count() == 1);
    let mass = DENSITY * SIDE * SIDE;
    let inertia = mass * SIDE * SIDE / 6.0;
    let (v, w) = (sim.velocity(1), sim.angular_velocity(1));
    let own_kinetic = 0.5 * (mass * v.length_squared() + inertia * w * w);
    sim.remove_particles(&[1, 1]).unwrap();
    let after = *sim.energy();
    // The balance holds across the removal (to rounding of terms of order 1e-4 J).
    let scale = before.kinetic + before.elastic;
    assert!((after.balance() - before.balance()).abs() < 1e-15 * scale.max(1e-3));
    // Its kinetic energy left the ledger's kinetic term, its bond's energy went to the
    // broken bonds', and its contact's energy (all the elastic energy that is left) with it.
    assert!((before.kinetic - after.kinetic - own_kinetic).abs() < 1e-12 * own_kinetic);
    assert!((after.bond_dissipation - before.bond_dissipation - bond.energy).abs() < 1e-18);
    assert_eq!(after.elastic, 0.0);
    let contact_energy = before.elastic - bond.energy;
    assert!(contact_energy > 0.0);
    assert!((after.removed - own_kinetic - contact_energy).abs() < 1e-12 * after.removed);
    // The bond broke as a bond fails: an event, the broken count.
    assert_eq!((sim.bond_count(), sim.broken_bond_count()), (0, 1));
    assert_eq!(
        sim.bond_events().last().map(|e| (e.pair, e.status, e.step)),
        Some(([0, 1], BondStatus::Broken, 200))
    );
    assert_eq!(sim.contact_count(), 0);
    // The others fly on free: particle 2 keeps the velocity it has, 0 too.
    let (v0, v2) = (sim.velocity(0), sim.velocity(2));
    sim.run(500, &mut ()).unwrap();
    assert_eq!((sim.velocity(0), sim.velocity(2)), (v0, v2));
    assert_eq!(sim.velocity(1), DVec2::ZERO);
    assert_eq!(sim.energy().balance(), after.balance());
    // Errors name the particle, and change nothing.
    let err = sim.remove_particles(&[2, 1]).unwrap_err();
    assert!(err.to_string().contains("was removed"), "{err}");
    assert!(!sim.is_removed(2));
    assert!(sim.set_pose(1, Pose::default()).is_err());
    assert!(sim.set_velocity(1, DVec2::X, 0.0).is_err());
    assert!(sim.set_motion(&[1], Motion::Free).is_err());
}

#[test]
fn a_removed_particle_is_not_touched_by_one_that_passes_through_its_place() {
    let at = |x: f64| Pose::from_position(DVec2::new(x, 0.0));
    let mut sim: Sim = Simulation::builder(law())
        .particle(Particle::new(square(), at(0.0), DENSITY).with_velocity(DVec2::X, 0.0))
        .particle(Particle::new(square(), at(0.05), DENSITY))
        .integrator(VelocityVerlet)
        .dt(DT)
        .build()
        .unwrap();
    sim.remove_particles(&[1]).unwrap();
    // Particle 0 moves at 1 m/s right through where 1 is, and meets nothing.
    let mut touched = 0;
    sim.run(7_000, &mut |s: &Sim| touched += s.contact_count())
        .unwrap();
    assert!(sim.position(0).x > 0.05 + SIDE, "{}", sim.position(0));
    assert_eq!((touched, sim.velocity(0)), (0, DVec2::X));
    assert_eq!(sim.position(1), DVec2::new(0.05, 0.0));
}

#[test]
fn a_checkpoint_taken_after_a_removal_resumes_bit_for_bit() {
    let (k, ..) = leaving_step();
    for extra in [0, 7] {
        let mut sim = box_scene(true, Leaving::Remove);
        sim.run(k + extra, &mut ()).unwrap();
        assert_eq!(sim.removed().len(), 1);
        let mut resumed = Simulation::from_checkpoint(sim.to_checkpoint()).unwrap();
        assert_eq!(resumed.removed(), sim.removed());
        for s in [&mut sim, &mut resumed] {
            s.run(1_500, &mut ()).unwrap();
        }
        assert_eq!(bits(&resumed, 0), bits(&sim, 0));
        assert_eq!(resumed.energy(), sim.energy());
        assert_eq!(resumed.neighbour_rebuilds(), sim.neighbour_rebuilds());
        assert_eq!(
            serde_json::to_string(&resumed.to_checkpoint()).unwrap(),
            serde_json::to_string(&sim.to_checkpoint()).unwrap()
        );
    }
    // A user's removal between steps, in a bonded scene.
    let mut sim = bonded_row();
    sim.run(100, &mut ()).unwrap();
    sim.remove_particles(&[0]).unwrap();
    let mut resumed = Simulation::from_checkpoint(sim.to_checkpoint()).unwrap();
    for s in [&mut sim, &mut resumed] {
        s.run(300, &mut ()).unwrap();
    }
    assert_eq!(resumed.energy(), sim.energy());
    assert_eq!(resumed.pose(1), sim.pose(1));
}

#[test]
fn the_step_estimate_skips_removed_particles() {
    // A light hexagon (a tenth of the density) changes the estimate of two squares on a
    // floor: its own damped modes and the mass ratio its contacts bring. Removed, the
    // estimate is that of the scene without it (it is last, so no index moves).
    let small = ConvexPolygon::regular(6, 0.002).unwrap();
    let at = |x: f64| Pose::from_position(DVec2::new(x, 0.5 * SIDE));
    let particles = vec![
        Particle::new(square(), at(0.0), DENSITY),
        Particle::new(square(), at(0.02), 3.0 * DENSITY),
        Particle::new(small, at(0.05), 0.1 * DENSITY),
    ];
    let build = |particles: &[Particle]| -> Sim {
        Simulation::builder(law())
            .particles(particles.iter().cloned())
            .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
            .integrator(VelocityVerlet)
            .dt(1e-7)
            .build()
            .unwrap()
    };
    let mut all = build(&particles);
    let without = build(&particles[..2]);
    assert_ne!(all.stable_dt(), without.stable_dt());
    all.remove_particles(&[2]).unwrap();
    assert_eq!(all.stable_dt(), without.stable_dt());
}
