//! Files the Python package writes (figures, pages): through `gait_core::output`, as
//! the CLI's, so that a failing write never leaves half a file or destroys the old one.

use std::path::PathBuf;

use pyo3::prelude::*;

use crate::errors::Fail;

/// Writes `text` to `path` whole (a temporary file beside it, renamed into place).
#[pyfunction]
fn write_text(py: Python<'_>, path: PathBuf, text: &str) -> PyResult<()> {
    gait_core::output::write(&path, text).map_err(|e| {
        Fail::Input {
            message: e.to_string(),
            file: Some(path.display().to_string()),
            row: None,
            column: None,
            value: None,
        }
        .into_py(py)
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(write_text, m)?)?;
    Ok(())
}
