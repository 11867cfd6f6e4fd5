//! Fuzzing the serde readers of dem-contact (the shared harness is
//! `dem-geom/tests/common/fuzz.rs`): random bytes, edited JSON and JSON with one field
//! replaced give an error or a valid law, never a panic.
//!
//! Validity is checked on the accessors, against the documented ranges (stiffness finite
//! and > 0, damping and friction finite and ≥ 0), and by the law's own `validate`. The
//! neighbour-search [`Levels`] are checked where they are used: a list built with them
//! either refuses them or finds the pairs of a small scene.

#[path = "../../dem-geom/tests/common/fuzz.rs"]
mod fuzz;

use dem_contact::{
    Composite, ContactLaw, CoulombSpring, FengOwen, Frictionless, Levels, NeighbourList, NormalLaw,
    PlateFriction, TangentialLaw, TillemansHerrmann, ViscousCoulomb,
};
use dem_geom::glam::DVec2;
use proptest::prelude::*;

fn positive(name: &str, x: f64) -> Result<(), String> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} = {x}"))
    }
}

fn non_negative(name: &str, x: f64) -> Result<(), String> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(format!("{name} = {x}"))
    }
}

fn own_check(r: Result<(), dem_contact::InvalidValue>) -> Result<(), String> {
    r.map_err(|e| format!("its own validate says: {e}"))
}

fn valid_fo(l: &FengOwen) -> Result<(), String> {
    positive("stiffness", l.stiffness())?;
    non_negative("damping", l.damping())?;
    own_check(NormalLaw::validate(l))
}

fn valid_th(l: &TillemansHerrmann) -> Result<(), String> {
    positive("stiffness", l.stiffness())?;
    non_negative("damping", l.damping())?;
    own_check(NormalLaw::validate(l))
}

fn valid_vc(l: &ViscousCoulomb) -> Result<(), String> {
    non_negative("friction", l.friction())?;
    non_negative("damping", l.damping())?;
    own_check(TangentialLaw::validate(l))
}

fn valid_cs(l: &CoulombSpring) -> Result<(), String> {
    positive("stiffness", l.stiffness())?;
    non_negative("friction", l.friction())?;
    own_check(TangentialLaw::validate(l))
}

fn valid_plate(p: &PlateFriction) -> Result<(), String> {
    positive("stiffness", p.stiffness())?;
    non_negative("friction", p.friction())?;
    own_check(p.validate())
}

/// Levels accepted by the list find the one touching pair of three discs.
fn usable_levels(levels: &Levels) -> Result<(), String> {
    let Ok(mut list) = NeighbourList::with_levels(1e-3, *levels) else {
        return Ok(());
    };
    let centres = [DVec2::ZERO, DVec2::new(0.015, 0.0), DVec2::new(1.0, 1.0)];
    let radii = [0.01, 0.005, 0.02];
    list.rebuild(&centres, &radii)
        .map_err(|e| format!("accepted, then refused a plain scene: {e}"))?;
    if list.pairs() != [[0, 1]] {
        return Err(format!("pairs {:?}", list.pairs()));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn normal_law_readers(case in fuzz::case()) {
        let fo = fuzz::samples(&[FengOwen::new(1e10, 0.0).unwrap(), FengOwen::new(2e11, 2e3).unwrap()]);
        fuzz::fuzz::<FengOwen>(&fo, &case, valid_fo)?;
        let th = fuzz::samples(&[TillemansHerrmann::new(1e8, 1e3).unwrap()]);
        fuzz::fuzz::<TillemansHerrmann>(&th, &case, valid_th)?;
    }

    #[test]
    fn tangential_law_readers(case in fuzz::case()) {
        let vc = fuzz::samples(&[ViscousCoulomb::new(0.5, 1e3).unwrap()]);
        fuzz::fuzz::<ViscousCoulomb>(&vc, &case, valid_vc)?;
        let cs = fuzz::samples(&[CoulombSpring::new(2.9e6, 0.29).unwrap()]);
        fuzz::fuzz::<CoulombSpring>(&cs, &case, valid_cs)?;
        fuzz::fuzz::<Frictionless>(&fuzz::samples(&[Frictionless]), &case, |_| Ok(()))?;
    }

    #[test]
    fn composite_law_readers(case in fuzz::case()) {
        let a = fuzz::samples(&[Composite::new(
            FengOwen::new(1e10, 0.0).unwrap(),
            CoulombSpring::new(2.9e6, 0.29).unwrap(),
        )]);
        fuzz::fuzz::<Composite<FengOwen, CoulombSpring>>(&a, &case, |l| {
            valid_fo(&l.normal)?;
            valid_cs(&l.tangential)?;
            own_check(ContactLaw::validate(l))
        })?;
        let b = fuzz::samples(&[Composite::new(
            TillemansHerrmann::new(1e8, 1e3).unwrap(),
            ViscousCoulomb::new(0.5, 1e3).unwrap(),
        )]);
        fuzz::fuzz::<Composite<TillemansHerrmann, ViscousCoulomb>>(&b, &case, |l| {
            valid_th(&l.normal)?;
            valid_vc(&l.tangential)?;
            own_check(ContactLaw::validate(l))
        })?;
        let c = fuzz::samples(&[Composite::new(FengOwen::new(1e10, 1.0).unwrap(), Frictionless)]);
        fuzz::fuzz::<Composite<FengOwen, Frictionless>>(&c, &case, |l| valid_fo(&l.normal))?;
    }

    #[test]
    fn plate_and_levels_readers(case in fuzz::case()) {
        let plate = fuzz::samples(&[PlateFriction::new(8.4e8, 0.26).unwrap()]);
        fuzz::fuzz::<PlateFriction>(&plate, &case, valid_plate)?;
        let levels = fuzz::samples(&[Levels::Single, Levels::Multi { ratio: 2.0, max_levels: 4 }]);
        fuzz::fuzz::<Levels>(&levels, &case, usable_levels)?;
    }
}
