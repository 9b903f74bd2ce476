//! A batch import: many C3D files (folders searched for `*.c3d`, a lab export's
//! manifest) into one kinematics table, an EMG legs-table fragment and a
//! spatiotemporal table, with every rule the front-ends share: which files, each file
//! once, what an unreadable file does, one condition rule for the tables, each trial of
//! a leg from one file.
//!
//! [`BatchImport`] is the request; [`BatchImport::plan`] resolves it into an
//! [`ImportPlan`] (one [`Job`] per file); [`ImportPlan::import`] reads every file into a
//! [`Batch`] (the files read and those [`Rejected`]); [`Batch::write`] writes the
//! [`Outputs`]. [`BatchImport::import_to`] is all of it in one call.

mod error;
mod manifest;
mod report;

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::capture::Side;
use crate::error::C3dError;
use crate::import::{import_file, legs_emg, write_emg_fragment, FileImport, ImportOptions};
use crate::kinematics::{write_table, NormalisedCycle, TrialKey};
use crate::spatiotemporal::write_spatiotemporal;
use crate::subject::write_legs_start;

pub use error::{BatchError, ChannelSpecError, ConditionError};
pub use manifest::{manifest_jobs, MANIFEST_COLUMNS};
pub use report::{BatchReport, CycleSummary, FileSummary, SideSummary, SkipSummary};

/// What a file that cannot be read does to the batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Unreadable {
    /// It is listed in [`Batch::rejected`] and the other files are imported.
    #[default]
    List,
    /// The import stops with its error ([`BatchError::Read`]).
    Stop,
}

/// A batch import's request: the files, the options every file gets, and the rule for
/// unreadable files.
#[derive(Debug, Clone, Default)]
pub struct BatchImport {
    /// C3D files, or folders searched (recursively, in name order) for `*.c3d`.
    pub inputs: Vec<PathBuf>,
    /// A lab export's manifest ([`manifest_jobs`]), whose rows come after `inputs`.
    pub manifest: Option<PathBuf>,
    /// The options of every file; a manifest row's cells override them for its files.
    pub options: ImportOptions,
    /// What a file that cannot be read does.
    pub unreadable: Unreadable,
}

/// One file to import and its options.
#[derive(Debug, Clone)]
pub struct Job {
    /// The C3D file.
    pub path: PathBuf,
    /// Its options (the batch's, with its manifest row's cells).
    pub options: ImportOptions,
}

/// The files of a batch, each once, in order: the inputs, then the manifest's rows.
#[derive(Debug, Clone)]
pub struct ImportPlan {
    /// One job per file.
    pub jobs: Vec<Job>,
    /// What a file that cannot be read does.
    pub unreadable: Unreadable,
}

/// A file that could not be imported.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Rejected {
    /// The file.
    pub file: PathBuf,
    /// The error and its causes, `: `-joined.
    pub error: String,
}

/// Where a batch's tables go.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outputs {
    /// The kinematics table (CSV, long format, one row per sample).
    pub kinematics: PathBuf,
    /// The EMG legs-table fragment, if wanted.
    pub emg: Option<PathBuf>,
    /// The spatiotemporal parameters of every cycle, if wanted.
    pub spatiotemporal: Option<PathBuf>,
    /// The starting legs table (one row per leg, the subject's measures), if wanted.
    pub legs: Option<PathBuf>,
}

/// The files a batch imported (each with at least one gait cycle among them, every
/// trial of a leg from one file), and those it could not read.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// The files read, in the plan's order.
    pub files: Vec<FileImport>,
    /// The files not read, with the reason.
    pub rejected: Vec<Rejected>,
}

/// The condition rule: a name that is not empty, has no spaces around it and no comma
/// (it is a CSV cell and a list item).
pub fn check_condition(c: &str) -> Result<(), ConditionError> {
    if c.trim().is_empty() || c.trim() != c || c.contains(',') {
        return Err(ConditionError {
            value: c.to_owned(),
        });
    }
    Ok(())
}

/// `R=R_GL,L=L_GL` → [(Right, "R_GL"), (Left, "L_GL")]: the gastrocnemius EMG channel
/// per side (sides `L`/`R`/`left`/`right`, any case; each side at most once).
pub fn parse_emg_channels(spec: &str) -> Result<Vec<(Side, String)>, ChannelSpecError> {
    let mut out: Vec<(Side, String)> = Vec::new();
    for part in spec.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((side, channel)) = part.split_once('=') else {
            return Err(ChannelSpecError::NotSideChannel { part: part.into() });
        };
        let side = match side.trim().to_ascii_uppercase().as_str() {
            "L" | "LEFT" => Side::Left,
            "R" | "RIGHT" => Side::Right,
            other => {
                return Err(ChannelSpecError::BadSide {
                    side: other.into(),
                    part: part.into(),
                })
            }
        };
        if channel.trim().is_empty() {
            return Err(ChannelSpecError::NoChannel { part: part.into() });
        }
        if out.iter().any(|(s, _)| *s == side) {
            return Err(ChannelSpecError::SideTwice {
                side: side.letter(),
            });
        }
        out.push((side, channel.trim().to_owned()));
    }
    if out.is_empty() {
        return Err(ChannelSpecError::Empty);
    }
    Ok(out)
}

/// Appends every `*.c3d` (any case) under `dir` to `out`, recursively, in name order.
///
/// Symlinks are followed, each folder once: a folder reached again through another
/// link is skipped (its files are already listed), and a link back into a folder
/// above it is [`BatchError::Loop`], naming the link and the folder.
pub fn collect_c3d(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), BatchError> {
    let mut seen = std::collections::HashSet::new();
    let mut above = Vec::new();
    walk_c3d(dir, out, &mut seen, &mut above)
}

/// One folder of [`collect_c3d`]: `above` holds the resolved folders from the root
/// down to this one, `seen` every folder walked so far.
fn walk_c3d(
    dir: &Path,
    out: &mut Vec<PathBuf>,
    seen: &mut std::collections::HashSet<PathBuf>,
    above: &mut Vec<PathBuf>,
) -> Result<(), BatchError> {
    let resolved = identity(dir);
    if above.contains(&resolved) {
        return Err(BatchError::Loop {
            link: dir.to_owned(),
            target: resolved,
        });
    }
    if !seen.insert(resolved.clone()) {
        return Ok(());
    }
    above.push(resolved);
    let r = walk_entries(dir, out, seen, above);
    above.pop();
    r
}

fn walk_entries(
    dir: &Path,
    out: &mut Vec<PathBuf>,
    seen: &mut std::collections::HashSet<PathBuf>,
    above: &mut Vec<PathBuf>,
) -> Result<(), BatchError> {
    let dir_err = |source| BatchError::Dir {
        path: dir.to_owned(),
        source,
    };
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(dir_err)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .map_err(dir_err)?;
    entries.sort();
    for p in entries {
        // A stop request ([`gait_core::cancel`], Ctrl-C in Python) between entries:
        // a walk of a large tree ends within one entry's look-up.
        if gait_core::cancel::requested() {
            return Err(BatchError::Cancelled { before: p });
        }
        if p.is_dir() {
            walk_c3d(&p, out, seen, above)?;
        } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")) {
            out.push(p);
        }
    }
    Ok(())
}

/// [`BatchError::NotUtf8`] for the first part of `path` that is not UTF-8, naming the
/// folder that holds it.
fn not_utf8(path: &Path) -> Result<(), BatchError> {
    if path.to_str().is_some() {
        return Ok(());
    }
    let mut folder = PathBuf::new();
    for part in path.components() {
        let name = part.as_os_str();
        if name.to_str().is_none() {
            return Err(BatchError::NotUtf8 {
                folder: if folder.as_os_str().is_empty() {
                    PathBuf::from(".")
                } else {
                    folder
                },
                name: name.to_owned(),
            });
        }
        folder.push(name);
    }
    Ok(())
}

/// What makes two paths the same file: the canonical path (symlinks, `..`), else the
/// path as given when it cannot be resolved.
fn identity(p: &Path) -> PathBuf {
    p.canonicalize().unwrap_or_else(|_| p.to_owned())
}

/// An error and its causes, `: `-joined.
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        s.push_str(": ");
        s.push_str(&x.to_string());
        src = x.source();
    }
    s
}

impl BatchImport {
    /// The files to import: the inputs (folders searched), then the manifest's rows.
    ///
    /// Errors: a folder or manifest that cannot be read, a manifest cell that cannot be
    /// used, no file at all, a file given twice.
    pub fn plan(&self) -> Result<ImportPlan, BatchError> {
        let mut jobs = Vec::new();
        for input in &self.inputs {
            let mut paths = Vec::new();
            if input.is_dir() {
                collect_c3d(input, &mut paths)?;
            } else {
                paths.push(input.clone());
            }
            jobs.extend(paths.into_iter().map(|path| Job {
                path,
                options: self.options.clone(),
            }));
        }
        if let Some(m) = &self.manifest {
            jobs.extend(manifest_jobs(m, &self.options)?);
        }
        if jobs.is_empty() {
            return Err(BatchError::NoFiles {
                inputs: self.inputs.clone(),
            });
        }
        for j in &jobs {
            not_utf8(&j.path)?;
        }
        let mut given: HashMap<PathBuf, &Path> = HashMap::new();
        for j in &jobs {
            if let Some(first) = given.insert(identity(&j.path), &j.path) {
                return Err(BatchError::GivenTwice {
                    path: j.path.clone(),
                    first: first.to_owned(),
                });
            }
        }
        Ok(ImportPlan {
            jobs,
            unreadable: self.unreadable,
        })
    }

    /// Plans and imports ([`ImportPlan::import`]).
    pub fn import(&self) -> Result<Batch, BatchError> {
        self.plan()?.import()
    }

    /// Plans, imports and writes the tables to `outputs`: the CLI's `import-c3d`.
    /// Nothing is written when the import fails.
    ///
    /// An output that is one of the files read (a C3D file, the manifest) or another
    /// output is refused before anything is read ([`BatchError::Output`]).
    pub fn import_to(&self, outputs: &Outputs) -> Result<Batch, BatchError> {
        let plan = self.plan()?;
        gait_core::output::Plan::new()
            .inputs("C3D file", plan.jobs.iter().map(|j| &j.path))
            .inputs("--manifest", self.manifest.iter())
            .output("--out", &outputs.kinematics)
            .maybe_output("--emg-out", outputs.emg.as_ref())
            .maybe_output("--spatiotemporal-out", outputs.spatiotemporal.as_ref())
            .maybe_output("--legs-out", outputs.legs.as_ref())
            .check()?;
        let batch = plan.import().map_err(|e| match e {
            BatchError::NoCycle { files, reasons, .. } => BatchError::NoCycle {
                files,
                destination: Some(outputs.kinematics.clone()),
                reasons,
            },
            e => e,
        })?;
        batch.write(outputs)?;
        Ok(batch)
    }
}

impl ImportPlan {
    /// Imports every file and checks the batch as a whole.
    ///
    /// Errors: with [`Unreadable::Stop`], the first file not read; no file read; some
    /// files with a condition and others without; no gait cycle in any file read (with
    /// every reason); one trial of a leg from two files.
    pub fn import(&self) -> Result<Batch, BatchError> {
        let mut files: Vec<FileImport> = Vec::new();
        let mut rejected = Vec::new();
        for job in &self.jobs {
            // A stop request ([`gait_core::cancel`], Ctrl-C in Python) between files.
            if gait_core::cancel::requested() {
                return Err(BatchError::Cancelled {
                    before: job.path.clone(),
                });
            }
            match import_file(&job.path, &job.options) {
                Ok(f) => files.push(f),
                Err(e) if self.unreadable == Unreadable::Stop => {
                    return Err(BatchError::Read(Box::new(e)))
                }
                Err(e) => rejected.push(Rejected {
                    file: job.path.clone(),
                    error: error_chain(&e),
                }),
            }
        }
        if files.is_empty() {
            return Err(BatchError::NoneImported { rejected });
        }
        // Conditions: every file has one, or none does (one table cannot hold both).
        if let (Some(with), Some(without)) = (
            files.iter().find(|f| f.condition.is_some()),
            files.iter().find(|f| f.condition.is_none()),
        ) {
            return Err(BatchError::MixedConditions {
                with: with.path.clone(),
                condition: with.condition.clone().unwrap_or_default(),
                without: without.path.clone(),
            });
        }
        let batch = Batch { files, rejected };
        if batch.files.iter().all(|f| f.trials().is_empty()) {
            // Nothing to write: a header-only table would pass for an import.
            return Err(BatchError::NoCycle {
                files: self.jobs.len(),
                destination: None,
                reasons: batch.no_cycle_reasons(),
            });
        }
        // Trials must be unique per leg (patient, side, visit, condition): two files
        // with the same name (in two folders) for one leg would give the same trial ids.
        let mut trial_files: HashMap<TrialKey, &Path> = HashMap::new();
        for f in &batch.files {
            for (k, _) in f.trials() {
                if let Some(first) = trial_files.get(&k) {
                    return Err(BatchError::DuplicateTrial {
                        key: Box::new(k),
                        first: first.to_path_buf(),
                        second: f.path.clone(),
                    });
                }
                trial_files.insert(k, &f.path);
            }
        }
        Ok(batch)
    }
}

impl Batch {
    /// The kinematics table's trials, file by file: each cycle a trial.
    pub fn trials(&self) -> Vec<(TrialKey, &NormalisedCycle)> {
        self.files.iter().flat_map(FileImport::trials).collect()
    }

    /// Writes the kinematics table to `out`; `path` names it in errors.
    pub fn write_kinematics<W: Write>(&self, out: W, path: &Path) -> Result<(), C3dError> {
        write_table(out, &self.trials(), path)
    }

    /// Writes the EMG legs-table fragment ([`legs_emg`]) to `out`.
    pub fn write_emg<W: Write>(&self, out: W, path: &Path) -> Result<(), C3dError> {
        write_emg_fragment(out, &legs_emg(&self.files), path)
    }

    /// Writes the spatiotemporal parameters of every cycle to `out`.
    pub fn write_spatiotemporal<W: Write>(&self, out: W, path: &Path) -> Result<(), C3dError> {
        write_spatiotemporal(out, &self.files, path)
    }

    /// Writes the starting legs table ([`write_legs_start`]) to `out`.
    pub fn write_legs<W: Write>(&self, out: W, path: &Path) -> Result<(), C3dError> {
        write_legs_start(out, &self.files, path)
    }

    /// Writes the tables to their files: kinematics, then the EMG fragment, the
    /// spatiotemporal table and the starting legs table.
    pub fn write(&self, outputs: &Outputs) -> Result<(), BatchError> {
        type Writer = fn(&Batch, &mut gait_core::output::AtomicFile, &Path) -> Result<(), C3dError>;
        let tables: [(Option<&PathBuf>, Writer); 4] = [
            (Some(&outputs.kinematics), |b, w, p| {
                b.write_kinematics(w, p)
            }),
            (outputs.emg.as_ref(), |b, w, p| b.write_emg(w, p)),
            (outputs.spatiotemporal.as_ref(), |b, w, p| {
                b.write_spatiotemporal(w, p)
            }),
            (outputs.legs.as_ref(), |b, w, p| b.write_legs(w, p)),
        ];
        for (path, write) in tables {
            let Some(path) = path else { continue };
            let mut f = gait_core::output::AtomicFile::create(path)?;
            write(self, &mut f, path).map_err(|source| BatchError::Write {
                path: path.clone(),
                source: Box::new(source),
            })?;
            f.commit()?;
        }
        Ok(())
    }

    /// Why the files gave no cycle: per file and side, every skipped foot-strike pair
    /// with its reason, or that the side has fewer than two foot strikes; then the
    /// files not read.
    pub fn no_cycle_reasons(&self) -> Vec<String> {
        let mut out = Vec::new();
        for f in &self.files {
            for s in &f.sides {
                let side = s.side.letter();
                if s.skipped.is_empty() {
                    // Every pair of consecutive foot strikes is a cycle or a skip.
                    out.push(format!(
                        "{}: side {side}: fewer than two foot strikes of this side in EVENT",
                        f.path.display()
                    ));
                }
                for k in &s.skipped {
                    out.push(format!(
                        "{}: side {side}: cycle from frame {} to {} skipped: {}",
                        f.path.display(),
                        k.start_frame,
                        k.end_frame,
                        k.reason
                    ));
                }
            }
        }
        for r in &self.rejected {
            out.push(format!("{}: not read: {}", r.file.display(), r.error));
        }
        out
    }

    /// The report of the import: per file and side, the cycles and the skips; the
    /// files not read; the outputs written.
    pub fn report<'a>(&'a self, outputs: &'a Outputs) -> BatchReport<'a> {
        BatchReport::new(self, outputs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_spec() {
        let c = parse_emg_channels("R=R_GL, l=L_GL").unwrap();
        assert_eq!(
            c,
            vec![
                (Side::Right, "R_GL".to_owned()),
                (Side::Left, "L_GL".to_owned())
            ]
        );
        assert!(parse_emg_channels("X=R_GL").is_err());
        assert!(parse_emg_channels("R_GL").is_err());
        assert!(parse_emg_channels("R=A,R=B").is_err());
        assert!(parse_emg_channels(" , ").is_err());
    }

    #[test]
    fn condition_names() {
        assert!(check_condition("afo").is_ok());
        for bad in ["", " afo", "afo ", "a,b"] {
            assert!(check_condition(bad).is_err(), "{bad:?}");
        }
    }
}
