//! `--pdf` of the HTML pages (`patient`, `report`): the page printed to PDF by
//! headless Chromium with the page's own print stylesheet. Starting a process is an
//! OS action, so it lives in the CLI, once, for every command that prints a page.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context};

/// Headless Chromium: the CHROMIUM variable, or `chromium` / `chromium-browser` on PATH.
fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser"].iter().find_map(|name| {
        std::env::split_paths(&path)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

/// Prints the page `html` to `pdf` (A4, the page's own print stylesheet); the error
/// says the HTML page was written.
pub fn print_pdf(html: &Path, pdf: &Path) -> anyhow::Result<()> {
    let Some(chromium) = find_chromium() else {
        bail!(
            "--pdf: headless Chromium was not found (install Debian's `chromium`, or set \
             CHROMIUM to its path); the HTML page {} was written",
            html.display()
        );
    };
    let abs = std::fs::canonicalize(html).with_context(|| format!("{}", html.display()))?;
    let profile = profile_dir(pdf)?;
    let out = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-extensions",
            "--no-pdf-header-footer",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(format!("file://{}", abs.display()))
        .output()
        .with_context(|| format!("--pdf: running {}", chromium.display()));
    let _ = std::fs::remove_dir_all(&profile);
    let out = out?;
    if !out.status.success() || !pdf.is_file() {
        bail!(
            "--pdf: {} could not print {}: {}",
            chromium.display(),
            html.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(())
}

/// A fresh Chromium profile directory beside the PDF.
fn profile_dir(pdf: &Path) -> anyhow::Result<PathBuf> {
    let dir = pdf
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .join(format!(".gaitkit-chromium-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    Ok(dir)
}
