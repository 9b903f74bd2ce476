//! `--pdf` of the HTML pages (`patient`, `report`): the page printed to PDF by
//! headless Chromium with the page's own print stylesheet. Starting a process is an
//! OS action, so it lives in the CLI, once, for every command that prints a page.
//!
//! The browser sees a copy of the page, `page.html` in a fresh private folder (so
//! nothing beside it can be reached by a relative link and its URL needs no care), on
//! a percent-encoded `file://` URL; JavaScript is off, every host resolves to nothing
//! and every request goes to a closed proxy (no network), and the run ends after
//! [`TIMEOUT`] with an error. The page's Content-Security-Policy already forbids
//! scripts, frames and fetches; these are the second wall. See docs/safety.md.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context};

/// How long Chromium may take to print one page before it is stopped.
pub const TIMEOUT: Duration = Duration::from_secs(120);

/// Headless Chromium: the CHROMIUM variable, or `chromium` / `chromium-browser` on PATH.
pub fn find_chromium() -> Option<PathBuf> {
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

/// The flags that keep the browser offline. Script is off through the page itself:
/// every page gaitkit prints carries its Content-Security-Policy (`default-src
/// 'none'`, so no script runs). Chromium's own switch
/// (`--blink-settings=scriptEnabled=false`) cannot be used: with it headless Chromium
/// writes no PDF at all (Chromium 156 on Debian 12, tried).
pub const LOCKED_DOWN: [&str; 13] = [
    "--headless",
    "--disable-gpu",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--disable-default-apps",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=http://127.0.0.1:9",
    "--proxy-bypass-list=<-loopback>",
    "--no-pdf-header-footer",
];

/// Whether this process runs as root (Chromium's sandbox refuses root: it then runs
/// with `--no-sandbox`, script and network being off in any case).
fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("Uid:"))
                .and_then(|l| l.split_whitespace().nth(1).map(|u| u == "0"))
        })
        .unwrap_or(false)
}

/// `path` as a `file://` URL, every byte outside the unreserved set and `/`
/// percent-encoded (so `#`, `?`, `%` and spaces name the file, not a fragment or a
/// query).
pub fn file_url(path: &Path) -> String {
    let mut url = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            url.push(b as char);
        } else {
            url.push_str(&format!("%{b:02X}"));
        }
    }
    url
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
    let work = private_dir(pdf)?;
    let result = print_in(&chromium, html, pdf, &work);
    let _ = std::fs::remove_dir_all(&work);
    result
}

fn print_in(chromium: &Path, html: &Path, pdf: &Path, work: &Path) -> anyhow::Result<()> {
    let page = work.join("page.html");
    std::fs::copy(html, &page).with_context(|| format!("--pdf: reading {}", html.display()))?;
    let printed = work.join("page.pdf");
    let mut cmd = Command::new(chromium);
    cmd.args(LOCKED_DOWN);
    if is_root() {
        cmd.arg("--no-sandbox");
    }
    let mut child = cmd
        .arg(format!(
            "--user-data-dir={}",
            work.join("profile").display()
        ))
        .arg(format!("--print-to-pdf={}", printed.display()))
        .arg(file_url(
            &std::fs::canonicalize(&page).with_context(|| format!("{}", page.display()))?,
        ))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("--pdf: running {}", chromium.display()))?;
    // Stderr drained on a thread, so a chatty browser cannot block on a full pipe.
    let mut err_pipe = child.stderr.take();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(p) = err_pipe.as_mut() {
            let _ = std::io::Read::read_to_string(p, &mut s);
        }
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            bail!(
                "--pdf: {} did not print {} within {} s and was stopped; the HTML page was \
                 written",
                chromium.display(),
                html.display(),
                TIMEOUT.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stderr = reader.join().unwrap_or_default();
    let failed = stderr
        .lines()
        .find(|l| l.contains("Page load failed") || l.contains("ERR_"));
    if !status.success() || !printed.is_file() || failed.is_some() {
        bail!(
            "--pdf: {} could not print {}: {}",
            chromium.display(),
            html.display(),
            failed
                .unwrap_or(stderr.trim())
                .chars()
                .take(400)
                .collect::<String>()
        );
    }
    gait_core::output::write(
        pdf,
        std::fs::read(&printed).with_context(|| format!("--pdf: {}", printed.display()))?,
    )?;
    Ok(())
}

/// A fresh private folder beside the PDF, for the page's copy, the printed PDF and the
/// browser's profile.
fn private_dir(pdf: &Path) -> anyhow::Result<PathBuf> {
    let dir = pdf
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .join(format!(".gaitkit-chromium-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    Ok(dir)
}
