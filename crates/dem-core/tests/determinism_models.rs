//! The same bits on 1, 2 and 3 threads (more threads than this machine's cores, too) for
//! every cohesion model with bonds breaking, with the background plate on, and with and
//! without observers. Each pool is built explicitly, so `RAYON_NUM_THREADS` does not
//! matter; the serial path (`parallel(false)`) is compared too.

mod common;

use dem_core::cohesion::{
    BrittleBeam, BrittleBeamParameters, DamageBeam, DamageBeamParameters, InterfaceParameters,
    SofteningInterface,
};
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use dem_core::{BackgroundPlate, PlatePressure, bonds_from_adjacency};

/// Every bit of the state a run ends in: poses, velocities, forces, the ledger.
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
        e.bond_dissipation,
        e.gravity_work,
        e.driver_work,
    ] {
        bits.push(x.to_bits());
    }
    bits
}

/// Runs `make()` for `steps` steps on a pool of `threads` and returns its fingerprint and
/// what `extra` reads at the end.
fn run_on<S: SimulationView, T>(
    threads: usize,
    make: &(dyn Fn() -> S + Sync),
    advance: &(dyn Fn(&mut S) + Sync),
    extra: &(dyn Fn(&S) -> T + Sync),
) -> (Vec<u64>, T)
where
    T: Send,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = make();
        advance(&mut sim);
        (fingerprint(&sim), extra(&sim))
    })
}

/// A Voronoi lattice of about 400 cells of 1 cm, every shared edge bonded by `model`,
/// shaken hard enough that bonds are damaged and break (random velocities up to `speed`/2
/// per component: a beam lattice of 1 cm cells needs some 60 m/s to reach a strain of 3 %).
fn shaken_lattice<M: CohesionModel + Clone>(
    model: M,
    speed: f64,
    parallel: bool,
) -> Simulation<Composite<FengOwen, CoulombSpring>, M, VelocityVerlet> {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.2, 0.2)).unwrap();
    let specimen = RandomLattice::new(0.01, 1.0, 11)
        .unwrap()
        .build(&outline)
        .unwrap();
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    assert!(bonds.len() > 512, "{} bonds: too few to split", bonds.len());
    let particles = common::shaken_cells(&specimen, 2400.0, 9, speed, speed / 5e-3);
    let law = Composite::new(
        FengOwen::new(1e12, 1e4).unwrap(),
        CoulombSpring::new(1e8, 0.3).unwrap(),
    );
    Simulation::builder(law)
        .particles(particles)
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .parallel(parallel)
        // Shaken this hard, cells overlap deeper than the run guard allows: it is off.
        .unguarded()
        .unchecked_dt()
        .dt(5e-8)
        .build()
        .unwrap()
}

/// Checks one cohesion model: the same bits on 1, 2, 3 threads and serially, and bonds
/// were damaged or broke (so the events and the relisting after a break are exercised).
fn check_model<M: CohesionModel + Clone + Sync>(model: M, speed: f64) {
    let events = std::sync::atomic::AtomicUsize::new(0);
    let advance = |s: &mut Simulation<_, M, VelocityVerlet>| {
        s.run(3000, &mut |s: &Simulation<_, M, VelocityVerlet>| {
            events.fetch_add(s.bond_events().len(), std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
    };
    let broken = |s: &Simulation<_, M, VelocityVerlet>| s.broken_bond_count();
    let parallel = || shaken_lattice(model.clone(), speed, true);
    let (one, _) = run_on(1, &parallel, &advance, &broken);
    assert!(
        events.load(std::sync::atomic::Ordering::Relaxed) > 0,
        "no bond was damaged: the test shows nothing"
    );
    for threads in [2, 3] {
        assert!(
            run_on(threads, &parallel, &advance, &broken).0 == one,
            "{threads} threads differ"
        );
    }
    let serial = || shaken_lattice(model.clone(), speed, false);
    assert!(
        run_on(2, &serial, &advance, &broken).0 == one,
        "serial differs"
    );
}

#[test]
fn brittle_beams_breaking_give_the_same_bits_on_any_thread_count() {
    check_model(BrittleBeam::new(BrittleBeamParameters::l_shape()), 200.0);
}

#[test]
fn damage_beams_damaged_give_the_same_bits_on_any_thread_count() {
    check_model(DamageBeam::new(DamageBeamParameters::glued_nuts()), 200.0);
}

#[test]
fn softening_interfaces_softening_give_the_same_bits_on_any_thread_count() {
    check_model(
        SofteningInterface::new(InterfaceParameters::concrete_matrix()),
        0.5,
    );
}

/// 400 random polygons sliding and spinning on the background plate, colliding.
fn on_plate(parallel: bool) -> Simulation<Composite<FengOwen, CoulombSpring>> {
    let law = Composite::new(
        FengOwen::new(2e11, 1e3).unwrap(),
        CoulombSpring::new(1e6, 0.4).unwrap(),
    );
    let plate = BackgroundPlate {
        friction: PlateFriction::new(8.4e8, 0.26).unwrap(),
        pressure: PlatePressure::Weight { gravity: 9.81 },
    };
    let mut b = Simulation::builder(law)
        .particles(common::gas(21, 400, 0.003, 0.12, 1.0, 20.0))
        .background_plate(plate)
        .parallel(parallel)
        .dt(1e-6);
    for w in common::box_walls(0.125) {
        b = b.wall(w);
    }
    b.build().unwrap()
}

#[test]
fn the_background_plate_gives_the_same_bits_on_any_thread_count() {
    let advance = |s: &mut Simulation<_>| s.run(3000, &mut ()).map(|_| ()).unwrap();
    let friction = |s: &Simulation<_>| s.energy().friction_dissipation;
    let parallel = || on_plate(true);
    let (one, dissipated) = run_on(1, &parallel, &advance, &friction);
    assert!(dissipated > 0.0, "the plate must act");
    for threads in [2, 3] {
        assert!(
            run_on(threads, &parallel, &advance, &friction).0 == one,
            "{threads} threads differ"
        );
    }
    let serial = || on_plate(false);
    assert!(
        run_on(1, &serial, &advance, &friction).0 == one,
        "serial differs"
    );
}

#[test]
fn observers_do_not_change_the_run() {
    // The same scene run bare, with an observer every step, one every 7 steps that stops
    // nothing, and a tuple of both: observers only read.
    let bare = |s: &mut Simulation<_>| s.run(2000, &mut ()).map(|_| ()).unwrap();
    let every = |s: &mut Simulation<_>| {
        let mut seen = 0.0;
        s.run(2000, &mut |s: &Simulation<_, _, _>| {
            seen += s.energy().kinetic
        })
        .unwrap();
        assert!(seen > 0.0);
    };
    let sparse_and_tuple = |s: &mut Simulation<_>| {
        let mut count = 0u32;
        let mut rows = Vec::new();
        let mut both = (
            Every::new(7, |_: &Simulation<_, _, _>| count += 1),
            |s: &Simulation<_, _, _>| rows.push(s.contact_count()),
        );
        s.run(2000, &mut both).unwrap();
        assert_eq!((count, rows.len()), (285, 2000));
    };
    let none = |_: &Simulation<_>| ();
    let make = || on_plate(true);
    let (reference, ()) = run_on(2, &make, &bare, &none);
    assert!(run_on(2, &make, &every, &none).0 == reference);
    assert!(run_on(2, &make, &sparse_and_tuple, &none).0 == reference);
}
