//! Loading: moving plates with a prescribed velocity or a servo-held force, prescribed
//! degrees of freedom, reactions, and the work the drivers put in.

use dem_core::prelude::*;

const SIDE: f64 = 0.01;

fn square_between_plates(
    top: WallMotion,
    e: f64,
    damping: f64,
) -> Simulation<Composite<FengOwen, Frictionless>, NoCohesion, VelocityVerlet> {
    let sq = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    Simulation::builder(Composite::new(
        FengOwen::new(e, damping).unwrap(),
        Frictionless,
    ))
    .particle(Particle::new(
        sq,
        Pose::from_position(DVec2::new(0.0, 0.5 * SIDE)),
        2500.0,
    ))
    .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
    .moving_wall(
        Wall::half_plane(DVec2::new(0.0, SIDE), -DVec2::Y).unwrap(),
        top,
    )
    .integrator(VelocityVerlet)
    .dt(1e-7)
    .build()
    .unwrap()
}

#[test]
fn prescribed_plate_compresses_and_reports_reactions() {
    let v = -0.01;
    let mut sim = square_between_plates(WallMotion::Velocity(DVec2::new(0.0, v)), 1e12, 2e4);
    let steps = 20_000; // 2 ms: the plate moves 20 µm
    sim.run(steps, &mut ()).unwrap();
    let t = steps as f64 * 1e-7;
    assert!(
        (sim.wall_displacement(1).y - v * t).abs() < 1e-15,
        "the plate follows its velocity"
    );
    assert!((sim.wall_separation(0, 1) - (SIDE + v * t)).abs() < 1e-15);
    // The square, pressed between the plates, pushes both equally (it is light: its
    // inertia force is negligible against the contact forces at this slow loading).
    let (bottom, top) = (sim.wall_force(0), sim.wall_force(1));
    assert!(bottom.y < 0.0 && top.y > 0.0);
    assert!(
        (bottom.y + top.y).abs() < 1e-3 * top.y,
        "{bottom:?} vs {top:?}"
    );
    // Feng–Owen on the two flat contacts in series: each carries the elastic force
    // E·w²·δ with δ = (compression)/2 = |v|t/2, plus the dashpot M·γ_n·|v|/2 (the square
    // moves at half the plate's speed, so each contact closes at |v|/2).
    let mass = 2500.0 * SIDE * SIDE;
    let expected = 1e12 * SIDE * SIDE * (-v * t) / 2.0 + mass * 2e4 * (-v) / 2.0;
    assert!(
        (top.y - expected).abs() < 0.01 * expected,
        "{} vs {expected}",
        top.y
    );
}

#[test]
fn servo_plate_holds_its_force() {
    let target = 500.0;
    // Contact stiffness E·w² = 1e8 N/m for each of the two contacts in series:
    // k = 5e7 N/m; gain·k·Δt = 1e-7·5e7·1e-7 ≈ 5e-7 per step, a time constant of
    // 1/(k·gain) = 0.2 ms.
    let servo = Servo {
        target: ServoTarget::Force(target),
        gain: 1e-4,
        max_speed: 0.05,
        integral_time: f64::INFINITY,
    };
    let mut sim = square_between_plates(WallMotion::Servo(servo), 1e12, 2e4);
    sim.run(50_000, &mut ()).unwrap();
    let push = sim.wall_force(1).y;
    assert!(
        (push - target).abs() < 1e-3 * target,
        "push {push} for target {target}"
    );
    // And the reaction moves the plate only as far as the springs need.
    let squeeze = -sim.wall_displacement(1).y;
    let expected = 2.0 * target / (1e12 * SIDE * SIDE);
    assert!(
        (squeeze - expected).abs() < 1e-2 * expected,
        "{squeeze} vs {expected}"
    );
}

#[test]
fn pressure_servo_scales_with_the_loaded_length() {
    // A square between a left wall (fixed) and a right plate held at pressure q over the
    // distance between a floor and a ceiling 2 cm apart (thickness 0.5).
    let sq = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    let q = 2e4;
    let servo = Servo {
        target: ServoTarget::Pressure {
            pressure: q,
            between: [2, 3],
            thickness: 0.5,
        },
        gain: 1e-4,
        max_speed: 0.05,
        integral_time: f64::INFINITY,
    };
    let mut sim = Simulation::builder(Composite::new(
        FengOwen::new(1e12, 2e4).unwrap(),
        Frictionless,
    ))
    .particle(Particle::new(
        sq,
        Pose::from_position(DVec2::new(0.5 * SIDE, 0.0)),
        2500.0,
    ))
    .wall(Wall::half_plane(DVec2::ZERO, DVec2::X).unwrap())
    .moving_wall(
        Wall::half_plane(DVec2::new(SIDE, 0.0), -DVec2::X).unwrap(),
        WallMotion::Servo(servo),
    )
    .wall(Wall::half_plane(DVec2::new(0.0, -0.01), DVec2::Y).unwrap())
    .wall(Wall::half_plane(DVec2::new(0.0, 0.01), -DVec2::Y).unwrap())
    .integrator(VelocityVerlet)
    .dt(1e-7)
    .build()
    .unwrap();
    sim.run(50_000, &mut ()).unwrap();
    let expected = q * 0.02 * 0.5;
    assert!(
        (sim.wall_force(1).x - expected).abs() < 1e-3 * expected,
        "{:?}",
        sim.wall_force(1)
    );
}

#[test]
fn bad_plate_parameters_are_refused() {
    let sq = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    let build = |m: WallMotion| {
        Simulation::builder(Composite::new(
            FengOwen::new(1e12, 0.0).unwrap(),
            Frictionless,
        ))
        .particle(Particle::new(sq.clone(), Pose::default(), 2500.0))
        .moving_wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap(), m)
        .dt(1e-7)
        .build()
    };
    let servo = |target, gain| {
        WallMotion::Servo(Servo {
            target,
            gain,
            max_speed: 1.0,
            integral_time: f64::INFINITY,
        })
    };
    for (m, name) in [
        (
            WallMotion::Velocity(DVec2::new(f64::NAN, 0.0)),
            "wall velocity",
        ),
        (servo(ServoTarget::Force(1.0), 0.0), "servo gain"),
        (servo(ServoTarget::Force(-1.0), 1.0), "servo target force"),
        (
            servo(
                ServoTarget::Pressure {
                    pressure: 1.0,
                    between: [0, 5],
                    thickness: 1.0,
                },
                1.0,
            ),
            "servo wall index",
        ),
    ] {
        match build(m) {
            Err(DemError::Invalid(e)) => assert_eq!(e.name, name),
            other => panic!("{name}: expected an error, got {:?}", other.map(|_| ())),
        }
    }
}

#[test]
fn partially_prescribed_particles_follow_their_constraints() {
    // x prescribed at 0.1 m/s, rotation at 2 rad/s, y free under gravity.
    let sq = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    for integrator in ["gear", "verlet"] {
        let p = Particle::new(sq.clone(), Pose::default(), 2500.0)
            .with_velocity(DVec2::new(5.0, 1.0), 7.0) // ignored for prescribed components
            .with_motion(Motion::Partial {
                x: Some(0.1),
                y: None,
                rotation: Some(2.0),
            });
        let law = Composite::new(FengOwen::new(1e12, 0.0).unwrap(), Frictionless);
        let b = Simulation::builder(law)
            .particle(p)
            .gravity(DVec2::new(0.0, -9.81))
            .dt(1e-4);
        let (pos, angle, vel) = if integrator == "gear" {
            let mut sim = b.build().unwrap();
            sim.run(1000, &mut ()).unwrap();
            (sim.position(0), sim.angle(0), sim.velocity(0))
        } else {
            let mut sim = b.integrator(VelocityVerlet).build().unwrap();
            sim.run(1000, &mut ()).unwrap();
            (sim.position(0), sim.angle(0), sim.velocity(0))
        };
        let t = 0.1;
        // Constant velocities and a constant acceleration are integrated exactly by both
        // methods: only round-off separates them from the closed forms.
        assert!(
            (pos.x - 0.1 * t).abs() < 1e-12,
            "{integrator}: x = {}",
            pos.x
        );
        assert!((angle - 2.0 * t).abs() < 1e-12, "{integrator}: φ = {angle}");
        assert!(
            (pos.y - (1.0 * t - 0.5 * 9.81 * t * t)).abs() < 1e-12,
            "{integrator}: y = {}",
            pos.y
        );
        assert!((vel.y - (1.0 - 9.81 * t)).abs() < 1e-12);
    }
}

#[test]
fn driver_work_balances_the_energy() {
    // The plate presses in for 1 ms, then stops: with an undamped Feng–Owen contact the
    // work the plate did is what the square stores and carries (kinetic + elastic).
    let mut sim = square_between_plates(WallMotion::Velocity(DVec2::new(0.0, -0.01)), 1e12, 0.0);
    let b0 = sim.energy().balance();
    sim.run(10_000, &mut ()).unwrap();
    sim.set_wall_motion(1, WallMotion::Fixed).unwrap();
    sim.run(10_000, &mut ()).unwrap();
    let e = sim.energy();
    assert!(e.driver_work > 0.0);
    // The driver power is integrated by the trapezoid rule: measured 1.0e-4 of the work
    // (the rectangle rule, O(Δt), gave about 1e-3).
    assert!(
        (e.balance() - b0).abs() < 5e-4 * e.driver_work,
        "balance {} for work {}",
        e.balance() - b0,
        e.driver_work
    );
}

#[test]
fn integral_action_removes_the_lag_of_a_moving_servo() {
    // A square between a servo plate (left, target 500 N) and a wall retreating to the
    // right at 1 mm/s: the servo must keep moving at 1 mm/s. A proportional servo lags by
    // speed/gain = 1e-3/1e-4 = 10 N; with the integral part the lag goes away.
    let run = |integral_time: f64| {
        let sq = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
        let servo = Servo {
            target: ServoTarget::Force(500.0),
            gain: 1e-4,
            max_speed: 0.05,
            integral_time,
        };
        let mut sim = Simulation::builder(Composite::new(
            FengOwen::new(1e12, 2e4).unwrap(),
            Frictionless,
        ))
        .particle(Particle::new(
            sq,
            Pose::from_position(DVec2::new(0.5 * SIDE, 0.0)),
            2500.0,
        ))
        .moving_wall(
            Wall::half_plane(DVec2::ZERO, DVec2::X).unwrap(),
            WallMotion::Servo(servo),
        )
        .moving_wall(
            Wall::half_plane(DVec2::new(SIDE, 0.0), -DVec2::X).unwrap(),
            WallMotion::Velocity(DVec2::new(1e-3, 0.0)),
        )
        .integrator(VelocityVerlet)
        .dt(1e-7)
        .build()
        .unwrap();
        sim.run(100_000, &mut ()).unwrap();
        sim.wall_force(0).x.abs()
    };
    let proportional = run(f64::INFINITY);
    assert!(
        (proportional - 490.0).abs() < 1.0,
        "P lags to {proportional} N (expected 490)"
    );
    // Integral time 1 ms, five times the loop's 0.2 ms: settled after 10 ms.
    let pi = run(1e-3);
    assert!((pi - 500.0).abs() < 0.1, "PI holds {pi} N");
}

#[test]
fn a_loading_programme_changes_motions_mid_run() {
    // A square falls freely under gravity for 100 steps, is caught (fixed) for 100 steps,
    // released, falls again from rest, then is driven upwards at 0.2 m/s with its speed
    // changed once more. Free fall and constant velocities are integrated exactly by both
    // methods, so every stage has a closed form to round-off; without contacts the ledger
    // stays balanced to round-off through every change.
    let sq = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    let g = 9.81;
    let dt = 1e-4;
    fn check<I: Integrator>(integrator: I, sq: &ConvexPolygon, g: f64, dt: f64) {
        let law = Composite::new(FengOwen::new(1e12, 0.0).unwrap(), Frictionless);
        let mut sim = Simulation::builder(law)
            .particle(Particle::new(sq.clone(), Pose::default(), 2500.0))
            .gravity(DVec2::new(0.0, -g))
            .integrator(integrator)
            .dt(dt)
            .build()
            .unwrap();
        let name = sim_name::<I>();
        let t = 100.0 * dt;
        sim.run(100, &mut ()).unwrap();
        let y1 = -0.5 * g * t * t;
        assert!((sim.position(0).y - y1).abs() < 1e-14, "{name}: fall");
        sim.set_motion(&[0], Motion::Fixed).unwrap();
        assert_eq!(sim.velocity(0), DVec2::ZERO);
        sim.run(100, &mut ()).unwrap();
        assert!((sim.position(0).y - y1).abs() < 1e-14, "{name}: held");
        sim.set_motion(&[0], Motion::Free).unwrap();
        sim.run(100, &mut ()).unwrap();
        let y2 = y1 - 0.5 * g * t * t;
        assert!(
            (sim.position(0).y - y2).abs() < 1e-14,
            "{name}: second fall from rest, {} against {y2}",
            sim.position(0).y
        );
        assert!((sim.velocity(0).y + g * t).abs() < 1e-12);
        for v in [0.2, 0.5] {
            sim.set_motion(
                &[0],
                Motion::Partial {
                    x: None,
                    y: Some(v),
                    rotation: None,
                },
            )
            .unwrap();
            sim.run(100, &mut ()).unwrap();
        }
        let y3 = y2 + 0.2 * t + 0.5 * t;
        assert!((sim.position(0).y - y3).abs() < 1e-14, "{name}: driven");
        let e = sim.energy();
        let scale = e.gravity_work.abs().max(e.driver_work.abs());
        assert!(scale > 0.0);
        assert!(
            e.balance().abs() < 1e-9 * scale,
            "{name}: balance {} of {scale}",
            e.balance()
        );
        let bad = Motion::Prescribed {
            velocity: DVec2::new(f64::NAN, 0.0),
            angular_velocity: 0.0,
        };
        assert!(sim.set_motion(&[0], bad).is_err());
        assert!(sim.set_motion(&[7], Motion::Fixed).is_err());
        // A refused change changes nothing.
        assert_eq!(sim.velocity(0).y, 0.5);
    }
    fn sim_name<I>() -> &'static str {
        std::any::type_name::<I>()
    }
    check(GearPc5::new(), &sq, g, dt);
    check(VelocityVerlet, &sq, g, dt);
}
