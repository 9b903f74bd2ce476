//! A study run whole or in slices, and the slice file format.
//!
//! [`run`] reads the study's inputs ([`StudyOptions`]), runs the design's rows (all
//! of them, or one slice `K/M`) and returns the [`Report`] or, for a slice, the
//! [`Slice`] to write. [`merge_files`] reads the slice files of all M slices, checks
//! that they belong together (same inputs, same runs at the defaults, every slice
//! once, each holding its rows), and returns the report the unsliced run gives,
//! number for number: a slice keeps the inputs' text verbatim and every number as
//! its shortest round-trip decimal ([`super::Exact`]).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::muscle::Side;
use crate::posture::{PostureLibrary, BUILTIN_POSTURES};
use crate::simulate::{self, Override, SimulateError};

use super::ranges::{Ranges, BUILTIN_RANGES};
use super::samples::SampleTable;
use super::{summarize, DefaultRuns, Design, Report, SampleResult, SensitivityError, Study};

/// The kind (format and version) a slice file declares. Version 3: the file opens
/// with the digest of its content ([`Slice::to_json`]), which the merge checks.
/// Version 2: a start posture whose swing foot would be below the floor is lifted
/// ([`crate::model::Model::start`]) and the lift kept per run.
pub const SLICE_KIND: &str = "gaitkit sensitivity slice v3";

/// The kind of slice files written before slices carried a digest; read and merged
/// with each other only, unchecked.
pub const SLICE_KIND_V2: &str = "gaitkit sensitivity slice v2";

/// The kind of slice files written before the swing leg's lift (such a start
/// failed); they are read, and merge with each other only.
pub const SLICE_KIND_V1: &str = "gaitkit sensitivity slice v1";

/// The name of the built-in ranges file in reports and slices.
pub const BUILTIN_RANGES_SOURCE: &str = "builtin:data/sensitivity.toml";

/// The name of the built-in posture file in reports and slices.
pub const BUILTIN_POSTURES_SOURCE: &str = "builtin:data/postures.toml";

/// The posture set of a study that names none.
pub const DEFAULT_POSTURE_SET: &str = "equinus";

/// What a study is asked to do, as `gaitkit sensitivity` takes it.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOptions {
    /// Base samples N (the Saltelli design runs N·(k + 2)); at least 1.
    pub samples: usize,
    /// Seed of the design and of the bootstrap.
    pub seed: u64,
    /// The sampling design.
    pub design: Design,
    /// A fixed posture set (drops the ranges' `ankle_set` factor); `None`:
    /// [`DEFAULT_POSTURE_SET`], the ankle set sampled as the ranges say.
    pub posture_set: Option<String>,
    /// A ranges file; `None`: the built-in `data/sensitivity.toml`.
    pub ranges: Option<PathBuf>,
    /// A posture file; `None`: the built-in `data/postures.toml`.
    pub postures: Option<PathBuf>,
    /// Parameter overrides `NAME=VALUE` for every sample, as written.
    pub set: Vec<String>,
    /// Worker threads (at least 1); `None`: every core.
    pub threads: Option<usize>,
    /// Run only this slice, `K/M` ([`ShardSpec::parse`]; checked after the inputs).
    pub shard: Option<String>,
}

/// Slice K of M of a study's design rows (1 ≤ K ≤ M).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShardSpec {
    k: usize,
    m: usize,
}

impl ShardSpec {
    /// Slice `k` of `m`; `None` unless 1 ≤ k ≤ m.
    pub fn new(k: usize, m: usize) -> Option<Self> {
        (k >= 1 && k <= m).then_some(Self { k, m })
    }

    /// Parses `K/M`.
    pub fn parse(text: &str) -> Result<Self, SensitivityError> {
        let bad = || SensitivityError::Shard {
            text: text.to_owned(),
        };
        let (k, m) = text.split_once('/').ok_or_else(bad)?;
        let k = k.trim().parse().map_err(|_| bad())?;
        let m = m.trim().parse().map_err(|_| bad())?;
        Self::new(k, m).ok_or_else(bad)
    }

    /// The slice number K (1-based).
    pub fn k(&self) -> usize {
        self.k
    }

    /// The number of slices M.
    pub fn m(&self) -> usize {
        self.m
    }

    /// The rows of this slice of `rows` rows: contiguous, sizes within one.
    pub fn rows(&self, rows: usize) -> std::ops::Range<usize> {
        slice_rows(rows, self.k, self.m)
    }
}

/// The rows of slice `k` of `m` (1-based) of `rows` rows.
fn slice_rows(rows: usize, k: usize, m: usize) -> std::ops::Range<usize> {
    (rows * (k - 1) / m)..(rows * k / m)
}

/// What a slice was computed from, verbatim, so the merge rebuilds the same study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyInputs {
    /// Base samples N.
    pub samples: usize,
    /// Seed of the design and of the bootstrap.
    pub seed: u64,
    /// The sampling design.
    pub design: Design,
    /// The study's posture set.
    pub posture_set: String,
    /// Whether the posture set is fixed (no `ankle_set` factor).
    pub fixed_set: bool,
    /// Where the ranges came from (a path, or [`BUILTIN_RANGES_SOURCE`]).
    pub ranges_source: String,
    /// The ranges file's text.
    pub ranges_text: String,
    /// Where the postures came from (a path, or [`BUILTIN_POSTURES_SOURCE`]).
    pub postures_source: String,
    /// The posture file's text.
    pub postures_text: String,
    /// The parameter overrides `NAME=VALUE`, as written.
    pub set: Vec<String>,
}

fn read_text(
    path: &Option<PathBuf>,
    builtin: (&str, &str),
    error: fn(PathBuf, std::io::Error) -> SensitivityError,
) -> Result<(String, String), SensitivityError> {
    match path {
        Some(p) => Ok((
            p.display().to_string(),
            gait_core::input::read_text_bounded(p).map_err(|e| error(p.clone(), e))?,
        )),
        None => Ok((builtin.0.to_owned(), builtin.1.to_owned())),
    }
}

impl StudyInputs {
    /// Reads the files `options` names (or takes the built-in ones).
    pub fn read(options: &StudyOptions) -> Result<Self, SensitivityError> {
        let (ranges_source, ranges_text) = read_text(
            &options.ranges,
            (BUILTIN_RANGES_SOURCE, BUILTIN_RANGES),
            |path, source| SensitivityError::ReadRanges { path, source },
        )?;
        let (postures_source, postures_text) = read_text(
            &options.postures,
            (BUILTIN_POSTURES_SOURCE, BUILTIN_POSTURES),
            |path, source| SensitivityError::ReadPostures { path, source },
        )?;
        Ok(Self {
            samples: options.samples,
            seed: options.seed,
            design: options.design,
            posture_set: options
                .posture_set
                .clone()
                .unwrap_or_else(|| DEFAULT_POSTURE_SET.into()),
            fixed_set: options.posture_set.is_some(),
            ranges_source,
            ranges_text,
            postures_source,
            postures_text,
            set: options.set.clone(),
        })
    }

    /// The study these inputs describe (right leg).
    pub fn study(&self) -> Result<Study, SensitivityError> {
        let base = simulate::parameters(&Override::parse_all(&self.set))?;
        let library = PostureLibrary::parse(&self.postures_text, Path::new(&self.postures_source))
            .map_err(|source| SensitivityError::PostureFile {
                source_name: self.postures_source.clone(),
                source: Box::new(source),
            })?;
        library
            .set(&self.posture_set)
            .map_err(|source| SimulateError::PostureSet {
                name: self.posture_set.clone(),
                source: Box::new(source),
            })?;
        let mut ranges = Ranges::parse(
            &self.ranges_text,
            Path::new(&self.ranges_source),
            &library,
            &self.posture_set,
        )
        .map_err(|source| SensitivityError::RangesFile {
            source_name: self.ranges_source.clone(),
            source: Box::new(source),
        })?;
        if self.fixed_set {
            ranges = ranges.without_ankle_set();
        }
        if self.samples == 0 {
            return Err(SensitivityError::NoSamples);
        }
        Ok(Study {
            ranges,
            design: self.design,
            samples: self.samples,
            seed: self.seed,
            posture_set: self.posture_set.clone(),
            base,
            library,
            side: Side::Right,
        })
    }
}

/// How a slice file's digest begins: the hash's name (XXH64 of the file's text without
/// its digest; it detects a changed file, it is not a signature).
const DIGEST_PREFIX: &str = "{\"digest\":\"xxh64:";

/// The digest of a slice's text (the file without its digest), as 16 hex digits.
fn digest_of(body: &str) -> String {
    format!("{:016x}", twox_hash::XxHash64::oneshot(0, body.as_bytes()))
}

/// A slice file: one slice's samples with everything the merge needs.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slice {
    /// [`SLICE_KIND`].
    pub kind: String,
    /// The slice number K (1-based).
    pub shard: usize,
    /// The number of slices M.
    pub shards: usize,
    /// The design's rows, every slice together.
    pub rows: usize,
    /// This slice's first row.
    pub first_row: usize,
    /// One past this slice's last row.
    pub end_row: usize,
    /// What the study was computed from.
    pub inputs: StudyInputs,
    /// The runs at the defaults (the same in every slice).
    pub defaults: Vec<DefaultRuns>,
    /// This slice's samples, in row order.
    pub results: Vec<SampleResult>,
}

impl Slice {
    /// The slice file's text: one line of JSON whose first key, `digest`, is
    /// `xxh64:` and the XXH64 of the same line without that key (the slice's own
    /// JSON, `{"kind":…}`), so that [`read`](Self::read) refuses a changed file.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        let body = serde_json::to_string(self)?;
        Ok(format!(
            "{DIGEST_PREFIX}{}\",{}\n",
            digest_of(&body),
            &body[1..]
        ))
    }

    /// Reads a slice file ([`parse`](Self::parse)).
    pub fn read(path: &Path) -> Result<Self, SensitivityError> {
        let text =
            gait_core::input::read_text_bounded(path).map_err(|source| SensitivityError::Read {
                path: path.to_owned(),
                source,
            })?;
        Self::parse(&text, path)
    }

    /// A slice file's text (named `path` in errors): checks its kind and, for the
    /// current kind, its digest.
    pub fn parse(text: &str, path: &Path) -> Result<Self, SensitivityError> {
        let text = text.trim_end();
        let (digest, body) = match text.strip_prefix(DIGEST_PREFIX) {
            Some(rest) => match rest.split_once("\",") {
                Some((digest, after)) => (Some(digest), format!("{{{after}")),
                None => (Some(rest), String::new()),
            },
            None => (None, text.to_owned()),
        };
        if digest.is_some_and(|d| d != digest_of(&body)) {
            return Err(SensitivityError::SliceDigest {
                path: path.to_owned(),
                reason: "its content does not match its digest: the file was changed after gaitkit wrote it",
            });
        }
        let s: Slice =
            serde_json::from_str(&body).map_err(|source| SensitivityError::NotSlice {
                path: path.to_owned(),
                source,
            })?;
        if s.kind != SLICE_KIND && s.kind != SLICE_KIND_V2 && s.kind != SLICE_KIND_V1 {
            return Err(SensitivityError::SliceKind {
                path: path.to_owned(),
                kind: s.kind,
            });
        }
        match digest {
            None if s.kind == SLICE_KIND => Err(SensitivityError::SliceDigest {
                path: path.to_owned(),
                reason: "it has no digest (a slice of this version opens with one)",
            }),
            _ => Ok(s),
        }
    }
}

/// What a run gives: the report, or for a slice its file.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// Every row ran: the report.
    Report(Box<Report>),
    /// One slice ran: its slice file.
    Slice(Box<Slice>),
}

/// Told about a study's progress; every method has a do-nothing default.
pub trait Progress: Sync {
    /// Before anything runs: a warning about the study (e.g. too few samples for
    /// the design's indices, [`Study::too_few_samples`]).
    fn warn(&self, _message: &str) {}
    /// Before the samples: how many will run.
    fn begin(&self, _samples: usize) {}
    /// After each sample (from any worker thread).
    fn sample_done(&self) {}
    /// After the last sample.
    fn end(&self) {}
}

/// A progress that wants nothing.
impl Progress for () {}

/// Runs the study of `options`: the runs at the defaults, then the design's rows
/// (one slice of them with [`StudyOptions::shard`]) on the worker threads.
pub fn run(options: &StudyOptions, progress: &dyn Progress) -> Result<Outcome, SensitivityError> {
    run_with_samples(options, progress).map(|(outcome, _)| outcome)
}

/// [`run`], with the table of the samples that ran (every row, or the slice's) for
/// `--samples-out`.
pub fn run_with_samples(
    options: &StudyOptions,
    progress: &dyn Progress,
) -> Result<(Outcome, SampleTable), SensitivityError> {
    let inputs = StudyInputs::read(options)?;
    let study = inputs.study()?;
    let threads = match options.threads {
        Some(0) => return Err(SensitivityError::NoThreads),
        Some(t) => t,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let shard = options.shard.as_deref().map(ShardSpec::parse).transpose()?;
    if let Some(warning) = study.too_few_samples() {
        progress.warn(&warning);
    }
    let rows = study.row_count();
    let range = shard.map_or(0..rows, |s| s.rows(rows));
    let defaults = study
        .default_runs(threads)
        .map_err(|source| SensitivityError::Defaults { source })?;
    progress.begin(range.len());
    let results = study
        .run_rows(range.clone(), threads, &|| progress.sample_done())
        .map_err(|source| SensitivityError::Threads { source })?;
    progress.end();
    let table = study.sample_table(&results);
    let outcome = match shard {
        Some(s) => Outcome::Slice(Box::new(Slice {
            kind: SLICE_KIND.into(),
            shard: s.k,
            shards: s.m,
            rows,
            first_row: range.start,
            end_row: range.end,
            inputs,
            defaults,
            results,
        })),
        None => Outcome::Report(Box::new(study.summarize(&defaults, &results))),
    };
    Ok((outcome, table))
}

/// Reads the slice files `paths` (all M slices, any order), checks that they belong
/// together, and summarises them into the report of the unsliced run.
pub fn merge_files(paths: &[PathBuf]) -> Result<Report, SensitivityError> {
    merge_files_with_samples(paths).map(|(report, _)| report)
}

/// [`merge_files`], with the table of every sample, in row order.
pub fn merge_files_with_samples(
    paths: &[PathBuf],
) -> Result<(Report, SampleTable), SensitivityError> {
    let slices = paths
        .iter()
        .map(|p| Ok((p.clone(), Slice::read(p)?)))
        .collect::<Result<Vec<_>, SensitivityError>>()?;
    merge_with_samples(slices)
}

/// Checks that `slices` (each with the file it came from) are all the slices of one
/// study, then summarises them.
pub fn merge(slices: Vec<(PathBuf, Slice)>) -> Result<Report, SensitivityError> {
    merge_with_samples(slices).map(|(report, _)| report)
}

/// [`merge`], with the table of every sample, in row order.
pub fn merge_with_samples(
    slices: Vec<(PathBuf, Slice)>,
) -> Result<(Report, SampleTable), SensitivityError> {
    let Some((first_path, first)) = slices.first() else {
        return Err(SensitivityError::NoSlices);
    };
    for (p, s) in &slices[1..] {
        if s.kind != first.kind {
            return Err(SensitivityError::MixedSliceKinds {
                first: first_path.clone(),
                first_kind: first.kind.clone(),
                other: p.clone(),
                other_kind: s.kind.clone(),
            });
        }
        if s.inputs != first.inputs || s.shards != first.shards || s.rows != first.rows {
            return Err(SensitivityError::DifferentStudies {
                first: first_path.clone(),
                other: p.clone(),
            });
        }
        if s.defaults != first.defaults {
            return Err(SensitivityError::DifferentDefaults {
                first: first_path.clone(),
                other: p.clone(),
            });
        }
    }
    let m = first.shards;
    let mut seen = vec![None::<&Path>; m];
    for (p, s) in &slices {
        if s.shard == 0 || s.shard > m {
            return Err(SensitivityError::ShardOutOfRange {
                path: p.clone(),
                shard: s.shard,
                shards: m,
            });
        }
        if let Some(q) = seen[s.shard - 1] {
            return Err(SensitivityError::DuplicateShard {
                first: q.to_owned(),
                other: p.clone(),
                shard: s.shard,
                shards: m,
            });
        }
        let want = slice_rows(s.rows, s.shard, m);
        if !s.results.iter().map(|r| r.sample).eq(want.clone()) {
            return Err(SensitivityError::WrongRows {
                path: p.clone(),
                shard: s.shard,
                shards: m,
                start: want.start,
                end: want.end,
            });
        }
        seen[s.shard - 1] = Some(p);
    }
    let missing: Vec<usize> = seen
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(i, _)| i + 1)
        .collect();
    if !missing.is_empty() {
        return Err(SensitivityError::MissingSlices { missing, shards: m });
    }
    let study = first.inputs.study()?;
    let defaults = first.defaults.clone();
    let results: Vec<SampleResult> = slices.into_iter().flat_map(|(_, s)| s.results).collect();
    Ok((
        study.summarize(&defaults, &results),
        study.sample_table(&results),
    ))
}

impl Study {
    /// [`summarize`] with this study's samples, seed, design and ranges.
    pub fn summarize(&self, defaults: &[DefaultRuns], results: &[SampleResult]) -> Report {
        summarize(
            self.samples,
            self.seed,
            self.design,
            &self.ranges,
            defaults,
            results,
        )
    }
}
