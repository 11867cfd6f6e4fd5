//! Simple polygons: validation, containment and distances against closed forms and an
//! independent winding number, convex pieces that tile the polygon, serde.

mod common;

use common::{Rng, points};
use dem_geom::glam::DVec2;
use dem_geom::planar::{CleanUpError, convex_contains, signed_area};
use dem_geom::{SimplePolygon, SimplePolygonError};

/// The winding number of the closed polygon `v` about `p` by summing the angles its edges
/// subtend (independent of the crossing rule of the library).
fn winding_number(v: &[DVec2], p: DVec2) -> i64 {
    let n = v.len();
    let total: f64 = (0..n)
        .map(|k| {
            let (a, b) = (v[k] - p, v[(k + 1) % n] - p);
            (a.x * b.y - a.y * b.x).atan2(a.dot(b))
        })
        .sum();
    (total / std::f64::consts::TAU).round() as i64
}

/// A random polygon star-shaped about `centre` (one vertex in each of n ≥ 4 equal angular
/// sectors, so no two consecutive vertices are half a turn apart: simple), either winding.
fn star(rng: &mut Rng, centre: DVec2) -> Vec<DVec2> {
    let n = 4 + rng.below(25);
    let mut v: Vec<DVec2> = (0..n)
        .map(|k| {
            let a = (k as f64 + 0.5 * rng.uniform()) * std::f64::consts::TAU / n as f64;
            centre + DVec2::from_angle(a) * rng.range(0.2, 1.0)
        })
        .collect();
    if rng.chance(0.5) {
        v.reverse();
    }
    v
}

/// A rotated rectangle: containment and distance have closed forms in its own frame.
#[test]
fn rectangles_follow_the_closed_forms() {
    let mut rng = Rng(7);
    for _ in 0..200 {
        let (w, h) = (rng.range(0.1, 3.0), rng.range(0.1, 3.0));
        let centre = DVec2::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0));
        let rot = DVec2::from_angle(rng.range(0.0, 6.3));
        let corners = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
            .map(|(x, y)| centre + rot.rotate(DVec2::new(x * w, y * h)));
        let r = SimplePolygon::new(&corners).unwrap();
        assert!((r.area() - w * h).abs() < 1e-12 * w * h);
        for _ in 0..200 {
            let q = DVec2::new(rng.range(-w, w), rng.range(-h, h));
            let p = centre + rot.rotate(q);
            let half = DVec2::new(0.5 * w, 0.5 * h);
            let inside = q.x.abs() < half.x && q.y.abs() < half.y;
            let d = if inside {
                (half - q.abs()).min_element()
            } else {
                (q.abs() - half).max(DVec2::ZERO).length()
            };
            assert!((r.distance_to_boundary(p) - d).abs() < 1e-12, "{q:?}");
            if d > 1e-9 {
                assert_eq!(r.contains(p), inside, "{q:?}");
            }
        }
    }
}

/// Star-shaped polygons: `contains` agrees with the winding number away from the boundary,
/// and the convex pieces tile the polygon.
#[test]
fn containment_and_convex_pieces_agree_with_the_winding_number() {
    let mut rng = Rng(0x5eed);
    let mut inside_points = 0;
    for case in 0..300 {
        let centre = DVec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
        let v = star(&mut rng, centre);
        let p = SimplePolygon::new(&v).unwrap();
        assert!(signed_area(p.vertices()) > 0.0);
        assert!(
            (p.area() - signed_area(&v).abs()).abs() < 1e-12,
            "case {case}"
        );
        let pieces = p.convex_pieces().unwrap();
        let total: f64 = pieces.iter().map(|q| signed_area(q)).sum();
        assert!((total - p.area()).abs() < 1e-12, "case {case}");
        for q in &pieces {
            assert!(q.len() >= 3);
            let m = q.len();
            assert!((0..m).all(|k| {
                let (a, b, c) = (q[(k + m - 1) % m], q[k], q[(k + 1) % m]);
                (b - a).perp_dot(c - b) > 0.0
            }));
        }
        let bb = p.aabb();
        for _ in 0..200 {
            let x =
                bb.min + (bb.max - bb.min) * DVec2::new(rng.range(-0.2, 1.2), rng.range(-0.2, 1.2));
            if p.distance_to_boundary(x) < 1e-9 {
                continue;
            }
            let inside = winding_number(&v, x) != 0;
            inside_points += usize::from(inside);
            assert_eq!(p.contains(x), inside, "case {case}: {x:?}");
            let holders = pieces.iter().filter(|q| convex_contains(q, x, 0.0)).count();
            assert_eq!(holders, usize::from(inside), "case {case}: {x:?}");
        }
    }
    assert!(inside_points > 10_000, "{inside_points}");
}

#[test]
fn validation_names_the_problem() {
    // Touches itself at a vertex: (1, 1) is visited twice.
    let pinched = points(&[
        (0.0, 0.0),
        (2.0, 0.0),
        (1.0, 1.0),
        (2.0, 2.0),
        (0.0, 2.0),
        (1.0, 1.0),
    ]);
    assert!(matches!(
        SimplePolygon::new(&pinched),
        Err(SimplePolygonError::SelfIntersecting { .. })
    ));
    // A spike out and straight back.
    let spike = points(&[
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (3.0, 1.0),
        (2.0, 1.0),
        (2.0, 2.0),
    ]);
    let e = SimplePolygon::new(&spike).unwrap_err();
    assert_eq!(
        e,
        SimplePolygonError::Vertices(CleanUpError::FoldsBack { index: 3 })
    );
    assert_eq!(e.vertex(), Some(3));
    let nan = [DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)];
    assert!(matches!(
        SimplePolygon::new(&nan),
        Err(SimplePolygonError::Vertices(
            CleanUpError::NonFiniteVertex { index: 2, .. }
        ))
    ));
    assert!(SimplePolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::new(3.0, 0.0)]).is_err());
    // A slit of width 2·10⁻⁹ down from the top: its sides nearly touch, but it is simple.
    let (l, r) = (1.5 - 1e-9, 1.5 + 1e-9);
    let slit = points(&[
        (0.0, 0.0),
        (3.0, 0.0),
        (3.0, 2.0),
        (r, 2.0),
        (r, 1.0),
        (l, 1.0),
        (l, 2.0),
        (0.0, 2.0),
    ]);
    let p = SimplePolygon::new(&slit).unwrap();
    assert_eq!(p.vertices().len(), 8);
    assert!(!p.contains(DVec2::new(1.5, 1.5))); // in the slit, 10⁻⁹ from both sides
    assert!(p.contains(DVec2::new(1.5, 0.5)));
    assert!(e.to_string().contains("vertex 3"));
}

#[test]
fn the_winding_is_normalised_and_duplicates_dropped() {
    let ccw = [
        DVec2::ZERO,
        DVec2::new(2.0, 0.0),
        DVec2::new(2.0, 1.0),
        DVec2::new(0.0, 1.0),
    ];
    let mut cw: Vec<DVec2> = ccw.iter().rev().copied().collect();
    cw.insert(2, cw[1]);
    cw.insert(1, (cw[0] + cw[1]) * 0.5);
    let a = SimplePolygon::new(&ccw).unwrap();
    let b = SimplePolygon::new(&cw).unwrap();
    assert_eq!(a.vertices(), &ccw);
    assert_eq!(b.vertices().len(), 4);
    assert_eq!(a.area(), b.area());
    assert_eq!(a.aabb(), b.aabb());
    for v in ccw {
        assert!(b.vertices().contains(&v));
    }
}

#[test]
fn serde_validates_on_the_way_in() {
    let l = SimplePolygon::new(&common::l_shape()).unwrap();
    let json = serde_json::to_string(&l).unwrap();
    let back: SimplePolygon = serde_json::from_str(&json).unwrap();
    assert_eq!(back, l);
    let bowtie = r#"{"vertices":[[0.0,0.0],[3.0,0.0],[0.0,2.0],[1.0,3.0]]}"#;
    let err = serde_json::from_str::<SimplePolygon>(bowtie).unwrap_err();
    assert!(err.to_string().contains("crosses itself"), "{err}");
}
