//! End-to-end tests of `gaitkit patient` on the shipped sample (SYNTHETIC — NOT
//! PATIENT DATA): one self-contained HTML page. The GVS/GPS table is checked against
//! the numpy reference of `tests/reference/gait_indices_reference.py` (stored in
//! `gait_indices_expected.json`; the page rounds to 2 decimals, so ±0.005 + 1e-9); the
//! page is opened in headless Chromium (every panel rendered, no console error, no
//! request), and its bad inputs give errors naming what is wrong.

use std::path::Path;
use std::process::Command;

use crate::common::{gaitkit, root};
use crate::report::chromium;

const LEGS: &str = "data/sample/legs.csv";
const KIN: &str = "data/sample/kinematics.csv";
/// The sample's one patient with two visits.
const PATIENT: &str = "S0052";
const VISITS: [&str; 2] = ["2001-02-26", "2002-03-04"];

/// Every figure the page of [`PATIENT`] shows: the nine angles, the ankle kinetics,
/// the MAP.
const FIGURES: [&str; 12] = [
    "panel-pelvis_tilt",
    "panel-pelvis_obliquity",
    "panel-pelvis_rotation",
    "panel-hip_flexion",
    "panel-hip_adduction",
    "panel-hip_rotation",
    "panel-knee_flexion",
    "panel-ankle_dorsiflexion",
    "panel-foot_progression",
    "panel-ankle_moment",
    "panel-ankle_power",
    "fig-map",
];

fn page(dir: &Path, extra: &[&str]) -> String {
    let out = dir.join("patient.html");
    gaitkit()
        .args(["patient", "--legs", LEGS, "--kinematics", KIN, PATIENT])
        .args(extra)
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stderr("");
    std::fs::read_to_string(out).unwrap()
}

/// The cells of the rows of the table with id `id`.
fn table_rows(html: &str, id: &str) -> Vec<Vec<String>> {
    let start = html
        .find(&format!("<table id=\"{id}\">"))
        .unwrap_or_else(|| panic!("table {id}"));
    let end = start + html[start..].find("</table>").unwrap();
    html[start..end]
        .split("<tr>")
        .skip(2)
        .map(|row| {
            row.split("<td")
                .skip(1)
                .map(|c| {
                    let c = &c[c.find('>').unwrap() + 1..];
                    c[..c.find("</td>").unwrap()].to_owned()
                })
                .collect()
        })
        .collect()
}

fn expected() -> serde_json::Value {
    let p = root().join("tests/reference/gait_indices_expected.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn page_is_self_contained_with_every_panel_and_the_numpy_scores() {
    let dir = tempfile::tempdir().unwrap();
    let html = page(dir.path(), &[]);
    for id in ["kinematics", "kinetics", "spatiotemporal", "map"] {
        assert!(html.contains(&format!("<h2 id=\"{id}\">")), "section {id}");
    }
    for f in FIGURES {
        assert!(
            html.contains(&format!("id=\"{f}\"><svg ")),
            "figure {f} with inline SVG"
        );
    }
    for bad in ["<script", "<link", "<img", "<iframe", " src=", " href="] {
        assert!(!html.contains(bad), "the page contains `{bad}`");
    }
    // The normative set is named on the figures (legend, MAP) and the score tables.
    let label = "Schwartz et al. 2008, Free speed";
    assert!(html.contains(&format!("normal ±1 SD ({label})")));
    assert!(html.contains(&format!("normal reference: {label}")));
    assert!(html.contains(&format!("against {label}</caption>")));
    // GVS and GPS of both legs at both visits, as numpy computed them.
    let e = expected();
    let rows = table_rows(&html, "table-gvs");
    assert_eq!(rows.len(), 11, "nine GVS, GPS, overall GPS");
    let vars = e["variables"].as_array().unwrap();
    let mut col = 1;
    for visit in VISITS {
        for side in ["L", "R"] {
            let leg = e["legs"]
                .as_array()
                .unwrap()
                .iter()
                .find(|l| {
                    l["patient_id"] == PATIENT && l["side"] == side && l["visit_date"] == visit
                })
                .unwrap();
            for (i, v) in vars.iter().enumerate() {
                let want = leg["gvs_deg"][v.as_str().unwrap()].as_f64().unwrap();
                let shown: f64 = rows[i][col].parse().unwrap();
                assert!((shown - want).abs() <= 0.005 + 1e-9, "{visit} {side} {v}");
            }
            let shown: f64 = rows[9][col].parse().unwrap();
            assert!((shown - leg["gps_deg"].as_f64().unwrap()).abs() <= 0.005 + 1e-9);
            col += 1;
        }
        let overall = e["visits"]
            .as_array()
            .unwrap()
            .iter()
            .find(|v| v["patient_id"] == PATIENT && v["visit_date"] == visit)
            .unwrap()["overall_gps_deg"]
            .as_f64()
            .unwrap();
        let shown: f64 = rows[10][col - 2].parse().unwrap();
        assert!((shown - overall).abs() <= 0.005 + 1e-9, "{visit} overall");
    }
    // The GPS change against the 1.6° MCID: left, right, overall.
    let change = table_rows(&html, "table-gps-change");
    assert_eq!(change.len(), 3);
    for r in &change {
        let d: f64 = r[5].parse().unwrap();
        let (a, b): (f64, f64) = (r[3].parse().unwrap(), r[4].parse().unwrap());
        assert!((d - (b - a)).abs() <= 0.011, "{r:?}");
        assert_eq!(r[6], "1.6");
        let meaning = if d <= -1.6 {
            "better by at least the MCID"
        } else if d >= 1.6 {
            "worse by at least the MCID"
        } else {
            "within the MCID"
        };
        assert_eq!(r[7], meaning, "{r:?}");
    }
    // Toe-off per leg in the spatiotemporal table; missing panels have a note.
    assert_eq!(table_rows(&html, "table-spatiotemporal").len(), 4);
    assert!(html.contains("Knee varus/valgus: not in the kinematics table"));
    assert!(html.contains("id=\"missing-hip_power\">Hip power: not in the kinematics table"));
}

#[test]
fn one_visit_another_speed_and_a_labs_file_are_named_on_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let html = page(dir.path(), &["--visit", VISITS[1], "--speed", "Fast"]);
    assert!(html.contains("normal ±1 SD (Schwartz et al. 2008, Fast speed)"));
    assert!(
        !html.contains("table-gps-change"),
        "one visit: no change table"
    );
    assert_eq!(table_rows(&html, "table-spatiotemporal").len(), 2);
    // A lab's own file: the shipped rows at one speed under a new name.
    let lab = dir.path().join("lab_controls.csv");
    let text: String =
        std::fs::read_to_string(root().join("crates/gaitstats/data/normative/schwartz2008.csv"))
            .unwrap()
            .lines()
            .enumerate()
            .filter(|(i, l)| *i == 0 || l.starts_with("Slow,"))
            .map(|(_, l)| format!("{}\n", l.replacen("Slow,", "Lab,", 1)))
            .collect();
    std::fs::write(&lab, text).unwrap();
    let html = page(
        dir.path(),
        &["--normative", lab.to_str().unwrap(), "--speed", "Lab"],
    );
    assert!(html.contains("normal ±1 SD (lab_controls.csv, Lab speed)"));
    assert!(html.contains("against lab_controls.csv, Lab speed</caption>"));
}

/// Runs `gaitkit patient` expecting exit 1 and an error containing every `needle`.
fn fails_with(args: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let out = gaitkit()
        .args(["patient", "--legs", LEGS, "--kinematics", KIN])
        .args(args)
        .arg("--out")
        .arg(dir.path().join("p.html"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_input_names_the_patient_visit_condition_or_variable() {
    fails_with(&["NOBODY"], &["patient `NOBODY` is not in the legs table"]);
    fails_with(
        &[PATIENT, "--visit", "2001-01-01"],
        &[
            "--visit 2001-01-01",
            "no visit on that date",
            VISITS[0],
            VISITS[1],
        ],
    );
    fails_with(&[PATIENT, "--visit", "yesterday"], &["--visit yesterday"]);
    fails_with(
        &[PATIENT, "--condition", "barefoot"],
        &["--condition barefoot", "no `condition` column"],
    );
    fails_with(
        &[PATIENT, "--speed", "Jogging"],
        &["--speed Jogging", "VerySlow, Slow, Free, Fast, VeryFast"],
    );
    let dir = tempfile::tempdir().unwrap();
    let lab = dir.path().join("no_hip_adduction.csv");
    let text: String =
        std::fs::read_to_string(root().join("crates/gaitstats/data/normative/schwartz2008.csv"))
            .unwrap()
            .lines()
            .filter(|l| !l.contains(",hip_adduction,"))
            .map(|l| format!("{l}\n"))
            .collect();
    std::fs::write(&lab, text).unwrap();
    fails_with(
        &[PATIENT, "--normative", lab.to_str().unwrap()],
        &["no_hip_adduction.csv", "hip_adduction"],
    );
}

#[test]
fn two_conditions_are_overlaid_with_the_gps_change_against_the_mcid() {
    // The paired sample: every leg barefoot and with an orthosis (afo).
    let (legs, kin) = (
        "data/sample-paired/legs.csv",
        "data/sample-paired/kinematics.csv",
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.html");
    gaitkit()
        .args(["patient", "--legs", legs, "--kinematics", kin, "S0001"])
        .args(["--condition", "barefoot", "--condition", "afo", "--out"])
        .arg(&out)
        .assert()
        .success();
    let html = std::fs::read_to_string(out).unwrap();
    assert!(
        html.contains("2003-11-07 barefoot (dashed)") && html.contains("2003-11-07 afo (solid)")
    );
    let change = table_rows(&html, "table-gps-change");
    assert_eq!(change.len(), 3, "left, right, overall");
    assert_eq!(change[0][0], "2003-11-07 barefoot");
    assert_eq!(change[0][1], "2003-11-07 afo");
    // A condition the patient does not have.
    let run = gaitkit()
        .args(["patient", "--legs", legs, "--kinematics", kin, "S0001"])
        .args(["--condition", "shoes", "--out"])
        .arg(dir.path().join("q.html"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1));
    assert!(
        err.contains("--condition shoes") && err.contains("afo, barefoot"),
        "{err}"
    );
}

#[test]
fn pdf_without_chromium_says_so_after_writing_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.html");
    let run = gaitkit()
        .env_remove("CHROMIUM")
        .env("PATH", dir.path())
        .args([
            "patient",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            PATIENT,
            "--pdf",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(err.contains("headless Chromium was not found"), "{err}");
    assert!(out.is_file(), "the HTML page is written first");
}

#[test]
fn pdf_through_headless_chromium() {
    let chromium = chromium();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.html");
    gaitkit()
        .env("CHROMIUM", &chromium)
        .args([
            "patient",
            "--legs",
            LEGS,
            "--kinematics",
            KIN,
            PATIENT,
            "--pdf",
        ])
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let pdf = std::fs::read(dir.path().join("p.pdf")).unwrap();
    assert!(pdf.starts_with(b"%PDF-"), "a PDF");
    assert!(pdf.len() > 20_000, "{} bytes", pdf.len());
}

/// Opened in headless Chromium, the page renders every panel (an SVG with a non-empty
/// box and text), logs no console error and requests nothing: a copy of the page with
/// a probe script is dumped with --dump-dom (the page itself has no script); a
/// screenshot is written to `target/patient-page.png` to look at.
#[test]
fn page_renders_in_headless_chromium_with_every_panel_visible() {
    let chromium = chromium();
    let dir = tempfile::tempdir().unwrap();
    let html = page(dir.path(), &[]);
    let probe = r#"<script>
window.__errors = [];
window.addEventListener('error', function (e) { window.__errors.push('error: ' + e.message); });
(function () {
  var ce = console.error;
  console.error = function () { window.__errors.push('console.error: ' + Array.prototype.join.call(arguments, ' ')); ce.apply(console, arguments); };
})();
window.addEventListener('load', function () {
  var figs = document.querySelectorAll('figure.figure');
  var visible = [], hidden = [];
  figs.forEach(function (f) {
    var s = f.querySelector('svg');
    var r = s ? s.getBoundingClientRect() : null;
    var texts = s ? s.querySelectorAll('text').length : 0;
    if (r && r.width > 150 && r.height > 90 && texts > 0) { visible.push(f.id); } else { hidden.push(f.id); }
  });
  var requests = performance.getEntriesByType('resource').length;
  var out = document.createElement('pre');
  out.id = 'gaitkit-probe';
  out.textContent = 'PROBE figures=' + figs.length + ' visible=' + visible.join(',') +
    ' hidden=' + hidden.join(',') + ' requests=' + requests + ' errors=' + window.__errors.length + ' ' +
    window.__errors.join(' | ') + ' END';
  document.body.appendChild(out);
});
</script>"#;
    let probed = html.replacen("<head>", &format!("<head>{probe}"), 1);
    assert_ne!(probed, html, "the page has a <head>");
    let page = dir.path().join("probed.html");
    std::fs::write(&page, probed).unwrap();
    let common = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-extensions",
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--enable-logging=stderr",
        "--v=0",
        "--virtual-time-budget=10000",
        "--hide-scrollbars",
    ];
    let out = Command::new(&chromium)
        .args(common)
        .arg("--window-size=1280,1024")
        .arg("--dump-dom")
        .arg(format!(
            "--user-data-dir={}",
            dir.path().join("profile").display()
        ))
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap_or_else(|e| panic!("running {}: {e}", chromium.display()));
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "chromium failed: {log}");
    let at = dom
        .find("<pre id=\"gaitkit-probe\">PROBE ")
        .unwrap_or_else(|| panic!("the probe did not run; chromium stderr:\n{log}"));
    let probe = &dom[at..at + dom[at..].find(" END").unwrap()];
    assert!(
        probe.contains(&format!("figures={}", FIGURES.len())),
        "{probe}"
    );
    let visible = probe
        .split(" visible=")
        .nth(1)
        .and_then(|v| v.split(' ').next())
        .unwrap_or("");
    for f in FIGURES {
        assert!(
            visible.split(',').any(|x| x == f),
            "{f} not visible: {probe}"
        );
    }
    assert!(probe.contains(" hidden= "), "{probe}");
    assert!(probe.contains(" requests=0 "), "{probe}");
    assert!(probe.contains(" errors=0 "), "{probe}");
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "console messages: {console:?}");
    // A screenshot of the page itself, to look at (not compared).
    // Into the build directory (CARGO_TARGET_DIR, else ./target), which a clean clone
    // built elsewhere does not have yet.
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| root().join("target"));
    std::fs::create_dir_all(&target).unwrap();
    let shot = target.join("patient-page.png");
    let plain = dir.path().join("patient.html");
    let status = Command::new(&chromium)
        .args(common)
        .arg("--window-size=1280,3000")
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!(
            "--user-data-dir={}",
            dir.path().join("profile2").display()
        ))
        .arg(format!("file://{}", plain.display()))
        .output()
        .unwrap();
    assert!(status.status.success());
    let png = std::fs::read(&shot)
        .unwrap_or_else(|e| panic!("chromium wrote no screenshot {}: {e}", shot.display()));
    assert!(png.starts_with(b"\x89PNG"), "a PNG screenshot");
}
