//! Porous packings: shrunk by factor², rotated, centroids unchanged, no overlaps.

mod common;

use dem_mesh::dem_geom::overlap;
use dem_mesh::glam::DVec2;
use dem_mesh::{Outline, Porosity, RandomLattice, Specimen, porous};

fn dense() -> Specimen {
    let o = Outline::rectangle(DVec2::ZERO, DVec2::new(0.12, 0.1)).unwrap();
    RandomLattice::new(0.01, 1.0, 8).unwrap().build(&o).unwrap()
}

#[test]
fn areas_scale_with_the_square_of_the_factor() {
    let dense = dense();
    for porosity in [
        Porosity::paper(1),
        Porosity::new(0.3, 0.6, 0.4, 2).unwrap(),
        Porosity {
            contained: false,
            ..Porosity::paper(3)
        },
    ] {
        let p = porous(&dense, &porosity).unwrap();
        assert_eq!(p.specimen.len(), dense.len());
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (i, (a, b)) in dense.cells().iter().zip(p.specimen.cells()).enumerate() {
            let k = p.scales[i];
            assert!((porosity.min_scale..=porosity.max_scale).contains(&k));
            lo = lo.min(k);
            hi = hi.max(k);
            let want = k * k * a.polygon.area();
            assert!((b.polygon.area() - want).abs() < 1e-12 * want, "{i}");
            assert!(
                (b.polygon.polar_moment() - k.powi(4) * a.polygon.polar_moment()).abs()
                    < 1e-12 * b.polygon.polar_moment()
            );
            assert_eq!(a.centroid, b.centroid);
            assert_eq!(a.seed, b.seed);
            assert!(p.angles[i].abs() <= porosity.max_rotation);
            // The shape is the rotated, scaled original: the same vertex distances × k.
            let mut da: Vec<f64> = a
                .polygon
                .vertices()
                .iter()
                .map(|v| v.length() * k)
                .collect();
            let mut db: Vec<f64> = b.polygon.vertices().iter().map(|v| v.length()).collect();
            da.sort_by(f64::total_cmp);
            db.sort_by(f64::total_cmp);
            for (x, y) in da.iter().zip(&db) {
                assert!((x - y).abs() < 1e-12 * a.polygon.bounding_radius());
            }
        }
        // The draws spread over the range.
        let span = porosity.max_scale - porosity.min_scale;
        assert!(lo < porosity.min_scale + 0.1 * span && hi > porosity.max_scale - 0.1 * span);
        // Groups are kept, shared edges are gone.
        assert_eq!(p.specimen.groups(), dense.groups());
        assert!(p.specimen.adjacency().is_empty());
    }
}

#[test]
fn contained_particles_do_not_overlap() {
    let dense = dense();
    let p = porous(&dense, &Porosity::paper(4)).unwrap();
    let cells = p.specimen.cells();
    for i in 0..cells.len() {
        // Inside its own dense cell.
        let own = common::verts(&dense.cells()[i]);
        for v in cells[i].world_vertices() {
            assert!(common::inside(&own, v, 1e-12));
        }
        for j in i + 1..cells.len() {
            let o = overlap(
                &cells[i].polygon,
                &cells[i].pose(),
                &cells[j].polygon,
                &cells[j].pose(),
            );
            assert!(o.is_none_or(|o| o.area == 0.0), "{i} and {j} overlap");
        }
    }
    // Most particles really are rotated, over the whole range.
    assert!(p.unrotated * 10 < cells.len());
    let mean = p.angles.iter().map(|a| a.abs()).sum::<f64>() / p.angles.len() as f64;
    assert!(mean > 1.0, "mean |angle| {mean}");
}

#[test]
fn bad_porosities_are_rejected() {
    let dense = dense();
    for p in [
        Porosity {
            min_scale: 0.0,
            ..Porosity::paper(1)
        },
        Porosity {
            max_scale: 1.2,
            ..Porosity::paper(1)
        },
        Porosity {
            min_scale: 0.8,
            max_scale: 0.7,
            ..Porosity::paper(1)
        },
        Porosity {
            max_rotation: -1.0,
            ..Porosity::paper(1)
        },
    ] {
        assert!(porous(&dense, &p).is_err(), "{p:?}");
    }
}

/// The covered fraction of a porous packing is what the porous biaxial example sizes its
/// pouring column by: with k uniform in [a, b] and drawn independently of the cell, the
/// shrunk area Σ k²·A over the dense area Σ A has the mean E[k²] = (a² + ab + b²)/3 and the
/// standard deviation sd(k²)·√(Σ A²)/Σ A, sd(k²)² = E[k⁴] − E[k²]², E[k⁴] = (b⁵ − a⁵)/(5(b − a)).
/// The mean of k itself is (a + b)/2 with the standard deviation (b − a)/√(12 n). Both are
/// checked within four standard deviations (a false alarm once in ~16 000 seeds; the seeds
/// are fixed, so the test is deterministic), for both readings of the paper's 30–60 %.
#[test]
fn covered_fraction_is_the_mean_square_scale() {
    let o = Outline::rectangle(DVec2::ZERO, DVec2::new(0.4, 0.4)).unwrap();
    let dense = RandomLattice::new(0.01, 1.0, 21)
        .unwrap()
        .build(&o)
        .unwrap();
    let areas: Vec<f64> = dense.cells().iter().map(|c| c.polygon.area()).collect();
    let total: f64 = areas.iter().sum();
    let squares: f64 = areas.iter().map(|a| a * a).sum();
    let n = areas.len() as f64;
    assert!(n > 1500.0);
    for porosity in [
        Porosity::paper(31),
        Porosity::new(0.3, 0.6, 0.5, 32).unwrap(),
    ] {
        let (a, b) = (porosity.min_scale, porosity.max_scale);
        let p = porous(&dense, &porosity).unwrap();
        let mean_k2 = (a * a + a * b + b * b) / 3.0;
        let mean_k4 = (b.powi(5) - a.powi(5)) / (5.0 * (b - a));
        let sd = (mean_k4 - mean_k2 * mean_k2).sqrt() * squares.sqrt() / total;
        let covered = p.specimen.total_area() / total;
        assert!(
            (covered - mean_k2).abs() < 4.0 * sd,
            "covered {covered}, expected {mean_k2} ± {sd}"
        );
        let mean_k = p.scales.iter().sum::<f64>() / n;
        let sd_k = (b - a) / (12.0 * n).sqrt();
        assert!(
            (mean_k - 0.5 * (a + b)).abs() < 4.0 * sd_k,
            "mean k {mean_k}, expected {} ± {sd_k}",
            0.5 * (a + b)
        );
    }
}

/// The same seed gives the same packing, another seed another one.
#[test]
fn the_seed_decides_the_draws() {
    let dense = dense();
    let a = porous(&dense, &Porosity::paper(9)).unwrap();
    let b = porous(&dense, &Porosity::paper(9)).unwrap();
    let c = porous(&dense, &Porosity::paper(10)).unwrap();
    assert_eq!(a, b);
    assert!(a.scales.iter().zip(&c.scales).all(|(x, y)| x != y));
}
