//! The error of the plots.

use std::path::PathBuf;

use dem_core::DemError;

/// What can go wrong when a plot is drawn or written.
///
/// Nothing here panics on empty data or NaN: points that cannot be drawn are skipped
/// (each function says which), and a plot left with nothing to draw is refused with
/// [`PlotError::NoData`].
///
/// ```
/// use dem_plot::{LineChart, PlotError, Series};
/// let chart = LineChart::new("empty", "u (m)", "F (N)").series(Series::new("F", vec![]));
/// let e = dem_plot::line_chart_svg(&chart).unwrap_err();
/// assert!(matches!(e, PlotError::NoData { .. }));
/// assert!(e.to_string().contains("`empty`"), "{e}");
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// A file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// Nothing of the plot can be drawn: no series, no points, no polygons, or only
    /// points that are not finite (or not positive, on a logarithmic axis).
    #[error("plot `{plot}`: nothing to draw: {reason}")]
    NoData {
        /// The plot's title.
        plot: String,
        /// What is missing.
        reason: String,
    },
    /// Two lists that go together have different lengths (values and polygons, say).
    #[error("plot `{plot}`: {what}: {found} given for {expected}")]
    Mismatch {
        /// The plot's title.
        plot: String,
        /// Which list.
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// A parameter of the plot is out of its range.
    #[error("plot `{plot}`: `{name}` = {value}: {reason}")]
    InvalidValue {
        /// The plot's title.
        plot: String,
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// The drawing library failed.
    #[error("plot `{plot}`: drawing failed: {reason}")]
    Draw {
        /// The plot's title.
        plot: String,
        /// The library's message.
        reason: String,
    },
}

impl PlotError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    pub(crate) fn no_data(plot: &str, reason: impl Into<String>) -> Self {
        Self::NoData {
            plot: plot.to_owned(),
            reason: reason.into(),
        }
    }

    pub(crate) fn draw(plot: &str, e: impl std::fmt::Display) -> Self {
        Self::Draw {
            plot: plot.to_owned(),
            reason: e.to_string(),
        }
    }
}

/// An observer that fails to write its chart fails the run with a [`DemError::Observer`]
/// that keeps this error (and its message, which names the file).
///
/// ```
/// use dem_core::DemError;
/// let e = dem_plot::PlotError::NoData { plot: "energy".into(), reason: "no samples".into() };
/// let e: DemError = e.into();
/// assert!(e.to_string().contains("energy"), "{e}");
/// ```
impl From<PlotError> for DemError {
    fn from(e: PlotError) -> Self {
        DemError::observer(e)
    }
}

/// Writes `text` to `path`, creating its folder.
pub(crate) fn write_file(path: &std::path::Path, text: &str) -> Result<(), PlotError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| PlotError::io(dir, e))?;
    }
    std::fs::write(path, text).map_err(|e| PlotError::io(path, e))
}
