//! What can go wrong: [`HomogError`] for bad input (the whole pass fails), [`RveIssue`]
//! for one RVE whose values cannot be formed (the pass goes on, that record says why).

use dem_geom::{InvalidValue, SimplePolygonError};
use serde::{Deserialize, Serialize};

use crate::FitOrder;

/// Bad input to the homogenization: the call fails and nothing is computed.
///
/// Every variant names the offending parameter (or list entry) and its value.
///
/// ```
/// use dem_homog::{HomogError, RveOptions};
/// let err = RveOptions::new(0.5).unwrap_err();
/// assert!(matches!(err, HomogError::Invalid(e) if e.name == "size" && e.value == 0.5));
/// assert!(err.to_string().contains("0.5"));
/// ```
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HomogError {
    /// A number is out of range: the RVE size N (`RveOptions`: `size`, the diameter in mean
    /// particle diameters, a finite number ≥ 1) or the snapshot's out-of-plane thickness
    /// (`Snapshot`: `thickness`, finite and > 0).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The snapshot has no particles.
    #[error("the snapshot has no particles")]
    EmptySnapshot,
    /// The snapshot's particle count differs from the one the RVE set was built for.
    #[error(
        "the snapshot has {found} particles, but the RVE set was built from a snapshot of {expected}"
    )]
    ParticleCountMismatch {
        /// Particles of the snapshot the RVE set was built from.
        expected: usize,
        /// Particles of the snapshot given now.
        found: usize,
    },
    /// Two lists that describe the same particles have different lengths.
    #[error("{parameter} has {found} entries, but there are {expected} particles")]
    LengthMismatch {
        /// The list whose length is wrong.
        parameter: &'static str,
        /// The number of particles.
        expected: usize,
        /// Its length.
        found: usize,
    },
    /// An interaction refers to a particle that does not exist.
    #[error(
        "{list}[{entry}] refers to particle {particle}, but the snapshot has {count} particles"
    )]
    IndexOutOfRange {
        /// The list: `"contacts"`, `"bonds"` or `"external"`.
        list: &'static str,
        /// Position of the entry in that list.
        entry: usize,
        /// The particle index given.
        particle: u32,
        /// The number of particles.
        count: usize,
    },
    /// A contact or bond joins a particle to itself.
    #[error("{list}[{entry}] joins particle {particle} to itself")]
    SelfInteraction {
        /// The list: `"contacts"` or `"bonds"`.
        list: &'static str,
        /// Position of the entry in that list.
        entry: usize,
        /// The particle index.
        particle: u32,
    },
    /// A particle's equal-area diameter is not finite and positive.
    #[error("particles[{particle}].diameter must be finite and > 0; got {value}")]
    InvalidDiameter {
        /// Index of the particle.
        particle: usize,
        /// The value given.
        value: f64,
    },
    /// A number of the snapshot is NaN or infinite.
    #[error("{list}[{entry}].{field} is not finite")]
    NonFinite {
        /// The list: `"particles"`, `"contacts"`, `"bonds"` or `"external"`.
        list: &'static str,
        /// Position of the entry in that list.
        entry: usize,
        /// The field that is not finite.
        field: &'static str,
    },
    /// The specimen outline has fewer than three vertices.
    #[error("a specimen outline needs at least 3 vertices; got {count}")]
    OutlineTooFewVertices {
        /// The number of vertices given.
        count: usize,
    },
    /// A vertex of the specimen outline is NaN or infinite.
    #[error("specimen outline vertex {index} is not finite: ({x}, {y})")]
    OutlineNonFinite {
        /// Position of the vertex.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// The specimen outline encloses no area.
    #[error("the specimen outline encloses no area (signed area {area})")]
    OutlineDegenerate {
        /// The signed area of the outline polygon.
        area: f64,
    },
    /// The specimen outline is not a simple polygon for another reason: its boundary folds
    /// back, touches or crosses itself (the inner error names the vertices).
    #[error("invalid specimen outline: {0}")]
    Outline(#[source] SimplePolygonError),
}

/// Why the values of one RVE could not be formed. The evaluation of the other RVEs goes on;
/// the record of this one carries the issue instead of values.
///
/// ```
/// use dem_homog::{FitOrder, RveIssue};
/// let issue = RveIssue::TooFewMembers { order: FitOrder::Cubic, needed: 10, found: 7 };
/// assert_eq!(issue.code(), "too_few_members");
/// assert!(issue.to_string().contains("10"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[non_exhaustive]
pub enum RveIssue {
    /// The base particle itself interacts with particles outside its RVE: the RVE is too
    /// small (N close to 1) to have a boundary around its centre.
    #[error("the base particle interacts with particles outside its RVE: the RVE is too small")]
    BaseOnBoundary,
    /// Fewer than three boundary particles: no closed polygon.
    #[error("{count} boundary particles: a closed polygon needs at least 3")]
    TooFewBoundaryParticles {
        /// The number of boundary particles (or hull vertices).
        count: usize,
    },
    /// Two boundary particles consecutive in angle about the base particle are π or more
    /// apart: the polygon does not enclose the base particle.
    #[error("the boundary polygon does not enclose the base particle (angular gap {gap} rad)")]
    NotEnclosing {
        /// The largest angular gap, radians.
        gap: f64,
    },
    /// The boundary polygon has no area in the reference or the current configuration
    /// (degenerate, or inverted by the deformation).
    #[error("degenerate boundary polygon: reference area {reference_area}, current area {area}")]
    DegeneratePolygon {
        /// Area of the polygon through the reference centres.
        reference_area: f64,
        /// Area of the polygon through the current centres.
        area: f64,
    },
    /// Too few particles for the requested Taylor fit (eq. 26).
    #[error("a {order:?} fit needs {needed} particles in the RVE (base included); got {found}")]
    TooFewMembers {
        /// The requested order.
        order: FitOrder,
        /// Particles needed, the base particle included.
        needed: usize,
        /// Particles in the RVE.
        found: usize,
    },
    /// The particles' reference offsets do not determine the requested fit (all on a line,
    /// or on a curve of the fit's degree through the base particle).
    #[error("the RVE's particles do not determine a {order:?} fit (rank deficient)")]
    RankDeficient {
        /// The requested order.
        order: FitOrder,
    },
}

impl RveIssue {
    /// A short machine-readable code, used in the `status` columns of the CSV output.
    ///
    /// ```
    /// use dem_homog::RveIssue;
    /// assert_eq!(RveIssue::BaseOnBoundary.code(), "base_on_boundary");
    /// ```
    pub fn code(&self) -> &'static str {
        match self {
            Self::BaseOnBoundary => "base_on_boundary",
            Self::TooFewBoundaryParticles { .. } => "too_few_boundary_particles",
            Self::NotEnclosing { .. } => "not_enclosing",
            Self::DegeneratePolygon { .. } => "degenerate_polygon",
            Self::TooFewMembers { .. } => "too_few_members",
            Self::RankDeficient { .. } => "rank_deficient",
        }
    }
}
