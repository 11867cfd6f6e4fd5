//! The specimen's outline: which RVEs lie wholly inside it (Fig. 10b).

use dem_geom::planar::{CleanUpError, signed_area};
use dem_geom::{Aabb, SimplePolygon, SimplePolygonError};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{HomogError, Snapshot};

/// The outline of the specimen in its reference configuration, a closed polygon.
///
/// Only particles whose RVE circle lies wholly inside it become base particles (Section
/// 5.2, Fig. 10b): "inside" means inside the polygon and at least the circle's radius from
/// every edge, which for a simple polygon (convex or not, an L-shape for instance) is
/// exactly "the disc lies in the polygon". It is a validated [`SimplePolygon`]: the vertices
/// may be given in either orientation, duplicate and collinear ones are dropped, and a
/// boundary that touches or crosses itself is refused.
///
/// `dem-mesh`'s `Outline` converts with
/// `SpecimenOutline::from(outline.as_simple_polygon().clone())`.
///
/// ```
/// use dem_homog::SpecimenOutline;
/// use dem_homog::glam::DVec2;
/// let box_ = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::new(4.0, 2.0)).unwrap();
/// assert!(box_.contains_disc(DVec2::new(2.0, 1.0), 1.0));   // touches top and bottom
/// assert!(!box_.contains_disc(DVec2::new(2.0, 1.0), 1.01));
/// assert_eq!(box_.area(), 8.0);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct SpecimenOutline {
    polygon: SimplePolygon,
}

impl From<SimplePolygon> for SpecimenOutline {
    /// The outline of a polygon validated elsewhere.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// use dem_geom::SimplePolygon;
    /// let t = SimplePolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::Y]).unwrap();
    /// assert_eq!(SpecimenOutline::from(t).area(), 0.5);
    /// ```
    fn from(polygon: SimplePolygon) -> Self {
        Self { polygon }
    }
}

impl SpecimenOutline {
    /// An outline from the vertices of a closed polygon (either orientation).
    ///
    /// A list of fewer than three vertices, a non-finite vertex and a polygon without area
    /// (or fewer than three distinct, non-collinear vertices) give
    /// [`HomogError::OutlineTooFewVertices`], [`HomogError::OutlineNonFinite`] and
    /// [`HomogError::OutlineDegenerate`]; any other flaw (a boundary that folds back,
    /// touches or crosses itself) [`HomogError::Outline`].
    ///
    /// ```
    /// use dem_homog::{HomogError, SpecimenOutline};
    /// use dem_homog::glam::DVec2;
    /// // An L-shape: the upper-right quadrant of the 2 × 2 square removed.
    /// let l = SpecimenOutline::polygon(&[
    ///     DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.0),
    ///     DVec2::new(1.0, 1.0), DVec2::new(1.0, 2.0), DVec2::new(0.0, 2.0),
    /// ]).unwrap();
    /// assert_eq!(l.area(), 3.0);
    /// assert!(!l.contains_disc(DVec2::new(1.5, 1.5), 0.1));
    /// assert_eq!(SpecimenOutline::polygon(&[DVec2::ZERO, DVec2::X]),
    ///            Err(HomogError::OutlineTooFewVertices { count: 2 }));
    /// let crossed = [DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 2.0), DVec2::new(1.0, 3.0)];
    /// assert!(matches!(SpecimenOutline::polygon(&crossed), Err(HomogError::Outline(_))));
    /// ```
    pub fn polygon(vertices: &[DVec2]) -> Result<Self, HomogError> {
        let polygon = SimplePolygon::new(vertices).map_err(|e| match e {
            SimplePolygonError::Vertices(CleanUpError::TooFewVertices { count })
                if count == vertices.len() =>
            {
                HomogError::OutlineTooFewVertices { count }
            }
            SimplePolygonError::Vertices(CleanUpError::NonFiniteVertex { index, x, y }) => {
                HomogError::OutlineNonFinite { index, x, y }
            }
            SimplePolygonError::Vertices(CleanUpError::ZeroArea { area, .. }) => {
                HomogError::OutlineDegenerate { area }
            }
            // Fewer than three distinct, non-collinear vertices: no area either.
            SimplePolygonError::Vertices(CleanUpError::TooFewVertices { .. }) => {
                HomogError::OutlineDegenerate {
                    area: signed_area(vertices),
                }
            }
            e => HomogError::Outline(e),
        })?;
        Ok(Self { polygon })
    }

    /// The axis-aligned rectangle with opposite corners `a` and `b`.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::new(0.4, 0.64), DVec2::ZERO).unwrap();
    /// assert!((r.area() - 0.256).abs() < 1e-15);
    /// ```
    pub fn rectangle(a: DVec2, b: DVec2) -> Result<Self, HomogError> {
        let (lo, hi) = (a.min(b), a.max(b));
        Self::polygon(&[lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)])
    }

    /// The rectangle of an axis-aligned box.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// use dem_geom::Aabb;
    /// let r = SpecimenOutline::from_aabb(&Aabb::new(DVec2::ZERO, DVec2::ONE)).unwrap();
    /// assert_eq!(r.area(), 1.0);
    /// ```
    pub fn from_aabb(aabb: &Aabb) -> Result<Self, HomogError> {
        Self::rectangle(aabb.min, aabb.max)
    }

    /// The bounding box of the particles' reference placements, each particle taken as
    /// the disc of its equal-area diameter: the outline to use when the specimen's own is
    /// not at hand (a rectangular specimen between platens).
    ///
    /// ```
    /// use dem_homog::{Snapshot, SpecimenOutline};
    /// use dem_homog::glam::DVec2;
    /// let s = Snapshot::at_rest(&[DVec2::ZERO, DVec2::new(3.0, 1.0)], &[1.0, 1.0]).unwrap();
    /// let r = SpecimenOutline::bounding_box(&s).unwrap();
    /// assert_eq!(r.vertices()[0], DVec2::new(-0.5, -0.5));
    /// assert_eq!(r.vertices()[2], DVec2::new(3.5, 1.5));
    /// ```
    pub fn bounding_box(snapshot: &Snapshot) -> Result<Self, HomogError> {
        snapshot.validate()?;
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for p in &snapshot.particles {
            let r = DVec2::splat(0.5 * p.diameter);
            lo = lo.min(p.reference_position - r);
            hi = hi.max(p.reference_position + r);
        }
        Self::rectangle(lo, hi)
    }

    /// The vertices, counter-clockwise, without duplicate or collinear ones.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// assert_eq!(r.vertices().len(), 4);
    /// ```
    pub fn vertices(&self) -> &[DVec2] {
        self.polygon.vertices()
    }

    /// The outline as a [`SimplePolygon`].
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::new(2.0, 1.0)).unwrap();
    /// assert_eq!(r.as_simple_polygon().aabb().max, DVec2::new(2.0, 1.0));
    /// ```
    pub fn as_simple_polygon(&self) -> &SimplePolygon {
        &self.polygon
    }

    /// The enclosed area (positive for either orientation).
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let t = SpecimenOutline::polygon(&[DVec2::ZERO, DVec2::Y, DVec2::X]).unwrap();
    /// assert_eq!(t.area(), 0.5);
    /// ```
    pub fn area(&self) -> f64 {
        self.polygon.area()
    }

    /// Whether point `p` is inside the closed outline ([`SimplePolygon::contains`]: points
    /// on an edge, up to rounding, count as inside).
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// assert!(r.contains(DVec2::splat(0.5)));
    /// assert!(!r.contains(DVec2::new(1.5, 0.5)));
    /// ```
    pub fn contains(&self, p: DVec2) -> bool {
        self.polygon.contains(p)
    }

    /// The distance from `p` to the nearest edge.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::new(4.0, 2.0)).unwrap();
    /// assert_eq!(r.distance_to_boundary(DVec2::new(1.0, 1.5)), 0.5);
    /// ```
    pub fn distance_to_boundary(&self, p: DVec2) -> f64 {
        self.polygon.distance_to_boundary(p)
    }

    /// Whether the disc of radius `r` about `centre` lies wholly inside (touching the
    /// boundary counts as inside): the test for base particles.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::new(10.0, 10.0)).unwrap();
    /// assert!(r.contains_disc(DVec2::new(2.5, 5.0), 2.5));
    /// assert!(!r.contains_disc(DVec2::new(2.4, 5.0), 2.5));
    /// assert!(!r.contains_disc(DVec2::new(-20.0, 5.0), 2.5)); // far outside
    /// ```
    pub fn contains_disc(&self, centre: DVec2, r: f64) -> bool {
        self.contains(centre) && self.distance_to_boundary(centre) >= r
    }
}
