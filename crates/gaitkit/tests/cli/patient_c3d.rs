//! End-to-end tests of `gaitkit patient` on a lab's own Plug-in Gait trial: the real
//! file `tests/data/c3d/PiG_Motion3_FF.c3d` (kinetics in three of its four cycles) is
//! imported with `import-c3d --out --spatiotemporal-out --legs-out`, and the page is
//! built from the three tables the import wrote. The expected values come from those
//! tables (read here with the csv crate and averaged here) and, for the subject's
//! measures, from the C3D file read with the Python `c3d` package
//! (`tests/reference/c3d_subject_reference.py`, stored in `c3d_subject_expected.json`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::common::{gaitkit, root};

const C3D: &str = "tests/data/c3d/PiG_Motion3_FF.c3d";
const PATIENT: &str = "flatFoot";
const VISIT: &str = "2024-05-01";

/// The tables `import-c3d` writes for [`C3D`], in `dir`.
struct Imported {
    kinematics: PathBuf,
    spatiotemporal: PathBuf,
    legs: PathBuf,
}

fn import(dir: &Path, extra: &[&str]) -> Imported {
    let t = Imported {
        kinematics: dir.join("k1.csv"),
        spatiotemporal: dir.join("st.csv"),
        legs: dir.join("legs.csv"),
    };
    gaitkit()
        .args(["import-c3d", C3D, "--visit-date", VISIT])
        .args(extra)
        .arg("--out")
        .arg(&t.kinematics)
        .arg("--spatiotemporal-out")
        .arg(&t.spatiotemporal)
        .arg("--legs-out")
        .arg(&t.legs)
        .assert()
        .success();
    t
}

/// A CSV file as a header and rows of cells.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_owned).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// The legs table with `age_years` set on every row.
fn with_age(legs: &Path, age: &str, out: &Path) {
    let (header, rows) = read_csv(legs);
    let i = header.iter().position(|h| h == "age_years").unwrap();
    let mut w = csv::Writer::from_path(out).unwrap();
    w.write_record(&header).unwrap();
    for mut r in rows {
        r[i] = age.to_owned();
        w.write_record(&r).unwrap();
    }
    w.flush().unwrap();
}

fn page(t: &Imported, legs: &Path, extra: &[&str]) -> String {
    let out = legs.with_file_name(format!("page{}.html", extra.len()));
    gaitkit()
        .args(["patient", PATIENT, "--legs"])
        .arg(legs)
        .arg("--kinematics")
        .arg(&t.kinematics)
        .args(extra)
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stderr("");
    std::fs::read_to_string(out).unwrap()
}

/// The `<figure>` of panel `id` (from its opening tag to `</figure>`).
fn figure<'a>(html: &'a str, id: &str) -> &'a str {
    let at = html
        .find(&format!("id=\"{id}\"><svg"))
        .unwrap_or_else(|| panic!("panel {id}"));
    let start = html[..at].rfind("<figure").unwrap();
    let end = at + html[at..].find("</figure>").unwrap();
    &html[start..end]
}

/// A 2-point polyline of an SVG: (stroke, (x0, y0), (x1, y1)).
type Segment = (String, (f64, f64), (f64, f64));

/// Every 2-point polyline of an SVG.
fn segments(svg: &str) -> Vec<Segment> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| {
            let attr = |name: &str| {
                let k = p.find(&format!("{name}=\""))? + name.len() + 2;
                Some(p[k..k + p[k..].find('"')?].to_owned())
            };
            let pts: Vec<(f64, f64)> = attr("points")?
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (pts.len() == 2).then(|| (attr("stroke").unwrap_or_default(), pts[0], pts[1]))
        })
        .collect()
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

/// Each leg's mean of each column of the spatiotemporal table over its cycles with a
/// value (what the page must show), computed here from the CSV.
fn spatiotemporal_means(path: &Path) -> BTreeMap<(String, String), f64> {
    let (header, rows) = read_csv(path);
    let mut sums: BTreeMap<(String, String), (f64, usize)> = BTreeMap::new();
    for r in &rows {
        for (h, v) in header.iter().zip(r).skip(7) {
            if let Ok(x) = v.parse::<f64>() {
                let e = sums.entry((r[1].clone(), h.clone())).or_default();
                e.0 += x;
                e.1 += 1;
            }
        }
    }
    sums.into_iter()
        .map(|(k, (s, n))| (k, s / n as f64))
        .collect()
}

/// The legs table `--legs-out` writes has the subject's measures the C3D holds (as the
/// Python `c3d` package reads them), the clinical columns empty, and is read by
/// `cohort`, which names the clinical column the lab must fill.
#[test]
fn legs_out_holds_the_c3d_measures_and_leaves_the_clinic_to_the_lab() {
    let dir = tempfile::tempdir().unwrap();
    let t = import(dir.path(), &[]);
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("tests/reference/c3d_subject_expected.json")).unwrap(),
    )
    .unwrap();
    let want = &reference["files"]["PiG_Motion3_FF.c3d"];
    let (header, rows) = read_csv(&t.legs);
    let legs_columns = [
        "patient_id",
        "side",
        "diagnosis",
        "involved",
        "visit_date",
        "age_years",
        "body_mass_kg",
        "full_gait_analysis",
        "independent_walker",
        "mg_terminal_swing",
        "last_botox_date",
        "last_casting_date",
        "previous_surgery",
        "height_m",
        "leg_length_m",
    ];
    assert_eq!(header, legs_columns);
    assert_eq!(rows.len(), 2, "one row per leg: {rows:?}");
    for (r, side) in rows.iter().zip(["L", "R"]) {
        let cell = |c: &str| r[header.iter().position(|h| h == c).unwrap()].as_str();
        assert_eq!(cell("patient_id"), want["subject"].as_str().unwrap());
        assert_eq!(cell("side"), side);
        assert_eq!(cell("visit_date"), VISIT);
        let num = |c: &str| cell(c).parse::<f64>().unwrap();
        assert_eq!(num("body_mass_kg"), want["body_mass_kg"].as_f64().unwrap());
        assert!((num("height_m") - want["height_m"].as_f64().unwrap()).abs() < 1e-9);
        let leg = want["leg_length_m"][side].as_f64().unwrap();
        assert!((num("leg_length_m") - leg).abs() < 1e-9);
        for clinical in ["diagnosis", "involved", "age_years", "full_gait_analysis"] {
            assert_eq!(cell(clinical), "", "{clinical} is the lab's");
        }
    }
    let out = gaitkit()
        .args(["cohort", "--legs"])
        .arg(&t.legs)
        .arg("--kinematics")
        .arg(&t.kinematics)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("diagnosis is empty for this leg"), "{text}");
}

/// Every kinematic and kinetic column the imported table holds has its panel; the
/// knee's frontal angle finds the normative `knee_varus`; every panel draws the leg's
/// foot off as a line across it, and the opposite foot's events; the spatiotemporal
/// table equals the means of the CSV; `--trials` adds one line per trial.
#[test]
fn the_page_shows_what_the_import_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let t = import(dir.path(), &[]);
    let st = t.spatiotemporal.to_str().unwrap().to_owned();
    let html = page(&t, &t.legs, &["--spatiotemporal", &st]);
    let (header, rows) = read_csv(&t.kinematics);
    // Panels: every lower-limb angle, moment and power column with a value.
    let lower = ["pelvis_", "hip_", "knee_", "ankle_", "foot_"];
    for (i, c) in header.iter().enumerate().skip(6) {
        if !lower.iter().any(|p| c.starts_with(p)) {
            continue;
        }
        let has = rows.iter().any(|r| !r[i].is_empty());
        assert_eq!(
            html.contains(&format!("id=\"panel-{c}\"><svg")),
            has,
            "panel of {c} (values in the table: {has})"
        );
    }
    for c in [
        "hip_moment_sagittal",
        "hip_moment_frontal",
        "hip_moment_transverse",
        "knee_moment_sagittal",
        "knee_moment_frontal",
        "knee_moment_transverse",
        "ankle_moment",
        "hip_power",
        "knee_power",
        "ankle_power",
        "knee_adduction",
        "knee_rotation",
    ] {
        assert!(html.contains(&format!("id=\"panel-{c}\"><svg")), "{c}");
    }
    assert!(!html.contains("not in gaitkit's"), "no stale note");
    // The normal band of knee_adduction is the normative table's knee_varus; the
    // band is drawn (the normal colour, #C8C8C8).
    let knee = figure(&html, "panel-knee_adduction");
    assert!(
        knee.contains("data-normal=\"knee_varus\""),
        "{}",
        &knee[..300]
    );
    assert!(knee.contains("fill=\"#C8C8C8\""));
    assert!(figure(&html, "panel-hip_moment_sagittal").contains("data-normal=\"hip_moment_x\""));
    // Events: the leg's foot off (the kinematics table's mean foot_off_pct) and the
    // opposite foot's off and contact (the spatiotemporal table's means).
    let means = spatiotemporal_means(&t.spatiotemporal);
    let foot_off = |side: &str| {
        let fo: Vec<f64> = rows
            .iter()
            .filter(|r| r[1] == side && r[4] == "0")
            .map(|r| r[5].parse().unwrap())
            .collect();
        fo.iter().sum::<f64>() / fo.len() as f64
    };
    let fig = figure(&html, "panel-knee_flexion");
    let events = format!(
        "L {VISIT}: foot off {:.1}, opposite foot off {:.1}, opposite foot contact {:.1}",
        foot_off("L"),
        means[&("L".to_owned(), "opposite_foot_off_pct".to_owned())],
        means[&("L".to_owned(), "opposite_foot_contact_pct".to_owned())]
    );
    assert!(fig.contains(&events), "{events} in {}", &fig[..400]);
    // The foot off of each leg is one vertical line in its colour across the panel
    // (at least 80 % of the y axis), at its place on the x axis (±1.5 px).
    let segs = segments(fig);
    let x_axis = segs
        .iter()
        .filter(|(s, a, b)| s == "#000000" && a.1 == b.1)
        .max_by(|a, b| (a.2 .0 - a.1 .0).total_cmp(&(b.2 .0 - b.1 .0)))
        .unwrap();
    let y_axis = segs
        .iter()
        .filter(|(s, a, b)| s == "#000000" && a.0 == b.0)
        .max_by(|a, b| (a.2 .1 - a.1 .1).abs().total_cmp(&(b.2 .1 - b.1 .1).abs()))
        .unwrap();
    let height = (y_axis.2 .1 - y_axis.1 .1).abs();
    for (side, colour) in [("L", "#D62728"), ("R", "#008C3C")] {
        let x = x_axis.1 .0 + (x_axis.2 .0 - x_axis.1 .0) * foot_off(side) / 100.0;
        let line = segs.iter().find(|(s, a, b)| {
            s == colour && a.0 == b.0 && (a.0 - x).abs() <= 1.5 && (a.1 - b.1).abs() >= 0.8 * height
        });
        assert!(
            line.is_some(),
            "{side}: a line at x = {x:.1} across {height} px"
        );
    }
    // The spatiotemporal table: each leg's means, as the CSV gives them.
    let st_rows = table_rows(&html, "table-spatiotemporal");
    let columns = [
        (6, "walking_speed_m_s", 2),
        (7, "cadence_steps_per_min", 1),
        (8, "stride_length_m", 3),
        (9, "step_length_m", 3),
        (10, "step_width_m", 3),
        (11, "single_support_s", 2),
        (12, "double_support_s", 2),
        (13, "opposite_foot_off_pct", 1),
        (14, "opposite_foot_contact_pct", 1),
    ];
    assert_eq!(st_rows.len(), 2);
    for (r, side) in st_rows.iter().zip(["L", "R"]) {
        assert_eq!(r[1], side);
        for (i, name, decimals) in columns {
            let want = means[&(side.to_owned(), name.to_owned())];
            let shown: f64 = r[i].parse().unwrap();
            let half = 0.5 * 10f64.powi(-decimals) + 1e-9;
            assert!(
                (shown - want).abs() <= half,
                "{side} {name}: {shown} vs {want}"
            );
        }
    }
    // The patient's measures from the legs table.
    let details = table_rows(&html, "table-patient-details");
    assert_eq!(details[0][3], "74.0");
    assert_eq!(details[0][4], "1.760");
    // --trials: one more line per trial of the leg (each trial's knee flexion is
    // complete, so it is one polyline).
    let trials = page(&t, &t.legs, &["--spatiotemporal", &st, "--trials"]);
    let count = |h: &str| figure(h, "panel-knee_flexion").matches("<polyline").count();
    let n_trials: usize = rows.iter().filter(|r| r[4] == "0").count();
    assert_eq!(count(&trials), count(&html) + n_trials, "{n_trials} trials");
    assert!(trials.contains("thin lines: each trial"));
}

/// The speed is found in any case; an adult (older than the shipped set's 4–17
/// years) gets a visible note, a child none.
#[test]
fn speed_in_any_case_and_an_adult_is_told_the_norm_is_childrens() {
    let dir = tempfile::tempdir().unwrap();
    let t = import(dir.path(), &[]);
    let adult = dir.path().join("adult.csv");
    with_age(&t.legs, "35", &adult);
    for speed in ["slow", "Slow", "SLOW"] {
        let html = page(&t, &adult, &["--speed", speed]);
        assert!(html.contains("Schwartz et al. 2008, Slow speed"), "{speed}");
    }
    let html = page(&t, &adult, &[]);
    let note = &html[html.find("id=\"age-note\"").expect("an age note")..];
    let note = &note[..note.find("</p>").unwrap()];
    assert!(
        note.contains("aged 4–17 years") && note.contains("was 35 years at 2024-05-01"),
        "{note}"
    );
    let child = dir.path().join("child.csv");
    with_age(&t.legs, "10", &child);
    assert!(!page(&t, &child, &[]).contains("id=\"age-note\""));
    let out = gaitkit()
        .args(["patient", PATIENT, "--legs"])
        .arg(&adult)
        .arg("--kinematics")
        .arg(&t.kinematics)
        .args(["--speed", "slowish", "--out"])
        .arg(dir.path().join("x.html"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        err.contains("--speed slowish") && err.contains("VerySlow, Slow, Free"),
        "{err}"
    );
}

/// A condition with markup is escaped in the page's first lines ("Visit shown:").
#[test]
fn the_visits_line_is_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let t = import(dir.path(), &["--condition", "<b>afo</b>"]);
    let html = page(&t, &t.legs, &[]);
    assert!(
        html.contains("Visit shown: 2024-05-01 &lt;b&gt;afo&lt;/b&gt;."),
        "{}",
        &html[..900]
    );
    assert!(!html.contains("<b>afo"));
}

/// A spatiotemporal table without the patient's legs is an error naming it.
#[test]
fn a_spatiotemporal_table_of_other_legs_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let t = import(dir.path(), &[]);
    let other = dir.path().join("other.csv");
    let text = std::fs::read_to_string(&t.spatiotemporal).unwrap();
    std::fs::write(&other, text.replace("flatFoot,", "someone,")).unwrap();
    let out = gaitkit()
        .args(["patient", PATIENT, "--legs"])
        .arg(&t.legs)
        .arg("--kinematics")
        .arg(&t.kinematics)
        .arg("--spatiotemporal")
        .arg(&other)
        .arg("--out")
        .arg(dir.path().join("x.html"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("other.csv") && err.contains("flatFoot L 2024-05-01"),
        "{err}"
    );
}
