//! End-to-end tests of `gaitkit plot`: every SVG is parsed with an XML parser
//! (roxmltree) and checked for its series, its axis labels with units, and the numbers
//! printed in it. The expected numbers come from independent sources:
//! - curves, scatter and flow on `tests/data/analyze_fixture`: the pandas/scipy
//!   values of `tests/reference/analyze_reference.py`, stored in
//!   `tests/reference/analyze_expected.json` (scipy.stats.spearmanr, ttest_ind per
//!   sample, the cohort flow recomputed in pandas);
//! - sticks: the recoil times of `gaitkit simulate --format json` (the simulator's
//!   own output contract; the figure must print what the model reported).

use std::path::Path;

use serde_json::Value;

use crate::analyze::{expected, KIN, LEGS};
use crate::common::gaitkit;

/// Group colours of the figures (Okabe–Ito): hemiplegia, diplegia.
pub const HEMI: &str = "#0072B2";
pub const DI: &str = "#D55E00";
/// The significance bar's fill (used for nothing else but the legend swatch).
pub const BAR: &str = "#282828";
/// The SPM{t} curve (figures::curves::SPM_COLOUR, RGB 110, 60, 150).
pub const SPM: &str = "#6E3C96";

/// Runs `gaitkit plot <figure> --out DIR <extra>` and returns the directory.
pub fn plot(figure: &str, extra: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    gaitkit()
        .args(["plot", figure, "--out"])
        .arg(dir.path())
        .args(extra)
        .assert()
        .success();
    dir
}

fn fixture() -> [&'static str; 4] {
    ["--legs", LEGS, "--kinematics", KIN]
}

/// Every `<text>` of an SVG document, trimmed.
pub fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_owned())
        .collect()
}

/// The points of a `<polyline>`.
pub fn points(n: &roxmltree::Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap_or("")
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The p-value as the figures print it (3 decimals, or 3 significant digits below
/// 0.001), parsed back, with the half-unit of its last digit.
fn printed_p(s: &str) -> (f64, f64) {
    let v: f64 = s.parse().unwrap_or_else(|_| panic!("p `{s}`"));
    let tol = if s.contains('e') {
        // d.dde-X: half a unit in the second decimal of the mantissa.
        let exp: i32 = s.split('e').nth(1).unwrap().parse().unwrap();
        0.005 * 10f64.powi(exp)
    } else {
        0.0005
    };
    (v, tol + 1e-12)
}

#[test]
fn scatter_prints_the_scipy_rho_p_and_n_in_every_panel() {
    let dir = plot("scatter", &fixture());
    let svg = read(dir.path(), "scatter.svg");
    let doc = roxmltree::Document::parse(&svg).expect("scatter.svg is XML");
    let t = texts(&doc);
    let e = &expected()["unit_leg"]["correlations"];
    let e = e.as_array().unwrap();
    assert_eq!(e.len(), 8, "the study's eight correlations");
    let stats: Vec<&String> = t.iter().filter(|s| s.starts_with("ρ = ")).collect();
    assert_eq!(stats.len(), 8, "one statistics line per panel: {t:?}");
    let captions: Vec<&String> = t.iter().filter(|s| s.contains(" — ")).collect();
    let mut circles_expected = 0;
    for (i, c) in e.iter().enumerate() {
        // Panels are in the analysis' order: group, window, y.
        let caption = format!(
            "{} — {}",
            c["group"].as_str().unwrap(),
            c["window"].as_str().unwrap()
        );
        assert_eq!(captions[i], &caption);
        let line = stats[i];
        // "ρ = 0.474, p = 0.047, n = 18"
        let parts: Vec<&str> = line.split(", ").collect();
        let rho: f64 = parts[0].trim_start_matches("ρ = ").parse().unwrap();
        let (p, ptol) = printed_p(parts[1].trim_start_matches("p = "));
        let n: u64 = parts[2].trim_start_matches("n = ").parse().unwrap();
        // scipy.stats.spearmanr (analyze_reference.py), printed to 3 decimals.
        let erho = c["rho"].as_f64().unwrap();
        assert!(
            (rho - erho).abs() <= 0.0005 + 1e-12,
            "{caption}: rho {rho} vs {erho}"
        );
        let ep = c["p"].as_f64().unwrap();
        assert!((p - ep).abs() <= ptol, "{caption}: p {p} vs {ep}");
        assert_eq!(n, c["n"].as_u64().unwrap(), "{caption}: n");
        circles_expected += n as usize;
    }
    // One point per leg of each correlation.
    let circles = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .count();
    assert_eq!(circles, circles_expected);
    // Axis labels with units.
    let count = |s: &str| t.iter().filter(|x| x.as_str() == s).count();
    assert_eq!(count("ankle plantarflexion (deg)"), 8);
    assert_eq!(count("pelvic retraction (deg)"), 4);
    assert_eq!(count("hip internal rotation (deg)"), 4);
}

#[test]
fn curves_have_both_groups_the_scipy_stretches_and_toe_off() {
    let dir = plot("curves", &fixture());
    let svg = read(dir.path(), "curves.svg");
    let doc = roxmltree::Document::parse(&svg).expect("curves.svg is XML");
    let t = texts(&doc);
    let e = &expected()["curves"];
    // The six panels, each with its axis labels and units.
    // By default in Plug-in Gait's plotting orientation, stated on each axis.
    for title in [
        "Hip flexion",
        "Knee flexion",
        "Ankle dors/plan",
        "Hip rotation",
        "Pelvic rotation",
        "Foot progression",
    ] {
        assert_eq!(t.iter().filter(|x| *x == title).count(), 1, "{title}");
    }
    assert_eq!(t.iter().filter(|x| *x == "% of gait cycle").count(), 6);
    for y in [
        "deg, flexion + (Plug-in Gait)",
        "deg, dorsiflexion + (Plug-in Gait)",
        "deg, internal + (Plug-in Gait)",
        "deg, internal (protraction) + (Plug-in Gait)",
    ] {
        assert!(t.iter().any(|x| x == y), "y label {y}: {t:?}");
    }
    assert_eq!(
        t.iter()
            .filter(|x| x.starts_with("deg, ") && x.ends_with("(Plug-in Gait)"))
            .count(),
        6
    );
    assert!(
        t.iter().any(|x| x.contains("(Plug-in Gait signs)")),
        "{t:?}"
    );
    // Legend: the groups with their n (the fixture's: 18 and 17 legs).
    let groups = &expected()["cohort"]["groups"];
    for g in ["hemiplegia", "diplegia"] {
        let n = groups[g]["legs"].as_u64().unwrap();
        let label = format!("{g} (n = {n}) mean ± SEM");
        assert!(t.contains(&label), "legend {label}: {t:?}");
    }
    assert!(t
        .iter()
        .any(|x| x == "normal ±1 SD (Schwartz et al. 2008, Free speed)"));
    // The stretches printed under each panel equal scipy's (p < 0.05 per sample).
    let order = [
        "hip_flexion",
        "knee_flexion",
        "ankle_plantarflexion",
        "hip_internal_rotation",
        "pelvic_retraction",
        "foot_progression",
    ];
    let printed: Vec<&String> = t.iter().filter(|x| x.starts_with("p < 0.05")).collect();
    assert_eq!(printed.len(), 6);
    let mut bars = 0;
    for (var, line) in order.iter().zip(&printed) {
        let st = e["variables"][*var]["stretches"].as_array().unwrap();
        bars += st.len();
        let want = if st.is_empty() {
            "nowhere".to_owned()
        } else {
            st.iter()
                .map(|s| {
                    let (a, b) = (s[0].as_f64().unwrap(), s[1].as_f64().unwrap());
                    if a == b {
                        format!("{a:.0} %")
                    } else {
                        format!("{a:.0}–{b:.0} %")
                    }
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        assert_eq!(
            line.as_str(),
            format!("p < 0.05 (Student's t, uncorrected): {want}"),
            "{var}"
        );
    }
    // One dark bar per stretch, plus the legend's swatch.
    let rects = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some(BAR))
        .count();
    assert_eq!(rects, bars + 1);
    // Each group's mean: one 101-point line per panel in the group's colour.
    let lines = |colour: &str, width: &str| -> Vec<Vec<(f64, f64)>> {
        doc.descendants()
            .filter(|n| {
                n.has_tag_name("polyline")
                    && n.attribute("stroke") == Some(colour)
                    && n.attribute("stroke-width") == Some(width)
            })
            .map(|n| points(&n))
            .collect()
    };
    for (g, colour) in [("hemiplegia", HEMI), ("diplegia", DI)] {
        let means: Vec<_> = lines(colour, "2")
            .into_iter()
            .filter(|p| p.len() == 101)
            .collect();
        assert_eq!(means.len(), 6, "{g}: six mean curves");
        // The dashed toe-off line sits at the group's mean toe-off (pandas mean of the
        // legs' foot_off_pct), mapped with the curve's own 0 % and 100 % x.
        let toe = e["toe_off_pct"][g].as_f64().unwrap();
        let dashes = lines(colour, "1");
        for m in &means {
            let (x0, x100) = (m[0].0, m[100].0);
            let x = x0 + toe / 100.0 * (x100 - x0);
            assert!(
                dashes
                    .iter()
                    .any(|d| d.len() == 2 && d[0].0 == d[1].0 && (d[0].0 - x).abs() <= 1.5),
                "{g}: a dashed line at toe-off {toe} % (x ≈ {x})"
            );
        }
    }
}

#[test]
fn flow_boxes_count_what_the_pandas_flow_counts() {
    let dir = plot("flow", &fixture());
    let svg = read(dir.path(), "flow.svg");
    let doc = roxmltree::Document::parse(&svg).expect("flow.svg is XML");
    let t = texts(&doc);
    let c = &expected()["cohort"];
    let start = format!(
        "Start: {} legs, {} patients",
        c["legs_in"].as_u64().unwrap(),
        c["patients_in"].as_u64().unwrap()
    );
    assert!(t.contains(&start), "{start}: {t:?}");
    for s in c["steps"].as_array().unwrap() {
        let removed = format!(
            "{}: removed {} legs",
            s["criterion"].as_str().unwrap(),
            s["removed_legs"].as_u64().unwrap()
        );
        let left = format!("{} legs left", s["legs_left"].as_u64().unwrap());
        assert!(t.contains(&removed), "{removed}: {t:?}");
        assert!(t.contains(&left), "{left}: {t:?}");
    }
    for (g, n) in c["groups"].as_object().unwrap() {
        let text = format!(
            "{g}: {} patients, {} legs",
            n["patients"].as_u64().unwrap(),
            n["legs"].as_u64().unwrap()
        );
        assert!(t.contains(&text), "{text}: {t:?}");
    }
    // A box (outline) per start, step and group.
    let boxes = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("none"))
        .count();
    let steps = c["steps"].as_array().unwrap().len();
    assert_eq!(
        boxes,
        1 + 2 * steps + c["groups"].as_object().unwrap().len()
    );
}

#[test]
fn sticks_draw_every_run_in_three_views_with_the_simulated_recoil_times() {
    let dir = plot("sticks", &[]);
    let out = gaitkit()
        .args(["simulate", "--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let sim: Value = serde_json::from_slice(&out.stdout).unwrap();
    let runs = sim["runs"].as_array().unwrap();
    for muscle in ["soleus", "gastrocnemius", "both"] {
        let svg = read(dir.path(), &format!("sticks-{muscle}.svg"));
        let doc = roxmltree::Document::parse(&svg).expect("sticks SVG is XML");
        let t = texts(&doc);
        assert!(t[0].contains(&format!("{muscle} activated")), "{}", t[0]);
        for h in [
            "lateral (X forward →, Z up)",
            "frontal (Y left →, Z up)",
            "top (Y left ←, X forward up)",
        ] {
            assert!(t.iter().any(|x| x == h), "{h}");
        }
        let mine: Vec<&Value> = runs.iter().filter(|r| r["muscle"] == muscle).collect();
        assert_eq!(mine.len(), 8);
        for r in &mine {
            let label = format!(
                "{}: recoil at {:.3} s",
                r["posture"].as_str().unwrap(),
                r["recoil_time_s"].as_f64().unwrap()
            );
            assert!(r["recoiled"].as_bool().unwrap());
            assert!(t.contains(&label), "{label}: {t:?}");
        }
        // Per cell: 13 bodies + the shoulder line, at the start and at recoil.
        let sticks = |colour: &str| {
            doc.descendants()
                .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(colour))
                .count()
        };
        assert_eq!(sticks("#A0A0A0"), 8 * 3 * 14, "start sticks");
        // Black: end sticks, plus one scale bar per cell.
        assert_eq!(
            sticks("#000000"),
            8 * 3 * 14 + 8 * 3,
            "end sticks and scale bars"
        );
        assert_eq!(t.iter().filter(|x| *x == "0.2 m").count(), 24);
    }
}

#[test]
fn png_on_request_has_the_svg_size() {
    let dir = plot("flow", &["--png"]);
    let svg = read(dir.path(), "flow.svg");
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    let w: u32 = root.attribute("width").unwrap().parse().unwrap();
    let h: u32 = root.attribute("height").unwrap().parse().unwrap();
    let png = std::fs::read(dir.path().join("flow.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&png[12..16], b"IHDR");
    let pw = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let ph = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((pw, ph), (w, h));
}

#[test]
fn bad_input_names_the_file() {
    gaitkit()
        .args([
            "plot",
            "curves",
            "--out",
            "/tmp",
            "--legs",
            "no/such/legs.csv",
        ])
        .args(["--kinematics", KIN])
        .assert()
        .failure()
        .code(1)
        .stderr(predicates::str::contains("no/such/legs.csv"));
    // --legs without --kinematics is a usage error.
    gaitkit()
        .args(["plot", "flow", "--out", "/tmp", "--legs", LEGS])
        .assert()
        .code(2);
}

#[test]
fn curves_draw_the_spm_strip_with_threshold_and_clusters() {
    // Each panel's strip states t* and the clusters of `gaitkit curves` (spm1d's,
    // checked in crates/gaitkit/tests/cli/curves.rs) and draws the 101-sample SPM{t} curve.
    let dir = plot("curves", &fixture());
    let svg = read(dir.path(), "curves.svg");
    let doc = roxmltree::Document::parse(&svg).expect("curves.svg is XML");
    let t = texts(&doc);
    let strips: Vec<&String> = t
        .iter()
        .filter(|x| x.starts_with("SPM{t} ±t* = "))
        .collect();
    assert_eq!(strips.len(), 6, "{t:?}");
    let j = crate::common::json_of(&[
        "curves",
        "--legs",
        LEGS,
        "--kinematics",
        KIN,
        "--format",
        "json",
    ]);
    for (v, line) in j["variables"].as_array().unwrap().iter().zip(&strips) {
        let spm = &v["spm"];
        let head = format!(
            "SPM{{t}} ±t* = {:.2} (RFT)",
            spm["threshold"].as_f64().unwrap()
        );
        assert!(line.starts_with(&head), "{line} vs {head}");
        let clusters = spm["clusters"].as_array().unwrap();
        if clusters.is_empty() {
            assert!(line.ends_with("no cluster"), "{line}");
        }
        for c in clusters {
            let span = format!(
                "{:.0}–{:.0} %",
                c["start_pct"].as_f64().unwrap(),
                c["end_pct"].as_f64().unwrap()
            );
            assert!(line.contains(&span), "{line} lacks {span}");
        }
    }
    let spm_lines = doc
        .descendants()
        .filter(|n| {
            n.has_tag_name("polyline")
                && n.attribute("stroke") == Some(SPM)
                && n.attribute("stroke-width") == Some("2")
        })
        .filter(|n| points(n).len() == 101)
        .count();
    assert_eq!(spm_lines, 6);
    // Without SPM: no strip.
    let mut args = fixture().to_vec();
    args.extend(["--method", "pointwise"]);
    let dir = plot("curves", &args);
    let svg = read(dir.path(), "curves.svg");
    assert!(!svg.contains("SPM{t} ±t*"));
}

/// Pearson's r of two equally long sequences.
fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn curves_signs_paper_flips_exactly_the_variables_plug_in_gait_signs_differently() {
    // The same figure drawn in both orientations. Pixel y is affine in the plotted
    // value, so a curve drawn flipped (ankle: dorsiflexion = −plantarflexion; pelvis:
    // rotation = −retraction) has pixel heights correlated −1 with the other drawing,
    // and one drawn the same way +1 — the group means and the SPM{t} line alike.
    let pig = plot("curves", &fixture());
    let mut args = fixture().to_vec();
    args.extend(["--signs", "paper"]);
    let paper = plot("curves", &args);
    let heights = |dir: &Path, colour: &str| -> Vec<Vec<f64>> {
        let svg = read(dir, "curves.svg");
        let doc = roxmltree::Document::parse(&svg).unwrap();
        doc.descendants()
            .filter(|n| {
                n.has_tag_name("polyline")
                    && n.attribute("stroke") == Some(colour)
                    && n.attribute("stroke-width") == Some("2")
            })
            .map(|n| points(&n))
            .filter(|p| p.len() == 101)
            .map(|p| p.iter().map(|(_, y)| *y).collect())
            .collect()
    };
    let flipped = [false, false, true, false, true, false];
    for colour in [HEMI, DI, SPM] {
        let (a, b) = (heights(pig.path(), colour), heights(paper.path(), colour));
        assert_eq!(a.len(), 6, "{colour}");
        assert_eq!(b.len(), 6, "{colour}");
        for (i, f) in flipped.iter().enumerate() {
            if a[i].iter().all(|y| *y == a[i][0]) {
                // A line pinned to the strip's edge (the fixture's t is far off the
                // strip's scale for hip flexion and pelvic rotation): the same edge
                // unflipped, the other edge flipped.
                assert_eq!(a[i] == b[i], !*f, "panel {i} {colour}");
                continue;
            }
            let r = pearson(&a[i], &b[i]);
            let want = if *f { -1.0 } else { 1.0 };
            // Pixel coordinates are whole pixels: r is ±1 up to the rounding.
            assert!((r - want).abs() < 0.05, "panel {i} {colour}: r {r}");
        }
    }
    let svg = read(paper.path(), "curves.svg");
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let t = texts(&doc);
    for y in [
        "deg, plantarflexion + (paper)",
        "deg, retraction + (paper)",
        "deg, flexion + (paper)",
    ] {
        assert!(t.iter().any(|x| x == y), "y label {y}: {t:?}");
    }
    assert!(t.iter().any(|x| x == "Ankle dorsi-/plantarflexion"));
    assert!(t.iter().any(|x| x.contains("(the paper's signs)")), "{t:?}");
    // A bad value names the option and the choices.
    let out = crate::common::gaitkit()
        .args(["plot", "curves", "--signs", "nexus", "--out"])
        .arg(paper.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--signs") && err.contains("pig") && err.contains("paper"),
        "{err}"
    );
}
