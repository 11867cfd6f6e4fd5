//! The overlap of two convex polygons: overlap polygon, area A₀, contact line, normal and
//! contact point (paper Section 3, Fig. 1).
//!
//! # Algorithm
//! The overlap `O = A ∩ B` of two convex polygons is the intersection of the half-planes of
//! their `n + m` edges, whose directions are already sorted by angle around each polygon.
//! [`overlap_relative`] computes it in O(n + m) without touching the heap:
//!
//! 1. **Classification.** For every edge of A, the extreme vertices of B along the edge's
//!    outward normal are tracked by two pointers that only move forward as the edge normal
//!    turns (rotating calipers), and likewise for the edges of B against A. An edge whose
//!    half-plane excludes the other polygon entirely is a separating axis: no overlap
//!    (touching without area counts as no overlap). An edge whose half-plane holds the other
//!    polygon with a margin cannot bound `O` and is dropped; the others "cut".
//! 2. **Half-plane intersection.** The cutting edges of both polygons are merged by angle and
//!    intersected with the incremental deque algorithm; exactly parallel edges of A and B
//!    that point the same way keep the tighter one, or become one edge on *both* boundaries
//!    ([`EdgeOrigin::Both`]) when they coincide. A line leaves the front of the deque only
//!    when the new line has turned by more than half a turn from the line after it (in
//!    exact arithmetic the front vertex cannot be cut off otherwise): where several edge
//!    lines pass through one point (a vertex exactly on a vertex), round-off may put the
//!    same point outside the new line as the front vertex and inside it as the back vertex,
//!    and a test on the vertex alone would drop a line that still bounds `O` elsewhere.
//! 3. **Summary.** One pass over the edges of `O` gives A₀, the centroid, and the contact
//!    line vector below.
//!
//! # The contact line, normal and contact point
//! The edges of `O` lie on the boundary of A (inside B) or of B (inside A); where ∂O changes
//! from one to the other, the boundaries cross. In the common case there are two crossings
//! P₁, P₂: the *contact line* is the segment P₁P₂, its length is b₀, the normal **n** is
//! perpendicular to it, pointing from A to B, and the *contact point* is its midpoint
//! (paper Fig. 1).
//!
//! The rule used for every case, degenerate or not, generalises that definition:
//!
//! * **S** = Σ (outward normal × length) over the edges of O on ∂A, an edge on both
//!   boundaries counting one half. For two crossings, **S** is the contact line P₁P₂ turned
//!   by 90°, so `b₀ = |S|` and `n = S/|S|`; with more crossings (deep or odd overlaps) the
//!   chords of all chains add up.
//! * **S** is exactly minus the gradient of A₀ with respect to the position of B (moving B by
//!   δ**x** changes A₀ by −**S**·δ**x**), so the Feng–Owen force `E·A₀·b₀·n` (eq. 7) is
//!   the gradient of ½E A₀² in every configuration.
//! * The line of action is that of a uniform pressure on those edges (the moment M is summed
//!   with **S**); the force of eq. 7 applied on it gives the exact torque of the potential.
//! * The contact point is the point of the line of action closest to a weighted mean of the
//!   crossing points, each crossing weighted by the shorter of the two chains that meet
//!   there. With two crossings this is exactly the midpoint of P₁P₂; a chain that appears
//!   or vanishes has zero weight, so the point moves continuously.
//! * When |**S**| is below 10⁻⁹ of the polygons' size (one polygon inside the other, or a
//!   thin polygon piercing the other symmetrically), **S** carries no direction: the normal
//!   then falls back to the direction from A's reference point to B's, and the contact
//!   point to the centroid of O. `b₀ = |S|` is kept, so eq. 7 stays the gradient of its
//!   potential.
//! * Swapping A and B reverses **n** and keeps A₀, b₀ and the contact point.
//!
//! All tolerances are relative to the polygons' size (their longest edge).

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::planar::{cross, signed_area};
use crate::{ConvexPolygon, MAX_VERTICES, Pose};

/// Capacity of the work arrays: every edge of both polygons.
const MAX_LINES: usize = 2 * MAX_VERTICES;
/// A half-plane is dropped only if it holds the other polygon with this margin
/// (relative to its edge length squared).
const REDUNDANT_TOL: f64 = 1e-9;
/// |sin| of the angle below which two edge directions count as parallel.
const PARALLEL_TOL: f64 = 1e-12;
/// Distance (relative to size) below which two parallel edges count as the same line.
const COINCIDENT_TOL: f64 = 1e-12;
/// |S| (relative to size) below which S has no usable direction.
const DIRECTION_TOL: f64 = 1e-9;

/// Which boundary an edge of the overlap polygon lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EdgeOrigin {
    /// On edge `k` (from vertex k to vertex k+1) of the first polygon, A.
    A(u16),
    /// On edge `k` of the second polygon, B (for a wall: 0 its face, 1 and 2 its ends).
    B(u16),
    /// On edge `.0` of A and edge `.1` of B at once (collinear edges pointing the same way).
    Both(u16, u16),
}

impl Default for EdgeOrigin {
    fn default() -> Self {
        Self::A(0)
    }
}

impl EdgeOrigin {
    /// The weight of the edge in the contact line vector S: 1 on A, ½ on both, 0 on B.
    fn weight_a(self) -> f64 {
        match self {
            Self::A(_) => 1.0,
            Self::Both(..) => 0.5,
            Self::B(_) => 0.0,
        }
    }

    /// The same edge seen with A and B swapped.
    ///
    /// ```
    /// use dem_geom::EdgeOrigin;
    /// assert_eq!(EdgeOrigin::A(3).swapped(), EdgeOrigin::B(3));
    /// assert_eq!(EdgeOrigin::Both(1, 2).swapped(), EdgeOrigin::Both(2, 1));
    /// ```
    pub fn swapped(self) -> Self {
        match self {
            Self::A(k) => Self::B(k),
            Self::B(k) => Self::A(k),
            Self::Both(a, b) => Self::Both(b, a),
        }
    }

    fn same_side(self, other: Self) -> bool {
        std::mem::discriminant(&self) == std::mem::discriminant(&other)
    }
}

/// A point where the boundary of the overlap polygon passes from one polygon's boundary to
/// the other's: a crossing of ∂A and ∂B.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// The crossing point.
    pub point: DVec2,
    /// The edge of the overlap polygon that ends here (counter-clockwise order).
    pub from: EdgeOrigin,
    /// The edge that starts here.
    pub to: EdgeOrigin,
}

/// The result of an overlap test: the quantities of Fig. 1 of the paper.
///
/// Points are in the frame of the call ([`overlap`] gives world coordinates,
/// [`overlap_relative`] coordinates relative to A's reference point).
///
/// ```
/// use dem_geom::{ConvexPolygon, Pose, overlap, glam::DVec2};
/// let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
/// // B above A, overlapping by 0.1 and shifted sideways by 0.25: the boundaries cross at
/// // (−0.25, 0.5) (B's left edge through A's top) and (0.5, 0.4) (A's right edge through
/// // B's bottom); the contact line joins them.
/// let o = overlap(&sq, &Pose::default(), &sq, &Pose::from_position(DVec2::new(0.25, 0.9)))
///     .unwrap();
/// assert!((o.area - 0.75 * 0.1).abs() < 1e-15);
/// let (p1, p2) = (DVec2::new(-0.25, 0.5), DVec2::new(0.5, 0.4));
/// assert!((o.contact_line_length - (p2 - p1).length()).abs() < 1e-15);
/// assert!((o.normal - DVec2::new(0.1, 0.75).normalize()).length() < 1e-15);
/// assert!((o.contact_point - (p1 + p2) / 2.0).length() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Overlap {
    /// The overlap area A₀.
    pub area: f64,
    /// The centroid of the overlap polygon.
    pub centroid: DVec2,
    /// The unit contact normal **n**, pointing from A to B.
    pub normal: DVec2,
    /// The contact point: the midpoint of the contact line (see the module docs for the
    /// general rule).
    pub contact_point: DVec2,
    /// The contact line length b₀ = |**S**|.
    pub contact_line_length: f64,
    /// How many times the boundaries cross (2 in the common case). The crossing points
    /// themselves, with the edges involved, come from [`overlap_polygon`] and
    /// [`OverlapPolygon::crossings`].
    pub crossing_count: u16,
}

impl Overlap {
    /// The unit tangent **t**: the normal turned by +90°.
    ///
    /// ```
    /// # use dem_geom::{Overlap, glam::DVec2};
    /// let o = Overlap { normal: DVec2::X, ..Default::default() };
    /// assert_eq!(o.tangent(), DVec2::Y);
    /// ```
    pub fn tangent(&self) -> DVec2 {
        self.normal.perp()
    }

    /// The two ends of the contact line: the segment of length b₀ through the contact point,
    /// perpendicular to the normal (the segment P₁P₂ itself when the boundaries cross twice).
    ///
    /// ```
    /// # use dem_geom::{Overlap, glam::DVec2};
    /// let o = Overlap { normal: DVec2::Y, contact_point: DVec2::ZERO,
    ///                   contact_line_length: 2.0, ..Default::default() };
    /// assert_eq!(o.contact_line(), [DVec2::new(1.0, 0.0), DVec2::new(-1.0, 0.0)]);
    /// ```
    pub fn contact_line(&self) -> [DVec2; 2] {
        let h = 0.5 * self.contact_line_length * self.tangent();
        [self.contact_point - h, self.contact_point + h]
    }

    /// The same overlap with every point moved by `d`.
    ///
    /// ```
    /// # use dem_geom::{Overlap, glam::DVec2};
    /// let o = Overlap::default().translated(DVec2::X);
    /// assert_eq!(o.contact_point, DVec2::X);
    /// ```
    pub fn translated(mut self, d: DVec2) -> Self {
        self.centroid += d;
        self.contact_point += d;
        self
    }
}

/// The overlap polygon itself, with the origin of each edge; filled by
/// [`overlap_polygon`]. Reuse one value across calls: after the first calls no allocation
/// happens.
///
/// ```
/// use dem_geom::{ConvexPolygon, OverlapPolygon, Pose, overlap_polygon, glam::DVec2};
/// let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
/// let mut poly = OverlapPolygon::default();
/// let pb = Pose::new(DVec2::new(0.8, 0.0), 0.3);
/// let o = overlap_polygon(&sq, &Pose::default(), &sq, &pb, &mut poly).unwrap();
/// assert_eq!(poly.edge_origins().len(), poly.vertices().len());
/// assert!((poly.area() - o.area).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OverlapPolygon {
    vertices: Vec<DVec2>,
    origins: Vec<EdgeOrigin>,
}

impl OverlapPolygon {
    /// The vertices, counter-clockwise; edge `k` runs from vertex `k` to vertex `k + 1`.
    ///
    /// ```
    /// # use dem_geom::OverlapPolygon;
    /// assert!(OverlapPolygon::default().vertices().is_empty());
    /// ```
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// Where each edge lies (same indexing as the edges).
    ///
    /// ```
    /// # use dem_geom::OverlapPolygon;
    /// assert!(OverlapPolygon::default().edge_origins().is_empty());
    /// ```
    pub fn edge_origins(&self) -> &[EdgeOrigin] {
        &self.origins
    }

    /// The area by the shoelace formula (0 when empty).
    ///
    /// ```
    /// # use dem_geom::OverlapPolygon;
    /// assert_eq!(OverlapPolygon::default().area(), 0.0);
    /// ```
    pub fn area(&self) -> f64 {
        signed_area(&self.vertices)
    }

    /// All crossings of the two boundaries, counter-clockwise.
    ///
    /// ```
    /// # use dem_geom::{ConvexPolygon, OverlapPolygon, Pose, overlap_polygon, glam::DVec2};
    /// let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    /// let mut poly = OverlapPolygon::default();
    /// overlap_polygon(&sq, &Pose::default(), &sq, &Pose::new(DVec2::new(0.9, 0.3), 0.2),
    ///                 &mut poly).unwrap();
    /// assert_eq!(poly.crossings().count(), 2);
    /// ```
    pub fn crossings(&self) -> impl Iterator<Item = Crossing> + '_ {
        let n = self.origins.len();
        (0..n).filter_map(move |k| {
            let from = self.origins[(k + n - 1) % n];
            let to = self.origins[k];
            (!from.same_side(to)).then_some(Crossing {
                point: self.vertices[k],
                from,
                to,
            })
        })
    }

    fn clear(&mut self) {
        self.vertices.clear();
        self.origins.clear();
    }
}

#[inline]
fn next(k: usize, n: usize) -> usize {
    if k + 1 == n { 0 } else { k + 1 }
}

/// Whether the direction lies in the lower half turn [π, 2π).
#[inline]
fn lower_half(d: DVec2) -> bool {
    d.y < 0.0 || (d.y == 0.0 && d.x < 0.0)
}

/// Angular order of directions on [0, 2π).
#[inline]
fn angle_less(d1: DVec2, d2: DVec2) -> bool {
    let (h1, h2) = (lower_half(d1), lower_half(d2));
    if h1 != h2 { h2 } else { cross(d1, d2) > 0.0 }
}

/// Where a line of the half-plane intersection comes from: an edge of A or of B, possibly
/// merged with a coincident edge of B.
#[derive(Clone, Copy, Default)]
struct LineRef {
    /// 0 for A, 1 for B.
    side: u8,
    index: u8,
    /// The index of a coincident B edge (for an A line), or `NONE`.
    partner: u8,
}

const NONE: u8 = u8::MAX;

impl LineRef {
    fn origin(self) -> EdgeOrigin {
        match (self.side, self.partner) {
            (0, NONE) => EdgeOrigin::A(self.index as u16),
            (0, p) => EdgeOrigin::Both(self.index as u16, p as u16),
            _ => EdgeOrigin::B(self.index as u16),
        }
    }
}

/// A directed line: the half-plane is its left side.
#[derive(Clone, Copy, Default)]
struct Line {
    p: DVec2,
    d: DVec2,
}

impl Line {
    #[inline(always)]
    fn outside(&self, x: DVec2) -> bool {
        cross(self.d, x - self.p) < 0.0
    }
    #[inline(always)]
    fn intersect(&self, o: &Line) -> DVec2 {
        self.p + self.d * (cross(o.d, self.p - o.p) / cross(self.d, o.d))
    }
}

/// The edges of one polygon that cut the other, in counter-clockwise order.
struct Cuts {
    idx: [u8; MAX_VERTICES],
    len: usize,
}

/// Classifies the edges of `p` (vertices `p`, CCW) against the polygon `q` shifted by
/// `q_off`. Returns `None` when an edge of `p` separates the two.
/// `scale2` is raised to the largest squared edge length seen.
#[inline]
fn classify(p: &[DVec2], q: &[DVec2], q_off: DVec2, scale2: &mut f64) -> Option<Cuts> {
    let (n, m) = (p.len(), q.len());
    let mut cuts = Cuts {
        idx: [0; MAX_VERTICES],
        len: 0,
    };
    // Outward normal of edge 0 of p and the extreme vertices of q along it.
    let mut hi = 0usize;
    let mut lo = 0usize;
    {
        let e = p[next(0, n)] - p[0];
        let nrm = DVec2::new(e.y, -e.x);
        let mut vhi = nrm.dot(q[0]);
        let mut vlo = vhi;
        for (j, v) in q.iter().enumerate().skip(1) {
            let d = nrm.dot(*v);
            if d > vhi {
                vhi = d;
                hi = j;
            }
            if d < vlo {
                vlo = d;
                lo = j;
            }
        }
    }
    // Pointer steps are bounded so that bad input cannot loop forever.
    let mut budget = 2 * m + n;
    for k in 0..n {
        let e = p[next(k, n)] - p[k];
        let nrm = DVec2::new(e.y, -e.x);
        let mut vhi = nrm.dot(q[hi]);
        while budget > 0 {
            let j = next(hi, m);
            let d = nrm.dot(q[j]);
            if d > vhi {
                vhi = d;
                hi = j;
                budget -= 1;
            } else {
                break;
            }
        }
        let mut vlo = nrm.dot(q[lo]);
        while budget > 0 {
            let j = next(lo, m);
            let d = nrm.dot(q[j]);
            if d < vlo {
                vlo = d;
                lo = j;
                budget -= 1;
            } else {
                break;
            }
        }
        let base = nrm.dot(p[k] - q_off);
        let len2 = e.length_squared();
        *scale2 = scale2.max(len2);
        // q lies entirely on the outer side (or touches): separating axis.
        if vlo - base >= 0.0 {
            return None;
        }
        // Keep the edge unless q is inside its half-plane with a margin.
        if vhi - base >= -REDUNDANT_TOL * len2 {
            cuts.idx[cuts.len] = k as u8;
            cuts.len += 1;
        }
    }
    Some(cuts)
}

/// Largest `n·m` for which [`classify_small`] is used.
const SMALL_PRODUCT: usize = 100;

/// Classifies the edges of both polygons at once by evaluating every vertex against every
/// edge line (2·n·m dot products, branch-free), which for small polygons is faster than the
/// rotating pointers of [`classify`] and allows a finer test: an edge is kept only if its
/// line cuts the other polygon *and* the edge segment is not separated from the other
/// polygon by one of its edge lines (both ends strictly outside it). An edge segment that
/// does not meet the other polygon cannot bound the overlap.
#[inline]
fn classify_small(
    a: &[DVec2],
    b: &[DVec2],
    offset: DVec2,
    scale2: &mut f64,
) -> Option<(Cuts, Cuts)> {
    let (sep_b, stick_a) = sweep_small(a, b, offset, scale2)?;
    let (sep_a, stick_b) = sweep_small(b, a, -offset, scale2)?;
    Some((
        keep_edges(a.len(), stick_a, sep_a),
        keep_edges(b.len(), stick_b, sep_b),
    ))
}

/// One half of [`classify_small`]: every vertex of `q` (shifted by `q_off`) against every
/// edge line of `p`. Returns `None` on a separating edge, else (bit j: edge j of `q` has
/// both ends strictly outside one edge line of `p`; bit k: `q` reaches beyond or onto the
/// edge line k of `p`).
#[inline(always)]
fn sweep_small(p: &[DVec2], q: &[DVec2], q_off: DVec2, scale2: &mut f64) -> Option<(u32, u32)> {
    let (n, m) = (p.len(), q.len());
    // Bounding radius of q about its reference point: an edge line whose half-plane holds
    // that circle with room to spare needs no look at q's vertices.
    let radius2 = q
        .iter()
        .map(|v| v.length_squared())
        .fold(0.0, |a: f64, b| if b > a { b } else { a });
    let mut separated = 0u32;
    let mut stick = 0u32;
    for k in 0..n {
        let e = p[next(k, n)] - p[k];
        let nrm = DVec2::new(e.y, -e.x);
        let len2 = e.length_squared();
        *scale2 = scale2.max(len2);
        let base = nrm.dot(p[k] - q_off);
        let tol = REDUNDANT_TOL * len2;
        // Signed distance (× |e|) of q's reference point from the line, and the circle's
        // reach. Well inside: no vertex of q reaches the line, nothing to record.
        // (Squared comparisons: no square roots in the loop.)
        let centre = -base;
        let reach2 = radius2 * len2;
        let inner = -centre - tol;
        if inner > 0.0 && inner * inner > reach2 {
            continue;
        }
        let outer = centre - tol;
        if outer > 0.0 && outer * outer > reach2 {
            // The whole circle lies outside: a separating axis.
            return None;
        }
        // Bit masks over the vertices of q: strictly inside (d < 0), reaching the line
        // (d ≥ −tol) and strictly outside by the margin (d > tol). Independent compares,
        // no min/max chains.
        let (mut inside, mut reach, mut row) = (0u32, 0u32, 0u32);
        let mut bit = 1u32;
        for v in q {
            let d = nrm.x * v.x + nrm.y * v.y - base;
            // `mask(c)` is all ones when c holds: no variable shifts in the loop.
            let mask = |c: bool| (c as u32).wrapping_neg();
            inside |= mask(d < 0.0) & bit;
            reach |= mask(d >= -tol) & bit;
            row |= mask(d > tol) & bit;
            bit <<= 1;
        }
        // No vertex strictly inside: a separating axis (NaN input lands here too).
        if inside == 0 {
            return None;
        }
        stick |= u32::from(reach != 0) << k;
        // Bit j of `row & next_bits`: vertices j and j + 1 both outside.
        let next_bits = (row >> 1) | ((row & 1) << (m - 1));
        separated |= row & next_bits;
    }
    Some((separated, stick))
}

/// The edges that both reach the other polygon's region (`stick`) and are not separated
/// from it (`separated`).
#[inline(always)]
fn keep_edges(n: usize, stick: u32, separated: u32) -> Cuts {
    let mut cuts = Cuts {
        idx: [0; MAX_VERTICES],
        len: 0,
    };
    let keep = stick & !separated;
    for k in 0..n {
        if keep & (1 << k) != 0 {
            cuts.idx[cuts.len] = k as u8;
            cuts.len += 1;
        }
    }
    cuts
}

/// Work arrays of the half-plane intersection for up to `N` lines.
///
/// The common case (a handful of cutting edges) runs with a small `N` so that the arrays
/// cost little to set up; larger cases use the full capacity.
struct HalfPlanes<const N: usize> {
    lines: [Line; N],
    refs: [LineRef; N],
    count: usize,
    /// The deque: indices into `lines`, live in `head..head + len`.
    dq: [u8; N],
    /// `vtx[i]`: the intersection of the deque lines at positions `i - 1` and `i`.
    vtx: [DVec2; N],
    head: usize,
    len: usize,
}

enum Parallel {
    /// Not parallel and pointing the same way.
    No,
    /// The old line is tighter: drop the new one.
    KeepOld,
    /// The new line is tighter: drop the old one.
    ReplaceOld,
    /// They coincide: one line on both boundaries.
    Merge,
}

/// Whether `l` runs against `m` (their directions opposite, parallel to round-off) with no
/// room between them: the region on the left of both is empty, or a strip narrower than
/// `coincident` — the shared edge of two cells of a tessellation, say. Their intersection
/// point is then ill-defined anywhere along them, so neither may be dropped for it.
#[inline]
fn facing_without_room(m: &Line, l: &Line, coincident: f64) -> bool {
    let c = cross(m.d, l.d);
    let (lm, ll) = (m.d.length_squared(), l.d.length_squared());
    m.d.dot(l.d) < 0.0
        && c * c <= PARALLEL_TOL * PARALLEL_TOL * lm * ll
        && cross(l.d, m.p - l.p) <= coincident * ll.sqrt()
}

/// Compares two lines that may be parallel and point the same way.
#[inline]
fn compare_parallel(old: &Line, new: &Line, coincident: f64, sides_differ: bool) -> Parallel {
    let c = cross(old.d, new.d);
    let l1sq = old.d.length_squared();
    if c * c > PARALLEL_TOL * PARALLEL_TOL * l1sq * new.d.length_squared()
        || old.d.dot(new.d) <= 0.0
    {
        return Parallel::No;
    }
    // Signed distance of the new line inside the old half-plane.
    let dist = cross(old.d, new.p - old.p) / l1sq.sqrt();
    if dist.abs() <= coincident && sides_differ {
        Parallel::Merge
    } else if dist > 0.0 {
        Parallel::ReplaceOld
    } else {
        Parallel::KeepOld
    }
}

impl<const N: usize> HalfPlanes<N> {
    /// Empty work arrays.
    #[inline(always)]
    fn empty() -> Self {
        Self {
            lines: [Line::default(); N],
            refs: [LineRef::default(); N],
            count: 0,
            dq: [0; N],
            vtx: [DVec2::ZERO; N],
            head: 0,
            len: 0,
        }
    }

    /// Merges the cutting edges of A and of B by direction angle.
    #[inline(always)]
    fn merge(&mut self, a: &[DVec2], b: &[DVec2], offset: DVec2, ca: &Cuts, cb: &Cuts) {
        let h = self;
        let edge = |poly: &[DVec2], k: u8, off: DVec2| {
            let k = k as usize;
            let p = poly[k];
            Line {
                p: p + off,
                d: poly[next(k, poly.len())] - p,
            }
        };
        let first = |poly: &[DVec2], cuts: &Cuts| {
            (1..cuts.len)
                .find(|&i| {
                    angle_less(
                        edge(poly, cuts.idx[i], DVec2::ZERO).d,
                        edge(poly, cuts.idx[i - 1], DVec2::ZERO).d,
                    )
                })
                .unwrap_or(0)
        };
        let (sa, sb) = (first(a, ca), first(b, cb));
        let (mut ia, mut ib) = (0, 0);
        let mut next_a = (ca.len > 0).then(|| edge(a, ca.idx[sa], DVec2::ZERO));
        let mut next_b = (cb.len > 0).then(|| edge(b, cb.idx[sb], offset));
        while let Some(take_a) = match (next_a, next_b) {
            (Some(la), Some(lb)) => Some(!angle_less(lb.d, la.d)),
            (Some(_), None) => Some(true),
            (None, Some(_)) => Some(false),
            (None, None) => None,
        } {
            let i = h.count;
            if take_a {
                h.lines[i] = next_a.expect("present");
                h.refs[i] = LineRef {
                    side: 0,
                    index: ca.idx[(sa + ia) % ca.len],
                    partner: NONE,
                };
                ia += 1;
                next_a = (ia < ca.len).then(|| edge(a, ca.idx[(sa + ia) % ca.len], DVec2::ZERO));
            } else {
                h.lines[i] = next_b.expect("present");
                h.refs[i] = LineRef {
                    side: 1,
                    index: cb.idx[(sb + ib) % cb.len],
                    partner: NONE,
                };
                ib += 1;
                next_b = (ib < cb.len).then(|| edge(b, cb.idx[(sb + ib) % cb.len], offset));
            }
            h.count += 1;
        }
    }

    #[inline(always)]
    fn line_at(&self, pos: usize) -> &Line {
        &self.lines[self.dq[pos] as usize]
    }

    /// Merges the lines at deque position `pos` (an old line) and `new` (coincident), keeping
    /// A's edge as the line and B's as its partner.
    fn merge_into(&mut self, pos: usize, new: usize) {
        let old = self.dq[pos] as usize;
        let (ia, ib) = if self.refs[old].side == 0 {
            (old, new)
        } else {
            (new, old)
        };
        self.refs[ia].partner = self.refs[ib].index;
        self.dq[pos] = ia as u8;
    }

    /// Runs the deque algorithm; `false` if the intersection has no interior.
    fn intersect(&mut self, coincident: f64) -> bool {
        for li in 0..self.count {
            if !self.push_line(li, coincident) {
                return false;
            }
        }
        self.close_chain(coincident) && self.turns_left()
    }

    /// Adds line `li` at the back of the deque: a parallel line of the same direction is
    /// kept, replaced or merged, lines that no longer bound the region are popped from both
    /// ends. `false` if the region left has no interior.
    #[inline(always)]
    fn push_line(&mut self, li: usize, coincident: f64) -> bool {
        let l = self.lines[li];
        if self.len > 0 {
            let back = self.head + self.len - 1;
            let sides_differ = self.refs[self.dq[back] as usize].side != self.refs[li].side;
            match compare_parallel(self.line_at(back), &l, coincident, sides_differ) {
                Parallel::No => {}
                Parallel::KeepOld => return true,
                Parallel::Merge => {
                    self.merge_into(back, li);
                    return true;
                }
                Parallel::ReplaceOld => self.len -= 1,
            }
        }
        // A line the new one faces with no room between is not made redundant by it: the
        // two leave no interior (round-off may put their common corner on either side).
        while self.len >= 2 && l.outside(self.vtx[self.head + self.len - 1]) {
            if facing_without_room(self.line_at(self.head + self.len - 1), &l, coincident) {
                return false;
            }
            self.len -= 1;
        }
        // The front is cut off only when the new line has turned by more than half a turn
        // from the second line: otherwise the chain's distance inside the new line falls
        // from the front to the back, and the back vertex, inside, puts the front inside
        // too. Tested on the vertex alone, a front vertex that round-off puts outside
        // while the back one, the same point, is inside (several edges through one
        // point: a vertex exactly on a vertex) would drop a line that still bounds the
        // overlap elsewhere.
        while self.len >= 2
            && l.outside(self.vtx[self.head + 1])
            && cross(self.line_at(self.head + 1).d, l.d) < 0.0
        {
            if facing_without_room(self.line_at(self.head), &l, coincident) {
                return false;
            }
            self.head += 1;
            self.len -= 1;
        }
        let pos = self.head + self.len;
        if self.len > 0 {
            let back = *self.line_at(pos - 1);
            // After the pops the new line turns by half a turn or more from the last, or
            // faces it with no room between: the region left has no interior.
            if cross(back.d, l.d) <= 0.0 || facing_without_room(&back, &l, coincident) {
                return false;
            }
            self.vtx[pos] = back.intersect(&l);
        }
        self.dq[pos] = li as u8;
        self.len += 1;
        true
    }

    /// Closes the chain: drops the last lines against the first and vice versa (parallel
    /// ends kept, replaced or merged as in [`push_line`](Self::push_line)). `false` if
    /// fewer than three lines are left.
    #[inline(always)]
    fn close_chain(&mut self, coincident: f64) -> bool {
        loop {
            if self.len < 2 {
                return false;
            }
            let (front, back) = (self.head, self.head + self.len - 1);
            let sides_differ =
                self.refs[self.dq[back] as usize].side != self.refs[self.dq[front] as usize].side;
            match compare_parallel(
                self.line_at(back),
                self.line_at(front),
                coincident,
                sides_differ,
            ) {
                Parallel::No => {}
                Parallel::KeepOld => {
                    self.head += 1;
                    self.len -= 1;
                    continue;
                }
                Parallel::ReplaceOld => {
                    self.len -= 1;
                    continue;
                }
                Parallel::Merge => {
                    let f = self.dq[front] as usize;
                    self.merge_into(back, f);
                    self.head += 1;
                    self.len -= 1;
                    continue;
                }
            }
            if self.len >= 3 && self.line_at(front).outside(self.vtx[back]) {
                if facing_without_room(self.line_at(back), self.line_at(front), coincident) {
                    return false;
                }
                self.len -= 1;
                continue;
            }
            if self.len >= 3 && self.line_at(back).outside(self.vtx[front + 1]) {
                if facing_without_room(self.line_at(front), self.line_at(back), coincident) {
                    return false;
                }
                self.head += 1;
                self.len -= 1;
                continue;
            }
            break;
        }
        self.len >= 3
    }

    /// Checks that consecutive lines turn left by less than half a turn (not parallel),
    /// and if so sets the closing vertex (last line against the first).
    #[inline(always)]
    fn turns_left(&mut self) -> bool {
        for i in 0..self.len {
            let j = if i + 1 == self.len { 0 } else { i + 1 };
            let d1 = self.line_at(self.head + i).d;
            let d2 = self.line_at(self.head + j).d;
            let c = cross(d1, d2);
            if c <= 0.0
                || c * c <= PARALLEL_TOL * PARALLEL_TOL * d1.length_squared() * d2.length_squared()
            {
                return false;
            }
        }
        let (front, back) = (self.head, self.head + self.len - 1);
        self.vtx[front] = self.line_at(back).intersect(self.line_at(front));
        true
    }

    /// The boundary of the result as an [`OverlapCache`]: its lines in order, or nothing
    /// when it has more lines than the cache holds or a line on both boundaries.
    fn boundary(&self) -> OverlapCache {
        let mut c = OverlapCache::default();
        if self.len > CACHE_LINES {
            return c;
        }
        for (slot, pos) in c.lines.iter_mut().zip(self.head..self.head + self.len) {
            let r = self.refs[self.dq[pos] as usize];
            if r.partner != NONE {
                return OverlapCache::default();
            }
            *slot = (r.side << 7) | r.index;
        }
        c.len = self.len as u8;
        c
    }

    /// The vertex starting edge `i` (0-based from the deque's head) and that edge's origin.
    #[inline(always)]
    fn corner(&self, i: usize) -> (DVec2, EdgeOrigin) {
        // i < 2·len in every caller: no division.
        let pos = self.head + if i >= self.len { i - self.len } else { i };
        (self.vtx[pos], self.refs[self.dq[pos] as usize].origin())
    }
}

/// Intersects with work arrays for `N` lines and summarises; the polygon goes to `out`.
/// Where the full computation writes besides its result.
#[derive(Default)]
struct Outputs<'a> {
    /// The overlap polygon itself.
    polygon: Option<&'a mut OverlapPolygon>,
    /// The boundary, for the next warm start.
    cache: Option<&'a mut OverlapCache>,
}

fn run<const N: usize>(
    a: &[DVec2],
    b: &[DVec2],
    offset: DVec2,
    (ca, cb): (&Cuts, &Cuts),
    scale: f64,
    outputs: Outputs<'_>,
) -> Option<Overlap> {
    let mut h = HalfPlanes::<N>::empty();
    h.merge(a, b, offset, ca, cb);
    if !h.intersect(COINCIDENT_TOL * scale) {
        return None;
    }
    let k = h.len;
    if let Some(out) = outputs.polygon {
        for i in 0..k {
            let (v, o) = h.corner(i);
            out.vertices.push(v);
            out.origins.push(o);
        }
    }
    if let Some(cache) = outputs.cache {
        *cache = h.boundary();
    }
    summarize::<N>(k, |i| h.corner(i), offset, scale)
}

/// Summary of a closed polygon with `k` vertices, `corner(i)` giving vertex `i` and the
/// origin of the edge that starts there; `fallback` is the direction from A's reference
/// point (the frame origin) to B's. `N` bounds `k` (the size of a work array).
#[inline(always)]
fn summarize<const N: usize>(
    k: usize,
    corner: impl Fn(usize) -> (DVec2, EdgeOrigin),
    fallback: DVec2,
    scale: f64,
) -> Option<Overlap> {
    if !(3..=N).contains(&k) {
        return None;
    }
    // Start at an edge whose predecessor lies on the other boundary, so that chains never
    // wrap around the start.
    let mut origins = [EdgeOrigin::default(); N];
    for (i, o) in origins.iter_mut().enumerate().take(k) {
        *o = corner(i).1;
    }
    let start = (0..k)
        .find(|&i| !origins[if i == 0 { k - 1 } else { i - 1 }].same_side(origins[i]))
        .unwrap_or(0);
    let v0 = corner(start).0;
    let mut sum = Summary::new(origins[start]);
    let mut p = DVec2::ZERO;
    let mut o = origins[start];
    for i in start + 1..=start + k {
        let (q, qo) = if i == start + k {
            (DVec2::ZERO, o)
        } else {
            let (v, _) = corner(i);
            (v - v0, origins[if i >= k { i - k } else { i }])
        };
        sum.edge(p, q, o);
        p = q;
        o = qo;
    }
    sum.finish(v0, fallback, scale)
}

/// Accumulates the summary of an overlap polygon edge by edge (counter-clockwise).
///
/// Chains are the maximal runs of edges on the same boundary; each crossing joins two
/// chains and is weighted by the smaller squared chord of the two (any weight that vanishes
/// with the chain keeps the contact point continuous; squares avoid square roots).
struct Summary {
    twice_area: f64,
    centroid_acc: DVec2,
    s: DVec2,
    moment: f64,
    /// Start point and side of the current chain.
    run_start: DVec2,
    run_origin: EdgeOrigin,
    /// The crossing at the start of the current chain and the previous chain's squared
    /// chord (unset before the first chain ends).
    pending: Option<(DVec2, f64)>,
    first_chain: f64,
    weighted: DVec2,
    weight: f64,
    count: u16,
}

impl Summary {
    /// Starts at the first vertex (the frame origin), on an edge lying on `start_origin`.
    #[inline(always)]
    fn new(start_origin: EdgeOrigin) -> Self {
        Self {
            twice_area: 0.0,
            centroid_acc: DVec2::ZERO,
            s: DVec2::ZERO,
            moment: 0.0,
            run_start: DVec2::ZERO,
            run_origin: start_origin,
            pending: None,
            first_chain: 0.0,
            weighted: DVec2::ZERO,
            weight: 0.0,
            count: 0,
        }
    }

    #[inline(always)]
    fn crossing(&mut self, point: DVec2, chain1: f64, chain2: f64) {
        let w = chain1.min(chain2);
        self.weighted += w * point;
        self.weight += w;
        self.count += 1;
    }

    /// Adds the edge from `p` to `q` (relative to the first vertex) lying on `origin`.
    #[inline(always)]
    fn edge(&mut self, p: DVec2, q: DVec2, origin: EdgeOrigin) {
        let w = cross(p, q);
        self.twice_area += w;
        self.centroid_acc += (p + q) * w;
        let wa = origin.weight_a();
        if wa > 0.0 {
            let e = q - p;
            let out = DVec2::new(e.y, -e.x) * wa;
            self.s += out;
            self.moment += cross(0.5 * (p + q), out);
        }
        if !origin.same_side(self.run_origin) {
            // A chain ends at p.
            let chain = (p - self.run_start).length_squared();
            match self.pending {
                None => self.first_chain = chain,
                Some((x, prev)) => self.crossing(x, prev, chain),
            }
            self.pending = Some((p, chain));
            self.run_start = p;
            self.run_origin = origin;
        }
    }

    /// Finishes; `origin` is the first vertex (to shift results back), `fallback_dir` the
    /// direction from A's reference point to B's.
    #[inline(always)]
    fn finish(mut self, origin: DVec2, fallback_dir: DVec2, scale: f64) -> Option<Overlap> {
        let area = 0.5 * self.twice_area;
        if area.is_nan() || area <= 0.0 {
            return None;
        }
        let centroid = self.centroid_acc / (3.0 * self.twice_area);
        if let Some((x, prev)) = self.pending {
            // Close the last chain at the first vertex.
            let last = self.run_start.length_squared();
            self.crossing(x, prev, last);
            self.crossing(DVec2::ZERO, last, self.first_chain);
        }
        let b0 = self.s.length();
        let (normal, contact_point) = if b0 > DIRECTION_TOL * scale {
            let c = if self.weight > 0.0 {
                self.weighted / self.weight
            } else {
                centroid
            };
            let alpha = (cross(c, self.s) - self.moment) / (b0 * b0);
            (self.s / b0, c + alpha * self.s.perp())
        } else {
            (fallback_dir.try_normalize().unwrap_or(DVec2::X), centroid)
        };
        Some(Overlap {
            area,
            centroid: centroid + origin,
            normal,
            contact_point: contact_point + origin,
            contact_line_length: b0,
            crossing_count: self.count,
        })
    }
}

/// The overlap of two convex polygons given by their vertices, the hot-path form.
///
/// `a` and `b` are counter-clockwise vertex lists of strictly convex polygons (e.g. from
/// [`ConvexPolygon::rotate_into`]) relative to each polygon's reference point; B's
/// reference point sits at `offset` from A's. The result is in A's frame (relative to A's
/// reference point). Returns `None` when the polygons do not overlap with positive area,
/// and also for input that breaks the preconditions in a way that can be detected cheaply
/// (fewer than 3 or more than [`MAX_VERTICES`] vertices, non-finite values).
///
/// O(n + m) time, no heap allocation. See the [module docs](self) for the rules.
///
/// ```
/// use dem_geom::{ConvexPolygon, overlap_relative, glam::DVec2};
/// let hex = ConvexPolygon::regular(6, 1.0).unwrap();
/// let o = overlap_relative(hex.vertices(), hex.vertices(), DVec2::new(1.7, 0.0)).unwrap();
/// assert!((o.normal - DVec2::X).length() < 1e-12);
/// assert!((o.contact_point - DVec2::new(0.85, 0.0)).length() < 1e-12);
/// ```
pub fn overlap_relative(a: &[DVec2], b: &[DVec2], offset: DVec2) -> Option<Overlap> {
    overlap_impl(a, b, offset, Outputs::default())
}

/// Lines of an overlap boundary an [`OverlapCache`] holds.
const CACHE_LINES: usize = 8;

/// The boundary of the overlap of a pair at the last call of [`overlap_relative_cached`]:
/// which edges of the two polygons bounded it, in order. Between steps of a simulation the
/// overlap of two particles changes little, so the next call first tries the same
/// boundary. `Default` means "nothing known" (the first call, or the pair was apart).
///
/// Read through serde, a cache is checked: at most 8 lines, each naming an edge index below
/// [`MAX_VERTICES`] (a saved one from a damaged file must not send the
/// warm start out of its arrays).
///
/// ```
/// use dem_geom::OverlapCache;
/// assert!(OverlapCache::default().is_empty());
/// assert!(serde_json::from_str::<OverlapCache>(r#"{"lines":[0,1,2,0,0,0,0,0],"len":3}"#).is_ok());
/// assert!(serde_json::from_str::<OverlapCache>(r#"{"lines":[0,0,0,0,0,0,0,0],"len":9}"#).is_err());
/// assert!(serde_json::from_str::<OverlapCache>(r#"{"lines":[0,1,127,0,0,0,0,0],"len":3}"#).is_err());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "CacheData", into = "CacheData")]
pub struct OverlapCache {
    /// Bit 7: edge of B (else of A); bits 0–6: the edge index.
    lines: [u8; CACHE_LINES],
    len: u8,
}

/// The serialised form of an [`OverlapCache`], checked on the way in.
#[derive(Serialize, Deserialize)]
struct CacheData {
    lines: [u8; CACHE_LINES],
    len: u8,
}

impl TryFrom<CacheData> for OverlapCache {
    type Error = crate::InvalidValue;
    fn try_from(d: CacheData) -> Result<Self, crate::InvalidValue> {
        let len = d.len as usize;
        if len > CACHE_LINES {
            let reason = "an overlap cache holds at most 8 lines";
            return Err(crate::InvalidValue::new(
                "OverlapCache",
                "len",
                len as f64,
                reason,
            ));
        }
        if let Some(&bad) = d.lines[..len]
            .iter()
            .find(|&&c| (c & 0x7f) as usize >= MAX_VERTICES)
        {
            let reason = "names an edge beyond the largest polygon";
            let index = f64::from(bad & 0x7f);
            return Err(crate::InvalidValue::new(
                "OverlapCache",
                "edge",
                index,
                reason,
            ));
        }
        Ok(Self {
            lines: d.lines,
            len: d.len,
        })
    }
}

impl From<OverlapCache> for CacheData {
    fn from(c: OverlapCache) -> Self {
        Self {
            lines: c.lines,
            len: c.len,
        }
    }
}

impl OverlapCache {
    /// Whether nothing is remembered.
    ///
    /// ```
    /// # use dem_geom::OverlapCache;
    /// assert!(OverlapCache::default().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// [`overlap_relative`] with a warm start: the same overlap (up to round-off), much faster
/// for a contact that persists from step to step.
///
/// The cache holds the edges that bounded the overlap at the last call, in order. The call
/// first assumes the same boundary: it intersects consecutive lines, and accepts the
/// polygon only if (1) consecutive lines still turn left by less than half a turn and
/// every edge has positive length along its line — then the polygon is exactly the
/// intersection of those half-planes — and (2) it lies strictly inside the half-plane of
/// every other edge of both polygons (a bounding-circle test, then the vertices). Then it
/// is exactly A ∩ B. Otherwise it falls back to the full computation of
/// [`overlap_relative`], which refreshes the cache (cleared when there is no overlap).
///
/// ```
/// use dem_geom::{ConvexPolygon, OverlapCache, overlap_relative, overlap_relative_cached, glam::DVec2};
/// let hex = ConvexPolygon::regular(6, 1.0).unwrap();
/// let mut cache = OverlapCache::default();
/// for step in 0..10 {
///     let offset = DVec2::new(1.72 - 0.001 * step as f64, 0.01 * step as f64);
///     let warm = overlap_relative_cached(hex.vertices(), hex.vertices(), offset, &mut cache).unwrap();
///     let cold = overlap_relative(hex.vertices(), hex.vertices(), offset).unwrap();
///     assert!((warm.area - cold.area).abs() < 1e-15);
/// }
/// assert!(!cache.is_empty());
/// ```
pub fn overlap_relative_cached(
    a: &[DVec2],
    b: &[DVec2],
    offset: DVec2,
    cache: &mut OverlapCache,
) -> Option<Overlap> {
    let (n, m) = (a.len(), b.len());
    if !cache.is_empty()
        && (3..=MAX_VERTICES).contains(&n)
        && (3..=MAX_VERTICES).contains(&m)
        && offset.is_finite()
        && let Some(o) = same_boundary(a, b, offset, cache)
    {
        return Some(o);
    }
    let result = overlap_impl(
        a,
        b,
        offset,
        Outputs {
            polygon: None,
            cache: Some(cache),
        },
    );
    if result.is_none() {
        *cache = OverlapCache::default();
    }
    result
}

/// The edges of `p` (shifted by `shift`) not in `mask` whose half-plane does not strictly
/// hold the polygon `verts` (whose bounding circle is `centre`, `rho2`): true if any.
#[inline]
fn any_edge_fails(
    p: &[DVec2],
    shift: DVec2,
    mask: u32,
    verts: &[DVec2],
    centre: DVec2,
    rho2: f64,
) -> bool {
    let n = p.len();
    (0..n).any(|k| {
        if mask & (1 << k) != 0 {
            return false;
        }
        let pk = p[k] + shift;
        let e = p[next(k, n)] - p[k];
        let nrm = DVec2::new(e.y, -e.x);
        let dc = nrm.dot(centre - pk);
        if dc < 0.0 && dc * dc > rho2 * e.length_squared() {
            return false;
        }
        verts.iter().any(|v| nrm.dot(*v - pk) >= 0.0)
    })
}

/// The overlap assuming the boundary of the cache; `None` if that assumption fails.
fn same_boundary(a: &[DVec2], b: &[DVec2], offset: DVec2, cache: &OverlapCache) -> Option<Overlap> {
    let k = cache.len as usize;
    // A cache read from outside (serde) may hold anything: any length or edge index that
    // the polygons cannot have means "nothing known", never an out-of-range access.
    if !(3..=CACHE_LINES).contains(&k) {
        return None;
    }
    let (n, m) = (a.len(), b.len());
    let mut lines = [Line::default(); CACHE_LINES];
    let mut origins = [EdgeOrigin::default(); CACHE_LINES];
    let (mut mask_a, mut mask_b) = (0u32, 0u32);
    for i in 0..k {
        let code = cache.lines[i];
        let idx = (code & 0x7f) as usize;
        let on_a = code & 0x80 == 0;
        // idx < n, m ≤ MAX_VERTICES = 32: the masks' shifts stay within 32 bits.
        if idx >= if on_a { n } else { m } {
            return None;
        }
        let (poly, off, len) = if on_a {
            mask_a |= 1 << idx;
            origins[i] = EdgeOrigin::A(idx as u16);
            (a, DVec2::ZERO, n)
        } else {
            mask_b |= 1 << idx;
            origins[i] = EdgeOrigin::B(idx as u16);
            (b, offset, m)
        };
        let p = poly[idx];
        lines[i] = Line {
            p: p + off,
            d: poly[next(idx, len)] - p,
        };
    }
    // (1) Consecutive lines turn left by less than half a turn, and every edge of the
    // polygon of consecutive intersections runs forwards along its line.
    let mut verts = [DVec2::ZERO; CACHE_LINES];
    for i in 0..k {
        let prev = &lines[if i == 0 { k - 1 } else { i - 1 }];
        if cross(prev.d, lines[i].d) <= 0.0 {
            return None;
        }
        verts[i] = prev.intersect(&lines[i]);
    }
    let verts = &verts[..k];
    let mut centre = DVec2::ZERO;
    for i in 0..k {
        let e = verts[if i + 1 == k { 0 } else { i + 1 }] - verts[i];
        if e.dot(lines[i].d) <= 0.0 {
            return None;
        }
        centre += verts[i];
    }
    // (2) Strictly inside every other half-plane.
    centre /= k as f64;
    let mut rho2 = 0.0f64;
    let mut scale2 = 0.0f64;
    for (v, l) in verts.iter().zip(&lines[..k]) {
        rho2 = rho2.max((*v - centre).length_squared());
        scale2 = scale2.max(l.d.length_squared());
    }
    if any_edge_fails(a, DVec2::ZERO, mask_a, verts, centre, rho2)
        || any_edge_fails(b, offset, mask_b, verts, centre, rho2)
    {
        return None;
    }
    summarize::<CACHE_LINES>(
        k,
        |i| {
            let i = if i >= k { i - k } else { i };
            (verts[i], origins[i])
        },
        offset,
        scale2.sqrt(),
    )
}

/// Lines handled by the small work arrays; more go to the full-size ones.
const SMALL_LINES: usize = 12;

fn overlap_impl(a: &[DVec2], b: &[DVec2], offset: DVec2, outputs: Outputs<'_>) -> Option<Overlap> {
    let (n, m) = (a.len(), b.len());
    if !(3..=MAX_VERTICES).contains(&n) || !(3..=MAX_VERTICES).contains(&m) {
        return None;
    }
    if !offset.is_finite() {
        return None;
    }
    let mut scale2 = 0.0f64;
    let (ca, cb) = if n * m <= SMALL_PRODUCT {
        classify_small(a, b, offset, &mut scale2)?
    } else {
        let ca = classify(a, b, offset, &mut scale2)?;
        (ca, classify(b, a, -offset, &mut scale2)?)
    };
    let scale = scale2.sqrt();
    if !scale.is_finite() {
        return None;
    }
    if ca.len == 0 && cb.len == 0 {
        // Identical polygons at the same place.
        let corner = |i: usize| (a[i % n], EdgeOrigin::Both((i % n) as u16, 0));
        if let Some(out) = outputs.polygon {
            for i in 0..n {
                out.vertices.push(corner(i).0);
                out.origins.push(corner(i).1);
            }
        }
        if let Some(cache) = outputs.cache {
            *cache = OverlapCache::default();
        }
        return summarize::<MAX_VERTICES>(n, corner, offset, scale);
    }
    if ca.len + cb.len <= SMALL_LINES {
        run::<SMALL_LINES>(a, b, offset, (&ca, &cb), scale, outputs)
    } else {
        run::<MAX_LINES>(a, b, offset, (&ca, &cb), scale, outputs)
    }
}

/// Summary of a polygon held in arrays (used by the wall routines).
pub(crate) fn summarize_buffer(
    verts: &[DVec2],
    origins: &[EdgeOrigin],
    fallback: DVec2,
    scale: f64,
) -> Option<Overlap> {
    let k = verts.len();
    summarize::<{ MAX_VERTICES + 3 }>(k, |i| (verts[i % k], origins[i % k]), fallback, scale)
}

/// The overlap of polygon `a` at pose `pa` with polygon `b` at pose `pb`, in world
/// coordinates. See [`overlap_relative`] for the hot-path form on cached vertices.
///
/// ```
/// use dem_geom::{ConvexPolygon, Pose, overlap, glam::DVec2};
/// let hex = ConvexPolygon::regular(6, 1.0).unwrap();
/// let far = overlap(&hex, &Pose::default(), &hex, &Pose::from_position(DVec2::new(3.0, 0.0)));
/// assert!(far.is_none());
/// let near = overlap(&hex, &Pose::default(), &hex, &Pose::from_position(DVec2::new(1.5, 0.2)))
///     .unwrap();
/// assert!(near.area > 0.0 && near.normal.x > 0.0);
/// ```
pub fn overlap(a: &ConvexPolygon, pa: &Pose, b: &ConvexPolygon, pb: &Pose) -> Option<Overlap> {
    let mut va = [DVec2::ZERO; MAX_VERTICES];
    let mut vb = [DVec2::ZERO; MAX_VERTICES];
    let na = a.rotate_into(pa.rotation(), &mut va);
    let nb = b.rotate_into(pb.rotation(), &mut vb);
    overlap_relative(&va[..na], &vb[..nb], pb.position - pa.position)
        .map(|o| o.translated(pa.position))
}

/// Like [`overlap`], also writing the overlap polygon (world coordinates) into `out`.
/// `out` is cleared first, and left empty when there is no overlap.
///
/// ```
/// use dem_geom::{ConvexPolygon, OverlapPolygon, Pose, overlap_polygon, EdgeOrigin, glam::DVec2};
/// let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
/// let mut poly = OverlapPolygon::default();
/// overlap_polygon(&sq, &Pose::default(), &sq, &Pose::from_position(DVec2::new(0.5, 0.5)),
///                 &mut poly).unwrap();
/// assert_eq!(poly.vertices().len(), 4);
/// assert!((poly.area() - 0.25).abs() < 1e-15);
/// assert!(poly.edge_origins().iter().any(|o| matches!(o, EdgeOrigin::A(_))));
/// ```
pub fn overlap_polygon(
    a: &ConvexPolygon,
    pa: &Pose,
    b: &ConvexPolygon,
    pb: &Pose,
    out: &mut OverlapPolygon,
) -> Option<Overlap> {
    out.clear();
    let mut va = [DVec2::ZERO; MAX_VERTICES];
    let mut vb = [DVec2::ZERO; MAX_VERTICES];
    let na = a.rotate_into(pa.rotation(), &mut va);
    let nb = b.rotate_into(pb.rotation(), &mut vb);
    let result = overlap_impl(
        &va[..na],
        &vb[..nb],
        pb.position - pa.position,
        Outputs {
            polygon: Some(out),
            cache: None,
        },
    );
    match result {
        Some(o) => {
            for v in &mut out.vertices {
                *v += pa.position;
            }
            Some(o.translated(pa.position))
        }
        None => {
            out.clear();
            None
        }
    }
}
