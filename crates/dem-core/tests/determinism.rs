//! The force sums are deterministic: a run gives the same bits on 1 and on 2 threads, and
//! with the force pass forced to run serially.

mod common;

use common::*;
use dem_core::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// 400 random polygons on a tight grid with random velocities, in a box under gravity:
/// every particle has candidates at once, enough pairs that rayon splits the work.
fn scene(parallel: bool) -> Simulation<Composite<FengOwen, CoulombSpring>> {
    let law = Composite::new(
        FengOwen::new(2e11, 1e3).unwrap(),
        CoulombSpring::new(1e6, 0.4).unwrap(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let pitch = 0.009;
    let particles: Vec<Particle> = (0..400)
        .map(|k| {
            let c = DVec2::new((k % 20) as f64 - 9.5, (k / 20) as f64 - 9.5) * pitch;
            let v = DVec2::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
            // Random polygons of mean radius 4 mm (bounding radius up to 5.2 mm).
            Particle::new(
                random_polygon(&mut rng, 0.004),
                Pose::new(c, rng.random_range(0.0..6.3)),
                2500.0,
            )
            .with_velocity(v, rng.random_range(-10.0..10.0))
        })
        .collect();
    let mut b = Simulation::builder(law)
        .particles(particles)
        .gravity(DVec2::new(0.0, -9.81))
        .parallel(parallel)
        .dt(1e-6);
    for w in box_walls(0.125) {
        b = b.wall(w);
    }
    b.build().unwrap()
}

fn fingerprint(sim: &impl SimulationView) -> Vec<u64> {
    let mut bits = Vec::new();
    for i in 0..sim.particle_count() {
        let (p, v, f) = (sim.position(i), sim.velocity(i), sim.force(i));
        for x in [
            p.x,
            p.y,
            sim.angle(i),
            v.x,
            v.y,
            sim.angular_velocity(i),
            f.x,
            f.y,
            f.z,
        ] {
            bits.push(x.to_bits());
        }
    }
    let e = sim.energy();
    for x in [
        e.kinetic,
        e.elastic,
        e.damping_dissipation,
        e.friction_dissipation,
    ] {
        bits.push(x.to_bits());
    }
    bits
}

fn run_on(threads: usize, parallel: bool) -> (Vec<u64>, usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = scene(parallel);
        let mut contacts = 0;
        sim.run(3000, &mut |s: &Simulation<_, _, _>| {
            contacts += s.contact_count()
        })
        .unwrap();
        assert!(
            sim.candidate_pair_count() > 512,
            "too few pairs to split the work"
        );
        (fingerprint(&sim), contacts)
    })
}

#[test]
fn same_bits_on_one_and_two_threads() {
    let (one, contacts) = run_on(1, true);
    let (two, _) = run_on(2, true);
    let (serial, _) = run_on(2, false);
    assert!(contacts > 1000, "the scene must have contacts: {contacts}");
    assert!(one == two, "1 and 2 threads differ");
    assert!(one == serial, "parallel and serial differ");
}

#[test]
fn a_cloned_simulation_branches_with_the_same_bits() {
    // Run, clone mid-run, and continue both: the branch carries every history (contacts,
    // overlap warm starts, integrator state, clock, ledger), so both end in the same bits
    // as a run that was never cloned.
    let mut straight = scene(true);
    straight.run(2000, &mut ()).unwrap();
    let mut original = scene(true);
    original.run(1000, &mut ()).unwrap();
    let mut branch = original.clone();
    original.run(1000, &mut ()).unwrap();
    branch.run(1000, &mut ()).unwrap();
    assert_eq!(branch.step_count(), 2000);
    assert!(
        fingerprint(&branch) == fingerprint(&straight),
        "the branch drifted"
    );
    assert!(fingerprint(&original) == fingerprint(&straight));
    // And a branch changed on its own does not touch the original.
    branch
        .set_wall_motion(0, WallMotion::Velocity(DVec2::new(0.1, 0.0)))
        .unwrap();
    branch.run(100, &mut ()).unwrap();
    assert!(fingerprint(&branch) != fingerprint(&original));
    assert_eq!(original.wall_velocity(0), DVec2::ZERO);
}
