//! Fuzzing the serde readers of dem-mesh (the shared harness is
//! `dem-geom/tests/common/fuzz.rs`): random bytes, edited JSON and JSON with one field
//! replaced give an error or a valid value, never a panic.
//!
//! A specimen read must be consistent (valid cells, adjacency pairs `i < j < n`, group
//! members in range, a positive length scale); an outline a positive finite area. The
//! generator settings (`RandomLattice`, `HexagonPacking`, `Porosity`) are plain data whose
//! `validate` runs when they are used: read values must either be refused by `validate` and
//! by their use, or pass `validate` and build a consistent specimen or an error.

#[path = "../../dem-geom/tests/common/fuzz.rs"]
mod fuzz;

use dem_mesh::{HexagonPacking, Outline, Porosity, RandomLattice, Specimen, glam::DVec2, porous};
use proptest::prelude::*;

fn valid_specimen(s: &Specimen) -> Result<(), String> {
    let n = s.len();
    if !(s.length_scale().is_finite() && s.length_scale() > 0.0) {
        return Err(format!("length scale {}", s.length_scale()));
    }
    for (k, c) in s.cells().iter().enumerate() {
        let p = &c.polygon;
        if !(p.area().is_finite() && p.area() > 0.0 && c.centroid.is_finite()) {
            return Err(format!(
                "cell {k}: area {}, centroid {}",
                p.area(),
                c.centroid
            ));
        }
    }
    for e in s.adjacency() {
        let [i, j] = e.pair;
        if !(i < j && (j as usize) < n) {
            return Err(format!("adjacency pair {:?} of {n} cells", e.pair));
        }
    }
    for (name, ids) in s.groups().iter() {
        if let Some(bad) = ids.iter().find(|&&i| i as usize >= n) {
            return Err(format!("group {name} names cell {bad} of {n}"));
        }
    }
    // What readers of a specimen call must not panic.
    let _ = (s.total_area(), s.aabb(), s.nearest(DVec2::ZERO));
    valid_outline(s.outline())
}

fn valid_outline(o: &Outline) -> Result<(), String> {
    if !(o.area().is_finite() && o.area() > 0.0) {
        return Err(format!("outline area {}", o.area()));
    }
    let b = o.aabb();
    if !(b.min.is_finite() && b.max.is_finite()) {
        return Err(format!("outline box {b:?}"));
    }
    let _ = o.contains(DVec2::ZERO);
    Ok(())
}

/// A setting `validate` refuses must be refused by its use too (an accepted setting may
/// still be refused for the scene, e.g. a spacing larger than the outline).
fn agree<T>(
    checked: Result<(), dem_mesh::MeshError>,
    built: Result<T, dem_mesh::MeshError>,
) -> Result<Option<T>, String> {
    match (checked, built) {
        (Ok(()), Ok(t)) => Ok(Some(t)),
        (Err(_), Err(_)) => Ok(None),
        (Ok(()), Err(_)) => Ok(None),
        (Err(e), Ok(_)) => Err(format!("validate refuses ({e}), use accepts")),
    }
}

fn small_outline() -> Outline {
    Outline::rectangle(DVec2::ZERO, DVec2::new(0.04, 0.03)).unwrap()
}

fn usable_lattice(l: &RandomLattice) -> Result<(), String> {
    // Only spacings that give a small specimen are built (a valid setting may ask for up
    // to MAX_GRID_CELLS cells, too slow for a fuzz case).
    if l.validate().is_ok() && l.spacing < 0.004 {
        return Ok(());
    }
    if let Some(s) = agree(l.validate(), l.build(&small_outline()))? {
        valid_specimen(&s)?;
    }
    Ok(())
}

fn usable_hexagons(h: &HexagonPacking) -> Result<(), String> {
    if h.validate().is_ok() && h.count() > 400 {
        return Ok(());
    }
    if let Some(s) = agree(h.validate(), h.build())? {
        valid_specimen(&s)?;
    }
    Ok(())
}

fn usable_porosity(p: &Porosity) -> Result<(), String> {
    let dense = RandomLattice::new(0.01, 1.0, 3)
        .unwrap()
        .build(&small_outline())
        .unwrap();
    if let Some(packing) = agree(p.validate(), porous(&dense, p))? {
        valid_specimen(&packing.specimen)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn specimen_reader(case in fuzz::case()) {
        let s = fuzz::samples(&[
            RandomLattice::new(0.01, 1.0, 7).unwrap().build(&small_outline()).unwrap(),
            dem_mesh::hexagon_packing(2, 2, 0.01, 0.0).unwrap(),
        ]);
        fuzz::fuzz::<Specimen>(&s, &case, valid_specimen)?;
    }

    #[test]
    fn outline_reader(case in fuzz::case()) {
        let o = fuzz::samples(&[
            small_outline(),
            Outline::l_shape(DVec2::ZERO, DVec2::splat(0.5), DVec2::splat(0.25), dem_mesh::Quadrant::LowerRight).unwrap(),
            Outline::polygon(&[DVec2::ZERO, DVec2::X, DVec2::new(0.5, 1.0)]).unwrap(),
        ]);
        fuzz::fuzz::<Outline>(&o, &case, valid_outline)?;
    }

    #[test]
    fn generator_setting_readers(case in fuzz::case()) {
        let l = fuzz::samples(&[RandomLattice::new(0.01, 1.0, 7).unwrap()]);
        fuzz::fuzz::<RandomLattice>(&l, &case, usable_lattice)?;
        let h = fuzz::samples(&[HexagonPacking::new(3, 4, 0.01, 1e-4)]);
        fuzz::fuzz::<HexagonPacking>(&h, &case, usable_hexagons)?;
        let p = fuzz::samples(&[Porosity::paper(5)]);
        fuzz::fuzz::<Porosity>(&p, &case, usable_porosity)?;
    }
}
