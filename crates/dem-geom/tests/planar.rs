//! The planar helpers and the vertex-list clean-up: against closed forms, parry2d and the
//! routines they replaced (kept here as references, to show that every bit is the same).

mod common;

use common::{Rng, clip_reference, points, shoelace};
use dem_geom::glam::DVec2;
use dem_geom::planar::{
    CleanUp, CleanUpError, HalfPlane, clean_vertices, clip_convex, clip_half_plane,
    convex_contains, convex_hull, convex_hull_indices, cross, remove_duplicates, segment_distance,
    signed_area,
};
use dem_geom::{ConvexPolygon, MAX_INPUT_VERTICES, MAX_VERTICES, PolygonError};

/// The body of `ConvexPolygon::new_placed` before the planar module (O(n²) clean-up):
/// vertices about the centroid, area, polar moment, bounding radius and the centroid.
mod reference {
    use super::*;

    type Placed = (Vec<DVec2>, f64, f64, f64, DVec2);

    pub fn new_placed(vertices: &[DVec2]) -> Result<Placed, PolygonError> {
        if vertices.len() < 3 {
            return Err(PolygonError::TooFewVertices {
                count: vertices.len(),
            });
        }
        for (index, v) in vertices.iter().enumerate() {
            if !v.is_finite() {
                return Err(PolygonError::NonFiniteVertex {
                    index,
                    x: v.x,
                    y: v.y,
                });
            }
        }
        let bb = dem_geom::Aabb::from_points(vertices.iter().copied()).unwrap();
        let size = bb.extent().length();
        let origin = vertices[0];
        let mut pts: Vec<(DVec2, usize)> = vertices
            .iter()
            .enumerate()
            .map(|(i, v)| (*v - origin, i))
            .collect();
        let dup = 1e-12 * size;
        let mut i = 0;
        while pts.len() > 1 && i < pts.len() {
            let j = (i + 1) % pts.len();
            if (pts[j].0 - pts[i].0).length() <= dup {
                pts.remove(j);
            } else {
                i += 1;
            }
        }
        if pts.len() < 3 {
            return Err(PolygonError::TooFewVertices { count: pts.len() });
        }
        let twice_area: f64 = (0..pts.len())
            .map(|k| cross(pts[k].0, pts[(k + 1) % pts.len()].0))
            .sum();
        if twice_area.abs() <= 1e-12 * size * size {
            return Err(PolygonError::ZeroArea {
                area: 0.5 * twice_area,
                size,
            });
        }
        if twice_area < 0.0 {
            pts.reverse();
        }
        loop {
            let n = pts.len();
            if n < 3 {
                return Err(PolygonError::TooFewVertices { count: n });
            }
            let mut removed = false;
            for k in 0..n {
                let prev = pts[(k + n - 1) % n].0;
                let here = pts[k].0;
                let next = pts[(k + 1) % n].0;
                let e1 = here - prev;
                let e2 = next - here;
                let s = cross(e1, e2) / (e1.length() * e2.length());
                if s.abs() <= 1e-10 {
                    if e1.dot(e2) < 0.0 {
                        return Err(PolygonError::NotConvex { index: pts[k].1 });
                    }
                    pts.remove(k);
                    removed = true;
                    break;
                }
                if s < 0.0 {
                    return Err(PolygonError::NotConvex { index: pts[k].1 });
                }
            }
            if !removed {
                break;
            }
        }
        let n = pts.len();
        if n > MAX_VERTICES {
            return Err(PolygonError::TooManyVertices {
                count: n,
                max: MAX_VERTICES,
            });
        }
        let turning: f64 = (0..n)
            .map(|k| {
                let e1 = pts[k].0 - pts[(k + n - 1) % n].0;
                let e2 = pts[(k + 1) % n].0 - pts[k].0;
                cross(e1, e2).atan2(e1.dot(e2))
            })
            .sum();
        if turning > std::f64::consts::TAU * 1.5 {
            return Err(PolygonError::NotConvex { index: pts[0].1 });
        }
        let local: Vec<DVec2> = pts.iter().map(|p| p.0).collect();
        let o = local[0];
        let (mut a2, mut c) = (0.0, DVec2::ZERO);
        for k in 1..local.len() - 1 {
            let (p, q) = (local[k] - o, local[k + 1] - o);
            let w = cross(p, q);
            a2 += w;
            c += (p + q) * w;
        }
        let (area, centroid) = (0.5 * a2, o + c / (3.0 * a2));
        let centred: Vec<DVec2> = local.iter().map(|v| *v - centroid).collect();
        let m = centred.len();
        let polar = (0..m)
            .map(|k| {
                let (p, q) = (centred[k], centred[(k + 1) % m]);
                cross(p, q) * (p.dot(p) + p.dot(q) + q.dot(q))
            })
            .sum::<f64>()
            / 12.0;
        let radius = centred.iter().map(|v| v.length()).fold(0.0, f64::max);
        Ok((centred, area, polar, radius, origin + centroid))
    }

    /// The convex hull of dem-mesh before the planar module (points, sorted and deduplicated).
    pub fn mesh_hull(points: &[DVec2]) -> Vec<DVec2> {
        let mut pts = points.to_vec();
        pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        pts.dedup();
        if pts.len() < 3 {
            return pts;
        }
        let mut hull: Vec<DVec2> = Vec::with_capacity(pts.len() + 1);
        for pass in 0..2 {
            let start = hull.len();
            let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
                Box::new(pts.iter())
            } else {
                Box::new(pts.iter().rev())
            };
            for &p in iter {
                while hull.len() >= start + 2
                    && cross(
                        hull[hull.len() - 1] - hull[hull.len() - 2],
                        p - hull[hull.len() - 2],
                    ) <= 0.0
                {
                    hull.pop();
                }
                hull.push(p);
            }
            hull.pop();
        }
        hull
    }

    /// The convex hull of dem-homog's RVEs before the planar module (indices, ties by index).
    pub fn rve_hull(pos: &[DVec2]) -> Vec<usize> {
        let mut pts: Vec<usize> = (0..pos.len()).collect();
        pts.sort_by(|&a, &b| {
            let (pa, pb) = (pos[a], pos[b]);
            pa.x.total_cmp(&pb.x)
                .then(pa.y.total_cmp(&pb.y))
                .then(a.cmp(&b))
        });
        if pts.len() < 3 {
            return pts;
        }
        let turn = |o: usize, a: usize, b: usize| (pos[a] - pos[o]).perp_dot(pos[b] - pos[o]);
        let mut hull: Vec<usize> = Vec::with_capacity(2 * pts.len());
        for &p in &pts {
            while hull.len() >= 2 && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        let lower = hull.len() + 1;
        for &p in pts.iter().rev().skip(1) {
            while hull.len() >= lower && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
        hull
    }
}

/// A vertex list meant to test the clean-up: a convex polygon on an ellipse (far from the
/// origin, either winding, any start) spoiled at random with repeated, nearly repeated,
/// collinear and nearly collinear points, a closing copy of the first vertex, a dent or
/// points anywhere.
fn spoiled_polygon(rng: &mut Rng) -> Vec<DVec2> {
    let n = 3 + rng.below(20);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.range(0.0, std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    let centre = DVec2::new(rng.range(-1e3, 1e3), rng.range(-1e3, 1e3)) * rng.uniform().powi(4);
    let (sx, sy) = (rng.range(0.01, 2.0), rng.range(0.01, 2.0));
    let mut v: Vec<DVec2> = angles
        .iter()
        .map(|a| centre + DVec2::new(sx * a.cos(), sy * a.sin()))
        .collect();
    let size = 2.0 * sx.max(sy);
    for _ in 0..rng.below(6) {
        let k = rng.below(v.len());
        let (a, b) = (v[k], v[(k + 1) % v.len()]);
        let jitter = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let extra = match rng.below(5) {
            0 => a,
            1 => a + jitter * size * 10f64.powf(rng.range(-15.0, -11.0)),
            2 => a + (b - a) * rng.uniform(),
            3 => {
                // Off the edge by about the collinearity tolerance.
                let t = rng.uniform();
                a + (b - a) * t + (b - a).perp() * 10f64.powf(rng.range(-12.0, -9.0)) * jitter.x
            }
            _ => centre + jitter * size,
        };
        v.insert(k + 1, extra);
    }
    if rng.chance(0.2) {
        let first = v[0];
        let near = rng.chance(0.5);
        v.push(if near {
            first + DVec2::splat(1e-14 * size)
        } else {
            first
        });
    }
    if rng.chance(0.1) {
        let k = rng.below(v.len());
        v[k] = centre + (v[k] - centre) * rng.range(0.3, 0.99);
    }
    if rng.chance(0.3) {
        v.reverse();
    }
    let start = rng.below(v.len());
    v.rotate_left(start);
    v
}

/// `ConvexPolygon::new_placed` with the O(n log n) clean-up gives every bit of the old
/// O(n²) code, and the same error, on polygons spoiled in every way the clean-up handles.
#[test]
fn convex_polygons_are_the_same_bits_as_before() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut ok, mut dropped) = (0, 0);
    for case in 0..20_000 {
        let v = spoiled_polygon(&mut rng);
        let old = reference::new_placed(&v);
        let new = ConvexPolygon::new_placed(&v);
        match (&old, &new) {
            (Ok((verts, area, polar, radius, c)), Ok((p, c2))) => {
                let bits = |v: &[DVec2]| -> Vec<(u64, u64)> {
                    v.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect()
                };
                assert_eq!(bits(p.vertices()), bits(verts), "case {case}: {v:?}");
                assert_eq!(p.area().to_bits(), area.to_bits(), "case {case}");
                assert_eq!(p.polar_moment().to_bits(), polar.to_bits(), "case {case}");
                assert_eq!(
                    p.bounding_radius().to_bits(),
                    radius.to_bits(),
                    "case {case}"
                );
                assert_eq!(
                    (c2.x.to_bits(), c2.y.to_bits()),
                    (c.x.to_bits(), c.y.to_bits())
                );
                ok += 1;
                dropped += usize::from(p.vertex_count() < v.len());
            }
            (Err(a), Err(b)) => assert_eq!(a, b, "case {case}: {v:?}"),
            _ => panic!("case {case}: {old:?} vs {new:?} for {v:?}"),
        }
    }
    // Both branches are exercised, and the clean-up had work to do.
    assert!(ok > 5_000 && ok < 19_000, "{ok} valid");
    assert!(dropped > 2_000, "{dropped} cleaned");
}

#[test]
fn a_million_sided_regular_polygon_is_refused_at_once() {
    assert_eq!(
        ConvexPolygon::regular(1_000_000, 1.0),
        Err(PolygonError::TooManyVertices {
            count: 1_000_000,
            max: MAX_VERTICES
        })
    );
    assert_eq!(
        ConvexPolygon::regular(MAX_VERTICES + 1, 1.0),
        Err(PolygonError::TooManyVertices {
            count: MAX_VERTICES + 1,
            max: MAX_VERTICES
        })
    );
    assert_eq!(
        ConvexPolygon::regular(MAX_VERTICES, 1.0)
            .unwrap()
            .vertex_count(),
        MAX_VERTICES
    );
}

#[test]
fn a_hundred_thousand_points_are_refused_at_once() {
    let circle: Vec<DVec2> = (0..100_000)
        .map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / 1e5))
        .collect();
    assert_eq!(
        ConvexPolygon::new(&circle),
        Err(PolygonError::TooManyVertices {
            count: 100_000,
            max: MAX_VERTICES
        })
    );
    // The same number of points, all but a few repeated: still refused by count alone.
    let mut square = vec![DVec2::ZERO; 100_000];
    square[25_000] = DVec2::X;
    square[50_000] = DVec2::ONE;
    square[75_000] = DVec2::Y;
    assert!(matches!(
        ConvexPolygon::new(&square),
        Err(PolygonError::TooManyVertices { count: 100_000, .. })
    ));
}

/// Up to the input bound, points that clean up to few vertices are accepted, and the
/// clean-up is fast (O(n log n)): a square sampled by 2048 points, a quarter of them
/// repeated.
#[test]
fn the_input_bound_is_usable() {
    let per_side = MAX_INPUT_VERTICES / 4;
    let corners = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
    let mut v = Vec::with_capacity(MAX_INPUT_VERTICES);
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        for i in 0..per_side {
            let t = (i / 2 * 2) as f64 / per_side as f64;
            v.push(a + (b - a) * t);
        }
    }
    assert_eq!(v.len(), MAX_INPUT_VERTICES);
    let sq = ConvexPolygon::new(&v).unwrap();
    assert_eq!(sq.vertex_count(), 4);
    assert!((sq.area() - 1.0).abs() < 1e-15);
    v.push(DVec2::ZERO);
    assert!(matches!(
        ConvexPolygon::new(&v),
        Err(PolygonError::TooManyVertices { .. })
    ));
}

#[test]
fn clean_up_names_the_offending_vertex() {
    // A spike: the boundary goes out to (3, 0) and straight back.
    let spike = points(&[(0.0, 0.0), (2.0, 0.0), (3.0, 0.0), (2.0, 0.0), (2.0, 2.0)]);
    assert_eq!(
        clean_vertices(&spike, &CleanUp::SIMPLE),
        Err(CleanUpError::FoldsBack { index: 2 })
    );
    let bad = [DVec2::ZERO, DVec2::X, DVec2::new(0.0, f64::INFINITY)];
    assert_eq!(
        clean_vertices(&bad, &CleanUp::SIMPLE),
        Err(CleanUpError::NonFiniteVertex {
            index: 2,
            x: 0.0,
            y: f64::INFINITY
        })
    );
    // Collinear points only: three distinct points on a line enclose nothing.
    let line = points(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)]);
    assert!(matches!(
        clean_vertices(&line, &CleanUp::SIMPLE),
        Err(CleanUpError::ZeroArea { .. })
    ));
}

/// The clean-up of simple polygons keeps reflex vertices and drops collinear ones: the
/// vertices of an L with midpoints on every edge, by the formula of the L.
#[test]
fn simple_clean_up_keeps_reflex_vertices() {
    let l = common::l_shape();
    let mut v = Vec::new();
    for k in 0..6 {
        v.push(l[k]);
        v.push((l[k] + l[(k + 1) % 6]) * 0.5);
    }
    let kept = clean_vertices(&v, &CleanUp::SIMPLE).unwrap();
    assert_eq!(kept, vec![0, 2, 4, 6, 8, 10]);
    assert_eq!(
        clean_vertices(&v, &CleanUp::CONVEX),
        Err(CleanUpError::ReflexVertex { index: 6 })
    );
}

/// Random point clouds, some with repeated points: the hull is parry2d's, and the same as
/// the two hull routines it replaced (bit for bit and index for index).
#[test]
fn convex_hulls_match_parry_and_the_old_routines() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for case in 0..3_000 {
        let n = 1 + rng.below(40);
        let grid = rng.chance(0.3);
        let mut pts: Vec<DVec2> = (0..n)
            .map(|_| {
                let p = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
                if grid { (p * 3.0).round() } else { p }
            })
            .collect();
        for _ in 0..rng.below(4) {
            let k = rng.below(pts.len());
            pts.push(pts[k]);
        }
        let hull = convex_hull(&pts);
        assert_eq!(hull, reference::mesh_hull(&pts), "case {case}");
        assert_eq!(
            convex_hull_indices(&pts),
            reference::rve_hull(&pts),
            "case {case}"
        );
        let ours: Vec<DVec2> = convex_hull_indices(&pts).iter().map(|&k| pts[k]).collect();
        if hull.len() >= 3 {
            assert_eq!(
                ours, hull,
                "case {case}: no repeated point on a proper hull"
            );
        }
        if hull.len() >= 3 {
            let pv = parry2d_f64::transformation::convex_hull(&pts);
            let area = signed_area(&hull);
            assert!((area - shoelace(&pv).abs()).abs() < 1e-12, "case {case}");
            assert!(area > 0.0);
            // Every hull vertex is one of parry's, and every point lies inside.
            for v in &hull {
                assert!(pv.iter().any(|p| (*p - *v).length() < 1e-15), "case {case}");
            }
            assert!(pts.iter().all(|p| convex_contains(&hull, *p, 1e-12)));
        }
    }
}

/// The clip by a convex polygon is the intersection: the area of the textbook clipper of
/// the geometry tests and of parry2d, on random pairs of convex polygons.
#[test]
fn convex_clipping_matches_the_references() {
    let mut rng = Rng(0xdead_beef_cafe_f00d);
    let polygon = |rng: &mut Rng| -> Vec<DVec2> {
        let pts: Vec<DVec2> = (0..3 + rng.below(10))
            .map(|_| DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)))
            .collect();
        convex_hull(&pts)
    };
    let mut overlapping = 0;
    for case in 0..2_000 {
        let a = polygon(&mut rng);
        let b: Vec<DVec2> = polygon(&mut rng)
            .iter()
            .map(|v| *v * 0.8 + DVec2::X * 0.5)
            .collect();
        if a.len() < 3 || b.len() < 3 {
            continue;
        }
        let ours = signed_area(&clip_convex(&a, &b, 0.0));
        let textbook: Vec<DVec2> = clip_reference(&a, &b).iter().map(|p| p.0).collect();
        let expected = shoelace(&textbook).max(0.0);
        assert!(
            (ours - expected).abs() < 1e-12,
            "case {case}: {ours} vs {expected}"
        );
        let mut out = Vec::new();
        parry2d_f64::transformation::convex_polygons_intersection_points(&a, &b, &mut out);
        let parry_area = shoelace(&out).max(0.0);
        if parry_area > 1e-6 && ours > 1e-6 {
            assert!((ours - parry_area).abs() < 1e-9, "case {case}");
            overlapping += 1;
        }
    }
    assert!(overlapping > 500, "{overlapping}");
}

/// Two cells on either side of a shared line get the same crossing bits (no gap in a
/// tessellation), also far from the origin.
#[test]
fn both_sides_of_a_line_share_their_crossings() {
    let mut rng = Rng(42);
    for _ in 0..1_000 {
        let o = DVec2::new(rng.range(-1e3, 1e3), rng.range(-1e3, 1e3));
        let (a, b) = (o + DVec2::from_angle(rng.range(0.0, 6.3)), o);
        let cell: Vec<DVec2> = (0..6)
            .map(|k| o + DVec2::from_angle(k as f64 * 1.047 + 0.1) * 0.7)
            .collect();
        let left = clip_half_plane(&cell, &HalfPlane::left_of(a, b), 1e-12);
        let right = clip_half_plane(&cell, &HalfPlane::left_of(b, a), 1e-12);
        let on_line = |v: &[DVec2]| -> Vec<DVec2> {
            let h = HalfPlane::left_of(a, b);
            let mut p: Vec<DVec2> = v
                .iter()
                .copied()
                .filter(|p| h.distance(*p).abs() < 1e-9)
                .collect();
            p.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
            p
        };
        assert_eq!(on_line(&left), on_line(&right));
        let total = signed_area(&left) + signed_area(&right);
        assert!((total - signed_area(&cell)).abs() < 1e-9);
    }
}

#[test]
fn areas_and_distances_follow_the_closed_forms() {
    // Regular n-gon of circumradius r: A = n r² sin(2π/n) / 2, about any first vertex.
    for n in 3..40 {
        let v: Vec<DVec2> = (0..n)
            .map(|k| {
                DVec2::new(1e4, -3e3)
                    + 2.0 * DVec2::from_angle(std::f64::consts::TAU * k as f64 / n as f64)
            })
            .collect();
        let expected = 0.5 * n as f64 * 4.0 * (std::f64::consts::TAU / n as f64).sin();
        assert!((signed_area(&v) - expected).abs() < 1e-9 * expected, "{n}");
        let cw: Vec<DVec2> = v.iter().rev().copied().collect();
        assert!((signed_area(&cw) + expected).abs() < 1e-9 * expected);
    }
    // Point–segment distance: perpendicular foot inside, else the nearer end.
    let (a, b) = (DVec2::new(1.0, 1.0), DVec2::new(4.0, 5.0)); // length 5
    let normal = DVec2::new(-4.0, 3.0) / 5.0;
    assert!((segment_distance(a + (b - a) * 0.3 + normal * 2.0, a, b) - 2.0).abs() < 1e-15);
    assert!((segment_distance(b + (b - a) * 0.2, a, b) - 1.0).abs() < 1e-15);
    assert!((segment_distance(a - normal * 3.0, b, a) - 3.0).abs() < 1e-15);
    assert_eq!(
        cross(DVec2::new(2.0, 3.0), DVec2::new(5.0, 7.0)),
        14.0 - 15.0
    );
}

#[test]
fn duplicates_are_dropped_keeping_the_first_vertex() {
    let mut v = vec![
        DVec2::ZERO,
        DVec2::new(1e-20, 0.0),
        DVec2::X,
        DVec2::Y,
        DVec2::new(0.0, 1e-20),
        DVec2::new(1e-20, 1e-20),
    ];
    remove_duplicates(&mut v, 1e-15);
    assert_eq!(v, vec![DVec2::ZERO, DVec2::X, DVec2::Y]);
    let mut same = vec![DVec2::ONE; 5];
    remove_duplicates(&mut same, 0.0);
    assert_eq!(same, vec![DVec2::ONE]);
}
