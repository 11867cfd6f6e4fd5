//! A run stopped at step k, saved, loaded and resumed gives the same bits at step n as a
//! run that never stopped: for each contact law, each cohesion model, both integrators,
//! moving and servo-controlled walls, prescribed particles and the background plate.
//! Besides what a user reads (the fingerprint), the whole saved state at step n is
//! compared byte for byte, and so is a file saved again right after loading.

mod common;

use dem_core::cohesion::{
    BrittleBeam, BrittleBeamParameters, DamageBeam, DamageBeamParameters, InterfaceParameters,
    SofteningInterface,
};
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use dem_core::{Checkpoint, Leaving, bonds_from_adjacency};
use serde::Serialize;
use serde::de::DeserializeOwned;

use common::fingerprint;

/// A fresh file path in the test's scratch directory.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("dem-io-restart");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{name}-{}.ckpt", std::process::id()))
}

/// Runs `make()` to `n` straight, and to `k`, through a file, then on to `n`; asserts the
/// same bits, and returns the straight run for the caller's checks that the scene shows
/// something. When `relist` is set, the neighbour list must also rebuild after the stop
/// (so that the resumed list is shown to rebuild at the same steps).
fn stop_and_resume<C, B, I>(
    name: &str,
    make: impl Fn() -> Simulation<C, B, I>,
    k: u64,
    n: u64,
    relist: bool,
) -> Simulation<C, B, I>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    B::Bond: std::fmt::Debug,
    I: Integrator,
    Checkpoint<C, B, I>: Serialize + DeserializeOwned,
{
    let mut straight = make();
    let start = straight.step_count();
    straight.run(n, &mut ()).unwrap();

    let mut first = make();
    first.run(k, &mut ()).unwrap();
    let path = scratch(name);
    dem_io::save_checkpoint(&path, &first).unwrap();
    let saved = std::fs::read(&path).unwrap();
    let mut resumed: Simulation<C, B, I> = dem_io::load_checkpoint(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(
        fingerprint(&resumed),
        fingerprint(&first),
        "{name}: loading changed the state"
    );
    let again = dem_io::to_bytes(&resumed).unwrap();
    if let Some(at) = again.iter().zip(&saved).position(|(a, b)| a != b) {
        eprintln!(
            "{name}: first difference at byte {at} of {} / {}",
            again.len(),
            saved.len()
        );
    }
    assert!(
        again == saved,
        "{name}: saving a loaded state gives another file"
    );
    let rebuilds_at_stop = first.neighbour_rebuilds();
    drop(first);

    resumed.run(n - k, &mut ()).unwrap();
    assert_eq!(resumed.step_count(), start + n);
    assert!(
        fingerprint(&resumed) == fingerprint(&straight),
        "{name}: the resumed run differs from the straight one"
    );
    assert!(
        dem_io::to_bytes(&resumed).unwrap() == dem_io::to_bytes(&straight).unwrap(),
        "{name}: the resumed run's state differs from the straight one's"
    );
    if relist {
        assert!(
            straight.neighbour_rebuilds() > rebuilds_at_stop,
            "{name}: the list did not rebuild after the stop"
        );
    }
    straight
}

/// 64 random polygons of about 4 mm, nearly touching, flying about a box of 8.8 cm under
/// gravity, with `law` and `integrator`, at a third of the stable step.
fn gas<C: ContactLaw + Clone, I: Integrator>(
    law: C,
    integrator: I,
) -> Simulation<C, NoCohesion, I> {
    let mut b = Simulation::builder(law)
        .particles(common::gas(7, 8, 0.004, 0.0078, 1.0, 100.0))
        .gravity(DVec2::new(0.0, -9.81))
        .integrator(integrator)
        .guard(RunGuard::default().with_overlap_limit(0.5).unwrap());
    for w in common::box_walls(0.034) {
        b = b.wall(w);
    }
    let dt = 0.3 * b.stable_dt().unwrap().dt;
    b.dt(dt).build().unwrap()
}

/// The gas collided and relisted before and after the stop.
fn assert_busy<C: ContactLaw, B: CohesionModel, I: Integrator>(sim: &Simulation<C, B, I>) {
    assert!(
        sim.contact_count() > 0,
        "no contact at the end: the test shows little"
    );
    assert!(sim.neighbour_rebuilds() >= 2, "the list never relisted");
    assert!(
        sim.energy().friction_dissipation > 0.0,
        "no friction history was built"
    );
}

fn feng_owen() -> Composite<FengOwen, CoulombSpring> {
    Composite::new(
        FengOwen::new(1e10, 1e2).unwrap(),
        CoulombSpring::new(1e8, 0.4).unwrap(),
    )
}

fn tillemans_herrmann() -> Composite<TillemansHerrmann, CoulombSpring> {
    Composite::new(
        TillemansHerrmann::new(1e10, 1e2).unwrap(),
        CoulombSpring::new(1e8, 0.4).unwrap(),
    )
}

#[test]
fn feng_owen_with_gear_resumes_bit_for_bit() {
    let sim = stop_and_resume(
        "fo-gear",
        || gas(feng_owen(), GearPc5::default()),
        250,
        600,
        true,
    );
    assert_busy(&sim);
}

#[test]
fn feng_owen_with_verlet_resumes_bit_for_bit() {
    let sim = stop_and_resume(
        "fo-verlet",
        || gas(feng_owen(), VelocityVerlet),
        250,
        600,
        true,
    );
    assert_busy(&sim);
}

#[test]
fn tillemans_herrmann_with_gear_resumes_bit_for_bit() {
    let sim = stop_and_resume(
        "th-gear",
        || gas(tillemans_herrmann(), GearPc5::default()),
        250,
        600,
        true,
    );
    assert_busy(&sim);
}

#[test]
fn tillemans_herrmann_with_verlet_resumes_bit_for_bit() {
    let sim = stop_and_resume(
        "th-verlet",
        || gas(tillemans_herrmann(), VelocityVerlet),
        250,
        600,
        true,
    );
    assert_busy(&sim);
}

/// A Voronoi lattice of about 36 cells of 1 cm, every shared edge bonded by `model`,
/// shaken so that bonds are damaged and break.
fn shaken_lattice<M: CohesionModel + Clone, I: Integrator>(
    model: M,
    integrator: I,
    speed: f64,
) -> Simulation<Composite<FengOwen, CoulombSpring>, M, I> {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.06, 0.06)).unwrap();
    let specimen = RandomLattice::new(0.01, 1.0, 11)
        .unwrap()
        .build(&outline)
        .unwrap();
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    let mut state = 9u64;
    let mut rnd = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let particles: Vec<Particle> = specimen
        .cells()
        .iter()
        .map(|c| {
            Particle::new(c.polygon.clone(), c.pose(), 2400.0)
                .with_velocity(DVec2::new(rnd(), rnd()) * speed, rnd() * speed / 5e-3)
        })
        .collect();
    let law = Composite::new(
        FengOwen::new(1e12, 1e4).unwrap(),
        CoulombSpring::new(1e8, 0.3).unwrap(),
    );
    Simulation::builder(law)
        .particles(particles)
        .cohesion(model, bonds)
        .integrator(integrator)
        // Shaken this hard, cells overlap deeper than the run guard allows.
        .unguarded()
        .unchecked_dt()
        .dt(5e-8)
        .build()
        .unwrap()
}

/// Bonds broke both before the stop and after it.
fn assert_breaking<C: ContactLaw, B: CohesionModel, I: Integrator>(
    name: &str,
    make: impl Fn() -> Simulation<C, B, I>,
    k: u64,
    n: u64,
) {
    let mut sim = make();
    sim.run(k, &mut ()).unwrap();
    let early = sim.broken_bond_count();
    sim.run(n - k, &mut ()).unwrap();
    assert!(early > 0, "{name}: no bond broke before the stop");
    assert!(
        sim.broken_bond_count() > early,
        "{name}: no bond broke after the stop"
    );
    assert!(sim.bond_count() > 0, "{name}: no bond left");
}

#[test]
fn brittle_beams_resume_bit_for_bit() {
    let make = || {
        shaken_lattice(
            BrittleBeam::new(BrittleBeamParameters::l_shape()),
            VelocityVerlet,
            200.0,
        )
    };
    stop_and_resume("brittle", make, 300, 800, false);
    assert_breaking("brittle", make, 300, 800);
}

#[test]
fn damage_beams_resume_bit_for_bit() {
    let make = || {
        shaken_lattice(
            DamageBeam::new(DamageBeamParameters::glued_nuts()),
            GearPc5::default(),
            200.0,
        )
    };
    stop_and_resume("damage", make, 300, 800, false);
    assert_breaking("damage", make, 300, 800);
}

#[test]
fn softening_interfaces_resume_bit_for_bit() {
    let make = || {
        shaken_lattice(
            SofteningInterface::new(InterfaceParameters::concrete_matrix()),
            VelocityVerlet,
            0.5,
        )
    };
    let sim = stop_and_resume("interface", make, 300, 800, false);
    assert!(
        sim.bond_events().len() + sim.broken_bond_count() as usize > 0
            || sim.energy().bond_dissipation > 0.0,
        "interface: no softening"
    );
}

/// Polygons on the background plate in a box whose top platen is a servo at a force,
/// whose right platen moves in, with one particle driven along x: walls, controllers,
/// the plate's springs and a prescribed motion all carry state across the stop.
fn loaded_box() -> Simulation<Composite<FengOwen, CoulombSpring>> {
    let law = feng_owen();
    let plate = BackgroundPlate {
        friction: PlateFriction::new(8.4e8, 0.26).unwrap(),
        pressure: PlatePressure::Weight { gravity: 9.81 },
    };
    let half = 0.0315;
    let servo = Servo {
        target: ServoTarget::Force(500.0),
        gain: 1e-2,
        max_speed: 1.0,
        integral_time: 1e-3,
    };
    let walls = common::box_walls(half);
    let b = Simulation::builder(law)
        .particles(common::gas(3, 8, 0.004, 0.0078, 1.0, 100.0))
        .background_plate(plate)
        .wall(walls[0])
        .wall(walls[1])
        .moving_wall(walls[2], WallMotion::Velocity(DVec2::new(-0.3, 0.0)))
        .moving_wall(walls[3], WallMotion::Servo(servo))
        .motion(
            &[0],
            Motion::Partial {
                x: Some(0.5),
                y: None,
                rotation: None,
            },
        );
    let dt = 0.3 * b.stable_dt().unwrap().dt;
    b.dt(dt).build().unwrap()
}

#[test]
fn walls_servos_plate_and_drivers_resume_bit_for_bit() {
    let k = 300;
    let sim = stop_and_resume("walls", loaded_box, k, 700, true);
    assert!(
        sim.wall_displacement(3).length() > 0.0,
        "the servo never moved"
    );
    assert!(
        sim.wall_force(3).length() > 0.0,
        "nothing pushed on the servo"
    );
    assert!(sim.energy().driver_work != 0.0, "the drivers did no work");
    assert!(
        sim.energy().friction_dissipation > 0.0,
        "the plate did nothing"
    );
}

#[test]
fn a_resumed_run_keeps_its_loading_changes_and_time_step() {
    // Changes made during the run (a new Δt, a released support, a new wall motion, a
    // guard set mid-run) are part of the state.
    let make = || {
        let mut sim = loaded_box();
        sim.run(100, &mut ()).unwrap();
        sim.set_dt(0.8 * sim.dt()).unwrap();
        sim.set_motion(&[0], Motion::Free).unwrap();
        sim.set_motion(&[5], Motion::Fixed).unwrap();
        sim.set_wall_motion(2, WallMotion::Fixed).unwrap();
        sim.set_guard(Some(RunGuard::default().with_overlap_limit(0.5).unwrap()));
        sim
    };
    stop_and_resume("changes", make, 200, 500, true);
}

#[test]
fn removals_and_edits_resume_bit_for_bit() {
    // A particle removed by the user, one moved a little and turned, one given a new
    // velocity, a guard that removes particles that leave: the removals, the live
    // neighbour list and the ledger's removed energy carry across.
    let make = || {
        let mut sim = loaded_box();
        sim.run(100, &mut ()).unwrap();
        sim.remove_particles(&[3]).unwrap();
        let p = sim.pose(7);
        let moved = Pose::new(p.position + DVec2::new(2e-4, 0.0), p.angle + 0.05);
        sim.set_pose(7, moved).unwrap();
        let v = sim.velocity(6);
        sim.set_velocity(6, v + DVec2::new(0.0, 0.3), 1.0).unwrap();
        let guard = RunGuard::default()
            .with_overlap_limit(0.5)
            .unwrap()
            .with_leaving(Leaving::Remove);
        sim.set_guard(Some(guard));
        sim
    };
    let sim = stop_and_resume("removals", make, 100, 400, true);
    let removed: Vec<u32> = sim.removed().iter().map(|r| r.particle).collect();
    assert_eq!(removed, [3]);
    assert!(sim.energy().removed > 0.0);
}

#[test]
fn a_serial_run_resumes_serial_and_gives_the_parallel_bits() {
    let make = || {
        let mut b = Simulation::builder(feng_owen())
            .particles(common::gas(5, 8, 0.004, 0.0078, 1.0, 100.0))
            .parallel(false);
        for w in common::box_walls(0.034) {
            b = b.wall(w);
        }
        let dt = 0.3 * b.stable_dt().unwrap().dt;
        b.dt(dt).build().unwrap()
    };
    stop_and_resume("serial", make, 200, 400, true);
}

#[test]
fn a_checkpoint_costs_a_few_hundred_bytes_per_particle() {
    // A pack of 400 polygons in contact, with friction histories: the file's size per
    // particle (reported with --nocapture), bounded so that a part saved twice shows.
    let mut b =
        Simulation::builder(feng_owen()).particles(common::gas(2, 20, 0.004, 0.0078, 1.0, 100.0));
    for w in common::box_walls(0.0785) {
        b = b.wall(w);
    }
    let dt = 0.3 * b.stable_dt().unwrap().dt;
    let mut sim = b.dt(dt).build().unwrap();
    sim.run(50, &mut ()).unwrap();
    let bytes = dem_io::to_bytes(&sim).unwrap();
    let per_particle = bytes.len() as f64 / sim.particle_count() as f64;
    println!(
        "{} particles, {} candidate pairs, {} contacts: {} bytes, {per_particle:.0} bytes per particle",
        sim.particle_count(),
        sim.candidate_pair_count(),
        sim.contact_count(),
        bytes.len()
    );
    assert!(per_particle < 1500.0, "{per_particle}");
}

#[test]
fn the_damped_gear_integrator_resumes_bit_for_bit() {
    use dem_core::integrate::GearPc5Damped;
    let sim = stop_and_resume(
        "fo-gear-damped",
        || gas(feng_owen(), GearPc5Damped),
        250,
        600,
        true,
    );
    assert_busy(&sim);
}

#[test]
fn loads_and_numerical_damping_resume_bit_for_bit() {
    // The gas pushed by a ramped force and torque on some particles and relaxed by local
    // damping; at step 150 a constant load is added and the damping turned viscous, so
    // both the programmes and the damping's forces of the last step cross the stop.
    let make = || {
        let mut sim = gas(feng_owen(), VelocityVerlet);
        let ramp = Programme::ramp(0.0, 2e-3).unwrap();
        sim.set_loads(vec![
            ExternalLoad::new(vec![0, 5, 9], DVec2::new(0.02, 0.01), 1e-5).with_programme(ramp),
        ])
        .unwrap();
        sim.set_damping(NumericalDamping::local(0.3).unwrap())
            .unwrap();
        sim.run(150, &mut ()).unwrap();
        sim.add_load(ExternalLoad::new(vec![3], DVec2::new(0.0, -0.05), 0.0))
            .unwrap();
        sim.set_damping(NumericalDamping::viscous(20.0).unwrap())
            .unwrap();
        sim
    };
    let sim = stop_and_resume("loads-damping", make, 200, 500, true);
    assert_busy(&sim);
    let e = sim.energy();
    assert!(e.load_work != 0.0, "the loads did no work");
    assert!(e.numerical_damping > 0.0, "the damping took nothing out");
}
