//! The package's exceptions and the one place that turns a library error into one.
//!
//! Every error of the libraries becomes a subclass of `GaitkitError`:
//!
//! - `InputError`: a file or DataFrame that cannot be used. `.file` names it (a
//!   DataFrame as `<legs DataFrame>`, `<kinematics DataFrame 2>`…), `.row`, `.column`
//!   and `.value` say where, None when not known. A file's `.row` is the row as a
//!   spreadsheet numbers it (header = row 1); a DataFrame's is the DataFrame's own row
//!   index (from 0).
//! - `StudyError`: a study, criteria, window or analysis setting that is not valid;
//!   `.keyword` names the keyword argument it is about, when it is about one.
//! - `ModelError`: a model parameter, posture or simulation that fails.
//!
//! A keyword argument that the call does not take is a `TypeError` naming it, as
//! Python's own functions raise ([`unknown_keyword`]).
//!
//! Other modules of the crate build a [`Fail`] (from a library error with `?` or
//! `.into()`, or by hand) and hand it back as a `PyErr` with [`Fail::into_py`]; work
//! that takes long runs through [`detached`] or [`crate::cohort::cancellable`].

use std::path::Path;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyTypeError};
use pyo3::prelude::*;

create_exception!(
    _native,
    GaitkitError,
    PyException,
    "Base class of every gaitkit error."
);
create_exception!(
    _native,
    InputError,
    GaitkitError,
    "An input file (or DataFrame) that cannot be used: `.file`, `.row` (a file's as a spreadsheet numbers it, header = 1; a DataFrame's row index from 0), `.column`, `.value` say where (None when not known)."
);
create_exception!(
    _native,
    StudyError,
    GaitkitError,
    "A study, criteria, window or analysis setting that is not valid; `.keyword` names the keyword argument it is about (None when it is about none)."
);
create_exception!(
    _native,
    ModelError,
    GaitkitError,
    "A model parameter, posture or simulation that fails."
);

/// The prefix of the names under which DataFrames are read (`<legs DataFrame>`):
/// their errors count rows as the DataFrame does.
pub(crate) const FRAME_PREFIX: &str = "<";

/// An error before it becomes a Python exception.
#[derive(Debug)]
pub(crate) enum Fail {
    /// An input that cannot be used (`InputError`).
    Input {
        /// The message, as the CLI prints it.
        message: String,
        /// The file (or `<… DataFrame>`).
        file: Option<String>,
        /// The row: a file's spreadsheet row, or a DataFrame's index.
        row: Option<usize>,
        /// The column.
        column: Option<String>,
        /// The value as written.
        value: Option<String>,
    },
    /// A study, criteria or setting that is not valid (`StudyError`).
    Study(String),
    /// A keyword argument's value that is not valid (`StudyError` with `.keyword`).
    Setting {
        /// The message.
        message: String,
        /// The keyword argument.
        keyword: String,
    },
    /// The model (`ModelError`).
    Model(String),
    /// A keyword argument the call does not take (`TypeError`).
    Keyword(String),
}

impl Fail {
    /// A study error about no keyword in particular.
    pub(crate) fn study(message: impl Into<String>) -> Fail {
        Fail::Study(message.into())
    }

    /// A study error about the keyword argument `keyword`.
    pub(crate) fn keyword(keyword: &str, message: impl Into<String>) -> Fail {
        Fail::Setting {
            message: message.into(),
            keyword: keyword.to_owned(),
        }
    }

    /// The Python exception.
    pub(crate) fn into_py(self, py: Python<'_>) -> PyErr {
        // Setting attributes on a fresh exception instance cannot fail.
        match self {
            Fail::Input {
                message,
                file,
                row,
                column,
                value,
            } => {
                let err = InputError::new_err(message);
                let v = err.value(py);
                let _ = v.setattr("file", file);
                let _ = v.setattr("row", row);
                let _ = v.setattr("column", column);
                let _ = v.setattr("value", value);
                err
            }
            Fail::Study(message) => {
                let err = StudyError::new_err(message);
                let _ = err.value(py).setattr("keyword", py.None());
                err
            }
            Fail::Setting { message, keyword } => {
                let err = StudyError::new_err(message);
                let _ = err.value(py).setattr("keyword", keyword);
                err
            }
            Fail::Model(m) => ModelError::new_err(m),
            Fail::Keyword(m) => PyTypeError::new_err(m),
        }
    }
}

/// The message and its causes, as the CLI prints them (`a: b: c`).
pub(crate) fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        let m = x.to_string();
        if !s.contains(&m) {
            s.push_str(": ");
            s.push_str(&m);
        }
        src = x.source();
    }
    s
}

/// An input error that names only its file.
pub(crate) fn file_only(message: String, file: &Path) -> Fail {
    Fail::Input {
        message,
        file: Some(file.display().to_string()),
        row: None,
        column: None,
        value: None,
    }
}

/// A model error with its causes.
pub(crate) fn model_fail(e: &dyn std::error::Error) -> Fail {
    Fail::Model(chain(e))
}

/// A C3D file that cannot be read: an input error naming the file.
pub(crate) fn c3d_fail(e: &gait_c3d::C3dError, file: &Path) -> Fail {
    file_only(chain(e), file)
}

/// An input error at a cell. A DataFrame's (read under a `<…>` name) counts its rows
/// from 0 as the DataFrame does, in `.row` and in the message: the reader's row 2 (the
/// first under the header) is its row 0.
fn input(
    file: &Path,
    row: Option<usize>,
    column: Option<String>,
    value: Option<String>,
    reason: &str,
    message: String,
) -> Fail {
    let name = file.display().to_string();
    if !name.starts_with(FRAME_PREFIX) {
        return Fail::Input {
            message,
            file: Some(name),
            row,
            column,
            value,
        };
    }
    // The DataFrame's header is its column names: a header "row" is about no row.
    let row = row.and_then(|r| r.checked_sub(2));
    let mut message = name.clone();
    if let Some(r) = row {
        message.push_str(&format!(", row {r}"));
    }
    if let Some(c) = &column {
        message.push_str(&format!(", column `{c}`"));
    }
    if let Some(v) = &value {
        message.push_str(&format!(", value {v:?}"));
    }
    message.push_str(": ");
    message.push_str(reason);
    Fail::Input {
        message,
        file: Some(name),
        row,
        column,
        value,
    }
}

impl From<gaitstats::Error> for Fail {
    fn from(e: gaitstats::Error) -> Self {
        let message = chain(&e);
        match e {
            gaitstats::Error::Input {
                path,
                row,
                column,
                value,
                reason,
            } => input(&path, row, column, value, &reason, message),
            gaitstats::Error::Io { path, .. } => file_only(message, &path),
            _ => Fail::study(message),
        }
    }
}

impl From<gait_study::StudyError> for Fail {
    fn from(e: gait_study::StudyError) -> Self {
        use gait_study::StudyError as E;
        match e {
            E::Input(inner) => inner.into(),
            E::Io { ref path, .. } => file_only(chain(&e), path),
            E::Setting { ref setting, .. } => {
                // `adjust='foo'` names the keyword before its value.
                let keyword = setting.split('=').next().unwrap_or(setting).to_owned();
                Fail::keyword(&keyword, chain(&e))
            }
            E::Model(ref inner) => model_fail(inner),
            other => Fail::study(chain(&other)),
        }
    }
}

impl From<gaitstats::analysis::AnalysisError> for Fail {
    fn from(e: gaitstats::analysis::AnalysisError) -> Self {
        Fail::study(chain(&e))
    }
}

impl From<gait_study::CurvesOptionsError> for Fail {
    fn from(e: gait_study::CurvesOptionsError) -> Self {
        use gait_study::CurvesOptionsError as E;
        match e {
            E::Study(inner) => inner.into(),
            E::Value { ref setting, .. } => {
                let keyword = setting.split('=').next().unwrap_or(setting).to_owned();
                Fail::keyword(&keyword, chain(&e))
            }
            other => Fail::study(chain(&other)),
        }
    }
}

impl From<gait_study::summary::SummaryError> for Fail {
    fn from(e: gait_study::summary::SummaryError) -> Self {
        use gait_study::summary::SummaryError as E;
        match e {
            E::Study(inner) => (*inner).into(),
            E::Model(inner) => model_fail(&*inner),
            E::Sweep(inner) => model_fail(&*inner),
            other => model_fail(&other),
        }
    }
}

/// Keyword arguments read into a library's settings (`AnalysisOverrides`,
/// `CurvesOptions`…, serde with `deny_unknown_fields`): an unknown one is a
/// `TypeError` naming it and the ones the call takes; a value of the wrong type a
/// `StudyError` naming its keyword.
pub(crate) fn settings_fail(call: &str, e: &pythonize::PythonizeError) -> Fail {
    let m = e.to_string();
    if let Some(rest) = m.strip_prefix("unknown field `") {
        let name = rest.split('`').next().unwrap_or(rest);
        let known = rest
            .split_once("expected ")
            .map(|(_, k)| k.replace("one of ", ""))
            .unwrap_or_default();
        return unknown_keyword(call, name, &known);
    }
    Fail::study(format!("{call}: {m}"))
}

/// `call() got an unexpected keyword argument 'name'`, as Python says it, and the
/// keywords it takes.
pub(crate) fn unknown_keyword(call: &str, name: &str, known: &str) -> Fail {
    let mut m = format!("{call}() got an unexpected keyword argument '{name}'");
    if !known.is_empty() {
        m.push_str(&format!(" (it takes {known})"));
    }
    Fail::Keyword(m)
}

/// An error when a stop was requested ([`gait_core::cancel`], set by [`detached`] on
/// Ctrl-C): for work between library calls, which the libraries do not poll.
pub(crate) fn stop_requested() -> Result<(), Fail> {
    if gait_core::cancel::requested() {
        return Err(Fail::study("stopped on request"));
    }
    Ok(())
}

/// Runs `work` with the GIL released on a thread of its own, checking for Ctrl-C
/// every 20 ms meanwhile: on Ctrl-C it requests a stop ([`gait_core::cancel`]; the
/// model's integrator, the permutations and the C3D import poll it), waits for `work`
/// to end (within milliseconds of the request) and raises `KeyboardInterrupt`. Work
/// that must be left running runs through [`crate::cohort::cancellable`] instead.
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    work: impl Send + FnOnce() -> Result<T, Fail>,
) -> PyResult<T> {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    let _watch = gait_core::cancel::Watch::start();
    let done = AtomicBool::new(false);
    let mut interrupted: Option<PyErr> = None;
    let out = std::thread::scope(|s| {
        let handle = s.spawn(|| {
            let out = work();
            done.store(true, Ordering::Release);
            out
        });
        loop {
            let finished = py.detach(|| {
                let start = Instant::now();
                while !done.load(Ordering::Acquire) && start.elapsed() < Duration::from_millis(20) {
                    std::thread::sleep(Duration::from_millis(1));
                }
                done.load(Ordering::Acquire)
            });
            if finished {
                break;
            }
            if interrupted.is_none() {
                if let Err(e) = py.check_signals() {
                    interrupted = Some(e);
                    gait_core::cancel::request();
                }
            }
        }
        match handle.join() {
            Ok(out) => out,
            Err(panic) => std::panic::resume_unwind(panic),
        }
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    py.check_signals()?;
    out.map_err(|f| f.into_py(py))
}

/// Registers the exception types on the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("GaitkitError", py.get_type::<GaitkitError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("StudyError", py.get_type::<StudyError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    Ok(())
}
