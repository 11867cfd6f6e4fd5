//! Rigid walls and their overlap with polygons.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::overlap::summarize_buffer;
use crate::{ConvexPolygon, EdgeOrigin, MAX_VERTICES, Overlap, Pose};

/// What is wrong with the data given to a [`Wall`] constructor.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WallError {
    /// A point or direction has a NaN or infinite coordinate.
    #[error("wall `{name}` is not finite: ({x}, {y})")]
    NonFinite {
        /// Which input.
        name: &'static str,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// The normal of a half-plane has zero length.
    #[error("the wall normal has zero length")]
    ZeroNormal,
    /// The two ends of a segment wall coincide.
    #[error("the segment wall has zero length (start = end = ({x}, {y}))")]
    ZeroLength {
        /// x coordinate of the coinciding ends.
        x: f64,
        /// y coordinate of the coinciding ends.
        y: f64,
    },
    /// The ends of a segment wall are so far apart that its length is not a finite
    /// number (its direction could not be formed).
    #[error("the segment wall from ({x0}, {y0}) to ({x1}, {y1}) is too long to represent")]
    TooLong {
        /// x coordinate of the start.
        x0: f64,
        /// y coordinate of the start.
        y0: f64,
        /// x coordinate of the end.
        x1: f64,
        /// y coordinate of the end.
        y1: f64,
    },
    /// The normal of a half-plane built field by field is not of unit length (the
    /// constructors and deserialization normalise it).
    #[error("the wall normal has length {length}, not 1")]
    NotUnitNormal {
        /// Its length.
        length: f64,
    },
}

/// Relative tolerance on |normal| − 1 for a half-plane built field by field.
const UNIT_TOL: f64 = 1e-12;

/// The serialised form of a [`Wall`]: the same fields, checked on the way in.
#[derive(Serialize, Deserialize)]
enum WallData {
    HalfPlane { point: DVec2, normal: DVec2 },
    Segment { start: DVec2, end: DVec2 },
}

impl TryFrom<WallData> for Wall {
    type Error = WallError;
    fn try_from(d: WallData) -> Result<Self, WallError> {
        match d {
            WallData::HalfPlane { point, normal } => Wall::half_plane(point, normal),
            WallData::Segment { start, end } => Wall::segment(start, end),
        }
    }
}

impl From<Wall> for WallData {
    fn from(w: Wall) -> Self {
        match w {
            Wall::HalfPlane { point, normal } => WallData::HalfPlane { point, normal },
            Wall::Segment { start, end } => WallData::Segment { start, end },
        }
    }
}

/// A rigid wall. The solid side is where particles overlap it; its outward normal points
/// into the free space.
///
/// * [`Wall::HalfPlane`]: the solid is `{x : (x − point)·normal ≤ 0}`.
/// * [`Wall::Segment`]: a finite face from `start` to `end` with the free space on its left
///   (walls listed counter-clockwise around a box face inwards); the solid is the
///   semi-infinite strip behind the face, so a particle that slides past an end meets the
///   end as a corner.
///
/// Construct with [`Wall::half_plane`] or [`Wall::segment`], which validate and normalise.
/// A wall read through serde goes through the same constructors: a half-plane's normal is
/// **normalised** (a normal of length 3 reads as its unit vector), a zero or non-finite
/// normal, non-finite points and a segment of zero or unrepresentable length are
/// **refused**. A wall built field by field is checked by [`validate`](Wall::validate),
/// which the simulation builder calls for every wall.
///
/// ```
/// use dem_geom::{Wall, glam::DVec2};
/// let floor = Wall::half_plane(DVec2::ZERO, DVec2::new(0.0, 2.0)).unwrap();
/// assert_eq!(floor.normal(), DVec2::Y);
/// let face = Wall::segment(DVec2::ZERO, DVec2::new(1.0, 0.0)).unwrap();
/// assert_eq!(face.normal(), DVec2::Y);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "WallData", into = "WallData")]
pub enum Wall {
    /// An infinite straight wall.
    HalfPlane {
        /// A point on the wall's surface.
        point: DVec2,
        /// Unit outward normal (into the free space).
        normal: DVec2,
    },
    /// A finite straight wall face.
    Segment {
        /// First end of the face.
        start: DVec2,
        /// Second end; the free space lies to the left of start → end.
        end: DVec2,
    },
}

fn finite(name: &'static str, v: DVec2) -> Result<DVec2, WallError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(WallError::NonFinite {
            name,
            x: v.x,
            y: v.y,
        })
    }
}

impl Wall {
    /// A half-plane wall through `point` whose free side lies along `normal` (normalised here).
    ///
    /// ```
    /// # use dem_geom::{Wall, WallError, glam::DVec2};
    /// assert_eq!(Wall::half_plane(DVec2::ZERO, DVec2::ZERO), Err(WallError::ZeroNormal));
    /// ```
    pub fn half_plane(point: DVec2, normal: DVec2) -> Result<Self, WallError> {
        let point = finite("point", point)?;
        let normal = finite("normal", normal)?
            .try_normalize()
            .ok_or(WallError::ZeroNormal)?;
        Ok(Self::HalfPlane { point, normal })
    }

    /// A finite wall face from `start` to `end`, free space on its left.
    ///
    /// ```
    /// # use dem_geom::{Wall, glam::DVec2};
    /// assert!(Wall::segment(DVec2::ONE, DVec2::ONE).is_err());
    /// ```
    pub fn segment(start: DVec2, end: DVec2) -> Result<Self, WallError> {
        let start = finite("start", start)?;
        let end = finite("end", end)?;
        if start == end {
            return Err(WallError::ZeroLength {
                x: start.x,
                y: start.y,
            });
        }
        if !(end - start).length().is_finite() {
            return Err(WallError::TooLong {
                x0: start.x,
                y0: start.y,
                x1: end.x,
                y1: end.y,
            });
        }
        Ok(Self::Segment { start, end })
    }

    /// Checks a wall however it was made (the constructors' rules, and a half-plane's
    /// normal of unit length to 10⁻¹²): what the simulation builder runs on every wall.
    ///
    /// ```
    /// # use dem_geom::{Wall, WallError, glam::DVec2};
    /// assert!(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap().validate().is_ok());
    /// let long = Wall::HalfPlane { point: DVec2::ZERO, normal: DVec2::new(0.0, 3.0) };
    /// assert_eq!(long.validate(), Err(WallError::NotUnitNormal { length: 3.0 }));
    /// let far = Wall::Segment { start: DVec2::splat(-1e308), end: DVec2::splat(1e308) };
    /// assert!(matches!(far.validate(), Err(WallError::TooLong { .. })));
    /// ```
    pub fn validate(&self) -> Result<(), WallError> {
        match *self {
            Self::HalfPlane { point, normal } => {
                Self::half_plane(point, normal)?;
                let length = normal.length();
                if (length - 1.0).abs() > UNIT_TOL {
                    return Err(WallError::NotUnitNormal { length });
                }
                Ok(())
            }
            Self::Segment { start, end } => Self::segment(start, end).map(|_| ()),
        }
    }

    /// The unit outward normal of the face.
    ///
    /// ```
    /// # use dem_geom::{Wall, glam::DVec2};
    /// let w = Wall::segment(DVec2::new(1.0, 0.0), DVec2::ZERO).unwrap();
    /// assert_eq!(w.normal(), -DVec2::Y);
    /// ```
    pub fn normal(&self) -> DVec2 {
        match *self {
            Self::HalfPlane { normal, .. } => normal,
            Self::Segment { start, end } => (end - start).normalize_or_zero().perp(),
        }
    }

    /// The same wall moved by `d`.
    ///
    /// ```
    /// # use dem_geom::{Wall, glam::DVec2};
    /// let w = Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap().translated(DVec2::Y);
    /// assert_eq!(w, Wall::half_plane(DVec2::Y, DVec2::Y).unwrap());
    /// ```
    pub fn translated(self, d: DVec2) -> Self {
        match self {
            Self::HalfPlane { point, normal } => Self::HalfPlane {
                point: point + d,
                normal,
            },
            Self::Segment { start, end } => Self::Segment {
                start: start + d,
                end: end + d,
            },
        }
    }

    /// Signed distance of `p` from the wall's face line, positive on the free side.
    ///
    /// ```
    /// # use dem_geom::{Wall, glam::DVec2};
    /// let w = Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap();
    /// assert_eq!(w.signed_distance(DVec2::new(5.0, 2.0)), 2.0);
    /// ```
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        match *self {
            Self::HalfPlane { point, normal } => normal.dot(p - point),
            Self::Segment { start, .. } => self.normal().dot(p - start),
        }
    }

    /// Whether a circle of radius `r` about `p` can touch the wall (a cheap pre-test).
    ///
    /// ```
    /// # use dem_geom::{Wall, glam::DVec2};
    /// let w = Wall::segment(DVec2::ZERO, DVec2::X).unwrap();
    /// assert!(w.may_touch(DVec2::new(0.5, 0.2), 0.3));
    /// assert!(!w.may_touch(DVec2::new(3.0, 0.2), 0.3));
    /// ```
    pub fn may_touch(&self, p: DVec2, r: f64) -> bool {
        if self.signed_distance(p) >= r {
            return false;
        }
        match *self {
            Self::HalfPlane { .. } => true,
            Self::Segment { start, end } => {
                let t = (end - start).normalize_or_zero();
                let s = t.dot(p - start);
                s > -r && s < (end - start).length() + r
            }
        }
    }
}

/// One half-plane `{x : n·(x − p) ≤ 0}` of a wall's solid, labelled by its face index.
#[derive(Clone, Copy)]
struct Plane {
    p: DVec2,
    n: DVec2,
    face: u16,
}

/// Clips the polygon in `verts[..len]` (with edge origins) by one plane, in place.
///
/// This is the contact pass's own Sutherland–Hodgman step, not
/// [`planar::clip_half_plane`](crate::planar::clip_half_plane): it works in fixed stack
/// arrays (no heap in the hot loop), labels the edge it creates with the wall's face for
/// the overlap summary, and keeps its exact arithmetic (no tolerance, no snapping), which
/// the wall contacts of every simulation depend on.
fn clip(
    verts: &mut [DVec2; MAX_VERTICES + 3],
    origins: &mut [EdgeOrigin; MAX_VERTICES + 3],
    len: usize,
    plane: Plane,
) -> usize {
    let mut out_v = [DVec2::ZERO; MAX_VERTICES + 3];
    let mut out_o = [EdgeOrigin::default(); MAX_VERTICES + 3];
    let mut k = 0;
    for i in 0..len {
        let cur = verts[i];
        let nxt = verts[if i + 1 == len { 0 } else { i + 1 }];
        let dc = plane.n.dot(cur - plane.p);
        let dn = plane.n.dot(nxt - plane.p);
        let inside_c = dc <= 0.0;
        let inside_n = dn <= 0.0;
        if inside_c {
            if k < out_v.len() {
                out_v[k] = cur;
                out_o[k] = origins[i];
                k += 1;
            }
            if !inside_n && k < out_v.len() {
                out_v[k] = cur + (nxt - cur) * (dc / (dc - dn));
                out_o[k] = EdgeOrigin::B(plane.face);
                k += 1;
            }
        } else if inside_n && k < out_v.len() {
            out_v[k] = cur + (nxt - cur) * (dc / (dc - dn));
            out_o[k] = origins[i];
            k += 1;
        }
    }
    *verts = out_v;
    *origins = out_o;
    k
}

/// The overlap of a polygon with a wall, the hot-path form: `verts` are the polygon's
/// counter-clockwise vertices relative to its reference point, which sits at `centre`.
/// The polygon is "A" and the wall "B": the normal points from the polygon into the wall,
/// and the result is relative to `centre`. O(n) per half-plane of the wall.
///
/// ```
/// use dem_geom::{ConvexPolygon, Wall, polygon_wall_overlap, glam::DVec2};
/// let sq = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
/// let floor = Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap();
/// let o = polygon_wall_overlap(sq.vertices(), DVec2::new(0.0, 0.4), &floor).unwrap();
/// assert!((o.area - 0.1).abs() < 1e-15);
/// assert!((o.normal + DVec2::Y).length() < 1e-15);
/// assert!((o.contact_line_length - 1.0).abs() < 1e-15);
/// ```
pub fn polygon_wall_overlap(verts: &[DVec2], centre: DVec2, wall: &Wall) -> Option<Overlap> {
    let n = verts.len();
    if !(3..=MAX_VERTICES).contains(&n) || !centre.is_finite() {
        return None;
    }
    let mut planes = [Plane {
        p: DVec2::ZERO,
        n: DVec2::ZERO,
        face: 0,
    }; 3];
    let count = match *wall {
        Wall::HalfPlane { point, normal } => {
            planes[0] = Plane {
                p: point - centre,
                n: normal,
                face: 0,
            };
            1
        }
        Wall::Segment { start, end } => {
            let t = (end - start).try_normalize()?;
            let (s, e) = (start - centre, end - centre);
            planes[0] = Plane {
                p: s,
                n: t.perp(),
                face: 0,
            };
            planes[1] = Plane {
                p: s,
                n: -t,
                face: 1,
            };
            planes[2] = Plane {
                p: e,
                n: t,
                face: 2,
            };
            3
        }
    };
    // Quick rejection against each plane before any copying.
    for pl in &planes[..count] {
        if verts.iter().all(|v| pl.n.dot(*v - pl.p) >= 0.0) {
            return None;
        }
    }
    let mut v = [DVec2::ZERO; MAX_VERTICES + 3];
    let mut o = [EdgeOrigin::default(); MAX_VERTICES + 3];
    v[..n].copy_from_slice(verts);
    for (k, slot) in o.iter_mut().enumerate().take(n) {
        *slot = EdgeOrigin::A(k as u16);
    }
    let mut len = n;
    let mut scale: f64 = 0.0;
    for k in 0..n {
        scale = scale.max((verts[(k + 1) % n] - verts[k]).length());
    }
    for pl in &planes[..count] {
        len = clip(&mut v, &mut o, len, *pl);
        if len < 3 {
            return None;
        }
    }
    summarize_buffer(&v[..len], &o[..len], -wall.normal(), scale)
}

/// The overlap of `poly` at `pose` with `wall`, in world coordinates.
///
/// ```
/// use dem_geom::{ConvexPolygon, Pose, Wall, overlap_wall, glam::DVec2};
/// let hex = ConvexPolygon::regular(6, 1.0).unwrap();
/// let floor = Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap();
/// let o = overlap_wall(&hex, &Pose::from_position(DVec2::new(2.0, 0.8)), &floor).unwrap();
/// assert!(o.contact_point.y.abs() < 0.1 && (o.contact_point.x - 2.0).abs() < 1e-12);
/// ```
pub fn overlap_wall(poly: &ConvexPolygon, pose: &Pose, wall: &Wall) -> Option<Overlap> {
    let mut v = [DVec2::ZERO; MAX_VERTICES];
    let n = poly.rotate_into(pose.rotation(), &mut v);
    polygon_wall_overlap(&v[..n], pose.position, wall).map(|o| o.translated(pose.position))
}
