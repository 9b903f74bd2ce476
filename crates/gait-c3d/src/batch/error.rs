//! What can stop a batch import: every variant names the file, folder or manifest cell
//! it is about.

use std::path::PathBuf;

use crate::error::C3dError;
use crate::kinematics::TrialKey;

use super::Rejected;

/// A condition name that cannot be used (empty, spaces around it, a comma).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{value:?} is not a condition name (no spaces around it, no comma, not empty)")]
pub struct ConditionError {
    /// The name as given.
    pub value: String,
}

/// An EMG channel list (`R=R_GL,L=L_GL`) that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ChannelSpecError {
    /// A part without `=`.
    #[error("{part:?} is not SIDE=CHANNEL (e.g. R=R_GL)")]
    NotSideChannel {
        /// The part as given.
        part: String,
    },
    /// A side that is not L or R.
    #[error("side {side:?} in {part:?} is not L or R")]
    BadSide {
        /// The side as given (upper case).
        side: String,
        /// The part it is in.
        part: String,
    },
    /// `SIDE=` without a channel name.
    #[error("no channel name in {part:?}")]
    NoChannel {
        /// The part as given.
        part: String,
    },
    /// One side named twice.
    #[error("side {side} given twice")]
    SideTwice {
        /// The side's letter.
        side: &'static str,
    },
    /// Nothing given.
    #[error("no SIDE=CHANNEL given")]
    Empty,
}

/// An error of a batch import.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BatchError {
    /// The import was stopped on request ([`gait_core::cancel`]: Ctrl-C in Python).
    #[error("import stopped on request before {}", before.display())]
    Cancelled {
        /// The file that would have been read next.
        before: PathBuf,
    },
    /// A folder that could not be listed.
    #[error("reading directory {}", path.display())]
    Dir {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The manifest could not be opened.
    #[error("reading the manifest {}", path.display())]
    ManifestOpen {
        /// The manifest.
        path: PathBuf,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// The manifest's header could not be read.
    #[error("{}: reading the header", path.display())]
    ManifestHeader {
        /// The manifest.
        path: PathBuf,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// A manifest row could not be read (an unbalanced quote, a row of another width).
    #[error("{}: row {row}", path.display())]
    ManifestRow {
        /// The manifest.
        path: PathBuf,
        /// 1-based, the header being row 1.
        row: usize,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// A manifest header or cell that cannot be used: where, the value, why.
    #[error(
        "{}{}: {reason}",
        path.display(),
        row.map(|r| format!(
            ": row {r}{}",
            column.as_ref().map(|c| format!(", column {c}")).unwrap_or_default()
        ))
        .unwrap_or_default()
    )]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// 1-based, the header being row 1; `None` for the whole manifest.
        row: Option<usize>,
        /// The column, where the error is in one (named in the message with a row).
        column: Option<String>,
        /// The cell's value, where there is one.
        value: Option<String>,
        /// Why it cannot be used.
        reason: String,
    },
    /// A manifest's condition cell that is not a condition name.
    #[error("{}: row {row}, column condition", path.display())]
    ManifestCondition {
        /// The manifest.
        path: PathBuf,
        /// 1-based, the header being row 1.
        row: usize,
        /// Why the name cannot be used (it holds the value).
        #[source]
        source: ConditionError,
    },
    /// The inputs hold no C3D file.
    #[error("no .c3d files in {inputs:?}")]
    NoFiles {
        /// The files and folders given.
        inputs: Vec<PathBuf>,
    },
    /// One file given twice (by two paths, or by a file and its folder).
    #[error("{} is given twice ({} and {}): each file is imported once", path.display(), first.display(), path.display())]
    GivenTwice {
        /// The file, the second time.
        path: PathBuf,
        /// The file, the first time.
        first: PathBuf,
    },
    /// A file or folder name that is not UTF-8 text (a Latin-1 name from an old Windows
    /// share): the tables name trials after their files, and a table is UTF-8 text.
    #[error("folder {}: the name {:?} is not valid UTF-8 text (shown with its invalid bytes replaced by U+FFFD); rename it: trials are named after their files and the tables are UTF-8", folder.display(), name.to_string_lossy())]
    NotUtf8 {
        /// The folder holding the name (`.` for a name given alone).
        folder: PathBuf,
        /// The name, as the file system gives it.
        name: std::ffi::OsString,
    },
    /// A file that could not be imported, with [`Unreadable::Stop`](super::Unreadable::Stop).
    #[error(transparent)]
    Read(Box<C3dError>),
    /// No file could be imported.
    #[error("no C3D file could be imported:\n  {}", rejected.iter().map(|r| r.error.as_str()).collect::<Vec<_>>().join("\n  "))]
    NoneImported {
        /// Every file, with its error.
        rejected: Vec<Rejected>,
    },
    /// Some files have a condition and others none: one table cannot hold both.
    #[error(
        "{} has the condition `{condition}` but {} has none: give every file a condition (--condition, or the manifest's condition column)",
        with.display(),
        without.display()
    )]
    MixedConditions {
        /// A file with a condition.
        with: PathBuf,
        /// Its condition.
        condition: String,
        /// A file without one.
        without: PathBuf,
    },
    /// The files read give no gait cycle at all; nothing is written.
    #[error(
        "no gait cycle could be imported from {files} file(s){}:\n  {}",
        destination.as_ref().map(|d| format!("; nothing written to {}", d.display())).unwrap_or_default(),
        reasons.join("\n  ")
    )]
    NoCycle {
        /// How many files the import was given.
        files: usize,
        /// The kinematics table that was not written, when the import writes one.
        destination: Option<PathBuf>,
        /// Why, per file and side ([`Batch::no_cycle_reasons`](super::Batch::no_cycle_reasons)).
        reasons: Vec<String>,
    },
    /// Two files give the same trial of one leg (the same file name in two folders).
    #[error(
        "trial {} of patient {} side {} visit {}{} comes from two files, {} and {} (same file name): rename one, or give them other patients, visits or conditions",
        key.trial,
        key.patient_id,
        key.side.letter(),
        key.visit_date,
        key.condition.as_deref().map(|c| format!(" condition {c}")).unwrap_or_default(),
        first.display(),
        second.display()
    )]
    DuplicateTrial {
        /// The trial's key (patient, side, visit, condition, trial id).
        key: Box<TrialKey>,
        /// The first file giving it.
        first: PathBuf,
        /// The second.
        second: PathBuf,
    },
    /// A folder of the walk leads back into a folder above it (a symlink loop).
    #[error(
        "{}: a symlink loop: it leads back to {}, a folder above it; the walk follows \
         each folder once — remove the link or name the folders separately",
        link.display(),
        target.display()
    )]
    Loop {
        /// The entry that leads back (as the walk met it).
        link: PathBuf,
        /// The folder it leads back to (resolved).
        target: PathBuf,
    },
    /// An output is an input (a C3D file, the manifest) or another output of the
    /// import, or could not be put in place (`gait_core::output`).
    #[error(transparent)]
    Output(#[from] gait_core::output::OutputError),
    /// An output file could not be created.
    #[error("creating {}", path.display())]
    Create {
        /// The output.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// An output table could not be written.
    #[error("writing {}", path.display())]
    Write {
        /// The output.
        path: PathBuf,
        /// The writer's error.
        #[source]
        source: Box<C3dError>,
    },
}
