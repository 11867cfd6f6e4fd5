//! The one error type of building and running a simulation.

use dem_cohesion::CohesionError;
use dem_contact::{NeighbourError, PlateInputError};
use dem_geom::{InvalidValue, PolygonError, WallError};
use dem_homog::HomogError;
use dem_mesh::MeshError;

use crate::{GuardTrip, StepEstimate};

/// Everything that can go wrong when a scene is made, built, stepped or observed. Each
/// variant names the offending parameter, particle or bond and its value.
///
/// The errors of the layers below (geometry, laws, cohesion, specimens, homogenization)
/// convert into it with `?`, so a program that builds a specimen, bonds it, runs it and
/// homogenizes it returns `Result<_, DemError>` throughout; so does an observer that writes
/// files ([`DemError::Io`]).
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
/// let err = Simulation::builder(law).particle(p).dt(-1.0).build().unwrap_err();
/// assert!(matches!(err, DemError::Invalid(e) if e.name == "dt"));
///
/// // The errors of the other crates convert with `?`.
/// fn hexagon() -> Result<ConvexPolygon, DemError> {
///     Ok(ConvexPolygon::regular(6, -1.0)?)
/// }
/// assert!(matches!(hexagon(), Err(DemError::Polygon(_))));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemError {
    /// A parameter of the scene, a law or a model is out of range.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A property of one particle is out of range.
    #[error("particle {index}: `{}` = {} is invalid: {}", .source.name, .source.value, .source.reason)]
    InvalidParticle {
        /// The particle's index.
        index: usize,
        /// The property, its value and what it must satisfy.
        source: InvalidValue,
    },
    /// A bond refers to a particle that does not exist, joins a particle to itself or is
    /// given twice.
    #[error("bond {index} joins particles {i} and {j}: {reason}")]
    InvalidBond {
        /// The bond's index.
        index: usize,
        /// First particle.
        i: u32,
        /// Second particle.
        j: u32,
        /// What is wrong.
        reason: &'static str,
    },
    /// The cohesion model refused the bond [`glue_bonds`](crate::glue_bonds) made for a
    /// pair from its current configuration.
    #[error("gluing particles {i} and {j}: {source}")]
    Glue {
        /// First particle.
        i: u32,
        /// Second particle.
        j: u32,
        /// Why the model refused it.
        source: CohesionError,
    },
    /// A wall of the scene is unusable (built field by field with a normal that is not a
    /// unit vector, say).
    #[error("wall {index}: {source}")]
    InvalidWall {
        /// The wall's index, in the order the walls were added.
        index: usize,
        /// What is wrong with it.
        source: WallError,
    },
    /// An external load names a particle that does not exist or has a non-finite force or
    /// torque.
    #[error("load {index}: `{}` = {} is invalid: {}", .source.name, .source.value, .source.reason)]
    InvalidLoad {
        /// The load's index, in the order the loads were added.
        index: usize,
        /// The value and what it must satisfy.
        source: InvalidValue,
    },
    /// Something the scene needs was not given.
    #[error("the scene has no {what}: {hint}")]
    Missing {
        /// What is missing.
        what: &'static str,
        /// How to give it.
        hint: &'static str,
    },
    /// The neighbour search rejected its input (e.g. non-finite centres).
    #[error(transparent)]
    Neighbour(#[from] NeighbourError),
    /// The input of the background plate's friction was refused.
    #[error(transparent)]
    PlateInput(#[from] PlateInputError),
    /// A bond could not be made, or a cohesion parameter is out of range.
    #[error(transparent)]
    Cohesion(#[from] CohesionError),
    /// A particle shape was refused.
    #[error(transparent)]
    Polygon(#[from] PolygonError),
    /// A wall was refused.
    #[error(transparent)]
    Wall(#[from] WallError),
    /// A specimen could not be built.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The homogenization refused its input.
    #[error(transparent)]
    Homog(#[from] HomogError),
    /// The time step is beyond the largest stable step of the scene's stiffest mode
    /// ([`Simulation::stable_dt`](crate::Simulation::stable_dt)).
    #[error(
        "Δt = {dt:e} s exceeds the largest stable step {estimate}; reduce Δt, or build with \
         SimulationBuilder::unchecked_dt to go past the check"
    )]
    TimeStepTooLarge {
        /// The time step asked for (s in SI).
        dt: f64,
        /// The estimate it exceeds, with the mode that sets it.
        estimate: StepEstimate,
    },
    /// The state became non-finite: the time step is too large for the stiffness, or the
    /// setup lets particles fly apart.
    #[error(
        "the simulation became unstable at step {step} (t = {time}): particle {particle} has a \
         non-finite {quantity}; reduce the time step"
    )]
    Unstable {
        /// The step at which it was detected.
        step: u64,
        /// The simulated time.
        time: f64,
        /// The first particle found with a non-finite value.
        particle: usize,
        /// Which value.
        quantity: &'static str,
    },
    /// The [run guard](crate::guard) found the state non-physical: energy without a
    /// source, a deep overlap, a step too long for a particle's size, a particle outside
    /// the domain.
    #[error(transparent)]
    Guard(Box<GuardTrip>),
    /// Reading or writing a file failed (an observer writing output, an example's
    /// pictures).
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// An observer failed with an error of its own.
    #[error("observer failed: {0}")]
    Observer(Box<dyn std::error::Error + Send + Sync>),
}

impl DemError {
    /// Wraps an observer's own error, for an observer whose failure is not a `DemError`.
    ///
    /// ```
    /// use dem_core::DemError;
    /// let e = DemError::observer("disk full");
    /// assert_eq!(e.to_string(), "observer failed: disk full");
    /// ```
    pub fn observer(error: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        Self::Observer(error.into())
    }
}
