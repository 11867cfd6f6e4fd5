//! The run guard: each reason trips on a scene built to show it, a run far beyond the
//! stable step fails within a bounded number of steps, and healthy runs never trip.

mod common;

use common::{box_walls, gas};
use dem_core::prelude::*;
use dem_core::{GuardTrip, SimulationBuilder, TripReason};

fn law(damping: f64) -> Composite<FengOwen, Frictionless> {
    Composite::new(FengOwen::new(1e10, damping).unwrap(), Frictionless)
}

fn square() -> ConvexPolygon {
    ConvexPolygon::rectangle(0.01, 0.01).unwrap()
}

/// The guard's trip, or a panic naming what happened instead.
fn trip<T: std::fmt::Debug>(r: Result<T, DemError>) -> GuardTrip {
    match r {
        Err(DemError::Guard(t)) => *t,
        other => panic!("expected a guard trip, got {other:?}"),
    }
}

/// Hexagons of circumradius `r` in rows × cols, their faces pressed together by 0.1 %.
fn hexagon_pack(r: f64, rows: usize, cols: usize) -> Vec<Particle> {
    let hex = ConvexPolygon::regular(6, r).unwrap();
    let s = r * 3f64.sqrt() * (1.0 - 1e-3);
    let (a1, a2) = (DVec2::new(0.5 * 3f64.sqrt(), 0.5) * s, DVec2::new(0.0, s));
    (0..rows * cols)
        .map(|k| {
            let (i, j) = ((k / cols) as f64, (k % cols) as f64);
            let centre = j * a1 + (i - (j / 2.0).floor()) * a2;
            Particle::new(hex.clone(), Pose::from_position(centre), 2500.0)
        })
        .collect()
}

/// The pressed pack in a box that just holds it.
fn boxed_pack<I: Integrator>(
    integrator: I,
) -> SimulationBuilder<Composite<FengOwen, Frictionless>, NoCohesion, I> {
    let particles = hexagon_pack(0.005, 8, 8);
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in &particles {
        for v in p.shape.world_vertices(&p.pose) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    Simulation::builder(law(0.0))
        .particles(particles)
        .integrator(integrator)
        .wall(Wall::half_plane(lo, DVec2::X).unwrap())
        .wall(Wall::half_plane(lo, DVec2::Y).unwrap())
        .wall(Wall::half_plane(hi, -DVec2::X).unwrap())
        .wall(Wall::half_plane(hi, -DVec2::Y).unwrap())
}

#[test]
fn ten_times_the_stable_step_fails_within_a_bounded_number_of_steps() {
    fn check<I: Integrator + Clone>(integrator: I) {
        let name = integrator.name();
        let b = boxed_pack(integrator);
        let dt = 10.0 * b.stable_dt().unwrap().dt;
        let mut sim = b.dt(dt).unchecked_dt().build().unwrap();
        let err = sim.run(1000, &mut ()).unwrap_err();
        assert!(matches!(err, DemError::Guard(_)), "{name}: {err}");
        assert!(sim.step_count() < 200, "{} steps", sim.step_count());
    }
    check(VelocityVerlet);
    check(GearPc5::default());
}

#[test]
fn growth_beyond_the_stable_step_is_energy_without_a_source() {
    // Twice the estimate: the fastest mode grows slowly, the state stays finite and no
    // particle moves far in a step; the energy that appears is what gives it away.
    let b = boxed_pack(VelocityVerlet);
    let dt = 2.0 * b.stable_dt().unwrap().dt;
    let mut sim = b.dt(dt).unchecked_dt().build().unwrap();
    let t = trip(sim.run(20_000, &mut ()));
    let TripReason::EnergyWithoutSource {
        residual,
        scale,
        limit,
        fastest,
    } = t.reason
    else {
        panic!("{t}");
    };
    assert!(residual > limit * scale && fastest < sim.particle_count());
    assert_eq!(t.step, sim.step_count());
    // Without the guard the same run goes on, with energies far beyond the start.
    let b = boxed_pack(VelocityVerlet);
    let mut free = b.dt(dt).unchecked_dt().unguarded().build().unwrap();
    let e0 = free.energy().elastic;
    let mut worst = 0.0f64;
    let _ = free.run(t.step + 2000, &mut |s: &Simulation<_, _, _>| {
        worst = worst.max(s.energy().kinetic)
    });
    assert!(worst > e0, "worst {worst:e} vs start {e0:e}");
}

#[test]
fn half_the_stable_step_passes_untouched() {
    // The hardest healthy case measured: a pressed pack without damping, held by walls.
    // Its energy error at half the step is about 30 % of the start in 20 000 steps, half
    // the guard's tolerance.
    let b = boxed_pack(VelocityVerlet);
    let dt = 0.5 * b.stable_dt().unwrap().dt;
    let mut guarded = b.clone().dt(dt).build().unwrap();
    let mut free = b.dt(dt).unguarded().build().unwrap();
    guarded.run(20_000, &mut ()).unwrap();
    free.run(20_000, &mut ()).unwrap();
    // The guard only reads: the same bits with and without it.
    for i in 0..guarded.particle_count() {
        assert_eq!(guarded.dofs()[i], free.dofs()[i]);
    }
}

#[test]
fn a_settling_pile_never_trips_the_guard() {
    // Random polygons dropped into a box with damping: gravity works, damping dissipates,
    // the balance holds; a long healthy run.
    let half = 0.05;
    let mut b = Simulation::builder(law(2e4)).particles(gas(3, 49, 0.004, half, 0.2, 5.0));
    for w in box_walls(half) {
        b = b.wall(w);
    }
    let b = b.gravity(DVec2::new(0.0, -9.81)).integrator(VelocityVerlet);
    let dt = 0.5 * b.stable_dt().unwrap().dt;
    let mut sim = b.dt(dt).build().unwrap();
    sim.run(40_000, &mut ()).unwrap();
    let e = sim.energy();
    assert!(e.gravity_work > 0.0 && e.damping_dissipation > 0.0);
    assert!(sim.guard().is_some());
}

#[test]
fn a_particle_driven_into_a_wall_trips_the_overlap_check() {
    let floor = Wall::half_plane(DVec2::new(0.0, -0.005), DVec2::Y).unwrap();
    let driven = Particle::new(square(), Pose::default(), 1000.0).with_motion(Motion::Prescribed {
        velocity: DVec2::new(0.0, -1.0),
        angular_velocity: 0.0,
    });
    let mut sim = Simulation::builder(law(0.0))
        .particle(driven)
        .wall(floor)
        .dt(1e-5)
        .build()
        .unwrap();
    let t = trip(sim.run(10_000, &mut ()));
    let TripReason::DeepOverlap {
        pair,
        wall,
        fraction,
        limit,
    } = t.reason
    else {
        panic!("{t}");
    };
    assert_eq!((pair, wall, limit), ([0, 0], true, 0.2));
    // 1 m/s for 1e-5 s per step into a 1 cm square: 0.1 % of its area per step.
    assert!(fraction > 0.2 && fraction <= 0.201 + 1e-9, "{fraction}");
    // At step 200 the area is 0.2 of the square's to round-off.
    assert!(t.step == 200 || t.step == 201, "{}", t.step);
}

#[test]
fn a_particle_inside_a_wall_is_refused_at_build() {
    let floor = Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap();
    let sunk = Particle::new(
        square(),
        Pose::from_position(DVec2::new(0.0, -0.003)),
        1000.0,
    );
    let b = Simulation::builder(law(0.0))
        .particle(sunk)
        .wall(floor)
        .dt(1e-6);
    let t = trip(b.clone().build());
    assert_eq!(t.step, 0);
    assert!(
        matches!(t.reason, TripReason::DeepOverlap { wall: true, fraction, .. }
        if (fraction - 0.8).abs() < 1e-9)
    );
    let allowed = RunGuard::default().with_overlap_limit(0.9).unwrap();
    assert!(b.guard(allowed).build().is_ok());
}

#[test]
fn a_step_too_long_for_the_particle_trips() {
    // 100 m/s with Δt = 1e-5 s: a millimetre per step, a seventh of the square's
    // bounding radius 7.07 mm.
    let fast =
        Particle::new(square(), Pose::default(), 1000.0).with_velocity(DVec2::new(100.0, 0.0), 0.0);
    let mut sim = Simulation::builder(law(0.0))
        .particle(fast)
        .dt(1e-5)
        .build()
        .unwrap();
    let t = trip(sim.step());
    let TripReason::StepTooLong {
        particle, fraction, ..
    } = t.reason
    else {
        panic!("{t}");
    };
    assert_eq!(particle, 0);
    assert!(
        (fraction - 1e-3 / (0.005 * 2f64.sqrt())).abs() < 1e-9,
        "{fraction}"
    );
    // Spin counts with the radius: 2000 rad/s moves the corners 7 mm/s·… the same.
    let spun = Particle::new(square(), Pose::default(), 1000.0).with_velocity(DVec2::ZERO, 2e4);
    let mut sim = Simulation::builder(law(0.0))
        .particle(spun)
        .dt(1e-5)
        .build()
        .unwrap();
    assert!(
        matches!(trip(sim.step()).reason, TripReason::StepTooLong { fraction, .. }
        if (fraction - 0.2).abs() < 1e-9)
    );
}

#[test]
fn a_particle_falling_forever_leaves_the_domain() {
    let p = Particle::new(square(), Pose::default(), 1000.0);
    let b = Simulation::builder(law(0.0))
        .particle(p)
        .gravity(DVec2::new(0.0, -10.0))
        .dt(1e-4);
    // Default domain: the particle's box (14.1 mm) grown by ten times its side: the
    // centre leaves below y = −0.1485 m, after √(2·0.1485/10) ≈ 0.172 s.
    let mut sim = b.clone().build().unwrap();
    let t = trip(sim.run(100_000, &mut ()));
    let TripReason::LeftDomain { particle, position } = t.reason else {
        panic!("{t}");
    };
    let r = 0.005 * 2f64.sqrt();
    let bottom = -r - 10.0 * 2.0 * r;
    assert_eq!(particle, 0);
    // Found at the first step beyond: within one step's fall (1.7 m/s · 1e-4 s).
    assert!(
        position.y < bottom && position.y > bottom - 2e-4,
        "{position}"
    );
    assert!((t.time - (2.0 * -bottom / 10.0f64).sqrt()).abs() < 2e-4);
    // A box of the user's; or no bound at all.
    let boxed = RunGuard::default()
        .with_domain(Domain::Box {
            min: DVec2::splat(-1.0),
            max: DVec2::splat(1.0),
        })
        .unwrap();
    let mut sim = b.clone().guard(boxed).build().unwrap();
    assert!(trip(sim.run(100_000, &mut ())).time > 0.44);
    let open = RunGuard::default().with_domain(Domain::Unbounded).unwrap();
    let mut sim = b.guard(open).build().unwrap();
    sim.run(5_000, &mut ()).unwrap();
    // Until it falls so fast that a step is too long for it (7.07 m/s after 0.707 s).
    let t = trip(sim.run(5_000, &mut ()));
    assert!(matches!(t.reason, TripReason::StepTooLong { .. }));
    let v_max = 0.1 * r / 1e-4;
    assert!((t.time - v_max / 10.0).abs() < 2e-4, "{}", t.time);
}

#[test]
fn the_guard_can_be_replaced_during_a_run() {
    let p = Particle::new(square(), Pose::default(), 1000.0);
    let mut sim = Simulation::builder(law(0.0))
        .particle(p)
        .gravity(DVec2::new(0.0, -10.0))
        .dt(1e-4)
        .build()
        .unwrap();
    sim.run(1000, &mut ()).unwrap();
    // The new domain is around the particle where it is now (0.05 m lower, falling at
    // 1 m/s): it leaves it after falling 21 bounding radii more, 5t² + t = 0.1485 m.
    sim.set_guard(Some(RunGuard::default()));
    let t = trip(sim.run(100_000, &mut ()));
    assert!(matches!(t.reason, TripReason::LeftDomain { .. }));
    let fall = 21.0 * 0.005 * 2f64.sqrt();
    let after = (-1.0 + (1.0 + 20.0 * fall).sqrt()) / 10.0;
    assert!(
        (t.time - (0.1 + after)).abs() < 2e-4,
        "{} vs {}",
        t.time,
        0.1 + after
    );
    sim.set_guard(None);
    sim.run(100, &mut ()).unwrap();
}

/// Two squares pressed 5 % of their width into each other, under `law`.
fn pressed_pair<C: ContactLaw>(law: C) -> Simulation<C, NoCohesion, VelocityVerlet> {
    let sq = square();
    Simulation::builder(law)
        .particle(Particle::new(sq.clone(), Pose::default(), 1000.0))
        .particle(Particle::new(
            sq,
            Pose::from_position(DVec2::new(0.0095, 0.0)),
            1000.0,
        ))
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap()
}

#[test]
fn a_law_without_a_potential_skips_the_energy_check() {
    // Eq. 5 stores energy the ledger does not see: two squares pressed together at the
    // start fly apart with kinetic energy "from nowhere". Eq. 7 books it: no trip either.
    let th = Composite::new(TillemansHerrmann::new(1e8, 0.0).unwrap(), Frictionless);
    let mut sim = pressed_pair(th);
    sim.run(2000, &mut ()).unwrap();
    assert!(sim.energy().kinetic > 0.0 && sim.energy().balance() > 0.0);
    let mut sim = pressed_pair(law(0.0));
    sim.run(2000, &mut ()).unwrap();
    assert!(sim.energy().kinetic > 0.0);
}
