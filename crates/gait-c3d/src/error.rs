//! The one error type of the crate: every variant names the file it is about.

use std::path::PathBuf;

/// An error reading a C3D file or deriving gait cycles and EMG envelopes from it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum C3dError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read the file")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file has no bytes at all.
    #[error("{path}: the file is empty (0 bytes), not a C3D file")]
    Empty { path: PathBuf },
    /// The file ends before a section the header points to.
    #[error("{path}: truncated: the {section} needs {needed} bytes but the file has {len}")]
    Truncated {
        path: PathBuf,
        section: &'static str,
        needed: usize,
        len: usize,
    },
    /// The 512-byte header is not a C3D header.
    #[error("{path}: bad C3D header: {reason}")]
    Header { path: PathBuf, reason: String },
    /// The processor byte of the parameter section is not Intel (84), DEC (85) or MIPS (86).
    #[error("{path}: unsupported processor type {value} at byte {offset} (84 Intel, 85 DEC, 86 MIPS are supported)")]
    UnsupportedProcessor {
        path: PathBuf,
        offset: usize,
        value: u8,
    },
    /// The parameter section is malformed at a byte offset (counted from the start of the file).
    #[error("{path}: malformed parameter section at byte {offset}: {reason}")]
    Parameters {
        path: PathBuf,
        offset: usize,
        reason: String,
    },
    /// A parameter the import needs is absent.
    #[error("{path}: parameter {group}:{name} is missing")]
    MissingParameter {
        path: PathBuf,
        group: String,
        name: String,
    },
    /// A parameter has an unexpected type or value.
    #[error("{path}: parameter {group}:{name} = {value}: {reason}")]
    BadParameter {
        path: PathBuf,
        group: String,
        name: String,
        value: String,
        reason: String,
    },
    /// A Plug-in Gait output that the kinematics table needs is not among the point labels.
    #[error("{path}: no point label for {core} (looked for it with any subject prefix `Name:` and any model suffix)")]
    MissingLabel { path: PathBuf, core: String },
    /// Several point labels match one Plug-in Gait output equally well.
    #[error(
        "{path}: {core} matches several point labels: {candidates:?}; choose one with --subject NAME (subjects: {subjects:?}) or --model SUFFIX (suffixes: {models:?}, \"\" for none)"
    )]
    AmbiguousLabel {
        path: PathBuf,
        core: String,
        candidates: Vec<String>,
        subjects: Vec<String>,
        models: Vec<String>,
    },
    /// A named analog channel is not in `ANALOG:LABELS`.
    #[error("{path}: no analog channel {channel} (channels: {available})")]
    MissingChannel {
        path: PathBuf,
        channel: String,
        available: String,
    },
    /// An analog-to-point rate relation the EMG pipeline cannot use.
    #[error("{path}: analog rate {analog_rate} Hz is not a whole multiple of the point rate {point_rate} Hz")]
    AnalogRate {
        path: PathBuf,
        analog_rate: f64,
        point_rate: f64,
    },
    /// A filter cannot be designed or applied.
    #[error("{path}: EMG filter: {reason}")]
    Filter { path: PathBuf, reason: String },
    /// The file holds no capture date and none was given.
    #[error("{path}: the file holds no capture date (TRIAL:DATE); give the visit date (--visit-date YYYY-MM-DD)")]
    NoVisitDate { path: PathBuf },
    /// The visit date is not an ISO calendar date.
    #[error("{path}: visit date {value:?} is not a date YYYY-MM-DD")]
    BadVisitDate { path: PathBuf, value: String },
    /// Writing an output table failed.
    #[error("{path}: cannot write the table")]
    Write {
        path: PathBuf,
        #[source]
        source: csv::Error,
    },
    /// A CSV table (the legs table, an EMG fragment) that cannot be used: where and why.
    #[error("{path}: row {row}{}: {reason}", column.as_ref().map(|c| format!(", column {c}")).unwrap_or_default())]
    Table {
        path: PathBuf,
        /// 1-based, the header being row 1.
        row: usize,
        column: Option<String>,
        reason: String,
    },
    /// Reading a CSV table failed (I/O, an unbalanced quote, a row of another width).
    #[error("{path}: cannot read the table")]
    Csv {
        path: PathBuf,
        #[source]
        source: csv::Error,
    },
}
