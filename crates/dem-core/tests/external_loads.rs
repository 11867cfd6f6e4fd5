//! External forces and torques against closed forms: a free particle under a constant
//! force (x = F t²/2m, work F·x), a torque spin-up (ω = T t/Θ), a ramp–hold–unload
//! programme (the velocity is the programme's integral), prescribed components left alone;
//! the energy ledger balanced throughout (the run guard, on in every test, checks it every
//! step as well); bad inputs named; a checkpoint keeps the loads.

use dem_core::prelude::*;
use dem_core::{Checkpoint, SimulationBuilder};

/// The free particle: a 1 cm square at 1000 kg/m³, m = 0.1 kg, Θ = m·(a² + a²)/12.
const SIDE: f64 = 0.01;
const DENSITY: f64 = 1000.0;
const MASS: f64 = DENSITY * SIDE * SIDE;
const INERTIA: f64 = MASS * SIDE * SIDE / 6.0;

type Law = Composite<FengOwen, Frictionless>;

fn one_square(motion: Motion) -> SimulationBuilder<Law> {
    let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    let square = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    Simulation::builder(law)
        .particle(Particle::new(square, Pose::default(), DENSITY).with_motion(motion))
        // The particle travels several sizes: the guard's energy check stays, its domain
        // (the box around the scene at the start) would stop it.
        .guard(RunGuard::default().with_domain(Domain::Unbounded).unwrap())
}

/// A constant force gives a constant acceleration, which velocity Verlet and Gear both
/// integrate exactly: only round-off separates the run from x = F t²/2m, a few ulps per
/// step over 1000 steps (relative 1e-12 leaves a factor of ten).
#[test]
fn a_constant_force_moves_a_free_particle_by_f_t2_over_2m() {
    let force = DVec2::new(0.3, -0.4);
    let (dt, steps) = (1e-4, 1000);
    let t = dt * steps as f64;
    let x = force * t * t / (2.0 * MASS);
    let builder = || one_square(Motion::Free).load(ExternalLoad::new(vec![0], force, 0.0));
    let mut gear = builder().dt(dt).build().unwrap();
    gear.run(steps, &mut ()).unwrap();
    check_constant_force(&gear, force, t, x);
    let mut verlet = builder().integrator(VelocityVerlet).dt(dt).build().unwrap();
    verlet.run(steps, &mut ()).unwrap();
    check_constant_force(&verlet, force, t, x);
}

fn check_constant_force<I: Integrator>(
    sim: &Simulation<Law, NoCohesion, I>,
    force: DVec2,
    t: f64,
    x: DVec2,
) {
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(sim.position(0).x, x.x) < 1e-12,
        "{} vs {}",
        sim.position(0),
        x
    );
    assert!(
        rel(sim.position(0).y, x.y) < 1e-12,
        "{} vs {}",
        sim.position(0),
        x
    );
    let v = force * t / MASS;
    assert!((sim.velocity(0) - v).length() < 1e-12 * v.length());
    let e = sim.energy();
    let work = force.dot(x);
    assert!(rel(e.load_work, work) < 1e-12, "{} vs {work}", e.load_work);
    assert!(rel(e.kinetic, work) < 1e-12);
    assert!(e.balance().abs() < 1e-12 * work, "{e:?}");
    assert_eq!(e.external_work(), e.load_work);
}

/// A constant torque on a free square: ω = T t/Θ and φ = T t²/2Θ, exact as above; the work
/// T·φ is the rotational kinetic energy.
#[test]
fn a_torque_spins_a_free_particle_up_as_t_t_over_theta() {
    let torque = 2e-4;
    let (dt, steps) = (1e-4, 1000);
    let t = dt * steps as f64;
    let mut sim = one_square(Motion::Free)
        .load(ExternalLoad::new(vec![0], DVec2::ZERO, torque))
        .integrator(VelocityVerlet)
        .dt(dt)
        .build()
        .unwrap();
    sim.run(steps, &mut ()).unwrap();
    let omega = torque * t / INERTIA;
    let phi = torque * t * t / (2.0 * INERTIA);
    assert!((sim.angular_velocity(0) - omega).abs() < 1e-12 * omega);
    assert!((sim.angle(0) - phi).abs() < 1e-12 * phi);
    assert_eq!(sim.velocity(0), DVec2::ZERO);
    let e = sim.energy();
    assert!((e.load_work - torque * phi).abs() < 1e-12 * torque * phi);
    assert!(e.balance().abs() < 1e-12 * e.load_work, "{e:?}");
}

/// Ramp up over 50 ms, hold for 50 ms, unload over 50 ms, then nothing for 50 ms. With
/// g(t) = ∫f and G(t) = ∫g (worked out piecewise below), v = (F/m)·g and x = (F/m)·G.
/// Velocity Verlet's velocity is the trapezoid rule of the acceleration, exact for a
/// piecewise-linear force whose kinks fall on steps; its position misses ȧΔt³/6 per step,
/// (F/m)·Δt²/6 times the change of f so far, at most (F/m)·Δt²/6 (1 % more allowed for
/// round-off). The booked work misses
/// ¼·Δt·ΔF·Δv per step against the kinetic energy, summing to Δt²F²/8m times the change of
/// f² so far, at most Δt²F²/8m (3.1e-9 J of 7.8e-4 J at the end of the ramp).
#[test]
fn a_ramp_programme_gives_the_integral_of_the_programme() {
    let force = DVec2::new(0.5, 0.0);
    let programme = Programme::table(&[(0.0, 0.0), (0.05, 1.0), (0.1, 1.0), (0.15, 0.0)]).unwrap();
    let dt = 1e-4;
    let mut sim = one_square(Motion::Free)
        .load(ExternalLoad::new(vec![0], force, 0.0).with_programme(programme))
        .integrator(VelocityVerlet)
        .dt(dt)
        .build()
        .unwrap();
    // g and G at the ends of the four pieces (f = t/0.05, 1, 1 − s/0.05, 0).
    let g = [0.025, 0.075, 0.1, 0.1];
    let big_g = [
        0.05f64.powi(3) / 0.3,
        0.05f64.powi(3) / 0.3 + 0.025 * 0.05 + 0.05 * 0.05 / 2.0,
        7.5e-3,
        7.5e-3 + 0.1 * 0.05,
    ];
    let a = force.x / MASS;
    for piece in 0..4 {
        sim.run(500, &mut ()).unwrap();
        let v = a * g[piece];
        let x = a * big_g[piece];
        assert!(
            (sim.velocity(0).x - v).abs() < 1e-12 * v,
            "piece {piece}: v = {} vs {v}",
            sim.velocity(0).x
        );
        assert!(
            (sim.position(0).x - x).abs() < 1.01 * a * dt * dt / 6.0,
            "piece {piece}: x = {} vs {x}",
            sim.position(0).x
        );
        let e = sim.energy();
        let bound = dt * dt * force.x * force.x / (8.0 * MASS);
        assert!(e.balance().abs() < 1.01 * bound, "piece {piece}: {e:?}");
    }
    // Held at the last factor (0): no more work.
    let work = sim.energy().load_work;
    sim.run(100, &mut ()).unwrap();
    assert_eq!(sim.energy().load_work, work);
}

/// A particle prescribed in y (at rest) and one fixed: the load moves the first in x only
/// and does nothing to the second; the constraint does no work (the load is not part of the
/// force the driver holds against).
#[test]
fn prescribed_components_receive_no_load() {
    let force = DVec2::new(0.3, 0.4);
    let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    let square = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    let held = Motion::Partial {
        x: None,
        y: Some(0.0),
        rotation: None,
    };
    let mut sim = Simulation::builder(law)
        .particle(Particle::new(square.clone(), Pose::default(), DENSITY).with_motion(held))
        .particle(
            Particle::new(square, Pose::from_position(DVec2::new(0.0, 0.1)), DENSITY)
                .with_motion(Motion::Fixed),
        )
        .load(ExternalLoad::new(vec![0, 1], force, 1e-3))
        .guard(RunGuard::default().with_domain(Domain::Unbounded).unwrap())
        .integrator(VelocityVerlet)
        .dt(1e-4)
        .build()
        .unwrap();
    sim.run(1000, &mut ()).unwrap();
    let t = 0.1;
    assert!((sim.position(0).x - force.x * t * t / (2.0 * MASS)).abs() < 1e-14);
    assert_eq!(sim.position(0).y, 0.0);
    assert!((sim.angular_velocity(0) - 1e-3 * t / INERTIA).abs() < 1e-10);
    assert_eq!(sim.position(1), DVec2::new(0.0, 0.1));
    assert_eq!(sim.force(1), DVec3::ZERO);
    let e = sim.energy();
    assert_eq!(e.driver_work, 0.0);
    assert!(e.balance().abs() < 1e-12 * e.load_work, "{e:?}");
}

/// A load given to a built simulation acts from the next step; removing it stops it.
#[test]
fn loads_change_between_steps() {
    let mut sim = one_square(Motion::Free)
        .integrator(VelocityVerlet)
        .dt(1e-4)
        .build()
        .unwrap();
    sim.run(10, &mut ()).unwrap();
    assert_eq!(sim.velocity(0), DVec2::ZERO);
    sim.add_load(ExternalLoad::new(vec![0], DVec2::X, 0.0))
        .unwrap();
    sim.run(10, &mut ()).unwrap();
    // Verlet's first half kick still had a = 0: v = (F/m)·(10 − ½)·Δt.
    let v = 9.5e-4 / MASS;
    assert!(
        (sim.velocity(0).x - v).abs() < 1e-14,
        "{}",
        sim.velocity(0).x
    );
    sim.set_loads(Vec::new()).unwrap();
    sim.run(10, &mut ()).unwrap();
    // ... and the last half kick of the load: v = (F/m)·10·Δt from then on.
    let v = 1e-3 / MASS;
    assert!(
        (sim.velocity(0).x - v).abs() < 1e-14,
        "{}",
        sim.velocity(0).x
    );
    // Balanced to the two half steps the trapezoid books against a half kick
    // (¼·Δt·ΔF·Δv each: 2 × 2.5e-9 J of 5e-5 J).
    let e = sim.energy();
    assert!(e.balance().abs() < 1.5e-4 * e.load_work, "{e:?}");
}

#[test]
fn bad_loads_and_programmes_are_named() {
    let build = |load: ExternalLoad| {
        one_square(Motion::Free)
            .load(ExternalLoad::new(vec![0], DVec2::X, 0.0))
            .load(load)
            .dt(1e-4)
            .build()
            .map(drop)
            .unwrap_err()
    };
    let named = |e: DemError| match e {
        DemError::InvalidLoad { index, source } => (index, source.name, source.value),
        other => panic!("not a load error: {other}"),
    };
    let (index, name, value) = named(build(ExternalLoad::new(vec![0, 3], DVec2::X, 0.0)));
    assert_eq!((index, name, value), (1, "particle index", 3.0));
    let (_, name, value) = named(build(ExternalLoad::new(
        vec![0],
        DVec2::new(1.0, f64::INFINITY),
        0.0,
    )));
    assert_eq!((name, value), ("force", f64::INFINITY));
    let (_, name, value) = named(build(ExternalLoad::new(vec![0], DVec2::X, f64::NAN)));
    assert_eq!(name, "torque");
    assert!(value.is_nan());
    let message = build(ExternalLoad::new(vec![7], DVec2::X, 0.0)).to_string();
    assert_eq!(
        message,
        "load 1: `particle index` = 7 is invalid: no such particle"
    );

    let e = Programme::table(&[(0.0, 0.0), (0.2, 1.0), (0.1, 0.0)]).unwrap_err();
    assert_eq!((e.owner, e.name, e.value), ("Programme", "time", 0.1));
    let e = Programme::table(&[(f64::NAN, 0.0)]).unwrap_err();
    assert_eq!(e.name, "time");
    let e = Programme::table(&[(0.0, f64::NEG_INFINITY)]).unwrap_err();
    assert_eq!(e.name, "factor");
    // The serde form goes through the same check.
    let bad = r#"{"points":[[0.0,0.0],[0.0,1.0]]}"#;
    let err = serde_json::from_str::<Programme>(bad).unwrap_err();
    assert!(err.to_string().contains("`time` = 0"), "{err}");
    let good = serde_json::to_string(&Programme::ramp(0.0, 0.5).unwrap()).unwrap();
    assert_eq!(
        serde_json::from_str::<Programme>(&good).unwrap(),
        Programme::ramp(0.0, 0.5).unwrap()
    );
}

/// A checkpoint holds the loads and their programmes: the resumed run gives the same bits;
/// a checkpoint whose load names a missing particle is refused, naming the load.
#[test]
fn a_checkpoint_keeps_the_loads() {
    let make = || {
        one_square(Motion::Free)
            .load(
                ExternalLoad::new(vec![0], DVec2::new(0.1, 0.2), 1e-4)
                    .with_programme(Programme::ramp(0.0, 5e-3).unwrap()),
            )
            .dt(1e-4)
            .build()
            .unwrap()
    };
    let mut straight = make();
    straight.run(100, &mut ()).unwrap();
    let mut first = make();
    first.run(30, &mut ()).unwrap();
    let mut resumed = Simulation::from_checkpoint(first.to_checkpoint()).unwrap();
    assert_eq!(resumed.loads(), first.loads());
    resumed.run(70, &mut ()).unwrap();
    assert_eq!(
        resumed.position(0).to_array(),
        straight.position(0).to_array()
    );
    assert_eq!(resumed.angle(0), straight.angle(0));
    assert_eq!(resumed.energy(), straight.energy());

    let mut json = serde_json::to_value(first.to_checkpoint()).unwrap();
    json["loads"][0]["particles"][0] = 4.into();
    let damaged: Checkpoint<Law, NoCohesion, GearPc5> = serde_json::from_value(json).unwrap();
    let err = Simulation::from_checkpoint(damaged).map(drop).unwrap_err();
    assert!(
        matches!(err, DemError::InvalidLoad { index: 0, source } if source.value == 4.0),
        "{err}"
    );
}
