//! Validated convex polygons stored about their centroid.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::planar::{CleanUp, CleanUpError, clean_vertices, cross};
use crate::{Aabb, InvalidValue, Pose};

/// The owner named in the [`InvalidValue`]s of the convenience constructors.
const OWNER: &str = "ConvexPolygon";

/// The largest number of vertices a [`ConvexPolygon`] may have (after collinear points are
/// removed). The overlap routines keep their work arrays on the stack, sized from this.
pub const MAX_VERTICES: usize = 32;

/// The most points [`ConvexPolygon::new`] looks at: longer inputs are refused with
/// [`PolygonError::TooManyVertices`] before any work. Whether a list of points cleans up to
/// at most [`MAX_VERTICES`] vertices cannot be known without cleaning it, so the limit is a
/// generous multiple: 64 points per vertex kept (duplicates and collinear points of a
/// finely sampled outline).
pub const MAX_INPUT_VERTICES: usize = 64 * MAX_VERTICES;

/// What is wrong with the vertices given to [`ConvexPolygon::new`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PolygonError {
    /// Fewer than three vertices (counted after duplicate and collinear points are removed).
    #[error("a polygon needs at least 3 distinct, non-collinear vertices; got {count}")]
    TooFewVertices {
        /// The number of vertices left.
        count: usize,
    },
    /// More than [`MAX_VERTICES`] vertices after collinear points are removed, or more than
    /// [`MAX_INPUT_VERTICES`] points given (refused before any clean-up), or a regular
    /// polygon of more than [`MAX_VERTICES`] sides.
    #[error("a polygon may have at most {max} vertices; got {count}")]
    TooManyVertices {
        /// The number of vertices after cleaning (the number of points given, when that
        /// exceeds [`MAX_INPUT_VERTICES`]; the sides of a regular polygon).
        count: usize,
        /// The limit, [`MAX_VERTICES`].
        max: usize,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {index} is not finite: ({x}, {y})")]
    NonFiniteVertex {
        /// Index of the vertex in the input.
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
    /// The boundary turns the wrong way at a vertex, or winds more than once.
    #[error("the polygon is not convex at vertex {index}")]
    NotConvex {
        /// Index of the offending vertex in the input.
        index: usize,
    },
    /// A parameter of a convenience constructor is out of range.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
}

/// A strictly convex polygon, stored with its vertices counter-clockwise about its centroid.
///
/// Construction validates the input: at least three vertices, all finite, non-zero area,
/// strictly convex once duplicate and collinear points are removed (with tolerances relative
/// to the polygon's size, [`CleanUp::CONVEX`] of [`clean_vertices`]), at most
/// [`MAX_VERTICES`] vertices. Either winding is accepted and normalised to
/// counter-clockwise.
///
/// The mass properties follow from the shape: for density ρ and out-of-plane thickness t,
/// the mass is `M = ρ·t·A` and the moment of inertia about the centroid `Θ = ρ·t·J` with the
/// polar moment of area `J = ∫ r² dA` ([`polar_moment`](Self::polar_moment)).
///
/// ```
/// use dem_geom::{ConvexPolygon, glam::DVec2};
/// // A clockwise unit square away from the origin: accepted, recentred, made CCW.
/// let (square, centroid) = ConvexPolygon::new_placed(&[
///     DVec2::new(2.0, 2.0), DVec2::new(2.0, 3.0), DVec2::new(3.0, 3.0), DVec2::new(3.0, 2.0),
/// ]).unwrap();
/// assert_eq!(centroid, DVec2::new(2.5, 2.5));
/// assert!((square.area() - 1.0).abs() < 1e-15);
/// assert!((square.polar_moment() - 1.0 / 6.0).abs() < 1e-15); // (a⁴)/6 for a square
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PolygonData", into = "PolygonData")]
pub struct ConvexPolygon {
    vertices: Vec<DVec2>,
    area: f64,
    polar_moment: f64,
    bounding_radius: f64,
}

/// Serialised form: the vertex list, validated again on the way in.
#[derive(Serialize, Deserialize)]
struct PolygonData {
    vertices: Vec<DVec2>,
}

impl TryFrom<PolygonData> for ConvexPolygon {
    type Error = PolygonError;
    fn try_from(d: PolygonData) -> Result<Self, PolygonError> {
        Self::new(&d.vertices)
    }
}

impl From<ConvexPolygon> for PolygonData {
    fn from(p: ConvexPolygon) -> Self {
        Self {
            vertices: p.vertices,
        }
    }
}

/// A [`ConvexPolygon`] exactly as it is stored: its vertices about the centroid and its
/// mass properties, bit for bit. The serde form of a polygon is its vertex list, which
/// reading recentres (moving the vertices by the round-off of their centroid); a
/// checkpoint that must give the same bits back keeps these parts instead.
///
/// ```
/// use dem_geom::{ConvexPolygon, glam::DVec2};
/// let p = ConvexPolygon::new(&[DVec2::new(0.1, 0.0), DVec2::new(1.0, 0.3), DVec2::new(0.2, 0.9)]).unwrap();
/// let back = ConvexPolygon::from_parts(p.to_parts()).unwrap();
/// assert_eq!(back, p);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolygonParts {
    /// The vertices, counter-clockwise about the centroid.
    pub vertices: Vec<DVec2>,
    /// The area.
    pub area: f64,
    /// The polar moment of area about the centroid.
    pub polar_moment: f64,
    /// The largest distance of a vertex from the centroid.
    pub bounding_radius: f64,
}

impl ConvexPolygon {
    /// The polygon's exact parts (see [`PolygonParts`]).
    ///
    /// ```
    /// use dem_geom::ConvexPolygon;
    /// let sq = ConvexPolygon::rectangle(2.0, 1.0).unwrap();
    /// assert_eq!(sq.to_parts().area, 2.0);
    /// ```
    pub fn to_parts(&self) -> PolygonParts {
        PolygonParts {
            vertices: self.vertices.clone(),
            area: self.area,
            polar_moment: self.polar_moment,
            bounding_radius: self.bounding_radius,
        }
    }

    /// The polygon with exactly these parts, after the checks of [`new`](Self::new): the
    /// vertices must make a valid polygon that is already clean, counter-clockwise and
    /// about its centroid, and the mass properties must be its own (to 10⁻⁹, relative).
    ///
    /// ```
    /// use dem_geom::ConvexPolygon;
    /// let mut parts = ConvexPolygon::rectangle(2.0, 1.0).unwrap().to_parts();
    /// parts.area = 3.0;
    /// assert!(ConvexPolygon::from_parts(parts).is_err());
    /// ```
    pub fn from_parts(parts: PolygonParts) -> Result<Self, PolygonError> {
        const TOL: f64 = 1e-9;
        let checked = Self::new(&parts.vertices)?;
        let size = checked.bounding_radius;
        let mismatch = |name, value| {
            PolygonError::Invalid(InvalidValue::new(
                OWNER,
                name,
                value,
                "is not the polygon's own (the saved parts do not belong together)",
            ))
        };
        if checked.vertices.len() != parts.vertices.len()
            || checked
                .vertices
                .iter()
                .zip(&parts.vertices)
                .any(|(a, b)| (*a - *b).length() > TOL * size)
        {
            return Err(mismatch("vertices", parts.vertices.len() as f64));
        }
        let close = |a: f64, b: f64| (a - b).abs() <= TOL * b.abs();
        if !close(parts.area, checked.area) {
            return Err(mismatch("area", parts.area));
        }
        if !close(parts.polar_moment, checked.polar_moment) {
            return Err(mismatch("polar moment", parts.polar_moment));
        }
        if !close(parts.bounding_radius, checked.bounding_radius) {
            return Err(mismatch("bounding radius", parts.bounding_radius));
        }
        Ok(Self {
            vertices: parts.vertices,
            area: parts.area,
            polar_moment: parts.polar_moment,
            bounding_radius: parts.bounding_radius,
        })
    }
}

impl From<CleanUpError> for PolygonError {
    fn from(e: CleanUpError) -> Self {
        match e {
            CleanUpError::TooFewVertices { count } => Self::TooFewVertices { count },
            CleanUpError::NonFiniteVertex { index, x, y } => Self::NonFiniteVertex { index, x, y },
            CleanUpError::ZeroArea { area, size } => Self::ZeroArea { area, size },
            CleanUpError::FoldsBack { index } | CleanUpError::ReflexVertex { index } => {
                Self::NotConvex { index }
            }
        }
    }
}

impl ConvexPolygon {
    /// Validates `vertices` (any frame, either winding) and stores them counter-clockwise
    /// about their centroid. Use [`new_placed`](Self::new_placed) to also get the centroid.
    ///
    /// O(n log n) in the number of points given; more than [`MAX_INPUT_VERTICES`] points
    /// are refused at once ([`PolygonError::TooManyVertices`]).
    ///
    /// ```
    /// use dem_geom::{ConvexPolygon, PolygonError, glam::DVec2};
    /// let tri = ConvexPolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::Y]).unwrap();
    /// assert_eq!(tri.vertex_count(), 3);
    /// // A collinear midpoint is dropped; a reflex vertex is an error.
    /// let sq = ConvexPolygon::new(&[
    ///     DVec2::ZERO, DVec2::new(0.5, 0.0), DVec2::X, DVec2::ONE, DVec2::Y,
    /// ]).unwrap();
    /// assert_eq!(sq.vertex_count(), 4);
    /// let dart = ConvexPolygon::new(&[
    ///     DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(1.0, 0.5), DVec2::new(1.0, 2.0),
    /// ]);
    /// assert!(matches!(dart, Err(PolygonError::NotConvex { index: 2 })));
    /// // A dense sampling of a circle is refused without being looked at.
    /// let circle: Vec<DVec2> = (0..100_000)
    ///     .map(|k| DVec2::from_angle(k as f64 * 1e-4 * std::f64::consts::TAU))
    ///     .collect();
    /// assert!(matches!(ConvexPolygon::new(&circle),
    ///                  Err(PolygonError::TooManyVertices { count: 100_000, .. })));
    /// ```
    pub fn new(vertices: &[DVec2]) -> Result<Self, PolygonError> {
        Self::new_placed(vertices).map(|(p, _)| p)
    }

    /// Like [`new`](Self::new), also returning the centroid of the input: the polygon placed
    /// at `Pose::from_position(centroid)` covers exactly the input vertices.
    ///
    /// ```
    /// use dem_geom::{ConvexPolygon, Pose, glam::DVec2};
    /// let input = [DVec2::new(1.0, 1.0), DVec2::new(4.0, 1.0), DVec2::new(1.0, 4.0)];
    /// let (tri, c) = ConvexPolygon::new_placed(&input).unwrap();
    /// assert!((c - DVec2::new(2.0, 2.0)).length() < 1e-15);
    /// let back: Vec<_> = tri.world_vertices(&Pose::from_position(c)).collect();
    /// assert!(back.iter().zip(&input).all(|(a, b)| (*a - *b).length() < 1e-14));
    /// ```
    pub fn new_placed(vertices: &[DVec2]) -> Result<(Self, DVec2), PolygonError> {
        if vertices.len() > MAX_INPUT_VERTICES {
            return Err(PolygonError::TooManyVertices {
                count: vertices.len(),
                max: MAX_VERTICES,
            });
        }
        let kept = clean_vertices(vertices, &CleanUp::CONVEX)?;
        if kept.len() > MAX_VERTICES {
            return Err(PolygonError::TooManyVertices {
                count: kept.len(),
                max: MAX_VERTICES,
            });
        }
        // Relative to the first input vertex, as the clean-up worked.
        let origin = vertices[0];
        let local: Vec<DVec2> = kept.iter().map(|&k| vertices[k] - origin).collect();
        if winds_more_than_once(&local) {
            return Err(PolygonError::NotConvex { index: kept[0] });
        }
        let (polygon, centroid) = Self::about_centroid(&local);
        Ok((polygon, origin + centroid))
    }

    /// The polygon of the cleaned, counter-clockwise, strictly convex vertex list `local`,
    /// moved to its centroid; and that centroid (in the frame of `local`).
    fn about_centroid(local: &[DVec2]) -> (Self, DVec2) {
        let (area, centroid) = area_centroid(local);
        let centred: Vec<DVec2> = local.iter().map(|v| *v - centroid).collect();
        let polar_moment = polar_moment_about_origin(&centred);
        let bounding_radius = centred.iter().map(|v| v.length()).fold(0.0, f64::max);
        let polygon = Self {
            vertices: centred,
            area,
            polar_moment,
            bounding_radius,
        };
        (polygon, centroid)
    }

    /// The regular polygon with `sides` vertices on a circle of radius `circumradius`, the
    /// first vertex on the +x axis. More than [`MAX_VERTICES`] sides are refused at once.
    ///
    /// ```
    /// use dem_geom::{ConvexPolygon, MAX_VERTICES, PolygonError};
    /// let hex = ConvexPolygon::regular(6, 1.0).unwrap();
    /// assert!((hex.area() - 1.5 * 3f64.sqrt()).abs() < 1e-14);
    /// assert!(ConvexPolygon::regular(2, 1.0).is_err());
    /// assert_eq!(ConvexPolygon::regular(1_000_000, 1.0),
    ///            Err(PolygonError::TooManyVertices { count: 1_000_000, max: MAX_VERTICES }));
    /// ```
    pub fn regular(sides: usize, circumradius: f64) -> Result<Self, PolygonError> {
        InvalidValue::positive(OWNER, "circumradius", circumradius)?;
        if sides < 3 {
            return Err(PolygonError::TooFewVertices { count: sides });
        }
        if sides > MAX_VERTICES {
            return Err(PolygonError::TooManyVertices {
                count: sides,
                max: MAX_VERTICES,
            });
        }
        let v: Vec<DVec2> = (0..sides)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / sides as f64;
                DVec2::new(a.cos(), a.sin()) * circumradius
            })
            .collect();
        Self::new(&v)
    }

    /// The axis-aligned rectangle `width × height` centred at the origin.
    ///
    /// ```
    /// use dem_geom::ConvexPolygon;
    /// let r = ConvexPolygon::rectangle(2.0, 1.0).unwrap();
    /// assert_eq!(r.area(), 2.0);
    /// assert!(ConvexPolygon::rectangle(-1.0, 1.0).is_err());
    /// ```
    pub fn rectangle(width: f64, height: f64) -> Result<Self, PolygonError> {
        InvalidValue::positive(OWNER, "width", width)?;
        InvalidValue::positive(OWNER, "height", height)?;
        let (hw, hh) = (0.5 * width, 0.5 * height);
        Self::new(&[
            DVec2::new(-hw, -hh),
            DVec2::new(hw, -hh),
            DVec2::new(hw, hh),
            DVec2::new(-hw, hh),
        ])
    }

    /// The same shape scaled by `factor` about its centroid.
    ///
    /// ```
    /// use dem_geom::ConvexPolygon;
    /// let r = ConvexPolygon::rectangle(2.0, 1.0).unwrap().scaled(0.5).unwrap();
    /// assert!((r.area() - 0.5).abs() < 1e-15);
    /// ```
    pub fn scaled(&self, factor: f64) -> Result<Self, PolygonError> {
        InvalidValue::positive(OWNER, "factor", factor)?;
        let v: Vec<DVec2> = self.vertices.iter().map(|v| *v * factor).collect();
        Self::new(&v)
    }

    /// The vertices, counter-clockwise, relative to the centroid.
    ///
    /// ```
    /// # use dem_geom::ConvexPolygon;
    /// let r = ConvexPolygon::rectangle(2.0, 2.0).unwrap();
    /// let sum: dem_geom::glam::DVec2 = r.vertices().iter().sum();
    /// assert!(sum.length() < 1e-15);
    /// ```
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// The number of vertices.
    ///
    /// ```
    /// # use dem_geom::ConvexPolygon;
    /// assert_eq!(ConvexPolygon::regular(5, 1.0).unwrap().vertex_count(), 5);
    /// ```
    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }

    /// The area A.
    ///
    /// ```
    /// # use dem_geom::ConvexPolygon;
    /// assert_eq!(ConvexPolygon::rectangle(3.0, 2.0).unwrap().area(), 6.0);
    /// ```
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The polar moment of area about the centroid, `J = ∫ r² dA`; the moment of inertia of
    /// a particle of density ρ and thickness t is `Θ = ρ·t·J`.
    ///
    /// ```
    /// # use dem_geom::ConvexPolygon;
    /// // Rectangle: J = A (w² + h²) / 12.
    /// let r = ConvexPolygon::rectangle(3.0, 2.0).unwrap();
    /// assert!((r.polar_moment() - 6.0 * 13.0 / 12.0).abs() < 1e-14);
    /// ```
    pub fn polar_moment(&self) -> f64 {
        self.polar_moment
    }

    /// The diameter of the circle of equal area, `d = 2·√(A/π)` (the d_c,i of eq. 6).
    ///
    /// ```
    /// # use dem_geom::ConvexPolygon;
    /// let r = ConvexPolygon::rectangle(1.0, std::f64::consts::PI / 4.0).unwrap();
    /// assert!((r.equal_area_diameter() - 1.0).abs() < 1e-15);
    /// ```
    pub fn equal_area_diameter(&self) -> f64 {
        2.0 * (self.area / std::f64::consts::PI).sqrt()
    }

    /// The radius of the smallest circle about the centroid that holds the polygon (the
    /// largest vertex distance); it does not change when the polygon rotates.
    ///
    /// ```
    /// # use dem_geom::ConvexPolygon;
    /// assert!((ConvexPolygon::regular(6, 2.0).unwrap().bounding_radius() - 2.0).abs() < 1e-15);
    /// ```
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// Mass `ρ·t·A` and moment of inertia `ρ·t·J` for density `density` and out-of-plane
    /// thickness `thickness`.
    ///
    /// ```
    /// # use dem_geom::ConvexPolygon;
    /// let (m, theta) = ConvexPolygon::rectangle(2.0, 1.0).unwrap().mass_properties(1000.0, 0.1);
    /// assert!((m - 200.0).abs() < 1e-12);
    /// assert!((theta - 200.0 * 5.0 / 12.0).abs() < 1e-12);
    /// ```
    pub fn mass_properties(&self, density: f64, thickness: f64) -> (f64, f64) {
        let k = density * thickness;
        (k * self.area, k * self.polar_moment)
    }

    /// The vertices placed at `pose`, counter-clockwise.
    ///
    /// ```
    /// # use dem_geom::{ConvexPolygon, Pose, glam::DVec2};
    /// let r = ConvexPolygon::rectangle(2.0, 2.0).unwrap();
    /// let w: Vec<_> = r.world_vertices(&Pose::from_position(DVec2::ONE)).collect();
    /// assert_eq!(w[0], DVec2::ZERO);
    /// ```
    pub fn world_vertices(&self, pose: &Pose) -> impl Iterator<Item = DVec2> + '_ {
        let r = pose.rotation();
        let x = pose.position;
        self.vertices.iter().map(move |v| x + r.rotate(*v))
    }

    /// Writes the vertices rotated by `rotation` = (cos φ, sin φ) (no translation) into
    /// `out[..vertex_count()]`: the per-step cache the overlap routines work on. Returns the
    /// number written; writes nothing and returns 0 if `out` is too short.
    ///
    /// ```
    /// # use dem_geom::{ConvexPolygon, glam::DVec2};
    /// let r = ConvexPolygon::rectangle(2.0, 2.0).unwrap();
    /// let mut buf = [DVec2::ZERO; 4];
    /// assert_eq!(r.rotate_into(DVec2::new(0.0, 1.0), &mut buf), 4);
    /// assert!((buf[0] - DVec2::new(1.0, -1.0)).length() < 1e-15);
    /// ```
    pub fn rotate_into(&self, rotation: DVec2, out: &mut [DVec2]) -> usize {
        let n = self.vertices.len();
        if out.len() < n {
            return 0;
        }
        for (o, v) in out.iter_mut().zip(&self.vertices) {
            *o = rotation.rotate(*v);
        }
        n
    }

    /// The axis-aligned bounding box at `pose`.
    ///
    /// ```
    /// # use dem_geom::{ConvexPolygon, Pose, glam::DVec2};
    /// let r = ConvexPolygon::rectangle(2.0, 2.0).unwrap();
    /// let b = r.aabb(&Pose::new(DVec2::ZERO, std::f64::consts::FRAC_PI_4));
    /// assert!((b.max.x - 2f64.sqrt()).abs() < 1e-15);
    /// ```
    pub fn aabb(&self, pose: &Pose) -> Aabb {
        Aabb::from_points(self.world_vertices(pose)).expect("a polygon has vertices")
    }

    /// Whether the world point `p` lies in the closed polygon placed at `pose`.
    ///
    /// ```
    /// # use dem_geom::{ConvexPolygon, Pose, glam::DVec2};
    /// let r = ConvexPolygon::rectangle(2.0, 2.0).unwrap();
    /// assert!(r.contains(&Pose::default(), DVec2::new(0.9, -0.9)));
    /// assert!(!r.contains(&Pose::default(), DVec2::new(1.1, 0.0)));
    /// ```
    pub fn contains(&self, pose: &Pose, p: DVec2) -> bool {
        let q = pose.inverse_transform_point(p);
        let n = self.vertices.len();
        (0..n).all(|k| {
            let a = self.vertices[k];
            let b = self.vertices[(k + 1) % n];
            cross(b - a, q - a) >= 0.0
        })
    }
}

/// Whether the counter-clockwise, strictly convex-turning vertex list `v` winds more than
/// once: a simple polygon turns by exactly one full turn, a star polygon by two or more.
fn winds_more_than_once(v: &[DVec2]) -> bool {
    let n = v.len();
    let turning: f64 = (0..n)
        .map(|k| {
            let e1 = v[k] - v[(k + n - 1) % n];
            let e2 = v[(k + 1) % n] - v[k];
            cross(e1, e2).atan2(e1.dot(e2))
        })
        .sum();
    turning > std::f64::consts::TAU * 1.5
}

/// Area and centroid of a counter-clockwise polygon (shoelace about the first vertex).
pub(crate) fn area_centroid(v: &[DVec2]) -> (f64, DVec2) {
    let o = v[0];
    let mut a2 = 0.0;
    let mut c = DVec2::ZERO;
    for k in 1..v.len() - 1 {
        let p = v[k] - o;
        let q = v[k + 1] - o;
        let w = cross(p, q);
        a2 += w;
        c += (p + q) * w;
    }
    (0.5 * a2, o + c / (3.0 * a2))
}

/// `∫ r² dA` about the origin of a counter-clockwise polygon.
fn polar_moment_about_origin(v: &[DVec2]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|k| {
            let p = v[k];
            let q = v[(k + 1) % n];
            cross(p, q) * (p.dot(p) + p.dot(q) + q.dot(q))
        })
        .sum::<f64>()
        / 12.0
}
