//! The specimen's outline: which RVEs lie wholly inside it (Fig. 10b).

use dem_geom::Aabb;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{HomogError, Snapshot};

/// The outline of the specimen in its reference configuration, a closed polygon.
///
/// Only particles whose RVE circle lies wholly inside it become base particles (Section
/// 5.2, Fig. 10b): "inside" means inside by the even–odd rule and at least the circle's
/// radius from every edge, which for a simple polygon (convex or not, an L-shape for
/// instance) is exactly "the disc lies in the polygon". The vertices may be given in
/// either orientation.
///
/// `dem-mesh`'s `Outline` converts with `SpecimenOutline::polygon(outline.vertices())`.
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
pub struct SpecimenOutline {
    vertices: Vec<DVec2>,
}

fn signed_area(v: &[DVec2]) -> f64 {
    let n = v.len();
    (0..n).map(|i| v[i].perp_dot(v[(i + 1) % n])).sum::<f64>() * 0.5
}

impl SpecimenOutline {
    /// An outline from the vertices of a closed polygon (either orientation).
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
    /// ```
    pub fn polygon(vertices: &[DVec2]) -> Result<Self, HomogError> {
        if vertices.len() < 3 {
            return Err(HomogError::OutlineTooFewVertices {
                count: vertices.len(),
            });
        }
        if let Some((index, v)) = vertices
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.x.is_finite() && v.y.is_finite()))
        {
            return Err(HomogError::OutlineNonFinite {
                index,
                x: v.x,
                y: v.y,
            });
        }
        let area = signed_area(vertices);
        let scale = vertices
            .iter()
            .map(|v| (*v - vertices[0]).length_squared())
            .fold(0.0, f64::max);
        if area.abs() <= 1e-12 * scale {
            return Err(HomogError::OutlineDegenerate { area });
        }
        Ok(Self {
            vertices: vertices.to_vec(),
        })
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

    /// The vertices, as given.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// assert_eq!(r.vertices().len(), 4);
    /// ```
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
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
        signed_area(&self.vertices).abs()
    }

    /// Whether point `p` is inside (even–odd rule; points on an edge may go either way).
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// assert!(r.contains(DVec2::splat(0.5)));
    /// assert!(!r.contains(DVec2::new(1.5, 0.5)));
    /// ```
    pub fn contains(&self, p: DVec2) -> bool {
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

    /// The distance from `p` to the nearest edge.
    ///
    /// ```
    /// use dem_homog::SpecimenOutline;
    /// use dem_homog::glam::DVec2;
    /// let r = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::new(4.0, 2.0)).unwrap();
    /// assert_eq!(r.distance_to_boundary(DVec2::new(1.0, 1.5)), 0.5);
    /// ```
    pub fn distance_to_boundary(&self, p: DVec2) -> f64 {
        let v = &self.vertices;
        let n = v.len();
        (0..n)
            .map(|i| {
                let (a, b) = (v[i], v[(i + 1) % n]);
                let e = b - a;
                let len2 = e.length_squared();
                let t = if len2 > 0.0 {
                    ((p - a).dot(e) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p - (a + e * t)).length()
            })
            .fold(f64::INFINITY, f64::min)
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
