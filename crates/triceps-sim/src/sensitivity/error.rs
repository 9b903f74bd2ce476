//! The errors of a sensitivity study: its inputs, its slices and their merge, and
//! the reading of its report.

use std::path::PathBuf;

use crate::error::{PostureError, SimError};
use crate::simulate::SimulateError;

use super::ranges::RangesError;
use super::shard::{SLICE_KIND, SLICE_KIND_V1, SLICE_KIND_V2};

/// Why a study could not be set up, run, merged or read back. The messages name the
/// command-line flags the inputs come from (`--ranges`, `--shard`, ...).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SensitivityError {
    /// A parameter override (`--set`) or the posture set.
    #[error(transparent)]
    Setup(Box<SimulateError>),
    /// The ranges file cannot be read.
    #[error("reading --ranges {}", path.display())]
    ReadRanges {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The posture file cannot be read.
    #[error("reading --postures {}", path.display())]
    ReadPostures {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The posture file's text cannot be used.
    #[error("posture file {source_name}")]
    PostureFile {
        /// Where the text came from (a path, or `builtin:data/postures.toml`).
        source_name: String,
        /// What is wrong with it.
        #[source]
        source: Box<PostureError>,
    },
    /// The ranges file's text cannot be used.
    #[error("ranges file {source_name}")]
    RangesFile {
        /// Where the text came from (a path, or `builtin:data/sensitivity.toml`).
        source_name: String,
        /// What is wrong with it.
        #[source]
        source: Box<RangesError>,
    },
    /// Zero base samples.
    #[error("--samples 0: need at least one sample")]
    NoSamples,
    /// Zero worker threads.
    #[error("--threads 0: need at least one thread")]
    NoThreads,
    /// A slice that is not `K/M` with 1 ≤ K ≤ M.
    #[error("--shard `{text}`: expected K/M with 1 ≤ K ≤ M, e.g. 3/10")]
    Shard {
        /// The slice as written.
        text: String,
    },
    /// A run at the defaults failed.
    #[error("the runs at the defaults")]
    Defaults {
        /// Why.
        #[source]
        source: SimError,
    },
    /// The worker threads could not be started.
    #[error("starting the worker threads")]
    Threads {
        /// Why.
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    /// A slice file or report that cannot be read.
    #[error("reading {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A file that is not a slice file.
    #[error("{}: not a sensitivity slice file", path.display())]
    NotSlice {
        /// The file.
        path: PathBuf,
        /// Where its JSON fails.
        #[source]
        source: serde_json::Error,
    },
    /// A slice file of another kind or version.
    #[error("{}: kind `{kind}`, expected `{SLICE_KIND}` (or the older `{SLICE_KIND_V2}` or `{SLICE_KIND_V1}`)", path.display(), kind = gait_core::echo::clip(kind))]
    SliceKind {
        /// The file.
        path: PathBuf,
        /// Its kind.
        kind: String,
    },
    /// A slice file whose digest does not match its content, or a current slice
    /// without one.
    #[error("{}: refused: {reason}; run its shard again", path.display())]
    SliceDigest {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: &'static str,
    },
    /// Slices written by different versions: v1 before the swing leg's lift (their
    /// samples were not run alike), v2 before the digest.
    #[error("{} is a `{first_kind}` slice and {} a `{other_kind}` one: slices merge only with slices of their own version (v1 slices were written before the swing leg's lift, where a start posture with the swing foot below the floor failed; v2 before slices carried a digest); run the older shards again", first.display(), other.display())]
    MixedSliceKinds {
        /// The first file.
        first: PathBuf,
        /// Its kind.
        first_kind: String,
        /// The file of the other kind.
        other: PathBuf,
        /// Its kind.
        other_kind: String,
    },
    /// `--samples-out` asks for a format that is not written.
    #[error("--samples-out {}: only CSV is written (Parquet is not available yet); name a .csv file", path.display())]
    SamplesFormat {
        /// The file asked for.
        path: PathBuf,
    },
    /// The samples' table cannot be written.
    #[error("writing --samples-out {}", path.display())]
    WriteSamples {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: csv::Error,
    },
    /// No slice files at all.
    #[error("no slice files to merge")]
    NoSlices,
    /// Two slices of different studies.
    #[error("{} and {} are slices of different studies (samples, seed, design, posture set, ranges, postures or --set differ)", first.display(), other.display())]
    DifferentStudies {
        /// The first file.
        first: PathBuf,
        /// The file that differs from it.
        other: PathBuf,
    },
    /// Two slices whose runs at the defaults differ.
    #[error("{} and {}: the runs at the defaults differ (different builds?)", first.display(), other.display())]
    DifferentDefaults {
        /// The first file.
        first: PathBuf,
        /// The file that differs from it.
        other: PathBuf,
    },
    /// A slice numbered outside 1..=M.
    #[error("{}: shard {shard} of {shards}", path.display())]
    ShardOutOfRange {
        /// The file.
        path: PathBuf,
        /// Its slice number.
        shard: usize,
        /// The number of slices.
        shards: usize,
    },
    /// Two files of the same slice.
    #[error("{} and {} are both shard {shard}/{shards}", first.display(), other.display())]
    DuplicateShard {
        /// The first file.
        first: PathBuf,
        /// The second.
        other: PathBuf,
        /// Their slice number.
        shard: usize,
        /// The number of slices.
        shards: usize,
    },
    /// A slice whose samples are not its rows.
    #[error("{}: shard {shard}/{shards} should hold rows {start}..{end}", path.display())]
    WrongRows {
        /// The file.
        path: PathBuf,
        /// Its slice number.
        shard: usize,
        /// The number of slices.
        shards: usize,
        /// Its first row.
        start: usize,
        /// One past its last row.
        end: usize,
    },
    /// Slices not given.
    #[error("missing slices: {}", missing.iter().map(|k| format!("{k}/{shards}")).collect::<Vec<_>>().join(", "))]
    MissingSlices {
        /// The missing slice numbers (1-based).
        missing: Vec<usize>,
        /// The number of slices.
        shards: usize,
    },
    /// A report file that is not JSON.
    #[error("{}: not JSON (write it with `gaitkit sensitivity --format json`)", path.display())]
    NotJson {
        /// The file.
        path: PathBuf,
        /// Where its JSON fails.
        #[source]
        source: serde_json::Error,
    },
    /// A report file without one of the report's keys.
    #[error("{}: no `{key}`: not a `gaitkit sensitivity --format json` report", path.display())]
    NoKey {
        /// The file.
        path: PathBuf,
        /// The first key missing.
        key: &'static str,
    },
    /// A report file whose keys hold something else than a report's.
    #[error("{}: not a `gaitkit sensitivity --format json` report", path.display())]
    NotReport {
        /// The file.
        path: PathBuf,
        /// Where its JSON fails.
        #[source]
        source: serde_json::Error,
    },
    /// A report without a summary variable a summary has.
    #[error("{}: no summary variable {variable}/{muscle}", path.display())]
    NoSummaryVariable {
        /// The report file.
        path: PathBuf,
        /// The variable.
        variable: String,
        /// The muscle condition.
        muscle: String,
    },
    /// A report without a cell a summary has.
    #[error("{}: no cell {posture_set}/{posture}/{muscle}/{angle} (was it run on posture set {posture_set}?)", path.display())]
    NoCell {
        /// The report file.
        path: PathBuf,
        /// The summary's posture set.
        posture_set: String,
        /// The posture.
        posture: String,
        /// The muscle condition.
        muscle: String,
        /// The angle.
        angle: String,
    },
}

impl From<SimulateError> for SensitivityError {
    fn from(e: SimulateError) -> Self {
        Self::Setup(Box::new(e))
    }
}
