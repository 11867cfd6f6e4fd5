//! Porous packings, the geometric half (Section 6.1.1, Fig. 18, stage 2).

use dem_geom::ConvexPolygon;
use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::MeshError;
use crate::geom::sin_cos;
use dem_geom::planar::convex_contains;

/// Angles drawn per particle before a contained particle is left unrotated.
const MAX_ANGLE_DRAWS: usize = 32;
use crate::specimen::{Cell, Specimen};
use dem_geom::InvalidValue;

/// The owner named in this module's [`InvalidValue`]s.
const OWNER: &str = "Porosity";

/// The random shrinking and rotation that turns a dense lattice into the loose particles
/// of a porous packing.
///
/// Each particle, in index order, draws two uniform numbers from a ChaCha8 stream seeded
/// with [`seed`](Self::seed): its linear **scale factor** `k` uniform in
/// [`min_scale`, `max_scale`] (its area becomes `k²·A`) and its rotation angle uniform in
/// [−`max_rotation`, `max_rotation`]; it is scaled and rotated about its centroid, which
/// stays where it was.
///
/// With [`contained`](Self::contained) (the default of [`Porosity::new`] and
/// [`Porosity::paper`]) every shrunk, rotated particle stays inside its own dense cell, so
/// no two particles overlap when the deposition starts: an angle that would push the
/// particle out is drawn again, up to 32 times, the last resort being no rotation (which
/// always fits, the cell being convex and holding its centroid). Without it, rotations of
/// elongated cells overlap their neighbours (about 7 % of the neighbour pairs of a dense
/// lattice for `k ∈ [0.4, 0.7]` and any orientation).
///
/// The factor is the **kept** fraction of the linear size. The paper's "randomly scaled
/// down by a given value" with "random scaling by 30–60 %" (Fig. 18) is read as the linear
/// size being reduced by 30 % to 60 %, i.e. `k ∈ [0.4, 0.7]` ([`Porosity::paper`]); the
/// other reading (scaled *to* 30–60 %) is `Porosity::new(0.3, 0.6, …)`. Either way the
/// shrunk particles only have to leave room to rearrange: the porosity of the specimen is
/// set by the gravity deposition and the cut of the top that follow (stages 3 and 4, which
/// need the simulation and live beside this crate).
///
/// ```
/// use dem_mesh::{Outline, Porosity, RandomLattice, porous, glam::DVec2};
/// let o = Outline::rectangle(DVec2::ZERO, DVec2::new(0.1, 0.1)).unwrap();
/// let dense = RandomLattice::new(0.01, 1.0, 4).unwrap().build(&o).unwrap();
/// let loose = porous(&dense, &Porosity::paper(11)).unwrap();
/// for (i, (a, b)) in dense.cells().iter().zip(loose.specimen.cells()).enumerate() {
///     let k = loose.scales[i];
///     assert!((0.4..=0.7).contains(&k));
///     assert!((b.polygon.area() - k * k * a.polygon.area()).abs() < 1e-12 * a.polygon.area());
///     assert_eq!(a.centroid, b.centroid);
/// }
/// assert!(loose.specimen.adjacency().is_empty()); // nothing touches any more
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Porosity {
    /// The smallest linear scale factor, in (0, 1].
    pub min_scale: f64,
    /// The largest linear scale factor, in [`min_scale`](Self::min_scale), 1].
    pub max_scale: f64,
    /// The largest rotation in radians (either sense), finite and not negative.
    pub max_rotation: f64,
    /// The seed of the ChaCha8 stream.
    pub seed: u64,
    /// Keep every particle inside its dense cell (no overlaps), see above.
    #[serde(default = "contained_default")]
    pub contained: bool,
}

fn contained_default() -> bool {
    true
}

/// The result of [`porous`]: the shrunk, rotated particles and what was drawn for each.
///
/// ```
/// use dem_mesh::{Porosity, hexagon_packing, porous};
/// let p = porous(&hexagon_packing(2, 2, 0.01, 0.0).unwrap(), &Porosity::paper(1)).unwrap();
/// assert_eq!(p.scales.len(), 4);
/// assert_eq!(p.angles.len(), 4);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PorousPacking {
    /// The particles at their original centroids (same order and seeds as the dense
    /// specimen, same groups; shared edges recomputed, so usually none).
    pub specimen: Specimen,
    /// The linear scale factor of each particle.
    pub scales: Vec<f64>,
    /// The rotation of each particle in radians (counter-clockwise), already applied to its
    /// polygon (the pose angle stays 0).
    pub angles: Vec<f64>,
    /// Particles left unrotated because no drawn angle kept them in their cell.
    pub unrotated: usize,
}

impl Porosity {
    /// A validated set of parameters, [`contained`](Self::contained).
    ///
    /// ```
    /// use dem_mesh::Porosity;
    /// assert!(Porosity::new(0.3, 0.6, 0.5, 1).is_ok());
    /// assert!(Porosity::new(0.6, 0.3, 0.5, 1).is_err());
    /// assert!(Porosity::new(0.0, 0.3, 0.5, 1).is_err());
    /// ```
    pub fn new(
        min_scale: f64,
        max_scale: f64,
        max_rotation: f64,
        seed: u64,
    ) -> Result<Self, MeshError> {
        let p = Self {
            min_scale,
            max_scale,
            max_rotation,
            seed,
            contained: true,
        };
        p.validate()?;
        Ok(p)
    }

    /// The paper's reading (Fig. 18): linear size reduced by 30–60 % (`k ∈ [0.4, 0.7]`),
    /// any orientation (`max_rotation = π`), contained.
    ///
    /// ```
    /// use dem_mesh::Porosity;
    /// let p = Porosity::paper(7);
    /// assert_eq!((p.min_scale, p.max_scale), (0.4, 0.7));
    /// ```
    pub fn paper(seed: u64) -> Self {
        Self {
            min_scale: 0.4,
            max_scale: 0.7,
            max_rotation: std::f64::consts::PI,
            seed,
            contained: true,
        }
    }

    /// Checks the parameters (also done by [`porous`]).
    ///
    /// ```
    /// use dem_mesh::Porosity;
    /// let p = Porosity { max_rotation: f64::NAN, ..Porosity::paper(1) };
    /// assert!(p.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), MeshError> {
        let (min, max) = (self.min_scale, self.max_scale);
        InvalidValue::require(
            OWNER,
            "min_scale",
            min,
            min > 0.0 && min <= 1.0,
            "must lie in (0, 1]",
        )?;
        InvalidValue::require(
            OWNER,
            "max_scale",
            max,
            max >= min && max <= 1.0,
            "must lie in [min_scale, 1]",
        )?;
        InvalidValue::non_negative(OWNER, "max_rotation", self.max_rotation)?;
        Ok(())
    }
}

/// Shrinks every particle of `dense` about its centroid by a random factor and rotates it
/// by a random angle, as described by [`Porosity`]. Deterministic: the same inputs give the
/// same bits on every machine (the rotation uses no platform `libm`).
///
/// ```
/// use dem_mesh::{Porosity, hexagon_packing, porous};
/// let dense = hexagon_packing(2, 3, 0.01, 0.0).unwrap();
/// let a = porous(&dense, &Porosity::paper(5)).unwrap();
/// let b = porous(&dense, &Porosity::paper(5)).unwrap();
/// assert_eq!(a, b);
/// ```
pub fn porous(dense: &Specimen, porosity: &Porosity) -> Result<PorousPacking, MeshError> {
    porosity.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(porosity.seed);
    let n = dense.len();
    let mut cells = Vec::with_capacity(n);
    let mut scales = Vec::with_capacity(n);
    let mut angles = Vec::with_capacity(n);
    let mut unrotated = 0;
    for (index, c) in dense.cells().iter().enumerate() {
        let u: f64 = rng.random();
        let k = porosity.min_scale + (porosity.max_scale - porosity.min_scale) * u;
        let cell = c.polygon.vertices();
        let place = |angle: f64| -> Vec<DVec2> {
            let (sn, cs) = sin_cos(angle);
            let rot = DVec2::new(cs, sn);
            cell.iter().map(|p| rot.rotate(*p * k)).collect()
        };
        let mut angle = 0.0;
        let mut verts = Vec::new();
        for attempt in 0..MAX_ANGLE_DRAWS {
            let v: f64 = rng.random();
            let a = porosity.max_rotation * (2.0 * v - 1.0);
            let candidate = place(a);
            if !porosity.contained || candidate.iter().all(|p| convex_contains(cell, *p, 0.0)) {
                angle = a;
                verts = candidate;
                break;
            }
            if attempt + 1 == MAX_ANGLE_DRAWS {
                unrotated += 1;
            }
        }
        if verts.is_empty() {
            verts = place(0.0);
        }
        let polygon =
            ConvexPolygon::new(&verts).map_err(|source| MeshError::Polygon { index, source })?;
        cells.push(Cell {
            polygon,
            centroid: c.centroid,
            seed: c.seed,
            split: c.split,
        });
        scales.push(k);
        angles.push(angle);
    }
    Ok(PorousPacking {
        specimen: dense.with_cells(cells, 0.0),
        scales,
        angles,
        unrotated,
    })
}
