//! Parameter types: serde round trips (checked again when read), and bad parameters or
//! geometry give typed errors that name the parameter and its value.

use dem_cohesion::glam::DVec2;
use dem_cohesion::{
    BeamElasticity, BeamSection, BondGeometry, BondKinematics, BrittleBeam, BrittleBeamParameters,
    CohesionError, CohesionModel, DamageBeam, DamageBeamParameters, InterfaceBond,
    InterfaceParameters, InterfaceSpec, SofteningInterface,
};
use serde::{Serialize, de::DeserializeOwned};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let json = serde_json::to_string(value).unwrap();
    let back: T = serde_json::from_str(&json).unwrap();
    assert_eq!(&back, value, "{json}");
}

fn geometry() -> BondGeometry {
    BondGeometry {
        centres: [DVec2::ZERO, DVec2::X],
        angles: [0.0, 0.0],
        edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)],
        thickness: 1.0,
    }
}

#[test]
fn parameter_types_round_trip_through_json() {
    round_trip(&BeamElasticity::from_poisson(1e10, 0.2).unwrap());
    round_trip(&BeamSection::rectangular(0.01, 0.02).unwrap());
    round_trip(&BrittleBeamParameters::l_shape());
    round_trip(&DamageBeamParameters::glued_nuts());
    round_trip(&InterfaceSpec::concrete_matrix());
    round_trip(&InterfaceParameters::concrete_matrix());
    round_trip(
        &InterfaceParameters::new(InterfaceSpec::concrete_matrix().scaled(0.1, 0.4, 0.25)).unwrap(),
    );
    round_trip(&BrittleBeam::new(BrittleBeamParameters::l_shape()));
    round_trip(&DamageBeam::new(DamageBeamParameters::glued_nuts()));
    round_trip(
        &SofteningInterface::new(InterfaceParameters::concrete_matrix())
            .with_points(7)
            .unwrap(),
    );
}

#[test]
fn bonds_round_trip_with_their_history() {
    let g = geometry();
    let k = BondKinematics {
        position: [DVec2::ZERO, DVec2::new(1.1, 0.02)],
        angle: [0.01, -0.03],
        ..Default::default()
    };
    let m = DamageBeam::new(DamageBeamParameters::glued_nuts());
    let mut bond = m.bond(&g).unwrap();
    m.bond_force(&mut bond, &k);
    assert!(bond.damage() > 0.0);
    round_trip(&bond);
    let m = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let mut bond = m.bond(&g).unwrap();
    m.bond_force(
        &mut bond,
        &BondKinematics {
            position: [DVec2::ZERO, DVec2::new(1.0 + 1e-5, 1e-5)],
            ..Default::default()
        },
    );
    assert!(bond.point(0).unwrap().softening > 0.0);
    round_trip(&bond);
    let m = BrittleBeam::new(BrittleBeamParameters::l_shape());
    round_trip(&m.bond(&g).unwrap());
}

#[test]
fn serialised_form_is_plain_and_is_checked_when_read() {
    let json = serde_json::to_value(BrittleBeamParameters::l_shape()).unwrap();
    assert_eq!(json["max_strain"], 0.03);
    assert_eq!(json["elasticity"]["youngs_modulus"], 1e10);
    let bad = r#"{"elasticity":{"youngs_modulus":-1.0,"shear_modulus":1.0},"max_strain":0.03,"max_rotation":0.05}"#;
    let err = serde_json::from_str::<BrittleBeamParameters>(bad)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("youngs_modulus") && err.contains("-1"),
        "{err}"
    );
    let bad = r#"{"elasticity":{"youngs_modulus":1.0,"shear_modulus":1.0},"damage_strain":0.2,"failure_strain":0.1}"#;
    let err = serde_json::from_str::<DamageBeamParameters>(bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("failure_strain"), "{err}");
    let mut spec = serde_json::to_value(InterfaceSpec::concrete_matrix()).unwrap();
    spec["shear_fracture_energy"] = serde_json::json!(0.0);
    let err = serde_json::from_value::<InterfaceParameters>(spec)
        .unwrap_err()
        .to_string();
    assert!(err.contains("shear_fracture_energy"), "{err}");
    let bad = serde_json::json!({ "parameters": InterfaceSpec::concrete_matrix(), "points": 9 });
    let err = serde_json::from_value::<SofteningInterface>(bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("points") && err.contains('9'), "{err}");
    // The plain spec itself carries no check: only its conversion does.
    let spec = InterfaceSpec {
        normal_stiffness: -1.0,
        ..InterfaceSpec::concrete_matrix()
    };
    round_trip(&spec);
}

/// The error's parameter name and value.
fn named(e: CohesionError) -> (&'static str, f64) {
    match e {
        CohesionError::Invalid(e) => (e.name, e.value),
        other => panic!("unexpected {other:?}"),
    }
}

fn same(got: (&'static str, f64), name: &str, value: f64) {
    assert_eq!(got.0, name);
    assert!(
        got.1 == value || (got.1.is_nan() && value.is_nan()),
        "{got:?}"
    );
}

#[test]
fn bad_beam_parameters_give_typed_errors() {
    same(
        named(BeamElasticity::new(f64::NAN, 1.0).unwrap_err()),
        "youngs_modulus",
        f64::NAN,
    );
    same(
        named(BeamElasticity::new(1.0, 0.0).unwrap_err()),
        "shear_modulus",
        0.0,
    );
    same(
        named(BeamElasticity::from_poisson(1.0, -1.0).unwrap_err()),
        "poisson_ratio",
        -1.0,
    );
    same(
        named(BeamSection::rectangular(-2.0, 1.0).unwrap_err()),
        "height",
        -2.0,
    );
    same(
        named(BeamSection::new(1.0, 1.0, f64::INFINITY, 1.0).unwrap_err()),
        "inertia",
        f64::INFINITY,
    );
    let e = BeamElasticity::new(1e10, 4e9).unwrap();
    same(
        named(BrittleBeamParameters::new(e, -0.03, 0.05).unwrap_err()),
        "max_strain",
        -0.03,
    );
    same(
        named(BrittleBeamParameters::new(e, 0.03, 0.0).unwrap_err()),
        "max_rotation",
        0.0,
    );
    same(
        named(DamageBeamParameters::new(e, 0.0, 0.2).unwrap_err()),
        "damage_strain",
        0.0,
    );
    same(
        named(DamageBeamParameters::new(e, 0.1, 0.1).unwrap_err()),
        "failure_strain",
        0.1,
    );
    same(
        named(
            BrittleBeamParameters::l_shape()
                .with_strength_factor(0.0)
                .unwrap_err(),
        ),
        "strength factor",
        0.0,
    );
    same(
        named(
            DamageBeamParameters::glued_nuts()
                .with_strength_factor(-0.5)
                .unwrap_err(),
        ),
        "strength factor",
        -0.5,
    );
}

#[test]
fn bad_interface_parameters_give_typed_errors() {
    let base = InterfaceSpec::concrete_matrix();
    let cases: Vec<(InterfaceSpec, &str, f64)> = vec![
        (
            InterfaceSpec {
                normal_stiffness: 0.0,
                ..base
            },
            "normal_stiffness",
            0.0,
        ),
        (
            InterfaceSpec {
                tangential_stiffness: -1.0,
                ..base
            },
            "tangential_stiffness",
            -1.0,
        ),
        (
            InterfaceSpec {
                tensile_strength: f64::NAN,
                ..base
            },
            "tensile_strength",
            f64::NAN,
        ),
        (
            InterfaceSpec {
                shear_strength: 0.0,
                ..base
            },
            "shear_strength",
            0.0,
        ),
        (
            InterfaceSpec {
                normal_fracture_energy: -5.0,
                ..base
            },
            "normal_fracture_energy",
            -5.0,
        ),
        (
            InterfaceSpec {
                shear_fracture_energy: f64::INFINITY,
                ..base
            },
            "shear_fracture_energy",
            f64::INFINITY,
        ),
        (
            InterfaceSpec {
                friction_angle: 1.6,
                ..base
            },
            "friction_angle",
            1.6,
        ),
        (
            InterfaceSpec {
                friction_angle: -0.1,
                ..base
            },
            "friction_angle",
            -0.1,
        ),
        (
            InterfaceSpec {
                cutoff_angle: 1.2,
                ..base
            },
            "cutoff_angle",
            1.2,
        ),
        (
            InterfaceSpec {
                dilatancy_angle: -0.01,
                ..base
            },
            "dilatancy_angle",
            -0.01,
        ),
        (
            InterfaceSpec {
                shear_strength: 1e5,
                ..base
            },
            "shear_strength",
            1e5,
        ),
    ];
    for (spec, name, value) in cases {
        same(
            named(InterfaceParameters::new(spec).unwrap_err()),
            name,
            value,
        );
    }
    let p = InterfaceParameters::concrete_matrix();
    same(
        named(p.with_strength_factor(-1.0).unwrap_err()),
        "strength factor",
        -1.0,
    );
    let m = SofteningInterface::new(p);
    same(named(m.with_points(1).unwrap_err()), "points", 1.0);
    same(
        named(InterfaceBond::new(&geometry(), &p, 9).unwrap_err()),
        "points",
        9.0,
    );
}

#[test]
fn bad_geometry_gives_typed_errors() {
    let beam = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let damage = DamageBeam::new(DamageBeamParameters::glued_nuts());
    let interface = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let g = geometry();
    // No shared edge.
    let flat = BondGeometry {
        edge: [DVec2::ZERO; 2],
        ..g
    };
    same(named(beam.bond(&flat).unwrap_err()), "edge length", 0.0);
    same(named(damage.bond(&flat).unwrap_err()), "edge length", 0.0);
    same(
        named(interface.bond(&flat).unwrap_err()),
        "edge length",
        0.0,
    );
    // Zero thickness.
    let thin = BondGeometry {
        thickness: 0.0,
        ..g
    };
    same(named(beam.bond(&thin).unwrap_err()), "thickness", 0.0);
    same(named(interface.bond(&thin).unwrap_err()), "thickness", 0.0);
    // Coincident centres.
    let same_place = BondGeometry {
        centres: [DVec2::ZERO; 2],
        ..g
    };
    same(
        named(beam.bond(&same_place).unwrap_err()),
        "beam length",
        0.0,
    );
    assert!(interface.bond(&same_place).is_err());
    // Centres on one side of the edge.
    let one_side = BondGeometry {
        centres: [DVec2::ZERO, DVec2::new(0.3, 0.0)],
        ..g
    };
    assert_eq!(named(interface.bond(&one_side).unwrap_err()).0, "edge");
    // Non-finite angles.
    let spun = BondGeometry {
        angles: [f64::NAN, 0.0],
        ..g
    };
    assert_eq!(named(beam.bond(&spun).unwrap_err()).0, "angles");
    assert_eq!(named(interface.bond(&spun).unwrap_err()).0, "angles");
}

#[test]
fn non_finite_kinematics_do_not_panic() {
    // A blown-up simulation must not panic inside a bond (it reports NaN forces and the
    // simulation detects the instability).
    let g = geometry();
    let k = BondKinematics {
        position: [DVec2::ZERO, DVec2::new(f64::NAN, 0.0)],
        angle: [f64::INFINITY, 0.0],
        dt: 1.0,
        ..Default::default()
    };
    let m = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let _ = m.bond_force(&mut m.bond(&g).unwrap(), &k);
    let m = DamageBeam::new(DamageBeamParameters::glued_nuts());
    let mut b = m.bond(&g).unwrap();
    let _ = m.bond_force(&mut b, &k);
    assert_eq!(
        b.damage(),
        0.0,
        "a NaN strain leaves the damage history alone"
    );
    let m = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let mut b = m.bond(&g).unwrap();
    let _ = m.bond_force(&mut b, &k);
    let _ = m.tangent_stiffness(&b, &k);
}
