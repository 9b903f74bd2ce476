//! Output safety, in one place for every command and the Python package: no output
//! over an input, no output over another output of the same call, and no half-written
//! file.
//!
//! A call names its inputs and outputs to a [`Plan`]; [`Plan::check`] resolves each
//! (symlinks followed) and refuses an output that is the same file as an input or as
//! another output — the same file by device and inode, so hardlinks count, and by the
//! resolved path for files that do not exist yet. The outputs are then written with
//! [`AtomicFile`] (or [`write()`]): a temporary file beside the target, renamed into
//! place when complete, so a failing run leaves the old file as it was and no half
//! file behind.
//!
//! ```
//! use gait_core::output::{Plan, write};
//!
//! let dir = std::env::temp_dir().join(format!("gait-core-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let legs = dir.join("legs.csv");
//! std::fs::write(&legs, "patient_id\n").unwrap();
//! // An output over the input is refused, naming both.
//! let err = Plan::new().input("--legs", &legs).output("--out", &legs).check().unwrap_err();
//! assert!(err.to_string().contains("--out"));
//! // Another name is fine; the file appears whole.
//! let out = dir.join("params.csv");
//! Plan::new().input("--legs", &legs).output("--out", &out).check().unwrap();
//! write(&out, b"a,b\n").unwrap();
//! assert_eq!(std::fs::read(&out).unwrap(), b"a,b\n");
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Why an output was refused or could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An output is the same file as an input of the same call.
    #[error(
        "{out_role} {out}: this is the input {in_role} {input}{how}; writing it would destroy \
         the input — name another output file"
    )]
    OverInput {
        /// The output's flag or role (`--out`).
        out_role: String,
        /// The output as given.
        out: PathBuf,
        /// The input's flag or role (`--legs`).
        in_role: String,
        /// The input as given.
        input: PathBuf,
        /// How they are the same (` (the same file through a link)`), or empty.
        how: &'static str,
    },
    /// Two outputs of the same call are the same file.
    #[error(
        "{first_role} {first} and {second_role} {second} are the same file{how}: one output \
         would overwrite the other — give each its own file"
    )]
    TwoOutputs {
        /// The first output's flag or role.
        first_role: String,
        /// The first output as given.
        first: PathBuf,
        /// The second output's flag or role.
        second_role: String,
        /// The second output as given.
        second: PathBuf,
        /// How they are the same, or empty.
        how: &'static str,
    },
    /// Writing, renaming or creating the output failed.
    #[error("{path}: {action}: {source}")]
    Io {
        /// The output file.
        path: PathBuf,
        /// What was being done (`writing`, `renaming the temporary file into place`).
        action: &'static str,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
}

/// A file's identity: its device and inode where the platform has them (Unix),
/// otherwise its resolved path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Identity {
    #[cfg(unix)]
    Inode(u64, u64),
    #[cfg(not(unix))]
    Path(PathBuf),
}

/// One named path of a call: its role, as given, its resolved path and, when it
/// exists, its identity.
#[derive(Debug, Clone)]
struct Entry {
    role: String,
    given: PathBuf,
    resolved: PathBuf,
    id: Option<Identity>,
}

impl Entry {
    fn new(role: &str, path: &Path) -> Entry {
        Entry {
            role: role.to_owned(),
            given: path.to_path_buf(),
            resolved: resolve(path),
            id: identity(path),
        }
    }

    /// How `self` and `other` are one file, or `None`.
    fn same(&self, other: &Entry) -> Option<&'static str> {
        if let (Some(a), Some(b)) = (&self.id, &other.id) {
            if a == b {
                return Some(if self.resolved == other.resolved {
                    ""
                } else {
                    " (the same file through a link)"
                });
            }
            return None;
        }
        (self.resolved == other.resolved).then_some("")
    }
}

/// The identity of an existing file (symlinks followed).
fn identity(path: &Path) -> Option<Identity> {
    let meta = fs::metadata(path).ok()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        Some(Identity::Inode(meta.dev(), meta.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        fs::canonicalize(path).ok().map(Identity::Path)
    }
}

/// The path with symlinks followed: the whole path when it exists, else the resolved
/// folder joined with the file's name (a file not written yet), else the path made
/// absolute.
pub fn resolve(path: &Path) -> PathBuf {
    if let Ok(p) = fs::canonicalize(path) {
        return p;
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match (fs::canonicalize(parent), path.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => std::env::current_dir()
            .map(|d| d.join(path))
            .unwrap_or_else(|_| path.to_path_buf()),
    }
}

/// The inputs and outputs of one call, checked together: see the module's doc.
#[derive(Debug, Clone, Default)]
pub struct Plan {
    inputs: Vec<Entry>,
    outputs: Vec<Entry>,
}

impl Plan {
    /// An empty plan.
    pub fn new() -> Plan {
        Plan::default()
    }

    /// Names an input (`role`: its flag, `--legs`); a path that does not exist is
    /// left to its reader to report.
    pub fn input(mut self, role: &str, path: impl AsRef<Path>) -> Plan {
        self.inputs.push(Entry::new(role, path.as_ref()));
        self
    }

    /// Names every path of `paths` as an input of `role`.
    pub fn inputs<P: AsRef<Path>>(
        mut self,
        role: &str,
        paths: impl IntoIterator<Item = P>,
    ) -> Plan {
        for p in paths {
            self.inputs.push(Entry::new(role, p.as_ref()));
        }
        self
    }

    /// Names an output (`role`: its flag, `--out`).
    pub fn output(mut self, role: &str, path: impl AsRef<Path>) -> Plan {
        self.outputs.push(Entry::new(role, path.as_ref()));
        self
    }

    /// Names an output when there is one.
    pub fn maybe_output(self, role: &str, path: Option<impl AsRef<Path>>) -> Plan {
        match path {
            Some(p) => self.output(role, p),
            None => self,
        }
    }

    /// Refuses an output that is an input or another output, naming both.
    pub fn check(&self) -> Result<(), OutputError> {
        for (k, out) in self.outputs.iter().enumerate() {
            for input in &self.inputs {
                if let Some(how) = out.same(input) {
                    return Err(OutputError::OverInput {
                        out_role: out.role.clone(),
                        out: out.given.clone(),
                        in_role: input.role.clone(),
                        input: input.given.clone(),
                        how,
                    });
                }
            }
            for first in &self.outputs[..k] {
                if let Some(how) = first.same(out) {
                    return Err(OutputError::TwoOutputs {
                        first_role: first.role.clone(),
                        first: first.given.clone(),
                        second_role: out.role.clone(),
                        second: out.given.clone(),
                        how,
                    });
                }
            }
        }
        Ok(())
    }
}

/// A counter making temporary names unique within the process.
static SERIAL: AtomicU64 = AtomicU64::new(0);

/// An output being written: a temporary file beside the target (`.NAME.gaitkit-tmp-PID-N`),
/// renamed over the target by [`AtomicFile::commit`]. Dropped without a commit (an
/// error on the way), the temporary file is removed and the target is untouched.
///
/// A target that is a symlink is written where the link points (the link stays). A
/// target that exists and is not a regular file (`/dev/stdout`, a FIFO) is written
/// directly: it cannot be replaced, only fed.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    /// The temporary file, or `None` when the target is written directly.
    temp: Option<PathBuf>,
    file: Option<io::BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `path`.
    pub fn create(path: impl AsRef<Path>) -> Result<AtomicFile, OutputError> {
        let given = path.as_ref();
        // Through a symlink to its file, so that the link is kept.
        let target = match fs::symlink_metadata(given) {
            Ok(m) if m.file_type().is_symlink() => resolve(given),
            _ => given.to_path_buf(),
        };
        if fs::metadata(given).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
            let file = fs::OpenOptions::new()
                .write(true)
                .open(given)
                .map_err(|source| OutputError::Io {
                    path: given.to_path_buf(),
                    action: "opening",
                    source,
                })?;
            return Ok(AtomicFile {
                target: given.to_path_buf(),
                temp: None,
                file: Some(io::BufWriter::with_capacity(1 << 16, file)),
            });
        }
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".to_owned());
        let temp = dir.join(format!(
            ".{name}.gaitkit-tmp-{}-{}",
            std::process::id(),
            SERIAL.fetch_add(1, Ordering::Relaxed)
        ));
        let file = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)
            .map_err(|source| OutputError::Io {
                path: given.to_path_buf(),
                action: "creating its temporary file",
                source,
            })?;
        // An existing file keeps its permissions.
        if let Ok(meta) = fs::metadata(&target) {
            let _ = fs::set_permissions(&temp, meta.permissions());
        }
        Ok(AtomicFile {
            target,
            temp: Some(temp),
            file: Some(io::BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The file being written (the target, not the temporary name).
    pub fn path(&self) -> &Path {
        &self.target
    }

    /// Flushes the file and renames it over the target.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let target = self.target.clone();
        let io_err = |action, source| OutputError::Io {
            path: target.clone(),
            action,
            source,
        };
        let file = self.file.take().expect("an AtomicFile is committed once");
        let temp = self.temp.take();
        let done = (|| {
            let file = file
                .into_inner()
                .map_err(|e| io_err("writing", e.into_error()))?;
            let Some(temp) = &temp else { return Ok(()) };
            file.sync_all().map_err(|e| io_err("writing", e))?;
            drop(file);
            fs::rename(temp, &target)
                .map_err(|e| io_err("renaming the temporary file into place", e))
        })();
        if done.is_err() {
            if let Some(temp) = &temp {
                let _ = fs::remove_file(temp);
            }
        }
        done
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file
            .as_mut()
            .expect("an AtomicFile is written before its commit")
            .write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        match self.file.as_mut() {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            if let Some(temp) = &self.temp {
                let _ = fs::remove_file(temp);
            }
        }
    }
}

/// Writes `bytes` to `path` whole: through a temporary file beside it and a rename.
pub fn write(path: impl AsRef<Path>, bytes: impl AsRef<[u8]>) -> Result<(), OutputError> {
    let mut f = AtomicFile::create(path.as_ref())?;
    f.write_all(bytes.as_ref())
        .map_err(|source| OutputError::Io {
            path: path.as_ref().to_path_buf(),
            action: "writing",
            source,
        })?;
    f.commit()
}

/// Writes `path` whole with `fill` writing into it; an error from `fill` leaves the
/// old file as it was.
pub fn write_with<E>(
    path: impl AsRef<Path>,
    fill: impl FnOnce(&mut AtomicFile) -> Result<(), E>,
) -> Result<(), E>
where
    E: From<OutputError>,
{
    let mut f = AtomicFile::create(path.as_ref())?;
    fill(&mut f)?;
    f.commit()?;
    Ok(())
}
