//! The one error type of the crate: every variant names the file it is about.

use std::path::PathBuf;

/// An error reading a C3D file or deriving gait cycles and EMG envelopes from it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum C3dError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read the file")]
    Io {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file has no bytes at all.
    #[error("{path}: the file is empty (0 bytes), not a C3D file")]
    Empty {
        /// The file (or table) it is about.
        path: PathBuf,
    },
    /// The file ends before a section the header points to.
    #[error("{path}: truncated: the {section} needs {needed} bytes but the file has {len}")]
    Truncated {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The section (header, parameter section, data section).
        section: &'static str,
        /// The bytes the section needs (its end, from the start of the file).
        needed: usize,
        /// The file's length (bytes).
        len: usize,
    },
    /// The 512-byte header is not a C3D header.
    #[error("{path}: bad C3D header: {reason}")]
    Header {
        /// The file (or table) it is about.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The processor byte of the parameter section is not Intel (84), DEC (85) or MIPS (86).
    #[error("{path}: unsupported processor type {value} at byte {offset} (84 Intel, 85 DEC, 86 MIPS are supported)")]
    UnsupportedProcessor {
        /// The file (or table) it is about.
        path: PathBuf,
        /// Byte offset in the file (0-based).
        offset: usize,
        /// The value as found.
        value: u8,
    },
    /// The parameter section is malformed at a byte offset (counted from the start of the file).
    #[error("{path}: malformed parameter section at byte {offset}: {reason}")]
    Parameters {
        /// The file (or table) it is about.
        path: PathBuf,
        /// Byte offset in the file (0-based).
        offset: usize,
        /// Why.
        reason: String,
    },
    /// A parameter the import needs is absent.
    #[error("{path}: parameter {group}:{name} is missing")]
    MissingParameter {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The parameter's group.
        group: String,
        /// The parameter's name.
        name: String,
    },
    /// A parameter has an unexpected type or value.
    #[error(
        "{path}: parameter {group}:{name} = {}: {reason}",
        gait_core::echo::clip(value)
    )]
    BadParameter {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The parameter's group.
        group: String,
        /// The parameter's name.
        name: String,
        /// The value as found.
        value: String,
        /// Why.
        reason: String,
    },
    /// A Plug-in Gait output that the kinematics table needs is not among the point labels.
    #[error("{path}: no point label for {core} (looked for it with any subject prefix `Name:` and any model suffix)")]
    MissingLabel {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The output's core name (e.g. `LKneeAngles`).
        core: String,
    },
    /// Several point labels match one Plug-in Gait output equally well.
    #[error(
        "{path}: {core} matches several point labels: {candidates:?}; choose one with --subject NAME (subjects: {subjects:?}) or --model SUFFIX (suffixes: {models:?}, \"\" for none)"
    )]
    AmbiguousLabel {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The output's core name (e.g. `LKneeAngles`).
        core: String,
        /// The labels that match.
        candidates: Vec<String>,
        /// The subject prefixes among them.
        subjects: Vec<String>,
        /// The model suffixes among them.
        models: Vec<String>,
    },
    /// A named analog channel is not in `ANALOG:LABELS`.
    #[error(
        "{path}: no analog channel {} (channels: {})",
        gait_core::echo::clip(channel),
        gait_core::echo::clip(available)
    )]
    MissingChannel {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The channel asked for.
        channel: String,
        /// The channels the file has, space-separated.
        available: String,
    },
    /// An analog-to-point rate relation the EMG pipeline cannot use.
    #[error("{path}: analog rate {analog_rate} Hz is not a whole multiple of the point rate {point_rate} Hz")]
    AnalogRate {
        /// The file (or table) it is about.
        path: PathBuf,
        /// `ANALOG:RATE` (Hz).
        analog_rate: f64,
        /// `POINT:RATE` (Hz).
        point_rate: f64,
    },
    /// A filter cannot be designed or applied.
    #[error("{path}: EMG filter: {reason}")]
    Filter {
        /// The file (or table) it is about.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The file holds no capture date and none was given.
    #[error("{path}: the file holds no capture date (TRIAL:DATE); give the visit date (--visit-date YYYY-MM-DD)")]
    NoVisitDate {
        /// The file (or table) it is about.
        path: PathBuf,
    },
    /// A patient id or trial name (from `--patient`, the file's `SUBJECTS:NAMES`, or the
    /// file's name) holds a control character (a line break, a tab…), which no table
    /// cell may hold.
    #[error("{path}: {what} {value:?} (from {source_of}) holds a control character (a line break, a tab…), which a table cell cannot hold; give the patient id with --patient ID, or rename the file")]
    BadKey {
        /// The file it is about.
        path: PathBuf,
        /// `patient id` or `trial name`.
        what: &'static str,
        /// Where the text came from (`SUBJECTS:NAMES`, `the file name`, `--patient`).
        source_of: &'static str,
        /// The text as found.
        value: String,
    },
    /// The visit date is not an ISO calendar date.
    #[error("{path}: visit date {value:?} is not a date YYYY-MM-DD")]
    BadVisitDate {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The value as found.
        value: String,
    },
    /// Writing an output table failed.
    #[error("{path}: cannot write the table")]
    Write {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: csv::Error,
    },
    /// A CSV table (the legs table, an EMG fragment) that cannot be used: where and why.
    #[error("{path}: row {row}{}: {reason}", column.as_ref().map(|c| format!(", column {}", gait_core::echo::clip(c))).unwrap_or_default())]
    Table {
        /// The file (or table) it is about.
        path: PathBuf,
        /// 1-based, the header being row 1.
        row: usize,
        /// The column, where the error is in one.
        column: Option<String>,
        /// Why.
        reason: String,
    },
    /// Reading a CSV table failed (I/O, an unbalanced quote, a row of another width).
    #[error("{path}: cannot read the table")]
    Csv {
        /// The file (or table) it is about.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: csv::Error,
    },
}

impl C3dError {
    /// The file (or table) the error is about.
    pub fn path(&self) -> &std::path::Path {
        match self {
            C3dError::Io { path, .. }
            | C3dError::Empty { path }
            | C3dError::Truncated { path, .. }
            | C3dError::Header { path, .. }
            | C3dError::UnsupportedProcessor { path, .. }
            | C3dError::Parameters { path, .. }
            | C3dError::MissingParameter { path, .. }
            | C3dError::BadParameter { path, .. }
            | C3dError::MissingLabel { path, .. }
            | C3dError::AmbiguousLabel { path, .. }
            | C3dError::MissingChannel { path, .. }
            | C3dError::AnalogRate { path, .. }
            | C3dError::Filter { path, .. }
            | C3dError::NoVisitDate { path }
            | C3dError::BadVisitDate { path, .. }
            | C3dError::BadKey { path, .. }
            | C3dError::Write { path, .. }
            | C3dError::Table { path, .. }
            | C3dError::Csv { path, .. } => path,
        }
    }
}
