//! Walls are checked however they are made: by the constructors, through serde, or field
//! by field (`Wall::validate`). A wall read from a file with a zero normal used to let a
//! particle fall through the floor, one with a normal of length 3 to launch it.

use dem_geom::{ConvexPolygon, Pose, Wall, WallError, glam::DVec2, overlap_wall};

#[test]
fn serde_normalises_a_long_normal_and_refuses_a_zero_one() {
    let long: Wall =
        serde_json::from_str(r#"{"HalfPlane":{"point":[0.0,0.0],"normal":[0.0,3.0]}}"#).unwrap();
    assert_eq!(long, Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap());
    assert_eq!(long.normal(), DVec2::Y);
    let zero =
        serde_json::from_str::<Wall>(r#"{"HalfPlane":{"point":[0.0,0.0],"normal":[0.0,0.0]}}"#);
    assert!(zero.unwrap_err().to_string().contains("zero length"));
    let same = serde_json::from_str::<Wall>(r#"{"Segment":{"start":[1.0,2.0],"end":[1.0,2.0]}}"#);
    assert!(same.is_err());
    // The format is unchanged: a wall writes as it did and reads back equal.
    let w = Wall::segment(DVec2::ZERO, DVec2::new(2.0, 1.0)).unwrap();
    let json = serde_json::to_string(&w).unwrap();
    assert_eq!(json, r#"{"Segment":{"start":[0.0,0.0],"end":[2.0,1.0]}}"#);
    assert_eq!(serde_json::from_str::<Wall>(&json).unwrap(), w);
}

#[test]
fn a_normalised_floor_pushes_as_a_unit_one() {
    // The overlap of a square pressed 1 mm into a floor read with normal (0, 3): the same
    // area and direction as with the unit normal.
    let floor: Wall =
        serde_json::from_str(r#"{"HalfPlane":{"point":[0.0,0.0],"normal":[0.0,3.0]}}"#).unwrap();
    let square = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    let o = overlap_wall(
        &square,
        &Pose::from_position(DVec2::new(0.0, 0.004)),
        &floor,
    )
    .unwrap();
    assert!((o.area - 1e-5).abs() < 1e-18, "{}", o.area);
    assert!((o.normal + DVec2::Y).length() < 1e-15, "{:?}", o.normal);
}

#[test]
fn segments_too_long_for_their_direction_are_refused() {
    // Ends 2e300 apart: the length itself is a double, but its square is not, so the
    // direction (and the normal) could not be formed.
    let err = Wall::segment(DVec2::new(-1e300, 0.0), DVec2::new(1e300, 0.0)).unwrap_err();
    assert!(matches!(err, WallError::TooLong { .. }), "{err}");
    assert!(Wall::segment(DVec2::new(-1e100, 0.0), DVec2::new(1e100, 0.0)).is_ok());
}

#[test]
fn walls_built_field_by_field_are_validated() {
    let ok = Wall::HalfPlane {
        point: DVec2::ZERO,
        normal: DVec2::Y,
    };
    assert_eq!(ok.validate(), Ok(()));
    for (normal, bad) in [
        (
            DVec2::new(0.0, 3.0),
            WallError::NotUnitNormal { length: 3.0 },
        ),
        (DVec2::ZERO, WallError::ZeroNormal),
    ] {
        assert_eq!(
            Wall::HalfPlane {
                point: DVec2::ZERO,
                normal
            }
            .validate(),
            Err(bad)
        );
    }
    let nan = Wall::HalfPlane {
        point: DVec2::new(f64::NAN, 0.0),
        normal: DVec2::Y,
    };
    assert!(matches!(
        nan.validate(),
        Err(WallError::NonFinite { name: "point", .. })
    ));
    let flat = Wall::Segment {
        start: DVec2::ONE,
        end: DVec2::ONE,
    };
    assert!(matches!(flat.validate(), Err(WallError::ZeroLength { .. })));
}
