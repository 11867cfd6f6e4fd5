//! Polygon–polygon overlap: agreement with independent computations, symmetry, rigid
//! invariance, finiteness, degenerate cases and continuity.

mod common;

use common::*;
use dem_geom::{
    ConvexPolygon, EdgeOrigin, Overlap, OverlapCache, OverlapPolygon, Pose, glam::DVec2, overlap,
    overlap_polygon, overlap_relative, overlap_relative_cached,
};
use proptest::prelude::*;

fn finite(o: &Overlap) -> bool {
    o.area.is_finite()
        && o.centroid.is_finite()
        && o.normal.is_finite()
        && o.contact_point.is_finite()
        && o.contact_line_length.is_finite()
        && (o.normal.length() - 1.0).abs() < 1e-12
}

/// Area of A ∩ B relative to the smaller polygon: rounding of vertex coordinates (~1e-16 of
/// the size) moves the area by ~1e-16·size² per vertex, so 1e-12 leaves a wide margin
/// while catching any wrong vertex or missed edge.
const AREA_TOL: f64 = 1e-12;

/// The area tolerance for a pair: [`AREA_TOL`] relative to the smaller polygon, and never
/// below the rounding floor 64·ε·size² (which only matters for slivers, whose area is far
/// below their size squared).
fn area_tol(a: &ConvexPolygon, b: &ConvexPolygon) -> f64 {
    let size = a.bounding_radius().max(b.bounding_radius());
    (AREA_TOL * a.area().min(b.area())).max(64.0 * f64::EPSILON * size * size)
}

fn check_against_reference(a: &ConvexPolygon, pa: &Pose, b: &ConvexPolygon, pb: &Pose) {
    let (wa, wb) = (world(a, pa), world(b, pb));
    let (ref_area, ref_s) = reference_overlap(&wa, &wb);
    let tol = area_tol(a, b);
    match overlap(a, pa, b, pb) {
        None => assert!(
            ref_area <= tol,
            "missed overlap of area {ref_area:e} (pa {pa:?}, pb {pb:?})"
        ),
        Some(o) => {
            assert!(finite(&o), "non-finite overlap {o:?}");
            assert!(
                (o.area - ref_area).abs() <= tol,
                "area {} vs reference {} (pa {pa:?}, pb {pb:?})",
                o.area,
                ref_area
            );
            // The contact line vector: same S as the reference's edges on A, to round-off
            // relative to the size (1e-10: S is a sum of edge vectors of size ~1).
            let size = a.bounding_radius().max(b.bounding_radius());
            let s = o.normal * o.contact_line_length;
            if ref_s.length() > 1e-6 * size {
                assert!(
                    (s - ref_s).length() <= 1e-10 * size,
                    "S = {s:?} vs reference {ref_s:?}"
                );
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn area_and_contact_line_match_reference(
        a in convex_polygon(), b in convex_polygon(),
        pa in near_pose(0.3), pb in near_pose(1.6),
    ) {
        check_against_reference(&a, &pa, &b, &pb);
    }

    #[test]
    fn aligned_shapes_match_reference(
        a in regular_polygon(), b in regular_polygon(),
        dx in -1.5f64..1.5, dy in -1.5f64..1.5, quarter in 0u8..4, exact in any::<bool>(),
        tiny in tiny_angle(),
    ) {
        // Exactly aligned or exactly parallel edges: angles are multiples of π/2 (exact
        // for rectangles), offsets on a coarse grid so that vertices meet vertices.
        let (dx, dy) = if exact { ((dx * 4.0).round() / 8.0, (dy * 4.0).round() / 8.0) } else { (dx, dy) };
        let pb = Pose::new(DVec2::new(dx, dy), f64::from(quarter) * std::f64::consts::FRAC_PI_2 + tiny);
        check_against_reference(&a, &Pose::default(), &b, &pb);
    }

    #[test]
    fn short_edges_match_reference(
        a in spiky_polygon(), b in prop_oneof![spiky_polygon(), regular_polygon()],
        pb in near_pose(1.6), tiny in tiny_angle(),
    ) {
        check_against_reference(&a, &Pose::default(), &b, &Pose::new(pb.position, pb.angle + tiny));
    }

    #[test]
    fn large_polygons_match_reference(
        a in large_polygon(), b in prop_oneof![large_polygon(), convex_polygon()],
        pb in near_pose(1.6), tiny in tiny_angle(),
    ) {
        check_against_reference(&a, &Pose::default(), &b, &Pose::new(pb.position, pb.angle + tiny));
        // Regular 32-gons: many nearly parallel edges at once.
        let r = ConvexPolygon::regular(32, 1.0).unwrap();
        check_against_reference(&r, &Pose::default(), &r, &Pose::new(pb.position, tiny));
    }

    /// Vertex k of B placed on vertex j of A (to the round-off of the placement), at any
    /// angle: several edge lines through one point of the overlap's boundary.
    #[test]
    fn vertex_exactly_on_vertex_matches_reference(
        a in prop_oneof![convex_polygon(), large_polygon()],
        b in prop_oneof![convex_polygon(), large_polygon(), regular_polygon()],
        j in 0..32usize, k in 0..32usize, angle in -3.2f64..3.2,
    ) {
        let (va, vb) = (a.vertices()[j % a.vertex_count()], b.vertices()[k % b.vertex_count()]);
        let pb = Pose::new(va - DVec2::from_angle(angle).rotate(vb), angle);
        check_against_reference(&a, &Pose::default(), &b, &pb);
    }

    #[test]
    fn area_matches_parry(
        a in convex_polygon(), b in convex_polygon(), pb in near_pose(1.6),
    ) {
        let pa = Pose::default();
        let (wa, wb) = (world(&a, &pa), world(&b, &pb));
        let mut out = Vec::new();
        parry2d_f64::transformation::convex_polygons_intersection_points(&wa, &wb, &mut out);
        let parry_area = shoelace(&out).max(0.0);
        let ours = overlap(&a, &pa, &b, &pb).map_or(0.0, |o| o.area);
        // parry's tolerances may drop slivers: compare where both see a clear overlap.
        let small = a.area().min(b.area());
        if parry_area > 1e-6 * small && ours > 1e-6 * small {
            prop_assert!((ours - parry_area).abs() <= area_tol(&a, &b),
                "ours {ours} parry {parry_area}");
        }
    }

    #[test]
    fn swapping_reverses_the_normal_only(
        a in convex_polygon(), b in prop_oneof![convex_polygon(), regular_polygon()],
        pa in near_pose(0.3), pb in near_pose(1.6),
    ) {
        let ab = overlap(&a, &pa, &b, &pb);
        let ba = overlap(&b, &pb, &a, &pa);
        prop_assert_eq!(ab.is_some(), ba.is_some());
        if let (Some(ab), Some(ba)) = (ab, ba) {
            let size = a.bounding_radius().max(b.bounding_radius());
            prop_assert!((ab.area - ba.area).abs() <= area_tol(&a, &b));
            prop_assert!((ab.contact_line_length - ba.contact_line_length).abs() <= 1e-10 * size);
            // Directions and points: ill-conditioned only when S (≈ b₀) is tiny.
            if ab.contact_line_length > 1e-6 * size {
                let tol = 1e-10 * size / ab.contact_line_length;
                prop_assert!((ab.normal + ba.normal).length() <= tol, "{:?} vs {:?}", ab.normal, ba.normal);
                prop_assert!((ab.contact_point - ba.contact_point).length() <= tol * size);
            }
        }
    }

    #[test]
    fn rigid_motion_moves_the_result_rigidly(
        a in convex_polygon(), b in convex_polygon(),
        pa in near_pose(0.3), pb in near_pose(1.6),
        shift in (-1e3f64..1e3, -1e3f64..1e3), turn in -3.2f64..3.2,
    ) {
        let shift = DVec2::new(shift.0, shift.1);
        let rot = DVec2::from_angle(turn);
        let move_pose = |p: &Pose| Pose::new(rot.rotate(p.position) + shift, p.angle + turn);
        let o1 = overlap(&a, &pa, &b, &pb);
        let o2 = overlap(&a, &move_pose(&pa), &b, &move_pose(&pb));
        let small = a.area().min(b.area());
        let size = a.bounding_radius().max(b.bounding_radius());
        match (o1, o2) {
            (Some(o1), Some(o2)) => {
                prop_assert!(finite(&o2));
                // Far from the origin the coordinates carry ~1e3 × more rounding.
                prop_assert!((o1.area - o2.area).abs() <= 1e-10 * small, "{} vs {}", o1.area, o2.area);
                if o1.contact_line_length > 1e-4 * size {
                    let tol = 1e-9 * size / o1.contact_line_length;
                    prop_assert!((rot.rotate(o1.normal) - o2.normal).length() <= tol);
                    let p = rot.rotate(o1.contact_point) + shift;
                    prop_assert!((p - o2.contact_point).length() <= tol * size * 1e3);
                }
            }
            (None, None) => {}
            (o1, o2) => {
                // Only a vanishing overlap may differ.
                let area = o1.or(o2).unwrap().area;
                prop_assert!(area <= 1e-10 * small, "one-sided overlap of area {area:e}");
            }
        }
    }

    #[test]
    fn normal_is_the_area_gradient(
        a in convex_polygon(), b in convex_polygon(), pb in near_pose(1.4),
    ) {
        // S = −∂A₀/∂x_B and (p − x_B) × S = −∂A₀/∂θ_B: the contract that makes eq. 7
        // conservative. Checked by central differences of the reference area.
        let pa = Pose::default();
        let wa = world(&a, &pa);
        let Some(o) = overlap(&a, &pa, &b, &pb) else { return Ok(()) };
        let size = a.bounding_radius().max(b.bounding_radius());
        // Away from events (a vertex crossing an edge) the area is smooth; skip overlaps so
        // small that the difference step would change their topology.
        if o.area <= 1e-3 * a.area().min(b.area()) {
            return Ok(());
        }
        let h = 1e-6 * size;
        let area_at = |p: Pose| reference_overlap(&wa, &world(&b, &p)).0;
        let s = o.normal * o.contact_line_length;
        for e in [DVec2::X, DVec2::Y] {
            let plus = area_at(Pose::new(pb.position + h * e, pb.angle));
            let minus = area_at(Pose::new(pb.position - h * e, pb.angle));
            let grad = (plus - minus) / (2.0 * h);
            // Central differences: O(h²) plus rounding ~1e-16·size²/h; a kink within h
            // would break this, hence the loose 1e-5 (relative to size).
            prop_assert!((grad + s.dot(e)).abs() <= 1e-5 * size, "dA/dx·{e:?} = {grad} vs −S·e = {}", -s.dot(e));
        }
        let dth = 1e-6;
        let plus = area_at(Pose::new(pb.position, pb.angle + dth));
        let minus = area_at(Pose::new(pb.position, pb.angle - dth));
        let dadth = (plus - minus) / (2.0 * dth);
        let torque = common::cross(o.contact_point - pb.position, s);
        prop_assert!((dadth + torque).abs() <= 1e-5 * size * size, "dA/dθ = {dadth} vs −(p−x)×S = {}", -torque);
    }
}

#[test]
fn squares_face_to_face_have_a_flat_contact() {
    // The head-on impact configuration: side edges exactly collinear.
    let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    for delta in [1e-9, 1e-4, 0.01, 0.3] {
        let pb = Pose::from_position(DVec2::new(1.0 - delta, 0.0));
        let o = overlap(&sq, &Pose::default(), &sq, &pb).unwrap();
        assert!(
            (o.area - delta).abs() <= 1e-15,
            "area {} for δ {delta}",
            o.area
        );
        assert!((o.normal - DVec2::X).length() <= 1e-15);
        assert!((o.contact_line_length - 1.0).abs() <= 1e-15);
        let mid = DVec2::new(0.5 - 0.5 * delta, 0.0);
        assert!(
            (o.contact_point - mid).length() <= 1e-15,
            "{:?}",
            o.contact_point
        );
    }
    // The shared edges lie on both boundaries.
    let mut poly = OverlapPolygon::default();
    overlap_polygon(
        &sq,
        &Pose::default(),
        &sq,
        &Pose::from_position(DVec2::new(0.9, 0.0)),
        &mut poly,
    )
    .unwrap();
    let both = poly
        .edge_origins()
        .iter()
        .filter(|o| matches!(o, EdgeOrigin::Both(..)))
        .count();
    assert_eq!(both, 2, "{:?}", poly.edge_origins());
}

#[test]
fn touching_without_area_is_no_contact() {
    let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    let pa = Pose::default();
    // Edge on edge, vertex on vertex, vertex on edge.
    for pb in [
        Pose::from_position(DVec2::new(1.0, 0.0)),
        Pose::from_position(DVec2::new(1.0, 1.0)),
        Pose::new(
            DVec2::new(0.5 + 0.5 * 2f64.sqrt(), 0.0),
            std::f64::consts::FRAC_PI_4,
        ),
    ] {
        if let Some(o) = overlap(&sq, &pa, &sq, &pb) {
            assert!(o.area <= 1e-15 && finite(&o), "{o:?}");
        }
    }
}

#[test]
fn containment_uses_the_fallback_normal() {
    let big = ConvexPolygon::regular(6, 2.0).unwrap();
    let small = ConvexPolygon::rectangle(0.5, 0.3).unwrap();
    let pb = Pose::new(DVec2::new(0.3, 0.4), 0.7);
    let o = overlap(&big, &Pose::default(), &small, &pb).unwrap();
    assert!((o.area - small.area()).abs() <= 1e-15);
    assert!(o.contact_line_length <= 1e-12);
    assert!((o.normal - DVec2::new(0.6, 0.8)).length() <= 1e-15);
    assert!((o.contact_point - pb.position).length() <= 1e-14);
    assert_eq!(o.crossing_count, 0);
    // Concentric: still finite.
    let o = overlap(&big, &Pose::default(), &small, &Pose::default()).unwrap();
    assert!(finite(&o));
    // Identical polygons at one place.
    let o = overlap(&big, &Pose::default(), &big, &Pose::default()).unwrap();
    assert!(finite(&o) && (o.area - big.area()).abs() <= 1e-14);
}

/// The pair on which the half-plane intersection used to lose an edge: vertex 0 of B lies
/// on vertex 6 of A (to round-off), so four edge lines (A's edges 5 and 6, B's edges 4
/// and 0) pass through one point. Round-off put that point outside B's edge 0 when it was
/// the deque's front vertex but inside when it was the back vertex, and A's edge 5, which
/// bounds the overlap down to A's vertex 5, was popped from the front: the area came out
/// 0.0288 instead of 0.0186. Coordinates as the hot path sees them (B turned by
/// θ = 5.444529224608944 rad; found by the vertex-on-vertex sweep of
/// `dem-core/tests/properties.rs`).
#[test]
fn a_vertex_exactly_on_a_vertex_keeps_every_bounding_edge() {
    let a = points(&[
        (-0.02737897536647115, 1.111179802138771),
        (-0.5641613315475383, 0.4724734180518174),
        (-0.6345786077582779, 0.18504522758085196),
        (-0.6588878833757565, -0.06731264171578344),
        (-0.6268779723588562, -0.5007130132199105),
        (0.8011132666475898, -0.7932496267232996),
        (0.8493364273828387, -0.6424491365207989),
    ]);
    let b = points(&[
        (-0.04797228273428483, 0.9117340417409727),
        (-0.18565398423944363, 0.9024538450105102),
        (-0.6298456701352271, -0.16991894771070232),
        (-0.6265829559167333, -0.17750214646574344),
        (0.7455935262153623, -0.8614423471133351),
    ]);
    let offset = DVec2::new(0.8973087101171235, -1.5541831782617717);
    let wb: Vec<DVec2> = b.iter().map(|v| *v + offset).collect();
    assert!((wb[0] - a[6]).length() <= 2.0 * f64::EPSILON);
    let (area, s) = reference_overlap(&a, &wb);
    let mut out = Vec::new();
    parry2d_f64::transformation::convex_polygons_intersection_points(&a, &wb, &mut out);
    let parry = shoelace(&out);
    // Both references agree (0.018565…), to round-off of unit-sized coordinates.
    assert!((area - 0.0185652007191).abs() < 1e-12 && (parry - area).abs() < 1e-14);
    for o in [
        overlap_relative(&a, &b, offset).unwrap(),
        // The warm start falls back to the same computation for a new pair.
        overlap_relative_cached(&a, &b, offset, &mut OverlapCache::default()).unwrap(),
        // And the pair seen from B.
        overlap_relative(&b, &a, -offset).unwrap(),
    ] {
        assert!(
            (o.area - area).abs() <= 1e-15,
            "area {:e} vs {area:e}",
            o.area
        );
        assert!(finite(&o));
    }
    // The contact line vector too: the edge of A through the shared point has no length.
    let o = overlap_relative(&a, &b, offset).unwrap();
    assert!((o.normal * o.contact_line_length - s).length() <= 1e-14);
}

#[test]
fn eight_crossings_are_counted_and_summed() {
    // A square and the same square turned by 45° about a nearby point: the boundaries cross
    // eight times; S is the sum of the four chords on A.
    let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    let pb = Pose::new(DVec2::new(0.05, 0.02), std::f64::consts::FRAC_PI_4);
    let o = overlap(&sq, &Pose::default(), &sq, &pb).unwrap();
    assert_eq!(o.crossing_count, 8);
    let (area, s) = reference_overlap(&world(&sq, &Pose::default()), &world(&sq, &pb));
    assert!((o.area - area).abs() <= 1e-14);
    assert!((o.normal * o.contact_line_length - s).length() <= 1e-14);
    assert!(finite(&o));
}

/// Sweeps B's angle through `angles` and returns the largest change of the normal and the
/// contact point between consecutive samples.
fn sweep(a: &ConvexPolygon, b: &ConvexPolygon, pos: DVec2, angles: &[f64]) -> (f64, f64) {
    let mut prev: Option<Overlap> = None;
    let (mut dn, mut dp) = (0.0f64, 0.0f64);
    for &t in angles {
        let o = overlap(a, &Pose::default(), b, &Pose::new(pos, t)).expect("in contact");
        assert!(finite(&o));
        if let Some(p) = prev {
            dn = dn.max((o.normal - p.normal).length());
            dp = dp.max((o.contact_point - p.contact_point).length());
        }
        prev = Some(o);
    }
    (dn, dp)
}

fn linspace(centre: f64, half: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| centre - half + 2.0 * half * i as f64 / n as f64)
        .collect()
}

/// Continuity through an event at `t0`: the largest jump must shrink with the step (a jump
/// of fixed size would not), and stay below a Lipschitz bound.
fn assert_continuous_through(a: &ConvexPolygon, b: &ConvexPolygon, pos: DVec2, t0: f64) {
    let half = 1e-3;
    let coarse = sweep(a, b, pos, &linspace(t0, half, 40));
    let fine = sweep(a, b, pos, &linspace(t0, half, 400));
    // A smooth function changes by ≤ L·Δθ: here Δθ = 5e-5 and 5e-6, L ~ 10 per radian.
    for (c, f, what) in [
        (coarse.0, fine.0, "normal"),
        (coarse.1, fine.1, "contact point"),
    ] {
        assert!(
            f <= 0.2 * c + 1e-12,
            "{what} jumps at {t0}: {c:e} then {f:e}"
        );
        assert!(c <= 1e-3, "{what} changes by {c:e} over a step of 5e-5 rad");
    }
    // And exactly at the event, the value lies between its neighbours' limits.
    let at = sweep(a, b, pos, &[t0 - 1e-9, t0, t0 + 1e-9]);
    assert!(
        at.0 <= 1e-6 && at.1 <= 1e-6,
        "jump at the event itself: {at:?}"
    );
}

#[test]
fn vertex_on_vertex_sweep_is_continuous() {
    // At the angle t0, a vertex of B sits exactly on the same-numbered vertex of A (the
    // overlap polygon has a vertex where four edges meet); sweeping B's angle moves it
    // across.
    let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    let t0 = 0.35;
    let corner = DVec2::new(0.5, 0.5);
    assert_continuous_through(&sq, &sq, corner - DVec2::from_angle(t0).rotate(corner), t0);
    let hex = ConvexPolygon::regular(6, 1.0).unwrap();
    let t0 = 0.3;
    assert_continuous_through(&hex, &hex, DVec2::X - DVec2::from_angle(t0), t0);
}

#[test]
fn parallel_edges_sweep_is_continuous() {
    // Facing edges become exactly parallel at angle 0 (the hexagons of a dense pack), with a
    // lateral offset so that the side edges are not collinear.
    let hex = ConvexPolygon::regular(6, 1.0).unwrap();
    let apothem = 3f64.sqrt() / 2.0;
    // Regular hexagons with a vertex on +x face each other across the direction at 30°.
    let face = DVec2::from_angle(std::f64::consts::PI / 6.0);
    let pos = face * (2.0 * apothem - 0.01) + face.perp() * 0.2;
    assert_continuous_through(&hex, &hex, pos, 0.0);
    let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    assert_continuous_through(&sq, &sq, DVec2::new(0.98, 0.3), 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    /// The warm-started overlap equals the cold one along random trajectories that make,
    /// keep and break contacts (the cache carried from step to step).
    #[test]
    fn warm_start_matches_cold(
        a in prop_oneof![convex_polygon(), regular_polygon(), large_polygon()],
        b in prop_oneof![convex_polygon(), regular_polygon()],
        start in near_pose(1.6), drift in (-0.05f64..0.05, -0.05f64..0.05, -0.05f64..0.05),
        slow in 0i32..4,
    ) {
        // Drifts from 5e-2 down to 5e-6 per step: slow ones keep the boundary of the
        // overlap for many steps (the warm path), fast ones change it (the fallback).
        let f = 10f64.powi(-slow);
        let drift = (drift.0 * f, drift.1 * f, drift.2 * f);
        let mut cache = dem_geom::OverlapCache::default();
        for step in 0..60 {
            let t = step as f64;
            let pb = Pose::new(start.position + DVec2::new(drift.0, drift.1) * t, start.angle + drift.2 * t);
            let (va, vb) = (rotated(&a, 0.0), rotated(&b, pb.angle));
            let warm = dem_geom::overlap_relative_cached(&va, &vb, pb.position, &mut cache);
            let cold = dem_geom::overlap_relative(&va, &vb, pb.position);
            let tol = area_tol(&a, &b);
            match (warm, cold) {
                (Some(w), Some(c)) => {
                    prop_assert!((w.area - c.area).abs() <= tol, "step {step}: {} vs {}", w.area, c.area);
                    let size = a.bounding_radius().max(b.bounding_radius());
                    prop_assert!((w.normal * w.contact_line_length - c.normal * c.contact_line_length).length() <= 1e-10 * size);
                    if c.contact_line_length > 1e-6 * size {
                        prop_assert!((w.contact_point - c.contact_point).length() <= 1e-9 * size);
                    }
                }
                (None, None) => prop_assert!(cache.is_empty()),
                (w, c) => {
                    let area = w.or(c).unwrap().area;
                    prop_assert!(area <= tol, "step {step}: one-sided overlap {area:e}");
                }
            }
        }
    }
}

fn rotated(p: &ConvexPolygon, angle: f64) -> Vec<DVec2> {
    let r = DVec2::from_angle(angle);
    p.vertices().iter().map(|v| r.rotate(*v)).collect()
}
