//! Validated simple polygons (convex or not): specimen outlines and regions.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::Aabb;
use crate::planar::{CleanUp, CleanUpError, clean_vertices, cross, segment_distance, signed_area};

/// Relative tolerance (to the diagonal of the bounding box) within which a point counts as
/// on the boundary in [`SimplePolygon::contains`].
const BOUNDARY_TOL: f64 = 1e-12;

/// What is wrong with the vertices given to [`SimplePolygon::new`].
///
/// ```
/// use dem_geom::{SimplePolygon, SimplePolygonError, planar::CleanUpError, glam::DVec2};
/// let e = SimplePolygon::new(&[DVec2::ZERO, DVec2::X]).unwrap_err();
/// assert_eq!(e, SimplePolygonError::Vertices(CleanUpError::TooFewVertices { count: 2 }));
/// assert_eq!(e.vertex(), None);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimplePolygonError {
    /// The vertex list itself is unusable: too few vertices, a non-finite one, no area, or
    /// a boundary that folds back (see [`clean_vertices`]).
    #[error(transparent)]
    Vertices(#[from] CleanUpError),
    /// Two edges that are not neighbours share a point: the boundary touches or crosses
    /// itself. Edge `k` runs from vertex `k` to the next vertex kept; both are named by the
    /// input index of their first vertex, `edge` the earlier in boundary order.
    #[error(
        "the polygon touches or crosses itself: the edges from vertex {edge} and from vertex {other} meet"
    )]
    SelfIntersecting {
        /// The first vertex of one edge.
        edge: usize,
        /// The first vertex of the other, later, edge.
        other: usize,
    },
}

impl SimplePolygonError {
    /// The input index of the offending vertex, when one vertex is to blame (for a
    /// self-intersection: the first vertex of the later edge).
    ///
    /// ```
    /// use dem_geom::{SimplePolygon, glam::DVec2};
    /// let crossed = [DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 2.0), DVec2::new(1.0, 3.0)];
    /// assert_eq!(SimplePolygon::new(&crossed).unwrap_err().vertex(), Some(3));
    /// ```
    pub fn vertex(&self) -> Option<usize> {
        match *self {
            Self::Vertices(
                CleanUpError::NonFiniteVertex { index, .. }
                | CleanUpError::FoldsBack { index }
                | CleanUpError::ReflexVertex { index },
            ) => Some(index),
            Self::Vertices(_) => None,
            Self::SelfIntersecting { other, .. } => Some(other),
        }
    }
}

/// A simple polygon, convex or not: a region whose boundary does not touch or cross itself,
/// stored counter-clockwise without duplicate or collinear vertices.
///
/// Construction validates the input ([`new`](Self::new)): at least three finite vertices,
/// positive area, no fold-backs, no two non-neighbouring edges meeting. Either winding is
/// accepted and normalised to counter-clockwise. Tolerances are relative to the diagonal of
/// the bounding box ([`CleanUp::SIMPLE`]).
///
/// Both specimen outlines of the workspace are simple polygons: `dem-mesh`'s `Outline`
/// (the region a lattice fills) and `dem-homog`'s `SpecimenOutline` (which RVEs lie inside
/// the specimen).
///
/// ```
/// use dem_geom::{SimplePolygon, glam::DVec2};
/// // An L: the upper-right quadrant of the 2 × 2 square removed, given clockwise.
/// let l = SimplePolygon::new(&[
///     DVec2::ZERO, DVec2::new(0.0, 2.0), DVec2::new(1.0, 2.0),
///     DVec2::new(1.0, 1.0), DVec2::new(2.0, 1.0), DVec2::new(2.0, 0.0),
/// ]).unwrap();
/// assert_eq!(l.area(), 3.0);
/// assert!(l.contains(DVec2::new(0.5, 1.5)));
/// assert!(!l.contains(DVec2::new(1.5, 1.5)));
/// assert!((l.distance_to_boundary(DVec2::new(1.5, 1.5)) - 0.5).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SimplePolygonData", into = "SimplePolygonData")]
pub struct SimplePolygon {
    vertices: Vec<DVec2>,
    area: f64,
    aabb: Aabb,
}

/// Serialised form: the vertex list, validated again on the way in.
#[derive(Serialize, Deserialize)]
struct SimplePolygonData {
    vertices: Vec<DVec2>,
}

impl TryFrom<SimplePolygonData> for SimplePolygon {
    type Error = SimplePolygonError;
    fn try_from(d: SimplePolygonData) -> Result<Self, SimplePolygonError> {
        Self::new(&d.vertices)
    }
}

impl From<SimplePolygon> for SimplePolygonData {
    fn from(p: SimplePolygon) -> Self {
        Self {
            vertices: p.vertices,
        }
    }
}

impl SimplePolygon {
    /// Validates `vertices` (in order, either winding) and keeps them counter-clockwise,
    /// duplicate and collinear vertices dropped as [`clean_vertices`] with
    /// [`CleanUp::SIMPLE`] does; then checks that no two edges that are not neighbours share
    /// a point (exact predicates; O(n log n) for the usual outline, O(n²) at worst).
    ///
    /// ```
    /// use dem_geom::{SimplePolygon, SimplePolygonError, glam::DVec2};
    /// // Clockwise, with a repeated and a collinear vertex: a CCW rectangle of 4 vertices.
    /// let r = SimplePolygon::new(&[
    ///     DVec2::ZERO, DVec2::Y, DVec2::Y, DVec2::new(2.0, 1.0), DVec2::new(2.0, 0.0),
    ///     DVec2::X,
    /// ]).unwrap();
    /// assert_eq!(r.vertices().len(), 4);
    /// assert_eq!(r.area(), 2.0);
    /// // The edge from vertex 1 crosses the edge from vertex 3 (back to vertex 0).
    /// let crossed = [DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 2.0), DVec2::new(1.0, 3.0)];
    /// assert!(matches!(SimplePolygon::new(&crossed),
    ///                  Err(SimplePolygonError::SelfIntersecting { edge: 1, other: 3 })));
    /// // A symmetric bow tie has no signed area at all.
    /// let bowtie = [DVec2::ZERO, DVec2::ONE, DVec2::X, DVec2::Y];
    /// assert!(matches!(SimplePolygon::new(&bowtie), Err(SimplePolygonError::Vertices(_))));
    /// ```
    pub fn new(vertices: &[DVec2]) -> Result<Self, SimplePolygonError> {
        let kept = clean_vertices(vertices, &CleanUp::SIMPLE)?;
        let v: Vec<DVec2> = kept.iter().map(|&k| vertices[k]).collect();
        if let Some((i, j)) = first_meeting_edges(&v) {
            return Err(SimplePolygonError::SelfIntersecting {
                edge: kept[i],
                other: kept[j],
            });
        }
        let aabb = Aabb::from_points(v.iter().copied()).expect("at least 3 vertices");
        Ok(Self {
            area: signed_area(&v),
            vertices: v,
            aabb,
        })
    }

    /// The vertices, counter-clockwise, without duplicate or collinear ones.
    ///
    /// ```
    /// # use dem_geom::{SimplePolygon, glam::DVec2};
    /// let t = SimplePolygon::new(&[DVec2::ZERO, DVec2::Y, DVec2::X]).unwrap();
    /// assert_eq!(t.vertices(), &[DVec2::X, DVec2::Y, DVec2::ZERO]);
    /// ```
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// The enclosed area (positive), by [`signed_area`].
    ///
    /// ```
    /// # use dem_geom::{SimplePolygon, glam::DVec2};
    /// let t = SimplePolygon::new(&[DVec2::ZERO, DVec2::Y, DVec2::X]).unwrap();
    /// assert_eq!(t.area(), 0.5);
    /// ```
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The bounding box of the vertices.
    ///
    /// ```
    /// # use dem_geom::{SimplePolygon, glam::DVec2};
    /// let t = SimplePolygon::new(&[DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::Y]).unwrap();
    /// assert_eq!(t.aabb().max, DVec2::new(2.0, 1.0));
    /// ```
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// Whether the closed region holds `p`: inside by the even–odd rule, or within
    /// 10⁻¹² of the bounding box's diagonal of the boundary (so points on the boundary,
    /// up to rounding, count as inside).
    ///
    /// ```
    /// # use dem_geom::{SimplePolygon, glam::DVec2};
    /// let sq = SimplePolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y]).unwrap();
    /// assert!(sq.contains(DVec2::splat(0.5)));
    /// assert!(sq.contains(DVec2::new(1.0, 0.3)));   // on an edge
    /// assert!(sq.contains(DVec2::ONE));             // a vertex
    /// assert!(!sq.contains(DVec2::new(1.0 + 1e-9, 0.3)));
    /// ```
    pub fn contains(&self, p: DVec2) -> bool {
        self.crossings_odd(p)
            || self.distance_to_boundary(p) <= BOUNDARY_TOL * self.aabb.extent().length()
    }

    /// Whether a horizontal ray from `p` to +x crosses the boundary an odd number of times
    /// (points on the boundary may go either way).
    fn crossings_odd(&self, p: DVec2) -> bool {
        let v = &self.vertices;
        let n = v.len();
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The distance from `p` to the boundary, whether `p` is inside or not: the least
    /// [`segment_distance`] to an edge.
    ///
    /// ```
    /// # use dem_geom::{SimplePolygon, glam::DVec2};
    /// let r = SimplePolygon::new(&[
    ///     DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(4.0, 2.0), DVec2::new(0.0, 2.0),
    /// ]).unwrap();
    /// assert_eq!(r.distance_to_boundary(DVec2::new(1.0, 1.5)), 0.5);
    /// assert_eq!(r.distance_to_boundary(DVec2::new(7.0, 6.0)), 5.0);
    /// ```
    pub fn distance_to_boundary(&self, p: DVec2) -> f64 {
        let v = &self.vertices;
        let n = v.len();
        (0..n)
            .map(|k| segment_distance(p, v[k], v[(k + 1) % n]))
            .fold(f64::INFINITY, f64::min)
    }

    /// The polygon cut into convex pieces along diagonals: ear clipping, then the
    /// Hertel–Mehlhorn merge of triangles across every diagonal not needed for convexity
    /// (at most four times the minimum number of pieces). The pieces are counter-clockwise,
    /// without collinear vertices, their interiors disjoint and their union the polygon; a
    /// convex polygon is one piece. `None` only if rounding defeats the ear clipping (no
    /// ear found). O(n³) at worst.
    ///
    /// ```
    /// use dem_geom::{SimplePolygon, planar::signed_area, glam::DVec2};
    /// let l = SimplePolygon::new(&[
    ///     DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.0),
    ///     DVec2::new(1.0, 1.0), DVec2::new(1.0, 2.0), DVec2::new(0.0, 2.0),
    /// ]).unwrap();
    /// let pieces = l.convex_pieces().unwrap();
    /// assert_eq!(pieces.len(), 2);
    /// let total: f64 = pieces.iter().map(|q| signed_area(q)).sum();
    /// assert_eq!(total, 3.0);
    /// ```
    pub fn convex_pieces(&self) -> Option<Vec<Vec<DVec2>>> {
        let v = &self.vertices;
        let mut pieces = ear_clipping(v)?;
        merge_across_diagonals(v, &mut pieces);
        Some(
            pieces
                .into_iter()
                .map(|p| {
                    let mut q: Vec<DVec2> = p.iter().map(|&k| v[k]).collect();
                    remove_straight_angles(&mut q);
                    q
                })
                .collect(),
        )
    }
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    cross(b - a, c - a)
}

fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether the closed segments `a b` and `c d` share a point.
fn segments_meet(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

/// The first pair `(i, j)`, `i < j` in lexicographic order, of non-neighbouring edges of
/// the closed polygon `v` that share a point. A sweep over the edges sorted by their
/// smallest x looks only at pairs whose x ranges overlap.
fn first_meeting_edges(v: &[DVec2]) -> Option<(usize, usize)> {
    let n = v.len();
    let lo = |i: usize| v[i].x.min(v[(i + 1) % n].x);
    let hi = |i: usize| v[i].x.max(v[(i + 1) % n].x);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| lo(a).total_cmp(&lo(b)).then(a.cmp(&b)));
    let mut first: Option<(usize, usize)> = None;
    for (s, &e) in order.iter().enumerate() {
        let reach = hi(e);
        for &f in &order[s + 1..] {
            if lo(f) > reach {
                break;
            }
            let (i, j) = (e.min(f), e.max(f));
            let neighbours = j == i + 1 || (i == 0 && j == n - 1);
            if neighbours || first.is_some_and(|p| p <= (i, j)) {
                continue;
            }
            if segments_meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) {
                first = Some((i, j));
            }
        }
    }
    first
}

/// Triangulates the counter-clockwise simple polygon `v` (no collinear vertices) by ear
/// clipping: index triangles, `None` if no ear is found.
fn ear_clipping(v: &[DVec2]) -> Option<Vec<Vec<usize>>> {
    let n = v.len();
    let mut idx: Vec<usize> = (0..n).collect();
    let mut pieces: Vec<Vec<usize>> = Vec::with_capacity(n);
    while idx.len() > 3 {
        let m = idx.len();
        let mut ear = None;
        for k in 0..m {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            if orient(v[a], v[b], v[c]) <= 0.0 {
                continue;
            }
            let blocked = idx.iter().any(|&q| {
                q != a
                    && q != b
                    && q != c
                    && orient(v[a], v[b], v[q]) >= 0.0
                    && orient(v[b], v[c], v[q]) >= 0.0
                    && orient(v[c], v[a], v[q]) >= 0.0
            });
            if !blocked {
                ear = Some(k);
                break;
            }
        }
        let k = ear?;
        let m = idx.len();
        pieces.push(vec![idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]]);
        idx.remove(k);
    }
    pieces.push(idx);
    Some(pieces)
}

/// Hertel–Mehlhorn: removes a diagonal between two index pieces whenever their union stays
/// convex, until none can go.
fn merge_across_diagonals(v: &[DVec2], pieces: &mut Vec<Vec<usize>>) {
    let convex = |p: &[usize]| {
        let m = p.len();
        (0..m).all(|k| orient(v[p[(k + m - 1) % m]], v[p[k]], v[p[(k + 1) % m]]) >= 0.0)
    };
    loop {
        let mut merged = false;
        'outer: for i in 0..pieces.len() {
            for j in i + 1..pieces.len() {
                if let Some(u) = merge_indexed(&pieces[i], &pieces[j])
                    && convex(&u)
                {
                    pieces[i] = u;
                    pieces.remove(j);
                    merged = true;
                    break 'outer;
                }
            }
        }
        if !merged {
            break;
        }
    }
}

/// The union of two index polygons sharing the edge `a → b` (in `p`) / `b → a` (in `q`).
fn merge_indexed(p: &[usize], q: &[usize]) -> Option<Vec<usize>> {
    let (m, l) = (p.len(), q.len());
    for s in 0..m {
        let (a, b) = (p[s], p[(s + 1) % m]);
        if let Some(t) = (0..l).find(|&t| q[t] == b && q[(t + 1) % l] == a) {
            // p from b round to a, then q from a (exclusive) round to b (exclusive).
            let mut u: Vec<usize> = (0..m).map(|k| p[(s + 1 + k) % m]).collect();
            u.extend((1..l - 1).map(|k| q[(t + 1 + k) % l]));
            return Some(u);
        }
    }
    None
}

/// Drops the vertices of a merged piece where a removed diagonal left an exactly straight
/// angle (the piece keeps at least three vertices).
fn remove_straight_angles(q: &mut Vec<DVec2>) {
    let mut k = 0;
    while q.len() > 3 && k < q.len() {
        let n = q.len();
        if orient(q[(k + n - 1) % n], q[k], q[(k + 1) % n]) == 0.0 {
            q.remove(k);
        } else {
            k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The comb of the old outline test: 11 units of area, several pieces, exact.
    #[test]
    fn decomposition_of_a_comb_is_exact() {
        let v = [
            DVec2::new(0.0, 0.0),
            DVec2::new(5.0, 0.0),
            DVec2::new(5.0, 3.0),
            DVec2::new(4.0, 3.0),
            DVec2::new(4.0, 1.0),
            DVec2::new(3.0, 1.0),
            DVec2::new(3.0, 3.0),
            DVec2::new(2.0, 3.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 3.0),
            DVec2::new(0.0, 3.0),
        ];
        let p = SimplePolygon::new(&v).unwrap();
        let pieces = p.convex_pieces().unwrap();
        let sum: f64 = pieces.iter().map(|q| signed_area(q)).sum();
        assert!((sum - p.area()).abs() < 1e-12);
        assert!((p.area() - 11.0).abs() < 1e-12);
        for q in &pieces {
            let m = q.len();
            assert!((0..m).all(|k| orient(q[(k + m - 1) % m], q[k], q[(k + 1) % m]) > 0.0));
        }
        assert!(p.contains(DVec2::new(0.5, 2.5)));
        assert!(!p.contains(DVec2::new(1.5, 2.5)));
    }

    /// The sweep finds the same first pair as the plain double loop over all pairs.
    #[test]
    fn the_sweep_finds_the_first_meeting_pair() {
        let all_pairs = |v: &[DVec2]| {
            let n = v.len();
            for i in 0..n {
                for j in i + 1..n {
                    if j == i + 1 || (i == 0 && j == n - 1) {
                        continue;
                    }
                    if segments_meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) {
                        return Some((i, j));
                    }
                }
            }
            None
        };
        // Star-like vertex lists with random radii: many of them cross themselves.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut crossing = 0;
        for _ in 0..2000 {
            let n = 3 + (rnd() * 12.0) as usize;
            // Half on a coarse grid, so that edges touch and overlap exactly.
            let grid = rnd() < 0.5;
            let v: Vec<DVec2> = (0..n)
                .map(|_| {
                    let p = DVec2::new(rnd(), rnd());
                    if grid { (p * 4.0).floor() } else { p }
                })
                .collect();
            let expected = all_pairs(&v);
            crossing += usize::from(expected.is_some());
            assert_eq!(first_meeting_edges(&v), expected, "{v:?}");
        }
        assert!(crossing > 500, "{crossing}");
    }
}
