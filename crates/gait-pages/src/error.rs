//! The one error type of `gait-pages`.

/// What went wrong while drawing a figure or building a page.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PagesError {
    /// A plotters backend failed while drawing a figure: the figure's name and the
    /// backend's message.
    #[error("drawing {figure}: {message}")]
    Draw {
        /// The figure's file stem (`curves`, `scatter`, ...).
        figure: String,
        /// The backend's error, as text (its type differs per backend).
        message: String,
    },
    /// The embedded DejaVu Sans did not parse for the PNG text path.
    #[error("parsing the embedded DejaVu Sans")]
    Font(#[source] ab_glyph::InvalidFont),
    /// Encoding a figure's bitmap as PNG failed.
    #[error("encoding PNG")]
    PngEncoding {
        /// The figure's file stem.
        figure: String,
        /// The encoder's error.
        #[source]
        source: ::png::EncodingError,
    },
    /// The study report has no curves section, which the report page draws.
    #[error("the report's curves")]
    NoCurves,
    /// The criteria in force could not be written as JSON for the report page.
    #[error("serialising the criteria in force")]
    Criteria(#[source] serde_json::Error),
}
