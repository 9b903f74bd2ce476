//! End-to-end test of `gaitkit summary` on the shipped sample: every number in the
//! summary equals the one `gaitkit analyze` or `gaitkit simulate`, run separately on the
//! same inputs, prints (the summary computes nothing a second way; the stance-posture
//! means and sums below are recomputed here from simulate's own output).

use crate::common::{gaitkit, json_of as json, stdout_of};

const LEGS: &str = "data/sample/legs.csv";
const KIN: &str = "data/sample/kinematics.csv";
const STANCE: [&str; 5] = [
    "initial_contact",
    "loading_response",
    "mid_stance",
    "late_stance",
    "preswing",
];
const PROXIMAL: [&str; 6] = [
    "pelvic_retraction",
    "hip_internal_rotation",
    "hip_adduction",
    "hip_extension",
    "pelvic_obliquity",
    "pelvic_anterior_tilt",
];

/// The clinical parameter behind a model variable, and the sign between them.
fn clinic_of(variable: &str) -> (&'static str, f64) {
    match variable {
        "pelvic_retraction" => ("pelvic_retraction", 1.0),
        "hip_internal_rotation" => ("hip_internal_rotation", 1.0),
        "hip_adduction" => ("hip_adduction", 1.0),
        "hip_extension" => ("hip_flexion", -1.0),
        "pelvic_obliquity" => ("pelvis_obliquity", 1.0),
        "pelvic_anterior_tilt" => ("pelvis_tilt", 1.0),
        other => panic!("unexpected variable {other}"),
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn summary_numbers_equal_analyze_and_simulate() {
    let summary = json(&["summary", "--format", "json"]);
    let analyze = json(&[
        "analyze",
        "--legs",
        LEGS,
        "--kinematics",
        KIN,
        "--x",
        "ankle_plantarflexion",
        "--y",
        "pelvic_retraction,hip_internal_rotation,hip_adduction,hip_flexion,pelvis_obliquity,pelvis_tilt",
        "--compare",
        "hip_flexion@stance,knee_flexion@stance",
        "--format",
        "json",
    ]);
    let simulate = json(&["simulate", "--format", "json"]);

    assert_eq!(summary["data"]["synthetic_sample"], true);
    assert_eq!(summary["cohort"], analyze["cohort"]);

    let runs = simulate["runs"].as_array().unwrap();
    let change = |posture: &str, muscle: &str, var: &str| -> f64 {
        runs.iter()
            .find(|r| r["posture"] == posture && r["muscle"] == muscle && r["side"] == "R")
            .unwrap_or_else(|| panic!("no run {posture} {muscle}"))["changes_deg"][var]
            .as_f64()
            .unwrap()
    };

    let rows = summary["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for row in rows {
        let var = row["variable"].as_str().unwrap();
        for m in row["model"].as_array().unwrap() {
            let muscle = m["muscle"].as_str().unwrap();
            let values: Vec<f64> = STANCE.iter().map(|p| change(p, muscle, var)).collect();
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            assert!(
                close(m["stance_mean_deg"].as_f64().unwrap(), mean),
                "{var} {muscle}"
            );
            assert!(close(
                m["crouch_deg"].as_f64().unwrap(),
                change("crouch", muscle, var)
            ));
            assert!(close(
                m["standing_deg"].as_f64().unwrap(),
                change("standing", muscle, var)
            ));
        }
        let (y, sign) = clinic_of(var);
        for c in row["clinic"].as_array().unwrap() {
            let a = analyze["correlations"]
                .as_array()
                .unwrap()
                .iter()
                .find(|a| {
                    a["group"] == c["group"]
                        && a["window"] == c["window"]
                        && a["x"] == "ankle_plantarflexion"
                        && a["y"] == y
                })
                .unwrap_or_else(|| panic!("analyze has no {y} for {c}"));
            assert_eq!(c["n"], a["n"]);
            assert!(
                close(
                    c["rho"].as_f64().unwrap(),
                    sign * a["rho"].as_f64().unwrap()
                ),
                "{var} {c}"
            );
            assert!(close(c["p"].as_f64().unwrap(), a["p"].as_f64().unwrap()));
        }
        // The verdict quotes the stance numbers it is based on.
        let verdict = row["verdict"].as_str().unwrap();
        let stance_h = row["clinic"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["group"] == "hemiplegia" && c["window"] == "stance")
            .unwrap();
        let quoted = format!("rho {:.2}", stance_h["rho"].as_f64().unwrap());
        assert!(verdict.contains(&quoted), "{verdict} lacks {quoted}");
    }

    for a in summary["attenuation"].as_array().unwrap() {
        let muscle = a["muscle"].as_str().unwrap();
        let sum = |posture: &str| {
            PROXIMAL
                .iter()
                .map(|v| change(posture, muscle, v).abs())
                .sum::<f64>()
        };
        assert!(close(
            a["standing_sum_abs_deg"].as_f64().unwrap(),
            sum("standing")
        ));
        assert!(close(
            a["crouch_sum_abs_deg"].as_f64().unwrap(),
            sum("crouch")
        ));
        assert!(close(
            a["crouch_over_standing"].as_f64().unwrap(),
            sum("crouch") / sum("standing")
        ));
    }

    let flexion = summary["flexion"].as_array().unwrap();
    assert_eq!(flexion.len(), 2);
    for f in flexion {
        let a = analyze["comparisons"]
            .as_array()
            .unwrap()
            .iter()
            .find(|a| a["parameter"] == f["parameter"] && a["window"] == f["window"])
            .unwrap();
        for key in ["mean_a", "mean_b", "mean_diff", "p"] {
            assert!(
                close(f[key].as_f64().unwrap(), a[key].as_f64().unwrap()),
                "{key}"
            );
        }
        assert_eq!(f["n_a"], a["n_a"]);
        assert_eq!(f["n_b"], a["n_b"]);
    }
}

#[test]
fn summary_prints_tables_and_markdown() {
    let stdout = stdout_of(gaitkit().args(["summary", "--wide"]));
    let text = String::from_utf8(stdout).unwrap();
    assert!(
        text.contains("SYNTHETIC sample, not patient data"),
        "{text}"
    );
    assert!(text.contains("stance rho"));
    assert!(text.contains("hemiplegia"));
    assert!(text.contains("model: with both muscles this model retracts the pelvis"));
    assert!(text.contains("Conclusions: per group"));
    let markdown = stdout_of(gaitkit().args(["summary", "--format", "markdown"]));
    assert!(String::from_utf8(markdown).unwrap().contains("| variable"));
}

/// `curves --regress-on ankle_plantarflexion@WINDOW` of every proximal curve.
fn regressions(window: &str) -> Vec<serde_json::Value> {
    let x = format!("ankle_plantarflexion@{window}");
    json(&[
        "curves",
        "--legs",
        LEGS,
        "--kinematics",
        KIN,
        "--format",
        "json",
        "--variables",
        "pelvic_retraction,hip_internal_rotation,hip_adduction,hip_flexion,pelvis_obliquity,pelvis_tilt",
        "--regress-on",
        &x,
    ])["regressions"]
        .as_array()
        .unwrap()
        .clone()
}

// The verdicts' SPM{t} regressions are `curves --regress-on`'s, run separately (the
// summary computes nothing a second way; hip_extension = −hip_flexion flips the
// clusters' signs only), and those of pelvic retraction and hip internal rotation
// over stance equal spm1d 0.4.55's `regress` (tests/reference/spm_expected.json,
// key end_to_end.sample.regressions; tolerances of gaitstats::stats::prec). Each
// verdict follows the documented rule (docs/summary.md) from the JSON's own numbers.
#[test]
fn summary_verdicts_rest_on_the_spm_regressions() {
    use gaitstats::stats::prec::{P_ABSOLUTE, P_SMALL, SPM_ENDPOINT_PCT, SPM_P_RELATIVE};
    let summary = json(&["summary", "--format", "json"]);
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(crate::common::root().join("tests/reference/spm_expected.json"))
            .unwrap(),
    )
    .unwrap();
    let spm1d = reference["end_to_end"]["sample"]["regressions"]
        .as_array()
        .unwrap();
    let by_window = [
        ("stance", regressions("stance")),
        ("midstance", regressions("midstance")),
    ];
    let mut checked_spm1d = 0;
    for row in summary["rows"].as_array().unwrap() {
        let var = row["variable"].as_str().unwrap();
        let (y, sign) = clinic_of(var);
        for c in row["clinic"].as_array().unwrap() {
            let spm = &c["spm"];
            let window = c["window"].as_str().unwrap();
            let what = format!("{var} {} {window}", c["group"]);
            assert_eq!(spm["method"], "SPM{t} regression, RFT, α 0.05");
            assert_eq!(spm["x"], format!("ankle_plantarflexion@{window}"));
            assert_eq!(spm["curve"], y);
            assert_eq!(spm["sign"], sign);
            assert_eq!(spm["note"].is_string(), sign < 0.0, "{what}");
            let regs = &by_window.iter().find(|(w, _)| *w == window).unwrap().1;
            let r = regs
                .iter()
                .find(|r| r["group"] == c["group"] && r["variable"] == y)
                .unwrap_or_else(|| panic!("{what}: no regression"));
            assert_eq!(spm["n"], r["n"], "{what}");
            assert_eq!(spm["threshold"], r["spm"]["threshold"], "{what}");
            let got = spm["clusters"].as_array().unwrap();
            let exp = r["spm"]["clusters"].as_array().unwrap();
            assert_eq!(got.len(), exp.len(), "{what}");
            let [w0, w1] = [0, 1].map(|i| spm["window_pct"][i].as_f64().unwrap());
            for (g, e) in got.iter().zip(exp) {
                for k in ["start_pct", "end_pct", "extent_pct", "p"] {
                    assert_eq!(g[k], e[k], "{what}: {k}");
                }
                assert_eq!(
                    g["sign"].as_f64().unwrap(),
                    sign * e["sign"].as_f64().unwrap(),
                    "{what}: sign"
                );
                let (start, end) = (
                    g["start_pct"].as_f64().unwrap(),
                    g["end_pct"].as_f64().unwrap(),
                );
                assert_eq!(g["in_window"], start <= w1 && end >= w0, "{what}");
                // The cluster split at the legs' mean foot off (the regression's).
                let foot_off = r["toe_off_pct"].as_f64().unwrap();
                assert_eq!(spm["stance_pct"][1].as_f64(), Some(foot_off), "{what}");
                let (a, b) = (start.max(0.0), end.min(foot_off));
                if b > a {
                    assert_eq!(g["stance_part_pct"][0].as_f64(), Some(a), "{what}");
                    assert_eq!(g["stance_part_pct"][1].as_f64(), Some(b), "{what}");
                    assert!(close(
                        g["stance_share"].as_f64().unwrap(),
                        (b - a) / foot_off
                    ));
                } else {
                    assert!(g["stance_part_pct"].is_null(), "{what}");
                    assert_eq!(g["stance_share"].as_f64(), Some(0.0), "{what}");
                }
                assert_eq!(g["swing_part_pct"].is_null(), end <= foot_off, "{what}");
            }
            if window == "midstance" {
                assert_eq!((w0, w1), (10.0, 30.0));
            }
            if let Some(s) = spm1d
                .iter()
                .find(|s| s["group"] == c["group"] && s["variable"] == y && window == "stance")
            {
                checked_spm1d += 1;
                assert_eq!(spm["n"], s["n"], "{what}");
                let want = s["clusters"].as_array().unwrap();
                assert_eq!(got.len(), want.len(), "{what}: spm1d clusters {want:?}");
                for (g, w) in got.iter().zip(want) {
                    for (k, wk) in [("start_pct", "start"), ("end_pct", "end")] {
                        let err = (g[k].as_f64().unwrap() - w[wk].as_f64().unwrap()).abs();
                        assert!(err <= SPM_ENDPOINT_PCT, "{what}: {k}");
                    }
                    let (p, wp) = (g["p"].as_f64().unwrap(), w["p"].as_f64().unwrap());
                    if wp < P_SMALL {
                        assert!((p - wp).abs() <= P_ABSOLUTE, "{what}: p {p} vs {wp}");
                    } else {
                        assert!(
                            (p - wp).abs() <= SPM_P_RELATIVE * wp,
                            "{what}: p {p} vs {wp}"
                        );
                    }
                }
            }
        }
        // The verdict: the model's direction against the clusters within stance.
        let verdict = row["verdict"].as_str().unwrap();
        let both = row["model"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["muscle"] == "both")
            .unwrap()["stance_mean_deg"]
            .as_f64()
            .unwrap();
        let direction = if both.abs() < 0.05 {
            0.0
        } else {
            both.signum()
        };
        for c in row["clinic"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["window"] == "stance")
        {
            let g = c["group"].as_str().unwrap();
            let inside: Vec<f64> = c["spm"]["clusters"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|k| !k["stance_part_pct"].is_null())
                .map(|k| k["sign"].as_f64().unwrap())
                .collect();
            let agree = inside.contains(&direction);
            let against = inside.iter().any(|s| *s != direction);
            let n = c["spm"]["n"]
                .as_u64()
                .unwrap()
                .min(c["n"].as_u64().unwrap());
            let word = if n < 5 {
                "too few legs to judge"
            } else if direction == 0.0 {
                if inside.is_empty() {
                    "shows no association within stance"
                } else {
                    "shows an association the model does not predict"
                }
            } else {
                match (agree, against) {
                    (true, false) => "agrees with the model's direction",
                    (false, true) => "contradicts the model's direction",
                    (true, true) => "is mixed",
                    (false, false) => "shows no association within stance",
                }
            };
            let sep = if n < 5 { ": " } else { " " };
            assert!(
                verdict.contains(&format!("{g}{sep}{word} (SPM{{t}} regression, RFT, α 0.05, on ankle_plantarflexion@stance")),
                "{var}: {verdict} lacks {g} {word}"
            );
        }
    }
    assert_eq!(
        checked_spm1d, 4,
        "pelvic retraction and hip rotation, two groups"
    );
}

// The verdicts' model part and the claims table are one evaluation: the summary's
// `claims` are `simulate`'s (run separately on the same default model and posture
// set), and a row's verdict says a claim fails exactly when a criterion of that claim
// on its variable fails.
#[test]
fn summary_verdicts_agree_with_the_claims_table() {
    let summary = json(&["summary", "--format", "json"]);
    let simulate = json(&["simulate", "--format", "json"]);
    assert_eq!(summary["claims"], simulate["claims"]);
    assert!(summary["claims_reason"].is_null());
    let claims = simulate["claims"].as_array().unwrap();
    for row in summary["rows"].as_array().unwrap() {
        let var = row["variable"].as_str().unwrap();
        let verdict = row["verdict"].as_str().unwrap();
        let on = row["model_claims"]["claims"].as_array().unwrap();
        assert!(
            !on.is_empty(),
            "{var}: claims 1 and 2 have criteria on every proximal angle"
        );
        let mut failing = false;
        for c in on {
            let n = c["claim"].as_u64().unwrap();
            let failures = c["failures"].as_array().unwrap();
            let whole = claims.iter().find(|k| k["claim"] == n).unwrap();
            if !failures.is_empty() {
                failing = true;
                assert_eq!(whole["reproduced"], false, "{var}: claim {n}");
                assert!(
                    verdict.contains(&format!("claim {n} ("))
                        && verdict.contains("fails for it in this model"),
                    "{var}: {verdict}"
                );
                // Each failure is one of the claims table's, posture and value alike.
                for f in failures {
                    let posture = f["posture"].as_str().unwrap();
                    assert!(
                        whole["failures"]
                            .as_array()
                            .unwrap()
                            .iter()
                            .any(|t| t.as_str().unwrap().starts_with(posture)),
                        "{var}: {posture} not among claim {n}'s failures"
                    );
                }
            }
        }
        assert_eq!(
            verdict.contains("hold in this model"),
            !failing,
            "{var}: {verdict}"
        );
    }
}

// One conclusion per group on the shipped sample: hemiplegia's associations with
// pelvic retraction and hip internal rotation have the model's direction (the latter
// through swing as well), diplegia's none; without --sensitivity the model's
// uncertainty is said not to be assessed, with it its shares are worded in.
#[test]
fn summary_concludes_per_group() {
    let summary = json(&["summary", "--format", "json"]);
    let c = summary["conclusions"].as_array().unwrap();
    assert_eq!(c.len(), 2);
    assert_eq!(c[0]["group"], "hemiplegia");
    assert_eq!(c[0]["pattern"], "direct_effect");
    assert_eq!(c[1]["group"], "diplegia");
    assert_eq!(c[1]["pattern"], "no_association");
    let text = |i: usize| c[i]["text"].as_str().unwrap().to_owned();
    assert!(text(0).contains("The association with hip_internal_rotation goes on through swing"));
    assert!(text(0).contains("does not confirm the paper's mechanism"));
    assert!(text(1).contains("crouch does not explain the missing association"));
    for (i, conclusion) in c.iter().enumerate() {
        assert_eq!(conclusion["uncertainty_assessed"], false);
        assert!(text(i).contains("The model's uncertainty was not assessed"));
    }
    let hip = summary["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["variable"] == "hip_internal_rotation")
        .unwrap();
    assert_eq!(hip["groups"][0]["agreement"], "agrees");
    assert_eq!(hip["groups"][0]["into_swing"], true);
    assert_eq!(hip["groups"][0]["stance_share"].as_f64(), Some(1.0));

    let sens = crate::common::root().join("crates/gaitkit/tests/golden/inputs/sensitivity.json");
    let with = json(&[
        "summary",
        "--format",
        "json",
        "--sensitivity",
        sens.to_str().unwrap(),
    ]);
    for c in with["conclusions"].as_array().unwrap() {
        assert_eq!(c["uncertainty_assessed"], true);
        let t = c["text"].as_str().unwrap();
        assert!(
            t.contains("Across the model's uncertainty (") && t.contains("12 samples, lhs"),
            "{t}"
        );
        assert!(
            t.contains("The paper's claims hold in 0 % (claim 1)"),
            "{t}"
        );
    }
    // Every format carries them: the tables too.
    let md = String::from_utf8(stdout_of(
        gaitkit().args(["summary", "--format", "markdown"]),
    ))
    .unwrap();
    assert!(md.contains("### Conclusions: per group"));
    assert!(md.contains("| hemiplegia | direct_effect  |"), "{md}");
}
