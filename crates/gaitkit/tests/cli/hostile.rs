//! Hostile input, surface by surface (docs/safety.md): data text that tries to become
//! markup in the pages (checked in the DOM headless Chromium builds), `--pdf` paths
//! that are not plain file names, outputs over inputs or over each other, reads that
//! never end, folder walks with a symlink loop, and cells a spreadsheet would run.

use std::path::{Path, PathBuf};

use super::common::{failure, gaitkit, root, stdout_of};

/// Strings that are markup if a page writes them unescaped; each carries `pwn` so that
/// an element or attribute made from it can be found in the DOM.
const HOSTILE: [&str; 8] = [
    "bf<script>alert(1)</script>",
    "<iframe src=file:///etc/passwd pwn-attr=1></iframe>",
    "<img src=\"http://127.0.0.1:8765/x\" pwn-attr=\"1\">",
    "\"><pwn-el pwn-attr=\"1\">",
    "' pwn-attr='1",
    "</title><pwn-el>",
    "<svg onload=alert(1) pwn-attr=1>",
    "<!-- <pwn-el> & &amp; -->",
];

/// A CSV cell: quoted, quotes doubled.
fn cell(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

/// Headless Chromium, as `--pdf` finds it; `None` (and the reason printed) when the
/// machine has none.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    let found = ["chromium", "chromium-browser"].iter().find_map(|n| {
        std::env::split_paths(&path)
            .map(|d| d.join(n))
            .find(|p| p.is_file())
    });
    if found.is_none() {
        eprintln!("skipped: no headless Chromium on this machine (chromium on PATH or CHROMIUM)");
    }
    found
}

/// The sample-paired patient S0001 with hostile text in the patient id (`i`-th
/// hostile string), the diagnosis and the condition `afo`; the legs file's name is
/// hostile too. Returns (legs, kinematics, patient id).
fn hostile_patient(dir: &Path, i: usize) -> (PathBuf, PathBuf, String) {
    let id = format!("S{i}{}", HOSTILE[i]);
    let diag = HOSTILE[(i + 1) % HOSTILE.len()];
    let cond = HOSTILE[(i + 2) % HOSTILE.len()];
    let sample = root().join("data/sample-paired");
    let rewrite = |name: &str| {
        let text = std::fs::read_to_string(sample.join(name)).unwrap();
        let mut out = String::new();
        for (k, line) in text.lines().enumerate() {
            if k > 0 && !line.starts_with("S0001,") {
                continue;
            }
            let cells: Vec<String> = line
                .split(',')
                .map(|c| match c {
                    "S0001" if k > 0 => cell(&id),
                    "hemiplegia" if k > 0 => cell(diag),
                    "afo" if k > 0 => cell(cond),
                    c => c.to_owned(),
                })
                .collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    };
    let legs = dir.join(format!("legs {}#?.csv", i));
    std::fs::write(&legs, rewrite("legs.csv")).unwrap();
    let kin = dir.join("kinematics.csv");
    std::fs::write(&kin, rewrite("kinematics.csv")).unwrap();
    (legs, kin, id)
}

/// `dom` (Chromium's serialised DOM) has no element or attribute made from the data:
/// a serialised DOM writes a text's `<` as `&lt;` (but its quotes as they are), and an
/// attribute value's `"` as `&quot;`, so every raw `<` opens a tag, and no tag's name
/// or attribute names may come from the data.
fn assert_inert_dom(dom: &str, what: &str) {
    for tag in dom.split('<').skip(1) {
        // The tag's name and attribute names: its quoted values (where a serialised
        // DOM writes `"` as `&quot;`) left out, since text may stand in them.
        let tag: String = tag.split('"').step_by(2).collect::<Vec<_>>().join("\"\"");
        let tag = tag.split('>').next().unwrap_or("");
        for bad in ["pwn", "onload", "onerror", "script", "iframe", "img "] {
            assert!(!tag.contains(bad), "{what}: `{bad}` in the tag <{tag}>");
        }
    }
    assert!(
        dom.contains("&lt;"),
        "{what}: the hostile text is shown as text"
    );
}

/// What must not be in a page's source: an element or an attribute made from the
/// data (the source escapes quotes too, so a quoted attribute cannot appear in text).
fn assert_inert(dom: &str, what: &str) {
    for bad in [
        "<pwn-el",
        " pwn-attr=\"",
        " pwn-attr='",
        " onload=\"",
        " onerror=\"",
        "<script",
        "<iframe",
        "<img",
    ] {
        assert!(!dom.contains(bad), "{what}: `{bad}` in the DOM");
    }
    assert!(
        dom.contains("&lt;"),
        "{what}: the hostile text is shown as text"
    );
}

/// Every hostile string as patient id, diagnosis and condition, the legs file name
/// hostile too: the page's source and (with Chromium) its DOM hold none of them as
/// markup, and the page carries the Content-Security-Policy.
#[test]
fn patient_page_shows_hostile_text_as_text() {
    let browser = chromium();
    for i in 0..HOSTILE.len() {
        let dir = tempfile::tempdir().unwrap();
        let (legs, kin, id) = hostile_patient(dir.path(), i);
        let page = dir.path().join("page.html");
        stdout_of(
            gaitkit()
                .arg("patient")
                .arg("--legs")
                .arg(&legs)
                .arg("--kinematics")
                .arg(&kin)
                .arg("--out")
                .arg(&page)
                .arg("--")
                .arg(&id),
        );
        let html = std::fs::read_to_string(&page).unwrap();
        assert!(
            html.contains(
                "content=\"default-src 'none'; style-src 'unsafe-inline'; img-src data:\""
            ),
            "the CSP"
        );
        let body = &html[html.find("<body>").unwrap()..];
        assert_inert(body, &format!("source, case {i}"));
        assert!(
            body.contains(&escaped(&id)),
            "case {i}: the id shown as text"
        );
        if let Some(chromium) = &browser {
            let out = std::process::Command::new(chromium)
                .args(["--headless", "--no-sandbox", "--disable-gpu", "--dump-dom"])
                .arg(format!(
                    "--user-data-dir={}",
                    dir.path().join("profile").display()
                ))
                .arg(format!("file://{}", page.display()))
                .output()
                .unwrap();
            let dom = String::from_utf8_lossy(&out.stdout);
            assert!(
                dom.contains("<body>"),
                "Chromium gave a DOM: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let body = &dom[dom.find("<body>").unwrap()..];
            assert_inert_dom(body, &format!("DOM, case {i}"));
        }
    }
}

/// `--out 'rep#1.html' --pdf` prints this page (not the file `rep`), `q?x.html` too.
#[test]
fn pdf_of_a_page_whose_name_is_not_a_plain_url() {
    if chromium().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rep"), "<p>another file</p>").unwrap();
    let sample = root().join("data/sample-paired");
    for name in ["rep#1.html", "q?x.html"] {
        let out = dir.path().join(name);
        stdout_of(
            gaitkit()
                .arg("patient")
                .arg("--legs")
                .arg(sample.join("legs.csv"))
                .arg("--kinematics")
                .arg(sample.join("kinematics.csv"))
                .arg("--out")
                .arg(&out)
                .arg("--pdf")
                .arg("S0001"),
        );
        let pdf = std::fs::metadata(out.with_extension("pdf")).unwrap().len();
        // The one-line file `rep` prints to about 8 kB; the patient page to far more.
        assert!(
            pdf > 40_000,
            "{name}: the PDF has {pdf} bytes: not the page"
        );
    }
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(
        left.iter()
            .all(|n| !n.to_string_lossy().starts_with(".gaitkit")),
        "{left:?}"
    );
}

/// A fresh copy of the shipped sample in a temporary folder.
fn sample_copy(dir: &Path) -> (PathBuf, PathBuf) {
    let legs = dir.join("legs.csv");
    let kin = dir.join("kinematics.csv");
    std::fs::copy(root().join("data/sample/legs.csv"), &legs).unwrap();
    std::fs::copy(root().join("data/sample/kinematics.csv"), &kin).unwrap();
    (legs, kin)
}

/// Every output over an input, through another spelling, a symlink or a hardlink,
/// and two outputs on one file: refused, naming both, the input intact.
#[test]
fn no_output_over_an_input_or_another_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (legs, kin) = sample_copy(d);
    let before = std::fs::read(&legs).unwrap();
    std::os::unix::fs::symlink(&legs, d.join("sym.csv")).unwrap();
    std::fs::hard_link(&legs, d.join("hard.csv")).unwrap();
    let c3d = root().join("tests/data/c3d");
    let trial = std::fs::read_dir(&c3d)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|e| e == "c3d"))
        .unwrap();
    let t = d.join("t");
    std::fs::create_dir(&t).unwrap();
    std::fs::copy(&trial, t.join("capture.c3d")).unwrap();
    let c3d_before = std::fs::read(t.join("capture.c3d")).unwrap();
    let s = |p: &Path| p.display().to_string();
    let l = s(&legs);
    let k = s(&kin);
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "params".into(),
                "--legs".into(),
                l.clone(),
                "--kinematics".into(),
                k.clone(),
                "--out".into(),
                l.clone(),
            ],
            "--legs",
        ),
        (
            vec![
                "params".into(),
                "--legs".into(),
                l.clone(),
                "--kinematics".into(),
                k.clone(),
                "--out".into(),
                s(&d.join(".").join("legs.csv")),
            ],
            "--legs",
        ),
        (
            vec![
                "params".into(),
                "--legs".into(),
                l.clone(),
                "--kinematics".into(),
                k.clone(),
                "--out".into(),
                s(&d.join("sym.csv")),
            ],
            "--legs",
        ),
        (
            vec![
                "params".into(),
                "--legs".into(),
                l.clone(),
                "--kinematics".into(),
                k.clone(),
                "--out".into(),
                s(&d.join("hard.csv")),
            ],
            "through a link",
        ),
        (
            vec![
                "patient".into(),
                "--legs".into(),
                l.clone(),
                "--kinematics".into(),
                k.clone(),
                "--out".into(),
                k.clone(),
                "S0001".into(),
            ],
            "--kinematics",
        ),
        (
            vec![
                "patient".into(),
                "--legs".into(),
                l.clone(),
                "--kinematics".into(),
                k.clone(),
                "--out".into(),
                s(&d.join("same.pdf")),
                "--pdf".into(),
                "S0001".into(),
            ],
            "--pdf",
        ),
        (
            vec![
                "legs".into(),
                "merge".into(),
                "--legs".into(),
                l.clone(),
                "--emg".into(),
                k.clone(),
                "--out".into(),
                s(&d.join("hard.csv")),
            ],
            "--legs",
        ),
        (
            vec![
                "import-c3d".into(),
                s(&t),
                "--out".into(),
                s(&t.join("capture.c3d")),
            ],
            "C3D file",
        ),
        (
            vec![
                "import-c3d".into(),
                s(&t),
                "--out".into(),
                s(&d.join("k.csv")),
                "--spatiotemporal-out".into(),
                s(&d.join("k.csv")),
            ],
            "--spatiotemporal-out",
        ),
        (
            vec![
                "c3d-export".into(),
                s(&t.join("capture.c3d")),
                "--points".into(),
                s(&t.join("capture.c3d")),
            ],
            "FILE",
        ),
        (
            vec![
                "c3d-export".into(),
                s(&t.join("capture.c3d")),
                "--points".into(),
                s(&d.join("p.csv")),
                "--analogs".into(),
                s(&d.join("p.csv")),
            ],
            "--analogs",
        ),
        (
            vec![
                "analyze".into(),
                "--legs".into(),
                l.clone(),
                "--kinematics".into(),
                k.clone(),
                "--format".into(),
                "xlsx".into(),
                "--out".into(),
                s(&d.join("sym.csv")),
            ],
            "--legs",
        ),
    ];
    for (args, names) in &cases {
        let err = failure(gaitkit().args(args));
        assert!(err.contains(names), "{args:?}: {err}");
    }
    assert_eq!(
        std::fs::read(&legs).unwrap(),
        before,
        "the legs table is intact"
    );
    assert_eq!(
        std::fs::read(t.join("capture.c3d")).unwrap(),
        c3d_before,
        "the C3D file is intact"
    );
    assert!(
        !d.join("k.csv").exists() && !d.join("p.csv").exists(),
        "nothing written"
    );
    eprintln!("hostile output cases: {}", cases.len());
}

/// `synth --out DIR` refuses a lab's folder (legs.csv without synth's README) unless
/// `--force`; a folder synth wrote is rewritten.
#[test]
fn synth_refuses_a_lab_folder() {
    let dir = tempfile::tempdir().unwrap();
    let lab = dir.path().join("lab");
    std::fs::create_dir(&lab).unwrap();
    std::fs::write(lab.join("legs.csv"), "patient_id\nP1\n").unwrap();
    let err = failure(gaitkit().arg("synth").arg("--out").arg(&lab));
    assert!(err.contains("--force") && err.contains("legs.csv"), "{err}");
    assert_eq!(
        std::fs::read_to_string(lab.join("legs.csv")).unwrap(),
        "patient_id\nP1\n"
    );
    stdout_of(gaitkit().arg("synth").arg("--out").arg(&lab).arg("--force"));
    stdout_of(gaitkit().arg("synth").arg("--out").arg(&lab));
}

/// Reads that never end: a device as the legs or kinematics table, a symlink loop in
/// a C3D folder.
#[test]
fn reads_are_bounded_and_walks_end() {
    let dir = tempfile::tempdir().unwrap();
    let (legs, kin) = sample_copy(dir.path());
    let err = failure(
        gaitkit()
            .args([
                "--max-input-bytes",
                "1000000",
                "cohort",
                "--legs",
                "/dev/zero",
                "--kinematics",
            ])
            .arg(&kin),
    );
    assert!(
        err.contains("/dev/zero") && err.contains("1000000 bytes"),
        "{err}"
    );
    let err = failure(
        gaitkit()
            .arg("cohort")
            .arg("--legs")
            .arg(&legs)
            .args(["--kinematics", "/dev/zero"]),
    );
    assert!(err.contains("/dev/zero") && err.contains("row 1"), "{err}");

    let t = dir.path().join("loop");
    std::fs::create_dir(&t).unwrap();
    let trial = std::fs::read_dir(root().join("tests/data/c3d"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|e| e == "c3d"))
        .unwrap();
    std::fs::copy(&trial, t.join("a.c3d")).unwrap();
    std::os::unix::fs::symlink("..", t.join("up")).unwrap();
    let err = failure(
        gaitkit()
            .arg("import-c3d")
            .arg(&t)
            .arg("--out")
            .arg(dir.path().join("k.csv")),
    );
    assert!(err.contains("symlink loop") && err.contains("up"), "{err}");
}

/// A patient id a spreadsheet would run is written with a leading `'` in params.csv,
/// and a legs table holding such a quoted id reads back as the id.
#[test]
fn csv_cells_are_spreadsheet_safe() {
    let dir = tempfile::tempdir().unwrap();
    let (legs, kin) = sample_copy(dir.path());
    let id = "=HYPERLINK(\"http://x\",\"y\")";
    for p in [&legs, &kin] {
        let text = std::fs::read_to_string(p)
            .unwrap()
            .replace("S0001,", &format!("{},", cell(id)));
        std::fs::write(p, text).unwrap();
    }
    let out = dir.path().join("params.csv");
    stdout_of(
        gaitkit()
            .arg("params")
            .arg("--legs")
            .arg(&legs)
            .arg("--kinematics")
            .arg(&kin)
            .arg("--out")
            .arg(&out),
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(
        csv.contains("\"'=HYPERLINK(\"\"http://x\"\",\"\"y\"\")\""),
        "quoted in params.csv"
    );
    assert!(
        !csv.lines()
            .any(|l| l.starts_with("\"=") || l.starts_with('=')),
        "no cell runs"
    );
    // Read back: the quoted id is the id (the patient page finds patient `=HYPERLINK…`).
    for p in [&legs, &kin] {
        let text = std::fs::read_to_string(p)
            .unwrap()
            .replace(&cell(id), &cell(&format!("'{id}")));
        std::fs::write(p, text).unwrap();
    }
    let page = dir.path().join("p.html");
    stdout_of(
        gaitkit()
            .arg("patient")
            .arg("--legs")
            .arg(&legs)
            .arg("--kinematics")
            .arg(&kin)
            .arg("--out")
            .arg(&page)
            .arg("--")
            .arg(id),
    );
}

/// The page's escaping of a text (as `gait_pages::html::escape` writes it).
fn escaped(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

/// The page's Content-Security-Policy stops a script that got into it: a script put
/// into a real patient page (as a missed escape would) does not run in Chromium.
#[test]
fn a_script_in_a_page_does_not_run_under_its_policy() {
    let Some(chromium) = chromium() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("p.html");
    stdout_of(
        gaitkit()
            .args(["patient", "--legs", "data/sample/legs.csv"])
            .args([
                "--kinematics",
                "data/sample/kinematics.csv",
                "S0052",
                "--out",
            ])
            .arg(&page),
    );
    let html = std::fs::read_to_string(&page).unwrap();
    let script = "<script>document.body.setAttribute('data-ran','yes')</script>";
    let injected = html.replacen("</body>", &format!("{script}</body>"), 1);
    assert_ne!(html, injected, "the page has a body");
    let page = dir.path().join("injected.html");
    std::fs::write(&page, injected).unwrap();
    let dom = |page: &Path| {
        let out = std::process::Command::new(&chromium)
            .args(["--headless", "--no-sandbox", "--disable-gpu", "--dump-dom"])
            .arg(format!(
                "--user-data-dir={}",
                dir.path().join("profile").display()
            ))
            .arg(format!("file://{}", page.display()))
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let d = dom(&page);
    assert!(d.contains("<body"), "Chromium gave a DOM");
    assert!(!d.contains("data-ran=\"yes\""), "the script ran");
    // The same script without the policy runs: the check can fail.
    let open = std::fs::read_to_string(&page).unwrap().replacen(
        "Content-Security-Policy",
        "X-No-Policy",
        1,
    );
    let bare = dir.path().join("bare.html");
    std::fs::write(&bare, open).unwrap();
    assert!(
        dom(&bare).contains("data-ran=\"yes\""),
        "without the policy it runs"
    );
}
