//! Outlines: validation, areas, containment, convex pieces.

mod common;

use dem_mesh::glam::DVec2;
use dem_mesh::{MeshError, Outline, OutlineShape, Quadrant};

fn signed_area(v: &[DVec2]) -> f64 {
    (0..v.len())
        .map(|k| common::cross(v[k], v[(k + 1) % v.len()]))
        .sum::<f64>()
        * 0.5
}

#[test]
fn l_shapes_remove_the_named_quadrant() {
    let (min, max, c) = (DVec2::ZERO, DVec2::new(0.5, 0.4), DVec2::new(0.3, 0.1));
    for (q, probe) in [
        (Quadrant::UpperRight, DVec2::new(0.4, 0.3)),
        (Quadrant::UpperLeft, DVec2::new(0.1, 0.3)),
        (Quadrant::LowerLeft, DVec2::new(0.1, 0.05)),
        (Quadrant::LowerRight, DVec2::new(0.4, 0.05)),
    ] {
        let l = Outline::l_shape(min, max, c, q).unwrap();
        assert!(!l.contains(probe), "{q:?}");
        assert!(l.contains(c));
        // Of the four outer corners only the removed quadrant's is outside.
        let corners = [min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y)];
        let outside: Vec<DVec2> = corners.into_iter().filter(|p| !l.contains(*p)).collect();
        assert_eq!(outside.len(), 1, "{q:?}");
        assert!((outside[0] - probe).length() < 0.25, "{q:?}");
        let w = if matches!(q, Quadrant::UpperRight | Quadrant::LowerRight) {
            max.x - c.x
        } else {
            c.x - min.x
        };
        let h = if matches!(q, Quadrant::UpperRight | Quadrant::UpperLeft) {
            max.y - c.y
        } else {
            c.y - min.y
        };
        assert!((l.area() - (0.2 - w * h)).abs() < 1e-15, "{q:?}");
        assert!((signed_area(l.vertices()) - l.area()).abs() < 1e-15);
        let pieces: f64 = l.convex_pieces().iter().map(|p| signed_area(p)).sum();
        assert!((pieces - l.area()).abs() < 1e-15);
        assert_eq!(l.aabb().min, min);
        assert_eq!(l.aabb().max, max);
    }
}

#[test]
fn polygons_are_normalised_and_validated() {
    // Clockwise, with a duplicate and a collinear vertex.
    let cw = [
        DVec2::new(0.0, 0.0),
        DVec2::new(0.0, 1.0),
        DVec2::new(0.0, 1.0),
        DVec2::new(2.0, 1.0),
        DVec2::new(2.0, 0.0),
        DVec2::new(1.0, 0.0),
    ];
    let p = Outline::polygon(&cw).unwrap();
    assert_eq!(p.vertices().len(), 4);
    assert!((p.area() - 2.0).abs() < 1e-15);
    assert!(signed_area(p.vertices()) > 0.0);
    assert!(matches!(p.shape(), OutlineShape::Polygon { vertices } if vertices.len() == 6));
    for bad in [
        vec![DVec2::ZERO, DVec2::X],
        vec![DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)],
        vec![
            DVec2::ZERO,
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ],
        vec![DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)],
        // The edge from vertex 1 crosses the closing edge from vertex 3.
        vec![
            DVec2::ZERO,
            DVec2::new(3.0, 0.0),
            DVec2::Y * 2.0,
            DVec2::new(1.0, 3.0),
        ],
        // Touches itself at a vertex.
        vec![
            DVec2::ZERO,
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 1.0),
        ],
    ] {
        assert!(
            matches!(
                Outline::polygon(&bad),
                Err(MeshError::InvalidOutline { .. })
            ),
            "{bad:?}"
        );
    }
}

/// Every outline is a simple polygon with the same boundary, area and box, and the
/// reasons of the errors name the vertex.
#[test]
fn outlines_are_simple_polygons() {
    let l = Outline::l_shape(
        DVec2::ZERO,
        DVec2::new(0.5, 0.4),
        DVec2::new(0.3, 0.1),
        Quadrant::LowerRight,
    )
    .unwrap();
    let p = l.as_simple_polygon();
    assert_eq!(p.vertices(), l.vertices());
    assert_eq!(p.area(), l.area());
    assert_eq!(p.aabb(), l.aabb());
    assert!((p.area() - (0.2 - 0.2 * 0.1)).abs() < 1e-15);
    let again = Outline::polygon(l.vertices()).unwrap();
    assert_eq!(again.vertices(), l.vertices());
    for probe in [
        DVec2::new(0.1, 0.05),
        DVec2::new(0.45, 0.05),
        DVec2::new(0.45, 0.3),
    ] {
        assert_eq!(again.contains(probe), l.contains(probe), "{probe:?}");
        assert_eq!(
            again.distance_to_boundary(probe),
            l.distance_to_boundary(probe)
        );
    }
    // A spike out along y = 1 and straight back.
    let spike = [
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 1.0),
        (6.0, 1.0),
        (4.0, 1.0),
        (4.0, 3.0),
    ]
    .map(|(x, y)| DVec2::new(x, y));
    assert_eq!(
        Outline::polygon(&spike),
        Err(MeshError::InvalidOutline {
            index: 3,
            reason: "the boundary folds back on itself"
        })
    );
    let crossed = [(0.0, 0.0), (3.0, 0.0), (0.0, 2.0), (1.0, 3.0)].map(|(x, y)| DVec2::new(x, y));
    assert_eq!(
        Outline::polygon(&crossed),
        Err(MeshError::InvalidOutline {
            index: 3,
            reason: "the polygon touches or crosses itself"
        })
    );
}

#[test]
fn rectangles_and_corners_are_validated() {
    assert!(Outline::rectangle(DVec2::ZERO, DVec2::new(1.0, 0.0)).is_err());
    assert!(Outline::rectangle(DVec2::new(f64::NAN, 0.0), DVec2::ONE).is_err());
    let e = Outline::l_shape(
        DVec2::ZERO,
        DVec2::ONE,
        DVec2::new(0.0, 0.5),
        Quadrant::UpperLeft,
    )
    .unwrap_err();
    assert!(matches!(e, MeshError::InvalidPoint { name: "corner", .. }));
    assert!(e.to_string().contains("corner"));
}

#[test]
fn distance_to_boundary_and_contains_agree() {
    let l = Outline::l_shape(
        DVec2::ZERO,
        DVec2::ONE,
        DVec2::splat(0.5),
        Quadrant::UpperRight,
    )
    .unwrap();
    assert!((l.distance_to_boundary(DVec2::new(0.6, 0.6)) - 0.1).abs() < 1e-15);
    assert!(!l.contains(DVec2::new(0.6, 0.6)));
    assert!((l.distance_to_boundary(DVec2::new(0.25, 0.25)) - 0.25).abs() < 1e-15);
    assert!(l.contains(DVec2::new(0.5, 0.9)));
}
