//! Why a finished run cannot be read back or measured, or its report
//! drawn: the one error type of [`crate::analysis`] and [`crate::render`].

use crate::scenario::ScenarioErrors;
use std::path::PathBuf;

/// A failure reading a run directory's files, measuring its case, or
/// drawing a figure. Each variant that wraps another failure keeps it as
/// its [`source`](std::error::Error::source).
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// A file or folder cannot be read, created or written (`action` says
    /// which, as in "cannot {action}").
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was tried: "read", "create", "write".
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// `dir` has no readable `summary.json`, so it is no finished run.
    #[error(
        "cannot read {}: {source} (is {} a finished scree run directory?)",
        summary.display(),
        dir.display()
    )]
    NoRun {
        /// The directory named as a run.
        dir: PathBuf,
        /// Its `summary.json`.
        summary: PathBuf,
        /// Why it cannot be read.
        #[source]
        source: std::io::Error,
    },
    /// What is wrong inside the file `path` (the source: the boxed
    /// `AnalysisError` saying what).
    #[error("{}: {source}", path.display())]
    In {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        #[source]
        source: Box<AnalysisError>,
    },
    /// Text or bytes not in the format scree writes (a `series.csv` row, a
    /// VTU header, a `.pvd` entry): what is missing or wrong.
    #[error("{0}")]
    Format(String),
    /// A `summary.json` that is not JSON.
    #[error("{0}")]
    Json(#[source] serde_json::Error),
    /// The scenario a run directory holds is refused (one problem a line,
    /// without the `error: ` prefix).
    #[error("{}", .0.lines())]
    Scenario(#[source] ScenarioErrors),
    /// The run is not a case the metrics are defined for, or holds too
    /// little to measure (no gravity, no frames, nothing discharged).
    #[error("{0}")]
    Unfit(String),
    /// A failure of the combination `job` of a model matrix.
    #[error("{job}: {source}")]
    Job {
        /// The combination's name.
        job: String,
        /// Its failure.
        #[source]
        source: Box<AnalysisError>,
    },
    /// A figure cannot be drawn into `path` (the plotting library's words).
    #[error("cannot draw {}: {message}", path.display())]
    Draw {
        /// The image file.
        path: PathBuf,
        /// The plotting library's error.
        message: String,
    },
}

impl AnalysisError {
    /// True where what the command was given cannot be read back (a run
    /// directory's files missing, damaged or of another format): an input
    /// error; false for a run that cannot be measured or a report that
    /// cannot be written or drawn.
    pub fn is_input(&self) -> bool {
        match self {
            AnalysisError::Io { action, .. } => *action == "read",
            AnalysisError::NoRun { .. }
            | AnalysisError::In { .. }
            | AnalysisError::Format(_)
            | AnalysisError::Json(_)
            | AnalysisError::Scenario(_) => true,
            AnalysisError::Unfit(_) | AnalysisError::Draw { .. } => false,
            AnalysisError::Job { source, .. } => source.is_input(),
        }
    }

    /// This failure, found in the file `path`.
    pub fn in_file(self, path: impl Into<PathBuf>) -> Self {
        AnalysisError::In {
            path: path.into(),
            source: Box::new(self),
        }
    }

    /// A [`AnalysisError::Format`] with message `m`.
    pub fn format(m: impl Into<String>) -> Self {
        AnalysisError::Format(m.into())
    }

    /// A [`AnalysisError::Unfit`] with message `m`.
    pub fn unfit(m: impl Into<String>) -> Self {
        AnalysisError::Unfit(m.into())
    }
}
