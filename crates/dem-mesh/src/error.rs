//! The error type of the crate.

use dem_geom::{InvalidValue, PolygonError};

/// What went wrong while building a specimen.
///
/// Every variant names the offending parameter and its value, so that a configuration file
/// can be fixed from the message alone.
///
/// ```
/// use dem_mesh::{MeshError, RandomLattice};
/// let err = RandomLattice::new(-1.0, 0.5, 7).unwrap_err();
/// assert!(matches!(err, MeshError::Invalid(e) if e.name == "spacing"));
/// assert!(err.to_string().contains("spacing"));
/// ```
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A real-valued parameter is out of range (or not finite); the owner is the
    /// generator it belongs to.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A count is out of range.
    #[error("invalid count `{name}` = {value}: {reason}")]
    InvalidCount {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: usize,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// A point parameter is out of range (or not finite).
    #[error("invalid point `{name}` = ({x}, {y}): {reason}")]
    InvalidPoint {
        /// The parameter's name.
        name: &'static str,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// The vertex list of a polygonal outline is unusable.
    #[error("invalid outline `vertices`: {reason} (at vertex {index})")]
    InvalidOutline {
        /// The index (in the input) of the vertex where the problem was found.
        index: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// The grid of a random lattice would have too many cells (a spacing far too small for
    /// the outline).
    #[error("a grid of {count} cells exceeds the limit of {max} (`spacing` too small?)")]
    TooManyCells {
        /// The number of grid cells asked for.
        count: u64,
        /// The limit, [`MAX_GRID_CELLS`](crate::MAX_GRID_CELLS).
        max: u64,
    },
    /// No particle could be placed in the outline.
    #[error("no particle lies inside the outline")]
    NoCells,
    /// A particle's vertices do not form a valid [`ConvexPolygon`](dem_geom::ConvexPolygon).
    #[error("particle {index}: {source}")]
    Polygon {
        /// The index of the particle (in the order it was built).
        index: usize,
        /// Why the polygon was rejected.
        #[source]
        source: PolygonError,
    },
    /// The Voronoi construction failed or returned an unusable diagram.
    #[error("the Voronoi construction failed: {reason}")]
    Voronoi {
        /// What happened.
        reason: &'static str,
    },
    /// The clipped cells do not tile the outline (an internal consistency check).
    #[error("the cells cover an area of {covered:e}, the outline {expected:e}")]
    Tessellation {
        /// The summed area of the cells.
        covered: f64,
        /// The outline's area.
        expected: f64,
    },
    /// A group refers to a particle that does not exist.
    #[error("group `{group}`: particle {index} does not exist (the specimen has {count})")]
    UnknownParticle {
        /// The group's name.
        group: String,
        /// The offending particle index.
        index: u32,
        /// The number of particles in the specimen.
        count: usize,
    },
    /// A group name is empty.
    #[error("a group name must not be empty")]
    EmptyGroupName,
    /// Deserialised specimen data are inconsistent.
    #[error("inconsistent specimen data: {reason} (entry {index})")]
    InconsistentSpecimen {
        /// The offending entry.
        index: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// The specimen has no group of this name.
    #[error("the specimen has no group `{name}` (it has: {known})")]
    NoSuchGroup {
        /// The name asked for.
        name: String,
        /// The groups it has, comma-separated.
        known: String,
    },
}

/// Checks that both coordinates of `p` are finite.
pub(crate) fn finite_point(name: &'static str, p: glam::DVec2) -> Result<glam::DVec2, MeshError> {
    if p.is_finite() {
        Ok(p)
    } else {
        Err(MeshError::InvalidPoint {
            name,
            x: p.x,
            y: p.y,
            reason: "must be finite",
        })
    }
}
