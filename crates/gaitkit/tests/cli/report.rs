//! End-to-end tests of `gaitkit report`: one self-contained HTML file. The numbers in
//! its tables are checked against the pandas/scipy reference of
//! `tests/reference/analyze_reference.py` (stored in `analyze_expected.json`) on
//! `tests/data/analyze_fixture`; the page is opened in headless Chromium (Debian's
//! `chromium`, installed by `.ci/run`), which must render it with no console error
//! and every figure visible.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::analyze::{expected, KIN, LEGS};
use crate::common::gaitkit;

/// Every figure the report must show.
const FIGURES: [&str; 6] = [
    "fig-flow",
    "fig-scatter",
    "fig-curves-1",
    "fig-sticks-soleus",
    "fig-sticks-gastrocnemius",
    "fig-sticks-both",
];

/// Writes the report on the fixture into `dir/report.html`; returns its text.
fn report_on_fixture(dir: &Path) -> String {
    let out = dir.join("report.html");
    gaitkit()
        .args(["report", "--legs", LEGS, "--kinematics", KIN, "--out"])
        .arg(&out)
        .assert()
        .success()
        // Not a terminal: no progress bar, nothing on stderr.
        .stderr("");
    std::fs::read_to_string(out).unwrap()
}

/// The header cells of the table with id `id`.
fn table_header(html: &str, id: &str) -> Vec<String> {
    let start = html
        .find(&format!("<table id=\"{id}\">"))
        .unwrap_or_else(|| panic!("table {id}"));
    let end = start + html[start..].find("</thead>").unwrap();
    html[start..end]
        .split("<th>")
        .skip(1)
        .map(|c| c[..c.find("</th>").unwrap()].to_owned())
        .collect()
}

/// The column named `name` of table `id`.
fn column(html: &str, id: &str, name: &str) -> usize {
    table_header(html, id)
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("table {id} has no column `{name}`"))
}

/// The cells of the rows of the table with id `id` (simple: the report writes one
/// `<td>` per cell, text escaped, no nesting).
fn table_rows(html: &str, id: &str) -> Vec<Vec<String>> {
    let start = html
        .find(&format!("<table id=\"{id}\">"))
        .unwrap_or_else(|| panic!("table {id}"));
    let end = start + html[start..].find("</table>").unwrap();
    let body = &html[start..end];
    body.split("<tr>")
        .skip(2) // before the header row, the header row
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

#[test]
fn report_is_self_contained_with_every_section_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let html = report_on_fixture(dir.path());
    for id in [
        "cohort",
        "descriptives",
        "correlations",
        "comparisons",
        "curves",
        "model",
        "summary",
    ] {
        assert!(html.contains(&format!("<h2 id=\"{id}\">")), "section {id}");
    }
    for f in FIGURES {
        let at = html
            .find(&format!("<figure class=\"figure\" id=\"{f}\"><svg "))
            .unwrap_or_else(|| panic!("figure {f} with inline SVG"));
        let rest = &html[at..];
        let (svg_end, caption) = (rest.find("</svg>"), rest.find("<figcaption>"));
        assert!(
            svg_end.is_some() && svg_end < caption,
            "{f}: SVG, then its caption"
        );
    }
    // Nothing to fetch: no script, stylesheet link, image or frame source.
    for bad in ["<script", "<link", "<img", "<iframe", " src=", " href="] {
        assert!(!html.contains(bad), "the report contains `{bad}`");
    }
    for t in [
        "table-cohort_flow",
        "table-descriptives_deg",
        "table-correlations",
        "table-comparisons_deg",
        "table-curves",
        "table-changes",
        "table-claims",
        "table-summary",
        "table-summary_clinic",
        "table-summary_spm",
    ] {
        assert!(html.contains(&format!("<table id=\"{t}\">")), "{t}");
    }
}

#[test]
fn report_tables_carry_the_scipy_values() {
    let dir = tempfile::tempdir().unwrap();
    let html = report_on_fixture(dir.path());
    let e = expected();
    // Correlations: group, window, x, y, n, rho (3 decimals) as scipy.stats.spearmanr.
    let rows = table_rows(&html, "table-correlations");
    let col = |name: &str| column(&html, "table-correlations", name);
    let ec = e["unit_leg"]["correlations"].as_array().unwrap();
    assert_eq!(rows.len(), ec.len());
    for (r, c) in rows.iter().zip(ec) {
        assert_eq!(r[col("group")], c["group"].as_str().unwrap());
        assert_eq!(r[col("window")], c["window"].as_str().unwrap());
        assert_eq!(r[col("n")], c["n"].to_string());
        let rho: f64 = r[col("rho")].parse().unwrap();
        assert!(
            (rho - c["rho"].as_f64().unwrap()).abs() <= 0.0005 + 1e-12,
            "{r:?}"
        );
    }
    // Comparisons: Student's t (3 decimals), as scipy.stats.ttest_ind(equal_var=True).
    let rows = table_rows(&html, "table-comparisons_deg");
    let t_col = column(&html, "table-comparisons_deg", "t");
    for c in e["unit_leg"]["comparisons"].as_array().unwrap() {
        let Some(r) = rows.iter().find(|r| {
            r[0] == c["parameter"].as_str().unwrap() && r[1] == c["window"].as_str().unwrap()
        }) else {
            continue; // a comparison the report's analysis skips (absent column)
        };
        if let Some(t) = c["t"].as_f64() {
            let shown: f64 = r[t_col].parse().unwrap();
            assert!((shown - t).abs() <= 0.0005 + 1e-12, "{r:?} vs t {t}");
        }
    }
    // The flow: removed and left per criterion, as pandas counted them.
    // (Row 0 is "(legs in)"; then one row per step: step, criterion, removed, left.)
    let rows = table_rows(&html, "table-cohort_flow");
    for (r, s) in rows
        .iter()
        .skip(1)
        .zip(e["cohort"]["steps"].as_array().unwrap())
    {
        assert_eq!(r[1], s["criterion"].as_str().unwrap());
        assert_eq!(r[2], s["removed_legs"].to_string());
        assert_eq!(r[3], s["legs_left"].to_string());
    }
}

#[test]
fn report_without_arguments_runs_on_the_shipped_sample() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.html");
    gaitkit()
        .args(["report", "--out"])
        .arg(&out)
        .assert()
        .success();
    let html = std::fs::read_to_string(out).unwrap();
    assert!(html.contains("data/sample/legs.csv"));
    assert!(html.contains("SYNTHETIC — NOT PATIENT DATA"));
}

/// Debian's Chromium: `chromium` on PATH (or the `CHROMIUM` variable).
pub fn chromium() -> PathBuf {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return PathBuf::from(p);
    }
    for name in ["chromium", "chromium-browser"] {
        for dir in std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()) {
            let p = dir.join(name);
            if p.is_file() {
                return p;
            }
        }
    }
    panic!(
        "headless Chromium is needed for this test and was not found: install Debian's \
         `chromium` package (`apt-get install -y chromium`; .ci/run does) or set CHROMIUM"
    );
}

/// Opened in headless Chromium, the report renders every figure (an SVG with a
/// non-empty bounding box) and logs no console error. The check runs in a copy of
/// the report with a probe script added, dumped with --dump-dom; the report itself
/// has no script.
#[test]
fn report_renders_in_headless_chromium_with_every_figure_visible() {
    let chromium = chromium();
    let dir = tempfile::tempdir().unwrap();
    let html = report_on_fixture(dir.path());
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
    if (r && r.width > 100 && r.height > 100 && texts > 0) { visible.push(f.id); } else { hidden.push(f.id); }
  });
  var out = document.createElement('pre');
  out.id = 'gaitkit-probe';
  out.textContent = 'PROBE figures=' + figs.length + ' visible=' + visible.join(',') +
    ' hidden=' + hidden.join(',') + ' errors=' + window.__errors.length + ' ' + window.__errors.join(' | ') + ' END';
  document.body.appendChild(out);
});
</script>"#;
    let probed = html.replacen("<head>", &format!("<head>{probe}"), 1);
    assert_ne!(probed, html, "the report has a <head>");
    let page = dir.path().join("probed.html");
    std::fs::write(&page, probed).unwrap();
    let profile = dir.path().join("chromium-profile");
    let out = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            // Any network request fails (and would log a console error).
            "--host-resolver-rules=MAP * ~NOTFOUND",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=10000",
            "--window-size=1280,1024",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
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
    for f in FIGURES {
        let visible = probe
            .split(" visible=")
            .nth(1)
            .and_then(|v| v.split(' ').next())
            .unwrap_or("");
        assert!(
            visible.split(',').any(|x| x == f),
            "{f} not visible: {probe}"
        );
    }
    assert!(probe.contains(" hidden= "), "{probe}");
    assert!(probe.contains(" errors=0 "), "{probe}");
    // Chromium's own log of the page's console (it logs uncaught errors and
    // console.* calls as `:CONSOLE` lines): the report has no script and the probe
    // logs nothing, so any such line is a problem.
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "console messages: {console:?}");
}

#[test]
fn report_of_a_paired_study_has_its_designs_over_the_cycle_and_spm_verdicts() {
    // The shipped paired cohort: the report shows the paired designs' SPM{t} (the
    // numbers of `curves --study`, checked against spm1d in crates/gaitkit/tests/cli/curves.rs), the
    // summary's verdicts name the SPM method, and the curve figure states its
    // orientation (Plug-in Gait's by default, the paper's on request).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report.html");
    gaitkit()
        .args([
            "report",
            "--study",
            "data/studies/orthosis-paired.toml",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let html = std::fs::read_to_string(&out).unwrap();
    let rows = table_rows(&html, "table-spm_designs");
    let curves = crate::common::json_of(&[
        "curves",
        "--study",
        "data/studies/orthosis-paired.toml",
        "--format",
        "json",
    ]);
    let knee = curves["designs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["group"] == "hemiplegia" && d["variable"] == "knee_flexion")
        .unwrap();
    let label = format!(
        "paired by condition, hemiplegia: barefoot − afo / knee_flexion ({})",
        knee["n_pairs"]
    );
    let row = rows
        .iter()
        .find(|r| r[0] == label)
        .unwrap_or_else(|| panic!("no row {label}: {rows:?}"));
    let start = column(&html, "table-spm_designs", "cluster start (% of cycle)");
    assert_eq!(
        row[start],
        format!(
            "{:.1}",
            knee["spm"]["clusters"][0]["start_pct"].as_f64().unwrap()
        )
    );
    // The study asks no comparison between its groups and not the model: no
    // hemiplegia-vs-diplegia curves, no model or summary sections; each design's
    // figure draws both conditions' curves.
    assert!(!html.contains("id=\"fig-curves-1\""));
    for id in ["model", "summary"] {
        assert!(!html.contains(&format!("<h2 id=\"{id}\">")), "section {id}");
    }
    assert!(html.contains("id=\"fig-design-1-1\""));
    assert!(html.contains("id=\"fig-design-1-2\""));
    assert!(html.contains("Gait-cycle curves, paired by condition, hemiplegia: barefoot − afo"));
    assert!(html.contains("barefoot (n = 14) mean ± SEM"));
    assert!(html.contains("Drawn in Plug-in Gait signs"));
    assert!(html.contains("deg, dorsiflexion + (Plug-in Gait)"));
    gaitkit()
        .args([
            "report",
            "--study",
            "data/studies/orthosis-paired.toml",
            "--signs",
            "paper",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(
        html.contains("Drawn in the paper&#39;s signs")
            || html.contains("Drawn in the paper's signs")
    );
    assert!(html.contains("deg, plantarflexion + (paper)"));
}

#[test]
fn report_and_curves_of_a_one_group_paired_study() {
    // data/studies/afo-onegroup.toml: one group (every involved leg), barefoot against
    // AFO; no --groups. The curves are the paired design's only; the SPM{t} rows the
    // shipped synthetic AFO makes degenerate say so in words (the numbers are
    // spm1d's, checked in crates/gaitkit/tests/cli/curves.rs on the same pairs).
    let study = "data/studies/afo-onegroup.toml";
    let j = crate::common::json_of(&["curves", "--study", study, "--format", "json"]);
    assert!(j["group_a"].is_null() && j["group_b"].is_null());
    assert_eq!(j["variables"].as_array().unwrap().len(), 0);
    let designs = j["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 6);
    let by = |v: &str| designs.iter().find(|d| d["variable"] == v).unwrap();
    assert_eq!(by("knee_flexion")["group"], "involved legs");
    assert!(by("knee_flexion")["spm"]["warning"].is_null());
    assert_eq!(
        by("ankle_plantarflexion")["spm"]["warning"]["kind"],
        "degenerate_smoothness"
    );
    assert_eq!(by("hip_flexion")["spm"]["warning"]["kind"], "zero_variance");
    // Both conditions' curves: the afo mean is the barefoot mean plus the mean of the
    // pairs' differences (linearity of the mean; SEMs non-negative).
    let ankle = by("ankle_plantarflexion");
    for i in [0usize, 50, 100] {
        let (a, b) = (
            ankle["mean_a"][i].as_f64().unwrap(),
            ankle["mean_b"][i].as_f64().unwrap(),
        );
        assert!(a.is_finite() && b.is_finite() && a != b, "sample {i}");
        assert!(ankle["sem_a"][i].as_f64().unwrap() >= 0.0);
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report.html");
    gaitkit()
        .args(["report", "--study", study, "--out"])
        .arg(&out)
        .assert()
        .success();
    let html = std::fs::read_to_string(&out).unwrap();
    for id in [
        "cohort",
        "descriptives",
        "correlations",
        "comparisons",
        "curves",
    ] {
        assert!(html.contains(&format!("<h2 id=\"{id}\">")), "section {id}");
    }
    for id in ["model", "summary"] {
        assert!(!html.contains(&format!("<h2 id=\"{id}\">")), "section {id}");
    }
    assert!(html.contains("id=\"fig-design-1-1\""));
    assert!(!html.contains("id=\"fig-curves-1\""));
    // The scatter caption names the study's own variables.
    assert!(html.contains("Ankle plantarflexion against knee flexion and pelvic retraction"));
    let rows = table_rows(&html, "table-spm_designs");
    let note = column(&html, "table-spm_designs", "note");
    let ankle_row = rows
        .iter()
        .find(|r| r[0].contains("ankle_plantarflexion"))
        .unwrap();
    assert!(
        ankle_row[note].starts_with("WARNING: degenerate smoothness"),
        "{}",
        ankle_row[note]
    );
    // --sensitivity needs the model's summary, which this study does not ask for.
    gaitkit()
        .args([
            "report",
            "--study",
            study,
            "--sensitivity",
            "x.json",
            "--out",
        ])
        .arg(&out)
        .assert()
        .failure()
        .stderr(predicates::str::contains("does not ask for the model"));
}
