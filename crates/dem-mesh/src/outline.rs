//! Specimen outlines: rectangles, L-shapes and general simple polygons.

use dem_geom::planar::{CleanUpError, HalfPlane, cross};
use dem_geom::{Aabb, SimplePolygon, SimplePolygonError};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::{MeshError, finite_point};
use crate::geom::bounds;

/// A quadrant of a rectangle, named by the corner it contains.
///
/// ```
/// use dem_mesh::Quadrant;
/// assert_eq!(Quadrant::default(), Quadrant::UpperRight);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Quadrant {
    /// The quadrant at the `(max.x, max.y)` corner: removing it leaves the letter "L" (the
    /// L-shaped panel of Winkler et al. 2001).
    #[default]
    UpperRight,
    /// The quadrant at the `(min.x, max.y)` corner.
    UpperLeft,
    /// The quadrant at the `(min.x, min.y)` corner.
    LowerLeft,
    /// The quadrant at the `(max.x, min.y)` corner.
    LowerRight,
}

impl Quadrant {
    /// Whether the quadrant lies on the `max.x` side.
    fn right(self) -> bool {
        matches!(self, Self::UpperRight | Self::LowerRight)
    }

    /// Whether the quadrant lies on the `max.y` side.
    fn upper(self) -> bool {
        matches!(self, Self::UpperRight | Self::UpperLeft)
    }
}

/// A side of an axis-aligned box.
///
/// ```
/// use dem_mesh::Side;
/// assert_eq!(Side::ALL.len(), 4);
/// assert_eq!(Side::Top.group_name(), "top");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// The side `y = max.y`.
    Top,
    /// The side `y = min.y`.
    Bottom,
    /// The side `x = min.x`.
    Left,
    /// The side `x = max.x`.
    Right,
}

impl Side {
    /// The four sides, in the order top, bottom, left, right.
    ///
    /// ```
    /// use dem_mesh::Side;
    /// let names: Vec<_> = Side::ALL.iter().map(|s| s.group_name()).collect();
    /// assert_eq!(names, ["top", "bottom", "left", "right"]);
    /// ```
    pub const ALL: [Side; 4] = [Side::Top, Side::Bottom, Side::Left, Side::Right];

    /// The name of the group of particles touching this side (`"top"`, `"bottom"`, `"left"`,
    /// `"right"`), see [`Groups`](crate::Groups).
    ///
    /// ```
    /// # use dem_mesh::Side;
    /// assert_eq!(Side::Right.group_name(), "right");
    /// ```
    pub fn group_name(self) -> &'static str {
        match self {
            Side::Top => "top",
            Side::Bottom => "bottom",
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// How far `p` lies inside the box from this side (negative outside).
    pub(crate) fn depth(self, aabb: &Aabb, p: DVec2) -> f64 {
        match self {
            Side::Top => aabb.max.y - p.y,
            Side::Bottom => p.y - aabb.min.y,
            Side::Left => p.x - aabb.min.x,
            Side::Right => aabb.max.x - p.x,
        }
    }
}

/// The description of an outline, as given to its constructor (and as serialised).
///
/// ```
/// use dem_mesh::{Outline, OutlineShape, glam::DVec2};
/// let o = Outline::rectangle(DVec2::ZERO, DVec2::new(0.4, 0.64)).unwrap();
/// assert!(matches!(o.shape(), OutlineShape::Rectangle { .. }));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum OutlineShape {
    /// The axis-aligned rectangle `[min, max]`.
    Rectangle {
        /// Lower-left corner.
        min: DVec2,
        /// Upper-right corner.
        max: DVec2,
    },
    /// The rectangle `[min, max]` without the quadrant `removed` cut off at the reentrant
    /// corner `corner` (strictly inside the rectangle).
    LShape {
        /// Lower-left corner of the outer rectangle.
        min: DVec2,
        /// Upper-right corner of the outer rectangle.
        max: DVec2,
        /// The reentrant corner.
        corner: DVec2,
        /// Which quadrant is removed.
        removed: Quadrant,
    },
    /// A simple polygon (either winding).
    Polygon {
        /// The vertices, in order.
        vertices: Vec<DVec2>,
    },
}

/// The reentrant corner of an L-shape.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Reentrant {
    corner: DVec2,
    removed: Quadrant,
}

/// A validated specimen outline: the region the particles fill.
///
/// Three shapes: [`rectangle`](Self::rectangle), [`l_shape`](Self::l_shape) and a general
/// simple [`polygon`](Self::polygon). Every outline is a [`SimplePolygon`]
/// ([`as_simple_polygon`](Self::as_simple_polygon)), which gives its boundary
/// (counter-clockwise), area, bounding box and distances, and carries a decomposition into
/// convex pieces, which the generators clip cells with.
///
/// ```
/// use dem_mesh::{Outline, Quadrant, glam::DVec2};
/// // Winkler's L-shaped panel: 50 cm × 50 cm with the upper-right 25 cm × 25 cm removed.
/// let l = Outline::l_shape(DVec2::ZERO, DVec2::splat(0.5), DVec2::splat(0.25),
///                          Quadrant::UpperRight).unwrap();
/// assert!((l.area() - 0.1875).abs() < 1e-15);
/// assert!(l.contains(DVec2::new(0.1, 0.4)));
/// assert!(!l.contains(DVec2::new(0.4, 0.4)));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "OutlineShape", into = "OutlineShape")]
pub struct Outline {
    shape: OutlineShape,
    polygon: SimplePolygon,
    pieces: Vec<Vec<DVec2>>,
}

impl TryFrom<OutlineShape> for Outline {
    type Error = MeshError;
    fn try_from(s: OutlineShape) -> Result<Self, MeshError> {
        match s {
            OutlineShape::Rectangle { min, max } => Self::rectangle(min, max),
            OutlineShape::LShape {
                min,
                max,
                corner,
                removed,
            } => Self::l_shape(min, max, corner, removed),
            OutlineShape::Polygon { vertices } => Self::polygon(&vertices),
        }
    }
}

impl From<Outline> for OutlineShape {
    fn from(o: Outline) -> Self {
        o.shape
    }
}

fn check_box(min: DVec2, max: DVec2) -> Result<(), MeshError> {
    finite_point("min", min)?;
    finite_point("max", max)?;
    if !(max.x > min.x && max.y > min.y) {
        return Err(MeshError::InvalidPoint {
            name: "max",
            x: max.x,
            y: max.y,
            reason: "must exceed `min` in both coordinates",
        });
    }
    Ok(())
}

fn rect_vertices(min: DVec2, max: DVec2) -> Vec<DVec2> {
    vec![min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y)]
}

/// The boundary of an L-shape, counter-clockwise (see [`Outline::l_shape`]).
fn l_vertices(lo: DVec2, hi: DVec2, c: DVec2, removed: Quadrant) -> Vec<DVec2> {
    match removed {
        Quadrant::UpperRight => vec![
            lo,
            DVec2::new(hi.x, lo.y),
            DVec2::new(hi.x, c.y),
            c,
            DVec2::new(c.x, hi.y),
            DVec2::new(lo.x, hi.y),
        ],
        Quadrant::UpperLeft => vec![
            lo,
            DVec2::new(hi.x, lo.y),
            hi,
            DVec2::new(c.x, hi.y),
            c,
            DVec2::new(lo.x, c.y),
        ],
        Quadrant::LowerLeft => vec![
            DVec2::new(c.x, lo.y),
            DVec2::new(hi.x, lo.y),
            hi,
            DVec2::new(lo.x, hi.y),
            DVec2::new(lo.x, c.y),
            c,
        ],
        Quadrant::LowerRight => vec![
            lo,
            DVec2::new(c.x, lo.y),
            c,
            DVec2::new(hi.x, c.y),
            hi,
            DVec2::new(lo.x, hi.y),
        ],
    }
}

/// The two rectangles of an L-shape: the full-width strip away from the removed quadrant,
/// and the rest (the cut extends the removed quadrant's horizontal edge).
fn l_pieces(lo: DVec2, hi: DVec2, c: DVec2, removed: Quadrant) -> Vec<Vec<DVec2>> {
    let (strip, rest) = if removed.upper() {
        let strip = (lo, DVec2::new(hi.x, c.y));
        let rest = if removed.right() {
            (DVec2::new(lo.x, c.y), DVec2::new(c.x, hi.y))
        } else {
            (c, hi)
        };
        (strip, rest)
    } else {
        let strip = (DVec2::new(lo.x, c.y), hi);
        let rest = if removed.right() {
            (lo, c)
        } else {
            (DVec2::new(c.x, lo.y), DVec2::new(hi.x, c.y))
        };
        (strip, rest)
    };
    vec![
        rect_vertices(strip.0, strip.1),
        rect_vertices(rest.0, rest.1),
    ]
}

/// The validated boundary of an outline, its errors told as [`MeshError::InvalidOutline`].
fn boundary(vertices: &[DVec2]) -> Result<SimplePolygon, MeshError> {
    SimplePolygon::new(vertices).map_err(|e| {
        let (index, reason) = match e {
            SimplePolygonError::Vertices(CleanUpError::TooFewVertices { count })
                if count == vertices.len() =>
            {
                (count, "at least 3 vertices are needed")
            }
            SimplePolygonError::Vertices(CleanUpError::TooFewVertices { .. }) => {
                (0, "fewer than 3 distinct, non-collinear vertices")
            }
            SimplePolygonError::Vertices(CleanUpError::NonFiniteVertex { index, .. }) => {
                (index, "vertex is not finite")
            }
            SimplePolygonError::Vertices(CleanUpError::ZeroArea { .. }) => {
                (0, "the polygon encloses no area")
            }
            SimplePolygonError::Vertices(CleanUpError::FoldsBack { index }) => {
                (index, "the boundary folds back on itself")
            }
            SimplePolygonError::SelfIntersecting { other, .. } => {
                (other, "the polygon touches or crosses itself")
            }
            e => (
                e.vertex().unwrap_or(0),
                "the vertices do not form a simple polygon",
            ),
        };
        MeshError::InvalidOutline { index, reason }
    })
}

impl Outline {
    /// The axis-aligned rectangle `[min, max]`.
    ///
    /// ```
    /// use dem_mesh::{Outline, glam::DVec2};
    /// // The dense biaxial specimen of Section 5.5: 40 cm wide, 64 cm high.
    /// let r = Outline::rectangle(DVec2::ZERO, DVec2::new(0.40, 0.64)).unwrap();
    /// assert!((r.area() - 0.256).abs() < 1e-15);
    /// assert!(Outline::rectangle(DVec2::ONE, DVec2::ZERO).is_err());
    /// ```
    pub fn rectangle(min: DVec2, max: DVec2) -> Result<Self, MeshError> {
        check_box(min, max)?;
        let vertices = rect_vertices(min, max);
        Ok(Self {
            shape: OutlineShape::Rectangle { min, max },
            polygon: boundary(&vertices)?,
            pieces: vec![vertices],
        })
    }

    /// The rectangle `[min, max]` with the quadrant `removed` cut off at the reentrant
    /// corner `corner`, which must lie strictly inside the rectangle.
    ///
    /// [`Quadrant::UpperRight`] gives the letter "L" of the L-shaped panel of Winkler,
    /// Hofstetter & Niederwanger (2001), the benchmark mimicked in Section 6.2.1: a
    /// 500 mm × 500 mm panel with the upper-right 250 mm × 250 mm removed, loaded at the right
    /// end of its lower leg, the crack starting at the reentrant corner.
    ///
    /// ```
    /// use dem_mesh::{Outline, Quadrant, glam::DVec2};
    /// let l = Outline::l_shape(DVec2::ZERO, DVec2::splat(0.5), DVec2::splat(0.25),
    ///                          Quadrant::LowerLeft).unwrap();
    /// assert!(!l.contains(DVec2::splat(0.1)));
    /// assert_eq!(l.vertices().len(), 6);
    /// let bad = Outline::l_shape(DVec2::ZERO, DVec2::ONE, DVec2::new(1.0, 0.5),
    ///                            Quadrant::UpperRight);
    /// assert!(bad.is_err());
    /// ```
    pub fn l_shape(
        min: DVec2,
        max: DVec2,
        corner: DVec2,
        removed: Quadrant,
    ) -> Result<Self, MeshError> {
        check_box(min, max)?;
        finite_point("corner", corner)?;
        if !(corner.x > min.x && corner.x < max.x && corner.y > min.y && corner.y < max.y) {
            return Err(MeshError::InvalidPoint {
                name: "corner",
                x: corner.x,
                y: corner.y,
                reason: "must lie strictly inside the rectangle [min, max]",
            });
        }
        Ok(Self {
            shape: OutlineShape::LShape {
                min,
                max,
                corner,
                removed,
            },
            polygon: boundary(&l_vertices(min, max, corner, removed))?,
            pieces: l_pieces(min, max, corner, removed),
        })
    }

    /// A simple polygon given by its vertices in order (either winding). Duplicate and
    /// collinear vertices are removed; the polygon must not touch or cross itself and must
    /// enclose a positive area. It is decomposed into convex pieces (ear clipping followed
    /// by the Hertel–Mehlhorn merge), which the lattice clips cells with.
    ///
    /// Cells are clipped edge by edge, so keep the outline's edges no shorter than about
    /// the lattice spacing: a cell cut by many tiny edges could exceed
    /// [`MAX_VERTICES`](dem_geom::MAX_VERTICES).
    ///
    /// ```
    /// use dem_mesh::{Outline, glam::DVec2};
    /// let tri = Outline::polygon(&[DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)])
    ///     .unwrap();
    /// assert!((tri.area() - 0.5).abs() < 1e-15);
    /// let bowtie = Outline::polygon(&[
    ///     DVec2::ZERO, DVec2::new(1.0, 1.0), DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0),
    /// ]);
    /// assert!(bowtie.is_err());
    /// ```
    pub fn polygon(vertices: &[DVec2]) -> Result<Self, MeshError> {
        let polygon = boundary(vertices)?;
        let pieces = polygon.convex_pieces().ok_or(MeshError::InvalidOutline {
            index: 0,
            reason: "the polygon could not be triangulated",
        })?;
        Ok(Self {
            shape: OutlineShape::Polygon {
                vertices: vertices.to_vec(),
            },
            polygon,
            pieces,
        })
    }

    /// The shape as it was given.
    ///
    /// ```
    /// # use dem_mesh::{Outline, OutlineShape, glam::DVec2};
    /// let r = Outline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// assert_eq!(r.shape(), &OutlineShape::Rectangle { min: DVec2::ZERO, max: DVec2::ONE });
    /// ```
    pub fn shape(&self) -> &OutlineShape {
        &self.shape
    }

    /// The boundary, counter-clockwise, without duplicate or collinear vertices.
    ///
    /// ```
    /// # use dem_mesh::{Outline, glam::DVec2};
    /// let r = Outline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// assert_eq!(r.vertices()[2], DVec2::ONE);
    /// ```
    pub fn vertices(&self) -> &[DVec2] {
        self.polygon.vertices()
    }

    /// The outline as a [`SimplePolygon`]: its boundary, area, bounding box, containment
    /// and distances (e.g. for `dem-homog`'s `SpecimenOutline`, which wraps one).
    ///
    /// ```
    /// # use dem_mesh::{Outline, glam::DVec2};
    /// let r = Outline::rectangle(DVec2::ZERO, DVec2::new(2.0, 3.0)).unwrap();
    /// assert_eq!(r.as_simple_polygon().area(), 6.0);
    /// assert_eq!(r.as_simple_polygon().vertices(), r.vertices());
    /// ```
    pub fn as_simple_polygon(&self) -> &SimplePolygon {
        &self.polygon
    }

    /// The enclosed area.
    ///
    /// ```
    /// # use dem_mesh::{Outline, glam::DVec2};
    /// assert_eq!(Outline::rectangle(DVec2::ZERO, DVec2::new(2.0, 3.0)).unwrap().area(), 6.0);
    /// ```
    pub fn area(&self) -> f64 {
        self.polygon.area()
    }

    /// The bounding box (for the named [`Side`]s and groups).
    ///
    /// ```
    /// # use dem_mesh::{Outline, glam::DVec2};
    /// let r = Outline::rectangle(DVec2::ZERO, DVec2::new(2.0, 3.0)).unwrap();
    /// assert_eq!(r.aabb().max, DVec2::new(2.0, 3.0));
    /// ```
    pub fn aabb(&self) -> Aabb {
        self.polygon.aabb()
    }

    /// The convex pieces the outline is cut into for clipping (counter-clockwise, disjoint
    /// interiors, their union the outline): one for a rectangle, two rectangles for an
    /// L-shape (the cut extends the removed quadrant's horizontal edge), the Hertel–Mehlhorn
    /// decomposition of a polygon.
    ///
    /// ```
    /// # use dem_mesh::{Outline, Quadrant, glam::DVec2};
    /// let l = Outline::l_shape(DVec2::ZERO, DVec2::ONE, DVec2::splat(0.5), Quadrant::UpperRight)
    ///     .unwrap();
    /// assert_eq!(l.convex_pieces().len(), 2);
    /// ```
    pub fn convex_pieces(&self) -> &[Vec<DVec2>] {
        &self.pieces
    }

    /// Whether the closed region holds `p` (points on the boundary count as inside). A
    /// rectangle or L-shape is tested exactly against its box (and removed quadrant), a
    /// polygon by [`SimplePolygon::contains`] (within 10⁻¹² of its size of the boundary).
    ///
    /// ```
    /// # use dem_mesh::{Outline, glam::DVec2};
    /// let r = Outline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// assert!(r.contains(DVec2::new(1.0, 0.5)));
    /// assert!(!r.contains(DVec2::new(1.1, 0.5)));
    /// ```
    pub fn contains(&self, p: DVec2) -> bool {
        match &self.shape {
            OutlineShape::Rectangle { .. } => self.aabb().contains(p),
            OutlineShape::LShape {
                corner, removed, ..
            } => self.aabb().contains(p) && !in_open_quadrant(p, *corner, *removed),
            OutlineShape::Polygon { .. } => self.polygon.contains(p),
        }
    }

    /// The distance from `p` to the boundary (whether `p` is inside or not).
    ///
    /// ```
    /// # use dem_mesh::{Outline, glam::DVec2};
    /// let r = Outline::rectangle(DVec2::ZERO, DVec2::new(2.0, 1.0)).unwrap();
    /// assert!((r.distance_to_boundary(DVec2::new(0.5, 0.6)) - 0.4).abs() < 1e-15);
    /// ```
    pub fn distance_to_boundary(&self, p: DVec2) -> f64 {
        self.polygon.distance_to_boundary(p)
    }

    /// The reentrant corner of an L-shape.
    fn reentrant(&self) -> Option<Reentrant> {
        match &self.shape {
            OutlineShape::LShape {
                corner, removed, ..
            } => Some(Reentrant {
                corner: *corner,
                removed: *removed,
            }),
            _ => None,
        }
    }

    /// The clipping description in coordinates relative to `origin`.
    pub(crate) fn local(&self, origin: DVec2) -> LocalOutline {
        let shift = |v: &[DVec2]| -> Vec<DVec2> { v.iter().map(|p| *p - origin).collect() };
        let pieces = self
            .pieces
            .iter()
            .map(|q| {
                let q = shift(q);
                let n = q.len();
                let planes = (0..n)
                    .map(|k| HalfPlane::left_of(q[k], q[(k + 1) % n]))
                    .collect();
                let (lo, hi) = bounds(&q);
                LocalPiece { lo, hi, planes }
            })
            .collect();
        let aabb = self.aabb();
        let extent = aabb.max - origin;
        let low = aabb.min - origin;
        let v = shift(self.vertices());
        let n = v.len();
        let reflex = (0..n)
            .filter_map(|k| {
                let (p, c, q) = (v[(k + n - 1) % n], v[k], v[(k + 1) % n]);
                (cross(c - p, q - c) < 0.0).then(|| {
                    let d_in = (c - p).normalize();
                    let d_out = (q - c).normalize();
                    ReflexCorner {
                        at: c,
                        first: d_out,
                        last: -d_in,
                        lo: d_in,
                        hi: -d_out,
                    }
                })
            })
            .collect();
        LocalOutline {
            shape: self.shape.clone(),
            low,
            extent,
            pieces,
            reflex,
            reentrant: self.reentrant().map(|r| Reentrant {
                corner: r.corner - origin,
                removed: r.removed,
            }),
            polygon: self.polygon.clone(),
            origin,
        }
    }
}

/// Whether `p` lies in the open quadrant `removed` at `corner`.
fn in_open_quadrant(p: DVec2, corner: DVec2, removed: Quadrant) -> bool {
    let right = p.x > corner.x;
    let left = p.x < corner.x;
    let up = p.y > corner.y;
    let down = p.y < corner.y;
    match removed {
        Quadrant::UpperRight => right && up,
        Quadrant::UpperLeft => left && up,
        Quadrant::LowerLeft => left && down,
        Quadrant::LowerRight => right && down,
    }
}

/// A reflex vertex of an outline's boundary, with the directions that bound its interior
/// angle α > 180° (from `first` counter-clockwise to `last`) and the sector of cut
/// directions (from `lo` counter-clockwise to `hi`, of angle 360° − α) that split the
/// interior into two convex angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ReflexCorner {
    pub(crate) at: DVec2,
    pub(crate) first: DVec2,
    pub(crate) last: DVec2,
    pub(crate) lo: DVec2,
    pub(crate) hi: DVec2,
}

/// One convex piece of an outline, relative to the lattice origin.
#[derive(Clone, Debug)]
pub(crate) struct LocalPiece {
    pub(crate) lo: DVec2,
    pub(crate) hi: DVec2,
    pub(crate) planes: Vec<HalfPlane>,
}

/// An outline in lattice coordinates, ready for clipping.
#[derive(Clone, Debug)]
pub(crate) struct LocalOutline {
    shape: OutlineShape,
    /// The bounding box's lower corner (zero when the origin is the box's corner).
    pub(crate) low: DVec2,
    /// The bounding box's upper corner.
    pub(crate) extent: DVec2,
    pub(crate) pieces: Vec<LocalPiece>,
    /// The reflex vertices of the boundary.
    pub(crate) reflex: Vec<ReflexCorner>,
    reentrant: Option<Reentrant>,
    /// The outline itself (world coordinates) and where the local frame's origin lies.
    polygon: SimplePolygon,
    origin: DVec2,
}

impl LocalOutline {
    /// Whether the closed region holds `p` (local coordinates).
    pub(crate) fn contains(&self, p: DVec2) -> bool {
        let in_box =
            p.x >= self.low.x && p.x <= self.extent.x && p.y >= self.low.y && p.y <= self.extent.y;
        match &self.shape {
            OutlineShape::Rectangle { .. } => in_box,
            OutlineShape::LShape { .. } => {
                in_box
                    && !self
                        .reentrant
                        .is_some_and(|r| in_open_quadrant(p, r.corner, r.removed))
            }
            OutlineShape::Polygon { .. } => self.polygon.contains(p + self.origin),
        }
    }
}
