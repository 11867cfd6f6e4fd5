//! The random lattice tiles its outline exactly with valid convex cells.

mod common;

use common::{cross, inside, l_shapes, verts};
use dem_mesh::glam::DVec2;
use dem_mesh::{Outline, RandomLattice, Specimen};
use proptest::prelude::*;

const JITTERS: [f64; 4] = [0.0, 0.35, 0.8, 1.0];

fn total_area(s: &Specimen) -> f64 {
    s.cells().iter().map(|c| c.polygon.area()).sum()
}

fn assert_tiles(s: &Specimen, outline: &Outline, what: &str) {
    let a = total_area(s);
    assert!(
        (a - outline.area()).abs() <= 1e-10 * outline.area(),
        "{what}: cells cover {a}, outline {}",
        outline.area()
    );
}

/// Every cell is strictly convex and counter-clockwise, lies in the outline, and unsplit
/// cells hold their seed; of the pieces of a split cell at least one holds the seed.
fn assert_cells_valid(s: &Specimen, outline: &Outline, spacing: f64, what: &str) {
    let tol = 1e-9 * spacing;
    for (i, c) in s.cells().iter().enumerate() {
        let v = verts(c);
        let n = v.len();
        assert!(n >= 3, "{what}: cell {i}");
        // Strictly convex up to the round-off of the coordinates: a turn is the cross
        // product of two edges, each known to within 2ε·|x| per end, so its error is
        // below 4ε·|x|·(|a| + |b|). (A cell can carry an edge far shorter than the
        // spacing — 8e-7 of it was seen — whose direction is round-off; a reflex vertex
        // turns by far more.)
        let scale = v.iter().map(|p| p.abs().max_element()).fold(0.0, f64::max);
        for k in 0..n {
            let (a, b) = (v[(k + 1) % n] - v[k], v[(k + 2) % n] - v[(k + 1) % n]);
            let turn = cross(a, b);
            let roundoff = 4.0 * f64::EPSILON * scale * (a.length() + b.length());
            assert!(
                turn > -roundoff,
                "{what}: cell {i} not convex at {k}: turn {turn:e}"
            );
        }
        for p in &v {
            assert!(
                outline.contains(*p) || outline.distance_to_boundary(*p) <= tol,
                "{what}: vertex {p} of cell {i} outside the outline"
            );
        }
        if !c.split {
            assert!(inside(&v, c.seed, tol), "{what}: cell {i} misses its seed");
        } else {
            let holds = s
                .cells()
                .iter()
                .filter(|d| d.split && d.seed == c.seed)
                .any(|d| inside(&verts(d), c.seed, tol));
            assert!(holds, "{what}: no piece of split cell {i} holds its seed");
        }
    }
}

#[test]
fn cells_tile_rectangles_exactly() {
    let outlines = [
        // Grid-aligned, and neither side a multiple of the spacing, away from the origin.
        Outline::rectangle(DVec2::ZERO, DVec2::new(0.1, 0.16)).unwrap(),
        Outline::rectangle(DVec2::new(3.2, -1.7), DVec2::new(3.2731, -1.5893)).unwrap(),
    ];
    for outline in &outlines {
        for seed in 0..4 {
            for jitter in JITTERS {
                let s = RandomLattice::new(0.01, jitter, seed)
                    .unwrap()
                    .build(outline)
                    .unwrap();
                let what = format!("rectangle seed {seed} jitter {jitter}");
                assert_tiles(&s, outline, &what);
                assert_cells_valid(&s, outline, 0.01, &what);
                assert!(s.cells().iter().all(|c| !c.split), "{what}");
            }
        }
    }
}

#[test]
fn cells_tile_l_shapes_exactly() {
    for (q, outline) in l_shapes().iter().enumerate() {
        for seed in 0..6 {
            for jitter in JITTERS {
                let (s, stats) = RandomLattice::new(0.0093, jitter, seed)
                    .unwrap()
                    .build_with_stats(outline)
                    .unwrap();
                let what = format!("L {q} seed {seed} jitter {jitter}");
                assert_tiles(&s, outline, &what);
                assert_cells_valid(&s, outline, 0.0093, &what);
                assert_eq!(stats.dropped_pieces, 0, "{what}");
                assert_eq!(stats.particles, s.len(), "{what}");
            }
        }
    }
}

#[test]
fn the_reentrant_corner_is_shared_by_convex_pieces() {
    // No particle may cover the corner with a reflex angle: at least two particles meet at
    // the corner, and together they fill the 270° of the L there.
    let corner = DVec2::new(0.0537, 0.0951);
    for outline in l_shapes() {
        for seed in 0..6 {
            let s = RandomLattice::new(0.0093, 1.0, seed)
                .unwrap()
                .build(&outline)
                .unwrap();
            let tol = 1e-9 * 0.0093;
            let mut angle = 0.0;
            let mut meeting = 0;
            for c in s.cells() {
                let v = verts(c);
                if common::boundary_distance(&v, corner) > tol {
                    continue;
                }
                meeting += 1;
                // Interior angle at the corner: 180° on an edge, the vertex angle otherwise.
                let n = v.len();
                angle += match (0..n).find(|&k| (v[k] - corner).length() <= tol) {
                    Some(k) => {
                        let a = v[(k + n - 1) % n] - v[k];
                        let b = v[(k + 1) % n] - v[k];
                        cross(b, a)
                            .atan2(b.dot(a))
                            .rem_euclid(std::f64::consts::TAU)
                    }
                    None => std::f64::consts::PI,
                };
            }
            assert!(
                meeting >= 2,
                "seed {seed}: {meeting} particles at the corner"
            );
            assert!(
                (angle - 1.5 * std::f64::consts::PI).abs() < 1e-9,
                "seed {seed}: angles at the corner sum to {angle}"
            );
        }
    }
}

#[test]
fn no_slivers_are_left() {
    let spacing = 0.0093;
    for outline in l_shapes() {
        for seed in 0..20 {
            let lattice = RandomLattice::new(spacing, 1.0, seed).unwrap();
            let (s, stats) = lattice.build_with_stats(&outline).unwrap();
            assert_eq!(stats.kept_slivers, 0, "seed {seed}");
            let limit = lattice.sliver_fraction * spacing * spacing;
            for c in s.cells().iter().filter(|c| c.split) {
                assert!(
                    c.polygon.area() >= limit,
                    "seed {seed}: split piece below limit"
                );
            }
        }
    }
}

#[test]
fn a_polygon_outline_is_tiled() {
    let comb = Outline::polygon(&[
        DVec2::new(0.0, 0.0),
        DVec2::new(0.15, 0.0),
        DVec2::new(0.15, 0.09),
        DVec2::new(0.12, 0.09),
        DVec2::new(0.12, 0.03),
        DVec2::new(0.09, 0.03),
        DVec2::new(0.09, 0.09),
        DVec2::new(0.06, 0.09),
        DVec2::new(0.06, 0.03),
        DVec2::new(0.03, 0.03),
        DVec2::new(0.03, 0.09),
        DVec2::new(0.0, 0.09),
    ])
    .unwrap();
    let star: Vec<DVec2> = (0..10)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 5.0;
            let r = if k % 2 == 0 { 0.1 } else { 0.045 };
            DVec2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let star = Outline::polygon(&star).unwrap();
    for outline in [&comb, &star] {
        for seed in 0..4 {
            for jitter in JITTERS {
                let s = RandomLattice::new(0.0071, jitter, seed)
                    .unwrap()
                    .build(outline)
                    .unwrap();
                let what = format!("polygon seed {seed} jitter {jitter}");
                assert_tiles(&s, outline, &what);
                assert_cells_valid(&s, outline, 0.0071, &what);
            }
        }
    }
}

#[test]
fn the_biaxial_specimen_has_about_2500_cells() {
    // Section 5.5: 40 cm × 64 cm, about 2500 particles; the count is about area / spacing².
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.40, 0.64)).unwrap();
    let expected = 0.256 / (0.0101 * 0.0101);
    for seed in 0..3 {
        let s = RandomLattice::new(0.0101, 1.0, seed)
            .unwrap()
            .build(&outline)
            .unwrap();
        let n = s.len() as f64;
        assert!((n - expected).abs() < 0.02 * expected, "{n} vs {expected}");
        assert_tiles(&s, &outline, "biaxial");
    }
    // A regular grid on a grid-aligned rectangle: exactly the squares.
    let s = RandomLattice::new(0.01, 0.0, 0)
        .unwrap()
        .build(&Outline::rectangle(DVec2::ZERO, DVec2::new(0.4, 0.64)).unwrap())
        .unwrap();
    assert_eq!(s.len(), 40 * 64);
    assert!(
        s.cells()
            .iter()
            .all(|c| c.polygon.vertex_count() == 4 && (c.polygon.area() - 1e-4).abs() < 1e-17)
    );
}

#[test]
fn bad_parameters_are_typed_errors() {
    use dem_mesh::MeshError;
    let o = Outline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    for (spacing, jitter, name) in [
        (0.0, 0.5, "spacing"),
        (f64::NAN, 0.5, "spacing"),
        (0.1, f64::NAN, "jitter"),
        (0.1, 1.01, "jitter"),
    ] {
        let l = RandomLattice {
            spacing,
            jitter,
            seed: 0,
            sliver_fraction: 0.05,
        };
        match l.build(&o) {
            Err(MeshError::Invalid(e)) => assert_eq!(e.name, name),
            other => panic!("{other:?}"),
        }
    }
    let tiny = RandomLattice::new(1e-5, 0.5, 0).unwrap();
    assert!(matches!(
        tiny.build(&o),
        Err(MeshError::TooManyCells { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn random_rectangles_and_l_shapes_tile(
        w in 0.02..0.12f64, h in 0.02..0.12f64,
        cx in 0.2..0.8f64, cy in 0.2..0.8f64,
        q in 0usize..4, jitter in 0.0..=1.0f64, seed in any::<u64>(), spacing in 0.006..0.015f64,
    ) {
        use dem_mesh::Quadrant;
        let quadrant = [Quadrant::UpperRight, Quadrant::UpperLeft, Quadrant::LowerLeft,
                        Quadrant::LowerRight][q];
        let min = DVec2::new(-0.3, 0.7);
        let max = min + DVec2::new(w, h);
        let corner = min + DVec2::new(cx * w, cy * h);
        for outline in [Outline::rectangle(min, max).unwrap(),
                        Outline::l_shape(min, max, corner, quadrant).unwrap()] {
            let s = RandomLattice::new(spacing, jitter, seed).unwrap().build(&outline).unwrap();
            let a = total_area(&s);
            prop_assert!((a - outline.area()).abs() <= 1e-10 * outline.area());
            assert_cells_valid(&s, &outline, spacing, "proptest");
        }
    }
}

/// The case that once failed the strict check: an L-shape whose clipping leaves a cell
/// with an edge of 8e-7 of the spacing; convex up to round-off, and tiling.
#[test]
fn a_cell_with_a_sliver_edge_is_convex_up_to_round_off() {
    use dem_mesh::Quadrant;
    let (w, h, cx, cy) = (
        0.118_291_070_404_106_04,
        0.045_930_158_647_651_945,
        0.2,
        0.384_774_524_149_695_26,
    );
    let min = DVec2::new(-0.3, 0.7);
    let max = min + DVec2::new(w, h);
    let corner = min + DVec2::new(cx * w, cy * h);
    let spacing = 0.006_885_722_922_275_848;
    for outline in [
        Outline::rectangle(min, max).unwrap(),
        Outline::l_shape(min, max, corner, Quadrant::UpperLeft).unwrap(),
    ] {
        let s = RandomLattice::new(spacing, 0.482_326_878_826_207_8, 17_520_597_572_620_550_794)
            .unwrap()
            .build(&outline)
            .unwrap();
        assert!((total_area(&s) - outline.area()).abs() <= 1e-10 * outline.area());
        assert_cells_valid(&s, &outline, spacing, "sliver");
    }
}
