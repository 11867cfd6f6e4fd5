//! The errors of reading, checking and running a scene, each naming the scene key (and
//! its line when the file has it).

use dem_core::DemError;
use dem_core::geom::InvalidValue;

/// What went wrong with a scene.
///
/// ```
/// use dem_cli::SceneFile;
/// let err = SceneFile::parse("[material]\ndensty = 1.0\n", None).unwrap_err();
/// let msg = err.to_string();
/// assert!(msg.contains("line 2") && msg.contains("densty"), "{msg}");
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The file is not valid TOML, has an unknown key, misses a required key or has a
    /// value of the wrong type. The message is toml's, with the line, the column and the
    /// offending line of the file.
    #[error("{message}")]
    Syntax {
        /// toml's message, with the position and the line of the file.
        message: String,
        /// The line (from 1), if toml gave a position.
        line: Option<usize>,
    },
    /// A value is out of its range, or two keys contradict each other.
    #[error("{}`{key}`{}: {reason}", line_prefix(*.line), value_part(*.value))]
    Value {
        /// The scene key, dotted (`contact.normal.feng_owen.stiffness`, `walls[1].motion`).
        key: String,
        /// The value given, when it is a number.
        value: Option<f64>,
        /// What it must satisfy (with the library's owner, when the library refused it).
        reason: String,
        /// The line of the key (from 1), when the file has it.
        line: Option<usize>,
    },
    /// The scene was read but the simulation could not be built (Δt beyond the stable
    /// step, deep initial overlaps, …) or failed while running.
    #[error("{}{context}: {source}", line_prefix(*.line))]
    Simulation {
        /// What was being done, usually naming the scene key concerned.
        context: String,
        /// The library's error.
        source: DemError,
        /// The line of the key concerned, when the file has it.
        line: Option<usize>,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        source: std::io::Error,
    },
    /// An output file (the CSV time series, the VTK series) could not be written or
    /// continued; the message names the file.
    #[error(transparent)]
    Output(#[from] dem_io::OutputError),
    /// A plot of `[output] plots` could not be drawn or written; the message names the
    /// plot or the file.
    #[error(transparent)]
    Plot(#[from] dem_plot::PlotError),
    /// A checkpoint could not be written or read.
    #[error("{path}: {source}")]
    Checkpoint {
        /// The checkpoint file.
        path: String,
        /// The error.
        source: dem_io::CheckpointError,
    },
    /// `dem resume` was given a checkpoint without the run file `dem run` writes beside
    /// it, or a run file it cannot read.
    #[error("{path}: {reason}")]
    Resume {
        /// The run file.
        path: String,
        /// What is wrong.
        reason: String,
    },
}

fn line_prefix(line: Option<usize>) -> String {
    line.map(|l| format!("line {l}: ")).unwrap_or_default()
}

fn value_part(value: Option<f64>) -> String {
    value.map(|v| format!(" = {v}")).unwrap_or_default()
}

impl SceneError {
    /// A value error for `key`.
    pub(crate) fn value(
        key: impl Into<String>,
        value: Option<f64>,
        reason: impl Into<String>,
    ) -> Self {
        Self::Value {
            key: key.into(),
            value,
            reason: reason.into(),
            line: None,
        }
    }

    /// The library's refusal of a value, reported under `key`.
    pub(crate) fn invalid(key: impl Into<String>, e: InvalidValue) -> Self {
        Self::value(key, Some(e.value), format!("{} ({})", e.reason, e.owner))
    }

    /// A failure of the library while building or running, about `context`.
    pub(crate) fn simulation(context: impl Into<String>, source: DemError) -> Self {
        Self::Simulation {
            context: context.into(),
            source,
            line: None,
        }
    }

    /// The scene key the error is about, if any.
    ///
    /// ```
    /// use dem_cli::SceneFile;
    /// let text = dem_cli::DEFAULT_SCENE.replace("density = 2500.0", "density = -1.0");
    /// let err = SceneFile::parse(&text, None).unwrap().check().unwrap_err();
    /// assert_eq!(err.key(), Some("material.density"));
    /// ```
    pub fn key(&self) -> Option<&str> {
        match self {
            Self::Value { key, .. } => Some(key),
            _ => None,
        }
    }

    /// The line of the file the error points at (from 1), if known.
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Syntax { line, .. }
            | Self::Value { line, .. }
            | Self::Simulation { line, .. } => *line,
            _ => None,
        }
    }

    /// Fills in the line of the key from the scene's text.
    pub(crate) fn located(mut self, text: &str) -> Self {
        match &mut self {
            Self::Value { key, line, .. } => *line = locate(text, key),
            Self::Simulation { context, line, .. } => {
                // The context starts with the key, in backticks, when it has one.
                if let Some(key) = context.strip_prefix('`').and_then(|c| c.split('`').next()) {
                    *line = locate(text, key);
                }
            }
            _ => {}
        }
        self
    }
}

/// Converts toml's error, keeping its message (which shows the line) and the line.
pub(crate) fn syntax(e: toml::de::Error, text: &str) -> SceneError {
    let line = e.span().map(|s| line_of(text, s.start));
    SceneError::Syntax {
        message: e.to_string().trim_end().to_owned(),
        line,
    }
}

/// The line (from 1) of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The line of the dotted `key` (`walls[1].motion.servo.gain`) in `text`: of the key
/// itself if the file gives it, else of the nearest enclosing table or entry that it gives.
pub(crate) fn locate(text: &str, key: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut table: &DeTable<'_> = root.get_ref();
    let mut found: Option<usize> = None;
    let mut segments = Vec::new();
    for part in key.split('.') {
        let (name, indices) = match part.find('[') {
            Some(k) => (&part[..k], &part[k..]),
            None => (part, ""),
        };
        segments.push((name, indices));
    }
    'outer: for (name, indices) in segments {
        let Some((k, v)) = table.iter().find(|(k, _)| k.get_ref().as_ref() == name) else {
            break;
        };
        found = Some(line_of(text, k.span().start));
        let mut value = v;
        for index in indices
            .split(['[', ']'])
            .filter(|s| !s.is_empty())
            .filter_map(|s| s.parse::<usize>().ok())
        {
            match value.get_ref().get(index) {
                Some(item) => {
                    found = Some(line_of(text, item.span().start));
                    value = item;
                }
                None => break 'outer,
            }
        }
        match value.get_ref() {
            DeValue::Table(t) => table = t,
            _ => break,
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_keys_tables_and_array_entries() {
        let text = "title = \"x\"\n[contact.normal.feng_owen]\nstiffness = 1\n\n[[walls]]\nsegment = { start = [0, 0], end = [1, 0] }\n[[walls]]\nhalf_plane = { point = [0, 0], normal = [0, 1] }\n";
        assert_eq!(locate(text, "contact.normal.feng_owen.stiffness"), Some(3));
        assert_eq!(locate(text, "contact.normal.feng_owen.damping"), Some(2));
        assert_eq!(locate(text, "walls[1].half_plane.normal"), Some(8));
        assert_eq!(locate(text, "walls[0]"), Some(5));
        assert_eq!(locate(text, "run.dt"), None);
    }
}
