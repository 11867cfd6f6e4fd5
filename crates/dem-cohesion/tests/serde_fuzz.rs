//! Fuzzing the serde readers of dem-cohesion (the shared harness is
//! `dem-geom/tests/common/fuzz.rs`): random bytes, edited JSON and JSON with one field
//! replaced give an error or a valid value, never a panic.
//!
//! Validity of the parameter types is checked on their accessors against the documented
//! ranges and by building them again through their checked constructors. The bonds (what a
//! checkpoint holds) are checked where they are used: a bond that is read must give a
//! finite response, without panicking, when its model evaluates it at the sample's rest
//! geometry and slightly moved from it.

#[path = "../../dem-geom/tests/common/fuzz.rs"]
mod fuzz;

use dem_cohesion::glam::DVec2;
use dem_cohesion::{
    BeamElasticity, BeamSection, BondGeometry, BondKinematics, BondResponse, BrittleBeam,
    BrittleBeamBond, BrittleBeamParameters, CohesionModel, DamageBeam, DamageBeamBond,
    DamageBeamParameters, InterfaceBond, InterfaceParameters, InterfaceSpec, SofteningInterface,
};
use proptest::prelude::*;

fn positive(name: &str, x: f64) -> Result<(), String> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} = {x}"))
    }
}

fn rebuilt<T, E: std::fmt::Display>(what: &str, r: Result<T, E>) -> Result<(), String> {
    r.map(|_| ())
        .map_err(|e| format!("{what}: its checked constructor refuses it: {e}"))
}

fn valid_elasticity(e: &BeamElasticity) -> Result<(), String> {
    positive("youngs_modulus", e.youngs_modulus())?;
    positive("shear_modulus", e.shear_modulus())?;
    rebuilt(
        "elasticity",
        BeamElasticity::new(e.youngs_modulus(), e.shear_modulus()),
    )
}

fn valid_section(s: &BeamSection) -> Result<(), String> {
    positive("height", s.height())?;
    positive("area", s.area())?;
    positive("inertia", s.inertia())?;
    positive("shear_area", s.shear_area())
}

fn valid_brittle(p: &BrittleBeamParameters) -> Result<(), String> {
    valid_elasticity(&p.elasticity())?;
    positive("max_strain", p.max_strain())?;
    positive("max_rotation", p.max_rotation())?;
    rebuilt(
        "brittle",
        BrittleBeamParameters::new(p.elasticity(), p.max_strain(), p.max_rotation()),
    )
}

fn valid_damage(p: &DamageBeamParameters) -> Result<(), String> {
    valid_elasticity(&p.elasticity())?;
    positive("damage_strain", p.damage_strain())?;
    if !(p.failure_strain().is_finite() && p.failure_strain() > p.damage_strain()) {
        return Err(format!(
            "failure_strain {} against damage_strain {}",
            p.failure_strain(),
            p.damage_strain()
        ));
    }
    rebuilt(
        "damage",
        DamageBeamParameters::new(p.elasticity(), p.damage_strain(), p.failure_strain()),
    )
}

fn valid_interface(p: &InterfaceParameters) -> Result<(), String> {
    rebuilt("interface", InterfaceParameters::new(p.spec()))
}

fn finite_response(r: &BondResponse) -> Result<(), String> {
    fuzz::finite(
        "bond response",
        &[
            r.force_on_j.x,
            r.force_on_j.y,
            r.torque[0],
            r.torque[1],
            r.energy,
            r.dissipation_power,
        ],
    )
}

/// The geometry the bond samples are made on: two unit squares side by side.
fn geometry() -> BondGeometry {
    BondGeometry {
        centres: [DVec2::ZERO, DVec2::X],
        angles: [0.0, 0.0],
        edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)],
        thickness: 1.0,
    }
}

/// Evaluates a read bond at rest and slightly moved: finite, no panic.
fn usable_bond<M: CohesionModel>(model: &M, bond: &M::Bond) -> Result<(), String>
where
    M::Bond: Clone,
{
    let rest = BondKinematics::at_rest(&geometry());
    let moved = BondKinematics {
        position: [DVec2::ZERO, DVec2::new(1.0 + 1e-4, 2e-5)],
        angle: [1e-4, -2e-4],
        ..rest
    };
    for k in [rest, moved] {
        let mut b = bond.clone();
        finite_response(&model.bond_force(&mut b, &k))?;
    }
    Ok(())
}

fn brittle_model() -> BrittleBeam {
    BrittleBeam::new(BrittleBeamParameters::l_shape())
}

fn damage_model() -> DamageBeam {
    DamageBeam::new(DamageBeamParameters::glued_nuts())
}

fn interface_model() -> SofteningInterface {
    SofteningInterface::new(InterfaceParameters::concrete_matrix())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn beam_parameter_readers(case in fuzz::case()) {
        let e = fuzz::samples(&[BeamElasticity::from_poisson(1e10, 0.2).unwrap()]);
        fuzz::fuzz::<BeamElasticity>(&e, &case, valid_elasticity)?;
        let s = fuzz::samples(&[BeamSection::rectangular(0.01, 0.02).unwrap()]);
        fuzz::fuzz::<BeamSection>(&s, &case, valid_section)?;
        let b = fuzz::samples(&[BrittleBeamParameters::l_shape()]);
        fuzz::fuzz::<BrittleBeamParameters>(&b, &case, valid_brittle)?;
        let d = fuzz::samples(&[DamageBeamParameters::glued_nuts()]);
        fuzz::fuzz::<DamageBeamParameters>(&d, &case, valid_damage)?;
    }

    #[test]
    fn model_readers(case in fuzz::case()) {
        let b = fuzz::samples(&[brittle_model()]);
        fuzz::fuzz::<BrittleBeam>(&b, &case, |m| valid_brittle(&m.parameters()))?;
        let d = fuzz::samples(&[damage_model()]);
        fuzz::fuzz::<DamageBeam>(&d, &case, |m| valid_damage(&m.parameters()))?;
        let i = fuzz::samples(&[interface_model(), interface_model().with_points(7).unwrap()]);
        fuzz::fuzz::<SofteningInterface>(&i, &case, |m| {
            valid_interface(&m.parameters())?;
            if !(3..=8).contains(&m.points()) {
                return Err(format!("{} points", m.points()));
            }
            Ok(())
        })?;
    }

    #[test]
    fn interface_parameter_readers(case in fuzz::case()) {
        let p = fuzz::samples(&[InterfaceParameters::concrete_matrix()]);
        fuzz::fuzz::<InterfaceParameters>(&p, &case, valid_interface)?;
        // The plain spec carries no check of its own (documented): only no panic.
        let s = fuzz::samples(&[InterfaceSpec::concrete_matrix()]);
        fuzz::fuzz::<InterfaceSpec>(&s, &case, |_| Ok(()))?;
    }

    #[test]
    fn brittle_beam_bond_reader(case in fuzz::case()) {
        let m = brittle_model();
        let b = fuzz::samples(&[m.bond(&geometry()).unwrap()]);
        fuzz::fuzz::<BrittleBeamBond>(&b, &case, |bond| usable_bond(&m, bond))?;
    }

    #[test]
    fn damage_beam_bond_reader(case in fuzz::case()) {
        let m = damage_model();
        let d = fuzz::samples(&[damaged_bond(&m)]);
        fuzz::fuzz::<DamageBeamBond>(&d, &case, |bond| usable_bond(&m, bond))?;
    }

    #[test]
    fn interface_bond_reader(case in fuzz::case()) {
        let m = interface_model();
        let s = fuzz::samples(&[softened_interface(&m)]);
        fuzz::fuzz::<InterfaceBond>(&s, &case, |bond| usable_bond(&m, bond))?;
    }
}

/// An interface bond opened and sheared past its strength: softened at every point.
fn softened_interface(m: &SofteningInterface) -> InterfaceBond {
    let mut bond = m.bond(&geometry()).unwrap();
    m.bond_force(
        &mut bond,
        &BondKinematics {
            position: [DVec2::ZERO, DVec2::new(1.0 + 1e-5, 1e-5)],
            ..BondKinematics::at_rest(&geometry())
        },
    );
    assert!(bond.point(0).unwrap().softening > 0.0);
    bond
}

/// A damage beam with some damage in its history.
fn damaged_bond(m: &DamageBeam) -> DamageBeamBond {
    let mut bond = m.bond(&geometry()).unwrap();
    m.bond_force(
        &mut bond,
        &BondKinematics {
            position: [DVec2::ZERO, DVec2::new(1.01, 0.0)],
            ..BondKinematics::at_rest(&geometry())
        },
    );
    assert!(bond.damage() > 0.0);
    bond
}

/// The bond's JSON with `beam.length` set to `length`, read back; `Err` if refused.
fn with_beam_length<T: serde::Serialize + serde::de::DeserializeOwned>(
    bond: &T,
    length: f64,
) -> Result<T, serde_json::Error> {
    let mut v = serde_json::to_value(bond).unwrap();
    v["beam"]["length"] = serde_json::json!(length);
    serde_json::from_value(v)
}

/// A beam length of 0 or −1 in a saved bond is refused or harmless (it used to be read
/// without complaint and give NaN forces).
#[test]
fn beam_bonds_with_a_bad_length_are_refused() {
    let brittle = brittle_model();
    let damage = damage_model();
    for length in [0.0, -1.0] {
        if let Ok(bond) = with_beam_length(&brittle.bond(&geometry()).unwrap(), length) {
            usable_bond(&brittle, &bond).unwrap();
        }
        if let Ok(bond) = with_beam_length(&damaged_bond(&damage), length) {
            usable_bond(&damage, &bond).unwrap();
        }
    }
}

/// Minimal reproducer: an interface bond whose stored constants disagree with its
/// parameters (here the tangent of the cutoff angle) is read without complaint and gives
/// non-finite forces.
#[test]
fn interface_bond_with_bad_constants_is_refused() {
    let m = interface_model();
    let mut v = serde_json::to_value(softened_interface(&m)).unwrap();
    v["constants"]["tan_gamma"] = serde_json::json!(1e300);
    if let Ok(bond) = serde_json::from_value::<InterfaceBond>(v) {
        usable_bond(&m, &bond).unwrap();
    }
}

/// An interface bond claiming more integration points than it holds is refused or
/// harmless.
#[test]
fn interface_bond_with_too_many_points_is_refused_or_harmless() {
    let m = interface_model();
    let bond = softened_interface(&m);
    for points in [0, 1, 2, 9, 1000] {
        let mut v = serde_json::to_value(&bond).unwrap();
        v["points"] = serde_json::json!(points);
        if let Ok(bond) = serde_json::from_value::<InterfaceBond>(v) {
            usable_bond(&m, &bond).unwrap();
        }
    }
}

/// The bond the fuzzer found: a rest angle of 4e223 rad, finite but beyond what a turn
/// can be told from round-off, gave NaN forces. It is refused, naming the angles.
#[test]
fn a_rest_angle_beyond_round_off_is_refused() {
    let json = r#"{"beam":{"angles":[4.431626601248627e+223,0.0],"axial":280000.0,"bending":[41374.57044673539,-5292.096219931269],"chord":[1.0,0.0],"height":1.0,"length":1.0,"shear_parameter":2.8799999999999994},"broken":false,"damage":0.8942769768457843,"dissipated":1.3771865443425086,"max_equivalent_strain":0.010000000000000009,"parameters":{"damage_strain":0.0011,"elasticity":{"shear_modulus":116666.66666666667,"youngs_modulus":280000.0},"failure_strain":0.23}}"#;
    let err = serde_json::from_str::<dem_cohesion::DamageBeamBond>(json).unwrap_err();
    assert!(err.to_string().contains("angles"), "{err}");
    // The same bond with a rest angle of 1e3 rad is read.
    let ok = json.replace("4.431626601248627e+223", "1000.0");
    assert!(serde_json::from_str::<dem_cohesion::DamageBeamBond>(&ok).is_ok());
}
