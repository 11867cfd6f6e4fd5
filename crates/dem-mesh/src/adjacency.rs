//! Shared edges between the particles of a specimen.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::geom::bounds;
use dem_geom::planar::cross;

/// Tolerance, relative to the specimen's length scale, on the distance of an edge's ends to
/// the other particle's edge line, and the shortest shared edge that is listed.
///
/// ```
/// use dem_mesh::{ADJACENCY_TOLERANCE, hexagon_packing};
/// let s = hexagon_packing(1, 2, 0.01, 0.0).unwrap();
/// assert!(s.adjacency()[0].length > ADJACENCY_TOLERANCE * s.length_scale());
/// ```
pub const ADJACENCY_TOLERANCE: f64 = 1e-9;

/// An edge shared by two particles: the pair that cohesion bonds.
///
/// For a tessellation both ends lie on the boundaries of both particles. For a packing with
/// a gap between facing parallel faces (glued hexagons) they lie on the mid-line between the
/// two faces, and [`gap`](Self::gap) is the faces' distance.
///
/// ```
/// use dem_mesh::{SharedEdge, glam::DVec2};
/// let e = SharedEdge { pair: [0, 1], endpoints: [DVec2::ZERO, DVec2::new(0.0, 2.0)],
///                      length: 2.0, gap: 0.0 };
/// assert_eq!(e.midpoint(), DVec2::new(0.0, 1.0));
/// assert_eq!(e.normal(), DVec2::new(1.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SharedEdge {
    /// The two particles, `pair[0] < pair[1]`.
    pub pair: [u32; 2],
    /// The ends of the common segment, in the counter-clockwise sense of particle
    /// `pair[0]`'s boundary.
    pub endpoints: [DVec2; 2],
    /// The length `|endpoints[1] − endpoints[0]|`: the beam height h of the cohesion
    /// models.
    pub length: f64,
    /// The distance between the two faces (0 for a tessellation).
    pub gap: f64,
}

impl SharedEdge {
    /// The midpoint of the shared segment.
    ///
    /// ```
    /// # use dem_mesh::{SharedEdge, glam::DVec2};
    /// let e = SharedEdge { pair: [0, 1], endpoints: [DVec2::ZERO, DVec2::X], length: 1.0,
    ///                      gap: 0.0 };
    /// assert_eq!(e.midpoint(), DVec2::new(0.5, 0.0));
    /// ```
    pub fn midpoint(&self) -> DVec2 {
        (self.endpoints[0] + self.endpoints[1]) * 0.5
    }

    /// The unit normal of the segment pointing from `pair[0]` towards `pair[1]`.
    ///
    /// ```
    /// # use dem_mesh::{SharedEdge, glam::DVec2};
    /// let e = SharedEdge { pair: [0, 1], endpoints: [DVec2::X, DVec2::ZERO], length: 1.0,
    ///                      gap: 0.0 };
    /// assert_eq!(e.normal(), DVec2::new(0.0, 1.0));
    /// ```
    pub fn normal(&self) -> DVec2 {
        let d = self.endpoints[1] - self.endpoints[0];
        let l = d.length();
        if l > 0.0 {
            DVec2::new(d.y, -d.x) / l
        } else {
            DVec2::ZERO
        }
    }
}

/// All shared edges of the counter-clockwise polygons `polys` (world coordinates).
///
/// Two particles share an edge when an edge of each lies on one line (within
/// `tol` = [`ADJACENCY_TOLERANCE`]·`scale`), the two run in opposite directions, their
/// distance is at most `max_gap` (+ `tol`), and the overlap of their projections is longer
/// than `tol`. Sorted by pair.
pub(crate) fn shared_edges(polys: &[Vec<DVec2>], scale: f64, max_gap: f64) -> Vec<SharedEdge> {
    let tol = ADJACENCY_TOLERANCE * scale;
    let reach = max_gap + tol;
    let boxes: Vec<(DVec2, DVec2)> = polys
        .iter()
        .map(|p| {
            if p.is_empty() {
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY))
            } else {
                bounds(p)
            }
        })
        .collect();
    // Sweep and prune along x.
    let mut order: Vec<usize> = (0..polys.len()).filter(|&i| !polys[i].is_empty()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x).then(a.cmp(&b)));
    let mut out = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].0.x > boxes[i].1.x + reach {
                break;
            }
            if boxes[j].0.y > boxes[i].1.y + reach || boxes[i].0.y > boxes[j].1.y + reach {
                continue;
            }
            let (a, b) = if i < j { (i, j) } else { (j, i) };
            if let Some(e) = shared_edge(&polys[a], &polys[b], tol, max_gap) {
                out.push(SharedEdge {
                    pair: [a as u32, b as u32],
                    ..e
                });
            }
        }
    }
    out.sort_by_key(|e| e.pair);
    out
}

/// The common segment of the boundaries of two counter-clockwise polygons, if any.
fn shared_edge(p: &[DVec2], q: &[DVec2], tol: f64, max_gap: f64) -> Option<SharedEdge> {
    join_collinear(&facing_parts(p, q, tol, max_gap), tol)
}

/// The part of an edge of one polygon that an antiparallel edge of the other faces: its
/// ends, in the first polygon's direction, and the faces' gap.
type Part = (DVec2, DVec2, f64);

/// The overlapping parts of the antiparallel edge pairs of `p` and `q`, in p's direction.
fn facing_parts(p: &[DVec2], q: &[DVec2], tol: f64, max_gap: f64) -> Vec<Part> {
    let mut parts = Vec::new();
    let (n, m) = (p.len(), q.len());
    for s in 0..n {
        let (a, b) = (p[s], p[(s + 1) % n]);
        let e = b - a;
        let len = e.length();
        if len <= tol {
            continue;
        }
        let u = e / len;
        let edge = Edge {
            a,
            b,
            e,
            len,
            u,
            out_n: DVec2::new(u.y, -u.x),
        };
        for t in 0..m {
            parts.extend(edge.facing(q[t], q[(t + 1) % m], tol, max_gap));
        }
    }
    parts
}

/// An edge a → b of a counter-clockwise polygon.
struct Edge {
    a: DVec2,
    b: DVec2,
    /// b − a.
    e: DVec2,
    /// |b − a|.
    len: f64,
    /// The unit direction.
    u: DVec2,
    /// The outward unit normal.
    out_n: DVec2,
}

impl Edge {
    /// The part of this edge that the edge c → d of the other polygon faces: c → d runs the
    /// other way, lies parallel within `tol` at a distance of at most `max_gap` (+ `tol`)
    /// outside, and the overlap of the projections is longer than `tol`. With a gap the
    /// part lies on the mid-line between the faces.
    fn facing(&self, c: DVec2, d: DVec2, tol: f64, max_gap: f64) -> Option<Part> {
        let Self {
            a,
            b,
            e,
            len,
            u,
            out_n,
        } = *self;
        if u.dot(d - c) >= 0.0 {
            return None;
        }
        let hc = out_n.dot(c - a);
        let hd = out_n.dot(d - a);
        if hc < -tol || hd < -tol || hc > max_gap + tol || hd > max_gap + tol {
            return None;
        }
        if (hc - hd).abs() > tol {
            return None;
        }
        let (tc, td) = (u.dot(c - a), u.dot(d - a));
        let lo = tc.min(td).max(0.0);
        let hi = tc.max(td).min(len);
        if hi - lo <= tol {
            return None;
        }
        let gap = if max_gap > 0.0 {
            (0.5 * (hc + hd)).max(0.0)
        } else {
            0.0
        };
        let at = |x: f64| -> DVec2 {
            let base = if x <= 0.0 {
                a
            } else if x >= len {
                b
            } else {
                a + e * (x / len)
            };
            if gap > 0.0 {
                base + out_n * (0.5 * gap)
            } else {
                base
            }
        };
        Some((at(lo), at(hi), gap))
    }
}

/// The shared edge from the facing `parts`: the longest part fixes the line; collinear
/// parts on it (one segment split by collinear vertices) are joined to it. `None` without
/// parts or if the result is not longer than `tol`.
fn join_collinear(parts: &[Part], tol: f64) -> Option<SharedEdge> {
    let &(r0, r1, gap) = parts.iter().max_by(|x, y| {
        (x.1 - x.0)
            .length_squared()
            .total_cmp(&(y.1 - y.0).length_squared())
    })?;
    let u = (r1 - r0).normalize();
    let off = |x: DVec2| cross(u, x - r0).abs();
    let (mut lo, mut hi) = (0.0, u.dot(r1 - r0));
    let (mut p_lo, mut p_hi) = (r0, r1);
    for &(p0, p1, _) in parts {
        if off(p0) > tol || off(p1) > tol {
            continue;
        }
        for x in [p0, p1] {
            let t = u.dot(x - r0);
            if t < lo {
                lo = t;
                p_lo = x;
            }
            if t > hi {
                hi = t;
                p_hi = x;
            }
        }
    }
    let length = (p_hi - p_lo).length();
    (length > tol).then_some(SharedEdge {
        pair: [0, 0],
        endpoints: [p_lo, p_hi],
        length,
        gap,
    })
}

/// The length of the edge shared by two counter-clockwise polygons (0 if none).
pub(crate) fn shared_length(p: &[DVec2], q: &[DVec2], scale: f64) -> f64 {
    shared_edge(p, q, ADJACENCY_TOLERANCE * scale, 0.0).map_or(0.0, |e| e.length)
}
