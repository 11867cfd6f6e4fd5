//! Bad input gives typed errors naming the parameter and its value, never a panic.

use dem_homog::glam::DVec2;
use dem_homog::{
    BondForce, ContactForce, ExternalForce, HomogError, InvalidValue, RveOptions, RveSet, Snapshot,
    SpecimenOutline,
};

fn snap(n: usize) -> Snapshot {
    let pts: Vec<DVec2> = (0..n).map(|i| DVec2::new(i as f64, 0.0)).collect();
    Snapshot::at_rest(&pts, &vec![1.0; n]).unwrap()
}

fn outline() -> SpecimenOutline {
    SpecimenOutline::rectangle(DVec2::splat(-10.0), DVec2::splat(10.0)).unwrap()
}

#[test]
fn rve_size_below_one_or_not_finite() {
    for bad in [0.999, 0.0, -3.0, f64::NAN, f64::INFINITY] {
        let err = RveOptions::new(bad).unwrap_err();
        assert!(
            matches!(err, HomogError::Invalid(e) if e.name == "size" && e.value.to_bits() == bad.to_bits())
        );
        assert!(err.to_string().starts_with("RveOptions: `size` = "));
    }
    assert!(RveOptions::new(1.0).is_ok());
}

#[test]
fn empty_snapshot() {
    let empty = Snapshot::default();
    assert_eq!(empty.validate(), Err(HomogError::EmptySnapshot));
    assert_eq!(
        RveSet::new(&empty, &outline(), RveOptions::default()),
        Err(HomogError::EmptySnapshot)
    );
    assert_eq!(
        SpecimenOutline::bounding_box(&empty),
        Err(HomogError::EmptySnapshot)
    );
    // Evaluating an empty snapshot with a set built for particles.
    let s = snap(3);
    let rves = RveSet::new(&s, &outline(), RveOptions::new(1.0).unwrap()).unwrap();
    assert_eq!(rves.evaluate(&empty), Err(HomogError::EmptySnapshot));
}

#[test]
fn inconsistent_lengths() {
    let err = Snapshot::at_rest(&[DVec2::ZERO, DVec2::X], &[1.0]).unwrap_err();
    assert_eq!(
        err,
        HomogError::LengthMismatch {
            parameter: "diameters",
            expected: 2,
            found: 1
        }
    );
    let rves = RveSet::new(&snap(5), &outline(), RveOptions::new(1.0).unwrap()).unwrap();
    let err = rves.evaluate(&snap(4)).unwrap_err();
    assert_eq!(
        err,
        HomogError::ParticleCountMismatch {
            expected: 5,
            found: 4
        }
    );
    assert!(err.to_string().contains('4') && err.to_string().contains('5'));
}

#[test]
fn pair_index_out_of_range_or_self_pair() {
    let rves = RveSet::new(&snap(3), &outline(), RveOptions::new(1.0).unwrap()).unwrap();
    let mut s = snap(3);
    s.contacts.push(ContactForce {
        pair: [0, 1],
        ..Default::default()
    });
    s.contacts.push(ContactForce {
        pair: [2, 3],
        ..Default::default()
    });
    let err = rves.evaluate(&s).unwrap_err();
    assert_eq!(
        err,
        HomogError::IndexOutOfRange {
            list: "contacts",
            entry: 1,
            particle: 3,
            count: 3
        }
    );
    assert!(err.to_string().contains("contacts[1]"));

    let mut s = snap(3);
    s.bonds.push(BondForce {
        pair: [7, 0],
        ..Default::default()
    });
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::IndexOutOfRange {
            list: "bonds",
            entry: 0,
            particle: 7,
            count: 3
        })
    );
    let mut s = snap(3);
    s.external.push(ExternalForce {
        particle: 3,
        ..Default::default()
    });
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::IndexOutOfRange {
            list: "external",
            entry: 0,
            particle: 3,
            count: 3
        })
    );
    let mut s = snap(3);
    s.bonds.push(BondForce {
        pair: [1, 1],
        ..Default::default()
    });
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::SelfInteraction {
            list: "bonds",
            entry: 0,
            particle: 1
        })
    );
}

#[test]
fn bad_numbers() {
    let rves = RveSet::new(&snap(3), &outline(), RveOptions::new(1.0).unwrap()).unwrap();
    let mut s = snap(3);
    s.particles[2].diameter = -1.0;
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::InvalidDiameter {
            particle: 2,
            value: -1.0
        })
    );
    let mut s = snap(3);
    s.particles[1].velocity.y = f64::NAN;
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::NonFinite {
            list: "particles",
            entry: 1,
            field: "velocity"
        })
    );
    let mut s = snap(3);
    s.contacts.push(ContactForce {
        pair: [0, 1],
        point: DVec2::new(f64::INFINITY, 0.0),
        ..Default::default()
    });
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::NonFinite {
            list: "contacts",
            entry: 0,
            field: "point"
        })
    );
    let mut s = snap(3);
    s.bonds.push(BondForce {
        pair: [0, 1],
        torque: [0.0, f64::NAN],
        ..Default::default()
    });
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::NonFinite {
            list: "bonds",
            entry: 0,
            field: "torque"
        })
    );
    let mut s = snap(3);
    s.thickness = 0.0;
    assert_eq!(
        rves.evaluate(&s),
        Err(HomogError::Invalid(InvalidValue::new(
            "Snapshot",
            "thickness",
            0.0,
            InvalidValue::POSITIVE
        )))
    );
}

#[test]
fn bad_outlines() {
    assert_eq!(
        SpecimenOutline::polygon(&[DVec2::ZERO, DVec2::X]),
        Err(HomogError::OutlineTooFewVertices { count: 2 })
    );
    assert!(matches!(
        SpecimenOutline::polygon(&[DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)]),
        Err(HomogError::OutlineNonFinite { index: 2, .. })
    ));
    assert!(matches!(
        SpecimenOutline::polygon(&[DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)]),
        Err(HomogError::OutlineDegenerate { .. })
    ));
    assert!(matches!(
        SpecimenOutline::rectangle(DVec2::ZERO, DVec2::new(1.0, 0.0)),
        Err(HomogError::OutlineDegenerate { .. })
    ));
    // The edge from vertex 1 crosses the closing edge from vertex 3.
    let crossed = [(0.0, 0.0), (3.0, 0.0), (0.0, 2.0), (1.0, 3.0)].map(|(x, y)| DVec2::new(x, y));
    let e = SpecimenOutline::polygon(&crossed).unwrap_err();
    assert!(
        matches!(&e, HomogError::Outline(p) if p.vertex() == Some(3)),
        "{e:?}"
    );
    assert!(e.to_string().contains("crosses itself"), "{e}");
}
