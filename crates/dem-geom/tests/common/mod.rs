//! Shared helpers of the geometry tests: an independent reference clipper and generators.
#![allow(dead_code)]

use dem_geom::{ConvexPolygon, Pose, glam::DVec2};
use proptest::prelude::*;

pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Sutherland–Hodgman clip of `subject` by every edge of the convex CCW `clipper`. Each
/// output vertex carries a label for the edge that starts at it: `Some(k)` when that edge
/// lies on clipper edge `k`, `None` when it is (part of) an edge of the subject.
///
/// This is the textbook O(n·m) algorithm, written independently of the library's
/// half-plane intersection, used as the reference for areas and contact line vectors.
pub fn clip_reference(subject: &[DVec2], clipper: &[DVec2]) -> Vec<(DVec2, Option<usize>)> {
    let mut poly: Vec<(DVec2, Option<usize>)> = subject.iter().map(|v| (*v, None)).collect();
    let n = clipper.len();
    for k in 0..n {
        if poly.is_empty() {
            break;
        }
        let a = clipper[k];
        let b = clipper[(k + 1) % n];
        let d = |p: DVec2| cross(b - a, p - a); // >= 0 inside
        let mut out = Vec::with_capacity(poly.len() + 1);
        for i in 0..poly.len() {
            let (cur, lab) = poly[i];
            let (nxt, _) = poly[(i + 1) % poly.len()];
            let (dc, dn) = (d(cur), d(nxt));
            if dc >= 0.0 {
                out.push((cur, lab));
                if dn < 0.0 {
                    out.push((cur + (nxt - cur) * (dc / (dc - dn)), Some(k)));
                }
            } else if dn >= 0.0 {
                out.push((cur + (nxt - cur) * (dc / (dc - dn)), lab));
            }
        }
        poly = out;
    }
    poly
}

/// The signed area by the shoelace formula about the first vertex.
pub fn shoelace(v: &[DVec2]) -> f64 {
    dem_geom::planar::signed_area(v)
}

/// Points from coordinate pairs: vertex lists written compactly.
pub fn points(xy: &[(f64, f64)]) -> Vec<DVec2> {
    xy.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
}

/// The L of the tests: the 2 × 2 square without its upper-right unit quadrant, CCW.
pub fn l_shape() -> Vec<DVec2> {
    points(&[
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
    ])
}

/// A small deterministic generator (xorshift64*), so that the tests need no seed handling.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    /// Uniform in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        ((self.uniform() * n as f64) as usize).min(n - 1)
    }
    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }
}

/// Reference area of A ∩ B and the contact line vector S (outward normals × lengths of the
/// overlap edges on A's boundary), from the reference clipper.
pub fn reference_overlap(a: &[DVec2], b: &[DVec2]) -> (f64, DVec2) {
    let poly = clip_reference(b, a);
    let verts: Vec<DVec2> = poly.iter().map(|p| p.0).collect();
    let area = shoelace(&verts).max(0.0);
    let mut s = DVec2::ZERO;
    for i in 0..poly.len() {
        if poly[i].1.is_some() {
            let e = poly[(i + 1) % poly.len()].0 - poly[i].0;
            s += DVec2::new(e.y, -e.x);
        }
    }
    (area, s)
}

pub fn world(p: &ConvexPolygon, pose: &Pose) -> Vec<DVec2> {
    p.world_vertices(pose).collect()
}

/// `n` points on the ellipse of semi-axes `sx`, `sy`, starting at angle `phase`, the
/// angular steps in proportion to `gaps[..n]`: the polygon, if they make a valid one.
fn ellipse_polygon(n: usize, gaps: &[f64], sx: f64, sy: f64, phase: f64) -> Option<ConvexPolygon> {
    let total: f64 = gaps[..n].iter().sum();
    let mut angle = phase;
    let mut v = Vec::with_capacity(n);
    for g in &gaps[..n] {
        v.push(DVec2::new(sx * angle.cos(), sy * angle.sin()));
        angle += std::f64::consts::TAU * g / total;
    }
    ConvexPolygon::new(&v).ok()
}

/// A random convex polygon: `n` points on an ellipse at sorted random angles (with a
/// minimum gap), optionally with very short edges.
pub fn convex_polygon() -> impl Strategy<Value = ConvexPolygon> {
    (
        3usize..=10,
        prop::collection::vec(0.05f64..1.0, 10),
        0.3f64..1.5,
        0.3f64..1.5,
        0.0f64..std::f64::consts::TAU,
    )
        .prop_filter_map("degenerate", |(n, gaps, sx, sy, phase)| {
            ellipse_polygon(n, &gaps, sx, sy, phase)
        })
}

/// Convex polygons with 11 to 32 vertices: pairs of them take the linear-time
/// classification (rotating pointers) instead of the all-pairs one of small polygons.
pub fn large_polygon() -> impl Strategy<Value = ConvexPolygon> {
    (
        11usize..=32,
        prop::collection::vec(0.2f64..1.0, 32),
        0.3f64..1.5,
        0.3f64..1.5,
        0.0f64..std::f64::consts::TAU,
    )
        .prop_filter_map("degenerate", |(n, gaps, sx, sy, phase)| {
            ellipse_polygon(n, &gaps, sx, sy, phase).filter(|p| p.vertex_count() > 10)
        })
}

/// Convex polygons with some very short edges (turning angles down to 1e-7 rad).
pub fn spiky_polygon() -> impl Strategy<Value = ConvexPolygon> {
    (
        4usize..=10,
        prop::collection::vec(prop_oneof![0.05f64..1.0, 1e-7f64..1e-5], 10),
        0.3f64..1.5,
        0.3f64..1.5,
    )
        .prop_filter_map("degenerate", |(n, gaps, sx, sy)| {
            let total: f64 = gaps[..n].iter().sum();
            let mut angle = 0.0f64;
            let mut v = Vec::with_capacity(n);
            for g in &gaps[..n] {
                v.push(DVec2::new(sx * angle.cos(), sy * angle.sin()));
                angle += std::f64::consts::TAU * g / total;
            }
            ConvexPolygon::new(&v).ok()
        })
}

/// A tiny angle: zero, or around the parallel-edge tolerances.
pub fn tiny_angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        (-14i32..-6, any::<bool>()).prop_map(|(e, s)| if s { 1.0 } else { -1.0 } * 10f64.powi(e)),
    ]
}

/// Regular polygons and rectangles: the shapes whose edges line up exactly.
pub fn regular_polygon() -> impl Strategy<Value = ConvexPolygon> {
    prop_oneof![
        (3usize..=8, 0.5f64..1.5).prop_map(|(n, r)| ConvexPolygon::regular(n, r).unwrap()),
        (0.3f64..1.5, 0.3f64..1.5).prop_map(|(w, h)| ConvexPolygon::rectangle(w, h).unwrap()),
    ]
}

/// A pose of B near a pose of A so that the two often overlap.
pub fn near_pose(reach: f64) -> impl Strategy<Value = Pose> {
    (-reach..reach, -reach..reach, -3.2f64..3.2)
        .prop_map(|(x, y, a)| Pose::new(DVec2::new(x, y), a))
}
