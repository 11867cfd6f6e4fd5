//! The error of the output formats (VTK and CSV).

use std::path::PathBuf;

use dem_core::DemError;

/// What can go wrong when a VTK file, a `.pvd` series or a CSV time series is written or
/// read back.
///
/// ```
/// use dem_io::OutputError;
/// let e = dem_io::vtk::read_pvd("no/such/series.pvd").unwrap_err();
/// assert!(matches!(e, OutputError::Io { .. }));
/// assert!(e.to_string().starts_with("no/such/series.pvd: "));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// A CSV file could not be read or written.
    #[error("{}: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The error.
        source: csv::Error,
    },
    /// The reference of the displacements has another number of particles than the
    /// simulation.
    #[error("the reference holds {reference} particles, the simulation {simulation}")]
    Mismatch {
        /// Particles in the reference.
        reference: usize,
        /// Particles in the simulation.
        simulation: usize,
    },
    /// A group lists a particle the reference does not have.
    #[error("group `{group}` lists particle {index}, but there are {count} particles")]
    GroupIndex {
        /// The group.
        group: String,
        /// The particle it lists.
        index: u32,
        /// The number of particles.
        count: usize,
    },
    /// An existing file to be continued (a `.pvd` series, a CSV time series) is not one
    /// this crate wrote, or was written for another scene.
    #[error("{}: cannot be continued: {reason}", path.display())]
    Continue {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
}

impl OutputError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}

/// An observer that fails to write fails the run with a [`DemError::Observer`] that keeps
/// this error (and its message, which names the file).
///
/// ```
/// use dem_core::DemError;
/// let e: DemError = dem_io::vtk::read_pvd("no/such/series.pvd").unwrap_err().into();
/// assert!(e.to_string().contains("no/such/series.pvd"));
/// ```
impl From<OutputError> for DemError {
    fn from(e: OutputError) -> Self {
        DemError::observer(e)
    }
}
