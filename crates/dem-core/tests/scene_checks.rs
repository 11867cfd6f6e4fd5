//! The builder checks a scene as a whole and says what is wrong with it: a wall built field
//! by field with a bad normal, a missing time step, no particles.

use dem_core::geom::WallError;
use dem_core::prelude::*;

fn law() -> Composite<FengOwen, Frictionless> {
    Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless)
}

fn square() -> Particle {
    Particle::new(
        ConvexPolygon::rectangle(0.01, 0.01).unwrap(),
        Pose::default(),
        1000.0,
    )
}

#[test]
fn a_wall_with_a_normal_of_length_three_is_refused_by_index() {
    let floor = Wall::half_plane(DVec2::new(0.0, -0.1), DVec2::Y).unwrap();
    let bad = Wall::HalfPlane {
        point: DVec2::new(0.0, 0.1),
        normal: DVec2::new(0.0, -3.0),
    };
    let err = Simulation::builder(law())
        .particle(square())
        .wall(floor)
        .wall(bad)
        .dt(1e-6)
        .build()
        .unwrap_err();
    match err {
        DemError::InvalidWall { index, source } => {
            assert_eq!(index, 1);
            assert_eq!(source, WallError::NotUnitNormal { length: 3.0 });
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_missing_time_step_and_missing_particles_are_named() {
    let err = Simulation::builder(law())
        .particle(square())
        .build()
        .unwrap_err();
    assert!(
        matches!(
            err,
            DemError::Missing {
                what: "time step",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("SimulationBuilder::dt"), "{err}");
    let err = Simulation::builder(law()).dt(1e-6).build().unwrap_err();
    assert!(
        matches!(
            err,
            DemError::Missing {
                what: "particles",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn a_particle_whose_mass_properties_underflow_is_refused() {
    // A square of 1e-161 m: its area (1e-322) is still positive, its polar moment
    // (~1e-644) is zero in f64.
    let tiny = ConvexPolygon::rectangle(1e-161, 1e-161).unwrap();
    let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    let err = Simulation::builder(law)
        .particle(Particle::new(tiny, Pose::default(), 1000.0))
        .dt(1e-6)
        .build()
        .unwrap_err();
    let DemError::InvalidParticle { index, source } = err else {
        panic!("{err}");
    };
    assert_eq!(index, 0);
    assert!(
        source.name == "mass" || source.name == "inertia",
        "{source}"
    );
}
