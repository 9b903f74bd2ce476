//! Ingest and cohort: every criterion at its boundary, and every bad-input case of
//! docs/specification/data-and-stats.md with the file, row and column its error must name.
//!
//! The fixture `tests/data/cohort_small` (written by its `make_fixture.py`) puts each
//! leg at one boundary; its comments say which.

use std::path::{Path, PathBuf};

use gaitstats::{
    Cohort, Column, Criteria, Error, Kinematics, LegsTable, ParamTable, Parameter, Window,
};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/cohort_small")
        .join(name)
}

fn load(criteria: &Criteria) -> Cohort {
    let legs = LegsTable::read(&fixture("legs.csv")).unwrap();
    let kin = Kinematics::read(&[fixture("kinematics.csv")]).unwrap();
    Cohort::apply(&legs, &kin, criteria).unwrap()
}

fn reason_of(cohort: &Cohort, patient: &str, side: &str) -> Option<String> {
    cohort
        .report()
        .removed
        .iter()
        .find(|r| r.patient_id == patient && r.side.letter() == side)
        .map(|r| r.reason.clone())
}

fn is_in(cohort: &Cohort, patient: &str, side: &str) -> bool {
    cohort
        .included()
        .iter()
        .any(|i| i.key.patient_id == patient && i.key.side.letter() == side)
}

#[test]
fn plantarflexion_at_initial_contact_4_9_is_out_5_0_is_in() {
    let c = load(&Criteria::default());
    let r = reason_of(&c, "H2", "L").unwrap();
    assert!(
        r.starts_with("pf_at_initial_contact: plantarflexion at initial contact 4.90 deg < 5 deg"),
        "{r}"
    );
    // H3 R: trials at 4.8 and 5.2 average to 5.0.
    assert!(is_in(&c, "H3", "R"));
}

#[test]
fn botox_exactly_six_months_before_stays_one_day_later_is_out() {
    let c = load(&Criteria::default());
    assert!(
        is_in(&c, "D2", "L"),
        "2004-12-15 is exactly 6 months before 2005-06-15"
    );
    let r = reason_of(&c, "D2", "R").unwrap();
    assert!(r.starts_with("botox_6_months: "), "{r}");
}

#[test]
fn month_end_clamping_and_treatment_after_the_visit() {
    let c = load(&Criteria::default());
    // Visit 2005-08-31, injection 2005-02-28: 2005-08-31 − 6 months clamps to 2005-02-28.
    assert!(is_in(&c, "D6", "R"));
    // Botox on 2005-09-01, after the visit on 2005-08-01: does not exclude.
    assert!(is_in(&c, "D5", "R"));
}

#[test]
fn a_leg_failing_two_criteria_is_counted_once_under_the_first() {
    let c = load(&Criteria::default());
    let r = reason_of(&c, "D3", "R").unwrap();
    assert!(r.starts_with("casting_12_months: "), "{r}");
    let steps = &c.report().steps;
    let casting = steps
        .iter()
        .find(|s| s.criterion == "casting_12_months")
        .unwrap();
    let surgery = steps
        .iter()
        .find(|s| s.criterion == "previous_surgery")
        .unwrap();
    assert_eq!(casting.removed_legs, 1);
    assert_eq!(surgery.removed_legs, 1, "only D3 L, not D3 R again");
    assert_eq!(
        c.report()
            .removed
            .iter()
            .filter(|r| r.patient_id == "D3" && r.side.letter() == "R")
            .count(),
        1
    );
}

#[test]
fn the_flow_adds_up() {
    let c = load(&Criteria::default());
    let r = c.report();
    assert_eq!((r.legs_in, r.patients_in), (20, 10));
    let removed: Vec<(String, usize, usize)> = r
        .steps
        .iter()
        .map(|s| (s.criterion.clone(), s.removed_legs, s.legs_left))
        .collect();
    let expected = [
        ("diagnosis", 2, 18),
        ("involved", 4, 14),
        ("full_gait_analysis", 2, 12),
        ("pf_at_initial_contact", 1, 11),
        ("mg_terminal_swing", 1, 10),
        ("botox_6_months", 1, 9),
        ("casting_12_months", 1, 8),
        ("previous_surgery", 1, 7),
    ];
    for (got, want) in removed.iter().zip(expected) {
        assert_eq!((got.0.as_str(), got.1, got.2), want);
    }
    assert_eq!(r.removed.len(), 13);
    assert_eq!(
        (r.groups["hemiplegia"].patients, r.groups["hemiplegia"].legs),
        (2, 2)
    );
    assert_eq!(
        (r.groups["diplegia"].patients, r.groups["diplegia"].legs),
        (4, 5)
    );
}

#[test]
fn criteria_switch_off_and_adjust() {
    let mut cr = Criteria::default();
    cr.pf_at_initial_contact.min_deg = 4.9;
    cr.botox.months = 3;
    cr.mg_terminal_swing.enabled = false;
    let c = load(&cr);
    assert!(is_in(&c, "H2", "L"), "4.9 passes a 4.9 threshold");
    assert!(
        is_in(&c, "D2", "R"),
        "2004-12-16 is not within 3 months of 2005-06-15"
    );
    assert!(is_in(&c, "D5", "L"), "EMG criterion off");
    assert!(c
        .report()
        .steps
        .iter()
        .all(|s| s.criterion != "mg_terminal_swing"));
    assert!(c
        .report()
        .steps
        .iter()
        .any(|s| s.criterion == "botox_3_months"));
}

#[test]
fn trials_are_averaged_and_resampled() {
    let kin = Kinematics::read(&[fixture("kinematics.csv")]).unwrap();
    let key = gaitstats::LegKey {
        patient_id: "D1".into(),
        side: gaitstats::Side::Left,
        visit_date: chrono::NaiveDate::from_ymd_opt(2005, 6, 15).unwrap(),
        condition: None,
    };
    let leg = kin.get(&key).unwrap();
    assert_eq!(leg.trials(), 2);
    // foot_off 60 and 62: mean 61, not rounded.
    assert_eq!(leg.foot_off_pct(), 61.0);
    // Trial 2 is on a 2 % grid: at 1 % it is the mean of its 0 % and 2 % samples.
    // make_fixture.py: ankle_dorsiflexion = -pf0 + 12 sin²... no: -pf0 + 12·sin(πc/100).
    let h = |c: f64| (std::f64::consts::PI * c / 100.0).sin();
    let trial1 = -8.0 + 12.0 * h(1.0);
    let trial2 = -10.0 + 12.0 * (h(0.0) + h(2.0)) / 2.0;
    let got = leg.column(Column::AnkleDorsiflexion)[1];
    approx::assert_abs_diff_eq!(got, (trial1 + trial2) / 2.0, epsilon = 1e-9);
}

#[test]
fn kinetics_may_be_empty_and_leave_a_window_missing_only_where_all_trials_are_empty() {
    let legs = LegsTable::read(&fixture("legs.csv")).unwrap();
    let kin = Kinematics::read(&[fixture("kinematics.csv")]).unwrap();
    let mut cr = Criteria::default();
    cr.previous_surgery.enabled = false;
    cr.casting.enabled = false;
    let cohort = Cohort::apply(&legs, &kin, &cr).unwrap();
    let t = ParamTable::compute(&cohort, &kin, &Window::defaults());
    let d3l = t
        .legs()
        .iter()
        .find(|l| l.key.patient_id == "D3" && l.key.side.letter() == "L")
        .unwrap();
    // Trial 2 of D3 L has empty kinetics: the leg's kinetics are trial 1's.
    let moment = t.value(d3l, Parameter::AnkleMoment, "stance").unwrap();
    assert!(moment > 0.0);
    // The paper's signs: plantarflexion = −dorsiflexion.
    let pf_ic = t
        .value(d3l, Parameter::AnklePlantarflexion, "initial_contact")
        .unwrap();
    approx::assert_abs_diff_eq!(pf_ic, 10.5, epsilon = 1e-9);
}

// ---------------------------------------------------------------- bad input

/// Writes `text` as a file in a temp dir and returns its path.
fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The fixture's kinematics with line `line` (1-based, header = 1) changed by `f`.
fn kin_with(line: usize, f: impl Fn(&str) -> String) -> String {
    let text = std::fs::read_to_string(fixture("kinematics.csv")).unwrap();
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { f(l) } else { l.to_owned() })
        .collect::<Vec<_>>()
        .join("\n")
}

fn set_field(line: &str, index: usize, value: &str) -> String {
    let mut f: Vec<String> = line.split(',').map(String::from).collect();
    f[index] = value.to_owned();
    f.join(",")
}

/// Asserts `err` is an input error naming `path`, `row` and `column`.
#[track_caller]
fn assert_names(err: Error, path: &Path, row: Option<usize>, column: Option<&str>) -> String {
    let msg = err.to_string();
    match err {
        Error::Input {
            path: p,
            row: r,
            column: c,
            ..
        } => {
            assert_eq!(p, path, "{msg}");
            assert_eq!(r, row, "{msg}");
            assert_eq!(c.as_deref(), column, "{msg}");
        }
        other => panic!("expected an input error, got {other:?}"),
    }
    msg
}

fn read_kin(path: &Path) -> Error {
    Kinematics::read(&[path.to_path_buf()]).unwrap_err()
}

#[test]
fn bad_missing_column() {
    let dir = tempfile::tempdir().unwrap();
    let text = kin_with(0, |l| l.to_owned()).replace(",hip_rotation,", ",hip_rot,");
    let p = write(dir.path(), "k.csv", &text);
    assert_names(read_kin(&p), &p, Some(1), Some("hip_rotation"));
    let legs = std::fs::read_to_string(fixture("legs.csv"))
        .unwrap()
        .replacen("side", "leg", 1);
    let p = write(dir.path(), "legs.csv", &legs);
    assert_names(LegsTable::read(&p).unwrap_err(), &p, Some(1), Some("side"));
}

#[test]
fn bad_unparsable_number() {
    let dir = tempfile::tempdir().unwrap();
    // Line 40 is a data row; column 12 is knee_flexion.
    let p = write(
        dir.path(),
        "k.csv",
        &kin_with(40, |l| set_field(l, 12, "12,5x".replace(',', "").as_str())),
    );
    let msg = assert_names(read_kin(&p), &p, Some(40), Some("knee_flexion"));
    assert!(msg.contains("\"125x\""), "{msg}");
}

#[test]
fn bad_unparsable_date_and_boolean() {
    let dir = tempfile::tempdir().unwrap();
    let legs = std::fs::read_to_string(fixture("legs.csv")).unwrap();
    let bad_date = legs.replacen("2005-04-01", "2005-13-01", 1);
    let p = write(dir.path(), "legs.csv", &bad_date);
    assert_names(
        LegsTable::read(&p).unwrap_err(),
        &p,
        Some(4),
        Some("visit_date"),
    );
    let bad_bool = legs.replacen("hemiplegia,true,", "hemiplegia,maybe,", 1);
    let p = write(dir.path(), "legs2.csv", &bad_bool);
    let msg = assert_names(
        LegsTable::read(&p).unwrap_err(),
        &p,
        Some(2),
        Some("involved"),
    );
    assert!(msg.contains("maybe"), "{msg}");
    let bad_botox = legs.replacen("2004-12-16", "16/12/2004", 1);
    let p = write(dir.path(), "legs3.csv", &bad_botox);
    assert_names(
        LegsTable::read(&p).unwrap_err(),
        &p,
        Some(11),
        Some("last_botox_date"),
    );
    let p = write(
        dir.path(),
        "k.csv",
        &kin_with(7, |l| set_field(l, 2, "2005-02-30")),
    );
    assert_names(read_kin(&p), &p, Some(7), Some("visit_date"));
}

#[test]
fn bad_nan_and_empty_angle() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "k.csv",
        &kin_with(55, |l| set_field(l, 9, "NaN")),
    );
    assert_names(read_kin(&p), &p, Some(55), Some("hip_flexion"));
    let p = write(
        dir.path(),
        "k2.csv",
        &kin_with(56, |l| set_field(l, 13, "")),
    );
    assert_names(read_kin(&p), &p, Some(56), Some("ankle_dorsiflexion"));
}

#[test]
fn bad_cycle_pct_outside_0_100() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "k.csv",
        &kin_with(30, |l| set_field(l, 4, "101")),
    );
    assert_names(read_kin(&p), &p, Some(30), Some("cycle_pct"));
    let p = write(
        dir.path(),
        "k2.csv",
        &kin_with(31, |l| set_field(l, 4, "-0.5")),
    );
    assert_names(read_kin(&p), &p, Some(31), Some("cycle_pct"));
}

#[test]
fn bad_duplicate_sample() {
    let dir = tempfile::tempdir().unwrap();
    // Row 12 holds cycle_pct 10 of the first trial; make row 13 say 10 as well.
    let p = write(
        dir.path(),
        "k.csv",
        &kin_with(13, |l| set_field(l, 4, "10")),
    );
    let msg = assert_names(read_kin(&p), &p, Some(13), Some("cycle_pct"));
    assert!(msg.contains("row 12"), "{msg}");
}

#[test]
fn bad_trial_not_spanning_the_cycle() {
    let dir = tempfile::tempdir().unwrap();
    // Drop the 100 % sample (line 102; line 2 holds 0 %) of the first trial.
    let text = kin_with(102, |_| String::from("DROP"));
    let text: String = text
        .lines()
        .filter(|l| *l != "DROP")
        .map(|l| format!("{l}\n"))
        .collect();
    let p = write(dir.path(), "k.csv", &text);
    let msg = assert_names(read_kin(&p), &p, Some(2), Some("cycle_pct"));
    assert!(msg.contains("\"0–99\""), "{msg}");
}

#[test]
fn bad_leg_in_kinematics_not_in_legs_table_and_the_reverse() {
    let dir = tempfile::tempdir().unwrap();
    let legs_path = fixture("legs.csv");
    let legs = LegsTable::read(&legs_path).unwrap();
    // Kinematics of a leg the legs table does not have (row 2 onward: patient H1 → Z9).
    let text = kin_with(0, |l| l.to_owned()).replace("H1,R,", "Z9,R,");
    let p = write(dir.path(), "k.csv", &text);
    let kin = Kinematics::read(std::slice::from_ref(&p)).unwrap();
    let msg = assert_names(
        Cohort::apply(&legs, &kin, &Criteria::default()).unwrap_err(),
        &p,
        Some(2),
        Some("patient_id"),
    );
    assert!(msg.contains("Z9"), "{msg}");
    // The reverse: H1 R (legs row 2) reaches the plantarflexion criterion without kinematics.
    let text: String = kin_with(0, |l| l.to_owned())
        .lines()
        .filter(|l| !l.starts_with("H1,R,"))
        .map(|l| format!("{l}\n"))
        .collect();
    let p = write(dir.path(), "k2.csv", &text);
    let kin = Kinematics::read(&[p]).unwrap();
    assert_names(
        Cohort::apply(&legs, &kin, &Criteria::default()).unwrap_err(),
        &legs_path,
        Some(2),
        Some("patient_id"),
    );
}

#[test]
fn bad_empty_files() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "empty.csv", "");
    assert_names(read_kin(&p), &p, None, None);
    assert_names(LegsTable::read(&p).unwrap_err(), &p, None, None);
    let header_only = kin_with(1, |l| l.to_owned())
        .lines()
        .next()
        .unwrap()
        .to_owned()
        + "\n";
    let p = write(dir.path(), "header.csv", &header_only);
    assert_names(read_kin(&p), &p, None, None);
}

#[test]
fn bad_duplicate_leg_in_legs_table() {
    let dir = tempfile::tempdir().unwrap();
    let legs = std::fs::read_to_string(fixture("legs.csv")).unwrap();
    let second = legs.lines().nth(1).unwrap().to_owned();
    let p = write(dir.path(), "legs.csv", &format!("{legs}{second}\n"));
    let msg = assert_names(
        LegsTable::read(&p).unwrap_err(),
        &p,
        Some(22),
        Some("patient_id"),
    );
    assert!(msg.contains("row 2"), "{msg}");
}

#[test]
fn several_files_and_a_glob_give_the_same_legs_as_one_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("kinematics.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    // Hemiplegic children in one file, the others in another (rows need not be together).
    let (h, d): (Vec<&str>, Vec<&str>) = lines.partition(|l| l.starts_with('H'));
    for (name, rows) in [("part_h.csv", &h), ("part_d.csv", &d)] {
        let body: String = rows.iter().map(|l| format!("{l}\n")).collect();
        write(dir.path(), name, &format!("{header}\n{body}"));
    }
    let pattern = dir.path().join("part_*.csv").display().to_string();
    let files = Kinematics::expand(&[pattern]).unwrap();
    assert_eq!(files.len(), 2);
    let split = Kinematics::read(&files).unwrap();
    let whole = Kinematics::read(&[fixture("kinematics.csv")]).unwrap();
    assert_eq!(split.len(), whole.len());
    for leg in whole.legs() {
        let other = split.get(leg.key()).unwrap();
        assert_eq!(other.trials(), leg.trials());
        assert_eq!(other.foot_off_pct(), leg.foot_off_pct());
        for c in Column::ALL {
            for (a, b) in leg.column(c).iter().zip(other.column(c)) {
                assert!(a == b || (a.is_nan() && b.is_nan()), "{} {c:?}", leg.key());
            }
        }
    }
    let none = dir.path().join("nothing_*.csv").display().to_string();
    assert!(Kinematics::expand(&[none]).is_err());
}
