//! Planar helpers shared by the whole workspace: the cross product, signed areas, convex
//! hulls, point–segment distances, half-plane clipping and the clean-up of vertex lists.
//!
//! # Overview
//! Every crate that handles polygons needs the same few routines: [`ConvexPolygon`] and
//! [`SimplePolygon`] validate vertex lists with [`clean_vertices`], `dem-mesh` clips Voronoi
//! cells with [`HalfPlane`]s and merges them with [`convex_hull`], `dem-homog` closes the
//! boundary of an RVE with [`convex_hull_indices`] and measures how far a disc reaches with
//! [`segment_distance`]. They live here, once, so that a fix reaches every caller and the
//! arithmetic (and therefore every bit of the results) is the same everywhere.
//!
//! # Conventions and degenerate cases
//! * Polygons are vertex lists, edge `k` from vertex `k` to vertex `k + 1` (the last edge
//!   closes the list); counter-clockwise is positive.
//! * No routine here panics on degenerate input; each says what it returns for too few
//!   points, repeated points or zero lengths. Non-finite coordinates are refused only by
//!   [`clean_vertices`]; elsewhere they give NaN results or empty polygons.
//! * Built-in tolerances are relative: [`clean_vertices`] scales its [`CleanUp`]
//!   tolerances with the diagonal of the input's bounding box. Where a routine takes a
//!   tolerance `tol` it is a *length* chosen by the caller from the size of the polygons
//!   involved (`dem-mesh` passes 10⁻¹² of its lattice spacing), so that neighbouring
//!   polygons of one tessellation are treated alike.
//!
//! ```
//! use dem_geom::planar::{HalfPlane, clip_half_plane, convex_hull, signed_area};
//! use dem_geom::glam::DVec2;
//! let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
//! // Keep the part left of the diagonal from (1, 0) to (0, 1): the triangle at the origin.
//! let cut = clip_half_plane(&square, &HalfPlane::left_of(DVec2::X, DVec2::Y), 1e-12);
//! assert_eq!(cut.len(), 3);
//! assert!((signed_area(&cut) - 0.5).abs() < 1e-15);
//! // The hull of the triangle and the missing corner gives the square back.
//! let mut both = cut.clone();
//! both.push(DVec2::ONE);
//! assert!((signed_area(&convex_hull(&both)) - 1.0).abs() < 1e-15);
//! ```
//!
//! [`ConvexPolygon`]: crate::ConvexPolygon
//! [`SimplePolygon`]: crate::SimplePolygon

use std::collections::BTreeSet;

use glam::DVec2;

use crate::Aabb;

/// The z component of the cross product, `a.x·b.y − a.y·b.x`: positive when `b` lies
/// counter-clockwise of `a`, zero when they are parallel (or one is zero).
///
/// ```
/// use dem_geom::planar::cross;
/// use dem_geom::glam::DVec2;
/// assert_eq!(cross(DVec2::X, DVec2::Y), 1.0);
/// assert_eq!(cross(DVec2::Y, DVec2::X), -1.0);
/// assert_eq!(cross(DVec2::X, DVec2::new(3.0, 0.0)), 0.0);
/// ```
#[inline]
pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The signed area (positive for counter-clockwise), by the shoelace formula about the first
/// vertex (which keeps the rounding small far from the origin). Fewer than three vertices
/// enclose nothing: 0.
///
/// ```
/// use dem_geom::planar::signed_area;
/// use dem_geom::glam::DVec2;
/// let ccw = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.0, 3.0)];
/// assert_eq!(signed_area(&ccw), 3.0);
/// let cw = [ccw[0], ccw[2], ccw[1]];
/// assert_eq!(signed_area(&cw), -3.0);
/// assert_eq!(signed_area(&ccw[..2]), 0.0);
/// ```
pub fn signed_area(v: &[DVec2]) -> f64 {
    if v.len() < 3 {
        return 0.0;
    }
    let o = v[0];
    (1..v.len() - 1)
        .map(|k| cross(v[k] - o, v[k + 1] - o))
        .sum::<f64>()
        * 0.5
}

/// The distance from `p` to the closed segment `a b`; a segment of zero length is the
/// point `a`.
///
/// ```
/// use dem_geom::planar::segment_distance;
/// use dem_geom::glam::DVec2;
/// let (a, b) = (DVec2::ZERO, DVec2::new(2.0, 0.0));
/// assert_eq!(segment_distance(DVec2::new(1.0, 0.5), a, b), 0.5);   // above the middle
/// assert_eq!(segment_distance(DVec2::new(5.0, 4.0), a, b), 5.0);   // nearest to b
/// assert_eq!(segment_distance(DVec2::new(0.0, 1.0), a, a), 1.0);   // a point
/// ```
pub fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let e = b - a;
    let l2 = e.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + e * t - p).length()
}

/// The indices of the convex hull of `points`, counter-clockwise from the lowest-leftmost
/// point, without collinear points on the hull's edges (Andrew's monotone chain, O(n log n)).
///
/// Points are ordered by x, then y (IEEE total order), then index, so that the result is
/// the same on every machine. Repeated points are not merged: of a point given several
/// times the hull holds the copy with the highest index, and a degenerate input keeps what
/// the chain leaves (fewer than three distinct points give the sorted points for fewer than
/// three inputs, and two entries otherwise). Use [`convex_hull`] for the points themselves.
///
/// ```
/// use dem_geom::planar::convex_hull_indices;
/// use dem_geom::glam::DVec2;
/// let pts = [DVec2::splat(0.5), DVec2::ONE, DVec2::ZERO, DVec2::X, DVec2::Y, DVec2::new(0.5, 0.0)];
/// assert_eq!(convex_hull_indices(&pts), vec![2, 3, 1, 4]);
/// ```
pub fn convex_hull_indices(points: &[DVec2]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.x.total_cmp(&pb.x)
            .then(pa.y.total_cmp(&pb.y))
            .then(a.cmp(&b))
    });
    monotone_chain(points, &order)
}

/// The convex hull of `points`, counter-clockwise from the lowest-leftmost point, without
/// repeated points or collinear points on the hull's edges (Andrew's monotone chain,
/// O(n log n)). Fewer than three distinct points are returned sorted by x, then y; points
/// all on one line give its two ends.
///
/// ```
/// use dem_geom::planar::{convex_hull, signed_area};
/// use dem_geom::glam::DVec2;
/// let pts = [DVec2::ZERO, DVec2::X, DVec2::new(0.5, 0.0), DVec2::ONE, DVec2::Y, DVec2::splat(0.5)];
/// let hull = convex_hull(&pts);
/// assert_eq!(hull, vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y]);
/// assert_eq!(signed_area(&hull), 1.0);
/// assert_eq!(convex_hull(&[DVec2::X, DVec2::ZERO, DVec2::X]), vec![DVec2::ZERO, DVec2::X]);
/// let line = [DVec2::ZERO, DVec2::new(2.0, 2.0), DVec2::ONE];
/// assert_eq!(convex_hull(&line), vec![DVec2::ZERO, DVec2::new(2.0, 2.0)]);
/// ```
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut pts = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    let order: Vec<usize> = (0..pts.len()).collect();
    monotone_chain(&pts, &order)
        .into_iter()
        .map(|k| pts[k])
        .collect()
}

/// Andrew's monotone chain over `order` (indices into `points`, sorted by x then y).
fn monotone_chain(points: &[DVec2], order: &[usize]) -> Vec<usize> {
    if order.len() < 3 {
        return order.to_vec();
    }
    let turn = |o: usize, a: usize, b: usize| cross(points[a] - points[o], points[b] - points[o]);
    let mut hull: Vec<usize> = Vec::with_capacity(2 * order.len());
    // Lower chain, left to right.
    for &p in order {
        while hull.len() >= 2 && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    // Upper chain, right to left, on top of the lower one.
    let lower = hull.len() + 1;
    for &p in order.iter().rev().skip(1) {
        while hull.len() >= lower && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop(); // the first point again
    hull
}

/// Lexicographic order of two points (finite coordinates).
#[inline]
fn lex_less(a: DVec2, b: DVec2) -> bool {
    a.x < b.x || (a.x == b.x && a.y < b.y)
}

/// Which coordinate an axis-aligned line fixes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Axis {
    /// The line `x = value`.
    X(f64),
    /// The line `y = value`.
    Y(f64),
}

/// A closed half-plane, the side of a line that a clip keeps.
///
/// The line is stored in a canonical form: its point and unit direction do not depend on
/// which side is kept nor on the order of the two points it was made from. The two polygons
/// on either side of a shared line therefore compute bit-identical distances (up to sign)
/// and bit-identical crossing points, and a tessellation clipped along that line has no
/// gaps or overlaps, not even of one ulp. Crossings on axis-parallel lines are placed
/// exactly on the line.
///
/// A zero or non-finite direction gives NaN distances: clipping by such a half-plane
/// leaves nothing.
///
/// ```
/// use dem_geom::planar::HalfPlane;
/// use dem_geom::glam::DVec2;
/// let left = HalfPlane::left_of(DVec2::ZERO, DVec2::new(0.0, 2.0));  // x ≤ 0
/// let right = HalfPlane::left_of(DVec2::new(0.0, 2.0), DVec2::ZERO); // x ≥ 0
/// let p = DVec2::new(-3.0, 1.0);
/// assert_eq!(left.distance(p), 3.0);
/// assert_eq!(right.distance(p), -3.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    origin: DVec2,
    dir: DVec2,
    sign: f64,
    axis: Option<Axis>,
}

impl HalfPlane {
    /// The half-plane to the left of the directed edge `a → b`: the inside of a
    /// counter-clockwise polygon with that edge. `a == b` gives the degenerate half-plane.
    ///
    /// ```
    /// use dem_geom::planar::HalfPlane;
    /// use dem_geom::glam::DVec2;
    /// let floor = HalfPlane::left_of(DVec2::ZERO, DVec2::X); // y ≥ 0
    /// assert_eq!(floor.distance(DVec2::new(5.0, 2.0)), 2.0);
    /// ```
    pub fn left_of(a: DVec2, b: DVec2) -> Self {
        let (o, e, sign) = if lex_less(a, b) {
            (a, b, 1.0)
        } else {
            (b, a, -1.0)
        };
        Self::new(o, e - o, sign)
    }

    /// The half-plane to the left of the line through `origin` along `dir` (any non-zero
    /// length).
    ///
    /// ```
    /// use dem_geom::planar::HalfPlane;
    /// use dem_geom::glam::DVec2;
    /// let h = HalfPlane::left_of_line(DVec2::ZERO, DVec2::new(0.0, 5.0)); // x ≤ 0
    /// assert_eq!(h.distance(DVec2::new(-2.0, 7.0)), 2.0);
    /// ```
    pub fn left_of_line(origin: DVec2, dir: DVec2) -> Self {
        Self::new(origin, dir, 1.0)
    }

    /// The half-plane to the right of the line through `origin` along `dir`: the
    /// complement of [`left_of_line`](Self::left_of_line), sharing its boundary bit for bit.
    ///
    /// ```
    /// use dem_geom::planar::HalfPlane;
    /// use dem_geom::glam::DVec2;
    /// let (o, d) = (DVec2::new(0.1, 0.2), DVec2::new(0.3, 0.7));
    /// let p = DVec2::new(0.9, -0.4);
    /// let (l, r) = (HalfPlane::left_of_line(o, d), HalfPlane::right_of_line(o, d));
    /// assert_eq!(l.distance(p), -r.distance(p));
    /// ```
    pub fn right_of_line(origin: DVec2, dir: DVec2) -> Self {
        Self::new(origin, dir, -1.0)
    }

    /// `sign · cross(dir, x − origin) ≥ 0`, `dir` normalised here.
    fn new(origin: DVec2, dir: DVec2, sign: f64) -> Self {
        let dir = dir / dir.length();
        let axis = if dir.x == 0.0 {
            Some(Axis::X(origin.x))
        } else if dir.y == 0.0 {
            Some(Axis::Y(origin.y))
        } else {
            None
        };
        Self {
            origin,
            dir,
            sign,
            axis,
        }
    }

    /// The signed distance of `x` from the line, positive inside.
    ///
    /// ```
    /// use dem_geom::planar::HalfPlane;
    /// use dem_geom::glam::DVec2;
    /// let h = HalfPlane::left_of(DVec2::ZERO, DVec2::new(1.0, 1.0));
    /// assert!((h.distance(DVec2::new(0.0, 1.0)) - 0.5f64.sqrt()).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn distance(&self, x: DVec2) -> f64 {
        self.sign * cross(self.dir, x - self.origin)
    }

    /// `x` moved onto the line (exactly, for axis-aligned lines); `d` its distance.
    fn snap(&self, x: DVec2, d: f64) -> DVec2 {
        match self.axis {
            Some(Axis::X(v)) => DVec2::new(v, x.y),
            Some(Axis::Y(v)) => DVec2::new(x.x, v),
            None => x - self.sign * self.dir.perp() * d,
        }
    }

    /// The crossing of the segment `p q` with the line (`dp`, `dq` their distances); the
    /// same bits whichever way round the segment is given.
    fn intersect(&self, p: DVec2, dp: f64, q: DVec2, dq: f64) -> DVec2 {
        let (p, dp, q, dq) = if lex_less(q, p) {
            (q, dq, p, dp)
        } else {
            (p, dp, q, dq)
        };
        let t = dp / (dp - dq);
        let r = p + (q - p) * t;
        self.snap(r, 0.0)
    }
}

/// The part of the counter-clockwise convex polygon `poly` inside `hp` (Sutherland–Hodgman),
/// counter-clockwise.
///
/// Vertices within the length `tol` of the line count as on it and are moved onto it;
/// crossings are computed as described at [`HalfPlane`]. Returns an empty vector when
/// nothing of positive area is left (also for fewer than three vertices), and the polygon
/// unchanged when every vertex lies inside by more than `tol`.
///
/// ```
/// use dem_geom::planar::{HalfPlane, clip_half_plane, signed_area};
/// use dem_geom::glam::DVec2;
/// let square = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::splat(2.0), DVec2::new(0.0, 2.0)];
/// let right = HalfPlane::right_of_line(DVec2::new(0.5, 0.0), DVec2::Y); // x ≥ 0.5
/// let cut = clip_half_plane(&square, &right, 1e-12);
/// assert!((signed_area(&cut) - 3.0).abs() < 1e-15);
/// let far = HalfPlane::right_of_line(DVec2::new(5.0, 0.0), DVec2::Y);
/// assert!(clip_half_plane(&square, &far, 1e-12).is_empty());
/// ```
pub fn clip_half_plane(poly: &[DVec2], hp: &HalfPlane, tol: f64) -> Vec<DVec2> {
    let n = poly.len();
    let mut out = Vec::with_capacity(n + 2);
    if n < 3 {
        return out;
    }
    let d: Vec<f64> = poly.iter().map(|p| hp.distance(*p)).collect();
    if d.iter().all(|&x| x > tol) {
        out.extend_from_slice(poly);
        return out;
    }
    for k in 0..n {
        let pk = (k + n - 1) % n;
        let (p, dp, c, dc) = (poly[pk], d[pk], poly[k], d[k]);
        let c_in = dc >= -tol;
        let p_in = dp >= -tol;
        if c_in {
            if !p_in && dc > tol {
                out.push(hp.intersect(p, dp, c, dc));
            }
            out.push(if dc.abs() <= tol { hp.snap(c, dc) } else { c });
        } else if p_in && dp > tol {
            out.push(hp.intersect(p, dp, c, dc));
        }
    }
    out.dedup();
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    if out.len() < 3 || signed_area(&out) <= 0.0 {
        out.clear();
    }
    out
}

/// [`clip_half_plane`] by every half-plane of `planes` in turn: the part of the convex
/// polygon `poly` in their intersection. No planes: `poly` itself.
///
/// ```
/// use dem_geom::planar::{HalfPlane, clip_half_planes, signed_area};
/// use dem_geom::glam::DVec2;
/// let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
/// let planes = [
///     HalfPlane::right_of_line(DVec2::splat(0.5), DVec2::Y), // x ≥ 0.5
///     HalfPlane::left_of_line(DVec2::splat(0.5), DVec2::X),  // y ≥ 0.5
/// ];
/// let quarter = clip_half_planes(&square, &planes, 1e-12);
/// assert!((signed_area(&quarter) - 0.25).abs() < 1e-15);
/// ```
pub fn clip_half_planes(poly: &[DVec2], planes: &[HalfPlane], tol: f64) -> Vec<DVec2> {
    let mut cur = poly.to_vec();
    for hp in planes {
        if cur.is_empty() {
            break;
        }
        cur = clip_half_plane(&cur, hp, tol);
    }
    cur
}

/// The intersection of the counter-clockwise convex polygons `poly` and `clipper`: `poly`
/// clipped by the half-plane left of every edge of `clipper` (see [`clip_half_plane`] for
/// `tol` and the empty result). A clipper with fewer than three vertices leaves `poly` as
/// it is after its edges (one edge: a half-plane; none: nothing is cut).
///
/// ```
/// use dem_geom::planar::{clip_convex, signed_area};
/// use dem_geom::glam::DVec2;
/// let a = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::splat(2.0), DVec2::new(0.0, 2.0)];
/// let b: Vec<DVec2> = a.iter().map(|v| *v + DVec2::ONE).collect();
/// let both = clip_convex(&a, &b, 1e-12);
/// assert!((signed_area(&both) - 1.0).abs() < 1e-15);
/// ```
pub fn clip_convex(poly: &[DVec2], clipper: &[DVec2], tol: f64) -> Vec<DVec2> {
    let n = clipper.len();
    let planes: Vec<HalfPlane> = (0..n)
        .map(|k| HalfPlane::left_of(clipper[k], clipper[(k + 1) % n]))
        .collect();
    clip_half_planes(poly, &planes, tol)
}

/// Whether `p` lies in the closed counter-clockwise convex polygon `poly`, points up to the
/// length `tol` outside an edge's line included. Fewer than three vertices hold nothing;
/// edges of zero length are ignored.
///
/// ```
/// use dem_geom::planar::convex_contains;
/// use dem_geom::glam::DVec2;
/// let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
/// assert!(convex_contains(&square, DVec2::new(1.0, 0.5), 0.0));       // on an edge
/// assert!(!convex_contains(&square, DVec2::new(1.001, 0.5), 0.0));
/// assert!(convex_contains(&square, DVec2::new(1.001, 0.5), 0.01));
/// ```
pub fn convex_contains(poly: &[DVec2], p: DVec2, tol: f64) -> bool {
    let n = poly.len();
    n >= 3
        && (0..n).all(|k| {
            let a = poly[k];
            let b = poly[(k + 1) % n];
            let e = b - a;
            let len = e.length();
            len == 0.0 || cross(e, p - a) / len >= -tol
        })
}

/// Removes consecutive vertices closer than the length `tol`, the closing pair included:
/// each vertex is compared with the last one kept, and at the end trailing vertices
/// within `tol` of the first are dropped, so the first vertex is always kept. A list of
/// points all within `tol` of each other ends as its first point.
///
/// [`clean_vertices`] does this and more (collinear points, orientation, validation) for
/// the polygon types.
///
/// ```
/// use dem_geom::planar::remove_duplicates;
/// use dem_geom::glam::DVec2;
/// let mut v = vec![DVec2::ZERO, DVec2::X, DVec2::new(1.0, 1e-20), DVec2::Y, DVec2::new(0.0, 1e-20)];
/// remove_duplicates(&mut v, 1e-15);
/// assert_eq!(v, vec![DVec2::ZERO, DVec2::X, DVec2::Y]);
/// ```
pub fn remove_duplicates(v: &mut Vec<DVec2>, tol: f64) {
    v.dedup_by(|b, a| (*b - *a).length() <= tol);
    while v.len() > 1 && (v[v.len() - 1] - v[0]).length() <= tol {
        v.pop();
    }
}

/// The tolerances of [`clean_vertices`], all relative: lengths to the diagonal `size` of
/// the input's bounding box, areas to `size²`, turns as |sin| of the angle.
///
/// ```
/// use dem_geom::planar::CleanUp;
/// let strict = CleanUp { collinear: 1e-14, ..CleanUp::CONVEX };
/// assert!(strict.convex && strict.collinear < CleanUp::CONVEX.collinear);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CleanUp {
    /// Consecutive vertices closer than `duplicate · size` are one point.
    pub duplicate: f64,
    /// The vertices are flat when twice the |area| is at most `flat_area · size²`.
    pub flat_area: f64,
    /// A vertex whose boundary turns by an angle with |sin| at most `collinear` is dropped
    /// (a turn of about 180° there is an error: the boundary folds back).
    pub collinear: f64,
    /// Whether a right turn (a reflex vertex) is an error: for convex polygons.
    pub convex: bool,
}

impl CleanUp {
    /// The tolerances of [`ConvexPolygon`](crate::ConvexPolygon): duplicates 10⁻¹² of the
    /// size, flat below twice the area 10⁻¹² size², collinear below |sin| 10⁻¹⁰, no
    /// reflex vertex.
    ///
    /// ```
    /// use dem_geom::planar::CleanUp;
    /// assert!(CleanUp::CONVEX.convex);
    /// ```
    pub const CONVEX: Self = Self {
        duplicate: 1e-12,
        flat_area: 1e-12,
        collinear: 1e-10,
        convex: true,
    };

    /// The tolerances of [`SimplePolygon`](crate::SimplePolygon): duplicates 10⁻¹² of the
    /// size, flat below an area of 10⁻¹² size², collinear below |sin| 10⁻¹², reflex
    /// vertices allowed.
    ///
    /// ```
    /// use dem_geom::planar::CleanUp;
    /// assert!(!CleanUp::SIMPLE.convex);
    /// ```
    pub const SIMPLE: Self = Self {
        duplicate: 1e-12,
        flat_area: 2e-12,
        collinear: 1e-12,
        convex: false,
    };
}

/// Why [`clean_vertices`] refused a vertex list. Indices are positions in the input.
///
/// ```
/// use dem_geom::planar::{CleanUp, CleanUpError, clean_vertices};
/// use dem_geom::glam::DVec2;
/// let e = clean_vertices(&[DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)], &CleanUp::SIMPLE);
/// assert!(matches!(e, Err(CleanUpError::ZeroArea { .. })));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CleanUpError {
    /// Fewer than three vertices, given or left after duplicate and collinear points were
    /// dropped.
    #[error("a polygon needs at least 3 distinct, non-collinear vertices; got {count}")]
    TooFewVertices {
        /// The number of vertices given or left.
        count: usize,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {index} is not finite: ({x}, {y})")]
    NonFiniteVertex {
        /// The vertex.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// The vertices enclose no area (all on a line, or all at one point).
    #[error("the polygon has zero area (area {area:e} for a size of {size:e})")]
    ZeroArea {
        /// The signed area found.
        area: f64,
        /// The size (diagonal of the bounding box) it is compared with.
        size: f64,
    },
    /// The boundary turns back on itself at a vertex (a turn of about 180°).
    #[error("the boundary folds back on itself at vertex {index}")]
    FoldsBack {
        /// The vertex.
        index: usize,
    },
    /// The boundary turns right at a vertex although [`CleanUp::convex`] asks for a convex
    /// polygon.
    #[error("the polygon is not convex at vertex {index}")]
    ReflexVertex {
        /// The vertex.
        index: usize,
    },
}

/// Validates a vertex list and cleans it up: returns the indices (into `vertices`) of the
/// vertices kept, counter-clockwise.
///
/// # The steps
/// 1. At least three vertices, all finite.
/// 2. **Duplicates.** Working relative to the first vertex, each vertex within
///    `duplicate · size` of the last one kept is dropped. Then, if the last vertex kept is
///    within that distance of the first, the *first* is dropped: of a run of coincident
///    vertices, the first in cyclic order is kept, so the first input vertex may go.
/// 3. **Area.** Twice the signed area at most `flat_area · size²` in magnitude is an
///    error; a negative one (clockwise) reverses the list.
/// 4. **Collinear points.** Repeatedly, the first vertex of the current list (in input
///    order) that turns by |sin| ≤ `collinear` is dropped, or is an error when the boundary
///    turns back there; with [`CleanUp::convex`], a right turn met first is an error. Each
///    removal changes only its two neighbours' turns, which alone are looked at again, so
///    this step costs O(n log n) and gives exactly the result of rescanning the whole list
///    after every removal.
///
/// O(n log n) in all.
///
/// ```
/// use dem_geom::planar::{CleanUp, CleanUpError, clean_vertices};
/// use dem_geom::glam::DVec2;
/// // Clockwise, with a repeated vertex and a collinear midpoint.
/// let v = [DVec2::ZERO, DVec2::Y, DVec2::Y, DVec2::ONE, DVec2::X, DVec2::new(0.5, 0.0)];
/// assert_eq!(clean_vertices(&v, &CleanUp::SIMPLE), Ok(vec![4, 3, 1, 0]));
/// let dart = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(1.0, 0.5), DVec2::new(1.0, 2.0)];
/// assert_eq!(clean_vertices(&dart, &CleanUp::CONVEX),
///            Err(CleanUpError::ReflexVertex { index: 2 }));
/// assert_eq!(clean_vertices(&dart, &CleanUp::SIMPLE).map(|k| k.len()), Ok(4));
/// ```
pub fn clean_vertices(vertices: &[DVec2], tol: &CleanUp) -> Result<Vec<usize>, CleanUpError> {
    if vertices.len() < 3 {
        return Err(CleanUpError::TooFewVertices {
            count: vertices.len(),
        });
    }
    if let Some((index, v)) = vertices.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(CleanUpError::NonFiniteVertex {
            index,
            x: v.x,
            y: v.y,
        });
    }
    let size = Aabb::from_points(vertices.iter().copied())
        .expect("non-empty")
        .extent()
        .length();
    // Work relative to the first vertex so that large coordinates lose nothing.
    let origin = vertices[0];
    let rel: Vec<DVec2> = vertices.iter().map(|v| *v - origin).collect();
    let mut kept = without_duplicates(&rel, tol.duplicate * size);
    if kept.len() < 3 {
        return Err(CleanUpError::TooFewVertices { count: kept.len() });
    }
    let n = kept.len();
    let twice_area: f64 = (0..n)
        .map(|k| cross(rel[kept[k]], rel[kept[(k + 1) % n]]))
        .sum();
    if twice_area.abs() <= tol.flat_area * size * size {
        return Err(CleanUpError::ZeroArea {
            area: 0.5 * twice_area,
            size,
        });
    }
    if twice_area < 0.0 {
        kept.reverse();
    }
    without_collinear(&rel, &kept, tol)
}

/// Step 2 of [`clean_vertices`]: the indices of `pts` kept when near-duplicates (within
/// `dup`) are dropped.
fn without_duplicates(pts: &[DVec2], dup: f64) -> Vec<usize> {
    let mut kept: Vec<usize> = Vec::with_capacity(pts.len());
    kept.push(0);
    for (k, p) in pts.iter().enumerate().skip(1) {
        let last = pts[kept[kept.len() - 1]];
        if (*p - last).length() > dup {
            kept.push(k);
        }
    }
    if kept.len() > 1 && (pts[kept[0]] - pts[kept[kept.len() - 1]]).length() <= dup {
        kept.remove(0);
    }
    kept
}

/// Step 4 of [`clean_vertices`] on the counter-clockwise list `list` (indices into
/// `pts`). The list is linked both ways; `dirty` holds the positions whose turn is not
/// known to be acceptable, and the smallest of them is the first vertex of the list a full
/// rescan would stop at.
fn without_collinear(
    pts: &[DVec2],
    list: &[usize],
    tol: &CleanUp,
) -> Result<Vec<usize>, CleanUpError> {
    let m = list.len();
    let mut prev: Vec<usize> = (0..m).map(|k| (k + m - 1) % m).collect();
    let mut next: Vec<usize> = (0..m).map(|k| (k + 1) % m).collect();
    let mut alive = vec![true; m];
    let mut count = m;
    let mut dirty: BTreeSet<usize> = (0..m).collect();
    while let Some(k) = dirty.pop_first() {
        let (p, q) = (prev[k], next[k]);
        let here = pts[list[k]];
        let e1 = here - pts[list[p]];
        let e2 = pts[list[q]] - here;
        let s = cross(e1, e2) / (e1.length() * e2.length());
        if s.abs() <= tol.collinear {
            if e1.dot(e2) < 0.0 {
                return Err(CleanUpError::FoldsBack { index: list[k] });
            }
            next[p] = q;
            prev[q] = p;
            alive[k] = false;
            count -= 1;
            if count < 3 {
                return Err(CleanUpError::TooFewVertices { count });
            }
            dirty.insert(p);
            dirty.insert(q);
        } else if tol.convex && s < 0.0 {
            return Err(CleanUpError::ReflexVertex { index: list[k] });
        }
    }
    Ok((0..m).filter(|&k| alive[k]).map(|k| list[k]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_crossings_are_bit_identical() {
        let hp = HalfPlane::left_of(DVec2::new(0.1, -3.0), DVec2::new(0.37, 5.0));
        let other = HalfPlane::left_of(DVec2::new(0.37, 5.0), DVec2::new(0.1, -3.0));
        let p = DVec2::new(-1.3, 0.77);
        let q = DVec2::new(2.9, 0.31);
        let a = hp.intersect(p, hp.distance(p), q, hp.distance(q));
        let b = other.intersect(q, other.distance(q), p, other.distance(p));
        assert_eq!(a, b);
        assert!(hp.distance(a).abs() < 1e-14);
    }

    #[test]
    fn axis_parallel_crossings_lie_exactly_on_the_line() {
        let hp = HalfPlane::left_of(DVec2::new(0.3, 0.0), DVec2::new(0.3, 1.0));
        let p = DVec2::new(0.0, 0.1);
        let q = DVec2::new(0.7, 0.9);
        let x = hp.intersect(p, hp.distance(p), q, hp.distance(q));
        assert_eq!(x.x, 0.3);
    }

    #[test]
    fn duplicates_wrapping_around_keep_the_first_in_cyclic_order() {
        let a = DVec2::ZERO;
        let pts = [a, DVec2::X, DVec2::Y, a + DVec2::splat(1e-20)];
        assert_eq!(without_duplicates(&pts, 1e-15), vec![1, 2, 3]);
        assert_eq!(without_duplicates(&[a, a, a], 1e-15), vec![0]);
    }
}
