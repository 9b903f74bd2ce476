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
    /// The curve settings the report was given do not fit the study.
    #[error(transparent)]
    Curves(#[from] gait_study::CurvesOptionsError),
    /// The analysis, curves or summary of the report failed.
    #[error("building the report")]
    Report(#[source] gait_study::StudyError),
    /// The model could not be built from its parameters.
    #[error("building the model")]
    Model(#[from] triceps_sim::ModelError),
    /// One model run of the report failed.
    #[error("posture `{posture}` × {muscle}")]
    ModelRun {
        /// The posture's name.
        posture: String,
        /// The muscle condition.
        muscle: String,
        /// The simulator's error.
        #[source]
        source: triceps_sim::SimError,
    },
    /// The sensitivity study could not be read or put beside the summary.
    #[error(transparent)]
    Sensitivity(#[from] triceps_sim::sensitivity::SensitivityError),
    /// A sensitivity study was given for a study that does not ask for the model.
    #[error(
        "the study `{study}` does not ask for the model (model = true), so the report has \
         no summary to put a sensitivity study beside"
    )]
    SensitivityWithoutModel {
        /// The study's name.
        study: String,
    },
    /// The caller asked the report to stop.
    #[error("stopped")]
    Cancelled,
}
