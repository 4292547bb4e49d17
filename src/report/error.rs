//! The error type of the report layer.

use std::path::PathBuf;

/// Everything that can go wrong while writing a figure, heatmap, CSV table or JSON file.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// An output directory could not be created.
    #[error("cannot create directory {path}: {source}")]
    CreateDir {
        /// The directory that could not be created.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// An output file could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file that could not be written.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// A file written a moment before could not be read back.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file that could not be read.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The plotting library failed while drawing or encoding a file.
    #[error("cannot draw {path}: {message}")]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// The plotting library's description of the failure.
        message: String,
    },
    /// A figure description is inconsistent (e.g. x and y of a series differ in length).
    #[error("invalid figure: {0}")]
    InvalidFigure(String),
    /// A heatmap description is inconsistent (e.g. z does not match the x/y grid).
    #[error("invalid heatmap: {0}")]
    InvalidHeatmap(String),
    /// A table is inconsistent (e.g. columns of different lengths).
    #[error("invalid table: {0}")]
    InvalidTable(String),
    /// A value could not be serialised to JSON.
    #[error("cannot serialise JSON for {path}: {source}")]
    Json {
        /// The file being written.
        path: PathBuf,
        /// The serde_json error.
        source: serde_json::Error,
    },
    /// The bundled font could not be registered with the plotting library.
    #[error("the bundled DejaVu Sans font could not be loaded")]
    Font,
}

/// A drawing failure inside the plotting library, carried as text until the file path is known.
#[derive(Debug)]
pub(crate) struct DrawError(pub(crate) String);

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for DrawError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        DrawError(e.to_string())
    }
}

impl DrawError {
    /// Attach the path of the file being drawn.
    pub(crate) fn at(self, path: PathBuf) -> ReportError {
        ReportError::Draw {
            path,
            message: self.0,
        }
    }
}
