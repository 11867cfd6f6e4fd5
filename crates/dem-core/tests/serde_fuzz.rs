//! Fuzzing the serde readers of dem-core's scene parts (the shared harness is
//! `dem-geom/tests/common/fuzz.rs`): particles, particle motions, wall motions and servos,
//! the background plate. These are plain data checked when a scene is built, so a value
//! read is checked by building a small scene with it: the build refuses it with an error,
//! or accepts it and the scene then steps without panicking, ending each step with a
//! finite state or an error (the run guard's), never a silent NaN.

#[path = "../../dem-geom/tests/common/fuzz.rs"]
mod fuzz;

use dem_core::contact::PlateFriction;
use dem_core::prelude::*;
use proptest::prelude::*;

type Law = Composite<FengOwen, CoulombSpring>;

fn law() -> Law {
    Composite::new(
        FengOwen::new(1e12, 1e3).unwrap(),
        CoulombSpring::new(1e6, 0.3).unwrap(),
    )
}

fn square(at: DVec2) -> Particle {
    Particle::new(
        ConvexPolygon::rectangle(0.01, 0.01).unwrap(),
        Pose::from_position(at),
        2500.0,
    )
}

/// Steps an accepted scene: every step ends finite or with an error.
fn steps_cleanly<I: Integrator>(
    built: Result<Simulation<Law, NoCohesion, I>, DemError>,
) -> Result<(), String> {
    let Ok(mut sim) = built else {
        return Ok(());
    };
    for _ in 0..20 {
        if sim.step().is_err() {
            return Ok(());
        }
        for i in 0..sim.particle_count() {
            let d = sim.dofs()[i];
            if !(d.q.is_finite() && d.v.is_finite() && sim.force(i).is_finite()) {
                return Err(format!(
                    "particle {i} went non-finite without an error: {d:?}"
                ));
            }
        }
        let e = sim.energy();
        if !(e.kinetic.is_finite() && e.elastic.is_finite() && e.balance().is_finite()) {
            return Err(format!("energy went non-finite without an error: {e:?}"));
        }
    }
    Ok(())
}

/// A read particle on a floor beside a plain one.
fn usable_particle(p: &Particle) -> Result<(), String> {
    let built = Simulation::builder(law())
        .particle(p.clone())
        .particle(square(DVec2::new(0.1, 0.005)))
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .gravity(DVec2::new(0.0, -9.81))
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build();
    steps_cleanly(built)
}

/// A read motion given to one of two touching squares.
fn usable_motion(m: &Motion) -> Result<(), String> {
    let built = Simulation::builder(law())
        .particle(square(DVec2::ZERO))
        .particle(square(DVec2::new(0.00999, 0.0)).with_motion(*m))
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build();
    steps_cleanly(built)
}

/// A read wall motion given to the lid of a square between two plates.
fn usable_wall_motion(m: &WallMotion) -> Result<(), String> {
    let built = Simulation::builder(law())
        .particle(square(DVec2::new(0.0, 0.005)))
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .moving_wall(
            Wall::half_plane(DVec2::new(0.0, 0.01), -DVec2::Y).unwrap(),
            *m,
        )
        .wall(Wall::half_plane(DVec2::new(-0.005, 0.0), DVec2::X).unwrap())
        .wall(Wall::half_plane(DVec2::new(0.005, 0.0), -DVec2::X).unwrap())
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build();
    steps_cleanly(built)
}

/// A read background plate under a sliding square.
fn usable_plate(p: &BackgroundPlate) -> Result<(), String> {
    let built = Simulation::builder(law())
        .particle(square(DVec2::ZERO).with_velocity(DVec2::new(0.1, 0.0), 1.0))
        .background_plate(*p)
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build();
    steps_cleanly(built)
}

fn servo() -> WallMotion {
    WallMotion::Servo(Servo {
        target: ServoTarget::Pressure {
            pressure: 1e5,
            between: [2, 3],
            thickness: 1.0,
        },
        gain: 1e-6,
        max_speed: 0.1,
        integral_time: 1e-3,
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn particle_reader(case in fuzz::case()) {
        let s = fuzz::samples(&[
            square(DVec2::new(0.0, 0.005)).with_velocity(DVec2::new(0.1, 0.0), 2.0),
            Particle::new(ConvexPolygon::regular(6, 0.006).unwrap(), Pose::new(DVec2::new(0.0, 0.0052), 0.1), 7800.0)
                .with_thickness(0.005)
                .with_motion(Motion::Partial { x: Some(0.0), y: None, rotation: Some(0.0) }),
        ]);
        fuzz::fuzz::<Particle>(&s, &case, usable_particle)?;
    }

    #[test]
    fn motion_reader(case in fuzz::case()) {
        let s = fuzz::samples(&[
            Motion::Free,
            Motion::Fixed,
            Motion::Prescribed { velocity: DVec2::new(-0.1, 0.0), angular_velocity: 1.0 },
            Motion::Partial { x: Some(0.1), y: None, rotation: Some(0.0) },
        ]);
        fuzz::fuzz::<Motion>(&s, &case, usable_motion)?;
    }

    #[test]
    fn wall_motion_reader(case in fuzz::case()) {
        let s = fuzz::samples(&[
            WallMotion::Fixed,
            WallMotion::Velocity(DVec2::new(0.0, -0.1)),
            servo(),
            WallMotion::Servo(Servo {
                target: ServoTarget::Force(10.0),
                gain: 1e-6,
                max_speed: 0.1,
                integral_time: f64::MAX,
            }),
        ]);
        fuzz::fuzz::<WallMotion>(&s, &case, usable_wall_motion)?;
    }

    #[test]
    fn background_plate_reader(case in fuzz::case()) {
        let s = fuzz::samples(&[
            BackgroundPlate {
                friction: PlateFriction::new(8.4e8, 0.26).unwrap(),
                pressure: PlatePressure::Weight { gravity: 9.81 },
            },
            BackgroundPlate {
                friction: PlateFriction::new(1e8, 0.3).unwrap(),
                pressure: PlatePressure::Uniform(1e3),
            },
        ]);
        fuzz::fuzz::<BackgroundPlate>(&s, &case, usable_plate)?;
    }
}

/// The scenes the fuzzed values go into are themselves accepted with the samples (else the
/// fuzzing would only ever see refusals).
#[test]
fn the_sample_scenes_build() {
    let built = |p: Particle, m: WallMotion| {
        Simulation::builder(law())
            .particle(p)
            .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
            .moving_wall(
                Wall::half_plane(DVec2::new(0.0, 0.01), -DVec2::Y).unwrap(),
                m,
            )
            .wall(Wall::half_plane(DVec2::new(-0.005, 0.0), DVec2::X).unwrap())
            .wall(Wall::half_plane(DVec2::new(0.005, 0.0), -DVec2::X).unwrap())
            .integrator(VelocityVerlet)
            .dt(1e-6)
            .build()
    };
    built(square(DVec2::new(0.0, 0.005)), servo()).unwrap();
    Simulation::builder(law())
        .particle(square(DVec2::ZERO))
        .particle(square(DVec2::new(0.00999, 0.0)).with_motion(Motion::Fixed))
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
    Simulation::builder(law())
        .particle(square(DVec2::new(0.0, 0.005)))
        .particle(square(DVec2::new(0.1, 0.005)))
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .gravity(DVec2::new(0.0, -9.81))
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
    Simulation::builder(law())
        .particle(square(DVec2::ZERO))
        .background_plate(BackgroundPlate {
            friction: PlateFriction::new(8.4e8, 0.26).unwrap(),
            pressure: PlatePressure::Weight { gravity: 9.81 },
        })
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
}
